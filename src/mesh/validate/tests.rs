use super::*;

/// The unit cube [0,1]³, 8 vertices and 12 outward triangles.
fn cube() -> IndexedMesh {
    box_mesh([0.0; 3], [1.0; 3])
}

fn box_mesh(lo: [f64; 3], hi: [f64; 3]) -> IndexedMesh {
    let positions = (0..8)
        .map(|i| {
            [
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect();
    // Faces as quads seen from outside, counter-clockwise.
    let quads = [
        [0, 2, 3, 1], // z = lo
        [4, 5, 7, 6], // z = hi
        [0, 1, 5, 4], // y = lo
        [2, 6, 7, 3], // y = hi
        [0, 4, 6, 2], // x = lo
        [1, 3, 7, 5], // x = hi
    ];
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    IndexedMesh {
        positions,
        triangles,
        parts: Vec::new(),
    }
}

fn append(a: &mut IndexedMesh, b: &IndexedMesh) {
    let base = a.positions.len() as u32;
    a.positions.extend_from_slice(&b.positions);
    a.triangles
        .extend(b.triangles.iter().map(|t| t.map(|v| v + base)));
}

fn flipped(mut m: IndexedMesh) -> IndexedMesh {
    for t in &mut m.triangles {
        t.swap(1, 2);
    }
    m
}

#[test]
fn unit_cube_is_printable_with_exact_measures() {
    let r = validate(&cube());
    assert!(r.is_printable(), "{r}");
    assert_eq!(r.volume, 1.0);
    assert_eq!(r.area, 6.0);
    assert_eq!((r.shells, r.genus, r.vertices), (1, Some(0), 8));
}

#[test]
fn a_missing_triangle_leaves_three_open_edges() {
    let mut m = cube();
    m.triangles.remove(5);
    let r = validate(&m);
    assert!(!r.is_printable());
    assert_eq!(r.open_edges.len(), 3);
    assert_eq!(r.problem_count(), 3);
    assert_eq!(r.genus, None);
    // Every open edge lies on the face x = 0 of the removed triangle [0, 6, 2]... and its
    // midpoints are on the square's boundary or diagonal.
    for e in &r.open_edges {
        assert!(e.triangles == 1 && e.at.iter().all(|c| (0.0..=1.0).contains(c)));
    }
}

#[test]
fn one_flipped_triangle_misorients_its_three_edges() {
    let mut m = cube();
    m.triangles[7].swap(1, 2);
    let r = validate(&m);
    assert_eq!(r.misoriented_edges.len(), 3);
    assert_eq!(r.open_edges.len() + r.non_manifold_edges.len(), 0);
    assert!(!r.is_printable());
}

#[test]
fn an_inside_out_cube_is_an_inverted_shell() {
    let r = validate(&flipped(cube()));
    assert_eq!(r.volume, -1.0);
    assert_eq!(r.inverted_shells.len(), 1);
    assert_eq!(r.problem_count(), 1);
}

#[test]
fn a_hollow_cube_with_an_inward_cavity_is_printable() {
    let mut m = box_mesh([-2.0; 3], [2.0; 3]);
    append(&mut m, &flipped(box_mesh([-1.0; 3], [1.0; 3])));
    let r = validate(&m);
    assert!(r.is_printable(), "{r}");
    assert_eq!(r.volume, 64.0 - 8.0);
    assert_eq!((r.shells, r.genus), (2, Some(0)));
    // The same cavity facing outward is wrong.
    let mut bad = box_mesh([-2.0; 3], [2.0; 3]);
    append(&mut bad, &box_mesh([-1.0; 3], [1.0; 3]));
    let r = validate(&bad);
    assert_eq!(r.inverted_shells.len(), 1);
    assert_eq!(r.inverted_shells[0].depth, 1);
}

#[test]
fn two_cubes_touching_at_a_corner_pinch_one_vertex() {
    let mut m = cube();
    append(&mut m, &box_mesh([1.0; 3], [2.0; 3]));
    let r = validate(&m);
    assert_eq!(r.shells, 2);
    assert_eq!(r.vertices, 15);
    assert_eq!(r.non_manifold_vertices.len(), 1);
    assert_eq!(r.non_manifold_vertices[0].at, [1.0; 3]);
    assert_eq!(r.non_manifold_vertices[0].fans, 2);
    assert!(r.is_closed());
    assert!(!r.is_printable());
}

#[test]
fn a_duplicate_triangle_is_non_manifold_and_self_intersecting() {
    let mut m = cube();
    m.triangles.push(m.triangles[0]);
    let r = validate(&m);
    assert_eq!(r.non_manifold_edges.len(), 3);
    assert_eq!(r.self_intersections.len(), 1);
    assert_eq!(r.self_intersections[0].triangles, [0, 12]);
}

#[test]
fn zero_area_and_repeated_vertex_triangles_are_degenerate() {
    let mut m = cube();
    // Split the edge 0–1 at its midpoint with a collinear sliver: triangle [0, 8, 1].
    m.positions.push([0.5, 0.0, 0.0]);
    m.triangles.push([0, 8, 1]);
    m.triangles.push([3, 3, 2]);
    let r = validate(&m);
    assert_eq!(r.degenerate_triangles.len(), 2);
    assert_eq!(r.degenerate_triangles[0].at, [0.5, 0.0, 0.0]);
}

#[test]
fn thresholds_scale_with_the_model() {
    for scale in [1e-9, 1e-3, 1e3, 1e9] {
        let mut m = cube();
        for p in &mut m.positions {
            *p = p.map(|c| c * scale);
        }
        let r = validate(&m);
        assert!(r.is_printable(), "scale {scale}: {r}");
        let want = scale * scale * scale;
        assert!((r.volume - want).abs() <= 4.0 * f64::EPSILON * want);
    }
    // A sliver of height 1e-9 on a unit model is a real triangle, one of 1e-15 is not.
    let sliver = |h: f64| IndexedMesh {
        positions: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.5, h, 0.0]],
        triangles: vec![[0, 1, 2]],
        parts: Vec::new(),
    };
    assert_eq!(validate(&sliver(1e-9)).degenerate_triangles.len(), 0);
    assert_eq!(validate(&sliver(1e-15)).degenerate_triangles.len(), 1);
}

#[test]
fn bad_indices_and_nan_coordinates_are_reported_not_panicked_on() {
    let mut m = cube();
    m.triangles.push([0, 1, 99]);
    m.positions.push([f64::NAN, 0.0, 0.0]);
    m.triangles.push([0, 1, 8]);
    let r = validate(&m);
    assert_eq!(r.invalid_triangles.len(), 2);
    assert_eq!(r.problem_count(), 2);
    assert_eq!(r.volume, 1.0);
}

/// A regular tetrahedron-like solid with apex `top` over the triangle `base` (counter-
/// clockwise seen from above).
fn tetra(base: [[f64; 3]; 3], top: [f64; 3]) -> IndexedMesh {
    IndexedMesh {
        positions: vec![base[0], base[1], base[2], top],
        triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
        parts: Vec::new(),
    }
}

#[test]
fn a_tip_poking_through_a_face_crosses_exactly_three_triangles() {
    // A: base in z = 0, apex (0, 0, 3). B: base far below, apex (0.1, 0.1, 0.5) pokes up
    // through A's base only; B's three side faces each cross that one base triangle.
    let mut m = tetra(
        [[-3.0, -3.0, 0.0], [3.0, -3.0, 0.0], [0.0, 3.0, 0.0]],
        [0.0, 0.0, 3.0],
    );
    append(
        &mut m,
        &tetra(
            [[-1.0, -1.0, -4.0], [1.0, -1.0, -4.0], [0.0, 1.0, -4.0]],
            [0.1, 0.1, 0.5],
        ),
    );
    let r = validate(&m);
    let pairs: Vec<[usize; 2]> = r.self_intersections.iter().map(|p| p.triangles).collect();
    assert_eq!(pairs, vec![[0, 5], [0, 6], [0, 7]]);
    // Each shell alone is a sound tetrahedron.
    assert_eq!(r.shells, 2);
    assert!(r.is_closed() && r.inverted_shells.is_empty());
}

#[test]
fn a_flat_fold_over_a_shared_edge_intersects() {
    let m = IndexedMesh {
        positions: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.5, 2.0, 0.0]],
        triangles: vec![[0, 1, 2], [1, 0, 3]],
        parts: Vec::new(),
    };
    assert_eq!(validate(&m).self_intersections.len(), 1);
    // Unfolded (the second triangle on the other side of the edge) it does not.
    let mut ok = m.clone();
    ok.positions[3] = [0.5, -2.0, 0.0];
    assert_eq!(validate(&ok).self_intersections.len(), 0);
}

