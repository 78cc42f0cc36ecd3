//! Triangle meshes end to end: model files (OBJ with MTL, glTF, GLB) loaded into the scene
//! with their materials and instances, the generated models of `scenes/models/`, and the
//! geometry both renderers trace.

#[path = "../tools/models/generate.rs"]
mod generate;
#[path = "support/tilted_light.rs"]
mod tilted_light;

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
    let loaded = load(&with_meshes(&entry), &files);
    // The mesh is reached, through the children: no warning of a mesh left out.
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let s = loaded.scene;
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
fn gltf_meshes_that_no_node_of_the_scene_reaches_are_left_out_with_a_warning() {
    // The scene's one node holds no mesh; mesh 0 hangs under a root node outside the scene.
    let g = icosphere(0);
    let one = to_gltf(&g, None);
    let json = one.replace(
        "\"scenes\": [{ \"nodes\": [0] }], \"nodes\": [{ \"mesh\": 0 }]",
        "\"scenes\": [{ \"nodes\": [0] }], \"nodes\": [{ }, { \"mesh\": 0 }]",
    );
    assert_ne!(json, one, "the node table was replaced");
    let files = [("m.gltf", json.into_bytes())];
    let loaded = load(
        &with_meshes(&format!("{{ file = \"m.gltf\"; {GREY} }}")),
        &files,
    );
    assert!(loaded.scene.instances.is_empty());
    // Left out whole: neither flattened nor uploaded.
    assert!(
        loaded.scene.meshes.is_empty(),
        "{} meshes",
        loaded.scene.meshes.len()
    );
    let messages: Vec<&str> = loaded.warnings.iter().map(|w| w.message.as_str()).collect();
    assert_eq!(
        messages,
        ["`dir/m.gltf`: mesh 0 is in no node of the scene the file renders: it is left out"]
    );
    // Placed, it draws and nothing is said; so too in a file without scenes, whose root nodes
    // are all rendered.
    let no_scene = one.replace(
        "\"scene\": 0, \"scenes\": [{ \"nodes\": [0] }], \"nodes\": [{ \"mesh\": 0 }]",
        "\"nodes\": [{ }, { \"mesh\": 0 }]",
    );
    assert_ne!(no_scene, one, "the scene table was replaced");
    let entry = format!("{{ file = \"m.gltf\"; {GREY} }}");
    for file in [one.clone(), no_scene] {
        let loaded = load(&with_meshes(&entry), &[("m.gltf", file.into_bytes())]);
        assert_eq!(loaded.scene.instances.len(), 1);
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    }
    // A mesh of points only that no node holds gets the note of its points, not this one.
    let messages: Vec<String> = match load_with(&with_meshes(&entry), &[("m.gltf", points(&one))]) {
        Ok(loaded) => loaded.warnings.iter().map(|w| w.message.clone()).collect(),
        Err(err) => vec![err.to_string()],
    };
    assert_eq!(
        messages,
        ["`dir/m.gltf`: mesh 1 primitive 0 draws Points, not triangles: it is left out"]
    );
}

/// The model `one` with a second mesh, its primitive drawn as points, that no node holds.
fn points(one: &str) -> Vec<u8> {
    let start = one.find("\"meshes\": [").expect("a mesh table") + "\"meshes\": [".len();
    let end = one.find("], \"buffers\"").expect("the mesh table's end");
    let mesh = &one[start..end];
    let dots = mesh.replacen("\"primitives\": [{ ", "\"primitives\": [{ \"mode\": 0, ", 1);
    assert_ne!(dots, mesh, "the primitive draws points");
    format!("{}{mesh}, {dots}{}", &one[..start], &one[end..]).into_bytes()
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
    // A header whose length is below its own size (the crate subtracted it unchecked; found by
    // fuzzing).
    let mut short = glb.clone();
    short[8..12].copy_from_slice(&3u32.to_le_bytes());
    let err = load_err(&with_meshes(&entry), &[("m.glb", short)]);
    assert!(err.to_string().contains("not a valid GLB file"), "{err}");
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
    // A POSITION accessor that does not exist (which `gltf-json`'s own validation looks up
    // unchecked; found by fuzzing).
    let json = to_gltf(&g, None).replace("\"POSITION\": 0", "\"POSITION\": 99");
    let err = load_err(
        &with_meshes(&format!("{{ file = \"m.gltf\"; {GREY} }}")),
        &[("m.gltf", json.into_bytes())],
    );
    assert!(
        err.to_string()
            .contains("POSITION accessor 99 does not exist"),
        "{err}"
    );
}

