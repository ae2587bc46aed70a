//! A bounding volume hierarchy over any primitives with bounds: binned SAH build (32 bins on
//! centroids, costs in packets of four; large subtrees built in parallel, deterministically),
//! collapsed to flattened `WIDTH`-wide nodes; nearest-child-first traversal for closest hits,
//! farthest-child-first for any hit.

use candela_engine::frame::BvhBuild;
use candela_engine::math::Aabb;
use glam::Vec3;
use rayon::prelude::*;
use wide::f32x8;

use super::intersect::{PACKET_LANES, gamma};

/// 32 bytes. Interior: `count == 0`, left child at `index + 1`, right child at `offset`, split
/// axis in `axis`. Leaf: `count` primitives from `offset` in `Bvh::order`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    pub min: Vec3,
    pub offset: u32,
    pub max: Vec3,
    pub count: u16,
    pub axis: u16,
}

#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// The binary tree as built (depth-first).
    pub nodes: Vec<Node>,
    /// The same tree collapsed to `WIDTH`-wide nodes, which traversal walks (see `WideNode`).
    pub wide: Vec<WideNode>,
    /// Primitive indices in leaf order; every leaf starts at a multiple of `LEAF_ALIGN`, the gaps
    /// filled with `PADDING`, so callers can store leaves in blocks of four.
    pub order: Vec<u32>,
}

/// Children per wide node: the lanes of `f32x8`. Measured on the dragon (1 thread), 8 beats 4:
/// incoherent rays ~1.60 vs ~1.59 M/s, shadow rays ~2.74 vs ~2.57 M/s (fewer levels, so fewer
/// dependent cache misses per ray).
pub const WIDTH: usize = 8;

/// Up to `WIDTH` children's boxes in structure-of-arrays form, so one SIMD slab test checks all
/// eight (the BVH8 of Embree and pbrt's successors). Occupied slots come first (`occupied` has
/// their bits): `LEAF | first` with `counts[i]` primitives, or an interior node index.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct WideNode {
    /// Planes `[min x, min y, min z, max x, max y, max z]`, each for all children. `f32x8` is one
    /// AVX register where the build enables AVX (`-C target-cpu=native`: ~5% more rays/s), two
    /// SSE ones otherwise; measured against two glam `Vec4` groups, the same SSE code is 0–3%
    /// faster on incoherent and shadow rays (dragon, 1 thread).
    pub planes: [f32x8; 6],
    pub children: [u32; WIDTH],
    pub counts: [u8; WIDTH],
    pub occupied: u8,
}

const LEAF: u32 = 1 << 31;
// Leaf sizes are stored in a byte.
const _: () = assert!(MAX_SAH_LEAF <= u8::MAX as usize && MAX_LEAF <= MAX_SAH_LEAF);
/// Leaves start on a boundary of this many `order` entries: the triangle packets' width.
pub const LEAF_ALIGN: usize = PACKET_LANES;
/// The `order` entries between leaves.
pub const PADDING: u32 = u32::MAX;

const BINS: usize = 32;
/// Leaves always made below this size; SAH may keep up to `MAX_SAH_LEAF` in one leaf.
const MAX_LEAF: usize = 4;
const MAX_SAH_LEAF: usize = 16;
/// The most primitives a leaf holds.
pub const MAX_LEAF_PRIMITIVES: usize = MAX_SAH_LEAF;
/// Subtrees larger than this are built with rayon::join, and their binning is chunked in
/// parallel; results do not depend on threads.
const PARALLEL_THRESHOLD: usize = 32 * 1024;
const PARALLEL_CHUNK: usize = 8 * 1024;
/// SAH cost of visiting a node, relative to testing one packet of four primitives (leaves cost
/// ⌈n/4⌉ packets, see `blocks`). Measured on the dragon (1 thread, 8-wide nodes): 0.5, 1, 2 and 4
/// trace at the same speed within noise (~1.85 M incoherent rays/s); 2 builds fastest.
const TRAVERSAL_COST: f32 = 2.0;

