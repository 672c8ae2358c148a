//! Every validation case of the simulator (`airattack_sim::validation::validation_cases()`,
//! also run by `airattack validate`) runs and passes its checks; its notes are printed.

use airattack_core::validate::Verdict;

#[test]
fn every_sim_validation_case_passes() {
    let mut failed = Vec::new();
    for case in airattack_sim::validation::validation_cases() {
        let out = (case.run)();
        assert!(!out.checks.is_empty(), "{} has no checks", case.name);
        for c in &out.checks {
            let v = c.verdict();
            eprintln!(
                "{:24} {:80} want {:>10.4} got {:>10.4} tol {:?} {:?}",
                case.name, c.quantity, c.want, c.got, c.tol, v
            );
            if v == Verdict::Fail {
                failed.push(format!(
                    "{}: {} (want {}, got {}, tol {:?})",
                    case.name, c.quantity, c.want, c.got, c.tol
                ));
            }
        }
        eprintln!("{}: {}", case.name, out.note);
    }
    assert!(failed.is_empty(), "failed checks:\n{}", failed.join("\n"));
}
