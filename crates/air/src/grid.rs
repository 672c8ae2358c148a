//! Small helpers shared by the kernels: where each staggered field's samples sit, trilinear
//! interpolation, and splitting several fields into z-layers for rayon.
//!
//! Positions are in cell units from the domain's south-west floor corner: interior cell
//! (i, j, k) has its centre at (i + 0.5, j + 0.5, k + 0.5). Padded index p of a field with offset
//! `off` sits at `p + off`.

use airattack_core::Dims3;

/// Offset of cell-centred fields (temperature, gases).
pub const CENTRE: [f32; 3] = [-0.5, -0.5, -0.5];
/// Offset of x-velocities (west faces).
pub const U_FACE: [f32; 3] = [-1.0, -0.5, -0.5];
/// Offset of y-velocities (south faces).
pub const V_FACE: [f32; 3] = [-0.5, -1.0, -0.5];
/// Offset of z-velocities (bottom faces).
pub const W_FACE: [f32; 3] = [-0.5, -0.5, -1.0];

/// Courant number below which a back-trace is a single Euler step (see [`Vel::trace_from`]).
pub const EULER_COURANT: f32 = 0.5;

/// Inclusive padded-index ranges a kernel updates, per axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Range3 {
    /// Lowest padded index per axis.
    pub lo: [usize; 3],
    /// Highest padded index per axis.
    pub hi: [usize; 3],
}

impl Range3 {
    /// The interior cells.
    pub fn interior(d: Dims3) -> Self {
        Self {
            lo: [1, 1, 1],
            hi: [d.nx, d.ny, d.nz],
        }
    }

    /// True when padded (pi, pj) is inside the x-y part of the range.
    #[inline(always)]
    pub fn has_xy(&self, pi: usize, pj: usize) -> bool {
        pi >= self.lo[0] && pi <= self.hi[0] && pj >= self.lo[1] && pj <= self.hi[1]
    }

    /// True when layer pk is inside the range.
    #[inline(always)]
    pub fn has_z(&self, pk: usize) -> bool {
        pk >= self.lo[2] && pk <= self.hi[2]
    }
}

/// Continuous padded index, lower corner and weight along one axis, clamped into the array.
#[inline(always)]
pub(crate) fn axis(x: f32, off: f32, n: usize) -> (usize, f32) {
    // As `clamp(0, n + 1)` (a NaN stays NaN) without its check that the bounds are ordered,
    // and in 32-bit integers (the grid has fewer than 2^31 cells along an axis), whose
    // conversions to and from f32 are single instructions.
    let n = n as i32;
    let hi = (n + 1) as f32;
    let q = x - off;
    let q = if q < 0.0 {
        0.0
    } else if q > hi {
        hi
    } else {
        q
    };
    let i0 = (q as i32).min(n);
    (i0 as usize, q - i0 as f32)
}

/// The eight values of the trilinear stencil with lower corner `c`, as four x-pairs.
#[inline(always)]
fn corners(f: &[f32], sy: usize, sz: usize, c: usize) -> [f32; 8] {
    let r0 = &f[c..c + 2];
    let r1 = &f[c + sy..c + sy + 2];
    let r2 = &f[c + sz..c + sz + 2];
    let r3 = &f[c + sz + sy..c + sz + sy + 2];
    [r0[0], r0[1], r1[0], r1[1], r2[0], r2[1], r3[0], r3[1]]
}

/// Trilinear interpolation of `f` (offset `off`) at position `x` (cell units); positions
/// outside the padded array are clamped onto its edge.
#[inline(always)]
pub fn interp(f: &[f32], d: Dims3, off: [f32; 3], x: [f32; 3]) -> f32 {
    let (i0, tx) = axis(x[0], off[0], d.nx);
    let (j0, ty) = axis(x[1], off[1], d.ny);
    let (k0, tz) = axis(x[2], off[2], d.nz);
    let (sy, sz) = (d.sy(), d.sz());
    let c = k0 * sz + j0 * sy + i0;
    let v = corners(f, sy, sz, c);
    let lerp = |a: f32, b: f32, t: f32| a + t * (b - a);
    lerp(
        lerp(lerp(v[0], v[1], tx), lerp(v[2], v[3], tx), ty),
        lerp(lerp(v[4], v[5], tx), lerp(v[6], v[7], tx), ty),
        tz,
    )
}

