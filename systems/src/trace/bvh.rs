//! A bounding volume hierarchy over any primitives with bounds: binned SAH build (16 bins on
//! centroids; large subtrees built in parallel, deterministically), flattened depth-first
//! nodes, near-child-first traversal with a fixed stack.

use candela_engine::math::Aabb;
use glam::{Vec3, Vec3A};

use super::intersect::{intersect_aabb, safe_recip};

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
    pub nodes: Vec<Node>,
    /// Primitive indices in leaf order.
    pub order: Vec<u32>,
}

/// How a BVH is built (the `bvh` quality knob).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BvhBuild {
    /// Binned surface-area heuristic.
    #[default]
    Sah,
    /// Split at the centroid median of the longest axis.
    Median,
}

const BINS: usize = 16;
/// Leaves always made below this size; SAH may keep up to `MAX_SAH_LEAF` in one leaf.
const MAX_LEAF: usize = 4;
const MAX_SAH_LEAF: usize = 16;
/// Subtrees larger than this are built with rayon::join; results do not depend on threads.
const PARALLEL_THRESHOLD: usize = 32 * 1024;
/// SAH costs relative to one primitive test.
const TRAVERSAL_COST: f32 = 1.0;

impl Bvh {
    pub fn build(bounds: &[Aabb], method: BvhBuild) -> Bvh {
        if bounds.is_empty() {
            return Bvh::default();
        }
        let centroids: Vec<Vec3> = bounds.iter().map(|b| b.center()).collect();
        let mut order: Vec<u32> = (0..bounds.len() as u32).collect();
        let ctx = Builder { bounds, centroids: &centroids, method };
        let nodes = ctx.build(&mut order, 0);
        Bvh { nodes, order }
    }

    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map(|n| Aabb { min: n.min, max: n.max }).unwrap_or(Aabb::EMPTY)
    }

    /// Visits leaves front to back (roughly), shrinking `t_max` as `leaf` finds hits.
    /// `leaf(first, prims, t_max)` tests `prims = order[first..first + count]` and returns the new
    /// t_max (a negative value ends the traversal).
    #[inline]
    pub fn traverse(
        &self,
        origin: Vec3,
        dir: Vec3,
        mut t_max: f32,
        mut leaf: impl FnMut(usize, &[u32], f32) -> f32,
    ) -> f32 {
        if self.nodes.is_empty() {
            return t_max;
        }
        let inv = Vec3A::from(safe_recip(dir));
        let origin = Vec3A::from(origin);
        let negative = [dir.x < 0.0, dir.y < 0.0, dir.z < 0.0];
        let mut stack = [0u32; 64];
        let mut top = 0;
        let mut index = 0usize;
        loop {
            let node = &self.nodes[index];
            if intersect_aabb(origin, inv, node.min.into(), node.max.into(), t_max).is_some() {
                if node.count > 0 {
                    let first = node.offset as usize;
                    t_max = leaf(first, &self.order[first..first + node.count as usize], t_max);
                } else {
                    // Near child first: on a negative direction, the right (upper) child.
                    let (near, far) = if negative[node.axis as usize] {
                        (node.offset as usize, index + 1)
                    } else {
                        (index + 1, node.offset as usize)
                    };
                    stack[top] = far as u32;
                    top += 1;
                    index = near;
                    continue;
                }
            }
            if top == 0 {
                return t_max;
            }
            top -= 1;
            index = stack[top] as usize;
        }
    }
}

struct Builder<'a> {
    bounds: &'a [Aabb],
    centroids: &'a [Vec3],
    method: BvhBuild,
}

impl Builder<'_> {
    /// Builds the subtree over `prims` (a window of the order array starting at `first`) and
    /// returns its nodes with child offsets relative to the whole array.
    fn build(&self, prims: &mut [u32], first: usize) -> Vec<Node> {
        let bounds = prims.iter().fold(Aabb::EMPTY, |b, &p| b.union(self.bounds[p as usize]));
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
        let (axis, mid) = match self.split(prims, &bounds) {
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
    fn split(&self, prims: &mut [u32], bounds: &Aabb) -> Split {
        let cb = prims.iter().fold(Aabb::EMPTY, |b, &p| b.including(self.centroids[p as usize]));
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
        for axis in 0..3 {
            if extent[axis] <= 0.0 {
                continue;
            }
            let scale = BINS as f32 / extent[axis];
            let bin_of = |p: u32| (((self.centroids[p as usize][axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
            let mut counts = [0usize; BINS];
            let mut boxes = [Aabb::EMPTY; BINS];
            for &p in prims.iter() {
                let b = bin_of(p);
                counts[b] += 1;
                boxes[b] = boxes[b].union(self.bounds[p as usize]);
            }
            // Sweep: areas and counts left of each of the BINS−1 planes, then right of them.
            let mut left_area = [0f32; BINS];
            let mut left_count = [0usize; BINS];
            let (mut acc, mut n) = (Aabb::EMPTY, 0);
            for i in 0..BINS - 1 {
                acc = acc.union(boxes[i]);
                n += counts[i];
                left_area[i] = area(&acc);
                left_count[i] = n;
            }
            let (mut acc, mut n) = (Aabb::EMPTY, 0);
            for i in (1..BINS).rev() {
                acc = acc.union(boxes[i]);
                n += counts[i];
                let plane = i - 1;
                let cost = left_area[plane] * left_count[plane] as f32 + area(&acc) * n as f32;
                if left_count[plane] > 0 && n > 0 && best.is_none_or(|(c, _, _)| cost < c) {
                    best = Some((cost, axis, plane));
                }
            }
        }
        let Some((cost, axis, plane)) = best else { return Split::Degenerate };
        let leaf_cost = prims.len() as f32;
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
    use super::*;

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
        for method in [BvhBuild::Sah, BvhBuild::Median] {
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
        let b = boxes(3000);
        let bvh = Bvh::build(&b, BvhBuild::Sah);
        for i in 0..200 {
            let o = Vec3::new(-1.0, (i % 17) as f32 * 0.6, (i % 13) as f32 * 0.8);
            let d = Vec3::new(1.0, ((i * 7) % 11) as f32 * 0.01 - 0.05, ((i * 3) % 7) as f32 * 0.01 - 0.03);
            let test = |p: u32, t: f32| {
                let (lo, hi) = (Vec3A::from(b[p as usize].min), Vec3A::from(b[p as usize].max));
                intersect_aabb(o.into(), safe_recip(d).into(), lo, hi, t).filter(|&h| h < t)
            };
            let brute = (0..b.len() as u32).filter_map(|p| test(p, f32::INFINITY)).fold(f32::INFINITY, f32::min);
            let found =
                bvh.traverse(o, d, f32::INFINITY, |_, prims, t| prims.iter().filter_map(|&p| test(p, t)).fold(t, f32::min));
            assert_eq!(found, brute);
        }
    }

    #[test]
    fn identical_primitives_still_build() {
        let b = vec![Aabb { min: Vec3::ZERO, max: Vec3::ONE }; 100];
        let bvh = Bvh::build(&b, BvhBuild::Sah);
        let total: usize = bvh.nodes.iter().filter(|n| n.count > 0).map(|n| n.count as usize).sum();
        assert_eq!(total, 100);
    }
}
