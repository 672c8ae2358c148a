//! The helicopter airframe: main rotor, tail rotor, horizontal and vertical tail, fuselage
//! (paper eqs 48-62), engine governor and skids.
//!
//! Components, in the order [`heli_loads`] sums them (eqs 61-62):
//! 1. main rotor, blade elements with flapping and inflow ([`crate::rotor`]), eqs 48-59;
//! 2. engine torque reaction on the fuselage (governor within the power available);
//! 3. tail rotor: blade-element thrust integrated in closed form over a uniform-inflow disc
//!    (C_T = sigma a / 2 [theta (1/3 + mu^2/2) - lambda / 2]) with its own lagged momentum
//!    inflow, the cheap form of eqs 52-58 for a rotor whose flapping does not matter here;
//! 4. horizontal and vertical tail as lifting surfaces (eqs 50-54 without rotation);
//! 5. fuselage as equivalent flat plates along its axes (eq 60), in the main rotor's wake at
//!    low speed (download).

use glam::DVec3;

use crate::aero::Airfoil;
use crate::body::Loads;
use crate::error::{check_positive, check_range, AircraftError};
use crate::frames::AboutY;
use crate::ground::{Contact, ContactKind};
use crate::pid::Actuator;
use crate::rotor::{
    rotor_derivative, rotor_loads_prepared, RotorEnv, RotorParams, RotorPrep, RotorState,
    SwashInputs,
};
use crate::surface::{bluff_drag, Surface};

/// Tail-rotor constants.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TailRotorParams {
    /// Radius, m.
    pub radius_m: f64,
    /// Blades.
    pub blades: usize,
    /// Chord, m.
    pub chord_m: f64,
    /// Tail-rotor speed / main-rotor speed (gear ratio).
    pub gear_ratio: f64,
    /// Lift-curve slope, per rad.
    pub lift_slope_prad: f64,
    /// Profile drag coefficient.
    pub cd0: f64,
    /// Largest blade loading C_T / sigma before stall.
    pub ct_sigma_max: f64,
    /// Hub position from the datum, body axes, m.
    pub hub_body_m: DVec3,
    /// Unit thrust direction, body axes (to the right for a counter-clockwise main rotor).
    pub thrust_axis: DVec3,
}

/// Engine(s) and rotor-speed governor.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EngineParams {
    /// Shaft power available at sea level (or the transmission limit), W.
    pub power_max_w: f64,
    /// Governor proportional gain, N m per rad/s of droop.
    pub gov_kp: f64,
    /// Governor integral gain, N m per rad of accumulated droop.
    pub gov_ki: f64,
}

/// Ranges and rates of the helicopter's controls.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeliLimits {
    /// Collective pitch at 0.75 R, rad.
    pub collective: Actuator,
    /// Lateral cyclic, rad.
    pub lat_cyclic: Actuator,
    /// Longitudinal cyclic, rad.
    pub lon_cyclic: Actuator,
    /// Tail-rotor collective (pedal), rad.
    pub pedal: Actuator,
}

/// Control positions of the helicopter.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeliControls {
    /// Collective pitch at 0.75 R, rad.
    pub collective_rad: f64,
    /// Lateral cyclic, rad (positive rolls right).
    pub lat_cyclic_rad: f64,
    /// Longitudinal cyclic, rad (positive pitches nose down).
    pub lon_cyclic_rad: f64,
    /// Tail-rotor collective, rad (positive yaws nose left).
    pub pedal_rad: f64,
}

impl HeliControls {
    /// The main-rotor swashplate part.
    pub fn swash(&self) -> SwashInputs {
        SwashInputs {
            collective_rad: self.collective_rad,
            lat_cyclic_rad: self.lat_cyclic_rad,
            lon_cyclic_rad: self.lon_cyclic_rad,
        }
    }
}

/// Dry (no water) mass properties, given as a rigid part.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DryMass {
    /// Mass, kg.
    pub mass_kg: f64,
    /// CG from the datum, body axes, m.
    pub cg_body_m: DVec3,
    /// Roll inertia about the CG, kg m^2.
    pub ixx_kgm2: f64,
    /// Pitch inertia, kg m^2.
    pub iyy_kgm2: f64,
    /// Yaw inertia, kg m^2.
    pub izz_kgm2: f64,
    /// Product of inertia I_xz, kg m^2.
    pub ixz_kgm2: f64,
}

