//! Autopilots: waypoint guidance and cascaded PID loops (paper eqs 63-64), every command
//! clamped to the control's physical range (paper 5.2).
//!
//! Helicopter cascade (paper 3.3: "pitch and roll control ... by controlling the direction of
//! F_R, height ... by changing the value of this pulling force, yaw ... by the tail rotor"):
//! position -> ground velocity (guidance) -> acceleration (PID, in the heading frame) ->
//! pitch and roll attitude -> body rates -> cyclic (PID); height -> climb rate -> collective
//! (PID); heading -> yaw rate -> tail-rotor pitch (PID).
//!
//! Fixed-wing cascade (paper 3.3: pitch by elevator, roll and heading by aileron, rudder for
//! yaw on the ground, flaps for take-off): L1 guidance -> bank -> roll rate -> aileron;
//! TECS (total energy by throttle, energy balance by pitch) -> pitch -> pitch rate ->
//! elevator; sideslip and yaw-rate damping by rudder in the air, rudder and nose-wheel
//! steering on the runway; take-off roll, rotation and flap retraction as phases.

use glam::DVec3;

use airattack_core::consts::G0;

use crate::fastmath::{atan, sin_cos};
use crate::fixed_wing::{FwControls, FwParams};
use crate::frames::{enu_of_heading, enu_to_body, heading_of_enu, wrap_pi, Euler};
use crate::ground::Ground;
use crate::helicopter::{HeliControls, HeliParams};
use crate::model::{contact_depth, contact_depth_exceeds, Airframe, Controls, Params, State};
use crate::pid::{Gains, Pid};
use crate::plan::{leg_geometry, LegGeometry, Plan};
use crate::trim::{trim_helicopter, TrimTarget};
use crate::wind::Wind;

/// What an autopilot commands for the next step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApOutput {
    /// Control commands (already inside their ranges).
    pub command: Controls,
    /// Tank door command.
    pub release: bool,
}

/// Waypoint bookkeeping shared by both autopilots.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Nav {
    /// Index of the waypoint flown toward.
    pub active: usize,
    /// Start of the current leg, ENU, m.
    pub leg_start: DVec3,
    /// The tank door is commanded open.
    pub release: bool,
    /// Reached the last waypoint.
    pub finished: bool,
}

impl Nav {
    fn new(start: DVec3) -> Self {
        Self {
            active: 0,
            leg_start: start,
            release: false,
            finished: false,
        }
    }

    /// Advance to the next waypoint (opening the door if the reached one is a drop point).
    fn reach(&mut self, plan: &Plan, pos: DVec3) {
        let wp = &plan.waypoints[self.active];
        if wp.drop {
            self.release = true;
        }
        if self.active + 1 < plan.waypoints.len() {
            self.leg_start = wp.pos();
            self.active += 1;
        } else {
            self.finished = true;
        }
        let _ = pos;
    }
}

/// Helicopter autopilot gains (defaults tuned on the UH-60A-class model).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeliGains {
    /// Position error -> velocity command, 1/s.
    pub pos_p: f64,
    /// Look-ahead time of the carrot on the leg, s.
    pub lookahead_s: f64,
    /// Least look-ahead distance, m.
    pub lookahead_min_m: f64,
    /// Velocity error -> acceleration (heading frame), PID.
    pub vel: Gains,
    /// Attitude error -> Euler rate, 1/s (roll, pitch, yaw).
    pub att_p: [f64; 3],
    /// Roll-rate loop -> lateral cyclic.
    pub rate_p: Gains,
    /// Pitch-rate loop -> longitudinal cyclic.
    pub rate_q: Gains,
    /// Yaw-rate loop -> tail-rotor pitch.
    pub rate_r: Gains,
    /// Height error -> climb-rate command, 1/s.
    pub height_p: f64,
    /// Climb-rate loop -> collective.
    pub climb: Gains,
    /// Largest commanded pitch and roll, rad.
    pub tilt_max_rad: f64,
    /// Largest acceleration commanded by the velocity loop, m/s^2.
    pub acc_max_mps2: f64,
    /// Deceleration planned before a slower leg or the final hover, m/s^2.
    pub decel_mps2: f64,
    /// Largest rate of change of the commanded speed, m/s^2.
    pub ramp_mps2: f64,
    /// Collective taken off per rad/s of rotor-speed droop below 98 %, rad per rad/s.
    pub droop_k: f64,
    /// Largest climb and descent rates, m/s.
    pub climb_max_mps: f64,
    /// Largest descent rate, m/s.
    pub descent_max_mps: f64,
    /// Largest yaw-rate command, rad/s.
    pub yaw_rate_max_rps: f64,
}

