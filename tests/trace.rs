//! The path tracer's proofs: its WGSL twin validates with naga, and the CPU reference meets
//! closed forms (furnaces, direct lighting, known hits, BVH against brute force, MIS against
//! BSDF sampling alone). Scenes are built by hand as `scene::Scene` values.

use std::path::Path;

/// The path tracer's WGSL files, with the records and bindings they read: everything a shader
/// calling `trace_sample` needs besides its entry point.
const TRACER_SHADERS: &[&str] = &[
    "types",
    "bindings",
    "rng",
    "camera",
    "shapes",
    "bvh",
    "materials",
    "lights",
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
    // The entry point's contract: trace_sample(px: u32, py: u32, sample: u32) -> vec3<f32>.
    let f = module
        .functions
        .iter()
        .map(|(_, f)| f)
        .find(|f| f.name.as_deref() == Some("trace_sample"))
        .expect("shaders define trace_sample");
    assert_eq!(f.arguments.len(), 3);
    for a in &f.arguments {
        assert!(matches!(
            module.types[a.ty].inner,
            naga::TypeInner::Scalar(naga::Scalar::U32)
        ));
    }
    let result = module.types[f.result.as_ref().expect("trace_sample returns").ty]
        .inner
        .clone();
    assert!(matches!(
        result,
        naga::TypeInner::Vector {
            size: naga::VectorSize::Tri,
            scalar: naga::Scalar::F32
        }
    ));
    if let Err(e) = parse_and_validate(&source) {
        panic!("{e}");
    }
}

use glam::Vec3;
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

