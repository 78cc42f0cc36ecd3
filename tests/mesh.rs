//! Triangle meshes end to end: model files (OBJ with MTL, glTF, GLB) loaded into the scene
//! with their materials and instances, the generated models of `scenes/models/`, and the
//! geometry both renderers trace.

#[path = "../tools/models/generate.rs"]
mod generate;

use generate::*;
use glam::{Affine3A, Vec3};
use raytracer::config::MemoryResolver;
use raytracer::scene::{self, LoadedScene, Material, SceneError, Shading, Texture};

// ---------------------------------------------------------------------------------------------
// Helpers

const CAMERA: &str = "camera : { look_from = { x = 0; y = 0; z = -5; }; \
                      look_at = { x = 0; y = 0; z = 0; }; up = { x = 0; y = 1; z = 0; }; };\n";

const GREY: &str = "material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; };";

/// A scene whose `primitives` hold `meshes = ( ENTRIES );`, under an ambient light.
fn with_meshes(entries: &str) -> String {
    format!("{CAMERA}primitives : {{ meshes = ( {entries} ); }};\nlights : {{ ambient = 0.5; }};\n")
}

/// Loads `text` as `dir/scene.cfg` with the model files `files` (names relative to `dir/`).
fn load_with(text: &str, files: &[(&str, Vec<u8>)]) -> Result<LoadedScene, SceneError> {
    let mut resolver = MemoryResolver::new();
    for (name, bytes) in files {
        resolver = resolver.with_bytes(format!("dir/{name}"), bytes.clone());
    }
    scene::load_str("dir/scene.cfg", text, &resolver)
}

/// The error of a load that must fail.
fn load_err(text: &str, files: &[(&str, Vec<u8>)]) -> SceneError {
    match load_with(text, files) {
        Ok(_) => panic!("loaded but should not have:\n{text}"),
        Err(err) => err,
    }
}

fn load(text: &str, files: &[(&str, Vec<u8>)]) -> LoadedScene {
    load_with(text, files).unwrap_or_else(|e| panic!("did not load:\n{e}"))
}

