//! The air's fields as CF NetCDF (`air_fields_*.nc`, one file per time) and the plume
//! diagnostics of `summary.json`, for air-only and coupled runs alike.
//!
//! One file per time, because a coupled run's air grid is a window of the fire grid that grows
//! (`world::window`): each file holds the window at that time with its true coordinates (x, y
//! of the cell centres in the GeoTIFFs' plane, the transverse Mercator about the domain centre),
//! so no file carries a fire-sized grid of fill, nothing is held in memory between writes, and a
//! run cut short keeps the files it wrote. Each file still has an unlimited `time` dimension
//! (length 1), so the files of an air-only run (one fixed grid) concatenate along time
//! (`xarray.open_mfdataset(..., combine="nested", concat_dim="time")`).

use crate::error::SimError;
use airattack_air::diagnostics::{
    centre_fields, centreline, peak_updraft, plume_top, CentreFields, PlumeGrid,
};
use airattack_air::{Params, State};
use airattack_io::netcdf::{write_fields_nc, NcAttr, NcField, NcFile, NcGrid, NcPlane};
use serde_json::json;
use std::path::Path;

/// CF time origin of every file: run time 0 (ignition) shown as 2000-01-01, as the KML does.
pub const TIME_ORIGIN: &str = "2000-01-01 00:00:00";

/// Temperature excess that bounds the plume for its top, K.
pub const PLUME_TOP_THRESHOLD_K: f64 = 0.5;

/// Downwind distances of the plume centreline in `summary.json`, m.
pub const CENTRELINE_DISTANCES_M: [f64; 6] = [50.0, 100.0, 200.0, 300.0, 500.0, 1000.0];

