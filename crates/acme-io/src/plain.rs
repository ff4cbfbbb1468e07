//! The plain text frame format (version 1), the thesis's frame file made self-describing. The
//! specification is in the module doc of `frames` and in docs/frames.md.

use std::fmt::Write as _;
use std::path::Path;

use acme_shape::{Dim, Real, Vector};

use crate::{Frame, FrameBody, FrameError, atomic};

/// The first word of every plain frame file.
pub(crate) const MAGIC: &str = "acme-frame";
/// The format version this code writes and reads.
pub(crate) const VERSION: u32 = 1;

/// The frame as plain text. Numbers use `{:e}`, Rust's shortest representation that parses back
/// to the same bits.
///
/// # Errors
/// As [`Frame::validate`]: a non-finite position, mismatched class flags or a name with a line
/// break is refused rather than written.
pub fn format_plain_frame(frame: &Frame) -> Result<String, FrameError> {
    frame.validate()?;
    // About 3 × 24 bytes per particle.
    let mut s = String::with_capacity(256 + 72 * frame.particle_count());
    let (lo, hi) = frame.extents;
    // `write!` into a String cannot fail.
    let _ = writeln!(s, "{MAGIC} {VERSION}");
    let _ = writeln!(s, "index {}", frame.index);
    let _ = writeln!(s, "step {}", frame.step);
    let _ = writeln!(s, "time {:e}", frame.time);
    let _ = writeln!(s, "dim {}", frame.dim.count());
    let _ = writeln!(
        s,
        "extents {:e} {:e} {:e} {:e} {:e} {:e}",
        lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
    );
    let _ = writeln!(s, "bodies {}", frame.bodies.len());
    for (b, body) in frame.bodies.iter().enumerate() {
        let [r, g, bl] = body.color;
        let _ = writeln!(s, "body {b}");
        let _ = writeln!(s, "name {}", body.name);
        let _ = writeln!(s, "color {r} {g} {bl}");
        match &body.peripheral {
            None => {
                let _ = writeln!(s, "particles {}", body.positions.len());
                for p in &body.positions {
                    let _ = writeln!(s, "{:e} {:e} {:e}", p.x, p.y, p.z);
                }
            }
            Some(flags) => {
                let _ = writeln!(s, "particles {} classes", body.positions.len());
                for (p, &peripheral) in body.positions.iter().zip(flags) {
                    let class = if peripheral { 'p' } else { 'i' };
                    let _ = writeln!(s, "{:e} {:e} {:e} {class}", p.x, p.y, p.z);
                }
            }
        }
    }
    s.push_str("end\n");
    Ok(s)
}

/// Writes the frame as a plain file at `path`, atomically (temporary file, sync, rename).
///
/// # Errors
/// As [`format_plain_frame`], or [`FrameError::Io`] naming the file.
pub fn write_plain_frame(frame: &Frame, path: &Path) -> Result<(), FrameError> {
    let text = format_plain_frame(frame)?;
    atomic::write_atomic(path, text.as_bytes(), true)
}

/// Reads a plain frame file written by [`write_plain_frame`] (or by any program following the
/// format); positions come back bit for bit.
///
/// # Errors
/// [`FrameError::Io`] if the file cannot be read, and [`FrameError::Parse`] with the line number
/// if it does not follow the format: a missing `end` (a truncated file), a non-finite number, or
/// content [`Frame::validate`] refuses.
pub fn read_plain_frame(path: &Path) -> Result<Frame, FrameError> {
    let text = std::fs::read_to_string(path).map_err(|e| FrameError::io(path, e))?;
    parse_inner(&text).map_err(|(line, reason)| FrameError::Parse {
        path: Some(path.to_path_buf()),
        line,
        reason,
    })
}

/// Parses a plain frame from a string (as [`read_plain_frame`], without the file).
///
/// # Errors
/// [`FrameError::Parse`] with the line number.
pub fn parse_plain_frame(text: &str) -> Result<Frame, FrameError> {
    parse_inner(text).map_err(|(line, reason)| FrameError::Parse {
        path: None,
        line,
        reason,
    })
}

type ParseResult<T> = Result<T, (usize, String)>;

/// Lines with their 1-based numbers; a trailing `\r` (a file checked out on Windows) is dropped.
struct Lines<'a> {
    inner: std::iter::Enumerate<std::str::Lines<'a>>,
    last: usize,
}

impl<'a> Lines<'a> {
    fn next_line(&mut self, what: &str) -> ParseResult<(usize, &'a str)> {
        match self.inner.next() {
            Some((i, l)) => {
                self.last = i + 1;
                Ok((i + 1, l.strip_suffix('\r').unwrap_or(l)))
            }
            None => Err((
                self.last + 1,
                format!("file ends where {what} was expected (truncated?)"),
            )),
        }
    }

    /// The next line, which must be `key rest`; returns `rest`.
    fn keyed(&mut self, key: &str) -> ParseResult<(usize, &'a str)> {
        let (n, line) = self.next_line(&format!("`{key}`"))?;
        let rest = match line.strip_prefix(key) {
            Some("") => "",
            Some(r) if r.starts_with(' ') => &r[1..],
            _ => return Err((n, format!("expected `{key} ...`, found {line:?}"))),
        };
        Ok((n, rest))
    }
}

