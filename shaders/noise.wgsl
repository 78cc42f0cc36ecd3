// The book's Perlin noise, turbulence and marble, over the tables in `geometry`: the twin of
// src/cpu/noise.rs. A software adapter runs every inlined copy of a function whatever its lanes'
// materials, so the three patterns share one loop of octaves (`noise_value`), and a cell reads
// each permutation entry once (`perlin`): 14 records a noise, not 32.

const TURBULENCE_DEPTH: u32 = 7u;

fn lattice(i: f32) -> u32 {
    let n = f32(NOISE_POINTS);
    let r = i - n * floor(i / n);
    if !(r >= 0.0) {
        return 0u;
    }
    return min(u32(r), NOISE_POINTS - 1u);
}

// Noise in [-1, 1] at p. The permutations' entries of the cell's two x, two y and two z
// lattice planes are read once each, then each corner's vector.
fn perlin(base: u32, p: vec3<f32>) -> f32 {
    let f = floor(p);
    let u = p.x - f.x;
    let v = p.y - f.y;
    let w = p.z - f.z;
    let uu = u * u * (3.0 - 2.0 * u);
    let vv = v * v * (3.0 - 2.0 * v);
    let ww = w * w * (3.0 - 2.0 * w);
    let px = vec2<u32>(perm(base, 0u, 3u, f.x), perm(base, 0u, 3u, f.x + 1.0));
    let py = vec2<u32>(perm(base, NOISE_POINTS, 0u, f.y), perm(base, NOISE_POINTS, 0u, f.y + 1.0));
    let pz = vec2<u32>(perm(base, NOISE_POINTS, 1u, f.z), perm(base, NOISE_POINTS, 1u, f.z + 1.0));
    let uvw = vec3<f32>(u, v, w);
    let fade = vec3<f32>(uu, vv, ww);
    // The corners in the order (di, dj, dk) = (0, 0, 0), (0, 0, 1), (0, 1, 0), ... (1, 1, 1),
    // written out: no loop for a software adapter to count.
    var accum = 0.0;
    accum += perlin_corner(base, px.x ^ py.x ^ pz.x, vec3<f32>(0.0, 0.0, 0.0), uvw, fade);
    accum += perlin_corner(base, px.x ^ py.x ^ pz.y, vec3<f32>(0.0, 0.0, 1.0), uvw, fade);
    accum += perlin_corner(base, px.x ^ py.y ^ pz.x, vec3<f32>(0.0, 1.0, 0.0), uvw, fade);
    accum += perlin_corner(base, px.x ^ py.y ^ pz.y, vec3<f32>(0.0, 1.0, 1.0), uvw, fade);
    accum += perlin_corner(base, px.y ^ py.x ^ pz.x, vec3<f32>(1.0, 0.0, 0.0), uvw, fade);
    accum += perlin_corner(base, px.y ^ py.x ^ pz.y, vec3<f32>(1.0, 0.0, 1.0), uvw, fade);
    accum += perlin_corner(base, px.y ^ py.y ^ pz.x, vec3<f32>(1.0, 1.0, 0.0), uvw, fade);
    accum += perlin_corner(base, px.y ^ py.y ^ pz.y, vec3<f32>(1.0, 1.0, 1.0), uvw, fade);
    return accum;
}

// The term of the cell's corner `ijk` (each 0 or 1), whose vector is record `base + entry`:
// the vector's dot with the offset from the corner, weighted by the faded distances `fade`.
fn perlin_corner(base: u32, entry: u32, ijk: vec3<f32>, uvw: vec3<f32>, fade: vec3<f32>) -> f32 {
    let c = load_geometry(base + entry).xyz;
    let i = ijk.x;
    let j = ijk.y;
    let k = ijk.z;
    let weight = vec3<f32>(uvw.x - i, uvw.y - j, uvw.z - k);
    return (i * fade.x + (1.0 - i) * (1.0 - fade.x))
        * (j * fade.y + (1.0 - j) * (1.0 - fade.y))
        * (k * fade.z + (1.0 - k) * (1.0 - fade.z))
        * dot(c, weight);
}

// The permutation entry of lattice plane `at`: word `word` of record `base + offset +
// lattice(at)`.
fn perm(base: u32, offset: u32, word: u32, at: f32) -> u32 {
    return u32(load_geometry(base + offset + lattice(at))[word]);
}

// Σ 2^-i · noise(2^i · p) over `depth` octaves.
fn octaves(base: u32, p: vec3<f32>, depth: u32) -> f32 {
    var accum = 0.0;
    var q = p;
    var weight = 1.0;
    for (var i = 0u; i < depth; i++) {
        accum += weight * perlin(base, q);
        weight *= 0.5;
        q *= 2.0;
    }
    return accum;
}

// The material's noise pattern (wrap: NOISE_*) at p, each one sum of octaves, so that the kernel
// holds one copy of the noise: smooth 0.5 (1 + noise(scale p)), one octave; turbulence
// |octaves(scale p)|; marble 0.5 (1 + sin(scale p.z + 10 |octaves(p)|)).
fn noise_value(m: MaterialRecord, p: vec3<f32>) -> f32 {
    var q = m.scale * p;
    var depth = TURBULENCE_DEPTH;
    if m.wrap == NOISE_SMOOTH {
        depth = 1u;
    } else if m.wrap != NOISE_TURBULENCE {
        q = p;
    }
    let sum = octaves(m.image, q, depth);
    switch m.wrap {
        case NOISE_SMOOTH: {
            return 0.5 * (1.0 + sum);
        }
        case NOISE_TURBULENCE: {
            return abs(sum);
        }
        default: {
            return 0.5 * (1.0 + sin_poly(m.scale * p.z + 10.0 * abs(sum)));
        }
    }
}
