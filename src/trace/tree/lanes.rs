//! Four `f64` lanes and their masks, for the packet kernels ([`super::packet`]).
//!
//! Every operation is a loop over the four lanes, small enough that LLVM turns it into one
//! vector instruction (256-bit inside a function compiled for AVX2, two 128-bit ones
//! otherwise). Written here rather than taken from a SIMD crate because those fix their
//! vector width when the crate is compiled (SSE2 for a portable x86-64 build), while these
//! loops take the width of the function they are inlined into, which lets one portable
//! binary run AVX2 kernels by runtime dispatch. IEEE operations only (no fused
//! multiply-add), so every lane computes exactly what the scalar code computes.

// Lane loops index several arrays in step: the indexed form is the one LLVM vectorizes.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

pub(crate) const LANES: usize = 4;

/// Four `f64`s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct F4(pub(crate) [f64; LANES]);

/// Four lane masks: all ones (true) or zero (false).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct M4([u64; LANES]);

#[inline(always)]
fn map2(a: F4, b: F4, f: impl Fn(f64, f64) -> f64) -> F4 {
    let mut r = [0.0; LANES];
    for k in 0..LANES {
        r[k] = f(a.0[k], b.0[k]);
    }
    F4(r)
}

#[inline(always)]
fn compare(a: F4, b: F4, f: impl Fn(f64, f64) -> bool) -> M4 {
    let mut r = [0; LANES];
    for k in 0..LANES {
        r[k] = if f(a.0[k], b.0[k]) { u64::MAX } else { 0 };
    }
    M4(r)
}

impl F4 {
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> F4 {
        F4([x; LANES])
    }

    #[inline(always)]
    pub(crate) fn sqrt(self) -> F4 {
        let mut r = self.0;
        for x in &mut r {
            *x = x.sqrt();
        }
        F4(r)
    }

    /// The magnitude of `self` with the sign of `sign`, lane by lane.
    #[inline(always)]
    pub(crate) fn copysign(self, sign: F4) -> F4 {
        map2(self, sign, f64::copysign)
    }

    #[inline(always)]
    pub(crate) fn lt(self, b: F4) -> M4 {
        compare(self, b, |x, y| x < y)
    }

    #[inline(always)]
    pub(crate) fn gt(self, b: F4) -> M4 {
        compare(self, b, |x, y| x > y)
    }

    #[inline(always)]
    pub(crate) fn eq(self, b: F4) -> M4 {
        compare(self, b, |x, y| x == y)
    }

    #[inline(always)]
    pub(crate) fn is_finite(self) -> M4 {
        compare(self, self, |x, _| x.is_finite())
    }

    #[inline(always)]
    pub(crate) fn is_nan(self) -> M4 {
        compare(self, self, |x, y| x != y)
    }

    /// `a` where `m` is set, else `b`.
    #[inline(always)]
    pub(crate) fn select(m: M4, a: F4, b: F4) -> F4 {
        let mut r = [0.0; LANES];
        for k in 0..LANES {
            r[k] = f64::from_bits((a.0[k].to_bits() & m.0[k]) | (b.0[k].to_bits() & !m.0[k]));
        }
        F4(r)
    }
}

impl M4 {
    #[inline(always)]
    pub(crate) fn get(self, k: usize) -> bool {
        self.0[k] != 0
    }

    #[inline(always)]
    pub(crate) fn any(self) -> bool {
        (self.0[0] | self.0[1] | self.0[2] | self.0[3]) != 0
    }

    #[inline(always)]
    pub(crate) fn from_bools(b: [bool; LANES]) -> M4 {
        M4(b.map(|x| if x { u64::MAX } else { 0 }))
    }
}

macro_rules! f4_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, b: F4) -> F4 {
                map2(self, b, |x, y| x $op y)
            }
        }
    };
}
f4_op!(Add, add, +);
f4_op!(Sub, sub, -);
f4_op!(Mul, mul, *);
f4_op!(Div, div, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(self.0.map(|x| -x))
    }
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, b: M4) -> M4 {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] &= b.0[k];
        }
        M4(r)
    }
}

impl BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, b: M4) -> M4 {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] |= b.0[k];
        }
        M4(r)
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        M4(self.0.map(|x| !x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_as_scalars_do_nan_and_signed_zero_included() {
        let a = F4([1.5, -0.0, f64::NAN, 3.0]);
        let b = F4([0.5, 0.0, 1.0, f64::INFINITY]);
        for k in 0..LANES {
            let (x, y) = (a.0[k], b.0[k]);
            assert_eq!((a + b).0[k].to_bits(), (x + y).to_bits());
            assert_eq!((a / b).0[k].to_bits(), (x / y).to_bits());
            assert_eq!(a.copysign(-b).0[k].to_bits(), x.copysign(-y).to_bits());
            assert_eq!(a.lt(b).get(k), x < y);
            assert_eq!(a.gt(b).get(k), x > y);
            assert_eq!(a.is_nan().get(k), x.is_nan());
            let m = a.gt(b);
            let (s, e) = (F4::select(m, a, b).0[k], if x > y { x } else { y });
            assert_eq!(s.to_bits(), e.to_bits());
        }
        assert!(!(a.eq(F4::splat(7.0))).any());
        assert!(M4::from_bools([false, false, true, false]).any());
        assert!(!(!M4::from_bools([true; LANES])).any());
    }
}
