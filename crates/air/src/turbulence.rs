//! Eddy viscosity: the nu of eq 24 and, through the turbulent Prandtl number, the kappa of
//! eqs 31-32.
//!
//! The paper's coefficients are molecular in form; at cells of metres to tens of metres only
//! the unresolved eddies mix, so the coefficients are eddy values. The default is Smagorinsky's
//! (1963): nu_t = (C_s a)^2 |S|, |S| = sqrt(2 S_ij S_ij) of the resolved strain rate, which
//! mixes where the resolved flow shears (the plume, its edges, the wake of terrain) and leaves a
//! quiet atmosphere alone. A constant eddy viscosity everywhere was tried first: any value large
//! enough to matter in the plume (0.2 a x 1 m/s) also smothers its rise, halving the bent-over
//! plume rise against Briggs at 5 m cells.

use crate::grid::layers_mut;
use crate::params::{EddyViscosity, Params};
use crate::state::State;
use rayon::prelude::*;

/// Write the eddy viscosity of every interior cell into `nu` (ghosts hold the background) and
/// each layer's largest value into `layer_max`; return the largest, m^2/s.
pub fn eddy_viscosity(
    s: &State,
    p: &Params,
    model: EddyViscosity,
    nu: &mut [f32],
    layer_max: &mut Vec<f32>,
) -> f32 {
    let d = p.dims;
    let (sy, sz) = (d.sy(), d.sz());
    let h = p.cell_m() as f32;
    match model {
        EddyViscosity::Constant { m2_s } => {
            nu.par_iter_mut().for_each(|x| *x = m2_s as f32);
            layer_max.clear();
            layer_max.resize(d.nz + 2, m2_s as f32);
            m2_s as f32
        }
        EddyViscosity::Smagorinsky {
            coefficient,
            background_m2_s,
        } => {
            let l2 = (coefficient as f32 * h).powi(2);
            let bg = background_m2_s as f32;
            let (u, v, w) = (&s.u, &s.v, &s.w);
            let inv = 1.0 / h;
            let inv2 = 0.5 / h;
            let fluid = &p.geometry.fluid;
            let nx = d.nx;
            let maxima: Vec<f32> = nu
                .par_chunks_mut(sz)
                .enumerate()
                .map(|(pk, l)| {
                    if pk < 1 || pk > d.nz {
                        l.fill(bg);
                        return bg;
                    }
                    // The ghost rows and columns take the background; the rows' kernel
                    // writes every interior cell.
                    l[..sy].fill(bg);
                    l[(d.ny + 1) * sy..].fill(bg);
                    for pj in 1..d.ny + 1 {
                        l[pj * sy] = bg;
                        l[pj * sy + nx + 1] = bg;
                    }
                    let base = pk * sz;
                    let mut m = bg;
                    for pj in 1..d.ny + 1 {
                        // The row as straight lines (so the loop vectorises): `at(f, o)` is
                        // field f from padded cell c0 + o on.
                        let c0 = base + pj * sy + 1;
                        let at = |f, o| crate::grid::line(f, c0, o, nx);
                        let (syi, szi) = (sy as isize, sz as isize);
                        let (u0, u1) = (at(u, 0), at(u, 1));
                        let (uyp, uyp1, uym, uym1) =
                            (at(u, syi), at(u, syi + 1), at(u, -syi), at(u, 1 - syi));
                        let (uzp, uzp1, uzm, uzm1) =
                            (at(u, szi), at(u, szi + 1), at(u, -szi), at(u, 1 - szi));
                        let (v0, vy) = (at(v, 0), at(v, syi));
                        let (vxp, vxpy, vxm, vxmy) =
                            (at(v, 1), at(v, 1 + syi), at(v, -1), at(v, syi - 1));
                        let (vzp, vzpy, vzm, vzmy) =
                            (at(v, szi), at(v, szi + syi), at(v, -szi), at(v, syi - szi));
                        let (w0, wz) = (at(w, 0), at(w, szi));
                        let (wxp, wxpz, wxm, wxmz) =
                            (at(w, 1), at(w, 1 + szi), at(w, -1), at(w, szi - 1));
                        let (wyp, wypz, wym, wymz) =
                            (at(w, syi), at(w, syi + szi), at(w, -syi), at(w, szi - syi));
                        let fl = &fluid[c0..c0 + nx];
                        let o = &mut l[c0 - base..c0 - base + nx];
                        smagorinsky_row(
                            [
                                u0, u1, uyp, uyp1, uym, uym1, uzp, uzp1, uzm, uzm1, v0, vy, vxp,
                                vxpy, vxm, vxmy, vzp, vzpy, vzm, vzmy, w0, wz, wxp, wxpz, wxm,
                                wxmz, wyp, wypz, wym, wymz,
                            ],
                            fl,
                            [inv, inv2, l2, bg],
                            o,
                        );
                        // Every value is >= bg >= 0, so the largest |x| is the largest x.
                        m = m.max(crate::grid::max_abs_chunk(o));
                    }
                    m
                })
                .collect();
            let max = maxima.iter().copied().fold(0.0, f32::max);
            *layer_max = maxima;
            max
        }
    }
}

