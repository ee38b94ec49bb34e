//! Edges, vertex fans and shells of a triangle mesh over welded vertices (the definitions
//! are the parent module's).
//!
//! Everything is found from the corners grouped by vertex (a counting sort: two linear
//! passes), where sorting every directed side and every corner cost three comparison
//! sorts of some 30 million entries on a ten-million-triangle mesh: the sides of an edge
//! `lo < hi` are the sides met at `lo`'s corners whose other end is `hi`, and a vertex's
//! fans and shells are read off its own corners. Triangles and shells come out numbered
//! as before, edges in `(lo, hi)` order. Knows nothing of coordinates.

use smallvec::SmallVec;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum EdgeKind {
    Manifold,
    Open,
    NonManifold,
    Misoriented,
}

/// An edge that is not manifold: open, used by more than two triangles, or misoriented.
#[derive(Debug, Clone)]
pub(super) struct Edge {
    pub(super) lo: u32,
    pub(super) hi: u32,
    pub(super) uses: usize,
    pub(super) kind: EdgeKind,
}

#[derive(Debug, Clone, Default)]
pub(super) struct Shell {
    pub(super) triangles: Vec<usize>,
    pub(super) vertices: usize,
    pub(super) edges: usize,
    /// Closed, every edge manifold and consistently oriented.
    pub(super) sound: bool,
}

impl Shell {
    pub(super) fn genus(&self) -> i64 {
        let chi = self.vertices as i64 - self.edges as i64 + self.triangles.len() as i64;
        (2 - chi) / 2
    }
}

/// Edges, fans and shells of the valid triangles (with a repeated vertex left out).
pub(super) struct Topology {
    /// The edges that are not manifold, in `(lo, hi)` order.
    pub(super) bad_edges: Vec<Edge>,
    /// Vertices with more than one fan, and the count.
    pub(super) pinched_vertices: Vec<(u32, usize)>,
    pub(super) shells: Vec<Shell>,
    pub(super) vertex_count: usize,
}

struct UnionFind(Vec<u32>);

impl UnionFind {
    fn new(n: usize) -> UnionFind {
        UnionFind((0..n as u32).collect())
    }
    fn find(&mut self, mut x: u32) -> u32 {
        while self.0[x as usize] != x {
            let up = self.0[self.0[x as usize] as usize];
            self.0[x as usize] = up;
            x = up;
        }
        x
    }
    fn union(&mut self, a: u32, b: u32) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b) as usize] = a.min(b);
        }
    }
}

/// The triangles the topology and the fan proofs read: `tris` with those that repeat a
/// vertex left out (`None`), which name no edge or fan of their own.
pub(super) fn usable(tris: &[Option<[u32; 3]>]) -> Vec<Option<[u32; 3]>> {
    tris.iter()
        .map(|t| t.filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0]))
        .collect()
}

/// The corners (`3·triangle + k`) at each vertex: `corners[start[v]..start[v + 1]]`, by
/// increasing corner. Built once and read by both the topology and the fan proofs.
pub(super) struct CornersByVertex {
    start: Vec<u32>,
    corners: Vec<u32>,
}

impl CornersByVertex {
    pub(super) fn new(tris: &[Option<[u32; 3]>]) -> CornersByVertex {
        let vertices = tris.iter().flatten().flatten().max().map_or(0, |&v| v + 1);
        let mut start = vec![0u32; vertices as usize + 1];
        for t in tris.iter().flatten() {
            for &v in t {
                start[v as usize + 1] += 1;
            }
        }
        for v in 0..vertices as usize {
            start[v + 1] += start[v];
        }
        let mut next = start.clone();
        let mut corners = vec![0u32; start[vertices as usize] as usize];
        for (i, t) in tris.iter().enumerate() {
            let Some(t) = t else { continue };
            for (k, &v) in t.iter().enumerate() {
                corners[next[v as usize] as usize] = 3 * i as u32 + k as u32;
                next[v as usize] += 1;
            }
        }
        CornersByVertex { start, corners }
    }

    pub(super) fn vertices(&self) -> usize {
        self.start.len() - 1
    }

    pub(super) fn at(&self, v: usize) -> &[u32] {
        &self.corners[self.start[v] as usize..self.start[v + 1] as usize]
    }
}

/// A side of a triangle met at its corner of `lo`: the other end `hi > lo`, the triangle,
/// the corner of `lo` in it, and whether the triangle runs the side `lo → hi`.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Side {
    hi: u32,
    tri: u32,
    lo_corner: u8,
    forward: bool,
}

