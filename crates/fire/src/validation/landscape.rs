//! The fire's check experiments on landscape physics: the surface-to-crown linkage against Cruz
//! et al. (2005) on a canopy bed, and breaching of non-fuel gaps.

use super::*;

/// Two-sided band of the simulated crown head rate around the linkage's Cruz et al. (2005)
/// rate (CROS_A, or CROS_P for a passive crown fire), fraction.
pub const CROWN_LINKAGE_BAND: f64 = 0.35;

/// The surface fuel bed of the crown-linkage experiment: a 2-m, 4.0 kg/m^2 bed at 8 % moisture
/// (the fire model's no-wind rate on 20-m cells near 1 m/min, a litter-and-understorey bed),
/// whose wind factor is a Rothermel law (sheltered midflame wind 0.15 x U10, C' 0.01, B 0.9),
/// slow enough that its head stays below the crown rate over the whole grid.
pub fn crown_linkage_surface() -> (CellFuel, BedWind) {
    (
        CellFuel {
            thickness_m: 2.0,
            load_kg_m2: 4.0,
            moisture: 0.08,
            heat_j_kg: 1.86e7,
        },
        BedWind::Rothermel {
            waf: 0.15,
            c: 0.01,
            b: 0.9,
        },
    )
}

/// A canopy experiment's stand: CBH 0.5 m (so the head fire always initiates), FMC 100 %,
/// canopy fuel CBD x 10 m, surface heat per unit area H_A = 10 MJ/m^2.
pub fn crown_linkage_stand(cbd_kg_m3: f32, effm_pct: f32) -> crate::crown::CanopyCell {
    crate::crown::CanopyCell {
        cbh_m: 0.5,
        cbd_kg_m3: cbd_kg_m3 as f64,
        fmc_pct: 100.0,
        effm_pct: effm_pct as f64,
        surface_heat_j_m2: 1.0e7,
    }
}

/// Head rate (m/min) of a point-ignition fire on [`crown_linkage_surface`] under the canopy
/// [`crown_linkage_stand`] in a 10-m wind of `u10_kmh` toward the east, measured like
/// [`wind_fire`], without spotting; with the fire types of the cells ignited by the end
/// ([surface, passive, active, structure]).
pub fn crown_linkage_fire(cbd_kg_m3: f32, effm_pct: f32, u10_kmh: f32) -> (f64, [usize; 4]) {
    // The radiation front against Cruz's rates: embers from the torching and crowning cells
    // would start spot fires ahead of it.
    let params = Params {
        spotting: false,
        ..Params::default()
    };
    let stand = crown_linkage_stand(cbd_kg_m3, effm_pct);
    let (surface, law) = crown_linkage_surface();
    let head_est = crown_linkage_want(cbd_kg_m3, effm_pct, u10_kmh).0.max(1.0) / 60.0;
    // The point ignition burns as a surface fire (its cell's rate is the no-wind rate): allow
    // the time its first two cells take at the surface head rate, then 1.5 km of crown fire,
    // measured at 60 % of that.
    let surface_head = {
        let one = FuelBed::uniform(
            &Terrain::synthetic(Dims2::new(1, 1), 20.0, &TerrainShape::Flat { base_m: 0.0 }),
            surface,
        );
        let ros0 = Scratch::new(&one, &params).ros0_mps(one.dims.idx(0, 0), &params) as f64;
        ros0 * crate::CellWind::new(&params, law, u10_kmh / 3.6, 0.0, 0.0, 0.0).head() as f64
    };
    let t_start = 40.0 / surface_head.max(1e-4);
    let duration = (t_start + 1500.0 / head_est).min(40_000.0);
    let t_meas = (t_start + 0.6 * 1500.0 / head_est) as f32;
    let n = 200usize;
    let c = n as f32 * 10.0;
    let ignition = ((c - 700.0) / 20.0).floor() * 20.0 + 10.0;
    let e = Experiment {
        params,
        u10_kmh,
        wind_toward_deg: 0.0,
        ignition: (ignition, c + 10.0),
        ..Experiment::flat(n, n, duration)
    };
    let d = Dims2::new(n, n);
    let mut fuel = FuelBed::uniform(&Terrain::synthetic(d, e.cell_m, &e.terrain), surface);
    let mut cb = crate::CanopyBed::empty(d.len());
    for j in 0..n {
        for i in 0..n {
            fuel.set_wind_law(i, j, law)
                .expect("a valid law on the grid");
            let k = d.idx(i, j);
            cb.base_m[k] = stand.cbh_m as f32;
            cb.bulk_density_kg_m3[k] = cbd_kg_m3;
            cb.load_kg_m2[k] = cbd_kg_m3 * 10.0;
            cb.foliar_pct[k] = stand.fmc_pct as f32;
            cb.effm_pct[k] = effm_pct;
            cb.surface_heat_j_m2[k] = stand.surface_heat_j_m2 as f32;
        }
    }
    fuel.canopy = Some(cb);
    let s = e.run_on(&fuel, None);
    let reach = radius_at(&fuel, &s.arrival_s, e.ignition, 0.0, t_meas).unwrap_or(f32::NAN);
    let ros = ros_between(&fuel, &s.arrival_s, e.ignition, 0.0, 100.0, reach).unwrap_or(f32::NAN);
    (ros as f64 * 60.0, s.fire_type_counts())
}

