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

/// The leaf of a crossing that is no surface: an interval end clipped to the bounds of a
/// query (`t_min`, `t_max`), or at ±∞. Its normal is zero.
pub const NO_LEAF: LeafId = LeafId(u32::MAX);

impl Crossing {
    pub fn new(t: f64, normal: DVec3, leaf: LeafId) -> Crossing {
        Crossing { t, normal, leaf }
    }

    /// A crossing that is no surface ([`NO_LEAF`], zero normal) at `t`.
    pub fn clipped(t: f64) -> Crossing {
        Crossing {
            t,
            normal: DVec3::ZERO,
            leaf: NO_LEAF,
        }
    }

    /// True for a crossing made by clipping to a query's bounds (or at ±∞).
    pub fn is_clipped(&self) -> bool {
        self.leaf == NO_LEAF
    }
}

impl Interval {
    pub fn new(enter: Crossing, exit: Crossing) -> Interval {
        Interval { enter, exit }
    }
}
