//! Expression evaluation, with tail calls run iteratively.
//!
//! `?:`, `let`, `assert`, `echo` and calls in tail position replace the current
//! expression instead of recursing (OpenSCAD's tail-call elimination), so a tail
//! recursion of a million steps runs in constant stack. Non-tail user calls nest, bounded
//! by `max_call_depth`.

use super::args::ArgValue;
use super::frame::{Env, Frame, is_special};
use super::{EvalResult, Evaluator};
use crate::lang::ast::{Argument, BinaryOp, Expr, ExprKind, FunctionDef, Parameter};
use crate::lang::diag::Diagnostic;
use crate::lang::functions;
use crate::lang::value::{self, FunctionValue, RangeValue, Value};
use crate::span::Span;
use std::rc::Rc;

/// A user function ready to be called: what it binds and where its names resolve.
pub(crate) struct UserFunction {
    pub name: Rc<str>,
    pub keep: FunctionSource,
    /// The frame the function was defined in (its defaults and free names resolve there).
    pub env: Env,
}

/// Keeps the function's AST alive while its body runs.
pub(crate) enum FunctionSource {
    Named(Rc<FunctionDef>),
    Literal(Rc<FunctionValue>),
}

impl FunctionSource {
    pub(crate) fn params(&self) -> &[Parameter] {
        match self {
            FunctionSource::Named(d) => &d.params,
            FunctionSource::Literal(f) => &f.lit.params,
        }
    }

    fn body(&self) -> &Expr {
        match self {
            FunctionSource::Named(d) => &d.body,
            FunctionSource::Literal(f) => &f.lit.body,
        }
    }
}

enum Callee {
    User(UserFunction),
    Builtin(Rc<str>),
    /// Not callable; the warning was given.
    Nothing,
}

