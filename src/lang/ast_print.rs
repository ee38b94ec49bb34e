//! Printing expressions exactly as OpenSCAD 2021.01 reprints them (function values in
//! `echo`, the condition in "Assertion '…' failed"): binary operations and `?:` in
//! parentheses with spaces (`(x * x)`), prefix operators glued to their operand (`-x`,
//! `!x`), calls whose callee is not a name with the callee in parentheses (`(f(1))(2)`),
//! ranges as `[0 : 1 : 2]`, strings re-escaped (`\\ \" \n \t \r` only), numbers as `echo`
//! prints them, and list comprehensions with their bodies parenthesized the way
//! OpenSCAD's `print` methods do (`for(i = x) (i)`, `each (x)`, `if(c) (a) else (b)`; a
//! `for` with several variables prints as nested loops).
//!
//! OpenSCAD's printing is lossy in a few places (`(-x)[0]` prints `-x[0]`), and so is this.
//! This module knows only the syntax tree, nothing of values or evaluation.

use super::ast::{Argument, Expr, ExprKind, FunctionLit, Parameter, UnaryOp};
use crate::lang::ast::BinaryOp;
use std::fmt::{self, Write as _};

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ExprKind::*;
        match &self.kind {
            Undef => f.write_str("undef"),
            Bool(b) => f.write_str(if *b { "true" } else { "false" }),
            Number(n) => write_number(f, *n),
            Str(s) => write_string(f, s),
            Var(name) => f.write_str(name),
            Range { begin, step, end } => match step {
                Some(step) => write!(f, "[{begin} : {step} : {end}]"),
                None => write!(f, "[{begin} : {end}]"),
            },
            Vector(items) => {
                f.write_char('[')?;
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_char(']')
            }
            Unary(op, e) => {
                let sign = match op {
                    UnaryOp::Neg => "-",
                    UnaryOp::Plus => "",
                    UnaryOp::Not => "!",
                    UnaryOp::BitNot => "~",
                };
                write!(f, "{sign}{e}")
            }
            Binary(op, l, r) => write!(f, "({l} {} {r})", binary_op(*op)),
            Ternary(c, t, e) => write!(f, "({c} ? {t} : {e})"),
            Call { callee, args } => {
                match &callee.kind {
                    Var(name) => f.write_str(name)?,
                    _ => write!(f, "({callee})")?,
                }
                write!(f, "({})", Args(args))
            }
            Index(e, i) => write!(f, "{e}[{i}]"),
            Member(e, name) => write!(f, "{e}.{name}"),
            Let(args, body) => write!(f, "let({}) {body}", Args(args)),
            Assert(args, body) => write_tail(f, "assert", args, body.as_deref()),
            Echo(args, body) => write_tail(f, "echo", args, body.as_deref()),
            FunctionLit(lit) => write!(f, "{}", FunctionLitDisplay(lit)),
            LcFor(args, body) => {
                for a in args.iter() {
                    write!(f, "for({}) (", Arg(a))?;
                }
                write!(f, "{body}")?;
                for _ in args.iter() {
                    f.write_char(')')?;
                }
                Ok(())
            }
            LcForC {
                init,
                cond,
                update,
                body,
            } => write!(f, "for({};{cond};{}) {body}", Args(init), Args(update)),
            LcEach(e) => write!(f, "each ({e})"),
            LcIf(c, t, e) => {
                write!(f, "if({c}) ({t})")?;
                match e {
                    Some(e) => write!(f, " else ({e})"),
                    None => Ok(()),
                }
            }
            LcLet(args, body) => write!(f, "let({}) ({body})", Args(args)),
        }
    }
}

fn binary_op(op: BinaryOp) -> &'static str {
    use BinaryOp::*;
    match op {
        Add => "+",
        Sub => "-",
        Mul => "*",
        Div => "/",
        Mod => "%",
        Pow => "^",
        Lt => "<",
        Le => "<=",
        Gt => ">",
        Ge => ">=",
        Eq => "==",
        Ne => "!=",
        And => "&&",
        Or => "||",
        BitAnd => "&",
        BitOr => "|",
        Shl => "<<",
        Shr => ">>",
    }
}

/// `assert(args)` / `echo(args)` with an optional ` body`.
fn write_tail(f: &mut fmt::Formatter<'_>, word: &str, args: &[Argument], body: Option<&Expr>) -> fmt::Result {
    write!(f, "{word}({})", Args(args))?;
    match body {
        Some(b) => write!(f, " {b}"),
        None => Ok(()),
    }
}

/// A number as `echo` prints it; a negative literal (folded from `-literal`) prints as `-`
/// and its magnitude, as OpenSCAD 2021.01's negation node does (so `-0` prints `-0`).
fn write_number(f: &mut fmt::Formatter<'_>, n: f64) -> fmt::Result {
    if n.is_sign_negative() && !n.is_nan() {
        f.write_char('-')?;
    }
    f.write_str(&echo_number(n.abs()))
}

/// A string literal in double quotes, with OpenSCAD's escapes.
fn write_string(f: &mut fmt::Formatter<'_>, s: &str) -> fmt::Result {
    f.write_char('"')?;
    for c in s.chars() {
        match c {
            '\\' => f.write_str("\\\\")?,
            '"' => f.write_str("\\\"")?,
            '\n' => f.write_str("\\n")?,
            '\t' => f.write_str("\\t")?,
            '\r' => f.write_str("\\r")?,
            c => f.write_char(c)?,
        }
    }
    f.write_char('"')
}

