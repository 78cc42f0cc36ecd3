//! Texture coordinates of every primitive kind: known object-space points give the (u, v) that
//! docs/scene-format.md ("Texture coordinates") states, for the shape placed at several scales
//! and positions by its transform (near and far from the origin, 1e-3 to 1e5).

use glam::{Vec2, Vec3};
use raytracer::config::MemoryResolver;
use raytracer::cpu::intersect::closest_hit;
use raytracer::cpu::ray::{Ray, T_FAR};

/// The placements: (scale, translation).
const PLACEMENTS: [(f32, Vec3); 5] = [
    (1.0, Vec3::ZERO),
    (1e-3, Vec3::new(2e-3, -1e-3, 5e-4)),
    (1e-3, Vec3::new(3.0, 1.0, -2.0)),
    (1e5, Vec3::new(1e5, -3e5, 2e5)),
    (2.0, Vec3::new(-1e4, 2e3, 1e4)),
];

/// The texture coordinates where the ray from `from` along `dir` (object space of the entry of
/// list `list`) meets the entry placed by (scale, shift).
fn uv_at(list: &str, entry: &str, from: Vec3, dir: Vec3, scale: f32, shift: Vec3) -> Vec2 {
    let text = format!(
        "camera = {{ look_from = {{ x = 0.0; y = 0.0; z = -5.0; }}; look_at = {{ x = 0.0; y = 0.0; z = 0.0; }};
           up = {{ x = 0.0; y = 1.0; z = 0.0; }}; }};
         primitives = {{ {list} = ( {{ {entry}
           material = {{ name = \"Lambertian\"; texture = {{ name = \"checker\"; space = \"uv\";
             even = {{ r = 1.0; g = 1.0; b = 1.0; }}; odd = {{ r = 0.0; g = 0.0; b = 0.0; }}; }}; }};
           transform = {{ scale = {scale:e}; translate = {{ x = {:e}; y = {:e}; z = {:e}; }}; }}; }} ); }};",
        shift.x, shift.y, shift.z
    );
    let loaded = raytracer::scene::load_str("uv.cfg", &text, &MemoryResolver::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let buffers = raytracer::layout::flatten(&loaded.scene).unwrap();
    let ray = Ray {
        origin: from * scale + shift,
        direction: dir / dir.length(),
        time: 0.0,
    };
    closest_hit(&buffers, &ray, T_FAR)
        .unwrap_or_else(|| panic!("{list}: the ray misses at scale {scale}, shift {shift}"))
        .uv
}

/// Asserts every placement of the entry gives `want` at the point the ray meets, within the
/// rounding of taking the world hit back to object space: f32's unit roundoff times the
/// distance from the origin in units of the shape, times 8, plus the 1e-6 of the angles.
fn check(list: &str, entry: &str, cases: &[(Vec3, Vec3, Vec2)]) {
    for &(scale, shift) in &PLACEMENTS {
        let tol = 8.0 * 6e-8 * (1.0 + shift.abs().max_element() / scale) + 1e-6;
        for &(from, dir, want) in cases {
            let uv = uv_at(list, entry, from, dir, scale, shift);
            assert!(
                (uv - want).abs().max_element() <= tol,
                "{list} from {from} along {dir} at scale {scale}, shift {shift}: uv {uv}, want \
                 {want} within {tol:e}"
            );
        }
    }
}

#[test]
fn a_sphere_maps_as_the_books_get_sphere_uv() {
    // (1, 0, 0) → (0.5, 0.5); (0, 0, 1) → (0.25, 0.5); (0, 0, -1) → (0.75, 0.5); the point
    // (0.6, -0.8, 0) lies θ = atan2(0.6, 0.8) from the south pole.
    let theta = 0.6f32.atan2(0.8) / std::f32::consts::PI;
    check(
        "spheres",
        "x = 0.0; y = 0.0; z = 0.0; r = 1.0;",
        &[
            (Vec3::new(3.0, 0.0, 0.0), -Vec3::X, Vec2::new(0.5, 0.5)),
            (Vec3::new(0.0, 0.0, 3.0), -Vec3::Z, Vec2::new(0.25, 0.5)),
            (Vec3::new(0.0, 0.0, -3.0), Vec3::Z, Vec2::new(0.75, 0.5)),
            (
                Vec3::new(1.8, -2.4, 0.0),
                Vec3::new(-0.6, 0.8, 0.0),
                Vec2::new(0.5, theta),
            ),
        ],
    );
}

