//! Flux-form advection of the face velocities on the MAC grid: the momentum equation's
//! -(u . grad) u term (eq 24) written as a divergence of momentum fluxes, so that the momentum
//! one control volume loses is the momentum its neighbour gains.
//!
//! The back-trace (semi-Lagrangian or MacCormack, [`crate::advection`]) is not in conservation
//! form: a one-cell jet's leading faces trace back into still air, and over one 4-s air step on
//! 20-m cells a one-cell push keeps only about three quarters of its impulse (measured by the
//! `air/jet-impulse` check case). Here each velocity component is moved on its own staggered
//! control volume (the box around its face, Harlow & Welch 1965): a side of the box carries the
//! advecting velocity U there (the mean of the two faces of the carrier's component that
//! straddle the side) times the component's value on the side, the upwind value with a van
//! Leer-limited Lax-Wendroff correction (Sweby 1984), as [`crate::finite_volume`] moves the
//! scalars. The same side flux leaves one box and enters the next, so the sum of a component
//! over the boxes changes only through the faces the update leaves fixed (the boundary faces)
//! and through the divergence term below.
//!
//! The velocity is advected before the step's projection (the paper's order, Fig. 7), so the
//! carrier holds the step's forces and is not solenoidal. The update is therefore
//! `u - s (sum of side fluxes - u sum of side velocities)`: the flux divergence less u times the
//! box's divergence of U, which is the advective form (u . grad) u and keeps a uniform field
//! uniform in any carrier (and makes the upwind update a convex combination, so it adds no
//! extrema). The box's divergence is the mean of its two cells' divergences, zero where the
//! carrier is solenoidal: there the update is exactly the conservative flux form; where it is
//! not, the term moves no momentum between boxes, only scales a box's own. For a lone face
//! pushed in a uniform background the terms of the boxes around it cancel exactly.
//!
//! The carrier stays the velocity at the start of the advection for the whole step (as the
//! back-trace traces in it); the step is split into substeps whose summed Courant number stays
//! below [`crate::finite_volume::COURANT_MAX`] ([`crate::finite_volume::substeps`]), with the
//! velocity's boundary constraints applied to the advected field between substeps. Beyond the
//! padded array a stencil repeats the last padded value (zero gradient, as the open boundaries'
//! ghosts are set). Layers are updated in parallel, each value by the same expression whatever
//! the thread count.

use crate::finite_volume::limited_flux;
use crate::grid::{layers_mut, Range3, Vel};
use airattack_core::Dims3;
use rayon::prelude::*;

/// Offset of padded row (pj, pk), each clamped into the padded array.
#[inline(always)]
fn row_at(d: Dims3, pj: isize, pk: isize) -> usize {
    let j = pj.clamp(0, d.ny as isize + 1) as usize;
    let k = pk.clamp(0, d.nz as isize + 1) as usize;
    k * d.sz() + j * d.sy()
}

/// `out.len()` values of padded row (pj, pk) from padded x index `pi0` on, each index clamped
/// into [0, nx + 1].
fn gather_x(f: &[f32], d: Dims3, pi0: isize, pj: isize, pk: isize, out: &mut [f32]) {
    let n = out.len() as isize;
    let r = row_at(d, pj, pk);
    let last = d.nx as isize + 1;
    if pi0 >= 0 && pi0 + n - 1 <= last {
        let a = r + pi0 as usize;
        out.copy_from_slice(&f[a..a + out.len()]);
        return;
    }
    for (q, o) in out.iter_mut().enumerate() {
        *o = f[r + (pi0 + q as isize).clamp(0, last) as usize];
    }
}

/// The advecting velocity U = (c1 + c2) / 2 of a line of box sides and their fluxes
/// U phi_side (the limited upwind value of [`limited_flux`] from the stencil `st`: two below,
/// one below, one above and two above each side), `s` = dt_sub / a. Its own function, so the
/// loop vectorises.
#[inline(never)]
fn side_fluxes(c1: &[f32], c2: &[f32], st: [&[f32]; 4], s: f32, u: &mut [f32], flux: &mut [f32]) {
    let n = u.len();
    let (c1, c2, flux) = (&c1[..n], &c2[..n], &mut flux[..n]);
    let [m2, m1, p0, p1] = st.map(|v| &v[..n]);
    for q in 0..n {
        let uu = 0.5 * (c1[q] + c2[q]);
        let h = 0.5 * (1.0 - (uu * s).abs());
        u[q] = uu;
        flux[q] = limited_flux(uu, h, m2[q], m1[q], p0[q], p1[q]);
    }
}

