//! A top-down binned-SAH builder of binary BVHs: the `obvhs::bvh2::Bvh2` (one primitive per
//! leaf) that `obvhs` then collapses into its compressed wide BVH. It knows nothing of what the
//! boxes bound.
//!
//! Why not `obvhs`'s own PLOC builder: PLOC merges, in each pass, only the pairs of nodes that
//! are each other's cheapest neighbour, and it breaks ties of equal cost toward the farther
//! candidate (its distance-1 pass marks a node "merge right" unless the left pair is strictly
//! cheaper). On equal costs, as on coincident boxes, boxes nested about one centre or boxes
//! evenly spaced along a line, no pair is mutual except the last one, so each pass merges one
//! pair: n passes of O(n), a chain n levels deep, which its recursive CWBVH conversion then
//! overflows the stack on.
//!
//! This builder splits top-down instead, so its work is bounded whatever the boxes are:
//! - each node's primitives are binned by centroid into `BINS` slabs along each axis, and split
//!   at the slab boundary of least surface-area cost (Wald 2007, "On fast construction of
//!   SAH-based bounding volume hierarchies");
//! - when every centroid is the same point (coincident primitives), the node is split in half
//!   by index, which gives a balanced subtree;
//! - when the depth budget would not fit a balanced subtree below a node, its primitives are
//!   split at their median along the widest centroid axis instead, so the tree is never deeper
//!   than the budget (median splits halve the count at every level).
//!
//! Each level costs O(n) (one binning pass and one partition pass), and there are at most
//! `depth_budget` levels, so a build is O(n · budget), near-linear.
//!
//! The top of the tree is split on one thread until every node still to split holds at most a
//! share of the primitives (`grain`); those subtrees, over disjoint ranges of the boxes, are
//! then built on every thread (rayon) and appended. A node is split the same way whichever
//! thread splits it, so the tree does not depend on the number of threads.

use glam::{UVec3, Vec3A};
use obvhs::{aabb::Aabb, bvh2::node::Bvh2Node};
use rayon::prelude::*;

/// Slabs per axis of the binned SAH.
const BINS: usize = 16;

/// Subtrees of at most this many primitives are never split across threads: below it, the
/// cost of a task is less than that of handing it over.
const PARALLEL_MIN: usize = 1 << 14;

/// A node still to be split: its slot in `nodes`, its primitives (positions `start..end` of the
/// reordered boxes), its depth (the root is 1), the bounds of its boxes and of their centroids.
#[derive(Clone, Copy)]
struct Task {
    node: usize,
    start: usize,
    end: usize,
    depth: u32,
    bounds: Aabb,
    centroids: Aabb,
}

/// One slab of one axis: the bounds of the boxes whose centroid falls in it, and their count.
#[derive(Clone, Copy)]
struct Bin {
    bounds: Aabb,
    count: u32,
}

impl Default for Bin {
    fn default() -> Self {
        Bin {
            bounds: Aabb::empty(),
            count: 0,
        }
    }
}

/// The split chosen for a node: the primitives whose centroid lies in slabs below `bin` of
/// `axis` go left, with the bounds the bins give each side.
struct Split {
    axis: usize,
    bin: usize,
    /// The slabs the axis was cut into.
    bins: usize,
    left: Aabb,
    right: Aabb,
}

/// The primitives being built over: their boxes and their original indices, reordered together
/// so that every node's primitives are one contiguous range (read in order, not scattered).
struct Items<'a> {
    boxes: &'a mut [Aabb],
    indices: &'a mut [u32],
}

impl Items<'_> {
    fn swap(&mut self, a: usize, b: usize) {
        self.boxes.swap(a, b);
        self.indices.swap(a, b);
    }
}

