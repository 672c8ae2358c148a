//! Every sim validation case (`airattack_sim::validation::validation_cases()`, also run by
//! `airattack validate`): each judged check within its band.

use airattack_core::validate::Verdict;

#[test]
fn every_sim_validation_check_is_within_its_tolerance() {
    let mut failed = vec![];
    for case in airattack_sim::validation::validation_cases() {
        let out = (case.run)();
        println!("{}: {}", case.name, out.note);
        for c in out.checks {
            if c.verdict() == Verdict::Fail {
                failed.push(format!(
                    "{}: {} want {} got {} band {:?}",
                    case.name, c.quantity, c.want, c.got, c.band
                ));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}
