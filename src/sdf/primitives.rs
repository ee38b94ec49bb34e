//! Signed distance of each primitive in its local frame (negative inside), and the factor
//! that carries a local distance into the world.
//!
//! Sources: Quilez's distance functions (iquilezles.org/articles/distfunctions) for the
//! sphere, the box and the extrusion of a 2D distance; the cone frustum is the revolution
//! of its (r, z) trapezoid, measured to the three edges that are surface (the edge on the
//! axis is not). Exact, inside and outside:
//! * sphere, box, cylinder and cone frustum (either radius 0: a cone, the apex a vertex);
//! * `linear_extrude` without twist and with scale 1: the 2D distance `d` and the slab
//!   distance `w = |z − h/2| − h/2` combined as `min(max(d, w), 0) + |max((d, w), 0)|`
//!   (exact when `d` is, a bound for 2D booleans);
//! * `rotate_extrude` of a full turn: the 2D distance at `(√(x² + y²), z)`, with the
//!   profile's edges on the axis left out (they are inside the solid); of a partial angle
//!   α: inside the wedge `0 ≤ φ ≤ α` the 2D distance, limited inside by the distance to
//!   the two end half-planes; outside it the distance to the nearer end face (the profile
//!   standing in the half-plane at angle 0 or α), because every point of the solid is
//!   nearest at the end angle closest to the point's own.
//!
//! `linear_extrude` with twist or scale has no closed form. Its slice at height fraction
//! t is the profile mapped by `A(t) = S(t)·R(−twist·t)`; `G(x, t)`, the (per-leaf exact)
//! 2D distance of `(x, y)` to that slice, is 1-Lipschitz in (x, y), and in t it changes no
//! faster than the slice's boundary moves: `|∂G/∂t| ≤ ρ·‖A′(t)‖`, with ρ the profile's
//! radius. So `G` is K-Lipschitz in space with `K = √(1 + (ρ·max‖A′‖ / h)²)`, and the
//! field `max(G/K, w)` is 1-Lipschitz, zero on the surface, negative exactly inside:
//! a lower bound on the true distance. `max‖A′‖` is `√((s − 1)² + max(1, s)²·τ²)` for a
//! uniform top scale s and twist τ (radians), and `max|sᵢ − 1| + max(1, sx, sy)·|τ|`
//! otherwise.
//!
//! Nothing here knows about files, the language, ray tracing or rendering.

use glam::{DMat2, DMat3, DVec2, DVec3};

use super::polyhedron::Mesh;
use super::profile::{Profile, segment_dist2};
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::{LoweredTree, Primitive};

/// A primitive's distance function in its local frame.
#[derive(Debug, Clone)]
pub(crate) enum Local {
    Sphere { r: f64 },
    Box { half: DVec3 },
    Frustum { h: f64, r1: f64, r2: f64 },
    Polyhedron(Box<Mesh>),
    Linear(Box<Linear>),
    Revolve(Box<Revolve>),
}

#[derive(Debug, Clone)]
pub(crate) struct Linear {
    h: f64,
    profile: Profile,
    /// None: no twist and scale 1 (exact).
    warp: Option<Warp>,
}

#[derive(Debug, Clone)]
struct Warp {
    /// Radians over the whole height.
    twist: f64,
    scale: DVec2,
    /// The Lipschitz constant K of the slice distance (module docs).
    k: f64,
}

#[derive(Debug, Clone)]
pub(crate) struct Revolve {
    profile: Profile,
    /// Radians, in (0, 2π].
    angle: f64,
    full: bool,
}

