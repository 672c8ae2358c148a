//! Fire-only runs: a scenario's terrain, fuel, prescribed wind and ignitions become a fire model,
//! which runs to the end writing the summary, the time series, the arrival-time raster, maps and
//! the burning-cells curve.

use crate::error::SimError;
use crate::scenario::{Scenario, TerrainSpec};
use airattack_core::geo::GeoOrigin;
use airattack_core::{Dims2, Terrain};
use airattack_fire::{
    ignite, step, CellFuel, CellState, FireError, FireInputs, FireParams, FireScratch, FireState,
    FuelBed,
};
use airattack_io::ascii_grid::{read_ascii_grid, write_ascii_grid, GridGeo};
use airattack_io::geotiff::{write_geotiff, Crs};
use airattack_io::image::{hillshade, shade, Rgb};
use airattack_io::plot::{line_plot, map_png, Series};
use airattack_io::report::{write_report, Figure};
use airattack_io::table::{write_csv, write_json};
use airattack_io::vector::{perimeters, write_perimeters_geojson};
use airattack_io::write_atomic;
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// Everything the fire model needs, built from a scenario.
#[derive(Clone)]
pub struct FireWorld {
    /// Static fuel and terrain.
    pub fuel: FuelBed,
    /// Parameters.
    pub params: FireParams,
    /// Evolving state.
    pub state: FireState,
    /// Derived constants and buffers.
    pub scratch: FireScratch,
    /// Fuel-bed wind east, m/s (padded).
    pub wind_u: Vec<f32>,
    /// Fuel-bed wind north, m/s (padded).
    pub wind_v: Vec<f32>,
    /// Geographic position of the domain centre.
    pub centre: GeoOrigin,
    /// Ignitions not yet lit: (x, y, t, index in the scenario).
    pending: Vec<(f64, f64, f64, usize)>,
    /// The scenario's weather stream, loaded by `weather::apply` on its first call.
    pub weather: Option<crate::weather::WeatherDriver>,
    /// Per-cell wind law (padded) of a landscape's surface fuel beds; None without a landscape
    /// (every cell then takes `wind_adjustment` x the 10-m wind).
    pub surface_wind: Option<Vec<crate::fuel_models::SurfaceWind>>,
    /// A landscape's fuel loads by moisture class (padded), for the weather stream.
    pub landscape_loads: Option<Vec<crate::fuel_models::CellLoads>>,
    /// A landscape's key figures (CRS, nodata fraction, codes) for the run summary.
    pub landscape_summary: Option<serde_json::Value>,
}

