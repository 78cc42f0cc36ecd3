//! glTF 2.0 through the `gltf` crate: a `.gltf` file with its buffers (files relative to it,
//! or base64 `data:` URIs) or a `.glb`. Every triangle primitive of every mesh of the default
//! scene (the first scene when none is marked, every root node when there is no scene) becomes
//! one mesh, placed once per node that uses it, under the node hierarchy's transforms. The
//! materials are mapped by `gltf_material`'s rule. Cameras, lights, skins, morph targets and
//! animations are not read.
//!
//! Every accessor is checked against its buffer before the crate reads it (the crate computes
//! with the sizes it is given and asserts on types it does not expect).

use super::clean::{check_finite, mesh_from_arrays};
use super::{base64, gltf_material, texture, Model, ModelError, ReadFile};
use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::mesh::Mode;
use ::gltf::{Accessor, Gltf, Semantic};
use glam::{Affine3A, Mat4};

/// The extensions a file may require: those that change no geometry or that are read here.
const SUPPORTED_REQUIRED: [&str; 4] = [
    "KHR_materials_ior",
    "KHR_materials_transmission",
    "KHR_materials_emissive_strength",
    "KHR_texture_transform",
];

/// Reads a glTF or GLB file.
pub fn load(name: &str, bytes: &[u8], read: ReadFile) -> Result<Model, ModelError> {
    let malformed = |line, message: String| ModelError::Malformed {
        file: name.to_string(),
        line,
        message,
    };
    let describe = |err: ::gltf::Error| match err {
        ::gltf::Error::Deserialize(e) => {
            malformed(Some(e.line() as u32), format!("not valid glTF JSON: {e}"))
        }
        ::gltf::Error::Validation(errors) => {
            let (path, error) = &errors[0];
            let more = match errors.len() {
                1 => String::new(),
                n => format!(" (and {} more problems)", n - 1),
            };
            malformed(None, format!("not valid glTF: `{path}`: {error}{more}"))
        }
        ::gltf::Error::Binary(e) => malformed(None, format!("not a valid GLB file: {e}")),
        other => malformed(None, format!("not a valid glTF file: {other}")),
    };
    // The crate subtracts the header's size from the length the header gives, unchecked.
    if bytes.starts_with(b"glTF") {
        let length = bytes
            .get(8..12)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if length.is_none_or(|l| l < 12) {
            return Err(malformed(
                None,
                "not a valid GLB file: its header is cut short or gives a length below its own"
                    .to_string(),
            ));
        }
    }
    // Parsed first, validated after a check of our own: `gltf-json`'s validation looks up a
    // primitive's POSITION accessor before it has checked that it exists (and panics when it
    // does not).
    let Gltf { document, blob } = Gltf::from_slice_without_validation(bytes).map_err(describe)?;
    let json = document.into_json();
    check_positions(&json).map_err(|message| malformed(None, message))?;
    let document = ::gltf::Document::from_json(json).map_err(describe)?;
    let mut gltf = Gltf { document, blob };
    if let Some(ext) = gltf
        .extensions_required()
        .find(|e| !SUPPORTED_REQUIRED.contains(e))
    {
        return Err(ModelError::Unsupported {
            file: name.to_string(),
            message: format!("the file requires the extension `{ext}`, which is not supported"),
        });
    }
    let buffers = read_buffers(name, &mut gltf, read)?;
    let mut out = Model::default();
    for material in gltf.materials() {
        let (mut mapped, mut notes) = gltf_material::material(&material);
        // A base colour texture that cannot be loaded leaves the factor, with a note.
        if let Some(info) = material.pbr_metallic_roughness().base_color_texture() {
            match base_color_image(&info.texture(), &buffers, read, &mut out.images) {
                Ok(image) => {
                    mapped = gltf_material::with_base_color_texture(&material, mapped, image)
                }
                Err(why) => notes.push(format!(
                    "material {}'s base colour texture cannot be loaded, its factor is used: {why}",
                    material.index().unwrap_or(0)
                )),
            }
        }
        out.materials.push(mapped);
        out.material_notes.extend(notes);
    }
    // For each glTF mesh, the indices in `out.meshes` of its triangle primitives.
    let mut primitives_of = Vec::new();
    for mesh in gltf.meshes() {
        let mut ours = Vec::new();
        for primitive in mesh.primitives() {
            if let Some(m) = read_primitive(name, &mesh, &primitive, &buffers, &mut out)? {
                ours.push(out.meshes.len());
                out.meshes.push(m);
            }
        }
        primitives_of.push(ours);
    }
    place_nodes(name, &gltf, &primitives_of, &mut out)?;
    Ok(out)
}

