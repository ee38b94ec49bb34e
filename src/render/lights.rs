//! Lights ready for rendering: every local `scene::Light` converted to what the
//! integrators use (intensity for point and spot lights, emitted radiance for area
//! lights), with sampling by solid angle from a shading point, the matching density, and
//! ray intersection (area lights are visible to the camera and end paths that hit them).
//! The sky is built apart ([`super::environment`]), and so are emissive solids
//! ([`super::solid_lights`]).
//!
//! Power → radiance, for a Lambertian emitter of area A whose radiance is the same in every
//! direction it emits (Φ = π·L·A per emitting side): one-sided rectangle or disk
//! `L = Φ / (π A)`; two-sided `L = Φ / (2π A)`; sphere (A = 4πr²) `L = Φ / (4π² r²)`. Point
//! light: intensity `I = Φ / 4π`. Spot: `I = Φ / (2π (1 − (cos θ_inner + cos θ_outer)/2))`
//! with a smoothstep fall-off in cos θ between the inner and outer angles (PBRT 4th ed.,
//! §12.1.2, whose power normalisation this is). Colour multiplies each channel.
//!
//! The default studio rig (when the scene names no light): a key and a fill rectangle and a
//! rim light, sized and placed from the bounding box, powered so that a surface facing the
//! key receives an irradiance of about π (a white Lambertian surface then has radiance ≈ 1
//! whatever the model's scale).
//!
//! Sources: PBRT 4th ed. §12 (lights), §6.2 and §12.2 (sampling shapes). Knows nothing of
//! the solid.

// `!(x > y)` is deliberate: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec3;
use std::f64::consts::PI;

use crate::csg::bounds::Aabb3;
use crate::scene::{Emission, Light, LightShape};
use crate::trace::Ray;

use super::optics::{Frame, concentric_disk, uniform_cone};

/// What a light is, with its emission in render units.
#[derive(Debug, Clone)]
pub enum Emitter {
    Point {
        position: DVec3,
        intensity: DVec3,
    },
    Spot {
        position: DVec3,
        direction: DVec3,
        cos_inner: f64,
        cos_outer: f64,
        intensity: DVec3,
    },
    Rectangle {
        corner: DVec3,
        edge_u: DVec3,
        edge_v: DVec3,
        /// Unit `edge_u × edge_v`.
        normal: DVec3,
        area: f64,
        two_sided: bool,
        radiance: DVec3,
    },
    Disk {
        center: DVec3,
        frame: Frame,
        radius: f64,
        two_sided: bool,
        radiance: DVec3,
    },
    Sphere {
        center: DVec3,
        radius: f64,
        radiance: DVec3,
    },
}

/// A light sample seen from a shading point.
#[derive(Debug, Clone, Copy)]
pub struct LightSample {
    /// Unit direction from the shading point toward the light.
    pub wi: DVec3,
    pub distance: f64,
    /// Radiance arriving along `-wi` (for delta lights: intensity / distance², and `pdf`
    /// is 1).
    pub radiance: DVec3,
    /// Density per unit solid angle (1 for delta lights).
    pub pdf: f64,
    pub delta: bool,
}

/// Where a ray meets an area light.
#[derive(Debug, Clone, Copy)]
pub struct LightHit {
    pub t: f64,
    pub radiance: DVec3,
}

/// A light that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("light {index}: {message}")]
pub struct LightError {
    pub index: usize,
    pub message: String,
}

