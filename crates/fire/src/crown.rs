//! Crown fire: when a surface fire climbs into the canopy and how fast the crown fire then runs,
//! as FlamMap and FARSITE decide it (Scott & Reinhardt 2001, "Assessing crown fire potential by
//! linking models of surface and crown fire behavior", USDA FS RMRS-RP-29).
//!
//! - Initiation (Van Wagner 1977, "Conditions for the start and spread of crown fire", Can. J.
//!   For. Res. 7: 23-34, eq 4): a surface fire of Byram intensity `I_s >= I_0 =
//!   (0.010 CBH (460 + 25.9 FMC))^1.5` kW/m ignites the canopy ([`critical_surface_intensity_kw_m`]).
//! - Active spread (Van Wagner 1977, eq 6): a crown fire sustains itself when its rate reaches
//!   `R'_a = 3.0 / CBD` m/min ([`critical_active_ros_m_min`]); its ratio `CAC = CROS_A / R'_a`
//!   is Cruz, Alexander & Wakimoto's (2005, "Development and testing of models for predicting
//!   crown fire rate of spread in conifer forest stands", Can. J. For. Res. 35: 1626-1639)
//!   criterion for active (CAC >= 1) against passive crown fire.
//! - Rates: active `CROS_A` is Cruz et al.'s (2005) eq 5 ([`crate::factors::cruz_2005_cros`]);
//!   passive `CROS_P = CROS_A exp(-CAC)` is their eq 7 ([`passive_crown_ros_m_min`]). Chosen over
//!   Scott & Reinhardt's CFB blend because it needs no second (Rothermel 1991) crown model and
//!   is continuous with CROS_A's inputs; it is what Cruz et al. fitted on the same data set.
//! - Crown fraction burned of a passive crown fire: the Canadian FBP system's
//!   `CFB = 1 - exp(-0.23 (R - RSO))` (Forestry Canada Fire Danger Group 1992, ST-X-3, eq 58; Van
//!   Wagner 1993), R the surface fire's rate and RSO = I_0 / H_A the critical surface rate, both
//!   in m/min ([`crown_fraction_burned`]); an active crown fire burns the whole canopy (CFB = 1,
//!   Scott & Reinhardt's CFB at R >= R'_SA).
//! - Byram (1959): `I = H_A R` with H_A the heat per unit area of the flaming front (Rothermel's
//!   I_R t_r for surface fuel, plus CFB x canopy load x heat of combustion in a crown fire), and
//!   the flame length `L = 0.0775 I^0.46` m (Byram 1959 as BehavePlus uses it,
//!   [`byram_flame_length_m`]) with its inverse.

use crate::factors::cruz_2005_cros;
use crate::fire_type::FireType;

/// Van Wagner's (1977) critical surface fire intensity for crown ignition, kW/m, at canopy base
/// height `cbh_m` (m) and foliar moisture content `fmc_pct` (%): `(0.010 CBH (460 + 25.9
/// FMC))^1.5` (Van Wagner 1977 eq 4 with C = 0.010, Scott & Reinhardt 2001 eq 11). BehavePlus
/// floors CBH at 0.1 m and FMC at 30 %; so does this.
pub fn critical_surface_intensity_kw_m(cbh_m: f64, fmc_pct: f64) -> f64 {
    let (z, m) = (cbh_m.max(0.1), fmc_pct.max(30.0));
    (0.010 * z * (460.0 + 25.9 * m)).powf(1.5)
}

/// Van Wagner's (1977) critical rate of spread for active crown fire, `R'_a = 3.0 / CBD` m/min
/// (the mass-flow rate of 0.05 kg/m^2/s through the crown, Scott & Reinhardt 2001 eq 12);
/// infinite without canopy bulk density.
pub fn critical_active_ros_m_min(cbd_kg_m3: f64) -> f64 {
    if cbd_kg_m3 > 0.0 {
        3.0 / cbd_kg_m3
    } else {
        f64::INFINITY
    }
}

/// Cruz et al.'s (2005) criterion for active spread, `CAC = CROS_A / R'_a`.
pub fn criterion_for_active_crowning(cros_a_m_min: f64, cbd_kg_m3: f64) -> f64 {
    cros_a_m_min / critical_active_ros_m_min(cbd_kg_m3)
}

