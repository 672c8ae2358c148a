//! The simulator's check cases that need Rothermel's surface model: Scott & Reinhardt's (2001)
//! surface-to-crown linkage (torching and crowning indices, surface intensity) against
//! BehavePlus's own test values (`firelab/behave`, `src/testBehave/testBehave.cpp`,
//! `testFirelineIntensity`, `testCrownModuleRothermel`, `testCrownModuleScottAndReinhardt`).

pub mod coupled;

use crate::fuel_models::{
    crowning_index_mps, lookup, rothermel, torching_index_mps, wind_adjustment_factor, FuelClass,
    FuelCodes, Moistures, SurfaceModel, M_PER_FT,
};
use airattack_core::units::{KG_M3_PER_LB_FT3, MPS_PER_MPH};
use airattack_core::validate::{Case, CaseOutcome, Check};
use airattack_fire::crown::critical_surface_intensity_kw_m;

/// The simulator's validation cases.
pub fn validation_cases() -> Vec<Case> {
    vec![
        Case {
            name: "sim/crown-behaveplus",
            reference: "BehavePlus testBehave.cpp (firelab/behave): fireline intensity, crown fire type and critical open wind (Scott & Reinhardt 2001)",
            run: case_behave_crown,
        },
        Case {
            name: "sim/hamada-structures",
            reference: "Hamada (1951) building-to-building spread (as in WIRC firebench Hamada_1): downwind and upwind rates of a suburb of 15-m houses 10 m apart",
            run: case_hamada,
        },
        Case {
            name: "sim/coupled-crown-cruz",
            reference: "Cruz, Alexander & Wakimoto (2005) active crown ROS, the fire in the coupled air (+-35 %, Cruz & Alexander 2013)",
            run: coupled::case_coupled_crown_cruz,
        },
        Case {
            name: "sim/csiro-f19",
            reference: "CSIRO grassland fire F19 (Cheney et al. 1993; Mell et al. 2007, Int. J. Wildland Fire 16:1-22; FDS Validation/CSIRO_Grassland_Fires, Case_F19_exp.csv): head front 80 m at 56 s, 120 m at 86 s, 200 m at 138 s from the ignition line; coupled within +-20 %, the prescribed-wind run reported",
            run: case_csiro_f19,
        },
        Case {
            name: "sim/van-wagner-1977",
            reference: "Van Wagner (1977) eq 4 worked example: CBH 6 m, FMC 100 % -> (0.010 x 6 x 3050)^1.5 = 2475.6 kW/m",
            run: case_van_wagner,
        },
    ]
}

fn model(table: FuelCodes, code: i32) -> SurfaceModel {
    match lookup(table, code) {
        Some(FuelClass::Burnable(m)) => m,
        // The tables are compiled in: a missing model is a bug here.
        _ => unreachable!("fuel model {code} is in the table"),
    }
}

fn moist(m1: f64, m10: f64, m100: f64, herb: f64, woody: f64) -> Moistures {
    Moistures {
        m1: m1 / 100.0,
        m10: m10 / 100.0,
        m100: m100 / 100.0,
        herb: herb / 100.0,
        woody: woody / 100.0,
        foliar: 1.0,
    }
}

/// Feet per minute per m/s.
const FT_MIN: f64 = 60.0 / M_PER_FT;

