//! Property tests: no input panics the lexer+parser, and printing a random expression,
//! parsing the text and printing again gives the same text.

use super::expr;
use crate::lang::ast::{Argument, BinaryOp, Expr, ExprKind, FunctionLit, Parameter, UnaryOp};
use crate::lang::parser::parse_text;
use crate::span::Span;
use proptest::prelude::*;
use std::rc::Rc;

/// A small deterministic generator of expression trees (xorshift), restricted to the trees
/// OpenSCAD's printer writes unambiguously: prefix forms (`let`, `assert`, `echo`,
/// `function`) are never operands, a power's base is never negative, numbers have no members.
struct Gen(u64);

/// Where an expression goes, as flags: what its printed form must not look like.
type Pos = u8;
const ANY: Pos = 0;
/// An operand of an operator, a ternary condition or a postfix base: no prefix forms.
const OPERAND: Pos = 1;
/// Must not print with a leading `-`/`!`/`~` (a power's base: `(-x ^ 2)` reparses as `-(x ^ 2)`).
const NO_PREFIX: Pos = 2;
/// Must not be a number (a member's base: `1.b` lexes as `1.` `b`).
const NO_NUMBER: Pos = 4;

const NAMES: [&str; 6] = ["a", "b", "x", "$fn", "f", "len"];

impl Gen {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    fn node(kind: ExprKind) -> Expr {
        Expr {
            kind,
            span: Span::default(),
        }
    }

    fn name(&mut self) -> Rc<str> {
        Rc::from(NAMES[self.below(NAMES.len() as u64) as usize])
    }

    fn leaf(&mut self, pos: Pos) -> Expr {
        let k = match self.below(6) {
            0 => ExprKind::Undef,
            1 => ExprKind::Bool(self.below(2) == 0),
            2 if pos & NO_NUMBER == 0 => {
                let choices = [0.0, 1.0, 2.5, 1e-7, 123456789.0, 1e300, 0.1, 42.0];
                let n = choices[self.below(choices.len() as u64) as usize];
                let neg = self.below(3) == 0 && pos & NO_PREFIX == 0;
                ExprKind::Number(if neg { -n } else { n })
            }
            3 => {
                let parts = ["a", "\\", "\"", "\n", "\t", "\r", "é", "😀", " ", "\u{1}"];
                let s: String = (0..self.below(4))
                    .map(|_| parts[self.below(parts.len() as u64) as usize])
                    .collect();
                ExprKind::Str(Rc::from(s))
            }
            _ => ExprKind::Var(self.name()),
        };
        Gen::node(k)
    }

    fn args(&mut self, depth: u32) -> Vec<Argument> {
        (0..self.below(3))
            .map(|_| Argument {
                name: (self.below(2) == 0).then(|| self.name()),
                value: self.expr(depth, ANY),
                span: Span::default(),
            })
            .collect()
    }

    fn named_args(&mut self, depth: u32, min: u64) -> Vec<Argument> {
        (0..min + self.below(2))
            .map(|_| Argument {
                name: Some(self.name()),
                value: self.expr(depth, ANY),
                span: Span::default(),
            })
            .collect()
    }

