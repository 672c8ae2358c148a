//! Semi-Lagrangian advection (the paper's "tracing the speed backwards", after Stam 1999) and
//! its MacCormack correction (Selle, Fedkiw, Kim, Liu & Rossignac 2008).
//!
//! Each sample point is traced back along the velocity over the step (midpoint rule) and the
//! field is interpolated trilinearly there; unconditionally stable. MacCormack traces the
//! semi-Lagrangian result forward again, takes half the round-trip error off, and clamps the
//! result to the eight values the forward step interpolated from, so no new extrema appear.
//! Several fields at the same stagger share one trace.
//!
//! The kernels work a row of samples at a time: the velocity at the samples, the departure
//! points and their trilinear stencils are computed for the whole row over plain slices, and
//! the lanes whose stencils sit at the same offset from their own sample (in a smooth flow,
//! whole rows) are interpolated as one loop over contiguous corners. The compiler vectorises
//! those loops (no gathers); the arithmetic is the per-sample form's, operation for operation,
//! so the results are the same bits (tested against [`Vel::trace_from`] and
//! [`crate::grid::interp`]).

use crate::grid::{layers_mut, Range3, Vel, CENTRE, EULER_COURANT, U_FACE, V_FACE, W_FACE};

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
    let (pi0, m) = (range.lo[0], range.hi[0] + 1 - range.lo[0]);
    layers
        .into_par_iter()
        .enumerate()
        .map_init(RowWork::default, |wk, (pk, mut out)| {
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
            let (dsts, bnds) = out.split_at_mut(nf);
            for pj in range.lo[1]..range.hi[1] + 1 {
                let o = pj * sy + pi0;
                let c0 = base + o;
                wk.trace::<S>(d, vel, s, [pi0, pj, pk], m);
                wk.st.build(d, off, &wk.dep, [pi0, pj, pk], m);
                for f in 0..nf {
                    let dst = &mut dsts[f][o..o + m];
                    ok &= if with_bounds {
                        let (lo, hi) = bnds[2 * f..2 * f + 2].split_at_mut(1);
                        wk.st.apply_minmax(
                            src[f],
                            c0,
                            dst,
                            &mut lo[0][o..o + m],
                            &mut hi[0][o..o + m],
                        )
                    } else {
                        wk.st.apply(src[f], c0, dst)
                    };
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
    let (pi0, m) = (range.lo[0], range.hi[0] + 1 - range.lo[0]);
    layers
        .into_par_iter()
        .enumerate()
        .map_init(RowWork::default, |wk, (pk, mut out)| {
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
                let o = pj * sy + pi0;
                let c0 = base + o;
                wk.trace::<S>(d, vel, -s, [pi0, pj, pk], m);
                wk.st.build(d, off, &wk.dep, [pi0, pj, pk], m);
                for (f, out) in out.iter_mut().enumerate() {
                    let back = &mut wk.back[..m];
                    wk.st.apply(hat[f], c0, back);
                    ok &= correct(
                        &hat[f][c0..c0 + m],
                        &src[f][c0..c0 + m],
                        back,
                        &bounds[f].0[c0..c0 + m],
                        &bounds[f].1[c0..c0 + m],
                        &mut out[o..o + m],
                    );
                }
            }
            ok
        })
        .reduce(|| true, |a, b| a && b)
}

/// The MacCormack update of one row: hat + (src - back) / 2, clamped to [lo, hi] by
/// comparisons (never panics; a NaN stays NaN and is reported). True if all are finite.
#[inline(never)]
fn correct(
    hat: &[f32],
    src: &[f32],
    back: &[f32],
    lo: &[f32],
    hi: &[f32],
    out: &mut [f32],
) -> bool {
    let m = out.len();
    let (hat, src, back, lo, hi) = (&hat[..m], &src[..m], &back[..m], &lo[..m], &hi[..m]);
    let mut bad = 0u32;
    for l in 0..m {
        let x = hat[l] + 0.5 * (src[l] - back[l]);
        let v = if x < lo[l] {
            lo[l]
        } else if x > hi[l] {
            hi[l]
        } else {
            x
        };
        bad |= crate::grid::nonfinite_bits(v);
        out[l] = v;
    }
    crate::grid::all_finite(bad)
}

/// Work arrays of one row of samples (one per rayon worker).
#[derive(Default)]
struct RowWork {
    /// Velocity at the samples, m/s.
    v0: [Vec<f32>; 3],
    /// Midpoints of the traces that take the midpoint rule (cell units).
    mid: [Vec<f32>; 3],
    /// Velocity at the midpoints, m/s.
    v1: [Vec<f32>; 3],
    /// Departure points (cell units).
    dep: [Vec<f32>; 3],
    /// Trace of a field interpolated at the departure points.
    back: Vec<f32>,
    /// Stencils of the departure points.
    st: RowStencil,
    /// Stencils of the midpoints.
    mst: RowStencil,
}

impl RowWork {
    /// Departure points of the `m` samples of stagger `S` from padded `p0` along x: as
    /// [`Vel::trace_from`] lane by lane (the same arithmetic, so the same bits), with the
    /// velocity at the samples and at the midpoints taken a row at a time.
    fn trace<const S: usize>(&mut self, d: Dims3, vel: Vel, s: f32, p0: [usize; 3], m: usize) {
        let off = STAGGERS[S];
        let c0 = p0[2] * d.sz() + p0[1] * d.sy() + p0[0];
        // Every row of a pass has the same length: size the work arrays when it changes only.
        if self.back.len() != m {
            for v in self
                .v0
                .iter_mut()
                .chain(&mut self.mid)
                .chain(&mut self.v1)
                .chain(&mut self.dep)
                .chain(std::iter::once(&mut self.back))
            {
                v.resize(m, 0.0);
            }
        }
        velocity_at_samples::<S>(d, vel, c0, &mut self.v0, m);
        let [v0x, v0y, v0z] = &self.v0;
        let (v0x, v0y, v0z) = (&v0x[..m], &v0y[..m], &v0z[..m]);
        let big = |a: f32, b: f32| if a > b { a } else { b };
        let (y, z) = (p0[1] as f32 + off[1], p0[2] as f32 + off[2]);
        let [dx, dy, dz] = &mut self.dep;
        let (dx, dy, dz) = (&mut dx[..m], &mut dy[..m], &mut dz[..m]);
        let mut any_mid = false;
        for l in 0..m {
            let x = (p0[0] as i32 + l as i32) as f32 + off[0];
            dx[l] = x - s * v0x[l];
            dy[l] = y - s * v0y[l];
            dz[l] = z - s * v0z[l];
            let c = s.abs() * big(big(v0x[l].abs(), v0y[l].abs()), v0z[l].abs());
            any_mid |= c >= EULER_COURANT;
        }
        if !any_mid {
            return;
        }
        // Some lanes take the midpoint rule: the velocity at every lane's midpoint, then the
        // departure point again where the Courant number asks for it.
        {
            let [mx, my, mz] = &mut self.mid;
            let (mx, my, mz) = (&mut mx[..m], &mut my[..m], &mut mz[..m]);
            for l in 0..m {
                let x = (p0[0] as i32 + l as i32) as f32 + off[0];
                mx[l] = x - 0.5 * s * v0x[l];
                my[l] = y - 0.5 * s * v0y[l];
                mz[l] = z - 0.5 * s * v0z[l];
            }
        }
        let comps: [(&[f32], [f32; 3], bool); 3] = [
            (vel.u, U_FACE, true),
            (vel.v, V_FACE, vel.has_v),
            (vel.w, W_FACE, true),
        ];
        for (a, (f, foff, on)) in comps.into_iter().enumerate() {
            let out = &mut self.v1[a][..m];
            if on {
                self.mst.build(d, foff, &self.mid, p0, m);
                self.mst.apply(f, c0, out);
            } else {
                out.fill(0.0);
            }
        }
        let [v1x, v1y, v1z] = &self.v1;
        for l in 0..m {
            let c = s.abs() * big(big(v0x[l].abs(), v0y[l].abs()), v0z[l].abs());
            if c >= EULER_COURANT {
                let x = (p0[0] as i32 + l as i32) as f32 + off[0];
                dx[l] = x - s * v1x[l];
                dy[l] = y - s * v1y[l];
                dz[l] = z - s * v1z[l];
            }
        }
    }
}

/// [`Vel::at_sample`] for the `m` samples of stagger `S` from padded index `c0` on, a row at
/// a time over slices (the same sums in the same order, so the same bits).
fn velocity_at_samples<const S: usize>(
    d: Dims3,
    vel: Vel,
    c0: usize,
    out: &mut [Vec<f32>; 3],
    m: usize,
) {
    let (sy, sz) = (d.sy(), d.sz());
    let [ox, oy, oz] = out;
    let (ox, oy, oz) = (&mut ox[..m], &mut oy[..m], &mut oz[..m]);
    // The mean of the four faces around an edge, as `Vel::at_sample`'s `q`.
    let quad = |f: &[f32], a: usize, b: usize, o: &mut [f32]| {
        let (f0, f1) = (&f[c0 - a..c0 - a + m], &f[c0 - a + b..c0 - a + b + m]);
        mean4(f0, f1, &f[c0..c0 + m], &f[c0 + b..c0 + b + m], o);
    };
    let pair =
        |f: &[f32], b: usize, o: &mut [f32]| crate::grid::mean2(&f[c0..c0 + m], &f[c0 + b..], o);
    let own = |f: &[f32], o: &mut [f32]| o.copy_from_slice(&f[c0..c0 + m]);
    let hv = vel.has_v;
    match S {
        1 => {
            own(vel.u, ox);
            if hv {
                quad(vel.v, 1, sy, oy)
            } else {
                oy.fill(0.0)
            }
            quad(vel.w, 1, sz, oz);
        }
        2 => {
            quad(vel.u, sy, 1, ox);
            if hv {
                own(vel.v, oy)
            } else {
                oy.fill(0.0)
            }
            quad(vel.w, sy, sz, oz);
        }
        3 => {
            quad(vel.u, sz, 1, ox);
            if hv {
                quad(vel.v, sz, sy, oy)
            } else {
                oy.fill(0.0)
            }
            own(vel.w, oz);
        }
        _ => {
            pair(vel.u, 1, ox);
            if hv {
                pair(vel.v, sy, oy)
            } else {
                oy.fill(0.0)
            }
            pair(vel.w, sz, oz);
        }
    }
}

/// o = (a + b + c + d) / 4 over a line (in `Vel::at_sample`'s order of operations).
#[inline(never)]
fn mean4(a: &[f32], b: &[f32], c: &[f32], d: &[f32], o: &mut [f32]) {
    let n = o.len();
    let (a, b, c, d) = (&a[..n], &b[..n], &c[..n], &d[..n]);
    for l in 0..n {
        o[l] = 0.25 * (a[l] + b[l] + c[l] + d[l]);
    }
}

/// Trilinear stencils of a row of points: per lane the weights along each axis and the offset
/// of the stencil's lower corner from the lane's own sample, and the runs of lanes that share
/// that offset. A run's corners are contiguous in memory, so its interpolation is a loop over
/// slices that the compiler vectorises (no gathers); a smooth flow moves whole rows by the
/// same whole number of cells, so the runs are long.
#[derive(Default)]
struct RowStencil {
    t: [Vec<f32>; 3],
    rel: Vec<i32>,
    /// Lanes [a, b) whose lower corner is at their own sample + offset.
    runs: Vec<(usize, usize, isize)>,
    /// Strides of the grid: rows (y) and layers (z).
    sy: usize,
    sz: usize,
}

impl RowStencil {
    /// Resolve the points `pos` (cell units, lane l's own sample at padded `p0` + l along x)
    /// for a field at offset `off`, as [`crate::grid::interp`] does (clamped into the array;
    /// [`axis_row`]).
    fn build(&mut self, d: Dims3, off: [f32; 3], pos: &[Vec<f32>; 3], p0: [usize; 3], m: usize) {
        (self.sy, self.sz) = (d.sy(), d.sz());
        let (sy, sz) = (d.sy() as i32, d.sz() as i32);
        if self.rel.len() != m {
            for v in self.t.iter_mut() {
                v.resize(m, 0.0);
            }
            self.rel.resize(m, 0);
        }
        let [tx, ty, tz] = &mut self.t;
        let (tx, ty, tz, rel) = (&mut tx[..m], &mut ty[..m], &mut tz[..m], &mut self.rel[..m]);
        let (px, py, pz) = (&pos[0][..m], &pos[1][..m], &pos[2][..m]);
        let (pj, pk) = (p0[1] as i32, p0[2] as i32);
        let (nx, ny, nz) = (d.nx as f32, d.ny as f32, d.nz as f32);
        for l in 0..m {
            let (i0, wx) = axis_row(px[l], off[0], nx);
            let (j0, wy) = axis_row(py[l], off[1], ny);
            let (k0, wz) = axis_row(pz[l], off[2], nz);
            tx[l] = wx;
            ty[l] = wy;
            tz[l] = wz;
            let pi = p0[0] as i32 + l as i32;
            rel[l] = (i0 - pi) + (j0 - pj) * sy + (k0 - pk) * sz;
        }
        self.runs.clear();
        // Usually the whole row shares one offset: checked by a vectorisable reduction.
        let r0 = rel.first().copied().unwrap_or(0);
        if rel.iter().fold(0, |acc, &r| acc | (r ^ r0)) == 0 {
            self.runs.push((0, m, r0 as isize));
            return;
        }
        // Otherwise the runs, skipping 8 lanes at a time where they keep the current offset
        // (a lane-by-lane scan of every row cost more than interpolating it: in a grown plume
        // the near-zero velocities of either sign split most rows).
        let (mut a, mut cur) = (0, r0);
        let mut l = 1;
        while l < m {
            let end = (l + 8).min(m);
            if let Ok(c) = <&[i32; 8]>::try_from(&rel[l..end]) {
                if c.iter().fold(0, |acc, &r| acc | (r ^ cur)) == 0 {
                    l = end;
                    continue;
                }
            }
            for (q, &r) in rel.iter().enumerate().take(end).skip(l) {
                if r != cur {
                    self.runs.push((a, q, cur as isize));
                    (a, cur) = (q, r);
                }
            }
            l = end;
        }
        self.runs.push((a, m, cur as isize));
    }

    /// Interpolate `f` at the points into `out` (lane l's own sample at padded index c0 + l).
    /// True if every value is finite.
    fn apply(&self, f: &[f32], c0: usize, out: &mut [f32]) -> bool {
        let mut ok = true;
        for &(a, b, rel) in &self.runs {
            let c = (c0 + a).wrapping_add_signed(rel);
            let t = [&self.t[0][a..b], &self.t[1][a..b], &self.t[2][a..b]];
            ok &= interp_run(self.corners(f, c, b - a), t, &mut out[a..b]);
        }
        ok
    }

    /// As [`RowStencil::apply`], also writing the least and greatest of each value's eight
    /// corners into `lo` and `hi`.
    fn apply_minmax(
        &self,
        f: &[f32],
        c0: usize,
        out: &mut [f32],
        lo: &mut [f32],
        hi: &mut [f32],
    ) -> bool {
        let mut ok = true;
        for &(a, b, rel) in &self.runs {
            let c = (c0 + a).wrapping_add_signed(rel);
            let t = [&self.t[0][a..b], &self.t[1][a..b], &self.t[2][a..b]];
            let r = self.corners(f, c, b - a);
            ok &= interp_run_minmax(r, t, &mut out[a..b], &mut lo[a..b], &mut hi[a..b]);
        }
        ok
    }

    /// The four x-rows (m + 1 values each) of the stencils of a run of m lanes whose first
    /// lower corner is at `c`: (j, k), (j + 1, k), (j, k + 1), (j + 1, k + 1).
    #[inline(always)]
    fn corners<'a>(&self, f: &'a [f32], c: usize, m: usize) -> [&'a [f32]; 4] {
        let (sy, sz) = (self.sy, self.sz);
        [
            &f[c..c + m + 1],
            &f[c + sy..c + sy + m + 1],
            &f[c + sz..c + sz + m + 1],
            &f[c + sz + sy..c + sz + sy + m + 1],
        ]
    }
}

/// [`crate::grid::axis`] in float arithmetic only, so a row of it vectorises (a float's `as i32`, for its
/// saturation, does not): the position clamped into [0, n + 1], its lower corner min(floor, n)
/// and the weight, the same values as [`crate::grid::axis`] gives for every finite position. A NaN gives
/// corner n and a NaN weight (so an in-bounds stencil and a NaN result, which is reported).
/// Needs n < 2^22 (the grid has at most 4096 cells along an axis). The floor is one rounding
/// instruction a vector on x86-64-v3 (SSE4.1's roundps; a baseline x86-64 build calls floorf
/// per lane instead: the same values, slower); the corner's integer comes from the bits of
/// corner + 2^23.
#[inline(always)]
fn axis_row(x: f32, off: f32, n: f32) -> (i32, f32) {
    /// 2^23: a whole number k below 2^22 added to it gives a float whose bits are its own plus k.
    const M: f32 = 8_388_608.0;
    let hi = n + 1.0;
    let q = x - off;
    let q = if q < 0.0 {
        0.0
    } else if q > hi {
        hi
    } else {
        q
    };
    let fl = q.floor();
    let i0 = if fl < n { fl } else { n };
    // The bits of 2^23 + k are those of 2^23 plus k for a whole k below 2^23.
    let k = (i0 + M).to_bits() as i32 - M.to_bits() as i32;
    (k, q - i0)
}

#[inline(always)]
fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + t * (b - a)
}

