//! Boundary constraints (paper eqs 46-47), applied after every stage of the step.
//!
//! Projected formulation (default):
//! - the inflow sides (those the ambient wind of `Params::inflow_from_deg` enters through; the west
//!   alone for the default 270 degrees): face velocity = the inflow profile's normal component,
//!   the ambient tangential velocity, temperature and gas in the ghost cells (eq 46);
//! - the other lateral sides (unless walls) and the top: open. Face velocities through them come from the
//!   projection (fixed ambient pressure there); tangential velocities have zero gradient;
//!   scalars are ambient where the flow enters and have zero gradient where it leaves;
//! - ground and terrain: no flow through (w = 0 on the face) and free slip (zero normal gradient
//!   of the tangential velocity), which is eq 47 read as the text states it ("gas does not flow
//!   in or out of the boundary"); zero flux of heat and gas;
//! - walls (ny = 1 or `Lateral::Slip`): v = 0 on the face, free slip.
//!
//! Paper formulation: eq 46 literally (ambient values in every open ghost cell) and eq 47 literally
//! (zero normal gradient of every velocity component at the ground, so air can pass through it).

use crate::chemistry::NS;
use crate::params::{Formulation, Params};
use airattack_core::Dims3;
use rayon::prelude::*;

/// Apply the velocity boundary conditions to the velocity arrays (`State::apply_velocity_boundary`
/// on a whole state). The three components'
/// conditions are independent, so they run side by side on rayon (the strided walks along the
/// ghost columns wait on memory; serial, they left the other threads idle).
pub fn velocity_fields(u: &mut [f32], v: &mut [f32], w: &mut [f32], p: &Params) {
    rayon::join(
        || velocity_u(u, p),
        || rayon::join(|| velocity_v(v, p), || velocity_w(w, p)),
    );
}

/// The x-velocity's boundary conditions.
fn velocity_u(u: &mut [f32], p: &Params) {
    let d = p.dims;
    let paper = p.config().formulation == Formulation::PaperNoProjection;
    let sides = p.inflow_sides();
    let amb_u = &p.ambient.u_mps;
    let fluid = &p.geometry.fluid;
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let sy = d.sy();
    // x-velocity: the inflow faces take the profile (eq 46), the open ones are the
    // projection's (their ghost face beyond has zero gradient).
    for (pk, &ua) in amb_u.iter().enumerate().take(nz + 2) {
        for pj in 0..ny + 2 {
            let c1 = d.pidx(1, pj, pk);
            if sides.west {
                let inflow = if fluid[c1] == 1 { ua } else { 0.0 };
                u[c1] = inflow;
                u[c1 - 1] = inflow;
            } else {
                u[c1 - 1] = u[c1];
            }
            if sides.east {
                let e = d.pidx(nx + 1, pj, pk);
                u[e] = if fluid[e - 1] == 1 { ua } else { 0.0 };
            }
        }
    }
    for (pk, &ua) in amb_u.iter().enumerate().take(nz + 2) {
        for pi in 0..nx + 2 {
            let (s0, n1) = (d.pidx(pi, 0, pk), d.pidx(pi, ny + 1, pk));
            u[s0] = if sides.south && !paper {
                ua
            } else {
                u[s0 + sy]
            };
            u[n1] = if sides.north && !paper {
                ua
            } else {
                u[n1 - sy]
            };
        }
    }
    // Ground: free slip (ambient u_amb[0] = u_amb[1]). Top: zero gradient of the departure
    // from the inflow profile.
    copy_layer(u, d, 1, 0);
    if paper {
        fill_layer(u, d, nz + 1, amb_u[nz + 1]);
    } else {
        copy_perturbation(u, d, nz, nz + 1, amb_u[nz], amb_u[nz + 1]);
    }
    // Terrain faces.
    for &f in &p.geometry.closed_u {
        u[f as usize] = 0.0;
    }
}