// ---------------------------------------------------------------------------------------------
// Geometry on the CPU twin

use raytracer::cpu::integrator::{ROULETTE_DEPTH, ROULETTE_MAX_SURVIVAL};
use raytracer::cpu::intersect::{closest_hit, Hit};
use raytracer::cpu::ray::{Ray, T_FAR};
use raytracer::cpu::trace_sample;
use raytracer::layout::{flatten, SceneBuffers, LIGHT_TRIANGLE, SHAPE_MESH};
use raytracer::scene::{Camera, Lights, MaterialId, Mesh, MeshId, MeshInstance, Scene, Transform};

/// A camera at `eye` looking at the origin, `size` pixels square.
fn camera(eye: Vec3, at: Vec3, size: u32, spp: u32, vfov: f32) -> Camera {
    Camera {
        width: size,
        height: size,
        samples: spp,
        look_from: eye,
        look_at: at,
        up: Vec3::Y,
        vfov_degrees: vfov,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 10.0,
        max_depth: 64,
        seed: 1,
        shutter: [0.0, 1.0],
        path: raytracer::scene::CameraPath::STILL,
    }
}

/// The unit square z = 0, x and y in [0, 1], as two triangles facing +Z, with a vertex normal
/// leaning toward each corner and texture coordinates (x, y).
fn quad() -> Mesh {
    let positions = vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    Mesh {
        name: "quad".into(),
        normals: positions
            .iter()
            .map(|p| {
                (Vec3::Z + 0.5 * (p.truncate().extend(0.0) - Vec3::new(0.5, 0.5, 0.0))).normalize()
            })
            .collect(),
        uvs: positions.iter().map(|p| p.truncate()).collect(),
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        positions,
        material: Some(MaterialId(0)),
    }
}

fn instance(ops: &[Transform], shading: Shading, flip_winding: bool) -> MeshInstance {
    let (world_from_object, flip_face) = Transform::compose(ops);
    MeshInstance {
        mesh: MeshId(0),
        material: None,
        world_from_object,
        flip_face,
        flip_winding,
        shading,
        velocity: Vec3::ZERO,
    }
}

/// A scene of `instances` of `mesh` (grey Lambertian) under an ambient light.
fn mesh_scene(mesh: Mesh, instances: Vec<MeshInstance>, cam: Camera, ambient: f32) -> Scene {
    Scene {
        camera: cam,
        objects: Vec::new(),
        materials: vec![Material::Lambertian {
            albedo: Texture::Solid(Vec3::splat(0.5)),
        }],
        lights: Lights {
            ambient: Vec3::splat(ambient),
            ..Lights::default()
        },
        meshes: vec![mesh],
        instances,
        images: Vec::new(),
    }
}

fn hit(buffers: &SceneBuffers, origin: Vec3, direction: Vec3) -> Option<Hit> {
    closest_hit(
        buffers,
        &Ray {
            origin,
            direction: direction.normalize(),
            time: 0.0,
        },
        T_FAR,
    )
}

