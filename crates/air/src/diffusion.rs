//! Implicit diffusion (the nu and kappa terms of eqs 24, 31, 32) by red-black Gauss-Seidel
//! relaxation, as the paper does.
//!
//! Backward Euler, (1 + n alpha) x_c - alpha sum(x_nb) = x0_c with alpha = K dt / a^2, is
//! stable at any step. It acts on the departure from the ambient profile (`bg`, one value per
//! layer): the ambient state (the inflow profile, the ambient temperature and gas) is a steady
//! solution held by the large-scale flow, and diffusing it would slowly erode a log-law inflow
//! or warm the stable atmosphere by itself.
//!
//! Red-black ordering updates all cells of one colour from the other colour's values, so a
//! half-sweep is independent of cell order and runs on rayon with bit-identical results.
//! The velocity's half-sweeps ([`diffuse`]) write into a second array (the other colour copied
//! through). Temperature and the gases ([`diffuse_conservative_fields`], used by the step) go
//! together and in place: a half-sweep updates the z-layers of one parity in parallel while the
//! others are only read (a cell reads only the other colour, which lies in its own layer's
//! neighbours and in the layers above and below), each row computed as a straight line from the
//! old values and its colour written back, with the face diffusion numbers computed once per
//! step ([`face_coefficients`]).

use crate::grid::{layers_mut, row_block_rows, row_blocks, sweep_block_rows, Range3, RowBlock};
use airattack_core::Dims3;
use rayon::prelude::*;

/// Red-black Gauss-Seidel iterations needed to shrink the error by `tol` when each cell has
/// `n` neighbours, for diffusion number `alpha`: the Jacobi factor is n alpha / (1 + n alpha)
/// and red-black Gauss-Seidel's is its square. At least 1, at most 50.
pub fn iterations(alpha: f64, n: usize, tol: f64) -> usize {
    if alpha <= 0.0 {
        return 0;
    }
    let rho = n as f64 * alpha / (1.0 + n as f64 * alpha);
    let it = (tol.ln() / (rho * rho).ln()).ceil();
    if it.is_finite() {
        (it as usize).clamp(1, 50)
    } else {
        1
    }
}

/// One red-black half-sweep for several fields: cells of colour `colour` ((pi + pj + pk) % 2)
/// inside `range` get the Gauss-Seidel update from `src` and the right-hand sides `rhs`; every
/// other value is copied from `src` into `dst`. The diffusion number of a sample is
/// `scale * nu[f][c]`. `bg[f][pk]` is field f's background. `use_y` is false in the 2-D case
/// (no y-neighbours).
#[allow(clippy::too_many_arguments)] // reason: a kernel over plain slices; grouping them into a struct would only rename them.
pub fn half_sweep(
    d: Dims3,
    range: Range3,
    scale: f32,
    nu: &[&[f32]],
    use_y: bool,
    colour: usize,
    bg: &[&[f32]],
    rhs: &[&[f32]],
    src: &[&[f32]],
    dst: Vec<&mut [f32]>,
) {
    let (sy, sz) = (d.sy(), d.sz());
    let n = if use_y { 6.0 } else { 4.0 };
    // Which cells of a row of the range have the colour: masks[first][q] = 1 for q = first,
    // first + 2, ... (q from range.lo[0]).
    let m = range.hi[0] + 1 - range.lo[0];
    let masks = crate::grid::colour_masks(m);
    let layers = layers_mut(dst, sz);
    layers
        .into_par_iter()
        .enumerate()
        .for_each(|(pk, mut out)| {
            let base = pk * sz;
            for (f, o) in out.iter_mut().enumerate() {
                o.copy_from_slice(&src[f][base..base + sz]);
            }
            if !range.has_z(pk) {
                return;
            }
            let (lo, m) = (range.lo[0], range.hi[0] + 1 - range.lo[0]);
            for (f, o) in out.iter_mut().enumerate() {
                let (x, b, g, nuf) = (src[f], rhs[f], bg[f], nu[f]);
                let (gc, gd, gu) = (g[pk], g[pk - 1], g[pk + 1]);
                for pj in range.lo[1]..range.hi[1] + 1 {
                    // The whole row as straight lines, then this colour's cells selected.
                    let mask = &masks[(lo + pj + pk + colour) % 2][..m];
                    let c0 = base + pj * sy + lo;
                    let line = |o: isize| &x[c0.wrapping_add_signed(o)..][..m];
                    let (xw, xe, xb, xa) =
                        (line(-1), line(1), line(-(sz as isize)), line(sz as isize));
                    let (bc, nc) = (&b[c0..c0 + m], &nuf[c0..c0 + m]);
                    let orow = &mut o[c0 - base..c0 - base + m];
                    let update = |q: usize, s: f32, orow: &mut [f32]| {
                        let alpha = scale * nc[q];
                        let t = gc + (bc[q] - gc + alpha * s) / (1.0 + n * alpha);
                        orow[q] = if mask[q] > 0.0 { t } else { orow[q] };
                    };
                    if use_y {
                        let (xs, xn) = (line(-(sy as isize)), line(sy as isize));
                        for q in 0..m {
                            let mut s = xw[q] + xe[q] - 2.0 * gc + xb[q] - gd + xa[q] - gu;
                            s += xs[q] + xn[q] - 2.0 * gc;
                            update(q, s, orow);
                        }
                    } else {
                        for q in 0..m {
                            let s = xw[q] + xe[q] - 2.0 * gc + xb[q] - gd + xa[q] - gu;
                            update(q, s, orow);
                        }
                    }
                }
            }
        });
}