/// The y-velocity's boundary conditions.
fn velocity_v(v: &mut [f32], p: &Params) {
    let d = p.dims;
    let paper = p.config().formulation == Formulation::PaperNoProjection;
    let walls = p.y_walls();
    let sides = p.inflow_sides();
    let amb_v = &p.ambient.v_mps;
    let fluid = &p.geometry.fluid;
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let sy = d.sy();
    // y-velocity.
    for (pk, &va) in amb_v.iter().enumerate().take(nz + 2) {
        for pi in 0..nx + 2 {
            let (s0, s1) = (d.pidx(pi, 0, pk), d.pidx(pi, 1, pk));
            let n2 = d.pidx(pi, ny + 1, pk);
            if walls {
                v[s0] = 0.0;
                v[s1] = 0.0;
                v[n2] = 0.0;
                continue;
            }
            if sides.south {
                let inflow = if fluid[s1] == 1 { va } else { 0.0 };
                v[s0] = inflow;
                v[s1] = inflow;
            } else if paper {
                v[s0] = va;
            } else {
                v[s0] = v[s1];
            }
            if sides.north {
                v[n2] = if fluid[n2 - sy] == 1 { va } else { 0.0 };
            }
        }
    }
    for (pk, &va) in amb_v.iter().enumerate().take(nz + 2) {
        for pj in 0..ny + 2 {
            let w0 = d.pidx(0, pj, pk);
            v[w0] = if sides.west || paper { va } else { v[w0 + 1] };
            let e = d.pidx(nx + 1, pj, pk);
            v[e] = if sides.east || paper { va } else { v[e - 1] };
        }
    }
    copy_layer(v, d, 1, 0);
    if paper {
        fill_layer(v, d, nz + 1, amb_v[nz + 1]);
    } else {
        copy_perturbation(v, d, nz, nz + 1, amb_v[nz], amb_v[nz + 1]);
    }
    // Terrain faces.
    for &f in &p.geometry.closed_v {
        v[f as usize] = 0.0;
    }
}

/// The z-velocity's boundary conditions.
fn velocity_w(w: &mut [f32], p: &Params) {
    let d = p.dims;
    let paper = p.config().formulation == Formulation::PaperNoProjection;
    let sides = p.inflow_sides();
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let sy = d.sy();
    // z-velocity: zero (the ambient) beyond inflow sides, zero gradient beyond open ones.
    for pk in 0..nz + 2 {
        for pj in 0..ny + 2 {
            let w0 = d.pidx(0, pj, pk);
            w[w0] = if sides.west || paper { 0.0 } else { w[w0 + 1] };
            let e = d.pidx(nx + 1, pj, pk);
            w[e] = if sides.east || paper { 0.0 } else { w[e - 1] };
        }
        for pi in 0..nx + 2 {
            let (s0, n1) = (d.pidx(pi, 0, pk), d.pidx(pi, ny + 1, pk));
            w[s0] = if sides.south && !paper {
                0.0
            } else {
                w[s0 + sy]
            };
            w[n1] = if sides.north && !paper {
                0.0
            } else {
                w[n1 - sy]
            };
        }
    }
    let sz = d.sz();
    for c in sz..2 * sz {
        if paper {
            // eq 47 as written: dw/dz = 0 at the ground.
            w[c] = w[c + sz];
            w[c - sz] = w[c];
        } else {
            w[c] = 0.0;
            w[c - sz] = -w[c + sz];
        }
    }
    // Terrain faces.
    for &f in &p.geometry.closed_w {
        w[f as usize] = 0.0;
    }
}

fn copy_layer(f: &mut [f32], d: Dims3, from: usize, to: usize) {
    let sz = d.sz();
    f.copy_within(from * sz..(from + 1) * sz, to * sz);
}