fn case_behave_crown() -> CaseOutcome {
    let mut checks = Vec::new();
    // testFirelineIntensity: GS4 (124), M 6/7/8/60/90 %, 5 mph 20-ft upslope wind, 30 % slope,
    // cover 50 %, canopy 30 ft, crown ratio 0.5 -> 598.339039 Btu/ft/s = 2072.730450 kW/m.
    let gs4 = model(FuelCodes::Sb40, 124);
    let low = moist(6.0, 7.0, 8.0, 60.0, 90.0);
    let ch = 30.0 * M_PER_FT;
    if let Some(r) = rothermel(&gs4, &low) {
        let waf = wind_adjustment_factor(gs4.depth_m, 50.0, ch, 0.5);
        let i = r.heat_per_area_j_m2() * r.ros_mps(waf * 5.0 * MPS_PER_MPH, 0.30) / 1000.0;
        checks.push(Check::rel(
            "GS4 surface intensity H_A R (kW/m)",
            2072.730450,
            i,
            1e-3,
        ));
        // testCrownModuleRothermel: the same stand with CBH 6 ft, CBD 0.03 lb/ft^3, FMC 120 %
        // (BehavePlus takes the crown ratio (CH - CBH) / CH = 0.8 for the wind adjustment):
        // torching at 5 mph (so TI < 5 mph); surface at 1-h 20 % (TI > 5 mph); crowning at
        // 10 mph (CI <= 10 mph, and CI > 5 mph since 5 mph only torches).
        let waf = wind_adjustment_factor(gs4.depth_m, 50.0, ch, 0.8);
        let i0 = critical_surface_intensity_kw_m(6.0 * M_PER_FT, 120.0);
        let mph = |v: Option<f64>| v.map_or(f64::NAN, |v| v / MPS_PER_MPH);
        let ti = mph(torching_index_mps(&r, waf, 0.30, i0));
        checks.push(Check::within(
            "GS4 low moisture: torching index (20-ft mph), Behave torches at 5",
            5.0,
            ti,
            0.0,
            5.0,
        ));
        let wet = moist(20.0, 7.0, 8.0, 60.0, 90.0);
        let ti_wet = rothermel(&gs4, &wet).and_then(|r| torching_index_mps(&r, waf, 0.30, i0));
        checks.push(Check::within(
            "GS4 at 1-h 20 %: torching index (20-ft mph), Behave: surface fire at 5",
            5.0,
            mph(ti_wet),
            5.0,
            f64::INFINITY,
        ));
        let fm10 = rothermel(&model(FuelCodes::Anderson13, 10), &low);
        let cbd = 0.03 * KG_M3_PER_LB_FT3;
        let ci = mph(fm10.and_then(|f| crowning_index_mps(&f, cbd)));
        checks.push(Check::within(
            "GS4 stand, CBD 0.03 lb/ft^3: crowning index (20-ft mph), Behave: torching at 5, crowning at 10",
            10.0,
            ci,
            5.0,
            10.0,
        ));
        // Conditional crown fire: CH 60 ft, CBH 30 ft, CBD 0.06 lb/ft^3, 5 mph: no initiation
        // (TI > 5 mph) but an active crown fire could run (CI < 5 mph).
        let waf = wind_adjustment_factor(gs4.depth_m, 50.0, 60.0 * M_PER_FT, 0.5);
        let i0 = critical_surface_intensity_kw_m(30.0 * M_PER_FT, 120.0);
        checks.push(Check::within(
            "conditional stand (CBH 30 ft): torching index (20-ft mph), Behave: no torching at 5",
            5.0,
            mph(torching_index_mps(&r, waf, 0.30, i0)),
            5.0,
            f64::INFINITY,
        ));
        let ci = mph(fm10.and_then(|f| crowning_index_mps(&f, 0.06 * KG_M3_PER_LB_FT3)));
        checks.push(Check::within(
            "conditional stand (CBD 0.06 lb/ft^3): crowning index (20-ft mph), Behave: active possible at 5",
            5.0,
            ci,
            0.0,
            5.0,
        ));
    }
    // testCrownModuleScottAndReinhardt: the critical open wind speed O'_active (the crowning
    // index) of fuel model 10 at the stand's moistures.
    for (m, cbd_lb_ft3, want_ft_min) in [
        (moist(8.0, 9.0, 10.0, 0.0, 117.0), 0.01311, 1717.916785),
        (moist(5.0, 6.0, 8.0, 0.0, 117.0), 0.003746, 3874.421988),
    ] {
        let fm10 = rothermel(&model(FuelCodes::Anderson13, 10), &m);
        let got = fm10
            .and_then(|f| crowning_index_mps(&f, cbd_lb_ft3 * KG_M3_PER_LB_FT3))
            .map_or(f64::NAN, |v| v * FT_MIN);
        checks.push(Check::rel(
            format!(
                "crowning index, 1-h {:.0} %, CBD {cbd_lb_ft3} lb/ft^3 (20-ft ft/min)",
                100.0 * m.m1
            ),
            want_ft_min,
            got,
            2e-3,
        ));
    }
    CaseOutcome {
        checks,
        note: "Rothermel's model as BehavePlus codes it (fuel_models::rothermel); torching index = the 20-ft wind at which H_A R = Van Wagner's I_0 (Scott & Reinhardt eq 18); crowning index = the 20-ft wind at which 3.34 x FM10's rate at waf 0.4 = 3 / CBD (eq 20). BehavePlus hard-codes FM10's wind constants B, C' and propagating flux; they are computed here.".into(),
    }
}

