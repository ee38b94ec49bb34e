//! White furnace: inside a closed diffuse enclosure of albedo ρ whose walls emit a uniform
//! radiance Lₑ, the radiance everywhere is Lₑ / (1 − ρ) (the Neumann series
//! Lₑ Σ ρᵏ). The path tracer must converge to it in every pixel.
//!
//! Sample count from the variance: with cosine sampling every bounce multiplies the
//! throughput by exactly ρ, so the first six emission terms are exact and the only noise
//! is Russian roulette's tail T (it survives the sixth vertex with probability ρ⁶ and
//! then each further one with probability ρ, adding Lₑ per vertex). For ρ = 1/2:
//! E[T²] = ρ⁶(1+ρ)/(1−ρ)² = 0.094 Lₑ², E[T] = ρ⁶/(1−ρ) = 0.031 Lₑ, so σ = 0.30 Lₑ, 15 % of
//! the answer 2 Lₑ per sample. At 4096 samples per pixel the standard error is 0.24 %, so
//! 1 % is 4.2σ for each of the 36 pixels (and the 36-pixel mean is within 0.2 %, 5σ).

mod render_common;

use csgkit::render::integrator::path::PathTracer;
use csgkit::render::{Budget, CameraRays, ObjectTrees, World, render};
use csgkit::scene::Material;
use glam::DVec3;
use render_common::*;

#[test]
fn white_furnace_converges_to_le_over_one_minus_rho() {
    let (rho, le) = (0.5, 1.0);
    // A hollow sphere; the camera sits inside the cavity.
    let tree = lowered("difference() { sphere(2, $fn = 16); sphere(1, $fn = 16); }");
    let sc = scene(
        &tree,
        |_| Material::Emissive {
            radiance: DVec3::splat(le),
            albedo: DVec3::splat(rho),
        },
        vec![],
        None,
    );
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    let cam = camera([0.0, 0.0, 0.3], [1.0, 0.2, 0.0], [0.0, 0.0, 1.0], 90.0);
    let rays = CameraRays::new(&cam, 6, 6).unwrap();
    let out = render(
        &world,
        &rays,
        &PathTracer { max_depth: 1000 },
        &Budget {
            spp: 4096,
            time_limit: None,
            seed: 11,
        },
        &|_, _| {},
    );
    let want = le / (1.0 - rho);
    let mut mean = 0.0;
    for y in 0..6 {
        for x in 0..6 {
            let p = out.film.pixel(x, y);
            for c in [p.x, p.y, p.z] {
                assert!(
                    (c - want).abs() < 0.01 * want,
                    "pixel ({x},{y}): {c} vs {want}"
                );
            }
            mean += p.x / 36.0;
        }
    }
    assert!((mean - want).abs() < 0.002 * want, "mean {mean} vs {want}");
    assert_eq!(out.film.spp, 4096);
}
