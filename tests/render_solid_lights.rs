//! Emissive solids as sampled lights (next-event estimation with MIS), against theory.
//!
//! The scenes: a white Lambertian floor (albedo ρ, top face z = 0) and one black emissive
//! solid of radiance L above the origin. The camera looks at the origin from the side with
//! a field of view so narrow (0.02°) that every pixel sees the floor within 3·10⁻³ of the
//! origin, where the irradiance differs from its value at the origin by < 10⁻⁵ relative.
//! The emitter is black and the floor flat, so nothing but direct light reaches the floor:
//! each pixel's expected radiance is exactly ρ E / π, E the irradiance at the origin:
//! * sphere of radius r at height d (fully above the horizon): E = π L (r/d)²;
//! * square of side a at height h, centred above (the bottom face of a cube): four corner
//!   form factors, E = 4 L X/√(1+X²) · atan(X/√(1+X²)), X = a / 2h;
//! * disk of radius R at height h facing down (the bottom cap of a cylinder):
//!   E = π L R² / (h² + R²).
//!
//! The pixels are independent estimates of the same value, so the spread of the pixel
//! means gives the per-sample variance σ² and the standard error of the image mean
//! σ / √(pixels · spp): the tolerances below are multiples of it, computed, not guessed.

mod render_common;

use csgkit::csg::lowered::LoweredTree;
use csgkit::render::integrator::Integrator;
use csgkit::render::integrator::path::PathTracer;
use csgkit::render::integrator::whitted::Whitted;
use csgkit::render::{Budget, CameraRays, ObjectTrees, World, render};
use csgkit::scene::{Material, Scene};
use glam::DVec3;
use render_common::*;
use std::f64::consts::PI;

const RHO: f64 = 0.8;
const L: f64 = 16.0;
/// Image side in pixels.
const SIDE: u32 = 16;

/// Mean over the image, standard error of that mean, per-sample variance, and rays cast.
struct Estimate {
    mean: f64,
    se: f64,
    variance: f64,
    rays: u64,
}

/// Renders the floor under `emitter` (OpenSCAD source of the emissive solid) with the
/// path tracer (or `whitted`), with or without sampling the emissive solid.
/// The floor (leaf 0, albedo ρ) and the emissive solids of `emitter` (radiance L, black),
/// seen by the narrow camera of the module docs.
fn floor_scene(emitter: &str) -> (LoweredTree, Scene) {
    let src = format!("translate([0, 0, -0.5]) cube([40, 40, 1], center = true);\n{emitter}");
    let tree = lowered(&src);
    let sc = scene(
        &tree,
        |leaf| {
            if leaf == 0 {
                diffuse(RHO)
            } else {
                Material::Emissive {
                    radiance: DVec3::splat(L),
                    albedo: DVec3::ZERO,
                }
            }
        },
        vec![],
        Some(camera([6.0, 1.0, 3.0], [0.0; 3], [0.0, 0.0, 1.0], 0.02)),
    );
    (tree, sc)
}

fn measure(emitter: &str, sample_solids: bool, spp: u32, integrator: &dyn Integrator) -> Estimate {
    let (tree, sc) = floor_scene(emitter);
    let objects = ObjectTrees::split(&tree);
    let mut world = World::new(&tree, &objects, &sc).unwrap();
    if !sample_solids {
        world = world.without_solid_light_sampling();
    }
    assert_eq!(
        world.solid_lights.lights.is_empty(),
        !sample_solids,
        "{emitter}"
    );
    let rays = CameraRays::new(sc.camera.as_ref().unwrap(), SIDE, SIDE).unwrap();
    let out = render(
        &world,
        &rays,
        integrator,
        &Budget {
            spp,
            time_limit: None,
            seed: 3,
        },
        &|_, _| {},
    );
    let px: Vec<f64> = (0..SIDE * SIDE)
        .map(|i| out.film.pixel(i % SIDE, i / SIDE).x)
        .collect();
    let n = px.len() as f64;
    let mean = px.iter().sum::<f64>() / n;
    let var_of_pixel_means = px.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Estimate {
        mean,
        se: (var_of_pixel_means / n).sqrt(),
        variance: var_of_pixel_means * spp as f64,
        rays: out.stats.rays,
    }
}

const PATH: PathTracer = PathTracer { max_depth: 8 };

fn sphere_radiance(r: f64, d: f64) -> f64 {
    RHO * (PI * L * (r / d).powi(2)) / PI
}

