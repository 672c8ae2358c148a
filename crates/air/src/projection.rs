//! Pressure projection: make the face velocities divergence-free (the pressure term of eq 23
//! that the paper drops, DESIGN.md 4.2).
//!
//! With psi = p dt / (rho a) (m/s), the corrected face velocity is u - (psi_c - psi_w) on every
//! open face, and div u = 0 in every fluid cell gives the symmetric positive definite system
//! sum_faces c_f (psi_c - psi_nb) = -D_c, where D_c is the sum of the cell's outward face
//! velocities (a * div u) and c_f is 1 on open faces, 0 on closed ones (Neumann: ground,
//! terrain, walls, the inflow face). Ghost cells beyond open boundaries hold psi = 0 (Dirichlet:
//! the ambient pressure). The residual of this system is exactly -D of the corrected field, so
//! the stopping test max |D| / U_ref < tol is the divergence criterion itself.
//!
//! It is solved by conjugate gradients preconditioned with one geometric multigrid V-cycle
//! (red-black Gauss-Seidel smoothing, piecewise-constant transfers, coarse operators by
//! rediscretisation with face couplings summed over the fine faces and divided by the
//! coarsening ratio). Every reduction is summed per layer and then in layer order in f64, and
//! red-black sweeps are order-independent, so the result does not depend on the thread count.

use crate::grid::{row_blocks, sweep_block_rows, RowBlock};
use crate::params::Params;
use crate::state::State;
use airattack_core::Dims3;
use rayon::prelude::*;

/// One level of the multigrid hierarchy.
#[derive(Clone, Debug)]
struct Level {
    d: Dims3,
    /// Coupling on the west, south and bottom face of each padded cell.
    cw: Vec<f32>,
    cs: Vec<f32>,
    cb: Vec<f32>,
    /// Sum of the six couplings; 0 for inactive (solid) cells.
    diag: Vec<f32>,
    x: Vec<f32>,
    b: Vec<f32>,
    r: Vec<f32>,
    /// Coarsening ratio to the next level.
    ratio: [usize; 3],
    /// Per row (`pk * (ny + 2) + pj`): true when every coupling of the row's cells pi in
    /// 2..nx-1 is 1 (the open interior of the fine level), so the kernels may skip reading the
    /// couplings there. Multiplying by a coupling of exactly 1 changes nothing, so the fast
    /// path gives the same bits as the general one.
    plain: Vec<bool>,
    /// Fraction of the interior rows that are not plain: the share of a pass over the level
    /// that reads the couplings (for the traffic count).
    general: f64,
}

impl Level {
    /// Arrays a red-black half-sweep moves: x read and written and b read, plus the three
    /// coupling arrays and the diagonal on the rows that are not plain.
    fn sweep_streams(&self) -> f64 {
        3.0 + 4.0 * self.general
    }

    /// Arrays the operator moves: x read, the result written, plus the couplings and the
    /// diagonal on the rows that are not plain.
    fn apply_streams(&self) -> f64 {
        2.0 + 4.0 * self.general
    }
}

/// Where a half-sweep starts ([`Level::sweep`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum From {
    /// From the level's current x.
    Current,
    /// From x = 0 (the V-cycle's start on each level).
    Zero,
}

/// What one projection did.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct ProjectionReport {
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// max |div u| a / U_ref before the projection.
    pub initial_divergence: f64,
    /// max |div u| a / U_ref after it (the residual reached).
    pub final_divergence: f64,
    /// True when the tolerance was reached.
    pub converged: bool,
}

/// The projection solver and its work arrays.
#[derive(Clone, Debug)]
pub struct Projection {
    levels: Vec<Level>,
    z: Vec<f32>,
    p: Vec<f32>,
    q: Vec<f32>,
    res: Vec<f32>,
    traffic: u64,
    /// The inflow sides the operator was built for (closed faces).
    sides: crate::params::InflowSides,
}

