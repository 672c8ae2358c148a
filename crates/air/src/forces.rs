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
        let nx = d.nx;
        let (syi, szi) = (sy as isize, sz as isize);
        let [lu, lv, lw] = &mut l[..] else {
            unreachable!("three fields")
        };
        for pj in 1..d.ny + 1 {
            // Rows as straight lines, so the loops vectorise.
            let c0 = base + pj * sy + 1;
            let r = c0 - base;
            let (ou, ov, ow) = (&mut lu[r..r + nx], &mut lv[r..r + nx], &mut lw[r..r + nx]);
            let at = |f, o| crate::grid::line(f, c0, o, nx);
            if pk >= 2 {
                let (th_lo, th_hi) = (at(theta, -szi), at(theta, 0));
                let (fl_lo, fl_hi) = (&fluid[c0 - sz..c0 - sz + nx], &fluid[c0..c0 + nx]);
                let f2 = conf.map(|f| (at(&f[2], -szi), at(&f[2], 0)));
                for q in 0..nx {
                    let open = fl_hi[q] == 1 && fl_lo[q] == 1;
                    let b = if paper {
                        let t = 0.5 * (th_lo[q] * e_lo + th_hi[q] * e_hi);
                        paper_force(t, 0.5 * (t_lo + t_hi))
                    } else {
                        buoyancy(th_lo[q], th_hi[q], a_lo, a_hi)
                    };
                    let mut fz = if open { b } else { 0.0 };
                    if let Some((lo, hi)) = f2 {
                        fz += 0.5 * (lo[q] + hi[q]);
                    }
                    ow[q] += dt * fz;
                }
            } else {
                for x in ow.iter_mut() {
                    *x += dt * 0.0;
                }
            }
            if let (Some(f), true) = (conf, pk <= d.nz) {
                let (w0, e0) = (at(&f[0], -1), at(&f[0], 0));
                for q in 0..nx {
                    ou[q] += dt * 0.5 * (w0[q] + e0[q]);
                }
                if has_v {
                    let (s1, n1) = (at(&f[1], -syi), at(&f[1], 0));
                    for q in 0..nx {
                        ov[q] += dt * 0.5 * (s1[q] + n1[q]);
                    }
                }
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
    let inv2h = 0.5 / h;
    let nx = d.nx;
    // Row slices: `at(f, c0, o)` is field f from padded cell c0 + o on, nx values.
    let at = |f, c0, o| crate::grid::line(f, c0, o, nx);
    let (syi, szi) = (sy as isize, sz as isize);
    // eq 26: omega = curl u' at centres, central differences, where u' = u - (u_amb, v_amb, 0)
    // is the departure from the inflow (both components) and a centre value is the mean of the
    // cell's two faces. Rows as straight lines, so the loops vectorise.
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
            let (ua0, uap, uam) = (ua[pk], ua[pk + 1], ua[pk - 1]);
            let (va0, vap, vam) = (va[pk], va[pk + 1], va[pk - 1]);
            for pj in 1..d.ny + 1 {
                let c0 = base + pj * sy + 1;
                let (wyp, wypz, wym, wymz) = (
                    at(w, c0, syi),
                    at(w, c0, syi + szi),
                    at(w, c0, -syi),
                    at(w, c0, szi - syi),
                );
                let (vzp, vzpy, vzm, vzmy) = (
                    at(v, c0, szi),
                    at(v, c0, szi + syi),
                    at(v, c0, -szi),
                    at(v, c0, syi - szi),
                );
                let (uzp, uzp1, uzm, uzm1) = (
                    at(u, c0, szi),
                    at(u, c0, szi + 1),
                    at(u, c0, -szi),
                    at(u, c0, 1 - szi),
                );
                let (wxp, wxpz, wxm, wxmz) = (
                    at(w, c0, 1),
                    at(w, c0, 1 + szi),
                    at(w, c0, -1),
                    at(w, c0, szi - 1),
                );
                let (vxp, vxpy, vxm, vxmy) = (
                    at(v, c0, 1),
                    at(v, c0, 1 + syi),
                    at(v, c0, -1),
                    at(v, c0, syi - 1),
                );
                let (uyp, uyp1, uym, uym1) = (
                    at(u, c0, syi),
                    at(u, c0, syi + 1),
                    at(u, c0, -syi),
                    at(u, c0, 1 - syi),
                );
                let fl = &fluid[c0..c0 + nx];
                let r = c0 - base;
                let [l0, l1, l2, l3] = &mut l[..] else {
                    unreachable!("four fields")
                };
                let (o0, o1, o2, om) = (
                    &mut l0[r..r + nx],
                    &mut l1[r..r + nx],
                    &mut l2[r..r + nx],
                    &mut l3[r..r + nx],
                );
                vorticity_row(
                    [
                        wyp, wypz, wym, wymz, vzp, vzpy, vzm, vzmy, uzp, uzp1, uzm, uzm1, wxp,
                        wxpz, wxm, wxmz, vxp, vxpy, vxm, vxmy, uyp, uyp1, uym, uym1,
                    ],
                    fl,
                    [uap, uam, vap, vam, ua0, va0, inv2h],
                    [o0, o1, o2, om],
                );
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
            let c0 = base + pj * sy + 1;
            let (mxp, mxm, myp, mym, mzp, mzm, mc) = (
                at(mag, c0, 1),
                at(mag, c0, -1),
                at(mag, c0, syi),
                at(mag, c0, -syi),
                at(mag, c0, szi),
                at(mag, c0, -szi),
                at(mag, c0, 0),
            );
            let fl = &fluid[c0..c0 + nx];
            let r = c0 - base;
            let [l0, l1, l2] = &mut l[..] else {
                unreachable!("three fields")
            };
            let (o0, o1, o2) = (&mut l0[r..r + nx], &mut l1[r..r + nx], &mut l2[r..r + nx]);
            confinement_row([mxp, mxm, myp, mym, mzp, mzm, mc], fl, k, [o0, o1, o2]);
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

/// One row of the vorticity of the departure from the inflow (eq 26) and its magnitude:
/// `f` = the 24 velocity lines in `confinement`'s order, `k` = the ambient u above and below,
/// v above and below, u and v at the layer, and 1 / (2 a); solid cells get zero.
#[inline(never)]
fn vorticity_row(f: [&[f32]; 24], fl: &[u8], k: [f32; 7], out: [&mut [f32]; 4]) {
    let [o0, o1, o2, om] = out;
    let n = o0.len();
    let (o1, o2, om) = (&mut o1[..n], &mut o2[..n], &mut om[..n]);
    let [wyp, wypz, wym, wymz, vzp, vzpy, vzm, vzmy, uzp, uzp1, uzm, uzm1, wxp, wxpz, wxm, wxmz, vxp, vxpy, vxm, vxmy, uyp, uyp1, uym, uym1] =
        f.map(|v| &v[..n]);
    let fl = &fl[..n];
    let [uap, uam, vap, vam, ua0, va0, inv2h] = k;
    let cen = |a: f32, b: f32| 0.5 * (a + b);
    for q in 0..n {
        let dwdy = (cen(wyp[q], wypz[q]) - cen(wym[q], wymz[q])) * inv2h;
        let dvdz = ((cen(vzp[q], vzpy[q]) - vap) - (cen(vzm[q], vzmy[q]) - vam)) * inv2h;
        let dudz = ((cen(uzp[q], uzp1[q]) - uap) - (cen(uzm[q], uzm1[q]) - uam)) * inv2h;
        let dwdx = (cen(wxp[q], wxpz[q]) - cen(wxm[q], wxmz[q])) * inv2h;
        let dvdx = ((cen(vxp[q], vxpy[q]) - va0) - (cen(vxm[q], vxmy[q]) - va0)) * inv2h;
        let dudy = ((cen(uyp[q], uyp1[q]) - ua0) - (cen(uym[q], uym1[q]) - ua0)) * inv2h;
        let on = fl[q] == 1;
        let o = [
            if on { dwdy - dvdz } else { 0.0 },
            if on { dudz - dwdx } else { 0.0 },
            if on { dvdx - dudy } else { 0.0 },
        ];
        o0[q] = o[0];
        o1[q] = o[1];
        o2[q] = o[2];
        om[q] = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
    }
}

/// One row of the confinement force f = eps a (N x omega) of eqs 27-28, in place over the
/// vorticity `o`: `m` = |omega| at the east, west, north, south, upper, lower neighbours and the
/// cell, `k` = eps a; solid cells and cells with no gradient of |omega| get zero.
#[inline(never)]
fn confinement_row(m: [&[f32]; 7], fl: &[u8], k: f32, o: [&mut [f32]; 3]) {
    let [o0, o1, o2] = o;
    let n = o0.len();
    let (o1, o2) = (&mut o1[..n], &mut o2[..n]);
    let [mxp, mxm, myp, mym, mzp, mzm, mc] = m.map(|v| &v[..n]);
    let fl = &fl[..n];
    for q in 0..n {
        let g = [mxp[q] - mxm[q], myp[q] - mym[q], mzp[q] - mzm[q]];
        let gn = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        let o = [o0[q], o1[q], o2[q]];
        let on = (gn > 1e-12 * (mc[q] + 1e-12)) & (fl[q] == 1);
        let n = [g[0] / gn, g[1] / gn, g[2] / gn];
        let f = [
            k * (n[1] * o[2] - n[2] * o[1]),
            k * (n[2] * o[0] - n[0] * o[2]),
            k * (n[0] * o[1] - n[1] * o[0]),
        ];
        o0[q] = if on { f[0] } else { 0.0 };
        o1[q] = if on { f[1] } else { 0.0 };
        o2[q] = if on { f[2] } else { 0.0 };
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
