//! Bounding volume hierarchies over boxes, and the robust ray–box test every culling step
//! uses. The only user of obvhs in the crate.
//!
//! obvhs (PLOC build with SAH reinsertion and leaf collapse; Meister & Bittner, "Parallel
//! Locally-Ordered Clustering for Bounding Volume Hierarchy Construction", 2018) builds the
//! tree's *shape* from `f32` boxes rounded outward. The boxes are then recomputed in `f64`
//! from the caller's own boxes, bottom up, and the traversal here is our own, in `f64`, so
//! the hierarchy culls exactly what the callers' `f64` boxes cull: obvhs' `f32` rays and
//! its "safe inverse" of tiny direction components never decide anything.
//!
//! [`SlabRay::clip`] is the slab test of pbrt-v4 (§6.1.2 "Ray–Bounds Intersections"): per
//! axis `(min − o)·(1/d)` and `(max − o)·(1/d)`, the far value enlarged by `1 + 2γ₃` for the
//! rounding, comparisons written so that a NaN (a ray parallel to a slab, starting exactly
//! in its plane) never rejects. Callers pad their boxes (see `trace::tree`).
//!
//! Knows nothing of solids, files or rendering: items are numbered boxes.

use std::time::Duration;

use glam::{DVec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::aabb::Aabb;
use obvhs::bvh2::builder::build_bvh2;
use smallvec::SmallVec;

use crate::csg::bounds::Aabb3;

mod radix;
pub mod triangles;

/// `1 + 2γ₃` (pbrt's `gamma(3)` with ε = 2⁻⁵³): enlarges the far end of a slab.
pub(crate) const FAR_GROWTH: f64 =
    1.0 + 2.0 * (3.0 * f64::EPSILON * 0.5) / (1.0 - 3.0 * f64::EPSILON * 0.5);

/// A ray prepared for box tests: origin and reciprocal direction (∞ for a zero component).
#[derive(Debug, Clone, Copy)]
pub struct SlabRay {
    pub origin: DVec3,
    pub inv_dir: DVec3,
}

impl SlabRay {
    pub fn new(origin: DVec3, dir: DVec3) -> SlabRay {
        SlabRay {
            origin,
            inv_dir: DVec3::ONE / dir,
        }
    }

    /// The part `[t0', t1']` of `[t0, t1]` where the ray is in the box, if any.
    #[inline]
    pub fn clip(&self, min: DVec3, max: DVec3, t0: f64, t1: f64) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (t0, t1);
        for i in 0..3 {
            let inv = self.inv_dir[i];
            let mut near = (min[i] - self.origin[i]) * inv;
            let mut far = (max[i] - self.origin[i]) * inv;
            if near > far {
                std::mem::swap(&mut near, &mut far);
            }
            far *= FAR_GROWTH;
            // NaN comparisons are false: a NaN bound leaves [t0, t1] alone.
            if near > t0 {
                t0 = near;
            }
            if far < t1 {
                t1 = far;
            }
        }
        // Checked once: t0 only grows and t1 only shrinks, and one test instead of three
        // branches is faster on boxes that are as often missed as met.
        if t0 > t1 {
            return None;
        }
        Some((t0, t1))
    }

    /// As [`clip`](Self::clip) for an [`Aabb3`].
    #[inline]
    pub fn clip_box(&self, b: &Aabb3, t0: f64, t1: f64) -> Option<(f64, f64)> {
        self.clip(b.min, b.max, t0, t1)
    }
}

#[derive(Debug, Clone, Copy)]
struct Node {
    min: DVec3,
    max: DVec3,
    /// Inner node: index of the first child (the second follows). Leaf: first item slot.
    first: u32,
    /// 0 for an inner node, else the number of items.
    count: u32,
}

/// A binary BVH over numbered boxes (items `0..n`).
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    items: Vec<u32>,
    /// The callers' boxes, by item.
    boxes: Vec<Aabb3>,
}