/// As [`interp`], also returning the least and greatest of the eight values used.
#[inline(always)]
pub fn interp_minmax(f: &[f32], d: Dims3, off: [f32; 3], x: [f32; 3]) -> (f32, f32, f32) {
    let (i0, tx) = axis(x[0], off[0], d.nx);
    let (j0, ty) = axis(x[1], off[1], d.ny);
    let (k0, tz) = axis(x[2], off[2], d.nz);
    let (sy, sz) = (d.sy(), d.sz());
    let c = k0 * sz + j0 * sy + i0;
    let v = corners(f, sy, sz, c);
    let lerp = |a: f32, b: f32, t: f32| a + t * (b - a);
    let val = lerp(
        lerp(lerp(v[0], v[1], tx), lerp(v[2], v[3], tx), ty),
        lerp(lerp(v[4], v[5], tx), lerp(v[6], v[7], tx), ty),
        tz,
    );
    // Plain comparisons (not f32::min/max, whose NaN handling costs several instructions per
    // value); a NaN among the values makes the result NaN, which the kernels report.
    let mut lo = v[0];
    let mut hi = v[0];
    for &x in &v[1..] {
        if x < lo {
            lo = x;
        }
        if x > hi {
            hi = x;
        }
    }
    (val, lo, hi)
}

/// The three staggered velocity components of a flow field, borrowed.
#[derive(Clone, Copy)]
pub struct Vel<'a> {
    /// x-velocity on west faces.
    pub u: &'a [f32],
    /// y-velocity on south faces.
    pub v: &'a [f32],
    /// z-velocity on bottom faces.
    pub w: &'a [f32],
    /// False in the 2-D case, where v is zero and is not read.
    pub has_v: bool,
}

impl Vel<'_> {
    /// Velocity at position `x` (cell units), m/s.
    #[inline(always)]
    pub fn at(&self, d: Dims3, x: [f32; 3]) -> [f32; 3] {
        let v = if self.has_v {
            interp(self.v, d, V_FACE, x)
        } else {
            0.0
        };
        [
            interp(self.u, d, U_FACE, x),
            v,
            interp(self.w, d, W_FACE, x),
        ]
    }

    /// Velocity at padded sample `c` of a field with offset `off` (one of [`CENTRE`],
    /// [`U_FACE`], [`V_FACE`], [`W_FACE`]): the means of the neighbouring faces, which is what
    /// trilinear interpolation gives there, at a fraction of its cost.
    #[inline(always)]
    pub fn at_sample(&self, d: Dims3, off: [f32; 3], c: usize) -> [f32; 3] {
        let (sy, sz) = (d.sy(), d.sz());
        let (u, v, w) = (self.u, self.v, self.w);
        let q = |f: &[f32], a: usize, b: usize| 0.25 * (f[c - a] + f[c - a + b] + f[c] + f[c + b]);
        let hv = self.has_v;
        if off == U_FACE {
            [u[c], if hv { q(v, 1, sy) } else { 0.0 }, q(w, 1, sz)]
        } else if off == V_FACE {
            [q(u, sy, 1), if hv { v[c] } else { 0.0 }, q(w, sy, sz)]
        } else if off == W_FACE {
            [q(u, sz, 1), if hv { q(v, sz, sy) } else { 0.0 }, w[c]]
        } else {
            debug_assert_eq!(off, CENTRE);
            [
                0.5 * (u[c] + u[c + 1]),
                if hv { 0.5 * (v[c] + v[c + sy]) } else { 0.0 },
                0.5 * (w[c] + w[c + sz]),
            ]
        }
    }

    /// As [`Vel::trace`] from a grid sample whose velocity `v0` is already known. Where the
    /// parcel moves less than [`EULER_COURANT`] of a cell in the step the trace is a single
    /// Euler step (its error, dt^2 |u . grad u| / 2, is then a small fraction of the cell, below
    /// the interpolation's); farther it takes the midpoint rule.
    #[inline(always)]
    pub fn trace_from(&self, d: Dims3, x: [f32; 3], v0: [f32; 3], s: f32) -> [f32; 3] {
        let big = |a: f32, b: f32| if a > b { a } else { b };
        let c = s.abs() * big(big(v0[0].abs(), v0[1].abs()), v0[2].abs());
        if c < EULER_COURANT {
            return [x[0] - s * v0[0], x[1] - s * v0[1], x[2] - s * v0[2]];
        }
        let mid = [
            x[0] - 0.5 * s * v0[0],
            x[1] - 0.5 * s * v0[1],
            x[2] - 0.5 * s * v0[2],
        ];
        let v1 = self.at(d, mid);
        [x[0] - s * v1[0], x[1] - s * v1[1], x[2] - s * v1[2]]
    }

    /// Departure point of a parcel at `x` traced back over a step, `s` = dt / a (times a
    /// velocity factor): the midpoint (second-order Runge-Kutta) trace. A negative `s` traces
    /// forward.
    #[inline(always)]
    pub fn trace(&self, d: Dims3, x: [f32; 3], s: f32) -> [f32; 3] {
        let v0 = self.at(d, x);
        let mid = [
            x[0] - 0.5 * s * v0[0],
            x[1] - 0.5 * s * v0[1],
            x[2] - 0.5 * s * v0[2],
        ];
        let v1 = self.at(d, mid);
        [x[0] - s * v1[0], x[1] - s * v1[1], x[2] - s * v1[2]]
    }
}

