//! Ray intervals and point membership of extrusions: `linear_extrude` and
//! `rotate_extrude` of 2D profile trees, as exact solids where a closed form exists.
//!
//! Everything is in the leaf's local frame ([`crate::csg::lowered`] module docs):
//! a linear extrusion has its profile at z = 0 swept to z = `height`, the point `q` at
//! height fraction `τ` placed at `S(τ)·R(−twist·τ)·q`; a revolution sweeps the profile
//! point `(r, z)` around +z for `0 ≤ φ ≤ angle`. Rays need not have unit direction; the
//! intervals cover the whole line (`t` may be negative), sorted and disjoint, with
//! outward unit normals (local frame) and the caller's [`LeafId`], appended to `out`. The
//! profile is a region ([`PreparedProfile`]): circle, square, even-odd polygon and 2D
//! booleans with regularized semantics.
//!
//! | solid | how | accuracy |
//! |---|---|---|
//! | `linear_extrude`, no twist, `scale = (s, s)`, `s ≥ 0` (prism, cylinder, box, cone or pyramid frustum, apex) | 2D line intervals of the central projection `(x, y)/k(z)` (`prism.rs`, `line.rs`): per leaf a quadratic (circle), four half-lines (square), even-odd crossings (polygon); 2D booleans merged; cut to the slab | exact in f64 (closed form) |
//! | `linear_extrude`, no twist, `sx ≠ sy` | per segment a quadratic, per circle a quartic along the ray (`scaled.rs`), pieces classified by the inside test | exact in f64 (closed form; quartic roots isolated by derivative roots and polished) |
//! | `linear_extrude` with twist (any scale) | per element, certified isolation of `g(Q(t)) = 0` by Taylor bounds, then safeguarded Newton (`twist.rs`) | each crossing to a few ulps; pairs of crossings closer than [`TWIST_TOL`] × model size along the ray (tangencies, slivers) may be lost; at most [`TWIST_BUDGET`] pieces per element and ray |
//! | `rotate_extrude`, any profile, `0 < angle ≤ 360` | per segment a quadratic (cone, cylinder, annulus), per circle a quartic (torus; ellipses too), wedge half-planes; pieces classified by the inside test (`revolve.rs`) | exact in f64 (closed form; quartic roots polished by Newton) |
//!
//! A top scale with a zero component and twist or non-uniform scale: the slab is cut at
//! `τ = 1 − 1e-12` below the degenerate top (the uniform `scale = 0` cone is exact).
//! Point membership is exact everywhere (the back-mapped point's profile test; boundary
//! points, a set of measure zero, by the closed inequalities of circles and squares and
//! the half-open crossing rule of polygons).
//!
//! Rays lying exactly in a plane face: for the caps, the side faces of prisms and
//! frustums (polygon edges and square sides) and the wedge faces of a partial revolution
//! the trace module's half-open rule decides (a face is closed when its outward world
//! normal, by the leaf's normal matrix, is lexicographically negative), so two solids
//! sharing such a face claim a ray along it exactly once. Other measure-zero cases (a ray
//! along a cylinder's generator, in a twisted face) give the solid or nothing by the
//! inside test.
//!
//! Two forms: the functions below take the lowered tree and prepare the profile on
//! every call (simple, but allocating: a few hundred ns more per call for small
//! profiles, proportionally more for large ones);
//! [`PreparedExtrusion`] (or [`PreparedLinearExtrude`], [`PreparedRotateExtrude`]) is
//! built once per leaf and answers without allocating for small profiles. Measured
//! (release, one core, random rays through the box): prism of a square, circle or
//! L-polygon 4–6 M rays/s, cone frustum 4 M, non-uniform scale 0.6–1.9 M, twisted square
//! 0.6 M, twisted 64-gon 0.05 M, torus 0.65 M, revolved triangle 1.3 M. Knows nothing of
//! files, the language or rendering.

mod classify;
mod line;
mod merge;
mod numeric;
mod prism;
mod profile;
mod revolve;
mod scaled;
mod sweep;
mod twist;

use glam::{DMat3, DVec2, DVec3};

use crate::csg::bounds::Aabb2;
use crate::csg::lowered::{LeafId, LoweredTree, Primitive, ProfileId};
use crate::trace::interval::{Intervals, Ray};

pub use profile::PreparedProfile;
pub use sweep::TWIST_TOL;
pub use twist::BUDGET as TWIST_BUDGET;

use prism::FaceRule;
use revolve::Wedge;
use sweep::{Solver, Sweep};

/// How a linear extrusion is solved (see the module table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinearMethod {
    /// Uniform scale `s`, no twist: exact 2D line intervals.
    Prism { scale: f64 },
    /// Per-axis scale, no twist: exact polynomial roots.
    Scaled,
    /// Twist: numeric isolation to [`TWIST_TOL`].
    Twisted,
}

