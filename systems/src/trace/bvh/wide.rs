//! The binary tree collapsed to `WIDTH`-wide nodes, which traversal walks: each wide node holds
//! its children's boxes in structure-of-arrays form for one SIMD slab test.

use wide::f32x8;

use super::build::node_area;
use super::{LEAF, Node};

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

impl WideNode {
    pub(super) const UNOCCUPIED: WideNode = WideNode {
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

    pub(super) fn set(&mut self, slot: usize, child: &Node, index: u32) {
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
pub(super) fn collapse(nodes: &[Node], index: usize, wide: &mut Vec<WideNode>) -> u32 {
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

pub(super) fn collapse_leaf_root(root: &Node, wide: &mut Vec<WideNode>) {
    let mut n = WideNode::UNOCCUPIED;
    n.set(0, root, LEAF | root.offset);
    wide.push(n);
}
