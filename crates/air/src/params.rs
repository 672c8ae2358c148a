//! Configuration, its validation, and the immutable [`Params`] derived from it once.

use crate::atmosphere::{Atmosphere, InflowProfile};
use crate::chemistry::{AirComposition, Chemistry, Species, NS};
use airattack_core::{Dims3, Terrain};
use serde::{Deserialize, Serialize};

/// A configuration or run error of the air model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AirError {
    /// A configuration value is out of range.
    #[error("air: `{field}` = {value}: {allowed}")]
    Config {
        /// The field, e.g. `cell_m`.
        field: String,
        /// The offending value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The state became non-finite (NaN or infinite) during a step.
    #[error("air: non-finite {field} after step at t = {time_s} s")]
    NonFinite {
        /// Which field.
        field: &'static str,
        /// Model time at the end of the failed step, s.
        time_s: f64,
    },
}

impl AirError {
    fn config(field: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        Self::Config {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

fn check(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), AirError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(AirError::config(
            field,
            v,
            format!("a finite number in [{lo}, {hi}]"),
        ))
    }
}

/// Which momentum equation the model solves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Eq 23 with its pressure term: a projection makes div u = 0 after every step, buoyancy
    /// is g (1 - T_amb / T) against the ambient at the same height, and the ground allows no
    /// flow through it. The physically sound model (DESIGN.md 4.2); default.
    #[default]
    Projected,
    /// The paper as written: eq 24 with grad p = 0 (no projection), eq 25 with
    /// -lambda_D rho_a + lambda_T (T - T_amb) (lambda_D = g / rho_amb(z), lambda_T = g / T_amb(z))
    /// and eq 47 taken literally (zero normal gradient of u at the ground). Kept to show what it
    /// does: the resting atmosphere falls through the ground at g.
    PaperNoProjection,
}

/// The advection scheme (the paper: semi-Lagrangian back-tracing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Advection {
    /// First-order semi-Lagrangian (Stam 1999): trace back along the velocity (second-order
    /// midpoint trace), interpolate trilinearly. Smears at about |u| a / 2 (60 m^2/s at 6 m/s
    /// on 20 m cells).
    SemiLagrangian,
    /// MacCormack correction of the semi-Lagrangian step (Selle et al. 2008): a forward and a
    /// backward trace estimate the error and remove half of it, with the result clamped to the
    /// values it was interpolated from (no new extrema). Second order; about 2.5x the cost.
    /// Not in conservation form: a one-cell push keeps about 0.77 of its impulse over a 4-s
    /// step (the `air/jet-impulse` check).
    #[default]
    MacCormack,
    /// Flux form on the staggered control volumes ([`crate::momentum`]): each box side carries
    /// the advecting velocity times the limited upwind value of the component (the scheme of
    /// `finite_volume` applied to u, v, w), in substeps of summed Courant number below 0.8, so
    /// the momentum one box loses its neighbour gains: a one-cell push keeps its impulse over
    /// a step (the back-trace keeps about 0.75 of it at the default 4-s air step). With
    /// `ScalarAdvection::SameAsVelocity` the scalars take MacCormack, and so does the velocity
    /// with `Formulation::PaperNoProjection` (no solenoidal carrier).
    ///
    /// Not the default, although it costs no more: on a grown 128 x 128 x 32 plume at the
    /// default 4-s step (`step_profile 128 N SCHEME 4 25`, four pairs alternated in one
    /// sitting on a shared 2-core machine at load 6-14) the air step took 0.60-0.93 of
    /// MacCormack's time (the back-trace's faster plume needs 5 scalar substeps where this
    /// needs 4). The reason is the `air/briggs` check: the bent-over plume's rise at 500 m
    /// falls from 0.91 to 0.78 of Briggs's (1975), below the check's band (0.86-0.96) and below
    /// Briggs's own spread (his coefficient 1.6 fits plumes spanning 1.4-2.0: 0.875-1.25 of
    /// it), so no physical reason widens the band. It is not added smoothing: in the same flux
    /// form first-order upwind side values give 0.99 and the back-traces 0.91 (MacCormack) and
    /// 0.97 (semi-Lagrangian); the unlimited Lax-Wendroff side value gives 0.93, the MC
    /// limiter 0.84 and van Leer's 0.78, and carrying by the forced instead of the projected
    /// velocity 0.83: the limiter's clipping of the velocity's extrema where the plume is 2-5
    /// cells wide lowers the lift-off. The heat carried past each plane stays within 0.2 % of
    /// the source's. In `coupled-quick` it changes the burnt area from 15.3 / 14.9 ha (with /
    /// without drops, MacCormack) to 8.7 / 8.7 ha.
    FiniteVolume,
}

