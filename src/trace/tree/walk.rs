//! The per-node evaluation behind [`Tracer`]'s queries: leaves, booleans with narrowing,
//! first-crossing unions and differences, occlusion, and the per-thread scratch they share
//! (see the parent module's docs for the rules). Knows nothing of files, the language or
//! rendering.

use std::cell::RefCell;

use super::super::boolean::{self, Event, Op, Run};
use super::super::interval::{Crossing, Interval, Intervals, Ray};
use super::super::polyhedron::PolyEvent;
use super::{FNode, Kind, NONE, Shape, Tracer};
use crate::accel::SlabRay;
use crate::csg::lowered::LeafId;

/// What one query needs at every node.
pub(crate) struct Query {
    pub(crate) ray: Ray,
    pub(crate) slab: SlabRay,
    pub(crate) tol: f64,
    /// Crossings at or before this are not hits (first-crossing unions).
    pub(super) hit_min: f64,
    /// Leaving a surface: (leaf, its window, other leaves' window).
    pub(super) snap: Option<(u32, f64, f64)>,
    /// The only parameters whose crossings the caller reads, padded (the whole line
    /// unless narrowed): the root solvers of revolutions search only there.
    pub(super) span: (f64, f64),
}

#[derive(Default)]
pub(crate) struct Scratch {
    pub(crate) buf: Vec<Interval>,
    pub(super) events: Vec<Event>,
    pub(super) leaf: Intervals,
    pub(super) poly: Vec<PolyEvent>,
    pub(super) acc: Vec<Interval>,
    pub(super) acc2: Vec<Interval>,
    pub(super) order: Vec<(f64, u32)>,
    pub(super) heap: Vec<(f64, u32)>,
    pub(super) crossings: Vec<super::crossings::LeafCrossing>,
}

pub(crate) fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    thread_local! {
        static SCRATCH: RefCell<Option<Scratch>> = const { RefCell::new(None) };
    }
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut slot) => {
            let s = slot.get_or_insert_with(Scratch::default);
            s.buf.clear();
            f(s)
        }
        Err(_) => f(&mut Scratch::default()),
    })
}

/// The child lists of one node in the scratch buffer, for [`boolean::sweep_runs`].
struct Runs {
    runs: [Run; boolean::MAX_RUNS],
    /// Non-empty lists pushed.
    count: usize,
    /// More than `MAX_RUNS`: only `first_end` is kept.
    overflow: bool,
    /// End of the first list (a difference's positive operand).
    first_end: usize,
}

impl Runs {
    fn new(start: usize) -> Runs {
        Runs {
            runs: [Run {
                start,
                end: start,
                neg: false,
            }; boolean::MAX_RUNS],
            count: 0,
            overflow: false,
            first_end: start,
        }
    }

    /// Records `buf[start..end]` if it is not empty.
    fn push(&mut self, start: usize, end: usize, neg: bool) {
        if end == start {
            return;
        }
        if self.count < boolean::MAX_RUNS {
            self.runs[self.count] = Run { start, end, neg };
        } else {
            self.overflow = true;
        }
        self.count += 1;
    }

    fn as_slice(&self) -> &[Run] {
        &self.runs[..self.count.min(boolean::MAX_RUNS)]
    }
}

/// The first crossing after `t_min`, and whether it enters.
pub(super) fn first_crossing(list: &[Interval], t_min: f64) -> Option<(Crossing, bool)> {
    for iv in list {
        if iv.enter.t > t_min {
            return Some((iv.enter, true));
        }
        if iv.exit.t > t_min {
            return Some((iv.exit, false));
        }
    }
    None
}

