//! Mass properties of the exact solid — volume, surface area, centroid, bounding box — by
//! integrating exact ray intervals over parallel rays, without any mesh.
//!
//! For each axis, rays along it give exact chord lengths `L(u, v)`; the volume is
//! `∫∫ L du dv`, the first moments `∫∫ ∫ x dt du dv`, and the area follows from the
//! crossings. [`mass_properties`] integrates by nested adaptive quadrature ([`rows`]):
//! the places where a ray's sequence of crossed leaves changes are located by bisection,
//! and each smooth piece between them is integrated by Gauss–Kronrod after a cosine
//! substitution that removes the square-root behaviour of silhouettes ([`quad`]), so
//! planar faces square to the axes come out exact and curved ones converge spectrally.
//! The three axes give three independent volumes; the result is their mean, and its
//! error estimate is the largest quadrature estimate plus their spread. The older
//! regular-grid quadrature ([`mass_properties_grid`], [`mass_properties_at`]) is kept for
//! comparison. Work in parallel (rayon) is summed in a fixed order, so the result does
//! not depend on the thread count. Knows nothing of files, the language or rendering.

mod box_cells;
mod grid;
mod parts;
mod quad;
mod rows;
mod silhouette;

pub use box_cells::box_cells;
pub use grid::{mass_properties_at, mass_properties_grid};
pub use parts::closed_form;

/// The exact properties where a closed form applies: primitives lying apart
/// ([`closed_form`]), else booleans of axis-aligned boxes ([`box_cells`], which asks
/// `contains`, the solid's closed point membership).
pub fn closed_form_properties(
    tree: &crate::csg::LoweredTree,
    contains: &(dyn Fn(DVec3) -> bool + Sync),
) -> Option<MassProperties> {
    closed_form(tree).or_else(|| box_cells(tree, contains))
}
pub use quad::Hint;
pub use silhouette::Line;

use crate::csg::bounds::Aabb3;
use crate::csg::lowered::LeafId;
use crate::sdf::{KeepScratch, KeptLeaves, PruneMode, Pruned, Tape};
use crate::trace::{Intervals, Ray};
use glam::DVec3;
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};

/// Anything that answers a ray with its exact intervals (the tracer, or a test double).
pub trait RayIntervals: Sync {
    /// All intervals of the solid along the whole line `ray` (t from −∞ to ∞).
    fn intervals(&self, ray: &Ray, out: &mut Intervals);
    /// Whether every face of `leaf` is planar (then the quadrature tells faces apart by
    /// their normals, finding kinks where a ray moves from one face to the next).
    fn faceted(&self, _leaf: LeafId) -> bool {
        false
    }
    /// A test of whether a box inside `region` may hold surface of a leaf other than the
    /// `known` ones (sorted leaf indices; none known: whether it may hold solid at all):
    /// `None` where surely not, else how many leaves may (how tight the bound still is:
    /// halving a box that holds several features leaves fewer in each half), or no test
    /// at all if this solid cannot bound itself over boxes (then stretches between
    /// quadrature nodes are not searched for features the nodes missed). The test may
    /// prepare itself for the region (prune what cannot matter there).
    fn hidden_surface_test<'s>(&'s self, _region: &Aabb3) -> Option<HiddenSurfaceTest<'s>> {
        None
    }
    /// Appends where rays along `axis` start or stop meeting `leaf`, as coordinates along
    /// `along`: on the row of origins `line` if given, else over planes `x_along = const`
    /// (see [`silhouette`]); nothing where not known in closed form. Only speeds up the
    /// search for changes; every one is checked by tracing.
    fn silhouette(
        &self,
        _leaf: LeafId,
        _axis: usize,
        _along: usize,
        _line: Option<Line>,
        _out: &mut Vec<Hint>,
    ) {
    }
}

/// See [`RayIntervals::hidden_surface_test`].
pub type HiddenSurfaceTest<'s> = Box<dyn Fn(&Aabb3, &[u32]) -> Option<usize> + Send + Sync + 's>;

