//! The grid quadrature (the first method of `props`, kept for comparison and for studies
//! of convergence): for each axis, rays on a regular grid over the bounding box, the
//! trapezoid rule on cells whose four corner rays agree, refined adaptively where they do
//! not (steps in the chord length); the grid doubles until successive resolutions agree
//! to the tolerance, three times the last change (or half the one before, if larger) is
//! the estimate. Measured orders: steps at the box faces are exact, smooth folds
//! (silhouettes) converge like h^1.5 to h², chord lengths that slope where the solid
//! meets its bounding box like h. Knows nothing of files, the language or rendering.

use super::{Accuracy, MassProperties, RayIntervals};
use crate::csg::bounds::Aabb3;
use crate::trace::{Intervals, Ray};
use glam::DVec3;
use rayon::prelude::*;
/// What one grid resolution integrates to.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Sums {
    volume: f64,
    area: f64,
    moment: DVec3,
    rays: u64,
    lo: DVec3,
    hi: DVec3,
}

impl Sums {
    fn empty() -> Sums {
        Sums {
            lo: DVec3::splat(f64::INFINITY),
            hi: DVec3::splat(f64::NEG_INFINITY),
            ..Sums::default()
        }
    }

    fn add(&mut self, o: &Sums) {
        self.volume += o.volume;
        self.area += o.area;
        self.moment += o.moment;
        self.rays += o.rays;
        self.lo = self.lo.min(o.lo);
        self.hi = self.hi.max(o.hi);
    }
}

/// What one ray sees.
#[derive(Debug, Clone, Copy)]
struct Sample {
    len: f64,
    /// ∫ x dt over the intervals.
    moment: DVec3,
    /// Σ over crossings of 1 / ‖n̂‖₁.
    area: f64,
    count: usize,
    /// The largest |n̂ · axis| over the crossings (1: a face square to the rays).
    facing: f64,
    /// The first and last crossing: `t` and `dt/du`, `dt/dv` (grid units) from the normal
    /// (NaN where the surface is parallel to the rays).
    ends: [(f64, [f64; 2]); 2],
}

/// One axis's grid: rays along `axis` over the face spanned by `u` and `v`.
struct Grid<'a, S: RayIntervals> {
    solid: &'a S,
    origin: DVec3,
    axis: usize,
    u: DVec3,
    v: DVec3,
    max_depth: u32,
}

