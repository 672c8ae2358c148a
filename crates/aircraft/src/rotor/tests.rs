//! Tests of the blade-element rotor: trim, inflow, flapping, loads and their prepared forms.

use super::*;

/// The kernel as it stood before the speed-up of issue 4 (midpoint elements of eq 48 only,
/// whatever `spanwise` says): the reference the rewritten kernel must reproduce.
fn reference_rotor_loads(
    p: &RotorParams,
    s: &RotorState,
    sw: &SwashInputs,
    env: &RotorEnv,
) -> RotorOutput {
    let nb = p.blades;
    let n = p.elements;
    let r_tip = p.radius_m;
    let dis = p.root_cutout_m;
    let l = (r_tip - dis) / n as f64;
    let omega = s.omega_rps;
    let q_prime = 0.5 * env.rho * p.chord_m * l;
    let z = DVec3::Z;
    // Air-relative velocity of the hub centre including the induced flow (air moving down the
    // shaft at v_i, so the blade sees -v_i z relative to it).
    let v_i = match p.inflow {
        InflowModel::MomentumLag => s.inflow_mps,
        InflowModel::Off => 0.0,
    };
    let a_vec = env.vel_hub_air_mps - z * v_i;
    // Total angular velocity of the blade frame (body rotation + spin), eqs 49-50.
    let w_tot = env.omega_hub_rps - z * omega;
    let theta1c = -sw.lat_cyclic_rad;
    let theta1s = -sw.lon_cyclic_rad;
    let ib = p.blade_flap_inertia_kgm2;
    let kb = p.flap_stiffness_nmprad;
    let mut out = RotorOutput::default();
    // Element radii (eq 48) and built-in pitch (collective at 0.75 R plus linear twist).
    let mut radii = [0.0; MAX_ELEMENTS];
    let mut twist = [0.0; MAX_ELEMENTS];
    for i in 0..n {
        let r = l * (i + 1) as f64 + dis - 0.5 * l;
        radii[i] = r;
        twist[i] = sw.collective_rad + p.twist_rad * (r / r_tip - 0.75);
    }
    // Per-element scratch, reused by every blade (each pass overwrites elements 0..n).
    let mut dfn = [0.0; MAX_ELEMENTS];
    let mut dft = [0.0; MAX_ELEMENTS];
    let mut ok = [0.0; MAX_ELEMENTS];
    // Blade azimuths by rotating blade 0's (cos, sin) through the fixed blade spacing.
    let (sp0, cp0) = s.azimuth_rad.sin_cos();
    let (sd, cd) = blade_spacing(nb);
    let (mut sp, mut cp) = (sp0, cp0);
    for b in 0..nb {
        if b > 0 {
            (sp, cp) = (sp * cd + cp * sd, cp * cd - sp * sd);
        }
        let e_r = DVec3::new(-cp, sp, 0.0);
        let e_t = DVec3::new(sp, cp, 0.0);
        let beta = s.flap_rad[b];
        let beta_dot = s.flap_rate_rps[b];
        let (sb, cb) = small_sin_cos(beta);
        let e_s = e_r * cb - z * sb;
        let e_n = -e_r * sb - z * cb;
        // U_T(r) = A_T + r B_T, U_P(r) = A_P + r B_P (velocity is linear along a rigid blade).
        let c = w_tot.cross(e_s);
        let (a_t, b_t) = (a_vec.dot(e_t), c.dot(e_t));
        let (a_p, b_p) = (a_vec.dot(e_n), c.dot(e_n) + beta_dot);
        let cyc = theta1c * cp + theta1s * sp;
        // Fast pass over all elements with attached flow and |phi| < 26 deg, written without
        // branches; elements outside that range are redone by the general kernel after.
        let foil = &p.airfoil;
        let (cl0, a_l, cd0, cd2, k_i, a_s) = (
            foil.cl0,
            foil.lift_slope_prad,
            foil.cd0,
            foil.cd2,
            foil.k_induced,
            foil.alpha_stall_rad,
        );
        for ((((r, tw), fo), to), gd) in radii[..n]
            .iter()
            .zip(&twist[..n])
            .zip(&mut dfn[..n])
            .zip(&mut dft[..n])
            .zip(&mut ok[..n])
        {
            let ut = a_t + r * b_t;
            let up = a_p + r * b_p;
            let u = (ut * ut + up * up).sqrt();
            // Half-angle identity tan(phi/2) = U_P / (U + U_T); with |U_P| < U_T / 2 the
            // half angle is below 0.237 and five series terms give phi to 2.3e-8 rad. (The
            // denominator floor only keeps masked-out reverse-flow elements finite.)
            let h = up / (u + ut).max(1e-9);
            let h2 = h * h;
            let phi = 2.0
                * h
                * (1.0 + h2 * (-1.0 / 3.0 + h2 * (0.2 + h2 * (-1.0 / 7.0 + h2 * (1.0 / 9.0)))));
            let alpha = tw + cyc - phi;
            let cl = cl0 + a_l * alpha;
            let cd = cd0 + cd2 * alpha * alpha + k_i * cl * cl;
            let k = q_prime * u;
            let good = (ut > 2.0 * up.abs()) & (alpha.abs() <= a_s);
            let m = f64::from(u8::from(good));
            *gd = m;
            *fo = m * (k * (cl * ut - cd * up));
            *to = -m * (k * (cl * up + cd * ut));
        }
        let (mut f_n, mut f_t, mut m_flap, mut m_lag) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let r = radii[i];
            let (fi, ti) = if ok[i] != 0.0 {
                (dfn[i], dft[i])
            } else {
                element_force(
                    foil,
                    a_t + r * b_t,
                    a_p + r * b_p,
                    twist[i] + cyc,
                    q_prime,
                    0.0,
                    0.0,
                )
            };
            f_n += fi;
            f_t += ti;
            m_flap += r * fi;
            m_lag += r * ti;
        }
        // Blade force on the hub (eq 56) and its moments about the hub (eq 57): the flap part
        // is carried by the spring, the shaft part drives the rotor speed, the rest is passed on.
        let f_b = e_n * f_n + e_t * f_t;
        out.force_hub_n += f_b;
        out.moment_hub_nm += -e_t * (kb * beta) - e_r * (m_lag * sb);
        out.aero_torque_nm += m_lag * cb;
        // Flap equation (CSER): centrifugal stiffening, spring, gyroscopic coupling.
        let gyro = -2.0 * omega * env.omega_hub_rps.cross(e_t).dot(e_n);
        out.flap_acc[b] = (m_flap - kb * beta) / ib - omega * omega * sb * cb + gyro;
    }
    out.thrust_n = -out.force_hub_n.z;
    out.power_w = -out.aero_torque_nm * omega;
    out.inflow_rate = match p.inflow {
        InflowModel::Off => 0.0,
        InflowModel::MomentumLag => {
            let area = p.disc_area_m2();
            let v = env.vel_hub_air_mps;
            let vh2 = v.x * v.x + v.y * v.y;
            let vc = -v.z;
            let vi = s.inflow_mps;
            // Glauert mass-flow velocity; floored near the vortex-ring state, which uniform
            // momentum theory cannot represent.
            let vhover = (out.thrust_n.abs() / (2.0 * env.rho * area)).sqrt();
            let vt = (vh2 + (vc + vi).powi(2)).sqrt().max(0.3 * vhover);
            let zr = (env.hub_agl_m / r_tip).max(0.5);
            let fade = vi * vi / (vi * vi + vh2 + 1e-9);
            let ge = 1.0 - fade / (16.0 * zr * zr);
            let m_a = 8.0 / 3.0 * env.rho * r_tip.powi(3);
            (out.thrust_n * ge - 2.0 * env.rho * area * vt * vi) / m_a
        }
    };
    out
}

