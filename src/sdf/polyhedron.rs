//! Exact signed distance of a polyhedron: the distance to its nearest face, edge or
//! vertex, signed by the angle-weighted pseudo-normal of that feature (Bærentzen & Aanæs,
//! "Signed Distance Computation Using the Angle Weighted Pseudonormal", 2005).
//!
//! Faces (any polygon, wound counter-clockwise seen from outside) are triangulated by ear
//! clipping in the plane of their Newell normal; coincident points are welded so that
//! adjacency does not depend on duplicated indices. Each triangle keeps its unit normal,
//! the pseudo-normals of its three edges (the sum of the normals of the faces sharing the
//! edge) and of its three vertices (the sum of incident face normals, each weighted by the
//! face's angle at the vertex). For a point p with nearest surface point c on feature F,
//! `sign((p − c)·n_F)` is the sign of the distance: correct for any closed, consistently
//! oriented mesh, convex or not (the theorem of Bærentzen & Aanæs). A closest point whose
//! barycentric parameters are within 1e-12 of a feature boundary is snapped to that
//! lower-dimensional feature, so rounding cannot pick a face normal at a vertex. The
//! nearest triangle is found through a bounding volume hierarchy (median split, nearest
//! first). Open or inconsistently wound meshes give an unreliable sign (lowering does not
//! validate closedness; the kernel's polyhedron checks do).
//!
//! Nothing here knows about files, the language, ray tracing or rendering.

use std::collections::HashMap;

use glam::{DVec2, DVec3};
use smallvec::SmallVec;

use crate::csg::bounds::Aabb3;

/// A prepared polyhedron.
#[derive(Debug, Clone)]
pub(crate) struct Mesh {
    tris: Vec<Tri>,
    nodes: Vec<BNode>,
}

#[derive(Debug, Clone)]
struct Tri {
    v: [DVec3; 3],
    normal: DVec3,
    /// Edges v0v1, v1v2, v2v0.
    edge_normal: [DVec3; 3],
    vertex_normal: [DVec3; 3],
}

#[derive(Debug, Clone, Copy)]
struct BNode {
    bbox: Aabb3,
    /// Leaf: first triangle; inner: the left child (the right is `start + 1`).
    start: u32,
    /// Triangles in a leaf; 0 for an inner node.
    count: u32,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Feature {
    Face,
    Edge(usize),
    Vertex(usize),
}

const LEAF_SIZE: usize = 4;

impl Mesh {
    pub(crate) fn new(points: &[DVec3], faces: &[Vec<u32>]) -> Mesh {
        // Weld points with equal coordinates.
        let mut weld: HashMap<[u64; 3], u32> = HashMap::new();
        let mut pts: Vec<DVec3> = Vec::new();
        let map: Vec<u32> = points
            .iter()
            .map(|p| {
                let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
                *weld.entry(key).or_insert_with(|| {
                    pts.push(*p);
                    pts.len() as u32 - 1
                })
            })
            .collect();
        let mut tris_idx: Vec<[u32; 3]> = Vec::new();
        for f in faces {
            let idx: Vec<u32> = f.iter().map(|&i| map[i as usize]).collect();
            triangulate(&pts, &idx, &mut tris_idx);
        }
        tris_idx.retain(|t| {
            let (a, b, c) = (pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]);
            let n = (b - a).cross(c - a).length();
            n > 1e-14 * ((b - a).length_squared() + (c - a).length_squared())
        });
        // Pseudo-normals.
        let mut vn = vec![DVec3::ZERO; pts.len()];
        let mut en: HashMap<(u32, u32), DVec3> = HashMap::new();
        let normals: Vec<DVec3> = tris_idx
            .iter()
            .map(|t| {
                let v = t.map(|i| pts[i as usize]);
                let n = (v[1] - v[0]).cross(v[2] - v[0]).normalize();
                for k in 0..3 {
                    let e1 = v[(k + 1) % 3] - v[k];
                    let e2 = v[(k + 2) % 3] - v[k];
                    vn[t[k] as usize] += n * e1.angle_between(e2);
                    let (i, j) = (t[k], t[(k + 1) % 3]);
                    *en.entry((i.min(j), i.max(j))).or_insert(DVec3::ZERO) += n;
                }
                n
            })
            .collect();
        let mut tris: Vec<Tri> = tris_idx
            .iter()
            .zip(&normals)
            .map(|(t, n)| Tri {
                v: t.map(|i| pts[i as usize]),
                normal: *n,
                edge_normal: std::array::from_fn(|k| {
                    let (i, j) = (t[k], t[(k + 1) % 3]);
                    en[&(i.min(j), i.max(j))]
                }),
                vertex_normal: t.map(|i| vn[i as usize]),
            })
            .collect();
        let mut nodes = Vec::new();
        if !tris.is_empty() {
            nodes.push(BNode {
                bbox: Aabb3::EMPTY,
                start: 0,
                count: 0,
            });
            build(&mut tris, 0, &mut nodes, 0);
        }
        Mesh { tris, nodes }
    }

