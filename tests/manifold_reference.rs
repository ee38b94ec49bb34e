//! csgkit's exact volumes against manifold3d's rebuild of the same solids (issue 4, "Checked
//! against manifold3d").
//!
//! For every model in `models/`, every reference model in `fixtures/reference-models/` and the
//! extra models in `tests/reference/models/`, `tests/reference/manifold_ref.py` rebuilds the
//! lowered tree (`csgkit tree --format json`) from manifold3d's own primitives and reports its
//! volume with a bound on the facets' volume error (rigorous for spheres, cones, boxes,
//! polyhedra, extrusions and revolutions of circles and polygons; estimated for twisted
//! extrusions). The tests require:
//! * the bound to hold against the closed-form volume, where one is known (this checks the
//!   script, and volumes.json's analytic figures, independently of csgkit);
//! * csgkit's `volume` to agree with manifold3d's within that bound plus csgkit's own error
//!   estimate;
//! * manifold3d's status to be NoError and its genus and shell count to be the ones the geometry
//!   has (a torus genus 1; two disjoint spheres two shells, genus −1 in manifold3d's 1 − χ/2).
//!
//! Cost: the default run must stay under a minute on two shared cores, so csgkit integrates
//! to `--tolerance 1e-3` with at most 3 M rays (about a second a model; finer tolerances cost
//! 4× per halving, and the dice at 1e-5 takes minutes) and manifold3d aims at a 1e-4 bound
//! with at most 512 segments and 6·10⁵ triangles (the bound reached, 1e-4 to a few 1e-3
//! relative, is printed). The comparison therefore checks csgkit to about 1e-3 here; the
//! `#[ignore]`d test (run by `tests/reference/run-slow`) repeats it at 1e-5 with
//! manifold3d's default caps. `models/grid10k.scad` is listed as not checked, with the reason.

#[path = "reference/harness.rs"]
mod harness;

use harness::{Caps, exact_volume, f, i, manifold_reference, repo};
use std::collections::BTreeSet;
use std::path::PathBuf;

const FAST_CAPS: Caps = Caps {
    target: 1e-4,
    max_segments: 512,
    max_triangles: 6e5,
};
const FAST_TOLERANCE: f64 = 1e-3;
const FAST_MAX_RAYS: u64 = 3_000_000;

const SLOW_CAPS: Caps = Caps {
    target: 1e-5,
    max_segments: 1024,
    max_triangles: 4e6,
};
const SLOW_TOLERANCE: f64 = 1e-5;
const SLOW_MAX_RAYS: u64 = 100_000_000;

/// Where a model lives, and what its topology must be.
struct Case {
    dir: &'static str,
    name: &'static str,
    genus: i64,
    shells: i64,
    /// Closed form, when volumes.json does not hold it.
    analytic: Option<f64>,
    /// csgkit's volume is too slow for the default run (the manifold3d checks still run).
    slow_volume: bool,
}

const MODELS: &str = "models";
const REFERENCE: &str = "fixtures/reference-models";
const EXTRA: &str = "tests/reference/models";

const fn case(dir: &'static str, name: &'static str, genus: i64, shells: i64) -> Case {
    Case {
        dir,
        name,
        genus,
        shells,
        analytic: None,
        slow_volume: false,
    }
}

