//! The coupled framework (paper section 4, Figs. 5-8): fire, air and aircraft on one clock.
//!
//! [`Schedule`] is the one place that sets the order and the rate of every model: the base tick
//! is the aircraft step; the fire and the air step every `fire_every` and `air_every` ticks.
//! Within a tick the order is aircraft, then fire, then air, so each model reads what the others
//! produced up to the end of their last step. The exchanges of DESIGN.md 4.4 are plain one-way
//! functions in this module:
//!
//! | from -> to | function | what |
//! |---|---|---|
//! | fire -> air | [`fire_to_air`] | burning cells' temperature and the fuel they consumed since the last air step |
//! | air -> fire | [`air_to_fire`] | wind of the lowest fluid layer above each cell, as the fuel-bed wind |
//! | air -> aircraft | [`air_to_aircraft`] | a local snapshot of wind and density around the aircraft |
//! | aircraft -> air | [`aircraft_to_air`] | the reaction of the aircraft's aerodynamic force (drag and lift: rotor downwash), eq 29 |
//! | aircraft -> fire | [`aircraft_to_fire`] | the drop footprint as water on cells |
//!
//! Aircraft fly sorties ([`Sortie`]): at each scheduled drop time they get a plan built by a
//! [`DropStrategy`] from the fire state (approach, drop line, exit), and helicopters fly back to
//! their water source to refill between drops.

use crate::air_window::{self, CellBox, Window, WindowSpec};
use crate::drop_plan::{plan_drop, DropLine, DropStrategy};
use crate::error::{check_range, SimError};
use crate::fire_run::{build_fire, FireWorld};
use crate::scenario::Scenario;
use airattack_air as air;
use airattack_aircraft::flight::Flight;
use airattack_aircraft::footprint::{Deposit, GridSpec, SprayModel};
use airattack_aircraft::ground::Ground;
use airattack_aircraft::model::{Params as AcParams, State as AcState, Telemetry};
use airattack_aircraft::plan::{Plan, Waypoint};
use airattack_aircraft::wind::{Wind, WindField};
use airattack_core::{Dims3, Terrain};
use airattack_fire::{front_normal, CellState, FireInputs};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The `[atmosphere]` table: the coupled air model above the fire.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereSpec {
    /// Air layers of the fire's cell size above the lowest terrain.
    pub nz: usize,
    /// Air step, s (a multiple of the aircraft step).
    #[serde(default = "default_air_dt")]
    pub air_dt_s: f64,
    /// Any other air-model setting (`airattack_air::AirConfig`); the grid, the floor and the
    /// inflow speed are set from the scenario's domain, terrain and wind.
    #[serde(default)]
    pub air: air::AirConfig,
    /// The part of the fire grid the air model covers (`[atmosphere.window]`).
    #[serde(default)]
    pub window: WindowSpec,
}

fn default_air_dt() -> f64 {
    4.0
}

/// Airframes a scenario can field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AirframeKind {
    /// UH-60A-class helicopter with a 3.4 t belly tank.
    Helicopter,
    /// C-130H-class four-turboprop airtanker with a 12 t tank.
    Airtanker,
}

/// One `[[aircraft]]` of a coupled scenario.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftSpec {
    /// Name (used in file names).
    pub name: String,
    /// Airframe.
    pub airframe: AirframeKind,
    /// Where it waits and refills (a lake, a dip tank), m from the domain's south-west corner.
    pub water_source_x_m: f64,
    /// North of the south-west corner, m.
    pub water_source_y_m: f64,
    /// Drop times, s: the aircraft is over the drop line at about these times.
    pub drop_times_s: Vec<f64>,
    /// How drop lines are chosen.
    #[serde(default)]
    pub strategy: DropStrategy,
    /// Height above the terrain while dropping, m.
    #[serde(default = "default_drop_agl")]
    pub drop_agl_m: f64,
    /// Ground speed while dropping, m/s.
    #[serde(default = "default_drop_speed")]
    pub drop_speed_mps: f64,
    /// Height above the terrain in transit, m.
    #[serde(default = "default_cruise_agl")]
    pub cruise_agl_m: f64,
    /// Ground speed in transit, m/s.
    #[serde(default = "default_cruise_speed")]
    pub cruise_speed_mps: f64,
    /// Time to refill at the source, s.
    #[serde(default = "default_refill")]
    pub refill_s: f64,
    /// Height of the water source's surface above sea level, m (optional: by default the
    /// terrain height there). A lake's surface lies on the terrain of the grid, so it must be
    /// within 5 m of it; the helicopter dips 15 m above it.
    #[serde(default)]
    pub water_source_z_m: Option<f64>,
}

fn default_drop_agl() -> f64 {
    40.0
}
fn default_drop_speed() -> f64 {
    20.0
}
fn default_cruise_agl() -> f64 {
    80.0
}
fn default_cruise_speed() -> f64 {
    45.0
}
fn default_refill() -> f64 {
    90.0
}

/// Check the coupled tables of a scenario.
pub fn check(s: &Scenario, file: &str) -> Result<(), SimError> {
    if s.atmosphere.is_none() && s.aircraft.is_empty() {
        return Ok(());
    }
    let r = s.run.as_ref().ok_or_else(|| {
        SimError::config(file, "run", "(missing)", "a coupled scenario needs [run]")
    })?;
    let d = s.domain.as_ref().ok_or_else(|| {
        SimError::config(
            file,
            "domain",
            "(missing)",
            "a coupled scenario needs [domain]",
        )
    })?;
    let (w, h) = (d.nx as f64 * d.cell_m, d.ny as f64 * d.cell_m);
    if r.twin == crate::scenario::TwinKind::ConstantWind
        && (s.atmosphere.is_none() || s.aircraft.is_empty())
    {
        return Err(SimError::config(
            file,
            "run.twin",
            "constant_wind",
            "a scenario with [atmosphere] and [[aircraft]] (it compares the aircraft in the air model's wind with the constant boundary wind)",
        ));
    }
    if let Some(a) = &s.atmosphere {
        if !(4..=128).contains(&a.nz) {
            return Err(SimError::config(
                file,
                "atmosphere.nz",
                a.nz,
                "an integer in [4, 128]",
            ));
        }
        check_range(file, "atmosphere.air_dt_s", a.air_dt_s, 0.1, 30.0)?;
    }
    for (n, ac) in s.aircraft.iter().enumerate() {
        let f = |x: &str| format!("aircraft[{n}].{x}");
        for (fx, v, hi) in [
            ("water_source_x_m", ac.water_source_x_m, w),
            ("water_source_y_m", ac.water_source_y_m, h),
        ] {
            if !(v.is_finite() && v >= 0.0 && v < hi) {
                return Err(SimError::config(
                    file,
                    &f(fx),
                    v,
                    format!("inside the domain: [0, {hi}) m"),
                ));
            }
        }
        check_range(file, &f("drop_agl_m"), ac.drop_agl_m, 15.0, 300.0)?;
        check_range(file, &f("cruise_agl_m"), ac.cruise_agl_m, 20.0, 1000.0)?;
        let vmax = match ac.airframe {
            AirframeKind::Helicopter => 70.0,
            AirframeKind::Airtanker => 150.0,
        };
        check_range(file, &f("drop_speed_mps"), ac.drop_speed_mps, 1.0, vmax)?;
        check_range(file, &f("cruise_speed_mps"), ac.cruise_speed_mps, 1.0, vmax)?;
        check_range(file, &f("refill_s"), ac.refill_s, 0.0, 3600.0)?;
        if ac.drop_times_s.is_empty() {
            return Err(SimError::config(
                file,
                &f("drop_times_s"),
                "[]",
                "at least one drop time",
            ));
        }
        for (k, t) in ac.drop_times_s.iter().enumerate() {
            check_range(
                file,
                &format!("aircraft[{n}].drop_times_s[{k}]"),
                *t,
                60.0,
                r.duration_s,
            )?;
        }
        if ac.drop_times_s.windows(2).any(|p| p[1] <= p[0]) {
            return Err(SimError::config(
                file,
                &f("drop_times_s"),
                format!("{:?}", ac.drop_times_s),
                "increasing times",
            ));
        }
    }
    Ok(())
}

