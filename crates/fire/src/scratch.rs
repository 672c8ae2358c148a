//! The fire step's derived per-cell constants and work buffers ([`Scratch`]), and the records
//! its kernels pass between them: a cell's new values ([`Update`]) and the burning cell whose
//! wavelet reaches it first ([`Candidate`]).

use crate::factors::{crossing_time_eq14, flame_power_eq10};
use crate::fuel::FuelBed;
use crate::gaps::{near_non_fuel, sweep_margin};
use crate::inputs::Inputs;
use crate::params::Params;
use crate::view_factor::phi_ft;
use crate::wind::CellWind;
use rayon::prelude::*;

/// Derived per-cell constants and work buffers of the fire step.
#[derive(Clone, Debug)]
pub struct Scratch {
    /// R = coeff * T^4 * K: rate of spread per unit radiation factor and T^4, from eq 14
    /// (`sigma Phi_ft h_f / Q_ig`), (m/s)/K^4.
    pub(crate) ros_coeff: Vec<f32>,
    /// Flame height h_f0 = ratio * h_t, m.
    pub(crate) flame_m: Vec<f32>,
    /// Index of the cell's fuel thickness in the view-factor table.
    pub(crate) level: Vec<u16>,
    /// Phi_ft between a flame over fuel level l and a target of level m, at [l * n + m].
    pub(crate) phi: Vec<f32>,
    pub(crate) n_levels: usize,
    /// rho_ext, kg/m^2.
    pub(crate) load_ext: Vec<f32>,
    /// Heat-loss coefficient h = k_h h_t (eq 6), W/(m^2 K).
    pub(crate) loss: Vec<f32>,
    /// Each cell's wind ([`CellWind`]) for the 10-m wind in `u10_seen`, `v10_seen`.
    pub(crate) wind: Vec<CellWind>,
    /// The 10-m wind (east, north) each cell's `wind` was computed from, m/s.
    pub(crate) u10_seen: Vec<f32>,
    pub(crate) v10_seen: Vec<f32>,
    /// Updates computed for each row.
    pub(crate) rows: Vec<Vec<Update>>,
    /// Interior cells (i0, i1, j0, j1), inclusive, that may change; None when nothing can.
    pub(crate) active: Option<(usize, usize, usize, usize)>,
    /// Per row, the first and last interior column of the cells that may change (empty where
    /// first > last): scattered spot fires make the bounding box `active` mostly idle cells.
    pub(crate) row_active: Vec<(u32, u32)>,
    /// Per row, the columns a step visits (`row_active` of the rows within the sweep's margin,
    /// grown by it), set by [`Scratch::set_spans`] at the start of each step.
    pub(crate) spans: Vec<(u32, u32)>,
    /// Cells lit by [`crate::step::ignite`] whose burning time waits for the wind of the next step
    /// (the step's `settle_ignitions`).
    pub(crate) pending: Vec<usize>,
    /// Burnable cells with a non-fuel neighbour: where a breach can start or land
    /// ([`crate::gaps::near_non_fuel`]).
    pub(crate) near_non_fuel: Vec<bool>,
    /// Extra cells the sweep covers beyond the active ones' neighbours so a breach can land
    /// ([`crate::gaps::sweep_margin`]); 0 on a bed without non-fuel inside the domain.
    pub(crate) breach_margin: usize,
}

/// A row span holding no column.
pub(crate) const EMPTY_SPAN: (u32, u32) = (u32::MAX, 0);

/// Cell edge at which the view factors are evaluated, m: the paper's 20-m cells, on which the
/// crown bed is calibrated (`validation::crown_fuel`, Cruz et al. 2005).
pub const REFERENCE_CELL_M: f64 = 20.0;

/// Fuel-thickness quantum of the view-factor table, m.
const LEVEL_M: f32 = 0.5;

