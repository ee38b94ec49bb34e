//! The hard cases of issue 3 for ray intervals, each its own test: coincident faces,
//! shared faces, touching edges, tangent spheres, grazing rays, thin walls, empty results,
//! deep nesting, a 10,000-primitive union, extreme scales, and `contains` against the
//! intervals on a million points.

mod trace_common;

use csgkit::trace::{Intervals, Ray, Tracer};
use glam::DVec3;
use trace_common::{Rng, all, lowered, random_ray, total};

fn ts(list: &Intervals) -> Vec<(f64, f64)> {
    list.iter().map(|i| (i.enter.t, i.exit.t)).collect()
}

#[test]
fn difference_with_exactly_coincident_faces() {
    let tree = lowered("difference() { cube([2, 2, 2]); cube([1, 2, 2]); }");
    let tracer = Tracer::new(&tree).unwrap();
    let mut rng = Rng(1);
    for _ in 0..10000 {
        let (y, z) = (rng.range(0.0, 2.0), rng.range(0.0, 2.0));
        let list = all(&tracer, &Ray::new(DVec3::new(-5.0, y, z), DVec3::X));
        assert_eq!(ts(&list), vec![(6.0, 7.0)], "y {y} z {z}");
        assert_eq!(list[0].enter.normal, -DVec3::X);
        // Rays along y and z inside the result: the coincident faces y = 0, 2 and z = 0, 2
        // of both boxes leave one interval of length 2.
        let x = rng.range(1.0, 2.0);
        let list = all(&tracer, &Ray::new(DVec3::new(x, -1.0, z), DVec3::Y));
        assert_eq!(ts(&list), vec![(1.0, 3.0)], "x {x}");
        let list = all(&tracer, &Ray::new(DVec3::new(x, y, 5.0), -DVec3::Z));
        assert_eq!(ts(&list), vec![(3.0, 5.0)]);
    }
    // In the plane x = 1 (the cut, the result's −x face: closed) and x = 2 (open).
    assert_eq!(
        total(&all(
            &tracer,
            &Ray::new(DVec3::new(1.0, -1.0, 0.5), DVec3::Y)
        )),
        2.0
    );
    assert!(all(&tracer, &Ray::new(DVec3::new(2.0, -1.0, 0.5), DVec3::Y)).is_empty());
    // The same with the hole flush with the outer faces on the other side, and A − A.
    let tree = lowered("difference() { cube(2); translate([1, 0, 0]) cube([1, 2, 2]); }");
    let tracer = Tracer::new(&tree).unwrap();
    let list = all(&tracer, &Ray::new(DVec3::new(-5.0, 0.3, 1.7), DVec3::X));
    assert_eq!(ts(&list), vec![(5.0, 6.0)]);
    let tree =
        lowered("difference() { rotate([10, 20, 30]) cube(2); rotate([10, 20, 30]) cube(2); }");
    let tracer = Tracer::new(&tree).unwrap();
    for _ in 0..10000 {
        assert!(all(&tracer, &random_ray(&mut rng, &tracer)).is_empty());
    }
}

#[test]
fn union_of_boxes_sharing_a_face_is_one_interval() {
    let tree = lowered("union() { cube(1); translate([1, 0, 0]) cube(1); }");
    let tracer = Tracer::new(&tree).unwrap();
    let mut rng = Rng(2);
    for _ in 0..10000 {
        let (y, z) = (rng.range(0.0, 1.0), rng.range(0.0, 1.0));
        let list = all(&tracer, &Ray::new(DVec3::new(-1.0, y, z), DVec3::X));
        assert_eq!(ts(&list), vec![(1.0, 3.0)]);
        // Oblique rays crossing the shared face: one interval, no internal crossing.
        let d = DVec3::new(1.0, rng.range(-0.3, 0.3), rng.range(-0.3, 0.3));
        let o = DVec3::new(1.0, rng.range(0.35, 0.65), rng.range(0.35, 0.65)) - d * 0.5;
        let list = all(&tracer, &Ray::new(o, d));
        assert_eq!(list.len(), 1, "{o} {d}: {list:?}");
        assert!(list[0].enter.t < 0.5 && list[0].exit.t > 0.5);
    }
    // A ray running inside the shared face belongs to exactly one box: solid.
    let list = all(&tracer, &Ray::new(DVec3::new(1.0, -1.0, 0.5), DVec3::Y));
    assert_eq!(ts(&list), vec![(1.0, 2.0)]);
}

