//! Mesh volumes against analytic volumes, within a bound derived from the tolerance.
//!
//! The bound: vertices lie on the exact surface (QEF of exact crossings, up to the offset
//! of a tangent-plane fit, which is of the same order as the sag below), and a triangle's
//! vertices are in neighbouring cells, so its sides are at most `2√3·h` long; a chord of
//! length L on a surface of smallest curvature radius R sags at most `L²/(8R) = 1.5h²/R`.
//! So the volume between mesh and surface is at most `area · 1.5h²/R`. All-planar models are
//! reproduced exactly (vertices at exact plane intersections): 1e-9 relative.

mod mesh_support;
use mesh_support::*;

use csgkit::mesh::validate::validate;
use std::f64::consts::PI;

/// Meshes, validates, and checks `|V − exact| ≤ area · 1.5 h² / r_min`.
fn check_curved(text: &str, h: f64, exact: f64, area: f64, r_min: f64) {
    let out = mesh(text, h);
    let report = validate(&out.mesh);
    assert!(report.is_printable(), "{text}: {report}");
    let v = out.mesh.signed_volume();
    let bound = area * 1.5 * h * h / r_min;
    assert!(
        (v - exact).abs() <= bound,
        "{text}: volume {v}, exact {exact}, |ΔV| {} > bound {bound}",
        (v - exact).abs()
    );
    let dev = out.deviation.expect("measured").max;
    assert!(
        dev <= 1.5 * h * h / r_min + 1e-12,
        "{text}: deviation {dev}"
    );
}

#[test]
fn sphere_volume_within_the_sag_bound() {
    check_curved("sphere(1);", 0.02, 4.0 / 3.0 * PI, 4.0 * PI, 1.0);
}

#[test]
fn cylinder_volume_within_the_sag_bound() {
    check_curved("cylinder(r=1, h=2);", 0.02, 2.0 * PI, 6.0 * PI, 1.0);
}

#[test]
fn torus_volume_within_the_sag_bound() {
    // R = 2, r = 0.5: V = 2π²Rr², A = 4π²Rr, smallest curvature radius r.
    check_curved(
        "rotate_extrude() translate([2, 0]) circle(r = 0.5);",
        0.025,
        2.0 * PI * PI * 2.0 * 0.25,
        4.0 * PI * PI * 2.0 * 0.5,
        0.5,
    );
}

#[test]
fn dice_volume_within_the_sag_bound_of_the_exact_volume() {
    let tree = lowered_file("models/csg-dice.scad");
    let tracer = csgkit::trace::Tracer::new(&tree).unwrap();
    let bbox = tree.bbox().unwrap();
    let accuracy = csgkit::props::Accuracy {
        tolerance: 1e-5,
        ..Default::default()
    };
    let props = csgkit::props::mass_properties(
        &csgkit::props::ExactSolid::new(&tracer),
        &bbox,
        &accuracy,
        |_| {},
    );
    let out = csgkit::mesh::mesh_solid(
        &tree,
        &csgkit::mesh::MeshOptions {
            tolerance: Some(0.02),
            ..Default::default()
        },
    )
    .unwrap();
    let report = validate(&out.mesh);
    assert!(report.is_printable(), "{report}");
    assert_eq!(report.shells, 1);
    let h: f64 = 0.02;
    let bound = props.area * 1.5 * h * h / 0.7 + props.volume_error;
    let dv = (out.mesh.signed_volume() - props.volume).abs();
    assert!(dv <= bound, "|ΔV| {dv} > {bound}");
}

#[test]
fn cube_corners_are_reproduced_exactly() {
    let out = mesh("cube(1);", 0.02);
    let report = validate(&out.mesh);
    assert!(report.is_printable(), "{report}");
    assert!((out.mesh.signed_volume() - 1.0).abs() <= 1e-9);
    for corner in 0..8 {
        let c = [corner & 1, corner >> 1 & 1, corner >> 2 & 1].map(|b| b as f64);
        let nearest = out
            .mesh
            .positions
            .iter()
            .map(|p| (0..3).map(|a| (p[a] - c[a]).abs()).fold(0.0, f64::max))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest <= 1e-12, "corner {c:?}: nearest vertex {nearest}");
    }
    assert!(out.deviation.unwrap().max <= 1e-9);
}

