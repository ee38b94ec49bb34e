//! Emissive solids as lights that the integrators sample directly (next-event estimation):
//! a point is drawn on the surface of an emissive leaf primitive, and the world keeps the
//! sample only if the closest hit from the shading point toward it lands on that leaf,
//! at that point, on its emitting (front) side
//! ([`super::world::World::solid_light_visible`]). CSG hides parts of a primitive's
//! surface (a subtracted hole, the outside of an intersection): those samples are
//! rejected, which keeps the estimator unbiased (the density below is the density of the
//! proposal, visible or not, exactly as a BSDF-sampled ray that hits the same point
//! would evaluate it for multiple importance sampling).
//!
//! Strategies, by leaf primitive:
//! * sphere under a similarity transform (rotation, uniform scale, mirror, translation),
//!   seen from outside: a direction uniform in the cone the sphere subtends, its point the
//!   nearer root (PBRT 4th ed. §6.2.4). Density `1 / (2π (1 − cos θ_max))` for directions
//!   whose first crossing of the sphere is the hit point, 0 for the sphere's far side
//!   (reachable only by BSDF sampling, which then gets MIS weight 1);
//! * every other sphere, box, cylinder (cone frustum) and polyhedron, and a sphere seen
//!   from inside or from its surface: a point uniform in *local* surface area (box faces,
//!   cylinder caps and side, polyhedron fan triangles chosen by area), mapped by the
//!   leaf's affine transform. Flat parts that cannot emit toward the shading point are
//!   left out (culled): a face emits toward the side its solid normal points to, which
//!   is the primitive's outward side, or the inward one for a leaf subtracted an odd
//!   number of times; the density below is then over the remaining parts' area, a
//!   function of the shading point that [`SolidLight::pdf`] recomputes. The world area
//!   density at a point with world unit normal `n` is `|Mᵀ n| / (A_local |det M|)`
//!   (`M` the linear part of `world_from_local`: a local area element `dA` maps to
//!   `|det M| |M⁻ᵀ n_local| dA`, and `|M⁻ᵀ n_local| = 1 / |Mᵀ n|`), and per solid angle
//!   `p_A d² / |cos θ_light|`;
//! * polyhedra with a non-convex face (whose fan, as the tracer triangulates it, has
//!   triangles of both orientations) and extrusions: not sampled (they light the scene
//!   when a path hits them, MIS weight 1); [`SolidLights::hit_only`] names them so the
//!   command can say so.
//!
//! Knows the lowered tree's leaves and materials; nothing of tracing (the world checks
//! visibility) or of integrators.

// `!(x > y)` is deliberate: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::{DAffine3, DMat3, DVec3};
use std::f64::consts::PI;

use crate::csg::lowered::{LKind, LeafId, LoweredTree, NodeId, Primitive};
use crate::scene::Material;

use super::optics::{Frame, concentric_disk, uniform_cone, uniform_sphere};

/// Points this close (relatively) to a sphere's surface count as on it: the cone would be
/// a whole hemisphere or undefined there, so area sampling takes over.
const CONE_MIN_REL: f64 = 1e-6;

/// An emissive leaf that can be sampled.
#[derive(Debug, Clone)]
pub struct SolidLight {
    /// Global leaf id (of the whole lowered tree).
    pub leaf: LeafId,
    /// Radiance emitted from the front side of its surface.
    pub radiance: DVec3,
    surface: LocalSurface,
    world_from_local: DAffine3,
    local_from_world: DAffine3,
    /// `Mᵀ` for the area density.
    matrix_t: DMat3,
    /// `|det M|`.
    abs_det: f64,
    /// +1, or −1 for a subtracted leaf (odd number of differences' subtracted sides above
    /// it), whose solid's outward normal is the primitive's inward one.
    sign: f64,
    /// Centre and radius when the leaf is a sphere under a similarity transform.
    round: Option<(DVec3, f64)>,
}