/// The crown rate the linkage gives a head fire of [`crown_linkage_stand`]: Cruz et al.'s
/// CROS_A where CAC >= 1, else CROS_P, m/min; and whether it is active.
pub fn crown_linkage_want(cbd_kg_m3: f32, effm_pct: f32, u10_kmh: f32) -> (f64, bool) {
    use crate::crown::{criterion_for_active_crowning, passive_crown_ros_m_min};
    let a = cruz_2005_cros(u10_kmh as f64, cbd_kg_m3 as f64, effm_pct as f64);
    if criterion_for_active_crowning(a, cbd_kg_m3 as f64) >= 1.0 {
        (a, true)
    } else {
        (passive_crown_ros_m_min(a, cbd_kg_m3 as f64), false)
    }
}

pub(super) fn case_crown_linkage() -> CaseOutcome {
    use rayon::prelude::*;
    let mut grid = Vec::new();
    for cbd in [0.05f32, 0.15, 0.35] {
        for effm in [4.0f32, 9.0, 14.0] {
            for u in [10.0f32, 30.0, 50.0] {
                grid.push((cbd, effm, u));
            }
        }
    }
    let runs: Vec<(f64, [usize; 4])> = grid
        .par_iter()
        .map(|&(cbd, effm, u)| crown_linkage_fire(cbd, effm, u))
        .collect();
    let mut checks = Vec::new();
    for (&(cbd, effm, u), (ros, counts)) in grid.iter().zip(&runs) {
        let (want, active) = crown_linkage_want(cbd, effm, u);
        checks.push(Check::rel(
            format!(
                "CBD {cbd} EFFM {effm} % U10 {u} km/h: head ROS (m/min), {} (cells surface/passive/active {}/{}/{})",
                if active { "active CROS_A" } else { "passive CROS_P" },
                counts[0],
                counts[1],
                counts[2]
            ),
            want,
            *ros,
            CROWN_LINKAGE_BAND,
        ));
    }
    let e = Experiment::flat(1, 1, 0.0);
    let (surface, _) = crown_linkage_surface();
    let fuel = FuelBed::uniform(
        &Terrain::synthetic(Dims2::new(1, 1), e.cell_m, &e.terrain),
        surface,
    );
    let ros0 = Scratch::new(&fuel, &e.params).ros0_mps(fuel.dims.idx(0, 0), &e.params) * 60.0;
    CaseOutcome {
        checks,
        note: format!(
            "A surface bed (no-wind rate {ros0:.2} m/min, Rothermel wind law) under a canopy with CBH 0.5 m, H_A 10 MJ/m^2: at each ignition the surface intensity H_A R against Van Wagner's I_0, then Cruz's CAC for active / passive, and the cell's wavelet scaled by crown head rate / surface head rate. Measured like fire/cruz-2005 (head arrival times from 100 m to the reach at 60 % of the run)."
        ),
    }
}

/// The non-fuel break a [`breach_run`] fire meets, across its path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Break {
    /// `cells` whole columns of non-fuel, crossed along the x axis (width 20 m per cell; 0 for
    /// the same fire in unbroken fuel).
    Straight {
        /// Width, cells.
        cells: usize,
    },
    /// `rows` diagonal rows `i + j = 101..101 + rows` of non-fuel, a 45-degree stair-step break of
    /// perpendicular width `rows x 20 / sqrt(2)` m, crossed along the diagonal.
    Diagonal {
        /// Width, diagonal rows.
        rows: usize,
    },
}

