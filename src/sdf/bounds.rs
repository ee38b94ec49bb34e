//! Interval bounds of the field over axis-aligned boxes, and pruning of the min/max tape to
//! what can matter in a box (Keeter, "Massively Parallel Rendering of Complex Closed-Form
//! Implicit Surfaces", SIGGRAPH 2020; the tape simplification of Fidget and libfive).
//!
//! **Bounds.** Every leaf field is 1-Lipschitz in world space (see
//! [`tree`](super::tree)), so over a box with centre c and half-diagonal r every value of
//! a leaf lies in `[f(c) − r, f(c) + r]`; the lower end is raised to the gap between the
//! box and the leaf's world box (no leaf field is below the exact distance to its box),
//! and an exact sphere gets its exact range (nearest and farthest point of the box). The
//! interval is widened by `1e-12·(|f(c)| + r + m)`, m the larger of the box's and the
//! model's largest coordinate, to absorb rounding in evaluating f. Intervals combine
//! exactly through min, max and negation, so a node's [`ValueRange`] holds every value
//! its field takes over the box.
//!
//! **Pruning** ([`Tape::prune`]) takes a box and returns [`Pruned::Empty`] when the
//! root's range is above 0 (no solid in the box), [`Pruned::Full`] when it is below 0
//! (all solid), or a reduced [`Tape`] over a subset of the leaves:
//! * [`PruneMode::Values`]: a min's child whose range lies above another child's upper end
//!   can never be the minimum there, and is dropped (a max's child below another's lower
//!   end likewise; a difference is a max of the first child and the negated others). The
//!   reduced tape returns the same value as the full one at every point of the box.
//! * [`PruneMode::Sign`]: in addition, a min's child positive over the whole box (a union
//!   member or difference subtrahend the box lies outside of) and a max's child negative
//!   over it (an intersection member containing the box) are dropped: the reduced field
//!   has the same sign as the full one at every point of the box (and is still
//!   1-Lipschitz), but its values are only distances to the reduced solid, which agrees
//!   with the full solid inside the box.
//!
//! A mesher wants `Sign` (fewest leaves; the zero set and signs in the box are the
//! model's); `Values` is for callers that need the distances themselves. A pruned tape
//! can be pruned again over a sub-box (an octree descent). Nothing here
//! knows about files, the language, ray tracing or rendering.

use glam::DVec3;

use super::code::{self, BLOCK, Op, TNode, Value};
use super::tree::DistanceField;
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::LeafId;

/// A closed range of field values, `lo ≤ hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueRange {
    pub lo: f64,
    pub hi: f64,
}

impl ValueRange {
    pub fn point(v: f64) -> ValueRange {
        ValueRange { lo: v, hi: v }
    }

    pub fn contains(&self, v: f64) -> bool {
        self.lo <= v && v <= self.hi
    }

    /// The field is positive (outside) over the whole box.
    pub fn is_positive(&self) -> bool {
        self.lo > 0.0
    }

    /// The field is negative (inside) over the whole box.
    pub fn is_negative(&self) -> bool {
        self.hi < 0.0
    }
}

impl Value for ValueRange {
    #[inline]
    fn min(self, o: ValueRange) -> ValueRange {
        ValueRange {
            lo: self.lo.min(o.lo),
            hi: self.hi.min(o.hi),
        }
    }
    #[inline]
    fn max(self, o: ValueRange) -> ValueRange {
        ValueRange {
            lo: self.lo.max(o.lo),
            hi: self.hi.max(o.hi),
        }
    }
    #[inline]
    fn neg(self) -> ValueRange {
        ValueRange {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

/// How much [`Tape::prune`] may change the field inside the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PruneMode {
    /// Same values at every point of the box.
    Values,
    /// Same signs at every point of the box; fewer leaves.
    Sign,
}

/// What a box holds, as far as the bounds can prove.
#[derive(Debug, Clone)]
pub enum Pruned<'a> {
    /// No solid anywhere in the box (the field is positive over it).
    Empty,
    /// Solid everywhere in the box (the field is negative over it).
    Full,
    /// The surface may cross the box; this tape is all that matters there.
    Tape(Tape<'a>),
}

/// Reusable buffers of [`Tape::kept_leaves`] (and of every prune's passes).
#[derive(Debug, Default)]
pub struct KeepScratch {
    range: Vec<ValueRange>,
    keep: Vec<bool>,
    leaves: Vec<LeafId>,
}

impl KeepScratch {
    /// The leaves of the last [`KeptLeaves::Leaves`] answer.
    pub fn leaves(&self) -> &[LeafId] {
        &self.leaves
    }
}

/// What [`Tape::kept_leaves`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeptLeaves {
    Empty,
    Full,
    /// The surface may cross the box; [`KeepScratch::leaves`] lists what matters there.
    Leaves,
}

enum Kept {
    Empty,
    Full,
    Some(u32),
}

/// Leaf ranges over one box.
pub(crate) struct Probe<'a> {
    field: &'a DistanceField,
    aabb: Aabb3,
    center: DVec3,
    radius: f64,
    base: f64,
}