/// Revolution-averaged force and moment on a fixed hub in hover after settling.
fn settled_loads(p: &RotorParams, sw: &SwashInputs) -> RotorOutput {
    let env = RotorEnv {
        vel_hub_air_mps: DVec3::ZERO,
        omega_hub_rps: DVec3::ZERO,
        rho: 1.225,
        hub_agl_m: 1e4,
    };
    let mut s = RotorState::spinning(p.omega_nom_rps, 0.05, 8.0);
    let steps_rev = 36;
    let dt = TAU / p.omega_nom_rps / steps_rev as f64;
    let f = |x: &RotorState| {
        let o = rotor_loads(p, x, sw, &env);
        let mut d = rotor_derivative(p, x, &o, 0.0);
        d.omega_rps = 0.0;
        d
    };
    let mut acc = RotorOutput::default();
    for k in 0..30 * steps_rev {
        s = crate::body::rk4(&s, dt, f);
        if k >= 29 * steps_rev {
            let o = rotor_loads(p, &s, sw, &env);
            acc.force_hub_n += o.force_hub_n / steps_rev as f64;
            acc.moment_hub_nm += o.moment_hub_nm / steps_rev as f64;
            acc.thrust_n += o.thrust_n / steps_rev as f64;
        }
    }
    acc
}