/// Every model, with the genus and shells its geometry has.
const CASES: &[Case] = &[
    // Two plates with four through holes each and a through slot.
    case(MODELS, "bracket", 9, 1),
    // Cube ∩ sphere minus three crossing axis cylinders: the genus of Menger's level 1.
    case(MODELS, "csg-dice", 5, 1),
    // Pips are dimples.
    case(MODELS, "dice", 0, 1),
    // 1,000 disjoint spheres: χ = 2000.
    case(MODELS, "sphere-grid", -999, 1000),
    // Scene models. Cornell box: five wall slabs meeting only along edges (separate shells);
    // the blocks stand on the floor (one shell with it).
    case(MODELS, "cornell", -4, 5),
    // The die stands on a floor slab: the six pips of its bottom face become sealed voids.
    case(MODELS, "metal-dice", -6, 7),
    // Lens, stem, floor and the two boxes connected; the ball touches the floor at one point.
    case(MODELS, "glass-lens", -1, 2),
    // Die with a vertical hole sealed by the floor (genus 4), extrusion and cone on the floor:
    // one shell; the torus (tangent along a circle) and two balls (tangent at a point) apart.
    // χ = (2 − 8) + 0 + 2 + 2 = −2.
    case(MODELS, "showcase", 2, 4),
    case(REFERENCE, "coincident_difference", 0, 1),
    case(REFERENCE, "cone_r1_r0_h1", 0, 1),
    case(REFERENCE, "cube_sphere_intersection", 0, 1),
    case(REFERENCE, "cylinder_r1_h2", 0, 1),
    case(REFERENCE, "ellipsoid_123", 0, 1),
    // A void: outer and inner sphere, χ = 4.
    case(REFERENCE, "hollow_ball", -1, 2),
    case(REFERENCE, "linear_extrude_L", 0, 1),
    Case {
        slow_volume: true,
        ..case(REFERENCE, "menger3", MENGER3_GENUS, 1)
    },
    case(REFERENCE, "rotated_box", 0, 1),
    // Six disjoint caps: χ = 12.
    case(REFERENCE, "sphere_minus_cube", -5, 6),
    case(REFERENCE, "sphere_r1", 0, 1),
    case(REFERENCE, "steinmetz2", 0, 1),
    case(REFERENCE, "thin_wall", 0, 1),
    case(REFERENCE, "torus_R2_r05", 1, 1),
    case(REFERENCE, "union_shared_face", 0, 1),
    case(REFERENCE, "union_two_spheres", 0, 1),
    case(REFERENCE, "unit_cube", 0, 1),
    Case {
        analytic: Some(8.0 * std::f64::consts::PI / 3.0),
        ..case(EXTRA, "two_disjoint_spheres", -1, 2)
    },
    Case {
        analytic: Some(7.0 / 12.0),
        ..case(EXTRA, "twisted_frustum", 0, 1)
    },
    Case {
        analytic: Some(2.0 * std::f64::consts::PI / 3.0 * (3.0 - 0.135 * std::f64::consts::PI)),
        ..case(EXTRA, "partial_revolve", 1, 1)
    },
];

/// Models not checked here, with why (listed so that none is left out silently).
const NOT_CHECKED: &[(&str, &str)] = &[(
    "models/grid10k.scad",
    "10,000 spheres: manifold3d's rebuild ran over 20 minutes (2.7 GB) on the shared machine",
)];

/// The genus of the level-3 Menger sponge, from the Euler characteristic of its cubical complex
/// (27³ unit cells; χ = V − E + F − C of the closed cells; genus = 1 − χ for a connected solid
/// without voids). Computed, not copied: see `menger_genus_from_cells`.
const MENGER3_GENUS: i64 = 1409;

fn path(c: &Case) -> PathBuf {
    repo().join(c.dir).join(format!("{}.scad", c.name))
}

