//! Signed distance of 2D profiles (negative inside), in the profile plane.
//!
//! Leaves are exact, whatever their 2D transform: a circle under a similarity is a circle;
//! under any other affine map it is an ellipse, measured exactly by Eberly's robust
//! bisection ("Distance from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid",
//! 2013); a square under a map with orthogonal columns is a rectangle (Quilez's box
//! distance), under any other map a parallelogram, measured as a polygon; a polygon is
//! measured to its nearest edge, with the sign from the even-odd rule (a crossing count),
//! so holes and self-overlaps follow OpenSCAD's fill rule. Booleans are min (union), max
//! (intersection) and `max(a, −b, …)` (difference): exact sign, a lower bound on the true
//! distance, 1-Lipschitz.
//!
//! Two extra queries serve the extrusions:
//! * [`Profile::distance_mapped`]: the distance to the profile mapped by a linear map `m`
//!   (every leaf stays exact: the map is composed into the leaf before measuring). A
//!   scaled or twisted `linear_extrude` slices are the profile under such maps.
//! * `skip_axis`: for a `rotate_extrude` profile, the edges lying on the axis `x = 0` are
//!   not surface (they sweep a line inside the solid); leaving them out of the nearest
//!   edge search makes the revolved distance exact inside as well (the sign still counts
//!   them). Squares that touch the axis are measured as polygons for this.
//!
//! Nothing here knows about files, the language, ray tracing or rendering.

use glam::{DMat2, DVec2};

use super::code::{self, Op, TNode};
use crate::csg::lowered::{LoweredTree, PKind, PLeaf, ProfileId, Shape};

/// A prepared 2D profile: its leaves in profile coordinates and its min/max code.
#[derive(Debug, Clone)]
pub struct Profile {
    leaves: Vec<Leaf2>,
    code: Vec<Op>,
    /// An upper bound of `|q|` over the boundaries of all the leaves (from their boxes).
    pub(crate) radius: f64,
}

#[derive(Debug, Clone)]
enum Leaf2 {
    /// The image of the unit disc under `from_disc` plus `center`; `a ≥ b` its semi-axes
    /// along `axis` and its perpendicular.
    Round {
        center: DVec2,
        from_disc: DMat2,
        axis: DVec2,
        a: f64,
        b: f64,
    },
    /// A rectangle: half sizes along `axis` and its perpendicular.
    Rect {
        center: DVec2,
        axis: DVec2,
        half: DVec2,
    },
    Poly {
        edges: Vec<Edge>,
    },
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    a: DVec2,
    b: DVec2,
    /// Both ends on the axis `x = 0` (only marked for revolution profiles).
    axis: bool,
}

impl Profile {
    /// Prepares the 2D subtree `root`. With `revolve`, edges on the axis `x = 0` are marked
    /// (see the module docs).
    pub fn new(tree: &LoweredTree, root: ProfileId, revolve: bool) -> Profile {
        let order = code::post_order(
            root.0,
            |i| {
                tree.profile_children(ProfileId(i))
                    .iter()
                    .map(|c| c.0)
                    .collect()
            },
            tree.profiles.len(),
        );
        let tol = 1e-12 * tree.profile(root).bbox.magnitude();
        let mut index = vec![u32::MAX; tree.profiles.len()];
        let mut nodes = Vec::new();
        let mut leaves = Vec::new();
        // Every leaf's boundary counts for the radius, a subtracted one's too.
        let mut radius: f64 = 0.0;
        for id in order {
            let n = tree.profile(ProfileId(id));
            let map = |c: &[ProfileId]| c.iter().map(|c| index[c.0 as usize]).collect();
            let node = match &n.kind {
                PKind::Leaf(l) => {
                    radius = n
                        .bbox
                        .corners()
                        .iter()
                        .fold(radius, |r, c| r.max(c.length()));
                    // Axis edges are marked only on leaves that lie at x ≥ 0: there the
                    // leaf and its mirror image meet along them (module docs).
                    let revolve = revolve && n.bbox.min.x >= -tol;
                    leaves.push(Leaf2::new(l, revolve, tol));
                    TNode::Leaf(leaves.len() as u32 - 1)
                }
                PKind::Union(c) => TNode::Min(map(c)),
                PKind::Intersection(c) => TNode::Max(map(c)),
                PKind::Difference(c) => TNode::difference(
                    &mut nodes,
                    index[c[0].0 as usize],
                    c[1..].iter().map(|s| index[s.0 as usize]),
                ),
            };
            nodes.push(node);
            index[id as usize] = nodes.len() as u32 - 1;
        }
        let code = code::compile(&nodes, index[root.0 as usize]).code;
        Profile {
            leaves,
            code,
            radius,
        }
    }