impl DryMass {
    /// Check the constants.
    pub fn validate(&self, prefix: &str) -> Result<(), AircraftError> {
        let f = |n: &str| format!("{prefix}.{n}");
        check_positive(&f("mass_kg"), self.mass_kg, 500_000.0)?;
        check_positive(&f("ixx_kgm2"), self.ixx_kgm2, 1e8)?;
        check_positive(&f("iyy_kgm2"), self.iyy_kgm2, 1e8)?;
        check_positive(&f("izz_kgm2"), self.izz_kgm2, 1e8)?;
        let lim = (self.ixx_kgm2 * self.izz_kgm2).sqrt();
        check_range(&f("ixz_kgm2"), self.ixz_kgm2, -0.9 * lim, 0.9 * lim)?;
        // Triangle inequality of principal moments (a physical body).
        let (a, b, c) = (self.ixx_kgm2, self.iyy_kgm2, self.izz_kgm2);
        if a + b < c * 0.999 || b + c < a * 0.999 || a + c < b * 0.999 {
            return Err(AircraftError::invalid(
                f("ixx_kgm2/iyy_kgm2/izz_kgm2"),
                format!("{a}/{b}/{c}"),
                "moments that satisfy the triangle inequality",
            ));
        }
        Ok(())
    }
}

/// Helicopter constants.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeliParams {
    /// Main rotor.
    pub rotor: RotorParams,
    /// Tail rotor.
    pub tail_rotor: TailRotorParams,
    /// Horizontal stabiliser.
    pub htail: Surface,
    /// Vertical fin.
    pub vtail: Surface,
    /// Fuselage equivalent flat-plate areas along body x, y, z, m^2.
    pub fuselage_drag_area_m2: DVec3,
    /// Fuselage reference point (where its drag acts), from the datum, m.
    pub fuselage_ref_body_m: DVec3,
    /// Fraction of the main-rotor induced velocity the fuselage sees in hover (download).
    pub fuselage_wake_factor: f64,
    /// Engine and governor.
    pub engine: EngineParams,
    /// Dry mass.
    pub dry: DryMass,
    /// Skid contact points.
    pub contacts: Vec<Contact>,
    /// Control ranges.
    pub limits: HeliLimits,
}

impl HeliParams {
    /// UH-60A-class firefighting helicopter (about 6.6 t dry, 10 t with a 3.4 t belly tank),
    /// from VALIDATION.md and Howlett's GenHel data (NASA CR-166309): tail rotor R 1.676 m,
    /// 4 blades, chord 0.247 m, 124.6 rad/s; stabilator 4.18 m^2, fin 3.0 m^2; inertias of
    /// GenHel scaled to the dry mass; 2535 kW transmission limit.
    pub fn uh60a() -> Self {
        let rotor = RotorParams::uh60a();
        let tail_foil = |a: f64| Airfoil {
            lift_slope_prad: a,
            cl0: 0.0,
            cd0: 0.01,
            cd2: 0.0,
            k_induced: 0.08,
            alpha_stall_rad: 0.30,
            stall_blend_rad: 0.2,
        };
        let skid = |x: f64, y: f64| Contact {
            pos_body_m: DVec3::new(x, y, 1.6),
            stiffness_npm: 5.0e5,
            damping_nspm: 4.0e4,
            kind: ContactKind::Skid,
        };
        Self {
            rotor,
            tail_rotor: TailRotorParams {
                radius_m: 1.676,
                blades: 4,
                chord_m: 0.247,
                gear_ratio: 124.6 / 27.0,
                lift_slope_prad: 5.73,
                cd0: 0.0095,
                ct_sigma_max: 0.14,
                hub_body_m: DVec3::new(-9.93, 0.0, -1.95),
                thrust_axis: DVec3::Y,
            },
            htail: Surface {
                pos_body_m: DVec3::new(-8.9, 0.0, -0.2),
                chord_axis: DVec3::X,
                normal_axis: -DVec3::Z,
                area_m2: 4.18,
                incidence_rad: 0.0,
                airfoil: tail_foil(3.5),
            },
            vtail: Surface {
                pos_body_m: DVec3::new(-8.6, 0.0, -1.2),
                chord_axis: DVec3::X,
                normal_axis: DVec3::Y,
                area_m2: 3.0,
                incidence_rad: 4f64.to_radians(),
                airfoil: tail_foil(3.0),
            },
            fuselage_drag_area_m2: DVec3::new(2.3, 18.0, 22.0),
            fuselage_ref_body_m: DVec3::ZERO,
            fuselage_wake_factor: 1.0,
            engine: EngineParams {
                power_max_w: 2.535e6,
                gov_kp: 8.0e4,
                gov_ki: 8.0e4,
            },
            dry: DryMass {
                mass_kg: 6_600.0,
                cg_body_m: DVec3::ZERO,
                ixx_kgm2: 5_750.0,
                iyy_kgm2: 47_500.0,
                izz_kgm2: 45_400.0,
                ixz_kgm2: 2_320.0,
            },
            contacts: vec![
                skid(1.5, 1.3),
                skid(1.5, -1.3),
                skid(-1.5, 1.3),
                skid(-1.5, -1.3),
            ],
            limits: HeliLimits {
                collective: Actuator {
                    min: 0.0,
                    max: 22f64.to_radians(),
                    rate_max: 12f64.to_radians(),
                },
                lat_cyclic: Actuator {
                    min: -8f64.to_radians(),
                    max: 8f64.to_radians(),
                    rate_max: 25f64.to_radians(),
                },
                lon_cyclic: Actuator {
                    min: -12f64.to_radians(),
                    max: 12f64.to_radians(),
                    rate_max: 25f64.to_radians(),
                },
                pedal: Actuator {
                    min: -12f64.to_radians(),
                    max: 28f64.to_radians(),
                    rate_max: 40f64.to_radians(),
                },
            },
        }
    }

