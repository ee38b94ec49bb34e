//! Number formatting exactly as OpenSCAD 2021.01 prints numbers.
//!
//! Two formatters, because OpenSCAD has two:
//! - [`echo`]: what `echo()` and `str()` print (OpenSCAD's `Value.cc`: double-conversion
//!   `ToPrecision(6)` with `UNIQUE_ZERO | EMIT_POSITIVE_EXPONENT_SIGN`, at most 5 leading
//!   zeros, then trailing zeros trimmed): `0.00001`, `123456`, `1.23457e+6`, `1e-6`, `0`
//!   for `-0`, `inf`, `-inf`, `nan`. Ties round away from zero (`1234565` → `1.23457e+6`).
//! - [`csg`]: what the `.csg` dump prints for primitive parameters (C++ `std::ostream <<
//!   double` at precision 6, i.e. glibc `%g`): `1e+06`, `1e-05`, `-0`, `0.707107`,
//!   `-nan` for a NaN whose sign bit is set. Ties round to even (`123456.5` → `123456`).
//!
//! Both are correctly rounded from the exact binary value (built on Rust's `{:e}`, which
//! is). This module knows nothing of the language: it formats one `f64`.

/// How a decimal tie (exactly half-way) rounds.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Tie {
    /// double-conversion's bignum rounding: half rounds up in magnitude.
    AwayFromZero,
    /// glibc `printf`: half rounds to the even digit.
    ToEven,
}

/// The significant digits (`prec` of them, as ASCII) and the decimal exponent of
/// `|x|` rounded to `prec` significant digits. `x` must be finite and non-zero.
fn round_sig(x: f64, prec: usize, tie: Tie) -> (Vec<u8>, i32) {
    let x = x.abs();
    if tie == Tie::AwayFromZero {
        // Rust rounds ties to even. A tie shows as a trailing `5` one digit further;
        // confirm it on the exact expansion (a double has at most 767 significant digits).
        let (longer, _) = parse_sci(&format!("{:.*e}", prec, x));
        if longer.last() == Some(&b'5') {
            let (exact, exp) = parse_sci(&format!("{x:.800e}"));
            if exact[prec] == b'5' && exact[prec + 1..].iter().all(|&d| d == b'0') {
                let mut digits = exact[..prec].to_vec();
                let mut exp = exp;
                if increment(&mut digits) {
                    exp += 1;
                }
                return (digits, exp);
            }
        }
    }
    parse_sci(&format!("{:.*e}", prec - 1, x))
}

/// Adds one unit in the last place; returns true if it carried out (999 → 100, exp + 1).
fn increment(digits: &mut [u8]) -> bool {
    for d in digits.iter_mut().rev() {
        if *d == b'9' {
            *d = b'0';
        } else {
            *d += 1;
            return false;
        }
    }
    digits[0] = b'1';
    true
}

/// Splits Rust's `d.ddde±x` into its digits and exponent.
fn parse_sci(s: &str) -> (Vec<u8>, i32) {
    let (mantissa, exp) = s.split_once('e').expect("`{:e}` output has an exponent");
    let digits = mantissa.bytes().filter(u8::is_ascii_digit).collect();
    (digits, exp.parse().expect("`{:e}` exponent is an integer"))
}

/// Trailing zeros of the fraction removed (and the point, if nothing is left after it).
fn trim_fraction(digits: &[u8]) -> &[u8] {
    let end = digits.iter().rposition(|&d| d != b'0').map_or(0, |i| i + 1);
    &digits[..end]
}

/// `digits` (all significant) with the decimal exponent `exp`, in fixed notation, with
/// trailing fractional zeros trimmed.
fn fixed(out: &mut String, digits: &[u8], exp: i32) {
    if exp >= 0 {
        let int_len = exp as usize + 1;
        for i in 0..int_len {
            out.push(*digits.get(i).unwrap_or(&b'0') as char);
        }
        let frac = trim_fraction(digits.get(int_len..).unwrap_or(&[]));
        if !frac.is_empty() {
            out.push('.');
            out.extend(frac.iter().map(|&d| d as char));
        }
    } else {
        out.push_str("0.");
        for _ in 0..(-exp - 1) {
            out.push('0');
        }
        out.extend(trim_fraction(digits).iter().map(|&d| d as char));
    }
}

/// `d.ddd` (trailing zeros trimmed) then `e`, the exponent's sign and at least
/// `min_exp_digits` exponent digits.
fn exponential(out: &mut String, digits: &[u8], exp: i32, min_exp_digits: usize) {
    out.push(digits[0] as char);
    let frac = trim_fraction(&digits[1..]);
    if !frac.is_empty() {
        out.push('.');
        out.extend(frac.iter().map(|&d| d as char));
    }
    out.push('e');
    out.push(if exp < 0 { '-' } else { '+' });
    out.push_str(&format!("{:0w$}", exp.unsigned_abs(), w = min_exp_digits));
}

