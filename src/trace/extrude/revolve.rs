//! `rotate_extrude`: the profile in the `(r, z)` half-plane revolved about z, exactly.
//!
//! Along a ray `r(t)² = x(t)² + y(t)²` is a quadratic and `z(t)` is linear, so every
//! boundary element has closed-form crossings: a profile segment sweeps a cone frustum,
//! cylinder or annulus (`r = α + β·z` squared: a quadratic; a horizontal segment is the
//! plane `z = z0`), keeping roots whose `z` (or `r`) lies on the segment; a circle leaf
//! (an ellipse or circle placed anywhere in the half-plane: a torus when it is a circle
//! off the axis) is the conic `A r² + B rz + C z² + D r + E z + F = 0`, which with
//! `r = √(r²)` isolated and squared is the quartic `(A r² + C z² + E z + F)² = (B z + D)² r²`
//! (roots by `numeric::poly_roots`, kept on the `+√` branch, polished by Newton steps on
//! the unsquared circle function). The polynomials are written about the middle of the
//! ray's range inside the bounding cylinder, so far-away origins lose no precision. A
//! partial `angle` adds the two half-planes through the axis at `φ = 0` and `φ = angle`
//! (the wedge: convex up to 180°, a union of two half-planes beyond), with their normals.
//! Pieces between crossings are classified by the exact inside test (`classify.rs`),
//! which also handles profile booleans, vertices and tangencies. Knows nothing of files,
//! the language or rendering.
//!
//! Source: J. J. van Wijk, "Ray tracing objects defined by sweeping planar cubic splines"
//! (ACM TOG 3(3), 1984), for surfaces of revolution by the squared radius along the ray.

use glam::{DVec2, DVec3};
use smallvec::SmallVec;

use super::classify::{Cand, Cands, DOMAIN_HI, DOMAIN_LO, classify, oriented};
use super::numeric::{poly_roots, quadratic_roots};
use super::prism::{FaceRule, clip_slab};
use super::profile::{Element, PreparedProfile};
use super::scaled::polish;
use super::sweep::clip_cylinder;
use crate::csg::bounds::sin_cos_degrees;
use crate::csg::lowered::LeafId;
use crate::trace::interval::{Crossing, Interval, Intervals, Ray};

/// The angular range `0 ≤ φ ≤ angle` of a revolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Wedge {
    pub angle: f64,
    pub full: bool,
    pub sin: f64,
    pub cos: f64,
    /// The faces at `φ = 0` and `φ = angle` are closed for points exactly on them
    /// ([`FaceRule`]).
    pub closed: [bool; 2],
}

impl Wedge {
    pub fn new(angle: f64, rule: &FaceRule) -> Wedge {
        let (sin, cos) = sin_cos_degrees(angle);
        let mut w = Wedge {
            angle,
            full: angle >= 360.0,
            sin,
            cos,
            closed: [true; 2],
        };
        w.closed = w.face_normals().map(|n| rule.closed(n));
        w
    }

    /// True if the direction of `(x, y)` is within the wedge.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        if self.full {
            return true;
        }
        let half = |v: f64, closed: bool| v > 0.0 || (v == 0.0 && closed);
        let first = half(y, self.closed[0]);
        let second = half(x * self.sin - y * self.cos, self.closed[1]);
        if self.angle <= 180.0 {
            first && second
        } else {
            first || second
        }
    }

    /// The outward normal of the face at `φ = 0` and of the face at `φ = angle`.
    pub fn face_normals(&self) -> [DVec3; 2] {
        [DVec3::NEG_Y, DVec3::new(-self.sin, self.cos, 0.0)]
    }
}

/// Point membership of a revolution.
pub(crate) fn revolve_contains(prof: &PreparedProfile, wedge: &Wedge, p: DVec3) -> bool {
    wedge.contains(p.x, p.y) && prof.contains(DVec2::new(p.x.hypot(p.y), p.z))
}

/// Slack beyond the ends of a segment, in units of its length.
const END_SLACK: f64 = 1e-9;