/// Rates and order of the models: the one place that sets them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// Base tick = aircraft step, s.
    pub tick_s: f64,
    /// Fire step every this many ticks.
    pub fire_every: u64,
    /// Air step every this many ticks.
    pub air_every: u64,
}

/// Aircraft step, s: the production step of the 6-DOF models (RK4), the flight scenarios' 0.01 s:
/// at 0.02 s the helicopter doublet check lands 1.18 % off dt -> 0, past VALIDATION.md's 1 %.
pub const AIRCRAFT_DT_S: f64 = 0.01;

impl Schedule {
    /// The schedule for fire step `fire_dt_s` and air step `air_dt_s` (rounded to whole ticks).
    pub fn new(fire_dt_s: f64, air_dt_s: f64) -> Self {
        let every = |dt: f64| ((dt / AIRCRAFT_DT_S).round() as u64).max(1);
        Self {
            tick_s: AIRCRAFT_DT_S,
            fire_every: every(fire_dt_s),
            air_every: every(air_dt_s),
        }
    }
}

/// The air model with its buffers, over its window of the fire grid ([`air_window`]).
#[derive(Clone)]
pub struct AirWorld {
    /// Parameters.
    pub params: air::Params,
    /// State.
    pub state: air::State,
    /// Scratch.
    pub scratch: air::Scratch,
    /// Inputs being gathered for the next step.
    pub inputs: air::Inputs,
    /// Air floor above sea level, m (the lowest terrain of the whole fire grid, so the layers
    /// stay put when the window grows).
    pub base_m: f64,
    /// The fire-grid columns the air covers.
    pub window: Window,
    /// How the window follows the fire.
    pub window_spec: WindowSpec,
    /// Times the window grew.
    pub regrows: usize,
    /// Impulse of the aircraft forces given to the air, N s (magnitude summed per air step).
    pub force_applied_ns: f64,
    /// Impulse of aircraft forces outside the window, not given to the air, N s.
    pub force_outside_ns: f64,
    /// The configuration without the grid size.
    cfg: air::AirConfig,
    /// Unit vector the inflow blows toward (east, north).
    wind_to: (f64, f64),
    /// Direction the inflow blows from, degrees clockwise from north.
    from_deg: f64,
}

impl AirWorld {
    /// The air above the fire world `f` per `spec`, with the inflow of the scenario's wind
    /// (`inflow_mps` from `from_deg`), over the window that holds the burning cells `bbox`.
    pub fn new(
        spec: &AtmosphereSpec,
        f: &FireWorld,
        inflow_mps: f64,
        from_deg: f64,
        bbox: CellBox,
        file: &str,
    ) -> Result<Self, SimError> {
        let d = f.fuel.dims;
        let zmin = (0..d.ny)
            .flat_map(|j| (0..d.nx).map(move |i| (i, j)))
            .map(|(i, j)| f.fuel.z_m[d.idx(i, j)])
            .fold(f32::MAX, f32::min);
        let base = (zmin as f64).floor();
        let cfg = air::AirConfig {
            nz: spec.nz,
            cell_m: f.fuel.cell_m as f64,
            base_m: base,
            inflow_speed_mps: inflow_mps,
            ..spec.air.clone()
        };
        let to = (from_deg + 180.0).to_radians();
        let wind_to = (to.sin(), to.cos());
        let window = air_window::next(
            air_window::around(bbox, &spec.window, 1.5, wind_to, cfg.cell_m, d.nx, d.ny),
            bbox,
            &spec.window,
            wind_to,
            cfg.cell_m,
            d.nx,
            d.ny,
        );
        let params = window_params(&cfg, f, window, from_deg, file)?;
        let state = air::State::ambient(&params);
        let scratch = air::Scratch::new(&params);
        Ok(Self {
            inputs: air::Inputs::calm(params.dims.horizontal()),
            params,
            state,
            scratch,
            base_m: base,
            window,
            window_spec: spec.window.clone(),
            regrows: 0,
            force_applied_ns: 0.0,
            force_outside_ns: 0.0,
            cfg,
            wind_to,
            from_deg,
        })
    }

    /// Height of the domain top above sea level, m.
    pub fn top_m(&self) -> f64 {
        self.base_m + self.params.dims.nz as f64 * self.params.cell_m()
    }

    /// Grow the window if the burning cells `bbox` came within its margins, carrying the air
    /// state over into the larger grid.
    pub fn fit(&mut self, f: &FireWorld, bbox: CellBox, file: &str) -> Result<(), SimError> {
        let d = f.fuel.dims;
        let w = air_window::next(
            self.window,
            bbox,
            &self.window_spec,
            self.wind_to,
            self.cfg.cell_m,
            d.nx,
            d.ny,
        );
        if w == self.window {
            return Ok(());
        }
        let params = window_params(&self.cfg, f, w, self.from_deg, file)?;
        let mut state = air::State::ambient(&params);
        air_window::embed(
            &self.state,
            (&self.params, self.window),
            &mut state,
            (&params, w),
        );
        self.scratch = air::Scratch::new(&params);
        self.inputs = air::Inputs::calm(params.dims.horizontal());
        self.params = params;
        self.state = state;
        self.window = w;
        self.regrows += 1;
        Ok(())
    }

    /// ENU position (m, z above sea level) in the window's frame (m from its south-west corner
    /// and above the air floor).
    fn local(&self, pos: DVec3) -> [f64; 3] {
        let c = self.params.cell_m();
        [
            pos.x - self.window.i0 as f64 * c,
            pos.y - self.window.j0 as f64 * c,
            pos.z - self.base_m,
        ]
    }

