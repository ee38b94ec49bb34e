//! Ray intervals of a cone frustum along +z (its local frame): radius `r1` at z = 0,
//! `r2` at z = `h`, either radius possibly 0 (a cone, apex included), with both caps.
//!
//! The solid is the slab `0 ≤ z ≤ h` intersected with the quadric `x² + y² ≤ R(z)²`,
//! `R(z) = r1 + k·z`, `k = (r2 − r1)/h`: inside the slab `R ≥ 0`, so the other nappe of the
//! double cone lies outside it and the intersection is exact. Along a ray the quadric gives
//! a quadratic `A t² + 2B t + C ≤ 0` whose solution set is one interval (`A > 0`), the
//! complement of one (`A < 0`: the ray crosses both nappes), a half-line (`A = 0`: the ray is
//! parallel to a generator) or everything/nothing; that is clipped to the slab, computed
//! as for a box (with the same half-open rule for rays lying in a cap's plane, see
//! [`super::cuboid`]).
//!
//! Numerics: for a cone the origin is first moved along the ray to its point closest to
//! the frustum's centre; for a cylinder (`k = 0`) the lateral quadratic is re-centred in the
//! xy plane as pbrt-v4 does for spheres, so `C = (|f| − r)(|f| + r)` and the discriminant has no
//! cancellation; for a cone the discriminant is a difference of products computed with a
//! fused multiply-add (Kahan's algorithm). Roots always come from the stable form
//! `q = −(B + sign(B)·√disc)`. Knows nothing of trees, files or rendering.

// `!(x > y)` is deliberate throughout: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::{DMat3, DVec3};

use super::boolean::IntervalSink;
use super::interval::{Crossing, Interval, Intervals, Ray};
use crate::csg::lowered::LeafId;

/// A cone frustum along +z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    pub h: f64,
    pub r1: f64,
    pub r2: f64,
    /// The bottom cap (rather than the top) is closed for rays lying in its plane.
    pub closed_bottom: bool,
}

/// One end of a stretch along the line, with its normal (zero at ±∞).
#[derive(Clone, Copy)]
struct End {
    t: f64,
    n: DVec3,
}

impl End {
    const NEG_INF: End = End {
        t: f64::NEG_INFINITY,
        n: DVec3::ZERO,
    };
    const INF: End = End {
        t: f64::INFINITY,
        n: DVec3::ZERO,
    };
}

impl Cylinder {
    /// A frustum whose cap rule follows the world normals given by `normal_matrix`.
    pub fn new(h: f64, r1: f64, r2: f64, normal_matrix: &DMat3) -> Cylinder {
        Cylinder {
            h,
            r1,
            r2,
            closed_bottom: super::closed_side(*normal_matrix * DVec3::NEG_Z),
        }
    }

    fn k(&self) -> f64 {
        (self.r2 - self.r1) / self.h
    }

    /// Appends the intervals of the whole line inside the frustum (at most two), with
    /// outward normals (lateral ones not unit length).
    pub fn ray_intervals(&self, ray: &Ray, leaf: LeafId, out: &mut Intervals) {
        self.ray_intervals_into(ray, leaf, out);
    }