impl Evaluator<'_> {
    /// Evaluates an expression. Tail positions loop instead of recursing.
    pub(crate) fn eval(&mut self, expr: &Expr, env: &Env) -> EvalResult<Value> {
        let mut tail = TailState {
            pushed: 0,
            depth_added: false,
        };
        let result = self.eval_tail(expr, env, &mut tail);
        for _ in 0..tail.pushed {
            self.dyn_stack.pop();
        }
        if tail.depth_added {
            self.call_depth -= 1;
        }
        result
    }

    fn eval_tail(&mut self, expr: &Expr, env: &Env, tail: &mut TailState) -> EvalResult<Value> {
        let mut env = env.clone();
        // The function whose body `expr` points into; holding it keeps the body alive.
        let mut holder: Option<FunctionSource> = None;
        let mut expr: *const Expr = expr;
        let mut tail_calls = 0usize;
        loop {
            // SAFETY: `expr` points either into the caller's expression (alive for this
            // call) or into the body of the function held by `holder`, which is replaced
            // only after `expr` has moved on to the new body.
            let e = unsafe { &*expr };
            match &e.kind {
                ExprKind::Ternary(cond, then, otherwise) => {
                    let c = self.eval(cond, &env)?;
                    expr = if c.to_bool() { &**then } else { &**otherwise };
                }
                ExprKind::Let(args, body) => {
                    let frame = Rc::new(Frame::child(&env));
                    self.bind_let(args, &frame)?;
                    self.dyn_stack.push(frame.clone());
                    tail.pushed += 1;
                    env = frame;
                    expr = &**body;
                }
                ExprKind::Echo(args, body) => {
                    let text = self.echo_text(args, &env)?;
                    self.echo(text);
                    match body {
                        Some(b) => expr = &**b,
                        None => return Ok(Value::Undef),
                    }
                }
                ExprKind::Assert(args, body) => {
                    self.check_assert(args, &env, e.span)?;
                    match body {
                        Some(b) => expr = &**b,
                        None => return Ok(Value::Undef),
                    }
                }
                ExprKind::Call { callee, args } => match self.resolve_callee(callee, &env)? {
                    Callee::User(f) => {
                        // Count the call before its arguments and defaults run: a default
                        // may itself recurse.
                        if tail.depth_added {
                            tail_calls += 1;
                            if tail_calls > self.options.max_tail_calls {
                                return self.recursion_error("function", &f.name, e.span);
                            }
                        } else {
                            self.call_depth += 1;
                            tail.depth_added = true;
                            if self.call_depth > self.options.max_call_depth {
                                return self.recursion_error("function", &f.name, e.span);
                            }
                        }
                        let argv = self.eval_args(args, &env)?;
                        let frame = self.bind_function(&f, argv, &env, e.span)?;
                        for _ in 0..tail.pushed {
                            self.dyn_stack.pop();
                        }
                        tail.pushed = 0;
                        self.dyn_stack.push(frame.clone());
                        tail.pushed = 1;
                        env = frame;
                        expr = f.keep.body();
                        holder = Some(f.keep);
                    }
                    Callee::Builtin(name) => return self.call_builtin(&name, args, &env, e.span),
                    Callee::Nothing => return Ok(Value::Undef),
                },
                _ => {
                    let v = self.eval_simple(e, &env);
                    drop(holder);
                    return v;
                }
            }
        }
    }

    fn recursion_error<T>(&mut self, what: &str, name: &str, span: Span) -> EvalResult<T> {
        let limit = if what == "module" {
            self.options.max_module_depth
        } else {
            self.options.max_call_depth
        };
        self.abort(
            Diagnostic::error(
                format!("Recursion detected calling {what} '{name}'"),
                Some(span),
            )
            .with_label(format!("more than {limit} nested calls"))
            .with_help(
                "make the recursion a tail call (the recursive call as the whole result of a \
                     `?:` branch), which has no depth limit, or recurse less deeply",
            ),
        )
    }

    /// Expressions that never continue in tail position.
    fn eval_simple(&mut self, e: &Expr, env: &Env) -> EvalResult<Value> {
        Ok(match &e.kind {
            ExprKind::Undef => Value::Undef,
            ExprKind::Bool(b) => Value::Bool(*b),
            ExprKind::Number(x) => Value::Number(*x),
            ExprKind::Str(s) => Value::Str(s.clone()),
            ExprKind::Var(name) => self.lookup_variable(name, env, e.span, true),
            ExprKind::Range { begin, step, end } => {
                let literal = [Some(&**begin), step.as_deref(), Some(&**end)]
                    .iter()
                    .all(|p| p.is_none_or(|p| matches!(p.kind, ExprKind::Number(_))));
                let b = self.eval(begin, env)?;
                let s = match step {
                    Some(s) => Some(self.eval(s, env)?),
                    None => None,
                };
                let en = self.eval(end, env)?;
                self.range_literal(b, s, en, literal, e.span)
            }
            ExprKind::Vector(elems) => {
                let mut out = Vec::with_capacity(elems.len());
                for el in elems {
                    self.eval_element(el, env, &mut out)?;
                }
                self.count_elements(out.len(), e.span)?;
                Value::Vector(Rc::new(out))
            }
            ExprKind::Unary(op, a) => {
                let a = self.eval(a, env)?;
                let (v, warning) = value::unary(*op, &a);
                self.warn_opt(warning, e.span);
                v
            }
            ExprKind::Binary(BinaryOp::And, a, b) => {
                Value::Bool(self.eval(a, env)?.to_bool() && self.eval(b, env)?.to_bool())
            }
            ExprKind::Binary(BinaryOp::Or, a, b) => {
                Value::Bool(self.eval(a, env)?.to_bool() || self.eval(b, env)?.to_bool())
            }
            ExprKind::Binary(op, a, b) => {
                let a = self.eval(a, env)?;
                let b = self.eval(b, env)?;
                let mut unlocated = Vec::new();
                let (v, warning) = value::binary_ex(*op, &a, &b, &mut unlocated);
                for w in unlocated {
                    self.warn_bare(w);
                }
                self.warn_opt(warning, e.span);
                v
            }
            ExprKind::Index(a, i) => {
                let a = self.eval(a, env)?;
                let i = self.eval(i, env)?;
                value::index(&a, &i)
            }
            ExprKind::Member(a, name) => {
                let a = self.eval(a, env)?;
                value::member(&a, name)
            }
            ExprKind::FunctionLit(lit) => Value::Function(Rc::new(FunctionValue {
                lit: lit.clone(),
                env: env.clone(),
            })),
            ExprKind::LcFor(..)
            | ExprKind::LcForC { .. }
            | ExprKind::LcEach(_)
            | ExprKind::LcIf(..)
            | ExprKind::LcLet(..) => {
                let mut out = Vec::new();
                self.eval_element(e, env, &mut out)?;
                Value::Vector(Rc::new(out))
            }
            // Handled in tail position by `eval_tail`.
            ExprKind::Ternary(..)
            | ExprKind::Let(..)
            | ExprKind::Echo(..)
            | ExprKind::Assert(..)
            | ExprKind::Call { .. } => self.eval(e, env)?,
        })
    }

    pub(crate) fn warn_opt(&mut self, warning: Option<String>, span: Span) {
        if let Some(w) = warning {
            self.warn(w, span);
        }
    }

    fn range_literal(
        &mut self,
        b: Value,
        s: Option<Value>,
        e: Value,
        literal: bool,
        span: Span,
    ) -> Value {
        match (b, s, e) {
            (Value::Number(b), None, Value::Number(e)) => {
                let (range, warning) = RangeValue::from_pair(b, e);
                if let Some(w) = warning {
                    self.message(super::Message::Diagnostic(Diagnostic::deprecated(
                        w,
                        Some(span),
                    )));
                }
                Value::Range(range)
            }
            (Value::Number(b), Some(Value::Number(s)), Value::Number(e)) if literal => {
                let (range, warning) = RangeValue::from_literal(b, s, e);
                self.warn_opt(warning, span);
                Value::Range(range)
            }
            (Value::Number(b), Some(Value::Number(s)), Value::Number(e)) => {
                Value::Range(RangeValue::new(b, s, e))
            }
            _ => Value::Undef,
        }
    }

    /// Variable lookup: `$` names dynamically, others lexically.
    pub(crate) fn lookup_variable(
        &mut self,
        name: &str,
        env: &Env,
        span: Span,
        warn: bool,
    ) -> Value {
        let found = if is_special(name) {
            self.lookup_special(name)
                .or_else(|| self.special_builtin(name))
        } else {
            env.lookup(name)
        };
        match found {
            Some(v) => v,
            None if env.csg_file && name == "inf" => Value::Number(f64::INFINITY),
            None if env.csg_file && name == "nan" => Value::Number(f64::NAN),
            None => {
                if warn {
                    self.warn(format!("Ignoring unknown variable '{name}'"), span);
                }
                Value::Undef
            }
        }
    }

    /// `$` names the evaluator itself provides.
    fn special_builtin(&self, name: &str) -> Option<Value> {
        match name {
            "$parent_modules" if !self.module_names.is_empty() => {
                Some(Value::Number(self.module_names.len() as f64))
            }
            _ => None,
        }
    }

    fn resolve_callee(&mut self, callee: &Expr, env: &Env) -> EvalResult<Callee> {
        if let ExprKind::Var(name) = &callee.kind {
            return Ok(self.resolve_function_name(name, env, callee.span));
        }
        let v = self.eval(callee, env)?;
        Ok(self.callee_from_value(v, "function", callee.span))
    }

    fn callee_from_value(&mut self, v: Value, name: &str, span: Span) -> Callee {
        match v {
            Value::Function(f) => Callee::User(UserFunction {
                name: Rc::from(name),
                env: f.env.clone(),
                keep: FunctionSource::Literal(f),
            }),
            Value::Undef => {
                self.warn("Can't call function on undefined", span);
                Callee::Nothing
            }
            other => {
                self.warn(
                    format!("Can't call function on {}", other.type_name()),
                    span,
                );
                Callee::Nothing
            }
        }
    }

    /// A call `name(...)`: in each lexical frame, a variable holding a function, then a
    /// function defined there, then the `use`d libraries; then the builtins.
    fn resolve_function_name(&mut self, name: &Rc<str>, env: &Env, span: Span) -> Callee {
        if is_special(name) {
            if let Some(v @ Value::Function(_)) = self.lookup_special(name) {
                return self.callee_from_value(v, name, span);
            }
        } else {
            for frame in env.ancestors() {
                // OpenSCAD 2021.01 looks at a variable holding a function before a named
                // function of the same frame.
                if let Some(v @ Value::Function(_)) = frame.get_local(name) {
                    return self.callee_from_value(v, name, span);
                }
                if let Some(def) = frame.scope.as_ref().and_then(|s| s.function(name)) {
                    return Callee::User(UserFunction {
                        name: name.clone(),
                        keep: FunctionSource::Named(def.clone()),
                        env: frame.clone(),
                    });
                }
                if let Some(f) = self.library_function(frame, name) {
                    return Callee::User(f);
                }
            }
        }
        if functions::is_builtin(name) || matches!(&**name, "parent_module" | "is_undef") {
            return Callee::Builtin(name.clone());
        }
        self.warn(format!("Ignoring unknown function '{name}'"), span);
        Callee::Nothing
    }

    /// A function from a library the frame's file `use`s, with a fresh frame of that library.
    fn library_function(&mut self, frame: &Env, name: &str) -> Option<UserFunction> {
        for lib in &frame.uses {
            if let Some(def) = lib.scope.function(name) {
                let def = def.clone();
                let lib = lib.clone();
                let env = self.library_frame(&lib).ok()?;
                return Some(UserFunction {
                    name: def.name.clone(),
                    keep: FunctionSource::Named(def),
                    env,
                });
            }
        }
        None
    }

    pub(crate) fn eval_args(&mut self, args: &[Argument], env: &Env) -> EvalResult<Vec<ArgValue>> {
        let mut out = Vec::with_capacity(args.len());
        for a in args {
            out.push(ArgValue {
                name: a.name.clone(),
                value: self.eval(&a.value, env)?,
                span: a.span,
            });
        }
        Ok(out)
    }

    /// `let(a = ..., b = a + 1)`: sequential bindings into `frame`.
    pub(crate) fn bind_let(&mut self, args: &[Argument], frame: &Env) -> EvalResult<()> {
        for a in args {
            let Some(name) = &a.name else {
                continue;
            };
            if frame.has_local(name) {
                self.warn(
                    format!(
                        "Ignoring duplicate variable assignment {name} = {}",
                        a.value
                    ),
                    a.span,
                );
                continue;
            }
            let v = self.eval(&a.value, frame)?;
            frame.set(name, v);
        }
        Ok(())
    }

    /// The text of an `echo(...)` line (after `ECHO: `).
    pub(crate) fn echo_text(&mut self, args: &[Argument], env: &Env) -> EvalResult<String> {
        let mut parts = Vec::with_capacity(args.len());
        for a in args {
            let v = self.eval(&a.value, env)?;
            parts.push(match &a.name {
                Some(n) => format!("{n} = {}", v.to_echo_string()),
                None => v.to_echo_string(),
            });
        }
        Ok(parts.join(", "))
    }

    /// `assert(condition, message)`: stops evaluation when the condition is false.
    pub(crate) fn check_assert(
        &mut self,
        args: &[Argument],
        env: &Env,
        span: Span,
    ) -> EvalResult<()> {
        let argv = self.eval_args(args, env)?;
        let cond_expr = args
            .iter()
            .find(|a| a.name.as_deref() == Some("condition"))
            .or_else(|| args.iter().find(|a| a.name.is_none()));
        let cond = super::args::pick(&argv, "condition", 0);
        if cond.map(Value::to_bool).unwrap_or(false) {
            return Ok(());
        }
        let text = cond_expr.map(|a| a.value.to_string()).unwrap_or_default();
        let mut msg = format!("Assertion '{text}' failed");
        if let Some(m) = super::args::pick(&argv, "message", 1) {
            msg.push_str(": ");
            msg.push_str(&m.to_echo_string());
        }
        self.abort(Diagnostic::error(msg, Some(span)))
    }

    /// A builtin function call.
    fn call_builtin(
        &mut self,
        name: &str,
        args: &[Argument],
        env: &Env,
        span: Span,
    ) -> EvalResult<Value> {
        if name == "is_undef" {
            if args.len() != 1 {
                self.warn("is_undef() number of parameters does not match", span);
                return Ok(Value::Undef);
            }
            // Does not warn for an unknown variable.
            let v = match &args[0].value {
                Expr {
                    kind: ExprKind::Var(n),
                    span,
                } => self.lookup_variable(n, env, *span, false),
                e => self.eval(e, env)?,
            };
            return Ok(Value::Bool(matches!(v, Value::Undef)));
        }
        let argv = self.eval_args(args, env)?;
        if name == "parent_module" {
            return Ok(self.parent_module(&argv, span));
        }
        let named: Vec<(Option<Rc<str>>, Value)> =
            argv.into_iter().map(|a| (a.name, a.value)).collect();
        let mut warnings = Vec::new();
        let v = functions::call(name, &named, &mut warnings).unwrap_or(Value::Undef);
        for w in warnings {
            if let Some(limit) = w.strip_prefix(functions::LIMIT_PREFIX) {
                return self.abort(
                    Diagnostic::error(limit.to_string(), Some(span))
                        .with_help("build smaller values; this limit keeps memory bounded"),
                );
            }
            self.warn(w, span);
        }
        if let Value::Vector(items) = &v {
            self.count_elements(items.len(), span)?;
        }
        Ok(v)
    }

    fn parent_module(&mut self, argv: &[ArgValue], span: Span) -> Value {
        let n = match super::args::pick(argv, "n", 0) {
            Some(Value::Number(x)) => *x,
            None => 1.0,
            _ => return Value::Undef,
        };
        let depth = self.module_names.len();
        if n < 0.0 || n as usize >= depth {
            self.warn(
                format!(
                    "Parent module index ({}) greater than the number of modules on the stack",
                    crate::numfmt::echo(n)
                ),
                span,
            );
            return Value::Undef;
        }
        Value::Str(self.module_names[depth - 1 - n as usize].clone())
    }

    /// One vector element, spliced into `out` (list comprehensions produce several).
    fn eval_element(&mut self, e: &Expr, env: &Env, out: &mut Vec<Value>) -> EvalResult<()> {
        match &e.kind {
            ExprKind::LcFor(args, body) => self.lc_for(args, body, env, out),
            ExprKind::LcForC {
                init,
                cond,
                update,
                body,
            } => {
                let mut frame = Rc::new(Frame::child(env));
                self.bind_let(init, &frame)?;
                let mut count = 0usize;
                loop {
                    if !self
                        .with_frame(&frame, |ev| ev.eval(cond, &frame))?
                        .to_bool()
                    {
                        return Ok(());
                    }
                    count += 1;
                    if count > self.options.max_loop {
                        return self.loop_limit_error(e.span);
                    }
                    self.with_frame(&frame, |ev| ev.eval_element(body, &frame, out))?;
                    self.check_vector_len(out.len(), e.span)?;
                    // The updates run in order in the next iteration's frame, which starts
                    // as a copy of this one: each sees the updates before it.
                    let next = Rc::new(Frame::child(env));
                    for (name, v) in frame.vars_snapshot() {
                        next.set(&name, v);
                    }
                    for a in update {
                        if let Some(name) = &a.name {
                            let v = self.with_frame(&next, |ev| ev.eval(&a.value, &next))?;
                            next.set(name, v);
                        }
                    }
                    frame = next;
                }
            }
            ExprKind::LcEach(inner) => {
                let mut items = Vec::new();
                if is_lc(inner) {
                    self.eval_element(inner, env, &mut items)?;
                } else {
                    items.push(self.eval(inner, env)?);
                }
                for v in items {
                    self.splice(v, out, e.span)?;
                }
                Ok(())
            }
            ExprKind::LcIf(cond, then, otherwise) => {
                if self.eval(cond, env)?.to_bool() {
                    self.eval_element(then, env, out)
                } else if let Some(o) = otherwise {
                    self.eval_element(o, env, out)
                } else {
                    Ok(())
                }
            }
            ExprKind::LcLet(args, body) => {
                let frame = Rc::new(Frame::child(env));
                self.bind_let(args, &frame)?;
                self.with_frame(&frame, |ev| ev.eval_element(body, &frame, out))
            }
            _ => {
                out.push(self.eval(e, env)?);
                Ok(())
            }
        }
    }

    /// `each v`: a range, vector or string spliced element by element; undef gives nothing.
    fn splice(&mut self, v: Value, out: &mut Vec<Value>, span: Span) -> EvalResult<()> {
        match v {
            Value::Vector(items) => out.extend(items.iter().cloned()),
            Value::Range(r) => {
                let n = self.range_len_checked(&r, span)?;
                out.extend((0..n).map(|i| Value::Number(r.nth(i))));
            }
            Value::Str(s) => out.extend(s.chars().map(|c| Value::Str(Rc::from(c.to_string())))),
            Value::Undef => {}
            other => out.push(other),
        }
        self.check_vector_len(out.len(), span)
    }

    fn lc_for(
        &mut self,
        args: &[Argument],
        body: &Expr,
        env: &Env,
        out: &mut Vec<Value>,
    ) -> EvalResult<()> {
        let Some((first, rest)) = args.split_first() else {
            return Ok(());
        };
        let iterable = self.eval(&first.value, env)?;
        let Some(name) = first.name.clone() else {
            return Ok(());
        };
        let items = self.iteration_values(iterable, first.span)?;
        for v in items {
            let frame = Rc::new(Frame::child(env));
            frame.set(&name, v);
            self.with_frame(&frame, |ev| {
                if rest.is_empty() {
                    ev.eval_element(body, &frame, out)
                } else {
                    ev.lc_for(rest, body, &frame, out)
                }
            })?;
            self.check_vector_len(out.len(), first.span)?;
        }
        Ok(())
    }

    /// The values a `for` takes from an iterable: range values, vector elements, string
    /// characters; undef none; any other value itself once.
    pub(crate) fn iteration_values(&mut self, v: Value, span: Span) -> EvalResult<Vec<Value>> {
        Ok(match v {
            Value::Range(r) => {
                let n = r.len();
                if n >= self.options.max_loop as u64 {
                    return self.loop_limit_error_count(n, span);
                }
                (0..n).map(|i| Value::Number(r.nth(i))).collect()
            }
            Value::Vector(items) => items.iter().cloned().collect(),
            Value::Str(s) => s
                .chars()
                .map(|c| Value::Str(Rc::from(c.to_string())))
                .collect(),
            Value::Undef => Vec::new(),
            other => vec![other],
        })
    }

    fn range_len_checked(&mut self, r: &RangeValue, span: Span) -> EvalResult<u64> {
        let n = r.len();
        if n >= self.options.max_loop as u64 {
            return self.loop_limit_error_count(n, span);
        }
        Ok(n)
    }

    fn loop_limit_error<T>(&mut self, span: Span) -> EvalResult<T> {
        let n = self.options.max_loop as u64 + 1;
        self.loop_limit_error_count(n, span)
    }

    pub(crate) fn loop_limit_error_count<T>(&mut self, n: u64, span: Span) -> EvalResult<T> {
        self.abort(
            Diagnostic::error(
                format!("Bad range parameter in for statement: too many elements ({n})"),
                Some(span),
            )
            .with_label(format!(
                "a loop may run at most {} times",
                self.options.max_loop - 1
            ))
            .with_help("split the loop, or use a coarser step"),
        )
    }

    /// Counts vector elements made, against the run's budget (memory stays bounded even
    /// when each vector is small but there are very many).
    fn count_elements(&mut self, n: usize, span: Span) -> EvalResult<()> {
        self.elements += n as u64;
        if self.elements > self.options.max_elements {
            return self.abort(
                Diagnostic::error(
                    format!(
                        "the model built more than {} vector elements",
                        self.options.max_elements
                    ),
                    Some(span),
                )
                .with_help("build smaller or fewer lists; this limit keeps memory bounded"),
            );
        }
        Ok(())
    }

    fn check_vector_len(&mut self, n: usize, span: Span) -> EvalResult<()> {
        if n > self.options.max_vector {
            return self.abort(
                Diagnostic::error(
                    format!(
                        "a vector has more than {} elements",
                        self.options.max_vector
                    ),
                    Some(span),
                )
                .with_help("build smaller lists"),
            );
        }
        Ok(())
    }
}

struct TailState {
    pushed: usize,
    depth_added: bool,
}

fn is_lc(e: &Expr) -> bool {
    matches!(
        e.kind,
        ExprKind::LcFor(..)
            | ExprKind::LcForC { .. }
            | ExprKind::LcEach(_)
            | ExprKind::LcIf(..)
            | ExprKind::LcLet(..)
    )
}