impl Default for HeliGains {
    fn default() -> Self {
        Self {
            pos_p: 0.3,
            lookahead_s: 6.0,
            lookahead_min_m: 40.0,
            vel: Gains::new(0.35, 0.06, 0.0),
            att_p: [3.0, 2.5, 1.0],
            rate_p: Gains::new(0.05, 0.05, 0.0),
            rate_q: Gains::new(0.25, 0.25, 0.0),
            rate_r: Gains::new(0.35, 0.3, 0.0),
            height_p: 0.6,
            climb: Gains::new(0.035, 0.03, 0.0),
            tilt_max_rad: 20f64.to_radians(),
            acc_max_mps2: 2.5,
            decel_mps2: 1.2,
            ramp_mps2: 1.0,
            droop_k: 0.08,
            climb_max_mps: 3.5,
            descent_max_mps: 4.0,
            yaw_rate_max_rps: 12f64.to_radians(),
        }
    }
}

/// The helicopter autopilot.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HeliAutopilot {
    /// Gains.
    pub gains: HeliGains,
    /// Waypoint state.
    pub nav: Nav,
    vel_fwd: Pid,
    vel_right: Pid,
    rate_p: Pid,
    rate_q: Pid,
    rate_r: Pid,
    climb: Pid,
    heading_cmd_rad: f64,
    /// `enu_of_heading(heading_cmd_rad)` (to a few ulp), kept with it: formed when the
    /// command changes.
    #[serde(skip)]
    heading_cmd_dir: DVec3,
    /// The guidance velocity after the ramp limit, ENU m/s.
    v_ramped: DVec3,
}

/// Euler-angle rates to body rates (p, q, r).
/// `trig` holds the (sine, cosine) of roll and pitch (as [`Euler::from_quat_with_trig`] gives
/// them).
fn euler_rates_to_body(trig: &[(f64, f64); 3], droll: f64, dpitch: f64, dhead: f64) -> DVec3 {
    let [(sf, cf), (st, ct), _] = *trig;
    DVec3::new(
        droll - st * dhead,
        cf * dpitch + sf * ct * dhead,
        -sf * dpitch + cf * ct * dhead,
    )
}

impl HeliAutopilot {
    /// An autopilot starting from state `s`, integrators preset to its current controls.
    pub fn new(h: &HeliParams, s: &State, gains: HeliGains) -> Self {
        let l = &h.limits;
        let c = match s.controls {
            Controls::Helicopter(c) => c,
            _ => HeliControls::default(),
        };
        let g = gains;
        let mut ap = Self {
            gains,
            nav: Nav::new(s.dy.body.pos_enu_m),
            vel_fwd: Pid::new(g.vel, -g.acc_max_mps2, g.acc_max_mps2),
            vel_right: Pid::new(g.vel, -g.acc_max_mps2, g.acc_max_mps2),
            rate_p: Pid::new(g.rate_p, l.lat_cyclic.min, l.lat_cyclic.max),
            rate_q: Pid::new(g.rate_q, -l.lon_cyclic.max, -l.lon_cyclic.min),
            rate_r: Pid::new(g.rate_r, -l.pedal.max, -l.pedal.min),
            climb: Pid::new(g.climb, l.collective.min, l.collective.max),
            heading_cmd_rad: s.euler().heading_rad,
            heading_cmd_dir: enu_of_heading(s.euler().heading_rad),
            v_ramped: {
                let v = s.dy.body.vel_enu_mps();
                DVec3::new(v.x, v.y, 0.0)
            },
        };
        ap.rate_p.preset(c.lat_cyclic_rad);
        ap.rate_q.preset(-c.lon_cyclic_rad);
        ap.rate_r.preset(-c.pedal_rad);
        // Collective: start from the current one, or a hover estimate on the ground.
        let col = if c.collective_rad > 0.02 {
            c.collective_rad
        } else {
            9f64.to_radians()
        };
        ap.climb.preset(col);
        // Attitude trim: the velocity integrators carry the trim pitch and roll.
        let e = s.euler();
        ap.vel_fwd.preset(-G0 * e.pitch_rad.tan());
        ap.vel_right.preset(G0 * e.roll_rad.tan());
        ap
    }

