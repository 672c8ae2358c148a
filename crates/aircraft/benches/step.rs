//! One simulated second of each aircraft at its production time step (0.01 s), autopilot
//! included, one thread. Criterion reports the time per simulated second; the real-time factors
//! are printed at the end, by the wall clock, by the thread's own CPU time and as the best of
//! ten 20-second blocks.

#![allow(
    missing_docs,
    reason = "criterion_group! generates an undocumented function"
)]

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;

use airattack_aircraft::flight::Flight;
use airattack_aircraft::ground::Ground;
use airattack_aircraft::model::Params;
use airattack_aircraft::plan::{Plan, Waypoint};
use airattack_aircraft::trim::{trim_fixed_wing, trim_helicopter, TrimTarget};
use airattack_aircraft::wind::Wind;

const DT: f64 = 0.01;

fn heli_flight() -> Flight {
    let p = Params::helicopter();
    let t = TrimTarget {
        pos_enu_m: DVec3::new(0.0, 0.0, 300.0),
        heading_rad: 0.0,
        airspeed_mps: 30.0,
        climb_mps: 0.0,
        side_mps: 0.0,
        water_kg: 3400.0,
    };
    let s = trim_helicopter(&p, &t, &Wind::Calm).expect("trim");
    let plan = Plan {
        waypoints: vec![Waypoint {
            pos_enu_m: [0.0, 9.0e5, 300.0],
            speed_mps: 30.0,
            drop: false,
        }],
    };
    Flight::new(
        p,
        s,
        plan,
        Wind::from_direction(5.0, 270.0),
        Ground::Flat { height_m: 0.0 },
        DT,
    )
    .expect("flight")
}

fn fw_flight() -> Flight {
    let p = Params::airtanker();
    let t = TrimTarget {
        pos_enu_m: DVec3::new(0.0, 0.0, 300.0),
        heading_rad: 0.0,
        airspeed_mps: 75.0,
        climb_mps: 0.0,
        side_mps: 0.0,
        water_kg: 12_000.0,
    };
    let s = trim_fixed_wing(&p, &t, &Wind::Calm, 0.0).expect("trim");
    let plan = Plan {
        waypoints: vec![Waypoint {
            pos_enu_m: [0.0, 9.0e5, 300.0],
            speed_mps: 75.0,
            drop: false,
        }],
    };
    Flight::new(
        p,
        s,
        plan,
        Wind::from_direction(5.0, 270.0),
        Ground::Flat { height_m: 0.0 },
        DT,
    )
    .expect("flight")
}

fn one_second(f: &mut Flight) {
    for _ in 0..(1.0 / DT) as usize {
        f.step().expect("step");
    }
}

/// Nanoseconds this thread has run on a CPU (first field of /proc/thread-self/schedstat).
fn on_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulated_second");
    let mut h = heli_flight();
    g.bench_function("helicopter_blade_element_dt0.01", |b| {
        b.iter(|| one_second(&mut h))
    });
    let mut f = fw_flight();
    g.bench_function("airtanker_dt0.01", |b| b.iter(|| one_second(&mut f)));
    g.finish();
    // Real-time factors, single-threaded, at the production step: over 200 simulated seconds
    // by the wall clock and by the thread's own time on a CPU (which the other load of a
    // shared machine inflates less), and the best of ten 20-second blocks by the wall clock
    // (the closest a shared machine comes to an idle one).
    for (name, mut fl) in [("helicopter", heli_flight()), ("airtanker", fw_flight())] {
        let cpu0 = on_cpu_ns();
        let t0 = std::time::Instant::now();
        for _ in 0..200 {
            one_second(&mut fl);
        }
        let wall = t0.elapsed().as_secs_f64();
        let cpu1 = on_cpu_ns();
        let best_block = (0..10)
            .map(|_| {
                let t = std::time::Instant::now();
                for _ in 0..20 {
                    one_second(&mut fl);
                }
                20.0 / t.elapsed().as_secs_f64()
            })
            .fold(0.0, f64::max);
        match cpu1.zip(cpu0) {
            Some((a, b)) => println!(
                "{name}: {:.0} x real time by wall clock, {:.0} x by on-CPU time, best 20-s block \
                 {best_block:.0} x, at dt = {DT} s",
                200.0 / wall,
                200.0 / ((a - b) as f64 * 1e-9)
            ),
            None => println!(
                "{name}: {:.0} x real time by wall clock, best 20-s block {best_block:.0} x, at \
                 dt = {DT} s",
                200.0 / wall
            ),
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
