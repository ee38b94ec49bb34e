//! Signed distance and interval bounds against theory: exact distances of every primitive
//! at known points (inside, outside, on edges, corners, caps and apexes) to 1e-12; unit
//! gradients where the field is exact; the sign against membership computed here from
//! each primitive's definition; bounds that never exceed brute-force true distances;
//! intervals over random boxes that hold every sampled value; pruning that never changes
//! a sampled sign (or value, in `Values` mode).

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use csgkit::csg::bounds::Aabb3;
use csgkit::csg::lower;
use csgkit::csg::lowered::{LeafId, LoweredTree, Primitive};
use csgkit::lang::{LoadOptions, load_file, load_source};
use csgkit::sdf::signed_distance;
use csgkit::sdf::{
    DistanceField, KeepScratch, KeptLeaves, PruneMode, Pruned, Tape, node_distance,
    profile_distance,
};
use glam::{DVec2, DVec3};

fn lowered(text: &str) -> LoweredTree {
    let model = load_source(
        Path::new("t.scad"),
        text.to_string(),
        &LoadOptions::default(),
    );
    assert!(!model.failed, "{text}: {:?}", model.errors().next());
    lower(&model.tree).expect("lowers")
}

fn field(text: &str) -> DistanceField {
    DistanceField::new(&lowered(text))
}

fn dice() -> LoweredTree {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/dice.scad");
    let model = load_file(&path, &LoadOptions::default()).expect("dice.scad");
    lower(&model.tree).expect("lowers")
}

/// A deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn f(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f()
    }
    fn point(&mut self, b: &Aabb3) -> DVec3 {
        DVec3::new(
            self.range(b.min.x, b.max.x),
            self.range(b.min.y, b.max.y),
            self.range(b.min.z, b.max.z),
        )
    }
}

fn grown(b: Aabb3, by: f64) -> Aabb3 {
    Aabb3::new(b.min - DVec3::splat(by), b.max + DVec3::splat(by))
}

#[track_caller]
fn check(f: &DistanceField, cases: &[([f64; 3], f64)]) {
    for (p, want) in cases {
        let got = f.distance(DVec3::from(*p));
        assert!(
            (got - want).abs() < 1e-12,
            "at {p:?}: got {got}, want {want}"
        );
    }
}

/// |∇d| = 1 by central differences at random points of the box.
#[track_caller]
fn unit_gradient(f: &DistanceField, b: &Aabb3, n: usize, seed: u64) {
    let mut rng = Rng(seed);
    let h = 1e-6;
    for _ in 0..n {
        let p = rng.point(b);
        let g = DVec3::new(
            f.distance(p + DVec3::X * h) - f.distance(p - DVec3::X * h),
            f.distance(p + DVec3::Y * h) - f.distance(p - DVec3::Y * h),
            f.distance(p + DVec3::Z * h) - f.distance(p - DVec3::Z * h),
        ) / (2.0 * h);
        assert!(
            (g.length() - 1.0).abs() < 1e-5,
            "|∇d| = {} at {p}",
            g.length()
        );
    }
}

/// The field's sign agrees with `inside` at random points (points within 1e-9 of the
/// surface are skipped: their membership is a rounding question).
#[track_caller]
fn sign_matches(f: &DistanceField, b: &Aabb3, n: usize, inside: impl Fn(DVec3) -> bool) {
    let mut rng = Rng(7);
    for _ in 0..n {
        let p = rng.point(b);
        let d = f.distance(p);
        if d.abs() > 1e-9 {
            assert_eq!(d < 0.0, inside(p), "at {p}: d = {d}");
        }
    }
}

/// Two fields agree to 1e-12 at random points of the box.
#[track_caller]
fn same_field(f: &DistanceField, g: impl Fn(DVec3) -> f64, b: &Aabb3, seed: u64) {
    let mut rng = Rng(seed);
    for _ in 0..1000 {
        let p = rng.point(b);
        assert!((f.distance(p) - g(p)).abs() < 1e-12, "at {p}");
    }
}

#[test]
fn sphere_exact() {
    let f = field("sphere(2);");
    check(
        &f,
        &[
            ([3.0, 0.0, 0.0], 1.0),
            ([0.0; 3], -2.0),
            ([1.0, 2.0, 2.0], 1.0),
        ],
    );
    check(&f, &[([0.0, -0.5, 0.0], -1.5)]);
    let f = field("translate([1, 2, 3]) rotate([30, 40, 50]) scale(1.5) sphere(2);");
    let c = DVec3::new(1.0, 2.0, 3.0);
    let b = Aabb3::new(c - 5.0, c + 5.0);
    same_field(&f, |p| (p - c).length() - 3.0, &b, 1);
    assert!(f.leaf_is_exact(LeafId(0)));
    unit_gradient(&f, &b, 500, 2);
}

