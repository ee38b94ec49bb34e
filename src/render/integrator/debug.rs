//! Debug views of the exact surface: normals, depth and primitive ids, one ray per pixel
//! centre, and [`ascii`] for golden images in tests (hit masks and ids as characters).
//! Knows nothing of materials or lights.

use glam::DVec3;

use crate::trace::Ray;

use super::super::camera::CameraRays;
use super::super::sampler::{Sampler, mix64};
use super::super::world::World;
use super::{Integrator, RayStats};

/// What the debug view shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DebugView {
    /// Outward unit normal as colour `(n + 1) / 2`.
    Normals,
    /// `1 / (1 + t / scale)`, grey; 0 for a miss.
    Depth,
    /// A colour per leaf (hash of its id); black for a miss.
    Ids,
}

/// The debug integrator.
#[derive(Debug, Clone, Copy)]
pub struct Debug {
    pub view: DebugView,
}

impl Integrator for Debug {
    fn name(&self) -> &'static str {
        "debug"
    }

    fn radiance(&self, world: &World, ray: Ray, _: &mut Sampler, stats: &mut RayStats) -> DVec3 {
        stats.rays += 1;
        let Some(hit) = world.tracer.closest_hit(&ray, 0.0, f64::INFINITY) else {
            return DVec3::ZERO;
        };
        match self.view {
            DebugView::Normals => (hit.normal + DVec3::ONE) * 0.5,
            DebugView::Depth => DVec3::splat(1.0 / (1.0 + hit.t / world.tracer.scale())),
            DebugView::Ids => {
                let h = mix64(hit.leaf.0 as u64 + 1);
                DVec3::new(
                    (h & 0xff) as f64 / 255.0,
                    ((h >> 8) & 0xff) as f64 / 255.0,
                    ((h >> 16) & 0xff) as f64 / 255.0,
                )
            }
        }
    }

    fn converged_spp(&self) -> Option<u32> {
        Some(1)
    }
}

/// One character per pixel centre, rows top to bottom, each ended by `\n`: `.` for a
/// miss; for [`DebugView::Ids`] the leaf id as `0-9a-zA-Z` (`#` beyond 61), for the others
/// `#`. Area lights are ignored; only the solid is traced.
pub fn ascii(world: &World, camera: &CameraRays, view: DebugView) -> String {
    const DIGITS: &[u8] = b"0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
    let mut out = String::new();
    for y in 0..camera.height() {
        for x in 0..camera.width() {
            let ray = camera.ray(x as f64 + 0.5, y as f64 + 0.5, 0.5, 0.5);
            let c = match world.tracer.closest_hit(&ray, 0.0, f64::INFINITY) {
                None => '.',
                Some(h) if view == DebugView::Ids => {
                    DIGITS.get(h.leaf.0 as usize).map_or('#', |d| *d as char)
                }
                Some(_) => '#',
            };
            out.push(c);
        }
        out.push('\n');
    }
    out
}