    /// True if the window-frame point lies at least a cell inside the window's edges (where the
    /// air model's values are its own, not the boundary's); always true on the whole grid.
    fn inside(&self, rel: [f64; 3], fire_dims: airattack_core::Dims2) -> bool {
        let (w, c) = (self.window, self.params.cell_m());
        if w.nx == fire_dims.nx && w.ny == fire_dims.ny {
            return true;
        }
        rel[2] <= self.params.dims.nz as f64 * c
            && rel[0] >= c
            && rel[1] >= c
            && rel[0] <= (w.nx as f64 - 1.0) * c
            && rel[1] <= (w.ny as f64 - 1.0) * c
    }

    /// The undisturbed inflow at `z_rel_m` above the air floor, m/s (ENU): the inflow profile
    /// of the ambient state, interpolated between layer centres.
    pub fn ambient_wind(&self, z_rel_m: f64) -> [f64; 3] {
        let amb = &self.params.ambient;
        let nz = self.params.dims.nz;
        let fk = (z_rel_m / self.params.cell_m() + 0.5).clamp(1.0, nz as f64);
        let k = (fk.floor() as usize).min(nz - 1).max(1);
        let t = (fk - k as f64).clamp(0.0, 1.0);
        let lerp = |f: &[f32]| f[k] as f64 * (1.0 - t) + f[k + 1] as f64 * t;
        [lerp(&amb.u_mps), lerp(&amb.v_mps), 0.0]
    }

    /// Change the inflow (a weather stream): speed at the profile's reference height, m/s, and
    /// the direction it blows from, degrees clockwise from north.
    pub fn set_inflow(
        &mut self,
        speed_mps: f64,
        from_deg: f64,
        file: &str,
    ) -> Result<(), SimError> {
        self.params
            .set_inflow(speed_mps, from_deg)
            .map_err(|e| SimError::config(file, "weather", "wind", e.to_string()))?;
        self.cfg.inflow_speed_mps = speed_mps;
        self.from_deg = from_deg;
        let to = (from_deg + 180.0).to_radians();
        self.wind_to = (to.sin(), to.cos());
        Ok(())
    }
}

/// Air parameters over window `w` of the fire grid: the window's terrain as solid cells, the
/// inflow from `from_deg`.
fn window_params(
    cfg: &air::AirConfig,
    f: &FireWorld,
    w: Window,
    from_deg: f64,
    file: &str,
) -> Result<air::Params, SimError> {
    let d = f.fuel.dims;
    let heights: Vec<f32> = (0..w.ny)
        .flat_map(|j| (0..w.nx).map(move |i| (i, j)))
        .map(|(i, j)| f.fuel.z_m[d.idx(w.i0 + i, w.j0 + j)])
        .collect();
    let wd = airattack_core::Dims2::new(w.nx, w.ny);
    let terrain = Terrain::from_rows(wd, f.fuel.cell_m as f64, &heights);
    let cfg = air::AirConfig {
        nx: w.nx,
        ny: w.ny,
        ..cfg.clone()
    };
    let speed = cfg.inflow_speed_mps;
    let err =
        |e: air::AirError| SimError::config(file, "atmosphere", "[atmosphere]", e.to_string());
    let mut p = air::Params::new(cfg, Some(&terrain)).map_err(err)?;
    p.set_inflow(speed, from_deg).map_err(err)?;
    Ok(p)
}

/// Fire -> air: the temperature of every cell of the air's window that burnt during the
/// interval and the fuel it consumed (`consumed_kg_m2`, accumulated over the fire steps since
/// the last air step).
pub fn fire_to_air(fire: &FireWorld, consumed_kg_m2: &[f32], a: &mut AirWorld) {
    let fd = fire.fuel.dims;
    let w = a.window;
    let inputs = &mut a.inputs;
    let ad = inputs.dims;
    inputs.fire_temperature_k.fill(0.0);
    inputs.fuel_consumed_kg_m2.fill(0.0);
    inputs.burning.fill(0);
    for j in 0..w.ny {
        for i in 0..w.nx {
            let k = fd.idx(w.i0 + i, w.j0 + j);
            let consumed = consumed_kg_m2[k];
            let burning = fire.state.state(k) == CellState::Burning;
            if burning || consumed > 0.0 {
                let ka = ad.idx(i, j);
                inputs.burning[ka] = 1;
                inputs.fire_temperature_k[ka] = if burning {
                    fire.state.temp_k[k]
                } else {
                    fire.params.t_flame_k
                };
                inputs.fuel_consumed_kg_m2[ka] = consumed;
            }
        }
    }
}

/// Air -> fire: the fuel-bed wind of each cell in the air's window, from the horizontal wind
/// at the centre of the lowest fluid cell above it (10 m above a flat floor for 20-m cells, the
/// 10-m wind the fire model's wind adjustment refers to) through [`FireWorld::set_wind_10m`]
/// (the wind adjustment, or a landscape's surface-fuel wind law). Cells outside the window keep
/// the prescribed wind: the undisturbed inflow.
pub fn air_to_fire(a: &AirWorld, fire: &mut FireWorld) {
    let d = a.params.dims;
    let fd = fire.fuel.dims;
    let w = a.window;
    for j in 0..d.ny {
        for i in 0..d.nx {
            let gk = a.params.geometry.ground_k[j * d.nx + i] as usize;
            let (u, v, _) = air::state::centre_velocity(&a.state, d, d.idx(i, j, gk));
            fire.set_wind_10m(fd.idx(w.i0 + i, w.j0 + j), u, v);
        }
    }
}

/// The air around an aircraft, copied at an air step: wind and density on a box of points,
/// sampled trilinearly (the aircraft crate's wind seam); a single point is a uniform field.
#[derive(Debug)]
pub struct LocalAir {
    /// Box origin: ENU of the first cell centre, m (z above sea level).
    origin: DVec3,
    cell_m: f64,
    n: [usize; 3],
    wind: Vec<[f32; 3]>,
    rho: Vec<f32>,
}

impl LocalAir {
    fn index(&self, p: DVec3) -> ([usize; 3], [f64; 3]) {
        let q = (p - self.origin) / self.cell_m;
        let mut i0 = [0usize; 3];
        let mut f = [0.0; 3];
        for a in 0..3 {
            let x = q[a].clamp(0.0, (self.n[a] - 1) as f64);
            i0[a] = (x.floor() as usize).min(self.n[a].saturating_sub(2));
            f[a] = if self.n[a] > 1 { x - i0[a] as f64 } else { 0.0 };
        }
        (i0, f)
    }

    fn interp<T: Copy, R: Default + std::ops::Add<Output = R>>(
        &self,
        p: DVec3,
        v: &[T],
        conv: impl Fn(T, f64) -> R,
    ) -> R {
        let (i0, f) = self.index(p);
        let mut acc = R::default();
        for c in 0..8 {
            let o = [c & 1, (c >> 1) & 1, (c >> 2) & 1];
            let w: f64 = (0..3)
                .map(|a| if o[a] == 1 { f[a] } else { 1.0 - f[a] })
                .product();
            let ii: Vec<usize> = (0..3).map(|a| (i0[a] + o[a]).min(self.n[a] - 1)).collect();
            acc = acc + conv(v[(ii[2] * self.n[1] + ii[1]) * self.n[0] + ii[0]], w);
        }
        acc
    }
}

