//! The path tracer: one pixel sample's path from the camera, with next-event estimation at
//! every Lambertian vertex and multiple importance sampling (power heuristic) against BSDF
//! sampling for area lights and the environment, Russian roulette after three bounces, and a cut at
//! `header.max_depth` segments. The twin of `shaders/integrator.wgsl`, function for function:
//! `trace_sample` starts the path (`start_path`) and traces it segment by segment
//! (`path_segment`, `next_segment`), `bounce_colour` looks a bounce's texture up once, `emitted`
//! weighs the light a path finds by itself,
//! `direct_light` samples a light, `roulette` decides whether the path goes on, and
//! `spawn_ray` starts the next segment off the surface. In a medium (`medium`), each segment
//! first samples a free-flight distance: an interaction before the surface ahead is a vertex
//! like a surface's (`medium_vertex`), lit by `direct_light` and continued by the phase
//! function (`scatter_medium`); else the path reaches the surface as in vacuum. An
//! index-matched boundary lets the path through, changing its medium; each crossing is one
//! segment of `maxDepth`.

use super::camera::camera_ray;
use super::environment::escaped;
use super::features::{is_specular, FeatureTrack};
use super::intersect::{closest_hit, Hit};
use super::lights::{light_pdf, pick_light, sample_light, LightSample};
use super::material::{lambertian_f, scatter, Scatter};
use super::medium::{
    crossed_medium, free_flight, phase_hg, sample_hg, shadow_transmittance, start_medium,
};
use super::ray::{offset_ray_origin, spawn_ray_to, Ray, T_FAR};
use super::rng::*;
use super::sample::Sample;
use super::sampling::power_heuristic;
use super::texture::texture_value;
use crate::layout::*;
use glam::{Vec2, Vec3};

/// Bounces after which Russian roulette may end a path.
pub const ROULETTE_DEPTH: u32 = 3;

/// The highest probability with which Russian roulette lets a path go on (as Mitsuba's
/// integrators do): a path of throughput 1, as in a closed white room, still ends after about
/// 1 / (1 - 0.95) = 20 more bounces instead of running to `maxDepth`.
pub const ROULETTE_MAX_SURVIVAL: f32 = 0.95;

/// What the path has gathered so far, and what MIS needs of its previous vertex.
struct Path {
    radiance: Vec3,
    throughput: Vec3,
    /// The previous vertex was specular (or the camera): emission found now counts in full.
    specular: bool,
    /// The previous vertex's point and the solid-angle density of the direction it sampled.
    prev_point: Vec3,
    prev_pdf: f32,
    rays: u32,
    /// The medium the path travels in (a MATERIAL_MEDIUM record), or NONE.
    medium: u32,
}

/// A point where the path scatters: on a surface, or inside its medium.
struct Vertex {
    p: Vec3,
    /// The error bound of `p` (zero in a medium: the point is where the path is, exactly).
    err: Vec3,
    /// The surface's geometric and shading normals on the side the path arrived on (zero in a
    /// medium).
    normal: Vec3,
    shading: Vec3,
    /// The surface's albedo, or the medium's single-scattering albedo.
    albedo: Vec3,
    /// In a medium: its phase function's asymmetry, and the direction of travel.
    in_medium: bool,
    g: f32,
    d: Vec3,
}

/// Traces one sample of pixel (px, py) (row 0 at the top) with the absolute sample index
/// `sample`: its path started, then traced segment by segment until it ends. Deterministic in
/// its arguments and `header.seed`. The radiance is returned as traced: a NaN, infinite or
/// negative one is dropped and counted by the caller (`film::fixed`). The sample's feature
/// values (`features`) are gathered on the way. The kernel's entry point runs the same
/// segments, a lane starting its next path as soon as one ends (`shaders/render.wgsl`).
pub fn trace_sample(buffers: &SceneBuffers, px: u32, py: u32, sample: u32) -> Sample {
    let mut state = start_path(buffers, px, py, sample);
    // A path of `maxDepth` 0 (which no scene file makes) traces nothing.
    while buffers.header.max_depth > 0 && path_segment(buffers, &mut state) {}
    Sample {
        radiance: state.path.radiance,
        rays: state.path.rays,
        features: state.features.features,
    }
}

/// A path under way: the ray of its next segment, what it has gathered, the key of its random
/// numbers, the depth of its next segment and its feature values so far.
struct PathState {
    ray: Ray,
    path: Path,
    key: u32,
    depth: u32,
    features: FeatureTrack,
}

