//! Extrusions as exact solids (issue 3, item 2): `linear_extrude` and `rotate_extrude`
//! intervals against theory.
//!
//! Models are written in the language and lowered (so profiles carry the lowering's
//! transforms and boxes); each test works in the extrusion leaf's local frame through
//! `trace::extrude`. Checked: chord lengths against closed forms per ray; volumes by
//! integrating interval lengths over grids of parallel rays (midpoint rule, cell centres;
//! exact where the grid is aligned with every face, else within the error bound of
//! [`check_volume_oblique`]); normals outward and unit and, where known, equal to the
//! analytic ones; `contains` consistent with the intervals on random points and rays;
//! grazing and near-tangent rays on the torus; the three linear solvers agreeing with each
//! other where more than one applies.

use std::f64::consts::PI;
use std::path::Path;

use csgkit::csg::lower;
use csgkit::csg::lowered::{LeafId, LoweredTree, Primitive};
use csgkit::lang::{LoadOptions, load_source};
use csgkit::trace::extrude::{LinearMethod, PreparedExtrusion, PreparedLinearExtrude};
use csgkit::trace::{Intervals, Ray};
use glam::DVec3;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// A model with one extrusion leaf, lowered, and that leaf prepared.
fn model(src: &str) -> (LoweredTree, PreparedExtrusion) {
    let m = load_source(
        Path::new("test.scad"),
        src.to_string(),
        &LoadOptions::default(),
    );
    assert!(!m.failed, "{src}: {:?}", m.messages);
    let t = lower(&m.tree).expect("lowers");
    assert_eq!(t.leaves.len(), 1, "{src}");
    let p = PreparedExtrusion::new(&t, LeafId(0)).expect("an extrusion");
    (t, p)
}

fn intervals(p: &PreparedExtrusion, ray: &Ray) -> Intervals {
    let mut out = Intervals::new();
    p.ray_intervals(ray, LeafId(0), &mut out);
    check_list(ray, &out);
    out
}

/// Sorted, disjoint, positive lengths, outward unit normals.
fn check_list(ray: &Ray, list: &Intervals) {
    for (i, iv) in list.iter().enumerate() {
        assert!(iv.enter.t < iv.exit.t, "{ray:?}: {list:?}");
        if i > 0 {
            assert!(
                list[i - 1].exit.t < iv.enter.t,
                "{ray:?}: not disjoint {list:?}"
            );
        }
        for (c, enter) in [(iv.enter, true), (iv.exit, false)] {
            let dn = c.normal.dot(ray.dir);
            assert!(
                if enter { dn <= 1e-9 } else { dn >= -1e-9 },
                "{ray:?}: normal not outward {c:?}"
            );
            assert!((c.normal.length() - 1.0).abs() < 1e-9, "{c:?}");
            assert_eq!(c.leaf, LeafId(0));
        }
    }
}

fn total(list: &Intervals) -> f64 {
    list.iter().map(|i| i.len()).sum()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The volume by an `n × n` grid of rays parallel to `axis` through the cell centres of
/// the box `[lo, hi]`: Σ chord × cell area.
fn volume(p: &PreparedExtrusion, lo: DVec3, hi: DVec3, axis: usize, n: usize) -> f64 {
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let (du, dv) = ((hi[u] - lo[u]) / n as f64, (hi[v] - lo[v]) / n as f64);
    let mut dir = DVec3::ZERO;
    dir[axis] = 1.0;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let mut o = DVec3::ZERO;
            o[axis] = lo[axis] - 1.0;
            o[u] = lo[u] + (i as f64 + 0.5) * du;
            o[v] = lo[v] + (j as f64 + 0.5) * dv;
            sum += total(&intervals(p, &Ray::new(o, dir)));
        }
    }
    sum * du * dv
}

/// The volume by an `n × n` grid of rays along the unit direction `dir`, through the cell
/// centres of a square of side `2r` (centred on `c`, perpendicular to `dir`) that covers
/// the ball of radius `r` about `c`.
fn volume_along(p: &PreparedExtrusion, c: DVec3, r: f64, dir: DVec3, n: usize) -> f64 {
    let dir = dir.normalize();
    let (u, v) = dir.any_orthonormal_pair();
    let h = 2.0 * r / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let a = -r + (i as f64 + 0.5) * h;
            let b = -r + (j as f64 + 0.5) * h;
            let o = c + u * a + v * b - dir * (2.0 * r);
            sum += total(&intervals(p, &Ray::new(o, dir)));
        }
    }
    sum * h * h
}

/// A direction parallel to no face and no symmetry plane of the test solids.
const OBLIQUE: DVec3 = DVec3::new(0.3141, 0.1732, 0.9335);

