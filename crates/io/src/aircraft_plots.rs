//! Plots of aircraft runs, like the paper's Figs. 11-24: the 3-D flight path with its ground
//! projection, and the statistics of the control quantities. (Time series use
//! [`crate::plot::line_plot`]; the water footprint uses [`crate::plot::map_png`].)

use crate::atomic::{write_atomic, IoError};
use crate::image::{encode_png, Rgb};
use crate::plot::{enc_err, fonts};
use plotters::prelude::*;
use std::path::Path;

/// One flight path in ENU metres.
#[derive(Clone, Debug)]
pub struct Track3d {
    /// Legend label.
    pub label: String,
    /// Colour.
    pub color: [u8; 3],
    /// (east, north, up) points, m.
    pub points: Vec<[f64; 3]>,
}

fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1.0);
    (lo - pad, hi + pad)
}

/// Draw flight paths in 3-D (east, north, up) with each path's projection on the ground
/// (`ground_z_m`) in black and the waypoints as markers, to a PNG.
pub fn path_3d(
    path: &Path,
    title: &str,
    tracks: &[Track3d],
    waypoints: &[[f64; 3]],
    ground_z_m: f64,
) -> Result<(), IoError> {
    fonts();
    let (w, h) = (1000u32, 800u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| enc_err(path, e))?;
        let all = || {
            tracks
                .iter()
                .flat_map(|t| t.points.iter())
                .chain(waypoints.iter())
        };
        let (x0, x1) = span(all().map(|p| p[0]));
        let (y0, y1) = span(all().map(|p| p[1]));
        let (_, z1) = span(all().map(|p| p[2]));
        let z0 = ground_z_m;
        // Equal horizontal scales so turns look like turns.
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let half = ((x1 - x0).max(y1 - y0)) / 2.0;
        let (x0, x1, y0, y1) = (cx - half, cx + half, cy - half, cy + half);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 24))
            .margin(20)
            .build_cartesian_3d(x0..x1, z0..z1.max(z0 + 1.0), y0..y1)
            .map_err(|e| enc_err(path, e))?;
        chart.with_projection(|mut p| {
            p.pitch = 0.45;
            p.yaw = 0.6;
            p.scale = 0.85;
            p.into_matrix()
        });
        chart
            .configure_axes()
            .label_style(("sans-serif", 13))
            .max_light_lines(3)
            .draw()
            .map_err(|e| enc_err(path, e))?;
        for t in tracks {
            let c = RGBColor(t.color[0], t.color[1], t.color[2]);
            chart
                .draw_series(LineSeries::new(
                    t.points.iter().map(|p| (p[0], z0, p[1])),
                    BLACK.stroke_width(1),
                ))
                .map_err(|e| enc_err(path, e))?;
            chart
                .draw_series(LineSeries::new(
                    t.points.iter().map(|p| (p[0], p[2], p[1])),
                    c.stroke_width(2),
                ))
                .map_err(|e| enc_err(path, e))?
                .label(t.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        chart
            .draw_series(
                waypoints
                    .iter()
                    .map(|p| Circle::new((p[0], p[2], p[1]), 5, RGBColor(220, 120, 0).filled())),
            )
            .map_err(|e| enc_err(path, e))?
            .label("waypoints")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, RGBColor(220, 120, 0).filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| enc_err(path, e))?;
        root.draw(&Text::new(
            "x east, y north, vertical up (m); black: ground projection",
            (20, h as i32 - 30),
            ("sans-serif", 14),
        ))
        .map_err(|e| enc_err(path, e))?;
        root.present().map_err(|e| enc_err(path, e))?;
    }
    let img = Rgb {
        width: w as usize,
        height: h as usize,
        data: buf,
    };
    write_atomic(path, &encode_png(&img).map_err(|e| enc_err(path, e))?)
}

/// Statistics of one control quantity over a run, in percent of its travel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlStat {
    /// Smallest value.
    pub min: f64,
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
    /// Largest value.
    pub max: f64,
}