/// Builds a binary BVH with one primitive per leaf and at most `depth_budget` levels of inner
/// nodes above the leaves (a budget below `⌈log₂ n⌉` is raised to it, the least any binary tree
/// needs). `boxes` (at least one) and `indices` are reordered together; a leaf's `first_index`
/// is a position in them, so `indices` then maps each leaf position to what was at that index.
pub fn build_bvh2(boxes: &mut [Aabb], indices: &mut [u32], depth_budget: u32) -> Vec<Bvh2Node> {
    assert!(!boxes.is_empty(), "a BVH needs at least one box");
    assert_eq!(boxes.len(), indices.len());
    let n = boxes.len();
    let budget = depth_budget.max(ceil_log2(n));
    // Each thread gets about four subtrees, for balance; one thread builds it all in one loop.
    let threads = rayon::current_num_threads();
    let grain = if threads > 1 {
        (n / (4 * threads)).max(PARALLEL_MIN)
    } else {
        0
    };
    let root = root_task(boxes);
    let mut items = Items { boxes, indices };
    let mut nodes = Vec::with_capacity(2 * n - 1);
    let subtrees = grow(&mut items, root, budget, grain, &mut nodes);
    for (task, sub) in build_subtrees(items, subtrees, budget) {
        append(&mut nodes, task.node, task.start, sub);
    }
    nodes
}

/// The task of the root over all of `boxes`.
fn root_task(boxes: &[Aabb]) -> Task {
    let (bounds, centroids) = range_bounds(boxes);
    Task {
        node: 0,
        start: 0,
        end: boxes.len(),
        depth: 1,
        bounds,
        centroids,
    }
}

/// Splits `root` and its descendants into `nodes` (the root's node is pushed first) until
/// the nodes left hold at most `grain` primitives; returns those, unsplit (a `grain` of 0
/// builds everything here).
fn grow(
    items: &mut Items,
    root: Task,
    budget: u32,
    grain: usize,
    nodes: &mut Vec<Bvh2Node>,
) -> Vec<Task> {
    nodes.push(Bvh2Node::default());
    let mut scratch = Scratch::new();
    let mut left_over = Vec::new();
    let mut tasks = vec![root];
    while let Some(task) = tasks.pop() {
        if task.end - task.start == 1 {
            nodes[task.node] = Bvh2Node::new(task.bounds, 1, task.start as u32);
            continue;
        }
        if task.end - task.start <= grain {
            left_over.push(task);
            continue;
        }
        let (left, right) = split(items, &task, budget, &mut scratch);
        let first = nodes.len();
        nodes[task.node] = Bvh2Node::new(task.bounds, 0, first as u32);
        nodes.push(Bvh2Node::default());
        nodes.push(Bvh2Node::default());
        tasks.push(Task {
            node: first,
            ..left
        });
        tasks.push(Task {
            node: first + 1,
            ..right
        });
    }
    left_over
}

/// Builds each of `tasks` (disjoint ranges of `items`) as a tree of its own, on every thread:
/// its nodes from its root at 0, its leaves' positions relative to its range.
fn build_subtrees(items: Items, mut tasks: Vec<Task>, budget: u32) -> Vec<(Task, Vec<Bvh2Node>)> {
    tasks.sort_unstable_by_key(|t| t.start);
    let (mut boxes, mut indices) = (items.boxes, items.indices);
    let mut offset = 0;
    let mut jobs = Vec::with_capacity(tasks.len());
    for task in tasks {
        let (_, rest) = std::mem::take(&mut boxes).split_at_mut(task.start - offset);
        let (range, rest) = rest.split_at_mut(task.end - task.start);
        boxes = rest;
        let (_, rest) = std::mem::take(&mut indices).split_at_mut(task.start - offset);
        let (index_range, rest) = rest.split_at_mut(task.end - task.start);
        indices = rest;
        offset = task.end;
        jobs.push((task, range, index_range));
    }
    // The largest first, so that no thread is left with a large one at the end.
    jobs.sort_unstable_by_key(|(t, _, _)| std::cmp::Reverse(t.end - t.start));
    jobs.into_par_iter()
        .map(|(task, boxes, indices)| {
            let root = Task {
                node: 0,
                start: 0,
                end: boxes.len(),
                ..task
            };
            let mut items = Items { boxes, indices };
            let mut nodes = Vec::with_capacity(2 * (task.end - task.start) - 1);
            let rest = grow(&mut items, root, budget, 0, &mut nodes);
            debug_assert!(rest.is_empty());
            (task, nodes)
        })
        .collect()
}

