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
fn write_tail(
    f: &mut fmt::Formatter<'_>,
    word: &str,
    args: &[Argument],
    body: Option<&Expr>,
) -> fmt::Result {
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
    f.write_str(&crate::numfmt::echo(n.abs()))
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

#[cfg(test)]
mod tests {
    use crate::lang::parser::parse_text;

    fn printed(src: &str) -> String {
        let (_, out) = parse_text("t.scad", &format!("x = {src};"));
        out.program.scope.assignments[0].value.to_string()
    }

    // Each expected text is what OpenSCAD 2021.01 prints for `echo(function(x) SRC)`.
    #[test]
    fn prints_as_openscad_2021() {
        let cases = [
            ("x*x", "(x * x)"),
            (
                "-2^2 + 1.5e10 + 0.1 + 1e-7 + 123456789 + 1/3",
                "(((((-(2 ^ 2) + 1.5e+10) + 0.1) + 1e-7) + 1.23457e+8) + (1 / 3))",
            ),
            ("[0:1:2]", "[0 : 1 : 2]"),
            (
                "[for(i=[0:3]) i, each x, if(x) 1 else 2, let(a=1) a]",
                "[for(i = [0 : 3]) (i), each (x), if(x) (1) else (2), let(a = 1) a]",
            ),
            (
                "[for(i=0, j=1; i<3; i=i+1, j=j+1) [i,j]]",
                "[for(i = 0, j = 1;(i < 3);i = (i + 1), j = (j + 1)) [i, j]]",
            ),
            (
                "echo(\"a\\n\\t\\\"\\\\\", x) x",
                "echo(\"a\\n\\t\\\"\\\\\", x) x",
            ),
            ("!x && -x || +x", "((!x && -x) || x)"),
            ("f(1)(2)[3].y", "(f(1))(2)[3].y"),
            ("function(x=1, y) x", "function(x = 1, y) x"),
            ("x%2/3 != 4 == 5 <= 6", "((((x % 2) / 3) != 4) == (5 <= 6))"),
            ("\"a\\rb\\x01c\\x7f d'e\"", "\"a\\rb\u{1}c\u{7f} d'e\""),
            ("[let(a = 1) for(i = a) i]", "[let(a = 1) (for(i = a) (i))]"),
            (
                "[if (x) for(i=x) i else each x]",
                "[if(x) (for(i = x) (i)) else (each (x))]",
            ),
            (
                "[for(i=x, j=i) [i, j]]",
                "[for(i = x) (for(j = i) ([i, j]))]",
            ),
            ("[for() each [1,2]]", "[each ([1, 2])]"),
            (
                "a ? b ? 1 : 2 : c ? 3 : 4",
                "(a ? (b ? 1 : 2) : (c ? 3 : 4))",
            ),
            (
                "0.000011 + 1e-5 + 1234567",
                "((0.000011 + 0.00001) + 1.23457e+6)",
            ),
            ("[-1, +1, - (1), -0, - -5]", "[-1, 1, -1, -0, --5]"),
            ("(1)(2) + undef(1)", "((1)(2) + (undef)(1))"),
            ("(-x)[0] + (-x)^2", "(-x[0] + (-x ^ 2))"),
            ("let() 1", "let() 1"),
            ("assert(a, b) echo(c) 1", "assert(a, b) echo(c) 1"),
            ("x.x.y", "x.x.y"),
            ("1 - -2", "(1 - -2)"),
            ("3.0", "3"),
        ];
        for (src, want) in cases {
            assert_eq!(printed(src), want, "for {src}");
        }
    }
}
