//! `acme plot`: a run's energy and contact force against time, from its series.csv, with
//! Hertz's force–time curve beside the measured one when the scene reported an impact
//! (`acme run` keeps Hertz's values and the measured first touch in impact.ron).

use std::path::{Path, PathBuf};

use acme::io::Plot;
use acme::sim::analysis::HertzReference;
use serde::{Deserialize, Serialize};

use crate::CliResult;
use crate::series;

/// `acme plot`.
#[derive(clap::Args, Debug)]
pub(crate) struct PlotArgs {
    /// A run's output directory (its series.csv).
    dir: PathBuf,
    /// Picture format: svg or png.
    #[arg(long, default_value = "svg", value_parser = ["svg", "png"])]
    format: String,
    /// Plot width in pixels.
    #[arg(long, default_value_t = 900)]
    width: u32,
    /// Plot height in pixels.
    #[arg(long, default_value_t = 560)]
    height: u32,
}

/// The file `acme run` writes beside the series for a scene with an impact report.
pub(crate) const IMPACT_FILE: &str = "impact.ron";

/// What the force plot needs to draw Hertz's curve: his values and when the contact began.
#[derive(Serialize, Deserialize)]
pub(crate) struct ImpactReference {
    /// Hertz's values for the impact.
    pub hertz: HertzReference,
    /// The measured first touch (s): Hertz's curve starts there.
    pub contact_start: Option<f64>,
}

/// Writes `impact.ron` in `dir`.
pub(crate) fn write_impact(dir: &Path, reference: &ImpactReference) -> CliResult {
    let text = ron::ser::to_string_pretty(reference, ron::ser::PrettyConfig::default())
        .map_err(|e| format!("{IMPACT_FILE}: {e}"))?;
    acme::io::write_bytes_atomic(dir.join(IMPACT_FILE), text.as_bytes(), false)?;
    Ok(())
}

fn read_impact(dir: &Path) -> Result<Option<ImpactReference>, String> {
    let path = dir.join(IMPACT_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    ron::from_str(&text)
        .map(Some)
        .map_err(|e| format!("{}: {e}", path.display()))
}

pub(crate) fn plot(args: &PlotArgs) -> CliResult {
    for path in write_plots(&args.dir, &args.format, (args.width, args.height))? {
        println!("{}", path.display());
    }
    Ok(())
}

/// Draws `energy.<ext>` and `force.<ext>` in `dir` from its series (and impact.ron); returns
/// the files written.
pub(crate) fn write_plots(
    dir: &Path,
    ext: &str,
    (width, height): (u32, u32),
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let rows = series::read(&dir.join(series::FILE))?;
    if rows.is_empty() {
        return Err(format!(
            "{}: the series has no rows",
            dir.join(series::FILE).display()
        )
        .into());
    }
    let column = |f: fn(&series::Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let time = column(|r| r.time);
    let (kinetic, spring, contact, gravity, total) = (
        column(|r| r.kinetic),
        column(|r| r.spring),
        column(|r| r.contact),
        column(|r| r.gravity),
        column(|r| r.total),
    );
    let mut energies: Vec<(&str, &[f64])> = vec![
        ("total", &total),
        ("kinetic", &kinetic),
        ("spring", &spring),
        ("contact", &contact),
    ];
    if gravity.iter().any(|g| *g != 0.0) {
        energies.push(("gravity", &gravity));
    }
    let mut written = Vec::new();
    let energy = dir.join(format!("energy.{ext}"));
    Plot::energy(&time, &energies).write(&energy, width, height)?;
    written.push(energy);

    let body_force = column(|r| r.contact_force);
    let wall_force = column(|r| r.obstacle_force);
    let hertz_curve = match read_impact(dir)? {
        Some(ImpactReference {
            hertz,
            contact_start: Some(t0),
        }) => {
            let curve = hertz.force_curve(400);
            Some((
                curve.iter().map(|(t, _)| t0 + t).collect::<Vec<f64>>(),
                curve.iter().map(|(_, f)| *f).collect::<Vec<f64>>(),
            ))
        }
        _ => None,
    };
    let measured = if body_force.iter().any(|f| *f != 0.0) || wall_force.iter().all(|f| *f == 0.0) {
        &body_force
    } else {
        &wall_force
    };
    let plot = Plot::contact_force(
        &time,
        measured,
        hertz_curve
            .as_ref()
            .map(|(t, f)| ("Hertz", t.as_slice(), f.as_slice())),
    );
    let force = dir.join(format!("force.{ext}"));
    plot.write(&force, width, height)?;
    written.push(force);
    Ok(written)
}
