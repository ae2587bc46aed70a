//! A bounding volume hierarchy over any primitives with bounds: binned SAH build (32 bins on
//! centroids, costs in packets of four; large subtrees built in parallel, deterministically;
//! `build`), collapsed to flattened `WIDTH`-wide nodes (`wide`); nearest-child-first traversal
//! for closest hits, farthest-child-first for any hit (`traverse`).

mod build;
mod traverse;
mod wide;

use candela_engine::frame::BvhBuild;
use candela_engine::math::Aabb;
use glam::Vec3;

pub use self::build::MAX_DEPTH;
use self::build::{Builder, align_leaves};
pub use self::wide::{WIDTH, WideNode};
use self::wide::{collapse, collapse_leaf_root};
use super::intersect::PACKET_LANES;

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

/// Marks a wide node's child slot as a leaf (the rest of the word is its first `order` entry).
const LEAF: u32 = 1 << 31;
/// Leaves start on a boundary of this many `order` entries: the triangle packets' width.
pub const LEAF_ALIGN: usize = PACKET_LANES;
/// The `order` entries between leaves.
pub const PADDING: u32 = u32::MAX;
/// The most primitives a leaf holds.
pub const MAX_LEAF_PRIMITIVES: usize = build::MAX_SAH_LEAF;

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
            ctx.build(&mut order, 0, 0)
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

    /// The depth of the deepest leaf (the root at 0).
    pub fn depth(&self) -> usize {
        fn below(nodes: &[Node], i: usize) -> usize {
            let n = &nodes[i];
            if n.count > 0 { 0 } else { 1 + below(nodes, i + 1).max(below(nodes, n.offset as usize)) }
        }
        if self.nodes.is_empty() { 0 } else { below(&self.nodes, 0) }
    }

    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map(|n| Aabb { min: n.min, max: n.max }).unwrap_or(Aabb::EMPTY)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3A;

    use super::traverse::NodeStack;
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

    /// Nested boxes shrinking by 5% each: SAH peels one or two off per split, a chain as deep
    /// as the list is long without the cap.
    #[test]
    fn a_degenerate_list_builds_no_deeper_than_the_gpu_stack() {
        let b: Vec<Aabb> = (0..3000)
            .map(|i| {
                let s = 0.95f32.powi(i);
                Aabb { min: Vec3::splat(s * 0.5), max: Vec3::splat(s) }
            })
            .collect();
        let bvh = Bvh::build(&b, BvhBuild::Sah);
        let depth = bvh.depth();
        // Near the cap: the list is a hard case, not one SAH balances anyway.
        assert!((MAX_DEPTH - 8..=MAX_DEPTH).contains(&depth), "depth {depth}");
        let total: usize = bvh.nodes.iter().filter(|n| n.count > 0).map(|n| n.count as usize).sum();
        assert_eq!(total, b.len());
        assert!(Bvh::build(&boxes(100_000), BvhBuild::Sah).depth() < 40, "ordinary trees are far from the cap");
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
