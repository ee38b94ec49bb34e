//! The simplification stage (`csgkit::mesh::simplify`): flat faces collapse to few
//! triangles, the result stays valid and within its budget of the exact surface, shells and
//! colours stay apart, and the bytes do not depend on the thread count.
//!
//! The budget of a point is `max(D₀, 1e-9·h, min(h²κ, h/2))`, `D₀` the unsimplified mesh's
//! measured maximum deviation and `κ` the curvature of the exact surface around it: every
//! test checks the simplified mesh's measured maximum against the largest budget.

mod mesh_support;
use mesh_support::*;

use csgkit::mesh::validate::validate;
use csgkit::mesh::{MeshOptions, MeshOutput, mesh_solid};
use std::f64::consts::PI;

fn mesh_with(text: &str, tolerance: f64, simplify: bool) -> MeshOutput {
    let tree = lowered(text);
    mesh_solid(
        &tree,
        &MeshOptions {
            tolerance: Some(tolerance),
            simplify,
            ..MeshOptions::default()
        },
    )
    .expect("meshes")
}

/// Printable, closed by directed-edge count, and within the budget; returns the budget.
fn check_valid_within_budget(out: &MeshOutput, what: &str) -> f64 {
    let report = validate(&out.mesh);
    assert!(report.is_printable(), "{what}: {report}");
    assert_eq!(edge_problems(&out.mesh), (0, 0, 0), "{what}");
    let stats = out.simplified.as_ref().expect("simplified");
    assert!(!stats.fell_back, "{what}: fell back to the grid mesh");
    let positions: Vec<glam::DVec3> = out.mesh.positions.iter().map(|&p| p.into()).collect();
    let floor = csgkit::mesh::simplify::budget_floor(&positions, out.cell_size);
    assert_eq!(
        stats.base_budget,
        stats.deviation_before.max.max(floor),
        "{what}"
    );
    let cap = csgkit::mesh::simplify::MAX_ALLOWANCE * out.cell_size;
    assert!(stats.base_budget <= stats.budget, "{what}");
    assert!(stats.budget <= stats.base_budget.max(cap), "{what}");
    let dev = out.deviation.expect("measured").max;
    assert!(
        dev <= stats.budget,
        "{what}: deviation {dev} > budget {}",
        stats.budget
    );
    stats.budget
}

#[test]
fn a_cube_becomes_a_few_triangles_with_exact_corners_and_volume() {
    let size = 10.0;
    let out = mesh_with("cube(10);", 0.2, true);
    check_valid_within_budget(&out, "cube");
    // Six flat faces: flat collapses change no point of the surface and can take each face
    // down to the two triangles over its corners; crease vertices slide into the corners.
    // 12 is the minimum for 8 corners (measured: 12); allow a few leftover vertices per
    // face where a collapse would have folded a triangle.
    let n = out.mesh.triangle_count();
    assert!(n <= 48, "{n} triangles");
    assert!(out.simplified.as_ref().unwrap().triangles_before >= 6 * 50 * 50 * 2);
    let v = out.mesh.signed_volume();
    assert!((v - 1000.0).abs() <= 1e-9 * 1000.0, "volume {v}");
    // Every vertex on the boundary of [0, 10]³ to 1e-9·size.
    for p in &out.mesh.positions {
        let inside = p
            .iter()
            .all(|&c| (-1e-9 * size..=size * (1.0 + 1e-9)).contains(&c));
        let on_a_face = p
            .iter()
            .map(|&c| c.abs().min((c - size).abs()))
            .fold(f64::INFINITY, f64::min);
        assert!(inside && on_a_face <= 1e-9 * size, "vertex {p:?}");
    }
}

#[test]
fn a_sphere_stays_within_its_budget_and_the_sag_bound_of_the_volume() {
    // The bound of tests/mesh_volumes.rs: |ΔV| ≤ area·1.5h²/R, deviation ≤ 1.5h²/R. The
    // grid mesh's measured deviation is below 1.5h²/R (asserted there), the budget is that
    // deviation, and the volume between mesh and sphere is at most area × max deviation.
    let h = 0.02;
    let out = mesh_with("sphere(1);", h, true);
    let budget = check_valid_within_budget(&out, "sphere");
    let sag = 1.5 * h * h;
    assert!(budget <= sag, "budget {budget}");
    let exact = 4.0 / 3.0 * PI;
    let dv = (out.mesh.signed_volume() - exact).abs();
    assert!(dv <= 4.0 * PI * sag, "|ΔV| {dv}");
    // Curved everywhere and a budget of a fraction of the sag: fewer triangles, not few.
    // Measured: 94 260 → 18 094 (edges up to √8·h where h²/R is the budget).
    let before = out.simplified.as_ref().unwrap().triangles_before;
    let n = out.mesh.triangle_count();
    assert!(n * 2 < before, "{before} → {n}");
}

