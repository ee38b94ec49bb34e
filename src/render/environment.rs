//! The environment light: radiance arriving from infinitely far away in every direction
//! a ray leaves the scene by (a sky). Uniform (`color · radiance`), or a two-colour
//! gradient in the height of the direction: `horizon` at and below the horizon (z ≤ 0),
//! blending linearly in `dir.z` to `zenith` straight up, both multiplied by
//! `color · radiance`. Several environment lights add up.
//!
//! Sampled from a shading point with normal `n` by a cosine-weighted direction about `n`
//! (density `max(cos θ, 0) / π`, PBRT 4th ed. §A.5.3): for a uniform sky over a Lambertian
//! surface it is the product of the integrand's factors, and for MIS it is the density a
//! BSDF-sampled ray that escapes evaluates (with the normal of the vertex it left).
//!
//! Knows the scene's lights; nothing of the solid or of integrators.

use glam::DVec3;
use std::f64::consts::PI;

use crate::scene::{Emission, Light, LightShape};

use super::lights::LightError;
use super::optics::{Frame, cosine_hemisphere};

/// The sky, in render units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// Radiance from straight up.
    pub zenith: DVec3,
    /// Radiance from the horizon and below.
    pub horizon: DVec3,
}

impl Environment {
    /// The sum of the environment lights among `lights` (`None` if there is none); the
    /// index of a light in errors is its index in `lights`.
    pub fn from_lights(lights: &[Light]) -> Result<Option<Environment>, LightError> {
        let mut env: Option<Environment> = None;
        for (index, light) in lights.iter().enumerate() {
            let LightShape::Environment { gradient } = &light.shape else {
                continue;
            };
            let err = |message: &str| LightError {
                index,
                message: message.to_string(),
            };
            let Emission::Radiance(l) = light.emission else {
                return Err(err("an environment light takes radiance, not power"));
            };
            if !(l >= 0.0 && l.is_finite()) {
                return Err(err("the radiance must be finite and not negative"));
            }
            let base = light.color * l;
            let (zenith, horizon) = match gradient {
                Some((z, h)) => (base * *z, base * *h),
                None => (base, base),
            };
            let e = env.get_or_insert(Environment {
                zenith: DVec3::ZERO,
                horizon: DVec3::ZERO,
            });
            e.zenith += zenith;
            e.horizon += horizon;
        }
        Ok(env)
    }

    /// Radiance arriving along `-dir` from direction `dir` (unit).
    pub fn radiance(&self, dir: DVec3) -> DVec3 {
        if self.zenith == self.horizon {
            return self.zenith;
        }
        let t = dir.z.clamp(0.0, 1.0);
        self.horizon + (self.zenith - self.horizon) * t
    }

    /// A direction about the unit normal `n`, `(u, v)` in [0, 1)², with its density per
    /// solid angle.
    pub fn sample(&self, n: DVec3, u: f64, v: f64) -> (DVec3, f64) {
        let local = cosine_hemisphere(u, v);
        let wi = Frame::new(n).to_world(local).normalize();
        (wi, local.z / PI)
    }

    /// The density with which [`sample`](Self::sample) about `n` picks `wi` (unit).
    pub fn pdf(&self, n: DVec3, wi: DVec3) -> f64 {
        n.dot(wi).max(0.0) / PI
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sky(gradient: Option<(DVec3, DVec3)>, emission: Emission) -> Light {
        Light {
            shape: LightShape::Environment { gradient },
            color: DVec3::new(1.0, 0.5, 0.25),
            emission,
        }
    }

    #[test]
    fn skies_add_and_the_gradient_blends_in_height() {
        let lights = [
            sky(None, Emission::Radiance(2.0)),
            sky(
                Some((DVec3::new(0.0, 0.0, 1.0), DVec3::ONE)),
                Emission::Radiance(1.0),
            ),
        ];
        let e = Environment::from_lights(&lights).unwrap().unwrap();
        let c = DVec3::new(1.0, 0.5, 0.25);
        assert_eq!(
            e.radiance(DVec3::Z),
            2.0 * c + c * DVec3::new(0.0, 0.0, 1.0)
        );
        assert_eq!(e.radiance(-DVec3::Z), 3.0 * c);
        let mid = e.radiance(DVec3::new(0.6, 0.0, 0.8));
        let want = 2.0 * c + c * (DVec3::ONE + (DVec3::new(-1.0, -1.0, 0.0)) * 0.8);
        assert!((mid - want).length() < 1e-15, "{mid} vs {want}");
        assert!(Environment::from_lights(&[sky(None, Emission::Power(1.0))]).is_err());
    }

    #[test]
    fn cosine_samples_have_the_density_pdf_reports() {
        let e = Environment {
            zenith: DVec3::ONE,
            horizon: DVec3::ONE,
        };
        let n = DVec3::new(0.0, 0.6, 0.8);
        for (u, v) in [(0.1, 0.9), (0.5, 0.5), (0.93, 0.27)] {
            let (wi, pdf) = e.sample(n, u, v);
            assert!((wi.length() - 1.0).abs() < 1e-12);
            assert!((e.pdf(n, wi) - pdf).abs() < 1e-12);
            assert!(pdf > 0.0);
        }
    }
}
