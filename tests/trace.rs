//! The path tracer's proofs: its WGSL twin validates with naga, and the CPU reference meets
//! closed forms (furnaces, direct lighting, known hits, BVH against brute force, MIS against
//! BSDF sampling alone). Scenes are built by hand as `scene::Scene` values.

use std::path::Path;

/// The path tracer's WGSL files, with the records and bindings they read: everything a shader
/// calling `start_path` and `path_segment` needs besides its entry point.
const TRACER_SHADERS: &[&str] = &[
    "types",
    "bindings",
    "records",
    "rng",
    "trig",
    "camera",
    "shapes",
    "uv",
    "bvh",
    "mesh",
    "noise",
    "filter",
    "textures",
    "materials",
    "lights",
    "environment",
    "medium",
    "features",
    "integrator",
];

fn parse_and_validate(source: &str) -> Result<naga::valid::ModuleInfo, String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))
}

#[test]
fn tracer_wgsl_files_parse_and_validate_with_naga() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let source: String = TRACER_SHADERS
        .iter()
        .map(|name| {
            let path = dir.join(format!("{name}.wgsl"));
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        })
        .collect::<Vec<_>>()
        .join("\n");
    let module = naga::front::wgsl::parse_str(&source).map_err(|e| e.emit_to_string(&source));
    let module = module.unwrap_or_else(|e| panic!("{e}"));
    // The entry point's contract: start_path(px: u32, py: u32, sample: u32) -> PathState and
    // path_segment(state: ptr<function, PathState>) -> bool.
    let function = |name: &str| {
        module
            .functions
            .iter()
            .map(|(_, f)| f)
            .find(|f| f.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("shaders define {name}"))
    };
    let start = function("start_path");
    assert_eq!(start.arguments.len(), 3);
    for a in &start.arguments {
        assert!(matches!(
            module.types[a.ty].inner,
            naga::TypeInner::Scalar(naga::Scalar::U32)
        ));
    }
    let state = start.result.as_ref().expect("start_path returns").ty;
    assert_eq!(module.types[state].name.as_deref(), Some("PathState"));
    // The entry point reads the ended path's radiance as state.path.radiance: vec3<f32>.
    let member = |ty: naga::Handle<naga::Type>, name: &str| match &module.types[ty].inner {
        naga::TypeInner::Struct { members, .. } => {
            members
                .iter()
                .find(|m| m.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("no member {name}"))
                .ty
        }
        other => panic!("not a struct: {other:?}"),
    };
    let radiance = member(member(state, "path"), "radiance");
    assert!(matches!(
        module.types[radiance].inner,
        naga::TypeInner::Vector {
            size: naga::VectorSize::Tri,
            scalar: naga::Scalar::F32
        }
    ));
    let segment = function("path_segment");
    assert_eq!(segment.arguments.len(), 1);
    assert!(matches!(
        module.types[segment.arguments[0].ty].inner,
        naga::TypeInner::Pointer { base, space: naga::AddressSpace::Function } if base == state
    ));
    let result = segment.result.as_ref().expect("path_segment returns").ty;
    assert!(matches!(
        module.types[result].inner,
        naga::TypeInner::Scalar(naga::Scalar::BOOL)
    ));
    if let Err(e) = parse_and_validate(&source) {
        panic!("{e}");
    }
}

#[path = "support/closed.rs"]
mod closed;
#[path = "support/flip_glass.rs"]
mod flip_glass;
#[path = "support/furnace.rs"]
mod furnace;
#[path = "support/lit_floor.rs"]
mod lit_floor;

use glam::{Affine3A, Vec3};
use raytracer::cpu::integrator::{ROULETTE_DEPTH, ROULETTE_MAX_SURVIVAL};
use raytracer::cpu::intersect::{closest_hit, intersect_primitive, Hit};
use raytracer::cpu::ray::{Ray, T_FAR};
use raytracer::cpu::trace_sample;
use raytracer::layout::{flatten, SceneBuffers, NONE};
use raytracer::scene::{
    Axis, Camera, DirectionalLight, Lights, Material, MaterialId, Object, PointLight, Scene, Shape,
    Texture, Transform,
};
use std::f32::consts::PI;