/// One run's control statistics for [`control_stats`].
#[derive(Clone, Debug)]
pub struct StatRun {
    /// Legend label.
    pub label: String,
    /// Colour.
    pub color: [u8; 3],
    /// One entry per control, in the order of the names.
    pub stats: Vec<ControlStat>,
}

/// Draw the statistics of the control quantities (paper Figs. 20, 24): for each control a
/// whisker from min to max, a box of mean +- one standard deviation and a mark at the mean;
/// runs side by side in their colours. Values in percent of each control's travel.
pub fn control_stats(
    path: &Path,
    title: &str,
    names: &[String],
    runs: &[StatRun],
) -> Result<(), IoError> {
    fonts();
    let (w, h) = (960u32, 600u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| enc_err(path, e))?;
        let n = names.len().max(1) as f64;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.5..(n - 0.5), 0.0..100.0)
            .map_err(|e| enc_err(path, e))?;
        let labels: Vec<String> = names.to_vec();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(names.len().max(1))
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                    labels[i as usize].clone()
                } else {
                    String::new()
                }
            })
            .y_desc("percent of travel")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| enc_err(path, e))?;
        let k = runs.len().max(1) as f64;
        for (r, run) in runs.iter().enumerate() {
            let c = RGBColor(run.color[0], run.color[1], run.color[2]);
            let off = (r as f64 - (k - 1.0) / 2.0) * 0.25;
            for (i, s) in run.stats.iter().enumerate() {
                let x = i as f64 + off;
                let hw = 0.08;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(x, s.min), (x, s.max)],
                        c.stroke_width(1),
                    )))
                    .map_err(|e| enc_err(path, e))?;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x - hw, s.mean - s.std), (x + hw, s.mean + s.std)],
                        c.mix(0.35).filled(),
                    )))
                    .map_err(|e| enc_err(path, e))?;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(x - hw, s.mean), (x + hw, s.mean)],
                        c.stroke_width(3),
                    )))
                    .map_err(|e| enc_err(path, e))?;
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(-1.0, -1.0), (-1.0, -1.0)],
                    c.stroke_width(3),
                )))
                .map_err(|e| enc_err(path, e))?
                .label(run.label.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], c.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| enc_err(path, e))?;
        root.present().map_err(|e| enc_err(path, e))?;
    }
    let img = Rgb {
        width: w as usize,
        height: h as usize,
        data: buf,
    };
    write_atomic(path, &encode_png(&img).map_err(|e| enc_err(path, e))?)
}

/// Colour of a water depth (kg/m^2 = L/m^2) on a white-to-blue ramp, saturating at `max`;
/// depths below 0.5 % of `max` show as bare ground.
pub fn depth_color(v: f64, max: f64) -> [u8; 3] {
    if v <= 0.005 * max || max <= 0.0 {
        return [245, 245, 240];
    }
    let f = (v / max).clamp(0.0, 1.0).sqrt();
    let lerp = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    [lerp(200.0, 8.0), lerp(225.0, 48.0), lerp(245.0, 150.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_and_stats_plots_write_decodable_pngs() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let t = Track3d {
            label: "path".into(),
            color: [200, 0, 0],
            points: (0..100)
                .map(|i| {
                    [
                        i as f64 * 10.0,
                        (i as f64 * 0.1).sin() * 100.0,
                        50.0 + i as f64,
                    ]
                })
                .collect(),
        };
        let p = dir.join("p.png");
        path_3d(&p, "path", &[t], &[[0.0, 0.0, 50.0]], 0.0).unwrap();
        assert!(png::Decoder::new(std::fs::File::open(&p).unwrap())
            .read_info()
            .is_ok());
        let s = StatRun {
            label: "run".into(),
            color: [0, 0, 200],
            stats: vec![
                ControlStat {
                    min: 10.0,
                    mean: 40.0,
                    std: 5.0,
                    max: 70.0
                };
                3
            ],
        };
        let q = dir.join("s.png");
        control_stats(&q, "stats", &["a".into(), "b".into(), "c".into()], &[s]).unwrap();
        assert!(png::Decoder::new(std::fs::File::open(&q).unwrap())
            .read_info()
            .is_ok());
        assert_eq!(depth_color(0.0, 1.0), [245, 245, 240]);
    }
}
