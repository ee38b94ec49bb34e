//! One chunk's work: sample it, find its quads, trace their crossings exactly, and look for
//! thin features on its same-sign edges.
//!
//! A same-sign edge the exact surface crosses is a feature thinner than a cell. Two inside
//! samples with an exact gap between them (tangent spheres, a slot narrower than the
//! tolerance) would glue two sheets through the gap, so the sample nearer the surface is
//! **flipped** to outside (the surface moves by at most its `|f| ≤ h`, within the
//! tolerance) and the chunks that read it are meshed again with the flip; every thin
//! feature found is also reported with its location. Knows the tracer and the grid.

use super::grid::{Grid, point_key};
use super::nets::{self, RawQuad, VertexSeed};
use super::refine::{self, EdgeCrossing};
use super::sparse::{self, SIDE, SurfaceChunk, global_sample, linear};
use super::topology::SheetTable;
use crate::csg::bounds::Aabb3;
use crate::sdf::DistanceField;
use crate::trace::{Intervals, Ray, Tracer};
use glam::DVec3;
use rayon::prelude::*;

/// What one chunk contributes.
pub struct ChunkResult {
    pub quads: Vec<RawQuad>,
    pub crossings: Vec<EdgeCrossing>,
    pub seeds: Vec<VertexSeed>,
    pub evaluated: u64,
    pub traced: u64,
    pub bisected: u64,
    /// Midpoint and width of each thin feature found on the chunk's own edges.
    pub thin: Vec<([f64; 3], f64)>,
    /// Samples to flip to outside (point keys).
    pub flips: Vec<u64>,
}

/// Does the chunk's sample array hold any of the (sorted) flipped samples?
pub fn sees_any(coord: [u32; 3], flips: &[u64]) -> bool {
    let lo = global_sample(coord, [0; 3]);
    let hi = global_sample(coord, [SIDE - 1; 3]);
    flips.iter().any(|&k| {
        let p = super::grid::key_point(k);
        (0..3).all(|a| lo[a] <= p[a] && p[a] <= hi[a])
    })
}

/// Meshes one chunk; `flips` (sorted point keys) are samples forced outside. With no flips
/// given, the chunk also looks for thin features and proposes flips.
pub fn mesh_chunk(
    grid: &Grid,
    chunk: &SurfaceChunk<'_>,
    table: &SheetTable,
    tracer: &Tracer<'_>,
    field: &DistanceField,
    flips: &[u64],
) -> ChunkResult {
    let mut samples = sparse::sample_chunk(grid, chunk);
    if !flips.is_empty() {
        apply_flips(&mut samples, chunk.coord, flips);
    }
    let (quads, seeds) = nets::chunk_quads(chunk.coord, &samples, table);
    // The chunk's sign-pruned tape covers all its samples: when it is one leaf, the solid
    // is that leaf along every edge here.
    let only = chunk.tape.sole_leaf();
    // In parallel within the chunk too: a small model has fewer chunks than a few per core.
    let crossings: Vec<EdgeCrossing> = quads
        .par_iter()
        .map(|q| {
            let start = q.start();
            let mut end = start;
            end[q.axis()] += 1;
            refine::edge_crossing_of(
                tracer,
                field,
                only,
                grid.point(start),
                grid.point(end),
                q.start_inside,
            )
        })
        .collect();
    let bisected = crossings.iter().filter(|c| c.leaf.is_none()).count() as u64;
    let mut result = ChunkResult {
        traced: crossings.len() as u64,
        quads,
        crossings,
        seeds,
        evaluated: samples.evaluated,
        bisected,
        thin: Vec::new(),
        flips: Vec::new(),
    };
    if flips.is_empty() {
        thin_features(grid, tracer, chunk, &samples, &mut result);
    }
    result
}

fn apply_flips(samples: &mut sparse::ChunkSamples, coord: [u32; 3], flips: &[u64]) {
    for k in 0..SIDE {
        for j in 0..SIDE {
            for i in 0..SIDE {
                let key = point_key(global_sample(coord, [i, j, k]));
                if flips.binary_search(&key).is_ok() {
                    let v = &mut samples.values[linear([i, j, k])];
                    *v = v.abs().max(f64::MIN_POSITIVE);
                }
            }
        }
    }
}

/// Same-sign edges the Lipschitz bound cannot clear are first bounded by the chunk's tape
/// over the edge (exact for spheres and boxes), then covered by balls free of surface
/// ([`balls_cover`], which clears the edges near smooth surfaces whose bounds over boxes
/// are loose, such as a torus's): most are cleared there, and only the rest are traced.
/// Halvings of an edge [`balls_cover`] tries before leaving it to the tracer: at most
/// 2⁴ − 1 evaluations of the field, against one exact trace (a quartic for a torus).
const COVER_DEPTH: u32 = 4;

