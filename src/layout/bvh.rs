//! The BVH over the world-space boxes of the bounded primitives: `obvhs`'s compressed wide BVH
//! (CWBVH), and the order in which primitives must be stored so that a leaf's primitive index
//! is an index into `SceneBuffers::primitives`. It knows nothing of what the boxes bound.

use super::CwBvhNode;
use obvhs::{aabb::Aabb, cwbvh::builder::build_cwbvh, BvhBuildParams};
use std::time::{Duration, Instant};

/// A built BVH: its nodes, and `order[i]`, the index (among the boxes given) of the primitive to
/// store at position i.
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    pub nodes: Vec<CwBvhNode>,
    pub order: Vec<u32>,
    /// Wall-clock time of the whole build, from the boxes to the node array.
    pub build_time: Duration,
}

/// Builds the CWBVH over `boxes` (one per primitive). No boxes: no nodes.
///
/// The build uses `obvhs`'s medium preset (PLOC with reinsertion, up to three primitives per
/// leaf), its own suggestion for fast traversal at a build time like Embree's. Flat boxes (a
/// rectangle, a triangle in an axis plane) need no padding: `obvhs` clamps each node's extent
/// before quantising it, and its child boxes are rounded outward.
pub fn build_bvh(boxes: &[Aabb]) -> Bvh {
    let start = Instant::now();
    if boxes.is_empty() {
        return Bvh {
            build_time: start.elapsed(),
            ..Bvh::default()
        };
    }
    let mut core_time = Duration::ZERO;
    let cwbvh = build_cwbvh(boxes, BvhBuildParams::medium_build(), &mut core_time);
    // Without spatial splits every primitive sits in exactly one leaf, so the indices are a
    // permutation: that is what lets the primitives be reordered instead of referenced.
    debug_assert!(!cwbvh.uses_spatial_splits);
    assert_eq!(
        cwbvh.primitive_indices.len(),
        boxes.len(),
        "the BVH must hold each primitive once"
    );
    Bvh {
        nodes: cwbvh.nodes,
        order: cwbvh.primitive_indices,
        build_time: start.elapsed(),
    }
}

/// The primitive indices (positions in the reordered array) that the leaves of `nodes`
/// reference, each as often as it is referenced, in traversal order from the root. Used by
/// tests to check that every primitive is reachable exactly once.
pub fn leaf_primitives(nodes: &[CwBvhNode]) -> Vec<u32> {
    leaves(nodes).into_iter().map(|(i, _)| i).collect()
}

/// `leaf_primitives` with the (dequantised, so slightly enlarged) box of the leaf that holds
/// each primitive.
pub fn leaves(nodes: &[CwBvhNode]) -> Vec<(u32, Aabb)> {
    let mut found = Vec::new();
    if nodes.is_empty() {
        return found;
    }
    let mut stack = vec![0usize];
    while let Some(n) = stack.pop() {
        let node = &nodes[n];
        for slot in 0..8 {
            let meta = node.child_meta[slot];
            if meta == 0 {
                continue;
            }
            if node.imask & (1 << slot) != 0 {
                // An internal child: the low 5 bits hold its slot index + 24, and its offset
                // from `child_base_idx` is the number of internal slots before that one.
                let slot_index = (meta & 0b1_1111) as u32 - 24;
                let rank = (node.imask as u32 & !(u32::MAX << slot_index)).count_ones() as usize;
                stack.push(node.child_base_idx as usize + rank);
            } else {
                // A leaf: the low 5 bits are the offset of its first primitive, the high 3 bits
                // its primitive count in unary.
                let first = node.primitive_base_idx + (meta & 0b1_1111) as u32;
                let count = (meta >> 5).count_ones();
                let leaf_box = node.child_aabb(slot);
                found.extend((first..first + count).map(|i| (i, leaf_box)));
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;

    fn unit_box(x: f32, y: f32, z: f32) -> Aabb {
        Aabb::new(Vec3A::new(x, y, z), Vec3A::new(x + 0.5, y + 0.5, z + 0.5))
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        let boxes: Vec<Aabb> = (0..500)
            .map(|i| unit_box((i % 10) as f32, ((i / 10) % 10) as f32, (i / 100) as f32))
            .collect();
        let bvh = build_bvh(&boxes);
        let mut order = bvh.order.clone();
        order.sort_unstable();
        assert_eq!(
            order,
            (0..500).collect::<Vec<u32>>(),
            "order is a permutation"
        );
        let mut leaves = leaf_primitives(&bvh.nodes);
        leaves.sort_unstable();
        assert_eq!(leaves, (0..500).collect::<Vec<u32>>());
    }

    #[test]
    fn each_leaf_box_contains_the_primitive_stored_at_its_index() {
        // The leaf referencing position i must bound box order[i]: that is the reordering
        // `flatten` relies on (primitives[i] is the primitive of primitive_indices[i]).
        let boxes: Vec<Aabb> = (0..300)
            .map(|i| {
                let t = i as f32 * 0.37;
                unit_box(7.0 * t.sin(), 3.0 * (2.0 * t).cos(), t)
            })
            .collect();
        let bvh = build_bvh(&boxes);
        let found = leaves(&bvh.nodes);
        assert_eq!(found.len(), 300);
        for (i, leaf) in found {
            let b = boxes[bvh.order[i as usize] as usize];
            let inside = b.min.cmpge(leaf.min - 1e-4).all() && b.max.cmple(leaf.max + 1e-4).all();
            assert!(inside, "position {i}: {b:?} is outside its leaf {leaf:?}");
        }
    }

    #[test]
    fn one_box_and_flat_boxes_build() {
        let one = build_bvh(&[unit_box(0.0, 0.0, 0.0)]);
        assert_eq!(leaf_primitives(&one.nodes), vec![0]);
        let flat: Vec<Aabb> = (0..20)
            .map(|i| {
                Aabb::new(
                    Vec3A::new(i as f32, 0.0, 0.0),
                    Vec3A::new(i as f32 + 1.0, 0.0, 1.0),
                )
            })
            .collect();
        let bvh = build_bvh(&flat);
        let mut leaves = leaf_primitives(&bvh.nodes);
        leaves.sort_unstable();
        assert_eq!(leaves, (0..20).collect::<Vec<u32>>());
    }

    #[test]
    fn no_boxes_no_nodes() {
        let bvh = build_bvh(&[]);
        assert!(bvh.nodes.is_empty() && bvh.order.is_empty());
    }
}