    /// Preset the loops' integrators to the controls and attitude of a trimmed state.
    pub fn preset_from(&mut self, trimmed: &State) {
        if let Controls::Helicopter(c) = trimmed.controls {
            self.rate_p.preset(c.lat_cyclic_rad);
            self.rate_q.preset(-c.lon_cyclic_rad);
            self.rate_r.preset(-c.pedal_rad);
            self.climb.preset(c.collective_rad);
        }
        let e = trimmed.euler();
        self.vel_fwd.preset(-G0 * e.pitch_rad.tan());
        self.vel_right.preset(G0 * e.roll_rad.tan());
    }

    /// One autopilot update.
    pub fn update(
        &mut self,
        h: &HeliParams,
        s: &State,
        plan: &Plan,
        wind: DVec3,
        on_ground: bool,
        dt: f64,
    ) -> ApOutput {
        let g = &self.gains;
        let b = &s.dy.body;
        let pos = b.pos_enu_m;
        let vel = b.vel_enu_mps();
        let (e, trig) = Euler::from_quat_with_trig(b.att);
        let wp = plan.waypoints[self.nav.active];
        let target = wp.pos();
        let head_dir = self.heading_cmd_dir;
        debug_assert!((head_dir - enu_of_heading(self.heading_cmd_rad)).length() < 1e-12);
        let leg: LegGeometry = leg_geometry(self.nav.leg_start, target, pos, head_dir);
        let last = self.nav.active + 1 == plan.waypoints.len();
        let remaining = leg.length_m - leg.along_m;
        let v_leg = wp.speed_mps;
        let v_next = if last {
            wp.speed_mps
        } else {
            plan.waypoints[self.nav.active + 1].speed_mps
        };
        // Waypoint switching: within the capture distance horizontally and vertically.
        // Capture distance, with turn anticipation: start the turn one turn radius (at the
        // acceleration limit) times tan(half the course change) before the corner.
        let mut capture = (2.0 * v_leg).max(8.0);
        if !last {
            let next = plan.waypoints[self.nav.active + 1].pos();
            let d2 = DVec3::new(next.x - target.x, next.y - target.y, 0.0);
            if d2.length() > 1.0 && leg.length_m > 1.0 {
                let ang = leg.dir.angle_between(d2 / d2.length());
                let radius = v_leg * v_leg / g.acc_max_mps2;
                capture = capture.max((radius * (0.5 * ang).tan()).min(0.9 * leg.length_m));
            }
        }
        let hz = DVec3::new(target.x - pos.x, target.y - pos.y, 0.0).length();
        // The height must be reached only where the leg is vertical or ends in a hover.
        let height_ok = (target.z - pos.z).abs() < 6.0 || (leg.length_m > 1.0 && v_leg > 0.5);
        if !self.nav.finished && (remaining < capture || hz < capture) && height_ok {
            self.nav.reach(plan, pos);
        }
        // Desired ground velocity (horizontal) and height.
        let hover_hold = self.nav.finished && wp.speed_mps < 0.5
            || (last && v_leg < 0.5 && remaining < 40.0)
            || leg.length_m < 1.0;
        let (v_des, z_cmd, vz_ff) = if hover_hold {
            let d = DVec3::new(target.x - pos.x, target.y - pos.y, 0.0) * g.pos_p;
            let lim = 5.0;
            (
                if d.length() > lim {
                    d * (lim / d.length())
                } else {
                    d
                },
                target.z,
                0.0,
            )
        } else {
            let v_cmd =
                v_leg.min((v_next * v_next + 2.0 * g.decel_mps2 * remaining.max(0.0)).sqrt());
            // Carrot guidance: head for the point a look-ahead distance down the leg from the
            // aircraft's projection onto it (well damped however far off the line it is).
            let look = (g.lookahead_s * v_cmd).max(g.lookahead_min_m);
            let to_carrot = leg.dir * look - leg.right * leg.cross_m;
            let dir = to_carrot / to_carrot.length().max(1e-9);
            (dir * v_cmd, leg.z_line_m, leg.slope * v_cmd)
        };
        // The commanded speed changes at most ramp_mps2 per second (a speed step at a
        // waypoint becomes a ramp); its direction follows the guidance at once.
        let sp_des = v_des.length();
        let sp_now = self.v_ramped.length();
        let sp = sp_now + (sp_des - sp_now).clamp(-g.ramp_mps2 * dt, g.ramp_mps2 * dt);
        self.v_ramped = if sp_des > 1e-9 {
            v_des * (sp / sp_des)
        } else {
            DVec3::ZERO
        };
        let v_des = self.v_ramped;
        // Heading: into the relative wind at speed, otherwise held.
        let v_air_des = v_des - DVec3::new(wind.x, wind.y, 0.0);
        if v_des.length() > 8.0 && v_air_des.length() > 8.0 {
            self.heading_cmd_rad = heading_of_enu(v_air_des);
            // (The unit vector along v_air_des is the (sine, cosine) of its heading.)
            let h = DVec3::new(v_air_des.x, v_air_des.y, 0.0);
            self.heading_cmd_dir = h / h.length();
        }
        // Velocity -> acceleration in the heading frame -> attitude.
        let (sh, ch) = trig[2];
        let fwd = DVec3::new(sh, ch, 0.0);
        let right = DVec3::new(ch, -sh, 0.0);
        let dv = v_des - DVec3::new(vel.x, vel.y, 0.0);
        let (a_f, a_r) = if on_ground {
            (
                self.vel_fwd.update(0.0, 0.0, 0.0),
                self.vel_right.update(0.0, 0.0, 0.0),
            )
        } else {
            (
                self.vel_fwd.update(dv.dot(fwd), 0.0, dt),
                self.vel_right.update(dv.dot(right), 0.0, dt),
            )
        };
        let pitch_cmd = (-atan(a_f / G0)).clamp(-g.tilt_max_rad, g.tilt_max_rad);
        let roll_cmd = atan(a_r / G0).clamp(-g.tilt_max_rad, g.tilt_max_rad);
        // Attitude -> rates -> cyclic and pedal.
        let droll = g.att_p[0] * (roll_cmd - e.roll_rad);
        let dpitch = g.att_p[1] * (pitch_cmd - e.pitch_rad);
        let dhead = (g.att_p[2] * wrap_pi(self.heading_cmd_rad - e.heading_rad))
            .clamp(-g.yaw_rate_max_rps, g.yaw_rate_max_rps);
        let rc = euler_rates_to_body(&trig, droll, dpitch, dhead);
        let w = b.rates_body_rps;
        let ground_dt = if on_ground { 0.0 } else { dt };
        let lat = self.rate_p.update(rc.x - w.x, 0.0, ground_dt);
        let lon = -self.rate_q.update(rc.y - w.y, 0.0, ground_dt);
        let pedal = -self.rate_r.update(rc.z - w.z, 0.0, dt);
        // Height -> climb rate -> collective.
        let vz_cmd =
            (g.height_p * (z_cmd - pos.z) + vz_ff).clamp(-g.descent_max_mps, g.climb_max_mps);
        let mut collective = self.climb.update(vz_cmd - vel.z, 0.0, dt);
        // Rotor-speed protection: when the engines cannot hold the rotor speed (power limit),
        // take collective off rather than let the rotor, and the tail rotor's authority, droop.
        if let crate::model::ExtState::Helicopter(hs) = &s.dy.ext {
            let droop = (0.98 * h.rotor.omega_nom_rps - hs.rotor.omega_rps).max(0.0);
            collective -= g.droop_k * droop;
        }
        let l = &h.limits;
        let c = HeliControls {
            collective_rad: collective.clamp(l.collective.min, l.collective.max),
            lat_cyclic_rad: lat.clamp(l.lat_cyclic.min, l.lat_cyclic.max),
            lon_cyclic_rad: lon.clamp(l.lon_cyclic.min, l.lon_cyclic.max),
            pedal_rad: pedal.clamp(l.pedal.min, l.pedal.max),
        };
        ApOutput {
            command: Controls::Helicopter(c),
            release: self.nav.release,
        }
    }
}