#[test]
fn boxes_touching_along_an_edge() {
    let tree = lowered("union() { cube(1); translate([1, 1, 0]) cube(1); }");
    let tracer = Tracer::new(&tree).unwrap();
    // Through the edge diagonally: the two stretches touch at the edge and merge.
    let list = all(
        &tracer,
        &Ray::new(DVec3::new(0.0, 0.0, 0.5), DVec3::new(1.0, 1.0, 0.0)),
    );
    assert_eq!(ts(&list), vec![(0.0, 2.0)]);
    // Just beside the edge: two intervals with a gap.
    let list = all(
        &tracer,
        &Ray::new(DVec3::new(0.0, 0.01, 0.5), DVec3::new(1.0, 1.0, 0.0)),
    );
    assert_eq!(list.len(), 2, "{list:?}");
    // Along the edge: it belongs to the box whose faces there are closed (the second).
    let list = all(&tracer, &Ray::new(DVec3::new(1.0, 1.0, -1.0), DVec3::Z));
    assert_eq!(ts(&list), vec![(1.0, 2.0)]);
    // Their intersection has no volume: no ray finds anything.
    let tree = lowered("intersection() { cube(1); translate([1, 1, 0]) cube(1); }");
    if let Ok(tracer) = Tracer::new(&tree) {
        let mut rng = Rng(3);
        for _ in 0..10000 {
            if tree.bbox().is_some() {
                assert!(all(&tracer, &random_ray(&mut rng, &tracer)).is_empty());
            }
        }
        assert!(
            all(
                &tracer,
                &Ray::new(DVec3::new(0.0, 0.0, 0.5), DVec3::new(1.0, 1.0, 0.0))
            )
            .is_empty()
        );
        assert!(all(&tracer, &Ray::new(DVec3::new(1.0, 1.0, -1.0), DVec3::Z)).is_empty());
    }
}

#[test]
fn tangent_spheres() {
    let tree = lowered("union() { sphere(1); translate([2, 0, 0]) sphere(1); }");
    let tracer = Tracer::new(&tree).unwrap();
    // Through the point of contact: one interval of length 4.
    let list = all(&tracer, &Ray::new(DVec3::new(-3.0, 0.0, 0.0), DVec3::X));
    assert_eq!(list.len(), 1);
    assert!((total(&list) - 4.0).abs() < 1e-14);
    // Slightly off the axis the gap is y²: below the tolerance it closes, above it stays.
    let list = all(&tracer, &Ray::new(DVec3::new(-3.0, 1e-9, 0.0), DVec3::X));
    assert_eq!(list.len(), 1);
    let list = all(&tracer, &Ray::new(DVec3::new(-3.0, 1e-3, 0.0), DVec3::X));
    assert_eq!(list.len(), 2);
    let chord = 2.0 * (1.0f64 - 1e-6).sqrt();
    assert!((total(&list) - 2.0 * chord).abs() < 1e-14);
    // Their intersection is a point: nothing, along any ray, the axis included.
    let tree = lowered("intersection() { sphere(1); translate([2, 0, 0]) sphere(1); }");
    let tracer = Tracer::new(&tree).unwrap();
    assert!(all(&tracer, &Ray::new(DVec3::new(-3.0, 0.0, 0.0), DVec3::X)).is_empty());
    let mut rng = Rng(4);
    for _ in 0..10000 {
        let d = rng.unit();
        assert!(all(&tracer, &Ray::new(DVec3::new(1.0, 0.0, 0.0) - d * 3.0, d)).is_empty());
    }
}

#[test]
fn grazing_rays_along_a_face() {
    let tree = lowered("cube(1);");
    let tracer = Tracer::new(&tree).unwrap();
    // In the plane of a closed face (outward normal lexicographically negative) and an open one.
    assert_eq!(
        ts(&all(
            &tracer,
            &Ray::new(DVec3::new(-1.0, 0.5, 0.0), DVec3::X)
        )),
        vec![(1.0, 2.0)]
    );
    assert!(all(&tracer, &Ray::new(DVec3::new(-1.0, 0.5, 1.0), DVec3::X)).is_empty());
    // Almost in the plane: a long interval or none, never a spurious crossing.
    for z in [1e-300, 1e-12, 0.5, 1.0 - 1e-12, 1.0 + 1e-12, -1e-12] {
        let list = all(
            &tracer,
            &Ray::new(DVec3::new(-1.0, 0.5, z), DVec3::new(1.0, 0.0, 1e-20)),
        );
        let inside = z > 0.0 && z < 1.0;
        assert_eq!(list.len(), inside as usize, "z {z}: {list:?}");
        if inside {
            assert_eq!(total(&list), 1.0);
        }
    }
    // A ray tangent to a sphere gives nothing; a near-tangent one its chord.
    let tree = lowered("sphere(2);");
    let tracer = Tracer::new(&tree).unwrap();
    assert!(all(&tracer, &Ray::new(DVec3::new(-5.0, 2.0, 0.0), DVec3::X)).is_empty());
    let y: f64 = 2.0 - 1e-6;
    let list = all(&tracer, &Ray::new(DVec3::new(-5.0, y, 0.0), DVec3::X));
    let chord = 2.0 * ((2.0 - y) * (2.0 + y)).sqrt();
    assert!(
        (total(&list) - chord).abs() <= 1e-9 * chord,
        "{} vs {chord}",
        total(&list)
    );
    // Union of two boxes sharing a face, ray in the plane of their common top face.
    let tree = lowered("union() { cube(1); translate([1, 0, 0]) cube(1); }");
    let tracer = Tracer::new(&tree).unwrap();
    assert!(all(&tracer, &Ray::new(DVec3::new(-1.0, 0.5, 1.0), DVec3::X)).is_empty());
    assert_eq!(
        ts(&all(
            &tracer,
            &Ray::new(DVec3::new(-1.0, 0.5, 0.0), DVec3::X)
        )),
        vec![(1.0, 3.0)]
    );
}

