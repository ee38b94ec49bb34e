//! `csgkit check` on good and broken meshes with exact expected counts, STL and glTF round
//! trips, and self-intersection detection against an independent brute-force oracle.

mod check_common;

use check_common::*;
use csgkit::io::gltf::{read_gltf, write_gltf};
use csgkit::io::stl::{read_stl, write_stl};
use csgkit::mesh::validate::validate;
use csgkit::mesh::{IndexedMesh, Part};

fn write(dir: &std::path::Path, name: &str, m: &IndexedMesh) -> std::path::PathBuf {
    let path = dir.join(name);
    csgkit::io::mesh_format::write_mesh(&path, m, name.ends_with(".ascii.stl")).unwrap();
    path
}

#[test]
fn the_unit_cube_is_printable_in_every_format_with_volume_exactly_one() {
    let dir = temp_dir("cube");
    for name in ["cube.stl", "cube.ascii.stl", "cube.glb", "cube.gltf"] {
        let (code, r) = check_json(&write(&dir, name, &unit_cube()));
        assert_eq!(code, 0, "{name}: {r}");
        assert_eq!(r["printable"], true);
        assert_eq!(r["volume"].as_f64(), Some(1.0), "{name}");
        assert_eq!(r["area"].as_f64(), Some(6.0));
        assert_eq!(
            (r["shells"].as_u64(), r["genus"].as_i64()),
            (Some(1), Some(0))
        );
        assert_eq!(
            (r["triangles"].as_u64(), r["vertices"].as_u64()),
            (Some(12), Some(8))
        );
    }
}

#[test]
fn a_cube_with_one_triangle_removed_has_exactly_three_open_edges() {
    let dir = temp_dir("hole");
    let mut m = unit_cube();
    m.triangles.remove(3);
    let (code, r) = check_json(&write(&dir, "hole.stl", &m));
    assert_eq!(code, 1);
    assert_eq!(count(&r, "open_edges"), 3);
    let others: u64 = [
        "non_manifold_edges",
        "misoriented_edges",
        "degenerate_triangles",
        "self_intersections",
        "inverted_shells",
    ]
    .iter()
    .map(|k| count(&r, k))
    .sum();
    assert_eq!(others, 0);
    // The human report says the same.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .arg("check")
        .arg(dir.join("hole.stl"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("NOT printable"), "{text}");
    assert!(text.contains("open edges (in one triangle): 3\n"), "{text}");
    // Each open edge is reported at its midpoint, on the cube's surface.
    for e in r["open_edges"]["items"].as_array().unwrap() {
        let at: Vec<f64> = e["at"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(at.iter().any(|&c| c == 0.0 || c == 1.0), "{at:?}");
    }
}

#[test]
fn broken_meshes_have_exact_counts() {
    let dir = temp_dir("broken");
    // One flipped triangle: its three edges are each run twice the same way.
    let mut flipped = unit_cube();
    flipped.triangles[4].swap(1, 2);
    // A duplicated triangle: its three edges are in three triangles, and the copies meet.
    let mut duplicate = unit_cube();
    duplicate.triangles.push(duplicate.triangles[0]);
    // Two cubes sharing the edge x = y = 1: one edge in four triangles.
    let two = union(&unit_cube(), &box_mesh([1.0, 1.0, 0.0], [2.0, 2.0, 1.0]));
    // Two cubes sharing the corner (1,1,1): one vertex with two fans.
    let corner = union(&unit_cube(), &box_mesh([1.0; 3], [2.0; 3]));
    // The whole cube inside out.
    let mut inside_out = unit_cube();
    for t in &mut inside_out.triangles {
        t.swap(1, 2);
    }
    /// A case: name, mesh, the problem counts that must appear (all others zero).
    type Case<'a> = (&'a str, IndexedMesh, &'a [(&'a str, u64)]);
    let cases: [Case; 5] = [
        ("flipped", flipped, &[("misoriented_edges", 3)]),
        (
            "duplicate",
            duplicate,
            &[("non_manifold_edges", 3), ("self_intersections", 1)],
        ),
        ("shared_edge", two, &[("non_manifold_edges", 1)]),
        ("shared_corner", corner, &[("non_manifold_vertices", 1)]),
        ("inside_out", inside_out, &[("inverted_shells", 1)]),
    ];
    let kinds = [
        "invalid_triangles",
        "open_edges",
        "non_manifold_edges",
        "misoriented_edges",
        "non_manifold_vertices",
        "degenerate_triangles",
        "self_intersections",
        "inverted_shells",
    ];
    for (name, mesh, want) in cases {
        let (code, r) = check_json(&write(&dir, &format!("{name}.stl"), &mesh));
        assert_eq!(code, 1, "{name}");
        for k in kinds {
            let expected = want.iter().find(|(w, _)| *w == k).map_or(0, |w| w.1);
            assert_eq!(count(&r, k), expected, "{name}: {k}");
        }
    }
}

