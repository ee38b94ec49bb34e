//! Closed polyhedra, convex or not: validation, ray intervals and point membership.
//!
//! **Validation** ([`validate_polyhedron`]): faces come from the lowered tree wound
//! counter-clockwise seen from outside (OpenSCAD's clockwise order reversed). A face that
//! repeats a vertex loses the repeat, and one with fewer than three distinct vertices is
//! dropped (OpenSCAD does the same), with a warning. The surface must be *closed*: every
//! edge is used as often in one direction as in the other (non-manifold edges, used by
//! four faces, are fine). When an edge is used twice in the *same* direction, faces are
//! wound inconsistently: they are re-oriented to agree with their neighbours (a
//! breadth-first walk over edges shared by exactly two faces, keeping the orientation of
//! the majority of each connected part) and reported. When the whole solid comes out
//! inside out (negative volume: the user wound the faces counter-clockwise, which OpenSCAD
//! renders), every face is reversed, with a warning. A surface with a hole (an edge used an
//! odd number of times), one that cannot be oriented, or one of no volume is an error that
//! names the face.
//!
//! **Intervals**: faces are fan-triangulated (a non-convex planar face's fan has triangles
//! of both orientations; their signed coverage is the face's winding number, so the fan
//! still counts right). Each triangle is hit with the watertight test of Woop, Benthin &
//! Wald ("Watertight Ray/Triangle Intersection", JCGT 2013): vertices are moved into a
//! sheared frame where the ray is the z axis, and the three edge functions decide. An edge
//! shared by two triangles gets exactly opposite edge functions (same products, subtracted
//! the other way round). An edge function that is exactly zero (the ray through an edge or
//! a vertex) is decided by symbolic perturbation: the ray is moved by `(ε, ε²)` in the
//! sheared plane, which gives the sign of the edge's `y` extent, or of its `x` extent if
//! that is zero. So every ray, through vertices and edges included, sees a consistent
//! sequence of crossings, each `+1` (entering, the triangle faces the ray) or `−1`.
//! Crossings are sorted and swept with a winding count; the solid is where it is positive
//! (the nonzero rule for a positively oriented surface). Triangles come from a BVH when
//! there are more than 16.
//!
//! **Convex polyhedra** (detected when built, [`super::convex`]) skip the triangles: their
//! interval is the plane clipping of their face planes, and membership is the planes' test.
//!
//! **Membership**: `contains(p)` sweeps the crossings of the line through `p` in a fixed
//! oblique direction: the same code as the intervals, so the two agree.
//!
//! Knows nothing of trees, files or rendering.

// `!(x > y)` is deliberate throughout: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::cell::RefCell;
use std::collections::HashMap;

use glam::DVec3;
use thiserror::Error;

use super::boolean::IntervalSink;
use super::convex::{ConvexPlanes, newell_normal};
use super::interval::{Crossing, Interval, Intervals, Ray};
use crate::accel::{Bvh, SlabRay};
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::LeafId;

/// A polyhedron that cannot be made a closed solid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PolyhedronError {
    #[error("polyhedron point {point} is not a finite number")]
    NonFinitePoint { point: usize },
    #[error("polyhedron face {face} refers to point {index}, which does not exist")]
    IndexOutOfRange { face: usize, index: u32 },
    #[error("polyhedron has no face with three distinct points")]
    NoFaces,
    #[error(
        "polyhedron is not closed: the edge from point {} to point {} of face {face} has no matching face",
        edge.0, edge.1
    )]
    NotClosed { face: usize, edge: (u32, u32) },
    #[error("polyhedron cannot be oriented consistently (a one-sided surface), at face {face}")]
    NonOrientable { face: usize },
    #[error("polyhedron encloses no volume")]
    ZeroVolume,
}

/// A defect of a polyhedron that was repaired, as OpenSCAD accepts it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PolyhedronWarning {
    /// The face repeated a vertex; the repeat was dropped.
    RepeatedVertex { face: usize },
    /// The face had fewer than three distinct points and was dropped.
    DegenerateFace { face: usize },
    /// These faces were wound against their neighbours and were reversed.
    FacesReversed { faces: Vec<usize> },
    /// All faces were wound counter-clockwise seen from outside; they were reversed.
    InsideOut,
}

