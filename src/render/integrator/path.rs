//! Unbiased path tracing: at every opaque vertex, one light chosen among the world's lights
//! (local lights, emissive solids, the sky: [`World::light_count`]) in proportion to its
//! power ([`crate::render::light_choice`]) is
//! sampled (next-event estimation) and one direction is drawn from the BSDF; both
//! strategies for reaching an area light, an emissive solid or the sky are weighted by
//! Veach's power heuristic (Veach & Guibas, "Optimally Combining Sampling Techniques for
//! Monte Carlo Rendering", 1995). A BSDF-sampled ray that hits an emissive solid's front
//! side gets the weight from the solid's proposal density at that point
//! ([`crate::render::solid_lights::SolidLight::pdf`], zero where that strategy cannot propose it, e.g. a polyhedron,
//! which is lit only when hit); one that escapes gets the sky's, with the normal of the
//! vertex it left. Glass picks reflection with the exact Fresnel probability, else
//! refraction (weight 1 either way), and Beer absorption scales the throughput along
//! segments inside. Russian roulette after the sixth vertex (Mitsuba's `rr_depth` 5)
//! survives with probability min(0.95, max throughput channel).
//!
//! Shadow rays stop at glass, so light through glass arrives only by BSDF sampling (after
//! a delta event, weight 1): still unbiased, just noisier. Knows nothing of the film.

// `!(x > y)` is deliberate: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec3;

use crate::scene::Material;
use crate::trace::Ray;

use super::super::bsdf::Bsdf;
use super::super::optics::{Frame, fresnel_dielectric, reflect, refract};
use super::super::sampler::Sampler;
use super::super::world::{Event, Medium, Resolved, World};
use super::{Integrator, RayStats, power_heuristic};

/// The path tracer.
#[derive(Debug, Clone, Copy)]
pub struct PathTracer {
    /// Path vertices after the camera, at most.
    pub max_depth: u32,
}

/// Russian roulette starts at this vertex.
const ROULETTE_DEPTH: u32 = 5;

