//! Gridded fields as CF-convention NetCDF-3 (classic format; 64-bit offset past 2 GiB), written
//! with the pure-Rust `netcdf3` crate into memory and then to disk atomically
//! ([`write_atomic`]), and read back ([`read_fields_nc`]) for the subset written here.
//!
//! One file holds one time: dimensions `time` (unlimited, length 1), `z`, `y`, `x`; coordinate
//! variables `x`, `y` (m, projected or local east-north), `z` (m above sea level) and `time`
//! (`seconds since ...`); every field is `float name(time, z, y, x)` with `units`,
//! `long_name`, `standard_name` where CF has one, and `_FillValue` (NetCDF's default float fill)
//! wherever the value handed over is not finite (solid terrain cells). With a transverse
//! Mercator plane a `crs` grid-mapping variable (CF 1.8 appendix F, with `crs_wkt`) is written
//! and each field names it in `grid_mapping`. Readers: xarray (scipy engine), GDAL, ParaView.

use crate::atomic::{write_atomic, IoError};
use netcdf3::{DataSet, FileReader, FileWriter, Version, NC_FILL_F32};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::io::{Cursor, Seek, SeekFrom, Write};
use std::path::Path;
use std::rc::Rc;

/// One field at one time: values x fastest, then y, then z (`nz * ny * nx` of them); a
/// non-finite value is written as `_FillValue`.
#[derive(Clone, Copy, Debug)]
pub struct NcField<'a> {
    /// Variable name.
    pub name: &'a str,
    /// CF `long_name`.
    pub long_name: &'a str,
    /// CF `standard_name`, where the CF table has one.
    pub standard_name: Option<&'a str>,
    /// UDUNITS string (`m s-1`, `K`, `kg m-3`, `1`).
    pub units: &'a str,
    /// The values.
    pub values: &'a [f32],
}

/// The grid's coordinates: cell centres.
#[derive(Clone, Copy, Debug)]
pub struct NcGrid<'a> {
    /// Easting of the columns, m.
    pub x_m: &'a [f64],
    /// Northing of the rows, m.
    pub y_m: &'a [f64],
    /// Height of the layers above sea level, m.
    pub z_m: &'a [f64],
    /// The time of the fields, s after `time_origin`.
    pub time_s: f64,
    /// CF time origin, as in `seconds since 2000-01-01 00:00:00`.
    pub time_origin: &'a str,
}

/// The plane x and y are measured in.
#[derive(Clone, Debug, PartialEq)]
pub enum NcPlane {
    /// Transverse Mercator on WGS84 with scale 1 at (`lat0_deg`, `lon0_deg`) and no false origin
    /// (the GeoTIFFs' local plane), with its ESRI WKT.
    LocalTm {
        /// Latitude of origin, degrees.
        lat0_deg: f64,
        /// Central meridian, degrees.
        lon0_deg: f64,
        /// The same CRS as WKT (`crs_wkt`).
        wkt: String,
    },
    /// A local east-north frame with no geographic anchor (an air-only run's box).
    Local,
}

/// A global attribute's value.
#[derive(Clone, Debug, PartialEq)]
pub enum NcAttr {
    /// Text.
    Text(String),
    /// A number.
    Number(f64),
}

/// A file's content: the grid, its plane, the fields and the global attributes
/// (`Conventions = "CF-1.8"` is added).
#[derive(Clone, Debug)]
pub struct NcFile<'a> {
    /// Coordinates.
    pub grid: NcGrid<'a>,
    /// The plane of x and y.
    pub plane: NcPlane,
    /// Fields.
    pub fields: &'a [NcField<'a>],
    /// Global attributes (`title`, `source`, ...).
    pub attrs: &'a [(&'a str, NcAttr)],
}

/// A file read back by [`read_fields_nc`].
#[derive(Clone, Debug, Default)]
pub struct NcRead {
    /// Easting of the columns, m.
    pub x_m: Vec<f64>,
    /// Northing of the rows, m.
    pub y_m: Vec<f64>,
    /// Height of the layers, m.
    pub z_m: Vec<f64>,
    /// Times, s.
    pub time_s: Vec<f64>,
    /// Every float field over (time, z, y, x), `_FillValue` read as NaN.
    pub fields: BTreeMap<String, Vec<f32>>,
    /// Each field's `units`.
    pub units: BTreeMap<String, String>,
    /// Text global attributes.
    pub text: BTreeMap<String, String>,
}

/// A growable in-memory file the `netcdf3` writer can own while we keep a handle on its bytes.
#[derive(Clone, Default)]
struct SharedBuf(Rc<RefCell<Cursor<Vec<u8>>>>);

