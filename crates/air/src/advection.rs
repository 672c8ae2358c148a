//! Semi-Lagrangian advection (the paper's "tracing the speed backwards", after Stam 1999) and
//! its MacCormack correction (Selle, Fedkiw, Kim, Liu & Rossignac 2008).
//!
//! Each sample point is traced back along the velocity over the step (midpoint rule) and the
//! field is interpolated trilinearly there; unconditionally stable. MacCormack traces the
//! semi-Lagrangian result forward again, takes half the round-trip error off, and clamps the
//! result to the eight values the forward step interpolated from, so no new extrema appear.
//! Several fields at the same stagger share one trace.

use crate::grid::{interp, interp_minmax, layers_mut, Range3, Vel, CENTRE, U_FACE, V_FACE, W_FACE};

/// The staggers, indexed by the kernels' const parameter (so each stagger's velocity-at-sample
/// code is compiled without run-time comparisons).
const STAGGERS: [[f32; 3]; 4] = [CENTRE, U_FACE, V_FACE, W_FACE];

fn stagger_index(off: [f32; 3]) -> usize {
    STAGGERS
        .iter()
        .position(|&o| o == off)
        .expect("one of CENTRE, U_FACE, V_FACE, W_FACE")
}
use airattack_core::Dims3;
use rayon::prelude::*;

/// Copy the values of a layer `src` that lie outside the x-y part of `range` into `dst` (all
/// of them when the layer itself is outside, `inside` false): the kernels write the rest.
fn copy_outside(dst: &mut [f32], src: &[f32], range: Range3, sy: usize, inside: bool) {
    if !inside {
        dst.copy_from_slice(src);
        return;
    }
    let (r0, r1) = (range.lo[1] * sy, (range.hi[1] + 1) * sy);
    dst[..r0].copy_from_slice(&src[..r0]);
    dst[r1..].copy_from_slice(&src[r1..]);
    for pj in range.lo[1]..range.hi[1] + 1 {
        let row = pj * sy;
        let (a, b) = (row + range.lo[0], row + range.hi[0] + 1);
        dst[row..a].copy_from_slice(&src[row..a]);
        dst[b..row + sy].copy_from_slice(&src[b..row + sy]);
    }
}

/// Semi-Lagrangian step of `src` fields (sampled at offset `off`) into `dst` over `range`;
/// `s` = dt / a (times a velocity factor). Values outside `range` are copied. With `bounds`,
/// the least and greatest of the eight values each result was interpolated from are written
/// too (for [`maccormack`]'s clamp): `bounds[f] = (lo, hi)`. Returns false if a written value
/// is not finite.
#[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices.
pub fn semi_lagrangian(
    d: Dims3,
    off: [f32; 3],
    range: Range3,
    vel: Vel,
    s: f32,
    src: &[&[f32]],
    dst: Vec<&mut [f32]>,
    bounds: Option<Vec<(&mut [f32], &mut [f32])>>,
) -> bool {
    match stagger_index(off) {
        0 => sl_impl::<0>(d, range, vel, s, src, dst, bounds),
        1 => sl_impl::<1>(d, range, vel, s, src, dst, bounds),
        2 => sl_impl::<2>(d, range, vel, s, src, dst, bounds),
        _ => sl_impl::<3>(d, range, vel, s, src, dst, bounds),
    }
}

fn sl_impl<const S: usize>(
    d: Dims3,
    range: Range3,
    vel: Vel,
    s: f32,
    src: &[&[f32]],
    dst: Vec<&mut [f32]>,
    bounds: Option<Vec<(&mut [f32], &mut [f32])>>,
) -> bool {
    let off = STAGGERS[S];
    let (sy, sz) = (d.sy(), d.sz());
    let nf = src.len();
    let mut all: Vec<&mut [f32]> = dst;
    let with_bounds = bounds.is_some();
    if let Some(b) = bounds {
        for (lo, hi) in b {
            all.push(lo);
            all.push(hi);
        }
    }
    let layers = layers_mut(all, sz);
    layers
        .into_par_iter()
        .enumerate()
        .map(|(pk, mut out)| {
            let base = pk * sz;
            let inside = range.has_z(pk);
            for f in 0..nf {
                let sl = &src[f][base..base + sz];
                copy_outside(out[f], sl, range, sy, inside);
                if with_bounds {
                    copy_outside(out[nf + 2 * f], sl, range, sy, inside);
                    copy_outside(out[nf + 2 * f + 1], sl, range, sy, inside);
                }
            }
            if !inside {
                return true;
            }
            let mut ok = true;
            for pj in range.lo[1]..range.hi[1] + 1 {
                for pi in range.lo[0]..range.hi[0] + 1 {
                    let x = [pi as f32 + off[0], pj as f32 + off[1], pk as f32 + off[2]];
                    let i = pj * sy + pi;
                    let xd = vel.trace_from(d, x, vel.at_sample(d, off, base + i), s);
                    for f in 0..nf {
                        let v = if with_bounds {
                            let (v, lo, hi) = interp_minmax(src[f], d, off, xd);
                            out[nf + 2 * f][i] = lo;
                            out[nf + 2 * f + 1][i] = hi;
                            v
                        } else {
                            interp(src[f], d, off, xd)
                        };
                        ok &= v.is_finite();
                        out[f][i] = v;
                    }
                }
            }
            ok
        })
        .reduce(|| true, |a, b| a && b)
}

