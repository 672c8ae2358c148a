//! Coupled check cases: the fire in the air model's wind against what its spread law was
//! calibrated on.

use crate::coupler::World;
use crate::error::SimError;
use crate::scenario::coupled::FireWindMode;
use crate::scenario::Scenario;
use airattack_core::validate::{CaseOutcome, Check};
use airattack_fire::factors::cruz_2005_cros;
use airattack_fire::validation::{CALIBRATION_CBD_KG_M3, CALIBRATION_EFFM_PCT};

/// Open 10-m wind of the coupled Cruz case, km/h: the middle of the 10-40 km/h range over
/// which the crown bed is calibrated on Cruz et al. (2005).
pub const CRUZ_COUPLED_U10_KMH: f64 = 20.0;

/// Band of the coupled head rate around Cruz et al. (2005): +-35 %, the band operational
/// studies use for rate of spread (Cruz & Alexander 2013).
pub const CRUZ_COUPLED_BAND: f64 = 0.35;

/// Times between which the head rate is measured, s: after the line fire has built up its
/// plume (the first 500 s) and before the head nears the window's downwind margin.
const ROS_WINDOW_S: (f64, f64) = (500.0, 1300.0);

/// A line fire in the calibration crown bed (`airattack_fire::validation::crown_fuel`) on flat
/// ground: 120 x 50 cells of 20 m, a 500-m ignition line across a west wind of `u10_kmh`, run
/// for 1400 s; with `[atmosphere]` (16 layers of 20 m, 4-s step, the fire wind `mode`) or
/// without (the prescribed wind).
pub fn cruz_line_fire_scenario(u10_kmh: f64, mode: Option<FireWindMode>) -> String {
    let mut s = format!(
        r#"name = "coupled-crown-cruz"
description = "A crown line fire at the Cruz calibration point in the coupled air"
[domain]
nx = 120
ny = 50
cell_m = 20.0
center_lat_deg = 28.6
center_lon_deg = 102.0
[terrain]
kind = "flat"
base_m = 1800.0
[fuel]
thickness_m = 15.0
load_kg_m2 = 3.0
moisture = 0.9
heat_j_kg = 1.86e7
[fire]
spotting = false
[wind]
speed_10m_mps = {}
from_deg = 270.0
[run]
duration_s = 1400.0
fire_dt_s = 2.0
series_dt_s = 60.0
"#,
        u10_kmh / 3.6
    );
    for y in (250..=750).step_by(20) {
        s.push_str(&format!("[[ignition]]\nx_m = 250.0\ny_m = {y}.0\n"));
    }
    if let Some(m) = mode {
        let m = match m {
            FireWindMode::Averaged => "averaged",
            FireWindMode::Resolved => "resolved",
            FireWindMode::Ambient => "ambient",
        };
        s.push_str(&format!(
            "[atmosphere]\nnz = 16\nair_dt_s = 4.0\n[atmosphere.fire_wind]\nmode = \"{m}\"\n"
        ));
    }
    s
}

/// The head's mean position along +x over the middle ten rows at time `t_s`: the east edge of
/// the easternmost cell each row has reached, m from the west edge.
pub fn head_x_m(w: &World, t_s: f64) -> f64 {
    let d = w.fire.fuel.dims;
    let a = w.fire.fuel.cell_m as f64;
    let rows = d.ny / 2 - 5..d.ny / 2 + 5;
    let n = rows.len() as f64;
    rows.map(|j| {
        (0..d.nx)
            .rev()
            .find(|&i| (w.fire.state.arrival_s[d.idx(i, j)] as f64) <= t_s)
            .map_or(0.0, |i| (i + 1) as f64 * a)
    })
    .sum::<f64>()
        / n
}

/// Run `text` to its end; the head rate over [`ROS_WINDOW_S`], m/min.
pub fn line_fire_head_ros_m_min(text: &str) -> Result<f64, SimError> {
    let s = Scenario::from_toml(text, "coupled-crown-cruz")?;
    let mut w = World::new(&s, "coupled-crown-cruz")?;
    let end = s.run.as_ref().map_or(0.0, |r| r.duration_s);
    while w.t_s() < end - 1e-9 {
        w.tick()?;
    }
    let (t0, t1) = ROS_WINDOW_S;
    Ok((head_x_m(&w, t1) - head_x_m(&w, t0)) / (t1 - t0) * 60.0)
}

/// `sim/coupled-crown-cruz`: the crown line fire in the coupled air with the default fire wind
/// (`[atmosphere.fire_wind]`) against Cruz et al. (2005) at the calibration stand, and the
/// same fire fed the resolved wind (the paper's coupling) reported beside it.
pub fn case_coupled_crown_cruz() -> CaseOutcome {
    let u = CRUZ_COUPLED_U10_KMH;
    let want = cruz_2005_cros(u, CALIBRATION_CBD_KG_M3, CALIBRATION_EFFM_PCT);
    let run = |m| line_fire_head_ros_m_min(&cruz_line_fire_scenario(u, m)).unwrap_or(f64::NAN);
    let coupled = run(Some(FireWindMode::default()));
    let resolved = run(Some(FireWindMode::Resolved));
    CaseOutcome {
        checks: vec![
            Check::rel(
                format!("coupled head ROS at U10 = {u} km/h, default fire wind (m/min)"),
                want,
                coupled,
                CRUZ_COUPLED_BAND,
            ),
            Check::report(
                format!("coupled head ROS at U10 = {u} km/h, fire_wind = resolved (m/min)"),
                want,
                resolved,
            ),
        ],
        note: format!(
            "A 500-m crown line fire (validation::crown_fuel; Cruz at CBD {CALIBRATION_CBD_KG_M3} kg/m^3, EFFM {CALIBRATION_EFFM_PCT} %: {want:.1} m/min) on flat ground in 16 layers of 20-m air, head rate over {:.0}-{:.0} s: default fire wind ({:?}) {coupled:.1} m/min; resolved 10-m wind {resolved:.1} m/min ({:+.0} % on Cruz: the fire's own plume-driven wind fed to a law that already holds it).",
            ROS_WINDOW_S.0,
            ROS_WINDOW_S.1,
            FireWindMode::default(),
            100.0 * (resolved / want - 1.0)
        ),
    }
}
