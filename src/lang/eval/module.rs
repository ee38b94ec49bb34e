//! Module instantiation: scopes, user modules, `children()`, and the control modules
//! (`for`, `intersection_for`, `if`, `let`, `echo`, `assert`).
//!
//! Each instantiation yields at most one node, shaped as OpenSCAD's node tree: a user
//! module, `for`, `if`, `let` and `children()` give a `group`, `intersection_for` an
//! `intersection`.

use super::args::{ArgValue, is_literal, pick};
use super::frame::{Env, Frame, ModuleCall};
use super::{EvalResult, Evaluator};
use crate::csg::{AttrValue, Node, NodeKind};
use crate::lang::ast::{Argument, Instantiation, InstantiationKind, ModuleDef, Program, Scope};
use crate::lang::diag::Diagnostic;
use crate::lang::value::Value;
use crate::span::Span;
use std::rc::Rc;

/// Constructs outside the subset: named in an error, never silently dropped.
pub(crate) const UNSUPPORTED_MODULES: &[&str] = &[
    "hull",
    "minkowski",
    "offset",
    "projection",
    "text",
    "import",
    "surface",
    "resize",
    "roof",
    "fill",
    "import_stl",
    "import_dxf",
    "import_off",
    "dxf_linear_extrude",
    "dxf_rotate_extrude",
];

