//! The scene models in `models/`: with OpenSCAD (which CI installs), every model exports the
//! same geometry with and without its scene statements, and `csgkit tree` ignores them as
//! OpenSCAD does; every model's scene resolves, its area lights face it and its camera sees
//! it; the Cornell box is exactly the reference scene of `shared/reference/cornell/`.

mod common;
mod scene_common;

use csgkit::csg::lower;
use csgkit::lang::LoadOptions;
use csgkit::scene::{Camera, Emission, Light, LightShape, Material, resolve};
use glam::DVec3;

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

// ---------------------------------------------------------------------------------------
// The bundled models: geometry unchanged by the scene statements

#[test]
fn scene_statements_leave_openscads_geometry_unchanged_for_every_model() {
    scene_common::check_models_with_openscad();
}

#[test]
fn csgkit_tree_ignores_scene_statements_as_openscad_does() {
    scene_common::check_models_with_csgkit();
}

#[test]
fn the_stripper_removes_exactly_the_scene_description() {
    let src = "$vpr = [55, 0, 25]; // view\nlight(type = \"point\", position = [0, 0, f(1, 2)], power = 3);\n\
               translate([0, 0, 1], $material = \"glass\", $ior = 1.5) sphere(1, $fn = 8);\n\
               color(\"red\") cube(1, $material = \"metal\");\nsphere($ior = 2, $material = \"glass\", r = 1);\ncamera(eye = [1, 1, 1],\n  center = [0, 0, 0]);\n\
               s = \"light(\";\n";
    assert_eq!(
        scene_common::strip_scene(src),
        "// view\n\ntranslate([0, 0, 1]) sphere(1, $fn = 8);\ncolor(\"red\") cube(1);\nsphere(r = 1);\n\ns = \"light(\";\n"
    );
}

#[test]
fn every_bundled_model_resolves_and_its_area_lights_face_it() {
    let mut with_lights = 0;
    for p in common::scad_files(&common::root().join("models")) {
        let model = csgkit::lang::load_file(&p, &LoadOptions::default()).unwrap();
        assert!(!model.failed, "{}", p.display());
        let lowered = lower(&model.tree).unwrap();
        let s = resolve(&model.tree, &lowered).unwrap_or_else(|e| panic!("{}: {e:?}", p.display()));
        assert_eq!(s.materials.len(), lowered.leaves.len());
        let center = lowered.bbox().unwrap().center();
        for l in &s.lights {
            let (at, facing) = match l.shape {
                LightShape::Rectangle {
                    corner,
                    edge_u,
                    edge_v,
                    two_sided: false,
                } => (corner + 0.5 * (edge_u + edge_v), edge_u.cross(edge_v)),
                LightShape::Disk {
                    center,
                    normal,
                    two_sided: false,
                    ..
                } => (center, normal),
                _ => continue,
            };
            assert!(
                facing.dot(center - at) > 0.0,
                "{}: an area light at {at} emits away from the model (centre {center})",
                p.display()
            );
        }
        if let Some(c) = &s.camera {
            let angle = (c.center - c.eye)
                .angle_between(center - c.eye)
                .to_degrees();
            assert!(
                angle < c.fov / 2.0,
                "{}: the model's centre is {angle}° off the camera's axis, outside its view",
                p.display()
            );
        }
        if !s.lights.is_empty() {
            with_lights += 1;
        }
    }
    assert!(with_lights >= 4, "the four scene models have lights");
}