/// Build the fire world of a checked scenario (`file` names it in errors).
pub fn build_fire(s: &Scenario, file: &str) -> Result<FireWorld, SimError> {
    let missing = |f: &str| SimError::config(file, f, "(missing)", "required for a fire run");
    let d = s.domain.as_ref().ok_or_else(|| missing("domain"))?;
    let dims = Dims2::new(d.nx, d.ny);
    let params = s.fire.clone().unwrap_or_default();
    let mut land = None;
    let mut fuel = match (&s.landscape, &s.fuel) {
        (Some(l), _) => {
            let b = crate::landscape::fuel_bed(l, s, file, &params)?;
            let fuel = b.fuel.clone();
            land = Some(b);
            fuel
        }
        (None, Some(f)) => {
            let shape = s
                .terrain
                .clone()
                .unwrap_or(TerrainSpec::Flat { base_m: 0.0 })
                .shape();
            let terrain = Terrain::synthetic(dims, d.cell_m, &shape);
            FuelBed::uniform(
                &terrain,
                CellFuel {
                    thickness_m: f.thickness_m as f32,
                    load_kg_m2: f.load_kg_m2 as f32,
                    moisture: f.moisture as f32,
                    heat_j_kg: f.heat_j_kg as f32,
                },
            )
        }
        (None, None) => return Err(missing("fuel")),
    };
    for p in s.fuel.iter().flat_map(|f| f.patch.iter()) {
        let heat = s.fuel.as_ref().map_or(1.86e7, |f| f.heat_j_kg) as f32;
        let cf = CellFuel {
            thickness_m: p.thickness_m as f32,
            load_kg_m2: p.load_kg_m2 as f32,
            moisture: p.moisture as f32,
            heat_j_kg: heat,
        };
        for j in 0..d.ny {
            for i in 0..d.nx {
                let (x, y) = ((i as f64 + 0.5) * d.cell_m, (j as f64 + 0.5) * d.cell_m);
                if x >= p.x0_m && x < p.x1_m && y >= p.y0_m && y < p.y1_m {
                    fuel.set(i, j, cf);
                }
            }
        }
    }
    let state = FireState::new(&fuel, &params);
    let scratch = FireScratch::new(&fuel, &params);
    let (wind_u, wind_v) = fuel_bed_wind(s, file, dims, 1.0)?;
    let mut pending: Vec<(f64, f64, f64, usize)> = s
        .ignition
        .iter()
        .enumerate()
        .map(|(n, g)| (g.x_m, g.y_m, g.t_s, n))
        .collect();
    pending.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.3.cmp(&b.3)));
    for &(x, y, _, n) in &pending {
        if let Some((i, j)) = fuel.cell_at(x, y) {
            if !fuel.burnable(dims.idx(i, j)) {
                return Err(SimError::config(
                    file,
                    &format!("ignition[{n}]"),
                    format!("({x}, {y})"),
                    "a point on a cell with fuel",
                ));
            }
        }
    }
    let mut w = FireWorld {
        wind_u,
        wind_v,
        centre: GeoOrigin {
            lat_deg: d.center_lat_deg,
            lon_deg: d.center_lon_deg,
        },
        fuel,
        params,
        state,
        scratch,
        pending,
        weather: None,
        surface_wind: land.as_ref().map(|b| b.surface_wind.clone()),
        landscape_loads: land.as_ref().map(|b| b.loads.clone()),
        landscape_summary: land.map(|b| b.summary),
    };
    // The 10-m wind read above becomes the fuel-bed wind of each cell's law.
    for k in 0..dims.len() {
        let (u, v) = (w.wind_u[k], w.wind_v[k]);
        w.set_wind_10m(k, u, v);
    }
    Ok(w)
}

/// The fuel-bed wind per cell (padded): the scenario's uniform 10-m wind or its prescribed field,
/// times the fire model's wind adjustment.
fn fuel_bed_wind(
    s: &Scenario,
    file: &str,
    dims: Dims2,
    adjust: f32,
) -> Result<(Vec<f32>, Vec<f32>), SimError> {
    let Some(w) = &s.wind else {
        return Ok((dims.zeros(), dims.zeros()));
    };
    if let (Some(u), Some(v)) = (&w.u_10m_asc, &w.v_10m_asc) {
        let read = |field: &str, rel: &str| -> Result<Vec<f32>, SimError> {
            let path = s.base_dir.join(rel);
            let g = read_ascii_grid(&path).map_err(|e| {
                SimError::config(
                    file,
                    field,
                    rel,
                    format!("a readable ESRI ASCII grid ({e})"),
                )
            })?;
            if (g.geo.ncols, g.geo.nrows) != (dims.nx, dims.ny) {
                return Err(SimError::config(
                    file,
                    field,
                    rel,
                    format!(
                        "a grid of {} x {} cells like the domain (it has {} x {})",
                        dims.nx, dims.ny, g.geo.ncols, g.geo.nrows
                    ),
                ));
            }
            let mut out = dims.zeros();
            for j in 0..dims.ny {
                for i in 0..dims.nx {
                    match g.values[j * dims.nx + i] {
                        Some(x) if x.is_finite() && x.abs() <= 60.0 => {
                            out[dims.idx(i, j)] = x as f32 * adjust
                        }
                        other => {
                            return Err(SimError::config(
                                file,
                                field,
                                format!("{rel}: {other:?} at column {i}, row {j} from the south"),
                                "wind components within +-60 m/s, no NODATA",
                            ));
                        }
                    }
                }
            }
            Ok(out)
        };
        return Ok((read("wind.u_10m_asc", u)?, read("wind.v_10m_asc", v)?));
    }
    let fb = w.speed_10m_mps * adjust as f64;
    let th = w.from_deg.to_radians();
    Ok((
        dims.filled((-fb * th.sin()) as f32),
        dims.filled((-fb * th.cos()) as f32),
    ))
}

