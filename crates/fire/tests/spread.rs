//! Whole-behaviour checks of the fire model (VALIDATION.md "Fire spread").

use airattack_fire::factors::{alexander_lb, cruz_2005_cros, k_slope};
use airattack_fire::validation::*;
use airattack_fire::{BedWind, Params, Wavelet};

#[test]
fn point_fire_without_wind_is_round_within_three_percent_over_sixteen_directions() {
    let r = isotropy_radii();
    assert!(r.iter().all(|x| x.is_finite()), "{r:?}");
    let spread = spread_of(&r);
    assert!(spread < 0.03, "radius spread {spread}, radii {r:?}");
    // And it is the eq 14 rate: 10.5 m/min for the calibration fuel, over 1500 s.
    let mean = r.iter().sum::<f32>() / r.len() as f32;
    assert!((mean - 262.5).abs() < 0.05 * 262.5, "mean radius {mean}");
}

#[test]
fn head_rate_of_spread_follows_cruz_2005_within_35_percent_from_10_to_40_kmh() {
    let p = Params::default();
    for u in [10.0f32, 25.0, 40.0] {
        let (ros, _) = wind_fire(&p, u, 0.0);
        let want = cruz_2005_cros(u as f64, CALIBRATION_CBD_KG_M3, CALIBRATION_EFFM_PCT);
        assert!(
            (ros - want).abs() <= 0.35 * want,
            "U10 {u}: {ros} m/min vs Cruz {want}"
        );
    }
}

#[test]
fn turning_the_wind_to_the_diagonal_changes_head_ros_and_lb_by_less_than_five_percent() {
    let p = Params::default();
    for u in [20.0f32, 40.0] {
        let (r0, lb0) = wind_fire(&p, u, 0.0);
        let (r45, lb45) = wind_fire(&p, u, 45.0);
        assert!((r45 - r0).abs() / r0 < 0.05, "ROS {r0} vs {r45}");
        assert!((lb45 - lb0).abs() / lb0 < 0.05, "LB {lb0} vs {lb45}");
    }
}

#[test]
fn default_wavelet_gives_alexander_shapes_and_the_paper_wavelet_gives_round_ones() {
    let (_, lb) = wind_fire(&Params::default(), 20.0, 0.0);
    assert!(
        (lb - alexander_lb(20.0)).abs() < 0.1 * alexander_lb(20.0),
        "LB {lb}"
    );
    let paper = Params {
        wavelet: Wavelet::Radiation,
        ..Params::default()
    };
    let (_, lb_paper) = wind_fire(&paper, 20.0, 0.0);
    assert!(lb_paper < 1.2, "paper wavelet LB {lb_paper}");
}

// Tolerance 5 %: rates from arrival-time differences over 500 m (up) and 200 m (down) on 20 m
// cells with bilinear interpolation; the slope is exact on the plane.
#[test]
fn upslope_over_downslope_spread_is_kt_up_over_kt_down() {
    for deg in [10.0f64, 20.0] {
        let (up, down) = slope_fire(deg);
        let t = deg.to_radians().tan() as f32;
        let want = (k_slope(3.533, t) / k_slope(3.533, -t)) as f64;
        assert!(
            (up / down - want).abs() < 0.05 * want,
            "{deg} deg: {up}/{down} vs {want}"
        );
    }
}

#[test]
fn one_cell_non_fuel_strip_stops_a_windless_fire_straight_or_diagonal() {
    assert_eq!(firebreak_leak(false), 0);
    assert_eq!(firebreak_leak(true), 0);
}

#[test]
fn enough_water_puts_a_front_out_and_less_only_delays_it() {
    let heavy = water_on_front(4.0);
    assert!(heavy.burning_before > 0);
    assert_eq!(heavy.burning_after, 0, "{heavy:?}");
    assert!(heavy.far_arrival_s.is_infinite(), "{heavy:?}");
    let light = water_on_front(0.5);
    assert!(light.far_arrival_s.is_finite(), "{light:?}");
    assert!(
        light.far_arrival_s > light.far_arrival_dry_s + 30.0,
        "{light:?}"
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
