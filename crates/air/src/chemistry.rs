//! Gases and the stepwise combustion of paper section 3.2 (reactions 33-35, eq 36, eq 39).
//!
//! The paper's reactions 33-35 are missing from its text (DESIGN.md 4.2); they are the standard
//! ones, here applied stepwise by ignition temperature:
//!
//! 1. wood (47 % C, 46 % O, 6 % H, 1 % N by mass, the seed's "C47O46H6N" read as mass percent)
//!    in the flames: its N leaves as N2, a methane yield and the smoke of eq 36 take part of its
//!    carbon, its hydrogen burns to H2O and the rest of its carbon to CO, first with the wood's
//!    own oxygen, then with the air's O2; carbon left without oxygen leaves as soot (smoke);
//! 2. CH4 + 2 O2 -> CO2 + 2 H2O above the ignition temperature of methane;
//! 3. 2 CO + O2 -> 2 CO2 above the ignition temperature of carbon monoxide.
//!
//! Every step moves whole formula units, so the elements C, H, O and N are conserved exactly (to
//! the rounding of f64). The lumped "N2 and inert" gas is counted as N2 for the element balance
//! (argon and the other rare gases are 1.2 % of it; they take no part in any reaction).

use serde::{Deserialize, Serialize};

/// Number of gas species carried per cell.
pub const NS: usize = 7;

/// The gas species carried per cell, as amounts (mol).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Species {
    /// Oxygen O2.
    O2 = 0,
    /// Nitrogen and the other inert gases of air, lumped (counted as N2).
    N2 = 1,
    /// Carbon dioxide.
    Co2 = 2,
    /// Carbon monoxide.
    Co = 3,
    /// Methane.
    Ch4 = 4,
    /// Water vapour.
    H2o = 5,
    /// Smoke particles (soot), as mol of carbon (the paper estimates smoke from carbon, eq 36).
    Smoke = 6,
}

impl Species {
    /// All species in storage order.
    pub const ALL: [Species; NS] = [
        Species::O2,
        Species::N2,
        Species::Co2,
        Species::Co,
        Species::Ch4,
        Species::H2o,
        Species::Smoke,
    ];

    /// Storage index.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Short name used in outputs.
    pub const fn name(self) -> &'static str {
        match self {
            Species::O2 => "o2",
            Species::N2 => "n2_inert",
            Species::Co2 => "co2",
            Species::Co => "co",
            Species::Ch4 => "ch4",
            Species::H2o => "h2o",
            Species::Smoke => "smoke",
        }
    }

    /// Molar mass, kg/mol. The lumped inert gas has the molar mass that makes dry air of
    /// 21 % O2, 0.04 % CO2 and 78.96 % inert weigh M_air = 0.0289644 kg/mol (N2 with its argon).
    pub const fn molar_mass_kg_mol(self) -> f64 {
        match self {
            Species::O2 => 0.031_998,
            Species::N2 => 0.028_150,
            Species::Co2 => 0.044_009,
            Species::Co => 0.028_010,
            Species::Ch4 => 0.016_043,
            Species::H2o => 0.018_015,
            Species::Smoke => 0.012_011,
        }
    }

    /// Atoms of (C, H, O, N) in one formula unit.
    pub const fn elements(self) -> [f64; 4] {
        match self {
            Species::O2 => [0.0, 0.0, 2.0, 0.0],
            Species::N2 => [0.0, 0.0, 0.0, 2.0],
            Species::Co2 => [1.0, 0.0, 2.0, 0.0],
            Species::Co => [1.0, 0.0, 1.0, 0.0],
            Species::Ch4 => [1.0, 4.0, 0.0, 0.0],
            Species::H2o => [0.0, 2.0, 1.0, 0.0],
            Species::Smoke => [1.0, 0.0, 0.0, 0.0],
        }
    }

    /// Molar heat capacity at constant pressure, J/(mol K), a mean over 300-1000 K (NIST
    /// JANAF); used for the humid-air coefficient of eq 39. Soot is not a gas: 0.
    pub const fn molar_cp_j_mol_k(self) -> f64 {
        match self {
            Species::O2 => 31.1,
            Species::N2 => 30.0,
            Species::Co2 => 45.0,
            Species::Co => 30.2,
            Species::Ch4 => 52.0,
            Species::H2o => 36.5,
            Species::Smoke => 0.0,
        }
    }
}

