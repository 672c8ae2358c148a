//! The `[air]` table of an air-only scenario (the fire-scene air model above a prescribed burning
//! band, paper 5.1) and the air-model switches ([`AirModelOptions`]) shared with the coupled
//! `[atmosphere]`.

use crate::error::{check_range, SimError};
use airattack_air::{
    self as air, AirComposition, AirConfig, Atmosphere, Chemistry, EddyViscosity, FireHeating,
    Formulation, InflowProfile, Lateral, Params,
};
use serde::{Deserialize, Serialize};

fn default_dt() -> f64 {
    1.0
}
fn default_inflow() -> f64 {
    6.0
}

/// The `[air]` table of a scenario file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AirScenario {
    /// Cells along x (downwind).
    pub nx: usize,
    /// Cells along y; 1 is the paper's 2-D case.
    pub ny: usize,
    /// Cells along z (up).
    pub nz: usize,
    /// Cell edge, m.
    pub cell_m: f64,
    /// Air step, s.
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Inflow speed along +x, m/s (paper 5.1: 6).
    #[serde(default = "default_inflow")]
    pub inflow_speed_mps: f64,
    /// Inflow profile (default uniform, the paper's).
    #[serde(default = "default_profile")]
    pub inflow_profile: InflowProfile,
    /// Ambient atmosphere (default ISA; paper 5.1 has 298.15 K at sea level).
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Ambient air composition (mole fractions).
    #[serde(default)]
    pub composition: AirComposition,
    /// Height of the grid floor above sea level, m.
    #[serde(default)]
    pub base_m: f64,
    /// The prescribed burning band.
    #[serde(default)]
    pub fire: Option<FireBand>,
    /// Times at which the slice pictures are drawn, s (the end is always drawn).
    #[serde(default)]
    pub output_times_s: Vec<f64>,
    /// Interval of the time-series rows, s (default: every 10 steps).
    #[serde(default)]
    pub timeseries_every_s: Option<f64>,
    /// Also write `air_fields_*.nc` every this many air steps (default: only at the output
    /// times and the end).
    #[serde(default)]
    pub fields_every_steps: Option<usize>,
    /// y of the pictured x-z slice, m from the south edge (default the middle).
    #[serde(default)]
    pub slice_y_m: Option<f64>,
    /// Model options (all optional).
    #[serde(default)]
    pub model: AirModelOptions,
}

fn default_profile() -> InflowProfile {
    InflowProfile::Uniform
}

/// Model switches of an air-only run; each defaults to `airattack_air::AirConfig`'s value.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AirModelOptions {
    /// Momentum equation (`projected` or `paper_no_projection`).
    pub formulation: Formulation,
    /// Velocity advection (`mac_cormack`, `finite_volume`: the momentum-conserving flux form, or
    /// `semi_lagrangian`).
    pub advection: air::Advection,
    /// Scalar advection (`finite_volume` or `same_as_velocity`).
    pub scalar_advection: air::ScalarAdvection,
    /// Largest summed Courant number of a flux-form transport substep, in [0.05, 1].
    pub transport_courant_max: f64,
    /// South/north boundaries in 3-D (`open` or `slip`).
    pub lateral: Lateral,
    /// Eddy viscosity.
    pub eddy_viscosity: EddyViscosity,
    /// Turbulent Prandtl/Schmidt number.
    pub turbulent_prandtl: f64,
    /// Vorticity confinement epsilon, 1/s.
    pub vorticity_confinement_per_s: f64,
    /// Smoke advection factor (the paper: 0.8).
    pub smoke_advection_factor: f64,
    /// Fire heating (eqs 37-38).
    pub fire_heating: FireHeating,
    /// Combustion constants.
    pub chemistry: Chemistry,
    /// Projection tolerance (max |div u| a / U).
    pub projection_tolerance: f64,
    /// Most PCG iterations per projection.
    pub projection_max_iterations: usize,
}

impl Default for AirModelOptions {
    fn default() -> Self {
        let c = AirConfig::default();
        Self {
            formulation: c.formulation,
            advection: c.advection,
            scalar_advection: c.scalar_advection,
            transport_courant_max: c.transport_courant_max,
            lateral: c.lateral,
            eddy_viscosity: c.eddy_viscosity,
            turbulent_prandtl: c.turbulent_prandtl,
            vorticity_confinement_per_s: c.vorticity_confinement_per_s,
            smoke_advection_factor: c.smoke_advection_factor,
            fire_heating: c.fire_heating,
            chemistry: c.chemistry,
            projection_tolerance: c.projection_tolerance,
            projection_max_iterations: c.projection_max_iterations,
        }
    }
}