#[test]
fn a_sampled_emissive_sphere_gives_its_exact_irradiance() {
    // 256 pixels × 256 spp. Per sample the light estimate varies only with cos θ over the
    // 7.2° cone and the MIS split: σ/mean is measured below 1 %, so the image mean's
    // standard error is < 0.01 % and 1 % is a wide margin — the test is of bias.
    let want = sphere_radiance(0.5, 4.0);
    let e = measure("translate([0, 0, 4]) sphere(0.5);", true, 256, &PATH);
    eprintln!(
        "sphere NEE: {} vs {want} (se {}, σ/mean {})",
        e.mean,
        e.se,
        e.variance.sqrt() / e.mean
    );
    assert!((e.mean - want).abs() < 0.01 * want, "{} vs {want}", e.mean);
    assert!((e.mean - want).abs() < 5.0 * e.se + 1e-4 * want);
    // Whitted samples it too (4×4 strata per shading point).
    let w = Whitted {
        max_depth: 4,
        light_samples: 4,
    };
    let e = measure("translate([0, 0, 4]) sphere(0.5);", true, 16, &w);
    assert!(
        (e.mean - want).abs() < 0.01 * want,
        "whitted {} vs {want}",
        e.mean
    );
}

#[test]
fn nee_and_hit_only_agree_and_nee_has_far_less_variance() {
    // Hit-only: a sample is ρL when the cosine-sampled bounce hits the sphere (probability
    // (r/d)² = 1/64), else 0: σ/mean = √63 ≈ 7.9 per sample, so 256 px × 2048 spp give a
    // standard error of 1.1 %. The two means must agree within 4 combined standard errors
    // (no bias from MIS), and the variance ratio is asserted > 2 (theory: ≫ 100).
    let src = "translate([0, 0, 4]) sphere(0.5);";
    let want = sphere_radiance(0.5, 4.0);
    let nee = measure(src, true, 2048, &PATH);
    let hit = measure(src, false, 2048, &PATH);
    let combined = (nee.se.powi(2) + hit.se.powi(2)).sqrt();
    let ratio = hit.variance / nee.variance;
    eprintln!(
        "NEE {} ± {} ({} rays), hit-only {} ± {} ({} rays), variance ratio {ratio}",
        nee.mean, nee.se, nee.rays, hit.mean, hit.se, hit.rays
    );
    assert!(
        (nee.mean - hit.mean).abs() < 4.0 * combined,
        "NEE {} vs hit-only {} (combined se {combined})",
        nee.mean,
        hit.mean
    );
    assert!(
        (hit.mean - want).abs() < 4.0 * hit.se,
        "hit-only {} vs {want}",
        hit.mean
    );
    assert!((hit.variance.sqrt() / hit.mean - 63f64.sqrt()).abs() < 0.1 * 63f64.sqrt());
    assert!(ratio > 2.0, "variance ratio {ratio}");
}

#[test]
fn sampled_emissive_box_cylinder_and_polyhedron_give_their_exact_irradiance() {
    // Area sampling over the faces that can face the floor point: for the box and the
    // polyhedron only the bottom face (nothing to reject, σ/mean ≈ 1 %), for the cylinder
    // its bottom cap and its curved side (rejected by the visibility test, σ/mean ≈ 2).
    // 256 px × 1024 spp put the standard errors near 0.003 % and 0.4 %; 1 % is asserted
    // along with 5 se.
    let x: f64 = 0.5 / 3.5;
    let s1 = (1.0 + x * x).sqrt();
    let box_want = RHO * 4.0 * L * x / s1 * (x / s1).atan() / PI;
    let (rr, h) = (0.6, 3.0);
    let disk_want = RHO * (PI * L * rr * rr / (h * h + rr * rr)) / PI;
    for (src, want) in [
        ("translate([0, 0, 4]) cube(1, center = true);", box_want),
        // Rotated and mirrored: the sampler works through the leaf's transform.
        (
            "translate([0.0, 0, 4]) rotate([0, 0, 30]) mirror([1, 0, 0]) cube(1, center = true);",
            box_want,
        ),
        (
            "translate([0, 0, 3]) cylinder(h = 2, r1 = 0.6, r2 = 0.2);",
            disk_want,
        ),
        // The same cube as a polyhedron (OpenSCAD's documented example), by its triangles.
        (
            "translate([-0.5, -0.5, 3.5]) polyhedron(points = [[0, 0, 0], [1, 0, 0], \
             [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], \
             faces = [[0, 1, 2, 3], [4, 5, 1, 0], [7, 6, 5, 4], [5, 6, 2, 1], [6, 7, 3, 2], \
             [7, 4, 0, 3]]);",
            box_want,
        ),
    ] {
        let e = measure(src, true, 1024, &PATH);
        eprintln!("{src}: {} vs {want} (se {})", e.mean, e.se);
        assert!(
            (e.mean - want).abs() < 0.01 * want,
            "{src}: {} vs {want}",
            e.mean
        );
        assert!(
            (e.mean - want).abs() < 5.0 * e.se,
            "{src}: {} vs {want}",
            e.mean
        );
    }
}

