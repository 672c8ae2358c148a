//! Blade-element main rotor (paper eqs 48-59) with blade flapping and momentum inflow.
//!
//! Hub frame: the body frame tilted forward by the shaft angle; z_h points down the shaft. The
//! rotor turns counter-clockwise seen from above (UH-60 sense): spin vector -Omega z_h, azimuth
//! psi measured from the tail, blade b at psi + 2 pi b / N_b, advancing side on the right.
//!
//! Per blade (eqs 48-57): elements at r_i = l i + dis - l/2 (eq 48, l = (R - dis)/N);
//! the element velocity is the sum of rotation Omega x r (eq 49), body rotation
//! omega_h x r (eq 50) and the hub's air-relative velocity (eq 51), plus two terms the paper
//! leaves out and a real rotor cannot: the induced inflow through the disc and the flapping
//! velocity r dbeta/dt. Lift and drag follow eqs 52-54 ([`crate::aero::element_force`]) and
//! are summed over elements and blades (eqs 56-59).
//!
//! The span integral: eq 48's N equal elements at their midpoints, or N Gauss-Legendre
//! stations ([`Spanwise`]); the UH-60A default is 4 Gauss stations, which agree with a
//! 32-element midpoint sum within 0.1 % in thrust and 0.25 % in torque, instant by instant,
//! from hover to 60 m/s trimmed flight, with cyclic and body rates (the old default of 8
//! midpoints was 0.2-0.4 % off in thrust; see the tests). The kernel keeps one blade per
//! vector lane and is compiled for each small station count (issue 4's speed target).
//!
//! Decisions the paper leaves open (DESIGN.md 4.3):
//! - Induced inflow: uniform momentum inflow with a first-order lag, the apparent-mass form of
//!   Pitt-Peters' uniform mode, m_a dv_i/dt = T - 2 rho A V_T v_i with m_a = (8/3) rho R^3 and
//!   Glauert's V_T = sqrt(V_h^2 + (V_c + v_i)^2). Without it a blade-element rotor gives about
//!   twice the thrust at a given collective; [`InflowModel::Off`] keeps v_i = 0 for that
//!   ablation. Ground effect scales the thrust the inflow sees by Cheeseman-Bennett's
//!   1 - (R/4z)^2 (faded with forward speed).
//! - Flapping: rigid blades on a centre-spring equivalent hinge (Padfield's CSER): per blade
//!   I_b (beta'' + Omega^2 sin(beta) cos(beta)) = M_aero - K_beta beta + gyroscopic coupling
//!   with the body rates. The spring stands for the real hinge offset; it carries the flap
//!   moment to the hub, and the tilted blades tilt the thrust: cyclic pitch controls the
//!   direction of F_R through the tip-path plane, as the paper says. The blades' weight moment
//!   and the body's angular accelerations in the flap equation are neglected (both < 1 % of
//!   the centrifugal and aerodynamic moments).
//! - Torque: the aerodynamic torque about the shaft goes into the rotor speed equation
//!   I_R dOmega/dt = Q_engine + Q_aero - Q_tail; the fuselage feels the engine's reaction.

use glam::{DQuat, DVec3};
use std::f64::consts::TAU;
use std::sync::OnceLock;

use crate::aero::{element_force, Airfoil};
use crate::error::{check_positive, check_range, AircraftError};
use crate::fastmath::sin_cos;

/// Most blades a rotor may have.
pub const MAX_BLADES: usize = 6;
/// Most blade elements per blade.
pub const MAX_ELEMENTS: usize = 32;

/// Induced-inflow model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum InflowModel {
    /// Uniform momentum inflow with the apparent-mass lag (default).
    MomentumLag,
    /// No induced inflow (the paper's eqs 48-59 as written; for the ablation only).
    Off,
}

/// Where the blade elements sit along the span, and what each weighs, in the span integral of
/// eqs 56-59.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Spanwise {
    /// The paper's eq 48: N equal elements of length l = (R - dis) / N, each evaluated at its
    /// centre (the midpoint rule; error O(1/N^2)).
    #[default]
    Midpoint,
    /// N Gauss-Legendre points over [dis, R] with their weights as element lengths: the same
    /// integral, exact for loadings polynomial in r up to degree 2N - 1, so a few points
    /// match many midpoint elements (see the tests of this module).
    GaussLegendre,
}

/// Blade-element stations along the span: radius and span weight (the element length dr of
/// eq 48; the weights sum to R - dis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stations {
    /// Number of stations in use (the first `n` entries of the arrays).
    pub n: usize,
    /// Station radii, m from the hub.
    pub radius_m: [f64; MAX_ELEMENTS],
    /// Span weights, m.
    pub weight_m: [f64; MAX_ELEMENTS],
}

/// Gauss-Legendre nodes (ascending) and weights on [-1, 1] for `n` points, n <= MAX_ELEMENTS;
/// computed once by Newton's method on the Legendre recurrence.
pub fn gauss_legendre(n: usize) -> &'static ([f64; MAX_ELEMENTS], [f64; MAX_ELEMENTS]) {
    type Rule = ([f64; MAX_ELEMENTS], [f64; MAX_ELEMENTS]);
    static RULES: OnceLock<Vec<Rule>> = OnceLock::new();
    let rules = RULES.get_or_init(|| {
        (0..=MAX_ELEMENTS)
            .map(|n| {
                let mut x_out = [0.0; MAX_ELEMENTS];
                let mut w_out = [0.0; MAX_ELEMENTS];
                // P_n(x) and P_n'(x) by the three-term recurrence.
                let legendre = |x: f64| {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let k = k as f64;
                        (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                    }
                    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
                };
                for i in 0..n {
                    let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                    for _ in 0..100 {
                        let (pn, dp) = legendre(x);
                        let dx = pn / dp;
                        x -= dx;
                        if dx.abs() < 1e-16 {
                            break;
                        }
                    }
                    let dp = legendre(x).1;
                    x_out[n - 1 - i] = x;
                    w_out[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
                }
                (x_out, w_out)
            })
            .collect()
    });
    &rules[n.min(MAX_ELEMENTS)]
}