impl<'t> Tracer<'t> {
    /// Intervals of one leaf, regularized, appended to `s.buf`.
    #[inline]
    pub(crate) fn eval_leaf(&self, l: u32, q: &Query, s: &mut Scratch) {
        let leaf = &self.leaves[l as usize];
        let m = &leaf.local_from_world;
        let local = Ray::new(
            m.transform_point3(q.ray.origin),
            m.transform_vector3(q.ray.dir),
        );
        let id = LeafId(l);
        let start = s.buf.len();
        // Quadrics, boxes and polyhedra write straight into the stack; extrusions into
        // `s.leaf`.
        match &leaf.shape {
            Shape::Sphere(x) => x.ray_intervals_into(&local, id, &mut s.buf),
            Shape::Cuboid(x) => x.ray_intervals_into(&local, id, &mut s.buf),
            Shape::Cylinder(x) => x.ray_intervals_into(&local, id, &mut s.buf),
            Shape::Polyhedron(x) => x.ray_intervals_with(&local, id, &mut s.buf, &mut s.poly),
            Shape::Extrusion { rays, .. } => {
                s.leaf.clear();
                // An affine map keeps the ray's parameter: the span holds in the leaf's frame.
                rays.ray_intervals_within(&local, q.span, id, &mut s.leaf);
                s.buf.extend_from_slice(&s.leaf);
            }
        }
        if s.buf.len() == start {
            return;
        }
        if let Some((from, w_from, w_other)) = q.snap {
            let w = if from == l { w_from } else { w_other };
            snap_to_zero(&mut s.buf[start..], w);
        }
        if !boolean::is_regular(&s.buf[start..], q.tol) {
            s.events.clear();
            boolean::push_events(&s.buf[start..], false, &mut s.events);
            boolean::sort_events(&mut s.events);
            s.buf.truncate(start);
            boolean::sweep(Op::Union, 1, &s.events, q.tol, &mut s.buf);
        }
    }

    /// Replaces `s.buf[start..]` (children's lists, as `runs`; for more than
    /// [`boolean::MAX_RUNS`] lists only the first's end, `first_end`, is known) by their
    /// combination.
    fn merge(&self, op: Op, n: usize, start: usize, runs: &Runs, q: &Query, s: &mut Scratch) {
        if !runs.overflow {
            s.acc2.clear();
            boolean::sweep_runs(op, n, &s.buf, runs.as_slice(), q.tol, &mut s.acc2);
            s.buf.truncate(start);
            s.buf.extend_from_slice(&s.acc2);
            return;
        }
        s.events.clear();
        match op {
            Op::Difference => {
                boolean::push_events(&s.buf[start..runs.first_end], false, &mut s.events);
                boolean::push_events(&s.buf[runs.first_end..], true, &mut s.events);
            }
            _ => boolean::push_events(&s.buf[start..], false, &mut s.events),
        }
        boolean::sort_events(&mut s.events);
        s.buf.truncate(start);
        boolean::sweep(op, n, &s.events, q.tol, &mut s.buf);
    }

    /// Appends the intervals of node `id`, exact on `[t0, t1]`, to `s.buf`. With `first`,
    /// only exact up to just past the first crossing after `q.hit_min`.
    pub(super) fn eval(&self, id: u32, t0: f64, t1: f64, first: bool, q: &Query, s: &mut Scratch) {
        let n = &self.nodes[id as usize];
        if q.slab.clip(n.min, n.max, t0 - q.tol, t1 + q.tol).is_none() {
            return;
        }
        match n.kind {
            Kind::Leaf(l) => self.eval_leaf(l, q, s),
            _ => self.eval_boolean(n, t0, t1, first, q, s),
        }
    }

