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
//!   the midpoint of each new edge, lie within their budget of the exact surface, proved
//!   by the exact leaf's own distance where one exact leaf is all the solid in a small box
//!   around the point ([`super::local_field`]), else by the tracer finding a surface point that near
//!   ([`exact`]). A collapse inside one flat region to an endpoint is accepted without
//!   rays: it re-triangulates the same polygon, so the surface as a set of points does not
//!   change.
//!
//! **Budget.** Each input vertex gets `max(Dᵥ, min(h²κᵥ, h/2), 1e-9·h)`: `Dᵥ` is the grid
//! mesh's measured deviation around it (its own, its neighbours' and its triangles'
//! centroids', [`super::deviation`]), `κᵥ` the curvature of the exact surface there
//! (estimated from the exact normals at the surface points nearest the vertex and its
//! neighbours, `|n_a − n_b| / |s_a − s_b|`, which is exactly `1/R` on a sphere; 0 next to a
//! feature), `h` the cell size. `h²κ` is two thirds of the grid's own sag bound `1.5h²κ`
//! that tests/mesh_volumes.rs derives, so the deviation and volume bounds that held for the
//! grid mesh still hold; it lets curved regions keep edges of up to `√8·h`. A collapse must
//! keep its points within the smallest budget in its star, and a merged vertex keeps the
//! smaller budget, so no point ends beyond the budget of the input vertices it came from,
//! and the measured maximum never exceeds `max(D₀, h/2)` (`D₀` the grid mesh's maximum),
//! within the user's tolerance. Vertices measured beyond half their budget keep their star
//! (a changed normal could make them measure beyond it).
//!
//! **Guarantee.** The result is measured by the deviation report's own function and checked
//! by the validator ([`super::validate`]); where a point exceeds its budget (a vertex normal that
//! changed after acceptance) or the validator finds a problem (a self-intersection between
//! far-apart parts of the mesh, which the local tests cannot see), the input vertices
//! merged there and their neighbours are frozen and the input simplified again; after
//! [`MAX_ROUNDS`] the unsimplified mesh is returned. Problems the input already had are
//! left to the caller's validation.
//!
//! **Cost.** The field is read through tapes pruned once to boxes of a few cells around
//! the mesh ([`super::local_field`]): the same values as the whole tree's, from the few leaves that
//! matter there (a model of 1,000 spheres no longer evaluates 1,000 spheres per point). In
//! most boxes one exact leaf is the whole solid, and its field *is* the distance to the
//! surface: the acceptance tests and the measurements there read it instead of casting rays
//! (a ray through a revolved profile solves a quartic per profile piece). The deviation
//! reported is then the exact distance at those points (never more than the rays' bound).
//!
//! Each collapse loop is sequential and in a fixed order; a large mesh is cut into slabs
//! of fixed position that run the loop in parallel, then their seams ([`blocks`]). So the
//! bytes do not depend on the thread count (the seeding, the measurements and the
//! validation are parallel too but reduce in a fixed order). Hand-written rather than taken from a crate, for control of the exact-surface
//! acceptance test, the feature rules and the manifold guarantees. Knows the mesh, the
//! quadrics, the tracer and the field; nothing of files.

mod blocks;
mod collapse;
mod exact;

mod quadric;
mod queue;

pub use blocks::slab_count;
pub use collapse::{FEATURE_ANGLE_DEG, MAX_TURN_DEG, MIN_QUALITY};
pub use exact::Surface;

use super::local_field::LocalField;
use exact::Exact;

use glam::DVec3;
use rayon::prelude::*;

use super::deviation::{self, Deviation};
use super::validate::{MeshReport, validate};
use super::{IndexedMesh, Part, magnitude, storable_error};