/// Mass fractions of dry wood (C, O, H, N): 47 %, 46 %, 6 %, 1 % (DESIGN.md 4.1).
pub const WOOD_MASS_FRACTIONS: [f64; 4] = [0.47, 0.46, 0.06, 0.01];

/// Molar masses of the atoms C, H, O, N, kg/mol (IUPAC conventional values).
pub const ATOM_MASS_KG_MOL: [f64; 4] = [0.012_011, 0.001_008, 0.015_999, 0.014_007];

/// Atoms of (C, H, O, N) per atom of carbon in wood: (1, 1.5211, 0.7348, 0.01825).
pub fn wood_atoms_per_carbon() -> [f64; 4] {
    let c = WOOD_MASS_FRACTIONS[0] / ATOM_MASS_KG_MOL[0];
    let o = WOOD_MASS_FRACTIONS[1] / ATOM_MASS_KG_MOL[2];
    let h = WOOD_MASS_FRACTIONS[2] / ATOM_MASS_KG_MOL[1];
    let n = WOOD_MASS_FRACTIONS[3] / ATOM_MASS_KG_MOL[3];
    [1.0, h / c, o / c, n / c]
}

/// Mol of carbon in one kilogram of dry wood (39.13 mol/kg).
pub fn wood_carbon_mol_kg() -> f64 {
    WOOD_MASS_FRACTIONS[0] / ATOM_MASS_KG_MOL[0]
}

/// Total atoms of (C, H, O, N) in a gas mixture, mol.
pub fn element_totals(gas: &[f64; NS]) -> [f64; 4] {
    let mut e = [0.0; 4];
    for s in Species::ALL {
        let a = s.elements();
        for (t, x) in e.iter_mut().zip(a) {
            *t += x * gas[s.index()];
        }
    }
    e
}

/// The combustion constants.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Chemistry {
    /// Ignition temperature of the fuel bed T_ig, K (paper 5.1: 598.15 K, the lower end of the
    /// burning range; eq 36's lower bound).
    pub fuel_ignition_k: f64,
    /// Combustion temperature T_c, K (paper 5.1: 1398.15 K; eq 36's upper bound, no smoke there).
    pub combustion_temperature_k: f64,
    /// Smoke carbon per mol of fuel carbon at T_ig, the maximum of eq 36's yield. Default 0.5:
    /// paper 5.1's 10,000 mol/s of smoke against 20,000 mol/s of carbon. (Measured smoke yields
    /// of flaming wood are lower, about 0.01-0.03 kg/kg; smouldering gives 0.1 or more.)
    pub smoke_max_per_carbon: f64,
    /// Methane per mol of fuel carbon (humus and decomposition). Default 0.005: paper 5.1's
    /// 100 mol/s of methane against 20,000 mol/s of carbon.
    pub methane_per_carbon: f64,
    /// Ignition temperature of methane, K: 810 K (autoignition 537 C, NFPA 325).
    pub methane_ignition_k: f64,
    /// Ignition temperature of carbon monoxide, K: 882 K (autoignition 609 C, NFPA 325).
    pub co_ignition_k: f64,
    /// Heat of CO + 1/2 O2 -> CO2, J per mol CO: 283.0 kJ/mol (standard enthalpy of reaction).
    pub co_heat_j_mol: f64,
    /// Heat of CH4 + 2 O2 -> CO2 + 2 H2O(g), J per mol CH4: 802.3 kJ/mol (lower heating value).
    pub methane_heat_j_mol: f64,
}

