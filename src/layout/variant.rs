//! What a scene's buffers use, for the specialised kernel: which shape, material, texture and
//! light kinds occur, whether there are unbounded primitives, media or moving transforms, and
//! the traversal stack its trees need. The GPU side builds one pipeline per `Variant` (each flag an `override` of
//! `shaders/*.wgsl`, the stack size the array length of `shaders/bvh.wgsl`), so that code a
//! scene cannot reach is not compiled; the CPU twin walks with the same stack. Computed in one
//! place, from the buffers alone; it knows nothing of devices.
//!
//! A new feature that the kernel can leave out gets one line in `FLAGS` (its WGSL `override`
//! name and when the scene uses it, from the `Census`) and `override NAME: bool = true;` beside
//! the code it gates; `tests/layout_twins.rs` checks that both lists agree.

use super::bvh::stack_entries;
use super::{SceneBuffers, NONE, SHAPE_KIND_MASK};
use super::{
    LIGHT_DIRECTIONAL, LIGHT_ENVIRONMENT, LIGHT_PARALLELOGRAM, LIGHT_POINT, LIGHT_SPHERE,
    LIGHT_TRIANGLE, MATERIAL_DIELECTRIC, MATERIAL_DIFFUSE_LIGHT, MATERIAL_INTERFACE,
    MATERIAL_LAMBERTIAN, MATERIAL_MEDIUM, MATERIAL_METAL, SHAPE_CONE, SHAPE_CUBOID, SHAPE_CYLINDER,
    SHAPE_LIMITED_CONE, SHAPE_LIMITED_CYLINDER, SHAPE_MESH, SHAPE_PLANE, SHAPE_RECT, SHAPE_SPHERE,
    SHAPE_TRIANGLE, TEXTURE_CHECKER, TEXTURE_CHECKER_UV, TEXTURE_IMAGE, TEXTURE_NOISE,
};

/// The kinds that occur in a scene's records, one bit per kind number.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Census {
    pub shapes: u64,
    pub materials: u64,
    pub textures: u64,
    pub lights: u64,
    /// Primitives after `header.bounded_count` (tested on every ray).
    pub unbounded: bool,
    /// Participating media: `header.media` counts medium records, or one is present.
    pub media: bool,
    /// An environment map: `header.env_width` is not 0, or the light table has its entry.
    pub environment: bool,
    /// A transform that moves (`TransformRecord::moving`).
    pub motion: bool,
    /// A transform record (a primitive's object space that is not world space).
    pub transforms: bool,
}

/// Bit `kind` (kinds beyond 63 share the last bit, so that they are never missed).
fn bit(kind: u32) -> u64 {
    1 << kind.min(63)
}

impl Census {
    pub fn of(buffers: &SceneBuffers) -> Census {
        let mut c = Census {
            unbounded: buffers.header.primitive_count > buffers.header.bounded_count,
            ..Census::default()
        };
        for p in &buffers.primitives {
            c.shapes |= bit(p.kind & SHAPE_KIND_MASK);
        }
        for m in &buffers.materials {
            c.materials |= bit(m.kind);
            if m.texture != NONE {
                c.textures |= bit(m.texture);
            }
        }
        for l in &buffers.lights {
            c.lights |= bit(l.kind);
        }
        let header = &buffers.header;
        c.media = header.media != 0 || c.material(MATERIAL_MEDIUM);
        c.environment = header.env_width != 0 || c.light(LIGHT_ENVIRONMENT);
        c.motion = buffers.transforms.iter().any(|t| t.moving != 0);
        c.transforms = !buffers.transforms.is_empty();
        c
    }

    pub fn shape(&self, kind: u32) -> bool {
        self.shapes & bit(kind) != 0
    }
    pub fn material(&self, kind: u32) -> bool {
        self.materials & bit(kind) != 0
    }
    pub fn texture(&self, kind: u32) -> bool {
        self.textures & bit(kind) != 0
    }
    pub fn light(&self, kind: u32) -> bool {
        self.lights & bit(kind) != 0
    }
}

