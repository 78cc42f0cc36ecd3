// Counter-based random numbers and their warps: the twin of src/cpu/rng.rs and
// src/cpu/sampling.rs. Every number is a pure function of (seed, pixel, sample, bounce,
// dimension); nothing is carried between samples.

const PI: f32 = 3.14159265358979323846;
const FRAC_1_PI: f32 = 0.318309886183790671538;

// Bounce b, dimension d is counter b * DIMS_PER_BOUNCE + d.
const DIMS_PER_BOUNCE: u32 = 32u;

// The dimensions of the camera ray (bounce 0).
const DIM_PIXEL_X: u32 = 0u;
const DIM_PIXEL_Y: u32 = 1u;
const DIM_LENS_U: u32 = 2u;
const DIM_LENS_V: u32 = 3u;
const DIM_TIME: u32 = 4u;       // the path's time within the shutter

// The dimensions of a path vertex (bounce depth + 1).
const DIM_LIGHT_PICK: u32 = 0u;
const DIM_LIGHT_ALIAS: u32 = 1u;
const DIM_LIGHT_U: u32 = 2u;
const DIM_LIGHT_V: u32 = 3u;
const DIM_BSDF_U: u32 = 4u;
const DIM_BSDF_V: u32 = 5u;
const DIM_BSDF_W: u32 = 6u;
const DIM_ROULETTE: u32 = 7u;
const DIM_MEDIUM_DISTANCE: u32 = 8u;   // the free-flight distance in a medium
const DIM_MEDIUM_PHASE_U: u32 = 9u;    // the phase function's cos theta
const DIM_MEDIUM_PHASE_V: u32 = 10u;   // and azimuth

// The PCG hash (Jarzynski and Olano 2020); u32 arithmetic wraps in WGSL as wrapping_* does.
fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn path_key(seed: u32, px: u32, py: u32, sample_index: u32) -> u32 {
    return pcg(seed + pcg(px + pcg(py + pcg(sample_index))));
}

fn random_u32(key: u32, bounce: u32, dim: u32) -> u32 {
    return pcg(key + pcg(bounce * DIMS_PER_BOUNCE + dim));
}

// [0, 1) from the top 23 bits, as the mantissa of a float in [1, 2).
fn unit_float(x: u32) -> f32 {
    return bitcast<f32>(0x3f800000u | (x >> 9u)) - 1.0;
}

fn random_f32(key: u32, bounce: u32, dim: u32) -> f32 {
    return unit_float(random_u32(key, bounce, dim));
}

// A point on the unit disc, uniform by area (polar map).
fn disc(u: f32, v: f32) -> vec2<f32> {
    let r = sqrt(u);
    let phi = 2.0 * PI * v;
    return vec2<f32>(r * cos(phi), r * sin(phi));
}

// `local` in the orthonormal basis about the unit `n` (Duff et al. 2017).
fn to_world(n: vec3<f32>, local: vec3<f32>) -> vec3<f32> {
    var sign_z = -1.0;
    if n.z >= 0.0 {
        sign_z = 1.0;
    }
    let a = -1.0 / (sign_z + n.z);
    let b = n.x * n.y * a;
    let t = vec3<f32>(1.0 + sign_z * n.x * n.x * a, sign_z * b, -sign_z * n.x);
    let bt = vec3<f32>(b, sign_z + n.y * n.y * a, -n.y);
    return t * local.x + bt * local.y + n * local.z;
}

// A direction about `n` with density cos / pi.
fn cosine_hemisphere(n: vec3<f32>, u: f32, v: f32) -> vec3<f32> {
    let xy = disc(u, v);
    let z = sqrt(max(1.0 - u, 0.0));
    return to_world(n, vec3<f32>(xy.x, xy.y, z));
}

// A point uniform in the unit ball.
fn unit_ball(u: f32, v: f32, w: f32) -> vec3<f32> {
    let z = 1.0 - 2.0 * u;
    let r = sqrt(max(1.0 - z * z, 0.0));
    let phi = 2.0 * PI * v;
    return vec3<f32>(r * cos(phi), r * sin(phi), z) * pow(w, 1.0 / 3.0);
}

// The power heuristic (beta = 2).
fn power_heuristic(a: f32, b: f32) -> f32 {
    let a2 = a * a;
    let b2 = b * b;
    if a2 + b2 > 0.0 {
        return a2 / (a2 + b2);
    }
    return 0.0;
}

fn max_component(v: vec3<f32>) -> f32 {
    return max(v.x, max(v.y, v.z));
}

fn vec_length(v: vec3<f32>) -> f32 {
    return sqrt(dot(v, v));
}