impl Scratch {
    /// Precompute the view factors (eq 12) and the per-cell constants for `fuel` and `p`. Build
    /// it once the fuel bed is final: a later change of the bed's load, thickness or wind laws
    /// ([`FuelBed::wind_law`]) needs a new scratch (the cell winds are refreshed only when the
    /// 10-m wind changes).
    pub fn new(fuel: &FuelBed, p: &Params) -> Self {
        let d = fuel.dims;
        // The view factors (eq 12) between a flame face and the next cell's fuel are taken at
        // the reference cell the model is calibrated on, not at the grid's: R0 = a / t_a
        // (eqs 2, 10-14) is Phi_ft(a) sigma T_c^4 h_f / q_ig, so with the grid's own a the
        // rate of a fuel would change with the cell size (a crown fire's head ran 15.7, 22.4,
        // 26.1, 27.6 m/min on 40, 20, 10, 5-m cells). On 20-m cells nothing changes.
        let a_phi = REFERENCE_CELL_M;
        let mut levels: Vec<u32> = (0..d.len())
            .filter(|&k| fuel.burnable(k))
            .map(|k| (fuel.thickness_m[k] / LEVEL_M).round().max(1.0) as u32)
            .collect();
        levels.sort_unstable();
        levels.dedup();
        let n = levels.len().max(1);
        let h_of = |l: u32| l as f64 * LEVEL_M as f64;
        let mut phi = vec![0.0f32; n * n];
        for (li, &l) in levels.iter().enumerate() {
            for (mi, &m) in levels.iter().enumerate() {
                let hf = h_of(l) * p.flame_height_ratio as f64;
                phi[li * n + mi] = phi_ft(a_phi, hf, h_of(m), a_phi / 2.0) as f32;
            }
        }
        let mut level = vec![0u16; d.len()];
        let mut ros_coeff = d.zeros();
        let mut flame_m = d.zeros();
        let mut load_ext = d.zeros();
        let mut loss = d.zeros();
        for k in 0..d.len() {
            if !fuel.burnable(k) {
                continue;
            }
            let l = (fuel.thickness_m[k] / LEVEL_M).round().max(1.0) as u32;
            let li = levels.binary_search(&l).unwrap_or(0);
            level[k] = li as u16;
            let hf = fuel.thickness_m[k] * p.flame_height_ratio;
            flame_m[k] = hf;
            // Eq 2 with eq 14: R = a / t_a, t_a = Q_ig / (Phi_ft P_f) (eqs 10-13), stored per
            // unit T_c^4 so a cooled flame radiates by its own temperature.
            let q_ig = p.q_ignition_j_m2(fuel.load0_kg_m2[k], fuel.moisture0[k]) as f64;
            let (a, t4) = (fuel.cell_m as f64, (p.t_flame_k as f64).powi(4));
            let p_f = flame_power_eq10(p.t_flame_k as f64, a, hf as f64);
            let t_a = crossing_time_eq14(a, q_ig, phi[li * n + li] as f64, p_f);
            ros_coeff[k] = (a / t_a / t4) as f32;
            load_ext[k] = p.residual_fraction * fuel.load0_kg_m2[k];
            loss[k] = p.k_h_w_m3_k * fuel.thickness_m[k];
        }
        let wind = (0..d.len())
            .map(|k| {
                CellWind::new(
                    p,
                    fuel.wind_law[k],
                    0.0,
                    0.0,
                    fuel.grad_x[k],
                    fuel.grad_y[k],
                )
            })
            .collect();
        Self {
            ros_coeff,
            flame_m,
            level,
            phi,
            n_levels: n,
            load_ext,
            loss,
            wind,
            u10_seen: d.zeros(),
            v10_seen: d.zeros(),
            rows: vec![Vec::new(); d.ny],
            active: None,
            row_active: vec![EMPTY_SPAN; d.ny],
            spans: vec![EMPTY_SPAN; d.ny],
            pending: Vec::new(),
            near_non_fuel: near_non_fuel(fuel),
            breach_margin: sweep_margin(fuel),
        }
    }

    /// The wind of padded cell `k` as last refreshed.
    #[inline(always)]
    pub(crate) fn wind(&self, k: usize) -> &CellWind {
        &self.wind[k]
    }