/// The fuel a [`breach_run`] fire burns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BreachFuel {
    /// The crown bed of [`crown_fuel`] (an active crown fire).
    Crown,
    /// A light surface bed: 1-m grass and litter of 0.5 kg/m^2 at 10 % moisture with GR2's
    /// Rothermel wind law in the open ([`GR2_OPEN`]): a low-intensity surface fire.
    LightSurface,
}

/// GR2 in the open (SB40 102, no canopy): midflame wind 0.3622 / 1.15 of the 10-m wind,
/// Rothermel's C' 0.00342 and B 1.455 (sigma 1820 1/ft, beta / beta_op 0.229).
pub const GR2_OPEN: BedWind = BedWind::Rothermel {
    waf: 0.3149,
    c: 0.003_42,
    b: 1.455,
};

/// The light surface bed of [`BreachFuel::LightSurface`].
pub fn light_surface_fuel() -> CellFuel {
    CellFuel {
        thickness_m: 1.0,
        load_kg_m2: 0.5,
        moisture: 0.1,
        heat_j_kg: 1.86e7,
    }
}

/// What a fire did at a break.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BreachOutcome {
    /// Cells burnt beyond the break.
    pub beyond: usize,
    /// Cells burnt on the fire's side that border the break (0: the fire never reached it).
    pub at_break: usize,
    /// Peak Byram intensity of the cells at the break, kW/m.
    pub intensity_kw_m: f32,
}

/// A point fire 400 m upwind of a break across its path, driven by a 10-m wind of `u10_kmh`
/// along the break's normal (east for a straight break, north-east for a diagonal one), run
/// until its head has had time to go 400 m past the break. 100 x 100 cells of 20 m.
pub fn breach_run(fuel_kind: BreachFuel, brk: Break, u10_kmh: f32) -> BreachOutcome {
    let n = 100usize;
    let diagonal = matches!(brk, Break::Diagonal { .. });
    let toward_deg = if diagonal { 45.0 } else { 0.0 };
    // Straight: columns 50..50 + w; diagonal: rows i + j = 101..101 + w (the fire's axis
    // i = j then runs through the centres of the cells i + j = 100 at the break).
    let (c, w) = match brk {
        Break::Straight { cells } => (50, cells),
        Break::Diagonal { rows } => (101, rows),
    };
    let along = |i: usize, j: usize| if diagonal { i + j } else { i };
    let ig = if diagonal {
        // 400 m up the diagonal: 28 rows of i + j.
        let k = (c - 1 - 28) / 2;
        (k as f32 * 20.0 + 10.0, k as f32 * 20.0 + 10.0)
    } else {
        ((c - 20) as f32 * 20.0 + 10.0, (n / 2) as f32 * 20.0 + 10.0)
    };
    let (cell, law) = match fuel_kind {
        BreachFuel::Crown => (crown_fuel(), BedWind::Crown),
        BreachFuel::LightSurface => (light_surface_fuel(), GR2_OPEN),
    };
    let d = Dims2::new(n, n);
    let e0 = Experiment::flat(n, n, 0.0);
    let mut fuel = FuelBed::uniform(&Terrain::synthetic(d, 20.0, &e0.terrain), cell);
    for j in 0..n {
        for i in 0..n {
            fuel.set_wind_law(i, j, law)
                .expect("a valid law on the grid");
            if (c..c + w).contains(&along(i, j)) {
                fuel.set(i, j, CellFuel::NONE);
            }
        }
    }
    // Head rate from the model's own eq 14 and eq 16 head factor.
    let p = Params::default();
    let sc = Scratch::new(&fuel, &p);
    let k_ig = d.idx((ig.0 / 20.0) as usize, (ig.1 / 20.0) as usize);
    let v = law.bed_speed_mps(u10_kmh / 3.6, p.k_w_s_m, p.wind_adjustment);
    let head_mps = sc.ros0_mps(k_ig, &p) * (p.k_w_s_m * v).exp();
    let e = Experiment {
        u10_kmh,
        wind_toward_deg: toward_deg,
        ignition: ig,
        ..Experiment::flat(n, n, (800.0 / head_mps as f64).clamp(300.0, 20_000.0))
    };
    let s = e.run_on(&fuel, None);
    let mut out = BreachOutcome {
        beyond: 0,
        at_break: 0,
        intensity_kw_m: 0.0,
    };
    for j in 0..n {
        for i in 0..n {
            let k = d.idx(i, j);
            if !s.arrival_s[k].is_finite() {
                continue;
            }
            let x = along(i, j);
            if x >= c + w {
                out.beyond += 1;
            } else if x + 1 == c {
                out.at_break += 1;
                out.intensity_kw_m = out.intensity_kw_m.max(s.intensity_kw_m[k]);
            }
        }
    }
    out
}

