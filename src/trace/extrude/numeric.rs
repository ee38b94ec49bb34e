//! One-dimensional root finding for the extrusion solvers: a cancellation-free quadratic,
//! all real roots of a polynomial of degree ≤ 4 in an interval (robust isolation by the
//! roots of the derivative, recursively: between consecutive critical points a polynomial
//! is monotone, so a sign change brackets exactly one root), and a safeguarded Newton
//! iteration on a bracket (Newton steps that leave the bracket, or stall, fall back to
//! bisection; it stops at a few ulps). Knows nothing of files, the language or rendering.
//!
//! Sources: root isolation between critical points (the derivative sequence), and the
//! safeguarded Newton of Press et al., Numerical Recipes (`rtsafe`).

use smallvec::SmallVec;

/// Real roots of `a s² + b s + c`, ascending (a double root once; a linear equation when
/// `a = 0`). Uses the stable form `q = −(b + sign(b)√Δ)/2`, roots `q/a` and `c/q`.
pub(crate) fn quadratic_roots(a: f64, b: f64, c: f64) -> SmallVec<[f64; 2]> {
    let mut out = SmallVec::new();
    if a == 0.0 {
        if b != 0.0 {
            out.push(-c / b);
        }
        return out;
    }
    let disc = b * b - 4.0 * a * c;
    if disc.is_nan() || disc < 0.0 {
        return out;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        // b = 0 and c = 0 (or Δ = 0 with b = 0): the double root 0.
        out.push(0.0);
        return out;
    }
    let (r0, r1) = (q / a, c / q);
    if r0.is_finite() {
        out.push(r0);
    }
    if r1.is_finite() && r1 != r0 {
        out.push(r1);
    }
    if out.len() == 2 && out[0] > out[1] {
        out.swap(0, 1);
    }
    out
}

/// The value of `Σ c[i] sⁱ` (Horner).
pub(crate) fn poly_eval(c: &[f64], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * s + k)
}

/// The value and derivative of `Σ c[i] sⁱ`.
pub(crate) fn poly_eval_d(c: &[f64], s: f64) -> (f64, f64) {
    let (mut p, mut d) = (0.0, 0.0);
    for &k in c.iter().rev() {
        d = d * s + p;
        p = p * s + k;
    }
    (p, d)
}

/// The real roots of `Σ c[i] sⁱ` (degree ≤ 4) in `[lo, hi]`, ascending, appended to `out`.
/// Roots of even multiplicity that do not change sign may be missed (a tangency: the
/// solvers classify by the inside test, so a touch changes nothing).
pub(crate) fn poly_roots(c: &[f64], lo: f64, hi: f64, out: &mut SmallVec<[f64; 4]>) {
    let Some(deg) = c.iter().rposition(|&k| k != 0.0) else {
        return;
    };
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return;
    }
    match deg {
        0 => {}
        1 | 2 => {
            let r = if deg == 1 {
                quadratic_roots(0.0, c[1], c[0])
            } else {
                quadratic_roots(c[2], c[1], c[0])
            };
            out.extend(r.into_iter().filter(|s| *s >= lo && *s <= hi));
        }
        _ => {
            assert!(deg <= 4, "poly_roots: degree {deg} > 4");
            let c = &c[..=deg];
            let mut dc = [0.0; 4];
            for i in 1..=deg {
                dc[i - 1] = c[i] * i as f64;
            }
            let mut crit: SmallVec<[f64; 4]> = SmallVec::new();
            poly_roots(&dc[..deg], lo, hi, &mut crit);
            let mut pts: SmallVec<[f64; 6]> = SmallVec::new();
            pts.push(lo);
            pts.extend(crit.into_iter().filter(|x| *x > lo && *x < hi));
            pts.push(hi);
            let first = out.len();
            let mut fa = poly_eval(c, lo);
            for w in pts.windows(2) {
                let (a, b) = (w[0], w[1]);
                let fb = poly_eval(c, b);
                if fa == 0.0 {
                    push_unique(out, first, a);
                } else if (fa < 0.0) != (fb < 0.0) && fb != 0.0 {
                    let r = refine_bracket(|s| poly_eval_d(c, s), a, b, fa);
                    push_unique(out, first, r);
                }
                fa = fb;
            }
            if fa == 0.0 {
                push_unique(out, first, hi);
            }
        }
    }
}

