//! Fixed lifting surfaces as blade elements without rotation (paper: "neglecting the linear
//! velocity due to blade rotation in (51)"): tails, fins, wing strips and the fuselage's
//! equivalent airfoil (eq 60).
//!
//! A surface's local air-relative velocity is the CG's plus omega x r (eq 50); its chordwise
//! and normal components set the angle of attack and eqs 52-54 give the force, which acts at
//! the surface's reference point, so the moment arm (eq 68's l_e, l_a, l_r) is explicit.

use glam::DVec3;

use crate::aero::{element_force, fast_atan2, Airfoil};

/// A rigid lifting surface (or strip of one).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Surface {
    /// Aerodynamic centre relative to the airframe datum, body axes, m.
    pub pos_body_m: DVec3,
    /// Unit chord axis pointing forward (leading edge), body axes.
    pub chord_axis: DVec3,
    /// Unit normal on the lifting side ("up" for a wing, right for a fin), body axes.
    pub normal_axis: DVec3,
    /// Planform area, m^2.
    pub area_m2: f64,
    /// Incidence (rigging angle plus camber equivalent), rad.
    pub incidence_rad: f64,
    /// Section polar (finite-span lift slope and induced drag factor included).
    pub airfoil: Airfoil,
}

/// Force and point of action of one surface.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceLoad {
    /// Force, body axes, N.
    pub force_n: DVec3,
    /// Chordwise speed through the air, m/s.
    pub ut: f64,
    /// Normal speed through the air, m/s (positive: the surface climbs through the air).
    pub up: f64,
}

impl SurfaceLoad {
    /// Local angle of attack of `s` (incidence included), rad.
    pub fn alpha_rad(&self, s: &Surface) -> f64 {
        s.incidence_rad - fast_atan2(self.up, self.ut)
    }

    /// Local dynamic pressure, Pa, at density `rho`.
    pub fn qbar_pa(&self, rho: f64) -> f64 {
        0.5 * rho * (self.ut * self.ut + self.up * self.up)
    }
}

impl Surface {
    /// Eqs 50-54 for this surface: `vel_air_body` is the CG's velocity relative to the air,
    /// `omega` the body rates, `cg` the CG (body, from the datum); `dcl`, `dcd` are control
    /// increments (eq 68). Returns the force; it acts at `pos_body_m`.
    #[inline(always)]
    pub fn load(
        &self,
        vel_air_body: DVec3,
        omega: DVec3,
        cg: DVec3,
        rho: f64,
        dcl: f64,
        dcd: f64,
    ) -> SurfaceLoad {
        self.load_prepared(
            vel_air_body,
            omega,
            self.pos_body_m - cg,
            0.5 * rho * self.area_m2,
            dcl,
            dcd,
        )
    }

    /// [`Surface::load`] with the surface's position from the CG `r = pos_body_m - cg` and
    /// `q_area = 0.5 rho area_m2` already formed (they hold through an RK4 step).
    #[inline(always)]
    pub fn load_prepared(
        &self,
        vel_air_body: DVec3,
        omega: DVec3,
        r: DVec3,
        q_area: f64,
        dcl: f64,
        dcd: f64,
    ) -> SurfaceLoad {
        let v = vel_air_body + omega.cross(r);
        let ut = v.dot(self.chord_axis);
        let up = v.dot(self.normal_axis);
        let (fn_, ft) = element_force(&self.airfoil, ut, up, self.incidence_rad, q_area, dcl, dcd);
        SurfaceLoad {
            force_n: self.normal_axis * fn_ + self.chord_axis * ft,
            ut,
            up,
        }
    }
}

/// Three-axis equivalent-flat-plate drag of a bluff body (the fuselage of eq 60, split along
/// its axes: chordwise f_x, sideways f_y and vertical f_z areas). `vel_air_body` is the body's
/// velocity relative to the local air. Returns the force, body axes, N.
#[inline]
pub fn bluff_drag(drag_area_m2: DVec3, vel_air_body: DVec3, rho: f64) -> DVec3 {
    let v = vel_air_body;
    -0.5 * rho
        * DVec3::new(
            drag_area_m2.x * v.x * v.x.abs(),
            drag_area_m2.y * v.y * v.y.abs(),
            drag_area_m2.z * v.z * v.z.abs(),
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tail() -> Surface {
        Surface {
            pos_body_m: DVec3::new(-10.0, 0.0, 0.0),
            chord_axis: DVec3::X,
            normal_axis: -DVec3::Z,
            area_m2: 4.0,
            incidence_rad: 0.0,
            airfoil: Airfoil {
                lift_slope_prad: 3.5,
                cl0: 0.0,
                cd0: 0.01,
                cd2: 0.0,
                k_induced: 0.05,
                alpha_stall_rad: 0.3,
                stall_blend_rad: 0.2,
            },
        }
    }

    #[test]
    fn a_tail_behind_the_cg_is_statically_stable_and_damps_pitch() {
        let t = tail();
        // Nose up by 0.05 rad at 50 m/s: body sees w = u sin(alpha) > 0.
        let v = DVec3::new(50.0, 0.0, 50.0 * 0.05);
        let l = t.load(v, DVec3::ZERO, DVec3::ZERO, 1.225, 0.0, 0.0);
        let m = (t.pos_body_m).cross(l.force_n).y;
        assert!(
            l.force_n.z < 0.0 && m < 0.0,
            "lift up behind the CG pitches nose down: {m}"
        );
        // Pitch rate up: the tail moves down, sees more alpha, opposes the rate.
        let l = t.load(
            DVec3::new(50.0, 0.0, 0.0),
            DVec3::new(0.0, 0.2, 0.0),
            DVec3::ZERO,
            1.225,
            0.0,
            0.0,
        );
        assert!(t.pos_body_m.cross(l.force_n).y < 0.0);
        assert!((l.alpha_rad(&t) - (2.0f64 / 50.0).atan()).abs() < 1e-7);
    }

    #[test]
    fn bluff_drag_opposes_motion_per_axis() {
        let f = bluff_drag(
            DVec3::new(2.0, 10.0, 20.0),
            DVec3::new(10.0, -1.0, 0.0),
            1.2,
        );
        assert!((f.x + 0.5 * 1.2 * 2.0 * 100.0).abs() < 1e-12);
        assert!(f.y > 0.0 && f.z == 0.0);
    }
}
