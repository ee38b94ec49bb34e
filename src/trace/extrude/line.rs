//! The intervals of a line through a profile region, exactly, in homogeneous form.
//!
//! The line is `q(t) = P(t) / w(t)` with `P(t) = a + b·t` (a 2D point) and
//! `w(t) = k0 + k1·t > 0` on the query domain `[t0, t1]`: for a prism `w ≡ 1` (the ray
//! projected to the profile plane), for a frustum `w` is the scale `k(z(t))` of the
//! cross-section, and the central projection `(x, y, z) ↦ (x, y) / k(z)` maps the ray to a
//! line all the same. Each leaf answers in closed form: a circle (an ellipse under its
//! transform) by a quadratic in `t`, a square by four half-line constraints, a polygon by
//! the even-odd rule along the line: every vertex is put on one side of the line once (a
//! vertex on the line counts as on the left), an edge crosses iff its ends are on
//! different sides, so crossings always pair up and the parity is consistent even through
//! vertices and along edges. The leaf lists are merged by the booleans (`merge.rs`).
//! Knows nothing of files, the language or rendering.
//!
//! Sources: the even-odd crossing rule (E. Haines, "Point in polygon strategies", Graphics
//! Gems IV, 1994) with vertices on the line moved off it consistently, in the spirit of
//! H. Edelsbrunner and E. P. Mücke, "Simulation of simplicity" (ACM TOG 9(1), 1990).

use std::cmp::Ordering;

use glam::DVec2;
use smallvec::SmallVec;

use super::merge::{BoolOp, Cross2, Span2, Spans, combine};
use super::numeric::quadratic_roots;
use super::profile::{LeafGeom, LeafShape, Op, PreparedProfile};

/// `q(t) = (a + b·t) / (k0 + k1·t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HLine {
    pub a: DVec2,
    pub b: DVec2,
    pub k0: f64,
    pub k1: f64,
}

impl HLine {
    pub fn w(&self, t: f64) -> f64 {
        self.k0 + self.k1 * t
    }

    pub fn point(&self, t: f64) -> DVec2 {
        (self.a + self.b * t) / self.w(t)
    }
}

/// The line in the form every leaf uses: parameter `s = t − tm` about the middle `tm` of
/// the domain, base point `qm = q(tm)`, weight `wm = w(tm)` and the constant direction
/// `d` of `q` (`dq/dt = d / w²`).
struct Frame {
    s0: f64,
    s1: f64,
    /// `P(tm)`, `b`: `P(s) = pm + b·s`.
    pm: DVec2,
    b: DVec2,
    wm: f64,
    k1: f64,
    qm: DVec2,
    d: DVec2,
    /// A polygon vertex exactly on the line counts as on its left (the line is moved a
    /// hair to the right), chosen so that a line lying along an edge is inside iff that
    /// edge's face is closed.
    zero_left: bool,
}

impl Frame {
    fn w(&self, s: f64) -> f64 {
        self.wm + self.k1 * s
    }

    /// The line coordinate `σ` (`q = qm + σ·d`) of parameter `s`.
    fn sigma(&self, s: f64) -> f64 {
        // w vanishes at an apex: σ = ±∞ there (never 0/0, as s ≠ 0 at a domain end).
        s / (self.w(s).max(0.0) * self.wm)
    }

    /// The parameter `s` of line coordinate `σ`.
    fn s_of_sigma(&self, sigma: f64) -> f64 {
        sigma * self.wm * self.wm / (1.0 - sigma * self.wm * self.k1)
    }

    /// Orients a 2D normal outward for a crossing that enters (`enter`) or leaves.
    fn orient(&self, n: DVec2, enter: bool) -> DVec2 {
        let along = n.dot(self.d);
        if (enter && along > 0.0) || (!enter && along < 0.0) {
            -n
        } else {
            n
        }
    }
}

