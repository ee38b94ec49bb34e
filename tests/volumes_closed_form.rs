//! Closed-form mass properties (`csgkit::props::closed_form`) against the formulas and
//! against the quadrature: a layer of 10,000 spheres of different radii (the sum of
//! `4πr³/3`, which the quadrature cannot finish), placed primitives under similarities and
//! affine maps, and the cases that must fall back to quadrature (touching or overlapping
//! parts, an ellipsoid, a boolean other than a union); booleans of axis-aligned boxes by
//! the cells of their coordinates (`box_cells`): the Menger sponge's volume `(20/27)³` and
//! area `2(20/9)³ + 4(8/9)³`, coincident faces and shared faces.

use std::f64::consts::PI;
use std::path::Path;

use csgkit::props::{Accuracy, MassProperties, box_cells, closed_form, mass_properties};
use csgkit::trace::Tracer;
use glam::DVec3;

fn lowered(text: &str) -> csgkit::csg::LoweredTree {
    let model = csgkit::lang::load_source(
        Path::new("t.scad"),
        text.to_string(),
        &csgkit::lang::LoadOptions::default(),
    );
    assert!(!model.failed, "{text}");
    csgkit::csg::lower(&model.tree).unwrap()
}

fn quadrature(tree: &csgkit::csg::LoweredTree, tol: f64) -> MassProperties {
    let tracer = Tracer::new(tree).unwrap();
    let accuracy = Accuracy {
        tolerance: tol,
        ..Accuracy::default()
    };
    let solid = csgkit::props::ExactSolid::new(&tracer);
    mass_properties(&solid, &tree.bbox().unwrap(), &accuracy, |_| {})
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_ten_thousand_sphere_layer_is_the_sum_of_its_balls() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/grid10k.scad");
    let model = csgkit::lang::load_file(&path, &csgkit::lang::LoadOptions::default()).unwrap();
    let tree = csgkit::csg::lower(&model.tree).unwrap();
    let m = closed_form(&tree).expect("10,000 spheres lying apart");
    assert_eq!(m.closed_form_parts, 10_000);
    let radius = |i: f64, j: f64| 0.8 + 0.1 * (37.0 * i + 11.0 * j).to_radians().sin();
    let (mut volume, mut area, mut moment) = (0.0, 0.0, DVec3::ZERO);
    for i in 0..100 {
        for j in 0..100 {
            let r = radius(i as f64, j as f64);
            let v = 4.0 / 3.0 * PI * r.powi(3);
            volume += v;
            area += 4.0 * PI * r * r;
            moment += DVec3::new(2.0 * i as f64, 2.0 * j as f64, 0.0) * v;
        }
    }
    // Sums of 10,000 terms in another order: a few hundred roundings at most.
    assert!(rel(m.volume, volume) < 1e-12, "{} vs {volume}", m.volume);
    assert!(rel(m.area, area) < 1e-12, "{} vs {area}", m.area);
    assert!((m.centroid - moment / volume).length() < 1e-10 * 200.0);
    assert!(
        (m.bbox.max.z - 0.9).abs() < 1e-12,
        "the largest radius is 0.9"
    );
}

#[test]
fn placed_primitives_match_their_formulas_and_the_quadrature() {
    // A rotated, uniformly scaled cone frustum; a box under a shear; a sphere moved and
    // scaled uniformly. Apart from each other.
    let tree = lowered(
        "union() { \
           translate([0, 0, 0]) rotate([30, 40, 50]) scale(1.5) cylinder(h = 2, r1 = 1, r2 = 0.4); \
           translate([10, 0, 0]) multmatrix([[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0.2, 2, 0]]) cube([1, 2, 3], center = true); \
           translate([0, 10, 0]) scale(0.5) sphere(2); }",
    );
    let m = closed_form(&tree).expect("three primitives with closed forms, apart");
    let (h, r1, r2, s) = (2.0, 1.0, 0.4, 1.5_f64);
    let cone_v = PI * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0 * s.powi(3);
    let box_v = 6.0 * 2.0; // det of the shear matrix is 2
    let ball_v = 4.0 / 3.0 * PI;
    assert!(rel(m.volume, cone_v + box_v + ball_v) < 1e-14);
    // The quadrature agrees on every property within its own estimates.
    let q = quadrature(&tree, 1e-5);
    println!("closed {m:?}\nquadrature {q:?}");
    assert!(q.converged);
    assert!((m.volume - q.volume).abs() <= q.volume_error + 1e-12 * m.volume);
    assert!(
        (m.area - q.area).abs() <= q.area_error + 1e-12 * m.area,
        "area {} vs {}",
        m.area,
        q.area
    );
    assert!(
        (m.centroid - q.centroid).length() < 1e-5,
        "{} vs {}",
        m.centroid,
        q.centroid
    );
}

