//! The command line: help text, exit codes (0 ok, 1 model error, 2 usage error), JSON
//! output that other programs can read, error reports with `file:line:column` and a
//! caret, and output files that are never left half-written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn csgkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args(args)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("csgkit-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn model(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn help_describes_every_command_and_option() {
    let top = csgkit(&["--help"]);
    assert_eq!(top.status.code(), Some(0));
    let text = String::from_utf8_lossy(&top.stdout);
    assert!(
        text.contains("tree") && text.contains("Exit codes"),
        "{text}"
    );
    let sub = csgkit(&["tree", "--help"]);
    let text = String::from_utf8_lossy(&sub.stdout);
    for option in [
        "--format",
        "--dialect",
        "--output",
        "--echo",
        "--quiet",
        "openscad2021",
        "json",
    ] {
        assert!(text.contains(option), "tree --help lacks {option}:\n{text}");
    }
}

#[test]
fn usage_errors_exit_with_2() {
    assert_eq!(csgkit(&[]).status.code(), Some(2));
    assert_eq!(csgkit(&["tree"]).status.code(), Some(2));
    assert_eq!(
        csgkit(&["tree", "x.scad", "--format", "stl"]).status.code(),
        Some(2)
    );
    assert_eq!(csgkit(&["frobnicate"]).status.code(), Some(2));
}

#[test]
fn a_missing_model_is_a_model_error() {
    let o = csgkit(&["tree", "/nonexistent/model.scad"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("cannot read /nonexistent/model.scad"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn syntax_errors_point_at_the_place_and_write_nothing() {
    let dir = scratch("syntax");
    let m = model(&dir, "broken.scad", "cube(1);\nsphere(r=);\n");
    let out = dir.join("out.csg");
    std::fs::write(&out, "previous").unwrap();
    let o = csgkit(&["tree", &m, "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("broken.scad:2:10"), "{err}");
    assert!(err.contains("2 | sphere(r=);"), "{err}");
    assert!(err.contains("|          ^"), "{err}");
    // A failed run leaves the existing output alone.
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous");
}

#[test]
fn unsupported_constructs_are_named_with_their_location() {
    let dir = scratch("unsupported");
    let m = model(
        &dir,
        "hull.scad",
        "union() {\n  hull() { cube(1); sphere(1); }\n}\n",
    );
    let o = csgkit(&["tree", &m]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("unsupported construct `hull`"), "{err}");
    assert!(err.contains("hull.scad:2:3"), "{err}");
}

#[test]
fn json_is_the_lowered_tree_with_world_matrices() {
    let dir = scratch("json");
    let m = model(
        &dir,
        "m.scad",
        "translate([1, 2, 3]) scale(2) sphere(r = 1.5, $material = \"glass\");\n%cube(5);\n",
    );
    let o = csgkit(&["tree", &m, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["format"], "csgkit-tree");
    assert_eq!(v["dimension"], 3);
    // The background cube is excluded, so the root is the sphere itself.
    let root = &v["root"];
    assert_eq!(root["primitive"], "sphere");
    assert_eq!(root["r"], 1.5);
    let m = &root["matrix"];
    assert_eq!(m[0][0], 2.0);
    assert_eq!(m[0][3], 1.0);
    assert_eq!(m[2][3], 3.0);
    assert_eq!(root["attrs"]["$material"], "glass");
    // Bounding box of a sphere of radius 3 at (1, 2, 3).
    assert_eq!(root["bbox"][0][0], -2.0);
    assert_eq!(root["bbox"][1][2], 6.0);
}

#[test]
fn singular_transforms_and_negative_radii_are_errors_with_location() {
    let dir = scratch("singular");
    let m = model(&dir, "s.scad", "cube(1);\nscale([1, 0, 1]) sphere(1);\n");
    let o = csgkit(&["tree", &m, "--format", "json"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("s.scad:2:1"), "{}", stderr(&o));
    let m = model(&dir, "r.scad", "cylinder(h = 1, r = -2);\n");
    let o = csgkit(&["tree", &m, "--format", "json"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("r.scad:1:1"), "{}", stderr(&o));
}

#[test]
fn a_2d_model_still_dumps() {
    let dir = scratch("2d");
    let m = model(
        &dir,
        "flat.scad",
        "difference() { square(4, center = true); circle(1); }\n",
    );
    let o = csgkit(&["tree", &m, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["dimension"], 2);
}

#[test]
fn echo_and_warnings_go_to_stderr_and_the_echo_file() {
    let dir = scratch("echo");
    let m = model(&dir, "e.scad", "echo(\"hi\", 1e6);\necho(y);\ncube(1);\n");
    let echo = dir.join("e.echo");
    let o = csgkit(&["tree", &m, "--echo", echo.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let expected = "ECHO: \"hi\", 1e+6\nWARNING: Ignoring unknown variable 'y' in file e.scad, line 2\nECHO: undef\n";
    assert_eq!(std::fs::read_to_string(&echo).unwrap(), expected);
    assert_eq!(stderr(&o), expected);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout),
        "cube(size = [1, 1, 1], center = false);\n\n"
    );
    let quiet = csgkit(&["tree", &m, "--quiet"]);
    assert_eq!(stderr(&quiet), "");
}

#[test]
fn the_bundled_models_evaluate() {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    for entry in std::fs::read_dir(models).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "scad") {
            let o = csgkit(&["tree", p.to_str().unwrap(), "--format", "json", "--quiet"]);
            assert_eq!(o.status.code(), Some(0), "{}: {}", p.display(), stderr(&o));
        }
    }
}
