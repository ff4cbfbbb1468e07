//! # acme-validate
//!
//! The validation cases of acme: each runs a scene or a lattice computation and compares one
//! measured number with an analytic or published reference value (VALIDATION.md), with the
//! tolerance stated in the case. The [`runner`] (`cargo run --release -p acme-validate`, or
//! `cargo run --release --example validate`) runs every case at [`Size::Full`] and prints one
//! line per case:
//!
//! ```text
//! VALIDATE <case> <classic|modern> measured=<x> reference=<y> tol=<t> <PASS|FAIL|EXPECTED-FAIL>
//! ```
//!
//! and writes the table to `docs/validation.md`. The test suite runs each case at
//! [`Size::Fast`].
//!
//! ```
//! use acme_validate::{CaseResult, Check, Status};
//! use acme_core::Mode;
//!
//! let r = CaseResult::new("example", Mode::Modern, 1.004, 1.0, Check::Relative(0.01));
//! assert_eq!(r.status, Status::Pass);
//! assert!(r.line().starts_with("VALIDATE example modern measured="));
//! ```

use acme_core::Mode;

pub mod accuracy;
pub mod damping;
pub mod dynamics;
mod error;
pub mod fracture;
pub mod fracture_energy;
pub mod friction;
pub mod hertz;
pub mod kalthoff;
pub mod lattice;
pub mod runner;
pub mod statics;
pub mod tunnel;

pub use error::{Fallible, ValidateError};

/// How large a case runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Size {
    /// A reduced version for the test suite (seconds in the dev profile).
    Fast,
    /// The full case of the validation runner (release build).
    Full,
}

/// The outcome of a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Within tolerance.
    Pass,
    /// Outside tolerance.
    Fail,
    /// Outside tolerance, as the documented classic defect the case is meant to show.
    ExpectedFail,
}

impl Status {
    /// The runner's word.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Status::Pass => "PASS",
            Status::Fail => "FAIL",
            Status::ExpectedFail => "EXPECTED-FAIL",
        }
    }
}

/// How a measured value is compared with its reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Check {
    /// |measured/reference − 1| ≤ tol.
    Relative(f64),
    /// |measured − reference| ≤ tol.
    Absolute(f64),
    /// measured ≤ reference (a bound; `tol` printed is the reference).
    AtMost,
    /// measured within `[lo, hi]` (printed tol is half the width).
    Range(f64, f64),
}

impl Check {
    /// Whether `measured` meets the check against `reference`.
    #[must_use]
    pub fn passes(self, measured: f64, reference: f64) -> bool {
        if !measured.is_finite() {
            return false;
        }
        match self {
            Check::Relative(t) => (measured / reference - 1.0).abs() <= t,
            Check::Absolute(t) => (measured - reference).abs() <= t,
            Check::AtMost => measured <= reference,
            Check::Range(lo, hi) => (lo..=hi).contains(&measured),
        }
    }

    /// The tolerance as printed.
    #[must_use]
    pub fn tol(self) -> String {
        match self {
            Check::Relative(t) => format!("{t}rel"),
            Check::Absolute(t) => format!("{t:e}"),
            Check::AtMost => "max".into(),
            Check::Range(lo, hi) => format!("[{lo},{hi}]"),
        }
    }
}

/// One line of the validation table.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// Case name, exactly as the issue lists it.
    pub case: String,
    /// Classic or modern.
    pub mode: Mode,
    /// What was measured.
    pub measured: f64,
    /// The reference value.
    pub reference: f64,
    /// How they are compared.
    pub check: Check,
    /// The outcome.
    pub status: Status,
    /// A short note for the docs table (what was measured, how).
    pub note: String,
}

impl CaseResult {
    /// A result whose status follows from the check (PASS or FAIL).
    #[must_use]
    pub fn new(case: &str, mode: Mode, measured: f64, reference: f64, check: Check) -> Self {
        let status = if check.passes(measured, reference) {
            Status::Pass
        } else {
            Status::Fail
        };
        Self {
            case: case.into(),
            mode,
            measured,
            reference,
            check,
            status,
            note: String::new(),
        }
    }

    /// A result for a documented defect: the check is expected to fail, and a failure is
    /// reported as EXPECTED-FAIL. If it passes, that is reported as PASS (the defect did not
    /// show, which the docs must then explain).
    #[must_use]
    pub fn expected_fail(
        case: &str,
        mode: Mode,
        measured: f64,
        reference: f64,
        check: Check,
    ) -> Self {
        let mut r = Self::new(case, mode, measured, reference, check);
        if r.status == Status::Fail {
            r.status = Status::ExpectedFail;
        }
        r
    }

    /// Adds a note.
    #[must_use]
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// The runner's line.
    #[must_use]
    pub fn line(&self) -> String {
        format!(
            "VALIDATE {} {} measured={} reference={} tol={} {}",
            self.case,
            mode_word(self.mode),
            fmt(self.measured),
            fmt(self.reference),
            self.check.tol(),
            self.status.word()
        )
    }
}

/// "classic" or "modern".
#[must_use]
pub fn mode_word(mode: Mode) -> &'static str {
    match mode {
        Mode::Classic => "classic",
        Mode::Modern => "modern",
    }
}

fn fmt(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}

/// The markdown table of results, for docs/validation.md.
#[must_use]
pub fn markdown_table(results: &[CaseResult]) -> String {
    let mut s = String::from(
        "| case | mode | measured | reference | tol | status | note |\n|---|---|---|---|---|---|---|\n",
    );
    for r in results {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            r.case,
            mode_word(r.mode),
            fmt(r.measured),
            fmt(r.reference),
            r.check.tol(),
            r.status.word(),
            r.note.replace('|', "\\|")
        ));
    }
    s
}