/// The update of a row of boxes: x - s (net side flux - x net side velocity), from the x-side
/// fluxes and velocities (`fx`, `ux`: one more than the row, the lower side of the first box
/// first) and the lower and upper sides along y (`ys`) and z (`zs`), each (flux, velocity).
/// True if every value written is finite.
#[inline(never)]
fn update_row(
    x: &[f32],
    fx: &[f32],
    ux: &[f32],
    ys: [&[f32]; 4],
    zs: [&[f32]; 4],
    s: f32,
    out: &mut [f32],
) -> bool {
    let n = out.len();
    let x = &x[..n];
    let (fw, fe, uw, ue) = (&fx[..n], &fx[1..n + 1], &ux[..n], &ux[1..n + 1]);
    let [fs, us, fnn, un] = ys.map(|v| &v[..n]);
    let [fb, ub, ft, ut] = zs.map(|v| &v[..n]);
    let mut bad = 0u32;
    for q in 0..n {
        let net = (fe[q] - fw[q]) + (fnn[q] - fs[q]) + (ft[q] - fb[q]);
        let div = (ue[q] - uw[q]) + (un[q] - us[q]) + (ut[q] - ub[q]);
        let v = x[q] - s * (net - x[q] * div);
        bad |= crate::grid::nonfinite_bits(v);
        out[q] = v;
    }
    crate::grid::all_finite(bad)
}

/// Work lines of one layer's rows.
#[derive(Default)]
struct Lines {
    /// The row's values from two before its first box to two after its last (m + 4).
    xs: Vec<f32>,
    /// Carrier lines of the x-sides (m + 2, or two of m + 1).
    c1: Vec<f32>,
    c2: Vec<f32>,
    /// x-side velocities and fluxes (m + 1).
    ux: Vec<f32>,
    fx: Vec<f32>,
    /// (velocity, flux) of the south, north, bottom and top sides (m each).
    side: [(Vec<f32>, Vec<f32>); 4],
}

/// The padded-index step of axis `b` as (dx, dy, dz).
const fn unit(b: usize) -> [isize; 3] {
    [(b == 0) as isize, (b == 1) as isize, (b == 2) as isize]
}

impl Lines {
    fn size(&mut self, m: usize) {
        if self.fx.len() == m + 1 {
            return;
        }
        self.xs.resize(m + 4, 0.0);
        self.c1.resize(m + 2, 0.0);
        self.c2.resize(m + 2, 0.0);
        self.ux.resize(m + 1, 0.0);
        self.fx.resize(m + 1, 0.0);
        for (u, f) in &mut self.side {
            u.resize(m, 0.0);
            f.resize(m, 0.0);
        }
    }

    /// The x-sides of component `a`'s boxes at padded x `i0..i0 + m` of row (pj, pk): the
    /// upper sides of boxes i0 - 1 ..= i0 + m - 1.
    #[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices.
    fn x_sides(
        &mut self,
        a: usize,
        d: Dims3,
        vel: Vel,
        f: &[f32],
        i0: isize,
        pj: isize,
        pk: isize,
        s: f32,
    ) {
        let m = self.fx.len() - 1;
        gather_x(f, d, i0 - 2, pj, pk, &mut self.xs);
        // Carrier: u at the two x-faces of the box's upper x-side, (e + 1 - da, e + 1).
        let da = unit(a);
        if a == 0 {
            gather_x(vel.u, d, i0 - 1, pj, pk, &mut self.c1[..m + 2]);
            let (c1, c2) = (&self.c1[..m + 1], &self.c1[1..m + 2]);
            let x = &self.xs;
            side_fluxes(
                c1,
                c2,
                [&x[..], &x[1..], &x[2..], &x[3..]],
                s,
                &mut self.ux,
                &mut self.fx,
            );
        } else {
            gather_x(vel.u, d, i0, pj - da[1], pk - da[2], &mut self.c1[..m + 1]);
            gather_x(vel.u, d, i0, pj, pk, &mut self.c2[..m + 1]);
            let x = &self.xs;
            let st = [&x[..], &x[1..], &x[2..], &x[3..]];
            side_fluxes(&self.c1, &self.c2, st, s, &mut self.ux, &mut self.fx);
        }
    }

