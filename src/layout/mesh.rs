//! Mesh geometry as the `geometry` buffer holds it, and each mesh's bottom-level BVH. A mesh
//! is stored once however many instances place it.
//!
//! The `geometry` buffer is an array of `[f32; 4]` (WGSL `vec4<f32>`) holding, per mesh:
//! - its triangles in the order of its BVH's leaves, three records each:
//!   `(a.xyz, bits(ia))`, `(b.xyz, bits(ib))`, `(c.xyz, bits(ic))`: the object-space vertices,
//!   with their vertex indices (`f32::from_bits`) in `w`;
//! - when it has vertex normals or texture coordinates, one record per vertex:
//!   `(octahedral normal x, y, u, v)` (`oct_encode`; 0 where the mesh has none).
//!
//! Its bottom-level BVH (a CWBVH over the triangles' object-space boxes) is appended to the
//! node array; a leaf's primitive index is the triangle's index in the order above. Knows
//! nothing of instances or lights.

use super::bvh::build_bvh;
use super::{CwBvhNode, LayoutError};
use crate::scene::Mesh;
use glam::{Vec2, Vec3, Vec3A};
use obvhs::aabb::Aabb;
use rayon::prelude::*;

/// Records per triangle in `geometry`.
pub const TRIANGLE_RECORDS: u32 = 3;

/// Where one mesh lies in the buffers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshLayout {
    /// Index in the node array of its BVH's root, relative to the first bottom-level node.
    pub root: u32,
    /// Index in `geometry` of its first triangle record.
    pub triangles: u32,
    /// Index in `geometry` of its first vertex record (meaningful with normals or uvs).
    pub vertices: u32,
    pub triangle_count: u32,
    pub has_normals: bool,
    pub has_uvs: bool,
    /// Object-space bounds of its vertices.
    pub bounds: (Vec3, Vec3),
}

/// The geometry records and bottom-level BVHs of every mesh, and where each lies.
#[derive(Debug, Clone, Default)]
pub struct MeshBuffers {
    pub geometry: Vec<[f32; 4]>,
    /// Every mesh's BVH nodes, one after another; child indices are relative to the first, so
    /// they must be moved by the index at which these nodes are stored (`relocate`).
    pub nodes: Vec<CwBvhNode>,
    pub meshes: Vec<MeshLayout>,
    /// Levels of the deepest mesh BVH (0 without meshes).
    pub depth: u32,
}

/// Lays out `meshes`: their triangles in BVH order, their vertex records, their BVHs (each
/// within the depth `bvh::build_bvh` allows).
pub fn pack_meshes(meshes: &[Mesh]) -> Result<MeshBuffers, LayoutError> {
    let mut out = MeshBuffers::default();
    for mesh in meshes {
        let layout = pack_mesh(mesh, &mut out)?;
        out.meshes.push(layout);
    }
    Ok(out)
}

/// Lays out one mesh at the end of `out`.
fn pack_mesh(mesh: &Mesh, out: &mut MeshBuffers) -> Result<MeshLayout, LayoutError> {
    let p = |i: u32| mesh.positions[i as usize];
    let boxes: Vec<Aabb> = mesh
        .triangles
        .par_iter()
        .map(|t| {
            let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
            Aabb::new(Vec3A::from(a.min(b).min(c)), Vec3A::from(a.max(b).max(c)))
        })
        .collect();
    let bvh = build_bvh(boxes)?;
    out.depth = out.depth.max(bvh.depth);
    let node_base = out.nodes.len() as u32;
    out.nodes.extend(bvh.nodes.into_iter().map(|mut n| {
        n.child_base_idx += node_base;
        n
    }));
    let triangles = out.geometry.len() as u32;
    out.geometry
        .reserve(bvh.order.len() * TRIANGLE_RECORDS as usize);
    for &t in &bvh.order {
        for &i in &mesh.triangles[t as usize] {
            out.geometry.push(p(i).extend(f32::from_bits(i)).to_array());
        }
    }
    let (has_normals, has_uvs) = (!mesh.normals.is_empty(), !mesh.uvs.is_empty());
    let vertices = out.geometry.len() as u32;
    if has_normals || has_uvs {
        out.geometry.extend((0..mesh.positions.len()).map(|v| {
            let n = mesh.normals.get(v).map_or(Vec2::ZERO, |&n| oct_encode(n));
            let uv = mesh.uvs.get(v).copied().unwrap_or(Vec2::ZERO);
            [n.x, n.y, uv.x, uv.y]
        }));
    }
    Ok(MeshLayout {
        root: node_base,
        triangles,
        vertices,
        triangle_count: mesh.triangles.len() as u32,
        has_normals,
        has_uvs,
        bounds: mesh.bounds().unwrap_or((Vec3::ZERO, Vec3::ZERO)),
    })
}