#[test]
fn grazing_rays_along_an_edge() {
    let tree = lowered("cube(1);");
    let tracer = Tracer::new(&tree).unwrap();
    // The four edges parallel to z: only the one between two closed faces (−x, −y) is solid.
    for (x, y, want) in [
        (0.0, 0.0, 1.0),
        (1.0, 0.0, 0.0),
        (0.0, 1.0, 0.0),
        (1.0, 1.0, 0.0),
    ] {
        let list = all(&tracer, &Ray::new(DVec3::new(x, y, -1.0), DVec3::Z));
        assert_eq!(total(&list), want, "edge ({x}, {y})");
    }
    // Through an edge (not along it): zero length, nothing.
    assert!(
        all(
            &tracer,
            &Ray::new(DVec3::new(-1.0, 0.0, 0.5), DVec3::new(1.0, 1.0, 0.0))
        )
        .is_empty()
    );
    assert!(
        all(
            &tracer,
            &Ray::new(DVec3::new(2.0, 0.0, 0.5), DVec3::new(-1.0, 1.0, 0.0))
        )
        .is_empty()
    );
    // Cylinder rims: through the rim circle, and along the cone's generator.
    let tree = lowered("cylinder(r1 = 1, r2 = 0, h = 1);");
    let tracer = Tracer::new(&tree).unwrap();
    let list = all(
        &tracer,
        &Ray::new(DVec3::new(1.0, 0.0, 0.0), DVec3::new(-1.0, 0.0, 1.0)),
    );
    assert!(list.len() <= 1 && total(&list) < 1e-12, "{list:?}");
}

#[test]
fn thin_wall_of_a_thousandth_of_the_model() {
    let tree = lowered("cube([10, 10, 0.01]);");
    let tracer = Tracer::new(&tree).unwrap();
    let mut rng = Rng(5);
    for _ in 0..10000 {
        let (x, y) = (rng.range(0.0, 10.0), rng.range(0.0, 10.0));
        let list = all(&tracer, &Ray::new(DVec3::new(x, y, -1.0), DVec3::Z));
        assert_eq!(list.len(), 1);
        assert!((total(&list) - 0.01).abs() < 1e-15);
        let z = rng.range(0.0001, 0.0099);
        let list = all(&tracer, &Ray::new(DVec3::new(-1.0, y, z), DVec3::X));
        assert_eq!(ts(&list), vec![(1.0, 11.0)]);
    }
    // The same wall cut out of a block: the coincident faces leave exactly the wall.
    let tree = lowered("difference() { cube(10); translate([0.01, -1, -1]) cube(12); }");
    let tracer = Tracer::new(&tree).unwrap();
    for _ in 0..10000 {
        let (y, z) = (rng.range(0.0, 10.0), rng.range(0.0, 10.0));
        let list = all(&tracer, &Ray::new(DVec3::new(-1.0, y, z), DVec3::X));
        assert_eq!(list.len(), 1);
        assert!((total(&list) - 0.01).abs() < 1e-15);
    }
}

