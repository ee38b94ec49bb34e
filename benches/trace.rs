//! Primary rays per second of the exact tracer: a 1024 × 1024 orthographic view, rows in
//! parallel (rayon), one closest hit per pixel, for the four models of issue 3:
//!
//! - a sphere;
//! - the "dice", `models/csg-dice.scad` (cube ∩ sphere minus three cylinders);
//! - a 10 × 10 × 10 grid of spheres, `models/sphere-grid.scad` (a union of 1,000);
//! - the Menger sponge of level 3, `fixtures/reference-models/menger3.scad` (a cube minus
//!   273 bars).
//!
//! The view looks at the model's box from the direction (1, −1.2, 0.9), framed to the box's
//! bounding sphere. Throughput is reported as elements (rays) per second. Also timed: all
//! intervals per ray (`intervals`, the path volume integration takes) and shadow-style
//! `occluded` queries. Run with `cargo bench --bench trace`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use csgkit::csg::lowered::LoweredTree;
use csgkit::lang::{LoadOptions, load_source};
use csgkit::trace::{Intervals, Ray, Tracer};
use glam::DVec3;
use rayon::prelude::*;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

const N: usize = 1024;

fn load(rel: &str, text: Option<&str>) -> LoweredTree {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    let text = match text {
        Some(t) => t.to_string(),
        None => std::fs::read_to_string(&path).expect("model file"),
    };
    let model = load_source(&path, text, &LoadOptions::default());
    assert!(!model.failed, "{rel} failed");
    csgkit::csg::lower(&model.tree).expect("lowering")
}

/// The rays of an orthographic view: pixel (i, j) → ray.
struct View {
    origin0: DVec3,
    du: DVec3,
    dv: DVec3,
    dir: DVec3,
}

impl View {
    fn new(tree: &LoweredTree) -> View {
        let b = tree.bbox().unwrap();
        let c = b.center();
        let r = b.size().length() * 0.5;
        let dir = -DVec3::new(1.0, -1.2, 0.9).normalize();
        let u = dir.cross(DVec3::Z).normalize();
        let v = u.cross(dir);
        let px = 2.0 * r / N as f64;
        View {
            origin0: c - dir * (2.0 * r) - u * r - v * r + (u + v) * (0.5 * px),
            du: u * px,
            dv: v * px,
            dir,
        }
    }

    fn ray(&self, i: usize, j: usize) -> Ray {
        Ray::new(
            self.origin0 + self.du * i as f64 + self.dv * j as f64,
            self.dir,
        )
    }
}

fn frame_hits(tracer: &Tracer, view: &View) -> usize {
    (0..N)
        .into_par_iter()
        .map(|j| {
            (0..N)
                .filter(|&i| {
                    tracer
                        .closest_hit(&view.ray(i, j), 0.0, f64::INFINITY)
                        .is_some()
                })
                .count()
        })
        .sum()
}

fn frame_intervals(tracer: &Tracer, view: &View) -> usize {
    (0..N)
        .into_par_iter()
        .map_init(Intervals::new, |out, j| {
            let mut n = 0;
            for i in 0..N {
                tracer.intervals(&view.ray(i, j), f64::NEG_INFINITY, f64::INFINITY, out);
                n += out.len();
            }
            n
        })
        .sum()
}

fn frame_occluded(tracer: &Tracer, view: &View) -> usize {
    (0..N)
        .into_par_iter()
        .map(|j| {
            (0..N)
                .filter(|&i| tracer.occluded(&view.ray(i, j), 0.0, f64::INFINITY))
                .count()
        })
        .sum()
}

fn models() -> Vec<(&'static str, LoweredTree)> {
    vec![
        ("sphere", load("sphere.scad", Some("sphere(r = 1);"))),
        ("dice", load("models/csg-dice.scad", None)),
        ("spheres_1000", load("models/sphere-grid.scad", None)),
        (
            "menger3",
            load("fixtures/reference-models/menger3.scad", None),
        ),
    ]
}

fn bench(c: &mut Criterion) {
    let models = models();
    for (kind, f) in [
        ("closest_hit", frame_hits as fn(&Tracer, &View) -> usize),
        ("intervals", frame_intervals),
        ("occluded", frame_occluded),
    ] {
        let mut g = c.benchmark_group(format!("trace_{kind}_1024x1024"));
        g.throughput(Throughput::Elements((N * N) as u64));
        g.sample_size(10);
        g.measurement_time(Duration::from_secs(4));
        for (name, tree) in &models {
            let tracer = Tracer::new(tree).unwrap();
            let view = View::new(tree);
            if kind == "closest_hit" {
                let hits = f(&tracer, &view);
                eprintln!(
                    "{name}: {:.1}% of the rays hit",
                    100.0 * hits as f64 / (N * N) as f64
                );
            }
            g.bench_function(*name, |b| b.iter(|| black_box(f(&tracer, &view))));
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
