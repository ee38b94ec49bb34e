//! Booleans of interval lists: the entering/leaving state machine of Roth's ray casting
//! (S. D. Roth, "Ray casting for modeling solids", 1982), n-ary and regularized.
//!
//! Each child list is turned into [`Event`]s (an enter `+1` or an exit `−1` of one child,
//! with the child's role: a positive operand, or a subtracted one whose normals are
//! flipped). The events of all children are sorted by `(t, leaf, enter/exit)` and swept
//! once, keeping the count of positive operands and of subtracted operands the ray is in:
//!
//! * union: inside when at least one child is;
//! * intersection: inside when all `n` children are;
//! * difference (first child minus the others): inside the first and in none of the others.
//!
//! **Regularization.** Events closer together than a tolerance `tol` (in units of `t`) form
//! one *group*: a group starts at the first event not yet grouped and takes every later
//! event with `t ≤ start + tol`. The state is only looked at between groups, so a group
//! in which the ray leaves one child and enters another (touching solids), or enters and
//! leaves (a sheet of no thickness), or enters a solid and the hole cut out of it at once
//! (coincident faces), makes no transition at all: zero-length intervals vanish and
//! touching intervals merge, whatever the order of the children. Every list that comes out
//! has its crossings more than `tol` apart, so a child has at most one event per group.
//!
//! **Ties.** When a group changes the state, its crossing is the first event of the group
//! (in the sort order above) that moves towards the new state: an enter of a positive
//! operand or an exit of a subtracted one for an entering transition, the converse for an
//! exit. The sort order does not depend on the order of the children, so neither do the
//! `t` of the result; only the reported leaf of an exact tie (equal `t`) follows leaf ids.
//!
//! **Tolerance.** [`merge_tolerance`]: `MERGE_REL · (scale + |origin|∞) / |dir|∞`, with
//! `scale` the model's size (largest absolute coordinate of its box). The crossings of two
//! coincident faces computed through different transforms differ by a few ulps of the
//! coordinates involved (the ray origin's and the model's); `MERGE_REL = 2⁻⁴⁰ ≈ 9.1e-13`
//! leaves a margin of about 4,000 ulps for that, and is still far below any real feature
//! (a wall of 1e-9 of the model size survives). It is relative, so a model scaled by 1e-4 or
//! 1e5 resolves identically.
//!
//! Pure interval arithmetic: nothing here knows about primitives, trees, files or rendering.

// `!(x > y)` is deliberate throughout: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec3;

use super::interval::{Crossing, Interval, Intervals, Ray};
use crate::csg::lowered::LeafId;

/// Relative merge tolerance (see the module docs): `2⁻⁴⁰`.
pub const MERGE_REL: f64 = 1.0 / (1u64 << 40) as f64;

/// The merge tolerance in units of `t` for a ray through a model of size `scale` (the
/// largest absolute coordinate of its box): `MERGE_REL · (scale + |origin|∞) / |dir|∞`.
pub fn merge_tolerance(ray: &Ray, scale: f64) -> f64 {
    let d = ray.dir.abs().max_element();
    let o = ray.origin.abs().max_element();
    let tol = MERGE_REL * (scale + o) / d;
    if tol.is_finite() { tol } else { 0.0 }
}

/// A boolean operation on n children.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    Union,
    Intersection,
    /// The first child minus all the others.
    Difference,
}

/// One end of one child's interval, ready to be swept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub t: f64,
    /// Outward normal of the *result* if this event makes the transition (already flipped
    /// for subtracted children).
    pub normal: DVec3,
    pub leaf: u32,
    /// `+1` entering the child, `−1` leaving it.
    pub delta: i8,
    /// The child is subtracted (a difference's second or later child).
    pub neg: bool,
}

impl Event {
    fn crossing(&self) -> Crossing {
        Crossing::new(self.t, self.normal, LeafId(self.leaf))
    }

    /// Does this event move the state towards inside the result?
    fn towards_inside(&self) -> bool {
        (self.delta > 0) != self.neg
    }
}

/// Where the sweep writes its intervals.
pub trait IntervalSink {
    fn push_interval(&mut self, iv: Interval);
}

impl IntervalSink for Vec<Interval> {
    fn push_interval(&mut self, iv: Interval) {
        self.push(iv);
    }
}

impl IntervalSink for Intervals {
    fn push_interval(&mut self, iv: Interval) {
        self.push(iv);
    }
}

