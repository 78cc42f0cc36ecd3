//! `Resolver`: how `@include "file"` finds the text of a file, and `FsResolver`, which reads the
//! filesystem, and `MemoryResolver`, which serves a fixed set of texts (tests, fuzzing, the web).
//!
//! The parser never touches the filesystem itself; it only asks a resolver.

use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};

/// Finds included files.
pub trait Resolver {
    /// The display name and text of the file `path` named by an `@include` in the file
    /// `including_file` (a display name this resolver returned earlier, or the name given to
    /// `parse`); `None` for the top-level file. `Err` holds the reason, e.g. the OS error.
    /// Two loads that name the same file must return the same display name: include cycles are
    /// detected by it.
    fn load(&self, path: &str, including_file: Option<&str>) -> Result<(String, String), String>;

    /// The display name that `load` and `load_bytes` give the file `path` named from
    /// `including_file`, without reading it.
    fn name(&self, path: &str, including_file: Option<&str>) -> String {
        FsResolver::resolve_path(path, including_file)
            .to_string_lossy()
            .into_owned()
    }

    /// The display name and bytes of a binary file (a mesh model, its buffers), named as
    /// `load` names files, refused when it holds more than `max_bytes`. `Err` holds the
    /// reason. A resolver that serves no binary files refuses every one.
    fn load_bytes(
        &self,
        path: &str,
        including_file: Option<&str>,
        max_bytes: u64,
    ) -> Result<(String, Vec<u8>), String> {
        let _ = max_bytes;
        let name = FsResolver::resolve_path(path, including_file);
        Err(format!(
            "cannot read `{}`: no binary files here",
            name.display()
        ))
    }
}

/// The error for a file of more than `max_bytes`.
fn too_large(name: &str, max_bytes: u64) -> String {
    format!("`{name}` is larger than {max_bytes} bytes, the most a model file may hold")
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
    fn load(&self, path: &str, including_file: Option<&str>) -> Result<(String, String), String> {
        let resolved = Self::resolve_path(path, including_file);
        let name = resolved.to_string_lossy().into_owned();
        match std::fs::read(&resolved) {
            Ok(bytes) => match String::from_utf8(bytes) {
                Ok(text) => Ok((name, text)),
                Err(err) => Err(format!(
                    "`{name}` is not valid UTF-8 (at byte {})",
                    err.utf8_error().valid_up_to()
                )),
            },
            Err(err) => Err(format!("cannot read `{name}`: {err}")),
        }
    }

    fn load_bytes(
        &self,
        path: &str,
        including_file: Option<&str>,
        max_bytes: u64,
    ) -> Result<(String, Vec<u8>), String> {
        use std::io::Read;
        let resolved = Self::resolve_path(path, including_file);
        let name = resolved.to_string_lossy().into_owned();
        let cannot = |err: std::io::Error| format!("cannot read `{name}`: {err}");
        let file = std::fs::File::open(&resolved).map_err(cannot)?;
        if file.metadata().map_err(cannot)?.is_dir() {
            return Err(format!("cannot read `{name}`: it is a directory"));
        }
        // Read at most one byte more than allowed, so that a device or a growing file (whose
        // reported size says nothing) cannot make the read unbounded.
        let mut bytes = Vec::new();
        file.take(max_bytes.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(cannot)?;
        if bytes.len() as u64 > max_bytes {
            return Err(too_large(&name, max_bytes));
        }
        Ok((name, bytes))
    }
}

/// Serves files from memory by name. Relative names are resolved as `FsResolver` does, so that
/// tests of relative includes mean the same thing on disk and in memory.
#[derive(Debug, Clone, Default)]
pub struct MemoryResolver {
    files: HashMap<String, String>,
    binaries: HashMap<String, Vec<u8>>,
}

impl MemoryResolver {
    /// An empty set of files: every include fails.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds (or replaces) the file `name`.
    pub fn with_file(mut self, name: impl Into<String>, text: impl Into<String>) -> Self {
        self.files.insert(name.into(), text.into());
        self
    }

    /// Adds (or replaces) the binary file `name`, served by `load_bytes`; text files added by
    /// `with_file` are served there too, as their bytes.
    pub fn with_bytes(mut self, name: impl Into<String>, bytes: impl Into<Vec<u8>>) -> Self {
        self.binaries.insert(name.into(), bytes.into());
        self
    }
}

impl Resolver for MemoryResolver {
    fn load(&self, path: &str, including_file: Option<&str>) -> Result<(String, String), String> {
        let name = FsResolver::resolve_path(path, including_file)
            .to_string_lossy()
            .into_owned();
        match self.files.get(&name) {
            Some(text) => Ok((name, text.clone())),
            None => Err(format!("cannot read `{name}`: no such file")),
        }
    }

    fn load_bytes(
        &self,
        path: &str,
        including_file: Option<&str>,
        max_bytes: u64,
    ) -> Result<(String, Vec<u8>), String> {
        let name = FsResolver::resolve_path(path, including_file)
            .to_string_lossy()
            .into_owned();
        let bytes = match (self.binaries.get(&name), self.files.get(&name)) {
            (Some(bytes), _) => bytes.clone(),
            (None, Some(text)) => text.clone().into_bytes(),
            (None, None) => return Err(format!("cannot read `{name}`: no such file")),
        };
        if bytes.len() as u64 > max_bytes {
            return Err(too_large(&name, max_bytes));
        }
        Ok((name, bytes))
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
    fn memory_resolver_serves_only_its_files() {
        let r = MemoryResolver::new().with_file("dir/b.cfg", "x = 1;\n");
        assert_eq!(
            r.load("b.cfg", Some("dir/a.cfg")),
            Ok(("dir/b.cfg".to_owned(), "x = 1;\n".to_owned()))
        );
        assert_eq!(
            r.load("c.cfg", Some("dir/a.cfg")),
            Err("cannot read `dir/c.cfg`: no such file".to_owned())
        );
    }

    #[test]
    fn binary_files_resolve_like_includes_and_are_bounded() {
        let r = MemoryResolver::new()
            .with_bytes("dir/m/a.bin", vec![1u8, 2, 3])
            .with_file("dir/b.obj", "v 0 0 0\n");
        assert_eq!(
            r.load_bytes("m/a.bin", Some("dir/s.cfg"), 3),
            Ok(("dir/m/a.bin".to_owned(), vec![1, 2, 3]))
        );
        assert_eq!(
            r.load_bytes("b.obj", Some("dir/s.cfg"), 100),
            Ok(("dir/b.obj".to_owned(), b"v 0 0 0\n".to_vec()))
        );
        assert!(r
            .load_bytes("m/a.bin", Some("dir/s.cfg"), 2)
            .unwrap_err()
            .contains("larger than 2 bytes"));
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
        assert!(FsResolver
            .load_bytes(&d, None, 9)
            .unwrap_err()
            .contains("is a directory"));
        // A device reports no size: the bound still holds.
        assert!(FsResolver
            .load_bytes("/dev/zero", None, 1000)
            .unwrap_err()
            .contains("larger than 1000"));
    }
}
