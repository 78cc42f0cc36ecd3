//! The `primitives` section: its lists (plural or singular names), and each entry's shape,
//! material and transform, turned into objects in file order.

use super::diags::Diags;
use super::group::{self, Group};
use super::material;
use super::meshes::{mesh_entry, ModelCache, ModelFiles};
use super::transform;
use super::values::{self, Bound};
use crate::config::{Diagnostic, Setting, Span, Value, ValueKind};
use crate::scene::{
    Axis, Material, MaterialId, Mesh, MeshInstance, Object, Shape, Singular, Texture, Transform,
    MAX_CONDITION,
};
use glam::{Affine3A, Vec3};
use std::collections::HashMap;

/// The kinds of primitive list, each with its plural and singular spelling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Kind {
    Sphere,
    Plane,
    Cylinder,
    Cone,
    Cube,
    LimitedCylinder,
    LimitedCone,
    Rect(Axis),
    Triangle,
}

/// Every list name the section accepts: (plural, singular, kind).
const LISTS: [(&str, &str, Kind); 11] = [
    ("spheres", "sphere", Kind::Sphere),
    ("planes", "plane", Kind::Plane),
    ("cylinders", "cylinder", Kind::Cylinder),
    ("cones", "cone", Kind::Cone),
    ("cubes", "cube", Kind::Cube),
    ("limitedCylinders", "limitedCylinder", Kind::LimitedCylinder),
    ("limitedCones", "limitedCone", Kind::LimitedCone),
    ("XYrectangles", "XYrectangle", Kind::Rect(Axis::Z)),
    ("XZrectangles", "XZrectangle", Kind::Rect(Axis::Y)),
    ("YZrectangles", "YZrectangle", Kind::Rect(Axis::X)),
    ("triangles", "triangle", Kind::Triangle),
];

/// The objects of the scene and the materials they index.
#[derive(Default)]
pub struct Primitives {
    pub objects: Vec<Object>,
    pub materials: Vec<Material>,
    /// Identical materials share one slot: the key is the material's bit pattern.
    index: HashMap<Vec<u32>, MaterialId>,
    /// The meshes of the `meshes` list, each model file's stored once.
    pub meshes: Vec<Mesh>,
    pub instances: Vec<MeshInstance>,
    /// The model files read, by display name.
    pub models: ModelCache,
}

/// The `meshes` list's plural and singular names.
const MESHES: (&str, &str) = ("meshes", "mesh");

impl Primitives {
    /// The id of `material`, adding it unless an identical one is already there.
    pub fn intern(&mut self, material: Material) -> MaterialId {
        let key = material_key(&material);
        if let Some(&id) = self.index.get(&key) {
            return id;
        }
        let id = MaterialId(self.materials.len() as u32);
        self.materials.push(material);
        self.index.insert(key, id);
        id
    }
}

/// Reads the `primitives` section; model files named by `meshes` are read through `files`.
pub fn primitives(v: &Value, d: &mut Diags, files: ModelFiles) -> Primitives {
    let mut out = Primitives::default();
    let ValueKind::Group(settings) = &v.kind else {
        Group::of(v, "`primitives`", d);
        return out;
    };
    // Every entry of every list, so that the objects are allocated once (a scene of a million
    // triangles holds a million objects).
    let entry_count = settings.iter().map(|s| list_len(&s.value)).sum();
    out.objects.reserve_exact(entry_count);
    let mut first_of: HashMap<Option<Kind>, Setting> = HashMap::new();
    for setting in settings {
        if setting.name == MESHES.0 || setting.name == MESHES.1 {
            given_twice(&mut first_of, None, MESHES, setting, d);
            for entry_value in entries(&setting.value, MESHES.0, d) {
                mesh_entry(&entry_value, d, &mut out, files);
            }
            continue;
        }
        let Some(&(plural, singular, kind)) = LISTS
            .iter()
            .find(|(p, s, _)| setting.name == *p || setting.name == *s)
        else {
            // Every accepted list name, plural then singular, for the suggestion.
            let names: Vec<&str> = (LISTS.iter().map(|l| l.0))
                .chain([MESHES.0])
                .chain(LISTS.iter().map(|l| l.1))
                .chain([MESHES.1])
                .collect();
            group::unknown_key(&setting, "`primitives`", &names, d);
            continue;
        };
        given_twice(&mut first_of, Some(kind), (plural, singular), setting, d);
        for entry_value in entries(&setting.value, plural, d) {
            if let Some(object) = entry(&entry_value, kind, singular, d, &mut out) {
                out.objects.push(object);
            }
        }
    }
    out
}