/// Main-rotor constants.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotorParams {
    /// Rotor radius R, m.
    pub radius_m: f64,
    /// Number of blades N_b.
    pub blades: usize,
    /// Blade chord c (b in eq 52), m.
    pub chord_m: f64,
    /// Root cut-out dis_{b-a} (eq 48): where the lifting blade starts, m from the hub.
    pub root_cutout_m: f64,
    /// Linear twist from root to tip, rad (negative: washout).
    pub twist_rad: f64,
    /// Blade section polar.
    pub airfoil: Airfoil,
    /// Blade elements per blade N (eq 48): midpoint elements or Gauss points, by `spanwise`.
    pub elements: usize,
    /// Placement and weights of the elements along the span (absent in a file: eq 48's
    /// midpoint elements).
    #[serde(default)]
    pub spanwise: Spanwise,
    /// Nominal rotor speed, rad/s.
    pub omega_nom_rps: f64,
    /// Blade flap inertia about the hinge I_b, kg m^2.
    pub blade_flap_inertia_kgm2: f64,
    /// Equivalent flap spring K_beta, N m/rad (centre-spring equivalent of the hinge offset).
    pub flap_stiffness_nmprad: f64,
    /// Polar inertia of rotor plus drive train, kg m^2.
    pub polar_inertia_kgm2: f64,
    /// Hub position relative to the airframe datum, body axes, m.
    pub hub_body_m: DVec3,
    /// Forward tilt of the shaft, rad.
    pub shaft_tilt_rad: f64,
    /// Induced-inflow model.
    pub inflow: InflowModel,
}

impl RotorParams {
    /// UH-60A-class main rotor (VALIDATION.md; Howlett, NASA CR-166309 GenHel): R 8.178 m,
    /// 4 blades, chord 0.527 m, 27 rad/s, -18 deg twist, a = 5.73/rad,
    /// c_d = 0.0087 + 0.4 alpha^2. Flap inertia 2042 kg m^2 gives Lock number 8.1; the spring
    /// reproduces the flap frequency of the 0.38 m hinge offset (nu_beta^2 = 1 + 3e/2(1-e)).
    pub fn uh60a() -> Self {
        let r = 8.178;
        let e = 0.381 / r;
        let ib = 2042.0;
        let omega = 27.0;
        Self {
            radius_m: r,
            blades: 4,
            chord_m: 0.527,
            root_cutout_m: 0.15 * r,
            twist_rad: (-18.0f64).to_radians(),
            airfoil: Airfoil {
                lift_slope_prad: 5.73,
                cl0: 0.0,
                cd0: 0.0087,
                cd2: 0.4,
                k_induced: 0.0,
                alpha_stall_rad: 15f64.to_radians(),
                stall_blend_rad: 10f64.to_radians(),
            },
            elements: 4,
            spanwise: Spanwise::GaussLegendre,
            omega_nom_rps: omega,
            blade_flap_inertia_kgm2: ib,
            flap_stiffness_nmprad: 1.5 * e / (1.0 - e) * ib * omega * omega,
            polar_inertia_kgm2: 4.0 * ib + 1500.0,
            hub_body_m: DVec3::new(0.0, 0.0, -1.75),
            shaft_tilt_rad: 3f64.to_radians(),
            inflow: InflowModel::MomentumLag,
        }
    }

    /// Check every constant; errors name the field (under `prefix`).
    pub fn validate(&self, prefix: &str) -> Result<(), AircraftError> {
        let f = |n: &str| format!("{prefix}.{n}");
        check_range(&f("radius_m"), self.radius_m, 0.5, 30.0)?;
        if !(2..=MAX_BLADES).contains(&self.blades) {
            return Err(AircraftError::invalid(
                f("blades"),
                self.blades,
                format!("an integer in [2, {MAX_BLADES}]"),
            ));
        }
        if !(2..=MAX_ELEMENTS).contains(&self.elements) {
            return Err(AircraftError::invalid(
                f("elements"),
                self.elements,
                format!("an integer in [2, {MAX_ELEMENTS}]"),
            ));
        }
        check_range(&f("chord_m"), self.chord_m, 0.01, 0.2 * self.radius_m)?;
        check_range(
            &f("root_cutout_m"),
            self.root_cutout_m,
            0.0,
            0.5 * self.radius_m,
        )?;
        check_range(&f("twist_rad"), self.twist_rad, -0.7, 0.3)?;
        check_range(
            &f("airfoil.lift_slope_prad"),
            self.airfoil.lift_slope_prad,
            1.0,
            7.0,
        )?;
        check_range(&f("airfoil.cd0"), self.airfoil.cd0, 0.0, 0.1)?;
        check_range(
            &f("airfoil.alpha_stall_rad"),
            self.airfoil.alpha_stall_rad,
            0.05,
            0.5,
        )?;
        check_range(&f("omega_nom_rps"), self.omega_nom_rps, 5.0, 200.0)?;
        check_positive(
            &f("blade_flap_inertia_kgm2"),
            self.blade_flap_inertia_kgm2,
            1e6,
        )?;
        check_range(
            &f("flap_stiffness_nmprad"),
            self.flap_stiffness_nmprad,
            0.0,
            1e8,
        )?;
        check_positive(&f("polar_inertia_kgm2"), self.polar_inertia_kgm2, 1e7)?;
        check_range(&f("shaft_tilt_rad"), self.shaft_tilt_rad, -0.2, 0.2)
    }

    /// The blade-element stations: eq 48's midpoints r_i = l i + dis - l/2 with weight
    /// l = (R - dis) / N, or N Gauss-Legendre points over [dis, R] (see [`Spanwise`]).
    pub fn stations(&self) -> Stations {
        let n = self.elements.min(MAX_ELEMENTS);
        let mut st = Stations {
            n,
            radius_m: [0.0; MAX_ELEMENTS],
            weight_m: [0.0; MAX_ELEMENTS],
        };
        self.stations_into(&mut st.radius_m[..n], &mut st.weight_m[..n]);
        st
    }