impl Projection {
    /// Build the hierarchy for the geometry and boundaries of `params`.
    pub fn new(params: &Params) -> Self {
        let d = params.dims;
        let mut fine = Level::empty(d);
        let fluid = &params.geometry.fluid;
        let y_walls = params.y_walls();
        let fl = |c: usize| fluid[c] == 1;
        let open_y = !y_walls;
        let sides = params.inflow_sides();
        for pk in 1..=d.nz + 1 {
            for pj in 1..d.ny + 2 {
                for pi in 1..d.nx + 2 {
                    let c = d.pidx(pi, pj, pk);
                    if pj <= d.ny && pk <= d.nz {
                        // West face: an inflow side's face is closed (its velocity is
                        // fixed), an open side's couples to the ghost's psi = 0.
                        fine.cw[c] = match pi {
                            1 => f32::from(u8::from(!sides.west && fl(c))),
                            _ if pi == d.nx + 1 => f32::from(u8::from(!sides.east && fl(c - 1))),
                            _ => f32::from(u8::from(fl(c - 1) && fl(c))),
                        };
                    }
                    if pi <= d.nx && pk <= d.nz {
                        fine.cs[c] = match pj {
                            1 => f32::from(u8::from(open_y && !sides.south && fl(c))),
                            _ if pj == d.ny + 1 => {
                                f32::from(u8::from(open_y && !sides.north && fl(c - d.sy())))
                            }
                            _ => f32::from(u8::from(fl(c - d.sy()) && fl(c))),
                        };
                    }
                    if pi <= d.nx && pj <= d.ny {
                        // Bottom face: pk = 1 is the ground (closed), pk = nz + 1 the open top.
                        fine.cb[c] = match pk {
                            1 => 0.0,
                            _ if pk == d.nz + 1 => f32::from(u8::from(fl(c - d.sz()))),
                            _ => f32::from(u8::from(fl(c - d.sz()) && fl(c))),
                        };
                    }
                }
            }
        }
        fine.set_diag();
        fine.set_plain();
        let mut levels = vec![fine];
        loop {
            let l = levels.last().expect("at least the fine level");
            let ld = l.d;
            if ld.cells() <= 512 || (ld.nx <= 4 && ld.ny <= 4 && ld.nz <= 4) || levels.len() >= 16 {
                break;
            }
            let ratio = [ld.nx, ld.ny, ld.nz].map(|n| if n > 1 { 2 } else { 1 });
            let coarse = l.coarsen(ratio);
            levels.last_mut().expect("fine level").ratio = ratio;
            levels.push(coarse);
        }
        Self {
            levels,
            z: d.zeros(),
            p: d.zeros(),
            q: d.zeros(),
            res: d.zeros(),
            traffic: 0,
            sides,
        }
    }

    /// True when the operator was built for the inflow sides `params` has now (see
    /// `Params::set_inflow`); otherwise the projection must be rebuilt.
    pub fn matches(&self, params: &Params) -> bool {
        self.sides == params.inflow_sides()
    }

    /// Bytes the last projection's passes had to move (each pass's arrays read and written
    /// once), for the roofline estimate.
    pub fn last_traffic_bytes(&self) -> u64 {
        self.traffic
    }

    fn count(&mut self, level: usize, streams: f64) {
        self.traffic += (self.levels[level].d.len() as f64 * 4.0 * streams) as u64;
    }

    /// Number of multigrid levels.
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// Project the state's velocity: solve for psi (starting from the last step's) and correct
    /// the open faces.
    pub fn project(&mut self, s: &mut State, params: &Params) -> ProjectionReport {
        let tol = params.config().projection_tolerance * params.u_ref_mps;
        let max_it = params.config().projection_max_iterations;
        let d = params.dims;
        let u_ref = params.u_ref_mps;
        self.traffic = 0;
        // b (u, v, w, diag read, b written), the warm-start residual (the operator, then b
        // and r read and r written), |b|, the correction (u, v, w read and written, the three
        // couplings and psi read).
        let op = self.levels[0].apply_streams();
        self.count(0, 5.0 + op + 3.0 + 1.0 + 10.0);
        // b = -D (outward face-velocity sum) in active cells.
        {
            let fine = &mut self.levels[0];
            let (u, v, w) = (&s.u, &s.v, &s.w);
            let diag = &fine.diag;
            let (sy, sz) = (d.sy(), d.sz());
            fine.b.par_chunks_mut(sz).enumerate().for_each(|(pk, bl)| {
                bl.fill(0.0);
                if pk < 1 || pk > d.nz {
                    return;
                }
                let base = pk * sz;
                let nx = d.nx;
                for pj in 1..d.ny + 1 {
                    let c0 = base + pj * sy + 1;
                    let at: [(&[f32], usize); 6] =
                        [(u, 0), (u, 1), (v, 0), (v, sy), (w, 0), (w, sz)];
                    divergence_row(
                        at.map(|(f, o)| &f[c0 + o..c0 + o + nx]),
                        &diag[c0..c0 + nx],
                        &mut bl[c0 - base..c0 - base + nx],
                    );
                }
            });
        }
        let fine = &self.levels[0];
        // Warm start from the last step's psi: r = b - A psi.
        let mut r = std::mem::take(&mut self.res);
        apply(fine, &s.psi, &mut r);
        let rmax0 = crate::grid::max_abs(&fine.b) as f64;
        let rmax = r
            .par_chunks_mut(1 << 15)
            .zip(fine.b.par_chunks(1 << 15))
            .map(|(r, b)| {
                for (ri, &bi) in r.iter_mut().zip(b) {
                    *ri = bi - *ri;
                }
                crate::grid::max_abs_chunk(r)
            })
            .reduce(|| 0.0, |a, b| if b > a { b } else { a }) as f64;
        let mut report = ProjectionReport {
            iterations: 0,
            initial_divergence: rmax0 / u_ref,
            final_divergence: rmax / u_ref,
            converged: rmax <= tol,
        };
        if !report.converged {
            let mut z = std::mem::take(&mut self.z);
            let mut pdir = std::mem::take(&mut self.p);
            let mut q = std::mem::take(&mut self.q);
            self.precondition(&mut r, &mut z);
            pdir.copy_from_slice(&z);
            let mut rz = dot(d, &r, &z);
            for it in 1..=max_it {
                // The operator, p . q, psi and r updated, p updated.
                self.count(0, op + 2.0 + 6.0 + 3.0);
                apply(&self.levels[0], &pdir, &mut q);
                let pq = dot(d, &pdir, &q);
                if pq <= 0.0 || !pq.is_finite() {
                    break;
                }
                let alpha = (rz / pq) as f32;
                const C: usize = 1 << 15;
                let rm = s
                    .psi
                    .par_chunks_mut(C)
                    .zip(r.par_chunks_mut(C))
                    .zip(pdir.par_chunks(C).zip(q.par_chunks(C)))
                    .map(|((x, r), (p, q))| step_psi_r(alpha, p, q, x, r))
                    .reduce(|| 0.0, f32::max) as f64;
                report.iterations = it;
                report.final_divergence = rm / u_ref;
                if rm <= tol {
                    report.converged = true;
                    break;
                }
                self.precondition(&mut r, &mut z);
                self.count(0, 2.0);
                let rz_new = dot(d, &r, &z);
                let beta = (rz_new / rz) as f32;
                rz = rz_new;
                pdir.par_chunks_mut(C)
                    .zip(z.par_chunks(C))
                    .for_each(|(p, z)| next_direction(beta, z, p));
            }
            self.z = z;
            self.p = pdir;
            self.q = q;
        }
        self.res = r;
        // Correct the open faces: u -= c (psi_c - psi_nb).
        let fine = &self.levels[0];
        let x = &s.psi;
        let (sy, sz) = (d.sy(), d.sz());
        let layers = crate::grid::layers_mut(vec![&mut s.u, &mut s.v, &mut s.w], sz);
        let finite = layers
            .into_par_iter()
            .enumerate()
            .map(|(pk, mut l)| {
                if pk < 1 || pk > d.nz + 1 {
                    return true;
                }
                let base = pk * sz;
                let mut ok = true;
                let n = d.nx + 1;
                for pj in 1..d.ny + 2 {
                    let r = pj * sy + 1;
                    let c0 = base + r;
                    let xc = &x[c0..c0 + n];
                    for (a, (coef, step)) in [(&fine.cw, 1), (&fine.cs, sy), (&fine.cb, sz)]
                        .into_iter()
                        .enumerate()
                    {
                        ok &= correct_row(
                            &coef[c0..c0 + n],
                            xc,
                            &x[c0 - step..c0 - step + n],
                            &mut l[a][r..r + n],
                        );
                    }
                }
                ok
            })
            .reduce(|| true, |a, b| a && b);
        if !finite {
            report.converged = false;
            report.final_divergence = f64::NAN;
        }
        report
    }