/// Records an error when a list of `kind` (None: `meshes`) was given before, under either of
/// its names.
fn given_twice<'d>(
    first_of: &mut HashMap<Option<Kind>, Setting<'d>>,
    kind: Option<Kind>,
    (plural, singular): (&str, &str),
    setting: Setting<'d>,
    d: &mut Diags,
) {
    if let Some(first) = first_of.get(&kind) {
        d.push_error(
            Diagnostic::error(
                setting.name_span,
                format!("`{plural}` is given twice (`{singular}` is the same list)"),
            )
            .with_label("a second list of the same kind".to_string())
            .with_note(format!(
                "`{}` was first given at {}; put all entries in one list",
                first.name,
                d.place(first.name_span)
            )),
        );
    } else {
        first_of.insert(kind, setting);
    }
}

/// How many entries the list `v` holds (an upper bound: some may be skipped or wrong).
fn list_len(v: &Value) -> usize {
    match &v.kind {
        ValueKind::List(items) => items.len(),
        _ => 1,
    }
}

/// The entries of a list: a list of groups, a single group, or an empty array.
fn entries<'a>(v: &Value<'a>, plural: &str, d: &mut Diags) -> Vec<Value<'a>> {
    match &v.kind {
        ValueKind::List(items) => items.iter().collect(),
        ValueKind::Group(_) => vec![*v],
        ValueKind::Array(items) if items.is_empty() => Vec::new(),
        _ => {
            d.push_error(
                Diagnostic::error(
                    v.span,
                    format!(
                        "`{plural}` must be a list ( {{ ... }}, ... ), found {}",
                        values::a(v)
                    ),
                )
                .with_label("expected a list of groups".to_string())
                .with_note(
                    "write each entry as a group in parentheses: ( { ... }, { ... } )".to_string(),
                ),
            );
            Vec::new()
        }
    }
}

/// Reads one entry into an object; `None` when it has an error (recorded) or is skipped (a
/// degenerate triangle, with a warning).
fn entry(v: &Value, kind: Kind, what: &str, d: &mut Diags, out: &mut Primitives) -> Option<Object> {
    let errors_before = d.error_count();
    let mut g = Group::of(v, format!("`{what}`"), d)?;
    let shape = shape(&mut g, kind, d);
    let material = match g.get("medium") {
        Some(medium) => medium_boundary(&mut g, &medium, kind, d),
        None => material::entry_material(&mut g, d),
    };
    let transform_value = g.get("transform");
    let ops = g.opt("transform", d, transform::transform);
    let velocity = g.opt("velocity", d, super::motion::velocity);
    let brace = g.brace();
    g.finish(d);
    let (world_from_object, flip_face) = Transform::compose(ops.as_deref().unwrap_or(&[]));
    if let (Some(tv), Some(_)) = (transform_value, &ops) {
        invertible(&world_from_object, tv.span, d);
    }
    if d.error_count() > errors_before {
        return None;
    }
    let (shape, material) = (shape?, material?);
    if !reference_points(&shape)
        .iter()
        .all(|&p| values::within_world(world_from_object.transform_point3(p)))
    {
        d.push_error(
            Diagnostic::error(
                brace,
                format!("this {what} reaches too far from the origin"),
            )
            .with_label("too large or too far away".to_string())
            .with_note(format!(
                "every shape must lie within {:e} scene units of the origin, after its transform",
                values::MAX_COORDINATE
            )),
        );
        return None;
    }
    let object = Object::placed(shape, out.intern(material), world_from_object, flip_face);
    Some(object.moving(velocity.unwrap_or(Vec3::ZERO)))
}

