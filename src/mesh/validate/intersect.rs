//! Exact triangle–triangle intersection tests for the validator.
//!
//! Every decision is a sign of Shewchuk's adaptive `orient3d` / `orient2d` (the `robust`
//! crate: "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
//! Predicates", 1997), which are exact for all finite `f64` inputs whose products neither
//! overflow nor underflow (any coordinate of an `f32` STL qualifies). No point is ever
//! constructed, so nothing is rounded.
//!
//! Two closed triangles meet iff an edge of one meets the other (the ends of the segment
//! where they meet lie on the boundary of one of them; in the coplanar case one either
//! holds the other's corners or their edges cross). Triangles of a mesh that share corners
//! are allowed to meet there: sharing an edge they may only meet along it (they must not
//! fold flat onto each other); sharing one corner `p` they may only meet at `p`, which is
//! decided on the two wedges at `p` (near `p` a triangle *is* its wedge, and the meeting
//! set of two convex sets through `p` is more than `p` iff it is so near `p`).
//!
//! Callers pass non-degenerate triangles (exactly non-collinear corners). Knows nothing of
//! meshes: triangles are three points, sharing is given by the caller.

use robust::{Coord, Coord3D, orient2d, orient3d};

type P = [f64; 3];

fn c3(p: &P) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// Sign of the volume of `(a, b, c, d)`: positive when `d` is below the plane of `a, b, c`
/// seen with `a, b, c` counter-clockwise (Shewchuk's convention).
fn orient(a: &P, b: &P, c: &P, d: &P) -> i8 {
    if let Some(s) = orient_filtered(a, b, c, d) {
        return s;
    }
    // Four points with one coordinate in common lie in a plane normal to that axis, so the
    // volume is exactly 0. Flat faces of CAD models are mostly such planes, and on an exact
    // zero the adaptive predicate runs to its slowest, exact stage to find it.
    // Likewise four points whose projections along an axis are at most two points lie in
    // a plane parallel to that axis: the quads of a mesh along a cylinder or an extrusion.
    for k in 0..3 {
        if a[k] == d[k] && b[k] == d[k] && c[k] == d[k] {
            return 0;
        }
        if at_most_two_along(k, [a, b, c, d]) {
            return 0;
        }
    }
    sign(orient3d(c3(a), c3(b), c3(c), c3(d)))
}

/// The sign of Shewchuk's `orient3d` where its first, floating-point stage decides it:
/// the same expression and error bound (`o3derrboundA` times the permanent), inlined here
/// because the crate's function is not, and most pairs of a curved mesh end at this stage.
#[inline(always)]
fn orient_filtered(a: &P, b: &P, c: &P, d: &P) -> Option<i8> {
    // Shewchuk's ε is half an ulp of 1.
    const EPS: f64 = f64::EPSILON * 0.5;
    const BOUND_A: f64 = (7.0 + 56.0 * EPS) * EPS;
    let [adx, ady, adz] = [a[0] - d[0], a[1] - d[1], a[2] - d[2]];
    let [bdx, bdy, bdz] = [b[0] - d[0], b[1] - d[1], b[2] - d[2]];
    let [cdx, cdy, cdz] = [c[0] - d[0], c[1] - d[1], c[2] - d[2]];
    let (bdxcdy, cdxbdy) = (bdx * cdy, cdx * bdy);
    let (cdxady, adxcdy) = (cdx * ady, adx * cdy);
    let (adxbdy, bdxady) = (adx * bdy, bdx * ady);
    let det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * adz.abs()
        + (cdxady.abs() + adxcdy.abs()) * bdz.abs()
        + (adxbdy.abs() + bdxady.abs()) * cdz.abs();
    let bound = BOUND_A * permanent;
    if det > bound {
        Some(1)
    } else if -det > bound {
        Some(-1)
    } else {
        None
    }
}

/// True if the points, projected along axis `k`, are at most two distinct points.
#[inline(always)]
fn at_most_two_along(k: usize, [a, b, c, d]: [&P; 4]) -> bool {
    let (u, v) = ((k + 1) % 3, (k + 2) % 3);
    let same = |x: &P, y: &P| x[u] == y[u] && x[v] == y[v];
    if same(a, b) {
        same(a, c) || same(a, d) || same(c, d)
    } else {
        (same(c, a) || same(c, b)) && (same(d, a) || same(d, b))
    }
}

fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// A projection of 3D points onto the coordinate plane that drops one axis.
#[derive(Clone, Copy)]
struct Plane2 {
    u: usize,
    v: usize,
}

