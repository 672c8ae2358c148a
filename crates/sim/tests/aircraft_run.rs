//! Flight-only runs through `run::flight`: the built-in flight scenarios parse and check, a
//! short run of each aircraft writes its outputs, and bad input is refused with an error that
//! names the file, the field, the value and what is allowed.

mod common;

use airattack_sim::run::flight as aircraft_run;
use airattack_sim::scenario::builtin_list;
use airattack_sim::scenario::flight::FlightScenario;
use airattack_sim::{Scenario, SimError};
use common::Picture;

/// The flight plots' colours (run/flight.rs): the main run red, the companion blue, their pale
/// roll and pitch, and the controls' palette after red and blue.
const RED: [u8; 3] = [200, 30, 30];
const BLUE: [u8; 3] = [30, 70, 200];
const GREEN: [u8; 3] = [20, 140, 60];
const PALE_RED: [u8; 3] = [240, 150, 150];
const PALE_BLUE: [u8; 3] = [150, 170, 240];

/// Pixels of exactly `c` in `out/f`, printed; a plotted line or bar has hundreds, a legend
/// sample under 200.
fn pixels(out: &std::path::Path, f: &str, c: [u8; 3]) -> usize {
    let n = Picture::read(&out.join(f)).count_exact(c);
    println!("{f}: {n} pixels of {c:?}");
    n
}

fn flight_of(name: &str) -> FlightScenario {
    let s = Scenario::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    s.flight.expect("a [flight] table")
}

fn from_text(text: &str) -> Result<FlightScenario, SimError> {
    let s = Scenario::from_toml(text, "bad.toml")?;
    let f = s.flight.expect("[flight]");
    f.check("bad.toml")?;
    Ok(f)
}

#[test]
fn every_built_in_flight_scenario_parses_and_checks() {
    let mut n = 0;
    for (name, _) in builtin_list() {
        if !(name.starts_with("heli-") || name.starts_with("tanker-")) {
            continue;
        }
        let s = Scenario::load(name).unwrap();
        assert_eq!(s.name, name, "built-in name must match its file stem");
        flight_of(name)
            .check(name)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        n += 1;
    }
    assert!(n >= 12, "the paper's 5.2-5.3 cases: {n}");
}

fn short_run(name: &str, secs: f64) -> (serde_json::Value, std::path::PathBuf) {
    let mut f = flight_of(name);
    f.duration_s = secs;
    let out = tempfile::Builder::new()
        .prefix(&format!("aa-flight-{name}-"))
        .tempdir()
        .expect("a temporary folder")
        .keep();
    let mut calls = 0;
    let summary = aircraft_run::run_named(&f, name, name, &out, &mut |x| {
        assert!((0.0..=1.0).contains(&x));
        calls += 1;
    })
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(calls > 0);
    (summary, out)
}