impl WindField for LocalAir {
    fn wind_enu_mps(&self, pos: DVec3, _t_s: f64) -> DVec3 {
        self.interp(pos, &self.wind, |w, k| {
            DVec3::new(w[0] as f64, w[1] as f64, w[2] as f64) * k
        })
    }
    fn density_kgpm3(&self, pos: DVec3, _t_s: f64) -> Option<f64> {
        Some(self.interp(pos, &self.rho, |r, k| r as f64 * k))
    }
}

/// Air -> aircraft: the wind and density the aircraft flies in until the next air step.
///
/// The air model also carries the aircraft's own reaction force (eq 29): its rotor downwash or
/// wake is in the cells around it. Fed back as "wind", that would count the induced flow twice
/// (the rotor and wing models already include it) and push the aircraft down through its own
/// jet. So the aircraft reads the air from a ring of eight points two cells around its
/// position at its height, outside the cells its force went into: the ambient flow, the fire's
/// plume and its inflow, without its own wake. Density is read at its position (the wake does
/// not change the temperature).
pub fn air_to_aircraft(
    a: &AirWorld,
    fire_dims: airattack_core::Dims2,
    pos: DVec3,
) -> Arc<LocalAir> {
    let c = a.params.cell_m();
    let rel = a.local(pos);
    let r = 2.0 * c;
    let mut wind = [0.0f64; 3];
    for q in 0..8 {
        let th = q as f64 * std::f64::consts::FRAC_PI_4;
        let p = [rel[0] + r * th.cos(), rel[1] + r * th.sin(), rel[2]];
        let v = if a.inside(p, fire_dims) {
            air::sample(&a.state, &a.params, p).wind_mps
        } else {
            a.ambient_wind(p[2])
        };
        for (w, v) in wind.iter_mut().zip(v) {
            *w += v / 8.0;
        }
    }
    let rho = if a.inside(rel, fire_dims) {
        air::sample(&a.state, &a.params, rel).density_kg_m3
    } else {
        a.params.config().atmosphere.density_kg_m3(pos.z)
    };
    Arc::new(LocalAir {
        origin: pos,
        cell_m: c,
        n: [1, 1, 1],
        wind: vec![wind.map(|v| v as f32)],
        rho: vec![rho as f32],
    })
}

/// Aircraft -> air (eq 29): the reaction to the aircraft's aerodynamic and propulsive force,
/// `-force_enu_n`, applied over the coming air step of `dt_s` at the aircraft's position,
/// shared trilinearly among the surrounding cells. Outside the air's window the force is not
/// applied; its impulse is counted in `force_outside_ns`.
pub fn aircraft_to_air(
    a: &mut AirWorld,
    fire_dims: airattack_core::Dims2,
    pos: DVec3,
    force_enu_n: DVec3,
    dt_s: f64,
) {
    let rel = a.local(pos);
    if !a.inside(rel, fire_dims) {
        a.force_outside_ns += force_enu_n.length() * dt_s;
        return;
    }
    a.force_applied_ns += force_enu_n.length() * dt_s;
    let f = [
        (-force_enu_n.x) as f32,
        (-force_enu_n.y) as f32,
        (-force_enu_n.z) as f32,
    ];
    let dims: Dims3 = a.params.dims;
    let c = a.params.cell_m();
    a.inputs.add_point_force(dims, c, rel, f);
}

/// Aircraft -> fire: a drop footprint (cells `i + nx j` of the fire grid, kg/m^2) added to the
/// water waiting for the next fire step. Returns the kg put on the grid.
pub fn aircraft_to_fire(fire: &FireWorld, deposit: &Deposit, water_kg_m2: &mut [f32]) -> f64 {
    let d = fire.fuel.dims;
    let a2 = (fire.fuel.cell_m as f64).powi(2);
    let mut kg = 0.0;
    for &(c, w) in &deposit.cells {
        let (i, j) = (c % d.nx, c / d.nx);
        water_kg_m2[d.idx(i, j)] += w as f32;
        kg += w * a2;
    }
    kg
}

/// Where an aircraft is in its sortie.
#[derive(Clone, Debug, PartialEq)]
pub enum Phase {
    /// Waiting at the water source with a full tank.
    Ready,
    /// Flying to the approach point of drop line `k`.
    Approach(usize),
    /// Flying along drop line `k` (the door opens at its start) and off it.
    Line(usize),
    /// Flying back to the water source.
    Return,
    /// Refilling at the source until this time, s.
    Refill(f64),
    /// No drops left.
    Done,
}

/// One drop as flown.
#[derive(Clone, Debug, Serialize)]
pub struct DropRecord {
    /// Aircraft name.
    pub aircraft: String,
    /// Index in its drop times.
    pub index: usize,
    /// Scheduled time, s.
    pub scheduled_s: f64,
    /// When the plan was made, s.
    pub planned_s: f64,
    /// When water first left the tank, s (None: never released).
    pub released_s: Option<f64>,
    /// Targeted cell and line.
    pub target_cell: (usize, usize),
    /// Line centre, m from the south-west corner.
    pub centre_m: (f64, f64),
    /// Line direction (unit, east and north).
    pub along: (f64, f64),
    /// Water released, kg.
    pub released_kg: f64,
    /// Water that landed on the fire grid, kg.
    pub on_grid_kg: f64,
    /// Water that landed outside the grid, kg.
    pub missed_kg: f64,
    /// Burning cells put out by this drop's water (within 120 s of its release).
    pub cells_put_out: usize,
}

/// An aircraft with its mission.
#[derive(Clone)]
pub struct Sortie {
    /// The scenario's description of it.
    pub spec: AircraftSpec,
    /// The flight (model, autopilot, plan, wind, terrain, spray).
    pub flight: Flight,
    /// Mission phase.
    pub phase: Phase,
    /// Drops flown so far.
    pub drops: Vec<DropRecord>,
    /// Their drop lines.
    lines: Vec<DropLine>,
    /// Mission log: every plan change.
    pub log: Vec<String>,
    /// Whether water is released (false in the no-drop twin).
    pub drops_enabled: bool,
    /// Recorded telemetry (every second).
    pub track: Vec<Telemetry>,
    /// Aerodynamic force averaged over the current air interval, N (ENU), and the ticks summed.
    force_sum: (DVec3, DVec3, u64),
}

/// Seconds before a scheduled drop at which the plan is made: the transit at cruise speed, the
/// 400-m approach at drop speed and 240 s for lift-off, climb, the accelerations and the turn
/// (without a margin the helicopter arrived 2-3 minutes late on the paper-5.4 flights). An
/// aircraft that arrives early holds at the approach point until it is time to run in.
fn lead_time(spec: &AircraftSpec, from: (f64, f64), to: (f64, f64)) -> f64 {
    let d = ((to.0 - from.0).powi(2) + (to.1 - from.1).powi(2)).sqrt();
    d / spec.cruise_speed_mps + 400.0 / spec.drop_speed_mps + 240.0
}

