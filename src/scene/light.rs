//! The `lights` section: background, global diffuse factor, point and directional lights.

use super::Environment;
use super::Medium;
use glam::Vec3;

/// Every light that is not an emissive surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Lights {
    /// Radiance seen by a ray that escapes the scene (`ambient`, a number or a colour; default 0).
    pub ambient: Vec3,
    /// The environment map (`environment`), seen by escaping rays besides `ambient`: the two
    /// add up.
    pub environment: Option<Environment>,
    /// Factor on the contribution of point and directional lights (`diffuse`, in [0, 1],
    /// default 1).
    pub diffuse: f32,
    pub points: Vec<PointLight>,
    pub directionals: Vec<DirectionalLight>,
    /// The medium filling all space outside every medium's boundary (`fog`), where the
    /// camera is; None for vacuum. Light from infinitely far (`ambient`, directional lights)
    /// crosses an infinite distance of it: with a density above 0 none arrives.
    pub fog: Option<Medium>,
}

impl Default for Lights {
    fn default() -> Self {
        Lights {
            ambient: Vec3::ZERO,
            environment: None,
            diffuse: 1.0,
            points: Vec::new(),
            directionals: Vec::new(),
            fog: None,
        }
    }
}

/// A point light (`radius` 0) or a spherical emitter (`radius` > 0) at `position`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    /// Radius in scene units, ≥ 0.
    pub radius: f32,
    /// Radiant intensity in W/sr per channel for a point (`radius` 0); for a sphere, the same
    /// total power: its surface radiance is `intensity / (π r²)`. Zero: no energy (a sampling
    /// target only, as the format's example `material = { name = "none"; }` entries).
    pub intensity: Vec3,
}

/// A light from infinitely far away, arriving along `direction`.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionalLight {
    /// Unit vector in which the light travels (from the light toward the scene).
    pub direction: Vec3,
    /// Irradiance on a surface facing the light, per channel (W/m²). Zero: no energy.
    pub irradiance: Vec3,
}
