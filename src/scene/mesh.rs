//! Triangle meshes: geometry stored once (`Mesh`), and the instances that place it in the world
//! (`MeshInstance`), each with its own transform, shading and optional material override.
//! Knows nothing of files: `load` fills these from OBJ and glTF models.

use super::MaterialId;
use glam::{Affine3A, Vec2, Vec3};

/// Index into `Scene::meshes`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshId(pub u32);

/// A triangle mesh in its own object space, as a model file gives it (one OBJ object or group,
/// one glTF primitive): shared vertices, indexed triangles, one material. Every triangle has
/// area (the loader leaves out and counts the degenerate ones) and every index is in range.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Which part of its model file the mesh is, for messages ("object `Teapot`", "mesh 0
    /// `Cube` primitive 1").
    pub name: String,
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position, or none.
    pub normals: Vec<Vec3>,
    /// Texture coordinates, one per position, or none.
    pub uvs: Vec<Vec2>,
    /// Vertex indices; the front side is the one `(b - a) × (c - a)` points to.
    pub triangles: Vec<[u32; 3]>,
    /// The file's material, or None when the file gives the mesh none (the instance's
    /// material then applies; the loader checks that there is one).
    pub material: Option<MaterialId>,
}

impl Mesh {
    /// The object-space bounding box of the vertices as (min, max); None for no vertices.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        )
    }

    /// Fills `normals` with smooth vertex normals: at each vertex, the unit normals of the
    /// triangles around it weighted by their angle there (so that how a surface is cut into
    /// triangles matters little). A vertex of no triangle gets +Z.
    pub fn compute_normals(&mut self) {
        let mut sums = vec![glam::DVec3::ZERO; self.positions.len()];
        for t in &self.triangles {
            let p = t.map(|i| self.positions[i as usize].as_dvec3());
            let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            for k in 0..3 {
                let (e1, e2) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
                sums[t[k] as usize] += n * e1.angle_between(e2);
            }
        }
        self.normals = sums
            .into_iter()
            .map(|s| s.normalize_or(glam::DVec3::Z).as_vec3())
            .collect();
    }
}

/// How an instance's surface normals are taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shading {
    /// Interpolated from the mesh's vertex normals.
    Smooth,
    /// The triangles' own (geometric) normals.
    Flat,
}

/// One placement of a mesh in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshInstance {
    pub mesh: MeshId,
    /// The entry's `material`, which replaces every material of the model file.
    pub material: Option<MaterialId>,
    /// Maps object-space points to world space. Always invertible.
    pub world_from_object: Affine3A,
    /// `FlipFace` was given: the front side a `diffuseLight` emits from is reversed.
    pub flip_face: bool,
    /// `flipWinding`: the triangles' vertex order is read reversed, so the side called outside
    /// (and front) is the other one; vertex normals are reversed with it.
    pub flip_winding: bool,
    /// Smooth only when the mesh has vertex normals.
    pub shading: Shading,
    /// The entry's `velocity`: at time t the instance is `world_from_object` followed by the
    /// translation t·velocity (zero when still).
    pub velocity: Vec3,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn computed_normals_follow_the_surface_and_weight_by_angle() {
        // A unit cube's corner (0, 0, 0) is shared by three faces, each cut into two
        // triangles; the corner's angle is 90° on each face (split 45° + 45° on two of them),
        // so the normal is the diagonal whatever the cut.
        let mut m = Mesh {
            positions: vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::Y,
                Vec3::Z,
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 1.0),
            ],
            // Face z = 0 as two triangles around the corner, faces x = 0 and y = 0 one each
            // (all wound outward: toward -Z, -X, -Y).
            triangles: vec![[0, 2, 4], [0, 4, 1], [0, 3, 5], [0, 5, 2], [0, 1, 3]],
            ..Mesh::default()
        };
        m.compute_normals();
        let diagonal = -Vec3::ONE.normalize();
        assert!(
            (m.normals[0] - diagonal).length() < 1e-6,
            "{}",
            m.normals[0]
        );
        assert_eq!(m.normals.len(), 6);
    }
}