#[test]
fn the_dice_shrinks_many_times_and_stays_valid_and_faithful() {
    let tree = lowered_file("models/dice.scad");
    let options = |simplify| MeshOptions {
        tolerance: Some(0.05),
        simplify,
        ..MeshOptions::default()
    };
    let grid = mesh_solid(&tree, &options(false)).expect("meshes");
    let out = mesh_solid(&tree, &options(true)).expect("meshes");
    let budget = check_valid_within_budget(&out, "dice");
    let stats = out.simplified.as_ref().unwrap();
    // The same grid mesh underneath: the budget is its measured deviation.
    assert_eq!(stats.triangles_before, grid.mesh.triangle_count());
    assert_eq!(stats.deviation_before.max, grid.deviation.unwrap().max);
    assert!(budget <= out.tolerance, "budget {budget}");
    // The faces are flat (a few triangles each); the pips and the rounded corners are
    // curved, with edges up to about 2.8 cells (the sag allowance h²κ), about 8× fewer
    // triangles there. Measured: 16.6× at the default tolerance 0.0554; the bound leaves a
    // 1.6× margin.
    let ratio = grid.mesh.triangle_count() as f64 / out.mesh.triangle_count() as f64;
    assert!(ratio >= 10.0, "only {ratio}× fewer triangles");
    // The volume: within the sag bound of tests/mesh_volumes.rs over the die's area with
    // its smallest radius (the pips, 1.6), like the grid mesh, and the grid mesh's error
    // plus at most area × budget.
    let exact = exact_volume(&tree);
    let area = validate(&grid.mesh).area;
    let h: f64 = 0.05;
    let dv = (out.mesh.signed_volume() - exact).abs();
    assert!(dv <= area * 1.5 * h * h / 1.6, "|ΔV| {dv}");
    let dv_grid = (grid.mesh.signed_volume() - exact).abs();
    assert!(dv <= dv_grid + area * budget, "|ΔV| {dv} vs grid {dv_grid}");
}

fn exact_volume(tree: &csgkit::csg::LoweredTree) -> f64 {
    let tracer = csgkit::trace::Tracer::new(tree).unwrap();
    let accuracy = csgkit::props::Accuracy {
        tolerance: 1e-6,
        ..Default::default()
    };
    csgkit::props::mass_properties(&tracer, &tree.bbox().unwrap(), &accuracy, |_| {}).volume
}

#[test]
fn touching_shells_stay_separate_and_share_no_vertex() {
    for text in [
        "union() { cube(1); translate([1,1,0]) cube(1); }",
        "union() { sphere(1); translate([2,0,0]) sphere(1); }",
    ] {
        let out = mesh_with(text, 0.04, true);
        check_valid_within_budget(&out, text);
        let report = validate(&out.mesh);
        // The validator welds by exact position: two shells means no shared position.
        assert_eq!(report.shells, 2, "{text}");
        assert_eq!(shells(&out.mesh), 2, "{text}");
    }
}

#[test]
fn colour_regions_keep_their_triangles_on_their_own_primitive() {
    // A red cube and a blue sphere overlapping: the colour boundary is the curve where they
    // meet. Every red triangle's centroid must stay on the cube's surface (within the
    // budget), every blue one on the sphere's.
    let text = "color(\"red\") cube(1); color([0,0,1]) translate([1,1,1]) sphere(0.6);";
    let out = mesh_with(text, 0.02, true);
    let budget = check_valid_within_budget(&out, "colours");
    assert_eq!(out.mesh.parts.len(), 2);
    let total: usize = out.mesh.parts.iter().map(|p| p.triangle_count).sum();
    assert_eq!(total, out.mesh.triangle_count());
    let to_cube = |p: glam::DVec3| {
        let q = (p - glam::DVec3::splat(0.5)).abs() - glam::DVec3::splat(0.5);
        q.max(glam::DVec3::ZERO).length() + q.max_element().min(0.0)
    };
    let to_sphere = |p: glam::DVec3| (p - glam::DVec3::ONE).length() - 0.6;
    for part in &out.mesh.parts {
        let red = part.color == Some([1.0, 0.0, 0.0, 1.0]);
        for t in part.first_triangle..part.first_triangle + part.triangle_count {
            let c = out
                .mesh
                .corners(t)
                .iter()
                .map(|&p| glam::DVec3::from_array(p))
                .sum::<glam::DVec3>()
                / 3.0;
            let d = if red { to_cube(c) } else { to_sphere(c) };
            assert!(d.abs() <= budget + 1e-12, "red {red}: centroid {c} at {d}");
        }
    }
}

