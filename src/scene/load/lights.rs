//! The `lights` section: `ambient`, `environment` (`environment.rs`), `diffuse`, and the
//! `point` and `directional` lists (plural spellings accepted), with each light's energy from
//! `intensity` and `color`.

use super::color;
use super::diags::Diags;
use super::environment::environment;
use super::group::{self, Group};
use super::values::{self, Bound};
use super::ModelFiles;
use crate::config::{Diagnostic, Setting, Value, ValueKind};
use crate::scene::{DirectionalLight, Lights, PointLight};
use glam::Vec3;

/// The keys of the section, for suggestions.
const KEYS: [&str; 8] = [
    "ambient",
    "environment",
    "fog",
    "diffuse",
    "point",
    "points",
    "directional",
    "directionals",
];

/// Reads the `lights` section.
pub fn lights(v: &Value, d: &mut Diags, files: ModelFiles) -> Lights {
    let mut out = Lights::default();
    let ValueKind::Group(settings) = &v.kind else {
        Group::of(v, "`lights`", d);
        return out;
    };
    let mut first_point: Option<Setting> = None;
    let mut first_directional: Option<Setting> = None;
    for setting in settings {
        let value = &setting.value;
        match setting.name {
            "ambient" => out.ambient = color::ambient(value, d).unwrap_or(Vec3::ZERO),
            "environment" => out.environment = environment(value, d, files),
            "fog" => out.fog = super::medium::medium(value, d, "fog"),
            "diffuse" => {
                out.diffuse =
                    values::bounded(value, d, "diffuse", Bound::Unit).unwrap_or(out.diffuse)
            }
            "point" | "points" => {
                once(setting, &mut first_point, "point", d);
                for entry in entries(value, setting.name, d) {
                    out.points.extend(point(&entry, d));
                }
            }
            "directional" | "directionals" => {
                once(setting, &mut first_directional, "directional", d);
                for entry in entries(value, setting.name, d) {
                    out.directionals.extend(directional(&entry, d));
                }
            }
            _ => group::unknown_key(&setting, "`lights`", &KEYS, d),
        }
    }
    out
}

/// Records an error when a list comes a second time under its other spelling.
fn once<'a>(setting: Setting<'a>, first: &mut Option<Setting<'a>>, what: &str, d: &mut Diags) {
    match first {
        None => *first = Some(setting),
        Some(first) => d.push_error(
            Diagnostic::error(
                setting.name_span,
                format!(
                    "the `{what}` lights are given twice (`{}` and `{}`)",
                    first.name, setting.name
                ),
            )
            .with_label("a second list of the same kind".to_string())
            .with_note(format!(
                "`{}` was first given at {}; put all entries in one list",
                first.name,
                d.place(first.name_span)
            )),
        ),
    }
}

/// The entries of a light list: a list of groups, a single group, or an empty array.
fn entries<'a>(v: &Value<'a>, name: &str, d: &mut Diags) -> Vec<Value<'a>> {
    match &v.kind {
        ValueKind::List(items) => items.iter().collect(),
        ValueKind::Group(_) => vec![*v],
        ValueKind::Array(items) if items.is_empty() => Vec::new(),
        _ => {
            d.error(
                v.span,
                format!(
                    "`{name}` must be a list ( {{ ... }}, ... ), found {}",
                    values::a(v)
                ),
                "expected a list of groups",
            );
            Vec::new()
        }
    }
}

/// A `point` light: `x`, `y`, `z`, radius `r` ≥ 0 (default 0), and its energy.
fn point(v: &Value, d: &mut Diags) -> Option<PointLight> {
    let errors_before = d.error_count();
    let mut g = Group::of(v, "`point` light", d)?;
    let x = g.req("x", d, values::float);
    let y = g.req("y", d, values::float);
    let z = g.req("z", d, values::float);
    let radius = g
        .opt("r", d, |v, d| {
            values::bounded(v, d, "r", Bound::NonNegative)
        })
        .unwrap_or(0.0);
    let intensity = energy(&mut g, d);
    let brace = g.brace();
    g.finish(d);
    let position = Vec3::new(x?, y?, z?);
    // A spherical emitter's surface radiance is intensity / (π r²): it must stay finite.
    let radiance_finite = intensity.is_none_or(|i| {
        radius == 0.0 || (i / (std::f32::consts::PI * radius * radius)).is_finite()
    });
    if !values::within_world(position) || radius > values::MAX_COORDINATE {
        d.error(
            brace,
            format!(
                "this point light is out of range: it must lie within {:e} scene units of the \
                 origin",
                values::MAX_COORDINATE
            ),
            "too far away or too large",
        );
        return None;
    }
    if !radiance_finite {
        d.error(
            brace,
            "this spherical light is too small for its intensity: its surface radiance, \
             intensity / (π r²), overflows a 32-bit float",
            "radius too small",
        );
        return None;
    }
    (d.error_count() == errors_before).then_some(PointLight {
        position,
        radius,
        intensity: intensity?,
    })
}

