// Homogeneous participating media (records of kind MATERIAL_MEDIUM): free-flight distances,
// the Henyey-Greenstein phase function and its sampling, and the transmittance of a shadow ray
// followed through the index-matched boundaries it crosses: the twin of src/cpu/medium.rs.
// A ray crossing a boundary from its front side enters the boundary's medium, from its back
// side the fog (header.fog).

// The most surfaces a shadow ray is followed through; beyond, it counts as blocked.
const MEDIUM_CROSSINGS: u32 = 8u;
const SQRT_2: f32 = 1.41421356237309504880;
const LN_2: f32 = 0.693147180559945309417;

// Whether the scene has media (`layout::variant::FLAGS`): without, no path is ever in one and
// shadow rays are any-hit queries.
override USE_MEDIA: bool = true;

// The medium at the camera: the fog, or NONE (always NONE when the scene has no media).
fn start_medium() -> u32 {
    if !USE_MEDIA || header.media == 0u {
        return NONE;
    }
    return header.fog;
}

// The medium beyond a surface of `material` crossed from its front side when `front`.
fn crossed_medium(material: MaterialRecord, front: bool) -> u32 {
    if front {
        return material.medium;
    }
    return header.fog;
}

// The free-flight distance -ln(1 - u) / density when it falls before t_end, else -1 (none; a
// density of 0 never interacts).
fn free_flight(density: f32, t_end: f32, u: f32) -> f32 {
    if density <= 0.0 {
        return -1.0;
    }
    let s = -ln_f32(1.0 - u) / density;
    if s < t_end {
        return s;
    }
    return -1.0;
}

// The natural logarithm of a normal, positive x in f32 arithmetic alone, as the CPU's `ln`
// (not the GPU's `log`, whose rounding differs): x = m 2^e, m in [sqrt(1/2), sqrt(2)),
// ln m = 2 atanh(f / (2 + f)) by its series to the ninth power.
fn ln_f32(x: f32) -> f32 {
    let bits = bitcast<u32>(x);
    var e = i32((bits >> 23u) & 0xffu) - 127;
    var m = bitcast<f32>((bits & 0x007fffffu) | 0x3f800000u);
    if m > SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let s2 = s * s;
    let series = 1.0 + s2 * (1.0 / 3.0 + s2 * (0.2 + s2 * (1.0 / 7.0 + s2 * (1.0 / 9.0))));
    return f32(e) * LN_2 + 2.0 * s * series;
}

// The Henyey-Greenstein phase function of asymmetry g at the cosine from the direction of travel.
fn phase_hg(g: f32, cos_theta: f32) -> f32 {
    let denom = 1.0 + g * g - 2.0 * g * cos_theta;
    return (1.0 - g * g) / (4.0 * PI * denom * sqrt(denom));
}

// A direction (.xyz) scattered from the unit direction of travel d by the inverse of the
// Henyey-Greenstein distribution in cos theta, and its density (.w).
fn sample_hg(g: f32, d: vec3<f32>, u: f32, v: f32) -> vec4<f32> {
    var cos_theta = 1.0 - 2.0 * u;
    if abs(g) >= 1e-3 {
        let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
        cos_theta = (1.0 + g * g - s * s) / (2.0 * g);
    }
    cos_theta = clamp(cos_theta, -1.0, 1.0);
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    let phi = 2.0 * PI * v;
    let wi = to_world(d, vec3<f32>(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta));
    return vec4<f32>(wi / vec_length(wi), phase_hg(g, cos_theta));
}

// The fraction of the light of `ls` reaching the start of `shadow_in`, which starts in
// `medium_in`: 0 behind an opaque surface or glass, else exp(-density * length) over each
// medium's segment, through index-matched boundaries. One query a crossing, the same call
// either way so that the kernel inlines one (a shadow ray's any-hit query without media, which
// stops at the first occluder; else a closest hit, each boundary in turn), as the CPU twin has
// it. Counts the rays it traces.
fn shadow_transmittance(shadow_in: Ray, ls: LightSample, medium_in: u32) -> f32 {
    var t_max = 1.0 - SHADOW_EPSILON;
    var t_miss = 1.0;
    if ls.infinite {
        t_max = T_FAR;
        t_miss = T_FAR;
    }
    var ray = shadow_in;
    var medium = medium_in;
    var tr = 1.0;
    for (var crossing = 0u; crossing < MEDIUM_CROSSINGS; crossing++) {
        rays_traced += 1u;
        let any = !USE_MEDIA || header.media == 0u;
        let q = query_scene(ray, t_max, any);
        if any {
            if q.primitive != NONE {
                return 0.0;
            }
            return 1.0;
        }
        let hit = boundary_hit(q, ray);
        if medium != NONE {
            // Without a hit the segment runs to the light's point (t = 1) or to infinity.
            var t = t_miss;
            if hit.valid {
                t = hit.t;
            }
            let density = load_material(medium).param;
            tr *= exp(-(density * (t * vec_length(ray.direction))));
        }
        if !hit.valid {
            return tr;
        }
        let material = load_material(hit.material);
        if !USE_INTERFACE || material.kind != MATERIAL_INTERFACE || tr <= 0.0 {
            return 0.0;
        }
        medium = crossed_medium(material, hit.front);
        if ls.infinite {
            ray = Ray(offset_ray_origin(hit.p, hit.err, hit.normal, ls.wi), ls.wi, ray.time);
        } else {
            ray = spawn_ray_to(hit.p, hit.err, hit.normal, ls.point, ls.point_err, ls.normal, ray.time);
        }
    }
    return 0.0;
}
