//! Traversal of `obvhs`'s compressed wide BVH (CWBVH, Ylitie et al. 2017: 8 children per node,
//! child boxes quantised to 8 bits on a per-node grid), the twin of `shaders/bvh.wgsl`. It
//! yields candidate primitive indices in near-to-far order of the node groups; what a
//! primitive is, and what a hit means, is the caller's business.
//!
//! A traversal whose stack is full drops the node group it cannot push (geometry of that part
//! of the tree is then missed) and counts one overflow in a per-thread counter, the twin of the
//! shader's `bvh_overflows`; the render driver reads it after each sample (`take_overflows`).

use super::ray::{gamma, safe_inverse, Ray};
use crate::layout::CwBvhNode;
use glam::{UVec2, Vec3};
use std::cell::Cell;

/// The largest traversal stack: `layout`'s, which never builds a tree deeper than it holds.
/// A walk uses the entries its scene's trees need, `stack_entries(SceneBuffers::bvh_depth)`
/// (the WGSL twin is built with the same number); a hand-made deeper tree overflows them
/// (counted, see above).
pub const STACK_SIZE: usize = crate::layout::bvh::BVH_STACK_SIZE;

/// The stack entries the walks of `buffers` use, as the GPU's kernel for them has.
pub fn stack_of(buffers: &crate::layout::SceneBuffers) -> usize {
    crate::layout::bvh::stack_entries(buffers.bvh_depth) as usize
}

thread_local! {
    /// Traversals on this thread whose stack overflowed since the last `take_overflows`.
    static OVERFLOWS: Cell<u32> = const { Cell::new(0) };
}

/// The traversals on this thread whose stack overflowed since the last call, and a reset.
pub fn take_overflows() -> u32 {
    OVERFLOWS.with(|c| c.replace(0))
}

/// The ray octant as `obvhs` encodes it: for each axis whose direction is not negative, a bit
/// (X 4, Y 2, Z 1), repeated in every byte. Child slots are visited in the order this XOR
/// gives, which is near to far.
pub fn octant_inv4(d: Vec3) -> u32 {
    (if d.x < 0.0 { 0 } else { 0x0404_0404 })
        | (if d.y < 0.0 { 0 } else { 0x0202_0202 })
        | (if d.z < 0.0 { 0 } else { 0x0101_0101 })
}

/// The ray's terms for the slab test against a node's quantised child boxes.
pub struct NodeRay {
    pub origin: Vec3,
    pub inv_direction: Vec3,
    pub negative: [bool; 3],
    pub oct_inv4: u32,
}

impl NodeRay {
    pub fn new(ray: &Ray) -> NodeRay {
        let d = ray.direction;
        NodeRay {
            origin: ray.origin,
            inv_direction: Vec3::new(safe_inverse(d.x), safe_inverse(d.y), safe_inverse(d.z)),
            negative: [d.x < 0.0, d.y < 0.0, d.z < 0.0],
            oct_inv4: octant_inv4(d),
        }
    }
}

