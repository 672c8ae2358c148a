//! Helpers shared by the integration tests: decoded PNG pictures to check pixels, and the
//! shared data folder that must be present in CI.

// Each test binary compiles this module and uses part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// A decoded 8-bit RGB picture.
pub struct Picture {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    rgb: Vec<u8>,
}

impl Picture {
    /// Decode a PNG written by the project (8-bit RGB or RGBA), panicking with the path on
    /// anything else.
    pub fn read(path: &Path) -> Picture {
        let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut reader = png::Decoder::new(file)
            .read_info()
            .unwrap_or_else(|e| panic!("{}: not a PNG: {e}", path.display()));
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader
            .next_frame(&mut buf)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(info.bit_depth, png::BitDepth::Eight, "{}", path.display());
        let channels = match info.color_type {
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            c => panic!("{}: colour type {c:?}", path.display()),
        };
        let rgb = buf[..info.buffer_size()]
            .chunks(channels)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Picture {
            width: info.width as usize,
            height: info.height as usize,
            rgb,
        }
    }

    /// The colour at (x, y), y down from the top.
    pub fn at(&self, x: usize, y: usize) -> [u8; 3] {
        let k = 3 * (y * self.width + x);
        [self.rgb[k], self.rgb[k + 1], self.rgb[k + 2]]
    }

    /// Pixels in columns `xs` and rows `ys` (clipped to the picture) whose colour satisfies `f`.
    pub fn count_in(
        &self,
        xs: std::ops::Range<usize>,
        ys: std::ops::Range<usize>,
        f: impl Fn([u8; 3]) -> bool,
    ) -> usize {
        let xs = xs.start.min(self.width)..xs.end.min(self.width);
        let ys = ys.start.min(self.height)..ys.end.min(self.height);
        ys.flat_map(|y| xs.clone().map(move |x| (x, y)))
            .filter(|&(x, y)| f(self.at(x, y)))
            .count()
    }

    /// Pixels of exactly colour `c` anywhere (a line plot's series: its legend sample is about
    /// 40 pixels, the curve hundreds).
    pub fn count_exact(&self, c: [u8; 3]) -> usize {
        self.count_in(0..self.width, 0..self.height, |p| p == c)
    }

    /// Pixels of the map itself in a `map_png` picture satisfying `f`: columns 60-830 and rows
    /// 45 to 50 above the bottom, inside the plotting area and left of the legend (drawn over
    /// the map from column 834, plot.rs), away from the caption and the axes.
    pub fn count_on_map(&self, f: impl Fn([u8; 3]) -> bool) -> usize {
        self.count_in(60..830, 45..self.height.saturating_sub(50), f)
    }

    /// Pixels of the field in a `slice_png` picture satisfying `f`: columns 70-975 and rows 45
    /// to 55 above the bottom, inside the plotting area (from about column 66 and row 38 to 50
    /// rows above the bottom) and left of the colour bar (air_plots.rs).
    pub fn count_on_slice(&self, f: impl Fn([u8; 3]) -> bool) -> usize {
        self.count_in(SLICE_COLUMNS, 45..self.height.saturating_sub(55), f)
    }
}

/// The columns of a `slice_png` picture that [`Picture::count_on_slice`] reads.
pub const SLICE_COLUMNS: std::ops::Range<usize> = 70..975;

impl Picture {
    /// Where the pixels satisfying `f` lie across a slice's plotting area: their count and the
    /// first and last column holding one, as fractions of [`SLICE_COLUMNS`] (0 west, 1 east).
    pub fn slice_columns(&self, f: impl Fn([u8; 3]) -> bool) -> (usize, f64, f64) {
        let rows = 45..self.height.saturating_sub(55);
        let cols: Vec<usize> = SLICE_COLUMNS
            .filter(|&x| self.count_in(x..x + 1, rows.clone(), &f) > 0)
            .collect();
        let w = (SLICE_COLUMNS.end - SLICE_COLUMNS.start) as f64;
        let frac = |x: usize| (x - SLICE_COLUMNS.start) as f64 / w;
        (
            self.count_on_slice(&f),
            cols.first().map_or(1.0, |&x| frac(x)),
            cols.last().map_or(0.0, |&x| frac(x)),
        )
    }
}

/// `c` within `tol` of `want` in every channel.
pub fn near(c: [u8; 3], want: [u8; 3], tol: u8) -> bool {
    c.iter().zip(want).all(|(&a, b)| a.abs_diff(b) <= tol)
}

/// A burning cell on the fire map (`FireWorld::map_image`): red 200-255, green 30-150, blue 20.
pub fn is_burning([r, g, b]: [u8; 3]) -> bool {
    r >= 200 && (30..=150).contains(&g) && b == 20
}

/// A burnt-out cell on the fire map.
pub const BURNT: [u8; 3] = [20, 20, 20];

/// `../shared/data/<sub>` beside the repository, or None with a loud note when it is absent;
/// in CI (`CI` set) its absence fails the test, naming the path: CI has the data, so a missing
/// folder there is a broken checkout, not a reason to pass.
pub fn shared_data(sub: &str, marker: &str) -> Option<PathBuf> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(sub);
    if data.join(marker).exists() {
        return Some(data);
    }
    let ci = std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false");
    assert!(
        !ci,
        "CI is set but {} is missing (the test needs the shared data folder beside the repository)",
        data.join(marker).display()
    );
    eprintln!(
        "\n*** SKIPPED: {} is absent; this test did not run (set up ../shared/data to run it) ***\n",
        data.join(marker).display()
    );
    None
}
