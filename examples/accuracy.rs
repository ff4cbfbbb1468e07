//! Run time against error for the Hertz impact of two spheres (issue 10): the rubber and steel
//! cases of VALIDATION.md §1, swept over the resolution (cells per radius), the contact
//! stiffness β, the timestep safety factor and the mode. Writes docs/accuracy.md (the table, the
//! Pareto front, the setting to choose for a 1 %, 2 % and 5 % target, the fitted error laws)
//! and docs/accuracy.svg (error against wall time).
//!
//! ```text
//! cargo run --release --example accuracy                 # the full sweep (~20 min on 2 cores)
//! cargo run --release --example accuracy -- --quick      # CI-sized: 5…10 cells per radius
//! cargo run --release --example accuracy -- --out DIR --max-cells 28
//! ```

use std::fmt::Write as _;
use std::path::PathBuf;

use acme::io::{Points, ScatterPlot};
use acme::prelude::*;
use acme::sim::analysis::accuracy::ErrorLaw;
use acme_validate::accuracy::{
    Case, Run, Setting, Summary, fit_laws, in_series, laws_as_rust, library_mismatches, pareto,
    pct, read_csv, series_beta, settings, summarise, sweep,
};
use clap::Parser;

#[derive(Parser)]
#[command(about = "Run time against error of the Hertz impact (writes docs/accuracy.md)")]
struct Args {
    /// CI-sized sweep: 5, 7 and 10 cells per radius, fewer variations.
    #[arg(long)]
    quick: bool,
    /// Where to write accuracy.md and accuracy.svg (default docs/, or nothing with --quick).
    #[arg(long)]
    out: Option<PathBuf>,
    /// The largest resolution of the sweep (cells per radius).
    #[arg(long, default_value_t = 40)]
    max_cells: usize,
    /// Write the report from a sweep's accuracy.csv instead of running it.
    #[arg(long)]
    from: Option<PathBuf>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let out = match (&args.out, args.quick) {
        (Some(dir), _) => Some(dir.clone()),
        (None, false) => Some(PathBuf::from("docs")),
        (None, true) => None,
    };
    let runs = if let Some(from) = &args.from {
        read_csv(from)?
    } else {
        let all: &[usize] = if args.quick {
            &[5, 7, 10]
        } else {
            &[5, 7, 10, 14, 20, 28, 40]
        };
        let keep = |list: &[usize]| -> Vec<usize> {
            list.iter()
                .copied()
                .filter(|&n| n <= args.max_cells)
                .collect()
        };
        let side: &[usize] = if args.quick { &[7] } else { &[10, 20] };
        let settings = settings(&keep(all), &keep(side));
        let csv_path = out.as_ref().map_or_else(
            || std::env::temp_dir().join("accuracy.csv"),
            |d| d.join("accuracy.csv"),
        );
        if let Some(parent) = csv_path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        sweep(&settings, &csv_path)?
    };
    let laws = fit_laws(&runs);
    for (case, law) in &laws {
        match law {
            Ok(law) => println!("{}: {law}", case.word()),
            Err(e) => println!("{}: no law ({e})", case.word()),
        }
    }
    println!("{}", library_line(&laws));
    let mismatches = library_mismatches(&laws);
    if !mismatches.is_empty() {
        println!(
            "the fitted laws as MEASURED's lines:\n{}",
            laws_as_rust(&laws)
        );
    }
    if let Some(dir) = out {
        std::fs::create_dir_all(&dir)?;
        write_report(&dir, &runs, &laws, args.quick)?;
        println!(
            "wrote {} and accuracy.svg",
            dir.join("accuracy.md").display()
        );
    }
    Ok(())
}