impl std::fmt::Display for PolyhedronWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolyhedronWarning::RepeatedVertex { face } => {
                write!(
                    f,
                    "polyhedron face {face} repeats a point; the repeat was dropped"
                )
            }
            PolyhedronWarning::DegenerateFace { face } => write!(
                f,
                "polyhedron face {face} has fewer than three distinct points; it was dropped"
            ),
            PolyhedronWarning::FacesReversed { faces } => {
                let list: Vec<String> = faces.iter().map(|x| x.to_string()).collect();
                write!(
                    f,
                    "polyhedron faces {} were wound against their neighbours; they were reversed",
                    list.join(", ")
                )
            }
            PolyhedronWarning::InsideOut => write!(
                f,
                "polyhedron faces are wound counter-clockwise seen from outside (OpenSCAD \
                 expects clockwise); all faces were reversed"
            ),
        }
    }
}

/// A polyhedron that passed validation, possibly repaired.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyhedronReport {
    /// The faces to use (counter-clockwise seen from outside), repaired.
    pub faces: Vec<Vec<u32>>,
    pub warnings: Vec<PolyhedronWarning>,
    /// Triangles of the fan triangulation.
    pub triangles: usize,
    /// Edges used by more than two faces.
    pub non_manifold_edges: usize,
    /// The enclosed volume (positive).
    pub volume: f64,
}

#[derive(Default)]
struct EdgeUse {
    /// Uses from the smaller point index to the larger, and back.
    fwd: u32,
    bwd: u32,
    /// (face, used from smaller to larger)
    faces: Vec<(u32, bool)>,
}

fn edges(face: &[u32]) -> impl Iterator<Item = (u32, u32)> + '_ {
    (0..face.len()).map(move |i| (face[i], face[(i + 1) % face.len()]))
}

fn key(a: u32, b: u32) -> ((u32, u32), bool) {
    if a < b {
        ((a, b), true)
    } else {
        ((b, a), false)
    }
}

fn edge_map(faces: &[Vec<u32>]) -> HashMap<(u32, u32), EdgeUse> {
    let mut map: HashMap<(u32, u32), EdgeUse> = HashMap::new();
    for (k, f) in faces.iter().enumerate() {
        for (a, b) in edges(f) {
            let (kk, fwd) = key(a, b);
            let e = map.entry(kk).or_default();
            if fwd {
                e.fwd += 1;
            } else {
                e.bwd += 1;
            }
            e.faces.push((k as u32, fwd));
        }
    }
    map
}

/// The first unbalanced edge, in face order: `(face, (a, b))`.
fn unbalanced(
    faces: &[Vec<u32>],
    map: &HashMap<(u32, u32), EdgeUse>,
) -> Option<(usize, (u32, u32))> {
    for (k, f) in faces.iter().enumerate() {
        for (a, b) in edges(f) {
            let e = &map[&key(a, b).0];
            if e.fwd != e.bwd {
                return Some((k, (a, b)));
            }
        }
    }
    None
}

/// Checks that `faces` (counter-clockwise seen from outside) bound a closed solid, and
/// repairs what OpenSCAD accepts (module docs). Face numbers in errors and warnings are
/// indices into `faces`.
pub fn validate_polyhedron(
    points: &[DVec3],
    faces: &[Vec<u32>],
) -> Result<PolyhedronReport, PolyhedronError> {
    if let Some(point) = points.iter().position(|p| !p.is_finite()) {
        return Err(PolyhedronError::NonFinitePoint { point });
    }
    let mut warnings = Vec::new();
    let mut clean: Vec<Vec<u32>> = Vec::new();
    let mut orig: Vec<usize> = Vec::new();
    for (fi, f) in faces.iter().enumerate() {
        if let Some(&index) = f.iter().find(|&&v| v as usize >= points.len()) {
            return Err(PolyhedronError::IndexOutOfRange { face: fi, index });
        }
        let mut g: Vec<u32> = Vec::with_capacity(f.len());
        for &v in f {
            if g.last() != Some(&v) {
                g.push(v);
            }
        }
        while g.len() > 1 && g.first() == g.last() {
            g.pop();
        }
        let mut distinct = g.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() < 3 {
            warnings.push(PolyhedronWarning::DegenerateFace { face: fi });
            continue;
        }
        if g.len() != f.len() {
            warnings.push(PolyhedronWarning::RepeatedVertex { face: fi });
        }
        clean.push(g);
        orig.push(fi);
    }
    if clean.is_empty() {
        return Err(PolyhedronError::NoFaces);
    }
    let map = edge_map(&clean);
    // A hole: an edge used an odd number of times can never balance.
    for (k, f) in clean.iter().enumerate() {
        for (a, b) in edges(f) {
            let e = &map[&key(a, b).0];
            if (e.fwd + e.bwd) % 2 == 1 {
                return Err(PolyhedronError::NotClosed {
                    face: orig[k],
                    edge: (a, b),
                });
            }
        }
    }
    let non_manifold_edges = map.values().filter(|e| e.fwd + e.bwd > 2).count();
    if unbalanced(&clean, &map).is_some() {
        let flips = orient(&clean, &map, &orig)?;
        let mut reversed = Vec::new();
        for (k, flip) in flips.iter().enumerate() {
            if *flip {
                clean[k].reverse();
                reversed.push(orig[k]);
            }
        }
        let map = edge_map(&clean);
        if let Some((k, edge)) = unbalanced(&clean, &map) {
            return Err(PolyhedronError::NotClosed {
                face: orig[k],
                edge,
            });
        }
        if !reversed.is_empty() {
            warnings.push(PolyhedronWarning::FacesReversed { faces: reversed });
        }
    }
    let bbox = Aabb3::from_points(points.iter().copied());
    let c = bbox.center();
    let mut volume = 0.0;
    let mut triangles = 0;
    for f in &clean {
        let p0 = points[f[0] as usize] - c;
        for w in f[1..].windows(2) {
            let (p1, p2) = (points[w[0] as usize] - c, points[w[1] as usize] - c);
            volume += p0.dot(p1.cross(p2)) / 6.0;
            triangles += 1;
        }
    }
    let size = bbox.size().max_element();
    if !(volume.abs() > 1e-12 * size * size * size) {
        return Err(PolyhedronError::ZeroVolume);
    }
    if volume < 0.0 {
        for f in &mut clean {
            f.reverse();
        }
        volume = -volume;
        warnings.push(PolyhedronWarning::InsideOut);
    }
    Ok(PolyhedronReport {
        faces: clean,
        warnings,
        triangles,
        non_manifold_edges,
        volume,
    })
}

