//! The frame writer: one directory per run, one numbered file per frame and format.

use std::fs;
#[cfg(feature = "png")]
use std::fs::File;
#[cfg(feature = "png")]
use std::io::{self, Write};
use std::path::{Path, PathBuf};
#[cfg(feature = "png")]
use std::sync::{Arc, Mutex};

#[cfg(feature = "png")]
use image::codecs::gif::{GifEncoder, Repeat};
#[cfg(feature = "png")]
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
#[cfg(feature = "png")]
use image::{Delay, ImageEncoder, RgbImage};
use serde::{Deserialize, Serialize};

use crate::atomic::{self, TMP_PREFIX, TMP_SUFFIX};
use crate::render::PngOptions;
#[cfg(feature = "png")]
use crate::render::render_png;
#[cfg(feature = "vtk")]
use crate::vtk;
use crate::{Frame, FrameError, plain};

/// The ParaView index file's name in the output directory.
pub(crate) const PVD_NAME: &str = "frames.pvd";
/// The animated GIF's name in the output directory.
pub(crate) const GIF_NAME: &str = "frames.gif";

/// The animated GIF of a run: every `every_nth` frame, rendered small, encoded as the run goes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GifOptions {
    /// How each GIF frame is drawn (its own size; default 320 × 240).
    pub render: PngOptions,
    /// Display time of each GIF frame, in milliseconds (10 to 655 350; GIF counts hundredths).
    /// Default 50.
    pub frame_delay_ms: u32,
    /// Put every n-th frame into the GIF (n ≥ 1). Default 1.
    pub every_nth: u64,
}

impl Default for GifOptions {
    fn default() -> Self {
        Self {
            render: PngOptions {
                width: 320,
                height: 240,
                ..PngOptions::default()
            },
            frame_delay_ms: 50,
            every_nth: 1,
        }
    }
}

/// How the data arrays of a `.vtu` file are compressed (VTK XML's own block compression,
/// which ParaView and VTK's readers undo).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum VtkCompression {
    /// Raw arrays (base64 of the binary values).
    None,
    /// zlib (`vtkZLibDataCompressor`), level 1: the smallest files at little cost. The
    /// default.
    #[default]
    Zlib,
    /// LZ4 (`vtkLZ4DataCompressor`): faster to write and read, larger files.
    Lz4,
}

/// Which files each frame is written as.
///
/// Every field is there whatever the features; a format whose feature is off is refused by
/// [`FrameWriter::create`] with [`FrameError::FeatureDisabled`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameFormats {
    /// The plain text format, `frame_NNNNNN.txt`. Default on.
    pub plain: bool,
    /// VTK unstructured grid, `frame_NNNNNN.vtu`, and the `frames.pvd` index (feature `vtk`).
    /// Default on when the feature is, off otherwise.
    pub vtk: bool,
    /// How the `.vtu` data arrays are compressed. Default [`VtkCompression::Zlib`].
    #[serde(default)]
    pub vtk_compression: VtkCompression,
    /// A rendered picture per frame, `frame_NNNNNN.png` (feature `png`). Default off.
    pub png: Option<PngOptions>,
    /// An animated GIF of the run, `frames.gif`, completed by [`FrameWriter::finish`] (feature
    /// `png`). Default off.
    pub gif: Option<GifOptions>,
}

impl Default for FrameFormats {
    fn default() -> Self {
        Self {
            plain: true,
            vtk: cfg!(feature = "vtk"),
            vtk_compression: VtkCompression::default(),
            png: None,
            gif: None,
        }
    }
}

/// Options of a [`FrameWriter`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FrameOptions {
    /// The formats written.
    pub formats: FrameFormats,
    /// Allow a directory that already holds frames: its frame files (`frame_*.txt|vtu|png`,
    /// `frames.pvd`, `frames.gif`) are removed first, so two runs never mix. Default off: such
    /// a directory is refused.
    pub overwrite: bool,
    /// Skip fsync of each file before its rename. Frames stay atomic (never half written), but a
    /// power cut may lose the last ones. Default off (sync).
    pub no_sync: bool,
}