impl Local {
    pub(crate) fn new(tree: &LoweredTree, p: &Primitive) -> Local {
        match p {
            Primitive::Sphere { r } => Local::Sphere { r: *r },
            Primitive::Box { size } => Local::Box { half: *size * 0.5 },
            Primitive::Cylinder { h, r1, r2 } => Local::Frustum {
                h: *h,
                r1: *r1,
                r2: *r2,
            },
            Primitive::Polyhedron { points, faces } => {
                Local::Polyhedron(Box::new(Mesh::new(points, faces)))
            }
            Primitive::LinearExtrude {
                height,
                twist,
                scale,
                profile,
                ..
            } => {
                let profile = Profile::new(tree, *profile, false);
                let warp = (*twist != 0.0 || *scale != DVec2::ONE).then(|| {
                    let tau = twist.to_radians();
                    let big = 1f64.max(scale.max_element());
                    let rate = if scale.x == scale.y {
                        ((scale.x - 1.0).powi(2) + (big * tau).powi(2)).sqrt()
                    } else {
                        (*scale - DVec2::ONE).abs().max_element() + big * tau.abs()
                    };
                    let l = profile.radius * rate / height;
                    Warp {
                        twist: tau,
                        scale: *scale,
                        k: (1.0 + l * l).sqrt(),
                    }
                });
                Local::Linear(Box::new(Linear {
                    h: *height,
                    profile,
                    warp,
                }))
            }
            Primitive::RotateExtrude { angle, profile } => Local::Revolve(Box::new(Revolve {
                profile: Profile::new(tree, *profile, true),
                angle: angle.min(360.0).to_radians(),
                full: *angle >= 360.0,
            })),
        }
    }

    /// True if [`Local::distance`] is the exact signed distance: not a twisted or scaled
    /// extrusion, and no 2D booleans in a profile.
    pub(crate) fn exact(&self) -> bool {
        match self {
            Local::Linear(l) => l.warp.is_none() && l.profile.is_leaf(),
            Local::Revolve(r) => r.profile.is_leaf(),
            _ => true,
        }
    }

    /// The radius of a sphere.
    pub(crate) fn sphere_radius(&self) -> Option<f64> {
        match self {
            Local::Sphere { r } => Some(*r),
            _ => None,
        }
    }

    pub(crate) fn distance(&self, p: DVec3) -> f64 {
        match self {
            Local::Sphere { r } => p.length() - r,
            Local::Box { half } => box_distance(p, *half),
            Local::Frustum { h, r1, r2 } => frustum(p, *h, *r1, *r2),
            Local::Polyhedron(m) => m.distance(p),
            Local::Linear(l) => l.distance(p),
            Local::Revolve(r) => r.distance(p),
        }
    }
}

/// Quilez's exact box distance, half sizes `h`, centred.
#[inline]
pub(crate) fn box_distance(p: DVec3, h: DVec3) -> f64 {
    let q = p.abs() - h;
    q.max(DVec3::ZERO).length() + q.max_element().min(0.0)
}

/// The exact signed distance of an axis-aligned box.
pub(crate) fn aabb_distance(p: DVec3, b: &Aabb3) -> f64 {
    box_distance(p - b.center(), b.size() * 0.5)
}

/// The cone frustum along +z from z = 0 (radius r1) to z = h (radius r2): the distance in
/// (ρ, z) to its bottom, side and top edges; inside when 0 ≤ z ≤ h and ρ ≤ r(z).
fn frustum(p: DVec3, h: f64, r1: f64, r2: f64) -> f64 {
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    if r1 == r2 {
        // A cylinder: Quilez's exact capped cylinder, the extrusion of a disc.
        return extrusion(rho - r1, (p.z - 0.5 * h).abs() - 0.5 * h);
    }
    let q = DVec2::new(rho, p.z);
    let (b0, b1) = (DVec2::ZERO, DVec2::new(r1, 0.0));
    let (t0, t1) = (DVec2::new(r2, h), DVec2::new(0.0, h));
    let d2 = segment_dist2(q, b0, b1)
        .min(segment_dist2(q, b1, t0))
        .min(segment_dist2(q, t0, t1));
    let inside = h > 0.0 && q.y > 0.0 && q.y < h && q.x < r1 + (r2 - r1) * (q.y / h);
    let d = d2.sqrt();
    if inside { -d } else { d }
}

/// Quilez's extrusion: a 2D distance `d` combined with the slab distance `w`.
#[inline]
fn extrusion(d: f64, w: f64) -> f64 {
    d.max(w).min(0.0) + DVec2::new(d.max(0.0), w.max(0.0)).length()
}

impl Linear {
    fn distance(&self, p: DVec3) -> f64 {
        let h = self.h;
        let w = (p.z - 0.5 * h).abs() - 0.5 * h;
        let xy = p.truncate();
        let Some(warp) = &self.warp else {
            return extrusion(self.profile.distance(xy, false), w);
        };
        let t = (p.z / h).clamp(0.0, 1.0);
        let s = DVec2::ONE + (warp.scale - DVec2::ONE) * t;
        let theta = warp.twist * t;
        let g = if s.x == s.y && s.x > 1e-9 {
            // A similarity: measure in profile coordinates and scale back (exact).
            let u = DMat2::from_angle(theta) * xy / s.x;
            s.x * self.profile.distance(u, false)
        } else {
            let a = DMat2::from_diagonal(s) * DMat2::from_angle(-theta);
            self.profile.distance_mapped(&a, xy)
        };
        (g / warp.k).max(w)
    }
}

