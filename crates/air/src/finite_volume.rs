//! Conservative (flux-form) advection of temperature and gases.
//!
//! The paper advects every field semi-Lagrangianly. Semi-Lagrangian transport is not
//! conservative: next to the ground under a strong updraft the back-trace of the fire's cell
//! lands in the cell itself, so the cell keeps its gas while sending it up, and the domain's
//! carbon grows by nearly what the fire burns (measured: +97 % in 60 s on 20 m cells). Gas
//! amounts and heat are conserved quantities, so they are moved here in flux form: each face
//! carries u phi_face dt / a of the amount per cell, the same amount leaving one cell and
//! entering the next, and the domain total changes only through the boundary faces (whose
//! fluxes are returned). phi_face is the upwind value with a van Leer-limited Lax-Wendroff
//! correction (Sweby 1984): second order where the field is smooth, no new extrema where it
//! is not. The step is split into substeps whose summed Courant number stays below
//! [`COURANT_MAX`], so it stays stable at any time step.

use crate::grid::{layers_mut, Vel};
use airattack_core::Dims3;
use rayon::prelude::*;

/// Largest summed Courant number (max over axes of |u| dt / a, summed) of one substep.
pub const COURANT_MAX: f64 = 0.8;

/// Flux u phi_face through a face with velocity `u` (positive toward the upper cell) and
/// Courant number magnitude `c`, from the values two below (`m2`, if `m2_ok`), one below (`m1`),
/// one above (`p0`) and two above (`p1`, if `p1_ok`): the upwind value plus the van
/// Leer-limited Lax-Wendroff correction, u (phi_up + (1 - c) / 2 lim).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // reason: a scalar stencil; the arguments are the stencil.
pub fn face_flux(
    u: f32,
    c: f32,
    f: &[f32],
    m2: usize,
    m1: usize,
    p0: usize,
    p1: usize,
    m2_ok: bool,
    p1_ok: bool,
) -> f32 {
    // An edge passes the upwind cell itself as the missing far value, which zeroes the
    // limiter.
    let m2v = if m2_ok { f[m2] } else { f[m1] };
    let p1v = if p1_ok { f[p1] } else { f[p0] };
    limited_flux(u, 0.5 * (1.0 - c), m2v, f[m1], f[p0], p1v)
}

/// The flux of [`face_flux`] from the face's velocity `u`, its correction weight
/// `h` = (1 - c) / 2 and the four stencil values. Branch-free, so lines of faces vectorise.
#[inline(always)]
pub(crate) fn limited_flux(u: f32, h: f32, m2: f32, m1: f32, p0: f32, p1: f32) -> f32 {
    let pos = u >= 0.0;
    let up = if pos { m1 } else { p0 };
    let far = if pos { m2 } else { p1 };
    let dn = if pos { p0 } else { m1 };
    // van Leer: 2 a b / (a + b) where a b > 0, else 0 (as 0 / 1: a division every lane takes,
    // which the compiler keeps in the vector loop instead of branching lane by lane).
    let (a, b) = (up - far, dn - up);
    let p = a * b;
    let on = p > 0.0;
    let lim = if on { 2.0 * p } else { 0.0 } / if on { a + b } else { 1.0 };
    u * (up + h * lim)
}

/// Substeps needed for a step of `s` = dt / a with the largest face speeds `vmax`, each of
/// summed Courant number at most [`COURANT_MAX`].
pub fn substeps(s: f64, vmax: [f64; 3]) -> usize {
    substeps_at(s, vmax, COURANT_MAX)
}

/// Substeps needed for a step of `s` = dt / a with the largest face speeds `vmax`, each of
/// summed Courant number at most `courant_max` (in (0, 1]).
pub fn substeps_at(s: f64, vmax: [f64; 3], courant_max: f64) -> usize {
    let c = s * (vmax[0] + vmax[1] + vmax[2]);
    ((c / courant_max).ceil() as usize).clamp(1, 10_000)
}

