//! Refinement on the exact surface: where each grid edge crosses the surface and the exact
//! normal there (the tracer's intervals along the edge, not an interpolation of samples),
//! each sheet vertex placed by its cell's QEF and clamped to the cell, and each quad split
//! into the two triangles that follow the surface best.
//!
//! Knows the tracer and the distance field; nothing of file formats.

use glam::DVec3;
use smallvec::SmallVec;

use super::deviation::FieldAt;
use super::grid::{Grid, edge_key, key_point};
use super::indexed::storable_step;
use super::qef::Qef;
use super::topology::{SheetTable, edge_corners};
use crate::csg::lowered::LeafId;
use crate::sdf::DistanceField;
use crate::trace::{Intervals, Ray, Tracer};

/// Where a grid edge crosses the surface.
#[derive(Debug, Clone, Copy)]
pub struct EdgeCrossing {
    pub point: DVec3,
    /// Unit outward normal.
    pub normal: DVec3,
    /// The primitive crossed (`None` when found by bisection of the field).
    pub leaf: Option<LeafId>,
}

/// The crossing of the segment `a → b` whose start is inside (`a_inside`) or outside: the
/// first exit (or entry) the tracer finds; by bisection of the field if the tracer finds
/// none (a tangency the two disagree on by rounding).
pub fn edge_crossing(
    tracer: &Tracer<'_>,
    field: &DistanceField,
    a: DVec3,
    b: DVec3,
    a_inside: bool,
) -> EdgeCrossing {
    edge_crossing_of(tracer, field, None, a, b, a_inside)
}

/// [`edge_crossing`], knowing that the solid along the segment is the leaf `only` alone
/// when it is given (a field pruned to a box holding the segment is that leaf): its
/// intervals are all the tracer needs to find.
pub fn edge_crossing_of(
    tracer: &Tracer<'_>,
    field: &DistanceField,
    only: Option<LeafId>,
    a: DVec3,
    b: DVec3,
    a_inside: bool,
) -> EdgeCrossing {
    let ray = Ray::new(a, b - a);
    let mut out = Intervals::new();
    match only {
        Some(leaf) => tracer.leaf_intervals(leaf, &ray, 0.0, 1.0, &mut out),
        None => tracer.intervals(&ray, 0.0, 1.0, &mut out),
    }
    let mut found = None;
    for iv in &out {
        let c = if a_inside { iv.exit } else { iv.enter };
        if !c.is_clipped() && (0.0..=1.0).contains(&c.t) {
            found = Some(c);
            break;
        }
    }
    match found {
        Some(c) if c.normal != DVec3::ZERO => EdgeCrossing {
            point: ray.at(c.t),
            normal: c.normal,
            leaf: Some(c.leaf),
        },
        _ => bisect(field, a, b, a_inside),
    }
}

fn bisect(field: &DistanceField, a: DVec3, b: DVec3, a_inside: bool) -> EdgeCrossing {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (field.distance(a.lerp(b, mid)) < 0.0) == a_inside {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let point = a.lerp(b, 0.5 * (lo + hi));
    EdgeCrossing {
        point,
        normal: gradient(field, point, (b - a).length()),
        leaf: None,
    }
}

/// The unit gradient of the field by central differences of step `1e-4·h`.
pub fn gradient<F: FieldAt + ?Sized>(field: &F, p: DVec3, h: f64) -> DVec3 {
    let e = 1e-4 * h;
    let d = |v: DVec3| field.at(p + v * e) - field.at(p - v * e);
    DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z)).normalize_or_zero()
}

/// Finds a quad's crossing by edge key in a list sorted by key.
pub fn lookup(sorted: &[(u64, u32)], key: u64) -> Option<u32> {
    sorted
        .binary_search_by_key(&key, |&(k, _)| k)
        .ok()
        .map(|i| sorted[i].1)
}

/// The position of the vertex `key` (cell and sheet) of a cell with corner configuration
/// `config`: the QEF minimiser of its sheet's crossings, clamped to the cell, the sheet's
/// mass point, and the crossings' mean normal if the cell is smooth ([`SMOOTH_COS`]).
#[allow(clippy::too_many_arguments)]
pub fn place_vertex(
    grid: &Grid,
    table: &SheetTable,
    key: u64,
    config: u8,
    edges: &[(u64, u32)],
    crossings: &[EdgeCrossing],
    tracer: &Tracer<'_>,
    field: &DistanceField,
) -> (DVec3, DVec3, Option<DVec3>) {
    let cell = key_point(key >> 2);
    let sheet = (key & 3) as u8;
    let mut qef = Qef::default();
    let mut normals: SmallVec<[DVec3; 12]> = SmallVec::new();
    for e in table.edges_of(config, sheet) {
        let (s, t) = edge_corners(e);
        let start = [0, 1, 2].map(|a| cell[a] + (s >> a & 1) as i64);
        let axis = e / 4;
        let c = match lookup(edges, edge_key(start, axis)) {
            Some(i) => crossings[i as usize],
            None => {
                let end = [0, 1, 2].map(|a| cell[a] + (t >> a & 1) as i64);
                edge_crossing(
                    tracer,
                    field,
                    grid.point(start),
                    grid.point(end),
                    config >> s & 1 == 1,
                )
            }
        };
        qef.add(c.point, c.normal);
        normals.push(c.normal);
    }
    let lo = grid.point(cell);
    let hi = lo + DVec3::splat(grid.h);
    let mean = normals
        .iter()
        .fold(DVec3::ZERO, |a, &n| a + n)
        .normalize_or_zero();
    let smooth =
        (mean != DVec3::ZERO && normals.iter().all(|n| n.dot(mean) > SMOOTH_COS)).then_some(mean);
    (qef.solve().clamp(lo, hi), qef.mass_point(), smooth)
}