    #[inline(never)]
    fn eval_boolean(&self, n: &FNode, t0: f64, t1: f64, first: bool, q: &Query, s: &mut Scratch) {
        let start = s.buf.len();
        let kids = &self.kids[n.first as usize..(n.first + n.count) as usize];
        let mut runs = Runs::new(start);
        match n.kind {
            Kind::Leaf(_) => unreachable!("leaves are evaluated by eval_leaf"),
            Kind::Union if first && self.starts_outside(n, kids, q) => {
                self.union_first(n, kids, t0, t1, q, s)
            }
            Kind::Difference if first => self.difference_first(n, kids, t0, t1, q, s),
            Kind::Union => {
                if n.bvh != NONE {
                    self.bvhs[n.bvh as usize].traverse(&q.slab, t0 - q.tol, t1 + q.tol, |i, _| {
                        let before = s.buf.len();
                        self.eval(kids[i as usize], t0, t1, false, q, s);
                        runs.push(before, s.buf.len(), false);
                        true
                    });
                } else {
                    for &c in kids {
                        let before = s.buf.len();
                        self.eval(c, t0, t1, false, q, s);
                        runs.push(before, s.buf.len(), false);
                    }
                }
                if runs.count > 1 {
                    self.merge(Op::Union, runs.count, start, &runs, q, s);
                }
            }
            Kind::Intersection => {
                let (mut lo, mut hi) = (t0, t1);
                for &c in kids {
                    let before = s.buf.len();
                    self.eval(c, lo, hi, false, q, s);
                    if s.buf.len() == before {
                        s.buf.truncate(start);
                        return;
                    }
                    runs.push(before, s.buf.len(), false);
                    lo = lo.max(s.buf[before].enter.t - q.tol);
                    hi = hi.min(s.buf[s.buf.len() - 1].exit.t + q.tol);
                    if lo > hi {
                        s.buf.truncate(start);
                        return;
                    }
                }
                self.merge(Op::Intersection, kids.len(), start, &runs, q, s);
            }
            Kind::Difference => {
                self.eval(kids[0], t0, t1, false, q, s);
                let first_end = s.buf.len();
                if first_end == start {
                    return;
                }
                runs.push(start, first_end, false);
                runs.first_end = first_end;
                let lo = t0.max(s.buf[start].enter.t - q.tol);
                let hi = t1.min(s.buf[first_end - 1].exit.t + q.tol);
                let rest = &kids[1..];
                if n.bvh != NONE {
                    self.bvhs[n.bvh as usize].traverse(&q.slab, lo - q.tol, hi + q.tol, |i, _| {
                        let before = s.buf.len();
                        self.eval(rest[i as usize], lo, hi, false, q, s);
                        runs.push(before, s.buf.len(), true);
                        true
                    });
                } else {
                    for &c in rest {
                        let before = s.buf.len();
                        self.eval(c, lo, hi, false, q, s);
                        runs.push(before, s.buf.len(), true);
                    }
                }
                if runs.count > 1 {
                    self.merge(Op::Difference, runs.count, start, &runs, q, s);
                }
            }
        }
    }

    /// Pushes `(box entry, child)` for the children in `items` (all of `kids`, or those a
    /// BVH finds) whose box meets `[t0, t1]` onto `s.order`, sorted by entry from `base`.
    fn order_children(&self, bvh: u32, kids: &[u32], t0: f64, t1: f64, q: &Query, s: &mut Scratch) {
        let base = s.order.len();
        let push = |c: u32, s: &mut Scratch| {
            let k = &self.nodes[c as usize];
            if let Some((e, _)) = q.slab.clip(k.min, k.max, t0 - q.tol, t1 + q.tol) {
                s.order.push((e, c));
            }
        };
        if bvh != NONE {
            self.bvhs[bvh as usize].traverse(&q.slab, t0 - q.tol, t1 + q.tol, |i, _| {
                push(kids[i as usize], s);
                true
            });
        } else {
            for &c in kids {
                push(c, s);
            }
        }
        s.order[base..].sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    }

    /// Is the ray's point at `q.hit_min` outside every child's box of this union?
    fn starts_outside(&self, n: &FNode, kids: &[u32], q: &Query) -> bool {
        let p = q.ray.at(q.hit_min);
        if !p.is_finite() {
            return false;
        }
        let inside_box = |c: u32| {
            let k = &self.nodes[c as usize];
            k.min.cmple(p).all() && p.cmple(k.max).all()
        };
        if n.bvh != NONE {
            let mut any = false;
            self.bvhs[n.bvh as usize].traverse_point(p, |i| {
                any = inside_box(kids[i as usize]);
                !any
            });
            !any
        } else {
            !kids.iter().any(|&c| inside_box(c))
        }
    }