    /// z = M r: one symmetric V-cycle from zero.
    fn precondition(&mut self, r: &mut Vec<f32>, z: &mut Vec<f32>) {
        // The fine level solves with r as its right-hand side and leaves its solution in z:
        // swapped in and out rather than copied (the V-cycle reads the fine b and zeroes the
        // fine x before using it).
        std::mem::swap(&mut self.levels[0].b, r);
        self.vcycle(0);
        std::mem::swap(&mut self.levels[0].b, r);
        std::mem::swap(&mut self.levels[0].x, z);
    }

    fn vcycle(&mut self, l: usize) {
        const PRE: usize = 2;
        let last = l + 1 == self.levels.len();
        let sweeps = if last { 120 } else { 4 * PRE };
        // The half-sweeps from x = 0, then the residual (the operator plus b read), the
        // restriction (r read) and the prolongation (x read and written, the coarse x read).
        let lev = &self.levels[l];
        // The first half-sweep starts from zero: b read and x written (no x zeroed first, no x
        // read).
        let streams = 2.0
            + 4.0 * lev.general
            + (sweeps - 1) as f64 * lev.sweep_streams()
            + if last {
                0.0
            } else {
                lev.apply_streams() + 1.0 + 1.0 + 3.0
            };
        self.count(l, streams);
        let lev = &mut self.levels[l];
        // x = 0 and the first half-sweep in one pass.
        lev.sweep(0, From::Zero);
        lev.smooth(1);
        if last {
            for _ in 1..30 {
                lev.smooth(0);
                lev.smooth(1);
            }
            for _ in 0..30 {
                lev.smooth(1);
                lev.smooth(0);
            }
            return;
        }
        for _ in 1..PRE {
            lev.smooth(0);
            lev.smooth(1);
        }
        lev.residual();
        let (fine, coarse) = self.levels.split_at_mut(l + 1);
        restrict(&fine[l], &mut coarse[0]);
        self.vcycle(l + 1);
        let (fine, coarse) = self.levels.split_at_mut(l + 1);
        prolong_add(&coarse[0], &mut fine[l]);
        let lev = &mut self.levels[l];
        for _ in 0..PRE {
            lev.smooth(1);
            lev.smooth(0);
        }
    }
}

impl Level {
    fn empty(d: Dims3) -> Self {
        Self {
            d,
            cw: d.zeros(),
            cs: d.zeros(),
            cb: d.zeros(),
            diag: d.zeros(),
            x: d.zeros(),
            b: d.zeros(),
            r: d.zeros(),
            ratio: [1, 1, 1],
            plain: vec![false; (d.ny + 2) * (d.nz + 2)],
            general: 1.0,
        }
    }

