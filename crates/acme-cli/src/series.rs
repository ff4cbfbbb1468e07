//! The time series of a run, `series.csv` in its output directory: one row per sampled step
//! with the step's contact forces and the energy account. `acme run` writes it (flushed as it
//! goes, so a run that stops keeps what it had), `acme plot` reads it back.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use acme::sim::{Simulation, StepReport};

/// The file name in a run's output directory.
pub(crate) const FILE: &str = "series.csv";

/// The header: the columns and their units.
pub(crate) const HEADER: &str = "step,time_s,dt_s,contact_force_N,obstacle_force_N,kinetic_J,\
                                 spring_J,contact_J,gravity_J,total_J,residual_J";

/// One row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Row {
    pub step: u64,
    pub time: f64,
    pub dt: f64,
    /// Σ of the normal contact forces between bodies (N).
    pub contact_force: f64,
    /// Σ of the normal forces of bodies on obstacles (N).
    pub obstacle_force: f64,
    pub kinetic: f64,
    pub spring: f64,
    pub contact: f64,
    pub gravity: f64,
    pub total: f64,
    /// The energy no force accounts for so far (J): the integrator's error, or an injection.
    pub residual: f64,
}

impl Row {
    /// The row of the step `report` just taken by `sim`.
    pub(crate) fn of(sim: &Simulation, report: &StepReport) -> Self {
        let e = sim.energy();
        let work = sim.work();
        Self {
            step: report.step,
            time: report.time,
            dt: report.dt,
            contact_force: report.contact_force,
            obstacle_force: report.obstacle_force,
            kinetic: e.kinetic,
            spring: e.spring,
            contact: e.contact,
            gravity: e.gravity,
            total: e.total(),
            residual: work.residual(),
        }
    }

    fn to_line(self) -> String {
        // `{:e}` is the shortest form that reads back to the same bits.
        format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            self.step,
            self.time,
            self.dt,
            self.contact_force,
            self.obstacle_force,
            self.kinetic,
            self.spring,
            self.contact,
            self.gravity,
            self.total,
            self.residual
        )
    }

    fn parse(line: &str) -> Result<Self, String> {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 11 {
            return Err(format!("{} columns, the header has 11", f.len()));
        }
        let num = |i: usize| -> Result<f64, String> {
            f[i].trim()
                .parse::<f64>()
                .map_err(|e| format!("column {}: {:?}: {e}", i + 1, f[i]))
        };
        Ok(Self {
            step: f[0]
                .trim()
                .parse()
                .map_err(|e| format!("column 1: {:?}: {e}", f[0]))?,
            time: num(1)?,
            dt: num(2)?,
            contact_force: num(3)?,
            obstacle_force: num(4)?,
            kinetic: num(5)?,
            spring: num(6)?,
            contact: num(7)?,
            gravity: num(8)?,
            total: num(9)?,
            residual: num(10)?,
        })
    }
}

/// Writes the series of a run, a row at a time.
pub(crate) struct SeriesWriter {
    path: PathBuf,
    out: BufWriter<File>,
}

impl SeriesWriter {
    /// A new series in `dir` (an existing one is replaced only with `overwrite`).
    pub(crate) fn create(dir: &Path, overwrite: bool) -> Result<Self, String> {
        let path = dir.join(FILE);
        if path.exists() && !overwrite {
            return Err(format!(
                "{} holds the series of an earlier run: choose another --out or pass --overwrite",
                path.display()
            ));
        }
        let file = File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut w = Self {
            path,
            out: BufWriter::new(file),
        };
        w.line(HEADER)?;
        Ok(w)
    }

    /// The series in `dir` opened to go on after `step` (a resumed run): rows after it, written
    /// by the run that stopped after its checkpoint, are dropped.
    pub(crate) fn resume(dir: &Path, step: u64) -> Result<Self, String> {
        let path = dir.join(FILE);
        let kept: Vec<Row> = read(&path)?
            .into_iter()
            .take_while(|r| r.step <= step)
            .collect();
        let file = OpenOptions::new()
            .write(true)
            .truncate(true)
            .open(&path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let mut w = Self {
            path,
            out: BufWriter::new(file),
        };
        w.line(HEADER)?;
        for r in kept {
            w.push(r)?;
        }
        Ok(w)
    }

    /// Appends a row.
    pub(crate) fn push(&mut self, row: Row) -> Result<(), String> {
        self.line(&row.to_line())
    }

    fn line(&mut self, s: &str) -> Result<(), String> {
        writeln!(self.out, "{s}").map_err(|e| format!("{}: {e}", self.path.display()))
    }

    /// Writes what is buffered (before a checkpoint, and at the end).
    pub(crate) fn flush(&mut self) -> Result<(), String> {
        self.out
            .flush()
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }

    /// The file.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }
}

/// The rows of the series at `path`.
pub(crate) fn read(path: &Path) -> Result<Vec<Row>, String> {
    let file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut rows = Vec::new();
    for (n, line) in BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|e| format!("{}: {e}", path.display()))?;
        if n == 0 {
            if line.trim() != HEADER {
                return Err(format!(
                    "{}: line 1 is not the series header `{HEADER}`",
                    path.display()
                ));
            }
            continue;
        }
        if line.trim().is_empty() {
            continue;
        }
        rows.push(Row::parse(&line).map_err(|e| format!("{}:{}: {e}", path.display(), n + 1))?);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_reads_back_bit_for_bit() {
        let row = Row {
            step: 12,
            time: 1.0 / 3.0,
            dt: 2.5e-7,
            contact_force: 12.345_678_901_234,
            obstacle_force: 0.0,
            kinetic: 1e-300,
            spring: 0.1 + 0.2,
            contact: 7.0,
            gravity: -3.5,
            total: 4.0,
            residual: -1e-17,
        };
        assert_eq!(Row::parse(&row.to_line()).unwrap(), row);
        assert!(Row::parse("1,2,3").unwrap_err().contains("3 columns"));
        assert!(
            Row::parse("1,x,3,4,5,6,7,8,9,10,11")
                .unwrap_err()
                .contains("column 2")
        );
    }
}
