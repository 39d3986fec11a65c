//! Loader errors and warnings, each naming the place in the input (`file:line`).

use std::fmt;
use std::path::PathBuf;

/// A place in an input file: `file:line`, or `file:line:column` where the column is known
/// (TOML values), a byte offset in a binary file (`file, byte N`: binary PLY, GLB), or a JSON
/// pointer into a glTF document (`file#/meshes/3/primitives/0/indices`, RFC 6901's URI fragment
/// form). Lines, columns count from 1; byte offsets from 0.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file name as given to the loader (for messages only).
    pub file: String,
    /// Where in the file.
    pub place: Place,
}

/// Where in a file a [`Location`] points.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Place {
    /// A line of a text file, from 1, and the column in characters, from 1, where known.
    Line {
        /// Line number, from 1.
        line: u32,
        /// Column in characters, from 1, where known.
        column: Option<u32>,
    },
    /// A byte offset, from 0, in a binary file.
    Byte(u64),
    /// A JSON pointer (RFC 6901) into a JSON document: `/meshes/3/primitives/0/indices`, or
    /// empty for the whole document.
    Pointer(String),
}

impl Location {
    /// `file:line`.
    #[must_use]
    pub fn line(file: &str, line: u32) -> Location {
        Location { file: file.to_owned(), place: Place::Line { line, column: None } }
    }

    /// `file, byte offset`.
    #[must_use]
    pub fn byte(file: &str, offset: u64) -> Location {
        Location { file: file.to_owned(), place: Place::Byte(offset) }
    }

    /// `file#pointer`, a JSON pointer such as `/meshes/3/primitives/0/indices`.
    #[must_use]
    pub fn pointer(file: &str, pointer: impl Into<String>) -> Location {
        Location { file: file.to_owned(), place: Place::Pointer(pointer.into()) }
    }

    /// The line number, for a place in a text file.
    #[must_use]
    pub fn line_number(&self) -> Option<u32> {
        match self.place {
            Place::Line { line, .. } => Some(line),
            _ => None,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.place {
            Place::Line { line, column: Some(col) } => write!(f, "{}:{line}:{col}", self.file),
            Place::Line { line, column: None } => write!(f, "{}:{line}", self.file),
            Place::Byte(offset) => write!(f, "{}, byte {offset}", self.file),
            Place::Pointer(p) => write!(f, "{}#{p}", self.file),
        }
    }
}

/// Why a scene or model could not be loaded. Every variant that concerns the contents of a file
/// displays as `file:line: message`.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A file could not be read. `at` is where it was referenced (a `file = ` key, an
    /// `mtllib`), if anywhere.
    #[error("{}cannot read {}", prefix(.at), .path.display())]
    Io {
        /// Where the file was referenced, if it was.
        at: Option<Location>,
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// The file's extension names no format the loader knows.
    #[error("{}: unknown scene format (expected .toml, .obj or .ply)", .path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The bytes are not text in an encoding the loader reads (UTF-8, or UTF-16 with a BOM).
    #[error("{at}: {message}")]
    Encoding {
        /// Where decoding failed.
        at: Location,
        /// What was wrong.
        message: String,
    },
    /// Malformed TOML, an unknown key or a value of the wrong type (from the TOML parser).
    #[error("{at}: {message}")]
    Toml {
        /// Where the parser stopped.
        at: Location,
        /// The parser's message.
        message: String,
    },
    /// A malformed OBJ, MTL or patch-file line.
    #[error("{at}: {message}")]
    Syntax {
        /// The line.
        at: Location,
        /// What was wrong.
        message: String,
    },
    /// A well-formed value outside its allowed range, or a combination that makes no sense.
    #[error("{at}: {message}")]
    Invalid {
        /// The value.
        at: Location,
        /// What was wrong, with the allowed range or limit.
        message: String,
    },
    /// An object names a material that is not defined.
    #[error("{at}: unknown material `{name}`{}", known_list(.known))]
    UnknownMaterial {
        /// The reference.
        at: Location,
        /// The name given.
        name: String,
        /// The names defined, for the message.
        known: Vec<String>,
    },
    /// The input describes nothing to draw.
    #[error("{at}: {message}")]
    Empty {
        /// The file (line 1) or the statement that left nothing.
        at: Location,
        /// What was missing.
        message: String,
    },
}

impl SceneError {
    /// The place the error names, if it names one (every variant but an unreferenced
    /// unreadable file and an unknown format).
    #[must_use]
    pub fn location(&self) -> Option<&Location> {
        match self {
            SceneError::Io { at, .. } => at.as_ref(),
            SceneError::UnknownFormat { .. } => None,
            SceneError::Encoding { at, .. }
            | SceneError::Toml { at, .. }
            | SceneError::Syntax { at, .. }
            | SceneError::Invalid { at, .. }
            | SceneError::UnknownMaterial { at, .. }
            | SceneError::Empty { at, .. } => Some(at),
        }
    }
}

fn prefix(at: &Option<Location>) -> String {
    at.as_ref().map(|a| format!("{a}: ")).unwrap_or_default()
}

fn known_list(names: &[String]) -> String {
    if names.is_empty() {
        " (no materials are defined)".to_owned()
    } else {
        let list: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        format!(" (defined: {})", list.join(", "))
    }
}

/// Something the loader accepted but changed or ignored (a missing MTL file, an unsupported
/// statement, dropped degenerate triangles). Displays as `file:line: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// Where.
    pub at: Location,
    /// What was done about it.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.at, self.message)
    }
}

/// Byte offsets to line and column, for messages about TOML values (whose parser reports spans).
pub(crate) struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    /// The location of byte `offset` of `text` (the text this index was built from).
    pub(crate) fn locate(&self, file: &str, text: &str, offset: usize) -> Location {
        let offset = offset.min(text.len());
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        // The column counts characters; a span never starts inside a character.
        let column = text.get(start..offset).map_or(1, |s| s.chars().count() + 1);
        Location { file: file.to_owned(), place: Place::Line { line: line as u32, column: Some(column as u32) } }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_displays_as_file_line_and_column() {
        assert_eq!(Location::line("a.obj", 3).to_string(), "a.obj:3");
        let at = Location { file: "s.toml".into(), place: Place::Line { line: 2, column: Some(7) } };
        assert_eq!(at.to_string(), "s.toml:2:7");
        assert_eq!(Location::byte("b.ply", 1234).to_string(), "b.ply, byte 1234");
        assert_eq!(Location::pointer("m.gltf", "/meshes/0").to_string(), "m.gltf#/meshes/0");
    }

    #[test]
    fn line_index_counts_lines_and_characters() {
        let text = "a = 1\nbé = 2\n";
        let idx = LineIndex::new(text);
        assert_eq!(idx.locate("f", text, 0).to_string(), "f:1:1");
        let off = text.find('2').unwrap();
        assert_eq!(idx.locate("f", text, off).to_string(), "f:2:6");
        assert_eq!(idx.locate("f", text, text.len()).to_string(), "f:3:1");
    }

    #[test]
    fn unknown_material_lists_the_known_ones() {
        let e = SceneError::UnknownMaterial {
            at: Location::line("s.toml", 4),
            name: "gold".into(),
            known: vec!["red".into(), "blue".into()],
        };
        assert_eq!(e.to_string(), "s.toml:4: unknown material `gold` (defined: `red`, `blue`)");
    }
}
