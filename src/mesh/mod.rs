//! Fabrication meshes: the exact solid turned into a closed, edge-manifold, outward-oriented
//! triangle mesh, and the checks every mesh passes before it is written.
//!
//! The pipeline of [`mesh_solid`]:
//! 1. **Grid** ([`grid`]): cell size = tolerance (default 1/500 of the box diagonal), with
//!    the reasons there; a grid past 2²⁰ cells per axis, or a surface estimated past
//!    [`MeshOptions::max_triangles`], is an error with advice.
//! 2. **Sparse sampling** ([`sparse`]): an octree over chunks of 32³ cells skips boxes the
//!    interval bound proves empty or full; surviving chunks are sampled in parallel (rayon)
//!    with the pruned tape of their box, block by block, so the work grows with the
//!    surface's area (about 4× per halving of the tolerance).
//! 3. **Surface nets** ([`nets`], fast-surface-nets per chunk, padding rule respected):
//!    which cells hold surface and which grid edges carry a quad; quads name their
//!    vertices by global keys, so chunk seams weld by key into one mesh.
//! 4. **Sheets** ([`topology`]): a cell with several sheets of surface gets one vertex per
//!    sheet (ambiguous faces resolved one fixed way, shared by both cells), so two sheets are
//!    never glued through one vertex: touching boxes and tangent spheres stay separate
//!    shells, and every edge of the mesh has exactly two triangles.
//! 5. **Exact refinement** ([`refine`], [`qef`]): each quad's edge crossing and normal come
//!    from the tracer's intervals along the edge; each sheet vertex is the QEF minimiser of
//!    its crossings (Schaefer–Warren truncated pseudo-inverse) clamped to its cell, so
//!    corners, rims and boolean edges stay sharp; a smooth cell's vertex (crossing normals
//!    within 20° of their mean) then goes halfway to the surface ([`refine::straddle`]), so
//!    the mesh straddles curved surfaces; quads split along the diagonal nearer the
//!    surface. Every vertex is rounded to `f32` ([`storable`]), so the mesh validated is the
//!    mesh STL and glTF store.
//! 6. **Thin features**: a same-sign grid edge whose samples' Lipschitz bound allows a zero
//!    is traced exactly (unless balls free of surface cover it); crossings found there are
//!    thin features the grid misses, reported with their location.
//! 7. **Untangling** ([`untangle`], where there are thin features, and for every
//!    unsimplified mesh): vertices of triangles that fold through each other move toward
//!    their cells' centres until none do.
//! 8. **Deviation** ([`deviation`]): distance from vertices and triangle centroids to the
//!    exact surface, by the tracer.
//! 9. **Simplification** ([`simplify`], on unless [`MeshOptions::simplify`] is false):
//!    quadric-error edge collapse (Garland–Heckbert 1997) under the link condition (Dey et
//!    al. 1999), each collapse accepted only if the changed triangles stay within a budget
//!    of the exact surface (the grid mesh's measured deviation, or the grid's own sag
//!    `h²κ` where the surface curves); flat faces become a few triangles. The result is
//!    measured again and validated, and repaired where it is not sound; a grid mesh found
//!    unsound only then is untangled and simplified again.
//!
//! Sources: surface nets (Gibson 1998, via the fast-surface-nets crate), dual contouring
//! with QEF vertex placement (Ju, Losasso, Schaefer & Warren, "Dual Contouring of Hermite
//! Data", 2002; Schaefer & Warren for rank-deficient QEFs), vertex splitting per sheet
//! (Nielson 2004; Schaefer, Ju & Warren, "Manifold Dual Contouring", 2007), interval
//! pruning (Keeter 2020).
//!
//! Knows the lowered tree, `trace` and `sdf`; knows nothing of the language or of file
//! formats (those are in `io`).

mod chunk;
pub mod deviation;
pub mod grid;
mod indexed;
pub mod local_field;
pub mod nets;
pub mod qef;
pub mod refine;
pub mod simplify;
pub mod sparse;
pub mod topology;
pub mod untangle;
pub mod validate;

pub use deviation::Deviation;
pub use indexed::{IndexedMesh, Part, magnitude, storable, storable_error, storable_step};

use glam::DVec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

use crate::csg::LoweredTree;
use crate::sdf::DistanceField;
use crate::trace::{TraceError, Tracer};
use chunk::ChunkResult;
use grid::{CHUNK, Grid, key_point};
use local_field::LocalField;
use topology::SheetTable;