#[test]
fn rectangles_and_cuboid_faces_run_from_0_to_1_over_their_extent() {
    check(
        "XYrectangles",
        "x0 = 0.0; x1 = 2.0; y0 = 1.0; y1 = 3.0; k = 0.5;",
        &[(Vec3::new(0.5, 2.5, 2.0), -Vec3::Z, Vec2::new(0.25, 0.75))],
    );
    check(
        "XZrectangles",
        "x0 = -1.0; x1 = 1.0; z0 = 0.0; z1 = 4.0; k = 0.0;",
        &[(Vec3::new(0.5, 1.0, 1.0), -Vec3::Y, Vec2::new(0.75, 0.25))],
    );
    check(
        "cubes",
        "p0 = { x = -1.0; y = -1.0; z = -1.0; }; p1 = { x = 1.0; y = 2.0; z = 3.0; };",
        &[
            // +X face: (y, z) over the box's extent.
            (Vec3::new(3.0, 0.5, 0.0), -Vec3::X, Vec2::new(0.5, 0.25)),
            // -Z face: (x, y).
            (
                Vec3::new(0.5, 0.0, -4.0),
                Vec3::Z,
                Vec2::new(0.75, 1.0 / 3.0),
            ),
            // +Y face: (x, z).
            (Vec3::new(0.0, 5.0, 2.0), -Vec3::Y, Vec2::new(0.5, 0.75)),
        ],
    );
}

#[test]
fn a_plane_tiles_its_coordinates_by_the_unit_tile() {
    check(
        "planes",
        "axis = \"Y\"; position = 0.0;",
        &[
            (Vec3::new(2.3, 1.0, -0.4), -Vec3::Y, Vec2::new(0.3, 0.6)),
            (Vec3::new(-0.25, 1.0, 0.5), -Vec3::Y, Vec2::new(0.75, 0.5)),
        ],
    );
}

#[test]
fn cylinders_and_cones_wrap_around_their_axis_and_map_their_caps() {
    let tau = 2.0 * std::f32::consts::PI;
    check(
        "cylinders",
        "x = 0.0; y = 0.0; z = 0.0; r = 1.0;",
        &[(
            Vec3::new(0.0, 0.5, 3.0),
            -Vec3::Z,
            Vec2::new(0.25, 0.5 / tau),
        )],
    );
    check(
        "limitedCylinders",
        "x = 0.0; y = -1.0; z = 0.0; r = 1.0; height = 2.0;",
        &[
            (Vec3::new(3.0, 0.0, 0.0), -Vec3::X, Vec2::new(0.5, 0.5)),
            (Vec3::new(0.5, 3.0, -0.5), -Vec3::Y, Vec2::new(0.75, 0.25)),
        ],
    );
    check(
        "cones",
        "x = 0.0; y = 0.0; z = 0.0; r = 1.0; height = 2.0;",
        &[(Vec3::new(0.0, 1.0, 3.0), -Vec3::Z, Vec2::new(0.25, 0.5))],
    );
    check(
        "limitedCones",
        "x = 0.0; y = 0.0; z = 0.0; r = 1.0; height = 2.0;",
        &[
            (Vec3::new(0.0, 0.5, -3.0), Vec3::Z, Vec2::new(0.75, 0.25)),
            (Vec3::new(0.2, -2.0, 0.4), Vec3::Y, Vec2::new(0.6, 0.7)),
        ],
    );
}

#[test]
fn a_triangle_maps_by_its_barycentrics() {
    check(
        "triangles",
        "pa = { x = 0.0; y = 0.0; z = 0.0; }; pb = { x = 2.0; y = 0.0; z = 0.0; };
         pc = { x = 0.0; y = 2.0; z = 0.0; };",
        &[
            (Vec3::new(0.5, 0.5, -1.0), Vec3::Z, Vec2::new(0.25, 0.25)),
            (Vec3::new(1.0, 0.2, 1.0), -Vec3::Z, Vec2::new(0.5, 0.1)),
        ],
    );
}
