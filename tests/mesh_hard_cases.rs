//! The kernel's hard cases, meshed: each must give a printable mesh with the right shells.

mod mesh_support;
use mesh_support::*;

use csgkit::mesh::validate::validate;
use csgkit::mesh::{MeshError, MeshOptions, mesh_solid};
use glam::DVec3;

fn printable(text: &str, h: f64) -> (csgkit::mesh::MeshOutput, csgkit::mesh::validate::MeshReport) {
    let out = mesh(text, h);
    let report = validate(&out.mesh);
    assert!(report.is_printable(), "{text}: {report}");
    assert_eq!(edge_problems(&out.mesh), (0, 0, 0), "{text}");
    (out, report)
}

#[test]
fn coincident_difference_leaves_one_clean_box() {
    let (out, report) = printable("difference() { cube([2,2,2]); cube([1,2,2]); }", 0.02);
    assert_eq!(report.shells, 1);
    assert!((out.mesh.signed_volume() - 4.0).abs() <= 1e-9);
    assert!(out.deviation.unwrap().max <= 1e-9);
}

#[test]
fn boxes_sharing_a_face_are_one_shell() {
    let (out, report) = printable("union() { cube(1); translate([1,0,0]) cube(1); }", 0.02);
    assert_eq!(report.shells, 1);
    assert_eq!(report.genus, Some(0));
    assert!((out.mesh.signed_volume() - 2.0).abs() <= 1e-9);
}

#[test]
fn boxes_touching_along_an_edge_are_two_shells_sharing_no_vertex() {
    // The validator welds vertices by exact position, so "printable with two shells" means
    // no shared vertex position and no touching triangles.
    let (out, report) = printable("union() { cube(1); translate([1,1,0]) cube(1); }", 0.02);
    assert_eq!(report.shells, 2);
    assert_eq!(shells(&out.mesh), 2);
    // The vertices moved apart by 1e-5·h, or a few f32 units in the last place where that
    // is more (see refine::separate_sheets), cost at most that much volume along the
    // touching edge, and that much deviation plus their rounding to f32.
    let step = (1e-5 * 0.02f64).max(csgkit::mesh::storable_step(DVec3::splat(2.0)));
    assert!((out.mesh.signed_volume() - 2.0).abs() <= step * 0.02 * 4.0 + 1e-9);
    assert!(out.deviation.unwrap().max <= 2.0 * step);
}

#[test]
fn tangent_spheres_are_two_shells() {
    let (out, report) = printable("union() { sphere(1); translate([2,0,0]) sphere(1); }", 0.02);
    assert_eq!(report.shells, 2);
    // The gap at the tangent point was found and the sample nearest it flipped.
    assert!(out.thin_features.count > 0);
    let exact = 8.0 / 3.0 * std::f64::consts::PI;
    // Sag bound (see mesh_volumes.rs) plus the flipped samples: each moves the surface by
    // at most h over a cell's face.
    let h: f64 = 0.02;
    let bound =
        8.0 * std::f64::consts::PI * 1.5 * h * h + out.thin_features.count as f64 * h.powi(3);
    assert!((out.mesh.signed_volume() - exact).abs() <= bound);
}

#[test]
fn thin_wall_survives_at_a_tolerance_finer_than_its_thickness() {
    let (out, report) = printable("cube([1, 1, 0.01]);", 0.008);
    assert_eq!(report.shells, 1);
    assert!((out.mesh.signed_volume() - 0.01).abs() <= 1e-9);
}

#[test]
fn thin_wall_coarser_than_the_grid_is_reported_with_its_location() {
    let tree = lowered("cube([1, 1, 0.01]);");
    let options = MeshOptions {
        tolerance: Some(0.05),
        ..Default::default()
    };
    match mesh_solid(&tree, &options) {
        Err(MeshError::OnlyThinFeatures {
            count, at, width, ..
        }) => {
            assert!(count > 0);
            assert!((0.0..=0.01).contains(&at[2]), "{at:?}");
            assert!((width - 0.01).abs() <= 1e-9, "{width}");
        }
        other => panic!("expected thin features, got {other:?}"),
    }
}

#[test]
fn an_empty_result_is_reported_as_empty() {
    let tree = lowered("difference() { cube(1); cube(1); }");
    let r = mesh_solid(&tree, &MeshOptions::default());
    assert!(matches!(r, Err(MeshError::Empty)), "{r:?}");
    assert_eq!(MeshError::Empty.to_string(), "the model is empty");
}

