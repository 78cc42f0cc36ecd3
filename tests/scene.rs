//! Tests of the scene loader and of `raytracer check`: every key, alias, default and error of
//! the scene format, the canonical scenes in `scenes/`, and the CLI's exit codes and summary.
//!
//! Errors and warnings are data: `tests/scene/err/NNNN_name.cfg` must fail to load with exactly
//! the diagnostics rendered in `NNNN_name.txt` beside it, and `tests/scene/warn/` likewise for
//! files that load with warnings. `BLESS=1 cargo test --test scene` rewrites the `.txt` files
//! from the current output, to be reviewed before committing.

use glam::Vec3;
use raytracer::config::MemoryResolver;
use raytracer::layout::flatten;
use raytracer::scene::{
    self, Axis, LoadedScene, Material, MaterialId, SceneError, Shape, Texture, Transform,
};
use std::path::{Path, PathBuf};
use std::process::Command;

// ---------------------------------------------------------------------------------------------
// Helpers

/// The camera lines every small test scene starts with.
const CAMERA: &str = "camera : { look_from = { x = 0; y = 0; z = -5; }; \
                      look_at = { x = 0; y = 0; z = 0; }; up = { x = 0; y = 1; z = 0; }; };\n";

/// A Lambertian material of albedo 0.5, for entries whose material is not under test.
const GREY: &str = "{ name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }";

/// Loads scene text (no includes), panicking with the rendered errors if it does not load.
fn load(text: &str) -> LoadedScene {
    match scene::load_str("test.cfg", text, &MemoryResolver::new()) {
        Ok(loaded) => loaded,
        Err(err) => panic!("scene did not load:\n{err}"),
    }
}

/// Loads scene text that must fail, returning the error.
fn load_err(text: &str) -> SceneError {
    match scene::load_str("test.cfg", text, &MemoryResolver::new()) {
        Ok(_) => panic!("scene loaded but should not have:\n{text}"),
        Err(err) => err,
    }
}

/// The scene `CAMERA` + `primitives : { BODY };` + an ambient light.
fn with_primitives(body: &str) -> String {
    format!("{CAMERA}primitives : {{ {body} }};\nlights : {{ ambient = 0.5; }};\n")
}

/// The scene `CAMERA` + `lights : { BODY };`.
fn with_lights(body: &str) -> String {
    format!("{CAMERA}lights : {{ {body} }};\n")
}

/// The one object of a scene with one primitive.
fn only_object(text: &str) -> (scene::Object, Material) {
    let loaded = load(text);
    let s = loaded.scene;
    assert_eq!(s.objects.len(), 1, "expected one object");
    let object = s.objects[0].clone();
    let material = s.materials[object.material.0 as usize].clone();
    (object, material)
}

/// The material of a single sphere whose material group is `material`.
fn sphere_material(material: &str) -> Material {
    only_object(&with_primitives(&format!(
        "spheres = ( {{ x = 0; y = 0; z = 0; r = 1; material = {material}; }} );"
    )))
    .1
}

/// The messages of every error and warning, in order.
fn messages(err: &SceneError) -> Vec<String> {
    err.diagnostics.iter().map(|d| d.message.clone()).collect()
}

fn assert_close(a: Vec3, b: Vec3) {
    assert!((a - b).abs().max_element() < 1e-5, "{a} is not {b}");
}

// ---------------------------------------------------------------------------------------------
// Data-driven errors and warnings

/// The `.cfg` files of a test-data folder, sorted.
fn cases(folder: &str) -> Vec<PathBuf> {
    let dir = Path::new("tests/scene").join(folder);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "cfg"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no cases in {}", dir.display());
    files
}

/// Compares `actual` with the `.txt` beside `case` (or writes it under `BLESS=1`); returns a
/// description of the mismatch.
fn compare(case: &Path, actual: &str) -> Option<String> {
    let expected_path = case.with_extension("txt");
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&expected_path, actual).expect("write expected output");
        return None;
    }
    let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
    (expected != actual).then(|| {
        format!(
            "{}:\n--- expected\n{expected}\n--- actual\n{actual}",
            case.display()
        )
    })
}

