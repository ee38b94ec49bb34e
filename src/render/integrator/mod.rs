//! The integrator interface: radiance arriving at the camera along one camera ray. Later
//! integrators (radiosity, photon mapping) implement the same trait and plug into the
//! same progressive tile loop ([`super::engine`]).
//!
//! * [`whitted`]: direct light with shadow rays, stratified area-light samples, recursive
//!   mirror and glass (Whitted 1980, with Cook's area-light sampling).
//! * [`path`]: unbiased path tracing with next-event estimation and multiple importance
//!   sampling (Veach 1997, ch. 9), Russian roulette.
//! * [`debug`]: normals, depth and primitive ids, and an ASCII rendering for tests.

use glam::DVec3;

use crate::trace::Ray;

use super::sampler::Sampler;
use super::world::World;

pub mod debug;
pub mod path;
pub mod whitted;

/// Counts of work done, summed over tiles.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RayStats {
    /// Rays cast against the scene (camera, bounce and shadow rays).
    pub rays: u64,
}

/// Computes the radiance along camera rays. Implementations must be deterministic given
/// the sampler (the image must not depend on threads).
pub trait Integrator: Sync {
    /// The mode's name, as `--mode` spells it.
    fn name(&self) -> &'static str;
    /// Radiance (linear RGB) arriving at the camera along `ray` (unit direction).
    fn radiance(
        &self,
        world: &World,
        ray: Ray,
        sampler: &mut Sampler,
        stats: &mut RayStats,
    ) -> DVec3;
    /// Samples per pixel beyond which more change nothing (1 for the deterministic debug
    /// views), `None` for no limit.
    fn converged_spp(&self) -> Option<u32> {
        None
    }
}

/// Veach's power heuristic (β = 2) for two strategies.
#[inline]
pub fn power_heuristic(pdf_a: f64, pdf_b: f64) -> f64 {
    let (a, b) = (pdf_a * pdf_a, pdf_b * pdf_b);
    if a + b == 0.0 { 0.0 } else { a / (a + b) }
}