/// Layers per rayon task of [`substep`] for `nl` padded layers: one task per thread (at least
/// 4 layers). A task reads its layers' z-stencils two layers beyond each end, so longer chunks
/// read less twice: on the benchmark's state one task per thread took 0.059 s a substep where
/// two took 0.065 and four 0.070 (2 threads; medians of 6, alternated in one process). Which
/// faces a task computes afresh and which it carries do not change any value, and the boundary
/// sums are kept per layer, so the state does not depend on the chunk length.
fn chunk_layers(nl: usize) -> usize {
    nl.div_ceil(rayon::current_num_threads().max(1)).max(4)
}

/// Velocity terms of a line of faces for one velocity factor: the face velocity u k and the
/// correction weight (1 - c) / 2 of its Courant number c.
#[derive(Default)]
struct FaceLine {
    u: Vec<f32>,
    h: Vec<f32>,
}

impl FaceLine {
    /// The terms of the faces with velocities `vel` moving a field at `k` times the velocity,
    /// `s` = dt_sub / a.
    fn set(&mut self, vel: &[f32], k: f32, s: f32) {
        let n = vel.len();
        self.u.resize(n, 0.0);
        self.h.resize(n, 0.0);
        let (u, h) = (&mut self.u[..n], &mut self.h[..n]);
        for q in 0..n {
            let uk = vel[q] * k;
            let c = (uk * s).abs();
            u[q] = uk;
            h[q] = 0.5 * (1.0 - c);
        }
    }

    /// Fluxes of the line's faces from `first` on into `out` (one per face) from the stencil
    /// values below (`st[0]`, `st[1]`) and above (`st[2]`, `st[3]`) each face.
    #[inline(always)]
    fn fluxes(&self, first: usize, st: [&[f32]; 4], out: &mut [f32]) {
        let r = first..first + out.len();
        flux_line(&self.u[r.clone()], &self.h[r], st, out);
    }
}

/// [`limited_flux`] over a line of faces. Its own function, so the compiler vectorises it
/// whatever the caller (inlined into the substep's closure it does not, fully).
#[inline(never)]
fn flux_line(u: &[f32], h: &[f32], st: [&[f32]; 4], out: &mut [f32]) {
    let n = out.len();
    let (u, h) = (&u[..n], &h[..n]);
    let [m2, m1, p0, p1] = st.map(|v| &v[..n]);
    for q in 0..n {
        out[q] = limited_flux(u[q], h[q], m2[q], m1[q], p0[q], p1[q]);
    }
}

/// The north and top fluxes of a row and the row's update in one pass (fewer loads than
/// separate flux lines and an update pass): from the x-face fluxes `fx` (nx + 1), the north
/// faces' stencil `yn` (rows pj - 1, pj, pj + 1 and the far one; `yn[1]` is the row itself) and
/// velocity terms `vn` (u k, (1 - c) / 2), the top faces' `zt` and `vt` likewise, the row's
/// `south` and `bottom` fluxes are read and replaced by its north and top ones (the next row's
/// south, the next layer's bottom), and x - s (net outward flux) is written into `out`. `Y`
/// false (the 2-D case): no y-faces, `yn[1]` still the row. The same expressions, face for
/// face, as [`limited_flux`] and x - s (east - west + north - south + top - bottom). True if
/// every value written into `out` is finite.
#[inline(never)]
#[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices; the arguments are the stencil.
fn fluxes_and_update<const Y: bool>(
    fx: &[f32],
    yn: [&[f32]; 4],
    vn: [&[f32]; 2],
    zt: [&[f32]; 4],
    vt: [&[f32]; 2],
    s: f32,
    south: &mut [f32],
    bottom: &mut [f32],
    out: &mut [f32],
) -> bool {
    let n = out.len();
    let (fw, fe) = (&fx[..n], &fx[1..n + 1]);
    let [ym2, x, yp0, yp1] = yn.map(|v| &v[..n]);
    let [un, hn] = vn.map(|v| &v[..n]);
    let [zm2, zm1, zp0, zp1] = zt.map(|v| &v[..n]);
    let [ut, ht] = vt.map(|v| &v[..n]);
    let (south, bottom) = (&mut south[..n], &mut bottom[..n]);
    let mut bad = 0u32;
    for q in 0..n {
        let fnn = if Y {
            limited_flux(un[q], hn[q], ym2[q], x[q], yp0[q], yp1[q])
        } else {
            0.0
        };
        let ft = limited_flux(ut[q], ht[q], zm2[q], zm1[q], zp0[q], zp1[q]);
        let v = x[q] - s * (fe[q] - fw[q] + fnn - south[q] + ft - bottom[q]);
        bad |= crate::grid::nonfinite_bits(v);
        out[q] = v;
        if Y {
            south[q] = fnn;
        }
        bottom[q] = ft;
    }
    crate::grid::all_finite(bad)
}

