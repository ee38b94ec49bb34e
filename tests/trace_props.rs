//! Properties of the booleans over random trees (proptest): A ∪ A = A, A − A = ∅, the order
//! of children never changes any interval, the BVH gives what a brute-force scan gives, and
//! V(A∪B) + V(A∩B) = V(A) + V(B), V(A−B) = V(A) − V(A∩B) on a common set of rays.
//!
//! Trees are OpenSCAD source: spheres, boxes and cone frustums on a coarse grid of
//! positions, sizes and right-angle-ish rotations, so that coincident faces, shared edges
//! and tangencies are common.

mod trace_common;

use csgkit::trace::tree::TraceOptions;
use csgkit::trace::{Intervals, Ray, Tracer};
use proptest::prelude::*;
use trace_common::{Rng, all, lowered, random_ray};

#[derive(Debug, Clone)]
enum T {
    Leaf(String),
    Op(&'static str, Vec<T>),
}

impl T {
    /// OpenSCAD source; `reversed` writes every node's children in reverse order.
    fn src(&self, reversed: bool) -> String {
        match self {
            T::Leaf(s) => s.clone(),
            T::Op(op, kids) => {
                let mut parts: Vec<String> = kids.iter().map(|k| k.src(reversed)).collect();
                if reversed && *op != "difference" {
                    parts.reverse();
                } else if reversed && parts.len() > 2 {
                    parts[1..].reverse();
                }
                format!("{op}() {{ {} }}", parts.join(" "))
            }
        }
    }
}

fn num(choices: &'static [f64]) -> impl Strategy<Value = f64> {
    prop::sample::select(choices)
}

fn leaf() -> impl Strategy<Value = String> {
    const POS: &[f64] = &[-1.0, -0.5, 0.0, 0.5, 1.0];
    const SIZE: &[f64] = &[0.5, 1.0, 1.5, 2.0];
    const ANGLE: &[f64] = &[0.0, 0.0, 90.0, 30.0, 45.0];
    let prim = prop_oneof![
        num(SIZE).prop_map(|r| format!("sphere({r});")),
        (num(SIZE), num(SIZE), num(SIZE), any::<bool>())
            .prop_map(|(x, y, z, c)| format!("cube([{x}, {y}, {z}], center = {c});")),
        (num(SIZE), num(&[0.0, 0.5, 1.0]), num(SIZE), any::<bool>()).prop_map(
            |(r1, r2, h, c)| format!("cylinder(r1 = {r1}, r2 = {r2}, h = {h}, center = {c});")
        ),
    ];
    (num(POS), num(POS), num(POS), num(ANGLE), num(ANGLE), prim).prop_map(|(x, y, z, a, b, p)| {
        format!("translate([{x}, {y}, {z}]) rotate([{a}, {b}, 0]) {p}")
    })
}

fn op() -> impl Strategy<Value = &'static str> {
    prop::sample::select(&["union", "intersection", "difference"][..])
}

/// A boolean at the root, over subtrees up to three levels deep.
fn tree() -> impl Strategy<Value = T> {
    let sub = leaf().prop_map(T::Leaf).prop_recursive(2, 12, 4, |inner| {
        (op(), prop::collection::vec(inner, 2..4)).prop_map(|(op, kids)| T::Op(op, kids))
    });
    (op(), prop::collection::vec(sub, 2..5)).prop_map(|(op, kids)| T::Op(op, kids))
}

fn ts(list: &Intervals) -> Vec<(f64, f64)> {
    list.iter().map(|i| (i.enter.t, i.exit.t)).collect()
}

/// Rays through the model's box (none when the model is empty): half from outside, half
/// starting at a random point of the box (often inside the solid).
fn rays(tracer: &Tracer, seed: u64, n: usize) -> Vec<Ray> {
    let mut rng = Rng(seed);
    let Some(b) = tracer.tree().bbox() else {
        return Vec::new();
    };
    (0..n)
        .map(|k| {
            let ray = random_ray(&mut rng, tracer);
            if k % 2 == 0 {
                ray
            } else {
                Ray::new(rng.in_box(b.min, b.max), ray.dir)
            }
        })
        .collect()
}

