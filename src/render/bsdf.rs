//! Scattering at opaque surfaces, in the local frame of the shading normal (+z, on the side
//! the light leaves toward the viewer): Lambert; glossy = a GGX dielectric coat (index 1.5,
//! exact Fresnel) over a Lambertian base; mirror; metal (Schlick-tinted conductor, GGX when
//! rough, a mirror at roughness 0). Glass is not here: refraction needs the media on both
//! sides, which the integrators track (`super::medium`).
//!
//! Energy: the glossy base is weighted by `(1 − F(cos θ_o))(1 − F(cos θ_i))`, light the coat
//! did not reflect on the way in and out, so coat + base never reflect more than arrives
//! (the coat's albedo is at most F(θ_o) averaged over its microfacets, the base's at most
//! (1 − F(θ_o))·ρ). Metal loses the energy of multiple microfacet scattering (as
//! single-scattering GGX does everywhere).
//!
//! Sources: Walter et al. 2007 (GGX); Ashikhmin & Shirley, "An Anisotropic Phong BRDF
//! Model" (2000), for the coat-over-base weighting idea; PBRT 4th ed. §9. Knows nothing of
//! rays or scenes beyond the material.

// `!(x > y)` is deliberate: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec3;
use std::f64::consts::FRAC_1_PI;

use crate::scene::Material;

use super::optics::{Ggx, cosine_hemisphere, fresnel_dielectric, fresnel_schlick, reflect};

/// The coat's index of refraction for `glossy`.
pub const COAT_IOR: f64 = 1.5;

/// An opaque surface's scattering.
#[derive(Debug, Clone, Copy)]
pub enum Bsdf {
    Lambert { albedo: DVec3 },
    Glossy { albedo: DVec3, ggx: Ggx },
    Mirror { tint: DVec3 },
    Metal { tint: DVec3, ggx: Ggx },
}

/// A sampled incident direction.
#[derive(Debug, Clone, Copy)]
pub struct BsdfSample {
    pub wi: DVec3,
    /// `f · |cos θ_i| / pdf`.
    pub weight: DVec3,
    /// Solid-angle density (meaningless when `delta`).
    pub pdf: f64,
    pub delta: bool,
}

impl Bsdf {
    /// The opaque scattering of a material (`None` for glass).
    pub fn of(material: &Material) -> Option<Bsdf> {
        Some(match material {
            Material::Diffuse { albedo } | Material::Emissive { albedo, .. } => {
                Bsdf::Lambert { albedo: *albedo }
            }
            Material::Glossy { albedo, roughness } => Bsdf::Glossy {
                albedo: *albedo,
                ggx: Ggx::from_roughness(roughness.max(0.02)),
            },
            Material::Mirror { tint } => Bsdf::Mirror { tint: *tint },
            Material::Metal { tint, roughness } => {
                if *roughness <= 0.0 {
                    Bsdf::Mirror { tint: *tint }
                } else {
                    Bsdf::Metal {
                        tint: *tint,
                        ggx: Ggx::from_roughness(*roughness),
                    }
                }
            }
            Material::Glass { .. } => return None,
        })
    }

    /// Only a delta lobe (no light sampling helps).
    pub fn is_delta(&self) -> bool {
        matches!(self, Bsdf::Mirror { .. })
    }

    /// Has a non-delta part, so direct lighting applies.
    pub fn has_smooth_part(&self) -> bool {
        !self.is_delta()
    }

    /// f(wo, wi), both local and unit; zero below the surface.
    pub fn eval(&self, wo: DVec3, wi: DVec3) -> DVec3 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return DVec3::ZERO;
        }
        match self {
            Bsdf::Lambert { albedo } => *albedo * FRAC_1_PI,
            Bsdf::Glossy { albedo, ggx } => {
                let spec = microfacet(ggx, wo, wi)
                    * fresnel_dielectric(half(wo, wi).dot(wi), 1.0, COAT_IOR);
                let base = (1.0 - fresnel_dielectric(wo.z, 1.0, COAT_IOR))
                    * (1.0 - fresnel_dielectric(wi.z, 1.0, COAT_IOR));
                DVec3::splat(spec) + *albedo * (FRAC_1_PI * base)
            }
            Bsdf::Mirror { .. } => DVec3::ZERO,
            Bsdf::Metal { tint, ggx } => {
                fresnel_schlick(half(wo, wi).dot(wi), *tint) * microfacet(ggx, wo, wi)
            }
        }
    }

    /// Density of [`sample`](Self::sample) choosing `wi`.
    pub fn pdf(&self, wo: DVec3, wi: DVec3) -> f64 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        match self {
            Bsdf::Lambert { .. } => wi.z * FRAC_1_PI,
            Bsdf::Glossy { ggx, .. } => {
                let ps = glossy_spec_probability(wo);
                ps * ggx.pdf_reflect(wo, wi) + (1.0 - ps) * wi.z * FRAC_1_PI
            }
            Bsdf::Mirror { .. } => 0.0,
            Bsdf::Metal { ggx, .. } => ggx.pdf_reflect(wo, wi),
        }
    }

    /// Samples an incident direction with `(u0, u1, u2)` uniform in [0, 1).
    pub fn sample(&self, wo: DVec3, u0: f64, u1: f64, u2: f64) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        if let Bsdf::Mirror { tint } = self {
            return Some(BsdfSample {
                wi: reflect(wo, DVec3::Z),
                weight: *tint,
                pdf: 1.0,
                delta: true,
            });
        }
        let wi = match self {
            Bsdf::Lambert { .. } => cosine_hemisphere(u1, u2),
            Bsdf::Glossy { ggx, .. } => {
                if u0 < glossy_spec_probability(wo) {
                    reflect(wo, ggx.sample_h(u1, u2))
                } else {
                    cosine_hemisphere(u1, u2)
                }
            }
            Bsdf::Metal { ggx, .. } => reflect(wo, ggx.sample_h(u1, u2)),
            Bsdf::Mirror { .. } => unreachable!(),
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: self.eval(wo, wi) * wi.z / pdf,
            pdf,
            delta: false,
        })
    }
}

