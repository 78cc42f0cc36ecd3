//! The BVH over the world-space boxes of the bounded primitives: `obvhs`'s compressed wide BVH
//! (CWBVH), and the order in which primitives must be stored so that a leaf's primitive index
//! is an index into `SceneBuffers::primitives`, and its depth against the traversal stack. It
//! knows nothing of what the boxes bound.

use super::sah::{build_bvh2, ceil_log2};
use super::{CwBvhNode, LayoutError};
use obvhs::aabb::Aabb;
use obvhs::bvh2::{node::Bvh2Node, Bvh2};
use obvhs::cwbvh::bvh2_to_cwbvh::Bvh2Converter;

/// Entries of the renderers' traversal stack (`cpu::bvh` and its WGSL twin). A walk holds at
/// most `depth - 1` entries (one per ancestor of the node it is in, with children still to
/// visit), so a tree of `BVH_STACK_SIZE` levels leaves one entry spare.
pub const BVH_STACK_SIZE: usize = 32;

/// The deepest tree `flatten` accepts, in levels of nodes (the root alone is 1).
pub const MAX_BVH_DEPTH: u32 = BVH_STACK_SIZE as u32;

/// The step of the stack sizes a scene's kernel is built with (`variant::Variant::stack`).
pub const STACK_STEP: u32 = 8;

/// The traversal stack entries for trees of at most `depth` levels: the `depth - 1` entries a
/// walk can hold, rounded up to a multiple of `STACK_STEP` (at least one step), at most
/// `BVH_STACK_SIZE`. A deeper tree (only a hand-made one) overflows it, counted.
pub fn stack_entries(depth: u32) -> u32 {
    let needed = depth.saturating_sub(1).div_ceil(STACK_STEP).max(1) * STACK_STEP;
    needed.min(BVH_STACK_SIZE as u32)
}

/// The depth budget of the first build, in levels of binary inner nodes: room for the binned
/// SAH to follow the geometry. The wide tree collapses about three binary levels into one, so
/// its depth is far below this; when it is not, the tree is rebuilt within `MAX_BVH_DEPTH`.
const FIRST_BUDGET: u32 = 2 * MAX_BVH_DEPTH;

/// The most primitives an `obvhs` CWBVH leaf holds.
const LEAF_SIZE: u32 = 3;

/// A built BVH: its nodes, `order[i]`, the index (among the boxes given) of the primitive to
/// store at position i, and its depth in levels of nodes.
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    pub nodes: Vec<CwBvhNode>,
    pub order: Vec<u32>,
    /// Levels of nodes from the root to the deepest node (the root alone is 1; 0 without
    /// nodes). A traversal holds at most `depth - 1` stack entries.
    pub depth: u32,
}

/// Builds the CWBVH over `boxes` (one per primitive). No boxes: no nodes.
///
/// A binned-SAH binary tree (`sah`), collapsed into `obvhs`'s 8-wide compressed tree with up
/// to three primitives per leaf. Its work is near-linear whatever the boxes are (coincident,
/// nested, evenly spaced). When the wide tree comes out deeper than `MAX_BVH_DEPTH`, it is
/// rebuilt with a binary depth budget of `MAX_BVH_DEPTH`, which bounds the wide tree's depth
/// too (each wide node stands for a binary inner node below its parent's); a scene too large
/// even for that (more than 2^32 primitives) is refused. Flat boxes (a rectangle, a triangle
/// in an axis plane) need no padding: `obvhs` clamps each node's extent before quantising it,
/// and its child boxes are rounded outward.
/// The boxes are taken, not borrowed: the build reorders them in place (so that each node's
/// boxes are contiguous) instead of holding a second copy.
pub fn build_bvh(boxes: Vec<Aabb>) -> Result<Bvh, LayoutError> {
    build_within(boxes, FIRST_BUDGET, MAX_BVH_DEPTH)
}

/// `build_bvh` with a first binary budget `first` and a depth limit `max` (tests use small
/// ones).
fn build_within(mut boxes: Vec<Aabb>, first: u32, max: u32) -> Result<Bvh, LayoutError> {
    if boxes.is_empty() {
        return Ok(Bvh::default());
    }
    let n = boxes.len();
    let mut indices: Vec<u32> = (0..n as u32).collect();
    let nodes = build_bvh2(&mut boxes, &mut indices, first);
    // The leaves hold every box exactly, in the order `indices` maps: the boxes themselves are
    // not needed again, and are not kept through the collapse (the build's peak of memory).
    drop(boxes);
    let mut bvh2 = binary_tree(nodes, indices);
    let mut bvh = collapse(&bvh2);
    if bvh.depth > max {
        let mut boxes = leaf_boxes(&bvh2);
        let mut indices = std::mem::take(&mut bvh2.primitive_indices);
        drop(bvh2);
        // The boxes and indices are in the first build's order, still in step: the second
        // build's leaves map through `indices` to the original primitives as well.
        let nodes = build_bvh2(&mut boxes, &mut indices, max);
        drop(boxes);
        bvh2 = binary_tree(nodes, indices);
        bvh = collapse(&bvh2);
    }
    if bvh.depth > max {
        return Err(LayoutError::BvhTooDeep {
            depth: bvh.depth,
            max,
            primitives: n,
            balanced: ceil_log2(n),
        });
    }
    Ok(bvh)
}