    /// True for a single 2D primitive (no booleans): its distance is exact.
    pub fn is_leaf(&self) -> bool {
        self.leaves.len() == 1
    }

    /// Signed distance to the profile at `q` (a bound for 2D booleans, exact for a leaf).
    pub fn distance(&self, q: DVec2, skip_axis: bool) -> f64 {
        code::run(&self.code, |i| {
            self.leaves[i as usize].distance(q, skip_axis)
        })
        .unwrap_or(f64::INFINITY)
    }

    /// Signed distance at `q` to the profile mapped by `m` (each leaf exact; `m` may be
    /// singular: the image is then a segment or a point, measured as such).
    pub fn distance_mapped(&self, m: &DMat2, q: DVec2) -> f64 {
        code::run(&self.code, |i| {
            self.leaves[i as usize].distance_mapped(m, q)
        })
        .unwrap_or(f64::INFINITY)
    }
}

impl Leaf2 {
    fn new(l: &PLeaf, revolve: bool, tol: f64) -> Leaf2 {
        let w = l.profile_from_local;
        let m = w.matrix2;
        match &l.shape {
            Shape::Circle { r } => round(w.translation, m * *r),
            Shape::Square { size } => {
                let (c0, c1) = (m.x_axis, m.y_axis);
                let h = *size * 0.5;
                let corners = [
                    w.transform_point2(DVec2::new(-h.x, -h.y)),
                    w.transform_point2(DVec2::new(h.x, -h.y)),
                    w.transform_point2(DVec2::new(h.x, h.y)),
                    w.transform_point2(DVec2::new(-h.x, h.y)),
                ];
                let on_axis = revolve
                    && (0..4)
                        .any(|i| corners[i].x.abs() <= tol && corners[(i + 1) % 4].x.abs() <= tol);
                let orthogonal = c0.dot(c1).abs() <= 1e-12 * c0.length() * c1.length();
                if orthogonal && !on_axis && c0.length() > 0.0 {
                    Leaf2::Rect {
                        center: w.translation,
                        axis: c0.normalize(),
                        half: DVec2::new(c0.length() * h.x, c1.length() * h.y),
                    }
                } else {
                    Leaf2::Poly {
                        edges: outline_edges(&corners, revolve, tol),
                    }
                }
            }
            Shape::Polygon { outlines } => {
                let mut edges = Vec::new();
                for o in outlines {
                    let pts: Vec<DVec2> = o.iter().map(|p| w.transform_point2(*p)).collect();
                    edges.extend(outline_edges(&pts, revolve, tol));
                }
                Leaf2::Poly { edges }
            }
        }
    }

    fn distance(&self, q: DVec2, skip_axis: bool) -> f64 {
        match self {
            Leaf2::Round {
                center, axis, a, b, ..
            } => {
                let d = q - *center;
                if a == b {
                    d.length() - a
                } else {
                    ellipse(DVec2::new(d.dot(*axis), d.perp_dot(*axis).abs()), *a, *b)
                }
            }
            Leaf2::Rect { center, axis, half } => {
                let d = q - *center;
                let local = DVec2::new(d.dot(*axis), d.perp_dot(*axis));
                rect(local, *half)
            }
            Leaf2::Poly { edges } => polygon(edges.iter().copied(), q, skip_axis),
        }
    }

    fn distance_mapped(&self, m: &DMat2, q: DVec2) -> f64 {
        match self {
            Leaf2::Round {
                center, from_disc, ..
            } => match round(*m * *center, *m * *from_disc) {
                l @ Leaf2::Round { .. } => l.distance(q, false),
                _ => unreachable!("round() makes a Round"),
            },
            Leaf2::Rect { center, axis, half } => {
                let (u, v) = (*axis * half.x, axis.perp() * half.y);
                let c = [
                    *center - u - v,
                    *center + u - v,
                    *center + u + v,
                    *center - u + v,
                ]
                .map(|p| *m * p);
                polygon(
                    (0..4).map(|i| Edge {
                        a: c[i],
                        b: c[(i + 1) % 4],
                        axis: false,
                    }),
                    q,
                    false,
                )
            }
            Leaf2::Poly { edges } => polygon(
                edges.iter().map(|e| Edge {
                    a: *m * e.a,
                    b: *m * e.b,
                    axis: false,
                }),
                q,
                false,
            ),
        }
    }
}

