//! `csgkit mesh` at tolerances too coarse for the model: the grid is refined (said on
//! standard error and in the report), and what is written is printable.

use std::path::{Path, PathBuf};
use std::process::Command;

fn out_dir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("csgkit-mesh-coarse-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `csgkit mesh MODEL -o OUT --tolerance T --json`: exit code, report, standard error.
fn mesh(model: &str, tolerance: &str, out: &Path) -> (Option<i32>, serde_json::Value, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args(["mesh", model, "-o"])
        .arg(out)
        .args(["--tolerance", tolerance, "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let report = serde_json::from_slice(&o.stdout).unwrap_or(serde_json::Value::Null);
    (
        o.status.code(),
        report,
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn check_exit(path: &Path) -> Option<i32> {
    Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .arg("check")
        .arg(path)
        .output()
        .unwrap()
        .status
        .code()
}

/// The solid and the mesh differ only within `max_deviation` of the surface, on either
/// side: at most about `2 · area · max_deviation` of volume.
fn volume_within_deviation(r: &serde_json::Value) {
    let f = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{k} in {r}"));
    let bound = 2.0 * f("area") * f("max_deviation");
    let error = (f("mesh_volume") - f("exact_volume")).abs();
    assert!(error <= bound, "volume error {error} > {bound}: {r}");
}

#[test]
fn a_grid_of_fewer_than_eight_cells_is_refined_to_eight() {
    // The dice's box is [-1, 1]³: 0.624 gives 4 cells (it made a self-intersecting mesh
    // before); 8 cells across 2 are 0.25 each.
    let dir = out_dir("eight");
    let stl = dir.join("dice.stl");
    let (code, r, err) = mesh("models/csg-dice.scad", "0.624", &stl);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(r["tolerance"].as_f64(), Some(0.25), "{r}");
    assert_eq!(r["tolerance_requested"].as_f64(), Some(0.624), "{r}");
    assert!(err.contains("refined to tolerance 0.25"), "{err}");
    assert_eq!(check_exit(&stl), Some(0));
    volume_within_deviation(&r);
}

#[test]
fn a_surface_folded_by_a_sheet_thinner_than_a_cell_is_untangled_not_refined() {
    // At 3.75 (80 cells) the torus resting on the 2 mm floor shares cells with the floor's
    // underside, and the QEF vertices there folded the surface through itself (63
    // self-intersecting pairs). Untangled, the mesh is printable at the tolerance asked for,
    // and every vertex stays in its cell, which holds surface: the deviation is at most a
    // cell's diagonal, √3 · 3.75.
    // The same at 9.375 (32 cells, a coarse grid, which was refined because it failed).
    for (tolerance, t) in [("3.75", 3.75), ("9.375", 9.375)] {
        let dir = out_dir(&format!("fold-{tolerance}"));
        let stl = dir.join("showcase.stl");
        let (code, r, err) = mesh("models/showcase.scad", tolerance, &stl);
        assert_eq!(code, Some(0), "{err}");
        assert_eq!(r["tolerance"].as_f64(), Some(t), "{r}");
        assert_eq!(r["tolerance_requested"].as_f64(), Some(t), "{r}");
        assert!(r["untangled_vertices"].as_u64().unwrap() > 0, "{r}");
        assert!(err.contains("moved toward their cell centres"), "{err}");
        let max = r["max_deviation"].as_f64().unwrap();
        assert!(max <= 3.0f64.sqrt() * t, "{r}");
        assert_eq!(check_exit(&stl), Some(0));
    }
}

#[test]
fn an_empty_model_stays_empty_on_finer_grids_and_writes_nothing() {
    let dir = out_dir("empty");
    let model = dir.join("empty.scad");
    std::fs::write(&model, "difference() { cube(1); cube(1); }\n").unwrap();
    let stl = dir.join("empty.stl");
    let (code, _, err) = mesh(model.to_str().unwrap(), "0.5", &stl);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("the model is empty"), "{err}");
    assert!(!stl.exists());
}
