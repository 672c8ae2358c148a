//! Pictures of the fire-scene air: a vertical (x-z) slice of a field as a colour map with a
//! colour bar, optionally with velocity arrows (the counterpart of the paper's Figs. 9-10).

use crate::atomic::{write_atomic, IoError};
use crate::image::{encode_png, Rgb};
use crate::plot::{enc_err, fonts};
use plotters::prelude::*;
use std::path::Path;

/// Colour scales.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Colours {
    /// Black - red - yellow - white, for temperature.
    Heat,
    /// Dark blue - green - yellow (viridis-like), for amounts and speeds.
    Sequential,
    /// White to black, for smoke.
    Smoke,
    /// Black (no visibility) to white (clear), for visibility.
    Visibility,
}

impl Colours {
    /// Colour of `t` in [0, 1].
    pub fn at(self, t: f32) -> [u8; 3] {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let stops: &[[f32; 3]] = match self {
            Colours::Heat => &[
                [0.0, 0.0, 0.0],
                [0.55, 0.0, 0.0],
                [0.95, 0.35, 0.0],
                [1.0, 0.85, 0.1],
                [1.0, 1.0, 1.0],
            ],
            Colours::Sequential => &[
                [0.27, 0.0, 0.33],
                [0.23, 0.32, 0.55],
                [0.13, 0.57, 0.55],
                [0.37, 0.79, 0.38],
                [0.99, 0.91, 0.14],
            ],
            Colours::Smoke => &[
                [1.0, 1.0, 1.0],
                [0.7, 0.7, 0.7],
                [0.35, 0.33, 0.3],
                [0.05, 0.05, 0.05],
            ],
            Colours::Visibility => &[
                [0.05, 0.05, 0.05],
                [0.4, 0.38, 0.35],
                [0.8, 0.8, 0.8],
                [1.0, 1.0, 1.0],
            ],
        };
        let x = t * (stops.len() - 1) as f32;
        let i = (x as usize).min(stops.len() - 2);
        let f = x - i as f32;
        let c =
            |k: usize| ((stops[i][k] + f * (stops[i + 1][k] - stops[i][k])) * 255.0).round() as u8;
        [c(0), c(1), c(2)]
    }
}

/// A vertical slice of a field: `values[k * nx + i]`, k up, i along x.
#[derive(Clone, Copy, Debug)]
pub struct Slice<'a> {
    /// Cells along x.
    pub nx: usize,
    /// Cells along z.
    pub nz: usize,
    /// Cell edge, m.
    pub cell_m: f64,
    /// Values, row k = 0 at the ground.
    pub values: &'a [f32],
}

/// Velocity arrows on a slice: (u, w) at the cells, m/s, same layout as the slice.
#[derive(Clone, Copy, Debug)]
pub struct Arrows<'a> {
    /// Horizontal velocity.
    pub u: &'a [f32],
    /// Vertical velocity.
    pub w: &'a [f32],
}

