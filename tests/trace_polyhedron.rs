//! Polyhedron validation (closed, consistently wound, repaired where OpenSCAD accepts it)
//! and rays through vertices and edges of non-convex polyhedra.

mod trace_common;

use csgkit::trace::{
    PolyhedronError, PolyhedronWarning, Ray, TraceError, Tracer, validate_polyhedron,
};
use glam::DVec3;
use trace_common::{Rng, all, lowered};

fn cube_points() -> Vec<DVec3> {
    (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
        .collect()
}

/// The unit cube's faces, counter-clockwise seen from outside (the lowered order).
fn cube_faces() -> Vec<Vec<u32>> {
    vec![
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
    ]
}

#[test]
fn a_closed_cube_passes() {
    let r = validate_polyhedron(&cube_points(), &cube_faces()).unwrap();
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert_eq!(r.triangles, 12);
    assert!((r.volume - 1.0).abs() < 1e-15);
}

#[test]
fn a_missing_face_is_an_error_naming_a_face() {
    let mut faces = cube_faces();
    faces.remove(3);
    match validate_polyhedron(&cube_points(), &faces) {
        Err(PolyhedronError::NotClosed { face, edge }) => {
            let f = &faces[face];
            let has = (0..f.len()).any(|i| (f[i], f[(i + 1) % f.len()]) == edge);
            assert!(has, "face {face} {f:?} has no edge {edge:?}");
        }
        other => panic!("{other:?}"),
    }
    // Through the tree: a typed error with the leaf and its span.
    let src = "polyhedron(points = [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], faces = [[0,1,2],[0,3,1],[0,2,3]]);";
    let tree = lowered(src);
    match Tracer::new(&tree) {
        Err(TraceError::Polyhedron { error, .. }) => {
            assert!(matches!(error, PolyhedronError::NotClosed { .. }));
            assert!(error.to_string().contains("not closed"), "{error}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_flipped_face_is_repaired_with_a_warning() {
    let mut faces = cube_faces();
    faces[4].reverse();
    let r = validate_polyhedron(&cube_points(), &faces).unwrap();
    assert_eq!(
        r.warnings,
        vec![PolyhedronWarning::FacesReversed { faces: vec![4] }]
    );
    assert!((r.volume - 1.0).abs() < 1e-15);
    // And the tracer sees the cube.
    let src =
        "polyhedron(points = [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1]],
        faces = [[0,1,2,3],[4,5,1,0],[4,5,6,7],[5,6,2,1],[6,7,3,2],[7,4,0,3]]);";
    let tree = lowered(src);
    let tracer = Tracer::new(&tree).unwrap();
    assert_eq!(tracer.warnings().len(), 1);
    assert!(
        tracer.warnings()[0].warning.to_string().contains("2"),
        "{}",
        tracer.warnings()[0].warning
    );
    let list = all(&tracer, &Ray::new(DVec3::new(0.3, 0.6, -1.0), DVec3::Z));
    assert_eq!(list.len(), 1);
    assert!((list[0].len() - 1.0).abs() < 1e-15);
}

#[test]
fn inside_out_is_reversed_with_a_warning() {
    let faces: Vec<Vec<u32>> = cube_faces()
        .into_iter()
        .map(|mut f| {
            f.reverse();
            f
        })
        .collect();
    let r = validate_polyhedron(&cube_points(), &faces).unwrap();
    assert_eq!(r.warnings, vec![PolyhedronWarning::InsideOut]);
    assert!((r.volume - 1.0).abs() < 1e-15);
}

#[test]
fn degenerate_faces_and_repeats_are_dropped() {
    let mut faces = cube_faces();
    faces[0] = vec![0, 2, 2, 3, 1, 0];
    faces.push(vec![5, 5, 7]);
    let r = validate_polyhedron(&cube_points(), &faces).unwrap();
    assert!(
        r.warnings
            .contains(&PolyhedronWarning::RepeatedVertex { face: 0 })
    );
    assert!(
        r.warnings
            .contains(&PolyhedronWarning::DegenerateFace { face: 6 })
    );
    assert_eq!(r.faces.len(), 6);
}

#[test]
fn out_of_range_and_non_orientable_are_errors() {
    let mut faces = cube_faces();
    faces[2] = vec![0, 1, 9, 4];
    assert_eq!(
        validate_polyhedron(&cube_points(), &faces),
        Err(PolyhedronError::IndexOutOfRange { face: 2, index: 9 })
    );
    // Zero volume: a flat double-sided square.
    let pts = vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
    let faces = vec![vec![0, 1, 2, 3], vec![3, 2, 1, 0]];
    assert_eq!(
        validate_polyhedron(&pts, &faces),
        Err(PolyhedronError::ZeroVolume)
    );
}

/// A non-convex polyhedron (an L prism with a notch on top), rays through every pair of
/// vertices and through edge midpoints: every interval's middle is inside, every gap's
/// middle outside, by the independent membership test (a ray in another direction).
#[test]
fn rays_through_vertices_and_edges_are_consistent() {
    let src = "polyhedron(points = [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],
                                  [0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]],
        faces = [[0,1,2,3,4,5],[11,10,9,8,7,6],[6,7,1,0],[7,8,2,1],[8,9,3,2],[9,10,4,3],[10,11,5,4],[11,6,0,5]]);";
    let tree = lowered(src);
    let tracer = Tracer::new(&tree).unwrap();
    let pts = [
        [0., 0., 0.],
        [2., 0., 0.],
        [2., 1., 0.],
        [1., 1., 0.],
        [1., 2., 0.],
        [0., 2., 0.],
        [0., 0., 1.],
        [2., 0., 1.],
        [2., 1., 1.],
        [1., 1., 1.],
        [1., 2., 1.],
        [0., 2., 1.],
    ]
    .map(DVec3::from);
    let mut targets: Vec<DVec3> = pts.to_vec();
    for i in 0..pts.len() {
        for j in 0..pts.len() {
            targets.push((pts[i] + pts[j]) * 0.5);
        }
    }
    let mut rng = Rng(12);
    let mut checked = 0;
    for (k, &a) in targets.iter().enumerate() {
        for &b in targets.iter().skip(k + 1) {
            if (b - a).length() < 1e-9 {
                continue;
            }
            // Through both points, from well outside.
            let d = b - a;
            let ray = Ray::new(a - d * 10.0, d);
            let list = all(&tracer, &ray);
            let mut last = f64::NEG_INFINITY;
            for iv in &list {
                assert!(iv.enter.t > last && iv.exit.t > iv.enter.t);
                last = iv.exit.t;
            }
            let mut probe = |t: f64, want: bool| {
                let p = ray.at(t);
                // Skip points on the surface (the probe's own perturbation decides those).
                let on_surface = [p.x, p.y, p.z].iter().any(|c| (c - c.round()).abs() < 1e-9);
                if !on_surface {
                    assert_eq!(tracer.contains(p), want, "{ray:?} t {t}: {list:?}");
                    checked += 1;
                }
            };
            for iv in &list {
                probe(0.5 * (iv.enter.t + iv.exit.t), true);
            }
            for w in list.windows(2) {
                probe(0.5 * (w[0].exit.t + w[1].enter.t), false);
            }
            let _ = rng.f64();
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn mirrored_primitives_keep_outward_normals() {
    for src in [
        "mirror([1, 0, 0]) cube([1, 2, 3]);",
        "mirror([0, 1, 1]) cylinder(r1 = 1, r2 = 0.2, h = 2);",
        "mirror([1, 1, 0]) polyhedron(points = [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],
                                  [0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]],
        faces = [[0,1,2,3,4,5],[11,10,9,8,7,6],[6,7,1,0],[7,8,2,1],[8,9,3,2],[9,10,4,3],[10,11,5,4],[11,6,0,5]]);",
    ] {
        let tree = lowered(src);
        assert!(tree.leaves[0].mirrored);
        let tracer = Tracer::new(&tree).unwrap();
        assert!(tracer.warnings().is_empty(), "{src}: {:?}", tracer.warnings());
        let mut rng = Rng(13);
        let mut n = 0;
        for _ in 0..5000 {
            let ray = trace_common::random_ray(&mut rng, &tracer);
            for iv in all(&tracer, &ray) {
                assert!(iv.enter.normal.dot(ray.dir) < 0.0, "{src}: {iv:?}");
                assert!(iv.exit.normal.dot(ray.dir) > 0.0, "{src}: {iv:?}");
                n += 1;
            }
        }
        assert!(n > 500);
    }
}
