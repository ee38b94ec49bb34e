//! A bounding volume hierarchy over triangles, for pair queries: which pairs of triangles'
//! boxes meet. The mesh validator uses it to find the candidate pairs of its exact
//! triangle–triangle tests, so that a self-intersection check costs about `n log n` box
//! tests instead of `n²`.
//!
//! The tree is [`super::Bvh`] built as a linear BVH over the triangles' Morton order
//! ([`super::radix`]; boxes refitted in `f64` from the exact triangle boxes), traversed here with *closed* box overlap: boxes that only touch, and
//! the flat boxes of axis-aligned triangles, still count, because touching triangles are
//! exactly the cases a validator must look at. No box is padded and nothing is rounded,
//! so a pair whose `f64` boxes meet is never missed.
//!
//! All pairs are found at once ([`TriangleBvh::pair_tasks`], [`TriangleBvh::for_each_pair`]):
//! the tree is joined with itself (a simultaneous descent of two subtrees, splitting the larger,
//! as in collision detection's BVH-vs-BVH tests; Ericson, "Real-Time Collision Detection",
//! §6.3.3): each unordered pair of meeting boxes is visited once, and subtrees whose boxes
//! are apart are never opened, where one query per triangle from the root paid the tree's
//! depth for every triangle and found every pair twice.
//!
//! Knows nothing of meshes beyond three corners per triangle.

use glam::DVec3;
use rayon::prelude::*;
use smallvec::SmallVec;

use super::Bvh;
use crate::csg::bounds::Aabb3;

/// Leaf size: box tests are cheap next to a node visit (8 rather than 4: 5 % faster on ten
/// million triangles, the same on the Menger sponge's mesh).
const TRIANGLES_PER_LEAF: u32 = 8;

/// A part of the self-join of the tree (see [`TriangleBvh::pair_tasks`]): the pairs within
/// one subtree, or the pairs between two subtrees (one triangle in each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairTask {
    Within(u32),
    Between(u32, u32),
}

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
        TriangleBvh::build_by(corners.len(), |i| corners[i])
    }

    /// [`TriangleBvh::build`] over triangles `0..n` whose corners `corners_of(i)` gives, for
    /// callers that hold a shared vertex list rather than a copy of every triangle's corners.
    pub fn build_by(n: usize, corners_of: impl Fn(usize) -> [[f64; 3]; 3] + Sync) -> TriangleBvh {
        let boxes: Vec<Aabb3> = (0..n)
            .into_par_iter()
            .map(|i| {
                let b = triangle_box(&corners_of(i));
                if b.min.is_finite() && b.max.is_finite() {
                    b
                } else {
                    Aabb3::EMPTY
                }
            })
            .collect();
        TriangleBvh {
            bvh: Bvh::build_for_overlap(boxes, TRIANGLES_PER_LEAF),
        }
    }

    /// Number of triangles in the hierarchy.
    pub fn len(&self) -> usize {
        self.bvh.len()
    }

    pub fn is_empty(&self) -> bool {
        self.bvh.is_empty()
    }
}

impl TriangleBvh {
    /// Splits the self-join (all pairs of triangles whose boxes meet) into tasks of at most
    /// about `items` triangles each, in an order fixed by the tree. Together the tasks visit
    /// every such pair exactly once; they are independent, so they can run in parallel.
    pub fn pair_tasks(&self, items: u32) -> Vec<PairTask> {
        let nodes = &self.bvh.nodes;
        if nodes.is_empty() {
            return Vec::new();
        }
        let sizes = self.subtree_sizes();
        let mut tasks = Vec::new();
        let mut stack = vec![PairTask::Within(0)];
        while let Some(task) = stack.pop() {
            let small = match task {
                PairTask::Within(a) => sizes[a as usize] <= items,
                PairTask::Between(a, b) => sizes[a as usize] + sizes[b as usize] <= items,
            };
            if small || !self.expand(task, &sizes, &mut |t| stack.push(t)) {
                tasks.push(task);
            }
        }
        tasks
    }

