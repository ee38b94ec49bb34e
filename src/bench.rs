//! The scenes and frames of the tracer benchmark, shared by `benches/trace.rs` (criterion)
//! and `csgkit bench trace`: the four models of issue 3 (a sphere; the "dice", cube ∩ sphere
//! minus three cylinders; a 10 × 10 × 10 union of spheres; the Menger sponge of level 3),
//! an orthographic view framed to the model's bounding sphere, and one frame of primary
//! rays traced with rayon over rows, by either closest-hit kernel ([`Kernel`]).
//!
//! The model sources are compiled in (`include_str!`), so the command measures the same
//! models wherever it runs. This module knows nothing of timing, printing or the command
//! line; it must not change what the tracer does.

use crate::csg::bounds::Aabb3;
use crate::csg::lowered::LoweredTree;
use crate::lang::{LoadOptions, load_source};
use crate::trace::{Intervals, Ray, Tracer};
use glam::DVec3;
use rayon::prelude::*;
use std::path::Path;

/// One benchmark model: its name, where its source lives in the repository, the source,
/// and the goal in millions of primary rays per second on 2 cores (if any).
#[derive(Clone, Copy, Debug)]
pub struct BenchModel {
    pub name: &'static str,
    pub path: &'static str,
    pub source: &'static str,
    pub goal_mrays: Option<f64>,
}

/// The four models of issue 3's benchmark, in the order the README lists them.
pub const MODELS: [BenchModel; 4] = [
    BenchModel {
        name: "sphere",
        path: "sphere.scad",
        source: "sphere(r = 1);",
        goal_mrays: None,
    },
    BenchModel {
        name: "dice",
        path: "models/csg-dice.scad",
        source: include_str!("../models/csg-dice.scad"),
        goal_mrays: Some(20.0),
    },
    BenchModel {
        name: "spheres_1000",
        path: "models/sphere-grid.scad",
        source: include_str!("../models/sphere-grid.scad"),
        goal_mrays: Some(5.0),
    },
    BenchModel {
        name: "menger3",
        path: "fixtures/reference-models/menger3.scad",
        source: include_str!("../fixtures/reference-models/menger3.scad"),
        goal_mrays: Some(2.0),
    },
];

impl BenchModel {
    /// Evaluates and lowers the model; the sources are fixed, so failure is a bug, reported
    /// as a message rather than a panic.
    pub fn lowered(&self) -> Result<LoweredTree, String> {
        let model = load_source(
            Path::new(self.path),
            self.source.to_string(),
            &LoadOptions::default(),
        );
        if model.failed {
            return Err(format!(
                "{}: the benchmark model failed to evaluate",
                self.path
            ));
        }
        crate::csg::lower(&model.tree).map_err(|e| format!("{}: {}", self.path, e.message))
    }
}

/// The direction a view looks along.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewDirection {
    /// From (1, −1.2, 0.9) towards the model: no face is seen edge-on (the timed view).
    Oblique,
    /// Down the −z axis with the pixel rows along x: the hit fraction is the area of the
    /// model's shadow on the xy plane, which has closed forms for the four models.
    AlongZ,
}

/// The rays of an orthographic `n × n` view of a box's bounding sphere: pixel (i, j) → ray
/// through the pixel's centre.
#[derive(Clone, Copy, Debug)]
pub struct OrthoView {
    pub n: usize,
    origin0: DVec3,
    du: DVec3,
    dv: DVec3,
    dir: DVec3,
    /// The side of the square the view covers, in model units (the box's diagonal).
    pub side: f64,
}

impl OrthoView {
    /// The view of `bbox`'s bounding sphere (centred on the box, radius half its diagonal)
    /// from twice that radius away.
    pub fn new(bbox: &Aabb3, n: usize, direction: ViewDirection) -> OrthoView {
        let c = bbox.center();
        let r = bbox.size().length() * 0.5;
        let (dir, u) = match direction {
            ViewDirection::Oblique => {
                let dir = -DVec3::new(1.0, -1.2, 0.9).normalize();
                (dir, dir.cross(DVec3::Z).normalize())
            }
            ViewDirection::AlongZ => (-DVec3::Z, DVec3::X),
        };
        let v = u.cross(dir);
        let n = n.max(1);
        let px = 2.0 * r / n as f64;
        OrthoView {
            n,
            origin0: c - dir * (2.0 * r) - u * r - v * r + (u + v) * (0.5 * px),
            du: u * px,
            dv: v * px,
            dir,
            side: 2.0 * r,
        }
    }

    /// The ray through the centre of pixel (i, j).
    pub fn ray(&self, i: usize, j: usize) -> Ray {
        Ray::new(
            self.origin0 + self.du * i as f64 + self.dv * j as f64,
            self.dir,
        )
    }

    /// The number of rays in one frame.
    pub fn rays(&self) -> u64 {
        (self.n * self.n) as u64
    }
}

