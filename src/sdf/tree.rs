//! The prepared distance field of a whole lowered tree: each leaf's local distance
//! function with its transform, and the min/max code of the boolean tree.
//!
//! A leaf's world field is `d_local(local_from_world · p) / σ`, σ the largest singular
//! value of the linear part of `local_from_world` (M). For p outside at true distance D
//! from the surface point q, `d_local(Mp) ≤ |Mp − Mq| ≤ σ·D`, so the quotient is a lower
//! bound on D, and it is 1-Lipschitz (the composition is σ-Lipschitz, divided by σ); the
//! same holds inside, with the complement. Dividing by the smallest singular value
//! instead would overestimate. Under rigid motions and uniform scale (Mᵀ M = c·I) the
//! quotient is the exact distance. A leaf whose field is only a bound (non-uniform scale or
//! shear, a twisted or scaled extrusion) is also limited below by the exact distance to
//! its world box, `max(f, box(p))`, which keeps it a bound (inside, the box's distance is
//! the more negative of the two) and makes far-away values tighter. Booleans: union min,
//! intersection max, difference `max(a, −b, …)`: bounds with the exact sign, 1-Lipschitz.
//!
//! Nothing here knows about files, the language, ray tracing or rendering.

use glam::DVec3;

use super::bounds::{Probe, PruneMode, Pruned, Tape, TapeData, ValueRange};
use super::code::{self, TNode};
use super::primitives::{Local, aabb_distance, largest_singular_value};
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::{LKind, LeafId, LoweredTree, NodeId};

/// The prepared signed distance field of a lowered tree (negative inside). Build once with
/// [`DistanceField::new`]; it is `Sync`, so threads can share it.
#[derive(Debug, Clone)]
pub struct DistanceField {
    pub(crate) leaves: Vec<LeafField>,
    pub(crate) full: TapeData,
    /// Lowered node index → arena node.
    node_index: Vec<u32>,
    /// Arena node → code range of the full tape (`None` for fused leaves).
    ranges: Vec<Option<(u32, u32)>>,
    /// The largest coordinate of the model's box: the scale of rounding errors.
    pub(crate) scale: f64,
}

/// One leaf's world field.
#[derive(Debug, Clone)]
pub(crate) struct LeafField {
    local_from_world: glam::DAffine3,
    /// Multiplies a local distance into a world one (1/σ).
    factor: f64,
    /// Limit the field below by the exact distance to the world box (bound leaves).
    guard: bool,
    /// The world box of the leaf: the field is never below its exact distance.
    bbox: Aabb3,
    /// An exact sphere: its world centre and radius (for exact ranges over boxes).
    ball: Option<(DVec3, f64)>,
    /// An exact box square to the world axes: its world centre and half-size (for exact
    /// ranges over boxes).
    aligned_box: Option<(DVec3, DVec3)>,
    exact: bool,
    local: Local,
}

impl LeafField {
    #[inline]
    pub(crate) fn distance(&self, p: DVec3) -> f64 {
        if let Some((centre, radius)) = self.ball {
            return (p - centre).length() - radius;
        }
        let d = self
            .local
            .distance(self.local_from_world.transform_point3(p))
            * self.factor;
        if self.guard {
            d.max(aabb_distance(p, &self.bbox))
        } else {
            d
        }
    }

    /// [`LeafField::distance`] at each point.
    pub(crate) fn distances(&self, points: &[DVec3], out: &mut [f64]) {
        if let Some((centre, radius)) = self.ball {
            for (p, o) in points.iter().zip(out.iter_mut()) {
                *o = (*p - centre).length() - radius;
            }
            return;
        }
        for (p, o) in points.iter().zip(out.iter_mut()) {
            *o = self.distance(*p);
        }
    }

    /// A range holding every value of the field over the box `b` (centre `c`,
    /// half-diagonal `r`), widened by `1e-12·(|f(c)| + r + base)` against rounding.
    ///
    /// Three facts, each true of every value: it is within `r` of the value at the centre
    /// (1-Lipschitz); it is at least the gap between `b` and the leaf's box (the field is
    /// never below the box's exact distance: an exact distance is not, and a bound leaf is
    /// limited below by it); an exact sphere's values are `|p − centre| − radius`, whose
    /// range over a box is its nearest and farthest distance.
    #[inline]
    pub(crate) fn range(&self, b: &Aabb3, c: DVec3, r: f64, base: f64) -> ValueRange {
        if let Some((centre, radius)) = self.ball {
            let near = (b.min - centre)
                .max(centre - b.max)
                .max(DVec3::ZERO)
                .length();
            let far = (b.min - centre).abs().max((b.max - centre).abs()).length();
            let pad = 1e-12 * (far + radius + base);
            return ValueRange {
                lo: near - radius - pad,
                hi: far - radius + pad,
            };
        }
        if let Some((centre, half)) = self.aligned_box {
            return aligned_box_range(b, centre, half, base);
        }
        let v = self.distance(c);
        if !v.is_finite() {
            return ValueRange::point(v);
        }
        let pad = 1e-12 * (v.abs() + r + base);
        let gap = (self.bbox.min - b.max)
            .max(b.min - self.bbox.max)
            .max(DVec3::ZERO)
            .length();
        // Overlapping boxes give a gap of 0, which says nothing (the box's own distance
        // is negative inside it).
        let lo = if gap > 0.0 { (v - r).max(gap) } else { v - r };
        ValueRange {
            lo: lo - pad,
            hi: v + r + pad,
        }
    }
}

