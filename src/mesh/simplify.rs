//! Mesh simplification that stays faithful to the exact solid: the dense grid mesh of
//! [`super::mesh_solid`] has two triangles per surface cell even on flat faces; this stage
//! collapses edges until flat regions are a few large triangles and curved regions keep
//! only what the deviation budget needs.
//!
//! **Algorithm.** Edge collapse ordered by quadric error (Garland & Heckbert, "Surface
//! Simplification Using Quadric Error Metrics", SIGGRAPH 1997): each vertex's quadric is
//! the area-weighted sum of the planes of its input triangles, and accumulates as vertices
//! merge; a collapse goes to the quadric's minimiser (rank-deficient cases solved as in
//! [`super::qef`]) or to an endpoint where that is as good (flat and crease regions, which
//! keeps their vertices at their exact positions). A collapse is only *accepted* if
//! (see [`collapse`]):
//! * **topology** — the link condition holds (Dey, Edelsbrunner, Guha & Nekhayev,
//!   "Topology Preserving Edge Contraction", 1999): the endpoints' common neighbours are
//!   exactly the edge's two opposite vertices and the edge is not part of a tetrahedron, so
//!   the mesh stays a closed 2-manifold, and shells never merge (only mesh edges collapse;
//!   no vertex is ever welded to another by position);
//! * **features** — a crease or colour-boundary vertex only slides along its crease into
//!   the neighbour there; corners never move;
//! * **shape** — no triangle turns by more than 60° or becomes a sliver;
//! * **the exact surface** — the new vertex, and the centroid of each changed triangle and
//!   the midpoint of each new edge, lie within the budget `ε` of the exact surface, proved
//!   by the tracer finding a surface point that near ([`exact`]). A collapse inside one
//!   flat region to an endpoint is accepted without rays: it re-triangulates the same
//!   polygon, so the surface as a set of points does not change.
//!
//! **Budget.** `ε = max(D₀, 1e-9·h)`, where `D₀` is the measured maximum deviation of the
//! unsimplified mesh ([`super::deviation`]) and `h` the cell size: simplification never
//! makes the reported deviation worse than the grid mesh's (so the tolerance-derived
//! volume and deviation bounds that held for it still hold), and `1e-9·h` is rounding.
//! Since `D₀ ≤ h` for the grid mesh, the result is within the user's tolerance.
//!
//! **Guarantee.** The result is measured by the deviation report's own function and checked
//! by the validator ([`super::validate`]); where a point exceeds `ε` (a vertex normal that
//! changed after acceptance) or the validator finds a problem (a self-intersection between
//! far-apart parts of the mesh, which the local tests cannot see), the input vertices
//! merged there and their neighbours are frozen and the input simplified again; after
//! [`MAX_ROUNDS`] the unsimplified mesh is returned. Problems the input already had are
//! left to the caller's validation.
//!
//! Sequential and in a fixed order, so the bytes do not depend on the thread count (the
//! measurements and the validation are parallel but reduce in a fixed order). Hand-written
//! rather than taken from a crate, for control of the exact-surface acceptance test, the
//! feature rules and the manifold guarantees. Knows the mesh, the quadrics, the tracer and
//! the field; nothing of files.

mod collapse;
mod exact;
mod quadric;

pub use collapse::{FEATURE_ANGLE_DEG, MAX_TURN_DEG, MIN_QUALITY};
pub use exact::Surface;

use glam::DVec3;

use super::deviation::{self, Deviation};
use super::validate::{MeshReport, validate};
use super::{IndexedMesh, Part};

/// Simplification runs again at most this many times with more vertices frozen before the
/// unsimplified mesh is returned.
pub const MAX_ROUNDS: u32 = 3;
/// The budget's floor, in cell sizes (rounding of positions and of the tracer).
pub const BUDGET_FLOOR: f64 = 1e-9;

