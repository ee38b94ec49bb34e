//! The progressive render loop: passes of samples over 16×16 tiles in parallel (rayon)
//! until the requested samples per pixel or the time limit. Every pixel sample draws from
//! its own random stream ([`Sampler::for_sample`]) and each tile sums its pixels' samples in
//! order, so the image is the same bytes whatever the thread count. Knows nothing of files.

use glam::DVec3;
use rayon::prelude::*;
use std::time::{Duration, Instant};

use super::camera::CameraRays;
use super::film::Film;
use super::integrator::{Integrator, RayStats};
use super::sampler::Sampler;
use super::world::World;

/// Tile edge in pixels.
pub const TILE: u32 = 16;

/// How long and how much to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Samples per pixel to reach.
    pub spp: u32,
    /// Stop after the pass that crosses this (at least one sample per pixel is taken).
    pub time_limit: Option<Duration>,
    pub seed: u64,
}

/// What a render did.
#[derive(Debug, Clone)]
pub struct RenderOutput {
    pub film: Film,
    pub stats: RayStats,
    pub seconds: f64,
}

/// Renders progressively; `progress(pixel_samples_done, pixel_samples_planned)` is called
/// from worker threads as tiles finish.
pub fn render(
    world: &World,
    camera: &CameraRays,
    integrator: &dyn Integrator,
    budget: &Budget,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> RenderOutput {
    let start = Instant::now();
    let (w, h) = (camera.width(), camera.height());
    let mut film = Film::new(w, h);
    let target = match integrator.converged_spp() {
        Some(c) => budget.spp.clamp(1, c),
        None => budget.spp.max(1),
    };
    let tiles: Vec<(u32, u32, u32, u32)> = (0..h.div_ceil(TILE))
        .flat_map(|ty| {
            (0..w.div_ceil(TILE)).map(move |tx| {
                let (x0, y0) = (tx * TILE, ty * TILE);
                (x0, y0, TILE.min(w - x0), TILE.min(h - y0))
            })
        })
        .collect();
    let planned = w as u64 * h as u64 * target as u64;
    let done = std::sync::atomic::AtomicU64::new(0);
    let mut stats = RayStats::default();
    let mut pass = 1u32;
    while film.spp < target {
        let n = pass.min(target - film.spp);
        let first = film.spp;
        let results: Vec<(Vec<DVec3>, RayStats)> = tiles
            .par_iter()
            .map(|&rect| {
                let r = render_tile(world, camera, integrator, budget.seed, rect, first, n);
                let px = rect.2 as u64 * rect.3 as u64 * n as u64;
                let d = done.fetch_add(px, std::sync::atomic::Ordering::Relaxed) + px;
                progress(d, planned);
                r
            })
            .collect();
        for (rect, (sums, s)) in tiles.iter().zip(&results) {
            film.add_tile(*rect, sums);
            stats.rays += s.rays;
        }
        film.spp += n;
        if budget
            .time_limit
            .is_some_and(|limit| start.elapsed() >= limit)
        {
            break;
        }
        pass = (pass * 2).min(16);
    }
    RenderOutput {
        film,
        stats,
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// Sums of samples `first..first + n` for every pixel of a tile.
fn render_tile(
    world: &World,
    camera: &CameraRays,
    integrator: &dyn Integrator,
    seed: u64,
    (x0, y0, w, h): (u32, u32, u32, u32),
    first: u32,
    n: u32,
) -> (Vec<DVec3>, RayStats) {
    let mut sums = vec![DVec3::ZERO; (w * h) as usize];
    let mut stats = RayStats::default();
    let deterministic = integrator.converged_spp() == Some(1);
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x0 + x, y0 + y);
            let pixel = py as u64 * camera.width() as u64 + px as u64;
            let mut sum = DVec3::ZERO;
            for k in first..first + n {
                let mut s = Sampler::for_sample(seed, pixel, k as u64);
                let (jx, jy) = if deterministic {
                    (0.5, 0.5)
                } else {
                    s.next_2d()
                };
                let (lu, lv) = s.next_2d();
                let ray = camera.ray(px as f64 + jx, py as f64 + jy, lu, lv);
                let l = integrator.radiance(world, ray, &mut s, &mut stats);
                // A NaN or infinite sample would poison the pixel for ever: drop it.
                if l.is_finite() {
                    sum += l;
                }
            }
            sums[(y * w + x) as usize] = sum;
        }
    }
    (sums, stats)
}
