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
        print(self, f)
    }
}

/// The printer. Children are printed by calling it directly (not through `write!`), which
/// keeps the stack per tree level small: a tree of the parser's maximum height prints on
/// an ordinary thread.
fn print(e: &Expr, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    use ExprKind::*;
    match &e.kind {
        Undef => f.write_str("undef"),
        Bool(b) => f.write_str(if *b { "true" } else { "false" }),
        Number(n) => write_number(f, *n),
        Str(s) => write_string(f, s),
        Var(name) => f.write_str(name),
        Range { begin, step, end } => {
            f.write_char('[')?;
            print(begin, f)?;
            if let Some(step) = step {
                f.write_str(" : ")?;
                print(step, f)?;
            }
            f.write_str(" : ")?;
            print(end, f)?;
            f.write_char(']')
        }
        Vector(items) => {
            f.write_char('[')?;
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    f.write_str(", ")?;
                }
                print(item, f)?;
            }
            f.write_char(']')
        }
        Unary(op, e) => {
            f.write_str(match op {
                UnaryOp::Neg => "-",
                UnaryOp::Plus => "",
                UnaryOp::Not => "!",
                UnaryOp::BitNot => "~",
            })?;
            print(e, f)
        }
        Binary(op, l, r) => {
            f.write_char('(')?;
            print(l, f)?;
            f.write_char(' ')?;
            f.write_str(binary_op(*op))?;
            f.write_char(' ')?;
            print(r, f)?;
            f.write_char(')')
        }
        Ternary(c, t, e) => {
            f.write_char('(')?;
            print(c, f)?;
            f.write_str(" ? ")?;
            print(t, f)?;
            f.write_str(" : ")?;
            print(e, f)?;
            f.write_char(')')
        }
        Call { callee, args } => {
            match &callee.kind {
                Var(name) => f.write_str(name)?,
                _ => {
                    f.write_char('(')?;
                    print(callee, f)?;
                    f.write_char(')')?;
                }
            }
            f.write_char('(')?;
            print_args(args, f)?;
            f.write_char(')')
        }
        Index(e, i) => {
            print(e, f)?;
            f.write_char('[')?;
            print(i, f)?;
            f.write_char(']')
        }
        Member(e, name) => {
            print(e, f)?;
            f.write_char('.')?;
            f.write_str(name)
        }
        Let(args, body) => {
            f.write_str("let(")?;
            print_args(args, f)?;
            f.write_str(") ")?;
            print(body, f)
        }
        Assert(args, body) => write_tail(f, "assert", args, body.as_deref()),
        Echo(args, body) => write_tail(f, "echo", args, body.as_deref()),
        FunctionLit(lit) => print_function(lit, f),
        LcFor(args, body) => {
            for a in args.iter() {
                f.write_str("for(")?;
                print_arg(a, f)?;
                f.write_str(") (")?;
            }
            print(body, f)?;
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
        } => {
            f.write_str("for(")?;
            print_args(init, f)?;
            f.write_char(';')?;
            print(cond, f)?;
            f.write_char(';')?;
            print_args(update, f)?;
            f.write_str(") ")?;
            print(body, f)
        }
        LcEach(e) => {
            f.write_str("each (")?;
            print(e, f)?;
            f.write_char(')')
        }
        LcIf(c, t, e) => {
            f.write_str("if(")?;
            print(c, f)?;
            f.write_str(") (")?;
            print(t, f)?;
            f.write_char(')')?;
            if let Some(e) = e {
                f.write_str(" else (")?;
                print(e, f)?;
                f.write_char(')')?;
            }
            Ok(())
        }
        LcLet(args, body) => {
            f.write_str("let(")?;
            print_args(args, f)?;
            f.write_str(") (")?;
            print(body, f)?;
            f.write_char(')')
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
    f.write_str(word)?;
    f.write_char('(')?;
    print_args(args, f)?;
    f.write_char(')')?;
    match body {
        Some(b) => {
            f.write_char(' ')?;
            print(b, f)
        }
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

fn print_params(params: &[Parameter], f: &mut fmt::Formatter<'_>) -> fmt::Result {
    for (i, p) in params.iter().enumerate() {
        if i > 0 {
            f.write_str(", ")?;
        }
        f.write_str(&p.name)?;
        if let Some(d) = &p.default {
            f.write_str(" = ")?;
            print(d, f)?;
        }
    }
    Ok(())
}

fn print_args(args: &[Argument], f: &mut fmt::Formatter<'_>) -> fmt::Result {
    for (i, a) in args.iter().enumerate() {
        if i > 0 {
            f.write_str(", ")?;
        }
        print_arg(a, f)?;
    }
    Ok(())
}

fn print_arg(a: &Argument, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if let Some(name) = &a.name {
        f.write_str(name)?;
        f.write_str(" = ")?;
    }
    print(&a.value, f)
}

fn print_function(lit: &FunctionLit, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    f.write_str("function(")?;
    print_params(&lit.params, f)?;
    f.write_str(") ")?;
    print(&lit.body, f)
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
