//! The environment light `light(type = "environment", ...)`: how it is written and
//! checked, that OpenSCAD ignores it, and a render against theory.
//!
//! Theory: a convex object sees only the sky, so a white Lambertian sphere of albedo ρ
//! under a uniform sky of radiance L reflects exactly ρ L toward every direction, and
//! rays that miss it see L. The path tracer samples the sky by cosine-weighted
//! directions, the same density as its Lambertian BSDF sampling: both MIS weights are
//! 1/2 and each strategy's estimate is ρ L exactly, so every sample is ρ L up to rounding
//! (asserted to 10⁻⁹, far inside the 1 % asked; any error in the densities or weights
//! breaks that). Whitted's cosine-stratified sky samples are exact for the same reason.

mod common;
mod render_common;

use csgkit::csg::lower;
use csgkit::lang::{LoadOptions, load_source};
use csgkit::render::integrator::Integrator;
use csgkit::render::integrator::path::PathTracer;
use csgkit::render::integrator::whitted::Whitted;
use csgkit::render::{Budget, CameraRays, ObjectTrees, World, render};
use csgkit::scene::{Emission, Light, LightShape, resolve};
use glam::DVec3;
use render_common::*;
use std::path::Path;
use std::process::Command;

fn load_scene(src: &str) -> Result<Vec<Light>, (String, String, Option<String>)> {
    let model = load_source(
        Path::new("sky.scad"),
        src.to_string(),
        &LoadOptions::default(),
    );
    assert!(!model.failed, "{:?}", model.messages);
    let lowered = lower(&model.tree).unwrap();
    resolve(&model.tree, &lowered)
        .map(|s| s.lights)
        .map_err(|e| {
            let (_, line, col) = model.sources.locate(e.span);
            (e.message, format!("{line}:{col}"), e.help)
        })
}

#[test]
fn environment_lights_resolve_to_their_values() {
    let lights = load_scene(
        "sphere(1);\nlight(type = \"environment\", color = [1, 0.5, 0.25], radiance = 2);\n\
         light(type = \"environment\", radiance = [1, 2, 3], zenith = [0.2, 0.4, 1], \
         horizon = [1, 1, 1]);\n",
    )
    .unwrap();
    assert_eq!(
        lights,
        vec![
            Light {
                shape: LightShape::Environment { gradient: None },
                color: DVec3::new(1.0, 0.5, 0.25),
                emission: Emission::Radiance(2.0),
            },
            Light {
                shape: LightShape::Environment {
                    gradient: Some((DVec3::new(0.2, 0.4, 1.0), DVec3::ONE)),
                },
                color: DVec3::new(1.0, 2.0, 3.0),
                emission: Emission::Radiance(1.0),
            },
        ]
    );
}

#[test]
fn bad_environment_parameters_are_errors_at_their_place() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "sphere(1);\nlight(type = \"environment\", power = 10);\n",
            "an environment light surrounds the scene, so it has no finite `power`",
            "2:29",
        ),
        (
            "sphere(1);\nlight(type = \"environment\", color = [1, 1, 1]);\n",
            "light(type = \"environment\") needs `radiance`",
            "2:1",
        ),
        (
            "sphere(1);\nlight(type = \"environment\", radiance = -1);\n",
            "`radiance` of light(type = \"environment\") must be a radiance ≥ 0 (a number or \
             [r, g, b]), got -1",
            "2:29",
        ),
        (
            "sphere(1);\nlight(type = \"environment\", radiance = 1,\n      zenith = [1, 1, 1]);\n",
            "light(type = \"environment\") has `zenith` without `horizon`",
            "3:7",
        ),
        (
            "sphere(1);\nlight(type = \"environment\", radiance = 1, zenith = [1, 1, 1], \
             horizon = [-1, 0, 0]);\n",
            "`horizon` of light(type = \"environment\") must be a colour [r, g, b] of numbers \
             ≥ 0, got [-1, 0, 0]",
            "2:63",
        ),
        (
            "sphere(1);\nlight(type = \"environment\", radiance = 1, center = [0, 0, 0]);\n",
            "light(type = \"environment\") has no argument `center`",
            "2:43",
        ),
    ];
    for (src, message, at) in cases {
        let (m, a, help) = load_scene(src).expect_err(src);
        assert_eq!((m.as_str(), a.as_str()), (*message, *at), "{src}");
        assert!(
            help.is_some() || message.contains("must be"),
            "{src}: no help"
        );
    }
}

#[test]
fn openscad_ignores_the_environment_light() {
    // OpenSCAD exports the same tree with and without the statement (it warns about an
    // unknown module and makes no geometry).
    let dir = common::scratch_dir("environment-openscad");
    let body = "difference() { cube(2, center = true); sphere(1.3); }\n";
    let sky = "light(type = \"environment\", radiance = 1.5, zenith = [0.3, 0.5, 1], \
               horizon = [1, 1, 1]);\n";
    let mut csg = Vec::new();
    for (name, text) in [
        ("with.scad", format!("{sky}{body}")),
        ("without.scad", body.into()),
    ] {
        std::fs::write(dir.join(name), text).unwrap();
        let out = dir.join(format!("{name}.csg"));
        let run = Command::new("openscad")
            .arg("-o")
            .arg(&out)
            .arg(name)
            .current_dir(&dir)
            .env_remove("OPENSCADPATH")
            .env_remove("DISPLAY")
            .output()
            .expect("this test needs `openscad` on the PATH (apt-get install -y openscad)");
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        csg.push(std::fs::read_to_string(out).unwrap());
    }
    assert!(csg[1].contains("difference"), "{}", csg[1]);
    common::csg_compare::compare_csg_text(&csg[1], &csg[0]).unwrap();
}

