//! The plain text frame format (version 2; version 1 is still read), the thesis's frame file
//! made self-describing. The specification is in the crate doc and in docs/frames.md.

use std::fmt::Write as _;
use std::path::Path;

use acme_shape::{Dim, Real, Vector};

use crate::{Frame, FrameBody, FrameError, atomic};

/// The first word of every plain frame file.
pub(crate) const MAGIC: &str = "acme-frame";
/// The format version this code writes.
pub(crate) const VERSION: u32 = 2;
/// The versions this code reads: 1 (positions and classes) and 2 (named columns).
const READS: [u32; 2] = [1, 2];

/// One column group of a version-2 particle line: a name per component.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Column {
    Position,
    Class,
    Velocity,
    Displacement,
    Strain,
    Damage,
    Stress,
}

impl Column {
    /// Every group, in the order the writer puts them.
    const ALL: [Column; 7] = [
        Column::Position,
        Column::Class,
        Column::Velocity,
        Column::Displacement,
        Column::Strain,
        Column::Damage,
        Column::Stress,
    ];

    /// The column names of the group's components.
    fn names(self) -> &'static [&'static str] {
        match self {
            Column::Position => &["x", "y", "z"],
            Column::Class => &["class"],
            Column::Velocity => &["vx", "vy", "vz"],
            Column::Displacement => &["ux", "uy", "uz"],
            Column::Strain => &["strain"],
            Column::Damage => &["damage"],
            Column::Stress => &["sxx", "syy", "szz", "syz", "sxz", "sxy"],
        }
    }

    /// Whether `body` has this group.
    fn present(self, body: &FrameBody) -> bool {
        let f = &body.fields;
        match self {
            Column::Position => true,
            Column::Class => body.peripheral.is_some(),
            Column::Velocity => f.velocity.is_some(),
            Column::Displacement => f.displacement.is_some(),
            Column::Strain => f.strain.is_some(),
            Column::Damage => f.damage.is_some(),
            Column::Stress => f.stress.is_some(),
        }
    }
}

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
        let _ = writeln!(s, "particles {}", body.positions.len());
        let groups: Vec<Column> = Column::ALL
            .into_iter()
            .filter(|c| c.present(body))
            .collect();
        let names: Vec<&str> = groups.iter().flat_map(|c| c.names()).copied().collect();
        let _ = writeln!(s, "columns {}", names.join(" "));
        let f = &body.fields;
        for (i, p) in body.positions.iter().enumerate() {
            let _ = write!(s, "{:e} {:e} {:e}", p.x, p.y, p.z);
            // Validated above: every present field has one value per particle.
            if let Some(flags) = &body.peripheral {
                s.push_str(if flags[i] { " p" } else { " i" });
            }
            for v in [&f.velocity, &f.displacement].into_iter().flatten() {
                let _ = write!(s, " {:e} {:e} {:e}", v[i].x, v[i].y, v[i].z);
            }
            for v in [&f.strain, &f.damage].into_iter().flatten() {
                let _ = write!(s, " {:e}", v[i]);
            }
            if let Some(stress) = &f.stress {
                for c in stress[i] {
                    let _ = write!(s, " {c:e}");
                }
            }
            s.push('\n');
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
    if !READS.contains(&version) {
        return Err((
            n,
            format!("format version {version} is not supported (this reader knows 1 and 2)"),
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
        let body = if version == 1 {
            parse_v1_particles(&mut lines, n, rest)?
        } else {
            let count: usize = number(n, rest.trim(), "particles")?;
            parse_columns(&mut lines, count)?
        };
        bodies.push(FrameBody {
            name: name.to_string(),
            color,
            ..body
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

/// A version-1 particle block: `particles N [classes]`, then `x y z [c]` lines.
fn parse_v1_particles(lines: &mut Lines<'_>, n: usize, rest: &str) -> ParseResult<FrameBody> {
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
            flags.push(class(n, w[3])?);
        }
    }
    let mut body = FrameBody::new("", [0; 3], positions);
    body.peripheral = classes.then_some(flags);
    Ok(body)
}

fn class(n: usize, word: &str) -> ParseResult<bool> {
    match word {
        "p" => Ok(true),
        "i" => Ok(false),
        other => Err((
            n,
            format!("particle class must be `p` or `i`, found {other:?}"),
        )),
    }
}

/// A version-2 particle block after `particles N`: the `columns` line, then N lines of those
/// columns. Groups may come in any order; each must be complete, once, and x y z present.
fn parse_columns(lines: &mut Lines<'_>, count: usize) -> ParseResult<FrameBody> {
    let (n, rest) = lines.keyed("columns")?;
    let names: Vec<&str> = rest.split_ascii_whitespace().collect();
    // Each group's first column index; its components follow it in order.
    let mut groups: Vec<(Column, usize)> = Vec::new();
    let mut i = 0;
    while i < names.len() {
        let Some(group) = Column::ALL.into_iter().find(|c| c.names()[0] == names[i]) else {
            return Err((
                n,
                format!(
                    "unknown column {:?} (columns: x y z class vx vy vz ux uy uz strain damage \
                     sxx syy szz syz sxz sxy)",
                    names[i]
                ),
            ));
        };
        let want = group.names();
        if names.get(i..i + want.len()) != Some(want) {
            return Err((
                n,
                format!("column {:?} must be followed by {:?}", names[i], &want[1..]),
            ));
        }
        if groups.iter().any(|(g, _)| *g == group) {
            return Err((n, format!("column {:?} appears twice", names[i])));
        }
        groups.push((group, i));
        i += want.len();
    }
    if !groups.iter().any(|(g, _)| *g == Column::Position) {
        return Err((n, "the columns must include x y z".into()));
    }
    let cap = count.min(1 << 20);
    fn vec_if<T>(groups: &[(Column, usize)], c: Column, cap: usize) -> Option<Vec<T>> {
        groups
            .iter()
            .any(|(g, _)| *g == c)
            .then(|| Vec::with_capacity(cap))
    }
    let mut body = FrameBody::new("", [0; 3], Vec::with_capacity(cap));
    body.peripheral = vec_if(&groups, Column::Class, cap);
    let f = &mut body.fields;
    f.velocity = vec_if(&groups, Column::Velocity, cap);
    f.displacement = vec_if(&groups, Column::Displacement, cap);
    f.strain = vec_if(&groups, Column::Strain, cap);
    f.damage = vec_if(&groups, Column::Damage, cap);
    f.stress = vec_if(&groups, Column::Stress, cap);
    for _ in 0..count {
        let (n, line) = lines.next_line("a particle line")?;
        let w = words(n, line, names.len(), "particle")?;
        let vector = |at: usize, what: &str| -> ParseResult<Vector> {
            Ok(Vector::new(
                real(n, w[at], what)?,
                real(n, w[at + 1], what)?,
                real(n, w[at + 2], what)?,
            ))
        };
        for &(group, at) in &groups {
            let f = &mut body.fields;
            match group {
                Column::Position => body.positions.push(vector(at, "position")?),
                Column::Class => {
                    let flag = class(n, w[at])?;
                    if let Some(all) = body.peripheral.as_mut() {
                        all.push(flag);
                    }
                }
                Column::Velocity => {
                    let v = vector(at, "velocity")?;
                    if let Some(all) = f.velocity.as_mut() {
                        all.push(v);
                    }
                }
                Column::Displacement => {
                    let v = vector(at, "displacement")?;
                    if let Some(all) = f.displacement.as_mut() {
                        all.push(v);
                    }
                }
                Column::Strain => {
                    let x = real(n, w[at], "strain")?;
                    if let Some(all) = f.strain.as_mut() {
                        all.push(x);
                    }
                }
                Column::Damage => {
                    let x = real(n, w[at], "damage")?;
                    if let Some(all) = f.damage.as_mut() {
                        all.push(x);
                    }
                }
                Column::Stress => {
                    let mut t = [0.0; 6];
                    for (k, c) in t.iter_mut().enumerate() {
                        *c = real(n, w[at + k], "stress")?;
                    }
                    if let Some(all) = f.stress.as_mut() {
                        all.push(t);
                    }
                }
            }
        }
    }
    Ok(body)
}
