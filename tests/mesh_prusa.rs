//! Every mesh csgkit writes must be taken by a real slicer as it is: PrusaSlicer
//! (Debian's `prusa-slicer`) reports `manifold = yes` with no repair at all (no edges
//! fixed, no facets removed, added or reversed, no degenerate facets), counts the same
//! parts as csgkit's shells, measures the same volume, and slices it to G-code.
//!
//! The volume PrusaSlicer prints is summed by admesh in float32 over the STL's float32
//! corners, so it agrees with csgkit's own (f64, from the same triangles) only to float32
//! rounding: moving each corner by 2⁻²⁴ of the largest coordinate changes the volume by at
//! most 3·2⁻²⁴·area·size, and a recursive float32 sum of N signed tetrahedra (each at most
//! area·size/3 in absolute sum) errs by at most N·2⁻²⁴·area·size/3 (Higham, *Accuracy and
//! Stability of Numerical Algorithms*, §4.2). The sum of both is the bound asserted; it
//! is loose (seen: 1e-4 relative on two cubes of 4·10⁴ facets), but catches a lost shell
//! or a flipped one.
//!
//! Needs `prusa-slicer` on the PATH (CI installs it, see `.ci/run`); fails with advice
//! otherwise. The tolerances are coarse (triangles in the 10⁴–10⁵ range) to keep the test
//! quick: the checks do not depend on the resolution.

mod check_common;

use check_common::{REPAIRS, clean, num, prusa_info, temp_dir};
use std::path::Path;
use std::process::Command;

/// `csgkit mesh MODEL -o DIR/NAME.stl --tolerance T --json`, returning the report.
fn csgkit_mesh(
    source: &str,
    name: &str,
    tolerance: f64,
) -> (std::path::PathBuf, serde_json::Value) {
    let dir = temp_dir(&format!("mesh_prusa_{name}"));
    let model = dir.join(format!("{name}.scad"));
    std::fs::write(&model, source).unwrap();
    let stl = dir.join(format!("{name}.stl"));
    let out = Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args([
            "mesh",
            "--quiet",
            "--json",
            "--tolerance",
            &tolerance.to_string(),
        ])
        .arg(&model)
        .arg("-o")
        .arg(&stl)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "csgkit mesh {name} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (stl, serde_json::from_slice(&out.stdout).unwrap())
}

/// Meshes `source`, then requires PrusaSlicer's verdict to be clean and its numbers to
/// match csgkit's, and the mesh to slice.
fn printable_by_prusa(source: &str, name: &str, tolerance: f64) {
    let (stl, report) = csgkit_mesh(source, name, tolerance);
    let info = prusa_info(&stl);
    let repairs: Vec<_> = REPAIRS.iter().filter(|k| info.contains_key(**k)).collect();
    assert!(
        clean(&info),
        "{name}: PrusaSlicer is not clean on csgkit's mesh: manifold = {:?}, open_edges = {}, repairs {repairs:?}",
        info.get("manifold"),
        num(&info, "open_edges")
    );
    assert_eq!(
        num(&info, "number_of_facets") as u64,
        report["triangles"].as_u64().unwrap(),
        "{name}: facets"
    );
    assert_eq!(
        num(&info, "number_of_parts") as u64,
        report["shells"].as_u64().unwrap(),
        "{name}: parts against shells"
    );
    let ours = report["mesh_volume"].as_f64().unwrap();
    let theirs = num(&info, "volume");
    let size = ["size_x", "size_y", "size_z"]
        .iter()
        .map(|k| num(&info, k))
        .fold(0.0, f64::max);
    let area = report["area"].as_f64().unwrap();
    let facets = num(&info, "number_of_facets");
    let u = 2f64.powi(-24);
    let float32 = 3.0 * u * area * size + facets * u * area * size / 3.0 + 5e-7 * theirs.abs();
    assert!(
        (ours - theirs).abs() <= float32,
        "{name}: PrusaSlicer's volume {theirs} vs csgkit's {ours} (allowed {float32:e})"
    );
    slices(&stl, name);
}

/// `prusa-slicer --export-gcode`: succeeds and writes G-code that extrudes.
fn slices(stl: &Path, name: &str) {
    let gcode = stl.with_extension("gcode");
    let out = Command::new("prusa-slicer")
        .arg("--export-gcode")
        .arg(stl)
        .arg("-o")
        .arg(&gcode)
        .output()
        .expect("prusa-slicer runs (checked by --info above)");
    assert!(
        out.status.success(),
        "{name}: prusa-slicer --export-gcode failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&gcode).unwrap();
    let extruding = text
        .lines()
        .filter(|l| l.starts_with("G1 ") && l.contains(" E"))
        .count();
    assert!(
        extruding > 10,
        "{name}: the G-code extrudes {extruding} times"
    );
}

fn model(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("models")
            .join(name),
    )
    .unwrap()
}

#[test]
fn csg_dice_is_printable() {
    printable_by_prusa(&model("csg-dice.scad"), "csg-dice", 0.02);
}

#[test]
fn bracket_is_printable() {
    printable_by_prusa(&model("bracket.scad"), "bracket", 0.5);
}

#[test]
fn boxes_touching_along_an_edge_are_two_clean_parts() {
    // Two shells that share no vertex or edge: PrusaSlicer sees two parts, nothing to fix.
    let src = "cube(10); translate([10, 10, 0]) cube(10);";
    printable_by_prusa(src, "edge-touching", 0.25);
}

#[test]
fn tangent_spheres_are_two_clean_parts() {
    let src = "sphere(5); translate([10, 0, 0]) sphere(5);";
    printable_by_prusa(src, "tangent-spheres", 0.2);
}

#[test]
fn coincident_faces_leave_no_internal_walls() {
    // A difference whose faces coincide: one clean part, nothing for admesh to remove.
    let src = "difference() { cube(10); translate([0, 0, 5]) cube([10, 10, 5]); }";
    printable_by_prusa(src, "coincident", 0.25);
}
