//! The one place where body, NED and ENU axes meet.
//!
//! - World frame: local ENU tangent plane (x east, y north, z up), metres (DESIGN.md section 3).
//! - Navigation frame: NED (x north, y east, z down), used only to express attitude.
//! - Body frame: forward-right-down (FRD).
//!
//! Attitude is the unit quaternion `q_bn` that rotates a body-frame vector into NED:
//! `v_ned = q_bn * v_body`. Euler angles (roll, pitch, heading clockwise from north; the
//! aerospace Z-Y-X sequence) exist only for input and output.

use glam::{DMat3, DQuat, DVec3};

use crate::fastmath::{atan2, sin_cos};

/// ENU vector to NED (swap east/north, negate up). The map is its own inverse.
#[inline]
pub fn enu_to_ned(v: DVec3) -> DVec3 {
    DVec3::new(v.y, v.x, -v.z)
}

/// NED vector to ENU (swap north/east, negate down).
#[inline]
pub fn ned_to_enu(v: DVec3) -> DVec3 {
    DVec3::new(v.y, v.x, -v.z)
}

/// Body (FRD) vector to ENU with attitude `q_bn`.
#[inline]
pub fn body_to_enu(q_bn: DQuat, v_body: DVec3) -> DVec3 {
    ned_to_enu(q_bn * v_body)
}

/// ENU vector to body (FRD) with attitude `q_bn`.
#[inline]
pub fn enu_to_body(q_bn: DQuat, v_enu: DVec3) -> DVec3 {
    q_bn.inverse() * enu_to_ned(v_enu)
}

/// A rotation by a quaternion as a matrix, built once when several vectors turn by it: `apply`
/// is the same map as `q * v` (glam's formula s v + 2 b (b . v) + 2 w (b x v),
/// s = w^2 - |b|^2, for a quaternion of any norm, as the RK4 stages carry) and
/// `apply_inverse` that of `q.inverse() * v` (the conjugate: the transpose).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation {
    m: DMat3,
}

impl Rotation {
    /// The matrix of `q`.
    #[inline]
    pub fn new(q: DQuat) -> Self {
        let (w, b) = (q.w, DVec3::new(q.x, q.y, q.z));
        let s = w * w - b.dot(b);
        let (w2, bx2, by2, bz2) = (2.0 * w, 2.0 * b.x, 2.0 * b.y, 2.0 * b.z);
        Self {
            m: DMat3::from_cols(
                DVec3::new(s + bx2 * b.x, by2 * b.x + w2 * b.z, bz2 * b.x - w2 * b.y),
                DVec3::new(bx2 * b.y - w2 * b.z, s + by2 * b.y, bz2 * b.y + w2 * b.x),
                DVec3::new(bx2 * b.z + w2 * b.y, by2 * b.z - w2 * b.x, s + bz2 * b.z),
            ),
        }
    }

    /// `q * v`.
    #[inline]
    pub fn apply(&self, v: DVec3) -> DVec3 {
        self.m * v
    }

    /// `q.inverse() * v`.
    #[inline]
    pub fn apply_inverse(&self, v: DVec3) -> DVec3 {
        DVec3::new(
            self.m.x_axis.dot(v),
            self.m.y_axis.dot(v),
            self.m.z_axis.dot(v),
        )
    }

    /// `q.inverse() * (0, 0, 1)`: for an attitude, NED down (gravity's direction) in body axes.
    #[inline]
    pub fn down_in_body(&self) -> DVec3 {
        DVec3::new(self.m.x_axis.z, self.m.y_axis.z, self.m.z_axis.z)
    }

    /// [`body_to_enu`] with this attitude.
    #[inline]
    pub fn body_to_enu(&self, v_body: DVec3) -> DVec3 {
        ned_to_enu(self.apply(v_body))
    }