/// Trilinear interpolation of a run: lane l from corners r[q][l], r[q][l + 1] with weights
/// t[.][l], in [`crate::grid::interp`]'s order of operations (so the same bits). True if
/// every value is finite.
#[inline(always)]
fn interp_run(r: [&[f32]; 4], t: [&[f32]; 3], out: &mut [f32]) -> bool {
    let m = out.len();
    let (tx, ty, tz) = (&t[0][..m], &t[1][..m], &t[2][..m]);
    let (a0, a1) = (&r[0][..m], &r[0][1..m + 1]);
    let (b0, b1) = (&r[1][..m], &r[1][1..m + 1]);
    let (c0, c1) = (&r[2][..m], &r[2][1..m + 1]);
    let (d0, d1) = (&r[3][..m], &r[3][1..m + 1]);
    let mut bad = 0u32;
    for l in 0..m {
        let v = lerp(
            lerp(lerp(a0[l], a1[l], tx[l]), lerp(b0[l], b1[l], tx[l]), ty[l]),
            lerp(lerp(c0[l], c1[l], tx[l]), lerp(d0[l], d1[l], tx[l]), ty[l]),
            tz[l],
        );
        bad |= crate::grid::nonfinite_bits(v);
        out[l] = v;
    }
    crate::grid::all_finite(bad)
}

