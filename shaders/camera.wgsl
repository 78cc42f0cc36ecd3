// Primary rays of the thin-lens camera: the twin of src/cpu/camera.rs.

// A ray origin + t * direction; world-space directions are unit, object-space ones are not.
// `time` is the instant within the shutter it travels at (its camera path's).
struct Ray {
    origin: vec3<f32>,
    direction: vec3<f32>,
    time: f32,
}

// The camera ray of pixel (px, py), row 0 at the top, at a time drawn within the shutter.
fn camera_ray(px: u32, py: u32, key: u32) -> Ray {
    let jx = random_f32(key, 0u, DIM_PIXEL_X);
    let jy = random_f32(key, 0u, DIM_PIXEL_Y);
    let s = (f32(px) + jx) / f32(header.width);
    // Film t runs upward, rows run downward.
    let t = 1.0 - (f32(py) + jy) / f32(header.height);
    let lens = disc(random_f32(key, 0u, DIM_LENS_U), random_f32(key, 0u, DIM_LENS_V));
    let offset = camera.u * (camera.lens_radius * lens.x) + camera.v * (camera.lens_radius * lens.y);
    let origin = camera.origin + offset;
    // Relative to the eye: never the difference of two world positions.
    let d = camera.to_lower_left + camera.horizontal * s + camera.vertical * t - offset;
    let open = camera.shutter_open;
    let time = open + (camera.shutter_close - open) * random_f32(key, 0u, DIM_TIME);
    return Ray(origin, d / vec_length(d), time);
}
