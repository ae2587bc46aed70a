//! The binned SAH (or median) build of the binary tree, in parallel for large subtrees with a
//! result that does not depend on the thread count.

use candela_engine::frame::BvhBuild;
use candela_engine::math::Aabb;
use glam::Vec3;
use rayon::prelude::*;

use super::{LEAF_ALIGN, Node, PADDING};

const BINS: usize = 32;
/// Leaves always made below this size; SAH may keep up to `MAX_SAH_LEAF` in one leaf.
const MAX_LEAF: usize = 4;
pub(super) const MAX_SAH_LEAF: usize = 16;
/// Subtrees larger than this are built with rayon::join, and their binning is chunked in
/// parallel; results do not depend on threads.
const PARALLEL_THRESHOLD: usize = 32 * 1024;
const PARALLEL_CHUNK: usize = 8 * 1024;
/// SAH cost of visiting a node, relative to testing one packet of four primitives (leaves cost
/// ⌈n/4⌉ packets, see `blocks`). Measured on the dragon (1 thread, 8-wide nodes): 0.5, 1, 2 and 4
/// trace at the same speed within noise (~1.85 M incoherent rays/s); 2 builds fastest.
const TRAVERSAL_COST: f32 = 2.0;
// Leaf sizes are stored in a byte.
const _: () = assert!(MAX_SAH_LEAF <= u8::MAX as usize && MAX_LEAF <= MAX_SAH_LEAF);

/// The deepest a leaf may sit (the root at depth 0). The GPU walks the binary tree with a fixed
/// stack of `MAX_DEPTH` entries and pushes at most one node per level, so a deeper tree would
/// overflow it and silently lose hits; the CPU's walk spills, but shares the bound.
pub const MAX_DEPTH: usize = 63;

/// Levels that halving `n` primitives into leaves of at most `MAX_LEAF` takes (`forced_leaves`).
fn halving_levels(n: usize) -> usize {
    let (mut n, mut levels) = (n, 0);
    while n > MAX_LEAF {
        n = n.div_ceil(2);
        levels += 1;
    }
    levels
}

/// Copies each leaf's primitives to the next multiple of LEAF_ALIGN and points the leaf there.
pub(super) fn align_leaves(nodes: &mut [Node], order: &[u32]) -> Vec<u32> {
    let mut aligned = Vec::with_capacity(order.len() + order.len() / 2);
    for leaf in nodes.iter_mut().filter(|n| n.count > 0) {
        let start = leaf.offset as usize;
        leaf.offset = aligned.len() as u32;
        aligned.extend_from_slice(&order[start..start + leaf.count as usize]);
        aligned.resize(aligned.len().next_multiple_of(LEAF_ALIGN), PADDING);
    }
    aligned
}

pub(super) fn node_area(n: &Node) -> f32 {
    area(&Aabb { min: n.min, max: n.max })
}

pub(super) struct Builder<'a> {
    pub(super) bounds: &'a [Aabb],
    pub(super) centroids: &'a [Vec3],
    pub(super) method: BvhBuild,
}

