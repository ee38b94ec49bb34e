//! Expressions and list comprehensions, with OpenSCAD's precedence (lowest first):
//! prefix forms (`function`, `let`, `assert`, `echo`) and `?:` (right-associative, the
//! condition a `logic_or`); `||`; `&&`; `== !=`; `< <= > >=`; `|`; `&`; `<< >>`; `+ -`;
//! `* / %`; prefix `- + ! ~`; `^` (right-associative, its right side a prefix expression);
//! postfix calls, indexing and members; primaries. Binary operators use precedence
//! climbing, so a bracket level costs a handful of stack frames whatever the operators.
//!
//! Every expression comes back with the height of its tree, which is capped at
//! [`MAX_HEIGHT`](super::MAX_HEIGHT) so that long operator chains (`1+1+1+…`), which the
//! parser reads in a loop, cannot build a tree too deep to walk recursively. Unary minus applied to a number literal folds into the literal
//! (once: `- -5` stays a negation, so it prints as OpenSCAD 2021.01 prints it); unary plus
//! disappears, as in OpenSCAD's parser.

use super::{MAX_HEIGHT, PResult, Parser};
use crate::lang::ast::{Argument, BinaryOp, Expr, ExprKind, FunctionLit, Parameter, UnaryOp};
use crate::lang::lexer::TokenKind as T;
use crate::span::Span;
use std::rc::Rc;

/// An expression with the height of its tree.
pub(super) struct E {
    pub e: Expr,
    pub h: u32,
}

/// Whether an element is a list-comprehension element (flattened into its vector).
fn is_lc(e: &Expr) -> bool {
    matches!(
        e.kind,
        ExprKind::LcFor(..)
            | ExprKind::LcForC { .. }
            | ExprKind::LcEach(..)
            | ExprKind::LcIf(..)
            | ExprKind::LcLet(..)
    )
}

/// Binary operators and their precedence (higher binds tighter); all left-associative.
fn binop(k: &T) -> Option<(BinaryOp, u8)> {
    use BinaryOp::*;
    Some(match k {
        T::OrOr => (Or, 1),
        T::AndAnd => (And, 2),
        T::EqEq => (Eq, 3),
        T::Ne => (Ne, 3),
        T::Lt => (Lt, 4),
        T::Le => (Le, 4),
        T::Gt => (Gt, 4),
        T::Ge => (Ge, 4),
        T::Pipe => (BitOr, 5),
        T::Amp => (BitAnd, 6),
        T::Shl => (Shl, 7),
        T::Shr => (Shr, 7),
        T::Plus => (Add, 8),
        T::Minus => (Sub, 8),
        T::Star => (Mul, 9),
        T::Slash => (Div, 9),
        T::Percent => (Mod, 9),
        _ => return None,
    })
}

/// Whether a token can begin an expression (for the optional tail of `assert`/`echo`).
fn starts_expr(k: &T) -> bool {
    matches!(
        k,
        T::Ident(_)
            | T::Number(_)
            | T::Str(_)
            | T::True
            | T::False
            | T::Undef
            | T::LParen
            | T::LBracket
            | T::Minus
            | T::Plus
            | T::Bang
            | T::Tilde
            | T::Function
            | T::Let
            | T::Assert
            | T::Echo
    )
}

/// Whether the tokens at the cursor begin a list-comprehension element.
fn starts_lc(k: &T) -> bool {
    matches!(k, T::For | T::Each | T::If | T::Let)
}

impl Parser<'_, '_> {
    fn mk(&mut self, kind: ExprKind, span: Span, h: u32) -> PResult<E> {
        if h > MAX_HEIGHT {
            return Err(self.too_deep());
        }
        Ok(E {
            e: Expr { kind, span },
            h,
        })
    }

    /// `expr`: the lowest precedence level.
    pub(super) fn expr(&mut self) -> PResult<E> {
        self.enter()?;
        let r = self.expr_inner();
        self.leave();
        r
    }

    fn expr_inner(&mut self) -> PResult<E> {
        match self.kind() {
            T::Function => self.function_lit(),
            T::Let => self.let_expr(),
            T::Assert | T::Echo => self.assert_echo(),
            _ => {
                let u = self.unary()?;
                self.expr_rest(u)
            }
        }
    }

    /// Continues an expression after its first prefix-level operand: binary operators, `?:`.
    fn expr_rest(&mut self, lhs: E) -> PResult<E> {
        let cond = self.binary(lhs)?;
        if self.at(&T::Question) {
            self.ternary(cond)
        } else {
            Ok(cond)
        }
    }

