//! Wavefront OBJ through `tobj`: polygons triangulated (as fans), one index per vertex for
//! positions, normals and texture coordinates, points and lines ignored. Each object or group
//! of the file, split where its material changes, becomes one mesh. The MTL libraries named by
//! `mtllib` are read relative to the OBJ file and mapped by `mtl`'s rule; a library that cannot
//! be read or parsed leaves the model without materials and says why in `material_error`.
//!
//! `tobj` reports what went wrong but not where: the line is found here, by counting the lines
//! `tobj` has read when it stopped, or for an index out of range by finding the face itself.

use super::clean::{check_finite, mesh_from_arrays};
use super::{mtl, obj_scan, texture, Model, ModelError, ReadFile};
use std::io::{BufRead, Read};

/// Reads an OBJ file and its MTL libraries; `progress` hears the bytes parsed, now and then.
pub fn load(
    name: &str,
    bytes: &[u8],
    read: ReadFile,
    progress: &dyn Fn(u64),
) -> Result<Model, ModelError> {
    let text = String::from_utf8_lossy(bytes);
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let libraries: std::cell::RefCell<Vec<Library>> = std::cell::RefCell::new(Vec::new());
    let load_library = |path: &std::path::Path| {
        let (library_name, library_text) = match read_library(path, read) {
            Ok(library) => library,
            Err(message) => {
                libraries.borrow_mut().push(Err(message));
                return Err(tobj::LoadError::OpenFileFailed);
            }
        };
        let (result, failure) = match mtl::check(&library_text) {
            Err(failure) => (Err(tobj::LoadError::MaterialParseError), Some(failure)),
            Ok(()) => {
                let mut counter = LineCounter::new(library_text.as_bytes());
                let result = tobj::load_mtl_buf(&mut counter);
                let failure = result
                    .as_ref()
                    .err()
                    .map(|e| (counter.lines_read().max(1), describe(e)));
                (result, failure)
            }
        };
        libraries.borrow_mut().push(Ok((library_name, failure)));
        result
    };
    let scan = obj_scan::scan(bytes);
    if let Some((line, message)) = scan.bad_index {
        return Err(ModelError::BadIndex {
            file: name.to_string(),
            line: Some(line),
            message,
        });
    }
    let mut reader = LineCounter::new(text.as_bytes());
    reader.progress = Some(progress);
    let loaded = tobj::load_obj_buf(&mut reader, &options, load_library);
    let mut out = Model {
        material_error: library_error(libraries.into_inner()),
        ..Model::default()
    };
    let (models, materials) = match loaded {
        Ok(loaded) => loaded,
        Err(error) => return Err(obj_error(name, &error, reader.lines_read())),
    };
    let materials = match (&out.material_error, materials) {
        (None, Ok(materials)) => materials,
        _ => Vec::new(),
    };
    for (index, material) in materials.iter().enumerate() {
        // A `map_Kd` that cannot be loaded leaves the material its colour, with a note.
        let mapped = mtl::material(material).map(|(mapped, mut notes)| {
            let Some(file) = &material.diffuse_texture else {
                return (mapped, notes);
            };
            match texture::read_image(file, read, &mut out.images) {
                Ok(image) => (mtl::with_diffuse_map(material, mapped, image), notes),
                Err(why) => {
                    notes.push(format!(
                        "material `{}`: its image texture `{file}` (`map_Kd`) cannot be loaded, \
                         its colour is used: {why}",
                        material.name
                    ));
                    (mapped, notes)
                }
            }
        });
        match mapped {
            Ok((mapped, notes)) => {
                out.materials.push(mapped);
                out.material_notes.extend(notes);
            }
            Err(message) => {
                out.material_error = Some(ModelError::Malformed {
                    file: name.to_string(),
                    line: None,
                    message: format!("material {index} `{}`: {message}", material.name),
                });
                out.materials.clear();
                break;
            }
        }
    }
    if out.material_error.is_none() {
        out.material_notes
            .extend(unknown_material_notes(&scan.materials_used, &materials));
    }
    for model in models {
        let m = model.mesh;
        check_finite(name, "", "vertex", &m.positions, 3, |i| {
            nth_line(&text, "v", i)
        })?;
        check_finite(name, "", "normal", &m.normals, 3, |_| None)?;
        check_finite(name, "", "texture coordinate", &m.texcoords, 2, |_| None)?;
        // `tobj`'s name for the faces before any `o` or `g` statement.
        let label = match model.name.as_str() {
            "unnamed_object" | "" => "the faces outside any named object".to_string(),
            object => format!("object `{object}`"),
        };
        let material = m.material_id.filter(|_| out.material_error.is_none());
        let (mesh, degenerate) = mesh_from_arrays(
            label,
            &m.positions,
            &m.normals,
            &m.texcoords,
            &m.indices,
            material,
        );
        out.triangles += (m.indices.len() / 3) as u64;
        out.degenerate += degenerate;
        out.placements
            .push((out.meshes.len(), glam::Affine3A::IDENTITY));
        out.meshes.push(mesh);
    }
    Ok(out)
}

