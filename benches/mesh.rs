//! Benchmarks of meshing: the grid mesh (`--no-simplify`) of the peer benchmark's small
//! models at the tolerances that give them a volume error of 0.1 % (`bench/mesh_peers.py`
//! finds them), and the validation of that mesh on its own.
//!
//! Models: the torus R = 2, r = 0.5 (`fixtures/reference-models/torus_R2_r05.scad`, T =
//! 0.0536, 39 k triangles), the cube with three holes (`bench/models/cube_three_holes.scad`,
//! T = 0.0695) and the dice (`models/dice.scad`, T = 0.624). One iteration is one whole
//! [`mesh_solid`] call: sampling, surface nets, exact refinement, untangling and
//! validation, deviation measured (what `csgkit mesh --no-simplify` reports as seconds,
//! less the final validation).
//!
//! Run with `cargo bench --bench mesh`.

use criterion::{Criterion, criterion_group, criterion_main};
use csgkit::csg::lower;
use csgkit::csg::lowered::LoweredTree;
use csgkit::lang::{LoadOptions, load_file};
use csgkit::mesh::{MeshOptions, mesh_solid, validate::validate};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

const MODELS: [(&str, &str, f64); 3] = [
    (
        "torus",
        "fixtures/reference-models/torus_R2_r05.scad",
        0.0536,
    ),
    ("holes", "bench/models/cube_three_holes.scad", 0.0695),
    ("dice", "models/dice.scad", 0.624),
];

fn model(path: &str) -> LoweredTree {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let model = load_file(&path, &LoadOptions::default()).expect("bundled model loads");
    assert!(!model.failed, "{} fails to evaluate", path.display());
    lower(&model.tree).expect("lowers")
}

/// The grid mesh (no simplification) at `tolerance`.
fn grid_mesh(tolerance: f64) -> MeshOptions {
    MeshOptions {
        tolerance: Some(tolerance),
        simplify: false,
        ..MeshOptions::default()
    }
}

fn bench_mesh(c: &mut Criterion) {
    let mut group = c.benchmark_group("grid mesh");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    for (name, path, tolerance) in MODELS {
        let tree = model(path);
        let options = grid_mesh(tolerance);
        group.bench_function(name, |b| {
            b.iter(|| mesh_solid(black_box(&tree), &options).expect("meshes"))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("validate");
    group.sample_size(20);
    for (name, path, tolerance) in MODELS {
        let tree = model(path);
        let mesh = mesh_solid(&tree, &grid_mesh(tolerance))
            .expect("meshes")
            .mesh;
        group.bench_function(name, |b| b.iter(|| validate(black_box(&mesh))));
    }
    group.finish();
}

criterion_group!(benches, bench_mesh);
criterion_main!(benches);
