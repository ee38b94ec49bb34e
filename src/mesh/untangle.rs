//! Untangling a grid mesh that folded through itself.
//!
//! Dual contouring may put each vertex anywhere in its cell. Where a cell holds more surface
//! than one sheet can follow (a solid or gap thinner than a cell, two surfaces meeting in
//! it), the QEF vertices of neighbouring cells can fold the quads between them through each
//! other. With every vertex at its cell's centre, though, each quad is the face of the dual
//! grid around its grid edge, and faces of the dual grid meet only along their shared edges
//! and corners: that placement cannot self-intersect (the starting point of Gibson's surface
//! nets, 1998). So the vertices of intersecting or degenerate triangles, and the vertices of
//! different cells clamped onto one grid point (welded into a non-manifold edge or vertex),
//! are moved halfway to their cell's centre, round after round, until the mesh validates;
//! the last round moves them the whole way. A cell with several sheets anchors each sheet
//! between the centre and that sheet's mass point instead, so its sheets stay apart. Only
//! those vertices move; the rest of the mesh keeps its exact placement, and the deviation
//! measured afterwards includes what the moves cost.
//!
//! Knows the grid mesh's vertices and quads and the validator; nothing of the tree.

use glam::DVec3;
use rayon::prelude::*;

use super::validate::{MeshReport, validate, weld_key};
use super::{IndexedMesh, storable};

/// Rounds of halving before the last, which moves the remaining offenders to their anchors.
const HALVING_ROUNDS: usize = 6;

/// A quad's two triangles and the colour (leaf) they carry.
pub type QuadTriangles = ([[u32; 3]; 2], u32);
/// Splits a quad (its vertex ring) into two triangles at the given positions.
pub type SplitQuad<'a> = &'a (dyn Fn([u32; 4], &[DVec3]) -> [[u32; 3]; 2] + Sync);
/// Builds the indexed mesh of the quads' triangles at the given positions.
pub type BuildMesh<'a> = &'a dyn Fn(&[DVec3], &[QuadTriangles]) -> IndexedMesh;

/// What untangling did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UntangleStats {
    /// Validations run (1 when the mesh was sound from the start).
    pub rounds: usize,
    /// Vertices moved at least once.
    pub moved: usize,
}

/// The mesh being untangled: vertex positions, each vertex's anchor, the quads (vertex
/// rings) and their current triangles with their colours.
pub struct GridMesh<'a> {
    pub positions: &'a mut [DVec3],
    pub anchors: &'a [DVec3],
    pub rings: &'a [[u32; 4]],
    pub triangles: &'a mut [QuadTriangles],
}

/// Moves vertices of intersecting and degenerate triangles, and vertices welded into a
/// non-manifold edge or vertex, toward their anchors until `build(...)`'s mesh
/// has no self-intersections or the rounds run out; re-splits every quad a move touched
/// with `split`. Returns the last mesh, its validation and what was done.
pub fn untangle(
    grid: GridMesh<'_>,
    split: SplitQuad<'_>,
    build: BuildMesh<'_>,
) -> (IndexedMesh, MeshReport, UntangleStats) {
    let GridMesh {
        positions,
        anchors,
        rings,
        triangles,
    } = grid;
    let mut stats = UntangleStats::default();
    let mut ever_moved = vec![false; positions.len()];
    loop {
        let mesh = build(positions, triangles);
        let report = validate(&mesh);
        stats.rounds += 1;
        let last = stats.rounds > HALVING_ROUNDS;
        let tangled = report
            .self_intersections
            .iter()
            .flat_map(|pair| pair.triangles)
            .chain(report.degenerate_triangles.iter().map(|d| d.triangle));
        let mut moving = vec![false; positions.len()];
        let mut any = false;
        for t in tangled {
            for &v in &mesh.triangles[t] {
                moving[v as usize] = true;
                any = true;
            }
        }
        // Vertices of different cells clamped onto the same grid point weld into one:
        // a non-manifold edge or vertex there. Every vertex at such a point moves.
        let mut shared: Vec<[u64; 3]> = report
            .non_manifold_edges
            .iter()
            .flat_map(|e| e.vertices)
            .chain(report.non_manifold_vertices.iter().map(|v| v.vertex))
            .map(|v| weld_key(&positions[v as usize].to_array()))
            .collect();
        if !shared.is_empty() {
            shared.sort_unstable();
            for (v, p) in positions.iter().enumerate() {
                if shared.binary_search(&weld_key(&p.to_array())).is_ok() {
                    moving[v] = true;
                    any = true;
                }
            }
        }
        if !any || stats.rounds > HALVING_ROUNDS + 1 {
            return (mesh, report, stats);
        }
        for (v, p) in positions.iter_mut().enumerate() {
            if moving[v] {
                let to = storable(if last {
                    anchors[v]
                } else {
                    p.lerp(anchors[v], 0.5)
                });
                ever_moved[v] |= to != *p;
                *p = to;
            }
        }
        for (ring, tris) in rings.iter().zip(triangles.iter_mut()) {
            if ring.iter().any(|&v| moving.get(v as usize) == Some(&true)) {
                tris.0 = split(*ring, positions);
            }
        }
        stats.moved = ever_moved.iter().filter(|&&m| m).count();
    }
}

