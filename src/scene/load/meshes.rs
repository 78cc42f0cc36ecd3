//! The `meshes` list of the `primitives` section: each entry names a model file (OBJ or glTF,
//! relative to the scene file that names it, as `@include` resolves paths), and places every
//! mesh of it under the entry's `transform`, once or once per `instances` transform, with the
//! file's materials or the entry's own. A file is read once however often it is named: its
//! meshes are stored once and every placement is an instance of them.

use super::diags::Diags;
use super::group::Group;
use super::material;
use super::primitives::{invertible, Primitives};
use super::transform;
use super::values::{self, MAX_COORDINATE};
use crate::config::{Diagnostic, Resolver, Span, Value, ValueKind};
use crate::scene::model::{self, ModelError, ReadProgress, MAX_MODEL_BYTES};
use crate::scene::{
    ImageId, Material, MaterialId, MeshId, MeshInstance, Shading, Texture, Transform,
};
use glam::Affine3A;
use std::collections::HashMap;

/// A model file once read: the scene ids of its meshes and where the file places them, or
/// None when it failed to load (its error was reported where it was first named).
pub struct LoadedModel {
    meshes: Vec<MeshId>,
    placements: Vec<(usize, Affine3A)>,
    material_error: Option<ModelError>,
    material_notes: Vec<String>,
    /// Whether the notes about the file's materials have been given.
    materials_noted: bool,
}

/// The model files read so far, by display name.
pub type ModelCache = HashMap<String, Option<LoadedModel>>;

/// How a load reads the model files a scene names: through the resolver that read the scene,
/// telling `progress` how far a file's parse has got.
#[derive(Clone, Copy)]
pub struct ModelFiles<'a> {
    pub resolver: &'a dyn Resolver,
    pub progress: ReadProgress<'a>,
}

/// Reads one entry of `meshes`, adding its meshes (the first time its file is named) and its
/// instances to `out`.
pub fn mesh_entry(v: &Value, d: &mut Diags, out: &mut Primitives, files: ModelFiles) {
    let errors_before = d.error_count();
    let Some(mut g) = Group::of(v, "`meshes` entry", d) else {
        return;
    };
    let file = g.req("file", d, |v, d| {
        values::name(v, d, "file").map(|f| (f, v.span))
    });
    let has_material = g.get("material").is_some() || g.get("color").is_some();
    let material = if has_material {
        material::entry_material(&mut g, d)
    } else {
        None
    };
    let transform_value = g.get("transform");
    let ops = g.opt("transform", d, transform::transform);
    let copies_value = g.get("instances");
    let copies = g.opt("instances", d, copies);
    let shading = g.opt("shading", d, shading);
    let flip_winding = g.opt("flipWinding", d, |v, d| boolean(v, d, "flipWinding"));
    let velocity = g.opt("velocity", d, super::motion::velocity);
    g.finish(d);
    let Some((file, file_span)) = file else {
        return;
    };
    if d.error_count() > errors_before {
        return;
    }
    let entry_ops = ops.unwrap_or_default();
    let copies = match (copies, copies_value) {
        (Some(c), _) => c,
        (None, None) => vec![(Vec::new(), None)],
        (None, Some(_)) => return,
    };
    let Some(model_name) = read_model(&file, file_span, d, out, files) else {
        return;
    };
    let entry = Entry {
        file_span,
        material: material.map(|m| out.intern(m)),
        flip_winding: flip_winding.unwrap_or(false),
        shading,
        velocity: velocity.unwrap_or(glam::Vec3::ZERO),
    };
    if !materials_usable(&model_name, &entry, d, out) {
        return;
    }
    for (copy_ops, copy_span) in copies {
        let ops: Vec<Transform> = entry_ops.iter().chain(&copy_ops).cloned().collect();
        let (world, flip_face) = Transform::compose(&ops);
        let span = copy_span
            .or(transform_value.map(|t| t.span))
            .unwrap_or(file_span);
        let errors = d.error_count();
        invertible(&world, span, d);
        if d.error_count() > errors {
            return;
        }
        place(&model_name, &entry, world, flip_face, span, d, out);
    }
}

/// What an entry gives every instance it places.
struct Entry {
    file_span: Span,
    material: Option<MaterialId>,
    flip_winding: bool,
    /// As written; None: smooth where the mesh has normals.
    shading: Option<Shading>,
    /// Every instance's `velocity` (zero when still).
    velocity: glam::Vec3,
}