impl<S: RayIntervals> Grid<'_, S> {
    fn sample(&self, a: f64, b: f64, sums: &mut Sums) -> Sample {
        let mut dir = DVec3::ZERO;
        dir[self.axis] = 1.0;
        let ray = Ray::new(self.origin + self.u * a + self.v * b, dir);
        let mut out = Intervals::new();
        self.solid.intervals(&ray, &mut out);
        sums.rays += 1;
        let mut s = Sample {
            len: 0.0,
            moment: DVec3::ZERO,
            area: 0.0,
            count: out.len(),
            facing: 0.0,
            ends: [(0.0, [0.0; 2]); 2],
        };
        let (ju, jv) = ((self.axis + 1) % 3, (self.axis + 2) % 3);
        let slope = |n: DVec3| {
            let na = n[self.axis];
            [-n[ju] / na * self.u[ju], -n[jv] / na * self.v[jv]]
        };
        if let (Some(first), Some(last)) = (out.first(), out.last()) {
            s.ends = [
                (first.enter.t, slope(first.enter.normal)),
                (last.exit.t, slope(last.exit.normal)),
            ];
        }
        for iv in &out {
            let (t0, t1) = (iv.enter.t, iv.exit.t);
            if !(t0.is_finite() && t1.is_finite()) {
                continue;
            }
            let len = t1 - t0;
            s.len += len;
            s.moment += ray.at(0.5 * (t0 + t1)) * len;
            for c in [&iv.enter, &iv.exit] {
                let n = c.normal.normalize_or_zero();
                s.facing = s.facing.max(n[self.axis].abs());
                let l1 = n.x.abs() + n.y.abs() + n.z.abs();
                if l1 > 0.0 {
                    s.area += 1.0 / l1;
                }
                let p = ray.at(c.t);
                sums.lo = sums.lo.min(p);
                sums.hi = sums.hi.max(p);
            }
        }
        s
    }

    /// Whether the first or last crossing jumps between neighbouring corners by more than
    /// the surface's slope there explains: a step (a face parallel to the rays) with the
    /// same number of intervals on both sides.
    fn ends_jump(&self, da: f64, db: f64, c: &[Sample; 4]) -> bool {
        // Corner pairs along u (dimension 0) and along v (dimension 1).
        let pairs = [(0, 1, 0, da), (2, 3, 0, da), (0, 2, 1, db), (1, 3, 1, db)];
        let world = [da * self.u.length(), db * self.v.length()];
        pairs.iter().any(|&(p, q, dim, d)| {
            (0..2).any(|k| {
                let (tp, sp) = c[p].ends[k];
                let (tq, sq) = c[q].ends[k];
                let predicted = 0.5 * (sp[dim] + sq[dim]) * d;
                let tolerance = 0.05 * world[dim] + (sq[dim] - sp[dim]).abs() * d;
                // A NaN slope (a face parallel to the rays) compares false: no step.
                (tq - tp - predicted).abs() > tolerance
            })
        })
    }

    /// Integrates a cell `[a0, a1] × [b0, b1]` from its corner samples, refining where
    /// the corners disagree.
    #[allow(clippy::too_many_arguments)]
    fn cell(
        &self,
        a0: f64,
        a1: f64,
        b0: f64,
        b1: f64,
        c: [Sample; 4],
        level: u32,
        sums: &mut Sums,
    ) {
        // Refine where the corners disagree about the topology across a surface that
        // faces the rays (a step in the chord length, as at a cap or a face). Where the
        // surface turns away from the rays (a fold, the silhouette of a curved surface)
        // the chord length goes to zero like a square root; refining only those cells
        // would remove the cancellation of the trapezoid rule's errors there and make
        // the estimate worse, so they are left to the grid.
        let same_topology = c.iter().all(|s| s.count == c[0].count);
        let step = if same_topology {
            c[0].count > 0 && self.ends_jump(a1 - a0, b1 - b0, &c)
        } else {
            c.iter().any(|s| s.facing > 0.25)
        };
        if level >= self.max_depth || !step {
            let w = (a1 - a0) * (b1 - b0) / 4.0;
            for s in &c {
                sums.volume += w * s.len;
                sums.moment += s.moment * w;
                sums.area += w * s.area;
            }
            return;
        }
        let (am, bm) = (0.5 * (a0 + a1), 0.5 * (b0 + b1));
        let [s00, s10, s01, s11] = c;
        let s_m0 = self.sample(am, b0, sums);
        let s_m1 = self.sample(am, b1, sums);
        let s_0m = self.sample(a0, bm, sums);
        let s_1m = self.sample(a1, bm, sums);
        let s_mm = self.sample(am, bm, sums);
        let l = level + 1;
        self.cell(a0, am, b0, bm, [s00, s_m0, s_0m, s_mm], l, sums);
        self.cell(am, a1, b0, bm, [s_m0, s10, s_mm, s_1m], l, sums);
        self.cell(a0, am, bm, b1, [s_0m, s_mm, s01, s_m1], l, sums);
        self.cell(am, a1, bm, b1, [s_mm, s_1m, s_m1, s11], l, sums);
    }
}

/// Integrates one axis at `n` × `n` base cells.
///
/// The sample lattice is offset by half a cell from the box, so a face of the box (a
/// step of the chord length at the edge of the solid's extent) lies in the middle of a
/// boundary cell, where the trapezoid rule integrates a step exactly; a tiny irrational
/// shift keeps every sample off the planes of axis-aligned faces.
fn integrate_axis<S: RayIntervals>(
    solid: &S,
    bbox: &Aabb3,
    axis: usize,
    n: u32,
    max_depth: u32,
) -> Sums {
    const SHIFT: f64 = 0.618_033_988_749_895e-7;
    let (iu, iv) = ((axis + 1) % 3, (axis + 2) % 3);
    let size = bbox.size();
    let cells = n + 1;
    let h = 1.0 / n as f64;
    let start = (-0.5 + SHIFT) * h;
    let mut origin = bbox.min;
    origin[axis] -= size[axis].max(size.max_element() * 1e-3);
    let (mut u, mut v) = (DVec3::ZERO, DVec3::ZERO);
    u[iu] = size[iu];
    v[iv] = size[iv];
    let grid = Grid {
        solid,
        origin,
        axis,
        u,
        v,
        max_depth,
    };
    let corners: Vec<Vec<(Sample, Sums)>> = (0..=cells)
        .into_par_iter()
        .map(|j| {
            (0..=cells)
                .map(|i| {
                    let mut s = Sums::empty();
                    let sample = grid.sample(start + i as f64 * h, start + j as f64 * h, &mut s);
                    (sample, s)
                })
                .collect()
        })
        .collect();
    let rows: Vec<Sums> = (0..cells as usize)
        .into_par_iter()
        .map(|j| {
            let mut sums = Sums::empty();
            for i in 0..cells as usize {
                let c = [
                    corners[j][i].0,
                    corners[j][i + 1].0,
                    corners[j + 1][i].0,
                    corners[j + 1][i + 1].0,
                ];
                let (a0, b0) = (start + i as f64 * h, start + j as f64 * h);
                grid.cell(a0, a0 + h, b0, b0 + h, c, 0, &mut sums);
            }
            sums
        })
        .collect();
    let mut total = Sums::empty();
    for row in corners.iter().flatten() {
        total.add(&row.1);
    }
    for r in &rows {
        total.add(r);
    }
    // The grid is in unit coordinates of the face: scale to world areas.
    let face = size[iu] * size[iv];
    total.volume *= face;
    total.moment *= face;
    total.area *= face;
    total
}