    /// The exact signed distance (`+∞` for a mesh without faces).
    pub(crate) fn distance(&self, p: DVec3) -> f64 {
        let mut best = f64::INFINITY;
        let mut hit: Option<(usize, DVec3, Feature)> = None;
        let mut stack: SmallVec<[u32; 64]> = SmallVec::new();
        if !self.nodes.is_empty() {
            stack.push(0);
        }
        while let Some(i) = stack.pop() {
            let n = self.nodes[i as usize];
            if box_dist2(&n.bbox, p) >= best {
                continue;
            }
            if n.count > 0 {
                for t in n.start as usize..(n.start + n.count) as usize {
                    let tri = &self.tris[t];
                    let (c, f) = closest_on_triangle(p, &tri.v);
                    let d2 = (p - c).length_squared();
                    if d2 < best {
                        best = d2;
                        hit = Some((t, c, f));
                    }
                }
            } else {
                let (l, r) = (n.start, n.start + 1);
                let dl = box_dist2(&self.nodes[l as usize].bbox, p);
                let dr = box_dist2(&self.nodes[r as usize].bbox, p);
                // Nearer child on top.
                if dl < dr {
                    stack.extend([r, l]);
                } else {
                    stack.extend([l, r]);
                }
            }
        }
        let Some((t, c, f)) = hit else {
            return f64::INFINITY;
        };
        let tri = &self.tris[t];
        let n = match f {
            Feature::Face => tri.normal,
            Feature::Edge(k) => tri.edge_normal[k],
            Feature::Vertex(k) => tri.vertex_normal[k],
        };
        let d = best.sqrt();
        if (p - c).dot(n) < 0.0 { -d } else { d }
    }
}

fn box_dist2(b: &Aabb3, p: DVec3) -> f64 {
    (b.min - p).max(p - b.max).max(DVec3::ZERO).length_squared()
}

/// Builds the subtree over `tris` (which start at `offset` in the mesh) into the
/// preallocated slot `me`; children are allocated as a pair (right = left + 1).
fn build(tris: &mut [Tri], offset: usize, nodes: &mut Vec<BNode>, me: usize) {
    let bbox = Aabb3::from_points(tris.iter().flat_map(|t| t.v));
    nodes[me] = BNode {
        bbox,
        start: offset as u32,
        count: tris.len() as u32,
    };
    if tris.len() <= LEAF_SIZE {
        return;
    }
    let centroid = |t: &Tri| (t.v[0] + t.v[1] + t.v[2]) / 3.0;
    let size = Aabb3::from_points(tris.iter().map(centroid)).size();
    let axis = if size.x >= size.y && size.x >= size.z {
        0
    } else if size.y >= size.z {
        1
    } else {
        2
    };
    let mid = tris.len() / 2;
    tris.select_nth_unstable_by(mid, |a, b| centroid(a)[axis].total_cmp(&centroid(b)[axis]));
    let left = nodes.len();
    nodes.extend([nodes[me]; 2]);
    let (l, r) = tris.split_at_mut(mid);
    build(l, offset, nodes, left);
    build(r, offset + mid, nodes, left + 1);
    nodes[me].start = left as u32;
    nodes[me].count = 0;
}

