//! ESRI ASCII grids (`.asc`): a header (ncols, nrows, xllcorner, yllcorner, cellsize,
//! NODATA_value) then rows from north to south. Readable by GDAL, QGIS and ArcGIS.

use crate::atomic::{write_atomic, IoError};
use std::fmt::Write as _;
use std::path::Path;

/// Georeferencing of a grid whose cells are square.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridGeo {
    /// Columns (west to east).
    pub ncols: usize,
    /// Rows (south to north in `values`, written north first).
    pub nrows: usize,
    /// x of the lower-left corner in the grid's CRS, m.
    pub xll_m: f64,
    /// y of the lower-left corner, m.
    pub yll_m: f64,
    /// Cell size, m.
    pub cell_m: f64,
}

/// A grid read back from a file: values row by row from the south, `values[j * ncols + i]`.
#[derive(Clone, Debug, PartialEq)]
pub struct AsciiGrid {
    /// Georeferencing.
    pub geo: GridGeo,
    /// Values, south row first; NODATA cells are `None`.
    pub values: Vec<Option<f64>>,
}

/// Write `value(i, j)` (i east, j north, 0-based; None for no data) as an ESRI ASCII grid.
pub fn write_ascii_grid(
    path: &Path,
    geo: &GridGeo,
    nodata: f64,
    value: impl Fn(usize, usize) -> Option<f64>,
) -> Result<(), IoError> {
    let mut s = String::with_capacity(geo.ncols * geo.nrows * 8 + 200);
    let _ = writeln!(s, "ncols {}", geo.ncols);
    let _ = writeln!(s, "nrows {}", geo.nrows);
    let _ = writeln!(s, "xllcorner {}", geo.xll_m);
    let _ = writeln!(s, "yllcorner {}", geo.yll_m);
    let _ = writeln!(s, "cellsize {}", geo.cell_m);
    let _ = writeln!(s, "NODATA_value {nodata}");
    for j in (0..geo.nrows).rev() {
        for i in 0..geo.ncols {
            if i > 0 {
                s.push(' ');
            }
            match value(i, j) {
                Some(v) if v.is_finite() => {
                    let _ = write!(s, "{}", (v * 1000.0).round() / 1000.0);
                }
                _ => {
                    let _ = write!(s, "{nodata}");
                }
            }
        }
        s.push('\n');
    }
    write_atomic(path, s.as_bytes())
}

/// The most cells a side an ESRI ASCII grid may declare: 10^6 (a 10^6 x 10^6 grid of values would
/// be terabytes of text, far past any scenario; the bound keeps the header's product in range).
pub const MAX_CELLS_PER_SIDE: usize = 1_000_000;