#[test]
fn touching_overlapping_or_curved_under_stretch_fall_back_to_quadrature() {
    let cases = [
        // Boxes sharing a face: one solid, whose area is not the sum of the parts'.
        "union() { cube(1); translate([1, 0, 0]) cube(1); }",
        // Overlapping spheres.
        "union() { sphere(1); translate([1.5, 0, 0]) sphere(1); }",
        // An ellipsoid: no closed form for its area.
        "scale([1, 2, 3]) sphere(1);",
        // A difference.
        "difference() { cube(2, center = true); sphere(1); }",
    ];
    for text in cases {
        assert!(closed_form(&lowered(text)).is_none(), "{text}");
    }
}

fn cells(text: &str) -> Option<MassProperties> {
    let tree = lowered(text);
    let tracer = Tracer::new(&tree).unwrap();
    box_cells(&tree, &|p| tracer.contains(p))
}

#[test]
fn the_menger_sponge_is_exact_by_its_cells() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/reference-models/menger3.scad");
    let model = csgkit::lang::load_file(&path, &csgkit::lang::LoadOptions::default()).unwrap();
    let tree = csgkit::csg::lower(&model.tree).unwrap();
    let tracer = Tracer::new(&tree).unwrap();
    let m = box_cells(&tree, &|p| tracer.contains(p)).expect("all boxes, axis-aligned");
    let volume = (20.0f64 / 27.0).powi(3);
    let area = 2.0 * (20.0f64 / 9.0).powi(3) + 4.0 * (8.0f64 / 9.0).powi(3);
    // 19,683 cells summed: far below 1e-12 of rounding.
    assert!(rel(m.volume, volume) < 1e-12, "{} vs {volume}", m.volume);
    assert!(rel(m.area, area) < 1e-12, "{} vs {area}", m.area);
    assert!((m.centroid - DVec3::splat(0.5)).length() < 1e-12);
    assert!(m.volume_error >= (m.volume - volume).abs());
}

#[test]
fn box_booleans_resolve_coincident_and_shared_faces() {
    // A cube minus a box sharing its top face: volume 8 − 2, the top face opened.
    let m = cells("difference() { cube(2); translate([0.5, 0.5, 1]) cube([1, 1, 1]); }").unwrap();
    assert!(rel(m.volume, 7.0) < 1e-15, "{}", m.volume);
    // 24 − 1 (the hole's mouth) + 4 walls of 1 + the floor 1.
    assert!(rel(m.area, 24.0 - 1.0 + 4.0 + 1.0) < 1e-15, "{}", m.area);
    // Two boxes sharing a face: one solid, no inner wall.
    let m = cells("union() { cube(1); translate([1, 0, 0]) cube(1); }").unwrap();
    assert!(rel(m.volume, 2.0) < 1e-15 && rel(m.area, 10.0) < 1e-15);
    // A box minus itself: empty.
    let m = cells("difference() { cube(1); cube(1); }").unwrap();
    assert_eq!(m.volume, 0.0);
    // An intersection and a scaled, moved box agree with the quadrature.
    let text = "intersection() { translate([0.25, 0, 0]) scale([2, 1, 0.5]) cube(3); \
                rotate([0, 0, 0]) cube([4, 2, 1]); }";
    let (m, q) = (cells(text).unwrap(), quadrature(&lowered(text), 1e-6));
    assert!((m.volume - q.volume).abs() <= q.volume_error + 1e-12 * m.volume);
    // Not for rotated boxes or other primitives.
    assert!(cells("rotate([0, 0, 30]) cube(1);").is_none());
    assert!(cells("union() { cube(1); sphere(0.5); }").is_none());
}