    fn set_plain(&mut self) {
        let d = self.d;
        let (sy, sz) = (d.sy(), d.sz());
        for pk in 1..=d.nz {
            for pj in 1..d.ny + 1 {
                let ok = (2..d.nx).all(|pi| {
                    let c = d.pidx(pi, pj, pk);
                    [
                        self.cw[c],
                        self.cw[c + 1],
                        self.cs[c],
                        self.cs[c + sy],
                        self.cb[c],
                        self.cb[c + sz],
                    ]
                    .iter()
                    .all(|&x| x == 1.0)
                        && self.diag[c] == 6.0
                });
                self.plain[pk * (d.ny + 2) + pj] = ok;
            }
        }
        let rows = (d.ny * d.nz) as f64;
        let plain = self.plain.iter().filter(|&&p| p).count() as f64;
        self.general = if d.nx >= 3 { 1.0 - plain / rows } else { 1.0 };
    }

    fn set_diag(&mut self) {
        let d = self.d;
        for pk in 1..=d.nz {
            for pj in 1..d.ny + 1 {
                for pi in 1..d.nx + 1 {
                    let c = d.pidx(pi, pj, pk);
                    self.diag[c] = self.cw[c]
                        + self.cw[c + 1]
                        + self.cs[c]
                        + self.cs[c + d.sy()]
                        + self.cb[c]
                        + self.cb[c + d.sz()];
                }
            }
        }
    }

    /// The next coarser level (coarsening `ratio` per axis).
    fn coarsen(&self, ratio: [usize; 3]) -> Level {
        let f = self.d;
        let nc = [
            f.nx.div_ceil(ratio[0]),
            f.ny.div_ceil(ratio[1]),
            f.nz.div_ceil(ratio[2]),
        ];
        let d = Dims3::new(nc[0], nc[1], nc[2]);
        let mut c = Level::empty(d);
        let nf = [f.nx, f.ny, f.nz];
        // Fine padded index range of coarse padded index pc along an axis (children), and the
        // fine padded index of the coarse cell's low face.
        let children = |pc: usize, a: usize| -> std::ops::Range<usize> {
            let lo = (pc - 1) * ratio[a] + 1;
            lo..(lo + ratio[a]).min(nf[a] + 1)
        };
        let low_face = |pc: usize, a: usize| ((pc - 1) * ratio[a] + 1).min(nf[a] + 1);
        for pk in 1..=d.nz + 1 {
            for pj in 1..d.ny + 2 {
                for pi in 1..d.nx + 2 {
                    let cc = d.pidx(pi, pj, pk);
                    let (in_x, in_y, in_z) = (pi <= d.nx, pj <= d.ny, pk <= d.nz);
                    if in_y && in_z {
                        let fi = low_face(pi, 0);
                        let mut s = 0.0;
                        for fk in children(pk, 2) {
                            for fj in children(pj, 1) {
                                s += self.cw[f.pidx(fi, fj, fk)];
                            }
                        }
                        c.cw[cc] = s / ratio[0] as f32;
                    }
                    if in_x && in_z {
                        let fj = low_face(pj, 1);
                        let mut s = 0.0;
                        for fk in children(pk, 2) {
                            for fi in children(pi, 0) {
                                s += self.cs[f.pidx(fi, fj, fk)];
                            }
                        }
                        c.cs[cc] = s / ratio[1] as f32;
                    }
                    if in_x && in_y {
                        let fk = low_face(pk, 2);
                        let mut s = 0.0;
                        for fj in children(pj, 1) {
                            for fi in children(pi, 0) {
                                s += self.cb[f.pidx(fi, fj, fk)];
                            }
                        }
                        c.cb[cc] = s / ratio[2] as f32;
                    }
                }
            }
        }
        // A coarse cell is active if any child is.
        c.set_diag();
        for pk in 1..=d.nz {
            for pj in 1..d.ny + 1 {
                for pi in 1..d.nx + 1 {
                    let mut any = false;
                    for fk in children(pk, 2) {
                        for fj in children(pj, 1) {
                            for fi in children(pi, 0) {
                                any |= self.diag[f.pidx(fi, fj, fk)] > 0.0;
                            }
                        }
                    }
                    if !any {
                        c.diag[d.pidx(pi, pj, pk)] = 0.0;
                    }
                }
            }
        }
        c
    }

    /// One red-black half-sweep of colour `colour`, in place, over blocks of rows
    /// ([`row_blocks`]): the blocks of one parity in parallel while the others are only read;
    /// a cell of the sweep's colour reads only cells of the other colour, so the result is
    /// that of a sequential sweep whatever the thread count.
    fn smooth(&mut self, colour: usize) {
        self.sweep(colour, From::Current);
    }