impl Advection {
    /// The back-trace the scalars take when they follow the velocity's scheme
    /// (`ScalarAdvection::SameAsVelocity`): the scheme itself, MacCormack for the flux form.
    pub fn back_trace(self) -> Advection {
        match self {
            Advection::FiniteVolume => Advection::MacCormack,
            a => a,
        }
    }
}

/// How temperature and gases are advected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScalarAdvection {
    /// Flux form with limited second-order face values (see `finite_volume`): gas amounts and
    /// heat are conserved exactly. Default. (With `Formulation::PaperNoProjection` the velocity
    /// is not solenoidal and the scalars use the velocity's scheme instead.)
    #[default]
    FiniteVolume,
    /// The velocity's scheme (the paper: semi-Lagrangian back-trace). Not conservative.
    SameAsVelocity,
}

/// What the y-boundaries (south and north) are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lateral {
    /// Open: fixed ambient pressure, flow in or out as the projection decides (eq 46).
    #[default]
    Open,
    /// Free-slip walls (also a symmetry plane). Always used when ny = 1 (the paper's 2-D case).
    Slip,
}

/// How the burning fuel bed heats the air cell above it (paper eqs 37-38).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FireHeating {
    /// k of eq 37, T_air = k T. Default 0.6: the 20 m air cell above a burning crown is partly
    /// flame and partly entrained air. Flames stand one to two canopy heights high at
    /// 1000-1300 K; averaged with the entrained air over the cell this gives a mean of about
    /// 0.5-0.7 of the flame temperature.
    pub air_fire_ratio: f64,
    /// Convective share of the fuel's heat release (the rest leaves as radiation): 0.7 (wildland
    /// fires radiate 20-40 % of their heat).
    pub convective_fraction: f64,
    /// Low heat of combustion of the fuel, J/kg (DESIGN.md table: 1.86e7, wood 18-20 MJ/kg).
    pub heat_of_combustion_j_kg: f64,
    /// Cap the heat that eq 38 draws each step at the convective heat of the fuel consumed in
    /// that step. Eq 38 alone has no energy bound: a cell flushed by wind would take any amount of
    /// heat to stay at k T. Off when the input gives no fuel consumption (a prescribed fire
    /// given only by temperature).
    pub limit_to_fuel_energy: bool,
}

impl Default for FireHeating {
    fn default() -> Self {
        Self {
            air_fire_ratio: 0.6,
            convective_fraction: 0.7,
            heat_of_combustion_j_kg: 1.86e7,
            limit_to_fuel_energy: true,
        }
    }
}

/// How the eddy viscosity is set (the nu of eq 24, computed by the `turbulence` module).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum EddyViscosity {
    /// nu_t = background + (C_s a)^2 |S|.
    Smagorinsky {
        /// Smagorinsky constant C_s (0.17 for isotropic turbulence, Lilly 1967; 0.1-0.2 used in
        /// atmospheric LES).
        coefficient: f64,
        /// A floor added everywhere, m^2/s (0 by default).
        background_m2_s: f64,
    },
    /// The same value everywhere, m^2/s.
    Constant {
        /// nu, m^2/s.
        m2_s: f64,
    },
}

impl Default for EddyViscosity {
    fn default() -> Self {
        EddyViscosity::Smagorinsky {
            coefficient: 0.17,
            background_m2_s: 0.0,
        }
    }
}

