//! Vertices whose fan is proven free of self-intersections, so that the pair test can skip
//! every pair of triangles that shares that vertex (64.6 of the 66.3 million candidate
//! pairs of the ten-million-triangle sphere grid share one or two vertices).
//!
//! The proof, per vertex `p` with incident triangles `(p, aᵢ, bᵢ)` (rotated so that `p`
//! comes first): project along a coordinate axis (dropping a coordinate is exact), and
//! require, with exact predicates,
//! 1. every projected wedge `(p, aᵢ, bᵢ)` strictly of one orientation (flipped to
//!    counter-clockwise when all are clockwise): each covers an angle in `(0, π)`;
//! 2. the wedges chain into cycles: every `aᵢ` is exactly one `bⱼ` and the `aᵢ` are
//!    distinct, as are the `bᵢ` (the fan of a closed, consistently oriented manifold);
//! 3. exactly one wedge holds the direction `+u` of the projection plane, with the
//!    half-open rule `[aᵢ, bᵢ)`: signs of coordinate differences, exact.
//!
//! Cycles of counter-clockwise wedges cover every direction the same number of times, their
//! total winding number, which 3. counts: so there is one cycle and it winds once, and the
//! projected wedges tile the plane around `p` without overlap. Two triangles of the fan
//! that share only `p` lie in wedges that meet only at `p`; each projects one-to-one (it
//! has positive projected area), so in space, too, they share `p` and nothing else. Two
//! that share an edge `pq` lie in neighbouring wedges, on either side of the line through
//! the projected `p` and `q`, so they share that edge and nothing else: no flat fold.
//! Where any condition fails (a degenerate or folded triangle, a pinched or open fan, a
//! fan too steep for every axis) nothing is skipped and the exact pair tests decide.
//! Knows nothing of files, of the mesher or of the solid the mesh came from.

use glam::DVec3;
use rayon::prelude::*;

use super::topology::CornersByVertex;

/// Fans with more triangles than this are left to the pair tests (a fixed stack buffer;
/// a regular mesh has about six per vertex).
const MAX_FAN: usize = 32;

/// `proven[v]`: every two triangles of `usable` that share vertex `v` meet only at `v` and
/// at the edge they share, if any.
/// `usable` are over welded vertex ids (indices into `positions`), `None` for triangles
/// left out of the checks (invalid, or repeating a vertex), and `by_vertex` their corners.
pub(super) fn proven_vertices(
    usable: &[Option<[u32; 3]>],
    by_vertex: &CornersByVertex,
    positions: &[[f64; 3]],
) -> Vec<bool> {
    (0..positions.len())
        .into_par_iter()
        .with_min_len(4096)
        .map(|v| {
            v < by_vertex.vertices() && fan_is_proven(v as u32, by_vertex.at(v), usable, positions)
        })
        .collect()
}

/// The proof of the module docs for vertex `p` and its corners `fan` (`3·triangle + k`).
fn fan_is_proven(p: u32, fan: &[u32], usable: &[Option<[u32; 3]>], positions: &[[f64; 3]]) -> bool {
    let k = fan.len();
    if !(3..=MAX_FAN).contains(&k) {
        return false;
    }
    let mut wedges = [(0u32, 0u32); MAX_FAN];
    let mut normal = DVec3::ZERO;
    let at = |v: u32| DVec3::from_array(positions[v as usize]);
    let pp = at(p);
    for (w, &c) in wedges.iter_mut().zip(fan) {
        let (tri, i) = ((c / 3) as usize, (c % 3) as usize);
        let t = usable[tri].expect("corners come from usable triangles");
        // Distinct corners (usable triangles): the wedge runs from `a` to `b` around `p`.
        let (a, b) = (t[(i + 1) % 3], t[(i + 2) % 3]);
        *w = (a, b);
        normal += (at(a) - pp).cross(at(b) - pp);
    }
    let wedges = &mut wedges[..k];
    if !chains_into_cycles(wedges) {
        return false;
    }
    // The axis the fan faces most: a choice only, every test below is exact.
    let axis = normal.abs().max_position();
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let flat = |x: u32| {
        let q = &positions[x as usize];
        robust::Coord { x: q[u], y: q[v] }
    };
    let origin = flat(p);
    let mut orientation = 0.0;
    for &(a, b) in wedges.iter() {
        let o = robust::orient2d(origin, flat(a), flat(b));
        if o == 0.0 || (orientation != 0.0 && (o > 0.0) != (orientation > 0.0)) {
            return false;
        }
        orientation = o;
    }
    // Counter-clockwise from `a` to `b`; the wedge [a, b) holds +u when a is on or below
    // the u axis and b strictly above (each wedge is narrower than π).
    let holds_u = |a: u32, b: u32| flat(a).y <= origin.y && flat(b).y > origin.y;
    let windings = wedges
        .iter()
        .filter(|&&(a, b)| {
            if orientation > 0.0 {
                holds_u(a, b)
            } else {
                holds_u(b, a)
            }
        })
        .count();
    windings == 1
}