/// Each vertex's anchor: its cell's centre, or for a cell with several sheets the point
/// halfway from the centre to the sheet's mass point. `cells[v]` is the cell of vertex `v`
/// (vertices of one cell adjacent), `centre` gives a cell's centre.
pub fn anchors(
    cells: &[u64],
    masses: &[DVec3],
    centre: &(dyn Fn(u64) -> DVec3 + Sync),
) -> Vec<DVec3> {
    // A vertex shares its cell with another sheet's vertex exactly when a neighbour in the
    // sorted list has the same cell.
    (0..cells.len())
        .into_par_iter()
        .map(|i| {
            let c = centre(cells[i]);
            let shared = (i > 0 && cells[i - 1] == cells[i])
                || cells.get(i + 1).is_some_and(|&n| n == cells[i]);
            if shared { c.lerp(masses[i], 0.5) } else { c }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_sheet_cells_anchor_at_their_centre_split_cells_toward_their_mass_points() {
        let cells = [3, 5, 5, 9];
        let masses = [
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 4.0, 0.0),
            DVec3::ONE,
        ];
        let centre = |c: u64| DVec3::splat(c as f64);
        let a = anchors(&cells, &masses, &centre);
        assert_eq!(a[0], DVec3::splat(3.0));
        assert_eq!(a[1], DVec3::new(3.5, 2.5, 2.5));
        assert_eq!(a[2], DVec3::new(2.5, 4.5, 2.5));
        assert_eq!(a[3], DVec3::splat(9.0));
    }

    /// An octahedron whose top vertex was pushed through its bottom half: its upper fan
    /// crosses the lower one at (1.5, 0, -2) and at (0.75, 0, -0.5), halfway back to its
    /// anchor, and no longer at (0.375, 0, 0.25), above the square of the other four.
    #[test]
    fn a_vertex_pushed_through_the_surface_moves_halfway_back_until_nothing_crosses() {
        let mut positions = vec![
            DVec3::X,
            DVec3::Y,
            DVec3::NEG_X,
            DVec3::NEG_Y,
            DVec3::new(1.5, 0.0, -2.0),
            DVec3::NEG_Z,
        ];
        let mut anchors = positions.clone();
        anchors[4] = DVec3::Z;
        let fans: Vec<[u32; 3]> = (0..4u32)
            .flat_map(|i| [[i, (i + 1) % 4, 4], [(i + 1) % 4, i, 5]])
            .collect();
        let rings: Vec<[u32; 4]> = (0..4u32).map(|i| [i, 0, 0, 0]).collect();
        let mut triangles: Vec<([[u32; 3]; 2], u32)> = (0..4)
            .map(|i| ([fans[2 * i], fans[2 * i + 1]], 0))
            .collect();
        let fixed = triangles.clone();
        let split = move |ring: [u32; 4], _: &[DVec3]| fixed[ring[0] as usize].0;
        let build = |_: &[DVec3], t: &[([[u32; 3]; 2], u32)]| IndexedMesh {
            positions: Vec::new(),
            triangles: t.iter().flat_map(|p| p.0).collect(),
            parts: Vec::new(),
        };
        let grid = GridMesh {
            positions: &mut positions,
            anchors: &anchors,
            rings: &rings,
            triangles: &mut triangles,
        };
        let with_positions = |p: &[DVec3], t: &[([[u32; 3]; 2], u32)]| IndexedMesh {
            positions: p.iter().map(|q| q.to_array()).collect(),
            ..build(p, t)
        };
        let (mesh, report, stats) = untangle(grid, &split, &with_positions);
        assert!(report.self_intersections.is_empty(), "{report}");
        assert_eq!(
            stats,
            UntangleStats {
                rounds: 3,
                moved: 1
            }
        );
        assert_eq!(mesh.positions[4], [0.375, 0.0, 0.25]);
        assert_eq!(mesh.positions[5], [0.0, 0.0, -1.0]);
    }
}