    /// Recompute the wind of the cells in interior columns `i0..=i1`, rows `j0..=j1` whose
    /// 10-m wind changed (bit for bit) since it was last computed. The check is a branch-free
    /// pass over the rows; only rows that changed are recomputed, in parallel.
    pub(crate) fn refresh_wind(
        &mut self,
        p: &Params,
        inp: &Inputs<'_>,
        (i0, i1, j0, j1): (usize, usize, usize, usize),
    ) {
        let d = inp.fuel.dims;
        let stride = d.stride();
        let (c0, c1) = (i0 + 1, i1 + 2);
        let differs = |a: &[f32], b: &[f32]| {
            a.iter()
                .zip(b)
                .fold(0u32, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
                != 0
        };
        // The whole window, not the sweep's row spans: refreshing only the spans changed
        // tubbs-2017's result (some cached wind outside them is read that was not traced), and
        // the pass is a cheap bit comparison.
        let row_changed = |pj: usize| {
            let r = pj * stride + c0..pj * stride + c1;
            differs(&inp.wind_u10_mps[r.clone()], &self.u10_seen[r.clone()])
                || differs(&inp.wind_v10_mps[r.clone()], &self.v10_seen[r])
        };
        if !(j0 + 1..=j1 + 1).any(row_changed) {
            return;
        }
        let rows = self
            .wind
            .par_chunks_mut(stride)
            .zip(self.u10_seen.par_chunks_mut(stride))
            .zip(self.v10_seen.par_chunks_mut(stride))
            .enumerate();
        rows.for_each(|(pj, ((wind, u_seen), v_seen))| {
            if pj < j0 + 1 || pj > j1 + 1 {
                return;
            }
            for pi in c0..c1 {
                let k = pj * stride + pi;
                let (u, v) = (inp.wind_u10_mps[k], inp.wind_v10_mps[k]);
                if u.to_bits() != u_seen[pi].to_bits() || v.to_bits() != v_seen[pi].to_bits() {
                    let (gx, gy) = (inp.fuel.grad_x[k], inp.fuel.grad_y[k]);
                    wind[pi] = CellWind::new(p, inp.fuel.wind_law[k], u, v, gx, gy);
                    (u_seen[pi], v_seen[pi]) = (u, v);
                }
            }
        });
    }

    /// Phi_ft (eq 12) from the flame of cell `from` to the fuel of cell `to`.
    #[inline(always)]
    pub(crate) fn phi(&self, from: usize, to: usize) -> f32 {
        self.phi[self.level[from] as usize * self.n_levels + self.level[to] as usize]
    }

    /// Head-free rate of spread of cell `k` on flat ground without wind (eq 2 with eq 14), m/s.
    pub fn ros0_mps(&self, k: usize, p: &Params) -> f32 {
        self.ros_coeff[k] * p.t_flame_k.powi(4)
    }

    /// Phi_ft of cell `k` radiating into fuel like its own.
    pub fn phi_self(&self, k: usize) -> f32 {
        self.phi(k, k)
    }

    /// The cells a step visits: the active box grown by one cell, and as far as a breach
    /// reaches where the bed has breaks, clipped to the grid.
    pub(crate) fn sweep_window(
        &self,
        d: airattack_core::Dims2,
    ) -> Option<(usize, usize, usize, usize)> {
        let (i0, i1, j0, j1) = self.active?;
        let m = 1 + self.breach_margin;
        Some((
            i0.saturating_sub(m),
            (i1 + m).min(d.nx - 1),
            j0.saturating_sub(m),
            (j1 + m).min(d.ny - 1),
        ))
    }

    pub(crate) fn widen(&mut self, i: usize, j: usize) {
        self.active = Some(match self.active {
            None => (i, i, j, j),
            Some((i0, i1, j0, j1)) => (i0.min(i), i1.max(i), j0.min(j), j1.max(j)),
        });
        let r = &mut self.row_active[j];
        *r = (r.0.min(i as u32), r.1.max(i as u32));
    }

    /// Set each row's span of visited columns from the cells that may change: the union of
    /// the rows within the sweep's margin (1 + the breach margin), grown by it, clipped.
    pub(crate) fn set_spans(&mut self, d: airattack_core::Dims2) {
        let m = 1 + self.breach_margin;
        let ny = d.ny;
        for j in 0..ny {
            let (mut lo, mut hi) = EMPTY_SPAN;
            for jj in j.saturating_sub(m)..=(j + m).min(ny - 1) {
                let r = self.row_active[jj];
                lo = lo.min(r.0);
                hi = hi.max(r.1);
            }
            self.spans[j] = if lo <= hi {
                (
                    lo.saturating_sub(m as u32),
                    (hi + m as u32).min(d.nx as u32 - 1),
                )
            } else {
                EMPTY_SPAN
            };
        }
    }
}

/// New values of one cell.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Update {
    pub(crate) k: u32,
    pub(crate) cell: u8,
    pub(crate) temp_k: f32,
    pub(crate) moisture: f32,
    pub(crate) load: f32,
    pub(crate) src: (f32, f32, f32),
    pub(crate) ignited_s: f32,
    pub(crate) integrated_s: f32,
    pub(crate) burn_rate: f32,
    pub(crate) consumed: f32,
    pub(crate) fire_type: u8,
    pub(crate) intensity: f32,
    pub(crate) rate_factor: f32,
    pub(crate) spread: f32,
}

/// The burning neighbour whose wavelet reaches a cell first.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Candidate {
    pub(crate) from: usize,
    pub(crate) src: (f32, f32, f32),
    /// Unit vector from the virtual source to the cell, and the distance, m.
    pub(crate) e: (f32, f32),
    pub(crate) dist: f32,
    /// When the front stands one cell from the cell's centre, s.
    pub(crate) t_window: f32,
    /// Radiation the cell receives, W/m^2 (eq 21 without lattice weights).
    pub(crate) q_in: f32,
}