/// The image of a texture: from a buffer view (a GLB's embedded image), a base64 `data:` URI,
/// or a file relative to the model.
fn base_color_image(
    texture: &::gltf::Texture,
    buffers: &[Vec<u8>],
    read: ReadFile,
    images: &mut Vec<crate::scene::Image>,
) -> Result<crate::scene::ImageId, String> {
    let index = texture.source().index();
    match texture.source().source() {
        ::gltf::image::Source::View { view, .. } => {
            let bytes = buffers
                .get(view.buffer().index())
                .and_then(|b| b.get(view.offset()..view.offset().checked_add(view.length())?))
                .ok_or_else(|| format!("image {index}'s buffer view lies outside its buffer"))?;
            texture::image_from_bytes(&format!("image {index}"), bytes, images)
        }
        ::gltf::image::Source::Uri { uri, .. } if uri.starts_with("data:") => {
            let (_, payload) = uri
                .split_once(";base64,")
                .ok_or_else(|| format!("image {index} is a `data:` URI without base64 data"))?;
            let bytes = base64::decode(payload)
                .map_err(|at| format!("image {index}'s base64 data is broken at character {at}"))?;
            texture::image_from_bytes(&format!("image {index}"), &bytes, images)
        }
        ::gltf::image::Source::Uri { uri, .. } => {
            let path = percent_decode(uri)
                .ok_or_else(|| format!("image {index}'s URI `{uri}` is not valid"))?;
            texture::read_image(&path, read, images)
        }
    }
}

