//! Reading a scene file: RON through serde, with the failing field's path and position.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use crate::SceneFile;
use crate::error::{Location, SceneError};
use crate::path::{FieldPath, locate, ron_options, skip_blank};

/// Where a document came from: the name errors give, the folder relative mesh paths are taken
/// from, and the text, to find the line of an entry refused when it is built.
#[derive(Clone, Debug, Default)]
pub(crate) struct Origin {
    pub(crate) name: String,
    pub(crate) dir: PathBuf,
    pub(crate) text: Option<Arc<str>>,
}

/// Where a document came from is not part of it.
impl PartialEq for Origin {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Origin {
    /// The place of `path` in the text (its line and column when it can be found).
    pub(crate) fn at(&self, path: &FieldPath) -> Location {
        Location {
            file: self.name.clone(),
            position: self.text.as_deref().and_then(|t| locate(t, path)),
        }
    }
}

impl SceneFile {
    /// Reads the scene file at `path`; mesh files named in it are taken from its folder.
    ///
    /// # Errors
    /// [`SceneError::Read`] when the file cannot be read; as [`from_str`](Self::from_str).
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read {
            file: path.to_owned(),
            source,
        })?;
        let mut scene = Self::from_str(&text, &path.display().to_string())?;
        scene.origin.dir = path.parent().map(Path::to_owned).unwrap_or_default();
        Ok(scene)
    }

    /// Parses a scene document; `origin_name` is the name its errors give (a file name).
    /// Mesh files named in it are taken from the current directory (see
    /// [`with_base_dir`](Self::with_base_dir)).
    ///
    /// # Errors
    /// [`SceneError::Parse`] with the line and column, the field path (`bodies[1].shape.radius`)
    /// and what was expected: bad syntax, an unknown field (every struct refuses them), a
    /// missing one, a value of the wrong type.
    pub fn from_str(text: &str, origin_name: &str) -> Result<Self, SceneError> {
        let fail = |path: FieldPath, e: ron::error::SpannedError| SceneError::Parse {
            at: Location {
                file: origin_name.to_owned(),
                position: Some(skip_blank(text, e.span.start.line, e.span.start.col)),
            },
            path: path.to_string(),
            message: e.code.to_string(),
        };
        let mut de = ron::Deserializer::from_str_with_options(text, &ron_options())
            .map_err(|e| fail(FieldPath::root(), e))?;
        let mut track = serde_path_to_error::Track::new();
        let parsed =
            SceneFile::deserialize(serde_path_to_error::Deserializer::new(&mut de, &mut track));
        let mut scene = match parsed {
            Ok(scene) => scene,
            Err(e) => {
                let path = FieldPath::from_tracked(&track.path());
                return Err(fail(path, de.span_error(e)));
            }
        };
        de.end()
            .map_err(|e| fail(FieldPath::root(), de.span_error(e)))?;
        scene.origin = Origin {
            name: origin_name.to_owned(),
            dir: PathBuf::new(),
            text: Some(text.into()),
        };
        Ok(scene)
    }

    /// The same document, with mesh files taken from `dir`.
    #[must_use]
    pub fn with_base_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.origin.dir = dir.into();
        self
    }

    /// The name its errors give (the file's path, or the name given to
    /// [`from_str`](Self::from_str)).
    #[must_use]
    pub fn origin_name(&self) -> &str {
        &self.origin.name
    }

    /// The document as RON text (comments are not kept).
    ///
    /// # Errors
    /// A ron error; none is expected for a document that was read from a file.
    pub fn to_ron(&self) -> Result<String, ron::Error> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
    }
}
