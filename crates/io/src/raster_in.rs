//! Input rasters of any supported format, with their CRS: GeoTIFF (GeoKeys), ESRI ASCII grid
//! (with the WKT of a `.prj` beside it, if any) and FARSITE/FlamMap landscape files (`.lcp`,
//! with a `.prj` beside it, if any).
//!
//! Before decoding a GeoTIFF, every image directory is inspected so that what the decoder cannot
//! read is refused by name: compression other than none, LZW, Deflate or PackBits (lossless;
//! ZSTD, LERC, LZMA, JPEG and WebP are refused), separate sample planes, and sample formats
//! other than 8/16/32-bit integers and 32/64-bit floats. Truncated or corrupt files are refused
//! with the decoder's message.

use crate::ascii_grid::{read_ascii_grid, GridGeo};
use crate::atomic::IoError;
use crate::geotiff::read_geotiff;
use crate::lcp::read_lcp;
use crate::proj::MapCrs;
use std::path::{Path, PathBuf};
use tiff::decoder::Decoder;
use tiff::tags::Tag;

/// A raster read from a file, ready to be sampled.
#[derive(Clone, Debug)]
pub struct InputRaster {
    /// The file.
    pub path: PathBuf,
    /// Placement in the raster's CRS (lower-left corner, square cells, CRS units).
    pub geo: GridGeo,
    /// Bands, each south row first, `ncols * nrows` values.
    pub bands: Vec<Vec<f64>>,
    /// Names of the bands where the format names them (LCP), else empty.
    pub band_names: Vec<String>,
    /// The nodata value the file declares, if any.
    pub nodata: Option<f64>,
    /// The CRS the file declares (GeoKeys, or a `.prj` beside it), if any.
    pub crs: Option<MapCrs>,
    /// Format name for messages: `GeoTIFF`, `ESRI ASCII grid` or `LCP`.
    pub format: &'static str,
    /// Format-specific notes (LCP units), for the user.
    pub notes: Vec<String>,
}

fn bad(path: &Path, message: String) -> IoError {
    IoError::Parse {
        path: path.to_path_buf(),
        message,
    }
}

/// Name of a TIFF compression code (TIFF 6.0 and registered extensions), for messages.
pub fn compression_name(code: u16) -> &'static str {
    match code {
        1 => "none",
        2 => "CCITT RLE",
        3 => "CCITT fax 3",
        4 => "CCITT fax 4",
        5 => "LZW",
        6 => "old-style JPEG",
        7 => "JPEG",
        8 | 32946 => "Deflate",
        32773 => "PackBits",
        34712 => "JPEG 2000",
        34887 => "LERC",
        34925 => "LZMA",
        50000 => "ZSTD",
        50001 => "WebP",
        _ => "unknown",
    }
}