fn menger(level: u32) -> String {
    format!(
        "module bars(k) {{ n = pow(3, k-1); s = 1/pow(3, k); for (i=[0:n-1], j=[0:n-1]) {{ \
         translate([-0.5, 3*s*i + s, 3*s*j + s]) cube([2, s, s]); \
         translate([3*s*i + s, -0.5, 3*s*j + s]) cube([s, 2, s]); \
         translate([3*s*i + s, 3*s*j + s, -0.5]) cube([s, s, 2]); }} }} \
         module menger(level) {{ if (level == 0) cube(1); else difference() {{ menger(level - 1); bars(level); }} }} \
         menger({level});"
    )
}

#[test]
fn menger_sponges_are_exact_but_for_the_rounding_to_f32() {
    // Level 1 genus 5, level 2 genus 81 (a closed, connected surface).
    for (level, tol, genus) in [(1u32, 0.02, 5i64), (2, 0.01, 81)] {
        let out = mesh(&menger(level), tol);
        let report = validate(&out.mesh);
        assert!(report.is_printable(), "level {level}: {report}");
        assert_eq!(report.shells, 1);
        assert_eq!(report.genus, Some(genus), "level {level}");
        let exact = (20.0f64 / 27.0).powi(level as i32);
        // Exact but for the vertices' rounding to f32 (what STL stores).
        let positions: Vec<glam::DVec3> = out.mesh.positions.iter().map(|&p| p.into()).collect();
        let moved = csgkit::mesh::storable_error(csgkit::mesh::magnitude(&positions));
        let v = out.mesh.signed_volume();
        assert!(
            (v - exact).abs() <= report.area * moved,
            "level {level}: {v} vs {exact}"
        );
        // The measure finds the surface along the field's gradient, which near a crease or
        // corner of the boxes points along a diagonal: at most √3 times the true distance.
        let dev = out.deviation.unwrap().max;
        assert!(dev <= 3f64.sqrt() * moved + 1e-9, "level {level}: {dev}");
    }
}

#[test]
fn smooth_vertices_straddle_a_sphere_so_its_volume_error_cancels_to_first_order() {
    // On a sphere of radius R the QEF point of tangent planes at crossings about h/√2 away
    // lies outside by about h²/(4R), and a flat triangle with corners on the surface lies
    // inside by h²/(8R) on average; halfway between (refine::straddle) the two cancel. The
    // first-order term itself, area·h²/(8R), is the scale: the error must be well under it
    // (a quarter; measured 0.18 of it, and +0.60 of it with the QEF point alone). The
    // deviation: vertices at most h²/(8R) outside, chords of up to √2·h at most h²/(4R)
    // inside (measured 4.1e-4 against 6.25e-4; 8.3e-4 with the QEF point alone).
    let (h, r) = (0.05, 1.0);
    let tree = lowered("sphere(1);");
    let out = csgkit::mesh::mesh_solid(
        &tree,
        &csgkit::mesh::MeshOptions {
            tolerance: Some(h),
            simplify: false,
            ..Default::default()
        },
    )
    .expect("meshes");
    assert!(validate(&out.mesh).is_printable());
    let exact = 4.0 / 3.0 * PI * r * r * r;
    let first_order = 4.0 * PI * r * r * h * h / (8.0 * r);
    let dv = out.mesh.signed_volume() - exact;
    assert!(
        dv.abs() <= 0.25 * first_order,
        "ΔV {dv}, first order {first_order}"
    );
    let dev = out.deviation.expect("measured").max;
    assert!(dev <= h * h / (4.0 * r), "deviation {dev}");
}
