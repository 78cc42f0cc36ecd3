//! Participating media: a homogeneous medium of constant density, as the second book's
//! `constant_medium`, filling the inside of a closed primitive or (as the scene's fog) all
//! space outside every such primitive.

use glam::Vec3;

/// A homogeneous medium: light travelling a distance `s` through it survives without an
/// interaction with probability `exp(-density · s)`; an interaction scatters with probability
/// `albedo` (per channel: the single-scattering albedo σ_s / σ_t) and is absorbed otherwise.
/// Scattered directions follow the Henyey–Greenstein phase function of asymmetry `g` (0:
/// isotropic, as the book's `isotropic` material; > 0 forward, < 0 backward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Medium {
    /// The extinction coefficient σ_t, per scene unit (≥ 0; grey).
    pub density: f32,
    /// The single-scattering albedo (`color`), each channel in [0, 1].
    pub albedo: Vec3,
    /// The Henyey–Greenstein asymmetry, in (-1, 1).
    pub g: f32,
}
