//! acme-io's tests, one binary: frames (schedule, plain format, VTK, PNG / GIF, writer policy,
//! progress; with every feature on), the recorder and taking frames from a simulation, and what
//! a build without a feature does.

use std::fs;
use std::path::{Path, PathBuf};

mod faults;
mod features;
mod fields;
#[cfg(all(feature = "vtk", feature = "png", feature = "progress"))]
mod frames;
#[cfg(feature = "png")]
mod pictures;
mod recorder;

/// A fresh, empty directory for one test (removed by `Scratch`'s drop).
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("acme-frames-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
    fn path(&self) -> &Path {
        &self.0
    }
    fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}
