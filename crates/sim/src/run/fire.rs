//! Fire-only runs: a scenario's terrain, fuel, prescribed wind and ignitions become a fire model,
//! which runs to the end writing the summary, the time series, the arrival-time raster, maps and
//! the burning-cells curve.

use crate::error::SimError;
use crate::output::gis::write_arrival;
use crate::output::gis::write_gis;
use crate::output::gis::MAP_LEGEND;
use crate::scenario::Scenario;
use crate::world::fire_world::build_fire;
use airattack_io::plot::{line_plot, map_png, Series};
use airattack_io::report::{write_report, Figure};
use airattack_io::table::{write_csv, write_json};
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// Run a fire-only scenario, writing its outputs into `out`.
pub fn run_fire(
    s: &Scenario,
    file: &str,
    out: &Path,
    progress: &mut dyn FnMut(f64),
) -> Result<serde_json::Value, SimError> {
    let wall = Instant::now();
    let mut w = build_fire(s, file)?;
    let r = s
        .run
        .clone()
        .ok_or_else(|| SimError::config(file, "run", "(missing)", "required for a fire run"))?;
    let d = w.fuel.dims;
    let a = w.fuel.cell_m as f64;
    let extent_km = (d.nx as f64 * a / 1000.0, d.ny as f64 * a / 1000.0);
    let first = s
        .ignition
        .first()
        .map(|g| (g.x_m, g.y_m))
        .unwrap_or((0.0, 0.0));
    let mut maps: Vec<f64> = r.map_times_s.clone();
    maps.sort_by(f64::total_cmp);
    let mut map_files = Vec::new();
    let mut rows: Vec<[f64; 6]> = Vec::new();
    let mut reach: Vec<(f64, f64)> = Vec::new();
    let mut edge_t = f64::INFINITY;
    let mut next_series = 0.0;
    let mut model_wall = 0.0;
    let n_steps = (r.duration_s / r.fire_dt_s).ceil() as usize;
    w.light_due(0.0, file)?;
    for n in 0..=n_steps {
        let t = w.state.t_s;
        if t + 1e-9 >= next_series || n == n_steps {
            let burnt = w.state.ever_ignited as f64;
            let hrr: f64 = w.state.hrr_w_m2.iter().map(|&q| q as f64).sum::<f64>() * a * a;
            rows.push([
                t,
                w.state.burning as f64,
                w.state.burnt_out as f64,
                burnt * a * a,
                w.state.ever_ignited as f64,
                hrr / 1e6,
            ]);
            reach.push((t, w.reach_m(first)));
            if edge_t.is_infinite() && w.touches_edge() {
                edge_t = t;
            }
            next_series += r.series_dt_s;
        }
        while maps.first().is_some_and(|&m| m <= t + 1e-9) {
            let m = maps.remove(0);
            let name = format!("fire_map_t{:05}s.png", m.round() as i64);
            let title = format!("{}: fire at t = {:.0} min", s.name, t / 60.0);
            map_png(
                &out.join(&name),
                &title,
                &w.map_image(),
                extent_km,
                &[],
                &[],
                &MAP_LEGEND,
            )?;
            map_files.push(name);
        }
        if n == n_steps {
            break;
        }
        let dt = r.fire_dt_s.min(r.duration_s - t);
        if dt <= 1e-9 {
            break;
        }
        let tm = Instant::now();
        w.light_due(t + dt, file)?;
        crate::world::fire_world::apply(&mut w, s, file, t)?;
        w.step(dt, None)?;
        model_wall += tm.elapsed().as_secs_f64();
        progress((w.state.t_s / r.duration_s).min(1.0));
    }
    let head_ros = head_ros_from_reach(&reach, edge_t);
    write_csv(
        &out.join("timeseries.csv"),
        &[
            "t_s",
            "burning_cells",
            "burnt_out_cells",
            "burnt_area_m2",
            "ignited_cells",
            "heat_release_mw",
        ],
        &rows,
    )?;
    write_arrival(out, &w)?;
    let gis = write_gis(out, &w, &r.map_times_s)?;
    let curve = Series {
        label: "burning cells".into(),
        points: rows.iter().map(|r| (r[0] / 60.0, r[1])).collect(),
        color: [200, 30, 20],
    };
    line_plot(
        &out.join("burning_cells.png"),
        &format!("{}: cells burning", s.name),
        "time (min)",
        "burning cells",
        &[curve],
        &[],
    )?;
    map_png(
        &out.join("fire_map_final.png"),
        &format!("{}: fire at t = {:.0} min", s.name, w.state.t_s / 60.0),
        &w.map_image(),
        extent_km,
        &[],
        &[],
        &MAP_LEGEND,
    )?;
    map_files.push("fire_map_final.png".into());
    let wall_s = wall.elapsed().as_secs_f64();
    let summary = json!({
        "scenario": s.name,
        "kind": "fire",
        "duration_s": w.state.t_s,
        "cells": d.cells(),
        "cell_m": a,
        "burnt_area_m2": w.state.burnt_area_m2(w.fuel.cell_m),
        "burnt_area_ha": w.state.burnt_area_m2(w.fuel.cell_m) / 1e4,
        "burning_cells": w.state.burning,
        "burnt_out_cells": w.state.burnt_out,
        "head_ros_mps": head_ros,
        "head_ros_m_per_min": head_ros.map(|r| r * 60.0),
        "fire_reached_domain_edge_s": edge_t.is_finite().then_some(edge_t),
        "wall_time_s": wall_s,
        "fire_model_wall_time_s": model_wall,
        "fire_real_time_factor": if model_wall > 0.0 { w.state.t_s / model_wall } else { f64::INFINITY },
        "landscape": w.landscape_summary.clone(),
        "nodata_fraction": w.landscape_summary.as_ref().and_then(|l| l["nodata_fraction"].as_f64()),
        "outputs": {
            "timeseries": "timeseries.csv",
            "arrival_time": "arrival_time_s.asc",
            "burning_cells_plot": "burning_cells.png",
            "maps": map_files,
            "report": "report.html",
            "gis": gis,
        },
    });
    write_json(&out.join("summary.json"), &summary)?;
    let fmt = |v: Option<f64>, d: usize| v.map_or("-".to_string(), |v| format!("{v:.d$}"));
    let rows = vec![
        (
            "simulated time (min)".to_string(),
            fmt(Some(w.state.t_s / 60.0), 1),
        ),
        (
            "burnt area (ha)".to_string(),
            fmt(summary["burnt_area_ha"].as_f64(), 1),
        ),
        (
            "cells burning at the end".to_string(),
            w.state.burning.to_string(),
        ),
        (
            "head rate of spread (m/min)".to_string(),
            fmt(head_ros.map(|r| r * 60.0), 1),
        ),
        (
            "fire reached the domain edge (min)".to_string(),
            fmt(edge_t.is_finite().then_some(edge_t / 60.0), 1),
        ),
        (
            "nodata, non-burnable (% of the domain)".to_string(),
            fmt(summary["nodata_fraction"].as_f64().map(|f| 100.0 * f), 2),
        ),
        ("wall time (s)".to_string(), fmt(Some(wall_s), 2)),
        (
            "fire model real-time factor".to_string(),
            fmt(summary["fire_real_time_factor"].as_f64(), 0),
        ),
    ];
    let mut figures: Vec<Figure> = map_files
        .iter()
        .map(|f| Figure {
            file: f.clone(),
            caption: format!("fire map ({f})"),
        })
        .collect();
    figures.push(Figure {
        file: "burning_cells.png".into(),
        caption: "cells burning over time".into(),
    });
    let files = [
        ("summary.json", "key figures"),
        (
            "timeseries.csv",
            "burning and burnt cells, burnt area and heat release over time",
        ),
        (
            "arrival_time_s.asc",
            "time of first ignition per cell (ESRI ASCII grid, .prj beside it)",
        ),
    ]
    .map(|(a, b)| (a.to_string(), b.to_string()));
    write_report(
        &out.join("report.html"),
        &format!("airattack: {}", s.name),
        &s.description,
        &rows,
        &figures,
        &files,
    )?;
    Ok(summary)
}

/// Head rate of spread (m/s): least-squares slope of the fire's reach from the first ignition
/// over the second half of the record, before the fire touched the domain edge. None when the
/// fire did not spread or reached the edge too early to measure.
pub fn head_ros_from_reach(reach: &[(f64, f64)], edge_t: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = reach.iter().copied().filter(|p| p.0 < edge_t).collect();
    if pts.len() < 4 {
        return None;
    }
    let half = &pts[pts.len() / 2..];
    let n = half.len() as f64;
    let (mx, my) = (
        half.iter().map(|p| p.0).sum::<f64>() / n,
        half.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = half.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = half.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}
