//! `Resolver`: how `@include "file"` finds the text of a file, and `FsResolver`, which reads the
//! filesystem, and `MemoryResolver`, which serves a fixed set of texts (tests, fuzzing, the web).
//!
//! The parser never touches the filesystem itself; it only asks a resolver.

use super::decode::{read_limited, size_in_words, ReadError};
use super::MAX_INPUT_BYTES;
use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};

/// Finds included files.
pub trait Resolver {
    /// The display name and bytes of the file `path` named by an `@include` in the file
    /// `including_file` (a display name this resolver returned earlier, or the name given to
    /// `parse`); `None` for the top-level file. `Err` holds the reason, e.g. the OS error.
    /// Two loads that name the same file must return the same display name: include cycles are
    /// detected by it. The bytes need not be UTF-8 (a comment may hold any bytes).
    fn load(&self, path: &str, including_file: Option<&str>) -> Result<(String, Vec<u8>), String>;

    /// The display name that `load` and `load_bytes` give the file `path` named from
    /// `including_file`, without reading it.
    fn name(&self, path: &str, including_file: Option<&str>) -> String {
        FsResolver::resolve_path(path, including_file)
            .to_string_lossy()
            .into_owned()
    }

    /// The display name and bytes of a file a scene names besides its includes (a mesh
    /// model, its buffers), named as `load` names files, refused when it holds more than
    /// `max_bytes` (models have a limit of their own, larger than a scene's). `Err` holds
    /// the reason.
    fn load_bytes(
        &self,
        path: &str,
        including_file: Option<&str>,
        max_bytes: usize,
    ) -> Result<(String, Vec<u8>), String> {
        let (name, bytes) = self.load(path, including_file)?;
        if bytes.len() > max_bytes {
            return Err(too_large(&name, max_bytes));
        }
        Ok((name, bytes))
    }
}

/// The error for a file of more than `limit` bytes.
fn too_large(name: &str, limit: usize) -> String {
    format!(
        "`{name}` is larger than the limit of {} for a model file",
        size_in_words(limit)
    )
}

/// Reads files from disk. A relative path is taken relative to the directory of the file that
/// includes it (libconfig itself uses the working directory; this is a deliberate difference).
#[derive(Debug, Clone, Copy, Default)]
pub struct FsResolver;

impl FsResolver {
    /// The path an include of `path` from `including_file` names, cleaned lexically (`.`
    /// dropped, `dir/..` folded) so that one file keeps one name and include cycles show.
    pub fn resolve_path(path: &str, including_file: Option<&str>) -> PathBuf {
        let path = Path::new(path);
        let joined = match including_file {
            Some(parent) if path.is_relative() => Path::new(parent)
                .parent()
                .map(|dir| dir.join(path))
                .unwrap_or_else(|| path.to_path_buf()),
            _ => path.to_path_buf(),
        };
        let mut clean = PathBuf::new();
        for component in joined.components() {
            match component {
                Component::CurDir => {}
                Component::ParentDir
                    if matches!(clean.components().next_back(), Some(Component::Normal(_))) =>
                {
                    clean.pop();
                }
                _ => clean.push(component),
            }
        }
        if clean.as_os_str().is_empty() {
            clean.push(".");
        }
        clean
    }
}

impl Resolver for FsResolver {
    fn load(&self, path: &str, including_file: Option<&str>) -> Result<(String, Vec<u8>), String> {
        let resolved = Self::resolve_path(path, including_file);
        let name = resolved.to_string_lossy().into_owned();
        match read_limited(&resolved, MAX_INPUT_BYTES) {
            Ok(bytes) => Ok((name, bytes)),
            Err(ReadError::Io(err)) => Err(format!("cannot read `{name}`: {err}")),
            Err(ReadError::TooLarge { limit }) => Err(format!(
                "`{name}` is larger than the input limit of {}",
                size_in_words(limit)
            )),
        }
    }

    fn load_bytes(
        &self,
        path: &str,
        including_file: Option<&str>,
        max_bytes: usize,
    ) -> Result<(String, Vec<u8>), String> {
        let resolved = Self::resolve_path(path, including_file);
        let name = resolved.to_string_lossy().into_owned();
        match read_limited(&resolved, max_bytes) {
            Ok(bytes) => Ok((name, bytes)),
            Err(ReadError::Io(err)) => Err(format!("cannot read `{name}`: {err}")),
            Err(ReadError::TooLarge { limit }) => Err(too_large(&name, limit)),
        }
    }
}