/// The image of the unit disc under `m` about `center`, with its axes from the closed-form
/// 2×2 singular value decomposition `m = R(φ)·diag(σ1, σ2)·R(θ)`.
fn round(center: DVec2, m: DMat2) -> Leaf2 {
    let (s1, s2, phi) = svd2(m);
    let axis = DVec2::new(phi.cos(), phi.sin());
    let (a, b) = if s1 - s2 <= 1e-12 * s1 {
        let r = 0.5 * (s1 + s2);
        (r, r)
    } else {
        (s1, s2)
    };
    Leaf2::Round {
        center,
        from_disc: m,
        axis,
        a,
        b,
    }
}

/// Singular values `σ1 ≥ σ2 ≥ 0` of a 2×2 matrix and the angle of its first left
/// singular vector.
pub(crate) fn svd2(m: DMat2) -> (f64, f64, f64) {
    let (m00, m10, m01, m11) = (m.x_axis.x, m.x_axis.y, m.y_axis.x, m.y_axis.y);
    let e = 0.5 * (m00 + m11);
    let f = 0.5 * (m00 - m11);
    let g = 0.5 * (m10 + m01);
    let h = 0.5 * (m10 - m01);
    let q = e.hypot(h);
    let r = f.hypot(g);
    let a1 = g.atan2(f);
    let a2 = h.atan2(e);
    (q + r, (q - r).abs(), 0.5 * (a2 + a1))
}

fn outline_edges(pts: &[DVec2], revolve: bool, tol: f64) -> Vec<Edge> {
    (0..pts.len())
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            Edge {
                a,
                b,
                axis: revolve && a.x.abs() <= tol && b.x.abs() <= tol,
            }
        })
        .collect()
}