/// A flag of the kernel: the name of its WGSL `override` (a `bool`, `true` by default) and
/// whether a scene uses what it gates.
pub type Flag = (&'static str, fn(&Census) -> bool);

/// Every flag, in a fixed order (bit i of `Variant::flags` is `FLAGS[i]`).
pub const FLAGS: &[Flag] = &[
    ("USE_SPHERE", |c| c.shape(SHAPE_SPHERE)),
    ("USE_PLANE", |c| c.shape(SHAPE_PLANE)),
    ("USE_CYLINDER", |c| c.shape(SHAPE_CYLINDER)),
    ("USE_LIMITED_CYLINDER", |c| c.shape(SHAPE_LIMITED_CYLINDER)),
    ("USE_CONE", |c| c.shape(SHAPE_CONE)),
    ("USE_LIMITED_CONE", |c| c.shape(SHAPE_LIMITED_CONE)),
    ("USE_CUBOID", |c| c.shape(SHAPE_CUBOID)),
    ("USE_RECT", |c| c.shape(SHAPE_RECT)),
    ("USE_TRIANGLE", |c| c.shape(SHAPE_TRIANGLE)),
    ("USE_MESH", |c| c.shape(SHAPE_MESH)),
    ("USE_UNBOUNDED", |c| c.unbounded),
    ("USE_MOTION", |c| c.motion),
    ("USE_TRANSFORM", |c| c.transforms),
    ("USE_LAMBERTIAN", |c| c.material(MATERIAL_LAMBERTIAN)),
    ("USE_METAL", |c| c.material(MATERIAL_METAL)),
    ("USE_DIELECTRIC", |c| c.material(MATERIAL_DIELECTRIC)),
    ("USE_DIFFUSE_LIGHT", |c| c.material(MATERIAL_DIFFUSE_LIGHT)),
    ("USE_INTERFACE", |c| c.material(MATERIAL_INTERFACE)),
    ("USE_MEDIA", |c| c.media),
    ("USE_CHECKER", |c| c.texture(TEXTURE_CHECKER)),
    ("USE_CHECKER_UV", |c| c.texture(TEXTURE_CHECKER_UV)),
    ("USE_IMAGE", |c| c.texture(TEXTURE_IMAGE)),
    ("USE_NOISE", |c| c.texture(TEXTURE_NOISE)),
    ("USE_LIGHT_PARALLELOGRAM", |c| c.light(LIGHT_PARALLELOGRAM)),
    ("USE_LIGHT_TRIANGLE", |c| c.light(LIGHT_TRIANGLE)),
    ("USE_LIGHT_SPHERE", |c| c.light(LIGHT_SPHERE)),
    ("USE_LIGHT_POINT", |c| c.light(LIGHT_POINT)),
    ("USE_LIGHT_DIRECTIONAL", |c| c.light(LIGHT_DIRECTIONAL)),
    ("USE_ENVIRONMENT", |c| c.environment),
];

const _: () = assert!(FLAGS.len() <= 64, "Variant::flags holds 64 flags");

/// The kernel a scene needs: its flags (bit i set when `FLAGS[i]` is used) and the entries of
/// the traversal stack.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variant {
    pub flags: u64,
    pub stack: u32,
}

impl Variant {
    /// Every flag on, the largest stack: the kernel that renders any scene.
    pub const ALL: Variant = Variant {
        flags: u64::MAX >> (64 - FLAGS.len()),
        stack: super::bvh::BVH_STACK_SIZE as u32,
    };

    pub fn of(buffers: &SceneBuffers) -> Variant {
        let census = Census::of(buffers);
        let flags = FLAGS
            .iter()
            .enumerate()
            .filter(|(_, (_, used))| used(&census))
            .fold(0, |f, (i, _)| f | 1 << i);
        Variant {
            flags,
            stack: stack_entries(buffers.bvh_depth),
        }
    }

    /// The pipeline-overridable constants of this variant, by name (1 on, 0 off).
    pub fn constants(&self) -> Vec<(&'static str, f64)> {
        FLAGS
            .iter()
            .enumerate()
            .map(|(i, (name, _))| (*name, if self.flags >> i & 1 == 1 { 1.0 } else { 0.0 }))
            .collect()
    }

    /// Whether the kernel of this variant renders the scenes of `scene`'s as theirs does: every
    /// flag they use on, and the same stack (so that a walk overflows where the CPU twin's
    /// does). `ALL` covers only the scenes whose trees need the largest stack.
    pub fn covers(&self, scene: &Variant) -> bool {
        self.flags & scene.flags == scene.flags && self.stack == scene.stack
    }

    /// This variant's flags with the stack of `stack` entries.
    pub fn with_stack(self, stack: u32) -> Variant {
        Variant { stack, ..self }
    }