#[test]
fn rotor_state_finiteness_sees_every_value() {
    let s = RotorState::spinning(27.0, 0.05, 8.0);
    assert!(s.is_finite());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for k in 0..3 + 2 * MAX_BLADES {
            let mut t = s;
            match k {
                0 => t.azimuth_rad = bad,
                1 => t.omega_rps = bad,
                2 => t.inflow_mps = bad,
                k if k < 3 + MAX_BLADES => t.flap_rad[k - 3] = bad,
                k => t.flap_rate_rps[k - 3 - MAX_BLADES] = bad,
            }
            assert!(!t.is_finite(), "{k} {bad}");
        }
    }
}

#[test]
fn blade_spacing_and_small_angle_trig_are_exact_enough() {
    for nb in 2..=6 {
        let (s, c) = blade_spacing(nb);
        let (s0, c0) = (TAU / nb as f64).sin_cos();
        assert!((s - s0).abs() < 1e-15 && (c - c0).abs() < 1e-15);
    }
    for i in -60..=60 {
        let b = i as f64 * 0.005;
        let (s, c) = small_sin_cos(b);
        assert!((s - b.sin()).abs() < 5e-8 && (c - b.cos()).abs() < 5e-8);
    }
}

#[test]
fn hover_inflow_settles_to_momentum_theory() {
    let p = RotorParams::uh60a();
    let sw = SwashInputs {
        collective_rad: 9f64.to_radians(),
        ..Default::default()
    };
    let o = hover_performance(&p, &sw, 1.225);
    let vi_mom = (o.thrust_n / (2.0 * 1.225 * p.disc_area_m2())).sqrt();
    assert!(
        (o.inflow_mps - vi_mom).abs() / vi_mom < 0.01,
        "{} vs {}",
        o.inflow_mps,
        vi_mom
    );
    // Symmetric hover: no in-plane force to speak of.
    assert!(o.inplane_n < 0.01 * o.thrust_n);
}

#[test]
fn forward_cyclic_tilts_thrust_forward_and_pitches_nose_down() {
    let p = RotorParams::uh60a();
    let base = SwashInputs {
        collective_rad: 9f64.to_radians(),
        ..Default::default()
    };
    let fwd = SwashInputs {
        lon_cyclic_rad: 2f64.to_radians(),
        ..base
    };
    let right = SwashInputs {
        lat_cyclic_rad: 2f64.to_radians(),
        ..base
    };
    let o0 = settled_loads(&p, &base);
    let of = settled_loads(&p, &fwd);
    let or = settled_loads(&p, &right);
    assert!(
        of.force_hub_n.x - o0.force_hub_n.x > 0.01 * o0.thrust_n,
        "{:?}",
        of.force_hub_n
    );
    assert!(of.moment_hub_nm.y < -1000.0, "{:?}", of.moment_hub_nm);
    assert!(
        or.force_hub_n.y - o0.force_hub_n.y > 0.01 * o0.thrust_n,
        "{:?}",
        or.force_hub_n
    );
    assert!(or.moment_hub_nm.x > 1000.0, "{:?}", or.moment_hub_nm);
}

#[test]
fn inflow_off_gives_far_more_thrust_at_the_same_collective() {
    let mut p = RotorParams::uh60a();
    let sw = SwashInputs {
        collective_rad: 9f64.to_radians(),
        ..Default::default()
    };
    let on = hover_performance(&p, &sw, 1.225);
    p.inflow = InflowModel::Off;
    let off = hover_performance(&p, &sw, 1.225);
    assert!(
        off.thrust_n > 1.8 * on.thrust_n,
        "{} vs {}",
        off.thrust_n,
        on.thrust_n
    );
}