/// MacCormack correction: given the semi-Lagrangian result `hat` of `src` and its stencil
/// bounds, write hat + (src - back(hat)) / 2, clamped to the bounds, into `dst`.
#[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices.
pub fn maccormack(
    d: Dims3,
    off: [f32; 3],
    range: Range3,
    vel: Vel,
    s: f32,
    src: &[&[f32]],
    hat: &[&[f32]],
    bounds: &[(&[f32], &[f32])],
    dst: Vec<&mut [f32]>,
) -> bool {
    match stagger_index(off) {
        0 => mc_impl::<0>(d, range, vel, s, src, hat, bounds, dst),
        1 => mc_impl::<1>(d, range, vel, s, src, hat, bounds, dst),
        2 => mc_impl::<2>(d, range, vel, s, src, hat, bounds, dst),
        _ => mc_impl::<3>(d, range, vel, s, src, hat, bounds, dst),
    }
}

#[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices.
fn mc_impl<const S: usize>(
    d: Dims3,
    range: Range3,
    vel: Vel,
    s: f32,
    src: &[&[f32]],
    hat: &[&[f32]],
    bounds: &[(&[f32], &[f32])],
    dst: Vec<&mut [f32]>,
) -> bool {
    let off = STAGGERS[S];
    let (sy, sz) = (d.sy(), d.sz());
    let layers = layers_mut(dst, sz);
    layers
        .into_par_iter()
        .enumerate()
        .map(|(pk, mut out)| {
            let base = pk * sz;
            let inside = range.has_z(pk);
            for (f, o) in out.iter_mut().enumerate() {
                copy_outside(o, &hat[f][base..base + sz], range, sy, inside);
            }
            if !inside {
                return true;
            }
            let mut ok = true;
            for pj in range.lo[1]..range.hi[1] + 1 {
                for pi in range.lo[0]..range.hi[0] + 1 {
                    let x = [pi as f32 + off[0], pj as f32 + off[1], pk as f32 + off[2]];
                    let c = base + pj * sy + pi;
                    let xf = vel.trace_from(d, x, vel.at_sample(d, off, c), -s);
                    for (f, o) in out.iter_mut().enumerate() {
                        let back = interp(hat[f], d, off, xf);
                        let (lo, hi) = (bounds[f].0[c], bounds[f].1[c]);
                        let x = hat[f][c] + 0.5 * (src[f][c] - back);
                        // Clamp by comparisons: never panics, a NaN stays NaN (and is reported).
                        let v = if x < lo {
                            lo
                        } else if x > hi {
                            hi
                        } else {
                            x
                        };
                        ok &= v.is_finite();
                        o[c - base] = v;
                    }
                }
            }
            ok
        })
        .reduce(|| true, |a, b| a && b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CENTRE;

    fn setup(d: Dims3, u0: f32) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
        (vec![u0; d.len()], d.zeros(), d.zeros())
    }

    fn bump(d: Dims3) -> Vec<f32> {
        let mut f = d.zeros();
        for pk in 0..d.nz + 2 {
            for pj in 0..d.ny + 2 {
                for pi in 0..d.nx + 2 {
                    let x = pi as f32 - 0.5 - 8.0;
                    f[d.pidx(pi, pj, pk)] = (-(x * x) / 8.0).exp();
                }
            }
        }
        f
    }

    #[test]
    fn integer_shift_is_exact_and_maccormack_is_sharper_than_plain_semi_lagrangian() {
        let d = Dims3::new(40, 3, 3);
        let (u, v, w) = setup(d, 1.0);
        let vel = Vel {
            u: &u,
            v: &v,
            w: &w,
            has_v: true,
        };
        let f = bump(d);
        let r = Range3::interior(d);
        // Shift by exactly 2 cells: exact for both.
        let mut g = d.zeros();
        assert!(semi_lagrangian(
            d,
            CENTRE,
            r,
            vel,
            2.0,
            &[&f],
            vec![&mut g],
            None
        ));
        let c = d.idx(9, 1, 1);
        assert!((g[c] - f[c - 2]).abs() < 1e-6);
        // 20 steps of 0.37 cells: compare peak heights.
        let mut sl = f.clone();
        let mut mc = f.clone();
        let mut hat = d.zeros();
        let mut out = d.zeros();
        let (mut lo, mut hi) = (d.zeros(), d.zeros());
        for _ in 0..20 {
            semi_lagrangian(d, CENTRE, r, vel, 0.37, &[&sl], vec![&mut out], None);
            std::mem::swap(&mut sl, &mut out);
            let b = Some(vec![(&mut lo[..], &mut hi[..])]);
            semi_lagrangian(d, CENTRE, r, vel, 0.37, &[&mc], vec![&mut hat], b);
            maccormack(
                d,
                CENTRE,
                r,
                vel,
                0.37,
                &[&mc],
                &[&hat],
                &[(&lo, &hi)],
                vec![&mut out],
            );
            std::mem::swap(&mut mc, &mut out);
        }
        let peak = |f: &[f32]| (0..d.nx).map(|i| f[d.idx(i, 1, 1)]).fold(0.0f32, f32::max);
        assert!(
            peak(&mc) > peak(&sl) + 0.05,
            "mc {} sl {}",
            peak(&mc),
            peak(&sl)
        );
        assert!(peak(&mc) <= 1.0 + 1e-6);
        assert!(mc.iter().all(|&x| x >= -1e-6), "no undershoot");
    }

    #[test]
    fn non_finite_input_is_reported() {
        let d = Dims3::new(6, 3, 3);
        let (u, v, w) = setup(d, 0.5);
        let vel = Vel {
            u: &u,
            v: &v,
            w: &w,
            has_v: true,
        };
        let mut f = bump(d);
        f[d.idx(2, 1, 1)] = f32::NAN;
        let mut g = d.zeros();
        assert!(!semi_lagrangian(
            d,
            CENTRE,
            Range3::interior(d),
            vel,
            0.5,
            &[&f],
            vec![&mut g],
            None
        ));
    }
}
