//! How many loop iterations the megakernel runs for one sample, at most: what fits under the
//! loop cap of a software adapter (`plan::SOFTWARE_LOOP_CAP`, gallivm's). gallivm runs an
//! 8-lane chunk of invocations in lockstep, each loop as long as its longest lane and at least
//! once, and counts every iteration of every loop against one limit; past it, every loop ends
//! after one iteration, silently. The bound below counts, for each loop of `shaders/*.wgsl`,
//! the most iterations any lane can run, from the scene's sizes alone, so that a chunk's count
//! never exceeds it. The kernel's own detector (`GpuError::LoopsCut`) stays the guard; this
//! only decides how many samples one dispatch may trace there. It knows nothing of devices.

use crate::cpu::medium::MEDIUM_CROSSINGS;
use crate::cpu::mesh::mesh_words;
use crate::cpu::noise::TURBULENCE_DEPTH;
use crate::layout::{SceneBuffers, SHAPE_KIND_MASK, SHAPE_MESH};

/// Iterations of the walk of a tree of `nodes` nodes over `leaves` primitives, per
/// `bvh.wgsl`: `walk_next` tests each node once and returns each primitive once, with at most
/// one iteration per node that only pops the stack and one that ends the walk (2 nodes +
/// leaves + 1); `intersect_node` loops over 8 children per node tested; the query's own loop
/// runs once per primitive tested and once more.
fn walk(nodes: u64, leaves: u64) -> u64 {
    (2 * nodes + leaves + 1) + 8 * nodes + (leaves + 1)
}

/// At most the loop iterations of one closest-hit or any-hit query of the scene: the walk of
/// the top-level tree, the unbounded primitives, the loops inside the shape tests (the
/// cuboid's 3 axes, a quadric's 2 roots), and for every mesh instance the walk of a mesh tree
/// (taken as large as all the nodes, a loose but sure bound) over its triangles.
fn query(buffers: &SceneBuffers) -> u64 {
    let header = &buffers.header;
    let nodes = u64::from(header.node_count);
    let tested = u64::from(header.primitive_count);
    let meshes: u64 = buffers
        .primitives
        .iter()
        .filter(|p| p.kind & SHAPE_KIND_MASK == SHAPE_MESH)
        .map(|p| walk(nodes, u64::from(mesh_words(p)[3])))
        .sum();
    walk(nodes, tested) + 3 * tested + meshes
}

/// Texture and light lookups of one segment with loops: up to four evaluations of a noise
/// texture (8 lattice corners and `TURBULENCE_DEPTH` octaves each), and the environment's
/// binary searches over its rows and columns (two to sample, two for its density).
fn lookups(buffers: &SceneBuffers) -> u64 {
    let noise = 4 * (8 + u64::from(TURBULENCE_DEPTH));
    let size = buffers.header.env_width.max(buffers.header.env_height);
    let search = u64::from(u32::BITS - size.leading_zeros()) + 1;
    noise + 4 * search
}

/// At most the loop iterations the kernel runs for one sample of `buffers`, in any 8-lane
/// chunk: `max_depth` segments, each a closest-hit query, a shadow ray (one any-hit query, or
/// with media up to `MEDIUM_CROSSINGS` closest-hit queries through boundaries, in their own
/// loop), the lookups, and its turn of the path loop; and the sample loop's turn.
pub fn per_sample(buffers: &SceneBuffers) -> u64 {
    let crossings = u64::from(MEDIUM_CROSSINGS);
    let shadow = if buffers.header.media == 0 {
        1
    } else {
        1 + crossings
    };
    let segment = (1 + shadow) * query(buffers) + crossings + lookups(buffers) + 1;
    u64::from(buffers.header.max_depth.max(1)) * segment + 1
}