/// The material of an entry with a `medium`: its boundary, which must close (not a plane,
/// rectangle or triangle), is index-matched when the entry gives no `material` (nor a
/// shape-level `color`), or a Dielectric filled with the medium. Other materials are opaque:
/// no ray could enter the medium, so they are an error.
fn medium_boundary(g: &mut Group, v: &Value, kind: Kind, d: &mut Diags) -> Option<Material> {
    let medium = super::medium::medium(v, d, "medium");
    if matches!(kind, Kind::Plane | Kind::Rect(_) | Kind::Triangle) {
        d.push_error(
            Diagnostic::error(v.span, "a medium needs a closed boundary".to_string())
                .with_label("on a shape with no inside".to_string())
                .with_note(
                    "give `medium` to a sphere, cube, cylinder, cone, limitedCylinder or \
                     limitedCone"
                        .to_string(),
                ),
        );
        return None;
    }
    if g.get("material").is_none() && g.get("color").is_none() {
        return Some(Material::MediumBoundary {
            ref_idx: None,
            medium: medium?,
        });
    }
    let material = material::entry_material(g, d)?;
    let Material::Dielectric { ref_idx } = material else {
        d.push_error(
            Diagnostic::error(
                v.span,
                "a medium's boundary must be a Dielectric or have no material".to_string(),
            )
            .with_label("inside an opaque surface".to_string())
            .with_note(
                "no ray enters a Lambertian, Metal or diffuseLight surface; leave out \
                 `material` for an invisible boundary, or make it a Dielectric"
                    .to_string(),
            ),
        );
        return None;
    };
    Some(Material::MediumBoundary {
        ref_idx: Some(ref_idx),
        medium: medium?,
    })
}

/// Records an error at `span` (a `transform` value) when the renderers could not invert its
/// composed matrix (the test `layout` makes, `Transform::invert`).
pub(super) fn invertible(world_from_object: &Affine3A, span: Span, d: &mut Diags) {
    let (message, label) = match Transform::invert(world_from_object) {
        Ok(_) => return,
        Err(Singular::IllConditioned(c)) if c.is_infinite() => (
            "the transform is not invertible".to_string(),
            "its matrix has a zero determinant: a zero scale, or scales whose product \
             underflows 32-bit floats"
                .to_string(),
        ),
        Err(Singular::IllConditioned(c)) => (
            format!("the transform is not invertible in 32-bit floats (condition number {c:.2e})"),
            "it stretches the shape far more in one direction than in another".to_string(),
        ),
        Err(Singular::OutOfRange) => (
            "the transform is out of range: it or its inverse does not fit 32-bit floats"
                .to_string(),
            "too large a scale, or too small a one with a large move".to_string(),
        ),
    };
    d.push_error(
        Diagnostic::error(span, message)
            .with_label(label)
            .with_note(format!(
                "the composed transform's condition number ‖M‖·‖M⁻¹‖ must be at most {:.2e} \
                 (2^23), and its inverse must fit 32-bit floats",
                MAX_CONDITION
            )),
    );
}

/// A required coordinate or length.
fn num(g: &mut Group, key: &'static str, d: &mut Diags) -> Option<f32> {
    g.req(key, d, values::float)
}

/// A required length > 0.
fn positive(g: &mut Group, key: &'static str, d: &mut Diags) -> Option<f32> {
    g.req(key, d, |v, d| values::bounded(v, d, key, Bound::Positive))
}

/// The position `x`, `y`, `z` written at the top of an entry.
fn position(g: &mut Group, d: &mut Diags) -> Option<Vec3> {
    let x = num(g, "x", d);
    let y = num(g, "y", d);
    let z = num(g, "z", d);
    Some(Vec3::new(x?, y?, z?))
}

/// A required point `{ x; y; z; }`.
fn point(g: &mut Group, key: &'static str, d: &mut Diags) -> Option<Vec3> {
    g.req(key, d, |v, d| values::vec3(v, d, &format!("`{key}`"), None))
}

