//! Run time against error of the Hertz impact (issue 10): the sweep behind
//! `cargo run --release --example accuracy` and docs/accuracy.md. Each [`Setting`] (case,
//! cells per radius, contact stiffness β, timestep safety factor, mode) is run with the sphere
//! centres on a lattice site and on a cell corner ([`run`]); the runs are kept as CSV
//! ([`CSV_HEADER`], [`Run::csv_line`], [`read_csv`]) so the report can be written again
//! without running, summarised per setting ([`summarise`]), put on a Pareto front
//! ([`pareto`]) and fitted with the error laws of [`acme_sim::analysis::accuracy`]
//! ([`fit_laws`]).
//!
//! ```no_run
//! use acme_validate::accuracy::{base, fit_laws, run};
//! use acme_validate::accuracy::Case;
//! use acme_validate::hertz::Align;
//!
//! let runs: Vec<_> = [5, 7, 10]
//!     .iter()
//!     .flat_map(|&n| [Align::Site, Align::Corner].map(|a| run(base(Case::Rubber, n), a)))
//!     .collect();
//! for (case, law) in fit_laws(&runs) {
//!     println!("{}: {law:?}", case.word());
//! }
//! ```

use std::path::Path;
use std::time::Instant;

use acme_core::Mode;
use acme_sim::analysis::accuracy::{ErrorLaw, ErrorModel, ImpactQuantity, Observation};
use acme_sim::{ContactModel, SimConfig, TimestepRule};

use crate::hertz::{
    Align, ElasticSphere, HertzReference, ImpactSetup, RUBBER, STEEL, lattice_reference, run_impact,
};

/// The sweep's two cases (VALIDATION.md §1.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Case {
    /// [`RUBBER`]: R = 5 cm, E = 10 MPa, ρ = 1100 kg/m³.
    Rubber,
    /// [`STEEL`]: R = 12.5 mm, E = 210 GPa, ρ = 7850 kg/m³.
    Steel,
}

impl Case {
    /// Both, in the report's order.
    pub const ALL: [Case; 2] = [Case::Rubber, Case::Steel];

    /// The spheres' size and material.
    #[must_use]
    pub fn sphere(self) -> ElasticSphere {
        match self {
            Case::Rubber => RUBBER,
            Case::Steel => STEEL,
        }
    }

    /// `rubber` or `steel`.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Case::Rubber => "rubber",
            Case::Steel => "steel",
        }
    }

    /// Hertz at 1 m/s with the lattice's ν.
    fn hertz(self) -> HertzReference {
        // The constants are valid spheres, so the reference exists.
        lattice_reference(&self.sphere(), 1.0).unwrap_or(HertzReference {
            contact_duration: f64::NAN,
            peak_force: f64::NAN,
            largest_approach: f64::NAN,
            contact_radius: f64::NAN,
            effective_mass: f64::NAN,
            effective_radius: f64::NAN,
            effective_modulus: f64::NAN,
            speed: 1.0,
        })
    }
}

/// One setting of the sweep (both alignments are run for each).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// The case.
    pub case: Case,
    /// Cells per radius n.
    pub cells: usize,
    /// The contact stiffness β (κ = β·E/l; modern only).
    pub beta: f64,
    /// The timestep safety factor (t = safety·2/ω_max; modern only).
    pub safety: f64,
    /// Modern, or the thesis's bumper contact on its lattice ([`ImpactSetup::classic_contact`]).
    pub mode: Mode,
}

impl Setting {
    /// `modern n=20 β=1 s=0.5` or `classic n=20`.
    #[must_use]
    pub fn label(&self) -> String {
        match self.mode {
            Mode::Modern => format!("modern n={} β={} s={}", self.cells, self.beta, self.safety),
            Mode::Classic => format!("classic n={}", self.cells),
        }
    }

