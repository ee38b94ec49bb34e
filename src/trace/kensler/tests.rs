//! The single-hit kernel against the interval path ([`Tracer::closest_hit`]): the tables
//! against their derivation from the operations, and the hits of both on random rays, on
//! the benchmark views and on models built of exact ties.

use super::*;
use crate::bench::{MODELS, OrthoView, ViewDirection};
use crate::csg::lowered::LoweredTree;
use crate::trace::merge_tolerance;
use crate::trace::test_rng::{Rng, lowered};

/// The cells a table can reach, derived from the operation alone: against a Miss the other
/// operand's crossings are the node's (return them) or the node is empty (a miss);
/// otherwise the closer crossing is returned when it changes the node's state, else its
/// operand is advanced. `None` for cells that cannot occur.
fn derived(op: Op, ca: Class, cb: Class, a_closer: bool) -> Option<Action> {
    let closer = if a_closer { ca } else { cb };
    if closer == Class::Miss {
        return None;
    }
    if cb == Class::Miss {
        return Some(
            match (inside_of(op, false, false), inside_of(op, true, false)) {
                (false, true) => Action::ReturnA,
                _ => Action::ReturnMiss,
            },
        );
    }
    if ca == Class::Miss {
        return Some(
            match (inside_of(op, false, false), inside_of(op, false, true)) {
                (false, true) => Action::ReturnB,
                _ => Action::ReturnMiss,
            },
        );
    }
    let (in_a, in_b) = (ca == Class::Exit, cb == Class::Exit);
    let before = inside_of(op, in_a, in_b);
    let after = if a_closer {
        inside_of(op, !in_a, in_b)
    } else {
        inside_of(op, in_a, !in_b)
    };
    Some(match (after != before, a_closer) {
        (true, true) => Action::ReturnA,
        (true, false) => Action::ReturnB,
        (false, true) => Action::AdvanceA,
        (false, false) => Action::AdvanceB,
    })
}

#[test]
fn tables_are_the_operations_truth_tables() {
    let classes = [Class::Enter, Class::Exit, Class::Miss];
    let mut reachable = 0;
    for op in [Op::Union, Op::Intersection, Op::Difference] {
        for ca in classes {
            for cb in classes {
                for a_closer in [true, false] {
                    let got = table(op)[ca as usize][cb as usize][usize::from(!a_closer)];
                    match derived(op, ca, cb, a_closer) {
                        Some(want) => {
                            reachable += 1;
                            assert_eq!(got, want, "{op:?} {ca:?} {cb:?} A closer: {a_closer}");
                        }
                        None => assert_eq!(got, Action::ReturnMiss, "{op:?} {ca:?} {cb:?}"),
                    }
                }
            }
        }
    }
    // Per operation: 4 cells of two crossings × 2 closers, 2 cells against a Miss each side.
    assert_eq!(reachable, 3 * (4 * 2 + 2 + 2));
}

/// Rays compared and the disagreements excused as near ties.
#[derive(Debug, Default)]
struct Tally {
    rays: usize,
    hits: usize,
    excused: usize,
}

/// Do two surfaces' crossings (or a crossing and the ray's start) lie within `4·tol` of
/// each other at or before the later of the two hits? Then the grouping of the sweep and of
/// the single-hit steps may differ (module docs), and so may the hits.
fn near_tie(tracer: &Tracer, ray: &Ray, t_min: f64, horizon: f64) -> bool {
    let q = tracer.query(ray, t_min, None);
    let window = 4.0 * q.tol;
    let mut ts: Vec<(f64, u32)> = Vec::new();
    with_scratch(|s| {
        for l in 0..tracer.tree().leaves.len() as u32 {
            let start = s.buf.len();
            tracer.eval_leaf(l, &q, s);
            for iv in &s.buf[start..] {
                ts.push((iv.enter.t, l));
                ts.push((iv.exit.t, l));
            }
            s.buf.truncate(start);
        }
    });
    ts.retain(|(t, _)| *t <= horizon + window && *t >= t_min - window);
    ts.sort_by(|a, b| a.0.total_cmp(&b.0));
    ts.iter().any(|(t, _)| (t - t_min).abs() <= window)
        || ts
            .windows(2)
            .any(|w| w[0].1 != w[1].1 && w[1].0 - w[0].0 <= window)
}