/// A number as `echo()` and `str()` print it (6 significant digits; fixed notation for
/// decimal exponents −5..=5, else `1e+6` style; `-0` prints `0`).
pub fn echo(x: f64) -> String {
    if x.is_nan() {
        return "nan".to_string();
    }
    if x.is_infinite() {
        return if x < 0.0 { "-inf" } else { "inf" }.to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let (digits, exp) = round_sig(x, 6, Tie::AwayFromZero);
    let mut out = String::with_capacity(16);
    if x < 0.0 {
        out.push('-');
    }
    if (-5..=5).contains(&exp) {
        fixed(&mut out, &digits, exp);
    } else {
        exponential(&mut out, &digits, exp, 1);
    }
    out
}

/// A number as the `.csg` dump prints primitive parameters (C++ `ostream << double`,
/// precision 6: glibc `%g`). Keeps `-0`; NaN prints `nan` or, sign bit set, `-nan`.
pub fn csg(x: f64) -> String {
    if x.is_nan() {
        return if x.is_sign_negative() { "-nan" } else { "nan" }.to_string();
    }
    if x.is_infinite() {
        return if x < 0.0 { "-inf" } else { "inf" }.to_string();
    }
    if x == 0.0 {
        return if x.is_sign_negative() { "-0" } else { "0" }.to_string();
    }
    let (digits, exp) = round_sig(x, 6, Tie::ToEven);
    let mut out = String::with_capacity(16);
    if x < 0.0 {
        out.push('-');
    }
    if (-4..6).contains(&exp) {
        fixed(&mut out, &digits, exp);
    } else {
        exponential(&mut out, &digits, exp, 2);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each pair was printed by `openscad` 2021.01 (`echo(...)`).
    #[test]
    fn echo_matches_openscad() {
        let cases: &[(f64, &str)] = &[
            (1e-5, "0.00001"),
            (123456.0, "123456"),
            (1234567.0, "1.23457e+6"),
            (1e6, "1e+6"),
            (1.1e-6, "1.1e-6"),
            (-0.0, "0"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "nan"),
            (-f64::NAN, "nan"),
            (0.1 + 0.2, "0.3"),
            (1.0 / 3.0, "0.333333"),
            (1e100, "1e+100"),
            (1e-100, "1e-100"),
            (999999.5, "1e+6"),
            (9999995.0, "1e+7"),
            (0.000012345678, "0.0000123457"),
            (100000.0, "100000"),
            (999999.0, "999999"),
            (150000.0, "150000"),
            (123456.7, "123457"),
            (0.0001, "0.0001"),
            (1e-6, "1e-6"),
            (99999.95, "99999.9"),
            (999999.4, "999999"),
            (1e21, "1e+21"),
            (1e22, "1e+22"),
            (5e-324, "4.94066e-324"),
            (f64::MAX, "1.79769e+308"),
            (-1.5, "-1.5"),
            (2.5e-5, "0.000025"),
            (1.2345678901234567e19, "1.23457e+19"),
            (-3.25e10, "-3.25e+10"),
            (0.5, "0.5"),
            (3.0, "3"),
            (1.5e-7, "1.5e-7"),
            (1.1e6, "1.1e+6"),
            (6e10, "6e+10"),
            (0.000011, "0.000011"),
            (160000.0, "160000"),
            (20210100.0, "2.02101e+7"),
            // Ties round away from zero (double-conversion), unlike Rust and glibc.
            (1000005.0, "1.00001e+6"),
            (1000015.0, "1.00002e+6"),
            (1000025.0, "1.00003e+6"),
            (1234565.0, "1.23457e+6"),
            (1234575.0, "1.23458e+6"),
            (12345650.0, "1.23457e+7"),
            (100000.5, "100001"),
            (100001.5, "100002"),
            (99999.75, "99999.8"),
            (99999.25, "99999.3"),
            (1.5e-5, "0.000015"),
            (123456.5, "123457"),
            (123457.5, "123458"),
            (-123456.5, "-123457"),
        ];
        for &(x, want) in cases {
            assert_eq!(echo(x), want, "echo({x:e})");
        }
    }

    /// Each pair was printed by `openscad` 2021.01 in a `.csg` dump (`cube(size = ...)`).
    #[test]
    fn csg_matches_openscad() {
        let cases: &[(f64, &str)] = &[
            (1e6, "1e+06"),
            (999999.5, "1e+06"),
            (0.0001, "0.0001"),
            (123456.5, "123456"),
            (123457.5, "123458"),
            (1e-300, "1e-300"),
            (-0.0, "-0"),
            (0.0, "0"),
            (0.000012345, "1.2345e-05"),
            (1e-5, "1e-05"),
            (0.00009999995, "0.0001"),
            (99999.95, "99999.9"),
            (123456789.0, "1.23457e+08"),
            (1.5e300, "1.5e+300"),
            (2.71051e-14, "2.71051e-14"),
            (1e100, "1e+100"),
            (5e-324, "4.94066e-324"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "nan"),
            (-f64::NAN, "-nan"),
            (std::f64::consts::FRAC_1_SQRT_2, "0.707107"),
            (1.0, "1"),
            (1.5, "1.5"),
            (100000.0, "100000"),
            (-2.5, "-2.5"),
            (1.0 / 3.0, "0.333333"),
        ];
        for &(x, want) in cases {
            assert_eq!(csg(x), want, "csg({x:e})");
        }
    }

    #[test]
    fn increment_carries() {
        let mut d = b"999".to_vec();
        assert!(increment(&mut d));
        assert_eq!(&d, b"100");
        let mut d = b"129".to_vec();
        assert!(!increment(&mut d));
        assert_eq!(&d, b"130");
    }

    /// Echo output parses back to a value within 6-digit rounding, over many magnitudes.
    #[test]
    fn echo_round_trips_to_six_digits() {
        let mut x = 1.234567891e-12_f64;
        while x < 1e15 {
            for v in [x, -x, x * 7.77] {
                let s = echo(v);
                let back: f64 = s.parse().expect("echo output parses");
                assert!(((back - v) / v).abs() <= 5e-6, "{v:e} -> {s}");
                assert!(!s.contains("e+0") && !s.contains("e-0"), "{s}");
            }
            x *= 3.3;
        }
    }
}
