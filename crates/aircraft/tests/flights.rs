//! Whole flights through the public API: take-off, waypoint tracking, drops, control limits,
//! bad input, determinism and the wind seam.

use airattack_aircraft::error::AircraftError;
use airattack_aircraft::flight::Flight;
use airattack_aircraft::footprint::{GridSpec, SprayModel};
use airattack_aircraft::ground::Ground;
use airattack_aircraft::model::{Controls, Inputs, Params, Report, State};
use airattack_aircraft::plan::{Plan, Waypoint};
use airattack_aircraft::trim::{trim_helicopter, TrimTarget};
use airattack_aircraft::wind::{Wind, WindField};
use glam::DVec3;
use std::sync::Arc;

fn wp(x: f64, y: f64, z: f64, v: f64) -> Waypoint {
    Waypoint {
        pos_enu_m: [x, y, z],
        speed_mps: v,
        drop: false,
    }
}

/// Fly `secs`, asserting every step that the controls stay inside their ranges.
fn fly_within_limits(f: &mut Flight, secs: f64) {
    for _ in 0..(secs / f.dt_s).round() as usize {
        f.step().unwrap();
        assert!(
            f.params.controls_within_limits(&f.state.controls),
            "control beyond its limit at t = {}: {:?}",
            f.state.t_s,
            f.state.controls
        );
    }
}

#[test]
fn helicopter_takes_off_hovers_and_flies_its_legs_with_every_control_inside_its_limits() {
    let p = Params::helicopter();
    let g = Ground::Flat { height_m: 120.0 };
    let s = State::on_ground(&p, 0.0, 0.0, 90.0, 3400.0, &g).unwrap();
    let plan = Plan {
        waypoints: vec![
            wp(0.0, 0.0, 150.0, 0.0),
            wp(800.0, 0.0, 200.0, 30.0),
            wp(800.0, 1500.0, 200.0, 30.0),
        ],
    };
    let mut f = Flight::new(p, s, plan, Wind::from_direction(6.0, 300.0), g, 0.01).unwrap();
    fly_within_limits(&mut f, 12.0);
    let b = &f.state.dy.body;
    assert!(b.pos_enu_m.z > 130.0, "lifted off: {}", b.pos_enu_m.z);
    // Lift-off in a 6 m/s wind drifts a few metres before the position loop catches it.
    assert!(
        b.pos_enu_m.truncate().length() < 8.0,
        "vertical take-off stays near the pad: {}",
        b.pos_enu_m
    );
    fly_within_limits(&mut f, 120.0);
    assert!(
        f.autopilot.nav().active >= 2,
        "reached the first two waypoints"
    );
    let t = f.telemetry();
    assert!(
        (t.pos_enu_m.x - 800.0).abs() < 10.0,
        "on the northbound leg: {}",
        t.pos_enu_m.x
    );
    assert!((t.pos_enu_m.z - 200.0).abs() < 5.0);
}

#[test]
fn airtanker_rolls_rotates_climbs_and_turns_with_every_control_inside_its_limits() {
    let p = Params::airtanker();
    let g = Ground::Flat { height_m: 0.0 };
    let s = State::on_ground(&p, 0.0, 0.0, 0.0, 0.0, &g).unwrap();
    let plan = Plan {
        waypoints: vec![
            wp(0.0, 3000.0, 150.0, 70.0),
            wp(3000.0, 6000.0, 300.0, 72.0),
        ],
    };
    let mut f = Flight::new(p, s, plan, Wind::from_direction(4.0, 0.0), g, 0.01).unwrap();
    fly_within_limits(&mut f, 10.0);
    let t = f.telemetry();
    assert!(
        t.ground_normal_n > 0.0 && t.vel_enu_mps.y > 15.0,
        "rolling on the runway"
    );
    assert!(
        t.pos_enu_m.x.abs() < 2.0,
        "the rudder keeps it on the centre line: {}",
        t.pos_enu_m.x
    );
    fly_within_limits(&mut f, 110.0);
    let t = f.telemetry();
    assert!(
        t.agl_m > 120.0 && t.ground_normal_n == 0.0,
        "airborne: {} m",
        t.agl_m
    );
    assert!(f.autopilot.nav().active == 1, "turned onto the second leg");
    let (_, _, h) = t.euler.to_deg();
    assert!(
        (h - 45.0).abs() < 15.0,
        "heading toward the second waypoint: {h}"
    );
}