/// How to mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// The wanted accuracy in model units (the grid's cell size); `None`: 1/500 of the
    /// diagonal of the model's bounding box.
    pub tolerance: Option<f64>,
    /// Refuse, with advice, a surface estimated to need more triangles than this.
    pub max_triangles: u64,
    /// Measure the deviation from the exact surface (two rays per vertex and triangle).
    /// Simplification measures it regardless: its budget is the unsimplified mesh's.
    pub measure_deviation: bool,
    /// Simplify the grid mesh by edge collapse within the exact-surface budget
    /// ([`simplify`]).
    pub simplify: bool,
}

impl Default for MeshOptions {
    fn default() -> MeshOptions {
        MeshOptions {
            tolerance: None,
            max_triangles: 60_000_000,
            measure_deviation: true,
            simplify: true,
        }
    }
}

/// Thin features the grid misses: same-sign grid edges the exact surface crosses twice.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThinFeatures {
    /// Grid edges found crossing a thin feature.
    pub count: u64,
    /// The first few (in grid order): midpoint of the solid or gap crossed, and its width
    /// along the edge.
    pub examples: Vec<([f64; 3], f64)>,
}

/// A mesh and what it cost and achieved.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshOutput {
    pub mesh: IndexedMesh,
    /// The tolerance used (model units).
    pub tolerance: f64,
    /// The grid's cell size (equal to the tolerance).
    pub cell_size: f64,
    /// Cells per axis of the (mostly unsampled) grid.
    pub grid_cells: [u64; 3],
    /// Grid points where the field was evaluated.
    pub cells_sampled: u64,
    /// Chunks the octree could not prove empty or full.
    pub surface_chunks: u64,
    /// Grid edges traced exactly (crossings, thin-feature checks).
    pub edges_traced: u64,
    /// Cells holding more than one sheet (their vertex was split).
    pub split_cells: u64,
    /// Crossings found by bisection of the field because the tracer found none.
    pub bisected: u64,
    pub thin_features: ThinFeatures,
    /// `None` when not measured.
    pub deviation: Option<Deviation>,
    /// What simplification did (`None` when it was off).
    pub simplified: Option<simplify::SimplifyStats>,
    /// The validation of `mesh`, when untangling or simplification already ran it.
    pub validation: Option<validate::MeshReport>,
    /// What untangling did (zero rounds: not needed, no thin features).
    pub untangled: untangle::UntangleStats,
    /// Wall-clock seconds of each stage, in order.
    pub stage_seconds: Vec<(&'static str, f64)>,
}

/// Why a model cannot be meshed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    #[error("the model is empty")]
    Empty,
    #[error(
        "no surface was found at this tolerance, but {count} grid edges cross features thinner than a cell (for example {width:.3e} wide at [{}, {}, {}]); use --tolerance {advice:.3e} or finer",
        at[0], at[1], at[2]
    )]
    OnlyThinFeatures {
        count: u64,
        at: [f64; 3],
        width: f64,
        advice: f64,
    },
    #[error("the model is 2D (shapes not under an extrusion): there is no solid to mesh")]
    TwoDimensional,
    #[error("the tolerance must be a positive number, got {0}")]
    BadTolerance(f64),
    #[error(
        "a tolerance of {tolerance} needs {cells_per_axis:.0} cells along the longest axis (at most {max}); use --tolerance {advice:.3e} or coarser"
    )]
    GridTooLarge {
        tolerance: f64,
        cells_per_axis: f64,
        max: u64,
        advice: f64,
    },
    #[error(
        "a tolerance of {tolerance} needs about {estimate} triangles (limit {limit}); use --tolerance {advice:.3e} or coarser"
    )]
    TooManyTriangles {
        tolerance: f64,
        estimate: u64,
        limit: u64,
        advice: f64,
    },
    #[error("{0}")]
    Trace(#[from] TraceError),
}

/// Meshes the solid of `tree` (see the module docs).
pub fn mesh_solid(tree: &LoweredTree, options: &MeshOptions) -> Result<MeshOutput, MeshError> {
    mesh_solid_with_progress(tree, options, &|_, _| {})
}