/// Checks an axis-aligned grid volume at `n` against `exact`, for solids whose faces
/// parallel to the rays all lie on cell boundaries and whose other faces are
/// perpendicular to them: every chord is then exact and so is the sum (to 1e-12).
fn check_volume_exact(
    p: &PreparedExtrusion,
    lo: DVec3,
    hi: DVec3,
    n: usize,
    exact: f64,
    what: &str,
) {
    for axis in 0..3 {
        let v = volume(p, lo, hi, axis, n);
        assert!(
            rel(v, exact) < 1e-12,
            "{what}, rays along axis {axis}: {v} vs {exact}"
        );
    }
}

/// Checks the volume by grids of oblique rays (two directions, see [`OBLIQUE`]) covering
/// the ball `(c, r)` against `exact`, within the grid's error bound.
///
/// The bound: along a direction parallel to no face the chord length is a continuous
/// function on the grid plane, smooth except along the silhouette and along the images of
/// edges. The midpoint rule errs by `O(h²)` on the smooth part, by `O(h²)` per unit length
/// along kinks, and by `O(h^{3/2})` along a curved silhouette, where the chord goes to zero
/// like √distance. So the error at `n` is bounded by the change from `n/2` to `n` (halving
/// `h` divides the error by 2.8 or more: 3× is the margin) plus, because the silhouette
/// term's sign fluctuates with the lattice, a floor `0.2·n^{-3/2}` relative to the volume
/// (measured errors stay below a tenth of it). At most 1e-3 relative in any case.
fn check_volume_oblique(p: &PreparedExtrusion, c: DVec3, r: f64, n: usize, exact: f64, what: &str) {
    for dir in [OBLIQUE, DVec3::new(-OBLIQUE.z, OBLIQUE.x, OBLIQUE.y)] {
        let fine = volume_along(p, c, r, dir, n);
        let coarse = volume_along(p, c, r, dir, n / 2);
        let err = (fine - exact).abs();
        let floor = 0.2 * (n as f64).powf(-1.5) + 1e-12;
        let bound = 3.0 * (fine - coarse).abs() + floor * exact.abs();
        assert!(
            err <= bound && err <= 1e-3 * exact.abs(),
            "{what}, rays along {dir}: V({n}) = {fine}, V({}) = {coarse}, exact {exact}: error {err:e} > bound {bound:e}",
            n / 2
        );
    }
}

/// A small deterministic generator (xorshift*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }

    fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

/// For random points in `[lo, hi]` and a random ray through each: the point is inside an
/// interval iff `contains` says so.
fn contains_agrees(p: &PreparedExtrusion, lo: DVec3, hi: DVec3, seed: u64, count: usize) {
    let mut rng = Rng(seed);
    let mut inside = 0;
    for _ in 0..count {
        let q = DVec3::new(
            rng.range(lo.x, hi.x),
            rng.range(lo.y, hi.y),
            rng.range(lo.z, hi.z),
        );
        let d = rng.unit() * rng.range(0.5, 2.0);
        let t = rng.range(-3.0, 3.0);
        let ray = Ray::new(q - d * t, d);
        let list = intervals(p, &ray);
        let by_rays = list.iter().any(|iv| iv.enter.t < t && t < iv.exit.t);
        let c = p.contains(q);
        assert_eq!(by_rays, c, "point {q} on ray {ray:?} (t = {t}): {list:?}");
        inside += c as usize;
    }
    // The sample must exercise both answers.
    assert!(
        inside > count / 50 && inside < count - count / 50,
        "{inside} of {count}"
    );
}

fn linear(p: &PreparedExtrusion) -> &PreparedLinearExtrude {
    match p {
        PreparedExtrusion::Linear(l) => l,
        _ => panic!("not a linear extrusion"),
    }
}

// ---------------------------------------------------------------------------------------------
// linear_extrude
// ---------------------------------------------------------------------------------------------

#[test]
fn box_from_a_square_is_exact() {
    let (_, p) = model("linear_extrude(height = 4) square([2, 3], center = true);");
    assert_eq!(linear(&p).method(), LinearMethod::Prism { scale: 1.0 });
    let mut rng = Rng(1);
    for _ in 0..2000 {
        let (y, z) = (rng.range(-1.49, 1.49), rng.range(0.01, 3.99));
        let l = intervals(&p, &Ray::new(DVec3::new(-10.0, y, z), DVec3::X));
        assert_eq!(l.len(), 1);
        assert_eq!((l[0].enter.t, l[0].exit.t), (9.0, 11.0));
        assert_eq!(l[0].enter.normal, DVec3::NEG_X);
        assert_eq!(l[0].exit.normal, DVec3::X);
        let l = intervals(&p, &Ray::new(DVec3::new(y * 0.6, y, -1.0), DVec3::Z * 2.0));
        assert_eq!(l.len(), 1);
        assert_eq!((l[0].enter.t, l[0].exit.t), (0.5, 2.5));
        assert_eq!(l[0].enter.normal, DVec3::NEG_Z);
    }
    let (lo, hi) = (DVec3::new(-1.0, -1.5, 0.0), DVec3::new(1.0, 1.5, 4.0));
    check_volume_exact(&p, lo, hi, 50, 24.0, "box");
    check_volume_oblique(&p, DVec3::new(0.0, 0.0, 2.0), 2.7, 300, 24.0, "box");
    contains_agrees(&p, lo * 1.3, hi * 1.3, 2, 3000);
}

