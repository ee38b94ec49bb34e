//! Reading OpenSCAD's own `.csg` export: every `.csg` file that OpenSCAD 2021.01 wrote for
//! the conformance corpus and the shipped examples parses; those in the subset evaluate to
//! the same tree, written back byte for byte in 2021.01's layout; those outside it fail
//! with the unsupported-construct error (never a syntax error). A file in current
//! OpenSCAD's layout (`fixtures/csg-files/current.csg`, every node kind, `-0`, `1e+06`,
//! `inf`, `nan`, the "no colour" marker, both extrusion styles) round-trips the same way.

use std::path::{Path, PathBuf};
use std::process::Command;

fn csg_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            csg_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "csg") {
            out.push(path);
        }
    }
}

/// `csgkit tree FILE --dialect D`: (exit code, stdout, stderr).
fn tree(path: &Path, dialect: &str) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args(["tree", "--dialect", dialect])
        .arg(path)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn openscad_2021_exports_round_trip() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/openscad");
    let mut files = Vec::new();
    csg_files(&root, &mut files);
    files.sort();
    let (mut same, mut unsupported) = (0, 0);
    let mut failures = Vec::new();
    for f in &files {
        let original = std::fs::read_to_string(f).unwrap();
        let (code, stdout, stderr) = tree(f, "openscad2021");
        match code {
            0 if stdout == original => same += 1,
            1 if stderr.contains("unsupported construct") && !stderr.contains("syntax error") => {
                unsupported += 1
            }
            _ => failures.push(format!("{}: exit {code}\n{stderr}", f.display())),
        }
    }
    println!("{same} .csg files round-trip byte for byte, {unsupported} are outside the subset");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The corpus (≥ 80 programs) and the 24 shipped examples in the subset.
    assert!(same >= 80 + 24, "only {same} files round-tripped");
    assert_eq!(unsupported, 24, "the shipped examples outside the subset");
}

#[test]
fn current_openscad_export_round_trips() {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/csg-files/current.csg");
    let (code, stdout, stderr) = tree(&f, "current");
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stdout, std::fs::read_to_string(&f).unwrap());
    assert_eq!(stderr, "", "reading an export must not warn");
}