/// How a closest hit is found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// [`Tracer::closest_hit`]: interval lists through the boolean nodes.
    Intervals,
    /// [`Tracer::closest_hit_single`]: Kensler's single-hit state tables.
    SingleHit,
    /// [`Tracer::closest_hits`]: each row in packets of four neighbouring rays (the same
    /// hits as [`Kernel::Intervals`]).
    Packets,
}

/// Traces one frame, the closest hit per pixel, rows in parallel; returns how many hit.
/// The count is a sum of per-row integers, so it does not depend on the thread count.
pub fn frame_hits(tracer: &Tracer, view: &OrthoView) -> u64 {
    frame_hits_with(tracer, view, Kernel::Intervals)
}

/// As [`frame_hits`] by the single-hit state tables ([`Kernel::SingleHit`]).
pub fn frame_hits_single(tracer: &Tracer, view: &OrthoView) -> u64 {
    frame_hits_with(tracer, view, Kernel::SingleHit)
}

/// As [`frame_hits`] in packets of four rays ([`Kernel::Packets`]).
pub fn frame_hits_packets(tracer: &Tracer, view: &OrthoView) -> u64 {
    frame_hits_with(tracer, view, Kernel::Packets)
}

/// As [`frame_hits`] with the given kernel.
pub fn frame_hits_with(tracer: &Tracer, view: &OrthoView, kernel: Kernel) -> u64 {
    if kernel == Kernel::Packets {
        return (0..view.n)
            .into_par_iter()
            .map_init(
                || (Vec::new(), Vec::new()),
                |(rays, hits), j| {
                    rays.clear();
                    rays.extend((0..view.n).map(|i| view.ray(i, j)));
                    tracer.closest_hits(rays, 0.0, f64::INFINITY, hits);
                    hits.iter().filter(|h| h.is_some()).count() as u64
                },
            )
            .sum();
    }
    (0..view.n)
        .into_par_iter()
        .map(|j| {
            (0..view.n)
                .filter(|&i| {
                    let ray = view.ray(i, j);
                    match kernel {
                        Kernel::Intervals => tracer.closest_hit(&ray, 0.0, f64::INFINITY),
                        Kernel::SingleHit => tracer.closest_hit_single(&ray, 0.0, f64::INFINITY),
                        Kernel::Packets => unreachable!("traced above"),
                    }
                    .is_some()
                })
                .count() as u64
        })
        .sum()
}

/// Traces one frame on the all-intervals path; returns the total number of intervals.
pub fn frame_intervals(tracer: &Tracer, view: &OrthoView) -> u64 {
    (0..view.n)
        .into_par_iter()
        .map_init(Intervals::new, |out, j| {
            let mut n = 0;
            for i in 0..view.n {
                tracer.intervals(&view.ray(i, j), f64::NEG_INFINITY, f64::INFINITY, out);
                n += out.len() as u64;
            }
            n
        })
        .sum()
}

/// Traces one frame of shadow-style queries; returns how many rays are blocked.
pub fn frame_occluded(tracer: &Tracer, view: &OrthoView) -> u64 {
    (0..view.n)
        .into_par_iter()
        .map(|j| {
            (0..view.n)
                .filter(|&i| tracer.occluded(&view.ray(i, j), 0.0, f64::INFINITY))
                .count() as u64
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn sphere_grid_is_one_union_of_1000_spheres() {
        use crate::csg::lowered::{LKind, Primitive, Root};
        let tree = MODELS[2].lowered().unwrap();
        let Root::Solid(root) = tree.root else {
            panic!("the grid is not a solid")
        };
        assert!(matches!(tree.node(root).kind, LKind::Union(_)));
        assert_eq!(tree.children(root).len(), 1000);
        let spheres = tree
            .leaves
            .iter()
            .filter(|l| matches!(l.primitive, Primitive::Sphere { .. }))
            .count();
        assert_eq!((tree.leaves.len(), spheres), (1000, 1000));
    }

    #[test]
    fn a_sphere_fills_pi_over_12_of_its_oblique_view() {
        // Unit sphere, box [-1, 1]³: the view's side is the box diagonal 2√3, so the hit
        // fraction is π / 12, to within the sampling bound of a convex region of perimeter
        // L = 2π at pixel pitch px: L·px/√2 + π px²/2 (tests/cli_bench.rs derives it).
        let tree = MODELS[0].lowered().unwrap();
        let tracer = Tracer::new(&tree).unwrap();
        let view = OrthoView::new(&tree.bbox().unwrap(), 128, ViewDirection::Oblique);
        let fraction = frame_hits(&tracer, &view) as f64 / view.rays() as f64;
        let px = view.side / 128.0;
        let bound = (2.0 * PI * px / 2f64.sqrt() + PI * px * px / 2.0) / (view.side * view.side);
        assert!(
            (fraction - PI / 12.0).abs() <= bound,
            "{fraction} vs {} ± {bound}",
            PI / 12.0
        );
    }
}