impl Plane2 {
    /// The projection in which the triangle keeps the largest area; for a non-degenerate
    /// triangle its projected orientation is then exactly non-zero.
    fn for_triangle(t: &[P; 3]) -> Plane2 {
        let mut best = (Plane2 { u: 0, v: 1 }, 0.0f64);
        for (u, v) in [(0, 1), (1, 2), (2, 0)] {
            let pl = Plane2 { u, v };
            let o = pl.orient_raw(&t[0], &t[1], &t[2]).abs();
            if o > best.1 {
                best = (pl, o);
            }
        }
        best.0
    }

    fn c(&self, p: &P) -> Coord<f64> {
        Coord {
            x: p[self.u],
            y: p[self.v],
        }
    }

    fn orient_raw(&self, a: &P, b: &P, c: &P) -> f64 {
        orient2d(self.c(a), self.c(b), self.c(c))
    }

    fn orient(&self, a: &P, b: &P, c: &P) -> i8 {
        sign(self.orient_raw(a, b, c))
    }

    /// True if `x` lies in the closed triangle `t` (coplanar with it).
    fn in_triangle(&self, t: &[P; 3], x: &P) -> bool {
        let s = [
            self.orient(&t[0], &t[1], x),
            self.orient(&t[1], &t[2], x),
            self.orient(&t[2], &t[0], x),
        ];
        !(s.contains(&1) && s.contains(&-1))
    }

    /// True if the closed segments `ab` and `cd` (coplanar) share a point.
    fn segments_meet(&self, a: &P, b: &P, c: &P, d: &P) -> bool {
        let (d1, d2) = (self.orient(a, b, c), self.orient(a, b, d));
        let (d3, d4) = (self.orient(c, d, a), self.orient(c, d, b));
        if d1 * d2 < 0 && d3 * d4 < 0 {
            return true;
        }
        (d1 == 0 && self.on_segment(a, b, c))
            || (d2 == 0 && self.on_segment(a, b, d))
            || (d3 == 0 && self.on_segment(c, d, a))
            || (d4 == 0 && self.on_segment(c, d, b))
    }

    /// For `x` collinear with `ab` (projected): is it within the segment's extent?
    fn on_segment(&self, a: &P, b: &P, x: &P) -> bool {
        let within = |i: usize| a[i].min(b[i]) <= x[i] && x[i] <= a[i].max(b[i]);
        within(self.u) && within(self.v)
    }

    /// True if the ray from `p` through `x` lies in the closed wedge at `p` spanned by the
    /// rays through `a` and `b` (angle below π).
    fn ray_in_wedge(&self, p: &P, a: &P, b: &P, x: &P) -> bool {
        let (a, b) = if self.orient(p, a, b) > 0 {
            (a, b)
        } else {
            (b, a)
        };
        self.orient(p, a, x) >= 0 && self.orient(p, x, b) >= 0
    }
}

/// True if the closed segment `ab` meets the closed triangle `t`.
pub fn segment_meets_triangle(a: &P, b: &P, t: &[P; 3]) -> bool {
    let sa = orient(&t[0], &t[1], &t[2], a);
    let sb = orient(&t[0], &t[1], &t[2], b);
    if sa * sb > 0 {
        return false;
    }
    if sa == 0 && sb == 0 {
        let pl = Plane2::for_triangle(t);
        return pl.in_triangle(t, a)
            || pl.in_triangle(t, b)
            || (0..3).any(|k| pl.segments_meet(a, b, &t[k], &t[(k + 1) % 3]));
    }
    // The line crosses the plane within the segment: inside iff the three edge volumes
    // agree in sign (a zero is a crossing on that edge, which counts).
    let s = [
        orient(a, b, &t[0], &t[1]),
        orient(a, b, &t[1], &t[2]),
        orient(a, b, &t[2], &t[0]),
    ];
    !(s.contains(&1) && s.contains(&-1))
}

/// True if all corners of `u` lie strictly on one side of the plane of `t`.
fn strictly_one_side(t: &[P; 3], u: &[P; 3]) -> bool {
    let s = u.map(|p| orient(&t[0], &t[1], &t[2], &p));
    (s[0] == s[1] && s[1] == s[2]) && s[0] != 0
}

