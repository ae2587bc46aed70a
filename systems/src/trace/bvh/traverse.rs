//! Walking the wide tree: nearest child first for closest hits, farthest first for any hit.

use glam::Vec3;
use wide::f32x8;

use super::{Bvh, LEAF, WIDTH};
use crate::trace::intersect::gamma;

impl Bvh {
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
pub(super) struct NodeStack {
    inline: [u32; 64],
    len: usize,
    spill: Vec<u32>,
}

impl NodeStack {
    pub(super) fn new() -> NodeStack {
        NodeStack { inline: [0; 64], len: 0, spill: Vec::new() }
    }

    #[inline]
    pub(super) fn push(&mut self, node: u32) {
        if self.len < self.inline.len() {
            self.inline[self.len] = node;
            self.len += 1;
        } else {
            self.spill.push(node);
        }
    }

    #[inline]
    pub(super) fn pop(&mut self) -> Option<u32> {
        if let Some(node) = self.spill.pop() {
            return Some(node);
        }
        self.len = self.len.checked_sub(1)?;
        Some(self.inline[self.len])
    }
}