/// Ericson's closest point on a triangle (Real-Time Collision Detection, §5.1.5), with the
/// feature it lies on; parameters within 1e-12 of a boundary snap to the boundary feature.
fn closest_on_triangle(p: DVec3, v: &[DVec3; 3]) -> (DVec3, Feature) {
    const SNAP: f64 = 1e-12;
    let [a, b, c] = *v;
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let edge = |from: DVec3, to: DVec3, t: f64, k: usize, i: usize, j: usize| {
        if t <= SNAP {
            (from, Feature::Vertex(i))
        } else if t >= 1.0 - SNAP {
            (to, Feature::Vertex(j))
        } else {
            (from + (to - from) * t, Feature::Edge(k))
        }
    };
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return edge(a, b, d1 / (d1 - d3), 0, 0, 1);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return edge(c, a, 1.0 - d2 / (d2 - d6), 2, 2, 0);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return edge(b, c, (d4 - d3) / ((d4 - d3) + (d5 - d6)), 1, 1, 2);
    }
    let denom = 1.0 / (va + vb + vc);
    let (bv, bw) = (vb * denom, vc * denom);
    let bu = 1.0 - bv - bw;
    let q = a + ab * bv + ac * bw;
    // Snap near-boundary face points to the edge they are on.
    let f = if bw <= SNAP {
        Feature::Edge(0)
    } else if bu <= SNAP {
        Feature::Edge(1)
    } else if bv <= SNAP {
        Feature::Edge(2)
    } else {
        Feature::Face
    };
    (q, f)
}