/// Checks that every primitive's POSITION accessor exists, before the crate's validation reads
/// it unchecked.
fn check_positions(json: &::gltf::json::Root) -> Result<(), String> {
    let positions = ::gltf::json::validation::Checked::Valid(Semantic::Positions);
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(index) = primitive.attributes.get(&positions) {
                if index.value() >= json.accessors.len() {
                    return Err(format!(
                        "mesh {m} primitive {p}: its POSITION accessor {} does not exist (the \
                         file has {})",
                        index.value(),
                        json.accessors.len()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The bytes of every buffer, in order, each at least as long as it says.
fn read_buffers(name: &str, gltf: &mut Gltf, read: ReadFile) -> Result<Vec<Vec<u8>>, ModelError> {
    let malformed = |message: String| ModelError::Malformed {
        file: name.to_string(),
        line: None,
        message,
    };
    let mut blob = gltf.blob.take();
    let mut buffers = Vec::new();
    for buffer in gltf.buffers() {
        let data = match buffer.source() {
            // The binary chunk is one buffer's: taken, not copied (the glTF rules allow only
            // buffer 0 to use it, and a second claim finds it gone).
            ::gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                malformed(format!(
                    "buffer {} is the GLB binary chunk, but the file has none",
                    buffer.index()
                ))
            })?,
            ::gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                let (_, payload) = uri.split_once(";base64,").ok_or_else(|| {
                    malformed(format!(
                        "buffer {} is a `data:` URI without base64 data",
                        buffer.index()
                    ))
                })?;
                base64::decode(payload).map_err(|at| {
                    malformed(format!(
                        "buffer {}'s base64 data is broken at character {at}",
                        buffer.index()
                    ))
                })?
            }
            ::gltf::buffer::Source::Uri(uri) => {
                let path = percent_decode(uri).ok_or_else(|| {
                    malformed(format!(
                        "buffer {}'s URI `{uri}` is not valid",
                        buffer.index()
                    ))
                })?;
                read(&path).map_err(ModelError::Read)?.1
            }
        };
        if data.len() < buffer.length() {
            return Err(malformed(format!(
                "buffer {} holds {} bytes, fewer than the {} its `byteLength` says",
                buffer.index(),
                data.len(),
                buffer.length()
            )));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// A URI's path with its `%XX` escapes decoded; None when an escape is broken or the result is
/// not UTF-8.
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Checks that `accessor` is of one of the `types`, of `dims`, and lies inside its buffer
/// view and buffer (sparse parts included), so that reading it cannot fail.
fn check_accessor(
    name: &str,
    what: &str,
    accessor: &Accessor,
    types: &[DataType],
    dims: Dimensions,
    buffers: &[Vec<u8>],
) -> Result<(), ModelError> {
    let malformed = |problem: String| ModelError::Malformed {
        file: name.to_string(),
        line: None,
        message: format!("accessor {} ({what}) {problem}", accessor.index()),
    };
    if !types.contains(&accessor.data_type()) || accessor.dimensions() != dims {
        return Err(malformed(format!(
            "holds {:?} {:?} values, where {:?} of {:?} are wanted",
            accessor.dimensions(),
            accessor.data_type(),
            dims,
            types
        )));
    }
    if accessor.count() == 0 {
        return Err(malformed("holds no values".to_string()));
    }
    let size = accessor.size() as u64;
    let count = accessor.count() as u64;
    let fits = |view: ::gltf::buffer::View, offset: u64, count: u64, size: u64| {
        let stride = view.stride().map_or(size, |s| s as u64);
        let end = offset + stride * (count - 1) + size;
        let view_end = view.offset() as u64 + view.length() as u64;
        stride >= size
            && end <= view.length() as u64
            && view_end <= buffers[view.buffer().index()].len() as u64
    };
    if let Some(view) = accessor.view() {
        if !fits(view, accessor.offset() as u64, count, size) {
            return Err(malformed("reaches past the end of its buffer".to_string()));
        }
    }
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count() as u64;
        let (indices, values) = (sparse.indices(), sparse.values());
        let index_size = indices.index_type().size() as u64;
        if n == 0
            || !fits(indices.view(), indices.offset() as u64, n, index_size)
            || !fits(values.view(), values.offset() as u64, n, size)
        {
            return Err(malformed(
                "has sparse values outside its buffer".to_string(),
            ));
        }
    } else if accessor.view().is_none() {
        return Err(malformed(
            "has neither a buffer view nor sparse values".to_string(),
        ));
    }
    Ok(())
}

/// One primitive as a mesh, or None (with a note) when it holds no triangles.
fn read_primitive(
    name: &str,
    mesh: &::gltf::Mesh,
    primitive: &::gltf::Primitive,
    buffers: &[Vec<u8>],
    out: &mut Model,
) -> Result<Option<crate::scene::Mesh>, ModelError> {
    let label = format!(
        "mesh {}{} primitive {}",
        mesh.index(),
        mesh.name().map(|n| format!(" `{n}`")).unwrap_or_default(),
        primitive.index()
    );
    if !matches!(
        primitive.mode(),
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        out.notes.push(format!(
            "{label} draws {:?}, not triangles: it is left out",
            primitive.mode()
        ));
        return Ok(None);
    }
    let malformed = |message: String| ModelError::Malformed {
        file: name.to_string(),
        line: None,
        message: format!("{label}: {message}"),
    };
    let Some(positions) = primitive.get(&Semantic::Positions) else {
        return Err(malformed("it has no POSITION attribute".to_string()));
    };
    let f32_only = [DataType::F32];
    check_accessor(
        name,
        "POSITION",
        &positions,
        &f32_only,
        Dimensions::Vec3,
        buffers,
    )?;
    let vertex_count = positions.count();
    let attribute =
        |semantic: Semantic, what: &str, types: &[DataType], dims| match primitive.get(&semantic) {
            Some(a) if a.count() != vertex_count => Err(malformed(format!(
                "its {what} has {} values for {vertex_count} vertices",
                a.count()
            ))),
            Some(a) => check_accessor(name, what, &a, types, dims, buffers).map(|()| true),
            None => Ok(false),
        };
    let has_normals = attribute(Semantic::Normals, "NORMAL", &f32_only, Dimensions::Vec3)?;
    let uv_types = [DataType::F32, DataType::U8, DataType::U16];
    let has_uvs = attribute(
        Semantic::TexCoords(0),
        "TEXCOORD_0",
        &uv_types,
        Dimensions::Vec2,
    )?;
    if let Some(indices) = primitive.indices() {
        let index_types = [DataType::U8, DataType::U16, DataType::U32];
        check_accessor(
            name,
            "indices",
            &indices,
            &index_types,
            Dimensions::Scalar,
            buffers,
        )?;
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.as_slice()));
    let flat = |v: Vec<[f32; 3]>| v.into_iter().flatten().collect::<Vec<f32>>();
    let position_values = flat(reader.read_positions().map_or(Vec::new(), |p| p.collect()));
    let normal_values = match reader.read_normals() {
        Some(n) if has_normals => flat(n.collect()),
        _ => Vec::new(),
    };
    let uv_values: Vec<f32> = match reader.read_tex_coords(0) {
        Some(t) if has_uvs => t.into_f32().flatten().collect(),
        _ => Vec::new(),
    };
    let within = format!("{label}: ");
    check_finite(name, &within, "vertex", &position_values, 3, |_| None)?;
    check_finite(name, &within, "normal", &normal_values, 3, |_| None)?;
    check_finite(name, &within, "texture coordinate", &uv_values, 2, |_| None)?;
    let order: Vec<u32> = match reader.read_indices() {
        Some(indices) => indices.into_u32().collect(),
        None => (0..vertex_count as u32).collect(),
    };
    if let Some((at, &i)) = order
        .iter()
        .enumerate()
        .find(|(_, &i)| i as usize >= vertex_count)
    {
        return Err(ModelError::BadIndex {
            file: name.to_string(),
            line: None,
            message: format!(
                "{label}: index {at} is {i}, but the primitive has {vertex_count} vertices"
            ),
        });
    }
    let triangles = assemble(primitive.mode(), &order);
    let material = primitive.material().index();
    let (m, degenerate) = mesh_from_arrays(
        label.clone(),
        &position_values,
        &normal_values,
        &uv_values,
        &triangles,
        material,
    );
    out.triangles += (triangles.len() / 3) as u64;
    out.degenerate += degenerate;
    Ok(Some(m))
}

/// The triangles (three indices each) of a primitive drawn in `mode` from the vertex order
/// `order`, as the glTF specification assembles them; a trailing incomplete triangle is
/// dropped.
fn assemble(mode: Mode, order: &[u32]) -> Vec<u32> {
    let n = order.len();
    match mode {
        Mode::TriangleStrip => (0..n.saturating_sub(2))
            .flat_map(|i| {
                // Every other triangle is reversed so that all keep the first one's winding.
                let (b, c) = if i % 2 == 0 {
                    (i + 1, i + 2)
                } else {
                    (i + 2, i + 1)
                };
                [order[i], order[b], order[c]]
            })
            .collect(),
        Mode::TriangleFan => (1..n.saturating_sub(1))
            .flat_map(|i| [order[i], order[i + 1], order[0]])
            .collect(),
        _ => order[..n - n % 3].to_vec(),
    }
}

/// Places every triangle primitive of every mesh reached from the scene's nodes, under the
/// nodes' composed transforms, and notes the meshes with triangle primitives that no node
/// reaches (left out). A node reached twice (a child of two nodes, or of itself) is an error:
/// the hierarchy must be a forest.
fn place_nodes(
    name: &str,
    gltf: &Gltf,
    primitives_of: &[Vec<usize>],
    out: &mut Model,
) -> Result<(), ModelError> {
    let malformed = |message: String| ModelError::Malformed {
        file: name.to_string(),
        line: None,
        message,
    };
    let roots: Vec<::gltf::Node> = match gltf.default_scene().or_else(|| gltf.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut is_child = vec![false; gltf.nodes().len()];
            for node in gltf.nodes() {
                for child in node.children() {
                    is_child[child.index()] = true;
                }
            }
            gltf.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };
    let mut seen = vec![false; gltf.nodes().len()];
    let mut placed = vec![false; primitives_of.len()];
    let mut stack: Vec<(::gltf::Node, Affine3A)> =
        roots.into_iter().map(|n| (n, Affine3A::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut seen[node.index()], true) {
            return Err(malformed(format!(
                "node {} is reached twice: the node hierarchy is not a tree",
                node.index()
            )));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let det = local.determinant();
        if !local.is_finite() || det == 0.0 || !det.is_finite() {
            return Err(malformed(format!(
                "node {}'s transform is not invertible",
                node.index()
            )));
        }
        let world = parent * Affine3A::from_mat4(local);
        if let Some(mesh) = node.mesh() {
            placed[mesh.index()] = true;
            for &m in &primitives_of[mesh.index()] {
                out.placements.push((m, world));
            }
        }
        stack.extend(node.children().map(|c| (c, world)));
    }
    let unplaced: Vec<(usize, Option<&str>)> = gltf
        .meshes()
        .filter(|m| !placed[m.index()] && !primitives_of[m.index()].is_empty())
        .map(|m| (m.index(), m.name()))
        .collect();
    if !unplaced.is_empty() {
        out.notes.push(unplaced_note(&unplaced));
    }
    Ok(())
}

/// Meshes shown by name in the note of the meshes no node reaches; the rest are counted.
const UNPLACED_NAMED: usize = 5;

/// The note of the meshes with triangle primitives that no node of the rendered scene
/// reaches, given as (index, name).
fn unplaced_note(unplaced: &[(usize, Option<&str>)]) -> String {
    let mut names: Vec<String> = unplaced
        .iter()
        .take(UNPLACED_NAMED)
        .map(|&(index, name)| match name {
            Some(name) => format!("mesh {index} `{name}`"),
            None => format!("mesh {index}"),
        })
        .collect();
    if unplaced.len() == 1 {
        return format!(
            "{} is in no node of the scene the file renders: it is left out",
            names[0]
        );
    }
    if unplaced.len() > UNPLACED_NAMED {
        names.push(format!("{} more", unplaced.len() - UNPLACED_NAMED));
    }
    format!(
        "{} meshes ({}) are in no node of the scene the file renders: they are left out",
        unplaced.len(),
        names.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_keep_the_first_triangles_winding() {
        assert_eq!(
            assemble(Mode::TriangleStrip, &[0, 1, 2, 3]),
            vec![0, 1, 2, 1, 3, 2]
        );
        assert_eq!(
            assemble(Mode::TriangleFan, &[0, 1, 2, 3]),
            vec![1, 2, 0, 2, 3, 0]
        );
        assert_eq!(assemble(Mode::Triangles, &[0, 1, 2, 3]), vec![0, 1, 2]);
        assert!(assemble(Mode::TriangleStrip, &[0, 1]).is_empty());
    }

    #[test]
    fn the_note_of_unplaced_meshes_names_five_and_counts_the_rest() {
        assert_eq!(
            unplaced_note(&[(3, Some("Cube"))]),
            "mesh 3 `Cube` is in no node of the scene the file renders: it is left out"
        );
        assert_eq!(
            unplaced_note(&[(0, None), (2, Some("Lid"))]),
            "2 meshes (mesh 0, mesh 2 `Lid`) are in no node of the scene the file renders: \
             they are left out"
        );
        let many: Vec<(usize, Option<&str>)> = (0..7).map(|i| (i, None)).collect();
        assert_eq!(
            unplaced_note(&many),
            "7 meshes (mesh 0, mesh 1, mesh 2, mesh 3, mesh 4, 2 more) are in no node of the \
             scene the file renders: they are left out"
        );
    }

    #[test]
    fn uris_decode_their_escapes() {
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Some("a b.bin"));
        assert_eq!(percent_decode("a%2"), None);
        assert_eq!(percent_decode("plain.bin").as_deref(), Some("plain.bin"));
    }
}
