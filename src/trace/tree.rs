//! The walk: a [`Tracer`] answers rays and points for a whole
//! [`LoweredTree`]: all intervals, the closest hit, occlusion, membership.
//!
//! Built once per tree: node boxes padded by `2⁻³⁶·scale` (the model's size, see
//! [`Tracer::scale`]), leaves with their `local_from_world` and normal matrix, polyhedra
//! validated and triangulated, children of intersections ordered smallest box first, and a
//! BVH ([`crate::accel`]) over the children of every union with at least 8 children and
//! over the subtracted children of every difference with at least 8.
//!
//! Per ray, every node is culled by its box against the part of the ray still of interest
//! ([`SlabRay::clip`](crate::accel::SlabRay::clip)); each leaf maps the ray into its local
//! frame (`t` is unchanged), asks its primitive for the intervals of the whole line, and
//! regularizes them; each boolean node merges its children's lists ([`super::boolean`])
//! after narrowing:
//!
//! * a difference evaluates its first child, then only the subtracted children that meet
//!   the span of that result, and returns nothing at once when the first is empty;
//! * an intersection narrows the span to each child's result in turn and stops at the first
//!   empty one.
//!
//! [`Tracer::closest_hit`] on a difference or intersection of at most 16 leaves first
//! sorts the leaves' crossings and classifies them by the tree's tabulated boolean function
//! (`tree/crossings.rs`), which gives the walk's answer bit for bit wherever no two crossings tie
//! within the merge tolerance, and leaves the ties to the walk. [`Tracer::closest_hits`] does the same
//! for four rays at once where every such leaf is a sphere, a box or a cylinder: the
//! leaves are solved in SIMD lanes with the scalar arithmetic, so the hits are
//! `closest_hit`'s bit for bit (`tree/packet.rs`). Otherwise it asks the root
//! for its first crossing only, which lets it stop
//! early (a node asked so is exact up to just past its first crossing after `t_min`):
//!
//! * a difference takes its subtracted children off the running result in order of their
//!   box entry (best-first through its BVH), and stops when the next box starts beyond the
//!   running result's first crossing;
//! * a union whose children's boxes all lie away from the ray's start (so the ray starts
//!   outside every child) visits children nearest first, asks them for their first crossing
//!   only, and shrinks the far end of the span behind the nearest entry found; a union the
//!   ray may start inside is evaluated in full;
//! * either then merges what it visited in one go, so the result does not depend on the
//!   visiting order.
//!
//! [`Tracer::occluded`] stops at the first child of a union that has material on the
//! segment, and asks other nodes for their first crossing only.
//!
//! Lists live in one per-thread stack of intervals, so once it has grown no ray allocates.
//! Normals stay in the leaves' local frames through the merge (flipping commutes with the
//! normal matrix) and are mapped once, at the end.
//!
//! **Leaving a surface** ([`Tracer::leaving`]): a ray from a hit point starts exactly on the
//! surface it left, which the computed geometry puts at `t ≈ 0`, off by the rounding of
//! the hit point divided by the cosine of the angle to the surface. Every leaf's crossing
//! nearest to `t = 0` is moved to exactly 0 when within a window of `4·tol / max(cos,
//! 10⁻⁶)` (`16·tol / …` for the leaf the ray leaves, named by its id), and only crossings
//! beyond `2·tol` count as hits, with `tol` the merge tolerance of the ray
//! ([`super::boolean::merge_tolerance`]); no fixed epsilon anywhere.
//!
//! Knows nothing of files, the language or rendering.

// `!(x > y)` is deliberate throughout: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::{DAffine3, DMat3, DVec3};
use thiserror::Error;

use super::boolean::merge_tolerance;
use super::cuboid::Cuboid;
use super::cylinder::Cylinder;
use super::extrude;
use super::interval::{Crossing, Interval, Intervals, NO_LEAF, Ray};
use super::polyhedron::{Polyhedron, PolyhedronError, PolyhedronWarning};
use super::sphere::Sphere;
use crate::accel::{Bvh, SlabRay};
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::{LKind, LeafId, LoweredTree, Primitive};
use crate::span::Span;

