//! Closed-form factors of the fire model and the empirical references it is checked against.
//!
//! Wind and slope factors are the Wang Zhengfei forms the paper uses (eqs 16-17); eq 22 is the
//! flame-height correction of fuel consumption; eqs 8-9 the sub-cell correction and burn-out
//! time. Alexander (1985) and Cruz et al. (2005) are the references of VALIDATION.md.

/// Total mass of the trees in a cell, dry fuel plus water: `a^2 (rho + H_mu rho)` (eq 1), kg.
pub fn cell_mass_eq1(a_m: f64, rho_kg_m2: f64, h_mu: f64) -> f64 {
    a_m * a_m * (rho_kg_m2 + h_mu * rho_kg_m2)
}

/// Sub-cell scale n = a / dis (eq 3) and the mean time for the flame to pass between trees,
/// t_dis = t_a / n (eq 4), s.
pub fn tree_passage_time_eq4(t_a_s: f64, a_m: f64, dis_m: f64) -> f64 {
    t_a_s / (a_m / dis_m)
}

/// Radiant power of a cell's flame face, `P_f = sigma T_c^4 S_f` with `S_f = a h_f` (eqs 10-11), W.
pub fn flame_power_eq10(t_c_k: f64, a_m: f64, h_f_m: f64) -> f64 {
    airattack_core::consts::SIGMA * t_c_k.powi(4) * a_m * h_f_m
}

/// Time for the front to cross a cell, `t_a = Q_ig / P_ft` (eq 14) with `P_ft = Phi_ft P_f`
/// (eq 13) and `Q_ig = a^2 q_ig`, `q_ig` the ignition energy per unit area (J/m^2), s.
pub fn crossing_time_eq14(a_m: f64, q_ig_j_m2: f64, phi_ft: f64, p_f_w: f64) -> f64 {
    a_m * a_m * q_ig_j_m2 / (phi_ft * p_f_w)
}

/// Wind factor K_w = exp(k_w V cos(theta_w)) (paper eq 16).
///
/// `k_w_s_m`: wind constant, s/m; `v_mps`: wind speed at the fuel bed, m/s; `cos_theta`:
/// cosine of the angle between the wind's horizontal projection and the spread direction.
#[inline]
pub fn k_wind(k_w_s_m: f32, v_mps: f32, cos_theta: f32) -> f32 {
    (k_w_s_m * v_mps * cos_theta).exp()
}

/// Slope factor K_t = exp(+-k_t tan(|theta|)^1.2) (paper eq 17): `+` upslope (tan > 0),
/// `-` downslope. `tan_theta` is the tangent of the slope angle along the spread direction.
#[inline]
pub fn k_slope(k_t: f32, tan_theta: f32) -> f32 {
    let m = k_t * tan_theta.abs().powf(1.2);
    if tan_theta >= 0.0 {
        m.exp()
    } else {
        (-m).exp()
    }
}

/// Paper eq 18: the slope angle toward neighbour i as the mean of the forward angle (to i) and
/// the backward angle (from the opposite neighbour j, eq 19), over the distance d of eq 20, rad.
pub fn slope_angle_eq18(h_alt_i: f64, h_alt: f64, h_alt_j: f64, d_m: f64) -> f64 {
    (((h_alt_i - h_alt) / d_m).atan() + ((h_alt - h_alt_j) / d_m).atan()) / 2.0
}

/// Flame-height correction of fuel consumption phi_wt (paper eq 22).
///
/// `k`: the product K_w K_t along the cell's spread direction; `h_f0_m`: flame height on flat
/// ground without wind, m; `h_t_m`: fuel-bed thickness, m. Needs `h_f0_m > h_t_m`.
pub fn phi_wt(k: f32, h_f0_m: f32, h_t_m: f32) -> f32 {
    debug_assert!(h_f0_m > h_t_m);
    ((k * (h_f0_m - h_t_m).powf(2.17)).powf(0.46) + h_t_m) / h_f0_m
}

/// Burn-out time t_r (paper eq 9) with phi_rho = 1: `ln(rho0/rho_ext) / (phi_wt A e^(-E/(R T_c)))`,
/// s. `rate_per_s` is `A e^(-E/(R T_c))`.
pub fn burnout_time_eq9(rho0_over_rho_ext: f32, phi_wt: f32, rate_per_s: f32) -> f32 {
    rho0_over_rho_ext.ln() / (phi_wt * rate_per_s)
}

