//! FARSITE/FlamMap landscape files (`.lcp`): a 7316-byte little-endian header, then 16-bit signed
//! integers interleaved by pixel, rows from north to south. Five bands always (elevation, slope,
//! aspect, fuel model, canopy cover), three more with crown fuels (canopy height, canopy base
//! height, canopy bulk density) and two with ground fuels (duff, coarse woody debris).
//!
//! The layout and the unit codes follow the format's description in GDAL's LCP driver
//! documentation (C. Toney 2009, `doc/source/drivers/raster/lcp.rst`): header offsets 0-7315,
//! `EUnits` 0 m / 1 ft; `SUnits` 0 degrees / 1 percent; `AUnits` 0 GRASS categories / 1 GRASS
//! degrees / 2 azimuth degrees; `CUnits` 0 categories (0-4) / 1 percent; `HUnits` and `BUnits`
//! 1 m / 2 ft / 3 m x 10 / 4 ft x 10; `PUnits` 1 kg/m^3 / 2 lb/ft^3 / 3 kg/m^3 x 100 /
//! 4 lb/ft^3 x 1000; `DUnits` 1 Mg/ha x 10 / 2 t/ac x 10; `GridUnits` 0 m / 1 ft / 2 km.
//! The file has no CRS (a `.prj` beside it gives one) and no nodata value (-9999 by convention).

use crate::ascii_grid::GridGeo;
use crate::atomic::{write_atomic, IoError};
use std::path::Path;

/// Size of the header, bytes.
pub const HEADER_BYTES: usize = 7316;

/// Band names in file order (GDAL's names).
pub const BAND_NAMES: [&str; 10] = [
    "ELEVATION",
    "SLOPE",
    "ASPECT",
    "FUEL_MODEL",
    "CANOPY_COV",
    "CANOPY_HT",
    "CBH",
    "CBD",
    "DUFF",
    "CWD",
];

/// Unit and option codes of an LCP header (see the module documentation for their meaning).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LcpUnits {
    /// Linear unit of the coordinates and cell size: 0 m, 1 ft, 2 km.
    pub grid: i32,
    /// Elevation: 0 m, 1 ft.
    pub elevation: i16,
    /// Slope: 0 degrees, 1 percent.
    pub slope: i16,
    /// Aspect: 0 GRASS categories, 1 GRASS degrees, 2 azimuth degrees.
    pub aspect: i16,
    /// Fuel model options (custom models / conversion file flags).
    pub fuel_options: i16,
    /// Canopy cover: 0 categories (0-4), 1 percent.
    pub cover: i16,
    /// Canopy height: 1 m, 2 ft, 3 m x 10, 4 ft x 10.
    pub height: i16,
    /// Canopy base height: 1 m, 2 ft, 3 m x 10, 4 ft x 10.
    pub base: i16,
    /// Canopy bulk density: 1 kg/m^3, 2 lb/ft^3, 3 kg/m^3 x 100, 4 lb/ft^3 x 1000.
    pub density: i16,
    /// Duff: 1 Mg/ha x 10, 2 t/ac x 10.
    pub duff: i16,
    /// Coarse woody options.
    pub woody: i16,
}

impl Default for LcpUnits {
    /// LANDFIRE's conventions: metres, degrees, azimuth degrees, percent cover, canopy heights in
    /// m x 10, bulk density in kg/m^3 x 100, duff in Mg/ha x 10.
    fn default() -> Self {
        LcpUnits {
            grid: 0,
            elevation: 0,
            slope: 0,
            aspect: 2,
            fuel_options: 0,
            cover: 1,
            height: 3,
            base: 3,
            density: 3,
            duff: 1,
            woody: 0,
        }
    }
}

/// A landscape read from an `.lcp`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lcp {
    /// Placement (lower-left corner; coordinates in metres when the file's grid unit is m or km,
    /// feet when it is ft).
    pub geo: GridGeo,
    /// Bands in file order, each south row first.
    pub bands: Vec<Vec<f64>>,
    /// Names of the bands present.
    pub band_names: Vec<&'static str>,
    /// Unit codes.
    pub units: LcpUnits,
    /// The header's latitude field, degrees (negative south).
    pub latitude: i32,
    /// The header's description.
    pub description: String,
}

impl Lcp {
    /// Index of a band by its name (see [`BAND_NAMES`]).
    pub fn band(&self, name: &str) -> Option<usize> {
        self.band_names.iter().position(|n| *n == name)
    }