/// Cruz et al.'s (2005) passive crown fire rate, `CROS_P = CROS_A exp(-CAC)`, m/min.
pub fn passive_crown_ros_m_min(cros_a_m_min: f64, cbd_kg_m3: f64) -> f64 {
    cros_a_m_min * (-criterion_for_active_crowning(cros_a_m_min, cbd_kg_m3)).exp()
}

/// Crown fraction burned of a passive crown fire (FBP system, ST-X-3 eq 58):
/// `1 - exp(-0.23 (R - RSO))` with the surface rate `r_m_min` and the critical surface rate
/// `rso_m_min` (m/min); 0 below RSO, at most 1.
pub fn crown_fraction_burned(r_m_min: f64, rso_m_min: f64) -> f64 {
    (1.0 - (-0.23 * (r_m_min - rso_m_min)).exp()).clamp(0.0, 1.0)
}

/// Byram's (1959) flame length, `L = 0.0775 I^0.46` m, at fireline intensity `i_kw_m` (kW/m).
pub fn byram_flame_length_m(i_kw_m: f64) -> f64 {
    0.0775 * i_kw_m.max(0.0).powf(0.46)
}

/// The fireline intensity whose Byram flame length is `l_m`, kW/m (inverse of
/// [`byram_flame_length_m`]).
pub fn byram_intensity_kw_m(l_m: f64) -> f64 {
    (l_m.max(0.0) / 0.0775).powf(1.0 / 0.46)
}

/// What one canopy cell does when a surface fire of normal rate `r_surface_mps` reaches it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrownOutcome {
    /// Surface, passive or active.
    pub fire_type: FireType,
    /// Fraction of the canopy fuel consumed (0 in a surface fire).
    pub cfb: f64,
    /// The crown fire's head rate (Cruz's CROS_A or CROS_P), m/s; 0 in a surface fire.
    pub crown_head_mps: f64,
    /// Surface fireline intensity `H_A R`, kW/m.
    pub surface_kw_m: f64,
}

/// One canopy cell's canopy and surface heat, as the ignition test reads them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanopyCell {
    /// Canopy base height, m.
    pub cbh_m: f64,
    /// Canopy bulk density, kg/m^3.
    pub cbd_kg_m3: f64,
    /// Foliar moisture content, %.
    pub fmc_pct: f64,
    /// Dead fine fuel moisture (Cruz's EFFM), %.
    pub effm_pct: f64,
    /// Heat per unit area of the surface fire's flaming front H_A, J/m^2.
    pub surface_heat_j_m2: f64,
}