fn half(wo: DVec3, wi: DVec3) -> DVec3 {
    (wo + wi).normalize_or_zero()
}

/// The microfacet term D·G / (4 cos θ_o cos θ_i), without Fresnel.
fn microfacet(ggx: &Ggx, wo: DVec3, wi: DVec3) -> f64 {
    let h = half(wo, wi);
    ggx.d(h) * ggx.g(wo.z, wi.z) / (4.0 * wo.z * wi.z)
}

/// How often the glossy lobe samples its coat rather than its base.
fn glossy_spec_probability(wo: DVec3) -> f64 {
    0.25 + 0.5 * fresnel_dielectric(wo.z, 1.0, COAT_IOR)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::sampler::Sampler;

    /// Directional albedo ∫ f cos dω by importance sampling, and by uniform hemisphere
    /// quadrature as a cross-check of pdf and eval consistency.
    fn albedo(b: &Bsdf, wo: DVec3, n: u64) -> (DVec3, DVec3) {
        let mut by_sample = DVec3::ZERO;
        let mut by_uniform = DVec3::ZERO;
        for i in 0..n {
            let mut s = Sampler::for_sample(3, i, 0);
            if let Some(bs) = b.sample(wo, s.next_f64(), s.next_f64(), s.next_f64()) {
                by_sample += bs.weight;
            }
            let (u, v) = s.next_2d();
            let z = u;
            let r = (1.0 - z * z).sqrt();
            let phi = 2.0 * std::f64::consts::PI * v;
            let wi = DVec3::new(r * phi.cos(), r * phi.sin(), z);
            by_uniform += b.eval(wo, wi) * wi.z * 2.0 * std::f64::consts::PI;
        }
        (by_sample / n as f64, by_uniform / n as f64)
    }

    #[test]
    fn lambert_albedo_is_rho() {
        let b = Bsdf::Lambert {
            albedo: DVec3::splat(0.6),
        };
        let (s, u) = albedo(&b, DVec3::new(0.3, 0.0, 0.954).normalize(), 20_000);
        // Cosine sampling has zero variance for Lambert; uniform quadrature σ ≈ 0.6·0.58/√n.
        assert!((s.x - 0.6).abs() < 1e-12);
        assert!((u.x - 0.6).abs() < 0.02);
    }

    #[test]
    fn glossy_and_metal_conserve_energy_and_pdf_matches_eval() {
        for r in [0.1, 0.3, 0.7] {
            for cos in [1.0, 0.5, 0.1] {
                let wo = DVec3::new((1.0f64 - cos * cos).sqrt(), 0.0, cos);
                for b in [
                    Bsdf::Glossy {
                        albedo: DVec3::ONE,
                        ggx: Ggx::from_roughness(r),
                    },
                    Bsdf::Metal {
                        tint: DVec3::ONE,
                        ggx: Ggx::from_roughness(r),
                    },
                ] {
                    let (s, u) = albedo(&b, wo, 200_000);
                    assert!(s.x <= 1.0 + 0.01, "{b:?} cos {cos}: albedo {}", s.x);
                    // Importance sampling and uniform quadrature estimate the same
                    // integral; they agree within a few percent (uniform's variance
                    // is large for narrow lobes, hence the tolerance).
                    assert!(
                        (s.x - u.x).abs() < 0.05 + 0.1 * s.x,
                        "{b:?} cos {cos}: {s} vs {u}"
                    );
                }
            }
        }
    }
}
