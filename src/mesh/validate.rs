//! The checks every mesh passes before it is written, and that `csgkit check` runs on any
//! mesh: closed, edge- and vertex-manifold, consistently and outward oriented, no
//! degenerate triangles, no self-intersections; plus volume, area, shells and genus.
//!
//! Definitions (all on vertices welded by exact position first, so that two indices at the
//! same point are one vertex, as they are after an STL round trip):
//! * An *edge* is an unordered pair of vertices used by a triangle side. Used by one
//!   triangle it is *open*; by more than two, *non-manifold*; by two that run it in the same
//!   direction, *misoriented* (the two are not consistently oriented).
//! * A vertex is *non-manifold* when its triangles form more than one fan (two cubes
//!   touching at a corner). Vertices on non-manifold edges are not counted again.
//! * A triangle is *degenerate* when two corners are the same vertex, or its corners are
//!   exactly collinear (exact `orient2d` in all three coordinate planes), or its height
//!   over its longest side is at most `16 ε M` (`ε` = 2⁻⁵², `M` the largest absolute
//!   coordinate of the mesh): a height that the rounding of `f64` coordinates of size `M`
//!   (and of the cross product computing it) cannot tell from zero. The threshold scales
//!   with the model, so a mesh in nanometres or in kilometres is judged the same.
//! * Two triangles *self-intersect* when they share a point they are not allowed to share:
//!   any point if they have no vertex in common, a point other than the shared vertex, or
//!   beyond the shared edge (a flat fold). Candidates come from a BVH over triangle boxes
//!   (`accel::triangles`), decisions from exact predicates (`validate::intersect`).
//!   Degenerate triangles are reported as such and left out of this test.
//! * A closed shell (a component connected through edges) must enclose positive volume,
//!   unless it lies inside an odd number of other shells (a cavity), where it must be
//!   negative. Nesting is decided by the winding number of one point of the shell with
//!   respect to each other closed shell whose box holds it (solid angles, van Oosterom &
//!   Strackee 1983); intersecting shells are reported as self-intersections anyway.
//! * `genus` is the sum over shells of `(2 − χ)/2`, `χ = V − E + F`, given only when the
//!   mesh is closed and manifold (manifold3d's `Genus()` of the whole mesh is
//!   `genus − shells + 1`).
//!
//! Volume by the divergence theorem, area as the sum of triangle areas. Knows nothing of
//! files, of the mesher or of the solid the mesh came from.

mod fans;
mod intersect;
mod topology;

use std::fmt;

use glam::DVec3;
use rayon::prelude::*;

use super::IndexedMesh;
use crate::accel::triangles::TriangleBvh;
use topology::{CornersByVertex, EdgeKind, Topology};

/// Self-intersecting pairs beyond this many are not listed (a hopeless mesh would
/// otherwise need memory quadratic in its size); the report says it stopped.
pub const MAX_LISTED_PAIRS: usize = 100_000;

/// Height threshold factor of degenerate triangles, in units of `ε M` (see module docs).
const DEGENERATE_HEIGHT_ULPS: f64 = 16.0;

/// An edge that is open, non-manifold or misoriented.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeIssue {
    /// The two vertices (welded indices into the mesh's positions).
    pub vertices: [u32; 2],
    /// How many triangles use the edge.
    pub triangles: usize,
    /// Midpoint of the edge, in model units.
    pub at: [f64; 3],
}

/// A non-manifold vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexIssue {
    pub vertex: u32,
    /// Number of separate triangle fans around it.
    pub fans: usize,
    pub at: [f64; 3],
}

/// A degenerate or invalid triangle.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleIssue {
    pub triangle: usize,
    /// Centroid (or the first finite corner of an invalid triangle).
    pub at: [f64; 3],
}

/// Two triangles that intersect where they must not.
#[derive(Debug, Clone, PartialEq)]
pub struct PairIssue {
    pub triangles: [usize; 2],
    /// Centroid of the first triangle.
    pub at: [f64; 3],
}

/// A closed shell whose orientation is inside out for its nesting.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellIssue {
    pub shell: usize,
    /// Its signed volume.
    pub volume: f64,
    /// Number of other shells it lies in.
    pub depth: usize,
    /// A point of the shell.
    pub at: [f64; 3],
}