/// A primitive's surface in its local frame ([`crate::csg::lowered`] module docs).
#[derive(Debug, Clone)]
enum LocalSurface {
    Sphere {
        r: f64,
    },
    Box {
        size: DVec3,
    },
    Cylinder {
        h: f64,
        r1: f64,
        r2: f64,
    },
    /// A polyhedron's faces, fan-triangulated as the tracer does; `cdf` is the running sum
    /// of the triangles' areas.
    Triangles {
        triangles: Vec<[DVec3; 3]>,
        cdf: Vec<f64>,
    },
}

/// A sampled point on an emissive solid, seen from a shading point.
#[derive(Debug, Clone, Copy)]
pub struct SolidSample {
    /// Unit direction from the shading point toward `point`.
    pub wi: DVec3,
    pub distance: f64,
    pub point: DVec3,
    /// Unit outward normal of the primitive at `point` (the solid's, up to sign).
    pub normal: DVec3,
    /// Density per unit solid angle at the shading point.
    pub pdf: f64,
}

/// The emissive leaves of a scene: those sampled, and those lit only when hit.
#[derive(Debug, Clone, Default)]
pub struct SolidLights {
    pub lights: Vec<SolidLight>,
    /// Emissive leaves whose primitive has no sampler (extrusions, polyhedra with a
    /// non-convex face).
    pub hit_only: Vec<LeafId>,
}

impl SolidLights {
    /// The emissive leaves of `tree` (`materials` indexed by leaf id) with non-zero
    /// radiance.
    pub fn build(tree: &LoweredTree, materials: &[Material]) -> SolidLights {
        let mut out = SolidLights::default();
        let mut subtracted = vec![false; tree.leaves.len()];
        if let Some(root) = tree.solid_root() {
            mark_subtracted(tree, root, false, &mut subtracted);
        }
        for (i, (leaf, m)) in tree.leaves.iter().zip(materials).enumerate() {
            let Material::Emissive { radiance, .. } = m else {
                continue;
            };
            if *radiance == DVec3::ZERO {
                continue;
            }
            let surface = match &leaf.primitive {
                Primitive::Sphere { r } => Some(LocalSurface::Sphere { r: *r }),
                Primitive::Box { size } => Some(LocalSurface::Box { size: *size }),
                Primitive::Cylinder { h, r1, r2 } => Some(LocalSurface::Cylinder {
                    h: *h,
                    r1: *r1,
                    r2: *r2,
                }),
                Primitive::Polyhedron { points, faces } => fan_triangles(points, faces),
                _ => None,
            };
            let Some(surface) = surface else {
                out.hit_only.push(LeafId(i as u32));
                continue;
            };
            let m = leaf.world_from_local.matrix3;
            let abs_det = m.determinant().abs();
            let area = surface.eligible_area(DVec3::ZERO, 0.0) * abs_det;
            if !(area > 0.0 && area.is_finite()) {
                continue;
            }
            let round = match surface {
                LocalSurface::Sphere { r } => similarity_scale(m)
                    .map(|s| (leaf.world_from_local.transform_point3(DVec3::ZERO), r * s)),
                _ => None,
            };
            out.lights.push(SolidLight {
                leaf: LeafId(i as u32),
                radiance: *radiance,
                surface,
                world_from_local: leaf.world_from_local,
                local_from_world: leaf.local_from_world,
                matrix_t: m.transpose(),
                abs_det,
                sign: if subtracted[i] { -1.0 } else { 1.0 },
                round,
            });
        }
        out
    }
}

/// Marks the leaves under `id` that an odd number of differences subtract.
fn mark_subtracted(tree: &LoweredTree, id: NodeId, odd: bool, out: &mut [bool]) {
    match &tree.node(id).kind {
        LKind::Leaf(l) => out[l.0 as usize] = odd,
        LKind::Difference(c) => {
            for (k, &child) in c.iter().enumerate() {
                mark_subtracted(tree, child, odd ^ (k > 0), out);
            }
        }
        LKind::Union(c) | LKind::Intersection(c) => {
            for &child in c {
                mark_subtracted(tree, child, odd, out);
            }
        }
    }
}

