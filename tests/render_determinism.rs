//! The same seed gives the same image bytes whatever the thread count: every pixel sample
//! has its own random stream and every tile sums in order.

mod render_common;

use csgkit::io::image::png_bytes;
use csgkit::render::integrator::Integrator;
use csgkit::render::integrator::path::PathTracer;
use csgkit::render::integrator::whitted::Whitted;
use csgkit::render::{CameraRays, ObjectTrees, World};
use csgkit::scene::{Emission, Light, LightShape, Material};
use glam::DVec3;
use render_common::*;

fn image(threads: usize, integrator: &dyn Integrator, seed: u64) -> (Vec<f32>, Vec<u8>) {
    let src = "cube([20, 20, 1], center = true); translate([0, 0, 3]) sphere(2.5); \
               translate([4, 3, 2]) difference() { cube(3, center = true); sphere(2); }";
    let tree = lowered(src);
    let light = Light {
        shape: LightShape::Rectangle {
            corner: DVec3::new(-3.0, -3.0, 12.0),
            edge_u: DVec3::new(0.0, 6.0, 0.0),
            edge_v: DVec3::new(6.0, 0.0, 0.0),
            two_sided: false,
        },
        color: DVec3::ONE,
        emission: Emission::Power(2000.0),
    };
    let sc = scene(
        &tree,
        |l| match l {
            1 => glass(1.5),
            2 => Material::Metal {
                tint: DVec3::new(0.9, 0.6, 0.3),
                roughness: 0.3,
            },
            _ => diffuse(0.7),
        },
        vec![light],
        None,
    );
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    let cam = camera([0.0, -18.0, 9.0], [0.0, 0.0, 1.5], [0.0, 0.0, 1.0], 40.0);
    let rays = CameraRays::new(&cam, 40, 30).unwrap();
    let rgb = render_on_threads(threads, &world, &rays, integrator, 6, seed);
    let png = png_bytes(40, 30, &rgb).unwrap();
    (rgb, png)
}

#[test]
fn one_and_two_threads_give_the_same_bytes() {
    let path = PathTracer { max_depth: 16 };
    let whitted = Whitted {
        max_depth: 8,
        light_samples: 2,
    };
    for integrator in [&path as &dyn Integrator, &whitted] {
        let (a, pa) = image(1, integrator, 5);
        let (b, pb) = image(2, integrator, 5);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{}", integrator.name());
        assert_eq!(pa, pb);
        // Not a constant image: something was lit, and a different seed changes the noise.
        assert!(a.iter().any(|&x| x > 0.05), "{}", integrator.name());
        let (c, _) = image(2, integrator, 6);
        assert_ne!(bits(&a), bits(&c), "{}", integrator.name());
    }
}