impl Write for SharedBuf {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Seek for SharedBuf {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.0.borrow_mut().seek(pos)
    }
}

/// The bytes of `f` as a NetCDF-3 file (classic format below 2 GiB, 64-bit offset above).
pub fn encode_fields_nc(f: &NcFile) -> Result<Vec<u8>, String> {
    let (nx, ny, nz) = (f.grid.x_m.len(), f.grid.y_m.len(), f.grid.z_m.len());
    let n = nx * ny * nz;
    if let Some(bad) = f.fields.iter().find(|v| v.values.len() != n) {
        return Err(format!(
            "field {} has {} values, the grid {nz} x {ny} x {nx} = {n}",
            bad.name,
            bad.values.len()
        ));
    }
    let e = |e: netcdf3::InvalidDataSet| format!("{e:?}");
    let mut ds = DataSet::new();
    ds.set_unlimited_dim("time", 1).map_err(e)?;
    ds.add_fixed_dim("z", nz).map_err(e)?;
    ds.add_fixed_dim("y", ny).map_err(e)?;
    ds.add_fixed_dim("x", nx).map_err(e)?;
    let tm = matches!(f.plane, NcPlane::LocalTm { .. });
    let axes: [(&str, &str, &str, &str, &str); 4] = [
        (
            "time",
            "time",
            "time since ignition",
            "T",
            &format!("seconds since {}", f.grid.time_origin),
        ),
        (
            "z",
            "altitude",
            "height of the cell centres above sea level",
            "Z",
            "m",
        ),
        (
            "y",
            if tm {
                "projection_y_coordinate"
            } else {
                "northward_distance"
            },
            "northing of the cell centres",
            "Y",
            "m",
        ),
        (
            "x",
            if tm {
                "projection_x_coordinate"
            } else {
                "eastward_distance"
            },
            "easting of the cell centres",
            "X",
            "m",
        ),
    ];
    for (name, std_name, long, axis, units) in axes {
        ds.add_var_f64(name, &[name]).map_err(e)?;
        if tm || !std_name.ends_with("_distance") {
            ds.add_var_attr_string(name, "standard_name", std_name)
                .map_err(e)?;
        }
        ds.add_var_attr_string(name, "long_name", long).map_err(e)?;
        ds.add_var_attr_string(name, "units", units).map_err(e)?;
        ds.add_var_attr_string(name, "axis", axis).map_err(e)?;
    }
    ds.add_var_attr_string("z", "positive", "up").map_err(e)?;
    if let NcPlane::LocalTm {
        lat0_deg,
        lon0_deg,
        wkt,
    } = &f.plane
    {
        ds.add_var_i32::<&str>("crs", &[]).map_err(e)?;
        let s = |ds: &mut DataSet, k: &str, v: &str| ds.add_var_attr_string("crs", k, v);
        let d = |ds: &mut DataSet, k: &str, v: f64| ds.add_var_attr_f64("crs", k, vec![v]);
        s(&mut ds, "grid_mapping_name", "transverse_mercator").map_err(e)?;
        d(&mut ds, "latitude_of_projection_origin", *lat0_deg).map_err(e)?;
        d(&mut ds, "longitude_of_central_meridian", *lon0_deg).map_err(e)?;
        d(&mut ds, "scale_factor_at_central_meridian", 1.0).map_err(e)?;
        d(&mut ds, "false_easting", 0.0).map_err(e)?;
        d(&mut ds, "false_northing", 0.0).map_err(e)?;
        d(&mut ds, "semi_major_axis", 6_378_137.0).map_err(e)?;
        d(&mut ds, "inverse_flattening", 298.257_223_563).map_err(e)?;
        s(&mut ds, "crs_wkt", wkt).map_err(e)?;
    }
    for v in f.fields {
        ds.add_var_f32(v.name, &["time", "z", "y", "x"])
            .map_err(e)?;
        ds.add_var_attr_string(v.name, "long_name", v.long_name)
            .map_err(e)?;
        if let Some(sn) = v.standard_name {
            ds.add_var_attr_string(v.name, "standard_name", sn)
                .map_err(e)?;
        }
        ds.add_var_attr_string(v.name, "units", v.units)
            .map_err(e)?;
        ds.add_var_attr_f32(v.name, "_FillValue", vec![NC_FILL_F32])
            .map_err(e)?;
        if tm {
            ds.add_var_attr_string(v.name, "grid_mapping", "crs")
                .map_err(e)?;
        }
    }
    ds.add_global_attr_string("Conventions", "CF-1.8")
        .map_err(e)?;
    for (k, a) in f.attrs {
        match a {
            NcAttr::Text(t) => ds.add_global_attr_string(k, t),
            NcAttr::Number(x) => ds.add_global_attr_f64(k, vec![*x]),
        }
        .map_err(e)?;
    }
    let bytes = 4 * n * f.fields.len() + 8 * (nx + ny + nz + 1);
    let version = if bytes < (1usize << 31) - (1 << 24) {
        Version::Classic
    } else {
        Version::Offset64Bit
    };
    let buf = SharedBuf::default();
    let w = |e: netcdf3::WriteError| format!("{e:?}");
    let mut wr = FileWriter::open_seek_write("memory.nc", Box::new(buf.clone())).map_err(w)?;
    wr.set_def(&ds, version, 0).map_err(w)?;
    wr.write_var_f64("x", f.grid.x_m).map_err(w)?;
    wr.write_var_f64("y", f.grid.y_m).map_err(w)?;
    wr.write_var_f64("z", f.grid.z_m).map_err(w)?;
    wr.write_var_f64("time", &[f.grid.time_s]).map_err(w)?;
    if tm {
        wr.write_var_i32("crs", &[0]).map_err(w)?;
    }
    let mut vals = Vec::with_capacity(n);
    for v in f.fields {
        vals.clear();
        vals.extend(
            v.values
                .iter()
                .map(|&x| if x.is_finite() { x } else { NC_FILL_F32 }),
        );
        wr.write_var_f32(v.name, &vals).map_err(w)?;
    }
    wr.close().map_err(w)?;
    drop(ds);
    let out = buf.0.borrow().get_ref().clone();
    Ok(out)
}