/// Flight phase of the fixed-wing autopilot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum FwPhase {
    /// Accelerating on the runway.
    TakeoffRoll,
    /// Rotating and lifting off.
    Rotate,
    /// Flying the plan.
    Airborne,
}

/// Fixed-wing autopilot gains (defaults tuned on the C-130H-class model).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FwGains {
    /// L1 guidance period, s.
    pub l1_period_s: f64,
    /// L1 damping ratio.
    pub l1_damping: f64,
    /// Largest bank angle, rad.
    pub bank_max_rad: f64,
    /// Bank error -> roll rate, 1/s.
    pub roll_p: f64,
    /// Roll-rate loop -> aileron.
    pub rate_p: Gains,
    /// Pitch error -> pitch rate, 1/s.
    pub pitch_p: f64,
    /// Pitch-rate loop -> elevator.
    pub rate_q: Gains,
    /// TECS total-energy-rate loop -> throttle.
    pub energy: Gains,
    /// TECS energy-balance loop -> pitch.
    pub balance: Gains,
    /// Height error -> climb-rate command, 1/s.
    pub height_p: f64,
    /// Speed error -> acceleration command, 1/s.
    pub speed_p: f64,
    /// Largest flight-path angle in climb, rad.
    pub gamma_climb_rad: f64,
    /// Largest flight-path angle in descent, rad (positive number).
    pub gamma_descent_rad: f64,
    /// Sideslip -> rudder, rad/rad.
    pub beta_k: f64,
    /// Yaw-rate error -> rudder, rad per rad/s.
    pub yaw_damp_k: f64,
    /// Runway: heading error -> rudder, rad/rad.
    pub steer_k: f64,
    /// Rotation pitch attitude, rad.
    pub rotate_pitch_rad: f64,
    /// Take-off flap setting.
    pub takeoff_flap: f64,
    /// Height above ground to retract the flaps, m.
    pub flap_retract_agl_m: f64,
}

