//! The edge-collapse loop: a priority queue of candidate collapses by quadric error, each
//! checked when it comes out (topology, feature rules, shape, the exact surface) and
//! applied in place. Sequential and in a fixed order (ties broken by vertex index), so the
//! result does not depend on the thread count.
//!
//! A collapse moves vertex `u` into vertex `v` (`u` disappears, `v` moves to `p`). Who may
//! move where is decided by the vertex's feature class, from the *input* mesh's sharp edges
//! (dihedral angle above [`FEATURE_ANGLE_DEG`]) and colour boundaries:
//! * smooth (no feature edge): may go anywhere its quadric allows;
//! * crease (two feature edges): may only slide along one of its feature edges into the
//!   neighbour there, which stays put — so a crease vertex never leaves its crease, and a
//!   colour boundary keeps its vertices and its two sides;
//! * corner (one, or three or more, feature edges): never moves, never disappears;
//! * frozen (asked by the caller, or on an edge that is not two-triangle manifold): takes
//!   part in no collapse at all.
//!
//! Knows the mesh as indices and positions, the quadrics and the exact acceptance test.

use glam::DVec3;
use rayon::prelude::*;
use smallvec::SmallVec;

use super::exact::Exact;
use super::quadric::Quadric;
use super::queue::Queue;
use crate::mesh::storable;

/// Input edges whose triangles' normals differ by more than this are features.
pub const FEATURE_ANGLE_DEG: f64 = 30.0;
/// A collapse may turn no triangle's normal by more than this.
pub const MAX_TURN_DEG: f64 = 60.0;
/// Shape quality `4√3·area / Σ side²` (1 for equilateral) below which a new triangle is
/// refused, unless the triangle it replaces was already worse.
pub const MIN_QUALITY: f64 = 1e-3;
/// Vertices within this many cell sizes of one plane count as coplanar (rounding only).
const PLANAR: f64 = 1e-9;
/// Candidates whose root-mean-square distance to their quadric's planes exceeds this many
/// times the budget are not tried (they would fail the exact test; it also stops the loop).
const HOPELESS: f64 = 3.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    Smooth,
    Crease,
    Corner,
    Frozen,
}

/// What one run of the loop did.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    /// The input triangle each output triangle came from (its colour).
    pub source: Vec<u32>,
    /// For each input vertex, the output vertex it was merged into.
    pub merged_into: Vec<u32>,
    /// Each output vertex's budget (the smallest of the input vertices merged).
    pub budget: Vec<f64>,
    pub collapses: u64,
    /// Collapses accepted without a ray because the region was flat (the surface, as a
    /// set, does not change).
    pub flat_collapses: u64,
    /// Collapses refused by the exact-surface test.
    pub refused_exact: u64,
}

enum Verdict {
    Applied,
    /// Refused for topology or shape.
    Refused,
    /// Refused by the exact-surface test.
    Unfaithful,
}

/// Heap order, packed in one integer: the quadric cost and the squared length as `f32`
/// bits (order-preserving for positive numbers; equal to ~1e-7 relative, so the same edge
/// at another scale, rounded differently, ties the same way), then the vertex pair (lower
/// index first), which also names the edge.
type Key = u128;

/// A collapse: `u` disappears into `v`, which moves to `p`.
type Options = SmallVec<[(u32, u32, DVec3); 3]>;

fn key(cost: f64, length: f64, a: u32, b: u32) -> Key {
    let bits = |x: f64| {
        if x < 1e-20 {
            0u128
        } else {
            (x as f32).to_bits() as u128
        }
    };
    bits(cost) << 96 | bits(length) << 64 | (a.min(b) as u128) << 32 | a.max(b) as u128
}

fn quality(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let s = (b - a).length_squared() + (c - b).length_squared() + (a - c).length_squared();
    if s > 0.0 {
        4.0 * 3f64.sqrt() * 0.5 * (b - a).cross(c - a).length() / s
    } else {
        0.0
    }
}

