//! `linear_extrude` without twist and with a uniform scale: exact prisms and frustums.
//!
//! With `k(z) = 1 + (s − 1)·z/h`, a point is inside iff `0 ≤ z ≤ h` and
//! `(x, y) / k(z)` is in the profile. The map `(x, y, z) ↦ (x, y) / k(z)` is a central
//! projection from the apex, so the ray becomes the homogeneous line
//! `q(t) = (x(t), y(t)) / k(z(t))` of `line.rs` (for `s = 1`, the ray projected to the
//! plane), and the solid's intervals are the profile's line intervals cut to the slab
//! `z ∈ [0, h]`: a circle gives a cylinder or cone frustum, a square a box or pyramid
//! frustum, a polygon a prism with a plane per edge; `s = 0` (the apex) included. Side
//! normals are the 2D normal `n` lifted to `(n, −(n·q)·(s − 1)/h)`; the caps have `∓z`.
//! Knows nothing of files, the language or rendering.
//!
//! Source: prisms and cones as slab ∩ profile (Roth 1982); the frustum as a central
//! projection is elementary projective geometry.

use glam::{DMat3, DVec2, DVec3};

use super::line::HLine;
use super::profile::PreparedProfile;
use crate::csg::bounds::Aabb2;
use crate::csg::lowered::LeafId;
use crate::trace::interval::{Crossing, Interval, Intervals, Ray};

/// The half-open rule for faces a ray lies in exactly (the trace module's): a face is
/// closed (its points count as inside) when its outward world normal is
/// lexicographically negative. Of two faces with opposite normals exactly one is closed.
pub(crate) fn closed_side(normal: DVec3) -> bool {
    for c in [normal.x, normal.y, normal.z] {
        if c != 0.0 {
            return c < 0.0;
        }
    }
    false
}

/// The faces of a solid, by their local outward normals: closed or open (see
/// [`closed_side`]) according to the leaf's `normal_matrix`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FaceRule {
    pub normal_matrix: DMat3,
}

impl FaceRule {
    pub fn closed(&self, local_normal: DVec3) -> bool {
        closed_side(self.normal_matrix * local_normal)
    }
}

/// The parameter range of a ray in the slab `lo ≤ o + t·d ≤ hi` intersected with
/// `[t0, t1]` (`None` when empty). A ray parallel to the slab and exactly on its face `lo`
/// (`hi`) is inside iff that face is closed (`lo_closed`, `hi_closed`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn clip_slab(
    o: f64,
    d: f64,
    lo: f64,
    hi: f64,
    closed: (bool, bool),
    t0: f64,
    t1: f64,
) -> Option<(f64, f64)> {
    let (a, b) = if d == 0.0 {
        let inside = (lo < o && o < hi) || (o == lo && closed.0) || (o == hi && closed.1);
        if !inside {
            return None;
        }
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        let (a, b) = ((lo - o) / d, (hi - o) / d);
        (a.min(b), a.max(b))
    };
    let (a, b) = (a.max(t0), b.min(t1));
    (a < b).then_some((a, b))
}

/// The box that holds every cross-section of the solid, grown by a margin so that the
/// solid never reaches its sides.
pub(crate) fn lateral_box(prof: &PreparedProfile, kmax: f64) -> Aabb2 {
    let b = prof.bbox;
    let (lo, hi) = (b.min.min(b.min * kmax), b.max.max(b.max * kmax));
    let (lo, hi) = (lo.min(DVec2::ZERO), hi.max(DVec2::ZERO));
    let m = (hi - lo).max_element() * 1e-3 + 1e-300;
    Aabb2::new(lo - DVec2::splat(m), hi + DVec2::splat(m))
}

/// Appends the intervals of a prism (`s = 1`) or frustum.
#[allow(clippy::too_many_arguments)]
pub(crate) fn prism_intervals(
    prof: &PreparedProfile,
    height: f64,
    s: f64,
    lateral: &Aabb2,
    rule: &FaceRule,
    ray: &Ray,
    leaf: LeafId,
    out: &mut Intervals,
) {
    if prof.is_empty() || height.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return;
    }
    let (o, d) = (ray.origin, ray.dir);
    let inf = f64::INFINITY;
    let caps = (rule.closed(DVec3::NEG_Z), rule.closed(DVec3::Z));
    let Some((z0, z1)) = clip_slab(o.z, d.z, 0.0, height, caps, -inf, inf) else {
        return;
    };
    let open = (false, false);
    let (lat0, lat1) = (lateral.min, lateral.max);
    let Some((x0, x1)) = clip_slab(o.x, d.x, lat0.x, lat1.x, open, z0, z1) else {
        return;
    };
    let Some((t0, t1)) = clip_slab(o.y, d.y, lat0.y, lat1.y, open, x0, x1) else {
        return;
    };
    let dk = (s - 1.0) / height;
    let line = HLine {
        a: o.truncate(),
        b: d.truncate(),
        k0: 1.0 + dk * o.z,
        k1: dk * d.z,
    };
    // A cap is an end of the domain that came from the slab.
    let cap = |t: f64| -> DVec3 {
        let z = o.z + d.z * t;
        if (z - height).abs() < (z - 0.0).abs() {
            DVec3::Z
        } else {
            DVec3::NEG_Z
        }
    };
    let end = |t: f64, n: DVec2, enter: bool| -> Crossing {
        let normal = if n == DVec2::ZERO {
            if (t == z0 || t == z1) && d.z != 0.0 {
                cap(t)
            } else {
                // A lateral end cannot be reached (the box is grown); face the ray.
                if enter { -d } else { d }
            }
        } else {
            let q = line.point(t);
            let q = if q.is_finite() { q } else { DVec2::ZERO };
            DVec3::new(n.x, n.y, -n.dot(q) * dk).normalize_or_zero()
        };
        Crossing { t, normal, leaf }
    };
    // A ray lying exactly in a side face: inside iff that face is closed.
    let side_closed = |n: DVec2, q: DVec2| rule.closed(DVec3::new(n.x, n.y, -n.dot(q) * dk));
    for sp in prof.line_spans(&line, t0, t1, &side_closed) {
        out.push(Interval {
            enter: end(sp.enter.t, sp.enter.n, true),
            exit: end(sp.exit.t, sp.exit.n, false),
        });
    }
}

/// Point membership of a prism or frustum.
pub(crate) fn prism_contains(prof: &PreparedProfile, height: f64, s: f64, p: DVec3) -> bool {
    if !(p.z >= 0.0 && p.z <= height) {
        return false;
    }
    let k = 1.0 + (s - 1.0) * p.z / height;
    k > 0.0 && prof.contains(p.truncate() / k)
}
