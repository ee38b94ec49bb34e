//! Which sign-changing edges of a grid cell belong to one sheet of surface: the cell's
//! vertex is split into one vertex per sheet, so a cell holding two sheets does not glue
//! them together (the dual of marching cubes: Nielson, "Dual Marching Cubes", 2004;
//! Schaefer, Ju & Warren, "Manifold Dual Contouring", 2007).
//!
//! Corners are numbered `x + 2y + 4z` (bit set = inside). Edge `4a + u + 2v` runs along
//! axis `a` from the corner whose other two coordinates, in the order `(a+1, a+2) mod 3`,
//! are `(u, v)`. On each face the surface curve joins its sign-changing edges in pairs; a
//! face with alternating corners (an ambiguous face) is resolved by one fixed rule that
//! depends only on that face's corners, so the two cells sharing it agree: **inside
//! corners are separated** (the solid is 6-connected across a face). This is also what
//! makes boxes touching along an edge, and tangent spheres, separate shells. The sheets of
//! a cell are the connected components of its edges under these pairings.
//!
//! Knows nothing but cube combinatorics.

/// No sheet: the edge does not change sign.
pub const NO_SHEET: u8 = u8::MAX;

/// The sheet of each of the 12 edges of a cell, for every corner configuration.
pub struct SheetTable {
    sheet: [[u8; 12]; 256],
    count: [u8; 256],
}

/// The corner at the start of edge `e` and at its end.
pub fn edge_corners(e: usize) -> (usize, usize) {
    let a = e / 4;
    let (u, v) = (e & 1, (e >> 1) & 1);
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    let start = (u << b) | (v << c);
    (start, start | (1 << a))
}

/// The edge along axis `a` starting at corner `start` (whose `a` bit is 0).
pub fn edge_index(a: usize, start: usize) -> usize {
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    4 * a + ((start >> b) & 1) + 2 * ((start >> c) & 1)
}

impl SheetTable {
    #[allow(clippy::needless_range_loop)]
    pub fn new() -> SheetTable {
        let mut sheet = [[NO_SHEET; 12]; 256];
        let mut count = [0u8; 256];
        for config in 0..256usize {
            let inside = |corner: usize| config >> corner & 1 == 1;
            let changes = |e: usize| {
                let (s, t) = edge_corners(e);
                inside(s) != inside(t)
            };
            let mut parent: [usize; 12] = std::array::from_fn(|i| i);
            fn find(p: &mut [usize; 12], mut i: usize) -> usize {
                while p[i] != i {
                    p[i] = p[p[i]];
                    i = p[i];
                }
                i
            }
            let join = |p: &mut [usize; 12], a: usize, b: usize| {
                let (ra, rb) = (find(p, a), find(p, b));
                p[ra] = rb;
            };
            for f in 0..3 {
                for side in 0..2 {
                    let (b, c) = ((f + 1) % 3, (f + 2) % 3);
                    // The face's corners in cyclic order and the edge after each.
                    let base = side << f;
                    let ring = [base, base | 1 << b, base | 1 << b | 1 << c, base | 1 << c];
                    let ring_edge = |i: usize| {
                        let (p, q) = (ring[i], ring[(i + 1) % 4]);
                        let axis = if (p ^ q) == 1 << b { b } else { c };
                        edge_index(axis, p.min(q))
                    };
                    let edges: Vec<usize> = (0..4).map(ring_edge).filter(|&e| changes(e)).collect();
                    match edges.len() {
                        2 => join(&mut parent, edges[0], edges[1]),
                        4 => {
                            // Separate each inside corner: join the two edges at it.
                            for i in 0..4 {
                                if inside(ring[i]) {
                                    join(&mut parent, ring_edge((i + 3) % 4), ring_edge(i));
                                }
                            }
                        }
                        _ => {}
                    }
                }
            }
            let mut roots: Vec<usize> = Vec::new();
            for e in 0..12 {
                if changes(e) {
                    let r = find(&mut parent, e);
                    let id = match roots.iter().position(|&x| x == r) {
                        Some(i) => i,
                        None => {
                            roots.push(r);
                            roots.len() - 1
                        }
                    };
                    sheet[config][e] = id as u8;
                }
            }
            count[config] = roots.len() as u8;
        }
        SheetTable { sheet, count }
    }

    /// The sheet edge `e` belongs to in a cell with corner configuration `config`.
    pub fn sheet(&self, config: u8, e: usize) -> u8 {
        self.sheet[config as usize][e]
    }

    /// The number of sheets in the cell.
    pub fn count(&self, config: u8) -> u8 {
        self.count[config as usize]
    }

    /// The edges of one sheet.
    pub fn edges_of(&self, config: u8, sheet: u8) -> impl Iterator<Item = usize> + '_ {
        (0..12).filter(move |&e| self.sheet[config as usize][e] == sheet)
    }
}

impl Default for SheetTable {
    fn default() -> SheetTable {
        SheetTable::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_inside_corner_is_one_sheet_of_three_edges() {
        let t = SheetTable::new();
        for corner in 0..8 {
            let config = 1u8 << corner;
            assert_eq!(t.count(config), 1);
            assert_eq!(t.edges_of(config, 0).count(), 3);
            assert_eq!(t.count(!config), 1);
        }
    }

    #[test]
    fn diagonal_corners_of_a_face_are_two_sheets() {
        let t = SheetTable::new();
        // Corners 0 and 3 (x=y=1) on the bottom face, and the opposite corners of the cube.
        assert_eq!(t.count(0b0000_1001), 2);
        assert_eq!(t.count(0b1000_0001), 2);
        // Complement: the outside corners are connected across the face, so one sheet.
        assert_eq!(t.count(!0b0000_1001), 1);
    }

    #[test]
    fn sheet_counts_are_at_most_four_and_every_changing_edge_has_one() {
        let t = SheetTable::new();
        for config in 0..=255u8 {
            assert!(t.count(config) <= 4);
            for e in 0..12 {
                let (s, u) = edge_corners(e);
                let changes = (config >> s & 1) != (config >> u & 1);
                assert_eq!(changes, t.sheet(config, e) != NO_SHEET);
            }
        }
    }
}
