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
    write_atomic_with(path, bytes, sync, |tmp| {
        OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(tmp)
    })
}

/// Where the bytes of a temporary file go: a file, or in tests a double that fails part way.
pub(crate) trait Sink: Write {
    /// Makes what was written durable.
    fn sync(&mut self) -> std::io::Result<()>;
}

impl Sink for fs::File {
    fn sync(&mut self) -> std::io::Result<()> {
        self.sync_all()
    }
}

/// [`write_atomic`] through the sink `open` makes for the temporary path. On any error the
/// temporary file is removed and `path` is untouched.
pub(crate) fn write_atomic_with<S: Sink>(
    path: &Path,
    bytes: &[u8],
    sync: bool,
    open: impl FnOnce(&Path) -> std::io::Result<S>,
) -> Result<(), FrameError> {
    let tmp = tmp_path(path);
    let result = (|| {
        let mut file = open(&tmp).map_err(|e| FrameError::io(&tmp, e))?;
        file.write_all(bytes).map_err(|e| FrameError::io(&tmp, e))?;
        file.flush().map_err(|e| FrameError::io(&tmp, e))?;
        if sync {
            file.sync().map_err(|e| FrameError::io(&tmp, e))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A file that takes `limit` bytes and then fails as a full disk does.
    struct FullAfter {
        file: fs::File,
        left: usize,
    }

    impl Write for FullAfter {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.left == 0 {
                return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
            }
            let n = buf.len().min(self.left);
            self.left -= n;
            self.file.write(&buf[..n])
        }
        fn flush(&mut self) -> std::io::Result<()> {
            self.file.flush()
        }
    }

    impl Sink for FullAfter {
        fn sync(&mut self) -> std::io::Result<()> {
            self.file.sync_all()
        }
    }

    #[test]
    fn a_write_that_fails_part_way_leaves_the_old_file_and_no_temporary() {
        let dir = std::env::temp_dir().join(format!("acme-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("frame_000001.txt");
        write_atomic(&path, b"the old frame", true).unwrap();
        for limit in [0, 1, 7, 4095] {
            let new = vec![b'x'; 10_000];
            let err = write_atomic_with(&path, &new, true, |tmp| {
                Ok(FullAfter {
                    file: fs::File::create(tmp)?,
                    left: limit,
                })
            })
            .unwrap_err();
            match &err {
                FrameError::Io { path: p, source } => {
                    assert_eq!(p, &tmp_path(&path));
                    assert_eq!(source.raw_os_error(), Some(28), "{err}");
                }
                other => panic!("{other}"),
            }
            assert_eq!(fs::read(&path).unwrap(), b"the old frame");
            assert!(
                !tmp_path(&path).exists(),
                "a partial temporary file is left"
            );
        }
        // A write that fits replaces the file.
        write_atomic(&path, b"the new frame", false).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"the new frame");
        fs::remove_dir_all(&dir).unwrap();
    }
}
