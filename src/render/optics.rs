//! The optics of smooth and rough surfaces: the exact dielectric Fresnel equations, Snell's
//! law, total internal reflection, Beer–Lambert absorption, the GGX microfacet distribution
//! with Smith masking, and the warps that sample them.
//!
//! Sources: Born & Wolf, *Principles of Optics*, §1.5 (Fresnel's equations for s and p
//! polarisation); Walter et al., "Microfacet Models for Refraction through Rough Surfaces"
//! (EGSR 2007) for GGX; Pharr, Jakob & Humphreys, *PBRT* 4th ed., §9.3–9.6 and §A.5 for
//! frames and warps. Knows nothing of rays against geometry or of scenes.

use glam::DVec3;
use std::f64::consts::PI;

/// Amplitude reflection coefficients `(r_s, r_p)` of a smooth interface for light arriving
/// at `cos_i` (> 0) from a medium of index `n_i` into one of index `n_t`, or `None` on
/// total internal reflection.
pub fn fresnel_amplitudes(cos_i: f64, n_i: f64, n_t: f64) -> Option<(f64, f64)> {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let sin_i2 = (1.0 - cos_i * cos_i).max(0.0);
    let sin_t2 = sin_i2 * (n_i / n_t) * (n_i / n_t);
    if sin_t2 >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin_t2).sqrt();
    let rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    let rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    Some((rs, rp))
}

/// Reflectance of unpolarised light (the mean of `r_s²` and `r_p²`); 1 on total internal
/// reflection.
pub fn fresnel_dielectric(cos_i: f64, n_i: f64, n_t: f64) -> f64 {
    match fresnel_amplitudes(cos_i, n_i, n_t) {
        Some((rs, rp)) => 0.5 * (rs * rs + rp * rp),
        None => 1.0,
    }
}

/// Schlick's approximation with a colour at normal incidence, for conductors (metal tint).
pub fn fresnel_schlick(cos_i: f64, f0: DVec3) -> DVec3 {
    let m = (1.0 - cos_i.clamp(0.0, 1.0)).powi(5);
    f0 + (DVec3::ONE - f0) * m
}

/// Mirror reflection of `v` (pointing away from the surface) about `n`.
#[inline]
pub fn reflect(v: DVec3, n: DVec3) -> DVec3 {
    2.0 * v.dot(n) * n - v
}

/// Snell's law: the transmitted direction for `v` pointing away from the surface on the side
/// of `n` (`v·n > 0`), with `eta = n_i / n_t`; `None` on total internal reflection.
pub fn refract(v: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    let cos_i = v.dot(n);
    let sin_t2 = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin_t2 >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin_t2).sqrt();
    Some((-v * eta + n * (eta * cos_i - cos_t)).normalize())
}

/// Beer–Lambert: the fraction of each channel left after `distance` inside a medium whose
/// colour after `reference_distance` is `absorption` (per channel, in (0, 1]).
pub fn beer_transmittance(absorption: DVec3, reference_distance: f64, distance: f64) -> DVec3 {
    let sigma = absorption_coefficient(absorption, reference_distance);
    DVec3::new(
        (-sigma.x * distance).exp(),
        (-sigma.y * distance).exp(),
        (-sigma.z * distance).exp(),
    )
}

/// σ = −ln(absorption) / distance per channel (0 for white).
pub fn absorption_coefficient(absorption: DVec3, reference_distance: f64) -> DVec3 {
    let f = |a: f64| {
        if a >= 1.0 || reference_distance <= 0.0 {
            0.0
        } else {
            -a.max(1e-300).ln() / reference_distance
        }
    };
    DVec3::new(f(absorption.x), f(absorption.y), f(absorption.z))
}

/// An orthonormal frame around a unit normal (Duff et al., "Building an Orthonormal Basis,
/// Revisited", 2017).
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    pub s: DVec3,
    pub t: DVec3,
    pub n: DVec3,
}

impl Frame {
    pub fn new(n: DVec3) -> Frame {
        let sign = 1f64.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = DVec3::new(b, sign + n.y * n.y * a, -n.y);
        Frame { s, t, n }
    }

    #[inline]
    pub fn to_local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    #[inline]
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }
}