#[test]
fn box_exact_at_faces_edges_corners_and_inside() {
    let f = field("cube([2, 4, 6], center = true);");
    let s2 = 2f64.sqrt();
    let s3 = 3f64.sqrt();
    check(
        &f,
        &[
            ([2.0, 0.0, 0.0], 1.0),
            ([2.0, 3.0, 0.0], s2),
            ([2.0, 3.0, 4.0], s3),
            ([0.5, 0.0, 0.0], -0.5),
            ([0.0, 0.0, 0.0], -1.0),
            ([0.0, -1.5, 2.9], -0.1),
            ([-1.0, 0.0, 0.0], 0.0),
        ],
    );
    let f = field("translate([5, 0, 0]) rotate([0, 0, 90]) cube([2, 4, 6]);");
    check(
        &f,
        &[
            ([0.0, 1.0, 3.0], 1.0),
            ([3.0, 1.0, 3.0], -1.0),
            ([5.0, 3.0, 7.0], s2),
        ],
    );
    let b = Aabb3::new(DVec3::new(-1.0, -2.0, -2.0), DVec3::new(7.0, 4.0, 8.0));
    unit_gradient(&f, &b, 500, 3);
    let inside = Aabb3::new(DVec3::new(1.0, 0.0, 0.0), DVec3::new(5.0, 2.0, 6.0));
    sign_matches(&f, &b, 2000, |p| inside.contains(p));
}

#[test]
fn cylinder_cone_and_frustum_exact() {
    let f = field("cylinder(h = 2, r = 1);");
    check(
        &f,
        &[
            ([2.0, 0.0, 1.0], 1.0),
            ([0.0, 0.0, 3.0], 1.0),
            ([2.0, 0.0, 3.0], 2f64.sqrt()),
            ([0.0, 0.0, 1.0], -1.0),
            ([0.5, 0.0, 1.8], -0.2),
            ([0.0, 0.5, -0.5], 0.5),
            ([0.6, 0.8, 1.0], 0.0),
        ],
    );
    // A cone: apex (0, 0, 3); the side is the line 3ρ + z = 3 in (ρ, z).
    let f = field("cylinder(h = 3, r1 = 1, r2 = 0);");
    let n = DVec2::new(3.0, 1.0) / 10f64.sqrt();
    let on_side = DVec2::new(0.5, 1.5) + n * 0.2;
    check(
        &f,
        &[
            ([0.0, 0.0, 4.0], 1.0),
            ([0.0, 0.0, -1.0], 1.0),
            ([2.0, 0.0, -1.0], 2f64.sqrt()),
            ([0.0, 0.0, 0.1], -0.1),
            ([0.0, on_side.x, on_side.y], 0.2),
            ([0.1, 0.0, 3.5], 0.26f64.sqrt()),
        ],
    );
    let b = Aabb3::new(DVec3::splat(-2.0), DVec3::splat(4.0));
    unit_gradient(&f, &b, 500, 4);
    sign_matches(&f, &b, 3000, |p| {
        let rho = p.x.hypot(p.y);
        (0.0..=3.0).contains(&p.z) && rho <= 1.0 - p.z / 3.0
    });
    // A frustum centred on z = 0: bottom r = 2 at z = −1, top r = 1 at z = 1.
    let f = field("rotate([90, 0, 0]) cylinder(h = 2, r1 = 2, r2 = 1, center = true);");
    // rotate([90,0,0]) maps local z to −y: the top cap is at y = −1.
    check(
        &f,
        &[
            ([0.0, -1.5, 0.0], 0.5),
            ([0.0, 1.5, 0.0], 0.5),
            ([0.0, 0.0, 0.0], -1.0),
        ],
    );
    let b = Aabb3::new(DVec3::splat(-3.0), DVec3::splat(3.0));
    sign_matches(&f, &b, 3000, |p| {
        let (rho, z) = (p.x.hypot(p.z), -p.y);
        (-1.0..=1.0).contains(&z) && rho <= 1.5 - 0.5 * z
    });
}

const TETRA: &str = "polyhedron(points = [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], \
                     faces = [[0,1,2],[0,3,1],[0,2,3],[1,3,2]]);";

#[test]
fn polyhedron_faces_edges_vertices() {
    let f = field(TETRA);
    let s3 = 3f64.sqrt();
    check(
        &f,
        &[
            ([-1.0, 0.2, 0.2], 1.0),
            ([-1.0, -1.0, 0.5], 2f64.sqrt()),
            ([-1.0, -1.0, -1.0], s3),
            ([1.0, 1.0, 1.0], 2.0 / s3),
            ([0.1, 0.1, 0.1], -0.1),
            ([2.0, 0.0, 0.0], 1.0),
            ([0.25, 0.25, 0.25], -0.25 / s3),
        ],
    );
    let b = Aabb3::new(DVec3::splat(-1.0), DVec3::splat(2.0));
    unit_gradient(&f, &b, 500, 5);
    sign_matches(&f, &b, 3000, |p| {
        p.min_element() >= 0.0 && p.x + p.y + p.z <= 1.0
    });
}

/// An L-shaped prism as a polyhedron (a non-convex solid with a re-entrant edge).
const L_PRISM: &str = "pts = [[0,0],[2,0],[2,1],[1,1],[1,2],[0,2]];\n\
    polyhedron(points = concat([for (p = pts) [p[0], p[1], 0]], [for (p = pts) [p[0], p[1], 1]]),\n\
      faces = concat([[0,1,2,3,4,5], [11,10,9,8,7,6]],\n\
                     [for (i = [0:5]) [i, i + 6, (i + 1) % 6 + 6, (i + 1) % 6]]));";

