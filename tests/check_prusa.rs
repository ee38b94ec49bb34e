//! `csgkit check` against PrusaSlicer's verdict on deliberately broken meshes.
//!
//! `prusa-slicer --info FILE.stl` (Debian's 2.5.0) loads the mesh, repairs it with admesh
//! and prints `key = value` lines: `number_of_facets`, `manifold = yes|no` (no open edges
//! left after repair), `open_edges` (only when not manifold), then the repairs it needed,
//! each printed only when non-zero: `degenerate_facets` (two corners at one position),
//! `edges_fixed` (open edges closed by matching nearby vertices), `facets_removed`,
//! `facets_added`, `facets_reversed`, `backwards_edges`; then `number_of_parts` and
//! `volume` (after repair).
//!
//! PrusaSlicer is *clean* on a mesh when it says `manifold = yes` and prints no repair.
//! Agreement means: csgkit calls the mesh printable (exit status 0) iff PrusaSlicer is
//! clean, and for each case the numbers that measure the same thing match:
//!
//! | case                         | PrusaSlicer                 | csgkit                          |
//! |------------------------------|-----------------------------|---------------------------------|
//! | unit cube                    | clean, 1 part, volume 1     | printable, 1 shell, volume 1    |
//! | two separate cubes           | clean, 2 parts, volume 2    | printable, 2 shells, volume 2   |
//! | hole (a triangle removed)    | manifold = no, open_edges 3 | open_edges 3                    |
//! | one flipped face             | facets_reversed 1           | misoriented_edges 3 (its edges) |
//! | inside-out cube              | facets_reversed 12 (all)    | inverted_shells 1 (of 12)       |
//! | non-manifold edge (a fin)    | facets_removed 1            | non_manifold_edges 1, open 2    |
//! | duplicate face               | facets_removed 1            | self_intersections 1 (the copy) |
//! | zero-area, repeated corner   | degenerate_facets 1         | degenerate_triangles 1          |
//! | zero-area sliver on an edge  | facets_removed 1            | degenerate_triangles 1          |
//! | crack of 1e-5 at a corner    | edges_fixed 4               | open_edges 4                    |
//!
//! Where the two *disagree*, by design, the test asserts the disagreement so that a change
//! on either side is noticed: csgkit is stricter than a slicer on a closed mesh with an
//! exactly collinear triangle of three distinct corners (admesh only knows repeated
//! corners), on two solids sharing an edge (admesh pairs the four facets of that edge two
//! by two) and on self-intersections (admesh does not look for them).
//!
//! Needs `prusa-slicer` on the PATH (CI installs it, see `.ci/run`); fails with advice
//! otherwise.

mod check_common;

use check_common::*;
use csgkit::io::stl::write_stl;
use csgkit::mesh::IndexedMesh;

struct Case {
    name: &'static str,
    mesh: IndexedMesh,
    /// PrusaSlicer's numbers that must appear (all other repairs absent).
    prusa: &'static [(&'static str, f64)],
    /// csgkit's problem counts that must appear (all other kinds zero).
    csgkit: &'static [(&'static str, u64)],
    /// False for the documented disagreements: csgkit flags what PrusaSlicer accepts.
    agree: bool,
}

const KINDS: [&str; 8] = [
    "invalid_triangles",
    "open_edges",
    "non_manifold_edges",
    "misoriented_edges",
    "non_manifold_vertices",
    "degenerate_triangles",
    "self_intersections",
    "inverted_shells",
];

