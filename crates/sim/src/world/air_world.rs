//! The air world: the air model (paper 3.2) with its parameters, state, scratch and inputs over
//! its window of the fire grid, the air floor, and the inflow set from the scenario's wind or
//! weather stream ([`AirWorld::set_inflow`], the one place the inflow is set).

use crate::error::SimError;
use crate::landscape::weather::WeatherDriver;
use crate::scenario::coupled::AtmosphereSpec;
use crate::scenario::coupled::FireWindSpec;
use crate::scenario::coupled::WindowSpec;
use crate::world::fire_world::FireWorld;
use crate::world::window::CellBox;
use crate::world::window::Window;
use airattack_air as air;
use airattack_core::Terrain;
use glam::DVec3;

/// The air model with its buffers, over its window of the fire grid ([`crate::world::window`]).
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
    /// The wind the fire's spread law takes from this air.
    pub fire_wind: FireWindSpec,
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
            atmosphere: spec.ambient,
            composition: spec.composition,
            inflow_profile: spec.inflow_profile,
            ..spec.model.apply(air::AirConfig::default())
        };
        let to = (from_deg + 180.0).to_radians();
        let wind_to = (to.sin(), to.cos());
        let window = crate::world::window::next(
            crate::world::window::around(bbox, &spec.window, 1.5, wind_to, cfg.cell_m, d.nx, d.ny),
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
            fire_wind: spec.fire_wind.clone(),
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
        let w = crate::world::window::next(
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
        crate::world::window::embed(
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
    pub(crate) fn local(&self, pos: DVec3) -> [f64; 3] {
        let c = self.params.cell_m();
        [
            pos.x - self.window.i0 as f64 * c,
            pos.y - self.window.j0 as f64 * c,
            pos.z - self.base_m,
        ]
    }

    /// True if the window-frame point lies at least a cell inside the window's edges (where the
    /// air model's values are its own, not the boundary's); always true on the whole grid.
    pub(crate) fn inside(&self, rel: [f64; 3], fire_dims: airattack_core::Dims2) -> bool {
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

    /// Set the inflow from the weather stream `drv` at time `t`: its 10-m wind at the window's
    /// centre (fire grid `fd`) drives the inflow, changed only when it moved by more than 1 mm/s
    /// or 1e-3 degree.
    pub fn follow_weather(
        &mut self,
        drv: &WeatherDriver,
        fd: airattack_core::Dims2,
        t: f64,
        file: &str,
    ) -> Result<(), SimError> {
        let w = self.window;
        let c = (w.j0 + w.ny / 2) * fd.nx + w.i0 + w.nx / 2;
        let (u, v) = drv.wind_10m(c, t);
        let speed = ((u * u + v * v) as f64).sqrt();
        let from = (-(u as f64))
            .atan2(-(v as f64))
            .to_degrees()
            .rem_euclid(360.0);
        let (s0, f0) = (
            self.params.config().inflow_speed_mps,
            self.params.inflow_from_deg(),
        );
        if (speed - s0).abs() > 1e-3 || (from - f0).abs() > 1e-3 {
            self.set_inflow(speed, from, file)?;
        }
        Ok(())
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