impl Builder<'_> {
    /// Builds the subtree over `prims` (a window of the order array starting at `first`) and
    /// returns its nodes with child offsets relative to the whole array.
    /// Bounds of the primitives and of their centroids in one pass (chunked in parallel for
    /// large nodes; min/max reductions are exact, so the result does not depend on threads).
    fn measure(&self, prims: &[u32]) -> (Aabb, Aabb) {
        let one = |chunk: &[u32]| {
            chunk.iter().fold((Aabb::EMPTY, Aabb::EMPTY), |(b, c), &p| {
                (b.union(self.bounds[p as usize]), c.including(self.centroids[p as usize]))
            })
        };
        if prims.len() > PARALLEL_THRESHOLD {
            prims
                .par_chunks(PARALLEL_CHUNK)
                .map(one)
                .reduce(|| (Aabb::EMPTY, Aabb::EMPTY), |a, b| (a.0.union(b.0), a.1.union(b.1)))
        } else {
            one(prims)
        }
    }

    /// Counts and boxes of the primitives in each of BINS centroid bins along all three axes, in
    /// one pass (chunked in parallel for large nodes; counts and unions merge exactly).
    fn bin(&self, prims: &[u32], cb: &Aabb) -> Bins {
        let extent = cb.max - cb.min;
        let scale = Vec3::select(extent.cmpgt(Vec3::ZERO), BINS as f32 / extent, Vec3::ZERO);
        let one = |chunk: &[u32]| {
            let mut bins = Bins::default();
            for &p in chunk {
                let c =
                    ((self.centroids[p as usize] - cb.min) * scale).as_uvec3().min(glam::UVec3::splat(BINS as u32 - 1));
                for axis in 0..3 {
                    let b = c[axis] as usize;
                    bins.counts[axis][b] += 1;
                    bins.boxes[axis][b] = bins.boxes[axis][b].union(self.bounds[p as usize]);
                }
            }
            bins
        };
        if prims.len() > PARALLEL_THRESHOLD {
            prims.par_chunks(PARALLEL_CHUNK).map(one).reduce(Bins::default, Bins::merge)
        } else {
            one(prims)
        }
    }

    /// Builds the subtree over `prims` at `depth`. Invariant: `depth + halving_levels(n) ≤
    /// MAX_DEPTH`, so halving can always finish within the cap; where one more SAH level would
    /// break it (a degenerate mesh whose splits peel off a few primitives at a time), the rest is
    /// halved instead. Every SAH child is smaller than its parent, so the invariant carries down.
    pub(super) fn build(&self, prims: &mut [u32], first: usize, depth: usize) -> Vec<Node> {
        let (bounds, centroid_bounds) = self.measure(prims);
        let leaf = |prims: &[u32]| Node {
            min: bounds.min,
            max: bounds.max,
            offset: first as u32,
            count: prims.len() as u16,
            axis: 0,
        };
        if prims.len() <= MAX_LEAF {
            return vec![leaf(prims)];
        }
        if depth + halving_levels(prims.len()) >= MAX_DEPTH {
            return self.forced_leaves(prims, first, bounds);
        }
        let (axis, mid) = match self.split(prims, &bounds, &centroid_bounds) {
            Split::At(axis, mid) => (axis, mid),
            Split::Leaf => return vec![leaf(prims)],
            Split::Degenerate => return self.forced_leaves(prims, first, bounds),
        };
        let (left, right) = prims.split_at_mut(mid);
        let (left_nodes, right_nodes) = if left.len() + right.len() > PARALLEL_THRESHOLD {
            rayon::join(|| self.build(left, first, depth + 1), || self.build(right, first + mid, depth + 1))
        } else {
            (self.build(left, first, depth + 1), self.build(right, first + mid, depth + 1))
        };
        let mut nodes = Vec::with_capacity(1 + left_nodes.len() + right_nodes.len());
        let right_start = 1 + left_nodes.len();
        nodes.push(Node { min: bounds.min, max: bounds.max, offset: 0, count: 0, axis: axis as u16 });
        nodes.extend(left_nodes.into_iter().map(|n| shift(n, 1)));
        nodes.extend(right_nodes.into_iter().map(|n| shift(n, right_start)));
        nodes[0].offset = right_start as u32;
        nodes
    }

    /// Identical centroids cannot be split by position: split the list in halves instead.
    pub(super) fn forced_leaves(&self, prims: &mut [u32], first: usize, bounds: Aabb) -> Vec<Node> {
        if prims.len() <= MAX_LEAF {
            return vec![Node {
                min: bounds.min,
                max: bounds.max,
                offset: first as u32,
                count: prims.len() as u16,
                axis: 0,
            }];
        }
        let mid = prims.len() / 2;
        let (l, r) = prims.split_at_mut(mid);
        let left = self.forced_leaves_bounded(l, first);
        let right = self.forced_leaves_bounded(r, first + mid);
        let right_start = 1 + left.len();
        let mut nodes = vec![Node { min: bounds.min, max: bounds.max, offset: right_start as u32, count: 0, axis: 0 }];
        nodes.extend(left.into_iter().map(|n| shift(n, 1)));
        nodes.extend(right.into_iter().map(|n| shift(n, right_start)));
        nodes
    }

    fn forced_leaves_bounded(&self, prims: &mut [u32], first: usize) -> Vec<Node> {
        let bounds = prims.iter().fold(Aabb::EMPTY, |b, &p| b.union(self.bounds[p as usize]));
        self.forced_leaves(prims, first, bounds)
    }

    /// Chooses the split axis and partitions `prims`.
    fn split(&self, prims: &mut [u32], bounds: &Aabb, cb: &Aabb) -> Split {
        let extent = cb.max - cb.min;
        if self.method == BvhBuild::Median {
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            if extent[axis] <= 0.0 {
                return Split::Degenerate;
            }
            let mid = prims.len() / 2;
            prims.select_nth_unstable_by(mid, |&a, &b| {
                self.centroids[a as usize][axis].total_cmp(&self.centroids[b as usize][axis]).then(a.cmp(&b))
            });
            return Split::At(axis, mid);
        }
        let mut best: Option<(f32, usize, usize)> = None;
        let bins = self.bin(prims, cb);
        for axis in 0..3 {
            if extent[axis] <= 0.0 {
                continue;
            }
            let (counts, boxes) = (&bins.counts[axis], &bins.boxes[axis]);
            // Sweep: areas and counts left of each of the BINS−1 planes, then right of them.
            let mut left_area = [0f32; BINS];
            let mut left_count = [0usize; BINS];
            let (mut acc, mut n) = (Aabb::EMPTY, 0);
            for i in 0..BINS - 1 {
                acc = acc.union(boxes[i]);
                n += counts[i] as usize;
                left_area[i] = area(&acc);
                left_count[i] = n;
            }
            let (mut acc, mut n) = (Aabb::EMPTY, 0);
            for i in (1..BINS).rev() {
                acc = acc.union(boxes[i]);
                n += counts[i] as usize;
                let plane = i - 1;
                let cost = left_area[plane] * blocks(left_count[plane]) + area(&acc) * blocks(n);
                if left_count[plane] > 0 && n > 0 && best.is_none_or(|(c, _, _)| cost < c) {
                    best = Some((cost, axis, plane));
                }
            }
        }
        let Some((cost, axis, plane)) = best else { return Split::Degenerate };
        let leaf_cost = blocks(prims.len());
        let split_cost = TRAVERSAL_COST + cost / area(bounds).max(f32::MIN_POSITIVE);
        if prims.len() <= MAX_SAH_LEAF && split_cost >= leaf_cost {
            return Split::Leaf;
        }
        let scale = BINS as f32 / extent[axis];
        let goes_left =
            |p: &u32| ((((self.centroids[*p as usize][axis] - cb.min[axis]) * scale) as usize).min(BINS - 1)) <= plane;
        let mid = partition(prims, goes_left);
        if mid > 0 && mid < prims.len() { Split::At(axis, mid) } else { Split::Degenerate }
    }
}