#[test]
fn non_convex_polyhedron() {
    let f = field(L_PRISM);
    check(
        &f,
        &[
            ([0.5, 0.5, 0.5], -0.5),
            ([1.5, 0.5, 0.2], -0.2),
            // In the notch, the faces are nearer than the re-entrant edge.
            ([1.2, 1.1, 0.5], 0.1),
            ([1.2, 1.2, 0.5], 0.2),
            ([0.9, 0.9, 0.5], -(0.02f64.sqrt())),
            ([3.0, 0.5, 0.5], 1.0),
            ([1.5, 1.5, 2.0], 1.25f64.sqrt()),
        ],
    );
    let a = Aabb3::new(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0));
    let c = Aabb3::new(DVec3::ZERO, DVec3::new(1.0, 2.0, 1.0));
    let in_l = move |p: DVec3| a.contains(p) || c.contains(p);
    let b = Aabb3::new(DVec3::splat(-1.0), DVec3::splat(3.0));
    sign_matches(&f, &b, 4000, in_l);
    // Outside, the distance to a union of boxes is the least box distance (exact).
    let boxd = |b: &Aabb3, p: DVec3| {
        let q = (p - b.center()).abs() - b.size() * 0.5;
        q.max(DVec3::ZERO).length() + q.max_element().min(0.0)
    };
    let mut rng = Rng(11);
    for _ in 0..2000 {
        let p = rng.point(&b);
        if !in_l(p) {
            let want = boxd(&a, p).min(boxd(&c, p));
            assert!((f.distance(p) - want).abs() < 1e-12, "{p}");
        }
    }
    unit_gradient(&f, &b, 500, 6);
}

#[test]
fn linear_extrude_exact() {
    // A square prism is a box; a circle prism a cylinder.
    let f = field("linear_extrude(height = 2) square([2, 2], center = true);");
    let g = field("translate([0, 0, 1]) cube(2, center = true);");
    let b = Aabb3::new(DVec3::splat(-3.0), DVec3::splat(3.0));
    same_field(&f, |p| g.distance(p), &b, 12);
    let f = field("linear_extrude(height = 3) circle(1);");
    let g = field("cylinder(h = 3, r = 1);");
    same_field(&f, |p| g.distance(p), &b, 112);
    // A square ring (even-odd hole), height 1.
    let f = field(
        "linear_extrude(1) polygon(points = [[-2,-2],[2,-2],[2,2],[-2,2],[-1,-1],[1,-1],[1,1],[-1,1]], \
         paths = [[0,1,2,3],[4,5,6,7]]);",
    );
    check(
        &f,
        &[
            ([0.0, 0.0, 0.5], 1.0),
            ([1.5, 0.0, 0.5], -0.5),
            ([1.5, 0.0, 0.2], -0.2),
            ([0.0, 0.0, 2.0], 2f64.sqrt()),
            ([3.0, 3.0, 2.0], 3f64.sqrt()),
        ],
    );
    unit_gradient(&f, &b, 500, 13);
    sign_matches(&f, &b, 3000, |p| {
        let m = p.x.abs().max(p.y.abs());
        (0.0..=1.0).contains(&p.z) && (1.0..=2.0).contains(&m)
    });
    // An ellipse profile (a non-uniformly scaled circle) is exact too.
    let f = field("linear_extrude(1) scale([3, 1]) circle(1);");
    check(
        &f,
        &[
            ([5.0, 0.0, 0.5], 2.0),
            ([0.0, 4.0, 0.5], 3.0),
            ([0.0, 0.25, 0.5], -0.5),
        ],
    );
}

#[test]
fn rotate_extrude_exact() {
    let f = field("rotate_extrude() translate([3, 0]) circle(1);");
    let b = Aabb3::new(DVec3::splat(-5.0), DVec3::splat(5.0));
    let torus = |p: DVec3| DVec2::new(p.x.hypot(p.y) - 3.0, p.z).length() - 1.0;
    same_field(&f, torus, &b, 14);
    // A square on the axis sweeps a cylinder: the axis edge is not surface.
    let f = field("rotate_extrude() square([1, 2]);");
    check(
        &f,
        &[
            ([0.0, 0.0, 1.0], -1.0),
            ([0.0, 0.0, 0.5], -0.5),
            ([0.5, 0.0, 1.0], -0.5),
            ([0.0, 2.0, 1.0], 1.0),
            ([0.0, 0.0, 3.0], 1.0),
        ],
    );
    // A polygon on the axis, with a slanted top x + z = 2.
    let h = field("rotate_extrude() polygon([[0, 0], [1, 0], [1, 1], [0, 2]]);");
    check(
        &h,
        &[
            ([0.0, 0.0, 1.0], -(0.5f64.sqrt())),
            ([0.0, 0.0, 0.2], -0.2),
            ([0.0, 0.0, 3.0], 1.0),
        ],
    );
    let g = field("cylinder(h = 2, r = 1);");
    same_field(&f, |p| g.distance(p), &b, 114);
    // A quarter turn of the square [2, 3] × [0, 1].
    let f = field("rotate_extrude(angle = 90) translate([2, 0]) square([1, 1]);");
    let at = |rho: f64, deg: f64, z: f64| {
        let (s, c) = deg.to_radians().sin_cos();
        [rho * c, rho * s, z]
    };
    check(
        &f,
        &[
            (at(2.5, 45.0, 0.5), -0.5),
            (at(2.5, 89.0, 0.5), -(2.5 * 1f64.to_radians().sin())),
            (at(2.5, -30.0, 0.5), 1.25),
            (at(2.5, 120.0, 0.5), 2.5 * 30f64.to_radians().sin()),
            (at(2.5, 180.0, 0.5), 10.25f64.sqrt()),
            ([0.0, 0.0, 0.5], 2.0),
            (at(4.0, -90.0, 2.0), 21f64.sqrt()),
        ],
    );
    unit_gradient(&f, &b, 1000, 15);
    sign_matches(&f, &b, 4000, |p| {
        let (rho, phi) = (p.x.hypot(p.y), p.y.atan2(p.x));
        (2.0..=3.0).contains(&rho) && (0.0..=1.0).contains(&p.z) && (0.0..=FRAC_PI_2).contains(&phi)
    });
}