/// [`mesh_solid`], calling `progress(stage, count)` as chunks and vertices are done.
pub fn mesh_solid_with_progress(
    tree: &LoweredTree,
    options: &MeshOptions,
    progress: &(dyn Fn(&str, u64) + Sync),
) -> Result<MeshOutput, MeshError> {
    if tree.dimension() == 2 {
        return Err(MeshError::TwoDimensional);
    }
    let Some(bbox) = tree
        .bbox()
        .filter(|b| !b.is_empty() && tree.solid_root().is_some())
    else {
        return Err(MeshError::Empty);
    };
    let diagonal = bbox.size().length();
    let tolerance = options.tolerance.unwrap_or(diagonal / 500.0);
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(MeshError::BadTolerance(tolerance));
    }
    let tracer = Tracer::new(tree)?;
    let field = DistanceField::new(tree);
    let grid = Grid::new(&bbox, tolerance).map_err(|e| MeshError::GridTooLarge {
        tolerance,
        cells_per_axis: e.cells_per_axis,
        max: grid::MAX_CELLS_PER_AXIS,
        advice: tolerance * e.cells_per_axis / grid::MAX_CELLS_PER_AXIS as f64 * 1.01,
    })?;
    let mut clock = Stages::new();
    let chunks = sparse::surface_chunks(&grid, field.tape());
    clock.lap("octree");
    // A surface crossing a chunk makes about 2·C² triangles per chunk it passes.
    let estimate = chunks.len() as u64 * 2 * (CHUNK as u64).pow(2);
    if estimate > options.max_triangles {
        return Err(MeshError::TooManyTriangles {
            tolerance,
            estimate,
            limit: options.max_triangles,
            advice: tolerance * (estimate as f64 / options.max_triangles as f64).sqrt() * 1.01,
        });
    }
    let table = SheetTable::new();
    let done = AtomicU64::new(0);
    let mut per_chunk: Vec<ChunkResult> = chunks
        .par_iter()
        .map(|chunk| {
            let r = chunk::mesh_chunk(&grid, chunk, &table, &tracer, &field, &[]);
            progress("chunks", done.fetch_add(1, Ordering::Relaxed) + 1);
            r
        })
        .collect();
    // Gaps thinner than a cell between inside samples: mesh the chunks that see the
    // flipped samples again, with the flips.
    let mut flips: Vec<u64> = per_chunk
        .iter()
        .flat_map(|r| r.flips.iter().copied())
        .collect();
    flips.sort_unstable();
    flips.dedup();
    if !flips.is_empty() {
        let redo: Vec<(usize, ChunkResult)> = chunks
            .par_iter()
            .enumerate()
            .filter(|(_, c)| chunk::sees_any(c.coord, &flips))
            .map(|(i, c)| {
                (
                    i,
                    chunk::mesh_chunk(&grid, c, &table, &tracer, &field, &flips),
                )
            })
            .collect();
        for (i, mut r) in redo {
            let first = &per_chunk[i];
            r.thin = first.thin.clone();
            r.evaluated += first.evaluated;
            r.traced += first.traced;
            per_chunk[i] = r;
        }
    }
    clock.lap("chunks");
    let context = Context {
        grid: &grid,
        table: &table,
        tracer: &tracer,
        field: &field,
        tree,
    };
    assemble(&context, options, tolerance, chunks.len(), per_chunk, clock)
}

/// The parts' lists, one after the other, copied part by part in parallel. On a large
/// model these are hundreds of MB of fresh memory, and on a VM a fresh page can cost more
/// to fault in than to fill: one thread copying them was a second and a half with the
/// other core idle (sphere grid, first run after a pause).
fn concat_parallel<P: Sync, T: Copy + Send + Sync>(
    parts: &[P],
    list: impl Fn(&P) -> &Vec<T> + Sync,
) -> Vec<T> {
    let total = parts.iter().map(|p| list(p).len()).sum();
    let mut out: Vec<T> = Vec::with_capacity(total);
    let mut rest = &mut out.spare_capacity_mut()[..total];
    let mut slots = Vec::with_capacity(parts.len());
    for p in parts {
        let (slot, tail) = rest.split_at_mut(list(p).len());
        slots.push(slot);
        rest = tail;
    }
    slots
        .into_par_iter()
        .zip(parts.par_iter())
        .for_each(|(slot, p)| {
            for (d, &x) in slot.iter_mut().zip(list(p)) {
                d.write(x);
            }
        });
    // SAFETY: the slots tile the first `total` elements of the spare capacity, and each was
    // written from its part.
    unsafe { out.set_len(total) };
    out
}

/// Wall-clock time per stage.
struct Stages {
    last: std::time::Instant,
    laps: Vec<(&'static str, f64)>,
}

impl Stages {
    fn new() -> Stages {
        Stages {
            last: std::time::Instant::now(),
            laps: Vec::new(),
        }
    }