/// Normals of the same crossing from two trees: equal up to rounding, or, at an exact
/// tie of two surfaces, possibly another leaf's (then only the side is checked).
fn same_normals(a: &Intervals, b: &Intervals, ray: &Ray) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        [(x.enter, y.enter), (x.exit, y.exit)].iter().all(|(p, q)| {
            p.normal.dot(q.normal) > 1.0 - 1e-9
                || (p.normal.dot(ray.dir) < 0.0) == (q.normal.dot(ray.dir) < 0.0)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn union_with_itself_is_itself(t in tree(), seed in any::<u64>()) {
        let a = t.src(false);
        let tree_a = lowered(&a);
        let tree_aa = lowered(&format!("union() {{ {a} {a} }}"));
        let (ta, taa) = (Tracer::new(&tree_a).unwrap(), Tracer::new(&tree_aa).unwrap());
        for ray in rays(&ta, seed, 200) {
            let (x, y) = (all(&ta, &ray), all(&taa, &ray));
            prop_assert_eq!(ts(&x), ts(&y), "{}", a);
            prop_assert!(same_normals(&x, &y, &ray));
        }
    }

    #[test]
    fn difference_with_itself_is_empty(t in tree(), seed in any::<u64>()) {
        let a = t.src(false);
        let tree_a = lowered(&a);
        let tree_d = lowered(&format!("difference() {{ {a} {a} }}"));
        let (ta, td) = (Tracer::new(&tree_a).unwrap(), Tracer::new(&tree_d).unwrap());
        for ray in rays(&ta, seed, 200) {
            let d = all(&td, &ray);
            prop_assert!(d.is_empty(), "{}: {:?} {:?}", a, ray, ts(&d));
            prop_assert!(td.closest_hit(&ray, f64::NEG_INFINITY, f64::INFINITY).is_none());
            prop_assert!(!td.occluded(&ray, f64::NEG_INFINITY, f64::INFINITY));
        }
    }

    #[test]
    fn order_of_children_changes_nothing(t in tree(), seed in any::<u64>()) {
        let (a, b) = (t.src(false), t.src(true));
        let (tree_a, tree_b) = (lowered(&a), lowered(&b));
        let (ta, tb) = (Tracer::new(&tree_a).unwrap(), Tracer::new(&tree_b).unwrap());
        for ray in rays(&ta, seed, 200) {
            let (x, y) = (all(&ta, &ray), all(&tb, &ray));
            prop_assert_eq!(ts(&x), ts(&y), "{}\n{}", a, b);
            prop_assert!(same_normals(&x, &y, &ray));
            let (hx, hy) = (ta.closest_hit(&ray, 0.0, f64::INFINITY), tb.closest_hit(&ray, 0.0, f64::INFINITY));
            prop_assert_eq!(hx.map(|h| h.t), hy.map(|h| h.t));
        }
    }

    #[test]
    fn bvh_equals_brute_force(kids in prop::collection::vec(tree(), 8..14), cut in tree(), seed in any::<u64>()) {
        // A large union (BVH over its children), and a difference with many subtracted.
        let union: Vec<String> = kids.iter().map(|k| k.src(false)).collect();
        for src in [
            format!("union() {{ {} }}", union.join(" ")),
            format!("difference() {{ cube(4, center = true); {} }}", union.join(" ")),
            format!("intersection() {{ {} union() {{ {} }} }}", cut.src(false), union.join(" ")),
        ] {
            let tree = lowered(&src);
            let fast = Tracer::new(&tree).unwrap();
            let brute = Tracer::with_options(&tree, TraceOptions { bvh_min_children: usize::MAX }).unwrap();
            for ray in rays(&fast, seed, 100) {
                prop_assert_eq!(all(&fast, &ray), all(&brute, &ray), "{}", src);
                prop_assert_eq!(fast.closest_hit(&ray, 0.0, f64::INFINITY), brute.closest_hit(&ray, 0.0, f64::INFINITY));
                prop_assert_eq!(fast.occluded(&ray, 0.0, f64::INFINITY), brute.occluded(&ray, 0.0, f64::INFINITY));
                let p = ray.at(1.0);
                prop_assert_eq!(fast.contains(p), brute.contains(p));
            }
        }
    }

    #[test]
    fn volumes_add_up(a in tree(), b in tree()) {
        // On one common set of rays (a fixed grid over the union's box, no refinement) the
        // chord lengths obey L(A∪B) + L(A∩B) = L(A) + L(B) and L(A−B) = L(A) − L(A∩B) ray
        // by ray, so the volumes do to rounding.
        let (a, b) = (a.src(false), b.src(false));
        let srcs = [
            a.clone(),
            b.clone(),
            format!("union() {{ {a} {b} }}"),
            format!("intersection() {{ {a} {b} }}"),
            format!("difference() {{ {a} {b} }}"),
        ];
        let trees: Vec<_> = srcs.iter().map(|s| lowered(s)).collect();
        let Some(bbox) = trees[2].bbox().filter(|b| !b.is_empty()) else {
            return Ok(());
        };
        let v: Vec<f64> = trees
            .iter()
            .map(|t| {
                let tracer = Tracer::new(t).unwrap();
                csgkit::props::mass_properties_at(&tracer, &bbox, 24, 0).0
            })
            .collect();
        let scale = bbox.size().x * bbox.size().y * bbox.size().z;
        prop_assert!((v[2] + v[3] - v[0] - v[1]).abs() <= 1e-12 * scale, "{:?}", v);
        prop_assert!((v[4] - (v[0] - v[3])).abs() <= 1e-12 * scale, "{:?}", v);
    }

    #[test]
    fn closest_hit_is_the_first_crossing(t in tree(), seed in any::<u64>()) {
        let a = t.src(false);
        let tree = lowered(&a);
        let tracer = Tracer::new(&tree).unwrap();
        let mut rng = Rng(seed ^ 0x5555);
        for ray in rays(&tracer, seed, 200) {
            let list = all(&tracer, &ray);
            for t_min in [0.0, rng.range(-1.0, 3.0)] {
                let first = list.iter().find_map(|iv| {
                    if iv.enter.t > t_min {
                        Some((iv.enter.t, true))
                    } else if iv.exit.t > t_min {
                        Some((iv.exit.t, false))
                    } else {
                        None
                    }
                });
                let hit = tracer.closest_hit(&ray, t_min, f64::INFINITY).map(|h| (h.t, h.entering));
                prop_assert_eq!(first, hit, "{} {:?} t_min {}", a, ray, t_min);
                let t_max = t_min + rng.range(0.0, 2.0);
                let occluded = list.iter().any(|iv| iv.exit.t > t_min && iv.enter.t < t_max);
                prop_assert_eq!(tracer.occluded(&ray, t_min, t_max), occluded, "{} {:?}", a, ray);
            }
        }
    }
}