/// The `n` values of `f` from index `c0 + o` on: one line of a stencil, as a slice, so that
/// loops over a row need no bounds checks and vectorise.
#[inline(always)]
pub fn line(f: &[f32], c0: usize, o: isize, n: usize) -> &[f32] {
    let a = c0.wrapping_add_signed(o);
    &f[a..a + n]
}

/// The `n`-long lines of a 7-point stencil around the line from padded `c0` on: the line
/// itself, then its west, east, south, north, lower and upper neighbours.
#[inline(always)]
pub fn stencil_lines(f: &[f32], c0: usize, sy: usize, sz: usize, n: usize) -> [&[f32]; 7] {
    let (sy, sz) = (sy as isize, sz as isize);
    [0, -1, 1, -sy, sy, -sz, sz].map(|o| line(f, c0, o, n))
}

/// The `n`-long lines of the six face arrays around the cells from padded `c0` on, west, east,
/// south, north, lower and upper, from the arrays `fx`, `fy`, `fz` of each cell's west, south
/// and lower face.
#[inline(always)]
pub fn face_lines(
    [fx, fy, fz]: [&[f32]; 3],
    c0: usize,
    sy: usize,
    sz: usize,
    n: usize,
) -> [&[f32]; 6] {
    let (sy, sz) = (sy as isize, sz as isize);
    [
        line(fx, c0, 0, n),
        line(fx, c0, 1, n),
        line(fy, c0, 0, n),
        line(fy, c0, sy, n),
        line(fz, c0, 0, n),
        line(fz, c0, sz, n),
    ]
}

/// o = (a + b) / 2 over a line.
#[inline(never)]
pub fn mean2(a: &[f32], b: &[f32], o: &mut [f32]) {
    let n = o.len();
    let (a, b) = (&a[..n], &b[..n]);
    for q in 0..n {
        o[q] = 0.5 * (a[q] + b[q]);
    }
}

/// The cells of a row of `n` that a red-black half-sweep writes, as select masks:
/// `masks[first][q]` = 1 for q = first, first + 2, ..., else 0.
pub fn colour_masks(n: usize) -> [Vec<f32>; 2] {
    [0, 1].map(|first| {
        (0..n)
            .map(|q| if q % 2 == first { 1.0 } else { 0.0 })
            .collect()
    })
}

/// A row kernel's finiteness probe: OR `nonfinite_bits(v)` over the row's values into a u32,
/// then [`all_finite`] tells whether every value was finite. Bit 31 of the result is set
/// exactly when v's exponent is all ones (an infinity or a NaN). An integer OR reduction
/// vectorises into three integer operations a lane, where `ok &= v.is_finite()` packs a
/// compare mask into booleans lane by lane.
#[inline(always)]
pub fn nonfinite_bits(v: f32) -> u32 {
    (v.to_bits() & 0x7f80_0000) + 0x0080_0000
}

