//! Section aerodynamics shared by rotor blade elements and fixed surfaces (paper eqs 52-54).
//!
//! An element moves through the air with velocity V; its tangential (chordwise) speed is
//! U_T = V . t and its normal speed U_P = V . n (n the "up" normal of the section, so U_P > 0
//! means the element climbs through the air and sees the flow from above). The inflow angle is
//! phi = atan2(U_P, U_T), the angle of attack alpha = theta - phi for a section pitched by
//! theta, and lift (perpendicular to the relative flow) and drag (along it), eqs 52-53, resolve
//! to
//!
//!   F_n =  q' U (C_L U_T - C_D U_P),   F_t = -q' U (C_L U_P + C_D U_T),   q' = rho c dr / 2,
//!
//! with U^2 = U_T^2 + U_P^2. The spanwise velocity component is dropped (the independence
//! principle, as eq 60 does for the fuselage).

use std::f64::consts::PI;

/// A section's lift and drag polar: linear lift to stall, then a smooth blend over
/// `stall_blend_rad` into flat-plate values that hold for any angle (reverse flow included).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Airfoil {
    /// Lift-curve slope a, per rad.
    pub lift_slope_prad: f64,
    /// Lift coefficient at zero angle (camber).
    pub cl0: f64,
    /// Zero-lift profile drag c_d0.
    pub cd0: f64,
    /// Quadratic profile-drag coefficient: c_d = c_d0 + c_d2 alpha^2.
    pub cd2: f64,
    /// Induced-drag factor K: c_d += K c_l^2 (0 for a rotor element, whose induced drag comes
    /// from the inflow angle).
    pub k_induced: f64,
    /// Stall angle of attack, rad (where c_l = cl0 + a alpha_s peaks).
    pub alpha_stall_rad: f64,
    /// Width of the blend from attached to flat-plate flow, rad.
    pub stall_blend_rad: f64,
}

impl Airfoil {
    /// (c_l, c_d) at angle of attack `alpha` (rad, any value; wrapped to (-pi, pi]).
    #[inline(always)]
    pub fn coefficients(&self, alpha: f64) -> (f64, f64) {
        if alpha.abs() <= self.alpha_stall_rad {
            let cl = self.cl0 + self.lift_slope_prad * alpha;
            (
                cl,
                self.cd0 + self.cd2 * alpha * alpha + self.k_induced * cl * cl,
            )
        } else {
            self.stalled(alpha)
        }
    }

    /// The post-stall branch of [`Airfoil::coefficients`] (kept out of line: it is rare).
    #[cold]
    #[inline(never)]
    fn stalled(&self, alpha: f64) -> (f64, f64) {
        let a = if alpha > PI {
            alpha - 2.0 * PI
        } else if alpha <= -PI {
            alpha + 2.0 * PI
        } else {
            alpha
        };
        let aa = a.abs();
        if aa <= self.alpha_stall_rad {
            let cl = self.cl0 + self.lift_slope_prad * a;
            (cl, self.cd0 + self.cd2 * a * a + self.k_induced * cl * cl)
        } else {
            let s = a.signum();
            let cl_s = self.cl0 + self.lift_slope_prad * self.alpha_stall_rad * s;
            let cd_s =
                self.cd0 + self.cd2 * self.alpha_stall_rad.powi(2) + self.k_induced * cl_s * cl_s;
            let (sa, ca) = a.sin_cos();
            // Flat plate: normal-force coefficient ~2 sin(alpha) split into lift and drag.
            let cl_fp = 2.0 * sa * ca * 0.9;
            let cd_fp = self.cd0 + 1.8 * sa * sa;
            let w = ((aa - self.alpha_stall_rad) / self.stall_blend_rad).min(1.0);
            ((1.0 - w) * cl_s + w * cl_fp, (1.0 - w) * cd_s + w * cd_fp)
        }
    }
}

/// atan(t) for |t| <= tan(pi/8) by its odd Taylor series through t^15 (error < 1.8e-8),
/// evaluated by Estrin's scheme in t^2 (a short dependency chain).
#[inline(always)]
fn atan_series(t: f64) -> f64 {
    let u = t * t;
    let u2 = u * u;
    let u4 = u2 * u2;
    let p01 = -1.0 / 3.0 + u * (1.0 / 5.0);
    let p23 = -1.0 / 7.0 + u * (1.0 / 9.0);
    let p45 = -1.0 / 11.0 + u * (1.0 / 13.0);
    let p6 = -1.0 / 15.0;
    let p = (p01 + u2 * p23) + u4 * (p45 + u2 * p6);
    t + t * u * p
}

