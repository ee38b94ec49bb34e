//! pbrt's re-intersection test (`TestReintersectConvex` in pbrt-v4's `shapes_test.cpp`),
//! for the tree: from 10,000 random surface points per model, rays leaving into the outside
//! hemisphere must never find the surface they left. For convex solids they find nothing at
//! all; rays leaving into the inside hemisphere find exactly the far side.

mod trace_common;

use csgkit::trace::{Hit, Ray, Tracer};
use glam::DVec3;
use trace_common::{Rng, all, lowered, random_ray};

/// Random surface points: the ends of the intervals of random rays.
fn surface_hits(tracer: &Tracer, rng: &mut Rng, n: usize) -> Vec<Hit> {
    let mut hits = Vec::with_capacity(n);
    while hits.len() < n {
        let ray = random_ray(rng, tracer);
        for iv in all(tracer, &ray) {
            for (c, entering) in [(iv.enter, true), (iv.exit, false)] {
                if !c.is_clipped() && hits.len() < n {
                    hits.push(Hit {
                        t: c.t,
                        point: ray.at(c.t),
                        normal: c.normal,
                        leaf: c.leaf,
                        entering,
                    });
                }
            }
        }
    }
    hits
}

/// A random direction in the hemisphere around `n` (uniform; occasionally very grazing).
fn hemisphere(rng: &mut Rng, n: DVec3, outside: bool) -> DVec3 {
    let mut w = rng.unit();
    if (w.dot(n) > 0.0) != outside {
        w = -w;
    }
    w * rng.range(0.01, 100.0)
}

fn check(src: &str, convex: bool) {
    let tree = lowered(src);
    let tracer = Tracer::new(&tree).unwrap();
    let mut rng = Rng(0xC0FFEE);
    let hits = surface_hits(&tracer, &mut rng, 10_000);
    let scale = tracer.scale();
    let mut inside_checked = 0;
    for hit in &hits {
        let n = hit.normal;
        for _ in 0..4 {
            let w = hemisphere(&mut rng, n, true);
            if w.dot(n).abs() < 1e-12 * w.length() {
                continue;
            }
            let leaving = tracer.leaving(hit, w);
            match tracer.closest_hit_leaving(&leaving, f64::INFINITY) {
                None => {}
                Some(h) => {
                    assert!(!convex, "{src}: re-hit {h:?} leaving {hit:?} along {w}");
                    // A non-convex solid may be met again, but never at the point left.
                    assert!(
                        h.t * w.length() > 1e-6 * scale,
                        "{src}: re-hit {h:?} leaving {hit:?} along {w}"
                    );
                }
            }
            if convex {
                assert!(
                    !tracer.occluded_leaving(&leaving, f64::INFINITY),
                    "{src}: occluded leaving {hit:?}"
                );
            }
        }
        if convex {
            // Into the solid: the next surface is the far side, left (not entered), away.
            let w = hemisphere(&mut rng, n, false);
            if w.dot(n).abs() < 1e-3 * w.length() {
                continue;
            }
            let leaving = tracer.leaving(hit, w);
            let h = tracer.closest_hit_leaving(&leaving, f64::INFINITY);
            let h = h.unwrap_or_else(|| panic!("{src}: no far side leaving {hit:?} along {w}"));
            assert!(!h.entering, "{src}: {h:?}");
            assert!(
                h.t * w.length() > 1e-9 * scale,
                "{src}: far side at the start {h:?}"
            );
            inside_checked += 1;
        }
    }
    assert!(!convex || inside_checked > 9000);
}

#[test]
fn sphere_and_ellipsoid() {
    check("sphere(1);", true);
    check("rotate([10, 20, 30]) scale([1, 2, 3]) sphere(1);", true);
    check("translate([1e3, -2e3, 5e2]) sphere(0.01);", true);
}

#[test]
fn boxes() {
    check("cube(1);", true);
    check(
        "rotate([33, 12, 71]) cube([1, 2, 0.3], center = true);",
        true,
    );
}

#[test]
fn cylinders_and_cones() {
    check("cylinder(r = 1, h = 2);", true);
    check("rotate([40, 10, 0]) cylinder(r1 = 1, r2 = 0, h = 2);", true);
    check("cylinder(r1 = 0.2, r2 = 1.5, h = 0.5);", true);
}

#[test]
fn convex_polyhedra() {
    check(
        "polyhedron(points = [[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]],
                    faces = [[0,2,4],[2,1,4],[1,3,4],[3,0,4],[2,0,5],[1,2,5],[3,1,5],[0,3,5]]);",
        true,
    );
}

#[test]
fn convex_booleans() {
    check(
        "intersection() { cube(2, center = true); sphere(1.3); }",
        true,
    );
    check(
        "intersection() { rotate([90, 0, 0]) cylinder(r = 1, h = 4, center = true);
                          rotate([0, 90, 0]) cylinder(r = 1, h = 4, center = true);
                          cylinder(r = 1, h = 4, center = true); }",
        true,
    );
    // Coincident copies: the surface left belongs to two leaves at once.
    check("union() { cube(1); cube(1); }", true);
}

#[test]
fn non_convex_models() {
    check(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/csg-dice.scad"))
            .unwrap(),
        false,
    );
    check(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/reference-models/menger3.scad"
        ))
        .unwrap(),
        false,
    );
    check("difference() { sphere(2); sphere(1); }", false);
}

#[test]
fn primary_hits_then_leave() {
    // The usual renderer's path: closest hit from outside, then a reflected ray.
    let tree = lowered("intersection() { cube(2, center = true); sphere(1.35); }");
    let tracer = Tracer::new(&tree).unwrap();
    let mut rng = Rng(42);
    let mut n = 0;
    while n < 10_000 {
        let ray = random_ray(&mut rng, &tracer);
        let Some(hit) = tracer.closest_hit(&ray, 0.0, f64::INFINITY) else {
            continue;
        };
        n += 1;
        let d = ray.dir - 2.0 * ray.dir.dot(hit.normal) * hit.normal;
        let leaving = tracer.leaving(&hit, d);
        assert!(
            tracer
                .closest_hit_leaving(&leaving, f64::INFINITY)
                .is_none(),
            "{ray:?} {hit:?}"
        );
        let back = tracer.leaving(&hit, ray.dir);
        let exit = tracer.closest_hit_leaving(&back, f64::INFINITY).unwrap();
        assert!(!exit.entering);
        let _ = Ray::new(hit.point, d);
    }
}
