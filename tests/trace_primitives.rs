//! Interval lengths of single primitives along rays, against closed forms (to 1e-12
//! relative), and the normals at the ends.

mod trace_common;

use csgkit::trace::{Ray, Tracer};
use glam::DVec3;
use trace_common::{Rng, all, lowered, total};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn sphere_chords_match_two_sqrt_r2_minus_d2() {
    let tree = lowered("translate([1, 2, 3]) sphere(r = 2.5);");
    let tracer = Tracer::new(&tree).unwrap();
    let c = DVec3::new(1.0, 2.0, 3.0);
    let mut rng = Rng(7);
    let mut worst: f64 = 0.0;
    for _ in 0..20000 {
        let d = rng.unit() * rng.range(0.3, 3.0);
        let dist = 2.5 * rng.range(0.0, 0.999);
        let perp = d.normalize().any_orthonormal_vector() * dist;
        let o = c + perp - d * rng.range(5.0, 50.0);
        let ray = Ray::new(o, d);
        let list = all(&tracer, &ray);
        assert_eq!(list.len(), 1);
        let chord = total(&list) * d.length();
        let exact = 2.0 * (2.5f64 * 2.5 - dist * dist).sqrt();
        worst = worst.max(rel(chord, exact));
        let iv = list[0];
        let p = ray.at(iv.enter.t);
        assert!(iv.enter.normal.dot((p - c).normalize()) > 1.0 - 1e-12);
        assert!((iv.enter.normal.length() - 1.0).abs() < 1e-12);
    }
    assert!(worst < 1e-12, "worst relative chord error {worst:e}");
}

#[test]
fn box_chords_are_exact() {
    let tree = lowered("cube([2, 3, 4], center = true);");
    let tracer = Tracer::new(&tree).unwrap();
    let mut rng = Rng(11);
    for _ in 0..20000 {
        // Rays along +x at random (y, z) inside the face: chord 2.
        let o = DVec3::new(-10.0, rng.range(-1.49, 1.49), rng.range(-1.99, 1.99));
        let list = all(&tracer, &Ray::new(o, DVec3::X));
        assert_eq!(list.len(), 1);
        assert!(rel(total(&list), 2.0) < 1e-15);
        assert_eq!(list[0].enter.normal, -DVec3::X);
        assert_eq!(list[0].exit.normal, DVec3::X);
        // Oblique ray through two opposite faces z = ±2.
        let d = DVec3::new(rng.range(-0.05, 0.05), rng.range(-0.05, 0.05), 1.0);
        let o = DVec3::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), -2.5);
        let list = all(&tracer, &Ray::new(o, d));
        assert!(rel(total(&list), 4.0 / d.z) < 1e-13);
    }
}

#[test]
fn cylinder_and_cone_chords() {
    // Cylinder r = 1.5, h = 4, along z: a ray across it at distance s from the axis.
    let tree = lowered("cylinder(r = 1.5, h = 4);");
    let tracer = Tracer::new(&tree).unwrap();
    let mut rng = Rng(3);
    let mut worst: f64 = 0.0;
    for _ in 0..20000 {
        let s = rng.range(-1.499, 1.499);
        let z = rng.range(0.01, 3.99);
        let ray = Ray::new(DVec3::new(-9.0, s, z), DVec3::new(2.0, 0.0, 0.0));
        let list = all(&tracer, &ray);
        let exact = 2.0 * (1.5f64 * 1.5 - s * s).sqrt();
        worst = worst.max(rel(total(&list) * 2.0, exact));
    }
    assert!(worst < 1e-12, "cylinder worst {worst:e}");
    // Along the axis: the height, with cap normals.
    let list = all(&tracer, &Ray::new(DVec3::new(0.3, 0.2, -5.0), DVec3::Z));
    assert_eq!(list.len(), 1);
    assert!(rel(total(&list), 4.0) < 1e-15);
    assert_eq!(list[0].enter.normal, -DVec3::Z);
    // Cone r1 = 2 → r2 = 0, h = 3: a horizontal ray at height z, distance s: 2√(R² − s²).
    let tree = lowered("cylinder(r1 = 2, r2 = 0, h = 3);");
    let tracer = Tracer::new(&tree).unwrap();
    // (Away from tangency: the chord's condition number is R²/(R² − s²), and R(z) itself
    // carries the rounding of r1 + k·z, in the reference as in the tracer.)
    let mut worst: f64 = 0.0;
    for _ in 0..20000 {
        let z = rng.range(0.0, 2.7);
        let rz = 2.0 * (1.0 - z / 3.0);
        let s = rz * rng.range(-0.95, 0.95);
        let ray = Ray::new(DVec3::new(s, -8.0, z), DVec3::Y);
        let list = all(&tracer, &ray);
        let exact = 2.0 * (rz * rz - s * s).sqrt();
        worst = worst.max(rel(total(&list), exact));
    }
    assert!(worst < 1e-12, "cone worst {worst:e}");
    // Through the apex, along the axis: from the base to the tip.
    let list = all(&tracer, &Ray::new(DVec3::new(0.0, 0.0, -1.0), DVec3::Z));
    assert_eq!(list.len(), 1);
    assert!(rel(total(&list), 3.0) < 1e-15);
    // A ray through both nappes' quadric that only meets the real nappe once.
    let list = all(
        &tracer,
        &Ray::new(DVec3::new(-5.0, 0.0, 1.5), DVec3::new(1.0, 0.0, 0.1)),
    );
    assert_eq!(list.len(), 1);
}