/// As [`interp_run`], also the least and greatest of the eight corners (plain comparisons, as
/// [`crate::grid::interp_minmax`]).
#[inline(always)]
fn interp_run_minmax(
    r: [&[f32]; 4],
    t: [&[f32]; 3],
    out: &mut [f32],
    lo: &mut [f32],
    hi: &mut [f32],
) -> bool {
    let m = out.len();
    let (tx, ty, tz) = (&t[0][..m], &t[1][..m], &t[2][..m]);
    let (lo, hi) = (&mut lo[..m], &mut hi[..m]);
    let (a0, a1) = (&r[0][..m], &r[0][1..m + 1]);
    let (b0, b1) = (&r[1][..m], &r[1][1..m + 1]);
    let (c0, c1) = (&r[2][..m], &r[2][1..m + 1]);
    let (d0, d1) = (&r[3][..m], &r[3][1..m + 1]);
    let mut bad = 0u32;
    for l in 0..m {
        let v = [a0[l], a1[l], b0[l], b1[l], c0[l], c1[l], d0[l], d1[l]];
        let val = lerp(
            lerp(lerp(v[0], v[1], tx[l]), lerp(v[2], v[3], tx[l]), ty[l]),
            lerp(lerp(v[4], v[5], tx[l]), lerp(v[6], v[7], tx[l]), ty[l]),
            tz[l],
        );
        let mut mn = v[0];
        let mut mx = v[0];
        for &x in &v[1..] {
            if x < mn {
                mn = x;
            }
            if x > mx {
                mx = x;
            }
        }
        bad |= crate::grid::nonfinite_bits(val);
        out[l] = val;
        lo[l] = mn;
        hi[l] = mx;
    }
    crate::grid::all_finite(bad)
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

    /// The per-sample form the row kernels replace: trace each sample with
    /// [`Vel::trace_from`], interpolate with [`crate::grid::interp`] (and its min-max).
    fn reference(
        d: Dims3,
        off: [f32; 3],
        range: Range3,
        vel: Vel,
        s: f32,
        src: &[f32],
    ) -> (Vec<f32>, Vec<f32>) {
        use crate::grid::{interp, interp_minmax};
        let (mut hat, mut lo, mut hi) = (src.to_vec(), src.to_vec(), src.to_vec());
        let mut out = src.to_vec();
        let each = |f: &mut dyn FnMut([f32; 3], usize)| {
            for pk in range.lo[2]..=range.hi[2] {
                for pj in range.lo[1]..=range.hi[1] {
                    for pi in range.lo[0]..=range.hi[0] {
                        let x = [pi as f32 + off[0], pj as f32 + off[1], pk as f32 + off[2]];
                        f(x, d.pidx(pi, pj, pk));
                    }
                }
            }
        };
        let mut sl = |x: [f32; 3], c: usize| {
            let xd = vel.trace_from(d, x, vel.at_sample(d, off, c), s);
            let (v, l, h) = interp_minmax(src, d, off, xd);
            (hat[c], lo[c], hi[c]) = (v, l, h);
            assert_eq!(v.to_bits(), interp(src, d, off, xd).to_bits());
        };
        each(&mut sl);
        let mut mc = |x: [f32; 3], c: usize| {
            let xf = vel.trace_from(d, x, vel.at_sample(d, off, c), -s);
            let back = interp(&hat, d, off, xf);
            let v = (hat[c] + 0.5 * (src[c] - back)).clamp(lo[c], hi[c]);
            out[c] = v;
        };
        each(&mut mc);
        (hat, out)
    }

    #[test]
    fn row_kernels_give_the_same_bits_as_per_sample_tracing_and_interpolation() {
        let d = Dims3::new(23, 9, 7);
        let field = |seed: f32, amp: f32| -> Vec<f32> {
            (0..d.len())
                .map(|i| {
                    let x = i as f32;
                    amp * ((x * 0.0137 + seed).sin() + 0.3 * (x * 0.71 + 2.0 * seed).cos())
                })
                .collect()
        };
        // A smooth wind plus noise: long runs and short ones, Courant numbers from 0 to ~3
        // (both the Euler and the midpoint trace), points clamped at the edges.
        for (amp, s) in [(1.0, 0.3), (2.5, 1.0), (0.2, 0.9)] {
            let u: Vec<f32> = field(0.1, amp).iter().map(|x| x + 1.2).collect();
            let (v, w) = (field(1.3, amp), field(2.7, 0.5 * amp));
            let vel = Vel {
                u: &u,
                v: &v,
                w: &w,
                has_v: true,
            };
            let f = field(0.5, 10.0);
            for (off, range) in [
                (CENTRE, Range3::interior(d)),
                (
                    U_FACE,
                    Range3 {
                        lo: [2, 1, 1],
                        hi: [d.nx, d.ny, d.nz],
                    },
                ),
                (
                    V_FACE,
                    Range3 {
                        lo: [1, 2, 1],
                        hi: [d.nx, d.ny, d.nz],
                    },
                ),
                (
                    W_FACE,
                    Range3 {
                        lo: [1, 1, 2],
                        hi: [d.nx, d.ny, d.nz + 1],
                    },
                ),
            ] {
                let (want_hat, want) = reference(d, off, range, vel, s, &f);
                let mut hat = d.zeros();
                let (mut lo, mut hi, mut out) = (d.zeros(), d.zeros(), d.zeros());
                let b = Some(vec![(&mut lo[..], &mut hi[..])]);
                assert!(semi_lagrangian(
                    d,
                    off,
                    range,
                    vel,
                    s,
                    &[&f],
                    vec![&mut hat],
                    b
                ));
                assert!(maccormack(
                    d,
                    off,
                    range,
                    vel,
                    s,
                    &[&f],
                    &[&hat],
                    &[(&lo, &hi)],
                    vec![&mut out]
                ));
                for c in 0..d.len() {
                    assert_eq!(
                        hat[c].to_bits(),
                        want_hat[c].to_bits(),
                        "{off:?} s {s} at {c}"
                    );
                    assert_eq!(out[c].to_bits(), want[c].to_bits(), "{off:?} s {s} at {c}");
                }
            }
        }
    }

    #[test]
    fn float_only_corner_and_weight_equal_the_grid_helpers() {
        let n = 37usize;
        let mut x = -3.0f32;
        while x < 42.0 {
            for off in [-1.0, -0.5] {
                let (i0, t) = crate::grid::axis(x, off, n);
                let (k, w) = axis_row(x, off, n as f32);
                assert_eq!(
                    (i0 as i32, t.to_bits()),
                    (k, w.to_bits()),
                    "x {x} off {off}"
                );
            }
            x += 0.0137;
        }
        for x in [0.5, 1.0, 37.5, 38.0, 38.5, 1e30, -1e30] {
            let (i0, t) = crate::grid::axis(x, -0.5, n);
            assert_eq!((i0 as i32, t), axis_row(x, -0.5, n as f32), "x {x}");
        }
        let (k, w) = axis_row(f32::NAN, -0.5, n as f32);
        assert!(k == n as i32 && w.is_nan());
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