impl<'a> Probe<'a> {
    pub(crate) fn new(field: &'a DistanceField, aabb: &Aabb3) -> Probe<'a> {
        Probe {
            field,
            aabb: *aabb,
            center: aabb.center(),
            radius: 0.5 * aabb.size().length(),
            base: aabb.magnitude().max(field.scale),
        }
    }

    #[inline]
    pub(crate) fn leaf(&self, l: u32) -> ValueRange {
        self.field.leaves[l as usize].range(&self.aabb, self.center, self.radius, self.base)
    }
}

/// A min/max tree over the field's leaves, with its code.
#[derive(Debug, Clone)]
pub(crate) struct TapeData {
    pub(crate) nodes: Vec<TNode>,
    root: Option<u32>,
    pub(crate) code: Vec<Op>,
    leaves: Vec<LeafId>,
}

impl TapeData {
    /// Compiles an arena (children before parents); returns the code range of each node.
    pub(crate) fn new(nodes: Vec<TNode>, root: Option<u32>) -> (TapeData, Vec<Option<(u32, u32)>>) {
        let (code, ranges) = match root {
            Some(r) => {
                let c = code::compile(&nodes, r);
                (c.code, c.ranges)
            }
            None => (Vec::new(), vec![None; nodes.len()]),
        };
        let mut leaves: Vec<LeafId> = nodes
            .iter()
            .filter_map(|n| match n {
                TNode::Leaf(l) => Some(LeafId(*l)),
                _ => None,
            })
            .collect();
        leaves.sort_unstable();
        leaves.dedup();
        let data = TapeData {
            nodes,
            root,
            code,
            leaves,
        };
        (data, ranges)
    }

    #[inline]
    pub(crate) fn distance(&self, field: &DistanceField, p: DVec3) -> f64 {
        code::run(&self.code, |l| field.leaves[l as usize].distance(p)).unwrap_or(f64::INFINITY)
    }

    pub(crate) fn bound(&self, field: &DistanceField, aabb: &Aabb3) -> ValueRange {
        let probe = Probe::new(field, aabb);
        code::run(&self.code, |l| probe.leaf(l)).unwrap_or(ValueRange::point(f64::INFINITY))
    }

