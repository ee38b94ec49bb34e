//! The edge-collapse loop on both cores: the mesh cut into slabs that are simplified in
//! parallel, then the seams between them.
//!
//! The loop itself ([`super::collapse`]) is sequential, and on a grid mesh of a million
//! triangles it was nine tenths of `csgkit mesh`'s time with one core idle. Here the
//! vertices are cut into slabs of equal width across the longest axis of their box
//! ([`slab_count`] of them). Pass 1 simplifies each slab's own triangles (those with all three vertices
//! in it) as a mesh of its own, in parallel: a vertex with a triangle outside its slab lies
//! on an open edge there, which the loop freezes, so no collapse reaches across a seam and
//! the slabs never touch each other's vertices. Pass 2 runs the loop once more on the
//! result with every vertex frozen but the seams' vertices and their neighbours, one
//! connected region of those at a time ([`regions`]: about one per seam), in parallel
//! again, so the seams simplify too. (Slabs halfway between pass 1's do not do for pass
//! 2: a large flat triangle next to a seam reaches across them and freezes the seam.)
//!
//! Every collapse in either pass is accepted by the same exact-surface test within the
//! same budgets (pass 2 reads the budgets pass 1 merged), so the guarantees of
//! [`super::collapse::decimate`] hold for the result; the quadrics of pass 2 are rebuilt
//! from pass 1's triangles, which only orders and places its few collapses. The slabs
//! depend on the positions alone, never on the thread count, so the bytes are the same on
//! any machine. A mesh that would have fewer than three slabs runs the plain loop.
//!
//! Knows the mesh as indices and positions; the rest is the loop's.

use glam::DVec3;
use rayon::prelude::*;

use super::collapse::{Outcome, decimate};
use super::exact::Exact;
use crate::csg::bounds::Aabb3;

/// Fewest vertices per slab: below this the seams' share of the work grows.
pub const MIN_BLOCK_VERTICES: usize = 20_000;
/// Most slabs (enough for load balance on many cores; more only adds seams).
pub const MAX_BLOCKS: usize = 32;
/// Fewest cells across a slab.
pub const MIN_SLAB_CELLS: f64 = 16.0;

/// The number of slabs for a mesh of `vertices` vertices whose box is `extent` long on its
/// longest axis, meshed with cells of size `h`: one per [`MIN_BLOCK_VERTICES`], at most
/// [`MAX_BLOCKS`], each at least [`MIN_SLAB_CELLS`] wide (so that the seams' strips of
/// unsimplified triangles are a small part of a slab). Under 3, the plain loop runs.
pub fn slab_count(vertices: usize, extent: f64, h: f64) -> usize {
    let widest = (extent / (MIN_SLAB_CELLS * h)).floor();
    let widest = if widest >= 1.0 { widest as usize } else { 1 };
    (vertices / MIN_BLOCK_VERTICES)
        .clamp(1, MAX_BLOCKS)
        .min(widest)
}

/// [`decimate`] in parallel slabs and then across their seams (module docs); the same
/// contract and the same [`Outcome`].
pub fn decimate_in_blocks(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    keys: &[u32],
    frozen: &[bool],
    surface: &Exact<'_, '_>,
    budget: &[f64],
) -> Outcome {
    let Aabb3 { min: lo, max: hi } = Aabb3::from_points(positions.iter().copied());
    let axis = longest_axis(lo, hi);
    let k = slab_count(positions.len(), hi[axis] - lo[axis], surface.h);
    let plain = || decimate(positions, triangles, keys, frozen, surface, budget);
    if k <= 2 {
        return plain();
    }
    let slab = slab_by_cuts(positions, axis, &cuts(lo[axis], hi[axis], k));
    let in_slab: Vec<Option<u32>> = triangles
        .iter()
        .map(|t| slab_of_triangle(t, &slab))
        .collect();
    let first = pass_in_groups(
        positions, triangles, keys, frozen, surface, budget, &in_slab, k,
    );
    if !whole(&first) {
        return plain();
    }
    let keys1: Vec<u32> = first.source.iter().map(|&t| keys[t as usize]).collect();
    let frozen1 = away_from_seams(&first, triangles, &in_slab, frozen);
    let (in_region, regions) = regions(&first.triangles, &frozen1);
    let second = pass_in_groups(
        &first.positions,
        &first.triangles,
        &keys1,
        &frozen1,
        surface,
        &first.budget,
        &in_region,
        regions,
    );
    if !whole(&second) {
        return plain();
    }
    Outcome {
        source: second
            .source
            .iter()
            .map(|&t| first.source[t as usize])
            .collect(),
        merged_into: first
            .merged_into
            .iter()
            .map(|&v| {
                second
                    .merged_into
                    .get(v as usize)
                    .copied()
                    .unwrap_or(u32::MAX)
            })
            .collect(),
        collapses: first.collapses + second.collapses,
        flat_collapses: first.flat_collapses + second.flat_collapses,
        refused_exact: first.refused_exact + second.refused_exact,
        ..second
    }
}