/// What [`validate`] found. Every problem carries a location in model units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshReport {
    pub triangles: usize,
    /// Distinct vertices used by triangles, after welding by position.
    pub vertices: usize,
    /// Triangles with a vertex index out of range or a non-finite coordinate (left out of
    /// every other check).
    pub invalid_triangles: Vec<TriangleIssue>,
    pub open_edges: Vec<EdgeIssue>,
    pub non_manifold_edges: Vec<EdgeIssue>,
    pub misoriented_edges: Vec<EdgeIssue>,
    pub non_manifold_vertices: Vec<VertexIssue>,
    pub degenerate_triangles: Vec<TriangleIssue>,
    pub self_intersections: Vec<PairIssue>,
    /// True if listing stopped at [`MAX_LISTED_PAIRS`].
    pub self_intersections_truncated: bool,
    pub inverted_shells: Vec<ShellIssue>,
    /// Signed volume (divergence theorem), model units cubed.
    pub volume: f64,
    pub area: f64,
    /// Connected components through edges.
    pub shells: usize,
    /// Sum of the shells' genera; `None` unless closed and manifold.
    pub genus: Option<i64>,
    /// Smallest box holding every valid triangle, `None` without triangles.
    pub bbox: Option<([f64; 3], [f64; 3])>,
}

impl MeshReport {
    /// True if a slicer can take the mesh as it is: at least one triangle, no problem of
    /// any kind, positive volume.
    pub fn is_printable(&self) -> bool {
        self.triangles > 0 && self.problem_count() == 0 && self.volume > 0.0
    }

    /// Number of problems of all kinds.
    pub fn problem_count(&self) -> usize {
        self.invalid_triangles.len()
            + self.open_edges.len()
            + self.non_manifold_edges.len()
            + self.misoriented_edges.len()
            + self.non_manifold_vertices.len()
            + self.degenerate_triangles.len()
            + self.self_intersections.len()
            + self.inverted_shells.len()
    }

    /// True if every edge is in exactly two triangles.
    pub fn is_closed(&self) -> bool {
        self.open_edges.is_empty() && self.non_manifold_edges.is_empty()
    }
}

