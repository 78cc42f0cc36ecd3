//! A `medium = { density; color or texture; g; }` group: on a closed primitive (the medium inside it) or
//! as the `lights` section's `fog` (the medium outside every boundary).

use super::color;
use super::diags::Diags;
use super::group::Group;
use super::values::{self, Bound};
use crate::config::{Diagnostic, Value};
use crate::scene::{CheckerSpace, Medium, Texture};
use glam::Vec3;

/// Reads a medium group: `density` (required, ≥ 0, per scene unit), the scattering albedo as
/// `color` or a world-space `texture` (solid, checker in world space, noise; default white;
/// only one of the two), and `g` (the Henyey–Greenstein asymmetry in (-1, 1), default 0).
/// `what` names the group in messages (`medium`, `fog`).
pub fn medium(v: &Value, d: &mut Diags, what: &str) -> Option<Medium> {
    let mut g = Group::of(v, format!("`{what}`"), d)?;
    let errors_before = d.error_count();
    let density = g.req("density", d, |v, d| {
        values::bounded(v, d, "density", Bound::NonNegative)
    });
    let color = g.opt("color", d, |v, d| color::albedo(v, d, "color"));
    let texture = g.opt("texture", d, albedo_texture);
    let asymmetry = g
        .opt("g", d, |v, d| {
            values::bounded(v, d, "g", Bound::Open(-1.0, 1.0))
        })
        .unwrap_or(0.0);
    if let (Some(_), Some(t)) = (&color, g.get("texture")) {
        d.push_error(
            Diagnostic::error(
                t.span,
                format!("the {what} gives its albedo twice: `color` and `texture`"),
            )
            .with_label("a second albedo".to_string())
            .with_note("give only one of `color` and `texture`".to_string()),
        );
    }
    g.finish(d);
    if d.error_count() > errors_before {
        return None;
    }
    let albedo = match (color, texture) {
        (_, Some(t)) => t,
        (Some(c), None) => Texture::Solid(c),
        (None, None) => Texture::Solid(Vec3::ONE),
    };
    Some(Medium {
        density: density?,
        albedo,
        g: asymmetry,
    })
}

/// A medium's `texture`: any texture but those read at texture coordinates (an image, a
/// checker in `uv` space), which a point inside a medium does not have.
fn albedo_texture(v: &Value, d: &mut Diags) -> Option<Texture> {
    let texture = super::material::texture(v, d, false)?;
    let uv = match texture {
        Texture::Image { .. } => Some("an image"),
        Texture::Checker {
            space: CheckerSpace::Uv,
            ..
        } => Some("a checker in `uv` space"),
        _ => None,
    };
    if let Some(kind) = uv {
        d.push_error(
            Diagnostic::error(
                v.span,
                format!("a medium's texture cannot be {kind}: a point in a medium has no texture coordinates"),
            )
            .with_label("read at texture coordinates".to_string())
            .with_note(
                "give `solidColor`, `checker` in `world` space or `noise`, read at the point \
                 where the light scatters"
                    .to_string(),
            ),
        );
        return None;
    }
    Some(texture)
}
