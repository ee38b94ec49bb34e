//! A linear BVH: boxes sorted along a Morton curve by their centres, then split top-down
//! where the highest bit of the Morton code changes (the binary radix tree of Lauterbach et
//! al., "Fast BVH Construction on GPUs", 2009, and Karras, "Maximizing Parallelism in the
//! Construction of BVHs, Octrees, and k-d Trees", 2012), with boxes refitted in `f64` from
//! the callers' boxes.
//!
//! For the self-join of a mesh's triangles this replaces obvhs' PLOC build, at every size
//! several times faster ([`super::Bvh::build_for_overlap`]); at ten million that build
//! needed several gigabytes of scratch (nodes of f32 boxes over its passes), and on the
//! development VM every fresh gigabyte costs about half a second of page zeroing. This one
//! needs a key and an index per box besides the tree, sorts once (in parallel), and
//! gives trees of the same use for overlap queries on surface meshes, whose triangles are
//! small and evenly spread. Ray queries keep obvhs' trees ([`super::Bvh::build`]).
//!
//! Knows nothing of what the boxes hold.

use glam::DVec3;
use rayon::prelude::*;

use super::{Bvh, Node};
use crate::csg::bounds::Aabb3;

/// Bits per axis of the Morton code (63 in all).
const BITS: u32 = 21;

/// Builds a [`Bvh`] over `boxes` (item `i` is `boxes[i]`; empty or non-finite boxes are
/// left out) with at most `max_per_leaf` items per leaf. The tree depends only on the
/// boxes, not on the number of threads.
pub(super) fn build(boxes: Vec<Aabb3>, max_per_leaf: u32) -> Bvh {
    let usable = |b: &Aabb3| !b.is_empty() && b.min.is_finite() && b.max.is_finite();
    let (lo, hi) = boxes
        .par_iter()
        .filter(|b| usable(b))
        .map(|b| {
            let c = centre(b);
            (c, c)
        })
        .reduce(
            || (DVec3::INFINITY, DVec3::NEG_INFINITY),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        );
    if !(lo.cmple(hi).all()) {
        return Bvh::default();
    }
    let extent = hi - lo;
    let scale = DVec3::select(
        extent.cmpgt(DVec3::ZERO),
        DVec3::splat(((1u32 << BITS) - 1) as f64) / extent,
        DVec3::ZERO,
    );
    // Unusable boxes get a key above every Morton code (63 bits), so they sort last and
    // are cut off (an indexed collect: a filtered one was ten times slower).
    let mut keys: Vec<(u64, u32)> = boxes
        .par_iter()
        .enumerate()
        .map(|(i, b)| {
            let key = if usable(b) {
                morton(((centre(b) - lo) * scale).to_array())
            } else {
                u64::MAX
            };
            (key, i as u32)
        })
        .collect();
    // Keys are distinct (the index breaks ties), so the order is fixed.
    keys.par_sort_unstable();
    keys.truncate(keys.partition_point(|k| k.0 != u64::MAX));
    let codes: Vec<u64> = keys.iter().map(|k| k.0).collect();
    let items: Vec<u32> = keys.into_iter().map(|k| k.1).collect();
    let mut nodes = split(&codes, max_per_leaf.max(1));
    drop(codes);
    refit(&mut nodes, &items, &boxes);
    Bvh {
        nodes,
        items,
        boxes,
    }
}

fn centre(b: &Aabb3) -> DVec3 {
    (b.min + b.max) * 0.5
}

/// The Morton code of a point with coordinates in `[0, 2²¹ − 1]`.
fn morton(q: [f64; 3]) -> u64 {
    let spread = |x: f64| {
        let mut v = (x as u64).min((1 << BITS) - 1);
        v = (v | (v << 32)) & 0x001f_0000_0000_ffff;
        v = (v | (v << 16)) & 0x001f_0000_ff00_00ff;
        v = (v | (v << 8)) & 0x100f_00f0_0f00_f00f;
        v = (v | (v << 4)) & 0x10c3_0c30_c30c_30c3;
        (v | (v << 2)) & 0x1249_2492_4924_9249
    };
    spread(q[0]) | (spread(q[1]) << 1) | (spread(q[2]) << 2)
}