/// Read an ESRI ASCII grid (corner-registered header; `xllcenter`/`yllcenter` are accepted
/// and converted to corners).
pub fn read_ascii_grid(path: &Path) -> Result<AsciiGrid, IoError> {
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |message: String| IoError::Parse {
        path: path.to_path_buf(),
        message,
    };
    let mut tokens = text.split_whitespace().peekable();
    let (mut ncols, mut nrows, mut cell) = (None, None, None);
    let (mut xll, mut yll, mut centre) = (0.0, 0.0, false);
    let mut nodata = -9999.0;
    while let Some(&t) = tokens.peek() {
        if t.parse::<f64>().is_ok() {
            break;
        }
        let key = t.to_ascii_lowercase();
        tokens.next();
        let v: f64 = tokens
            .next()
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| bad(format!("header `{key}` has no number")))?;
        let count = |v: f64| -> Result<usize, IoError> {
            if v.is_finite() && v.fract() == 0.0 && (1.0..=MAX_CELLS_PER_SIDE as f64).contains(&v) {
                Ok(v as usize)
            } else {
                Err(bad(format!(
                    "header `{key} {v}`: a whole number of cells from 1 to {MAX_CELLS_PER_SIDE}"
                )))
            }
        };
        match key.as_str() {
            "ncols" => ncols = Some(count(v)?),
            "nrows" => nrows = Some(count(v)?),
            "xllcorner" => xll = v,
            "yllcorner" => yll = v,
            "xllcenter" => (xll, centre) = (v, true),
            "yllcenter" => (yll, centre) = (v, true),
            "cellsize" => cell = Some(v),
            "nodata_value" => nodata = v,
            _ => return Err(bad(format!("unknown header `{key}`"))),
        }
    }
    let (ncols, nrows, cell) = match (ncols, nrows, cell) {
        (Some(a), Some(b), Some(c)) if a > 0 && b > 0 && c > 0.0 && c.is_finite() => (a, b, c),
        _ => {
            return Err(bad(
                "header needs ncols, nrows and a finite positive cellsize".into(),
            ))
        }
    };
    if !(xll.is_finite() && yll.is_finite()) {
        return Err(bad(format!(
            "header corner ({xll}, {yll}): finite coordinates"
        )));
    }
    if centre {
        xll -= cell / 2.0;
        yll -= cell / 2.0;
    }
    // The header cannot make us allocate: the values are counted against it, and the file's own
    // length bounds how many there can be (a value takes at least two bytes with its space).
    let cells = ncols * nrows; // at most MAX_CELLS_PER_SIDE^2, no overflow
    let mut north_first = Vec::with_capacity(cells.min(text.len() / 2 + 1));
    for t in tokens {
        let v: f64 = t
            .parse()
            .map_err(|_| bad(format!("`{t}` is not a number")))?;
        north_first.push(if v == nodata { None } else { Some(v) });
    }
    if north_first.len() != ncols * nrows {
        return Err(bad(format!(
            "{} values for {ncols} x {nrows} cells",
            north_first.len()
        )));
    }
    let mut values = Vec::with_capacity(ncols * nrows);
    for j in 0..nrows {
        let row = nrows - 1 - j;
        values.extend_from_slice(&north_first[row * ncols..(row + 1) * ncols]);
    }
    Ok(AsciiGrid {
        geo: GridGeo {
            ncols,
            nrows,
            xll_m: xll,
            yll_m: yll,
            cell_m: cell,
        },
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(text: &str) -> Result<AsciiGrid, IoError> {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let p = dir.path().join("g.asc");
        std::fs::write(&p, text).expect("written");
        read_ascii_grid(&p)
    }

    #[test]
    fn headers_that_would_overflow_or_allocate_are_refused_before_reading_values() {
        for (h, needle) in [
            ("ncols 1e19\nnrows 1e19\n", "ncols 10000000000000000000"),
            ("ncols 100000000\nnrows 100000000\n", "ncols 100000000"),
            ("ncols 2.5\nnrows 2\n", "ncols 2.5"),
            ("ncols -3\nnrows 2\n", "ncols -3"),
            ("ncols NaN\nnrows 2\n", "ncols NaN"),
        ] {
            let text = format!("{h}xllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3 4\n");
            let e = read_text(&text).expect_err(h).to_string();
            assert!(e.contains(needle) && e.contains("whole number"), "{h}: {e}");
        }
        // A header within bounds but with too few values is a count mismatch, not an abort.
        let e =
            read_text("ncols 1000000\nnrows 1000000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n")
                .expect_err("two values")
                .to_string();
        assert!(e.contains("2 values for 1000000 x 1000000 cells"), "{e}");
    }

    #[test]
    fn non_finite_cell_size_or_corner_is_refused() {
        for bad in ["cellsize inf", "cellsize NaN", "cellsize 0"] {
            let text = format!("ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\n{bad}\n5\n");
            assert!(read_text(&text).is_err(), "{bad}");
        }
        let e = read_text("ncols 1\nnrows 1\nxllcorner inf\nyllcorner 0\ncellsize 1\n5\n")
            .expect_err("inf corner")
            .to_string();
        assert!(
            e.contains("finite coordinates") && e.contains("cannot read"),
            "{e}"
        );
    }

    #[test]
    fn ascii_grid_round_trips_values_nodata_and_georeferencing() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let p = dir.join("g.asc");
        let geo = GridGeo {
            ncols: 3,
            nrows: 2,
            xll_m: -100.0,
            yll_m: 50.0,
            cell_m: 20.0,
        };
        write_ascii_grid(&p, &geo, -9999.0, |i, j| {
            (i != 1 || j != 0).then(|| (i + 10 * j) as f64 + 0.25)
        })
        .unwrap();
        let g = read_ascii_grid(&p).unwrap();
        assert_eq!(g.geo, geo);
        assert_eq!(g.values[0], Some(0.25));
        assert_eq!(g.values[1], None);
        assert_eq!(g.values[5], Some(12.25));
        // First data row in the file is the north row.
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.lines().nth(6).unwrap().starts_with("10.25"));
    }
}