impl Sortie {
    /// A helicopter or airtanker waiting at its water source, full.
    pub fn new(spec: &AircraftSpec, fire: &FireWorld, file: &str) -> Result<Self, SimError> {
        let params = match spec.airframe {
            AirframeKind::Helicopter => AcParams::helicopter(),
            AirframeKind::Airtanker => AcParams::airtanker(),
        };
        let ground = ground_of(fire);
        if let Some(z) = spec.water_source_z_m {
            let g = ground.height_at(spec.water_source_x_m, spec.water_source_y_m);
            if !z.is_finite() || (z - g).abs() > 5.0 {
                return Err(SimError::config(
                    file,
                    &format!("aircraft `{}`.water_source_z_m", spec.name),
                    z,
                    format!(
                        "the terrain's height there, {g:.1} m, within 5 m ({})",
                        if z < g {
                            "the source lies under the terrain"
                        } else {
                            "the source floats above the ground"
                        }
                    ),
                ));
            }
        }
        let cap = params.tank.capacity_kg;
        let err = |e: airattack_aircraft::AircraftError| {
            SimError::config(
                file,
                &format!("aircraft `{}`", spec.name),
                "",
                e.to_string(),
            )
        };
        let state = AcState::on_ground(
            &params,
            spec.water_source_x_m,
            spec.water_source_y_m,
            0.0,
            cap,
            &ground,
        )
        .map_err(err)?;
        let z = ground.height_at(spec.water_source_x_m, spec.water_source_y_m) + spec.cruise_agl_m;
        let plan = Plan {
            waypoints: vec![Waypoint {
                pos_enu_m: [spec.water_source_x_m, spec.water_source_y_m, z],
                speed_mps: 0.0,
                drop: false,
            }],
        };
        let d = fire.fuel.dims;
        let grid = GridSpec {
            sw_corner_enu_m: [0.0, 0.0],
            cell_m: fire.fuel.cell_m as f64,
            nx: d.nx,
            ny: d.ny,
        };
        let flight = Flight::new(params, state, plan, Wind::Calm, ground, AIRCRAFT_DT_S)
            .map_err(err)?
            .with_spray(grid, SprayModel::default())
            .map_err(err)?;
        Ok(Self {
            spec: spec.clone(),
            flight,
            phase: Phase::Ready,
            drops: Vec::new(),
            lines: Vec::new(),
            log: Vec::new(),
            drops_enabled: true,
            track: Vec::new(),
            force_sum: (DVec3::ZERO, DVec3::ZERO, 0),
        })
    }

    fn position(&self) -> DVec3 {
        self.flight.state.dy.body.pos_enu_m
    }

    fn source(&self) -> (f64, f64) {
        (self.spec.water_source_x_m, self.spec.water_source_y_m)
    }

    fn set_plan(&mut self, waypoints: Vec<Waypoint>) {
        let p = self.position();
        let to = waypoints.last().map_or([p.x, p.y, p.z], |w| w.pos_enu_m);
        self.log.push(format!(
            "t = {:.1} s: leaving {:?} at ({:.0}, {:.0}, {:.0}) m for ({:.0}, {:.0}, {:.0}) m, {} waypoints",
            self.flight.state.t_s, self.phase, p.x, p.y, p.z, to[0], to[1], to[2], waypoints.len()
        ));
        self.flight.plan = Plan { waypoints };
        self.flight.autopilot = airattack_aircraft::autopilot::Autopilot::new(
            &self.flight.params,
            &self.flight.state,
            &self.flight.ground,
        );
    }

    /// The approach point of a drop line: 400 m before the door opens, at drop height and
    /// speed. The line is flown away from where the aircraft comes from, so it turns onto the
    /// line at most a right angle.
    fn approach_waypoints(&mut self, line: &mut DropLine) -> Vec<Waypoint> {
        let pos = self.position();
        let to_centre = (line.centre_m.0 - pos.x, line.centre_m.1 - pos.y);
        if to_centre.0 * line.along.0 + to_centre.1 * line.along.1 < 0.0 {
            line.along = (-line.along.0, -line.along.1);
        }
        // A waypoint's speed is that of the leg ending there: fly out at cruise speed, then
        // hold a hover at the approach point until it is time to run in.
        let p = self.on_line(
            line,
            -self.door_lead_m() - 400.0,
            self.spec.drop_agl_m,
            self.spec.cruise_speed_mps,
            false,
        );
        vec![
            p,
            Waypoint {
                speed_mps: 0.0,
                ..p
            },
        ]
    }

    /// Distance before the line's centre at which the door opens: half the release at drop
    /// speed plus the forward throw of water falling from drop height (no drag), so the middle
    /// of the load lands on the centre.
    fn door_lead_m(&self) -> f64 {
        let t = &self.flight.params.tank;
        let release_s = t.capacity_kg / t.max_rate_kgps + t.door_time_s;
        let fall_s = (2.0 * self.spec.drop_agl_m / airattack_core::consts::G0).sqrt();
        self.spec.drop_speed_mps * (0.5 * release_s + fall_s)
    }

    fn on_line(&self, line: &DropLine, t: f64, agl: f64, v: f64, drop: bool) -> Waypoint {
        let (x, y) = (
            line.centre_m.0 + t * line.along.0,
            line.centre_m.1 + t * line.along.1,
        );
        Waypoint {
            pos_enu_m: [x, y, self.flight.ground.height_at(x, y) + agl],
            speed_mps: v,
            drop,
        }
    }

    /// Along the line: the door opens at the first point; then 300 m on at drop height and a
    /// climb-out to cruise 600 m beyond.
    fn line_waypoints(&self, line: &DropLine) -> Vec<Waypoint> {
        let (s, lead) = (&self.spec, self.door_lead_m());
        vec![
            self.on_line(
                line,
                -lead,
                s.drop_agl_m,
                s.drop_speed_mps,
                self.drops_enabled,
            ),
            self.on_line(line, -lead + 300.0, s.drop_agl_m, s.drop_speed_mps, false),
            self.on_line(
                line,
                -lead + 900.0,
                s.cruise_agl_m,
                s.cruise_speed_mps,
                false,
            ),
        ]
    }

    /// Back to the water source at cruise speed, then down to the dipping hover (a waypoint's
    /// speed is that of the leg ending there; 0 at the last point holds a hover).
    fn home_waypoints(&self) -> Vec<Waypoint> {
        let (x, y) = self.source();
        let g = self
            .spec
            .water_source_z_m
            .unwrap_or_else(|| self.flight.ground.height_at(x, y));
        vec![
            Waypoint {
                pos_enu_m: [x, y, g + self.spec.cruise_agl_m],
                speed_mps: self.spec.cruise_speed_mps,
                drop: false,
            },
            Waypoint {
                pos_enu_m: [x, y, g + 15.0],
                speed_mps: 0.0,
                drop: false,
            },
        ]
    }

