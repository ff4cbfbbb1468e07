//! The validation runner: every case at full size, one line each, a summary, and the table in
//! docs/validation.md (VALIDATION.md has the reference values).
//!
//! ```text
//! cargo run --release -p acme-validate -- [--only GROUP[,GROUP…]] [--fast] [--out FILE]
//! cargo run --release --example validate -- [the same flags]
//! ```
//!
//! Each line reads
//! `VALIDATE <case> <classic|modern> measured=<x> reference=<y> tol=<t> <PASS|FAIL|EXPECTED-FAIL>`;
//! the last line is `N passed, M failed, K expected-fail`. `--only` runs the named groups
//! ([`groups`]); `--fast` runs the test suite's reduced sizes and writes no docs unless
//! `--out` is given. The exit status is 1 when a case FAILs (after the docs are written).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use crate::{CaseResult, Fallible, Size, Status, ValidateError, markdown_table};

/// What a group hands back: its lines, and markdown sections for the docs (convergence
/// tables).
type Group = fn(Size) -> (Vec<CaseResult>, Vec<String>);

/// Every group, in the order of the table: one module of acme-validate each.
const TABLE: [(&str, Group); 7] = [
    ("lattice", crate::lattice::cases),
    ("dynamics", crate::dynamics::cases),
    ("damping", crate::damping::cases),
    ("hertz", crate::hertz::group),
    ("fracture", |size| {
        (crate::fracture::cases(size), Vec::new())
    }),
    ("friction", |size| {
        (crate::friction::cases(size), Vec::new())
    }),
    ("tunnel", |size| (crate::tunnel::cases(size), Vec::new())),
];

/// The groups' names, in the order they run: `lattice`, `dynamics`, `damping`, `hertz`,
/// `fracture`, `friction`, `tunnel`.
pub fn groups() -> impl Iterator<Item = &'static str> {
    TABLE.iter().map(|(name, _)| *name)
}

/// What the runner is asked to do.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// The groups to run; `None` runs all of [`groups`].
    pub only: Option<Vec<String>>,
    /// Full (the runner's default) or the test suite's fast sizes.
    pub size: Size,
    /// Where to write the docs page; `None` writes docs/validation.md at full size and
    /// nothing in the fast version.
    pub out: Option<PathBuf>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            only: None,
            size: Size::Full,
            out: None,
        }
    }
}

/// A parsed command line.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Run the cases.
    Run(RunOptions),
    /// Print the usage and stop.
    Help,
}

/// The usage line and the group names.
#[must_use]
pub fn usage() -> String {
    format!(
        "validate [--only GROUP[,GROUP…]] [--fast] [--out FILE]\ngroups: {}",
        groups().collect::<Vec<_>>().join(", ")
    )
}

/// Parses the arguments after the program name.
///
/// # Errors
/// [`ValidateError::Usage`] for an unknown argument, a flag without its value, or a group
/// that does not exist.
pub fn parse_args(args: impl IntoIterator<Item = String>) -> Fallible<Command> {
    let mut options = RunOptions::default();
    let mut it = args.into_iter();
    let usage = |what: &str| ValidateError::Usage(what.into());
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--only" => {
                let list = it
                    .next()
                    .ok_or_else(|| usage("--only needs a group list"))?;
                let names: Vec<String> = list.split(',').map(str::to_owned).collect();
                if let Some(bad) = names.iter().find(|n| !groups().any(|g| g == n.as_str())) {
                    return Err(usage(&format!("no group named {bad}")));
                }
                options.only = Some(names);
            }
            "--fast" => options.size = Size::Fast,
            "--out" => {
                options.out = Some(PathBuf::from(
                    it.next().ok_or_else(|| usage("--out needs a file"))?,
                ));
            }
            "-h" | "--help" => return Ok(Command::Help),
            other => return Err(usage(&format!("unknown argument {other}"))),
        }
    }
    Ok(Command::Run(options))
}

/// What a run found.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Every line, in the order printed.
    pub results: Vec<CaseResult>,
    /// Cases that passed.
    pub passed: usize,
    /// Cases that failed.
    pub failed: usize,
    /// Documented defects that showed.
    pub expected_fail: usize,
    /// The docs page written, if any.
    pub wrote: Option<PathBuf>,
}

