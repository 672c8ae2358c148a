//! Whole-model behaviour of the air model on small grids.

use airattack_air::{
    sample, step, Advection, AirConfig, AirError, Formulation, Inputs, Params, Scratch, Species,
    State, NS,
};
use airattack_core::terrain::TerrainShape;
use airattack_core::{Dims2, Terrain};

fn hill(nx: usize, ny: usize, cell: f64, height: f64) -> Terrain {
    let (w, h) = (nx as f64 * cell, ny as f64 * cell);
    Terrain::synthetic(
        Dims2::new(nx, ny),
        cell,
        &TerrainShape::Hill {
            base_m: 0.0,
            height_m: height,
            sigma_m: 0.2 * w,
            x_m: 0.5 * w,
            y_m: 0.5 * h,
        },
    )
}

fn burn(inp: &mut Inputs, cells: &[(usize, usize)], t_k: f32, fuel: f32) {
    for &(i, j) in cells {
        let g = inp.dims.idx(i, j);
        inp.burning[g] = 1;
        inp.fire_temperature_k[g] = t_k;
        inp.fuel_consumed_kg_m2[g] = fuel;
    }
}

fn fire_run(threads: usize, advection: Advection) -> State {
    let cfg = AirConfig {
        nx: 20,
        ny: 16,
        nz: 10,
        cell_m: 20.0,
        inflow_speed_mps: 5.0,
        advection,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, Some(&hill(20, 16, 20.0, 60.0))).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut s = State::ambient(&p);
        let mut w = Scratch::new(&p);
        let mut inp = Inputs::calm(p.dims.horizontal());
        burn(&mut inp, &[(5, 7), (5, 8), (6, 7), (6, 8)], 1200.0, 0.05);
        for _ in 0..25 {
            step(&mut s, &p, &inp, &mut w, 2.0).unwrap();
        }
        s
    })
}

#[test]
fn results_are_bit_identical_whatever_the_thread_count() {
    for scheme in [Advection::MacCormack, Advection::FiniteVolume] {
        let a = fire_run(1, scheme);
        let b = fire_run(2, scheme);
        let c = fire_run(3, scheme);
        for (x, y) in [(&a, &b), (&a, &c)] {
            assert!(
                x.u == y.u && x.v == y.v && x.w == y.w,
                "{scheme:?}: velocity differs"
            );
            assert!(x.theta == y.theta, "{scheme:?}: temperature differs");
            for k in 0..NS {
                assert!(x.gas[k] == y.gas[k], "{scheme:?}: gas {k} differs");
            }
        }
        // And the fire did something.
        assert!(a.w.iter().any(|&w| w > 0.5), "{scheme:?}");
    }
}

#[test]
fn resting_air_over_a_hill_stays_at_rest_and_the_paper_formulation_falls() {
    let cases = [Formulation::Projected, Formulation::PaperNoProjection]
        .into_iter()
        .flat_map(|f| [Advection::MacCormack, Advection::FiniteVolume].map(|a| (f, a)));
    for (f, advection) in cases {
        let cfg = AirConfig {
            nx: 12,
            ny: 10,
            nz: 8,
            cell_m: 20.0,
            inflow_speed_mps: 0.0,
            formulation: f,
            advection,
            ..AirConfig::default()
        };
        let p = Params::new(cfg, Some(&hill(12, 10, 20.0, 50.0))).unwrap();
        let mut s = State::ambient(&p);
        let mut w = Scratch::new(&p);
        let inp = Inputs::calm(p.dims.horizontal());
        for _ in 0..30 {
            step(&mut s, &p, &inp, &mut w, 10.0).unwrap();
        }
        let vmax = s.totals(&p).max_speed_mps;
        match f {
            Formulation::Projected => assert!(vmax < 1e-6, "{vmax}"),
            // 300 s of free fall at g: about 2900 m/s somewhere.
            Formulation::PaperNoProjection => assert!(vmax > 1000.0, "{vmax}"),
        }
    }
}