    /// [`RotorParams::stations`] written into `radius_m` and `weight_m`, whose length sets the
    /// number of stations.
    #[inline]
    fn stations_into(&self, radius_m: &mut [f64], weight_m: &mut [f64]) {
        let n = radius_m.len().min(weight_m.len());
        let dis = self.root_cutout_m;
        let span = self.radius_m - dis;
        match self.spanwise {
            Spanwise::Midpoint => {
                let l = span / n as f64;
                for i in 0..n {
                    radius_m[i] = l * (i + 1) as f64 + dis - 0.5 * l;
                    weight_m[i] = l;
                }
            }
            Spanwise::GaussLegendre => {
                let (x, w) = gauss_legendre(n);
                for i in 0..n {
                    radius_m[i] = dis + 0.5 * span * (1.0 + x[i]);
                    weight_m[i] = 0.5 * span * w[i];
                }
            }
        }
    }

    /// The first `n` stations' radii, q' = rho c dr / 2 (eq 52, the station's weight as dr)
    /// and built-in pitch (collective at 0.75 R plus linear twist) at density `rho`.
    #[inline]
    fn station_constants(
        &self,
        collective_rad: f64,
        rho: f64,
        radii: &mut [f64],
        qw: &mut [f64],
        pitch: &mut [f64],
        n: usize,
    ) {
        self.stations_into(&mut radii[..n], &mut qw[..n]);
        let half_rho_c = 0.5 * rho * self.chord_m;
        let twist_per_m = self.twist_rad / self.radius_m;
        for i in 0..n {
            qw[i] *= half_rho_c;
            pitch[i] = collective_rad + (twist_per_m * radii[i] - 0.75 * self.twist_rad);
        }
    }

    /// Disc area, m^2.
    pub fn disc_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.radius_m * self.radius_m
    }

    /// Solidity N_b c / (pi R).
    pub fn solidity(&self) -> f64 {
        self.blades as f64 * self.chord_m / (std::f64::consts::PI * self.radius_m)
    }

    /// Rotation body -> hub frame (the shaft tilt).
    pub fn hub_rotation(&self) -> DQuat {
        // DQuat::from_rotation_y(-tilt) with the half angle's sine and cosine from
        // [`sin_cos`] (within a few ulp of libm's; this runs every step).
        let (s, c) = sin_cos(-0.5 * self.shaft_tilt_rad);
        DQuat::from_xyzw(0.0, s, 0.0, c)
    }
}

/// Evolving rotor state.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RotorState {
    /// Azimuth of blade 0, rad (from the tail, in the rotation sense).
    pub azimuth_rad: f64,
    /// Rotor speed Omega, rad/s.
    pub omega_rps: f64,
    /// Uniform induced velocity down the shaft, m/s.
    pub inflow_mps: f64,
    /// Flap angle per blade, rad (up positive).
    pub flap_rad: [f64; MAX_BLADES],
    /// Flap rate per blade, rad/s.
    pub flap_rate_rps: [f64; MAX_BLADES],
}

impl RotorState {
    /// A rotor at speed `omega`, blades coned by `cone_rad`, inflow `inflow_mps`.
    pub fn spinning(omega_rps: f64, cone_rad: f64, inflow_mps: f64) -> Self {
        Self {
            azimuth_rad: 0.0,
            omega_rps,
            inflow_mps,
            flap_rad: [cone_rad; MAX_BLADES],
            flap_rate_rps: [0.0; MAX_BLADES],
        }
    }

    /// `self + h d`.
    #[inline]
    pub fn add_scaled(&self, d: &RotorState, h: f64) -> RotorState {
        let mut o = *self;
        o.azimuth_rad += d.azimuth_rad * h;
        o.omega_rps += d.omega_rps * h;
        o.inflow_mps += d.inflow_mps * h;
        for b in 0..MAX_BLADES {
            o.flap_rad[b] += d.flap_rad[b] * h;
            o.flap_rate_rps[b] += d.flap_rate_rps[b] * h;
        }
        o
    }

    /// RK4's final combination in one pass (see [`crate::body::Integrable::rk4_combine`]).
    #[inline]
    pub fn rk4_combine(&self, k: [&RotorState; 4], h: f64) -> RotorState {
        use crate::body::rk4_sum;
        let mut o = RotorState {
            azimuth_rad: rk4_sum(
                self.azimuth_rad,
                [
                    k[0].azimuth_rad,
                    k[1].azimuth_rad,
                    k[2].azimuth_rad,
                    k[3].azimuth_rad,
                ],
                h,
            ),
            omega_rps: rk4_sum(
                self.omega_rps,
                [
                    k[0].omega_rps,
                    k[1].omega_rps,
                    k[2].omega_rps,
                    k[3].omega_rps,
                ],
                h,
            ),
            inflow_mps: rk4_sum(
                self.inflow_mps,
                [
                    k[0].inflow_mps,
                    k[1].inflow_mps,
                    k[2].inflow_mps,
                    k[3].inflow_mps,
                ],
                h,
            ),
            ..*self
        };
        for b in 0..MAX_BLADES {
            o.flap_rad[b] = rk4_sum(
                self.flap_rad[b],
                [
                    k[0].flap_rad[b],
                    k[1].flap_rad[b],
                    k[2].flap_rad[b],
                    k[3].flap_rad[b],
                ],
                h,
            );
            o.flap_rate_rps[b] = rk4_sum(
                self.flap_rate_rps[b],
                [
                    k[0].flap_rate_rps[b],
                    k[1].flap_rate_rps[b],
                    k[2].flap_rate_rps[b],
                    k[3].flap_rate_rps[b],
                ],
                h,
            );
        }
        o
    }

    /// True when finite.
    pub fn is_finite(&self) -> bool {
        // 0 x is (+-)0 for a finite x and NaN for an infinite or NaN one, and a sum with a NaN
        // is NaN: one test instead of one per value.
        let mut z = self.azimuth_rad * 0.0 + self.omega_rps * 0.0 + self.inflow_mps * 0.0;
        for b in 0..MAX_BLADES {
            z += self.flap_rad[b] * 0.0 + self.flap_rate_rps[b] * 0.0;
        }
        z == 0.0
    }