/// A rotor of `elements` stations placed by `spanwise`, otherwise the UH-60A's.
fn rotor_with(spanwise: Spanwise, elements: usize) -> RotorParams {
    RotorParams {
        spanwise,
        elements,
        ..RotorParams::uh60a()
    }
}

/// Flight conditions for the quadrature checks: (name, hub air velocity (hub axes), body
/// rates (hub axes), swashplate).
fn conditions() -> Vec<(&'static str, DVec3, DVec3, SwashInputs)> {
    let sw = |c: f64, lat: f64, lon: f64| SwashInputs {
        collective_rad: c.to_radians(),
        lat_cyclic_rad: lat.to_radians(),
        lon_cyclic_rad: lon.to_radians(),
    };
    // The 10-t helicopter trimmed in level flight (hub velocity and swashplate).
    let trimmed = |v: f64, climb: f64| {
        let p = crate::model::Params::helicopter();
        let t = crate::trim::TrimTarget {
            pos_enu_m: DVec3::new(0.0, 0.0, 300.0),
            heading_rad: 0.0,
            airspeed_mps: v,
            climb_mps: climb,
            side_mps: 0.0,
            water_kg: 3400.0,
        };
        let s = crate::trim::trim_helicopter(&p, &t, &crate::wind::Wind::Calm).expect("trim");
        let crate::model::Controls::Helicopter(c) = s.controls else {
            unreachable!()
        };
        let rot = RotorParams::uh60a().hub_rotation().inverse();
        (rot * s.dy.body.vel_body_mps, c.swash())
    };
    let mut out = Vec::new();
    for (name, v, climb) in [
        ("trim hover", 0.0, 0.0),
        ("trim 30 m/s", 30.0, 0.0),
        ("trim 50 m/s", 50.0, 0.0),
        ("trim 60 m/s", 60.0, 0.0),
        ("trim 40 m/s, climb 5 m/s", 40.0, 5.0),
    ] {
        let (vel, sw) = trimmed(v, climb);
        out.push((name, vel, DVec3::ZERO, sw));
    }
    out.extend([
        ("hover", DVec3::ZERO, DVec3::ZERO, sw(9.0, 0.0, 0.0)),
        (
            "hover, high collective",
            DVec3::ZERO,
            DVec3::ZERO,
            sw(13.0, 0.0, 0.0),
        ),
        ("hover, cyclic", DVec3::ZERO, DVec3::ZERO, sw(9.0, 2.0, 3.0)),
        (
            "climb 5 m/s",
            DVec3::new(0.0, 0.0, -5.0),
            DVec3::ZERO,
            sw(11.0, 0.0, 0.0),
        ),
        (
            "roll and pitch rates",
            DVec3::ZERO,
            DVec3::new(0.3, -0.2, 0.1),
            sw(9.0, 1.0, -1.0),
        ),
        (
            "30 m/s",
            DVec3::new(30.0, 0.0, 1.5),
            DVec3::ZERO,
            sw(9.0, -1.0, 2.0),
        ),
        (
            "60 m/s, sideslip",
            DVec3::new(60.0, 8.0, 3.0),
            DVec3::ZERO,
            sw(10.0, -2.0, 4.0),
        ),
        (
            "80 m/s, high thrust",
            DVec3::new(80.0, 0.0, 4.0),
            DVec3::ZERO,
            sw(14.0, -2.0, 7.0),
        ),
    ]);
    out
}

/// Periodic state of an isolated rotor on a fixed hub after settling, and its
/// revolution-averaged loads (36 samples).
fn settle(
    p: &RotorParams,
    vel: DVec3,
    rates: DVec3,
    sw: &SwashInputs,
) -> (Vec<RotorState>, RotorOutput) {
    let env = RotorEnv {
        vel_hub_air_mps: vel,
        omega_hub_rps: rates,
        rho: 1.225,
        hub_agl_m: 1e4,
    };
    let mut s = RotorState::spinning(p.omega_nom_rps, 0.05, 8.0);
    let steps_rev = 36;
    let dt = TAU / p.omega_nom_rps / steps_rev as f64;
    let f = |x: &RotorState| {
        let o = rotor_loads(p, x, sw, &env);
        let mut d = rotor_derivative(p, x, &o, 0.0);
        d.omega_rps = 0.0;
        d
    };
    let mut acc = RotorOutput::default();
    let mut states = Vec::new();
    for k in 0..30 * steps_rev {
        s = crate::body::rk4(&s, dt, f);
        if k >= 29 * steps_rev {
            let o = rotor_loads(p, &s, sw, &env);
            let w = 1.0 / steps_rev as f64;
            acc.force_hub_n += o.force_hub_n * w;
            acc.moment_hub_nm += o.moment_hub_nm * w;
            acc.thrust_n += o.thrust_n * w;
            acc.aero_torque_nm += o.aero_torque_nm * w;
            states.push(s);
        }
    }
    (states, acc)
}