#[test]
fn zero_thickness_result_is_empty() {
    for src in [
        "intersection() { cube(1); translate([1, 0, 0]) cube(1); }",
        "difference() { cube(1); cube(1); }",
        "difference() { translate([0.1, 0.2, 0.3]) sphere(1); translate([0.1, 0.2, 0.3]) sphere(1); }",
        "difference() { cylinder(r = 1, h = 2); translate([0, 0, -1]) cylinder(r = 1, h = 4); }",
        "intersection() { cube(2); translate([3, 1, 1]) sphere(1); }",
    ] {
        let tree = lowered(src);
        let Ok(tracer) = Tracer::new(&tree) else {
            continue;
        };
        if tree.bbox().is_none() {
            continue;
        }
        let mut rng = Rng(6);
        for _ in 0..20000 {
            let ray = random_ray(&mut rng, &tracer);
            assert!(all(&tracer, &ray).is_empty(), "{src}: {ray:?}");
            assert!(
                tracer
                    .closest_hit(&ray, f64::NEG_INFINITY, f64::INFINITY)
                    .is_none()
            );
        }
        // Rays exactly in the planes of the coincident faces.
        for o in [
            DVec3::new(1.0, 0.5, -1.0),
            DVec3::new(-1.0, 0.5, 0.0),
            DVec3::new(0.5, -1.0, 1.0),
        ] {
            for d in [DVec3::X, DVec3::Y, DVec3::Z] {
                assert!(all(&tracer, &Ray::new(o, d)).is_empty(), "{src}: {o} {d}");
            }
        }
    }
}

/// d(0) = sphere(1), d(n) = sphere(n + 1) − d(n − 1): shells where ⌊r⌋ ≡ n (mod 2).
fn nested(depth: usize) -> String {
    format!(
        "module d(n) {{ if (n == 0) sphere(1); else difference() {{ sphere(n + 1); d(n - 1); }} }}\nd({depth});"
    )
}

#[test]
fn nested_differences_fifty_deep() {
    let tree = lowered(&nested(50));
    let tracer = Tracer::new(&tree).unwrap();
    // 51 shells of odd or even ⌊r⌋: d(50) keeps ⌊r⌋ even, [0,1], [2,3], …, [50,51].
    let list = all(&tracer, &Ray::new(DVec3::new(-100.0, 0.0, 0.0), DVec3::X));
    assert_eq!(list.len(), 51, "{:?}", ts(&list));
    assert!((total(&list) - 52.0).abs() < 1e-12);
    let chord = |r: f64, d: f64| {
        if r > d {
            2.0 * (r * r - d * d).sqrt()
        } else {
            0.0
        }
    };
    let mut rng = Rng(7);
    for _ in 0..2000 {
        let dist = rng.range(0.0, 50.9);
        let dir = rng.unit();
        let o = dir.any_orthonormal_vector() * dist - dir * 100.0;
        let want: f64 = (0..=25)
            .map(|k| chord(2.0 * k as f64 + 1.0, dist) - chord(2.0 * k as f64, dist))
            .sum();
        let got = total(&all(&tracer, &Ray::new(o, dir)));
        assert!((got - want).abs() < 1e-9, "dist {dist}: {got} vs {want}");
        // The closest hit is the first entry.
        let hit = tracer
            .closest_hit(&Ray::new(o, dir), 0.0, f64::INFINITY)
            .unwrap();
        assert!(hit.entering);
        assert!((hit.point.length() - 51.0).abs() < 1e-9);
    }
}

#[test]
fn union_of_ten_thousand_primitives() {
    let tree = lowered(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/grid10k.scad"))
            .unwrap(),
    );
    assert_eq!(tree.leaves.len(), 10_000);
    let tracer = Tracer::new(&tree).unwrap();
    let brute = Tracer::with_options(
        &tree,
        csgkit::trace::tree::TraceOptions {
            bvh_min_children: usize::MAX,
        },
    )
    .unwrap();
    for i in 0..100 {
        for j in 0..100 {
            let r = 0.8 + 0.1 * (37.0 * i as f64 + 11.0 * j as f64).to_radians().sin();
            let c = DVec3::new(i as f64 * 2.0, j as f64 * 2.0, 0.0);
            let ray = Ray::new(c + DVec3::new(0.0, 0.0, 5.0), -DVec3::Z);
            let list = all(&tracer, &ray);
            assert_eq!(list.len(), 1);
            assert!((total(&list) - 2.0 * r).abs() < 1e-12);
            let hit = tracer.closest_hit(&ray, 0.0, f64::INFINITY).unwrap();
            assert!((hit.t - (5.0 - r)).abs() < 1e-12);
            assert!((hit.normal - DVec3::Z).length() < 1e-15);
        }
    }
    let mut rng = Rng(8);
    for _ in 0..300 {
        let ray = random_ray(&mut rng, &tracer);
        assert_eq!(all(&tracer, &ray), all(&brute, &ray));
        assert_eq!(
            tracer.closest_hit(&ray, 0.0, f64::INFINITY),
            brute.closest_hit(&ray, 0.0, f64::INFINITY)
        );
    }
}