fn camera(look_from: Vec3, look_at: Vec3, up: Vec3, vfov: f32, size: u32, spp: u32) -> Camera {
    Camera {
        width: size,
        height: size,
        samples: spp,
        look_from,
        look_at,
        up,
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

fn object(shape: Shape, material: u32) -> Object {
    Object::new(shape, MaterialId(material), &[])
}

fn placed(shape: Shape, material: u32, ops: &[Transform]) -> Object {
    Object::new(shape, MaterialId(material), ops)
}

fn grey(x: f32) -> Texture {
    Texture::Solid(Vec3::splat(x))
}

fn lambertian(a: f32) -> Material {
    Material::Lambertian { albedo: grey(a) }
}

fn scene(camera: Camera, objects: Vec<Object>, materials: Vec<Material>, lights: Lights) -> Scene {
    Scene {
        camera,
        objects,
        materials,
        lights,
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}

fn no_lights(ambient: f32) -> Lights {
    Lights {
        ambient: Vec3::splat(ambient),
        ..Lights::default()
    }
}

/// Mean and standard error of the mean of the red channel over every sample of every pixel.
fn red_stats(buffers: &SceneBuffers) -> (f64, f64) {
    let h = &buffers.header;
    let mut values = Vec::new();
    for py in 0..h.height {
        for px in 0..h.width {
            for s in 0..h.samples {
                let r = trace_sample(buffers, px, py, s).radiance;
                assert!(
                    r.is_finite() && r.min_element() >= 0.0,
                    "invalid radiance {r}"
                );
                values.push(r.x as f64);
            }
        }
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// Asserts `mean` agrees with `expected` within `k` standard errors plus a relative `slack`
/// for what the closed form idealises (a pixel's footprint, a cut path length).
fn assert_close(what: &str, (mean, se): (f64, f64), expected: f64, k: f64, slack: f64) {
    let bound = k * se + slack * expected.abs();
    assert!(
        (mean - expected).abs() <= bound,
        "{what}: mean {mean} ± {se} (standard error), expected {expected}, allowed {bound}"
    );
}

#[test]
fn closed_lambertian_sphere_around_a_point_light_has_the_radiosity_closed_form() {
    // Inside a sphere every surface element sees the whole sphere (form factor 1), so the
    // radiosity B of a wall of albedo a lit by a point light of intensity I at the centre
    // (irradiance E = I / R²) solves B = a·(E + B): B = a·E / (1 - a), and the wall's
    // radiance, which the camera at the centre sees everywhere, is L = a·I / (π R² (1 - a)).
    // Every bounce adds its direct light by NEE; Russian roulette keeps it unbiased and
    // depth 64 cuts only a^64 of the energy.
    for (a, r) in [(0.5f32, 1.0f32), (0.8, 2.0)] {
        let cam = camera(Vec3::ZERO, Vec3::Z, Vec3::Y, 90.0, 8, 32);
        let lights = Lights {
            points: vec![PointLight {
                position: Vec3::new(0.0, 0.0, 0.0),
                radius: 0.0,
                intensity: Vec3::ONE,
            }],
            ..Lights::default()
        };
        let shape = Shape::Sphere {
            center: Vec3::ZERO,
            radius: r,
        };
        let s = scene(cam, vec![object(shape, 0)], vec![lambertian(a)], lights);
        let buffers = flatten(&s).unwrap();
        let expected = (a / (PI * r * r * (1.0 - a))) as f64;
        assert_close("closed sphere", red_stats(&buffers), expected, 4.0, 1e-4);
    }
}

/// What a furnace render showed: its samples, how many saw the background directly or after
/// one bounce, and the first sample that broke the furnace's rule, if any.
struct Furnace {
    samples: u64,
    mean: f64,
    se: f64,
    broken: Option<String>,
}

/// Traces every sample of a furnace scene (background `furnace::AMBIENT`, lossless materials)
/// and checks each against what a path can bring back. A path of n rays met Russian roulette
/// at its last max(0, n - 4) scattering events (roulette starts after `ROULETTE_DEPTH` bounces)
/// and each survival divides its throughput by `ROULETTE_MAX_SURVIVAL`, the throughput being
/// 1 otherwise; so a sample is either background / 0.95^max(0, n - 4), or 0 from a path that
/// roulette ended (n ≥ 4). With `single_bounce` (a Lambertian or mirror surface that cannot
/// see itself) every path must also leave after at most one bounce (n ≤ 2): a path that met its
/// own surface again shows there, however little energy it lost.
fn furnace_render(buffers: &SceneBuffers, single_bounce: bool) -> Furnace {
    let h = &buffers.header;
    let l = furnace::AMBIENT;
    let (mut n, mut sum, mut sum2) = (0u64, 0.0f64, 0.0f64);
    let mut broken = None;
    for py in 0..h.height {
        for px in 0..h.width {
            for i in 0..h.samples {
                let sample = trace_sample(buffers, px, py, i);
                let (r, rays) = (sample.radiance, sample.rays);
                let survivals = rays.saturating_sub(ROULETTE_DEPTH + 1) as i32;
                let expected = l / ROULETTE_MAX_SURVIVAL.powi(survivals);
                let grey = r.x == r.y && r.y == r.z;
                let ok = grey
                    && if single_bounce {
                        rays <= 2 && (r.x - l).abs() <= 1e-6 * l
                    } else {
                        (r.x == 0.0 && rays > ROULETTE_DEPTH)
                            || (r.x - expected).abs() <= 1e-4 * expected
                    };
                if !ok && broken.is_none() {
                    broken = Some(format!(
                        "pixel ({px}, {py}) sample {i}: radiance {r} after {rays} rays"
                    ));
                }
                n += 1;
                sum += f64::from(r.x);
                sum2 += f64::from(r.x) * f64::from(r.x);
            }
        }
    }
    let mean = sum / n as f64;
    let var = (sum2 / n as f64 - mean * mean).max(0.0) * n as f64 / (n as f64 - 1.0);
    Furnace {
        samples: n,
        mean,
        se: (var / n as f64).sqrt(),
        broken,
    }
}

/// Checks one furnace scene: every sample by `furnace_render`'s rule, and the mean (which
/// paths ended by roulette lower, and their survivors raise) within four standard errors of
/// the background.
fn furnace_failure(name: &str, scene: &Scene, single_bounce: bool) -> Option<String> {
    let buffers = flatten(scene).unwrap_or_else(|e| panic!("{name}: {e}"));
    let f = furnace_render(&buffers, single_bounce);
    let l = f64::from(furnace::AMBIENT);
    if let Some(b) = f.broken {
        return Some(format!("{name}: {b}"));
    }
    if (f.mean - l).abs() > 4.0 * f.se + 1e-6 {
        return Some(format!(
            "{name}: mean {} ± {} over {} samples, background {l}",
            f.mean, f.se, f.samples
        ));
    }
    None
}

#[test]
fn every_primitive_kind_vanishes_in_a_furnace_at_every_scale_and_distance() {
    // Under a uniform background, a surface that scatters every ray without loss sends the
    // background back whatever direction a path leaves in (see `furnace_render`). Every kind,
    // plain and transformed, at radii and sizes 1e-3 to 1e5, centred near the origin and 1e4
    // sizes away from it, seen from 4, 50 and 500 sizes away, in white Lambertian, white mirror
    // and clear glass. A spawned ray that meets its own surface again (an offset smaller than
    // the hit point's error) shows as a path that does not leave after one bounce.
    let mut failures = Vec::new();
    let mut cases = 0;
    for size in furnace::SIZES {
        for far in [false, true] {
            let at = furnace::centre(size, far);
            for shape in furnace::shapes(size, at) {
                for distance in furnace::VIEWS {
                    for (mi, material) in furnace::materials().into_iter().enumerate() {
                        let camera = furnace::camera(at, size, distance * size, 6, 2);
                        let single = shape.single_bounce && mi < 2;
                        let scene = furnace::furnace(camera, shape.objects.clone(), material);
                        let name = format!(
                            "{} of size {size:e} at {at}, seen from {distance} sizes, material {mi}",
                            shape.name
                        );
                        failures.extend(furnace_failure(&name, &scene, single));
                        cases += 1;
                    }
                }
            }
        }
    }
    assert!(cases > 900, "{cases} cases");
    assert!(
        failures.is_empty(),
        "{} of {cases} furnace cases fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn every_primitive_kind_vanishes_in_a_furnace_while_it_moves() {
    // The furnace of every kind (see above), each shape moving (`velocity`: a shape without a
    // transform gains one, a triangle an identity one): a ray spawned off a moving surface
    // leaves by the error bound of the surface where it is at the path's time
    // (`transform::move_point`), so no path meets its own surface again. At sizes 1e-3 to 1e5,
    // near the origin and 1e4 sizes away, moving by 0.8 of its size while the shutter is open;
    // and placed near the origin but seen at the instant (`shutter = [1, 1]`) its velocity has
    // carried it 1e4 sizes away, where its coordinates round far more coarsely than where it
    // was placed. Seen from 4 and 50 sizes, in white Lambertian, mirror and glass.
    let mut failures = Vec::new();
    let mut cases = 0;
    for size in furnace::SIZES {
        for (placed_at, seen_at, velocity, shutter) in [
            (false, false, Vec3::new(0.5, -0.3, 0.55) * size, [0.0, 1.0]),
            (true, true, Vec3::new(0.5, -0.3, 0.55) * size, [0.0, 1.0]),
            (
                false,
                true,
                furnace::centre(size, true) - furnace::centre(size, false),
                [1.0, 1.0],
            ),
        ] {
            let at = furnace::centre(size, seen_at);
            for shape in furnace::shapes(size, furnace::centre(size, placed_at)) {
                let objects: Vec<Object> = shape
                    .objects
                    .iter()
                    .map(|o| o.clone().moving(velocity))
                    .collect();
                for distance in [4.0, 50.0] {
                    for (mi, material) in furnace::materials().into_iter().enumerate() {
                        let mut camera = furnace::camera(at, size, distance * size, 6, 2);
                        camera.shutter = shutter;
                        let single = shape.single_bounce && mi < 2;
                        let scene = furnace::furnace(camera, objects.clone(), material);
                        let name = format!(
                            "{} of size {size:e} moving at {velocity} seen at {at} over \
                             {shutter:?} from {distance} sizes, material {mi}",
                            shape.name
                        );
                        failures.extend(furnace_failure(&name, &scene, single));
                        cases += 1;
                    }
                }
            }
        }
    }
    assert!(cases > 900, "{cases} cases");
    assert!(
        failures.is_empty(),
        "{} of {cases} moving furnace cases fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_books_ground_sphere_vanishes_in_a_furnace() {
    // The final scene of "Ray Tracing in One Weekend": a ground sphere of radius 1000 centred at
    // (0, -1000, 0) seen from (13, 2, 3). The hit point's error grows with |centre| + r (about
    // 1e-4 here), far beyond an offset that follows the point's own small coordinates; such an
    // offset left a quarter of the bounce rays inside the sphere, and the floor at 0.53 of 0.7.
    // At r = 10000 the same gave black bands.
    let mut failures = Vec::new();
    for r in [1000.0, 10000.0, 1e5] {
        for (mi, material) in furnace::materials().into_iter().enumerate() {
            let scene = furnace::book_ground(r, 16, 4, material);
            let name = format!("ground sphere of radius {r}, material {mi}");
            failures.extend(furnace_failure(&name, &scene, mi < 2));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn inside_an_emitting_sphere_the_camera_sees_its_radiance() {
    // A sphere flipped to face inward, emitting Le: every camera ray sees Le with weight 1.
    let le = 2.5f32;
    let cam = camera(Vec3::ZERO, Vec3::Z, Vec3::Y, 90.0, 6, 2);
    let mut sphere = object(
        Shape::Sphere {
            center: Vec3::ZERO,
            radius: 3.0,
        },
        0,
    );
    sphere.flip_face = true;
    let s = scene(
        cam,
        vec![sphere],
        vec![Material::DiffuseLight { emit: grey(le) }],
        no_lights(0.0),
    );
    let (mean, se) = red_stats(&flatten(&s).unwrap());
    assert!(
        (mean - le as f64).abs() < 1e-6 && se < 1e-6,
        "{mean} ± {se}"
    );
}

#[test]
fn every_lit_floor_meets_its_closed_form_on_a_plane_and_on_the_ground_sphere() {
    // The lit floors of `lit_floor::closed_forms` (point, directional, square and sphere
    // emitters): L = a/π·E, over the plane and over the ground sphere of radius 1000, whose hit
    // points' errors (about 1e-4) once left shadow and bounce rays inside it.
    for ground in lit_floor::GROUNDS {
        for case in lit_floor::closed_forms(ground, 256) {
            let buffers = flatten(&case.scene).unwrap();
            assert_close(
                &case.name,
                red_stats(&buffers),
                case.expected,
                4.0,
                case.slack,
            );
            if case.name.starts_with("point") {
                // Every path casts three rays: the camera ray, the shadow ray, and the bounce
                // that escapes.
                for i in 0..4 {
                    assert_eq!(trace_sample(&buffers, 1, 2, i).rays, 3, "{}", case.name);
                }
            } else if !case.name.starts_with("directional") {
                assert!(buffers.header.light_count > 0, "{}", case.name);
            }
        }
    }
}

#[test]
fn a_path_traces_at_most_max_depth_segments_and_none_at_depth_zero() {
    // Under the point light: the camera ray, then at the floor the shadow ray (where a second
    // segment may follow) and the bounce that escapes. maxDepth 0 (which no scene file makes)
    // traces nothing.
    let case = lit_floor::closed_forms(lit_floor::GROUNDS[0], 256)
        .into_iter()
        .find(|c| c.name.starts_with("point"))
        .expect("a point-light floor");
    let mut buffers = flatten(&case.scene).unwrap();
    for (depth, rays) in [(0, 0), (1, 1), (2, 3), (3, 3)] {
        buffers.header.max_depth = depth;
        for i in 0..4 {
            let sample = trace_sample(&buffers, 1, 2, i);
            assert_eq!(sample.rays, rays, "maxDepth {depth}, sample {i}");
            if depth < 2 {
                assert_eq!(sample.radiance, Vec3::ZERO, "maxDepth {depth}, sample {i}");
            } else {
                assert!(sample.radiance.x > 0.0, "maxDepth {depth}, sample {i}");
            }
        }
    }
}

/// The same buffers with the light table emptied: every emitter is then reached by BSDF
/// sampling alone, with weight 1.
fn bsdf_only(mut buffers: SceneBuffers) -> SceneBuffers {
    buffers.lights.clear();
    buffers.header.light_count = 0;
    for p in &mut buffers.primitives {
        p.light = NONE;
    }
    buffers
}

#[test]
fn light_sampling_with_mis_and_bsdf_sampling_alone_agree() {
    // Both estimators are unbiased for the same integral, so their means must agree within
    // their standard errors; MIS weights that did not sum to one would shift the first. The
    // lit floor also has the closed form of the square emitter, which both must meet, and the
    // MIS estimator must be the less noisy one.
    let le = 2.0f32;
    let expected = 0.5 / std::f64::consts::PI * lit_floor::square_irradiance(le as f64, 1.0, 2.0);
    for ground in lit_floor::GROUNDS {
        let s = lit_floor::lit_floor(
            ground,
            lit_floor::square_emitters(0),
            vec![Material::DiffuseLight { emit: grey(le) }],
            no_lights(0.0),
            512,
        );
        let with_mis = flatten(&s).unwrap();
        let alone = bsdf_only(with_mis.clone());
        let a = red_stats(&with_mis);
        let b = red_stats(&alone);
        assert_close(
            &format!("NEE + MIS over {ground:?}"),
            a,
            expected,
            4.0,
            2e-3,
        );
        assert_close(
            &format!("BSDF alone over {ground:?}"),
            b,
            expected,
            4.0,
            2e-3,
        );
        let joint = (a.1 * a.1 + b.1 * b.1).sqrt();
        assert!(
            (a.0 - b.0).abs() <= 4.0 * joint,
            "{ground:?}: {a:?} vs {b:?}"
        );
        assert!(
            a.1 < b.1,
            "{ground:?}: MIS standard error {} not below BSDF's {}",
            a.1,
            b.1
        );
    }
}

/// The closest hit of a world ray against one object (Lambertian), through the flattened
/// buffers: the object's transform, flip and BVH placement included.
fn hit_one(object: Object, origin: Vec3, direction: Vec3) -> Option<Hit> {
    let cam = camera(Vec3::new(0.0, 0.0, -10.0), Vec3::ZERO, Vec3::Y, 40.0, 1, 1);
    let s = scene(cam, vec![object], vec![lambertian(0.5)], no_lights(0.0));
    let buffers = flatten(&s).unwrap();
    closest_hit(
        &buffers,
        &Ray {
            origin,
            direction: direction.normalize(),
            time: 0.0,
        },
        T_FAR,
    )
}

/// Asserts a hit at distance `t` with unit normal `n` (both to 1e-5).
fn check_hit(what: &str, hit: Option<Hit>, t: f32, n: Vec3) {
    let h = hit.unwrap_or_else(|| panic!("{what}: no hit, expected t = {t}"));
    assert!(
        (h.t - t).abs() < 1e-5 * t.max(1.0),
        "{what}: t = {}, expected {t}",
        h.t
    );
    let n = n.normalize();
    assert!(
        (h.normal - n).length() < 1e-5,
        "{what}: normal {}, expected {n}",
        h.normal
    );
}

fn check_miss(what: &str, hit: Option<Hit>) {
    assert!(hit.is_none(), "{what}: unexpected hit {hit:?}");
}

#[test]
fn spheres_are_hit_at_known_points_under_transforms() {
    let unit = Shape::Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    // From 5 units away along -X: the near point (-1, 0, 0) at t = 4, normal -X.
    let o = object(unit.clone(), 0);
    check_hit(
        "sphere",
        hit_one(o.clone(), Vec3::new(-5.0, 0.0, 0.0), Vec3::X),
        4.0,
        -Vec3::X,
    );
    // From inside (the centre): the far point, outward normal.
    check_hit(
        "sphere inside",
        hit_one(o.clone(), Vec3::ZERO, Vec3::Y),
        1.0,
        Vec3::Y,
    );
    // Behind the ray: no hit.
    check_miss(
        "sphere behind",
        hit_one(o.clone(), Vec3::new(-5.0, 0.0, 0.0), -Vec3::X),
    );
    // Grazing the top at y = 1: a double root at the tangent point, or a miss, never a NaN.
    if let Some(h) = hit_one(o.clone(), Vec3::new(-5.0, 1.0, 0.0), Vec3::X) {
        assert!((h.t - 5.0).abs() < 1e-2 && h.normal.is_finite(), "{h:?}");
    }
    check_miss(
        "sphere passing above",
        hit_one(o, Vec3::new(-5.0, 1.001, 0.0), Vec3::X),
    );
    // Scaled by (2, 1, 1) then moved by (10, 0, 0): the ellipsoid x'²/4 + y² + z² = 1 about
    // x = 10. A vertical ray at x' = 1 meets it at y = -√(3/4), where the gradient
    // (x'/4, y, z) = (1/4, -√3/2, 0) is the normal: the inverse transpose at work.
    let ellipsoid = placed(
        unit.clone(),
        0,
        &[
            Transform::Scale(Vec3::new(2.0, 1.0, 1.0)),
            Transform::Translate(Vec3::new(10.0, 0.0, 0.0)),
        ],
    );
    let y = (0.75f32).sqrt();
    check_hit(
        "ellipsoid",
        hit_one(ellipsoid.clone(), Vec3::new(11.0, -5.0, 0.0), Vec3::Y),
        5.0 - y,
        Vec3::new(0.25, -y, 0.0),
    );
    check_hit(
        "ellipsoid end",
        hit_one(ellipsoid, Vec3::new(0.0, 0.0, 0.0), Vec3::X),
        8.0,
        -Vec3::X,
    );
    // A sphere of radius 0.01 at distance 1000: the textbook discriminant half_b² - a·c
    // loses every digit here (its terms are 10⁶ times r²), the closest-approach form keeps
    // them. Rays passing 0.009 from the centre hit it, at 0.011 they miss.
    let tiny = object(
        Shape::Sphere {
            center: Vec3::new(0.0, 0.0, 1000.0),
            radius: 0.01,
        },
        0,
    );
    check_hit(
        "tiny far",
        hit_one(tiny.clone(), Vec3::ZERO, Vec3::Z),
        999.99,
        -Vec3::Z,
    );
    for (offset, hits) in [(0.009f32, true), (0.011, false)] {
        let h = hit_one(tiny.clone(), Vec3::new(offset, 0.0, 0.0), Vec3::Z);
        assert_eq!(h.is_some(), hits, "passing {offset} from the centre: {h:?}");
    }
    // FlipFace changes neither the hit nor its geometric normal, which stays on the shape's
    // outer side: only an emitter reads the flag, to know its front.
    let mut flipped = object(unit, 0);
    flipped.flip_face = true;
    check_hit(
        "flipped",
        hit_one(flipped, Vec3::new(-5.0, 0.0, 0.0), Vec3::X),
        4.0,
        -Vec3::X,
    );
}

#[test]
fn planes_and_rectangles_are_hit_at_known_points_and_never_by_parallel_rays() {
    let plane = object(
        Shape::Plane {
            axis: Axis::Y,
            position: 1.0,
        },
        0,
    );
    check_hit(
        "plane",
        hit_one(plane.clone(), Vec3::new(3.0, 5.0, 2.0), -Vec3::Y),
        4.0,
        Vec3::Y,
    );
    check_hit(
        "plane below",
        hit_one(plane.clone(), Vec3::new(3.0, -1.0, 2.0), Vec3::Y),
        2.0,
        Vec3::Y,
    );
    check_miss(
        "plane parallel",
        hit_one(plane.clone(), Vec3::new(0.0, 1.0, 0.0), Vec3::X),
    );
    check_miss(
        "plane parallel off",
        hit_one(plane, Vec3::new(0.0, 2.0, 0.0), Vec3::X),
    );
    // A plane tilted 45° about Z: y = 1 becomes the line x·(-sin) + y·cos = 1, normal
    // (-sin 45°, cos 45°, 0); a downward ray at x = 0 meets it where y = √2.
    let tilted = placed(
        Shape::Plane {
            axis: Axis::Y,
            position: 1.0,
        },
        0,
        &[Transform::Rotate(Vec3::new(0.0, 0.0, 45.0))],
    );
    check_hit(
        "tilted plane",
        hit_one(tilted, Vec3::new(0.0, 5.0, 0.0), -Vec3::Y),
        5.0 - 2f32.sqrt(),
        Vec3::new(-1.0, 1.0, 0.0),
    );
    // XY rectangle (normal Z) over [0, 1]² at z = 2.
    let rect = object(
        Shape::Rect {
            normal: Axis::Z,
            u0: 0.0,
            u1: 1.0,
            v0: 0.0,
            v1: 1.0,
            k: 2.0,
        },
        0,
    );
    check_hit(
        "rect",
        hit_one(rect.clone(), Vec3::new(0.5, 0.25, 0.0), Vec3::Z),
        2.0,
        Vec3::Z,
    );
    check_miss(
        "rect outside",
        hit_one(rect.clone(), Vec3::new(1.5, 0.25, 0.0), Vec3::Z),
    );
    check_miss(
        "rect parallel",
        hit_one(rect, Vec3::new(0.5, 0.5, 2.0), Vec3::X),
    );
    // YZ rectangle (normal X) over y in [0, 1], z in [0, 2] at x = -1, hit obliquely.
    let yz = object(
        Shape::Rect {
            normal: Axis::X,
            u0: 0.0,
            u1: 1.0,
            v0: 0.0,
            v1: 2.0,
            k: -1.0,
        },
        0,
    );
    check_hit(
        "yz rect oblique",
        hit_one(yz, Vec3::new(0.0, 0.5, 1.0), Vec3::new(-1.0, 0.0, 1.0)),
        2f32.sqrt(),
        Vec3::X,
    );
}

#[test]
fn cylinders_are_hit_on_the_side_and_on_both_caps() {
    let infinite = object(
        Shape::Cylinder {
            center: Vec3::new(0.0, 7.0, 0.0),
            radius: 1.0,
        },
        0,
    );
    check_hit(
        "cylinder",
        hit_one(infinite.clone(), Vec3::new(-5.0, 100.0, 0.0), Vec3::X),
        4.0,
        -Vec3::X,
    );
    check_miss(
        "cylinder along axis",
        hit_one(infinite, Vec3::new(0.0, 5.0, 0.0), Vec3::Y),
    );
    // Rotated 90° about X, the axis runs along Z.
    let lying = placed(
        Shape::Cylinder {
            center: Vec3::ZERO,
            radius: 1.0,
        },
        0,
        &[Transform::Rotate(Vec3::new(90.0, 0.0, 0.0))],
    );
    check_hit(
        "lying cylinder",
        hit_one(lying, Vec3::new(0.0, -5.0, 50.0), Vec3::Y),
        4.0,
        -Vec3::Y,
    );
    let closed = object(
        Shape::LimitedCylinder {
            center: Vec3::ZERO,
            radius: 1.0,
            height: 2.0,
        },
        0,
    );
    check_hit(
        "top cap",
        hit_one(closed.clone(), Vec3::new(0.5, 5.0, 0.0), -Vec3::Y),
        3.0,
        Vec3::Y,
    );
    check_hit(
        "base cap",
        hit_one(closed.clone(), Vec3::new(0.0, -5.0, 0.5), Vec3::Y),
        5.0,
        -Vec3::Y,
    );
    check_hit(
        "side",
        hit_one(closed.clone(), Vec3::new(-5.0, 1.0, 0.0), Vec3::X),
        4.0,
        -Vec3::X,
    );
    check_hit(
        "from inside",
        hit_one(closed.clone(), Vec3::new(0.0, 1.0, 0.0), Vec3::Z),
        1.0,
        Vec3::Z,
    );
    check_miss(
        "above",
        hit_one(closed.clone(), Vec3::new(-5.0, 2.5, 0.0), Vec3::X),
    );
    // Through the rim region diagonally: enters the side at y = 1.5 (x = -1) and leaves
    // through the top at y = 2.
    check_hit(
        "diagonal",
        hit_one(closed, Vec3::new(-2.0, 0.5, 0.0), Vec3::new(1.0, 1.0, 0.0)),
        2f32.sqrt(),
        -Vec3::X,
    );
}

#[test]
fn cones_are_hit_on_both_nappes_and_on_the_base() {
    // Radius 1 at y = 0, apex at y = 1: x² + z² = (1 - y)², outward normal ∝ (x, 1 - y, z)
    // on the lower nappe (the gradient (x, -k²(y - 1), z) with k = 1).
    let cone = object(
        Shape::Cone {
            center: Vec3::ZERO,
            radius: 1.0,
            height: 1.0,
        },
        0,
    );
    check_hit(
        "lower nappe",
        hit_one(cone.clone(), Vec3::new(-5.0, 0.0, 0.0), Vec3::X),
        4.0,
        Vec3::new(-1.0, 1.0, 0.0),
    );
    // At y = 2 the upper nappe has radius 1 again; its outward normal leans down.
    check_hit(
        "upper nappe",
        hit_one(cone.clone(), Vec3::new(-5.0, 2.0, 0.0), Vec3::X),
        4.0,
        Vec3::new(-1.0, -1.0, 0.0),
    );
    // A ray parallel to a generating line (direction (1, -1, 0)) crosses once.
    let h = hit_one(cone, Vec3::new(-3.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
    // From (-3, 0): the line x = -3 + s, y = s meets x² = (1 - y)² at -3 + s = -(1 - s)...
    // never (parallel to the generator x = -(1 - y)); it meets x = 1 - y at s = 2, (-1, 2).
    check_hit(
        "generator-parallel",
        h,
        2.0 * 2f32.sqrt(),
        Vec3::new(-1.0, -1.0, 0.0),
    );
    let closed = object(
        Shape::LimitedCone {
            center: Vec3::ZERO,
            radius: 1.0,
            height: 1.0,
        },
        0,
    );
    check_hit(
        "base",
        hit_one(closed.clone(), Vec3::new(0.2, -5.0, 0.0), Vec3::Y),
        5.0,
        -Vec3::Y,
    );
    // A downward ray at x = 0.5 meets the side at y = 0.5, normal ∝ (0.5, 0.5, 0).
    check_hit(
        "side",
        hit_one(closed.clone(), Vec3::new(0.5, 5.0, 0.0), -Vec3::Y),
        4.5,
        Vec3::new(1.0, 1.0, 0.0),
    );
    check_miss(
        "upper nappe cut",
        hit_one(closed, Vec3::new(-5.0, 2.0, 0.0), Vec3::X),
    );
}

#[test]
fn cuboids_are_hit_on_the_entry_face_from_outside_and_the_exit_face_from_inside() {
    let cube = object(
        Shape::Cuboid {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        },
        0,
    );
    check_hit(
        "-X face",
        hit_one(cube.clone(), Vec3::new(-5.0, 0.2, 0.3), Vec3::X),
        4.0,
        -Vec3::X,
    );
    check_hit(
        "+Z face",
        hit_one(cube.clone(), Vec3::new(0.2, 0.3, 4.0), -Vec3::Z),
        3.0,
        Vec3::Z,
    );
    check_hit(
        "inside",
        hit_one(cube.clone(), Vec3::ZERO, Vec3::Y),
        1.0,
        Vec3::Y,
    );
    // Parallel to the X slab and outside it: a miss, without 0·∞.
    check_miss(
        "parallel outside",
        hit_one(cube.clone(), Vec3::new(2.0, -5.0, 0.0), Vec3::Y),
    );
    // The same outside the Z slab, the last clipped, after the X and Y slabs have been.
    check_miss(
        "parallel outside, last slab",
        hit_one(cube.clone(), Vec3::new(0.0, -5.0, 2.0), Vec3::Y),
    );
    // Parallel to the X and Z slabs, inside them: the Y slab alone decides, hit at y = -1.
    check_hit(
        "parallel inside",
        hit_one(cube, Vec3::new(0.9, -5.0, -0.9), Vec3::Y),
        4.0,
        -Vec3::Y,
    );
    // Rotated 45° about Y and moved: a ray along X meets the vertical edge at x = -√2.
    let turned = placed(
        Shape::Cuboid {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        },
        0,
        &[
            Transform::Rotate(Vec3::new(0.0, 45.0, 0.0)),
            Transform::Translate(Vec3::new(0.0, 0.0, 3.0)),
        ],
    );
    let h = hit_one(turned, Vec3::new(-5.0, 0.0, 3.2), Vec3::X).expect("turned cube");
    // Off the edge by 0.2 in z, the ray meets the face x + z' = -√2 (rotated -X or +Z face)
    // at x = -√2 + 0.2... on one of the two faces whose normal is (-1, 0, ±1)/√2.
    assert!((h.t - (5.0 - 2f32.sqrt() + 0.2)).abs() < 1e-4, "{h:?}");
    assert!(
        (h.normal.x + 0.5f32.sqrt()).abs() < 1e-5 && h.normal.y.abs() < 1e-6,
        "{h:?}"
    );
}

#[test]
fn triangles_are_hit_inside_and_degenerate_ones_never() {
    let tri = |a: Vec3, b: Vec3, c: Vec3| object(Shape::Triangle { a, b, c }, 0);
    let t = tri(Vec3::ZERO, Vec3::X, Vec3::Y);
    // (b - a) × (c - a) = X × Y = +Z is the front.
    check_hit(
        "triangle",
        hit_one(t.clone(), Vec3::new(0.25, 0.25, 1.0), -Vec3::Z),
        1.0,
        Vec3::Z,
    );
    check_hit(
        "from behind",
        hit_one(t.clone(), Vec3::new(0.25, 0.25, -2.0), Vec3::Z),
        2.0,
        Vec3::Z,
    );
    check_miss(
        "outside",
        hit_one(t.clone(), Vec3::new(0.75, 0.75, 1.0), -Vec3::Z),
    );
    check_miss("parallel", hit_one(t, Vec3::new(-1.0, 0.25, 0.0), Vec3::X));
    for (what, d) in [
        ("collinear", tri(Vec3::ZERO, Vec3::ONE, Vec3::splat(2.0))),
        ("repeated vertex", tri(Vec3::ZERO, Vec3::ZERO, Vec3::Y)),
    ] {
        check_miss(
            what,
            hit_one(d, Vec3::new(0.5, 0.5, -1.0), Vec3::new(0.1, 0.2, 1.0)),
        );
    }
    // Under a transform, the triangle is baked to world space: scaled by 2 and moved.
    let moved = placed(
        Shape::Triangle {
            a: Vec3::ZERO,
            b: Vec3::X,
            c: Vec3::Y,
        },
        0,
        &[
            Transform::Scale(Vec3::splat(2.0)),
            Transform::Translate(Vec3::new(0.0, 0.0, 5.0)),
        ],
    );
    check_hit(
        "moved",
        hit_one(moved, Vec3::new(1.5, 0.25, 0.0), Vec3::Z),
        5.0,
        Vec3::Z,
    );
}

/// A stream of uniform numbers in [0, 1) from the renderer's own generator, seeded by `seed`.
fn uniform_numbers(seed: u32) -> impl FnMut() -> f32 {
    use raytracer::cpu::rng::{path_key, random_f32};
    let key = path_key(seed, 0, 0, 0);
    let mut counter = 0u32;
    move || {
        counter += 1;
        random_f32(key, counter / 32, counter % 32)
    }
}

#[test]
fn bvh_traversal_finds_the_same_closest_hit_as_brute_force() {
    // Hundreds of spheres, boxes and triangles (some transformed) plus an unbounded plane; on
    // random rays, the BVH walk and a test of every primitive must agree on the primitive and
    // the distance (whose object-space computation is the same, so exactly).
    use raytracer::cpu::bvh::traverse;
    let mut next = uniform_numbers(42);
    let mut objects = Vec::new();
    for i in 0..600 {
        let c = Vec3::new(
            next() * 40.0 - 20.0,
            next() * 40.0 - 20.0,
            next() * 40.0 - 20.0,
        );
        let shape = match i % 3 {
            0 => Shape::Sphere {
                center: c,
                radius: 0.2 + next(),
            },
            1 => Shape::Cuboid {
                min: c,
                max: c + Vec3::new(0.1 + next(), 0.1 + next(), 0.1 + next()),
            },
            _ => Shape::Triangle {
                a: c,
                b: c + Vec3::new(next() * 3.0, next() * 3.0, next()),
                c: c + Vec3::new(next(), next() * 3.0, next() * 3.0),
            },
        };
        let ops = if i % 5 == 0 {
            vec![
                Transform::Rotate(Vec3::new(next() * 90.0, next() * 90.0, 0.0)),
                Transform::Scale(Vec3::new(1.0 + next(), 1.0, 0.5 + next())),
            ]
        } else {
            vec![]
        };
        objects.push(placed(shape, 0, &ops));
    }
    objects.push(object(
        Shape::Plane {
            axis: Axis::Y,
            position: -25.0,
        },
        0,
    ));
    let cam = camera(Vec3::new(0.0, 0.0, -50.0), Vec3::ZERO, Vec3::Y, 40.0, 1, 1);
    let buffers = flatten(&scene(cam, objects, vec![lambertian(0.5)], no_lights(0.0))).unwrap();
    assert!(buffers.header.node_count > 8, "a real tree");
    // The same nodes as an obvhs tree whose primitive indices are the identity (the buffers
    // are already in leaf order).
    let obvhs_tree = obvhs::cwbvh::CwBvh {
        nodes: buffers.bvh_nodes.clone(),
        primitive_indices: (0..buffers.header.bounded_count).collect(),
        total_aabb: obvhs::aabb::Aabb::empty(),
        exact_node_aabbs: None,
        uses_spatial_splits: false,
    };
    let mut hits = 0;
    for _ in 0..3000 {
        let origin = Vec3::new(
            next() * 60.0 - 30.0,
            next() * 60.0 - 30.0,
            next() * 60.0 - 30.0,
        );
        let d = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize();
        let ray = Ray {
            origin,
            direction: d,
            time: 0.0,
        };
        let mut brute: Option<(u32, f32)> = None;
        for i in 0..buffers.header.primitive_count {
            let t_max = brute.map_or(T_FAR, |b| b.1);
            if let Some(h) = intersect_primitive(&buffers, i, &ray, t_max) {
                brute = Some((i, h.t));
            }
        }
        let walked = closest_hit(&buffers, &ray, T_FAR).map(|h| (h.primitive, h.t));
        assert_eq!(walked, brute, "ray {ray:?}");
        hits += walked.is_some() as u32;
        // The tree alone, walked by this traversal and by obvhs's own, finds the same
        // nearest bounded primitive.
        let mut ours: Option<(u32, f32)> = None;
        traverse(
            &buffers.bvh_nodes,
            raytracer::cpu::bvh::stack_of(&buffers),
            &ray,
            T_FAR,
            |i, t_max| {
                if let Some(h) = intersect_primitive(&buffers, i, &ray, t_max) {
                    ours = Some((i, h.t));
                    return Some(h.t);
                }
                Some(t_max)
            },
        );
        let mut hit = obvhs::ray::RayHit::none();
        let theirs = obvhs_tree.ray_traverse(
            obvhs::ray::Ray::new_inf(origin.into(), d.into()),
            &mut hit,
            |r, i| {
                intersect_primitive(&buffers, i as u32, &ray, r.tmax).map_or(f32::INFINITY, |h| h.t)
            },
        );
        let theirs = theirs.then_some((hit.primitive_id, hit.t));
        assert_eq!(ours, theirs, "ray {ray:?}");
    }
    // Most random rays hit something (the plane below catches half of them).
    assert!(hits > 1500, "{hits} hits");
}

#[test]
fn an_any_hit_query_meets_something_exactly_where_the_nearest_hit_lies_below_its_bound() {
    // The shadow rays' query (`query_scene` with `any`, which stops at the first primitive it
    // meets, a mesh instance at its first triangle) against the closest hit, on scenes of
    // meshes placed by instances, shapes under transforms, a medium's boundary and planes:
    // from the camera into the scene, it meets something within (0, bound) exactly when the
    // nearest hit is below the bound (unbounded, just above the nearest hit, just below it),
    // and what it meets lies at or beyond the nearest hit and below the bound.
    use raytracer::cpu::intersect::query_scene;
    let mut next = uniform_numbers(7);
    for name in [
        "mesh_instances.cfg",
        "next_week_final.cfg",
        "cornell.cfg",
        "plane.cfg",
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(name);
        let loaded = raytracer::scene::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let buffers = flatten(&loaded.scene).unwrap();
        let cam = &loaded.scene.camera;
        let ahead = (cam.look_at - cam.look_from).normalize();
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..2000 {
            let spread = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 0.8;
            let ray = Ray {
                origin: cam.look_from,
                direction: (ahead + spread).normalize(),
                time: next(),
            };
            let nearest = query_scene(&buffers, &ray, T_FAR, false).map(|q| q.root.t);
            let mut bounds = vec![T_FAR];
            if let Some(t) = nearest {
                bounds.extend([t * 1.001, t * 0.999]);
            }
            for bound in bounds {
                let any = query_scene(&buffers, &ray, bound, true).map(|q| q.root.t);
                let expected = nearest.is_some_and(|t| t < bound);
                assert_eq!(
                    any.is_some(),
                    expected,
                    "{name}: bound {bound}, ray {ray:?}"
                );
                if let (Some(a), Some(t)) = (any, nearest) {
                    assert!(
                        t <= a && a < bound,
                        "{name}: met at {a}, nearest {t}, bound {bound}"
                    );
                }
            }
            if nearest.is_some() {
                hits += 1;
            } else {
                misses += 1;
            }
        }
        assert!(hits > 200, "{name}: {hits} hits");
        println!("{name}: {hits} hits, {misses} misses");
    }
}

#[test]
fn a_sample_is_a_pure_function_of_seed_pixel_and_sample_index() {
    // Looking down at the floor, so that every camera ray hits something.
    let cam = camera(
        Vec3::new(0.0, 3.0, -3.0),
        Vec3::new(0.0, -1.0, 0.0),
        Vec3::Y,
        40.0,
        8,
        4,
    );
    let lights = Lights {
        points: vec![PointLight {
            position: Vec3::new(1.0, 3.0, -1.0),
            radius: 0.0,
            intensity: Vec3::splat(5.0),
        }],
        ambient: Vec3::splat(0.2),
        ..Lights::default()
    };
    let objects = vec![
        object(
            Shape::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            0,
        ),
        object(
            Shape::Plane {
                axis: Axis::Y,
                position: -1.0,
            },
            1,
        ),
    ];
    let materials = vec![Material::Dielectric { ref_idx: 1.5 }, lambertian(0.5)];
    let mut s = scene(cam, objects, materials, lights);
    let one = flatten(&s).unwrap();
    let again = flatten(&s).unwrap();
    s.camera.seed = 2;
    let other = flatten(&s).unwrap();
    let mut differ = 0;
    for py in 0..8 {
        for px in 0..8 {
            for i in 0..4 {
                let a = trace_sample(&one, px, py, i);
                let b = trace_sample(&again, px, py, i);
                assert_eq!(
                    a.radiance.to_array().map(f32::to_bits),
                    b.radiance.to_array().map(f32::to_bits)
                );
                assert_eq!(a.rays, b.rays);
                differ += (trace_sample(&other, px, py, i).radiance != a.radiance) as u32;
            }
        }
    }
    // Another seed jitters every camera ray elsewhere, so most samples differ; not all, as a
    // floor point in the sphere's shadow whose bounce escapes returns exactly albedo·ambient
    // whatever the seed.
    assert!(
        differ > 160,
        "only {differ} of 256 samples differ between seeds"
    );
}

#[test]
fn an_emitter_shines_from_its_front_side_only() {
    // An XY rectangle emitting Le faces +Z. Seen from +Z the camera sees Le; from -Z (its
    // back) it sees nothing, ambient being 0; FlipFace swaps the two.
    let le = 3.0f32;
    for (flip, from_front) in [(false, 1.0f32), (true, -1.0)] {
        for (side, expected) in [(1.0f32, le), (-1.0, 0.0)] {
            let rect = placed(
                Shape::Rect {
                    normal: Axis::Z,
                    u0: -1.0,
                    u1: 1.0,
                    v0: -1.0,
                    v1: 1.0,
                    k: 0.0,
                },
                0,
                if flip {
                    &[Transform::FlipFace][..]
                } else {
                    &[]
                },
            );
            let eye = Vec3::new(0.0, 0.0, 3.0 * side * from_front);
            let cam = camera(eye, Vec3::ZERO, Vec3::Y, 10.0, 4, 2);
            let s = scene(
                cam,
                vec![rect],
                vec![Material::DiffuseLight { emit: grey(le) }],
                no_lights(0.0),
            );
            let (mean, _) = red_stats(&flatten(&s).unwrap());
            assert_eq!(mean, expected as f64, "flip {flip}, side {side}");
        }
    }
}

#[test]
fn large_tilted_triangles_under_a_directional_light_are_lit_everywhere() {
    // Two triangles with corners 1000 sizes out, tilted by 1°, under a directional light and
    // no background: every sample is the light's direct contribution a/π·E·cos θ exactly (its
    // bounce escapes into black). A shadow ray that met the triangle it leaves (the hit point's
    // error grows with the corners' 1000, the old offset with the point's own coordinates)
    // showed as dark wedges, up to 23% dark.
    let direction = Vec3::new(0.3, -1.0, 0.2);
    let normal = Affine3A::from_rotation_x(1f32.to_radians()).transform_vector3(Vec3::Y);
    let expected = 0.5 / PI * normal.dot(-direction.normalize());
    let mut failures = Vec::new();
    for size in furnace::SIZES {
        for far in [false, true] {
            let at = furnace::centre(size, far);
            let shape = furnace::shapes(size, at)
                .pop()
                .expect("the big triangles come last");
            for distance in furnace::VIEWS {
                let cam = furnace::camera(at, size, distance * size, 6, 2);
                let lights = Lights {
                    directionals: vec![DirectionalLight {
                        direction,
                        irradiance: Vec3::ONE,
                    }],
                    ..Lights::default()
                };
                let s = scene(cam, shape.objects.clone(), vec![lambertian(0.5)], lights);
                let buffers = flatten(&s).unwrap();
                let h = &buffers.header;
                for (px, py, i) in (0..h.width * h.height * h.samples).map(|k| {
                    (
                        k % h.width,
                        k / h.width % h.height,
                        k / (h.width * h.height),
                    )
                }) {
                    let r = trace_sample(&buffers, px, py, i).radiance.x;
                    if (r - expected).abs() > 1e-5 * expected {
                        failures.push(format!(
                            "size {size:e} at {at} from {distance} sizes, pixel ({px}, {py}) \
                             sample {i}: {r}, expected {expected}"
                        ));
                        break;
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn no_ray_slips_between_the_triangles_of_a_closed_mesh() {
    // A closed mesh of 5120 triangles, near the origin and far from it. Rays aimed exactly at
    // every shared vertex and edge midpoint (the worst case: the ray crosses the surface within
    // rounding of an edge that two triangles test separately) must hit, from inside, and from
    // outside must hit the near side first. The Möller-Trumbore test let about 5 camera rays
    // per million slip between the triangles of a closed 80k-triangle mesh; rays through
    // vertices, which lie on the faces of the BVH's boxes, also slipped past boxes that the
    // node test's rounding missed.
    for (r, c) in [
        (1.0f32, Vec3::new(0.3, -0.1, 0.2)),
        (100.0, Vec3::new(3000.0, -1000.0, 2000.0)),
    ] {
        let triangles = closed::icosphere(4, r, c);
        let objects = triangles
            .iter()
            .map(|&[a, b, cc]| object(Shape::Triangle { a, b, c: cc }, 0))
            .collect();
        let cam = camera(c - Vec3::Z * 5.0 * r, c, Vec3::Y, 40.0, 1, 1);
        let buffers = flatten(&scene(cam, objects, vec![lambertian(0.5)], no_lights(0.0))).unwrap();
        let mut targets: Vec<Vec3> = Vec::new();
        for [a, b, cc] in &triangles {
            targets.extend([*a, (*a + *b) * 0.5, (*b + *cc) * 0.5, (*cc + *a) * 0.5]);
        }
        let inside = c + Vec3::new(0.1, -0.2, 0.05) * r;
        let mut escaped = 0;
        let mut slipped = 0;
        for (k, &target) in targets.iter().enumerate() {
            let d = (target - inside).normalize();
            if closest_hit(
                &buffers,
                &Ray {
                    origin: inside,
                    direction: d,
                    time: 0.0,
                },
                T_FAR,
            )
            .is_none()
            {
                escaped += 1;
            }
            // From outside, from a direction that varies with the target.
            let tilt = Vec3::new((k % 7) as f32 - 3.0, (k % 5) as f32 - 2.0, 4.0) * 0.1;
            let from = c + ((target - c).normalize() + tilt).normalize() * (3.0 * r);
            let d = (target - from).normalize();
            match closest_hit(
                &buffers,
                &Ray {
                    origin: from,
                    direction: d,
                    time: 0.0,
                },
                T_FAR,
            ) {
                Some(h) if (h.p - c).dot(d) < 0.0 => {}
                _ => slipped += 1,
            }
        }
        assert_eq!(
            (escaped, slipped),
            (0, 0),
            "radius {r} at {c}: of {} rays at vertices and edges, {escaped} escape from inside \
             and {slipped} slip through from outside",
            targets.len()
        );
    }
}

#[test]
fn a_turned_room_of_six_rectangles_lets_no_light_in() {
    // A white room closed by six rectangles that share their edges, as is and turned and moved,
    // under a bright background: inside, nothing may see the background. Bounce rays used to
    // leak out (about 4e-5 of the paths in the turned rooms), through the seams and from
    // origins offset too little. Rays from inside aimed at the edges must all hit.
    use raytracer::cpu::rng::{path_key, random_f32};
    const EDGE_RAYS: u32 = 20_000;
    for (rotation, scale) in closed::ROOMS {
        let (s, m) = closed::inside_room(rotation, scale, 16, 32);
        let buffers = flatten(&s).unwrap();
        let h = &buffers.header;
        let mut leaks = 0;
        for py in 0..h.height {
            for px in 0..h.width {
                for i in 0..h.samples {
                    leaks += (trace_sample(&buffers, px, py, i).radiance != Vec3::ZERO) as u32;
                }
            }
        }
        // Rays from random points inside at random points of the cube's twelve edges: each
        // meets the surface within rounding of a seam, where two rectangles decide apart. The
        // bounds test on the computed hit point let 6e-4 of them through.
        let mut escaped = 0;
        for i in 0..EDGE_RAYS {
            let key = path_key(9, i, 0, 0);
            let r = |d: u32| random_f32(key, 0, d);
            let inside = Vec3::new(r(0), r(1), r(2)) * 1.6 - 0.8;
            let (f, a, b) = (
                r(3) * 2.0 - 1.0,
                (i & 1) as f32 * 2.0 - 1.0,
                (i & 2) as f32 - 1.0,
            );
            let q = match i / 4 % 3 {
                0 => Vec3::new(f, a, b),
                1 => Vec3::new(a, f, b),
                _ => Vec3::new(a, b, f),
            };
            let origin = m.transform_point3(inside * scale);
            let direction = (m.transform_point3(q * scale) - origin).normalize();
            escaped += closest_hit(
                &buffers,
                &Ray {
                    origin,
                    direction,
                    time: 0.0,
                },
                T_FAR,
            )
            .is_none() as u32;
        }
        assert_eq!(
            (leaks, escaped),
            (0, 0),
            "room turned by {rotation} at scale {scale}: {leaks} paths see the outside, {escaped} \
             of {EDGE_RAYS} rays at its edges escape"
        );
    }
}

/// The paired block comparison of two renders of the same samples: for each block of
/// `block`×`block` pixels, the mean of the per-sample differences and its standard error.
/// Renders of one seed trace the same paths, so their differences are rounding, save the rare
/// path that rounding sends another way, which is unbiased noise: a real difference between
/// the images shows as a block whose mean difference is many standard errors from zero.
fn paired_blocks(a: &SceneBuffers, b: &SceneBuffers, block: u32) -> Vec<(f64, f64, f64)> {
    let h = &a.header;
    let mut out = Vec::new();
    for by in (0..h.height).step_by(block as usize) {
        for bx in (0..h.width).step_by(block as usize) {
            let (mut n, mut sum, mut sum2, mut level) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for py in by..(by + block).min(h.height) {
                for px in bx..(bx + block).min(h.width) {
                    for i in 0..h.samples {
                        let x = trace_sample(a, px, py, i).radiance;
                        let y = trace_sample(b, px, py, i).radiance;
                        let d = f64::from((x - y).element_sum()) / 3.0;
                        n += 1.0;
                        sum += d;
                        sum2 += d * d;
                        level += f64::from(x.element_sum()) / 3.0;
                    }
                }
            }
            let mean = sum / n;
            let var = (sum2 / n - mean * mean).max(0.0) * n / (n - 1.0);
            out.push((mean, (var / n).sqrt(), level / n));
        }
    }
    out
}

#[test]
fn a_scene_renders_the_same_moved_by_1e5_and_scaled_by_1e_minus_3_and_1e4() {
    // The Cornell box with two turned boxes (rectangles, cuboids under transforms, an area
    // light), rendered as written, translated by 1e5, and scaled by 1e-3 and by 1e4, camera
    // included, with one seed: the images must agree block for block within noise (and 1e-4 of
    // the block's level, the scene's own rounding: moved by 1e5 its corners lie on a grid of
    // 1/128, 1.4e-5 of the box). Scaled by 1e4 and moved by 1e5 the old camera rendered in
    // 9-pixel blocks with the walls shifted, and moved by 1e5 alone the old offsets left blocks
    // 7% off.
    let base = furnace::cornell_boxes(24, 16);
    let reference = flatten(&base).unwrap();
    let mut failures = Vec::new();
    for (name, scale, shift) in furnace::placements().into_iter().skip(1) {
        let moved = flatten(&furnace::moved(base.clone(), scale, shift)).unwrap();
        for (k, (d, se, level)) in paired_blocks(&reference, &moved, 6).into_iter().enumerate() {
            if d.abs() > 4.0 * se + 1e-4 * level {
                failures.push(format!(
                    "{name}: block {k} differs by {d:.3e} ± {se:.3e} (level {level:.3e})"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_pinhole_cameras_rays_depend_neither_on_its_focus_distance_nor_on_its_position() {
    // The direction of a camera ray is built relative to the eye, so moving the camera (and
    // its view) by 1e5, or focusing at 1 or 8e6 instead of 10, leaves every direction within a
    // few rounding errors. Built from world positions, as the books do, the direction of a
    // camera at 1e5 kept only a few bits: the image fell into blocks of pixels with one
    // direction, unless the focus distance happened to be large.
    use raytracer::cpu::camera::camera_ray;
    use raytracer::cpu::rng::path_key;
    // Positions that every shift below keeps exactly, so that the view is the same one.
    let eye = Vec3::new(2.0, 1.0, -3.0);
    let at = Vec3::new(0.25, 0.125, 0.0);
    let directions = |shift: Vec3, focus: f32| {
        let mut cam = camera(eye + shift, at + shift, Vec3::Y, 40.0, 16, 1);
        cam.focus_distance = focus;
        let s = scene(cam, vec![], vec![lambertian(0.5)], no_lights(1.0));
        let b = flatten(&s).unwrap();
        (0..256)
            .map(|k| {
                let (px, py) = (k % 16, k / 16);
                camera_ray(&b.camera, &b.header, px, py, path_key(1, px, py, 0)).direction
            })
            .collect::<Vec<Vec3>>()
    };
    let reference = directions(Vec3::ZERO, 10.0);
    for (shift, focus) in [
        (Vec3::ZERO, 1.0),
        (Vec3::ZERO, 8e6),
        (Vec3::splat(1e5), 10.0),
        (Vec3::new(-1e6, 3e5, 2e6), 10.0),
    ] {
        let worst = directions(shift, focus)
            .iter()
            .zip(&reference)
            .map(|(d, r)| (*d - *r).length())
            .fold(0.0, f32::max);
        assert!(
            worst < 1e-6,
            "camera moved by {shift}, focused at {focus}: directions off by up to {worst}"
        );
    }
}

#[test]
fn a_shadow_ray_leaves_both_its_surfaces_however_short() {
    // Points a thousandth of the light's size in front of a turned, far emitter: the shadow
    // ray is so short that stopping it 1e-4 of its length before the light is far less than
    // the light point's rounding (its coordinates are in the thousands), so only moving the
    // ray's end off the light's surface by that point's error bound keeps the light from
    // shadowing itself. The ray's start leaves its own surface the same way.
    use raytracer::cpu::intersect::query_scene;
    use raytracer::cpu::lights::sample_light;
    use raytracer::cpu::ray::{spawn_ray_to, SHADOW_EPSILON};
    let ops = [
        Transform::Rotate(Vec3::new(30.0, 20.0, 10.0)),
        Transform::Translate(Vec3::new(1000.0, 2000.0, -500.0)),
    ];
    let m = Transform::compose(&ops).0;
    let light = placed(
        Shape::Rect {
            normal: Axis::Z,
            u0: -0.5,
            u1: 0.5,
            v0: -0.5,
            v1: 0.5,
            k: 0.0,
        },
        0,
        &ops,
    );
    let cam = camera(
        m.transform_point3(Vec3::Z * 3.0),
        m.transform_point3(Vec3::ZERO),
        Vec3::Y,
        40.0,
        1,
        1,
    );
    let s = scene(
        cam,
        vec![light],
        vec![Material::DiffuseLight { emit: grey(1.0) }],
        no_lights(0.0),
    );
    let buffers = flatten(&s).unwrap();
    assert_eq!(buffers.header.light_count, 1);
    let n = m.transform_vector3(Vec3::Z).normalize();
    let mut blocked = 0;
    for k in 0..400u32 {
        let (u, v) = ((k % 20) as f32 / 20.0 - 0.45, (k / 20) as f32 / 20.0 - 0.45);
        let x = m.transform_point3(Vec3::new(u * 0.8, v * 0.8, 1e-3));
        let ls = sample_light(
            &buffers,
            0,
            x,
            0.0,
            (k % 7) as f32 / 7.0,
            (k % 11) as f32 / 11.0,
        )
        .expect("the light faces the point");
        let ray = spawn_ray_to(x, Vec3::ZERO, n, ls.point, ls.point_err, ls.normal, 0.0);
        blocked += query_scene(&buffers, &ray, 1.0 - SHADOW_EPSILON, true).is_some() as u32;
    }
    assert_eq!(
        blocked, 0,
        "{blocked} of 400 shadow rays blocked by the light itself"
    );
}

#[test]
fn flip_face_turns_an_emitter_but_leaves_glass_glass() {
    // FlipFace reverses the side a diffuseLight emits from (`an_emitter_shines_from_its_front_
    // side_only`), and nothing else: a glass sphere with FlipFace renders bit for bit as one
    // without (it used to become an air bubble in glass, refracting the other way).
    let render = |flip: bool| {
        let b = flatten(&flip_glass::scene(flip, 12, 4)).unwrap();
        (0..12 * 12 * 4)
            .map(|k| {
                trace_sample(&b, k % 12, k / 12 % 12, k / 144)
                    .radiance
                    .to_array()
            })
            .collect::<Vec<_>>()
    };
    let (flipped, plain) = (render(true), render(false));
    let differ = flipped.iter().zip(&plain).filter(|(a, b)| a != b).count();
    assert_eq!(
        differ,
        0,
        "{differ} of {} samples differ with FlipFace",
        plain.len()
    );
}

#[test]
fn a_closed_white_room_ends_its_paths() {
    // Inside a closed box of white Lambertian walls a path's throughput stays 1 forever; with
    // Russian roulette's survival at most 0.95 it still ends, after 1/0.05 = 20 bounces past
    // the roulette depth on average, instead of running to maxDepth (here ten thousand). The room
    // is closed: no sample may see the background.
    let mut cam = camera(Vec3::new(0.1, 0.2, -0.3), Vec3::Z, Vec3::Y, 90.0, 8, 8);
    cam.max_depth = 10_000;
    let room = object(
        Shape::Cuboid {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        },
        0,
    );
    let b = flatten(&scene(
        cam,
        vec![room],
        vec![lambertian(1.0)],
        no_lights(1.0),
    ))
    .unwrap();
    let samples: Vec<_> = (0..8 * 8 * 8)
        .map(|k| trace_sample(&b, k % 8, k / 8 % 8, k / 64))
        .collect();
    assert!(samples.iter().all(|s| s.radiance == Vec3::ZERO));
    let mean = samples.iter().map(|s| f64::from(s.rays)).sum::<f64>() / samples.len() as f64;
    let longest = samples.iter().map(|s| s.rays).max().unwrap();
    // Rays: ROULETTE_DEPTH + 1 before the first roulette, then a geometric number of mean 20.
    let expected = f64::from(ROULETTE_DEPTH + 1) + 1.0 / (1.0 - f64::from(ROULETTE_MAX_SURVIVAL));
    assert!(
        (mean - expected).abs() < 3.0,
        "mean {mean} rays per path, expected {expected}"
    );
    assert!(longest < 400, "a path of {longest} rays");
}

#[test]
fn a_root_found_under_a_bound_has_the_surface_of_the_unbounded_test_for_every_shape() {
    // A walk keeps of each test only its root under the bound reached so far, and computes the
    // nearest's surface from that root alone (`primitive_surface`). That surface must be the
    // one the test without a bound computes, bit for bit, for every shape kind, placed or not,
    // at several scales and distances from the origin; and a bound at or below the nearest
    // root must leave no root.
    use raytracer::cpu::intersect::{primitive_root, primitive_surface};
    let mut state = 0x2545_f491_u32;
    let mut next = move || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (state >> 8) as f32 / (1u32 << 24) as f32
    };
    for (scale, offset) in [(0.01, 0.0), (1.0, 0.0), (1.0, 3.0e3), (500.0, 4.0e4)] {
        let c = Vec3::new(offset, 0.5 * offset, -offset);
        let v = |x: f32, y: f32, z: f32| c + scale * Vec3::new(x, y, z);
        let shapes = [
            Shape::Sphere {
                center: c,
                radius: scale,
            },
            Shape::Plane {
                axis: Axis::Y,
                position: c.y,
            },
            Shape::Cylinder {
                center: c,
                radius: scale,
            },
            Shape::LimitedCylinder {
                center: c,
                radius: scale,
                height: 2.0 * scale,
            },
            Shape::Cone {
                center: c,
                radius: scale,
                height: 1.5 * scale,
            },
            Shape::LimitedCone {
                center: c,
                radius: scale,
                height: 1.5 * scale,
            },
            Shape::Cuboid {
                min: v(-1.0, -0.5, -0.7),
                max: v(1.0, 0.5, 0.7),
            },
            Shape::Rect {
                normal: Axis::Z,
                u0: c.x - scale,
                u1: c.x + scale,
                v0: c.y - scale,
                v1: c.y + scale,
                k: c.z,
            },
            Shape::Triangle {
                a: v(-1.0, -1.0, 0.2),
                b: v(1.0, -0.5, -0.3),
                c: v(0.0, 1.0, 0.1),
            },
        ];
        let turn = [
            Transform::Translate(-c),
            Transform::Rotate(Vec3::new(30.0, 50.0, 10.0)),
            Transform::Translate(c),
        ];
        let mut objects: Vec<Object> = shapes.iter().map(|s| object(s.clone(), 0)).collect();
        objects.extend(shapes.iter().map(|s| placed(s.clone(), 0, &turn)));
        let cam = camera(c + Vec3::Z * scale * 10.0, c, Vec3::Y, 40.0, 1, 1);
        let buffers = flatten(&scene(cam, objects, vec![lambertian(0.5)], no_lights(0.0))).unwrap();
        let mut hits = vec![0u32; buffers.header.primitive_count as usize];
        for _ in 0..500 {
            let origin = v(next() * 8.0 - 4.0, next() * 8.0 - 4.0, next() * 8.0 - 4.0);
            // Toward a point among the shapes, so that most rays meet most of them.
            let aim = v(next() * 2.0 - 1.0, next() * 2.0 - 1.0, next() * 2.0 - 1.0);
            let ray = Ray {
                origin,
                direction: (aim - origin).normalize(),
                time: 0.0,
            };
            for i in 0..buffers.header.primitive_count {
                let unbounded = intersect_primitive(&buffers, i, &ray, T_FAR);
                let prim = &buffers.primitives[i as usize];
                let near = unbounded.map_or(T_FAR, |h| h.t);
                for bound in [T_FAR, near * 1.5, near.next_up(), near, near * 0.5] {
                    let root = primitive_root(&buffers, i, &ray, bound, false);
                    match unbounded {
                        Some(h) if h.t < bound => {
                            let root = root.unwrap_or_else(|| panic!("{i} {bound} {ray:?}"));
                            assert_eq!(root.t, h.t, "primitive {i}, bound {bound}, {ray:?}");
                            let surface = primitive_surface(&buffers, prim, &ray, root);
                            assert_eq!(surface, Some(h), "primitive {i}, bound {bound}, {ray:?}");
                        }
                        _ => assert_eq!(root, None, "primitive {i}, bound {bound}, {ray:?}"),
                    }
                }
                hits[i as usize] += unbounded.is_some() as u32;
            }
        }
        // Every shape, placed or not, is met by a good share of the rays.
        assert!(hits.iter().all(|&n| n >= 100), "scale {scale}: {hits:?}");
    }
}