    /// The header's units in words, for the user.
    pub fn units_note(&self) -> String {
        let u = &self.units;
        let h = |c: i16| match c {
            1 => "m",
            2 => "ft",
            3 => "m x 10",
            4 => "ft x 10",
            _ => "unknown",
        };
        format!(
            "LCP units: elevation {}, slope {}, aspect {}, canopy cover {}, canopy height {}, base height {}, bulk density {}",
            if u.elevation == 1 { "ft" } else { "m" },
            if u.slope == 1 { "percent" } else { "degrees" },
            match u.aspect {
                0 => "GRASS categories",
                1 => "GRASS degrees",
                _ => "azimuth degrees",
            },
            if u.cover == 0 { "categories 0-4" } else { "percent" },
            h(u.height),
            h(u.base),
            match u.density {
                1 => "kg/m^3",
                2 => "lb/ft^3",
                3 => "kg/m^3 x 100",
                4 => "lb/ft^3 x 1000",
                _ => "unknown",
            }
        )
    }
}

fn i32_at(b: &[u8], o: usize) -> i32 {
    i32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]])
}
fn i16_at(b: &[u8], o: usize) -> i16 {
    i16::from_le_bytes([b[o], b[o + 1]])
}
fn f64_at(b: &[u8], o: usize) -> f64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[o..o + 8]);
    f64::from_le_bytes(a)
}

/// Read an `.lcp`. Errors name the file and what is wrong (flags, sizes, units out of range).
pub fn read_lcp(path: &Path) -> Result<Lcp, IoError> {
    let bytes = std::fs::read(path).map_err(|source| IoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |message: String| IoError::Parse {
        path: path.to_path_buf(),
        message,
    };
    if bytes.len() < HEADER_BYTES {
        return Err(bad(format!(
            "{} bytes: shorter than the 7316-byte LCP header (corrupt or not an LCP)",
            bytes.len()
        )));
    }
    let flag = |o: usize, what: &str| -> Result<bool, IoError> {
        match i32_at(&bytes, o) {
            20 => Ok(false),
            21 => Ok(true),
            v => Err(bad(format!(
                "{what} flag {v} at byte {o} (allowed 20 or 21): not an LCP or corrupt"
            ))),
        }
    };
    let crown = flag(0, "crown fuels")?;
    let ground = flag(4, "ground fuels")?;
    let latitude = i32_at(&bytes, 8);
    let (ncols, nrows) = (i32_at(&bytes, 4164), i32_at(&bytes, 4168));
    if ncols <= 0 || nrows <= 0 || ncols > 100_000 || nrows > 100_000 {
        return Err(bad(format!(
            "grid of {ncols} x {nrows} cells (corrupt header)"
        )));
    }
    let (east, west, north, south) = (
        f64_at(&bytes, 4172),
        f64_at(&bytes, 4180),
        f64_at(&bytes, 4188),
        f64_at(&bytes, 4196),
    );
    let grid = i32_at(&bytes, 4204);
    let (xres, yres) = (f64_at(&bytes, 4208), f64_at(&bytes, 4216));
    if !(xres.is_finite() && xres > 0.0 && (xres - yres).abs() <= 1e-6 * xres) {
        return Err(bad(format!(
            "cell size {xres} x {yres}: only square cells are supported"
        )));
    }
    if ![east, west, north, south].iter().all(|v| v.is_finite()) || east <= west || north <= south {
        return Err(bad(format!(
            "extent west {west} east {east} south {south} north {north} (corrupt header)"
        )));
    }
    let (ncols, nrows) = (ncols as usize, nrows as usize);
    for (span, n, what) in [
        (east - west, ncols, "east-west"),
        (north - south, nrows, "north-south"),
    ] {
        if (span - n as f64 * xres).abs() > 0.5 * xres {
            return Err(bad(format!(
                "{what} extent {span} does not match {n} cells of {xres} (corrupt header)"
            )));
        }
    }
    let units = LcpUnits {
        grid,
        elevation: i16_at(&bytes, 4224),
        slope: i16_at(&bytes, 4226),
        aspect: i16_at(&bytes, 4228),
        fuel_options: i16_at(&bytes, 4230),
        cover: i16_at(&bytes, 4232),
        height: i16_at(&bytes, 4234),
        base: i16_at(&bytes, 4236),
        density: i16_at(&bytes, 4238),
        duff: i16_at(&bytes, 4240),
        woody: i16_at(&bytes, 4242),
    };
    let check = |v: i16, lo: i16, hi: i16, what: &str| {
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(bad(format!("{what} unit code {v} (allowed {lo} to {hi})")))
        }
    };
    if !(0..=2).contains(&grid) {
        return Err(bad(format!(
            "grid unit code {grid} (allowed 0 m, 1 ft, 2 km)"
        )));
    }
    check(units.elevation, 0, 1, "elevation")?;
    check(units.slope, 0, 1, "slope")?;
    check(units.aspect, 0, 2, "aspect")?;
    check(units.cover, 0, 1, "canopy cover")?;
    if crown {
        check(units.height, 1, 4, "canopy height")?;
        check(units.base, 1, 4, "canopy base height")?;
        check(units.density, 1, 4, "canopy bulk density")?;
    }
    let nb = 5 + if crown { 3 } else { 0 } + if ground { 2 } else { 0 };
    let mut names: Vec<&'static str> = BAND_NAMES[..5].to_vec();
    if crown {
        names.extend_from_slice(&BAND_NAMES[5..8]);
    }
    if ground {
        names.extend_from_slice(&BAND_NAMES[8..10]);
    }
    let need = HEADER_BYTES + ncols * nrows * nb * 2;
    if bytes.len() != need {
        return Err(bad(format!(
            "{} bytes where a {ncols} x {nrows} landscape of {nb} bands needs {need} (truncated or corrupt)",
            bytes.len()
        )));
    }
    let mut bands = vec![vec![0.0f64; ncols * nrows]; nb];
    for row in 0..nrows {
        let j = nrows - 1 - row;
        for i in 0..ncols {
            let o = HEADER_BYTES + ((row * ncols + i) * nb) * 2;
            for (b, band) in bands.iter_mut().enumerate() {
                band[j * ncols + i] = i16_at(&bytes, o + 2 * b) as f64;
            }
        }
    }
    let desc = &bytes[6804..7316];
    let end = desc.iter().position(|&c| c == 0).unwrap_or(desc.len());
    let scale = if grid == 2 { 1000.0 } else { 1.0 };
    Ok(Lcp {
        geo: GridGeo {
            ncols,
            nrows,
            xll_m: west * scale,
            yll_m: (north - nrows as f64 * xres) * scale,
            cell_m: xres * scale,
        },
        bands,
        band_names: names,
        units,
        latitude,
        description: String::from_utf8_lossy(&desc[..end]).trim().to_string(),
    })
}