fn analytic(c: &Case) -> Option<f64> {
    if c.analytic.is_some() {
        return c.analytic;
    }
    if c.dir != REFERENCE {
        return None;
    }
    let text = std::fs::read_to_string(repo().join(REFERENCE).join("volumes.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let v = json["models"][c.name]["analytic_volume"].as_f64();
    assert!(
        v.is_some(),
        "volumes.json has no analytic_volume for {}",
        c.name
    );
    v
}

fn find(name: &str) -> &'static Case {
    CASES
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no case {name}"))
}

/// manifold3d's topology and its bound against theory, then csgkit against manifold3d.
fn check(name: &str, caps: Caps, tolerance: f64, max_rays: u64, compare_volume: bool) {
    let c = find(name);
    let model = path(c);
    let tag = format!("{name}-{}", caps.max_segments);
    let r = manifold_reference(&model, &tag, caps);
    let (mv, bound) = (f(&r, "volume"), f(&r, "volume_bound"));
    println!(
        "{name}: manifold3d {mv} ± {bound:.3e} ({:.2e} relative, {}, {} segments, {} triangles, {:.2} s)",
        bound / mv,
        r["bound_kind"],
        r["segments"],
        r["triangles"],
        f(&r, "seconds")
    );
    assert_eq!(
        r["status"], "NoError",
        "{name}: manifold3d status {}",
        r["status"]
    );
    assert_eq!(i(&r, "genus"), c.genus, "{name}: genus");
    assert_eq!(i(&r, "shells"), c.shells, "{name}: shells");
    if let Some(exact) = analytic(c) {
        let err = (mv - exact).abs();
        println!(
            "{name}: analytic {exact}, manifold3d off by {:.2e} of a bound {bound:.2e}",
            err
        );
        assert!(
            err <= bound,
            "{name}: manifold3d's volume {mv} is {err:e} from the analytic {exact}, beyond its bound {bound:e}"
        );
    }
    if !compare_volume {
        return;
    }
    let e = exact_volume(&model, tolerance, max_rays);
    let diff = (e.volume - mv).abs();
    let allowed = bound + e.error + 1e-12 * mv.abs();
    println!(
        "{name}: csgkit {} ± {:.2e} (converged {}), differs by {diff:.2e} ({:.2e} relative), allowed {allowed:.2e}",
        e.volume,
        e.error,
        e.converged,
        diff / mv
    );
    assert!(
        diff <= allowed,
        "{name}: csgkit volume {} (± {:e}) and manifold3d's {mv} (± {bound:e}) differ by {diff:e}",
        e.volume,
        e.error
    );
}

macro_rules! fast_cases {
    ($($test:ident => $name:literal),* $(,)?) => {$(
        #[test]
        fn $test() {
            let slow = find($name).slow_volume;
            check($name, FAST_CAPS, FAST_TOLERANCE, FAST_MAX_RAYS, !slow);
        }
    )*};
}

fast_cases! {
    bracket => "bracket",
    cornell => "cornell",
    metal_dice => "metal-dice",
    glass_lens => "glass-lens",
    showcase => "showcase",
    csg_dice => "csg-dice",
    // Six caps: the rims are slivers narrower than the nodes (once 1.3e-3 low, issue 3).
    sphere_minus_cube => "sphere_minus_cube",
    dice => "dice",
    sphere_grid => "sphere-grid",
    coincident_difference => "coincident_difference",
    cone => "cone_r1_r0_h1",
    cube_sphere_intersection => "cube_sphere_intersection",
    cylinder => "cylinder_r1_h2",
    ellipsoid => "ellipsoid_123",
    hollow_ball => "hollow_ball",
    linear_extrude_l => "linear_extrude_L",
    menger3 => "menger3",
    rotated_box => "rotated_box",
    sphere => "sphere_r1",
    steinmetz2 => "steinmetz2",
    thin_wall => "thin_wall",
    torus => "torus_R2_r05",
    union_shared_face => "union_shared_face",
    union_two_spheres => "union_two_spheres",
    unit_cube => "unit_cube",
    two_disjoint_spheres => "two_disjoint_spheres",
    twisted_frustum => "twisted_frustum",
    partial_revolve => "partial_revolve",
}

/// No model is left out silently: every `.scad` in the three folders is a case or listed slow.
#[test]
fn every_model_is_checked() {
    let mut missing = BTreeSet::new();
    for dir in [MODELS, REFERENCE, EXTRA] {
        for entry in std::fs::read_dir(repo().join(dir)).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "scad") {
                let stem = p.file_stem().unwrap().to_string_lossy().to_string();
                let rel = format!("{dir}/{stem}.scad");
                let known = CASES.iter().any(|c| c.dir == dir && c.name == stem)
                    || NOT_CHECKED.iter().any(|(m, _)| *m == rel);
                if !known {
                    missing.insert(rel);
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "models without a manifold3d check (add them to CASES in tests/manifold_reference.rs): {missing:?}"
    );
    let distinct: BTreeSet<_> = CASES.iter().map(|c| (c.dir, c.name)).collect();
    assert_eq!(distinct.len(), CASES.len(), "a case is listed twice");
}

/// The genus of the Menger sponge used above, from its cubes alone (no mesh, no manifold3d).
#[test]
fn menger_genus_from_cells() {
    let n = 27usize;
    let solid = |x: usize, y: usize, z: usize| {
        // A cell is removed when, at some level, two of its base-3 digits are 1.
        let (mut a, mut b, mut c) = (x, y, z);
        for _ in 0..3 {
            let ones = [a % 3, b % 3, c % 3].iter().filter(|&&d| d == 1).count();
            if ones >= 2 {
                return false;
            }
            (a, b, c) = (a / 3, b / 3, c / 3);
        }
        true
    };
    // χ of a cubical complex: count the closed cells of every dimension that touch a solid cube.
    // A k-cell is indexed by a point of the doubled lattice with k odd coordinates.
    let mut chi = 0i64;
    let m = 2 * n + 1;
    for x in 0..m {
        for y in 0..m {
            for z in 0..m {
                let odd = [x, y, z].iter().filter(|&&c| c % 2 == 1).count();
                // The cubes around this cell: along each even coordinate either side.
                let range = |c: usize| {
                    if c % 2 == 1 {
                        vec![c / 2]
                    } else {
                        [c / 2, (c / 2).wrapping_sub(1)]
                            .into_iter()
                            .filter(|&k| k < n)
                            .collect()
                    }
                };
                let touches = range(x).iter().any(|&i| {
                    range(y)
                        .iter()
                        .any(|&j| range(z).iter().any(|&k| solid(i, j, k)))
                });
                if touches {
                    chi += if odd % 2 == 0 { 1 } else { -1 };
                }
            }
        }
    }
    assert_eq!(1 - chi, MENGER3_GENUS, "Euler characteristic {chi}");
}

/// The same comparison at csgkit's default-class accuracy (1e-5) and manifold3d's default caps.
#[test]
#[ignore = "minutes of CPU; run by tests/reference/run-slow"]
fn all_models_at_1e5() {
    for c in CASES {
        check(c.name, SLOW_CAPS, SLOW_TOLERANCE, SLOW_MAX_RAYS, true);
    }
}