fn push_unique(out: &mut SmallVec<[f64; 4]>, first: usize, r: f64) {
    if out.len() == first || *out.last().unwrap() != r {
        out.push(r);
    }
}

/// The root of `f` (value, derivative) in the bracket `[a, b]` (either order) where
/// `f(a) = fa` and `f(b)` have opposite signs: safeguarded Newton, to a few ulps.
///
/// Newton's step is taken while it stays inside the bracket and at least halves the step
/// before it; otherwise the bracket is bisected (`rtsafe`, Press et al., *Numerical
/// Recipes*, 3rd ed., §9.4). Bisecting on a fixed schedule instead threw converging
/// iterates back to the middle of a bracket whose far end had not moved.
pub(crate) fn refine_bracket(f: impl Fn(f64) -> (f64, f64), a: f64, b: f64, fa: f64) -> f64 {
    let (mut a, mut b) = (a, b);
    let neg_a = fa < 0.0;
    let mut x = 0.5 * (a + b);
    let mut step_before = (b - a).abs();
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx == 0.0 || !fx.is_finite() {
            return x;
        }
        if (fx < 0.0) == neg_a {
            a = x;
        } else {
            b = x;
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let mut nx = x - fx / dfx;
        let slow = (2.0 * fx).abs() > (step_before * dfx).abs();
        if slow || !(nx > lo && nx < hi) {
            nx = 0.5 * (lo + hi);
        }
        step_before = (nx - x).abs();
        let tiny = 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) + f64::MIN_POSITIVE;
        if (nx - x).abs() <= tiny || hi - lo <= tiny {
            return nx;
        }
        x = nx;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_is_stable() {
        let r = quadratic_roots(1.0, -1e8, 1.0);
        assert_eq!(r.len(), 2);
        assert!((r[0] - 1e-8).abs() < 1e-22);
        assert!((r[1] - 1e8).abs() < 1e-6);
        assert_eq!(quadratic_roots(1.0, 0.0, 1.0).len(), 0);
        assert_eq!(quadratic_roots(0.0, 2.0, -1.0).as_slice(), &[0.5]);
        assert_eq!(quadratic_roots(1.0, -2.0, 1.0).as_slice(), &[1.0]);
    }

    #[test]
    fn quartic_roots_by_isolation() {
        // (s − 1)(s − 2)(s − 3)(s − 4) = s⁴ − 10s³ + 35s² − 50s + 24.
        let c = [24.0, -50.0, 35.0, -10.0, 1.0];
        let mut out = SmallVec::new();
        poly_roots(&c, -10.0, 10.0, &mut out);
        assert_eq!(out.len(), 4);
        for (r, e) in out.iter().zip([1.0, 2.0, 3.0, 4.0]) {
            assert!((r - e).abs() < 1e-13, "{r} vs {e}");
        }
        let mut out = SmallVec::new();
        poly_roots(&c, 1.5, 3.5, &mut out);
        assert_eq!(out.len(), 2);
        // Close roots 1 ± 1e-6 (times s² + 1): conditioning-limited to about
        // ulp·|p|/|p'| = 1e-16·8/4e-6 ≈ 2e-10.
        let e = 1e-6;
        let (p, q) = (-2.0, 1.0 - e * e); // s² − 2s + (1 − e²)
        let c = [q, p, 1.0 + q, p, 1.0];
        let mut out = SmallVec::new();
        poly_roots(&c, -5.0, 5.0, &mut out);
        assert_eq!(out.len(), 2, "{out:?}");
        assert!((out[0] - (1.0 - e)).abs() < 1e-9 && (out[1] - (1.0 + e)).abs() < 1e-9);
    }

    #[test]
    fn cubic_with_a_root_at_a_critical_point() {
        // s³ (triple root at 0) and s²(s − 1).
        let mut out = SmallVec::new();
        poly_roots(&[0.0, 0.0, 0.0, 1.0], -1.0, 1.0, &mut out);
        assert_eq!(out.as_slice(), &[0.0]);
        let mut out = SmallVec::new();
        poly_roots(&[0.0, 0.0, -1.0, 1.0], -1.0, 2.0, &mut out);
        assert_eq!(out.as_slice(), &[0.0, 1.0]);
    }
}