impl Topology {
    /// `usable` from [`usable`] over welded vertices (`None` for invalid triangles),
    /// `by_vertex` its corners. Fewer than 2³²/3 triangles (corners are numbered in `u32`).
    pub(super) fn build(usable: &[Option<[u32; 3]>], by_vertex: &CornersByVertex) -> Topology {
        let mut shells_uf = UnionFind::new(usable.len());
        let mut fans_uf = UnionFind::new(usable.len() * 3);
        let mut bad_edges = Vec::new();
        // Per edge, in order: a triangle of it (all its triangles end up in one shell).
        let mut edge_triangle: Vec<u32> = Vec::new();
        let mut on_bad_edge: Vec<u32> = Vec::new();
        let mut sides: SmallVec<[Side; 16]> = SmallVec::new();
        for lo in 0..by_vertex.vertices() {
            sides.clear();
            for &c in by_vertex.at(lo) {
                let (tri, k) = (c / 3, (c % 3) as usize);
                let t = usable[tri as usize].expect("corners come from usable triangles");
                let side = |hi: u32, forward: bool| Side {
                    hi,
                    tri,
                    lo_corner: k as u8,
                    forward,
                };
                let (next, prev) = (t[(k + 1) % 3], t[(k + 2) % 3]);
                if next > lo as u32 {
                    sides.push(side(next, true));
                }
                if prev > lo as u32 {
                    sides.push(side(prev, false));
                }
            }
            sides.sort_unstable();
            for group in sides.chunk_by(|a, b| a.hi == b.hi) {
                let hi = group[0].hi;
                for s in &group[1..] {
                    shells_uf.union(group[0].tri, s.tri);
                }
                let kind = match group.len() {
                    1 => EdgeKind::Open,
                    2 if group[0].forward == group[1].forward => EdgeKind::Misoriented,
                    2 => EdgeKind::Manifold,
                    _ => EdgeKind::NonManifold,
                };
                if group.len() == 2 {
                    join_fans(&mut fans_uf, usable, hi, group[0], group[1]);
                } else if group.len() > 2 {
                    on_bad_edge.extend([lo as u32, hi]);
                }
                if kind != EdgeKind::Manifold {
                    bad_edges.push((
                        Edge {
                            lo: lo as u32,
                            hi,
                            uses: group.len(),
                            kind,
                        },
                        group[0].tri,
                    ));
                }
                edge_triangle.push(group[0].tri);
            }
        }
        on_bad_edge.sort_unstable();
        on_bad_edge.dedup();

        let (mut shells, shell_of_tri) = number_shells(usable, &mut shells_uf);
        for &t in &edge_triangle {
            shells[shell_of_tri[t as usize] as usize].edges += 1;
        }
        for (_, t) in &bad_edges {
            shells[shell_of_tri[*t as usize] as usize].sound = false;
        }
        let mut pinched_vertices = Vec::new();
        let mut vertex_count = 0;
        let mut seen: SmallVec<[u32; 16]> = SmallVec::new();
        for v in 0..by_vertex.vertices() {
            let corners = by_vertex.at(v);
            if corners.is_empty() {
                continue;
            }
            vertex_count += 1;
            // Distinct fans at the vertex, then distinct shells (each counts the vertex).
            seen.clear();
            seen.extend(corners.iter().map(|&c| fans_uf.find(c)));
            let fans = distinct(&mut seen);
            if fans > 1 && on_bad_edge.binary_search(&(v as u32)).is_err() {
                pinched_vertices.push((v as u32, fans));
            }
            seen.clear();
            seen.extend(corners.iter().map(|&c| shell_of_tri[(c / 3) as usize]));
            distinct(&mut seen);
            for &s in &seen {
                shells[s as usize].vertices += 1;
            }
        }
        Topology {
            bad_edges: bad_edges.into_iter().map(|(e, _)| e).collect(),
            pinched_vertices,
            shells,
            vertex_count,
        }
    }
}

/// The two triangles of a manifold edge `(lo, hi)` are one fan at both of its ends.
fn join_fans(uf: &mut UnionFind, tris: &[Option<[u32; 3]>], hi: u32, a: Side, b: Side) {
    let corner = |tri: u32, k: u8| tri * 3 + k as u32;
    uf.union(corner(a.tri, a.lo_corner), corner(b.tri, b.lo_corner));
    let hi_corner = |s: Side| {
        let t = tris[s.tri as usize].expect("usable");
        (0..3u8)
            .find(|&j| j != s.lo_corner && t[j as usize] == hi)
            .unwrap_or(s.lo_corner)
    };
    uf.union(corner(a.tri, hi_corner(a)), corner(b.tri, hi_corner(b)));
}

/// Sorts and dedups `v` in place; its length.
fn distinct(v: &mut SmallVec<[u32; 16]>) -> usize {
    v.sort_unstable();
    v.dedup();
    v.len()
}

/// Shells numbered by their first triangle, with their triangles; the shell of each
/// triangle (`u32::MAX` for a triangle left out).
fn number_shells(tris: &[Option<[u32; 3]>], uf: &mut UnionFind) -> (Vec<Shell>, Vec<u32>) {
    let mut shell_of_root = vec![u32::MAX; tris.len()];
    let mut shell_of_tri = vec![u32::MAX; tris.len()];
    let mut shells: Vec<Shell> = Vec::new();
    for (i, t) in tris.iter().enumerate() {
        if t.is_none() {
            continue;
        }
        let root = uf.find(i as u32) as usize;
        if shell_of_root[root] == u32::MAX {
            shell_of_root[root] = shells.len() as u32;
            shells.push(Shell {
                sound: true,
                ..Shell::default()
            });
        }
        let s = shell_of_root[root];
        shell_of_tri[i] = s;
        shells[s as usize].triangles.push(i);
    }
    (shells, shell_of_tri)
}
