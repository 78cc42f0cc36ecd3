// The book's Perlin noise, turbulence and marble, over the tables in `geometry`: the twin of
// src/cpu/noise.rs.

const TURBULENCE_DEPTH: u32 = 7u;

fn lattice(i: f32) -> u32 {
    let n = f32(NOISE_POINTS);
    let r = i - n * floor(i / n);
    if !(r >= 0.0) {
        return 0u;
    }
    return min(u32(r), NOISE_POINTS - 1u);
}

fn perlin(base: u32, p: vec3<f32>) -> f32 {
    let f = floor(p);
    let u = p.x - f.x;
    let v = p.y - f.y;
    let w = p.z - f.z;
    let uu = u * u * (3.0 - 2.0 * u);
    let vv = v * v * (3.0 - 2.0 * v);
    let ww = w * w * (3.0 - 2.0 * w);
    var accum = 0.0;
    for (var di = 0u; di < 2u; di++) {
        for (var dj = 0u; dj < 2u; dj++) {
            for (var dk = 0u; dk < 2u; dk++) {
                let px = u32(load_geometry(base + lattice(f.x + f32(di))).w);
                let py = u32(load_geometry(base + NOISE_POINTS + lattice(f.y + f32(dj))).x);
                let pz = u32(load_geometry(base + NOISE_POINTS + lattice(f.z + f32(dk))).y);
                let c = load_geometry(base + (px ^ py ^ pz)).xyz;
                let i = f32(di);
                let j = f32(dj);
                let k = f32(dk);
                let weight = vec3<f32>(u - i, v - j, w - k);
                accum += (i * uu + (1.0 - i) * (1.0 - uu))
                    * (j * vv + (1.0 - j) * (1.0 - vv))
                    * (k * ww + (1.0 - k) * (1.0 - ww))
                    * dot(c, weight);
            }
        }
    }
    return accum;
}

fn turbulence(base: u32, p: vec3<f32>) -> f32 {
    var accum = 0.0;
    var q = p;
    var weight = 1.0;
    for (var i = 0u; i < TURBULENCE_DEPTH; i++) {
        accum += weight * perlin(base, q);
        weight *= 0.5;
        q *= 2.0;
    }
    return abs(accum);
}

fn marble(m: MaterialRecord, p: vec3<f32>) -> f32 {
    return 0.5 * (1.0 + sin_poly(m.scale * p.z + 10.0 * turbulence(m.image, p)));
}

// The material's noise pattern (wrap: NOISE_*) at p: smooth, turbulence or marble.
fn noise_value(m: MaterialRecord, p: vec3<f32>) -> f32 {
    switch m.wrap {
        case NOISE_SMOOTH: {
            return 0.5 * (1.0 + perlin(m.image, m.scale * p));
        }
        case NOISE_TURBULENCE: {
            return turbulence(m.image, m.scale * p);
        }
        default: {
            return marble(m, p);
        }
    }
}