    /// Check every constant.
    pub fn validate(&self) -> Result<(), AircraftError> {
        self.rotor.validate("helicopter.rotor")?;
        self.dry.validate("helicopter.dry")?;
        let t = &self.tail_rotor;
        check_range("helicopter.tail_rotor.radius_m", t.radius_m, 0.2, 5.0)?;
        check_range("helicopter.tail_rotor.chord_m", t.chord_m, 0.02, 1.0)?;
        check_range("helicopter.tail_rotor.gear_ratio", t.gear_ratio, 1.0, 15.0)?;
        check_range(
            "helicopter.engine.power_max_w",
            self.engine.power_max_w,
            1e4,
            2e7,
        )?;
        check_range(
            "helicopter.fuselage_wake_factor",
            self.fuselage_wake_factor,
            0.0,
            2.0,
        )?;
        if self.contacts.is_empty() {
            return Err(AircraftError::invalid(
                "helicopter.contacts",
                "[]",
                "at least three contact points",
            ));
        }
        Ok(())
    }
}

/// Evolving helicopter-specific state.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HeliState {
    /// Main rotor.
    pub rotor: RotorState,
    /// Tail-rotor induced velocity, m/s.
    pub tail_inflow_mps: f64,
    /// Governor integral of rotor-speed droop, rad.
    pub governor_int: f64,
}

impl HeliState {
    /// `self + h d`.
    #[inline]
    pub fn add_scaled(&self, d: &HeliState, h: f64) -> HeliState {
        HeliState {
            rotor: self.rotor.add_scaled(&d.rotor, h),
            tail_inflow_mps: self.tail_inflow_mps + d.tail_inflow_mps * h,
            governor_int: self.governor_int + d.governor_int * h,
        }
    }

    /// RK4's final combination in one pass (see [`crate::body::Integrable::rk4_combine`]).
    #[inline]
    pub fn rk4_combine(&self, k: [&HeliState; 4], h: f64) -> HeliState {
        use crate::body::rk4_sum;
        HeliState {
            rotor: self
                .rotor
                .rk4_combine([&k[0].rotor, &k[1].rotor, &k[2].rotor, &k[3].rotor], h),
            tail_inflow_mps: rk4_sum(
                self.tail_inflow_mps,
                [
                    k[0].tail_inflow_mps,
                    k[1].tail_inflow_mps,
                    k[2].tail_inflow_mps,
                    k[3].tail_inflow_mps,
                ],
                h,
            ),
            governor_int: rk4_sum(
                self.governor_int,
                [
                    k[0].governor_int,
                    k[1].governor_int,
                    k[2].governor_int,
                    k[3].governor_int,
                ],
                h,
            ),
        }
    }

    /// True when finite.
    pub fn is_finite(&self) -> bool {
        self.rotor.is_finite() && self.tail_inflow_mps.is_finite() && self.governor_int.is_finite()
    }
}

