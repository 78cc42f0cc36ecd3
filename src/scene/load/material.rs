//! The `material` of a primitive (Lambertian, Metal, Dielectric, diffuseLight, names matched
//! case-insensitively) and its colour: `color`, `albedo`, a `texture` group (`solidColor` or
//! `checker`), or failing those the shape-level `color` written beside the material.

use super::color;
use super::diags::Diags;
use super::group::{quoted_list, Group};
use super::suggest;
use super::values::{self, Bound};
use crate::config::{Diagnostic, Span, Value};
use crate::scene::{CheckerSpace, Material, NoisePattern, Texture, Wrap};
use glam::{Vec2, Vec3};

/// The material names, as the format spells them.
const MATERIALS: [&str; 4] = ["Lambertian", "Metal", "Dielectric", "diffuseLight"];

/// The texture names, as the format spells them.
const TEXTURES: [&str; 4] = ["solidColor", "checker", "image", "noise"];

/// A `color` written at the shape level, beside the material: its value, and the colour when
/// it read cleanly.
#[derive(Clone, Copy)]
pub struct ShapeColor<'a> {
    pub value: Value<'a>,
    pub color: Option<Vec3>,
}

/// Reads the material of a primitive entry: its `material` group, or a Lambertian of the
/// shape-level `color` when there is no `material`.
pub fn entry_material(g: &mut Group, d: &mut Diags) -> Option<Material> {
    let shape = g.get("color").map(|value| ShapeColor {
        value,
        color: color::color(&value, d, "color"),
    });
    match (g.get("material"), shape) {
        (Some(m), shape) => material(&m, d, shape),
        (None, Some(shape)) => shape.color.map(|c| Material::Lambertian {
            albedo: Texture::Solid(c),
        }),
        (None, None) => {
            g.require("material", d);
            None
        }
    }
}

/// Reads a `material` group; `shape` is the shape-level colour, used when the material gives
/// none of its own and ignored (with a warning) when it does.
pub fn material(v: &Value, d: &mut Diags, shape: Option<ShapeColor>) -> Option<Material> {
    let mut g = Group::of(v, "`material`", d)?;
    let name_value = g.require("name", d)?;
    let name = values::name(&name_value, d, "name")?;
    let Some(kind) = MATERIALS.iter().find(|m| m.eq_ignore_ascii_case(&name)) else {
        unknown_name(name_value.span, "material", &name, &MATERIALS, d);
        return None;
    };
    g.rename(format!("the {kind} material"));
    let errors_before = d.error_count();
    let material = match *kind {
        "Lambertian" => {
            let albedo = surface_color(&mut g, d, shape, "Lambertian", false);
            g.finish(d);
            Material::Lambertian { albedo: albedo? }
        }
        "Metal" => {
            let albedo = surface_color(&mut g, d, shape, "Metal", false);
            let fuzz = g
                .opt("fuzz", d, |v, d| values::bounded(v, d, "fuzz", Bound::Unit))
                .unwrap_or(0.0);
            g.finish(d);
            Material::Metal {
                albedo: albedo?,
                fuzz,
            }
        }
        "Dielectric" => {
            let ref_idx = g.req("refIdx", d, |v, d| {
                values::bounded(v, d, "refIdx", Bound::Positive)
            });
            g.finish(d);
            if let Some(shape) = shape {
                ignored_shape_color(shape, "a Dielectric material has no colour", d);
            }
            Material::Dielectric { ref_idx: ref_idx? }
        }
        "diffuseLight" => {
            let emit = surface_color(&mut g, d, shape, "diffuseLight", true);
            g.finish(d);
            Material::DiffuseLight { emit: emit? }
        }
        _ => unreachable!("MATERIALS lists exactly the four names matched above"),
    };
    (d.error_count() == errors_before).then_some(material)
}

