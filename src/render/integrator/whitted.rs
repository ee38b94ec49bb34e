//! Whitted ray tracing (Whitted, "An Improved Illumination Model for Shaded Display",
//! 1980) with soft shadows: at an opaque surface, direct light from every light through
//! shadow rays, each area light sampled on an N×N jittered grid (Cook, Porter & Carpenter,
//! "Distributed Ray Tracing", 1984); Lambert, glossy and rough metal respond to it through
//! their BRDF; mirrors and smooth metal recurse; glass splits into reflected and refracted
//! rays weighted by the exact Fresnel reflectance (total internal reflection included),
//! with Beer absorption along every segment inside, and media tracked by the world
//! (nested and touching glass). Emissive solids that can be sampled
//! ([`crate::render::solid_lights`]) light surfaces like area lights, N×N samples each;
//! the sky ([`crate::render::environment`]) is seen by rays that leave the scene and
//! lights surfaces by N×N stratified cosine-weighted shadow rays (sky occlusion). No
//! indirect diffuse light, no ambient term: shadow rays stop at glass, so shadows behind
//! glass are black (the photon-mapping mode will fix that). Knows nothing of the film.

use glam::DVec3;

use crate::scene::Material;
use crate::trace::{Hit, Ray};

use super::super::bsdf::Bsdf;
use super::super::optics::{Frame, fresnel_dielectric, reflect, refract};
use super::super::sampler::Sampler;
use super::super::world::{Event, Medium, Resolved, TraceRay, World};
use super::{Integrator, RayStats};

/// The Whitted integrator.
#[derive(Debug, Clone, Copy)]
pub struct Whitted {
    /// Specular recursion depth.
    pub max_depth: u32,
    /// Area lights get `light_samples²` shadow rays per shading point.
    pub light_samples: u32,
}

impl Integrator for Whitted {
    fn name(&self) -> &'static str {
        "whitted"
    }

    fn radiance(&self, world: &World, ray: Ray, s: &mut Sampler, stats: &mut RayStats) -> DVec3 {
        self.trace(
            world,
            &world.camera_ray(ray),
            &Medium::default(),
            0,
            s,
            stats,
        )
    }
}

impl Whitted {
    /// Radiance arriving back along `r`, travelling in `medium`, at recursion `depth`.
    pub fn trace(
        &self,
        world: &World,
        r: &TraceRay,
        medium: &Medium,
        depth: u32,
        s: &mut Sampler,
        stats: &mut RayStats,
    ) -> DVec3 {
        stats.rays += 1;
        let event = world.intersect(r, medium);
        let t = match &event {
            Event::Miss => f64::INFINITY,
            Event::Surface { hit, .. } => hit.t,
        };
        let mut emitted = DVec3::ZERO;
        world.lights_along(&r.ray, t, |_, h| {
            emitted += h.radiance * world.transmittance(medium, h.t);
        });
        if t == f64::INFINITY {
            let sky = world
                .environment
                .map_or(DVec3::ZERO, |e| e.radiance(r.ray.dir));
            return emitted + sky * world.transmittance(medium, t);
        }
        let through = world.transmittance(medium, t);
        let wo = -r.ray.dir;
        let l = match world.resolve(medium, &event) {
            Some(Resolved::Opaque(hit)) => {
                self.shade_opaque(world, &hit, wo, medium, depth, s, stats)
            }
            Some(Resolved::Interface { hit, n1, n2, after }) => {
                if depth >= self.max_depth {
                    return DVec3::ZERO;
                }
                let n = if hit.normal.dot(wo) >= 0.0 {
                    hit.normal
                } else {
                    -hit.normal
                };
                let cos_i = wo.dot(n).clamp(0.0, 1.0);
                let f = fresnel_dielectric(cos_i, n1, n2);
                let mut l = DVec3::ZERO;
                if f > 0.0 {
                    let rr = world.leave(&hit, reflect(wo, n));
                    l += f * self.trace(world, &rr, medium, depth + 1, s, stats);
                }
                if f < 1.0
                    && let Some(dt) = refract(wo, n, n1 / n2)
                {
                    let tr = world.leave(&hit, dt);
                    l += (1.0 - f) * self.trace(world, &tr, &after, depth + 1, s, stats);
                }
                l
            }
            None => DVec3::ZERO,
        };
        emitted + l * through
    }