/// Checks a mesh (see the module docs for what each check means).
pub fn validate(mesh: &IndexedMesh) -> MeshReport {
    let weld = weld_by_position(&mesh.positions);
    let mut report = MeshReport {
        triangles: mesh.triangles.len(),
        ..MeshReport::default()
    };
    // Triangles over welded vertices; None for invalid ones.
    let tris: Vec<Option<[u32; 3]>> = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let ok = t.iter().all(|&v| {
                (v as usize) < mesh.positions.len()
                    && mesh.positions[v as usize].iter().all(|c| c.is_finite())
            });
            if ok {
                Some(t.map(|v| weld[v as usize]))
            } else {
                report.invalid_triangles.push(TriangleIssue {
                    triangle: i,
                    at: first_finite_corner(mesh, t),
                });
                None
            }
        })
        .collect();
    let pos = |v: u32| DVec3::from_array(mesh.positions[v as usize]);
    let corners = |t: &[u32; 3]| [pos(t[0]), pos(t[1]), pos(t[2])];

    let mut lo = DVec3::INFINITY;
    let mut hi = DVec3::NEG_INFINITY;
    for t in tris.iter().flatten() {
        for p in corners(t) {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if lo.cmple(hi).all() {
        report.bbox = Some((lo.to_array(), hi.to_array()));
    }
    let magnitude = lo.abs().max(hi.abs()).max_element();
    let min_height = DEGENERATE_HEIGHT_ULPS * f64::EPSILON * magnitude;

    // Volumes about the box centre (less cancellation far from the origin), divided by 6
    // once at the end (the unit cube's volume is then exactly 1).
    let origin = if report.bbox.is_some() {
        (lo + hi) * 0.5
    } else {
        DVec3::ZERO
    };
    let mut six_volume = 0.0;
    // The exact degeneracy tests in parallel; the sums in triangle order (same bits).
    let degenerate: Vec<bool> = tris
        .par_iter()
        .map(|t| {
            t.is_some_and(|t| {
                let [a, b, c] = corners(&t);
                is_degenerate(&t, &[a, b, c], (b - a).cross(c - a), min_height)
            })
        })
        .collect();
    for (i, t) in tris.iter().enumerate() {
        let Some(t) = t else { continue };
        let [a, b, c] = corners(t);
        let cross = (b - a).cross(c - a);
        report.area += 0.5 * cross.length();
        six_volume += (a - origin).dot((b - origin).cross(c - origin));
        if degenerate[i] {
            report.degenerate_triangles.push(TriangleIssue {
                triangle: i,
                at: ((a + b + c) / 3.0).to_array(),
            });
        }
    }

    report.volume = six_volume / 6.0;

    let checked = Checked {
        tris: &tris,
        degenerate: &degenerate,
        positions: &mesh.positions,
    };
    // The topology (mostly sorting, one thread) alongside the pair tests (all threads).
    // The corners at each vertex, counted once for the topology and the fan proofs.
    let usable = topology::usable(&tris);
    let by_vertex = CornersByVertex::new(&usable);
    let (topo, (pairs, truncated)) = rayon::join(
        || Topology::build(&usable, &by_vertex),
        || self_intersections(&checked, &usable, &by_vertex),
    );
    report.vertices = topo.vertex_count;
    for e in &topo.bad_edges {
        let issue = || EdgeIssue {
            vertices: [e.lo, e.hi],
            triangles: e.uses,
            at: ((pos(e.lo) + pos(e.hi)) * 0.5).to_array(),
        };
        match e.kind {
            EdgeKind::Manifold => {}
            EdgeKind::Open => report.open_edges.push(issue()),
            EdgeKind::NonManifold => report.non_manifold_edges.push(issue()),
            EdgeKind::Misoriented => report.misoriented_edges.push(issue()),
        }
    }
    for &(v, fans) in &topo.pinched_vertices {
        report.non_manifold_vertices.push(VertexIssue {
            vertex: v,
            fans,
            at: pos(v).to_array(),
        });
    }
    report.shells = topo.shells.len();
    report.self_intersections = pairs;
    report.self_intersections_truncated = truncated;

    let manifold = report.is_closed()
        && report.misoriented_edges.is_empty()
        && report.non_manifold_vertices.is_empty();
    if manifold && !topo.shells.is_empty() {
        report.genus = Some(topo.shells.iter().map(|s| s.genus()).sum());
    }
    report.inverted_shells = inverted_shells(&topo, &checked);
    report
}

/// Maps every index to the first index with the same exact position (`-0 = +0`): indices
/// sorted by (position bits, index) in parallel, each run of equal positions mapped to its
/// first (a hash map of ten million positions was one thread's work).
fn weld_by_position(positions: &[[f64; 3]]) -> Vec<u32> {
    let mut keyed: Vec<([u64; 3], u32)> = positions
        .par_iter()
        .enumerate()
        .map(|(i, p)| (weld_key(p), i as u32))
        .collect();
    keyed.par_sort_unstable();
    let mut weld = vec![0u32; positions.len()];
    for run in keyed.chunk_by(|a, b| a.0 == b.0) {
        for &(_, i) in run {
            weld[i as usize] = run[0].1;
        }
    }
    weld
}

/// The key vertices are welded by: the position's bits, `-0` as `+0`.
pub(crate) fn weld_key(p: &[f64; 3]) -> [u64; 3] {
    p.map(|c| (c + 0.0).to_bits())
}

fn first_finite_corner(mesh: &IndexedMesh, t: &[u32; 3]) -> [f64; 3] {
    t.iter()
        .filter_map(|&v| mesh.positions.get(v as usize))
        .find(|p| p.iter().all(|c| c.is_finite()))
        .copied()
        .unwrap_or([0.0; 3])
}

fn is_degenerate(t: &[u32; 3], p: &[DVec3; 3], cross: DVec3, min_height: f64) -> bool {
    if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
        return true;
    }
    let arr = p.map(|q| q.to_array());
    let collinear = [(0, 1), (1, 2), (2, 0)].iter().all(|&(u, v)| {
        let c = |q: &[f64; 3]| robust::Coord { x: q[u], y: q[v] };
        robust::orient2d(c(&arr[0]), c(&arr[1]), c(&arr[2])) == 0.0
    });
    let longest = (p[1] - p[0])
        .length()
        .max((p[2] - p[1]).length())
        .max((p[0] - p[2]).length());
    collinear || cross.length() <= min_height * longest
}