impl Integrator for PathTracer {
    fn name(&self) -> &'static str {
        "path"
    }

    fn radiance(&self, world: &World, ray: Ray, s: &mut Sampler, stats: &mut RayStats) -> DVec3 {
        let n_local = world.emitters.len();
        let n_solid = world.solid_lights.lights.len();
        let n_lights = world.light_count();
        let choice = &world.light_choice;
        let mut l = DVec3::ZERO;
        let mut beta = DVec3::ONE;
        let mut medium = Medium::default();
        let mut r = world.camera_ray(ray);
        // The last scattering: its BSDF density (None after a delta event or at the camera),
        // its point and its shading normal.
        let mut prev: Option<(f64, DVec3, DVec3)> = None;
        for depth in 0..=self.max_depth {
            stats.rays += 1;
            let event = world.intersect(&r, &medium);
            let t = match &event {
                Event::Miss => f64::INFINITY,
                Event::Surface { hit, .. } => hit.t,
            };
            world.lights_along(&r.ray, t, |light, hit| {
                let w = match prev {
                    None => 1.0,
                    Some((bsdf_pdf, p, _)) => {
                        let lp = world.emitters[light].pdf(p, r.ray.dir, hit.t)
                            * choice.probability(light);
                        power_heuristic(bsdf_pdf, lp)
                    }
                };
                l += beta * world.transmittance(&medium, hit.t) * hit.radiance * w;
            });
            if t == f64::INFINITY {
                if let Some(env) = &world.environment {
                    let w = match prev {
                        None => 1.0,
                        Some((bsdf_pdf, _, n)) => {
                            let select = choice.probability(n_lights - 1);
                            power_heuristic(bsdf_pdf, env.pdf(n, r.ray.dir) * select)
                        }
                    };
                    l += beta * world.transmittance(&medium, t) * env.radiance(r.ray.dir) * w;
                }
                break;
            }
            beta *= world.transmittance(&medium, t);
            let wo = -r.ray.dir;
            match world.resolve(&medium, &event) {
                None => break,
                Some(Resolved::Interface { hit, n1, n2, after }) => {
                    let n = if hit.normal.dot(wo) >= 0.0 {
                        hit.normal
                    } else {
                        -hit.normal
                    };
                    let f = fresnel_dielectric(wo.dot(n).clamp(0.0, 1.0), n1, n2);
                    let refracted = if s.next_f64() >= f {
                        refract(wo, n, n1 / n2)
                    } else {
                        None
                    };
                    match refracted {
                        Some(dt) => {
                            r = world.leave(&hit, dt);
                            medium = after;
                        }
                        None => r = world.leave(&hit, reflect(wo, n)),
                    }
                    prev = None;
                }
                Some(Resolved::Opaque(hit)) => {
                    let material = world.material(hit.leaf);
                    let front = hit.normal.dot(wo) >= 0.0;
                    let n = if front { hit.normal } else { -hit.normal };
                    if let Material::Emissive { radiance, .. } = material
                        && front
                    {
                        let w = match (prev, world.solid_light_index(hit.leaf)) {
                            (Some((bsdf_pdf, p, _)), Some(i)) => {
                                let sl = &world.solid_lights.lights[i];
                                let select = choice.probability(n_local + i);
                                let lp = sl.pdf(p, r.ray.dir, hit.point, hit.normal) * select;
                                power_heuristic(bsdf_pdf, lp)
                            }
                            _ => 1.0,
                        };
                        l += beta * *radiance * w;
                    }
                    let Some(bsdf) = Bsdf::of(material) else {
                        break;
                    };
                    let frame = Frame::new(n);
                    let wo_local = frame.to_local(wo);
                    let (u_light, u_a, u_b) = (s.next_f64(), s.next_f64(), s.next_f64());
                    if n_lights > 0 && bsdf.has_smooth_part() {
                        let li = choice.choose(u_light);
                        let select = choice.probability(li);
                        let light = if li < n_local {
                            world.emitters[li]
                                .sample(hit.point, u_a, u_b)
                                .map(|ls| (ls.wi, ls.distance, ls.radiance, ls.pdf, ls.delta, None))
                        } else if li < n_local + n_solid {
                            let sl = &world.solid_lights.lights[li - n_local];
                            sl.sample(hit.point, u_a, u_b).map(|ss| {
                                (
                                    ss.wi,
                                    ss.distance,
                                    sl.radiance,
                                    ss.pdf,
                                    false,
                                    Some((sl, ss)),
                                )
                            })
                        } else {
                            world.environment.as_ref().map(|env| {
                                let (wi, pdf) = env.sample(n, u_a, u_b);
                                (wi, f64::INFINITY, env.radiance(wi), pdf, false, None)
                            })
                        };
                        if let Some((wi, distance, radiance, pdf, delta, solid)) = light {
                            let wi_local = frame.to_local(wi);
                            let f = if wi_local.z > 0.0 && pdf > 0.0 {
                                bsdf.eval(wo_local, wi_local)
                            } else {
                                DVec3::ZERO
                            };
                            if f != DVec3::ZERO {
                                stats.rays += 1;
                                let seen = match solid {
                                    Some((sl, ss)) => {
                                        world.solid_light_visible(&hit, &medium, sl, &ss)
                                    }
                                    None => !world.occluded(&hit, wi, distance),
                                };
                                if seen {
                                    let lp = pdf * select;
                                    let w = if delta {
                                        1.0
                                    } else {
                                        power_heuristic(lp, bsdf.pdf(wo_local, wi_local))
                                    };
                                    let tr = world.transmittance(&medium, distance);
                                    l += beta * tr * f * radiance * (wi_local.z * w / lp);
                                }
                            }
                        }
                    }
                    let (u0, u1, u2) = (s.next_f64(), s.next_f64(), s.next_f64());
                    let Some(bs) = bsdf.sample(wo_local, u0, u1, u2) else {
                        break;
                    };
                    beta *= bs.weight;
                    prev = (!bs.delta).then_some((bs.pdf, hit.point, n));
                    r = world.leave(&hit, frame.to_world(bs.wi).normalize());
                }
            }
            if depth >= ROULETTE_DEPTH {
                let q = beta.max_element().min(0.95);
                if !(s.next_f64() < q) {
                    break;
                }
                beta /= q;
            }
        }
        l
    }
}
