//! Mesh instances as primitives of the top level: one `PrimitiveRecord` of kind `SHAPE_MESH`
//! per instance, bounded by its mesh's box under its transform, pointing at the mesh's records
//! in `geometry` and its bottom-level BVH; and the light entries of an emissive instance's
//! triangles. Two levels: the top-level BVH is built over these boxes with the analytic
//! shapes'; each leaf that is an instance walks its mesh's tree with the ray taken to object
//! space.

use super::light_table::triangle_light;
use super::mesh::{MeshBuffers, MeshLayout, TRIANGLE_RECORDS};
use super::primitive::world_bounds;
use super::transform::{swept_box, transform_record};
use super::*;
use crate::scene::{MeshInstance, Scene, Shading, Transform};
use glam::{Affine3A, Vec3};
use obvhs::aabb::Aabb;

/// The world-space box of `instance`: its mesh's box under its transform, swept while
/// `shutter` is open when it moves.
pub fn instance_box(instance: &MeshInstance, meshes: &MeshBuffers, shutter: [f32; 2]) -> Aabb {
    let mesh = &meshes.meshes[instance.mesh.0 as usize];
    let still = world_bounds(mesh.bounds, &instance.world_from_object);
    if instance.velocity == Vec3::ZERO {
        return still;
    }
    swept_box(still, instance.velocity, shutter)
}

/// The record of instance `n` of `scene`, its transform appended to `transforms`. Its BVH root
/// is relative to the first bottom-level node until `link_meshes`; its `light` is NONE.
pub fn instance_record(
    scene: &Scene,
    n: usize,
    instance: &MeshInstance,
    meshes: &MeshBuffers,
    transforms: &mut Vec<TransformRecord>,
) -> Result<PrimitiveRecord, LayoutError> {
    let mesh = &meshes.meshes[instance.mesh.0 as usize];
    let material = instance
        .material
        .or(scene.meshes[instance.mesh.0 as usize].material)
        .filter(|m| (m.0 as usize) < scene.materials.len())
        .ok_or(LayoutError::MeshWithoutMaterial { instance: n })?;
    let m = &instance.world_from_object;
    let transform = if *m == Affine3A::IDENTITY && instance.velocity == Vec3::ZERO {
        NONE
    } else {
        let singular = LayoutError::SingularInstanceTransform { instance: n };
        Transform::invert(m).map_err(|_| singular.clone())?;
        transforms.push(transform_record(m, instance.velocity).ok_or(singular)?);
        (transforms.len() - 1) as u32
    };
    Ok(PrimitiveRecord {
        kind: instance_kind(instance, mesh),
        material: material.0,
        transform,
        light: NONE,
        data: [
            [
                mesh.root,
                mesh.triangles,
                mesh.vertices,
                mesh.triangle_count,
            ]
            .map(f32::from_bits),
            [0.0; 4],
            [0.0; 4],
        ],
    })
}

/// `SHAPE_MESH` and the instance's flags: smooth only where the mesh has vertex normals.
fn instance_kind(instance: &MeshInstance, mesh: &MeshLayout) -> u32 {
    let mut kind = SHAPE_MESH;
    if instance.flip_face {
        kind |= FLAG_FLIP_FACE;
    }
    if instance.shading == Shading::Smooth && mesh.has_normals {
        kind |= FLAG_SMOOTH;
    }
    if mesh.has_uvs {
        kind |= FLAG_UV;
    }
    if instance.flip_winding {
        kind |= FLAG_FLIP_WINDING;
    }
    kind
}

/// The light entries of the triangles of the instance whose record is `record`, stored at
/// `index`, placed by `m`: a TRIANGLE each, in the order of the mesh's BVH leaves, its vertices
/// in world space and its edges ordered so that `e1 × e2` points to the front side the
/// renderers see. That side is the object-space `(b - a) × (c - a)` taken to world space by
/// the inverse transpose, which a mirroring transform turns against the world-space cross
/// product, and which `flipWinding` and `FlipFace` each reverse.
pub fn mesh_lights(
    record: &PrimitiveRecord,
    index: u32,
    m: &Affine3A,
    meshes: &MeshBuffers,
) -> Vec<LightRecord> {
    let [_, base, _, count] = record.data[0].map(f32::to_bits);
    let reversed = (m.matrix3.determinant() < 0.0)
        ^ (record.kind & FLAG_FLIP_FACE != 0)
        ^ (record.kind & FLAG_FLIP_WINDING != 0);
    let abs = m.matrix3.abs();
    let reach = Vec3::from(m.translation).abs();
    (0..count)
        .map(|t| {
            let object = |k: u32| {
                let v = meshes.geometry[(base + TRIANGLE_RECORDS * t + k) as usize];
                Vec3::new(v[0], v[1], v[2])
            };
            let vertex = |k: u32| m.transform_point3(object(k));
            // Each world coordinate is three products and three sums of the transform's
            // terms: within γ₅ (with the spare unit) of their absolute sum.
            let err = (0..3)
                .map(|k| (abs * object(k).abs() + reach).max_element())
                .fold(0.0f32, f32::max)
                * PLACEMENT_ROUNDING;
            LightRecord {
                point_err: err,
                ..triangle_light(index, vertex(0), vertex(1), vertex(2), reversed)
            }
        })
        .collect()
}

/// γ₅ = 5u / (1 - 5u), u = 2⁻²⁴: the relative rounding of a transformed coordinate (three
/// products and three sums, and a spare unit), as `cpu::ray::gamma(5.0)` counts it.
const PLACEMENT_ROUNDING: f32 = 5.0 * 5.960_464_5e-8 / (1.0 - 5.0 * 5.960_464_5e-8);

/// Appends the bottom-level BVHs after the top-level nodes in `nodes`, and moves every
/// instance's root to match.
pub fn link_meshes(
    primitives: &mut [PrimitiveRecord],
    mut meshes: MeshBuffers,
    nodes: &mut Vec<CwBvhNode>,
) {
    let base = nodes.len() as u32;
    super::mesh::relocate(&mut meshes, base);
    nodes.append(&mut meshes.nodes);
    for prim in primitives
        .iter_mut()
        .filter(|p| p.kind & SHAPE_KIND_MASK == SHAPE_MESH)
    {
        let root = prim.data[0][0].to_bits();
        prim.data[0][0] = f32::from_bits(root + base);
    }
}