/// True if two closed triangles with no corner in common share a point.
pub fn triangles_meet(t: &[P; 3], u: &[P; 3]) -> bool {
    // Most candidate pairs (boxes meet, triangles do not) end here, after 3 or 6 signs.
    let s = u.map(|p| orient(&t[0], &t[1], &t[2], &p));
    if (s[0] == s[1] && s[1] == s[2]) && s[0] != 0 {
        return false;
    }
    if s == [0; 3] {
        return coplanar_triangles_meet(t, u);
    }
    if strictly_one_side(u, t) {
        return false;
    }
    (0..3).any(|k| segment_meets_triangle(&t[k], &t[(k + 1) % 3], u))
        || (0..3).any(|k| segment_meets_triangle(&u[k], &u[(k + 1) % 3], t))
}

/// Two coplanar closed triangles share a point unless the line of an edge of one has the
/// other strictly on its outer side (separating lines of convex polygons: one parallel to
/// an edge always exists). A few signs where the general test takes dozens: the flat faces
/// of a mesh give many such pairs.
fn coplanar_triangles_meet(t: &[P; 3], u: &[P; 3]) -> bool {
    let pl = Plane2::for_triangle(t);
    let outside = |tri: &[P; 3], other: &[P; 3]| {
        let s = pl.orient(&tri[0], &tri[1], &tri[2]);
        (0..3).any(|k| {
            let (a, b) = (&tri[k], &tri[(k + 1) % 3]);
            other.iter().all(|x| pl.orient(a, b, x) * s < 0)
        })
    };
    !outside(t, u) && !outside(u, t)
}

/// Triangles `(p, a, b)` and `(p, c, d)` share exactly the corner `p`: true if they meet
/// anywhere else.
pub fn meet_beyond_corner(p: &P, a: &P, b: &P, c: &P, d: &P) -> bool {
    let t = [*p, *a, *b];
    let u = [*p, *c, *d];
    // Most pairs of a mesh end here, after two signs: if `a` and `b` lie strictly on one
    // side of u's plane, every point of `t` but `p` does, so the triangles meet only at `p`
    // (and the same with the roles swapped).
    let (sa, sb) = (orient(p, c, d, a), orient(p, c, d, b));
    if sa * sb > 0 {
        return false;
    }
    let (sc, sd) = (orient(p, a, b, c), orient(p, a, b, d));
    if sc * sd > 0 {
        return false;
    }
    // Coplanar (the flat faces of most CAD meshes): near p each triangle covers its closed
    // angle at p and nothing else, so they meet beyond p exactly when those angles (each
    // below π) overlap, that is when a side of one lies in the other's angle.
    if sc == 0 && sd == 0 {
        let pl = Plane2::for_triangle(&t);
        return pl.ray_in_wedge(p, a, b, c)
            || pl.ray_in_wedge(p, a, b, d)
            || pl.ray_in_wedge(p, c, d, a)
            || pl.ray_in_wedge(p, c, d, b);
    }
    if segment_meets_triangle(a, b, &u) || segment_meets_triangle(c, d, &t) {
        return true;
    }
    // What is left: the segment where they meet runs from p along an edge at p lying in
    // the other's plane (the coplanar case included).
    let in_plane_edge_enters = |x: &P, other: &[P; 3], q: &P, r: &P| {
        orient(&other[0], &other[1], &other[2], x) == 0
            && Plane2::for_triangle(other).ray_in_wedge(p, q, r, x)
    };
    in_plane_edge_enters(a, &u, c, d)
        || in_plane_edge_enters(b, &u, c, d)
        || in_plane_edge_enters(c, &t, a, b)
        || in_plane_edge_enters(d, &t, a, b)
}