    /// Keep the azimuth in [0, 2 pi) (between steps; the derivative does not care).
    pub fn wrap_azimuth(&mut self) {
        let a = self.azimuth_rad;
        // One turn past 2 pi (every step but a few): a - 2 pi is exact there (Sterbenz) and is
        // what rem_euclid returns, without fmod's call.
        self.azimuth_rad = if (0.0..TAU).contains(&a) {
            a
        } else if (TAU..2.0 * TAU).contains(&a) {
            a - TAU
        } else {
            a.rem_euclid(TAU)
        };
    }
}

/// Pilot pitch inputs at the swashplate, rad.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SwashInputs {
    /// Collective pitch at 0.75 R.
    pub collective_rad: f64,
    /// Lateral cyclic, positive rolls right (theta_1c = -lat).
    pub lat_cyclic_rad: f64,
    /// Longitudinal cyclic, positive pitches nose down (theta_1s = -lon).
    pub lon_cyclic_rad: f64,
}

/// Loads and rates of the rotor at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorOutput {
    /// Force on the hub, hub frame, N.
    pub force_hub_n: DVec3,
    /// Moment on the hub from the blades (flap springs and residual lag moments), hub frame,
    /// N m, about the hub centre. Excludes the engine's torque reaction.
    pub moment_hub_nm: DVec3,
    /// Aerodynamic torque on the rotor in the spin sense, N m (negative: it slows the rotor).
    pub aero_torque_nm: f64,
    /// Thrust along the shaft (up), N.
    pub thrust_n: f64,
    /// Flap accelerations, rad/s^2.
    pub flap_acc: [f64; MAX_BLADES],
    /// d(inflow)/dt, m/s^2.
    pub inflow_rate: f64,
    /// Aerodynamic power absorbed, W (= -aero_torque * Omega).
    pub power_w: f64,
}

/// Inputs the rotor kernel needs besides its own state.
#[derive(Clone, Copy, Debug)]
pub struct RotorEnv {
    /// Hub velocity relative to the air (wind removed), hub frame, m/s.
    pub vel_hub_air_mps: DVec3,
    /// Body angular rates in hub axes, rad/s.
    pub omega_hub_rps: DVec3,
    /// Air density, kg/m^3.
    pub rho: f64,
    /// Hub height above the ground, m (for ground effect).
    pub hub_agl_m: f64,
}

/// `v - z * a` (z the unit z axis) as `(v.x, v.y, v.z - a)`: the same values, the products
/// with z's zero components left out.
#[inline(always)]
pub(crate) fn z_minus(v: DVec3, a: f64) -> DVec3 {
    DVec3::new(v.x, v.y, v.z - a)
}

/// (sin, cos) of the spacing 2 pi / N_b between blades.
#[inline]
fn blade_spacing(nb: usize) -> (f64, f64) {
    match nb {
        2 => (0.0, -1.0),
        3 => (0.866_025_403_784_438_6, -0.5),
        4 => (1.0, 0.0),
        5 => (0.951_056_516_295_153_5, 0.309_016_994_374_947_45),
        6 => (0.866_025_403_784_438_6, 0.5),
        _ => (TAU / nb as f64).sin_cos(),
    }
}

/// (sin, cos) of a flap angle: Taylor series below 0.3 rad (error < 5e-8), libm above.
#[inline]
fn small_sin_cos(b: f64) -> (f64, f64) {
    if b.abs() < 0.3 {
        small_sin_cos_series(b)
    } else {
        b.sin_cos()
    }
}

/// The series of [`small_sin_cos`] (for |b| < 0.3).
#[inline(always)]
fn small_sin_cos_series(b: f64) -> (f64, f64) {
    let b2 = b * b;
    let s = b * (1.0 - b2 * (1.0 / 6.0) * (1.0 - b2 * (1.0 / 20.0) * (1.0 - b2 * (1.0 / 42.0))));
    let c = 1.0
        - b2 * 0.5
            * (1.0 - b2 * (1.0 / 12.0) * (1.0 - b2 * (1.0 / 30.0) * (1.0 - b2 * (1.0 / 56.0))));
    (s, c)
}

/// [`small_sin_cos`] of every lane: the series for all (vector code), libm for the rare
/// lane past 0.3 rad.
#[inline(always)]
fn small_sin_cos_lanes<const L: usize>(b: &[f64; L]) -> ([f64; L], [f64; L]) {
    let (mut s, mut c) = ([0.0; L], [0.0; L]);
    for j in 0..L {
        (s[j], c[j]) = small_sin_cos_series(b[j]);
    }
    if b.iter().any(|x| x.abs() >= 0.3) {
        for j in 0..L {
            (s[j], c[j]) = small_sin_cos(b[j]);
        }
    }
    (s, c)
}

/// What [`rotor_loads`] needs that depends only on the rotor, the collective and the air
/// density, all held through an RK4 step: built once per step ([`RotorPrep::new`]) and used
/// by every stage ([`rotor_loads_prepared`]), it gives the same numbers as computing them
/// per call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorPrep {
    /// Collective pitch it was built for, rad.
    pub collective_rad: f64,
    /// Air density it was built for, kg/m^3.
    pub rho: f64,
    /// Station radii, m (the first `elements` entries; for more than [`PREP_STATIONS`]
    /// stations the kernel forms them itself).
    radii: [f64; PREP_STATIONS],
    /// q' = rho c dr / 2 per station (eq 52, the station's weight as dr).
    qw: [f64; PREP_STATIONS],
    /// Built-in pitch per station (collective at 0.75 R plus linear twist), rad.
    pitch: [f64; PREP_STATIONS],
    /// 1 / I_b.
    inv_ib: f64,
    /// Inflow lag: 2 rho A, 0.5 / (rho A) and 1 / m_a.
    two_rho_a: f64,
    half_inv_rho_a: f64,
    inv_m_a: f64,
}

