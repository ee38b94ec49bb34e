//! Primary rays per second of the exact tracer: a 1024 × 1024 orthographic view, rows in
//! parallel (rayon), one closest hit per pixel, for the four models of issue 3:
//!
//! - a sphere;
//! - the "dice", `models/csg-dice.scad` (cube ∩ sphere minus three cylinders);
//! - a 10 × 10 × 10 grid of spheres, `models/sphere-grid.scad` (a union of 1,000);
//! - the Menger sponge of level 3, `fixtures/reference-models/menger3.scad` (a cube minus
//!   273 bars).
//!
//! The scenes, the view (from the direction (1, −1.2, 0.9), framed to the box's bounding
//! sphere) and the frames are `csgkit::bench`, shared with `csgkit bench trace`.
//! Throughput is reported as elements (rays) per second. Also timed: all intervals per ray
//! (`intervals`, the path volume integration takes), shadow-style `occluded` queries, and
//! the closest hit by Kensler's single-hit state tables (`closest_hit_single`,
//! `csgkit::trace::kensler`) beside the interval one, and the closest hits of each row in
//! packets of four rays (`closest_hits`, `Tracer::closest_hits`: the same hits).
//! Run with `cargo bench --bench trace`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use csgkit::bench::{
    MODELS, OrthoView, ViewDirection, frame_hits, frame_hits_packets, frame_hits_single,
    frame_intervals, frame_occluded,
};
use csgkit::trace::Tracer;
use std::hint::black_box;
use std::time::Duration;

const N: usize = 1024;

fn bench(c: &mut Criterion) {
    let models: Vec<_> = MODELS
        .iter()
        .map(|m| (m.name, m.lowered().expect("benchmark model")))
        .collect();
    for (kind, f) in [
        ("closest_hit", frame_hits as fn(&Tracer, &OrthoView) -> u64),
        ("closest_hits", frame_hits_packets),
        ("closest_hit_single", frame_hits_single),
        ("intervals", frame_intervals),
        ("occluded", frame_occluded),
    ] {
        let mut g = c.benchmark_group(format!("trace_{kind}_1024x1024"));
        g.throughput(Throughput::Elements((N * N) as u64));
        g.sample_size(10);
        g.measurement_time(Duration::from_secs(4));
        for (name, tree) in &models {
            let tracer = Tracer::new(tree).unwrap();
            let view = OrthoView::new(&tree.bbox().unwrap(), N, ViewDirection::Oblique);
            if kind == "closest_hit" {
                let hits = f(&tracer, &view);
                eprintln!(
                    "{name}: {:.1}% of the rays hit",
                    100.0 * hits as f64 / view.rays() as f64
                );
            }
            g.bench_function(*name, |b| b.iter(|| black_box(f(&tracer, &view))));
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