/// True when no value ORed into `acc` by [`nonfinite_bits`] was an infinity or a NaN.
#[inline(always)]
pub fn all_finite(acc: u32) -> bool {
    acc & 0x8000_0000 == 0
}

/// The largest |x| of a field (parallel over chunks; a maximum does not depend on the order,
/// so neither does the result; a NaN is passed over, as `f32::max` does).
pub fn max_abs(f: &[f32]) -> f32 {
    use rayon::prelude::*;
    f.par_chunks(1 << 15)
        .map(max_abs_chunk)
        .reduce(|| 0.0, |a, b| if b > a { b } else { a })
}

/// The largest |x| of a chunk, in eight interleaved lanes so that it vectorises.
#[inline(never)]
pub fn max_abs_chunk(f: &[f32]) -> f32 {
    const L: usize = 8;
    let mut m = [0.0f32; L];
    let c = f.chunks_exact(L);
    for &a in c.remainder() {
        let a = a.abs();
        m[0] = if a > m[0] { a } else { m[0] };
    }
    for c in c {
        for k in 0..L {
            let a = c[k].abs();
            m[k] = if a > m[k] { a } else { m[k] };
        }
    }
    m.iter()
        .fold(0.0f32, |acc, &v| if v > acc { v } else { acc })
}

/// Rows per block of the red-black half-sweeps' parallel split ([`row_blocks`]) and of the
/// passes that walk the same blocks, for `ny` rows: four blocks per thread (two in each
/// parity's phase), at most 56 rows (8 blocks of the benchmark's 448 rows on 2 threads; the 2
/// rows around a block that it reads from its neighbours then add under 4 % to its reads) and
/// at least 4. The split does not change any result.
pub fn sweep_block_rows(ny: usize) -> usize {
    ny.div_ceil(4 * rayon::current_num_threads().max(1))
        .clamp(4, 56)
}

/// One block of rows of a padded field for an in-place red-black half-sweep over row blocks
/// (see [`row_blocks`]): the block's rows of every layer, writable, and the rows just outside
/// it, read only.
pub struct RowBlock<'a> {
    /// First padded row of the block (>= 1).
    pub j0: usize,
    /// One past the block's last padded row (<= ny + 1).
    pub j1: usize,
    /// Per padded layer pk: rows j0..j1 of the layer; padded cell (pi, pj) at
    /// `(pj - j0) * sy + pi`.
    pub rows: Vec<&'a mut [f32]>,
    /// Per padded layer: row j0 - 1 (the block below's last row, or the ghost row).
    pub south: Vec<&'a [f32]>,
    /// Per padded layer: row j1 (the block above's first row, or the ghost row).
    pub north: Vec<&'a [f32]>,
}

/// Split a padded field's interior rows (pj = 1..=ny) into blocks of `rows` rows and return
/// those of parity `parity` (block b with b % 2 == parity), each with the rows around it read
/// only from the blocks of the other parity and the ghost rows. A red-black half-sweep writes
/// only its colour and reads only the other, so updating the blocks of one parity in parallel
/// and then the others gives a sequential sweep's result, and a block walks its layers in
/// order, so the layers above and below a row are still in cache when it is updated.
pub fn row_blocks<'a>(f: &'a mut [f32], d: Dims3, rows: usize, parity: usize) -> Vec<RowBlock<'a>> {
    let (sy, sz) = (d.sy(), d.sz());
    debug_assert!(rows >= 1 && f.len() % sz == 0);
    let nl = f.len() / sz;
    let bounds: Vec<(usize, usize)> = (1..=d.ny)
        .step_by(rows.max(1))
        .map(|j0| (j0, (j0 + rows).min(d.ny + 1)))
        .collect();
    let mut out: Vec<RowBlock<'a>> = bounds
        .iter()
        .enumerate()
        .filter(|(b, _)| b % 2 == parity)
        .map(|(_, &(j0, j1))| RowBlock {
            j0,
            j1,
            rows: Vec::with_capacity(nl),
            south: Vec::with_capacity(nl),
            north: Vec::with_capacity(nl),
        })
        .collect();
    for layer in f.chunks_mut(sz) {
        let (g0, mut rest) = layer.split_at_mut(sy);
        // The last row of the block below the next one, and the block of ours waiting for
        // the row above it.
        let mut below: &'a [f32] = g0;
        let mut pending: Option<usize> = None;
        let mut mine = 0;
        for (b, &(j0, j1)) in bounds.iter().enumerate() {
            let (seg, r) = std::mem::take(&mut rest).split_at_mut((j1 - j0) * sy);
            rest = r;
            if b % 2 == parity {
                out[mine].south.push(below);
                out[mine].rows.push(seg);
                pending = Some(mine);
                mine += 1;
            } else {
                let seg: &'a [f32] = seg;
                if let Some(m) = pending.take() {
                    out[m].north.push(&seg[..sy]);
                }
                below = &seg[seg.len() - sy..];
            }
        }
        if let Some(m) = pending {
            out[m].north.push(&rest[..sy]);
        }
    }
    out
}