/// Both kernels on one ray: the same hit or miss, `t` within the merge tolerance, the same
/// leaf, side and normal; else the ray must be a near tie (counted).
fn compare(tracer: &Tracer, ray: &Ray, t_min: f64, t_max: f64, tally: &mut Tally, strict: bool) {
    let want = tracer.closest_hit(ray, t_min, t_max);
    let got = tracer.closest_hit_single(ray, t_min, t_max);
    tally.rays += 1;
    tally.hits += usize::from(want.is_some());
    let tol = merge_tolerance(ray, tracer.scale());
    let agree = match (&want, &got) {
        (None, None) => true,
        (Some(w), Some(g)) => {
            (w.t - g.t).abs() <= tol
                && w.leaf == g.leaf
                && w.entering == g.entering
                && w.normal.dot(g.normal) > 1.0 - 1e-9
        }
        _ => false,
    };
    if agree {
        return;
    }
    let horizon = [&want, &got]
        .iter()
        .filter_map(|h| h.map(|h| h.t))
        .fold(f64::NEG_INFINITY, f64::max);
    let horizon = if want.is_none() || got.is_none() {
        t_max
    } else {
        horizon
    };
    if !strict && near_tie(tracer, ray, t_min, horizon) {
        tally.excused += 1;
        return;
    }
    panic!("{ray:?} [{t_min}, {t_max}]: intervals {want:?}, single hit {got:?}");
}

/// Rays from outside the (enlarged) box through it, rays starting inside it, and
/// segments ending inside it.
fn random_rays(tree: &LoweredTree, tracer: &Tracer, seed: u64, n: usize) -> Tally {
    let mut rng = Rng(seed);
    let b = tree.bbox().unwrap();
    let (c, h) = (b.center(), b.size() * 0.75 + DVec3::splat(1e-9));
    let r = b.size().length() * 1.5 + 1e-9;
    let mut tally = Tally::default();
    for k in 0..n {
        let target = rng.in_box(c - h, c + h);
        let d = rng.unit();
        match k % 4 {
            // From inside the box: unions and differences start inside children.
            0 => compare(
                tracer,
                &Ray::new(target, d),
                0.0,
                f64::INFINITY,
                &mut tally,
                false,
            ),
            // A segment ending near the target.
            1 => {
                let t_max = r * rng.range(0.8, 1.2);
                compare(
                    tracer,
                    &Ray::new(target - d * r, d),
                    0.0,
                    t_max,
                    &mut tally,
                    false,
                )
            }
            _ => compare(
                tracer,
                &Ray::new(target - d * r, d),
                0.0,
                f64::INFINITY,
                &mut tally,
                false,
            ),
        }
    }
    tally
}

const SPHERE_MINUS_CUBE: &str =
    "difference() { sphere(1); rotate([10, 20, 30]) translate([0.1, 0.2, 0]) cube(1); }";
const LENS: &str =
    "intersection() { translate([-0.6, 0, 0]) sphere(1); translate([0.6, 0, 0]) sphere(1); }";
const NESTED: &str = "module d(n) { if (n == 0) sphere(1); else difference() { sphere(n + 1); \
    d(n - 1); } }\ndifference() { d(4); rotate([0, 30, 0]) cylinder(r = 1.5, h = 20, center = true); }";
const OVERLAPPING: &str = "union() { for (i = [0:11]) translate([0.7 * cos(i * 47), \
    0.7 * sin(i * 61), 0.5 * cos(i * 83)]) sphere(0.45 + 0.03 * i); }";
const FEW_OVERLAPPING: &str =
    "union() { sphere(1); translate([0.8, 0, 0]) sphere(0.7); translate([0, 0.9, 0.2]) cube(1); }";
const TRIPLE: &str = "intersection() { cube(2, center = true); sphere(1.3); \
    rotate([0, 0, 45]) cube(1.9, center = true); }";
const HOLES: &str = "difference() { cube(3, center = true); for (i = [0:9]) \
    translate([cos(i * 36), sin(i * 36), 0.3 * cos(i * 77)]) sphere(0.5); }";
const OCTAHEDRON_MINUS_SPHERE: &str = "difference() { polyhedron(points = [[1,0,0],[-1,0,0],\
    [0,1,0],[0,-1,0],[0,0,1],[0,0,-1]], faces = [[0,2,4],[2,1,4],[1,3,4],[3,0,4],[2,0,5],\
    [1,2,5],[3,1,5],[0,3,5]]); sphere(0.5); }";

/// A ray within `4·tol` of a tie is about as likely as a uniform `t` falling in a window
/// of `8·tol ≈ 1e-11` (model units) around one of the few crossings pairs: ≪ 1e-6 per ray
/// for these generic models. One in a thousand is already far beyond chance.
const MAX_EXCUSED_FRACTION: f64 = 1e-3;