    /// The impact of this setting at `align`.
    #[must_use]
    pub fn setup(&self, align: Align) -> ImpactSetup {
        match self.mode {
            Mode::Modern => {
                let mut s = modern_setup(self.case.sphere(), 1.0, self.cells, align);
                s.config.contact = ContactModel::Surface { beta: self.beta };
                s.config.timestep = TimestepRule::Stable {
                    rho: 0.5,
                    safety: self.safety,
                };
                s
            }
            Mode::Classic => ImpactSetup {
                material: self.case.sphere(),
                ..ImpactSetup::classic_contact(self.cells, align)
            },
        }
    }
}

/// The sweep's modern impact of two `sphere`s at `speed` (m/s), `cells` per radius, centres
/// at `align`, in the default configuration: the exact surfaces start half of Hertz's approach
/// apart, at most half a cell (steel's δ_max is a few percent of a cell, and half a cell of
/// free flight would be most of its run).
#[must_use]
pub fn modern_setup(sphere: ElasticSphere, speed: f64, cells: usize, align: Align) -> ImpactSetup {
    let mut s = ImpactSetup::rubber(cells, align, Mode::Modern);
    s.material = sphere;
    s.speed = speed;
    let l = 2.0 * sphere.radius / align.cells_across(cells) as f64;
    if let Ok(hertz) = lattice_reference(&sphere, speed) {
        s.gap = Some((0.5 * l).min(0.5 * hertz.largest_approach));
    }
    s
}

/// One run: a setting at one alignment.
pub struct Run {
    /// What was run.
    pub setting: Setting,
    /// Where the sphere centres sat.
    pub align: Align,
    /// Particles in both spheres.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Wall time of the whole run: rasterising, building, stepping (s).
    pub wall: f64,
    /// CPU time of the same, summed over the process's threads (s).
    pub cpu: f64,
    /// Relative errors of t_c, F_max, δ_max, and 1 − e (NaN where the run failed).
    pub errors: [f64; 4],
    /// Why the run failed, if it did.
    pub failure: Option<String>,
}

/// CPU seconds of this process so far, summed over its threads (/proc, Linux; 0 elsewhere).
pub fn cpu_seconds() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0.0;
    };
    tasks
        .filter_map(Result::ok)
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .sum::<f64>()
        * 1e-9
}

/// Runs `setting` at `align` and measures it against Hertz (a failed run is kept, with why).
#[must_use]
pub fn run(setting: Setting, align: Align) -> Run {
    let setup = setting.setup(align);
    let (wall0, cpu0) = (Instant::now(), cpu_seconds());
    let outcome = run_impact(&setup);
    let (wall, cpu) = (wall0.elapsed().as_secs_f64(), cpu_seconds() - cpu0);
    let hertz = setting.case.hertz();
    match outcome {
        Ok(r) => Run {
            setting,
            align,
            particles: r.particles,
            steps: r.steps,
            wall,
            cpu,
            errors: [
                r.contact_time / hertz.contact_duration - 1.0,
                r.peak_force / hertz.peak_force - 1.0,
                r.approach / hertz.largest_approach - 1.0,
                1.0 - r.restitution,
            ],
            failure: None,
        },
        Err(e) => Run {
            setting,
            align,
            particles: 0,
            steps: 0,
            wall,
            cpu,
            errors: [f64::NAN; 4],
            failure: Some(e.to_string()),
        },
    }
}

/// The columns of a sweep's CSV file (the errors relative, NaN for a failed run).
pub const CSV_HEADER: &str = "material,mode,cells,beta,safety,align,particles,steps,wall_s,cpu_s,tc,fmax,delta,one_minus_e,failure\n";

impl Run {
    /// The run as a line of [`CSV_HEADER`]'s columns.
    #[must_use]
    pub fn csv_line(&self) -> String {
        let s = &self.setting;
        format!(
            "{},{},{},{},{},{},{},{},{:.4},{:.4},{:e},{:e},{:e},{:e},{}\n",
            s.case.word(),
            match s.mode {
                Mode::Modern => "modern",
                Mode::Classic => "classic",
            },
            s.cells,
            s.beta,
            s.safety,
            self.align.word(),
            self.particles,
            self.steps,
            self.wall,
            self.cpu,
            self.errors[0],
            self.errors[1],
            self.errors[2],
            self.errors[3],
            self.failure
                .as_deref()
                .unwrap_or("")
                .replace([',', '\n'], ";")
        )
    }
}

