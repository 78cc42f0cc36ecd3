//! A `medium = { density; color; g; }` group: on a closed primitive (the medium inside it) or
//! as the `lights` section's `fog` (the medium outside every boundary).

use super::color;
use super::diags::Diags;
use super::group::Group;
use super::values::{self, Bound};
use crate::config::Value;
use crate::scene::Medium;
use glam::Vec3;

/// Reads a medium group: `density` (required, ≥ 0, per scene unit), `color` (the scattering
/// albedo, default white) and `g` (the Henyey–Greenstein asymmetry in (-1, 1), default 0).
/// `what` names the group in messages (`medium`, `fog`).
pub fn medium(v: &Value, d: &mut Diags, what: &str) -> Option<Medium> {
    let mut g = Group::of(v, format!("`{what}`"), d)?;
    let errors_before = d.error_count();
    let density = g.req("density", d, |v, d| {
        values::bounded(v, d, "density", Bound::NonNegative)
    });
    let albedo = g
        .opt("color", d, |v, d| color::albedo(v, d, "color"))
        .unwrap_or(Vec3::ONE);
    let asymmetry = g
        .opt("g", d, |v, d| {
            values::bounded(v, d, "g", Bound::Open(-1.0, 1.0))
        })
        .unwrap_or(0.0);
    g.finish(d);
    if d.error_count() > errors_before {
        return None;
    }
    Some(Medium {
        density: density?,
        albedo,
        g: asymmetry,
    })
}