#[derive(Clone, Copy)]
struct Bins {
    counts: [[u32; BINS]; 3],
    boxes: [[Aabb; BINS]; 3],
}

impl Default for Bins {
    fn default() -> Self {
        Bins { counts: [[0; BINS]; 3], boxes: [[Aabb::EMPTY; BINS]; 3] }
    }
}

impl Bins {
    fn merge(mut self, other: Bins) -> Bins {
        for axis in 0..3 {
            for b in 0..BINS {
                self.counts[axis][b] += other.counts[axis][b];
                self.boxes[axis][b] = self.boxes[axis][b].union(other.boxes[axis][b]);
            }
        }
        self
    }
}

enum Split {
    At(usize, usize),
    /// SAH prefers not splitting this small set.
    Leaf,
    /// No split separates the centroids.
    Degenerate,
}

fn shift(mut n: Node, by: usize) -> Node {
    if n.count == 0 {
        n.offset += by as u32;
    }
    n
}

/// Primitives are tested LEAF_ALIGN at a time: a leaf of n costs ⌈n/4⌉ tests.
fn blocks(n: usize) -> f32 {
    n.div_ceil(LEAF_ALIGN) as f32
}

fn area(b: &Aabb) -> f32 {
    if b.is_empty() {
        return 0.0;
    }
    let d = b.max - b.min;
    2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
}

/// In-place two-pointer partition: elements for which `left` holds come first. It depends on
/// nothing but the input order, so the tree is the same on any number of threads.
fn partition(items: &mut [u32], left: impl Fn(&u32) -> bool) -> usize {
    let (mut i, mut j) = (0, items.len());
    while i < j {
        if left(&items[i]) {
            i += 1;
        } else {
            j -= 1;
            items.swap(i, j);
        }
    }
    i
}