/// Everything the air model is configured by. Plain data; [`Params::new`] checks it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AirConfig {
    /// Interior cells along x (east).
    pub nx: usize,
    /// Interior cells along y (north); 1 makes the paper's 2-D case.
    pub ny: usize,
    /// Interior cells along z (up).
    pub nz: usize,
    /// Cell edge a, m (cubic cells of the fire cell's size).
    pub cell_m: f64,
    /// Height of the grid's floor above sea level, m.
    pub base_m: f64,
    /// The ambient atmosphere (eqs 40-45).
    pub atmosphere: Atmosphere,
    /// The ambient air's composition.
    pub composition: AirComposition,
    /// Inflow wind speed (at the profile's reference height), m/s (paper 5.1: 6). It blows along
    /// +x (from 270 degrees, the paper's set-up) unless `Params::set_inflow` gives another
    /// direction. (The direction lives on `Params`, not here, so that existing exhaustive
    /// initialisers of this struct keep compiling.)
    pub inflow_speed_mps: f64,
    /// Vertical profile of the inflow.
    pub inflow_profile: InflowProfile,
    /// Momentum equation.
    pub formulation: Formulation,
    /// Advection scheme of the velocity (and of the scalars with `SameAsVelocity`).
    pub advection: Advection,
    /// Advection scheme of temperature and gases.
    pub scalar_advection: ScalarAdvection,
    /// Largest summed Courant number of one substep of the flux-form transport (scalars, and
    /// the velocity with `Advection::FiniteVolume`), in (0, 1]. Default 0.8
    /// ([`crate::finite_volume::COURANT_MAX`]): the limited second-order fluxes are stable up
    /// to 1; 0.8 leaves room for the speeds growing within a step. Smaller values only add
    /// substeps (the convergence study refines it).
    pub transport_courant_max: f64,
    /// Kind of the south and north boundaries.
    pub lateral: Lateral,
    /// Eddy viscosity nu of eq 24 (see `turbulence`; molecular viscosity, 1.5e-5 m^2/s, would
    /// do nothing at these cell sizes).
    pub eddy_viscosity: EddyViscosity,
    /// Turbulent Prandtl and Schmidt number: kappa_1 = kappa_2 = nu / this (eqs 31-32).
    /// 0.5 (the value FDS uses for its eddy viscosity model).
    pub turbulent_prandtl: f64,
    /// Vorticity confinement epsilon of eq 28, 1/s (f = eps a (N x omega)). Applied to the
    /// vorticity departing from the inflow profile's, so a sheared inflow is left alone.
    /// Default 0.02 1/s: per second it restores about 2 % of the velocity difference across a
    /// cell, the order of what back-traced advection smooths away per second at Courant numbers
    /// near 1 (Fedkiw, Stam & Jensen 2001 tune epsilon so; larger values feed grid-scale noise).
    pub vorticity_confinement_per_s: f64,
    /// Smoke is advected at this fraction of the air velocity (the paper: 0.8).
    pub smoke_advection_factor: f64,
    /// Heating of the air by the burning fuel bed.
    pub fire_heating: FireHeating,
    /// Combustion constants.
    pub chemistry: Chemistry,
    /// The projection stops when max |div u| a / U_ref falls below this (U_ref = max(inflow, 1
    /// m/s)).
    pub projection_tolerance: f64,
    /// Most preconditioned-CG iterations of one projection.
    pub projection_max_iterations: usize,
}

impl Default for AirConfig {
    fn default() -> Self {
        Self {
            nx: 64,
            ny: 64,
            nz: 32,
            cell_m: 20.0,
            base_m: 0.0,
            atmosphere: Atmosphere::isa(),
            composition: AirComposition::default(),
            inflow_speed_mps: 6.0,
            inflow_profile: InflowProfile::Uniform,
            formulation: Formulation::Projected,
            advection: Advection::MacCormack,
            scalar_advection: ScalarAdvection::FiniteVolume,
            transport_courant_max: crate::finite_volume::COURANT_MAX,
            lateral: Lateral::Open,
            eddy_viscosity: EddyViscosity::default(),
            turbulent_prandtl: 0.5,
            vorticity_confinement_per_s: 0.02,
            smoke_advection_factor: 0.8,
            fire_heating: FireHeating::default(),
            chemistry: Chemistry::default(),
            projection_tolerance: 1e-4,
            projection_max_iterations: 200,
        }
    }
}

/// Ambient values per z layer (padded index 0..=nz+1), the state the model departs from.
#[derive(Clone, Debug)]
pub struct Ambient {
    /// Height of the layer's cell centres above sea level, m.
    pub z_m: Vec<f64>,
    /// Temperature, K (eq 42).
    pub t_k: Vec<f32>,
    /// Pressure, Pa (eq 43).
    pub p_pa: Vec<f32>,
    /// Potential temperature, K.
    pub theta_k: Vec<f32>,
    /// Exner function: T = theta * exner.
    pub exner: Vec<f32>,
    /// Dry-air density, kg/m^3.
    pub rho_kg_m3: Vec<f32>,
    /// x-velocity of the undisturbed inflow, m/s.
    pub u_mps: Vec<f32>,
    /// y-velocity of the undisturbed inflow, m/s (zero for the default west wind).
    pub v_mps: Vec<f32>,
    /// Ambient amount of each species per cell, mol (eqs 44-45), `[species][layer]`.
    pub gas_mol: [Vec<f32>; NS],
}