/// Most stations whose constants [`RotorPrep`] holds (the kernels with a compile-time count).
pub const PREP_STATIONS: usize = 8;

impl RotorPrep {
    /// The constants of `p` at collective `collective_rad` and density `rho`.
    #[inline]
    pub fn new(p: &RotorParams, collective_rad: f64, rho: f64) -> Self {
        let mut k = Self {
            collective_rad,
            rho,
            radii: [0.0; PREP_STATIONS],
            qw: [0.0; PREP_STATIONS],
            pitch: [0.0; PREP_STATIONS],
            inv_ib: 1.0 / p.blade_flap_inertia_kgm2,
            two_rho_a: 0.0,
            half_inv_rho_a: 0.0,
            inv_m_a: 0.0,
        };
        if p.elements <= PREP_STATIONS {
            let n = p.elements;
            p.station_constants(
                collective_rad,
                rho,
                &mut k.radii,
                &mut k.qw,
                &mut k.pitch,
                n,
            );
        }
        let r_tip = p.radius_m;
        let rho_a = rho * p.disc_area_m2();
        k.two_rho_a = 2.0 * rho_a;
        k.half_inv_rho_a = 0.5 / rho_a;
        k.inv_m_a = 3.0 / (8.0 * rho * r_tip * r_tip * r_tip);
        k
    }
}

/// Eqs 48-59: blade-element loads, flap accelerations and inflow rate.
///
/// The span integral of eqs 56-59 is taken at [`RotorParams::stations`] (the midpoint
/// elements of eq 48 or Gauss-Legendre points, [`Spanwise`]). Per blade the element velocity
/// is linear in r along the rigid blade, U_T = A_T + r B_T and U_P = A_P + r B_P (eqs 49-51),
/// with the coefficients reduced by the triple products of the orthonormal blade frame
/// (e_s, e_t, e_n): B_T = w . e_n and B_P = dbeta/dt - w . e_t, w the blade frame's angular
/// velocity. Elements with attached flow and |phi| < 26.6 deg are done by a branch-free pass;
/// the rest (reverse flow, stall) by the general [`element_force`].
#[inline(always)]
pub fn rotor_loads(
    p: &RotorParams,
    s: &RotorState,
    sw: &SwashInputs,
    env: &RotorEnv,
) -> RotorOutput {
    rotor_loads_prepared(
        p,
        &RotorPrep::new(p, sw.collective_rad, env.rho),
        s,
        sw,
        env,
    )
}

/// [`rotor_loads`] with the step's constants `k` already built (for `sw.collective_rad` and
/// `env.rho`).
#[inline(always)]
pub fn rotor_loads_prepared(
    p: &RotorParams,
    k: &RotorPrep,
    s: &RotorState,
    sw: &SwashInputs,
    env: &RotorEnv,
) -> RotorOutput {
    debug_assert!(k.collective_rad == sw.collective_rad && k.rho == env.rho);
    // Element counts up to 8 get a kernel with the count known at compile time (loops
    // unrolled, scratch in registers); larger counts share one with a run-time count. Blades
    // are the vector lanes: 4 of them (fewer blades leave lanes idle) or MAX_BLADES; a rotor
    // of exactly 4 blades gets kernels that know it (no per-lane blade-count tests).
    // The production rotor's kernel (4 blades, 4 stations) is inlined into the caller (the RK4
    // stage), the others are called.
    if p.blades == 4 && p.elements == 4 {
        return blade_element_loads::<4, 4, true>(p, k, s, sw, env);
    }
    macro_rules! dispatch {
        ($l:expr, $full:expr) => {
            match p.elements {
                2 => blade_element_loads_call::<2, $l, $full>(p, k, s, sw, env),
                3 => blade_element_loads_call::<3, $l, $full>(p, k, s, sw, env),
                4 => blade_element_loads_call::<4, $l, $full>(p, k, s, sw, env),
                5 => blade_element_loads_call::<5, $l, $full>(p, k, s, sw, env),
                6 => blade_element_loads_call::<6, $l, $full>(p, k, s, sw, env),
                7 => blade_element_loads_call::<7, $l, $full>(p, k, s, sw, env),
                8 => blade_element_loads_call::<8, $l, $full>(p, k, s, sw, env),
                _ => blade_element_loads_call::<MAX_ELEMENTS, $l, $full>(p, k, s, sw, env),
            }
        };
    }
    if p.blades == 4 {
        dispatch!(4, true)
    } else if p.blades < 4 {
        dispatch!(4, false)
    } else {
        dispatch!(MAX_BLADES, false)
    }
}

/// The body of [`rotor_loads`] for `N` stations (N = MAX_ELEMENTS: up to N, `p.elements` of
/// them) and `L` >= `p.blades` lanes, one per blade (`FULL`: exactly `L` blades, every lane
/// used, which the caller has checked): every per-blade quantity is an `[f64; L]`
/// and every loop over blades is a loop over lanes, which the compiler turns into vector code.
/// (Each instance is compiled on its own: inlined together they made one function so large
/// that the optimiser's choices for the hot instance varied with unrelated edits. Only the
/// production rotor's instance is inlined, into the RK4 stage, which saves the call's spills.)
#[inline(never)]
fn blade_element_loads_call<const N: usize, const L: usize, const FULL: bool>(
    p: &RotorParams,
    k: &RotorPrep,
    s: &RotorState,
    sw: &SwashInputs,
    env: &RotorEnv,
) -> RotorOutput {
    blade_element_loads::<N, L, FULL>(p, k, s, sw, env)
}