/// Triangulates one face (counter-clockwise seen from outside) by ear clipping in the plane
/// of its Newell normal, appending triangles with the face's winding.
fn triangulate(pts: &[DVec3], face: &[u32], out: &mut Vec<[u32; 3]>) {
    // Drop consecutive repeats (welded duplicates).
    let mut idx: Vec<u32> = Vec::with_capacity(face.len());
    for &i in face {
        if idx.last() != Some(&i) {
            idx.push(i);
        }
    }
    while idx.len() > 1 && idx.first() == idx.last() {
        idx.pop();
    }
    if idx.len() < 3 {
        return;
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
        return;
    }
    let mut normal = DVec3::ZERO;
    for k in 0..idx.len() {
        let (p, q) = (pts[idx[k] as usize], pts[idx[(k + 1) % idx.len()] as usize]);
        normal += DVec3::new(
            (p.y - q.y) * (p.z + q.z),
            (p.z - q.z) * (p.x + q.x),
            (p.x - q.x) * (p.y + q.y),
        );
    }
    let a = normal.abs();
    let (u, v) = if a.x >= a.y && a.x >= a.z {
        (1, 2)
    } else if a.y >= a.z {
        (2, 0)
    } else {
        (0, 1)
    };
    let flat: Vec<DVec2> = idx
        .iter()
        .map(|&i| DVec2::new(pts[i as usize][u], pts[i as usize][v]))
        .collect();
    // Orientation of the projection (the dropped axis may point either way).
    let area: f64 = (0..flat.len())
        .map(|k| flat[k].perp_dot(flat[(k + 1) % flat.len()]))
        .sum();
    let orient = if area < 0.0 { -1.0 } else { 1.0 };
    let mut ring: Vec<usize> = (0..idx.len()).collect();
    while ring.len() > 3 {
        let n = ring.len();
        let ear = (0..n).find(|&k| {
            let (i0, i1, i2) = (ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]);
            let (p0, p1, p2) = (flat[i0], flat[i1], flat[i2]);
            if orient * (p1 - p0).perp_dot(p2 - p1) <= 0.0 {
                return false;
            }
            ring.iter().all(|&j| {
                if j == i0 || j == i1 || j == i2 {
                    return true;
                }
                let q = flat[j];
                let s0 = orient * (p1 - p0).perp_dot(q - p0);
                let s1 = orient * (p2 - p1).perp_dot(q - p1);
                let s2 = orient * (p0 - p2).perp_dot(q - p2);
                !(s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0)
            })
        });
        // A degenerate remainder (no ear): fan it.
        let k = ear.unwrap_or(1);
        let (i0, i1, i2) = (ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]);
        out.push([idx[i0], idx[i1], idx[i2]]);
        ring.remove(k);
    }
    out.push([idx[ring[0]], idx[ring[1]], idx[ring[2]]]);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube [0, 1]³ with quad faces, counter-clockwise from outside.
    fn cube() -> (Vec<DVec3>, Vec<Vec<u32>>) {
        let pts = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let faces = vec![
            vec![0, 2, 3, 1],
            vec![4, 5, 7, 6],
            vec![0, 1, 5, 4],
            vec![2, 6, 7, 3],
            vec![0, 4, 6, 2],
            vec![1, 3, 7, 5],
        ];
        (pts, faces)
    }

    #[test]
    fn cube_mesh_matches_box_distance() {
        let (p, f) = cube();
        let m = Mesh::new(&p, &f);
        assert_eq!(m.tris.len(), 12);
        let half = DVec3::splat(0.5);
        for q in [
            DVec3::new(0.5, 0.5, 0.5),
            DVec3::new(2.0, 2.0, 2.0),
            DVec3::new(1.3, 0.5, -0.2),
            DVec3::new(0.9, 0.2, 0.5),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(-1.0, 0.5, 0.5),
        ] {
            let want = super::super::primitives::box_distance(q - half, half);
            assert!((m.distance(q) - want).abs() < 1e-14, "{q}");
        }
    }

    #[test]
    fn hierarchy_finds_the_nearest_triangle() {
        // A wavy closed surface: a UV sphere with bumps, 40 × 80 quads (6,320 triangles).
        let (rings, segs) = (40, 80);
        let mut pts = vec![DVec3::Z];
        for i in 1..rings {
            let th = std::f64::consts::PI * i as f64 / rings as f64;
            for j in 0..segs {
                let ph = std::f64::consts::TAU * j as f64 / segs as f64;
                let r = 1.0 + 0.1 * (5.0 * ph).sin() * (3.0 * th).sin();
                pts.push(r * DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()));
            }
        }
        pts.push(-DVec3::Z);
        let at = |i: u32, j: u32| 1 + (i - 1) * segs + j % segs;
        let south = pts.len() as u32 - 1;
        let mut faces = Vec::new();
        for j in 0..segs {
            faces.push(vec![0, at(1, j), at(1, j + 1)]);
            faces.push(vec![south, at(rings - 1, j + 1), at(rings - 1, j)]);
            for i in 1..rings - 1 {
                faces.push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        let m = Mesh::new(&pts, &faces);
        assert!(m.nodes.len() > 1000);
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
        };
        for _ in 0..300 {
            let p = DVec3::new(rnd(), rnd(), rnd());
            let scan = m
                .tris
                .iter()
                .map(|t| (p - closest_on_triangle(p, &t.v).0).length())
                .fold(f64::INFINITY, f64::min);
            let d = m.distance(p);
            assert_eq!(d.abs(), scan, "{p}");
            // Sign: the surface is star-shaped about the origin.
            let (th, ph) = (p.z.atan2(p.truncate().length()), p.y.atan2(p.x));
            let r = 1.0 + 0.1 * (5.0 * ph).sin() * (3.0 * (std::f64::consts::FRAC_PI_2 - th)).sin();
            if (p.length() - r).abs() > 0.05 {
                assert_eq!(d < 0.0, p.length() < r, "{p}: {d}");
            }
        }
    }

    #[test]
    fn non_convex_face_is_ear_clipped() {
        // An L-shaped polygon (6 vertices): 4 triangles, total area 3.
        let pts: Vec<DVec3> = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .iter()
        .map(|&(x, y)| DVec3::new(x, y, 0.0))
        .collect();
        let mut out = Vec::new();
        triangulate(&pts, &[0, 1, 2, 3, 4, 5], &mut out);
        assert_eq!(out.len(), 4);
        let area: f64 = out
            .iter()
            .map(|t| {
                let v = t.map(|i| pts[i as usize]);
                (v[1] - v[0]).cross(v[2] - v[0]).z * 0.5
            })
            .sum();
        assert!((area - 3.0).abs() < 1e-15);
    }
}
