//! The 6-DOF rigid body (paper eqs 61-62, 67) and the fixed-step RK4 integrator.
//!
//! Flat, non-rotating Earth; the state is the centre of gravity's ENU position, the body-axis
//! velocity of the CG, the attitude quaternion body -> NED and the body angular rates:
//!
//! - d(pos)/dt = R_bn v (in ENU),
//! - m (dv/dt + omega x v) = F + m g_body                      (eqs 61, 67),
//! - dq/dt = q (0, omega) / 2,
//! - I d(omega)/dt + omega x (I omega) = M                      (eq 62, dh/dt = M with h = I omega).
//!
//! Mass properties are held constant through one step and updated between steps as water leaves
//! (the water leaves with the aircraft's own velocity, so it carries no thrust of its own).

use glam::{DMat3, DQuat, DVec3};

use crate::frames::{body_to_enu, Rotation};
use airattack_core::consts::G0;

/// Rigid-body state of the aircraft.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BodyState {
    /// Centre of gravity, ENU, m (z above mean sea level).
    pub pos_enu_m: DVec3,
    /// CG velocity relative to the ground, body axes (FRD), m/s.
    pub vel_body_mps: DVec3,
    /// Attitude body -> NED (unit quaternion).
    pub att: DQuat,
    /// Body angular rates (p, q, r), rad/s.
    pub rates_body_rps: DVec3,
}

impl BodyState {
    /// CG ground velocity in ENU, m/s.
    #[inline]
    pub fn vel_enu_mps(&self) -> DVec3 {
        body_to_enu(self.att, self.vel_body_mps)
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.pos_enu_m.is_finite()
            && self.vel_body_mps.is_finite()
            && self.att.is_finite()
            && self.rates_body_rps.is_finite()
    }

    /// `self + h * d` (d is a derivative of the same shape).
    #[inline]
    pub fn add_scaled(&self, d: &BodyState, h: f64) -> BodyState {
        BodyState {
            pos_enu_m: self.pos_enu_m + d.pos_enu_m * h,
            vel_body_mps: self.vel_body_mps + d.vel_body_mps * h,
            att: self.att + d.att * h,
            rates_body_rps: self.rates_body_rps + d.rates_body_rps * h,
        }
    }
}

/// Mass, centre of gravity and inertia about the CG, body axes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MassProps {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// CG relative to the airframe datum, body axes, m.
    pub cg_body_m: DVec3,
    /// Inertia tensor about the CG, body axes, kg m^2.
    pub inertia_kgm2: DMat3,
    /// Its inverse.
    pub inertia_inv: DMat3,
}

impl MassProps {
    /// Mass properties from mass, CG and the inertia tensor about the CG.
    pub fn new(mass_kg: f64, cg_body_m: DVec3, inertia_kgm2: DMat3) -> Self {
        debug_assert!(mass_kg > 0.0 && inertia_kgm2.determinant() > 0.0);
        Self {
            mass_kg,
            cg_body_m,
            inertia_kgm2,
            inertia_inv: inertia_kgm2.inverse(),
        }
    }

    /// Inertia tensor (about its own CG) from principal moments and the x-z product
    /// (the sign convention of I_xz: the tensor's off-diagonal entries are -I_xz).
    pub fn tensor(ixx: f64, iyy: f64, izz: f64, ixz: f64) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(ixx, 0.0, -ixz),
            DVec3::new(0.0, iyy, 0.0),
            DVec3::new(-ixz, 0.0, izz),
        )
    }

    /// Combine parts, each (mass, its CG in body axes about the datum, its inertia about its
    /// own CG), by the parallel-axis theorem.
    pub fn combine(parts: &[(f64, DVec3, DMat3)]) -> Self {
        let m: f64 = parts.iter().map(|p| p.0).sum();
        let cg = parts
            .iter()
            .map(|p| p.1 * p.0)
            .fold(DVec3::ZERO, |a, b| a + b)
            / m;
        let mut i = DMat3::ZERO;
        for &(mp, c, ip) in parts {
            let d = c - cg;
            // Parallel axis: I + m (|d|^2 E - d d^T).
            let shift = DMat3::from_diagonal(DVec3::splat(d.length_squared()))
                - DMat3::from_cols(d * d.x, d * d.y, d * d.z);
            i += ip + shift * mp;
        }
        Self::new(m, cg, i)
    }
}

