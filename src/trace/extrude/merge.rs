//! Boolean merge of interval lists along a line in the profile plane (the 2D version of
//! the 3D booleans): the entering/leaving sweep over (in A, in B), with regularized
//! semantics (zero-length pieces vanish, touching pieces merge, all events at one
//! parameter are applied before the result is read, so coincident boundaries resolve the
//! same way whatever the order of the children). Crossings carry a 2D outward normal; for
//! the subtracted operand of a difference it is negated. Knows nothing of files, the
//! language or rendering.
//!
//! Source: S. D. Roth, "Ray casting for modeling solids" (1982).

use glam::DVec2;
use smallvec::SmallVec;

/// A crossing of a line with a profile boundary: the line parameter and the outward 2D
/// normal (profile coordinates, not unit). A zero normal marks an end of the query domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cross2 {
    pub t: f64,
    pub n: DVec2,
}

impl Cross2 {
    pub fn domain(t: f64) -> Cross2 {
        Cross2 { t, n: DVec2::ZERO }
    }

    fn flipped(self) -> Cross2 {
        Cross2 {
            t: self.t,
            n: -self.n,
        }
    }
}

/// `[enter.t, exit.t]` inside the region; `enter.t < exit.t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Span2 {
    pub enter: Cross2,
    pub exit: Cross2,
}

/// Sorted, disjoint spans.
pub(crate) type Spans = SmallVec<[Span2; 4]>;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BoolOp {
    Union,
    Intersection,
    Difference,
}

impl BoolOp {
    fn inside(self, a: bool, b: bool) -> bool {
        match self {
            BoolOp::Union => a || b,
            BoolOp::Intersection => a && b,
            BoolOp::Difference => a && !b,
        }
    }
}

/// The event `i` of a span list (`2k` = enter of span k, `2k+1` = its exit).
fn event(s: &[Span2], i: usize) -> Option<(bool, Cross2)> {
    let sp = s.get(i / 2)?;
    Some(if i.is_multiple_of(2) {
        (true, sp.enter)
    } else {
        (false, sp.exit)
    })
}

/// `a op b` for sorted disjoint span lists.
pub(crate) fn combine(a: &[Span2], b: &[Span2], op: BoolOp) -> Spans {
    let mut out = Spans::new();
    let (mut ia, mut ib) = (0usize, 0usize);
    let (mut in_a, mut in_b) = (false, false);
    let mut cur = false;
    let mut start = Cross2::domain(f64::NEG_INFINITY);
    loop {
        let ta = event(a, ia).map_or(f64::INFINITY, |e| e.1.t);
        let tb = event(b, ib).map_or(f64::INFINITY, |e| e.1.t);
        if ta == f64::INFINITY && tb == f64::INFINITY {
            break;
        }
        let t = ta.min(tb);
        let (mut a_in, mut a_out, mut b_in, mut b_out) = (None, None, None, None);
        while let Some((enter, c)) = event(a, ia).filter(|e| e.1.t == t) {
            in_a = enter;
            *(if enter { &mut a_in } else { &mut a_out }) = Some(c);
            ia += 1;
        }
        while let Some((enter, c)) = event(b, ib).filter(|e| e.1.t == t) {
            in_b = enter;
            *(if enter { &mut b_in } else { &mut b_out }) = Some(c);
            ib += 1;
        }
        let new = op.inside(in_a, in_b);
        if new == cur {
            continue;
        }
        let any = a_in.or(a_out).or(b_in).or(b_out);
        let fallback = || any.unwrap_or(Cross2::domain(t));
        if new {
            start = match op {
                BoolOp::Union | BoolOp::Intersection => a_in.or(b_in),
                BoolOp::Difference => a_in.or(b_out.map(Cross2::flipped)),
            }
            .unwrap_or_else(fallback);
        } else {
            let end = match op {
                BoolOp::Union | BoolOp::Intersection => a_out.or(b_out),
                BoolOp::Difference => a_out.or(b_in.map(Cross2::flipped)),
            }
            .unwrap_or_else(fallback);
            if start.t < end.t {
                out.push(Span2 {
                    enter: start,
                    exit: end,
                });
            }
        }
        cur = new;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sp(a: f64, b: f64) -> Span2 {
        Span2 {
            enter: Cross2 {
                t: a,
                n: DVec2::new(-1.0, 0.0),
            },
            exit: Cross2 {
                t: b,
                n: DVec2::new(1.0, 0.0),
            },
        }
    }

    fn ts(s: &[Span2]) -> Vec<(f64, f64)> {
        s.iter().map(|s| (s.enter.t, s.exit.t)).collect()
    }

    #[test]
    fn union_merges_touching_and_overlapping() {
        let a = [sp(0.0, 1.0), sp(3.0, 4.0)];
        let b = [sp(1.0, 2.0), sp(3.5, 5.0)];
        assert_eq!(
            ts(&combine(&a, &b, BoolOp::Union)),
            vec![(0.0, 2.0), (3.0, 5.0)]
        );
        assert_eq!(
            ts(&combine(&b, &a, BoolOp::Union)),
            vec![(0.0, 2.0), (3.0, 5.0)]
        );
    }

    #[test]
    fn intersection_drops_touching() {
        let a = [sp(0.0, 1.0), sp(3.0, 4.0)];
        let b = [sp(1.0, 2.0), sp(3.5, 5.0)];
        assert_eq!(ts(&combine(&a, &b, BoolOp::Intersection)), vec![(3.5, 4.0)]);
    }

    #[test]
    fn difference_flips_normals_of_the_subtrahend() {
        let a = [sp(0.0, 4.0)];
        let b = [sp(1.0, 2.0), sp(3.0, 4.0)];
        let d = combine(&a, &b, BoolOp::Difference);
        assert_eq!(ts(&d), vec![(0.0, 1.0), (2.0, 3.0)]);
        assert_eq!(d[0].exit.n, DVec2::new(1.0, 0.0));
        assert_eq!(d[1].enter.n, DVec2::new(-1.0, 0.0));
        // b's enter normal (−1, 0) flipped: the exit of a − b at t = 1 faces +x.
        assert!(combine(&a, &a, BoolOp::Difference).is_empty());
    }
}
