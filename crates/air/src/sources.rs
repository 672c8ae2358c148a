//! Sources from the burning ground (eqs 36-38 and the wood reaction) and the gas-phase
//! combustion in the air (eqs 33-35 as stepwise reactions, heat by eq 39).
//!
//! Heat content is the Boussinesq one, rho_0 c_p theta per volume with rho_0 the ambient
//! density of the lowest layer: the model's flow is incompressible, so a cell's heat capacity
//! does not change as it warms. With it, heat injected by the sources equals the heat carried
//! up through horizontal planes in a steady state (a validation case checks this).

use crate::atmosphere::CP_AIR;
use crate::chemistry::{wood_carbon_mol_kg, Chemistry, NS};
use crate::grid::layers_mut;
use crate::inputs::Inputs;
use crate::params::Params;
use crate::state::State;
use rayon::prelude::*;

/// Heat added to the air in one step, J.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct HeatAdded {
    /// By eq 38's relaxation toward k T above burning cells.
    pub relaxation_j: f64,
    /// By the input's prescribed heat flux.
    pub flux_j: f64,
    /// By gas-phase combustion of CO and CH4 in the air (eq 39).
    pub gas_combustion_j: f64,
    /// Fuel carbon burnt into the air, mol.
    pub fuel_carbon_mol: f64,
}

/// Add the fire's gases and heat to the lowest fluid cell above each ground cell: the
/// temperature `theta` (K, potential) and the gas amounts `gas` (mol per cell) of the state.
/// Reads nothing else of the state (the step runs it beside the velocity's advection and
/// projection).
pub fn fire(
    theta: &mut [f32],
    gas: &mut [Vec<f32>; NS],
    p: &Params,
    inp: &Inputs,
    dt: f64,
) -> HeatAdded {
    let d = p.dims;
    let cfg = p.config();
    let heat = &cfg.fire_heating;
    let chem = &cfg.chemistry;
    let h2 = p.cell_m() * p.cell_m();
    let cap = p.rho0_kg_m3 * CP_AIR * h2 * p.cell_m(); // J/K of a cell
    let mut out = HeatAdded::default();
    let h2d = d.horizontal();
    for j in 0..d.ny {
        for i in 0..d.nx {
            let g = h2d.idx(i, j);
            let burning = inp.burning[g] != 0;
            let flux = inp.heat_flux_w_m2[g] as f64;
            let fuel = if burning {
                (inp.fuel_consumed_kg_m2[g] as f64).max(0.0)
            } else {
                0.0
            };
            if !burning && flux == 0.0 {
                continue;
            }
            let gk = p.geometry.ground_k[j * d.nx + i] as usize;
            let c = d.idx(i, j, gk);
            let pk = gk + 1;
            let exner = p.ambient.exner[pk] as f64;
            let t_fire = inp.fire_temperature_k[g] as f64;
            if fuel > 0.0 {
                let carbon = fuel * h2 * wood_carbon_mol_kg();
                let mut amounts: [f64; NS] = std::array::from_fn(|k| gas[k][c] as f64);
                chem.burn_wood(&mut amounts, carbon, t_fire);
                // The flames burn what they can of the CO and CH4 they make at their own
                // temperature; that heat is part of the fuel's heat release below.
                chem.burn_gases(&mut amounts, t_fire);
                for (k, x) in amounts.iter().enumerate() {
                    gas[k][c] = x.max(0.0) as f32;
                }
                out.fuel_carbon_mol += carbon;
            }
            let t_air = theta[c] as f64 * exner;
            let mut q = 0.0;
            if burning && t_fire > 0.0 && heat.air_fire_ratio > 0.0 {
                // eq 37-38: dT/dt = (kT - T_air)(kT / T_c), integrated exactly over the step.
                let target = heat.air_fire_ratio * t_fire;
                let rate = target / chem.combustion_temperature_k;
                let t_new = target + (t_air - target) * (-rate * dt).exp();
                let mut qr = (cap * (t_new - t_air)).max(0.0);
                if heat.limit_to_fuel_energy && fuel > 0.0 {
                    let supply =
                        heat.convective_fraction * heat.heat_of_combustion_j_kg * fuel * h2;
                    qr = qr.min(supply);
                }
                out.relaxation_j += qr;
                q += qr;
            }
            if flux != 0.0 {
                let qf = flux * h2 * dt;
                out.flux_j += qf;
                q += qf;
            }
            theta[c] = (theta[c] as f64 + q / (cap * exner)) as f32;
        }
    }
    out
}