    /// `cond ? then : otherwise`, after `cond`.
    #[inline(never)]
    fn ternary(&mut self, cond: E) -> PResult<E> {
        self.bump();
        let then = self.expr()?;
        if !self.at(&T::Colon) {
            return Err(self.fail_help(
                "expected `:`",
                Some("a conditional expression reads `condition ? value : otherwise`".into()),
            ));
        }
        self.bump();
        let other = self.expr()?;
        let span = cond.e.span.to(self.prev);
        let h = 1 + cond.h.max(then.h).max(other.h);
        let kind = ExprKind::Ternary(Box::new(cond.e), Box::new(then.e), Box::new(other.e));
        self.mk(kind, span, h)
    }

    /// Continues an expression whose first primary (a parenthesized one) is parsed.
    #[inline(never)]
    fn continue_expr(&mut self, primary: E) -> PResult<E> {
        let p = self.postfix_rest(primary)?;
        let u = self.exponent_rest(p)?;
        self.expr_rest(u)
    }

    /// The binary operators after a first operand, all left-associative, by operator
    /// precedence with explicit stacks (so no recursion whatever the operators).
    fn binary(&mut self, first: E) -> PResult<E> {
        if binop(self.kind()).is_none() {
            return Ok(first);
        }
        self.binary_chain(first)
    }

    #[inline(never)]
    fn binary_chain(&mut self, first: E) -> PResult<E> {
        let mut operands = vec![first];
        let mut ops: Vec<(BinaryOp, u8)> = Vec::new();
        while let Some((op, prec)) = binop(self.kind()) {
            while ops.last().is_some_and(|&(_, top)| top >= prec) {
                self.reduce(&mut operands, &mut ops)?;
            }
            ops.push((op, prec));
            self.bump();
            operands.push(self.unary()?);
        }
        while !ops.is_empty() {
            self.reduce(&mut operands, &mut ops)?;
        }
        operands.pop().ok_or(super::Fail)
    }

    /// Combines the top two operands with the top operator.
    fn reduce(&mut self, operands: &mut Vec<E>, ops: &mut Vec<(BinaryOp, u8)>) -> PResult<()> {
        let (Some((op, _)), Some(rhs), Some(lhs)) = (ops.pop(), operands.pop(), operands.pop())
        else {
            return Err(super::Fail);
        };
        let span = lhs.e.span.to(rhs.e.span);
        let h = 1 + lhs.h.max(rhs.h);
        let e = self.mk(
            ExprKind::Binary(op, Box::new(lhs.e), Box::new(rhs.e)),
            span,
            h,
        )?;
        operands.push(e);
        Ok(())
    }

    /// `unary`: prefix `- + ! ~`, each applying to a `unary`.
    fn unary(&mut self) -> PResult<E> {
        let op = match self.kind() {
            T::Minus => UnaryOp::Neg,
            T::Plus => UnaryOp::Plus,
            T::Bang => UnaryOp::Not,
            T::Tilde => UnaryOp::BitNot,
            _ => return self.exponent(),
        };
        self.prefix(op)
    }

    #[inline(never)]
    fn prefix(&mut self, op: UnaryOp) -> PResult<E> {
        let start = self.bump().span;
        self.enter()?;
        let operand = self.unary();
        self.leave();
        let operand = operand?;
        let span = start.to(self.prev);
        match op {
            UnaryOp::Plus => Ok(operand),
            UnaryOp::Neg => match operand.e.kind {
                ExprKind::Number(n) if !n.is_sign_negative() => {
                    self.mk(ExprKind::Number(-n), span, operand.h)
                }
                kind => {
                    let inner = Expr {
                        kind,
                        span: operand.e.span,
                    };
                    self.mk(ExprKind::Unary(op, Box::new(inner)), span, operand.h + 1)
                }
            },
            _ => self.mk(
                ExprKind::Unary(op, Box::new(operand.e)),
                span,
                operand.h + 1,
            ),
        }
    }

    /// `exponent`: `call '^' unary`.
    #[inline(never)]
    fn exponent(&mut self) -> PResult<E> {
        let base = self.postfix()?;
        self.exponent_rest(base)
    }

    fn exponent_rest(&mut self, base: E) -> PResult<E> {
        if !self.at(&T::Caret) {
            return Ok(base);
        }
        self.power(base)
    }