impl Default for FwGains {
    fn default() -> Self {
        Self {
            l1_period_s: 20.0,
            l1_damping: 0.75,
            bank_max_rad: 30f64.to_radians(),
            roll_p: 1.2,
            rate_p: Gains::new(0.4, 0.2, 0.0),
            pitch_p: 1.2,
            rate_q: Gains::new(1.0, 0.6, 0.0),
            energy: Gains::new(2.5, 0.8, 0.0),
            balance: Gains::new(1.0, 0.25, 0.0),
            height_p: 0.25,
            speed_p: 0.3,
            gamma_climb_rad: 7f64.to_radians(),
            gamma_descent_rad: 6f64.to_radians(),
            beta_k: 1.5,
            yaw_damp_k: 1.0,
            steer_k: 2.0,
            rotate_pitch_rad: 8f64.to_radians(),
            takeoff_flap: 0.5,
            flap_retract_agl_m: 150.0,
        }
    }
}

/// The fixed-wing autopilot.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FwAutopilot {
    /// Gains.
    pub gains: FwGains,
    /// Waypoint state.
    pub nav: Nav,
    /// Phase.
    pub phase: FwPhase,
    rate_p: Pid,
    rate_q: Pid,
    energy: Pid,
    balance: Pid,
    prev_airspeed: f64,
    vdot_filt: f64,
    flap_cmd: f64,
    takeoff_done: bool,
    runway_heading_rad: f64,
    runway_origin: DVec3,
}