    #[allow(clippy::too_many_arguments)]
    fn shade_opaque(
        &self,
        world: &World,
        hit: &Hit,
        wo: DVec3,
        medium: &Medium,
        depth: u32,
        s: &mut Sampler,
        stats: &mut RayStats,
    ) -> DVec3 {
        let material = world.material(hit.leaf);
        let front = hit.normal.dot(wo) >= 0.0;
        let n = if front { hit.normal } else { -hit.normal };
        let mut l = DVec3::ZERO;
        if let Material::Emissive { radiance, .. } = material
            && front
        {
            l += *radiance;
        }
        let Some(bsdf) = Bsdf::of(material) else {
            return l;
        };
        let frame = Frame::new(n);
        let wo_local = frame.to_local(wo);
        if let Bsdf::Mirror { tint } = bsdf {
            if depth < self.max_depth {
                let rr = world.leave(hit, reflect(wo, n));
                l += tint * self.trace(world, &rr, medium, depth + 1, s, stats);
            }
            return l;
        }
        l + direct_light(
            world,
            hit,
            &frame,
            wo_local,
            &bsdf,
            self.light_samples,
            s,
            stats,
        )
    }
}

/// Direct light from every light at an opaque hit: `n_strata²` jittered samples for each
/// area light, sampled emissive solid and the sky, one for each point or spot light.
#[allow(clippy::too_many_arguments)]
pub fn direct_light(
    world: &World,
    hit: &Hit,
    frame: &Frame,
    wo_local: DVec3,
    bsdf: &Bsdf,
    n_strata: u32,
    s: &mut Sampler,
    stats: &mut RayStats,
) -> DVec3 {
    let mut l = DVec3::ZERO;
    let n_strata = n_strata.max(1);
    for e in &world.emitters {
        let grid = if e.is_delta() { 1 } else { n_strata };
        let inv = 1.0 / (grid * grid) as f64;
        let mut sum = DVec3::ZERO;
        for a in 0..grid {
            for b in 0..grid {
                let (ju, jv) = s.next_2d();
                let u = (a as f64 + ju) / grid as f64;
                let v = (b as f64 + jv) / grid as f64;
                let Some(ls) = e.sample(hit.point, u, v) else {
                    continue;
                };
                let wi_local = frame.to_local(ls.wi);
                if wi_local.z <= 0.0 {
                    continue;
                }
                let f = bsdf.eval(wo_local, wi_local);
                if f == DVec3::ZERO {
                    continue;
                }
                stats.rays += 1;
                if world.occluded(hit, ls.wi, ls.distance) {
                    continue;
                }
                sum += f * ls.radiance * (wi_local.z / ls.pdf);
            }
        }
        l += sum * inv;
    }
    let grid = n_strata;
    let inv = 1.0 / (grid * grid) as f64;
    for sl in &world.solid_lights.lights {
        let mut sum = DVec3::ZERO;
        for_strata(grid, s, |u, v| {
            let Some(ss) = sl.sample(hit.point, u, v) else {
                return;
            };
            let wi_local = frame.to_local(ss.wi);
            if wi_local.z <= 0.0 {
                return;
            }
            let f = bsdf.eval(wo_local, wi_local);
            if f == DVec3::ZERO {
                return;
            }
            stats.rays += 1;
            if world.solid_light_visible(hit, &Medium::default(), sl, &ss) {
                sum += f * sl.radiance * (wi_local.z / ss.pdf);
            }
        });
        l += sum * inv;
    }
    if let Some(env) = &world.environment {
        let mut sum = DVec3::ZERO;
        for_strata(grid, s, |u, v| {
            let (wi, pdf) = env.sample(frame.n, u, v);
            let wi_local = frame.to_local(wi);
            if wi_local.z <= 0.0 || pdf <= 0.0 {
                return;
            }
            let f = bsdf.eval(wo_local, wi_local);
            if f == DVec3::ZERO {
                return;
            }
            stats.rays += 1;
            if !world.occluded(hit, wi, f64::INFINITY) {
                sum += f * env.radiance(wi) * (wi_local.z / pdf);
            }
        });
        l += sum * inv;
    }
    l
}

/// Calls `f(u, v)` at one jittered point in each cell of a `grid × grid` stratification.
fn for_strata(grid: u32, s: &mut Sampler, mut f: impl FnMut(f64, f64)) {
    for a in 0..grid {
        for b in 0..grid {
            let (ju, jv) = s.next_2d();
            f((a as f64 + ju) / grid as f64, (b as f64 + jv) / grid as f64);
        }
    }
}