#[test]
fn mesh_triangles_are_hit_at_known_points_normals_and_uvs_under_transforms_and_instancing() {
    // The object point (0.25, 0.5) lies in triangle (0, 2, 3) with barycentric weights 0.5,
    // 0.25, 0.25, so its shading normal is those weights on the corners' normals.
    let m = quad();
    let object_point = Vec3::new(0.25, 0.5, 0.0);
    let shading_object = m.normals[0] * 0.5 + m.normals[2] * 0.25 + m.normals[3] * 0.25;
    let cases: Vec<(&str, Vec<Transform>, Shading, bool)> = vec![
        ("identity", vec![], Shading::Smooth, false),
        (
            "scaled and moved",
            vec![
                Transform::Scale(Vec3::new(2.0, 3.0, 1.0)),
                Transform::Translate(Vec3::new(5.0, 0.0, 0.0)),
            ],
            Shading::Smooth,
            false,
        ),
        (
            "rotated and mirrored",
            vec![
                Transform::Rotate(Vec3::new(30.0, 45.0, 10.0)),
                Transform::Scale(Vec3::new(-1.0, 1.0, 1.0)),
            ],
            Shading::Smooth,
            false,
        ),
        (
            "flat",
            vec![Transform::Translate(Vec3::new(0.0, 0.0, 7.0))],
            Shading::Flat,
            false,
        ),
        (
            "wound the other way",
            vec![Transform::Translate(Vec3::new(0.0, -9.0, 0.0))],
            Shading::Smooth,
            true,
        ),
    ];
    let instances = cases
        .iter()
        .map(|(_, ops, s, f)| instance(ops, *s, *f))
        .collect();
    let cam = camera(Vec3::new(0.0, 0.0, -10.0), Vec3::ZERO, 1, 1, 40.0);
    let buffers = flatten(&mesh_scene(m, instances, cam, 0.0)).unwrap();
    // Five instances of one mesh: five top-level leaves, one mesh's triangles stored.
    let instances = buffers
        .primitives
        .iter()
        .filter(|p| p.kind & 0xff == SHAPE_MESH)
        .count();
    assert_eq!((instances, buffers.geometry.len()), (5, 2 * 3 + 4));
    for (name, ops, shading, flip) in &cases {
        let (world, _) = Transform::compose(ops);
        let inverse_transpose = world.matrix3.inverse().transpose();
        let sign = if *flip { -1.0 } else { 1.0 };
        let n = (inverse_transpose * Vec3::Z * sign).normalize();
        let p = world.transform_point3(object_point);
        // From 3 units in front of the surface, straight at it.
        let h = hit(&buffers, p + 3.0 * n, -n).unwrap_or_else(|| panic!("{name}: missed"));
        assert!((h.t - 3.0).abs() < 1e-5, "{name}: t = {}", h.t);
        assert!(
            (h.p - p).length() < 1e-5,
            "{name}: p = {}, expected {p}",
            h.p
        );
        assert!(
            (h.normal - n).length() < 1e-5,
            "{name}: normal {} != {n}",
            h.normal
        );
        let s = match shading {
            Shading::Smooth => (inverse_transpose * shading_object * sign).normalize(),
            Shading::Flat => n,
        };
        assert!(
            (h.shading_normal - s).length() < 1e-5,
            "{name}: shading {} != {s}",
            h.shading_normal
        );
        assert!(
            (h.uv - glam::Vec2::new(0.25, 0.5)).length() < 1e-6,
            "{name}: uv {}",
            h.uv
        );
        assert_eq!(h.material, 0);
        // From behind, the same point and the same (front) normals.
        let back =
            hit(&buffers, p - 2.0 * n, n).unwrap_or_else(|| panic!("{name}: missed from behind"));
        assert!(
            (back.t - 2.0).abs() < 1e-5 && (back.normal - n).length() < 1e-5,
            "{name}"
        );
        // Beside the quad (object x = 1.5): nothing.
        let beside = world.transform_point3(Vec3::new(1.5, 0.5, 0.0));
        assert!(
            hit(&buffers, beside + 3.0 * n, -n).is_none(),
            "{name}: hit beside the quad"
        );
    }
}