/// Starts the path of sample `sample` of pixel (px, py): its camera ray.
fn start_path(buffers: &SceneBuffers, px: u32, py: u32, sample: u32) -> PathState {
    let header = &buffers.header;
    let key = path_key(header.seed, px, py, sample);
    let ray = camera_ray(&buffers.camera, header, px, py, key);
    let path = Path {
        radiance: Vec3::ZERO,
        throughput: Vec3::ONE,
        specular: true,
        prev_point: ray.origin,
        prev_pdf: 0.0,
        rays: 0,
        medium: start_medium(buffers),
    };
    PathState {
        ray,
        path,
        key,
        depth: 0,
        features: FeatureTrack::new(),
    }
}

/// Moves the path on to its next segment, along `ray`: whether it may trace it (a path has at
/// most `max_depth` segments).
fn next_segment(state: &mut PathState, ray: Ray, max_depth: u32) -> bool {
    state.ray = ray;
    state.depth += 1;
    state.depth < max_depth
}

/// Traces the next segment of the path `state`, and returns whether the path goes on.
fn path_segment(buffers: &SceneBuffers, state: &mut PathState) -> bool {
    let header = &buffers.header;
    let path = &mut state.path;
    let features = &mut state.features;
    let ray = state.ray;
    let key = state.key;
    let depth = state.depth;
    // Counted here, when traced: the ray spawned at the last bounce never is.
    path.rays += 1;
    let found = closest_hit(buffers, &ray, T_FAR);
    let bounce = depth + 1;
    // In a medium, a free-flight distance short of the surface ahead is an interaction.
    let mut interaction = None;
    if path.medium != NONE {
        let medium = &buffers.materials[path.medium as usize];
        let t_end = found.map_or(T_FAR, |h| h.t);
        let u = random_f32(key, bounce, DIM_MEDIUM_DISTANCE);
        interaction = free_flight(medium.param, t_end, u);
    }
    let colour = bounce_colour(buffers, interaction, path.medium, &ray, found.as_ref());
    let (vertex, surface) = match interaction {
        Some(s) => (medium_vertex(buffers, path.medium, &ray, s, colour), None),
        None => {
            let Some(hit) = found else {
                let (seen, weighted) =
                    escaped(buffers, ray.direction, path.specular, path.prev_pdf);
                path.radiance += path.throughput * weighted;
                features.miss(seen);
                if depth == 0 {
                    features.emitted(seen);
                }
                return false;
            };
            let material = &buffers.materials[hit.material as usize];
            if material.kind == MATERIAL_INTERFACE {
                // Straight through, into the medium on the other side; nothing else changes.
                path.medium = crossed_medium(buffers, material, hit.front);
                let next = spawn_ray(&hit, ray.direction, ray.time);
                return next_segment(state, next, header.max_depth);
            }
            if depth == 0 {
                features.first_hit(&buffers.camera, ray.direction, hit.t);
            }
            if material.kind == MATERIAL_DIFFUSE_LIGHT {
                // Emitters do not scatter; seen from behind, one is black.
                let (emission, weight) = emitted(buffers, path, &hit, ray.time, colour);
                path.radiance += path.throughput * emission * weight;
                features.surface(emission, (hit.normal, hit.shading_normal), ray.direction);
                if depth == 0 {
                    features.emitted(emission);
                }
                return false;
            }
            let albedo = colour;
            if !is_specular(material) {
                features.surface(albedo, (hit.normal, hit.shading_normal), ray.direction);
            }
            (surface_vertex(&hit, albedo), Some((hit, material)))
        }
    };
    // Light sampling, only where the path may still continue, so that both strategies cover
    // the same path lengths.
    let lit = surface.is_none_or(|(_, m)| m.kind == MATERIAL_LAMBERTIAN);
    if lit && header.light_count > 0 && bounce < header.max_depth {
        let (light, rays) = direct_light(buffers, &vertex, path.medium, ray.time, key, bounce);
        path.radiance += path.throughput * light;
        path.rays += rays;
    }
    let sampled = match surface {
        None => Some(scatter_medium(&vertex, key, bounce)),
        Some((hit, material)) => scatter(
            material,
            vertex.albedo,
            ray.direction,
            (hit.normal, hit.shading_normal),
            hit.front,
            key,
            bounce,
        ),
    };
    let Some(s) = sampled else {
        return false;
    };
    path.throughput *= s.attenuation;
    match surface {
        // An absorbing medium (albedo 0) ends the path.
        None if path.throughput.max_element() <= 0.0 => return false,
        None => {}
        Some((hit, material)) => {
            // A refraction (leaving on the other side) crosses into the medium there.
            if header.media != 0
                && material.kind == MATERIAL_DIELECTRIC
                && (s.direction.dot(hit.normal) < 0.0) == hit.front
            {
                path.medium = crossed_medium(buffers, material, hit.front);
            }
            if is_specular(material) {
                features.through(s.attenuation);
            }
        }
    }
    path.specular = s.specular;
    path.prev_point = vertex.p;
    path.prev_pdf = s.pdf;
    if depth >= ROULETTE_DEPTH {
        let survival = roulette(path.throughput, key, bounce);
        if survival == 0.0 {
            return false;
        }
        path.throughput /= survival;
    }
    let next = match surface {
        // From the point in the medium itself: there is no surface to leave.
        None => Ray {
            origin: vertex.p,
            direction: s.direction,
            time: ray.time,
        },
        Some((hit, _)) => spawn_ray(&hit, s.direction, ray.time),
    };
    next_segment(state, next, header.max_depth)
}