/// What the helicopter reports for outputs and the coupling to the air.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct HeliReport {
    /// Main-rotor thrust along the shaft, N.
    pub thrust_n: f64,
    /// Main-rotor induced velocity (downwash at the disc), m/s.
    pub downwash_mps: f64,
    /// Rotor speed, rad/s.
    pub omega_rps: f64,
    /// Engine shaft power, W.
    pub engine_power_w: f64,
    /// Tail-rotor thrust, N.
    pub tail_thrust_n: f64,
}

/// Everything the helicopter kernel needs from the rigid body and the air at one instant.
#[derive(Clone, Copy, Debug)]
pub struct HeliEnv {
    /// CG velocity relative to the air, body axes, m/s.
    pub vel_air_body: DVec3,
    /// Body rates, rad/s.
    pub omega_body: DVec3,
    /// Air density, kg/m^3.
    pub rho: f64,
    /// Density ratio to sea level (engine lapse).
    pub sigma: f64,
    /// Rotor hub height above the ground, m.
    pub hub_agl_m: f64,
    /// Current CG from the datum, body axes, m.
    pub cg_body_m: DVec3,
    /// Engine power lapse with density, sigma^0.7 (computed once per step).
    pub power_lapse: f64,
    /// Rotation body -> hub (the shaft tilt, its matrix built once per step).
    pub hub_rotation: AboutY,
}

/// What [`heli_loads`] needs that holds through an RK4 step (the constants, the CG, the
/// collective, the density and the engine lapse): built once per step ([`HeliPrep::new`]) and
/// used by every stage ([`heli_loads_prepared`]); the same numbers as forming them per call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeliPrep {
    /// Main rotor.
    pub rotor: RotorPrep,
    /// CG it was built for, body axes, m.
    pub cg_body_m: DVec3,
    /// Main-rotor hub, tail-rotor hub, stabiliser, fin and fuselage reference from the CG, m.
    r_hub: DVec3,
    r_tr: DVec3,
    r_htail: DVec3,
    r_vtail: DVec3,
    r_fus: DVec3,
    /// 0.5 rho S of the stabiliser and the fin, N s^2/m^2.
    q_area_htail: f64,
    q_area_vtail: f64,
    /// Engine power available, W.
    p_avail: f64,
    /// Tail rotor: solidity, sigma a / 2, C_T limit, rho A, 2 rho A, 0.5 / (rho A), 1 / m_a.
    tr_sigma: f64,
    tr_half_sigma_a: f64,
    tr_ct_max: f64,
    tr_rho_a: f64,
    tr_two_rho_a: f64,
    tr_half_inv_rho_a: f64,
    tr_inv_m_a: f64,
}

impl HeliPrep {
    /// The step's constants of `p` with collective `collective_rad`, density `rho`, the CG at
    /// `cg` and engine power lapse `power_lapse` (as [`HeliEnv`] holds them).
    pub fn new(p: &HeliParams, collective_rad: f64, rho: f64, cg: DVec3, power_lapse: f64) -> Self {
        let t = &p.tail_rotor;
        let tr_area = std::f64::consts::PI * t.radius_m * t.radius_m;
        let tr_sigma = t.blades as f64 * t.chord_m / (std::f64::consts::PI * t.radius_m);
        let tr_rho_a = rho * tr_area;
        Self {
            rotor: RotorPrep::new(&p.rotor, collective_rad, rho),
            cg_body_m: cg,
            r_hub: p.rotor.hub_body_m - cg,
            r_tr: t.hub_body_m - cg,
            r_htail: p.htail.pos_body_m - cg,
            r_vtail: p.vtail.pos_body_m - cg,
            r_fus: p.fuselage_ref_body_m - cg,
            q_area_htail: 0.5 * rho * p.htail.area_m2,
            q_area_vtail: 0.5 * rho * p.vtail.area_m2,
            p_avail: p.engine.power_max_w * power_lapse.min(1.0),
            tr_sigma,
            tr_half_sigma_a: 0.5 * tr_sigma * t.lift_slope_prad,
            tr_ct_max: t.ct_sigma_max * tr_sigma,
            tr_rho_a,
            tr_two_rho_a: 2.0 * tr_rho_a,
            tr_half_inv_rho_a: 0.5 / tr_rho_a,
            tr_inv_m_a: 3.0 / (8.0 * rho * t.radius_m * t.radius_m * t.radius_m),
        }
    }
}