impl<F: Fn(&Ray, &mut Intervals) + Sync> RayIntervals for F {
    fn intervals(&self, ray: &Ray, out: &mut Intervals) {
        self(ray, out)
    }
}

impl RayIntervals for crate::trace::Tracer<'_> {
    fn intervals(&self, ray: &Ray, out: &mut Intervals) {
        crate::trace::Tracer::intervals(self, ray, f64::NEG_INFINITY, f64::INFINITY, out)
    }
    fn faceted(&self, leaf: LeafId) -> bool {
        use crate::csg::lowered::Primitive;
        self.tree().leaves.get(leaf.0 as usize).is_some_and(|l| {
            matches!(
                l.primitive,
                Primitive::Box { .. } | Primitive::Polyhedron { .. }
            )
        })
    }
    fn silhouette(
        &self,
        leaf: LeafId,
        axis: usize,
        along: usize,
        line: Option<Line>,
        out: &mut Vec<Hint>,
    ) {
        if let Some(l) = self.tree().leaves.get(leaf.0 as usize) {
            silhouette::silhouette(l, axis, along, line, out);
        }
    }
}

/// The exact solid as the quadrature wants it: the tracer's intervals, with the distance
/// field's bound over boxes to search the stretches where no node saw solid.
pub struct ExactSolid<'a, 't> {
    tracer: &'a crate::trace::Tracer<'t>,
    field: crate::sdf::DistanceField,
}

impl<'a, 't> ExactSolid<'a, 't> {
    pub fn new(tracer: &'a crate::trace::Tracer<'t>) -> ExactSolid<'a, 't> {
        ExactSolid {
            tracer,
            field: crate::sdf::DistanceField::new(tracer.tree()),
        }
    }
}

impl RayIntervals for ExactSolid<'_, '_> {
    fn intervals(&self, ray: &Ray, out: &mut Intervals) {
        RayIntervals::intervals(self.tracer, ray, out)
    }
    fn faceted(&self, leaf: LeafId) -> bool {
        RayIntervals::faceted(self.tracer, leaf)
    }
    fn silhouette(
        &self,
        leaf: LeafId,
        axis: usize,
        along: usize,
        line: Option<Line>,
        out: &mut Vec<Hint>,
    ) {
        RayIntervals::silhouette(self.tracer, leaf, axis, along, line, out)
    }
    fn hidden_surface_test<'s>(&'s self, region: &Aabb3) -> Option<HiddenSurfaceTest<'s>> {
        Some(match self.field.tape().prune(region, PruneMode::Sign) {
            Pruned::Empty => Box::new(|_, _| None),
            Pruned::Full => Box::new(|_, known| known.is_empty().then_some(usize::MAX)),
            Pruned::Tape(tape) => Box::new(move |b, known| self.may_hide(&tape, b, known, SPLITS)),
        })
    }
}

/// Halvings of a box [`ExactSolid::proves_empty`] may make: an interval bound loses the
/// dependence between a long box's parts (a ray through a hole of a difference is outside
/// one child on one stretch and inside the other on the next), which pieces recover.
const SPLITS: u32 = 3;

thread_local! {
    /// Buffers of [`ExactSolid::may_hide`]'s prunes, one set per thread.
    static KEEP_SCRATCH: RefCell<KeepScratch> = RefCell::new(KeepScratch::default());
}