/// Appends the intervals of a revolution along the ray within the parameters `span`
/// (infinite for the whole line; an interval past an end of a finite span ends there).
pub(crate) fn revolve_intervals(
    prof: &PreparedProfile,
    wedge: &Wedge,
    ray: &Ray,
    span: (f64, f64),
    leaf: LeafId,
    out: &mut Intervals,
) {
    if prof.is_empty() {
        return;
    }
    let (o, d) = (ray.origin, ray.dir);
    let b = prof.bbox;
    let rmax = b.max.x.max(0.0);
    let size = rmax.max(b.min.y.abs()).max(b.max.y.abs()).max(b.size().y);
    let m = 1e-3 * size + 1e-300;
    let inf = f64::INFINITY;
    let Some((z0, z1)) = clip_slab(o.z, d.z, b.min.y - m, b.max.y + m, (true, true), -inf, inf)
    else {
        return;
    };
    let Some((t0, t1)) = clip_cylinder(o.truncate(), d.truncate(), rmax + m, z0, z1) else {
        return;
    };
    let (t0, t1) = (t0.max(span.0), t1.min(span.1));
    if t0 >= t1 {
        return;
    }
    let tc = 0.5 * (t0 + t1);
    let (s0, s1) = (t0 - tc, t1 - tc);
    let oc = o + d * tc;
    let point = |s: f64| oc + d * s;
    // r² = c0 + c1 s + c2 s², z = oz + dz s.
    let (oxy, dxy) = (oc.truncate(), d.truncate());
    let rq = [
        oxy.length_squared(),
        2.0 * oxy.dot(dxy),
        dxy.length_squared(),
    ];
    let r_at = |s: f64| (rq[0] + s * (rq[1] + s * rq[2])).max(0.0).sqrt();
    let (oz, dz) = (oc.z, d.z);

    let mut cands = Cands::new();
    let mut roots: SmallVec<[f64; 4]> = SmallVec::new();
    for (i, e) in prof.elements.iter().enumerate() {
        roots.clear();
        match e {
            Element::Segment(seg) => {
                let (p0, p1) = (seg.p0, seg.p1);
                let ev = p1 - p0;
                let slack = END_SLACK * ev.length();
                let (zlo, zhi) = (p0.y.min(p1.y) - slack, p0.y.max(p1.y) + slack);
                if ev.y.abs() <= 1e-12 * ev.length() {
                    // An annulus in the plane z = z0.
                    if dz != 0.0 {
                        let s = (p0.y - oz) / dz;
                        let r = r_at(s);
                        if r >= p0.x.min(p1.x) - slack && r <= p0.x.max(p1.x) + slack {
                            roots.push(s);
                        }
                    }
                } else {
                    // r = p0.r + β (z − p0.z) = g0 + g1 s.
                    let beta = ev.x / ev.y;
                    let g0 = p0.x + beta * (oz - p0.y);
                    let g1 = beta * dz;
                    let r =
                        quadratic_roots(rq[2] - g1 * g1, rq[1] - 2.0 * g0 * g1, rq[0] - g0 * g0);
                    roots.extend(r.into_iter().filter(|s| {
                        let z = oz + dz * s;
                        *s >= s0 && *s <= s1 && z >= zlo && z <= zhi
                    }));
                }
            }
            Element::Conic(cn) => {
                let (a, bt) = (cn.l.matrix2, cn.l.translation);
                let (a00, a10, a01, a11) = (a.x_axis.x, a.x_axis.y, a.y_axis.x, a.y_axis.y);
                let ca = a00 * a00 + a10 * a10;
                let cb = 2.0 * (a00 * a01 + a10 * a11);
                let cc = a01 * a01 + a11 * a11;
                let cd = 2.0 * (a00 * bt.x + a10 * bt.y);
                let ce = 2.0 * (a01 * bt.x + a11 * bt.y);
                let cf = bt.length_squared() - cn.r * cn.r;
                // G = ca r² + cc z² + ce z + cf, H = cb z + cd; P = G² − H² r².
                let g = [
                    ca * rq[0] + cc * oz * oz + ce * oz + cf,
                    ca * rq[1] + 2.0 * cc * oz * dz + ce * dz,
                    ca * rq[2] + cc * dz * dz,
                ];
                let h = [cb * oz + cd, cb * dz];
                let h2 = [h[0] * h[0], 2.0 * h[0] * h[1], h[1] * h[1]];
                let mut p = [0.0; 5];
                for i in 0..3 {
                    for j in 0..3 {
                        p[i + j] += g[i] * g[j] - h2[i] * rq[j];
                    }
                }
                poly_roots(&p, s0, s1, &mut roots);
                let f = |s: f64| {
                    let r = r_at(s);
                    let q = DVec2::new(r, oz + dz * s);
                    let dr = if r > 0.0 {
                        (rq[1] + 2.0 * rq[2] * s) / (2.0 * r)
                    } else {
                        0.0
                    };
                    (cn.value(q), cn.gradient(q).dot(DVec2::new(dr, dz)))
                };
                roots.retain(|s| {
                    let (r, z) = (r_at(*s), oz + dz * *s);
                    cn.value(DVec2::new(r, z)).abs() <= cn.value(DVec2::new(-r, z)).abs()
                });
                for r in roots.iter_mut() {
                    *r = polish(f, *r, s0, s1);
                }
            }
        }
        cands.extend(roots.iter().map(|&t| Cand { t, elem: i as u32 }));
    }
    let nel = prof.elements.len() as u32;
    if !wedge.full {
        let slack = 1e-12 * size;
        if d.y != 0.0 {
            let s = -oc.y / d.y;
            if oc.x + d.x * s >= -slack {
                cands.push(Cand { t: s, elem: nel });
            }
        }
        let n1 = DVec2::new(-wedge.sin, wedge.cos);
        let den = n1.dot(dxy);
        if den != 0.0 {
            let s = -n1.dot(oxy) / den;
            let xy = oxy + dxy * s;
            if xy.dot(DVec2::new(wedge.cos, wedge.sin)) >= -slack {
                cands.push(Cand {
                    t: s,
                    elem: nel + 1,
                });
            }
        }
    }
    let dlen = d.length();
    let eps = 1e-13 * size / dlen;
    let inside = |s: f64| revolve_contains(prof, wedge, point(s));
    let faces = wedge.face_normals();
    let end = |c: Cand, enter: bool| -> Crossing {
        let p = point(c.t);
        let n = match c.elem {
            DOMAIN_LO | DOMAIN_HI => d,
            e if e >= nel => faces[(e - nel) as usize],
            e => {
                let r = p.x.hypot(p.y);
                let n2 = prof.elements[e as usize].normal(DVec2::new(r, p.z));
                if r > 0.0 {
                    DVec3::new(n2.x * p.x / r, n2.x * p.y / r, n2.y)
                } else if n2.y != 0.0 {
                    DVec3::new(0.0, 0.0, n2.y)
                } else {
                    d
                }
            }
        };
        Crossing {
            t: c.t + tc,
            normal: oriented(n.normalize_or_zero(), d, enter),
            leaf,
        }
    };
    classify(&mut cands, s0, s1, eps, inside, |a, b| {
        out.push(Interval {
            enter: end(a, true),
            exit: end(b, false),
        })
    });
}