impl Emitter {
    /// Converts a scene light (module docs for the power conventions).
    pub fn from_light(index: usize, light: &Light) -> Result<Emitter, LightError> {
        let err = |message: &str| LightError {
            index,
            message: message.to_string(),
        };
        let (amount, is_power) = match light.emission {
            Emission::Power(p) => (p, true),
            Emission::Radiance(r) => (r, false),
        };
        if !(amount >= 0.0 && amount.is_finite()) {
            return Err(err("power and radiance must be finite and not negative"));
        }
        let color = light.color * amount;
        let area_radiance = |area: f64, sides: f64| {
            if is_power {
                color / (PI * area * sides)
            } else {
                color
            }
        };
        Ok(match &light.shape {
            LightShape::Point { position } => {
                if !is_power {
                    return Err(err("a point light takes power, not radiance"));
                }
                Emitter::Point {
                    position: *position,
                    intensity: color / (4.0 * PI),
                }
            }
            LightShape::Spot {
                position,
                direction,
                inner_angle,
                outer_angle,
            } => {
                if !is_power {
                    return Err(err("a spot light takes power, not radiance"));
                }
                let direction = direction.normalize_or_zero();
                if direction == DVec3::ZERO {
                    return Err(err("the spot light's direction is zero"));
                }
                let cos_outer = outer_angle.to_radians().cos();
                let cos_inner = inner_angle.min(*outer_angle).to_radians().cos();
                let solid = 2.0 * PI * (1.0 - 0.5 * (cos_inner + cos_outer));
                Emitter::Spot {
                    position: *position,
                    direction,
                    cos_inner,
                    cos_outer,
                    intensity: color / solid.max(1e-12),
                }
            }
            LightShape::Rectangle {
                corner,
                edge_u,
                edge_v,
                two_sided,
            } => {
                let c = edge_u.cross(*edge_v);
                let area = c.length();
                if !(area > 0.0) {
                    return Err(err("the rectangle has no area"));
                }
                Emitter::Rectangle {
                    corner: *corner,
                    edge_u: *edge_u,
                    edge_v: *edge_v,
                    normal: c / area,
                    area,
                    two_sided: *two_sided,
                    radiance: area_radiance(area, if *two_sided { 2.0 } else { 1.0 }),
                }
            }
            LightShape::Disk {
                center,
                normal,
                radius,
                two_sided,
            } => {
                let n = normal.normalize_or_zero();
                if n == DVec3::ZERO || !(*radius > 0.0) {
                    return Err(err("the disk needs a radius > 0 and a non-zero normal"));
                }
                let area = PI * radius * radius;
                Emitter::Disk {
                    center: *center,
                    frame: Frame::new(n),
                    radius: *radius,
                    two_sided: *two_sided,
                    radiance: area_radiance(area, if *two_sided { 2.0 } else { 1.0 }),
                }
            }
            LightShape::Sphere { center, radius } => {
                if !(*radius > 0.0) {
                    return Err(err("the sphere light needs a radius > 0"));
                }
                Emitter::Sphere {
                    center: *center,
                    radius: *radius,
                    radiance: area_radiance(4.0 * PI * radius * radius, 1.0),
                }
            }
            // The world builds the sky apart (`super::environment`).
            LightShape::Environment { .. } => {
                return Err(err("an environment is not a local light"));
            }
        })
    }

    pub fn is_delta(&self) -> bool {
        matches!(self, Emitter::Point { .. } | Emitter::Spot { .. })
    }

