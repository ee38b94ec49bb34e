//! Photoreal previews of the exact solid: camera rays, exact closest hits from `trace`,
//! shading by an integrator, a linear float film.
//!
//! The parts: [`camera`] (pinhole and thin lens, a framing default), [`sampler`]
//! (deterministic per-sample streams), [`optics`] (exact Fresnel, Snell, Beer, GGX),
//! [`bsdf`] (opaque materials), [`lights`] (scene lights in render units, sampling, the
//! default studio rig), [`solid_lights`] (emissive solids sampled as lights),
//! [`environment`] (the sky rays leaving the scene see), [`world`] (hits, shadow rays,
//! visibility of solid-light samples, media for nested and touching glass),
//! [`integrator`] (the `Integrator` trait; `whitted`, `path`, `debug`), [`film`] and
//! [`engine`] (progressive tiles in parallel). [`prepare`] turns a tree and a scene into
//! what [`engine::render`] needs.
//!
//! Sources: Whitted, "An Improved Illumination Model for Shaded Display" (1980); Veach,
//! "Robust Monte Carlo Methods for Light Transport Simulation" (1997) for next-event
//! estimation and multiple importance sampling; Pharr, Jakob & Humphreys, *Physically Based
//! Rendering* (4th ed.) for sampling and the dielectric Fresnel equations.
//!
//! Knows the lowered tree, `trace` and `scene`; knows nothing of the language or of file
//! formats (images are written by `io`).

pub mod bsdf;
pub mod camera;
pub mod engine;
pub mod environment;
pub mod film;
pub mod integrator;
pub mod light_choice;
pub mod lights;
pub mod optics;
pub mod sampler;
pub mod solid_lights;
pub mod world;

pub use camera::{CameraRays, framing_camera};
pub use engine::{Budget, RenderOutput, render};
pub use film::Film;
pub use integrator::{Integrator, RayStats};
pub use world::{ObjectTrees, World, WorldError};

use crate::csg::lowered::LoweredTree;
use crate::scene::{Camera, Scene};

/// The camera to use: the scene's, or one framing the model's bounding box.
pub fn scene_camera(tree: &LoweredTree, scene: &Scene, width: u32, height: u32) -> Camera {
    match &scene.camera {
        Some(c) => c.clone(),
        None => framing_camera(
            &tree.bbox().unwrap_or(crate::csg::bounds::Aabb3::EMPTY),
            width,
            height,
        ),
    }
}