    /// [`Level::smooth`] from the current x, or from x = 0 (`From::Zero`: every value of x is
    /// written, zero outside the sweep's colour, and the neighbours read as zero: the same
    /// arithmetic as zeroing x first, in one pass).
    fn sweep(&mut self, colour: usize, from: From) {
        let zero = from == From::Zero;
        let d = self.d;
        let (sy, sz) = (d.sy(), d.sz());
        let (cw, cs, cb, diag, b) = (&self.cw, &self.cs, &self.cb, &self.diag, &self.b);
        let plain = &self.plain;
        // masks[first][q] = 1 for q = first, first + 2, ...: the cells a row's sweep writes.
        let nm = d.nx.saturating_sub(2);
        let masks = crate::grid::colour_masks(nm);
        let full_masks = crate::grid::colour_masks(d.nx);
        for parity in 0..2 {
            row_blocks(&mut self.x, d, sweep_block_rows(d.ny), parity)
                .into_par_iter()
                .with_min_len(min_len(d))
                .for_each(|blk| {
                    let RowBlock {
                        j0,
                        j1,
                        mut rows,
                        south,
                        north,
                    } = blk;
                    let nx = d.nx;
                    let mut t = vec![0.0f32; nx];
                    let mut t_full = vec![0.0f32; nx + 2];
                    let zrow = vec![0.0f32; sy];
                    if zero {
                        rows[0].fill(0.0);
                        rows[d.nz + 1].fill(0.0);
                    }
                    // Layer by layer: the layers above and below a row were read for the
                    // layer before.
                    for pk in 1..d.nz + 1 {
                        let base = pk * sz;
                        let (lo, hi) = rows.split_at_mut(pk);
                        let (cur, hi) = hi.split_at_mut(1);
                        let (xl, below, above) = if zero {
                            (&mut *cur[0], &zrow[..], &zrow[..])
                        } else {
                            (&mut *cur[0], &*lo[pk - 1], &*hi[0])
                        };
                        for pj in j0..j1 {
                            let start = 1 + (1 + pj + pk + colour) % 2;
                            let fast = plain[pk * (d.ny + 2) + pj];
                            // Row pj (padded pi = 0..nx+1) and its four neighbour rows.
                            let lr = (pj - j0) * sy;
                            let (before, rest) = xl.split_at_mut(lr);
                            let (xr, after) = rest.split_at_mut(sy);
                            let (srow, nrow, brow, arow) = if zero {
                                xr.fill(0.0);
                                (&zrow[..], &zrow[..], &zrow[..], &zrow[..])
                            } else {
                                let srow = if pj > j0 {
                                    &before[lr - sy..lr]
                                } else {
                                    &south[pk][..sy]
                                };
                                let nrow = if pj + 1 < j1 {
                                    &after[..sy]
                                } else {
                                    &north[pk][..sy]
                                };
                                (srow, nrow, &below[lr..lr + sy], &above[lr..lr + sy])
                            };
                            let c_row = base + pj * sy;
                            let general = |xr: &mut [f32], pi: usize| {
                                let c = c_row + pi;
                                let dg = diag[c];
                                if dg <= 0.0 {
                                    return;
                                }
                                let s = b[c]
                                    + cw[c] * xr[pi - 1]
                                    + cw[c + 1] * xr[pi + 1]
                                    + cs[c] * srow[pi]
                                    + cs[c + sy] * nrow[pi]
                                    + cb[c] * brow[pi]
                                    + cb[c + sz] * arow[pi];
                                xr[pi] = s / dg;
                            };
                            if fast && nx >= 3 {
                                // Cells 2..nx-1: the whole line from the old values (a cell of
                                // this colour reads only the other colour), then this colour
                                // written back; the end cells take the general form.
                                let m = nx - 2;
                                // The row's old values from a copy, its neighbours in place.
                                t.copy_from_slice(&xr[1..m + 3]);
                                let (xw, xe) = (&t[..m], &t[2..m + 2]);
                                let at = |row| crate::grid::line(row, 2, 0, m);
                                let bl = &b[c_row + 2..c_row + 2 + m];
                                // pi = 2 + q has this colour when q has start's parity.
                                let mask = &masks[start % 2][..m];
                                smooth_plain_row(
                                    bl,
                                    [xw, xe, at(srow), at(nrow), at(brow), at(arow)],
                                    mask,
                                    &mut xr[2..2 + m],
                                );
                                if start == 1 {
                                    general(xr, 1);
                                }
                                if (nx - start) % 2 == 0 {
                                    general(xr, nx);
                                }
                            } else {
                                let c0 = c_row + 1;
                                t_full.copy_from_slice(xr);
                                let (xw, xe) = (&t_full[..nx], &t_full[2..nx + 2]);
                                let at = |f, o: usize| crate::grid::line(f, c0, o as isize, nx);
                                let mid = |row| crate::grid::line(row, 1, 0, nx);
                                smooth_row(
                                    [at(b, 0), at(diag, 0)],
                                    crate::grid::face_lines([cw, cs, cb], c0, sy, sz, nx),
                                    [xw, xe, mid(srow), mid(nrow), mid(brow), mid(arow)],
                                    &full_masks[start - 1][..nx],
                                    &mut xr[1..1 + nx],
                                );
                            }
                        }
                    }
                });
        }
        if zero {
            // The ghost rows, in no block.
            for layer in self.x.chunks_mut(sz) {
                layer[..sy].fill(0.0);
                layer[(d.ny + 1) * sy..].fill(0.0);
            }
        }
    }

    fn residual(&mut self) {
        let mut r = std::mem::take(&mut self.r);
        apply_impl(self, &self.x, Some(&self.b), &mut r);
        self.r = r;
    }
}