    /// As [`ray_intervals`](Self::ray_intervals), into any [`IntervalSink`].
    #[inline]
    pub fn ray_intervals_into(&self, ray: &Ray, leaf: LeafId, out: &mut impl IntervalSink) {
        let (h, r1, r2) = (self.h, self.r1, self.r2);
        if !(h > 0.0) || !(r1 > 0.0 || r2 > 0.0) {
            return;
        }
        let a3 = ray.dir.length_squared();
        if !(a3 > 0.0) {
            return;
        }
        let d = ray.dir;
        let k = self.k();
        // A cone is solved from the point of the line closest to the frustum's centre; a
        // cylinder needs no shift (its lateral quadratic is re-centred in xy below).
        let s = if k == 0.0 {
            0.0
        } else {
            let centre = DVec3::new(0.0, 0.0, 0.5 * h);
            -(ray.origin - centre).dot(d) / a3
        };
        let o = ray.origin + d * s;

        // The slab 0 ≤ z ≤ h.
        let (z0, z1) = if d.z == 0.0 {
            let inside = (0.0 < o.z && o.z < h)
                || (o.z == 0.0 && self.closed_bottom)
                || (o.z == h && !self.closed_bottom);
            if !inside {
                return;
            }
            (End::NEG_INF, End::INF)
        } else {
            let inv = 1.0 / d.z;
            let tb = End {
                t: -o.z * inv,
                n: DVec3::NEG_Z,
            };
            let tt = End {
                t: (h - o.z) * inv,
                n: DVec3::Z,
            };
            if d.z > 0.0 { (tb, tt) } else { (tt, tb) }
        };

        // The quadric, as up to two stretches of the line.
        let lateral = |t: f64| -> DVec3 {
            let p = o + d * t;
            let n = DVec3::new(p.x, p.y, -k * (r1 + k * p.z));
            if n == DVec3::ZERO {
                // The apex: any normal along the axis, pointing out of the tip.
                DVec3::new(0.0, 0.0, if r2 < r1 { 1.0 } else { -1.0 })
            } else {
                n
            }
        };
        let end = |t: f64| End { t, n: lateral(t) };
        let mut parts = [(End::NEG_INF, End::INF); 2];
        let count;
        let dxy = (d.x * d.x + d.y * d.y).sqrt();
        if k == 0.0 && dxy > 0.0 {
            // Cylinder: re-centre in the xy plane too.
            let a = dxy * dxy;
            let tc = -(o.x * d.x + o.y * d.y) / a;
            let fx = o.x + tc * d.x;
            let fy = o.y + tc * d.y;
            let lf = (fx * fx + fy * fy).sqrt();
            if !(lf < r1) {
                return;
            }
            let c = -((r1 - lf) * (r1 + lf));
            let b = fx * d.x + fy * d.y;
            let disc = b * b - a * c;
            let q = -(b + disc.sqrt().copysign(b));
            if q == 0.0 {
                return;
            }
            let (mut t0, mut t1) = (q / a, c / q);
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
            }
            parts[0] = (end(tc + t0), end(tc + t1));
            count = 1;
        } else {
            let kdz = (k * d.z).abs();
            let a = (dxy - kdz) * (dxy + kdz);
            let r0 = r1 + k * o.z;
            let b = o.x * d.x + o.y * d.y - r0 * k * d.z;
            let rho = (o.x * o.x + o.y * o.y).sqrt();
            let c = (rho - r0) * (rho + r0);
            if a == 0.0 {
                if b == 0.0 {
                    if !(c < 0.0) {
                        return;
                    }
                    count = 1; // the whole line
                } else {
                    let root = end(-c / (2.0 * b));
                    parts[0] = if b > 0.0 {
                        (End::NEG_INF, root)
                    } else {
                        (root, End::INF)
                    };
                    count = 1;
                }
            } else {
                let disc = super::diff_of_products(b, b, a, c);
                if a > 0.0 {
                    if !(disc > 0.0) {
                        return;
                    }
                    let (t0, t1) = super::quadratic_roots(a, b, disc, c);
                    parts[0] = (end(t0), end(t1));
                    count = 1;
                } else if !(disc > 0.0) {
                    count = 1; // inside everywhere
                } else {
                    let (t0, t1) = super::quadratic_roots(a, b, disc, c);
                    parts[0] = (End::NEG_INF, end(t0));
                    parts[1] = (end(t1), End::INF);
                    count = 2;
                }
            }
        }

        for &(e0, e1) in &parts[..count] {
            let enter = if e0.t > z0.t { e0 } else { z0 };
            let exit = if e1.t < z1.t { e1 } else { z1 };
            if enter.t < exit.t {
                out.push_interval(Interval::new(
                    Crossing::new(s + enter.t, enter.n, leaf),
                    Crossing::new(s + exit.t, exit.n, leaf),
                ));
            }
        }
    }

    /// The closed frustum.
    pub fn contains(&self, p: DVec3) -> bool {
        if !(0.0 <= p.z && p.z <= self.h) {
            return false;
        }
        let r = self.r1 + self.k() * p.z;
        p.x * p.x + p.y * p.y <= r * r
    }
}
