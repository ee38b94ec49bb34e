//! Meshes for the `csgkit check` tests, good and deliberately broken, built as indexed
//! meshes and written with csgkit's own STL writer; and a runner for `csgkit check --json`.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use csgkit::mesh::IndexedMesh;

/// The box `[lo, hi]`: 8 vertices, 12 triangles counter-clockwise seen from outside.
pub fn box_mesh(lo: [f64; 3], hi: [f64; 3]) -> IndexedMesh {
    let positions = (0..8)
        .map(|i| {
            [
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    IndexedMesh {
        positions,
        triangles,
        parts: Vec::new(),
    }
}

pub fn unit_cube() -> IndexedMesh {
    box_mesh([0.0; 3], [1.0; 3])
}

/// `a` and `b` in one mesh (vertices not shared by index; the readers weld by position).
pub fn union(a: &IndexedMesh, b: &IndexedMesh) -> IndexedMesh {
    let mut m = a.clone();
    let base = m.positions.len() as u32;
    m.positions.extend_from_slice(&b.positions);
    m.triangles
        .extend(b.triangles.iter().map(|t| t.map(|v| v + base)));
    m
}

/// A tetrahedron over `base` (counter-clockwise seen from above) with apex `top` above it.
pub fn tetra(base: [[f64; 3]; 3], top: [f64; 3]) -> IndexedMesh {
    IndexedMesh {
        positions: vec![base[0], base[1], base[2], top],
        triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
        parts: Vec::new(),
    }
}

/// Two tetrahedra; the apex of the second pokes up through the base of the first, so that
/// its three side faces each cross that one base triangle: exactly 3 intersecting pairs.
pub fn interpenetrating_tetrahedra() -> IndexedMesh {
    union(
        &tetra(
            [[-3.0, -3.0, 0.0], [3.0, -3.0, 0.0], [0.0, 3.0, 0.0]],
            [0.0, 0.0, 3.0],
        ),
        &tetra(
            [[-1.0, -1.0, -4.0], [1.0, -1.0, -4.0], [0.0, 1.0, -4.0]],
            [0.125, 0.125, 0.5],
        ),
    )
}

/// The unit cube with the top corner (1,1,1) pushed down to `to`, through the bottom
/// face: a closed, consistently oriented mesh that folds through itself.
pub fn folded_cube(to: [f64; 3]) -> IndexedMesh {
    let mut m = unit_cube();
    m.positions[7] = to;
    m
}

/// A temporary directory for one test.
pub fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("csgkit-check-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `csgkit check FILE --json`: exit status and the parsed report.
pub fn check_json(file: &Path) -> (i32, serde_json::Value) {
    let out = Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .arg("check")
        .arg(file)
        .arg("--json")
        .output()
        .expect("run csgkit");
    let code = out.status.code().expect("exit status");
    let json = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "csgkit check {} printed no JSON ({e}); stderr: {}",
            file.display(),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (code, json)
}

/// `report[key]["count"]`.
pub fn count(report: &serde_json::Value, key: &str) -> u64 {
    report[key]["count"]
        .as_u64()
        .unwrap_or_else(|| panic!("no count for {key} in {report}"))
}

/// The keys of `prusa-slicer --info` that report a repair.
pub const REPAIRS: [&str; 6] = [
    "degenerate_facets",
    "edges_fixed",
    "facets_removed",
    "facets_added",
    "facets_reversed",
    "backwards_edges",
];

/// `prusa-slicer --info FILE` as a map of its `key = value` lines.
pub fn prusa_info(file: &Path) -> BTreeMap<String, String> {
    let out = Command::new("prusa-slicer")
        .arg("--info")
        .arg(file)
        .output();
    let out = match out {
        Ok(o) => o,
        Err(e) => panic!(
            "cannot run prusa-slicer ({e}). This test compares csgkit check with PrusaSlicer: \
             install it with `apt-get install -y --no-install-recommends prusa-slicer` \
             (as .ci/run does)"
        ),
    };
    assert!(
        out.status.success(),
        "prusa-slicer --info {} failed: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_once(" = "))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect()
}

pub fn num(info: &BTreeMap<String, String>, key: &str) -> f64 {
    info.get(key)
        .map_or(0.0, |v| v.parse().unwrap_or_else(|_| panic!("{key} = {v}")))
}

pub fn clean(info: &BTreeMap<String, String>) -> bool {
    info.get("manifold").map(String::as_str) == Some("yes")
        && REPAIRS.iter().all(|k| !info.contains_key(*k))
}