/// How the temperature varies across the band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BandProfile {
    /// Lowest at the band's upwind and downwind edges, highest in its middle.
    #[default]
    Peak,
    /// The highest temperature everywhere.
    Uniform,
    /// Rising from the lowest at the upwind edge to the highest at the downwind edge.
    Ramp,
}

/// A prescribed burning band across the wind (paper 5.1: a constant burning area).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FireBand {
    /// Upwind edge, m from the west boundary (cells whose centre lies in [x0, x1) burn).
    pub x0_m: f64,
    /// Downwind edge, m.
    pub x1_m: f64,
    /// South edge, m (default 0).
    #[serde(default)]
    pub y0_m: Option<f64>,
    /// North edge, m (default the domain's).
    #[serde(default)]
    pub y1_m: Option<f64>,
    /// Lowest fire temperature, K (paper 5.1: 598.15).
    #[serde(default = "default_tmin")]
    pub temperature_min_k: f64,
    /// Highest fire temperature, K (paper 5.1: 1398.15).
    #[serde(default = "default_tmax")]
    pub temperature_max_k: f64,
    /// Temperature profile across the band.
    #[serde(default)]
    pub profile: BandProfile,
    /// Carbon burnt per burning cell, mol/s (paper 5.1: 20,000). The wood's O, H and N come with
    /// it (47/46/6/1 % by mass).
    #[serde(default)]
    pub carbon_mol_s_per_cell: Option<f64>,
    /// Or: dry fuel consumed, kg/(m^2 s).
    #[serde(default)]
    pub fuel_kg_m2_s: Option<f64>,
    /// Extra convective heat flux, W/m^2 (default 0).
    #[serde(default)]
    pub heat_flux_w_m2: f64,
    /// Ignition time, s.
    #[serde(default)]
    pub start_s: f64,
    /// Extinction time, s (default: burns to the end).
    #[serde(default)]
    pub end_s: Option<f64>,
}

fn default_tmin() -> f64 {
    598.15
}
fn default_tmax() -> f64 {
    1398.15
}