/// Appends the events of one child's list; `neg` for a subtracted child (normals flip).
pub fn push_events(list: &[Interval], neg: bool, events: &mut Vec<Event>) {
    let s = if neg { -1.0 } else { 1.0 };
    events.reserve(2 * list.len());
    for iv in list {
        for (c, delta) in [(iv.enter, 1i8), (iv.exit, -1i8)] {
            events.push(Event {
                t: c.t,
                normal: c.normal * s,
                leaf: c.leaf.0,
                delta,
                neg,
            });
        }
    }
}

/// Sorts events by `(t, leaf, exit before enter)`: a total order on the events of a tree
/// (a leaf appears in one place only), independent of the order of the children.
pub fn sort_events(events: &mut [Event]) {
    events.sort_unstable_by(|a, b| {
        t_cmp(a.t, b.t)
            .then(a.leaf.cmp(&b.leaf))
            .then(a.delta.cmp(&b.delta))
    });
}

/// The order of `t` in every merge: numeric (so `−0 = 0`), NaN last.
#[inline]
fn t_cmp(a: f64, b: f64) -> std::cmp::Ordering {
    a.partial_cmp(&b)
        .unwrap_or_else(|| a.is_nan().cmp(&b.is_nan()))
}

/// Sweeps sorted events of `n` children (`n` counts the subtracted ones for a difference)
/// and pushes the result's intervals, regularized with tolerance `tol` (module docs).
pub fn sweep(op: Op, n: usize, events: &[Event], tol: f64, out: &mut impl IntervalSink) {
    let n = n as i32;
    let (mut pos, mut neg) = (0i32, 0i32);
    let inside_of = |pos: i32, neg: i32| match op {
        Op::Union => pos > 0,
        Op::Intersection => pos >= n,
        Op::Difference => pos > 0 && neg == 0,
    };
    let mut inside = false;
    let mut pending = Crossing::clipped(f64::NEG_INFINITY);
    let mut i = 0;
    while i < events.len() {
        let limit = events[i].t + tol;
        let mut j = i;
        while j < events.len() && (j == i || events[j].t <= limit) {
            let e = &events[j];
            if e.neg {
                neg += e.delta as i32;
            } else {
                pos += e.delta as i32;
            }
            j += 1;
        }
        let now = inside_of(pos, neg);
        if now != inside {
            let rep = events[i..j]
                .iter()
                .find(|e| e.towards_inside() == now)
                .unwrap_or(&events[i]);
            if now {
                pending = rep.crossing();
            } else {
                out.push_interval(Interval::new(pending, rep.crossing()));
            }
            inside = now;
        }
        i = j;
    }
    if inside {
        out.push_interval(Interval::new(pending, Crossing::clipped(f64::INFINITY)));
    }
}

/// One child's list inside a shared buffer: `buf[start..end]`, subtracted or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    pub start: usize,
    pub end: usize,
    pub neg: bool,
}

/// The most runs [`sweep_runs`] merges directly; more go through events and a sort.
pub const MAX_RUNS: usize = 8;

/// As [`push_events`] + [`sort_events`] + [`sweep`] for the child lists `runs` of `buf`
/// (each sorted, as every list here is), merged on the fly without an event buffer:
/// a k-way merge in the same `(t, leaf, enter/exit)` order, so the result is identical.
/// `runs.len()` must be at most [`MAX_RUNS`].
pub fn sweep_runs(
    op: Op,
    n: usize,
    buf: &[Interval],
    runs: &[Run],
    tol: f64,
    out: &mut impl IntervalSink,
) {
    debug_assert!(runs.len() <= MAX_RUNS);
    let mut lists: [(&[Interval], bool); MAX_RUNS] = [(&[], false); MAX_RUNS];
    for (k, r) in runs.iter().enumerate() {
        lists[k] = (&buf[r.start..r.end], r.neg);
    }
    sweep_lists(op, n, &lists[..runs.len()], tol, out);
}