/// A torus of `n × m` quads (R = 2, r = 1), outward.
fn torus(n: usize, m: usize) -> IndexedMesh {
    let mut positions = Vec::new();
    for i in 0..n {
        let u = std::f64::consts::TAU * i as f64 / n as f64;
        for j in 0..m {
            let v = std::f64::consts::TAU * j as f64 / m as f64;
            let rr = 2.0 + v.cos();
            positions.push([rr * u.cos(), rr * u.sin(), v.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..m {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    IndexedMesh {
        positions,
        triangles,
        parts: Vec::new(),
    }
}

#[test]
fn a_torus_has_genus_one_and_two_tori_two() {
    let t = torus(12, 8);
    let r = validate(&t);
    assert!(r.is_printable(), "{r}");
    assert_eq!((r.genus, r.shells), (Some(1), 1));
    let mut two = t.clone();
    let mut moved = t.clone();
    for p in &mut moved.positions {
        p[2] += 5.0;
    }
    append(&mut two, &moved);
    let r = validate(&two);
    assert_eq!((r.genus, r.shells), (Some(2), 2));
    assert!(r.is_printable());
}

#[test]
fn an_empty_mesh_is_not_printable() {
    let r = validate(&IndexedMesh::default());
    assert!(!r.is_printable());
    assert_eq!((r.shells, r.genus, r.bbox), (0, None, None));
}

#[test]
fn the_report_is_the_same_for_any_thread_count() {
    // Many intersecting pairs (a grid of interpenetrating tetrahedra), over several chunks.
    let mut m = IndexedMesh::default();
    for k in 0..3000 {
        let o = [(k % 60) as f64 * 3.0, (k / 60) as f64 * 3.0, 0.0];
        let at = |x: f64, y: f64, z: f64| [o[0] + x, o[1] + y, o[2] + z];
        append(
            &mut m,
            &tetra(
                [at(-1.0, -1.0, 0.0), at(1.0, -1.0, 0.0), at(0.0, 1.0, 0.0)],
                at(0.0, 0.0, 1.0),
            ),
        );
        append(
            &mut m,
            &tetra(
                [
                    at(-0.5, -0.5, -2.0),
                    at(0.5, -0.5, -2.0),
                    at(0.0, 0.5, -2.0),
                ],
                at(0.1, 0.1, 0.3),
            ),
        );
    }
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| validate(&m))
    };
    let one = run(1);
    assert_eq!(one.self_intersections.len(), 3 * 3000);
    assert_eq!(one, run(2));
    assert_eq!(one, run(5));
}

#[test]
fn tetrahedra_side_by_side_sharing_a_corner_only_pinch_it() {
    let base = |x: f64| [[x - 1.0, -1.0, 0.0], [x + 1.0, -1.0, 0.0], [x, 1.0, 0.0]];
    let mut m = tetra(base(0.0), [0.0, 0.0, 1.0]);
    append(&mut m, &tetra(base(2.0), [2.0, 0.0, 1.0]));
    let r = validate(&m);
    // Their bases and front faces are coplanar and meet only at (1, -1, 0).
    assert_eq!(r.self_intersections, vec![]);
    assert_eq!(r.non_manifold_vertices.len(), 1);
    assert_eq!(r.non_manifold_vertices[0].at, [1.0, -1.0, 0.0]);
    // A third one row up: the corner (0, 1, 0) of the first lies inside its base edge
    // from (-1, 1, 0) to (1, 1, 0) (a T-junction, no shared vertex): the first's three
    // triangles at that corner touch the third's two at that edge, 6 pairs.
    let mut t = m.clone();
    append(
        &mut t,
        &tetra(base(0.0).map(|p| [p[0], p[1] + 2.0, p[2]]), [0.0, 2.0, 1.0]),
    );
    let r = validate(&t);
    assert_eq!(r.self_intersections.len(), 6, "{r}");
}