/// True if the wedges' starts are distinct, their ends are distinct, and the two sets are
/// the same (then following start → end visits every wedge in cycles).
fn chains_into_cycles(wedges: &[(u32, u32)]) -> bool {
    let mut starts = [0u32; MAX_FAN];
    let mut ends = [0u32; MAX_FAN];
    for (k, &(a, b)) in wedges.iter().enumerate() {
        starts[k] = a;
        ends[k] = b;
    }
    let (starts, ends) = (&mut starts[..wedges.len()], &mut ends[..wedges.len()]);
    starts.sort_unstable();
    ends.sort_unstable();
    starts.windows(2).all(|w| w[0] < w[1]) && starts == ends
}

#[cfg(test)]
mod tests {
    use super::super::intersect::{meet_beyond_corner, meet_beyond_edge};
    use super::*;

    /// Whether vertex 0 (the fan's centre) is proven, through the same incidence as
    /// `validate`.
    fn proven_at_centre(tris: &[Option<[u32; 3]>], positions: &[[f64; 3]]) -> bool {
        let usable = super::super::topology::usable(tris);
        let by_vertex = CornersByVertex::new(&usable);
        proven_vertices(&usable, &by_vertex, positions)[0]
    }

    /// A fan around vertex 0 at the origin: ring vertices 1..=n at the given points,
    /// triangles (0, i, i+1) cyclically.
    fn fan(ring: &[[f64; 3]]) -> (Vec<Option<[u32; 3]>>, Vec<[f64; 3]>) {
        let n = ring.len() as u32;
        let mut positions = vec![[0.0; 3]];
        positions.extend_from_slice(ring);
        let tris = (0..n).map(|i| Some([0, i + 1, (i + 1) % n + 1])).collect();
        (tris, positions)
    }