/// The least distance from `p` to sampled surface points: an upper bound on the true
/// distance (to within the sampling step).
fn sampled_distance(p: DVec3, surface: &[DVec3]) -> f64 {
    surface
        .iter()
        .map(|s| (*s - p).length())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn transformed_ellipsoid_bound_is_below_true_distance() {
    let f = field("rotate([10, 20, 30]) scale([1, 2, 3]) sphere(1);");
    assert!(!f.leaf_is_exact(LeafId(0)));
    let m = glam::DMat3::from_euler(
        glam::EulerRot::ZYX,
        30f64.to_radians(),
        20f64.to_radians(),
        10f64.to_radians(),
    ) * glam::DMat3::from_diagonal(DVec3::new(1.0, 2.0, 3.0));
    let n = 400;
    let mut surface = Vec::with_capacity(n * n);
    for i in 0..n {
        let th = PI * (i as f64 + 0.5) / n as f64;
        for j in 0..2 * n {
            let ph = PI * j as f64 / n as f64;
            surface.push(m * DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()));
        }
    }
    let inside = |p: DVec3| (m.inverse() * p).length() <= 1.0;
    let b = Aabb3::new(DVec3::splat(-4.0), DVec3::splat(4.0));
    let mut rng = Rng(16);
    for _ in 0..150 {
        let p = rng.point(&b);
        let d = f.distance(p);
        let t = sampled_distance(p, &surface);
        assert!(d.abs() <= t + 1e-12, "at {p}: bound {d} above true {t}");
        assert!(
            d.abs() >= t / 3.0 - 0.02,
            "at {p}: bound {d} far below true {t}"
        );
        if d.abs() > 1e-9 {
            assert_eq!(d < 0.0, inside(p));
        }
    }
}

fn in_polygon(poly: &[DVec2], q: DVec2) -> bool {
    let mut inside = false;
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            inside = !inside;
        }
    }
    inside
}

/// A polygon swept up to height `h` with a twist (degrees) and a top scale: the slice at
/// height fraction t is the polygon mapped by `diag(1 + (s − 1)t)·R(−twist·t)`.
struct Sweep {
    poly: Vec<DVec2>,
    h: f64,
    twist: f64,
    scale: DVec2,
}

impl Sweep {
    fn map(&self, t: f64) -> glam::DMat2 {
        glam::DMat2::from_diagonal(DVec2::ONE + (self.scale - DVec2::ONE) * t)
            * glam::DMat2::from_angle(-self.twist.to_radians() * t)
    }
    fn text(&self) -> String {
        let pts: Vec<String> = self
            .poly
            .iter()
            .map(|p| format!("[{}, {}]", p.x, p.y))
            .collect();
        format!(
            "linear_extrude(height = {}, twist = {}, scale = [{}, {}]) polygon([{}]);",
            self.h,
            self.twist,
            self.scale.x,
            self.scale.y,
            pts.join(", ")
        )
    }
    fn inside(&self, p: DVec3) -> bool {
        let t = p.z / self.h;
        (0.0..=1.0).contains(&t) && in_polygon(&self.poly, self.map(t).inverse() * p.truncate())
    }
    /// Dense samples of the lateral surface and the two caps.
    fn surface(&self) -> Vec<DVec3> {
        let mut out = Vec::new();
        for i in 0..=400 {
            let t = i as f64 / 400.0;
            let m = self.map(t);
            for k in 0..self.poly.len() {
                let (a, b) = (self.poly[k], self.poly[(k + 1) % self.poly.len()]);
                for j in 0..150 {
                    out.push((m * a.lerp(b, j as f64 / 150.0)).extend(self.h * t));
                }
            }
        }
        let bb = Aabb3::from_points(self.poly.iter().map(|p| p.extend(0.0)));
        for i in 0..=80 {
            for j in 0..=80 {
                let q = bb.min.truncate()
                    + bb.size().truncate() * DVec2::new(i as f64, j as f64) / 80.0;
                if in_polygon(&self.poly, q) {
                    out.push(q.extend(0.0));
                    out.push((self.map(1.0) * q).extend(self.h));
                }
            }
        }
        out
    }
}