/// Cell geometry: which cells are solid terrain.
#[derive(Clone, Debug)]
pub struct Geometry {
    /// 1 for fluid, 0 for solid, per padded cell. Ghost cells are fluid except the layer below
    /// the ground (pk = 0), which is solid.
    pub fluid: Vec<u8>,
    /// Index k of the lowest fluid cell of each column, `j * nx + i`.
    pub ground_k: Vec<u16>,
    /// Interior x-faces (padded index of the face's east cell) closed by terrain.
    pub closed_u: Vec<u32>,
    /// Interior y-faces closed by terrain.
    pub closed_v: Vec<u32>,
    /// Interior z-faces closed by terrain.
    pub closed_w: Vec<u32>,
    /// Padded indices of solid interior cells with their column's lowest fluid cell index.
    pub solid_cells: Vec<(u32, u32)>,
}

/// Validated, immutable parameters of the air model.
#[derive(Clone, Debug)]
pub struct Params {
    cfg: AirConfig,
    /// Direction the inflow blows from, degrees clockwise from north (270 unless
    /// `set_inflow` changed it).
    from_deg: f64,
    /// Grid dimensions.
    pub dims: Dims3,
    /// Ambient profiles per layer.
    pub ambient: Ambient,
    /// Terrain cells.
    pub geometry: Geometry,
    /// Reference density of the Boussinesq heat content rho_0 c_p theta: the ambient density in
    /// the lowest layer, kg/m^3.
    pub rho0_kg_m3: f64,
    /// Velocity scale of the divergence criterion, m/s.
    pub u_ref_mps: f64,
}

impl Params {
    /// Check `cfg` and derive the ambient profiles and geometry. `terrain`, if given, must have
    /// the grid's horizontal size and cell; cells whose centre lies below it are solid.
    pub fn new(cfg: AirConfig, terrain: Option<&Terrain>) -> Result<Self, AirError> {
        validate(&cfg)?;
        let dims = Dims3::new(cfg.nx, cfg.ny, cfg.nz);
        if let Some(t) = terrain {
            if t.dims != dims.horizontal() {
                return Err(AirError::config(
                    "terrain",
                    format!("{} x {}", t.dims.nx, t.dims.ny),
                    format!("the air grid's {} x {} cells", cfg.nx, cfg.ny),
                ));
            }
            if (t.cell_m - cfg.cell_m).abs() > 1e-9 * cfg.cell_m {
                return Err(AirError::config(
                    "terrain.cell_m",
                    t.cell_m,
                    format!("{} m", cfg.cell_m),
                ));
            }
            if t.z_m.iter().any(|z| !z.is_finite()) {
                return Err(AirError::config(
                    "terrain",
                    "non-finite height",
                    "finite heights",
                ));
            }
        }
        let ambient = ambient(&cfg, dims, DEFAULT_FROM_DEG);
        let geometry = geometry(&cfg, dims, terrain)?;
        let rho0 = ambient.rho_kg_m3[1] as f64;
        let u_ref = cfg.inflow_speed_mps.abs().max(1.0);
        Ok(Self {
            dims,
            ambient,
            geometry,
            rho0_kg_m3: rho0,
            u_ref_mps: u_ref,
            cfg,
            from_deg: DEFAULT_FROM_DEG,
        })
    }

    /// The configuration these parameters were made from.
    pub fn config(&self) -> &AirConfig {
        &self.cfg
    }

    /// Cell edge a, m.
    pub fn cell_m(&self) -> f64 {
        self.cfg.cell_m
    }

    /// True for the 2-D case (ny = 1): no flow along y.
    pub fn is_2d(&self) -> bool {
        self.cfg.ny == 1
    }

    /// True when the y-boundaries are walls.
    pub fn y_walls(&self) -> bool {
        self.is_2d() || self.cfg.lateral == Lateral::Slip
    }

    /// True when the pressure projection runs.
    pub fn projected(&self) -> bool {
        self.cfg.formulation == Formulation::Projected
    }

    /// The sides the ambient wind enters through (set by the direction alone, also in calm
    /// air, so that a calm start and a later breeze from the same quarter agree).
    pub fn inflow_sides(&self) -> InflowSides {
        InflowSides::of(wind_to_unit(self.from_deg), self.y_walls())
    }

    /// Direction the inflow blows from, degrees clockwise from north (north = +y, east = +x):
    /// 270 (a west wind along +x, the paper's set-up) unless [`Params::set_inflow`] changed it.
    pub fn inflow_from_deg(&self) -> f64 {
        self.from_deg
    }