    /// The upper sides along `b` (1: y, 2: z) of component `a`'s boxes at padded x
    /// `i0..i0 + m` of row (pj, pk), into `self.side[slot]`.
    #[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices.
    fn upper_sides(
        &mut self,
        a: usize,
        b: usize,
        slot: usize,
        d: Dims3,
        vel: Vel,
        f: &[f32],
        i0: usize,
        pj: isize,
        pk: isize,
        s: f32,
    ) {
        let m = self.fx.len() - 1;
        let (da, db) = (unit(a), unit(b));
        let comp = if b == 1 { vel.v } else { vel.w };
        // Carrier: component b on the faces (p - da + db) and (p + db).
        let r1 = row_at(d, pj + db[1] - da[1], pk + db[2] - da[2]) + i0 - da[0] as usize;
        let r2 = row_at(d, pj + db[1], pk + db[2]) + i0;
        let at = |t: isize| {
            let r = row_at(d, pj + t * db[1], pk + t * db[2]) + i0;
            &f[r..r + m]
        };
        let st = [at(-1), at(0), at(1), at(2)];
        let (u, fl) = &mut self.side[slot];
        side_fluxes(&comp[r1..r1 + m], &comp[r2..r2 + m], st, s, u, fl);
    }
}

/// One substep of `s` = dt_sub / a: each component `a` with a range in `ranges` moved on its
/// boxes by the carrier `vel` from `src[a]` into `dst[a]` (values outside the range copied;
/// a component without a range copied whole). True if every value written is finite.
pub fn substep(
    d: Dims3,
    vel: Vel,
    s: f32,
    ranges: [Option<Range3>; 3],
    src: [&[f32]; 3],
    dst: [&mut [f32]; 3],
) -> bool {
    let sz = d.sz();
    let mut ok = true;
    for (a, (dst, range)) in dst.into_iter().zip(ranges).enumerate() {
        let src = src[a];
        let Some(range) = range else {
            dst.copy_from_slice(src);
            continue;
        };
        let layers = layers_mut(vec![dst], sz);
        ok &= layers
            .into_par_iter()
            .enumerate()
            .map_init(Lines::default, |wk, (pk, mut out)| {
                let out = &mut out[0];
                out.copy_from_slice(&src[pk * sz..(pk + 1) * sz]);
                if !range.has_z(pk) {
                    return true;
                }
                layer(a, d, vel, s, range, src, pk, out, wk)
            })
            .reduce(|| true, |x, y| x && y);
    }
    ok
}

