//! Golden ASCII renders of the debug view: exact CSG silhouettes and primitive ids, checked
//! against the analytic answer pixel by pixel (and one literal golden image), and
//! coincident faces resolving without speckle.

mod render_common;

use csgkit::render::integrator::debug::{DebugView, ascii};
use csgkit::render::{CameraRays, ObjectTrees, World};
use glam::DVec3;
use render_common::*;

fn render_ascii(src: &str, cam: csgkit::scene::Camera, w: u32, h: u32, view: DebugView) -> String {
    let tree = lowered(src);
    let sc = scene(&tree, |_| diffuse(0.5), vec![], None);
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    let rays = CameraRays::new(&cam, w, h).unwrap();
    ascii(&world, &rays, view)
}

/// The analytic picture: `f(ray) -> char` at every pixel centre, same layout as `ascii`.
fn expected(
    cam: &csgkit::scene::Camera,
    w: u32,
    h: u32,
    f: impl Fn(DVec3, DVec3) -> char,
) -> String {
    let rays = CameraRays::new(cam, w, h).unwrap();
    let mut out = String::new();
    for y in 0..h {
        for x in 0..w {
            let r = rays.ray(x as f64 + 0.5, y as f64 + 0.5, 0.5, 0.5);
            out.push(f(r.origin, r.dir));
        }
        out.push('\n');
    }
    out
}

#[test]
fn sphere_silhouette_is_exact() {
    // A ray meets a sphere of radius r iff its distance from the centre is < r.
    let cam = camera([0.0, -20.0, 0.0], [0.0; 3], [0.0, 0.0, 1.0], 40.0);
    let got = render_ascii("sphere(5, $fn=8);", cam.clone(), 48, 24, DebugView::Ids);
    let want = expected(&cam, 48, 24, |o, d| {
        let dist = o.cross(d).length();
        assert!((dist - 5.0).abs() > 1e-6, "a pixel grazes the sphere");
        if dist < 5.0 { '0' } else { '.' }
    });
    assert_eq!(got, want, "\n{got}");
}

#[test]
fn pocket_flush_with_the_top_has_no_speckle() {
    // A cube with a pocket whose top is coplanar with the cube's top face: seen from above,
    // the pocket shows the subtracted box (leaf 1) and the rest the cube (leaf 0); the
    // coincident faces leave no skin and no mixed ids.
    let src = "difference() { cube(10); translate([3, 3, 5]) cube([4, 4, 5]); }";
    let cam = camera(
        [5.0, 5.0, 30.0],
        [5.0, 5.0, 0.0],
        [0.0, 1.0, 0.0],
        2.0 * 0.4f64.atan().to_degrees(),
    );
    let got = render_ascii(src, cam.clone(), 25, 25, DebugView::Ids);
    let want = expected(&cam, 25, 25, |o, d| {
        let p = o + d * ((10.0 - o.z) / d.z);
        let inside = |lo: f64, hi: f64| (lo..=hi).contains(&p.x) && (lo..=hi).contains(&p.y);
        if inside(3.0, 7.0) {
            '1'
        } else if inside(0.0, 10.0) {
            '0'
        } else {
            '.'
        }
    });
    assert_eq!(got, want, "\n{got}");
    let golden = "\
.........................
.........................
.........................
.........................
.........................
.....000000000000000.....
.....000000000000000.....
.....000000000000000.....
.....000000000000000.....
.....000011111110000.....
.....000011111110000.....
.....000011111110000.....
.....000011111110000.....
.....000011111110000.....
.....000011111110000.....
.....000011111110000.....
.....000000000000000.....
.....000000000000000.....
.....000000000000000.....
.....000000000000000.....
.........................
.........................
.........................
.........................
.........................
";
    assert_eq!(got, golden, "\n{got}");
}

#[test]
fn stacked_cubes_split_exactly_at_the_shared_face() {
    // Two cubes sharing the face z = 5, seen from the front: leaf 0 below, leaf 1 above,
    // the shared face invisible, the split exactly where the ray crosses z = 5 on y = 0.
    let src = "cube(5); translate([0, 0, 5]) cube(5);";
    let cam = camera([2.5, -30.0, 5.0], [2.5, 0.0, 5.0], [0.0, 0.0, 1.0], 30.0);
    let (w, h) = (21, 31);
    let got = render_ascii(src, cam.clone(), w, h, DebugView::Ids);
    let want = expected(&cam, w, h, |o, d| {
        let p = o + d * ((0.0 - o.y) / d.y);
        if !(0.0..=5.0).contains(&p.x) || !(0.0..=10.0).contains(&p.z) {
            '.'
        } else if p.z < 5.0 {
            '0'
        } else {
            '1'
        }
    });
    assert_eq!(got, want, "\n{got}");
}