fn write_report(
    dir: &std::path::Path,
    runs: &[Run],
    laws: &[(Case, Result<ErrorLaw, String>)],
    quick: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let summaries = summarise(runs);
    let mut md = String::new();
    writeln!(
        md,
        "# Accuracy against run time\n\nWritten by `cargo run --release --example accuracy{}` \
         (examples/accuracy.rs) from the sweep it ran (its runs are in accuracy.csv beside \
         this page; `-- --from docs/accuracy.csv` writes the page again without running); do \
         not edit by hand.\n\nThe Hertz impact of two identical spheres at 1 m/s \
         (VALIDATION.md §1: rubber R = 5 cm, E = 10 MPa, ρ = 1100 kg/m³; steel R = 12.5 mm, \
         E = 210 GPa, ρ = 7850 kg/m³; the lattice's ν = 1/4 in Hertz's formulas), elastic, \
         against Hertz's t_c, F_max and δ_max; 1 − e is the energy left in vibration. Each \
         setting is run with the sphere centres on a lattice site (2n + 1 cells across) and \
         on a cell corner (2n). A modern run starts with the exact surfaces half of Hertz's \
         approach apart (at most half a cell), a classic one half a cell apart. Wall and CPU \
         time are the whole run (rasterising, building, stepping) on the machine that wrote \
         this page, with the default thread count; CPU time sums the process's threads and \
         is the cost below (the machine is shared, so wall time carries other work's load).\n\n\
         Settings: n cells per radius, β the contact stiffness (κ = β·E/l), s the timestep \
         safety factor (t = s·2/ω_max), classic the thesis's bumper contact on its 6-stencil \
         (stepped with velocity Verlet at the stable step; VALIDATION.md §1.5).\n",
        if quick { " -- --quick" } else { "" }
    )?;
    writeln!(md, "![error against CPU time](accuracy.svg)\n")?;
    writeln!(md, "## The sweep\n")?;
    writeln!(
        md,
        "| material | setting | centre on | particles | steps | wall (s) | CPU (s) | t_c | \
         F_max | δ_max | 1 − e |\n|---|---|---|---|---|---|---|---|---|---|---|"
    )?;
    for r in runs {
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.2} | {:.2} | {} | {} | {} | {} |",
            r.setting.case.word(),
            r.setting.label(),
            r.align.word(),
            r.particles,
            r.steps,
            r.wall,
            r.cpu,
            pct(r.errors[0]),
            pct(r.errors[1]),
            pct(r.errors[2]),
            r.failure
                .as_deref()
                .map_or_else(|| format!("{:.4}", r.errors[3]), |f| format!("failed: {f}"))
        )?;
    }
    writeln!(
        md,
        "\n## The Pareto front\n\nA setting's cost is its mean CPU time over the two \
         alignments, its error the worse alignment's larger |error| of t_c and F_max. On the \
         front no other setting is both cheaper and more accurate.\n"
    )?;
    for case in Case::ALL {
        let items: Vec<String> = pareto(&summaries, case)
            .iter()
            .map(|&i| {
                let s = &summaries[i];
                format!(
                    "{} ({:.2} s, {:.1} %)",
                    s.setting.label(),
                    s.cpu,
                    100.0 * s.error()
                )
            })
            .collect();
        writeln!(md, "- **{}:** {}.", case.word(), items.join(" → "))?;
    }
    writeln!(
        md,
        "\n## The setting to choose\n\nThe cheapest measured modern setting whose worse \
         alignment meets the target on the quantity (t_c, F_max, δ_max, or all three), with \
         its CPU time. (Classic runs are left out: their contact is the thesis's documented \
         staircase defect, and a quantity they happen to meet comes with t_c off by 70–90 %.)\n\n| material | target | t_c | F_max | δ_max | all three |\n|---|---|---|---|---|---|"
    )?;
    for case in Case::ALL {
        for target in [0.01, 0.02, 0.05] {
            let pick = |q: &dyn Fn(&Summary) -> f64| {
                summaries
                    .iter()
                    .filter(|s| {
                        s.setting.case == case && s.setting.mode == Mode::Modern && q(s) <= target
                    })
                    .min_by(|a, b| a.cpu.total_cmp(&b.cpu))
                    .map_or_else(
                        || "not reached".to_owned(),
                        |s| format!("{} ({:.2} s)", s.setting.label(), s.cpu),
                    )
            };
            writeln!(
                md,
                "| {} | {:.0} % | {} | {} | {} | {} |",
                case.word(),
                100.0 * target,
                pick(&|s| s.worst[0]),
                pick(&|s| s.worst[1]),
                pick(&|s| s.worst[2]),
                pick(&|s| s.worst[0].max(s.worst[1]).max(s.worst[2])),
            )?;
        }
    }
    writeln!(
        md,
        "\n## The error laws\n\nFitted to the resolution series (modern, β = {}, safety \
         0.5: the default configuration when the sweep ran), both alignments, as an upper bound: |error| ≤ C·(a/l)^(−p), a the Hertz \
         contact radius, l the cell size, at the case's contact strain a/R* \
         (`acme::sim::analysis::accuracy::ErrorLaw::fit`). `ErrorModel::measured()` carries \
         these laws and picks a resolution from them (`ErrorModel::resolution_for`, below).\n",
        series_beta(runs)
    )?;
    for (case, law) in laws {
        match law {
            Ok(law) => writeln!(md, "- {}: {law}", case.word())?,
            Err(e) => writeln!(md, "- {}: no law ({e})", case.word())?,
        }
    }
    writeln!(md, "\n{}", library_line(laws))?;
    md.push_str(API_SECTION);
    std::fs::write(dir.join("accuracy.md"), md)?;
    write_plot(&dir.join("accuracy.svg"), &summaries, series_beta(runs))?;
    Ok(())
}

/// How to use the laws, the page's last section.
const API_SECTION: &str = r#"
## What the sweep says about β and the step