/// atan2 to within 3e-8 rad over the whole plane, without a libm call (the blade-element loop
/// spends most of its time here otherwise). Octant reduction to |t| <= tan(pi/8), then the
/// odd Taylor series of atan through t^15 (truncation < t^17/17 = 1.8e-8).
#[inline(always)]
pub fn fast_atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den, swap) = if ay <= ax {
        (ay, ax, false)
    } else {
        (ax, ay, true)
    };
    if den == 0.0 {
        return 0.0;
    }
    let mut t = num / den;
    let mut base = 0.0;
    if t > 0.414_213_562_373_095_1 {
        t = (t - 1.0) / (t + 1.0);
        base = FRAC_PI_4;
    }
    let mut a = base + atan_series(t);
    if swap {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = std::f64::consts::PI - a;
    }
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// Normal and tangential force of one element (eqs 52-54 resolved into the section's n and t
/// axes) for tangential speed `ut`, normal speed `up`, section pitch `theta`, and
/// `q_prime = rho c dr / 2`. Returns (F_n, F_t); `cl_extra`/`cd_extra` add control-surface
/// increments (eq 68).
#[inline(always)]
pub fn element_force(
    foil: &Airfoil,
    ut: f64,
    up: f64,
    theta: f64,
    q_prime: f64,
    cl_extra: f64,
    cd_extra: f64,
) -> (f64, f64) {
    let u2 = ut * ut + up * up;
    if u2 < 1e-12 {
        return (0.0, 0.0);
    }
    let u = u2.sqrt();
    // Inflow angle: for |phi| < 45 deg (the usual case) by the half-angle identity
    // tan(phi/2) = U_P / (U + U_T), which needs no octant reduction.
    let phi = if ut > up.abs() {
        2.0 * atan_series(up / (u + ut))
    } else {
        fast_atan2(up, ut)
    };
    let (cl, cd) = foil.coefficients(theta - phi);
    let (cl, cd) = (cl + cl_extra, cd + cd_extra);
    let k = q_prime * u;
    (k * (cl * ut - cd * up), -k * (cl * up + cd * ut))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn foil() -> Airfoil {
        Airfoil {
            lift_slope_prad: 5.73,
            cl0: 0.0,
            cd0: 0.0087,
            cd2: 0.4,
            k_induced: 0.0,
            alpha_stall_rad: 0.24,
            stall_blend_rad: 0.17,
        }
    }

    #[test]
    fn fast_atan2_matches_libm_everywhere() {
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            let a = (i as f64 / 1000.0 - 1.0) * std::f64::consts::PI * 0.999_999;
            for r in [1e-3, 1.0, 250.0] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max((fast_atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 3e-8, "{worst}");
        // The half-angle path of element_force, up to its 45-degree edge.
        for i in 0..=1000 {
            let phi = (i as f64 / 1000.0 - 0.5) * std::f64::consts::FRAC_PI_2 * 0.999;
            let (up, ut) = (phi.sin() * 80.0, phi.cos() * 80.0);
            let h = up / (80.0 + ut);
            assert!((2.0 * atan_series(h) - phi).abs() < 4e-8);
        }
        assert_eq!(fast_atan2(0.0, 0.0), 0.0);
        assert!((fast_atan2(1.0, 0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn polar_is_linear_below_stall_and_continuous_through_it() {
        let f = foil();
        assert!((f.coefficients(0.1).0 - 0.573).abs() < 1e-12);
        let (a, b) = (f.coefficients(0.24 - 1e-9), f.coefficients(0.24 + 1e-9));
        assert!((a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6);
        // Deep stall and reverse flow give bounded flat-plate values.
        for i in -100..=100 {
            let (cl, cd) = f.coefficients(i as f64 * 0.0314 * 1.1);
            assert!(cl.abs() < 1.5 && (0.0..2.0).contains(&cd));
        }
    }

    #[test]
    fn lift_is_perpendicular_to_the_relative_flow_and_drag_along_it() {
        let f = foil();
        let (ut, up, th) = (100.0, 10.0, 0.2);
        let (fn_, ft) = element_force(&f, ut, up, th, 1.0, 0.0, 0.0);
        let (cl, cd) = f.coefficients(th - up.atan2(ut));
        let u = (ut * ut + up * up).sqrt();
        // Project onto the flow direction (ut, up)/u: drag opposes motion with magnitude q U^2 c_d.
        let along = (fn_ * up + ft * ut) / u;
        assert!((along + u * u * cd).abs() < 1e-9, "{along}");
        let across = (fn_ * ut - ft * up) / u;
        assert!((across - u * u * cl).abs() < 1e-9);
    }
}
