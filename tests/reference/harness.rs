//! Running the manifold3d reference script and csgkit's CLI from integration tests.
//!
//! The Python interpreter is `$CSGKIT_PYTHON` (scripts/test sets it from scripts/python-env)
//! or else `.venv/bin/python` in the repository; a missing one is a loud failure with advice,
//! never a skip. Files go to cargo's per-test temporary directory.

#![allow(dead_code)] // each test file uses a different part

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

pub fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

pub fn csgkit_bin() -> &'static str {
    env!("CARGO_BIN_EXE_csgkit")
}

/// The interpreter that has manifold3d, or a panic that says how to get one.
pub fn python() -> PathBuf {
    let path = match std::env::var_os("CSGKIT_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => repo().join(".venv/bin/python"),
    };
    if !path.exists() {
        panic!(
            "the manifold3d reference tests need Python with manifold3d: {} does not exist. \
             Run `scripts/python-env` (scripts/test does it and sets CSGKIT_PYTHON), or set \
             CSGKIT_PYTHON to an interpreter with manifold3d==3.5.4 and numpy installed.",
            path.display()
        );
    }
    path
}

/// A fresh scratch path for `name` (tests run in parallel: names must differ).
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("reference");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run_json(cmd: &mut Command, what: &str) -> Value {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: could not start: {e}"));
    assert!(
        out.status.success(),
        "{what}: exit {:?}\nstdout: {}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{what}: not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// The model's lowered tree, written as JSON to a scratch file.
pub fn tree_json(model: &Path, tag: &str) -> PathBuf {
    let out = scratch(&format!("{tag}.json"));
    let status = Command::new(csgkit_bin())
        .args(["tree", "--format", "json", "-o"])
        .arg(&out)
        .arg(model)
        .status()
        .expect("csgkit tree");
    assert!(status.success(), "csgkit tree {} failed", model.display());
    out
}

/// Segment caps for the reference build (see tests/reference/manifold_ref.py).
#[derive(Clone, Copy, Debug)]
pub struct Caps {
    pub target: f64,
    pub max_segments: u32,
    pub max_triangles: f64,
}

/// manifold3d's rebuild of the model: volume, volume_bound, genus, shells, status, ...
pub fn manifold_reference(model: &Path, tag: &str, caps: Caps) -> Value {
    let tree = tree_json(model, tag);
    let script = repo().join("tests/reference/manifold_ref.py");
    run_json(
        Command::new(python())
            .arg(script)
            .arg("tree")
            .arg(&tree)
            .args(["--target", &caps.target.to_string()])
            .args(["--max-segments", &caps.max_segments.to_string()])
            .args(["--max-triangles", &caps.max_triangles.to_string()]),
        &format!("manifold_ref.py tree {}", model.display()),
    )
}

/// manifold3d's reading of an STL file.
pub fn manifold_stl(stl: &Path) -> Value {
    let script = repo().join("tests/reference/manifold_ref.py");
    run_json(
        Command::new(python()).arg(script).arg("stl").arg(stl),
        &format!("manifold_ref.py stl {}", stl.display()),
    )
}

/// csgkit's exact volume and its error estimate.
pub struct Exact {
    pub volume: f64,
    pub error: f64,
    pub area: f64,
    pub converged: bool,
}

pub fn exact_volume(model: &Path, tolerance: f64, max_rays: u64) -> Exact {
    let v = run_json(
        Command::new(csgkit_bin())
            .args(["volume", "--json", "--quiet", "--tolerance"])
            .arg(tolerance.to_string())
            .args(["--max-rays", &max_rays.to_string()])
            .arg(model),
        &format!("csgkit volume {}", model.display()),
    );
    let volume = v["volume"].as_f64().expect("volume");
    let error = v["volume_error"].as_f64().unwrap_or_else(|| {
        panic!(
            "csgkit volume {} gave no error estimate (one grid only): {v}",
            model.display()
        )
    });
    Exact {
        volume,
        error,
        area: v["area"].as_f64().expect("area"),
        converged: v["converged"].as_bool().unwrap_or(false),
    }
}

pub fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no number {key:?} in {v}"))
}

pub fn i(v: &Value, key: &str) -> i64 {
    v[key]
        .as_i64()
        .unwrap_or_else(|| panic!("no integer {key:?} in {v}"))
}
