//! The spread vector: how a burning cell's radiation reaches its neighbours without the lattice
//! distorting the front.
//!
//! # Why
//! The paper's ref. \[17\] (Liu, Liu, Zhou & Sun 2018, "spread vector induced cellular automata")
//! gives each burning cell a spread vector so that the eight-neighbour lattice does not imprint
//! itself on the fire. A plain Moore-neighbour CA, in which each burning cell radiates into its
//! eight neighbours with the fixed weights of eq 15, burns an octagon: fire reaches a diagonal
//! neighbour in the same number of steps as an edge neighbour although it is sqrt(2) further,
//! and the front lags 7.6 % at 22.5 degrees off the axes.
//!
//! # The mechanism used here
//! Every burning cell carries a *virtual source*: a point `s` and a time `t_s` such that the front
//! that ignited the cell is the wavelet that left `s` at `t_s` and travels with the local,
//! direction-dependent rate of spread `R(e)` (e the unit vector from s). An ignition point is its
//! own virtual source. An unburnt cell j next to burning cells asks each burning neighbour n
//! where that neighbour's wavelet is:
//!
//! * the front reaches j's centre at `t_arr = t_s(n) + |x_j - s(n)| / R_n(e)`, and
//! * it stands one cell (a) from j's centre at `t_win = t_arr - a / R_n(e)`,
//!
//! and takes the neighbour whose front arrives first (Huygens: the front is the envelope of the
//! wavelets). From `t_win` on, j receives the radiation of eq 21 with the direction-dependent
//! factor `K(e)` of eqs 16-17 evaluated along the true direction e instead of along the lattice
//! direction, and without eq 15's lattice weights (1/2, sqrt(2)/4), which are the source of the
//! octagon. j's temperature then follows eq 5 exactly; because the radiation reaching a cell is
//! `P_ft K / a^2`, the heating time over one cell equals eq 14's t_a = a / R, so in uniform fuel j
//! reaches T_ig exactly when the wavelet reaches its centre, whatever the direction. Distances
//! are Euclidean from a point, so the front is a circle (no wind, flat) or the wavelet's shape,
//! with no memory of the grid's axes.
//!
//! When j ignites at `t_ig` it inherits the neighbour's source and shifts its time so that the
//! wavelet passes through j at the moment j actually ignited: `t_s(j) = t_ig - |x_j - s| / R_j(e)`.
//! In uniform conditions the shift is zero (to rounding); where j was wetter, heavier or cooler
//! than the fire's path so far, the delay (or advance) is carried downstream, and a front that had
//! to go around an obstacle is re-anchored at the cells where it actually passed, because a
//! cell can only heat once a neighbour burns.
//!
//! Radiation crosses a cell corner only if one of the two cells sharing that corner can burn:
//! a one-cell firebreak running at 45 degrees blocks the diagonal exchange as a straight one
//! blocks the edge exchange. Only a flame long and leaning enough crosses either
//! ([`crate::breach`]).

use crate::factors::{k_slope, k_wind};
use crate::params::{Params, Wavelet};
use crate::wind::CellWind;

/// Direction-dependent factors at a burning cell for spread along unit vector (ex, ey).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Directional {
    /// Radiation factor K of eq 21: wind factor x K_t x cos(slope angle).
    pub k: f32,
    /// K_w K_t along the direction, the product eq 22 takes.
    pub k_wt: f32,
}