/// The kernel itself ([`blade_element_loads_call`] calls it; the production rotor's instance
/// is inlined into its caller).
#[inline(always)]
fn blade_element_loads<const N: usize, const L: usize, const FULL: bool>(
    p: &RotorParams,
    k: &RotorPrep,
    s: &RotorState,
    sw: &SwashInputs,
    env: &RotorEnv,
) -> RotorOutput {
    let n = if N == MAX_ELEMENTS {
        p.elements.min(N)
    } else {
        N
    };
    let nb = if FULL {
        debug_assert_eq!(p.blades, L);
        L
    } else {
        p.blades.min(L)
    };
    let omega = s.omega_rps;
    // Air-relative velocity of the hub centre including the induced flow (air moving down the
    // shaft at v_i, so the blade sees -v_i z relative to it).
    let v_i = match p.inflow {
        InflowModel::MomentumLag => s.inflow_mps,
        InflowModel::Off => 0.0,
    };
    // (v - z v_i without the products with z's zeros, which subtract nothing.)
    let a_vec = z_minus(env.vel_hub_air_mps, v_i);
    // Total angular velocity of the blade frame (body rotation + spin), eqs 49-50.
    let w = z_minus(env.omega_hub_rps, omega);
    let wh = env.omega_hub_rps;
    let theta1c = -sw.lat_cyclic_rad;
    let theta1s = -sw.lon_cyclic_rad;
    let inv_ib = k.inv_ib;
    let kb = p.flap_stiffness_nmprad;
    let foil = &p.airfoil;
    let (cl0, a_l, cd0, cd2, k_i, a_s) = (
        foil.cl0,
        foil.lift_slope_prad,
        foil.cd0,
        foil.cd2,
        foil.k_induced,
        foil.alpha_stall_rad,
    );
    // Per-station constants (from the step's `k` up to PREP_STATIONS stations): radius,
    // q' = rho c dr / 2 of eq 52 with the station's weight as dr, and the built-in pitch
    // (collective at 0.75 R plus linear twist).
    let (mut radii, mut qw, mut pitch) = ([0.0; N], [0.0; N], [0.0; N]);
    if N <= PREP_STATIONS {
        for i in 0..n {
            (radii[i], qw[i], pitch[i]) = (k.radii[i], k.qw[i], k.pitch[i]);
        }
    } else {
        p.station_constants(k.collective_rad, k.rho, &mut radii, &mut qw, &mut pitch, n);
    }
    // Blade azimuths by rotating blade 0's (cos, sin) through the fixed blade spacing. Lanes
    // past the last blade keep zero coefficients (their elements come out masked) and are
    // never summed.
    let (mut sp, mut cp) = ([0.0; L], [0.0; L]);
    (sp[0], cp[0]) = sin_cos(s.azimuth_rad);
    if FULL && L == 4 {
        // Four blades a quarter turn apart: the recurrence below with sine 1 and cosine 0,
        // whose products are exact, written out.
        let (s0, c0) = (sp[0], cp[0]);
        for (j, (s, c)) in [(c0, -s0), (-s0, -c0), (-c0, s0)].into_iter().enumerate() {
            (sp[j + 1], cp[j + 1]) = (s, c);
        }
    } else {
        let (sd, cd) = blade_spacing(p.blades);
        for j in 1..nb {
            sp[j] = sp[j - 1] * cd + cp[j - 1] * sd;
            cp[j] = cp[j - 1] * cd - sp[j - 1] * sd;
        }
    }
    // (Lane loops rather than slice copies of run-time length, which become memcpy calls.)
    let mut beta = [0.0; L];
    let mut beta_dot = [0.0; L];
    for j in 0..L.min(MAX_BLADES) {
        beta[j] = if j < nb { s.flap_rad[j] } else { 0.0 };
        beta_dot[j] = if j < nb { s.flap_rate_rps[j] } else { 0.0 };
    }
    let (sb, cb) = small_sin_cos_lanes(&beta);
    // Blade frame per lane: e_r = (-cos psi, sin psi, 0) outward, e_t = (sin psi, cos psi, 0)
    // along the motion, e_s = e_r cos(beta) - z sin(beta) along the flapped blade,
    // e_n = -e_r sin(beta) - z cos(beta) its normal; e_s x e_t = e_n. Element velocity is
    // linear along the rigid blade: U_T = A_T + r B_T, U_P = A_P + r B_P (eqs 49-51) with
    // A = a . e_t | a . e_n, B_T = (w x e_s) . e_t = w . e_n and
    // B_P = (w x e_s) . e_n + dbeta/dt = dbeta/dt - w . e_t.
    let (mut a_t, mut b_t, mut a_p, mut b_p, mut cyc) =
        ([0.0; L], [0.0; L], [0.0; L], [0.0; L], [0.0; L]);
    for j in 0..L {
        let (en_x, en_y, en_z) = (cp[j] * sb[j], -sp[j] * sb[j], -cb[j]);
        a_t[j] = a_vec.x * sp[j] + a_vec.y * cp[j];
        a_p[j] = a_vec.x * en_x + a_vec.y * en_y + a_vec.z * en_z;
        b_t[j] = w.x * en_x + w.y * en_y + w.z * en_z;
        b_p[j] = beta_dot[j] - (w.x * sp[j] + w.y * cp[j]);
        cyc[j] = theta1c * cp[j] + theta1s * sp[j];
    }
    // Branch-free pass over every station of every blade for attached flow with
    // |U_P| < U_T / 2; the sums of eqs 56-59 per blade: normal and tangential force, and
    // their moments about the hub (flap and lag).
    let (drag0, drag1, drag2) = (
        cd0 + k_i * cl0 * cl0,
        2.0 * k_i * cl0 * a_l,
        cd2 + k_i * a_l * a_l,
    );
    // One element with attached flow and |U_P| < U_T / 2, without branches: (1 if it is such
    // an element else 0, F_n, -F_t), the forces zero when it is not. (The tangential force
    // comes negated: the sums below negate their totals instead, which rounds the same.)
    let attached = |ut: f64, up: f64, theta: f64, q_prime: f64| {
        let u = (ut * ut + up * up).sqrt();
        // Half-angle identity tan(phi/2) = U_P / (U + U_T); with |U_P| < U_T / 2 the half
        // angle is below 0.237 and five series terms give phi to 2.3e-8 rad. (The denominator
        // floor only keeps masked-out reverse-flow elements finite.)
        let h = up / (u + ut).max(1e-9);
        let h2 = h * h;
        let h4 = h2 * h2;
        // phi = 2 h (1 - h^2/3 + h^4/5 - h^6/7 + h^8/9), the 2 carried by the coefficients
        // (scaling by a power of two is exact, so this rounds as 2 h times the series).
        let series2 =
            (2.0 + h2 * (-2.0 / 3.0)) + h4 * ((0.4 + h2 * (-2.0 / 7.0)) + h4 * (2.0 / 9.0));
        let phi = h * series2;
        let alpha = theta - phi;
        let cl = cl0 + a_l * alpha;
        // c_d0 + c_d2 alpha^2 + K c_l^2 as a quadratic in alpha.
        let cdr = drag0 + alpha * (drag1 + alpha * drag2);
        let good = (ut > 2.0 * up.abs()) & (alpha.abs() <= a_s);
        let m = if good { 1.0 } else { 0.0 };
        let kq = if good { q_prime * u } else { 0.0 };
        (m, kq * (cl * ut - cdr * up), kq * (cl * up + cdr * ut))
    };
    let (mut f_n, mut f_t, mut m_flap, mut m_lag) = ([0.0; L], [0.0; L], [0.0; L], [0.0; L]);
    let mut n_good = [0.0; L];
    // Two lanes at a time (one SSE2 vector; L is even), so that the pair's coefficients and
    // sums stay in registers through the stations.
    for c in 0..L / 2 {
        let c = 2 * c;
        let pair = |x: &[f64; L]| [x[c], x[c + 1]];
        let (at, bt, ap, bp, cy) = (pair(&a_t), pair(&b_t), pair(&a_p), pair(&b_p), pair(&cyc));
        let (mut sn, mut st, mut sf, mut sl, mut sgood) =
            ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        for i in 0..n {
            let r = radii[i];
            for k in 0..2 {
                let (m, dfn, neg_dft) = attached(
                    at[k] + r * bt[k],
                    ap[k] + r * bp[k],
                    pitch[i] + cy[k],
                    qw[i],
                );
                sn[k] += dfn;
                st[k] += neg_dft;
                sf[k] += r * dfn;
                sl[k] += r * neg_dft;
                sgood[k] += m;
            }
        }
        #[allow(
            clippy::manual_memcpy,
            reason = "slice copies or array destructuring here cost the vector code 10-12 % more instructions"
        )]
        for k in 0..2 {
            f_n[c + k] = sn[k];
            f_t[c + k] = -st[k];
            m_flap[c + k] = sf[k];
            m_lag[c + k] = -sl[k];
            n_good[c + k] = sgood[k];
        }
    }
    // The rest (reverse flow, stall) by the general element kernel; which elements those are
    // is found again by the same arithmetic (`n_good` counts the others).
    for j in 0..nb {
        if n_good[j] == n as f64 {
            continue;
        }
        for i in 0..n {
            let r = radii[i];
            let (ut, up) = (a_t[j] + r * b_t[j], a_p[j] + r * b_p[j]);
            if attached(ut, up, pitch[i] + cyc[j], qw[i]).0 != 0.0 {
                continue;
            }
            let (fi, ti) = element_force(foil, ut, up, pitch[i] + cyc[j], qw[i], 0.0, 0.0);
            f_n[j] += fi;
            f_t[j] += ti;
            m_flap[j] += r * fi;
            m_lag[j] += r * ti;
        }
    }
    // Blade force on the hub (eq 56) and its moments about the hub (eq 57): the flap part is
    // carried by the spring, the shaft part drives the rotor speed, the rest is passed on.
    // Flap equation (CSER): centrifugal stiffening, spring, gyroscopic coupling
    // -2 Omega (omega_h x e_t) . e_n = -2 Omega omega_h . e_s.
    let mut out = RotorOutput::default();
    let (mut fx, mut fy, mut fz, mut mx, mut my, mut q) =
        ([0.0; L], [0.0; L], [0.0; L], [0.0; L], [0.0; L], [0.0; L]);
    let mut acc = [0.0; L];
    for j in 0..L {
        // force e_n f_n + e_t f_t; moment -e_t K beta - e_r m_lag sin(beta).
        fx[j] = cp[j] * sb[j] * f_n[j] + sp[j] * f_t[j];
        fy[j] = -sp[j] * sb[j] * f_n[j] + cp[j] * f_t[j];
        fz[j] = -cb[j] * f_n[j];
        let spring = kb * beta[j];
        let lag = m_lag[j] * sb[j];
        mx[j] = -sp[j] * spring + cp[j] * lag;
        my[j] = -cp[j] * spring - sp[j] * lag;
        q[j] = m_lag[j] * cb[j];
        let es_dot_wh = -cp[j] * cb[j] * wh.x + sp[j] * cb[j] * wh.y - sb[j] * wh.z;
        acc[j] =
            (m_flap[j] - spring) * inv_ib - omega * omega * sb[j] * cb[j] - 2.0 * omega * es_dot_wh;
    }
    if FULL && L == 4 {
        // Four blades a quarter turn apart, (sin, cos) of their azimuths (s, c), (c, -s),
        // (-s, -c), (-c, s): the in-plane sums over the blades need only the differences of
        // opposite blades, sum_j cos_j a_j = c (a0 - a2) - s (a1 - a3) and
        // sum_j sin_j a_j = s (a0 - a2) + c (a1 - a3) (the multiblade transform).
        let (s0, c0) = (sp[0], cp[0]);
        let cos_sum = |a: [f64; 4]| c0 * (a[0] - a[2]) - s0 * (a[1] - a[3]);
        let sin_sum = |a: [f64; 4]| s0 * (a[0] - a[2]) + c0 * (a[1] - a[3]);
        let lanes = |f: &dyn Fn(usize) -> f64| [f(0), f(1), f(2), f(3)];
        let radial = lanes(&|j| sb[j] * f_n[j]);
        let tangential = lanes(&|j| f_t[j]);
        let spring = lanes(&|j| kb * beta[j]);
        let lag = lanes(&|j| m_lag[j] * sb[j]);
        out.force_hub_n = DVec3::new(
            cos_sum(radial) + sin_sum(tangential),
            cos_sum(tangential) - sin_sum(radial),
            (fz[0] + fz[1]) + (fz[2] + fz[3]),
        );
        out.moment_hub_nm = DVec3::new(
            cos_sum(lag) - sin_sum(spring),
            -(cos_sum(spring) + sin_sum(lag)),
            0.0,
        );
        out.aero_torque_nm = (q[0] + q[1]) + (q[2] + q[3]);
    } else {
        for j in 0..nb {
            out.force_hub_n += DVec3::new(fx[j], fy[j], fz[j]);
            out.moment_hub_nm += DVec3::new(mx[j], my[j], 0.0);
            out.aero_torque_nm += q[j];
        }
    }
    for (j, (o, a)) in out.flap_acc.iter_mut().zip(acc).enumerate() {
        *o = if j < nb { a } else { 0.0 };
    }
    out.thrust_n = -out.force_hub_n.z;
    out.power_w = -out.aero_torque_nm * omega;
    out.inflow_rate = inflow_rate(p, k, s, env, out.thrust_n);
    out
}