/// Cosine-weighted direction on the +z hemisphere (Malley's method); pdf `cos θ / π`.
pub fn cosine_hemisphere(u: f64, v: f64) -> DVec3 {
    let (dx, dy) = concentric_disk(u, v);
    let z = (1.0 - dx * dx - dy * dy).max(0.0).sqrt();
    DVec3::new(dx, dy, z)
}

/// Shirley & Chiu's concentric map of the unit square onto the unit disk.
pub fn concentric_disk(u: f64, v: f64) -> (f64, f64) {
    let (a, b) = (2.0 * u - 1.0, 2.0 * v - 1.0);
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, PI / 4.0 * (b / a))
    } else {
        (b, PI / 2.0 - PI / 4.0 * (a / b))
    };
    (r * phi.cos(), r * phi.sin())
}

/// Uniform direction in the cone of half-angle `acos(cos_max)` around +z; pdf
/// `1 / (2π (1 − cos_max))`.
pub fn uniform_cone(u: f64, v: f64, cos_max: f64) -> DVec3 {
    let cos = 1.0 - u * (1.0 - cos_max);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * v;
    DVec3::new(sin * phi.cos(), sin * phi.sin(), cos)
}

/// Uniform direction on the unit sphere; pdf `1 / 4π`.
pub fn uniform_sphere(u: f64, v: f64) -> DVec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * v;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// The GGX (Trowbridge–Reitz) distribution of microfacet normals with width `alpha`
/// (= roughness²), isotropic, in the local frame (+z is the normal).
#[derive(Debug, Clone, Copy)]
pub struct Ggx {
    pub alpha: f64,
}

impl Ggx {
    /// From a perceptual roughness in (0, 1]; clamped away from 0 (a mirror is handled
    /// as a delta lobe elsewhere).
    pub fn from_roughness(roughness: f64) -> Ggx {
        Ggx {
            alpha: (roughness * roughness).max(1e-4),
        }
    }

    /// D(h) for a unit half vector with `h.z > 0`.
    pub fn d(&self, h: DVec3) -> f64 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        let c2 = h.z * h.z;
        let den = c2 * (a2 - 1.0) + 1.0;
        a2 / (PI * den * den)
    }

    /// Smith's masking G1 for a direction at `cos` to the normal.
    pub fn g1(&self, cos: f64) -> f64 {
        if cos <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        2.0 * cos / (cos + (a2 + (1.0 - a2) * cos * cos).sqrt())
    }

    /// Separable Smith shadowing-masking G = G1(wo)·G1(wi).
    pub fn g(&self, cos_o: f64, cos_i: f64) -> f64 {
        self.g1(cos_o) * self.g1(cos_i)
    }

    /// A half vector sampled with density `D(h)·cos θ_h` (so `∫ pdf dω_h = 1`).
    pub fn sample_h(&self, u: f64, v: f64) -> DVec3 {
        let a2 = self.alpha * self.alpha;
        let cos2 = (1.0 - u) / (1.0 + (a2 - 1.0) * u);
        let cos = cos2.max(0.0).sqrt();
        let sin = (1.0 - cos2).max(0.0).sqrt();
        let phi = 2.0 * PI * v;
        DVec3::new(sin * phi.cos(), sin * phi.sin(), cos)
    }

    /// The density of the reflected direction `wi` for `wo` (both local, upper
    /// hemisphere) under [`sample_h`](Self::sample_h).
    pub fn pdf_reflect(&self, wo: DVec3, wi: DVec3) -> f64 {
        let h = (wo + wi).normalize_or_zero();
        if h.z <= 0.0 {
            return 0.0;
        }
        let oh = wo.dot(h).abs().max(1e-12);
        self.d(h) * h.z / (4.0 * oh)
    }
}