/// `obvhs`'s binary tree of `nodes` whose leaf positions map to primitives by `indices`.
fn binary_tree(nodes: Vec<Bvh2Node>, indices: Vec<u32>) -> Bvh2 {
    Bvh2 {
        nodes,
        primitive_indices: indices,
        children_are_ordered_after_parents: true,
        ..Bvh2::default()
    }
}

/// The box of each leaf position of `bvh2` (one primitive per leaf).
fn leaf_boxes(bvh2: &Bvh2) -> Vec<Aabb> {
    let mut boxes = vec![Aabb::empty(); bvh2.primitive_indices.len()];
    for node in bvh2.nodes.iter().filter(|n| n.prim_count > 0) {
        boxes[node.first_index as usize] = *node.aabb();
    }
    boxes
}

/// The binary tree collapsed to `obvhs`'s wide tree (its cost-optimal collapse, Ylitie et al.),
/// as `obvhs::cwbvh::bvh2_to_cwbvh` does it, but without reserving a wide node per primitive:
/// a wide tree has about one per four.
fn collapse(bvh2: &Bvh2) -> Bvh {
    let n = bvh2.primitive_indices.len();
    let mut converter = Bvh2Converter::new(bvh2, true, false);
    converter.nodes = Vec::with_capacity(n / 4 + 1);
    converter.nodes.push(CwBvhNode::default());
    converter.calculate_cost(LEAF_SIZE);
    converter.convert_to_cwbvh();
    let (mut nodes, order) = (converter.nodes, converter.primitive_indices);
    nodes.shrink_to_fit();
    // Every primitive sits in exactly one leaf (no spatial splits), so the indices are a
    // permutation: that is what lets the primitives be reordered instead of referenced.
    assert_eq!(order.len(), n, "the BVH must hold each primitive once");
    let depth = depth(&nodes);
    Bvh {
        nodes,
        order,
        depth,
    }
}

/// The index in `nodes` of the internal child in `slot` of `node`: the low 5 bits of its meta
/// hold its slot index + 24, and its offset from `child_base_idx` is the number of internal
/// slots before that one.
fn internal_child(node: &CwBvhNode, slot: usize) -> usize {
    let slot_index = (node.child_meta[slot] & 0b1_1111) as u32 - 24;
    let rank = (node.imask as u32 & !(u32::MAX << slot_index)).count_ones() as usize;
    node.child_base_idx as usize + rank
}

/// Levels of nodes from the root to the deepest node of `nodes` (0 for no nodes).
pub fn depth(nodes: &[CwBvhNode]) -> u32 {
    let mut deepest = 0;
    let mut stack = Vec::new();
    if !nodes.is_empty() {
        stack.push((0usize, 1u32));
    }
    while let Some((n, level)) = stack.pop() {
        deepest = deepest.max(level);
        let node = &nodes[n];
        for slot in 0..8 {
            if node.child_meta[slot] != 0 && node.imask & (1 << slot) != 0 {
                stack.push((internal_child(node, slot), level + 1));
            }
        }
    }
    deepest
}

/// The primitive indices (positions in the reordered array) that the leaves of `nodes`
/// reference, each as often as it is referenced, in traversal order from the root. Used by
/// tests to check that every primitive is reachable exactly once.
#[cfg(test)]
pub fn leaf_primitives(nodes: &[CwBvhNode]) -> Vec<u32> {
    leaves(nodes).into_iter().map(|(i, _)| i).collect()
}

