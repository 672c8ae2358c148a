//! Flies the benchmark's helicopter (benches/step.rs: trimmed at 30 m/s, 300 m, 5 m/s wind
//! from the west, dt = 0.01 s) for a given number of simulated seconds (default 2) and prints
//! the final state: a fixed workload for instruction counts (`valgrind --tool=callgrind`).
//! `heli_profile 2 airtanker` flies the benchmark's airtanker instead.

use glam::DVec3;

use airattack_aircraft::flight::Flight;
use airattack_aircraft::ground::Ground;
use airattack_aircraft::model::Params;
use airattack_aircraft::plan::{Plan, Waypoint};
use airattack_aircraft::trim::{trim_fixed_wing, trim_helicopter, TrimTarget};
use airattack_aircraft::wind::Wind;

fn main() {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(2.0);
    let fixed_wing = args.next().is_some_and(|a| a == "airtanker");
    let (p, speed, water) = if fixed_wing {
        (Params::airtanker(), 75.0, 12_000.0)
    } else {
        (Params::helicopter(), 30.0, 3400.0)
    };
    let t = TrimTarget {
        pos_enu_m: DVec3::new(0.0, 0.0, 300.0),
        heading_rad: 0.0,
        airspeed_mps: speed,
        climb_mps: 0.0,
        side_mps: 0.0,
        water_kg: water,
    };
    let s = if fixed_wing {
        trim_fixed_wing(&p, &t, &Wind::Calm, 0.0)
    } else {
        trim_helicopter(&p, &t, &Wind::Calm)
    }
    .expect("trim");
    let plan = Plan {
        waypoints: vec![Waypoint {
            pos_enu_m: [0.0, 9.0e5, 300.0],
            speed_mps: speed,
            drop: false,
        }],
    };
    let mut f = Flight::new(
        p,
        s,
        plan,
        Wind::from_direction(5.0, 270.0),
        Ground::Flat { height_m: 0.0 },
        0.01,
    )
    .expect("flight");
    for _ in 0..(seconds / 0.01).round() as usize {
        f.step().expect("step");
    }
    let b = &f.state.dy.body;
    println!(
        "t {:.2} pos {:.9?} vel {:.9?} att {:.12?} rates {:.12?}",
        f.state.t_s, b.pos_enu_m, b.vel_body_mps, b.att, b.rates_body_rps
    );
}