/// What simplification did.
#[derive(Debug, Clone, PartialEq)]
pub struct SimplifyStats {
    pub triangles_before: usize,
    /// The unsimplified mesh's deviation.
    pub deviation_before: Deviation,
    /// The budget `ε` every accepted collapse kept to.
    pub budget: f64,
    /// Collapses applied in the last round.
    pub collapses: u64,
    /// Of which flat (accepted without rays).
    pub flat_collapses: u64,
    /// Collapses refused by the exact-surface test in the last round.
    pub refused_exact: u64,
    /// Rounds run (1 unless the result needed repair).
    pub rounds: u32,
    /// Input vertices frozen by repairs.
    pub frozen_vertices: usize,
    /// True if the unsimplified mesh was returned.
    pub fell_back: bool,
}

/// The simplified mesh, its measured deviation and its validation.
pub struct Simplified {
    pub mesh: IndexedMesh,
    pub deviation: Deviation,
    pub report: MeshReport,
    pub stats: SimplifyStats,
}

/// The colour run of each triangle (0 for all when the mesh is uncoloured).
fn part_keys(mesh: &IndexedMesh) -> Vec<u32> {
    let mut keys = vec![0u32; mesh.triangles.len()];
    for (k, part) in mesh.parts.iter().enumerate() {
        for key in &mut keys[part.first_triangle..part.first_triangle + part.triangle_count] {
            *key = k as u32;
        }
    }
    keys
}

/// Simplifies `mesh` (closed, from the mesher) within the budget (module docs).
pub fn simplify(mesh: &IndexedMesh, surface: &Surface<'_, '_>) -> Simplified {
    let positions: Vec<DVec3> = mesh.positions.iter().map(|&p| DVec3::from_array(p)).collect();
    let keys = part_keys(mesh);
    let (at_vertices, at_centroids) = deviation::point_distances(
        surface.tracer,
        surface.field,
        &positions,
        &mesh.triangles,
        surface.h,
    );
    let before = deviation::summarize(&positions, &mesh.triangles, &at_vertices, &at_centroids);
    let eps = before.max.max(BUDGET_FLOOR * surface.h);
    // A vertex measured beyond half the budget could be measured beyond it once its normal
    // changes (the measure's first line may report up to twice the field's lower bound):
    // keep its star as it is.
    let mut frozen = vec![false; positions.len()];
    let far: Vec<u32> = (0..positions.len() as u32)
        .filter(|&v| at_vertices[v as usize] > 0.5 * eps)
        .collect();
    let identity: Vec<u32> = (0..positions.len() as u32).collect();
    let pre_frozen = freeze(&mesh.triangles, &identity, &far, &mut frozen);
    let mut stats = SimplifyStats {
        triangles_before: mesh.triangles.len(),
        deviation_before: before,
        budget: eps,
        collapses: 0,
        flat_collapses: 0,
        refused_exact: 0,
        rounds: 0,
        frozen_vertices: pre_frozen,
        fell_back: false,
    };
    while stats.rounds < MAX_ROUNDS {
        stats.rounds += 1;
        let out = collapse::decimate(&positions, &mesh.triangles, &keys, &frozen, surface, eps);
        stats.collapses = out.collapses;
        stats.flat_collapses = out.flat_collapses;
        stats.refused_exact = out.refused_exact;
        let simplified = IndexedMesh {
            positions: out.positions.iter().map(|p| p.to_array()).collect(),
            triangles: out.triangles.clone(),
            parts: regroup(&mesh.parts, &keys, &out.source),
        };
        let (at_vertices, at_centroids) = deviation::point_distances(
            surface.tracer,
            surface.field,
            &out.positions,
            &out.triangles,
            surface.h,
        );
        let report = validate(&simplified);
        let bad = offenders(&out.triangles, &report, &at_vertices, &at_centroids, eps);
        if std::env::var("SIMPDBG").is_ok() {
            let over_v = at_vertices.iter().filter(|&&d| d > eps).count();
            let over_t = at_centroids.iter().filter(|&&d| d > eps).count();
            let maxv = at_vertices.iter().cloned().fold(0.0, f64::max);
            eprintln!("round {}: eps {eps:e} over vertices {over_v} (max {maxv:e}) over centroids {over_t}; problems {}: {report}", stats.rounds, report.problem_count());
        }
        if bad.as_ref().is_some_and(|b| b.is_empty()) {
            break;
        }
        let newly = bad
            .as_ref()
            .map_or(0, |b| freeze(&mesh.triangles, &out.merged_into, b, &mut frozen));
        stats.frozen_vertices += newly;
        if newly == 0 {
            // Sound, or every problem lies where nothing was simplified (the input's own,
            // left to the caller's validation).
            let deviation =
                deviation::summarize(&out.positions, &out.triangles, &at_vertices, &at_centroids);
            return Simplified {
                mesh: simplified,
                deviation,
                report,
                stats,
            };
        }
    }
    stats.fell_back = true;
    Simplified {
        mesh: mesh.clone(),
        deviation: before,
        report: validate(mesh),
        stats,
    }
}