/// Appends the subtree `sub` (its root at 0, leaf positions from 0) as the node `slot` of
/// `nodes`, its leaves' positions moved to start at `start`: the root takes `slot`, node k ≥ 1
/// goes to the end, so that children stay after their parents and siblings stay adjacent.
fn append(nodes: &mut Vec<Bvh2Node>, slot: usize, start: usize, sub: Vec<Bvh2Node>) {
    let base = nodes.len() as u32;
    let moved = |mut node: Bvh2Node| {
        if node.prim_count > 0 {
            node.first_index += start as u32;
        } else {
            node.first_index += base - 1;
        }
        node
    };
    let mut sub = sub.into_iter();
    nodes[slot] = moved(sub.next().expect("a subtree has a root"));
    nodes.extend(sub.map(moved));
}

/// Splits `task`'s primitives in two (reordering its range of `items`) and gives the two
/// children's tasks (their `node` still to be set).
fn split(items: &mut Items, task: &Task, budget: u32, scratch: &mut Scratch) -> (Task, Task) {
    let (start, end) = (task.start, task.end);
    let count = end - start;
    let child = |start, end, (bounds, centroids)| Task {
        node: 0,
        start,
        end,
        depth: task.depth + 1,
        bounds,
        centroids,
    };
    // A binned split may leave count - 1 primitives on one side; when even a balanced subtree
    // over those would pass the budget, split at the median (which keeps the invariant
    // depth - 1 + ⌈log₂ count⌉ ≤ budget that the root starts with).
    let balanced_only = task.depth + ceil_log2(count - 1) > budget;
    let binned = if balanced_only {
        None
    } else if count == 2 {
        // Two primitives: one leaf each, whatever the bins would say.
        let (a, b) = (items.boxes[start], items.boxes[start + 1]);
        let (ca, cb) = (Aabb::from_point(a.center()), Aabb::from_point(b.center()));
        return (
            child(start, start + 1, (a, ca)),
            child(start + 1, end, (b, cb)),
        );
    } else {
        best_split(&items.boxes[start..end], &task.centroids, scratch)
    };
    let mid = match binned {
        Some(s) => {
            let (mid, left, right) = partition(items, start, end, &task.centroids, &s);
            return (
                child(start, mid, (s.left, left)),
                child(mid, end, (s.right, right)),
            );
        }
        None if task.centroids.diagonal().max_element() > 0.0 => {
            let axis = task.centroids.largest_axis();
            select_median(items, start, end, axis);
            start + count / 2
        }
        // Every centroid is the same point: any halving is as good as another.
        None => start + count / 2,
    };
    let left = range_bounds(&items.boxes[start..mid]);
    let right = range_bounds(&items.boxes[mid..end]);
    (child(start, mid, left), child(mid, end, right))
}

/// The bins of one node, kept between nodes so that a small node does not pay for clearing
/// more of them than it uses.
struct Scratch {
    bins: [[Bin; BINS]; 3],
    right: [Bin; BINS],
}

impl Scratch {
    fn new() -> Scratch {
        Scratch {
            bins: [[Bin::default(); BINS]; 3],
            right: [Bin::default(); BINS],
        }
    }
}

/// The slabs per axis for a node of `count` primitives: `BINS`, or fewer for a small node (a
/// slab per primitive is as fine a split as binning can tell).
fn bin_count(count: usize) -> usize {
    count.clamp(2, BINS)
}

