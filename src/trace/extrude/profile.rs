//! The 2D profile of an extrusion as a region of the plane, prepared once per leaf.
//!
//! [`PreparedProfile`] flattens a profile subtree of the lowered tree (`PKind` leaves and
//! booleans) into arrays: the boolean operations (children before parents, root last),
//! the leaves with their shapes in profile coordinates (polygon vertices already mapped by
//! `profile_from_local`; circles and squares keep `local_from_profile`), and the boundary
//! elements (segments and conics) that the curved-ray solvers intersect one by one.
//!
//! Queries: the exact inside test ([`PreparedProfile::contains`]: circle and square by
//! their local inequalities, polygons by the even-odd crossing rule, booleans by the
//! point set operations) and the outward normal of each boundary element. The intervals
//! of a line through the region are in `line.rs`. Regularized semantics hold for the
//! interval queries; the point test is exact away from the boundary and decides boundary
//! points (a set of measure zero) by the closed inequalities. Knows nothing of files, the
//! language or rendering.
//!
//! Source: the point-in-polygon crossing test (E. Haines, "Point in polygon strategies",
//! Graphics Gems IV, 1994).

use glam::{DAffine2, DVec2};

use crate::csg::bounds::Aabb2;
use crate::csg::lowered::{LoweredTree, PKind, ProfileId, Shape};

/// A boolean operation of the flattened profile tree; indices into
/// [`PreparedProfile::ops`] (children) or [`PreparedProfile::leaves`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Op {
    Leaf(u32),
    Union(Vec<u32>),
    Intersection(Vec<u32>),
    /// The first minus all the others.
    Difference(Vec<u32>),
}

/// A closed outline of a polygon, in profile coordinates.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Outline {
    pub pts: Vec<DVec2>,
    pub bbox: Aabb2,
}

/// A 2D leaf in profile coordinates.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum LeafShape {
    /// `|l(q)| ≤ r`, `l` = the leaf's `local_from_profile`.
    Circle { l: DAffine2, r: f64 },
    /// `|l(q)|_i ≤ half_i`.
    Square { l: DAffine2, half: DVec2 },
    /// Outlines filled by the even-odd rule.
    Polygon { outlines: Vec<Outline> },
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LeafGeom {
    pub shape: LeafShape,
    pub bbox: Aabb2,
}

/// A straight piece of boundary from `p0` to `p1` (profile coordinates), with the unit
/// normal `n = perp(p1 − p0)` (orientation arbitrary: callers orient by the crossing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    pub p0: DVec2,
    pub p1: DVec2,
    pub n: DVec2,
}

/// The boundary of a circle leaf: `|l(q)|² = r²`, an ellipse in profile coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Conic {
    pub l: DAffine2,
    pub r: f64,
}

impl Conic {
    /// `(|l(q)|² − r²) / (2r)`: zero on the boundary, about the signed distance near it
    /// for a circle, negative inside.
    pub fn value(&self, q: DVec2) -> f64 {
        let v = self.l.transform_point2(q);
        (v.length_squared() - self.r * self.r) / (2.0 * self.r)
    }

    /// The gradient of [`Conic::value`]: the outward normal at a boundary point.
    pub fn gradient(&self, q: DVec2) -> DVec2 {
        let v = self.l.transform_point2(q);
        self.l.matrix2.transpose() * v / self.r
    }
}

/// A boundary element: what the curved-ray solvers intersect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Element {
    Segment(Segment),
    Conic(Conic),
}

impl Element {
    /// An outward or inward normal of the element at `q` (a point on or near it).
    pub fn normal(&self, q: DVec2) -> DVec2 {
        match self {
            Element::Segment(s) => s.n,
            Element::Conic(c) => c.gradient(q),
        }
    }

    /// An estimate of the distance from `q` to the element.
    pub fn distance(&self, q: DVec2) -> f64 {
        match self {
            Element::Segment(s) => segment_distance(s.p0, s.p1, q),
            Element::Conic(c) => {
                let g = c.gradient(q).length();
                if g > 0.0 { c.value(q).abs() / g } else { c.r }
            }
        }
    }
}

/// A profile subtree flattened for fast queries. Build once per extrusion leaf.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedProfile {
    pub(crate) ops: Vec<Op>,
    pub(crate) leaves: Vec<LeafGeom>,
    pub(crate) elements: Vec<Element>,
    /// The box of the region (from the lowered tree).
    pub bbox: Aabb2,
    /// The largest distance of a region point from the origin (a bound).
    pub radius: f64,
}