    /// Calls `visit(i, j)` for every pair of distinct triangles of `task` whose closed
    /// boxes meet (`i` and `j` in no particular order; each unordered pair once over the
    /// tasks of [`Self::pair_tasks`]).
    pub fn for_each_pair(&self, task: PairTask, mut visit: impl FnMut(u32, u32)) {
        let nodes = &self.bvh.nodes;
        let (items, boxes) = (&self.bvh.items, &self.bvh.boxes);
        let leaf_items = |n: u32| {
            let n = &nodes[n as usize];
            &items[n.first as usize..(n.first + n.count) as usize]
        };
        let meet = |i: u32, j: u32| {
            let (a, b) = (&boxes[i as usize], &boxes[j as usize]);
            boxes_meet(a.min, a.max, b.min, b.max)
        };
        let mut stack: SmallVec<[PairTask; 64]> = SmallVec::new();
        stack.push(task);
        while let Some(task) = stack.pop() {
            if self.expand(task, &[], &mut |t| stack.push(t)) {
                continue;
            }
            match task {
                PairTask::Within(a) => {
                    let all = leaf_items(a);
                    for (k, &i) in all.iter().enumerate() {
                        for &j in &all[k + 1..] {
                            if meet(i, j) {
                                visit(i, j);
                            }
                        }
                    }
                }
                PairTask::Between(a, b) => {
                    for &i in leaf_items(a) {
                        for &j in leaf_items(b) {
                            if meet(i, j) {
                                visit(i, j);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Pushes the sub-tasks of `task` and returns true, or returns false when `task` is
    /// between or within leaves (nothing to split). A `Between` of subtrees whose boxes are
    /// apart is done: it pushes nothing and returns true. The larger subtree is split
    /// (by `sizes` when given, else by the box's extent).
    fn expand(&self, task: PairTask, sizes: &[u32], push: &mut impl FnMut(PairTask)) -> bool {
        let nodes = &self.bvh.nodes;
        match task {
            PairTask::Within(a) => {
                let n = &nodes[a as usize];
                if n.count > 0 {
                    return false;
                }
                push(PairTask::Between(n.first, n.first + 1));
                push(PairTask::Within(n.first + 1));
                push(PairTask::Within(n.first));
                true
            }
            PairTask::Between(a, b) => {
                let (na, nb) = (&nodes[a as usize], &nodes[b as usize]);
                if !boxes_meet(na.min, na.max, nb.min, nb.max) {
                    return true;
                }
                if na.count > 0 && nb.count > 0 {
                    return false;
                }
                let larger_a = if sizes.is_empty() {
                    (na.max - na.min).max_element() >= (nb.max - nb.min).max_element()
                } else {
                    sizes[a as usize] >= sizes[b as usize]
                };
                let (split, other) = if nb.count > 0 || (na.count == 0 && larger_a) {
                    (na, b)
                } else {
                    (nb, a)
                };
                push(PairTask::Between(split.first + 1, other));
                push(PairTask::Between(split.first, other));
                true
            }
        }
    }

    /// Items under each node.
    fn subtree_sizes(&self) -> Vec<u32> {
        let nodes = &self.bvh.nodes;
        let mut sizes = vec![0u32; nodes.len()];
        // Post-order by an explicit stack: obvhs does not promise children after parents.
        let mut stack: Vec<(u32, bool)> = vec![(0, false)];
        while let Some((i, done)) = stack.pop() {
            let n = &nodes[i as usize];
            if n.count > 0 {
                sizes[i as usize] = n.count;
            } else if !done {
                stack.push((i, true));
                stack.push((n.first, false));
                stack.push((n.first + 1, false));
            } else {
                sizes[i as usize] = sizes[n.first as usize] + sizes[n.first as usize + 1];
            }
        }
        sizes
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
    fn touching_boxes_meet() {
        let a = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let b = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
        let far = [[5.0, 5.0, 5.0], [6.0, 5.0, 5.0], [5.0, 6.0, 5.0]];
        let bvh = TriangleBvh::build(&[a, b, far]);
        assert_eq!(bvh.len(), 3);
        let mut found = Vec::new();
        for task in bvh.pair_tasks(1) {
            bvh.for_each_pair(task, |i, j| found.push((i.min(j), i.max(j))));
        }
        assert_eq!(
            found,
            vec![(0, 1)],
            "touching boxes meet; the far one meets none"
        );
    }

    #[test]
    fn the_self_join_visits_each_meeting_pair_once() {
        let tris = scatter(900);
        let bvh = TriangleBvh::build(&tris);
        let boxes: Vec<Aabb3> = tris.iter().map(triangle_box).collect();
        let brute: Vec<(u32, u32)> = (0..boxes.len() as u32)
            .flat_map(|i| ((i + 1)..boxes.len() as u32).map(move |j| (i, j)))
            .filter(|&(i, j)| {
                let (a, b) = (&boxes[i as usize], &boxes[j as usize]);
                boxes_meet(a.min, a.max, b.min, b.max)
            })
            .collect();
        assert!(
            brute.len() > 500,
            "the scatter should overlap: {}",
            brute.len()
        );
        for items in [1, 16, 100, 10_000] {
            let mut found = Vec::new();
            for task in bvh.pair_tasks(items) {
                bvh.for_each_pair(task, |i, j| found.push((i.min(j), i.max(j))));
            }
            let all = found.len();
            found.sort_unstable();
            found.dedup();
            assert_eq!(
                all,
                found.len(),
                "a pair was visited twice (tasks of {items})"
            );
            assert_eq!(found, brute, "tasks of {items}");
        }
    }
}
