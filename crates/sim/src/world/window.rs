//! The air model's active window: the part of the fire grid the air model is solved over.
//!
//! The paper solves the air over the whole 448 x 448 fire scene at the fire's 20-m cells. Away
//! from the fire nothing departs from the inflow: with no heat, no gas and no aircraft force the
//! undisturbed inflow profile is a steady solution of the air model (its diffusion and
//! confinement act on the departure from it), and the departure the plume causes decays with
//! distance from it. So by default ([`WindowMode::Fire`]) the air model runs on a box around the
//! burning cells, with margins upwind, across and downwind of the wind, at the same 20-m cells
//! (nothing is coarsened). Outside the box the air is the undisturbed inflow: the fire there
//! keeps the prescribed fuel-bed wind and aircraft fly in the inflow profile.
//!
//! The box never shrinks. When the fire comes within the margins of its edge it grows (to one
//! and a half margins beyond the fire, so it grows rarely) and the air state is copied into the
//! larger grid, the new cells starting from the ambient state; the next projection removes the
//! small divergence at the seam. The box's edges are open boundaries with the inflow values of
//! eq 46, exactly as the whole domain's edges are.
//!
//! What the window costs in accuracy is measured, not assumed: the test
//! `air_window_matches_the_whole_domain` runs the same coupled fire with the window and on the
//! whole domain and compares burnt area and the fuel-bed wind. [`WindowMode::Full`] solves the
//! whole domain as the paper does.

use crate::scenario::coupled::WindowMode;
use crate::scenario::coupled::WindowSpec;
use serde::Serialize;

/// A box of fire-grid columns: interior cells `i0..i0 + nx`, `j0..j0 + ny`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Window {
    /// First column (west), fire-grid index.
    pub i0: usize,
    /// First row (south), fire-grid index.
    pub j0: usize,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
}

impl Window {
    /// The whole grid of `nx` x `ny` cells.
    pub fn full(nx: usize, ny: usize) -> Self {
        Self {
            i0: 0,
            j0: 0,
            nx,
            ny,
        }
    }

    /// True if `other` lies inside this window.
    pub fn contains(&self, other: &Window) -> bool {
        other.i0 >= self.i0
            && other.j0 >= self.j0
            && other.i0 + other.nx <= self.i0 + self.nx
            && other.j0 + other.ny <= self.j0 + self.ny
    }

    /// The smallest window holding both.
    pub fn union(&self, o: &Window) -> Window {
        let (i0, j0) = (self.i0.min(o.i0), self.j0.min(o.j0));
        let i1 = (self.i0 + self.nx).max(o.i0 + o.nx);
        let j1 = (self.j0 + self.ny).max(o.j0 + o.ny);
        Window {
            i0,
            j0,
            nx: i1 - i0,
            ny: j1 - j0,
        }
    }

    /// True if fire-grid cell (i, j) is inside.
    pub fn has(&self, i: usize, j: usize) -> bool {
        i >= self.i0 && j >= self.j0 && i < self.i0 + self.nx && j < self.j0 + self.ny
    }

    /// Columns times rows.
    pub fn cells(&self) -> usize {
        self.nx * self.ny
    }
}

/// Bounding box of cells, inclusive: (i_min, i_max, j_min, j_max).
pub type CellBox = (usize, usize, usize, usize);

/// The window the fire in `bbox` needs: the box widened by the margins of `spec` (times
/// `scale`) on each side, the wind blowing toward unit `to` (east, north), clamped to the grid
/// of `nx` x `ny` cells of `cell_m` and at least 3 cells each way.
pub fn around(
    bbox: CellBox,
    spec: &WindowSpec,
    scale: f64,
    to: (f64, f64),
    cell_m: f64,
    nx: usize,
    ny: usize,
) -> Window {
    // The margin on the side facing direction component c (c > 0: downwind side).
    let margin = |c: f64| -> usize {
        let m = spec.crosswind_m
            + c.max(0.0) * (spec.downwind_m - spec.crosswind_m)
            + (-c).max(0.0) * (spec.upwind_m - spec.crosswind_m);
        (m * scale / cell_m).ceil().max(0.0) as usize
    };
    let (e, w, n, s) = (margin(to.0), margin(-to.0), margin(to.1), margin(-to.1));
    let i0 = bbox.0.saturating_sub(w);
    let i1 = (bbox.1 + 1 + e).min(nx);
    let j0 = bbox.2.saturating_sub(s);
    let j1 = (bbox.3 + 1 + n).min(ny);
    let widen = |a0: usize, a1: usize, n: usize| -> (usize, usize) {
        let need = 3usize.min(n);
        if a1 - a0 >= need {
            (a0, a1)
        } else {
            let a0 = a0.min(n - need);
            (a0, a0 + need)
        }
    };
    let (i0, i1) = widen(i0, i1, nx);
    let (j0, j1) = widen(j0, j1, ny);
    Window {
        i0,
        j0,
        nx: i1 - i0,
        ny: j1 - j0,
    }
}

