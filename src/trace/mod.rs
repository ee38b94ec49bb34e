//! Exact ray casting of the boolean tree: where does a ray enter and leave the solid?
//!
//! Roth's ray casting of CSG (S. D. Roth, "Ray casting for modeling solids", 1982): every
//! primitive answers a ray with its sorted intervals `[enter, exit]` along the whole line,
//! in f64, in its local frame ([`sphere`], [`cuboid`], [`cylinder`], [`polyhedron`] (plane
//! clipping for convex ones, [`convex`]), and the extrusions in `extrude`); every boolean node combines its children's lists with
//! the entering/leaving state machine, regularized ([`boolean`]); [`tree`] walks a
//! [`LoweredTree`](crate::csg::lowered::LoweredTree) with box culling at every node, a BVH
//! ([`crate::accel`]) over large unions and differences, and no heap allocation per ray
//! once its per-thread scratch has grown.
//!
//! Conventions: `t` is measured in units of the ray's direction (which need not be unit
//! length), so it is the same in every frame; normals are outward (for a subtracted
//! primitive, the result's outward normal is the primitive's inward one); a crossing names
//! the leaf whose surface it is. The robustness rules (merge tolerance, ties, half-open
//! faces, rays leaving a surface) are documented where they are implemented: [`boolean`],
//! [`cuboid`], [`polyhedron`], [`tree`].
//!
//! This module knows nothing of files, the language or rendering.

pub mod boolean;
pub mod convex;
pub mod cuboid;
pub mod cylinder;
pub mod extrude;
pub mod interval;
pub mod kensler;
pub mod polyhedron;
pub mod sphere;
#[cfg(test)]
pub(crate) mod test_rng;
pub mod tree;

pub use boolean::{MERGE_REL, Op, merge_tolerance};
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use interval::{Crossing, Interval, Intervals, NO_LEAF, Ray};
pub use polyhedron::{
    Polyhedron, PolyhedronError, PolyhedronReport, PolyhedronWarning, validate_polyhedron,
};
pub use sphere::Sphere;
pub use tree::{Hit, Leaving, TraceError, TraceOptions, TraceWarning, Tracer};

use glam::DVec3;

/// The half-open rule for faces a ray lies in exactly: a face is *closed* when its outward
/// normal is lexicographically negative (first non-zero component < 0). Of two faces with
/// opposite normals exactly one is closed.
pub(crate) fn closed_side(normal: DVec3) -> bool {
    for c in [normal.x, normal.y, normal.z] {
        if c != 0.0 {
            return c < 0.0;
        }
    }
    false
}

/// `a·b − c·d` to within about one ulp, by Kahan's algorithm with a fused multiply-add.
#[inline]
pub(crate) fn diff_of_products(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let cd = c * d;
    let err = (-c).mul_add(d, cd);
    let dop = a.mul_add(b, -cd);
    dop + err
}

/// The sorted roots of `a t² + 2b t + c = 0` (`a ≠ 0`) given `disc = b² − a c > 0`, by the
/// stable form `q = −(b + sign(b)·√disc)`, `t = q/a` and `t = c/q`.
#[inline]
pub(crate) fn quadratic_roots(a: f64, b: f64, disc: f64, c: f64) -> (f64, f64) {
    let q = -(b + disc.sqrt().copysign(b));
    let (x, y) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    if x <= y { (x, y) } else { (y, x) }
}