/// `leaf_primitives` with the (dequantised, so slightly enlarged) box of the leaf that holds
/// each primitive.
#[cfg(test)]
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
                stack.push(internal_child(node, slot));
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

    #[test]
    fn the_stack_holds_every_walk_of_a_tree_in_steps_of_eight_up_to_the_largest() {
        // A walk of a tree of d levels holds at most d - 1 entries.
        for depth in 0..=MAX_BVH_DEPTH + 8 {
            let entries = stack_entries(depth);
            assert!(entries.is_multiple_of(STACK_STEP) && (8..=32).contains(&entries));
            if depth <= MAX_BVH_DEPTH {
                assert!(entries + 1 >= depth, "depth {depth}: {entries} entries");
                assert!(
                    entries < depth + STACK_STEP - 1 || entries == 8,
                    "depth {depth}"
                );
            }
        }
        assert_eq!(
            [0, 1, 9, 10, 17, 18, 25, 26, 33, 40].map(stack_entries),
            [8, 8, 8, 16, 16, 24, 24, 32, 32, 32]
        );
    }
    use glam::Vec3A;

    fn unit_box(x: f32, y: f32, z: f32) -> Aabb {
        Aabb::new(Vec3A::new(x, y, z), Vec3A::new(x + 0.5, y + 0.5, z + 0.5))
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        let boxes: Vec<Aabb> = (0..500)
            .map(|i| unit_box((i % 10) as f32, ((i / 10) % 10) as f32, (i / 100) as f32))
            .collect();
        let bvh = build_bvh(boxes.clone()).unwrap();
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
        let bvh = build_bvh(boxes.clone()).unwrap();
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
        let one = build_bvh(vec![unit_box(0.0, 0.0, 0.0)]).unwrap();
        assert_eq!(leaf_primitives(&one.nodes), vec![0]);
        let flat: Vec<Aabb> = (0..20)
            .map(|i| {
                Aabb::new(
                    Vec3A::new(i as f32, 0.0, 0.0),
                    Vec3A::new(i as f32 + 1.0, 0.0, 1.0),
                )
            })
            .collect();
        let bvh = build_bvh(flat).unwrap();
        let mut leaves = leaf_primitives(&bvh.nodes);
        leaves.sort_unstable();
        assert_eq!(leaves, (0..20).collect::<Vec<u32>>());
    }

    #[test]
    fn the_tree_is_the_same_on_any_number_of_threads() {
        // 60,000 boxes scattered by a hash: on one thread the whole tree is built in one
        // loop; on three, the top is split first and the subtrees below it built in parallel
        // and appended. The nodes and the order must come out the same, byte for byte.
        let boxes: Vec<Aabb> = (0..60_000u32)
            .map(|i| {
                let h = |k: u32| (i.wrapping_mul(2_654_435_761).rotate_left(k) % 1000) as f32;
                unit_box(h(0) * 0.1, h(11) * 0.1, h(22) * 0.1)
            })
            .collect();
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| build_bvh(boxes.clone()).unwrap())
        };
        let (one, three) = (on(1), on(3));
        assert_eq!(one.order, three.order);
        assert_eq!(
            bytemuck::cast_slice::<CwBvhNode, u8>(&one.nodes),
            bytemuck::cast_slice::<CwBvhNode, u8>(&three.nodes)
        );
        assert_eq!(one.depth, three.depth);
        let mut leaves = leaf_primitives(&three.nodes);
        leaves.sort_unstable();
        assert_eq!(leaves, (0..60_000).collect::<Vec<u32>>());
    }

    #[test]
    fn no_boxes_no_nodes() {
        let bvh = build_bvh(Vec::new()).unwrap();
        assert!(bvh.nodes.is_empty() && bvh.order.is_empty());
        assert_eq!(bvh.depth, 0);
    }

    #[test]
    fn a_hundred_thousand_coincident_boxes_give_a_shallow_tree() {
        // Identical spheres (generated particles born at one point): obvhs's PLOC builder
        // merges one pair per pass on these and overflows the stack at this count.
        let boxes = vec![unit_box(1.0, 2.0, 3.0); 100_000];
        let bvh = build_bvh(boxes.clone()).unwrap();
        let mut leaves = leaf_primitives(&bvh.nodes);
        leaves.sort_unstable();
        assert_eq!(leaves, (0..100_000).collect::<Vec<u32>>());
        // A balanced binary tree has ⌈log₂ 100000⌉ = 17 levels; the wide one about a third.
        assert!(bvh.depth <= 9, "depth {}", bvh.depth);
        assert_eq!(bvh.depth, depth(&bvh.nodes));
    }

    #[test]
    fn a_tree_too_deep_is_rebuilt_within_the_limit_or_refused() {
        // Boxes at 1.9^i along a line: the binned SAH splits off the farthest few at each
        // level, a binary tree of 18 levels without a budget (balanced: 6).
        let boxes: Vec<Aabb> = (0..64)
            .map(|i| {
                let x = 1.9f32.powi(i);
                Aabb::new(Vec3A::new(x, 0.0, 0.0), Vec3A::new(x + 1e-3, 1e-3, 1e-3))
            })
            .collect();
        let free = build_within(boxes.clone(), 10_000, 10_000).unwrap();
        assert!(free.depth > 4, "the unbounded tree is deep: {}", free.depth);
        let rebuilt = build_within(boxes.clone(), 10_000, 4).unwrap();
        assert!(rebuilt.depth <= 4, "depth {}", rebuilt.depth);
        let mut leaves = leaf_primitives(&rebuilt.nodes);
        leaves.sort_unstable();
        assert_eq!(leaves, (0..64).collect::<Vec<u32>>());
        // The second build ran on the first one's order: `order` still names the originals.
        for (i, leaf) in super::leaves(&rebuilt.nodes) {
            let b = boxes[rebuilt.order[i as usize] as usize];
            assert!(
                b.min.cmpge(leaf.min).all() && b.max.cmple(leaf.max).all(),
                "{i}"
            );
        }
        // Eight children of up to three primitives: 64 primitives need two levels, so one is
        // refused, after a rebuild as balanced as binary splits go (⌈log₂ 64⌉ = 6 levels).
        let err = build_within(boxes, 10_000, 1).unwrap_err();
        assert!(
            matches!(
                err,
                LayoutError::BvhTooDeep {
                    depth: 2..=6,
                    max: 1,
                    primitives: 64,
                    balanced: 6
                }
            ),
            "{err:?}"
        );
    }
}