mod crossings;
mod lanes;
mod packet;
mod walk;

use crossings::MembershipTable;
use packet::PacketPlan;
use walk::first_crossing;
pub(crate) use walk::{Query, Scratch, with_scratch};

/// Relative padding of node boxes (times the model's scale): `2⁻³⁶`.
const BOX_PAD_REL: f64 = 1.0 / (1u64 << 36) as f64;
pub(crate) const NONE: u32 = u32::MAX;

/// A tree that cannot be traced.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TraceError {
    #[error("{error}")]
    Polyhedron {
        leaf: LeafId,
        span: Span,
        error: PolyhedronError,
    },
}

/// Something repaired while building a tracer.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceWarning {
    pub leaf: LeafId,
    pub span: Span,
    pub warning: PolyhedronWarning,
}

/// The first surface a ray meets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f64,
    /// `ray.at(t)`.
    pub point: DVec3,
    /// Unit outward normal of the solid, world frame.
    pub normal: DVec3,
    /// The primitive whose surface this is.
    pub leaf: LeafId,
    /// The ray enters the solid here (else it leaves it).
    pub entering: bool,
}

/// A ray leaving a surface point, from [`Tracer::leaving`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leaving {
    pub ray: Ray,
    /// Only crossings beyond this count as hits.
    pub t_min: f64,
    /// The leaf whose surface the ray leaves.
    pub leaf: LeafId,
    /// Window around `t = 0` in which that leaf's nearest crossing is moved to 0.
    pub window: f64,
    /// The same for every other leaf.
    pub window_other: f64,
}

/// Options of [`Tracer::with_options`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TraceOptions {
    /// Unions with at least this many children (and differences with this many subtracted
    /// children) get a BVH; `usize::MAX` for none (brute force).
    pub bvh_min_children: usize,
}