/// True if the open balls of radius `|f|` around points of the segment `a → b`, which hold
/// no surface since `|f|` never exceeds the distance to it (the field's contract, `sdf`),
/// cover the segment: the ends', or, halving up to `depth` times, those of midpoints whose
/// field has the ends' sign. A midpoint of the other sign is a thin feature: not covered.
fn balls_cover(
    f: &dyn Fn(DVec3) -> f64,
    (a, va): (DVec3, f64),
    (b, vb): (DVec3, f64),
    depth: u32,
) -> bool {
    if va.abs() + vb.abs() > a.distance(b) {
        return true;
    }
    if depth == 0 {
        return false;
    }
    let m = a.midpoint(b);
    let vm = f(m);
    (vm < 0.0) == (va < 0.0)
        && vm != 0.0
        && balls_cover(f, (a, va), (m, vm), depth - 1)
        && balls_cover(f, (m, vm), (b, vb), depth - 1)
}

fn thin_features(
    grid: &Grid,
    tracer: &Tracer<'_>,
    chunk: &SurfaceChunk<'_>,
    samples: &sparse::ChunkSamples,
    result: &mut ChunkResult,
) {
    let candidates = nets::thin_candidates(samples, chunk.coord, grid.h);
    let mut out = Intervals::new();
    for &(start, axis, va, vb) in &candidates {
        let a = grid.point(start);
        let mut e = start;
        e[axis] += 1;
        let b = grid.point(e);
        let range = chunk.tape.bound(&Aabb3 {
            min: a.min(b),
            max: a.max(b),
        });
        if range.lo > 0.0 || range.hi < 0.0 {
            continue;
        }
        if balls_cover(&|p| chunk.tape.distance(p), (a, va), (b, vb), COVER_DEPTH) {
            continue;
        }
        result.traced += 1;
        let ray = Ray::new(a, b - a);
        tracer.intervals(&ray, 0.0, 1.0, &mut out);
        for iv in &out {
            if !iv.enter.is_clipped() && !iv.exit.is_clipped() {
                let mid = ray.at(0.5 * (iv.enter.t + iv.exit.t));
                result.thin.push((mid.to_array(), iv.len() * grid.h));
            }
        }
        // A gap: the segment starts and ends inside but leaves the solid between.
        if out.len() >= 2 && va < 0.0 && vb < 0.0 {
            for w in out.windows(2) {
                let mid = ray.at(0.5 * (w[0].exit.t + w[1].enter.t));
                result
                    .thin
                    .push((mid.to_array(), (w[1].enter.t - w[0].exit.t) * grid.h));
            }
            result
                .flips
                .push(point_key(if va.abs() <= vb.abs() { start } else { e }));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::test_rng::Rng;

    /// The exact distance to the unit sphere.
    fn sphere(p: DVec3) -> f64 {
        p.length() - 1.0
    }

    #[test]
    fn balls_cover_a_segment_passing_near_a_sphere_and_not_one_through_its_cap() {
        let near = (DVec3::new(-0.5, 1.05, 0.0), DVec3::new(0.5, 1.05, 0.0));
        let through = (DVec3::new(-0.5, 0.95, 0.0), DVec3::new(0.5, 0.95, 0.0));
        for (a, b) in [near, through] {
            assert!(sphere(a) > 0.0 && sphere(b) > 0.0);
        }
        let cover = |(a, b): (DVec3, DVec3), depth| {
            balls_cover(&sphere, (a, sphere(a)), (b, sphere(b)), depth)
        };
        // 0.05 from the sphere at its middle: sixteenths of the unit segment are covered.
        assert!(!cover(near, 3));
        assert!(cover(near, 4));
        assert!(!cover(through, 8));
    }

    #[test]
    fn balls_never_cover_a_segment_that_crosses_the_sphere() {
        let mut rng = Rng(7);
        let (mut covered, mut crossing) = (0, 0);
        for _ in 0..200_000 {
            let a = rng.unit() * rng.range(0.9, 1.1);
            let b = a + rng.unit() * rng.range(0.01, 0.3);
            let (va, vb) = (sphere(a), sphere(b));
            if (va < 0.0) != (vb < 0.0) {
                continue;
            }
            // Nearest point of the segment to the centre.
            let t = (-a.dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            let crosses = va > 0.0 && a.lerp(b, t).length() < 1.0;
            let cleared = balls_cover(&sphere, (a, va), (b, vb), COVER_DEPTH);
            assert!(!(crosses && cleared), "{a} {b}");
            covered += cleared as u32;
            crossing += crosses as u32;
        }
        // Both kinds occur, and most same-sign segments are cleared without a trace.
        assert!(crossing > 100 && covered > 100_000, "{crossing} {covered}");
    }
}