impl Default for Chemistry {
    fn default() -> Self {
        Self {
            fuel_ignition_k: 598.15,
            combustion_temperature_k: 1398.15,
            smoke_max_per_carbon: 0.5,
            methane_per_carbon: 0.005,
            methane_ignition_k: 810.0,
            co_ignition_k: 882.0,
            co_heat_j_mol: 283.0e3,
            methane_heat_j_mol: 802.3e3,
        }
    }
}

impl Chemistry {
    /// Fraction of the fuel's carbon that leaves as smoke at fire temperature `t_k` (eq 36):
    /// (1 - (T - T_ig) / (T_c - T_ig)) times the maximum yield, clamped to the burning range.
    pub fn smoke_fraction(&self, t_k: f64) -> f64 {
        let tau = ((t_k - self.fuel_ignition_k)
            / (self.combustion_temperature_k - self.fuel_ignition_k))
            .clamp(0.0, 1.0);
        (1.0 - tau) * self.smoke_max_per_carbon
    }

    /// The lowest ignition temperature of the gas-phase reactions, K.
    pub fn lowest_gas_ignition_k(&self) -> f64 {
        self.methane_ignition_k.min(self.co_ignition_k)
    }

    /// Burn `carbon_mol` of wood (with the wood's own H, O and N) at fire temperature `t_fire_k`
    /// into the gas `gas` (step 1 of the module docs). The O2 it needs comes from `gas`.
    /// Returns the soot made for lack of oxygen (included in the smoke), mol.
    pub fn burn_wood(&self, gas: &mut [f64; NS], carbon_mol: f64, t_fire_k: f64) -> f64 {
        if carbon_mol <= 0.0 {
            return 0.0;
        }
        let w = wood_atoms_per_carbon();
        let mut c = carbon_mol;
        let mut h = carbon_mol * w[1];
        let o_fuel = carbon_mol * w[2];
        gas[Species::N2.index()] += 0.5 * carbon_mol * w[3];

        let ch4 = (carbon_mol * self.methane_per_carbon).min(h / 4.0).min(c);
        c -= ch4;
        h -= 4.0 * ch4;
        let smoke = (carbon_mol * self.smoke_fraction(t_fire_k)).min(c);
        c -= smoke;

        // Oxygen atoms available: the wood's own, then the air's.
        let o_avail = o_fuel + 2.0 * gas[Species::O2.index()];
        let water = (0.5 * h).min(o_avail);
        let mut h_left = h - 2.0 * water;
        let co = c.min(o_avail - water);
        let mut c_left = c - co;
        // Hydrogen with no oxygen left stays bound to carbon as methane (validation keeps the
        // yields small enough that carbon is always there for it: see `Params` checks).
        let extra_ch4 = (0.25 * h_left).min(c_left);
        h_left -= 4.0 * extra_ch4;
        c_left -= extra_ch4;
        debug_assert!(
            h_left.abs() <= 1e-9 * carbon_mol,
            "hydrogen left unbound: {h_left}"
        );
        let o_used = water + co;
        gas[Species::O2.index()] += 0.5 * (o_fuel - o_used);
        gas[Species::H2o.index()] += water;
        gas[Species::Co.index()] += co;
        gas[Species::Ch4.index()] += ch4 + extra_ch4;
        gas[Species::Smoke.index()] += smoke + c_left;
        c_left
    }