    /// A union asked for its first crossing only, the ray starting (at `hit_min`) outside
    /// every child's box (module docs): every child starts outside, so the first crossing
    /// is the nearest child's first entry; children are visited nearest first, asked for
    /// their first crossing only too, and the far end of the span shrinks behind the
    /// nearest entry found. Then what was visited is merged in one go, so the result does
    /// not depend on the visiting order.
    fn union_first(&self, n: &FNode, kids: &[u32], t0: f64, t1: f64, q: &Query, s: &mut Scratch) {
        let start = s.buf.len();
        let mut far = t1;
        let mut runs = Runs::new(start);
        let mut visit = |c: u32, far: &mut f64, s: &mut Scratch| {
            let before = s.buf.len();
            self.eval(c, t0, *far, true, q, s);
            if s.buf.len() == before {
                return;
            }
            runs.push(before, s.buf.len(), false);
            if let Some((c, _)) = first_crossing(&s.buf[before..], q.hit_min) {
                *far = far.min(c.t + 4.0 * q.tol);
            }
        };
        if n.bvh != NONE {
            self.bvhs[n.bvh as usize].traverse(&q.slab, t0 - q.tol, t1 + q.tol, |i, bvh_far| {
                visit(kids[i as usize], &mut far, s);
                *bvh_far = far + q.tol;
                true
            });
        } else {
            let obase = s.order.len();
            self.order_children(NONE, kids, t0, t1, q, s);
            let mut k = obase;
            while k < s.order.len() {
                let (e, c) = s.order[k];
                if e > far + q.tol {
                    break;
                }
                visit(c, &mut far, s);
                k += 1;
            }
            s.order.truncate(obase);
        }
        if runs.count > 1 {
            self.merge(Op::Union, runs.count, start, &runs, q, s);
        }
    }

    /// A difference asked for its first crossing only: subtracted children in order of
    /// their box entry, each taken off the running result, until the next child's box
    /// starts beyond the result's first crossing; then the first child and the visited
    /// ones are merged in one go, so the result does not depend on the order.
    fn difference_first(
        &self,
        n: &FNode,
        kids: &[u32],
        t0: f64,
        t1: f64,
        q: &Query,
        s: &mut Scratch,
    ) {
        let start = s.buf.len();
        self.eval(kids[0], t0, t1, false, q, s);
        let first_end = s.buf.len();
        if first_end == start {
            return;
        }
        let lo = t0.max(s.buf[start].enter.t - q.tol);
        let hi = t1.min(s.buf[first_end - 1].exit.t + q.tol);
        let abase = s.acc.len();
        let (acc, buf) = (&mut s.acc, &s.buf);
        acc.extend_from_slice(&buf[start..first_end]);
        let mut runs = Runs::new(start);
        runs.push(start, first_end, false);
        runs.first_end = first_end;
        // Whether the running result is exactly the merge of what `runs` holds.
        let mut exact = true;
        // Children whose lists start beyond the running first crossing are not taken off
        // until that crossing moves up to them.
        let mut pending: [(usize, usize); 8] = [(0, 0); 8];
        let (mut npending, mut pending_min) = (0usize, f64::INFINITY);
        let rest = &kids[1..];
        // Offered the subtracted children by increasing box entry `e`; false to stop.
        let mut offer = |e: f64, c: u32, s: &mut Scratch| -> bool {
            let f = loop {
                let Some((f, _)) = first_crossing(&s.acc[abase..], q.hit_min) else {
                    return false;
                };
                if npending > 0 && pending_min <= f.t + 2.0 * q.tol {
                    for &(b, e) in &pending[..npending] {
                        subtract_into_acc(abase, b, e, q.tol, s);
                    }
                    (npending, pending_min) = (0, f64::INFINITY);
                    continue;
                }
                break f;
            };
            if e > f.t + 4.0 * q.tol {
                return false;
            }
            let before = s.buf.len();
            self.eval(c, lo, hi, false, q, s);
            if s.buf.len() == before {
                return true;
            }
            runs.push(before, s.buf.len(), true);
            let enter = s.buf[before].enter.t;
            if enter > f.t + 2.0 * q.tol && npending < pending.len() {
                exact = false;
                pending[npending] = (before, s.buf.len());
                npending += 1;
                pending_min = pending_min.min(enter);
                return true;
            }
            exact &= runs.count == 2;
            subtract_into_acc(abase, before, s.buf.len(), q.tol, s);
            true
        };
        let obase = s.order.len();
        if n.bvh != NONE {
            // The heap lives in `s.heap` while `s` is handed to each child.
            let mut heap = std::mem::take(&mut s.heap);
            self.bvhs[n.bvh as usize].traverse_ordered(
                &q.slab,
                lo - q.tol,
                hi + q.tol,
                &mut heap,
                |i, e| offer(e, rest[i as usize], s),
            );
            s.heap = heap;
        } else {
            self.order_children(NONE, rest, lo, hi, q, s);
            let mut k = obase;
            while k < s.order.len() {
                let (e, c) = s.order[k];
                k += 1;
                if !offer(e, c, s) {
                    break;
                }
            }
        }
        s.order.truncate(obase);
        if runs.count > 1 {
            if exact {
                // One child taken off: the running result is the merge.
                let (acc, buf) = (&s.acc, &mut s.buf);
                buf.truncate(start);
                buf.extend_from_slice(&acc[abase..]);
            } else {
                self.merge(Op::Difference, runs.count, start, &runs, q, s);
            }
        }
        s.acc.truncate(abase);
    }