impl Revolve {
    fn distance(&self, p: DVec3) -> f64 {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let full = std::f64::consts::TAU;
        if self.full {
            return self.profile.distance(DVec2::new(rho, p.z), true);
        }
        let mut phi = p.y.atan2(p.x);
        if phi < 0.0 {
            phi += full;
        }
        // Distance to the half-plane at angular offset δ from the point.
        let half_plane = |delta: f64| {
            if delta <= std::f64::consts::FRAC_PI_2 {
                rho * delta.sin()
            } else {
                rho
            }
        };
        if phi <= self.angle {
            let d = self.profile.distance(DVec2::new(rho, p.z), true);
            if d >= 0.0 {
                d
            } else {
                d.max(-half_plane(phi).min(half_plane(self.angle - phi)))
            }
        } else {
            let delta = (full - phi).min(phi - self.angle);
            let (s, c) = delta.sin_cos();
            let d = self.profile.distance(DVec2::new(rho * c, p.z), false);
            DVec2::new(d.max(0.0), rho * s).length()
        }
    }
}

/// The largest singular value of `m`, rounded up: the square root of the largest
/// eigenvalue of `mᵀm` (closed form for symmetric 3×3, Smith 1961), never above the
/// Frobenius norm. For a similarity (`mᵀm = c·I` to 1e-12) it is `√c` exactly.
pub(crate) fn largest_singular_value(m: &DMat3) -> (f64, bool) {
    let s = m.transpose() * *m;
    let (a00, a11, a22) = (s.x_axis.x, s.y_axis.y, s.z_axis.z);
    let (a01, a02, a12) = (s.y_axis.x, s.z_axis.x, s.z_axis.y);
    let tr = a00 + a11 + a22;
    let q = tr / 3.0;
    let off = a01 * a01 + a02 * a02 + a12 * a12;
    let dev = (a00 - q).powi(2) + (a11 - q).powi(2) + (a22 - q).powi(2) + 2.0 * off;
    if dev.sqrt() <= 1e-12 * q {
        return (q.sqrt(), true);
    }
    let p = (dev / 6.0).sqrt();
    let b = (s - DMat3::from_diagonal(DVec3::splat(q))) * (1.0 / p);
    let r = (0.5 * b.determinant()).clamp(-1.0, 1.0);
    let largest = q + 2.0 * p * (r.acos() / 3.0).cos();
    (
        (largest.max(0.0).sqrt() * (1.0 + 1e-10)).min(tr.sqrt()),
        false,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frustum_edges_and_apex() {
        // Cone r1 = 1, r2 = 0, h = 1: the slant line x + z = 1.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((frustum(DVec3::new(1.0, 0.0, 1.0), 1.0, 1.0, 0.0) - s).abs() < 1e-15);
        assert!((frustum(DVec3::new(0.0, 0.0, 2.0), 1.0, 1.0, 0.0) - 1.0).abs() < 1e-15);
        // On the axis inside: nearest is the slant side, not the axis edge.
        let d = frustum(DVec3::new(0.0, 0.0, 0.5), 1.0, 1.0, 0.0);
        assert!((d + 0.5 * s).abs() < 1e-15, "{d}");
    }

    #[test]
    fn singular_values() {
        let m = DMat3::from_diagonal(DVec3::new(1.0, 3.0, 2.0));
        let (s, sim) = largest_singular_value(&m);
        assert!(!sim && (s - 3.0).abs() < 1e-9 && s >= 3.0);
        let r = DMat3::from_rotation_y(0.7) * 2.5;
        let (s, sim) = largest_singular_value(&r);
        assert!(sim && (s - 2.5).abs() < 1e-14);
        // A shear [[1, 1], [0, 1]]: σ = golden ratio.
        let sh = DMat3::from_cols(DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Z);
        let (s, _) = largest_singular_value(&sh);
        let phi = (1.0 + 5f64.sqrt()) / 2.0;
        assert!((s - phi).abs() < 1e-9 && s >= phi);
    }
}
