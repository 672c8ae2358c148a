//! Forces on the air (paper eqs 25-30): buoyancy, vorticity confinement, aircraft.
//!
//! Buoyancy (eq 25) is measured against the ambient air at the same height. For an ideal gas at
//! the ambient pressure the exact acceleration of a parcel is g (rho_amb - rho) / rho =
//! g (1 - T_amb / T) = g (1 - theta_amb / theta): it stays below g however hot the gas is (7.75
//! m/s^2 at 1398 K over 298 K, where the linear form lambda_T dT gives 37 m/s^2). Carrying
//! potential temperature accounts for adiabatic cooling: a rising parcel keeps its theta, the
//! stable ISA's theta_amb grows with height, so the parcel's buoyancy falls as it should. The
//! ambient value on a face is the mean of the two ambient cell values, exactly as the parcel's,
//! so the resting ambient atmosphere feels exactly zero force.

use crate::grid::layers_mut;
use crate::inputs::CellForce;
use crate::params::{Formulation, Params};
use crate::state::State;
use airattack_core::consts::G0;
use airattack_core::Dims3;
use rayon::prelude::*;

/// Vertical acceleration on a face between cells of potential temperatures `th_lo`, `th_hi`
/// whose ambient values are `amb_lo`, `amb_hi` (eq 25, ambient-relative exact form), m/s^2.
#[inline(always)]
pub fn buoyancy(th_lo: f32, th_hi: f32, amb_lo: f32, amb_hi: f32) -> f32 {
    let th = 0.5 * (th_lo + th_hi);
    let amb = 0.5 * (amb_lo + amb_hi);
    G0 as f32 * (1.0 - amb / th)
}

/// The paper's eq 25 as written, vertical part: -lambda_D rho_a + lambda_T (T - T_amb) with
/// lambda_D = g / rho_amb and lambda_T = g / T_amb, rho_a = rho_amb T_amb / T (ideal gas at the
/// ambient pressure), m/s^2. At rest in the ambient it is -g.
#[inline(always)]
pub fn paper_force(t: f32, t_amb: f32) -> f32 {
    let g = G0 as f32;
    -g * t_amb / t + g * (t - t_amb) / t_amb
}

/// Add the body forces of one step (buoyancy and, if `conf` is given, the confinement force at
/// cell centres) to the face velocities.
pub fn add_body_forces(s: &mut State, p: &Params, conf: Option<&[Vec<f32>; 3]>, dt: f32) {
    let d = p.dims;
    let (sz, sy) = (d.sz(), d.sy());
    let amb = &p.ambient;
    let paper = p.config().formulation == Formulation::PaperNoProjection;
    let theta = &s.theta;
    let fluid = &p.geometry.fluid;
    let has_v = !p.is_2d();
    let layers = layers_mut(vec![&mut s.u, &mut s.v, &mut s.w], sz);
    layers.into_par_iter().enumerate().for_each(|(pk, mut l)| {
        if pk < 1 || pk > d.nz + 1 {
            return;
        }
        let (lo, hi) = (pk - 1, pk);
        let (a_lo, a_hi) = (amb.theta_k[lo], amb.theta_k[hi]);
        let (t_lo, t_hi) = (amb.t_k[lo], amb.t_k[hi]);
        let (e_lo, e_hi) = (amb.exner[lo], amb.exner[hi]);
        let base = pk * sz;
        for pj in 1..d.ny + 1 {
            for pi in 1..d.nx + 1 {
                let c = base + pj * sy + pi;
                let mut fz = 0.0;
                if pk >= 2 && fluid[c] == 1 && fluid[c - sz] == 1 {
                    fz = if paper {
                        let t = 0.5 * (theta[c - sz] * e_lo + theta[c] * e_hi);
                        paper_force(t, 0.5 * (t_lo + t_hi))
                    } else {
                        buoyancy(theta[c - sz], theta[c], a_lo, a_hi)
                    };
                }
                if let Some(f) = conf {
                    if pk <= d.nz {
                        l[0][c - base] += dt * 0.5 * (f[0][c - 1] + f[0][c]);
                        if has_v {
                            l[1][c - base] += dt * 0.5 * (f[1][c - sy] + f[1][c]);
                        }
                    }
                    if pk >= 2 {
                        fz += 0.5 * (f[2][c - sz] + f[2][c]);
                    }
                }
                l[2][c - base] += dt * fz;
            }
        }
    });
}