fn solid(m: &Material) -> (&'static str, Vec3) {
    match m {
        Material::Lambertian {
            albedo: Texture::Solid(c),
        } => ("Lambertian", *c),
        Material::Metal {
            albedo: Texture::Solid(c),
            ..
        } => ("Metal", *c),
        Material::DiffuseLight {
            emit: Texture::Solid(c),
        } => ("diffuseLight", *c),
        Material::Dielectric { ref_idx } => ("Dielectric", Vec3::splat(*ref_idx)),
        other => panic!("unexpected material {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Loading

#[test]
fn the_committed_models_are_what_the_generator_writes() {
    for (name, bytes) in scene_models() {
        let path = format!("{}/scenes/models/{name}", env!("CARGO_MANIFEST_DIR"));
        let committed = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert!(
            committed == bytes,
            "{path} differs from the generator's output: run `cargo run --example models`"
        );
    }
}

#[test]
fn obj_gltf_and_glb_of_one_model_load_the_same_geometry() {
    let g = icosphere(2);
    let files = [
        ("m.obj", to_obj(&g, None).into_bytes()),
        ("m.gltf", to_gltf(&g, None).into_bytes()),
        ("m.glb", to_glb(&g, None)),
    ];
    let entries = format!(
        "{{ file = \"m.obj\"; {GREY} }}, {{ file = \"m.gltf\"; {GREY} }}, {{ file = \"m.glb\"; {GREY} }}"
    );
    let s = load(&with_meshes(&entries), &files).scene;
    assert_eq!((s.meshes.len(), s.instances.len()), (3, 3));
    // OBJ numbers its vertices in the order faces use them, glTF as stored: compare each
    // triangle's corners by value.
    let corners = |m: &raytracer::scene::Mesh| -> Vec<[f32; 24]> {
        m.triangles
            .iter()
            .map(|t| {
                let mut c = [0.0; 24];
                for (k, &i) in t.iter().enumerate() {
                    let i = i as usize;
                    c[k * 8..k * 8 + 3].copy_from_slice(&m.positions[i].to_array());
                    c[k * 8 + 3..k * 8 + 6].copy_from_slice(&m.normals[i].to_array());
                    c[k * 8 + 6..k * 8 + 8].copy_from_slice(&m.uvs[i].to_array());
                }
                c
            })
            .collect()
    };
    let obj = corners(&s.meshes[0]);
    assert_eq!(obj.len(), 320);
    assert_eq!(s.meshes[1].positions.len(), 162);
    for other in &s.meshes[1..] {
        assert_eq!(corners(other), obj);
    }
    assert!(s.instances.iter().all(|i| i.shading == Shading::Smooth));
    // Positions are read exactly as generated.
    let first = g.triangles[0][0] as usize;
    assert_eq!(&obj[0][..3], &g.positions[first]);
}

#[test]
fn a_file_named_twice_and_placed_by_instances_is_stored_once() {
    let files = [("tri.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec())];
    let entries = format!(
        "{{ file = \"tri.obj\"; {GREY} }}, \
         {{ file = \"./tri.obj\"; {GREY} transform = {{ scale = 2.0; }}; \
            instances = ( {{ translate = {{ x = 10.0; }}; }}, ( {{ rotate = {{ degree = 90.0; }}; }}, {{ FlipFace = {{}}; }} ) ); }}"
    );
    let s = load(&with_meshes(&entries), &files).scene;
    assert_eq!(s.meshes.len(), 1, "one file, one stored mesh");
    assert_eq!(s.instances.len(), 3);
    assert!(s.instances.iter().all(|i| i.mesh.0 == 0));
    // `transform` first (scale 2), then each instance's own transform.
    let at = |i: usize, p: Vec3| s.instances[i].world_from_object.transform_point3(p);
    assert_eq!(at(0, Vec3::X), Vec3::X);
    assert_eq!(at(1, Vec3::X), Vec3::new(12.0, 0.0, 0.0));
    assert!((at(2, Vec3::X) - Vec3::new(0.0, 0.0, -2.0)).length() < 1e-6);
    assert!(!s.instances[1].flip_face && s.instances[2].flip_face);
}

#[test]
fn mtl_materials_map_by_the_documented_rule_one_mesh_per_material() {
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\
               o a\nusemtl matte\nf 1 2 3\nusemtl mirror\nf 1 3 2\no b\nusemtl glass\nf 2 3 1\nusemtl lamp\nf 3 1 2\n";
    let mtl = "newmtl matte\nKd 0.2 0.4 0.6\n\
               newmtl mirror\nKd 0.1 0.1 0.1\nKs 0.9 0.8 0.7\nNs 1000\nillum 3\n\
               newmtl glass\nNi 1.33\nd 0.1\n\
               newmtl lamp\nKd 0 0 0\nKe 5 4 3\n";
    let files = [
        ("m.obj", obj.as_bytes().to_vec()),
        ("m.mtl", mtl.as_bytes().to_vec()),
    ];
    let s = load(&with_meshes("{ file = \"m.obj\"; }"), &files).scene;
    assert_eq!(s.meshes.len(), 4);
    let kinds: Vec<(&str, Vec3)> = s
        .meshes
        .iter()
        .map(|m| solid(&s.materials[m.material.expect("every mesh has one").0 as usize]))
        .collect();
    assert_eq!(kinds[0], ("Lambertian", Vec3::new(0.2, 0.4, 0.6)));
    assert_eq!(kinds[1], ("Metal", Vec3::new(0.9, 0.8, 0.7)));
    assert_eq!(kinds[2], ("Dielectric", Vec3::splat(1.33)));
    assert_eq!(kinds[3], ("diffuseLight", Vec3::new(5.0, 4.0, 3.0)));
    let Material::Metal { fuzz, .. } = s.materials[s.meshes[1].material.unwrap().0 as usize] else {
        unreachable!()
    };
    assert!((fuzz - (2.0f32 / 1002.0).sqrt()).abs() < 1e-6);
    assert!(s.instances.iter().all(|i| i.material.is_none()));
}

#[test]
fn gltf_materials_map_by_the_documented_rule() {
    let g = icosphere(0);
    let cases = [
        (
            GltfMaterial::diffuse([0.2, 0.3, 0.4]),
            ("Lambertian", Vec3::new(0.2, 0.3, 0.4)),
        ),
        (
            GltfMaterial {
                metallic: 1.0,
                roughness: 0.25,
                ..GltfMaterial::diffuse([0.9, 0.8, 0.1])
            },
            ("Metal", Vec3::new(0.9, 0.8, 0.1)),
        ),
        (
            GltfMaterial {
                transmission: 1.0,
                ior: 1.7,
                ..GltfMaterial::diffuse([1.0; 3])
            },
            ("Dielectric", Vec3::splat(1.7)),
        ),
        (
            GltfMaterial {
                emissive: [3.0, 2.0, 1.0],
                ..GltfMaterial::diffuse([0.5; 3])
            },
            ("diffuseLight", Vec3::new(3.0, 2.0, 1.0)),
        ),
    ];
    for (material, expected) in cases {
        let files = [("m.glb", to_glb(&g, Some(&material)))];
        let s = load(&with_meshes("{ file = \"m.glb\"; }"), &files).scene;
        let m = &s.materials[s.meshes[0].material.unwrap().0 as usize];
        assert_eq!(solid(m), expected, "{material:?}");
        if let Material::Metal { fuzz, .. } = m {
            assert_eq!(*fuzz, 0.25);
        }
    }
}

#[test]
fn gltf_nodes_place_their_meshes_under_the_composed_transforms() {
    // A parent node moved by +5 in x holds two children using the same mesh, one scaled by 2,
    // one rotated; a third root node is not in the scene and must be ignored.
    let g = icosphere(0);
    let json = to_gltf(&g, None).replace(
        "\"scenes\": [{ \"nodes\": [0] }], \"nodes\": [{ \"mesh\": 0 }]",
        "\"scenes\": [{ \"nodes\": [0] }], \"nodes\": [\
         { \"translation\": [5.0, 0.0, 0.0], \"children\": [1, 2] }, \
         { \"mesh\": 0, \"scale\": [2.0, 2.0, 2.0] }, \
         { \"mesh\": 0, \"rotation\": [0.0, 0.7071068, 0.0, 0.7071068] }, \
         { \"mesh\": 0, \"translation\": [100.0, 0.0, 0.0] }]",
    );
    let files = [("m.gltf", json.into_bytes())];
    let entry =
        format!("{{ file = \"m.gltf\"; {GREY} transform = {{ translate = {{ y = 1.0; }}; }}; }}");
    let s = load(&with_meshes(&entry), &files).scene;
    assert_eq!((s.meshes.len(), s.instances.len()), (1, 2));
    let mut placed: Vec<Vec3> = s
        .instances
        .iter()
        .map(|i| i.world_from_object.transform_point3(Vec3::X))
        .collect();
    placed.sort_by(|a, b| a.x.total_cmp(&b.x));
    // Rotated 90° about Y: +X goes to -Z; then the parent's +5 x, then the entry's +1 y.
    assert!(
        (placed[0] - Vec3::new(5.0, 1.0, -1.0)).length() < 1e-5,
        "{placed:?}"
    );
    assert!(
        (placed[1] - Vec3::new(7.0, 1.0, 0.0)).length() < 1e-5,
        "{placed:?}"
    );
}

#[test]
fn an_entry_material_or_colour_replaces_the_files_and_needs_no_library() {
    let files = [(
        "m.obj",
        b"mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n".to_vec(),
    )];
    let s = load(
        &with_meshes(&format!(
            "{{ file = \"m.obj\"; {GREY} }}, {{ file = \"m.obj\"; color = {{ r = 0.1; g = 0.2; b = 0.3; }}; }}"
        )),
        &files,
    )
    .scene;
    let of = |i: usize| solid(&s.materials[s.instances[i].material.unwrap().0 as usize]);
    assert_eq!(of(0), ("Lambertian", Vec3::splat(0.5)));
    assert_eq!(of(1), ("Lambertian", Vec3::new(0.1, 0.2, 0.3)));
    // Without one, the missing library is the error.
    let err = load_err(&with_meshes("{ file = \"m.obj\"; }"), &files);
    assert!(
        err.to_string().contains("cannot read `dir/missing.mtl`"),
        "{err}"
    );
}

#[test]
fn shading_follows_the_file_unless_asked_and_smooth_computes_missing_normals() {
    let g = icosphere(1);
    let bare = Geometry {
        normals: Vec::new(),
        ..g.clone()
    };
    let files = [
        ("n.obj", to_obj(&g, None).into_bytes()),
        ("bare.obj", to_obj(&bare, None).into_bytes()),
    ];
    let entries = format!(
        "{{ file = \"n.obj\"; {GREY} }}, {{ file = \"n.obj\"; {GREY} shading = \"flat\"; }}, \
         {{ file = \"bare.obj\"; {GREY} }}, {{ file = \"bare.obj\"; {GREY} shading = \"Smooth\"; flipWinding = true; }}"
    );
    let s = load(&with_meshes(&entries), &files).scene;
    let shading: Vec<Shading> = s.instances.iter().map(|i| i.shading).collect();
    assert_eq!(
        shading,
        [
            Shading::Smooth,
            Shading::Flat,
            Shading::Flat,
            Shading::Smooth
        ]
    );
    assert!(s.instances[3].flip_winding && !s.instances[2].flip_winding);
    // The computed normals of a sphere point outward, close to the positions.
    let m = &s.meshes[1];
    assert_eq!(m.normals.len(), m.positions.len());
    for (n, p) in m.normals.iter().zip(&m.positions) {
        assert!(n.dot(*p) > 0.98, "{n} at {p}");
    }
}

#[test]
fn model_paths_resolve_against_the_scene_file_that_names_them() {
    // The entry is written in an included file in `dir/sub/`: its model is `dir/sub/m.obj`.
    let text = format!("{CAMERA}@include \"sub/prims.cfg\"\nlights : {{ ambient = 0.5; }};\n");
    let resolver = MemoryResolver::new()
        .with_file(
            "dir/sub/prims.cfg",
            format!("primitives : {{ meshes = ( {{ file = \"m.obj\"; {GREY} }} ); }};\n"),
        )
        .with_bytes(
            "dir/sub/m.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
        );
    let s = scene::load_str("dir/scene.cfg", &text, &resolver)
        .unwrap_or_else(|e| panic!("{e}"))
        .scene;
    assert_eq!(s.instances.len(), 1);
    assert_eq!(
        s.instances[0].world_from_object,
        Affine3A::IDENTITY,
        "an OBJ places its mesh untransformed"
    );
}

#[test]
fn broken_binary_gltf_is_an_error_naming_the_file_never_a_panic() {
    let g = icosphere(0);
    let glb = to_glb(&g, None);
    let entry = format!("{{ file = \"m.glb\"; {GREY} }}");
    // Truncated at every length of its header and first chunk, and with its chunk length
    // claiming more than the file holds.
    for cut in [0, 4, 11, 12, 19, 20, 40, glb.len() - 1] {
        let err = load_err(&with_meshes(&entry), &[("m.glb", glb[..cut].to_vec())]);
        assert!(
            err.to_string().contains("cannot load the mesh `m.glb`"),
            "{cut}: {err}"
        );
    }
    let mut lying = glb.clone();
    lying[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(load_with(&with_meshes(&entry), &[("m.glb", lying)]).is_err());
    // An accessor reaching past its buffer view.
    let json = to_gltf(&g, None).replace("\"count\": 12,", "\"count\": 13,");
    let err = load_err(
        &with_meshes(&format!("{{ file = \"m.gltf\"; {GREY} }}")),
        &[("m.gltf", json.into_bytes())],
    );
    assert!(
        err.to_string()
            .contains("reaches past the end of its buffer"),
        "{err}"
    );
}