/// The range of the exact distance of the box `centre ± half` over the box `b`: above, the
/// largest value is at a corner (the field is convex); below, the gap between the boxes
/// when they are apart, else minus the deepest a point of `b` can be, bounded axis by axis
/// (a point's depth is its least depth over the axes, and each axis's depth is largest at
/// the point of `b` nearest the centre along it).
fn aligned_box_range(b: &Aabb3, centre: DVec3, half: DVec3, base: f64) -> ValueRange {
    let (lo, hi) = (b.min - centre, b.max - centre);
    let far = lo.abs().max(hi.abs());
    let outside = (far - half).max(DVec3::ZERO).length() + (far - half).max_element().min(0.0);
    let near = lo.max(-hi).max(DVec3::ZERO);
    let gap = (near - half).max(DVec3::ZERO).length();
    let lowest = if gap > 0.0 {
        gap
    } else {
        -(half - near).min_element()
    };
    let pad = 1e-12 * (far.max_element() + half.max_element() + base);
    ValueRange {
        lo: lowest - pad,
        hi: outside + pad,
    }
}

impl DistanceField {
    /// Prepares the field of `tree` (an empty or 2D model has no solid: `+∞` everywhere).
    pub fn new(tree: &LoweredTree) -> DistanceField {
        let leaves = tree
            .leaves
            .iter()
            .map(|l| {
                let (sigma, similar) = largest_singular_value(&l.local_from_world.matrix3);
                let local = Local::new(tree, &l.primitive);
                let exact = similar && local.exact();
                let factor = if sigma > 0.0 { 1.0 / sigma } else { 0.0 };
                let ball = local
                    .sphere_radius()
                    .filter(|_| exact)
                    .map(|r| (l.world_from_local.translation, r * factor));
                let m = l.world_from_local.matrix3;
                let diagonal = m.x_axis.y == 0.0
                    && m.x_axis.z == 0.0
                    && m.y_axis.x == 0.0
                    && m.y_axis.z == 0.0
                    && m.z_axis.x == 0.0
                    && m.z_axis.y == 0.0;
                let aligned_box = match &local {
                    Local::Box { half } if exact && diagonal => Some((
                        l.world_from_local.translation,
                        *half * DVec3::new(m.x_axis.x, m.y_axis.y, m.z_axis.z).abs(),
                    )),
                    _ => None,
                };
                LeafField {
                    local_from_world: l.local_from_world,
                    factor,
                    guard: !exact,
                    bbox: l.bbox,
                    ball,
                    aligned_box,
                    exact,
                    local,
                }
            })
            .collect();
        let mut nodes = Vec::new();
        let mut node_index = vec![u32::MAX; tree.nodes.len()];
        let root = tree.solid_root().map(|root| {
            let order = code::post_order(
                root.0,
                |i| tree.children(NodeId(i)).iter().map(|c| c.0).collect(),
                tree.nodes.len(),
            );
            for id in order {
                let map = |c: &[NodeId]| c.iter().map(|c| node_index[c.0 as usize]).collect();
                let node = match &tree.node(NodeId(id)).kind {
                    LKind::Leaf(l) => TNode::Leaf(l.0),
                    LKind::Union(c) => TNode::Min(map(c)),
                    LKind::Intersection(c) => TNode::Max(map(c)),
                    LKind::Difference(c) => TNode::difference(
                        &mut nodes,
                        node_index[c[0].0 as usize],
                        c[1..].iter().map(|s| node_index[s.0 as usize]),
                    ),
                };
                nodes.push(node);
                node_index[id as usize] = nodes.len() as u32 - 1;
            }
            node_index[root.0 as usize]
        });
        let (full, ranges) = TapeData::new(nodes, root);
        let scale = tree.bbox().map_or(0.0, |b| b.magnitude());
        DistanceField {
            leaves,
            full,
            node_index,
            ranges,
            scale,
        }
    }

    /// The signed distance at `p`: a lower bound on the distance to the surface, exact
    /// for a single leaf under a rigid motion or uniform scale, with the exact sign.
    pub fn distance(&self, p: DVec3) -> f64 {
        self.full.distance(self, p)
    }

