//! The record contract between Rust and WGSL: every `#[repr(C)]` record of `layout::records`
//! (and the frame parameters and accumulation record of `gpu::frame`, the feature sums of
//! `film::features`) has the size and field offsets of its WGSL twin
//! as naga's layouter computes them, and every constant has a WGSL twin of the same name and
//! value. No GPU is needed: the assembled shader is parsed with naga.

use naga::proc::Layouter;
use raytracer::film::features::FeaturePixel;
use raytracer::gpu::dispatch::WORKGROUP_SIZE;
use raytracer::gpu::frame::{AccumulationRecord, FrameParams};
use raytracer::gpu::records::{self, TableAccess};
use raytracer::gpu::shader;
use raytracer::layout::*;
use std::collections::HashMap;
use std::mem::{offset_of, size_of};

#[test]
fn the_sampled_table_form_binds_all_six_tables_as_sampled_textures_line_for_line() {
    // Where a device binds fewer than six storage textures, the kernel reads its record tables
    // as sampled textures: each replacement occurs once a table, the lines stay where they
    // were, and the result is a valid module whose six tables are sampled array textures.
    let tables = TableAccess::STORAGE_TEXTURES as usize;
    for (storage, _) in shader::SAMPLED_TABLES {
        assert_eq!(
            shader::SOURCE.matches(storage).count(),
            tables,
            "{storage:?}"
        );
    }
    let source = shader::source(32, TableAccess::Sampled);
    assert_eq!(source.lines().count(), shader::SOURCE.lines().count());
    let module = naga::front::wgsl::parse_str(&source)
        .unwrap_or_else(|err| panic!("{}", err.emit_to_string(&source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap_or_else(|err| panic!("{}", err.emit_to_string(&source)));
    let sampled = naga::ImageClass::Sampled {
        kind: naga::ScalarKind::Uint,
        multi: false,
    };
    assert_eq!(table_classes(&module), [sampled; 6]);
    let storage = naga::ImageClass::Storage {
        format: naga::StorageFormat::Rgba32Uint,
        access: naga::StorageAccess::LOAD,
    };
    let stored = naga::front::wgsl::parse_str(shader::SOURCE).unwrap();
    assert_eq!(table_classes(&stored), [storage; 6]);
}

/// The image class of each record table's binding in `module`, in `TABLE_NAMES` order.
fn table_classes(module: &naga::Module) -> Vec<naga::ImageClass> {
    let class_of = |name: &str| {
        let (_, var) = module
            .global_variables
            .iter()
            .find(|(_, v)| v.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no binding {name}"));
        match module.types[var.ty].inner {
            naga::TypeInner::Image {
                dim: naga::ImageDimension::D2,
                arrayed: true,
                class,
            } => class,
            ref other => panic!("{name}: {other:?}"),
        }
    };
    records::TABLE_NAMES.into_iter().map(class_of).collect()
}

/// The assembled shader, parsed, with the layout of every type.
struct Wgsl {
    module: naga::Module,
    layouter: Layouter,
}

impl Wgsl {
    fn parse() -> Wgsl {
        let module = naga::front::wgsl::parse_str(shader::SOURCE)
            .unwrap_or_else(|err| panic!("{}", err.emit_to_string(shader::SOURCE)));
        let mut layouter = Layouter::default();
        layouter
            .update(module.to_ctx())
            .expect("every type of a parsed module has a layout");
        Wgsl { module, layouter }
    }

    /// The size and (member name, offset) list of WGSL struct `name`.
    fn record(&self, name: &str) -> (u32, Vec<(String, u32)>) {
        let (handle, ty) = self
            .module
            .types
            .iter()
            .find(|(_, ty)| ty.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no WGSL struct {name}"));
        let naga::TypeInner::Struct { members, .. } = &ty.inner else {
            panic!("WGSL {name} is not a struct");
        };
        let fields = members
            .iter()
            .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
            .collect();
        (self.layouter[handle].size, fields)
    }

    /// Every named WGSL constant with an integer value.
    fn constants(&self) -> HashMap<String, i64> {
        self.module
            .constants
            .iter()
            .filter_map(|(_, c)| {
                let value = match self.module.global_expressions[c.init] {
                    naga::Expression::Literal(naga::Literal::U32(v)) => i64::from(v),
                    naga::Expression::Literal(naga::Literal::I32(v)) => i64::from(v),
                    naga::Expression::Literal(naga::Literal::AbstractInt(v)) => v,
                    _ => return None,
                };
                Some((c.name.clone()?, value))
            })
            .collect()
    }

    /// Every named floating-point constant of the module, by name.
    fn float_constants(&self) -> HashMap<String, f64> {
        self.module
            .constants
            .iter()
            .filter_map(|(_, c)| {
                let value = match self.module.global_expressions[c.init] {
                    naga::Expression::Literal(naga::Literal::F32(v)) => f64::from(v),
                    naga::Expression::Literal(naga::Literal::AbstractFloat(v)) => v,
                    _ => return None,
                };
                Some((c.name.clone()?, value))
            })
            .collect()
    }
}

/// `(field name, byte offset)` of each listed field of a Rust record, in order.
macro_rules! fields {
    ($ty:ty; $($field:ident),+ $(,)?) => {
        vec![$((stringify!($field), offset_of!($ty, $field))),+]
    };
}

/// Asserts that Rust record `name` (of `size` bytes, with `fields`) and its WGSL twin agree.
/// `renames` maps a Rust field name to its WGSL name where the two must differ.
fn check(
    wgsl: &Wgsl,
    name: &str,
    size: usize,
    fields: Vec<(&str, usize)>,
    renames: &[(&str, &str)],
) {
    let (wgsl_size, wgsl_fields) = wgsl.record(name);
    let rust_fields: Vec<(String, u32)> = fields
        .into_iter()
        .map(|(field, offset)| {
            let field = renames
                .iter()
                .find(|(rust, _)| *rust == field)
                .map_or(field, |(_, wgsl)| wgsl);
            (field.to_string(), offset as u32)
        })
        .collect();
    assert_eq!(
        (size as u32, &rust_fields),
        (wgsl_size, &wgsl_fields),
        "{name}: (size, [(field, offset)]) in Rust (left) and WGSL (right)"
    );
}

#[test]
fn every_record_has_the_size_and_offsets_of_its_wgsl_twin() {
    let wgsl = Wgsl::parse();
    check(
        &wgsl,
        "SceneHeader",
        size_of::<SceneHeader>(),
        fields!(SceneHeader; ambient, primitive_count, bounded_count, light_count, node_count,
            width, height, samples, max_depth, seed, env_width, env_height, env_light, _pad_env,
            fog, media, _pad_media),
        &[],
    );
    check(
        &wgsl,
        "CameraRecord",
        size_of::<CameraRecord>(),
        fields!(CameraRecord; origin, lens_radius, to_lower_left, _pad0, horizontal, _pad1,
            vertical, _pad2, u, _pad3, v, _pad4, shutter_open, shutter_close, _pad5),
        &[],
    );
    check(
        &wgsl,
        "PrimitiveRecord",
        size_of::<PrimitiveRecord>(),
        fields!(PrimitiveRecord; kind, material, transform, light, data),
        &[],
    );
    check(
        &wgsl,
        "TransformRecord",
        size_of::<TransformRecord>(),
        fields!(TransformRecord; object_from_world, world_from_object, velocity, moving),
        &[],
    );
    check(
        &wgsl,
        "MaterialRecord",
        size_of::<MaterialRecord>(),
        fields!(MaterialRecord; even, kind, odd, param, texture, scale, _pad, uv_scale,
            uv_offset, image, width, height, wrap, medium, g, _pad_medium),
        &[],
    );
    check(
        &wgsl,
        "LightRecord",
        size_of::<LightRecord>(),
        fields!(LightRecord; kind, primitive, alias_index, alias_prob, p, radius_or_area, e1, pmf, e2,
            point_err, emission, _pad1),
        &[],
    );
    // The WGSL twin of obvhs's node reads its byte arrays as u32 lanes: `e` ([u8; 3]) and
    // `imask` (u8) share the lane `e_imask`, so `imask` is checked apart, as its byte 3.
    check(
        &wgsl,
        "CwBvhNode",
        size_of::<CwBvhNode>(),
        fields!(CwBvhNode; p, e, child_base_idx, primitive_base_idx, child_meta, child_min_x,
            child_max_x, child_min_y, child_max_y, child_min_z, child_max_z),
        &[("e", "e_imask")],
    );
    assert_eq!(offset_of!(CwBvhNode, imask), offset_of!(CwBvhNode, e) + 3);
    check(
        &wgsl,
        "FrameParams",
        size_of::<FrameParams>(),
        fields!(FrameParams; first_sample, sample_count, rect_x, rect_y, rect_width,
            rect_height, band_x, band_y, band_width, features, loop_check, _pad2),
        &[],
    );
    check(
        &wgsl,
        "AccumulationRecord",
        size_of::<AccumulationRecord>(),
        fields!(AccumulationRecord; sum, rays, samples, invalid, overflows, loops_cut),
        &[],
    );
    check(
        &wgsl,
        "FeaturePixel",
        size_of::<FeaturePixel>(),
        fields!(FeaturePixel; albedo, depth, normal, hits, emission, _pad),
        &[],
    );
}

#[test]
fn every_constant_has_a_wgsl_twin_of_the_same_value() {
    let rust: &[(&str, u32)] = &[
        ("NONE", NONE),
        ("SHAPE_SPHERE", SHAPE_SPHERE),
        ("SHAPE_PLANE", SHAPE_PLANE),
        ("SHAPE_CYLINDER", SHAPE_CYLINDER),
        ("SHAPE_LIMITED_CYLINDER", SHAPE_LIMITED_CYLINDER),
        ("SHAPE_CONE", SHAPE_CONE),
        ("SHAPE_LIMITED_CONE", SHAPE_LIMITED_CONE),
        ("SHAPE_CUBOID", SHAPE_CUBOID),
        ("SHAPE_RECT", SHAPE_RECT),
        ("SHAPE_TRIANGLE", SHAPE_TRIANGLE),
        ("SHAPE_MESH", SHAPE_MESH),
        ("SHAPE_KIND_MASK", SHAPE_KIND_MASK),
        ("FLAG_FLIP_FACE", FLAG_FLIP_FACE),
        ("FLAG_SMOOTH", FLAG_SMOOTH),
        ("FLAG_UV", FLAG_UV),
        ("FLAG_FLIP_WINDING", FLAG_FLIP_WINDING),
        ("MATERIAL_LAMBERTIAN", MATERIAL_LAMBERTIAN),
        ("MATERIAL_METAL", MATERIAL_METAL),
        ("MATERIAL_DIELECTRIC", MATERIAL_DIELECTRIC),
        ("MATERIAL_DIFFUSE_LIGHT", MATERIAL_DIFFUSE_LIGHT),
        ("MATERIAL_INTERFACE", MATERIAL_INTERFACE),
        ("MATERIAL_MEDIUM", MATERIAL_MEDIUM),
        ("TEXTURE_SOLID", TEXTURE_SOLID),
        ("TEXTURE_CHECKER", TEXTURE_CHECKER),
        ("TEXTURE_CHECKER_UV", TEXTURE_CHECKER_UV),
        ("TEXTURE_IMAGE", TEXTURE_IMAGE),
        ("TEXTURE_NOISE", TEXTURE_NOISE),
        ("WRAP_REPEAT", WRAP_REPEAT),
        ("WRAP_CLAMP", WRAP_CLAMP),
        ("NOISE_MARBLE", NOISE_MARBLE),
        ("NOISE_SMOOTH", NOISE_SMOOTH),
        ("NOISE_TURBULENCE", NOISE_TURBULENCE),
        ("NOISE_POINTS", NOISE_POINTS),
        ("LIGHT_PARALLELOGRAM", LIGHT_PARALLELOGRAM),
        ("LIGHT_TRIANGLE", LIGHT_TRIANGLE),
        ("LIGHT_SPHERE", LIGHT_SPHERE),
        ("LIGHT_POINT", LIGHT_POINT),
        ("LIGHT_DIRECTIONAL", LIGHT_DIRECTIONAL),
        ("LIGHT_ENVIRONMENT", LIGHT_ENVIRONMENT),
        ("WORKGROUP_SIZE_X", WORKGROUP_SIZE.0),
        ("WORKGROUP_SIZE_Y", WORKGROUP_SIZE.1),
    ];
    let wgsl = Wgsl::parse().constants();
    let mismatches: Vec<String> = rust
        .iter()
        .filter(|(name, value)| wgsl.get(*name) != Some(&i64::from(*value)))
        .map(|(name, value)| format!("{name}: Rust {value}, WGSL {:?}", wgsl.get(*name)))
        .collect();
    assert!(mismatches.is_empty(), "constants disagree: {mismatches:#?}");
}

#[test]
fn every_tracer_constant_has_a_wgsl_twin_of_the_same_value() {
    // The tracing twins draw their random numbers by the same dimensions, cut paths at the
    // same depths and survival, bound their rounding errors with the same unit roundoff and
    // shadow-ray margin, and turn samples into the same fixed-point integers; a constant changed
    // on one side only would trace other paths or sum other numbers, which the image diffs
    // would show less plainly than this.
    use raytracer::cpu::{bvh, integrator, medium, ray, rng};
    use raytracer::film::fixed;
    let integers: &[(&str, u32)] = &[
        ("DIMS_PER_BOUNCE", rng::DIMS_PER_BOUNCE),
        ("DIM_PIXEL_X", rng::DIM_PIXEL_X),
        ("DIM_PIXEL_Y", rng::DIM_PIXEL_Y),
        ("DIM_LENS_U", rng::DIM_LENS_U),
        ("DIM_LENS_V", rng::DIM_LENS_V),
        ("DIM_TIME", rng::DIM_TIME),
        ("DIM_LIGHT_PICK", rng::DIM_LIGHT_PICK),
        ("DIM_LIGHT_ALIAS", rng::DIM_LIGHT_ALIAS),
        ("DIM_LIGHT_U", rng::DIM_LIGHT_U),
        ("DIM_LIGHT_V", rng::DIM_LIGHT_V),
        ("DIM_BSDF_U", rng::DIM_BSDF_U),
        ("DIM_BSDF_V", rng::DIM_BSDF_V),
        ("DIM_BSDF_W", rng::DIM_BSDF_W),
        ("DIM_ROULETTE", rng::DIM_ROULETTE),
        ("DIM_MEDIUM_DISTANCE", rng::DIM_MEDIUM_DISTANCE),
        ("DIM_MEDIUM_PHASE_U", rng::DIM_MEDIUM_PHASE_U),
        ("DIM_MEDIUM_PHASE_V", rng::DIM_MEDIUM_PHASE_V),
        ("MEDIUM_CROSSINGS", medium::MEDIUM_CROSSINGS),
        ("ROULETTE_DEPTH", integrator::ROULETTE_DEPTH),
        ("BVH_STACK_SIZE", bvh::STACK_SIZE as u32),
        ("RECORD_ROW_BITS", raytracer::gpu::records::RECORD_ROW_BITS),
        (
            "RECORD_PAGE_BITS",
            raytracer::gpu::records::RECORD_PAGE_BITS,
        ),
    ];
    let floats: &[(&str, f32)] = &[
        ("T_FAR", ray::T_FAR),
        ("UNIT_ROUNDOFF", ray::UNIT_ROUNDOFF),
        ("SHADOW_EPSILON", ray::SHADOW_EPSILON),
        ("ROULETTE_MAX_SURVIVAL", integrator::ROULETTE_MAX_SURVIVAL),
        ("SQRT_2", std::f32::consts::SQRT_2),
        ("LN_2", std::f32::consts::LN_2),
        ("FIXED_SCALE", fixed::FIXED_SCALE),
        ("MAX_SAMPLE_RADIANCE", fixed::MAX_SAMPLE_RADIANCE),
        ("PLANE_TILE", raytracer::layout::PLANE_TILE),
    ];
    let wgsl = Wgsl::parse();
    let (ints, fl) = (wgsl.constants(), wgsl.float_constants());
    let mut mismatches: Vec<String> = integers
        .iter()
        .filter(|(name, value)| ints.get(*name) != Some(&i64::from(*value)))
        .map(|(name, value)| format!("{name}: Rust {value}, WGSL {:?}", ints.get(*name)))
        .collect();
    // Compared as f32: the WGSL literal is parsed to the nearest f32 as the shader uses it.
    mismatches.extend(
        floats
            .iter()
            .filter(|(name, value)| fl.get(*name).map(|&v| v as f32) != Some(*value))
            .map(|(name, value)| format!("{name}: Rust {value:e}, WGSL {:?}", fl.get(*name))),
    );
    assert!(
        mismatches.is_empty(),
        "tracer constants disagree: {mismatches:#?}"
    );
}

#[test]
fn every_kernel_flag_is_a_wgsl_override_that_defaults_to_on_and_no_other() {
    // `layout::variant::FLAGS` names the pipeline-overridable constants the GPU side sets for
    // each scene; WGSL gates code by them. A flag without its override would fail pipeline
    // creation; an override without its flag would never be switched off.
    use raytracer::layout::variant::FLAGS;
    let wgsl = Wgsl::parse();
    let module = &wgsl.module;
    let mut overrides: Vec<(String, bool)> = module
        .overrides
        .iter()
        .map(|(_, o)| {
            let default = o.init.map(|init| &module.global_expressions[init]);
            let on = matches!(default, Some(naga::Expression::Literal(naga::Literal::Bool(true))));
            assert!(
                matches!(module.types[o.ty].inner, naga::TypeInner::Scalar(s) if s.kind == naga::ScalarKind::Bool),
                "{:?} is not a bool",
                o.name
            );
            (o.name.clone().unwrap_or_default(), on)
        })
        .collect();
    overrides.sort();
    let mut flags: Vec<(String, bool)> = FLAGS.iter().map(|(n, _)| (n.to_string(), true)).collect();
    flags.sort();
    assert_eq!(
        flags, overrides,
        "FLAGS (left) and the WGSL overrides, with their defaults"
    );
}

#[test]
fn each_stack_size_gives_a_kernel_with_that_stack_line_for_line() {
    // The source holds the largest stack (the twin of cpu::bvh::STACK_SIZE, checked above);
    // a scene's kernel replaces that one line, so its lines still map back to the files.
    use raytracer::layout::bvh::stack_entries;
    let mut sizes: Vec<u32> = (0..=40).map(stack_entries).collect();
    sizes.dedup();
    assert_eq!(sizes, [8, 16, 24, 32]);
    for stack in sizes {
        let source = shader::source(stack, TableAccess::Storage);
        assert_eq!(source.lines().count(), shader::SOURCE.lines().count());
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|err| panic!("{}", err.emit_to_string(&source)));
        let size = module
            .constants
            .iter()
            .find(|(_, c)| c.name.as_deref() == Some("BVH_STACK_SIZE"))
            .map(|(_, c)| module.global_expressions[c.init].clone());
        assert!(
            matches!(size, Some(naga::Expression::Literal(naga::Literal::U32(n))) if n == stack),
            "stack {stack}: {size:?}"
        );
    }
}
