//! Benchmarks of the model language: parsing alone, and parsing with evaluation.
//!
//! Issue 2 asks that `csgkit tree` on a 10,000-primitive model (a `for` loop) take well under
//! a second, shown by a criterion benchmark of parsing and evaluation. Three models:
//!
//! - `models/grid10k.scad`: 10,000 spheres from a `for` loop, unioned; also timed with the
//!   rest of what `csgkit tree` does (writing `.csg` text; lowering and writing JSON);
//! - a tail-recursive function of 100,000 steps (the evaluator's tail-call loop);
//! - a list comprehension of 100,000 elements.
//!
//! `load_source` runs on its own thread (with the evaluator's large stack), as the command
//! line does, so that cost is included. Run with `cargo bench --bench lang`.

use criterion::{Criterion, criterion_group, criterion_main};
use csgkit::csg::lower;
use csgkit::io::{CsgDialect, write_csg, write_json};
use csgkit::lang::{LoadOptions, Model, load_source, parser};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

const TAIL_RECURSION: &str = "function g(n, acc = 0) = n <= 0 ? acc : g(n - 1, acc + 1);\n\
                              x = g(100000);\n\
                              echo(x);\n";

const LIST_COMPREHENSION: &str = "x = [for (i = [0:99999]) i * i];\n\
                                  echo(len(x));\n";

fn grid_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models/grid10k.scad")
}

/// Parses and evaluates; panics if the model fails (a benchmark of an error is no benchmark).
fn load(path: &Path, text: &str) -> Model {
    let model = load_source(path, text.to_string(), &LoadOptions::default());
    assert!(
        !model.failed,
        "{} failed: {:?}",
        path.display(),
        model.errors().next()
    );
    model
}

fn parse(name: &str, text: &str) {
    let (_, out) = parser::parse_text(name, text);
    assert!(out.diagnostics.iter().all(|d| !d.is_error()));
    black_box(out);
}

fn grid10k(c: &mut Criterion) {
    let path = grid_path();
    let text = std::fs::read_to_string(&path).expect("models/grid10k.scad");
    let nodes = load(&path, &text).tree.count();
    assert!(nodes > 10_000, "grid10k has only {nodes} nodes");

    let mut group = c.benchmark_group("grid10k");
    group.bench_function("parse", |b| b.iter(|| parse("grid10k.scad", &text)));
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    group.bench_function("parse+evaluate", |b| {
        b.iter(|| black_box(load(&path, &text)))
    });
    group.bench_function("parse+evaluate+write csg", |b| {
        b.iter(|| {
            let model = load(&path, &text);
            black_box(write_csg(&model.tree, CsgDialect::Current))
        })
    });
    group.bench_function("parse+evaluate+lower+write json", |b| {
        b.iter(|| {
            let model = load(&path, &text);
            let lowered = lower(&model.tree).expect("grid10k lowers");
            black_box(write_json(&lowered))
        })
    });
    group.finish();
}

fn tail_recursion(c: &mut Criterion) {
    let path = Path::new("tail_recursion_100k.scad");
    let model = load(path, TAIL_RECURSION);
    assert!(
        model
            .messages
            .iter()
            .any(|m| matches!(m, csgkit::lang::eval::Message::Echo(s) if s == "100000")),
        "the tail recursion did not echo 100000"
    );

    let mut group = c.benchmark_group("tail_recursion_100k");
    group.bench_function("parse", |b| {
        b.iter(|| parse("tail_recursion_100k.scad", TAIL_RECURSION))
    });
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    group.bench_function("parse+evaluate", |b| {
        b.iter(|| black_box(load(path, TAIL_RECURSION)))
    });
    group.finish();
}

fn list_comprehension(c: &mut Criterion) {
    let path = Path::new("list_comprehension_100k.scad");
    let model = load(path, LIST_COMPREHENSION);
    assert!(
        model
            .messages
            .iter()
            .any(|m| matches!(m, csgkit::lang::eval::Message::Echo(s) if s == "100000")),
        "the list comprehension did not echo its length"
    );

    let mut group = c.benchmark_group("list_comprehension_100k");
    group.bench_function("parse", |b| {
        b.iter(|| parse("list_comprehension_100k.scad", LIST_COMPREHENSION))
    });
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    group.bench_function("parse+evaluate", |b| {
        b.iter(|| black_box(load(path, LIST_COMPREHENSION)))
    });
    group.finish();
}

criterion_group!(benches, grid10k, tail_recursion, list_comprehension);
criterion_main!(benches);
