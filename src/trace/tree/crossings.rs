//! Closest hits of small trees by classifying the leaves' crossings along the ray.
//!
//! Roth's classification of a ray against a CSG tree (S. D. Roth, "Ray casting for modeling
//! solids", 1982) with the tree's boolean function tabulated: for a tree of at most
//! [`MAX_TABLE_LEAVES`] leaves, [`MembershipTable`] holds, for every set of leaves a point
//! may be inside, whether the solid contains it. A ray then needs no interval lists per
//! node: every leaf whose box it meets gives its (regularized) intervals, their ends are
//! sorted, and the first end after `t_min` at which the table's answer changes is the hit.
//! Its leaf's normal is the solid's, flipped where entering the leaf leaves the solid.
//!
//! This agrees with the walk's sweep ([`super::walk`]) exactly when no two crossings lie
//! within the merge tolerance of each other from just before `t_min` up to just past the
//! hit: then every group of the sweep, at every node, is one crossing, and between
//! crossings both evaluate the same boolean function. Otherwise the answer is `None` and the
//! caller walks the tree, so ties (coincident faces, touching solids, rays leaving a
//! boolean edge) resolve exactly as the sweep resolves them. Knows nothing of files, the
//! language or rendering.

use super::walk::Scratch;
use super::{FNode, Hit, Kind, NONE, Query, Tracer};
use crate::trace::interval::Crossing;

/// Trees with two to this many leaves under the root get a [`MembershipTable`]
/// (`2¹⁶` bits, 8 KiB).
pub(crate) const MAX_TABLE_LEAVES: usize = 16;

/// The tree's boolean function over its leaves, tabulated.
#[derive(Debug, Clone)]
pub(crate) struct MembershipTable {
    /// `(leaf, its node)` for every leaf under the root; leaf `k` of this list is bit `k`
    /// of a state.
    pub(super) leaves: Vec<(u32, u32)>,
    /// Bit `s`: is a point inside exactly the leaves of state `s` inside the solid?
    bits: Vec<u64>,
    /// By bit: the leaf adds material (it is subtracted an even number of times).
    positive: Vec<bool>,
}

/// One end of one leaf's interval, for the sort.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LeafCrossing {
    t: f64,
    /// The leaf's bit in the state.
    bit: u32,
    /// Index of the crossing in the scratch buffer: `2·interval + (1 for its exit)`.
    at: u32,
}

impl LeafCrossing {
    /// End of interval `at / 2` (its exit if `at` is odd) of the leaf with this bit, at `t`.
    pub(super) fn new(t: f64, bit: u32, at: u32) -> LeafCrossing {
        LeafCrossing { t, bit, at }
    }
    pub(super) fn t(&self) -> f64 {
        self.t
    }
    pub(super) fn bit(&self) -> u32 {
        self.bit
    }
    pub(super) fn is_exit(&self) -> bool {
        self.at & 1 == 1
    }
}

impl MembershipTable {
    /// The table of the tree under `root`, if it has at most [`MAX_TABLE_LEAVES`] leaves,
    /// each met once.
    pub(super) fn build(nodes: &[FNode], kids: &[u32], root: u32) -> Option<MembershipTable> {
        // A union the ray starts outside of is walked nearest child first and stops at the
        // first entry (and one it starts inside of asks every child anyway): measured on
        // the Cornell box's walls, the table is 10 % slower there.
        if root == NONE || nodes[root as usize].kind == Kind::Union {
            return None;
        }
        let (mut leaves, mut positive) = (Vec::new(), Vec::new());
        if !collect_leaves(nodes, kids, root, true, &mut leaves, &mut positive) {
            return None;
        }
        // One leaf: the walk asks it directly, with nothing to sort.
        if leaves.len() < 2 {
            return None;
        }
        let mut seen: Vec<u32> = leaves.iter().map(|l| l.0).collect();
        seen.sort_unstable();
        seen.dedup();
        if seen.len() != leaves.len() {
            return None;
        }
        let mut bit_of_node = vec![NONE; nodes.len()];
        for (k, l) in leaves.iter().enumerate() {
            bit_of_node[l.1 as usize] = k as u32;
        }
        let states = 1usize << leaves.len();
        let mut bits = vec![0u64; states.div_ceil(64)];
        for state in 0..states {
            if contains(nodes, kids, &bit_of_node, root, state as u32) {
                bits[state >> 6] |= 1 << (state & 63);
            }
        }
        Some(MembershipTable {
            leaves,
            bits,
            positive,
        })
    }

