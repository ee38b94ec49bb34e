//! Mass properties of the exact solid against closed-form volumes.
//!
//! The reference models and their analytic volumes are copied from
//! `shared/reference/models/` into `fixtures/reference-models/` (`volumes.json` there
//! holds `analytic_volume`, and manifold3d's and OpenSCAD's figures for comparison). Each
//! model's volume comes from integrating exact ray intervals (no mesh) until successive
//! grid resolutions agree to the tolerance; the test requires the run to converge and the
//! true error to lie within the reported estimate, and so within the tolerance.

use csgkit::props::{Accuracy, mass_properties};
use csgkit::trace::Tracer;
use std::path::Path;

fn analytic_volume(name: &str) -> f64 {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/reference-models");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("volumes.json")).unwrap()).unwrap();
    json["models"][name]["analytic_volume"].as_f64().unwrap()
}

/// Checks one reference model at relative tolerance `tol`.
fn check(name: &str, tol: f64) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/reference-models");
    let path = dir.join(format!("{name}.scad"));
    let model = csgkit::lang::load_file(&path, &csgkit::lang::LoadOptions::default()).unwrap();
    assert!(!model.failed, "{name} did not evaluate");
    let tree = csgkit::csg::lower(&model.tree).unwrap();
    let tracer = Tracer::new(&tree).unwrap();
    let accuracy = Accuracy {
        tolerance: tol,
        ..Accuracy::default()
    };
    let m = mass_properties(&tracer, &tree.bbox().unwrap(), &accuracy, |_| {});
    let exact = analytic_volume(name);
    let err = (m.volume - exact).abs();
    println!(
        "{name}: {} vs {exact}, error {:.2e} relative, estimate {:.2e}, {} rays",
        m.volume,
        err / exact,
        m.volume_error / exact,
        m.rays
    );
    assert!(m.converged, "{name}: did not converge");
    assert!(
        err <= m.volume_error + 1e-12 * exact,
        "{name}: error {err:e} exceeds the estimate {:e}",
        m.volume_error
    );
    assert!(
        err <= tol * exact + 1e-12 * exact,
        "{name}: relative error {:e}",
        err / exact
    );
}

#[test]
fn unit_cube_is_exact() {
    check("unit_cube", 1e-9);
}

#[test]
fn coincident_faces_difference_is_exact() {
    check("coincident_difference", 1e-9);
}

#[test]
fn thin_wall_is_exact() {
    check("thin_wall", 1e-9);
}

#[test]
fn union_of_boxes_sharing_a_face() {
    check("union_shared_face", 1e-9);
}

#[test]
fn sphere() {
    check("sphere_r1", 1e-5);
}

#[test]
fn ellipsoid_by_non_uniform_scale() {
    check("ellipsoid_123", 1e-5);
}

#[test]
fn cube_intersected_with_a_sphere() {
    check("cube_sphere_intersection", 1e-5);
}

#[test]
fn rotated_box() {
    check("rotated_box", 1e-5);
}

#[test]
fn union_of_two_spheres() {
    check("union_two_spheres", 1e-5);
}

#[test]
fn cylinder() {
    check("cylinder_r1_h2", 1e-5);
}

#[test]
fn cone() {
    check("cone_r1_r0_h1", 1e-4);
}

#[test]
fn hollow_ball() {
    check("hollow_ball", 1e-4);
}

#[test]
fn steinmetz_bicylinder() {
    check("steinmetz2", 1e-4);
}

#[test]
fn torus_by_rotate_extrude() {
    check("torus_R2_r05", 1e-4);
}

#[test]
fn l_shaped_linear_extrude() {
    check("linear_extrude_L", 1e-4);
}