/// The Cornell box as `shared/reference/cornell/README.md` gives it (the scene of the
/// Mitsuba 3 reference image the renderer is compared with): quads, reflectances, light and
/// camera, copied here so that the model cannot drift from it.
#[test]
fn the_cornell_model_is_the_reference_scene() {
    let p = common::root().join("models/cornell.scad");
    let model = csgkit::lang::load_file(&p, &LoadOptions::default()).unwrap();
    let lowered = lower(&model.tree).unwrap();
    let s = resolve(&model.tree, &lowered).unwrap();
    let white = v(0.885809, 0.698859, 0.666422);
    let red = v(0.570068, 0.0430135, 0.0443706);
    let green = v(0.105421, 0.37798, 0.076425);
    // (albedo, front quad) per surface; the blocks by their top quads.
    let walls: [(DVec3, [[f64; 3]; 4]); 5] = [
        (
            white,
            [
                [552.8, 0.0, 0.0],
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 559.2],
                [549.6, 0.0, 559.2],
            ],
        ),
        (
            white,
            [
                [556.0, 548.8, 0.0],
                [556.0, 548.8, 559.2],
                [0.0, 548.8, 559.2],
                [0.0, 548.8, 0.0],
            ],
        ),
        (
            white,
            [
                [549.6, 0.0, 559.2],
                [0.0, 0.0, 559.2],
                [0.0, 548.8, 559.2],
                [556.0, 548.8, 559.2],
            ],
        ),
        (
            green,
            [
                [0.0, 0.0, 559.2],
                [0.0, 0.0, 0.0],
                [0.0, 548.8, 0.0],
                [0.0, 548.8, 559.2],
            ],
        ),
        (
            red,
            [
                [552.8, 0.0, 0.0],
                [549.6, 0.0, 559.2],
                [556.0, 548.8, 559.2],
                [556.0, 548.8, 0.0],
            ],
        ),
    ];
    let blocks: [[[f64; 3]; 4]; 2] = [
        [
            [130.0, 165.0, 65.0],
            [82.0, 165.0, 225.0],
            [240.0, 165.0, 272.0],
            [290.0, 165.0, 114.0],
        ],
        [
            [423.0, 330.0, 247.0],
            [265.0, 330.0, 296.0],
            [314.0, 330.0, 456.0],
            [472.0, 330.0, 406.0],
        ],
    ];
    // Leaves in source order: floor, ceiling, back wall, short block, tall block, green, red.
    let order = [
        (0, 0),
        (1, 1),
        (2, 2),
        (3, usize::MAX),
        (4, usize::MAX),
        (5, 3),
        (6, 4),
    ];
    assert_eq!(lowered.leaves.len(), 7);
    let inside = v(278.0, 274.4, 279.6);
    for (leaf_index, wall) in order {
        let leaf = &lowered.leaves[leaf_index];
        let csgkit::csg::lowered::Primitive::Polyhedron { points, faces } = &leaf.primitive else {
            panic!("leaf {leaf_index} is not a polyhedron");
        };
        assert_eq!(leaf.world_from_local, glam::DAffine3::IDENTITY);
        let (albedo, quad) = if wall == usize::MAX {
            (white, blocks[leaf_index - 3])
        } else {
            walls[wall]
        };
        assert_eq!(s.materials[leaf_index], Material::Diffuse { albedo });
        if wall == usize::MAX {
            // The prism: the top quad exactly, straight down to the floor.
            for (k, q) in quad.iter().enumerate() {
                assert_eq!(points[4 + k], DVec3::from_array(*q));
                assert_eq!(points[k], v(q[0], 0.0, q[2]));
            }
            continue;
        }
        for (k, q) in quad.iter().enumerate() {
            assert_eq!(
                points[k],
                DVec3::from_array(*q),
                "leaf {leaf_index} corner {k}"
            );
        }
        // The two front triangles (counter-clockwise seen from outside) face into the box.
        for f in &faces[..2] {
            let [a, b, c] = [0, 1, 2].map(|i| points[f[i] as usize]);
            assert!(
                f.iter().all(|&i| i < 4),
                "front faces use the quad's corners"
            );
            assert!(
                (b - a).cross(c - a).dot(inside - a) > 0.0,
                "leaf {leaf_index} faces away"
            );
        }
    }
    assert_eq!(
        s.lights,
        vec![Light {
            shape: LightShape::Rectangle {
                corner: v(343.0, 548.7, 227.0),
                edge_u: v(0.0, 0.0, 105.0),
                edge_v: v(-130.0, 0.0, 0.0),
                two_sided: false,
            },
            color: v(18.387, 13.9873, 6.75357),
            emission: Emission::Radiance(1.0),
        }]
    );
    // It emits downwards (−y), and its far corner is the README's (213, 548.7, 332).
    assert_eq!(
        v(0.0, 0.0, 105.0).cross(v(-130.0, 0.0, 0.0)),
        v(0.0, -13650.0, 0.0)
    );
    assert_eq!(
        v(343.0, 548.7, 227.0) + v(0.0, 0.0, 105.0) + v(-130.0, 0.0, 0.0),
        v(213.0, 548.7, 332.0)
    );
    assert_eq!(
        s.camera,
        Some(Camera {
            eye: v(278.0, 273.0, -800.0),
            center: v(278.0, 273.0, 0.0),
            up: v(0.0, 1.0, 0.0),
            fov: 39.3077,
            aperture: 0.0,
            focus_distance: None,
        })
    );
    assert!(!s.default_lights);
}