/// Diffuse `fields` in place (diffusion number `scale * nu[f][c]`, scale = dt / a^2) with
/// `iters` red-black iterations. `tmp` holds two scratch arrays per field (resized as needed).
/// Each field's ghost values are kept.
#[allow(clippy::too_many_arguments)] // reason: see `half_sweep`.
pub fn diffuse(
    d: Dims3,
    range: Range3,
    scale: f32,
    nu: &[&[f32]],
    use_y: bool,
    iters: usize,
    bg: &[&[f32]],
    fields: &mut [&mut Vec<f32>],
    tmp: &mut Vec<Vec<f32>>,
) {
    if iters == 0 || scale <= 0.0 {
        return;
    }
    let nf = fields.len();
    while tmp.len() < 2 * nf {
        tmp.push(d.zeros());
    }
    for t in tmp.iter_mut() {
        t.resize(d.len(), 0.0);
    }
    let (a, b) = tmp[..2 * nf].split_at_mut(nf);
    let rhs: Vec<&[f32]> = fields.iter().map(|f| f.as_slice()).collect();
    // First half-sweep reads the fields themselves.
    half_sweep(
        d,
        range,
        scale,
        nu,
        use_y,
        0,
        bg,
        &rhs,
        &rhs,
        a.iter_mut().map(|v| v.as_mut_slice()).collect(),
    );
    let mut half = 1;
    loop {
        {
            let src: Vec<&[f32]> = a.iter().map(|v| v.as_slice()).collect();
            half_sweep(
                d,
                range,
                scale,
                nu,
                use_y,
                half % 2,
                bg,
                &rhs,
                &src,
                b.iter_mut().map(|v| v.as_mut_slice()).collect(),
            );
        }
        half += 1;
        if half == 2 * iters {
            break;
        }
        {
            let src: Vec<&[f32]> = b.iter().map(|v| v.as_slice()).collect();
            half_sweep(
                d,
                range,
                scale,
                nu,
                use_y,
                half % 2,
                bg,
                &rhs,
                &src,
                a.iter_mut().map(|v| v.as_mut_slice()).collect(),
            );
        }
        half += 1;
    }
    drop(rhs);
    for (f, t) in fields.iter_mut().zip(b.iter_mut()) {
        std::mem::swap(*f, t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spike(d: Dims3) -> Vec<f32> {
        let mut f = d.zeros();
        f[d.idx(d.nx / 2, d.ny / 2, d.nz / 2)] = 1000.0;
        f
    }

    #[test]
    fn implicit_diffusion_conserves_an_interior_spike_and_spreads_it() {
        let d = Dims3::new(12, 12, 12);
        let mut f = spike(d);
        let bg = vec![0.0f32; d.nz + 2];
        let mut tmp = Vec::new();
        let nu = vec![1.0f32; d.len()];
        diffuse(
            d,
            Range3::interior(d),
            0.2,
            &[&nu],
            true,
            30,
            &[&bg],
            &mut [&mut f],
            &mut tmp,
        );
        let total: f64 = f.iter().map(|&x| x as f64).sum();
        assert!((total - 1000.0).abs() < 0.5, "{total}");
        let c = d.idx(6, 6, 6);
        assert!(f[c] < 1000.0 / 1.5 && f[c + 1] > 10.0);
        // The converged update satisfies the implicit equation.
        let r = (1.0 + 6.0 * 0.2) * f[c]
            - 0.2
                * (f[c - 1]
                    + f[c + 1]
                    + f[c - d.sy()]
                    + f[c + d.sy()]
                    + f[c - d.sz()]
                    + f[c + d.sz()]);
        assert!((r - 1000.0).abs() < 0.05, "{r}");
    }

    #[test]
    fn background_profile_is_left_unchanged() {
        let d = Dims3::new(6, 5, 8);
        let bg: Vec<f32> = (0..d.nz + 2)
            .map(|k| 300.0 + 0.3 * (k as f32).powi(2))
            .collect();
        let mut f = d.zeros();
        for (pk, ch) in f.chunks_mut(d.sz()).enumerate() {
            ch.fill(bg[pk]);
        }
        let f0 = f.clone();
        let mut tmp = Vec::new();
        let nu = vec![1.0f32; d.len()];
        diffuse(
            d,
            Range3::interior(d),
            0.5,
            &[&nu],
            true,
            5,
            &[&bg],
            &mut [&mut f],
            &mut tmp,
        );
        assert_eq!(f, f0);
    }

    #[test]
    fn iteration_count_grows_with_alpha() {
        assert_eq!(iterations(0.0, 6, 1e-2), 0);
        assert_eq!(iterations(0.01, 6, 1e-2), 1);
        assert!(iterations(1.0, 6, 1e-2) > 10);
    }
}

/// Sums over the open neighbours of alpha_f (x_nb - bg_nb) and of alpha_f, with the face's
/// diffusion number alpha_f = scale (nu_c + nu_nb) / 2, for padded cell `c` at (pi, pj, pk): faces to ghost cells (the domain's edges) and to solid cells are
/// closed (zero diffusive flux; boundary fluxes are advection's).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // reason: a scalar stencil; the arguments are the stencil.
fn open_neighbours(
    d: Dims3,
    x: &[f32],
    g: &[f32],
    nu: &[f32],
    scale: f32,
    fluid: Option<&[u8]>,
    use_y: bool,
    c: usize,
    pi: usize,
    pj: usize,
    pk: usize,
) -> (f32, f32) {
    let (sy, sz) = (d.sy(), d.sz());
    let half = 0.5 * scale;
    let nc = nu[c];
    if fluid.is_none()
        && pi > 1
        && pi < d.nx
        && pk > 1
        && pk < d.nz
        && (!use_y || (pj > 1 && pj < d.ny))
    {
        // Away from edges and terrain every face is open.
        let (gc, gd, gu) = (g[pk], g[pk - 1], g[pk + 1]);
        let (aw, ae, ad, au) = (
            nc + nu[c - 1],
            nc + nu[c + 1],
            nc + nu[c - sz],
            nc + nu[c + sz],
        );
        let mut s = aw * (x[c - 1] - gc)
            + ae * (x[c + 1] - gc)
            + ad * (x[c - sz] - gd)
            + au * (x[c + sz] - gu);
        let mut n = aw + ae + ad + au;
        if use_y {
            let (a_s, a_n) = (nc + nu[c - sy], nc + nu[c + sy]);
            s += a_s * (x[c - sy] - gc) + a_n * (x[c + sy] - gc);
            n += a_s + a_n;
        }
        return (half * s, half * n);
    }
    let mut s = 0.0;
    let mut n = 0.0;
    let mut add = |nb: usize, layer: usize, edge: bool| {
        if edge || fluid.is_some_and(|f| f[nb] == 0) {
            return;
        }
        let a = half * (nc + nu[nb]);
        s += a * (x[nb] - g[layer]);
        n += a;
    };
    add(c - 1, pk, pi == 1);
    add(c + 1, pk, pi == d.nx);
    if use_y {
        add(c - sy, pk, pj == 1);
        add(c + sy, pk, pj == d.ny);
    }
    add(c - sz, pk - 1, pk == 1);
    add(c + sz, pk + 1, pk == d.nz);
    (s, n)
}

/// Diffuse a cell-centred field conservatively (face diffusion numbers scale (nu_c + nu_nb) / 2): red-black Gauss-Seidel iterations give an
/// estimate x* of the implicit (backward Euler) solution, and the result is then written in
/// flux form, x = x0 + alpha sum_open(x*_nb - x*_c), so every face passes the same amount out
/// of one cell and into the other whether or not the iteration has converged. Faces to the
/// domain's edges and to terrain are closed. `fluid` is the fluid mask (None when there is no
/// terrain). `active[pk]`, if given, is false for layers where nothing diffuses (zero
/// viscosity in the layer and both its neighbours): those are only copied. `tmp` holds two
/// scratch arrays.
#[allow(clippy::too_many_arguments)] // reason: see `half_sweep`.
pub fn diffuse_conservative(
    d: Dims3,
    scale: f32,
    nu: &[f32],
    active: Option<&[bool]>,
    use_y: bool,
    iters: usize,
    fluid: Option<&[u8]>,
    bg: &[f32],
    field: &mut Vec<f32>,
    tmp: &mut Vec<Vec<f32>>,
) {
    if iters == 0 || scale <= 0.0 {
        return;
    }
    while tmp.len() < 2 {
        tmp.push(d.zeros());
    }
    let sz = d.sz();
    let (a, b) = tmp.split_at_mut(1);
    let (a, b) = (&mut a[0], &mut b[0]);
    a.resize(d.len(), 0.0);
    b.resize(d.len(), 0.0);
    let x0: &[f32] = field;
    let sweep = |src: &[f32], dst: &mut [f32], colour: usize| {
        dst.par_chunks_mut(sz).enumerate().for_each(|(pk, o)| {
            let base = pk * sz;
            o.copy_from_slice(&src[base..base + sz]);
            if pk < 1 || pk > d.nz || active.is_some_and(|a| !a[pk]) {
                return;
            }
            let gc = bg[pk];
            for pj in 1..d.ny + 1 {
                let start = 1 + (1 + pj + pk + colour) % 2;
                for pi in (start..=d.nx).step_by(2) {
                    let c = base + pj * d.sy() + pi;
                    if fluid.is_some_and(|f| f[c] == 0) {
                        continue;
                    }
                    let (s, n) =
                        open_neighbours(d, src, bg, nu, scale, fluid, use_y, c, pi, pj, pk);
                    o[c - base] = gc + (x0[c] - gc + s) / (1.0 + n);
                }
            }
        });
    };
    sweep(x0, a, 0);
    sweep(a, b, 1);
    for _ in 1..iters {
        sweep(b, a, 0);
        sweep(a, b, 1);
    }
    // Flux form: x = x0 + sum_open(alpha_f ((x*_nb - bg_nb) - (x*_c - bg_c))), into `a`.
    let xs: &[f32] = b;
    a.par_chunks_mut(sz).enumerate().for_each(|(pk, o)| {
        let base = pk * sz;
        o.copy_from_slice(&x0[base..base + sz]);
        if pk < 1 || pk > d.nz || active.is_some_and(|a| !a[pk]) {
            return;
        }
        let gc = bg[pk];
        for pj in 1..d.ny + 1 {
            for pi in 1..d.nx + 1 {
                let c = base + pj * d.sy() + pi;
                if fluid.is_some_and(|f| f[c] == 0) {
                    continue;
                }
                let (s, n) = open_neighbours(d, xs, bg, nu, scale, fluid, use_y, c, pi, pj, pk);
                o[c - base] = x0[c] + s - n * (xs[c] - gc);
            }
        }
    });
    std::mem::swap(field, a);
}

#[cfg(test)]
mod conservative_tests {
    use super::*;

    #[test]
    fn conservative_diffusion_keeps_the_total_with_varying_viscosity_and_terrain() {
        let d = Dims3::new(10, 9, 8);
        let mut f = d.zeros();
        let mut fluid = vec![1u8; d.len()];
        for k in 0..3 {
            fluid[d.idx(4, 4, k)] = 0;
        }
        f[d.idx(5, 4, 1)] = 500.0;
        f[d.idx(0, 0, 0)] = 100.0;
        let bg = vec![0.0f32; d.nz + 2];
        let total = |f: &[f32]| -> f64 {
            (0..d.nz)
                .flat_map(|k| (0..d.ny).flat_map(move |j| (0..d.nx).map(move |i| (i, j, k))))
                .filter(|&(i, j, k)| fluid[d.idx(i, j, k)] == 1)
                .map(|(i, j, k)| f[d.idx(i, j, k)] as f64)
                .sum()
        };
        let t0 = total(&f);
        let mut tmp = Vec::new();
        // A varying viscosity: the fluxes stay antisymmetric.
        let nuv: Vec<f32> = (0..d.len()).map(|i| 1.0 + (i % 7) as f32).collect();
        for _ in 0..5 {
            let it = iterations(0.4 * 7.0, 6, 1e-2 / (1.0 + 6.0 * 0.4 * 7.0));
            diffuse_conservative(
                d,
                0.4,
                &nuv,
                None,
                true,
                it,
                Some(&fluid),
                &bg,
                &mut f,
                &mut tmp,
            );
        }
        assert!((total(&f) - t0).abs() < 1e-3, "{} {}", total(&f), t0);
        assert_eq!(f[d.idx(4, 4, 1)], 0.0, "solid cells are untouched");
        assert!(f[d.idx(5, 4, 1)] < 400.0 && f[d.idx(6, 4, 1)] > 1.0);
    }
}

/// Face diffusion numbers of [`diffuse_conservative_fields`]: `face[0][c]`, `face[1][c]`,
/// `face[2][c]` on the west, south and bottom face of padded cell `c`, alpha_f = scale
/// (nu_c + nu_nb) / 2 on open faces and 0 on closed ones (the domain's edges, terrain, and the
/// y-faces in the 2-D case); `face[3][c]` = 1 / (1 + sum of the cell's six alpha_f). Computed
/// once per step and shared by every field and every iteration.
pub fn face_coefficients(
    d: Dims3,
    scale: f32,
    nu: &[f32],
    fluid: Option<&[u8]>,
    use_y: bool,
    face: &mut [Vec<f32>; 4],
) {
    let (sy, sz) = (d.sy(), d.sz());
    let half = 0.5 * scale;
    for f in face.iter_mut() {
        f.resize(d.len(), 0.0);
    }
    let nx = d.nx;
    {
        let [fw, fs, fb, _] = face;
        let layers = layers_mut(vec![&mut fw[..], &mut fs[..], &mut fb[..]], sz);
        layers.into_par_iter().enumerate().for_each(|(pk, mut l)| {
            for o in l.iter_mut() {
                o.fill(0.0);
            }
            if pk < 1 || pk > d.nz {
                return;
            }
            let base = pk * sz;
            // Row by row: alpha_f = scale (nu_c + nu_nb) / 2 where the face is open.
            let open = |o: &mut [f32], c0: usize, step: usize| {
                let n = o.len();
                let (a, b) = (&nu[c0..c0 + n], &nu[c0 - step..c0 - step + n]);
                match fluid {
                    None => {
                        for q in 0..n {
                            o[q] = half * (a[q] + b[q]);
                        }
                    }
                    Some(fl) => {
                        let (fa, fb) = (&fl[c0..c0 + n], &fl[c0 - step..c0 - step + n]);
                        for q in 0..n {
                            let v = half * (a[q] + b[q]);
                            o[q] = if fa[q] == 1 && fb[q] == 1 { v } else { 0.0 };
                        }
                    }
                }
            };
            for pj in 1..d.ny + 1 {
                let r = pj * sy + 1;
                let c0 = base + r;
                // West faces: the domain's west edge (pi = 1) stays closed.
                open(&mut l[0][r + 1..r + nx], c0 + 1, 1);
                if use_y && pj > 1 {
                    open(&mut l[1][r..r + nx], c0, sy);
                }
                if pk > 1 {
                    open(&mut l[2][r..r + nx], c0, sz);
                }
            }
        });
    }
    let [fw, fs, fb, rd] = face;
    let (fw, fs, fb) = (&*fw, &*fs, &*fb);
    rd.par_chunks_mut(sz).enumerate().for_each(|(pk, o)| {
        o.fill(1.0);
        if pk < 1 || pk > d.nz {
            return;
        }
        let base = pk * sz;
        for pj in 1..d.ny + 1 {
            let r = pj * sy + 1;
            let c0 = base + r;
            let (aw, ae) = (&fw[c0..c0 + nx], &fw[c0 + 1..c0 + 1 + nx]);
            let (a_s, an) = (&fs[c0..c0 + nx], &fs[c0 + sy..c0 + sy + nx]);
            let (ad, au) = (&fb[c0..c0 + nx], &fb[c0 + sz..c0 + sz + nx]);
            let or = &mut o[r..r + nx];
            for q in 0..nx {
                let n = aw[q] + ae[q] + a_s[q] + an[q] + ad[q] + au[q];
                or[q] = 1.0 / (1.0 + n);
            }
        }
    });
}

/// One row of the flux-form result: out += the sum over the open faces of
/// alpha_f ((x_nb - bg_nb) minus (x_c - bg_c)). `a` = west, east, south, north, lower and upper
/// face numbers; `x` = the cell, then its neighbours in the same order; `g` = the layer's, the
/// lower and the upper background.
#[inline(never)]
fn flux_form_row(a: [&[f32]; 6], x: [&[f32]; 7], g: [f32; 3], out: &mut [f32]) {
    let n = out.len();
    let [aw, ae, a_s, an, ad, au] = a.map(|v| &v[..n]);
    let [xc, xw, xe, xs, xn, xb, xa] = x.map(|v| &v[..n]);
    let [gc, gd, gu] = g;
    for q in 0..n {
        let dc = xc[q] - gc;
        let s = aw[q] * (xw[q] - gc - dc)
            + ae[q] * (xe[q] - gc - dc)
            + a_s[q] * (xs[q] - gc - dc)
            + an[q] * (xn[q] - gc - dc)
            + ad[q] * (xb[q] - gd - dc)
            + au[q] * (xa[q] - gu - dc);
        out[q] += s;
    }
}

/// One row of a conservative red-black half-sweep: from the face numbers `a` (west, east,
/// south, north, below, above, and the reciprocal diagonal) and the neighbours `x` (same order,
/// then the right-hand side), the Gauss-Seidel value of each cell where `mask` is 1, written
/// into `out`; the other cells take `keep` (the row's old values).
#[inline(never)]
fn gs_row(
    a: [&[f32]; 7],
    x: [&[f32]; 7],
    g: [f32; 3],
    mask: &[f32],
    keep: &[f32],
    out: &mut [f32],
) {
    let n = out.len();
    let [aw, ae, a_s, an, ad, au, rd] = a.map(|v| &v[..n]);
    let [xw, xe, xs, xn, xb, xa, x0] = x.map(|v| &v[..n]);
    let (mask, keep) = (&mask[..n], &keep[..n]);
    let [gc, gd, gu] = g;
    for q in 0..n {
        let s = aw[q] * (xw[q] - gc)
            + ae[q] * (xe[q] - gc)
            + a_s[q] * (xs[q] - gc)
            + an[q] * (xn[q] - gc)
            + ad[q] * (xb[q] - gd)
            + au[q] * (xa[q] - gu);
        let t = gc + (x0[q] - gc + s) * rd[q];
        out[q] = if mask[q] > 0.0 { t } else { keep[q] };
    }
}

/// A block of rows of several fields ([`row_block_rows`]): its first padded row, one past its
/// last, and per field its rows of every layer.
type FieldBlock<'a> = (usize, usize, Vec<Vec<&'a mut [f32]>>);

/// The fields' rows in the blocks of [`sweep_block_rows`], regrouped block by block.
fn field_row_blocks<'a>(
    fields: impl Iterator<Item = &'a mut [f32]>,
    d: Dims3,
) -> Vec<FieldBlock<'a>> {
    let mut blocks: Vec<FieldBlock<'a>> = Vec::new();
    for f in fields {
        for (b, (j0, j1, rows)) in row_block_rows(f, d, sweep_block_rows(d.ny))
            .into_iter()
            .enumerate()
        {
            if blocks.len() <= b {
                blocks.push((j0, j1, Vec::new()));
            }
            blocks[b].2.push(rows);
        }
    }
    blocks
}