/// Wind and slope factors along unit vector (ex, ey) for the cell's wind `w` ([`CellWind`]) and
/// terrain gradient (gx, gy). The slope angle along e is the gradient projected on e (the
/// lattice-free form of eq 18); eq 21's K carries its cosine (the horizontal rate).
///
/// * [`Wavelet::Radiation`] (the paper): eq 16 times eq 17 along e.
/// * [`Wavelet::Ellipse`] (default): an ellipse about its rear focus whose head factor
///   `1 + phi_e` and direction are wind and slope combined as vectors, its eccentricity
///   Alexander's for the effective 10-m wind, all precomputed per cell in [`CellWind::new`]:
///   `K_wt(e) = head (1 - ecc) / (1 - ecc cos(e, head))`, `K(e) = K_wt(e) cos(slope along e)`.
#[inline]
pub fn directional(p: &Params, ex: f32, ey: f32, w: &CellWind, gx: f32, gy: f32) -> Directional {
    let tan_th = ex * gx + ey * gy;
    let cos_th = 1.0 / (1.0 + tan_th * tan_th).sqrt();
    let kwt = match p.wavelet {
        Wavelet::Radiation => {
            let speed = w.speed_mps;
            let cos_w = if speed > 1e-6 {
                (ex * w.u_mps + ey * w.v_mps) / speed
            } else {
                0.0
            };
            k_wind(p.k_w_s_m, speed, cos_w) * k_slope(p.k_t, tan_th)
        }
        Wavelet::Ellipse => {
            if w.head_len <= 1e-6 {
                1.0
            } else {
                let cos_h = (ex * w.head_u + ey * w.head_v) / w.head_len;
                w.head_1me / (1.0 - w.ecc * cos_h)
            }
        }
    };
    Directional {
        k: kwt * cos_th,
        k_wt: kwt,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::factors::alexander_lb;
    use crate::wind::BedWind;

    /// The crown bed's wind for a 10-m wind of `u10` m/s toward the east.
    fn east(p: &Params, u10: f32) -> CellWind {
        CellWind::new(p, BedWind::Crown, u10, 0.0, 0.0, 0.0)
    }

    #[test]
    fn radiation_wavelet_is_eq16_times_eq17_along_the_direction() {
        let p = Params {
            wavelet: Wavelet::Radiation,
            ..Params::default()
        };
        let w = east(&p, 5.0 / p.wind_adjustment);
        let d = directional(&p, 1.0, 0.0, &w, 0.0, 0.0);
        assert!((d.k - 2.4388).abs() < 1e-3);
        let d = directional(&p, 0.0, 1.0, &w, 0.0, 0.0);
        assert!((d.k - 1.0).abs() < 1e-6);
        let tan20 = 20f32.to_radians().tan();
        let d = directional(&p, 0.0, 1.0, &east(&p, 0.0), 0.0, tan20);
        assert!((d.k_wt - 2.8593).abs() < 1e-3);
        assert!((d.k - 2.8593 * 20f32.to_radians().cos()).abs() < 1e-3);
    }

    #[test]
    fn ellipse_wavelet_has_eq16_head_and_alexander_length_to_breadth() {
        let p = Params::default();
        let w = east(&p, 20.0 / 3.6); // 20 km/h at 10 m
        let v = 20.0 / 3.6 * p.wind_adjustment;
        let head = directional(&p, 1.0, 0.0, &w, 0.0, 0.0).k;
        assert!((head - (p.k_w_s_m * v).exp()).abs() < 1e-4);
        // Polar ellipse about its rear focus: LB = (R_head + R_back) / (2 max R sin).
        let r = |th: f32| directional(&p, th.cos(), th.sin(), &w, 0.0, 0.0).k;
        let len = r(0.0) + r(std::f32::consts::PI);
        let half_breadth = (0..2000)
            .map(|i| i as f32 * 0.0015708)
            .map(|t| r(t) * t.sin())
            .fold(0.0, f32::max);
        let lb = len / (2.0 * half_breadth);
        assert!((lb as f64 - alexander_lb(20.0)).abs() < 2e-3, "{lb}");
    }

    #[test]
    fn no_wind_no_slope_is_isotropic() {
        for p in [
            Params::default(),
            Params {
                wavelet: Wavelet::Radiation,
                ..Params::default()
            },
        ] {
            for i in 0..16 {
                let t = i as f32 * std::f32::consts::FRAC_PI_8;
                assert!(
                    (directional(&p, t.cos(), t.sin(), &east(&p, 0.0), 0.0, 0.0).k - 1.0).abs()
                        < 1e-6
                );
            }
        }
    }
}