/// As [`sweep_runs`] for lists given as slices, each with its `neg` flag (at most
/// [`MAX_RUNS`]).
pub fn sweep_lists(
    op: Op,
    n: usize,
    lists: &[(&[Interval], bool)],
    tol: f64,
    out: &mut impl IntervalSink,
) {
    debug_assert!(lists.len() <= MAX_RUNS);
    if lists.len() == 2 && !lists[0].1 {
        return sweep_two(op, lists[0].0, lists[1].0, lists[1].1, tol, out);
    }
    let nr = lists.len();
    // Per list: the next crossing, counting two per interval (enter, exit).
    let mut cur = [0usize; MAX_RUNS];
    let mut end = [0usize; MAX_RUNS];
    for (k, l) in lists.iter().enumerate() {
        end[k] = 2 * l.0.len();
    }
    #[inline(always)]
    fn at(list: &[Interval], i: usize) -> (&Crossing, i8) {
        let iv = &list[i >> 1];
        if i & 1 == 0 {
            (&iv.enter, 1)
        } else {
            (&iv.exit, -1)
        }
    }
    // The list holding the next event in (t, leaf, enter/exit) order.
    let next = |cur: &[usize; MAX_RUNS]| -> Option<usize> {
        let mut best: Option<(usize, f64, u32, i8)> = None;
        for k in 0..nr {
            if cur[k] < end[k] {
                let (c, d) = at(lists[k].0, cur[k]);
                let better = match best {
                    None => true,
                    Some((_, t, l, bd)) => t_cmp(c.t, t)
                        .then(c.leaf.0.cmp(&l))
                        .then(d.cmp(&bd))
                        .is_lt(),
                };
                if better {
                    best = Some((k, c.t, c.leaf.0, d));
                }
            }
        }
        best.map(|b| b.0)
    };
    let crossing = |k: usize, i: usize| -> Crossing {
        let (c, _) = at(lists[k].0, i);
        if lists[k].1 {
            Crossing::new(c.t, -c.normal, c.leaf)
        } else {
            *c
        }
    };
    let n = n as i32;
    let (mut pos, mut neg) = (0i32, 0i32);
    let inside_of = |pos: i32, neg: i32| match op {
        Op::Union => pos > 0,
        Op::Intersection => pos >= n,
        Op::Difference => pos > 0 && neg == 0,
    };
    let mut inside = false;
    let mut pending = Crossing::clipped(f64::NEG_INFINITY);
    let mut head = next(&cur);
    while let Some(k0) = head {
        let first = (k0, cur[k0]);
        let limit = at(lists[k0].0, first.1).0.t + tol;
        // The first event of the group moving towards inside, and towards outside.
        let mut towards_in: Option<(usize, usize)> = None;
        let mut towards_out: Option<(usize, usize)> = None;
        let mut taken = false;
        while let Some(k) = head {
            let i = cur[k];
            let (c, delta) = at(lists[k].0, i);
            if taken && !(c.t <= limit) {
                break;
            }
            taken = true;
            let is_neg = lists[k].1;
            if is_neg {
                neg += delta as i32;
            } else {
                pos += delta as i32;
            }
            if (delta > 0) != is_neg {
                towards_in.get_or_insert((k, i));
            } else {
                towards_out.get_or_insert((k, i));
            }
            cur[k] += 1;
            head = next(&cur);
        }
        let now = inside_of(pos, neg);
        if now != inside {
            let (k, i) = if now { towards_in } else { towards_out }.unwrap_or(first);
            let c = crossing(k, i);
            if now {
                pending = c;
            } else {
                out.push_interval(Interval::new(pending, c));
            }
            inside = now;
        }
    }
    if inside {
        out.push_interval(Interval::new(pending, Crossing::clipped(f64::INFINITY)));
    }
}