    /// Gas-phase reactions at temperature `t_k` (steps 2 and 3 of the module docs), in order of
    /// ignition temperature; each goes as far as its reactants allow. Returns the heat released, J.
    pub fn burn_gases(&self, gas: &mut [f64; NS], t_k: f64) -> f64 {
        let mut heat = 0.0;
        let methane_first = self.methane_ignition_k <= self.co_ignition_k;
        for step in 0..2 {
            let methane = (step == 0) == methane_first;
            if methane && t_k >= self.methane_ignition_k {
                let x = gas[Species::Ch4.index()]
                    .min(0.5 * gas[Species::O2.index()])
                    .max(0.0);
                gas[Species::Ch4.index()] -= x;
                gas[Species::O2.index()] -= 2.0 * x;
                gas[Species::Co2.index()] += x;
                gas[Species::H2o.index()] += 2.0 * x;
                heat += x * self.methane_heat_j_mol;
            } else if !methane && t_k >= self.co_ignition_k {
                let y = gas[Species::Co.index()]
                    .min(2.0 * gas[Species::O2.index()])
                    .max(0.0);
                gas[Species::Co.index()] -= y;
                gas[Species::O2.index()] -= 0.5 * y;
                gas[Species::Co2.index()] += y;
                heat += y * self.co_heat_j_mol;
            }
        }
        heat
    }

    /// The humid-air coefficient mu_moist of eq 39: the mixture's heat capacity over that of the
    /// same amount of dry air (> 1 with water vapour, CO2 or CH4 in it).
    pub fn moist_coefficient(gas: &[f64; NS]) -> f64 {
        let mut n = 0.0;
        let mut cp = 0.0;
        for s in Species::ALL {
            if s != Species::Smoke {
                n += gas[s.index()];
                cp += gas[s.index()] * s.molar_cp_j_mol_k();
            }
        }
        if n <= 0.0 {
            1.0
        } else {
            // The species' capacities are 300-1000 K means; normalise by dry air's on the same
            // basis so that dry air itself gives exactly 1.
            let dry = 0.21 * Species::O2.molar_cp_j_mol_k()
                + 0.7896 * Species::N2.molar_cp_j_mol_k()
                + 0.0004 * Species::Co2.molar_cp_j_mol_k();
            (cp / n) / dry
        }
    }

    /// Temperature rise of eq 39 for `heat_j` released in the gas `gas`:
    /// dT = q_c n_c / (mu_moist C_p n_a), with C_p the molar heat capacity of dry air.
    pub fn heating_k(gas: &[f64; NS], heat_j: f64) -> f64 {
        let n_a: f64 = gas[..Species::Smoke.index()].iter().sum();
        if n_a <= 0.0 {
            return 0.0;
        }
        let cp_molar = crate::atmosphere::CP_AIR * airattack_core::consts::M_AIR;
        heat_j / (Self::moist_coefficient(gas) * cp_molar * n_a)
    }
}

/// Mole fractions of dry air (O2, CO2, lumped inert) used for the ambient gas.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AirComposition {
    /// O2 mole fraction (paper 5.1: 21 mol in 100).
    pub o2: f64,
    /// CO2 mole fraction (paper 5.1: 0.04 mol in 100).
    pub co2: f64,
    /// N2 + inert mole fraction (paper 5.1: 78.96 mol in 100).
    pub inert: f64,
}

impl Default for AirComposition {
    fn default() -> Self {
        Self {
            o2: 0.21,
            co2: 0.0004,
            inert: 0.7896,
        }
    }
}