    /// Whether flag `name` is on.
    pub fn uses(&self, name: &str) -> bool {
        FLAGS
            .iter()
            .position(|(n, _)| *n == name)
            .is_some_and(|i| self.flags >> i & 1 == 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::{LightRecord, MaterialRecord, PrimitiveRecord, SceneHeader};

    fn scene() -> SceneBuffers {
        SceneBuffers {
            header: SceneHeader {
                primitive_count: 2,
                bounded_count: 1,
                ..SceneHeader::default()
            },
            primitives: vec![
                PrimitiveRecord {
                    kind: SHAPE_SPHERE | crate::layout::FLAG_FLIP_FACE,
                    ..PrimitiveRecord::default()
                },
                PrimitiveRecord {
                    kind: SHAPE_PLANE,
                    ..PrimitiveRecord::default()
                },
            ],
            materials: vec![
                MaterialRecord {
                    kind: MATERIAL_METAL,
                    texture: TEXTURE_CHECKER,
                    ..MaterialRecord::default()
                },
                MaterialRecord {
                    kind: MATERIAL_DIELECTRIC,
                    texture: NONE,
                    ..MaterialRecord::default()
                },
            ],
            lights: vec![LightRecord {
                kind: LIGHT_POINT,
                ..LightRecord::default()
            }],
            bvh_depth: 12,
            ..SceneBuffers::default()
        }
    }

    #[test]
    fn a_variant_uses_exactly_the_kinds_its_records_hold() {
        let v = Variant::of(&scene());
        let on: Vec<&str> = FLAGS
            .iter()
            .map(|(n, _)| *n)
            .filter(|n| v.uses(n))
            .collect();
        assert_eq!(
            on,
            [
                "USE_SPHERE",
                "USE_PLANE",
                "USE_UNBOUNDED",
                "USE_METAL",
                "USE_DIELECTRIC",
                "USE_CHECKER",
                "USE_LIGHT_POINT"
            ]
        );
        assert_eq!(v.stack, 16);
        let constants = v.constants();
        assert_eq!(constants.len(), FLAGS.len());
        assert_eq!(constants[0], ("USE_SPHERE", 1.0));
        assert_eq!(constants[2], ("USE_CYLINDER", 0.0));
    }

    #[test]
    fn media_motion_the_environment_and_the_newer_textures_have_their_flags() {
        use crate::layout::TransformRecord;
        let mut buffers = scene();
        let on = |b: &SceneBuffers| {
            let v = Variant::of(b);
            let flags = [
                "USE_MEDIA",
                "USE_INTERFACE",
                "USE_MOTION",
                "USE_ENVIRONMENT",
                "USE_CHECKER_UV",
                "USE_IMAGE",
                "USE_NOISE",
            ];
            flags.map(|n| v.uses(n))
        };
        assert_eq!(on(&buffers), [false; 7]);
        buffers.transforms.push(TransformRecord::default());
        assert!(
            !Variant::of(&buffers).uses("USE_MOTION"),
            "a still transform"
        );
        assert!(Variant::of(&buffers).uses("USE_TRANSFORM"));
        buffers.transforms.push(TransformRecord {
            moving: 1,
            ..TransformRecord::default()
        });
        buffers.header.media = 1;
        buffers.header.env_width = 4;
        for (kind, texture) in [
            (MATERIAL_INTERFACE, NONE),
            (MATERIAL_LAMBERTIAN, TEXTURE_CHECKER_UV),
            (MATERIAL_LAMBERTIAN, TEXTURE_IMAGE),
            (MATERIAL_DIFFUSE_LIGHT, TEXTURE_NOISE),
        ] {
            buffers.materials.push(MaterialRecord {
                kind,
                texture,
                ..MaterialRecord::default()
            });
        }
        assert_eq!(on(&buffers), [true; 7]);
        // Either sign of media or of the environment turns its flag on.
        let mut b = scene();
        b.materials.push(MaterialRecord {
            kind: MATERIAL_MEDIUM,
            ..MaterialRecord::default()
        });
        b.lights.push(LightRecord {
            kind: LIGHT_ENVIRONMENT,
            ..LightRecord::default()
        });
        let v = Variant::of(&b);
        assert!(v.uses("USE_MEDIA") && v.uses("USE_ENVIRONMENT"));
    }

    #[test]
    fn the_universal_variant_has_every_flag_and_the_largest_stack() {
        assert!(FLAGS.iter().all(|(n, _)| Variant::ALL.uses(n)));
        assert_eq!(Variant::ALL.flags.count_ones() as usize, FLAGS.len());
        assert_eq!(Variant::ALL.stack, 32);
    }
}