impl Run {
    /// A run from a line of [`CSV_HEADER`]'s columns.
    pub fn from_csv(line: &str) -> Result<Self, String> {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 15 {
            return Err(format!("{} columns in `{line}`", f.len()));
        }
        let num = |i: usize| {
            f[i].parse::<f64>()
                .map_err(|e| format!("column {i} of `{line}`: {e}"))
        };
        let int = |i: usize| {
            f[i].parse::<u64>()
                .map_err(|e| format!("column {i} of `{line}`: {e}"))
        };
        let setting = Setting {
            case: match f[0] {
                "rubber" => Case::Rubber,
                "steel" => Case::Steel,
                other => return Err(format!("unknown material `{other}`")),
            },
            mode: match f[1] {
                "modern" => Mode::Modern,
                "classic" => Mode::Classic,
                other => return Err(format!("unknown mode `{other}`")),
            },
            cells: int(2)? as usize,
            beta: num(3)?,
            safety: num(4)?,
        };
        Ok(Run {
            setting,
            align: match f[5] {
                "site" => Align::Site,
                "corner" => Align::Corner,
                other => return Err(format!("unknown alignment `{other}`")),
            },
            particles: int(6)? as usize,
            steps: int(7)?,
            wall: num(8)?,
            cpu: num(9)?,
            errors: [num(10)?, num(11)?, num(12)?, num(13)?],
            failure: (!f[14].is_empty()).then(|| f[14].to_owned()),
        })
    }

    /// The run as an observation of the error of `q` (None for a failed run).
    pub fn observation(&self, q: ImpactQuantity) -> Option<Observation> {
        let m = self.setting.case.sphere();
        let hertz = self.setting.case.hertz();
        let l = 2.0 * m.radius / self.align.cells_across(self.setting.cells) as f64;
        let error = self.errors[q as usize];
        error.is_finite().then_some(Observation {
            cells_across_contact: hertz.contact_radius / l,
            contact_strain: hertz.contact_radius / hertz.effective_radius,
            error,
        })
    }
}

/// The worst of a setting's runs (both alignments).
pub struct Summary {
    /// The setting.
    pub setting: Setting,
    /// Mean CPU time of the runs (s): the cost.
    pub cpu: f64,
    /// Worst |error| over the alignments of t_c, F_max, δ_max (∞ for a failed run).
    pub worst: [f64; 3],
}

impl Summary {
    /// The error the Pareto front and the plot use: the larger of t_c's and F_max's.
    pub fn error(&self) -> f64 {
        self.worst[0].max(self.worst[1])
    }
}

/// One summary per setting, in the runs' order.
#[must_use]
pub fn summarise(runs: &[Run]) -> Vec<Summary> {
    let mut out: Vec<(Summary, usize)> = Vec::new();
    for r in runs {
        let e = [r.errors[0], r.errors[1], r.errors[2]]
            .map(|x| if x.is_nan() { f64::INFINITY } else { x.abs() });
        match out.iter_mut().find(|(s, _)| s.setting == r.setting) {
            Some((s, k)) => {
                s.cpu = (s.cpu * *k as f64 + r.cpu) / (*k + 1) as f64;
                *k += 1;
                for (w, x) in s.worst.iter_mut().zip(e) {
                    *w = w.max(x);
                }
            }
            None => out.push((
                Summary {
                    setting: r.setting,
                    cpu: r.cpu,
                    worst: e,
                },
                1,
            )),
        }
    }
    out.into_iter().map(|(s, _)| s).collect()
}

/// A relative error as `+1.2 %` (— for NaN or ∞).
#[must_use]
pub fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.1} %", 100.0 * x)
    } else {
        "—".into()
    }
}