/// Write `f` to `path` as NetCDF-3 (see the module), atomically; returns the bytes written.
/// An unwritable path is an [`IoError::Write`] naming it, with nothing left behind.
pub fn write_fields_nc(path: &Path, f: &NcFile) -> Result<u64, IoError> {
    let bytes = encode_fields_nc(f).map_err(|message| IoError::Encode {
        path: path.to_path_buf(),
        message,
    })?;
    write_atomic(path, &bytes)?;
    Ok(bytes.len() as u64)
}

/// Read a file of the kind [`write_fields_nc`] writes: the coordinates, every float field
/// (fill values as NaN), their units and the text global attributes.
pub fn read_fields_nc(path: &Path) -> Result<NcRead, IoError> {
    let parse = |message: String| IoError::Parse {
        path: path.to_path_buf(),
        message,
    };
    let mut r = FileReader::open(path).map_err(|e| parse(format!("{e:?}")))?;
    // What the header says, taken before the data are read.
    let (floats, text) = {
        let ds = r.data_set();
        let floats: Vec<(String, f32, Option<String>)> = ds
            .get_var_names()
            .into_iter()
            .filter(|n| ds.var_data_type(n) == Some(netcdf3::DataType::F32))
            .map(|n| {
                let fill = ds
                    .get_var_attr_f32(&n, "_FillValue")
                    .and_then(|v| v.first().copied())
                    .unwrap_or(NC_FILL_F32);
                let units = ds.get_var_attr_as_string(&n, "units");
                (n, fill, units)
            })
            .collect();
        let text: BTreeMap<String, String> = ds
            .get_global_attr_names()
            .into_iter()
            .filter_map(|n| ds.get_global_attr_as_string(&n).map(|t| (n, t)))
            .collect();
        (floats, text)
    };
    let coord = |r: &mut FileReader, name: &str| -> Result<Vec<f64>, IoError> {
        r.read_var_f64(name)
            .map_err(|e| parse(format!("coordinate {name}: {e:?}")))
    };
    let mut out = NcRead {
        x_m: coord(&mut r, "x")?,
        y_m: coord(&mut r, "y")?,
        z_m: coord(&mut r, "z")?,
        time_s: coord(&mut r, "time")?,
        ..NcRead::default()
    };
    for (name, fill, units) in floats {
        let vals = r
            .read_var_f32(&name)
            .map_err(|e| parse(format!("variable {name}: {e:?}")))?;
        let vals = vals
            .into_iter()
            .map(|x| if x == fill { f32::NAN } else { x })
            .collect();
        out.fields.insert(name.clone(), vals);
        if let Some(u) = units {
            out.units.insert(name, u);
        }
    }
    out.text = text;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_file<'a>(vals: &'a [f32], fields: &'a mut Vec<NcField<'a>>) -> NcFile<'a> {
        fields.push(NcField {
            name: "air_temperature",
            long_name: "air temperature",
            standard_name: Some("air_temperature"),
            units: "K",
            values: vals,
        });
        NcFile {
            grid: NcGrid {
                x_m: &[10.0, 30.0, 50.0],
                y_m: &[-10.0, 10.0],
                z_m: &[1810.0],
                time_s: 600.0,
                time_origin: "2000-01-01 00:00:00",
            },
            plane: NcPlane::LocalTm {
                lat0_deg: 28.6,
                lon0_deg: 102.0,
                wkt: "PROJCS[\"t\"]".into(),
            },
            fields,
            attrs: &[],
        }
    }

    #[test]
    fn fields_round_trip_with_fill_for_non_finite_values() {
        let vals = [300.0, 301.5, f32::NAN, 299.0, 298.0, 297.25];
        let mut fields = Vec::new();
        let f = sample_file(&vals, &mut fields);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.nc");
        let n = write_fields_nc(&p, &f).unwrap();
        assert_eq!(n, std::fs::metadata(&p).unwrap().len());
        let r = read_fields_nc(&p).unwrap();
        assert_eq!(r.x_m, vec![10.0, 30.0, 50.0]);
        assert_eq!(r.y_m, vec![-10.0, 10.0]);
        assert_eq!(r.time_s, vec![600.0]);
        let t = &r.fields["air_temperature"];
        assert_eq!(t.len(), 6);
        assert!(t[2].is_nan());
        assert_eq!(t[1], 301.5);
        assert_eq!(t[5], 297.25);
        assert_eq!(r.units["air_temperature"], "K");
        assert_eq!(r.text["Conventions"], "CF-1.8");
    }

    #[test]
    fn header_is_netcdf3_classic_with_one_record_and_the_cf_names() {
        let vals = [1.0f32; 6];
        let mut fields = Vec::new();
        let bytes = encode_fields_nc(&sample_file(&vals, &mut fields)).unwrap();
        // NetCDF-3 classic: magic "CDF" then version byte 1, then numrecs (big-endian) = 1.
        assert_eq!(&bytes[0..4], b"CDF\x01");
        assert_eq!(u32::from_be_bytes(bytes[4..8].try_into().unwrap()), 1);
        // NC_DIMENSION tag (0x0A) and four dimensions, the first (time) of length 0: unlimited.
        assert_eq!(u32::from_be_bytes(bytes[8..12].try_into().unwrap()), 0x0A);
        assert_eq!(u32::from_be_bytes(bytes[12..16].try_into().unwrap()), 4);
        assert_eq!(&bytes[20..24], b"time");
        assert_eq!(u32::from_be_bytes(bytes[24..28].try_into().unwrap()), 0);
        let text = String::from_utf8_lossy(&bytes);
        for s in [
            "CF-1.8",
            "seconds since 2000-01-01 00:00:00",
            "transverse_mercator",
            "projection_x_coordinate",
            "_FillValue",
            "grid_mapping",
        ] {
            assert!(text.contains(s), "{s} missing from the header");
        }
    }

    #[test]
    fn a_field_of_the_wrong_length_is_refused_by_name() {
        let vals = [1.0f32; 5];
        let mut fields = Vec::new();
        let e = encode_fields_nc(&sample_file(&vals, &mut fields)).unwrap_err();
        assert!(
            e.contains("air_temperature") && e.contains("5 values"),
            "{e}"
        );
    }

    #[test]
    fn an_unwritable_path_names_it_and_leaves_no_file_behind() {
        let vals = [1.0f32; 6];
        let mut fields = Vec::new();
        let f = sample_file(&vals, &mut fields);
        let dir = tempfile::tempdir().unwrap();
        // A folder where the file should go: the temporary is written, the rename fails.
        let p = dir.path().join("fields.nc");
        std::fs::create_dir(&p).unwrap();
        std::fs::write(p.join("keep"), b"x").unwrap();
        let e = write_fields_nc(&p, &f).unwrap_err().to_string();
        assert!(e.contains("fields.nc"), "{e}");
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(left, vec!["fields.nc".to_string()], "only the folder stays");
        // A parent that is a file: nothing can be created at all.
        let blocker = dir.path().join("plain");
        std::fs::write(&blocker, b"x").unwrap();
        let q = blocker.join("fields.nc");
        let e = write_fields_nc(&q, &f).unwrap_err().to_string();
        assert!(e.contains("plain/fields.nc"), "{e}");
        assert!(!q.exists());
    }
}
