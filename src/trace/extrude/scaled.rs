//! Candidate crossings of a `linear_extrude` with a per-axis scale and no twist, exactly.
//!
//! Without twist `Q = (x/kx, y/ky)` with `x, y, kx, ky` linear along the ray. A profile
//! segment with unit normal `n` and offset `c` sweeps the quadric
//! `nx·x·ky + ny·y·kx − c·kx·ky = 0` (a quadratic in the ray parameter; the root counts
//! if its profile point lies on the segment), a circle leaf `|A·Q + b|² = r²` sweeps
//! `|A·(x·ky, y·kx) + b·kx·ky|² − r²·(kx·ky)² = 0` (a quartic), both multiplied through by
//! `kx·ky > 0`. Quartic roots are polished by Newton steps on the unsquared circle
//! function. Knows nothing of files, the language or rendering.
//!
//! Source: the implicit form of the swept surface, multiplied out (this crate).

use smallvec::SmallVec;

use super::classify::{Cand, Cands};
use super::numeric::poly_roots;
use super::profile::{Element, PreparedProfile};
use super::sweep::RayMap;

/// A polynomial in `s`, ascending coefficients.
type Poly = [f64; 5];

fn lin(a: f64, b: f64) -> Poly {
    [a, b, 0.0, 0.0, 0.0]
}

fn mul(p: &Poly, q: &Poly) -> Poly {
    let mut r = [0.0; 5];
    for i in 0..5 {
        for j in 0..5 - i {
            r[i + j] += p[i] * q[j];
        }
    }
    r
}

fn add(p: &Poly, q: &Poly, a: f64, b: f64) -> Poly {
    std::array::from_fn(|i| a * p[i] + b * q[i])
}

/// Segment parameter slack: roots whose profile point is this far (relative) beyond an
/// end of the segment still count (the classification discards them if they are not on
/// the boundary).
const END_SLACK: f64 = 1e-9;

/// Appends the candidates of every element in `[s0, s1]` (`map.th1 = map.th0 = 0`).
pub(crate) fn candidates(prof: &PreparedProfile, map: &RayMap, s0: f64, s1: f64, out: &mut Cands) {
    let x = lin(map.x0.x, map.dx.x);
    let y = lin(map.x0.y, map.dx.y);
    let kx = lin(map.k0.x, map.k1.x);
    let ky = lin(map.k0.y, map.k1.y);
    let xky = mul(&x, &ky);
    let ykx = mul(&y, &kx);
    let kk = mul(&kx, &ky);
    let mut roots: SmallVec<[f64; 4]> = SmallVec::new();
    for (i, e) in prof.elements.iter().enumerate() {
        roots.clear();
        match e {
            Element::Segment(seg) => {
                let c = seg.n.dot(seg.p0);
                let g = add(&add(&xky, &ykx, seg.n.x, seg.n.y), &kk, 1.0, -c);
                poly_roots(&g, s0, s1, &mut roots);
                let ev = seg.p1 - seg.p0;
                let l2 = ev.length_squared();
                roots.retain(|s| {
                    let u = (map.q(*s).0 - seg.p0).dot(ev) / l2;
                    (-END_SLACK..=1.0 + END_SLACK).contains(&u)
                });
            }
            Element::Conic(cn) => {
                let a = cn.l.matrix2;
                let b = cn.l.translation;
                let v0 = add(&add(&xky, &ykx, a.x_axis.x, a.y_axis.x), &kk, 1.0, b.x);
                let v1 = add(&add(&xky, &ykx, a.x_axis.y, a.y_axis.y), &kk, 1.0, b.y);
                let g = add(
                    &add(&mul(&v0, &v0), &mul(&v1, &v1), 1.0, 1.0),
                    &mul(&kk, &kk),
                    1.0,
                    -cn.r * cn.r,
                );
                poly_roots(&g, s0, s1, &mut roots);
                for r in roots.iter_mut() {
                    *r = polish(
                        |s| {
                            let (q, q1) = map.q(s);
                            (cn.value(q), cn.gradient(q).dot(q1))
                        },
                        *r,
                        s0,
                        s1,
                    );
                }
            }
        }
        out.extend(roots.iter().map(|&t| Cand { t, elem: i as u32 }));
    }
}

/// A few Newton steps from `s` on `f` (value, derivative), kept only while they reduce
/// `|f|` and stay in `[lo, hi]`.
pub(crate) fn polish(f: impl Fn(f64) -> (f64, f64), s: f64, lo: f64, hi: f64) -> f64 {
    let mut s = s;
    let (mut fs, mut ds) = f(s);
    for _ in 0..3 {
        if fs == 0.0 || ds == 0.0 || !ds.is_finite() {
            break;
        }
        let n = s - fs / ds;
        if !(n >= lo && n <= hi) {
            break;
        }
        let (fn_, dn) = f(n);
        if fn_.abs().partial_cmp(&fs.abs()) != Some(std::cmp::Ordering::Less) {
            break;
        }
        (s, fs, ds) = (n, fn_, dn);
    }
    s
}