struct Decimator<'a, 's, 't> {
    pos: Vec<DVec3>,
    tris: Vec<[u32; 3]>,
    tri_alive: Vec<bool>,
    vtris: Vec<SmallVec<[u32; 8]>>,
    quadric: Vec<Quadric>,
    class: Vec<Class>,
    crease: Vec<[u32; 2]>,
    /// Vertices with a candidate refused for its topology or shape, which a change of the
    /// triangles around them may make possible: tried again when that happens.
    refused: Vec<SmallVec<[u32; 2]>>,
    alive: Vec<bool>,
    parent: Vec<u32>,
    origin: DVec3,
    surface: &'a Exact<'s, 't>,
    /// Each vertex's budget (see [`decimate`]); merged vertices keep the smaller.
    allowance: Vec<f64>,
    queue: Queue,
    out: Outcome,
}

/// Simplifies the closed mesh (`positions`, `triangles`, colour `keys` per triangle) so that
/// every accepted collapse keeps the new vertex and the centroids and new edges' midpoints
/// of the changed triangles within the local budget of the exact surface: the smallest
/// `budget` of the vertices in the collapse's star (a merged vertex keeps the smaller of
/// the two). `frozen` vertices take part in no collapse.
pub fn decimate(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    keys: &[u32],
    frozen: &[bool],
    surface: &Exact<'_, '_>,
    budget: &[f64],
) -> Outcome {
    let n = positions.len();
    let mut d = Decimator {
        pos: positions.to_vec(),
        tris: triangles.to_vec(),
        tri_alive: vec![true; triangles.len()],
        vtris: vec![SmallVec::new(); n],
        quadric: vec![Quadric::default(); n],
        class: vec![Class::Smooth; n],
        crease: vec![[u32::MAX; 2]; n],
        refused: vec![SmallVec::new(); n],
        alive: vec![true; n],
        parent: (0..n as u32).collect(),
        origin: positions.first().copied().unwrap_or(DVec3::ZERO),
        surface,
        allowance: budget.to_vec(),
        queue: Queue::default(),
        out: Outcome::default(),
    };
    d.build(keys, frozen);
    d.flat_passes();
    d.seed();
    d.run();
    d.finish()
}

/// Feature edges, smooth edges, and vertices on non-manifold edges.
pub type Features = (Vec<(u32, u32)>, Vec<(u32, u32)>, Vec<bool>);

/// Feature edges of a closed mesh: edges whose two triangles' normals differ by more than
/// [`FEATURE_ANGLE_DEG`] or whose triangles have different `keys`; and the vertices on
/// edges that are not used by exactly two triangles.
pub fn feature_edges(positions: &[DVec3], triangles: &[[u32; 3]], keys: &[u32]) -> Features {
    let normal = |t: [u32; 3]| {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        (b - a).cross(c - a)
    };
    let mut half: Vec<(u32, u32, u32)> = Vec::with_capacity(triangles.len() * 3);
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            half.push((a.min(b), a.max(b), i as u32));
        }
    }
    half.sort_unstable();
    let cos_feature = FEATURE_ANGLE_DEG.to_radians().cos();
    let (mut features, mut smooth) = (Vec::new(), Vec::new());
    let mut bad = vec![false; positions.len()];
    let mut i = 0;
    while i < half.len() {
        let (a, b, _) = half[i];
        let mut j = i;
        while j < half.len() && half[j].0 == a && half[j].1 == b {
            j += 1;
        }
        if j - i != 2 {
            bad[a as usize] = true;
            bad[b as usize] = true;
        } else {
            let (t1, t2) = (half[i].2 as usize, half[i + 1].2 as usize);
            let (n1, n2) = (normal(triangles[t1]), normal(triangles[t2]));
            let sharp = n1.dot(n2) < cos_feature * n1.length() * n2.length();
            if sharp || keys[t1] != keys[t2] {
                features.push((a, b));
            } else {
                smooth.push((a, b));
            }
        }
        i = j;
    }
    (features, smooth, bad)
}

