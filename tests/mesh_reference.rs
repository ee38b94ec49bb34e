//! csgkit's meshes loaded into manifold3d (issue 4, "Checked against manifold3d").
//!
//! For each model, `csgkit mesh MODEL -o x.stl --tolerance T --json` writes a binary STL; the
//! STL is read by manifold3d (`tests/reference/manifold_ref.py stl`, vertices welded by exact
//! position) and must have status NoError, the genus and shell count of the geometry (the same
//! as manifold3d's rebuild from its own primitives, and as csgkit's report), and a volume
//! * within the tolerance-derived bound of csgkit's exact volume: every point of the mesh lies
//!   within d = max(T, reported max_deviation) of the exact surface, so the two solids differ
//!   only inside the tube of radius d around the surface, of volume at most 2·d·A (A the exact
//!   area; 5 % added for curvature and for A's own error), plus the exact volume's estimate;
//! * within that bound plus manifold3d's facet bound of manifold3d's rebuild;
//! * equal to csgkit's own `mesh_volume` up to the STL's float32 rounding of the vertices.
//!
//! T is 1/200 of the bounding-box diagonal: fine enough for every feature of these models
//! (the thin wall is checked at T below its thickness), coarse enough that the whole file stays
//! within about a minute on two shared cores.

#[path = "reference/harness.rs"]
mod harness;

use harness::{Caps, exact_volume, f, i, manifold_reference, manifold_stl, repo, scratch};
use std::process::Command;

const CAPS: Caps = Caps {
    target: 1e-4,
    max_segments: 512,
    max_triangles: 6e5,
};

/// (folder/name, genus, shells, tolerance as a fraction of the bbox diagonal).
const CASES: &[(&str, i64, i64, f64)] = &[
    ("models/bracket", 9, 1, 1.0 / 200.0),
    ("models/csg-dice", 5, 1, 1.0 / 200.0),
    ("models/dice", 0, 1, 1.0 / 200.0),
    (
        "fixtures/reference-models/cube_sphere_intersection",
        0,
        1,
        1.0 / 200.0,
    ),
    ("fixtures/reference-models/hollow_ball", -1, 2, 1.0 / 200.0),
    ("fixtures/reference-models/menger3", 1409, 1, 1.0 / 200.0),
    (
        "fixtures/reference-models/sphere_minus_cube",
        -5,
        6,
        1.0 / 200.0,
    ),
    ("fixtures/reference-models/steinmetz2", 0, 1, 1.0 / 200.0),
    // 0.01 thick in a 14-unit diagonal: T = 0.0035.
    ("fixtures/reference-models/thin_wall", 0, 1, 1.0 / 4000.0),
    ("fixtures/reference-models/torus_R2_r05", 1, 1, 1.0 / 200.0),
    (
        "fixtures/reference-models/union_shared_face",
        0,
        1,
        1.0 / 200.0,
    ),
    (
        "fixtures/reference-models/union_two_spheres",
        0,
        1,
        1.0 / 200.0,
    ),
    (
        "fixtures/reference-models/coincident_difference",
        0,
        1,
        1.0 / 200.0,
    ),
    (
        "tests/reference/models/two_disjoint_spheres",
        -1,
        2,
        1.0 / 200.0,
    ),
    ("tests/reference/models/partial_revolve", 1, 1, 1.0 / 200.0),
];