/// An MTL library as read: its name, and the line and problem where it failed, if it did; or
/// why it could not be read.
type Library = Result<(String, Option<(u32, String)>), String>;

/// The error of the first library that could not be read or parsed, if any.
fn library_error(libraries: Vec<Library>) -> Option<ModelError> {
    libraries.into_iter().find_map(|library| match library {
        Err(message) => Some(ModelError::Read(message)),
        Ok((file, Some((line, problem)))) => Some(ModelError::Malformed {
            file,
            line: Some(line),
            message: format!("not a valid MTL library: {problem}"),
        }),
        Ok((_, None)) => None,
    })
}

/// Reads an MTL library named by `mtllib`: its display name and text.
fn read_library(path: &std::path::Path, read: ReadFile) -> Result<(String, String), String> {
    let (library_name, bytes) = read(&path.to_string_lossy())?;
    Ok((library_name, String::from_utf8_lossy(&bytes).into_owned()))
}

/// The error for a failed `tobj` load, with the line where it stopped.
fn obj_error(name: &str, error: &tobj::LoadError, lines_read: u32) -> ModelError {
    use tobj::LoadError as E;
    match error {
        // The scan before rules these out; kept for what it may not foresee.
        E::FaceVertexOutOfBounds | E::FaceTexCoordOutOfBounds | E::FaceNormalOutOfBounds => {
            ModelError::BadIndex {
                file: name.to_string(),
                line: None,
                message: describe(error),
            }
        }
        _ => ModelError::Malformed {
            file: name.to_string(),
            line: Some(lines_read.max(1)),
            message: describe(error),
        },
    }
}

/// What a `tobj` error means, in words.
fn describe(error: &tobj::LoadError) -> String {
    use tobj::LoadError as E;
    match error {
        E::PositionParseError => "a vertex position `v` is not three numbers".into(),
        E::NormalParseError => "a normal `vn` is not three numbers".into(),
        E::TexcoordParseError => "a texture coordinate `vt` is not two numbers".into(),
        E::FaceParseError => "a face `f` is not a list of vertex indices".into(),
        E::ColorParseError => "a vertex colour is not three numbers".into(),
        E::ScalingByZeroError => "a vertex has a weight `w` of 0".into(),
        E::MaterialParseError => {
            "a statement is missing its value or has one that is not a number".into()
        }
        E::InvalidObjectName => "an object or group name is invalid".into(),
        E::InvalidPolygon => "a face has fewer than three vertices".into(),
        E::UnrecognizedCharacter => "an unrecognised character".into(),
        E::FaceVertexOutOfBounds => "a face refers to a vertex the file does not have".into(),
        E::FaceTexCoordOutOfBounds => {
            "a face refers to a texture coordinate the file does not have".into()
        }
        E::FaceNormalOutOfBounds => "a face refers to a normal the file does not have".into(),
        other => format!("{other}"),
    }
}

/// The 1-based line of the `index`-th (0-based) statement of `keyword` (`v`, `vn`, ...).
fn nth_line(text: &str, keyword: &str, index: usize) -> Option<u32> {
    text.lines()
        .enumerate()
        .filter(|(_, line)| line.split_whitespace().next() == Some(keyword))
        .nth(index)
        .map(|(n, _)| n as u32 + 1)
}