impl FwAutopilot {
    /// An autopilot starting from `s`: on the ground it starts the take-off roll; in the air
    /// it presets its integrators to the current (trimmed) controls.
    pub fn new(f: &FwParams, s: &State, gains: FwGains, on_ground: bool) -> Self {
        let l = &f.limits;
        let c = match s.controls {
            Controls::FixedWing(c) => c,
            _ => FwControls::default(),
        };
        let e = s.euler();
        let mut ap = Self {
            gains,
            nav: Nav::new(s.dy.body.pos_enu_m),
            phase: if on_ground {
                FwPhase::TakeoffRoll
            } else {
                FwPhase::Airborne
            },
            rate_p: Pid::new(gains.rate_p, l.aileron.min, l.aileron.max),
            rate_q: Pid::new(gains.rate_q, -l.elevator.max, -l.elevator.min),
            energy: Pid::new(gains.energy, l.throttle.min, l.throttle.max),
            balance: Pid::new(gains.balance, -20f64.to_radians(), 20f64.to_radians()),
            prev_airspeed: f64::NAN,
            vdot_filt: 0.0,
            flap_cmd: if on_ground {
                gains.takeoff_flap
            } else {
                c.flap
            },
            takeoff_done: !on_ground,
            runway_heading_rad: e.heading_rad,
            runway_origin: s.dy.body.pos_enu_m,
        };
        ap.rate_q.preset(-c.elevator_rad);
        ap.energy.preset(c.throttle);
        ap.balance.preset(e.pitch_rad);
        ap
    }

