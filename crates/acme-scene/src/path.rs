//! Field paths (`bodies[1].shape.radius`) and finding where one starts in a scene file's text.
//!
//! Parse errors come with ron's position. An entry refused later, when the scene is built, has
//! only its path; [`locate`] finds its line and column by reading the text again with a probe
//! that walks the path and stops at the entry's first character.

use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};

/// One step of a field path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Seg {
    /// A struct field (or map key).
    Field(String),
    /// An element of a list.
    Index(usize),
}

/// A path from the document to one of its values; enum variant names are not part of it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct FieldPath(Vec<Seg>);

impl FieldPath {
    /// The document itself.
    pub(crate) fn root() -> Self {
        Self::default()
    }

    /// This path's field `name`.
    pub(crate) fn field(&self, name: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Field(name.to_owned()));
        p
    }

    /// This path's element `i`.
    pub(crate) fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Index(i));
        p
    }

    /// From serde_path_to_error's path, without its enum variant segments.
    pub(crate) fn from_tracked(path: &serde_path_to_error::Path) -> Self {
        use serde_path_to_error::Segment;
        Self(
            path.iter()
                .filter_map(|s| match s {
                    Segment::Seq { index } => Some(Seg::Index(*index)),
                    Segment::Map { key } => Some(Seg::Field(key.clone())),
                    Segment::Enum { .. } | Segment::Unknown => None,
                })
                .collect(),
        )
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str(".");
        }
        for (k, seg) in self.0.iter().enumerate() {
            match seg {
                Seg::Field(name) if k == 0 => f.write_str(name)?,
                Seg::Field(name) => write!(f, ".{name}")?,
                Seg::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

/// The ron options every scene file is read with: `Some` may be left out (`IMPLICIT_SOME`).
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// The message the probe stops with.
const FOUND: &str = "acme-scene: probe reached the path";

/// The line and column (1-based) where the value at `path` starts in `text`, or where its
/// longest prefix that can be found starts (the document's start at least).
pub(crate) fn locate(text: &str, path: &FieldPath) -> Option<(usize, usize)> {
    (0..=path.0.len())
        .rev()
        .find_map(|n| probe(text, &path.0[..n]))
}

fn probe(text: &str, target: &[Seg]) -> Option<(usize, usize)> {
    match ron_options().from_str_seed(text, Probe(target)) {
        Err(e) if e.code == ron::Error::Message(FOUND.into()) => {
            Some(skip_blank(text, e.span.end.line, e.span.end.col))
        }
        _ => None,
    }
}

/// The first position at or after (`line`, `col`) that is not blank or in a comment.
pub(crate) fn skip_blank(text: &str, line: usize, col: usize) -> (usize, usize) {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let start = start
        + text[start.min(text.len())..]
            .chars()
            .take(col.saturating_sub(1))
            .map(char::len_utf8)
            .sum::<usize>();
    let mut rest = &text[start.min(text.len())..];
    loop {
        let trimmed = rest.trim_start();
        if let Some(comment) = trimmed.strip_prefix("//") {
            rest = comment.find('\n').map_or("", |n| &comment[n..]);
        } else if let Some(comment) = trimmed.strip_prefix("/*") {
            rest = comment.find("*/").map_or("", |n| &comment[n + 2..]);
        } else {
            rest = trimmed;
            break;
        }
    }
    let before = &text[..text.len() - rest.len()];
    let line = 1 + before.matches('\n').count();
    let col = 1 + before.chars().rev().take_while(|&c| c != '\n').count();
    (line, col)
}

/// Walks `0` through the document; stops with [`FOUND`] before the value it names.
struct Probe<'a>(&'a [Seg]);

impl<'de> DeserializeSeed<'de> for Probe<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        if self.0.is_empty() {
            return Err(de::Error::custom(FOUND));
        }
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Probe<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any value")
    }

    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_none<E>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.deserialize(d)
    }

    fn visit_newtype_struct<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.deserialize(d)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0;
        loop {
            let more = if self.0.first() == Some(&Seg::Index(i)) {
                seq.next_element_seed(Probe(&self.0[1..]))?.is_some()
            } else {
                seq.next_element::<IgnoredAny>()?.is_some()
            };
            if !more {
                return Ok(());
            }
            i += 1;
        }
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(Key(key)) = map.next_key::<Key>()? {
            match (&self.0[0], key) {
                (Seg::Field(want), Some(k)) if *want == k => {
                    map.next_value_seed(Probe(&self.0[1..]))?;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        Ok(())
    }
}

/// A map key: its text when it is a string or an identifier.
struct Key(Option<String>);

impl<'de> de::Deserialize<'de> for Key {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Key;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a key")
            }
            fn visit_str<E>(self, s: &str) -> Result<Key, E> {
                Ok(Key(Some(s.to_owned())))
            }
            fn visit_bool<E>(self, _: bool) -> Result<Key, E> {
                Ok(Key(None))
            }
            fn visit_i64<E>(self, _: i64) -> Result<Key, E> {
                Ok(Key(None))
            }
            fn visit_u64<E>(self, _: u64) -> Result<Key, E> {
                Ok(Key(None))
            }
            fn visit_f64<E>(self, _: f64) -> Result<Key, E> {
                Ok(Key(None))
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "Scene(\n  // a comment\n  bodies: [\n    (name: \"a\"),\n    ( name: \"b\", shape: Sphere(radius: 2.0) ),\n  ],\n)\n";

    #[test]
    fn paths_print_as_written() {
        let p = FieldPath::root().field("bodies").index(1).field("shape");
        assert_eq!(p.to_string(), "bodies[1].shape");
        assert_eq!(FieldPath::root().to_string(), ".");
    }

    #[test]
    fn locate_finds_list_elements_and_fields_past_comments() {
        let bodies = FieldPath::root().field("bodies");
        assert_eq!(locate(TEXT, &bodies), Some((3, 11)));
        assert_eq!(locate(TEXT, &bodies.index(0)), Some((4, 5)));
        assert_eq!(locate(TEXT, &bodies.index(1)), Some((5, 5)));
        let radius = bodies.index(1).field("shape").field("radius");
        assert_eq!(locate(TEXT, &radius), Some((5, 40)));
    }

    #[test]
    fn locate_falls_back_to_the_longest_prefix_found() {
        let missing = FieldPath::root().field("bodies").index(1).field("material");
        assert_eq!(locate(TEXT, &missing), Some((5, 5)));
        // Text that does not parse still has a start.
        assert_eq!(locate("  not ron (", &missing), Some((1, 3)));
    }
}