/// A parameter list: `x, y = 1`.
pub(crate) struct Params<'a>(pub &'a [Parameter]);

impl fmt::Display for Params<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(&p.name)?;
            if let Some(d) = &p.default {
                write!(f, " = {d}")?;
            }
        }
        Ok(())
    }
}

/// An argument list: `1, b = 2`.
pub(crate) struct Args<'a>(pub &'a [Argument]);

impl fmt::Display for Args<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, a) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{}", Arg(a))?;
        }
        Ok(())
    }
}

struct Arg<'a>(&'a Argument);

impl fmt::Display for Arg<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0.name {
            Some(name) => write!(f, "{name} = {}", self.0.value),
            None => write!(f, "{}", self.0.value),
        }
    }
}

/// A function literal as OpenSCAD prints a function value: `function(x) (x * x)`.
pub(crate) struct FunctionLitDisplay<'a>(pub &'a FunctionLit);

impl fmt::Display for FunctionLitDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "function({}) {}", Params(&self.0.params), self.0.body)
    }
}

/// OpenSCAD's `echo` number format: 6 significant digits (ties away from zero), trailing
/// zeros trimmed, fixed notation for decimal exponents in [-5, 5], otherwise `1e+6` style.
fn echo_number(n: f64) -> String {
    if n.is_nan() {
        return "nan".into();
    }
    if n.is_infinite() {
        return if n > 0.0 { "inf" } else { "-inf" }.into();
    }
    if n == 0.0 {
        return "0".into();
    }
    let neg = n < 0.0;
    let a = n.abs();
    let (mut digits, mut exp) = sci_digits(a, 5);
    let (d7, e7) = sci_digits(a, 6);
    if d7 % 10 == 5 && is_exact_decimal(a, d7, e7 - 6) {
        // An exact tie: round half up (Rust's formatting rounds half to even).
        digits = d7 / 10 + 1;
        exp = e7;
        if digits == 1_000_000 {
            digits = 100_000;
            exp += 1;
        }
    }
    let mut s = String::new();
    if neg {
        s.push('-');
    }
    let text = digits.to_string();
    let text = text.trim_end_matches('0');
    if (-5..=5).contains(&exp) {
        if exp >= 0 {
            let int_len = exp as usize + 1;
            if text.len() <= int_len {
                s.push_str(text);
                s.extend(std::iter::repeat_n('0', int_len - text.len()));
            } else {
                s.push_str(&text[..int_len]);
                s.push('.');
                s.push_str(&text[int_len..]);
            }
        } else {
            s.push_str("0.");
            s.extend(std::iter::repeat_n('0', (-exp - 1) as usize));
            s.push_str(text);
        }
    } else {
        s.push_str(&text[..1]);
        if text.len() > 1 {
            s.push('.');
            s.push_str(&text[1..]);
        }
        let _ = write!(s, "e{}{}", if exp < 0 { '-' } else { '+' }, exp.abs());
    }
    s
}

/// The `prec + 1` significant digits of `a > 0` as an integer, and the decimal exponent.
fn sci_digits(a: f64, prec: usize) -> (u64, i32) {
    let s = format!("{a:.prec$e}");
    let (mant, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let digits: String = mant.chars().filter(char::is_ascii_digit).collect();
    (digits.parse().unwrap_or(0), exp.parse().unwrap_or(0))
}

/// Whether `a == d × 10^q` exactly.
fn is_exact_decimal(a: f64, d: u64, q: i32) -> bool {
    if q >= 0 {
        let Some(p) = 10u128.checked_pow(q as u32) else { return false };
        let Some(v) = (d as u128).checked_mul(p) else { return false };
        a.fract() == 0.0 && a < 1e38 && a as u128 == v
    } else {
        let k = (-q) as u32;
        let Some(p5) = 5u64.checked_pow(k) else { return false };
        if d % p5 != 0 || k > 1000 {
            return false;
        }
        a * 2f64.powi(k as i32) == (d / p5) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::echo_number;

    #[test]
    fn numbers_print_as_echo_does() {
        let cases = [
            (1234565.0, "1.23457e+6"),
            (1234575.0, "1.23458e+6"),
            (0.1234565, "0.123456"),
            (999999.5, "1e+6"),
            (99999.95, "99999.9"),
            (0.000012345, "0.000012345"),
            (1e-5, "0.00001"),
            (123456.5, "123457"),
            (5e-324, "4.94066e-324"),
            (f64::MAX, "1.79769e+308"),
            (0.30000000000000004, "0.3"),
            (100.0, "100"),
            (1e5, "100000"),
            (1e6, "1e+6"),
            (1.1e-6, "1.1e-6"),
            (1.5e10, "1.5e+10"),
            (1e21, "1e+21"),
            (1e-21, "1e-21"),
            (123456789.0, "1.23457e+8"),
            (-2.5, "-2.5"),
            (3.0, "3"),
        ];
        for (n, want) in cases {
            assert_eq!(echo_number(n), want, "{n}");
        }
    }
}