impl PreparedProfile {
    /// Flattens the profile subtree rooted at `id`.
    pub fn new(tree: &LoweredTree, id: ProfileId) -> PreparedProfile {
        let mut p = PreparedProfile {
            ops: Vec::new(),
            leaves: Vec::new(),
            elements: Vec::new(),
            bbox: tree.profile(id).bbox,
            radius: 0.0,
        };
        let mut map = std::collections::HashMap::<u32, u32>::new();
        // Iterative post-order: (node, children pushed?).
        let mut stack = vec![(id, false)];
        while let Some((nid, expanded)) = stack.pop() {
            if map.contains_key(&nid.0) {
                continue;
            }
            if !expanded {
                stack.push((nid, true));
                for &c in tree.profile_children(nid).iter().rev() {
                    stack.push((c, false));
                }
                continue;
            }
            let node = tree.profile(nid);
            let kids = |c: &[ProfileId]| c.iter().map(|k| map[&k.0]).collect::<Vec<u32>>();
            let op = match &node.kind {
                PKind::Leaf(leaf) => {
                    let shape = match &leaf.shape {
                        Shape::Circle { r } => {
                            let c = Conic {
                                l: leaf.local_from_profile,
                                r: *r,
                            };
                            p.elements.push(Element::Conic(c));
                            LeafShape::Circle {
                                l: leaf.local_from_profile,
                                r: *r,
                            }
                        }
                        Shape::Square { size } => {
                            let h = *size * 0.5;
                            let m = &leaf.profile_from_local;
                            let c = [
                                DVec2::new(-h.x, -h.y),
                                DVec2::new(h.x, -h.y),
                                DVec2::new(h.x, h.y),
                                DVec2::new(-h.x, h.y),
                            ]
                            .map(|c| m.transform_point2(c));
                            p.push_outline(&c);
                            LeafShape::Square {
                                l: leaf.local_from_profile,
                                half: h,
                            }
                        }
                        Shape::Polygon { outlines } => {
                            let m = &leaf.profile_from_local;
                            let outlines = outlines
                                .iter()
                                .map(|o| {
                                    let pts: Vec<DVec2> =
                                        o.iter().map(|&q| m.transform_point2(q)).collect();
                                    p.push_outline(&pts);
                                    Outline {
                                        bbox: Aabb2::from_points(pts.iter().copied()),
                                        pts,
                                    }
                                })
                                .collect();
                            LeafShape::Polygon { outlines }
                        }
                    };
                    p.leaves.push(LeafGeom {
                        shape,
                        bbox: node.bbox,
                    });
                    Op::Leaf(p.leaves.len() as u32 - 1)
                }
                PKind::Union(c) => Op::Union(kids(c)),
                PKind::Intersection(c) => Op::Intersection(kids(c)),
                PKind::Difference(c) => Op::Difference(kids(c)),
            };
            p.ops.push(op);
            map.insert(nid.0, p.ops.len() as u32 - 1);
        }
        p.radius = if p.bbox.is_empty() {
            0.0
        } else {
            p.bbox
                .corners()
                .iter()
                .map(|c| c.length())
                .fold(0.0, f64::max)
        };
        p
    }

    fn push_outline(&mut self, pts: &[DVec2]) {
        for i in 0..pts.len() {
            let (p0, p1) = (pts[i], pts[(i + 1) % pts.len()]);
            let e = p1 - p0;
            if e == DVec2::ZERO {
                continue;
            }
            let n = DVec2::new(e.y, -e.x).normalize();
            self.elements.push(Element::Segment(Segment { p0, p1, n }));
        }
    }

    /// True if the region has no leaves (an empty profile).
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty() || self.bbox.is_empty()
    }

    pub(crate) fn root(&self) -> usize {
        self.ops.len() - 1
    }

    /// True if `q` (profile coordinates) is in the region.
    pub fn contains(&self, q: DVec2) -> bool {
        !self.is_empty() && self.bbox.contains(q) && self.op_contains(self.root(), q)
    }

    fn op_contains(&self, i: usize, q: DVec2) -> bool {
        match &self.ops[i] {
            Op::Leaf(l) => self.leaves[*l as usize].contains(q),
            Op::Union(c) => c.iter().any(|&k| self.op_contains(k as usize, q)),
            Op::Intersection(c) => c.iter().all(|&k| self.op_contains(k as usize, q)),
            Op::Difference(c) => {
                self.op_contains(c[0] as usize, q)
                    && !c[1..].iter().any(|&k| self.op_contains(k as usize, q))
            }
        }
    }

    /// A lower bound on the distance from `q` to the region's boundary (the boundary is
    /// part of the union of the elements).
    pub fn boundary_distance(&self, q: DVec2) -> f64 {
        self.elements
            .iter()
            .map(|e| e.distance(q))
            .fold(f64::INFINITY, f64::min)
    }
}

impl LeafGeom {
    pub(crate) fn contains(&self, q: DVec2) -> bool {
        if !self.bbox.contains(q) {
            return false;
        }
        match &self.shape {
            LeafShape::Circle { l, r } => l.transform_point2(q).length_squared() <= r * r,
            LeafShape::Square { l, half } => {
                let v = l.transform_point2(q).abs();
                v.x <= half.x && v.y <= half.y
            }
            LeafShape::Polygon { outlines } => {
                let mut inside = false;
                for o in outlines {
                    if o.bbox.contains(q) {
                        inside ^= outline_crossings_odd(&o.pts, q);
                    }
                }
                inside
            }
        }
    }
}