    /// Is there material of node `id` on `(t0, t1)`?
    pub(super) fn any(&self, id: u32, t0: f64, t1: f64, q: &Query, s: &mut Scratch) -> bool {
        let n = &self.nodes[id as usize];
        if q.slab.clip(n.min, n.max, t0 - q.tol, t1 + q.tol).is_none() {
            return false;
        }
        if n.kind == Kind::Union {
            let kids = &self.kids[n.first as usize..(n.first + n.count) as usize];
            if n.bvh != NONE {
                let mut found = false;
                self.bvhs[n.bvh as usize].traverse(&q.slab, t0 - q.tol, t1 + q.tol, |i, _| {
                    found = self.any(kids[i as usize], t0, t1, q, s);
                    !found
                });
                return found;
            }
            return kids.iter().any(|&c| self.any(c, t0, t1, q, s));
        }
        // Exact up to just past its first crossing after t0 (= `q.hit_min`) is enough: the
        // first interval reaching past t0 starts or ends there.
        let start = s.buf.len();
        self.eval(id, t0, t1, true, q, s);
        let found = s.buf[start..]
            .iter()
            .find(|iv| iv.exit.t > t0)
            .is_some_and(|iv| iv.enter.t < t1);
        s.buf.truncate(start);
        found
    }
}

/// `s.acc[abase..] −= s.buf[b..e]`.
fn subtract_into_acc(abase: usize, b: usize, e: usize, tol: f64, s: &mut Scratch) {
    combine_into_acc(Op::Difference, abase, b, e, tol, s);
}

/// `s.acc[abase..] = s.acc[abase..] op s.buf[b..e]` (for a difference, `buf` is subtracted).
fn combine_into_acc(op: Op, abase: usize, b: usize, e: usize, tol: f64, s: &mut Scratch) {
    s.acc2.clear();
    let lists = [
        (&s.acc[abase..], false),
        (&s.buf[b..e], op == Op::Difference),
    ];
    boolean::sweep_lists(op, 2, &lists, tol, &mut s.acc2);
    s.acc.truncate(abase);
    s.acc.extend_from_slice(&s.acc2);
}

/// Moves the crossing nearest `t = 0` to exactly 0 if it is within `window`.
fn snap_to_zero(list: &mut [Interval], window: f64) {
    let mut best: Option<(usize, bool, f64)> = None;
    for (k, iv) in list.iter().enumerate() {
        for (is_exit, t) in [(false, iv.enter.t), (true, iv.exit.t)] {
            if t.abs() <= window && best.is_none_or(|b| t.abs() < b.2) {
                best = Some((k, is_exit, t.abs()));
            }
        }
    }
    if let Some((k, is_exit, _)) = best {
        if is_exit {
            list[k].exit.t = 0.0;
        } else {
            list[k].enter.t = 0.0;
        }
    }
}