/// What a finished writer wrote.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameSummary {
    /// The output directory.
    pub dir: PathBuf,
    /// Frames written.
    pub frames_written: u64,
    /// Every frame file written, in order (plain, VTU, PNG per frame).
    pub files: Vec<PathBuf>,
    /// The ParaView index, when VTK was on and at least one frame was written.
    pub pvd: Option<PathBuf>,
    /// The animated GIF, when it was on and at least one frame went into it.
    pub gif: Option<PathBuf>,
}

/// Writes a run's frames into one directory (see the module doc for files and guarantees).
///
/// ```no_run
/// # use acme_io::*;
/// # fn frames() -> Vec<Frame> { Vec::new() }
/// let mut writer = FrameWriter::create("out/run1", FrameOptions::default())?;
/// for frame in frames() {
///     writer.write(&frame)?;
/// }
/// let summary = writer.finish()?;
/// println!("{} frames in {}", summary.frames_written, summary.dir.display());
/// # Ok::<(), FrameError>(())
/// ```
#[derive(Debug)]
pub struct FrameWriter {
    dir: PathBuf,
    options: FrameOptions,
    last_index: Option<u64>,
    summary: FrameSummary,
    /// (time, file name) of every VTU written, for the `.pvd` index.
    #[cfg(feature = "vtk")]
    pvd_entries: Vec<(f64, String)>,
    #[cfg(feature = "png")]
    gif: Option<GifStream>,
}

/// Where a [`FrameWriter`] stands, to open it again in a resumed run
/// ([`FrameWriter::resume`]): the last index written and what was written, by file name.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FrameWriterState {
    last_index: Option<u64>,
    frames_written: u64,
    /// The frame files written, by name in the directory.
    files: Vec<String>,
    /// (time, file name) of every VTU written.
    pvd_entries: Vec<(f64, String)>,
}

/// The index in a frame file's name (`frame_000012.txt` → 12).
fn frame_index(name: &str) -> Option<u64> {
    let rest = name.strip_prefix("frame_")?;
    let (digits, ext) = rest.split_once('.')?;
    if !matches!(ext, "txt" | "vtu" | "png") || digits.is_empty() {
        return None;
    }
    digits.parse().ok()
}

/// Is `name` one of the files a frame writer produces (and so belongs to a run)?
fn is_frame_file(name: &str) -> bool {
    if name == PVD_NAME || name == GIF_NAME {
        return true;
    }
    let Some(rest) = name.strip_prefix("frame_") else {
        return false;
    };
    let Some((digits, ext)) = rest.split_once('.') else {
        return false;
    };
    !digits.is_empty()
        && digits.bytes().all(|b| b.is_ascii_digit())
        && matches!(ext, "txt" | "vtu" | "png")
}

/// Our own leftover temporary file (from an interrupted run): never a frame, always safe to drop.
fn is_our_tmp(name: &str) -> bool {
    name.strip_prefix(TMP_PREFIX)
        .and_then(|n| n.strip_suffix(TMP_SUFFIX))
        .is_some_and(is_frame_file)
}

impl FrameWriter {
    /// Prepares `dir` (created if missing) for a run's frames.
    ///
    /// # Errors
    /// [`FrameError::ExistingFrames`] naming the directory if it already holds frame files and
    /// `options.overwrite` is off; [`FrameError::BadOption`] if no format is on or an image
    /// option is out of range; [`FrameError::FeatureDisabled`] for a format whose feature is
    /// off; [`FrameError::Io`] if the directory cannot be created, written, listed or cleaned.
    pub fn create(dir: impl AsRef<Path>, options: FrameOptions) -> Result<Self, FrameError> {
        Self::create_checked(dir.as_ref(), options, false)
    }