    /// Samples the light from `p` with `(u, v)` in [0, 1)² (stratify them for soft
    /// shadows); `None` when the sample carries no light (behind a one-sided emitter).
    pub fn sample(&self, p: DVec3, u: f64, v: f64) -> Option<LightSample> {
        match self {
            Emitter::Point {
                position,
                intensity,
            } => delta_sample(p, *position, *intensity),
            Emitter::Spot {
                position,
                direction,
                cos_inner,
                cos_outer,
                intensity,
            } => {
                let s = delta_sample(p, *position, *intensity)?;
                let cos = (-s.wi).dot(*direction);
                let k = smoothstep(*cos_outer, *cos_inner, cos);
                (k > 0.0).then_some(LightSample {
                    radiance: s.radiance * k,
                    ..s
                })
            }
            Emitter::Rectangle {
                corner,
                edge_u,
                edge_v,
                normal,
                area,
                two_sided,
                radiance,
            } => {
                let q = *corner + *edge_u * u + *edge_v * v;
                area_sample(p, q, *normal, *area, *two_sided, *radiance)
            }
            Emitter::Disk {
                center,
                frame,
                radius,
                two_sided,
                radiance,
            } => {
                let (dx, dy) = concentric_disk(u, v);
                let q = *center + frame.to_world(DVec3::new(dx, dy, 0.0) * *radius);
                area_sample(p, q, frame.n, PI * radius * radius, *two_sided, *radiance)
            }
            Emitter::Sphere {
                center,
                radius,
                radiance,
            } => {
                let to_c = *center - p;
                let d2 = to_c.length_squared();
                let r2 = radius * radius;
                if d2 <= r2 {
                    return None; // Inside the emitter: it lights nothing here.
                }
                let d = d2.sqrt();
                let cos_max = (1.0 - r2 / d2).max(0.0).sqrt();
                let frame = Frame::new(to_c / d);
                let wi = frame.to_world(uniform_cone(u, v, cos_max)).normalize();
                let t = sphere_hit(p, wi, *center, *radius)?;
                Some(LightSample {
                    wi,
                    distance: t,
                    radiance: *radiance,
                    pdf: 1.0 / (2.0 * PI * (1.0 - cos_max)),
                    delta: false,
                })
            }
        }
    }

    /// The nearest crossing of an area light by `ray` (unit direction) with `t` in
    /// `(t_min, t_max)`, with the radiance it sends back along the ray.
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LightHit> {
        let (t, radiance) = match self {
            Emitter::Point { .. } | Emitter::Spot { .. } => return None,
            Emitter::Rectangle {
                corner,
                edge_u,
                edge_v,
                normal,
                two_sided,
                radiance,
                ..
            } => {
                let den = ray.dir.dot(*normal);
                if den == 0.0 {
                    return None;
                }
                let t = (*corner - ray.origin).dot(*normal) / den;
                let q = ray.at(t) - *corner;
                // Coordinates in the (possibly skew) edge basis.
                let (uu, uv, vv) = (
                    edge_u.dot(*edge_u),
                    edge_u.dot(*edge_v),
                    edge_v.dot(*edge_v),
                );
                let (qu, qv) = (q.dot(*edge_u), q.dot(*edge_v));
                let det = uu * vv - uv * uv;
                let s = (qu * vv - qv * uv) / det;
                let r = (qv * uu - qu * uv) / det;
                if !(0.0..=1.0).contains(&s) || !(0.0..=1.0).contains(&r) {
                    return None;
                }
                let front = den < 0.0;
                (t, facing_radiance(front, *two_sided, *radiance))
            }
            Emitter::Disk {
                center,
                frame,
                radius,
                two_sided,
                radiance,
            } => {
                let den = ray.dir.dot(frame.n);
                if den == 0.0 {
                    return None;
                }
                let t = (*center - ray.origin).dot(frame.n) / den;
                if (ray.at(t) - *center).length_squared() > radius * radius {
                    return None;
                }
                let front = den < 0.0;
                (t, facing_radiance(front, *two_sided, *radiance))
            }
            Emitter::Sphere {
                center,
                radius,
                radiance,
            } => {
                let oc = ray.origin - *center;
                if oc.length_squared() <= radius * radius {
                    return None;
                }
                (
                    sphere_hit(ray.origin, ray.dir, *center, *radius)?,
                    *radiance,
                )
            }
        };
        (t > t_min && t < t_max).then_some(LightHit { t, radiance })
    }

    /// The solid-angle density with which [`sample`](Self::sample) from `p` picks the
    /// direction `wi` that meets this light at distance `t` (0 for delta lights).
    pub fn pdf(&self, p: DVec3, wi: DVec3, t: f64) -> f64 {
        match self {
            Emitter::Point { .. } | Emitter::Spot { .. } => 0.0,
            Emitter::Rectangle { normal, area, .. } => area_pdf(wi, t, *normal, *area),
            Emitter::Disk { frame, radius, .. } => area_pdf(wi, t, frame.n, PI * radius * radius),
            Emitter::Sphere { center, radius, .. } => {
                let d2 = (*center - p).length_squared();
                let r2 = radius * radius;
                if d2 <= r2 {
                    return 0.0;
                }
                let cos_max = (1.0 - r2 / d2).max(0.0).sqrt();
                1.0 / (2.0 * PI * (1.0 - cos_max))
            }
        }
    }