/// The rows of layer `pk` of component `a` within `range`, into the layer `out`.
#[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices.
fn layer(
    a: usize,
    d: Dims3,
    vel: Vel,
    s: f32,
    range: Range3,
    f: &[f32],
    pk: usize,
    out: &mut [f32],
    wk: &mut Lines,
) -> bool {
    let (i0, m) = (range.lo[0], range.hi[0] + 1 - range.lo[0]);
    wk.size(m);
    let pki = pk as isize;
    let mut ok = true;
    for pj in range.lo[1]..=range.hi[1] {
        let pji = pj as isize;
        wk.x_sides(a, d, vel, f, i0 as isize, pji, pki, s);
        if vel.has_v {
            if pj == range.lo[1] {
                // The first row's south sides: the row below's north ones.
                wk.upper_sides(a, 1, 1, d, vel, f, i0, pji - 1, pki, s);
            }
            wk.side.swap(0, 1);
            wk.upper_sides(a, 1, 1, d, vel, f, i0, pji, pki, s);
        } else {
            for (u, fl) in &mut wk.side[..2] {
                u.fill(0.0);
                fl.fill(0.0);
            }
        }
        wk.upper_sides(a, 2, 2, d, vel, f, i0, pji, pki - 1, s);
        wk.upper_sides(a, 2, 3, d, vel, f, i0, pji, pki, s);
        let [(us, fs), (un, fnn), (ub, fb), (ut, ft)] = &wk.side;
        let r = pj * d.sy() + i0;
        ok &= update_row(
            &wk.xs[2..],
            &wk.fx,
            &wk.ux,
            [fs, us, fnn, un],
            [fb, ub, ft, ut],
            s,
            &mut out[r..r + m],
        );
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noise(d: Dims3, seed: u32, lo: f32, hi: f32) -> Vec<f32> {
        let mut s = seed;
        (0..d.len())
            .map(|_| {
                s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                lo + (hi - lo) * ((s >> 8) as f32 / (1u32 << 24) as f32)
            })
            .collect()
    }

    /// Every face of every component updated: x-faces 1..=nx+1, y-faces 1..=ny+1, z-faces
    /// 1..=nz+1 (the kernels' widest ranges, reading stencils clamped at the array's edges).
    fn all_faces(d: Dims3) -> [Option<Range3>; 3] {
        let r = |a: usize| {
            let mut hi = [d.nx, d.ny, d.nz];
            hi[a] += 1;
            Some(Range3 { lo: [1, 1, 1], hi })
        };
        [r(0), r(1), r(2)]
    }

    /// The per-box form: each side's flux from [`limited_flux`] with the stencil read through
    /// clamped padded indices, the box updated as x - s (net flux - x net velocity).
    fn reference(d: Dims3, vel: Vel, s: f32, a: usize, range: Range3, f: &[f32]) -> Vec<f32> {
        let comps = [vel.u, vel.v, vel.w];
        let n = [d.nx as isize + 1, d.ny as isize + 1, d.nz as isize + 1];
        let at = |g: &[f32], p: [isize; 3]| {
            let c = [0, 1, 2].map(|q| p[q].clamp(0, n[q]) as usize);
            g[d.pidx(c[0], c[1], c[2])]
        };
        let add = |p: [isize; 3], e: [isize; 3], t: isize| [0, 1, 2].map(|q| p[q] + t * e[q]);
        // Upper side of box p along b: (velocity, flux).
        let side = |p: [isize; 3], b: usize| -> (f32, f32) {
            let (da, db) = (unit(a), unit(b));
            let c1 = at(comps[b], add(add(p, db, 1), da, -1));
            let c2 = at(comps[b], add(p, db, 1));
            let u = 0.5 * (c1 + c2);
            let h = 0.5 * (1.0 - (u * s).abs());
            let v = |t| at(f, add(p, db, t));
            (u, limited_flux(u, h, v(-1), v(0), v(1), v(2)))
        };
        let mut out = f.to_vec();
        for pk in range.lo[2]..=range.hi[2] {
            for pj in range.lo[1]..=range.hi[1] {
                for pi in range.lo[0]..=range.hi[0] {
                    let p = [pi as isize, pj as isize, pk as isize];
                    let (mut net, mut div) = ([0.0f32; 3], [0.0f32; 3]);
                    for b in 0..3 {
                        if b == 1 && !vel.has_v {
                            continue;
                        }
                        let (u1, f1) = side(p, b);
                        let (u0, f0) = side(add(p, unit(b), -1), b);
                        net[b] = f1 - f0;
                        div[b] = u1 - u0;
                    }
                    let x = f[d.pidx(pi, pj, pk)];
                    let nt = net[0] + net[1] + net[2];
                    let dv = div[0] + div[1] + div[2];
                    out[d.pidx(pi, pj, pk)] = x - s * (nt - x * dv);
                }
            }
        }
        out
    }

    #[test]
    fn row_kernels_equal_the_per_box_form_bit_for_bit() {
        for (d, has_v) in [(Dims3::new(9, 7, 6), true), (Dims3::new(8, 1, 5), false)] {
            let uvw = [1, 2, 3].map(|k| noise(d, k, -3.0, 3.0));
            let vel = Vel {
                u: &uvw[0],
                v: &uvw[1],
                w: &uvw[2],
                has_v,
            };
            let mut ranges = all_faces(d);
            if !has_v {
                ranges[1] = None;
            }
            let mut out = [d.zeros(), d.zeros(), d.zeros()];
            let [o0, o1, o2] = &mut out;
            let src = [&uvw[0][..], &uvw[1][..], &uvw[2][..]];
            assert!(substep(d, vel, 0.07, ranges, src, [o0, o1, o2]));
            for a in 0..3 {
                let want = match ranges[a] {
                    Some(r) => reference(d, vel, 0.07, a, r, src[a]),
                    None => src[a].to_vec(),
                };
                for c in 0..d.len() {
                    assert_eq!(
                        out[a][c].to_bits(),
                        want[c].to_bits(),
                        "component {a} at {c}"
                    );
                }
            }
        }
    }

    #[test]
    fn interior_momentum_is_conserved_in_a_solenoidal_carrier_and_uniform_flow_stays_uniform() {
        let d = Dims3::new(24, 20, 16);
        // A solenoidal rotating flow in x-z from a stream function, on the faces, plus a
        // uniform y-velocity: u = dpsi/dz, w = -dpsi/dx.
        let psi = |x: f32, z: f32| {
            let r2 = (x - 12.0).powi(2) + (z - 8.0).powi(2);
            2.0 * (-r2 / 12.0).exp()
        };
        let (mut u, mut w) = (d.zeros(), d.zeros());
        let v = vec![0.7f32; d.len()];
        for pk in 0..d.nz + 2 {
            for pj in 0..d.ny + 2 {
                for pi in 0..d.nx + 2 {
                    let (x, z) = (pi as f32 - 1.0, pk as f32 - 0.5);
                    u[d.pidx(pi, pj, pk)] = psi(x, z + 0.5) - psi(x, z - 0.5);
                    let (x, z) = (pi as f32 - 0.5, pk as f32 - 1.0);
                    w[d.pidx(pi, pj, pk)] = -(psi(x + 0.5, z) - psi(x - 0.5, z));
                }
            }
        }
        let vel = Vel {
            u: &u,
            v: &v,
            w: &w,
            has_v: true,
        };
        // A blob of momentum in each component, well inside, away from the carrier's edges.
        let blob = |a: f32| -> Vec<f32> {
            let mut f = d.zeros();
            for pk in 4..12 {
                for pj in 6..14 {
                    for pi in 8..16 {
                        let r2 = (pi as f32 - 12.0).powi(2)
                            + (pj as f32 - 10.0).powi(2)
                            + (pk as f32 - 8.0).powi(2);
                        f[d.pidx(pi, pj, pk)] = a * (-r2 / 3.0).exp();
                    }
                }
            }
            f
        };
        let mut fields = [blob(3.0), blob(-2.0), blob(1.5)];
        let sum = |f: &[f32]| f.iter().map(|&x| x as f64).sum::<f64>();
        let before = fields.clone().map(|f| sum(&f));
        let ranges = all_faces(d);
        let mut out = [d.zeros(), d.zeros(), d.zeros()];
        for _ in 0..20 {
            let [o0, o1, o2] = &mut out;
            let src = [&fields[0][..], &fields[1][..], &fields[2][..]];
            assert!(substep(d, vel, 0.2, ranges, src, [o0, o1, o2]));
            std::mem::swap(&mut fields, &mut out);
        }
        for a in 0..3 {
            let after = sum(&fields[a]);
            assert!(
                (after - before[a]).abs() < 1e-4 * before[a].abs(),
                "component {a}: {} -> {after}",
                before[a]
            );
        }
        // A uniform field stays uniform in the same carrier (the divergence term), here with a
        // non-solenoidal carrier too.
        let wn = noise(d, 9, -1.0, 1.0);
        let vel_n = Vel { w: &wn, ..vel };
        let c = vec![4.0f32; d.len()];
        let [o0, o1, o2] = &mut out;
        assert!(substep(d, vel_n, 0.2, ranges, [&c, &c, &c], [o0, o1, o2]));
        for f in &out {
            assert!(f.iter().all(|&x| (x - 4.0).abs() < 1e-5), "uniform kept");
        }
    }

    #[test]
    fn a_non_finite_value_is_reported() {
        let d = Dims3::new(6, 5, 4);
        let mut u = vec![1.0f32; d.len()];
        u[d.pidx(3, 2, 2)] = f32::NAN;
        let z = d.zeros();
        let vel = Vel {
            u: &u,
            v: &z,
            w: &z,
            has_v: true,
        };
        let mut out = [d.zeros(), d.zeros(), d.zeros()];
        let [o0, o1, o2] = &mut out;
        assert!(!substep(
            d,
            vel,
            0.1,
            all_faces(d),
            [&u, &z, &z],
            [o0, o1, o2]
        ));
    }
}
