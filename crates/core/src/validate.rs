//! Validation-case types. Every model crate exposes its check cases as [`Case`]s; the CLI's
//! `airattack validate` runs them and prints case, reference, result, tolerance and verdict.
//!
//! A check compares `got` with `want` by a two-sided tolerance, `(got - want).abs() <= tol`
//! (VALIDATION.md), or holds `got` within a band `[lo, hi]` that need not be centred on the
//! reference (where the model sits a known distance from an empirical correlation and the band
//! is drawn around what it achieves). A check without a tolerance is reported, not judged: the measured value is
//! shown beside its reference so a reader sees how far an empirical correlation is from the model.

use serde::Serialize;

/// One compared quantity.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// What is compared, with its unit, e.g. "head ROS at U10 = 20 km/h (m/min)".
    pub quantity: String,
    /// Reference value.
    pub want: f64,
    /// Model value.
    pub got: f64,
    /// Two-sided absolute tolerance; None for a reported-only row (or a banded one).
    pub tol: Option<f64>,
    /// The band `[lo, hi]` that `got` must lie in, when the row is judged by a band.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band: Option<[f64; 2]>,
}

impl Check {
    /// A judged check with an absolute tolerance.
    pub fn abs(quantity: impl Into<String>, want: f64, got: f64, tol: f64) -> Self {
        Self {
            quantity: quantity.into(),
            want,
            got,
            tol: Some(tol),
            band: None,
        }
    }

    /// A judged check with a relative tolerance (fraction of |want|).
    pub fn rel(quantity: impl Into<String>, want: f64, got: f64, rel: f64) -> Self {
        Self {
            quantity: quantity.into(),
            want,
            got,
            tol: Some(rel * want.abs()),
            band: None,
        }
    }

    /// A judged check whose value must lie in `[lo, hi]`, shown beside its reference `want`
    /// (a band not centred on the reference).
    pub fn within(quantity: impl Into<String>, want: f64, got: f64, lo: f64, hi: f64) -> Self {
        debug_assert!(lo <= hi, "band [{lo}, {hi}]");
        Self {
            quantity: quantity.into(),
            want,
            got,
            tol: None,
            band: Some([lo, hi]),
        }
    }

    /// A reported-only row.
    pub fn report(quantity: impl Into<String>, want: f64, got: f64) -> Self {
        Self {
            quantity: quantity.into(),
            want,
            got,
            tol: None,
            band: None,
        }
    }

    /// The verdict of this row.
    pub fn verdict(&self) -> Verdict {
        if let Some([lo, hi]) = self.band {
            return if self.got.is_finite() && self.got >= lo && self.got <= hi {
                Verdict::Pass
            } else {
                Verdict::Fail
            };
        }
        match self.tol {
            None => Verdict::Reported,
            Some(t) if self.got.is_finite() && (self.got - self.want).abs() <= t => Verdict::Pass,
            Some(_) => Verdict::Fail,
        }
    }
}

/// Outcome of a check row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// Within tolerance.
    Pass,
    /// Outside tolerance (or not finite).
    Fail,
    /// No tolerance: shown for information.
    Reported,
}

/// A validation case: a named experiment that yields one or more checks.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// Unique name, `group/case`, used by `airattack validate FILTER`.
    pub name: &'static str,
    /// The published reference, cited.
    pub reference: &'static str,
    /// Runs the experiment.
    pub run: fn() -> CaseOutcome,
}

/// What a case produced.
#[derive(Clone, Debug, Serialize)]
pub struct CaseOutcome {
    /// Checks, in order.
    pub checks: Vec<Check>,
    /// A note: the tolerance's reason, what the numbers mean.
    pub note: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerance_is_two_sided_and_nan_fails() {
        assert_eq!(Check::abs("x", 1.0, 1.05, 0.1).verdict(), Verdict::Pass);
        assert_eq!(Check::abs("x", 1.0, 0.85, 0.1).verdict(), Verdict::Fail);
        assert_eq!(Check::abs("x", 1.0, 1.15, 0.1).verdict(), Verdict::Fail);
        assert_eq!(Check::abs("x", 1.0, f64::NAN, 0.1).verdict(), Verdict::Fail);
        assert_eq!(Check::report("x", 1.0, 9.0).verdict(), Verdict::Reported);
    }
}
