//! Atomic file replacement: write a hidden temporary file in the same directory, sync it, rename
//! it over the final name. A rename within one directory is atomic on POSIX file systems and on
//! NTFS, so readers see the old file or the new one, never a part.

use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::FrameError;

/// The prefix and suffix that mark our temporary files (`.frame_000001.vtu.tmp`).
pub(crate) const TMP_PREFIX: &str = ".";
pub(crate) const TMP_SUFFIX: &str = ".tmp";

/// The temporary sibling of `path`.
pub(crate) fn tmp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{TMP_PREFIX}{name}{TMP_SUFFIX}"))
}

/// Writes `bytes` to `path` atomically. With `sync`, the data reach the disk before the rename
/// and the directory entry after it, so a power cut leaves the old file or the new one.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8], sync: bool) -> Result<(), FrameError> {
    let tmp = tmp_path(path);
    let result = (|| {
        let mut file = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)
            .map_err(|e| FrameError::io(&tmp, e))?;
        file.write_all(bytes).map_err(|e| FrameError::io(&tmp, e))?;
        if sync {
            file.sync_all().map_err(|e| FrameError::io(&tmp, e))?;
        }
        drop(file);
        commit(&tmp, path, sync)
    })();
    if result.is_err() {
        // Best effort: the error being returned is the one that matters.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Renames a finished temporary file over `path` (and syncs the directory with `sync`).
pub(crate) fn commit(tmp: &Path, path: &Path, sync: bool) -> Result<(), FrameError> {
    fs::rename(tmp, path).map_err(|e| FrameError::io(path, e))?;
    if sync {
        sync_dir(path.parent().unwrap_or(Path::new(".")));
    }
    Ok(())
}

/// Makes a rename durable. Only Unix can open a directory to sync it; elsewhere the rename is
/// still atomic, only its durability across a power cut is the file system's.
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        // Some file systems refuse fsync on directories; the frame is complete either way.
        if let Ok(d) = fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    #[cfg(not(unix))]
    let _ = dir;
}