    /// The two passes of [`TapeData::prune`] without the rebuild: value ranges over the box
    /// bottom up, then top down which nodes are still needed (`scratch.keep`).
    fn keep_pass(
        &self,
        field: &DistanceField,
        aabb: &Aabb3,
        mode: PruneMode,
        scratch: &mut KeepScratch,
    ) -> Kept {
        let Some(root) = self.root else {
            return Kept::Empty;
        };
        if aabb.is_empty() {
            return Kept::Empty;
        }
        let probe = Probe::new(field, aabb);
        // Bottom-up ranges (the arena lists children first).
        let range = &mut scratch.range;
        range.clear();
        for n in &self.nodes {
            let r = match n {
                TNode::Leaf(l) => probe.leaf(*l),
                TNode::Min(c) => fold(c, range, ValueRange::min),
                TNode::Max(c) => fold(c, range, ValueRange::max),
                TNode::Neg(c) => range[*c as usize].neg(),
            };
            range.push(r);
        }
        let rr: ValueRange = range[root as usize];
        if rr.is_positive() {
            return Kept::Empty;
        }
        if rr.is_negative() {
            return Kept::Full;
        }
        // Top-down: which nodes are still needed.
        let sign = mode == PruneMode::Sign;
        let keep = &mut scratch.keep;
        keep.clear();
        keep.resize(self.nodes.len(), false);
        keep[root as usize] = true;
        for i in (0..self.nodes.len()).rev() {
            if !keep[i] {
                continue;
            }
            match &self.nodes[i] {
                TNode::Leaf(_) => {}
                TNode::Neg(c) => keep[*c as usize] = true,
                TNode::Min(cs) => {
                    let top = range[i].hi;
                    for &c in cs {
                        let r = range[c as usize];
                        keep[c as usize] = !(r.lo > top || (sign && r.is_positive()));
                    }
                }
                TNode::Max(cs) => {
                    let bottom = range[i].lo;
                    for &c in cs {
                        let r = range[c as usize];
                        keep[c as usize] = !(r.hi < bottom || (sign && r.is_negative()));
                    }
                }
            }
        }
        Kept::Some(root)
    }

    /// What [`TapeData::prune`] would keep over the box, without building the tape: empty,
    /// full, or the leaves the pruned tape would read (sorted, each once, in
    /// `scratch.leaves`). For callers that ask many boxes and need only the leaves.
    pub(crate) fn kept_leaves(
        &self,
        field: &DistanceField,
        aabb: &Aabb3,
        mode: PruneMode,
        scratch: &mut KeepScratch,
    ) -> KeptLeaves {
        match self.keep_pass(field, aabb, mode, scratch) {
            Kept::Empty => KeptLeaves::Empty,
            Kept::Full => KeptLeaves::Full,
            Kept::Some(_) => {
                scratch.leaves.clear();
                for (n, &k) in self.nodes.iter().zip(&scratch.keep) {
                    if let (TNode::Leaf(l), true) = (n, k) {
                        scratch.leaves.push(LeafId(*l));
                    }
                }
                scratch.leaves.sort_unstable();
                scratch.leaves.dedup();
                KeptLeaves::Leaves
            }
        }
    }

    pub(crate) fn prune<'a>(
        &self,
        field: &'a DistanceField,
        aabb: &Aabb3,
        mode: PruneMode,
    ) -> Pruned<'a> {
        let mut scratch = KeepScratch::default();
        let root = match self.keep_pass(field, aabb, mode, &mut scratch) {
            Kept::Empty => return Pruned::Empty,
            Kept::Full => return Pruned::Full,
            Kept::Some(root) => root,
        };
        let keep = &scratch.keep;
        // Rebuild the kept nodes; a min or max left with one child becomes that child,
        // and a double negation cancels.
        let mut new_index = vec![u32::MAX; self.nodes.len()];
        let mut nodes: Vec<TNode> = Vec::new();
        for (i, n) in self.nodes.iter().enumerate() {
            if !keep[i] {
                continue;
            }
            let kids = || -> Vec<u32> {
                n.children()
                    .iter()
                    .filter(|&&c| keep[c as usize])
                    .map(|&c| new_index[c as usize])
                    .collect()
            };
            let made = match n {
                TNode::Leaf(l) => Some(TNode::Leaf(*l)),
                TNode::Neg(c) => match &nodes[new_index[*c as usize] as usize] {
                    TNode::Neg(g) => {
                        new_index[i] = *g;
                        None
                    }
                    _ => Some(TNode::Neg(new_index[*c as usize])),
                },
                TNode::Min(_) | TNode::Max(_) => {
                    let k = kids();
                    if k.len() == 1 {
                        new_index[i] = k[0];
                        None
                    } else if matches!(n, TNode::Min(_)) {
                        Some(TNode::Min(k))
                    } else {
                        Some(TNode::Max(k))
                    }
                }
            };
            if let Some(node) = made {
                nodes.push(node);
                new_index[i] = nodes.len() as u32 - 1;
            }
        }
        let root = new_index[root as usize];
        // Keep only what the new root reaches (a collapsed negation leaves its Neg node).
        let order = code::post_order(root, |i| nodes[i as usize].children().to_vec(), nodes.len());
        let mut remap = vec![u32::MAX; nodes.len()];
        let mut compact = Vec::with_capacity(order.len());
        for id in order {
            let node = match &nodes[id as usize] {
                TNode::Leaf(l) => TNode::Leaf(*l),
                TNode::Neg(c) => TNode::Neg(remap[*c as usize]),
                TNode::Min(c) => TNode::Min(c.iter().map(|&c| remap[c as usize]).collect()),
                TNode::Max(c) => TNode::Max(c.iter().map(|&c| remap[c as usize]).collect()),
            };
            compact.push(node);
            remap[id as usize] = compact.len() as u32 - 1;
        }
        let root = remap[root as usize];
        let (data, _) = TapeData::new(compact, Some(root));
        Pruned::Tape(Tape::new(field, data))
    }
}