/// Reads the shape keys of an entry of `kind`.
fn shape(g: &mut Group, kind: Kind, d: &mut Diags) -> Option<Shape> {
    match kind {
        Kind::Sphere => {
            let center = position(g, d);
            let radius = positive(g, "r", d);
            Some(Shape::Sphere {
                center: center?,
                radius: radius?,
            })
        }
        Kind::Plane => {
            let axis = g.req("axis", d, axis);
            let position = num(g, "position", d);
            Some(Shape::Plane {
                axis: axis?,
                position: position?,
            })
        }
        Kind::Cylinder => {
            let center = position(g, d);
            let radius = positive(g, "r", d);
            Some(Shape::Cylinder {
                center: center?,
                radius: radius?,
            })
        }
        Kind::LimitedCylinder => {
            let center = position(g, d);
            let radius = positive(g, "r", d);
            let height = positive(g, "height", d);
            Some(Shape::LimitedCylinder {
                center: center?,
                radius: radius?,
                height: height?,
            })
        }
        Kind::Cone => {
            let center = position(g, d);
            let radius = positive(g, "r", d);
            // Without `height` the apex is `r` above the centre: a half-angle of 45 degrees.
            let height = g.opt("height", d, |v, d| {
                values::bounded(v, d, "height", Bound::Positive)
            });
            let height_bad = g.get("height").is_some() && height.is_none();
            let radius = radius?;
            if height_bad {
                return None;
            }
            Some(Shape::Cone {
                center: center?,
                radius,
                height: height.unwrap_or(radius),
            })
        }
        Kind::LimitedCone => {
            let center = position(g, d);
            let radius = positive(g, "r", d);
            let height = positive(g, "height", d);
            Some(Shape::LimitedCone {
                center: center?,
                radius: radius?,
                height: height?,
            })
        }
        Kind::Cube => {
            let min = point(g, "p0", d);
            let max = point(g, "p1", d);
            let (min, max) = (min?, max?);
            if !min.cmplt(max).all() {
                let p1 = g.get("p1").map_or(g.span(), |v| v.span);
                d.push_error(
                    Diagnostic::error(
                        p1,
                        format!(
                            "`p1` must be greater than `p0` in every component: p0 = ({}, {}, {}), p1 = ({}, {}, {})",
                            min.x, min.y, min.z, max.x, max.y, max.z
                        ),
                    )
                    .with_label("not above p0 in every component".to_string())
                    .with_note("`p0` is the lowest corner of the cube and `p1` the highest".to_string()),
                );
                return None;
            }
            Some(Shape::Cuboid { min, max })
        }
        Kind::Rect(normal) => {
            let (u, v) = match normal {
                Axis::Z => (["x0", "x1"], ["y0", "y1"]),
                Axis::Y => (["x0", "x1"], ["z0", "z1"]),
                Axis::X => (["y0", "y1"], ["z0", "z1"]),
            };
            let u0 = num(g, u[0], d);
            let u1 = num(g, u[1], d);
            let v0 = num(g, v[0], d);
            let v1 = num(g, v[1], d);
            let k = num(g, "k", d);
            let (u0, u1, v0, v1, k) = (u0?, u1?, v0?, v1?, k?);
            let u_ok = ordered(g, u, u0, u1, d);
            let v_ok = ordered(g, v, v0, v1, d);
            (u_ok && v_ok).then_some(Shape::Rect {
                normal,
                u0,
                u1,
                v0,
                v1,
                k,
            })
        }
        Kind::Triangle => {
            let a = point(g, "pa", d);
            let b = point(g, "pb", d);
            let c = point(g, "pc", d);
            let (a, b, c) = (a?, b?, c?);
            if crate::scene::model::is_degenerate(a, b, c) {
                d.warn(
                    g.brace(),
                    "degenerate triangle: its three points are on one line",
                    "zero area",
                    "it can never be hit, so it is left out of the scene",
                );
                return None;
            }
            Some(Shape::Triangle { a, b, c })
        }
    }
}