    #[inline(never)]
    fn power(&mut self, base: E) -> PResult<E> {
        self.bump();
        self.enter()?;
        let rhs = self.unary();
        self.leave();
        let rhs = rhs?;
        let span = base.e.span.to(self.prev);
        let h = 1 + base.h.max(rhs.h);
        self.mk(
            ExprKind::Binary(BinaryOp::Pow, Box::new(base.e), Box::new(rhs.e)),
            span,
            h,
        )
    }

    /// `call`: a primary followed by calls, indexing and members.
    fn postfix(&mut self) -> PResult<E> {
        let p = self.primary()?;
        self.postfix_rest(p)
    }

    fn postfix_rest(&mut self, mut e: E) -> PResult<E> {
        loop {
            e = match self.kind() {
                T::LParen => self.call(e)?,
                T::LBracket => self.index(e)?,
                T::Dot => self.member(e)?,
                _ => return Ok(e),
            };
        }
    }

    /// `callee(args)`, at `(`.
    #[inline(never)]
    fn call(&mut self, e: E) -> PResult<E> {
        self.bump();
        let (args, h) = self.arguments(false)?;
        self.expect(&T::RParen)?;
        let span = e.e.span.to(self.prev);
        let h = 1 + e.h.max(h);
        let kind = ExprKind::Call {
            callee: Box::new(e.e),
            args,
        };
        self.mk(kind, span, h)
    }

    /// `value[index]`, at `[`.
    #[inline(never)]
    fn index(&mut self, e: E) -> PResult<E> {
        self.bump();
        let index = self.expr()?;
        self.expect(&T::RBracket)?;
        let span = e.e.span.to(self.prev);
        let h = 1 + e.h.max(index.h);
        self.mk(ExprKind::Index(Box::new(e.e), Box::new(index.e)), span, h)
    }

    /// `value.name`, at `.`.
    #[inline(never)]
    fn member(&mut self, e: E) -> PResult<E> {
        self.bump();
        let T::Ident(name) = self.kind() else {
            return Err(self.fail("expected a member name after `.`"));
        };
        let name = name.clone();
        self.bump();
        let span = e.e.span.to(self.prev);
        let h = e.h + 1;
        self.mk(ExprKind::Member(Box::new(e.e), name), span, h)
    }

    #[inline(never)]
    fn primary(&mut self) -> PResult<E> {
        let span = self.span();
        let kind = match self.kind() {
            T::True => ExprKind::Bool(true),
            T::False => ExprKind::Bool(false),
            T::Undef => ExprKind::Undef,
            T::Number(n) => ExprKind::Number(*n),
            T::Str(s) => ExprKind::Str(s.clone()),
            T::Ident(s) => ExprKind::Var(s.clone()),
            T::LParen => {
                self.bump();
                let inner = self.expr()?;
                self.expect(&T::RParen)?;
                return Ok(inner);
            }
            T::LBracket => return self.vector(),
            k @ (T::Let | T::Assert | T::Echo | T::Function) => {
                let word = k.text();
                return Err(self.prefix_form_operand(word));
            }
            _ => return Err(self.fail("expected an expression")),
        };
        self.bump();
        self.mk(kind, span, 1)
    }

    #[cold]
    #[inline(never)]
    fn prefix_form_operand(&mut self, word: &str) -> super::Fail {
        let help = format!(
            "`{word}` takes everything to its right, so it cannot be an operand here; \
             wrap it in parentheses: `({word}(...) ...)`"
        );
        self.fail_help("expected an expression", Some(help))
    }

    /// `[ ]`, `[a, b, …]` (with comprehension elements) or a range `[b : e]`, `[b : s : e]`.
    #[inline(never)]
    fn vector(&mut self) -> PResult<E> {
        let start = self.bump().span;
        let mut leading = false;
        while self.eat(&T::Comma) {
            leading = true;
        }
        if self.eat(&T::RBracket) {
            return self.mk(ExprKind::Vector(Vec::new()), start.to(self.prev), 1);
        }
        let first = self.element()?;
        if !leading && !is_lc(&first.e) && self.at(&T::Colon) {
            return self.range(start, first);
        }
        self.vector_rest(start, first)
    }