#[test]
fn gas_budget_closes_with_the_boundary_fluxes_in_wind() {
    let cfg = AirConfig {
        nx: 24,
        ny: 12,
        nz: 10,
        cell_m: 20.0,
        inflow_speed_mps: 8.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, None).unwrap();
    let mut s = State::ambient(&p);
    let t0 = s.totals(&p);
    let mut w = Scratch::new(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    burn(&mut inp, &[(4, 5), (4, 6), (5, 5), (5, 6)], 1300.0, 0.06);
    let (mut burnt, mut inflow) = (0.0, [0.0f64; NS]);
    // Long enough that smoke leaves through the east and top boundaries.
    for _ in 0..60 {
        let r = step(&mut s, &p, &inp, &mut w, 2.0).unwrap();
        burnt += r.heat.fuel_carbon_mol;
        for (a, b) in inflow.iter_mut().zip(r.boundary_inflow_mol) {
            *a += b;
        }
    }
    let t1 = s.totals(&p);
    let smoke = Species::Smoke.index();
    assert!(
        inflow[smoke] < -0.05 * burnt * 0.1,
        "smoke left the domain: {}",
        inflow[smoke]
    );
    let carbon = |g: &[f64; NS]| -> f64 {
        Species::ALL
            .iter()
            .map(|s| s.elements()[0] * g[s.index()])
            .sum()
    };
    let resid = carbon(&t1.gas_mol) - carbon(&t0.gas_mol) - burnt - carbon(&inflow);
    assert!(
        resid.abs() < 1e-4 * burnt,
        "carbon residual {resid} of {burnt}"
    );
    for k in 0..NS {
        assert!(
            s.gas[k].iter().all(|&x| x >= 0.0 || x > -1e-3),
            "negative amount of gas {k}"
        );
    }
}

#[test]
fn bad_inputs_give_errors_not_panics() {
    let cfg = AirConfig {
        nx: 8,
        ny: 6,
        nz: 6,
        cell_m: 20.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, None).unwrap();
    let mut s = State::ambient(&p);
    let mut w = Scratch::new(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    assert!(matches!(
        step(&mut s, &p, &inp, &mut w, f64::NAN),
        Err(AirError::Config { .. })
    ));
    assert!(matches!(
        step(&mut s, &p, &inp, &mut w, -1.0),
        Err(AirError::Config { .. })
    ));
    let wrong = Inputs::calm(Dims2::new(3, 3));
    assert!(matches!(
        step(&mut s, &p, &wrong, &mut w, 1.0),
        Err(AirError::Config { .. })
    ));
    inp.heat_flux_w_m2[inp.dims.idx(3, 3)] = f32::NAN;
    assert!(matches!(
        step(&mut s, &p, &inp, &mut w, 1.0),
        Err(AirError::NonFinite { .. })
    ));
    // An aircraft force outside the grid or not finite is ignored.
    let mut inp = Inputs::calm(p.dims.horizontal());
    inp.forces.push(airattack_air::CellForce {
        cell: [99, 0, 0],
        force_n: [1.0, 0.0, 0.0],
    });
    inp.forces.push(airattack_air::CellForce {
        cell: [1, 1, 1],
        force_n: [f32::INFINITY, 0.0, 0.0],
    });
    let mut s = State::ambient(&p);
    assert!(step(&mut s, &p, &inp, &mut w, 1.0).is_ok());
}

#[test]
fn large_steps_over_a_strong_fire_stay_finite_and_bounded() {
    let cfg = AirConfig {
        nx: 16,
        ny: 12,
        nz: 10,
        cell_m: 20.0,
        inflow_speed_mps: 4.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, Some(&hill(16, 12, 20.0, 60.0))).unwrap();
    let mut s = State::ambient(&p);
    let mut w = Scratch::new(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    let cells: Vec<(usize, usize)> = (3..7).flat_map(|i| (4..8).map(move |j| (i, j))).collect();
    let dt = 30.0;
    burn(&mut inp, &cells, 1398.15, (0.05 * dt) as f32);
    for _ in 0..20 {
        step(&mut s, &p, &inp, &mut w, dt).unwrap();
    }
    let t = s.totals(&p);
    assert!(
        t.max_speed_mps.is_finite() && t.max_speed_mps < 500.0,
        "{}",
        t.max_speed_mps
    );
    assert!(
        t.max_temperature_k < 1398.15 + 1.0,
        "{}",
        t.max_temperature_k
    );
}

#[test]
fn sampler_sees_the_plume_and_its_smoke() {
    let cfg = AirConfig {
        nx: 16,
        ny: 12,
        nz: 10,
        cell_m: 20.0,
        inflow_speed_mps: 3.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, None).unwrap();
    let mut s = State::ambient(&p);
    let mut w = Scratch::new(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    burn(&mut inp, &[(5, 5), (5, 6), (6, 5), (6, 6)], 900.0, 0.04);
    for _ in 0..20 {
        step(&mut s, &p, &inp, &mut w, 2.0).unwrap();
    }
    // The plume leans downwind of the fire (cells 5-6, x = 100-140 m).
    let above = sample(&s, &p, [150.0, 120.0, 30.0]);
    let upwind = sample(&s, &p, [20.0, 120.0, 30.0]);
    assert!(above.temperature_k > upwind.temperature_k + 5.0);
    assert!(above.wind_mps[2] > 1.0, "updraft {:?}", above.wind_mps);
    assert!(above.smoke_kg_m3 > 0.0 && above.visibility_m < upwind.visibility_m);
    assert!(above.density_kg_m3 < upwind.density_kg_m3);
    assert!(above.o2_fraction < upwind.o2_fraction);
}

#[test]
fn uniform_inflow_over_flat_ground_is_preserved_exactly() {
    let cfg = AirConfig {
        nx: 16,
        ny: 8,
        nz: 8,
        cell_m: 20.0,
        inflow_speed_mps: 7.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, None).unwrap();
    let mut s = State::ambient(&p);
    let s0 = s.clone();
    let mut w = Scratch::new(&p);
    let inp = Inputs::calm(p.dims.horizontal());
    for _ in 0..40 {
        step(&mut s, &p, &inp, &mut w, 3.0).unwrap();
    }
    let d = p.dims;
    for k in 0..d.nz {
        for j in 0..d.ny {
            for i in 0..d.nx {
                let c = d.idx(i, j, k);
                assert!(
                    (s.u[c] - 7.0).abs() < 1e-4 && s.w[c].abs() < 1e-4,
                    "({i},{j},{k})"
                );
                assert!((s.theta[c] - s0.theta[c]).abs() < 1e-3);
            }
        }
    }
}

/// Run `steps` calm steps of `dt` and return the largest departure of any interior face
/// velocity from the ambient profile (u, v) and from w = 0, and the largest theta change.
fn departure_after(p: &Params, s: &mut State, steps: usize, dt: f64) -> (f64, f64) {
    let s0 = s.clone();
    let mut w = Scratch::new(p);
    let inp = Inputs::calm(p.dims.horizontal());
    for _ in 0..steps {
        step(s, p, &inp, &mut w, dt).unwrap();
    }
    let d = p.dims;
    let (mut dv, mut dth) = (0.0f64, 0.0f64);
    for k in 0..d.nz {
        let (ua, va) = (p.ambient.u_mps[k + 1], p.ambient.v_mps[k + 1]);
        for j in 0..d.ny {
            for i in 0..d.nx {
                let c = d.idx(i, j, k);
                let e = (s.u[c] - ua)
                    .abs()
                    .max((s.v[c] - va).abs())
                    .max(s.w[c].abs());
                dv = dv.max(e as f64);
                dth = dth.max((s.theta[c] - s0.theta[c]).abs() as f64);
            }
        }
    }
    (dv, dth)
}

#[test]
fn diagonal_inflow_from_225_degrees_is_preserved_exactly() {
    for profile in [
        airattack_air::InflowProfile::Uniform,
        airattack_air::InflowProfile::LogLaw {
            roughness_m: 0.5,
            reference_height_m: 10.0,
        },
    ] {
        let cfg = AirConfig {
            nx: 14,
            ny: 12,
            nz: 8,
            cell_m: 20.0,
            inflow_speed_mps: 7.0,
            inflow_profile: profile,
            ..AirConfig::default()
        };
        let mut p = Params::new(cfg, None).unwrap();
        p.set_inflow(7.0, 225.0).unwrap();
        assert_eq!(p.inflow_from_deg(), 225.0);
        // A south-west wind: toward +x and +y in equal parts, through the west and south sides.
        let k = p.dims.nz / 2;
        let (ua, va) = (p.ambient.u_mps[k], p.ambient.v_mps[k]);
        assert!(ua > 1.0 && (ua - va).abs() < 1e-5 * ua, "{ua} {va}");
        let sides = p.inflow_sides();
        assert!(sides.west && sides.south && !sides.east && !sides.north);
        let mut s = State::ambient(&p);
        let (dv, dth) = departure_after(&p, &mut s, 40, 3.0);
        assert!(dv < 1e-4, "velocity departs by {dv} m/s ({profile:?})");
        assert!(dth < 1e-3, "theta departs by {dth} K");
    }
}

#[test]
fn set_inflow_turns_the_wind_and_the_new_inflow_becomes_the_steady_state() {
    let cfg = AirConfig {
        nx: 12,
        ny: 12,
        nz: 8,
        cell_m: 20.0,
        inflow_speed_mps: 5.0,
        ..AirConfig::default()
    };
    let mut p = Params::new(cfg, None).unwrap();
    assert_eq!(p.ambient.v_mps[3], 0.0);
    let s = State::ambient(&p);
    let before = s.clone();
    // A north-east wind of 4 m/s: toward -x and -y, in through the east and north sides.
    p.set_inflow(4.0, 45.0).unwrap();
    assert!(
        s.u == before.u && s.v == before.v,
        "the state is not touched"
    );
    let e = 4.0 / 2f32.sqrt();
    assert!((p.ambient.u_mps[3] + e).abs() < 1e-5 && (p.ambient.v_mps[3] + e).abs() < 1e-5);
    let sides = p.inflow_sides();
    assert!(sides.east && sides.north && !sides.west && !sides.south);
    assert!(p.set_inflow(f64::NAN, 45.0).is_err());
    assert!(p.set_inflow(4.0, f64::INFINITY).is_err());
    // Start from the new ambient state: it is steady, with the projection rebuilt for the new
    // sides by the step itself.
    let mut s = State::ambient(&p);
    let (dv, dth) = departure_after(&p, &mut s, 30, 3.0);
    assert!(dv < 1e-4 && dth < 1e-3, "{dv} {dth}");
    // And the old west-wind state, stepped under the new inflow, turns toward it.
    let mut w = Scratch::new(&p);
    let inp = Inputs::calm(p.dims.horizontal());
    let mut s2 = before;
    for _ in 0..60 {
        step(&mut s2, &p, &inp, &mut w, 3.0).unwrap();
    }
    let d = p.dims;
    let c = d.idx(6, 6, 4);
    assert!(
        s2.u[c] < 0.0 && s2.v[c] < 0.0,
        "u {} v {}",
        s2.u[c],
        s2.v[c]
    );
}

#[test]
fn the_default_direction_is_the_west_wind_and_walls_need_an_x_wind() {
    let p = Params::new(AirConfig::default(), None).unwrap();
    assert_eq!(p.inflow_from_deg(), 270.0);
    assert_eq!(airattack_air::params::wind_to_unit(270.0), [1.0, 0.0]);
    assert_eq!(airattack_air::params::wind_to_unit(90.0), [-1.0, 0.0]);
    assert_eq!(airattack_air::params::wind_to_unit(180.0), [0.0, 1.0]);
    let two_d = AirConfig {
        ny: 1,
        ..AirConfig::default()
    };
    let mut p = Params::new(two_d, None).unwrap();
    assert!(p.set_inflow(6.0, 225.0).is_err());
    assert_eq!(
        p.inflow_from_deg(),
        270.0,
        "a refused change leaves the inflow as it was"
    );
    assert!(p.set_inflow(6.0, 90.0).is_ok());
    assert!(p.inflow_sides().east && !p.inflow_sides().west);
}
