//! How many loop iterations the megakernel runs for one sample, at most, in an 8-lane chunk:
//! what fits under the loop cap of a software adapter (`plan::SOFTWARE_LOOP_CAP`, gallivm's).
//! gallivm runs a chunk of 8 invocations in lockstep: each time the chunk enters a loop, the loop
//! runs as often as its longest active lane needs, and once when no lane is active; every
//! iteration of every loop counts against one limit, past which every loop ends after one
//! iteration, silently. So the bound counts, for each loop of `shaders/*.wgsl`, the most
//! iterations per entry, times the most entries, as if every loop were entered wherever the code
//! has it (masked lanes still run it). Where lanes split one walk into different calls (a
//! chunk's walk of several calls runs, per call, its slowest lane's iterations), the bound takes
//! the smaller of two sure counts: all calls at their longest, or the 8 lanes' whole walks one
//! after another. The kernel's own detector (`GpuError::LoopsCut`) stays the guard; this only
//! decides how many samples one dispatch may trace there. It knows nothing of devices.

use crate::cpu::medium::MEDIUM_CROSSINGS;
use crate::cpu::mesh::mesh_words;
use crate::cpu::noise::TURBULENCE_DEPTH;
use crate::layout::variant::Variant;
use crate::layout::{SceneBuffers, SHAPE_KIND_MASK, SHAPE_MESH};

/// Invocations a chunk runs in lockstep (256-bit gallivm, 32-bit lanes).
const LANES: u64 = 8;

/// The most primitives of one group (`walk_next_group`): a node's 8 children, up to 24 leaf
/// primitives in unary.
const GROUP_PRIMITIVES: u64 = 24;

/// Chunk iterations of one walk of the scene (`query_scene`): of a tree of `nodes` nodes over
/// `leaves` leaf primitives, then of `unbounded` primitives a group each, each test running `test`
/// more: the loop over groups (a lane's turns are its groups, one per node visit at most and one
/// per leaf primitive, or one turn when it has none: the walk stops at its last group,
/// `walk_is_over`, unless nodes that give no group are left, one more turn that visits them, so at
/// most leaves + 1 turns), in each turn `walk_next_group`'s loop (a node visit an iteration:
/// `intersect_node` has no loop, and the next node group is popped in the turn that visits, so that
/// no iteration goes without a visit) and the loop over the group's primitives. A turn's loop runs
/// its longest lane's iterations, once with no lane in it; a lane visits each node once and tests
/// each primitive once. So each inner loop is bounded twice, by every turn at its longest and by
/// the 8 lanes' whole walks one after another (and one turn per entry with no lane), and the
/// smaller is taken.
fn walk(nodes: u64, leaves: u64, unbounded: u64, test: u64) -> u64 {
    let turns = (nodes.min(leaves + 1) + unbounded).max(1);
    let visits = (turns * nodes.max(1)).min(turns + LANES * nodes);
    let group = leaves.clamp(1, GROUP_PRIMITIVES);
    let tests = (turns * (group + 1)).min(turns + LANES * (leaves + unbounded));
    turns + visits + tests * (1 + test)
}

/// Chunk iterations of a mesh's walk (`mesh_root`) of a tree of `nodes` nodes over `triangles`
/// triangles, one at a time: its loop, once per triangle returned (and once more, kept though
/// the walk stops at its last triangle, `walk_is_done`), each turn with `walk_next`'s inner loop
/// (`walk_next_group`'s, a node visit an iteration). A lane's call runs at most every node
/// visit, every stack pop and one return (2 nodes + 2); a lane's whole walk at most 2 nodes +
/// triangles + 1 iterations, the calls' ends included.
fn mesh_walk(nodes: u64, triangles: u64) -> u64 {
    let calls = triangles + 1;
    let per_call = calls * (2 * nodes + 2);
    let per_lane = LANES * (2 * nodes + triangles + 1 + calls);
    calls + per_call.min(per_lane)
}

/// Chunk iterations of one query, closest-hit or any-hit: a walk of the tree and the unbounded
/// primitives, each test running, in a kernel with meshes, a mesh instance's walk of its mesh
/// (run once with no lane in it when the primitive is no mesh). The shape tests have no loop
/// (a quadric's two roots and a cuboid's slabs are written out).
/// The nearest's surface, after the walk (`primitive_surface`), has no loop.
fn query(buffers: &SceneBuffers, kernel: &Variant) -> u64 {
    let header = &buffers.header;
    let nodes = u64::from(header.node_count);
    let bounded = u64::from(header.bounded_count);
    let unbounded = u64::from(header.primitive_count.saturating_sub(header.bounded_count));
    let triangles = buffers
        .primitives
        .iter()
        .filter(|p| p.kind & SHAPE_KIND_MASK == SHAPE_MESH)
        .map(|p| u64::from(mesh_words(p)[3]))
        .max()
        .unwrap_or(0);
    let mesh = if kernel.uses("USE_MESH") {
        mesh_walk(nodes, triangles)
    } else {
        0
    };
    walk(nodes, bounded, unbounded, mesh)
}

/// Iterations of a segment's lookups with loops, in a kernel that compiles them: up to four
/// evaluations of a noise texture (its loop of up to `TURBULENCE_DEPTH` octaves; a cell's 8
/// lattice corners are written out), and the environment's four binary searches over its rows
/// and columns (once each without a map).
fn lookups(buffers: &SceneBuffers, kernel: &Variant) -> u64 {
    let mut n = 0;
    if kernel.uses("USE_NOISE") {
        n += 4 * u64::from(TURBULENCE_DEPTH);
    }
    if kernel.uses("USE_ENVIRONMENT") {
        let size = buffers.header.env_width.max(buffers.header.env_height);
        n += 4 * (u64::from(u32::BITS - size.leading_zeros()) + 1);
    }
    n
}

/// At most the loop iterations an 8-lane chunk of `kernel` runs for one sample of `buffers`:
/// `max_depth` segments, each a turn of the entry point's loop with a closest-hit query, a
/// shadow ray in its own loop (one turn with an any-hit query; in a kernel with media up to
/// `MEDIUM_CROSSINGS` turns, each one query) and the lookups; and one iteration more, for the
/// one turn the loop runs in a chunk whose lanes all returned before it. The entry point runs
/// a lane's samples as one loop of segments, a lane starting its next path in the turn its
/// last one ended (`render.wgsl`): the chunk runs that loop as long as its busiest lane, at
/// most `max_depth` turns per sample, each turn running at most one segment's inner loops, so
/// `samples` times this bounds a dispatch's chunk.
pub fn per_sample(buffers: &SceneBuffers, kernel: &Variant) -> u64 {
    let crossings = if kernel.uses("USE_MEDIA") {
        u64::from(MEDIUM_CROSSINGS)
    } else {
        1
    };
    let queries = (1 + crossings) * query(buffers, kernel);
    let segment = queries + crossings + lookups(buffers, kernel) + 1;
    u64::from(buffers.header.max_depth.max(1)) * segment + 1
}