/// Stack of pending nodes with their entry `t`; 64 levels stay on the stack.
type Pending = SmallVec<[(u32, f64); 64]>;

fn to_f32_down(x: f64) -> f32 {
    let y = x as f32;
    if (y as f64) > x { y.next_down() } else { y }
}

fn to_f32_up(x: f64) -> f32 {
    let y = x as f32;
    if (y as f64) < x { y.next_up() } else { y }
}

impl Bvh {
    /// Builds a hierarchy over `boxes` (item `i` is `boxes[i]`), at most `max_per_leaf`
    /// items per leaf (fewer when items are expensive to test). Empty boxes never match.
    pub fn build(boxes: &[Aabb3], max_per_leaf: u32) -> Bvh {
        Bvh::build_with(boxes, max_per_leaf, BvhBuildParams::medium_build())
    }

    /// A hierarchy for overlap queries, built once per query set (a mesh's triangles for
    /// its self-intersection test). Takes the boxes (the tree keeps them). The linear BVH
    /// ([`radix`]): obvhs' PLOC preset built trees of the same use for the validator's
    /// self-join at several times the cost (39 k triangles of a torus: 11-49 ms against
    /// 4-9 ms; 770 k of the Menger sponge: 290-540 ms against 60-80 ms) and with gigabytes
    /// of scratch at ten million boxes.
    pub fn build_for_overlap(boxes: Vec<Aabb3>, max_per_leaf: u32) -> Bvh {
        radix::build(boxes, max_per_leaf)
    }

    fn build_with(boxes: &[Aabb3], max_per_leaf: u32, mut params: BvhBuildParams) -> Bvh {
        // Empty boxes can never be hit: leave them out, so that no node is empty.
        let kept: Vec<u32> = (0..boxes.len() as u32)
            .filter(|&i| !boxes[i as usize].is_empty())
            .collect();
        if kept.is_empty() {
            return Bvh::default();
        }
        let aabbs: Vec<Aabb> = kept
            .iter()
            .map(|&i| {
                let b = &boxes[i as usize];
                let lo = Vec3A::new(
                    to_f32_down(b.min.x),
                    to_f32_down(b.min.y),
                    to_f32_down(b.min.z),
                );
                let hi = Vec3A::new(to_f32_up(b.max.x), to_f32_up(b.max.y), to_f32_up(b.max.z));
                Aabb::new(lo, hi)
            })
            .collect();
        params.max_prims_per_leaf = max_per_leaf.max(1);
        let built = build_bvh2(&aabbs, params, &mut Duration::default());
        let mut nodes: Vec<Node> = built
            .nodes
            .iter()
            .map(|n| Node {
                min: DVec3::INFINITY,
                max: DVec3::NEG_INFINITY,
                first: n.first_index,
                count: n.prim_count,
            })
            .collect();
        let items: Vec<u32> = built
            .primitive_indices
            .iter()
            .map(|&k| kept[k as usize])
            .collect();
        // Refit in f64 from the callers' boxes, children before parents (post-order).
        let mut stack: Vec<(u32, bool)> = vec![(0, false)];
        while let Some((i, done)) = stack.pop() {
            let n = nodes[i as usize];
            if n.count > 0 {
                let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
                for &it in &items[n.first as usize..(n.first + n.count) as usize] {
                    let b = &boxes[it as usize];
                    lo = lo.min(b.min);
                    hi = hi.max(b.max);
                }
                nodes[i as usize].min = lo;
                nodes[i as usize].max = hi;
            } else if !done {
                stack.push((i, true));
                stack.push((n.first, false));
                stack.push((n.first + 1, false));
            } else {
                let (l, r) = (nodes[n.first as usize], nodes[n.first as usize + 1]);
                nodes[i as usize].min = l.min.min(r.min);
                nodes[i as usize].max = l.max.max(r.max);
            }
        }
        Bvh {
            nodes,
            items,
            boxes: boxes.to_vec(),
        }
    }