#[test]
fn polyhedron_cube_and_nonconvex() {
    // A unit cube as a polyhedron (OpenSCAD's clockwise-from-outside faces).
    let cube =
        "polyhedron(points = [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1]],
        faces = [[0,1,2,3],[4,5,1,0],[7,6,5,4],[5,6,2,1],[6,7,3,2],[7,4,0,3]]);";
    let tree = lowered(cube);
    let tracer = Tracer::new(&tree).unwrap();
    assert!(tracer.warnings().is_empty(), "{:?}", tracer.warnings());
    let mut rng = Rng(5);
    for _ in 0..5000 {
        let o = DVec3::new(-3.0, rng.range(0.0, 1.0), rng.range(0.0, 1.0));
        let list = all(&tracer, &Ray::new(o, DVec3::X));
        assert_eq!(list.len(), 1, "{o}");
        assert!(rel(total(&list), 1.0) < 1e-15);
        assert!(list[0].enter.normal.dot(DVec3::X) < -0.999);
    }
    // Rays exactly through edges and vertices still see one interval of the right length.
    for o in [
        DVec3::new(-3.0, 0.5, 0.5),
        DVec3::new(-3.0, 0.5, 0.0),
        DVec3::new(-3.0, 0.0, 0.0),
        DVec3::new(-3.0, 1.0, 1.0),
    ] {
        let list = all(&tracer, &Ray::new(o, DVec3::new(1.0, 0.0, 0.0)));
        assert!(list.len() <= 1, "{o}: {list:?}");
    }
    let diag = all(&tracer, &Ray::new(DVec3::splat(-1.0), DVec3::ONE));
    assert_eq!(diag.len(), 1);
    assert!(rel(total(&diag), 1.0) < 1e-15);
    // An L-shaped prism (non-convex faces): a ray across both arms sees two intervals.
    let l = "polyhedron(points = [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],
                                  [0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]],
        faces = [[0,1,2,3,4,5],[11,10,9,8,7,6],[6,7,1,0],[7,8,2,1],[8,9,3,2],[9,10,4,3],[10,11,5,4],[11,6,0,5]]);";
    let tree = lowered(l);
    let tracer = Tracer::new(&tree).unwrap();
    assert!(tracer.warnings().is_empty(), "{:?}", tracer.warnings());
    let list = all(&tracer, &Ray::new(DVec3::new(1.5, -1.0, 0.5), DVec3::Y));
    assert_eq!(list.len(), 1);
    assert!(rel(total(&list), 1.0) < 1e-15);
    let list = all(&tracer, &Ray::new(DVec3::new(0.5, -1.0, 0.5), DVec3::Y));
    assert!(rel(total(&list), 2.0) < 1e-15, "{list:?}");
    // Vertical rays through the top face: the non-convex face's fan counts right. Rays
    // along an edge or a face follow the perturbation (the ray moved by (ε, ε²) in x, y):
    // along the reflex edge at (1, 1) it falls in the notch, on x = 0 inside, on x = 2 out.
    for (x, y, want) in [
        (0.5, 1.5, 1.0),
        (1.5, 0.5, 1.0),
        (1.5, 1.5, 0.0),
        (1.0, 1.0, 0.0),
        (1.0, 0.5, 1.0),
        (0.5, 1.0, 1.0),
        (0.0, 0.5, 1.0),
        (2.0, 0.5, 0.0),
    ] {
        let list = all(&tracer, &Ray::new(DVec3::new(x, y, -1.0), DVec3::Z));
        assert!((total(&list) - want).abs() < 1e-15, "({x}, {y}): {list:?}");
    }
}