    fn ring(n: usize, lift: impl Fn(usize, f64) -> f64) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [a.cos(), a.sin(), lift(i, a)]
            })
            .collect()
    }

    #[test]
    fn a_flat_or_gently_curved_fan_is_proven_either_way_round() {
        for lift in [0.0, -0.3, 0.4] {
            let (tris, positions) = fan(&ring(7, |i, _| lift * (1.0 + 0.1 * i as f64)));
            assert!(proven_at_centre(&tris, &positions), "lift {lift}");
            let flipped: Vec<_> = tris.iter().map(|t| t.map(|[a, b, c]| [a, c, b])).collect();
            assert!(
                proven_at_centre(&flipped, &positions),
                "lift {lift}, flipped"
            );
        }
    }

    #[test]
    fn a_fan_that_winds_twice_is_not_proven() {
        // Ten ring points going round twice (every step 144°): each wedge is positive, the
        // fan chains into one cycle, but it winds twice and its triangles overlap.
        let n = 5;
        let ring: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let a = 2.0 * std::f64::consts::TAU * i as f64 / n as f64;
                [a.cos(), a.sin(), 0.01 * i as f64]
            })
            .collect();
        let (tris, positions) = fan(&ring);
        assert!(!proven_at_centre(&tris, &positions));
        let pairs = pairs_meeting_beyond_shared(&tris, &positions, 0);
        assert!(pairs > 0, "the doubly wound fan does intersect");
    }

    #[test]
    fn pinched_open_and_folded_fans_are_not_proven() {
        // Two fans at one vertex (two cones touching at their tips).
        let (mut tris, mut positions) = fan(&ring(6, |_, _| 0.5));
        let up = ring(6, |_, _| -0.5);
        positions.extend_from_slice(&up);
        tris.extend((0..6u32).map(|i| Some([0, (i + 1) % 6 + 7, i + 7])));
        assert!(!proven_at_centre(&tris, &positions), "pinched");
        // An open fan (a boundary vertex).
        let (mut tris, positions) = fan(&ring(6, |_, _| 0.0));
        tris.pop();
        assert!(!proven_at_centre(&tris, &positions), "open");
        // A wedge folded over its neighbours: a ring point pulled across the centre.
        let mut r = ring(8, |_, _| 0.0);
        r[3] = [-0.2, -0.9, 0.05];
        let (tris, positions) = fan(&r);
        assert!(!proven_at_centre(&tris, &positions), "folded");
    }

    /// Pairs of the fan's triangles that meet beyond the vertex or edge they share, by the
    /// exact tests the proof stands in for.
    fn pairs_meeting_beyond_shared(
        tris: &[Option<[u32; 3]>],
        positions: &[[f64; 3]],
        p: u32,
    ) -> usize {
        let at = |v: u32| positions[v as usize];
        let rotated: Vec<(u32, u32)> = tris
            .iter()
            .flatten()
            .filter_map(|t| {
                let i = t.iter().position(|&v| v == p)?;
                Some((t[(i + 1) % 3], t[(i + 2) % 3]))
            })
            .collect();
        let mut meeting = 0;
        for (x, &(a, b)) in rotated.iter().enumerate() {
            for &(c, d) in &rotated[x + 1..] {
                let meets = match (b == c, a == d) {
                    (true, true) => true,
                    (true, false) => meet_beyond_edge(&at(p), &at(b), &at(a), &at(d)),
                    (false, true) => meet_beyond_edge(&at(p), &at(a), &at(b), &at(c)),
                    _ if [a, b].iter().any(|v| *v == c || *v == d) => true,
                    _ => meet_beyond_corner(&at(p), &at(a), &at(b), &at(c), &at(d)),
                };
                meeting += usize::from(meets);
            }
        }
        meeting
    }

    /// Random fans, gentle to wild (ring points jittered in angle, radius and height, some
    /// pushed across the centre): wherever the proof holds, the exact pair test finds no
    /// pair meeting beyond the vertex; and it holds on most gentle fans.
    #[test]
    fn the_proof_never_holds_where_the_exact_test_finds_a_meeting_pair() {
        let mut rng = crate::trace::test_rng::Rng(0x9e37_79b9_7f4a_7c15);
        let mut next = || rng.f64();
        let (mut proven, mut gentle_proven, mut meeting) = (0, 0, 0);
        for case in 0..4000 {
            let wild = case % 2 == 1;
            let n = 3 + (next() * 9.0) as usize;
            let spread = if wild { 2.5 } else { 0.3 };
            let mut r: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * (i as f64 + spread * (next() - 0.5)) / n as f64;
                    let rad = 0.2 + next();
                    [rad * a.cos(), rad * a.sin(), spread * (next() - 0.5)]
                })
                .collect();
            if wild && next() < 0.3 {
                let k = (next() * n as f64) as usize % n;
                r[k] = [-r[k][0] * 0.5, -r[k][1] * 0.5, r[k][2]];
            }
            let (tris, positions) = fan(&r);
            let ok = proven_at_centre(&tris, &positions);
            let meets = pairs_meeting_beyond_shared(&tris, &positions, 0);
            meeting += usize::from(meets > 0);
            if ok {
                assert_eq!(meets, 0, "case {case}: proven, yet a pair meets: {r:?}");
                proven += 1;
                gentle_proven += usize::from(!wild);
            }
        }
        assert!(
            gentle_proven > 1600,
            "gentle fans proven: {gentle_proven} of 2000"
        );
        assert!(
            meeting > 100,
            "the wild fans should include meeting pairs: {meeting}"
        );
        assert!(proven < 4000);
    }
}