/// Which faces to reverse so that neighbours agree (breadth-first over edges shared by
/// exactly two faces; each connected part keeps its majority's orientation).
fn orient(
    faces: &[Vec<u32>],
    map: &HashMap<(u32, u32), EdgeUse>,
    orig: &[usize],
) -> Result<Vec<bool>, PolyhedronError> {
    let mut flip: Vec<Option<bool>> = vec![None; faces.len()];
    for start in 0..faces.len() {
        if flip[start].is_some() {
            continue;
        }
        flip[start] = Some(false);
        let mut part = vec![start];
        let mut queue = std::collections::VecDeque::from([start]);
        while let Some(f) = queue.pop_front() {
            let ff = flip[f] == Some(true);
            for (a, b) in edges(&faces[f]) {
                let (kk, raw) = key(a, b);
                let e = &map[&kk];
                if e.faces.len() != 2 {
                    continue;
                }
                let eff = raw != ff;
                for &(g, raw_g) in &e.faces {
                    let g = g as usize;
                    if g == f {
                        continue;
                    }
                    // g must use the edge the other way round.
                    let need = raw_g == eff;
                    match flip[g] {
                        None => {
                            flip[g] = Some(need);
                            part.push(g);
                            queue.push_back(g);
                        }
                        Some(x) if x != need => {
                            return Err(PolyhedronError::NonOrientable { face: orig[g] });
                        }
                        _ => {}
                    }
                }
            }
        }
        let flipped = part.iter().filter(|&&k| flip[k] == Some(true)).count();
        if 2 * flipped > part.len() {
            for &k in &part {
                flip[k] = flip[k].map(|x| !x);
            }
        }
    }
    Ok(flip.into_iter().map(|x| x == Some(true)).collect())
}

/// A crossing of the line with one triangle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PolyEvent {
    t: f64,
    delta: i8,
    tri: u32,
}

/// Per-thread crossing buffer, for the public entry points.
fn with_scratch<R>(f: impl FnOnce(&mut Vec<PolyEvent>) -> R) -> R {
    thread_local! {
        static SCRATCH: RefCell<Vec<PolyEvent>> = const { RefCell::new(Vec::new()) };
    }
    SCRATCH.with(|s| match s.try_borrow_mut() {
        Ok(mut v) => f(&mut v),
        Err(_) => f(&mut Vec::new()),
    })
}

/// The fixed oblique direction of the membership test (no axis, no simple ratio).
const PROBE_DIR: DVec3 = DVec3::new(
    0.447_213_595_499_957_9,
    0.547_722_557_505_166_1,
    std::f64::consts::FRAC_1_SQRT_2,
);