#[test]
fn every_error_case_fails_with_its_rendered_diagnostics() {
    let mut failures = Vec::new();
    for case in cases("err") {
        match scene::load_file(&case) {
            Ok(_) => failures.push(format!("{}: loaded but should not have", case.display())),
            Err(err) => {
                assert!(
                    err.diagnostics
                        .first()
                        .is_some_and(|d| d.severity == raytracer::config::Severity::Error),
                    "{}: a failed load must start with an error",
                    case.display()
                );
                failures.extend(compare(&case, &err.to_string()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_warning_case_loads_with_its_rendered_warnings() {
    let mut failures = Vec::new();
    for case in cases("warn") {
        match scene::load_file(&case) {
            Err(err) => failures.push(format!("{}: did not load:\n{err}", case.display())),
            Ok(loaded) => {
                assert!(
                    !loaded.warnings.is_empty(),
                    "{}: no warning",
                    case.display()
                );
                failures.extend(compare(&case, &loaded.rendered_warnings()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

// ---------------------------------------------------------------------------------------------
// The canonical scenes

/// Every scene file in `scenes/`.
fn scene_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir("scenes")
        .expect("scenes/ exists")
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "cfg"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_scene_in_scenes_loads_and_is_lit() {
    let files = scene_files();
    assert!(
        files.len() >= 18,
        "expected the canonical scenes, found {files:?}"
    );
    for path in files {
        let loaded = scene::load_file(&path).unwrap_or_else(|e| panic!("{}:\n{e}", path.display()));
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        // `seed_forms.cfg` is the one scene written in the forms that warn; the others are the
        // clean inputs the renderers' tests use, small enough to render quickly.
        if name != "seed_forms.cfg" {
            assert!(
                loaded.warnings.is_empty(),
                "{name} has warnings:\n{}",
                loaded.rendered_warnings()
            );
        }
        if name != "example.cfg" {
            let c = &loaded.scene.camera;
            assert!(
                c.width * c.height <= 64 * 64,
                "{name} is too large to render in tests"
            );
            assert!(c.samples <= 8, "{name} takes too many samples for tests");
        }
    }
}

#[test]
fn every_scene_that_loads_also_lays_out() {
    // `check` calls a scene valid when it loads; `render` then lays it out. Whatever the
    // loader accepts, the layout must accept too.
    let mut files = scene_files();
    files.extend(cases("warn"));
    for path in files {
        let loaded = scene::load_file(&path).unwrap_or_else(|e| panic!("{}:\n{e}", path.display()));
        let b = flatten(&loaded.scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            b.bvh_depth <= raytracer::layout::bvh::MAX_BVH_DEPTH,
            "{}",
            path.display()
        );
    }
}

#[test]
fn every_primitive_kind_material_texture_transform_and_light_has_a_scene() {
    let mut shapes = std::collections::BTreeSet::new();
    let mut materials = std::collections::BTreeSet::new();
    let mut textures = std::collections::BTreeSet::new();
    let (mut flipped, mut transformed) = (false, false);
    let (mut points, mut spheres, mut directionals, mut ambient) = (false, false, false, false);
    for path in scene_files() {
        let s = scene::load_file(&path).expect("loads").scene;
        for o in &s.objects {
            shapes.insert(o.shape.list_name());
            flipped |= o.flip_face;
            transformed |= o.world_from_object() != glam::Affine3A::IDENTITY;
        }
        for m in &s.materials {
            let (kind, texture) = match m {
                Material::Lambertian { albedo } => ("Lambertian", Some(albedo)),
                Material::Metal { albedo, .. } => ("Metal", Some(albedo)),
                Material::Dielectric { .. } => ("Dielectric", None),
                Material::DiffuseLight { emit } => ("diffuseLight", Some(emit)),
                Material::MediumBoundary { .. } => ("medium", None),
            };
            materials.insert(kind);
            if let Some(t) = texture {
                textures.insert(match t {
                    Texture::Solid(_) => "solid",
                    Texture::Checker {
                        space: scene::CheckerSpace::World,
                        ..
                    } => "checker",
                    Texture::Checker { .. } => "uv checker",
                    Texture::Image { .. } => "image",
                    Texture::Noise { .. } => "noise",
                });
            }
        }
        points |= s
            .lights
            .points
            .iter()
            .any(|p| p.radius == 0.0 && p.intensity != Vec3::ZERO);
        spheres |= s
            .lights
            .points
            .iter()
            .any(|p| p.radius > 0.0 && p.intensity != Vec3::ZERO);
        directionals |= s
            .lights
            .directionals
            .iter()
            .any(|l| l.irradiance != Vec3::ZERO);
        ambient |= s.lights.ambient != Vec3::ZERO;
    }
    assert_eq!(shapes.len(), 11, "shape kinds covered: {shapes:?}");
    assert_eq!(materials.len(), 5, "materials covered: {materials:?}");
    assert_eq!(textures.len(), 5, "textures covered: {textures:?}");
    assert!(flipped && transformed && points && spheres && directionals && ambient);
}

#[test]
fn the_example_scene_has_the_values_the_format_writes() {
    let s = scene::load_file(Path::new("scenes/example.cfg"))
        .expect("loads")
        .scene;
    let c = &s.camera;
    assert_eq!((c.width, c.height, c.samples), (1280, 720, 100));
    assert_eq!(c.look_from, Vec3::new(278.0, 278.0, -800.0));
    assert_eq!(c.look_at, Vec3::new(278.0, 278.0, 0.0));
    assert_eq!(c.up, Vec3::Y);
    assert_eq!(
        (c.vfov_degrees, c.aperture, c.focus_distance),
        (40.0, 0.0, 10.0)
    );
    assert_eq!(c.aspect_ratio, 16.0 / 9.0);
    // Extensions the example does not write take their defaults.
    assert_eq!((c.max_depth, c.seed), (50, 0));
    // Two YZ, three XZ, one XY rectangle, a cube and a sphere, in file order.
    let kinds: Vec<String> = s
        .objects
        .iter()
        .map(|o| match &o.shape {
            Shape::Rect { normal, .. } => format!("rect{normal:?}"),
            Shape::Cuboid { .. } => "cube".into(),
            Shape::Sphere { .. } => "sphere".into(),
            other => panic!("unexpected {other:?}"),
        })
        .collect();
    assert_eq!(
        kinds,
        ["rectX", "rectX", "rectY", "rectY", "rectY", "rectZ", "cube", "sphere"]
    );
    // The ceiling light is the only flipped object, and the only emitter.
    let light = &s.objects[2];
    assert!(light.flip_face);
    assert_eq!(
        s.materials[light.material.0 as usize],
        Material::DiffuseLight {
            emit: Texture::Solid(Vec3::splat(15.0))
        }
    );
    assert_eq!(s.objects.iter().filter(|o| o.flip_face).count(), 1);
    // The two red walls written identically share one material.
    assert_eq!(s.objects[1].material, s.objects[3].material);
    assert_eq!(s.materials.len(), 6);
    // The sphere is the glass ball at (190, 90, 190), radius 90, written with integers.
    assert_eq!(
        s.objects[7].shape,
        Shape::Sphere {
            center: Vec3::new(190.0, 90.0, 190.0),
            radius: 90.0
        }
    );
    assert_eq!(
        s.materials[s.objects[7].material.0 as usize],
        Material::Dielectric { ref_idx: 1.5 }
    );
    // The cube is rotated 15 degrees about Y, then moved to (265, 0, 295): its corner at the
    // origin lands on the translation.
    let cube = &s.objects[6];
    assert_close(
        cube.world_from_object().transform_point3(Vec3::ZERO),
        Vec3::new(265.0, 0.0, 295.0),
    );
    let (s15, c15) = 15f32.to_radians().sin_cos();
    assert_close(
        cube.world_from_object().transform_point3(Vec3::X),
        Vec3::new(265.0 + c15, 0.0, 295.0 - s15),
    );
    // The point entries carry no energy: they are importance-sampling targets only.
    assert_eq!(s.lights.points.len(), 2);
    assert!(s
        .lights
        .points
        .iter()
        .all(|p| p.intensity == Vec3::ZERO && p.radius == 90.0));
    assert_eq!(s.lights.points[1].position, Vec3::new(213.0, 343.0, 227.0));
    assert_eq!(s.lights.ambient, Vec3::ZERO);
}

#[test]
fn no_prefix_of_the_example_scene_panics() {
    // Every truncation of a real scene is a different broken input: each must load or fail
    // with diagnostics that render, never panic.
    let text = std::fs::read_to_string("scenes/example.cfg").expect("example exists");
    let resolver = MemoryResolver::new();
    for end in (0..text.len()).filter(|&i| text.is_char_boundary(i)) {
        if let Err(err) = scene::load_str("prefix.cfg", &text[..end], &resolver) {
            assert!(!err.diagnostics.is_empty());
            assert!(!err.to_string().is_empty());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Camera

#[test]
fn camera_defaults_are_those_of_the_format() {
    let c = load(&format!("{CAMERA}lights : {{ ambient = 1.0; }};"))
        .scene
        .camera;
    assert_eq!((c.width, c.height), (1920, 1080));
    assert_eq!(c.samples, 10);
    assert_eq!(c.vfov_degrees, 72.0);
    // Without `aspectRatio` the viewport follows the resolution: 1920/1080 = 16/9.
    assert_eq!(c.aspect_ratio, 1920.0 / 1080.0);
    assert_eq!((c.aperture, c.focus_distance), (0.0, 10.0));
    assert_eq!((c.max_depth, c.seed), (50, 0));
}

#[test]
fn the_documented_maxima_load_and_one_more_is_an_error() {
    let camera = |samples: u32, depth: u32, side: u32| {
        format!(
            "camera : {{ resolution = {{ width = {side}; height = {side}; }}; samples = {samples}; \
             maxDepth = {depth}; look_from = {{ x = 0; y = 0; z = -5; }}; \
             look_at = {{ x = 0; y = 0; z = 0; }}; up = {{ x = 0; y = 1; z = 0; }}; }};\n\
             lights : {{ ambient = 1.0; }};"
        )
    };
    let (s, d, r) = (scene::MAX_SAMPLES, scene::MAX_DEPTH, scene::MAX_RESOLUTION);
    assert_eq!((s, d, r), (1 << 20, 1024, 16384));
    let c = load(&camera(s, d, r)).scene.camera;
    assert_eq!((c.samples, c.max_depth, c.width, c.height), (s, d, r, r));
    for (text, key) in [
        (camera(s + 1, d, r), "samples"),
        (camera(s, d + 1, r), "maxDepth"),
        (camera(s, d, r + 1), "width"),
    ] {
        let err = load_err(&text);
        assert!(
            messages(&err)[0].starts_with(&format!("`{key}` must be between 1 and ")),
            "{:?}",
            messages(&err)
        );
        // The note says why the bound is where it is.
        assert!(!err.diagnostics[0].notes.is_empty(), "{key}");
    }
}

#[test]
fn a_tiny_up_vector_is_a_direction_like_any_other() {
    // Its cross product with the view underflows f32; the frame is computed in f64.
    let text =
        "camera : { look_from = { x = 0; y = 0; z = -5; }; look_at = { x = 0; y = 0; z = 0; }; \
                up = { x = 0; y = 1e-30; z = 0; }; };\nlights : { ambient = 1.0; };";
    let loaded = load(text);
    let (u, v, w) = loaded.scene.camera.basis().unwrap();
    assert_eq!((u, v, w), (Vec3::NEG_X, Vec3::Y, Vec3::NEG_Z));
    let b = flatten(&loaded.scene).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(b.camera.v, [0.0, 1.0, 0.0]);
}

#[test]
fn camera_reads_every_key() {
    let c = load(
        "camera : {
           resolution = { width = 320; height = 200; };
           samples = 7; maxDepth = 12; seed = 99;
           look_from = { x = 1; y = 2.5; z = -3; };
           look_at = { x = 0.0; y = 1.0; z = 0.0; };
           up = { x = 0; y = 2; z = 0; };
           fieldOfView = 55.5; aperture = 0.25; diskToFocus = 4;
           aspectRatio = { width = 16; height = 10; };
         };
         lights : { ambient = 1.0; };",
    )
    .scene
    .camera;
    assert_eq!(
        (c.width, c.height, c.samples, c.max_depth, c.seed),
        (320, 200, 7, 12, 99)
    );
    assert_eq!(c.look_from, Vec3::new(1.0, 2.5, -3.0));
    assert_eq!(c.look_at, Vec3::Y);
    // `up` is kept as written: it need not be unit length.
    assert_eq!(c.up, Vec3::new(0.0, 2.0, 0.0));
    assert_eq!(
        (c.vfov_degrees, c.aperture, c.focus_distance),
        (55.5, 0.25, 4.0)
    );
    assert_eq!(c.aspect_ratio, 1.6);
}

#[test]
fn a_still_camera_has_one_frame_and_keyframes_become_tracks() {
    let c = load(&format!("{CAMERA}lights : {{ ambient = 1.0; }};"))
        .scene
        .camera;
    assert_eq!(c.path, scene::CameraPath::STILL);
    let c = load(&CAMERA.replace(
        "};\n",
        "keyframes = ( { frame = 2; look_from = { x = 1; y = 0; z = -5; }; fieldOfView = 30; },
                       { frame = 6; look_from = { x = 3; y = 0; z = -5; }; aperture = 0.5; } );
         };\nlights : { ambient = 1.0; };\n",
    ))
    .scene
    .camera;
    // Without `frames`, the animation ends at its last keyframe.
    assert_eq!(c.path.frames, 7);
    let scene::Motion::Keyframes(tracks) = &c.path.motion else {
        panic!("keyframes expected: {:?}", c.path)
    };
    assert_eq!(
        tracks.look_from.keys,
        [
            (2, Vec3::new(1.0, 0.0, -5.0)),
            (6, Vec3::new(3.0, 0.0, -5.0))
        ]
    );
    assert_eq!(
        (tracks.vfov_degrees.keys.as_slice(), tracks.up.keys.len()),
        (&[(2, 30.0)][..], 0)
    );
    assert_eq!(c.at_frame(4).look_from, Vec3::new(2.0, 0.0, -5.0));
    assert_eq!(
        c.at_frame(0).look_from,
        Vec3::new(1.0, 0.0, -5.0),
        "held before the first"
    );
    assert_eq!(
        (c.at_frame(4).aperture, c.at_frame(3).vfov_degrees),
        (0.5, 30.0)
    );
}

#[test]
fn an_orbit_turns_about_look_at_by_default_a_full_turn() {
    let c = load(&CAMERA.replace(
        "};\n",
        "frames = 8; orbit = { }; };\nlights : { ambient = 1.0; };\n",
    ))
    .scene
    .camera;
    assert_eq!(c.path.frames, 8);
    assert_eq!(
        c.path.motion,
        scene::Motion::Orbit {
            degrees: 360.0,
            center: Vec3::ZERO
        }
    );
    // A quarter turn counter-clockwise seen from above: the eye at -z moves to -x.
    assert_close(c.at_frame(2).look_from, Vec3::new(-5.0, 0.0, 0.0));
    let c = load(&CAMERA.replace(
        "};\n",
        "frames = 4; orbit = { degrees = -90; center = { x = 0; y = 0; z = -4; }; }; };\n\
         lights : { ambient = 1.0; };\n",
    ))
    .scene
    .camera;
    // A quarter turn the other way (clockwise) about a centre one unit before the eye.
    assert_close(c.at_frame(4).look_from, Vec3::new(1.0, 0.0, -4.0));
    assert_close(c.at_frame(4).look_at, Vec3::new(-4.0, 0.0, -4.0));
}

#[test]
fn aspect_ratio_may_be_a_single_number() {
    let c = load(&CAMERA.replace(
        "};\n",
        "aspectRatio = 2.0; resolution = { width = 64; height = 32; }; };\n",
    ))
    .scene
    .camera;
    assert_eq!(c.aspect_ratio, 2.0);
}

#[test]
fn seed_and_samples_accept_the_whole_u32_range() {
    let c = load(&CAMERA.replace(
        "};\n",
        "seed = 4294967295L; samples = 1; };\nlights : { ambient = 1.0; };\n",
    ))
    .scene
    .camera;
    assert_eq!((c.seed, c.samples), (u32::MAX, 1));
}

// ---------------------------------------------------------------------------------------------
// Primitives, aliases and shapes

#[test]
fn plural_and_singular_list_names_are_the_same_list() {
    let lists = [
        ("spheres", "sphere", "x = 1; y = 2; z = 3; r = 4;"),
        ("planes", "plane", "axis = \"X\"; position = 2;"),
        ("cylinders", "cylinder", "x = 1; y = 2; z = 3; r = 4;"),
        ("cones", "cone", "x = 1; y = 2; z = 3; r = 4; height = 5;"),
        ("cubes", "cube", "p0 = { x = 0; y = 0; z = 0; }; p1 = { x = 1; y = 2; z = 3; };"),
        ("limitedCylinders", "limitedCylinder", "x = 1; y = 2; z = 3; r = 4; height = 5;"),
        ("limitedCones", "limitedCone", "x = 1; y = 2; z = 3; r = 4; height = 5;"),
        ("XYrectangles", "XYrectangle", "x0 = 0; x1 = 1; y0 = 2; y1 = 3; k = 4;"),
        ("XZrectangles", "XZrectangle", "x0 = 0; x1 = 1; z0 = 2; z1 = 3; k = 4;"),
        ("YZrectangles", "YZrectangle", "y0 = 0; y1 = 1; z0 = 2; z1 = 3; k = 4;"),
        (
            "triangles",
            "triangle",
            "pa = { x = 0; y = 0; z = 0; }; pb = { x = 1; y = 0; z = 0; }; pc = { x = 0; y = 1; z = 0; };",
        ),
    ];
    for (plural, singular, keys) in lists {
        let entry = format!("( {{ {keys} material = {GREY}; }} );");
        let a = only_object(&with_primitives(&format!("{plural} = {entry}")));
        let b = only_object(&with_primitives(&format!("{singular} = {entry}")));
        assert_eq!(a, b, "{plural} and {singular} differ");
    }
}

#[test]
fn each_shape_reads_its_keys() {
    let shape = |list: &str, keys: &str| {
        only_object(&with_primitives(&format!(
            "{list} = ( {{ {keys} material = {GREY}; }} );"
        )))
        .0
        .shape
    };
    assert_eq!(
        shape("spheres", "x = 1; y = 2; z = 3; r = 4.5;"),
        Shape::Sphere {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 4.5
        }
    );
    assert_eq!(
        shape("planes", "axis = \"z\"; position = -20;"),
        Shape::Plane {
            axis: Axis::Z,
            position: -20.0
        }
    );
    assert_eq!(
        shape("cylinders", "x = 1; y = 2; z = 3; r = 4;"),
        Shape::Cylinder {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 4.0
        }
    );
    assert_eq!(
        shape(
            "limitedCylinders",
            "x = 1; y = 2; z = 3; r = 4; height = 100;"
        ),
        Shape::LimitedCylinder {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 4.0,
            height: 100.0
        }
    );
    assert_eq!(
        shape("cones", "x = 1; y = 2; z = 3; r = 4; height = 6;"),
        Shape::Cone {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 4.0,
            height: 6.0
        }
    );
    // Without `height` a cone's apex is `r` above its centre (a 45-degree half-angle).
    assert_eq!(
        shape("cones", "x = 190; y = 90; z = 190; r = 90;"),
        Shape::Cone {
            center: Vec3::new(190.0, 90.0, 190.0),
            radius: 90.0,
            height: 90.0
        }
    );
    assert_eq!(
        shape("limitedCones", "x = 1; y = 2; z = 3; r = 4; height = 5;"),
        Shape::LimitedCone {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 4.0,
            height: 5.0
        }
    );
    assert_eq!(
        shape(
            "cubes",
            "p0 = { x = 0; y = 0; z = 0; }; p1 = { x = 165.0; y = 330.0; z = 165.0; };"
        ),
        Shape::Cuboid {
            min: Vec3::ZERO,
            max: Vec3::new(165.0, 330.0, 165.0)
        }
    );
    // Each rectangle reads its own pair of axes; its normal is the third.
    assert_eq!(
        shape("XYrectangles", "x0 = 0; x1 = 1; y0 = 2; y1 = 3; k = 4;"),
        Shape::Rect {
            normal: Axis::Z,
            u0: 0.0,
            u1: 1.0,
            v0: 2.0,
            v1: 3.0,
            k: 4.0
        }
    );
    assert_eq!(
        shape(
            "XZrectangles",
            "x0 = 213.0; x1 = 343.0; z0 = 227.0; z1 = 332.0; k = 554.0;"
        ),
        Shape::Rect {
            normal: Axis::Y,
            u0: 213.0,
            u1: 343.0,
            v0: 227.0,
            v1: 332.0,
            k: 554.0
        }
    );
    assert_eq!(
        shape(
            "YZrectangles",
            "y0 = 0; y1 = 555; z0 = 0; z1 = 555; k = 555;"
        ),
        Shape::Rect {
            normal: Axis::X,
            u0: 0.0,
            u1: 555.0,
            v0: 0.0,
            v1: 555.0,
            k: 555.0
        }
    );
    assert_eq!(
        shape(
            "triangles",
            "pa = { x = 0.0; y = 0.0; z = 0.0; }; pb = { x = 165.0; y = 330.0; z = 165.0; }; \
             pc = { x = 165.0; y = 0.0; z = 165.0; };"
        ),
        Shape::Triangle {
            a: Vec3::ZERO,
            b: Vec3::new(165.0, 330.0, 165.0),
            c: Vec3::new(165.0, 0.0, 165.0)
        }
    );
}

#[test]
fn plane_axis_may_be_lowercase_or_bare() {
    let (o, _) = only_object(&with_primitives(&format!(
        "planes = ( {{ axis = y; position = 1.5; material = {GREY}; }} );"
    )));
    assert_eq!(
        o.shape,
        Shape::Plane {
            axis: Axis::Y,
            position: 1.5
        }
    );
}

#[test]
fn objects_come_in_file_order_across_lists() {
    let s = load(&with_primitives(&format!(
        "spheres = ( {{ x = 0; y = 0; z = 0; r = 1; material = {GREY}; }},
                     {{ x = 5; y = 0; z = 0; r = 2; material = {GREY}; }} );
         planes = ( {{ axis = \"Y\"; position = -1; material = {GREY}; }} );
         cube = {{ p0 = {{ x = 0; y = 0; z = 0; }}; p1 = {{ x = 1; y = 1; z = 1; }}; material = {GREY}; }};"
    )))
    .scene;
    let radii: Vec<String> = s
        .objects
        .iter()
        .map(|o| match o.shape {
            Shape::Sphere { radius, .. } => format!("sphere {radius}"),
            Shape::Plane { .. } => "plane".into(),
            // A single group, not in a list, is a list of one entry.
            Shape::Cuboid { .. } => "cube".into(),
            ref other => panic!("unexpected {other:?}"),
        })
        .collect();
    assert_eq!(radii, ["sphere 1", "sphere 2", "plane", "cube"]);
    // The four entries share the one grey material.
    assert_eq!(s.materials.len(), 1);
    assert!(s.objects.iter().all(|o| o.material == MaterialId(0)));
}

#[test]
fn an_empty_array_is_an_empty_list() {
    let s = load(&with_primitives("spheres = []; planes = ();")).scene;
    assert!(s.objects.is_empty());
}

#[test]
fn a_scene_needs_only_a_camera() {
    let loaded = load(&format!("{CAMERA}lights : {{ ambient = 0.2; }};"));
    assert!(loaded.scene.objects.is_empty());
    assert!(loaded.warnings.is_empty());
}

#[test]
fn a_degenerate_triangle_is_left_out_with_a_warning() {
    let loaded = load(&with_primitives(&format!(
        "triangles = ( {{ pa = {{ x = 0; y = 0; z = 0; }}; pb = {{ x = 1; y = 0; z = 0; }};
                          pc = {{ x = 2; y = 0; z = 0; }}; material = {GREY}; }} );"
    )));
    assert!(loaded.scene.objects.is_empty());
    assert_eq!(loaded.warnings.len(), 1);
    assert!(loaded.warnings[0]
        .message
        .starts_with("degenerate triangle"));
}

#[test]
fn a_tiny_but_proper_triangle_is_kept() {
    // Degeneracy is judged relative to the edge lengths, so scale alone never drops one.
    let (o, _) = only_object(&with_primitives(&format!(
        "triangles = ( {{ pa = {{ x = 0; y = 0; z = 0; }}; pb = {{ x = 0.0001; y = 0; z = 0; }};
                          pc = {{ x = 0; y = 0.0001; z = 0; }}; material = {GREY}; }} );"
    )));
    assert!(matches!(o.shape, Shape::Triangle { .. }));
}

// ---------------------------------------------------------------------------------------------
// Materials, colours and textures

#[test]
fn each_material_reads_its_keys() {
    assert_eq!(
        sphere_material("{ name = \"Lambertian\"; color = { r = 0.12; g = 0.45; b = 0.15; }; }"),
        Material::Lambertian {
            albedo: Texture::Solid(Vec3::new(0.12, 0.45, 0.15))
        }
    );
    assert_eq!(
        sphere_material(
            "{ name = \"Metal\"; color = { r = 0.8; g = 0.85; b = 0.88; }; fuzz = 0.25; }"
        ),
        Material::Metal {
            albedo: Texture::Solid(Vec3::new(0.8, 0.85, 0.88)),
            fuzz: 0.25
        }
    );
    // `fuzz` defaults to 0, a perfect mirror.
    assert_eq!(
        sphere_material("{ name = \"Metal\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }"),
        Material::Metal {
            albedo: Texture::Solid(Vec3::splat(0.5)),
            fuzz: 0.0
        }
    );
    assert_eq!(
        sphere_material("{ name = \"Dielectric\"; refIdx = 1.5; }"),
        Material::Dielectric { ref_idx: 1.5 }
    );
    // An emitter's colour may exceed 1.
    assert_eq!(
        sphere_material("{ name = \"diffuseLight\"; color = { r = 15.0; g = 15.0; b = 15.0; }; }"),
        Material::DiffuseLight {
            emit: Texture::Solid(Vec3::splat(15.0))
        }
    );
}

#[test]
fn material_names_ignore_case_and_may_be_bare() {
    let expected = Material::Dielectric { ref_idx: 1.5 };
    for name in [
        "\"Dielectric\"",
        "\"dielectric\"",
        "\"DIELECTRIC\"",
        "Dielectric",
        "dIeLeCtRiC",
    ] {
        assert_eq!(
            sphere_material(&format!("{{ name = {name}; refIdx = 1.5; }}")),
            expected
        );
    }
    for name in ["diffuselight", "DiffuseLight", "\"DIFFUSELIGHT\""] {
        assert!(matches!(
            sphere_material(&format!(
                "{{ name = {name}; color = {{ r = 1.0; g = 1.0; b = 1.0; }}; }}"
            )),
            Material::DiffuseLight { .. }
        ));
    }
}

#[test]
fn a_bare_name_warns_and_a_quoted_one_does_not() {
    let text = |name: &str| {
        with_primitives(&format!("spheres = ( {{ x = 0; y = 0; z = 0; r = 1; material = {{ name = {name}; refIdx = 1.5; }}; }} );"))
    };
    assert!(load(&text("\"Dielectric\"")).warnings.is_empty());
    let warnings = load(&text("Dielectric")).warnings;
    assert_eq!(warnings.len(), 1);
    assert_eq!(
        warnings[0].message,
        "unquoted string `Dielectric` for `name`"
    );
}

#[test]
fn colour_may_be_color_albedo_or_a_solid_texture() {
    let expected = Material::Lambertian {
        albedo: Texture::Solid(Vec3::new(0.65, 0.05, 0.05)),
    };
    for colour in [
        "color = { r = 0.65; g = 0.05; b = 0.05; };",
        "albedo = { r = 0.65; g = 0.05; b = 0.05; };",
        "texture = { name = \"solidColor\"; color = { r = 0.65; g = 0.05; b = 0.05; }; };",
        "texture = { name = \"solidcolor\"; color = { r = 0.65; g = 0.05; b = 0.05; }; };",
    ] {
        assert_eq!(
            sphere_material(&format!("{{ name = \"Lambertian\"; {colour} }}")),
            expected,
            "{colour}"
        );
    }
}

#[test]
fn integer_colours_are_on_the_0_255_scale_and_others_linear() {
    let albedo =
        |c: &str| match sphere_material(&format!("{{ name = \"Lambertian\"; color = {c}; }}")) {
            Material::Lambertian {
                albedo: Texture::Solid(c),
            } => c,
            other => panic!("{other:?}"),
        };
    // All integers: divided by 255.
    assert_close(
        albedo("{ r = 64; g = 64; b = 255; }"),
        Vec3::new(64.0, 64.0, 255.0) / 255.0,
    );
    assert_close(albedo("{ r = 0; g = 0; b = 0; }"), Vec3::ZERO);
    // One float makes the whole colour linear, integers included.
    assert_close(
        albedo("{ r = 1; g = 0.5; b = 0; }"),
        Vec3::new(1.0, 0.5, 0.0),
    );
    assert_close(
        albedo("{ r = 0.0; g = 1.0; b = 0.25; }"),
        Vec3::new(0.0, 1.0, 0.25),
    );
}

#[test]
fn checker_texture_reads_even_odd_and_scale() {
    let m = sphere_material(
        "{ name = \"Metal\"; texture = { name = \"checker\"; scale = 0.5;
             even = { r = 255; g = 255; b = 255; }; odd = { r = 0.1; g = 0.2; b = 0.3; }; }; }",
    );
    assert_eq!(
        m,
        Material::Metal {
            albedo: Texture::Checker {
                even: Vec3::ONE,
                odd: Vec3::new(0.1, 0.2, 0.3),
                scale: 0.5,
                space: raytracer::scene::CheckerSpace::World,
            },
            fuzz: 0.0
        }
    );
    // `scale` defaults to 1.
    let m = sphere_material(
        "{ name = \"Lambertian\"; texture = { name = \"Checker\";
             even = { r = 0.9; g = 0.9; b = 0.9; }; odd = { r = 0.1; g = 0.1; b = 0.1; }; }; }",
    );
    assert!(
        matches!(m, Material::Lambertian { albedo: Texture::Checker { scale, .. } } if scale == 1.0)
    );
}

#[test]
fn shape_colour_is_the_fallback_of_a_material_without_one() {
    // A material with no colour of its own takes the shape-level `color`.
    let m = sphere_material(
        "{ name = \"Metal\"; fuzz = 0.5; }; color = { r = 0.5; g = 0.25; b = 1.0; }",
    );
    assert_eq!(
        m,
        Material::Metal {
            albedo: Texture::Solid(Vec3::new(0.5, 0.25, 1.0)),
            fuzz: 0.5
        }
    );
    // Without any `material`, the shape-level colour makes a Lambertian.
    let (_, m) = only_object(&with_primitives(
        "planes = ( { axis = \"Z\"; position = -20; color = { r = 64; g = 64; b = 255; }; } );",
    ));
    assert_eq!(
        m,
        Material::Lambertian {
            albedo: Texture::Solid(Vec3::new(64.0, 64.0, 255.0) / 255.0)
        }
    );
    // With a colour in the material, the material's wins (and the shape's is warned about).
    let loaded = load(&with_primitives(
        "planes = ( { axis = \"Z\"; position = -20; color = { r = 64; g = 64; b = 255; };
                      material = { name = \"Lambertian\"; albedo = { r = 0.5; g = 0.5; b = 0.5; }; }; } );",
    ));
    assert_eq!(
        loaded.scene.materials[0],
        Material::Lambertian {
            albedo: Texture::Solid(Vec3::splat(0.5))
        }
    );
    assert_eq!(loaded.warnings.len(), 1);
    assert_eq!(
        loaded.warnings[0].message,
        "this shape-level `color` is ignored"
    );
}

#[test]
fn identical_materials_are_shared_and_different_ones_are_not() {
    let s = load(&with_primitives(&format!(
        "spheres = ( {{ x = 0; y = 0; z = 0; r = 1; material = {GREY}; }},
                     {{ x = 2; y = 0; z = 0; r = 1; color = {{ r = 0.5; g = 0.5; b = 0.5; }}; }},
                     {{ x = 4; y = 0; z = 0; r = 1; material = {{ name = \"Metal\"; color = {{ r = 0.5; g = 0.5; b = 0.5; }}; }}; }} );"
    )))
    .scene;
    // The second sphere's shape-level colour makes the same Lambertian as the first.
    assert_eq!(s.materials.len(), 2);
    assert_eq!(s.objects[0].material, s.objects[1].material);
    assert_ne!(s.objects[0].material, s.objects[2].material);
}

// ---------------------------------------------------------------------------------------------
// Transforms

/// The object of a unit sphere at the origin with the given `transform` value.
fn transformed(transform: &str) -> scene::Object {
    only_object(&with_primitives(&format!(
        "spheres = ( {{ x = 0; y = 0; z = 0; r = 1; material = {GREY}; transform = {transform}; }} );"
    )))
    .0
}

#[test]
fn transforms_apply_in_the_order_written() {
    // Rotating (1, 0, 0) by 90 degrees about Y gives (0, 0, -1) (right-handed); moving by
    // (10, 0, 0) first instead carries the point to (11, 0, 0) and the rotation then swings
    // it to (0, 0, -11).
    let rotate_then_move =
        transformed("{ rotate = { degree = 90.0; }; translate = { x = 10; y = 0; z = 0; }; }");
    assert_close(
        rotate_then_move
            .world_from_object()
            .transform_point3(Vec3::X),
        Vec3::new(10.0, 0.0, -1.0),
    );
    let move_then_rotate =
        transformed("{ translate = { x = 10; y = 0; z = 0; }; rotate = { degree = 90.0; }; }");
    assert_close(
        move_then_rotate
            .world_from_object()
            .transform_point3(Vec3::X),
        Vec3::new(0.0, 0.0, -11.0),
    );
    assert!(!rotate_then_move.flip_face);
}

#[test]
fn the_world_from_object_matrix_is_transform_compose() {
    let o = transformed(
        "{ scale = { x = 2.0; }; rotate = { x = 10.0; y = 20.0; z = 30.0; }; translate = { y = 5; }; FlipFace = {}; }",
    );
    let (m, flip) = Transform::compose(&[
        Transform::Scale(Vec3::new(2.0, 1.0, 1.0)),
        Transform::Rotate(Vec3::new(10.0, 20.0, 30.0)),
        Transform::Translate(Vec3::new(0.0, 5.0, 0.0)),
        Transform::FlipFace,
    ]);
    assert_eq!(o.world_from_object(), m);
    assert!(o.flip_face && flip);
}

#[test]
fn missing_components_are_the_identity_of_each_operation() {
    // translate and rotate default to 0 per component, scale to 1: these three do nothing.
    let o = transformed("{ translate = {}; rotate = {}; scale = {}; }");
    assert_eq!(o.world_from_object(), glam::Affine3A::IDENTITY);
    // A single number scales uniformly.
    let o = transformed("{ scale = 3; }");
    assert_close(
        o.world_from_object().transform_point3(Vec3::ONE),
        Vec3::splat(3.0),
    );
}

#[test]
fn a_list_of_transform_groups_repeats_operations() {
    // Two 45-degree turns about Y make a quarter turn; a group cannot hold `rotate` twice.
    let o = transformed("( { rotate = { degree = 45.0; }; }, { rotate = { degree = 45.0; }; } )");
    assert_close(
        o.world_from_object().transform_point3(Vec3::X),
        Vec3::new(0.0, 0.0, -1.0),
    );
    // FlipFace twice flips back.
    let o = transformed("( { FlipFace = {}; }, { FlipFace = {}; } )");
    assert!(!o.flip_face);
}

#[test]
fn a_negative_scale_mirrors() {
    let o = transformed("{ scale = { x = -1.0; }; }");
    assert_close(o.world_from_object().transform_point3(Vec3::X), -Vec3::X);
}

#[test]
fn a_tiny_uniform_scale_loads_and_lays_out() {
    // Composed to 1e-13 per axis, a determinant of 1e-39 that f32 cannot invert directly; the
    // map itself is a plain scale, which the renderers invert exactly.
    let o = transformed("( { scale = 1e-5; }, { scale = 1e-8; } )");
    assert_close(
        o.world_from_object().transform_point3(Vec3::X) * 1e13,
        Vec3::X,
    );
    let loaded = load(&with_primitives(&format!(
        "spheres = ( {{ x = 0; y = 0; z = 0; r = 1; material = {GREY}; \
         transform = ( {{ scale = 1e-5; }}, {{ scale = 1e-8; }} ); }} );"
    )));
    let b = flatten(&loaded.scene).unwrap_or_else(|e| panic!("{e}"));
    let t = b.transforms[b.primitives[0].transform as usize];
    assert!((t.object_from_world[0][0] - 1e13).abs() < 1e7, "{t:?}");
}

// ---------------------------------------------------------------------------------------------
// Lights

#[test]
fn lights_default_to_none_and_a_full_diffuse_factor() {
    let lights = load(&format!("{CAMERA}lights : {{ ambient = 0.3; }};"))
        .scene
        .lights;
    assert_eq!(lights.ambient, Vec3::splat(0.3));
    assert_eq!(lights.diffuse, 1.0);
    assert!(lights.points.is_empty() && lights.directionals.is_empty());
}

#[test]
fn ambient_is_a_number_or_a_colour() {
    let ambient = |v: &str| {
        load(&with_lights(&format!("ambient = {v};")))
            .scene
            .lights
            .ambient
    };
    // A number is a grey radiance used as given, even when written as an integer.
    assert_eq!(ambient("1"), Vec3::ONE);
    assert_eq!(ambient("0.4"), Vec3::splat(0.4));
    // A colour follows the colour rule.
    assert_close(
        ambient("{ r = 51; g = 102; b = 255; }"),
        Vec3::new(0.2, 0.4, 1.0),
    );
    assert_eq!(
        ambient("{ r = 0.1; g = 0.2; b = 0.3; }"),
        Vec3::new(0.1, 0.2, 0.3)
    );
}

#[test]
fn point_lights_read_position_radius_and_energy() {
    let lights = load(&with_lights(
        "diffuse = 0.6;
         point = (
           { x = 400; y = 100; z = 500; r = 100; material = { name = \"none\"; }; },
           { x = 1; y = 2; z = 3; intensity = 10.0; },
           { x = 1; y = 2; z = 3; intensity = 10; color = { r = 255; g = 0; b = 51; }; },
           { x = 1; y = 2; z = 3; intensity = { r = 1.0; g = 2.0; b = 3.0; }; material = { name = none; }; }
         );",
    ))
    .scene
    .lights;
    assert_eq!(lights.diffuse, 0.6);
    let p = &lights.points;
    assert_eq!(p.len(), 4);
    // The format example's form: a sampling target of radius 100 with no energy.
    assert_eq!(
        (p[0].position, p[0].radius, p[0].intensity),
        (Vec3::new(400.0, 100.0, 500.0), 100.0, Vec3::ZERO)
    );
    // `r` defaults to 0, a true point.
    assert_eq!((p[1].radius, p[1].intensity), (0.0, Vec3::splat(10.0)));
    // The colour tints the intensity, under the colour rule (255 → 1, 51 → 0.2).
    assert_close(p[2].intensity, Vec3::new(10.0, 0.0, 2.0));
    // An RGB intensity is an amount of light, read as given.
    assert_eq!(p[3].intensity, Vec3::new(1.0, 2.0, 3.0));
}

#[test]
fn a_directional_light_comes_from_its_xyz() {
    let l = load(&with_lights("directionals = ( { x = 0; y = 2; z = 0; intensity = 3.0; color = { r = 1.0; g = 0.5; b = 0.0; }; } );"))
        .scene
        .lights;
    let d = &l.directionals[0];
    // x, y, z point toward the light; it travels the other way, normalised.
    assert_eq!(d.direction, -Vec3::Y);
    assert_eq!(d.irradiance, Vec3::new(3.0, 1.5, 0.0));
    let l = load(&with_lights(
        "directional = ( { x = 3; y = 0; z = -4; intensity = 1.0; } );",
    ))
    .scene
    .lights;
    assert_close(l.directionals[0].direction, Vec3::new(-0.6, 0.0, 0.8));
}

#[test]
fn singular_and_plural_light_lists_are_the_same() {
    let a = load(&with_lights(
        "point = ( { x = 1; y = 2; z = 3; intensity = 1.0; } );",
    ))
    .scene;
    let b = load(&with_lights(
        "points = ( { x = 1; y = 2; z = 3; intensity = 1.0; } );",
    ))
    .scene;
    assert_eq!(a, b);
}

// ---------------------------------------------------------------------------------------------
// Errors: collection, locations and suggestions (beyond the data-driven cases)

#[test]
fn errors_are_collected_not_just_the_first() {
    let err = load_err(&with_primitives(
        "spheres = ( { x = 0; y = 0; z = 0; r = -1; material = { name = \"Metal\"; color = { r = 0.5; g = 0.5; b = 0.5; }; fuzz = 2.0; }; },
                     { x = 0; y = 0; r = 1; material = { name = \"Dielectric\"; refIdx = -1; }; } );",
    ));
    assert_eq!(
        messages(&err),
        [
            "`r` must be greater than 0, found -1",
            "`fuzz` must be between 0 and 1, found 2",
            "`sphere` is missing `z`",
            "`refIdx` must be greater than 0, found -1",
        ]
    );
}

#[test]
fn each_error_points_at_the_offending_value() {
    let text = format!("{CAMERA}primitives : {{\n  spheres = ( {{ x = 0; y = 0; z = 0; r = -2.5; material = {GREY}; }} );\n}};\n");
    let err = load_err(&text);
    let d = &err.diagnostics[0];
    let location = err.sources.location(d.span.expect("a span"));
    // Line 3 of the text, column 42: where `-2.5` starts.
    assert_eq!(
        (location.file.as_str(), location.line, location.column),
        ("test.cfg", 3, 42)
    );
    assert_eq!(&text.lines().nth(2).unwrap()[41..45], "-2.5");
}

#[test]
fn warnings_follow_errors_in_a_failed_load() {
    let err = load_err(&with_primitives(&format!(
        "spheres = ( {{ x = 0; y = 0; z = 0; r = 1; material = {{ name = Dielectric; refIdx = 1.5; }}; }},
                     {{ x = 0; y = 0; z = 0; r = 0; material = {GREY}; }} );"
    )));
    let severities: Vec<_> = err.diagnostics.iter().map(|d| d.severity).collect();
    use raytracer::config::Severity::{Error, Warning};
    assert_eq!(severities, [Error, Warning]);
}

#[test]
fn includes_are_resolved_through_the_resolver() {
    let resolver = MemoryResolver::new().with_file("camera.cfg", CAMERA);
    let loaded = scene::load_str(
        "main.cfg",
        "@include \"camera.cfg\"\nlights : { ambient = 1.0; };\n",
        &resolver,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.scene.camera.look_from, Vec3::new(0.0, 0.0, -5.0));
}

// ---------------------------------------------------------------------------------------------
// `raytracer check`

/// Runs `raytracer check ARGS...`: (exit code, stdout, stderr).
fn check(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .arg("check")
        .args(args)
        .output()
        .expect("run raytracer");
    (
        out.status.code().expect("exit code"),
        String::from_utf8(out.stdout).expect("utf-8 stdout"),
        String::from_utf8(out.stderr).expect("utf-8 stderr"),
    )
}

#[test]
fn check_prints_the_summary_of_a_valid_scene() {
    let (code, stdout, stderr) = check(&["scenes/example.cfg"]);
    assert_eq!(code, 0, "stderr: {stderr}");
    assert_eq!(stderr, "");
    assert_eq!(
        stdout,
        "scene: scenes/example.cfg
camera: 1280x720, 100 samples per pixel, max depth 50, field of view 40°, aspect ratio 1.7777778, aperture 0, focus distance 10, seed 0
  look_from (278, 278, -800), look_at (278, 278, 0), up (0, 1, 0)
primitives: 8
  spheres: 1
  cubes: 1
  XYrectangles: 1
  XZrectangles: 3
  YZrectangles: 2
materials: 6
  Lambertian: 3
  Metal: 1
  Dielectric: 1
  diffuseLight: 1
lights: ambient (0, 0, 0), diffuse 1
  point: 2 (0 emitting)
  directional: 0 (0 emitting)
layout: primitives 8 (8 in the BVH), light table 1, BVH nodes 1, BVH depth 1 (traversal stack 8)
"
    );
}

#[test]
fn check_prints_warnings_to_stderr_and_still_succeeds() {
    let (code, stdout, stderr) = check(&["tests/scene/warn/0001_bare_material_name.cfg"]);
    assert_eq!(code, 0);
    assert!(stdout.starts_with("scene: tests/scene/warn/0001_bare_material_name.cfg\n"));
    assert!(
        stderr.starts_with("warning: unquoted string `Lambertian` for `name`"),
        "{stderr}"
    );
    assert!(
        stderr.contains("tests/scene/warn/0001_bare_material_name.cfg:3:65"),
        "{stderr}"
    );
}

#[test]
fn check_fails_with_the_errors_of_an_invalid_scene() {
    let (code, stdout, stderr) = check(&["tests/scene/err/0040_many_errors_in_file_order.cfg"]);
    assert_eq!(code, 1);
    assert_eq!(stdout, "");
    let expected =
        std::fs::read_to_string("tests/scene/err/0040_many_errors_in_file_order.txt").unwrap();
    assert!(stderr.starts_with(&expected), "{stderr}");
    let errors = stderr.matches("\nerror: ").count() + usize::from(stderr.starts_with("error: "));
    assert!(
        stderr.ends_with(&format!(
            "tests/scene/err/0040_many_errors_in_file_order.cfg: invalid scene ({errors} errors)\n"
        )),
        "{stderr}"
    );
}

#[test]
fn check_fails_on_a_missing_file_and_on_missing_arguments() {
    let (code, _, stderr) = check(&["no/such/scene.cfg"]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("cannot read `no/such/scene.cfg`"),
        "{stderr}"
    );
    // clap reports a usage error with its own exit code, 2.
    let (code, _, stderr) = check(&[]);
    assert_eq!(code, 2);
    assert!(stderr.contains("<SCENE>"), "{stderr}");
}

#[test]
fn check_accepts_every_scene_in_scenes() {
    for path in scene_files() {
        let name = path.to_string_lossy().into_owned();
        let (code, stdout, stderr) = check(&[&name]);
        assert_eq!(code, 0, "{name}:\n{stderr}");
        assert!(
            stdout.starts_with(&format!("scene: {name}\ncamera: ")),
            "{stdout}"
        );
    }
}
