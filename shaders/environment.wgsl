// The environment light: a direction's texel by binary searches over the stored edges, its
// radiance and density, and a direction drawn from the map's tables (src/layout/environment.rs
// describes the texture): the twin of src/cpu/environment.rs.

fn env_load(x: u32, y: u32) -> vec4<f32> {
    return textureLoad(environment_map, vec2<u32>(x, y), 0);
}

// Row-data entry i: (cos theta_i, the marginal CDF before row i, 0, 0).
fn env_row_entry(w: u32, h: u32, i: u32) -> vec4<f32> {
    return env_load(i % w, h + 1u + i / w);
}

fn env_to_map(light: LightRecord, d: vec3<f32>) -> vec3<f32> {
    let m = vec3<f32>(dot(light.p, d), dot(light.e1, d), dot(light.e2, d));
    return m / vec_length(m);
}

// The last row whose upper edge cos theta_r is >= y.
fn env_find_row(w: u32, h: u32, y: f32) -> u32 {
    var lo = 0u;
    var hi = h;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if env_row_entry(w, h, mid).x >= y {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// The last column c with phi >= phi_c (sin phi ~ sx, cos phi ~ cx), by halves and the sign of
// sin(phi - phi_c).
fn env_find_column(w: u32, h: u32, sx: f32, cx: f32) -> u32 {
    var half = 0.0;
    if sx < 0.0 || (sx == 0.0 && cx < 0.0) {
        half = 1.0;
    }
    var lo = 0u;
    var hi = w;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        let edge = env_load(mid, h);
        var past: bool;
        if half != edge.z {
            past = half > edge.z;
        } else {
            past = sx * edge.y >= cx * edge.x;
        }
        if past {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

fn luminance(c: vec3<f32>) -> f32 {
    return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
}

// The map's radiance toward the world-space direction d (.xyz) and its density (.w).
fn environment_lookup(d: vec3<f32>) -> vec4<f32> {
    let w = header.env_width;
    let h = header.env_height;
    let light = load_light(header.env_light);
    let m = env_to_map(light, d);
    let row = env_find_row(w, h, m.y);
    let column = env_find_column(w, h, m.x, -m.z);
    let radiance = env_load(column, row).xyz;
    return vec4<f32>(radiance, light.pmf * luminance(radiance) * light.radius_or_area);
}

// What a ray leaving the scene along d sees: ambient plus the map, unweighted (the feature
// values) and weighted against light sampling (the power heuristic unless `specular`).
struct Escaped {
    seen: vec3<f32>,
    weighted: vec3<f32>,
}

fn escaped(d: vec3<f32>, specular: bool, prev_pdf: f32) -> Escaped {
    let ambient = header.ambient;
    if !USE_ENVIRONMENT || header.env_width == 0u {
        return Escaped(ambient, ambient);
    }
    let env = environment_lookup(d);
    var weight = 1.0;
    if !specular {
        weight = power_heuristic(prev_pdf, env.w);
    }
    return Escaped(ambient + env.xyz, ambient + env.xyz * weight);
}

// A direction drawn from the environment entry with u (row) and v (column): the texel by the
// CDFs, then uniformly in (phi, cos theta) within it. `valid` false for a texel of no luminance.
fn sample_environment(light: LightRecord, u: f32, v: f32) -> LightSample {
    let w = header.env_width;
    let h = header.env_height;
    var lo = 0u;
    var hi = h;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if env_row_entry(w, h, mid).y <= u {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let row = lo;
    let top = env_row_entry(w, h, row);
    let bottom = env_row_entry(w, h, row + 1u);
    let fu = (u - top.y) / (bottom.y - top.y);
    lo = 0u;
    hi = w;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if env_load(mid, row).w <= v {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let column = lo;
    let texel = env_load(column, row);
    var next = 1.0;
    if column + 1u < w {
        next = env_load(column + 1u, row).w;
    }
    let fv = (v - texel.w) / (next - texel.w);
    let radiance = texel.xyz;
    let pdf = light.pmf * luminance(radiance) * light.radius_or_area;
    if pdf <= 0.0 {
        return no_light_sample();
    }
    let cos_theta = top.x + fu * (bottom.x - top.x);
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    let phi = 2.0 * PI * ((f32(column) + fv) / f32(w));
    let m = vec3<f32>(sin_theta * sin(phi), cos_theta, -sin_theta * cos(phi));
    let wi = light.p * m.x + light.e1 * m.y + light.e2 * m.z;
    return LightSample(true, wi / vec_length(wi), radiance, pdf, false, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), true);
}
