//! Air-only runs through `air_run::run`: a small 2-D scenario writes its summary, time series and
//! pictures, and the built-in paper 5.1 scenario parses and passes its checks.

use airattack_sim::run::air as air_run;
use airattack_sim::scenario::air::AirScenario;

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
    let dir = std::env::temp_dir().join(format!("aa-air-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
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
    std::fs::remove_dir_all(&dir).unwrap();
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

/// The full built-in paper 5.1 run (minutes in a test build): `cargo test -p airattack-sim --test
/// air_run -- --ignored`; outputs go to $AIR_OUT or the temporary folder.
#[test]
#[ignore]
fn paper_scenario_full_run() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper-5.1-air2d.toml"
    ))
    .unwrap();
    let v: toml::Value = toml::from_str(&text).unwrap();
    let s: AirScenario = v["air"].clone().try_into().unwrap();
    let dir = std::env::var("AIR_OUT")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|_| std::env::temp_dir().join("aa-paper-5.1"));
    let summary = air_run::run(&s, &dir, &mut |_| {}).expect("runs");
    println!("{}", serde_json::to_string_pretty(&summary).unwrap());
}
