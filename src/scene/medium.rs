//! Participating media: a homogeneous medium of constant density, as the second book's
//! `constant_medium`, filling the inside of a closed primitive or (as the scene's fog) all
//! space outside every such primitive.

use super::Texture;

/// A homogeneous medium: light travelling a distance `s` through it survives without an
/// interaction with probability `exp(-density · s)`; an interaction scatters with probability
/// `albedo` (per channel: the single-scattering albedo σ_s / σ_t) and is absorbed otherwise.
/// Scattered directions follow the Henyey–Greenstein phase function of asymmetry `g` (0:
/// isotropic, as the book's `isotropic` material; > 0 forward, < 0 backward).
#[derive(Debug, Clone, PartialEq)]
pub struct Medium {
    /// The extinction coefficient σ_t, per scene unit (≥ 0; grey).
    pub density: f32,
    /// The single-scattering albedo (`color`, or a world-space `texture`: solid, checker or
    /// noise, read where the light scatters), each channel in [0, 1].
    pub albedo: Texture,
    /// The Henyey–Greenstein asymmetry, in (-1, 1).
    pub g: f32,
}