fn case_van_wagner() -> CaseOutcome {
    CaseOutcome {
        checks: vec![
            Check::rel(
                "I_0 at CBH 6 m, FMC 100 % (kW/m)",
                2475.6,
                critical_surface_intensity_kw_m(6.0, 100.0),
                1e-4,
            ),
            Check::rel(
                "R'_a at CBD 0.15 kg/m^3 (m/min)",
                20.0,
                airattack_fire::crown::critical_active_ros_m_min(0.15),
                1e-9,
            ),
        ],
        note: "0.010 x 6 x (460 + 25.9 x 100) = 183; 183^1.5 = 2475.6 kW/m (the 2,459 kW/m sometimes quoted does not follow from the formula); R'_a = 3.0 / CBD.".into(),
    }
}

/// The fire model on a built-up bed fitted as a landscape fits it (eq 14's no-wind rate at
/// Hamada's calm rate, [`crate::fuel_models::fit_thickness`]) with the structure wind law: the
/// head and the back of a fire from a point, measured on the arrival times, against Hamada's
/// downwind and upwind rates at 3 and 8 m/s.
fn case_hamada() -> CaseOutcome {
    use airattack_core::{terrain::TerrainShape, Dims2, Terrain};
    use airattack_fire::hamada::{Hamada, Heading};
    use airattack_fire::metrics::ros_between;
    use airattack_fire::validation::Experiment;
    use airattack_fire::{BedWind, CellFuel, FuelBed, Params};
    let homes = Hamada {
        side_m: 15.0,
        separation_m: 10.0,
        fire_resistant: 0.0,
    };
    let p = Params {
        spotting: false,
        ..Params::default()
    };
    let (a, load, moisture) = (20.0, 15.0, 0.10);
    let r0 = homes.ros_mps(Heading::Sideways, 0.0) as f64;
    let (h_t, scale) = crate::fuel_models::fit_thickness(r0, load, moisture, a, &p);
    let mut checks = Vec::new();
    let mut note = format!(
        "calm rate {:.2} m/min; bed h_t {h_t:.2} m, load x {scale:.3};",
        r0 * 60.0
    );
    for u in [3.0f32, 8.0] {
        let (down, up) = (
            homes.ros_mps(Heading::Downwind, u) as f64,
            homes.ros_mps(Heading::Upwind, u) as f64,
        );
        let (nx, ny) = (60, 15);
        let ig = (20.5 * a as f32, 7.5 * a as f32);
        let e = Experiment {
            nx,
            ny,
            cell_m: a,
            terrain: TerrainShape::Flat { base_m: 0.0 },
            params: p.clone(),
            u10_kmh: u * 3.6,
            wind_toward_deg: 0.0,
            ignition: ig,
            ignition_radius_m: 0.0,
            duration_s: (32.0 * a / down).max(8.0 * a / up),
            dt_s: 10.0,
        };
        let mut fuel = FuelBed::uniform(
            &Terrain::synthetic(Dims2::new(nx, ny), a, &e.terrain),
            CellFuel {
                thickness_m: h_t as f32,
                load_kg_m2: (load * scale) as f32,
                moisture: moisture as f32,
                heat_j_kg: 1.86e7,
            },
        );
        for j in 0..ny {
            for i in 0..nx {
                fuel.set_wind_law(i, j, BedWind::Structure(homes))
                    .expect("a valid structure law on the grid");
            }
        }
        let st = e.run_on(&fuel, None);
        let (r1, r2) = (3.0 * a as f32, 15.0 * a as f32);
        let head = ros_between(&fuel, &st.arrival_s, ig, 0.0, r1, r2).unwrap_or(f32::NAN) as f64;
        let back = ros_between(
            &fuel,
            &st.arrival_s,
            ig,
            std::f32::consts::PI,
            r1,
            6.0 * a as f32,
        )
        .unwrap_or(f32::NAN) as f64;
        note.push_str(&format!(
            " {u} m/s: head {:.2} (Hamada {:.2}), back {:.2} (Hamada {:.2}) m/min;",
            head * 60.0,
            down * 60.0,
            back * 60.0,
            up * 60.0
        ));
        checks.push(Check::within(
            format!("head rate at {u} m/s (m/min)"),
            down * 60.0,
            head * 60.0,
            0.85 * down * 60.0,
            1.15 * down * 60.0,
        ));
        checks.push(Check::within(
            format!("back rate at {u} m/s (m/min)"),
            up * 60.0,
            back * 60.0,
            0.7 * up * 60.0,
            1.3 * up * 60.0,
        ));
    }
    CaseOutcome { checks, note }
}