    /// True if `p` is strictly inside the solid (the field is negative).
    pub fn contains(&self, p: DVec3) -> bool {
        self.distance(p) < 0.0
    }

    /// The field of the subtree at a lowered node.
    pub fn node_distance(&self, node: NodeId, p: DVec3) -> f64 {
        let i = self.node_index[node.0 as usize] as usize;
        match (&self.full.nodes[i], self.ranges[i]) {
            (TNode::Leaf(l), _) => self.leaves[*l as usize].distance(p),
            (_, Some((s, e))) => code::run(&self.full.code[s as usize..e as usize], |l| {
                self.leaves[l as usize].distance(p)
            })
            .unwrap_or(f64::INFINITY),
            (_, None) => unreachable!("only leaves are fused"),
        }
    }

    /// The field of one leaf alone.
    pub fn leaf_distance(&self, leaf: LeafId, p: DVec3) -> f64 {
        self.leaves[leaf.0 as usize].distance(p)
    }

    /// True if the leaf's field is its exact signed distance: a primitive under a rigid
    /// motion or uniform scale, other than a twisted or scaled extrusion or an extrusion
    /// of a 2D boolean.
    pub fn leaf_is_exact(&self, leaf: LeafId) -> bool {
        self.leaves[leaf.0 as usize].exact
    }

    /// The whole tree as a tape (to prune, or to sample like the field).
    pub fn tape(&self) -> Tape<'_> {
        Tape::new(self, self.full.clone())
    }

    /// An interval holding every value of the subtree's field at `node` over the box
    /// (see [`bounds`](super::bounds) for how it is made and what it guarantees).
    pub fn bound_over_box(&self, node: NodeId, aabb: &Aabb3) -> ValueRange {
        let i = self.node_index[node.0 as usize] as usize;
        let probe = Probe::new(self, aabb);
        match (&self.full.nodes[i], self.ranges[i]) {
            (TNode::Leaf(l), _) => probe.leaf(*l),
            (_, Some((s, e))) => {
                code::run(&self.full.code[s as usize..e as usize], |l| probe.leaf(l))
                    .unwrap_or(ValueRange::point(f64::INFINITY))
            }
            (_, None) => unreachable!("only leaves are fused"),
        }
    }

    /// [`DistanceField::bound_over_box`] of the whole tree (`+∞` for an empty model).
    pub fn bound(&self, aabb: &Aabb3) -> ValueRange {
        self.full.bound(self, aabb)
    }

    /// Prunes the whole tree to the box: see [`Tape::prune`].
    pub fn prune(&self, aabb: &Aabb3, mode: PruneMode) -> Pruned<'_> {
        self.full.prune(self, aabb, mode)
    }
}

/// The signed distance of a whole tree at `p` (prepares a [`DistanceField`] each call:
/// prepare one yourself for many queries). `+∞` for an empty or 2D model.
pub fn signed_distance(tree: &LoweredTree, p: DVec3) -> f64 {
    DistanceField::new(tree).distance(p)
}

/// The signed distance of the subtree at `node` (as [`signed_distance`]).
pub fn node_distance(tree: &LoweredTree, node: NodeId, p: DVec3) -> f64 {
    DistanceField::new(tree).node_distance(node, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sdf::primitives::box_distance;

    /// The range over a box holds every value of the box's distance inside it, and is
    /// attained (to rounding) at its nearest and farthest points: the bound is exact.
    #[test]
    fn aligned_box_range_is_exact() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let (centre, half) = (DVec3::new(0.3, -0.2, 0.1), DVec3::new(0.8, 0.5, 1.2));
        for _ in 0..2000 {
            let (a, b) = (
                DVec3::new(rnd(), rnd(), rnd()),
                DVec3::new(rnd(), rnd(), rnd()),
            );
            let aabb = Aabb3::new(a.min(b), a.max(b));
            let r = aligned_box_range(&aabb, centre, half, 1.0);
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for i in 0..=8 {
                for j in 0..=8 {
                    for k in 0..=8 {
                        let t = DVec3::new(i as f64, j as f64, k as f64) / 8.0;
                        let d = box_distance(aabb.min + t * aabb.size() - centre, half);
                        assert!(r.contains(d), "{d} outside {r:?} over {aabb:?}");
                        lo = lo.min(d);
                        hi = hi.max(d);
                    }
                }
            }
            // The farthest value is at a corner (sampled); the nearest at the point of
            // the box nearest the centre axis by axis, within a sample step of the grid.
            assert!((r.hi - hi).abs() < 1e-9, "hi {} vs sampled {hi}", r.hi);
            assert!(r.lo <= lo + 1e-12 && lo - r.lo <= aabb.size().length() / 8.0);
        }
    }
}