#[test]
fn mesh_bytes_do_not_depend_on_the_thread_count() {
    let text = "color(\"red\") difference() { cube(2, center=true); sphere(1.3); } \
                translate([3,0,0]) cylinder(r=0.8, h=1.5);";
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| mesh_with(text, 0.03, true))
    };
    let (one, two) = (run(1), run(2));
    assert!(one.simplified.as_ref().unwrap().collapses > 0);
    let bits = |o: &MeshOutput| {
        let p: Vec<[u64; 3]> = o
            .mesh
            .positions
            .iter()
            .map(|p| p.map(f64::to_bits))
            .collect();
        (p, o.mesh.triangles.clone(), o.mesh.parts.clone())
    };
    assert!(
        bits(&one) == bits(&two),
        "meshes differ between 1 and 2 threads"
    );
}

#[test]
fn simplification_can_be_turned_off() {
    let on = mesh_with("cube(1);", 0.1, true);
    let off = mesh_with("cube(1);", 0.1, false);
    assert!(off.simplified.is_none());
    // The grid mesh was validated for folds (untangled) on the way: that report is given.
    assert_eq!(off.validation, Some(validate(&off.mesh)));
    assert_eq!(off.untangled.moved, 0);
    // The grid mesh: two triangles per surface cell.
    assert_eq!(off.mesh.triangle_count(), 6 * 10 * 10 * 2);
    assert!(on.mesh.triangle_count() < off.mesh.triangle_count() / 10);
}

#[test]
fn the_cli_flag_keeps_the_grid_mesh() {
    let dir = std::env::temp_dir().join(format!("csgkit-simplify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("cube.scad");
    std::fs::write(&model, "cube(1);").unwrap();
    let run = |extra: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_csgkit"))
            .args([
                "mesh",
                model.to_str().unwrap(),
                "--tolerance",
                "0.1",
                "--json",
                "-q",
            ])
            .arg("-o")
            .arg(dir.join("cube.stl"))
            .args(extra)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let off = run(&["--no-simplify"]);
    let on = run(&[]);
    assert_eq!(off["triangles"], 1200);
    assert!(off["triangles_before_simplify"].is_null());
    assert_eq!(on["triangles_before_simplify"], 1200);
    assert!(on["triangles"].as_u64().unwrap() <= 48);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_mesh_simplified_in_slabs_keeps_the_minimum_and_the_bytes() {
    // A 4 × 1 × 1 box at h = 0.015: 78,938 grid vertices (a closed genus-0 mesh has
    // triangles/2 + 2), 267 cells long, so three slabs simplify apart and then their seams.
    let h = 0.015;
    let out = mesh_with("cube([4, 1, 1]);", h, true);
    let before = out.simplified.as_ref().unwrap().triangles_before;
    assert!(csgkit::mesh::simplify::slab_count(before / 2 + 2, 4.0, h) >= 3);
    check_valid_within_budget(&out, "long box");
    // Flat faces across the seams still come down to the minimum for 8 corners: the flat
    // vertices of the seams go in pass 2 as those inside the slabs went in pass 1.
    assert_eq!(out.mesh.triangle_count(), 12);
    assert!((out.mesh.signed_volume() - 4.0).abs() <= 1e-9 * 4.0);
    // Curved and flat parts and a colour boundary across the seams, on 1 and 2 threads.
    let text = "difference() { cube([4, 1, 1]); color(\"red\") translate([2, 0.5, -1]) \
                cylinder(r = 0.3, h = 3, $fn = 64); }";
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| mesh_with(text, h, true))
    };
    let (one, two) = (run(1), run(2));
    check_valid_within_budget(&two, "long box with a hole");
    assert_eq!(one.mesh.positions, two.mesh.positions);
    assert_eq!(one.mesh.triangles, two.mesh.triangles);
    assert_eq!(one.mesh.parts, two.mesh.parts);
    assert_eq!(two.mesh.parts.len(), 2);
}