/// One row of the negative divergence, -(outward face-velocity sum), in active cells
/// (`diag` > 0; the others keep their value): `f` = west, east, south, north, bottom and top
/// face velocities.
#[inline(never)]
fn divergence_row(f: [&[f32]; 6], diag: &[f32], out: &mut [f32]) {
    let n = out.len();
    let [uw, ue, vs, vn, wb, wt] = f.map(|v| &v[..n]);
    let diag = &diag[..n];
    for q in 0..n {
        let v = -(ue[q] - uw[q] + vn[q] - vs[q] + wt[q] - wb[q]);
        out[q] = if diag[q] > 0.0 { v } else { out[q] };
    }
}

/// One row of the velocity correction on one axis: u -= c (psi - psi_nb) where the face's
/// coefficient c is positive. True if every value is finite.
#[inline(never)]
fn correct_row(c: &[f32], x: &[f32], x_nb: &[f32], u: &mut [f32]) -> bool {
    let n = u.len();
    let (c, x, x_nb) = (&c[..n], &x[..n], &x_nb[..n]);
    let mut bad = 0u32;
    for q in 0..n {
        let v = u[q] - c[q] * (x[q] - x_nb[q]);
        let v = if c[q] > 0.0 { v } else { u[q] };
        bad |= crate::grid::nonfinite_bits(v);
        u[q] = v;
    }
    crate::grid::all_finite(bad)
}

/// One row of a red-black half-sweep where every coupling is 1 and the diagonal 6: the
/// Gauss-Seidel value (b + sum of the six neighbours `x`) / 6 where `mask` is 1.
#[inline(never)]
fn smooth_plain_row(b: &[f32], x: [&[f32]; 6], mask: &[f32], out: &mut [f32]) {
    let n = out.len();
    let b = &b[..n];
    let [xw, xe, xs, xn, xb, xa] = x.map(|v| &v[..n]);
    let mask = &mask[..n];
    for q in 0..n {
        let s = b[q] + xw[q] + xe[q] + xs[q] + xn[q] + xb[q] + xa[q];
        let t = s / 6.0;
        out[q] = if mask[q] > 0.0 { t } else { out[q] };
    }
}

/// One row of a red-black half-sweep in general form: where `mask` is 1 and the cell is
/// active (diagonal > 0), (b + sum of coupling x neighbour) / diagonal. `bd` = right-hand side
/// and diagonal; `c` and `x` = the couplings and values of the west, east, south, north, lower
/// and upper neighbours.
#[inline(never)]
fn smooth_row(bd: [&[f32]; 2], c: [&[f32]; 6], x: [&[f32]; 6], mask: &[f32], out: &mut [f32]) {
    let n = out.len();
    let [b, dg] = bd.map(|v| &v[..n]);
    let [cw, ce, cs, cn, cb, ca] = c.map(|v| &v[..n]);
    let [xw, xe, xs, xn, xb, xa] = x.map(|v| &v[..n]);
    let mask = &mask[..n];
    for q in 0..n {
        let s = b[q]
            + cw[q] * xw[q]
            + ce[q] * xe[q]
            + cs[q] * xs[q]
            + cn[q] * xn[q]
            + cb[q] * xb[q]
            + ca[q] * xa[q];
        let t = s / dg[q];
        out[q] = if mask[q] > 0.0 && dg[q] > 0.0 {
            t
        } else {
            out[q]
        };
    }
}

/// Rayon's smallest task for a level of dimensions `d`: levels of fewer than 2^16 values run as
/// one task (their work is smaller than the cost of sharing it), larger ones layer by layer.
fn min_len(d: Dims3) -> usize {
    if d.len() < 1 << 16 {
        usize::MAX
    } else {
        1
    }
}

/// out = A x on a level (ghosts of `out` are zero).
fn apply(l: &Level, x: &[f32], out: &mut [f32]) {
    apply_impl(l, x, None, out);
}

/// out = A x, or with `minus_from` = b, out = b - A x (the residual), layer by layer.
fn apply_impl<'l>(l: &'l Level, x: &'l [f32], minus_from: Option<&[f32]>, out: &mut [f32]) {
    let d = l.d;
    let (sy, sz) = (d.sy(), d.sz());
    let (cw, cs, cb, diag) = (&l.cw, &l.cs, &l.cb, &l.diag);
    out.par_chunks_mut(sz)
        .with_min_len(min_len(d))
        .enumerate()
        .for_each(|(pk, ol)| {
            ol.fill(0.0);
            let base = pk * sz;
            if pk < 1 || pk > d.nz {
                if let Some(b) = minus_from {
                    ol.copy_from_slice(&b[base..base + sz]);
                }
                return;
            }
            let nx = d.nx;
            for pj in 1..d.ny + 1 {
                let fast = l.plain[pk * (d.ny + 2) + pj] && nx >= 3;
                let general = |ol: &mut [f32], pi: usize| {
                    let c = base + pj * sy + pi;
                    if diag[c] <= 0.0 {
                        return;
                    }
                    ol[c - base] = diag[c] * x[c]
                        - cw[c] * x[c - 1]
                        - cw[c + 1] * x[c + 1]
                        - cs[c] * x[c - sy]
                        - cs[c + sy] * x[c + sy]
                        - cb[c] * x[c - sz]
                        - cb[c + sz] * x[c + sz];
                };
                if fast {
                    general(ol, 1);
                    let (c0, m) = (base + pj * sy + 2, nx - 2);
                    let xc = &x[c0..c0 + m];
                    let (xw, xe) = (&x[c0 - 1..c0 - 1 + m], &x[c0 + 1..c0 + 1 + m]);
                    let (xs, xn) = (&x[c0 - sy..c0 - sy + m], &x[c0 + sy..c0 + sy + m]);
                    let (xb, xa) = (&x[c0 - sz..c0 - sz + m], &x[c0 + sz..c0 + sz + m]);
                    let o = &mut ol[c0 - base..c0 - base + m];
                    for q in 0..m {
                        o[q] = 6.0 * xc[q] - xw[q] - xe[q] - xs[q] - xn[q] - xb[q] - xa[q];
                    }
                    general(ol, nx);
                } else {
                    let c0 = base + pj * sy + 1;
                    let [cw0, cw1, cs0, cs1, cb0, cb1] =
                        crate::grid::face_lines([cw, cs, cb], c0, sy, sz, nx);
                    operator_row(
                        [&diag[c0..c0 + nx], cw0, cw1, cs0, cs1, cb0, cb1],
                        crate::grid::stencil_lines(x, c0, sy, sz, nx),
                        &mut ol[c0 - base..c0 - base + nx],
                    );
                }
            }
            if let Some(b) = minus_from {
                for (o, &bi) in ol.iter_mut().zip(&b[base..base + sz]) {
                    *o = bi - *o;
                }
            }
        });
}