/// True if every corner of every triangle has an output vertex. Frozen vertices keep a
/// triangle in every group that holds them (a collapse only removes the two triangles of
/// its edge, whose other corners keep the rest of their stars), so this holds; were it
/// ever not to, the plain loop's result stands instead of a broken mesh.
fn whole(o: &Outcome) -> bool {
    o.triangles
        .iter()
        .all(|t| t.iter().all(|&v| (v as usize) < o.positions.len()))
}

/// The longest axis of a box.
fn longest_axis(lo: DVec3, hi: DVec3) -> usize {
    let extent = hi - lo;
    if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    }
}

/// The offset of the cuts, in slab widths: an irrational fraction, so that a cut does not
/// fall on a face at a round coordinate (the middle of a symmetric part), where all of the
/// face would lie on the seam.
const CUT_OFFSET: f64 = 0.381_966_011_250_105;

/// `k − 1` coordinates along the axis from `lo` to `hi` that cut it into `k` slabs of
/// width `w = (hi − lo)/k`, at `lo + (j + CUT_OFFSET)·w`. Equal widths rather than equal
/// vertex counts: a face across the axis holds many vertices at one coordinate, and cuts
/// by count crowded there, a few cells apart.
fn cuts(lo: f64, hi: f64, k: usize) -> Vec<f64> {
    let w = (hi - lo) / k as f64;
    (0..k - 1)
        .map(|j| lo + (j as f64 + CUT_OFFSET) * w)
        .collect()
}

/// Pass 2's regions: the connected parts of the free vertices (`frozen` false), joined by
/// the triangles' edges, numbered in order of their least vertex; each triangle's region
/// is that of its free vertices (all in one, since an edge joins them), `None` if it has
/// none. Every triangle around a free vertex is in its region, so regions simplify apart.
fn regions(triangles: &[[u32; 3]], frozen: &[bool]) -> (Vec<Option<u32>>, usize) {
    fn root(parent: &mut [u32], mut v: u32) -> u32 {
        while parent[v as usize] != v {
            let up = parent[parent[v as usize] as usize];
            parent[v as usize] = up;
            v = up;
        }
        v
    }
    let free = |v: u32| !frozen[v as usize];
    let mut parent: Vec<u32> = (0..frozen.len() as u32).collect();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if free(a) && free(b) {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                // The smaller index as the root: the root is the region's least vertex.
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
    }
    let mut id = vec![u32::MAX; frozen.len()];
    let mut count = 0;
    for v in 0..frozen.len() as u32 {
        if free(v) && root(&mut parent, v) == v {
            id[v as usize] = count;
            count += 1;
        }
    }
    let region = triangles
        .iter()
        .map(|t| {
            t.iter()
                .find(|&&v| free(v))
                .map(|&v| id[root(&mut parent, v) as usize])
        })
        .collect();
    (region, count as usize)
}

/// Each point's slab: the number of cuts at or below its coordinate (a pure function of
/// the positions, whatever the thread count).
fn slab_by_cuts(positions: &[DVec3], axis: usize, cuts: &[f64]) -> Vec<u32> {
    positions
        .par_iter()
        .map(|p| cuts.partition_point(|&c| c <= p[axis]) as u32)
        .collect()
}

/// The slab of a triangle whose corners share one, else `None` (a seam triangle).
fn slab_of_triangle(t: &[u32; 3], slab: &[u32]) -> Option<u32> {
    let s = slab[t[0] as usize];
    (slab[t[1] as usize] == s && slab[t[2] as usize] == s).then_some(s)
}

/// One group (a slab in pass 1, a region in pass 2) as a mesh of its own: its triangles
/// (input indices) and its vertices (input indices, ascending), with the triangles
/// renumbered onto them.
struct GroupMesh {
    triangles: Vec<u32>,
    vertices: Vec<u32>,
    local: Vec<[u32; 3]>,
}