/// The binned split of least SAH cost of `boxes`, or None when their centroids do not spread
/// along any axis (all the same point).
fn best_split(boxes: &[Aabb], centroids: &Aabb, scratch: &mut Scratch) -> Option<Split> {
    let extent = centroids.diagonal();
    let bins = bin_count(boxes.len());
    for axis_bins in &mut scratch.bins {
        axis_bins[..bins].fill(Bin::default());
    }
    let slabs = Slabs::new(centroids, bins);
    for b in boxes {
        let k = slabs.of(b.center());
        for (axis, axis_bins) in scratch.bins.iter_mut().enumerate() {
            if extent[axis] > 0.0 {
                let bin = &mut axis_bins[k[axis] as usize];
                bin.bounds = bin.bounds.union(b);
                bin.count += 1;
            }
        }
    }
    let mut best: Option<(f64, Split)> = None;
    for (axis, axis_bins) in scratch.bins.iter().enumerate() {
        if extent[axis] <= 0.0 {
            continue;
        }
        // Right-hand sides first: the bins from k up, for every boundary k.
        let right = &mut scratch.right;
        let mut acc = Bin::default();
        for k in (1..bins).rev() {
            acc = merge(&acc, &axis_bins[k]);
            right[k] = acc;
        }
        let mut left = Bin::default();
        for k in 1..bins {
            left = merge(&left, &axis_bins[k - 1]);
            let r = &right[k];
            if left.count == 0 || r.count == 0 {
                continue;
            }
            // In f64: an area of (2·10¹⁸)² times a million primitives overflows f32.
            let cost = f64::from(left.bounds.half_area()) * f64::from(left.count)
                + f64::from(r.bounds.half_area()) * f64::from(r.count);
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                let split = Split {
                    axis,
                    bin: k,
                    bins,
                    left: left.bounds,
                    right: r.bounds,
                };
                best = Some((cost, split));
            }
        }
    }
    best.map(|(_, s)| s)
}

/// Reorders `start..end` of `items` so that the primitives whose centroid bins below the
/// split's slab along its axis come first; returns where the others start, and the bounds of each side's
/// centroids. The bin of each centroid is computed exactly as when it was binned, so the sides
/// are the ones the split's bounds describe.
fn partition(
    items: &mut Items,
    start: usize,
    end: usize,
    centroids: &Aabb,
    split: &Split,
) -> (usize, Aabb, Aabb) {
    let slabs = Slabs::new(centroids, split.bins);
    let (mut left, mut right) = (Aabb::empty(), Aabb::empty());
    let (mut lo, mut hi) = (start, end);
    while lo < hi {
        let c = items.boxes[lo].center();
        if (slabs.of(c)[split.axis] as usize) < split.bin {
            left.extend(c);
            lo += 1;
        } else {
            right.extend(c);
            hi -= 1;
            items.swap(lo, hi);
        }
    }
    (lo, left, right)
}

/// Reorders `start..end` of `items` so that the first half's centroids are at most the second
/// half's along `axis` (Hoare's selection, expected linear time).
fn select_median(items: &mut Items, start: usize, end: usize, axis: usize) {
    let key = |items: &Items, i: usize| items.boxes[i].center()[axis];
    let target = start + (end - start) / 2;
    let (mut lo, mut hi) = (start, end);
    // Invariant: the target position's element is within lo..hi once the others are placed.
    while hi - lo > 1 {
        // The middle element as pivot, moved to the end of the range.
        items.swap(lo + (hi - lo) / 2, hi - 1);
        let pivot = key(items, hi - 1);
        let mut store = lo;
        for i in lo..hi - 1 {
            if key(items, i).total_cmp(&pivot).is_lt() {
                items.swap(i, store);
                store += 1;
            }
        }
        items.swap(store, hi - 1);
        match target.cmp(&store) {
            std::cmp::Ordering::Equal => return,
            std::cmp::Ordering::Less => hi = store,
            std::cmp::Ordering::Greater => lo = store + 1,
        }
    }
}

/// The slabs a node's centroid bounds are cut into, `bins` per axis.
struct Slabs {
    lo: Vec3A,
    scale: Vec3A,
    last: UVec3,
}

impl Slabs {
    fn new(centroids: &Aabb, bins: usize) -> Slabs {
        Slabs {
            lo: centroids.min,
            scale: bins as f32 / centroids.diagonal(),
            last: UVec3::splat(bins as u32 - 1),
        }
    }

    /// The slab of each axis (0..bins) that the centroid `c` falls in. The highest centroid
    /// maps to `bins` and is clamped into the last slab; on an axis without extent (not binned)
    /// or one so thin that its reciprocal overflows, the NaN of 0 · ∞ converts to 0.
    fn of(&self, c: Vec3A) -> UVec3 {
        ((c - self.lo) * self.scale).as_uvec3().min(self.last)
    }
}

/// The union of two bins.
fn merge(a: &Bin, b: &Bin) -> Bin {
    Bin {
        bounds: a.bounds.union(&b.bounds),
        count: a.count + b.count,
    }
}

