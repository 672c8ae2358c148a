//! What the air state says at cell centres, for output and for plume measures: the wind
//! components (the mean of each cell's two faces), temperature and its excess over the ambient
//! at the same height, smoke mass concentration and visibility (as [`crate::sampler`]), and
//! the O2, CO and CO2 mole fractions; and the plume kernels over those grids (centreline
//! height against downwind distance, the peak updraft at a height above the ground, the plume
//! top), pure functions over flat `nz * ny * nx` arrays (x fastest), so the same kernels
//! measure a state in memory and one read back from a file.

use crate::chemistry::{Species, NS};
use crate::params::Params;
use crate::sampler::{composition_values, visibility_m};
use crate::state::{centre_velocity, State};

/// The air state at cell centres over the interior grid, `nz * ny * nx` values each, x
/// fastest, then y, then z; NaN in solid (terrain) cells.
#[derive(Clone, Debug, Default)]
pub struct CentreFields {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Layers.
    pub nz: usize,
    /// Eastward wind, m/s.
    pub u_mps: Vec<f32>,
    /// Northward wind, m/s.
    pub v_mps: Vec<f32>,
    /// Upward wind, m/s.
    pub w_mps: Vec<f32>,
    /// Air temperature, K.
    pub temperature_k: Vec<f32>,
    /// Temperature above the ambient at the same height, K.
    pub temperature_excess_k: Vec<f32>,
    /// Smoke (soot) mass concentration, kg/m^3.
    pub smoke_kg_m3: Vec<f32>,
    /// Visibility through the smoke (FDS's C / (K_m m), capped at 100 km), m.
    pub visibility_m: Vec<f32>,
    /// O2 mole fraction.
    pub o2_fraction: Vec<f32>,
    /// CO mole fraction.
    pub co_fraction: Vec<f32>,
    /// CO2 mole fraction.
    pub co2_fraction: Vec<f32>,
}

/// Index of interior cell (i, j, k) in a [`CentreFields`] array.
#[inline]
pub fn cell_index(nx: usize, ny: usize, i: usize, j: usize, k: usize) -> usize {
    (k * ny + j) * nx + i
}

/// The state `s` at cell centres (see [`CentreFields`]).
pub fn centre_fields(s: &State, p: &Params) -> CentreFields {
    let d = p.dims;
    let n = d.nx * d.ny * d.nz;
    let mut f = CentreFields {
        nx: d.nx,
        ny: d.ny,
        nz: d.nz,
        ..CentreFields::default()
    };
    for v in [
        &mut f.u_mps,
        &mut f.v_mps,
        &mut f.w_mps,
        &mut f.temperature_k,
        &mut f.temperature_excess_k,
        &mut f.smoke_kg_m3,
        &mut f.visibility_m,
        &mut f.o2_fraction,
        &mut f.co_fraction,
        &mut f.co2_fraction,
    ] {
        v.resize(n, f32::NAN);
    }
    for k in 0..d.nz {
        let pk = k + 1;
        let t_amb = p.ambient.theta_k[pk] * p.ambient.exner[pk];
        for j in 0..d.ny {
            for i in 0..d.nx {
                let c = d.idx(i, j, k);
                if p.geometry.fluid[c] == 0 {
                    continue;
                }
                let o = cell_index(d.nx, d.ny, i, j, k);
                let (u, v, w) = centre_velocity(s, d, c);
                let t = s.temperature_k(p, c, pk);
                let g: [f64; NS] = std::array::from_fn(|q| s.gas[q][c] as f64);
                let (_, smoke, o2) = composition_values(&g, t as f64, p.ambient.p_pa[pk] as f64);
                let total: f64 = Species::ALL
                    .iter()
                    .filter(|&&q| q != Species::Smoke)
                    .map(|q| g[q.index()])
                    .sum();
                let frac = |q: Species| {
                    if total > 0.0 {
                        (g[q.index()] / total) as f32
                    } else {
                        0.0
                    }
                };
                f.u_mps[o] = u;
                f.v_mps[o] = v;
                f.w_mps[o] = w;
                f.temperature_k[o] = t;
                f.temperature_excess_k[o] = t - t_amb;
                f.smoke_kg_m3[o] = smoke as f32;
                f.visibility_m[o] = visibility_m(smoke) as f32;
                f.o2_fraction[o] = o2 as f32;
                f.co_fraction[o] = frac(Species::Co);
                f.co2_fraction[o] = frac(Species::Co2);
            }
        }
    }
    f
}

