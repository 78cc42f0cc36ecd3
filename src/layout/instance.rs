//! Mesh instances as primitives of the top level: one `PrimitiveRecord` of kind `SHAPE_MESH`
//! per instance, bounded by its mesh's box under its transform, pointing at the mesh's records
//! in `geometry` and its bottom-level BVH. Two levels: the top-level BVH is built over these
//! boxes with the analytic shapes'; each leaf that is an instance walks its mesh's tree with the
//! ray taken to object space.

use super::mesh::{MeshBuffers, MeshLayout};
use super::primitive::world_bounds;
use super::transform::transform_record;
use super::*;
use crate::scene::{MeshInstance, Scene, Shading};
use glam::Affine3A;
use obvhs::aabb::Aabb;

/// The record of every instance of `scene` (in order) with its world-space box; instances'
/// transforms are appended to `transforms`. Their BVH roots are relative to the first
/// bottom-level node until `link_meshes`.
pub fn place_instances(
    scene: &Scene,
    meshes: &MeshBuffers,
    transforms: &mut Vec<TransformRecord>,
) -> Result<Vec<(PrimitiveRecord, Aabb)>, LayoutError> {
    scene
        .instances
        .iter()
        .enumerate()
        .map(|(index, instance)| {
            let mesh = &meshes.meshes[instance.mesh.0 as usize];
            let material = instance
                .material
                .or(scene.meshes[instance.mesh.0 as usize].material)
                .filter(|m| (m.0 as usize) < scene.materials.len())
                .ok_or(LayoutError::MeshWithoutMaterial { instance: index })?;
            let m = &instance.world_from_object;
            let transform = if *m == Affine3A::IDENTITY {
                NONE
            } else {
                let record = transform_record(m)
                    .ok_or(LayoutError::SingularInstanceTransform { instance: index })?;
                transforms.push(record);
                (transforms.len() - 1) as u32
            };
            let record = PrimitiveRecord {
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
            };
            Ok((record, world_bounds(mesh.bounds, m)))
        })
        .collect()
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