/// Gas-phase combustion in every air cell at or above the lowest ignition temperature, with the
/// heat of eq 39. Returns the heat released (J) and whether every value written is finite.
pub fn gas_phase(s: &mut State, p: &Params) -> (f64, bool) {
    let d = p.dims;
    let chem: &Chemistry = &p.config().chemistry;
    let t_min = chem.lowest_gas_ignition_k() as f32;
    let sz = d.sz();
    let exner = &p.ambient.exner;
    let fluid = &p.geometry.fluid;
    let mut fields: Vec<&mut [f32]> = vec![&mut s.theta[..]];
    for g in s.gas.iter_mut() {
        fields.push(&mut g[..]);
    }
    let layers = layers_mut(fields, sz);
    let parts: Vec<(f64, bool)> = layers
        .into_par_iter()
        .enumerate()
        .map(|(pk, mut l)| {
            if pk < 1 || pk > d.nz {
                return (0.0, true);
            }
            let ex = exner[pk];
            let base = pk * sz;
            let mut heat = 0.0;
            let mut ok = true;
            for pj in 1..d.ny + 1 {
                let r = pj * d.sy() + 1;
                let (bad, hot) = scan_row(&l[0][r..r + d.nx], ex, t_min);
                ok &= bad == 0;
                if hot == 0 {
                    continue;
                }
                for pi in 1..d.nx + 1 {
                    let i = pj * d.sy() + pi;
                    let th = l[0][i];
                    let t = th * ex;
                    if t < t_min || fluid[base + i] == 0 {
                        continue;
                    }
                    let mut gas: [f64; NS] = std::array::from_fn(|k| l[k + 1][i] as f64);
                    let q = chem.burn_gases(&mut gas, t as f64);
                    if q > 0.0 {
                        let dt_k = Chemistry::heating_k(&gas, q);
                        l[0][i] = (th as f64 + dt_k / ex as f64) as f32;
                        for (k, x) in gas.iter().enumerate() {
                            l[k + 1][i] = x.max(0.0) as f32;
                        }
                        heat += q;
                    }
                }
            }
            (heat, ok)
        })
        .collect();
    let mut heat = 0.0;
    let mut ok = true;
    for (h, o) in parts {
        heat += h;
        ok &= o;
    }
    (heat, ok)
}

/// One row of potential temperatures `theta` (K) in a layer of Exner factor `ex`: nonzero
/// first when a value is not finite or not positive, nonzero second when a cell may burn
/// (its temperature is not below `t_min`, NaN included), as [`gas_phase`]'s per-cell tests
/// decide; a straight loop that vectorises, so rows with nothing to burn cost one pass.
#[inline(never)]
fn scan_row(theta: &[f32], ex: f32, t_min: f32) -> (u32, u32) {
    let (mut inf, mut low, mut hot) = (0u32, 0u32, 0u32);
    for &th in theta {
        inf |= crate::grid::nonfinite_bits(th);
        low |= if th > 0.0 { 0 } else { 1 };
        hot |= if th * ex < t_min { 0 } else { 1 };
    }
    (u32::from(!crate::grid::all_finite(inf)) | low, hot)
}

#[cfg(test)]
mod tests {
    use super::scan_row;

    #[test]
    fn row_scan_flags_bad_temperatures_and_cells_that_may_burn() {
        let cool = [300.0f32, 310.0, 290.0];
        assert_eq!(scan_row(&cool, 1.0, 800.0), (0, 0));
        // Hot at the Exner factor, not below it.
        assert_eq!(scan_row(&cool, 3.0, 800.0).1, 1);
        for bad in [0.0f32, -1.0, f32::INFINITY, f32::NAN] {
            let row = [300.0, bad, 300.0];
            assert_ne!(scan_row(&row, 1.0, 800.0).0, 0, "{bad}");
        }
        // A NaN takes the per-cell path (it is not below the threshold), as before.
        assert_eq!(scan_row(&[300.0, f32::NAN], 1.0, 800.0).1, 1);
        assert_eq!(scan_row(&[300.0, 900.0], 1.0, 800.0), (0, 1));
    }
}
