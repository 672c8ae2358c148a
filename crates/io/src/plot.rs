//! Line plots and map frames drawn with plotters into PNG files.

use crate::atomic::{write_atomic, IoError};
use crate::image::{encode_png, Rgb};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// Register the embedded DejaVu Sans as plotters' "sans-serif" (ab_glyph needs a font in hand;
/// nothing is read from the system).
pub(crate) fn fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// One line of a plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: [u8; 3],
}

/// Markers on a plot: vertical lines at x with a label (e.g. drop times).
#[derive(Clone, Debug)]
pub struct VLine {
    /// Position on the x axis.
    pub x: f64,
    /// Label.
    pub label: String,
}

/// An encoding error naming the file.
pub(crate) fn enc_err(path: &Path, e: impl std::fmt::Display) -> IoError {
    IoError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn range_of(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}

/// Draw a line plot of `series` (and vertical markers) to a PNG at `path`.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    vlines: &[VLine],
) -> Result<(), IoError> {
    fonts();
    let (w, h) = (960u32, 600u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| enc_err(path, e))?;
        let (x0, x1) = range_of(
            series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0))
                .chain(vlines.iter().map(|v| v.x)),
        );
        let (y0, y1) = range_of(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
        let y0 = if y0 >= 0.0 { 0.0 } else { y0 };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y0..(y1 + 0.05 * (y1 - y0)))
            .map_err(|e| enc_err(path, e))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(|e| enc_err(path, e))?;
        for v in vlines {
            chart
                .draw_series(LineSeries::new(
                    [(v.x, y0), (v.x, y1)],
                    RGBColor(90, 90, 220).stroke_width(1),
                ))
                .map_err(|e| enc_err(path, e))?;
            chart
                .draw_series(std::iter::once(Text::new(
                    v.label.clone(),
                    (v.x, y1),
                    ("sans-serif", 14),
                )))
                .map_err(|e| enc_err(path, e))?;
        }
        for s in series {
            let c = RGBColor(s.color[0], s.color[1], s.color[2]);
            chart
                .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(2)))
                .map_err(|e| enc_err(path, e))?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        if series.len() > 1 || series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| enc_err(path, e))?;
        }
        root.present().map_err(|e| enc_err(path, e))?;
    }
    let img = Rgb {
        width: w as usize,
        height: h as usize,
        data: buf,
    };
    write_atomic(path, &encode_png(&img).map_err(|e| enc_err(path, e))?)
}

/// A polyline on a map: points in km and a colour.
pub type Polyline = (Vec<(f64, f64)>, [u8; 3]);

/// A point marker drawn on a map, in map coordinates (km).
#[derive(Clone, Debug)]
pub struct Marker {
    /// East, km.
    pub x_km: f64,
    /// North, km.
    pub y_km: f64,
    /// Colour.
    pub color: [u8; 3],
    /// Label drawn beside it (may be empty).
    pub label: String,
}