/// Sub-cell correction phi_rho = (1 + t_a floor(n) / (n t_r))^-1 (paper eq 8), n = a / dis
/// (eq 3); `t_a_s` the time for the front to cross the cell (eq 2), `t_r_s` from eq 9.
pub fn phi_rho(t_a_s: f32, n: f32, t_r_s: f32) -> f32 {
    1.0 / (1.0 + t_a_s * n.floor() / (n * t_r_s))
}

/// Length-to-breadth ratio of a wind-driven fire, Alexander (1985) as used by the Canadian FBP
/// system: `1 + 8.729 (1 - exp(-0.030 W))^2.155`, W the 10-m open wind in km/h.
pub fn alexander_lb(w10_kmh: f64) -> f64 {
    1.0 + 8.729 * (1.0 - (-0.030 * w10_kmh.max(0.0)).exp()).powf(2.155)
}

/// Active crown fire rate of spread, Cruz, Alexander & Wakimoto (2005), m/min:
/// `11.02 U10^0.90 CBD^0.19 exp(-0.17 EFFM)`, U10 in km/h, CBD in kg/m^3, EFFM in percent.
pub fn cruz_2005_cros(u10_kmh: f64, cbd_kg_m3: f64, effm_pct: f64) -> f64 {
    11.02 * u10_kmh.powf(0.90) * cbd_kg_m3.powf(0.19) * (-0.17 * effm_pct).exp()
}

/// Eccentricity of an ellipse of length-to-breadth ratio `lb` (>= 1).
pub fn eccentricity(lb: f64) -> f64 {
    (1.0 - 1.0 / (lb * lb)).max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    // VALIDATION.md: K_w(5 m/s) = 2.4388, K_w(10 m/s) = 5.9477, K_t(20 deg) = 2.8593 / 0.3497.
    #[test]
    fn wang_wind_factor_matches_reference_values() {
        assert!((k_wind(0.1783, 5.0, 1.0) - 2.4388).abs() < 1e-3);
        assert!((k_wind(0.1783, 10.0, 1.0) - 5.9477).abs() < 2e-3);
        assert!((k_wind(0.1783, 10.0, 0.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn wang_slope_factor_matches_reference_values_up_and_down() {
        let t = 20f32.to_radians().tan();
        assert!((k_slope(3.533, t) - 2.8593).abs() < 1e-3);
        assert!((k_slope(3.533, -t) - 0.3497).abs() < 1e-4);
    }

    #[test]
    fn eqs_1_4_10_14_agree_with_hand_values() {
        // 20 m cell, 3 kg/m^2 at H = 0.9: 400 * 5.7 = 2280 kg.
        assert!((cell_mass_eq1(20.0, 3.0, 0.9) - 2280.0).abs() < 1e-9);
        assert!((tree_passage_time_eq4(100.0, 20.0, 4.0) - 20.0).abs() < 1e-12);
        let pf = flame_power_eq10(1398.15, 20.0, 24.0);
        assert!((pf - 5.670374419e-8 * 1398.15f64.powi(4) * 480.0).abs() < 1e-3);
        // R = a / t_a equals sigma T^4 Phi h_f / q_ig.
        let ta = crossing_time_eq14(20.0, 8.47e6, 0.286, pf);
        let r = 5.670374419e-8 * 1398.15f64.powi(4) * 0.286 * 24.0 / 8.47e6;
        assert!((20.0 / ta - r).abs() < 1e-9);
    }

    #[test]
    fn eq18_on_a_plane_gives_the_plane_angle() {
        let tan = 0.25;
        let th = slope_angle_eq18(20.0 * tan, 0.0, -20.0 * tan, 20.0);
        assert!((th - (0.25f64).atan()).abs() < 1e-12);
    }

    #[test]
    fn phi_wt_is_one_without_wind_or_slope_and_grows_with_k() {
        assert!((phi_wt(1.0, 24.0, 15.0) - 1.0).abs() < 0.01);
        assert!(phi_wt(3.0, 24.0, 15.0) > 1.2);
    }

    #[test]
    fn phi_rho_lengthens_burning_by_the_crossing_time() {
        // floor(n)/n = 1 for integer n: burning lasts t_r / phi_rho = t_r + t_a.
        let p = phi_rho(20.0, 5.0, 60.0);
        assert!((60.0 / p - 80.0).abs() < 1e-4);
    }

    #[test]
    fn alexander_and_cruz_reproduce_their_published_check_values() {
        assert!((alexander_lb(20.0) - 2.571).abs() < 2e-3);
        assert!((cruz_2005_cros(22.2, 0.18, 4.0) - 65.63).abs() < 0.05);
    }
}
