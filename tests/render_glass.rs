//! Glass: a ray through a slab exits parallel, displaced by t·sin(θ − θ')/cos θ'; touching
//! slabs behave as one interface between their media; a medium nested in another refracts
//! with the ratio of the two indices; Beer's law through a thick absorbing slab, in both
//! the Whitted and the path tracer.

mod render_common;

use csgkit::render::integrator::path::PathTracer;
use csgkit::render::integrator::whitted::Whitted;
use csgkit::render::integrator::{Integrator, RayStats};
use csgkit::render::optics::{fresnel_dielectric, refract};
use csgkit::render::sampler::Sampler;
use csgkit::render::world::{Event, Medium, Resolved, TraceRay};
use csgkit::render::{ObjectTrees, World};
use csgkit::scene::{Emission, Light, LightShape, Material};
use csgkit::trace::Ray;
use glam::DVec3;
use render_common::*;

/// Follows refraction at every interface (never reflection) and returns, per interface,
/// (point, indices n1 → n2, direction after).
fn refraction_path(world: &World, ray: Ray) -> Vec<(DVec3, f64, f64, DVec3)> {
    let mut out = Vec::new();
    let mut medium = Medium::default();
    let mut r = world.camera_ray(ray);
    for _ in 0..16 {
        let event = world.intersect(&r, &medium);
        let Some(Resolved::Interface { hit, n1, n2, after }) = world.resolve(&medium, &event)
        else {
            break;
        };
        let wo = -r.ray.dir;
        let n = if hit.normal.dot(wo) >= 0.0 {
            hit.normal
        } else {
            -hit.normal
        };
        let dir = refract(wo, n, n1 / n2).expect("no total internal reflection here");
        out.push((hit.point, n1, n2, dir));
        r = world.leave(&hit, dir);
        medium = after;
    }
    out
}

fn build<'a>(
    tree: &'a csgkit::csg::LoweredTree,
    objects: &'a ObjectTrees,
    sc: &csgkit::scene::Scene,
) -> World<'a> {
    World::new(tree, objects, sc).unwrap()
}

fn displacement(inp: Ray, out_point: DVec3, out_dir: DVec3) -> (f64, f64) {
    // Distance between the two parallel lines, and the angle between them.
    let d = inp.dir.normalize();
    let off = out_point - inp.origin;
    ((off - d * off.dot(d)).length(), d.angle_between(out_dir))
}

#[test]
fn slab_displaces_a_ray_by_the_analytic_amount() {
    let tree = lowered("translate([-50, -50, -1]) cube([100, 100, 2]);");
    let sc = scene(&tree, |_| glass(1.5), vec![], None);
    let objects = ObjectTrees::split(&tree);
    let world = build(&tree, &objects, &sc);
    let t = 2.0;
    for deg in [10.0f64, 30.0, 45.0, 60.0, 75.0] {
        let th = deg.to_radians();
        let inp = Ray::new(
            DVec3::new(0.0, 0.0, 5.0),
            DVec3::new(th.sin(), 0.0, -th.cos()),
        );
        let path = refraction_path(&world, inp);
        assert_eq!(path.len(), 2, "{deg}°: {path:?}");
        assert_eq!(
            (path[0].1, path[0].2, path[1].1, path[1].2),
            (1.0, 1.5, 1.5, 1.0)
        );
        let (p, dir) = (path[1].0, path[1].3);
        let th_t = (th.sin() / 1.5).asin();
        let want = t * (th - th_t).sin() / th_t.cos();
        let (got, angle) = displacement(inp, p, dir);
        assert!(angle < 1e-14, "{deg}°: exits at {angle} rad to the entry");
        assert!((got - want).abs() < 1e-12 * t, "{deg}°: {got} vs {want}");
    }
}

#[test]
fn touching_slabs_are_one_interface() {
    // Two slabs sharing the face z = 0. Same index: exactly one slab of twice the
    // thickness. Different indices: the middle interface refracts 1.5 → 1.8 (Snell).
    let src = "translate([-50, -50, -1]) cube([100, 100, 1]); translate([-50, -50, 0]) cube([100, 100, 1]);";
    let tree = lowered(src);
    let th = 40f64.to_radians();
    let inp = Ray::new(
        DVec3::new(0.0, 0.0, 5.0),
        DVec3::new(th.sin(), 0.0, -th.cos()),
    );

    let sc = scene(&tree, |_| glass(1.5), vec![], None);
    let objects = ObjectTrees::split(&tree);
    let world = build(&tree, &objects, &sc);
    let path = refraction_path(&world, inp);
    let last = path.last().unwrap();
    assert_eq!(last.2, 1.0);
    let th_t = (th.sin() / 1.5).asin();
    let want = 2.0 * (th - th_t).sin() / th_t.cos();
    let (got, angle) = displacement(inp, last.0, last.3);
    assert!(
        angle < 1e-14 && (got - want).abs() < 1e-12,
        "{got} vs {want}: {path:?}"
    );

    let sc = scene(
        &tree,
        |l| glass(if l == 0 { 1.8 } else { 1.5 }),
        vec![],
        None,
    );
    let objects = ObjectTrees::split(&tree);
    let world = build(&tree, &objects, &sc);
    let path = refraction_path(&world, inp);
    let ns: Vec<(f64, f64)> = path.iter().map(|p| (p.1, p.2)).collect();
    assert_eq!(ns, vec![(1.0, 1.5), (1.5, 1.8), (1.8, 1.0)], "{path:?}");
    // n sin θ is conserved through parallel interfaces.
    for p in &path {
        let sin = (1.0 - p.3.z * p.3.z).sqrt();
        assert!((sin * p.2 - th.sin()).abs() < 1e-13);
    }
    assert!(path[1].0.z.abs() < 1e-12);
}