    /// The z (up) component of [`Rotation::body_to_enu`], alone.
    #[inline]
    pub fn body_to_enu_z(&self, v_body: DVec3) -> f64 {
        let m = &self.m;
        -((m.x_axis.z * v_body.x + m.y_axis.z * v_body.y) + m.z_axis.z * v_body.z)
    }

    /// [`enu_to_body`] with this attitude.
    #[inline]
    pub fn enu_to_body(&self, v_enu: DVec3) -> DVec3 {
        self.apply_inverse(enu_to_ned(v_enu))
    }
}

/// A [`Rotation`] about the y axis (the rotor shaft's tilt), kept as the five entries of its
/// matrix that are not exactly zero: x axis (xx, 0, xz), y axis (0, yy, 0), z axis (zx, 0, zz).
/// `apply` and `apply_inverse` leave out the products with the zeros, which add nothing, so
/// they give `Rotation`'s results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AboutY {
    xx: f64,
    xz: f64,
    yy: f64,
    zx: f64,
    zz: f64,
}

impl AboutY {
    /// The rotation of `q`, a quaternion about y (its x and z parts zero).
    #[inline]
    pub fn new(q: DQuat) -> Self {
        debug_assert!(q.x == 0.0 && q.z == 0.0, "{q}");
        let m = Rotation::new(q).m;
        Self {
            xx: m.x_axis.x,
            xz: m.x_axis.z,
            yy: m.y_axis.y,
            zx: m.z_axis.x,
            zz: m.z_axis.z,
        }
    }

    /// `q * v`.
    #[inline]
    pub fn apply(&self, v: DVec3) -> DVec3 {
        DVec3::new(
            self.xx * v.x + self.zx * v.z,
            self.yy * v.y,
            self.xz * v.x + self.zz * v.z,
        )
    }

    /// `q * (0, 0, a)`.
    #[inline]
    pub fn apply_z(&self, a: f64) -> DVec3 {
        DVec3::new(self.zx * a, 0.0, self.zz * a)
    }

    /// `q.inverse() * v`.
    #[inline]
    pub fn apply_inverse(&self, v: DVec3) -> DVec3 {
        DVec3::new(
            self.xx * v.x + self.xz * v.z,
            self.yy * v.y,
            self.zx * v.x + self.zz * v.z,
        )
    }
}

/// Euler angles (radians) of the Z-Y-X sequence: roll about body x, pitch about y, heading
/// (yaw) about NED z, clockwise from north seen from above.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Euler {
    /// Roll, right wing down positive, rad.
    pub roll_rad: f64,
    /// Pitch, nose up positive, rad.
    pub pitch_rad: f64,
    /// Heading clockwise from north, rad.
    pub heading_rad: f64,
}

impl Euler {
    /// Euler angles from degrees.
    pub fn from_deg(roll_deg: f64, pitch_deg: f64, heading_deg: f64) -> Self {
        Self {
            roll_rad: roll_deg.to_radians(),
            pitch_rad: pitch_deg.to_radians(),
            heading_rad: heading_deg.to_radians(),
        }
    }

    /// The attitude quaternion body -> NED: q = q_z(heading) q_y(pitch) q_x(roll).
    pub fn to_quat(self) -> DQuat {
        DQuat::from_rotation_z(self.heading_rad)
            * DQuat::from_rotation_y(self.pitch_rad)
            * DQuat::from_rotation_x(self.roll_rad)
    }

    /// Euler angles of a body -> NED quaternion (heading in (-pi, pi]). At pitch +-90 deg the
    /// split between roll and heading is arbitrary; pitch is clamped so asin stays defined.
    pub fn from_quat(q: DQuat) -> Self {
        let (w, x, y, z) = (q.w, q.x, q.y, q.z);
        // (atan2 within two ulp of libm's, without the call: the autopilot's path.)
        let roll = atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
        let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
        let heading = atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
        Self {
            roll_rad: roll,
            pitch_rad: pitch,
            heading_rad: heading,
        }
    }