/// A `linear_extrude` prepared for many queries.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedLinearExtrude {
    profile: PreparedProfile,
    sweep: Sweep,
    method: LinearMethod,
    lateral: Aabb2,
    rule: FaceRule,
}

impl PreparedLinearExtrude {
    /// `normal_matrix` (the leaf's [`normal_matrix`](crate::csg::lowered::Leaf::normal_matrix))
    /// decides which of two opposite faces is closed for rays lying exactly in a face
    /// (the trace module's half-open rule); it does not change any other answer.
    pub fn new(
        tree: &LoweredTree,
        height: f64,
        twist: f64,
        scale: DVec2,
        profile: ProfileId,
        normal_matrix: &DMat3,
    ) -> PreparedLinearExtrude {
        let profile = PreparedProfile::new(tree, profile);
        let method = if twist != 0.0 {
            LinearMethod::Twisted
        } else if scale.x == scale.y {
            LinearMethod::Prism { scale: scale.x }
        } else {
            LinearMethod::Scaled
        };
        let lateral = prism::lateral_box(&profile, scale.max_element().max(1.0));
        PreparedLinearExtrude {
            sweep: Sweep {
                h: height,
                theta: twist.to_radians(),
                scale,
            },
            profile,
            method,
            lateral,
            rule: FaceRule {
                normal_matrix: *normal_matrix,
            },
        }
    }

    pub fn method(&self) -> LinearMethod {
        self.method
    }

    /// The same solid answered by another solver, for cross-checks: any shape can be
    /// `Twisted` (numeric), a twist-free one `Scaled`, a twist-free uniform scale `Prism`.
    /// `None` if `method` cannot represent this solid.
    pub fn with_method(mut self, method: LinearMethod) -> Option<PreparedLinearExtrude> {
        let no_twist = self.sweep.theta == 0.0;
        let s = self.sweep.scale;
        let ok = match method {
            LinearMethod::Prism { scale } => no_twist && s.x == scale && s.y == scale,
            LinearMethod::Scaled => no_twist,
            LinearMethod::Twisted => true,
        };
        self.method = method;
        ok.then_some(self)
    }

    pub fn profile(&self) -> &PreparedProfile {
        &self.profile
    }

    /// Appends the intervals of the whole line `ray` (local frame) inside the solid.
    pub fn ray_intervals(&self, ray: &Ray, leaf: LeafId, out: &mut Intervals) {
        let (p, s, r) = (&self.profile, &self.sweep, &self.rule);
        match self.method {
            LinearMethod::Prism { scale } => {
                prism::prism_intervals(p, s.h, scale, &self.lateral, r, ray, leaf, out)
            }
            LinearMethod::Scaled => {
                sweep::sweep_intervals(p, s, Solver::Polynomial, r, ray, leaf, out)
            }
            LinearMethod::Twisted => {
                sweep::sweep_intervals(p, s, Solver::Isolation, r, ray, leaf, out)
            }
        }
    }

    /// True if `p` (local frame) is inside.
    pub fn contains(&self, p: DVec3) -> bool {
        match self.method {
            LinearMethod::Prism { scale } => {
                prism::prism_contains(&self.profile, self.sweep.h, scale, p)
            }
            _ => self.sweep.contains(&self.profile, p),
        }
    }
}

/// A `rotate_extrude` prepared for many queries.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedRotateExtrude {
    profile: PreparedProfile,
    wedge: Wedge,
}

impl PreparedRotateExtrude {
    /// `normal_matrix` as for [`PreparedLinearExtrude::new`] (it decides the wedge faces).
    pub fn new(
        tree: &LoweredTree,
        angle: f64,
        profile: ProfileId,
        normal_matrix: &DMat3,
    ) -> PreparedRotateExtrude {
        let rule = FaceRule {
            normal_matrix: *normal_matrix,
        };
        PreparedRotateExtrude {
            profile: PreparedProfile::new(tree, profile),
            wedge: Wedge::new(angle, &rule),
        }
    }

    pub fn profile(&self) -> &PreparedProfile {
        &self.profile
    }

    /// Appends the intervals of the whole line `ray` (local frame) inside the solid.
    pub fn ray_intervals(&self, ray: &Ray, leaf: LeafId, out: &mut Intervals) {
        self.ray_intervals_within(ray, (f64::NEG_INFINITY, f64::INFINITY), leaf, out)
    }

    /// [`ray_intervals`](Self::ray_intervals) within the parameters `span` only: an interval
    /// reaching past an end of the span ends there, with the ray's direction as its normal.
    pub fn ray_intervals_within(
        &self,
        ray: &Ray,
        span: (f64, f64),
        leaf: LeafId,
        out: &mut Intervals,
    ) {
        revolve::revolve_intervals(&self.profile, &self.wedge, ray, span, leaf, out)
    }

    /// True if `p` (local frame) is inside.
    pub fn contains(&self, p: DVec3) -> bool {
        revolve::revolve_contains(&self.profile, &self.wedge, p)
    }
}

