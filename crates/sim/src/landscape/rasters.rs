//! Opening the scenario's rasters and placing them on the domain's plane.

use crate::error::SimError;
use crate::scenario::{Domain, Scenario};
use airattack_io::proj::MapCrs;
use airattack_io::raster_in::{read_raster, InputRaster};
use std::path::{Path, PathBuf};

/// The CRS of the domain's plane: transverse Mercator about the domain centre, scale 1, WGS84
/// (what `output::gis::write_gis` declares in its GeoTIFFs).
pub fn domain_crs(d: &Domain) -> MapCrs {
    MapCrs::domain_plane(d.center_lat_deg, d.center_lon_deg)
}

/// A point in a raster CRS -> domain coordinates (m east and north of the domain's south-west
/// corner, the frame of `[[ignition]]` and fuel patches).
pub fn to_domain_xy(crs: &MapCrs, d: &Domain, x: f64, y: f64) -> (f64, f64) {
    let (lat, lon) = crs.inverse(x, y);
    let (e, n) = domain_crs(d).forward(lat, lon);
    (
        e + d.nx as f64 * d.cell_m / 2.0,
        n + d.ny as f64 * d.cell_m / 2.0,
    )
}

/// Centres of the domain's cells in `crs`, south row first.
pub fn cell_centres_in(crs: &MapCrs, d: &Domain) -> Vec<(f64, f64)> {
    let plane = domain_crs(d);
    let (hx, hy) = (d.nx as f64 * d.cell_m / 2.0, d.ny as f64 * d.cell_m / 2.0);
    let mut out = Vec::with_capacity(d.nx * d.ny);
    for j in 0..d.ny {
        for i in 0..d.nx {
            let e = (i as f64 + 0.5) * d.cell_m - hx;
            let n = (j as f64 + 0.5) * d.cell_m - hy;
            let (lat, lon) = plane.inverse(e, n);
            out.push(crs.forward(lat, lon));
        }
    }
    out
}

/// Resolve a scenario path against its base folder.
pub fn resolve(s: &Scenario, rel: &str) -> PathBuf {
    let p = Path::new(rel);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        s.base_dir.join(p)
    }
}

/// Open a raster named by `field`, with a message naming the file and where it was looked for.
pub fn open_raster(
    s: &Scenario,
    file: &str,
    field: &str,
    rel: &str,
) -> Result<InputRaster, SimError> {
    let path = resolve(s, rel);
    if !path.exists() {
        let base = if s.base_dir.as_os_str().is_empty() {
            "the working directory".to_string()
        } else {
            s.base_dir.display().to_string()
        };
        return Err(SimError::config(
            file,
            field,
            rel,
            format!(
                "an existing raster file (looked for {}; relative paths are resolved against {base})",
                path.display()
            ),
        ));
    }
    read_raster(&path)
        .map_err(|e| SimError::config(file, field, rel, format!("a readable raster: {e}")))
}