/// Reads the model `file` (relative to the scene file holding `file_span`) unless it has been
/// read, and returns its display name; None when it does not load (with the error recorded).
fn read_model(
    file: &str,
    file_span: Span,
    d: &mut Diags,
    out: &mut Primitives,
    files: ModelFiles,
) -> Option<String> {
    let resolver = files.resolver;
    let scene_file = d.file_of(file_span);
    let name = resolver.name(file, Some(&scene_file));
    if let Some(cached) = out.models.get(&name) {
        return cached.is_some().then_some(name);
    }
    let read = |path: &str, from: &str| resolver.load_bytes(path, Some(from), MAX_MODEL_BYTES);
    let result = read(file, &scene_file)
        .map_err(ModelError::Read)
        .and_then(|(name, bytes)| {
            model::load(&name, &bytes, &|path| read(path, &name), files.progress)
        });
    match result {
        Ok(m) => {
            add_model(&name, m, file_span, d, out);
            Some(name)
        }
        Err(err) => {
            out.models.insert(name, None);
            d.push_error(
                Diagnostic::error(file_span, format!("cannot load the mesh `{file}`"))
                    .with_label("this model file".to_string())
                    .with_note(err.to_string()),
            );
            None
        }
    }
}

/// A model's material with its image ids (into the model's images) made the scene's.
fn with_scene_images(material: Material, images: &[ImageId]) -> Material {
    let remap = |t: Texture| match t {
        Texture::Image {
            image,
            factor,
            wrap,
            scale,
            offset,
        } => Texture::Image {
            image: images[image.0 as usize],
            factor,
            wrap,
            scale,
            offset,
        },
        other => other,
    };
    match material {
        Material::Lambertian { albedo } => Material::Lambertian {
            albedo: remap(albedo),
        },
        Material::Metal { albedo, fuzz } => Material::Metal {
            albedo: remap(albedo),
            fuzz,
        },
        other => other,
    }
}

/// Adds a freshly read model's meshes and materials to the scene, and warns of what it left
/// out.
fn add_model(name: &str, m: model::Model, file_span: Span, d: &mut Diags, out: &mut Primitives) {
    let images: Vec<ImageId> = m
        .images
        .into_iter()
        .map(|image| d.add_loaded_image(image, file_span))
        .collect();
    let materials: Vec<MaterialId> = m
        .materials
        .into_iter()
        .map(|x| out.intern(with_scene_images(x, &images)))
        .collect();
    let mut ids = Vec::with_capacity(m.meshes.len());
    for mut mesh in m.meshes {
        mesh.material = mesh
            .material
            .and_then(|l| materials.get(l.0 as usize).copied());
        ids.push(MeshId(out.meshes.len() as u32));
        out.meshes.push(mesh);
    }
    if m.degenerate > 0 {
        d.warn(
            file_span,
            format!(
                "{} of the {} triangles of `{name}` have no area",
                m.degenerate, m.triangles
            ),
            "degenerate triangles",
            "they can never be hit, so they are left out of the scene",
        );
    }
    for note in m.notes {
        d.warn(
            file_span,
            format!("`{name}`: {note}"),
            "in this model",
            "the rest of the model loads",
        );
    }
    out.models.insert(
        name.to_string(),
        Some(LoadedModel {
            meshes: ids,
            placements: m.placements,
            material_error: m.material_error,
            material_notes: m.material_notes,
            materials_noted: false,
        }),
    );
}

/// Checks that every mesh of the model has a material under the entry (the file's, or the
/// entry's own), recording the error when not; gives the notes about the file's materials the
/// first time they are used.
fn materials_usable(model_name: &str, entry: &Entry, d: &mut Diags, out: &mut Primitives) -> bool {
    if entry.material.is_some() {
        return true;
    }
    let Some(Some(model)) = out.models.get_mut(model_name) else {
        return false;
    };
    if let Some(err) = &model.material_error {
        d.push_error(
            Diagnostic::error(
                entry.file_span,
                format!("cannot read the materials of `{model_name}`"),
            )
            .with_label("this model file".to_string())
            .with_note(format!(
                "{err}; give the entry a `material` of its own to use the geometry alone"
            )),
        );
        return false;
    }
    if !std::mem::replace(&mut model.materials_noted, true) {
        for note in &model.material_notes {
            d.warn(
                entry.file_span,
                format!("`{model_name}`: {note}"),
                "in this model",
                "the rest of the model loads",
            );
        }
    }
    let bare = model
        .meshes
        .iter()
        .map(|&id| &out.meshes[id.0 as usize])
        .find(|mesh| mesh.material.is_none());
    if let Some(mesh) = bare {
        d.push_error(
            Diagnostic::error(
                entry.file_span,
                format!("`{model_name}` gives no material to {}", mesh.name),
            )
            .with_label("a mesh without a material".to_string())
            .with_note(
                "give the entry a `material`, which every mesh of the file then takes".to_string(),
            ),
        );
        return false;
    }
    true
}