#[test]
fn a_helicopter_drop_run_writes_track_plots_footprint_and_summary() {
    let (s, out) = short_run("heli-drop", 80.0);
    for f in [
        "summary.json",
        "track.csv",
        "track_no_drop.csv",
        "path_3d.png",
        "attitude.png",
        "controls.png",
        "control_stats.png",
        "water.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert_eq!(s["controls_within_limits"], true);
    let w = &s["water"];
    let released = w["released_kg"].as_f64().unwrap();
    assert!(
        (released - 3400.0).abs() < 1e-6,
        "the whole belly tank leaves: {released}"
    );
    let landed = w["on_grid_kg"].as_f64().unwrap() + w["missed_kg"].as_f64().unwrap();
    assert!((landed - released).abs() < 1e-6);
    let track = std::fs::read_to_string(out.join("track.csv")).unwrap();
    let header = track.lines().next().unwrap();
    for col in [
        "t_s",
        "lat_deg",
        "lon_deg",
        "agl_m",
        "roll_deg",
        "p_dps",
        "airspeed_mps",
        "collective_deg",
        "mass_kg",
        "water_kg",
        "downwash_mps",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} not in {header}");
    }
    assert!(track.lines().count() > 700);
    // The pictures show both runs: the path (the companion's blue one lies under it until the
    // drop), roll and pitch of the run with its drop (red, blue) and of the no-drop companion
    // (pale), four helicopter controls, both runs' statistics bars, and the water on the
    // ground under the red track.
    let mut thin = Vec::new();
    for (f, c) in [
        ("path_3d.png", RED),
        ("attitude.png", RED),
        ("attitude.png", BLUE),
        ("attitude.png", PALE_RED),
        ("attitude.png", PALE_BLUE),
        ("heading.png", GREEN),
        ("controls.png", RED),
        ("controls.png", BLUE),
        ("controls.png", GREEN),
        ("controls.png", [200, 140, 0]),
        ("control_stats.png", RED),
        ("control_stats.png", BLUE),
        ("height_speed.png", RED),
        ("height_speed.png", BLUE),
        ("water.png", RED),
    ] {
        let n = pixels(&out, f, c);
        if n <= 250 {
            thin.push(format!("{f}: {n} pixels of {c:?}"));
        }
    }
    assert!(
        thin.is_empty(),
        "a drawn series has hundreds of pixels: {thin:?}"
    );
    let water = Picture::read(&out.join("water.png"));
    // depth_color: pale blue (200, 225, 245) at the least depth to navy (8, 48, 150) at the most.
    let wet = water.count_on_map(|[r, g, b]| b >= 150 && r < 200 && g < 226 && b > r + 40);
    let deep = water.count_on_map(|[r, g, b]| r < 60 && g < 90 && (150..=175).contains(&b));
    println!("water.png: {wet} wet pixels, {deep} of them deep");
    assert!(
        wet > 2000 && deep > 50 && deep < wet,
        "water.png shows a footprint with a deep core: {wet} wet, {deep} deep pixels"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn an_airtanker_take_off_run_leaves_the_ground_and_climbs() {
    let (s, out) = short_run("tanker-takeoff", 60.0);
    assert_eq!(s["controls_within_limits"], true);
    let agl = s["final"]["agl_m"].as_f64().unwrap();
    assert!(agl > 50.0, "airborne and climbing after 60 s: {agl} m");
    // One run, no companion: the red path and no blue one.
    let (red, blue) = (
        pixels(&out, "path_3d.png", RED),
        pixels(&out, "path_3d.png", BLUE),
    );
    assert!(
        red > 250 && blue == 0,
        "path_3d.png: {red} red (the run), {blue} blue (no companion) pixels"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

const BASE: &str = r#"
name = "bad"
[flight]
airframe = "helicopter"
water_kg = 1000.0
duration_s = 30.0
[flight.start]
pos_enu_m = [0.0, 0.0, 100.0]
heading_deg = 0.0
[[flight.waypoints]]
pos_enu_m = [0.0, 500.0, 100.0]
speed_mps = 20.0
"#;

#[test]
fn bad_flight_input_is_refused_naming_the_field() {
    assert!(from_text(BASE).is_ok());
    let cases = [
        (
            BASE.replace(
                "water_kg = 1000.0",
                "water_kg = 1000.0\ndry_mass_kg = -50.0",
            ),
            "flight.dry_mass_kg",
            "-50",
        ),
        (
            BASE.replace(
                "pos_enu_m = [0.0, 500.0, 100.0]",
                "pos_enu_m = [0.0, 500.0, 5.0]",
            ),
            "flight.waypoints[0].pos_enu_m.z",
            "5",
        ),
        (
            BASE.replace("speed_mps = 20.0", "speed_mps = 150.0"),
            "flight.waypoints[0].speed_mps",
            "150",
        ),
        (
            BASE.replace("water_kg = 1000.0", "water_kg = 9000.0"),
            "flight.water_kg",
            "9000",
        ),
        (
            BASE.replace("duration_s = 30.0", "duration_s = -1.0"),
            "flight.duration_s",
            "-1",
        ),
        (
            BASE.replace(
                "heading_deg = 0.0",
                "heading_deg = 0.0\nairspeed_mps = 500.0",
            ),
            "flight.start.airspeed_mps",
            "500",
        ),
    ];
    for (text, field, value) in cases {
        let e = from_text(&text).unwrap_err().to_string();
        assert!(
            e.contains("bad.toml") && e.contains(field) && e.contains(value),
            "{field}: {e}"
        );
    }
    let e = from_text(&BASE.replace("duration_s = 30.0", "duration_s = 30.0\nmass = 3.0"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("mass"), "unknown keys are refused: {e}");
}