impl AirScenario {
    /// Range-check every number; errors name the file, the field, the value and what is allowed.
    pub fn check(&self, file: &str) -> Result<(), SimError> {
        for (f, n, hi) in [
            ("air.nx", self.nx, 4096),
            ("air.ny", self.ny, 4096),
            ("air.nz", self.nz, 1024),
        ] {
            let lo = if f == "air.ny" { 1 } else { 3 };
            if !(lo..=hi).contains(&n) {
                return Err(SimError::config(
                    file,
                    f,
                    n,
                    format!("an integer in [{lo}, {hi}]"),
                ));
            }
        }
        let cells = self.nx as f64 * self.ny as f64 * self.nz as f64;
        if cells > 5.0e7 {
            return Err(SimError::config(
                file,
                "air.nx*ny*nz",
                cells,
                "at most 5e7 cells",
            ));
        }
        check_range(file, "air.cell_m", self.cell_m, 0.1, 1000.0)?;
        check_range(file, "air.dt_s", self.dt_s, 1e-3, 600.0)?;
        check_range(
            file,
            "air.duration_s",
            self.duration_s,
            self.dt_s,
            7.0 * 86400.0,
        )?;
        if self.duration_s / self.dt_s > 1.0e7 {
            return Err(SimError::config(
                file,
                "air.duration_s",
                self.duration_s,
                "at most 1e7 steps of dt_s",
            ));
        }
        check_range(
            file,
            "air.inflow_speed_mps",
            self.inflow_speed_mps,
            0.0,
            60.0,
        )?;
        check_range(file, "air.base_m", self.base_m, -500.0, 9000.0)?;
        for (k, t) in self.output_times_s.iter().enumerate() {
            check_range(
                file,
                &format!("air.output_times_s[{k}]"),
                *t,
                0.0,
                self.duration_s,
            )?;
        }
        if let Some(n) = self.fields_every_steps {
            check_fields_every(file, "air.fields_every_steps", n)?;
        }
        if let Some(e) = self.timeseries_every_s {
            check_range(
                file,
                "air.timeseries_every_s",
                e,
                self.dt_s,
                self.duration_s.max(self.dt_s),
            )?;
        }
        let (lx, ly) = (self.nx as f64 * self.cell_m, self.ny as f64 * self.cell_m);
        if let Some(y) = self.slice_y_m {
            check_range(file, "air.slice_y_m", y, 0.0, ly)?;
        }
        if let Some(f) = &self.fire {
            check_range(file, "air.fire.x0_m", f.x0_m, 0.0, lx)?;
            check_range(file, "air.fire.x1_m", f.x1_m, f.x0_m, lx)?;
            if let Some(y) = f.y0_m {
                check_range(file, "air.fire.y0_m", y, 0.0, ly)?;
            }
            if let Some(y) = f.y1_m {
                check_range(file, "air.fire.y1_m", y, f.y0_m.unwrap_or(0.0), ly)?;
            }
            check_range(
                file,
                "air.fire.temperature_min_k",
                f.temperature_min_k,
                250.0,
                2500.0,
            )?;
            check_range(
                file,
                "air.fire.temperature_max_k",
                f.temperature_max_k,
                f.temperature_min_k,
                2500.0,
            )?;
            if f.carbon_mol_s_per_cell.is_some() && f.fuel_kg_m2_s.is_some() {
                return Err(SimError::config(
                    file,
                    "air.fire.fuel_kg_m2_s",
                    "both given",
                    "either carbon_mol_s_per_cell or fuel_kg_m2_s",
                ));
            }
            if let Some(c) = f.carbon_mol_s_per_cell {
                check_range(file, "air.fire.carbon_mol_s_per_cell", c, 0.0, 1.0e7)?;
            }
            if let Some(q) = f.fuel_kg_m2_s {
                check_range(file, "air.fire.fuel_kg_m2_s", q, 0.0, 100.0)?;
            }
            check_range(
                file,
                "air.fire.heat_flux_w_m2",
                f.heat_flux_w_m2,
                0.0,
                1.0e7,
            )?;
            check_range(file, "air.fire.start_s", f.start_s, 0.0, self.duration_s)?;
            if let Some(e) = f.end_s {
                check_range(file, "air.fire.end_s", e, f.start_s, 1e12)?;
            }
        }
        // Everything else (model options, atmosphere, composition) is checked by the model.
        Params::new(self.config(), None)
            .map(|_| ())
            .map_err(|e| match e {
                air::AirError::Config {
                    field,
                    value,
                    allowed,
                } => SimError::config(file, &format!("air.{field}"), value, allowed),
                other => SimError::Model(other.to_string()),
            })
    }

    /// The model configuration of this scenario.
    pub fn config(&self) -> AirConfig {
        self.model.apply(AirConfig {
            nx: self.nx,
            ny: self.ny,
            nz: self.nz,
            cell_m: self.cell_m,
            base_m: self.base_m,
            atmosphere: self.atmosphere,
            composition: self.composition,
            inflow_speed_mps: self.inflow_speed_mps,
            inflow_profile: self.inflow_profile,
            ..AirConfig::default()
        })
    }
}

impl AirModelOptions {
    /// `c` with these switches.
    pub fn apply(&self, c: AirConfig) -> AirConfig {
        AirConfig {
            formulation: self.formulation,
            advection: self.advection,
            scalar_advection: self.scalar_advection,
            transport_courant_max: self.transport_courant_max,
            lateral: self.lateral,
            eddy_viscosity: self.eddy_viscosity,
            turbulent_prandtl: self.turbulent_prandtl,
            vorticity_confinement_per_s: self.vorticity_confinement_per_s,
            smoke_advection_factor: self.smoke_advection_factor,
            fire_heating: self.fire_heating,
            chemistry: self.chemistry,
            projection_tolerance: self.projection_tolerance,
            projection_max_iterations: self.projection_max_iterations,
            ..c
        }
    }
}

/// Most air steps between two `air_fields_*.nc` files (`fields_every_steps`).
pub const MAX_FIELDS_EVERY_STEPS: usize = 1_000_000;

/// Check a `fields_every_steps` value: a whole number of air steps in [1, 1000000].
pub fn check_fields_every(file: &str, field: &str, n: usize) -> Result<(), SimError> {
    if (1..=MAX_FIELDS_EVERY_STEPS).contains(&n) {
        Ok(())
    } else {
        Err(SimError::config(
            file,
            field,
            n,
            format!("a whole number of air steps in [1, {MAX_FIELDS_EVERY_STEPS}] (leave it out for no extra files)"),
        ))
    }
}