/// The tree's nodes over the sorted `codes`, boxes not yet set: each range is split where
/// its highest differing bit changes (in the middle when all its codes are equal or it
/// holds at most two leaves' worth) until it holds at most `max_per_leaf` items. Children follow their parent, in pairs.
fn split(codes: &[u64], max_per_leaf: u32) -> Vec<Node> {
    let node = |first: u32, count: u32| Node {
        min: DVec3::INFINITY,
        max: DVec3::NEG_INFINITY,
        first,
        count,
    };
    // A tree with at least one item per leaf has fewer than 2n nodes; reserving them
    // (address space, not memory) spares the copies of a growing array.
    let mut nodes = Vec::with_capacity(2 * codes.len().max(1));
    nodes.push(node(0, 0));
    let mut stack = vec![(0usize, 0usize, codes.len())];
    while let Some((at, lo, hi)) = stack.pop() {
        if hi - lo <= max_per_leaf as usize {
            nodes[at] = node(lo as u32, (hi - lo) as u32);
            continue;
        }
        let differing = codes[lo] ^ codes[hi - 1];
        // Near the leaves an even split makes fuller leaves (fewer nodes to visit); the
        // items are neighbours on the curve there anyway.
        let mid = if differing == 0 || hi - lo <= 2 * max_per_leaf as usize {
            (lo + hi) / 2
        } else {
            let bit = 63 - differing.leading_zeros();
            // The range shares every bit above `bit`; it is 0 before `mid` and 1 from it.
            lo + codes[lo..hi].partition_point(|c| c & (1 << bit) == 0)
        };
        let first = nodes.len();
        nodes[at] = node(first as u32, 0);
        nodes.push(node(0, 0));
        nodes.push(node(0, 0));
        stack.push((first + 1, mid, hi));
        stack.push((first, lo, mid));
    }
    nodes
}

/// Sets every node's box: leaves from their items' boxes (in parallel), inner nodes from
/// their children, which come after them.
fn refit(nodes: &mut [Node], items: &[u32], boxes: &[Aabb3]) {
    nodes.par_iter_mut().filter(|n| n.count > 0).for_each(|n| {
        for &it in &items[n.first as usize..(n.first + n.count) as usize] {
            let b = &boxes[it as usize];
            n.min = n.min.min(b.min);
            n.max = n.max.max(b.max);
        }
    });
    for i in (0..nodes.len()).rev() {
        let n = nodes[i];
        if n.count == 0 {
            let (l, r) = (nodes[n.first as usize], nodes[n.first as usize + 1]);
            nodes[i].min = l.min.min(r.min);
            nodes[i].max = l.max.max(r.max);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morton_codes_interleave_the_axes() {
        assert_eq!(morton([1.0, 0.0, 0.0]), 0b001);
        assert_eq!(morton([0.0, 1.0, 0.0]), 0b010);
        assert_eq!(morton([0.0, 0.0, 1.0]), 0b100);
        assert_eq!(morton([3.0, 0.0, 0.0]), 0b001_001);
        let top = ((1u32 << BITS) - 1) as f64;
        assert_eq!(morton([top, top, top]), (1u64 << 63) - 1);
    }

    #[test]
    fn every_item_sits_in_one_leaf_inside_every_box_above_it() {
        let boxes: Vec<Aabb3> = (0..1000)
            .map(|i| {
                let f = i as f64;
                let min = DVec3::new((f * 0.37).sin(), (f * 0.11).cos(), (f * 0.05).sin()) * 10.0;
                Aabb3 {
                    min,
                    max: min + DVec3::splat(0.1 + (i % 7) as f64 * 0.2),
                }
            })
            .chain([Aabb3::EMPTY])
            .collect();
        let bvh = build(boxes.clone(), 4);
        assert_eq!(bvh.len(), 1000, "the empty box is left out");
        let mut seen = vec![0u32; boxes.len()];
        let mut stack = vec![(0u32, DVec3::NEG_INFINITY, DVec3::INFINITY)];
        while let Some((i, lo, hi)) = stack.pop() {
            let n = bvh.nodes[i as usize];
            assert!(lo.cmple(n.min).all() && n.max.cmple(hi).all(), "node {i}");
            if n.count > 0 {
                assert!(n.count <= 4);
                for &it in &bvh.items[n.first as usize..(n.first + n.count) as usize] {
                    let b = &boxes[it as usize];
                    assert!(n.min.cmple(b.min).all() && b.max.cmple(n.max).all());
                    seen[it as usize] += 1;
                }
            } else {
                stack.push((n.first, n.min, n.max));
                stack.push((n.first + 1, n.min, n.max));
            }
        }
        assert!(seen[..1000].iter().all(|&s| s == 1));
        assert_eq!(seen[1000], 0);
    }
}