/// Uniform momentum inflow with the apparent-mass lag (DESIGN.md 4.3): d(v_i)/dt for thrust
/// `thrust_n`, with Glauert's mass-flow velocity and Cheeseman-Bennett ground effect.
#[inline]
fn inflow_rate(
    p: &RotorParams,
    k: &RotorPrep,
    s: &RotorState,
    env: &RotorEnv,
    thrust_n: f64,
) -> f64 {
    match p.inflow {
        InflowModel::Off => 0.0,
        InflowModel::MomentumLag => {
            let r_tip = p.radius_m;
            let v = env.vel_hub_air_mps;
            let vh2 = v.x * v.x + v.y * v.y;
            let vc = -v.z;
            let vi = s.inflow_mps;
            // Glauert mass-flow velocity; floored at 0.3 x the hover induced velocity near the
            // vortex-ring state, which uniform momentum theory cannot represent (one square
            // root: sqrt(max(a, 0.09 b)) = max(sqrt(a), 0.3 sqrt(b))).
            let vt2 = vh2 + (vc + vi) * (vc + vi);
            let vt = vt2.max(0.09 * thrust_n.abs() * k.half_inv_rho_a).sqrt();
            // Ground effect 1 - fade / (16 (z/R)^2), z/R >= 0.5, in one division.
            let z = env.hub_agl_m.max(0.5 * r_tip);
            let ge = 1.0 - vi * vi * (r_tip * r_tip) / ((vi * vi + vh2 + 1e-9) * (16.0 * z * z));
            (thrust_n * ge - k.two_rho_a * vt * vi) * k.inv_m_a
        }
    }
}