/// Vorticity confinement force of eqs 26-28 at cell centres, f = eps a (N x omega'), written
/// into `out`; `mag` is scratch. omega' is the vorticity of the departure from the inflow profile
/// (the sheared inflow's own vorticity is not numerical dissipation's victim and is left alone).
pub fn confinement(
    s: &State,
    p: &Params,
    eps_per_s: f32,
    out: &mut [Vec<f32>; 3],
    mag: &mut [f32],
) {
    let d = p.dims;
    let (sz, sy) = (d.sz(), d.sy());
    let h = p.cell_m() as f32;
    let (ua, va) = (&p.ambient.u_mps, &p.ambient.v_mps);
    let (u, v, w) = (&s.u, &s.v, &s.w);
    let fluid = &p.geometry.fluid;
    // Centre velocity (departure from the inflow, both components) of padded cell c in layer pk.
    let cu = |c: usize, pk: usize| 0.5 * (u[c] + u[c + 1]) - ua[pk];
    let cv = |c: usize, pk: usize| 0.5 * (v[c] + v[c + sy]) - va[pk];
    let cw = |c: usize| 0.5 * (w[c] + w[c + sz]);
    let inv2h = 0.5 / h;
    // eq 26: omega = curl u at centres, central differences.
    {
        let [ox, oy, oz] = out;
        let layers = layers_mut(
            vec![&mut ox[..], &mut oy[..], &mut oz[..], &mut mag[..]],
            sz,
        );
        layers.into_par_iter().enumerate().for_each(|(pk, mut l)| {
            if pk < 1 || pk > d.nz {
                return;
            }
            let base = pk * sz;
            for pj in 1..d.ny + 1 {
                for pi in 1..d.nx + 1 {
                    let c = base + pj * sy + pi;
                    let o = if fluid[c] == 1 {
                        let dwdy = (cw(c + sy) - cw(c - sy)) * inv2h;
                        let dvdz = (cv(c + sz, pk + 1) - cv(c - sz, pk - 1)) * inv2h;
                        let dudz = (cu(c + sz, pk + 1) - cu(c - sz, pk - 1)) * inv2h;
                        let dwdx = (cw(c + 1) - cw(c - 1)) * inv2h;
                        let dvdx = (cv(c + 1, pk) - cv(c - 1, pk)) * inv2h;
                        let dudy = (cu(c + sy, pk) - cu(c - sy, pk)) * inv2h;
                        [dwdy - dvdz, dudz - dwdx, dvdx - dudy]
                    } else {
                        [0.0; 3]
                    };
                    let i = c - base;
                    l[0][i] = o[0];
                    l[1][i] = o[1];
                    l[2][i] = o[2];
                    l[3][i] = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
                }
            }
        });
    }
    // eqs 27-28: N = grad|omega| / |grad|omega||, f = eps a (N x omega), in place.
    let mag = &*mag;
    let k = eps_per_s * h;
    let [ox, oy, oz] = out;
    let layers = layers_mut(vec![&mut ox[..], &mut oy[..], &mut oz[..]], sz);
    layers.into_par_iter().enumerate().for_each(|(pk, mut l)| {
        if pk < 1 || pk > d.nz {
            return;
        }
        let base = pk * sz;
        for pj in 1..d.ny + 1 {
            for pi in 1..d.nx + 1 {
                let c = base + pj * sy + pi;
                let i = c - base;
                let g = [
                    mag[c + 1] - mag[c - 1],
                    mag[c + sy] - mag[c - sy],
                    mag[c + sz] - mag[c - sz],
                ];
                let gn = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
                let o = [l[0][i], l[1][i], l[2][i]];
                let f = if gn > 1e-12 * (mag[c] + 1e-12) && fluid[c] == 1 {
                    let n = [g[0] / gn, g[1] / gn, g[2] / gn];
                    [
                        k * (n[1] * o[2] - n[2] * o[1]),
                        k * (n[2] * o[0] - n[0] * o[2]),
                        k * (n[0] * o[1] - n[1] * o[0]),
                    ]
                } else {
                    [0.0; 3]
                };
                l[0][i] = f[0];
                l[1][i] = f[1];
                l[2][i] = f[2];
            }
        }
    });
}

/// Add aircraft forces (eq 29) to the faces of their cells: acceleration F / (rho V), rho the
/// cell's density at its temperature, shared equally between the two faces of each axis.
pub fn add_cell_forces(s: &mut State, p: &Params, forces: &[CellForce], dt: f32) {
    let d: Dims3 = p.dims;
    let vol = p.cell_m().powi(3) as f32;
    for f in forces {
        let [i, j, k] = f.cell;
        if i >= d.nx || j >= d.ny || k >= d.nz || !f.force_n.iter().all(|x| x.is_finite()) {
            continue;
        }
        let c = d.idx(i, j, k);
        if p.geometry.fluid[c] == 0 {
            continue;
        }
        let pk = k + 1;
        let t = s.theta[c] * p.ambient.exner[pk];
        let rho = p.ambient.rho_kg_m3[pk] * p.ambient.t_k[pk] / t.max(1.0);
        let a = f.force_n.map(|x| x / (rho * vol) * dt * 0.5);
        s.u[c] += a[0];
        s.u[c + 1] += a[0];
        if !p.is_2d() {
            s.v[c] += a[1];
            s.v[c + d.sy()] += a[1];
        }
        s.w[c] += a[2];
        s.w[c + d.sz()] += a[2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ambient_relative_buoyancy_is_exact_ideal_gas_and_zero_in_the_ambient() {
        // DESIGN.md 4.2: at 1398 K over 298 K the exact form gives 7.75 m/s^2.
        let b = buoyancy(1398.15, 1398.15, 298.15, 298.15);
        assert!((b - 7.7153).abs() < 0.05, "{b}");
        assert_eq!(buoyancy(301.7, 302.1, 301.7, 302.1), 0.0);
        assert!(buoyancy(290.0, 290.0, 300.0, 300.0) < 0.0);
        // The paper's linear form at the same temperatures.
        let lin = paper_force(1398.15, 298.15) + G0 as f32 * 298.15 / 1398.15;
        assert!((lin - 36.18).abs() < 0.1, "{lin}");
        assert!((paper_force(288.0, 288.0) + G0 as f32).abs() < 1e-5);
    }
}
