//! The full built-in paper 5.1 air run (Figs. 9-10: the plume above a burning band in 2-D), with
//! its key figures printed: `cargo run --release -p airattack-sim --example paper_5_1_air2d
//! [OUT]`. The pictures, time series and summary go to OUT (default: the temporary folder's
//! `aa-paper-5.1`). The same run as `airattack run paper-5.1-air2d`, without the command line.

use airattack_sim::run::air as air_run;
use airattack_sim::scenario::air::AirScenario;
use airattack_sim::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let out = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("aa-paper-5.1"));
    match run(&out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(out: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    let s = Scenario::load("paper-5.1-air2d")?;
    let air: AirScenario = s.air.ok_or("paper-5.1-air2d has no [air] table")?;
    let t = std::time::Instant::now();
    let mut shown = 0;
    let summary = air_run::run(&air, out, &mut |f| {
        let pct = (f * 10.0) as i32 * 10;
        if pct > shown {
            shown = pct;
            eprint!("\r{pct:3} %");
        }
    })?;
    eprintln!();
    let f = |k: &str| summary[k].as_f64().unwrap_or(f64::NAN);
    println!(
        "paper 5.1 (2-D air over a burning band), {} x {} x {} cells, {} steps in {:.1} s",
        air.nx,
        air.ny,
        air.nz,
        summary["steps"],
        t.elapsed().as_secs_f64()
    );
    println!("  largest speed           {:10.3} m/s", f("max_speed_mps"));
    println!(
        "  largest temperature     {:10.1} K",
        f("max_temperature_k")
    );
    println!("  least visibility        {:10.1} m", f("min_visibility_m"));
    println!(
        "  fuel carbon burnt       {:10.4e} mol",
        f("fuel_carbon_burnt_mol")
    );
    println!(
        "  carbon budget residual  {:10.3e} mol ({:.1e} of the carbon burnt)",
        f("carbon_budget_residual_mol"),
        f("carbon_budget_residual_mol") / f("fuel_carbon_burnt_mol")
    );
    println!("  heat added              {:10.4e} J", f("heat_added_j"));
    println!(
        "  projection: largest divergence {:.3e}, mean PCG iterations {:.1}",
        summary["projection"]["max_divergence"]
            .as_f64()
            .unwrap_or(f64::NAN),
        summary["projection"]["mean_pcg_iterations"]
            .as_f64()
            .unwrap_or(f64::NAN)
    );
    println!("  final gas (mol): {}", summary["final_gas_mol"]);
    println!("outputs in {}", out.display());
    Ok(())
}