/// The faces of a polyhedron as the tracer sees them: fans from each face's first vertex.
/// `None` (hit-only) when a fan triangle faces against its face's Newell normal (a
/// non-convex face, whose fan covers it with signed triangles that cannot be sampled as
/// they are) or when there is no area.
fn fan_triangles(points: &[DVec3], faces: &[Vec<u32>]) -> Option<LocalSurface> {
    let mut triangles = Vec::new();
    let mut cdf = Vec::new();
    let mut total = 0.0;
    for f in faces {
        let p = |k: usize| points[f[k] as usize];
        let mut newell = DVec3::ZERO;
        for k in 0..f.len() {
            let (a, b) = (p(k), p((k + 1) % f.len()));
            newell += (a - b).cross(a + b) * 0.5;
        }
        for k in 1..f.len().saturating_sub(1) {
            let t = [p(0), p(k), p(k + 1)];
            let c = (t[1] - t[0]).cross(t[2] - t[0]);
            let area = 0.5 * c.length();
            if !(area > 0.0) {
                continue;
            }
            if c.dot(newell) <= 0.0 {
                return None;
            }
            total += area;
            triangles.push(t);
            cdf.push(total);
        }
    }
    (total > 0.0).then_some(LocalSurface::Triangles { triangles, cdf })
}

/// The scale `s` if `m = s·Q` with `Q` orthogonal (to 1e-9 relative), else `None`.
fn similarity_scale(m: DMat3) -> Option<f64> {
    let g = m.transpose() * m;
    let s2 = (g.x_axis.x + g.y_axis.y + g.z_axis.z) / 3.0;
    let off = (g - DMat3::from_diagonal(DVec3::splat(s2))).to_cols_array();
    (s2 > 0.0 && off.iter().all(|x| x.abs() <= 1e-9 * s2)).then(|| s2.sqrt())
}

/// Polyhedra with more triangles than this are sampled over all of them: culling costs a
/// pass over the triangles per sample.
const MAX_CULLED_TRIANGLES: usize = 64;

impl LocalSurface {
    fn part_count(&self) -> usize {
        match self {
            LocalSurface::Sphere { .. } => 1,
            LocalSurface::Box { .. } => 6,
            LocalSurface::Cylinder { .. } => 3,
            LocalSurface::Triangles { triangles, .. } => triangles.len(),
        }
    }

    /// The area of part `k` (box faces −x, +x, −y …; cylinder bottom, top, side; the
    /// triangles), and its plane (unit outward normal `n`, offset `n·x` on it) if flat.
    fn part(&self, k: usize) -> (f64, Option<(DVec3, f64)>) {
        match self {
            &LocalSurface::Sphere { r } => (4.0 * PI * r * r, None),
            &LocalSurface::Box { size } => {
                let (a, sign) = (k / 2, if k.is_multiple_of(2) { -1.0 } else { 1.0 });
                let mut n = DVec3::ZERO;
                n[a] = sign;
                (
                    size[(a + 1) % 3] * size[(a + 2) % 3],
                    Some((n, 0.5 * size[a])),
                )
            }
            &LocalSurface::Cylinder { h, r1, r2 } => match k {
                0 => (PI * r1 * r1, Some((-DVec3::Z, 0.0))),
                1 => (PI * r2 * r2, Some((DVec3::Z, h))),
                _ => (PI * (r1 + r2) * slant(h, r1, r2), None),
            },
            LocalSurface::Triangles { triangles, cdf } => {
                let lo = if k == 0 { 0.0 } else { cdf[k - 1] };
                let [a, b, c] = triangles[k];
                let n = (b - a).cross(c - a).normalize();
                (cdf[k] - lo, Some((n, n.dot(a))))
            }
        }
    }

    /// Culling is off for `sign` 0 and for large polyhedra.
    fn culls(&self, sign: f64) -> bool {
        sign != 0.0
            && !matches!(self, LocalSurface::Triangles { triangles, .. }
                if triangles.len() > MAX_CULLED_TRIANGLES)
    }