impl Decimator<'_, '_, '_> {
    fn normal(&self, t: [u32; 3]) -> DVec3 {
        let [a, b, c] = t.map(|i| self.pos[i as usize]);
        (b - a).cross(c - a)
    }

    /// Adjacency, quadrics and feature classes of the input.
    fn build(&mut self, keys: &[u32], frozen: &[bool]) {
        for (i, t) in self.tris.iter().enumerate() {
            for &v in t {
                self.vtris[v as usize].push(i as u32);
            }
        }
        for &t in &self.tris {
            let n = self.normal(t);
            let area = 0.5 * n.length();
            if area > 0.0 {
                let q = Quadric::plane(
                    self.pos[t[0] as usize] - self.origin,
                    n / (2.0 * area),
                    area,
                );
                for &v in &t {
                    self.quadric[v as usize] += q;
                }
            }
        }
        let (feature, _, bad) = feature_edges(&self.pos, &self.tris, keys);
        let mut features: Vec<SmallVec<[u32; 4]>> = vec![SmallVec::new(); self.pos.len()];
        for (a, b) in feature {
            features[a as usize].push(b);
            features[b as usize].push(a);
        }
        for v in 0..self.pos.len() {
            self.class[v] = if bad[v] || frozen.get(v).copied().unwrap_or(false) {
                Class::Frozen
            } else {
                match features[v].len() {
                    0 => Class::Smooth,
                    2 => {
                        self.crease[v] = [features[v][0], features[v][1]];
                        Class::Crease
                    }
                    _ => Class::Corner,
                }
            };
        }
    }

    /// The budget of a collapse whose star holds `vertices`.
    fn budget(&self, vertices: impl Iterator<Item = u32>) -> f64 {
        vertices
            .map(|w| self.allowance[w as usize])
            .fold(f64::INFINITY, f64::min)
            .min(f64::MAX)
    }

    /// Queues every edge with an allowed collapse (evaluated in parallel; the keys are
    /// sorted, so the order of evaluation does not matter).
    fn seed(&mut self) {
        let this = &*self;
        let initial: Vec<Key> = (0..self.tris.len())
            .into_par_iter()
            .filter(|&t| this.tri_alive[t])
            .flat_map_iter(|t| {
                let tri = this.tris[t];
                (0..3).filter_map(move |k| {
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    // Each edge once: from the triangle where it runs from lower to higher.
                    if a < b {
                        this.evaluate(a, b).map(|e| e.0)
                    } else {
                        None
                    }
                })
            })
            .collect();
        self.queue = Queue::new(initial);
    }

    fn neighbours(&self, v: u32) -> SmallVec<[u32; 16]> {
        let mut n: SmallVec<[u32; 16]> = SmallVec::new();
        for &t in &self.vtris[v as usize] {
            for &w in &self.tris[t as usize] {
                if w != v {
                    n.push(w);
                }
            }
        }
        n.sort_unstable();
        n.dedup();
        n
    }

    /// May `u` disappear into `v` (which stays where it is, or both go to a new point)?
    fn removable(&self, u: u32, v: u32) -> bool {
        match self.class[u as usize] {
            Class::Smooth => self.class[v as usize] != Class::Frozen,
            Class::Crease => {
                self.crease[u as usize].contains(&v) && self.class[v as usize] != Class::Frozen
            }
            _ => false,
        }
    }

    /// The allowed collapses of edge `a b`, best first (`u`, `v`, `p`), and the heap key of
    /// the best; `None` if there is none or the best is hopeless.
    fn evaluate(&self, a: u32, b: u32) -> Option<(Key, Options)> {
        if !self.alive[a as usize] || !self.alive[b as usize] {
            return None;
        }
        let h = self.surface.h;
        let q = self.quadric[a as usize] + self.quadric[b as usize];
        let (pa, pb) = (self.pos[a as usize], self.pos[b as usize]);
        let o = self.origin;
        let mut options: SmallVec<[(f64, u32, u32, DVec3); 3]> = SmallVec::new();
        if self.removable(a, b) {
            options.push((q.error(pb - o), a, b, pb));
        }
        if self.removable(b, a) {
            options.push((q.error(pa - o), b, a, pa));
        }
        if options.is_empty() {
            return None;
        }
        if self.class[a as usize] == Class::Smooth && self.class[b as usize] == Class::Smooth {
            let p = storable(q.minimiser(0.5 * (pa + pb) - o) + o);
            // An endpoint keeps an exact position: prefer it unless the new point is
            // meaningfully better.
            let err = q.error(p - o) + 1e-20 * h * h * q.weight;
            options.push((err, a.max(b), a.min(b), p));
        }
        // Stable: among equal errors the endpoints (pushed first) come first.
        options.sort_by(|x, y| x.0.total_cmp(&y.0));
        let err = options[0].0;
        let cost = if q.weight > 0.0 {
            err / (q.weight * h * h)
        } else {
            0.0
        };
        let eps = self.budget([a, b].into_iter());
        if cost > (HOPELESS * eps / h).powi(2) {
            return None;
        }
        let length = (pa - pb).length_squared() / (h * h);
        let options = options.iter().map(|&(_, u, v, p)| (u, v, p)).collect();
        Some((key(cost, length, a, b), options))
    }

    /// Queues edge `a b` under its current key, if it has an allowed collapse.
    fn push(&mut self, a: u32, b: u32) {
        if let Some((key, _)) = self.evaluate(a, b) {
            self.queue.push(key);
        }
    }

    /// Removes flat vertices before the queue exists: smooth vertices whose star is flat go
    /// into a neighbour (shortest edge first) by a flat collapse, which changes no point of
    /// the surface, so their order only shapes the triangulation. Within one pass a vertex
    /// next to a collapse is left alone (an independent set, so no vertex gathers a huge
    /// fan early); passes repeat, in vertex order, until one removes under 1% of vertices.
    /// Most of a grid mesh's vertices lie on flat faces, and this costs no queue.
    fn flat_passes(&mut self) {
        let n = self.pos.len();
        let mut touched = vec![false; n];
        // Vertices whose star was found not flat (until it changes).
        let mut curved = vec![false; n];
        loop {
            touched.iter_mut().for_each(|t| *t = false);
            let mut removed = 0usize;
            let mut remaining = 0usize;
            for u in 0..n as u32 {
                if !self.alive[u as usize] || self.class[u as usize] == Class::Frozen {
                    continue;
                }
                // Frozen vertices do not count: among many (pass 2 of `blocks`), they
                // would end the passes while the few others still had flat work.
                remaining += 1;
                if touched[u as usize]
                    || curved[u as usize]
                    || self.class[u as usize] != Class::Smooth
                {
                    continue;
                }
                if !self.star_is_flat(u) {
                    curved[u as usize] = true;
                    continue;
                }
                let mut ring: SmallVec<[(f64, u32); 16]> = self
                    .neighbours(u)
                    .iter()
                    .map(|&w| {
                        (
                            (self.pos[w as usize] - self.pos[u as usize]).length_squared(),
                            w,
                        )
                    })
                    .collect();
                ring.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                for &(_, v) in &ring {
                    if touched[v as usize] || self.class[v as usize] == Class::Frozen {
                        continue;
                    }
                    let p = self.pos[v as usize];
                    if let Verdict::Applied = self.try_collapse_if(u, v, p, true) {
                        self.out.collapses += 1;
                        removed += 1;
                        touched[v as usize] = true;
                        for w in self.neighbours(v) {
                            curved[w as usize] = false;
                        }
                        break;
                    }
                }
            }
            if removed * 100 < remaining.max(1) {
                break;
            }
        }
    }

    /// Pops edges in key order. An edge whose key changed since it was queued (a vertex
    /// moved or its quadric grew) is queued again under the new key: lazy updating, so a
    /// collapse only queues the edges it creates.
    fn run(&mut self) {
        while let Some(key) = self.queue.pop() {
            let (a, b) = ((key >> 32) as u32, key as u32);
            let Some((now, options)) = self.evaluate(a, b) else {
                continue;
            };
            if now != key {
                self.queue.push(now);
                continue;
            }
            // The next option only when the better one fails for its shape: one that is
            // unfaithful to the exact surface rarely leaves a worse one faithful.
            let mut verdict = Verdict::Refused;
            for &(u, v, p) in &options {
                let ring_v = self.neighbours(v);
                let p = self.onto_surface(u, v, p);
                verdict = self.try_collapse(u, v, p);
                if let Verdict::Applied = verdict {
                    self.out.collapses += 1;
                    let ring = self.neighbours(v);
                    for &w in &ring {
                        if ring_v.binary_search(&w).is_err() {
                            self.push(v.min(w), v.max(w));
                        }
                    }
                    // The ring's stars changed: what they refused may now pass.
                    for &w in &ring {
                        for z in std::mem::take(&mut self.refused[w as usize]) {
                            self.push(w.min(z), w.max(z));
                        }
                    }
                    break;
                }
                if let Verdict::Unfaithful = verdict {
                    break;
                }
            }
            if let Verdict::Refused = verdict {
                for (s, t) in [(a, b), (b, a)] {
                    if !self.refused[s as usize].contains(&t) {
                        self.refused[s as usize].push(t);
                    }
                }
            }
        }
    }

    /// A new point (not an endpoint) moved onto the exact surface along the normal of the
    /// two vertices' triangles, when the surface is that near: the quadric minimiser of a
    /// curved patch lies off it by about the chords' sag, which would cost the vertex test
    /// half the budget.
    fn onto_surface(&self, u: u32, v: u32, p: DVec3) -> DVec3 {
        if p == self.pos[u as usize] || p == self.pos[v as usize] {
            return p;
        }
        let n: DVec3 = [u, v]
            .iter()
            .flat_map(|&s| self.vtris[s as usize].iter())
            .map(|&t| self.normal(self.tris[t as usize]))
            .sum();
        let reach = 2.0 * self.budget([u, v].into_iter());
        match self.surface.point_along(p, n, reach) {
            Some((q, _)) => q,
            None => p,
        }
    }

    /// Checks the collapse of `u` into `v` at `p` and applies it if every test passes.
    fn try_collapse(&mut self, u: u32, v: u32, p: DVec3) -> Verdict {
        self.try_collapse_if(u, v, p, false)
    }

    /// [`Self::try_collapse`]; with `flat_only`, a collapse that is not flat is refused
    /// before any ray is cast.
    fn try_collapse_if(&mut self, u: u32, v: u32, p: DVec3, flat_only: bool) -> Verdict {
        // The two triangles on the edge, and their third vertices.
        let mut shared: SmallVec<[(u32, u32); 2]> = SmallVec::new();
        for &t in &self.vtris[u as usize] {
            let tri = self.tris[t as usize];
            if tri.contains(&v) {
                let x = tri.iter().copied().find(|&w| w != u && w != v).unwrap_or(u);
                shared.push((t, x));
            }
        }
        if shared.len() != 2 || shared[0].1 == shared[1].1 {
            return Verdict::Refused;
        }
        let (x, y) = (shared[0].1, shared[1].1);
        // Link condition (Dey et al. 1999): the common neighbours of u and v are exactly
        // the two opposite vertices, and x y is not an edge of both stars (a tetrahedron).
        let (nu, nv) = (self.neighbours(u), self.neighbours(v));
        let common = nu.iter().filter(|w| nv.binary_search(w).is_ok()).count();
        if common != 2 {
            return Verdict::Refused;
        }
        let has_face = |s: u32| {
            self.vtris[s as usize].iter().any(|&t| {
                let tri = self.tris[t as usize];
                tri.contains(&x) && tri.contains(&y)
            })
        };
        if has_face(u) && has_face(v) {
            return Verdict::Refused;
        }
        // A crease loop of three vertices would become two.
        if self.class[u as usize] == Class::Crease && self.class[v as usize] == Class::Crease {
            let other = |s: u32, t: u32| {
                let c = self.crease[s as usize];
                if c[0] == t { c[1] } else { c[0] }
            };
            if other(u, v) == other(v, u) {
                return Verdict::Refused;
            }
        }
        // Shape: no triangle turns by more than MAX_TURN_DEG or becomes a sliver.
        let cos_turn = MAX_TURN_DEG.to_radians().cos();
        let (t_uv0, t_uv1) = (shared[0].0, shared[1].0);
        let mut changed: SmallVec<[(u32, [u32; 3]); 16]> = SmallVec::new();
        for s in [u, v] {
            for &t in &self.vtris[s as usize] {
                if t == t_uv0 || t == t_uv1 || changed.iter().any(|c| c.0 == t) {
                    continue;
                }
                changed.push((t, self.tris[t as usize]));
            }
        }
        let moved = |w: u32| {
            if w == u || w == v {
                p
            } else {
                self.pos[w as usize]
            }
        };
        for &(_, tri) in &changed {
            let old = self.normal(tri);
            let [a, b, c] = tri.map(moved);
            let new = (b - a).cross(c - a);
            if new.dot(old) <= cos_turn * new.length() * old.length() {
                return Verdict::Refused;
            }
            let q_new = quality(a, b, c);
            if q_new < MIN_QUALITY {
                let [oa, ob, oc] = tri.map(|w| self.pos[w as usize]);
                if q_new < quality(oa, ob, oc) {
                    return Verdict::Refused;
                }
            }
        }
        if !(p == self.pos[v as usize] && self.is_flat(&changed, t_uv0, t_uv1)) {
            if flat_only {
                return Verdict::Refused;
            }
            if !self.near_surface(u, v, p, &changed) {
                self.out.refused_exact += 1;
                return Verdict::Unfaithful;
            }
        } else {
            self.out.flat_collapses += 1;
        }
        self.apply(u, v, p, t_uv0, t_uv1, &changed);
        Verdict::Applied
    }

    /// True if the triangles around `u` lie in one plane, facing one way.
    fn star_is_flat(&self, u: u32) -> bool {
        let star = &self.vtris[u as usize];
        let Some(n0) = star
            .iter()
            .map(|&t| self.normal(self.tris[t as usize]))
            .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
        else {
            return false;
        };
        let n0 = n0.normalize_or_zero();
        let origin = self.pos[u as usize];
        let tau = PLANAR * self.surface.h;
        star.iter().all(|&t| {
            let tri = self.tris[t as usize];
            self.normal(tri).dot(n0) > 0.0
                && tri
                    .iter()
                    .all(|&w| (self.pos[w as usize] - origin).dot(n0).abs() <= tau)
        })
    }

    /// True if every triangle around the edge (the changed ones and the two removed) lies
    /// in one plane, facing one way: then the collapse to an endpoint re-triangulates the
    /// same flat polygon (every new triangle faces the same way, checked above), and the
    /// surface as a set of points is unchanged.
    fn is_flat(&self, changed: &[(u32, [u32; 3])], t0: u32, t1: u32) -> bool {
        let all = || {
            changed
                .iter()
                .map(|c| c.1)
                .chain([self.tris[t0 as usize], self.tris[t1 as usize]])
        };
        let Some(n0) = all()
            .map(|t| self.normal(t))
            .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
        else {
            return false;
        };
        let n0 = n0.normalize_or_zero();
        let origin = self.pos[self.tris[t0 as usize][0] as usize];
        let tau = PLANAR * self.surface.h;
        all().all(|t| {
            self.normal(t).dot(n0) > 0.0
                && t.iter()
                    .all(|&w| (self.pos[w as usize] - origin).dot(n0).abs() <= tau)
        })
    }

    /// The new vertex, the centroid of every changed triangle and the midpoint of every new
    /// edge lie within the budget of the exact surface.
    fn near_surface(&self, u: u32, v: u32, p: DVec3, changed: &[(u32, [u32; 3])]) -> bool {
        let eps = self.budget(changed.iter().flat_map(|c| c.1).chain([u, v]));
        let moved = |w: u32| {
            if w == u || w == v {
                p
            } else {
                self.pos[w as usize]
            }
        };
        let mut vertex_normal = DVec3::ZERO;
        // (ring vertex, summed normal of the new triangles on the spoke p → ring vertex)
        let mut spokes: SmallVec<[(u32, DVec3); 16]> = SmallVec::new();
        for &(_, tri) in changed {
            let [a, b, c] = tri.map(moved);
            let n = (b - a).cross(c - a);
            if !self.surface.within((a + b + c) / 3.0, n, eps) {
                return false;
            }
            vertex_normal += n;
            for &w in &tri {
                if w != u && w != v {
                    match spokes.iter_mut().find(|s| s.0 == w) {
                        Some(s) => s.1 += n,
                        None => spokes.push((w, n)),
                    }
                }
            }
        }
        if !self.surface.within(p, vertex_normal, eps) || !self.surface.vertex_within(p, eps) {
            return false;
        }
        spokes.iter().all(|&(w, n)| {
            self.surface
                .within(0.5 * (p + self.pos[w as usize]), n, eps)
        })
    }

    fn apply(&mut self, u: u32, v: u32, p: DVec3, t0: u32, t1: u32, changed: &[(u32, [u32; 3])]) {
        for t in [t0, t1] {
            self.tri_alive[t as usize] = false;
            for w in self.tris[t as usize] {
                self.vtris[w as usize].retain(|s| *s != t);
            }
        }
        for &(t, _) in changed {
            let tri = &mut self.tris[t as usize];
            if tri.contains(&u) {
                for w in tri.iter_mut() {
                    if *w == u {
                        *w = v;
                    }
                }
                self.vtris[v as usize].push(t);
            }
        }
        self.vtris[u as usize].clear();
        if self.class[u as usize] == Class::Crease {
            let c = self.crease[u as usize];
            let w = if c[0] == v { c[1] } else { c[0] };
            let relink = |crease: &mut [u32; 2], from: u32, to: u32| {
                for s in crease.iter_mut() {
                    if *s == from {
                        *s = to;
                    }
                }
            };
            if self.class[v as usize] == Class::Crease {
                relink(&mut self.crease[v as usize], u, w);
            }
            if self.class[w as usize] == Class::Crease {
                relink(&mut self.crease[w as usize], u, v);
            }
        }
        let qu = self.quadric[u as usize];
        self.quadric[v as usize] += qu;
        let au = self.allowance[u as usize];
        let av = &mut self.allowance[v as usize];
        *av = av.min(au);
        self.pos[v as usize] = p;
        self.alive[u as usize] = false;
        self.parent[u as usize] = v;
    }

    fn finish(mut self) -> Outcome {
        let mut index = vec![u32::MAX; self.pos.len()];
        let mut positions = Vec::new();
        for (i, &alive) in self.alive.iter().enumerate() {
            if alive && !self.vtris[i].is_empty() {
                index[i] = positions.len() as u32;
                positions.push(self.pos[i]);
                self.out.budget.push(self.allowance[i]);
            }
        }
        for (t, tri) in self.tris.iter().enumerate() {
            if self.tri_alive[t] {
                self.out.triangles.push(tri.map(|w| index[w as usize]));
                self.out.source.push(t as u32);
            }
        }
        // Follow each input vertex's chain of merges to its survivor.
        let mut merged = Vec::with_capacity(self.pos.len());
        for i in 0..self.pos.len() as u32 {
            let mut r = i;
            while self.parent[r as usize] != r {
                r = self.parent[r as usize];
            }
            // Path compression: later chains through these vertices are short.
            let mut j = i;
            while self.parent[j as usize] != r {
                let next = self.parent[j as usize];
                self.parent[j as usize] = r;
                j = next;
            }
            merged.push(index[r as usize]);
        }
        self.out.merged_into = merged;
        self.out.positions = positions;
        self.out
    }
}

#[cfg(test)]
#[path = "collapse_tests.rs"]
mod tests;
