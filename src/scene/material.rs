//! Materials, after "Ray Tracing in One Weekend": diffuse, metal, glass and emitters.

use super::{Medium, Texture};

/// Index into `Scene::materials`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MaterialId(pub u32);

/// How a surface scatters or emits light. Colours are linear RGB.
#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    /// Ideal diffuse reflection with the given albedo (each channel in [0, 1]).
    Lambertian { albedo: Texture },
    /// Mirror reflection perturbed by a sphere of radius `fuzz` in [0, 1]; 0 is a perfect mirror.
    Metal { albedo: Texture, fuzz: f32 },
    /// Clear glass with refractive index `ref_idx` > 0 (relative to the air around it).
    Dielectric { ref_idx: f32 },
    /// An emitter of the given radiance (channels ≥ 0, may exceed 1), from its front side only.
    DiffuseLight { emit: Texture },
    /// The boundary of a `medium` that fills the inside of a closed primitive: with
    /// `ref_idx`, clear glass (as `Dielectric`) filled with the medium; without, an
    /// index-matched surface that neither reflects nor refracts, only changes the medium a
    /// ray travels in (the book's `constant_medium` boundary).
    MediumBoundary {
        ref_idx: Option<f32>,
        medium: Medium,
    },
}