/// One row of the operator in general form: where the diagonal is positive, diag x - sum of
/// coupling x neighbour (`c` = the diagonal, then the west, east, south, north, lower and upper
/// couplings; `x` = the cell, then its neighbours in the same order); elsewhere the value is
/// left as it is.
#[inline(never)]
fn operator_row(c: [&[f32]; 7], x: [&[f32]; 7], out: &mut [f32]) {
    let n = out.len();
    let [dg, cw, ce, cs, cn, cb, ca] = c.map(|v| &v[..n]);
    let [xc, xw, xe, xs, xn, xb, xa] = x.map(|v| &v[..n]);
    for q in 0..n {
        let v = dg[q] * xc[q]
            - cw[q] * xw[q]
            - ce[q] * xe[q]
            - cs[q] * xs[q]
            - cn[q] * xn[q]
            - cb[q] * xb[q]
            - ca[q] * xa[q];
        out[q] = if dg[q] > 0.0 { v } else { out[q] };
    }
}

/// psi += alpha p and r -= alpha q over a chunk; returns the largest |r| (a NaN is passed
/// over, as `f32::max` does).
#[inline(never)]
fn step_psi_r(alpha: f32, p: &[f32], q: &[f32], x: &mut [f32], r: &mut [f32]) -> f32 {
    let n = x.len();
    let (p, q, r) = (&p[..n], &q[..n], &mut r[..n]);
    for i in 0..n {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
    }
    crate::grid::max_abs_chunk(r)
}

/// p = z + beta p over a chunk.
#[inline(never)]
fn next_direction(beta: f32, z: &[f32], p: &mut [f32]) {
    let n = p.len();
    let z = &z[..n];
    for i in 0..n {
        p[i] = z[i] + beta * p[i];
    }
}

/// Dot product over interior cells: per-layer f64 sums, then summed in layer order.
fn dot(d: Dims3, a: &[f32], b: &[f32]) -> f64 {
    let sz = d.sz();
    let parts: Vec<f64> = a
        .par_chunks(sz)
        .zip(b.par_chunks(sz))
        .map(|(x, y)| dot_layer(x, y))
        .collect();
    parts.iter().sum()
}

/// Sum of x y in f64 over one layer, in eight interleaved partial sums (lane i % 8) added in
/// a fixed order at the end: independent of the thread count like a single sum, and free of
/// its chain of dependent additions, so it vectorises.
#[inline(never)]
fn dot_layer(x: &[f32], y: &[f32]) -> f64 {
    const L: usize = 8;
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let mut acc = [0.0f64; L];
    let (xc, yc) = (x.chunks_exact(L), y.chunks_exact(L));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for k in 0..L {
            acc[k] += a[k] as f64 * b[k] as f64;
        }
    }
    for (k, (&p, &q)) in xr.iter().zip(yr).enumerate() {
        acc[k] += p as f64 * q as f64;
    }
    acc.iter().sum()
}

/// Coarse right-hand side: the sum of the children's residuals.
fn restrict(fine: &Level, coarse: &mut Level) {
    let (f, d, r) = (fine.d, coarse.d, fine.ratio);
    let nf = [f.nx, f.ny, f.nz];
    let fr = &fine.r;
    let cdiag = &coarse.diag;
    coarse
        .b
        .par_chunks_mut(d.sz())
        .with_min_len(min_len(d))
        .enumerate()
        .for_each(|(pk, bl)| {
            bl.fill(0.0);
            if pk < 1 || pk > d.nz {
                return;
            }
            let base = pk * d.sz();
            let kr = ((pk - 1) * r[2] + 1)..((pk - 1) * r[2] + 1 + r[2]).min(nf[2] + 1);
            for pj in 1..d.ny + 1 {
                let jr = ((pj - 1) * r[1] + 1)..((pj - 1) * r[1] + 1 + r[1]).min(nf[1] + 1);
                for pi in 1..d.nx + 1 {
                    let c = base + pj * d.sy() + pi;
                    if cdiag[c] <= 0.0 {
                        continue;
                    }
                    let ir = ((pi - 1) * r[0] + 1)..((pi - 1) * r[0] + 1 + r[0]).min(nf[0] + 1);
                    let mut s = 0.0;
                    for fk in kr.clone() {
                        for fj in jr.clone() {
                            for fi in ir.clone() {
                                s += fr[f.pidx(fi, fj, fk)];
                            }
                        }
                    }
                    bl[c - base] = s;
                }
            }
        });
}