/// True when every value of `row` is +0 (all bits zero).
#[inline(never)]
fn all_zero(row: &[f32]) -> bool {
    row.iter().fold(0u32, |acc, v| acc | v.to_bits()) == 0
}

/// True when the rows a row's fluxes read are all +0 (`zero[pk * (ny + 2) + pj]` from
/// [`all_zero`], set for layers `zlo..=zhi`): the row and the rows one south, one and two north
/// in its layer, and the rows one and two below and above in its column (clamped to the padded
/// grid).
fn quiet(zero: &[bool], pj: usize, pk: usize, ny: usize, zlo: usize, zhi: usize) -> bool {
    let at = |k: usize, j: usize| zero[k * (ny + 2) + j];
    let rows = at(pk, pj - 1) && at(pk, pj) && at(pk, pj + 1) && at(pk, (pj + 2).min(ny + 1));
    rows && (pk.saturating_sub(2).max(zlo)..=(pk + 2).min(zhi)).all(|k| at(k, pj))
}

/// The flux of every face of a line whose stencil is all +0: u (0 + h 0) = u 0, sign of zero
/// included, as [`limited_flux`] gives for h > 0.
#[inline(never)]
fn zero_flux(u: &[f32], out: &mut [f32]) {
    let n = out.len();
    for (o, &u) in out.iter_mut().zip(&u[..n]) {
        *o = u * 0.0;
    }
}

/// The face lines of one row (x-faces, north faces, top and bottom faces) for one factor.
#[derive(Default)]
struct RowFaces {
    x: FaceLine,
    south: FaceLine,
    north: FaceLine,
    top: FaceLine,
    bottom: FaceLine,
}

