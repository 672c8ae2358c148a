//! The evolving state of the air: velocities on cell faces, potential temperature and gas
//! amounts at cell centres, all as flat `Vec<f32>` over the padded grid.
//!
//! Velocities are staggered (a MAC grid): `u[d.pidx(pi, pj, pk)]` is the x-velocity on the
//! west face of padded cell (pi, pj, pk), `v` on its south face and `w` on its bottom face. With
//! this layout the discrete divergence of a cell uses its own six faces, the projection is
//! exact on the compact 7-point Laplacian and has no checkerboard modes, and "no flow through
//! solid faces" is simply a zero on the face. The paper stores velocities at cell centres; the
//! sampler interpolates each component from its own face grid to any point.

use crate::boundary;
use crate::chemistry::{Species, NS};
use crate::params::Params;
use airattack_core::Dims3;
use rayon::prelude::*;

/// The air's state.
#[derive(Clone, Debug)]
pub struct State {
    /// x-velocity on west faces, m/s.
    pub u: Vec<f32>,
    /// y-velocity on south faces, m/s.
    pub v: Vec<f32>,
    /// z-velocity on bottom faces, m/s.
    pub w: Vec<f32>,
    /// Potential temperature theta, K (T = theta * exner(z)), referred to sea-level pressure.
    pub theta: Vec<f32>,
    /// Amount of each species per cell, mol, `[Species::index()]`.
    pub gas: [Vec<f32>; NS],
    /// The last projection's pressure (psi = p dt / (rho a), m/s), kept to start the next solve.
    pub psi: Vec<f32>,
    /// Model time, s.
    pub time_s: f64,
}

/// Domain totals of the state, over fluid interior cells.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Totals {
    /// Amount of each species, mol.
    pub gas_mol: [f64; NS],
    /// Heat content above ambient, rho_0 c_p (T - T_amb) V summed, J.
    pub excess_heat_j: f64,
    /// Kinetic energy of the departure from the inflow, 0.5 rho_0 |u - u_amb|^2 V summed, J.
    pub disturbance_energy_j: f64,
    /// Largest speed on any face, m/s.
    pub max_speed_mps: f64,
    /// Largest air temperature, K.
    pub max_temperature_k: f64,
}

impl State {
    /// The ambient atmosphere: the inflow profile everywhere, ambient temperature and gas.
    pub fn ambient(p: &Params) -> Self {
        let d = p.dims;
        let a = &p.ambient;
        let layer = |vals: &[f32]| -> Vec<f32> {
            let mut f = vec![0.0f32; d.len()];
            for (pk, chunk) in f.chunks_mut(d.sz()).enumerate() {
                chunk.fill(vals[pk]);
            }
            f
        };
        let mut s = Self {
            u: layer(&a.u_mps),
            v: layer(&a.v_mps),
            w: d.zeros(),
            theta: layer(&a.theta_k),
            gas: std::array::from_fn(|k| layer(&a.gas_mol[k])),
            psi: d.zeros(),
            time_s: 0.0,
        };
        s.apply_velocity_boundary(p);
        s.apply_scalar_boundary(p);
        s
    }

    /// Apply the velocity boundary conditions (eqs 46-47, [`boundary`]) to `u`, `v`, `w`.
    pub fn apply_velocity_boundary(&mut self, p: &Params) {
        boundary::velocity_fields(&mut self.u, &mut self.v, &mut self.w, p);
    }

    /// Apply the scalar boundary conditions (eqs 46-47, [`boundary`]) to the temperature and
    /// every gas, in the current velocity.
    pub fn apply_scalar_boundary(&mut self, p: &Params) {
        boundary::scalars(&mut self.theta, &mut self.gas, &self.u, &self.v, &self.w, p);
    }

    /// Air temperature of padded cell `idx` in layer `pk`, K.
    pub fn temperature_k(&self, p: &Params, idx: usize, pk: usize) -> f32 {
        self.theta[idx] * p.ambient.exner[pk]
    }

    /// Domain totals (deterministic: summed per layer, then over layers in order, in f64).
    pub fn totals(&self, p: &Params) -> Totals {
        let d = p.dims;
        let g = &p.geometry;
        let cp = crate::atmosphere::CP_AIR;
        let vol = p.cell_m().powi(3);
        let per_layer: Vec<Totals> = (1..=d.nz)
            .into_par_iter()
            .map(|pk| {
                let mut t = Totals::default();
                let ex = p.ambient.exner[pk] as f64;
                for pj in 1..d.ny + 1 {
                    for pi in 1..d.nx + 1 {
                        let c = d.pidx(pi, pj, pk);
                        if g.fluid[c] == 0 {
                            continue;
                        }
                        for s in 0..NS {
                            t.gas_mol[s] += self.gas[s][c] as f64;
                        }
                        let dth = self.theta[c] as f64 - p.ambient.theta_k[pk] as f64;
                        t.excess_heat_j += p.rho0_kg_m3 * cp * dth * ex * vol;
                        let (uc, vc, wc) = centre_velocity(self, d, c);
                        let du = uc - p.ambient.u_mps[pk];
                        let dv = vc - p.ambient.v_mps[pk];
                        t.disturbance_energy_j +=
                            0.5 * p.rho0_kg_m3 * ((du * du + dv * dv + wc * wc) as f64) * vol;
                        let sp = self.u[c].abs().max(self.v[c].abs()).max(self.w[c].abs()) as f64;
                        t.max_speed_mps = t.max_speed_mps.max(sp);
                        t.max_temperature_k = t.max_temperature_k.max(self.theta[c] as f64 * ex);
                    }
                }
                t
            })
            .collect();
        let mut t = Totals::default();
        for l in per_layer {
            for s in 0..NS {
                t.gas_mol[s] += l.gas_mol[s];
            }
            t.excess_heat_j += l.excess_heat_j;
            t.disturbance_energy_j += l.disturbance_energy_j;
            t.max_speed_mps = t.max_speed_mps.max(l.max_speed_mps);
            t.max_temperature_k = t.max_temperature_k.max(l.max_temperature_k);
        }
        t
    }

    /// Total amount of one species over the fluid cells, mol.
    pub fn total_mol(&self, p: &Params, s: Species) -> f64 {
        self.totals(p).gas_mol[s.index()]
    }
}

/// Velocity at the centre of padded cell `c` (mean of its two faces per component), m/s.
#[inline]
pub fn centre_velocity(s: &State, d: Dims3, c: usize) -> (f32, f32, f32) {
    (
        0.5 * (s.u[c] + s.u[c + 1]),
        0.5 * (s.v[c] + s.v[c + d.sy()]),
        0.5 * (s.w[c] + s.w[c + d.sz()]),
    )
}