/// Scott & Reinhardt's (2001) linkage at one cell: the surface intensity `H_A R` against Van
/// Wagner's I_0 (surface fire below it), then Cruz et al.'s (2005) CAC for active (>= 1) or
/// passive crown fire, at the 10-m open wind `u10_mps` driving the cell.
pub fn crown_outcome(c: &CanopyCell, r_surface_mps: f64, u10_mps: f64) -> CrownOutcome {
    let surface_kw_m = c.surface_heat_j_m2 * r_surface_mps / 1000.0;
    let i0 = critical_surface_intensity_kw_m(c.cbh_m, c.fmc_pct);
    if surface_kw_m < i0 || c.cbd_kg_m3 <= 0.0 {
        return CrownOutcome {
            fire_type: FireType::Surface,
            cfb: 0.0,
            crown_head_mps: 0.0,
            surface_kw_m,
        };
    }
    let cros_a = cruz_2005_cros(u10_mps.max(0.0) * 3.6, c.cbd_kg_m3, c.effm_pct);
    if criterion_for_active_crowning(cros_a, c.cbd_kg_m3) >= 1.0 {
        return CrownOutcome {
            fire_type: FireType::Active,
            cfb: 1.0,
            crown_head_mps: cros_a / 60.0,
            surface_kw_m,
        };
    }
    let rso_m_min = if c.surface_heat_j_m2 > 0.0 {
        i0 * 1000.0 / c.surface_heat_j_m2 * 60.0
    } else {
        f64::INFINITY
    };
    CrownOutcome {
        fire_type: FireType::Passive,
        cfb: crown_fraction_burned(r_surface_mps * 60.0, rso_m_min),
        crown_head_mps: passive_crown_ros_m_min(cros_a, c.cbd_kg_m3) / 60.0,
        surface_kw_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn van_wagner_initiation_intensity_matches_hand_arithmetic() {
        // CBH 6 m, FMC 100 %: 0.010 x 6 x (460 + 2590) = 183; 183^1.5 = 2475.6 kW/m.
        let i0 = critical_surface_intensity_kw_m(6.0, 100.0);
        assert!((i0 - 183f64.powf(1.5)).abs() < 1e-9);
        assert!((i0 - 2475.6).abs() < 0.1, "{i0}");
        // Grows with CBH and FMC; the floors hold.
        assert!(critical_surface_intensity_kw_m(8.0, 100.0) > i0);
        assert!(critical_surface_intensity_kw_m(6.0, 120.0) > i0);
        assert_eq!(
            critical_surface_intensity_kw_m(0.0, 10.0),
            critical_surface_intensity_kw_m(0.1, 30.0)
        );
    }

    #[test]
    fn critical_active_rate_is_three_over_cbd() {
        assert!((critical_active_ros_m_min(0.15) - 20.0).abs() < 1e-12);
        assert!(critical_active_ros_m_min(0.0).is_infinite());
    }

    #[test]
    fn passive_rate_is_below_active_and_tends_to_it_at_low_cac() {
        let a = 10.0;
        let p = passive_crown_ros_m_min(a, 0.05); // CAC = 10 / 60
        assert!(p < a && p > 0.8 * a, "{p}");
        assert!((p - a * (-a / 60.0f64).exp()).abs() < 1e-12);
    }

    #[test]
    fn crown_fraction_burned_runs_from_zero_at_rso_to_one() {
        assert_eq!(crown_fraction_burned(2.0, 3.0), 0.0);
        assert!(
            (crown_fraction_burned(3.0 + 1.0 / 0.23, 3.0) - (1.0 - (-1f64).exp())).abs() < 1e-12
        );
        assert!(crown_fraction_burned(100.0, 3.0) > 0.999);
    }

    #[test]
    fn byram_flame_length_and_intensity_are_inverse() {
        // 1000 kW/m -> 0.0775 x 1000^0.46 = 1.859 m.
        let l = byram_flame_length_m(1000.0);
        assert!((l - 0.0775 * 1000f64.powf(0.46)).abs() < 1e-12 && (l - 1.859).abs() < 1e-3);
        assert!((byram_intensity_kw_m(l) - 1000.0).abs() < 1e-6);
    }

    #[test]
    fn a_weak_surface_fire_stays_on_the_surface_and_a_strong_one_crowns() {
        let c = CanopyCell {
            cbh_m: 2.0,
            cbd_kg_m3: 0.15,
            fmc_pct: 100.0,
            effm_pct: 8.0,
            surface_heat_j_m2: 5.0e6,
        };
        let i0 = critical_surface_intensity_kw_m(2.0, 100.0);
        let r_i0 = i0 * 1000.0 / c.surface_heat_j_m2;
        let weak = crown_outcome(&c, 0.9 * r_i0, 30.0 / 3.6);
        assert_eq!(weak.fire_type, FireType::Surface);
        // 30 km/h: Cruz's CROS_A = 42.1 m/min > R'_a = 20 m/min: active.
        let strong = crown_outcome(&c, 1.1 * r_i0, 30.0 / 3.6);
        assert_eq!(strong.fire_type, FireType::Active);
        assert!((strong.crown_head_mps * 60.0 - cruz_2005_cros(30.0, 0.15, 8.0)).abs() < 1e-9);
        // 10 km/h: CROS_A = 15.7 m/min < 20: passive, slower than active.
        let calm = crown_outcome(&c, 1.1 * r_i0, 10.0 / 3.6);
        assert_eq!(calm.fire_type, FireType::Passive);
        assert!(calm.crown_head_mps * 60.0 < cruz_2005_cros(10.0, 0.15, 8.0));
        assert!(calm.cfb > 0.0 && calm.cfb < 1.0);
    }
}