/// Forces and moments on the aircraft, body axes, about the CG (gravity excluded).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Loads {
    /// Force, N.
    pub force_n: DVec3,
    /// Moment about the CG, N m.
    pub moment_nm: DVec3,
}

impl Loads {
    /// Add a force acting at `r` (body axes, relative to the CG).
    #[inline]
    pub fn add_at(&mut self, f: DVec3, r: DVec3) {
        self.force_n += f;
        self.moment_nm += r.cross(f);
    }
}

impl std::ops::AddAssign for Loads {
    fn add_assign(&mut self, o: Loads) {
        self.force_n += o.force_n;
        self.moment_nm += o.moment_nm;
    }
}

/// Time derivative of the rigid body under `loads` (gravity added here, g0 in NED down).
#[inline]
pub fn body_derivative(s: &BodyState, mp: &MassProps, loads: &Loads) -> BodyState {
    body_derivative_rotated(s, mp, loads, &Rotation::new(s.att))
}

/// [`body_derivative`] with the attitude's matrix `rot` already built (it is the same map).
#[inline]
pub(crate) fn body_derivative_rotated(
    s: &BodyState,
    mp: &MassProps,
    loads: &Loads,
    rot: &Rotation,
) -> BodyState {
    let w = s.rates_body_rps;
    let v = s.vel_body_mps;
    // Gravity: g0 along NED down.
    let g_body = rot.down_in_body() * G0;
    let dv = loads.force_n * (1.0 / mp.mass_kg) + g_body - w.cross(v);
    let iw = mp.inertia_kgm2 * w;
    let dw = mp.inertia_inv * (loads.moment_nm - w.cross(iw));
    // q (w, 0) / 2, the product written out without its terms in the zero scalar part (which
    // add nothing) and the half taken on w (exact: a power of two).
    let (q, h) = (s.att, w * 0.5);
    let dq = DQuat::from_xyzw(
        q.w * h.x + q.y * h.z - q.z * h.y,
        q.w * h.y - q.x * h.z + q.z * h.x,
        q.w * h.z + q.x * h.y - q.y * h.x,
        -q.x * h.x - q.y * h.y - q.z * h.z,
    );
    BodyState {
        pos_enu_m: rot.body_to_enu(v),
        vel_body_mps: dv,
        att: dq,
        rates_body_rps: dw,
    }
}

/// A state that RK4 can advance: `add_scaled` returns `self + h * d` for a derivative `d` of
/// the same shape.
pub trait Integrable: Sized {
    /// `self + h * d`.
    fn add_scaled(&self, d: &Self, h: f64) -> Self;

    /// RK4's final combination `self + h (k1 + 2 k2 + 2 k3 + k4) / 6`: by default four
    /// `add_scaled` in turn; a state can do it in one pass with [`rk4_sum`] per component.
    #[inline]
    fn rk4_combine(&self, k: [&Self; 4], h: f64) -> Self {
        self.add_scaled(k[0], h / 6.0)
            .add_scaled(k[1], h / 3.0)
            .add_scaled(k[2], h / 3.0)
            .add_scaled(k[3], h / 6.0)
    }
}

/// RK4's final combination of one component, `x + h (k1 + 2 k2 + 2 k3 + k4) / 6`, in one pass
/// (the same sum as four `add_scaled` in turn, rounded once per pair).
#[inline(always)]
pub fn rk4_sum<T>(x: T, k: [T; 4], h: f64) -> T
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
{
    x + ((k[0] + k[3]) * (h / 6.0) + (k[1] + k[2]) * (h / 3.0))
}