/// A validated closed polyhedron, triangulated, ready for rays.
#[derive(Debug, Clone)]
pub struct Polyhedron {
    points: Vec<DVec3>,
    tris: Vec<[u32; 3]>,
    /// Per triangle: its face's normal (planar faces) or its own, outward, unit.
    normals: Vec<DVec3>,
    bvh: Option<Bvh>,
    bbox: Aabb3,
    /// The face planes when the polyhedron is convex ([`super::convex`]): its intervals
    /// and membership then come from them instead of the triangles.
    convex: Option<ConvexPlanes>,
}

impl Polyhedron {
    /// Triangulates validated faces (counter-clockwise seen from outside), and detects a
    /// convex polyhedron ([`super::convex`]).
    pub fn new(points: &[DVec3], report: &PolyhedronReport) -> Polyhedron {
        let mut ph = Polyhedron::triangulated(points, report);
        let scale = ph.bbox.magnitude().max(ph.bbox.size().max_element());
        ph.convex = ConvexPlanes::detect(points, &report.faces, scale);
        ph
    }

    /// As [`new`](Self::new) without the convex fast path: every ray meets the triangles.
    pub(crate) fn triangulated(points: &[DVec3], report: &PolyhedronReport) -> Polyhedron {
        let bbox = Aabb3::from_points(points.iter().copied());
        let scale = bbox.magnitude().max(bbox.size().max_element());
        let mut tris = Vec::with_capacity(report.triangles);
        let mut normals = Vec::with_capacity(report.triangles);
        for f in &report.faces {
            let p = |i: usize| points[f[i] as usize];
            let n = newell_normal(points, f).normalize_or_zero();
            let extent = f
                .iter()
                .map(|&i| (points[i as usize] - p(0)).length())
                .fold(0.0, f64::max);
            let planar = n != DVec3::ZERO
                && f.iter()
                    .all(|&i| n.dot(points[i as usize] - p(0)).abs() <= 1e-9 * extent.max(1e-300));
            for i in 1..f.len() - 1 {
                tris.push([f[0], f[i], f[i + 1]]);
                let own = (p(i) - p(0)).cross(p(i + 1) - p(0)).normalize_or_zero();
                normals.push(if planar { n } else { own });
            }
        }
        let bvh = (tris.len() > 16).then(|| {
            let pad = scale * super::MERGE_REL * 16.0;
            let boxes: Vec<Aabb3> = tris
                .iter()
                .map(|t| {
                    let b = Aabb3::from_points(t.iter().map(|&i| points[i as usize]));
                    Aabb3::new(b.min - pad, b.max + pad)
                })
                .collect();
            Bvh::build(&boxes, 4)
        });
        Polyhedron {
            points: points.to_vec(),
            tris,
            normals,
            bvh,
            bbox,
            convex: None,
        }
    }

    /// The face planes, when the polyhedron is convex.
    pub fn convex_planes(&self) -> Option<&ConvexPlanes> {
        self.convex.as_ref()
    }

    /// The local box of the points.
    pub fn bbox(&self) -> Aabb3 {
        self.bbox
    }

    pub fn triangles(&self) -> usize {
        self.tris.len()
    }

    /// Appends the intervals of the whole line inside the polyhedron, with outward unit
    /// face normals.
    pub fn ray_intervals(&self, ray: &Ray, leaf: LeafId, out: &mut Intervals) {
        with_scratch(|ev| self.ray_intervals_with(ray, leaf, out, ev));
    }

    /// As [`ray_intervals`](Self::ray_intervals), with the caller's crossing buffer.
    pub(crate) fn ray_intervals_with(
        &self,
        ray: &Ray,
        leaf: LeafId,
        out: &mut impl IntervalSink,
        ev: &mut Vec<PolyEvent>,
    ) {
        match &self.convex {
            Some(c) => c.ray_interval(ray, leaf, out),
            None => self.triangle_intervals(ray, leaf, out, ev),
        }
    }