/// Places every mesh of the model once under `world`.
fn place(
    model_name: &str,
    entry: &Entry,
    world: Affine3A,
    flip_face: bool,
    span: Span,
    d: &mut Diags,
    out: &mut Primitives,
) {
    let Some(Some(model)) = out.models.get(model_name) else {
        return;
    };
    let placements: Vec<(MeshId, Affine3A)> = model
        .placements
        .iter()
        .map(|&(mesh, t)| (model.meshes[mesh], world * t))
        .collect();
    for (id, world_from_object) in placements {
        // A file's own node transforms may make an invertible placement singular.
        let errors = d.error_count();
        invertible(&world_from_object, span, d);
        if d.error_count() > errors {
            return;
        }
        let mesh = &mut out.meshes[id.0 as usize];
        if !within_world(mesh, &world_from_object) {
            d.push_error(
                Diagnostic::error(
                    span,
                    format!(
                        "`{model_name}` ({}) reaches too far from the origin",
                        mesh.name
                    ),
                )
                .with_label("too large or too far away".to_string())
                .with_note(format!(
                    "every shape must lie within {MAX_COORDINATE:e} scene units of the \
                         origin, after its transform"
                )),
            );
            return;
        }
        let shading = match entry.shading {
            Some(Shading::Smooth) => {
                if mesh.normals.is_empty() {
                    mesh.compute_normals();
                }
                Shading::Smooth
            }
            Some(Shading::Flat) => Shading::Flat,
            None if mesh.normals.is_empty() => Shading::Flat,
            None => Shading::Smooth,
        };
        out.instances.push(MeshInstance {
            mesh: id,
            material: entry.material,
            world_from_object,
            flip_face,
            flip_winding: entry.flip_winding,
            shading,
            velocity: entry.velocity,
        });
    }
}

/// Whether the mesh's box lies within the world's bounds under `m`.
fn within_world(mesh: &crate::scene::Mesh, m: &Affine3A) -> bool {
    let Some((lo, hi)) = mesh.bounds() else {
        return true;
    };
    (0..8).all(|i| {
        let corner = glam::Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
        values::within_world(m.transform_point3(corner))
    })
}

/// `instances = ( { ... }, ... )`: a list of transforms (each a group, or a list of groups),
/// one copy of the model per transform, each with the span to report it at.
fn copies(v: &Value, d: &mut Diags) -> Option<Vec<(Vec<Transform>, Option<Span>)>> {
    let items: Vec<Value> = match &v.kind {
        ValueKind::List(items) => items.iter().collect(),
        ValueKind::Array(items) if items.is_empty() => Vec::new(),
        _ => {
            d.push_error(
                Diagnostic::error(
                    v.span,
                    format!(
                        "`instances` must be a list of transforms, found {}",
                        values::a(v)
                    ),
                )
                .with_label("expected a list ( { ... }, { ... } )".to_string())
                .with_note(
                    "each element is a transform that places one copy of the model".to_string(),
                ),
            );
            return None;
        }
    };
    let errors_before = d.error_count();
    let read: Vec<_> = items
        .iter()
        .filter_map(|item| transform::transform(item, d).map(|ops| (ops, Some(item.span))))
        .collect();
    if read.is_empty() && d.error_count() == errors_before {
        d.warn(
            v.span,
            "`instances` is empty: the model is not placed",
            "no copies",
            "each element of `instances` places one copy of the model",
        );
    }
    (d.error_count() == errors_before).then_some(read)
}

/// `shading = "smooth" | "flat"`, in either case, quoted or bare.
fn shading(v: &Value, d: &mut Diags) -> Option<Shading> {
    let name = values::name(v, d, "shading")?;
    match name.to_ascii_lowercase().as_str() {
        "smooth" => Some(Shading::Smooth),
        "flat" => Some(Shading::Flat),
        _ => {
            d.error(
                v.span,
                format!("`shading` must be \"smooth\" or \"flat\", found \"{name}\""),
                "not a shading",
            );
            None
        }
    }
}

/// A boolean `true` or `false`.
fn boolean(v: &Value, d: &mut Diags, key: &str) -> Option<bool> {
    match v.kind {
        ValueKind::Bool(b) => Some(b),
        _ => {
            d.error(
                v.span,
                format!("`{key}` must be true or false, found {}", values::a(v)),
                "expected true or false",
            );
            None
        }
    }
}