impl ExactSolid<'_, '_> {
    /// Whether `aabb` may hold surface of a leaf not in `known`, and if so how many such
    /// leaves the tape pruned to the box (sign-preserving) still reads; when it reads some,
    /// both halves of its longest side are tried in turn, `splits` times deep (an interval
    /// bound loses the dependence between a long box's parts, which pieces recover).
    fn may_hide(&self, tape: &Tape<'_>, aabb: &Aabb3, known: &[u32], splits: u32) -> Option<usize> {
        // The leaves of the row's tape pruned to the box, without building that tape (this
        // runs for every pair of neighbouring rays the quadrature compares).
        let unknown = KEEP_SCRATCH.with(|scratch| {
            let mut scratch = scratch.borrow_mut();
            match tape.kept_leaves(aabb, PruneMode::Sign, &mut scratch) {
                KeptLeaves::Empty => Err(None),
                KeptLeaves::Full => Err(known.is_empty().then_some(usize::MAX)),
                KeptLeaves::Leaves => Ok(scratch
                    .leaves()
                    .iter()
                    .filter(|l| known.binary_search(&l.0).is_err())
                    .count()),
            }
        });
        let unknown = match unknown {
            Ok(n) => n,
            Err(answer) => return answer,
        };
        if unknown == 0 {
            return None;
        }
        if splits == 0 {
            return Some(unknown);
        }
        let size = aabb.size();
        let k = size.max_element();
        let axis = (0..3).find(|&i| size[i] == k).unwrap_or(0);
        let mid = 0.5 * (aabb.min[axis] + aabb.max[axis]);
        let (mut left_max, mut right_min) = (aabb.max, aabb.min);
        left_max[axis] = mid;
        right_min[axis] = mid;
        let halves = [
            Aabb3::new(aabb.min, left_max),
            Aabb3::new(right_min, aabb.max),
        ];
        halves
            .iter()
            .any(|h| self.may_hide(tape, h, known, splits - 1).is_some())
            .then_some(unknown)
    }
}

/// How hard to work.
#[derive(Debug, Clone, Copy)]
pub struct Accuracy {
    /// Target relative error of the volume.
    pub tolerance: f64,
    /// Give up (with the estimate reached) past this many rays.
    pub max_rays: u64,
    /// Levels of adaptive refinement of a grid cell (the grid quadrature only).
    pub max_depth: u32,
}

/// Initial samples per row and per plane of rows of [`mass_properties`]: a feature
/// narrower than about 1/48 of the box is found only if a quadrature node falls on it.
pub const SAMPLES: u32 = 48;

impl Default for Accuracy {
    fn default() -> Accuracy {
        Accuracy {
            tolerance: 1e-6,
            max_rays: 400_000_000,
            max_depth: 7,
        }
    }
}

/// The result, with error estimates from the last three grid resolutions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    pub volume: f64,
    /// The error estimate: for [`mass_properties`], the largest of the three axes'
    /// quadrature estimates plus the spread of their volumes; for the grid, three times
    /// the larger of the last change between resolutions and half the change before it.
    pub volume_error: f64,
    pub area: f64,
    pub area_error: f64,
    pub centroid: DVec3,
    /// The extent of the surface crossings found (exact points of the surface).
    pub bbox: Aabb3,
    /// Rays traced in all.
    pub rays: u64,
    /// Initial samples per side (base grid cells per side of the final resolution for the
    /// grid quadrature).
    pub grid: u32,
    /// The tolerance was reached (otherwise `max_rays` stopped the refinement).
    pub converged: bool,
    /// Primitives of a closed form ([`closed_form`], [`box_cells`]; then no ray was
    /// traced), 0 when integrated.
    pub closed_form_parts: u64,
}