/// The triangles the pair and shell checks read: over welded vertex ids, with their
/// degeneracy (a degenerate triangle is reported as such, not paired).
struct Checked<'a> {
    tris: &'a [Option<[u32; 3]>],
    degenerate: &'a [bool],
    positions: &'a [[f64; 3]],
}

impl Checked<'_> {
    /// The corners of triangle `i`; `None` if it is invalid or degenerate.
    fn corners(&self, i: usize) -> Option<[[f64; 3]; 3]> {
        match self.tris[i] {
            Some(t) if !self.degenerate[i] => Some(t.map(|v| self.positions[v as usize])),
            _ => None,
        }
    }
}

/// Exact self-intersection test of all candidate pairs (the triangle tree joined with
/// itself), in rounds of tasks so that listing can stop at [`MAX_LISTED_PAIRS`] with the
/// same result for any thread count.
fn self_intersections(
    checked: &Checked<'_>,
    usable: &[Option<[u32; 3]>],
    by_vertex: &CornersByVertex,
) -> (Vec<PairIssue>, bool) {
    let (tris, positions) = (checked.tris, checked.positions);
    // Tasks of the self-join, a fixed number at a time in parallel, so that the check can
    // stop early on a hopeless mesh and still list the same pairs on every run.
    const TASKS_PER_ROUND: usize = 256;
    const TRIANGLES_PER_TASK: u32 = 2048;
    let (bvh, proven) = rayon::join(
        || {
            TriangleBvh::build_by(tris.len(), |i| {
                checked.corners(i).unwrap_or([[f64::NAN; 3]; 3])
            })
        },
        || fans::proven_vertices(usable, by_vertex, positions),
    );
    let mut found: Vec<(usize, usize)> = Vec::new();
    let mut stopped = false;
    for round in bvh.pair_tasks(TRIANGLES_PER_TASK).chunks(TASKS_PER_ROUND) {
        let part: Vec<Vec<(usize, usize)>> = round
            .par_iter()
            .map(|&task| {
                let mut hits = Vec::new();
                bvh.for_each_pair(task, |a, b| {
                    let (i, j) = (a.min(b) as usize, a.max(b) as usize);
                    // Both are in the tree, so neither is invalid or degenerate.
                    let (t, u) = (tris[i].expect("in bvh"), tris[j].expect("in bvh"));
                    if pair_intersects(&t, &u, positions, &proven) {
                        hits.push((i, j));
                    }
                });
                hits
            })
            .collect();
        found.extend(part.into_iter().flatten());
        if found.len() > MAX_LISTED_PAIRS {
            stopped = true;
            break;
        }
    }
    found.sort_unstable();
    found.truncate(MAX_LISTED_PAIRS);
    let issues = found
        .into_iter()
        .map(|(i, j)| PairIssue {
            triangles: [i, j],
            at: centroid(&checked.corners(i).expect("in bvh")),
        })
        .collect();
    (issues, stopped)
}

fn centroid(c: &[[f64; 3]; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| (c[0][k] + c[1][k] + c[2][k]) / 3.0)
}

