//! Runs are bit-identical whatever the thread count.

use airattack_fire::validation::Experiment;

#[test]
fn identical_arrival_times_with_one_and_two_threads() {
    let e = Experiment {
        u10_kmh: 25.0,
        wind_toward_deg: 30.0,
        ..Experiment::flat(120, 120, 1500.0)
    };
    let run = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| e.run().1)
    };
    let (a, b) = (run(1), run(2));
    assert!(a.ever_ignited > 100);
    assert_eq!(a, b);
}

#[test]
fn a_crown_fire_breaching_a_break_is_identical_with_one_and_two_threads() {
    use airattack_fire::CellFuel;
    // 40 km/h toward the east across a one-cell break at column 40: the flame bridges it.
    let e = Experiment {
        u10_kmh: 40.0,
        ignition: (410.0, 610.0),
        ..Experiment::flat(80, 60, 900.0)
    };
    let mut fuel = e.fuel();
    for j in 0..60 {
        fuel.set(40, j, CellFuel::NONE);
    }
    let run = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| e.run_on(&fuel, None))
    };
    let (a, b) = (run(1), run(2));
    let beyond = (0..60)
        .filter(|&j| a.arrival_s[fuel.dims.idx(41, j)].is_finite())
        .count();
    assert!(beyond > 0, "the fire did not breach");
    assert_eq!(a, b);
}