impl Default for TraceOptions {
    fn default() -> TraceOptions {
        TraceOptions {
            bvh_min_children: 8,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Kind {
    Leaf(u32),
    Union,
    Intersection,
    Difference,
}

#[derive(Debug, Clone)]
pub(crate) struct FNode {
    pub(crate) min: DVec3,
    pub(crate) max: DVec3,
    pub(crate) kind: Kind,
    /// Children: `kids[first..first + count]`.
    pub(crate) first: u32,
    pub(crate) count: u32,
    /// Index into `bvhs`, or `NONE`.
    pub(crate) bvh: u32,
}

#[derive(Debug, Clone)]
enum Shape {
    Sphere(Sphere),
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    Polyhedron(Box<Polyhedron>),
    /// A `linear_extrude` or `rotate_extrude`, prepared once (its profile's edges, bounds
    /// and face rule): with the leaf's normal matrix for rays, with the identity for points,
    /// as the per-call functions of [`extrude`] prepare them.
    Extrusion {
        rays: Box<extrude::PreparedExtrusion>,
        points: Box<extrude::PreparedExtrusion>,
    },
}

#[derive(Debug, Clone)]
struct LeafData {
    local_from_world: DAffine3,
    normal_matrix: DMat3,
    shape: Shape,
}

/// Ray queries on a lowered tree (module docs). Cheap to share between threads.
#[derive(Debug, Clone)]
pub struct Tracer<'t> {
    tree: &'t LoweredTree,
    pub(crate) nodes: Vec<FNode>,
    pub(crate) kids: Vec<u32>,
    leaves: Vec<LeafData>,
    pub(crate) bvhs: Vec<Bvh>,
    pub(crate) root: u32,
    scale: f64,
    warnings: Vec<TraceWarning>,
    /// For trees of a few leaves: the closest hit without the walk ([`crossings`]).
    table: Option<MembershipTable>,
    /// For tables of spheres, boxes and cylinders: four rays at a time ([`packet`]).
    packets: Option<PacketPlan>,
}

impl<'t> Tracer<'t> {
    /// A tracer with the default options. Fails on a polyhedron that is not a closed solid.
    pub fn new(tree: &'t LoweredTree) -> Result<Tracer<'t>, TraceError> {
        Tracer::with_options(tree, TraceOptions::default())
    }

    pub fn with_options(
        tree: &'t LoweredTree,
        options: TraceOptions,
    ) -> Result<Tracer<'t>, TraceError> {
        let bbox = tree.bbox().filter(|b| !b.is_empty());
        let scale = bbox
            .map(|b| b.magnitude().max(b.size().max_element()))
            .filter(|s| *s > 0.0 && s.is_finite())
            .unwrap_or(1.0);
        let pad = BOX_PAD_REL * scale;
        let mut warnings = Vec::new();
        let mut leaves = Vec::with_capacity(tree.leaves.len());
        for (i, leaf) in tree.leaves.iter().enumerate() {
            let nm = leaf.normal_matrix();
            let shape = match &leaf.primitive {
                Primitive::Sphere { r } => Shape::Sphere(Sphere::new(*r)),
                Primitive::Box { size } => Shape::Cuboid(Cuboid::new(*size, &nm)),
                Primitive::Cylinder { h, r1, r2 } => {
                    Shape::Cylinder(Cylinder::new(*h, *r1, *r2, &nm))
                }
                Primitive::Polyhedron { points, faces } => {
                    let report =
                        super::polyhedron::validate_polyhedron(points, faces).map_err(|error| {
                            TraceError::Polyhedron {
                                leaf: LeafId(i as u32),
                                span: leaf.span,
                                error,
                            }
                        })?;
                    for w in &report.warnings {
                        warnings.push(TraceWarning {
                            leaf: LeafId(i as u32),
                            span: leaf.span,
                            warning: w.clone(),
                        });
                    }
                    Shape::Polyhedron(Box::new(Polyhedron::new(points, &report)))
                }
                Primitive::LinearExtrude { .. } | Primitive::RotateExtrude { .. } => {
                    let prepared = |m: &DMat3| {
                        Box::new(
                            extrude::PreparedExtrusion::from_primitive(tree, &leaf.primitive, m)
                                .expect("an extrusion"),
                        )
                    };
                    Shape::Extrusion {
                        rays: prepared(&nm),
                        points: prepared(&DMat3::IDENTITY),
                    }
                }
            };
            leaves.push(LeafData {
                local_from_world: leaf.local_from_world,
                normal_matrix: nm,
                shape,
            });
        }
        let mut nodes = Vec::with_capacity(tree.nodes.len());
        let mut kids: Vec<u32> = Vec::new();
        let mut bvhs = Vec::new();
        let padded = |b: &Aabb3| {
            if b.is_empty() {
                Aabb3::EMPTY
            } else {
                Aabb3::new(b.min - pad, b.max + pad)
            }
        };
        for n in &tree.nodes {
            let b = padded(&n.bbox);
            let first = kids.len() as u32;
            let (kind, children): (Kind, &[_]) = match &n.kind {
                LKind::Leaf(l) => (Kind::Leaf(l.0), &[]),
                LKind::Union(c) => (Kind::Union, c),
                LKind::Intersection(c) => (Kind::Intersection, c),
                LKind::Difference(c) => (Kind::Difference, c),
            };
            let mut ch: Vec<u32> = children.iter().map(|c| c.0).collect();
            if kind == Kind::Intersection {
                let vol = |i: &u32| {
                    let s = tree.nodes[*i as usize].bbox.size().max(DVec3::ZERO);
                    s.x * s.y * s.z
                };
                ch.sort_by(|a, b| vol(a).total_cmp(&vol(b)).then(a.cmp(b)));
            }
            let bvh_items: &[u32] = match kind {
                Kind::Union => &ch,
                Kind::Difference => &ch[1..],
                _ => &[],
            };
            let bvh = if !bvh_items.is_empty() && bvh_items.len() >= options.bvh_min_children {
                let boxes: Vec<Aabb3> = bvh_items
                    .iter()
                    .map(|&c| padded(&tree.nodes[c as usize].bbox))
                    .collect();
                bvhs.push(Bvh::build(&boxes, 2));
                bvhs.len() as u32 - 1
            } else {
                NONE
            };
            kids.extend_from_slice(&ch);
            nodes.push(FNode {
                min: b.min,
                max: b.max,
                kind,
                first,
                count: ch.len() as u32,
                bvh,
            });
        }
        let root = tree.solid_root().map(|r| r.0).unwrap_or(NONE);
        let table = MembershipTable::build(&nodes, &kids, root);
        let packets = table
            .as_ref()
            .and_then(|t| PacketPlan::build(t, &nodes, &leaves));
        Ok(Tracer {
            tree,
            nodes,
            kids,
            leaves,
            bvhs,
            root,
            scale,
            warnings,
            table,
            packets,
        })
    }

    /// The tree this tracer answers for.
    pub fn tree(&self) -> &'t LoweredTree {
        self.tree
    }

    /// True when the tree is one convex primitive (a sphere, a box, a cylinder or cone, a
    /// convex polyhedron, under any affine map): a ray leaving its surface outward cannot
    /// meet it again.
    pub fn is_convex(&self) -> bool {
        let Some(n) = self.nodes.get(self.root as usize) else {
            return false;
        };
        let Kind::Leaf(l) = n.kind else {
            return false;
        };
        match &self.leaves[l as usize].shape {
            Shape::Sphere(_) | Shape::Cuboid(_) | Shape::Cylinder(_) => true,
            Shape::Polyhedron(p) => p.convex_planes().is_some(),
            Shape::Extrusion { .. } => false,
        }
    }

    /// Polyhedra repaired while building.
    pub fn warnings(&self) -> &[TraceWarning] {
        &self.warnings
    }

    /// The model's size: the largest absolute coordinate or extent of its box (1 when
    /// empty). Every tolerance is relative to it.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// A length below which two surfaces are one: `MERGE_REL · scale` (world units; the
    /// per-ray tolerance adds the ray origin's magnitude, see
    /// [`merge_tolerance`]).
    pub fn epsilon(&self) -> f64 {
        super::MERGE_REL * self.scale
    }

    pub(crate) fn query(&self, ray: &Ray, hit_min: f64, snap: Option<(u32, f64, f64)>) -> Query {
        Query {
            ray: *ray,
            slab: SlabRay::new(ray.origin, ray.dir),
            tol: merge_tolerance(ray, self.scale),
            hit_min,
            snap,
            span: (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// All intervals of the solid along `ray` within `[t_min, t_max]`, sorted, disjoint,
    /// regularized, with unit world normals. `out` is cleared first. An interval cut by
    /// `t_min` or `t_max` has a clipped end there ([`Crossing::is_clipped`]: zero normal,
    /// [`NO_LEAF`]).
    pub fn intervals(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Intervals) {
        out.clear();
        if self.root == NONE || !(t_min <= t_max) || !usable(ray) {
            return;
        }
        let q = self.query(ray, t_min, None);
        if !self.root_meets(&q, t_min, t_max) {
            return;
        }
        with_scratch(|s| {
            self.eval(self.root, t_min, t_max, false, &q, s);
            self.emit(&s.buf, t_min, t_max, out);
        });
    }

    /// As [`intervals`](Self::intervals) for the solid of one leaf alone. Where a caller
    /// knows that the whole solid equals that leaf along the segment (a distance field
    /// pruned to a box around it is that leaf), this is what `intervals` gives there,
    /// without walking the tree.
    pub fn leaf_intervals(
        &self,
        leaf: LeafId,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Intervals,
    ) {
        out.clear();
        if leaf.0 as usize >= self.leaves.len() || !(t_min <= t_max) || !usable(ray) {
            return;
        }
        let mut q = self.query(ray, t_min, None);
        // Nothing outside [t_min, t_max] is read (`emit` clips there): a revolution's
        // quartic is solved on that span, padded so that a crossing at either end and the
        // merging within `tol` come out as on the whole line.
        let pad = 4.0 * q.tol + 1e-9 * (t_max - t_min);
        q.span = (t_min - pad, t_max + pad);
        with_scratch(|s| {
            self.eval_leaf(leaf.0, &q, s);
            self.emit(&s.buf, t_min, t_max, out);
        });
    }

    /// As [`intervals`](Self::intervals) for a ray leaving a surface, beyond its `t_min`.
    pub fn intervals_leaving(&self, l: &Leaving, t_max: f64, out: &mut Intervals) {
        out.clear();
        if self.root == NONE || !(l.t_min <= t_max) || !usable(&l.ray) {
            return;
        }
        let q = self.query(&l.ray, l.t_min, Some((l.leaf.0, l.window, l.window_other)));
        with_scratch(|s| {
            self.eval(self.root, l.t_min, t_max, false, &q, s);
            self.emit(&s.buf, l.t_min, t_max, out);
        });
    }

    /// Does the ray meet the root's box on the segment? (Checked before any scratch.)
    #[inline]
    pub(crate) fn root_meets(&self, q: &Query, t0: f64, t1: f64) -> bool {
        let n = &self.nodes[self.root as usize];
        q.slab.clip(n.min, n.max, t0 - q.tol, t1 + q.tol).is_some()
    }

    fn emit(&self, list: &[Interval], t_min: f64, t_max: f64, out: &mut Intervals) {
        for iv in list {
            if !(iv.exit.t > t_min && iv.enter.t < t_max) {
                continue;
            }
            let enter = if iv.enter.t < t_min {
                Crossing::clipped(t_min)
            } else {
                self.world(iv.enter)
            };
            let exit = if iv.exit.t > t_max {
                Crossing::clipped(t_max)
            } else {
                self.world(iv.exit)
            };
            out.push(Interval::new(enter, exit));
        }
    }

    pub(crate) fn world(&self, c: Crossing) -> Crossing {
        if c.leaf == NO_LEAF {
            return Crossing::clipped(c.t);
        }
        let n = self.leaves[c.leaf.0 as usize].normal_matrix * c.normal;
        Crossing::new(c.t, n.normalize_or_zero(), c.leaf)
    }

    /// The first crossing of the surface with `t_min < t ≤ t_max`.
    pub fn closest_hit(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        if self.root == NONE || !(t_min < t_max) || !usable(ray) {
            return None;
        }
        let q = self.query(ray, t_min, None);
        self.closest(&q, t_min, t_max)
    }

    /// The first hit of a ray leaving a surface ([`leaving`](Self::leaving)).
    pub fn closest_hit_leaving(&self, l: &Leaving, t_max: f64) -> Option<Hit> {
        if self.root == NONE || !(l.t_min < t_max) || !usable(&l.ray) {
            return None;
        }
        let q = self.query(&l.ray, l.t_min, Some((l.leaf.0, l.window, l.window_other)));
        self.closest(&q, l.t_min, t_max)
    }

    fn closest(&self, q: &Query, t_min: f64, t_max: f64) -> Option<Hit> {
        if !self.root_meets(q, t_min, t_max) {
            return None;
        }
        with_scratch(|s| {
            if let Some(table) = &self.table {
                if let Some(hit) = self.closest_by_table(table, q, t_min, t_max, s) {
                    return hit;
                }
                s.buf.clear();
            }
            self.closest_by_walk(q, t_min, t_max, s)
        })
    }

    /// The closest hit from the root's list, through the walk.
    fn closest_by_walk(&self, q: &Query, t_min: f64, t_max: f64, s: &mut Scratch) -> Option<Hit> {
        self.eval(self.root, t_min, t_max, true, q, s);
        let (c, entering) = first_crossing(&s.buf, t_min)?;
        if c.t > t_max || c.leaf == NO_LEAF {
            return None;
        }
        Some(self.hit(q, c, entering))
    }

    /// The hit at crossing `c` (leaf frame normal) of the query's ray.
    fn hit(&self, q: &Query, c: Crossing, entering: bool) -> Hit {
        self.hit_on(&q.ray, c, entering)
    }

    /// The hit at crossing `c` (leaf frame normal) of `ray`.
    fn hit_on(&self, ray: &Ray, c: Crossing, entering: bool) -> Hit {
        let mut normal = self.world(c).normal;
        if normal == DVec3::ZERO {
            let d = ray.dir.normalize_or_zero();
            normal = if entering { -d } else { d };
        }
        Hit {
            t: c.t,
            point: ray.at(c.t),
            normal,
            leaf: c.leaf,
            entering,
        }
    }

    /// True if the segment `(t_min, t_max)` of the ray passes through material (a shadow
    /// ray: it meets a surface, or lies inside the solid).
    pub fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        if self.root == NONE || !(t_min < t_max) || !usable(ray) {
            return false;
        }
        let q = self.query(ray, t_min, None);
        if !self.root_meets(&q, t_min, t_max) {
            return false;
        }
        with_scratch(|s| self.any(self.root, t_min, t_max, &q, s))
    }

    /// [`occluded`](Self::occluded) for a ray leaving a surface.
    pub fn occluded_leaving(&self, l: &Leaving, t_max: f64) -> bool {
        if self.root == NONE || !(l.t_min < t_max) || !usable(&l.ray) {
            return false;
        }
        let q = self.query(&l.ray, l.t_min, Some((l.leaf.0, l.window, l.window_other)));
        with_scratch(|s| self.any(self.root, l.t_min, t_max, &q, s))
    }

    /// A ray from `hit.point` in direction `dir` (either side of the surface) that does
    /// not find the surface it starts on (module docs).
    pub fn leaving(&self, hit: &Hit, dir: DVec3) -> Leaving {
        let ray = Ray::new(hit.point, dir);
        let tol = merge_tolerance(&ray, self.scale);
        // |cos| of the angle to the surface, with one square root (a zero vector gives 0).
        let norms = hit.normal.length_squared() * dir.length_squared();
        let cos = if norms > 0.0 {
            hit.normal.dot(dir).abs() / norms.sqrt()
        } else {
            0.0
        };
        let amp = 1.0 / cos.max(1e-6);
        Leaving {
            ray,
            t_min: 2.0 * tol,
            leaf: hit.leaf,
            window: 16.0 * tol * amp,
            window_other: 4.0 * tol * amp,
        }
    }

    /// True if `p` is in the closed solid (on the surface counts as inside), by the same
    /// primitives' closed membership tests combined by the tree's booleans.
    pub fn contains(&self, p: DVec3) -> bool {
        self.root != NONE && self.contains_node(self.root, p)
    }

    fn contains_node(&self, id: u32, p: DVec3) -> bool {
        let n = &self.nodes[id as usize];
        if !(n.min.cmple(p).all() && p.cmple(n.max).all()) {
            return false;
        }
        let kids = &self.kids[n.first as usize..(n.first + n.count) as usize];
        match n.kind {
            Kind::Leaf(l) => self.leaf_contains(l, p),
            Kind::Union => {
                if n.bvh != NONE {
                    let mut found = false;
                    self.bvhs[n.bvh as usize].traverse_point(p, |i| {
                        found = self.contains_node(kids[i as usize], p);
                        !found
                    });
                    found
                } else {
                    kids.iter().any(|&c| self.contains_node(c, p))
                }
            }
            Kind::Intersection => kids.iter().all(|&c| self.contains_node(c, p)),
            Kind::Difference => {
                if !self.contains_node(kids[0], p) {
                    return false;
                }
                let rest = &kids[1..];
                if n.bvh != NONE {
                    let mut found = false;
                    self.bvhs[n.bvh as usize].traverse_point(p, |i| {
                        found = self.contains_node(rest[i as usize], p);
                        !found
                    });
                    !found
                } else {
                    !rest.iter().any(|&c| self.contains_node(c, p))
                }
            }
        }
    }

    fn leaf_contains(&self, l: u32, p: DVec3) -> bool {
        let leaf = &self.leaves[l as usize];
        let q = leaf.local_from_world.transform_point3(p);
        match &leaf.shape {
            Shape::Sphere(s) => s.contains(q),
            Shape::Cuboid(c) => c.contains(q),
            Shape::Cylinder(c) => c.contains(q),
            Shape::Polyhedron(ph) => ph.contains(q),
            Shape::Extrusion { points, .. } => points.contains(q),
        }
    }
}

/// A ray the queries can answer: finite origin, finite non-zero direction (anything else
/// meets nothing).
#[inline]
pub(crate) fn usable(ray: &Ray) -> bool {
    ray.origin.is_finite() && ray.dir.is_finite() && ray.dir != DVec3::ZERO
}
