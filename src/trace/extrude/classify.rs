//! Intervals of a ray from candidate crossings, by classifying the pieces between them.
//!
//! The curved-ray solvers (revolution, non-uniform scale, twist) find every parameter
//! where the ray meets the surface of some boundary element; not every such point is on
//! the solid's boundary (an element may be cut away by a boolean, by the wedge of a
//! partial revolution, or touched tangentially). The candidates are sorted, candidates
//! closer than `eps` are one breakpoint, and every piece between consecutive breakpoints
//! is classified by the exact inside test at its midpoint; maximal runs of inside pieces
//! are the intervals, their ends the candidates that bound them. This is robust at
//! vertices, tangencies and coincident surfaces (the state is never toggled, only read),
//! at the cost of one inside test per piece. Knows nothing of files, the language or
//! rendering.
//!
//! Source: membership classification along a ray, as in S. D. Roth, "Ray casting for
//! modeling solids" (1982).

use std::cmp::Ordering;

use glam::DVec3;
use smallvec::SmallVec;

/// A parameter where the ray meets boundary element `elem` (or a domain end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cand {
    pub t: f64,
    pub elem: u32,
}

/// The element id of the start of the query domain.
pub(crate) const DOMAIN_LO: u32 = u32::MAX - 1;
/// The element id of the end of the query domain.
pub(crate) const DOMAIN_HI: u32 = u32::MAX;

pub(crate) type Cands = SmallVec<[Cand; 16]>;

/// Calls `emit(enter, exit)` for each interval of `[t0, t1]` where `inside` holds, in
/// order. `cands` is sorted in place; those outside `(t0, t1)` are ignored.
pub(crate) fn classify(
    cands: &mut Cands,
    t0: f64,
    t1: f64,
    eps: f64,
    inside: impl Fn(f64) -> bool,
    mut emit: impl FnMut(Cand, Cand),
) {
    if t0.partial_cmp(&t1) != Some(Ordering::Less) {
        return;
    }
    cands.retain(|c| c.t > t0 && c.t < t1);
    cands.sort_unstable_by(|a, b| a.t.total_cmp(&b.t).then(a.elem.cmp(&b.elem)));
    let mut breaks: Cands = SmallVec::new();
    breaks.push(Cand {
        t: t0,
        elem: DOMAIN_LO,
    });
    for &c in cands.iter() {
        if c.t - breaks.last().unwrap().t > eps {
            breaks.push(c);
        }
    }
    let hi = Cand {
        t: t1,
        elem: DOMAIN_HI,
    };
    if breaks.len() > 1 && t1 - breaks.last().unwrap().t <= eps {
        breaks.pop();
    }
    breaks.push(hi);
    let mut start: Option<Cand> = None;
    for w in breaks.windows(2) {
        let inn = inside(0.5 * (w[0].t + w[1].t));
        match (inn, start) {
            (true, None) => start = Some(w[0]),
            (false, Some(s)) => {
                emit(s, w[0]);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        emit(s, hi);
    }
}

/// `n` turned to face against the ray at an entry (`n·dir ≤ 0`) and along it at an exit.
pub(crate) fn oriented(n: DVec3, dir: DVec3, enter: bool) -> DVec3 {
    let along = n.dot(dir);
    if (enter && along > 0.0) || (!enter && along < 0.0) {
        -n
    } else {
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_of_inside_pieces() {
        let mut c: Cands = [3.0, 1.0, 2.0, 2.0 + 1e-15, 5.0]
            .iter()
            .enumerate()
            .map(|(i, &t)| Cand { t, elem: i as u32 })
            .collect();
        let mut got = Vec::new();
        // Inside on (1, 3) and (5, 6].
        classify(
            &mut c,
            0.0,
            6.0,
            1e-12,
            |t| (1.0..3.0).contains(&t) || t > 5.0,
            |a, b| got.push((a.t, a.elem, b.t, b.elem)),
        );
        assert_eq!(got, vec![(1.0, 1, 3.0, 0), (5.0, 4, 6.0, DOMAIN_HI)]);
    }
}