/// The bounds of `boxes` and of their centroids.
fn range_bounds(boxes: &[Aabb]) -> (Aabb, Aabb) {
    let mut bounds = Aabb::empty();
    let mut centroids = Aabb::empty();
    for b in boxes {
        bounds = bounds.union(b);
        centroids.extend(b.center());
    }
    (bounds, centroids)
}

/// ⌈log₂ n⌉ for n ≥ 1: the levels of inner nodes a balanced binary tree over n leaves has.
pub fn ceil_log2(n: usize) -> u32 {
    usize::BITS - (n.max(1) - 1).leading_zeros()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checks the tree's structure: every primitive in exactly one leaf, every node's box
    /// around its children's; returns the depth in inner-node levels.
    fn check(boxes: &[Aabb], budget: u32) -> u32 {
        let mut reordered = boxes.to_vec();
        let mut indices: Vec<u32> = (0..boxes.len() as u32).collect();
        let nodes = build_bvh2(&mut reordered, &mut indices, budget);
        let mut seen = vec![false; boxes.len()];
        let mut depth = 0;
        let mut stack = vec![(0usize, 0u32)];
        while let Some((n, d)) = stack.pop() {
            let node = &nodes[n];
            if node.prim_count > 0 {
                assert_eq!(node.prim_count, 1);
                let p = indices[node.first_index as usize] as usize;
                assert!(!seen[p], "primitive {p} twice");
                seen[p] = true;
                assert_eq!(node.aabb(), &boxes[p]);
                depth = depth.max(d);
                continue;
            }
            for c in [node.first_index as usize, node.first_index as usize + 1] {
                let (outer, inner) = (node.aabb(), nodes[c].aabb());
                assert!(outer.min.cmple(inner.min).all() && outer.max.cmpge(inner.max).all());
                stack.push((c, d + 1));
            }
        }
        assert!(seen.iter().all(|&s| s), "a primitive is in no leaf");
        assert_eq!(nodes.len(), 2 * boxes.len() - 1);
        depth
    }

    fn cube(c: Vec3A, r: f32) -> Aabb {
        Aabb::new(c - r, c + r)
    }

    #[test]
    fn coincident_nested_and_evenly_spaced_boxes_give_balanced_trees() {
        let n = 5000;
        let same: Vec<Aabb> = (0..n).map(|_| cube(Vec3A::ZERO, 1.0)).collect();
        let nested: Vec<Aabb> = (0..n).map(|i| cube(Vec3A::ZERO, 1.0 + i as f32)).collect();
        let line: Vec<Aabb> = (0..n)
            .map(|i| cube(Vec3A::new(i as f32, 0.0, 0.0), 0.4))
            .collect();
        for (name, boxes) in [("same", same), ("nested", nested), ("line", line)] {
            let depth = check(&boxes, 64);
            // ⌈log₂ 5000⌉ = 13; the binned splits of an even line are within a level or two
            // of it.
            assert!(depth <= 15, "{name}: depth {depth}");
        }
    }

    #[test]
    fn the_depth_budget_bounds_the_tree() {
        // Boxes at 1.9^i along a line: the binned SAH splits off the farthest few at every
        // level, three times deeper than balanced (6 levels) without a budget.
        let boxes: Vec<Aabb> = (0..64)
            .map(|i| cube(Vec3A::new(1.9f32.powi(i), 0.0, 0.0), 1e-3))
            .collect();
        let free = check(&boxes, 10_000);
        assert!(free >= 18, "the unbounded tree is deep: {free}");
        for budget in [6, 8, 12] {
            let depth = check(&boxes, budget);
            assert!(depth <= budget, "budget {budget}: depth {depth}");
        }
    }

    #[test]
    fn one_box_is_a_leaf_and_ceil_log2_counts_levels() {
        assert_eq!(check(&[cube(Vec3A::ONE, 0.5)], 1), 0);
        assert_eq!(
            [1, 2, 3, 4, 5, 1024, 1025].map(ceil_log2),
            [0, 1, 2, 2, 3, 10, 11]
        );
    }
}
