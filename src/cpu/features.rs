//! One path's feature values, the auxiliary images a denoiser is guided by: the albedo and the
//! shading normal of the first non-specular surface the camera path meets, seen through
//! mirrors and glass (as Open Image Denoise defines them), and the depth of the first hit. The
//! twin of `shaders/features.wgsl`.
//!
//! - Albedo: the surface's reflectance (its texture's colour, in [0, 1]), times the colours of
//!   the mirrors and glass the path went through to reach it. An emitter counts as a surface
//!   whose albedo is its emitted colour, and the background as one whose albedo is the
//!   background colour, each clamped to [0, 1].
//! - Normal: the world-space unit shading normal of that surface (a smooth mesh's interpolated
//!   one), on the side the path came from; zero for the background.
//! - Depth: the first hit's distance along the camera's viewing axis (the "Z" of compositing
//!   tools), through no mirror; a sample that hits nothing has none.
//! - Emission: the radiance the camera ray itself brings from the emitter or the background it
//!   meets (no bounce): the part of the colour that has no noise but the pixel's coverage, which
//!   the denoiser leaves alone and adds back, so that lights and sky keep their exact values.
//!
//! Specular here means a perfect mirror (metal with no fuzz) or glass: a fuzzed metal is a
//! glossy surface, and its own colour is its albedo. A path that ends still inside a chain of
//! mirrors (absorbed, cut at the depth limit, or ended by roulette) leaves albedo and normal
//! zero.

use crate::layout::{CameraRecord, MaterialRecord, MATERIAL_DIELECTRIC, MATERIAL_METAL};
use glam::Vec3;

/// The feature values of one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Features {
    pub albedo: Vec3,
    pub normal: Vec3,
    /// Depth along the viewing axis; meaningful only where `hit`.
    pub depth: f32,
    /// Whether the camera ray hit anything.
    pub hit: bool,
    /// Radiance emitted towards the camera by what the camera ray meets.
    pub emission: Vec3,
}

/// Whether a material reflects or transmits only in one direction, so that the feature
/// values are taken from what it shows rather than from itself.
pub fn is_specular(material: &MaterialRecord) -> bool {
    material.kind == MATERIAL_DIELECTRIC
        || (material.kind == MATERIAL_METAL && material.param == 0.0)
}

/// The features being gathered along one path.
#[derive(Debug, Clone, Copy)]
pub struct FeatureTrack {
    /// The product of the specular attenuations so far.
    through: Vec3,
    /// Albedo and normal are recorded.
    done: bool,
    pub features: Features,
}

impl Default for FeatureTrack {
    fn default() -> FeatureTrack {
        FeatureTrack::new()
    }
}

impl FeatureTrack {
    pub fn new() -> FeatureTrack {
        FeatureTrack {
            through: Vec3::ONE,
            done: false,
            features: Features::default(),
        }
    }

    /// The camera ray (unit `direction`) hit at distance `t`.
    pub fn first_hit(&mut self, camera: &CameraRecord, direction: Vec3, t: f32) {
        // The viewing axis is up × right (the camera's u and v are unit right and up).
        let forward = Vec3::from(camera.v).cross(Vec3::from(camera.u));
        self.features.depth = t * direction.dot(forward);
        self.features.hit = true;
    }

    /// What the camera ray met emits `radiance` towards the camera.
    pub fn emitted(&mut self, radiance: Vec3) {
        self.features.emission = radiance;
    }

    /// The path left the scene and sees `background`.
    pub fn miss(&mut self, background: Vec3) {
        if !self.done {
            self.features.albedo = (self.through * background).clamp(Vec3::ZERO, Vec3::ONE);
            self.done = true;
        }
    }

    /// The path met a non-specular surface (or an emitter) of colour `albedo` and front normal
    /// `normal`, coming along `direction`.
    /// `normals` are the surface's geometric normal, which tells the side the path came from,
    /// and its shading normal, which is recorded (the same but on a smooth mesh).
    pub fn surface(&mut self, albedo: Vec3, normals: (Vec3, Vec3), direction: Vec3) {
        if !self.done {
            self.features.albedo = (self.through * albedo).clamp(Vec3::ZERO, Vec3::ONE);
            self.features.normal = if direction.dot(normals.0) < 0.0 {
                normals.1
            } else {
                -normals.1
            };
            self.done = true;
        }
    }

    /// The path went on through a specular surface that multiplied it by `attenuation`.
    pub fn through(&mut self, attenuation: Vec3) {
        self.through *= attenuation;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> CameraRecord {
        CameraRecord {
            u: [1.0, 0.0, 0.0],
            v: [0.0, 1.0, 0.0],
            ..Default::default()
        }
    }

    #[test]
    fn the_first_surface_after_mirrors_gives_albedo_times_their_colours() {
        let mut t = FeatureTrack::new();
        t.through(Vec3::new(0.5, 1.0, 1.0));
        t.surface(Vec3::new(0.8, 0.6, 2.0), (Vec3::Z, Vec3::Z), Vec3::NEG_Z);
        // Later surfaces change nothing.
        t.surface(Vec3::ONE, (Vec3::X, Vec3::X), Vec3::NEG_X);
        t.miss(Vec3::ONE);
        assert_eq!(t.features.albedo, Vec3::new(0.4, 0.6, 1.0));
        assert_eq!(t.features.normal, Vec3::Z);
    }

    #[test]
    fn the_normal_faces_the_path_and_the_background_has_none() {
        let mut t = FeatureTrack::new();
        t.surface(Vec3::ONE, (Vec3::Z, Vec3::Z), Vec3::Z);
        assert_eq!(t.features.normal, Vec3::NEG_Z);
        let mut t = FeatureTrack::new();
        t.miss(Vec3::new(0.5, 3.0, 0.0));
        assert_eq!(t.features.albedo, Vec3::new(0.5, 1.0, 0.0));
        assert_eq!((t.features.normal, t.features.hit), (Vec3::ZERO, false));
    }

    #[test]
    fn depth_is_along_the_viewing_axis() {
        let mut t = FeatureTrack::new();
        // Looking down -z; a ray 60° off the axis travels 2 units to reach depth 1.
        let d = Vec3::new(3f32.sqrt() / 2.0, 0.0, -0.5);
        t.first_hit(&camera(), d, 2.0);
        assert!(
            (t.features.depth - 1.0).abs() < 1e-6,
            "{}",
            t.features.depth
        );
        assert!(t.features.hit);
    }

    #[test]
    fn mirrors_and_glass_are_specular_fuzzed_metal_is_not() {
        let m = |kind, param| MaterialRecord {
            kind,
            param,
            ..Default::default()
        };
        assert!(is_specular(&m(MATERIAL_METAL, 0.0)));
        assert!(is_specular(&m(MATERIAL_DIELECTRIC, 1.5)));
        assert!(!is_specular(&m(MATERIAL_METAL, 0.1)));
        assert!(!is_specular(&m(crate::layout::MATERIAL_LAMBERTIAN, 0.0)));
    }
}