    /// Total emitted power (sum over channels), for reporting and for choosing lights in
    /// proportion to it ([`super::light_choice`]).
    pub fn power(&self) -> f64 {
        let sum = |c: DVec3| c.x + c.y + c.z;
        match self {
            Emitter::Point { intensity, .. } => 4.0 * PI * sum(*intensity),
            Emitter::Spot {
                intensity,
                cos_inner,
                cos_outer,
                ..
            } => 2.0 * PI * (1.0 - 0.5 * (cos_inner + cos_outer)) * sum(*intensity),
            Emitter::Rectangle {
                area,
                two_sided,
                radiance,
                ..
            } => PI * area * if *two_sided { 2.0 } else { 1.0 } * sum(*radiance),
            Emitter::Disk {
                radius,
                two_sided,
                radiance,
                ..
            } => PI * PI * radius * radius * if *two_sided { 2.0 } else { 1.0 } * sum(*radiance),
            Emitter::Sphere {
                radius, radiance, ..
            } => 4.0 * PI * PI * radius * radius * sum(*radiance),
        }
    }
}

fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    if a == b {
        return if x >= a { 1.0 } else { 0.0 };
    }
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn delta_sample(p: DVec3, position: DVec3, intensity: DVec3) -> Option<LightSample> {
    let d = position - p;
    let d2 = d.length_squared();
    if !(d2 > 0.0) {
        return None;
    }
    let distance = d2.sqrt();
    Some(LightSample {
        wi: d / distance,
        distance,
        radiance: intensity / d2,
        pdf: 1.0,
        delta: true,
    })
}

fn area_sample(
    p: DVec3,
    q: DVec3,
    normal: DVec3,
    area: f64,
    two_sided: bool,
    radiance: DVec3,
) -> Option<LightSample> {
    let d = q - p;
    let d2 = d.length_squared();
    if !(d2 > 0.0) {
        return None;
    }
    let distance = d2.sqrt();
    let wi = d / distance;
    let cos_l = -wi.dot(normal);
    if cos_l <= 0.0 && !two_sided || cos_l == 0.0 {
        return None;
    }
    Some(LightSample {
        wi,
        distance,
        radiance,
        pdf: d2 / (cos_l.abs() * area),
        delta: false,
    })
}

fn area_pdf(wi: DVec3, t: f64, normal: DVec3, area: f64) -> f64 {
    let cos = wi.dot(normal).abs();
    if cos == 0.0 {
        0.0
    } else {
        t * t / (cos * area)
    }
}

/// The nearer positive root of a ray (unit direction) against a sphere.
fn sphere_hit(o: DVec3, d: DVec3, c: DVec3, r: f64) -> Option<f64> {
    let oc = o - c;
    let b = oc.dot(d);
    let disc = b * b - (oc.length_squared() - r * r);
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let t0 = -b - s;
    let t1 = -b + s;
    if t0 > 0.0 {
        Some(t0)
    } else if t1 > 0.0 {
        Some(t1)
    } else {
        None
    }
}