/// [`diffuse_conservative`] for several fields at once with the face coefficients of
/// [`face_coefficients`] (`face`): the red-black iterations run on one iterate per field in
/// `tmp` (the first half-sweep reads the field and writes the whole iterate; the others run in
/// place: a half-sweep updates the blocks of rows of one parity, [`row_blocks`], in parallel
/// while the others are only read, each block walking its layers in order; a cell of the
/// sweep's colour reads only cells of the other colour, so the result is that of a sequential
/// sweep whatever the thread count), and the flux-form result is written into the fields.
/// `bg[f]` is field f's ambient profile; `active` as in [`diffuse_conservative`]. `tmp` holds
/// one scratch array per field.
#[allow(clippy::too_many_arguments)] // reason: see `half_sweep`.
pub fn diffuse_conservative_fields(
    d: Dims3,
    face: &[Vec<f32>; 4],
    active: Option<&[bool]>,
    iters: usize,
    bg: &[&[f32]],
    fields: &mut [&mut Vec<f32>],
    tmp: &mut Vec<Vec<f32>>,
) {
    if iters == 0 || fields.is_empty() {
        return;
    }
    let nf = fields.len();
    while tmp.len() < nf {
        tmp.push(d.zeros());
    }
    let xs = &mut tmp[..nf];
    for t in xs.iter_mut() {
        t.resize(d.len(), 0.0);
    }
    let (sy, sz) = (d.sy(), d.sz());
    let [fw, fs, fb, rd] = face;
    let on = |pk: usize| pk >= 1 && pk <= d.nz && active.is_none_or(|a| a[pk]);
    let x0: Vec<&[f32]> = fields.iter().map(|f| f.as_slice()).collect();
    let nx = d.nx;
    // Which cells of a row the half-sweep writes: mask[first][q] = 1 for q = first, first + 2, ...
    let masks = crate::grid::colour_masks(nx);
    // The first half-sweep straight from the fields into the iterates (every value it reads is
    // still the field's own, so no copy of the fields is made first): the Gauss-Seidel value
    // in the cells of colour 0 of the active layers, the field's value everywhere else.
    {
        let blocks = field_row_blocks(xs.iter_mut().map(|x| x.as_mut_slice()), d);
        blocks.into_par_iter().for_each(|(j0, j1, mut rows_f)| {
            for pk in 0..d.nz + 2 {
                let base = pk * sz;
                for (f, rows) in rows_f.iter_mut().enumerate() {
                    let (o, x) = (&mut rows[pk], x0[f]);
                    if !on(pk) {
                        o.copy_from_slice(&x[base + j0 * sy..base + j1 * sy]);
                        continue;
                    }
                    let (gc, gd, gu) = (bg[f][pk], bg[f][pk - 1], bg[f][pk + 1]);
                    for pj in j0..j1 {
                        let (lr, c) = ((pj - j0) * sy, base + pj * sy);
                        o[lr] = x[c];
                        o[lr + nx + 1] = x[c + nx + 1];
                        let c0 = c + 1;
                        let [aw, ae, a_s, an, ad, au] =
                            crate::grid::face_lines([fw, fs, fb], c0, sy, sz, nx);
                        let [xc, xw, xe, xs_, xn, xb, xa] =
                            crate::grid::stencil_lines(x, c0, sy, sz, nx);
                        gs_row(
                            [aw, ae, a_s, an, ad, au, &rd[c0..c0 + nx]],
                            [xw, xe, xs_, xn, xb, xa, xc],
                            [gc, gd, gu],
                            &masks[(1 + pj + pk) % 2][..nx],
                            xc,
                            &mut o[lr + 1..lr + 1 + nx],
                        );
                    }
                }
            }
        });
        // The ghost rows, in no block.
        for (t, x) in xs.iter_mut().zip(&x0) {
            for pk in 0..d.nz + 2 {
                for pj in [0, d.ny + 1] {
                    let c = pk * sz + pj * sy;
                    t[c..c + sy].copy_from_slice(&x[c..c + sy]);
                }
            }
        }
    }
    for it in 0..iters {
        for colour in 0..2 {
            if it == 0 && colour == 0 {
                continue;
            }
            for parity in 0..2 {
                // Blocks of rows of this parity, every field's: `blocks[b][field]`.
                let mut blocks: Vec<Vec<RowBlock>> = Vec::new();
                for x in xs.iter_mut() {
                    for (b, blk) in row_blocks(x, d, sweep_block_rows(d.ny), parity)
                        .into_iter()
                        .enumerate()
                    {
                        if blocks.len() <= b {
                            blocks.push(Vec::with_capacity(nf));
                        }
                        blocks[b].push(blk);
                    }
                }
                blocks.into_par_iter().for_each(|mut blks| {
                    let (j0, j1) = (blks[0].j0, blks[0].j1);
                    let mut own = vec![0.0f32; nx + 2];
                    // Layer by layer (the layers above and below a row were read for the layer
                    // before), field by field within a layer (the block's coefficient rows stay
                    // in cache across the fields), row by row within the field.
                    for pk in 1..d.nz + 1 {
                        if !on(pk) {
                            continue;
                        }
                        let base = pk * sz;
                        for (f, blk) in blks.iter_mut().enumerate() {
                            let (gc, gd, gu) = (bg[f][pk], bg[f][pk - 1], bg[f][pk + 1]);
                            let (lo, hi) = blk.rows.split_at_mut(pk);
                            let (cur, hi) = hi.split_at_mut(1);
                            let (xl, below, above) = (&mut *cur[0], &*lo[pk - 1], &*hi[0]);
                            for pj in j0..j1 {
                                // The first cell of the row with this colour, as an
                                // offset from pi = 1.
                                let mask = &masks[(1 + pj + pk + colour) % 2][..nx];
                                let lr = (pj - j0) * sy + 1;
                                let c0 = base + pj * sy + 1;
                                let (aw, ae) = (&fw[c0..c0 + nx], &fw[c0 + 1..c0 + 1 + nx]);
                                let (a_s, an) = (&fs[c0..c0 + nx], &fs[c0 + sy..c0 + sy + nx]);
                                let (ad, au) = (&fb[c0..c0 + nx], &fb[c0 + sz..c0 + sz + nx]);
                                let rdr = &rd[c0..c0 + nx];
                                // A cell of this colour reads only cells of the other
                                // colour: the row's old values from a copy, its
                                // neighbours in place.
                                own.copy_from_slice(&xl[lr - 1..lr + 1 + nx]);
                                let (xw, xe) = (&own[..nx], &own[2..nx + 2]);
                                let (before, rest) = xl.split_at_mut(lr);
                                let (xr, after) = rest.split_at_mut(nx);
                                let xs_ = if pj > j0 {
                                    &before[lr - sy..lr - sy + nx]
                                } else {
                                    &blk.south[pk][1..1 + nx]
                                };
                                let xn = if pj + 1 < j1 {
                                    &after[sy - nx..sy]
                                } else {
                                    &blk.north[pk][1..1 + nx]
                                };
                                let (xb, xa) = (&below[lr..lr + nx], &above[lr..lr + nx]);
                                let x0r = &x0[f][c0..c0 + nx];
                                gs_row(
                                    [aw, ae, a_s, an, ad, au, rdr],
                                    [xw, xe, xs_, xn, xb, xa, x0r],
                                    [gc, gd, gu],
                                    mask,
                                    &own[1..nx + 1],
                                    xr,
                                );
                            }
                        }
                    }
                });
            }
        }
    }
    drop(x0);
    // Flux form: x = x0 + sum_open(alpha_f ((x*_nb - bg_nb) - (x*_c - bg_c))), in place, over
    // blocks of rows through all layers (as the half-sweeps: each layer of the iterate read
    // once, not again by the layers above and below).
    let xs: Vec<&[f32]> = xs.iter().map(|v| v.as_slice()).collect();
    let blocks = field_row_blocks(fields.iter_mut().map(|f| f.as_mut_slice()), d);
    blocks.into_par_iter().for_each(|(j0, j1, mut fb_rows)| {
        for pk in 1..d.nz + 1 {
            if !on(pk) {
                continue;
            }
            let base = pk * sz;
            for (f, rows) in fb_rows.iter_mut().enumerate() {
                let x = xs[f];
                let (gc, gd, gu) = (bg[f][pk], bg[f][pk - 1], bg[f][pk + 1]);
                let o = &mut rows[pk];
                for pj in j0..j1 {
                    let lr = (pj - j0) * sy + 1;
                    let c0 = base + pj * sy + 1;
                    flux_form_row(
                        crate::grid::face_lines([fw, fs, fb], c0, sy, sz, nx),
                        crate::grid::stencil_lines(x, c0, sy, sz, nx),
                        [gc, gd, gu],
                        &mut o[lr..lr + nx],
                    );
                }
            }
        }
    });
}