fn group_mesh(triangles: &[[u32; 3]], own: Vec<u32>) -> GroupMesh {
    let mut vertices: Vec<u32> = own.iter().flat_map(|&t| triangles[t as usize]).collect();
    vertices.sort_unstable();
    vertices.dedup();
    // Input vertex → local index, through a sorted search (a full-size map per group would
    // be k copies of the vertex count).
    let local_of = |v: u32| vertices.binary_search(&v).expect("a slab vertex") as u32;
    let local = own
        .iter()
        .map(|&t| triangles[t as usize].map(local_of))
        .collect();
    GroupMesh {
        triangles: own,
        vertices,
        local,
    }
}

/// One pass: the triangles of every group (`group[t]`, `None` for none) simplified as a
/// mesh of their own, in parallel, and put together with the triangles of no group
/// (unchanged) into one outcome over the input's numbering.
#[allow(clippy::too_many_arguments)]
fn pass_in_groups(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    keys: &[u32],
    frozen: &[bool],
    surface: &Exact<'_, '_>,
    budget: &[f64],
    group: &[Option<u32>],
    count: usize,
) -> Outcome {
    let mut own: Vec<Vec<u32>> = vec![Vec::new(); count];
    let mut seam: Vec<u32> = Vec::new();
    for (i, g) in group.iter().enumerate() {
        match g {
            Some(s) => own[*s as usize].push(i as u32),
            None => seam.push(i as u32),
        }
    }
    let meshes: Vec<GroupMesh> = own.into_iter().map(|o| group_mesh(triangles, o)).collect();
    let outcomes: Vec<Outcome> = meshes
        .par_iter()
        .map(|m| {
            let pick = |v: &u32| *v as usize;
            let p: Vec<DVec3> = m.vertices.iter().map(|v| positions[pick(v)]).collect();
            let f: Vec<bool> = m
                .vertices
                .iter()
                .map(|v| frozen.get(pick(v)).copied().unwrap_or(false))
                .collect();
            let b: Vec<f64> = m.vertices.iter().map(|v| budget[pick(v)]).collect();
            let kk: Vec<u32> = m.triangles.iter().map(|&t| keys[t as usize]).collect();
            decimate(&p, &m.local, &kk, &f, surface, &b)
        })
        .collect();
    assemble(positions, triangles, budget, &meshes, outcomes, &seam)
}

/// The groups' outcomes and the other triangles as one outcome: output vertices group by
/// group, then the input vertices no group holds (those only the other triangles use).
fn assemble(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    budget: &[f64],
    meshes: &[GroupMesh],
    outcomes: Vec<Outcome>,
    seam: &[u32],
) -> Outcome {
    let mut out = Outcome {
        merged_into: vec![u32::MAX; positions.len()],
        ..Outcome::default()
    };
    let mut held = vec![false; positions.len()];
    for (m, o) in meshes.iter().zip(outcomes) {
        // The global index of each of the group's output vertices. A frozen vertex on the
        // edge of two groups (pass 2's regions can share one) is held by both: it stays
        // itself in each, and takes the global index the first group gave it.
        let mut global = vec![u32::MAX; o.positions.len()];
        for (&v, &into) in m.vertices.iter().zip(&o.merged_into) {
            if into != u32::MAX && held[v as usize] {
                global[into as usize] = out.merged_into[v as usize];
            }
        }
        for (j, g) in global.iter_mut().enumerate() {
            if *g == u32::MAX {
                *g = out.positions.len() as u32;
                out.positions.push(o.positions[j]);
                out.budget.push(o.budget[j]);
            }
        }
        for (&v, &into) in m.vertices.iter().zip(&o.merged_into) {
            held[v as usize] = true;
            // A vertex left with no triangle has no output vertex (as in `decimate`).
            out.merged_into[v as usize] = global.get(into as usize).copied().unwrap_or(u32::MAX);
        }
        out.triangles
            .extend(o.triangles.iter().map(|t| t.map(|w| global[w as usize])));
        out.source
            .extend(o.source.iter().map(|&t| m.triangles[t as usize]));
        out.collapses += o.collapses;
        out.flat_collapses += o.flat_collapses;
        out.refused_exact += o.refused_exact;
    }
    for (v, into) in out.merged_into.iter_mut().enumerate() {
        if !held[v] {
            *into = out.positions.len() as u32;
            out.positions.push(positions[v]);
            out.budget.push(budget[v]);
        }
    }
    for &t in seam {
        // Seam vertices were frozen in their slabs: each is its own output vertex.
        out.triangles
            .push(triangles[t as usize].map(|v| out.merged_into[v as usize]));
        out.source.push(t);
    }
    out
}