/// Relative differences of (thrust, torque, in-plane force, hub moment, flap acceleration)
/// of `p` against `reference`, largest over `conditions`: of the revolution averages with
/// each rotor settling on its own, and instantaneous at the reference's settled states.
/// In-plane force is scaled by the thrust, hub moments by thrust x R / 10 or their own
/// size, flap accelerations by Omega^2 x 0.1 rad or their own size.
fn quadrature_errors(
    p: &RotorParams,
    reference: &RotorParams,
    conditions: &[(&str, DVec3, DVec3, SwashInputs)],
) -> ([f64; 5], [f64; 5]) {
    let cmp = |a: &RotorOutput, b: &RotorOutput, tr: f64| {
        let w2 = reference.omega_nom_rps.powi(2);
        [
            (a.thrust_n - b.thrust_n).abs() / b.thrust_n.abs(),
            (a.aero_torque_nm - b.aero_torque_nm).abs() / b.aero_torque_nm.abs(),
            (a.force_hub_n - b.force_hub_n).truncate().length()
                / b.force_hub_n.z.abs().max(b.force_hub_n.truncate().length()),
            (a.moment_hub_nm - b.moment_hub_nm).length() / (0.1 * tr).max(b.moment_hub_nm.length()),
            (0..reference.blades)
                .map(|k| {
                    (a.flap_acc[k] - b.flap_acc[k]).abs() / (0.1 * w2).max(b.flap_acc[k].abs())
                })
                .fold(0.0, f64::max),
        ]
    };
    let max = |w: &mut [f64; 5], e: [f64; 5]| {
        for (w, x) in w.iter_mut().zip(e) {
            *w = w.max(x);
        }
    };
    let (mut w_avg, mut w_inst) = ([0.0f64; 5], [0.0f64; 5]);
    for &(name, vel, rates, sw) in conditions {
        let (states, avg_ref) = settle(reference, vel, rates, &sw);
        let (_, avg) = settle(p, vel, rates, &sw);
        let env = RotorEnv {
            vel_hub_air_mps: vel,
            omega_hub_rps: rates,
            rho: 1.225,
            hub_agl_m: 1e4,
        };
        let tr = avg_ref.thrust_n.abs() * reference.radius_m;
        // (The averages carry no flap accelerations: the last entry is 0.)
        let e_avg = cmp(&avg, &avg_ref, tr);
        let mut e_inst = [0.0f64; 5];
        for s in &states {
            let e = cmp(
                &rotor_loads(p, s, &sw, &env),
                &rotor_loads(reference, s, &sw, &env),
                tr,
            );
            max(&mut e_inst, e);
        }
        eprintln!(
            "{:>2} {:?} {name:24} average {:?} instantaneous {:?}",
            p.elements,
            p.spanwise,
            e_avg.map(|x| (x * 1e4).round() / 1e4),
            e_inst.map(|x| (x * 1e4).round() / 1e4)
        );
        max(&mut w_avg, e_avg);
        max(&mut w_inst, e_inst);
    }
    (w_avg, w_inst)
}