    /// [`Euler::from_quat`] together with the sine and cosine of each angle (roll, pitch,
    /// heading), read off the same quaternion components rather than by trigonometric calls:
    /// for roll and heading atan2(y, x) has sine y / r and cosine x / r with r = hypot(x, y)
    /// (0 and 1 where r = 0, as atan2(0, 0) = 0), and pitch = asin(s) has cosine
    /// sqrt((1 - s)(1 + s)) >= 0. Within a few ulp of `sin_cos` of the angles for a unit
    /// quaternion (see the tests).
    pub fn from_quat_with_trig(q: DQuat) -> (Self, [(f64, f64); 3]) {
        let (w, x, y, z) = (q.w, q.x, q.y, q.z);
        let (ry, rx) = (2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
        let sp = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0);
        let (hy, hx) = (2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
        let unit = |s: f64, c: f64| {
            let r = (s * s + c * c).sqrt();
            if r > 0.0 {
                (s / r, c / r)
            } else {
                (0.0, 1.0)
            }
        };
        (
            Self {
                roll_rad: atan2(ry, rx),
                pitch_rad: sp.asin(),
                heading_rad: atan2(hy, hx),
            },
            [
                unit(ry, rx),
                (sp, ((1.0 - sp) * (1.0 + sp)).sqrt()),
                unit(hy, hx),
            ],
        )
    }

    /// (roll, pitch, heading) in degrees.
    pub fn to_deg(self) -> (f64, f64, f64) {
        (
            self.roll_rad.to_degrees(),
            self.pitch_rad.to_degrees(),
            self.heading_rad.to_degrees(),
        )
    }
}

/// Heading (rad, clockwise from north) of a horizontal ENU vector.
#[inline]
pub fn heading_of_enu(v: DVec3) -> f64 {
    atan2(v.x, v.y)
}

/// Unit ENU horizontal vector pointing along `heading_rad` (clockwise from north).
#[inline]
pub fn enu_of_heading(heading_rad: f64) -> DVec3 {
    let (s, c) = sin_cos(heading_rad);
    DVec3::new(s, c, 0.0)
}

/// Wrap an angle to (-pi, pi].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    // Already in range: the remainder below would return it unchanged (without fmod's call).
    if a > -std::f64::consts::PI && a <= std::f64::consts::PI {
        return a;
    }
    let mut x = a % std::f64::consts::TAU;
    if x > std::f64::consts::PI {
        x -= std::f64::consts::TAU;
    } else if x <= -std::f64::consts::PI {
        x += std::f64::consts::TAU;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trips_through_the_quaternion() {
        for &(r, p, h) in &[
            (10.0, 20.0, 30.0),
            (-170.0, 80.0, -100.0),
            (45.0, -60.0, 179.0),
        ] {
            let e = Euler::from_deg(r, p, h);
            let back = Euler::from_quat(e.to_quat()).to_deg();
            assert!((back.0 - r).abs() < 1e-9 && (back.1 - p).abs() < 1e-9);
            assert!((back.2 - h).abs() < 1e-9, "{back:?}");
        }
    }

    #[test]
    fn euler_trig_from_the_quaternion_matches_sin_cos_of_the_angles() {
        let mut worst: f64 = 0.0;
        for k in 0..20_000 {
            let k = k as f64;
            let e = Euler {
                roll_rad: 3.1 * (0.37 * k).sin(),
                pitch_rad: 1.55 * (0.91 * k + 0.3).sin(),
                heading_rad: 3.1 * (0.13 * k + 1.0).cos(),
            };
            let q = e.to_quat();
            let (a, trig) = Euler::from_quat_with_trig(q);
            assert_eq!(a, Euler::from_quat(q));
            for (angle, (s, c)) in [a.roll_rad, a.pitch_rad, a.heading_rad]
                .into_iter()
                .zip(trig)
            {
                let (s0, c0) = angle.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        // (Near pitch +-90 deg the roll and heading split is ill-conditioned in both forms.)
        assert!(worst < 1e-12, "{worst}");
        let (_, trig) = Euler::from_quat_with_trig(DQuat::IDENTITY);
        assert_eq!(trig, [(0.0, 1.0), (0.0, 1.0), (0.0, 1.0)]);
    }

    #[test]
    fn nose_points_along_heading_and_body_down_is_world_down() {
        // Heading 90 deg (east), level: body forward is ENU east, body down is ENU -z.
        let q = Euler::from_deg(0.0, 0.0, 90.0).to_quat();
        let f = body_to_enu(q, DVec3::X);
        assert!((f - DVec3::X).length() < 1e-12, "{f}");
        let d = body_to_enu(q, DVec3::Z);
        assert!((d + DVec3::Z).length() < 1e-12);
        // Right wing of an east-heading aircraft points south.
        let r = body_to_enu(q, DVec3::Y);
        assert!((r + DVec3::Y).length() < 1e-12);
        // Pitch up 30 deg: nose rises.
        let q = Euler::from_deg(0.0, 30.0, 0.0).to_quat();
        assert!((body_to_enu(q, DVec3::X).z - 0.5).abs() < 1e-12);
        // Roll right: right wing goes down.
        let q = Euler::from_deg(30.0, 0.0, 0.0).to_quat();
        assert!((body_to_enu(q, DVec3::Y).z + 0.5).abs() < 1e-12);
        let v = DVec3::new(1.0, 2.0, 3.0);
        assert!((enu_to_body(q, body_to_enu(q, v)) - v).length() < 1e-12);
    }

    #[test]
    fn heading_helpers_agree_and_wrap_stays_in_range() {
        let h = 2.5;
        assert!((heading_of_enu(enu_of_heading(h)) - h).abs() < 1e-12);
        assert!((wrap_pi(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_pi(-0.5 - std::f64::consts::TAU) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn rotation_about_y_gives_the_full_matrix_results() {
        for k in 0..200 {
            let k = k as f64;
            let q = DQuat::from_rotation_y(0.01 * k - 1.0);
            let (full, y) = (Rotation::new(q), AboutY::new(q));
            let v = DVec3::new(1.5 - 0.1 * k, 0.3 * k.cos(), -2.0 + (0.4 * k).sin());
            assert_eq!(y.apply(v), full.apply(v));
            assert_eq!(y.apply_inverse(v), full.apply_inverse(v));
            assert_eq!(y.apply_z(v.x), full.apply(DVec3::new(0.0, 0.0, v.x)));
        }
    }

    #[test]
    fn rotation_matrix_is_the_quaternion_map_for_any_norm() {
        for k in 0..50 {
            let k = k as f64;
            let q = DQuat::from_xyzw(
                (0.3 * k).sin(),
                (0.7 * k + 1.0).cos(),
                0.2 * (1.1 * k).sin(),
                0.9 + 0.1 * (0.5 * k).cos(),
            ) * (1.0 + 1e-3 * (k - 25.0));
            let r = Rotation::new(q);
            let v = DVec3::new(1.5 - 0.1 * k, 0.3 * k.cos(), -2.0 + (0.4 * k).sin());
            assert!((r.apply(v) - q * v).length() < 1e-13 * v.length());
            assert!((r.apply_inverse(v) - q.inverse() * v).length() < 1e-13 * v.length());
            assert!((r.body_to_enu(v) - body_to_enu(q, v)).length() < 1e-13 * v.length());
            assert!((r.enu_to_body(v) - enu_to_body(q, v)).length() < 1e-13 * v.length());
            assert!((r.down_in_body() - q.inverse() * DVec3::Z).length() < 1e-13);
            assert_eq!(r.body_to_enu_z(v), r.body_to_enu(v).z);
        }
    }
}