/// The parts of the simplified mesh: the output triangles keep their input order, which is
/// grouped by part, so each part is a run again.
fn regroup(parts: &[Part], keys: &[u32], source: &[u32]) -> Vec<Part> {
    let mut counts = vec![0usize; parts.len()];
    for &t in source {
        if let Some(c) = counts.get_mut(keys[t as usize] as usize) {
            *c += 1;
        }
    }
    let mut first = 0;
    parts
        .iter()
        .zip(counts)
        .map(|(p, n)| {
            let part = Part {
                color: p.color,
                first_triangle: first,
                triangle_count: n,
            };
            first += n;
            part
        })
        .collect()
}

/// Output vertices at a problem: beyond the budget, or in a triangle, edge or vertex the
/// validator reports. `None` for a sound result; an empty list for a problem that cannot
/// be located (an inverted shell), which only the unsimplified mesh can answer.
fn offenders(
    triangles: &[[u32; 3]],
    report: &MeshReport,
    at_vertices: &[f64],
    at_centroids: &[f64],
    eps: f64,
) -> Option<Vec<u32>> {
    let mut bad: Vec<u32> = Vec::new();
    for (v, &d) in at_vertices.iter().enumerate() {
        if d > eps {
            bad.push(v as u32);
        }
    }
    let corners = |t: usize, bad: &mut Vec<u32>| {
        if let Some(tri) = triangles.get(t) {
            bad.extend_from_slice(tri);
        }
    };
    for (t, &d) in at_centroids.iter().enumerate() {
        if d > eps {
            corners(t, &mut bad);
        }
    }
    for issue in report
        .invalid_triangles
        .iter()
        .chain(&report.degenerate_triangles)
    {
        corners(issue.triangle, &mut bad);
    }
    for pair in &report.self_intersections {
        for &t in &pair.triangles {
            corners(t, &mut bad);
        }
    }
    for e in report
        .open_edges
        .iter()
        .chain(&report.non_manifold_edges)
        .chain(&report.misoriented_edges)
    {
        bad.extend_from_slice(&e.vertices);
    }
    bad.extend(report.non_manifold_vertices.iter().map(|v| v.vertex));
    if !report.inverted_shells.is_empty() {
        return Some(Vec::new());
    }
    if bad.is_empty() && report.problem_count() == 0 {
        return None;
    }
    bad.sort_unstable();
    bad.dedup();
    Some(bad)
}

/// Freezes the input vertices merged into the `bad` output vertices, and their input
/// neighbours (so the input triangles around them come back unchanged); returns how many
/// were newly frozen.
fn freeze(
    triangles: &[[u32; 3]],
    merged_into: &[u32],
    bad: &[u32],
    frozen: &mut [bool],
) -> usize {
    let seed: Vec<bool> = merged_into
        .iter()
        .map(|o| bad.binary_search(o).is_ok())
        .collect();
    let mut newly = 0;
    for t in triangles {
        if t.iter().any(|&v| seed[v as usize]) {
            for &v in t {
                if !frozen[v as usize] {
                    frozen[v as usize] = true;
                    newly += 1;
                }
            }
        }
    }
    newly
}