#[test]
fn nested_medium_refracts_with_the_ratio_of_indices() {
    // Water (1.33) sphere inside a glass (1.5) cube: along a ray through the centre at an
    // angle the interfaces are air→glass, glass→water, water→glass, glass→air.
    let src = "cube(20, center = true); sphere(5);";
    let tree = lowered(src);
    let sc = scene(
        &tree,
        |l| glass(if l == 0 { 1.5 } else { 1.33 }),
        vec![],
        None,
    );
    let objects = ObjectTrees::split(&tree);
    let world = build(&tree, &objects, &sc);
    let inp = Ray::new(DVec3::new(0.0, 0.0, 30.0), DVec3::new(0.0, 0.0, -1.0));
    let path = refraction_path(&world, inp);
    let ns: Vec<(f64, f64)> = path.iter().map(|p| (p.1, p.2)).collect();
    assert_eq!(
        ns,
        vec![(1.0, 1.5), (1.5, 1.33), (1.33, 1.5), (1.5, 1.0)],
        "{path:?}"
    );
    let zs: Vec<f64> = path.iter().map(|p| p.0.z).collect();
    for (z, want) in zs.iter().zip([10.0, 5.0, -5.0, -10.0]) {
        assert!((z - want).abs() < 1e-12, "{zs:?}");
    }
}

/// A thick absorbing slab z ∈ [-d/2, d/2] in front of a big panel of radiance 1 facing it.
fn beer_setup(d: f64) -> (csgkit::csg::LoweredTree, csgkit::scene::Scene) {
    let tree = lowered(&format!(
        "translate([-50, -50, {}]) cube([100, 100, {d}]);",
        -d / 2.0
    ));
    let panel = Light {
        shape: LightShape::Rectangle {
            corner: DVec3::new(-500.0, -500.0, -d),
            edge_u: DVec3::new(1000.0, 0.0, 0.0),
            edge_v: DVec3::new(0.0, 1000.0, 0.0),
            two_sided: false,
        },
        color: DVec3::ONE,
        emission: Emission::Radiance(1.0),
    };
    let sc = scene(
        &tree,
        |_| Material::Glass {
            ior: 1.5,
            absorption: DVec3::new(0.5, 0.8, 1.0),
            absorption_distance: 1.0,
        },
        vec![panel],
        None,
    );
    (tree, sc)
}

/// (1 − F)² e^{−σd} / (1 − F² e^{−2σd}): the slab's transmittance at normal incidence,
/// with all internal reflections.
fn beer_expected(d: f64, absorption: f64) -> f64 {
    let f = fresnel_dielectric(1.0, 1.0, 1.5);
    let a = absorption.powf(d); // e^{−σd} with σ = −ln(absorption)/1
    (1.0 - f).powi(2) * a / (1.0 - f * f * a * a)
}

#[test]
fn beer_law_through_a_thick_slab_whitted() {
    let d = 3.0;
    let (tree, sc) = beer_setup(d);
    let objects = ObjectTrees::split(&tree);
    let world = build(&tree, &objects, &sc);
    let w = Whitted {
        max_depth: 64,
        light_samples: 1,
    };
    let ray = Ray::new(DVec3::new(0.0, 0.0, 10.0), -DVec3::Z);
    let l = w.radiance(
        &world,
        ray,
        &mut Sampler::for_sample(0, 0, 0),
        &mut RayStats::default(),
    );
    // Whitted sums the series of internal reflections up to the depth limit: exact to
    // (F² e^{−2σd})^31, far below 1e-12.
    for (got, a) in [(l.x, 0.5), (l.y, 0.8), (l.z, 1.0)] {
        let want = beer_expected(d, a);
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    assert!(world.has_glass);
}

#[test]
fn beer_law_through_a_thick_slab_path_traced() {
    // The path tracer picks reflection with probability F; the mean over N samples has a
    // relative standard error below 1e-3 at N = 200 000 (per-sample σ/mean ≈ 0.3 for the
    // red channel), so 1 % is over 10σ.
    let d = 3.0;
    let (tree, sc) = beer_setup(d);
    let objects = ObjectTrees::split(&tree);
    let world = build(&tree, &objects, &sc);
    let p = PathTracer { max_depth: 64 };
    let ray = Ray::new(DVec3::new(0.0, 0.0, 10.0), -DVec3::Z);
    let n = 200_000;
    let mut sum = DVec3::ZERO;
    let mut stats = RayStats::default();
    for i in 0..n {
        sum += p.radiance(&world, ray, &mut Sampler::for_sample(1, 0, i), &mut stats);
    }
    let mean = sum / n as f64;
    for (got, a) in [(mean.x, 0.5), (mean.y, 0.8), (mean.z, 1.0)] {
        let want = beer_expected(d, a);
        assert!((got - want).abs() < 0.01 * want, "{got} vs {want}");
    }
}

#[test]
fn resolve_sees_the_panel_through_glass() {
    let (tree, sc) = beer_setup(1.0);
    let objects = ObjectTrees::split(&tree);
    let world = build(&tree, &objects, &sc);
    let r: TraceRay = world.camera_ray(Ray::new(DVec3::new(0.0, 0.0, 10.0), -DVec3::Z));
    assert!(matches!(
        world.intersect(&r, &Medium::default()),
        Event::Surface { .. }
    ));
}