/// The grid the plume kernels measure on: sizes, the cell, and the lowest fluid layer of each
/// column (`j * nx + i`), whose bottom is taken as the ground.
#[derive(Clone, Copy, Debug)]
pub struct PlumeGrid<'a> {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Layers.
    pub nz: usize,
    /// Cell size, m.
    pub cell_m: f64,
    /// Lowest fluid layer per column.
    pub ground_k: &'a [u16],
}

impl<'a> PlumeGrid<'a> {
    /// The grid of the air parameters `p`.
    pub fn of(p: &'a Params) -> Self {
        Self {
            nx: p.dims.nx,
            ny: p.dims.ny,
            nz: p.dims.nz,
            cell_m: p.cell_m(),
            ground_k: &p.geometry.ground_k,
        }
    }

    /// Height of the centre of cell (i, j, k) above its column's ground, m.
    fn agl_m(&self, i: usize, j: usize, k: usize) -> f64 {
        let g = self.ground_k.get(j * self.nx + i).copied().unwrap_or(0) as f64;
        (k as f64 - g + 0.5) * self.cell_m
    }
}

/// The plume across the vertical plane `distance_m` downwind of the source.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CentrelinePoint {
    /// Distance downwind of the source along the inflow direction, m.
    pub distance_m: f64,
    /// Height above the ground of the cell with the largest temperature excess in the plane,
    /// m (None where no cell is warmer than the ambient).
    pub max_excess_height_m: Option<f64>,
    /// Centroid height of the positive temperature excess over the plane, m (the rise as
    /// Briggs's field data and the `air/briggs` check measure it).
    pub excess_centroid_height_m: Option<f64>,
    /// Smoke-weighted mean height over the plane, m (None without smoke).
    pub smoke_mean_height_m: Option<f64>,
    /// The largest temperature excess in the plane, K.
    pub max_excess_k: f64,
}

/// The plume's centreline at each of `distances_m` downwind of `source_m` (m from the grid's
/// south-west corner) along the unit vector `to` (east, north) the inflow blows toward. The
/// plane at distance x is the columns whose centres lie within half a cell of it along `to`.
pub fn centreline(
    g: PlumeGrid,
    excess_k: &[f32],
    smoke: Option<&[f32]>,
    source_m: [f64; 2],
    to: [f64; 2],
    distances_m: &[f64],
) -> Vec<CentrelinePoint> {
    distances_m
        .iter()
        .map(|&x| {
            let (mut best, mut best_h) = (0.0f32, None);
            let (mut ex_num, mut ex_den, mut sm_num, mut sm_den) = (0.0, 0.0, 0.0, 0.0);
            for j in 0..g.ny {
                for i in 0..g.nx {
                    let cx = (i as f64 + 0.5) * g.cell_m - source_m[0];
                    let cy = (j as f64 + 0.5) * g.cell_m - source_m[1];
                    let along = cx * to[0] + cy * to[1];
                    if !(-0.5 * g.cell_m..0.5 * g.cell_m).contains(&(along - x)) {
                        continue;
                    }
                    for k in 0..g.nz {
                        let c = cell_index(g.nx, g.ny, i, j, k);
                        let e = excess_k[c];
                        if !e.is_finite() {
                            continue;
                        }
                        let h = g.agl_m(i, j, k);
                        if e > best {
                            best = e;
                            best_h = Some(h);
                        }
                        if e > 0.0 {
                            ex_num += e as f64 * h;
                            ex_den += e as f64;
                        }
                        if let Some(m) = smoke.map(|s| s[c]).filter(|m| m.is_finite() && *m > 0.0) {
                            sm_num += m as f64 * h;
                            sm_den += m as f64;
                        }
                    }
                }
            }
            CentrelinePoint {
                distance_m: x,
                max_excess_height_m: best_h,
                excess_centroid_height_m: (ex_den > 0.0).then(|| ex_num / ex_den),
                smoke_mean_height_m: (sm_den > 0.0).then(|| sm_num / sm_den),
                max_excess_k: best as f64,
            }
        })
        .collect()
}