    /// One autopilot update.
    #[allow(
        clippy::too_many_arguments,
        reason = "the autopilot's sensors, each a plain value"
    )]
    pub fn update(
        &mut self,
        f: &FwParams,
        s: &State,
        plan: &Plan,
        wind: DVec3,
        agl_m: f64,
        on_ground: bool,
        dt: f64,
    ) -> ApOutput {
        let g = self.gains;
        let b = &s.dy.body;
        let pos = b.pos_enu_m;
        let vel = b.vel_enu_mps();
        let (e, trig) = Euler::from_quat_with_trig(b.att);
        // Sine, cosine and tangent of the roll angle (from the quaternion, no calls).
        let (sin_roll, cos_roll) = trig[0];
        let tan_roll = sin_roll / cos_roll;
        let va_body = b.vel_body_mps - enu_to_body(b.att, wind);
        let vt = va_body.length().max(1.0);
        let beta = (va_body.y / vt).clamp(-1.0, 1.0).asin();
        let w = b.rates_body_rps;
        // Airspeed rate, filtered (tau 0.3 s).
        if self.prev_airspeed.is_finite() {
            let raw = (vt - self.prev_airspeed) / dt;
            self.vdot_filt += (raw - self.vdot_filt) * (dt / 0.3).min(1.0);
        }
        self.prev_airspeed = vt;
        let l = &f.limits;
        let mass = s.mass.mass_kg;
        // Rotation speed: 1.15 x the stall speed with take-off flap.
        let foil = &f.wing[0].airfoil;
        let cl_max = foil.cl0
            + foil.lift_slope_prad * foil.alpha_stall_rad
            + 0.58 * f.cl_flap * g.takeoff_flap;
        let v_rotate = 1.15 * (2.0 * mass * G0 / (1.225 * f.wing_area_m2 * cl_max)).sqrt();
        match self.phase {
            FwPhase::TakeoffRoll if vt > v_rotate => self.phase = FwPhase::Rotate,
            FwPhase::Rotate if !on_ground && agl_m > 15.0 => {
                self.phase = FwPhase::Airborne;
                self.balance.preset(e.pitch_rad);
                self.energy.preset(1.0);
                self.nav.leg_start = pos;
            }
            _ => {}
        }
        // Flaps: take-off setting until safely up and fast.
        if self.phase == FwPhase::Airborne
            && agl_m > g.flap_retract_agl_m
            && vt > 1.3 * f.stall_speed_mps(mass)
        {
            self.flap_cmd = 0.0;
        }
        let (pitch_cmd, throttle, roll_cmd, rudder) = match self.phase {
            FwPhase::TakeoffRoll | FwPhase::Rotate => {
                // Runway centre line by rudder and nose wheel, wings level, full power.
                let dir = enu_of_heading(self.runway_heading_rad);
                let rel = pos - self.runway_origin;
                let cross = rel.dot(DVec3::new(dir.y, -dir.x, 0.0));
                let head_cmd = self.runway_heading_rad - (0.02 * cross).clamp(-0.1, 0.1);
                let rud = g.steer_k * wrap_pi(head_cmd - e.heading_rad) - g.yaw_damp_k * w.z;
                let pitch = if self.phase == FwPhase::Rotate {
                    g.rotate_pitch_rad
                } else {
                    0.0
                };
                (pitch, 1.0, 0.0, rud)
            }
            FwPhase::Airborne => {
                let wp = plan.waypoints[self.nav.active];
                let target = wp.pos();
                let vg_h = DVec3::new(vel.x, vel.y, 0.0);
                let vg = vg_h.length().max(1.0);
                let leg = leg_geometry(self.nav.leg_start, target, pos, vg_h / vg);
                // tan of the bank limit by the series sine and cosine (a few ulp of libm's).
                let tan_bank_max = {
                    let (s, c) = sin_cos(g.bank_max_rad);
                    s / c
                };
                let turn_r = vg * vg / (G0 * tan_bank_max);
                let remaining = leg.length_m - leg.along_m;
                // Switch with turn anticipation toward the next leg.
                if !self.nav.finished {
                    let anticip = if self.nav.active + 1 < plan.waypoints.len() {
                        let next = plan.waypoints[self.nav.active + 1].pos();
                        let d2 = DVec3::new(next.x - target.x, next.y - target.y, 0.0);
                        let ang = if d2.length() > 1.0 {
                            leg.dir.angle_between(d2 / d2.length())
                        } else {
                            0.0
                        };
                        turn_r * (0.5 * ang).tan().min(3.0)
                    } else {
                        0.0
                    };
                    if remaining < anticip.max(2.0 * vg * dt + 5.0) {
                        self.nav.reach(plan, pos);
                    }
                }
                // L1 lateral guidance (Park, Deyst & How 2004) on the current leg. L1 is kept
                // above the turn radius at the bank limit, else the law asks for more lateral
                // acceleration than the bank limit gives and saturates into a weave.
                let l1 = (g.l1_damping * g.l1_period_s * vg / std::f64::consts::PI)
                    .max(1.1 * turn_r)
                    .max(50.0);
                let cross = leg.cross_m.clamp(-0.99 * l1, 0.99 * l1);
                let ahead = (l1 * l1 - cross * cross).sqrt();
                let ref_pt = self.nav.leg_start + leg.dir * (leg.along_m + ahead);
                let to_ref = DVec3::new(ref_pt.x - pos.x, ref_pt.y - pos.y, 0.0);
                let eta = wrap_pi(heading_of_enu(to_ref) - heading_of_enu(vg_h));
                let a_lat = 2.0 * vg * vg / l1 * sin_cos(eta).0;
                let roll = atan(a_lat / G0).clamp(-g.bank_max_rad, g.bank_max_rad);
                // TECS.
                let v_cmd = wp.speed_mps;
                let climb_cmd = g.height_p * (leg.z_line_m - pos.z) + leg.slope * vg;
                let gamma_cmd = (climb_cmd / vt).clamp(-g.gamma_descent_rad, g.gamma_climb_rad);
                let gamma = (vel.z / vel.length().max(1.0)).clamp(-1.0, 1.0).asin();
                let vdot_cmd = (g.speed_p * (v_cmd - vt)).clamp(-1.5, 1.5);
                let e_t = (gamma_cmd - gamma) + (vdot_cmd - self.vdot_filt) / G0;
                let e_b = (gamma_cmd - gamma) - (vdot_cmd - self.vdot_filt) / G0;
                let thr = self.energy.update(e_t, 0.0, dt);
                let pitch = self.balance.update(e_b, 0.0, dt);
                // Coordinated turn: rudder nulls sideslip and damps yaw beyond the turn rate.
                let r_turn = G0 * tan_roll / vt * cos_roll;
                let rud = g.beta_k * beta - g.yaw_damp_k * (w.z - r_turn);
                (pitch, thr, roll, rud)
            }
        };
        // Pitch -> pitch rate -> elevator (positive elevator pitches nose down).
        let q_turn = G0 / vt * sin_roll * tan_roll;
        let q_cmd = g.pitch_p * (pitch_cmd - e.pitch_rad) + q_turn;
        let q_dt = if self.phase == FwPhase::TakeoffRoll {
            0.0
        } else {
            dt
        };
        let elevator = -self.rate_q.update(q_cmd - w.y, 0.0, q_dt);
        // Bank -> roll rate -> aileron.
        let p_cmd = (g.roll_p * (roll_cmd - e.roll_rad)).clamp(-0.25, 0.25);
        let aileron = self
            .rate_p
            .update(p_cmd - w.x, 0.0, if on_ground { 0.0 } else { dt });
        let c = FwControls {
            elevator_rad: elevator.clamp(l.elevator.min, l.elevator.max),
            aileron_rad: aileron.clamp(l.aileron.min, l.aileron.max),
            rudder_rad: rudder.clamp(l.rudder.min, l.rudder.max),
            flap: self.flap_cmd.clamp(l.flap.min, l.flap.max),
            throttle: throttle.clamp(l.throttle.min, l.throttle.max),
            brake: 0.0,
        };
        ApOutput {
            command: Controls::FixedWing(c),
            release: self.nav.release,
        }
    }
}

