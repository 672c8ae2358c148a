//! Spot fires carry a wind-driven crown fire across a break that radiation cannot cross.

use airattack_fire::validation::{ignited_beyond_break, spot_break_fire, SPOT_BREAK_COLUMNS};

#[test]
fn crown_fire_at_40_kmh_crosses_a_60_m_break_only_by_spotting() {
    let (fuel, off) = spot_break_fire(false, 1500.0);
    let (_, on) = spot_break_fire(true, 1500.0);
    let x_end = SPOT_BREAK_COLUMNS.end as f32 * fuel.cell_m;
    let x_start = SPOT_BREAK_COLUMNS.start as f32 * fuel.cell_m;
    // Radiation alone stops at the break, though the front reached it.
    let d = fuel.dims;
    let at_break = (0..d.ny)
        .filter(|&j| off.arrival_s[d.idx(SPOT_BREAK_COLUMNS.start - 1, j)].is_finite())
        .count();
    assert!(
        at_break > d.ny / 2,
        "front reached the break in {at_break} rows"
    );
    assert_eq!(ignited_beyond_break(&fuel, &off), 0);
    assert!(off.spots.is_empty());
    // Spotting crosses it: spot fires downwind of the break, launched from upwind of it.
    let crossing = on
        .spots
        .iter()
        .filter(|s| s.x_m >= x_end && ((s.source.0 as f32 + 0.5) * fuel.cell_m) < x_start)
        .count();
    eprintln!(
        "front rows at break {at_break}, spot fires {} ({crossing} across), beyond-break cells {}",
        on.spots.len(),
        ignited_beyond_break(&fuel, &on)
    );
    assert!(crossing >= 1, "spots {:?}", on.spots);
    assert!(
        ignited_beyond_break(&fuel, &on) > 100,
        "{}",
        ignited_beyond_break(&fuel, &on)
    );
    for s in &on.spots {
        assert!(s.distance_m > 0.0 && s.t_s >= 0.0 && s.t_s <= 1500.0);
    }
}

#[test]
fn spot_fires_are_bit_identical_with_one_and_two_threads() {
    let run = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| spot_break_fire(true, 900.0).1)
    };
    let (a, b) = (run(1), run(2));
    assert!(!a.spots.is_empty(), "no spot fires to compare");
    assert_eq!(a.spots, b.spots);
    assert_eq!(a, b);
}
