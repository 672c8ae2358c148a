//! Air-only runs through `run::air::run`: a small 2-D scenario writes its summary, time series and
//! pictures that show its plume, and the built-in paper 5.1 scenario parses and passes its
//! checks. (The full paper 5.1 run is `cargo run --release -p airattack-sim --example
//! paper_5_1_air2d`.)

mod common;

use airattack_io::air_plots::Colours;
use airattack_sim::run::air as air_run;
use airattack_sim::scenario::air::AirScenario;
use common::{near, Picture};

fn small() -> AirScenario {
    toml::from_str(
        r#"
        nx = 32
        ny = 1
        nz = 20
        cell_m = 20.0
        dt_s = 1.0
        duration_s = 40.0
        output_times_s = [20.0]
        timeseries_every_s = 5.0
        [fire]
        x0_m = 150.0
        x1_m = 250.0
        carbon_mol_s_per_cell = 5000.0
        "#,
    )
    .expect("parses")
}

#[test]
fn small_air_run_writes_summary_timeseries_and_pictures() {
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let dir = tmp.path().join("out");
    let mut last = 0.0;
    let summary = air_run::run(&small(), &dir, &mut |f| last = f).expect("runs");
    assert_eq!(last, 1.0);
    for f in [
        "summary.json",
        "timeseries.csv",
        "velocity_t000020s.png",
        "temperature_t000040s.png",
        "smoke_t000040s.png",
        "co2_t000040s.png",
        "o2_t000020s.png",
        "visibility_t000040s.png",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 1 + 8, "header, t = 0 and 8 rows");
    // The fire burnt carbon and the model kept the books: the residual is rounding.
    let burnt = summary["fuel_carbon_burnt_mol"].as_f64().unwrap();
    assert!((burnt - 5000.0 * 5.0 * 40.0).abs() < 1.0, "{burnt}");
    let resid = summary["carbon_budget_residual_mol"].as_f64().unwrap();
    assert!(resid.abs() < 1e-4 * burnt, "{resid}");
    assert!(summary["max_temperature_k"].as_f64().unwrap() > 320.0);
    slices_show_the_plume(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The slice pictures of the small run show its plume: each field is drawn in its colour scale
/// over the plotting area, the temperature's top colours (yellow to white) and the smoke's dark
/// greys lie over the band (x 150-250 m of 640 m) and the far end is ambient.
fn slices_show_the_plume(dir: &std::path::Path) {
    let scale = |c: Colours, px: [u8; 3]| (0..=255).any(|k| near(px, c.at(k as f32 / 255.0), 2));
    for (f, c) in [
        ("velocity_t000020s.png", Colours::Sequential),
        ("temperature_t000040s.png", Colours::Heat),
        ("smoke_t000040s.png", Colours::Smoke),
        ("visibility_t000040s.png", Colours::Visibility),
        ("co2_t000040s.png", Colours::Sequential),
    ] {
        let p = Picture::read(&dir.join(f));
        let area = p.count_on_slice(|_| true);
        let drawn = p.count_on_slice(|px| scale(c, px));
        println!("{f}: {drawn} of {area} plot pixels in the {c:?} scale");
        // 97-100 % measured: the velocity's and temperature's arrows cover the rest.
        assert!(
            drawn as f64 > 0.95 * area as f64,
            "{f}: the field fills the plot in its scale: {drawn} of {area} pixels"
        );
    }
    // Where the hot (yellow: Heat above about 0.6, not the white arrows) and the smoky (dark
    // grey) pixels lie across the plot.
    let spread =
        |f: &str, hit: &dyn Fn([u8; 3]) -> bool| Picture::read(&dir.join(f)).slice_columns(hit);
    let hot = spread("temperature_t000040s.png", &|[r, g, b]| {
        r >= 250 && g >= 150 && b < 200
    });
    let smoky = spread("smoke_t000040s.png", &|[r, g, b]| r.max(g).max(b) < 100);
    println!("hot pixels {hot:?}, smoky pixels {smoky:?} (count, first and last column)");
    for (what, (n, first, last)) in [("hot", hot), ("smoky", smoky)] {
        // Measured: 3324 hot pixels from 0.30 to 0.53, 4776 smoky from 0.25 to 0.50 (the
        // plume leans downwind of the band).
        assert!(n > 1500, "{what} pixels over the fire: {n}");
        assert!(
            first > 0.2 && last < 0.65,
            "{what} pixels from {first:.2} to {last:.2} of the width: over the band (0.23-0.39) \
             and just downwind of it, not elsewhere"
        );
    }
}

#[test]
fn built_in_paper_scenario_parses_and_checks() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper-5.1-air2d.toml"
    ))
    .unwrap();
    let v: toml::Value = toml::from_str(&text).unwrap();
    assert_eq!(v["name"].as_str(), Some("paper-5.1-air2d"));
    let s: AirScenario = v["air"]
        .clone()
        .try_into()
        .expect("the [air] table is an AirScenario");
    s.check("paper-5.1-air2d").expect("in range");
    assert_eq!((s.nx, s.ny, s.nz), (192, 1, 128));
}
