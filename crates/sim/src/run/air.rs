//! Air-only runs: the fire-scene air model (paper 3.2) above a prescribed burning band, as in
//! the paper's section 5.1 (Figs. 9-10).
//!
//! Outputs: `summary.json`, `timeseries.csv` (domain totals of every gas, heat, largest speed
//! and temperature, least visibility, the projection's work), and at each output time PNGs of a
//! vertical x-z slice: velocity (speed with arrows), temperature, smoke, visibility and each gas.

use crate::error::SimError;
use crate::scenario::air::AirScenario;
use crate::scenario::air::BandProfile;
use airattack_air::{
    self as air, sampler::visibility_m, Inputs, Params, Scratch, Species, State, NS,
};
use airattack_io::air_plots::{slice_png, Arrows, Colours, Slice};
use airattack_io::write_atomic;
use serde::Serialize;
use std::path::Path;

/// Fill `inp` with the band's fire for a step of `dt` at time `t`.
fn prescribe(s: &AirScenario, inp: &mut Inputs, t: f64, dt: f64) {
    inp.clear();
    let Some(f) = &s.fire else { return };
    if t < f.start_s || f.end_s.is_some_and(|e| t >= e) {
        return;
    }
    let a = s.cell_m;
    let fuel_rate = match (f.carbon_mol_s_per_cell, f.fuel_kg_m2_s) {
        (Some(c), _) => c / (air::chemistry::wood_carbon_mol_per_kg() * a * a),
        (None, Some(q)) => q,
        (None, None) => 0.0,
    };
    let (y0, y1) = (f.y0_m.unwrap_or(0.0), f.y1_m.unwrap_or(s.ny as f64 * a));
    for j in 0..s.ny {
        let y = (j as f64 + 0.5) * a;
        if y < y0 || y > y1 {
            continue;
        }
        for i in 0..s.nx {
            let x = (i as f64 + 0.5) * a;
            if x < f.x0_m || x >= f.x1_m {
                continue;
            }
            let frac = if f.x1_m > f.x0_m {
                (x - f.x0_m) / (f.x1_m - f.x0_m)
            } else {
                0.5
            };
            let w = match f.profile {
                BandProfile::Uniform => 1.0,
                BandProfile::Ramp => frac,
                BandProfile::Peak => 1.0 - (2.0 * frac - 1.0).abs(),
            };
            let g = inp.dims.idx(i, j);
            inp.burning[g] = 1;
            inp.fire_temperature_k[g] =
                (f.temperature_min_k + w * (f.temperature_max_k - f.temperature_min_k)) as f32;
            inp.fuel_consumed_kg_m2[g] = (fuel_rate * dt) as f32;
            inp.heat_flux_w_m2[g] = f.heat_flux_w_m2 as f32;
        }
    }
}

/// One row of the time series.
#[derive(Debug, Clone, Serialize)]
struct Row {
    time_s: f64,
    gas_mol: [f64; NS],
    excess_heat_j: f64,
    max_speed_mps: f64,
    max_temperature_k: f64,
    min_visibility_m: f64,
    heat_in_w: f64,
    gas_combustion_w: f64,
    pcg_iterations: usize,
    divergence: f64,
    substeps: usize,
}