#[test]
fn twisted_and_scaled_extrusions_are_bounds() {
    let sweep = |poly: &[(f64, f64)], h, twist, scale| Sweep {
        poly: poly.iter().map(|&(x, y)| DVec2::new(x, y)).collect(),
        h,
        twist,
        scale,
    };
    let rect = [(-1.0, -0.5), (1.0, -0.5), (1.0, 0.5), (-1.0, 0.5)];
    let off = [(0.5, 0.0), (1.5, 0.0), (1.5, 0.6), (0.5, 0.6)];
    let tri = [(-1.0, -0.5), (1.0, -0.5), (0.0, 1.0)];
    let sweeps = [
        sweep(&rect, 2.0, 90.0, DVec2::ONE),
        sweep(&off, 2.0, 120.0, DVec2::new(0.3, 1.5)),
        sweep(&tri, 1.5, -200.0, DVec2::splat(0.5)),
    ];
    let mut rng = Rng(17);
    for sw in &sweeps {
        let f = field(&sw.text());
        assert!(!f.leaf_is_exact(LeafId(0)));
        let surface = sw.surface();
        let b = Aabb3::new(
            DVec3::new(-2.5, -2.5, -1.0),
            DVec3::new(2.5, 2.5, sw.h + 1.0),
        );
        let mut ratio = f64::INFINITY;
        for _ in 0..150 {
            let p = rng.point(&b);
            let d = f.distance(p);
            let t = sampled_distance(p, &surface);
            assert!(
                d.abs() <= t + 1e-12,
                "{}: at {p}: bound {d} above true {t}",
                sw.text()
            );
            if d.abs() > 1e-9 {
                assert_eq!(d < 0.0, sw.inside(p), "{}: at {p}: {d}", sw.text());
            }
            if t > 0.05 {
                ratio = ratio.min(d.abs() / t);
            }
        }
        // Not uselessly loose either.
        assert!(ratio > 0.15, "{}: bound/true down to {ratio}", sw.text());
    }
    // Scaled to a point: a cone of radius 1, height 1 (exact distance known).
    let f = field("linear_extrude(height = 1, scale = 0) circle(1);");
    let cone = field("cylinder(h = 1, r1 = 1, r2 = 0);");
    // Non-uniform scale: the slice is an ellipse.
    let g = field("linear_extrude(height = 2, scale = [0.5, 2]) circle(1);");
    let b = Aabb3::new(DVec3::splat(-3.0), DVec3::splat(3.0));
    for _ in 0..3000 {
        let p = rng.point(&b);
        let (d, t) = (f.distance(p), cone.distance(p));
        assert!(
            d.abs() <= t.abs() + 1e-12 && (d < 0.0) == (t < 0.0),
            "at {p}: {d} vs {t}"
        );
        let t = p.z / 2.0;
        let s = DVec2::new(1.0 - 0.5 * t, 1.0 + t);
        let inside = (0.0..=2.0).contains(&p.z) && (p.truncate() / s).length() <= 1.0;
        let d = g.distance(p);
        if d.abs() > 1e-9 {
            assert_eq!(d < 0.0, inside, "at {p}: {d}");
        }
    }
}

#[test]
fn sphere_booleans_against_analytic() {
    let a = DVec3::new(-0.5, 0.0, 0.0);
    let c = DVec3::new(0.5, 0.0, 0.0);
    let da = |p: DVec3| (p - a).length() - 1.0;
    let db = |p: DVec3| (p - c).length() - 1.0;
    let u = field("translate([-0.5, 0, 0]) sphere(1); translate([0.5, 0, 0]) sphere(1);");
    let i = field(
        "intersection() { translate([-0.5, 0, 0]) sphere(1); translate([0.5, 0, 0]) sphere(1); }",
    );
    let d = field(
        "difference() { translate([-0.5, 0, 0]) sphere(1); translate([0.5, 0, 0]) sphere(1); }",
    );
    let b = Aabb3::new(DVec3::splat(-3.0), DVec3::splat(3.0));
    same_field(&u, |p| da(p).min(db(p)), &b, 18);
    same_field(&i, |p| da(p).max(db(p)), &b, 19);
    same_field(&d, |p| da(p).max(-db(p)), &b, 20);
    // Union outside and intersection inside are exact; elsewhere bounds: the lens is at
    // true distance 2 − √0.75 from (0, 2, 0) (its rim circle), the bound is √4.25 − 1.
    check(&u, &[([-3.0, 0.0, 0.0], 1.5)]);
    check(
        &i,
        &[
            ([0.0, 0.0, 0.0], -0.5),
            ([0.0, 2.0, 0.0], 4.25f64.sqrt() - 1.0),
        ],
    );
    assert!(i.distance(DVec3::new(0.0, 2.0, 0.0)) < 2.0 - 0.75f64.sqrt());
}