    /// Mission logic at time `t`: plan the next drop when it is due, go home after a drop, refill.
    fn manage(&mut self, t: f64, fire: &FireWorld, centroid: Option<(f64, f64)>, from: (f64, f64)) {
        let pos = self.position();
        let next = self.drops.len();
        match self.phase.clone() {
            Phase::Ready => {
                let Some(&t_drop) = self.spec.drop_times_s.get(next) else {
                    self.phase = Phase::Done;
                    return;
                };
                let probe = centroid.unwrap_or(self.source());
                if t + lead_time(&self.spec, (pos.x, pos.y), probe) < t_drop {
                    return;
                }
                let wind = (
                    fire.wind_u.iter().sum::<f32>() as f64,
                    fire.wind_v.iter().sum::<f32>() as f64,
                );
                let inputs = FireInputs {
                    wind_u_mps: &fire.wind_u,
                    wind_v_mps: &fire.wind_v,
                    water_kg_m2: None,
                };
                let normal = |i, j| {
                    front_normal(
                        &fire.state,
                        &fire.fuel,
                        &fire.params,
                        &fire.scratch,
                        &inputs,
                        i,
                        j,
                    )
                };
                let Some(mut line) = plan_drop(
                    self.spec.strategy,
                    &fire.state,
                    &fire.fuel,
                    normal,
                    wind,
                    from,
                ) else {
                    return;
                };
                // The front moves on while the aircraft flies there: lay the line where the
                // front will be at the drop time, from the local spread rate (the spacing of
                // arrival times along the front's normal).
                let ahead = (t_drop - t).max(0.0) * local_ros(fire, line.cell, line.spread);
                line.centre_m.0 += ahead * line.spread.0;
                line.centre_m.1 += ahead * line.spread.1;
                let wps = self.approach_waypoints(&mut line);
                self.set_plan(wps);
                self.drops.push(DropRecord {
                    aircraft: self.spec.name.clone(),
                    index: next,
                    scheduled_s: t_drop,
                    planned_s: t,
                    released_s: None,
                    target_cell: line.cell,
                    centre_m: line.centre_m,
                    along: line.along,
                    released_kg: 0.0,
                    on_grid_kg: 0.0,
                    missed_kg: 0.0,
                    cells_put_out: 0,
                });
                self.lines.push(line);
                self.phase = Phase::Approach(next);
            }
            Phase::Approach(k) => {
                // Run in when the door would open on time: 400 m plus the door lead at drop
                // speed (from a hover, plus ten seconds to reach that speed).
                let run_in = (400.0 + self.door_lead_m()) / self.spec.drop_speed_mps + 10.0;
                let due = self.drops[k].scheduled_s;
                if self.flight.autopilot.nav().finished && t + run_in >= due {
                    // Where the front is now: the burning cell nearest the planned centre
                    // (within 600 m), a minute before the water lands.
                    if let Some(c) = nearest_burning(fire, self.lines[k].centre_m, 600.0) {
                        self.lines[k].centre_m = c;
                        self.drops[k].centre_m = c;
                    }
                    let wps = self.line_waypoints(&self.lines[k]);
                    self.set_plan(wps);
                    self.phase = Phase::Line(k);
                }
            }
            Phase::Line(_) => {
                if self.flight.autopilot.nav().finished {
                    let wps = self.home_waypoints();
                    self.set_plan(wps);
                    self.phase = Phase::Return;
                }
            }
            Phase::Return => {
                let (x, y) = self.source();
                let v = self.flight.state.dy.body.vel_enu_mps().length();
                if ((pos.x - x).powi(2) + (pos.y - y).powi(2)).sqrt() < 15.0 && v < 2.0 {
                    self.phase = Phase::Refill(t + self.spec.refill_s);
                }
            }
            Phase::Refill(until) => {
                if t >= until {
                    let cap = self.flight.params.tank.capacity_kg;
                    self.flight.state.tank.water_kg = cap;
                    self.flight.state.tank.door = 0.0;
                    self.flight.state.mass = self.flight.params.mass_props(cap);
                    self.phase = Phase::Ready;
                }
            }
            Phase::Done => {}
        }
    }
}

/// Centre of the burning cell nearest `p` within `radius_m`, m.
fn nearest_burning(fire: &FireWorld, p: (f64, f64), radius_m: f64) -> Option<(f64, f64)> {
    let d = fire.fuel.dims;
    let a = fire.fuel.cell_m as f64;
    let r = (radius_m / a).ceil() as i64;
    let (ci, cj) = ((p.0 / a) as i64, (p.1 / a) as i64);
    let mut best: Option<(f64, (f64, f64))> = None;
    for j in (cj - r).max(0)..=(cj + r).min(d.ny as i64 - 1) {
        for i in (ci - r).max(0)..=(ci + r).min(d.nx as i64 - 1) {
            if fire.state.state(d.idx(i as usize, j as usize)) != CellState::Burning {
                continue;
            }
            let (x, y) = fire.fuel.centre(i as usize, j as usize);
            let dist = ((x as f64 - p.0).powi(2) + (y as f64 - p.1).powi(2)).sqrt();
            if dist <= radius_m && best.is_none_or(|b| dist < b.0) {
                best = Some((dist, (x as f64, y as f64)));
            }
        }
    }
    best.map(|b| b.1)
}

/// Spread rate (m/s) at burning cell `cell` along unit `normal`: the distance to the cell four
/// cells behind along the normal over the difference of their arrival times (a baseline of a
/// few cells: neighbouring cells can ignite within one fire step of each other, which would
/// read as an absurd rate); 0 if unknown. Capped at 2 m/s (120 m/min, beyond the fastest crown
/// fires of Cruz et al. 2005), so a bad reading cannot throw the drop line far off the front.
fn local_ros(fire: &FireWorld, cell: (usize, usize), normal: (f64, f64)) -> f64 {
    const BACK_CELLS: f64 = 4.0;
    const MAX_ROS_MPS: f64 = 2.0;
    let d = fire.fuel.dims;
    let a = fire.fuel.cell_m as f64;
    let (i, j) = (
        cell.0 as f64 - BACK_CELLS * normal.0,
        cell.1 as f64 - BACK_CELLS * normal.1,
    );
    if i < 0.0 || j < 0.0 || i >= d.nx as f64 || j >= d.ny as f64 {
        return 0.0;
    }
    let (bi, bj) = (i.round() as usize, j.round() as usize);
    let t_here = fire.state.arrival_s[d.idx(cell.0, cell.1)] as f64;
    let t_back = fire.state.arrival_s[d.idx(bi, bj)] as f64;
    let dist =
        a * ((cell.0 as f64 - bi as f64).powi(2) + (cell.1 as f64 - bj as f64).powi(2)).sqrt();
    if t_here.is_finite() && t_back.is_finite() && t_here > t_back && dist > 0.0 {
        (dist / (t_here - t_back)).min(MAX_ROS_MPS)
    } else {
        0.0
    }
}

