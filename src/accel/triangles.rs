//! A bounding volume hierarchy over triangles, for pair queries: which triangles' boxes
//! meet a given box. The mesh validator uses it to find the candidate pairs of its exact
//! triangle–triangle tests, so that a self-intersection check costs about `n log n` box
//! tests instead of `n²`.
//!
//! The tree is [`super::Bvh`] (obvhs' PLOC shape, boxes refitted in `f64` from the exact
//! triangle boxes), traversed here with *closed* box overlap: boxes that only touch, and
//! the flat boxes of axis-aligned triangles, still count, because touching triangles are
//! exactly the cases a validator must look at. No box is padded and nothing is rounded,
//! so a pair whose `f64` boxes meet is never missed.
//!
//! Knows nothing of meshes beyond three corners per triangle.

use glam::DVec3;
use smallvec::SmallVec;

use super::Bvh;
use crate::csg::bounds::Aabb3;

/// Leaf size: triangle box tests are cheap, so leaves stay small.
const TRIANGLES_PER_LEAF: u32 = 4;

/// A hierarchy over the boxes of triangles `0..n`.
#[derive(Debug, Clone, Default)]
pub struct TriangleBvh {
    bvh: Bvh,
}

/// True if the closed boxes share a point (touching counts).
#[inline]
pub fn boxes_meet(a_min: DVec3, a_max: DVec3, b_min: DVec3, b_max: DVec3) -> bool {
    a_min.cmple(b_max).all() && b_min.cmple(a_max).all()
}

/// The exact box of a triangle's three corners.
pub fn triangle_box(corners: &[[f64; 3]; 3]) -> Aabb3 {
    Aabb3::from_points(corners.iter().map(|&c| DVec3::from_array(c)))
}

impl TriangleBvh {
    /// Builds the hierarchy over triangles given by their corners (triangle `i` is
    /// `corners[i]`). Triangles with a non-finite corner are left out.
    pub fn build(corners: &[[[f64; 3]; 3]]) -> TriangleBvh {
        let boxes: Vec<Aabb3> = corners
            .iter()
            .map(|c| {
                let b = triangle_box(c);
                if b.min.is_finite() && b.max.is_finite() {
                    b
                } else {
                    Aabb3::EMPTY
                }
            })
            .collect();
        TriangleBvh {
            bvh: Bvh::build(&boxes, TRIANGLES_PER_LEAF),
        }
    }

    /// Number of triangles in the hierarchy.
    pub fn len(&self) -> usize {
        self.bvh.len()
    }

    pub fn is_empty(&self) -> bool {
        self.bvh.is_empty()
    }

    /// Calls `visit(j)` for every triangle `j` whose box meets the closed box `query`
    /// (in an order fixed by the tree, so results are reproducible).
    pub fn for_each_meeting(&self, query: &Aabb3, mut visit: impl FnMut(u32)) {
        let nodes = &self.bvh.nodes;
        if nodes.is_empty() {
            return;
        }
        let mut stack: SmallVec<[u32; 64]> = SmallVec::new();
        stack.push(0);
        while let Some(i) = stack.pop() {
            let n = &nodes[i as usize];
            if !boxes_meet(n.min, n.max, query.min, query.max) {
                continue;
            }
            if n.count == 0 {
                stack.push(n.first + 1);
                stack.push(n.first);
                continue;
            }
            for &item in &self.bvh.items[n.first as usize..(n.first + n.count) as usize] {
                let b = &self.bvh.boxes[item as usize];
                if boxes_meet(b.min, b.max, query.min, query.max) {
                    visit(item);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic scatter of small triangles, some axis-aligned (flat boxes).
    fn scatter(n: usize) -> Vec<[[f64; 3]; 3]> {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|k| {
                let o = [next() * 10.0, next() * 10.0, next() * 10.0];
                let s = 0.3 + next();
                if k % 3 == 0 {
                    // In the plane z = o.z: a box of zero height.
                    [o, [o[0] + s, o[1], o[2]], [o[0], o[1] + s, o[2]]]
                } else {
                    [
                        o,
                        [o[0] + s, o[1] + next(), o[2]],
                        [o[0], o[1] + s, o[2] + next()],
                    ]
                }
            })
            .collect()
    }

    #[test]
    fn finds_exactly_the_boxes_brute_force_finds() {
        let tris = scatter(700);
        let bvh = TriangleBvh::build(&tris);
        assert_eq!(bvh.len(), 700);
        let boxes: Vec<Aabb3> = tris.iter().map(triangle_box).collect();
        for (i, q) in boxes.iter().enumerate().step_by(7) {
            let mut found = Vec::new();
            bvh.for_each_meeting(q, |j| found.push(j));
            found.sort();
            let brute: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&j| {
                    let b = &boxes[j as usize];
                    boxes_meet(b.min, b.max, q.min, q.max)
                })
                .collect();
            assert_eq!(found, brute, "query {i}");
            assert!(found.contains(&(i as u32)));
        }
    }

    #[test]
    fn touching_boxes_meet() {
        let a = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let b = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
        let far = [[5.0, 5.0, 5.0], [6.0, 5.0, 5.0], [5.0, 6.0, 5.0]];
        let bvh = TriangleBvh::build(&[a, b, far]);
        let mut found = Vec::new();
        bvh.for_each_meeting(&triangle_box(&a), |j| found.push(j));
        found.sort();
        assert_eq!(found, vec![0, 1]);
    }
}
