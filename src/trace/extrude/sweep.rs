//! The general `linear_extrude`: twist and per-axis scale, by back-mapping to the profile.
//!
//! At height fraction `τ = z/h` the profile point `q` sits at `S(τ)·R(−θτ)·q` (θ the twist
//! in radians, `S(τ) = diag(1 + (sx − 1)τ, 1 + (sy − 1)τ)`), so a point `p` is inside iff
//! `0 ≤ τ ≤ 1` and its back-mapped point `Q(p) = R(θτ)·S(τ)⁻¹·(x, y)` lies in the profile.
//! Along a ray `Q(t)` is a curve; each boundary element of the profile is met where its
//! implicit function `g(Q(t))` vanishes. Without twist those are polynomial equations
//! (`scaled.rs`: a quadratic per segment, a quartic per circle); with twist they are
//! isolated numerically (`twist.rs`). The pieces between candidates are classified by
//! the exact inside test (`classify.rs`). Normals are the gradient of `g∘Q`, that is the
//! 2D normal mapped by the transposed Jacobian of `Q`; the caps have `∓z`.
//!
//! [`RayMap`] is `Q` along a ray, with its derivative and bounds on `|Q'|` and `|Q''|` over
//! parameter ranges, which the isolation needs. Knows nothing of files, the language or
//! rendering.
//!
//! Source: D. Kalra and A. H. Barr, "Guaranteed ray intersections with implicit surfaces"
//! (SIGGRAPH 1989), for intersecting a ray with `g∘Q = 0` under derivative bounds.

use glam::{DVec2, DVec3};

use super::classify::{Cands, DOMAIN_HI, DOMAIN_LO, classify, oriented};
use super::prism::{FaceRule, clip_slab};
use super::profile::PreparedProfile;
use crate::csg::lowered::LeafId;
use crate::trace::interval::{Crossing, Interval, Intervals, Ray};

/// The sweep of a `linear_extrude`: height, twist (radians) and the top's scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sweep {
    pub h: f64,
    pub theta: f64,
    pub scale: DVec2,
}

/// `R(φ)·v`.
pub(crate) fn rot(phi: f64, v: DVec2) -> DVec2 {
    let (s, c) = phi.sin_cos();
    DVec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

impl Sweep {
    /// The scale of the cross-section at height fraction `tau`.
    pub fn k(&self, tau: f64) -> DVec2 {
        DVec2::ONE + (self.scale - DVec2::ONE) * tau
    }

    /// The profile point of `p`, if `p` is within the slab and the cross-section there
    /// is not degenerate.
    pub fn back(&self, p: DVec3) -> Option<DVec2> {
        let tau = p.z / self.h;
        if !(0.0..=1.0).contains(&tau) {
            return None;
        }
        let k = self.k(tau);
        if !(k.x > 0.0 && k.y > 0.0) {
            return None;
        }
        Some(rot(self.theta * tau, p.truncate() / k))
    }

    /// The outward normal at `p` (back-mapped to `q`) of the surface swept by a profile
    /// boundary with outward 2D normal `n2` at `q`: `J(p)ᵀ·n2`.
    pub fn normal(&self, p: DVec3, q: DVec2, n2: DVec2) -> DVec3 {
        let tau = p.z / self.h;
        let k = self.k(tau).max(DVec2::splat(1e-300));
        let m = rot(-self.theta * tau, n2);
        let ds = self.scale - DVec2::ONE;
        let nz = self.theta * n2.dot(DVec2::new(-q.y, q.x))
            - m.x * ds.x * p.x / (k.x * k.x)
            - m.y * ds.y * p.y / (k.y * k.y);
        DVec3::new(m.x / k.x, m.y / k.y, nz / self.h)
    }

    pub fn contains(&self, prof: &PreparedProfile, p: DVec3) -> bool {
        self.back(p).is_some_and(|q| prof.contains(q))
    }
}

/// `Q(s)` along a ray with parameter `s` (`t = tc + s`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RayMap {
    /// `(x, y)` at `s = 0` and its rate.
    pub x0: DVec2,
    pub dx: DVec2,
    /// The per-axis cross-section scale `k(s) = k0 + k1·s`.
    pub k0: DVec2,
    pub k1: DVec2,
    /// The twist angle `th0 + th1·s`.
    pub th0: f64,
    pub th1: f64,
    /// `dx·k0 − x0·k1`: the numerator of `W'` for `W = (x, y)/k`.
    num: DVec2,
}

impl RayMap {
    pub fn new(sweep: &Sweep, origin: DVec3, dir: DVec3) -> RayMap {
        let ds = sweep.scale - DVec2::ONE;
        let (tau0, tau1) = (origin.z / sweep.h, dir.z / sweep.h);
        let x0 = origin.truncate();
        let dx = dir.truncate();
        let k0 = DVec2::ONE + ds * tau0;
        let k1 = ds * tau1;
        RayMap {
            x0,
            dx,
            k0,
            k1,
            th0: sweep.theta * tau0,
            th1: sweep.theta * tau1,
            num: dx * k0 - x0 * k1,
        }
    }

    pub fn k(&self, s: f64) -> DVec2 {
        self.k0 + self.k1 * s
    }

    fn w(&self, s: f64) -> DVec2 {
        (self.x0 + self.dx * s) / self.k(s)
    }

