//! Benchmarks of the signed distance field: samples per second, single-threaded, with and
//! without interval pruning over 32³ chunks (what the mesher will do).
//!
//! Models: `models/dice.scad` (a die: cube ∩ sphere minus 21 spherical pips, 23 leaves),
//! `models/csg-dice.scad` (cube ∩ sphere minus three cylinders, 5 leaves) and
//! `models/sphere-grid.scad` (a union of 1,000 spheres on a 10 × 10 × 10 grid). Each is
//! covered by a 128³ grid of sample points (4 × 4 × 4 chunks of 32³ points) over its box
//! grown by 5 %. Throughputs are in samples (grid points) per second:
//!
//! - `unpruned/point`: [`DistanceField::distance`] at every point of 4 chunks;
//! - `unpruned/block`: the full tape's [`Tape::distances`] (blocks of points) on them;
//! - `pruned chunks`: the whole grid; each chunk is pruned ([`PruneMode::Sign`]) to its
//!   box, chunks proven empty or full are skipped, the others sampled with their tape.
//!   Every grid point counts, skipped or not (effective samples per second);
//! - `pruned chunks + 8³ blocks`: as above, and each chunk's tape is pruned again over its
//!   64 sub-blocks of 8³ points (an octree step), skipping those proven empty or full;
//! - `pruned tapes only`: sampling with the chunk tapes made beforehand (the raw rate near
//!   the surface; only the points actually sampled count).
//!
//! Run with `cargo bench --bench sdf`; chunk statistics are printed once per model.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use csgkit::csg::bounds::Aabb3;
use csgkit::csg::lower;
use csgkit::csg::lowered::LoweredTree;
use csgkit::lang::{LoadOptions, load_file};
use csgkit::sdf::{DistanceField, PruneMode, Pruned, Tape};
use glam::DVec3;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

const CHUNK: usize = 32;
const CHUNKS: usize = 4;
const SUB: usize = 8;

fn model(name: &str) -> Option<LoweredTree> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(name);
    let Ok(model) = load_file(&path, &LoadOptions::default()) else {
        eprintln!("{}: not found, skipped", path.display());
        return None;
    };
    assert!(!model.failed, "{name} fails to evaluate");
    Some(lower(&model.tree).expect("lowers"))
}

/// A chunk: its points (x fastest), its box, and its 8³ sub-blocks (points, box).
struct Chunk {
    pts: Vec<DVec3>,
    bbox: Aabb3,
    subs: Vec<(Vec<DVec3>, Aabb3)>,
}

fn chunk(b: &Aabb3, i: usize, j: usize, k: usize) -> Chunk {
    let n = CHUNK * CHUNKS;
    let step = b.size() / (n - 1) as f64;
    let at = |x: usize, y: usize, z: usize| {
        let g = DVec3::new(
            (i * CHUNK + x) as f64,
            (j * CHUNK + y) as f64,
            (k * CHUNK + z) as f64,
        );
        b.min + g * step
    };
    let mut pts = Vec::with_capacity(CHUNK.pow(3));
    for z in 0..CHUNK {
        for y in 0..CHUNK {
            for x in 0..CHUNK {
                pts.push(at(x, y, z));
            }
        }
    }
    let mut subs = Vec::new();
    for sz in (0..CHUNK).step_by(SUB) {
        for sy in (0..CHUNK).step_by(SUB) {
            for sx in (0..CHUNK).step_by(SUB) {
                let mut sp = Vec::with_capacity(SUB.pow(3));
                for z in sz..sz + SUB {
                    for y in sy..sy + SUB {
                        for x in sx..sx + SUB {
                            sp.push(at(x, y, z));
                        }
                    }
                }
                let sb = Aabb3::from_points(sp.iter().copied());
                subs.push((sp, sb));
            }
        }
    }
    let bbox = Aabb3::from_points(pts.iter().copied());
    Chunk { pts, bbox, subs }
}

fn chunks(b: &Aabb3) -> Vec<Chunk> {
    let mut out = Vec::new();
    for k in 0..CHUNKS {
        for j in 0..CHUNKS {
            for i in 0..CHUNKS {
                out.push(chunk(b, i, j, k));
            }
        }
    }
    out
}