/// The default configuration's contact stiffness β ([`SimConfig::modern`]).
#[must_use]
pub fn default_beta() -> f64 {
    match SimConfig::modern().contact {
        ContactModel::Surface { beta } => beta,
        ContactModel::Bumper { .. } => f64::NAN,
    }
}

/// The β values the sweep tries beside the default: the others of 1, 2 and 3.
#[must_use]
pub fn other_betas() -> Vec<f64> {
    [1.0, 2.0, 3.0]
        .into_iter()
        .filter(|&b| b != default_beta())
        .collect()
}

/// The β of a sweep's resolution series: among the modern runs at safety 0.5, the β run at
/// the most resolutions (the default configuration's when the sweep was run; a CSV written
/// under another default keeps its own).
#[must_use]
pub fn series_beta(runs: &[Run]) -> f64 {
    let mut best = (0, default_beta());
    for r in runs {
        let s = r.setting;
        if s.mode != Mode::Modern || s.safety != 0.5 {
            continue;
        }
        let mut cells: Vec<usize> = runs
            .iter()
            .filter(|o| o.setting.mode == Mode::Modern && o.setting.safety == 0.5)
            .filter(|o| o.setting.beta == s.beta && o.setting.case == s.case)
            .map(|o| o.setting.cells)
            .collect();
        cells.sort_unstable();
        cells.dedup();
        if cells.len() > best.0 {
            best = (cells.len(), s.beta);
        }
    }
    best.1
}

/// Whether `s` belongs to the resolution series of β `beta` (modern, safety 0.5).
#[must_use]
pub fn in_series(s: &Setting, beta: f64) -> bool {
    s.mode == Mode::Modern && s.safety == 0.5 && s.beta == beta
}

/// The default configuration's setting at `cells` cells per radius.
#[must_use]
pub fn base(case: Case, cells: usize) -> Setting {
    Setting {
        case,
        cells,
        beta: default_beta(),
        safety: 0.5,
        mode: Mode::Modern,
    }
}

/// The settings of the sweep: every resolution in the default configuration, and at the
/// `side` resolutions the other β of 1, 2, 3, safety 0.25, 0.9 and classic mode.
pub fn settings(cells: &[usize], side: &[usize]) -> Vec<Setting> {
    let mut settings = Vec::new();
    for case in Case::ALL {
        settings.extend(cells.iter().map(|&n| base(case, n)));
        for &n in side {
            for beta in other_betas() {
                settings.push(Setting {
                    beta,
                    ..base(case, n)
                });
            }
            for safety in [0.25, 0.9] {
                settings.push(Setting {
                    safety,
                    ..base(case, n)
                });
            }
            settings.push(Setting {
                mode: Mode::Classic,
                ..base(case, n)
            });
        }
    }
    settings
}

/// Runs every setting at both alignments, printing a line per run and writing the CSV at
/// `csv_path` after each.
///
/// # Errors
/// Writing the CSV file.
pub fn sweep(settings: &[Setting], csv_path: &std::path::Path) -> std::io::Result<Vec<Run>> {
    let total = Instant::now();
    let mut runs = Vec::new();
    let mut csv = String::from(CSV_HEADER);
    for s in settings {
        for align in [Align::Site, Align::Corner] {
            let r = run(*s, align);
            println!(
                "{:>6} {:<26} {:<6} {:>7} particles {:>5} steps {:>7.2} s wall {:>7.2} s CPU  \
                 t_c {:>8} F {:>8} δ {:>9} 1−e {:.4}{}",
                s.case.word(),
                s.label(),
                align.word(),
                r.particles,
                r.steps,
                r.wall,
                r.cpu,
                pct(r.errors[0]),
                pct(r.errors[1]),
                pct(r.errors[2]),
                r.errors[3],
                r.failure
                    .as_deref()
                    .map(|f| format!("  ({f})"))
                    .unwrap_or_default()
            );
            csv.push_str(&r.csv_line());
            // Written after every run, so a sweep stopped early keeps what it measured.
            std::fs::write(csv_path, &csv)?;
            runs.push(r);
        }
    }
    println!("sweep: {:.0} s wall", total.elapsed().as_secs_f64());
    Ok(runs)
}