/// Split a padded field's interior rows (pj = 1..=ny) into blocks of `rows` rows through all
/// layers, for a pass that writes each cell from other arrays only: per block its first padded
/// row j0, one past its last, and per padded layer the block's rows (padded cell (pi, pj) at
/// `(pj - j0) * sy + pi`). A block walks its layers in order, so stencils reaching the layers
/// above and below read them from cache. The ghost rows are in no block.
pub fn row_block_rows<'a>(
    f: &'a mut [f32],
    d: Dims3,
    rows: usize,
) -> Vec<(usize, usize, Vec<&'a mut [f32]>)> {
    let (sy, sz) = (d.sy(), d.sz());
    let bounds: Vec<(usize, usize)> = (1..=d.ny)
        .step_by(rows.max(1))
        .map(|j0| (j0, (j0 + rows).min(d.ny + 1)))
        .collect();
    let mut out: Vec<(usize, usize, Vec<&'a mut [f32]>)> = bounds
        .iter()
        .map(|&(j0, j1)| (j0, j1, Vec::with_capacity(f.len() / sz)))
        .collect();
    for layer in f.chunks_mut(sz) {
        let mut rest = &mut layer[sy..];
        for (b, &(j0, j1)) in bounds.iter().enumerate() {
            let (seg, r) = std::mem::take(&mut rest).split_at_mut((j1 - j0) * sy);
            rest = r;
            out[b].2.push(seg);
        }
    }
    out
}

/// Split each field into its z-layers and regroup them layer by layer, so one rayon task can
/// write layer pk of every field: `result[pk][field]`.
pub fn layers_mut<'a>(fields: Vec<&'a mut [f32]>, sz: usize) -> Vec<Vec<&'a mut [f32]>> {
    let nl = fields.first().map_or(0, |f| f.len() / sz);
    let mut out: Vec<Vec<&'a mut [f32]>> =
        (0..nl).map(|_| Vec::with_capacity(fields.len())).collect();
    for f in fields {
        debug_assert_eq!(f.len(), nl * sz);
        for (pk, ch) in f.chunks_mut(sz).enumerate() {
            out[pk].push(ch);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_reproduces_linear_fields_exactly_inside_and_clamps_outside() {
        let d = Dims3::new(5, 4, 3);
        let mut f = d.zeros();
        for pk in 0..d.nz + 2 {
            for pj in 0..d.ny + 2 {
                for pi in 0..d.nx + 2 {
                    // The value at the sample's position for the u-face stagger.
                    let (x, y, z) = (pi as f32 - 1.0, pj as f32 - 0.5, pk as f32 - 0.5);
                    f[d.pidx(pi, pj, pk)] = 2.0 * x - y + 0.5 * z;
                }
            }
        }
        let x = [2.3, 1.7, 1.2];
        let want = 2.0 * 2.3 - 1.7 + 0.5 * 1.2;
        assert!((interp(&f, d, U_FACE, x) - want).abs() < 1e-5);
        let (v, lo, hi) = interp_minmax(&f, d, U_FACE, x);
        assert!((v - want).abs() < 1e-5 && lo <= v && v <= hi);
        // Far outside: clamped to the array edge, still finite.
        assert!(interp(&f, d, U_FACE, [-40.0, 99.0, 1e9]).is_finite());
        assert_eq!(interp(&f, d, U_FACE, [-40.0, 0.5, 0.5]), f[d.pidx(0, 1, 1)]);
    }

    #[test]
    fn trace_of_a_uniform_flow_moves_back_by_u_dt() {
        let d = Dims3::new(6, 6, 6);
        let u = vec![3.0f32; d.len()];
        let z = d.zeros();
        let vel = Vel {
            u: &u,
            v: &z,
            w: &z,
            has_v: true,
        };
        let p = vel.trace(d, [3.0, 3.0, 3.0], 0.5);
        assert!((p[0] - 1.5).abs() < 1e-6 && (p[1] - 3.0).abs() < 1e-6);
    }

    #[test]
    fn velocity_at_samples_equals_trilinear_interpolation() {
        let d = Dims3::new(6, 5, 4);
        let f = |seed: f32| -> Vec<f32> {
            (0..d.len())
                .map(|i| (i as f32 * 0.37 + seed).sin())
                .collect()
        };
        let (u, v, w) = (f(0.1), f(1.3), f(2.7));
        let vel = Vel {
            u: &u,
            v: &v,
            w: &w,
            has_v: true,
        };
        for off in [CENTRE, U_FACE, V_FACE, W_FACE] {
            let (pi, pj, pk) = (3, 2, 2);
            let c = d.pidx(pi, pj, pk);
            let x = [pi as f32 + off[0], pj as f32 + off[1], pk as f32 + off[2]];
            let a = vel.at(d, x);
            let b = vel.at_sample(d, off, c);
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-5, "{off:?} {a:?} {b:?}");
            }
        }
    }

    #[test]
    fn row_blocks_cover_every_row_once_with_the_rows_around_each_block_read_only() {
        let d = Dims3::new(3, 7, 2);
        let (sy, sz) = (d.sy(), d.sz());
        // Each value says where it sits: pk * 100 + pj * 10 + pi.
        let mut f: Vec<f32> = (0..d.len())
            .map(|c| ((c / sz) * 100 + (c % sz) / sy * 10 + c % sy) as f32)
            .collect();
        let mut seen = vec![0; d.ny + 2];
        for parity in 0..2 {
            for blk in row_blocks(&mut f, d, 3, parity) {
                assert_eq!(blk.rows.len(), d.nz + 2);
                for pk in 0..d.nz + 2 {
                    let at = |row: &[f32], pj: usize| {
                        assert_eq!(row.len() % sy, 0);
                        assert_eq!(row[1], (pk * 100 + pj * 10 + 1) as f32);
                    };
                    at(&blk.rows[pk][..], blk.j0);
                    at(&blk.rows[pk][(blk.j1 - blk.j0 - 1) * sy..], blk.j1 - 1);
                    at(blk.south[pk], blk.j0 - 1);
                    at(blk.north[pk], blk.j1);
                    assert_eq!(blk.rows[pk].len(), (blk.j1 - blk.j0) * sy);
                }
                for s in &mut seen[blk.j0..blk.j1] {
                    *s += 1;
                }
            }
        }
        // Rows 1..=7 in blocks [1, 4), [4, 7), [7, 8), each once; the ghost rows in none.
        assert_eq!(seen, vec![0, 1, 1, 1, 1, 1, 1, 1, 0]);
    }

    #[test]
    fn finiteness_probe_flags_exactly_infinities_and_nans() {
        let finite = [
            0.0,
            -0.0,
            1.0,
            -3.0e38,
            f32::MAX,
            f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
        ];
        for v in finite {
            assert!(all_finite(nonfinite_bits(v)), "{v}");
        }
        for v in [f32::INFINITY, f32::NEG_INFINITY, f32::NAN, -f32::NAN] {
            assert!(!all_finite(nonfinite_bits(v) | nonfinite_bits(1.0)), "{v}");
        }
    }

    #[test]
    fn layers_mut_regroups_fields_by_layer() {
        let mut a = vec![0.0f32; 12];
        let mut b = vec![0.0f32; 12];
        let layers = layers_mut(vec![&mut a, &mut b], 4);
        assert_eq!(layers.len(), 3);
        for (pk, mut l) in layers.into_iter().enumerate() {
            l[0][0] = pk as f32;
            l[1][3] = -(pk as f32);
        }
        assert_eq!(a[8], 2.0);
        assert_eq!(b[7], -1.0);
    }
}