    /// Number of items (boxes that are not empty).
    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Visits the items whose leaf box the ray meets within `[t0, t1]`, nearer nodes first.
    /// `visit(item, t1)` may shrink `t1` (nodes entered beyond it are skipped) and returns
    /// false to stop. Items of one leaf come in storage order; callers test their own boxes.
    #[inline]
    pub fn traverse(
        &self,
        ray: &SlabRay,
        t0: f64,
        t1: f64,
        mut visit: impl FnMut(u32, &mut f64) -> bool,
    ) {
        let mut t1 = t1;
        let Some(root) = self.nodes.first() else {
            return;
        };
        let Some((e, _)) = ray.clip(root.min, root.max, t0, t1) else {
            return;
        };
        let mut stack: Pending = SmallVec::new();
        stack.push((0, e));
        while let Some((i, entry)) = stack.pop() {
            if entry > t1 {
                continue;
            }
            let n = &self.nodes[i as usize];
            if n.count > 0 {
                for &it in &self.items[n.first as usize..(n.first + n.count) as usize] {
                    if !visit(it, &mut t1) {
                        return;
                    }
                }
                continue;
            }
            let (li, ri) = (n.first, n.first + 1);
            let (l, r) = (&self.nodes[li as usize], &self.nodes[ri as usize]);
            let hl = ray.clip(l.min, l.max, t0, t1).map(|h| h.0);
            let hr = ray.clip(r.min, r.max, t0, t1).map(|h| h.0);
            match (hl, hr) {
                (Some(a), Some(b)) => {
                    if a <= b {
                        stack.push((ri, b));
                        stack.push((li, a));
                    } else {
                        stack.push((li, a));
                        stack.push((ri, b));
                    }
                }
                (Some(a), None) => stack.push((li, a)),
                (None, Some(b)) => stack.push((ri, b)),
                (None, None) => {}
            }
        }
    }

    /// Visits the items whose own box the ray meets within `[t0, t1]` in increasing order
    /// of the `t` at which it enters their box (best-first, with a small heap), so that a
    /// caller can stop as soon as the next entry is beyond what it still needs.
    /// `visit(item, entry)` returns false to stop. `heap` is the caller's scratch (left as
    /// it was found), so that no query allocates once it has grown.
    pub fn traverse_ordered(
        &self,
        ray: &SlabRay,
        t0: f64,
        t1: f64,
        heap: &mut Vec<(f64, u32)>,
        mut visit: impl FnMut(u32, f64) -> bool,
    ) {
        let Some(root) = self.nodes.first() else {
            return;
        };
        let Some((e, _)) = ray.clip(root.min, root.max, t0, t1) else {
            return;
        };
        // Min-heap of (entry, tag) in heap[base..]: tag < ITEM is a node, else ITEM + item.
        const ITEM: u32 = 1 << 31;
        let base = heap.len();
        let push = |heap: &mut Vec<(f64, u32)>, x: (f64, u32)| {
            heap.push(x);
            let mut i = heap.len() - 1 - base;
            while i > 0 {
                let p = (i - 1) / 2;
                if heap[base + p].0 <= heap[base + i].0 {
                    break;
                }
                heap.swap(base + p, base + i);
                i = p;
            }
        };
        let pop = |heap: &mut Vec<(f64, u32)>| -> Option<(f64, u32)> {
            if heap.len() == base {
                return None;
            }
            let last = heap.pop()?;
            let n = heap.len() - base;
            if n == 0 {
                return Some(last);
            }
            let top = std::mem::replace(&mut heap[base], last);
            let mut i = 0;
            loop {
                let (l, r) = (2 * i + 1, 2 * i + 2);
                let mut m = i;
                if l < n && heap[base + l].0 < heap[base + m].0 {
                    m = l;
                }
                if r < n && heap[base + r].0 < heap[base + m].0 {
                    m = r;
                }
                if m == i {
                    break;
                }
                heap.swap(base + i, base + m);
                i = m;
            }
            Some(top)
        };
        push(heap, (e, 0));
        while let Some((entry, tag)) = pop(heap) {
            if tag >= ITEM {
                if !visit(tag - ITEM, entry) {
                    break;
                }
                continue;
            }
            let n = &self.nodes[tag as usize];
            if n.count > 0 {
                for &it in &self.items[n.first as usize..(n.first + n.count) as usize] {
                    if let Some((e, _)) = ray.clip_box(&self.boxes[it as usize], t0, t1) {
                        push(heap, (e, ITEM + it));
                    }
                }
            } else {
                for c in [n.first, n.first + 1] {
                    let k = &self.nodes[c as usize];
                    if let Some((e, _)) = ray.clip(k.min, k.max, t0, t1) {
                        push(heap, (e, c));
                    }
                }
            }
        }
        heap.truncate(base);
    }