impl PreparedProfile {
    /// The spans of `line` inside the region within `[t0, t1]` (finite, `w > 0` inside
    /// it; `w` may vanish at an end). Ends of the domain have zero normals. `closed(n, q)`
    /// tells whether the face of a boundary line with outward normal `n` through `q` is
    /// closed: a line lying exactly on it is then inside.
    pub(crate) fn line_spans(
        &self,
        line: &HLine,
        t0: f64,
        t1: f64,
        closed: &dyn Fn(DVec2, DVec2) -> bool,
    ) -> Spans {
        let mut out = Spans::new();
        if self.is_empty() || t0.partial_cmp(&t1) != Some(Ordering::Less) {
            return out;
        }
        let tm = 0.5 * (t0 + t1);
        let wm = line.w(tm);
        let pm = line.a + line.b * tm;
        let d = line.b * line.k0 - line.a * line.k1;
        let qm = pm / wm;
        let f = Frame {
            s0: t0 - tm,
            s1: t1 - tm,
            pm,
            b: line.b,
            wm,
            k1: line.k1,
            qm,
            d,
            zero_left: d != DVec2::ZERO && closed(d.perp(), qm),
        };
        if f.d == DVec2::ZERO {
            // The line is a point (a ray along z, or through the apex of a cone).
            if self.contains(f.qm) {
                out.push(Span2 {
                    enter: Cross2::domain(t0),
                    exit: Cross2::domain(t1),
                });
            }
            return out;
        }
        let mut spans = self.op_spans(self.root(), &f, closed);
        for s in spans.iter_mut() {
            for c in [&mut s.enter, &mut s.exit] {
                c.t = if c.n == DVec2::ZERO {
                    if c.t <= f.s0 { t0 } else { t1 }
                } else {
                    (c.t + tm).clamp(t0, t1)
                };
            }
        }
        spans.retain(|s| s.enter.t < s.exit.t);
        spans
    }

    fn op_spans(&self, i: usize, f: &Frame, closed: &dyn Fn(DVec2, DVec2) -> bool) -> Spans {
        let fold = |c: &[u32], op: BoolOp| {
            let mut acc = self.op_spans(c[0] as usize, f, closed);
            for &k in &c[1..] {
                if acc.is_empty() && op != BoolOp::Union {
                    break;
                }
                acc = combine(&acc, &self.op_spans(k as usize, f, closed), op);
            }
            acc
        };
        match &self.ops[i] {
            Op::Leaf(l) => leaf_spans(&self.leaves[*l as usize], f, closed),
            Op::Union(c) => fold(c, BoolOp::Union),
            Op::Intersection(c) => fold(c, BoolOp::Intersection),
            Op::Difference(c) => fold(c, BoolOp::Difference),
        }
    }
}

/// Signed side of `v` relative to the line through `qm` along `d`.
fn side(f: &Frame, v: DVec2) -> f64 {
    f.d.perp_dot(v - f.qm)
}