/// The default studio rig for a model with this bounding box (module docs).
pub fn studio_rig(bbox: &Aabb3) -> Vec<Light> {
    let (center, radius) = if bbox.is_empty() {
        (DVec3::ZERO, 1.0)
    } else {
        let r = 0.5 * (bbox.max - bbox.min).length();
        ((bbox.min + bbox.max) * 0.5, if r > 0.0 { r } else { 1.0 })
    };
    let panel = |dir: DVec3, distance: f64, size: f64, irradiance: f64, color: DVec3| {
        let n = -dir.normalize(); // emits toward the model
        let frame = Frame::new(n);
        let c = center + dir.normalize() * distance;
        let (eu, ev) = (frame.s * size, frame.t * size);
        // One-sided panel: on-axis irradiance ≈ Φ / (π d²) → Φ = E π d².
        let power = irradiance * PI * distance * distance;
        Light {
            shape: LightShape::Rectangle {
                corner: c - 0.5 * (eu + ev),
                edge_u: eu,
                edge_v: ev,
                two_sided: false,
            },
            color,
            emission: Emission::Power(power),
        }
    };
    let d = 4.0 * radius;
    vec![
        panel(
            DVec3::new(-0.6, -1.0, 1.1),
            d,
            1.5 * radius,
            PI,
            DVec3::new(1.0, 0.97, 0.92),
        ),
        panel(
            DVec3::new(1.2, -0.6, 0.4),
            d,
            2.0 * radius,
            0.35 * PI,
            DVec3::new(0.9, 0.95, 1.0),
        ),
        panel(
            DVec3::new(0.3, 1.2, 0.9),
            d,
            1.0 * radius,
            0.5 * PI,
            DVec3::ONE,
        ),
    ]
}