/// The aircraft's terrain: the fire grid's heights.
fn ground_of(fire: &FireWorld) -> Ground {
    Ground::Terrain {
        terrain: Arc::new(fire_terrain(fire)),
        sw_corner_enu_m: [0.0, 0.0],
    }
}

/// The fire grid's heights as a terrain (the air's solid cells and the aircraft's ground).
fn fire_terrain(fire: &FireWorld) -> Terrain {
    let d = fire.fuel.dims;
    let heights: Vec<f32> = (0..d.ny)
        .flat_map(|j| (0..d.nx).map(move |i| (i, j)))
        .map(|(i, j)| fire.fuel.z_m[d.idx(i, j)])
        .collect();
    Terrain::from_rows(d, fire.fuel.cell_m as f64, &heights)
}

/// Where the fire burns: the centre and bounding box of the burning cells.
#[derive(Clone, Copy, Debug)]
struct FireExtent {
    /// Centre of the burning cells, m (None if nothing burns).
    centroid: Option<(f64, f64)>,
    /// Bounding box of the burning cells (of the ignition points while nothing burns).
    bbox: CellBox,
}

impl FireExtent {
    fn of(fire: &FireWorld, s: &Scenario) -> Self {
        let mut e = Self {
            centroid: None,
            bbox: (0, 0, 0, 0),
        };
        let d = fire.fuel.dims;
        let a = fire.fuel.cell_m as f64;
        let cell = |x: f64, n: usize| ((x / a).floor().max(0.0) as usize).min(n - 1);
        let mut bb: Option<CellBox> = None;
        for g in &s.ignition {
            let (i, j) = (cell(g.x_m, d.nx), cell(g.y_m, d.ny));
            bb = Some(bb.map_or((i, i, j, j), |b| {
                (b.0.min(i), b.1.max(i), b.2.min(j), b.3.max(j))
            }));
        }
        e.bbox = bb.unwrap_or((d.nx / 2, d.nx / 2, d.ny / 2, d.ny / 2));
        e.update(fire);
        e
    }

    /// Recompute from the fire state (keeps the last box while nothing burns).
    fn update(&mut self, fire: &FireWorld) {
        let d = fire.fuel.dims;
        let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
        let mut bb = (usize::MAX, 0, usize::MAX, 0);
        for j in 0..d.ny {
            for i in 0..d.nx {
                if fire.state.state(d.idx(i, j)) == CellState::Burning {
                    let (x, y) = fire.fuel.centre(i, j);
                    sx += x as f64;
                    sy += y as f64;
                    n += 1;
                    bb = (bb.0.min(i), bb.1.max(i), bb.2.min(j), bb.3.max(j));
                }
            }
        }
        if n > 0 {
            self.centroid = Some((sx / n as f64, sy / n as f64));
            self.bbox = bb;
        } else {
            self.centroid = None;
        }
    }
}

/// Which wind the aircraft fly in when the air model runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AircraftWind {
    /// The air model's wind around them, refreshed at every air step (the coupling).
    #[default]
    Coupled,
    /// The constant boundary wind: the inflow profile at their height (paper 5.3's
    /// comparison flight).
    Boundary,
}

/// Wall time spent in each model, s.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct ModelWall {
    /// Fire.
    pub fire_s: f64,
    /// Air.
    pub air_s: f64,
    /// Aircraft (dynamics, autopilot, footprints, mission).
    pub aircraft_s: f64,
}

/// A sample of the coupled run's time series.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Burning cells.
    pub burning: usize,
    /// Cells ever ignited.
    pub ignited: usize,
    /// Burnt area, m^2.
    pub burnt_area_m2: f64,
    /// Water put on the fire grid so far, kg.
    pub water_on_grid_kg: f64,
    /// Cells put out by water so far.
    pub put_out: usize,
}

/// The whole coupled world.
#[derive(Clone)]
pub struct World {
    /// Fire.
    pub fire: FireWorld,
    /// Air (None: the prescribed wind drives the fire and the aircraft).
    pub air: Option<AirWorld>,
    /// Where the fire burns, updated after each fire step.
    extent: FireExtent,
    /// Aircraft.
    pub sorties: Vec<Sortie>,
    /// The wind the aircraft fly in.
    pub aircraft_wind: AircraftWind,
    /// Rates and order.
    pub schedule: Schedule,
    /// Ticks elapsed.
    pub tick: u64,
    /// Water deposited since the last fire step, kg/m^2 (padded).
    water_pending: Vec<f32>,
    /// Fuel consumed since the last air step, kg/m^2 (padded).
    consumed_pending: Vec<f32>,
    /// First ignition point, m.
    pub origin: (f64, f64),
    /// Time series.
    pub samples: Vec<Sample>,
    /// Water put on the grid so far, kg.
    pub water_on_grid_kg: f64,
    /// Water that fell outside the grid so far, kg.
    pub water_missed_kg: f64,
    /// Wall time per model.
    pub wall: ModelWall,
    /// The prescribed 10-m wind (ENU, m/s) for aircraft when there is no air model.
    prescribed_wind: DVec3,
    file: String,
    /// The scenario, kept when it has a `[weather]` stream to apply (`weather::apply` reads it).
    weather: Option<Arc<Scenario>>,
}

impl World {
    /// Build the coupled world of a checked scenario.
    pub fn new(s: &Scenario, file: &str) -> Result<Self, SimError> {
        let mut fire = build_fire(s, file)?;
        let r = s
            .run
            .clone()
            .ok_or_else(|| SimError::config(file, "run", "(missing)", "required"))?;
        let (speed, from) = s
            .wind
            .as_ref()
            .map_or((0.0, 270.0), |w| (w.speed_10m_mps, w.from_deg));
        fire.light_due(0.0, file)?;
        let extent = FireExtent::of(&fire, s);
        let air = match &s.atmosphere {
            Some(a) => Some(AirWorld::new(a, &fire, speed, from, extent.bbox, file)?),
            None => None,
        };
        let air_dt = s.atmosphere.as_ref().map_or(r.fire_dt_s, |a| a.air_dt_s);
        let schedule = Schedule::new(r.fire_dt_s, air_dt);
        let sorties = s
            .aircraft
            .iter()
            .map(|a| Sortie::new(a, &fire, file))
            .collect::<Result<Vec<_>, _>>()?;
        let d = fire.fuel.dims;
        let to = (from + 180.0).to_radians();
        Ok(Self {
            origin: s.ignition.first().map_or((0.0, 0.0), |g| (g.x_m, g.y_m)),
            water_pending: d.zeros(),
            consumed_pending: d.zeros(),
            fire,
            air,
            extent,
            sorties,
            aircraft_wind: AircraftWind::Coupled,
            schedule,
            tick: 0,
            samples: Vec::new(),
            water_on_grid_kg: 0.0,
            water_missed_kg: 0.0,
            wall: ModelWall::default(),
            prescribed_wind: DVec3::new(speed * to.sin(), speed * to.cos(), 0.0),
            file: file.to_string(),
            weather: s.weather.is_some().then(|| Arc::new(s.clone())),
        })
    }

