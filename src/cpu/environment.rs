//! The environment light: a direction's texel found by binary searches over the stored edges,
//! its radiance and solid-angle density, and a direction drawn from the map's tables
//! (`layout::environment` describes the texture). The twin of `shaders/environment.wgsl`.

use super::sampling::power_heuristic;
use crate::layout::light_table::luminance;
use crate::layout::*;
use glam::Vec3;
use std::f32::consts::PI;

/// The radiance of the map toward a world-space direction, and the solid-angle density with
/// which `sample_environment` (light choice included) draws it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvironmentLookup {
    pub radiance: Vec3,
    pub pdf: f32,
}

/// The texel of the texture's row-data entry `i` (row edge i and the marginal CDF before it).
fn row_entry(tex: &EnvironmentTexture, w: u32, h: u32, i: u32) -> [f32; 4] {
    tex.load(i % w, h + 1 + i / w)
}

/// The direction `d` (world space) in the map's frame, unit length.
fn to_map(light: &LightRecord, d: Vec3) -> Vec3 {
    let m = Vec3::new(
        Vec3::from(light.p).dot(d),
        Vec3::from(light.e1).dot(d),
        Vec3::from(light.e2).dot(d),
    );
    m / m.length()
}

/// The row of a map direction whose up component is `y`: the last row r whose upper edge
/// cos θ_r is ≥ y.
fn find_row(tex: &EnvironmentTexture, w: u32, h: u32, y: f32) -> u32 {
    let (mut lo, mut hi) = (0, h);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if row_entry(tex, w, h, mid)[0] >= y {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The column of a map direction with sin φ ∝ `sx` and cos φ ∝ `cx`: the last column c with
/// φ ≥ φ_c, by halves (φ ≥ π or not) and, within a half, the sign of sin(φ - φ_c).
fn find_column(tex: &EnvironmentTexture, w: u32, h: u32, sx: f32, cx: f32) -> u32 {
    let half = if sx < 0.0 || (sx == 0.0 && cx < 0.0) {
        1.0
    } else {
        0.0
    };
    let (mut lo, mut hi) = (0, w);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        let edge = tex.load(mid, h);
        let past = if half != edge[2] {
            half > edge[2]
        } else {
            sx * edge[1] >= cx * edge[0]
        };
        if past {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The map's radiance toward the world-space direction `d` and its density (the environment's
/// entry `header.env_light` must exist).
pub fn environment_lookup(buffers: &SceneBuffers, d: Vec3) -> EnvironmentLookup {
    let header = &buffers.header;
    let (w, h) = (header.env_width, header.env_height);
    let light = &buffers.lights[header.env_light as usize];
    let tex = &buffers.environment;
    let m = to_map(light, d);
    let row = find_row(tex, w, h, m.y);
    let column = find_column(tex, w, h, m.x, -m.z);
    let t = tex.load(column, row);
    let radiance = Vec3::new(t[0], t[1], t[2]);
    EnvironmentLookup {
        radiance,
        pdf: light.pmf * luminance(radiance) * light.radius_or_area,
    }
}

/// What a ray that leaves the scene along `d` sees: `ambient` plus the map, unweighted (for
/// the feature values), and weighted against light sampling: the map in full when the last
/// vertex was specular (`specular`), else with the power heuristic of the BSDF's density
/// `prev_pdf` against the environment's.
pub fn escaped(buffers: &SceneBuffers, d: Vec3, specular: bool, prev_pdf: f32) -> (Vec3, Vec3) {
    let ambient = Vec3::from(buffers.header.ambient);
    if buffers.header.env_width == 0 {
        return (ambient, ambient);
    }
    let env = environment_lookup(buffers, d);
    let weight = if specular {
        1.0
    } else {
        power_heuristic(prev_pdf, env.pdf)
    };
    (ambient + env.radiance, ambient + env.radiance * weight)
}

/// The last index in `lo..hi` whose CDF value (`cdf(i)`) is ≤ `u`, for `cdf(lo)` ≤ `u`.
fn search_cdf(mut lo: u32, mut hi: u32, u: f32, cdf: impl Fn(u32) -> f32) -> u32 {
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if cdf(mid) <= u {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// A direction drawn from the environment entry `light` with the uniform numbers `u` (row)
/// and `v` (column): the texel by the marginal and conditional CDFs, then uniformly in (φ,
/// cos θ) within it, each number reused as its place within its CDF step. Returns the unit
/// world-space direction, its radiance and density (light choice included), or None for a
/// texel of no luminance (drawn only through rounding).
pub fn sample_environment(
    buffers: &SceneBuffers,
    light: &LightRecord,
    u: f32,
    v: f32,
) -> Option<(Vec3, Vec3, f32)> {
    let (w, h) = (buffers.header.env_width, buffers.header.env_height);
    let tex = &buffers.environment;
    let row = search_cdf(0, h, u, |i| row_entry(tex, w, h, i)[1]);
    let (top, bottom) = (row_entry(tex, w, h, row), row_entry(tex, w, h, row + 1));
    let fu = (u - top[1]) / (bottom[1] - top[1]);
    let column = search_cdf(0, w, v, |i| tex.load(i, row)[3]);
    let texel = tex.load(column, row);
    let next = if column + 1 < w {
        tex.load(column + 1, row)[3]
    } else {
        1.0
    };
    let fv = (v - texel[3]) / (next - texel[3]);
    let radiance = Vec3::new(texel[0], texel[1], texel[2]);
    let pdf = light.pmf * luminance(radiance) * light.radius_or_area;
    if pdf <= 0.0 {
        return None;
    }
    let cos_theta = top[0] + fu * (bottom[0] - top[0]);
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * ((column as f32 + fv) / w as f32);
    let m = Vec3::new(sin_theta * phi.sin(), cos_theta, -sin_theta * phi.cos());
    let wi = Vec3::from(light.p) * m.x + Vec3::from(light.e1) * m.y + Vec3::from(light.e2) * m.z;
    Some((wi / wi.length(), radiance, pdf))
}
