//! Whole-behaviour checks of the fire model (VALIDATION.md "Fire spread").

use airattack_fire::factors::{alexander_lb, cruz_2005_cros, k_slope};
use airattack_fire::validation::*;
use airattack_fire::{BedWind, Params, Wavelet};

#[test]
fn point_fire_without_wind_is_round_within_0_2_percent_over_sixteen_directions() {
    let r = isotropy_radii();
    assert!(r.iter().all(|x| x.is_finite()), "{r:?}");
    // VALIDATION.md asks < 3 %; the spread vector achieves 0.02 %.
    let spread = spread_of(&r);
    assert!(spread < 0.002, "radius spread {spread}, radii {r:?}");
    // And it is the eq 14 rate (about 10.5 m/min for the calibration fuel) over 1500 s.
    let mean = r.iter().sum::<f32>() as f64 / r.len() as f64;
    let want = ros0_crown_mps() * 1500.0;
    assert!(
        (mean - want).abs() < 1e-3 * want,
        "mean radius {mean} vs {want}"
    );
}

#[test]
fn head_rate_of_spread_follows_cruz_2005_within_15_percent_from_10_to_40_kmh() {
    let p = Params::default();
    for u in [10.0f32, 25.0, 40.0] {
        let (ros, _) = wind_fire(&p, u, 0.0);
        let want = cruz_2005_cros(u as f64, CALIBRATION_CBD_KG_M3, CALIBRATION_EFFM_PCT);
        assert!(
            (ros - want).abs() <= CRUZ_BAND * want,
            "U10 {u}: {ros} m/min vs Cruz {want}"
        );
    }
}

#[test]
fn turning_the_wind_to_the_diagonal_changes_head_ros_by_under_4_5_and_lb_under_1_percent() {
    // VALIDATION.md asks < 5 %; achieved 0.8 / 3.1 % (head, 20 / 40 km/h) and 0.5 % (LB).
    let p = Params::default();
    for (u, tol_ros) in [(20.0f32, 0.015), (40.0, 0.045)] {
        let (r0, lb0) = wind_fire(&p, u, 0.0);
        let (r45, lb45) = wind_fire(&p, u, 45.0);
        assert!((r45 - r0).abs() / r0 < tol_ros, "ROS {r0} vs {r45}");
        assert!((lb45 - lb0).abs() / lb0 < 0.01, "LB {lb0} vs {lb45}");
    }
}

#[test]
fn default_wavelet_gives_alexander_shapes_and_the_paper_wavelet_gives_round_ones() {
    let (_, lb) = wind_fire(&Params::default(), 20.0, 0.0);
    assert!(
        (lb - alexander_lb(20.0)).abs() < 0.03 * alexander_lb(20.0),
        "LB {lb}"
    );
    let paper = Params {
        wavelet: Wavelet::Radiation,
        ..Params::default()
    };
    let (_, lb_paper) = wind_fire(&paper, 20.0, 0.0);
    assert!(lb_paper < 1.2, "paper wavelet LB {lb_paper}");
}

// Rates from arrival-time differences over 500 m (up) and 200 m (down) on 20 m cells with
// bilinear interpolation; on the plane the ratio is eq 17's to 4e-7 (the same bias up and down).
#[test]
fn paper_wavelet_upslope_over_downslope_spread_is_kt_up_over_kt_down() {
    for deg in [10.0f64, 20.0] {
        let paper = Params {
            wavelet: Wavelet::Radiation,
            ..Params::default()
        };
        let (up, down) = slope_fire(&paper, deg);
        let t = deg.to_radians().tan() as f32;
        let want = (k_slope(3.533, t) / k_slope(3.533, -t)) as f64;
        assert!(
            (up / down - want).abs() < 1e-5 * want,
            "{deg} deg: {up}/{down} vs {want}"
        );
    }
}

// A windless fire's flame stands upright: it reaches nothing past its own cell on flat ground,
// so breaching (airattack_fire::breach) leaves these breaks holding.
#[test]
fn one_cell_non_fuel_strip_stops_a_windless_fire_straight_or_diagonal() {
    assert_eq!(firebreak_leak(false), 0);
    assert_eq!(firebreak_leak(true), 0);
}