/// Tail-rotor thrust (N), power (W) and inflow rate for pitch `theta`, hub air velocity `v`
/// (body axes) and main-rotor speed `omega_main`.
#[cfg(test)]
fn tail_rotor(
    p: &TailRotorParams,
    theta: f64,
    v: DVec3,
    omega_main: f64,
    vi: f64,
    rho: f64,
) -> (f64, f64, f64) {
    let h = HeliParams {
        tail_rotor: *p,
        ..HeliParams::uh60a()
    };
    let k = HeliPrep::new(&h, 0.0, rho, DVec3::ZERO, 1.0);
    tail_rotor_prepared(p, &k, theta, v, omega_main, vi)
}

/// [`tail_rotor`] with the step's constants `k`.
#[inline(always)]
fn tail_rotor_prepared(
    p: &TailRotorParams,
    k: &HeliPrep,
    theta: f64,
    v: DVec3,
    omega_main: f64,
    vi: f64,
) -> (f64, f64, f64) {
    let omega = omega_main * p.gear_ratio;
    let tip = (omega * p.radius_m).max(1.0);
    // (Divisions by the tip speed and the apparent mass as products with reciprocals: they
    // sit on the kernel's critical path.)
    let inv_tip = 1.0 / tip;
    let sigma = k.tr_sigma;
    // Axial velocity through the disc in the thrust direction (air arriving from the far side).
    let vc = v.dot(p.thrust_axis);
    let vip = (v - p.thrust_axis * vc).length();
    let mu = vip * inv_tip;
    let lambda = (vc + vi) * inv_tip;
    let ct_max = k.tr_ct_max;
    let ct = (k.tr_half_sigma_a * (theta * (1.0 / 3.0 + 0.5 * mu * mu) - 0.5 * lambda))
        .clamp(-ct_max, ct_max);
    let rho_a = k.tr_rho_a;
    let thrust = ct * rho_a * tip * tip;
    let power = thrust * (vc + vi)
        + rho_a * (tip * tip * tip) * sigma * p.cd0 * 0.125 * (1.0 + 4.6 * mu * mu);
    // Lagged momentum inflow, signed so reverse thrust gives reverse inflow.
    // (sqrt(max(a, 0.09 b)) = max(sqrt(a), 0.3 sqrt(b)): one square root.)
    let vt = (vip * vip + (vc + vi) * (vc + vi))
        .max(0.09 * thrust.abs() * k.tr_half_inv_rho_a)
        .sqrt();
    let vi_rate = (thrust - k.tr_two_rho_a * vt * vi) * k.tr_inv_m_a;
    (thrust, power.max(0.0), vi_rate)
}

/// Sum the helicopter's loads (eqs 61-62, gravity and ground excluded) and return the
/// derivative of its own state.
#[inline(always)]
pub fn heli_loads(
    p: &HeliParams,
    s: &HeliState,
    c: &HeliControls,
    env: &HeliEnv,
) -> (Loads, HeliState, HeliReport) {
    let k = HeliPrep::new(p, c.collective_rad, env.rho, env.cg_body_m, env.power_lapse);
    heli_loads_prepared(p, &k, s, c, env)
}