impl MassProperties {
    /// The properties of the empty solid.
    pub fn empty() -> MassProperties {
        MassProperties {
            volume: 0.0,
            volume_error: 0.0,
            area: 0.0,
            area_error: 0.0,
            centroid: DVec3::ZERO,
            bbox: Aabb3::EMPTY,
            rays: 0,
            grid: 0,
            converged: true,
            closed_form_parts: 0,
        }
    }
}
/// Mass properties of the solid inside `bbox` (a box that contains it) to the relative
/// tolerance `accuracy.tolerance`, by nested adaptive quadrature along each axis, calling
/// `progress` with the rays traced so far after each axis.
pub fn mass_properties<S: RayIntervals>(
    solid: &S,
    bbox: &Aabb3,
    accuracy: &Accuracy,
    mut progress: impl FnMut(u64),
) -> MassProperties {
    let size = bbox.size();
    if bbox.is_empty() || size.min_element() <= 0.0 || !size.is_finite() {
        return MassProperties::empty();
    }
    let rays = AtomicU64::new(0);
    let samples = SAMPLES as usize;
    let mut axes = Vec::with_capacity(3);
    for axis in 0..3 {
        let a = rows::Axis::new(
            solid,
            bbox,
            axis,
            accuracy.tolerance,
            samples,
            &rays,
            accuracy.max_rays,
        );
        axes.push(a.integrate());
        progress(rays.load(Ordering::Relaxed));
    }
    let volume = axes.iter().map(|a| a.volume).sum::<f64>() / 3.0;
    let moment = axes.iter().map(|a| a.moment).sum::<DVec3>() / 3.0;
    let area: f64 = axes.iter().map(|a| a.area).sum();
    let spread = axes
        .iter()
        .map(|a| (a.volume - volume).abs())
        .fold(0.0, f64::max);
    let volume_error = axes.iter().map(|a| a.volume_error).fold(0.0, f64::max) + spread;
    let area_error: f64 = axes.iter().map(|a| a.area_error).sum();
    let rays = rays.load(Ordering::Relaxed);
    let empty = volume == 0.0;
    let (lo, hi) = axes.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), a| (lo.min(a.lo), hi.max(a.hi)),
    );
    MassProperties {
        volume,
        volume_error,
        area,
        area_error,
        centroid: if empty { DVec3::ZERO } else { moment / volume },
        bbox: if empty {
            Aabb3::EMPTY
        } else {
            Aabb3::new(lo, hi)
        },
        rays,
        grid: samples as u32,
        closed_form_parts: 0,
        converged: rays <= accuracy.max_rays
            && volume_error <= accuracy.tolerance * volume.abs()
            && area_error <= accuracy.tolerance.sqrt() * area.abs(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::{Crossing, Interval};

    /// The exact intervals of a sphere of radius `r` at `c`, for testing the quadrature alone.
    fn sphere(c: DVec3, r: f64) -> impl Fn(&Ray, &mut Intervals) + Sync {
        move |ray: &Ray, out: &mut Intervals| {
            let oc = ray.origin - c;
            let a = ray.dir.length_squared();
            let b = oc.dot(ray.dir);
            let disc = b * b - a * (oc.length_squared() - r * r);
            if disc > 0.0 {
                let s = disc.sqrt();
                let (t0, t1) = ((-b - s) / a, (-b + s) / a);
                let crossing = |t: f64| Crossing {
                    t,
                    normal: ray.at(t) - c,
                    leaf: LeafId(0),
                };
                out.push(Interval {
                    enter: crossing(t0),
                    exit: crossing(t1),
                });
            }
        }
    }

    #[test]
    fn sphere_volume_area_and_centroid_converge() {
        let c = DVec3::new(1.0, -2.0, 0.5);
        let r = 1.5;
        let bbox = Aabb3::new(c - DVec3::splat(r), c + DVec3::splat(r));
        let acc = Accuracy {
            tolerance: 1e-5,
            ..Accuracy::default()
        };
        let m = mass_properties(&sphere(c, r), &bbox, &acc, |_| {});
        let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let a = 4.0 * std::f64::consts::PI * r * r;
        assert!(m.converged);
        // The estimate bounds the true error here (the sequence converges monotonically).
        assert!((m.volume - v).abs() <= 1e-5 * v, "{} vs {v}", m.volume);
        assert!((m.volume - v).abs() <= m.volume_error + 1e-12 * v);
        // The area converges more slowly (crossings near the silhouettes are grazing).
        assert!((m.area - a).abs() <= 3e-3 * a, "{} vs {a}", m.area);
        assert!((m.centroid - c).length() <= 1e-9 * r);
        assert!((m.bbox.min - (c - DVec3::splat(r))).max_element() < 1e-3 * r);
    }

    #[test]
    fn an_empty_solid_has_no_volume() {
        let nothing = |_: &Ray, _: &mut Intervals| {};
        let bbox = Aabb3::new(DVec3::ZERO, DVec3::ONE);
        let m = mass_properties(&nothing, &bbox, &Accuracy::default(), |_| {});
        assert_eq!(m.volume, 0.0);
        assert_eq!(m.area, 0.0);
        assert!(m.bbox.is_empty());
    }
}