    fn lap(&mut self, name: &'static str) {
        let now = std::time::Instant::now();
        self.laps.push((name, (now - self.last).as_secs_f64()));
        self.last = now;
    }
}

/// What every stage after sampling reads.
struct Context<'a, 't> {
    grid: &'a Grid,
    table: &'a SheetTable,
    tracer: &'a Tracer<'t>,
    field: &'a DistanceField,
    tree: &'a LoweredTree,
}

fn assemble(
    cx: &Context<'_, '_>,
    options: &MeshOptions,
    tolerance: f64,
    surface_chunks: usize,
    per_chunk: Vec<ChunkResult>,
    mut clock: Stages,
) -> Result<MeshOutput, MeshError> {
    let (grid, table, tracer, field, tree) = (cx.grid, cx.table, cx.tracer, cx.field, cx.tree);
    let quads = concat_parallel(&per_chunk, |r| &r.quads);
    let crossings = concat_parallel(&per_chunk, |r| &r.crossings);
    let mut seeds = concat_parallel(&per_chunk, |r| &r.seeds);
    let (mut evaluated, mut traced, mut bisected) = (0, 0, 0);
    let mut thin = ThinFeatures::default();
    for r in per_chunk {
        evaluated += r.evaluated;
        traced += r.traced;
        bisected += r.bisected;
        thin.count += r.thin.len() as u64;
        for t in r.thin {
            if thin.examples.len() < 16 {
                thin.examples.push(t);
            }
        }
    }
    if quads.is_empty() {
        return Err(match thin.examples.first() {
            Some(&(at, width)) => MeshError::OnlyThinFeatures {
                count: thin.count,
                at,
                width,
                advice: 0.5 * width,
            },
            None => MeshError::Empty,
        });
    }
    let mut edges: Vec<(u64, u32)> = quads
        .par_iter()
        .enumerate()
        .map(|(i, q)| (q.edge, i as u32))
        .collect();
    edges.par_sort_unstable();
    seeds.par_sort_unstable();
    seeds.dedup_by_key(|s| s.0);
    // Each vertex's cell (sorted, as the seeds are); a cell holding k sheets appears k times.
    let cells: Vec<u64> = seeds.par_iter().map(|s| s.0 >> 2).collect();
    let split_cells = cells.windows(2).filter(|w| w[0] == w[1]).count() as u64;
    let (mut placed, smooth): (Vec<(DVec3, DVec3)>, Vec<Option<DVec3>>) = seeds
        .par_iter()
        .map(|&(key, config)| {
            let (p, mass, smooth) =
                refine::place_vertex(grid, table, key, config, &edges, &crossings, tracer, field);
            ((p, mass), smooth)
        })
        .unzip();
    // Sheets of one cell are adjacent in key order.
    let mut start = 0;
    while start < seeds.len() {
        let cell = seeds[start].0 >> 2;
        let end = start
            + seeds[start..]
                .iter()
                .take_while(|s| s.0 >> 2 == cell)
                .count();
        if end - start > 1 {
            refine::separate_sheets(&mut placed[start..end], grid.h);
        }
        start = end;
    }
    // In parallel: on one thread, faulting in these fresh arrays left the other core idle.
    let (mut positions, masses): (Vec<DVec3>, Vec<DVec3>) = placed
        .into_par_iter()
        .map(|(p, m)| (storable(p), m))
        .unzip();
    clock.lap("vertices");
    // The field pruned to boxes around the vertices: the same values as the whole field
    // there, at the cost of the few leaves that matter (local_field's docs).
    let local = LocalField::new(field, &positions, grid.h);
    // Smooth vertices halfway to the surface (refine::straddle), read through the pruned
    // field (the whole tree's field would cost a thousand spheres per vertex on the sphere
    // grid).
    // Cells of several sheets keep their separated vertices.
    let shared =
        |i: usize| (i > 0 && cells[i - 1] == cells[i]) || cells.get(i + 1) == Some(&cells[i]);
    positions.par_iter_mut().enumerate().for_each(|(i, p)| {
        if let Some(normal) = smooth[i]
            && !shared(i)
        {
            let lo = grid.point(key_point(cells[i]));
            let hi = lo + DVec3::splat(grid.h);
            *p = storable(refine::straddle(*p, normal, lo, hi, &local));
        }
    });
    drop(smooth);
    clock.lap("local field");
    let index = |key: u64| -> u32 {
        seeds
            .binary_search_by_key(&key, |s| s.0)
            .map(|i| i as u32)
            .unwrap_or(u32::MAX)
    };
    let rings: Vec<[u32; 4]> = quads.par_iter().map(|q| q.ring.map(index)).collect();
    let split = |ring: [u32; 4], positions: &[DVec3]| refine::split_quad(ring, positions, &local);
    let mut tris: Vec<([[u32; 3]; 2], u32)> = rings
        .par_iter()
        .zip(crossings.par_iter())
        .map(|(&ring, c)| (split(ring, &positions), c.leaf.map_or(u32::MAX, |l| l.0)))
        .collect();
    let centre = |cell: u64| grid.point(key_point(cell)) + DVec3::splat(0.5 * grid.h);
    let anchors = untangle::anchors(&cells, &masses, &centre);
    // Freed before validation allocates (hundreds of MB on a large model): the allocator
    // reuses their pages instead of faulting in and zeroing fresh ones.
    drop((quads, crossings, edges, seeds, cells, masses));
    let untangle_grid_mesh = |positions: &mut Vec<DVec3>, tris: &mut Vec<_>| {
        let grid_mesh = untangle::GridMesh {
            positions,
            anchors: &anchors,
            rings: &rings,
            triangles: tris,
        };
        untangle::untangle(grid_mesh, &split, &|p, t| build_mesh(p, t, tree))
    };
    // Features thinner than a cell are where the quads can fold through each other; an
    // unsimplified mesh is validated anyway, so checking it here costs nothing.
    let (mesh, grid_report, mut untangled) = if thin.count > 0 || !options.simplify {
        let (mesh, report, stats) = untangle_grid_mesh(&mut positions, &mut tris);
        (mesh, Some(report), stats)
    } else {
        let mesh = build_mesh(&positions, &tris, tree);
        (mesh, None, untangle::UntangleStats::default())
    };
    clock.lap("triangles");
    let measure = |mesh: &IndexedMesh| {
        let p: Vec<DVec3> = mesh
            .positions
            .iter()
            .map(|&p| DVec3::from_array(p))
            .collect();
        let (at_vertices, at_centroids) =
            deviation::point_distances(tracer, &local, &p, &mesh.triangles, grid.h);
        deviation::summarize(&p, &mesh.triangles, &at_vertices, &at_centroids)
    };
    let (mesh, deviation, simplified, validation) = if options.simplify {
        let surface = simplify::Surface {
            tracer,
            field,
            h: grid.h,
        };
        let mut s = simplify::simplify(&mesh, &surface);
        if !s.report.is_printable() && grid_report.is_none() {
            // Simplification cannot repair a grid mesh that was broken to begin with.
            let (mesh, _, stats) = untangle_grid_mesh(&mut positions, &mut tris);
            untangled = stats;
            if stats.moved > 0 {
                s = simplify::simplify(&mesh, &surface);
            }
        }
        clock.lap("simplify");
        (s.mesh, Some(s.deviation), Some(s.stats), Some(s.report))
    } else {
        let deviation = options.measure_deviation.then(|| measure(&mesh));
        clock.lap("deviation");
        (mesh, deviation, None, grid_report)
    };
    Ok(MeshOutput {
        mesh,
        tolerance,
        cell_size: grid.h,
        grid_cells: grid.cells(),
        cells_sampled: evaluated,
        surface_chunks: surface_chunks as u64,
        edges_traced: traced,
        split_cells,
        bisected,
        thin_features: thin,
        deviation,
        simplified,
        validation,
        untangled,
        stage_seconds: clock.laps,
    })
}

/// The indexed mesh, triangles grouped by the colour of the primitive their quad's crossing
/// lies on (one [`Part`] per colour, in order of first appearance).
fn build_mesh(
    positions: &[DVec3],
    tris: &[([[u32; 3]; 2], u32)],
    tree: &LoweredTree,
) -> IndexedMesh {
    let colour_of = |leaf: u32| -> Option<[f64; 4]> {
        if leaf == u32::MAX {
            None
        } else {
            tree.leaves.get(leaf as usize).and_then(|l| l.color)
        }
    };
    let mut palette: Vec<Option<[f64; 4]>> = Vec::new();
    let mut keyed: Vec<(usize, [u32; 3])> = Vec::with_capacity(tris.len() * 2);
    for (pair, leaf) in tris {
        let c = colour_of(*leaf);
        let k = match palette.iter().position(|p| *p == c) {
            Some(k) => k,
            None => {
                palette.push(c);
                palette.len() - 1
            }
        };
        keyed.push((k, pair[0]));
        keyed.push((k, pair[1]));
    }
    keyed.sort_by_key(|t| t.0);
    let mut parts = Vec::new();
    if palette.iter().any(|c| c.is_some()) {
        let mut first = 0;
        for (k, colour) in palette.iter().enumerate() {
            let n = keyed.iter().filter(|t| t.0 == k).count();
            parts.push(Part {
                color: *colour,
                first_triangle: first,
                triangle_count: n,
            });
            first += n;
        }
    }
    IndexedMesh {
        positions: positions.iter().map(|p| p.to_array()).collect(),
        triangles: keyed.into_iter().map(|t| t.1).collect(),
        parts,
    }
}