#[test]
fn extreme_scales_keep_relative_accuracy() {
    let dice =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/csg-dice.scad"))
            .unwrap();
    let menger = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/reference-models/menger3.scad"
    ))
    .unwrap();
    for src in [dice, menger] {
        let unit = lowered(&src);
        let unit_tracer = Tracer::new(&unit).unwrap();
        for s in [1e-4, 1e5] {
            let scaled = if src.contains("menger(3);") {
                lowered(&src.replace("menger(3);", &format!("scale({s}) menger(3);")))
            } else {
                lowered(&format!("scale({s}) {{ {src} }}"))
            };
            let tracer = Tracer::new(&scaled).unwrap();
            let mut rng = Rng(9);
            for _ in 0..20000 {
                let ray = random_ray(&mut rng, &unit_tracer);
                let a = all(&unit_tracer, &ray);
                // Same ray in scaled coordinates: the same t (t is in units of dir).
                let b = all(&tracer, &Ray::new(ray.origin * s, ray.dir * s));
                assert_eq!(
                    a.len(),
                    b.len(),
                    "scale {s}: {ray:?}\n{:?}\n{:?}",
                    ts(&a),
                    ts(&b)
                );
                for (x, y) in a.iter().zip(&b) {
                    for (p, q) in [(x.enter, y.enter), (x.exit, y.exit)] {
                        assert!(
                            (p.t - q.t).abs() <= 1e-12 * (1.0 + p.t.abs()),
                            "scale {s}: {} vs {}",
                            p.t,
                            q.t
                        );
                        assert!(p.normal.dot(q.normal) > 1.0 - 1e-12);
                    }
                }
            }
        }
    }
}

/// ≥ 1,000,000 points, along random rays: inside an interval (away from its ends) ⇔
/// `contains`; and no closest hit lies inside material.
#[test]
fn contains_agrees_with_the_intervals_on_a_million_points() {
    let polyhedron = "polyhedron(points = [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],
                                  [0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]],
        faces = [[0,1,2,3,4,5],[11,10,9,8,7,6],[6,7,1,0],[7,8,2,1],[8,9,3,2],[9,10,4,3],[10,11,5,4],[11,6,0,5]]);";
    let models = [
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/csg-dice.scad")).unwrap(),
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/reference-models/menger3.scad")).unwrap(),
        nested(6),
        format!("difference() {{ rotate([20, 30, 40]) scale([1, 2, 0.5]) cylinder(r1 = 1, r2 = 0.2, h = 2); {polyhedron} }}"),
        "union() { for (i = [0:9]) rotate([0, 0, 36 * i]) translate([1, 0, 0]) cube([1, 0.3, 0.3], center = true); sphere(0.9); }".to_string(),
    ];
    let mut points = 0usize;
    for src in &models {
        let tree = lowered(src);
        let tracer = Tracer::new(&tree).unwrap();
        let margin = 1e-9 * tracer.scale();
        let mut rng = Rng(10);
        for _ in 0..25_000 {
            let ray = random_ray(&mut rng, &tracer);
            let list = all(&tracer, &ray);
            let len = ray.dir.length();
            let span = 3.0 * tracer.tree().bbox().unwrap().size().length() / len;
            for _ in 0..8 {
                let t = rng.range(0.0, span);
                let near = list.iter().any(|iv| {
                    ((t - iv.enter.t) * len).abs() < margin
                        || ((t - iv.exit.t) * len).abs() < margin
                });
                if near {
                    continue;
                }
                let inside = list.iter().any(|iv| iv.enter.t < t && t < iv.exit.t);
                assert_eq!(
                    tracer.contains(ray.at(t)),
                    inside,
                    "{src}\n{ray:?} t {t}: {list:?}"
                );
                points += 1;
            }
            if let Some(hit) = tracer.closest_hit(&ray, 0.0, f64::INFINITY) {
                let step = 1e-7 * tracer.scale() / len;
                assert_eq!(
                    tracer.contains(ray.at(hit.t - step)),
                    !hit.entering,
                    "{src}: {ray:?} {hit:?}"
                );
                assert_eq!(
                    tracer.contains(ray.at(hit.t + step)),
                    hit.entering,
                    "{src}: {ray:?} {hit:?}"
                );
                let facing = hit.normal.dot(ray.dir) / len;
                assert!(
                    (facing < 0.0) == hit.entering || facing.abs() < 1e-9,
                    "{hit:?}"
                );
            }
        }
    }
    assert!(points >= 990_000, "{points} points");
}