#[test]
fn a_drop_conserves_water_from_tank_to_ground_and_lightens_the_aircraft() {
    let p = Params::helicopter();
    let g = Ground::Flat { height_m: 0.0 };
    let t = TrimTarget {
        pos_enu_m: DVec3::new(0.0, 0.0, 40.0),
        heading_rad: 0.0,
        airspeed_mps: 20.0,
        climb_mps: 0.0,
        side_mps: 0.0,
        water_kg: 3400.0,
    };
    let s = trim_helicopter(&p, &t, &Wind::Calm).unwrap();
    let m0 = s.mass.mass_kg;
    let mut plan = Plan {
        waypoints: vec![wp(0.0, 100.0, 40.0, 20.0), wp(0.0, 2000.0, 40.0, 20.0)],
    };
    plan.waypoints[0].drop = true;
    let grid = GridSpec {
        sw_corner_enu_m: [-100.0, 0.0],
        cell_m: 5.0,
        nx: 40,
        ny: 80,
    };
    let mut f = Flight::new(p, s, plan, Wind::from_direction(3.0, 90.0), g, 0.01)
        .unwrap()
        .with_spray(grid, SprayModel::default())
        .unwrap();
    fly_within_limits(&mut f, 25.0);
    let tank = f.state.tank;
    assert_eq!(tank.water_kg, 0.0);
    assert!((tank.released_kg - 3400.0).abs() < 1e-9);
    let (_, map) = f.spray.as_ref().unwrap();
    assert!((map.on_grid_kg + map.missed_kg - 3400.0).abs() < 1e-6);
    let on: f64 = map.depth_kgpm2.iter().sum::<f64>() * 25.0;
    assert!((on - map.on_grid_kg).abs() < 1e-6);
    assert!((m0 - f.state.mass.mass_kg - 3400.0).abs() < 1e-9);
}

#[test]
fn bad_aircraft_and_waypoint_input_is_an_error_naming_field_value_and_range() {
    let g = Ground::Flat { height_m: 50.0 };
    let mut p = Params::helicopter();
    let s = State::on_ground(&p, 0.0, 0.0, 0.0, 0.0, &g).unwrap();
    let plan = Plan {
        waypoints: vec![wp(0.0, 0.0, 100.0, 10.0)],
    };
    if let airattack_aircraft::model::Airframe::Helicopter(h) = &mut p.airframe {
        h.dry.mass_kg = -6600.0;
    }
    let e = Flight::new(p, s, plan.clone(), Wind::Calm, g.clone(), 0.01).unwrap_err();
    let AircraftError::InvalidInput {
        field,
        value,
        allowed,
    } = e
    else {
        panic!("{e:?}")
    };
    assert_eq!(field, "helicopter.dry.mass_kg");
    assert_eq!(value, "-6600");
    assert!(allowed.contains("(0,"));
    let p = Params::helicopter();
    let under = Plan {
        waypoints: vec![wp(0.0, 0.0, 55.0, 10.0)],
    };
    let e = Flight::new(p.clone(), s, under, Wind::Calm, g.clone(), 0.01)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("waypoints[0].pos_enu_m.z") && e.contains("55") && e.contains("60.0"),
        "{e}"
    );
    let fast = Plan {
        waypoints: vec![wp(0.0, 0.0, 100.0, 95.0)],
    };
    let e = Flight::new(p.clone(), s, fast, Wind::Calm, g.clone(), 0.01)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("waypoints[0].speed_mps") && e.contains("95") && e.contains("75.0"),
        "{e}"
    );
    let e = State::on_ground(&p, 0.0, 0.0, 0.0, 5000.0, &g)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("initial.water_kg") && e.contains("5000") && e.contains("3400"),
        "{e}"
    );
    let e = Flight::new(p, s, plan, Wind::Calm, g, 0.5)
        .unwrap_err()
        .to_string();
    assert!(e.contains("dt_s"), "{e}");
}