/// Luminance of linear Rec. 709 RGB.
#[inline]
pub fn luminance(c: DVec3) -> f64 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresnel_normal_incidence_is_the_textbook_value() {
        // R(0) = ((n − 1)/(n + 1))², both ways through the interface.
        for n in [1.33f64, 1.5, 2.42] {
            let expected = ((n - 1.0) / (n + 1.0)).powi(2);
            assert!((fresnel_dielectric(1.0, 1.0, n) - expected).abs() < 1e-15);
            assert!((fresnel_dielectric(1.0, n, 1.0) - expected).abs() < 1e-15);
        }
        // Glass n = 1.5: 4 %.
        assert!((fresnel_dielectric(1.0, 1.0, 1.5) - 0.04).abs() < 1e-15);
    }

    #[test]
    fn brewster_angle_zeroes_p_polarisation() {
        // tan θ_B = n_t / n_i; there r_p = 0 and r_s² is Born & Wolf's value
        // sin²(θ_i − θ_t)/sin²(θ_i + θ_t) with θ_i + θ_t = 90°, i.e. cos²(2θ_B)… for
        // n = 1.5: θ_B = 56.31°, R_s = 0.1479 (Hecht, Optics, Fig. 4.49).
        let n = 1.5f64;
        let theta_b = n.atan();
        let (rs, rp) = fresnel_amplitudes(theta_b.cos(), 1.0, n).unwrap();
        assert!(rp.abs() < 1e-15, "{rp}");
        let theta_t = (theta_b.sin() / n).asin();
        let rs_exact = (theta_b - theta_t).sin() / (theta_b + theta_t).sin();
        assert!((rs.abs() - rs_exact.abs()).abs() < 1e-14);
        assert!((rs * rs - 0.1479).abs() < 5e-4, "{}", rs * rs);
    }

    #[test]
    fn fresnel_matches_hecht_table_and_total_internal_reflection() {
        // n = 1.5 at 45°: R_s = 0.0920, R_p = 0.00847 (Hecht; from Fresnel's equations).
        let (rs, rp) = fresnel_amplitudes((45f64).to_radians().cos(), 1.0, 1.5).unwrap();
        assert!((rs * rs - 0.09202).abs() < 1e-4, "{}", rs * rs);
        assert!((rp * rp - 0.008467).abs() < 1e-5, "{}", rp * rp);
        // Critical angle asin(1/1.5) = 41.81°: beyond it, total internal reflection.
        let crit = (1.0f64 / 1.5).asin();
        assert_eq!(fresnel_dielectric((crit + 1e-6).cos(), 1.5, 1.0), 1.0);
        assert!(fresnel_dielectric((crit - 1e-3).cos(), 1.5, 1.0) < 1.0);
        assert!(
            refract(
                DVec3::new((crit + 1e-6).sin(), 0.0, (crit + 1e-6).cos()),
                DVec3::Z,
                1.5
            )
            .is_none()
        );
    }

    #[test]
    fn refraction_obeys_snell() {
        let theta = 0.7f64;
        let v = DVec3::new(theta.sin(), 0.0, theta.cos());
        let t = refract(v, DVec3::Z, 1.0 / 1.5).unwrap();
        let sin_t = (t.x * t.x + t.y * t.y).sqrt();
        assert!((sin_t * 1.5 - theta.sin()).abs() < 1e-15);
        assert!(t.z < 0.0 && t.x < 0.0);
    }

    #[test]
    fn ggx_is_normalised() {
        // ∫ D(h) cos θ_h dω_h = 1 (Walter et al. eq. 4), by midpoint quadrature in cos θ.
        for r in [0.2, 0.5, 1.0] {
            let g = Ggx::from_roughness(r);
            let n = 200_000;
            let mut sum = 0.0;
            for i in 0..n {
                let c = (i as f64 + 0.5) / n as f64;
                let h = DVec3::new((1.0 - c * c).sqrt(), 0.0, c);
                sum += g.d(h) * c * 2.0 * PI / n as f64;
            }
            assert!((sum - 1.0).abs() < 2e-3, "roughness {r}: {sum}");
        }
    }

    #[test]
    fn frame_is_orthonormal() {
        for n in [DVec3::Z, -DVec3::Z, DVec3::new(0.3, -0.4, 0.5).normalize()] {
            let f = Frame::new(n);
            assert!(f.s.dot(f.t).abs() < 1e-15 && f.s.dot(f.n).abs() < 1e-15);
            assert!((f.s.cross(f.t) - f.n).length() < 1e-14);
            let v = DVec3::new(0.1, 0.2, 0.3);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-15);
        }
    }

    #[test]
    fn beer_halves_at_the_reference_distance() {
        let t = beer_transmittance(DVec3::new(0.5, 1.0, 0.25), 2.0, 2.0);
        assert!((t - DVec3::new(0.5, 1.0, 0.25)).length() < 1e-15);
        let t = beer_transmittance(DVec3::splat(0.5), 2.0, 4.0);
        assert!((t.x - 0.25).abs() < 1e-15);
    }
}