#[test]
fn single_hit_agrees_with_intervals_on_random_rays() {
    let mut sources: Vec<(&str, String)> = vec![
        ("sphere-minus-cube", SPHERE_MINUS_CUBE.into()),
        ("lens", LENS.into()),
        ("nested", NESTED.into()),
        ("overlapping", OVERLAPPING.into()),
        ("few-overlapping", FEW_OVERLAPPING.into()),
        ("triple-intersection", TRIPLE.into()),
        ("holes", HOLES.into()),
        ("octahedron-minus-sphere", OCTAHEDRON_MINUS_SPHERE.into()),
    ];
    for m in &MODELS {
        sources.push((m.name, m.source.into()));
    }
    for (k, (name, src)) in sources.iter().enumerate() {
        let tree = lowered(src);
        let tracer = Tracer::new(&tree).unwrap();
        let tally = random_rays(&tree, &tracer, 17 + k as u64, 4000);
        // Enough rays hit (and miss) for the comparison to mean something.
        assert!(
            tally.hits > tally.rays / 10 && tally.hits < tally.rays,
            "{name}: {tally:?}"
        );
        assert!(
            tally.excused as f64 <= MAX_EXCUSED_FRACTION * tally.rays as f64,
            "{name}: {tally:?}"
        );
    }
}

#[test]
fn single_hit_agrees_with_intervals_on_the_benchmark_views() {
    for m in &MODELS {
        let tree = m.lowered().unwrap();
        let tracer = Tracer::new(&tree).unwrap();
        let view = OrthoView::new(&tree.bbox().unwrap(), 96, ViewDirection::Oblique);
        let mut tally = Tally::default();
        for j in 0..view.n {
            for i in 0..view.n {
                compare(
                    &tracer,
                    &view.ray(i, j),
                    0.0,
                    f64::INFINITY,
                    &mut tally,
                    false,
                );
            }
        }
        assert!(tally.hits > 0, "{}", m.name);
        assert!(
            tally.excused as f64 <= MAX_EXCUSED_FRACTION * tally.rays as f64,
            "{}: {tally:?}",
            m.name
        );
    }
}

/// Coincident faces, touching solids and zero-volume results, on axis-aligned rays that
/// meet the ties exactly: the tie rule reproduces the sweep's hit on every ray.
#[test]
fn single_hit_resolves_exact_ties_as_the_sweep() {
    let models = [
        "difference() { cube([2, 2, 2]); cube([1, 2, 2]); }",
        "difference() { cube(2); translate([1, 0, 0]) cube([1, 2, 2]); }",
        "difference() { rotate([10, 20, 30]) cube(2); rotate([10, 20, 30]) cube(2); }",
        "union() { cube(1); translate([1, 0, 0]) cube(1); }",
        "union() { cube(1); translate([1, 0, 0]) cube(1); translate([2, 0, 0]) cube(1); \
         translate([0, 1, 0]) cube(1); }",
        "intersection() { cube(1); translate([1, 0, 0]) cube(1); }",
        "intersection() { cube(1); translate([1, 1, 0]) cube(1); }",
        "difference() { cylinder(r = 1, h = 2); translate([0, 0, -1]) cylinder(r = 1, h = 4); }",
        "difference() { cube(1); cube(1); }",
        "difference() { cube(3); translate([1, 1, -1]) cube([1, 1, 5]); \
         translate([1, -1, 1]) cube([1, 5, 1]); translate([-1, 1, 1]) cube([5, 1, 1]); }",
    ];
    let dirs = [
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(1.0, 0.0, -1.0),
    ];
    for src in models {
        let tree = lowered(src);
        let tracer = Tracer::new(&tree).unwrap();
        // Every model lies in [-1, 3]³ (some are empty, without a box).
        let centre = DVec3::splat(1.5);
        let mut tally = Tally::default();
        for d in dirs {
            // A grid of origins in the plane through the box's centre across `d`, on
            // quarter units (so on faces and edges too), moved back to start outside.
            let u = if d.z == 0.0 { DVec3::Z } else { DVec3::Y };
            let v = d.cross(u).normalize();
            for i in -12..=12 {
                for j in -12..=12 {
                    let p = centre + u * (i as f64 * 0.25) + v * (j as f64 * 0.25);
                    let ray = Ray::new(p - d * 10.0, d);
                    compare(&tracer, &ray, 0.0, f64::INFINITY, &mut tally, true);
                    // From the middle of the model, too.
                    compare(
                        &tracer,
                        &Ray::new(p, d),
                        0.0,
                        f64::INFINITY,
                        &mut tally,
                        true,
                    );
                }
            }
        }
        assert!(tally.rays > 0 && tally.excused == 0, "{src}: {tally:?}");
    }
}