/// Draw `slice` as a colour map between `range` (None: its own min and max), with a colour bar
/// labelled `unit` and, if given, velocity arrows, to a PNG at `path`.
pub fn slice_png(
    path: &Path,
    title: &str,
    unit: &str,
    slice: &Slice,
    colours: Colours,
    range: Option<(f32, f32)>,
    arrows: Option<Arrows>,
) -> Result<(), IoError> {
    fonts();
    if slice.nx == 0 || slice.nz == 0 || slice.values.len() < slice.nx * slice.nz {
        return Err(enc_err(path, "empty or short slice"));
    }
    let (lo, hi) = range.unwrap_or_else(|| {
        let mut lo = f32::INFINITY;
        let mut hi = f32::NEG_INFINITY;
        for &v in slice.values.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            (0.0, 1.0)
        } else if hi - lo < 1e-12 * lo.abs().max(1.0) {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    });
    let (wx, wz) = (
        slice.nx as f64 * slice.cell_m / 1000.0,
        slice.nz as f64 * slice.cell_m / 1000.0,
    );
    let plot_w = 900u32;
    let plot_h = ((plot_w as f64 * wz / wx).round() as u32).clamp(120, 900);
    let (w, h) = (plot_w + 190, plot_h + 110);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| enc_err(path, e))?;
        let (main, bar) = root.split_horizontally(plot_w + 90);
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..wx, 0.0..wz)
            .map_err(|e| enc_err(path, e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x, downwind (km)")
            .y_desc("height (km)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| enc_err(path, e))?;
        let area = chart.plotting_area();
        let (pw, ph) = area.dim_in_pixel();
        for py in 0..ph {
            for px in 0..pw {
                let i = (px as usize * slice.nx / pw as usize).min(slice.nx - 1);
                let k = slice.nz - 1 - (py as usize * slice.nz / ph as usize).min(slice.nz - 1);
                let v = slice.values[k * slice.nx + i];
                let c = colours.at((v - lo) / (hi - lo));
                let x = (px as f64 + 0.5) / pw as f64 * wx;
                let y = (1.0 - (py as f64 + 0.5) / ph as f64) * wz;
                area.draw_pixel((x, y), &RGBColor(c[0], c[1], c[2]))
                    .map_err(|e| enc_err(path, e))?;
            }
        }
        if let Some(a) = arrows {
            // About 40 arrows across; the longest is two arrow spacings.
            let step = (slice.nx / 40).max(1);
            let zstep = step.min((slice.nz / 4).max(1));
            let mut vmax = 0.0f32;
            for (&u, &w) in a.u.iter().zip(a.w) {
                let s = (u * u + w * w).sqrt();
                if s.is_finite() {
                    vmax = vmax.max(s);
                }
            }
            if vmax > 0.0 {
                let len_km = 1.5 * step as f64 * slice.cell_m / 1000.0;
                let mut k = zstep / 2;
                while k < slice.nz {
                    let mut i = step / 2;
                    while i < slice.nx {
                        let (u, w) = (a.u[k * slice.nx + i], a.w[k * slice.nx + i]);
                        if u.is_finite() && w.is_finite() {
                            let x0 = (i as f64 + 0.5) * slice.cell_m / 1000.0;
                            let z0 = (k as f64 + 0.5) * slice.cell_m / 1000.0;
                            let (dx, dz) = (
                                u as f64 / vmax as f64 * len_km,
                                w as f64 / vmax as f64 * len_km,
                            );
                            let (x1, z1) = (x0 + dx, z0 + dz);
                            let head = 0.3;
                            let (hx, hz) = (-dx * head, -dz * head);
                            let rot =
                                |a: f64| (hx * a.cos() - hz * a.sin(), hx * a.sin() + hz * a.cos());
                            let (l, r) = (rot(0.45), rot(-0.45));
                            let style = RGBColor(255, 255, 255).stroke_width(1);
                            chart
                                .draw_series(std::iter::once(PathElement::new(
                                    vec![(x0, z0), (x1, z1)],
                                    style,
                                )))
                                .map_err(|e| enc_err(path, e))?;
                            chart
                                .draw_series(std::iter::once(PathElement::new(
                                    vec![(x1 + l.0, z1 + l.1), (x1, z1), (x1 + r.0, z1 + r.1)],
                                    style,
                                )))
                                .map_err(|e| enc_err(path, e))?;
                        }
                        i += step;
                    }
                    k += zstep;
                }
                main.draw(&Text::new(
                    format!("longest arrow {vmax:.1} m/s"),
                    (70, (plot_h + 80) as i32),
                    ("sans-serif", 13),
                ))
                .map_err(|e| enc_err(path, e))?;
            }
        }
        // Colour bar.
        let (x0, y0, bh) = (20i32, 40i32, plot_h as i32 - 20);
        for y in 0..bh {
            let t = 1.0 - y as f32 / (bh - 1).max(1) as f32;
            let c = colours.at(t);
            bar.draw(&Rectangle::new(
                [(x0, y0 + y), (x0 + 24, y0 + y + 1)],
                RGBColor(c[0], c[1], c[2]).filled(),
            ))
            .map_err(|e| enc_err(path, e))?;
        }
        bar.draw(&Rectangle::new(
            [(x0, y0), (x0 + 24, y0 + bh)],
            BLACK.stroke_width(1),
        ))
        .map_err(|e| enc_err(path, e))?;
        for (t, v) in [(0.0f32, hi), (0.5, 0.5 * (lo + hi)), (1.0, lo)] {
            let y = y0 + (t * (bh - 1) as f32) as i32 - 6;
            bar.draw(&Text::new(
                format_value(v),
                (x0 + 30, y),
                ("sans-serif", 13),
            ))
            .map_err(|e| enc_err(path, e))?;
        }
        bar.draw(&Text::new(unit.to_string(), (x0, 16), ("sans-serif", 14)))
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

fn format_value(v: f32) -> String {
    let a = v.abs();
    if a != 0.0 && !(0.01..10_000.0).contains(&a) {
        format!("{v:.2e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_scales_run_from_their_first_to_their_last_stop() {
        assert_eq!(Colours::Heat.at(0.0), [0, 0, 0]);
        assert_eq!(Colours::Heat.at(1.0), [255, 255, 255]);
        assert_eq!(Colours::Smoke.at(0.0), [255, 255, 255]);
        assert_eq!(Colours::Heat.at(f32::NAN), [0, 0, 0]);
    }

    #[test]
    fn slice_png_writes_a_png_with_arrows() {
        let (nx, nz) = (24, 12);
        let vals: Vec<f32> = (0..nx * nz)
            .map(|k| (k % nx) as f32 + (k / nx) as f32)
            .collect();
        let u = vec![3.0f32; nx * nz];
        let w: Vec<f32> = (0..nx * nz).map(|k| (k % 5) as f32 - 2.0).collect();
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let p = dir.join("t.png");
        let s = Slice {
            nx,
            nz,
            cell_m: 20.0,
            values: &vals,
        };
        slice_png(
            &p,
            "test",
            "K",
            &s,
            Colours::Heat,
            None,
            Some(Arrows { u: &u, w: &w }),
        )
        .unwrap();
        let bytes = std::fs::read(&p).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert!(slice_png(
            &p,
            "t",
            "K",
            &Slice {
                nx: 0,
                nz: 1,
                cell_m: 1.0,
                values: &[]
            },
            Colours::Heat,
            None,
            None
        )
        .is_err());
    }
}