/// A cell whose crossings' normals all lie within 20° of their mean is smooth: its vertex
/// goes halfway to the surface ([`straddle`]). Sharper cells keep the QEF minimiser, which
/// is what keeps corners, rims and boolean edges sharp.
pub const SMOOTH_COS: f64 = 0.939_692_620_785_908_4;

/// A smooth cell's vertex `p`, moved halfway to the exact surface along the mean normal of
/// its crossings by the field's value at `p` (the distance there, or a lower bound of it),
/// and kept in its cell `[lo, hi]`.
///
/// Why halfway: the QEF minimiser of tangent planes at crossings about `h/√2` away lies
/// outside a surface of curvature `κ` by about `κh²/4` (two tangent planes meet at `d²κ/2`
/// above the surface), while a flat triangle of side `ℓ ≈ h` whose corners are on the
/// surface lies inside it by `κℓ²/8` on average. Halfway, the mesh straddles the surface:
/// the first-order volume error cancels and the deviation halves (the torus R = 2, r = 0.5
/// at h = 0.0536: volume error +9.6e-4 → −1.5e-5, maximal deviation 1.44e-3 → 7.2e-4).
pub fn straddle<F: FieldAt + ?Sized>(
    p: DVec3,
    normal: DVec3,
    lo: DVec3,
    hi: DVec3,
    field: &F,
) -> DVec3 {
    let d = field.at(p);
    if !d.is_finite() {
        return p;
    }
    (p - 0.5 * d * normal).clamp(lo, hi)
}

/// Splits the quad `ring` (counter-clockwise from outside) along the diagonal that keeps
/// both triangles non-degenerate and unfolded, preferring, for a quad that is not planar,
/// the one whose midpoint is nearer the exact surface (a diagonal along a sharp edge lies on
/// it), then the shorter.
pub fn split_quad<F: FieldAt + ?Sized>(ring: [u32; 4], pos: &[DVec3], field: &F) -> [[u32; 3]; 2] {
    let p = ring.map(|i| pos[i as usize]);
    let scale = (p[0] - p[2])
        .length_squared()
        .max((p[1] - p[3]).length_squared());
    // Triangles of each option in ring order: (i, j, m) and (i, m, n).
    let corners = [[0, 1, 2, 3], [1, 2, 3, 0]];
    let normals = corners.map(|[i, j, m, n]| {
        (
            (p[j] - p[i]).cross(p[m] - p[i]),
            (p[m] - p[i]).cross(p[n] - p[i]),
        )
    });
    let badness = |k: usize| {
        let (n1, n2) = normals[k];
        let degenerate = n1.length() <= 1e-12 * scale || n2.length() <= 1e-12 * scale;
        degenerate as u8 * 2 + (n1.dot(n2) <= 0.0) as u8
    };
    let planar = {
        let n = normals[0].0.normalize_or_zero();
        (p[3] - p[0]).dot(n).abs() <= 1e-12 * scale.sqrt()
    };
    let (b0, b1) = (badness(0), badness(1));
    let pick = if b0 != b1 {
        (b1 < b0) as usize
    } else {
        let d = |k: usize| {
            let [i, _, m, _] = corners[k];
            (p[i] - p[m]).length_squared()
        };
        let near = |k: usize| {
            let [i, _, m, _] = corners[k];
            field.at(0.5 * (p[i] + p[m])).abs()
        };
        if planar {
            (d(1) < d(0)) as usize
        } else {
            let (f0, f1) = (near(0), near(1));
            if (f0 - f1).abs() > 1e-12 * scale.sqrt() {
                (f1 < f0) as usize
            } else {
                (d(1) < d(0)) as usize
            }
        }
    };
    let [i, j, m, n] = corners[pick];
    [[ring[i], ring[j], ring[m]], [ring[i], ring[m], ring[n]]]
}

/// Moves apart the vertices of one cell's sheets that landed on the same point (two solids
/// touching along an edge or at a point, where both QEFs find the shared corner): each moves
/// `1e-5·h` (or a few `f32` units in the last place, if more) toward its own sheet's mass
/// point, so the shells share no vertex position and do not touch, also once written.
pub fn separate_sheets(placed: &mut [(DVec3, DVec3)], h: f64) {
    let close = 1e-7 * h;
    for i in 0..placed.len() {
        let shared =
            (0..placed.len()).any(|j| j != i && placed[j].0.distance(placed[i].0) <= close);
        if shared {
            let (p, m) = placed[i];
            let away = (m - p).normalize_or_zero();
            placed[i].0 = p + away * (1e-5 * h).max(storable_step(p));
        }
    }
}
