//! `raytracer check SCENE`: loads a scene file, prints its warnings (stderr) and a summary
//! (stdout), and exits 0 when it is valid, 1 with its errors (stderr) when not.
//!
//! A valid scene is one `render` accepts: after loading, it is laid out (`layout::flatten`,
//! the BVH included) as a render would, so that nothing the loader let through is refused
//! later. It knows nothing of rendering itself.

use super::print::{eprint, print};
use crate::layout::{self, SceneBuffers};
use crate::scene::{self, Material, Scene, Shape};
use glam::Vec3;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `raytracer check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The scene file to load and validate.
    pub scene: PathBuf,
}

/// Runs `raytracer check`.
pub fn run(args: &CheckArgs) -> anyhow::Result<ExitCode> {
    let models = super::stages::ModelProgress::new();
    let report = |name: &str, done, total| models.report(name, done, total);
    match scene::load_file_reporting(&args.scene, &report) {
        Ok(loaded) => {
            eprint(&loaded.rendered_warnings());
            // The loader checks every bound the layout has; an error here is a gap in it.
            let buffers = match layout::flatten(&loaded.scene) {
                Ok(buffers) => buffers,
                Err(err) => {
                    eprint(&err.report(&args.scene.display().to_string()));
                    return Ok(ExitCode::from(1));
                }
            };
            print(&format!(
                "{}{}",
                summary(&args.scene.display().to_string(), &loaded.scene),
                layout_summary(&buffers)
            ))?;
            Ok(ExitCode::SUCCESS)
        }
        Err(err) => {
            eprint(&err.report(&args.scene.display().to_string()));
            Ok(ExitCode::from(1))
        }
    }
}

/// The material kinds in the order the summary lists them.
const MATERIAL_KINDS: [&str; 6] = [
    "Lambertian",
    "Metal",
    "Dielectric",
    "diffuseLight",
    "medium boundary",
    "Dielectric filled with a medium",
];

fn material_kind(material: &Material) -> &'static str {
    match material {
        Material::Lambertian { .. } => "Lambertian",
        Material::Metal { .. } => "Metal",
        Material::Dielectric { .. } => "Dielectric",
        Material::DiffuseLight { .. } => "diffuseLight",
        Material::MediumBoundary { ref_idx: None, .. } => "medium boundary",
        Material::MediumBoundary { .. } => "Dielectric filled with a medium",
    }
}

/// `(x, y, z)` with the shortest exact decimals.
fn vec(v: Vec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}

/// The line on an animation's frames and camera motion; None for a still.
fn animation(path: &scene::CameraPath) -> Option<String> {
    let frames = path.frames;
    let motion = match &path.motion {
        scene::Motion::Still if frames == 1 => return None,
        scene::Motion::Still => "a still camera".to_string(),
        scene::Motion::Orbit { degrees, center } => {
            format!(
                "an orbit of {degrees}° about the vertical through {}",
                vec(*center)
            )
        }
        scene::Motion::Keyframes(t) => format!("{} keyframes", t.keyframes()),
    };
    Some(format!(
        "animation: {frames} frames (0 to {}), {motion}",
        frames - 1
    ))
}

/// The summary printed for a valid scene: camera, counts per primitive kind, materials by
/// kind, lights by kind. Kinds with no entries are left out.
pub fn summary(name: &str, scene: &Scene) -> String {
    let c = &scene.camera;
    let mut out = String::new();
    // Writing to a String cannot fail, so the results of `writeln!` are discarded.
    let _ = writeln!(out, "scene: {name}");
    let _ = writeln!(
        out,
        "camera: {}x{}, {} samples per pixel, max depth {}, field of view {}°, aspect ratio {}, \
         aperture {}, focus distance {}, seed {}",
        c.width,
        c.height,
        c.samples,
        c.max_depth,
        c.vfov_degrees,
        c.aspect_ratio,
        c.aperture,
        c.focus_distance,
        c.seed
    );
    let _ = writeln!(
        out,
        "  look_from {}, look_at {}, up {}",
        vec(c.look_from),
        vec(c.look_at),
        vec(c.up)
    );
    if let Some(line) = animation(&c.path) {
        let _ = writeln!(out, "  {line}");
    }
    let _ = writeln!(out, "primitives: {}", scene.objects.len());
    for kind in Shape::LIST_NAMES {
        let n = scene
            .objects
            .iter()
            .filter(|o| o.shape.list_name() == kind)
            .count();
        if n > 0 {
            let _ = writeln!(out, "  {kind}: {n}");
        }
    }
    if !scene.instances.is_empty() {
        let triangles = |m: &crate::scene::MeshId| scene.meshes[m.0 as usize].triangles.len();
        let stored: usize = scene.meshes.iter().map(|m| m.triangles.len()).sum();
        let placed: usize = scene.instances.iter().map(|i| triangles(&i.mesh)).sum();
        let _ = writeln!(
            out,
            "meshes: {} stored ({stored} triangles), {} instances ({placed} triangles placed)",
            scene.meshes.len(),
            scene.instances.len()
        );
    }
    let _ = writeln!(out, "materials: {}", scene.materials.len());
    for kind in MATERIAL_KINDS {
        let n = scene
            .materials
            .iter()
            .filter(|m| material_kind(m) == kind)
            .count();
        if n > 0 {
            let _ = writeln!(out, "  {kind}: {n}");
        }
    }
    let l = &scene.lights;
    let _ = writeln!(
        out,
        "lights: ambient {}, diffuse {}",
        vec(l.ambient),
        l.diffuse
    );
    let emitting = l
        .points
        .iter()
        .filter(|p| p.intensity.max_element() > 0.0)
        .count();
    let _ = writeln!(out, "  point: {} ({emitting} emitting)", l.points.len());
    let emitting = l
        .directionals
        .iter()
        .filter(|p| p.irradiance.max_element() > 0.0)
        .count();
    let _ = writeln!(
        out,
        "  directional: {} ({emitting} emitting)",
        l.directionals.len()
    );
    out
}

/// The summary line of the laid-out scene: what the renderers will read.
pub fn layout_summary(b: &SceneBuffers) -> String {
    let h = &b.header;
    format!(
        "layout: primitives {} ({} in the BVH), light table {}, BVH nodes {}, BVH depth {} \
         (traversal stack {})\n",
        h.primitive_count,
        h.bounded_count,
        h.light_count,
        h.node_count,
        b.bvh_depth,
        layout::bvh::stack_entries(b.bvh_depth)
    )
}