/// The vertex of a surface hit with `albedo`: its normals on the side the path arrived on.
fn surface_vertex(hit: &Hit, albedo: Vec3) -> Vertex {
    let (normal, shading) = if hit.front {
        (hit.normal, hit.shading_normal)
    } else {
        (-hit.normal, -hit.shading_normal)
    };
    Vertex {
        p: hit.p,
        err: hit.err,
        normal,
        shading,
        albedo,
        in_medium: false,
        g: 0.0,
        d: Vec3::ZERO,
    }
}

/// The one texture lookup of a bounce (the kernel's software adapters run every inlined copy,
/// so there is one): at an interaction at distance `s` along `ray` in the medium `medium`, the
/// medium's albedo (a world-space texture: a medium has no texture coordinates); else at the
/// surface `hit` the emitter's emission, or the albedo (1 without a texture); else 1.
fn bounce_colour(
    buffers: &SceneBuffers,
    interaction: Option<f32>,
    medium: u32,
    ray: &Ray,
    hit: Option<&Hit>,
) -> Vec3 {
    let (texture, p, uv) = match (interaction, hit) {
        (Some(s), _) => (&buffers.materials[medium as usize], ray.at(s), Vec2::ZERO),
        (None, Some(hit)) => (&buffers.materials[hit.material as usize], hit.p, hit.uv),
        (None, None) => return Vec3::ONE,
    };
    let looks =
        interaction.is_some() || texture.texture != NONE || texture.kind == MATERIAL_DIFFUSE_LIGHT;
    if !looks {
        return Vec3::ONE;
    }
    texture_value(buffers, texture, p, uv)
}

/// The vertex of an interaction of `ray` at distance `s` in the medium `medium`, of albedo
/// `albedo` (`bounce_colour`).
fn medium_vertex(buffers: &SceneBuffers, medium: u32, ray: &Ray, s: f32, albedo: Vec3) -> Vertex {
    let record = &buffers.materials[medium as usize];
    Vertex {
        p: ray.at(s),
        err: Vec3::ZERO,
        normal: Vec3::ZERO,
        shading: Vec3::ZERO,
        albedo,
        in_medium: true,
        g: record.g,
        d: ray.direction,
    }
}

/// Scattering at an interaction in a medium: a direction drawn from the phase function, with
/// the weight of the medium's albedo σ_s / σ_t (the free-flight distance's density cancels the
/// transmittance to it, and the phase function its own sampling density).
fn scatter_medium(vertex: &Vertex, key: u32, bounce: u32) -> Scatter {
    let (direction, pdf) = sample_hg(
        vertex.g,
        vertex.d,
        random_f32(key, bounce, DIM_MEDIUM_PHASE_U),
        random_f32(key, bounce, DIM_MEDIUM_PHASE_V),
    );
    Scatter {
        direction,
        attenuation: vertex.albedo,
        pdf,
        specular: false,
    }
}

/// The radiance a path finds when it hits an emitter by itself, and its weight against light
/// sampling: an emitter emits from its front side only (its shape's outer side, or the inner
/// one with `FLAG_FLIP_FACE`), in full after a specular vertex or when it is not in the light
/// table, else with the power heuristic weight of the BSDF's density against the light's (the
/// light taken where it is at the path's `time`). `emission` is the emitter's texture there
/// (`bounce_colour`).
fn emitted(
    buffers: &SceneBuffers,
    path: &Path,
    hit: &Hit,
    time: f32,
    emission: Vec3,
) -> (Vec3, f32) {
    let prim = &buffers.primitives[hit.primitive as usize];
    if hit.front == (prim.kind & FLAG_FLIP_FACE != 0) {
        return (Vec3::ZERO, 0.0);
    }
    if path.specular || prim.light == NONE {
        return (emission, 1.0);
    }
    let pdf = light_pdf(buffers, prim.light + hit.face, path.prev_point, hit.p, time);
    (emission, power_heuristic(path.prev_pdf, pdf))
}