    /// Can part `k` be seen from its emitting side from the local point `p`? A flat part
    /// only from the side its solid normal (`sign` times the primitive's) points to.
    fn eligible(&self, k: usize, p: DVec3, sign: f64) -> bool {
        match self.part(k).1 {
            Some((n, offset)) if self.culls(sign) => sign * (n.dot(p) - offset) > 0.0,
            _ => true,
        }
    }

    /// The local area of the parts eligible from `p`.
    fn eligible_area(&self, p: DVec3, sign: f64) -> f64 {
        if let LocalSurface::Triangles { cdf, .. } = self
            && !self.culls(sign)
        {
            return cdf[cdf.len() - 1];
        }
        (0..self.part_count())
            .filter(|&k| self.eligible(k, p, sign))
            .map(|k| self.part(k).0)
            .sum()
    }

    /// A point uniform in the local area of the parts eligible from `p`, with its unit
    /// outward normal; `None` if none is.
    fn sample(&self, u: f64, v: f64, p: DVec3, sign: f64) -> Option<(DVec3, DVec3)> {
        let total = self.eligible_area(p, sign);
        if !(total > 0.0) {
            return None;
        }
        let mut target = u * total;
        if let LocalSurface::Triangles { cdf, .. } = self
            && !self.culls(sign)
        {
            let k = cdf.partition_point(|&c| c <= target).min(cdf.len() - 1);
            let lo = if k == 0 { 0.0 } else { cdf[k - 1] };
            return Some(self.sample_part(k, (target - lo) / (cdf[k] - lo), v));
        }
        let mut last = None;
        for k in 0..self.part_count() {
            if !self.eligible(k, p, sign) {
                continue;
            }
            let a = self.part(k).0;
            if target < a {
                return Some(self.sample_part(k, target / a, v));
            }
            target -= a;
            last = Some(k);
        }
        last.map(|k| self.sample_part(k, 1.0, v))
    }

    /// A point of part `k` uniform in its area, `(w, v)` in [0, 1]².
    fn sample_part(&self, k: usize, w: f64, v: f64) -> (DVec3, DVec3) {
        let w = w.clamp(0.0, 1.0);
        match self {
            &LocalSurface::Sphere { r } => {
                let n = uniform_sphere(w, v);
                (n * r, n)
            }
            &LocalSurface::Box { size } => {
                let (a, sign) = (k / 2, if k.is_multiple_of(2) { -1.0 } else { 1.0 });
                let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                let mut p = DVec3::ZERO;
                p[a] = sign * 0.5 * size[a];
                p[b] = (w - 0.5) * size[b];
                p[c] = (v - 0.5) * size[c];
                let mut n = DVec3::ZERO;
                n[a] = sign;
                (p, n)
            }
            &LocalSurface::Cylinder { h, r1, r2 } => {
                if k < 2 {
                    let (r, z, nz) = if k == 0 {
                        (r1, 0.0, -1.0)
                    } else {
                        (r2, h, 1.0)
                    };
                    let (dx, dy) = concentric_disk(w, v);
                    return (DVec3::new(dx * r, dy * r, z), DVec3::new(0.0, 0.0, nz));
                }
                // Height fraction t with density ∝ r(t) = r1 + (r2 − r1) t: solve
                // (r2 − r1)/2 t² + r1 t = w (r1 + r2)/2 in the cancellation-free form.
                let c = w * 0.5 * (r1 + r2);
                let disc = (r1 * r1 + w * (r2 * r2 - r1 * r1)).max(0.0);
                let den = r1 + disc.sqrt();
                let t = if den > 0.0 {
                    (2.0 * c / den).min(1.0)
                } else {
                    w
                };
                let r = r1 + (r2 - r1) * t;
                let phi = 2.0 * PI * v;
                let (c, s) = (phi.cos(), phi.sin());
                let n = DVec3::new(c * h, s * h, r1 - r2).normalize();
                (DVec3::new(c * r, s * r, t * h), n)
            }
            LocalSurface::Triangles { triangles, .. } => {
                // Uniform in the triangle (PBRT 4th ed. §6.5.4, square-root form).
                let su = w.sqrt();
                let (b0, b1) = (1.0 - su, v * su);
                let [a, b, c] = triangles[k];
                let n = (b - a).cross(c - a).normalize();
                (a * b0 + b * b1 + c * (1.0 - b0 - b1), n)
            }
        }
    }
}