/// Moves bottom-level nodes to start at index `base` of the node array: their child indices
/// (and the roots in `meshes`) shift by `base`.
pub fn relocate(buffers: &mut MeshBuffers, base: u32) {
    for node in &mut buffers.nodes {
        node.child_base_idx += base;
    }
    for mesh in &mut buffers.meshes {
        mesh.root += base;
    }
}

/// A unit vector in two numbers, by the octahedral map (Meyer et al., "On Floating-Point
/// Normal Vectors", 2010): the vector scaled onto the octahedron |x| + |y| + |z| = 1, whose
/// lower half (z < 0) is folded over the upper one onto the square [-1, 1]².
pub fn oct_encode(n: Vec3) -> Vec2 {
    let n = n / (n.x.abs() + n.y.abs() + n.z.abs());
    if n.z >= 0.0 {
        Vec2::new(n.x, n.y)
    } else {
        Vec2::new(
            (1.0 - n.y.abs()) * sign_not_zero(n.x),
            (1.0 - n.x.abs()) * sign_not_zero(n.y),
        )
    }
}

/// 1 for x ≥ 0 (and +0), -1 below.
pub fn sign_not_zero(x: f32) -> f32 {
    if x >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::mesh::oct_decode;
    use crate::layout::bvh::leaves;

    fn mesh() -> Mesh {
        // Two quads' worth of triangles on a strip, with normals and uvs.
        let positions: Vec<Vec3> = (0..6)
            .map(|i| Vec3::new((i / 2) as f32, (i % 2) as f32, 0.0))
            .collect();
        Mesh {
            name: "strip".into(),
            normals: vec![Vec3::Z; 6],
            uvs: positions.iter().map(|p| p.truncate()).collect(),
            triangles: vec![[0, 2, 1], [1, 2, 3], [2, 4, 3], [3, 4, 5]],
            positions,
            material: None,
        }
    }

    #[test]
    fn triangles_are_stored_in_leaf_order_with_their_vertex_indices() {
        let m = mesh();
        let b = pack_meshes(&[m.clone(), m.clone()]).unwrap();
        assert_eq!(b.meshes.len(), 2);
        let second = b.meshes[1];
        // Four triangles of three records, then six vertex records, per mesh.
        assert_eq!(b.geometry.len(), 2 * (4 * 3 + 6));
        assert_eq!((second.triangles, second.vertices), (18, 30));
        assert_eq!(second.triangle_count, 4);
        // Every leaf of the second mesh's tree (its nodes start at its root) names a triangle
        // whose stored vertices are the mesh's vertices under the stored indices.
        let nodes = &b.nodes[second.root as usize..];
        let relative: Vec<CwBvhNode> = nodes
            .iter()
            .map(|n| CwBvhNode {
                child_base_idx: n.child_base_idx - second.root,
                ..*n
            })
            .collect();
        let mut found: Vec<u32> = leaves(&relative).into_iter().map(|(i, _)| i).collect();
        found.sort_unstable();
        assert_eq!(found, vec![0, 1, 2, 3]);
        for t in 0..4 {
            for k in 0..3 {
                let r = b.geometry[(second.triangles + 3 * t + k) as usize];
                let index = r[3].to_bits();
                assert_eq!(Vec3::new(r[0], r[1], r[2]), m.positions[index as usize]);
            }
        }
        let v = b.geometry[(second.vertices + 5) as usize];
        assert_eq!([v[2], v[3]], [2.0, 1.0], "uv of vertex 5");
        assert_eq!(oct_decode(Vec2::new(v[0], v[1])), Vec3::Z);
    }

    #[test]
    fn relocating_moves_children_and_roots() {
        let mut b = pack_meshes(&[mesh()]).unwrap();
        let before: Vec<u32> = b.nodes.iter().map(|n| n.child_base_idx).collect();
        relocate(&mut b, 7);
        assert_eq!(b.meshes[0].root, 7);
        for (n, c) in b.nodes.iter().zip(before) {
            assert_eq!(n.child_base_idx, c + 7);
        }
    }

    #[test]
    fn octahedral_normals_round_trip_on_every_octant_and_axis() {
        let mut worst = 0.0f32;
        for i in 0..2000 {
            let t = i as f32 * 0.618;
            let n =
                Vec3::new(t.sin() * (3.0 * t).cos(), (1.7 * t).cos(), (2.3 * t).sin()).normalize();
            worst = worst.max((oct_decode(oct_encode(n)) - n).length());
        }
        for n in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
            worst = worst.max((oct_decode(oct_encode(n)) - n).length());
        }
        assert!(worst < 1e-6, "worst round trip error {worst}");
    }
}
