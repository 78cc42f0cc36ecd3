// The megakernel's entry point and the frame bindings (group 1). One invocation traces the
// samples of one pixel of the dispatched rectangle and adds them, in sample order, to that
// pixel's accumulator. The host keeps each dispatch small (a few samples over a rectangle of a
// band of rows) so that no dispatch approaches an operating system's GPU watchdog.

// The workgroup is 8 x 8 invocations; the host rounds the grid up and the kernel drops the
// invocations that fall outside the rectangle.
const WORKGROUP_SIZE_X: u32 = 8u;
const WORKGROUP_SIZE_Y: u32 = 8u;

// Per-dispatch parameters. Must match `FrameParams` in src/gpu/dispatch.rs (a test checks).
struct FrameParams {
    first_sample: u32,  // absolute index of this dispatch's first sample
    sample_count: u32,  // samples per pixel in this dispatch
    rect_x: u32,        // image coordinates of the rectangle's top-left pixel
    rect_y: u32,
    rect_width: u32,    // size of the rectangle in pixels
    rect_height: u32,
    band_y: u32,        // first image row held by `accumulation`
    _pad: u32,
}

@group(1) @binding(0) var<uniform> frame: FrameParams;
// Per pixel of the band, row-major over the full image width: xyz the sum of the radiance
// samples, w the number of samples summed.
@group(1) @binding(1) var<storage, read_write> accumulation: array<vec4<f32>>;
// Per pixel of the band, as `accumulation`: the rays its samples cast (camera, bounce and
// shadow rays), the twin of the CPU's `Sample::rays` summed.
@group(1) @binding(2) var<storage, read_write> rays: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE_X, WORKGROUP_SIZE_Y, 1)
fn render(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= frame.rect_width || id.y >= frame.rect_height {
        return;
    }
    let px = frame.rect_x + id.x;
    let py = frame.rect_y + id.y;
    let index = (py - frame.band_y) * header.width + px;
    // Samples are added one at a time, in order, as the CPU renderer adds them, so that both
    // sums round the same way.
    var sum = accumulation[index];
    var ray_count = rays[index];
    for (var i = 0u; i < frame.sample_count; i += 1u) {
        sum += vec4<f32>(trace_sample(px, py, frame.first_sample + i), 1.0);
        ray_count += rays_traced;
    }
    accumulation[index] = sum;
    rays[index] = ray_count;
}