    /// Change the inflow at run time (weather streams): speed (m/s, at the profile's reference
    /// height) and the direction it blows from (degrees clockwise from north). Recomputes the
    /// ambient u and v profiles, the inflow sides and the divergence scale; the `State` is not
    /// touched. The boundary ghost cells take the new inflow at the start of the next `step`,
    /// and the projection is rebuilt there if the set of inflow sides changed. The departure
    /// from ambient that diffusion and vorticity confinement act on is measured against the new
    /// profile from then on.
    pub fn set_inflow(&mut self, speed_mps: f64, from_deg: f64) -> Result<(), AirError> {
        let mut cfg = self.cfg.clone();
        cfg.inflow_speed_mps = speed_mps;
        validate(&cfg)?;
        check("inflow_from_deg", from_deg, -360.0, 720.0)?;
        if self.y_walls() && wind_to_unit(from_deg)[1] != 0.0 {
            return Err(AirError::config(
                "inflow_from_deg",
                from_deg,
                "90 or 270 (a wind along x) with y-walls (ny = 1 or lateral = slip)",
            ));
        }
        let (u, v) = inflow_profiles(&cfg, self.dims, from_deg);
        self.ambient.u_mps = u;
        self.ambient.v_mps = v;
        self.u_ref_mps = cfg.inflow_speed_mps.abs().max(1.0);
        self.cfg = cfg;
        self.from_deg = from_deg;
        Ok(())
    }
}

/// The inflow direction of [`Params::new`]: from the west, along +x (degrees from north).
pub const DEFAULT_FROM_DEG: f64 = 270.0;

/// Which lateral sides take the inflow: the ambient wind points into the domain through them.
/// Their normal face velocity is the inflow profile's component and their ghost cells hold the
/// ambient state (eq 46); the projection treats them as closed (Neumann). The other sides are
/// open.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct InflowSides {
    /// x = 0 (wind with an eastward component).
    pub west: bool,
    /// x = nx a (wind with a westward component).
    pub east: bool,
    /// y = 0 (wind with a northward component).
    pub south: bool,
    /// y = ny a (wind with a southward component).
    pub north: bool,
}

impl InflowSides {
    fn of(e: [f64; 2], y_walls: bool) -> Self {
        Self {
            west: e[0] > 0.0,
            east: e[0] < 0.0,
            south: !y_walls && e[1] > 0.0,
            north: !y_walls && e[1] < 0.0,
        }
    }
}

/// Unit vector (east, north) the wind blows TOWARD for a meteorological direction `from_deg`
/// (the direction it blows FROM, clockwise from north): (-sin, -cos). Multiples of 90 degrees
/// give exact components (270 gives exactly (1, 0)), and components within 1e-12 of 0 or 1 are
/// snapped, so an axis-aligned wind has no spurious cross component.
pub fn wind_to_unit(from_deg: f64) -> [f64; 2] {
    let r = from_deg.rem_euclid(360.0).to_radians();
    let snap = |x: f64| {
        if x.abs() < 1e-12 {
            0.0
        } else if (x.abs() - 1.0).abs() < 1e-12 {
            x.signum()
        } else {
            x
        }
    };
    [snap(-r.sin()), snap(-r.cos())]
}