#[test]
fn twenty_metre_break_stops_a_light_surface_fire_but_not_a_40_kmh_crown_fire() {
    for brk in [Break::Straight { cells: 1 }, Break::Diagonal { rows: 1 }] {
        let surface = breach_run(BreachFuel::LightSurface, brk, 40.0);
        assert!(surface.at_break >= 3, "{brk:?}: {surface:?}");
        assert_eq!(surface.beyond, 0, "{brk:?}: {surface:?}");
        let crown = breach_run(BreachFuel::Crown, brk, 40.0);
        assert!(crown.beyond > 100, "{brk:?}: {crown:?}");
    }
}

#[test]
fn eighty_metre_break_stops_a_40_kmh_crown_fire_straight_or_diagonal() {
    for brk in [Break::Straight { cells: 4 }, Break::Diagonal { rows: 6 }] {
        let crown = breach_run(BreachFuel::Crown, brk, 40.0);
        assert!(crown.at_break >= 3, "{brk:?}: {crown:?}");
        assert_eq!(crown.beyond, 0, "{brk:?}: {crown:?}");
    }
}

#[test]
fn enough_water_puts_a_front_out_and_less_only_delays_it() {
    let heavy = water_on_front(4.0);
    assert!(heavy.burning_before > 0);
    assert_eq!(heavy.burning_after, 0, "{heavy:?}");
    assert!(heavy.far_arrival_s.is_infinite(), "{heavy:?}");
    let light = water_on_front(0.5);
    assert!(light.far_arrival_s.is_finite(), "{light:?}");
    let delay = light.far_arrival_s - light.far_arrival_dry_s;
    let want = light_water_delay_s(0.5, light.drop_s);
    assert!(
        (delay - want).abs() < 0.05 * want,
        "delay {delay} vs {want}: {light:?}"
    );
}

/// GR2 in the open (SB40 102, no canopy): waf 0.3622 / 1.15 of the 10-m wind at midflame,
/// Rothermel's C' 0.00342 and B 1.455 (sigma 1820 1/ft, beta / beta_op 0.229).
const GR2_OPEN: BedWind = BedWind::Rothermel {
    waf: 0.3149,
    c: 0.003_42,
    b: 1.455,
};

// 10 mph at 20 ft = 11.5 mph at 10 m = 18.51 km/h. The head rate is set by the bed wind V alone
// (15.5 m/s here), so the Rothermel bed's head equals the crown bed's at U10 = V /
// wind_adjustment; the shape follows the true 10-m wind, Alexander's 2.39 (the crown bed at
// V / wind_adjustment = 62.8 km/h has 7.1).
#[test]
fn rothermel_bed_takes_its_head_from_the_bed_wind_and_its_shape_from_the_10m_wind() {
    let p = Params::default();
    let u10_kmh = 10.0 * 0.447_04 * 1.15 * 3.6;
    let v = GR2_OPEN.bed_speed_mps(u10_kmh / 3.6, p.k_w_s_m, p.wind_adjustment);
    assert!((v - 15.5).abs() < 0.1, "V {v}");
    let (ros, lb) = wind_fire_on(&p, GR2_OPEN, u10_kmh, 0.0);
    let (ros_crown, lb_crown) = wind_fire(&p, v / p.wind_adjustment * 3.6, 0.0);
    assert!((ros / ros_crown - 1.0).abs() < 0.01, "{ros} vs {ros_crown}");
    let want = alexander_lb(u10_kmh as f64);
    assert!(
        (lb - want).abs() < 0.1 * want,
        "LB {lb} vs Alexander {want}"
    );
    assert!(lb_crown > 2.5 * lb, "{lb_crown} vs {lb}");
    println!("GR2 at 10 mph 20-ft: head {ros:.1} m/min (crown bed at V/wa {ros_crown:.1}), LB {lb:.3} (was {lb_crown:.3})");
}

#[test]
fn every_fire_validation_check_is_within_its_tolerance() {
    use airattack_core::validate::Verdict;
    let mut failed = vec![];
    for case in airattack_fire::validation_cases() {
        for c in (case.run)().checks {
            if c.verdict() == Verdict::Fail {
                failed.push(format!(
                    "{}: {} want {} got {} tol {:?}",
                    case.name,
                    c.quantity,
                    c.want,
                    c.got,
                    (c.tol, c.band)
                ));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}