#[test]
fn partly_hidden_and_stretched_emitters_stay_unbiased() {
    // A sphere with a hole drilled through it (its samples inside the hole are rejected;
    // the hole's walls are an emissive subtracted cylinder, seen from inside), a box with
    // a cavity open toward the floor (the cavity's walls and ceiling are faces of a
    // subtracted box: sampled only if the subtracted side is handled right, else MIS
    // would undercount them), and an ellipsoid (a sphere under a non-uniform scale: area
    // sampling through the Jacobian). NEE and hit-only must agree within 4 combined
    // standard errors (256 px × 2048 spp).
    for src in [
        "translate([0, 0, 4]) difference() { cube([2, 2, 1], center = true); \
         translate([0, 0, -0.3]) cube([1.2, 1.2, 1], center = true); }",
        "translate([0, 0, 4]) rotate([20, 0, 0]) difference() { sphere(0.8); \
         cylinder(h = 3, r = 0.35, center = true); }",
        "translate([0, 0, 4]) scale([1.5, 0.5, 0.7]) sphere(0.8);",
    ] {
        let nee = measure(src, true, 2048, &PATH);
        let hit = measure(src, false, 2048, &PATH);
        let combined = (nee.se.powi(2) + hit.se.powi(2)).sqrt();
        eprintln!(
            "{src}: NEE {} ± {}, hit-only {} ± {}, variance ratio {}",
            nee.mean,
            nee.se,
            hit.mean,
            hit.se,
            hit.variance / nee.variance
        );
        assert!(
            (nee.mean - hit.mean).abs() < 4.0 * combined,
            "{src}: NEE {} vs hit-only {} (combined se {combined})",
            nee.mean,
            hit.mean
        );
        assert!(hit.variance > 2.0 * nee.variance, "{src}");
    }
}

#[test]
fn solid_lights_and_the_sky_keep_the_image_independent_of_threads() {
    // As `tests/render_determinism.rs`, with every new light: the light choice and the
    // samples come from each pixel sample's own stream.
    let src = "translate([0, 0, -0.5]) cube([20, 20, 1], center = true);\n\
               translate([0, 0, 2]) sphere(0.7);\n\
               translate([2, 1, 1]) difference() { cube(1.5, center = true); sphere(0.9); }\n\
               translate([-2, 1, 0]) cylinder(h = 2, r = 0.5);";
    let tree = lowered(src);
    let sky = csgkit::scene::Light {
        shape: csgkit::scene::LightShape::Environment {
            gradient: Some((DVec3::new(0.3, 0.5, 1.0), DVec3::ONE)),
        },
        color: DVec3::ONE,
        emission: csgkit::scene::Emission::Radiance(0.5),
    };
    let sc = scene(
        &tree,
        |leaf| match leaf {
            0 => diffuse(0.7),
            1..=3 => Material::Emissive {
                radiance: DVec3::new(6.0, 4.0, 2.0),
                albedo: DVec3::splat(0.5),
            },
            _ => diffuse(0.5),
        },
        vec![sky],
        Some(camera(
            [6.0, -8.0, 5.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            40.0,
        )),
    );
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    assert_eq!(
        world.solid_lights.lights.len(),
        3,
        "sphere, cube and its hole"
    );
    let rays = CameraRays::new(sc.camera.as_ref().unwrap(), 32, 24).unwrap();
    let whitted = Whitted {
        max_depth: 4,
        light_samples: 2,
    };
    let image = |threads: usize, integrator: &dyn Integrator, seed: u64| {
        let rgb = render_on_threads(threads, &world, &rays, integrator, 4, seed);
        rgb.iter().map(|x| x.to_bits()).collect::<Vec<u32>>()
    };
    for integrator in [&PATH as &dyn Integrator, &whitted] {
        let a = image(1, integrator, 5);
        assert_eq!(a, image(2, integrator, 5), "{}", integrator.name());
        assert_ne!(a, image(2, integrator, 6), "{}", integrator.name());
    }
}

/// Two emissive spheres whose powers differ 9× (radii 0.5 and 1.5): next-event estimation
/// chooses them in proportion to power (`light_choice`) and the image is still exact:
/// E = Σ π L (r/d)² cos θ over spheres fully above the horizon.
#[test]
fn lights_are_chosen_by_power_and_the_estimate_stays_exact() {
    let two = "translate([0, 0, 4]) sphere(0.5); translate([3, 0, 4]) sphere(1.5);";
    let (tree, sc) = floor_scene(two);
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    let choice = &world.light_choice;
    assert_eq!(choice.len(), 2);
    let ratio = choice.probability(1) / choice.probability(0);
    assert!(
        (ratio - 9.0).abs() < 1e-9,
        "probabilities {ratio}:1, want 9:1 (area ratio)"
    );
    let want = RHO * (PI * L * ((0.5f64 / 4.0).powi(2) + (1.5f64 / 5.0).powi(2) * 0.8)) / PI;
    let e = measure(two, true, 256, &PATH);
    eprintln!("two spheres: {} vs {want} (se {})", e.mean, e.se);
    assert!(
        (e.mean - want).abs() < 5.0 * e.se + 1e-4 * want,
        "{} vs {want}",
        e.mean
    );
    assert!((e.mean - want).abs() < 0.01 * want);
}