/// Run an air-only scenario, writing its outputs into `out`, calling `progress(fraction_done)`
/// now and then.
pub fn run(
    s: &AirScenario,
    out: &Path,
    progress: &mut dyn FnMut(f64),
) -> Result<serde_json::Value, SimError> {
    s.check("[air]")?;
    std::fs::create_dir_all(out).map_err(|source| airattack_io::IoError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    let p = Params::new(s.config(), None).map_err(|e| SimError::Model(e.to_string()))?;
    let mut st = State::ambient(&p);
    let mut scratch = Scratch::new(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    let t0 = std::time::Instant::now();
    let initial = st.totals(&p);
    let steps = (s.duration_s / s.dt_s).round().max(1.0) as usize;
    let every = s
        .timeseries_every_s
        .map_or(10, |e| ((e / s.dt_s).round() as usize).max(1));
    let mut outputs: Vec<usize> = s
        .output_times_s
        .iter()
        .map(|t| (t / s.dt_s).round() as usize)
        .filter(|&n| n >= 1)
        .collect();
    outputs.push(steps);
    outputs.sort_unstable();
    outputs.dedup();
    let mut rows = vec![row(&st, &p, 0.0, &air::StepReport::default(), s.dt_s)];
    let mut carbon_in = 0.0;
    let mut inflow = [0.0f64; NS];
    let (mut heat_in, mut max_div, mut iters) = (0.0f64, 0.0f64, 0usize);
    let mut pictures = Vec::new();
    for n in 1..=steps {
        prescribe(s, &mut inp, st.time_s, s.dt_s);
        let rep = air::step(&mut st, &p, &inp, &mut scratch, s.dt_s)
            .map_err(|e| SimError::Model(e.to_string()))?;
        carbon_in += rep.heat.fuel_carbon_mol;
        for (a, b) in inflow.iter_mut().zip(rep.boundary_inflow_mol) {
            *a += b;
        }
        heat_in += rep.heat.relaxation_j + rep.heat.flux_j + rep.heat.gas_combustion_j;
        max_div = max_div.max(rep.projection.final_divergence);
        iters += rep.projection.iterations;
        if n % every == 0 || n == steps {
            rows.push(row(&st, &p, st.time_s, &rep, s.dt_s));
        }
        if outputs.binary_search(&n).is_ok() {
            pictures.extend(draw(s, &st, &p, out)?);
        }
        if n % 20 == 0 || n == steps {
            progress(n as f64 / steps as f64);
        }
    }
    write_timeseries(out, &rows)?;
    let fin = st.totals(&p);
    let carbon = |g: &[f64; NS]| -> f64 {
        Species::ALL
            .iter()
            .map(|s| s.elements()[0] * g[s.index()])
            .sum()
    };
    let budget = carbon(&fin.gas_mol) - carbon(&initial.gas_mol) - carbon_in - carbon(&inflow);
    let summary = serde_json::json!({
        "kind": "air",
        "grid": { "nx": s.nx, "ny": s.ny, "nz": s.nz, "cell_m": s.cell_m },
        "dt_s": s.dt_s,
        "steps": steps,
        "duration_s": st.time_s,
        "wall_time_s": t0.elapsed().as_secs_f64(),
        "formulation": format!("{:?}", s.model.formulation),
        "max_speed_mps": rows.iter().map(|r| r.max_speed_mps).fold(0.0, f64::max),
        "max_temperature_k": rows.iter().map(|r| r.max_temperature_k).fold(0.0, f64::max),
        "min_visibility_m": rows.iter().map(|r| r.min_visibility_m).fold(f64::INFINITY, f64::min),
        "final_gas_mol": Species::ALL
            .iter()
            .map(|sp| (sp.name().to_string(), serde_json::json!(fin.gas_mol[sp.index()])))
            .collect::<serde_json::Map<_, _>>(),
        "fuel_carbon_burnt_mol": carbon_in,
        "carbon_budget_residual_mol": budget,
        "heat_added_j": heat_in,
        "projection": { "max_divergence": max_div, "mean_pcg_iterations": iters as f64 / steps as f64 },
        "outputs": pictures,
    });
    let text =
        serde_json::to_string_pretty(&summary).map_err(|e| SimError::Model(e.to_string()))?;
    write_atomic(&out.join("summary.json"), text.as_bytes())?;
    Ok(summary)
}

fn row(st: &State, p: &Params, t: f64, rep: &air::StepReport, dt: f64) -> Row {
    let tot = st.totals(p);
    let vis = air::visibility_field(st, p);
    let d = p.dims;
    let mut vmin = f64::INFINITY;
    for k in 0..d.nz {
        for j in 0..d.ny {
            for i in 0..d.nx {
                vmin = vmin.min(vis[d.idx(i, j, k)] as f64);
            }
        }
    }
    Row {
        time_s: t,
        gas_mol: tot.gas_mol,
        excess_heat_j: tot.excess_heat_j,
        max_speed_mps: tot.max_speed_mps,
        max_temperature_k: tot.max_temperature_k,
        min_visibility_m: vmin,
        heat_in_w: (rep.heat.relaxation_j + rep.heat.flux_j) / dt,
        gas_combustion_w: rep.heat.gas_combustion_j / dt,
        pcg_iterations: rep.projection.iterations,
        divergence: rep.projection.final_divergence,
        substeps: rep.scalar_substeps,
    }
}

fn write_timeseries(out: &Path, rows: &[Row]) -> Result<(), SimError> {
    let mut text = String::from("time_s");
    for sp in Species::ALL {
        text.push_str(&format!(",{}_mol", sp.name()));
    }
    text.push_str(",excess_heat_j,max_speed_mps,max_temperature_k,min_visibility_m,heat_in_w,gas_combustion_w,pcg_iterations,max_div_a_over_u,scalar_substeps\n");
    for r in rows {
        text.push_str(&format!("{}", r.time_s));
        for g in r.gas_mol {
            text.push_str(&format!(",{g:.6e}"));
        }
        text.push_str(&format!(
            ",{:.6e},{:.4},{:.3},{:.1},{:.6e},{:.6e},{},{:.3e},{}\n",
            r.excess_heat_j,
            r.max_speed_mps,
            r.max_temperature_k,
            r.min_visibility_m,
            r.heat_in_w,
            r.gas_combustion_w,
            r.pcg_iterations,
            r.divergence,
            r.substeps
        ));
    }
    write_atomic(&out.join("timeseries.csv"), text.as_bytes())?;
    Ok(())
}

/// Draw the slice pictures of the current state; returns the file names.
fn draw(s: &AirScenario, st: &State, p: &Params, out: &Path) -> Result<Vec<String>, SimError> {
    let d = p.dims;
    let a = p.cell_m();
    let j = s
        .slice_y_m
        .map_or(d.ny / 2, |y| ((y / a) as usize).min(d.ny - 1));
    let (nx, nz) = (d.nx, d.nz);
    let take = |f: &dyn Fn(usize, usize) -> f32| -> Vec<f32> {
        let mut v = Vec::with_capacity(nx * nz);
        for k in 0..nz {
            for i in 0..nx {
                v.push(f(i, k));
            }
        }
        v
    };
    let t = st.time_s;
    let tag = format!("t{:06.0}s", t);
    let mut files = Vec::new();
    let mut put = |name: String,
                   title: String,
                   unit: &str,
                   vals: &[f32],
                   colours,
                   range,
                   arrows|
     -> Result<(), SimError> {
        let path = out.join(&name);
        slice_png(
            &path,
            &title,
            unit,
            &Slice {
                nx,
                nz,
                cell_m: a,
                values: vals,
            },
            colours,
            range,
            arrows,
        )?;
        files.push(name);
        Ok(())
    };
    let uc = take(&|i, k| {
        let c = d.idx(i, j, k);
        0.5 * (st.u[c] + st.u[c + 1])
    });
    let wc = take(&|i, k| {
        let c = d.idx(i, j, k);
        0.5 * (st.w[c] + st.w[c + d.sz()])
    });
    let speed: Vec<f32> = uc
        .iter()
        .zip(&wc)
        .map(|(u, w)| (u * u + w * w).sqrt())
        .collect();
    let arrows = Arrows { u: &uc, w: &wc };
    put(
        format!("velocity_{tag}.png"),
        format!("Wind speed and direction, t = {t:.0} s"),
        "m/s",
        &speed,
        Colours::Sequential,
        None,
        Some(arrows),
    )?;
    let temp = take(&|i, k| st.temperature_k(p, d.idx(i, j, k), k + 1));
    put(
        format!("temperature_{tag}.png"),
        format!("Air temperature, t = {t:.0} s"),
        "K",
        &temp,
        Colours::Heat,
        None,
        Some(arrows),
    )?;
    let gas = |sp: Species| take(&|i, k| st.gas[sp.index()][d.idx(i, j, k)]);
    let smoke_conc = take(&|i, k| {
        let c = d.idx(i, j, k);
        let g: [f64; NS] = std::array::from_fn(|q| st.gas[q][c] as f64);
        let (_, sm, _) = air::sampler::composition_values(
            &g,
            st.temperature_k(p, c, k + 1) as f64,
            p.ambient.p_pa[k + 1] as f64,
        );
        sm as f32
    });
    put(
        format!("smoke_{tag}.png"),
        format!("Smoke mass concentration, t = {t:.0} s"),
        "kg/m^3",
        &smoke_conc,
        Colours::Smoke,
        None,
        None,
    )?;
    let vis: Vec<f32> = smoke_conc
        .iter()
        .map(|&m| visibility_m(m as f64) as f32)
        .map(|v| v.min(5000.0))
        .collect();
    put(
        format!("visibility_{tag}.png"),
        format!("Visibility (capped at 5 km), t = {t:.0} s"),
        "m",
        &vis,
        Colours::Visibility,
        Some((0.0, 5000.0)),
        None,
    )?;
    for sp in Species::ALL {
        if sp == Species::Smoke {
            continue;
        }
        let v = gas(sp);
        put(
            format!("{}_{tag}.png", sp.name()),
            format!("{} per cell, t = {t:.0} s", sp.name().to_uppercase()),
            "mol",
            &v,
            Colours::Sequential,
            None,
            None,
        )?;
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> AirScenario {
        toml::from_str(
            r#"
            nx = 24
            ny = 1
            nz = 16
            cell_m = 20.0
            dt_s = 1.0
            duration_s = 30.0
            output_times_s = [10.0]
            [fire]
            x0_m = 100.0
            x1_m = 200.0
            carbon_mol_s_per_cell = 2000.0
            "#,
        )
        .expect("parses")
    }

    #[test]
    fn scenario_checks_name_the_field() {
        let mut s = small();
        s.cell_m = -1.0;
        let e = s.check("x.toml").unwrap_err().to_string();
        assert!(e.contains("air.cell_m"), "{e}");
        let mut s = small();
        s.model.smoke_advection_factor = 3.0;
        let e = s.check("x.toml").unwrap_err().to_string();
        assert!(e.contains("smoke_advection_factor"), "{e}");
        assert!(toml::from_str::<AirScenario>(
            "nx = 3\nny = 1\nnz = 3\ncell_m = 1.0\nduration_s = 1.0\nbogus = 1"
        )
        .is_err());
    }
}
