//! What both model formats need once their arrays are read: non-finite values refused, unit
//! normals, degenerate triangles left out and counted, empty meshes dropped. Knows nothing of
//! either format's syntax.

use super::{Model, ModelError};
use crate::scene::{MaterialId, Mesh};
use glam::{Vec2, Vec3};

/// Whether a triangle has no area (in f64, relative to its edge lengths, so that a tiny but
/// proper triangle is kept). The points are finite f32, so nothing here overflows in f64.
pub fn is_degenerate(a: Vec3, b: Vec3, c: Vec3) -> bool {
    let (ab, ac) = ((b - a).as_dvec3(), (c - a).as_dvec3());
    let cross = ab.cross(ac).length();
    cross <= 1e-7 * ab.length() * ac.length()
}

/// Refuses the first non-finite value of `values` (records of `stride` numbers, the `what`s of
/// the file); `line_of` finds the line of a record by its index, where the format has lines.
pub fn check_finite(
    file: &str,
    within: &str,
    what: &'static str,
    values: &[f32],
    stride: usize,
    line_of: impl Fn(usize) -> Option<u32>,
) -> Result<(), ModelError> {
    let Some(bad) = values.iter().position(|x| !x.is_finite()) else {
        return Ok(());
    };
    let index = bad / stride;
    let record = &values[index * stride..(index * stride + stride).min(values.len())];
    let value = record
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    Err(ModelError::NotFinite {
        file: file.to_string(),
        line: line_of(index),
        within: within.to_string(),
        what,
        index,
        value: format!("({value})"),
    })
}

/// A mesh named `name` from flat arrays (3 numbers per position and normal, 2 per texture
/// coordinate, 3 indices per triangle, every index in range, every value finite), and how many
/// triangles were left out for having no area. Normals are kept only when there is one per
/// position and none is zero, and made unit; texture coordinates only when there is one pair
/// per position.
pub fn mesh_from_arrays(
    name: String,
    positions: &[f32],
    normals: &[f32],
    uvs: &[f32],
    indices: &[u32],
    material: Option<usize>,
) -> (Mesh, u64) {
    let positions: Vec<Vec3> = positions.chunks_exact(3).map(Vec3::from_slice).collect();
    let mut normals: Vec<Vec3> = if normals.len() == 3 * positions.len() {
        normals.chunks_exact(3).map(Vec3::from_slice).collect()
    } else {
        Vec::new()
    };
    if normals.iter().any(|n| n.length_squared() == 0.0) {
        normals.clear();
    }
    for n in &mut normals {
        *n /= n.length();
    }
    let uvs = if uvs.len() == 2 * positions.len() {
        uvs.chunks_exact(2).map(Vec2::from_slice).collect()
    } else {
        Vec::new()
    };
    let mut triangles = Vec::with_capacity(indices.len() / 3);
    let mut degenerate = 0;
    for t in indices.chunks_exact(3) {
        let p = |i: u32| positions[i as usize];
        if is_degenerate(p(t[0]), p(t[1]), p(t[2])) {
            degenerate += 1;
        } else {
            triangles.push([t[0], t[1], t[2]]);
        }
    }
    let mesh = Mesh {
        name,
        positions,
        normals,
        uvs,
        triangles,
        material: material.map(|m| MaterialId(m as u32)),
    };
    (mesh, degenerate)
}

/// Drops the meshes nothing draws: those left with no triangle (and their placements), and
/// those no placement draws (a glTF mesh no node of the rendered scene uses), so that neither is
/// checked, flattened nor uploaded.
pub fn drop_undrawn_meshes(model: &mut Model) {
    let mut placed = vec![false; model.meshes.len()];
    for &(mesh, _) in &model.placements {
        placed[mesh] = true;
    }
    // Each mesh's index among those kept, if kept.
    let mut kept = 0;
    let new_index: Vec<Option<usize>> = (model.meshes.iter().zip(placed))
        .map(|(mesh, placed)| {
            let keep = placed && !mesh.triangles.is_empty();
            let index = keep.then_some(kept);
            kept += usize::from(keep);
            index
        })
        .collect();
    let meshes = std::mem::take(&mut model.meshes);
    model.meshes = (meshes.into_iter().zip(&new_index))
        .filter_map(|(mesh, index)| index.map(|_| mesh))
        .collect();
    model.placements = model
        .placements
        .iter()
        .filter_map(|&(mesh, t)| new_index[mesh].map(|m| (m, t)))
        .collect();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_triangles_are_counted_and_left_out_and_normals_made_unit() {
        let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0];
        let normals = [0.0, 0.0, 2.0, 0.0, 0.0, 3.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        // The second triangle lies on the x axis.
        let (mesh, degenerate) = mesh_from_arrays(
            "m".into(),
            &positions,
            &normals,
            &[],
            &[0, 1, 2, 0, 1, 3],
            Some(2),
        );
        assert_eq!(degenerate, 1);
        assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
        assert!(mesh.normals.iter().all(|n| *n == Vec3::Z));
        assert!(mesh.uvs.is_empty());
        assert_eq!(mesh.material, Some(MaterialId(2)));
        // A tiny but proper triangle is kept.
        assert!(!is_degenerate(Vec3::ZERO, Vec3::X * 1e-6, Vec3::Y * 1e-6));
    }

    #[test]
    fn a_zero_normal_drops_the_normals_and_non_finite_values_are_refused() {
        let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        let normals = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let (mesh, _) = mesh_from_arrays("m".into(), &positions, &normals, &[], &[0, 1, 2], None);
        assert!(mesh.normals.is_empty());
        let err = check_finite("f.glb", "", "normal", &[0.0, 1.0, f32::INFINITY], 3, |_| {
            None
        });
        assert_eq!(
            err.unwrap_err().to_string(),
            "`f.glb`: normal 0 is not finite: (0, 1, inf)"
        );
    }
}