/// One substep of `s` = dt_sub / a for several cell-centred fields, each moved at `factor[f]`
/// times the velocity: `dst = src - s * (net outward flux)`. Values outside the interior are
/// copied. Returns, per field, the net amount that entered through the domain's boundary
/// faces, and whether every value written is finite.
///
/// A rayon task takes a chunk of layers (nz + 2 over the thread count, at least 4) and walks
/// it row by row, layer by layer within the row, field by field within the layer: the velocity
/// terms of a row's faces are computed once
/// per distinct factor, each face's flux once per field (a row's north fluxes are the next
/// row's south ones, a layer's top fluxes the next layer's bottom ones), and every inner loop
/// is a straight line over slices that vectorises. The update is the same expression, face for
/// face, as the per-cell form [`face_flux`], so results do not depend on the thread count.
/// A field's row whose stencil reads only +0 (a gas the fire has not reached: in the grown
/// benchmark plume CO and CH4 everywhere, water vapour and smoke in 60 % of the rows) is not
/// computed: its fluxes are u 0 and it stays +0, which the kernels would give bit for bit
/// (a substep on the benchmark's t = 50 s state: 0.071 -> 0.062 s).
pub fn substep(
    d: Dims3,
    vel: Vel,
    s: f32,
    factor: &[f32],
    src: &[&[f32]],
    dst: Vec<&mut [f32]>,
) -> (Vec<f64>, bool) {
    let (sy, sz) = (d.sy(), d.sz());
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let nf = src.len();
    // The distinct factors (temperature and the gases share 1, smoke its own).
    let mut kinds: Vec<f32> = Vec::new();
    let group: Vec<usize> = factor
        .iter()
        .map(|&k| match kinds.iter().position(|&q| q == k) {
            Some(g) => g,
            None => {
                kinds.push(k);
                kinds.len() - 1
            }
        })
        .collect();
    let mut layers = layers_mut(dst, sz);
    let mut chunks: Vec<(usize, Vec<Vec<&mut [f32]>>)> = Vec::new();
    let chunk = chunk_layers(nz + 2);
    let mut k0 = 0;
    while !layers.is_empty() {
        let rest = layers.split_off(chunk.min(layers.len()));
        chunks.push((k0, std::mem::replace(&mut layers, rest)));
        k0 += chunk;
    }
    // Layers of the z-stencils, clamped into the array (an edge takes the upwind cell).
    let lay = |q: isize| -> usize { (q.clamp(0, (nz + 1) as isize)) as usize * sz };
    let parts: Vec<(Vec<f64>, bool)> = chunks
        .into_par_iter()
        .map(|(k0, mut out)| {
            let nl = out.len();
            // Per layer of the chunk and field: boundary inflow, and the carried south fluxes.
            let mut bnd = vec![0.0f64; nl * nf];
            let mut south = vec![vec![0.0f32; nx]; nl * nf];
            let mut bottom = vec![vec![0.0f32; nx]; nf];
            let mut faces: Vec<RowFaces> = (0..kinds.len()).map(|_| RowFaces::default()).collect();
            let mut fx = vec![0.0f32; nx + 1];
            let mut ok = true;
            for (l, o) in out.iter_mut().enumerate() {
                let (pk, base) = (k0 + l, (k0 + l) * sz);
                for (f, o) in o.iter_mut().enumerate() {
                    if pk < 1 || pk > nz {
                        o.copy_from_slice(&src[f][base..base + sz]);
                    } else {
                        // Ghost rows and columns of the layer are copied.
                        let x = src[f];
                        o[..sy].copy_from_slice(&x[base..base + sy]);
                        o[(ny + 1) * sy..].copy_from_slice(&x[base + (ny + 1) * sy..base + sz]);
                        for pj in 1..=ny {
                            o[pj * sy] = x[base + pj * sy];
                            o[pj * sy + nx + 1] = x[base + pj * sy + nx + 1];
                        }
                    }
                }
            }
            let first = k0.max(1);
            let last = (k0 + nl - 1).min(nz);
            if first > last {
                return (vec![0.0; nf], true);
            }
            // Which padded rows of each field are all +0 (`zero[f * rows_f + pk * (ny + 2) +
            // pj]`), for the layers the chunk's stencils reach, found a row ahead of the walk
            // (each row is about to be read anyway).
            let (zlo, zhi) = (first.saturating_sub(2), (last + 2).min(nz + 1));
            let rows_f = (nz + 2) * (ny + 2);
            let mut zero = vec![false; nf * rows_f];
            let mark = |zero: &mut [bool], pj: usize| {
                for (f, z) in zero.chunks_mut(rows_f).enumerate() {
                    for pk in zlo..=zhi {
                        let c = pk * sz + pj * sy;
                        z[pk * (ny + 2) + pj] = all_zero(&src[f][c..c + sy]);
                    }
                }
            };
            for pj in 0..=2.min(ny + 1) {
                mark(&mut zero, pj);
            }
            for pj in 1..=ny {
                if pj + 2 <= ny + 1 {
                    mark(&mut zero, pj + 2);
                }
                for pk in first..=last {
                    let l = pk - k0;
                    let row = pk * sz + pj * sy;
                    let r0 = pj * sy;
                    let pki = pk as isize;
                    let zb = [
                        lay(if pk >= 2 { pki - 2 } else { pki - 1 }),
                        lay(pki - 1),
                        lay(pki),
                        lay(pki + 1),
                    ];
                    let zt = [
                        lay(pki - 1),
                        lay(pki),
                        lay(pki + 1),
                        lay(if pk < nz { pki + 2 } else { pki + 1 }),
                    ];
                    for (fc, &k) in faces.iter_mut().zip(&kinds) {
                        fc.x.set(&vel.u[row + 1..row + nx + 2], k, s);
                        if vel.has_v {
                            if pj == 1 {
                                fc.south.set(&vel.v[row + 1..row + 1 + nx], k, s);
                            }
                            fc.north.set(&vel.v[row + sy + 1..row + sy + 1 + nx], k, s);
                        }
                        fc.top.set(&vel.w[row + sz + 1..row + sz + 1 + nx], k, s);
                        if pk == first {
                            fc.bottom.set(&vel.w[row + 1..row + 1 + nx], k, s);
                        }
                    }
                    for f in 0..nf {
                        let (x, fc) = (src[f], &mut faces[group[f]]);
                        let a = row + 1;
                        if quiet(&zero[f * rows_f..(f + 1) * rows_f], pj, pk, ny, zlo, zhi) {
                            // Every value the row's fluxes read is +0: each flux is u 0 (the
                            // limiter 0 / 1, the upwind value 0), the update leaves +0, and
                            // the boundary sums gain only zeros. The carried north and top
                            // fluxes are set as the full kernel sets them.
                            let r = 0..nx;
                            let (sf, bf) = (&mut south[l * nf + f], &mut bottom[f]);
                            if vel.has_v {
                                zero_flux(&fc.north.u[r.clone()], sf);
                            }
                            zero_flux(&fc.top.u[r], bf);
                            out[l][f][r0 + 1..r0 + 1 + nx].fill(0.0);
                            continue;
                        }
                        // x-faces p = 1..=nx+1 at fx[p - 1]; at the domain's sides the
                        // missing far value is the upwind cell itself.
                        fx[0] = {
                            let c = row + 1;
                            limited_flux(fc.x.u[0], fc.x.h[0], x[c - 1], x[c - 1], x[c], x[c + 1])
                        };
                        fx[nx] = {
                            let c = row + nx + 1;
                            let q = nx;
                            limited_flux(fc.x.u[q], fc.x.h[q], x[c - 2], x[c - 1], x[c], x[c])
                        };
                        if nx >= 2 {
                            let b = a + 1;
                            let st = [&x[b - 2..], &x[b - 1..], &x[b..], &x[b + 1..]];
                            fc.x.fluxes(1, st, &mut fx[1..nx]);
                        }
                        // y-faces: south (the previous row's north, or the domain's edge).
                        let sf = &mut south[l * nf + f];
                        if vel.has_v && pj == 1 {
                            let st = [&x[a - sy..], &x[a - sy..], &x[a..], &x[a + sy..]];
                            fc.south.fluxes(0, st, sf);
                        }
                        // z-faces: bottom (the layer below's top, or afresh).
                        let bf = &mut bottom[f];
                        let at = |z: [usize; 4]| z.map(|zl| &x[zl + r0 + 1..]);
                        if pk == first {
                            fc.bottom.fluxes(0, at(zb), bf);
                        }
                        // Boundary fluxes in (west in, east out; south; ground), then the north
                        // and top fluxes with the row's update (they replace the south and bottom
                        // ones: the next row's south, the next layer's bottom), then those out
                        // (north; top).
                        let sum = |v: &[f32]| v.iter().map(|&v| v as f64).sum::<f64>();
                        let south_in = (vel.has_v && pj == 1).then(|| sum(sf));
                        let bottom_in = (pk == 1).then(|| sum(bf));
                        let an = a + sy;
                        let far = if pj < ny { an + sy } else { an };
                        let yn = if vel.has_v {
                            [&x[a - sy..], &x[a..], &x[an..], &x[far..]]
                        } else {
                            [&x[a..], &x[a..], &x[a..], &x[a..]]
                        };
                        let r = 0..nx;
                        let vt = [&fc.top.u[r.clone()], &fc.top.h[r.clone()]];
                        // In the 2-D case the north terms are not set (and not read).
                        let vn = if vel.has_v {
                            [&fc.north.u[r.clone()], &fc.north.h[r]]
                        } else {
                            vt
                        };
                        let orow = &mut out[l][f][r0 + 1..r0 + 1 + nx];
                        ok &= if vel.has_v {
                            fluxes_and_update::<true>(&fx, yn, vn, at(zt), vt, s, sf, bf, orow)
                        } else {
                            fluxes_and_update::<false>(&fx, yn, vn, at(zt), vt, s, sf, bf, orow)
                        };
                        let b = &mut bnd[l * nf + f];
                        *b += fx[0] as f64 - fx[nx] as f64;
                        if vel.has_v {
                            if let Some(v) = south_in {
                                *b += v;
                            }
                            if pj == ny {
                                *b -= sum(sf);
                            }
                        }
                        if let Some(v) = bottom_in {
                            *b += v;
                        }
                        if pk == nz {
                            *b -= sum(bf);
                        }
                    }
                }
            }
            // Per field, the layers' sums in layer order.
            let mut inflow = vec![0.0f64; nf];
            for l in 0..nl {
                for f in 0..nf {
                    inflow[f] += bnd[l * nf + f];
                }
            }
            (inflow, ok)
        })
        .collect();
    let mut inflow = vec![0.0f64; nf];
    let mut ok = true;
    for (p, o) in parts {
        for (a, b) in inflow.iter_mut().zip(p) {
            *a += b;
        }
        ok &= o;
    }
    for v in &mut inflow {
        *v *= s as f64;
    }
    (inflow, ok)
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // reason: pi indexes the padded fields as well as `north`.
/// One substep of `s` = dt_sub / a for several cell-centred fields, each moved at `factor[f]`
/// times the velocity: `dst = src - s * (net outward flux)`. Values outside the interior are
/// copied. Returns, per field, the net amount that entered through the domain's boundary
/// faces, and whether every value written is finite.
pub(crate) fn substep_reference(
    d: Dims3,
    vel: Vel,
    s: f32,
    factor: &[f32],
    src: &[&[f32]],
    dst: Vec<&mut [f32]>,
) -> (Vec<f64>, bool) {
    let (sy, sz) = (d.sy(), d.sz());
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let nf = src.len();
    let layers = layers_mut(dst, sz);
    let parts: Vec<(Vec<f64>, bool)> = layers
        .into_par_iter()
        .enumerate()
        .map(|(pk, mut out)| {
            let base = pk * sz;
            for (f, o) in out.iter_mut().enumerate() {
                o.copy_from_slice(&src[f][base..base + sz]);
            }
            let mut inflow = vec![0.0f64; nf];
            if pk < 1 || pk > nz {
                return (inflow, true);
            }
            let mut ok = true;
            let mut north = vec![0.0f32; nx + 2];
            for (f, o) in out.iter_mut().enumerate() {
                let (x, k) = (src[f], factor[f]);
                let mut bnd = 0.0f64;
                for pj in 1..=ny {
                    let row = base + pj * sy;
                    let fx = |p: usize| {
                        let c = row + p;
                        let u = vel.u[c] * k;
                        face_flux(
                            u,
                            (u * s).abs(),
                            x,
                            c.wrapping_sub(2),
                            c - 1,
                            c,
                            c + 1,
                            p >= 2,
                            p < nx + 1,
                        )
                    };
                    let fy = |pi: usize, q: usize| {
                        if !vel.has_v {
                            return 0.0;
                        }
                        let c = base + q * sy + pi;
                        let v = vel.v[c] * k;
                        face_flux(
                            v,
                            (v * s).abs(),
                            x,
                            c.wrapping_sub(2 * sy),
                            c - sy,
                            c,
                            c + sy,
                            q >= 2,
                            q < ny + 1,
                        )
                    };
                    let fz = |c: usize, q: usize| {
                        let w = vel.w[c] * k;
                        face_flux(
                            w,
                            (w * s).abs(),
                            x,
                            c.wrapping_sub(2 * sz),
                            c - sz,
                            c,
                            c + sz,
                            q >= 2,
                            q < nz + 1,
                        )
                    };
                    let mut west = fx(1);
                    bnd += west as f64;
                    for pi in 1..=nx {
                        let c = row + pi;
                        let east = fx(pi + 1);
                        let south = if pj == 1 { fy(pi, 1) } else { north[pi] };
                        let n = fy(pi, pj + 1);
                        north[pi] = n;
                        let bottom = fz(c, pk);
                        let top = fz(c + sz, pk + 1);
                        let v = x[c] - s * (east - west + n - south + top - bottom);
                        ok &= v.is_finite();
                        o[c - base] = v;
                        if pj == 1 {
                            bnd += south as f64;
                        }
                        if pj == ny {
                            bnd -= n as f64;
                        }
                        if pk == 1 {
                            bnd += bottom as f64;
                        }
                        if pk == nz {
                            bnd -= top as f64;
                        }
                        west = east;
                    }
                    bnd -= west as f64;
                }
                inflow[f] = bnd * s as f64;
            }
            (inflow, ok)
        })
        .collect();
    let mut inflow = vec![0.0f64; nf];
    let mut ok = true;
    for (p, o) in parts {
        for (a, b) in inflow.iter_mut().zip(p) {
            *a += b;
        }
        ok &= o;
    }
    (inflow, ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blob(d: Dims3) -> Vec<f32> {
        let mut f = d.zeros();
        for pk in 1..=d.nz {
            for pj in 1..=d.ny {
                for pi in 1..=d.nx {
                    let r2 = (pi as f32 - 8.0).powi(2)
                        + (pj as f32 - 6.0).powi(2)
                        + (pk as f32 - 5.0).powi(2);
                    f[d.pidx(pi, pj, pk)] = 100.0 * (-r2 / 4.0).exp();
                }
            }
        }
        f
    }

    #[test]
    fn interior_transport_conserves_the_total_exactly_and_stays_non_negative() {
        let d = Dims3::new(20, 12, 10);
        // A divergence-free rotating flow in x-z: u = dpsi/dz, w = -dpsi/dx on faces.
        let psi = |x: f32, z: f32| {
            0.5 * ((x - 10.0).powi(2) + (z - 5.0).powi(2))
                * (-((x - 10.0).powi(2) + (z - 5.0).powi(2)) / 30.0).exp()
        };
        let mut u = d.zeros();
        let mut w = d.zeros();
        for pk in 1..=d.nz + 1 {
            for pj in 0..d.ny + 2 {
                for pi in 1..=d.nx + 1 {
                    let (x, z) = (pi as f32 - 1.0, pk as f32 - 0.5);
                    u[d.pidx(pi, pj, pk)] = psi(x, z + 0.5) - psi(x, z - 0.5);
                    let (x, z) = (pi as f32 - 0.5, pk as f32 - 1.0);
                    w[d.pidx(pi, pj, pk)] = -(psi(x + 0.5, z) - psi(x - 0.5, z));
                }
            }
        }
        let v = d.zeros();
        let vel = Vel {
            u: &u,
            v: &v,
            w: &w,
            has_v: true,
        };
        let mut f = blob(d);
        let total0: f64 = f.iter().map(|&x| x as f64).sum();
        let mut g = d.zeros();
        let mut net = 0.0;
        for _ in 0..40 {
            let (inflow, ok) = substep(d, vel, 0.3, &[1.0], &[&f], vec![&mut g]);
            assert!(ok);
            net += inflow[0];
            std::mem::swap(&mut f, &mut g);
        }
        let total: f64 = f.iter().map(|&x| x as f64).sum();
        assert!(
            (total - total0 - net).abs() < 1e-3 * total0,
            "{total} {total0} {net}"
        );
        assert!(
            f.iter().all(|&x| x >= -1e-4),
            "min {}",
            f.iter().cloned().fold(0.0, f32::min)
        );
    }

    #[test]
    fn boundary_inflow_is_accounted() {
        let d = Dims3::new(10, 3, 3);
        let u = vec![2.0f32; d.len()];
        let z = d.zeros();
        let vel = Vel {
            u: &u,
            v: &z,
            w: &z,
            has_v: true,
        };
        let mut f = vec![1.0f32; d.len()];
        for pk in 0..d.nz + 2 {
            for pj in 0..d.ny + 2 {
                f[d.pidx(0, pj, pk)] = 5.0; // the inflow ghost
            }
        }
        let mut g = d.zeros();
        let (inflow, _) = substep(d, vel, 0.1, &[1.0], &[&f], vec![&mut g]);
        // In: 2 m/s * 5 per cell * s = 1.0 per face; out: 2 * 1 * 0.1 = 0.2 per face; 9 faces.
        assert!(
            (inflow[0] - 9.0 * (1.0 - 0.2)).abs() < 1e-5,
            "{}",
            inflow[0]
        );
        let gained: f64 = (0..3)
            .flat_map(|k| (0..3).map(move |j| (k, j)))
            .map(|(k, j)| (0..10).map(|i| g[d.idx(i, j, k)] as f64 - 1.0).sum::<f64>())
            .sum();
        assert!((gained - inflow[0]).abs() < 1e-4);
        assert_eq!(substeps(0.1, [6.0, 0.0, 2.0]), 1);
        assert_eq!(substeps(1.0, [6.0, 0.0, 2.0]), 10);
    }

    fn noise(d: Dims3, seed: u32, lo: f32, hi: f32) -> Vec<f32> {
        let mut s = seed;
        (0..d.len())
            .map(|_| {
                s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                lo + (hi - lo) * ((s >> 8) as f32 / (1u32 << 24) as f32)
            })
            .collect()
    }

    /// Face velocities of random sign up to 3 m/s (cell units per unit step).
    fn noise_velocity(d: Dims3) -> [Vec<f32>; 3] {
        [1, 2, 3].map(|seed| noise(d, seed, -3.0, 3.0))
    }

    fn vel_of(uvw: &[Vec<f32>; 3], has_v: bool) -> Vel<'_> {
        Vel {
            u: &uvw[0],
            v: &uvw[1],
            w: &uvw[2],
            has_v,
        }
    }

    #[test]
    fn line_form_equals_the_per_cell_form_bit_for_bit() {
        for (d, has_v) in [(Dims3::new(9, 7, 6), true), (Dims3::new(8, 1, 5), false)] {
            let uvw = noise_velocity(d);
            let vel = vel_of(&uvw, has_v);
            let (f, g) = (noise(d, 4, 0.0, 10.0), noise(d, 5, 200.0, 400.0));
            let (mut a, mut b, mut c, mut e) = (d.zeros(), d.zeros(), d.zeros(), d.zeros());
            let (ia, oka) = substep(d, vel, 0.1, &[1.0, 0.8], &[&f, &g], vec![&mut a, &mut b]);
            let (ib, okb) =
                substep_reference(d, vel, 0.1, &[1.0, 0.8], &[&f, &g], vec![&mut c, &mut e]);
            assert!(oka && okb);
            assert!(a == c && b == e, "fields differ");
            for (x, y) in ia.iter().zip(&ib) {
                assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "{x} {y}");
            }
        }
    }

    #[test]
    fn rows_in_an_all_zero_neighbourhood_are_skipped_with_the_same_bits() {
        // A field that is zero everywhere, and one that is zero but for a small blob, so that
        // skipped rows border computed ones in every direction.
        for (d, has_v) in [
            (Dims3::new(16, 14, 12), true),
            (Dims3::new(16, 1, 12), false),
        ] {
            let uvw = noise_velocity(d);
            let vel = vel_of(&uvw, has_v);
            let none = d.zeros();
            let mut blob = d.zeros();
            let dense = noise(d, 6, 1.0, 5.0);
            for pk in 5..8 {
                for pj in (d.ny / 2)..(d.ny / 2 + 2) {
                    for pi in 6..9 {
                        let c = d.pidx(pi, pj, pk);
                        blob[c] = dense[c];
                    }
                }
            }
            let src = [&none[..], &blob[..], &dense[..]];
            let k = [1.0, 0.8, 1.0];
            let mut got = [d.zeros(), d.zeros(), d.zeros()];
            let mut want = [d.zeros(), d.zeros(), d.zeros()];
            let [g0, g1, g2] = &mut got;
            let (ig, okg) = substep(d, vel, 0.1, &k, &src, vec![g0, g1, g2]);
            let [w0, w1, w2] = &mut want;
            let (iw, okw) = substep_reference(d, vel, 0.1, &k, &src, vec![w0, w1, w2]);
            assert!(okg && okw);
            for (a, b) in got.iter().zip(&want) {
                assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
            }
            assert!(got[1].iter().any(|&x| x > 0.0) && got[0].iter().all(|&x| x == 0.0));
            assert_eq!(ig[0], 0.0);
            for (x, y) in ig.iter().zip(&iw) {
                assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "{x} {y}");
            }
        }
    }
}