/// The error laws of the resolution series ([`series_beta`]), both alignments' runs at each
/// resolution.
pub fn fit_laws(runs: &[Run]) -> Vec<(Case, Result<ErrorLaw, String>)> {
    let beta = series_beta(runs);
    let mut laws = Vec::new();
    for case in Case::ALL {
        for q in ImpactQuantity::ALL {
            let obs: Vec<Observation> = runs
                .iter()
                .filter(|r| r.setting.case == case && in_series(&r.setting, beta))
                .filter_map(|r| r.observation(q))
                .collect();
            laws.push((case, ErrorLaw::fit(q, &obs).map_err(|e| e.to_string())));
        }
    }
    laws
}

/// The laws of `laws` that `ErrorModel::measured()` does not carry (to 4 digits), by case
/// and quantity, and the cases whose fit failed. Empty when the library's constants are this
/// sweep's.
#[must_use]
pub fn library_mismatches(laws: &[(Case, Result<ErrorLaw, String>)]) -> Vec<String> {
    let library = ErrorModel::measured();
    let same = |a: f64, b: f64| ((a - b) / b).abs() < 5e-4;
    let mut missing = Vec::new();
    for (case, law) in laws {
        match law {
            Ok(law) => {
                let found = library.laws.iter().any(|l| {
                    l.quantity == law.quantity
                        && same(l.contact_strain, law.contact_strain)
                        && same(l.coefficient, law.coefficient)
                        && same(l.exponent, law.exponent)
                        && same(l.fitted_range.0, law.fitted_range.0)
                        && same(l.fitted_range.1, law.fitted_range.1)
                });
                if !found {
                    missing.push(format!("{} {}", case.word(), law.quantity));
                }
            }
            Err(e) => missing.push(format!("{}: {e}", case.word())),
        }
    }
    missing
}

/// The fitted laws as the Rust lines of `MEASURED` in crates/acme-sim/src/analysis/accuracy.rs.
#[must_use]
pub fn laws_as_rust(laws: &[(Case, Result<ErrorLaw, String>)]) -> String {
    laws.iter()
        .filter_map(|(_, l)| l.as_ref().ok())
        .map(|l| {
            format!(
                "    law(ImpactQuantity::{:?}, {:.6e}, {:.6e}, {:.6e}, ({:.6e}, {:.6e})),\n",
                l.quantity,
                l.contact_strain,
                l.coefficient,
                l.exponent,
                l.fitted_range.0,
                l.fitted_range.1
            )
        })
        .collect()
}

/// The settings on the Pareto front of (CPU time, error).
pub fn pareto(summaries: &[Summary], case: Case) -> Vec<usize> {
    let mine: Vec<usize> = (0..summaries.len())
        .filter(|&i| summaries[i].setting.case == case && summaries[i].error().is_finite())
        .collect();
    let dominated = |i: usize| {
        let a = &summaries[i];
        mine.iter().any(|&j| {
            let c = &summaries[j];
            j != i
                && c.cpu <= a.cpu
                && c.error() <= a.error()
                && (c.cpu < a.cpu || c.error() < a.error())
        })
    };
    let mut front: Vec<usize> = mine.iter().copied().filter(|&i| !dominated(i)).collect();
    front.sort_by(|&a, &b| summaries[a].cpu.total_cmp(&summaries[b].cpu));
    front
}

/// The runs of a sweep's CSV file (as [`sweep`] writes it).
///
/// # Errors
/// A message naming the file and the line that does not parse.
pub fn read_csv(path: &Path) -> Result<Vec<Run>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER.trim_end()) {
        return Err(format!(
            "{} does not start with the sweep's header",
            path.display()
        ));
    }
    lines
        .enumerate()
        .map(|(i, l)| Run::from_csv(l).map_err(|e| format!("{}:{}: {e}", path.display(), i + 2)))
        .collect()
}