/// Inspect every image directory of a TIFF and refuse what cannot be read correctly.
pub fn check_tiff_structure(path: &Path) -> Result<(), IoError> {
    let file = std::fs::File::open(path).map_err(|source| IoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut dec = Decoder::new(std::io::BufReader::new(file)).map_err(|e| {
        bad(
            path,
            format!("not a readable TIFF (corrupt or truncated?): {e}"),
        )
    })?;
    let mut page = 0;
    loop {
        let tag = |dec: &mut Decoder<_>, t: Tag| -> Result<Option<u32>, IoError> {
            dec.find_tag_unsigned::<u32>(t)
                .map_err(|e| bad(path, format!("page {page}: tag {t:?} unreadable: {e}")))
        };
        let comp = tag(&mut dec, Tag::Compression)?.unwrap_or(1) as u16;
        if !matches!(comp, 1 | 5 | 8 | 32946 | 32773) {
            return Err(bad(
                path,
                format!(
                    "page {page}: unsupported compression {comp} ({}); allowed: none, LZW, Deflate, PackBits (re-save with `gdal_translate -co COMPRESS=DEFLATE in.tif out.tif`)",
                    compression_name(comp)
                ),
            ));
        }
        let spp = tag(&mut dec, Tag::SamplesPerPixel)?.unwrap_or(1);
        let planar = tag(&mut dec, Tag::PlanarConfiguration)?.unwrap_or(1);
        if spp > 1 && planar != 1 {
            return Err(bad(
                path,
                format!("page {page}: {spp} samples stored as separate planes (PlanarConfiguration {planar}); re-save with `gdal_translate -co INTERLEAVE=PIXEL in.tif out.tif`"),
            ));
        }
        // Per-sample tags: one value per sample, which must agree.
        let per_sample = |dec: &mut Decoder<_>, t: Tag, default: u32| -> Result<u32, IoError> {
            let v = dec
                .find_tag(t)
                .map_err(|e| bad(path, format!("page {page}: tag {t:?} unreadable: {e}")))?;
            let vals: Vec<u32> = match v {
                None => vec![default],
                Some(v) => v
                    .into_u32_vec()
                    .map_err(|e| bad(path, format!("page {page}: tag {t:?}: {e}")))?,
            };
            match vals.first() {
                Some(&f) if vals.iter().all(|&x| x == f) => Ok(f),
                _ => Err(bad(
                    path,
                    format!("page {page}: samples differ in {t:?} ({vals:?}); all samples must share one type"),
                )),
            }
        };
        let bits = per_sample(&mut dec, Tag::BitsPerSample, 1)?;
        let format = per_sample(&mut dec, Tag::SampleFormat, 1)?;
        let ok = match format {
            1 | 2 => matches!(bits, 8 | 16 | 32),
            3 => matches!(bits, 32 | 64),
            _ => false,
        };
        if !ok {
            return Err(bad(
                path,
                format!("page {page}: sample format {format} with {bits} bits (allowed: 8/16/32-bit integers, 32/64-bit floats)"),
            ));
        }
        if !dec.more_images() {
            break;
        }
        dec.next_image().map_err(|e| {
            bad(
                path,
                format!("page {}: corrupt image directory: {e}", page + 1),
            )
        })?;
        page += 1;
    }
    Ok(())
}

/// The WKT of a `.prj` beside `path`, parsed, if the file exists.
fn prj_beside(path: &Path) -> Result<Option<MapCrs>, IoError> {
    let prj = path.with_extension("prj");
    if !prj.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&prj).map_err(|source| IoError::Read {
        path: prj.clone(),
        source,
    })?;
    MapCrs::parse(&text)
        .map(Some)
        .map_err(|e| bad(&prj, e.to_string()))
}