/// Even-odd rule for one closed outline: an odd number of edges cross the horizontal ray
/// from `q` towards +x (half-open in y, so vertices count once).
fn outline_crossings_odd(pts: &[DVec2], q: DVec2) -> bool {
    let mut odd = false;
    let mut j = pts.len() - 1;
    for i in 0..pts.len() {
        let (a, b) = (pts[j], pts[i]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if q.x < x {
                odd = !odd;
            }
        }
        j = i;
    }
    odd
}

/// Distance from `q` to the segment `[a, b]`.
pub(crate) fn segment_distance(a: DVec2, b: DVec2, q: DVec2) -> f64 {
    let e = b - a;
    let l2 = e.length_squared();
    let u = if l2 > 0.0 {
        ((q - a).dot(e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + e * u - q).length()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::csg::lowered::{PLeaf, PNode, Root};
    use crate::span::Span;

    /// A lowered tree holding only profiles, for tests. `nodes` are pushed in order; the
    /// last is the root.
    pub(crate) fn tree_of(nodes: Vec<PKind>) -> (LoweredTree, ProfileId) {
        let mut t = LoweredTree::empty();
        for kind in nodes {
            let bbox = match &kind {
                PKind::Leaf(l) => leaf_bbox(l),
                PKind::Union(c) => c
                    .iter()
                    .fold(Aabb2::EMPTY, |b, k| b.union(&t.profile(*k).bbox)),
                PKind::Intersection(c) => c.iter().skip(1).fold(t.profile(c[0]).bbox, |b, k| {
                    b.intersection(&t.profile(*k).bbox)
                }),
                PKind::Difference(c) => t.profile(c[0]).bbox,
            };
            t.profiles.push(PNode {
                kind,
                bbox,
                span: Span::default(),
            });
        }
        let id = ProfileId(t.profiles.len() as u32 - 1);
        t.root = Root::Profile(id);
        (t, id)
    }

    fn leaf_bbox(l: &PLeaf) -> Aabb2 {
        let m = &l.profile_from_local;
        match &l.shape {
            Shape::Square { size } => Aabb2::new(-*size * 0.5, *size * 0.5).transformed(m),
            Shape::Circle { r } => {
                // The ellipse's exact box.
                let c = m.translation;
                let a = m.matrix2;
                let hx = *r * (a.x_axis.x.powi(2) + a.y_axis.x.powi(2)).sqrt();
                let hy = *r * (a.x_axis.y.powi(2) + a.y_axis.y.powi(2)).sqrt();
                Aabb2::new(c - DVec2::new(hx, hy), c + DVec2::new(hx, hy))
            }
            Shape::Polygon { outlines } => {
                Aabb2::from_points(outlines.iter().flatten().map(|&p| m.transform_point2(p)))
            }
        }
    }

    pub(crate) fn leaf(shape: Shape, m: DAffine2) -> PKind {
        PKind::Leaf(PLeaf {
            shape,
            profile_from_local: m,
            local_from_profile: m.inverse(),
            mirrored: m.matrix2.determinant() < 0.0,
            color: None,
        })
    }

    pub(crate) fn polygon(pts: &[[f64; 2]]) -> Shape {
        Shape::Polygon {
            outlines: vec![pts.iter().map(|p| DVec2::from(*p)).collect()],
        }
    }

    #[test]
    fn inside_tests() {
        let (t, id) = tree_of(vec![
            leaf(
                Shape::Square {
                    size: DVec2::new(2.0, 2.0),
                },
                DAffine2::IDENTITY,
            ),
            leaf(
                Shape::Circle { r: 0.5 },
                DAffine2::from_translation(DVec2::X),
            ),
            PKind::Difference(vec![ProfileId(0), ProfileId(1)]),
        ]);
        let p = PreparedProfile::new(&t, id);
        assert!(p.contains(DVec2::new(-0.5, 0.0)));
        assert!(!p.contains(DVec2::new(0.9, 0.0)));
        assert!(!p.contains(DVec2::new(1.2, 0.0)));
        assert!(p.contains(DVec2::new(0.9, 0.9)));
        assert_eq!(p.elements.len(), 5);
        assert!((p.radius - 2f64.sqrt() * 1.0).abs() < 1e-12);
    }

    #[test]
    fn polygon_with_hole_is_even_odd() {
        let (t, id) = tree_of(vec![leaf(
            Shape::Polygon {
                outlines: vec![
                    vec![
                        DVec2::new(0.0, 0.0),
                        DVec2::new(4.0, 0.0),
                        DVec2::new(4.0, 4.0),
                        DVec2::new(0.0, 4.0),
                    ],
                    vec![
                        DVec2::new(1.0, 1.0),
                        DVec2::new(3.0, 1.0),
                        DVec2::new(3.0, 3.0),
                        DVec2::new(1.0, 3.0),
                    ],
                ],
            },
            DAffine2::IDENTITY,
        )]);
        let p = PreparedProfile::new(&t, id);
        assert!(p.contains(DVec2::new(0.5, 2.0)));
        assert!(!p.contains(DVec2::new(2.0, 2.0)));
        assert!(!p.contains(DVec2::new(5.0, 2.0)));
    }
}
