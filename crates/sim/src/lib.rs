//! Scenarios, the run drivers and (later) the coupler of airattack.
//!
//! `scenario` parses and checks TOML scenarios; each `*_run` module turns a scenario into model
//! states and runs it, writing its outputs. Only this crate knows that the models meet.

pub mod air_run;
pub mod air_window;
pub mod aircraft_run;
pub mod coupled;
pub mod coupled_run;
pub mod drop_plan;
pub mod error;
pub mod fire_run;
pub mod fuel_models;
pub mod landscape;
pub mod scenario;
pub mod weather;
pub mod wind_compare;

pub use error::SimError;
pub use scenario::Scenario;

use std::path::Path;

/// Run a loaded scenario, writing its outputs into `out` and reporting progress as a fraction.
/// `file` names the scenario in errors. Returns the run summary (also written as summary.json).
pub fn run(
    s: &Scenario,
    file: &str,
    out: &Path,
    progress: &mut dyn FnMut(f64),
) -> Result<serde_json::Value, SimError> {
    std::fs::create_dir_all(out).map_err(|source| airattack_io::IoError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    if (s.fuel.is_some() || s.landscape.is_some())
        && (s.atmosphere.is_some() || !s.aircraft.is_empty())
    {
        return coupled_run::run_coupled(s, file, out, progress);
    }
    if s.fuel.is_some() || s.landscape.is_some() {
        return fire_run::run_fire(s, file, out, progress);
    }
    if let Some(v) = &s.air {
        let a: air_run::AirScenario =
            v.clone()
                .try_into()
                .map_err(|e: toml::de::Error| SimError::Parse {
                    file: file.to_string(),
                    message: format!("[air]: {e}"),
                })?;
        a.check(file)?;
        return air_run::run(&a, out, progress);
    }
    if let Some(v) = &s.flight {
        let f = aircraft_run::FlightScenario::from_value(v, file)?;
        return aircraft_run::run_named(&f, &s.name, file, out, progress);
    }
    Err(SimError::config(
        file,
        "fuel",
        "(missing)",
        "a scenario needs [fuel] and [[ignition]], an [air] or a [flight] table",
    ))
}