/// Runs the groups of `options`: prints each line as it comes and the summary line to
/// stdout, the groups' timings to stderr, and writes the docs page.
///
/// # Errors
/// [`ValidateError::Write`] when the docs page cannot be written. A case that cannot run is
/// a FAIL line, not an error.
pub fn run(options: &RunOptions) -> Fallible<Summary> {
    let start = Instant::now();
    let mut results = Vec::new();
    let mut sections = Vec::new();
    let mut timings = Vec::new();
    for (name, group) in TABLE {
        if options
            .only
            .as_ref()
            .is_some_and(|o| !o.iter().any(|n| n == name))
        {
            continue;
        }
        let t = Instant::now();
        let (lines, docs) = group(options.size);
        for r in &lines {
            println!("{}", r.line());
        }
        let secs = t.elapsed().as_secs_f64();
        eprintln!("  [{name} group: {} cases, {secs:.1} s]", lines.len());
        timings.push((name, secs));
        results.extend(lines);
        sections.extend(docs);
    }
    let count = |s: Status| results.iter().filter(|r| r.status == s).count();
    let (passed, failed, expected_fail) = (
        count(Status::Pass),
        count(Status::Fail),
        count(Status::ExpectedFail),
    );
    let summary = format!("{passed} passed, {failed} failed, {expected_fail} expected-fail");
    println!("{summary}");

    let out = options.out.clone().or_else(|| {
        (options.size == Size::Full)
            .then(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/validation.md"))
    });
    if let Some(path) = &out {
        let doc = document(
            &results,
            &sections,
            &summary,
            &timings,
            options.only.is_some(),
            start,
        );
        std::fs::write(path, doc).map_err(|source| ValidateError::Write {
            path: path.clone(),
            source,
        })?;
        eprintln!("  wrote {}", path.display());
    }
    Ok(Summary {
        results,
        passed,
        failed,
        expected_fail,
        wrote: out,
    })
}

/// The whole program on `args` (without the program name): exit status 1 when a case
/// FAILs, for a bad command line, or for a docs page that cannot be written.
#[must_use]
pub fn main(args: impl IntoIterator<Item = String>) -> ExitCode {
    let outcome = parse_args(args).and_then(|command| match command {
        Command::Help => {
            println!("{}", usage());
            Ok(ExitCode::SUCCESS)
        }
        Command::Run(options) => run(&options).map(|s| {
            if s.failed > 0 {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            }
        }),
    });
    outcome.unwrap_or_else(|e| {
        eprintln!("validate: {e}");
        ExitCode::FAILURE
    })
}

/// docs/validation.md: how it was made, the summary, the table, then the groups' sections.
fn document(
    results: &[CaseResult],
    sections: &[String],
    summary: &str,
    timings: &[(&str, f64)],
    selection: bool,
    start: Instant,
) -> String {
    let mut d = String::from(
        "# Validation results\n\n\
         Written by `cargo run --release --example validate` or `cargo run --release -p \
         acme-validate` (crates/acme-validate/src/runner.rs); do not edit by hand. Each case \
         compares one measured number with the analytic or published reference of \
         VALIDATION.md (design docs), with the tolerance stated in the case's code \
         (crates/acme-validate). EXPECTED-FAIL marks a documented defect of the thesis's model \
         that a classic-mode case is meant to show; FAIL is a case that does not meet its \
         tolerance and stays in the table.\n\n",
    );
    let _ = writeln!(d, "**{summary}**\n");
    let groups: Vec<String> = timings
        .iter()
        .map(|(g, s)| format!("{g} ({s:.0} s)"))
        .collect();
    let _ = writeln!(
        d,
        "Groups run: {}{}; total {:.0} s.\n",
        groups.join(", "),
        if selection { " (a selection)" } else { "" },
        start.elapsed().as_secs_f64()
    );
    d.push_str(&markdown_table(results));
    for s in sections {
        d.push('\n');
        d.push_str(s.trim_end());
        d.push('\n');
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_owned).collect()
    }

    #[test]
    fn command_line_is_parsed_and_bad_flags_named() {
        let Command::Run(o) = parse_args(args("--only hertz,lattice --fast --out x.md")).unwrap()
        else {
            panic!("not a run");
        };
        assert_eq!(o.only, Some(vec!["hertz".into(), "lattice".into()]));
        assert_eq!((o.size, o.out), (Size::Fast, Some(PathBuf::from("x.md"))));
        assert_eq!(parse_args(args("--help")).unwrap(), Command::Help);
        for (bad, why) in [
            ("--only nothing", "no group named nothing"),
            ("--only", "--only needs a group list"),
            ("--out", "--out needs a file"),
            ("--slow", "unknown argument --slow"),
        ] {
            match parse_args(args(bad)) {
                Err(ValidateError::Usage(w)) => assert_eq!(w, why),
                other => panic!("{bad}: {other:?}"),
            }
        }
    }
}