fn validate(c: &AirConfig) -> Result<(), AirError> {
    for (f, n) in [("nx", c.nx), ("ny", c.ny), ("nz", c.nz)] {
        if !(1..=4096).contains(&n) {
            return Err(AirError::config(f, n, "an integer in [1, 4096]"));
        }
    }
    if c.nx < 3 || c.nz < 3 {
        return Err(AirError::config(
            "nx/nz",
            format!("{} / {}", c.nx, c.nz),
            "at least 3 cells",
        ));
    }
    let cells = (c.nx + 2) as u64 * (c.ny + 2) as u64 * (c.nz + 2) as u64;
    if cells > u32::MAX as u64 / 2 {
        return Err(AirError::config(
            "nx*ny*nz",
            cells,
            "at most 2^31 padded cells",
        ));
    }
    check("cell_m", c.cell_m, 0.01, 1000.0)?;
    check("base_m", c.base_m, -500.0, 9000.0)?;
    let a = &c.atmosphere;
    check(
        "atmosphere.sea_level_temperature_k",
        a.sea_level_temperature_k,
        180.0,
        340.0,
    )?;
    check(
        "atmosphere.sea_level_pressure_pa",
        a.sea_level_pressure_pa,
        5.0e4,
        1.2e5,
    )?;
    check("atmosphere.lapse_rate_k_m", a.lapse_rate_k_m, 0.0, 0.0098)?;
    let top = c.base_m + (c.nz as f64 + 1.0) * c.cell_m;
    if a.temperature_k(top) < 150.0 || top > 11_000.0 {
        return Err(AirError::config(
            "nz * cell_m",
            top,
            "a domain top below 11 km (the troposphere of eq 42)",
        ));
    }
    let m = &c.composition;
    for (f, v) in [
        ("composition.o2", m.o2),
        ("composition.co2", m.co2),
        ("composition.inert", m.inert),
    ] {
        check(f, v, 0.0, 1.0)?;
    }
    let sum = m.o2 + m.co2 + m.inert;
    if (sum - 1.0).abs() > 1e-3 {
        return Err(AirError::config(
            "composition",
            sum,
            "mole fractions that sum to 1 (+-0.001)",
        ));
    }
    check("inflow_speed_mps", c.inflow_speed_mps, 0.0, 60.0)?;
    match c.inflow_profile {
        InflowProfile::Uniform => {}
        InflowProfile::LogLaw {
            roughness_m,
            reference_height_m,
        } => {
            check("inflow_profile.roughness_m", roughness_m, 1e-4, 5.0)?;
            check(
                "inflow_profile.reference_height_m",
                reference_height_m,
                roughness_m * 1.01,
                500.0,
            )?;
            if 0.5 * c.cell_m <= roughness_m {
                return Err(AirError::config(
                    "inflow_profile.roughness_m",
                    roughness_m,
                    "below half a cell (the lowest cell centre), where the log law is defined",
                ));
            }
        }
        InflowProfile::PowerLaw {
            exponent,
            reference_height_m,
        } => {
            check("inflow_profile.exponent", exponent, 0.0, 1.0)?;
            check(
                "inflow_profile.reference_height_m",
                reference_height_m,
                0.1,
                500.0,
            )?;
        }
    }
    match c.eddy_viscosity {
        EddyViscosity::Smagorinsky {
            coefficient,
            background_m2_s,
        } => {
            check("eddy_viscosity.coefficient", coefficient, 0.0, 1.0)?;
            check(
                "eddy_viscosity.background_m2_s",
                background_m2_s,
                0.0,
                1.0e4,
            )?;
        }
        EddyViscosity::Constant { m2_s } => check("eddy_viscosity.m2_s", m2_s, 0.0, 1.0e4)?,
    }
    check("turbulent_prandtl", c.turbulent_prandtl, 0.1, 10.0)?;
    check("transport_courant_max", c.transport_courant_max, 0.05, 1.0)?;
    check(
        "vorticity_confinement_per_s",
        c.vorticity_confinement_per_s,
        0.0,
        10.0,
    )?;
    check("smoke_advection_factor", c.smoke_advection_factor, 0.0, 1.0)?;
    let h = &c.fire_heating;
    check("fire_heating.air_fire_ratio", h.air_fire_ratio, 0.0, 1.0)?;
    check(
        "fire_heating.convective_fraction",
        h.convective_fraction,
        0.0,
        1.0,
    )?;
    check(
        "fire_heating.heat_of_combustion_j_kg",
        h.heat_of_combustion_j_kg,
        1.0e6,
        5.0e7,
    )?;
    let ch = &c.chemistry;
    check(
        "chemistry.fuel_ignition_k",
        ch.fuel_ignition_k,
        300.0,
        1500.0,
    )?;
    check(
        "chemistry.combustion_temperature_k",
        ch.combustion_temperature_k,
        ch.fuel_ignition_k + 1.0,
        3000.0,
    )?;
    check(
        "chemistry.smoke_max_per_carbon",
        ch.smoke_max_per_carbon,
        0.0,
        0.6,
    )?;
    // Keeps at least 0.4 of the fuel's carbon free, enough to bind its hydrogen (H/C = 1.52,
    // so H/4 = 0.38 C) even without oxygen: see `Chemistry::burn_wood`.
    check(
        "chemistry.methane_per_carbon",
        ch.methane_per_carbon,
        0.0,
        0.6 - ch.smoke_max_per_carbon,
    )?;
    check(
        "chemistry.methane_ignition_k",
        ch.methane_ignition_k,
        300.0,
        3000.0,
    )?;
    check("chemistry.co_ignition_k", ch.co_ignition_k, 300.0, 3000.0)?;
    check("chemistry.co_heat_j_mol", ch.co_heat_j_mol, 0.0, 1.0e6)?;
    check(
        "chemistry.methane_heat_j_mol",
        ch.methane_heat_j_mol,
        0.0,
        2.0e6,
    )?;
    check("projection_tolerance", c.projection_tolerance, 1e-9, 0.1)?;
    if !(1..=10_000).contains(&c.projection_max_iterations) {
        return Err(AirError::config(
            "projection_max_iterations",
            c.projection_max_iterations,
            "an integer in [1, 10000]",
        ));
    }
    Ok(())
}

