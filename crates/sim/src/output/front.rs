//! The head front along the wind from an ignition line: how far downwind of the walkers'
//! start point the fire has arrived at each time, read off the arrival-time field along the
//! downwind ray (the measurement of the CSIRO grassland experiments, Cheney et al. 1993, and
//! of Mell et al. 2007's Fig. 9: head position along the plot's centreline against time).

use crate::scenario::Scenario;
use crate::world::fire_world::FireWorld;
use airattack_io::table::write_csv;
use std::path::Path;

/// The ray the head front is measured along: the first `[[ignition_line]]`'s lighting start
/// point and the direction the scenario's `[wind]` blows toward. None without an ignition line
/// or a `[wind]` table.
pub fn front_ray(s: &Scenario) -> Option<((f64, f64), (f64, f64))> {
    let l = s.ignition_line.first()?;
    let w = s.wind.as_ref()?;
    let to = (w.from_deg + 180.0).to_radians();
    Some((l.start_point(), (to.sin(), to.cos())))
}

/// Distance (m) along the ray from `origin` in unit direction `dir` at which the arrival time
/// crosses `t_s`: the arrival field is sampled at the cell under each point `k a` (a the cell
/// edge) and interpolated linearly between the last sample reached by `t_s` and the next; where
/// the next was never reached, the last reached sample. 0 when the origin's cell has not
/// burnt by `t_s`.
pub fn front_distance_m(w: &FireWorld, origin: (f64, f64), dir: (f64, f64), t_s: f64) -> f64 {
    let a = w.fuel.cell_m as f64;
    let d = w.fuel.dims;
    let arrival = |s: f64| -> Option<f64> {
        let (i, j) = w.fuel.cell_at(origin.0 + s * dir.0, origin.1 + s * dir.1)?;
        Some(w.state.arrival_s[d.idx(i, j)] as f64)
    };
    let mut prev: Option<(f64, f64)> = None;
    let mut k = 0usize;
    while let Some(t_k) = arrival(k as f64 * a) {
        let s_k = k as f64 * a;
        if t_k > t_s {
            return match prev {
                None => 0.0,
                Some((s0, t0)) if t_k.is_finite() && t_k > t0 => {
                    s0 + (t_s - t0) / (t_k - t0) * (s_k - s0)
                }
                Some((s0, _)) => s0,
            };
        }
        prev = Some((s_k, t_k));
        k += 1;
    }
    prev.map_or(0.0, |p| p.0)
}

/// The head front every `dt_s` from 0 to `end_s` (and at `end_s`): (t, distance m).
pub fn front_series(
    w: &FireWorld,
    origin: (f64, f64),
    dir: (f64, f64),
    dt_s: f64,
    end_s: f64,
) -> Vec<(f64, f64)> {
    let n = (end_s / dt_s).floor() as usize;
    let mut ts: Vec<f64> = (0..=n).map(|k| k as f64 * dt_s).collect();
    if ts.last().is_some_and(|&t| t < end_s - 1e-9) {
        ts.push(end_s);
    }
    ts.into_iter()
        .map(|t| (t, front_distance_m(w, origin, dir, t)))
        .collect()
}

/// Write `head_front.csv` (time_s, head_front_m, every fire step) into `out` and return the
/// summary's `head_front` entry (the ray and the positions every `series_dt_s`); None when the
/// scenario has no front ray ([`front_ray`]).
pub fn write_head_front(
    s: &Scenario,
    w: &FireWorld,
    out: &Path,
    file_name: &str,
) -> Result<Option<serde_json::Value>, crate::SimError> {
    let (Some((origin, dir)), Some(r)) = (front_ray(s), s.run.as_ref()) else {
        return Ok(None);
    };
    let end = w.state.t_s;
    let rows = front_series(w, origin, dir, r.fire_dt_s, end);
    write_csv(
        &out.join(file_name),
        &["time_s", "head_front_m"],
        rows.iter().map(|&(t, x)| [t, x]),
    )?;
    let summary: Vec<[f64; 2]> = front_series(w, origin, dir, r.series_dt_s, end)
        .into_iter()
        .map(|(t, x)| [t, x])
        .collect();
    Ok(Some(serde_json::json!({
        "file": file_name,
        "origin_m": [origin.0, origin.1],
        "toward": [dir.0, dir.1],
        "what": "distance downwind of the first ignition line's lighting start at which the arrival time crosses t, along the wind through it",
        "time_s_m": summary,
    })))
}