/// The colour of a material that has one: its own (`color`, `albedo` or `texture`, only one),
/// else the shape-level colour, else an error. `emitter` lifts the albedo bound of 1.
fn surface_color(
    g: &mut Group,
    d: &mut Diags,
    shape: Option<ShapeColor>,
    kind: &str,
    emitter: bool,
) -> Option<Texture> {
    let given: Vec<(&'static str, Value)> = ["color", "albedo", "texture"]
        .into_iter()
        .filter_map(|key| g.get(key).map(|v| (key, v)))
        .collect();
    if let [(first, _), (second, second_value), ..] = given[..] {
        d.push_error(
            Diagnostic::error(
                second_value.span,
                format!("the {kind} material gives its colour twice: `{first}` and `{second}`"),
            )
            .with_label("a second colour".to_string())
            .with_note("give only one of `color`, `albedo` and `texture`".to_string()),
        );
        return None;
    }
    match (given.first(), shape) {
        (Some(&(key, v)), shape) => {
            if let Some(shape) = shape {
                ignored_shape_color(shape, "the material gives its own colour", d);
            }
            if key == "texture" {
                texture(&v, d, emitter)
            } else {
                surface_solid(&v, d, key, emitter).map(Texture::Solid)
            }
        }
        (None, Some(shape)) => shape.color.map(Texture::Solid),
        (None, None) => {
            d.push_error(
                Diagnostic::error(g.brace(), format!("the {kind} material has no colour"))
                    .with_label("no `color`, `albedo` or `texture`".to_string())
                    .with_note(
                        "give `color`, `albedo` or `texture` in the material, \
                         or `color` beside it"
                            .to_string(),
                    ),
            );
            None
        }
    }
}

/// One colour of a surface: an emitter's radiance is unbounded, an albedo warns above 1.
fn surface_solid(v: &Value, d: &mut Diags, key: &str, emitter: bool) -> Option<Vec3> {
    if emitter {
        color::color(v, d, key)
    } else {
        color::albedo(v, d, key)
    }
}

/// `texture = { name = "solidColor"; color; }`,
/// `texture = { name = "checker"; even; odd; scale; space; }` (scale > 0, default 1; space
/// "world" (default) or "uv"), `texture = { name = "image"; file; factor; wrap; scale; offset; }`
/// or `texture = { name = "noise"; color; scale; }`.
pub fn texture(v: &Value, d: &mut Diags, emitter: bool) -> Option<Texture> {
    let mut g = Group::of(v, "`texture`", d)?;
    let name_value = g.require("name", d)?;
    let name = values::name(&name_value, d, "name")?;
    let Some(kind) = TEXTURES.iter().find(|t| t.eq_ignore_ascii_case(&name)) else {
        unknown_name(name_value.span, "texture", &name, &TEXTURES, d);
        return None;
    };
    g.rename(format!("the {kind} texture"));
    let errors_before = d.error_count();
    let texture = match *kind {
        "solidColor" => {
            let c = g.req("color", d, |v, d| surface_solid(v, d, "color", emitter));
            Texture::Solid(c?)
        }
        "checker" => checker(&mut g, d, emitter)?,
        "image" => image(&mut g, d, emitter)?,
        "noise" => {
            let color = g.opt("color", d, |v, d| surface_solid(v, d, "color", emitter));
            let scale = g.opt("scale", d, |v, d| {
                values::bounded(v, d, "scale", Bound::Positive)
            });
            let pattern = g.opt("pattern", d, |v, d| {
                one_of(
                    v,
                    d,
                    "pattern",
                    &[
                        ("marble", NoisePattern::Marble),
                        ("smooth", NoisePattern::Smooth),
                        ("turbulence", NoisePattern::Turbulence),
                    ],
                )
            });
            Texture::Noise {
                color: color.unwrap_or(Vec3::ONE),
                scale: scale.unwrap_or(1.0),
                pattern: pattern.unwrap_or(NoisePattern::Marble),
            }
        }
        _ => unreachable!("TEXTURES lists exactly the names matched above"),
    };
    g.finish(d);
    (d.error_count() == errors_before).then_some(texture)
}

/// The fields of a `checker` texture.
fn checker(g: &mut Group, d: &mut Diags, emitter: bool) -> Option<Texture> {
    let even = g.req("even", d, |v, d| surface_solid(v, d, "even", emitter));
    let odd = g.req("odd", d, |v, d| surface_solid(v, d, "odd", emitter));
    let scale = g.opt("scale", d, |v, d| {
        values::bounded(v, d, "scale", Bound::Positive)
    });
    let space = g.opt("space", d, |v, d| {
        one_of(
            v,
            d,
            "space",
            &[("world", CheckerSpace::World), ("uv", CheckerSpace::Uv)],
        )
    });
    Some(Texture::Checker {
        even: even?,
        odd: odd?,
        scale: scale.unwrap_or(1.0),
        space: space.unwrap_or(CheckerSpace::World),
    })
}

/// The fields of an `image` texture; the file is read after the sections.
fn image(g: &mut Group, d: &mut Diags, emitter: bool) -> Option<Texture> {
    let file = g.req("file", d, |v, d| {
        values::name(v, d, "file").map(|f| (f, v.span))
    });
    let factor = g.opt("factor", d, |v, d| surface_solid(v, d, "factor", emitter));
    let wrap = g.opt("wrap", d, |v, d| {
        one_of(
            v,
            d,
            "wrap",
            &[("repeat", Wrap::Repeat), ("clamp", Wrap::Clamp)],
        )
    });
    let scale = g.opt("scale", d, |v, d| uv_pair(v, d, "scale", 1.0));
    let offset = g.opt("offset", d, |v, d| uv_pair(v, d, "offset", 0.0));
    let (file, span) = file?;
    Some(Texture::Image {
        image: d.request_image(file, span),
        factor: factor.unwrap_or(Vec3::ONE),
        wrap: wrap.unwrap_or(Wrap::Repeat),
        scale: scale.unwrap_or(Vec2::ONE),
        offset: offset.unwrap_or(Vec2::ZERO),
    })
}

/// A pair of texture coordinates: `{ u = ...; v = ...; }` (a missing one is `default`), or
/// one number for both.
fn uv_pair(v: &Value, d: &mut Diags, key: &str, default: f32) -> Option<Vec2> {
    if !matches!(v.kind, crate::config::ValueKind::Group(_)) {
        return values::float(v, d).map(Vec2::splat);
    }
    let mut g = Group::of(v, format!("`{key}`"), d)?;
    let u = g.opt("u", d, values::float);
    let w = g.opt("v", d, values::float);
    let bad = (g.get("u").is_some() && u.is_none()) || (g.get("v").is_some() && w.is_none());
    g.finish(d);
    (!bad).then(|| Vec2::new(u.unwrap_or(default), w.unwrap_or(default)))
}

/// One of the names `choices` (case-insensitive), as its value.
fn one_of<T: Copy>(v: &Value, d: &mut Diags, key: &str, choices: &[(&str, T)]) -> Option<T> {
    let name = values::name(v, d, key)?;
    if let Some(&(_, t)) = choices.iter().find(|c| c.0.eq_ignore_ascii_case(&name)) {
        return Some(t);
    }
    let names: Vec<&str> = choices.iter().map(|c| c.0).collect();
    d.error(
        v.span,
        format!(
            "`{key}` must be one of {}, found \"{name}\"",
            quoted_list(&names)
        ),
        format!("not a {key}"),
    );
    None
}

/// Warns that a shape-level `color` has no effect, and why.
fn ignored_shape_color(shape: ShapeColor, why: &str, d: &mut Diags) {
    d.warn(
        shape.value.span,
        "this shape-level `color` is ignored",
        why,
        "a `color` beside the material is used only when the material has no colour of its own",
    );
}

/// Records an unknown material or texture name, with the closest known one.
pub fn unknown_name(span: Span, what: &str, name: &str, known: &[&str], d: &mut Diags) {
    let note = match suggest::closest(name, known) {
        Some(close) => format!("did you mean `{close}`?"),
        None => format!("the {what}s are {}", quoted_list(known)),
    };
    d.push_error(
        Diagnostic::error(span, format!("unknown {what} `{name}`"))
            .with_label(format!("not a {what}"))
            .with_note(note),
    );
}