fn slant(h: f64, r1: f64, r2: f64) -> f64 {
    (h * h + (r1 - r2) * (r1 - r2)).sqrt()
}

impl SolidLight {
    /// An estimate of the power emitted, summed over the colour channels as
    /// [`super::lights::Emitter::power`], for choosing
    /// lights ([`super::light_choice`]): π·L times the primitive's area, scaled by the
    /// transform's `|det|^(2/3)` (exact under a similarity), as if all of it were visible.
    pub fn power(&self) -> f64 {
        let local_area = match &self.surface {
            LocalSurface::Sphere { r } => 4.0 * PI * r * r,
            LocalSurface::Box { size } => {
                2.0 * (size.x * size.y + size.y * size.z + size.z * size.x)
            }
            LocalSurface::Cylinder { h, r1, r2 } => {
                let slant = (h * h + (r1 - r2) * (r1 - r2)).sqrt();
                PI * (r1 * r1 + r2 * r2) + PI * (r1 + r2) * slant
            }
            LocalSurface::Triangles { cdf, .. } => cdf.last().copied().unwrap_or(0.0),
        };
        let sum = self.radiance.x + self.radiance.y + self.radiance.z;
        PI * sum * local_area * self.abs_det.powf(2.0 / 3.0)
    }

    /// The cone strategy applies from `p` (module docs).
    fn cone_from(&self, p: DVec3) -> Option<(DVec3, f64, f64)> {
        let (c, r) = self.round?;
        let d2 = (c - p).length_squared();
        (d2 > r * r * (1.0 + CONE_MIN_REL)).then(|| {
            let cos_max = (1.0 - r * r / d2).max(0.0).sqrt();
            (c, r, cos_max)
        })
    }

    /// World area density at a surface point with world unit normal `n`, when the parts
    /// eligible from the shading point have local area `area`.
    fn area_pdf(&self, n: DVec3, area: f64) -> f64 {
        (self.matrix_t * n).length() / (area * self.abs_det)
    }

    /// Samples a point of the surface as seen from `p`, `(u, v)` in [0, 1)²; `None` when
    /// the sample is degenerate (the point is `p`, or seen exactly edge-on).
    pub fn sample(&self, p: DVec3, u: f64, v: f64) -> Option<SolidSample> {
        if let Some((c, r, cos_max)) = self.cone_from(p) {
            let to_c = c - p;
            let d = to_c.length();
            let wi = Frame::new(to_c / d)
                .to_world(uniform_cone(u, v, cos_max))
                .normalize();
            let t = nearer_root(p, wi, c, r)?;
            let point = p + wi * t;
            return Some(SolidSample {
                wi,
                distance: t,
                point,
                normal: ((point - c) / r).normalize(),
                pdf: 1.0 / (2.0 * PI * (1.0 - cos_max)),
            });
        }
        let p_local = self.local_from_world.transform_point3(p);
        let (pl, nl) = self.surface.sample(u, v, p_local, self.sign)?;
        let area = self.surface.eligible_area(p_local, self.sign);
        let point = self.world_from_local.transform_point3(pl);
        // World normal: M⁻ᵀ n_local, normalised.
        let normal = self.matrix_t.inverse().mul_vec3(nl).normalize();
        let to = point - p;
        let d2 = to.length_squared();
        if !(d2 > 0.0) {
            return None;
        }
        let distance = d2.sqrt();
        let wi = to / distance;
        let cos_l = normal.dot(wi).abs();
        if !(cos_l > 0.0) {
            return None;
        }
        let pdf = self.area_pdf(normal, area) * d2 / cos_l;
        pdf.is_finite().then_some(SolidSample {
            wi,
            distance,
            point,
            normal,
            pdf,
        })
    }

