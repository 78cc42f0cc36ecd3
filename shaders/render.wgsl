// The megakernel's entry point and the frame bindings (group 1): the twin of the CPU's tile
// driver (src/cpu/render.rs) and of the film's fixed-point samples (src/film/fixed.rs). One
// invocation traces the samples of one pixel of the dispatched rectangle, one path after
// another (`render`), and adds them to that pixel's record: radiance in fixed point (u64 sums
// held as two u32 words, added with carry and saturation), the sample count, the rays, the
// invalid samples and the BVH overflows. The host keeps each dispatch small (a few samples over
// a strip of a band of rows) so that no dispatch approaches an operating system's GPU watchdog.

// The workgroup is 8 x 8 invocations; the host rounds the grid up and the kernel drops the
// invocations that fall outside the rectangle.
const WORKGROUP_SIZE_X: u32 = 8u;
const WORKGROUP_SIZE_Y: u32 = 8u;

// Fixed-point units per unit of radiance (2^24), and the largest radiance a sample's channel
// keeps (the largest f32 below 2^39). Twins of src/film/fixed.rs.
const FIXED_SCALE: f32 = 16777216.0;
const MAX_SAMPLE_RADIANCE: f32 = 549755781120.0;

// Per-dispatch parameters. Must match `FrameParams` in src/gpu/frame.rs (a test checks).
struct FrameParams {
    first_sample: u32,  // absolute index of this dispatch's first sample
    sample_count: u32,  // samples per pixel in this dispatch
    rect_x: u32,        // image coordinates of the rectangle's top-left pixel
    rect_y: u32,
    rect_width: u32,    // size of the rectangle in pixels
    rect_height: u32,
    band_x: u32,        // image coordinates of the top-left pixel held by `accumulation`
    band_y: u32,
    band_width: u32,    // pixels per row of `accumulation`
    features: u32,      // 1: add the samples' feature values to `feature_sums`
    loop_check: u32,    // the trip count of loops_were_cut's loop (LOOP_CHECK; 0: off)
    _pad2: u32,
}

// One pixel's samples. Must match `AccumulationRecord` in src/gpu/frame.rs (a test checks).
struct AccumulationRecord {
    sum: array<vec2<u32>, 3>,  // per channel, the fixed-point sum as (low, high) words
    rays: vec2<u32>,           // rays cast, as (low, high) words
    samples: u32,              // samples added, invalid ones included
    invalid: u32,              // samples dropped for a NaN, infinite or negative channel
    overflows: u32,            // BVH walks whose stack overflowed
    loops_cut: u32,            // dispatches whose loops the adapter cut short (loops_were_cut)
}

// The feature sums of one pixel. Must match `FeaturePixel` in src/film/features.rs (a test
// checks).
struct FeaturePixel {
    albedo: vec3<f32>,
    depth: f32,            // sum over the samples whose camera ray hit anything
    normal: vec3<f32>,
    hits: u32,             // samples whose camera ray hit anything
    emission: vec3<f32>,
    _pad: u32,
}

@group(1) @binding(0) var<uniform> frame: FrameParams;
// Per pixel of the band, row-major over `frame.band_width` pixels.
@group(1) @binding(1) var<storage, read_write> accumulation: array<AccumulationRecord>;
// Per pixel of the band as `accumulation`, when frame.features is 1 (else one unused record):
// the sums of the samples' feature values (features.wgsl), the twin of the CPU's FeatureFilm.
@group(1) @binding(2) var<storage, read_write> feature_sums: array<FeaturePixel>;

// Adds the last traced sample's feature values to `sum`, as add_features in src/cpu/render.rs.
fn add_features(sum: ptr<function, FeaturePixel>) {
    (*sum).albedo += features.albedo;
    (*sum).normal += features.normal;
    (*sum).emission += features.emission;
    if features.hit {
        (*sum).depth += features.depth;
        (*sum).hits += 1u;
    }
}

// NaN or infinity: all exponent bits set (tested on the bits, which no compiler folds away).
fn is_not_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

fn is_invalid_radiance(l: vec3<f32>) -> bool {
    return is_not_finite(l.x) || is_not_finite(l.y) || is_not_finite(l.z)
        || l.x < 0.0 || l.y < 0.0 || l.z < 0.0;
}