/// The wind of the breach checks, km/h.
pub const BREACH_WIND_KMH: f32 = 40.0;
/// The wind of the low-intensity surface fire of the breach checks, km/h.
pub const SURFACE_LOW_WIND_KMH: f32 = 10.0;

pub(super) fn case_breach() -> CaseOutcome {
    use crate::breach::{flame_length_m, flame_tan_tilt, midflame_wind_mps};
    let mut checks = vec![];
    let crown_open = breach_run(
        BreachFuel::Crown,
        Break::Straight { cells: 0 },
        BREACH_WIND_KMH,
    );
    let crown_open_diag = breach_run(
        BreachFuel::Crown,
        Break::Diagonal { rows: 0 },
        BREACH_WIND_KMH,
    );
    for (brk, what, open) in [
        (
            Break::Straight { cells: 1 },
            "a straight 20-m break",
            &crown_open,
        ),
        (
            Break::Diagonal { rows: 1 },
            "a 45-deg one-cell (14.1-m) break",
            &crown_open_diag,
        ),
    ] {
        for u10 in [SURFACE_LOW_WIND_KMH, BREACH_WIND_KMH] {
            let surface = breach_run(BreachFuel::LightSurface, brk, u10);
            checks.push(Check::within(
                format!("surface fire at {u10} km/h: cells burnt at {what} (it reached the break)"),
                f64::NAN,
                surface.at_break as f64,
                3.0,
                1e9,
            ));
            checks.push(Check::abs(
                format!("surface fire at {u10} km/h: cells burnt beyond {what}"),
                0.0,
                surface.beyond as f64,
                0.0,
            ));
            checks.push(Check::report(
                format!("surface fire at {u10} km/h at {what}: head intensity (kW/m)"),
                f64::NAN,
                surface.intensity_kw_m as f64,
            ));
        }
        let crown = breach_run(BreachFuel::Crown, brk, BREACH_WIND_KMH);
        checks.push(Check::within(
            format!("crown fire: cells burnt beyond {what} / without it"),
            1.0,
            crown.beyond as f64 / open.beyond as f64,
            0.8,
            1.1,
        ));
        // The reach the crossing rests on, for the record.
        let l = flame_length_m(crown.intensity_kw_m, crate::FireType::Active);
        let tan = flame_tan_tilt(midflame_wind_mps(BedWind::Crown, BREACH_WIND_KMH / 3.6), l);
        checks.push(Check::report(
            format!("crown fire at {what}: head flame length (m; ref: its reach)"),
            (l * tan / (1.0 + tan * tan).sqrt()) as f64,
            l as f64,
        ));
    }
    for (brk, what) in [
        (Break::Straight { cells: 4 }, "a straight 80-m break"),
        (Break::Diagonal { rows: 6 }, "a 45-deg 84.9-m break"),
    ] {
        let crown = breach_run(BreachFuel::Crown, brk, BREACH_WIND_KMH);
        checks.push(Check::within(
            format!("crown fire: cells burnt at {what} (it reached the break)"),
            f64::NAN,
            crown.at_break as f64,
            3.0,
            1e9,
        ));
        checks.push(Check::abs(
            format!("crown fire: cells burnt beyond {what}"),
            0.0,
            crown.beyond as f64,
            0.0,
        ));
    }
    CaseOutcome {
        checks,
        note: format!("Point fire 400 m upwind of the break, {BREACH_WIND_KMH} km/h along its normal, run until the head could be 400 m past it. A flame breaches when its horizontal reach (Byram 1959 or Thomas 1963 length, Nelson & Adkins 1986 tilt) covers the non-fuel gap (crate::breach). The light surface bed (1 m, 0.5 kg/m^2, GR2 wind law) burns a low-intensity fire at 10 km/h (about 2 MW/m) and a fast one at 40 km/h (about 12 MW/m); Byram's flame is 3-6 m long, its midflame wind (0.31 U10) leans it little, and it reaches 1-3 m: it stops at any break; the crown fire's 35-40 m flame leaning about 40 degrees reaches 20-25 m and crosses 20 m (and the 14.1-m staircase), after which the far side burns as without the break (ratio held to 0.8-1.1); 80 m and more stop both (ember spotting, not modelled here, would cross them)."),
    }
}