    /// The solid-angle density with which [`sample`](Self::sample) from `p` proposes the
    /// direction `wi` (unit) that first meets this leaf at `point`, where its world unit
    /// normal is `normal` (either sign).
    pub fn pdf(&self, p: DVec3, wi: DVec3, point: DVec3, normal: DVec3) -> f64 {
        if let Some((c, _, cos_max)) = self.cone_from(p) {
            // The cone proposes only the near side of the sphere.
            return if (point - c).dot(wi) < 0.0 {
                1.0 / (2.0 * PI * (1.0 - cos_max))
            } else {
                0.0
            };
        }
        let cos_l = normal.dot(wi).abs();
        let area = self
            .surface
            .eligible_area(self.local_from_world.transform_point3(p), self.sign);
        if !(cos_l > 0.0 && area > 0.0) {
            return 0.0;
        }
        self.area_pdf(normal, area) * (point - p).length_squared() / cos_l
    }
}

/// The nearer positive root of a ray (unit direction) from outside a sphere.
fn nearer_root(o: DVec3, d: DVec3, c: DVec3, r: f64) -> Option<f64> {
    let oc = o - c;
    let b = oc.dot(d);
    let disc = b * b - (oc.length_squared() - r * r);
    if !(disc >= 0.0) {
        return None;
    }
    // −b − √disc without cancellation: (|oc|² − r²) / (−b + √disc).
    let q = -b + disc.sqrt();
    let t = (oc.length_squared() - r * r) / q;
    (t > 0.0 && t.is_finite()).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(surface: LocalSurface, world_from_local: DAffine3) -> SolidLight {
        let m = world_from_local.matrix3;
        let round = match surface {
            LocalSurface::Sphere { r } => {
                similarity_scale(m).map(|s| (world_from_local.translation, r * s))
            }
            _ => None,
        };
        SolidLight {
            leaf: LeafId(0),
            radiance: DVec3::ONE,
            surface,
            world_from_local,
            local_from_world: world_from_local.inverse(),
            matrix_t: m.transpose(),
            abs_det: m.determinant().abs(),
            sign: 1.0,
            round,
        }
    }

    fn cube_points() -> Vec<DVec3> {
        [
            [0, 0, 0],
            [1, 0, 0],
            [1, 1, 0],
            [0, 1, 0],
            [0, 0, 1],
            [1, 0, 1],
            [1, 1, 1],
            [0, 1, 1],
        ]
        .iter()
        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect()
    }

    fn cube_faces() -> Vec<Vec<u32>> {
        let cw = [
            [0, 1, 2, 3],
            [4, 5, 1, 0],
            [7, 6, 5, 4],
            [5, 6, 2, 1],
            [6, 7, 3, 2],
            [7, 4, 0, 3],
        ];
        cw.iter()
            .map(|f| f.iter().rev().copied().collect())
            .collect()
    }

    #[test]
    fn a_non_convex_face_leaves_the_polyhedron_hit_only() {
        // An L-shaped prism: its L faces' fans from vertex 0 have a triangle of the wrong
        // orientation, so it is not sampled.
        let l = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ];
        let mut points: Vec<DVec3> = l.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect();
        points.extend(l.iter().map(|&(x, y)| DVec3::new(x, y, 1.0)));
        // Start the bottom's fan at the reflex corner's neighbour (index 2): the fan from
        // there wraps around the reflex vertex 3 the wrong way.
        let bottom: Vec<u32> = vec![2, 1, 0, 5, 4, 3];
        let top: Vec<u32> = vec![8, 9, 10, 11, 6, 7];
        let mut faces = vec![bottom, top];
        for k in 0..6u32 {
            let j = (k + 1) % 6;
            faces.push(vec![k, j, j + 6, k + 6]);
        }
        assert!(fan_triangles(&points, &faces).is_none());
        assert!(fan_triangles(&cube_points(), &cube_faces()).is_some());
    }

    /// The area density integrates to one over the world surface: E[1 / p_A] over the
    /// proposal is the world area, which for these shapes is known in closed form.
    #[test]
    fn area_density_integrates_to_the_world_area() {
        let stretch = DAffine3::from_scale(DVec3::new(2.0, 3.0, 0.5));
        let cases = [
            (LocalSurface::Box { size: DVec3::ONE }, stretch, {
                let s = DVec3::new(2.0, 3.0, 0.5);
                2.0 * (s.x * s.y + s.y * s.z + s.z * s.x)
            }),
            (
                LocalSurface::Cylinder {
                    h: 2.0,
                    r1: 1.0,
                    r2: 0.25,
                },
                DAffine3::from_scale(DVec3::splat(1.5)),
                2.25 * PI * (1.0 + 0.0625 + 1.25 * (4.0f64 + 0.5625).sqrt()),
            ),
            (
                LocalSurface::Sphere { r: 1.0 },
                DAffine3::from_scale(DVec3::new(1.0, 1.0, 3.0)),
                // Prolate spheroid a = 1, c = 3: 2πa²(1 + c/(a e) asin e), e² = 1 − a²/c².
                {
                    let e = (1.0f64 - 1.0 / 9.0).sqrt();
                    2.0 * PI * (1.0 + 3.0 / e * e.asin())
                },
            ),
            // OpenSCAD's unit cube as a polyhedron (faces clockwise from outside, reversed
            // as lowering does), stretched like the box.
            (
                fan_triangles(&cube_points(), &cube_faces()).unwrap(),
                stretch,
                17.0,
            ),
        ];
        for (surface, xf, area) in cases {
            let l = light(surface.clone(), xf);
            let (nu, nv) = (4000, 250);
            let mut sum = 0.0;
            for i in 0..nu {
                for j in 0..nv {
                    let (u, v) = ((i as f64 + 0.5) / nu as f64, (j as f64 + 0.5) / nv as f64);
                    // Without culling (sign 0): every part, the whole area.
                    let (_, nl) = surface.sample(u, v, DVec3::ZERO, 0.0).unwrap();
                    let nw = l.matrix_t.inverse().mul_vec3(nl).normalize();
                    sum += 1.0 / l.area_pdf(nw, surface.eligible_area(DVec3::ZERO, 0.0));
                }
            }
            let est = sum / (nu * nv) as f64;
            // Stratified midpoints: 1/p_A is smooth within a face, so the error comes from
            // the u-strata that a jump between faces cuts, each off by at most
            // max(1/p_A)/nu: for the stretched box, 5 jumps × 36/nu = 0.26 % of 17.
            assert!(
                (est - area).abs() < 3e-3 * area,
                "{surface:?}: {est} vs {area}"
            );
        }
    }

    #[test]
    fn cone_and_area_samples_agree_with_their_densities() {
        let sphere = light(
            LocalSurface::Sphere { r: 0.5 },
            DAffine3::from_scale_rotation_translation(
                DVec3::splat(2.0),
                glam::DQuat::from_rotation_x(0.3),
                DVec3::new(0.0, 0.0, 4.0),
            ),
        );
        assert!(sphere.round.is_some());
        let cyl = light(
            LocalSurface::Cylinder {
                h: 1.0,
                r1: 0.5,
                r2: 0.5,
            },
            DAffine3::from_translation(DVec3::new(0.0, 0.0, 3.0)),
        );
        for l in [&sphere, &cyl] {
            let p = DVec3::new(0.3, -0.2, 0.0);
            for (u, v) in [(0.1, 0.2), (0.7, 0.9), (0.45, 0.05), (0.99, 0.5)] {
                let s = l.sample(p, u, v).unwrap();
                assert!((s.point - (p + s.wi * s.distance)).length() < 1e-12);
                let pdf = l.pdf(p, s.wi, s.point, s.normal);
                assert!((pdf - s.pdf).abs() < 1e-9 * s.pdf, "{pdf} vs {}", s.pdf);
            }
        }
        // The far side of the sphere is never proposed by the cone.
        let p = DVec3::ZERO;
        let far = DVec3::new(0.0, 0.0, 5.0);
        assert_eq!(sphere.pdf(p, DVec3::Z, far, DVec3::Z), 0.0);
    }
}