#[test]
fn extreme_scales_behave_the_same() {
    let model = |s: &str| {
        format!("scale({s}) difference() {{ cube(1); translate([0.5,0.5,0.5]) sphere(0.4); }}")
    };
    // The grid mesh is the same at every scale, bit for bit in its counts. Simplification
    // (on by default) decides with scale-free thresholds, but greedy edge collapse follows
    // near-ties of its costs, and scaling by a number that is not a power of two rounds
    // them differently: at 1e-4 the counts differ by 34 of 2,932, at 1e5 by 7 % (3,136).
    // At powers of two every rounding scales exactly and so does the mesh
    // (`simplification_is_exact_under_power_of_two_scales`). Here: counts within 10 %, and
    // volume and deviation within what both meshes' budgets allow.
    let grid = |text: &str, h: f64| {
        mesh_solid(
            &lowered(text),
            &MeshOptions {
                tolerance: Some(h),
                simplify: false,
                ..Default::default()
            },
        )
        .expect("meshes")
    };
    for simplify in [false, true] {
        let run = |text: &str, h: f64| {
            if simplify {
                mesh(text, h)
            } else {
                grid(text, h)
            }
        };
        let small = run(&model("1e-4"), 0.02e-4);
        let big = run(&model("1e5"), 0.02e5);
        let unit = run(&model("1"), 0.02);
        let budget = unit.simplified.as_ref().map_or(0.0, |s| s.budget);
        // Cube faces and the cavity: area 6 + 4π·0.4².
        let area = 6.0 + 4.0 * std::f64::consts::PI * 0.16;
        for (out, s) in [(&small, 1e-4f64), (&big, 1e5), (&unit, 1.0)] {
            let report = validate(&out.mesh);
            assert!(report.is_printable(), "scale {s}: {report}");
            assert_eq!(report.shells, 2, "scale {s}: the cube and its cavity");
            let (n, n_unit) = (out.mesh.triangle_count(), unit.mesh.triangle_count());
            let v = out.mesh.signed_volume() / s.powi(3);
            let dev = out.deviation.unwrap().max / s;
            if simplify {
                assert!(
                    n.abs_diff(n_unit) * 10 <= n_unit,
                    "scale {s}: {n} vs {n_unit}"
                );
                let dv = (v - unit.mesh.signed_volume()).abs();
                assert!(dv <= 2.0 * area * budget, "scale {s}: {dv}");
                assert!(dev <= budget * (1.0 + 1e-6), "scale {s}: {dev}");
            } else {
                // The same vertices, scaled, up to their rounding to f32 (what STL stores):
                // at most half a unit in the last place per coordinate of the unit box.
                let rounding = 0.5 * f32::EPSILON as f64 * 3f64.sqrt();
                assert_eq!(n, n_unit, "scale {s}");
                assert!(
                    (v - unit.mesh.signed_volume()).abs() <= 2.0 * area * rounding,
                    "scale {s}: {v}"
                );
                let d_unit = unit.deviation.unwrap().max;
                assert!((dev - d_unit).abs() <= 2.0 * rounding, "scale {s}: {dev}");
            }
        }
    }
}

/// Scaling by 2^k changes no rounding (no overflow or underflow here), so a mesher whose
/// thresholds are all relative to the cell size gives the same mesh, every coordinate times
/// 2^k exactly. An absolute constant anywhere in sampling, refinement or simplification
/// would break this.
#[test]
fn simplification_is_exact_under_power_of_two_scales() {
    let model = |s: f64| {
        format!("scale({s:e}) difference() {{ cube(1); translate([0.5,0.5,0.5]) sphere(0.4); }}")
    };
    let unit = mesh(&model(1.0), 0.02);
    for k in [17, -14] {
        let s = 2f64.powi(k);
        let out = mesh(&model(s), 0.02 * s);
        assert_eq!(
            out.mesh.triangles, unit.mesh.triangles,
            "2^{k}: other triangles"
        );
        let scaled: Vec<[f64; 3]> = unit
            .mesh
            .positions
            .iter()
            .map(|p| p.map(|c| c * s))
            .collect();
        assert_eq!(
            out.mesh.positions, scaled,
            "2^{k}: positions not scaled exactly"
        );
        assert_eq!(
            out.deviation.unwrap().max,
            unit.deviation.unwrap().max * s,
            "2^{k}"
        );
    }
}

#[test]
fn coloured_parts_cover_all_triangles() {
    let out = mesh(
        "color(\"red\") cube(1); color([0,0,1]) translate([2,0,0]) sphere(0.5);",
        0.02,
    );
    assert_eq!(out.mesh.parts.len(), 2);
    let total: usize = out.mesh.parts.iter().map(|p| p.triangle_count).sum();
    assert_eq!(total, out.mesh.triangle_count());
    let red = out
        .mesh
        .parts
        .iter()
        .find(|p| p.color == Some([1.0, 0.0, 0.0, 1.0]))
        .expect("red part");
    // The cube's part is the cube: its triangles cover the six unit faces exactly (the
    // faces are flat and their corners exact, so simplification, on by default, leaves
    // few triangles there, but the same area; the grid mesh had 2 per surface cell).
    let area: f64 = (red.first_triangle..red.first_triangle + red.triangle_count)
        .map(|t| {
            let [a, b, c] = out.mesh.corners(t).map(glam::DVec3::from_array);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    assert!((area - 6.0).abs() <= 1e-9, "red area {area}");
}