impl Bvh {
    pub fn build(bounds: &[Aabb], method: BvhBuild) -> Bvh {
        if bounds.is_empty() {
            return Bvh::default();
        }
        let centroids: Vec<Vec3> = bounds.iter().map(|b| b.center()).collect();
        let mut order: Vec<u32> = (0..bounds.len() as u32).collect();
        let ctx = Builder { bounds, centroids: &centroids, method };
        let mut nodes = if method == BvhBuild::BruteForce {
            let all = bounds.iter().fold(Aabb::EMPTY, |acc, b| acc.union(*b));
            let mut nodes = ctx.forced_leaves(&mut order, 0, all);
            for n in &mut nodes {
                (n.min, n.max) = (all.min, all.max);
            }
            nodes
        } else {
            ctx.build(&mut order, 0)
        };
        let order = align_leaves(&mut nodes, &order);
        let mut wide = Vec::with_capacity(nodes.len() / 2 + 1);
        if nodes[0].count > 0 {
            // A single leaf: one wide node with one occupied slot.
            collapse_leaf_root(&nodes[0], &mut wide);
        } else {
            collapse(&nodes, 0, &mut wide);
        }
        Bvh { nodes, wide, order }
    }

    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map(|n| Aabb { min: n.min, max: n.max }).unwrap_or(Aabb::EMPTY)
    }

    /// Visits leaves nearest first, shrinking `t_max` as `leaf` finds hits, for the ray from
    /// `origin` with `inv_dir = safe_recip(direction)` (callers that also test boxes of their own
    /// compute it once). `leaf(first, prims, t_max)` tests `prims = order[first..first + count]`
    /// and returns the new t_max (a negative value ends the traversal).
    #[inline]
    pub fn traverse(
        &self,
        origin: Vec3,
        inv_dir: Vec3,
        t_max: f32,
        leaf: impl FnMut(usize, &[u32], f32) -> f32,
    ) -> f32 {
        self.walk::<true>(origin, inv_dir, t_max, leaf)
    }

    /// As `traverse`, walking the farthest hit child first: for any-hit queries (shadow rays).
    /// Such a ray starts on a surface, so the boxes around its origin (entered at distance 0)
    /// are walked last, after the boxes farther along where a blocker would be; the first hit
    /// ends the walk. Measured (1 thread) against children in slot order: shadow rays +4–5% on
    /// the dragon, +20% on the bunny, Cornell box +4% samples/s; nearest first was 2% slower.
    #[inline]
    pub fn traverse_farthest_first(
        &self,
        origin: Vec3,
        inv_dir: Vec3,
        t_max: f32,
        leaf: impl FnMut(usize, &[u32], f32) -> f32,
    ) -> f32 {
        self.walk::<false>(origin, inv_dir, t_max, leaf)
    }

    /// The walk of `traverse` (`NEAREST_FIRST`) and `traverse_farthest_first`.
    #[inline]
    fn walk<const NEAREST_FIRST: bool>(
        &self,
        origin: Vec3,
        inv: Vec3,
        mut t_max: f32,
        mut leaf: impl FnMut(usize, &[u32], f32) -> f32,
    ) -> f32 {
        if self.wide.is_empty() {
            return t_max;
        }
        let (ox, oy, oz) = (f32x8::splat(origin.x), f32x8::splat(origin.y), f32x8::splat(origin.z));
        let (ix, iy, iz) = (f32x8::splat(inv.x), f32x8::splat(inv.y), f32x8::splat(inv.z));
        // Far bound widened by 2γ(3) (pbrt-v4 §6.1.2) so rounding never culls a true hit.
        let widen = f32x8::splat(1.0 + 2.0 * gamma(3));
        // Indices of the entry and exit planes per axis in `WideNode::planes`. `safe_recip` keeps
        // the sign of zero components, so a ray along a slab still picks a side.
        let near_plane = [0, 1, 2].map(|axis| if inv[axis] >= 0.0 { axis } else { axis + 3 });
        let far_plane = near_plane.map(|plane| (plane + 3) % 6);
        let mut stack = NodeStack::new();
        stack.push(0);
        while let Some(index) = stack.pop() {
            let node = &self.wide[index as usize];
            // The near plane per axis is the min plane where the direction is positive, so no
            // min/max of the two slab distances is needed (same bits: (b − o)·inv is monotonic
            // in b). `fast_max`/`fast_min` are the plain SIMD instructions (maxps/minps).
            let planes = &node.planes;
            let tx0 = (planes[near_plane[0]] - ox) * ix;
            let tx1 = (planes[far_plane[0]] - ox) * ix;
            let ty0 = (planes[near_plane[1]] - oy) * iy;
            let ty1 = (planes[far_plane[1]] - oy) * iy;
            let tz0 = (planes[near_plane[2]] - oz) * iz;
            let tz1 = (planes[far_plane[2]] - oz) * iz;
            let enter = tx0.fast_max(ty0).fast_max(tz0).fast_max(f32x8::ZERO);
            let exit = tx1.fast_min(ty1).fast_min(tz1).fast_min(f32x8::splat(t_max)) * widen;
            // Unoccupied slots hold inverted boxes (min +∞, max −∞): the sign-picked planes give
            // them entry +∞ and exit −∞, so the test already rejects them; the mask keeps that
            // from resting on infinity arithmetic alone.
            let hit = enter.simd_le(exit).to_bitmask() & node.occupied as u32;
            if hit == 0 {
                continue;
            }
            let near = enter.to_array();
            // A leaf is tested right away; an interior child is pushed.
            let mut visit = |slot: usize, t_max: f32| {
                let child = node.children[slot];
                if child & LEAF == 0 {
                    stack.push(child);
                    return t_max;
                }
                let first = (child & !LEAF) as usize;
                leaf(first, &self.order[first..first + node.counts[slot] as usize], t_max)
            };
            // Hit children sorted by key, largest first, and visited in that order: interior
            // children are pushed, so the last (the nearest, or with negated keys the farthest)
            // is popped first; leaves are tested as they come.
            let mut order = [(0f32, 0u8); WIDTH];
            let mut n = 0;
            for (slot, &distance) in near.iter().enumerate() {
                if hit & (1 << slot) != 0 {
                    order[n] = (if NEAREST_FIRST { distance } else { -distance }, slot as u8);
                    n += 1;
                }
            }
            // Insertion sort, descending: at most WIDTH entries.
            for a in 1..n {
                let mut b = a;
                while b > 0 && order[b - 1].0 < order[b].0 {
                    order.swap(b - 1, b);
                    b -= 1;
                }
            }
            for &(_, slot) in &order[..n] {
                t_max = visit(slot as usize, t_max);
                if t_max < 0.0 {
                    return t_max;
                }
            }
        }
        t_max
    }
}