#[test]
fn unreadable_files_and_bad_usage_have_their_exit_statuses() {
    let dir = temp_dir("errors");
    let bad = dir.join("bad.stl");
    std::fs::write(&bad, "solid x\nfacet normal 0 0 1\n  outer lop\n").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args(["check", bad.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.stl: line 3: expected `outer loop`, found `outer lop`"),
        "{err}"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args(["check"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let obj = dir.join("x.obj");
    std::fs::write(&obj, "v 0 0 0\n").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args(["check", obj.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown mesh format"));
}

/// The corners of every triangle, in order: what a round trip must keep bit for bit.
fn soup(m: &IndexedMesh) -> Vec<[[f64; 3]; 3]> {
    (0..m.triangle_count()).map(|i| m.corners(i)).collect()
}

#[test]
fn stl_and_gltf_round_trips_are_bit_exact() {
    let dir = temp_dir("roundtrip");
    // Coordinates that are f32 values (what both formats store), of many magnitudes.
    let mut m = union(
        &box_mesh(
            [-1e-3, 0.1f32 as f64, 7.0],
            [1e3f32 as f64, 0.3f32 as f64, 1e6],
        ),
        &interpenetrating_tetrahedra(),
    );
    m.parts = vec![
        Part {
            color: Some([0.25, 0.5, 1.0, 1.0]),
            first_triangle: 0,
            triangle_count: 12,
        },
        Part {
            color: None,
            first_triangle: 12,
            triangle_count: 8,
        },
    ];
    for p in &mut m.positions {
        *p = p.map(|c| c as f32 as f64);
    }
    for ascii in [false, true] {
        let path = dir.join(format!("m{ascii}.stl"));
        write_stl(&path, &m, ascii).unwrap();
        let back = read_stl(&path).unwrap();
        assert_eq!(soup(&back), soup(&m), "ascii {ascii}");
        assert_eq!(back.positions.len(), m.positions.len());
        assert!(back.parts.is_empty());
    }
    for name in ["m.glb", "m.gltf"] {
        let path = dir.join(name);
        write_gltf(&path, &m).unwrap();
        let back = read_gltf(&path).unwrap();
        assert_eq!(soup(&back), soup(&m), "{name}");
        assert_eq!(back.parts, m.parts, "{name}");
    }
    // And the volume of a unit cube read back is exactly 1.
    let path = dir.join("unit.glb");
    write_gltf(&path, &unit_cube()).unwrap();
    assert_eq!(validate(&read_gltf(&path).unwrap()).volume, 1.0);
}

#[test]
fn interpenetrating_tetrahedra_cross_in_exactly_three_pairs() {
    let dir = temp_dir("tetra");
    let (code, r) = check_json(&write(&dir, "tetra.stl", &interpenetrating_tetrahedra()));
    assert_eq!(code, 1);
    assert_eq!(count(&r, "self_intersections"), 3);
    let pairs: Vec<Vec<u64>> = r["self_intersections"]["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            p["triangles"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(pairs, vec![vec![0, 5], vec![0, 6], vec![0, 7]]);
    assert_eq!(r["shells"].as_u64(), Some(2));
    assert_eq!(count(&r, "open_edges") + count(&r, "misoriented_edges"), 0);
}

/// An independent oracle for generic configurations (nothing touches exactly): triangles
/// shrunk by 1e-6 towards their centroids (so shared corners and edges no longer touch) are
/// tested in plain floating point, every pair against every other.
fn brute_force_pairs(m: &IndexedMesh) -> Vec<[usize; 2]> {
    use glam::DVec3;
    let tri = |i: usize| {
        let c = m.corners(i).map(DVec3::from_array);
        let g = (c[0] + c[1] + c[2]) / 3.0;
        c.map(|p| g + (p - g) * (1.0 - 1e-6))
    };
    let vol = |a: DVec3, b: DVec3, c: DVec3, d: DVec3| (b - a).cross(c - a).dot(d - a);
    let seg_hits = |p: DVec3, q: DVec3, t: [DVec3; 3]| {
        let (s1, s2) = (vol(t[0], t[1], t[2], p), vol(t[0], t[1], t[2], q));
        if s1 * s2 > 0.0 {
            return false;
        }
        let e = [
            vol(p, q, t[0], t[1]),
            vol(p, q, t[1], t[2]),
            vol(p, q, t[2], t[0]),
        ];
        e.iter().all(|&x| x > 0.0) || e.iter().all(|&x| x < 0.0)
    };
    let meet = |t: [DVec3; 3], u: [DVec3; 3]| {
        (0..3).any(|k| seg_hits(t[k], t[(k + 1) % 3], u))
            || (0..3).any(|k| seg_hits(u[k], u[(k + 1) % 3], t))
    };
    let n = m.triangle_count();
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            if meet(tri(i), tri(j)) {
                out.push([i, j]);
            }
        }
    }
    out
}

#[test]
fn a_cube_folded_through_itself_matches_the_brute_force_oracle() {
    let pairs = |m: &IndexedMesh| -> Vec<[usize; 2]> {
        validate(m)
            .self_intersections
            .iter()
            .map(|p| p.triangles)
            .collect()
    };
    // A generic fold: nothing touches exactly, so the floating-point oracle is reliable.
    let m = folded_cube([0.8, 0.7, -0.5]);
    let r = validate(&m);
    let oracle = brute_force_pairs(&m);
    assert!(!oracle.is_empty());
    assert_eq!(pairs(&m), oracle);
    // A symmetric fold: top triangles 2 and 3 now also *touch* the bottom triangles 0 and 1
    // at exactly (0.5, 0.5, 0), on their shared diagonal (4 + 2/3·(7′ − 4) has no rounding);
    // the exact predicates see the touch, the shrunk oracle cannot.
    let sym = folded_cube([0.75, 0.75, -0.5]);
    let mut with_touches = brute_force_pairs(&sym);
    with_touches.extend([[0, 2], [1, 3]]);
    with_touches.sort();
    assert_eq!(pairs(&sym), with_touches);
    // Topologically it is still a closed, consistently oriented sphere.
    assert!(r.is_closed() && r.misoriented_edges.is_empty());
    assert_eq!(r.genus, Some(0));
    assert!(!r.is_printable());
    assert_eq!(
        brute_force_pairs(&interpenetrating_tetrahedra()),
        vec![[0, 5], [0, 6], [0, 7]]
    );
}