/// Either extrusion, prepared.
#[derive(Debug, Clone, PartialEq)]
pub enum PreparedExtrusion {
    Linear(PreparedLinearExtrude),
    Rotate(PreparedRotateExtrude),
}

impl PreparedExtrusion {
    /// The prepared form of the extrusion `leaf` of `tree` (`None` for other primitives).
    pub fn new(tree: &LoweredTree, leaf: LeafId) -> Option<PreparedExtrusion> {
        let l = tree.leaves.get(leaf.0 as usize)?;
        PreparedExtrusion::from_primitive(tree, &l.primitive, &l.normal_matrix())
    }

    /// The prepared form of an extrusion primitive (`None` for other primitives).
    pub fn from_primitive(
        tree: &LoweredTree,
        primitive: &Primitive,
        normal_matrix: &DMat3,
    ) -> Option<PreparedExtrusion> {
        match *primitive {
            Primitive::LinearExtrude {
                height,
                twist,
                scale,
                profile,
                ..
            } => Some(PreparedExtrusion::Linear(PreparedLinearExtrude::new(
                tree,
                height,
                twist,
                scale,
                profile,
                normal_matrix,
            ))),
            Primitive::RotateExtrude { angle, profile } => Some(PreparedExtrusion::Rotate(
                PreparedRotateExtrude::new(tree, angle, profile, normal_matrix),
            )),
            _ => None,
        }
    }

    /// Appends the intervals of the whole line `ray` (local frame) inside the solid.
    pub fn ray_intervals(&self, ray: &Ray, leaf: LeafId, out: &mut Intervals) {
        match self {
            PreparedExtrusion::Linear(l) => l.ray_intervals(ray, leaf, out),
            PreparedExtrusion::Rotate(r) => r.ray_intervals(ray, leaf, out),
        }
    }

    /// [`ray_intervals`](Self::ray_intervals), of which only the parameters in `span` are
    /// read: a revolution solves for crossings there only (an interval reaching past an end
    /// of the span ends there, with the ray's direction as its normal); a linear extrusion
    /// gives the whole line.
    pub fn ray_intervals_within(
        &self,
        ray: &Ray,
        span: (f64, f64),
        leaf: LeafId,
        out: &mut Intervals,
    ) {
        match self {
            PreparedExtrusion::Linear(l) => l.ray_intervals(ray, leaf, out),
            PreparedExtrusion::Rotate(r) => r.ray_intervals_within(ray, span, leaf, out),
        }
    }

    /// True if `p` (local frame) is inside.
    pub fn contains(&self, p: DVec3) -> bool {
        match self {
            PreparedExtrusion::Linear(l) => l.contains(p),
            PreparedExtrusion::Rotate(r) => r.contains(p),
        }
    }
}

/// The normal matrix of `leaf` when it is in `tree` (identity otherwise).
fn normal_matrix_of(tree: &LoweredTree, leaf: LeafId) -> DMat3 {
    tree.leaves
        .get(leaf.0 as usize)
        .map_or(DMat3::IDENTITY, |l| l.normal_matrix())
}

/// Appends the intervals of the whole line `ray` inside a `linear_extrude` (local frame).
/// Prepares the profile on every call: use [`PreparedLinearExtrude`] for many rays.
#[allow(clippy::too_many_arguments)]
pub fn linear_extrude_intervals(
    tree: &LoweredTree,
    height: f64,
    twist: f64,
    scale: DVec2,
    profile: ProfileId,
    ray: &Ray,
    leaf: LeafId,
    out: &mut Intervals,
) {
    let m = normal_matrix_of(tree, leaf);
    PreparedLinearExtrude::new(tree, height, twist, scale, profile, &m)
        .ray_intervals(ray, leaf, out)
}

/// Appends the intervals of the whole line `ray` inside a `rotate_extrude` (local frame).
/// Prepares the profile on every call: use [`PreparedRotateExtrude`] for many rays.
pub fn rotate_extrude_intervals(
    tree: &LoweredTree,
    angle: f64,
    profile: ProfileId,
    ray: &Ray,
    leaf: LeafId,
    out: &mut Intervals,
) {
    let m = normal_matrix_of(tree, leaf);
    PreparedRotateExtrude::new(tree, angle, profile, &m).ray_intervals(ray, leaf, out)
}

/// True if `p` (local frame) is inside a `linear_extrude`.
pub fn linear_extrude_contains(
    tree: &LoweredTree,
    height: f64,
    twist: f64,
    scale: DVec2,
    profile: ProfileId,
    p: DVec3,
) -> bool {
    PreparedLinearExtrude::new(tree, height, twist, scale, profile, &DMat3::IDENTITY).contains(p)
}

/// True if `p` (local frame) is inside a `rotate_extrude`.
pub fn rotate_extrude_contains(
    tree: &LoweredTree,
    angle: f64,
    profile: ProfileId,
    p: DVec3,
) -> bool {
    PreparedRotateExtrude::new(tree, angle, profile, &DMat3::IDENTITY).contains(p)
}
