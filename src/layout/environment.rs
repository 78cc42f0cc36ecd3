//! The environment map and its sampling tables, as one RGBA32F texture that both renderers read
//! texel by texel (the GPU through `textureLoad` at group 0 binding 8, the CPU from
//! `SceneBuffers::environment`), and the environment's light-table entry.
//!
//! For a map of `W × H` texels the texture is `W` wide and `H + 1 + ⌈(H + 1) / W⌉` tall:
//! - rows `0..H`: texel (x, y) holds the radiance (the image times `intensity`) in `.rgb`, and
//!   in `.a` the conditional CDF of row y at column x: the sum of the weights of the columns
//!   before x over the row's sum (a row of zero weight: `x / W`);
//! - row `H`: column edge x at φ = 2πx/W as (sin φ, cos φ, half, 0), half = 1 where 2x ≥ W
//!   (φ ≥ π), else 0;
//! - rows `H + 1..`: entry i in 0..=H at (i mod W, H + 1 + i div W) holds (cos θ_i, the
//!   marginal CDF of row i, 0, 0), θ_i = πi/H: the row edges and the sum of the row weights
//!   before row i over the total (1 for i = H).
//!
//! A texel's weight is its luminance times its solid angle, (2π/W)(cos θ_y - cos θ_{y+1}),
//! the exact integral of sin θ over its row: a direction drawn uniformly in (φ, cos θ) within
//! the texel drawn by the tables has the solid-angle density `luminance(texel) / total`, total
//! = Σ luminance × solid angle. A direction is found in the map by binary searches over these
//! stored edges (rows by cos θ against the direction's up component, columns by the half and
//! the sign of sin(φ - φ_x), which needs no atan2), identically on both twins.
//!
//! The light-table entry (`LIGHT_ENVIRONMENT`) holds the rows of the map's frame: `p`, `e1`, `e2`
//! are the rows of the rotation from world space into the map's (a direction's map coordinates
//! are their dot products with it), and `radius_or_area` is 1 / total. Its power, for the light
//! choice, is total / 4 × π R², R the scene's bounding radius: a uniform map of radiance L has
//! total 4πL and gives a surface facing anywhere the irradiance πL, as a directional light of
//! that irradiance would, whose power is its irradiance times π R².

use super::light_table::luminance;
use super::*;
use crate::scene::Environment;
use glam::{Mat3, Vec3};
use std::f64::consts::PI;

/// The environment texture: `width × height` RGBA32F texels, row-major. Empty (0 × 0) when the
/// scene has no environment; the GPU then binds a 1 × 1 texture of zeros.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnvironmentTexture {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 4]>,
}

impl EnvironmentTexture {
    /// The texel at column `x`, row `y`.
    pub fn load(&self, x: u32, y: u32) -> [f32; 4] {
        self.texels[(y * self.width + x) as usize]
    }
}

/// The texture of `env` and its light entry (no pmf yet) with its power for the light choice,
/// or None when the map is black (nothing to see, nothing to sample).
pub fn environment_map(
    env: &Environment,
    scene_radius: f32,
) -> Option<(EnvironmentTexture, LightRecord, f64)> {
    let (w, h) = (env.image.width, env.image.height);
    let radiance: Vec<Vec3> = env
        .image
        .texels
        .iter()
        .map(|t| *t * env.intensity)
        .collect();
    let solid = |y: u32| 2.0 * PI / f64::from(w) * (cos_edge(y, h) - cos_edge(y + 1, h));
    let weights: Vec<f64> = radiance
        .iter()
        .enumerate()
        .map(|(i, r)| f64::from(luminance(*r)) * solid(i as u32 / w))
        .collect();
    let row_sums: Vec<f64> = weights.chunks(w as usize).map(|r| r.iter().sum()).collect();
    let total: f64 = row_sums.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let rows = h + 1 + (h + 1).div_ceil(w);
    let mut texels = vec![[0.0f32; 4]; (w * rows) as usize];
    for y in 0..h {
        let row = &weights[(y * w) as usize..((y + 1) * w) as usize];
        let mut before = 0.0;
        for x in 0..w {
            let cdf = if row_sums[y as usize] > 0.0 {
                before / row_sums[y as usize]
            } else {
                f64::from(x) / f64::from(w)
            };
            let r = radiance[(y * w + x) as usize];
            texels[(y * w + x) as usize] = [r.x, r.y, r.z, cdf as f32];
            before += row[x as usize];
        }
    }
    for x in 0..w {
        let phi = 2.0 * PI * f64::from(x) / f64::from(w);
        let half = if 2 * x >= w { 1.0 } else { 0.0 };
        texels[(h * w + x) as usize] = [phi.sin() as f32, phi.cos() as f32, half, 0.0];
    }
    let mut before = 0.0;
    for i in 0..=h {
        let cdf = if i == h { 1.0 } else { before / total };
        texels[(w * (h + 1) + i) as usize] = [cos_edge(i, h) as f32, cdf as f32, 0.0, 0.0];
        if i < h {
            before += row_sums[i as usize];
        }
    }
    let to_map = Mat3::from_rotation_y(env.rotate_degrees.to_radians()).transpose();
    let rows_of = |m: Mat3| [m.row(0), m.row(1), m.row(2)].map(|r| r.to_array());
    let [r0, r1, r2] = rows_of(to_map);
    let record = LightRecord {
        kind: LIGHT_ENVIRONMENT,
        primitive: NONE,
        p: r0,
        e1: r1,
        e2: r2,
        radius_or_area: (1.0 / total) as f32,
        ..Default::default()
    };
    let power = total / 4.0 * PI * f64::from(scene_radius) * f64::from(scene_radius);
    let texture = EnvironmentTexture {
        width: w,
        height: rows,
        texels,
    };
    Some((texture, record, power))
}

/// cos θ_i of row edge i of `h` rows, θ_i = πi/h: exactly 1 and -1 at the poles.
fn cos_edge(i: u32, h: u32) -> f64 {
    match i {
        0 => 1.0,
        _ if i == h => -1.0,
        _ => (PI * f64::from(i) / f64::from(h)).cos(),
    }
}