/// Read a raster by its extension: `.tif`/`.tiff` (GeoTIFF), `.asc` (ESRI ASCII grid), `.lcp`
/// (FARSITE/FlamMap landscape). Errors name the file and what is wrong.
pub fn read_raster(path: &Path) -> Result<InputRaster, IoError> {
    if !path.exists() {
        return Err(IoError::Read {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    if path.is_dir() {
        return Err(bad(
            path,
            "a folder, not a raster file: name the file in it (.tif, .tiff, .asc or .lcp)".into(),
        ));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "tif" | "tiff" => {
            check_tiff_structure(path)?;
            // Only a decoding failure hints at a damaged file; a rotated raster or one past the
            // reader's size limit is said as such.
            let r = read_geotiff(path).map_err(|e| match e {
                IoError::Parse { path, message }
                    if message.starts_with("cannot decode")
                        || message.starts_with("not a readable") =>
                {
                    IoError::Parse {
                        path,
                        message: format!("{message} (corrupt or truncated file?)"),
                    }
                }
                other => other,
            })?;
            let crs = if r.keys.is_empty() {
                prj_beside(path)?
            } else {
                Some(MapCrs::from_geokeys(&r.keys).map_err(|e| bad(path, e.to_string()))?)
            };
            Ok(InputRaster {
                path: path.to_path_buf(),
                geo: r.geo,
                bands: r.bands,
                band_names: Vec::new(),
                nodata: r.nodata,
                crs,
                format: "GeoTIFF",
                notes: Vec::new(),
            })
        }
        "asc" => {
            let nodata = ascii_header_nodata(path)?;
            let g = read_ascii_grid(path)?;
            // Without a NODATA_value line the reader took -9999; give those values back.
            let values: Vec<f64> = g
                .values
                .iter()
                .map(|v| v.unwrap_or(nodata.unwrap_or(-9999.0)))
                .collect();
            Ok(InputRaster {
                path: path.to_path_buf(),
                geo: g.geo,
                bands: vec![values],
                band_names: Vec::new(),
                nodata,
                crs: prj_beside(path)?,
                format: "ESRI ASCII grid",
                notes: Vec::new(),
            })
        }
        "lcp" => {
            let l = read_lcp(path)?;
            let notes = vec![l.units_note()];
            Ok(InputRaster {
                path: path.to_path_buf(),
                geo: l.geo,
                band_names: l.band_names.iter().map(|s| s.to_string()).collect(),
                bands: l.bands,
                nodata: None,
                crs: prj_beside(path)?,
                format: "LCP",
                notes,
            })
        }
        _ => Err(bad(
            path,
            format!("unknown raster extension `.{ext}` (allowed: .tif, .tiff, .asc, .lcp)"),
        )),
    }
}

/// The NODATA_value of an ESRI ASCII grid header, if the header has one.
fn ascii_header_nodata(path: &Path) -> Result<Option<f64>, IoError> {
    use std::io::{BufRead, BufReader};
    let f = std::fs::File::open(path).map_err(|source| IoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    for line in BufReader::new(f).lines().take(8) {
        let line = line.map_err(|source| IoError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let mut it = line.split_whitespace();
        if let (Some(k), Some(v)) = (it.next(), it.next()) {
            if k.eq_ignore_ascii_case("nodata_value") {
                return v
                    .parse()
                    .map(Some)
                    .map_err(|_| bad(path, format!("NODATA_value `{v}` is not a number")));
            }
        }
    }
    Ok(None)
}

impl InputRaster {
    /// Fractional column and row (0 at the west edge and at the south edge, in cells) of map
    /// point (x, y) in the raster's CRS units.
    pub fn frac_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        (
            (x - self.geo.xll_m) / self.geo.cell_m,
            (y - self.geo.yll_m) / self.geo.cell_m,
        )
    }

    /// Value of band `b` at column `i`, row `j` from the south, or None outside or on nodata
    /// (a NaN counts as nodata).
    pub fn at(&self, b: usize, i: i64, j: i64) -> Option<f64> {
        if i < 0 || j < 0 || i >= self.geo.ncols as i64 || j >= self.geo.nrows as i64 {
            return None;
        }
        let v = self.bands[b][j as usize * self.geo.ncols + i as usize];
        (!v.is_nan() && Some(v) != self.nodata).then_some(v)
    }

    /// Nearest-cell value of band `b` at map point (x, y); None outside or on nodata.
    pub fn nearest(&self, b: usize, x: f64, y: f64) -> Option<f64> {
        let (fi, fj) = self.frac_pixel(x, y);
        self.at(b, fi.floor() as i64, fj.floor() as i64)
    }

    /// Bilinear value of band `b` at map point (x, y) between cell centres, clamped to the edge
    /// cells within the raster; nodata corners are left out (weights renormalised); None when
    /// the nearest cell is nodata or the point lies outside.
    pub fn bilinear(&self, b: usize, x: f64, y: f64) -> Option<f64> {
        let (fi, fj) = self.frac_pixel(x, y);
        if fi < 0.0 || fj < 0.0 || fi > self.geo.ncols as f64 || fj > self.geo.nrows as f64 {
            return None;
        }
        self.nearest(b, x, y)?;
        let (u, v) = (fi - 0.5, fj - 0.5);
        let (i0, j0) = (u.floor(), v.floor());
        let (tx, ty) = (u - i0, v - j0);
        let clamp_i = |i: f64| (i as i64).clamp(0, self.geo.ncols as i64 - 1);
        let clamp_j = |j: f64| (j as i64).clamp(0, self.geo.nrows as i64 - 1);
        let mut sum = 0.0;
        let mut wsum = 0.0;
        for (di, dj, w) in [
            (0.0, 0.0, (1.0 - tx) * (1.0 - ty)),
            (1.0, 0.0, tx * (1.0 - ty)),
            (0.0, 1.0, (1.0 - tx) * ty),
            (1.0, 1.0, tx * ty),
        ] {
            if w <= 0.0 {
                continue;
            }
            if let Some(val) = self.at(b, clamp_i(i0 + di), clamp_j(j0 + dj)) {
                sum += w * val;
                wsum += w;
            }
        }
        (wsum > 0.0).then(|| sum / wsum)
    }

    /// Map extent (x0, y0, x1, y1) in CRS units.
    pub fn extent(&self) -> (f64, f64, f64, f64) {
        let g = &self.geo;
        (
            g.xll_m,
            g.yll_m,
            g.xll_m + g.ncols as f64 * g.cell_m,
            g.yll_m + g.nrows as f64 * g.cell_m,
        )
    }
}
