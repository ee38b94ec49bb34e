//! Unit tests of the edge-collapse loop: topology and shape alone (a budget so large the
//! exact-surface test always passes).

use super::*;
use crate::sdf::DistanceField;
use crate::trace::Tracer;

fn tree() -> crate::csg::LoweredTree {
    let model = crate::lang::load_source(
        std::path::Path::new("t.scad"),
        "cube(2, center=true);".into(),
        &Default::default(),
    );
    crate::csg::lower(&model.tree).expect("lowers")
}

/// Decimates with a budget so large that only topology and shape can refuse.
fn decimate_freely(positions: &[DVec3], triangles: &[[u32; 3]]) -> Outcome {
    let tree = tree();
    let tracer = Tracer::new(&tree).unwrap();
    let field = DistanceField::new(&tree);
    let local = crate::mesh::local_field::LocalField::new(&field, positions, 1.0);
    let surface = Exact {
        tracer: &tracer,
        field: &local,
        h: 1.0,
    };
    let keys = vec![0; triangles.len()];
    let frozen = vec![false; positions.len()];
    let budget = vec![1e9; positions.len()];
    decimate(positions, triangles, &keys, &frozen, &surface, &budget)
}

fn tetrahedron(offset: DVec3, first: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let p = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 0.0, 1.0),
    ]
    .map(|p| p + offset);
    let t = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]].map(|t| t.map(|i| i + first));
    (p.to_vec(), t.to_vec())
}

#[test]
fn the_link_condition_keeps_a_tetrahedron_and_separate_shells() {
    // Every edge of a tetrahedron has its two opposite vertices as common neighbours,
    // but the opposite edge is in both stars: collapsing would leave two triangles
    // back to back. Two tetrahedra share no edge, so they cannot merge either.
    let (mut p, mut t) = tetrahedron(DVec3::ZERO, 0);
    let (p2, t2) = tetrahedron(DVec3::new(0.5, 0.5, 0.5), 4);
    p.extend(p2);
    t.extend(t2);
    let out = decimate_freely(&p, &t);
    assert_eq!(out.collapses, 0);
    assert_eq!(out.triangles.len(), 8);
}

#[test]
fn an_octahedron_collapses_no_further_than_a_closed_manifold() {
    let p = [
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let t = [
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    let out = decimate_freely(&p, &t);
    // Closed: every directed edge once, its reverse once.
    let mut directed: Vec<(u32, u32)> = out
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    directed.sort_unstable();
    let before = directed.len();
    directed.dedup();
    assert_eq!(
        directed.len(),
        before,
        "an edge used twice in one direction"
    );
    for &(a, b) in &directed {
        assert!(directed.binary_search(&(b, a)).is_ok(), "open edge {a} {b}");
    }
    // The smallest closed 2-manifold is the tetrahedron.
    assert!(out.triangles.len() >= 4);
    assert_eq!(
        out.triangles.len() as u64,
        8 - 2 * out.collapses,
        "each collapse removes two triangles"
    );
}

#[test]
fn quality_is_one_for_an_equilateral_triangle_and_small_for_a_sliver() {
    let s = 3f64.sqrt() / 2.0;
    let q = quality(DVec3::ZERO, DVec3::X, DVec3::new(0.5, s, 0.0));
    assert!((q - 1.0).abs() < 1e-12);
    let t = 1e-4;
    let sliver = quality(DVec3::ZERO, DVec3::X, DVec3::new(0.5, t, 0.0));
    // Area t/2, squared sides 1 + 2·(1/4 + t²): 2√3·t / (1.5 + 2t²).
    let expected = 2.0 * 3f64.sqrt() * t / (1.5 + 2.0 * t * t);
    assert!((sliver - expected).abs() < 1e-15, "{sliver}");
}

#[test]
fn keys_order_by_cost_then_length_then_vertices() {
    assert!(key(1e-6, 5.0, 3, 9) < key(2e-6, 0.1, 0, 1));
    assert!(key(0.0, 1.0, 7, 8) < key(0.0, 2.0, 0, 1));
    assert!(key(0.0, 1.0, 1, 9) < key(0.0, 1.0, 2, 3));
    // The pair names the edge whatever the order it is given in.
    assert_eq!(key(0.5, 1.0, 4, 2), key(0.5, 1.0, 2, 4));
}