#[test]
fn cylinder_from_a_circle_has_exact_chords() {
    let (_, p) = model("linear_extrude(height = 2) circle(r = 1);");
    let mut rng = Rng(3);
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        let (y, z) = (rng.range(-0.999, 0.999), rng.range(0.001, 1.999));
        let d = DVec3::new(rng.range(0.2, 3.0), 0.0, 0.0);
        let l = intervals(&p, &Ray::new(DVec3::new(-7.0, y, z), d));
        assert_eq!(l.len(), 1);
        worst = worst.max(rel(total(&l) * d.length(), 2.0 * (1.0 - y * y).sqrt()));
        let q = Ray::new(DVec3::new(-7.0, y, z), d).at(l[0].enter.t);
        assert!((l[0].enter.normal - DVec3::new(q.x, q.y, 0.0)).length() < 1e-12);
    }
    assert!(worst < 1e-13, "{worst:e}");
    let (lo, hi) = (DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 2.0));
    check_volume_oblique(&p, DVec3::Z, 1.5, 400, 2.0 * PI, "cylinder");
    contains_agrees(&p, lo * 1.2, hi * 1.2, 4, 3000);
}

#[test]
fn l_shaped_prism_matches_the_reference_volume() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/reference/models/linear_extrude_L.scad");
    let src = std::fs::read_to_string(&path).unwrap_or_else(|_| {
        "linear_extrude(height=2) polygon([[0,0],[3,0],[3,1],[1,1],[1,2],[0,2]]);".into()
    });
    let (t, p) = model(&src);
    assert!(matches!(
        t.leaves[0].primitive,
        Primitive::LinearExtrude { .. }
    ));
    // volumes.json: analytic 8 (area 4 × h 2). Polygon edges fall between cell centres,
    // so the grid is exact.
    let (lo, hi) = (DVec3::ZERO, DVec3::new(3.0, 2.0, 2.0));
    check_volume_exact(&p, lo, hi, 60, 8.0, "L prism");
    check_volume_oblique(&p, DVec3::new(1.5, 1.0, 1.0), 2.1, 300, 8.0, "L prism");
    // Rays through the reflex vertex (1, 1) and along the edge y = 1.
    let l = intervals(
        &p,
        &Ray::new(DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 1.0, 0.0)),
    );
    assert_eq!(l.len(), 1);
    assert_eq!((l[0].enter.t, l[0].exit.t), (0.0, 1.0));
    let l = intervals(&p, &Ray::new(DVec3::new(-1.0, 1.0, 1.0), DVec3::X));
    assert!(l.len() <= 1 && (l.is_empty() || (l[0].enter.t, l[0].exit.t) == (1.0, 2.0)));
    contains_agrees(&p, DVec3::splat(-0.5), DVec3::new(3.5, 2.5, 2.5), 5, 3000);
}

#[test]
fn polygon_with_a_hole() {
    let (_, p) = model(
        "linear_extrude(height = 1) polygon(points = [[0,0],[4,0],[4,4],[0,4],[1,1],[3,1],[3,3],[1,3]],
            paths = [[0,1,2,3],[4,5,6,7]]);",
    );
    let l = intervals(&p, &Ray::new(DVec3::new(-1.0, 2.0, 0.5), DVec3::X));
    let ends: Vec<(f64, f64)> = l.iter().map(|i| (i.enter.t, i.exit.t)).collect();
    assert_eq!(ends, vec![(1.0, 2.0), (4.0, 5.0)]);
    assert_eq!(l[0].exit.normal, DVec3::X);
    assert_eq!(l[1].enter.normal, DVec3::NEG_X);
    let (lo, hi) = (DVec3::ZERO, DVec3::new(4.0, 4.0, 1.0));
    check_volume_exact(&p, lo, hi, 40, 12.0, "polygon with a hole");
    check_volume_oblique(
        &p,
        DVec3::new(2.0, 2.0, 0.5),
        2.9,
        300,
        12.0,
        "polygon with a hole",
    );
    contains_agrees(&p, DVec3::splat(-0.5), DVec3::new(4.5, 4.5, 1.5), 6, 3000);
}