/// Integrates all three axes at `n` base cells per side; the volume and moments are
/// averaged over the axes, the area summed (each axis counts its share of every crossing).
fn integrate<S: RayIntervals>(solid: &S, bbox: &Aabb3, n: u32, max_depth: u32) -> Sums {
    let mut total = Sums::empty();
    for axis in 0..3 {
        let s = integrate_axis(solid, bbox, axis, n, max_depth);
        total.add(&Sums {
            volume: s.volume / 3.0,
            moment: s.moment / 3.0,
            ..s
        });
    }
    total
}

/// The volume and the rays traced at one resolution (`n` base cells per side), for studies
/// of the quadrature's convergence.
pub fn mass_properties_at<S: RayIntervals>(
    solid: &S,
    bbox: &Aabb3,
    n: u32,
    max_depth: u32,
) -> (f64, u64) {
    let s = integrate(solid, bbox, n, max_depth);
    (s.volume, s.rays)
}

/// Mass properties of the solid inside `bbox` (a box that contains it), refined until
/// successive resolutions agree to `accuracy.tolerance` (relative), calling `progress`
/// with the rays traced so far after each resolution.
pub fn mass_properties_grid<S: RayIntervals>(
    solid: &S,
    bbox: &Aabb3,
    accuracy: &Accuracy,
    mut progress: impl FnMut(u64),
) -> MassProperties {
    let size = bbox.size();
    if bbox.is_empty() || size.min_element() <= 0.0 || !size.is_finite() {
        return MassProperties::empty();
    }
    let mut n = 16u32;
    let mut previous = integrate(solid, bbox, n, accuracy.max_depth);
    let mut rays = previous.rays;
    // The change between the two resolutions before: a single small change can be a
    // coincidence of an oscillating or first-order sequence, so the estimate also takes
    // half the change before it (what first-order convergence would leave).
    let mut last_change: Option<(f64, f64)> = None;
    progress(rays);
    loop {
        n *= 2;
        let current = integrate(solid, bbox, n, accuracy.max_depth);
        rays += current.rays;
        progress(rays);
        let change = (
            (current.volume - previous.volume).abs(),
            (current.area - previous.area).abs(),
        );
        let (before_v, before_a) = last_change.unwrap_or((f64::INFINITY, f64::INFINITY));
        last_change = Some(change);
        // A safety factor of three: lattice effects make the sequence oscillate, so the
        // last change can be smaller than the error left (measured up to 2.2 times).
        let volume_error = 3.0 * change.0.max(0.5 * before_v);
        let area_error = 3.0 * change.1.max(0.5 * before_a);
        let converged = volume_error <= accuracy.tolerance * current.volume.abs()
            && area_error <= accuracy.tolerance.sqrt() * current.area.abs();
        // The next resolution costs about four times this one.
        let next_cost = current.rays.saturating_mul(4);
        if converged || rays.saturating_add(next_cost) > accuracy.max_rays || n >= 1 << 16 {
            let empty = current.volume == 0.0;
            return MassProperties {
                volume: current.volume,
                volume_error,
                area: current.area,
                area_error,
                centroid: if empty {
                    DVec3::ZERO
                } else {
                    current.moment / current.volume
                },
                bbox: if empty {
                    Aabb3::EMPTY
                } else {
                    Aabb3::new(current.lo, current.hi)
                },
                rays,
                grid: n,
                closed_form_parts: 0,
                converged,
            };
        }
        previous = current;
    }
}