/// The spans of one leaf, parameter `s` (domain ends keep `s0`/`s1` and a zero normal).
fn leaf_spans(leaf: &LeafGeom, f: &Frame, closed: &dyn Fn(DVec2, DVec2) -> bool) -> Spans {
    let mut out = Spans::new();
    // Cull by the leaf's box: all corners strictly on one side.
    let c = leaf.bbox.corners().map(|c| side(f, c));
    if c.iter().all(|&x| x > 0.0) || c.iter().all(|&x| x < 0.0) {
        return out;
    }
    match &leaf.shape {
        LeafShape::Circle { l, r } => {
            // Local point times w: λ(s) = α + β·s; inside iff |λ|² ≤ r² w².
            let m = l.matrix2;
            let alpha = m * f.pm + l.translation * f.wm;
            let beta = m * f.b + l.translation * f.k1;
            let r2 = r * r;
            let qa = beta.length_squared() - r2 * f.k1 * f.k1;
            let qb = 2.0 * (alpha.dot(beta) - r2 * f.wm * f.k1);
            let qc = alpha.length_squared() - r2 * f.wm * f.wm;
            let mut roots = quadratic_roots(qa, qb, qc);
            roots.retain(|s| *s > f.s0 && *s < f.s1);
            let value = |s: f64| qa * s * s + qb * s + qc;
            let normal = |s: f64| m.transpose() * (alpha + beta * s);
            let mut bounds: SmallVec<[f64; 4]> = SmallVec::new();
            bounds.push(f.s0);
            bounds.extend(roots.iter().copied());
            bounds.push(f.s1);
            for w in bounds.windows(2) {
                let (lo, hi) = (w[0], w[1]);
                if lo >= hi || value(0.5 * (lo + hi)) > 0.0 {
                    continue;
                }
                let end = |s: f64, enter: bool| {
                    if s == f.s0 || s == f.s1 {
                        Cross2::domain(s)
                    } else {
                        Cross2 {
                            t: s,
                            n: f.orient(normal(s), enter),
                        }
                    }
                };
                let enter = end(lo, true);
                match out.last_mut() {
                    // A tangent double root inside: keep one span.
                    Some(last) if last.exit.t == lo => last.exit = end(hi, false),
                    _ => out.push(Span2 {
                        enter,
                        exit: end(hi, false),
                    }),
                }
            }
        }
        LeafShape::Square { l, half } => {
            let m = l.matrix2;
            let alpha = m * f.pm + l.translation * f.wm;
            let beta = m * f.b + l.translation * f.k1;
            let mt = m.transpose();
            let mut lo = Cross2::domain(f.s0);
            let mut hi = Cross2::domain(f.s1);
            // Constraints ±λ_i − h_i w ≤ 0, each λ0 + μ·s ≤ 0, with local normal ±e_i.
            for axis in 0..2 {
                for sign in [1.0, -1.0] {
                    let lam = sign * alpha[axis] - half[axis] * f.wm;
                    let mu = sign * beta[axis] - half[axis] * f.k1;
                    let mut e = DVec2::ZERO;
                    e[axis] = sign;
                    let n = mt * e;
                    if mu == 0.0 {
                        if lam > 0.0 || (lam == 0.0 && !closed(n, f.qm)) {
                            return out;
                        }
                    } else {
                        let s = -lam / mu;
                        if mu > 0.0 {
                            if s < hi.t {
                                hi = Cross2 { t: s, n };
                            }
                        } else if s > lo.t {
                            lo = Cross2 { t: s, n };
                        }
                    }
                }
            }
            if lo.t < hi.t {
                out.push(Span2 {
                    enter: lo,
                    exit: hi,
                });
            }
        }
        LeafShape::Polygon { outlines } => {
            let d2 = f.d.length_squared();
            let sigma0 = f.sigma(f.s0);
            let sigma1 = f.sigma(f.s1);
            let mut inside = false;
            let mut hits: SmallVec<[(f64, DVec2); 16]> = SmallVec::new();
            for o in outlines {
                let c = o.bbox.corners().map(|c| side(f, c));
                if c.iter().all(|&x| x > 0.0) || c.iter().all(|&x| x < 0.0) {
                    continue;
                }
                let n = o.pts.len();
                let left = |s: f64| s > 0.0 || (s == 0.0 && f.zero_left);
                let mut sp = side(f, o.pts[n - 1]);
                for i in 0..n {
                    let (p0, p1) = (o.pts[(i + n - 1) % n], o.pts[i]);
                    let sc = side(f, p1);
                    if left(sp) != left(sc) {
                        let u = sp / (sp - sc);
                        let e = p1 - p0;
                        let x = p0 + e * u;
                        let sigma = (x - f.qm).dot(f.d) / d2;
                        if sigma < sigma0 {
                            inside = !inside;
                        } else if sigma <= sigma1 {
                            hits.push((sigma, DVec2::new(e.y, -e.x)));
                        }
                    }
                    sp = sc;
                }
            }
            hits.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            let mut start = Cross2::domain(f.s0);
            for (sigma, n) in hits {
                let s = f.s_of_sigma(sigma).clamp(f.s0, f.s1);
                let c = Cross2 {
                    t: s,
                    n: f.orient(n, !inside),
                };
                if inside {
                    if start.t < c.t {
                        out.push(Span2 {
                            enter: start,
                            exit: c,
                        });
                    }
                } else {
                    start = c;
                }
                inside = !inside;
            }
            if inside && start.t < f.s1 {
                out.push(Span2 {
                    enter: start,
                    exit: Cross2::domain(f.s1),
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::profile::tests::{leaf, polygon, tree_of};
    use super::*;
    use crate::csg::lowered::{PKind, ProfileId, Shape};
    use glam::DAffine2;

    /// Faces with a lexicographically negative normal are closed.
    const CLOSED: fn(DVec2, DVec2) -> bool = |n, _| n.x < 0.0 || (n.x == 0.0 && n.y < 0.0);

    fn ts(s: &Spans) -> Vec<(f64, f64)> {
        s.iter().map(|s| (s.enter.t, s.exit.t)).collect()
    }

    fn flat(a: [f64; 2], b: [f64; 2]) -> HLine {
        HLine {
            a: a.into(),
            b: b.into(),
            k0: 1.0,
            k1: 0.0,
        }
    }

    #[test]
    fn circle_square_polygon_chords() {
        let (t, id) = tree_of(vec![leaf(Shape::Circle { r: 1.0 }, DAffine2::IDENTITY)]);
        let p = PreparedProfile::new(&t, id);
        let s = p.line_spans(&flat([-5.0, 0.5], [1.0, 0.0]), -10.0, 10.0, &CLOSED);
        let h = 0.75f64.sqrt();
        assert_eq!(s.len(), 1);
        assert!((s[0].enter.t - (5.0 - h)).abs() < 1e-12);
        assert!((s[0].exit.t - (5.0 + h)).abs() < 1e-12);
        assert!(s[0].enter.n.x < 0.0 && s[0].exit.n.x > 0.0);

        let (t, id) = tree_of(vec![leaf(
            polygon(&[
                [0.0, 0.0],
                [3.0, 0.0],
                [3.0, 1.0],
                [1.0, 1.0],
                [1.0, 2.0],
                [0.0, 2.0],
            ]),
            DAffine2::IDENTITY,
        )]);
        let p = PreparedProfile::new(&t, id);
        // Through the vertex (1, 1) diagonally, and along the edge y = 1.
        let s = p.line_spans(&flat([0.0, 0.0], [1.0, 1.0]), -5.0, 5.0, &CLOSED);
        assert_eq!(ts(&s), vec![(0.0, 1.0)]);
        let s = p.line_spans(&flat([-1.0, 0.5], [1.0, 0.0]), -5.0, 5.0, &CLOSED);
        assert_eq!(ts(&s), vec![(1.0, 4.0)]);
        assert_eq!(s[0].exit.n, DVec2::new(1.0, 0.0));
        let s = p.line_spans(&flat([0.5, -1.0], [0.0, 1.0]), -5.0, 5.0, &CLOSED);
        assert_eq!(ts(&s), vec![(1.0, 3.0)]);
    }

    #[test]
    fn booleans_and_domain_ends() {
        let (t, id) = tree_of(vec![
            leaf(
                Shape::Square {
                    size: DVec2::new(4.0, 4.0),
                },
                DAffine2::IDENTITY,
            ),
            leaf(Shape::Circle { r: 1.0 }, DAffine2::IDENTITY),
            PKind::Difference(vec![ProfileId(0), ProfileId(1)]),
        ]);
        let p = PreparedProfile::new(&t, id);
        let s = p.line_spans(&flat([-3.0, 0.0], [1.0, 0.0]), 0.0, 6.0, &CLOSED);
        assert_eq!(ts(&s), vec![(1.0, 2.0), (4.0, 5.0)]);
        assert_eq!(s[0].exit.n, DVec2::new(1.0, 0.0));
        assert_eq!(s[1].enter.n, DVec2::new(-1.0, 0.0));
        // Domain cut inside: zero normal at the cut.
        let s = p.line_spans(&flat([-3.0, 0.0], [1.0, 0.0]), 1.5, 4.5, &CLOSED);
        assert_eq!(ts(&s), vec![(1.5, 2.0), (4.0, 4.5)]);
        assert_eq!(s[0].enter.n, DVec2::ZERO);
    }

    #[test]
    fn homogeneous_line_is_a_central_projection() {
        // q(t) = (a + b t) / (1 − t/2) for t ∈ [0, 1]: through the square [-1,1]².
        let (t, id) = tree_of(vec![leaf(
            Shape::Square {
                size: DVec2::new(2.0, 2.0),
            },
            DAffine2::IDENTITY,
        )]);
        let p = PreparedProfile::new(&t, id);
        let line = HLine {
            a: DVec2::new(-2.0, 0.0),
            b: DVec2::new(3.0, 0.2),
            k0: 1.0,
            k1: -0.5,
        };
        let s = p.line_spans(&line, 0.0, 1.0, &CLOSED);
        assert_eq!(s.len(), 1);
        for c in [s[0].enter, s[0].exit] {
            let q = line.point(c.t);
            assert!((q.x.abs() - 1.0).abs() < 1e-12, "{q}");
        }
        // The polygon form of the same square agrees.
        let (t, id) = tree_of(vec![leaf(
            polygon(&[[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]),
            DAffine2::IDENTITY,
        )]);
        let q = PreparedProfile::new(&t, id).line_spans(&line, 0.0, 1.0, &CLOSED);
        assert!((q[0].enter.t - s[0].enter.t).abs() < 1e-12);
        assert!((q[0].exit.t - s[0].exit.t).abs() < 1e-12);
    }
}
