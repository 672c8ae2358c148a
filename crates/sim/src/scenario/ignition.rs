//! `[[ignition_line]]`: a line lit by walkers (drip torches) moving along it at a lighting
//! speed, from one end or from its centre outward (two walkers), as in the CSIRO grassland
//! experiments (Cheney et al. 1993; Mell et al. 2007's F19: 175 m lit from the centre at
//! 1.56 m/s). Each fuel cell the segment crosses is lit when the walker reaches it.

use crate::error::{check_range, SimError};
use serde::{Deserialize, Serialize};

/// Where the walkers start.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LineStart {
    /// One walker from (x0, y0) to (x1, y1).
    #[default]
    Start,
    /// Two walkers from the midpoint outward to both ends.
    Centre,
}

/// One `[[ignition_line]]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct IgnitionLineSpec {
    /// First end, m east of the domain's south-west corner.
    pub x0_m: f64,
    /// First end, m north.
    pub y0_m: f64,
    /// Second end, m east.
    pub x1_m: f64,
    /// Second end, m north.
    pub y1_m: f64,
    /// When lighting starts, s.
    #[serde(default)]
    pub t_s: f64,
    /// Walking (lighting) speed along the line, m/s.
    pub light_speed_mps: f64,
    /// Where lighting starts: `start` (the first end) or `centre` (both ways from the middle).
    #[serde(default)]
    pub from: LineStart,
}

impl IgnitionLineSpec {
    /// Length of the segment, m.
    pub fn length_m(&self) -> f64 {
        (self.x1_m - self.x0_m).hypot(self.y1_m - self.y0_m)
    }

    /// Where the walkers start: the first end or the midpoint.
    pub fn start_point(&self) -> (f64, f64) {
        match self.from {
            LineStart::Start => (self.x0_m, self.y0_m),
            LineStart::Centre => (0.5 * (self.x0_m + self.x1_m), 0.5 * (self.y0_m + self.y1_m)),
        }
    }

    /// When the walker reaches the point at distance `s_m` from the first end, s.
    pub fn light_time_s(&self, s_m: f64) -> f64 {
        let from_start = match self.from {
            LineStart::Start => s_m,
            LineStart::Centre => (s_m - 0.5 * self.length_m()).abs(),
        };
        self.t_s + from_start / self.light_speed_mps
    }

    /// The cells the segment crosses on a grid of `nx` x `ny` cells of `cell_m`, each with the
    /// earliest point of the segment in it and its lighting time: (i, j, x, y, t), ordered by
    /// (j, i). The segment is sampled every quarter cell (and at both ends).
    pub fn cells(&self, nx: usize, ny: usize, cell_m: f64) -> Vec<(usize, usize, f64, f64, f64)> {
        let len = self.length_m();
        let n = (len / (0.25 * cell_m)).ceil().max(1.0) as usize;
        let mut best = std::collections::BTreeMap::<(usize, usize), (f64, f64, f64)>::new();
        for k in 0..=n {
            let f = k as f64 / n as f64;
            let (x, y) = (
                self.x0_m + f * (self.x1_m - self.x0_m),
                self.y0_m + f * (self.y1_m - self.y0_m),
            );
            let (i, j) = ((x / cell_m).floor(), (y / cell_m).floor());
            if i < 0.0 || j < 0.0 || i >= nx as f64 || j >= ny as f64 {
                continue;
            }
            let t = self.light_time_s(f * len);
            let e = best.entry((j as usize, i as usize)).or_insert((x, y, t));
            if t < e.2 {
                *e = (x, y, t);
            }
        }
        best.into_iter()
            .map(|((j, i), (x, y, t))| (i, j, x, y, t))
            .collect()
    }

    /// Range checks: both ends inside the domain of `w` x `h` m, a finite positive speed, a
    /// start within the run.
    pub fn check(
        &self,
        file: &str,
        n: usize,
        w: f64,
        h: f64,
        duration_s: f64,
    ) -> Result<(), SimError> {
        let f = |s: &str| format!("ignition_line[{n}].{s}");
        let inside = |v: f64, hi: f64| v.is_finite() && v >= 0.0 && v < hi;
        for (name, v, hi) in [
            ("x0_m", self.x0_m, w),
            ("y0_m", self.y0_m, h),
            ("x1_m", self.x1_m, w),
            ("y1_m", self.y1_m, h),
        ] {
            if !inside(v, hi) {
                return Err(SimError::config(
                    file,
                    &f(name),
                    v,
                    format!("inside the domain: [0, {hi}) m"),
                ));
            }
        }
        if !(self.light_speed_mps.is_finite() && self.light_speed_mps > 0.0) {
            return Err(SimError::config(
                file,
                &f("light_speed_mps"),
                self.light_speed_mps,
                "a finite walking speed > 0 m/s (at most 100)",
            ));
        }
        check_range(
            file,
            &f("light_speed_mps"),
            self.light_speed_mps,
            1e-3,
            100.0,
        )?;
        check_range(file, &f("t_s"), self.t_s, 0.0, duration_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(from: LineStart) -> IgnitionLineSpec {
        IgnitionLineSpec {
            x0_m: 10.0,
            y0_m: 2.0,
            x1_m: 10.0,
            y1_m: 42.0,
            t_s: 5.0,
            light_speed_mps: 2.0,
            from,
        }
    }

    #[test]
    fn a_line_lit_from_its_centre_lights_both_ends_half_a_length_later() {
        let c = line(LineStart::Centre).cells(20, 20, 4.0);
        // Rows 0..=10 at column 2; the middle (y = 22) at t = 5, the ends 20 m / 2 m/s later.
        assert_eq!(c.len(), 11);
        assert!(c.iter().all(|p| p.0 == 2));
        let t_end = c.first().map(|p| p.4).unwrap_or(f64::NAN);
        let t_mid = c.iter().map(|p| p.4).fold(f64::INFINITY, f64::min);
        assert!((t_end - 15.0).abs() < 1.1, "{t_end}");
        assert!((t_mid - 5.0).abs() < 1e-9, "{t_mid}");
    }

    #[test]
    fn a_line_lit_from_its_start_lights_in_order_along_it() {
        let c = line(LineStart::Start).cells(20, 20, 4.0);
        assert!(c.windows(2).all(|p| p[1].4 > p[0].4));
        assert!((c[0].4 - 5.0).abs() < 1e-9);
    }

    #[test]
    fn a_line_outside_the_domain_or_with_a_non_positive_speed_is_refused() {
        let mut l = line(LineStart::Start);
        l.x1_m = 90.0;
        let e = l.check("f.toml", 0, 80.0, 80.0, 100.0).unwrap_err();
        assert!(e.to_string().contains("ignition_line[0].x1_m"), "{e}");
        let mut l = line(LineStart::Start);
        for v in [0.0, -1.0, f64::NAN] {
            l.light_speed_mps = v;
            let e = l.check("f.toml", 0, 80.0, 80.0, 100.0).unwrap_err();
            assert!(
                e.to_string().contains("ignition_line[0].light_speed_mps"),
                "{e}"
            );
        }
    }
}