fn ambient(c: &AirConfig, d: Dims3, from_deg: f64) -> Ambient {
    let n = d.nz + 2;
    let atm = &c.atmosphere;
    let vol = c.cell_m.powi(3);
    let mut amb = Ambient {
        z_m: Vec::with_capacity(n),
        t_k: Vec::with_capacity(n),
        p_pa: Vec::with_capacity(n),
        theta_k: Vec::with_capacity(n),
        exner: Vec::with_capacity(n),
        rho_kg_m3: Vec::with_capacity(n),
        u_mps: Vec::new(),
        v_mps: Vec::new(),
        gas_mol: std::array::from_fn(|_| Vec::with_capacity(n)),
    };
    (amb.u_mps, amb.v_mps) = inflow_profiles(c, d, from_deg);
    for pk in 0..n {
        let z_agl_true = (pk as f64 - 0.5) * c.cell_m;
        let z = c.base_m + z_agl_true;
        amb.z_m.push(z);
        amb.t_k.push(atm.temperature_k(z) as f32);
        amb.p_pa.push(atm.pressure_pa(z) as f32);
        amb.theta_k.push(atm.potential_temperature_k(z) as f32);
        amb.exner.push(atm.exner(z) as f32);
        amb.rho_kg_m3.push(atm.density_kg_m3(z) as f32);
        // eq 44-45: n_a = n_std (T / T_std)^(gM/(R L_T) - 1), n_std = p_std V / (R T_std).
        let n_std = atm.sea_level_pressure_pa * vol
            / (airattack_core::consts::R_GAS * atm.sea_level_temperature_k);
        let gas = c.composition.gas(n_std * atm.amount_ratio(z));
        for s in Species::ALL {
            amb.gas_mol[s.index()].push(gas[s.index()] as f32);
        }
    }
    amb
}

/// The ambient inflow's x- and y-velocity per layer (padded index 0..=nz+1): the profile's
/// speed along the direction of `wind_to_unit`.
fn inflow_profiles(c: &AirConfig, d: Dims3, from_deg: f64) -> (Vec<f32>, Vec<f32>) {
    let e = wind_to_unit(from_deg);
    (0..d.nz + 2)
        .map(|pk| {
            // The ghost layer below the ground mirrors the lowest layer's speed (free slip).
            let z_agl = (pk.max(1) as f64 - 0.5) * c.cell_m;
            let sp = c
                .inflow_profile
                .speed_mps(c.inflow_speed_mps, z_agl.max(0.0));
            ((sp * e[0]) as f32, (sp * e[1]) as f32)
        })
        .unzip()
}