/// Every sample of every pixel of `buffers`, as (pixel, sample, radiance).
fn samples(buffers: &SceneBuffers) -> Vec<((u32, u32), u32, Vec3, u32)> {
    let h = &buffers.header;
    let mut out = Vec::new();
    for py in 0..h.height {
        for px in 0..h.width {
            for i in 0..h.samples {
                let s = trace_sample(buffers, px, py, i);
                out.push(((px, py), i, s.radiance, s.rays));
            }
        }
    }
    out
}

/// What a lossless path of `rays` rays brings back from the furnace's sky of 0.7: the sky
/// divided by `ROULETTE_MAX_SURVIVAL` once per Russian roulette it survived (one at each
/// scattering after `ROULETTE_DEPTH` bounces).
fn furnace_value(rays: u32) -> f32 {
    let survivals = rays.saturating_sub(ROULETTE_DEPTH + 1) as i32;
    0.7 / ROULETTE_MAX_SURVIVAL.powi(survivals)
}

/// Whether a sample of a lossless furnace is what a path of its rays brings back: the sky
/// after its survivals, or 0 from a path that roulette ended.
fn lossless(r: Vec3, rays: u32) -> bool {
    let expected = furnace_value(rays);
    r.x == r.y
        && r.y == r.z
        && ((r.x == 0.0 && rays > ROULETTE_DEPTH) || (r.x - expected).abs() <= 1e-4 * expected)
}