/// Serves files from memory by name. Relative names are resolved as `FsResolver` does, so that
/// tests of relative includes mean the same thing on disk and in memory.
#[derive(Debug, Clone, Default)]
pub struct MemoryResolver {
    files: HashMap<String, Vec<u8>>,
}

impl MemoryResolver {
    /// An empty set of files: every include fails.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds (or replaces) the file `name`.
    pub fn with_file(self, name: impl Into<String>, text: impl Into<String>) -> Self {
        self.with_bytes(name, text.into().into_bytes())
    }

    /// Adds (or replaces) the file `name` with content that need not be UTF-8.
    pub fn with_bytes(mut self, name: impl Into<String>, bytes: impl Into<Vec<u8>>) -> Self {
        self.files.insert(name.into(), bytes.into());
        self
    }
}

impl Resolver for MemoryResolver {
    fn load(&self, path: &str, including_file: Option<&str>) -> Result<(String, Vec<u8>), String> {
        let name = FsResolver::resolve_path(path, including_file)
            .to_string_lossy()
            .into_owned();
        match self.files.get(&name) {
            Some(bytes) => Ok((name, bytes.clone())),
            None => Err(format!("cannot read `{name}`: no such file")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_resolve_against_the_including_file() {
        let resolve = |p, from| {
            FsResolver::resolve_path(p, from)
                .to_string_lossy()
                .into_owned()
        };
        assert_eq!(resolve("b.cfg", Some("dir/a.cfg")), "dir/b.cfg");
        assert_eq!(resolve("./b.cfg", Some("dir/./a.cfg")), "dir/b.cfg");
        assert_eq!(resolve("../x/b.cfg", Some("dir/a.cfg")), "x/b.cfg");
        assert_eq!(resolve("b.cfg", Some("a.cfg")), "b.cfg");
        assert_eq!(resolve("/abs/b.cfg", Some("dir/a.cfg")), "/abs/b.cfg");
        assert_eq!(resolve("b.cfg", None), "b.cfg");
        // A `..` that climbs out of a relative path stays, as nothing is known above it.
        assert_eq!(resolve("../b.cfg", Some("a.cfg")), "../b.cfg");
    }

    #[test]
    fn binary_files_resolve_like_includes_and_are_bounded() {
        let r = MemoryResolver::new().with_bytes("dir/m/a.bin", vec![1u8, 2, 3]);
        assert_eq!(
            r.load_bytes("m/a.bin", Some("dir/s.cfg"), 3),
            Ok(("dir/m/a.bin".to_owned(), vec![1, 2, 3]))
        );
        assert_eq!(r.name("m/./a.bin", Some("dir/s.cfg")), "dir/m/a.bin");
        assert!(r
            .load_bytes("m/a.bin", Some("dir/s.cfg"), 2)
            .unwrap_err()
            .contains("larger than the limit of 2 bytes"));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.bin");
        std::fs::write(&path, [7u8; 10]).unwrap();
        let p = path.to_string_lossy().into_owned();
        assert_eq!(
            FsResolver.load_bytes(&p, None, 10).unwrap().1,
            vec![7u8; 10]
        );
        assert!(FsResolver.load_bytes(&p, None, 9).is_err());
        let d = dir.path().to_string_lossy().into_owned();
        assert!(FsResolver.load_bytes(&d, None, 9).is_err(), "a directory");
        // A device reports no size: the bound still holds.
        assert!(FsResolver
            .load_bytes("/dev/zero", None, 1000)
            .unwrap_err()
            .contains("larger than the limit of 1000 bytes"));
    }

    #[test]
    fn memory_resolver_serves_only_its_files() {
        let r = MemoryResolver::new().with_file("dir/b.cfg", "x = 1;\n");
        assert_eq!(
            r.load("b.cfg", Some("dir/a.cfg")),
            Ok(("dir/b.cfg".to_owned(), b"x = 1;\n".to_vec()))
        );
        assert_eq!(
            r.load("c.cfg", Some("dir/a.cfg")),
            Err("cannot read `dir/c.cfg`: no such file".to_owned())
        );
    }
}
