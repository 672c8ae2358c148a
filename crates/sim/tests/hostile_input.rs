//! Input a hostile or careless user writes is refused before anything runs, with an error naming
//! the file, the field, the value and what is allowed: names that would be paths, duplicate
//! aircraft, tables that would be silently ignored (issue 18).

use airattack_sim::{Scenario, SimError};

const BASE: &str = r#"
name = "t"
[domain]
nx = 40
ny = 40
cell_m = 20.0
center_lat_deg = 28.6
center_lon_deg = 102.0
[fuel]
thickness_m = 15.0
load_kg_m2 = 3.0
moisture = 0.9
[[ignition]]
x_m = 400.0
y_m = 400.0
[[aircraft]]
name = "h"
airframe = "helicopter"
water_source_x_m = 300.0
water_source_y_m = 200.0
drop_times_s = [600.0]
[run]
duration_s = 900.0
"#;

fn checked(text: &str) -> Result<Scenario, SimError> {
    let s = Scenario::from_toml(text, "hostile.toml")?;
    s.check("hostile.toml")?;
    Ok(s)
}

fn refusal(text: &str) -> String {
    match checked(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_base_scenario_is_accepted() {
    checked(BASE).expect("the base scenario is valid");
}

#[test]
fn scenario_names_that_are_paths_or_too_long_are_refused() {
    let long = "x".repeat(300);
    for bad in [
        "/abs/dir",
        "../x",
        "a/b",
        "..",
        ".hidden",
        "",
        "na me",
        long.as_str(),
    ] {
        let text = BASE.replacen("name = \"t\"", &format!("name = {bad:?}"), 1);
        let e = refusal(&text);
        assert!(
            e.contains("hostile.toml") && e.contains("name") && e.contains("1 to 64 letters"),
            "{bad:?}: {e}"
        );
    }
}

#[test]
fn aircraft_names_that_are_paths_or_repeated_are_refused() {
    let text = BASE.replacen("name = \"h\"", "name = \"../../../evil\"", 1);
    let e = refusal(&text);
    assert!(e.contains("aircraft[0].name") && e.contains("evil"), "{e}");
    let twice = format!(
        "{BASE}\n[[aircraft]]\nname = \"h\"\nairframe = \"helicopter\"\nwater_source_x_m = 100.0\nwater_source_y_m = 100.0\ndrop_times_s = [700.0]\n"
    );
    // The [run] table must stay last in TOML for the array-of-tables to follow it.
    let twice =
        twice.replacen("[run]\nduration_s = 900.0\n", "", 1) + "[run]\nduration_s = 900.0\n";
    let e = refusal(&twice);
    assert!(
        e.contains("aircraft[1].name") && e.contains("no other aircraft"),
        "{e}"
    );
}

#[test]
fn tables_a_fire_run_would_ignore_are_refused() {
    let mut s = Scenario::from_toml(BASE, "hostile.toml").expect("parses");
    s.flight = Scenario::load("heli-drop").expect("built-in").flight;
    assert!(s.flight.is_some());
    let e = s
        .check("hostile.toml")
        .expect_err("a [flight] beside the fire")
        .to_string();
    assert!(
        e.contains("[flight]") && e.contains("one kind of run"),
        "{e}"
    );
    let no_air = BASE.replacen("[run]\n", "[run]\ntwin = \"constant_wind\"\n", 1);
    let e = refusal(&no_air);
    assert!(e.contains("run.twin") && e.contains("[atmosphere]"), "{e}");
}

#[test]
fn spotting_settings_out_of_range_or_of_the_wrong_type_are_refused_by_name() {
    let with = |fire: &str| format!("{BASE}[fire]\n{fire}\n");
    let e = refusal(&with("spot_embers_per_m2_s = -0.5"));
    assert!(
        e.contains("hostile.toml") && e.contains("fire.spot_embers_per_m2_s") && e.contains("-0.5"),
        "{e}"
    );
    for bad in ["seed = 1.5", "seed = -3", "seed = \"abc\""] {
        let e = refusal(&with(bad));
        assert!(
            e.contains("hostile.toml") && e.contains("seed"),
            "{bad}: {e}"
        );
    }
    let e = refusal(&with("spotting = 1"));
    assert!(e.contains("spotting"), "{e}");
    let s = checked(&with("seed = 42\nspotting = false")).expect("valid spotting settings");
    let p = s.fire.expect("[fire] given");
    assert_eq!((p.seed, p.spotting), (42, false));
}

#[test]
fn fields_every_steps_out_of_range_is_refused_by_name() {
    let e = refusal(&format!(
        "{BASE}[atmosphere]\nnz = 8\nfields_every_steps = 0\n"
    ));
    assert!(
        e.contains("hostile.toml")
            && e.contains("atmosphere.fields_every_steps")
            && e.contains('0'),
        "{e}"
    );
    let e = refusal(&format!(
        "{BASE}[atmosphere]\nnz = 8\nfields_every_steps = 2000000\n"
    ));
    assert!(e.contains("[1, 1000000]"), "{e}");
    assert!(checked(&format!(
        "{BASE}[atmosphere]\nnz = 8\nfields_every_steps = 25\n"
    ))
    .is_ok());
}