/// As [`sweep_lists`] for exactly two lists, `a` and `b` (`b` subtracted when `b_neg`;
/// `a` is never subtracted): the common case, merged with two cursors.
pub fn sweep_two(
    op: Op,
    a: &[Interval],
    b: &[Interval],
    b_neg: bool,
    tol: f64,
    out: &mut impl IntervalSink,
) {
    #[inline(always)]
    fn at(list: &[Interval], i: usize) -> &Crossing {
        let iv = &list[i >> 1];
        if i & 1 == 0 { &iv.enter } else { &iv.exit }
    }
    if a.len() == 1 && b.len() == 1 && single_pair(op, &a[0], &b[0], b_neg, tol, out) {
        return;
    }
    let (na, nb) = (2 * a.len(), 2 * b.len());
    let (mut i, mut j) = (0usize, 0usize);
    // Which list the next event comes from: (t, leaf) order (their leaves differ).
    let from_a = |i: usize, j: usize| -> bool {
        if i >= na {
            return false;
        }
        if j >= nb {
            return true;
        }
        let (x, y) = (at(a, i), at(b, j));
        t_cmp(x.t, y.t)
            .then(x.leaf.0.cmp(&y.leaf.0))
            .then((i & 1).cmp(&(j & 1)).reverse())
            .is_lt()
    };
    // Inside each operand; the result's state from them.
    let (mut in_a, mut in_b) = (false, false);
    let inside_of = |in_a: bool, in_b: bool| match op {
        Op::Union => in_a || in_b,
        Op::Intersection => in_a && in_b,
        Op::Difference => in_a && !in_b,
    };
    let mut inside = false;
    let mut pending = Crossing::clipped(f64::NEG_INFINITY);
    while i < na || j < nb {
        let first_a = from_a(i, j);
        let limit = if first_a { at(a, i).t } else { at(b, j).t } + tol;
        // First event of the group moving towards inside / outside: (from a, index).
        let mut towards_in: Option<(bool, usize)> = None;
        let mut towards_out: Option<(bool, usize)> = None;
        let first = if first_a { (true, i) } else { (false, j) };
        let mut taken = false;
        loop {
            let take_a = from_a(i, j);
            let (c, k) = if take_a {
                if i >= na {
                    break;
                }
                (at(a, i), i)
            } else {
                if j >= nb {
                    break;
                }
                (at(b, j), j)
            };
            if taken && !(c.t <= limit) {
                break;
            }
            taken = true;
            let enter = k & 1 == 0;
            let towards = if take_a {
                in_a = enter;
                enter
            } else {
                in_b = enter;
                enter != b_neg
            };
            if towards {
                towards_in.get_or_insert((take_a, k));
            } else {
                towards_out.get_or_insert((take_a, k));
            }
            if take_a {
                i += 1;
            } else {
                j += 1;
            }
            if i >= na && j >= nb {
                break;
            }
        }
        let now = inside_of(in_a, in_b);
        if now != inside {
            let (is_a, k) = if now { towards_in } else { towards_out }.unwrap_or(first);
            let c = if is_a {
                *at(a, k)
            } else {
                let c = at(b, k);
                if b_neg {
                    Crossing::new(c.t, -c.normal, c.leaf)
                } else {
                    *c
                }
            };
            if now {
                pending = c;
            } else {
                out.push_interval(Interval::new(pending, c));
            }
            inside = now;
        }
    }
    if inside {
        out.push_interval(Interval::new(pending, Crossing::clipped(f64::INFINITY)));
    }
}

/// Two single intervals whose four ends are pairwise more than `tol` apart: every group
/// of the sweep holds one event, so the sweep reduces to interval arithmetic with each
/// end's own crossing. Returns false (having written nothing) when some ends are closer,
/// for the general sweep to decide.
#[inline]
fn single_pair(
    op: Op,
    a: &Interval,
    b: &Interval,
    b_neg: bool,
    tol: f64,
    out: &mut impl IntervalSink,
) -> bool {
    let (a0, a1, b0, b1) = (a.enter.t, a.exit.t, b.enter.t, b.exit.t);
    let apart = |x: f64, y: f64| (x - y).abs() > tol;
    if !(apart(a0, a1)
        && apart(b0, b1)
        && apart(a0, b0)
        && apart(a0, b1)
        && apart(a1, b0)
        && apart(a1, b1))
    {
        return false;
    }
    let flip = |c: Crossing| {
        if b_neg {
            Crossing::new(c.t, -c.normal, c.leaf)
        } else {
            c
        }
    };
    let disjoint = a1 < b0 || b1 < a0;
    match op {
        Op::Intersection => {
            if !disjoint {
                let enter = if a0 > b0 { a.enter } else { b.enter };
                let exit = if a1 < b1 { a.exit } else { b.exit };
                out.push_interval(Interval::new(enter, exit));
            }
        }
        Op::Union => {
            if disjoint {
                let (first, second) = if a0 < b0 { (a, b) } else { (b, a) };
                out.push_interval(*first);
                out.push_interval(*second);
            } else {
                let enter = if a0 < b0 { a.enter } else { b.enter };
                let exit = if a1 > b1 { a.exit } else { b.exit };
                out.push_interval(Interval::new(enter, exit));
            }
        }
        Op::Difference => {
            if disjoint {
                out.push_interval(*a);
            } else {
                if a0 < b0 {
                    out.push_interval(Interval::new(a.enter, flip(b.enter)));
                }
                if b1 < a1 {
                    out.push_interval(Interval::new(flip(b.exit), a.exit));
                }
            }
        }
    }
    true
}

/// True if a sorted list is already regular for `tol`: every interval longer than `tol`
/// and every gap wider.
pub fn is_regular(list: &[Interval], tol: f64) -> bool {
    let mut last = f64::NEG_INFINITY;
    for (k, iv) in list.iter().enumerate() {
        let ok_gap = k == 0 || iv.enter.t - last > tol;
        if !(ok_gap && iv.exit.t - iv.enter.t > tol) {
            return false;
        }
        last = iv.exit.t;
    }
    true
}

