//! A scene whose BVH is deeper than the traversal stack, built by hand: one chain of nodes over a
//! box around the scene, each node with two inner children, slot 1 the next node of the chain
//! (visited first by rays along -z), slot 0 a sibling that waits on the stack. Every sibling is
//! empty but the one pushed at `leaf_level`, which holds the scene's one primitive: an emitting
//! sphere of radius 1 at (0, 0, -3), of radiance 0.5, filling a 4 × 4 image. Siblings pushed
//! after the stack's entries (those the scene's `bvh_depth` gets) are full are dropped, and
//! counted as an overflow.

use raytracer::layout::{self, *};

/// A node over the box [-1000, 1040]³ (cells of 2^3, 255 of them), every child box the whole.
fn node(imask: u8, child_base_idx: u32, child_meta: [u8; 8]) -> CwBvhNode {
    CwBvhNode {
        p: glam::Vec3::splat(-1000.0),
        e: [130; 3],
        imask,
        child_base_idx,
        primitive_base_idx: 0,
        child_meta,
        child_min_x: [0; 8],
        child_max_x: [255; 8],
        child_min_y: [0; 8],
        child_max_y: [255; 8],
        child_min_z: [0; 8],
        child_max_z: [255; 8],
    }
}

/// The chain of `depth` nodes with the primitive under the sibling of level `leaf_level`.
/// Chain node k is at index 2k, its children at 2k + 1 (sibling) and 2k + 2 (next).
pub fn chain_nodes(depth: u32, leaf_level: u32) -> Vec<CwBvhNode> {
    // Meta of an inner child in slot s: one node (bit 5), child bit 24 + s.
    let inner = [0b001_00000 | 24, 0b001_00000 | 25, 0, 0, 0, 0, 0, 0];
    // A leaf child: one primitive (bit 5) at offset 0.
    let leaf = node(0, 0, [0b001_00000, 0, 0, 0, 0, 0, 0, 0]);
    let empty = node(0, 0, [0; 8]);
    let mut nodes = vec![node(0b11, 1, inner)];
    for level in 0..depth {
        nodes.push(if level == leaf_level { leaf } else { empty });
        nodes.push(if level + 1 == depth {
            empty
        } else {
            node(0b11, 2 * level + 3, inner)
        });
    }
    nodes
}

/// The 4 × 4 scene over `chain_nodes(depth, leaf_level)`, one sample per pixel by default,
/// under a black sky.
pub fn chain_scene(depth: u32, leaf_level: u32) -> SceneBuffers {
    let nodes = chain_nodes(depth, leaf_level);
    SceneBuffers {
        header: SceneHeader {
            primitive_count: 1,
            bounded_count: 1,
            node_count: nodes.len() as u32,
            width: 4,
            height: 4,
            samples: 1,
            max_depth: 8,
            ..Default::default()
        },
        camera: CameraRecord {
            to_lower_left: [-0.1, -0.1, -1.0],
            horizontal: [0.2, 0.0, 0.0],
            vertical: [0.0, 0.2, 0.0],
            u: [1.0, 0.0, 0.0],
            v: [0.0, 1.0, 0.0],
            ..Default::default()
        },
        primitives: vec![PrimitiveRecord {
            kind: SHAPE_SPHERE,
            material: 0,
            transform: NONE,
            light: NONE,
            data: [[0.0, 0.0, -3.0, 1.0], [0.0; 4], [0.0; 4]],
        }],
        materials: vec![MaterialRecord {
            even: [0.5; 3],
            kind: MATERIAL_DIFFUSE_LIGHT,
            odd: [0.5; 3],
            texture: TEXTURE_SOLID,
            scale: 1.0,
            ..MaterialRecord::default()
        }],
        bvh_depth: layout::bvh::depth(&nodes),
        bvh_nodes: nodes,
        ..Default::default()
    }
}

/// The scenes of the overflow tests, with the overflows each camera ray makes and whether the
/// sphere is seen, for the smallest and the largest stack (8 and 32 entries): a chain as deep
/// as the stack, its depth told truly; then chains deeper than their `bvh_depth` says (8 more
/// levels, hand-made as no `flatten` tree is), walked with the stack the told depth gets: one
/// with the sphere pushed before the stack filled, one with the sphere's node the first
/// dropped.
pub fn overflow_cases() -> Vec<(SceneBuffers, u64, bool)> {
    let told = |mut b: SceneBuffers, stack: u32| {
        b.bvh_depth = stack + 1;
        b
    };
    let mut cases = Vec::new();
    for stack in [8, 32] {
        let whole = chain_scene(stack, 0);
        assert_eq!(layout::bvh::stack_entries(whole.bvh_depth), stack);
        cases.push((whole, 0, true));
        cases.push((told(chain_scene(stack + 8, stack - 1), stack), 1, true));
        cases.push((told(chain_scene(stack + 8, stack), stack), 1, false));
    }
    cases
}