#[cfg(test)]
mod tests {
    use crate::csg::lowered::LeafId;
    use crate::trace::test_rng::{Rng, lowered};
    use crate::trace::{Intervals, Ray, Tracer};
    use glam::DVec3;

    /// A leaf's intervals on a segment (`leaf_intervals`, which solves the quartic on the
    /// segment's span only) against the whole line's (`intervals`, the tree being the one
    /// leaf): the same crossings to rounding, on short segments like the mesher's grid
    /// edges and on long ones, starting inside or outside, for a torus and a partial one.
    #[test]
    fn a_revolution_on_a_span_crosses_where_it_does_on_the_whole_line() {
        for src in [
            "rotate_extrude() translate([2, 0]) circle(0.5);",
            "rotate_extrude(angle = 250) translate([2, 0]) circle(0.5);",
        ] {
            let tree = lowered(src);
            let tracer = Tracer::new(&tree).unwrap();
            let mut rng = Rng(11);
            let (mut a, mut b) = (Intervals::new(), Intervals::new());
            let mut crossings = 0;
            for i in 0..20_000 {
                let o = rng.in_box(DVec3::new(-2.6, -2.6, -0.6), DVec3::new(2.6, 2.6, 0.6));
                let len = if i % 2 == 0 { 0.05 } else { 4.0 };
                let ray = Ray::new(o, rng.unit() * len);
                tracer.leaf_intervals(LeafId(0), &ray, 0.0, 1.0, &mut a);
                tracer.intervals(&ray, 0.0, 1.0, &mut b);
                assert_eq!(a.len(), b.len(), "{src}: {ray:?}");
                for (x, y) in a.iter().zip(b.iter()) {
                    for (p, q) in [(x.enter, y.enter), (x.exit, y.exit)] {
                        assert_eq!(p.is_clipped(), q.is_clipped(), "{src}: {ray:?}");
                        assert!((p.t - q.t).abs() <= 1e-9, "{src}: {ray:?} {p:?} {q:?}");
                        assert!((p.normal - q.normal).length() <= 1e-6, "{src}: {ray:?}");
                        crossings += !p.is_clipped() as u32;
                    }
                }
            }
            assert!(crossings > 5_000, "{src}: {crossings}");
        }
    }
}