/// Layer `to` = its ambient `amb_to` plus layer `from`'s departure from `amb_from`.
fn copy_perturbation(f: &mut [f32], d: Dims3, from: usize, to: usize, amb_from: f32, amb_to: f32) {
    let sz = d.sz();
    for i in 0..sz {
        f[to * sz + i] = amb_to + (f[from * sz + i] - amb_from);
    }
}

fn fill_layer(f: &mut [f32], d: Dims3, pk: usize, v: f32) {
    let sz = d.sz();
    f[pk * sz..(pk + 1) * sz].fill(v);
}

/// Apply the scalar boundary conditions to the temperature `theta` and every gas in `gas`, in
/// the velocity `u`, `v`, `w`, the fields side by side on rayon (`State::apply_scalar_boundary`
/// on a whole state).
pub fn scalars(
    theta: &mut Vec<f32>,
    gas: &mut [Vec<f32>; NS],
    u: &[f32],
    v: &[f32],
    w: &[f32],
    p: &Params,
) {
    let mut fields: Vec<(&mut Vec<f32>, &[f32])> = vec![(theta, &p.ambient.theta_k)];
    fields.extend(
        gas.iter_mut()
            .zip(p.ambient.gas_mol.iter().map(|a| a.as_slice())),
    );
    fields
        .into_par_iter()
        .for_each(|(f, amb)| scalar_field(f, amb, u, v, w, p));
}

/// Boundary values of one cell-centred scalar `f` with ambient profile `amb` (per layer). The
/// lateral ghosts of the interior layers are set layer by layer in parallel (each layer's
/// west and east ghosts are a strided walk that waits on memory), then the ground and top.
pub fn scalar_field(f: &mut [f32], amb: &[f32], u: &[f32], v: &[f32], w: &[f32], p: &Params) {
    let d = p.dims;
    let paper = p.config().formulation == Formulation::PaperNoProjection;
    let walls = p.y_walls();
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let (sy, sz) = (d.sy(), d.sz());
    // Solid terrain cells take their column's lowest fluid cell's departure from the ambient
    // (zero flux into the terrain, and the resting ambient stays exactly in balance).
    for &(c, g) in &p.geometry.solid_cells {
        let (c, g) = (c as usize, g as usize);
        f[c] = amb[c / sz] + (f[g] - amb[g / sz]);
    }
    let sides = p.inflow_sides();
    f[sz..(nz + 1) * sz]
        .par_chunks_mut(sz)
        .enumerate()
        .for_each(|(k, l)| {
            let (pk, base) = (k + 1, (k + 1) * sz);
            let a = amb[pk];
            for pj in 1..=ny {
                let west = pj * sy;
                let entering = sides.west || u[base + west + 1] > 0.0;
                l[west] = if paper || entering { a } else { l[west + 1] };
                let east = pj * sy + nx + 1;
                let entering = sides.east || u[base + east] < 0.0;
                l[east] = if paper || entering { a } else { l[east - 1] };
            }
            for pi in 0..nx + 2 {
                let (s0, n1) = (pi, (ny + 1) * sy + pi);
                if walls {
                    l[s0] = l[s0 + sy];
                    l[n1] = l[n1 - sy];
                } else {
                    let in_s = sides.south || v[base + s0 + sy] > 0.0;
                    let in_n = sides.north || v[base + n1] < 0.0;
                    l[s0] = if paper || in_s { a } else { l[s0 + sy] };
                    l[n1] = if paper || in_n { a } else { l[n1 - sy] };
                }
            }
        });
    // Ground: zero gradient of the departure from the ambient (no flux). Top: ambient where
    // air enters, else zero gradient of the departure.
    copy_perturbation(f, d, 1, 0, amb[1], amb[0]);
    let top = (nz + 1) * sz;
    for c in top..top + sz {
        let entering = w[c] < 0.0;
        f[c] = if paper || entering {
            amb[nz + 1]
        } else {
            amb[nz + 1] + (f[c - sz] - amb[nz])
        };
    }
}