/// Points that bound a shape in object space (the corners of its box, for a bounded shape) or
/// that define it (for an unbounded one): where they land in the world says how far it reaches.
fn reference_points(shape: &Shape) -> Vec<Vec3> {
    let corners = |(lo, hi): (Vec3, Vec3)| -> Vec<Vec3> {
        (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect()
    };
    match *shape {
        Shape::Triangle { a, b, c } => vec![a, b, c],
        Shape::Plane { axis, position } => {
            let mut p = Vec3::ZERO;
            p[axis.index()] = position;
            vec![p]
        }
        // The unbounded shapes are defined by the box of their base circle (and, for a cone,
        // its apex).
        Shape::Cylinder { center, radius } => corners((center - radius, center + radius)),
        Shape::Cone {
            center,
            radius,
            height,
        } => corners((
            center - Vec3::new(radius, 0.0, radius),
            center + Vec3::new(radius, height, radius),
        )),
        _ => corners(
            shape
                .object_bounds()
                .expect("every shape but planes, cylinders and cones is bounded"),
        ),
    }
}

/// Checks `lo < hi` for the bounds named `keys`, recording an error at the upper one.
fn ordered(g: &mut Group, keys: [&'static str; 2], lo: f32, hi: f32, d: &mut Diags) -> bool {
    if lo < hi {
        return true;
    }
    let span = g.get(keys[1]).map_or(g.span(), |v| v.span);
    d.error(
        span,
        format!(
            "`{}` must be greater than `{}`, found {hi} ≤ {lo}",
            keys[1], keys[0]
        ),
        format!("not above `{}`", keys[0]),
    );
    false
}

/// `axis = "X" | "Y" | "Z"`, in either case, quoted or bare.
fn axis(v: &Value, d: &mut Diags) -> Option<Axis> {
    let name = values::name(v, d, "axis")?;
    match name.to_ascii_uppercase().as_str() {
        "X" => Some(Axis::X),
        "Y" => Some(Axis::Y),
        "Z" => Some(Axis::Z),
        _ => {
            d.error(
                v.span,
                format!("`axis` must be \"X\", \"Y\" or \"Z\", found \"{name}\""),
                "not an axis",
            );
            None
        }
    }
}

/// The bit pattern of a material, equal exactly when the materials are identical (so that
/// -0 and 0 stay apart, which is harmless: they are merely not shared).
fn material_key(m: &Material) -> Vec<u32> {
    fn texture(t: &Texture, out: &mut Vec<u32>) {
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        match t {
            Texture::Solid(c) => out.extend([0, c.x.to_bits(), c.y.to_bits(), c.z.to_bits()]),
            Texture::Checker {
                even,
                odd,
                scale,
                space,
            } => {
                out.extend([1, *space as u32, scale.to_bits()]);
                out.extend(bits(&even.to_array()));
                out.extend(bits(&odd.to_array()));
            }
            Texture::Image {
                image,
                factor,
                wrap,
                scale,
                offset,
            } => {
                out.extend([2, image.0, *wrap as u32]);
                out.extend(bits(&factor.to_array()));
                out.extend(bits(&scale.to_array()));
                out.extend(bits(&offset.to_array()));
            }
            Texture::Noise {
                color,
                scale,
                pattern,
            } => {
                out.extend([3, scale.to_bits(), *pattern as u32]);
                out.extend(bits(&color.to_array()));
            }
        }
    }
    let mut out = Vec::with_capacity(10);
    match m {
        Material::Lambertian { albedo } => {
            out.push(0);
            texture(albedo, &mut out);
        }
        Material::Metal { albedo, fuzz } => {
            out.extend([1, fuzz.to_bits()]);
            texture(albedo, &mut out);
        }
        Material::Dielectric { ref_idx } => out.extend([2, ref_idx.to_bits()]),
        Material::DiffuseLight { emit } => {
            out.push(3);
            texture(emit, &mut out);
        }
        Material::MediumBoundary { ref_idx, medium } => {
            out.extend([4, ref_idx.map_or(u32::MAX, f32::to_bits)]);
            out.extend([medium.density, medium.g].map(f32::to_bits));
            texture(&medium.albedo, &mut out);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::LISTS;
    use crate::scene::Shape;

    /// The loader's table and the scene model's list names must name the same lists in the same
    /// order, or `check`'s summary would count shapes under names the loader does not accept.
    #[test]
    fn the_loader_accepts_every_list_the_scene_model_names() {
        let plurals: Vec<&str> = LISTS.iter().map(|l| l.0).collect();
        assert_eq!(plurals, Shape::LIST_NAMES);
    }
}
