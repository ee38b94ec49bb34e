//! Candidate crossings of a twisted `linear_extrude`, by certified root isolation.
//!
//! With twist the back-mapped curve `Q(s)` (`sweep.rs`) is not algebraic, so for each
//! boundary element the function `g(s) = g_e(Q(s))` (signed offset from a segment's line,
//! or the circle function) is isolated on the ray's parameter range by interval
//! subdivision with a Taylor bound: on `[a, b]` with midpoint `m` and width `Δ`,
//! `|g(s) − g(m)| ≤ |g'(m)|·Δ/2 + M·Δ²/8` where `M ≥ |g''|` on `[a, b]` comes from bounds
//! on `|Q'|` and `|Q''|` (`RayMap::bounds`). A piece is discarded when that proves `g ≠ 0`
//! (or, for a segment, that the profile point stays beyond an end), it brackets exactly
//! one root when `|g'(m)| > M·Δ/2` proves `g` monotone and the ends differ in sign (then
//! safeguarded Newton refines it to a few ulps), and otherwise it is split, down to a
//! minimum width; there a sign change is a root (bisection) and no sign change is a touch.
//! So every transversal crossing is found, to full precision; two crossings closer than
//! the minimum width may be lost (a tangency, a sliver thinner than the tolerance). A
//! budget of pieces per element bounds the work on rays that run inside a surface.
//! Knows nothing of files, the language or rendering.
//!
//! Source: D. Kalra and A. H. Barr, "Guaranteed ray intersections with implicit surfaces"
//! (SIGGRAPH 1989): Lipschitz bounds on the function and its derivative along the ray
//! isolate every root; here the bound is on the second derivative (Taylor).

use glam::DVec2;
use smallvec::SmallVec;

use super::classify::{Cand, Cands};
use super::numeric::refine_bracket;
use super::profile::{Element, PreparedProfile};
use super::sweep::RayMap;

/// Pieces examined per element and ray at most.
pub const BUDGET: usize = 4096;

/// Slack beyond the ends of a segment, in units of its length.
const END_SLACK: f64 = 1e-9;

/// What one evaluation of an element along the ray gives.
struct Eval {
    g: f64,
    g1: f64,
    /// For a segment: the profile point's position along it, and its rate.
    u: f64,
    u1: f64,
}

fn eval(e: &Element, map: &RayMap, s: f64) -> Eval {
    let (q, q1) = map.q(s);
    match e {
        Element::Segment(seg) => {
            let ev = seg.p1 - seg.p0;
            let l2 = ev.length_squared();
            Eval {
                g: seg.n.dot(q - seg.p0),
                g1: seg.n.dot(q1),
                u: (q - seg.p0).dot(ev) / l2,
                u1: q1.dot(ev) / l2,
            }
        }
        Element::Conic(c) => Eval {
            g: c.value(q),
            g1: c.gradient(q).dot(q1),
            u: 0.5,
            u1: 0.0,
        },
    }
}

/// Frobenius norm (a bound on the spectral norm).
fn norm2(m: glam::DMat2) -> f64 {
    (m.x_axis.length_squared() + m.y_axis.length_squared()).sqrt()
}

/// Bounds on `|g''|` and `|u''|` over `[a, b]` given `m`'s evaluation point.
fn second_bounds(e: &Element, map: &RayMap, a: f64, b: f64, qm: DVec2) -> (f64, f64) {
    let (q1, q2) = map.bounds(a, b);
    match e {
        Element::Segment(seg) => (q2, q2 / (seg.p1 - seg.p0).length()),
        Element::Conic(c) => {
            let an = norm2(c.l.matrix2);
            let vmax = c.l.transform_point2(qm).length() + an * q1 * (b - a) * 0.5;
            ((an * an * q1 * q1 + vmax * an * q2) / c.r, 0.0)
        }
    }
}

/// Appends the candidates of every element in `[s0, s1]`.
pub(crate) fn candidates(
    prof: &PreparedProfile,
    map: &RayMap,
    s0: f64,
    s1: f64,
    min_width: f64,
    out: &mut Cands,
) {
    let mut stack: SmallVec<[(f64, f64); 64]> = SmallVec::new();
    for (i, e) in prof.elements.iter().enumerate() {
        stack.clear();
        stack.push((s0, s1));
        let mut budget = BUDGET;
        while let Some((a, b)) = stack.pop() {
            let w = b - a;
            let m = 0.5 * (a + b);
            let em = eval(e, map, m);
            let (gm2, um2) = second_bounds(e, map, a, b, map.q(m).0);
            let reach = |v1: f64, m2: f64| v1.abs() * w * 0.5 + m2 * w * w * 0.125;
            if gm2.is_finite() {
                if em.g.abs() > reach(em.g1, gm2) {
                    continue;
                }
                let ur = reach(em.u1, um2);
                if em.u - ur > 1.0 + END_SLACK || em.u + ur < -END_SLACK {
                    continue;
                }
            }
            let monotone = gm2.is_finite() && em.g1.abs() > gm2 * w * 0.5;
            if monotone || w <= min_width || budget == 0 {
                let (ga, gb) = (eval(e, map, a).g, eval(e, map, b).g);
                if ga == 0.0 {
                    out.push(Cand {
                        t: a,
                        elem: i as u32,
                    });
                } else if gb == 0.0 {
                    out.push(Cand {
                        t: b,
                        elem: i as u32,
                    });
                } else if (ga < 0.0) != (gb < 0.0) {
                    let f = |s: f64| {
                        let v = eval(e, map, s);
                        (v.g, v.g1)
                    };
                    let t = refine_bracket(f, a, b, ga);
                    let u = eval(e, map, t).u;
                    if (-END_SLACK..=1.0 + END_SLACK).contains(&u) {
                        out.push(Cand { t, elem: i as u32 });
                    }
                }
                continue;
            }
            budget -= 1;
            // Right half first on the stack: the left is examined first.
            stack.push((m, b));
            stack.push((a, m));
        }
    }
}