/// Either autopilot.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Autopilot {
    /// Helicopter autopilot.
    Helicopter(HeliAutopilot),
    /// Fixed-wing autopilot.
    FixedWing(FwAutopilot),
}

impl Autopilot {
    /// The default autopilot for `p`, starting from `s`.
    pub fn new(p: &Params, s: &State, ground: &Ground) -> Self {
        let on_ground = contact_depth(p, s, ground) > -0.05;
        match &p.airframe {
            Airframe::Helicopter(h) => {
                let mut ap = HeliAutopilot::new(h, s, HeliGains::default());
                if on_ground {
                    // Before lifting off a pilot sets the cyclic and pedal near their hover
                    // positions; preset the loops from a hover trim at this mass.
                    let pos = s.dy.body.pos_enu_m + DVec3::new(0.0, 0.0, 500.0);
                    let heading = s.euler().heading_rad;
                    let t = TrimTarget::hover(pos, heading, DVec3::ZERO, s.tank.water_kg);
                    if let Ok(tr) = trim_helicopter(p, &t, &Wind::Calm) {
                        ap.preset_from(&tr);
                    }
                }
                Autopilot::Helicopter(ap)
            }
            Airframe::FixedWing(f) => {
                Autopilot::FixedWing(FwAutopilot::new(f, s, FwGains::default(), on_ground))
            }
        }
    }

    /// Waypoint state.
    pub fn nav(&self) -> &Nav {
        match self {
            Autopilot::Helicopter(a) => &a.nav,
            Autopilot::FixedWing(a) => &a.nav,
        }
    }

    /// One update: the commands for the next step.
    pub fn update(
        &mut self,
        p: &Params,
        s: &State,
        plan: &Plan,
        wind: DVec3,
        ground: &Ground,
        dt: f64,
    ) -> ApOutput {
        let on_ground = contact_depth_exceeds(p, s, ground, -0.05);
        let pos = s.dy.body.pos_enu_m;
        let agl = pos.z - ground.height_at(pos.x, pos.y);
        match (self, &p.airframe) {
            (Autopilot::Helicopter(a), Airframe::Helicopter(h)) => {
                a.update(h, s, plan, wind, on_ground, dt)
            }
            (Autopilot::FixedWing(a), Airframe::FixedWing(f)) => {
                a.update(f, s, plan, wind, agl, on_ground, dt)
            }
            _ => ApOutput {
                command: s.controls,
                release: false,
            },
        }
    }
}