/// What a flat emitter sends toward a ray that meets its front (or back) side.
fn facing_radiance(front: bool, two_sided: bool, radiance: DVec3) -> DVec3 {
    if front || two_sided {
        radiance
    } else {
        DVec3::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(two_sided: bool) -> Light {
        Light {
            shape: LightShape::Rectangle {
                corner: DVec3::new(-1.0, -2.0, 0.0),
                edge_u: DVec3::new(2.0, 0.0, 0.0),
                edge_v: DVec3::new(0.0, 4.0, 0.0),
                two_sided,
            },
            color: DVec3::new(1.0, 0.5, 0.25),
            emission: Emission::Power(80.0),
        }
    }

    #[test]
    fn power_round_trips_through_radiance() {
        for light in [
            rect(false),
            rect(true),
            Light {
                shape: LightShape::Sphere {
                    center: DVec3::ZERO,
                    radius: 0.3,
                },
                color: DVec3::ONE,
                emission: Emission::Power(10.0),
            },
            Light {
                shape: LightShape::Disk {
                    center: DVec3::ZERO,
                    normal: DVec3::X,
                    radius: 2.0,
                    two_sided: false,
                },
                color: DVec3::ONE,
                emission: Emission::Power(10.0),
            },
        ] {
            let e = Emitter::from_light(0, &light).unwrap();
            let expected = match light.emission {
                Emission::Power(p) => p * (light.color.x + light.color.y + light.color.z),
                _ => unreachable!(),
            };
            assert!((e.power() - expected).abs() < 1e-12 * expected, "{e:?}");
        }
        // One-sided 8 m² panel of 80 W: L = 80 / (8π) per unit colour.
        if let Emitter::Rectangle { radiance, .. } = Emitter::from_light(0, &rect(false)).unwrap() {
            assert!((radiance.x - 80.0 / (8.0 * PI)).abs() < 1e-12);
        }
    }

    #[test]
    fn area_sampling_estimates_the_irradiance_of_a_disk() {
        // Irradiance on-axis at height h under a disk of radius R and radiance L:
        // E = π L R² / (h² + R²). Monte Carlo with stratified samples, 1 % tolerance
        // (64×64 strata; the integrand is smooth, the error is far below that).
        let light = Light {
            shape: LightShape::Disk {
                center: DVec3::new(0.0, 0.0, 2.0),
                normal: -DVec3::Z,
                radius: 1.5,
                two_sided: false,
            },
            color: DVec3::ONE,
            emission: Emission::Radiance(3.0),
        };
        let e = Emitter::from_light(0, &light).unwrap();
        let n = 64;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (u, v) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                let s = e.sample(DVec3::ZERO, u, v).unwrap();
                sum += s.radiance.x * s.wi.z / s.pdf;
                let hit = e
                    .intersect(&Ray::new(DVec3::ZERO, s.wi), 0.0, f64::INFINITY)
                    .unwrap();
                assert!((hit.t - s.distance).abs() < 1e-12);
                assert!((e.pdf(DVec3::ZERO, s.wi, hit.t) - s.pdf).abs() < 1e-9 * s.pdf);
            }
        }
        let est = sum / (n * n) as f64;
        let exact = PI * 3.0 * 2.25 / (4.0 + 2.25);
        assert!((est - exact).abs() < 0.01 * exact, "{est} vs {exact}");
    }

    #[test]
    fn sphere_light_cone_sampling_gives_its_irradiance() {
        // A sphere of radiance L seen from distance d subtends a cap; the irradiance on a
        // surface facing it is E = π L (r/d)² (the sphere acts as a point of intensity
        // π r² L). Tolerance 0.5 % with 128×128 strata.
        let light = Light {
            shape: LightShape::Sphere {
                center: DVec3::new(0.0, 0.0, 5.0),
                radius: 1.0,
            },
            color: DVec3::ONE,
            emission: Emission::Radiance(2.0),
        };
        let e = Emitter::from_light(0, &light).unwrap();
        let n = 128;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (u, v) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                let s = e.sample(DVec3::ZERO, u, v).unwrap();
                sum += s.radiance.x * s.wi.z / s.pdf;
            }
        }
        let est = sum / (n * n) as f64;
        let exact = PI * 2.0 / 25.0;
        assert!((est - exact).abs() < 0.005 * exact, "{est} vs {exact}");
    }

    #[test]
    fn one_sided_rectangle_is_dark_behind() {
        let e = Emitter::from_light(0, &rect(false)).unwrap();
        // The panel emits toward +z (u × v); a point below sees its back.
        assert!(e.sample(DVec3::new(0.0, 0.0, -1.0), 0.5, 0.5).is_none());
        assert!(e.sample(DVec3::new(0.0, 0.0, 1.0), 0.5, 0.5).is_some());
        let two = Emitter::from_light(0, &rect(true)).unwrap();
        assert!(two.sample(DVec3::new(0.0, 0.0, -1.0), 0.5, 0.5).is_some());
    }

    #[test]
    fn studio_key_light_gives_about_pi_at_the_centre() {
        // The key panel faces the model's centre from distance d = 4r with side a = 1.5r.
        // Exact on-axis irradiance of a square of radiance L (four corner form factors,
        // F = (1/2π)[X/√(1+X²)·atan(Y/√(1+X²)) + Y/√(1+Y²)·atan(X/√(1+Y²))], X = Y = a/2d):
        // E = 4πL·F. The rig's design value π uses the small-panel limit Φ/(πd²), which
        // the finite panel undershoots by a few percent (X = 0.1875: 3.3 %).
        let bbox = Aabb3::new(DVec3::splat(-1.0), DVec3::splat(1.0));
        let rig = studio_rig(&bbox);
        let e = Emitter::from_light(0, &rig[0]).unwrap();
        let Emitter::Rectangle {
            normal, radiance, ..
        } = &e
        else {
            panic!("key light is a rectangle")
        };
        let n = 64;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (u, v) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                let ls = e.sample(DVec3::ZERO, u, v).unwrap();
                sum += ls.radiance.x * ls.wi.dot(-*normal) / ls.pdf;
            }
        }
        let est = sum / (n * n) as f64;
        let x: f64 = 1.5 / 8.0;
        let s1 = (1.0 + x * x).sqrt();
        let f = (x / s1 * (x / s1).atan()) / PI;
        let exact = 4.0 * PI * radiance.x * f;
        assert!((est - exact).abs() < 0.01 * exact, "{est} vs {exact}");
        assert!((exact - PI).abs() < 0.05 * PI, "{exact}");
    }
}