/// Fine x += the coarse correction of its parent cell (active fine cells only).
fn prolong_add(coarse: &Level, fine: &mut Level) {
    let (f, d, r) = (fine.d, coarse.d, fine.ratio);
    let cx = &coarse.x;
    let diag = &fine.diag;
    fine.x
        .par_chunks_mut(f.sz())
        .with_min_len(min_len(f))
        .enumerate()
        .for_each(|(pk, xl)| {
            if pk < 1 || pk > f.nz {
                return;
            }
            let base = pk * f.sz();
            let ck = (pk - 1) / r[2] + 1;
            let nx = f.nx;
            // A coarse row spread over the fine row, then added where the cell is active.
            let mut spread = vec![0.0f32; nx];
            for pj in 1..=f.ny {
                let cj = (pj - 1) / r[1] + 1;
                let crow = &cx[d.pidx(1, cj, ck)..d.pidx(1, cj, ck) + d.nx];
                for (t, &v) in spread.chunks_mut(r[0]).zip(crow) {
                    t.fill(v);
                }
                let c0 = base + pj * f.sy() + 1;
                add_active(
                    &diag[c0..c0 + nx],
                    &spread,
                    &mut xl[c0 - base..c0 - base + nx],
                );
            }
        });
}

/// out += add where the diagonal is positive.
#[inline(never)]
fn add_active(diag: &[f32], add: &[f32], out: &mut [f32]) {
    let n = out.len();
    let (diag, add) = (&diag[..n], &add[..n]);
    for q in 0..n {
        let v = out[q] + add[q];
        out[q] = if diag[q] > 0.0 { v } else { out[q] };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{AirConfig, Params};

    fn random_field(d: Dims3, seed: u32) -> Vec<f32> {
        let mut s = seed;
        (0..d.len())
            .map(|_| {
                s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                (s >> 8) as f32 / (1u32 << 24) as f32 - 0.5
            })
            .collect()
    }

    #[test]
    fn projection_removes_the_divergence_of_a_random_field() {
        let cfg = AirConfig {
            nx: 24,
            ny: 20,
            nz: 12,
            cell_m: 10.0,
            inflow_speed_mps: 0.0,
            ..AirConfig::default()
        };
        let p = Params::new(cfg, None).unwrap();
        let d = p.dims;
        let mut s = State::ambient(&p);
        s.u = random_field(d, 1);
        s.v = random_field(d, 2);
        s.w = random_field(d, 3);
        s.apply_velocity_boundary(&p);
        let mut proj = Projection::new(&p);
        assert!(proj.depth() >= 2);
        let rep = proj.project(&mut s, &p);
        assert!(rep.converged, "{rep:?}");
        assert!(rep.iterations < 40, "{rep:?}");
        assert!(rep.initial_divergence > 0.1);
        // Recompute the divergence independently.
        let mut worst = 0.0f32;
        for k in 0..d.nz {
            for j in 0..d.ny {
                for i in 0..d.nx {
                    let c = d.idx(i, j, k);
                    let div =
                        s.u[c + 1] - s.u[c] + s.v[c + d.sy()] - s.v[c] + s.w[c + d.sz()] - s.w[c];
                    worst = worst.max(div.abs());
                }
            }
        }
        assert!((worst as f64) < 1.01e-4 * p.u_ref_mps, "{worst}");
        // The ground and the inflow face were left alone.
        assert_eq!(s.w[d.idx(3, 3, 0)], 0.0);
        assert_eq!(s.u[d.idx(0, 3, 3)], 0.0);
    }

    #[test]
    fn plain_row_kernels_give_the_same_bits_as_the_general_ones() {
        let cfg = AirConfig {
            nx: 20,
            ny: 14,
            nz: 10,
            cell_m: 10.0,
            inflow_speed_mps: 3.0,
            ..AirConfig::default()
        };
        let p = Params::new(cfg, None).unwrap();
        let d = p.dims;
        let mut s = State::ambient(&p);
        s.u = random_field(d, 4);
        s.v = random_field(d, 5);
        s.w = random_field(d, 6);
        s.apply_velocity_boundary(&p);
        let mut t = s.clone();
        let mut fast = Projection::new(&p);
        assert!(fast.levels[0].plain.iter().any(|&x| x));
        let mut slow = fast.clone();
        for l in &mut slow.levels {
            l.plain.fill(false);
        }
        let a = fast.project(&mut s, &p);
        let b = slow.project(&mut t, &p);
        assert_eq!(a, b);
        assert!(s.psi == t.psi && s.u == t.u && s.v == t.v && s.w == t.w);
    }
}