#[test]
fn profile_booleans_extrude() {
    // A 4×4 square minus a unit circle, union a circle on the side.
    let (_, p) = model(
        "linear_extrude(height = 1) union() { difference() { square(4, center = true); circle(1); }
           translate([2, 0]) circle(0.5); }",
    );
    let l = intervals(&p, &Ray::new(DVec3::new(-5.0, 0.0, 0.5), DVec3::X));
    let ends: Vec<(f64, f64)> = l.iter().map(|i| (i.enter.t, i.exit.t)).collect();
    assert_eq!(ends, vec![(3.0, 4.0), (6.0, 7.5)]);
    // Area 16 − π + π/8 (half the small disc sticks out).
    let area = 16.0 - PI + PI * 0.25 * 0.5;
    check_volume_oblique(
        &p,
        DVec3::new(0.25, 0.0, 0.5),
        3.1,
        400,
        area,
        "square − circle ∪ circle",
    );
    contains_agrees(&p, DVec3::splat(-2.5), DVec3::new(3.0, 2.5, 1.5), 7, 3000);
}

#[test]
fn frustums_have_volume_h_a_one_plus_s_plus_s2_over_3() {
    for (s, src) in [
        (
            0.5,
            "linear_extrude(height = 3, scale = 0.5) circle(r = 1);",
        ),
        (
            0.5,
            "linear_extrude(height = 3, scale = 0.5) square(2, center = true);",
        ),
        (
            2.0,
            "linear_extrude(height = 3, scale = 2) square(2, center = true);",
        ),
        (0.0, "linear_extrude(height = 3, scale = 0) circle(r = 1);"),
        (
            0.0,
            "linear_extrude(height = 3, scale = 0) square(2, center = true);",
        ),
    ] {
        let (_, p) = model(src);
        let area = if src.contains("circle") { PI } else { 4.0 };
        let exact = 3.0 * area * (1.0 + s + s * s) / 3.0;
        let big = s.max(1.0) * 1.0;
        let (lo, hi) = (DVec3::new(-big, -big, 0.0), DVec3::new(big, big, 3.0));
        // Horizontal rays through the axis: chord 2·k(z) (circle) or 2·k(z) (square).
        for z in [0.1, 1.0, 1.5, 2.9] {
            let k = 1.0 + (s - 1.0) * z / 3.0;
            let l = intervals(&p, &Ray::new(DVec3::new(-5.0, 0.0, z), DVec3::X));
            assert_eq!(l.len(), 1);
            assert!(rel(total(&l), 2.0 * k) < 1e-13, "{src} z {z}");
            let n = l[0].exit.normal;
            let slope = (1.0 - s) / 3.0; // dr/dz = −slope
            let expect = DVec3::new(1.0, 0.0, slope).normalize();
            assert!((n - expect).length() < 1e-12, "{src}: {n} vs {expect}");
        }
        check_volume_oblique(
            &p,
            DVec3::new(0.0, 0.0, 1.5),
            1.5 + 1.5 * big,
            400,
            exact,
            src,
        );
        // Rays through the apex region and along the axis.
        let l = intervals(&p, &Ray::new(DVec3::new(0.0, 0.0, -1.0), DVec3::Z));
        assert_eq!(l.len(), 1, "{src}");
        assert!(rel(total(&l), 3.0) < 1e-15);
        contains_agrees(&p, lo * 1.2 - DVec3::Z * 0.3, hi * 1.2, 8, 2000);
    }
}

#[test]
fn non_uniform_scale_is_exact_by_polynomials() {
    // ∫ kx ky dτ = 1 + (a + b)/2 + ab/3 with a = sx − 1, b = sy − 1.
    let (sx, sy) = (0.5, 2.0);
    let (a, b) = (sx - 1.0, sy - 1.0);
    let f = 1.0 + (a + b) / 2.0 + a * b / 3.0;
    for (area, src) in [
        (
            4.0,
            "linear_extrude(height = 2, scale = [0.5, 2]) square(2, center = true);",
        ),
        (
            PI,
            "linear_extrude(height = 2, scale = [0.5, 2]) circle(r = 1);",
        ),
        (
            PI * 0.5,
            "linear_extrude(height = 2, scale = [0.5, 2]) translate([0.3, 0.2]) scale([1, 0.5]) circle(r = 1);",
        ),
    ] {
        let (_, p) = model(src);
        assert_eq!(linear(&p).method(), LinearMethod::Scaled);
        let (lo, hi) = (DVec3::new(-1.5, -2.5, 0.0), DVec3::new(1.5, 2.5, 2.0));
        let exact = 2.0 * area * f;
        check_volume_oblique(&p, DVec3::Z, 3.2, 400, exact, src);
        contains_agrees(&p, lo, hi, 9, 3000);
    }
    // A horizontal ray at height z through the square: chord 2·kx(z).
    let (_, p) = model("linear_extrude(height = 2, scale = [0.5, 2]) square(2, center = true);");
    for z in [0.2, 1.0, 1.7] {
        let l = intervals(&p, &Ray::new(DVec3::new(-5.0, 0.1, z), DVec3::X));
        assert!(rel(total(&l), 2.0 * (1.0 + a * z / 2.0)) < 1e-13);
    }
}