    fn expr(&mut self, depth: u32, pos: Pos) -> Expr {
        if depth == 0 || self.below(4) == 0 {
            return self.leaf(pos);
        }
        let d = depth - 1;
        let b = |e: Expr| Box::new(e);
        let kind = match self.below(14) {
            0 if pos & NO_PREFIX == 0 => {
                let op = [UnaryOp::Neg, UnaryOp::Not, UnaryOp::BitNot][self.below(3) as usize];
                // The operand prints right after the operator: `-1.b` lexes as `-` `1.` `b`.
                ExprKind::Unary(op, b(self.expr(d, OPERAND | (pos & NO_NUMBER))))
            }
            1 | 2 => {
                let ops = [
                    BinaryOp::Add,
                    BinaryOp::Sub,
                    BinaryOp::Mul,
                    BinaryOp::Div,
                    BinaryOp::Mod,
                    BinaryOp::Lt,
                    BinaryOp::Ge,
                    BinaryOp::Eq,
                    BinaryOp::Ne,
                    BinaryOp::And,
                    BinaryOp::Or,
                    BinaryOp::BitOr,
                    BinaryOp::Shl,
                ];
                let op = ops[self.below(ops.len() as u64) as usize];
                ExprKind::Binary(op, b(self.expr(d, OPERAND)), b(self.expr(d, OPERAND)))
            }
            3 => ExprKind::Binary(
                BinaryOp::Pow,
                b(self.expr(d, OPERAND | NO_PREFIX)),
                b(self.expr(d, OPERAND)),
            ),
            4 => ExprKind::Ternary(
                b(self.expr(d, OPERAND)),
                b(self.expr(d, ANY)),
                b(self.expr(d, ANY)),
            ),
            5 => ExprKind::Call {
                callee: b(self.expr(d, ANY)),
                args: self.args(d),
            },
            6 => ExprKind::Index(
                b(self.expr(d, OPERAND | (pos & NO_PREFIX))),
                b(self.expr(d, ANY)),
            ),
            7 => ExprKind::Member(
                b(self.expr(d, OPERAND | NO_NUMBER | (pos & NO_PREFIX))),
                self.name(),
            ),
            8 => ExprKind::Range {
                begin: b(self.expr(d, ANY)),
                step: (self.below(2) == 0).then(|| b(self.expr(d, ANY))),
                end: b(self.expr(d, ANY)),
            },
            9 => ExprKind::Vector((0..self.below(4)).map(|_| self.element(d)).collect()),
            10 | 11 if pos == ANY => match self.below(4) {
                0 => ExprKind::Let(self.args(d), b(self.expr(d, ANY))),
                1 => ExprKind::Assert(
                    self.args(d),
                    (self.below(2) == 0).then(|| b(self.expr(d, ANY))),
                ),
                2 => ExprKind::Echo(
                    self.args(d),
                    (self.below(2) == 0).then(|| b(self.expr(d, ANY))),
                ),
                _ => {
                    let params = (0..self.below(3))
                        .map(|_| Parameter {
                            name: self.name(),
                            default: (self.below(2) == 0).then(|| self.expr(d, ANY)),
                            span: Span::default(),
                        })
                        .collect();
                    let body = self.expr(d, ANY);
                    ExprKind::FunctionLit(Rc::new(FunctionLit { params, body }))
                }
            },
            _ => return self.leaf(pos),
        };
        Gen::node(kind)
    }

    /// A vector element: an expression or a list-comprehension element.
    fn element(&mut self, depth: u32) -> Expr {
        if depth == 0 || self.below(2) == 0 {
            return self.expr(depth, ANY);
        }
        let d = depth - 1;
        let b = |e: Expr| Box::new(e);
        let kind = match self.below(5) {
            0 => ExprKind::LcFor(self.named_args(d, 1), b(self.element(d))),
            1 => ExprKind::LcForC {
                init: self.named_args(d, 0),
                cond: b(self.expr(d, ANY)),
                update: self.named_args(d, 0),
                body: b(self.element(d)),
            },
            2 => ExprKind::LcEach(b(self.element(d))),
            3 => ExprKind::LcIf(
                b(self.expr(d, ANY)),
                b(self.element(d)),
                (self.below(2) == 0).then(|| b(self.element(d))),
            ),
            _ => {
                // An LcLet's body is itself a comprehension element.
                let body = ExprKind::LcEach(b(self.element(d)));
                ExprKind::LcLet(self.named_args(d, 0), b(Gen::node(body)))
            }
        };
        Gen::node(kind)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn printing_then_parsing_prints_the_same(seed in 1u64..u64::MAX) {
        let e = Gen(seed).expr(5, ANY);
        let printed = e.to_string();
        let reparsed = expr(&printed).to_string();
        prop_assert_eq!(printed, reparsed);
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let text = crate::lang::lexer::decode_source(&bytes);
        let _ = parse_text("p.scad", &text);
    }

    #[test]
    fn random_token_sequences_never_panic(parts in proptest::collection::vec(
        prop::sample::select(vec![
            "a", "1", "\"s\"", "(", ")", "[", "]", "{", "}", ",", ";", "=", "?", ":", ".", "!", "#",
            "%", "*", "+", "-", "/", "^", "<", ">", "<=", "==", "&&", "||", "module", "function",
            "if", "else", "for", "let", "assert", "echo", "each", "true", "undef", "include <x>",
            "use <y>", "\x03", "é", "$fn", "cube", "m",
        ]),
        0..80,
    )) {
        let _ = parse_text("p.scad", &parts.join(" "));
    }
}