/// The traversal stack: a fixed array that covers any reasonable tree (at most WIDTH − 1 waiting
/// siblings per level of the current path), spilling to the heap only for pathologically deep
/// ones (SAH may peel one primitive at a time off a cluster), so no tree overflows it.
struct NodeStack {
    inline: [u32; 64],
    len: usize,
    spill: Vec<u32>,
}

impl NodeStack {
    fn new() -> NodeStack {
        NodeStack { inline: [0; 64], len: 0, spill: Vec::new() }
    }

    #[inline]
    fn push(&mut self, node: u32) {
        if self.len < self.inline.len() {
            self.inline[self.len] = node;
            self.len += 1;
        } else {
            self.spill.push(node);
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<u32> {
        if let Some(node) = self.spill.pop() {
            return Some(node);
        }
        self.len = self.len.checked_sub(1)?;
        Some(self.inline[self.len])
    }
}

impl WideNode {
    const UNOCCUPIED: WideNode = WideNode {
        planes: [
            f32x8::splat(f32::INFINITY),
            f32x8::splat(f32::INFINITY),
            f32x8::splat(f32::INFINITY),
            f32x8::splat(f32::NEG_INFINITY),
            f32x8::splat(f32::NEG_INFINITY),
            f32x8::splat(f32::NEG_INFINITY),
        ],
        children: [0; WIDTH],
        counts: [0; WIDTH],
        occupied: 0,
    };

    fn set(&mut self, slot: usize, child: &Node, index: u32) {
        for axis in 0..3 {
            self.planes[axis].as_mut_array()[slot] = child.min[axis];
            self.planes[axis + 3].as_mut_array()[slot] = child.max[axis];
        }
        self.children[slot] = index;
        self.counts[slot] = child.count as u8;
        self.occupied |= 1 << slot;
    }
}

/// Emits the wide node for binary interior node `index` (and, recursively, its subtree):
/// children are gathered by opening the interior child of largest surface area until WIDTH.
fn collapse(nodes: &[Node], index: usize, wide: &mut Vec<WideNode>) -> u32 {
    let slot = wide.len();
    wide.push(WideNode::UNOCCUPIED);
    let node = &nodes[index];
    let mut kids: Vec<usize> = vec![index + 1, node.offset as usize];
    while kids.len() < WIDTH {
        let open = kids
            .iter()
            .enumerate()
            .filter(|(_, k)| nodes[**k].count == 0)
            .max_by(|a, b| node_area(&nodes[*a.1]).total_cmp(&node_area(&nodes[*b.1])).then(b.0.cmp(&a.0)));
        let Some((at, &k)) = open else { break };
        kids.remove(at);
        kids.insert(at, nodes[k].offset as usize);
        kids.insert(at, k + 1);
    }
    let mut out = wide[slot];
    for (i, &k) in kids.iter().enumerate() {
        let child = &nodes[k];
        let index = if child.count > 0 { LEAF | child.offset } else { collapse(nodes, k, wide) };
        out.set(i, child, index);
    }
    wide[slot] = out;
    slot as u32
}

fn collapse_leaf_root(root: &Node, wide: &mut Vec<WideNode>) {
    let mut n = WideNode::UNOCCUPIED;
    n.set(0, root, LEAF | root.offset);
    wide.push(n);
}

/// Copies each leaf's primitives to the next multiple of LEAF_ALIGN and points the leaf there.
fn align_leaves(nodes: &mut [Node], order: &[u32]) -> Vec<u32> {
    let mut aligned = Vec::with_capacity(order.len() + order.len() / 2);
    for leaf in nodes.iter_mut().filter(|n| n.count > 0) {
        let start = leaf.offset as usize;
        leaf.offset = aligned.len() as u32;
        aligned.extend_from_slice(&order[start..start + leaf.count as usize]);
        aligned.resize(aligned.len().next_multiple_of(LEAF_ALIGN), PADDING);
    }
    aligned
}

fn node_area(n: &Node) -> f32 {
    area(&Aabb { min: n.min, max: n.max })
}

struct Builder<'a> {
    bounds: &'a [Aabb],
    centroids: &'a [Vec3],
    method: BvhBuild,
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

    fn build(&self, prims: &mut [u32], first: usize) -> Vec<Node> {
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
        let (axis, mid) = match self.split(prims, &bounds, &centroid_bounds) {
            Split::At(axis, mid) => (axis, mid),
            Split::Leaf => return vec![leaf(prims)],
            Split::Degenerate => return self.forced_leaves(prims, first, bounds),
        };
        let (left, right) = prims.split_at_mut(mid);
        let (left_nodes, right_nodes) = if left.len() + right.len() > PARALLEL_THRESHOLD {
            rayon::join(|| self.build(left, first), || self.build(right, first + mid))
        } else {
            (self.build(left, first), self.build(right, first + mid))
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
    fn forced_leaves(&self, prims: &mut [u32], first: usize, bounds: Aabb) -> Vec<Node> {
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

#[cfg(test)]
mod tests {
    use glam::Vec3A;

    use super::*;
    use crate::trace::intersect::{intersect_aabb, safe_recip};

    fn boxes(n: usize) -> Vec<Aabb> {
        (0..n)
            .map(|i| {
                let c = Vec3::new((i * 37 % 101) as f32, (i * 59 % 103) as f32, (i * 71 % 107) as f32) * 0.1;
                Aabb { min: c - 0.05, max: c + 0.05 }
            })
            .collect()
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf_inside_its_ancestors_bounds() {
        for method in [BvhBuild::Sah, BvhBuild::Median, BvhBuild::BruteForce] {
            let b = boxes(5000);
            let bvh = Bvh::build(&b, method);
            let mut seen = vec![0; b.len()];
            fn walk(bvh: &Bvh, i: usize, b: &[Aabb], seen: &mut [u32], parent: &Node) {
                let n = &bvh.nodes[i];
                assert!(n.min.cmpge(parent.min).all() && n.max.cmple(parent.max).all());
                if n.count > 0 {
                    for &p in &bvh.order[n.offset as usize..(n.offset + n.count as u32) as usize] {
                        seen[p as usize] += 1;
                        assert!(b[p as usize].min.cmpge(n.min).all() && b[p as usize].max.cmple(n.max).all());
                    }
                } else {
                    walk(bvh, i + 1, b, seen, n);
                    walk(bvh, n.offset as usize, b, seen, n);
                }
            }
            walk(&bvh, 0, &b, &mut seen, &bvh.nodes[0]);
            assert!(seen.iter().all(|&s| s == 1), "{method:?}");
        }
    }

    #[test]
    fn traversal_finds_the_same_closest_box_as_brute_force() {
        for method in [BvhBuild::Sah, BvhBuild::BruteForce] {
            closest_box_matches_brute_force(method);
        }
    }

    fn closest_box_matches_brute_force(method: BvhBuild) {
        let b = boxes(3000);
        let bvh = Bvh::build(&b, method);
        for i in 0..400 {
            let o = Vec3::new(-1.0, (i % 17) as f32 * 0.6, (i % 13) as f32 * 0.8);
            let mut d = Vec3::new(1.0, ((i * 7) % 11) as f32 * 0.01 - 0.05, ((i * 3) % 7) as f32 * 0.01 - 0.03);
            if i % 5 == 0 {
                d.z = -0.0; // A signed zero component picks the far plane as the entry.
            }
            // Every other ray runs the other way from beyond the far side: all eight octants
            // choose their entry and exit planes.
            let (o, d) = if i % 2 == 1 { (Vec3::new(12.0, o.y, o.z), -d) } else { (o, d) };
            let inv = safe_recip(d);
            let test = |p: u32, t: f32| {
                let (lo, hi) = (Vec3A::from(b[p as usize].min), Vec3A::from(b[p as usize].max));
                intersect_aabb(o.into(), inv.into(), lo, hi, t).filter(|&h| h < t)
            };
            let brute = (0..b.len() as u32).filter_map(|p| test(p, f32::INFINITY)).fold(f32::INFINITY, f32::min);
            let found = bvh.traverse(o, inv, f32::INFINITY, |_, prims, t| {
                prims.iter().filter_map(|&p| test(p, t)).fold(t, f32::min)
            });
            assert_eq!(found, brute);
            // Any-hit order finds a hit exactly when there is one.
            let any = bvh.traverse_farthest_first(o, inv, f32::INFINITY, |_, prims, t| {
                if prims.iter().any(|&p| test(p, t).is_some()) { -1.0 } else { t }
            });
            assert_eq!(any < 0.0, brute.is_finite(), "ray {i}");
        }
    }

    #[test]
    fn the_wide_tree_reaches_every_leaf_range_exactly_once() {
        for n in [1, 3, 5, 17, 2000] {
            let bvh = Bvh::build(&boxes(n), BvhBuild::Sah);
            let mut covered = vec![0; n];
            let mut stack = vec![0usize];
            while let Some(i) = stack.pop() {
                let node = &bvh.wide[i];
                for k in 0..WIDTH {
                    let c = node.children[k];
                    if node.occupied & (1 << k) == 0 {
                        continue;
                    }
                    if c & LEAF != 0 {
                        let first = (c & !LEAF) as usize;
                        assert_eq!(first % LEAF_ALIGN, 0);
                        for &p in &bvh.order[first..first + node.counts[k] as usize] {
                            covered[p as usize] += 1;
                        }
                    } else {
                        stack.push(c as usize);
                    }
                }
            }
            assert!(covered.iter().all(|&c| c == 1), "{n} primitives");
        }
    }

    #[test]
    fn the_tree_does_not_depend_on_the_thread_count() {
        // Large enough for the parallel binning and subtree builds to engage.
        let b = boxes(100_000);
        let build = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| Bvh::build(&b, BvhBuild::Sah))
        };
        let (one, two) = (build(1), build(2));
        assert_eq!(one.nodes, two.nodes);
        assert_eq!(one.order, two.order);
        assert_eq!(one.wide, two.wide);
    }

    #[test]
    fn the_traversal_stack_spills_past_its_array_in_order() {
        let mut stack = NodeStack::new();
        for node in 0..300 {
            stack.push(node);
        }
        let popped: Vec<u32> = std::iter::from_fn(|| stack.pop()).collect();
        assert_eq!(popped, (0..300).rev().collect::<Vec<u32>>());
    }

    #[test]
    fn leaves_start_on_packet_boundaries_with_padding_between() {
        let bvh = Bvh::build(&boxes(1000), BvhBuild::Sah);
        let leaves: Vec<&Node> = bvh.nodes.iter().filter(|n| n.count > 0).collect();
        assert!(leaves.iter().all(|n| (n.offset as usize).is_multiple_of(LEAF_ALIGN)));
        let padding = bvh.order.iter().filter(|&&p| p == PADDING).count();
        let slack: usize =
            leaves.iter().map(|n| (n.count as usize).next_multiple_of(LEAF_ALIGN) - n.count as usize).sum();
        assert_eq!(padding, slack);
        assert_eq!(bvh.order.len(), 1000 + padding);
    }

    #[test]
    fn identical_primitives_still_build() {
        let b = vec![Aabb { min: Vec3::ZERO, max: Vec3::ONE }; 100];
        let bvh = Bvh::build(&b, BvhBuild::Sah);
        let total: usize = bvh.nodes.iter().filter(|n| n.count > 0).map(|n| n.count as usize).sum();
        assert_eq!(total, 100);
        // Every copy is found by a ray through them.
        let mut found = 0;
        bvh.traverse(Vec3::new(0.5, 0.5, -1.0), safe_recip(Vec3::Z), f32::INFINITY, |_, prims, t| {
            found += prims.len();
            t
        });
        assert_eq!(found, 100);
    }
}