/// The hit mask of a node: for each child box the ray meets within (0, t_max), its bits. An
/// inner child sets bit 24 + (slot ^ octant) (so the highest bit is the nearest child); a leaf
/// sets its primitives' bits, in unary, at its primitive offset in bits 0..24. The WGSL twin
/// computes the same formulas four children at a time, in `vec4`s (`quad_hits`); a loop over
/// the eight is faster here.
///
/// Conservative: every slab is widened by its rounding (in the error model of `ray`): the
/// reciprocal of the direction is 5 units, `adjusted_origin` 2 more, `adjusted_inv` exact (a
/// power of two times the reciprocal); a slab's t, q·adjusted_inv + adjusted_origin with
/// q ≤ 255, one product and one sum more: within γ₈·(255·|adjusted_inv| + |adjusted_origin|)
/// of the exact ray's, γ₉ with the spare unit. Without it a ray through a mesh vertex, which
/// lies on the faces of its boxes, could miss them and slip through the mesh.
pub fn intersect_node(node: &CwBvhNode, ray: &NodeRay, t_max: f32) -> u32 {
    let extent = Vec3::new(
        f32::from_bits((node.e[0] as u32) << 23),
        f32::from_bits((node.e[1] as u32) << 23),
        f32::from_bits((node.e[2] as u32) << 23),
    );
    let adjusted_inv = extent * ray.inv_direction;
    let adjusted_origin = (node.p - ray.origin) * ray.inv_direction;
    let slack = gamma(9.0) * (255.0 * adjusted_inv.abs() + adjusted_origin.abs());
    let oct = ray.oct_inv4 & 0xff;
    let mut hit_mask = 0u32;
    for child in 0..8 {
        let meta = node.child_meta[child] as u32;
        // Inner children have meta 24..32, the only values with both bits 3 and 4 set.
        let is_inner = (meta & (meta << 1)) & 0x10 != 0;
        let bit_index = (meta ^ if is_inner { oct } else { 0 }) & 0x1f;
        let child_bits = (meta >> 5) & 0x7;
        let (lo_x, hi_x) = ordered(
            node.child_min_x[child],
            node.child_max_x[child],
            ray.negative[0],
        );
        let (lo_y, hi_y) = ordered(
            node.child_min_y[child],
            node.child_max_y[child],
            ray.negative[1],
        );
        let (lo_z, hi_z) = ordered(
            node.child_min_z[child],
            node.child_max_z[child],
            ray.negative[2],
        );
        let t_lo = Vec3::new(lo_x, lo_y, lo_z) * adjusted_inv + adjusted_origin - slack;
        let t_hi = Vec3::new(hi_x, hi_y, hi_z) * adjusted_inv + adjusted_origin + slack;
        let t_enter = t_lo.x.max(t_lo.y).max(t_lo.z).max(0.0);
        let t_exit = t_hi.x.min(t_hi.y).min(t_hi.z).min(t_max);
        if t_enter <= t_exit {
            hit_mask |= child_bits << bit_index;
        }
    }
    hit_mask
}

/// A child's quantised slab bounds along one axis, swapped for a negative direction so the
/// first is where the ray enters.
fn ordered(q_min: u8, q_max: u8, negative: bool) -> (f32, f32) {
    if negative {
        (q_max as f32, q_min as f32)
    } else {
        (q_min as f32, q_max as f32)
    }
}

/// A walk of one tree in progress, the twin of WGSL's `Walk`: the ray's slab terms, the stack
/// of node groups still to visit, the node group and the primitive group being visited. A node
/// group is (first child node index, hit bits in 24..32 | imask in 0..8); a primitive group is
/// (first primitive index, unvisited primitive bits in 0..24).
pub struct Walk {
    ray: NodeRay,
    stack: [UVec2; STACK_SIZE],
    /// The entries used of `stack` (the scene's stack size).
    capacity: usize,
    stack_len: usize,
    current: UVec2,
    primitives: UVec2,
    /// The stack has overflowed (counted once per walk).
    overflowed: bool,
}

impl Walk {
    /// A walk of the tree whose root is node `root`, with a stack of `capacity` entries (at
    /// most `STACK_SIZE`).
    pub fn start(root: u32, capacity: usize, ray: &Ray) -> Walk {
        Walk {
            ray: NodeRay::new(ray),
            stack: [UVec2::ZERO; STACK_SIZE],
            capacity: capacity.min(STACK_SIZE),
            stack_len: 0,
            current: UVec2::new(root, 0x8000_0000),
            primitives: UVec2::ZERO,
            overflowed: false,
        }
    }