/// F19's measured head front: (time s, m from the ignition strip's upwind edge).
const F19_FRONT: [(f64, f64); 3] = [(56.0, 80.0), (86.0, 120.0), (138.0, 200.0)];

/// The built-in `csiro-f19` scenario run coupled (the air model at its `[atmosphere]` defaults,
/// whatever they are) and in its prescribed wind, the head front along the plot's centreline at
/// the measured times against the measurements: coupled within +-20 %, prescribed reported.
fn case_csiro_f19() -> CaseOutcome {
    let mut checks = Vec::new();
    let name = "csiro-f19";
    let s = match crate::Scenario::load(name) {
        Ok(s) => s,
        Err(e) => {
            return CaseOutcome {
                checks: vec![Check::within("scenario loads", 1.0, f64::NAN, 1.0, 1.0)],
                note: e.to_string(),
            }
        }
    };
    // Past the last time by a few cells' crossing (4-m cells at about 1 m/s), so the
    // interpolation at 138 s has the next cell's arrival.
    let t_end = F19_FRONT[2].0 + 12.0;
    let coupled = f19_front_coupled(&s, t_end);
    let mut prescribed_s = s.clone();
    prescribed_s.atmosphere = None;
    let prescribed = f19_front_prescribed(&prescribed_s, t_end);
    let mut note =
        String::from("head front (m from the strip's upwind edge) coupled / prescribed:");
    for (k, &(t, want)) in F19_FRONT.iter().enumerate() {
        let (c, p) = (
            coupled.as_ref().map_or(f64::NAN, |v| v[k]),
            prescribed.as_ref().map_or(f64::NAN, |v| v[k]),
        );
        note.push_str(&format!(" {t:.0} s: {c:.1} / {p:.1} (measured {want:.0});"));
        checks.push(Check::within(
            format!("coupled head front at {t:.0} s (m)"),
            want,
            c,
            0.8 * want,
            1.2 * want,
        ));
        checks.push(Check::report(
            format!("prescribed-wind head front at {t:.0} s (m)"),
            want,
            p,
        ));
    }
    for (label, r) in [("coupled", &coupled), ("prescribed", &prescribed)] {
        if let Err(e) = r {
            note.push_str(&format!(" {label} run failed: {e};"));
        }
    }
    CaseOutcome { checks, note }
}

/// The head front at [`F19_FRONT`]'s times, measured from the fuel's upwind edge on the front
/// ray (the ignition strip's upwind edge: the line runs along the strip's middle).
fn f19_fronts(
    s: &crate::Scenario,
    w: &crate::world::fire_world::FireWorld,
) -> Result<Vec<f64>, crate::SimError> {
    use crate::output::front::{front_distance_m, front_ray};
    let (origin, dir) = front_ray(s).ok_or_else(|| {
        crate::SimError::Model("csiro-f19 has no [[ignition_line]] and [wind]".into())
    })?;
    // Back from the line to the first cell without fuel, in 1-cm steps.
    let d = w.fuel.dims;
    let mut back = 0.0;
    while back < 1000.0 {
        let (x, y) = (origin.0 - back * dir.0, origin.1 - back * dir.1);
        match w.fuel.cell_at(x, y) {
            Some((i, j)) if w.fuel.burnable(d.idx(i, j)) => back += 0.01,
            _ => break,
        }
    }
    Ok(F19_FRONT
        .iter()
        .map(|&(t, _)| back + front_distance_m(w, origin, dir, t))
        .collect())
}

fn f19_front_coupled(s: &crate::Scenario, t_end: f64) -> Result<Vec<f64>, crate::SimError> {
    let file = "built-in scenario `csiro-f19`";
    let mut w = crate::coupler::World::new(s, file)?;
    while w.t_s() < t_end - 1e-9 {
        w.tick()?;
    }
    f19_fronts(s, &w.fire)
}

fn f19_front_prescribed(s: &crate::Scenario, t_end: f64) -> Result<Vec<f64>, crate::SimError> {
    let file = "built-in scenario `csiro-f19` (prescribed wind)";
    let mut w = crate::world::fire_world::build_fire(s, file)?;
    let dt = s.run.as_ref().map_or(1.0, |r| r.fire_dt_s);
    w.light_due(0.0, file)?;
    while w.state.t_s < t_end - 1e-9 {
        let t = w.state.t_s;
        w.light_due(t + dt, file)?;
        w.step(dt, None)?;
    }
    f19_fronts(s, &w)
}
