//! The validation runner: every case of acme-validate at full size, one line each, a summary,
//! and the table in docs/validation.md (VALIDATION.md has the reference values).
//!
//! ```text
//! cargo run --release --example validate -- [--only GROUP[,GROUP…]] [--fast] [--out FILE]
//! ```
//!
//! Each line reads
//! `VALIDATE <case> <classic|modern> measured=<x> reference=<y> tol=<t> <PASS|FAIL|EXPECTED-FAIL>`;
//! the last line is `N passed, M failed, K expected-fail`. `--only` runs the named groups
//! (see [`groups`]); `--fast` runs the test suite's reduced sizes and writes no docs unless
//! `--out` is given. The exit status is 1 when a case FAILs (after the docs are written).

use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use acme_validate::{CaseResult, Size, Status, markdown_table};

/// What a group hands back: its lines, and markdown sections for the docs (convergence
/// tables). A group returns either `Vec<CaseResult>` or `(Vec<CaseResult>, Vec<String>)`.
struct Outcome {
    results: Vec<CaseResult>,
    sections: Vec<String>,
}

impl From<Vec<CaseResult>> for Outcome {
    fn from(results: Vec<CaseResult>) -> Self {
        Self {
            results,
            sections: Vec::new(),
        }
    }
}

impl From<(Vec<CaseResult>, Vec<String>)> for Outcome {
    fn from((results, sections): (Vec<CaseResult>, Vec<String>)) -> Self {
        Self { results, sections }
    }
}

/// A named group of cases: one module of acme-validate.
struct Group {
    name: &'static str,
    run: Box<dyn Fn(Size) -> Outcome>,
}

fn group<O: Into<Outcome> + 'static>(name: &'static str, run: fn(Size) -> O) -> Group {
    Group {
        name,
        run: Box::new(move |size| run(size).into()),
    }
}

/// Every group, in the order of the table: one line per group.
fn groups() -> Vec<Group> {
    vec![
        group("lattice", acme_validate::lattice::cases),
        group("dynamics", acme_validate::dynamics::cases),
        group("damping", acme_validate::damping::cases),
        group("hertz", acme_validate::hertz::group),
        group("fracture", acme_validate::fracture::cases),
    ]
}

struct Args {
    only: Option<Vec<String>>,
    size: Size,
    out: Option<PathBuf>,
}

fn parse_args() -> Result<Args, Box<dyn Error>> {
    let mut args = Args {
        only: None,
        size: Size::Full,
        out: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--only" => {
                let list = it.next().ok_or("--only needs a group list")?;
                args.only = Some(list.split(',').map(str::to_owned).collect());
            }
            "--fast" => args.size = Size::Fast,
            "--out" => args.out = Some(PathBuf::from(it.next().ok_or("--out needs a file")?)),
            "-h" | "--help" => {
                let names: Vec<&str> = groups().iter().map(|g| g.name).collect();
                println!(
                    "validate [--only GROUP[,GROUP…]] [--fast] [--out FILE]\ngroups: {}",
                    names.join(", ")
                );
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    Ok(args)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = parse_args()?;
    let all = groups();
    if let Some(only) = &args.only {
        for name in only {
            if !all.iter().any(|g| g.name == name) {
                return Err(format!("no group named {name}").into());
            }
        }
    }
    let start = Instant::now();
    let mut results = Vec::new();
    let mut sections = Vec::new();
    let mut timings = Vec::new();
    for g in &all {
        if args
            .only
            .as_ref()
            .is_some_and(|o| !o.iter().any(|n| n == g.name))
        {
            continue;
        }
        let t = Instant::now();
        let outcome = (g.run)(args.size);
        for r in &outcome.results {
            println!("{}", r.line());
        }
        let secs = t.elapsed().as_secs_f64();
        eprintln!(
            "  [{} group: {} cases, {secs:.1} s]",
            g.name,
            outcome.results.len()
        );
        timings.push((g.name, secs));
        results.extend(outcome.results);
        sections.extend(outcome.sections);
    }
    let count = |s: Status| results.iter().filter(|r| r.status == s).count();
    let (passed, failed, expected) = (
        count(Status::Pass),
        count(Status::Fail),
        count(Status::ExpectedFail),
    );
    let summary = format!("{passed} passed, {failed} failed, {expected} expected-fail");
    println!("{summary}");

    let out = args.out.or_else(|| {
        (args.size == Size::Full)
            .then(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/validation.md"))
    });
    if let Some(path) = out {
        let doc = document(&results, &sections, &summary, &timings, &args.only, start);
        std::fs::write(&path, doc)?;
        eprintln!("  wrote {}", path.display());
    }
    if failed > 0 {
        std::process::exit(1);
    }
    Ok(())
}

/// docs/validation.md: how it was made, the summary, the table, then the groups' sections.
fn document(
    results: &[CaseResult],
    sections: &[String],
    summary: &str,
    timings: &[(&str, f64)],
    only: &Option<Vec<String>>,
    start: Instant,
) -> String {
    let mut d = String::from(
        "# Validation results\n\n\
         Written by `cargo run --release --example validate` (examples/validate.rs); do not edit \
         by hand. Each case compares one measured number with the analytic or published \
         reference of VALIDATION.md (design docs), with the tolerance stated in the case's code \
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
        if only.is_some() { " (a selection)" } else { "" },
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