// round_ties_even(min(c, MAX_SAMPLE_RADIANCE) * 2^24) as (low, high) words. The product by a
// power of two, the rounding and the split by ldexp are exact in f32, so the integer is the
// CPU's. A valid channel only (finite, not negative).
fn fixed_from_radiance(c: f32) -> vec2<u32> {
    let v = round(min(c, MAX_SAMPLE_RADIANCE) * FIXED_SCALE);
    let high = floor(ldexp(v, -32));
    let low = v - ldexp(high, 32);
    return vec2<u32>(u32(low), u32(high));
}

// a + b for u64 held as (low, high), saturating at 2^64 - 1.
fn add_saturating(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    let low = a.x + b.x;
    let carry = select(0u, 1u, low < a.x);
    let high = a.y + b.y;
    let high_carried = high + carry;
    if high < a.y || high_carried < high {
        return vec2<u32>(0xffffffffu, 0xffffffffu);
    }
    return vec2<u32>(low, high_carried);
}

// Whether the adapter cut this invocation's loops short. gallivm (lavapipe, llvmpipe) counts
// the iterations of every loop an 8-lane chunk runs against one limit of 65535 and, past it,
// ends each loop after one iteration, silently: traversals and paths stop early and the image
// is wrong. This loop runs last, `frame.loop_check` times (2, from a uniform: no compiler folds
// its trip count); after a cut it runs once, and the record says so (the host fails the render).
fn loops_were_cut() -> bool {
    var runs = 0u;
    for (var i = 0u; i < frame.loop_check; i += 1u) {
        runs += 1u;
    }
    return runs != frame.loop_check;
}

// Adds the sample of a path that ended with radiance `l` to the pixel's `record` (and its
// feature values to `feature_sum` when `gather`), as the CPU's tile driver and film do.
fn add_sample(record: ptr<function, AccumulationRecord>, feature_sum: ptr<function, FeaturePixel>, gather: bool, l: vec3<f32>) {
    (*record).rays = add_saturating((*record).rays, vec2<u32>(rays_traced, 0u));
    (*record).overflows += bvh_overflows;
    if is_invalid_radiance(l) {
        (*record).invalid += 1u;
    } else {
        (*record).sum[0] = add_saturating((*record).sum[0], fixed_from_radiance(l.x));
        (*record).sum[1] = add_saturating((*record).sum[1], fixed_from_radiance(l.y));
        (*record).sum[2] = add_saturating((*record).sum[2], fixed_from_radiance(l.z));
    }
    (*record).samples += 1u;
    if gather {
        add_features(feature_sum);
    }
}

// Path regeneration: the invocation runs its samples' paths one segment a turn of one loop, and
// a lane whose path ended adds its sample and starts the next path in the same turn, so that
// the lanes of a chunk (a warp, a wave) trace segments while one's path is longer than the
// others', instead of waiting for it (where the dispatch gives an invocation several samples).
// A lane's samples are traced in order with the same segments as the CPU's trace_sample, so
// every result is the CPU's. A dispatch of no samples (the host makes none) changes nothing.
@compute @workgroup_size(WORKGROUP_SIZE_X, WORKGROUP_SIZE_Y, 1)
fn render(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= frame.rect_width || id.y >= frame.rect_height || frame.sample_count == 0u {
        return;
    }
    let px = frame.rect_x + id.x;
    let py = frame.rect_y + id.y;
    let index = (py - frame.band_y) * frame.band_width + (px - frame.band_x);
    var record = accumulation[index];
    let gather = frame.features != 0u;
    var feature_sum = FeaturePixel(vec3<f32>(0.0), 0.0, vec3<f32>(0.0), 0u, vec3<f32>(0.0), 0u);
    if gather {
        feature_sum = feature_sums[index];
    }
    var state = start_path(px, py, frame.first_sample);
    var ended = 0u;
    loop {
        // A path of max_depth 0 (which no scene file makes) traces nothing.
        if header.max_depth > 0u && path_segment(&state) {
            continue;
        }
        add_sample(&record, &feature_sum, gather, state.path.radiance);
        ended += 1u;
        if ended == frame.sample_count {
            break;
        }
        state = start_path(px, py, frame.first_sample + ended);
    }
    if loops_were_cut() {
        record.loops_cut += 1u;
    }
    accumulation[index] = record;
    if gather {
        feature_sums[index] = feature_sum;
    }
}
