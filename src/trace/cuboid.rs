//! Ray intervals of a box `[-half, half]` (its local frame): the slab test (Kay & Kajiya,
//! "Ray tracing complex scenes", 1986), exact in f64 for rays parallel to faces and rays
//! through edges.
//!
//! Each axis gives the slab `[(−h − o)·(1/d), (h − o)·(1/d)]`; the interval is the overlap
//! of the three. A ray through an edge or a corner gets an interval of no length, which the
//! booleans drop. A ray *parallel* to an axis (`d = 0` exactly) is inside that slab when
//! `−h < o < h`; when it lies exactly in a face's plane it is inside only if that face is
//! *closed*: of each pair of opposite faces exactly one is, the one whose outward world
//! normal is lexicographically negative (its first non-zero component). Two solids sharing a face
//! have opposite normals there, so a ray running along the shared face belongs to exactly
//! one of them: the union is solid there, the intersection has no sheet left over. This is
//! pbrt's and the rasterizers' half-open ("top-left") rule, moved to 3D.
//!
//! Knows nothing of trees, files or rendering.

use glam::{DMat3, DVec3};

use super::boolean::IntervalSink;
use super::interval::{Crossing, Interval, Intervals, Ray};
use crate::csg::lowered::LeafId;

/// An axis-aligned box centred on the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    pub half: DVec3,
    /// Per axis: the face at `−half` (rather than `+half`) is closed (module docs).
    pub closed_neg: [bool; 3],
}

impl Cuboid {
    /// A box of this size whose face rule follows the world normals given by `normal_matrix`
    /// (a leaf's [`normal_matrix`](crate::csg::lowered::Leaf::normal_matrix)).
    pub fn new(size: DVec3, normal_matrix: &DMat3) -> Cuboid {
        let closed_neg = std::array::from_fn(|i| {
            let mut e = DVec3::ZERO;
            e[i] = -1.0;
            super::closed_side(*normal_matrix * e)
        });
        Cuboid {
            half: size * 0.5,
            closed_neg,
        }
    }

    /// Appends the interval of the whole line inside the box (at most one), with outward
    /// unit normals of the faces entered and left.
    #[inline]
    pub fn ray_intervals(&self, ray: &Ray, leaf: LeafId, out: &mut Intervals) {
        self.ray_intervals_into(ray, leaf, out);
    }

    /// As [`ray_intervals`](Self::ray_intervals), into any [`IntervalSink`].
    #[inline]
    pub fn ray_intervals_into(&self, ray: &Ray, leaf: LeafId, out: &mut impl IntervalSink) {
        let (o, d, h) = (ray.origin, ray.dir, self.half);
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        let (mut n0, mut n1) = (DVec3::ZERO, DVec3::ZERO);
        for i in 0..3 {
            let (oi, di, hi) = (o[i], d[i], h[i]);
            if di == 0.0 {
                let inside = (-hi < oi && oi < hi)
                    || (oi == -hi && self.closed_neg[i])
                    || (oi == hi && !self.closed_neg[i]);
                if !inside {
                    return;
                }
                continue;
            }
            let inv = 1.0 / di;
            let a = (-hi - oi) * inv;
            let b = (hi - oi) * inv;
            let (near, far, s) = if a < b { (a, b, -1.0) } else { (b, a, 1.0) };
            // s: sign of the normal of the face entered, for the `−h` face first.
            if near > t0 {
                t0 = near;
                n0 = DVec3::ZERO;
                n0[i] = s;
            }
            if far < t1 {
                t1 = far;
                n1 = DVec3::ZERO;
                n1[i] = -s;
            }
        }
        if t0 < t1 {
            out.push_interval(Interval::new(
                Crossing::new(t0, n0, leaf),
                Crossing::new(t1, n1, leaf),
            ));
        }
    }

    /// The closed box: `|pᵢ| ≤ halfᵢ`.
    pub fn contains(&self, p: DVec3) -> bool {
        p.abs().cmple(self.half).all()
    }
}
