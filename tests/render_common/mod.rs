//! Shared helpers of the `render_*` integration tests: models from OpenSCAD source with
//! materials given per leaf, and cameras.
#![allow(dead_code)]

use csgkit::csg::lowered::LoweredTree;
use csgkit::render::integrator::Integrator;
use csgkit::render::{Budget, CameraRays, World, render};
use csgkit::scene::{Camera, Light, Material, Scene};
use glam::DVec3;

#[path = "../trace_common/mod.rs"]
mod trace_common;

/// Evaluates and lowers OpenSCAD source; panics on errors.
#[allow(unused_imports)] // not every render test lowers source
pub use trace_common::lowered;

/// A scene with one material per leaf (by leaf index) and the given lights.
pub fn scene(
    tree: &LoweredTree,
    material: impl Fn(usize) -> Material,
    lights: Vec<Light>,
    camera: Option<Camera>,
) -> Scene {
    Scene {
        materials: (0..tree.leaves.len()).map(material).collect(),
        lights,
        camera,
        default_lights: false,
    }
}

pub fn diffuse(v: f64) -> Material {
    Material::Diffuse {
        albedo: DVec3::splat(v),
    }
}

pub fn glass(ior: f64) -> Material {
    Material::Glass {
        ior,
        absorption: DVec3::ONE,
        absorption_distance: 1.0,
    }
}

pub fn camera(eye: [f64; 3], center: [f64; 3], up: [f64; 3], fov: f64) -> Camera {
    Camera {
        eye: DVec3::from(eye),
        center: DVec3::from(center),
        up: DVec3::from(up),
        fov,
        aperture: 0.0,
        focus_distance: None,
    }
}

/// Renders `spp` samples per pixel with `seed` on a pool of `threads` threads; the film as
/// linear RGB (for the tests that the bytes do not depend on the thread count).
pub fn render_on_threads(
    threads: usize,
    world: &World<'_>,
    rays: &CameraRays,
    integrator: &dyn Integrator,
    spp: u32,
    seed: u64,
) -> Vec<f32> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let budget = Budget {
        spp,
        time_limit: None,
        seed,
    };
    let out = pool.install(|| render(world, rays, integrator, &budget, &|_, _| {}));
    out.film.to_rgb_f32()
}
