//! Ray intervals of a sphere of radius `r` centred on the origin (its local frame).
//!
//! The quadratic `|o + t·d|² = r²` is solved as pbrt-v4 does (Pharr, Jakob & Humphreys,
//! *Physically Based Rendering*, 4th ed., §6.8.1 "Sphere" and §6.8.2): the origin is first
//! moved along the ray to `f`, the point of the line closest to the centre, so that the
//! discriminant `a·(r − |f|)(r + |f|)` suffers no cancellation however far the origin is;
//! the roots come from the stable form `q = −(b + sign(b)·√disc)`, `t₀ = q/a`, `t₁ = c/q`.
//! A tangent ray gives nothing (its interval has no length). Knows nothing of trees,
//! files or rendering.

// `!(x > y)` is deliberate throughout: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec3;

use super::boolean::IntervalSink;
use super::interval::{Crossing, Interval, Intervals, Ray};
use crate::csg::lowered::LeafId;

/// A sphere centred on the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub r: f64,
}

impl Sphere {
    pub fn new(r: f64) -> Sphere {
        Sphere { r }
    }

    /// Appends the interval of the whole line `ray.origin + t·ray.dir` inside the sphere
    /// (at most one), with outward normals (`p`, not unit length).
    #[inline]
    pub fn ray_intervals(&self, ray: &Ray, leaf: LeafId, out: &mut Intervals) {
        self.ray_intervals_into(ray, leaf, out);
    }

    /// As [`ray_intervals`](Self::ray_intervals), into any [`IntervalSink`].
    #[inline]
    pub fn ray_intervals_into(&self, ray: &Ray, leaf: LeafId, out: &mut impl IntervalSink) {
        let (o, d, r) = (ray.origin, ray.dir, self.r);
        let a = d.length_squared();
        if !(a > 0.0) || !(r > 0.0) {
            return;
        }
        let tc = -o.dot(d) / a;
        let f = o + d * tc;
        let lf = f.length();
        if !(lf < r) {
            return;
        }
        // c = |f|² − r², computed without cancellation; b = f·d is ~0 after the shift.
        let c = -((r - lf) * (r + lf));
        let b = f.dot(d);
        let disc = b * b - a * c;
        let q = -(b + disc.sqrt().copysign(b));
        if q == 0.0 {
            return;
        }
        let (mut t0, mut t1) = (q / a, c / q);
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        if !(t0 < t1) {
            return;
        }
        out.push_interval(Interval::new(
            Crossing::new(tc + t0, f + d * t0, leaf),
            Crossing::new(tc + t1, f + d * t1, leaf),
        ));
    }

    /// The closed ball: `|p| ≤ r`.
    pub fn contains(&self, p: DVec3) -> bool {
        p.length_squared() <= self.r * self.r
    }
}