fn check(which: &str) {
    let &(name, genus, shells, fraction) = CASES
        .iter()
        .find(|c| c.0 == which)
        .unwrap_or_else(|| panic!("no case {which}"));
    let model = repo().join(format!("{name}.scad"));
    let tag = name.replace('/', "_");
    let exact = exact_volume(&model, 1e-4, 20_000_000);
    let reference = manifold_reference(&model, &format!("mesh-{tag}"), CAPS);
    let (lo, hi) = root_bbox(&model, &tag);
    let diagonal = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt();
    let tolerance = diagonal * fraction;

    let stl = scratch(&format!("{tag}.stl"));
    let out = Command::new(harness::csgkit_bin())
        .arg("mesh")
        .arg(&model)
        .arg("-o")
        .arg(&stl)
        .args(["--tolerance", &tolerance.to_string(), "--json", "--quiet"])
        .output()
        .expect("csgkit mesh");
    assert!(
        out.status.success(),
        "csgkit mesh {name}: exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).expect("csgkit mesh --json");
    let s = manifold_stl(&stl);
    println!(
        "{name}: T {tolerance:.3e}, {} triangles in {:.2} s, max deviation {:.2e}; manifold3d reads \
         {} genus {} shells {} volume {}",
        j["triangles"],
        f(&j, "seconds"),
        f(&j, "max_deviation"),
        s["status"],
        s["genus"],
        s["shells"],
        s["volume"]
    );
    assert_eq!(
        s["status"], "NoError",
        "{name}: manifold3d status of our STL"
    );
    assert_eq!(i(&s, "triangles"), i(&j, "triangles"), "{name}: triangles");
    assert_eq!(i(&s, "genus"), genus, "{name}: genus of our STL");
    assert_eq!(i(&s, "shells"), shells, "{name}: shells of our STL");
    assert_eq!(
        i(&reference, "genus"),
        genus,
        "{name}: manifold3d's own genus"
    );
    assert_eq!(
        i(&reference, "shells"),
        shells,
        "{name}: manifold3d's own shells"
    );
    // csgkit reports the sum of the shells' genera; manifold3d's Genus() is that minus
    // (shells − 1), from its one Euler characteristic over all shells.
    assert_eq!(
        i(&j, "genus"),
        genus + shells - 1,
        "{name}: csgkit's reported genus (sum over shells)"
    );
    assert_eq!(i(&j, "shells"), shells, "{name}: csgkit's reported shells");

    let v = f(&s, "volume");
    let d = tolerance.max(f(&j, "max_deviation"));
    let tube = 2.0 * d * exact.area * 1.05;
    let to_exact = (v - exact.volume).abs();
    println!(
        "{name}: mesh volume {v}, exact {} ± {:.1e}: off {to_exact:.3e} ({:.2e} relative) of a bound {:.3e}",
        exact.volume,
        exact.error,
        to_exact / exact.volume,
        tube + exact.error
    );
    assert!(
        to_exact <= tube + exact.error,
        "{name}: mesh volume {v} vs exact {} beyond 2·d·A = {tube:e}",
        exact.volume
    );
    let mv = f(&reference, "volume");
    let to_manifold = (v - mv).abs();
    assert!(
        to_manifold <= tube + f(&reference, "volume_bound"),
        "{name}: mesh volume {v} vs manifold3d's {mv} beyond {tube:e} + its bound"
    );
    // float32 vertices: each moves at most |x|·2⁻²⁴, changing the volume by at most area × that.
    let extent = lo.iter().chain(&hi).fold(0.0f64, |m, x| m.max(x.abs()));
    let rounding = f(&s, "surface_area") * extent * 2f64.powi(-23) + 1e-12 * v.abs();
    assert!(
        (v - f(&j, "mesh_volume")).abs() <= rounding,
        "{name}: manifold3d reads volume {v}, csgkit reported {}",
        j["mesh_volume"]
    );
}

/// The model's exact bounding box: the lowered tree's root bbox (docs/tree-json.md).
fn root_bbox(model: &std::path::Path, tag: &str) -> ([f64; 3], [f64; 3]) {
    let tree = harness::tree_json(model, &format!("bbox-{tag}"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tree).unwrap()).unwrap();
    let b = &json["root"]["bbox"];
    let get = |s: usize, k: usize| b[s][k].as_f64().expect("root bbox");
    (
        [get(0, 0), get(0, 1), get(0, 2)],
        [get(1, 0), get(1, 1), get(1, 2)],
    )
}

macro_rules! slow_mesh_cases {
    ($($test:ident => $name:literal),* $(,)?) => {$(
        #[test]
        #[ignore = "minutes of CPU: run by tests/reference/run-slow"]
        fn $test() {
            check($name);
        }
    )*};
}

macro_rules! mesh_cases {
    ($($test:ident => $name:literal),* $(,)?) => {$(
        #[test]
        fn $test() {
            check($name);
        }
    )*};
}

mesh_cases! {
    bracket => "models/bracket",
    csg_dice => "models/csg-dice",
    dice => "models/dice",
    cube_sphere_intersection => "fixtures/reference-models/cube_sphere_intersection",
    hollow_ball => "fixtures/reference-models/hollow_ball",
    sphere_minus_cube => "fixtures/reference-models/sphere_minus_cube",
    steinmetz2 => "fixtures/reference-models/steinmetz2",
    torus => "fixtures/reference-models/torus_R2_r05",
    union_shared_face => "fixtures/reference-models/union_shared_face",
    union_two_spheres => "fixtures/reference-models/union_two_spheres",
    coincident_difference => "fixtures/reference-models/coincident_difference",
    two_disjoint_spheres => "tests/reference/models/two_disjoint_spheres",
}

slow_mesh_cases! {
    menger3 => "fixtures/reference-models/menger3",
    thin_wall => "fixtures/reference-models/thin_wall",
    partial_revolve => "tests/reference/models/partial_revolve",
}