/// The mean of the samples' red channel and its standard error.
fn mean_and_error(all: &[((u32, u32), u32, Vec3, u32)]) -> (f64, f64) {
    let n = all.len() as f64;
    let mean = all.iter().map(|s| f64::from(s.2.x)).sum::<f64>() / n;
    let var = all
        .iter()
        .map(|s| (f64::from(s.2.x) - mean).powi(2))
        .sum::<f64>()
        / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// The scene of the icosphere `file` (with `shading`) under `material`, scaled by `size` and
/// moved to `at`, seen from 4 sizes away, under a uniform sky of 0.7.
fn furnace(
    file: &str,
    shading: &str,
    material: &str,
    at: Vec3,
    size: f32,
    files: &[(&str, Vec<u8>)],
) -> SceneBuffers {
    let eye = at + Vec3::new(0.0, 0.5, -4.0) * size;
    let text = format!(
        "camera : {{ resolution = {{ width = 12; height = 12; }}; samples = 4; maxDepth = 64; \
           fieldOfView = 40.0; look_from = {{ x = {:?}; y = {:?}; z = {:?}; }}; \
           look_at = {{ x = {:?}; y = {:?}; z = {:?}; }}; up = {{ x = 0; y = 1; z = 0; }}; }};\n\
         primitives : {{ meshes = ( {{ file = \"{file}\"; shading = \"{shading}\"; material = {material}; \
           transform = ( {{ scale = {size:?}; }}, {{ translate = {{ x = {:?}; y = {:?}; z = {:?}; }}; }} ); }} ); }};\n\
         lights : {{ ambient = 0.7; }};\n",
        eye.x, eye.y, eye.z, at.x, at.y, at.z, at.x, at.y, at.z
    );
    flatten(&load(&text, files).scene).unwrap()
}

/// Asserts that the furnace's sphere is seen: a path that meets it casts a second ray (a
/// furnace alone cannot tell a sphere missed everywhere from one that vanishes).
fn assert_seen(buffers: &SceneBuffers, what: &str) {
    let h = &buffers.header;
    let rays: u32 = (0..h.width * h.height)
        .map(|p| trace_sample(buffers, p % h.width, p / h.width, 0).rays)
        .sum();
    assert!(
        rays > h.width * h.height * 5 / 4,
        "{what}: the mesh is not seen"
    );
}

const WHITE: &str = "{ name = \"Lambertian\"; color = { r = 1.0; g = 1.0; b = 1.0; }; }";
const MIRROR: &str = "{ name = \"Metal\"; color = { r = 1.0; g = 1.0; b = 1.0; }; fuzz = 0.0; }";
const GLASS: &str = "{ name = \"Dielectric\"; refIdx = 1.5; }";

#[test]
fn a_closed_icosphere_from_obj_and_gltf_vanishes_in_a_furnace_at_every_scale() {
    // A closed convex mesh that scatters without loss (white Lambertian, white mirror, clear
    // glass), flat-shaded, under a uniform sky: every path escapes with throughput 1, so every
    // sample is the sky (glass, whose inside reflects, after Russian roulette's survivals; see
    // `lossless`). The white and mirror meshes, convex, are left after one bounce: a ray
    // re-hitting the surface it leaves shows there, and a ray slipping between two triangles
    // as a sample of the wrong value.
    let g = icosphere(2);
    let files = [
        ("ico.obj", to_obj(&g, None).into_bytes()),
        ("ico.gltf", to_gltf(&g, None).into_bytes()),
    ];
    let places = [
        (Vec3::new(0.3, -0.2, 0.1), 1.0),
        (Vec3::new(1e4, -3e3, 5e3), 1000.0),
        (Vec3::new(0.5, 0.5, 0.5), 1e-3),
    ];
    for file in ["ico.obj", "ico.gltf"] {
        for material in [WHITE, MIRROR, GLASS] {
            for (at, size) in places {
                let buffers = furnace(file, "flat", material, at, size, &files);
                assert_seen(&buffers, &format!("{file} at {at}"));
                let all = samples(&buffers);
                for &(pixel, i, r, rays) in &all {
                    let ok = if material == GLASS {
                        lossless(r, rays)
                    } else {
                        rays <= 2 && (r - Vec3::splat(0.7)).abs().max_element() < 1e-4
                    };
                    assert!(
                        ok,
                        "{file} {material} at {at} size {size}, pixel {pixel:?} sample {i}: {r} after {rays} rays"
                    );
                }
                let (mean, se) = mean_and_error(&all);
                assert!(
                    (mean - 0.7).abs() <= 4.0 * se + 1e-6,
                    "{file} {material} at {at} size {size}: mean {mean} ± {se}"
                );
            }
        }
    }
}

#[test]
fn a_smooth_icosphere_in_a_furnace_creates_no_light_and_its_glass_loses_none() {
    // With shading normals the BSDF turns about the interpolated normal; a reflection that
    // would leave below the triangle itself is absorbed (there is nothing it could see but the
    // mesh's inside), so a white Lambertian or mirror may lose a little light near the
    // silhouette but never gain any. Glass loses none: whatever normal it turns about, every
    // path leaves with throughput 1 (after Russian roulette's survivals, see `lossless`).
    let g = icosphere(2);
    let files = [("ico.obj", to_obj(&g, None).into_bytes())];
    for material in [WHITE, MIRROR, GLASS] {
        let buffers = furnace(
            "ico.obj",
            "smooth",
            material,
            Vec3::new(0.3, -0.2, 0.1),
            1.0,
            &files,
        );
        assert_seen(&buffers, material);
        let all = samples(&buffers);
        let (mean, se) = mean_and_error(&all);
        for &(pixel, i, r, rays) in &all {
            assert!(
                r.max_element() <= furnace_value(rays) * (1.0 + 1e-4),
                "{material}: pixel {pixel:?} sample {i}: {r} after {rays} rays"
            );
            if material == GLASS {
                assert!(
                    lossless(r, rays),
                    "glass: {pixel:?} {i}: {r} after {rays} rays"
                );
            }
        }
        if material == GLASS {
            assert!(
                (mean - 0.7).abs() <= 4.0 * se + 1e-6,
                "glass: mean {mean} ± {se}"
            );
        } else {
            assert!(mean > 0.99 * 0.7, "{material}: mean {mean}");
        }
    }
}

/// The image (per-pixel sums over its samples) of `buffers`.
fn image(buffers: &SceneBuffers) -> Vec<Vec3> {
    let h = &buffers.header;
    let mut out = vec![Vec3::ZERO; (h.width * h.height) as usize];
    for ((px, py), _, r, _) in samples(buffers) {
        out[(py * h.width + px) as usize] += r;
    }
    out
}

#[test]
fn one_model_from_obj_from_gltf_and_as_triangles_renders_the_same_image() {
    let g = icosphere(1);
    let material = "{ name = \"Lambertian\"; color = { r = 0.7; g = 0.5; b = 0.3; }; }";
    let files = [
        ("ico.obj", to_obj(&g, None).into_bytes()),
        ("ico.glb", to_glb(&g, None)),
    ];
    let scene_with = |primitives: String| {
        format!(
            "camera : {{ resolution = {{ width = 24; height = 24; }}; samples = 4; maxDepth = 6; \
               look_from = {{ x = 0.3; y = 1.0; z = -3.5; }}; look_at = {{ x = 0; y = 0; z = 0; }}; \
               up = {{ x = 0; y = 1; z = 0; }}; fieldOfView = 40.0; }};\n\
             primitives : {{ planes = ( {{ axis = \"Y\"; position = -1.0; material = {material}; }} ); {primitives} }};\n\
             lights : {{ ambient = 0.2; point = ( {{ x = 2; y = 3; z = -2; intensity = 10.0; }} ); }};\n"
        )
    };
    let mesh = |file: &str| {
        scene_with(format!(
            "meshes = ( {{ file = \"{file}\"; shading = \"flat\"; material = {material}; }} );"
        ))
    };
    let obj = image(&flatten(&load(&mesh("ico.obj"), &files).scene).unwrap());
    let glb = image(&flatten(&load(&mesh("ico.glb"), &files).scene).unwrap());
    let listed = scene_with(format!("triangles = ( {} );", to_triangles(&g, material)));
    let triangles = image(&flatten(&load(&listed, &files).scene).unwrap());
    let differing = |a: &[Vec3], b: &[Vec3]| a.iter().zip(b).filter(|(x, y)| x != y).count();
    assert_eq!(differing(&obj, &glb), 0, "OBJ and GLB");
    assert_eq!(differing(&obj, &triangles), 0, "OBJ and the triangles list");
    assert!(obj.iter().any(|p| p.x > 0.0));
}

/// Mean and standard error of the red channel over every sample.
fn red_stats(buffers: &SceneBuffers) -> (f64, f64) {
    let values: Vec<f64> = samples(buffers).iter().map(|s| f64::from(s.2.x)).collect();
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// Irradiance on the axis of a parallel square emitter of half side s at height h, radiance Le
/// (Howell's catalogue, C-11, four corner form factors).
fn square_irradiance(le: f64, s: f64, h: f64) -> f64 {
    let a = s / h;
    let k = a / (1.0 + a * a).sqrt();
    4.0 * le * k * k.atan()
}

/// A floor of albedo 0.5 seen at its origin from the side through a narrow camera, under an
/// OBJ square of half side 1 at height 2, emitting radiance 2 downward (it faces +Y as
/// written, so `flipWinding` turns it down), placed by `instances`.
fn floor_under_a_mesh_light(instances: &str, spp: u32) -> SceneBuffers {
    let square = "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 4 3 2\n";
    let text = format!(
        "camera : {{ resolution = {{ width = 4; height = 4; }}; samples = {spp}; maxDepth = 64; \
           look_from = {{ x = 4.0; y = 1.0; z = 0.3; }}; look_at = {{ x = 0; y = 0; z = 0; }}; \
           up = {{ x = 0; y = 1; z = 0; }}; fieldOfView = 0.2; }};\n\
         primitives : {{ planes = ( {{ axis = \"Y\"; position = 0.0; {GREY} }} );\n\
           meshes = ( {{ file = \"square.obj\"; flipWinding = true; \
             material = {{ name = \"diffuseLight\"; color = {{ r = 2.0; g = 2.0; b = 2.0; }}; }}; \
             instances = ( {instances} ); }} ); }};\n\
         lights : {{ ambient = 0.0; }};\n"
    );
    flatten(&load(&text, &[("square.obj", square.as_bytes().to_vec())]).scene).unwrap()
}

#[test]
fn an_emissive_mesh_lights_a_floor_by_the_closed_form_through_its_light_table_entries() {
    let buffers = floor_under_a_mesh_light("{ translate = { y = 2.0; }; }", 256);
    // Its two triangles are the light table, each with half the power, facing down.
    assert_eq!(buffers.lights.len(), 2);
    for l in &buffers.lights {
        assert_eq!(l.kind, LIGHT_TRIANGLE);
        assert!((l.pmf - 0.5).abs() < 1e-6 && (l.radius_or_area - 2.0).abs() < 1e-6);
        let n = Vec3::from(l.e1).cross(Vec3::from(l.e2));
        assert!(n.y < 0.0, "a light entry faces {n}");
    }
    let expected = 0.5 / std::f64::consts::PI * square_irradiance(2.0, 1.0, 2.0);
    let (mean, se) = red_stats(&buffers);
    assert!(
        (mean - expected).abs() <= 4.0 * se + 2e-3 * expected,
        "{mean} ± {se}, expected {expected}"
    );
    // BSDF sampling alone finds the same light: the MIS weights sum to one.
    let mut alone = buffers.clone();
    alone.lights.clear();
    alone.header.light_count = 0;
    for p in &mut alone.primitives {
        p.light = raytracer::layout::NONE;
    }
    let (mean_alone, se_alone) = red_stats(&alone);
    assert!(
        (mean_alone - expected).abs() <= 4.0 * se_alone + 2e-3 * expected,
        "{mean_alone} ± {se_alone}"
    );
    assert!(
        se < se_alone,
        "light sampling must be the less noisy: {se} vs {se_alone}"
    );
}

/// The tilted square light of `support/tilted_light.rs` over a floor, its OBJ written at
/// `offset` from the file's origin.
fn floor_under_a_tilted_mesh_light(offset: f32) -> SceneBuffers {
    let (text, files) = tilted_light::scene(offset, GREY);
    flatten(&load(&text, &files).scene).unwrap()
}

#[test]
fn an_emissive_mesh_far_from_its_files_origin_lights_as_one_near_it() {
    // The same tilted square light, written about its file's origin and written 1e5 away from
    // it and moved back: its light entries' vertices then carry the rounding of that transform
    // (about 1e-2), far more than the error of a point sampled on them. The shadow ray toward
    // a sampled point must still not meet the light's own surface, as the intersection sees
    // it, before its end: the floor is as bright either way.
    let near = red_stats(&floor_under_a_tilted_mesh_light(0.0));
    let far = red_stats(&floor_under_a_tilted_mesh_light(1e5));
    let se = (near.1 * near.1 + far.1 * far.1).sqrt();
    assert!(near.0 > 0.05, "the floor is lit: {near:?}");
    assert!(
        (near.0 - far.0).abs() <= 4.0 * se,
        "written near its origin {near:?}, far from it {far:?}"
    );
}

#[test]
fn instances_of_an_emissive_mesh_are_chosen_in_proportion_to_their_power() {
    // The same square placed twice, once scaled by 2 (four times the area and the power).
    let buffers = floor_under_a_mesh_light(
        "{ translate = { y = 2.0; }; }, ( { scale = 2.0; }, { translate = { x = 10.0; y = 3.0; }; } )",
        1,
    );
    let pmf: Vec<f32> = buffers.lights.iter().map(|l| l.pmf).collect();
    assert_eq!(pmf.len(), 4);
    let (small, large): (Vec<&raytracer::layout::LightRecord>, Vec<_>) =
        buffers.lights.iter().partition(|l| l.radius_or_area < 3.0);
    assert_eq!((small.len(), large.len()), (2, 2));
    for (s, l) in small.iter().zip(&large) {
        assert!(
            (s.pmf - 0.1).abs() < 1e-6 && (l.pmf - 0.4).abs() < 1e-6,
            "{pmf:?}"
        );
    }
    // Each instance's first entry plus a triangle's index is that triangle's entry.
    for prim in buffers
        .primitives
        .iter()
        .filter(|p| p.kind & 0xff == SHAPE_MESH)
    {
        let first = prim.light as usize;
        let entries = &buffers.lights[first..first + 2];
        assert!(entries.iter().all(|l| l.primitive == entries[0].primitive));
    }
}

#[test]
fn two_level_traversal_finds_the_hits_of_the_same_triangles_in_one_level() {
    // A terrain (512 triangles) placed three times, rotated and moved, among spheres, against
    // the same triangles baked into the world and written as a `triangles` list: every ray of
    // a fan must hit the same point in both (up to rounding), or miss in both.
    let g = terrain(16);
    let placements = [
        "( { rotate = { x = 20.0; y = 10.0; }; }, { translate = { y = 0.5; }; } )",
        "( { scale = { x = 0.5; y = 2.0; z = 0.5; }; }, { translate = { x = 1.5; z = 1.0; }; } )",
        "( { rotate = { degree = 90.0; }; }, { scale = -1.0; }, { translate = { x = -1.5; y = -0.5; }; } )",
    ];
    let spheres = "spheres = ( { x = 0.2; y = 1.2; z = -0.3; r = 0.3; material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; }, \
                   { x = -1.0; y = 0.9; z = 0.8; r = 0.4; material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; } );";
    let files = [("t.obj", to_obj(&g, None).into_bytes())];
    let instanced = format!(
        "{CAMERA}primitives : {{ {spheres} meshes = ( {{ file = \"t.obj\"; {GREY} instances = ( {} ); }} ); }};\nlights : {{ ambient = 0.5; }};\n",
        placements.join(", ")
    );
    let two_level = flatten(&load(&instanced, &files).scene).unwrap();
    // The same world-space triangles, through the scene's own transform arithmetic.
    let s = load(&instanced, &files).scene;
    let mut baked = Geometry::default();
    for inst in &s.instances {
        let m = &s.meshes[inst.mesh.0 as usize];
        let base = baked.positions.len() as u32;
        baked.positions.extend(
            m.positions
                .iter()
                .map(|p| inst.world_from_object.transform_point3(*p).to_array()),
        );
        // A mirror reverses the winding; the front stays where the transformed normal points
        // (as `flatten` keeps it for a transformed triangle).
        let mirrored = inst.world_from_object.matrix3.determinant() < 0.0;
        baked.triangles.extend(m.triangles.iter().map(|t| {
            let [a, b, c] = t.map(|i| i + base);
            if mirrored {
                [a, c, b]
            } else {
                [a, b, c]
            }
        }));
    }
    let listed = format!(
        "{CAMERA}primitives : {{ {spheres} triangles = ( {} ); }};\nlights : {{ ambient = 0.5; }};\n",
        to_triangles(&baked, "{ name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }")
    );
    let one_level = flatten(&load(&listed, &files).scene).unwrap();
    assert_eq!(one_level.header.bounded_count as usize, 3 * 512 + 2);
    let (mut hits, mut disagreements) = (0, 0);
    for i in 0..4000 {
        let t = i as f32 * 0.7548;
        let origin = Vec3::new(
            3.0 * (1.3 * t).sin(),
            2.0 + (0.7 * t).cos(),
            3.0 * (0.9 * t).cos(),
        );
        let target = Vec3::new(
            1.5 * (2.1 * t).sin(),
            0.6 * (1.7 * t).cos(),
            1.5 * (2.9 * t).sin(),
        );
        let direction = target - origin;
        match (
            hit(&two_level, origin, direction),
            hit(&one_level, origin, direction),
        ) {
            (Some(a), Some(b)) => {
                hits += 1;
                if (a.p - b.p).length() > 1e-4 || a.normal.dot(b.normal) < 0.9999 {
                    disagreements += 1;
                }
            }
            (None, None) => {}
            _ => disagreements += 1,
        }
    }
    assert!(hits > 2000, "only {hits} hits");
    assert_eq!(disagreements, 0, "of {hits} hits");
}
