//! Participating media on the CPU reference against closed forms, at sizes 1e-3 to 1e5 near
//! the origin and far from it (`support/media.rs` describes the scenes): the transmittance of
//! absorbing and scattering slabs, one or two of them (a shadow ray leaving a medium and
//! entering it again), a furnace of lossless media of several optical thicknesses, and the
//! loader's medium keys. The GPU twin of each scene is checked in `tests/gpu.rs`.

#[path = "support/media.rs"]
mod media;

use raytracer::config::MemoryResolver;
use raytracer::cpu::trace_sample;
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::scene::{self, Material, Scene, Texture};

/// Every sample's radiance (the mean of its channels, which are equal here) over every pixel.
fn samples(scene: &Scene) -> (SceneBuffers, Vec<f64>) {
    let buffers = flatten(scene).expect("the scene lays out");
    let h = &buffers.header;
    let mut out = Vec::new();
    for py in 0..h.height {
        for px in 0..h.width {
            for s in 0..h.samples {
                let r = trace_sample(&buffers, px, py, s).radiance;
                assert!(r.is_finite() && r.min_element() >= 0.0, "{r}");
                out.push(f64::from(r.x + r.y + r.z) / 3.0);
            }
        }
    }
    (buffers, out)
}

/// The mean of `xs` and its standard error.
fn mean_se(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

#[test]
fn an_absorbing_slab_transmits_exp_minus_sigma_d_at_every_scale() {
    // Each sample is the background or 0: a Bernoulli estimate of L·e^{-τ}. 4096 samples give
    // a standard error of L·sqrt(p(1-p)/4096) ≤ 0.0055; the test allows 4 of them, and the
    // mean must also be within 4 standard errors of the closed form, not of a neighbour
    // (e^{-τ} for τ = 0.5, 1, 2 are 0.61, 0.37, 0.14).
    for size in media::SIZES {
        for far in [false, true] {
            for tau in [0.5f32, 1.0, 2.0] {
                let (scene, expected) = media::absorbing_slab(size, far, tau, 8, 64);
                let (_, xs) = samples(&scene);
                let (mean, se) = mean_se(&xs);
                let p = expected / f64::from(media::BACKGROUND);
                let binomial =
                    f64::from(media::BACKGROUND) * (p * (1.0 - p) / xs.len() as f64).sqrt();
                assert!(
                    (mean - expected).abs() <= 4.0 * binomial,
                    "size {size:e} far {far} τ {tau}: mean {mean} ± {se}, closed form {expected}"
                );
                assert!(xs
                    .iter()
                    .all(|&x| x == 0.0 || (x - f64::from(media::BACKGROUND)).abs() < 1e-6));
            }
        }
    }
}

/// The lit-floor cases: (name, slabs as (height, τ) in sizes).
fn floor_cases() -> Vec<(&'static str, Vec<(f32, f32)>)> {
    vec![
        ("no slab", vec![]),
        ("one slab of τ 0.7", vec![(2.0, 0.7)]),
        (
            "two slabs of τ 0.4 and 1.1 with a gap",
            vec![(1.5, 0.4), (3.5, 1.1)],
        ),
    ]
}

/// Asserts every sample of the lit floor equals its closed form within `rel`.
fn assert_floor(name: &str, scene: &Scene, expected: f64, rel: f64) {
    let (_, xs) = samples(scene);
    let worst = xs
        .iter()
        .map(|x| (x - expected).abs() / expected)
        .fold(0.0f64, f64::max);
    assert!(
        worst <= rel,
        "{name}: a sample is off by {worst:e} relative (closed form {expected})"
    );
}

#[test]
fn shadow_rays_through_slabs_carry_their_unscattered_transmittance_exactly() {
    // Deterministic: the direct light of a directional light is the only light, so every sample
    // is the closed form up to f32 rounding, for absorbing (albedo 0) and scattering (albedo
    // 0.9) slabs alike. The closed form takes each slab's thickness as its f32 faces hold it
    // (far from the origin a slab of 1e-3 is a few thousand rounding units thick); then every
    // sample of every case is within 1.2e-7 relative (observed), and 4e-7 is asked.
    for size in media::SIZES {
        for far in [false, true] {
            for (what, slabs) in floor_cases() {
                for albedo in [0.0f32, 0.9] {
                    let (scene, expected) = media::lit_floor(size, far, &slabs, albedo, 4);
                    let name = format!("{what} of albedo {albedo}, size {size:e}, far {far}");
                    assert_floor(&name, &scene, expected, 4e-7);
                }
            }
        }
    }
}

#[test]
fn a_lossless_medium_in_an_index_matched_sphere_vanishes_in_a_furnace() {
    // Every path carries the background out, whatever it scattered on the way, so the mean is
    // the background: within 4 standard errors (each case 4096 samples; roulette makes the
    // samples differ, a standard error of about 0.4% of the background), at optical radii from
    // thin (0.2) to thick (3: ~10 interactions a path), isotropic and forward-scattering, at
    // every size near and far.
    for size in media::SIZES {
        for far in [false, true] {
            for (tau, g) in [(0.2f32, 0.0f32), (1.0, 0.0), (3.0, 0.0), (1.0, 0.6)] {
                let scene = media::furnace(size, far, tau, g, 8, 64);
                let (_, xs) = samples(&scene);
                let (mean, se) = mean_se(&xs);
                let l = f64::from(media::BACKGROUND);
                eprintln!(
                    "furnace {size:e} far {far} τ {tau} g {g}: z {:+.2}",
                    (mean - l) / se
                );
                assert!(
                    (mean - l).abs() <= 4.0 * se && se < 0.02 * l,
                    "size {size:e} far {far} τ {tau} g {g}: mean {mean} ± {se}, background {l}"
                );
            }
        }
    }
}

const CAMERA: &str = "camera : { look_from = { x = 0; y = 0; z = -5; }; \
                      look_at = { x = 0; y = 0; z = 0; }; up = { x = 0; y = 1; z = 0; }; };\n";

fn load(text: &str) -> scene::LoadedScene {
    scene::load_str("test.cfg", text, &MemoryResolver::new()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_medium_keys_load_with_their_defaults_and_boundaries() {
    let loaded = load(&format!(
        "{CAMERA}primitives : {{ \
         spheres = ( {{ x = 0; y = 0; z = 0; r = 1; medium = {{ density = 0.25; }}; }}, \
                     {{ x = 3; y = 0; z = 0; r = 1; material = {{ name = \"Dielectric\"; refIdx = 1.5; }}; \
                        medium = {{ density = 2; color = {{ r = 0.2; g = 0.4; b = 0.9; }}; g = -0.3; }}; }} ); }};\n\
         lights : {{ ambient = 1.0; fog = {{ density = 0.001; g = 0.5; }}; }};\n"
    ));
    let s = &loaded.scene;
    let m = |i: usize| s.materials[s.objects[i].material.0 as usize].clone();
    assert_eq!(
        m(0),
        Material::MediumBoundary {
            ref_idx: None,
            medium: media::medium(0.25, 1.0)
        }
    );
    let Material::MediumBoundary {
        ref_idx: Some(ior),
        medium,
    } = m(1)
    else {
        panic!(
            "a Dielectric with a medium is glass filled with it: {:?}",
            m(1)
        );
    };
    assert_eq!((ior, medium.density, medium.g), (1.5, 2.0, -0.3));
    let Texture::Solid(albedo) = medium.albedo else {
        panic!("a colour is a solid albedo: {:?}", medium.albedo);
    };
    assert!(
        (albedo - glam::Vec3::new(0.2, 0.4, 0.9))
            .abs()
            .max_element()
            < 1e-6
    );
    let fog = s.lights.fog.clone().expect("the fog");
    assert_eq!(
        (fog.density, fog.albedo, fog.g),
        (0.001, Texture::Solid(glam::Vec3::ONE), 0.5)
    );
    // Laid out: the boundaries' records point at medium records after the surface materials,
    // and the header at the fog's.
    let b = flatten(s).unwrap();
    let records = &b.materials;
    let first = &records[s.objects[0].material.0 as usize];
    assert_eq!(first.kind, raytracer::layout::MATERIAL_INTERFACE);
    let inside = &records[first.medium as usize];
    assert_eq!(
        (inside.kind, inside.param),
        (raytracer::layout::MATERIAL_MEDIUM, 0.25)
    );
    let glass = &records[s.objects[1].material.0 as usize];
    assert_eq!(
        (glass.kind, glass.param),
        (raytracer::layout::MATERIAL_DIELECTRIC, 1.5)
    );
    assert_eq!(records[glass.medium as usize].g, -0.3);
    assert_eq!(records[b.header.fog as usize].param, 0.001);
    assert_eq!(b.header.media, 3);
}

#[test]
fn a_medium_takes_a_world_space_texture_as_its_albedo() {
    let loaded = load(&format!(
        "{CAMERA}primitives : {{ \
         spheres = ( {{ x = 0; y = 0; z = 0; r = 1; medium = {{ density = 0.5; \
                        texture = {{ name = \"noise\"; scale = 4.0; }}; }}; }}, \
                     {{ x = 3; y = 0; z = 0; r = 1; medium = {{ density = 0.5; \
                        texture = {{ name = \"checker\"; even = {{ r = 0.9; g = 0.9; b = 0.9; }}; odd = {{ r = 0.1; g = 0.1; b = 0.1; }}; scale = 0.5; }}; }}; }} ); }};\n\
         lights : {{ ambient = 1.0; }};\n"
    ));
    let s = &loaded.scene;
    let albedo = |i: usize| match &s.materials[s.objects[i].material.0 as usize] {
        Material::MediumBoundary { medium, .. } => medium.albedo.clone(),
        other => panic!("a boundary: {other:?}"),
    };
    assert_eq!(
        albedo(0),
        Texture::Noise {
            color: glam::Vec3::ONE,
            scale: 4.0,
            pattern: scene::NoisePattern::Marble,
        }
    );
    assert!(matches!(albedo(1), Texture::Checker { scale: 0.5, .. }));
    // Laid out: the medium records carry the texture (the noise linked to its tables), and a
    // point in the medium reads it as a surface would.
    let b = flatten(s).unwrap();
    let record =
        |i: usize| b.materials[b.materials[s.objects[i].material.0 as usize].medium as usize];
    let (noise, checker) = (record(0), record(1));
    assert_eq!(
        (noise.kind, noise.texture, noise.scale, noise.param),
        (
            raytracer::layout::MATERIAL_MEDIUM,
            raytracer::layout::TEXTURE_NOISE,
            4.0,
            0.5
        )
    );
    assert_eq!(checker.texture, raytracer::layout::TEXTURE_CHECKER);
    let at = |m: &raytracer::layout::MaterialRecord, p: glam::Vec3| {
        raytracer::cpu::texture::texture_value(&b, m, p, glam::Vec2::ZERO)
    };
    assert_eq!(
        at(&checker, glam::Vec3::splat(0.25)),
        glam::Vec3::splat(0.9)
    );
    assert_eq!(
        at(&checker, glam::Vec3::new(0.75, 0.25, 0.25)),
        glam::Vec3::splat(0.1)
    );
    let marble = at(&noise, glam::Vec3::new(0.1, 0.2, 0.3));
    assert!(
        marble.min_element() >= 0.0 && marble.max_element() <= 1.0,
        "{marble}"
    );
}