/// The eddy viscosity at each velocity component's sample points (the mean of the two cells
/// a face lies between), written into `out[0..3]`.
pub fn at_faces(p: &Params, nu: &[f32], out: &mut [Vec<f32>]) {
    let d = p.dims;
    let (sy, sz) = (d.sy(), d.sz());
    let offs = [1usize, sy, sz];
    let fields: Vec<&mut [f32]> = out.iter_mut().take(3).map(|v| v.as_mut_slice()).collect();
    let layers = layers_mut(fields, sz);
    layers.into_par_iter().enumerate().for_each(|(pk, mut l)| {
        let base = pk * sz;
        for (a, o) in l.iter_mut().enumerate() {
            // Samples with no neighbour below the array's start take their own cell's value.
            let k = offs[a].saturating_sub(base).min(sz);
            o[..k].copy_from_slice(&nu[base..base + k]);
            let c = base + k;
            crate::grid::mean2(&nu[c..base + sz], &nu[c - offs[a]..], &mut o[k..]);
        }
    });
}

/// One row of the Smagorinsky viscosity bg + (C a)^2 |S|: `f` are the 30 velocity lines of the
/// strain (in `eddy_viscosity`'s order), `k` = [1 / a, 1 / (2 a), (C a)^2, bg]; solid cells
/// keep the background.
#[inline(never)]
fn smagorinsky_row(f: [&[f32]; 30], fl: &[u8], k: [f32; 4], o: &mut [f32]) {
    let n = o.len();
    let [u0, u1, uyp, uyp1, uym, uym1, uzp, uzp1, uzm, uzm1, v0, vy, vxp, vxpy, vxm, vxmy, vzp, vzpy, vzm, vzmy, w0, wz, wxp, wxpz, wxm, wxmz, wyp, wypz, wym, wymz] =
        f.map(|v| &v[..n]);
    let fl = &fl[..n];
    let [inv, inv2, l2, bg] = k;
    for q in 0..n {
        let cu = |a: f32, b: f32| 0.5 * (a + b);
        let dudx = (u1[q] - u0[q]) * inv;
        let dvdy = (vy[q] - v0[q]) * inv;
        let dwdz = (wz[q] - w0[q]) * inv;
        let dudy = (cu(uyp[q], uyp1[q]) - cu(uym[q], uym1[q])) * inv2;
        let dudz = (cu(uzp[q], uzp1[q]) - cu(uzm[q], uzm1[q])) * inv2;
        let dvdx = (cu(vxp[q], vxpy[q]) - cu(vxm[q], vxmy[q])) * inv2;
        let dvdz = (cu(vzp[q], vzpy[q]) - cu(vzm[q], vzmy[q])) * inv2;
        let dwdx = (cu(wxp[q], wxpz[q]) - cu(wxm[q], wxmz[q])) * inv2;
        let dwdy = (cu(wyp[q], wypz[q]) - cu(wym[q], wymz[q])) * inv2;
        let (sxy, sxz, syz) = (dudy + dvdx, dudz + dwdx, dvdz + dwdy);
        // 2 S_ij S_ij = 2 (Sxx^2 + Syy^2 + Szz^2) + (dudy + dvdx)^2 + ...
        let s2 =
            2.0 * (dudx * dudx + dvdy * dvdy + dwdz * dwdz) + sxy * sxy + sxz * sxz + syz * syz;
        let x = bg + l2 * s2.sqrt();
        o[q] = if fl[q] != 0 { x } else { bg };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::AirConfig;

    #[test]
    fn smagorinsky_is_zero_in_uniform_flow_and_matches_a_simple_shear() {
        let cfg = AirConfig {
            nx: 8,
            ny: 6,
            nz: 8,
            cell_m: 10.0,
            ..AirConfig::default()
        };
        let p = Params::new(cfg, None).unwrap();
        let d = p.dims;
        let mut s = State::ambient(&p);
        let mut nu = d.zeros();
        let model = EddyViscosity::Smagorinsky {
            coefficient: 0.2,
            background_m2_s: 0.0,
        };
        let mut lm = Vec::new();
        assert_eq!(eddy_viscosity(&s, &p, model, &mut nu, &mut lm), 0.0);
        assert!(lm.iter().all(|&x| x == 0.0));
        // u = 0.1 z: |S| = 0.1 1/s, nu = (0.2 * 10)^2 * 0.1 = 0.4 m^2/s.
        for pk in 0..d.nz + 2 {
            for c in pk * d.sz()..(pk + 1) * d.sz() {
                s.u[c] = 0.1 * (pk as f32 - 0.5) * 10.0;
            }
        }
        let m = eddy_viscosity(&s, &p, model, &mut nu, &mut lm);
        assert!((lm[4] - 0.4).abs() < 1e-4);
        assert!(
            (nu[d.idx(3, 3, 4)] - 0.4).abs() < 1e-4,
            "{}",
            nu[d.idx(3, 3, 4)]
        );
        assert!((m - 0.4).abs() < 1e-4);
    }
}