fn geometry(c: &AirConfig, d: Dims3, terrain: Option<&Terrain>) -> Result<Geometry, AirError> {
    let mut fluid = vec![1u8; d.len()];
    for f in &mut fluid[..d.sz()] {
        *f = 0; // below the ground
    }
    let mut ground_k = vec![0u16; d.nx * d.ny];
    if let Some(t) = terrain {
        for j in 0..d.ny {
            for i in 0..d.nx {
                let h = t.height(i, j) as f64 - c.base_m;
                // Solid where the cell centre lies below the terrain surface.
                let ks = ((h / c.cell_m) - 0.5).ceil().max(0.0) as usize;
                if ks >= d.nz {
                    return Err(AirError::config(
                        "terrain",
                        format!("{} m at cell ({i}, {j})", t.height(i, j)),
                        format!(
                            "terrain below the domain top {} m",
                            c.base_m + d.nz as f64 * c.cell_m
                        ),
                    ));
                }
                ground_k[j * d.nx + i] = ks as u16;
                for k in 0..ks {
                    fluid[d.idx(i, j, k)] = 0;
                }
            }
        }
        // Columns of the ghost ring follow their nearest interior column, so the boundary
        // values next to terrain are terrain too.
        for pk in 1..=d.nz {
            for pj in 0..d.ny + 2 {
                for pi in 0..d.nx + 2 {
                    let ghost = pi == 0 || pj == 0 || pi == d.nx + 1 || pj == d.ny + 1;
                    if ghost {
                        let (ci, cj) = (pi.clamp(1, d.nx), pj.clamp(1, d.ny));
                        fluid[d.pidx(pi, pj, pk)] = fluid[d.pidx(ci, cj, pk)];
                    }
                }
            }
        }
    }
    let mut g = Geometry {
        fluid,
        ground_k,
        closed_u: Vec::new(),
        closed_v: Vec::new(),
        closed_w: Vec::new(),
        solid_cells: Vec::new(),
    };
    for pk in 1..=d.nz {
        for pj in 1..=d.ny {
            for pi in 1..=d.nx {
                let c0 = d.pidx(pi, pj, pk);
                let solid = g.fluid[c0] == 0;
                if solid {
                    let gk = g.ground_k[(pj - 1) * d.nx + pi - 1] as usize;
                    g.solid_cells
                        .push((c0 as u32, d.idx(pi - 1, pj - 1, gk) as u32));
                }
                // Faces on the west, south and bottom of this cell (and the far side of the last
                // cell) that touch a solid cell are closed.
                let west_closed = solid || g.fluid[c0 - 1] == 0;
                if west_closed && pi > 1 {
                    g.closed_u.push(c0 as u32);
                }
                if pi == d.nx && solid {
                    g.closed_u.push((c0 + 1) as u32);
                }
                if (solid || g.fluid[c0 - d.sy()] == 0) && pj > 1 {
                    g.closed_v.push(c0 as u32);
                }
                if pj == d.ny && solid {
                    g.closed_v.push((c0 + d.sy()) as u32);
                }
                if (solid || g.fluid[c0 - d.sz()] == 0) && pk > 1 {
                    g.closed_w.push(c0 as u32);
                }
            }
        }
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use airattack_core::{terrain::TerrainShape, Dims2};

    #[test]
    fn default_config_is_valid_and_bad_values_are_named() {
        assert!(Params::new(AirConfig::default(), None).is_ok());
        let bad = AirConfig {
            cell_m: -3.0,
            ..AirConfig::default()
        };
        match Params::new(bad, None) {
            Err(AirError::Config { field, .. }) => assert_eq!(field, "cell_m"),
            other => panic!("{other:?}"),
        }
        let bad = AirConfig {
            smoke_advection_factor: f64::NAN,
            ..AirConfig::default()
        };
        assert!(Params::new(bad, None).is_err());
        let bad = AirConfig {
            nz: 2000,
            cell_m: 20.0,
            ..AirConfig::default()
        };
        assert!(Params::new(bad, None).is_err());
    }

    #[test]
    fn ambient_amounts_follow_eq45_and_the_composition() {
        let cfg = AirConfig {
            nx: 4,
            ny: 4,
            nz: 10,
            cell_m: 20.0,
            ..AirConfig::default()
        };
        let p = Params::new(cfg.clone(), None).unwrap();
        let a = &p.ambient;
        let tot = |pk: usize| -> f64 { (0..NS).map(|s| a.gas_mol[s][pk] as f64).sum() };
        for pk in [1, 5, 10] {
            let z = a.z_m[pk];
            let want = cfg.atmosphere.molar_density_mol_m3(z) * 8000.0;
            assert!((tot(pk) / want - 1.0).abs() < 1e-6);
            assert!((a.gas_mol[Species::O2.index()][pk] as f64 / tot(pk) - 0.21).abs() < 1e-6);
        }
        assert!(tot(10) < tot(1));
    }

    #[test]
    fn terrain_makes_solid_cells_and_closes_their_faces() {
        let cfg = AirConfig {
            nx: 6,
            ny: 5,
            nz: 8,
            cell_m: 10.0,
            ..AirConfig::default()
        };
        let mut h = vec![0.0f32; 30];
        h[2 * 6 + 3] = 26.0; // centres at 5, 15, 25 m: three solid cells
        let t = Terrain::from_rows(Dims2::new(6, 5), 10.0, &h);
        let p = Params::new(cfg, Some(&t)).unwrap();
        let d = p.dims;
        let g = &p.geometry;
        assert_eq!(g.ground_k[2 * 6 + 3], 3);
        assert_eq!(g.fluid[d.idx(3, 2, 2)], 0);
        assert_eq!(g.fluid[d.idx(3, 2, 3)], 1);
        assert_eq!(g.solid_cells.len(), 3);
        // The w-face on top of the column is closed, the one above it is open.
        assert!(g.closed_w.contains(&(d.idx(3, 2, 3) as u32)));
        assert!(!g.closed_w.contains(&(d.idx(3, 2, 4) as u32)));
        assert!(g.closed_u.contains(&(d.idx(3, 2, 0) as u32)));
        assert!(g.closed_u.contains(&(d.idx(4, 2, 0) as u32)));
        let hill = Terrain::synthetic(
            Dims2::new(6, 5),
            10.0,
            &TerrainShape::Flat { base_m: 500.0 },
        );
        let cfg = AirConfig {
            nx: 6,
            ny: 5,
            nz: 8,
            cell_m: 10.0,
            ..AirConfig::default()
        };
        assert!(
            Params::new(cfg, Some(&hill)).is_err(),
            "terrain above the top"
        );
    }
}