    #[inline]
    fn contains(&self, state: u32) -> bool {
        (self.bits[(state >> 6) as usize] >> (state & 63)) & 1 != 0
    }
}

/// Pushes the leaves under `id` in order, with their polarity (`positive` at `id`); false
/// once there are too many.
fn collect_leaves(
    nodes: &[FNode],
    kids: &[u32],
    id: u32,
    positive: bool,
    out: &mut Vec<(u32, u32)>,
    polarity: &mut Vec<bool>,
) -> bool {
    let n = &nodes[id as usize];
    if let Kind::Leaf(l) = n.kind {
        out.push((l, id));
        polarity.push(positive);
        return out.len() <= MAX_TABLE_LEAVES;
    }
    let children = &kids[n.first as usize..(n.first + n.count) as usize];
    children.iter().enumerate().all(|(k, &c)| {
        let flip = n.kind == Kind::Difference && k > 0;
        collect_leaves(nodes, kids, c, positive != flip, out, polarity)
    })
}

/// Is a point inside exactly the leaves of `state` inside node `id`? (`bit_of_node`: each
/// leaf node's bit.)
fn contains(nodes: &[FNode], kids: &[u32], bit_of_node: &[u32], id: u32, state: u32) -> bool {
    let n = &nodes[id as usize];
    let children = &kids[n.first as usize..(n.first + n.count) as usize];
    let inside = |c: &u32| contains(nodes, kids, bit_of_node, *c, state);
    match n.kind {
        Kind::Leaf(_) => (state >> bit_of_node[id as usize]) & 1 != 0,
        Kind::Union => children.iter().any(inside),
        Kind::Intersection => children.iter().all(inside),
        Kind::Difference => {
            children.first().is_some_and(inside) && !children[1..].iter().any(inside)
        }
    }
}

/// What the crossings seen so far say, where the unseen leaves are outside.
pub(super) enum Sweep {
    /// The first crossing after `t_min` that changes the solid's state: its index in the
    /// sorted list, and whether the solid is entered there.
    Change(usize, bool),
    /// No change after `t_min`; whether the ray is inside at the end.
    NoChange(bool),
    /// Two crossings within the tolerance, at the later's `t`, before any change.
    Tie(f64),
}

impl MembershipTable {
    /// Sweeps the sorted crossings (module docs for the tie rule).
    pub(super) fn sweep(&self, crossings: &[LeafCrossing], t_min: f64, tol: f64) -> Sweep {
        let near = |a: f64, b: f64| b - a <= tol;
        let (mut state, mut inside) = (0u32, false);
        let mut prev = f64::NEG_INFINITY;
        for (k, c) in crossings.iter().enumerate() {
            if near(prev, c.t) && c.t > t_min - 2.0 * tol {
                return Sweep::Tie(c.t);
            }
            prev = c.t;
            state ^= 1 << c.bit;
            let now = self.contains(state);
            if now == inside {
                continue;
            }
            inside = now;
            if !(c.t > t_min) {
                continue;
            }
            return match crossings.get(k + 1) {
                Some(n) if near(c.t, n.t) => Sweep::Tie(n.t),
                _ => Sweep::Change(k, now),
            };
        }
        Sweep::NoChange(inside)
    }
}

