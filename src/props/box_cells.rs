//! Exact mass properties of a solid built only from axis-aligned boxes by booleans (the
//! Menger sponge): every face lies on a plane `x = xᵢ`, `y = yⱼ` or `z = z_k` of the boxes'
//! own coordinates, so the solid is a union of the cells of that grid, and one membership
//! test at each cell's centre decides the cell. Volume, first moments and area are then
//! sums of cell products (faces between a cell inside and one outside), exact up to the
//! rounding of those sums. Coincident faces and sheets of no thickness need no rule: a
//! face is a grid plane and no centre lies on one. Used where the grid has at most
//! [`MAX_CELLS`] cells. Knows the lowered tree and a membership test, not rays.

use glam::{DMat3, DVec3};
use rayon::prelude::*;

use super::MassProperties;
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::{LoweredTree, Primitive, Root};

/// The most cells (membership tests) this method takes on.
pub const MAX_CELLS: usize = 1 << 21;

/// The exact properties when every leaf is an axis-aligned box (its transform scales and
/// translates only) and the grid of their coordinates has at most [`MAX_CELLS`] cells;
/// `contains` is the solid's closed point membership.
pub fn box_cells(
    tree: &LoweredTree,
    contains: &(dyn Fn(DVec3) -> bool + Sync),
) -> Option<MassProperties> {
    let Root::Solid(_) = tree.root else {
        return None;
    };
    let mut coords: [Vec<f64>; 3] = Default::default();
    for leaf in &tree.leaves {
        let Primitive::Box { .. } = leaf.primitive else {
            return None;
        };
        if !axis_aligned(&leaf.world_from_local.matrix3) || leaf.bbox.is_empty() {
            return None;
        }
        for (a, c) in coords.iter_mut().enumerate() {
            c.extend([leaf.bbox.min[a], leaf.bbox.max[a]]);
        }
    }
    for c in &mut coords {
        c.sort_by(f64::total_cmp);
        c.dedup();
        if c.len() < 2 {
            return None;
        }
    }
    let [xs, ys, zs] = &coords;
    let (nx, ny, nz) = (xs.len() - 1, ys.len() - 1, zs.len() - 1);
    if nx.checked_mul(ny)?.checked_mul(nz)? > MAX_CELLS {
        return None;
    }
    let mid = |c: &[f64], i: usize| 0.5 * (c[i] + c[i + 1]);
    // Membership of every cell, x fastest, slabs of z in parallel.
    let inside: Vec<bool> = (0..nz)
        .into_par_iter()
        .flat_map_iter(|k| {
            (0..ny).flat_map(move |j| {
                (0..nx).map(move |i| contains(DVec3::new(mid(xs, i), mid(ys, j), mid(zs, k))))
            })
        })
        .collect();
    let at = |i: usize, j: usize, k: usize| inside[i + nx * (j + ny * k)];
    let (mut volume, mut moment, mut area) = (0.0, DVec3::ZERO, 0.0);
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let d = DVec3::new(xs[i + 1] - xs[i], ys[j + 1] - ys[j], zs[k + 1] - zs[k]);
                let here = at(i, j, k);
                // Faces towards the lower neighbour along each axis (outside below 0).
                let below = [
                    i > 0 && at(i - 1, j, k),
                    j > 0 && at(i, j - 1, k),
                    k > 0 && at(i, j, k - 1),
                ];
                for (a, &b) in below.iter().enumerate() {
                    if here != b {
                        area += face(d, a);
                    }
                }
                if !here {
                    continue;
                }
                // The faces of the grid's top layer towards the outside.
                let top = [i + 1 == nx, j + 1 == ny, k + 1 == nz];
                for (a, &t) in top.iter().enumerate() {
                    if t {
                        area += face(d, a);
                    }
                }
                let v = d.x * d.y * d.z;
                volume += v;
                let c = DVec3::new(mid(xs, i), mid(ys, j), mid(zs, k));
                moment += c * v;
                lo = lo.min(DVec3::new(xs[i], ys[j], zs[k]));
                hi = hi.max(DVec3::new(xs[i + 1], ys[j + 1], zs[k + 1]));
            }
        }
    }
    if volume == 0.0 {
        return Some(MassProperties::empty());
    }
    // Recursive summation of n positive terms: relative error below n·ε.
    let rounding = (nx * ny * nz) as f64 * f64::EPSILON;
    Some(MassProperties {
        volume,
        volume_error: rounding * volume,
        area,
        area_error: rounding * area,
        centroid: moment / volume,
        bbox: Aabb3::new(lo, hi),
        rays: 0,
        grid: 0,
        converged: true,
        closed_form_parts: tree.leaves.len() as u64,
    })
}

/// The area of a cell of size `d`'s face square to axis `a`.
fn face(d: DVec3, a: usize) -> f64 {
    match a {
        0 => d.y * d.z,
        1 => d.x * d.z,
        _ => d.x * d.y,
    }
}

/// Scales and translates only (a diagonal matrix with no zero).
fn axis_aligned(m: &DMat3) -> bool {
    let off = [
        m.x_axis.y, m.x_axis.z, m.y_axis.x, m.y_axis.z, m.z_axis.x, m.z_axis.y,
    ];
    off.iter().all(|&v| v == 0.0) && m.x_axis.x * m.y_axis.y * m.z_axis.z != 0.0
}