/// Squared distance from `q` to the segment `[a, b]`.
#[inline]
pub(crate) fn segment_dist2(q: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let aq = q - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        (aq.dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (aq - ab * t).length_squared()
}

/// Even-odd polygon distance: nearest edge, sign by crossing parity (a ray towards +x).
fn polygon(edges: impl Iterator<Item = Edge>, q: DVec2, skip_axis: bool) -> f64 {
    let mut d2 = f64::INFINITY;
    let mut inside = false;
    for e in edges {
        if (e.a.y > q.y) != (e.b.y > q.y) {
            let x = e.a.x + (q.y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y);
            if q.x < x {
                inside = !inside;
            }
        }
        if !(skip_axis && e.axis) {
            d2 = d2.min(segment_dist2(q, e.a, e.b));
        }
    }
    let d = d2.sqrt();
    if inside { -d } else { d }
}

/// Quilez's exact rectangle distance, half sizes `h`, centred.
#[inline]
pub(crate) fn rect(p: DVec2, h: DVec2) -> f64 {
    let q = p.abs() - h;
    q.max(DVec2::ZERO).length() + q.x.max(q.y).min(0.0)
}

/// Signed distance to the ellipse with semi-axes `a ≥ b ≥ 0` along x and y, at a point of
/// the first quadrant (Eberly's robust bisection; a segment when `b = 0`).
pub(crate) fn ellipse(p: DVec2, a: f64, b: f64) -> f64 {
    let (y0, y1) = (p.x.abs(), p.y.abs());
    if b <= 1e-15 * a || a == 0.0 {
        // Degenerate: the segment [−a, a] × {0} (a point when a = 0); no interior.
        return DVec2::new((y0 - a).max(0.0), y1).length();
    }
    let inside = (y0 / a).powi(2) + (y1 / b).powi(2) < 1.0;
    let d = if y1 > 0.0 {
        if y0 > 0.0 {
            let z0 = y0 / a;
            let z1 = y1 / b;
            let g = z0 * z0 + z1 * z1 - 1.0;
            if g == 0.0 {
                0.0
            } else {
                let r0 = (a / b) * (a / b);
                let s = ellipse_root(r0, z0, z1, g);
                let x0 = r0 * y0 / (s + r0);
                let x1 = y1 / (s + 1.0);
                DVec2::new(x0 - y0, x1 - y1).length()
            }
        } else {
            (y1 - b).abs()
        }
    } else {
        let numer = a * y0;
        let denom = a * a - b * b;
        if numer < denom {
            let xd = numer / denom;
            let x0 = a * xd;
            let x1 = b * (1.0 - xd * xd).max(0.0).sqrt();
            DVec2::new(x0 - y0, x1).length()
        } else {
            (y0 - a).abs()
        }
    };
    if inside { -d } else { d }
}

fn ellipse_root(r0: f64, z0: f64, z1: f64, mut g: f64) -> f64 {
    let n0 = r0 * z0;
    let mut s0 = z1 - 1.0;
    let mut s1 = if g < 0.0 { 0.0 } else { n0.hypot(z1) - 1.0 };
    let mut s = 0.0;
    for _ in 0..1100 {
        s = 0.5 * (s0 + s1);
        if s == s0 || s == s1 {
            break;
        }
        let ratio0 = n0 / (s + r0);
        let ratio1 = z1 / (s + 1.0);
        g = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
        if g > 0.0 {
            s0 = s;
        } else if g < 0.0 {
            s1 = s;
        } else {
            break;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svd_reconstructs() {
        let m = DMat2::from_cols(DVec2::new(2.0, 0.5), DVec2::new(-0.3, 1.2));
        let (s1, s2, phi) = svd2(m);
        // Singular values from the eigenvalues of mᵀm.
        let t = m.transpose() * m;
        let tr = t.x_axis.x + t.y_axis.y;
        let det = t.determinant();
        let disc = (tr * tr / 4.0 - det).sqrt();
        assert!((s1 * s1 - (tr / 2.0 + disc)).abs() < 1e-12);
        assert!((s2 * s2 - (tr / 2.0 - disc)).abs() < 1e-12);
        // The first left singular vector is the direction m stretches most.
        let u = DVec2::new(phi.cos(), phi.sin());
        assert!(((m.transpose() * u).length() - s1).abs() < 1e-12);
    }

    #[test]
    fn ellipse_distances() {
        let (a, b) = (3.0, 1.0);
        assert!((ellipse(DVec2::new(5.0, 0.0), a, b) - 2.0).abs() < 1e-14);
        assert!((ellipse(DVec2::new(0.0, 4.0), a, b) - 3.0).abs() < 1e-14);
        assert!((ellipse(DVec2::new(0.0, 0.0), a, b) + 1.0).abs() < 1e-14);
        assert!((ellipse(DVec2::new(0.0, 0.25), a, b) + 0.75).abs() < 1e-14);
        // A point off the surface along the normal at (a cos t, b sin t).
        for k in 1..8 {
            let t = k as f64 * 0.19;
            let s = DVec2::new(a * t.cos(), b * t.sin());
            let n = DVec2::new(b * t.cos(), a * t.sin()).normalize();
            for h in [0.3, -0.2] {
                let d = ellipse(s + n * h, a, b);
                assert!((d - h).abs() < 1e-12, "t {t} h {h}: {d}");
            }
        }
        // Degenerate: a segment, and a point.
        assert!((ellipse(DVec2::new(4.0, 1.0), 3.0, 0.0) - 2f64.sqrt()).abs() < 1e-14);
        assert!((ellipse(DVec2::new(3.0, 4.0), 0.0, 0.0) - 5.0).abs() < 1e-14);
    }

    #[test]
    fn polygon_even_odd_with_hole() {
        let sq = |h: f64| {
            vec![
                DVec2::new(-h, -h),
                DVec2::new(h, -h),
                DVec2::new(h, h),
                DVec2::new(-h, h),
            ]
        };
        let mut edges = outline_edges(&sq(2.0), false, 0.0);
        edges.extend(outline_edges(&sq(1.0), false, 0.0));
        let d = |x, y| polygon(edges.iter().copied(), DVec2::new(x, y), false);
        assert!((d(0.0, 0.0) - 1.0).abs() < 1e-15); // in the hole
        assert!((d(1.5, 0.0) + 0.5).abs() < 1e-15); // in the ring
        assert!((d(3.0, 3.0) - 2f64.sqrt()).abs() < 1e-15);
    }
}
