//! A camera written back as a scene snippet: a `camera` section in the scene format that,
//! pasted over the file's, renders what a front end shows.

use crate::scene::Camera;
use glam::Vec3;

/// `x = …; y = …; z = …;` with floats that read back to the same f32.
fn vector(v: Vec3) -> String {
    format!("{{ x = {:?}; y = {:?}; z = {:?}; }}", v.x, v.y, v.z)
}

/// The `camera` section of `camera`, every key written.
pub fn camera_snippet(camera: &Camera) -> String {
    format!(
        "camera :\n{{\n  resolution = {{ width = {}; height = {}; }};\n  samples = {};\n  \
         look_from = {};\n  look_at = {};\n  up = {};\n  fieldOfView = {:?};\n  \
         aspectRatio = {:?};\n  aperture = {:?};\n  diskToFocus = {:?};\n  maxDepth = {};\n  \
         seed = {};\n  shutter = [{:?}, {:?}];\n}};\n",
        camera.width,
        camera.height,
        camera.samples,
        vector(camera.look_from),
        vector(camera.look_at),
        vector(camera.up),
        camera.vfov_degrees,
        camera.aspect_ratio,
        camera.aperture,
        camera.focus_distance,
        camera.max_depth,
        camera.seed,
        camera.shutter[0],
        camera.shutter[1],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::FsResolver;

    #[test]
    fn the_snippet_loads_back_to_the_same_camera() {
        let camera = Camera {
            width: 64,
            height: 48,
            samples: 9,
            look_from: Vec3::new(1.5, -2.0, 1e-7),
            look_at: Vec3::new(0.1, 0.2, 0.3),
            up: Vec3::Y,
            vfov_degrees: 33.3,
            aspect_ratio: 1.25,
            aperture: 0.0,
            focus_distance: 7.0,
            max_depth: 12,
            seed: 4,
            shutter: [-0.25, 0.5],
            path: crate::scene::CameraPath::STILL,
        };
        let text = format!(
            "{}lights = {{ ambient = 0.5; }};\n",
            camera_snippet(&camera)
        );
        let loaded = crate::scene::load_str("snippet.cfg", &text, &FsResolver)
            .unwrap_or_else(|err| panic!("{err}\n{text}"));
        assert_eq!(loaded.scene.camera, camera);
    }
}
