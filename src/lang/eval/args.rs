//! Argument binding (OpenSCAD's `Parameters.cc`).
//!
//! Named arguments bind by name; positional ones fill the parameters left to right,
//! skipping names already bound; extra positional arguments warn and are dropped; a named
//! argument that is not a parameter warns but is still bound; missing parameters take
//! their default, evaluated where the function or module was defined.

use super::expr::UserFunction;
use super::frame::{Env, Frame};
use super::{EvalResult, Evaluator};
use crate::lang::ast::{ExprKind, Parameter};
use crate::lang::value::Value;
use crate::span::Span;
use std::rc::Rc;

/// An evaluated call argument.
#[derive(Debug, Clone)]
pub(crate) struct ArgValue {
    pub name: Option<Rc<str>>,
    pub value: Value,
    pub span: Span,
}

/// The argument for parameter `name` at position `pos` of a builtin: the named argument
/// if given, else the `pos`-th positional one.
pub(crate) fn pick<'a>(args: &'a [ArgValue], name: &str, pos: usize) -> Option<&'a Value> {
    args.iter()
        .rev()
        .find(|a| a.name.as_deref() == Some(name))
        .or_else(|| args.iter().filter(|a| a.name.is_none()).nth(pos))
        .map(|a| &a.value)
}

impl Evaluator<'_> {
    /// Binds `args` to `params` in `frame`; defaults are evaluated in `defaults_env`.
    pub(crate) fn bind_params(
        &mut self,
        params: &[Parameter],
        args: Vec<ArgValue>,
        defaults_env: &Env,
        frame: &Frame,
        call_span: Span,
    ) -> EvalResult<()> {
        let mut bound: Vec<bool> = vec![false; params.len()];
        let mut named_seen: Vec<Rc<str>> = Vec::new();
        for a in args.iter().filter(|a| a.name.is_some()) {
            let name = a.name.as_ref().expect("filtered");
            if named_seen.contains(name) {
                self.warn(format!("argument {name} supplied more than once"), a.span);
            }
            named_seen.push(name.clone());
            match params.iter().position(|p| &p.name == name) {
                Some(i) => bound[i] = true,
                None if name.starts_with('$') => {}
                None => self.warn(
                    format!("variable {name} not specified as parameter"),
                    a.span,
                ),
            }
            frame.set(name, a.value.clone());
        }
        let mut next = 0;
        let mut extra = false;
        for a in args.into_iter().filter(|a| a.name.is_none()) {
            while next < params.len() && bound[next] {
                next += 1;
            }
            if next >= params.len() {
                extra = true;
                continue;
            }
            bound[next] = true;
            frame.set(&params[next].name, a.value);
            next += 1;
        }
        if extra {
            self.warn("Too many unnamed arguments supplied", call_span);
        }
        for (p, done) in params.iter().zip(bound) {
            if done {
                continue;
            }
            let v = match &p.default {
                Some(d) => self.eval(d, defaults_env)?,
                None => Value::Undef,
            };
            frame.set(&p.name, v);
        }
        Ok(())
    }

    /// The body frame of a user function call: the calling frame's `$` variables, then the
    /// parameters.
    pub(crate) fn bind_function(
        &mut self,
        f: &UserFunction,
        args: Vec<ArgValue>,
        caller: &Env,
        call_span: Span,
    ) -> EvalResult<Env> {
        let frame = Frame::child(&f.env);
        for (name, v) in caller.special_vars() {
            frame.set(&name, v);
        }
        self.bind_params(f.keep.params(), args, &f.env, &frame, call_span)?;
        Ok(Rc::new(frame))
    }
}

/// True if an expression is a literal (a module parameter overwritten with one warns).
pub(crate) fn is_literal(kind: &ExprKind) -> bool {
    matches!(
        kind,
        ExprKind::Undef | ExprKind::Bool(_) | ExprKind::Number(_) | ExprKind::Str(_)
    )
}
