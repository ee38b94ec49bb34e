//! Sparse sampling: an octree over the grid's chunks that skips every box the interval
//! bound proves empty or full, and the sampling of one chunk near the surface with only the
//! primitives that reach it (Keeter 2020's pruning, through [`crate::sdf`]).
//!
//! The octree descends from the whole grid, pruning the tape to each node's box (the box
//! of its samples, one sample wider on every side, since a chunk reads one layer of its
//! neighbours: fast-surface-nets' padding); a node the bound proves empty or full is
//! dropped with all its chunks, and the surviving tape goes down to the children, so a
//! chunk's tape holds only the leaves that can matter there. Inside a chunk the same is
//! done once more per block of `BLOCK³` samples: a proven block is filled with the bound's
//! value (its sign is exact and its magnitude is a lower bound on the distance, which is all
//! the mesher uses), the others are evaluated. The cost therefore follows the surface area:
//! samples evaluated ∝ area / h². Knows nothing of triangles.

use super::grid::{CHUNK, Grid};
use crate::sdf::{PruneMode, Pruned, Tape};

/// Samples per block inside a chunk along each axis.
const BLOCK: usize = 4;
/// Samples per chunk along each axis.
pub const SIDE: usize = CHUNK as usize + 2;

/// A chunk the octree could not prove empty or full, with the tape that matters there.
pub struct SurfaceChunk<'a> {
    /// Chunk coordinates.
    pub coord: [u32; 3],
    pub tape: Tape<'a>,
}

/// The chunks near the surface, in lexicographic order of `(z, y, x)`.
pub fn surface_chunks<'a>(grid: &Grid, tape: Tape<'a>) -> Vec<SurfaceChunk<'a>> {
    let mut out = descend(grid, [0; 3], grid.chunks, tape);
    out.sort_by_key(|c| (c.coord[2], c.coord[1], c.coord[0]));
    out
}

fn descend<'a>(grid: &Grid, lo: [u32; 3], hi: [u32; 3], tape: Tape<'a>) -> Vec<SurfaceChunk<'a>> {
    let c = CHUNK as i64;
    let b = grid.sample_box(lo.map(|v| v as i64 * c - 1), hi.map(|v| v as i64 * c));
    let tape = match tape.prune(&b, PruneMode::Sign) {
        Pruned::Empty | Pruned::Full => return Vec::new(),
        Pruned::Tape(t) => t,
    };
    let extent = [0, 1, 2].map(|a| hi[a] - lo[a]);
    if extent == [1, 1, 1] {
        return vec![SurfaceChunk { coord: lo, tape }];
    }
    // Halve every axis longer than one chunk.
    let mut children = Vec::with_capacity(8);
    for corner in 0..8 {
        let mut clo = lo;
        let mut chi = hi;
        let mut skip = false;
        for a in 0..3 {
            let mid = lo[a] + extent[a] / 2;
            if extent[a] == 1 {
                if corner >> a & 1 == 1 {
                    skip = true;
                }
            } else if corner >> a & 1 == 0 {
                chi[a] = mid;
            } else {
                clo[a] = mid;
            }
        }
        if !skip {
            children.push((clo, chi));
        }
    }
    use rayon::prelude::*;
    children
        .into_par_iter()
        .flat_map_iter(|(clo, chi)| descend(grid, clo, chi, tape.clone()))
        .collect()
}

/// The samples of one chunk: `SIDE³` values, x fastest, sample `(i, j, k)` of the array at
/// global sample `coord·CHUNK − 1 + (i, j, k)`.
pub struct ChunkSamples {
    pub values: Vec<f64>,
    /// The sample lies in a block the bound proved empty or full (its value is the
    /// bound's, not the field's).
    pub proven: Vec<bool>,
    /// Samples where the field was evaluated.
    pub evaluated: u64,
}

/// The global sample of array index `(i, j, k)` of chunk `coord`.
#[inline]
pub fn global_sample(coord: [u32; 3], i: [usize; 3]) -> [i64; 3] {
    [0, 1, 2].map(|a| coord[a] as i64 * CHUNK as i64 - 1 + i[a] as i64)
}

#[inline]
pub fn linear(i: [usize; 3]) -> usize {
    i[0] + SIDE * (i[1] + SIDE * i[2])
}

/// Samples a chunk block by block.
pub fn sample_chunk(grid: &Grid, chunk: &SurfaceChunk<'_>) -> ChunkSamples {
    let n = SIDE * SIDE * SIDE;
    let mut values = vec![0.0; n];
    let mut proven = vec![false; n];
    let mut evaluated = 0u64;
    let mut points = Vec::with_capacity(BLOCK * BLOCK * BLOCK);
    let mut out = Vec::with_capacity(BLOCK * BLOCK * BLOCK);
    let starts: Vec<usize> = (0..SIDE).step_by(BLOCK).collect();
    for &k0 in &starts {
        for &j0 in &starts {
            for &i0 in &starts {
                let lo = [i0, j0, k0];
                let hi = lo.map(|v| (v + BLOCK).min(SIDE)); // exclusive
                // The block's box reaches one sample further, so every edge starting in the
                // block lies in it.
                let b = grid.sample_box(
                    global_sample(chunk.coord, lo),
                    global_sample(chunk.coord, hi.map(|v| v.min(SIDE - 1))),
                );
                let fill = match chunk.tape.prune(&b, PruneMode::Sign) {
                    Pruned::Empty | Pruned::Full => {
                        let r = chunk.tape.bound(&b);
                        Some(if r.lo > 0.0 { r.lo } else { r.hi })
                    }
                    Pruned::Tape(t) => {
                        points.clear();
                        for k in lo[2]..hi[2] {
                            for j in lo[1]..hi[1] {
                                for i in lo[0]..hi[0] {
                                    points.push(grid.point(global_sample(chunk.coord, [i, j, k])));
                                }
                            }
                        }
                        out.resize(points.len(), 0.0);
                        t.distances(&points, &mut out);
                        evaluated += points.len() as u64;
                        let mut it = out.iter();
                        for k in lo[2]..hi[2] {
                            for j in lo[1]..hi[1] {
                                for i in lo[0]..hi[0] {
                                    values[linear([i, j, k])] = *it.next().unwrap_or(&f64::NAN);
                                }
                            }
                        }
                        None
                    }
                };
                if let Some(v) = fill {
                    for k in lo[2]..hi[2] {
                        for j in lo[1]..hi[1] {
                            for i in lo[0]..hi[0] {
                                values[linear([i, j, k])] = v;
                                proven[linear([i, j, k])] = true;
                            }
                        }
                    }
                }
            }
        }
    }
    ChunkSamples {
        values,
        proven,
        evaluated,
    }
}