impl<'t> Tracer<'t> {
    /// The closest hit by the table (module docs): `Some(hit or miss)`, or `None` when
    /// crossings lie too close together to decide without the sweep. Leaves `s.buf`,
    /// `s.order` and `s.crossings` in use.
    ///
    /// Leaves are evaluated in the order the ray enters their boxes, and the sweep is
    /// asked after each: a leaf not yet evaluated is outside before its box, so a change
    /// found more than the tolerance before the next box is the answer; and where only
    /// subtracted leaves are left (setting them outside can only add material), no change
    /// while outside means a miss.
    pub(super) fn closest_by_table(
        &self,
        table: &MembershipTable,
        q: &Query,
        t_min: f64,
        t_max: f64,
        s: &mut Scratch,
    ) -> Option<Option<Hit>> {
        s.order.clear();
        s.crossings.clear();
        for (k, &(_, node)) in table.leaves.iter().enumerate() {
            let n = &self.nodes[node as usize];
            if let Some((entry, _)) = q.slab.clip(n.min, n.max, t_min - q.tol, t_max + q.tol) {
                s.order.push((entry, k as u32));
            }
        }
        sort_by_entry(&mut s.order);
        let mut positive_left = s
            .order
            .iter()
            .filter(|o| table.positive[o.1 as usize])
            .count();
        // The first crossing after t_min seen so far: a change can be confirmed only there
        // or later.
        let mut first_after = f64::INFINITY;
        for i in 0..s.order.len() {
            let bit = s.order[i].1;
            let start = s.buf.len();
            self.eval_leaf(table.leaves[bit as usize].0, q, s);
            for (j, iv) in s.buf[start..].iter().enumerate() {
                let at = 2 * (start + j) as u32;
                for (t, at) in [(iv.enter.t, at), (iv.exit.t, at + 1)] {
                    if t.is_nan() {
                        return None;
                    }
                    s.crossings.push(LeafCrossing { t, bit, at });
                    if t > t_min {
                        first_after = first_after.min(t);
                    }
                }
            }
            positive_left -= usize::from(table.positive[bit as usize]);
            let next = s.order.get(i + 1).map_or(f64::INFINITY, |o| o.0);
            // Nothing the sweep could conclude yet: no change before the next box, and no
            // miss while leaves that add material are left.
            if first_after + q.tol >= next && positive_left > 0 {
                continue;
            }
            sort_crossings(&mut s.crossings);
            match table.sweep(&s.crossings, t_min, q.tol) {
                Sweep::Change(k, entering) if s.crossings[k].t + q.tol < next => {
                    return Some(self.table_hit(q, s, k, entering, t_max));
                }
                Sweep::Tie(t) if t < next => return None,
                Sweep::NoChange(inside)
                    if next == f64::INFINITY || (positive_left == 0 && !inside) =>
                {
                    return Some(None);
                }
                _ => {}
            }
        }
        Some(None)
    }

    /// The hit at sorted crossing `k`, where the solid is entered (or left).
    fn table_hit(
        &self,
        q: &Query,
        s: &Scratch,
        k: usize,
        entering: bool,
        t_max: f64,
    ) -> Option<Hit> {
        let c = s.crossings[k];
        if c.t > t_max {
            return None;
        }
        let iv = &s.buf[(c.at / 2) as usize];
        let leaf_entering = c.at & 1 == 0;
        let mut crossing = if leaf_entering { iv.enter } else { iv.exit };
        if crossing.is_clipped() {
            return None;
        }
        if leaf_entering != entering {
            crossing = Crossing::new(crossing.t, -crossing.normal, crossing.leaf);
        }
        Some(self.hit(q, crossing, entering))
    }
}

/// Sorts `(box entry, bit)` pairs: a few per ray.
fn sort_by_entry(o: &mut [(f64, u32)]) {
    for i in 1..o.len() {
        let x = o[i];
        let mut j = i;
        while j > 0 && (o[j - 1].0 > x.0 || (o[j - 1].0 == x.0 && o[j - 1].1 > x.1)) {
            o[j] = o[j - 1];
            j -= 1;
        }
        o[j] = x;
    }
}