/// Simplification runs again at most this many times with more vertices frozen before the
/// unsimplified mesh is returned.
pub const MAX_ROUNDS: u32 = 3;
/// The budget's floor, in cell sizes (rounding of the tracer; the rounding of positions to
/// f32 is added to it).
pub const BUDGET_FLOOR: f64 = 1e-9;
/// The sag allowance is this times `h²κ`: two thirds of the grid's own sag bound
/// `1.5h²κ` (tests/mesh_volumes.rs), which leaves room for curvature estimated a little low.
pub const SAG_ALLOWANCE: f64 = 1.0;
/// No allowance exceeds this many cell sizes.
pub const MAX_ALLOWANCE: f64 = 0.5;

/// The least budget of any vertex: the tracer's rounding, and the rounding of each
/// collapse's new vertex to f32 as the mesh's are (`storable`), which may land it that far
/// off the surface.
pub fn budget_floor(positions: &[DVec3], h: f64) -> f64 {
    BUDGET_FLOOR * h + storable_error(magnitude(positions))
}

/// What simplification did.
#[derive(Debug, Clone, PartialEq)]
pub struct SimplifyStats {
    pub triangles_before: usize,
    /// The unsimplified mesh's deviation.
    pub deviation_before: Deviation,
    /// The largest budget of any vertex (module docs); at most
    /// `max(base_budget, MAX_ALLOWANCE·h)`.
    pub budget: f64,
    /// `max(D₀, 1e-9·h)`: no local deviation of the grid mesh exceeds it.
    pub base_budget: f64,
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
    let positions: Vec<DVec3> = mesh
        .positions
        .iter()
        .map(|&p| DVec3::from_array(p))
        .collect();
    let local = LocalField::new(surface.field, &positions, surface.h);
    let surface = &Exact {
        tracer: surface.tracer,
        field: &local,
        h: surface.h,
    };
    let keys = part_keys(mesh);
    let (at_vertices, at_centroids) = deviation::point_distances(
        surface.tracer,
        surface.field,
        &positions,
        &mesh.triangles,
        surface.h,
    );
    let before = deviation::summarize(&positions, &mesh.triangles, &at_vertices, &at_centroids);
    let floor = budget_floor(&positions, surface.h);
    let allowance = sag_allowance(surface, &positions, &mesh.triangles, &keys);
    let local = local_deviation(&mesh.triangles, &at_vertices, &at_centroids);
    let budget: Vec<f64> = (0..positions.len())
        .map(|v| floor.max(local[v]).max(allowance[v]))
        .collect();
    let largest = budget.iter().copied().fold(floor, f64::max);
    // A vertex measured beyond half its budget could be measured beyond it once its normal
    // changes (the measure's first line may report up to twice the field's lower bound):
    // keep its star as it is.
    let mut frozen = vec![false; positions.len()];
    let far: Vec<u32> = (0..positions.len() as u32)
        .filter(|&v| at_vertices[v as usize] > 0.5 * budget[v as usize])
        .collect();
    let identity: Vec<u32> = (0..positions.len() as u32).collect();
    let pre_frozen = freeze(&mesh.triangles, &identity, &far, &mut frozen);
    let mut stats = SimplifyStats {
        triangles_before: mesh.triangles.len(),
        deviation_before: before,
        budget: largest,
        base_budget: before.max.max(floor),
        collapses: 0,
        flat_collapses: 0,
        refused_exact: 0,
        rounds: 0,
        frozen_vertices: pre_frozen,
        fell_back: false,
    };
    while stats.rounds < MAX_ROUNDS {
        stats.rounds += 1;
        let out = blocks::decimate_in_blocks(
            &positions,
            &mesh.triangles,
            &keys,
            &frozen,
            surface,
            &budget,
        );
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
        let budget_of_vertex = |v: usize| out.budget[v];
        let budget_of_centroid = |t: usize| {
            let a = out.triangles[t].map(|v| out.budget[v as usize]);
            a[0].min(a[1]).min(a[2])
        };
        let bad = offenders(
            &out.triangles,
            &report,
            &at_vertices,
            &at_centroids,
            &budget_of_vertex,
            &budget_of_centroid,
        );

        if bad.as_ref().is_some_and(|b| b.is_empty()) {
            break;
        }
        let newly = bad.as_ref().map_or(0, |b| {
            freeze(&mesh.triangles, &out.merged_into, b, &mut frozen)
        });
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

/// The grid mesh's measured deviation around each vertex: the largest over the vertex, its
/// neighbours and the centroids of its triangles.
fn local_deviation(triangles: &[[u32; 3]], at_vertices: &[f64], at_centroids: &[f64]) -> Vec<f64> {
    let mut local = at_vertices.to_vec();
    for (t, tri) in triangles.iter().enumerate() {
        let around = tri
            .iter()
            .map(|&v| at_vertices[v as usize])
            .fold(at_centroids[t], f64::max);
        for &v in tri {
            local[v as usize] = local[v as usize].max(around);
        }
    }
    local
}

/// Each vertex's sag allowance `min(h²·κ, h/2)` (module docs): `κ` is the largest
/// curvature estimated across its edges that touch no feature vertex (0 for a vertex with
/// none: its budget is the base), from the exact surface points and normals
/// found along the vertex normals, `|n_a − n_b| / |s_a − s_b|` (exactly `1/R` on a sphere
/// of radius `R`); 0 where a point is not found.
fn sag_allowance(
    surface: &Exact<'_, '_>,
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    keys: &[u32],
) -> Vec<f64> {
    let h = surface.h;
    let mut normals = vec![DVec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let n = (b - a).cross(c - a);
        for &i in t {
            normals[i as usize] += n;
        }
    }
    let exact: Vec<Option<(DVec3, DVec3)>> = positions
        .par_iter()
        .zip(normals.par_iter())
        .map(|(&p, &n)| {
            // A point of another sheet (a touching solid) says nothing of this one's bend.
            let cos = collapse::FEATURE_ANGLE_DEG.to_radians().cos();
            surface
                .point_along(p, n, 2.0 * h)
                .filter(|&(_, m)| m.dot(n.normalize_or_zero()) >= cos)
        })
        .collect();
    let (features, smooth, _) = collapse::feature_edges(positions, triangles, keys);
    // Normals jump across a feature: only edges away from features measure curvature.
    let mut on_feature = vec![false; positions.len()];
    for (a, b) in features {
        on_feature[a as usize] = true;
        on_feature[b as usize] = true;
    }
    let mut kappa = vec![0.0f64; positions.len()];
    for (a, b) in smooth {
        if on_feature[a as usize] || on_feature[b as usize] {
            continue;
        }
        let k = match (exact[a as usize], exact[b as usize]) {
            (Some((sa, na)), Some((sb, nb))) if sa != sb => (na - nb).length() / (sa - sb).length(),
            _ => f64::INFINITY,
        };
        for v in [a, b] {
            kappa[v as usize] = kappa[v as usize].max(k);
        }
    }
    kappa
        .into_iter()
        .map(|k| {
            if k.is_finite() {
                (SAG_ALLOWANCE * h * h * k).min(MAX_ALLOWANCE * h)
            } else {
                0.0
            }
        })
        .collect()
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
    budget_of_vertex: &dyn Fn(usize) -> f64,
    budget_of_centroid: &dyn Fn(usize) -> f64,
) -> Option<Vec<u32>> {
    let mut bad: Vec<u32> = Vec::new();
    for (v, &d) in at_vertices.iter().enumerate() {
        if d > budget_of_vertex(v) {
            bad.push(v as u32);
        }
    }
    let corners = |t: usize, bad: &mut Vec<u32>| {
        if let Some(tri) = triangles.get(t) {
            bad.extend_from_slice(tri);
        }
    };
    for (t, &d) in at_centroids.iter().enumerate() {
        if d > budget_of_centroid(t) {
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
fn freeze(triangles: &[[u32; 3]], merged_into: &[u32], bad: &[u32], frozen: &mut [bool]) -> usize {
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