/// Combines child lists with `op` (for a difference, `lists[0]` minus the rest) into
/// `out` (appended). A convenience for callers outside the tree walk: it allocates its
/// event buffer.
pub fn combine(op: Op, lists: &[&[Interval]], tol: f64, out: &mut Intervals) {
    let mut events = Vec::new();
    for (k, l) in lists.iter().enumerate() {
        push_events(l, op == Op::Difference && k > 0, &mut events);
    }
    sort_events(&mut events);
    sweep(op, lists.len(), &events, tol, out);
}

/// Regularizes one list in place (drops intervals no longer than `tol`, merges gaps no
/// wider): the same rule as a boolean of one child.
pub fn regularize(list: &mut Intervals, tol: f64) {
    if is_regular(list, tol) {
        return;
    }
    let mut events = Vec::with_capacity(2 * list.len());
    push_events(list, false, &mut events);
    sort_events(&mut events);
    list.clear();
    sweep(Op::Union, 1, &events, tol, list);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iv(a: f64, b: f64, la: u32, lb: u32) -> Interval {
        Interval::new(
            Crossing::new(a, DVec3::X, LeafId(la)),
            Crossing::new(b, DVec3::Y, LeafId(lb)),
        )
    }

    fn ts(l: &Intervals) -> Vec<(f64, f64)> {
        l.iter().map(|i| (i.enter.t, i.exit.t)).collect()
    }

    /// The direct merges (`sweep_lists`, `sweep_two` and its single-pair shortcut) give
    /// exactly what the reference (events, sort, `sweep`) gives, ties and near-ties included.
    #[test]
    fn direct_merges_equal_the_reference() {
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as f64 / (1u64 << 31) as f64
        };
        let tol = 1e-3;
        for case in 0..20000 {
            let k = 2 + case % 7;
            let mut lists: Vec<Vec<Interval>> = Vec::new();
            for leaf in 0..k as u32 {
                let mut l = Vec::new();
                let mut t = (next() * 8.0).floor() * 0.25;
                for _ in 0..(1 + (next() * 3.0) as usize) {
                    // Ends on a coarse grid, sometimes nudged by less than tol.
                    let nudge = if next() < 0.3 {
                        (next() - 0.5) * tol
                    } else {
                        0.0
                    };
                    let a = t + nudge;
                    let b = a + 0.25 * (1.0 + (next() * 4.0).floor());
                    l.push(iv(a, b, leaf, leaf));
                    t = b + 0.25 * (1.0 + (next() * 3.0).floor());
                }
                lists.push(l);
            }
            for op in [Op::Union, Op::Intersection, Op::Difference] {
                let mut want = Intervals::new();
                let refs: Vec<&[Interval]> = lists.iter().map(|l| &l[..]).collect();
                combine(op, &refs, tol, &mut want);
                let slices: Vec<(&[Interval], bool)> = lists
                    .iter()
                    .enumerate()
                    .map(|(j, l)| (&l[..], op == Op::Difference && j > 0))
                    .collect();
                let mut got = Intervals::new();
                sweep_lists(op, k, &slices, tol, &mut got);
                assert_eq!(got, want, "{op:?} {lists:?}");
            }
        }
    }

    #[test]
    fn union_merges_touching_and_drops_nothing_else() {
        let a = [iv(0.0, 1.0, 0, 0)];
        let b = [iv(1.0, 2.0, 1, 1), iv(3.0, 4.0, 1, 1)];
        let mut out = Intervals::new();
        combine(Op::Union, &[&a, &b], 1e-9, &mut out);
        assert_eq!(ts(&out), vec![(0.0, 2.0), (3.0, 4.0)]);
        let mut out2 = Intervals::new();
        combine(Op::Union, &[&b, &a], 1e-9, &mut out2);
        assert_eq!(out, out2);
    }

    #[test]
    fn intersection_of_touching_is_empty() {
        let a = [iv(0.0, 1.0, 0, 0)];
        let b = [iv(1.0 + 1e-15, 2.0, 1, 1)];
        let mut out = Intervals::new();
        combine(Op::Intersection, &[&a, &b], 1e-12, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn difference_coincident_and_flipped_normal() {
        let a = [iv(0.0, 2.0, 0, 0)];
        let b = [iv(1e-16, 1.0, 1, 1)];
        let mut out = Intervals::new();
        combine(Op::Difference, &[&a, &b], 1e-12, &mut out);
        assert_eq!(ts(&out), vec![(1.0, 2.0)]);
        assert_eq!(out[0].enter.leaf, LeafId(1));
        assert_eq!(out[0].enter.normal, -DVec3::Y);
        let mut same = Intervals::new();
        combine(Op::Difference, &[&a, &a], 1e-12, &mut same);
        assert!(same.is_empty());
    }
}