impl BodyState {
    /// [`Integrable::rk4_combine`] in one pass.
    #[inline]
    pub fn rk4_combine(&self, k: [&BodyState; 4], h: f64) -> BodyState {
        BodyState {
            pos_enu_m: rk4_sum(
                self.pos_enu_m,
                [
                    k[0].pos_enu_m,
                    k[1].pos_enu_m,
                    k[2].pos_enu_m,
                    k[3].pos_enu_m,
                ],
                h,
            ),
            vel_body_mps: rk4_sum(
                self.vel_body_mps,
                [
                    k[0].vel_body_mps,
                    k[1].vel_body_mps,
                    k[2].vel_body_mps,
                    k[3].vel_body_mps,
                ],
                h,
            ),
            att: rk4_sum(self.att, [k[0].att, k[1].att, k[2].att, k[3].att], h),
            rates_body_rps: rk4_sum(
                self.rates_body_rps,
                [
                    k[0].rates_body_rps,
                    k[1].rates_body_rps,
                    k[2].rates_body_rps,
                    k[3].rates_body_rps,
                ],
                h,
            ),
        }
    }
}

impl Integrable for BodyState {
    fn add_scaled(&self, d: &Self, h: f64) -> Self {
        BodyState::add_scaled(self, d, h)
    }

    fn rk4_combine(&self, k: [&Self; 4], h: f64) -> Self {
        BodyState::rk4_combine(self, k, h)
    }
}

/// One classical fourth-order Runge-Kutta step of length `h` for `dx/dt = f(x)`.
#[inline]
pub fn rk4<S: Integrable, F: FnMut(&S) -> S>(x: &S, h: f64, mut f: F) -> S {
    let k1 = f(x);
    let k2 = f(&x.add_scaled(&k1, 0.5 * h));
    let k3 = f(&x.add_scaled(&k2, 0.5 * h));
    let k4 = f(&x.add_scaled(&k3, h));
    x.rk4_combine([&k1, &k2, &k3, &k4], h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brick() -> MassProps {
        MassProps::new(
            1.0,
            DVec3::ZERO,
            MassProps::tensor(0.0019, 0.0062, 0.0072, 0.0),
        )
    }

    #[test]
    fn free_rotation_conserves_energy_and_angular_momentum() {
        let mp = brick();
        let mut s = BodyState {
            pos_enu_m: DVec3::ZERO,
            vel_body_mps: DVec3::ZERO,
            att: DQuat::IDENTITY,
            rates_body_rps: DVec3::new(0.17, 0.35, 0.52),
        };
        let energy = |s: &BodyState| 0.5 * s.rates_body_rps.dot(mp.inertia_kgm2 * s.rates_body_rps);
        let h_world = |s: &BodyState| s.att * (mp.inertia_kgm2 * s.rates_body_rps);
        let (e0, h0) = (energy(&s), h_world(&s));
        for _ in 0..3000 {
            s = rk4(&s, 0.01, |x| body_derivative(x, &mp, &Loads::default()));
            s.att = s.att.normalize();
        }
        assert!(((energy(&s) - e0) / e0).abs() < 1e-6);
        assert!((h_world(&s) - h0).length() / h0.length() < 1e-6);
    }

    #[test]
    fn free_fall_follows_g_and_body_velocity_rotates_with_attitude() {
        let mp = brick();
        let mut s = BodyState {
            pos_enu_m: DVec3::new(0.0, 0.0, 1000.0),
            vel_body_mps: DVec3::ZERO,
            att: crate::frames::Euler::from_deg(20.0, 30.0, 40.0).to_quat(),
            rates_body_rps: DVec3::ZERO,
        };
        for _ in 0..100 {
            s = rk4(&s, 0.01, |x| body_derivative(x, &mp, &Loads::default()));
        }
        assert!((s.pos_enu_m.z - (1000.0 - 0.5 * G0)).abs() < 1e-9);
        assert!((s.vel_enu_mps() - DVec3::new(0.0, 0.0, -G0)).length() < 1e-9);
    }

    #[test]
    fn parallel_axis_combination_matches_hand_result() {
        let a = (2.0, DVec3::new(1.0, 0.0, 0.0), DMat3::ZERO);
        let b = (2.0, DVec3::new(-1.0, 0.0, 0.0), DMat3::ZERO);
        let mp = MassProps::combine(&[a, b, (1.0, DVec3::ZERO, DMat3::IDENTITY)]);
        assert!(mp.cg_body_m.length() < 1e-12);
        assert!((mp.inertia_kgm2.y_axis.y - 5.0).abs() < 1e-12);
        assert!((mp.inertia_kgm2.x_axis.x - 1.0).abs() < 1e-12);
    }
}