/// The next window: `current` if it holds the fire with its margins, else grown to hold the
/// fire with one and a half margins (so it is not regrown every step).
pub fn next(
    current: Window,
    bbox: CellBox,
    spec: &WindowSpec,
    to: (f64, f64),
    cell_m: f64,
    nx: usize,
    ny: usize,
) -> Window {
    if spec.mode == WindowMode::Full {
        return Window::full(nx, ny);
    }
    let need = around(bbox, spec, 1.0, to, cell_m, nx, ny);
    if current.contains(&need) {
        current
    } else {
        current.union(&around(bbox, spec, 1.5, to, cell_m, nx, ny))
    }
}

/// Copy the air state of window `from` into the larger window `to` (`to` holds `from`): every
/// interior value and the faces on the old box's east and north edges; the rest of `dst` keeps
/// what it holds (the ambient state). Layers are the same in both.
pub fn embed(
    src: &airattack_air::State,
    from: (&airattack_air::Params, Window),
    dst: &mut airattack_air::State,
    to: (&airattack_air::Params, Window),
) {
    let (ds, dd) = (from.0.dims, to.0.dims);
    debug_assert!(to.1.contains(&from.1) && ds.nz == dd.nz);
    let (di, dj) = (from.1.i0 - to.1.i0, from.1.j0 - to.1.j0);
    for pk in 0..ds.nz + 2 {
        for pj in 1..=ds.ny + 1 {
            for pi in 1..=ds.nx + 1 {
                let (a, b) = (ds.pidx(pi, pj, pk), dd.pidx(pi + di, pj + dj, pk));
                let interior = pi <= ds.nx && pj <= ds.ny;
                if pj <= ds.ny {
                    dst.u[b] = src.u[a];
                }
                if pi <= ds.nx {
                    dst.v[b] = src.v[a];
                }
                if interior {
                    dst.w[b] = src.w[a];
                    dst.theta[b] = src.theta[a];
                    dst.psi[b] = src.psi[a];
                    for (g, s) in dst.gas.iter_mut().zip(&src.gas) {
                        g[b] = s[a];
                    }
                }
            }
        }
    }
    dst.time_s = src.time_s;
    dst.apply_velocity_boundary(to.0);
    dst.apply_scalar_boundary(to.0);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_follow_the_wind() {
        let spec = WindowSpec::default();
        // Wind toward the east on 20-m cells: 50 cells east, 15 west, 20 north and south.
        let w = around((100, 110, 200, 210), &spec, 1.0, (1.0, 0.0), 20.0, 448, 448);
        assert_eq!((w.i0, w.i0 + w.nx), (85, 111 + 50));
        assert_eq!((w.j0, w.j0 + w.ny), (180, 211 + 20));
    }

    #[test]
    fn window_is_clamped_to_the_grid_and_never_shrinks() {
        let spec = WindowSpec::default();
        let w = around((0, 2, 0, 2), &spec, 1.0, (1.0, 0.0), 20.0, 64, 64);
        assert_eq!((w.i0, w.j0), (0, 0));
        assert!(w.i0 + w.nx <= 64 && w.j0 + w.ny <= 64);
        let big = Window {
            i0: 0,
            j0: 0,
            nx: 64,
            ny: 64,
        };
        assert_eq!(
            next(big, (0, 2, 0, 2), &spec, (1.0, 0.0), 20.0, 64, 64),
            big
        );
    }

    #[test]
    fn window_grows_past_the_margin_when_the_fire_nears_its_edge() {
        let spec = WindowSpec::default();
        let w0 = around((100, 110, 200, 210), &spec, 1.0, (1.0, 0.0), 20.0, 448, 448);
        // The head moves 10 cells east: the box grows to 1.5 margins beyond it.
        let w1 = next(w0, (100, 120, 200, 210), &spec, (1.0, 0.0), 20.0, 448, 448);
        assert!(w1.contains(&w0));
        assert_eq!(w1.i0 + w1.nx, 121 + 75);
        // Within the margins it stays.
        assert_eq!(
            next(w1, (100, 140, 200, 210), &spec, (1.0, 0.0), 20.0, 448, 448),
            w1
        );
    }
}