#[test]
fn four_gauss_points_match_the_32_element_midpoint_sum() {
    // Trimmed flight from hover to 60 m/s, climb, cyclic and body rates: within 0.5 %
    // (revolution averages and every instant of the settled revolution).
    let reference = rotor_with(Spanwise::Midpoint, 32);
    let gauss = RotorParams::uh60a();
    assert_eq!(
        (gauss.spanwise, gauss.elements),
        (Spanwise::GaussLegendre, 4)
    );
    let all = conditions();
    let (smooth, stall) = all.split_at(all.len() - 2);
    let (avg, inst) = quadrature_errors(&gauss, &reference, smooth);
    assert!(
        avg.iter().chain(&inst).all(|&e| e < 0.005),
        "{avg:?} {inst:?}"
    );
    // The old production rule (8 midpoint elements) is worse there: its thrust is 0.3-0.4 %
    // off in trimmed flight.
    let (_, old) = quadrature_errors(&rotor_with(Spanwise::Midpoint, 8), &reference, smooth);
    assert!(old[0] > 2.0 * inst[0], "{old:?} vs {inst:?}");
    // Off-trim corners with retreating-blade stall and reverse flow (kinks in the span
    // loading, where no rule of few points converges fast): revolution averages of thrust,
    // in-plane force and moments within 0.5 %, torque within 1.5 % (8 midpoints: 0.8 %).
    let (avg, _) = quadrature_errors(&gauss, &reference, stall);
    assert!(
        avg[0] < 0.005 && avg[1] < 0.015 && avg[2] < 0.005 && avg[3] < 0.005,
        "{avg:?}"
    );
}

#[test]
fn gauss_legendre_rules_are_exact_to_degree_2n_minus_1() {
    let (x, w) = gauss_legendre(4);
    assert!((x[2] - 0.339_981_043_584_856_3).abs() < 1e-15);
    assert!((x[3] - 0.861_136_311_594_052_6).abs() < 1e-15);
    assert!((w[3] - 0.347_854_845_137_453_9).abs() < 1e-15);
    for n in 1..=MAX_ELEMENTS {
        let (x, w) = gauss_legendre(n);
        assert!(x[..n].windows(2).all(|p| p[0] < p[1]), "n = {n}");
        for k in 0..2 * n {
            let got: f64 = (0..n).map(|i| w[i] * x[i].powi(k as i32)).sum();
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            assert!(
                (got - exact).abs() < 1e-13,
                "n = {n}, x^{k}: {got} vs {exact}"
            );
        }
    }
    // Stations cover [dis, R] with weights summing to the span.
    for sp in [Spanwise::Midpoint, Spanwise::GaussLegendre] {
        let p = rotor_with(sp, 5);
        let st = p.stations();
        let span = p.radius_m - p.root_cutout_m;
        assert!((st.weight_m[..5].iter().sum::<f64>() - span).abs() < 1e-12);
        assert!(st.radius_m[..5]
            .iter()
            .all(|&r| r > p.root_cutout_m && r < p.radius_m));
    }
}

#[test]
fn rewritten_kernel_reproduces_the_old_one_with_midpoint_elements() {
    for n in [3, 4, 8, 32] {
        let p = rotor_with(Spanwise::Midpoint, n);
        for (name, vel, rates, sw) in conditions() {
            let env = RotorEnv {
                vel_hub_air_mps: vel,
                omega_hub_rps: rates,
                rho: 1.1,
                hub_agl_m: 12.0,
            };
            for k in 0..40 {
                let mut s = RotorState::spinning(26.0 + 0.05 * k as f64, 0.04, 9.0);
                s.azimuth_rad = 0.37 * k as f64 - 2.0;
                for b in 0..MAX_BLADES {
                    s.flap_rad[b] = 0.06 * ((k + 3 * b) as f64 * 0.9).sin();
                    s.flap_rate_rps[b] = 0.8 * ((k + 5 * b) as f64 * 0.7).cos();
                }
                let a = rotor_loads(&p, &s, &sw, &env);
                let b = reference_rotor_loads(&p, &s, &sw, &env);
                let scale = b.thrust_n.abs().max(1e3);
                let close = |x: f64, y: f64, sc: f64| (x - y).abs() <= 1e-9 * sc;
                assert!(
                    (a.force_hub_n - b.force_hub_n).length() <= 1e-9 * scale
                        && (a.moment_hub_nm - b.moment_hub_nm).length() <= 1e-9 * scale * 10.0
                        && close(a.aero_torque_nm, b.aero_torque_nm, scale * 10.0)
                        && close(a.inflow_rate, b.inflow_rate, 1.0)
                        && (0..p.blades).all(|i| close(a.flap_acc[i], b.flap_acc[i], 1e3)),
                    "{name}, n = {n}, k = {k}: {a:?} vs {b:?}"
                );
            }
        }
    }
}