#[test]
fn identical_flights_give_identical_bits() {
    let run = || {
        let p = Params::airtanker();
        let g = Ground::Flat { height_m: 0.0 };
        let s = State::on_ground(&p, 0.0, 0.0, 0.0, 6000.0, &g).unwrap();
        let plan = Plan {
            waypoints: vec![wp(0.0, 3000.0, 150.0, 72.0)],
        };
        let mut f = Flight::new(p, s, plan, Wind::from_direction(5.0, 45.0), g, 0.01).unwrap();
        for _ in 0..3000 {
            f.step().unwrap();
        }
        f.state.dy.body
    };
    let (a, b) = (run(), run());
    assert_eq!(
        a.pos_enu_m.to_array().map(f64::to_bits),
        b.pos_enu_m.to_array().map(f64::to_bits)
    );
    assert_eq!(
        a.att.to_array().map(f64::to_bits),
        b.att.to_array().map(f64::to_bits)
    );
}

/// A shear layer that also overrides the density: the coupling's seam.
#[derive(Debug)]
struct Shear {
    nan_after_s: f64,
}

impl WindField for Shear {
    fn wind_enu_mps(&self, pos: DVec3, t: f64) -> DVec3 {
        if t > self.nan_after_s {
            return DVec3::splat(f64::NAN);
        }
        DVec3::new(0.05 * pos.z, 0.0, 0.0)
    }
    fn density_kgpm3(&self, _pos: DVec3, _t: f64) -> Option<f64> {
        Some(1.1)
    }
}

#[test]
fn a_wind_field_supplied_through_the_seam_acts_on_the_aircraft_and_nan_input_is_an_error() {
    let p = Params::helicopter();
    let g = Ground::Flat { height_m: 0.0 };
    let t = TrimTarget::hover(DVec3::new(0.0, 0.0, 100.0), 0.0, DVec3::ZERO, 2000.0);
    let s = trim_helicopter(&p, &t, &Wind::Calm).unwrap();
    let command = s.controls;
    let field = Wind::Field(Arc::new(Shear { nan_after_s: 3.0 }));
    let (mut a, mut b) = (s, s);
    for _ in 0..200 {
        airattack_aircraft::model::step(
            &mut a,
            &p,
            &Inputs {
                wind: &Wind::Calm,
                ground: &g,
                command,
                release: false,
            },
            0.01,
        )
        .unwrap();
        airattack_aircraft::model::step(
            &mut b,
            &p,
            &Inputs {
                wind: &field,
                ground: &g,
                command,
                release: false,
            },
            0.01,
        )
        .unwrap();
    }
    assert!(
        b.dy.body.pos_enu_m.x - a.dy.body.pos_enu_m.x > 1.0,
        "the 5 m/s field wind pushes it east"
    );
    let tel = airattack_aircraft::model::telemetry(
        &p,
        &b,
        &Inputs {
            wind: &field,
            ground: &g,
            command,
            release: false,
        },
    );
    assert_eq!(tel.rho_kgpm3, 1.1, "density from the field");
    let Report::Helicopter(r) = tel.report else {
        panic!()
    };
    assert!(
        r.thrust_n > 50_000.0 && r.downwash_mps > 8.0,
        "thrust and downwash reported: {r:?}"
    );
    assert!(matches!(command, Controls::Helicopter(_)));
    let mut err = None;
    for _ in 0..200 {
        if let Err(e) = airattack_aircraft::model::step(
            &mut b,
            &p,
            &Inputs {
                wind: &field,
                ground: &g,
                command,
                release: false,
            },
            0.01,
        ) {
            err = Some(e);
            break;
        }
    }
    assert!(
        matches!(err, Some(AircraftError::NonFinite { .. })),
        "{err:?}"
    );
}