#[cfg(test)]
mod fused_tests {
    use super::*;

    #[test]
    fn fused_diffusion_matches_the_single_field_version_and_conserves() {
        let d = Dims3::new(10, 9, 8);
        let mut fluid = vec![1u8; d.len()];
        for f in &mut fluid[..d.sz()] {
            *f = 0;
        }
        for k in 0..3 {
            fluid[d.idx(4, 4, k)] = 0;
        }
        let nuv: Vec<f32> = (0..d.len()).map(|i| 1.0 + (i % 7) as f32).collect();
        let bg: Vec<f32> = (0..d.nz + 2).map(|k| 300.0 + k as f32).collect();
        let mut a = d.zeros();
        for (pk, ch) in a.chunks_mut(d.sz()).enumerate() {
            ch.fill(bg[pk]);
        }
        a[d.idx(5, 4, 1)] += 500.0;
        a[d.idx(2, 7, 5)] -= 40.0;
        let mut b = a.clone();
        b[d.idx(7, 1, 3)] += 9.0;
        let (mut a1, mut b1) = (a.clone(), b.clone());
        let it = 4;
        let mut tmp = Vec::new();
        for f in [&mut a1, &mut b1] {
            diffuse_conservative(d, 0.3, &nuv, None, true, it, Some(&fluid), &bg, f, &mut tmp);
        }
        let mut face: [Vec<f32>; 4] = Default::default();
        face_coefficients(d, 0.3, &nuv, Some(&fluid), true, &mut face);
        let (mut a2, mut b2) = (a.clone(), b.clone());
        diffuse_conservative_fields(
            d,
            &face,
            None,
            it,
            &[&bg, &bg],
            &mut [&mut a2, &mut b2],
            &mut tmp,
        );
        let total = |f: &[f32]| -> f64 {
            (0..d.nz)
                .flat_map(|k| (0..d.ny).flat_map(move |j| (0..d.nx).map(move |i| (i, j, k))))
                .filter(|&(i, j, k)| fluid[d.idx(i, j, k)] == 1)
                .map(|(i, j, k)| f[d.idx(i, j, k)] as f64)
                .sum()
        };
        for (x0, x1, x2) in [(&a, &a1, &a2), (&b, &b1, &b2)] {
            assert!(
                (total(x2) - total(x0)).abs() < 2e-2,
                "{} {}",
                total(x2),
                total(x0)
            );
            for c in 0..d.len() {
                assert!((x1[c] - x2[c]).abs() < 1e-3, "{c}: {} {}", x1[c], x2[c]);
            }
        }
        assert!(a2[d.idx(6, 4, 1)] > bg[2] + 1.0, "it spread");
    }
}
