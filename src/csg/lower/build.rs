//! Building boolean nodes in either arena (3D nodes, 2D profiles): flattening nested
//! nodes of the same operation, collapsing single children, and pruning by bounding boxes
//! (an intersection whose boxes do not overlap is empty; a subtrahend whose box misses the
//! first child's is dropped). Part of lowering; knows nothing of files or the language.

use super::{Aabb2, Aabb3, LKind, LNode, NodeId, PKind, PNode, ProfileId};
use crate::span::Span;

/// A boolean operation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Op {
    Union,
    Intersection,
    /// The first child minus the others.
    Difference,
}

/// Boolean nodes of either arena, for [`build`].
pub(super) trait BoolNode: Sized {
    type Id: Copy;
    type Bb: Copy;
    fn make_id(i: usize) -> Self::Id;
    fn index(id: Self::Id) -> usize;
    /// Moves the children out if this node is an `op` node (it is garbage afterwards).
    fn take_children_if(&mut self, op: Op) -> Option<Vec<Self::Id>>;
    fn bbox(&self) -> Self::Bb;
    fn make(op: Op, children: Vec<Self::Id>, bbox: Self::Bb, span: Span) -> Self;
    fn union(a: &Self::Bb, b: &Self::Bb) -> Self::Bb;
    fn overlap(a: &Self::Bb, b: &Self::Bb) -> Self::Bb;
    fn has_interior(b: &Self::Bb) -> bool;
}

macro_rules! bool_node {
    ($node:ident, $id:ident, $bb:ident, $kind:ident) => {
        impl BoolNode for $node {
            type Id = $id;
            type Bb = $bb;
            fn make_id(i: usize) -> $id {
                $id(i as u32)
            }
            fn index(id: $id) -> usize {
                id.0 as usize
            }
            fn take_children_if(&mut self, op: Op) -> Option<Vec<$id>> {
                match (&mut self.kind, op) {
                    ($kind::Union(c), Op::Union)
                    | ($kind::Intersection(c), Op::Intersection)
                    | ($kind::Difference(c), Op::Difference) => Some(std::mem::take(c)),
                    _ => None,
                }
            }
            fn bbox(&self) -> $bb {
                self.bbox
            }
            fn make(op: Op, children: Vec<$id>, bbox: $bb, span: Span) -> $node {
                let kind = match op {
                    Op::Union => $kind::Union(children),
                    Op::Intersection => $kind::Intersection(children),
                    Op::Difference => $kind::Difference(children),
                };
                $node { kind, bbox, span }
            }
            fn union(a: &$bb, b: &$bb) -> $bb {
                a.union(b)
            }
            fn overlap(a: &$bb, b: &$bb) -> $bb {
                a.intersection(b)
            }
            fn has_interior(b: &$bb) -> bool {
                b.has_interior()
            }
        }
    };
}

bool_node!(LNode, NodeId, Aabb3, LKind);
bool_node!(PNode, ProfileId, Aabb2, PKind);

/// Builds an `op` node over non-empty children (for a difference, `ids[0]` is the first
/// child), flattening and collapsing; `None` if the result is empty.
pub(super) fn build<N: BoolNode>(
    arena: &mut Vec<N>,
    op: Op,
    ids: Vec<N::Id>,
    span: Span,
) -> Option<N::Id> {
    let first = *ids.first()?;
    if ids.len() == 1 {
        return Some(first);
    }
    fn bbox_of<N: BoolNode>(arena: &[N], id: N::Id) -> N::Bb {
        arena[N::index(id)].bbox()
    }
    /// Pushes `id`, or its children if it is an `as_op` node. Each id is used by one parent
    /// only, so a spliced node is garbage: its children are moved, not copied (a chain of
    /// nested unions costs linear memory).
    fn splice<N: BoolNode>(arena: &mut [N], id: N::Id, as_op: Op, out: &mut Vec<N::Id>) {
        match arena[N::index(id)].take_children_if(as_op) {
            Some(c) if out.is_empty() => *out = c,
            Some(c) => out.extend(c),
            None => out.push(id),
        }
    }
    let mut children = Vec::with_capacity(ids.len());
    let bbox = match op {
        Op::Union | Op::Intersection => {
            for &id in &ids {
                splice(arena, id, op, &mut children);
            }
            let mut b = bbox_of(arena, first);
            for &id in &ids[1..] {
                let c = bbox_of(arena, id);
                b = if op == Op::Union {
                    N::union(&b, &c)
                } else {
                    N::overlap(&b, &c)
                };
            }
            if op == Op::Intersection && ids.len() > 1 && !N::has_interior(&b) {
                return None;
            }
            b
        }
        Op::Difference => {
            let fb = bbox_of(arena, first);
            let mut rest = Vec::new();
            for &id in &ids[1..] {
                splice(arena, id, Op::Union, &mut rest);
            }
            rest.retain(|&id| N::has_interior(&N::overlap(&fb, &bbox_of(arena, id))));
            if rest.is_empty() {
                return Some(first);
            }
            splice(arena, first, Op::Difference, &mut children);
            children.extend(rest);
            fb
        }
    };
    if children.len() == 1 {
        return Some(children[0]);
    }
    arena.push(N::make(op, children, bbox, span));
    Some(N::make_id(arena.len() - 1))
}