impl AirComposition {
    /// The gas of `n_mol` of this air.
    pub fn gas(&self, n_mol: f64) -> [f64; NS] {
        let mut g = [0.0; NS];
        g[Species::O2.index()] = self.o2 * n_mol;
        g[Species::Co2.index()] = self.co2 * n_mol;
        g[Species::N2.index()] = self.inert * n_mol;
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn air100() -> [f64; NS] {
        AirComposition::default().gas(100.0)
    }

    fn assert_elements_equal(a: [f64; 4], b: [f64; 4]) {
        for k in 0..4 {
            assert!(
                (a[k] - b[k]).abs() <= 1e-12 * a[k].abs().max(1.0),
                "element {k}: {a:?} vs {b:?}"
            );
        }
    }

    #[test]
    fn wood_mass_percent_gives_the_expected_atom_ratios() {
        let w = wood_atoms_per_carbon();
        assert!((w[1] - 1.5211).abs() < 1e-3 && (w[2] - 0.7348).abs() < 1e-3);
        assert!((w[3] - 0.018245).abs() < 1e-5);
        let mass: f64 = (0..4)
            .map(|k| w[k] * ATOM_MASS_KG_MOL[[0, 1, 2, 3][k]])
            .sum();
        assert!((wood_carbon_mol_kg() * mass - 1.0).abs() < 1e-12);
    }

    #[test]
    fn dry_air_of_the_default_composition_weighs_m_air() {
        let g = AirComposition::default().gas(1.0);
        let m: f64 = Species::ALL
            .iter()
            .map(|s| g[s.index()] * s.molar_mass_kg_mol())
            .sum();
        assert!((m - airattack_core::consts::M_AIR).abs() < 2e-6, "{m}");
    }

    #[test]
    fn burning_wood_conserves_every_element_at_any_temperature_and_oxygen_supply() {
        let chem = Chemistry::default();
        let w = wood_atoms_per_carbon();
        for carbon in [0.1, 5.0, 30.0, 500.0] {
            for t in [500.0, 598.15, 700.0, 850.0, 900.0, 1200.0, 1398.15, 1600.0] {
                let mut g = air100();
                g[Species::Ch4.index()] = 1.0;
                let mut before = element_totals(&g);
                for k in 0..4 {
                    before[k] += carbon * w[[0, 1, 2, 3][k]];
                }
                chem.burn_wood(&mut g, carbon, t);
                chem.burn_gases(&mut g, t);
                assert_elements_equal(before, element_totals(&g));
                assert!(g.iter().all(|&x| x >= -1e-12), "negative amount {g:?}");
            }
        }
    }

    #[test]
    fn eq36_smoke_falls_linearly_from_maximum_at_ignition_to_zero_at_combustion_temperature() {
        let c = Chemistry::default();
        assert_eq!(c.smoke_fraction(598.15), 0.5);
        assert!((c.smoke_fraction(998.15) - 0.25).abs() < 1e-12);
        assert_eq!(c.smoke_fraction(1398.15), 0.0);
        assert_eq!(c.smoke_fraction(2000.0), 0.0);
        assert_eq!(c.smoke_fraction(300.0), 0.5);
    }

    #[test]
    fn gases_do_not_react_below_their_ignition_temperatures() {
        let c = Chemistry::default();
        let mut g = air100();
        g[Species::Co.index()] = 2.0;
        g[Species::Ch4.index()] = 1.0;
        let g0 = g;
        assert_eq!(c.burn_gases(&mut g, 800.0), 0.0);
        assert_eq!(g, g0);
        let q = c.burn_gases(&mut g, 850.0);
        assert_eq!(g[Species::Ch4.index()], 0.0);
        assert_eq!(g[Species::Co.index()], 2.0);
        assert!((q - 802.3e3).abs() < 1e-6);
    }

    #[test]
    fn oxygen_starved_wood_leaves_soot_and_no_negative_oxygen() {
        let c = Chemistry::default();
        let mut g = [0.0; NS];
        g[Species::O2.index()] = 0.1;
        g[Species::N2.index()] = 10.0;
        let soot = c.burn_wood(&mut g, 10.0, 1398.15);
        assert!(soot > 0.0);
        assert!(g[Species::O2.index()].abs() < 1e-12);
        assert!(g[Species::Smoke.index()] >= soot);
    }

    #[test]
    fn eq39_heating_of_dry_air_uses_its_molar_heat_capacity() {
        let g = air100();
        let mu = Chemistry::moist_coefficient(&g);
        assert!((mu - 1.0).abs() < 1e-12);
        let dt = Chemistry::heating_k(&g, 29_110.0);
        assert!((dt - 29_110.0 / (100.0 * 1005.0 * 0.0289644)).abs() < 1e-9);
        let mut wet = g;
        wet[Species::H2o.index()] = 20.0;
        assert!(Chemistry::moist_coefficient(&wet) > 1.0);
    }
}