- **β.** In the resolved regime (rubber, a/l ≥ 1.6 from 10 cells per radius) β = 2 halves the
  error for about 5 % more steps, and is on the Pareto front at 10 and 20 cells per radius. In
  the under-resolved regime (steel, a/l ≤ 1.3 at every resolution here, where the lattice is
  stiff rather than soft) it makes the site alignment worse. The default stays β = 1 for a
  reason outside this page: at β = 2 a rubber disc resting on the floor with friction keeps
  vibrating (docs/contact.md §5). Choose `ContactModel::Surface { beta: 2.0 }` for an impact
  study in the resolved regime; the laws below are β = 1's.
- **The safety factor.** At 0.9 the errors are those at 0.5 to the printed digit, for 55–60 %
  of the CPU time: the step's own error is negligible here beside the lattice's. Only this case
  was measured at 0.9; the default stays 0.5.
## The grid from an accuracy target

`ErrorModel::resolution_for` turns a tolerance on a named quantity into cells per radius for
an impact of given materials, sizes and speed (the thesis's future work): it computes Hertz's
contact radius a and strain a/R*, takes the law at that strain (between the measured strains
ln C and p are interpolated linearly in ln(a/R*); outside them the nearest law is used and the
choice says it extrapolates), and returns the coarsest whole number of cells per radius whose
bound is within the tolerance, with the bound it expects.

```rust
use acme::sim::analysis::accuracy::{AccuracyTarget, ErrorModel, ImpactQuantity};
use acme::sim::analysis::{ElasticSphere, HertzReference};

let rubber = ElasticSphere { radius: 0.05, young_modulus: 10e6, poisson: 0.25, density: 1100.0 };
let hertz = HertzReference::identical_spheres(&rubber, 0.3)?;
let target = AccuracyTarget::new(ImpactQuantity::ContactDuration, 0.05)?;
let choice = ErrorModel::measured().resolution_for(&target, &hertz, rubber.radius)?;
println!("{choice}"); // cells per radius, cell size, a/l, a/R*, the expected bound
# Ok::<(), acme::sim::analysis::AnalysisError>(())
```

The laws bound the worse of the two alignments, so a choice is conservative for either. They
were measured for two identical spheres in the default configuration; for another pair use the
smaller sphere's radius, and treat any other scene as an estimate. tests/accuracy.rs checks a
case outside the sweep (rubber at 0.3 m/s, a/R* = 0.196): the chosen resolution meets 20 % on
t_c and F_max at both alignments, and 10 % and 5 % in its ignored release version.
"#;

/// Whether the library carries this sweep's laws, in a sentence.
fn library_line(laws: &[(Case, Result<ErrorLaw, String>)]) -> String {
    let mismatches = library_mismatches(laws);
    if mismatches.is_empty() {
        "`ErrorModel::measured()` carries these laws (tests/accuracy.rs checks it against \
         accuracy.csv)."
            .into()
    } else {
        format!(
            "`ErrorModel::measured()` differs from this sweep for {}: update `MEASURED` in \
             crates/acme-sim/src/analysis/accuracy.rs if this sweep is the new reference.",
            mismatches.join(", ")
        )
    }
}

/// Error against CPU time, log–log: each material's resolution sweep joined, its variations
/// and its classic runs as points.
fn write_plot(
    path: &std::path::Path,
    summaries: &[Summary],
    beta: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut plot = ScatterPlot::new(
        "Hertz impact: error against run time",
        "CPU time (s)",
        "worse |error| of t_c and F_max (%)",
    )
    .log_x()
    .log_y();
    for case in Case::ALL {
        let material = case.word();
        let pick = |f: &dyn Fn(&Setting) -> bool| -> Vec<(f64, f64)> {
            let mut pts: Vec<(f64, f64)> = summaries
                .iter()
                .filter(|s| s.setting.case == case && f(&s.setting))
                .filter(|s| s.error().is_finite() && s.error() > 0.0 && s.cpu > 0.0)
                .map(|s| (s.cpu, 100.0 * s.error()))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            pts
        };
        let sweep = pick(&|s| in_series(s, beta));
        let varied = pick(&|s| s.mode == Mode::Modern && !in_series(s, beta));
        let classic = pick(&|s| s.mode == Mode::Classic);
        plot = plot.with(
            Points::new(format!("{material}: n = 5…40, β = {beta}, s = 0.5"), sweep).joined(),
        );
        if !varied.is_empty() {
            plot = plot.with(Points::new(
                format!("{material}: other β or s = 0.25, 0.9"),
                varied,
            ));
        }
        if !classic.is_empty() {
            plot = plot.with(Points::new(format!("{material}: classic"), classic));
        }
    }
    plot.write_svg(path, 900, 600)?;
    Ok(())
}