impl FireWorld {
    /// Set the fuel-bed wind of cell `k` (padded index) from the 10-m wind (u east, v north,
    /// m/s): `wind_adjustment` x the 10-m wind, except over a landscape's surface fuel beds,
    /// whose speed follows [`crate::fuel_models::SurfaceWind::bed_speed`] (Rothermel's wind
    /// factor through eq 16), in the same direction.
    pub fn set_wind_10m(&mut self, k: usize, u10: f32, v10: f32) {
        let law = self.surface_wind.as_ref().map(|s| s[k]).unwrap_or_default();
        let speed = (u10 * u10 + v10 * v10).sqrt();
        let bed = law.bed_speed(speed, self.params.k_w_s_m, self.params.wind_adjustment);
        let f = if speed > 0.0 { bed / speed } else { 0.0 };
        self.wind_u[k] = u10 * f;
        self.wind_v[k] = v10 * f;
    }

    /// The CRS of the domain's plane (transverse Mercator about the domain centre, scale 1,
    /// WGS84): the CRS of the GeoTIFFs written and of the landscape read in.
    pub fn plane_crs(&self) -> airattack_io::proj::MapCrs {
        use airattack_io::proj::{Ellipsoid, MapCrs, Projection};
        MapCrs {
            projection: Projection::TransverseMercator {
                lat0_deg: self.centre.lat_deg,
                lon0_deg: self.centre.lon_deg,
                k0: 1.0,
                false_easting: 0.0,
                false_northing: 0.0,
            },
            ellipsoid: Ellipsoid::WGS84,
            unit_m: 1.0,
            name: "domain plane".into(),
        }
    }

    /// Georeferencing of the fire grid in the local plane about the domain centre (m).
    pub fn grid_geo(&self) -> GridGeo {
        let d = self.fuel.dims;
        let a = self.fuel.cell_m as f64;
        GridGeo {
            ncols: d.nx,
            nrows: d.ny,
            xll_m: -(d.nx as f64) * a / 2.0,
            yll_m: -(d.ny as f64) * a / 2.0,
            cell_m: a,
        }
    }

    /// Light every ignition due by `t_s`.
    pub fn light_due(&mut self, t_s: f64, file: &str) -> Result<(), SimError> {
        while let Some(&(x, y, t, n)) = self.pending.first() {
            if t > t_s + 1e-9 {
                break;
            }
            self.pending.remove(0);
            ignite(
                &mut self.state,
                &self.fuel,
                &mut self.scratch,
                &self.params,
                x,
                y,
                t,
            )
            .map_err(|e| match e {
                FireError::IgnitionOutside { .. } | FireError::IgnitionNotBurnable { .. } => {
                    SimError::config(
                        file,
                        &format!("ignition[{n}]"),
                        format!("({x}, {y})"),
                        e.to_string(),
                    )
                }
                other => SimError::Model(other.to_string()),
            })?;
        }
        Ok(())
    }

    /// One fire step with the prescribed wind and the given water.
    pub fn step(
        &mut self,
        dt_s: f64,
        water: Option<&[f32]>,
    ) -> Result<airattack_fire::StepReport, SimError> {
        let inp = FireInputs {
            wind_u_mps: &self.wind_u,
            wind_v_mps: &self.wind_v,
            water_kg_m2: water,
        };
        step(
            &mut self.state,
            &self.fuel,
            &self.params,
            &inp,
            &mut self.scratch,
            dt_s,
        )
        .map_err(|e| SimError::Model(e.to_string()))
    }