#[test]
fn twist_keeps_the_volume_h_a() {
    let (_, p) = model("linear_extrude(height = 2, twist = 90) square(2, center = true);");
    assert_eq!(linear(&p).method(), LinearMethod::Twisted);
    let r = 2f64.sqrt();
    let (lo, hi) = (DVec3::new(-r, -r, 0.0), DVec3::new(r, r, 2.0));
    check_volume_oblique(&p, DVec3::Z, 1.8, 300, 8.0, "twisted square");
    // A vertical ray at radius ρ < 1 inside the square at every twist: chord h.
    let l = intervals(&p, &Ray::new(DVec3::new(0.3, 0.4, -1.0), DVec3::Z));
    assert_eq!(l.len(), 1);
    assert!(rel(total(&l), 2.0) < 1e-15);
    // A vertical ray at (1.2, 0): inside while the rotated square covers it. The square at
    // height z is turned by −45°·z; (1.2, 0) is inside iff |x'|, |y'| ≤ 1 for
    // (x', y') = R(45° z)·(1.2, 0) = 1.2·(cos θ, sin θ), θ = πz/4.
    let l = intervals(&p, &Ray::new(DVec3::new(1.2, 0.0, -1.0), DVec3::Z));
    assert_eq!(l.len(), 1);
    let z_in = 4.0 / PI * (1.0f64 / 1.2).acos();
    let z_out = 4.0 / PI * (1.0f64 / 1.2).asin();
    assert!((l[0].enter.t - 1.0 - z_in).abs() < 1e-12, "{l:?} vs {z_in}");
    assert!(
        (l[0].exit.t - 1.0 - z_out).abs() < 1e-12,
        "{l:?} vs {z_out}"
    );
    // The normal at the side: the gradient of g(Q(p)) for the edge x' = 1.
    let q = Ray::new(DVec3::new(1.2, 0.0, -1.0), DVec3::Z).at(l[0].enter.t);
    let th = PI / 4.0 * q.z; // R(θ) back-map; g = x' − 1 = cos θ·x − sin θ·y − 1
    let grad = DVec3::new(
        th.cos(),
        -th.sin(),
        PI / 4.0 * (-th.sin() * q.x - th.cos() * q.y),
    );
    assert!((l[0].enter.normal - grad.normalize()).length() < 1e-9);
    contains_agrees(&p, lo * 1.2 - DVec3::Z * 0.3, hi * 1.2, 10, 3000);
}

#[test]
fn twisted_and_scaled_cone_and_circles() {
    for (exact, src) in [
        // A circle on the axis is unchanged by twist: a cone frustum.
        (
            2.0 * PI * (1.0 + 0.5 + 0.25) / 3.0,
            "linear_extrude(height = 2, twist = 120, scale = 0.5) circle(1);",
        ),
        // Off the axis: twist moves it, the volume stays h·A.
        (
            2.0 * PI * 0.25,
            "linear_extrude(height = 2, twist = 200) translate([1, 0]) circle(0.5);",
        ),
        // Three full turns, negative, off the axis: still h·A.
        (
            2.0,
            "linear_extrude(height = 2, twist = -1080) translate([0.6, 0]) square(1, center = true);",
        ),
        // A twisted pyramid to the apex: h·A/3.
        (
            2.0 * 4.0 / 3.0,
            "linear_extrude(height = 2, twist = 60, scale = 0) square(2, center = true);",
        ),
    ] {
        let (_, p) = model(src);
        let (lo, hi) = (DVec3::new(-1.5, -1.5, 0.0), DVec3::new(1.5, 1.5, 2.0));
        check_volume_oblique(&p, DVec3::Z, 2.3, 300, exact, src);
        contains_agrees(&p, lo, hi, 11, 2000);
    }
}

#[test]
fn the_three_linear_solvers_agree() {
    let mut rng = Rng(12);
    for src in [
        "linear_extrude(height = 2, scale = 0.6) polygon([[0,0],[3,0],[3,1],[1,1],[1,2],[0,2]]);",
        "linear_extrude(height = 2, scale = 0.6) difference() { circle(1.5); square(1, center = true); }",
        "linear_extrude(height = 1.5, scale = 0) translate([0.5, 0.2]) rotate(30) square([1, 2]);",
        "linear_extrude(height = 2, scale = [0.3, 1.7]) polygon([[0,0],[3,0],[3,1],[1,1],[1,2],[0,2]]);",
        "linear_extrude(height = 2, scale = [1.4, 0.5]) union() { circle(1); translate([1, 1]) scale([1, 2]) circle(0.5); }",
    ] {
        let (_, p) = model(src);
        // The exact solver of the shape, then every other one that applies.
        let first = linear(&p).clone();
        let others: Vec<PreparedLinearExtrude> = [LinearMethod::Scaled, LinearMethod::Twisted]
            .into_iter()
            .filter(|m| *m != first.method())
            .filter_map(|m| first.clone().with_method(m))
            .collect();
        assert!(!others.is_empty());
        for _ in 0..3000 {
            let o = DVec3::new(
                rng.range(-1.0, 3.0),
                rng.range(-1.0, 3.0),
                rng.range(-0.5, 2.5),
            );
            let d = rng.unit() * rng.range(0.5, 2.0);
            let ray = Ray::new(o - d * 6.0, d);
            let mut a = Intervals::new();
            first.ray_intervals(&ray, LeafId(0), &mut a);
            for other in &others {
                let mut b = Intervals::new();
                other.ray_intervals(&ray, LeafId(0), &mut b);
                let what = format!("{src} {:?}: {ray:?}\n{a:?}\n{b:?}", other.method());
                assert_eq!(a.len(), b.len(), "{what}");
                for (x, y) in a.iter().zip(&b) {
                    assert!((x.enter.t - y.enter.t).abs() < 1e-9, "{what}");
                    assert!((x.exit.t - y.exit.t).abs() < 1e-9, "{what}");
                    assert!((x.enter.normal - y.enter.normal).length() < 1e-6, "{what}");
                    assert!((x.exit.normal - y.exit.normal).length() < 1e-6, "{what}");
                }
            }
        }
    }
}