const MIXED: &str = "difference() {
  union() {
    cube([4, 4, 2], center = true);
    translate([0, 0, 1]) scale([1, 1.5, 0.7]) sphere(1.5);
    translate([3, 0, -1]) rotate([20, 30, 0]) cylinder(h = 3, r1 = 1, r2 = 0.3);
    translate([-3, 0, -1]) linear_extrude(height = 2, twist = 60, scale = 0.6) square([1.5, 1], center = true);
    translate([0, 3.5, 0]) rotate_extrude(angle = 270) translate([1, 0]) circle(0.4);
    translate([0, -3.5, -1]) scale(2) polyhedron(points = [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], faces = [[0,1,2],[0,3,1],[0,2,3],[1,3,2]]);
    multmatrix([[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]) translate([0, 0, 2]) cube(1);
    translate([0, -6, 0]) rotate_extrude() difference() { square([1.5, 1]); translate([0.5, 0.25]) square(0.5); }
  }
  cylinder(h = 5, r = 0.5, center = true);
  intersection() { translate([1, 1, 1]) sphere(1); cube(1.5); }
}";

/// Random boxes of many sizes in and around the model.
fn boxes(model: &Aabb3, n: usize, seed: u64) -> Vec<Aabb3> {
    let mut rng = Rng(seed);
    let scale = model.size().max_element();
    (0..n)
        .map(|_| {
            let c = rng.point(&grown(*model, 0.2 * scale));
            let h = DVec3::new(rng.f(), rng.f(), rng.f()) * scale * rng.range(0.001, 0.3);
            Aabb3::new(c - h, c + h)
        })
        .collect()
}

#[track_caller]
fn bounds_hold(tree: &LoweredTree, seed: u64) {
    let f = DistanceField::new(tree);
    let bb = tree.bbox().unwrap();
    let mut rng = Rng(seed);
    for b in boxes(&bb, 150, seed) {
        let r = f.bound(&b);
        let per_node: Vec<_> = (0..tree.nodes.len())
            .map(|n| f.bound_over_box(csgkit::csg::lowered::NodeId(n as u32), &b))
            .collect();
        for _ in 0..100 {
            let p = rng.point(&b);
            let v = f.distance(p);
            assert!(r.contains(v), "{v} outside [{}, {}] over {b:?}", r.lo, r.hi);
            for (n, nr) in per_node.iter().enumerate() {
                let nv = f.node_distance(csgkit::csg::lowered::NodeId(n as u32), p);
                assert!(nr.contains(nv), "node {n}: {nv} outside {nr:?}");
            }
        }
    }
}

#[test]
fn intervals_hold_every_sampled_value() {
    bounds_hold(&dice(), 21);
    bounds_hold(&lowered(MIXED), 22);
}

/// Prunes over random boxes and an octree descent; checks signs (and values in `Values`
/// mode) at sampled points against the full field.
#[track_caller]
fn pruning_keeps_signs(tree: &LoweredTree, seed: u64) -> (usize, usize) {
    let f = DistanceField::new(tree);
    let bb = tree.bbox().unwrap();
    let mut rng = Rng(seed);
    let (mut pruned_leaves, mut total) = (0, 0);
    let mut scratch = KeepScratch::default();
    let mut check_box = |tape: &Tape, b: &Aabb3, rng: &mut Rng| {
        for mode in [PruneMode::Values, PruneMode::Sign] {
            let pr = tape.prune(b, mode);
            // The leaves alone, without the pruned tape: the same answer.
            match (&pr, tape.kept_leaves(b, mode, &mut scratch)) {
                (Pruned::Empty, KeptLeaves::Empty) | (Pruned::Full, KeptLeaves::Full) => {}
                (Pruned::Tape(t), KeptLeaves::Leaves) => {
                    assert_eq!(t.leaves(), scratch.leaves(), "{b:?}: other leaves kept")
                }
                (pr, kept) => panic!("{b:?}: prune {pr:?}, kept_leaves {kept:?}"),
            }
            for _ in 0..60 {
                let p = rng.point(b);
                let v = f.distance(p);
                match &pr {
                    Pruned::Empty => assert!(v > 0.0, "{p} in an empty box: {v}"),
                    Pruned::Full => assert!(v < 0.0, "{p} in a full box: {v}"),
                    Pruned::Tape(t) => {
                        // Values are kept relative to the tape pruned from; signs relative
                        // to the full field (the parent tape has its signs in its box).
                        let w = t.distance(p);
                        if mode == PruneMode::Values {
                            assert_eq!(w, tape.distance(p), "{p}: value changed by pruning");
                        }
                        assert_eq!(w < 0.0, v < 0.0, "{p}: sign changed ({v} → {w})");
                        assert_eq!(w > 0.0, v > 0.0, "{p}: sign changed ({v} → {w})");
                    }
                }
            }
            if let Pruned::Tape(t) = &pr {
                pruned_leaves += t.leaves().len();
                total += tape.leaves().len();
            }
        }
    };
    let full = f.tape();
    for b in boxes(&bb, 200, seed) {
        check_box(&full, &b, &mut rng);
    }
    // An octree, three levels, each level pruned from its parent's tape.
    let mut level = vec![(bb, full.clone())];
    for _ in 0..3 {
        let mut next = Vec::new();
        for (b, tape) in &level {
            for k in 0..8 {
                let c = b.center();
                let lo = DVec3::new(
                    if k & 1 == 0 { b.min.x } else { c.x },
                    if k & 2 == 0 { b.min.y } else { c.y },
                    if k & 4 == 0 { b.min.z } else { c.z },
                );
                let sub = Aabb3::new(lo, lo + b.size() * 0.5);
                check_box(tape, &sub, &mut rng);
                if let Pruned::Tape(t) = tape.prune(&sub, PruneMode::Sign) {
                    next.push((sub, t));
                }
            }
        }
        level = next;
    }
    (pruned_leaves, total)
}