/// Draw a raster map (`img`, one pixel per cell, top row north) inside axes in km, with
/// polylines (e.g. aircraft tracks), markers and a legend of (colour, text), to a PNG.
pub fn map_png(
    path: &Path,
    title: &str,
    img: &Rgb,
    extent_km: (f64, f64),
    lines: &[Polyline],
    markers: &[Marker],
    legend: &[([u8; 3], &str)],
) -> Result<(), IoError> {
    fonts();
    let side = 820u32;
    let (w, h) = (side + 150, side + 60);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| enc_err(path, e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(0.0..extent_km.0, 0.0..extent_km.1)
            .map_err(|e| enc_err(path, e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("east (km)")
            .y_desc("north (km)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| enc_err(path, e))?;
        let area = chart.plotting_area();
        let (pw, ph) = area.dim_in_pixel();
        for py in 0..ph {
            for px in 0..pw {
                let ix = (px as usize * img.width / pw as usize).min(img.width - 1);
                let iy = (py as usize * img.height / ph as usize).min(img.height - 1);
                let c = img.get(ix, iy);
                let x = (px as f64 + 0.5) / pw as f64 * extent_km.0;
                let y = (1.0 - (py as f64 + 0.5) / ph as f64) * extent_km.1;
                area.draw_pixel((x, y), &RGBColor(c[0], c[1], c[2]))
                    .map_err(|e| enc_err(path, e))?;
            }
        }
        // Lines drawn earlier are drawn wider (up to 6 px), so one that runs on top of another
        // (two twins flying the same path) leaves the one beneath visible at its edges.
        for (n, (pts, c)) in lines.iter().enumerate() {
            let width = 2 + 2 * (lines.len() - 1 - n).min(2) as u32;
            chart
                .draw_series(LineSeries::new(
                    pts.iter().copied(),
                    RGBColor(c[0], c[1], c[2]).stroke_width(width),
                ))
                .map_err(|e| enc_err(path, e))?;
        }
        for m in markers {
            let c = RGBColor(m.color[0], m.color[1], m.color[2]);
            chart
                .draw_series(std::iter::once(Circle::new(
                    (m.x_km, m.y_km),
                    6,
                    c.filled(),
                )))
                .map_err(|e| enc_err(path, e))?;
            chart
                .draw_series(std::iter::once(Circle::new(
                    (m.x_km, m.y_km),
                    6,
                    BLACK.stroke_width(1),
                )))
                .map_err(|e| enc_err(path, e))?;
            if !m.label.is_empty() {
                chart
                    .draw_series(std::iter::once(Text::new(
                        m.label.clone(),
                        (m.x_km, m.y_km),
                        ("sans-serif", 14),
                    )))
                    .map_err(|e| enc_err(path, e))?;
            }
        }
        for (k, (c, text)) in legend.iter().enumerate() {
            let y = 60 + 24 * k as i32;
            let x = (side + 14) as i32;
            root.draw(&Rectangle::new(
                [(x, y), (x + 16, y + 16)],
                RGBColor(c[0], c[1], c[2]).filled(),
            ))
            .map_err(|e| enc_err(path, e))?;
            root.draw(&Rectangle::new(
                [(x, y), (x + 16, y + 16)],
                BLACK.stroke_width(1),
            ))
            .map_err(|e| enc_err(path, e))?;
            root.draw(&Text::new(
                text.to_string(),
                (x + 20, y + 1),
                ("sans-serif", 13),
            ))
            .map_err(|e| enc_err(path, e))?;
        }
        root.present().map_err(|e| enc_err(path, e))?;
    }
    let out = Rgb {
        width: w as usize,
        height: h as usize,
        data: buf,
    };
    write_atomic(path, &encode_png(&out).map_err(|e| enc_err(path, e))?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_plot_and_map_write_decodable_pngs() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let p = dir.join("l.png");
        let s = Series {
            label: "burning".into(),
            points: (0..50).map(|i| (i as f64, (i * i) as f64)).collect(),
            color: [200, 0, 0],
        };
        line_plot(
            &p,
            "test",
            "t (s)",
            "cells",
            &[s],
            &[VLine {
                x: 10.0,
                label: "drop".into(),
            }],
        )
        .unwrap();
        assert!(png::Decoder::new(std::fs::File::open(&p).unwrap())
            .read_info()
            .is_ok());
        let m = dir.join("m.png");
        let img = Rgb::new(10, 10, [0, 120, 0]);
        map_png(
            &m,
            "map",
            &img,
            (1.0, 1.0),
            &[(vec![(0.1, 0.1), (0.9, 0.9)], [0, 0, 255])],
            &[],
            &[([0, 0, 0], "burnt")],
        )
        .unwrap();
        let r = png::Decoder::new(std::fs::File::open(&m).unwrap())
            .read_info()
            .unwrap();
        assert!(r.info().width > 800);
    }
}