    /// The rest of `[begin : end]` or `[begin : step : end]`, at the first `:`.
    #[inline(never)]
    fn range(&mut self, start: Span, first: E) -> PResult<E> {
        self.bump();
        let second = self.expr()?;
        let (step, end) = if self.eat(&T::Colon) {
            (Some(second), self.expr()?)
        } else {
            (None, second)
        };
        if !self.at(&T::RBracket) {
            return Err(self.fail("expected `]`"));
        }
        self.bump();
        let h = 1 + first.h.max(end.h).max(step.as_ref().map_or(0, |s| s.h));
        let kind = ExprKind::Range {
            begin: Box::new(first.e),
            step: step.map(|s| Box::new(s.e)),
            end: Box::new(end.e),
        };
        self.mk(kind, start.to(self.prev), h)
    }

    /// The elements after the first.
    #[inline(never)]
    fn vector_rest(&mut self, start: Span, first: E) -> PResult<E> {
        let mut h = first.h;
        let mut elems = vec![first.e];
        loop {
            if self.eat(&T::RBracket) {
                break;
            }
            if !self.at(&T::Comma) {
                return Err(self.fail("expected `,` or `]`"));
            }
            while self.eat(&T::Comma) {}
            if self.eat(&T::RBracket) {
                break;
            }
            let el = self.element()?;
            h = h.max(el.h);
            elems.push(el.e);
        }
        self.mk(ExprKind::Vector(elems), start.to(self.prev), h + 1)
    }

    /// A vector element: a list-comprehension element (optionally in parentheses) or an
    /// expression.
    fn element(&mut self) -> PResult<E> {
        let paren_lc = self.at(&T::LParen) && starts_lc(self.kind_at(1));
        if !(paren_lc || starts_lc(self.kind())) {
            return self.expr();
        }
        self.enter()?;
        let r = match self.kind() {
            T::For => self.lc_for(),
            T::Each => self.lc_each(),
            T::If => self.lc_if(),
            T::Let => self.let_element(),
            _ => self.paren_element(),
        };
        self.leave();
        r
    }

    /// `( lc_element )`, or a parenthesized `let` expression that continues as an expression.
    #[inline(never)]
    fn paren_element(&mut self) -> PResult<E> {
        self.bump();
        let inner = self.element()?;
        self.expect(&T::RParen)?;
        if is_lc(&inner.e) {
            Ok(inner)
        } else {
            self.continue_expr(inner)
        }
    }

    /// `let(args)` in a vector: a comprehension `let` if its body is a comprehension
    /// element, else a plain `let` expression (so `[let(x=2) x]` is a Let expression).
    #[inline(never)]
    fn let_element(&mut self) -> PResult<E> {
        let start = self.bump().span;
        let (args, ah) = self.paren_arguments()?;
        let body = if starts_lc(self.kind()) || (self.at(&T::LParen) && starts_lc(self.kind_at(1)))
        {
            self.element()?
        } else {
            self.expr()?
        };
        let span = start.to(self.prev);
        let h = 1 + ah.max(body.h);
        let kind = if is_lc(&body.e) {
            ExprKind::LcLet(args, Box::new(body.e))
        } else {
            ExprKind::Let(args, Box::new(body.e))
        };
        self.mk(kind, span, h)
    }

    #[inline(never)]
    fn lc_for(&mut self) -> PResult<E> {
        let start = self.bump().span;
        self.expect(&T::LParen)?;
        let (init, h1) = self.arguments(true)?;
        if self.eat(&T::Semi) {
            let cond = self.expr()?;
            self.expect(&T::Semi)?;
            let (update, h2) = self.arguments(false)?;
            self.expect(&T::RParen)?;
            let body = self.element()?;
            let h = 1 + h1.max(h2).max(cond.h).max(body.h);
            let kind = ExprKind::LcForC {
                init,
                cond: Box::new(cond.e),
                update,
                body: Box::new(body.e),
            };
            return self.mk(kind, start.to(self.prev), h);
        }
        self.expect(&T::RParen)?;
        let body = self.element()?;
        let h = 1 + h1.max(body.h);
        self.mk(
            ExprKind::LcFor(init, Box::new(body.e)),
            start.to(self.prev),
            h,
        )
    }

    #[inline(never)]
    fn lc_each(&mut self) -> PResult<E> {
        let start = self.bump().span;
        let body = self.element()?;
        let h = body.h + 1;
        self.mk(ExprKind::LcEach(Box::new(body.e)), start.to(self.prev), h)
    }