fn number<T: std::str::FromStr>(n: usize, word: &str, what: &str) -> ParseResult<T> {
    word.parse::<T>()
        .map_err(|_| (n, format!("{what}: {word:?} is not a valid number")))
}

/// Exactly `count` whitespace-separated words.
fn words<'a>(n: usize, rest: &'a str, count: usize, what: &str) -> ParseResult<Vec<&'a str>> {
    let w: Vec<&str> = rest.split_ascii_whitespace().collect();
    if w.len() == count {
        Ok(w)
    } else {
        Err((
            n,
            format!("{what}: expected {count} values, found {}", w.len()),
        ))
    }
}

fn real(n: usize, word: &str, what: &str) -> ParseResult<Real> {
    let x: Real = number(n, word, what)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err((n, format!("{what}: {word:?} is not finite")))
    }
}

fn parse_inner(text: &str) -> ParseResult<Frame> {
    let mut lines = Lines {
        inner: text.lines().enumerate(),
        last: 0,
    };
    let (n, rest) = lines.keyed(MAGIC).map_err(|(n, _)| {
        (
            n,
            format!("not an acme plain frame (the first line must be `{MAGIC} {VERSION}`)"),
        )
    })?;
    let version: u32 = number(n, rest.trim(), "format version")?;
    if version != VERSION {
        return Err((
            n,
            format!("format version {version} is not supported (this reader knows {VERSION})"),
        ));
    }
    let (n, rest) = lines.keyed("index")?;
    let index: u64 = number(n, rest.trim(), "index")?;
    let (n, rest) = lines.keyed("step")?;
    let step: u64 = number(n, rest.trim(), "step")?;
    let (n, rest) = lines.keyed("time")?;
    let time = real(n, rest.trim(), "time")?;
    let (n, rest) = lines.keyed("dim")?;
    let dim = match rest.trim() {
        "2" => Dim::Two,
        "3" => Dim::Three,
        other => return Err((n, format!("dim must be 2 or 3, found {other:?}"))),
    };
    let (n, rest) = lines.keyed("extents")?;
    let e = words(n, rest, 6, "extents")?;
    let mut ext = [0.0; 6];
    for (v, w) in ext.iter_mut().zip(&e) {
        *v = real(n, w, "extents")?;
    }
    let extents = (
        Vector::new(ext[0], ext[1], ext[2]),
        Vector::new(ext[3], ext[4], ext[5]),
    );
    let (n, rest) = lines.keyed("bodies")?;
    let body_count: usize = number(n, rest.trim(), "bodies")?;
    // Never trust a count to size an allocation: a corrupt file could claim 10^18 bodies.
    let mut bodies = Vec::with_capacity(body_count.min(1024));
    for b in 0..body_count {
        let (n, rest) = lines.keyed("body")?;
        let id: usize = number(n, rest.trim(), "body")?;
        if id != b {
            return Err((n, format!("expected body {b}, found body {id}")));
        }
        let (_, name) = lines.keyed("name")?;
        let (n, rest) = lines.keyed("color")?;
        let c = words(n, rest, 3, "color")?;
        let mut color = [0u8; 3];
        for (v, w) in color.iter_mut().zip(&c) {
            *v = number(n, w, "color (0 to 255)")?;
        }
        let (n, rest) = lines.keyed("particles")?;
        let (count, classes) = match rest.split_ascii_whitespace().collect::<Vec<_>>()[..] {
            [c] => (number::<usize>(n, c, "particles")?, false),
            [c, "classes"] => (number::<usize>(n, c, "particles")?, true),
            _ => {
                return Err((
                    n,
                    format!(
                        "expected `particles <count>` or `particles <count> classes`, found {rest:?}"
                    ),
                ));
            }
        };
        let mut positions = Vec::with_capacity(count.min(1 << 20));
        let mut flags = Vec::with_capacity(if classes { count.min(1 << 20) } else { 0 });
        for _ in 0..count {
            let (n, line) = lines.next_line("a particle position")?;
            let w = words(n, line, if classes { 4 } else { 3 }, "particle")?;
            positions.push(Vector::new(
                real(n, w[0], "x")?,
                real(n, w[1], "y")?,
                real(n, w[2], "z")?,
            ));
            if classes {
                flags.push(match w[3] {
                    "p" => true,
                    "i" => false,
                    other => {
                        return Err((
                            n,
                            format!("particle class must be `p` or `i`, found {other:?}"),
                        ));
                    }
                });
            }
        }
        bodies.push(FrameBody {
            name: name.to_string(),
            color,
            positions,
            peripheral: classes.then_some(flags),
        });
    }
    let (n, rest) = lines.next_line("`end`")?;
    if rest != "end" {
        return Err((n, format!("expected `end`, found {rest:?}")));
    }
    if let Some((i, extra)) = lines.inner.find(|(_, l)| !l.trim().is_empty()) {
        return Err((i + 1, format!("unexpected text after `end`: {extra:?}")));
    }
    let frame = Frame {
        index,
        step,
        time,
        dim,
        extents,
        bodies,
    };
    frame.validate().map_err(|e| (n, e.to_string()))?;
    Ok(frame)
}