#[test]
fn convex_objects_that_conserve_energy_vanish_under_uniform_ambient_light() {
    // Under a uniform background L, a convex object that scatters every ray without loss
    // (white Lambertian, white perfect mirror, clear glass) sends back exactly L whatever
    // direction the ray leaves in: each path escapes with throughput 1. So every sample, not
    // just the mean, is L; a path that re-hit its own surface through a poor offset, or lost
    // energy, would show. Glass paths are cut at depth 64, which none reaches: a ray inside a
    // sphere meets the surface at its entry angle every time (reflecting with the Fresnel R, and
    // R^64 is nothing), and one inside a box reflects totally off the faces beside its entry
    // face and leaves through the opposite one, or back through its entry face, at its entry
    // angle.
    let ambient = 0.7f32;
    let materials = [
        lambertian(1.0),
        Material::Metal {
            albedo: grey(1.0),
            fuzz: 0.0,
        },
        Material::Dielectric { ref_idx: 1.5 },
    ];
    // Each shape with its transform, the point the camera looks at and the camera's distance:
    // the last two test the offset at large and small magnitudes.
    let shapes = [
        (
            Shape::Sphere {
                center: Vec3::new(0.3, -0.2, 0.1),
                radius: 1.0,
            },
            vec![],
            Vec3::ZERO,
            1.0,
        ),
        (
            Shape::Cuboid {
                min: Vec3::splat(-1.0),
                max: Vec3::splat(1.0),
            },
            vec![Transform::Rotate(Vec3::new(20.0, 30.0, 0.0))],
            Vec3::ZERO,
            1.0,
        ),
        (
            Shape::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            vec![
                Transform::Scale(Vec3::new(1.5, 1.0, 0.7)),
                Transform::Translate(Vec3::new(100.0, 0.0, 0.0)),
            ],
            Vec3::new(100.0, 0.0, 0.0),
            1.0,
        ),
        (
            Shape::Sphere {
                center: Vec3::new(1e4, -3e3, 5e3),
                radius: 1000.0,
            },
            vec![],
            Vec3::new(1e4, -3e3, 5e3),
            1000.0,
        ),
        (
            Shape::Sphere {
                center: Vec3::new(0.5, 0.5, 0.5),
                radius: 1e-3,
            },
            vec![],
            Vec3::new(0.5, 0.5, 0.5),
            1e-3,
        ),
    ];
    for (mi, material) in materials.iter().enumerate() {
        for (si, (shape, ops, at, size)) in shapes.iter().enumerate() {
            let eye = *at + Vec3::new(0.0, 0.5, -4.0) * *size;
            let cam = camera(eye, *at, Vec3::Y, 40.0, 12, 4);
            let objects = vec![placed(shape.clone(), 0, ops)];
            let s = scene(cam, objects, vec![material.clone()], no_lights(ambient));
            let buffers = flatten(&s).unwrap();
            let h = &buffers.header;
            for py in 0..h.height {
                for px in 0..h.width {
                    for i in 0..h.samples {
                        let r = trace_sample(&buffers, px, py, i).radiance;
                        assert!(
                            (r - Vec3::splat(ambient)).abs().max_element() < 1e-4,
                            "material {mi}, shape {si}, pixel ({px}, {py}) sample {i}: {r}"
                        );
                    }
                }
            }
        }
    }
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

/// A Lambertian floor (y = 0) of albedo 0.5 seen at its origin through a narrow camera from
/// the side (so nothing above the floor hides it), with `emitters` added.
fn lit_floor(
    emitters: Vec<Object>,
    materials_after: Vec<Material>,
    lights: Lights,
    spp: u32,
) -> Scene {
    let cam = camera(Vec3::new(4.0, 1.0, 0.3), Vec3::ZERO, Vec3::Y, 0.2, 4, spp);
    let mut objects = vec![object(
        Shape::Plane {
            axis: Axis::Y,
            position: 0.0,
        },
        0,
    )];
    objects.extend(emitters);
    let mut materials = vec![lambertian(0.5)];
    materials.extend(materials_after);
    scene(cam, objects, materials, lights)
}

/// Irradiance at a point on the axis of a parallel square emitter of half side s at height h,
/// radiance Le: four times the corner form factor of a rectangle (Howell's catalogue, C-11):
/// E = 4·Le·(A / √(1 + A²))·atan(A / √(1 + A²)) with A = s / h; as A → ∞ it tends to π·Le.
fn square_irradiance(le: f64, s: f64, h: f64) -> f64 {
    let a = s / h;
    let k = a / (1.0 + a * a).sqrt();
    4.0 * le * k * k.atan()
}

fn no_energy() -> Lights {
    no_lights(0.0)
}

#[test]
fn floor_under_a_point_light_has_radiance_albedo_over_pi_times_irradiance() {
    // A point light of intensity I at height h above the seen point: E = I / h², and a
    // Lambertian floor of albedo a returns L = a/π·E. The point light is sampled exactly (a
    // delta), so only the pixel's footprint (a 0.2° view, cos³ of a milliradian) departs from
    // the point formula.
    let (i, h) = (3.0f32, 2.0f32);
    let lights = Lights {
        points: vec![PointLight {
            position: Vec3::new(0.0, h, 0.0),
            radius: 0.0,
            intensity: Vec3::splat(i),
        }],
        ..Lights::default()
    };
    let s = lit_floor(vec![], vec![], lights, 4);
    let buffers = flatten(&s).unwrap();
    let expected = 0.5 / std::f64::consts::PI * (i / (h * h)) as f64;
    assert_close("point light", red_stats(&buffers), expected, 4.0, 1e-3);
    // Every path casts three rays: the camera ray, the shadow ray, and the bounce that
    // escapes.
    for i in 0..4 {
        assert_eq!(trace_sample(&buffers, 1, 2, i).rays, 3);
    }
}

#[test]
fn floor_under_a_directional_light_has_radiance_albedo_over_pi_times_irradiance() {
    // A directional light of irradiance E arriving at 60° from the normal: E·cos 60° on the
    // floor, L = a/π·E/2.
    let e = 1.5f32;
    let lights = Lights {
        directionals: vec![DirectionalLight {
            direction: Vec3::new(3f32.sqrt() / 2.0, -0.5, 0.0),
            irradiance: Vec3::splat(e),
        }],
        ..Lights::default()
    };
    let s = lit_floor(vec![], vec![], lights, 4);
    let expected = 0.5 / std::f64::consts::PI * (e * 0.5) as f64;
    assert_close(
        "directional",
        red_stats(&flatten(&s).unwrap()),
        expected,
        4.0,
        1e-4,
    );
}

/// A square emitter of half side 1 facing down at height 2, as a flipped XZ rectangle, as two
/// triangles wound to face down, or as the bottom face of a cuboid.
fn square_emitters(form: usize) -> Vec<Object> {
    match form {
        0 => vec![placed(
            Shape::Rect {
                normal: Axis::Y,
                u0: -1.0,
                u1: 1.0,
                v0: -1.0,
                v1: 1.0,
                k: 2.0,
            },
            1,
            &[Transform::FlipFace],
        )],
        1 => {
            let p = |x: f32, z: f32| Vec3::new(x, 2.0, z);
            // (b - a) × (c - a) = (+X) × (+Z) = -Y: facing down.
            vec![
                object(
                    Shape::Triangle {
                        a: p(-1.0, -1.0),
                        b: p(1.0, -1.0),
                        c: p(1.0, 1.0),
                    },
                    1,
                ),
                object(
                    Shape::Triangle {
                        a: p(-1.0, -1.0),
                        b: p(1.0, 1.0),
                        c: p(-1.0, 1.0),
                    },
                    1,
                ),
            ]
        }
        _ => vec![object(
            Shape::Cuboid {
                min: Vec3::new(-1.0, 2.0, -1.0),
                max: Vec3::new(1.0, 3.0, 1.0),
            },
            1,
        )],
    }
}

#[test]
fn floor_under_a_square_emitter_matches_the_form_factor_closed_form() {
    // Radiance Le = 2 from a 2×2 square at height 2 (A = 1/2): L = a/π·E with E from
    // `square_irradiance`, through light sampling with MIS for each area-light kind.
    let le = 2.0f32;
    let expected = 0.5 / std::f64::consts::PI * square_irradiance(le as f64, 1.0, 2.0);
    for form in 0..3 {
        let s = lit_floor(
            square_emitters(form),
            vec![Material::DiffuseLight { emit: grey(le) }],
            no_energy(),
            256,
        );
        let buffers = flatten(&s).unwrap();
        assert!(buffers.header.light_count > 0);
        assert_close(
            &format!("square form {form}"),
            red_stats(&buffers),
            expected,
            4.0,
            2e-3,
        );
    }
}

#[test]
fn floor_under_a_sphere_emitter_matches_the_closed_form() {
    // A sphere of radius r and radiance Le, centred at height h, seen from a point whose
    // normal points at its centre: E = π·Le·(r/h)² (the projected solid angle of the cap
    // sin²α = r²/h²), so L = a·Le·(r/h)².
    let (le, r, h) = (4.0f32, 0.5f32, 2.0f32);
    let sphere = object(
        Shape::Sphere {
            center: Vec3::new(0.0, h, 0.0),
            radius: r,
        },
        1,
    );
    let s = lit_floor(
        vec![sphere],
        vec![Material::DiffuseLight { emit: grey(le) }],
        no_energy(),
        256,
    );
    let buffers = flatten(&s).unwrap();
    assert!(buffers.header.light_count > 0);
    let expected = (0.5 * le * (r / h) * (r / h)) as f64;
    assert_close("sphere light", red_stats(&buffers), expected, 4.0, 2e-3);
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
    let expected = 0.5 / std::f64::consts::PI * square_irradiance(le as f64, 1.0, 2.0);
    let s = lit_floor(
        square_emitters(0),
        vec![Material::DiffuseLight { emit: grey(le) }],
        no_energy(),
        512,
    );
    let with_mis = flatten(&s).unwrap();
    let alone = bsdf_only(with_mis.clone());
    let a = red_stats(&with_mis);
    let b = red_stats(&alone);
    assert_close("NEE + MIS", a, expected, 4.0, 2e-3);
    assert_close("BSDF alone", b, expected, 4.0, 2e-3);
    let joint = (a.1 * a.1 + b.1 * b.1).sqrt();
    assert!((a.0 - b.0).abs() <= 4.0 * joint, "{a:?} vs {b:?}");
    assert!(
        a.1 < b.1,
        "MIS standard error {} not below BSDF's {}",
        a.1,
        b.1
    );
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
    // FlipFace reverses the front normal, not the hit.
    let mut flipped = object(unit, 0);
    flipped.flip_face = true;
    check_hit(
        "flipped",
        hit_one(flipped, Vec3::new(-5.0, 0.0, 0.0), Vec3::X),
        4.0,
        Vec3::X,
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

#[test]
fn bvh_traversal_finds_the_same_closest_hit_as_brute_force() {
    // Hundreds of spheres, boxes and triangles (some transformed) plus an unbounded plane; on
    // random rays, the BVH walk and a test of every primitive must agree on the primitive and
    // the distance (whose object-space computation is the same, so exactly).
    use raytracer::cpu::bvh::traverse;
    use raytracer::cpu::rng::{path_key, random_f32};
    let key = path_key(42, 0, 0, 0);
    let mut counter = 0u32;
    let mut next = || {
        counter += 1;
        random_f32(key, counter / 32, counter % 32)
    };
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
        traverse(&buffers.bvh_nodes, &ray, T_FAR, |i, t_max| {
            if let Some(h) = intersect_primitive(&buffers, i, &ray, t_max) {
                ours = Some((i, h.t));
                return Some(h.t);
            }
            Some(t_max)
        });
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
fn a_small_far_sphere_light_is_not_shadowed_by_itself() {
    // The sphere emitter of the floor test shrunk and raised (r = 0.05 at h = 200, and
    // r/h = 2.5e-4): E = π·Le·(r/h)², so L = a·Le·(r/h)². A sampled point left a little inside
    // the sphere by rounding would block its own shadow ray and darken the floor.
    let (r, h) = (0.05f32, 200.0f32);
    let le = 1.0 / ((r / h) * (r / h));
    let sphere = object(
        Shape::Sphere {
            center: Vec3::new(0.0, h, 0.0),
            radius: r,
        },
        1,
    );
    let s = lit_floor(
        vec![sphere],
        vec![Material::DiffuseLight { emit: grey(le) }],
        no_energy(),
        64,
    );
    assert_close(
        "small far sphere",
        red_stats(&flatten(&s).unwrap()),
        0.5,
        4.0,
        2e-3,
    );
}
