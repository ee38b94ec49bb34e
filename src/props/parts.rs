//! Mass properties in closed form, where the tree allows them: a single primitive whose
//! transform keeps its formulas (a sphere or cone frustum under a similarity, a box under
//! any affine map), or a union of such primitives whose boxes are pairwise apart, which is
//! the sum of its parts (disjoint solids share no volume and no surface). A layer of ten
//! thousand spheres of different radii costs the quadrature tens of thousands of rows that
//! change at every silhouette; its sum is exact.
//!
//! Formulas: a linear map `M` scales volumes by `|det M|` and the area of a plane region of
//! unit normal `n` by `|det M|·|M⁻ᵀn|`; under a similarity (`MᵀM = s²I`) every area by `s²`.
//! Frustum of radii `r₁, r₂` and height `h`: volume `πh(r₁² + r₁r₂ + r₂²)/3`, lateral area
//! `π(r₁ + r₂)√((r₁ − r₂)² + h²)`, centroid at `z = h(r₁² + 2r₁r₂ + 3r₂²)/(4(r₁² + r₁r₂ +
//! r₂²))` on its axis. Knows the lowered tree, nothing of files, rays or rendering.

use std::f64::consts::PI;

use glam::{DMat3, DVec3};

use super::MassProperties;
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::{LKind, Leaf, LoweredTree, Primitive, Root};

/// Parts closer than this (relative to the model's size) are not taken as apart: the
/// tracer merges crossings within about 2⁻⁴⁰ of it.
const GAP_REL: f64 = 1.0 / (1u64 << 30) as f64;

/// One part's exact properties.
#[derive(Debug, Clone, Copy)]
struct Part {
    volume: f64,
    area: f64,
    centroid: DVec3,
    bbox: Aabb3,
}

/// The closed-form properties of the whole solid, when it is one primitive with a closed
/// form or a union of such primitives whose boxes are pairwise apart; else `None`.
pub fn closed_form(tree: &LoweredTree) -> Option<MassProperties> {
    let Root::Solid(root) = tree.root else {
        return None;
    };
    let leaf_of = |n: crate::csg::lowered::NodeId| match tree.nodes[n.0 as usize].kind {
        LKind::Leaf(l) => Some(&tree.leaves[l.0 as usize]),
        _ => None,
    };
    let parts: Vec<Part> = match &tree.nodes[root.0 as usize].kind {
        LKind::Leaf(_) => vec![leaf_part(leaf_of(root)?)?],
        LKind::Union(children) => {
            let parts = children
                .iter()
                .map(|&c| leaf_part(leaf_of(c)?))
                .collect::<Option<Vec<Part>>>()?;
            let b = tree.nodes[root.0 as usize].bbox;
            let scale = b.min.abs().max(b.max.abs()).max_element();
            if !pairwise_apart(&parts, GAP_REL * scale) {
                return None;
            }
            parts
        }
        _ => return None,
    };
    Some(sum(&parts))
}

/// Volume-weighted sums; the error estimate is a few roundings of each term.
fn sum(parts: &[Part]) -> MassProperties {
    let volume: f64 = parts.iter().map(|p| p.volume).sum();
    let area: f64 = parts.iter().map(|p| p.area).sum();
    let moment: DVec3 = parts.iter().map(|p| p.centroid * p.volume).sum();
    let bbox = parts.iter().fold(Aabb3::EMPTY, |b, p| b.union(&p.bbox));
    let rounding = 64.0 * f64::EPSILON;
    MassProperties {
        volume,
        volume_error: rounding * volume,
        area,
        area_error: rounding * area,
        centroid: moment / volume,
        bbox,
        rays: 0,
        grid: 0,
        converged: true,
        closed_form_parts: parts.len() as u64,
    }
}

/// True if no two boxes come closer than `gap` on every axis (sort and sweep along x).
fn pairwise_apart(parts: &[Part], gap: f64) -> bool {
    let mut order: Vec<usize> = (0..parts.len()).collect();
    order.sort_by(|&a, &b| parts[a].bbox.min.x.total_cmp(&parts[b].bbox.min.x));
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        let b = &parts[i].bbox;
        active.retain(|&j| parts[j].bbox.max.x + gap >= b.min.x);
        let touches = |j: &usize| {
            let a = &parts[*j].bbox;
            (0..3).all(|k| a.min[k] - gap <= b.max[k] && b.min[k] - gap <= a.max[k])
        };
        if active.iter().any(touches) {
            return false;
        }
        active.push(i);
    }
    true
}

/// `s²` if `m` is a similarity (`mᵀm = s²I` to rounding), else `None`.
fn similarity_scale_squared(m: &DMat3) -> Option<f64> {
    let g = m.transpose() * *m;
    let s2 = (g.x_axis.x + g.y_axis.y + g.z_axis.z) / 3.0;
    let tol = 1e-12 * s2;
    let off = [g.x_axis.y, g.x_axis.z, g.y_axis.z];
    let diag = [g.x_axis.x, g.y_axis.y, g.z_axis.z];
    (s2 > 0.0 && off.iter().all(|v| v.abs() <= tol) && diag.iter().all(|d| (d - s2).abs() <= tol))
        .then_some(s2)
}

/// The closed-form properties of one placed primitive, where they exist.
fn leaf_part(leaf: &Leaf) -> Option<Part> {
    let m = leaf.world_from_local.matrix3;
    let t = leaf.world_from_local.translation;
    let det = m.determinant().abs();
    if !(det > 0.0 && det.is_finite()) {
        return None;
    }
    let (volume, area, local_centroid) = match leaf.primitive {
        Primitive::Sphere { r } => {
            let s2 = similarity_scale_squared(&m)?;
            (
                4.0 / 3.0 * PI * r.powi(3) * det,
                4.0 * PI * r * r * s2,
                DVec3::ZERO,
            )
        }
        Primitive::Box { size } => {
            let inv_t = m.inverse().transpose();
            let faces = [
                (size.y * size.z, DVec3::X),
                (size.x * size.z, DVec3::Y),
                (size.x * size.y, DVec3::Z),
            ];
            let area = faces
                .iter()
                .map(|&(a, n)| 2.0 * a * det * (inv_t * n).length())
                .sum();
            (size.x * size.y * size.z * det, area, DVec3::ZERO)
        }
        Primitive::Cylinder { h, r1, r2 } => {
            let s2 = similarity_scale_squared(&m)?;
            let q = r1 * r1 + r1 * r2 + r2 * r2;
            let lateral = PI * (r1 + r2) * ((r1 - r2).powi(2) + h * h).sqrt();
            let z = h * (r1 * r1 + 2.0 * r1 * r2 + 3.0 * r2 * r2) / (4.0 * q);
            (
                PI * h * q / 3.0 * det,
                (lateral + PI * (r1 * r1 + r2 * r2)) * s2,
                DVec3::new(0.0, 0.0, z),
            )
        }
        _ => return None,
    };
    (volume > 0.0 && volume.is_finite()).then_some(Part {
        volume,
        area,
        centroid: m * local_centroid + t,
        bbox: leaf.bbox,
    })
}