impl Evaluator<'_> {
    /// A scope's assignments into `frame`, in order, then its instantiations.
    pub(crate) fn instantiate_scope_in(
        &mut self,
        scope: &Rc<Scope>,
        frame: Env,
    ) -> EvalResult<Vec<Node>> {
        self.with_frame(&frame, |ev| {
            ev.assign_all(scope, &frame)?;
            ev.instantiate_list(&scope.instantiations, &frame)
        })
    }

    fn assign_all(&mut self, scope: &Scope, frame: &Env) -> EvalResult<()> {
        for a in &scope.assignments {
            let v = self.eval(&a.value, frame)?;
            frame.set(&a.name, v);
        }
        Ok(())
    }

    fn instantiate_list(&mut self, list: &[Instantiation], frame: &Env) -> EvalResult<Vec<Node>> {
        let mut out = Vec::with_capacity(list.len());
        for inst in list {
            if let Some(node) = self.instantiate(inst, frame)? {
                out.push(node);
            }
        }
        Ok(out)
    }

    /// A child block in a scope of its own under `env`.
    pub(crate) fn instantiate_child_scope(
        &mut self,
        scope: &Rc<Scope>,
        env: &Env,
    ) -> EvalResult<Vec<Node>> {
        if scope.assignments.is_empty() && scope.instantiations.is_empty() {
            return Ok(Vec::new());
        }
        let frame = Rc::new(Frame::with_scope(env, scope));
        self.instantiate_scope_in(scope, frame)
    }

    fn instantiate(&mut self, inst: &Instantiation, env: &Env) -> EvalResult<Option<Node>> {
        let node = match &inst.kind {
            InstantiationKind::IfElse {
                cond,
                then,
                otherwise,
            } => {
                let branch = if self.eval(cond, env)?.to_bool() {
                    Some(then)
                } else {
                    otherwise.as_ref()
                };
                match branch {
                    Some(scope) => {
                        let children = self.instantiate_child_scope(scope, env)?;
                        Some(self.node(NodeKind::Group, children, inst.span)?)
                    }
                    None => None,
                }
            }
            InstantiationKind::Call {
                name,
                name_span,
                args,
                children,
            } => self.call_module(name, *name_span, args, children, env, inst.span)?,
        };
        let Some(mut node) = node else {
            return Ok(None);
        };
        node.modifiers.highlight |= inst.modifiers.highlight;
        node.modifiers.background |= inst.modifiers.background;
        if inst.modifiers.root {
            self.root_marks += 1;
            if self.root_marks == 1 {
                self.root = Some(node.clone());
            } else {
                self.warn("More than one Root Modifier (!)", inst.span);
            }
        }
        Ok(Some(node))
    }

    /// A node with children, counted against the tree-size limit.
    pub(crate) fn node(
        &mut self,
        kind: NodeKind,
        children: Vec<Node>,
        span: Span,
    ) -> EvalResult<Node> {
        self.count_nodes(1, span)?;
        Ok(Node::new(kind, span).with_children(children))
    }

    fn call_module(
        &mut self,
        name: &Rc<str>,
        name_span: Span,
        args: &[Argument],
        children: &Rc<Scope>,
        env: &Env,
        span: Span,
    ) -> EvalResult<Option<Node>> {
        match &**name {
            "for" => {
                return self
                    .for_module(args, children, env, span, NodeKind::Group)
                    .map(Some);
            }
            "intersection_for" => {
                return self
                    .for_module(args, children, env, span, NodeKind::Intersection)
                    .map(Some);
            }
            "let" => {
                let frame = Rc::new(Frame::child(env));
                self.bind_let(args, &frame)?;
                let nodes =
                    self.with_frame(&frame, |ev| ev.instantiate_child_scope(children, &frame))?;
                return self.node(NodeKind::Group, nodes, span).map(Some);
            }
            "echo" => {
                let text = self.echo_text(args, env)?;
                self.echo(text);
                return self.group_if_any(children, env, span);
            }
            "assert" => {
                self.check_assert(args, env, span)?;
                return self.group_if_any(children, env, span);
            }
            "children" => return self.children_module(args, env, span),
            _ => {}
        }
        if let Some((def, def_env)) = self.find_module(name, env)? {
            return self
                .call_user_module(&def, &def_env, args, children, env, span)
                .map(Some);
        }
        if let Some(kind) = super::scene::scene_kind(name) {
            self.scene_statement(kind, name, name_span, args, env, span)?;
            return Ok(None);
        }
        if UNSUPPORTED_MODULES.contains(&&**name) {
            self.error(
                Diagnostic::error(
                    format!(
                        "unsupported construct `{name}`: csgkit reads the CSG subset of OpenSCAD"
                    ),
                    Some(name_span),
                )
                .with_label("not in the supported subset")
                .with_help(
                    "the subset is cube sphere cylinder polyhedron square circle polygon \
                     linear_extrude rotate_extrude, transforms, color and the booleans",
                ),
            );
            return Ok(None);
        }
        if super::geometry::is_geometry_module(name) {
            return self
                .call_geometry_module(name, args, children, env, span)
                .map(Some);
        }
        self.warn(format!("Ignoring unknown module '{name}'"), name_span);
        Ok(None)
    }

    /// `echo`/`assert` with children: a group only if the children made geometry.
    fn group_if_any(
        &mut self,
        children: &Rc<Scope>,
        env: &Env,
        span: Span,
    ) -> EvalResult<Option<Node>> {
        let nodes = self.instantiate_child_scope(children, env)?;
        if nodes.is_empty() {
            Ok(None)
        } else {
            self.node(NodeKind::Group, nodes, span).map(Some)
        }
    }

    /// The user module `name` visible from `env`, with the frame it was defined in.
    fn find_module(&mut self, name: &str, env: &Env) -> EvalResult<Option<(Rc<ModuleDef>, Env)>> {
        for frame in env.ancestors() {
            if let Some(def) = frame.scope.as_ref().and_then(|s| s.module(name)) {
                return Ok(Some((def.clone(), frame.clone())));
            }
            for lib in &frame.uses {
                if let Some(def) = lib.scope.module(name) {
                    let def = def.clone();
                    let lib = lib.clone();
                    let lib_env = self.library_frame(&lib)?;
                    return Ok(Some((def, lib_env)));
                }
            }
        }
        Ok(None)
    }

    /// A fresh top-level frame of a `use`d library, its assignments evaluated.
    pub(crate) fn library_frame(&mut self, lib: &Rc<Program>) -> EvalResult<Env> {
        let builtins = self.dyn_stack[0].clone();
        let frame = Rc::new(Frame {
            uses: lib.uses.clone(),
            ..Frame::with_scope(&builtins, &lib.scope)
        });
        self.with_frame(&frame, |ev| ev.assign_all(&lib.scope, &frame))?;
        Ok(frame)
    }

    fn call_user_module(
        &mut self,
        def: &Rc<ModuleDef>,
        def_env: &Env,
        args: &[Argument],
        children: &Rc<Scope>,
        caller: &Env,
        span: Span,
    ) -> EvalResult<Node> {
        let argv = self.eval_args(args, caller)?;
        let (attrs, attr_spans) = attributes(&argv);
        let frame = Frame {
            module: Some(ModuleCall {
                name: def.name.clone(),
                children: children.clone(),
                caller: caller.clone(),
            }),
            ..Frame::with_scope(def_env, &def.body)
        };
        frame.set(
            &Rc::from("$children"),
            Value::Number(children.instantiations.len() as f64),
        );
        self.bind_params(&def.params, argv, def_env, &frame, span)?;
        for a in &def.body.assignments {
            if def.params.iter().any(|p| p.name == a.name) && is_literal(&a.value.kind) {
                self.warn(
                    format!(
                        "Module {}: Parameter {} is overwritten with a literal",
                        def.name, a.name
                    ),
                    a.span,
                );
            }
        }
        self.module_depth += 1;
        if self.module_depth > self.options.max_module_depth {
            return self.recursion_error_module(&def.name, span);
        }
        self.module_names.push(def.name.clone());
        let nodes = self.instantiate_scope_in(&def.body, Rc::new(frame));
        self.module_names.pop();
        self.module_depth -= 1;
        let mut node = self.node(NodeKind::Group, nodes?, span)?;
        node.attrs = attrs;
        node.attr_spans = attr_spans;
        Ok(node)
    }

    fn recursion_error_module<T>(&mut self, name: &str, span: Span) -> EvalResult<T> {
        self.abort(
            Diagnostic::error(
                format!("Recursion detected calling module '{name}'"),
                Some(span),
            )
            .with_label(format!(
                "more than {} nested module calls",
                self.options.max_module_depth
            ))
            .with_help("build deep structures with `for` loops instead of recursion"),
        )
    }

    /// `for` and `intersection_for`: nested loops over the arguments, the body
    /// instantiated once per combination, every iteration's nodes under one node.
    fn for_module(
        &mut self,
        args: &[Argument],
        children: &Rc<Scope>,
        env: &Env,
        span: Span,
        kind: NodeKind,
    ) -> EvalResult<Node> {
        let mut nodes = Vec::new();
        if !args.is_empty() {
            self.for_loop(args, children, env, &mut nodes)?;
        }
        self.node(kind, nodes, span)
    }

    fn for_loop(
        &mut self,
        args: &[Argument],
        body: &Rc<Scope>,
        env: &Env,
        out: &mut Vec<Node>,
    ) -> EvalResult<()> {
        let Some((first, rest)) = args.split_first() else {
            out.extend(self.instantiate_child_scope(body, env)?);
            return Ok(());
        };
        let iterable = self.eval(&first.value, env)?;
        let Some(name) = first.name.clone() else {
            return self.for_loop(rest, body, env, out);
        };
        for v in self.iteration_values(iterable, first.span)? {
            let frame = Rc::new(Frame::child(env));
            frame.set(&name, v);
            self.with_frame(&frame, |ev| ev.for_loop(rest, body, &frame, out))?;
        }
        Ok(())
    }

    /// `children()`, `children(i)`, `children([i, j])`, `children([a:b])`.
    fn children_module(
        &mut self,
        args: &[Argument],
        env: &Env,
        span: Span,
    ) -> EvalResult<Option<Node>> {
        let Some(call) = env.enclosing_module() else {
            return Ok(None);
        };
        let scope = call.children.clone();
        let caller = call.caller.clone();
        let argv = self.eval_args(args, env)?;
        let count = scope.instantiations.len();
        let selector = pick(&argv, "index", 0).cloned();
        let indices: Vec<usize> = match selector {
            None => (0..count).collect(),
            Some(Value::Number(i)) => {
                return match self.child_index(i, count) {
                    Some(i) => {
                        let mut nodes = self.instantiate_children(&scope, &caller, &[i])?;
                        Ok(nodes.pop())
                    }
                    None => Ok(None),
                };
            }
            Some(Value::Vector(items)) => items
                .iter()
                .filter_map(|v| match v {
                    Value::Number(i) => self.child_index(*i, count),
                    _ => None,
                })
                .collect(),
            Some(Value::Range(r)) => {
                let n = r.len();
                if n >= self.options.max_loop as u64 {
                    return self.loop_limit_error_count(n, span);
                }
                (0..n)
                    .filter_map(|k| self.child_index(r.nth(k), count))
                    .collect()
            }
            Some(other) => {
                self.warn(
                    format!(
                        "Bad parameter type ({}) for children, only accept: empty, number, vector, range",
                        other.to_echo_string()
                    ),
                    span,
                );
                return Ok(None);
            }
        };
        let nodes = self.instantiate_children(&scope, &caller, &indices)?;
        self.node(NodeKind::Group, nodes, span).map(Some)
    }

    fn child_index(&mut self, i: f64, count: usize) -> Option<usize> {
        let idx = i.trunc();
        if idx < 0.0 {
            self.warn_bare(format!(
                "Negative children index ({}) not allowed",
                crate::numfmt::echo(idx)
            ));
            None
        } else if (idx as usize) < count {
            Some(idx as usize)
        } else {
            self.warn_bare(format!(
                "Children index ({}) out of bounds ({count} children)",
                crate::numfmt::echo(idx)
            ));
            None
        }
    }

    /// The chosen instantiations of a module's child block, its assignments re-run in a
    /// fresh frame under the caller's.
    fn instantiate_children(
        &mut self,
        scope: &Rc<Scope>,
        caller: &Env,
        indices: &[usize],
    ) -> EvalResult<Vec<Node>> {
        let frame = Rc::new(Frame::with_scope(caller, scope));
        self.with_frame(&frame, |ev| {
            ev.assign_all(scope, &frame)?;
            let mut out = Vec::with_capacity(indices.len());
            for &i in indices {
                if let Some(n) = ev.instantiate(&scope.instantiations[i], &frame)? {
                    out.push(n);
                }
            }
            Ok(out)
        })
    }

    fn call_geometry_module(
        &mut self,
        name: &str,
        args: &[Argument],
        children: &Rc<Scope>,
        env: &Env,
        span: Span,
    ) -> EvalResult<Node> {
        let argv = self.eval_args(args, env)?;
        // `$` arguments are dynamic for this module and everything beneath it, except
        // under the booleans and `group`, which OpenSCAD 2021.01 instantiates in the
        // caller's context.
        let frame = Rc::new(Frame::child(env));
        let propagates = !matches!(name, "union" | "difference" | "intersection" | "group");
        for a in argv.iter().filter(|_| propagates) {
            if let Some(n) = a.name.as_ref().filter(|n| n.starts_with('$')) {
                frame.set(n, a.value.clone());
            }
        }
        let (attrs, attr_spans) = attributes(&argv);
        self.with_frame(&frame, |ev| {
            let kind = ev.geometry_kind(name, &argv, span)?;
            let nodes = if super::geometry::takes_children(&kind) {
                ev.geometry_parents.push(super::geometry::static_name(name));
                let nodes = ev.instantiate_child_scope(children, &frame);
                ev.geometry_parents.pop();
                nodes?
            } else {
                Vec::new()
            };
            let mut node = ev.node(kind, nodes, span)?;
            node.attrs = attrs;
            node.attr_spans = attr_spans;
            Ok(node)
        })
    }
}

/// `$name = value` arguments other than the tessellation settings: attributes of the node,
/// and where each was written.
fn attributes(args: &[ArgValue]) -> (Vec<(String, AttrValue)>, Vec<Span>) {
    args.iter()
        .filter_map(|a| {
            let n = a.name.as_ref()?;
            (n.starts_with('$') && !matches!(&**n, "$fn" | "$fa" | "$fs"))
                .then(|| ((n.to_string(), attr_value(&a.value)), a.span))
        })
        .unzip()
}

pub(crate) fn attr_value(v: &Value) -> AttrValue {
    match v {
        Value::Bool(b) => AttrValue::Bool(*b),
        Value::Number(x) => AttrValue::Number(*x),
        Value::Str(s) => AttrValue::Str(s.to_string()),
        Value::Vector(items) => AttrValue::List(items.iter().map(attr_value).collect()),
        Value::Range(r) => AttrValue::List(
            (0..r.len().min(1 << 16))
                .map(|i| AttrValue::Number(r.nth(i)))
                .collect(),
        ),
        Value::Undef | Value::Function(_) => AttrValue::Undef,
    }
}