/// Sorts by `t`, then bit, then enter before exit of the same interval (the order is
/// only ever used where no two `t` are within the tolerance, so it is just deterministic).
fn sort_crossings(c: &mut [LeafCrossing]) {
    let key = |x: &LeafCrossing| (x.t, x.bit, x.at);
    // Insertion sort: a few crossings per ray.
    for i in 1..c.len() {
        let x = c[i];
        let mut j = i;
        while j > 0 && {
            let (a, b) = (key(&c[j - 1]), key(&x));
            a.0 > b.0 || (a.0 == b.0 && (a.1, a.2) > (b.1, b.2))
        } {
            c[j] = c[j - 1];
            j -= 1;
        }
        c[j] = x;
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::super::{Ray, with_scratch};
    use super::*;
    use crate::trace::test_rng::{Rng, lowered};

    /// Rays answered by the table, and rays it left to the walk.
    #[derive(Debug, Default)]
    struct Tally {
        answered: usize,
        hits: usize,
        deferred: usize,
    }

    /// The table's answer, when it gives one, is the walk's, bit for bit.
    fn compare(tracer: &Tracer, q: &Query, t_min: f64, t_max: f64, tally: &mut Tally) {
        let table = tracer.table.as_ref().expect("a table");
        let by_table = with_scratch(|s| tracer.closest_by_table(table, q, t_min, t_max, s));
        let by_walk = with_scratch(|s| tracer.closest_by_walk(q, t_min, t_max, s));
        match by_table {
            Some(hit) => {
                assert_eq!(hit, by_walk, "{:?} [{t_min}, {t_max}]", q.ray);
                tally.answered += 1;
                tally.hits += usize::from(hit.is_some());
            }
            None => tally.deferred += 1,
        }
    }

    /// Rays through the model's box from outside and from inside, segments ending inside
    /// it, and rays leaving the surface at every hit found, to either side.
    fn random_rays(tracer: &Tracer, seed: u64, n: usize) -> Tally {
        let mut rng = Rng(seed);
        let b = tracer.tree().bbox().unwrap();
        let (c, h) = (b.center(), b.size() * 0.75);
        let r = b.size().length() * 1.5;
        let mut tally = Tally::default();
        for k in 0..n {
            let target = rng.in_box(c - h, c + h);
            let d = rng.unit();
            let (ray, t_max) = match k % 3 {
                0 => (Ray::new(target, d), f64::INFINITY),
                1 => (Ray::new(target - d * r, d), r * rng.range(0.8, 1.2)),
                _ => (Ray::new(target - d * r, d), f64::INFINITY),
            };
            compare(
                tracer,
                &tracer.query(&ray, 0.0, None),
                0.0,
                t_max,
                &mut tally,
            );
            let Some(hit) = tracer.closest_hit(&ray, 0.0, t_max) else {
                continue;
            };
            let l = tracer.leaving(&hit, rng.unit());
            let snap = Some((l.leaf.0, l.window, l.window_other));
            let q = tracer.query(&l.ray, l.t_min, snap);
            compare(tracer, &q, l.t_min, f64::INFINITY, &mut tally);
        }
        tally
    }

    const MODELS: [&str; 8] = [
        include_str!("../../../models/csg-dice.scad"),
        "difference() { sphere(1); rotate([10, 20, 30]) translate([0.1, 0.2, 0]) cube(1); }",
        "intersection() { translate([-0.6, 0, 0]) sphere(1); translate([0.6, 0, 0]) sphere(1); }",
        "module d(n) { if (n == 0) sphere(1); else difference() { sphere(n + 1); d(n - 1); } }\n\
         difference() { d(4); rotate([0, 30, 0]) cylinder(r = 1.5, h = 20, center = true); }",
        "intersection() { cube(2, center = true); sphere(1.3); \
         rotate([0, 0, 45]) cube(1.9, center = true); }",
        "difference() { cube(3, center = true); for (i = [0:9]) \
         translate([cos(i * 36), sin(i * 36), 0.3 * cos(i * 77)]) sphere(0.5); }",
        "difference() { polyhedron(points = [[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],\
         [0,0,-1]], faces = [[0,2,4],[2,1,4],[1,3,4],[3,0,4],[2,0,5],[1,2,5],[3,1,5],\
         [0,3,5]]); sphere(0.5); }",
        "intersection() { union() { sphere(1); translate([1, 0, 0]) sphere(0.8); } \
         difference() { cube([3, 1.5, 1.5], center = true); cylinder(r = 0.3, h = 4, \
         center = true); } }",
    ];

    #[test]
    fn the_table_answers_as_the_walk_on_random_and_leaving_rays() {
        for (k, src) in MODELS.iter().enumerate() {
            let tree = lowered(src);
            let tracer = Tracer::new(&tree).unwrap();
            let tally = random_rays(&tracer, 41 + k as u64, 6000);
            let rays = tally.answered + tally.deferred;
            // Generic rays tie (two crossings within ~1e-15 of the model's size) almost
            // never; the leaving rays at a boolean edge are the rare exception.
            assert!(tally.deferred * 100 <= rays, "model {k}: {tally:?}");
            assert!(tally.hits > rays / 10, "model {k}: {tally:?}");
        }
    }

    /// Coincident faces on rays through the ties (the table defers to the walk there and
    /// agrees with it elsewhere), and rays lying in the faces of a cube with three square
    /// holes (the half-open face rule leaves no tie to defer).
    #[test]
    fn exact_ties_are_left_to_the_walk() {
        let models = [
            ("difference() { cube([2, 2, 2]); cube([1, 2, 2]); }", true),
            (
                "difference() { cube(2); translate([1, 0, 0]) cube([1, 2, 2]); }",
                true,
            ),
            (
                "difference() { cube(3); translate([1, 1, -1]) cube([1, 1, 5]); \
                 translate([1, -1, 1]) cube([1, 5, 1]); translate([-1, 1, 1]) cube([5, 1, 1]); }",
                false,
            ),
        ];
        for (src, ties) in models {
            let tree = lowered(src);
            let tracer = Tracer::new(&tree).unwrap();
            let mut tally = Tally::default();
            for d in [DVec3::X, -DVec3::Y, DVec3::Z, DVec3::new(1.0, 0.0, -1.0)] {
                let u = if d.z == 0.0 { DVec3::Z } else { DVec3::Y };
                let v = d.cross(u).normalize();
                for i in -12..=12 {
                    for j in -12..=12 {
                        let p = DVec3::splat(1.5) + u * (i as f64 * 0.25) + v * (j as f64 * 0.25);
                        let ray = Ray::new(p - d * 10.0, d);
                        let q = tracer.query(&ray, 0.0, None);
                        compare(&tracer, &q, 0.0, f64::INFINITY, &mut tally);
                    }
                }
            }
            assert!(tally.hits > 0, "{src}: {tally:?}");
            assert_eq!(tally.deferred > 0, ties, "{src}: {tally:?}");
        }
    }

    #[test]
    fn unions_single_leaves_and_large_trees_have_no_table() {
        for src in [
            "sphere(1);",
            "union() { sphere(1); translate([1, 0, 0]) cube(1); }",
            "difference() { cube(40); for (i = [0:16]) translate([2 * i + 1, 1, 1]) cube(1); }",
        ] {
            let tree = lowered(src);
            assert!(Tracer::new(&tree).unwrap().table.is_none(), "{src}");
        }
        let tree = lowered(
            "difference() { cube(40); for (i = [0:14]) translate([2 * i, 1, 1]) cube(1); }",
        );
        assert!(Tracer::new(&tree).unwrap().table.is_some());
    }
}