    /// [`create`](Self::create); when `resuming`, the frames in `dir` are the run's own and
    /// stay (the caller sorts them).
    fn create_checked(
        dir: &Path,
        options: FrameOptions,
        resuming: bool,
    ) -> Result<Self, FrameError> {
        let dir = dir.to_path_buf();
        let f = &options.formats;
        if !f.plain && !f.vtk && f.png.is_none() && f.gif.is_none() {
            return Err(FrameError::BadOption {
                field: "FrameOptions::formats",
                reason: "no format is on (plain, vtk, png, gif)".into(),
            });
        }
        let off = |field, feature| Err(FrameError::FeatureDisabled { field, feature });
        if f.vtk && !cfg!(feature = "vtk") {
            return off("FrameFormats::vtk", "vtk");
        }
        if f.png.is_some() && !cfg!(feature = "png") {
            return off("FrameFormats::png", "png");
        }
        if f.gif.is_some() && !cfg!(feature = "png") {
            return off("FrameFormats::gif", "png");
        }
        if let Some(png) = &f.png {
            png.validate()?;
        }
        if let Some(gif) = &f.gif {
            gif.render.validate()?;
            if !(10..=655_350).contains(&gif.frame_delay_ms) {
                return Err(FrameError::BadOption {
                    field: "GifOptions::frame_delay_ms",
                    reason: format!("{} ms is outside 10 to 655350", gif.frame_delay_ms),
                });
            }
            if gif.every_nth == 0 {
                return Err(FrameError::BadOption {
                    field: "GifOptions::every_nth",
                    reason: "must be at least 1".into(),
                });
            }
        }
        fs::create_dir_all(&dir).map_err(|e| FrameError::io(&dir, e))?;
        // A directory that exists but cannot be written fails here, not at the first frame
        // (issue 14): a probe file is made and removed.
        let probe = dir.join(format!(".acme-write-probe-{}", std::process::id()));
        fs::write(&probe, b"").map_err(|e| FrameError::io(&dir, e))?;
        fs::remove_file(&probe).map_err(|e| FrameError::io(&probe, e))?;
        let mut frames = Vec::new();
        let mut leftovers = Vec::new();
        let listing = if resuming {
            Vec::new()
        } else {
            fs::read_dir(&dir)
                .map_err(|e| FrameError::io(&dir, e))?
                .collect::<Vec<_>>()
        };
        for entry in listing {
            let entry = entry.map_err(|e| FrameError::io(&dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if is_frame_file(&name) {
                frames.push(name);
            } else if is_our_tmp(&name) {
                leftovers.push(name);
            }
        }
        frames.sort();
        if !frames.is_empty() && !options.overwrite {
            return Err(FrameError::ExistingFrames {
                dir,
                count: frames.len(),
                example: frames[0].clone(),
            });
        }
        for name in frames.iter().chain(&leftovers) {
            let path = dir.join(name);
            fs::remove_file(&path).map_err(|e| FrameError::io(&path, e))?;
        }
        Ok(Self {
            summary: FrameSummary {
                dir: dir.clone(),
                ..FrameSummary::default()
            },
            dir,
            options,
            last_index: None,
            #[cfg(feature = "vtk")]
            pvd_entries: Vec::new(),
            #[cfg(feature = "png")]
            gif: None,
        })
    }

    /// Where this writer stands (see [`FrameWriter::resume`]).
    #[must_use]
    pub fn state(&self) -> FrameWriterState {
        let name = |p: &PathBuf| {
            p.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        };
        FrameWriterState {
            last_index: self.last_index,
            frames_written: self.summary.frames_written,
            files: self.summary.files.iter().map(name).collect(),
            #[cfg(feature = "vtk")]
            pvd_entries: self.pvd_entries.clone(),
            #[cfg(not(feature = "vtk"))]
            pvd_entries: Vec::new(),
        }
    }

    /// Opens `dir` again for a run resumed from a checkpoint taken when this writer was at
    /// `state`: the frames up to `state`'s last index stay, those after it (written by the
    /// saved run after its checkpoint) and leftover temporary files are removed, the ParaView
    /// index is rewritten for the frames kept, and the next frame written must come after
    /// them. A GIF is drawn again from the kept plain frames, so the resumed run's GIF is the
    /// one a straight run makes.
    ///
    /// # Errors
    /// As [`FrameWriter::create`], and [`FrameError::BadOption`] (`FrameFormats::gif`) for a
    /// GIF without plain frames to draw its first part from; [`FrameError::Parse`] or
    /// [`FrameError::Io`] for a kept plain frame that cannot be read back.
    pub fn resume(
        dir: impl AsRef<Path>,
        options: FrameOptions,
        state: &FrameWriterState,
    ) -> Result<Self, FrameError> {
        let dir = dir.as_ref().to_path_buf();
        // The checks and the directory of `create`, on a directory that holds frames.
        let mut writer = Self::create_checked(&dir, options, true)?;
        let kept = |name: &str| match (frame_index(name), state.last_index) {
            (Some(i), Some(last)) => i <= last,
            (Some(_), None) => false,
            (None, _) => true,
        };
        for entry in fs::read_dir(&dir).map_err(|e| FrameError::io(&dir, e))? {
            let entry = entry.map_err(|e| FrameError::io(&dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let stale = (frame_index(&name).is_some() && !kept(&name))
                || is_our_tmp(&name)
                || name == GIF_NAME;
            if stale {
                let path = dir.join(&name);
                fs::remove_file(&path).map_err(|e| FrameError::io(&path, e))?;
            }
        }
        writer.last_index = state.last_index;
        writer.summary.frames_written = state.frames_written;
        writer.summary.files = state.files.iter().map(|n| dir.join(n)).collect();
        #[cfg(feature = "vtk")]
        if writer.options.formats.vtk {
            let sync = !writer.options.no_sync;
            writer.pvd_entries = state.pvd_entries.clone();
            if !writer.pvd_entries.is_empty() {
                let pvd = dir.join(PVD_NAME);
                atomic::write_atomic(&pvd, vtk::pvd_text(&writer.pvd_entries).as_bytes(), sync)?;
                writer.summary.pvd = Some(pvd);
            }
        }
        #[cfg(feature = "png")]
        if let Some(gif) = writer.options.formats.gif {
            if state.frames_written > 0 && !writer.options.formats.plain {
                return Err(FrameError::BadOption {
                    field: "FrameFormats::gif",
                    reason: "a resumed GIF is drawn again from the plain frames, which are off"
                        .into(),
                });
            }
            let mut plain: Vec<(u64, PathBuf)> = state
                .files
                .iter()
                .filter(|n| n.ends_with(".txt"))
                .filter_map(|n| frame_index(n).map(|i| (i, dir.join(n))))
                .collect();
            plain.sort();
            for (k, (_, path)) in plain.iter().enumerate() {
                if (k as u64).is_multiple_of(gif.every_nth) {
                    let frame = plain::read_plain_frame(path)?;
                    let image = render_png(&frame, &gif.render)?;
                    if writer.gif.is_none() {
                        writer.gif = Some(GifStream::open(&dir.join(GIF_NAME), &gif)?);
                    }
                    if let Some(stream) = &mut writer.gif {
                        stream.push(image)?;
                    }
                }
            }
        }
        Ok(writer)
    }

    /// The output directory.
    #[must_use]
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Frames written so far.
    #[must_use]
    pub fn frames_written(&self) -> u64 {
        self.summary.frames_written
    }

    /// The path of frame `index` in a format (`"txt"`, `"vtu"` or `"png"`).
    #[must_use]
    pub fn frame_path(&self, index: u64, extension: &str) -> PathBuf {
        self.dir.join(format!("frame_{index:06}.{extension}"))
    }

    /// Writes one frame in every format that is on. The frame is checked first, so a NaN
    /// position writes nothing.
    ///
    /// # Errors
    /// [`FrameError::IndexNotIncreasing`] if `frame.index` is not above the last one written
    /// (it would replace a frame of this run); the errors of [`Frame::validate`]; and
    /// [`FrameError::Io`], `FrameError::Vtk` or `FrameError::Image` naming the file.
    pub fn write(&mut self, frame: &Frame) -> Result<(), FrameError> {
        if let Some(last) = self.last_index
            && frame.index <= last
        {
            return Err(FrameError::IndexNotIncreasing {
                index: frame.index,
                last,
            });
        }
        frame.validate()?;
        let sync = !self.options.no_sync;
        let formats = self.options.formats;
        if formats.plain {
            let path = self.frame_path(frame.index, "txt");
            let text = plain::format_plain_frame(frame)?;
            atomic::write_atomic(&path, text.as_bytes(), sync)?;
            self.summary.files.push(path);
        }
        #[cfg(feature = "vtk")]
        if formats.vtk {
            let path = self.frame_path(frame.index, "vtu");
            let bytes = vtk::vtu_bytes(frame, formats.vtk_compression, &path)?;
            atomic::write_atomic(&path, &bytes, sync)?;
            self.pvd_entries.push((frame.time, file_name(&path)));
            self.summary.files.push(path);
            // The index lists only frames whose file is complete.
            let pvd = self.dir.join(PVD_NAME);
            atomic::write_atomic(&pvd, vtk::pvd_text(&self.pvd_entries).as_bytes(), sync)?;
            self.summary.pvd = Some(pvd);
        }
        #[cfg(feature = "png")]
        if let Some(png) = &formats.png {
            let path = self.frame_path(frame.index, "png");
            let image = render_png(frame, png)?;
            let bytes = encode_png(&image, &path)?;
            atomic::write_atomic(&path, &bytes, sync)?;
            self.summary.files.push(path);
        }
        #[cfg(feature = "png")]
        if let Some(gif) = &formats.gif
            && self.summary.frames_written.is_multiple_of(gif.every_nth)
        {
            let image = render_png(frame, &gif.render)?;
            if self.gif.is_none() {
                self.gif = Some(GifStream::open(&self.dir.join(GIF_NAME), gif)?);
            }
            if let Some(stream) = &mut self.gif {
                stream.push(image)?;
            }
        }
        self.last_index = Some(frame.index);
        self.summary.frames_written += 1;
        Ok(())
    }

    /// Completes the GIF (if any) and returns what was written. Every frame file is already
    /// complete on disk when [`FrameWriter::write`] returns; dropping a writer without `finish`
    /// loses only the GIF.
    ///
    /// # Errors
    /// [`FrameError::Io`] or `FrameError::Image` if the GIF cannot be completed.
    pub fn finish(mut self) -> Result<FrameSummary, FrameError> {
        #[cfg(feature = "png")]
        if let Some(stream) = self.gif.take() {
            let sync = !self.options.no_sync;
            self.summary.gif = Some(stream.finish(sync)?);
        }
        Ok(std::mem::take(&mut self.summary))
    }
}

#[cfg(feature = "png")]
impl Drop for FrameWriter {
    /// A writer dropped without [`FrameWriter::finish`] (an error, a panic) removes its unfinished
    /// GIF, so no temporary file stays behind.
    fn drop(&mut self) {
        if let Some(stream) = self.gif.take() {
            let tmp = stream.tmp.clone();
            drop(stream);
            let _ = fs::remove_file(tmp);
        }
    }
}

#[cfg(feature = "vtk")]
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Renders `frame` and writes it as a PNG at `path`, atomically (temporary file, sync, rename).
/// The encoding is the writer's PNG frames' (fast compression, adaptive filter), which is
/// also what the image crate's `save` does.
///
/// Available with feature `png`.
///
/// # Errors
/// The errors of [`render_png`], and [`FrameError::Io`] or `FrameError::Image` naming the file.
#[cfg(feature = "png")]
pub fn write_png(
    frame: &Frame,
    options: &PngOptions,
    path: impl AsRef<Path>,
) -> Result<(), FrameError> {
    write_png_synced(frame, options, path.as_ref(), true)
}

/// [`write_png`] with the choice of fsync.
#[cfg(feature = "png")]
pub(crate) fn write_png_synced(
    frame: &Frame,
    options: &PngOptions,
    path: &Path,
    sync: bool,
) -> Result<(), FrameError> {
    let image = render_png(frame, options)?;
    let bytes = encode_png(&image, path)?;
    atomic::write_atomic(path, &bytes, sync)
}

/// Writes an image (one [`render_png`] made, perhaps composed further) as a PNG at `path`,
/// atomically, encoded as [`write_png`] does.
///
/// Available with feature `png`.
///
/// # Errors
/// [`FrameError::Io`] or `FrameError::Image` naming the file.
#[cfg(feature = "png")]
pub fn write_png_image(image: &RgbImage, path: impl AsRef<Path>) -> Result<(), FrameError> {
    let path = path.as_ref();
    let bytes = encode_png(image, path)?;
    atomic::write_atomic(path, &bytes, true)
}

/// A PNG's bytes, fast compression (frames are many; size matters less than time).
#[cfg(feature = "png")]
fn encode_png(image: &RgbImage, path: &Path) -> Result<Vec<u8>, FrameError> {
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Adaptive)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|source| FrameError::Image {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(bytes)
}

/// A GIF being encoded into its temporary file, frame by frame, renamed into place at the end.
#[cfg(feature = "png")]
struct GifStream {
    path: PathBuf,
    tmp: PathBuf,
    encoder: GifEncoder<LatchedFile>,
    /// A second handle on the temporary file, to sync it after the encoder is gone.
    file: File,
    error: Arc<Mutex<Option<io::Error>>>,
    delay: Delay,
}

#[cfg(feature = "png")]
impl std::fmt::Debug for GifStream {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GifStream")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

/// A file whose first write error is kept: the GIF encoder writes its trailer on drop and
/// discards errors there, so the writer reads them from the latch instead.
#[cfg(feature = "png")]
struct LatchedFile {
    file: File,
    error: Arc<Mutex<Option<io::Error>>>,
}

#[cfg(feature = "png")]
impl LatchedFile {
    fn latch<T>(&self, result: io::Result<T>) -> io::Result<T> {
        if let Err(e) = &result
            && let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(io::Error::new(e.kind(), e.to_string()));
        }
        result
    }
}

#[cfg(feature = "png")]
impl Write for LatchedFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.file.write(buf);
        self.latch(r)
    }

    fn flush(&mut self) -> io::Result<()> {
        let r = self.file.flush();
        self.latch(r)
    }
}

#[cfg(feature = "png")]
impl GifStream {
    fn open(path: &Path, options: &GifOptions) -> Result<Self, FrameError> {
        let tmp = atomic::tmp_path(path);
        let file = File::create(&tmp).map_err(|e| FrameError::io(&tmp, e))?;
        let second = file.try_clone().map_err(|e| FrameError::io(&tmp, e))?;
        let error = Arc::new(Mutex::new(None));
        // Speed 10 of 1..=30: good palettes at a few ms per small frame.
        let mut encoder = GifEncoder::new_with_speed(
            LatchedFile {
                file,
                error: Arc::clone(&error),
            },
            10,
        );
        encoder
            .set_repeat(Repeat::Infinite)
            .map_err(|source| FrameError::Image {
                path: path.to_path_buf(),
                source,
            })?;
        Ok(Self {
            path: path.to_path_buf(),
            tmp,
            encoder,
            file: second,
            error,
            delay: Delay::from_numer_denom_ms(options.frame_delay_ms, 1),
        })
    }

    fn push(&mut self, image: RgbImage) -> Result<(), FrameError> {
        let rgba = image::DynamicImage::ImageRgb8(image).into_rgba8();
        self.encoder
            .encode_frame(image::Frame::from_parts(rgba, 0, 0, self.delay))
            .map_err(|source| FrameError::Image {
                path: self.path.clone(),
                source,
            })
    }

    fn finish(self, sync: bool) -> Result<PathBuf, FrameError> {
        let Self {
            path,
            tmp,
            encoder,
            file,
            error,
            ..
        } = self;
        // Dropping the encoder writes the GIF trailer.
        drop(encoder);
        let latched = error.lock().ok().and_then(|mut e| e.take());
        if let Some(e) = latched {
            let _ = fs::remove_file(&tmp);
            return Err(FrameError::io(&tmp, e));
        }
        if sync {
            file.sync_all().map_err(|e| FrameError::io(&tmp, e))?;
        }
        drop(file);
        atomic::commit(&tmp, &path, sync)?;
        Ok(path)
    }
}