#[test]
fn pruning_never_changes_a_sampled_sign() {
    let (kept, total) = pruning_keeps_signs(&dice(), 31);
    assert!(
        kept < total,
        "pruning dropped nothing on the dice ({kept} of {total})"
    );
    pruning_keeps_signs(&lowered(MIXED), 32);
}

#[test]
fn pruning_a_big_union_keeps_few_leaves() {
    let tree = lowered(
        "for (i = [0:9], j = [0:9], k = [0:9]) translate([3 * i, 3 * j, 3 * k]) sphere(1);",
    );
    assert_eq!(tree.leaves.len(), 1000);
    let f = DistanceField::new(&tree);
    // A box around the sphere at (9, 9, 9), reaching a little past it.
    let b = Aabb3::new(DVec3::splat(7.5), DVec3::splat(10.5));
    let Pruned::Tape(t) = f.prune(&b, PruneMode::Values) else {
        panic!("the box holds a surface");
    };
    // The sphere and its 26 neighbours may reach the minimum; the rest cannot.
    assert!(t.leaves().len() <= 27, "{} leaves kept", t.leaves().len());
    let Pruned::Tape(t) = f.prune(&b, PruneMode::Sign) else {
        panic!("the box holds a surface");
    };
    assert_eq!(t.leaves().len(), 1);
    // Between spheres: empty; inside one: full.
    let gap = Aabb3::new(DVec3::splat(1.2), DVec3::splat(1.8));
    assert!(matches!(f.prune(&gap, PruneMode::Values), Pruned::Empty));
    let core = Aabb3::new(DVec3::splat(2.7), DVec3::splat(3.3));
    assert!(matches!(f.prune(&core, PruneMode::Values), Pruned::Full));
}

#[test]
fn free_functions_nodes_and_empty_models() {
    let tree = lowered("difference() { cube(2, center = true); sphere(1.2); }");
    let p = DVec3::new(0.0, 0.0, 0.9);
    // Inside the sphere: outside the difference by 1.2 − 0.9 = 0.3.
    assert!((signed_distance(&tree, p) - 0.3).abs() < 1e-12);
    let root = tree.solid_root().unwrap();
    let kids = tree.children(root);
    assert!((node_distance(&tree, kids[0], p) + 0.1).abs() < 1e-12);
    assert!((node_distance(&tree, kids[1], p) + 0.3).abs() < 1e-12);
    let empty = lowered("");
    let f = DistanceField::new(&empty);
    assert_eq!(f.distance(DVec3::ZERO), f64::INFINITY);
    let b = Aabb3::new(DVec3::ZERO, DVec3::ONE);
    assert!(matches!(f.prune(&b, PruneMode::Sign), Pruned::Empty));
    // A 2D model: its profile distance.
    let flat = lowered("difference() { square(4, center = true); circle(1); }");
    let id = flat.profile_root().unwrap();
    assert!((profile_distance(&flat, id, DVec2::new(0.0, 0.5)) - 0.5).abs() < 1e-12);
    assert!((profile_distance(&flat, id, DVec2::new(1.5, 0.0)) + 0.5).abs() < 1e-12);
    assert_eq!(
        DistanceField::new(&flat).distance(DVec3::ZERO),
        f64::INFINITY
    );
}

#[test]
fn every_field_is_one_lipschitz() {
    // Bounds (non-uniform scale, shear, twist, scale, booleans) included.
    let tree = lowered(MIXED);
    let f = DistanceField::new(&tree);
    let b = grown(tree.bbox().unwrap(), 1.0);
    let mut rng = Rng(41);
    for _ in 0..20000 {
        let p = rng.point(&b);
        let step = 10f64.powf(rng.range(-4.0, 0.0));
        let q = p + DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ) * step;
        let (dp, dq) = (f.distance(p), f.distance(q));
        assert!(
            (dp - dq).abs() <= (p - q).length() * (1.0 + 1e-9) + 1e-12,
            "{p} {q}: {dp} {dq}"
        );
    }
}

/// A UV sphere of radius 2 (24 rings, 48 segments) as a polyhedron, faces clockwise from
/// outside as OpenSCAD wants them.
const UV_SPHERE: &str = "n = 24; m = 48;
  pts = concat([[0, 0, 2]], [for (i = [1:n - 1], j = [0:m - 1])
    2 * [sin(180 * i / n) * cos(360 * j / m), sin(180 * i / n) * sin(360 * j / m), cos(180 * i / n)]],
    [[0, 0, -2]]);
  function at(i, j) = 1 + (i - 1) * m + j % m;
  polyhedron(points = pts, faces = concat(
    [for (j = [0:m - 1]) [0, at(1, j + 1), at(1, j)]],
    [for (j = [0:m - 1]) [len(pts) - 1, at(n - 1, j), at(n - 1, j + 1)]],
    [for (i = [1:n - 2], j = [0:m - 1]) [at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)]]));";