fn cases() -> Vec<Case> {
    let cube = unit_cube();
    let mut hole = cube.clone();
    hole.triangles.remove(5);
    let mut flipped = cube.clone();
    flipped.triangles[7].swap(1, 2);
    let mut inside_out = cube.clone();
    inside_out.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    // A fin: an extra triangle on the edge 0–1, so the edge is in three triangles and the
    // fin's other two edges are open.
    let mut fin = cube.clone();
    fin.positions.push([0.5, -1.0, 0.0]);
    fin.triangles.push([0, 1, 8]);
    let mut duplicate = cube.clone();
    duplicate.triangles.push(cube.triangles[0]);
    // Two corners at one position (distinct indices: STL has no indices anyway).
    let mut repeated = cube.clone();
    repeated.positions.push(cube.positions[3]);
    repeated.triangles.push([3, 8, 2]);
    // A collinear sliver glued onto the edge 0–1 through the edge's midpoint.
    let mut sliver = cube.clone();
    sliver.positions.push([0.5, 0.0, 0.0]);
    sliver.triangles.push([0, 8, 1]);
    // The three faces at (1,1,1) on one side use a copy of it moved up by 1e-5.
    let mut crack = cube.clone();
    crack.positions.push([1.0, 1.0, 1.0 + 1e-5]);
    for t in &mut crack.triangles[2..4] {
        for v in t.iter_mut() {
            if *v == 7 {
                *v = 8;
            }
        }
    }
    // A closed cube with a collinear triangle of distinct corners: the face triangle
    // [0, 1, 5] is split at the midpoint 8 of edge 0–1, and [0, 1, 8] closes the gap.
    let mut collinear = cube.clone();
    collinear.positions.push([0.5, 0.0, 0.0]);
    collinear.triangles.retain(|t| *t != [0, 1, 5]);
    collinear
        .triangles
        .extend([[0, 8, 5], [8, 1, 5], [0, 1, 8]]);
    vec![
        Case {
            name: "cube",
            mesh: cube.clone(),
            prusa: &[("number_of_parts", 1.0), ("volume", 1.0)],
            csgkit: &[],
            agree: true,
        },
        Case {
            name: "two_shells",
            mesh: union(&cube, &box_mesh([3.0, 0.0, 0.0], [4.0, 1.0, 1.0])),
            prusa: &[("number_of_parts", 2.0), ("volume", 2.0)],
            csgkit: &[],
            agree: true,
        },
        Case {
            name: "hole",
            mesh: hole,
            prusa: &[("open_edges", 3.0)],
            csgkit: &[("open_edges", 3)],
            agree: true,
        },
        Case {
            name: "flipped_face",
            mesh: flipped,
            prusa: &[("facets_reversed", 1.0)],
            csgkit: &[("misoriented_edges", 3)],
            agree: true,
        },
        Case {
            name: "inside_out",
            mesh: inside_out,
            prusa: &[("facets_reversed", 12.0)],
            csgkit: &[("inverted_shells", 1)],
            agree: true,
        },
        Case {
            name: "non_manifold_edge",
            mesh: fin,
            prusa: &[("facets_removed", 1.0)],
            csgkit: &[("non_manifold_edges", 1), ("open_edges", 2)],
            agree: true,
        },
        Case {
            name: "duplicate_face",
            mesh: duplicate,
            prusa: &[("facets_removed", 1.0)],
            csgkit: &[("non_manifold_edges", 3), ("self_intersections", 1)],
            agree: true,
        },
        Case {
            name: "zero_area_repeated_corner",
            mesh: repeated,
            prusa: &[("degenerate_facets", 1.0), ("facets_removed", 1.0)],
            csgkit: &[("degenerate_triangles", 1)],
            agree: true,
        },
        Case {
            name: "zero_area_sliver",
            mesh: sliver,
            prusa: &[("facets_removed", 1.0)],
            csgkit: &[
                ("degenerate_triangles", 1),
                ("non_manifold_edges", 1),
                ("open_edges", 2),
            ],
            agree: true,
        },
        Case {
            name: "crack",
            mesh: crack,
            prusa: &[("edges_fixed", 4.0)],
            csgkit: &[("open_edges", 4)],
            agree: true,
        },
        // Documented disagreements: PrusaSlicer is clean, csgkit is not.
        Case {
            name: "closed_with_collinear_triangle",
            mesh: collinear,
            prusa: &[],
            // The two neighbours of the collapsed edge then touch along 0–8 and 8–1
            // without sharing those edges.
            csgkit: &[("degenerate_triangles", 1), ("self_intersections", 2)],
            agree: false,
        },
        Case {
            name: "cubes_sharing_an_edge",
            mesh: union(&cube, &box_mesh([1.0, 1.0, 0.0], [2.0, 2.0, 1.0])),
            prusa: &[("number_of_parts", 2.0)],
            csgkit: &[("non_manifold_edges", 1)],
            agree: false,
        },
        Case {
            name: "interpenetrating_tetrahedra",
            mesh: interpenetrating_tetrahedra(),
            prusa: &[("number_of_parts", 2.0)],
            csgkit: &[("self_intersections", 3)],
            agree: false,
        },
    ]
}

#[test]
fn csgkit_check_agrees_with_prusaslicer() {
    let dir = temp_dir("prusa");
    let mut failures = Vec::new();
    for case in cases() {
        let path = dir.join(format!("{}.stl", case.name));
        write_stl(&path, &case.mesh, false).unwrap();
        let info = prusa_info(&path);
        let (code, report) = check_json(&path);
        let mut fail = |what: String| failures.push(format!("{}: {what}", case.name));
        // PrusaSlicer's side, as documented above.
        let prusa_clean = clean(&info);
        let want_clean = case
            .prusa
            .iter()
            .all(|(k, _)| !REPAIRS.contains(k) && *k != "open_edges");
        if prusa_clean != want_clean {
            fail(format!(
                "PrusaSlicer clean = {prusa_clean}, expected {want_clean}: {info:?}"
            ));
        }
        for (k, v) in case.prusa {
            if num(&info, k) != *v {
                fail(format!("PrusaSlicer {k} = {}, expected {v}", num(&info, k)));
            }
        }
        for k in REPAIRS {
            if info.contains_key(k) && !case.prusa.iter().any(|(p, _)| *p == k) {
                fail(format!("PrusaSlicer also reports {k} = {}", info[k]));
            }
        }
        // csgkit's side.
        for k in KINDS {
            let want = case.csgkit.iter().find(|(c, _)| *c == k).map_or(0, |c| c.1);
            if count(&report, k) != want {
                fail(format!(
                    "csgkit {k} = {}, expected {want}",
                    count(&report, k)
                ));
            }
        }
        let printable = code == 0;
        if printable != report["printable"].as_bool().unwrap() {
            fail("exit status and printable differ".into());
        }
        // The verdicts.
        if case.agree && printable != prusa_clean {
            fail(format!(
                "csgkit printable = {printable}, PrusaSlicer clean = {prusa_clean}"
            ));
        }
        let disagrees_as_documented = prusa_clean && !printable;
        if !case.agree && !disagrees_as_documented {
            fail(format!(
                "documented disagreement changed: csgkit printable = {printable}, PrusaSlicer clean = {prusa_clean}"
            ));
        }
        if prusa_clean && printable {
            let (parts, volume) = (num(&info, "number_of_parts"), num(&info, "volume"));
            if report["shells"].as_f64() != Some(parts) {
                fail(format!(
                    "shells {} vs PrusaSlicer parts {parts}",
                    report["shells"]
                ));
            }
            // PrusaSlicer prints the volume with 6 decimals.
            if (report["volume"].as_f64().unwrap() - volume).abs() > 5e-7 {
                fail(format!(
                    "volume {} vs PrusaSlicer {volume}",
                    report["volume"]
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
