//! The adapter to fast-surface-nets (its only user): one chunk's samples in, the chunk's
//! quads out, each named by its grid edge and its four cells' sheet vertices (global keys,
//! so chunk seams weld by key).
//!
//! fast-surface-nets' padding rule: a chunk of `C` cells samples `C + 2` points per axis
//! starting one sample before its first cell, and is meshed with `min = 0`, `max = C + 1`;
//! it emits no quad on the positive boundary of the array, and none on the negative
//! boundary layer, so every grid edge's quad comes from exactly one chunk. Its vertex
//! positions and normals (from the sampled field) are not used: the crate tells which
//! cells are on the surface and which grid edges carry a quad; the vertex of each sheet of
//! each cell is placed on the exact surface afterwards (`refine`). Sample values are passed
//! as f32 with their sign kept (a tiny negative value does not round to 0, which the crate
//! counts as outside).

use fast_surface_nets::ndshape::RuntimeShape;
use fast_surface_nets::{SurfaceNetsBuffer, surface_nets};
use std::cell::RefCell;

use super::grid::{edge_key, key_point, vertex_key};
use super::sparse::{ChunkSamples, SIDE, global_sample, linear};
use super::topology::{SheetTable, edge_index};

/// One quad of the dual mesh: the grid edge it crosses and its four vertices.
#[derive(Debug, Clone, Copy)]
pub struct RawQuad {
    /// The key of the grid edge ([`edge_key`]): its start sample and axis, packed (48
    /// bytes a quad instead of 72, for the millions a large model holds twice over).
    pub edge: u64,
    /// The start of the edge is inside (the quad faces +axis).
    pub start_inside: bool,
    /// Vertex keys, counter-clockwise seen from outside.
    pub ring: [u64; 4],
}

impl RawQuad {
    /// The edge's global sample at its start.
    pub fn start(&self) -> [i64; 3] {
        key_point(self.edge >> 2)
    }

    /// The edge's axis.
    pub fn axis(&self) -> usize {
        (self.edge & 3) as usize
    }
}

/// A surface vertex: its key and the corner configuration of its cell.
pub type VertexSeed = (u64, u8);

thread_local! {
    static BUFFER: RefCell<(SurfaceNetsBuffer, Vec<f32>)> = RefCell::new(Default::default());
}

/// The quads of one chunk and the vertices they use.
pub fn chunk_quads(
    coord: [u32; 3],
    samples: &ChunkSamples,
    table: &SheetTable,
) -> (Vec<RawQuad>, Vec<VertexSeed>) {
    BUFFER.with(|cell| {
        let (buffer, f32s) = &mut *cell.borrow_mut();
        f32s.clear();
        f32s.extend(samples.values.iter().map(|&v| {
            let f = v as f32;
            if v < 0.0 && f >= 0.0 {
                -f32::MIN_POSITIVE
            } else if v.is_nan() {
                1.0
            } else {
                f
            }
        }));
        let side = SIDE as u32;
        let shape = RuntimeShape::<u32, 3>::new([side, side, side]);
        surface_nets(f32s, &shape, [0; 3], [side - 1; 3], buffer);
        let inside = |i: [usize; 3]| samples.values[linear(i)] < 0.0;
        let config = |c: [usize; 3]| -> u8 {
            let mut k = 0u8;
            for corner in 0..8 {
                let p = [
                    c[0] + (corner & 1),
                    c[1] + (corner >> 1 & 1),
                    c[2] + (corner >> 2 & 1),
                ];
                if inside(p) {
                    k |= 1 << corner;
                }
            }
            k
        };
        let mut quads = Vec::with_capacity(buffer.indices.len() / 6);
        let mut seeds = Vec::with_capacity(buffer.surface_points.len());
        for q in buffer.indices.chunks_exact(6) {
            let mut cells: [[u32; 3]; 4] = [[0; 3]; 4];
            let mut n = 0;
            for &v in q {
                let p = buffer.surface_points[v as usize];
                if !cells[..n].contains(&p) && n < 4 {
                    cells[n] = p;
                    n += 1;
                }
            }
            if n != 4 {
                continue;
            }
            // The axis along which all four cells agree is the edge's axis.
            let Some(a) = (0..3).find(|&a| cells.iter().all(|c| c[a] == cells[0][a])) else {
                continue;
            };
            let (b, c) = ((a + 1) % 3, (a + 2) % 3);
            let mut p1 = cells[0];
            for cl in &cells {
                p1[b] = p1[b].max(cl[b]);
                p1[c] = p1[c].max(cl[c]);
            }
            let start = p1.map(|v| v as usize);
            let mut end = start;
            end[a] += 1;
            let start_inside = inside(start);
            if start_inside == inside(end) {
                continue;
            }
            // The four cells around the edge: (0,0), (−b), (−b−c), (−c), each with the
            // edge's position among its corners.
            let around = [(0, 0), (1, 0), (1, 1), (0, 1)];
            let mut ring = [0u64; 4];
            for (slot, &(db, dc)) in around.iter().enumerate() {
                let mut cell = start;
                cell[b] -= db;
                cell[c] -= dc;
                let k = config(cell);
                let corner = (db << b) | (dc << c);
                let sheet = table.sheet(k, edge_index(a, corner));
                let key = vertex_key(global_sample(coord, cell), sheet);
                ring[slot] = key;
                seeds.push((key, k));
            }
            if !start_inside {
                ring.reverse();
            }
            quads.push(RawQuad {
                edge: edge_key(global_sample(coord, start), a),
                start_inside,
                ring,
            });
        }
        (quads, seeds)
    })
}

/// Same-sign edges starting in the chunk's own cells (global samples `coord·C ..
/// coord·C + C − 1`) on which the field's Lipschitz bound allows a zero: `|f(a)| + |f(b)|
/// ≤ h`. The exact tracer decides whether a thin feature crosses them.
pub fn thin_candidates(
    samples: &ChunkSamples,
    coord: [u32; 3],
    h: f64,
) -> Vec<([i64; 3], usize, f64, f64)> {
    let mut out = Vec::new();
    let limit = h * (1.0 + 1e-9);
    for k in 1..SIDE - 1 {
        for j in 1..SIDE - 1 {
            for i in 1..SIDE - 1 {
                let s = [i, j, k];
                let li = linear(s);
                if samples.proven[li] {
                    continue;
                }
                let va = samples.values[li];
                for a in 0..3 {
                    let mut e = s;
                    e[a] += 1;
                    let vb = samples.values[linear(e)];
                    if (va < 0.0) == (vb < 0.0) && va.abs() + vb.abs() <= limit {
                        out.push((global_sample(coord, s), a, va, vb));
                    }
                }
            }
        }
    }
    out
}