/// Triangles `(p, q, a)` and `(q, p, b)` share the edge `pq`: true if they meet beyond it,
/// which for non-degenerate triangles happens only when they are coplanar and on the same
/// side of `pq` (folded flat onto each other).
pub fn meet_beyond_edge(p: &P, q: &P, a: &P, b: &P) -> bool {
    if orient(p, q, a, b) != 0 {
        return false;
    }
    let pl = Plane2::for_triangle(&[*p, *q, *a]);
    pl.orient(p, q, a) == pl.orient(p, q, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Marsaglia's xorshift64: the next state (and value).
    fn xorshift(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    const T: [P; 3] = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];

    #[test]
    fn crossing_and_separate_triangles() {
        // Pierces T's interior.
        let u = [[1.0, 1.0, -1.0], [1.0, 1.0, 1.0], [2.0, 1.0, 1.0]];
        assert!(triangles_meet(&T, &u));
        // Above T by one ulp of 1: separate.
        let z = f64::EPSILON;
        let v = [[1.0, 1.0, z], [3.0, 1.0, z], [1.0, 2.0, 1.0]];
        assert!(!triangles_meet(&T, &v));
        // Touching T's hypotenuse x + y = 4 at one point (exact, no rounding).
        let w = [[2.0, 2.0, 0.0], [3.0, 3.0, 1.0], [3.0, 3.0, -1.0]];
        assert!(triangles_meet(&T, &w));
        // Coplanar, one inside the other.
        let inner = [[0.5, 0.5, 0.0], [1.0, 0.5, 0.0], [0.5, 1.0, 0.0]];
        assert!(triangles_meet(&T, &inner));
        // Coplanar, disjoint, across the hypotenuse.
        let outside = [[2.5, 2.5, 0.0], [5.0, 2.5, 0.0], [2.5, 5.0, 0.0]];
        assert!(!triangles_meet(&T, &outside));
    }

    #[test]
    fn shared_corner_cases() {
        let p = [0.0, 0.0, 0.0];
        // Fan neighbours across a plane: meet only at p.
        assert!(!meet_beyond_corner(
            &p,
            &[1.0, 0.0, 0.0],
            &[0.0, 1.0, 0.0],
            &[-1.0, 0.0, 0.5],
            &[0.0, -1.0, 0.5],
        ));
        // Coplanar wedges that overlap.
        assert!(meet_beyond_corner(
            &p,
            &[1.0, 0.0, 0.0],
            &[0.0, 1.0, 0.0],
            &[1.0, 1.0, 0.0],
            &[-1.0, 2.0, 0.0],
        ));
        // Coplanar wedges side by side, sharing only p.
        assert!(!meet_beyond_corner(
            &p,
            &[1.0, 0.0, 0.0],
            &[0.0, 1.0, 0.0],
            &[-1.0, 0.0, 0.0],
            &[0.0, -1.0, 0.0],
        ));
        // The far edge of the second passes through the first.
        assert!(meet_beyond_corner(
            &p,
            &[2.0, 0.0, 0.0],
            &[0.0, 2.0, 0.0],
            &[1.0, 0.2, -1.0],
            &[0.2, 1.0, 1.0],
        ));
        // An edge at p lies in the first's plane, inside its wedge.
        assert!(meet_beyond_corner(
            &p,
            &[2.0, 0.0, 0.0],
            &[0.0, 2.0, 0.0],
            &[0.1, 0.1, 0.0],
            &[0.0, 0.0, 1.0],
        ));
    }

    #[test]
    fn shared_edge_cases() {
        let (p, q) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        assert!(!meet_beyond_edge(
            &p,
            &q,
            &[0.0, 1.0, 0.0],
            &[0.0, -1.0, 0.0]
        ));
        assert!(!meet_beyond_edge(
            &p,
            &q,
            &[0.0, 1.0, 0.0],
            &[0.0, 0.0, 1.0]
        ));
        assert!(meet_beyond_edge(&p, &q, &[0.0, 1.0, 0.0], &[0.5, 2.0, 0.0]));
    }

    /// The shortcuts of `orient` (one shared coordinate; at most two points along an axis)
    /// agree with the adaptive predicate, on points drawn from so few coordinate values that
    /// both shortcuts fire often.
    #[test]
    fn orient_shortcuts_agree_with_the_exact_predicate() {
        let values = [0.1, 1.0 / 3.0, 0.7, 2.5e3];
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut pick = || {
            xorshift(&mut state);
            values[(state >> 32) as usize % values.len()]
        };
        let (mut zeros, mut nonzeros) = (0, 0);
        for _ in 0..200_000 {
            let p: [P; 4] = std::array::from_fn(|_| [pick(), pick(), pick()]);
            let exact = sign(orient3d(c3(&p[0]), c3(&p[1]), c3(&p[2]), c3(&p[3])));
            assert_eq!(orient(&p[0], &p[1], &p[2], &p[3]), exact, "{p:?}");
            if exact == 0 {
                zeros += 1
            } else {
                nonzeros += 1
            }
        }
        assert!(zeros > 10_000 && nonzeros > 10_000, "{zeros} {nonzeros}");
    }

    /// The inlined first stage never contradicts the adaptive predicate, on nearly
    /// coplanar quadruples (a point a few ulps off a random plane) where it must defer
    /// often, and decides the plainly non-coplanar ones.
    #[test]
    fn the_filtered_stage_agrees_with_the_exact_predicate_or_defers() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut unit = || {
            xorshift(&mut state);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut deferred, mut decided) = (0, 0);
        for i in 0..200_000 {
            let p: [P; 3] = std::array::from_fn(|_| [unit(), unit(), unit()]);
            let (s, t) = (unit(), unit());
            let off = if i % 2 == 0 { 1e-15 } else { 0.3 } * unit();
            let d: P = std::array::from_fn(|k| {
                p[0][k] + s * (p[1][k] - p[0][k]) + t * (p[2][k] - p[0][k]) + off
            });
            let exact = sign(orient3d(c3(&p[0]), c3(&p[1]), c3(&p[2]), c3(&d)));
            match orient_filtered(&p[0], &p[1], &p[2], &d) {
                Some(f) => {
                    assert_eq!(f, exact, "{p:?} {d:?}");
                    decided += 1;
                }
                None => deferred += 1,
            }
            assert_eq!(orient(&p[0], &p[1], &p[2], &d), exact);
        }
        assert!(
            deferred > 10_000 && decided > 100_000,
            "{deferred} {decided}"
        );
    }

    /// The coplanar branch of `meet_beyond_corner` (angles at the shared corner) against
    /// the general one it replaced (segments against triangles, then edges in the other's
    /// plane), on lattice points of a tilted plane, where sides often meet in a ray.
    #[test]
    fn coplanar_corners_agree_with_the_general_test() {
        fn general(p: &P, a: &P, b: &P, c: &P, d: &P) -> bool {
            let (t, u) = ([*p, *a, *b], [*p, *c, *d]);
            if segment_meets_triangle(a, b, &u) || segment_meets_triangle(c, d, &t) {
                return true;
            }
            let enters = |x: &P, other: &[P; 3], q: &P, r: &P| {
                orient(&other[0], &other[1], &other[2], x) == 0
                    && Plane2::for_triangle(other).ray_in_wedge(p, q, r, x)
            };
            enters(a, &u, c, d) || enters(b, &u, c, d) || enters(c, &t, a, b) || enters(d, &t, a, b)
        }
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut int = || {
            xorshift(&mut state);
            (state >> 40) as i64 % 7 - 3
        };
        // The plane spanned by (1, 0, 2) and (0, 1, -3) through the origin.
        let at = |i: i64, j: i64| [i as f64, j as f64, (2 * i - 3 * j) as f64];
        let p = at(0, 0);
        let (mut meet, mut apart) = (0, 0);
        for _ in 0..50_000 {
            let q: [P; 4] = std::array::from_fn(|_| at(int(), int()));
            let area = |x: &P, y: &P| (x[0] * y[1] - x[1] * y[0]) != 0.0;
            // Triangles of a mesh, sharing the corner p only.
            let shared = q[..2].iter().any(|x| q[2..].contains(x));
            if !area(&q[0], &q[1]) || !area(&q[2], &q[3]) || q.contains(&p) || shared {
                continue;
            }
            let got = meet_beyond_corner(&p, &q[0], &q[1], &q[2], &q[3]);
            assert_eq!(got, general(&p, &q[0], &q[1], &q[2], &q[3]), "{q:?}");
            if got { meet += 1 } else { apart += 1 }
        }
        assert!(meet > 1000 && apart > 1000, "{meet} {apart}");
    }

    /// The coplanar branch of `triangles_meet` against the edge-by-edge test it replaced,
    /// on lattice triangles of a tilted plane (many touch at a vertex or along an edge).
    #[test]
    fn coplanar_triangles_agree_with_the_edge_test() {
        fn general(t: &[P; 3], u: &[P; 3]) -> bool {
            (0..3).any(|k| segment_meets_triangle(&t[k], &t[(k + 1) % 3], u))
                || (0..3).any(|k| segment_meets_triangle(&u[k], &u[(k + 1) % 3], t))
        }
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut int = || {
            xorshift(&mut state);
            (state >> 40) as i64 % 5 - 2
        };
        let at = |i: i64, j: i64| [i as f64, j as f64, (3 * i - 2 * j) as f64];
        let (mut meet, mut apart) = (0, 0);
        for _ in 0..50_000 {
            let q: [P; 6] = std::array::from_fn(|_| at(int(), int()));
            let (t, u) = ([q[0], q[1], q[2]], [q[3], q[4], q[5]]);
            let area = |x: &[P; 3]| {
                (x[1][0] - x[0][0]) * (x[2][1] - x[0][1])
                    != (x[1][1] - x[0][1]) * (x[2][0] - x[0][0])
            };
            if !area(&t) || !area(&u) || t.iter().any(|x| u.contains(x)) {
                continue;
            }
            let got = triangles_meet(&t, &u);
            assert_eq!(got, general(&t, &u), "{t:?} {u:?}");
            if got { meet += 1 } else { apart += 1 }
        }
        assert!(meet > 1000 && apart > 1000, "{meet} {apart}");
    }
}