/// [`heli_loads`] with the step's constants `k` already built (for `c.collective_rad` and
/// `env`'s density, CG and power lapse).
#[inline(always)]
pub fn heli_loads_prepared(
    p: &HeliParams,
    k: &HeliPrep,
    s: &HeliState,
    c: &HeliControls,
    env: &HeliEnv,
) -> (Loads, HeliState, HeliReport) {
    debug_assert!(k.cg_body_m == env.cg_body_m);
    let omega = s.rotor.omega_rps;
    // 1. Main rotor in the hub frame.
    let q_hub = env.hub_rotation;
    let r_hub = k.r_hub;
    let v_hub = q_hub.apply_inverse(env.vel_air_body + env.omega_body.cross(r_hub));
    let renv = RotorEnv {
        vel_hub_air_mps: v_hub,
        omega_hub_rps: q_hub.apply_inverse(env.omega_body),
        rho: env.rho,
        hub_agl_m: env.hub_agl_m,
    };
    let ro = rotor_loads_prepared(&p.rotor, &k.rotor, &s.rotor, &c.swash(), &renv);
    // (The sums start from the rotor's force and moment rather than from zero plus them.)
    let f_rotor = q_hub.apply(ro.force_hub_n);
    let mut loads = Loads {
        force_n: f_rotor,
        moment_nm: r_hub.cross(f_rotor),
    };
    loads.moment_nm += q_hub.apply(ro.moment_hub_nm);
    // 2. Engine: PI governor on rotor speed within the power available.
    let e = &p.engine;
    let droop = p.rotor.omega_nom_rps - omega;
    let p_avail = k.p_avail;
    let inv_omega = 1.0 / omega.max(1.0);
    let q_max = p_avail * inv_omega;
    let q_unsat = e.gov_kp * droop + e.gov_ki * s.governor_int;
    let q_eng = q_unsat.clamp(0.0, q_max);
    let gov_rate = if (q_unsat > q_max && droop > 0.0) || (q_unsat < 0.0 && droop < 0.0) {
        0.0
    } else {
        droop
    };
    // Reaction on the fuselage: the engine turns the rotor along -z_h, so it pushes back +z_h.
    loads.moment_nm += q_hub.apply_z(q_eng);
    // 3. Tail rotor.
    let tr = &p.tail_rotor;
    let r_tr = k.r_tr;
    let v_tr = env.vel_air_body + env.omega_body.cross(r_tr);
    let (t_tr, p_tr, vi_tr_rate) =
        tail_rotor_prepared(tr, k, c.pedal_rad, v_tr, omega, s.tail_inflow_mps);
    loads.add_at(tr.thrust_axis * t_tr, r_tr);
    // 4. Tail surfaces.
    // (No control increments, given as -0: x + (-0) is x for every x, so the additions
    // drop out.)
    let lh = p.htail.load_prepared(
        env.vel_air_body,
        env.omega_body,
        k.r_htail,
        k.q_area_htail,
        -0.0,
        -0.0,
    );
    loads.add_at(lh.force_n, k.r_htail);
    let lv = p.vtail.load_prepared(
        env.vel_air_body,
        env.omega_body,
        k.r_vtail,
        k.q_area_vtail,
        -0.0,
        -0.0,
    );
    loads.add_at(lv.force_n, k.r_vtail);
    // 5. Fuselage in the rotor wake (the wake washes off the fuselage as forward speed grows).
    let vi = s.rotor.inflow_mps.max(0.0);
    let vh2 = env.vel_air_body.x.powi(2) + env.vel_air_body.y.powi(2);
    let wake = p.fuselage_wake_factor * vi * (vi * vi / (vi * vi + vh2 + 1e-9));
    let v_fus = crate::rotor::z_minus(env.vel_air_body, wake);
    let r_fus = k.r_fus;
    loads.add_at(
        bluff_drag(
            p.fuselage_drag_area_m2,
            v_fus + env.omega_body.cross(r_fus),
            env.rho,
        ),
        r_fus,
    );
    // Rotor speed: engine minus the tail rotor's share.
    let shaft = q_eng - p_tr * inv_omega;
    let d_rotor = rotor_derivative(&p.rotor, &s.rotor, &ro, shaft);
    let d = HeliState {
        rotor: d_rotor,
        tail_inflow_mps: vi_tr_rate,
        governor_int: gov_rate,
    };
    let rep = HeliReport {
        thrust_n: ro.thrust_n,
        downwash_mps: s.rotor.inflow_mps,
        omega_rps: omega,
        engine_power_w: q_eng * omega,
        tail_thrust_n: t_tr,
    };
    (loads, d, rep)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_helicopter_validates_and_rejects_negative_mass() {
        let mut p = HeliParams::uh60a();
        p.validate().unwrap();
        p.dry.mass_kg = -10.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("helicopter.dry.mass_kg") && e.contains("-10"),
            "{e}"
        );
    }

    #[test]
    fn tail_rotor_thrust_grows_with_pitch_and_falls_with_axial_inflow() {
        let p = HeliParams::uh60a().tail_rotor;
        let t = |th: f64, vi: f64| tail_rotor(&p, th, DVec3::ZERO, 27.0, vi, 1.225).0;
        assert!(t(0.2, 5.0) > t(0.1, 5.0));
        assert!(t(0.2, 10.0) < t(0.2, 5.0));
        assert!(t(-0.1, 0.0) < 0.0);
    }
}