/// Decides one candidate pair by the vertices it shares.
fn pair_intersects(t: &[u32; 3], u: &[u32; 3], positions: &[[f64; 3]], proven: &[bool]) -> bool {
    // Gathered only for the pairs the fan proofs leave open (a copy of every triangle's
    // corners was the validator's largest array).
    let corners = |t: &[u32; 3]| t.map(|v| positions[v as usize]);
    // Corners in common, as (corner in t, corner in u); at most three.
    let mut shared = [(0usize, 0usize); 3];
    let mut n = 0;
    for (a, tv) in t.iter().enumerate() {
        for (b, uv) in u.iter().enumerate() {
            if tv == uv && n < 3 {
                shared[n] = (a, b);
                n += 1;
            }
        }
    }
    match n {
        0 => intersect::triangles_meet(&corners(t), &corners(u)),
        1 => {
            let (a, b) = shared[0];
            // The fan at the shared vertex is proven to meet itself only there (fans.rs).
            if proven[t[a] as usize] {
                return false;
            }
            let (tc, uc) = (corners(t), corners(u));
            intersect::meet_beyond_corner(
                &tc[a],
                &tc[(a + 1) % 3],
                &tc[(a + 2) % 3],
                &uc[(b + 1) % 3],
                &uc[(b + 2) % 3],
            )
        }
        2 => {
            let (a0, b0) = shared[0];
            let (a1, b1) = shared[1];
            // Neighbours in a proven fan lie on either side of their edge (fans.rs).
            if proven[t[a0] as usize] || proven[t[a1] as usize] {
                return false;
            }
            let (tc, uc) = (corners(t), corners(u));
            let ta = 3 - a0 - a1;
            let ub = 3 - b0 - b1;
            intersect::meet_beyond_edge(&tc[a0], &tc[a1], &tc[ta], &uc[ub])
        }
        // The same three vertices: the triangles coincide.
        _ => true,
    }
}

/// Closed shells whose signed volume has the wrong sign for their nesting depth.
fn inverted_shells(topo: &Topology, checked: &Checked<'_>) -> Vec<ShellIssue> {
    struct Closed {
        shell: usize,
        volume: f64,
        lo: DVec3,
        hi: DVec3,
        probe: Option<DVec3>,
    }
    let closed: Vec<Closed> = topo
        .shells
        .iter()
        .enumerate()
        .filter(|(_, s)| s.sound)
        .map(|(k, s)| {
            let (mut lo, mut hi, mut volume) = (DVec3::INFINITY, DVec3::NEG_INFINITY, 0.0);
            let mut probe = None;
            // Any fixed point works for a closed shell; one of its corners keeps it local.
            let mut origin: Option<DVec3> = None;
            for &i in &s.triangles {
                let Some(c) = checked.corners(i) else {
                    continue;
                };
                let [a, b, d] = c.map(DVec3::from_array);
                let o = *origin.get_or_insert(a);
                volume += (a - o).dot((b - o).cross(d - o));
                lo = lo.min(a).min(b).min(d);
                hi = hi.max(a).max(b).max(d);
                probe.get_or_insert(DVec3::from_array(centroid(&c)));
            }
            Closed {
                shell: k,
                volume: volume / 6.0,
                lo,
                hi,
                probe,
            }
        })
        .collect();
    // Shells in parallel (a winding number costs one solid angle per triangle of the
    // enclosing shell); collected in shell order.
    closed
        .par_iter()
        .filter_map(|s| {
            let p = s.probe?;
            let depth = closed
                .iter()
                .filter(|o| o.shell != s.shell && o.lo.cmple(p).all() && p.cmple(o.hi).all())
                .filter(|o| {
                    let w = winding_number(p, &topo.shells[o.shell].triangles, checked);
                    w.abs() > 0.5
                })
                .count();
            let want_positive = depth % 2 == 0;
            ((s.volume > 0.0) != want_positive || s.volume == 0.0).then(|| ShellIssue {
                shell: s.shell,
                volume: s.volume,
                depth,
                at: p.to_array(),
            })
        })
        .collect()
}

/// Generalized winding number of `p` with respect to the listed triangles.
fn winding_number(p: DVec3, triangles: &[usize], checked: &Checked<'_>) -> f64 {
    let mut sum = 0.0;
    for &i in triangles {
        let Some(c) = checked.corners(i) else {
            continue;
        };
        let [a, b, d] = c.map(|q| DVec3::from_array(q) - p);
        let (la, lb, ld) = (a.length(), b.length(), d.length());
        let num = a.dot(b.cross(d));
        let den = la * lb * ld + a.dot(b) * ld + a.dot(d) * lb + b.dot(d) * la;
        sum += 2.0 * num.atan2(den);
    }
    sum / (4.0 * std::f64::consts::PI)
}

impl fmt::Display for MeshReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        display::write_report(self, f)
    }
}

mod display;

#[cfg(test)]
mod tests;