    /// Time, s.
    pub fn t_s(&self) -> f64 {
        self.tick as f64 * self.schedule.tick_s
    }

    /// Turn this world into the no-drop twin: aircraft fly the same way but release no water.
    pub fn disable_drops(&mut self) {
        for s in &mut self.sorties {
            s.drops_enabled = false;
            for w in &mut s.flight.plan.waypoints {
                w.drop = false;
            }
        }
    }

    /// Record a time-series sample.
    pub fn sample(&mut self) {
        let st = &self.fire.state;
        self.samples.push(Sample {
            t_s: self.t_s(),
            burning: st.burning,
            ignited: st.ever_ignited,
            burnt_area_m2: st.burnt_area_m2(self.fire.fuel.cell_m),
            water_on_grid_kg: self.water_on_grid_kg,
            put_out: st.put_out,
        });
    }

    /// Advance one tick: aircraft, then fire (when due), then air (when due).
    pub fn tick(&mut self) -> Result<(), SimError> {
        let sch = self.schedule;
        let t = self.t_s();
        let t_next = t + sch.tick_s;
        // Aircraft.
        let w0 = std::time::Instant::now();
        for n in 0..self.sorties.len() {
            self.sorties[n].manage(t, &self.fire, self.extent.centroid, self.origin);
            let so = &mut self.sorties[n];
            let agl = so.flight.state.dy.body.pos_enu_m.z
                - so.flight.ground.height_at(so.position().x, so.position().y);
            if matches!(so.phase, Phase::Ready | Phase::Done)
                && agl < so.flight.params.gear_height_m() + 1.0
            {
                // Parked at the source (on its gear): nothing to integrate.
                so.flight.state.t_s = t_next;
                continue;
            }
            let step = so
                .flight
                .step()
                .map_err(|e| SimError::Model(format!("aircraft `{}`: {e}", so.spec.name)))?;
            if step.out.released_kg > 0.0 {
                if let Some(rec) = so.drops.last_mut() {
                    rec.released_s.get_or_insert(t);
                    rec.released_kg += step.out.released_kg;
                    rec.on_grid_kg += step.deposit.on_grid_kg;
                    rec.missed_kg += step.deposit.missed_kg;
                }
                self.water_on_grid_kg +=
                    aircraft_to_fire(&self.fire, &step.deposit, &mut self.water_pending);
                self.water_missed_kg += step.deposit.missed_kg;
            }
            let record = (self.tick % (1.0 / sch.tick_s).round().max(1.0) as u64) == 0;
            if record || self.air.is_some() {
                let tel = so.flight.telemetry();
                if self.air.is_some() {
                    so.force_sum.0 += tel.aero_force_enu_n;
                    so.force_sum.1 += tel.pos_enu_m;
                    so.force_sum.2 += 1;
                }
                if record {
                    so.track.push(tel);
                }
            }
        }
        self.wall.aircraft_s += w0.elapsed().as_secs_f64();
        self.tick += 1;
        // Fire.
        if self.tick % sch.fire_every == 0 {
            let w0 = std::time::Instant::now();
            let dt = sch.tick_s * sch.fire_every as f64;
            self.fire.light_due(t_next, &self.file)?;
            if let Some(sc) = &self.weather {
                // Wind (outside the air's window, or everywhere without air) and dead fuel
                // moisture from the weather stream.
                crate::weather::apply(&mut self.fire, sc, &self.file, t)?;
            }
            let water = self
                .water_pending
                .iter()
                .any(|&w| w > 0.0)
                .then(|| std::mem::take(&mut self.water_pending));
            let before = self.fire.state.put_out;
            self.fire.step(dt, water.as_deref())?;
            let out = self.fire.state.put_out - before;
            if water.is_some() || out > 0 {
                self.water_pending = self.fire.fuel.dims.zeros();
            }
            if out > 0 {
                for so in &mut self.sorties {
                    if let Some(rec) = so
                        .drops
                        .last_mut()
                        .filter(|r| r.released_s.is_some_and(|t0| t_next - t0 <= 120.0))
                    {
                        rec.cells_put_out += out;
                    }
                }
            }
            self.extent.update(&self.fire);
            for (c, &x) in self
                .consumed_pending
                .iter_mut()
                .zip(&self.fire.state.consumed_kg_m2)
            {
                *c += x;
            }
            self.wall.fire_s += w0.elapsed().as_secs_f64();
        }
        // Air.
        if let Some(a) = &mut self.air {
            if self.tick % sch.air_every == 0 {
                let w0 = std::time::Instant::now();
                let dt = sch.tick_s * sch.air_every as f64;
                let fd = self.fire.fuel.dims;
                a.fit(&self.fire, self.extent.bbox, &self.file)?;
                if let Some(drv) = &self.fire.weather {
                    // The weather stream's wind at the window's centre drives the inflow.
                    let fd = self.fire.fuel.dims;
                    let w = a.window;
                    let c = (w.j0 + w.ny / 2) * fd.nx + w.i0 + w.nx / 2;
                    let (u, v) = drv.wind_10m(c, t_next);
                    let speed = ((u * u + v * v) as f64).sqrt();
                    let from = (-(u as f64))
                        .atan2(-(v as f64))
                        .to_degrees()
                        .rem_euclid(360.0);
                    let (s0, f0) = (
                        a.params.config().inflow_speed_mps,
                        a.params.inflow_from_deg(),
                    );
                    if (speed - s0).abs() > 1e-3 || (from - f0).abs() > 1e-3 {
                        a.set_inflow(speed, from, &self.file)?;
                    }
                }
                fire_to_air(&self.fire, &self.consumed_pending, a);
                self.consumed_pending.fill(0.0);
                a.inputs.forces.clear();
                for so in &mut self.sorties {
                    let (f, p, n) = so.force_sum;
                    if n > 0 {
                        aircraft_to_air(a, fd, p / n as f64, f / n as f64, dt);
                    }
                    so.force_sum = (DVec3::ZERO, DVec3::ZERO, 0);
                }
                air::step(&mut a.state, &a.params, &a.inputs, &mut a.scratch, dt)
                    .map_err(|e| SimError::Model(format!("air: {e}")))?;
                air_to_fire(a, &mut self.fire);
                for so in &mut self.sorties {
                    so.flight.wind = match self.aircraft_wind {
                        AircraftWind::Coupled => Wind::Field(air_to_aircraft(a, fd, so.position())),
                        AircraftWind::Boundary => {
                            let v = a.ambient_wind(so.position().z - a.base_m);
                            Wind::Constant(DVec3::from_array(v))
                        }
                    };
                }
                self.wall.air_s += w0.elapsed().as_secs_f64();
            }
        } else {
            for so in &mut self.sorties {
                so.flight.wind = Wind::Constant(self.prescribed_wind);
            }
        }
        Ok(())
    }
}
