//! Checkpoint files: a simulation's whole state ([`Simulation::save`]) written atomically, as
//! frames are, and a simulation read back from one ([`Simulation::restore`]). The format is
//! acme-sim's (its `checkpoint` module); the conventional extension is `.ckpt`.

use std::path::Path;

use acme_sim::Simulation;

use crate::{FrameError, atomic};

/// Writes `bytes` to `path` atomically, as every frame and checkpoint is: through a hidden
/// temporary file in the same directory renamed over `path`, so that a reader sees the old file
/// or the new one, never a part (with `sync`, on disk before this returns). For a caller's own
/// files beside a run's (a run checkpoint that wraps [`Simulation::save`], a summary).
///
/// # Errors
/// [`FrameError::Io`] naming the file; `path` is then as it was and no temporary file is left.
pub fn write_bytes_atomic(
    path: impl AsRef<Path>,
    bytes: &[u8],
    sync: bool,
) -> Result<(), FrameError> {
    atomic::write_atomic(path.as_ref(), bytes, sync)
}

/// Writes `sim`'s whole state to `path` atomically: a reader (or a run that crashes while
/// writing) sees the previous checkpoint at `path` or the new one, never a part. With `sync`
/// the file is on disk before this returns. Returns the bytes written.
///
/// ```
/// use acme_core::{Body, Material, Scene};
/// use acme_shape::{Circle, Dim, Solid, Vector};
/// use acme_sim::{SimConfig, Simulation};
///
/// let rubber = Material::builder("rubber").density(1100.0).young_modulus(1e7).build()?;
/// let disc = Solid::from_shell(Circle::new(Vector::ZERO.truncate(), 0.01)?);
/// let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern())?;
/// sim.add_body(&Body::builder(&disc, &rubber).cells(6).velocity(Vector::X))?;
/// sim.run_until(1e-4)?;
///
/// let dir = std::env::temp_dir().join(format!("acme-ckpt-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let path = dir.join("run.ckpt");
/// acme_io::write_checkpoint(&sim, &path, false)?;
/// let resumed = acme_io::read_checkpoint(&path)?;
/// assert_eq!(resumed.steps(), sim.steps());
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`FrameError::Checkpoint`] when the simulation cannot be saved (a closure path), and
/// [`FrameError::Io`] when the file cannot be written (a full disk, say); the file at `path`
/// is then as it was, and no temporary file is left.
pub fn write_checkpoint(
    sim: &Simulation,
    path: impl AsRef<Path>,
    sync: bool,
) -> Result<u64, FrameError> {
    let path = path.as_ref();
    let bytes = sim.save().map_err(|source| FrameError::Checkpoint {
        path: path.to_path_buf(),
        source,
    })?;
    atomic::write_atomic(path, &bytes, sync)?;
    Ok(bytes.len() as u64)
}

/// Reads the simulation saved at `path` by [`write_checkpoint`]: it continues bit for bit as
/// the saved run would have.
///
/// # Errors
/// [`FrameError::Io`] when the file cannot be read, and [`FrameError::Checkpoint`] when it is
/// not a checkpoint, was written by another version, is truncated or corrupted, or holds an
/// inconsistent state (each a typed [`CheckpointError`](acme_sim::CheckpointError)).
pub fn read_checkpoint(path: impl AsRef<Path>) -> Result<Simulation, FrameError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| FrameError::io(path, e))?;
    Simulation::restore(&bytes).map_err(|source| FrameError::Checkpoint {
        path: path.to_path_buf(),
        source,
    })
}