fn fold(
    c: &[u32],
    range: &[ValueRange],
    f: fn(ValueRange, ValueRange) -> ValueRange,
) -> ValueRange {
    let mut it = c.iter().map(|&i| range[i as usize]);
    let first = it.next().unwrap_or(ValueRange::point(f64::INFINITY));
    it.fold(first, f)
}

/// A min/max program over some of a [`DistanceField`]'s leaves: the whole tree
/// ([`DistanceField::tape`]) or what [`Tape::prune`] left of it for a box.
#[derive(Debug, Clone)]
pub struct Tape<'a> {
    field: &'a DistanceField,
    data: TapeData,
}

impl<'a> Tape<'a> {
    pub(crate) fn new(field: &'a DistanceField, data: TapeData) -> Tape<'a> {
        Tape { field, data }
    }

    /// The field this tape computes, at `p` (`+∞` for an empty tape).
    #[inline]
    pub fn distance(&self, p: DVec3) -> f64 {
        self.data.distance(self.field, p)
    }

    /// [`Tape::distance`] at many points (`out[i]` for `points[i]`).
    ///
    /// Evaluates blocks of points instruction by instruction (faster than calling
    /// [`Tape::distance`] per point; the same values).
    pub fn distances(&self, points: &[DVec3], out: &mut [f64]) {
        let mut stack = Vec::new();
        for (p, o) in points.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            let n = p.len().min(o.len());
            code::run_block(&self.data.code, &mut o[..n], &mut stack, |l, v| {
                self.field.leaves[l as usize].distances(&p[..n], v)
            });
        }
    }

    /// A range holding every value of this tape's field over the box.
    pub fn bound(&self, aabb: &Aabb3) -> ValueRange {
        self.data.bound(self.field, aabb)
    }

    /// Prunes this tape to the box (module docs): the guarantees hold relative to this
    /// tape, so pruning a pruned tape over a sub-box keeps them relative to the full field.
    pub fn prune(&self, aabb: &Aabb3, mode: PruneMode) -> Pruned<'a> {
        self.data.prune(self.field, aabb, mode)
    }

    /// What [`Tape::prune`] would keep over the box (empty, full, or which leaves, in
    /// `scratch`), without building the pruned tape.
    pub fn kept_leaves(
        &self,
        aabb: &Aabb3,
        mode: PruneMode,
        scratch: &mut KeepScratch,
    ) -> KeptLeaves {
        self.data.kept_leaves(self.field, aabb, mode, scratch)
    }

    /// The leaf whose own signed distance this whole tape is (not negated), if it is one.
    pub fn sole_leaf(&self) -> Option<LeafId> {
        match self.data.code.as_slice() {
            [Op::Leaf(l)] => Some(LeafId(*l)),
            _ => None,
        }
    }

    /// The leaves this tape reads, sorted.
    pub fn leaves(&self) -> &[LeafId] {
        &self.data.leaves
    }

    /// The number of instructions (a leaf evaluation each, plus the combining ones).
    pub fn len(&self) -> usize {
        self.data.code.len()
    }

    pub fn is_empty(&self) -> bool {
        self.data.code.is_empty()
    }

    /// The field this tape belongs to.
    pub fn field(&self) -> &'a DistanceField {
        self.field
    }
}
