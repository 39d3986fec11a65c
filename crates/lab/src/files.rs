//! The files a lab scene is read from: those the page fetched (presets) or the user dropped,
//! held in memory and looked up by path with `.` and `..` resolved.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

use illum_scene::FileSource;

use crate::LabError;

/// The largest file the lab takes: 64 MiB, far above the bundled models (the bunny is 200 kB)
/// and well below what a browser tab can hold twice (the text and the parsed mesh).
pub const MAX_FILE_BYTES: usize = 64 << 20;
/// The most files one drop may hold.
pub const MAX_FILES: usize = 64;

/// Files by path, in memory.
#[derive(Clone, Debug, Default)]
pub struct LabFiles {
    files: BTreeMap<PathBuf, Vec<u8>>,
}

impl LabFiles {
    /// No files.
    #[must_use]
    pub fn new() -> LabFiles {
        LabFiles::default()
    }

    /// Adds (or replaces) `name`.
    ///
    /// # Errors
    /// [`LabError::FileTooLarge`] over [`MAX_FILE_BYTES`], [`LabError::TooManyFiles`] past
    /// [`MAX_FILES`]; nothing is added then.
    pub fn insert(&mut self, name: &str, bytes: Vec<u8>) -> Result<(), LabError> {
        if bytes.len() > MAX_FILE_BYTES {
            return Err(LabError::FileTooLarge { name: name.to_owned(), bytes: bytes.len() });
        }
        let path = normalize(Path::new(name));
        if !self.files.contains_key(&path) && self.files.len() >= MAX_FILES {
            return Err(LabError::TooManyFiles);
        }
        self.files.insert(path, bytes);
        Ok(())
    }

    /// The file names, sorted.
    pub fn names(&self) -> impl Iterator<Item = String> + '_ {
        self.files.keys().map(|p| p.display().to_string())
    }

    /// The file to load first: the first scene file (`.toml`) if there is one, else the first
    /// Wavefront model (`.obj`).
    #[must_use]
    pub fn main_file(&self) -> Option<String> {
        let with = |ext: &str| self.files.keys().find(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext)));
        with("toml").or_else(|| with("obj")).map(|p| p.display().to_string())
    }
}

impl FileSource for LabFiles {
    /// The file at `path`, or, failing that, the dropped file of the same name: a user drops a
    /// scene with its model side by side even where the scene names it `../models/x.obj`.
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        let path = normalize(path);
        if let Some(bytes) = self.files.get(&path) {
            return Ok(bytes.clone());
        }
        let by_name = path.file_name().and_then(|name| {
            let mut same = self.files.iter().filter(|(p, _)| p.file_name() == Some(name));
            match (same.next(), same.next()) {
                (Some((_, bytes)), None) => Some(bytes.clone()),
                _ => None,
            }
        });
        by_name.ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::NotFound, "not among the files given to the lab (drop it too)")
        })
    }
}

/// `path` with `.` dropped and `a/..` removed, lexically; leading `..` that climb above the
/// first folder are dropped too (in memory there is nothing above it).
fn normalize(path: &Path) -> PathBuf {
    let mut out = Vec::new();
    for c in path.components() {
        match c {
            Component::Normal(s) => out.push(s),
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir | Component::RootDir | Component::Prefix(_) => {}
        }
    }
    out.iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_dot_dot_and_fall_back_to_the_name() {
        let mut files = LabFiles::new();
        files.insert("assets/bunny/bunny.obj", b"v".to_vec()).unwrap();
        files.insert("x.mtl", b"m".to_vec()).unwrap();
        assert_eq!(files.read(Path::new("scenes/../assets/bunny/bunny.obj")).unwrap(), b"v");
        assert_eq!(files.read(Path::new("../materials/x.mtl")).unwrap(), b"m");
        assert!(files.read(Path::new("y.mtl")).is_err());
    }

    #[test]
    fn a_scene_file_comes_first_then_a_model() {
        let mut files = LabFiles::new();
        files.insert("b.obj", vec![]).unwrap();
        files.insert("b.mtl", vec![]).unwrap();
        assert_eq!(files.main_file().as_deref(), Some("b.obj"));
        files.insert("z.TOML", vec![]).unwrap();
        assert_eq!(files.main_file().as_deref(), Some("z.TOML"));
        assert_eq!(LabFiles::new().main_file(), None);
    }

    #[test]
    fn a_file_over_the_limit_is_refused_with_the_limit() {
        let mut files = LabFiles::new();
        let err = files.insert("huge.obj", vec![0; MAX_FILE_BYTES + 1]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "huge.obj: 67108865 bytes, over the lab's limit of 67108864 bytes (64 MiB) per file"
        );
        assert!(files.names().next().is_none());
    }
}