/// Time derivative of the rotor state given the kernel output and the net shaft torque
/// (engine minus tail rotor), N m.
#[inline]
pub fn rotor_derivative(
    p: &RotorParams,
    s: &RotorState,
    o: &RotorOutput,
    shaft_torque_nm: f64,
) -> RotorState {
    let mut d = RotorState {
        azimuth_rad: s.omega_rps,
        omega_rps: (shaft_torque_nm + o.aero_torque_nm) / p.polar_inertia_kgm2,
        inflow_mps: o.inflow_rate,
        flap_rad: [0.0; MAX_BLADES],
        flap_rate_rps: [0.0; MAX_BLADES],
    };
    for b in 0..p.blades {
        d.flap_rad[b] = s.flap_rate_rps[b];
        d.flap_rate_rps[b] = o.flap_acc[b];
    }
    d
}

impl crate::body::Integrable for RotorState {
    fn add_scaled(&self, d: &Self, h: f64) -> Self {
        RotorState::add_scaled(self, d, h)
    }

    fn rk4_combine(&self, k: [&Self; 4], h: f64) -> Self {
        RotorState::rk4_combine(self, k, h)
    }
}

/// Revolution-averaged performance of an isolated rotor on a fixed hub.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HoverPoint {
    /// Thrust along the shaft, N.
    pub thrust_n: f64,
    /// Shaft power, W.
    pub power_w: f64,
    /// Induced velocity, m/s (0 with the inflow off).
    pub inflow_mps: f64,
    /// In-plane hub force magnitude, N (zero in an ideal hover).
    pub inplane_n: f64,
}

/// Spin an isolated rotor at its nominal speed on a fixed hub in still air (hover out of
/// ground effect at density `rho`) until flapping and inflow settle; average over the last
/// revolution. Used by the hover-trim validation and the tests.
pub fn hover_performance(p: &RotorParams, sw: &SwashInputs, rho: f64) -> HoverPoint {
    let env = RotorEnv {
        vel_hub_air_mps: DVec3::ZERO,
        omega_hub_rps: DVec3::ZERO,
        rho,
        hub_agl_m: 1e5,
    };
    let mut s = RotorState::spinning(
        p.omega_nom_rps,
        0.05,
        if p.inflow == InflowModel::Off {
            0.0
        } else {
            8.0
        },
    );
    let steps_rev = 36usize;
    let dt = TAU / p.omega_nom_rps / steps_rev as f64;
    let f = |x: &RotorState| {
        let o = rotor_loads(p, x, sw, &env);
        let mut d = rotor_derivative(p, x, &o, 0.0);
        d.omega_rps = 0.0;
        d
    };
    let revs = 30;
    let mut acc = HoverPoint::default();
    let mut f_in = DVec3::ZERO;
    for k in 0..revs * steps_rev {
        s = crate::body::rk4(&s, dt, f);
        if k >= (revs - 1) * steps_rev {
            let o = rotor_loads(p, &s, sw, &env);
            let w = 1.0 / steps_rev as f64;
            acc.thrust_n += o.thrust_n * w;
            acc.power_w += o.power_w * w;
            acc.inflow_mps += if p.inflow == InflowModel::Off {
                0.0
            } else {
                s.inflow_mps * w
            };
            f_in += o.force_hub_n * w;
        }
    }
    acc.inplane_n = f_in.truncate().length();
    acc
}

#[cfg(test)]
mod tests;