/// A note for every material name `usemtl` asks for that no library defines.
fn unknown_material_notes(used: &[String], materials: &[tobj::Material]) -> Vec<String> {
    used.iter()
        .filter(|name| !materials.iter().any(|m| &m.name == *name))
        .map(|name| format!("material `{name}` is used but no MTL library defines it"))
        .collect()
}

/// A `BufRead` over bytes that counts the lines consumed, so that the line a parser stopped at
/// is known, and tells `progress` of every `PROGRESS_STEP` bytes consumed.
struct LineCounter<'a> {
    data: &'a [u8],
    pos: usize,
    newlines: u32,
    progress: Option<&'a dyn Fn(u64)>,
    next_report: usize,
}

/// Bytes between two reports of a parse's progress.
const PROGRESS_STEP: usize = 1 << 20;

impl<'a> LineCounter<'a> {
    fn new(data: &'a [u8]) -> Self {
        LineCounter {
            data,
            pos: 0,
            newlines: 0,
            progress: None,
            next_report: PROGRESS_STEP,
        }
    }

    /// The number of lines read so far, counting a last line without a newline.
    fn lines_read(&self) -> u32 {
        let partial = self.pos > 0 && self.data[self.pos - 1] != b'\n';
        self.newlines + u32::from(partial)
    }
}

impl Read for LineCounter<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = buf.len().min(self.data.len() - self.pos);
        buf[..n].copy_from_slice(&self.data[self.pos..self.pos + n]);
        self.consume(n);
        Ok(n)
    }
}

impl BufRead for LineCounter<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        Ok(&self.data[self.pos..])
    }

    fn consume(&mut self, amount: usize) {
        let end = (self.pos + amount).min(self.data.len());
        let consumed = &self.data[self.pos..end];
        self.newlines += consumed.iter().filter(|&&b| b == b'\n').count() as u32;
        self.pos = end;
        if let Some(progress) = self.progress {
            if self.pos >= self.next_report {
                progress(self.pos as u64);
                self.next_report = self.pos + PROGRESS_STEP;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_files(path: &str) -> Result<(String, Vec<u8>), String> {
        Err(format!("cannot read `{path}`: no such file"))
    }

    fn load_text(text: &str) -> Result<Model, ModelError> {
        load("m.obj", text.as_bytes(), &no_files, &|_| {})
    }

    #[test]
    fn a_quad_becomes_two_triangles_with_normals_and_uvs() {
        let model = load_text(
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
             f 1/1/1 2/2/1 3/3/1 4/4/1\n",
        )
        .unwrap();
        assert_eq!(model.meshes.len(), 1);
        let m = &model.meshes[0];
        assert_eq!(m.triangles.len(), 2);
        assert_eq!(m.normals.len(), m.positions.len());
        assert_eq!(m.uvs.len(), m.positions.len());
        assert_eq!(m.material, None);
        assert_eq!(model.triangles, 2);
    }

    #[test]
    fn errors_name_the_line() {
        let err = load_text("v 0 0 0\nv 1 0 0\nv 1 x 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "`m.obj` line 3: a vertex position `v` is not three numbers"
        );
        let err = load_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 4\no next\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "`m.obj` line 5: a face refers to vertex 4, but the file has 3 `v` statements"
        );
        let err = load_text("v 0 0 0\nv 1 0 0\nvt 0 0\nf 1/-2 2/1 -1/1\nv 0 1 0\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "`m.obj` line 4: a face refers to texture coordinate -2, but the file has 1 `vt` \
             statement before it"
        );
        // Index 0 and indices far out of range are errors, never arithmetic overflow.
        for face in [
            "f 0 1 2",
            "f 1/9223372036854775807 2 3",
            "f -9223372036854775807 1 2",
        ] {
            let text = format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n{face}\n");
            assert!(matches!(
                load_text(&text),
                Err(ModelError::BadIndex { line: Some(5), .. })
            ));
        }
        let err = load_text("v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "`m.obj` line 3: vertex 2 is not finite: (0, NaN, 0)"
        );
    }

    #[test]
    fn the_line_counter_counts_a_last_line_without_newline() {
        let mut r = LineCounter::new(b"a\nb\nc");
        let mut s = String::new();
        r.read_line(&mut s).unwrap();
        assert_eq!(r.lines_read(), 1);
        r.read_to_string(&mut s).unwrap();
        assert_eq!(r.lines_read(), 3);
    }
}