    /// The general path (module docs): every triangle's crossing, swept with a winding count.
    pub(crate) fn triangle_intervals(
        &self,
        ray: &Ray,
        leaf: LeafId,
        out: &mut impl IntervalSink,
        ev: &mut Vec<PolyEvent>,
    ) {
        ev.clear();
        let (o, d) = (ray.origin, ray.dir);
        let ad = d.abs();
        let kz = if ad.x >= ad.y && ad.x >= ad.z {
            0
        } else if ad.y >= ad.z {
            1
        } else {
            2
        };
        if d[kz] == 0.0 || !d[kz].is_finite() {
            return;
        }
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let (sx, sy, sz) = (d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]);
        let pts = &self.points;
        let shear = |i: u32| -> Sheared {
            let a = pts[i as usize] - o;
            (a[kx] - sx * a[kz], a[ky] - sy * a[kz], sz * a[kz])
        };
        let mut test = |ti: u32, a: Sheared, b: Sheared, c: Sheared| {
            if let Some((t, delta)) = crossing(a, b, c) {
                ev.push(PolyEvent { t, delta, tri: ti });
            }
        };
        match &self.bvh {
            Some(bvh) => bvh.traverse(
                &SlabRay::new(o, d),
                f64::NEG_INFINITY,
                f64::INFINITY,
                |i, _| {
                    let [ia, ib, ic] = self.tris[i as usize];
                    test(i, shear(ia), shear(ib), shear(ic));
                    true
                },
            ),
            // Few points: each is sheared once, not once per triangle using it (the same
            // values either way, so shared edges still get opposite edge functions).
            None if pts.len() <= SHEAR_ONCE_MAX => {
                let mut sheared = [(0.0, 0.0, 0.0); SHEAR_ONCE_MAX];
                for (k, s) in sheared.iter_mut().zip(0..pts.len() as u32) {
                    *k = shear(s);
                }
                for (ti, &[ia, ib, ic]) in self.tris.iter().enumerate() {
                    let at = |i: u32| sheared[i as usize];
                    test(ti as u32, at(ia), at(ib), at(ic));
                }
            }
            None => {
                for (ti, &[ia, ib, ic]) in self.tris.iter().enumerate() {
                    test(ti as u32, shear(ia), shear(ib), shear(ic));
                }
            }
        }
        ev.sort_unstable_by(|a, b| a.t.total_cmp(&b.t).then(a.delta.cmp(&b.delta)));
        let normal = |e: &PolyEvent| {
            let n = self.normals[e.tri as usize];
            if (n.dot(d) > 0.0) == (e.delta > 0) {
                -n
            } else {
                n
            }
        };
        let mut w = 0i32;
        let mut enter = Crossing::new(0.0, DVec3::ZERO, leaf);
        for e in ev.iter() {
            let before = w;
            w += e.delta as i32;
            if before <= 0 && w > 0 {
                enter = Crossing::new(e.t, normal(e), leaf);
            } else if before > 0 && w <= 0 {
                out.push_interval(Interval::new(enter, Crossing::new(e.t, normal(e), leaf)));
            }
        }
    }

    /// True if `p` is inside or on the surface.
    pub fn contains(&self, p: DVec3) -> bool {
        if !self.bbox.contains(p) {
            return false;
        }
        if let Some(c) = &self.convex {
            return c.contains(p);
        }
        let mut out = Intervals::new();
        self.ray_intervals(&Ray::new(p, PROBE_DIR), LeafId(0), &mut out);
        out.iter().any(|iv| iv.enter.t <= 0.0 && 0.0 <= iv.exit.t)
    }
}

/// A vertex in the sheared frame of a ray (the ray is the `z` axis).
type Sheared = (f64, f64, f64);

/// Polyhedra with at most this many points shear each once per ray.
const SHEAR_ONCE_MAX: usize = 16;

/// The watertight crossing of the `z` axis with the sheared triangle `(a, b, c)`: its `t`
/// and `+1` when the triangle faces the ray, else `−1`; `None` when the axis misses it.
#[inline]
fn crossing(a: Sheared, b: Sheared, c: Sheared) -> Option<(f64, i8)> {
    let ((ax, ay, az), (bx, by, bz), (cx, cy, cz)) = (a, b, c);
    let u = perturbed(cx * by - cy * bx, cy - by, bx - cx);
    let v = perturbed(ax * cy - ay * cx, ay - cy, cx - ax);
    let w = perturbed(bx * ay - by * ax, by - ay, ax - bx);
    if !((u > 0.0 && v > 0.0 && w > 0.0) || (u < 0.0 && v < 0.0 && w < 0.0)) {
        return None;
    }
    // Magnitudes: the perturbed signs only decide; the weights are the real ones.
    let (u, v, w) = (cx * by - cy * bx, ax * cy - ay * cx, bx * ay - by * ax);
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let t = (u * az + v * bz + w * cz) / det;
    // det > 0: the triangle faces the ray (its normal is against `d`).
    Some((t, if det > 0.0 { 1 } else { -1 }))
}

/// The sign of an edge function at the perturbed point `(ε, ε²)`: the value itself, or
/// else its first-order coefficient `dx`, or else its second-order one `dy`.
#[inline]
fn perturbed(value: f64, dx: f64, dy: f64) -> f64 {
    if value != 0.0 {
        value
    } else if dx != 0.0 {
        dx
    } else {
        dy
    }
}