/// The sphere's pixels (every ray through the pixel hits it: the pixel's rays lie within
/// the largest corner angle of its centre ray, and the sphere's image is the cone of
/// half-angle asin(r/d)) and the background pixels (every ray misses it).
fn classify(rays: &CameraRays, eye: DVec3, r: f64) -> Vec<Option<bool>> {
    let (w, h) = (rays.width(), rays.height());
    let half = (r / eye.length()).asin();
    let to_c = (-eye).normalize();
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x as f64, y as f64);
            let c = rays.ray(px + 0.5, py + 0.5, 0.5, 0.5).dir;
            let spread = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                .iter()
                .map(|(dx, dy)| c.angle_between(rays.ray(px + dx, py + dy, 0.5, 0.5).dir))
                .fold(0.0, f64::max);
            let a = c.angle_between(to_c);
            out.push(if a + spread < half - 1e-9 {
                Some(true)
            } else if a - spread > half + 1e-9 {
                Some(false)
            } else {
                None
            });
        }
    }
    out
}

#[test]
fn a_white_sphere_under_a_uniform_sky_reflects_rho_l_everywhere() {
    let (rho, l) = (0.7, 2.5);
    let tree = lowered("sphere(1);");
    let sky = Light {
        shape: LightShape::Environment { gradient: None },
        color: DVec3::ONE,
        emission: Emission::Radiance(l),
    };
    let eye = DVec3::new(1.0, -4.0, 1.5);
    let sc = scene(
        &tree,
        |_| diffuse(rho),
        vec![sky],
        Some(camera(eye.into(), [0.0; 3], [0.0, 0.0, 1.0], 40.0)),
    );
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    let (w, h) = (24, 18);
    let rays = CameraRays::new(sc.camera.as_ref().unwrap(), w, h).unwrap();
    let kinds = classify(&rays, eye, 1.0);
    let on = kinds.iter().filter(|k| **k == Some(true)).count();
    let off = kinds.iter().filter(|k| **k == Some(false)).count();
    assert!(on > 50 && off > 200, "{on} sphere pixels, {off} background");
    let path = PathTracer { max_depth: 8 };
    let whitted = Whitted {
        max_depth: 4,
        light_samples: 3,
    };
    for integrator in [&path as &dyn Integrator, &whitted] {
        let out = render(
            &world,
            &rays,
            integrator,
            &Budget {
                spp: 16,
                time_limit: None,
                seed: 9,
            },
            &|_, _| {},
        );
        for (i, k) in kinds.iter().enumerate() {
            let p = out.film.pixel(i as u32 % w, i as u32 / w);
            let want = match k {
                Some(true) => rho * l,
                Some(false) => l,
                None => continue,
            };
            for c in [p.x, p.y, p.z] {
                assert!(
                    (c - want).abs() <= 1e-9 * want,
                    "{}: pixel {i} ({k:?}): {c} vs {want}",
                    integrator.name()
                );
            }
        }
    }
}

#[test]
fn a_gradient_sky_is_seen_by_escaping_rays() {
    // No geometry in the way: a camera ray's radiance is the sky's along it, exactly.
    let tree = lowered("translate([0, 0, -50]) sphere(0.1);");
    let sky = Light {
        shape: LightShape::Environment {
            gradient: Some((DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 1.0, 0.0))),
        },
        color: DVec3::ONE,
        emission: Emission::Radiance(2.0),
    };
    let sc = scene(
        &tree,
        |_| diffuse(0.5),
        vec![sky],
        Some(camera([0.0; 3], [0.0, 1.0, 0.5], [0.0, 0.0, 1.0], 60.0)),
    );
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    let rays = CameraRays::new(sc.camera.as_ref().unwrap(), 8, 8).unwrap();
    let out = render(
        &world,
        &rays,
        &PathTracer { max_depth: 4 },
        &Budget {
            spp: 1,
            time_limit: None,
            seed: 1,
        },
        &|_, _| {},
    );
    // One sample per pixel: its ray is jittered in the pixel, so compare against the sky
    // over the pixel's range of heights (the blue channel is 2·z, red and green 2·(1 − z)).
    for y in 0..8 {
        for x in 0..8 {
            let p = out.film.pixel(x, y);
            let zs: Vec<f64> = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                .iter()
                .map(|(dx, dy)| rays.ray(x as f64 + dx, y as f64 + dy, 0.5, 0.5).dir.z)
                .collect();
            let (lo, hi) = zs
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), z| (a.min(*z), b.max(*z)));
            let (lo, hi) = (lo.max(0.0), hi.max(0.0));
            assert!(
                p.z >= 2.0 * lo - 1e-12 && p.z <= 2.0 * hi + 1e-12,
                "({x},{y}) {p}"
            );
            assert!(
                (p.x - (2.0 - p.z)).abs() < 1e-12 && p.x == p.y,
                "({x},{y}) {p}"
            );
        }
    }
}