    #[inline(never)]
    fn lc_if(&mut self) -> PResult<E> {
        let start = self.bump().span;
        self.expect(&T::LParen)?;
        let cond = self.expr()?;
        self.expect(&T::RParen)?;
        let then = self.element()?;
        let other = if self.eat(&T::Else) {
            Some(self.element()?)
        } else {
            None
        };
        let h = 1 + cond.h.max(then.h).max(other.as_ref().map_or(0, |o| o.h));
        let kind = ExprKind::LcIf(
            Box::new(cond.e),
            Box::new(then.e),
            other.map(|o| Box::new(o.e)),
        );
        self.mk(kind, start.to(self.prev), h)
    }

    /// `function (params) body`
    #[inline(never)]
    fn function_lit(&mut self) -> PResult<E> {
        let start = self.bump().span;
        self.expect(&T::LParen)?;
        let (params, ph) = self.parameters()?;
        self.expect(&T::RParen)?;
        let body = self.expr()?;
        let h = 1 + ph.max(body.h);
        let lit = FunctionLit {
            params,
            body: body.e,
        };
        self.mk(ExprKind::FunctionLit(Rc::new(lit)), start.to(self.prev), h)
    }

    /// `let (args) body`
    #[inline(never)]
    fn let_expr(&mut self) -> PResult<E> {
        let start = self.bump().span;
        let (args, ah) = self.paren_arguments()?;
        let body = self.expr()?;
        let h = 1 + ah.max(body.h);
        self.mk(
            ExprKind::Let(args, Box::new(body.e)),
            start.to(self.prev),
            h,
        )
    }

    /// `assert (args) [body]`, `echo (args) [body]`
    #[inline(never)]
    fn assert_echo(&mut self) -> PResult<E> {
        let is_assert = self.at(&T::Assert);
        let start = self.bump().span;
        let (args, ah) = self.paren_arguments()?;
        let body = if starts_expr(self.kind()) {
            Some(self.expr()?)
        } else {
            None
        };
        let h = 1 + ah.max(body.as_ref().map_or(0, |b| b.h));
        let body = body.map(|b| Box::new(b.e));
        let kind = if is_assert {
            ExprKind::Assert(args, body)
        } else {
            ExprKind::Echo(args, body)
        };
        self.mk(kind, start.to(self.prev), h)
    }

    /// `( arguments )`
    pub(super) fn paren_arguments(&mut self) -> PResult<(Vec<Argument>, u32)> {
        self.expect(&T::LParen)?;
        let r = self.arguments(false)?;
        self.expect(&T::RParen)?;
        Ok(r)
    }

    /// Arguments up to (not including) `)` — or `;` too when `semi` (C-style `for`). Commas
    /// may repeat and trail, as OpenSCAD 2021.01 allows.
    pub(super) fn arguments(&mut self, semi: bool) -> PResult<(Vec<Argument>, u32)> {
        let mut args = Vec::new();
        let mut h = 0;
        loop {
            while self.eat(&T::Comma) {}
            if self.at(&T::RParen) || (semi && self.at(&T::Semi)) {
                return Ok((args, h));
            }
            let start = self.span();
            let named = matches!(self.kind_at(1), T::Assign);
            let name = match self.kind() {
                T::Ident(n) if named => Some(n.clone()),
                _ => None,
            };
            if name.is_some() {
                self.bump();
                self.bump();
            }
            let value = self.expr()?;
            h = h.max(value.h);
            args.push(Argument {
                name,
                value: value.e,
                span: start.to(self.prev),
            });
            if !(self.at(&T::Comma) || self.at(&T::RParen) || (semi && self.at(&T::Semi))) {
                let label = if semi {
                    "expected `,`, `;` or `)`"
                } else {
                    "expected `,` or `)`"
                };
                return Err(self.fail(label));
            }
        }
    }

    /// Parameters up to (not including) `)`: `name` or `name = default`.
    pub(super) fn parameters(&mut self) -> PResult<(Vec<Parameter>, u32)> {
        let mut params = Vec::new();
        let mut h = 0;
        loop {
            while self.eat(&T::Comma) {}
            if self.at(&T::RParen) {
                return Ok((params, h));
            }
            let start = self.span();
            let T::Ident(name) = self.kind() else {
                return Err(self.fail("expected a parameter name"));
            };
            let name = name.clone();
            self.bump();
            let default = if self.eat(&T::Assign) {
                let d = self.expr()?;
                h = h.max(d.h);
                Some(d.e)
            } else {
                None
            };
            params.push(Parameter {
                name,
                default,
                span: start.to(self.prev),
            });
            if !(self.at(&T::Comma) || self.at(&T::RParen)) {
                return Err(self.fail("expected `,` or `)`"));
            }
        }
    }
}