/// Pass 2's frozen vertices (over pass 1's output): all but the seam triangles' vertices
/// and their neighbours, and those the caller froze.
fn away_from_seams(
    first: &Outcome,
    triangles: &[[u32; 3]],
    in_slab: &[Option<u32>],
    frozen: &[bool],
) -> Vec<bool> {
    let n = first.positions.len();
    let mut near = vec![false; n];
    for (t, s) in triangles.iter().zip(in_slab) {
        if s.is_none() {
            for &v in t {
                if let Some(w) = near.get_mut(first.merged_into[v as usize] as usize) {
                    *w = true;
                }
            }
        }
    }
    let mut ring = near.clone();
    for t in &first.triangles {
        if t.iter().any(|&v| near[v as usize]) {
            for &v in t {
                ring[v as usize] = true;
            }
        }
    }
    let mut out: Vec<bool> = ring.iter().map(|&r| !r).collect();
    for (v, &f) in frozen.iter().enumerate() {
        if f && let Some(w) = out.get_mut(first.merged_into[v] as usize) {
            *w = true;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuts_make_slabs_of_equal_width_off_the_middle() {
        let first = cuts(-1.0, 3.0, 8);
        assert_eq!(first.len(), 7);
        // Slabs of width 0.5, offset by CUT_OFFSET of a slab.
        for (j, c) in first.iter().enumerate() {
            assert!((c - (-1.0 + 0.5 * (j as f64 + CUT_OFFSET))).abs() < 1e-12);
        }
        // No cut at the middle of the box, where a symmetric part has a face.
        assert!(first.iter().all(|&c| (c - 1.0).abs() > 0.05));
        let points: Vec<DVec3> = [-1.0, -0.81, -0.8, 1.0, 3.0]
            .map(|x| DVec3::new(x, 0.0, 0.0))
            .to_vec();
        let b = Aabb3::from_points(points.iter().copied());
        assert_eq!(longest_axis(b.min, b.max), 0);
        // A point on a cut goes to the slab above it.
        let on_cut = -1.0 + 0.5 * CUT_OFFSET;
        let slab = slab_by_cuts(&[DVec3::new(on_cut, 0.0, 0.0)], 0, &first);
        assert_eq!(slab, [1]);
        assert_eq!(slab_by_cuts(&points, 0, &first), [0, 0, 1, 4, 7]);
    }

    #[test]
    fn regions_are_the_connected_parts_of_the_free_vertices() {
        // A strip of triangles 0-1-2, 1-2-3, 2-3-4, 3-4-5, 4-5-6 with vertex 3 frozen: the
        // free vertices 0, 1, 2 and 4, 5, 6 are still joined by the edge 2-4.
        let strip = [[0, 1, 2], [1, 3, 2], [2, 3, 4], [3, 5, 4], [4, 5, 6]];
        let mut frozen = vec![false; 7];
        frozen[3] = true;
        let (region, count) = regions(&strip, &frozen);
        assert_eq!(count, 1);
        assert!(region.iter().all(|r| *r == Some(0)));
        // Freezing 2 and 3 as well cuts the strip in two; the triangle 2-3-4 belongs with
        // 4, and a triangle of frozen vertices alone with none.
        frozen[2] = true;
        let (region, count) = regions(&strip, &frozen);
        assert_eq!(count, 2);
        assert_eq!(region, [Some(0), Some(0), Some(1), Some(1), Some(1)]);
        let (region, _) = regions(&[[2, 3, 3]], &frozen);
        assert_eq!(region, [None]);
    }

    #[test]
    fn slab_count_follows_the_vertex_count_and_the_width() {
        let wide = 1e6;
        assert_eq!(slab_count(1, wide, 1.0), 1);
        assert_eq!(slab_count(2 * MIN_BLOCK_VERTICES - 1, wide, 1.0), 1);
        assert_eq!(slab_count(5 * MIN_BLOCK_VERTICES, wide, 1.0), 5);
        assert_eq!(slab_count(usize::MAX / 2, wide, 1.0), MAX_BLOCKS);
        // 64 cells long: four slabs of 16 cells at most, however many vertices.
        assert_eq!(slab_count(usize::MAX / 2, 64.0, 1.0), 4);
        assert_eq!(slab_count(usize::MAX / 2, 0.0, 1.0), 1);
    }
}
