//! Run the air model's validation cases whose name contains the first argument, printing each
//! check and the time taken: `cargo run --release -p airattack-air --example air_validate [FILTER]`.

fn main() {
    let filter = std::env::args().nth(1).unwrap_or_default();
    for case in airattack_air::validation_cases() {
        if !case.name.contains(&filter) {
            continue;
        }
        let t = std::time::Instant::now();
        let out = (case.run)();
        println!(
            "== {} ({:.2} s) -- {}",
            case.name,
            t.elapsed().as_secs_f64(),
            case.reference
        );
        for c in &out.checks {
            let tol = match (c.band, c.tol) {
                (Some([lo, hi]), _) => format!("[{lo:.3e}, {hi:.3e}]"),
                (None, Some(t)) => format!("+-{t:.3e}"),
                (None, None) => "report".to_string(),
            };
            println!(
                "  {:<60} want {:>12.6e} got {:>12.6e} {:<12} {:?}",
                c.quantity,
                c.want,
                c.got,
                tol,
                c.verdict()
            );
        }
        println!("  note: {}", out.note);
    }
}