/// Next-event estimation at a Lambertian vertex or an interaction in a medium: one light
/// chosen by the alias table and sampled, its shadow ray traced from the side of the surface
/// the path arrived on (from the point itself in a medium) to a point moved off the light's
/// surface (for a directional light, out to infinity), attenuated by the media it crosses in
/// `medium` and beyond. At a surface, the BSDF's cosine is the shading normal's and the light
/// must also be above the surface itself, where the shadow ray starts; in a medium the phase
/// function weighs it. One scene query either way, as the twin makes it (so that the kernel
/// inlines the query once). A moving light is sampled where it is at the path's `time`, and the
/// shadow ray travels at that time. Returns the contribution (before the path's throughput) and
/// the rays cast.
fn direct_light(
    buffers: &SceneBuffers,
    vertex: &Vertex,
    medium: u32,
    time: f32,
    key: u32,
    bounce: u32,
) -> (Vec3, u32) {
    let Some(ls) = light_sample(buffers, vertex.p, time, key, bounce) else {
        return (Vec3::ZERO, 0);
    };
    // The factor of the BSDF or phase function, and the density of sampling the direction.
    let (f, cos, scatter_pdf) = if vertex.in_medium {
        let phase = phase_hg(vertex.g, vertex.d.dot(ls.wi));
        (vertex.albedo, phase, phase)
    } else {
        let cos = ls.wi.dot(vertex.shading);
        if cos <= 0.0 || ls.wi.dot(vertex.normal) <= 0.0 {
            return (Vec3::ZERO, 0);
        }
        (
            lambertian_f(vertex.albedo),
            cos,
            cos * std::f32::consts::FRAC_1_PI,
        )
    };
    if ls.pdf <= 0.0 || ls.radiance.max_element() <= 0.0 {
        return (Vec3::ZERO, 0);
    }
    let shadow = if ls.infinite {
        Ray {
            origin: offset_ray_origin(vertex.p, vertex.err, vertex.normal, ls.wi),
            direction: ls.wi,
            time,
        }
    } else {
        spawn_ray_to(
            vertex.p,
            vertex.err,
            vertex.normal,
            ls.point,
            ls.point_err,
            ls.normal,
            time,
        )
    };
    let (tr, rays) = shadow_transmittance(buffers, shadow, &ls, medium);
    if tr <= 0.0 {
        return (Vec3::ZERO, rays);
    }
    let weight = if ls.delta {
        1.0
    } else {
        power_heuristic(ls.pdf, scatter_pdf)
    };
    (f * ls.radiance * (cos * weight / ls.pdf * tr), rays)
}

/// One light chosen by the alias table and sampled toward `x` at `time`, with the numbers of
/// `bounce`.
fn light_sample(
    buffers: &SceneBuffers,
    x: Vec3,
    time: f32,
    key: u32,
    bounce: u32,
) -> Option<LightSample> {
    let index = pick_light(
        &buffers.lights,
        buffers.header.light_count,
        random_f32(key, bounce, DIM_LIGHT_PICK),
        random_f32(key, bounce, DIM_LIGHT_ALIAS),
    );
    sample_light(
        buffers,
        index,
        x,
        time,
        random_f32(key, bounce, DIM_LIGHT_U),
        random_f32(key, bounce, DIM_LIGHT_V),
    )
}

/// Russian roulette with the numbers of `bounce`: the path goes on with probability
/// min(max throughput, `ROULETTE_MAX_SURVIVAL`). Returns that probability, by which the caller
/// divides the throughput so the estimate stays unbiased, or 0 when the path ends.
fn roulette(throughput: Vec3, key: u32, bounce: u32) -> f32 {
    let survival = throughput.max_element().min(ROULETTE_MAX_SURVIVAL);
    if random_f32(key, bounce, DIM_ROULETTE) >= survival {
        return 0.0;
    }
    survival
}

/// The ray that leaves the hit in `direction`: its origin moved off the surface, by the hit's
/// error bound, to the side the direction goes to, at the path's `time`.
fn spawn_ray(hit: &Hit, direction: Vec3, time: f32) -> Ray {
    Ray {
        origin: offset_ray_origin(hit.p, hit.err, hit.normal, direction),
        direction,
        time,
    }
}