/// A `directional` light: `x`, `y`, `z` point toward the light (the direction it comes from),
/// and its energy (irradiance). `r` has no meaning here and is ignored with a warning.
fn directional(v: &Value, d: &mut Diags) -> Option<DirectionalLight> {
    let errors_before = d.error_count();
    let mut g = Group::of(v, "`directional` light", d)?;
    let x = g.req("x", d, values::float);
    let y = g.req("y", d, values::float);
    let z = g.req("z", d, values::float);
    if let Some(r) = g.get("r") {
        d.warn(
            r.span,
            "`r` is ignored on a directional light",
            "no effect",
            "a directional light is infinitely far away and has no size",
        );
    }
    let irradiance = energy(&mut g, d);
    let span = g.brace();
    g.finish(d);
    let toward_light = Vec3::new(x?, y?, z?).as_dvec3();
    let length = toward_light.length();
    if !(length > 0.0 && length.is_finite()) {
        d.error(
            span,
            "a directional light's direction `x`, `y`, `z` must not be zero",
            "no direction",
        );
        return None;
    }
    (d.error_count() == errors_before).then_some(DirectionalLight {
        // The light travels away from the point it comes from, toward the scene.
        direction: (-toward_light / length).as_vec3(),
        irradiance: irradiance?,
    })
}

/// A light's energy: `intensity` (a number or an RGB triple) times `color` (the colour rule,
/// default white); zero when there is no `intensity`. `material`, if given, must be `none`.
fn energy(g: &mut Group, d: &mut Diags) -> Option<Vec3> {
    if let Some(m) = g.get("material") {
        none_material(&m, d);
    }
    let intensity_value = g.get("intensity");
    let intensity = g.opt("intensity", d, |v, d| color::quantity(v, d, "intensity"));
    let color_value = g.get("color");
    let tint = g.opt("color", d, |v, d| color::color(v, d, "color"));
    if intensity_value.is_some() && intensity.is_none() || color_value.is_some() && tint.is_none() {
        return None;
    }
    match (intensity, color_value) {
        (Some(i), _) => {
            let energy = i * tint.unwrap_or(Vec3::ONE);
            if !energy.is_finite() {
                d.error(
                    intensity_value.map_or(g.brace(), |v| v.span),
                    "`intensity` times `color` does not fit in a 32-bit float",
                    "too large",
                );
                return None;
            }
            Some(energy)
        }
        (None, Some(c)) => {
            d.warn(
                c.span,
                format!("this {} gives no energy", g.what()),
                "`color` without `intensity`",
                "a light emits only with an `intensity`; its `color` tints it",
            );
            Some(Vec3::ZERO)
        }
        (None, None) => Some(Vec3::ZERO),
    }
}

/// A light's `material`, which may only be `{ name = "none"; }`.
fn none_material(v: &Value, d: &mut Diags) {
    let Some(mut g) = Group::of(v, "a light's `material`", d) else {
        return;
    };
    if let Some(name_value) = g.require("name", d) {
        if let Some(name) = values::name(&name_value, d, "name") {
            if !name.eq_ignore_ascii_case("none") {
                d.push_error(
                    Diagnostic::error(
                        name_value.span,
                        format!("a light's material must be \"none\", found \"{name}\""),
                    )
                    .with_label("not \"none\"".to_string())
                    .with_note(
                        "a light's energy is given by `intensity` and `color`; \
                         for an emitting surface use a primitive with a diffuseLight material"
                            .to_string(),
                    ),
                );
            }
        }
    }
    g.finish(d);
}