    /// Farthest distance (m) from `from` of a cell that has ignited.
    pub fn reach_m(&self, from: (f64, f64)) -> f64 {
        let d = self.fuel.dims;
        let mut best = 0.0f64;
        for j in 0..d.ny {
            for i in 0..d.nx {
                if self.state.arrival_s[d.idx(i, j)].is_finite() {
                    let (x, y) = self.fuel.centre(i, j);
                    best = best
                        .max(((x as f64 - from.0).powi(2) + (y as f64 - from.1).powi(2)).sqrt());
                }
            }
        }
        best
    }

    /// True if any cell on the domain edge has ignited.
    pub fn touches_edge(&self) -> bool {
        let d = self.fuel.dims;
        let a = &self.state.arrival_s;
        (0..d.nx).any(|i| a[d.idx(i, 0)].is_finite() || a[d.idx(i, d.ny - 1)].is_finite())
            || (0..d.ny).any(|j| a[d.idx(0, j)].is_finite() || a[d.idx(d.nx - 1, j)].is_finite())
    }

    /// The fire as a picture, one pixel per cell, north up: burnt black, burning red (brighter
    /// with heat release), unburnt green by fuel load and hill-shaded, non-fuel grey-brown,
    /// wetted cells tinted blue.
    pub fn map_image(&self) -> Rgb {
        let d = self.fuel.dims;
        let mut img = Rgb::new(d.nx, d.ny, [255, 255, 255]);
        let max_load = self
            .fuel
            .load0_kg_m2
            .iter()
            .fold(0.0f32, |a, &b| a.max(b))
            .max(1e-6);
        for j in 0..d.ny {
            for i in 0..d.nx {
                let k = d.idx(i, j);
                // Shaded with a 3x vertical exaggeration so gentle relief still reads.
                let light =
                    0.45 + 0.8 * hillshade(3.0 * self.fuel.grad_x[k], 3.0 * self.fuel.grad_y[k]);
                let c = match self.state.state(k) {
                    CellState::NonFuel => shade([165, 150, 130], light),
                    CellState::Unburnt => {
                        let f = self.fuel.load0_kg_m2[k] / max_load;
                        let g = [
                            (120.0 - 70.0 * f) as u8,
                            (190.0 - 70.0 * f) as u8,
                            (90.0 - 50.0 * f) as u8,
                        ];
                        shade(g, light)
                    }
                    CellState::Burning => {
                        let t = (self.state.hrr_w_m2[k] / 2e5).clamp(0.0, 1.0);
                        [(200.0 + 55.0 * t) as u8, (30.0 + 120.0 * t) as u8, 20]
                    }
                    CellState::BurntOut => [20, 20, 20],
                };
                let c = if self.state.water_kg_m2[k] > 0.0
                    && self.state.state(k) != CellState::BurntOut
                {
                    [c[0] / 2, c[1] / 2 + 20, (c[2] / 2).saturating_add(140)]
                } else {
                    c
                };
                img.set(i, d.ny - 1 - j, c);
            }
        }
        img
    }
}

/// ESRI WKT of the local transverse Mercator projection about the domain centre, which matches
/// the model's local east-north plane to centimetres over a few tens of kilometres.
pub fn local_prj(c: &GeoOrigin) -> String {
    format!(
        "PROJCS[\"airattack_local_tm\",GEOGCS[\"GCS_WGS_1984\",DATUM[\"D_WGS_1984\",SPHEROID[\"WGS_1984\",6378137.0,298.257223563]],PRIMEM[\"Greenwich\",0.0],UNIT[\"Degree\",0.0174532925199433]],PROJECTION[\"Transverse_Mercator\"],PARAMETER[\"False_Easting\",0.0],PARAMETER[\"False_Northing\",0.0],PARAMETER[\"Central_Meridian\",{}],PARAMETER[\"Scale_Factor\",1.0],PARAMETER[\"Latitude_Of_Origin\",{}],UNIT[\"Meter\",1.0]]",
        c.lon_deg, c.lat_deg
    )
}