    /// Advances the walk to its next primitive group, the primitives of the leaves whose box
    /// test a node's visit passed within (0, t_max) (`take` hands them out); false when the walk
    /// is over. Groups come in near-to-far order of their nodes. As in WGSL's
    /// `walk_next_group`, the caller tests a group's primitives before it asks for the next.
    pub fn next_group(&mut self, nodes: &[CwBvhNode], t_max: f32) -> bool {
        loop {
            if self.current.y & 0xff00_0000 != 0 {
                let hits_imask = self.current.y;
                let child_offset = 31 - hits_imask.leading_zeros();
                self.current.y &= !(1u32 << child_offset);
                if self.current.y & 0xff00_0000 != 0 {
                    if self.stack_len < self.capacity {
                        self.stack[self.stack_len] = self.current;
                        self.stack_len += 1;
                    } else if !self.overflowed {
                        // The group's remaining children are dropped: count it, once per walk.
                        self.overflowed = true;
                        OVERFLOWS.with(|c| c.set(c.get().saturating_add(1)));
                    }
                }
                let slot = (child_offset - 24) ^ (self.ray.oct_inv4 & 0xff);
                let relative = (hits_imask & !(0xffff_ffffu32 << slot)).count_ones();
                let node = &nodes[(self.current.x + relative) as usize];
                let hit_mask = intersect_node(node, &self.ray, t_max);
                self.current = UVec2::new(
                    node.child_base_idx,
                    (hit_mask & 0xff00_0000) | node.imask as u32,
                );
                self.primitives = UVec2::new(node.primitive_base_idx, hit_mask & 0x00ff_ffff);
            } else {
                self.current = UVec2::ZERO;
            }
            // The next node group, popped now rather than at the next call, as WGSL's (each
            // turn there then visits a node).
            if self.current.y & 0xff00_0000 == 0 && self.stack_len > 0 {
                self.stack_len -= 1;
                self.current = self.stack[self.stack_len];
            }
            if self.primitives.y != 0 {
                return true;
            }
            if self.current.y & 0xff00_0000 == 0 {
                return false;
            }
        }
    }

    /// Whether the walk has no node left to visit, so that it hands out no group after its
    /// current one (`next_group` would return false at once), as WGSL's `walk_is_over`: its
    /// caller stops there rather than ask (in lockstep lanes, one more turn of the caller's
    /// loop that no lane needs).
    pub fn is_over(&self) -> bool {
        self.current.y & 0xff00_0000 == 0 && self.stack_len == 0
    }

    /// Whether the walk has handed out its last primitive (`next` would return None).
    pub fn is_done(&self) -> bool {
        self.primitives.y == 0 && self.is_over()
    }

    /// The next primitive of the current group, taken from it; None once the group is done.
    pub fn take(&mut self) -> Option<u32> {
        if self.primitives.y == 0 {
            return None;
        }
        let offset = 31 - self.primitives.y.leading_zeros();
        self.primitives.y &= !(1u32 << offset);
        Some(self.primitives.x + offset)
    }

    /// The next primitive, one at a time: the group's next, else the next group's first; None
    /// when the walk is over (WGSL's `walk_next`, a mesh's walk).
    pub fn next(&mut self, nodes: &[CwBvhNode], t_max: f32) -> Option<u32> {
        if self.primitives.y == 0 && !self.next_group(nodes, t_max) {
            return None;
        }
        self.take()
    }
}

/// Walks the tree for `ray` with a stack of `stack` entries, calling `visit(primitive,
/// t_max)` for every primitive of every leaf the ray's box test reaches, with the current
/// `t_max`; `visit` returns the new `t_max` (a closest-hit search shrinks it) or None to stop
/// the walk (an any-hit search). Group by group, as WGSL's `query_scene`.
pub fn traverse(
    nodes: &[CwBvhNode],
    stack: usize,
    ray: &Ray,
    t_max: f32,
    mut visit: impl FnMut(u32, f32) -> Option<f32>,
) {
    if nodes.is_empty() {
        return;
    }
    let mut walk = Walk::start(0, stack, ray);
    let mut t_max = t_max;
    while walk.next_group(nodes, t_max) {
        while let Some(primitive) = walk.take() {
            match visit(primitive, t_max) {
                Some(t) => t_max = t,
                None => return,
            }
        }
        if walk.is_over() {
            return;
        }
    }
}

/// `traverse` of the tree whose root is `nodes[root]` (a mesh's BVH among the scene's nodes),
/// one primitive at a time, as WGSL's mesh walks: the same primitives in the same order.
pub fn traverse_from(
    nodes: &[CwBvhNode],
    root: u32,
    stack: usize,
    ray: &Ray,
    t_max: f32,
    mut visit: impl FnMut(u32, f32) -> Option<f32>,
) {
    if nodes.is_empty() {
        return;
    }
    let mut walk = Walk::start(root, stack, ray);
    let mut t_max = t_max;
    while let Some(primitive) = walk.next(nodes, t_max) {
        match visit(primitive, t_max) {
            Some(t) => t_max = t,
            None => return,
        }
        if walk.is_done() {
            return;
        }
    }
}