fn pruned_chunks(field: &DistanceField, all: &[Chunk], out: &mut [f64]) -> f64 {
    let mut acc = 0.0;
    for c in all {
        match field.prune(&c.bbox, PruneMode::Sign) {
            Pruned::Empty => acc += 1.0,
            Pruned::Full => acc -= 1.0,
            Pruned::Tape(t) => {
                t.distances(&c.pts, out);
                acc += out[0];
            }
        }
    }
    acc
}

fn pruned_blocks(field: &DistanceField, all: &[Chunk], out: &mut [f64]) -> f64 {
    let mut acc = 0.0;
    for c in all {
        let Pruned::Tape(t) = field.prune(&c.bbox, PruneMode::Sign) else {
            continue;
        };
        for (pts, b) in &c.subs {
            if let Pruned::Tape(s) = t.prune(b, PruneMode::Sign) {
                s.distances(pts, out);
                acc += out[0];
            }
        }
    }
    acc
}

fn bench_model(c: &mut Criterion, name: &str, tree: &LoweredTree) {
    let field = DistanceField::new(tree);
    let bb = tree.bbox().expect("a solid");
    let grow = bb.size() * 0.05;
    let bb = Aabb3::new(bb.min - grow, bb.max + grow);
    let all = chunks(&bb);
    let mut out = vec![0.0; CHUNK.pow(3)];

    // Statistics.
    let (mut empty, mut full) = (0, 0);
    let mut tapes: Vec<(Tape, &Vec<DVec3>)> = Vec::new();
    for ch in &all {
        match field.prune(&ch.bbox, PruneMode::Sign) {
            Pruned::Empty => empty += 1,
            Pruned::Full => full += 1,
            Pruned::Tape(t) => tapes.push((t, &ch.pts)),
        }
    }
    let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len().max(1) as f64;
    let leaves: Vec<usize> = tapes.iter().map(|(t, _)| t.leaves().len()).collect();
    let mut sub_leaves = Vec::new();
    for ch in &all {
        if let Pruned::Tape(t) = field.prune(&ch.bbox, PruneMode::Sign) {
            for (_, b) in &ch.subs {
                if let Pruned::Tape(s) = t.prune(b, PruneMode::Sign) {
                    sub_leaves.push(s.leaves().len());
                }
            }
        }
    }
    eprintln!(
        "{name}: {} leaves; {} chunks of {CHUNK}³ points: {empty} empty, {full} full, {} sampled \
         with {:.1} leaves on average; of their {SUB}³ blocks {} of {} sampled, with {:.1} leaves",
        tree.leaves.len(),
        all.len(),
        tapes.len(),
        mean(&leaves),
        sub_leaves.len(),
        tapes.len() * (CHUNK / SUB).pow(3),
        mean(&sub_leaves),
    );

    let mut group = c.benchmark_group(format!("sdf/{name}"));
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    let some: Vec<&Chunk> = all.iter().skip(all.len() / 2 - 2).take(4).collect();
    group.throughput(Throughput::Elements((some.len() * CHUNK.pow(3)) as u64));
    group.bench_function("unpruned/point", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for ch in &some {
                for p in &ch.pts {
                    acc += field.distance(*p);
                }
            }
            black_box(acc)
        })
    });
    let full_tape = field.tape();
    group.bench_function("unpruned/block", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for ch in &some {
                full_tape.distances(&ch.pts, &mut out);
                acc += out[0];
            }
            black_box(acc)
        })
    });
    group.throughput(Throughput::Elements((all.len() * CHUNK.pow(3)) as u64));
    group.bench_function("pruned chunks", |b| {
        b.iter(|| black_box(pruned_chunks(&field, &all, &mut out)))
    });
    group.bench_function("pruned chunks + 8³ blocks", |b| {
        b.iter(|| black_box(pruned_blocks(&field, &all, &mut out)))
    });
    group.throughput(Throughput::Elements(
        (tapes.len().max(1) * CHUNK.pow(3)) as u64,
    ));
    group.bench_function("pruned tapes only", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for (t, pts) in &tapes {
                t.distances(pts, &mut out);
                acc += out[0];
            }
            black_box(acc)
        })
    });
    group.finish();
}

fn models(c: &mut Criterion) {
    for (name, file) in [
        ("dice", "dice.scad"),
        ("csg-dice", "csg-dice.scad"),
        ("sphere-grid", "sphere-grid.scad"),
    ] {
        if let Some(tree) = model(file) {
            bench_model(c, name, &tree);
        }
    }
}

criterion_group!(benches, models);
criterion_main!(benches);