    /// Visits the items whose leaf box contains `p`; `visit` returns false to stop.
    pub fn traverse_point(&self, p: DVec3, mut visit: impl FnMut(u32) -> bool) {
        if self.nodes.is_empty() {
            return;
        }
        let inside = |n: &Node| n.min.cmple(p).all() && p.cmple(n.max).all();
        let mut stack: SmallVec<[u32; 64]> = SmallVec::new();
        stack.push(0);
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i as usize];
            if !inside(n) {
                continue;
            }
            if n.count > 0 {
                for &it in &self.items[n.first as usize..(n.first + n.count) as usize] {
                    if !visit(it) {
                        return;
                    }
                }
            } else {
                stack.push(n.first + 1);
                stack.push(n.first);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_parallel_and_inside() {
        let r = SlabRay::new(DVec3::new(0.5, 0.5, -1.0), DVec3::Z);
        let hit = r.clip(DVec3::ZERO, DVec3::ONE, 0.0, 10.0).unwrap();
        assert_eq!(hit.0, 1.0);
        assert!(hit.1 >= 2.0);
        // In the plane of a face: NaN bounds never reject.
        let r = SlabRay::new(DVec3::new(0.0, 0.5, -1.0), DVec3::Z);
        assert!(r.clip(DVec3::ZERO, DVec3::ONE, 0.0, 10.0).is_some());
        let r = SlabRay::new(DVec3::new(-0.1, 0.5, -1.0), DVec3::Z);
        assert!(r.clip(DVec3::ZERO, DVec3::ONE, 0.0, 10.0).is_none());
    }

    #[test]
    fn traversal_finds_what_brute_force_finds() {
        let boxes: Vec<Aabb3> = (0..500)
            .map(|i| {
                let x = (i % 10) as f64;
                let y = ((i / 10) % 10) as f64;
                let z = (i / 100) as f64;
                let c = DVec3::new(x, y, z) * 1.5;
                Aabb3::new(c, c + DVec3::splat(1.0))
            })
            .collect();
        let bvh = Bvh::build(&boxes, 2);
        for k in 0..200 {
            let o = DVec3::new(-3.0, k as f64 * 0.07 - 1.0, (k % 13) as f64 * 0.6);
            let d = DVec3::new(1.0, 0.13 * (k % 7) as f64 - 0.3, 0.05);
            let ray = SlabRay::new(o, d);
            let mut found = Vec::new();
            bvh.traverse(&ray, 0.0, f64::INFINITY, |i, _| {
                if ray
                    .clip_box(&boxes[i as usize], 0.0, f64::INFINITY)
                    .is_some()
                {
                    found.push(i);
                }
                true
            });
            found.sort();
            let mut ordered = Vec::new();
            let mut last = f64::NEG_INFINITY;
            let mut heap = Vec::new();
            bvh.traverse_ordered(&ray, 0.0, f64::INFINITY, &mut heap, |i, e| {
                assert!(e >= last);
                last = e;
                ordered.push(i);
                true
            });
            ordered.sort();
            let brute: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&i| {
                    ray.clip_box(&boxes[i as usize], 0.0, f64::INFINITY)
                        .is_some()
                })
                .collect();
            assert_eq!(found, brute);
            assert_eq!(ordered, brute);
        }
    }
}