#[test]
fn rays_lying_in_a_cap_follow_the_half_open_rule() {
    // The bottom face (outward −z) is closed, the top open (identity transform).
    let (_, p) = model("linear_extrude(height = 1) square(2, center = true);");
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(-3.0, 0.0, 0.0), DVec3::X)).len(),
        1
    );
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(-3.0, 0.0, 1.0), DVec3::X)).len(),
        0
    );
    // A side face x = 1 (outward +x: open) and x = −1 (outward −x: closed).
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(1.0, -3.0, 0.5), DVec3::Y)).len(),
        0
    );
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(-1.0, -3.0, 0.5), DVec3::Y)).len(),
        1
    );
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(-1.0, 3.0, 0.5), DVec3::NEG_Y)).len(),
        1
    );
    let (_, p) = model("linear_extrude(height = 1) polygon([[-1,-1],[1,-1],[1,1],[-1,1]]);");
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(1.0, -3.0, 0.5), DVec3::Y)).len(),
        0
    );
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(1.0, 3.0, 0.5), DVec3::NEG_Y)).len(),
        0
    );
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(-1.0, -3.0, 0.5), DVec3::Y)).len(),
        1
    );
    assert_eq!(
        intervals(&p, &Ray::new(DVec3::new(-1.0, 3.0, 0.5), DVec3::NEG_Y)).len(),
        1
    );
}

// ---------------------------------------------------------------------------------------------
// rotate_extrude
// ---------------------------------------------------------------------------------------------

const TORUS: &str = "rotate_extrude() translate([2, 0]) circle(r = 0.5);";

#[test]
fn torus_volume_is_two_pi2_r_r2() {
    let (_, p) = model(TORUS);
    let exact = 2.0 * PI * PI * 2.0 * 0.25; // volumes.json torus_R2_r05: 9.869604401089358
    assert!((exact - 9.869604401089358).abs() < 1e-12);
    let (lo, hi) = (DVec3::new(-2.5, -2.5, -0.5), DVec3::new(2.5, 2.5, 0.5));
    check_volume_oblique(&p, DVec3::ZERO, 2.6, 500, exact, "torus");
    contains_agrees(&p, lo * 1.1, hi * 1.1, 13, 5000);
}