    /// `Q(s)` and `Q'(s)`.
    pub fn q(&self, s: f64) -> (DVec2, DVec2) {
        let k = self.k(s);
        let w = (self.x0 + self.dx * s) / k;
        let w1 = self.num / (k * k);
        let th = self.th0 + self.th1 * s;
        let q = rot(th, w);
        let q1 = rot(th, DVec2::new(-w.y, w.x) * self.th1 + w1);
        (q, q1)
    }

    /// Bounds on `|Q'|` and `|Q''|` over `[a, b]` (infinite where the scale vanishes).
    pub fn bounds(&self, a: f64, b: f64) -> (f64, f64) {
        let kmin = self.k(a).min(self.k(b));
        if !(kmin.x > 0.0 && kmin.y > 0.0) {
            return (f64::INFINITY, f64::INFINITY);
        }
        let w0 = self.w(a).abs().max(self.w(b).abs()).length();
        let n = self.num.abs();
        let w1 = (n / (kmin * kmin)).length();
        let w2 = (2.0 * self.k1.abs() * n / (kmin * kmin * kmin)).length();
        let th = self.th1.abs();
        (th * w0 + w1, th * th * w0 + 2.0 * th * w1 + w2)
    }
}

/// Which solver finds the candidates of the elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Solver {
    /// No twist: polynomial roots (exact).
    Polynomial,
    /// Twist: isolation by Taylor bounds, then safeguarded Newton.
    Isolation,
}

/// Relative tolerance of the twist solver: crossings closer together than this times the
/// model size along the ray may be merged or missed; each found crossing is refined to a
/// few ulps.
pub const TWIST_TOL: f64 = 1e-9;

/// Appends the intervals of the general `linear_extrude`.
pub(crate) fn sweep_intervals(
    prof: &PreparedProfile,
    sweep: &Sweep,
    solver: Solver,
    rule: &FaceRule,
    ray: &Ray,
    leaf: LeafId,
    out: &mut Intervals,
) {
    if prof.is_empty() || sweep.h.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return;
    }
    let (o, d) = (ray.origin, ray.dir);
    let inf = f64::INFINITY;
    // The slab; the top is cut a hair below a vanishing cross-section.
    let top = if sweep.scale.min_element() > 0.0 {
        sweep.h
    } else {
        sweep.h * (1.0 - 1e-12)
    };
    let caps = (rule.closed(DVec3::NEG_Z), rule.closed(DVec3::Z));
    let Some((z0, z1)) = clip_slab(o.z, d.z, 0.0, top, caps, -inf, inf) else {
        return;
    };
    // The cylinder that holds every cross-section, grown a little.
    let kmax = sweep.scale.max_element().max(1.0);
    let size = (prof.radius * kmax).max(sweep.h);
    let rad = prof.radius * kmax * (1.0 + 1e-3) + 1e-12 * size;
    let Some((t0, t1)) = clip_cylinder(o.truncate(), d.truncate(), rad, z0, z1) else {
        return;
    };
    let tc = 0.5 * (t0 + t1);
    let (s0, s1) = (t0 - tc, t1 - tc);
    let oc = o + d * tc;
    let map = RayMap::new(sweep, oc, d);
    let mut cands = Cands::new();
    let dlen = d.length();
    match solver {
        Solver::Polynomial => super::scaled::candidates(prof, &map, s0, s1, &mut cands),
        Solver::Isolation => {
            let min_width = TWIST_TOL * size / dlen;
            super::twist::candidates(prof, &map, s0, s1, min_width, &mut cands)
        }
    }
    let eps = 1e-13 * size / dlen;
    let point = |s: f64| oc + d * s;
    let inside = |s: f64| sweep.contains(prof, point(s));
    let end = |c: super::classify::Cand, enter: bool| -> Crossing {
        let p = point(c.t);
        let normal = match c.elem {
            DOMAIN_LO | DOMAIN_HI => {
                let slab_end = if c.elem == DOMAIN_LO {
                    s0 == z0 - tc
                } else {
                    s1 == z1 - tc
                };
                if slab_end && d.z != 0.0 {
                    if (p.z - sweep.h).abs() < p.z.abs() {
                        DVec3::Z
                    } else {
                        DVec3::NEG_Z
                    }
                } else {
                    oriented(d.normalize_or_zero(), d, enter)
                }
            }
            e => {
                let q = map.q(c.t).0;
                let n2 = prof.elements[e as usize].normal(q);
                oriented(sweep.normal(p, q, n2).normalize_or_zero(), d, enter)
            }
        };
        Crossing {
            t: c.t + tc,
            normal,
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

/// The parameter range where `|o + d·t| ≤ r` (2D), intersected with `[t0, t1]`.
pub(crate) fn clip_cylinder(o: DVec2, d: DVec2, r: f64, t0: f64, t1: f64) -> Option<(f64, f64)> {
    let a = d.length_squared();
    if a == 0.0 {
        return (o.length_squared() <= r * r && t0 < t1).then_some((t0, t1));
    }
    // Roots about the closest point, for accuracy far from the axis.
    let tc = -o.dot(d) / a;
    let pc = o + d * tc;
    let h2 = r * r - pc.length_squared();
    if h2 < 0.0 {
        return None;
    }
    let h = (h2 / a).sqrt();
    let (a0, b0) = ((tc - h).max(t0), (tc + h).min(t1));
    (a0 < b0).then_some((a0, b0))
}