/// Where the air grid lies: the easting and northing of its south-west corner in the output
/// plane, and the plane.
#[derive(Clone, Debug)]
pub struct AirGeo {
    /// Easting of the grid's west edge, m.
    pub x0_m: f64,
    /// Northing of the grid's south edge, m.
    pub y0_m: f64,
    /// The plane x and y are in.
    pub plane: NcPlane,
    /// Text global attributes (title, source, the frame's description).
    pub attrs: Vec<(&'static str, String)>,
    /// Numeric global attributes (the geographic origin).
    pub numbers: Vec<(&'static str, f64)>,
}

impl AirGeo {
    /// Where the air world `a` over the fire world `f` lies: its window in the GeoTIFFs'
    /// plane (the transverse Mercator about the domain centre), the origin in the attributes.
    pub fn of_world(
        a: &crate::world::air_world::AirWorld,
        f: &crate::world::fire_world::FireWorld,
        scenario: &str,
    ) -> Self {
        let g = f.grid_geo();
        let c = a.params.cell_m();
        Self {
            x0_m: g.xll_m + a.window.i0 as f64 * c,
            y0_m: g.yll_m + a.window.j0 as f64 * c,
            plane: NcPlane::LocalTm {
                lat0_deg: f.centre.lat_deg,
                lon0_deg: f.centre.lon_deg,
                wkt: crate::output::gis::local_prj(&f.centre),
            },
            attrs: vec![
                ("title", format!("airattack coupled run {scenario}: the air over its window of the fire grid")),
                ("source", "airattack fire-scene air model (Liu, Liu & Tian 2024, section 3.2)".into()),
                ("coordinates_note", "x, y: m in the transverse Mercator plane about the domain centre (WGS84, scale 1, no false origin), the GeoTIFFs' CRS; the air window's cells only, with their true coordinates; z: m above sea level; solid terrain cells are _FillValue".into()),
            ],
            numbers: vec![
                ("geographic_origin_lat_deg", f.centre.lat_deg),
                ("geographic_origin_lon_deg", f.centre.lon_deg),
                ("window_i0", a.window.i0 as f64),
                ("window_j0", a.window.j0 as f64),
            ],
        }
    }
}

/// The file name of the fields at `t_s` (`label` names the twin, empty for an air-only run):
/// `air_fields_t001000s.nc`, `air_fields_drops_t001000s.nc`; tenths of a second when the
/// time is not whole.
pub fn file_name(label: &str, t_s: f64) -> String {
    let tag = if (t_s - t_s.round()).abs() < 1e-6 {
        format!("t{:06}s", t_s.round() as i64)
    } else {
        format!("t{:08.1}s", t_s)
    };
    if label.is_empty() {
        format!("air_fields_{tag}.nc")
    } else {
        format!("air_fields_{label}_{tag}.nc")
    }
}

/// Write the air state `st` at cell centres to `path` (see the module); returns the bytes.
pub fn write_air_fields(
    path: &Path,
    st: &State,
    p: &Params,
    geo: &AirGeo,
) -> Result<u64, SimError> {
    let f = centre_fields(st, p);
    let a = p.cell_m();
    let d = p.dims;
    let x: Vec<f64> = (0..d.nx).map(|i| geo.x0_m + (i as f64 + 0.5) * a).collect();
    let y: Vec<f64> = (0..d.ny).map(|j| geo.y0_m + (j as f64 + 0.5) * a).collect();
    let z: Vec<f64> = (1..=d.nz).map(|pk| p.ambient.z_m[pk]).collect();
    let fields = nc_fields(&f);
    let attrs: Vec<(&str, NcAttr)> = geo
        .attrs
        .iter()
        .map(|(k, v)| (*k, NcAttr::Text(v.clone())))
        .chain(geo.numbers.iter().map(|(k, v)| (*k, NcAttr::Number(*v))))
        .chain([
            ("air_floor_m", NcAttr::Number(p.config().base_m)),
            ("cell_m", NcAttr::Number(a)),
            ("inflow_from_deg", NcAttr::Number(p.inflow_from_deg())),
            (
                "inflow_speed_mps",
                NcAttr::Number(p.config().inflow_speed_mps),
            ),
        ])
        .collect();
    let file = NcFile {
        grid: NcGrid {
            x_m: &x,
            y_m: &y,
            z_m: &z,
            time_s: st.time_s,
            time_origin: TIME_ORIGIN,
        },
        plane: geo.plane.clone(),
        fields: &fields,
        attrs: &attrs,
    };
    Ok(write_fields_nc(path, &file)?)
}

/// The variables of a file, with their CF names and units.
fn nc_fields(f: &CentreFields) -> Vec<NcField<'_>> {
    let v = |name, long_name, standard_name, units, values| NcField {
        name,
        long_name,
        standard_name,
        units,
        values,
    };
    vec![
        v(
            "u",
            "eastward wind at the cell centre",
            Some("eastward_wind"),
            "m s-1",
            &f.u_mps[..],
        ),
        v(
            "v",
            "northward wind at the cell centre",
            Some("northward_wind"),
            "m s-1",
            &f.v_mps,
        ),
        v(
            "w",
            "upward wind at the cell centre",
            Some("upward_air_velocity"),
            "m s-1",
            &f.w_mps,
        ),
        v(
            "air_temperature",
            "air temperature",
            Some("air_temperature"),
            "K",
            &f.temperature_k,
        ),
        v(
            "temperature_excess",
            "air temperature above the undisturbed ambient at the same height",
            None,
            "K",
            &f.temperature_excess_k,
        ),
        v(
            "smoke",
            "smoke (soot, as elemental carbon) mass concentration",
            Some("mass_concentration_of_elemental_carbon_dry_aerosol_particles_in_air"),
            "kg m-3",
            &f.smoke_kg_m3,
        ),
        v(
            "visibility",
            "visibility through the smoke (FDS: 3 / (8700 m2 kg-1 x smoke), at most 100 km)",
            Some("visibility_in_air"),
            "m",
            &f.visibility_m,
        ),
        v("o2", "O2 mole fraction", None, "1", &f.o2_fraction),
        v(
            "co",
            "CO mole fraction",
            Some("mole_fraction_of_carbon_monoxide_in_air"),
            "1",
            &f.co_fraction,
        ),
        v(
            "co2",
            "CO2 mole fraction",
            Some("mole_fraction_of_carbon_dioxide_in_air"),
            "1",
            &f.co2_fraction,
        ),
    ]
}

/// The `plume` object of `summary.json` for the state `st`: the centreline at
/// [`CENTRELINE_DISTANCES_M`] downwind of `source_m` (m from the air grid's south-west
/// corner, None when nothing burns) along the inflow, the peak updraft at each of
/// `working_agl_m`, and the plume top above [`PLUME_TOP_THRESHOLD_K`].
pub fn plume_summary(
    st: &State,
    p: &Params,
    source_m: Option<[f64; 2]>,
    working_agl_m: &[f64],
) -> serde_json::Value {
    let f = centre_fields(st, p);
    let g = PlumeGrid::of(p);
    let to = airattack_air::params::wind_to_unit(p.inflow_from_deg());
    let line = source_m.map(|s| {
        centreline(
            g,
            &f.temperature_excess_k,
            Some(&f.smoke_kg_m3),
            s,
            to,
            &CENTRELINE_DISTANCES_M,
        )
    });
    let updrafts: Vec<_> = working_agl_m
        .iter()
        .map(|&h| peak_updraft(g, &f.w_mps, h))
        .collect();
    json!({
        "time_s": st.time_s,
        "source_m": source_m,
        "source_note": "the heat centroid of the fire, m from the air grid's south-west corner; heights are above the local ground",
        "downwind_toward": to,
        "centreline": line,
        "peak_updraft": updrafts,
        "top": plume_top(g, &f.temperature_excess_k, PLUME_TOP_THRESHOLD_K),
        "top_threshold_k": PLUME_TOP_THRESHOLD_K,
        "domain_top_m": p.dims.nz as f64 * p.cell_m(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_sort_by_time_and_name_the_twin() {
        assert_eq!(file_name("", 60.0), "air_fields_t000060s.nc");
        assert_eq!(file_name("drops", 1000.0), "air_fields_drops_t001000s.nc");
        assert_eq!(file_name("", 60.5), "air_fields_t000060.5s.nc");
    }
}