#[test]
fn torus_chords_and_normals_are_exact() {
    let (_, p) = model(TORUS);
    let (big, small) = (2.0, 0.5);
    let mut rng = Rng(14);
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        // Vertical rays at radius ρ: one chord 2√(r² − (ρ − R)²).
        let rho = rng.range(1.5001, 2.4999);
        let phi = rng.range(0.0, 2.0 * PI);
        let o = DVec3::new(rho * phi.cos(), rho * phi.sin(), rng.range(-30.0, -1.0));
        let ray = Ray::new(o, DVec3::Z * rng.range(0.1, 10.0));
        let l = intervals(&p, &ray);
        assert_eq!(l.len(), 1);
        let exact = 2.0 * (small * small - (rho - big) * (rho - big)).sqrt();
        worst = worst.max((total(&l) * ray.dir.length() - exact).abs());
        for c in [l[0].enter, l[0].exit] {
            let q = ray.at(c.t);
            let centre = (q.truncate().normalize() * big).extend(0.0);
            assert!((c.normal - (q - centre) / small).length() < 1e-9, "{c:?}");
        }
        // Horizontal rays through the axis at height z: two chords of 2√(r² − z²).
        let z = rng.range(-0.4999, 0.4999);
        let d = DVec3::new(phi.cos(), phi.sin(), 0.0);
        let ray = Ray::new(DVec3::new(0.0, 0.0, z) - d * 10.0, d);
        let l = intervals(&p, &ray);
        assert_eq!(l.len(), 2);
        let w = 2.0 * (small * small - z * z).sqrt();
        worst = worst
            .max((l[0].len() - w).abs())
            .max((l[1].len() - w).abs());
    }
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn torus_grazing_rays_give_correct_counts() {
    let (_, p) = model(TORUS);
    let count = |o: DVec3, d: DVec3| intervals(&p, &Ray::new(o, d));
    // Through the hole, along the axis and across it in the equator plane: the axis ray
    // misses, the equator ray crosses the tube twice.
    assert_eq!(count(DVec3::new(0.0, 0.0, -5.0), DVec3::Z).len(), 0);
    assert_eq!(count(DVec3::new(-5.0, 0.0, 0.0), DVec3::X).len(), 2);
    // Tangent along the top (z = r): touches only; just below: two slivers of the
    // right length; just above: nothing.
    let l = count(DVec3::new(-5.0, 0.0, 0.5), DVec3::X);
    assert!(l.iter().all(|i| i.len() < 1e-6), "{l:?}");
    for eps in [1e-6, 1e-9] {
        let z = 0.5 - eps;
        let l = count(DVec3::new(-5.0, 0.0, z), DVec3::X);
        assert_eq!(l.len(), 2, "eps {eps}: {l:?}");
        let w = 2.0 * (0.25 - z * z).sqrt();
        for i in &l {
            assert!(rel(i.len(), w) < 1e-5, "eps {eps}: {} vs {w}", i.len());
        }
        assert_eq!(count(DVec3::new(-5.0, 0.0, 0.5 + eps), DVec3::X).len(), 0);
    }
    // Tangent to the outer equator (y = R + r): a touch; just inside: one sliver.
    let l = count(DVec3::new(-5.0, 2.5, 0.0), DVec3::X);
    assert!(l.iter().all(|i| i.len() < 1e-6), "{l:?}");
    let l = count(DVec3::new(-5.0, 2.5 - 1e-8, 0.0), DVec3::X);
    assert_eq!(l.len(), 1);
    assert!(
        rel(
            l[0].len(),
            2.0 * (2.5f64.powi(2) - (2.5 - 1e-8f64).powi(2)).sqrt()
        ) < 1e-4
    );
    // Tangent to the inner equator (y = R − r, inside the tube): one interval whose
    // chord runs from −√((R+r)² − y²) to +√(...); just beyond, into the hole: two.
    let y: f64 = 1.5;
    let l = count(DVec3::new(-5.0, y, 0.0), DVec3::X);
    assert!(!l.is_empty() && l.len() <= 2, "{l:?}");
    assert!(rel(total(&l), 2.0 * (6.25 - y * y).sqrt()) < 1e-9);
    let l = count(DVec3::new(-5.0, y + 1e-9, 0.0), DVec3::X);
    assert_eq!(l.len(), 1, "{l:?}");
    let l = count(DVec3::new(-5.0, y - 1e-7, 0.0), DVec3::X);
    assert_eq!(l.len(), 2, "{l:?}");
    // Near-tangent rays from far away keep their precision.
    let z = 0.5 - 1e-6;
    let l = count(DVec3::new(-1e4, 0.0, z), DVec3::X);
    assert_eq!(l.len(), 2);
    let w = 2.0 * (0.25 - z * z).sqrt();
    assert!(
        rel(l[0].len(), w) < 1e-4 && rel(l[1].len(), w) < 1e-4,
        "{l:?} vs {w}"
    );
}

#[test]
fn revolved_squares_and_triangles_match_pappus() {
    for (exact, src, zlo) in [
        // A tube: π(R² − r²)·h.
        (
            3.0 * PI,
            "rotate_extrude() translate([1, 0]) square(1);",
            0.0,
        ),
        // A cylinder on the axis.
        (PI, "rotate_extrude() square(1);", 0.0),
        // Pappus: 2π·x̄·A for the triangle (1,0), (2,0), (1,1): x̄ = 4/3, A = 1/2.
        (
            2.0 * PI * 4.0 / 3.0 * 0.5,
            "rotate_extrude() polygon([[1,0],[2,0],[1,1]]);",
            0.0,
        ),
        // A ring with an elliptical section: 2π·x̄·A = 2π·1.5·(π·0.5·0.25).
        (
            2.0 * PI * 1.5 * PI * 0.125,
            "rotate_extrude() translate([1.5, 0]) scale([1, 0.5]) rotate(30) circle(0.5);",
            -0.5,
        ),
    ] {
        let (_, p) = model(src);
        let (lo, hi) = (DVec3::new(-2.0, -2.0, zlo), DVec3::new(2.0, 2.0, 1.0));
        check_volume_oblique(&p, DVec3::new(0.0, 0.0, 0.25), 2.3, 400, exact, src);
        contains_agrees(&p, lo, hi, 15, 3000);
    }
    // The elliptical ring: a rotated ellipse is the conic case; check a vertical chord.
    let (_, p) = model("rotate_extrude() translate([1.5, 0]) scale([1, 0.5]) circle(0.5);");
    let l = intervals(&p, &Ray::new(DVec3::new(1.5, 0.0, -3.0), DVec3::Z));
    assert_eq!(l.len(), 1);
    assert!(rel(total(&l), 0.5) < 1e-13);
}