/// Write the arrival-time raster (s; never-burnt cells are NODATA) with its .prj.
pub fn write_arrival(out: &Path, w: &FireWorld) -> Result<(), SimError> {
    let d = w.fuel.dims;
    let geo = w.grid_geo();
    write_ascii_grid(&out.join("arrival_time_s.asc"), &geo, -9999.0, |i, j| {
        let t = w.state.arrival_s[d.idx(i, j)];
        t.is_finite().then_some(t as f64)
    })?;
    write_atomic(
        &out.join("arrival_time_s.prj"),
        local_prj(&w.centre).as_bytes(),
    )?;
    Ok(())
}

/// The GIS products of a fire: GeoTIFFs of arrival time (s), final state (0 no fuel, 1 unburnt,
/// 2 burning, 3 burnt out), peak heat release (W/m^2) and water received (kg/m^2 = L/m^2), in the
/// local transverse Mercator CRS about the domain centre; and the perimeters at `times_s` (plus
/// the end) as WGS84 GeoJSON. Returns the file names written.
pub fn write_gis(out: &Path, w: &FireWorld, times_s: &[f64]) -> Result<Vec<String>, SimError> {
    let d = w.fuel.dims;
    let geo = w.grid_geo();
    let crs = Crs::LocalTm {
        lat0_deg: w.centre.lat_deg,
        lon0_deg: w.centre.lon_deg,
    };
    let band = |f: &dyn Fn(usize) -> f32| -> Vec<f32> {
        (0..d.ny)
            .flat_map(|j| (0..d.nx).map(move |i| (i, j)))
            .map(|(i, j)| f(d.idx(i, j)))
            .collect()
    };
    let st = &w.state;
    let rasters: [(&str, Vec<f32>); 4] = [
        (
            "arrival_time_s.tif",
            band(&|k| {
                if st.arrival_s[k].is_finite() {
                    st.arrival_s[k]
                } else {
                    -9999.0
                }
            }),
        ),
        ("final_state.tif", band(&|k| st.cell[k] as f32)),
        ("peak_hrr_w_m2.tif", band(&|k| st.peak_hrr_w_m2[k])),
        ("water_kg_m2.tif", band(&|k| st.water_kg_m2[k])),
    ];
    let mut files = Vec::new();
    for (name, data) in rasters {
        let nodata = (name == "arrival_time_s.tif").then_some(-9999.0);
        write_geotiff(&out.join(name), &geo, &crs, nodata, &[data])?;
        files.push(name.to_string());
    }
    let arrival: Vec<f64> = band(&|k| st.arrival_s[k])
        .into_iter()
        .map(|t| t as f64)
        .collect();
    let mut times: Vec<f64> = times_s.iter().copied().filter(|&t| t <= st.t_s).collect();
    times.push(st.t_s);
    times.sort_by(f64::total_cmp);
    times.dedup();
    let perims = perimeters(&arrival, &geo, &times).map_err(SimError::Model)?;
    // The GeoTIFFs' own transverse Mercator, so perimeters and rasters agree exactly.
    let plane = w.plane_crs();
    write_perimeters_geojson(
        &out.join("perimeters.geojson"),
        &times,
        &perims,
        &|x, y| {
            let (lat, lon) = plane.inverse(x, y);
            (lon, lat)
        },
        &json!({"kind": "fire perimeter"}),
    )?;
    files.push("perimeters.geojson".into());
    Ok(files)
}

/// Legend of [`FireWorld::map_image`].
pub const MAP_LEGEND: [([u8; 3], &str); 5] = [
    ([20, 20, 20], "burnt out"),
    ([230, 90, 20], "burning"),
    ([90, 160, 70], "unburnt fuel"),
    ([165, 150, 130], "no fuel"),
    ([45, 80, 180], "water dropped"),
];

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
        crate::weather::apply(&mut w, s, file, t)?;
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