#[test]
fn big_convex_polyhedron_and_mirrors() {
    let tree = lowered(UV_SPHERE);
    let f = DistanceField::new(&tree);
    let Primitive::Polyhedron { points, faces } = &tree.leaves[0].primitive else {
        panic!("a polyhedron");
    };
    assert_eq!(faces.len(), 24 * 48);
    // Inside a convex solid the distance is the least distance to a face plane.
    let planes: Vec<(DVec3, f64)> = faces
        .iter()
        .map(|fc| {
            let [a, b, c] = [0, 1, 2].map(|k| points[fc[k] as usize]);
            let n = (b - a).cross(c - a).normalize();
            (n, n.dot(a))
        })
        .collect();
    let b = Aabb3::new(DVec3::splat(-3.0), DVec3::splat(3.0));
    let mut rng = Rng(42);
    let facet = 2.0 * (1.0 - (PI / 24.0).cos()) + 1e-9;
    for _ in 0..3000 {
        let p = rng.point(&b);
        let plane = planes
            .iter()
            .map(|(n, o)| n.dot(p) - o)
            .fold(f64::NEG_INFINITY, f64::max);
        let d = f.distance(p);
        if plane < 0.0 {
            assert!((d - plane).abs() < 1e-12, "{p}: {d} vs {plane}");
        } else {
            assert!(d > 0.0 || d.abs() < 1e-12, "{p}: {d}");
        }
        assert!((d - (p.length() - 2.0)).abs() <= facet, "{p}: {d}");
    }
    // Mirrored leaves keep their sign (distances need no orientation).
    let f = field(&format!("mirror([1, 0, 0]) {TETRA}"));
    sign_matches(&f, &b, 3000, |p| {
        let q = DVec3::new(-p.x, p.y, p.z);
        q.min_element() >= 0.0 && q.x + q.y + q.z <= 1.0
    });
    check(&f, &[([-0.1, 0.1, 0.1], -0.1), ([1.0, 0.2, 0.2], 1.0)]);
}

#[test]
fn extreme_scales() {
    for s in [1e-4, 1e5] {
        let tree = lowered(&format!("scale({s}) {{ {MIXED} }}"));
        bounds_hold(&tree, 51);
        pruning_keeps_signs(&tree, 52);
        let f = DistanceField::new(&tree);
        let unit = field(MIXED);
        let mut rng = Rng(53);
        let b = grown(tree.bbox().unwrap(), s);
        for _ in 0..1000 {
            let p = rng.point(&b);
            let (d, e) = (f.distance(p), unit.distance(p / s) * s);
            assert!((d - e).abs() <= 1e-9 * s, "{p}: {d} vs {e}");
        }
    }
}

/// A tape pruned to a box where one sphere alone is the solid is that leaf (not negated),
/// and along any segment in the box the tracer's intervals of that leaf alone are the
/// whole tree's, bit for bit; where the box sees the sphere subtracted, the tape is not a
/// sole leaf.
#[test]
fn a_sole_leaf_tape_traces_like_the_whole_tree() {
    use csgkit::trace::{Intervals, Ray, Tracer};
    let tree = lowered(
        "union() { sphere(1, $fn = 64); translate([5, 0, 0]) sphere(1.5, $fn = 64); \
         translate([0, 5, 0]) difference() { cube(4, center = true); sphere(1); } }",
    );
    let f = DistanceField::new(&tree);
    let tracer = Tracer::new(&tree).expect("traceable");
    let near_first = Aabb3::new(DVec3::splat(-1.2), DVec3::splat(1.2));
    let Pruned::Tape(t) = f.tape().prune(&near_first, PruneMode::Sign) else {
        panic!("the box holds the first sphere's surface");
    };
    let leaf = t.sole_leaf().expect("one sphere is all the solid here");
    let in_hole = Aabb3::new(DVec3::new(-1.1, 3.9, -1.1), DVec3::new(1.1, 6.1, 1.1));
    let Pruned::Tape(hole) = f.tape().prune(&in_hole, PruneMode::Sign) else {
        panic!("the box holds the cavity's surface");
    };
    assert_eq!(
        hole.sole_leaf(),
        None,
        "a subtracted sphere is a negated leaf"
    );
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut whole, mut alone) = (Intervals::new(), Intervals::new());
    let mut crossings = 0;
    for _ in 0..2000 {
        let (a, b) = (rng.point(&near_first), rng.point(&near_first));
        let ray = Ray::new(a, b - a);
        tracer.intervals(&ray, 0.0, 1.0, &mut whole);
        tracer.leaf_intervals(leaf, &ray, 0.0, 1.0, &mut alone);
        assert_eq!(whole, alone, "segment {a} → {b}");
        crossings += whole.len();
    }
    assert!(
        crossings > 500,
        "the segments should cross the sphere: {crossings}"
    );
}