#[test]
fn partial_angles_cut_the_volume() {
    let full = 2.0 * PI * PI * 2.0 * 0.25;
    for angle in [90.0, 180.0, 270.0, 45.0] {
        let src = format!("rotate_extrude(angle = {angle}) translate([2, 0]) circle(r = 0.5);");
        let (_, p) = model(&src);
        let exact = full * angle / 360.0;
        let (lo, hi) = (DVec3::new(-2.5, -2.5, -0.5), DVec3::new(2.5, 2.5, 0.5));
        check_volume_oblique(&p, DVec3::ZERO, 2.6, 400, exact, &src);
        contains_agrees(&p, lo * 1.1, hi * 1.1, 16, 4000);
    }
    // The wedge face's normal: a ray through the face at φ = 0 (y = 0) enters with −y.
    let (_, p) = model("rotate_extrude(angle = 90) translate([2, 0]) circle(r = 0.5);");
    let l = intervals(&p, &Ray::new(DVec3::new(2.0, -1.0, 0.1), DVec3::Y));
    assert_eq!(l.len(), 1);
    assert!((l[0].enter.normal - DVec3::NEG_Y).length() < 1e-15, "{l:?}");
}

#[test]
fn revolved_booleans_and_holes() {
    // A 2×2 square at x ∈ [1, 3] minus a disc of radius 0.5 at its centre: both centroids
    // at x̄ = 2, so V = 2π·2·(4 − π/4). The same as a polygon with a square hole.
    for (exact, src) in [
        (
            4.0 * PI * (4.0 - PI / 4.0),
            "rotate_extrude() difference() { translate([1, 0]) square(2); translate([2, 1]) circle(0.5); }",
        ),
        (
            4.0 * PI * 3.0,
            "rotate_extrude() polygon(points = [[1,0],[3,0],[3,2],[1,2],[1.5,0.5],[2.5,0.5],[2.5,1.5],[1.5,1.5]], paths = [[0,1,2,3],[4,5,6,7]]);",
        ),
    ] {
        let (_, p) = model(src);
        check_volume_oblique(&p, DVec3::Z, 3.3, 400, exact, src);
        contains_agrees(
            &p,
            DVec3::new(-3.2, -3.2, -0.2),
            DVec3::new(3.2, 3.2, 2.2),
            17,
            4000,
        );
        // A vertical ray at r = 2 through the hole: two pieces of 0.5.
        let l = intervals(&p, &Ray::new(DVec3::new(0.0, 2.0, -1.0), DVec3::Z));
        assert_eq!(l.len(), 2, "{src}: {l:?}");
        assert!(rel(total(&l), 1.0) < 1e-12, "{src}: {l:?}");
    }
}

#[test]
fn tiny_and_huge_models_keep_their_relative_accuracy() {
    for k in [1e-4, 1.0, 1e5] {
        let src = format!(
            "rotate_extrude() translate([{}, 0]) circle(r = {});",
            2.0 * k,
            0.5 * k
        );
        let (_, p) = model(&src);
        let mut rng = Rng(18);
        for _ in 0..500 {
            let rho = rng.range(1.5001, 2.4999);
            let ray = Ray::new(DVec3::new(rho * k, 0.0, -3.0 * k), DVec3::Z * k);
            let l = intervals(&p, &ray);
            assert_eq!(l.len(), 1);
            let exact = 2.0 * (0.25 - (rho - 2.0) * (rho - 2.0)).sqrt();
            assert!(rel(total(&l), exact) < 1e-9, "{src}: {l:?}");
        }
        let src = format!(
            "linear_extrude(height = {}, twist = 90, scale = 0.5) square({}, center = true);",
            2.0 * k,
            2.0 * k
        );
        let (_, p) = model(&src);
        // The axis ray: chord h. A horizontal ray at z = h/2 through the axis crosses the
        // square turned by −45° and scaled by 0.75: chord 2·0.75·√2.
        let l = intervals(&p, &Ray::new(DVec3::new(0.0, 0.0, -k), DVec3::Z * k));
        assert!(rel(total(&l), 2.0) < 1e-12, "{src}: {l:?}");
        let l = intervals(&p, &Ray::new(DVec3::new(-5.0 * k, 0.0, k), DVec3::X * k));
        assert!(rel(total(&l), 1.5 * 2f64.sqrt()) < 1e-9, "{src}: {l:?}");
        let (lo, hi) = (
            DVec3::new(-1.5, -1.5, -0.2) * k,
            DVec3::new(1.5, 1.5, 2.2) * k,
        );
        contains_agrees(&p, lo, hi, 19, 1000);
    }
}
