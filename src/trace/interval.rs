//! Rays and the intervals along them where a ray is inside a solid.
//!
//! Every primitive, and every boolean node of the tree, answers a ray with a sorted list of
//! disjoint [`Interval`]s `[enter, exit]`; each end is a [`Crossing`] carrying the ray
//! parameter, the outward surface normal there and the primitive that was crossed. All in
//! f64. Knows nothing of files, the language or rendering.

use crate::csg::lowered::LeafId;
use glam::DVec3;
use smallvec::SmallVec;

/// `origin + t·dir`. `dir` need not be unit length: `t` is measured in units of `dir`, so
/// it is unchanged by the affine map into a primitive's local frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: DVec3,
    pub dir: DVec3,
}

impl Ray {
    pub fn new(origin: DVec3, dir: DVec3) -> Ray {
        Ray { origin, dir }
    }

    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
}

/// Where a ray crosses the surface of a primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    pub t: f64,
    /// Outward normal of the solid at the crossing (world frame once the tree has
    /// mapped it; not necessarily unit length). For an interval end at ±∞ (a ray starting
    /// inside an unbounded solid) it is zero.
    pub normal: DVec3,
    /// The primitive whose surface this is.
    pub leaf: LeafId,
}

/// A stretch `[enter.t, exit.t]` of the ray inside the solid; `enter.t < exit.t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub enter: Crossing,
    pub exit: Crossing,
}

impl Interval {
    pub fn len(&self) -> f64 {
        self.exit.t - self.enter.t
    }

    pub fn is_empty(&self) -> bool {
        self.exit.t <= self.enter.t
    }
}

/// A sorted list of disjoint intervals; small lists stay on the stack.
pub type Intervals = SmallVec<[Interval; 4]>;