/// The strongest updraft at one height above the ground.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Updraft {
    /// The height above the ground asked for, m.
    pub agl_m: f64,
    /// Largest upward wind at that height over the grid, m/s (None if every column is too
    /// shallow for the height).
    pub peak_w_mps: Option<f64>,
    /// Where: m from the grid's south-west corner (east, north).
    pub at_m: Option<[f64; 2]>,
}

/// The largest cell-centre upward wind `w` in the cells that hold the point `agl_m` above each
/// column's ground.
pub fn peak_updraft(g: PlumeGrid, w: &[f32], agl_m: f64) -> Updraft {
    let mut best: Option<(f32, [f64; 2])> = None;
    let dk = (agl_m / g.cell_m).floor().max(0.0) as usize;
    for j in 0..g.ny {
        for i in 0..g.nx {
            let k = g.ground_k.get(j * g.nx + i).copied().unwrap_or(0) as usize + dk;
            if k >= g.nz {
                continue;
            }
            let v = w[cell_index(g.nx, g.ny, i, j, k)];
            if v.is_finite() && best.is_none_or(|(b, _)| v > b) {
                let at = [(i as f64 + 0.5) * g.cell_m, (j as f64 + 0.5) * g.cell_m];
                best = Some((v, at));
            }
        }
    }
    Updraft {
        agl_m,
        peak_w_mps: best.map(|b| b.0 as f64),
        at_m: best.map(|b| b.1),
    }
}

/// The plume's top: the highest cell whose temperature excess is above a threshold.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PlumeTop {
    /// The threshold, K.
    pub threshold_k: f64,
    /// Height of that cell's centre above the air floor (the lowest layer's bottom), m.
    pub above_floor_m: f64,
    /// Height of that cell's centre above its column's ground, m.
    pub agl_m: f64,
    /// True if the top is in the grid's highest layer (the plume may rise beyond the domain).
    pub at_domain_top: bool,
}