/// Write an `.lcp` of 5, 7, 8 or 10 bands (each south row first, values rounded to 16-bit
/// integers), with the legacy per-band statistics (minimum, maximum, up to 100 class values).
pub fn write_lcp(path: &Path, l: &Lcp) -> Result<(), IoError> {
    let bad = |message: String| IoError::Encode {
        path: path.to_path_buf(),
        message,
    };
    let nb = l.bands.len();
    let (crown, ground) = match nb {
        5 => (false, false),
        7 => (false, true),
        8 => (true, false),
        10 => (true, true),
        n => return Err(bad(format!("{n} bands (an LCP holds 5, 7, 8 or 10)"))),
    };
    let (nc, nr) = (l.geo.ncols, l.geo.nrows);
    if l.bands.iter().any(|b| b.len() != nc * nr) {
        return Err(bad(format!("every band needs {} values", nc * nr)));
    }
    let mut h = vec![0u8; HEADER_BYTES];
    let put_i32 = |h: &mut [u8], o: usize, v: i32| h[o..o + 4].copy_from_slice(&v.to_le_bytes());
    let put_i16 = |h: &mut [u8], o: usize, v: i16| h[o..o + 2].copy_from_slice(&v.to_le_bytes());
    let put_f64 = |h: &mut [u8], o: usize, v: f64| h[o..o + 8].copy_from_slice(&v.to_le_bytes());
    put_i32(&mut h, 0, if crown { 21 } else { 20 });
    put_i32(&mut h, 4, if ground { 21 } else { 20 });
    put_i32(&mut h, 8, l.latitude);
    let file_band = |slot: usize| -> Option<usize> {
        match slot {
            0..=4 => Some(slot),
            5..=7 if crown => Some(slot),
            8..=9 if ground => Some(if crown { slot } else { slot - 3 }),
            _ => None,
        }
    };
    for slot in 0..10 {
        let Some(b) = file_band(slot) else { continue };
        let vals: Vec<i16> = l.bands[b].iter().map(|v| v.round() as i16).collect();
        let (lo, hi) = vals
            .iter()
            .fold((i16::MAX, i16::MIN), |a, &v| (a.0.min(v), a.1.max(v)));
        let mut classes: Vec<i16> = vals.clone();
        classes.sort_unstable();
        classes.dedup();
        let o = 44 + slot * 412;
        put_i32(&mut h, o, lo as i32);
        put_i32(&mut h, o + 4, hi as i32);
        if classes.len() <= 100 {
            put_i32(&mut h, o + 8, classes.len() as i32);
            for (k, c) in classes.iter().enumerate() {
                put_i32(&mut h, o + 12 + 4 * k, *c as i32);
            }
        } else {
            put_i32(&mut h, o + 8, -1);
        }
    }
    let g = &l.geo;
    put_i32(&mut h, 4164, nc as i32);
    put_i32(&mut h, 4168, nr as i32);
    put_f64(&mut h, 4172, g.xll_m + nc as f64 * g.cell_m);
    put_f64(&mut h, 4180, g.xll_m);
    put_f64(&mut h, 4188, g.yll_m + nr as f64 * g.cell_m);
    put_f64(&mut h, 4196, g.yll_m);
    put_i32(&mut h, 4204, l.units.grid);
    put_f64(&mut h, 4208, g.cell_m);
    put_f64(&mut h, 4216, g.cell_m);
    let u = &l.units;
    for (o, v) in [
        (4224, u.elevation),
        (4226, u.slope),
        (4228, u.aspect),
        (4230, u.fuel_options),
        (4232, u.cover),
        (4234, u.height),
        (4236, u.base),
        (4238, u.density),
        (4240, u.duff),
        (4242, u.woody),
    ] {
        put_i16(&mut h, o, v);
    }
    let d = l.description.as_bytes();
    let n = d.len().min(511);
    h[6804..6804 + n].copy_from_slice(&d[..n]);
    let mut out = h;
    out.reserve(nc * nr * nb * 2);
    for row in 0..nr {
        let j = nr - 1 - row;
        for i in 0..nc {
            for band in &l.bands {
                out.extend_from_slice(&(band[j * nc + i].round() as i16).to_le_bytes());
            }
        }
    }
    write_atomic(path, &out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(nb: usize) -> Lcp {
        let geo = GridGeo {
            ncols: 3,
            nrows: 2,
            xll_m: 500_000.0,
            yll_m: 4_200_000.0,
            cell_m: 30.0,
        };
        let bands: Vec<Vec<f64>> = (0..nb)
            .map(|b| (0..6).map(|k| (b * 100 + k) as f64).collect())
            .collect();
        let mut names = BAND_NAMES[..5].to_vec();
        if nb >= 8 {
            names.extend_from_slice(&BAND_NAMES[5..8]);
        }
        if nb == 7 || nb == 10 {
            names.extend_from_slice(&BAND_NAMES[8..10]);
        }
        Lcp {
            geo,
            bands,
            band_names: names,
            units: LcpUnits::default(),
            latitude: 38,
            description: "test landscape".into(),
        }
    }

    #[test]
    fn lcp_round_trips_bands_placement_units_and_description() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        for nb in [5, 7, 8, 10] {
            let p = dir.join(format!("t{nb}.lcp"));
            let l = sample(nb);
            write_lcp(&p, &l).unwrap();
            assert_eq!(
                std::fs::metadata(&p).unwrap().len() as usize,
                HEADER_BYTES + 6 * nb * 2
            );
            let r = read_lcp(&p).unwrap();
            assert_eq!(r, l, "{nb} bands");
        }
    }

    #[test]
    fn truncated_or_foreign_files_are_refused_by_name() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let p = dir.join("cut.lcp");
        write_lcp(&p, &sample(8)).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() - 3]).unwrap();
        let e = read_lcp(&p).unwrap_err().to_string();
        assert!(e.contains("cut.lcp") && e.contains("truncated"), "{e}");
        let q = dir.join("notlcp.lcp");
        std::fs::write(&q, vec![7u8; HEADER_BYTES + 100]).unwrap();
        let e = read_lcp(&q).unwrap_err().to_string();
        assert!(e.contains("notlcp.lcp") && e.contains("flag"), "{e}");
        std::fs::write(&q, b"short").unwrap();
        assert!(read_lcp(&q).unwrap_err().to_string().contains("7316"));
    }
}
