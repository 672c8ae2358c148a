//! Every air validation case (`airattack_air::validation_cases()`, also run by `airattack
//! validate`) runs in `cargo test --release` and fails on any failed check, naming the case,
//! the check, its value and its band. One test per case, so the harness runs them side by side
//! and a failure names its case; a last test keeps the list complete.

use airattack_air::validation_cases;
use airattack_core::validate::Verdict;

/// Run the case `name` and fail on any failed check.
fn run_case(name: &str) {
    let case = validation_cases()
        .into_iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no validation case {name}"));
    let out = (case.run)();
    assert!(!out.checks.is_empty(), "{name}: no checks");
    let failed: Vec<String> = out
        .checks
        .iter()
        .filter(|c| c.verdict() == Verdict::Fail)
        .map(|c| {
            let [lo, hi] = c.band.unwrap_or_else(|| {
                let tol = c.tol.unwrap_or(f64::NAN);
                [c.want - tol, c.want + tol]
            });
            format!(
                "{name}: {}: got {:.6e}, outside [{lo:.6e}, {hi:.6e}] (reference {:.6e})",
                c.quantity, c.got, c.want
            )
        })
        .collect();
    assert!(
        failed.is_empty(),
        "{}\n{name} note: {}",
        failed.join("\n"),
        out.note
    );
}

/// One test per case (`fn name => "case name"`), and a test that the list is every case.
macro_rules! cases {
    ($($test:ident => $name:literal,)*) => {
        $(
            #[test]
            fn $test() {
                run_case($name);
            }
        )*

        #[test]
        fn every_validation_case_has_a_test_here() {
            let names: Vec<&str> = validation_cases().iter().map(|c| c.name).collect();
            assert_eq!(names, [$($name),*]);
        }
    };
}

cases! {
    isa_matches_the_standard_atmosphere_table => "air/isa",
    resting_air_stays_at_rest_and_the_paper_formulation_falls_freely => "air/rest",
    undisturbed_inflows_stay_steady => "air/inflow",
    the_projected_velocity_is_divergence_free => "air/divergence",
    elements_and_the_domain_gas_budget_are_conserved => "air/elements",
    heat_through_planes_above_a_source_equals_its_power => "air/heat-flux",
    bent_over_plume_rise_stays_on_its_bands_against_briggs => "air/briggs",
    fig9_combustion_follows_the_stoichiometry => "air/fig9-combustion",
    heskestad_plume_centreline_stays_on_its_bands => "air/heskestad",
    a_one_cell_jet_keeps_its_impulse_in_flux_form => "air/jet-impulse",
    a_strong_fire_at_large_steps_stays_finite_and_bounded => "air/strong-fire",
}