/// The highest cell with a temperature excess above `threshold_k` (None if none is).
pub fn plume_top(g: PlumeGrid, excess_k: &[f32], threshold_k: f64) -> Option<PlumeTop> {
    for k in (0..g.nz).rev() {
        for j in 0..g.ny {
            for i in 0..g.nx {
                let e = excess_k[cell_index(g.nx, g.ny, i, j, k)];
                if e.is_finite() && e as f64 > threshold_k {
                    return Some(PlumeTop {
                        threshold_k,
                        above_floor_m: (k as f64 + 0.5) * g.cell_m,
                        agl_m: g.agl_m(i, j, k),
                        at_domain_top: k + 1 == g.nz,
                    });
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::AirConfig;

    fn grid(ground: &[u16]) -> PlumeGrid<'_> {
        PlumeGrid {
            nx: 4,
            ny: 1,
            nz: 5,
            cell_m: 10.0,
            ground_k: ground,
        }
    }

    #[test]
    fn ambient_state_has_no_excess_and_inflow_wind_at_centres() {
        let cfg = AirConfig {
            nx: 6,
            ny: 5,
            nz: 4,
            cell_m: 20.0,
            ..AirConfig::default()
        };
        let p = Params::new(cfg, None).unwrap();
        let s = State::ambient(&p);
        let f = centre_fields(&s, &p);
        assert_eq!(f.u_mps.len(), 6 * 5 * 4);
        for k in 0..4 {
            let c = cell_index(6, 5, 2, 3, k);
            assert_eq!(f.temperature_excess_k[c], 0.0);
            assert!((f.u_mps[c] - p.ambient.u_mps[k + 1]).abs() < 1e-6);
            assert_eq!(f.w_mps[c], 0.0);
            assert!(
                (f.o2_fraction[c] - 0.21).abs() < 1e-5,
                "{}",
                f.o2_fraction[c]
            );
            assert_eq!(f.co_fraction[c], 0.0);
            assert_eq!(f.visibility_m[c], crate::sampler::MAX_VISIBILITY_M as f32);
        }
    }

    #[test]
    fn solid_cells_are_nan() {
        let cfg = AirConfig {
            nx: 6,
            ny: 4,
            nz: 5,
            cell_m: 10.0,
            ..AirConfig::default()
        };
        let heights: Vec<f32> = (0..24)
            .map(|c| if c % 6 == 0 { 25.0 } else { 0.0 })
            .collect();
        let t =
            airattack_core::Terrain::from_rows(airattack_core::Dims2::new(6, 4), 10.0, &heights);
        let p = Params::new(cfg, Some(&t)).unwrap();
        let f = centre_fields(&State::ambient(&p), &p);
        assert!(f.temperature_k[cell_index(6, 4, 0, 1, 0)].is_nan());
        assert!(f.temperature_k[cell_index(6, 4, 1, 1, 0)].is_finite());
    }

    #[test]
    fn centreline_finds_the_hottest_cell_and_the_excess_centroid() {
        // One hot cell at x = 25 m (i = 2), k = 3, and a weaker one below it.
        let mut ex = vec![0.0f32; 20];
        ex[cell_index(4, 1, 2, 0, 3)] = 4.0;
        ex[cell_index(4, 1, 2, 0, 1)] = 2.0;
        ex[cell_index(4, 1, 3, 0, 0)] = 9.0; // another plane
        let ground = [0u16; 4];
        let pts = centreline(
            grid(&ground),
            &ex,
            None,
            [5.0, 5.0],
            [1.0, 0.0],
            &[20.0, 60.0],
        );
        assert_eq!(pts[0].max_excess_height_m, Some(35.0));
        let want = (4.0 * 35.0 + 2.0 * 15.0) / 6.0;
        assert!((pts[0].excess_centroid_height_m.unwrap() - want).abs() < 1e-9);
        assert_eq!(pts[0].smoke_mean_height_m, None);
        assert_eq!(pts[0].max_excess_k, 4.0);
        // 60 m downwind is off the grid: nothing there.
        assert_eq!(pts[1].max_excess_height_m, None);
    }

    #[test]
    fn updraft_is_read_above_each_columns_ground() {
        let mut w = vec![0.0f32; 20];
        // Column 1's ground is layer 2: 15 m above its ground is layer 3.
        w[cell_index(4, 1, 1, 0, 3)] = 5.0;
        w[cell_index(4, 1, 0, 0, 3)] = 7.0; // 35 m above column 0's ground: not asked
        let ground = [0u16, 2, 0, 0];
        let u = peak_updraft(grid(&ground), &w, 15.0);
        assert_eq!(u.peak_w_mps, Some(5.0));
        assert_eq!(u.at_m, Some([15.0, 5.0]));
        assert_eq!(peak_updraft(grid(&ground), &w, 100.0).peak_w_mps, None);
    }

    #[test]
    fn plume_top_is_the_highest_cell_over_the_threshold() {
        let mut ex = vec![0.0f32; 20];
        ex[cell_index(4, 1, 2, 0, 3)] = 0.6;
        ex[cell_index(4, 1, 2, 0, 4)] = 0.4;
        let ground = [0u16, 0, 1, 0];
        let top = plume_top(grid(&ground), &ex, 0.5).unwrap();
        assert_eq!(top.above_floor_m, 35.0);
        assert_eq!(top.agl_m, 25.0);
        assert!(!top.at_domain_top);
        assert!(plume_top(grid(&ground), &ex, 1.0).is_none());
    }
}
