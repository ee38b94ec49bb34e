//! Statements, arranged into [`Scope`]s as OpenSCAD's `parser.y` arranges them into
//! `LocalScope`s: assignments in source order, a reassignment replacing the earlier
//! expression in place (with OpenSCAD's "was assigned on line N but was overwritten"
//! warning), function and module definitions hoisted (a later one of the same name
//! replaces the earlier), and instantiations in order. Anonymous `{…}` blocks add their
//! contents to the enclosing scope; each instantiation's children and each `if`/`else`
//! branch is a scope of its own. `*` drops an instantiation here; `! # %` set modifiers.
//!
//! Error recovery: a failed statement is skipped up to the next `;` (or past the `{…}`
//! block it opened, or up to the `}` that closes the enclosing block); a missing `;` at
//! the end of a line is reported and then assumed.

use super::{PResult, Parser};
use crate::lang::ast::{
    Assignment, FunctionDef, Instantiation, InstantiationKind, Modifiers, ModuleDef, Scope,
};
use crate::lang::diag::Diagnostic;
use crate::lang::lexer::TokenKind as T;
use crate::span::Span;
use std::collections::HashMap;
use std::rc::Rc;

/// Where a statement sits: what it may be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Mode {
    /// The top level of a file: everything, including `use`.
    Top,
    /// A module body or a block inside one: definitions allowed, `use` not.
    Body,
    /// Children of an instantiation or `if`: assignments and instantiations only.
    Child,
}

/// A scope being built, with indexes for replacing by name.
#[derive(Default)]
struct ScopeBuilder {
    scope: Scope,
    vars: HashMap<Rc<str>, usize>,
    /// Span of the latest (re)assignment of each variable (the AST keeps the first's).
    latest: Vec<Span>,
    functions: HashMap<Rc<str>, usize>,
    modules: HashMap<Rc<str>, usize>,
}

impl ScopeBuilder {
    fn add_function(&mut self, f: FunctionDef) {
        match self.functions.get(&f.name) {
            Some(&i) => self.scope.functions[i] = Rc::new(f),
            None => {
                self.functions
                    .insert(f.name.clone(), self.scope.functions.len());
                self.scope.functions.push(Rc::new(f));
            }
        }
    }

    fn add_module(&mut self, m: ModuleDef) {
        match self.modules.get(&m.name) {
            Some(&i) => self.scope.modules[i] = Rc::new(m),
            None => {
                self.modules
                    .insert(m.name.clone(), self.scope.modules.len());
                self.scope.modules.push(Rc::new(m));
            }
        }
    }
}

/// Tokens after which a missing `;` at a line end is assumed (they begin a statement).
fn starts_statement(k: &T) -> bool {
    matches!(
        k,
        T::Ident(_)
            | T::Module
            | T::Function
            | T::If
            | T::For
            | T::Let
            | T::Assert
            | T::Echo
            | T::Each
            | T::Bang
            | T::Hash
            | T::Percent
            | T::Star
            | T::LBrace
            | T::RBrace
            | T::Use(_)
            | T::Eof
            | T::Eot
    )
}

impl Parser<'_, '_> {
    /// The top-level scope of the file.
    pub(super) fn parse_top(&mut self) -> Scope {
        let mut sb = ScopeBuilder::default();
        self.statements(&mut sb, Mode::Top);
        sb.scope
    }

    /// Statements until end of file or the `}` closing the current block (not consumed).
    fn statements(&mut self, sb: &mut ScopeBuilder, mode: Mode) {
        loop {
            if self.aborted {
                return;
            }
            match self.kind() {
                T::Eof => return,
                T::RBrace if mode == Mode::Top => {
                    self.fail("unmatched `}`");
                    self.bump();
                    continue;
                }
                T::RBrace => return,
                _ => {}
            }
            let before = self.seq();
            if self.statement(sb, mode).is_err() {
                self.recover();
                if self.seq() == before && !matches!(self.kind(), T::RBrace | T::Eof) {
                    self.bump();
                }
            }
        }
    }

    /// Skips to a point where parsing can resume: after the next `;` at this level, after a
    /// `{…}` block opened while skipping, or before a `}` that closes the enclosing block.
    fn recover(&mut self) {
        let mut depth = 0usize;
        loop {
            if self.aborted {
                return;
            }
            match self.kind() {
                T::Eof => return,
                T::Semi => {
                    self.bump();
                    if depth == 0 {
                        return;
                    }
                }
                T::LBrace => {
                    self.bump();
                    depth += 1;
                }
                T::RBrace => {
                    if depth == 0 {
                        return;
                    }
                    self.bump();
                    depth -= 1;
                    if depth == 0 {
                        return;
                    }
                }
                _ => {
                    self.bump();
                }
            }
        }
    }

    fn statement(&mut self, sb: &mut ScopeBuilder, mode: Mode) -> PResult<()> {
        let assign = matches!(self.kind_at(1), T::Assign);
        match self.kind() {
            T::Semi => {
                self.bump();
                Ok(())
            }
            T::LBrace => self.block(sb, mode, true),
            T::Use(_) if mode == Mode::Top => {
                self.use_statement();
                Ok(())
            }
            T::Use(_) => Err(self.fail_help(
                "expected a statement",
                Some("`use <...>` is only allowed at the top level of a file".into()),
            )),
            T::Module | T::Function if mode == Mode::Child => Err(self.fail_help(
                "expected an assignment or a module instantiation",
                Some(
                    "module and function definitions are not allowed among the children of a \
                     module instantiation or `if`; define it at the top level or in a module body"
                        .into(),
                ),
            )),
            T::Module => self.module_def(sb),
            T::Function => self.function_def(sb),
            T::Ident(_) if assign => self.assignment(sb),
            T::Eot if mode != Mode::Child => {
                self.bump();
                self.file_ended = true;
                Ok(())
            }
            _ => {
                if let Some(inst) = self.instantiation()? {
                    sb.scope.instantiations.push(inst);
                }
                Ok(())
            }
        }
    }

    /// `{ statements }`, adding to the current scope; `nested` counts a level of nesting
    /// (a child block does not: its instantiation did).
    fn block(&mut self, sb: &mut ScopeBuilder, mode: Mode, nested: bool) -> PResult<()> {
        let open = self.bump().span;
        if nested {
            self.enter()?;
        }
        let inner = if mode == Mode::Top { Mode::Body } else { mode };
        self.statements(sb, inner);
        if nested {
            self.leave();
        }
        if self.at(&T::RBrace) {
            self.bump();
            return Ok(());
        }
        let line = self.sess.sources.line(open);
        Err(self.fail_help(
            "expected `}`",
            Some(format!("the `{{` on line {line} is not closed")),
        ))
    }

    #[inline(never)]
    fn use_statement(&mut self) {
        let t = self.bump();
        let T::Use(path) = t.kind else { return };
        match self.sess.resolve(t.span.file, &path, &[]) {
            Some(canon) => {
                if !self.uses.contains(&canon) {
                    self.uses.push(canon);
                }
            }
            None => {
                let help = self.sess.search_help(t.span.file, &path);
                self.report(
                    Diagnostic::warning(format!("Can't open library '{path}'."), None)
                        .with_help(help),
                );
            }
        }
    }

    /// `name = expr ;`
    #[inline(never)]
    fn assignment(&mut self, sb: &mut ScopeBuilder) -> PResult<()> {
        let t = self.bump();
        let T::Ident(name) = t.kind else {
            return Ok(());
        };
        self.bump();
        let value = self.expr()?;
        self.expect_semi()?;
        let span = t.span.to(self.prev);
        match sb.vars.get(&name) {
            Some(&i) => {
                let prev = sb.latest[i];
                if let Some(msg) = self.reassign_warning(&name, prev, span) {
                    self.report(Diagnostic::warning(msg, Some(span)));
                }
                sb.scope.assignments[i].value = value.e;
                sb.latest[i] = span;
            }
            None => {
                sb.vars.insert(name.clone(), sb.scope.assignments.len());
                sb.latest.push(span);
                sb.scope.assignments.push(Assignment {
                    name,
                    value: value.e,
                    span,
                });
            }
        }
        Ok(())
    }

    /// OpenSCAD 2021.01's warning for a reassignment (`parser.y`, `handle_assignment`):
    /// both in the main file; or in one other file on different lines; or a main-file
    /// variable overwritten from an included file. Nothing after EOT (command line).
    fn reassign_warning(&mut self, name: &str, prev: Span, cur: Span) -> Option<String> {
        if self.file_ended {
            return None;
        }
        let prev_line = self.sess.sources.line(prev);
        let prev_main = self.sess.is_main(prev.file);
        if prev_main && self.sess.is_main(cur.file) {
            return Some(format!(
                "{name} was assigned on line {prev_line} but was overwritten"
            ));
        }
        let same_file = self.sess.canon_of(prev.file) == self.sess.canon_of(cur.file);
        if (same_file && prev_line != self.sess.sources.line(cur)) || (!same_file && prev_main) {
            let file = self.sess.relative_name(prev.file);
            return Some(format!(
                "{name} was assigned on line {prev_line} of \"{file}\" but was overwritten"
            ));
        }
        None
    }

    /// An empty span just after the last consumed token.
    fn after_prev(&self) -> Span {
        Span::new(
            self.prev.file,
            self.prev.end as usize,
            self.prev.end as usize,
        )
    }

    /// `;`, or an error; at a line end before a new statement the `;` is assumed.
    fn expect_semi(&mut self) -> PResult<()> {
        if self.eat(&T::Semi) {
            return Ok(());
        }
        let t = self.tok();
        let at_end = matches!(t.kind, T::Eof | T::RBrace);
        let assume = at_end || (t.newline_before && starts_statement(&t.kind));
        // Where the `;` is missing: right after the previous token when it is assumed.
        let span = if assume { self.after_prev() } else { t.span };
        let f = self.fail_at(span, "expected `;`", None);
        if assume && !self.aborted {
            Ok(())
        } else {
            Err(f)
        }
    }

    /// `module name(params) statement`
    #[inline(never)]
    fn module_def(&mut self, sb: &mut ScopeBuilder) -> PResult<()> {
        let start = self.bump().span;
        let T::Ident(name) = self.kind() else {
            return Err(self.fail("expected a module name"));
        };
        let name = name.clone();
        self.bump();
        self.expect(&T::LParen)?;
        let (params, _) = self.parameters()?;
        self.expect(&T::RParen)?;
        let mut body = ScopeBuilder::default();
        self.enter()?;
        let r = if self.at(&T::LBrace) {
            self.block(&mut body, Mode::Body, false)
        } else {
            self.statement(&mut body, Mode::Body)
        };
        self.leave();
        r?;
        sb.add_module(ModuleDef {
            name,
            params,
            body: Rc::new(body.scope),
            span: start.to(self.prev),
        });
        Ok(())
    }

    /// `function name(params) = expr ;`
    #[inline(never)]
    fn function_def(&mut self, sb: &mut ScopeBuilder) -> PResult<()> {
        let start = self.bump().span;
        let T::Ident(name) = self.kind() else {
            return Err(self.fail("expected a function name"));
        };
        let name = name.clone();
        self.bump();
        self.expect(&T::LParen)?;
        let (params, _) = self.parameters()?;
        self.expect(&T::RParen)?;
        if !self.at(&T::Assign) {
            return Err(self.fail_help(
                "expected `=`",
                Some(
                    "a function definition reads `function name(parameters) = expression;`".into(),
                ),
            ));
        }
        self.bump();
        let body = self.expr()?;
        self.expect_semi()?;
        sb.add_function(FunctionDef {
            name,
            params,
            body: body.e,
            span: start.to(self.prev),
        });
        Ok(())
    }

    /// A module instantiation or `if`, after any modifiers; `None` when disabled by `*`.
    fn instantiation(&mut self) -> PResult<Option<Instantiation>> {
        let start = self.span();
        let mut modifiers = Modifiers::default();
        let mut disabled = false;
        let mut any = false;
        loop {
            match self.kind() {
                T::Bang => modifiers.root = true,
                T::Hash => modifiers.highlight = true,
                T::Percent => modifiers.background = true,
                T::Star => disabled = true,
                _ => break,
            }
            any = true;
            self.bump();
        }
        self.enter()?;
        let kind = match self.kind() {
            T::If => self.if_else(),
            T::Ident(_) | T::For | T::Let | T::Assert | T::Echo | T::Each => {
                self.call_instantiation()
            }
            _ if any => Err(self.fail("expected a module instantiation")),
            _ => Err(self.fail("expected a statement")),
        };
        self.leave();
        let kind = kind?;
        Ok((!disabled).then(|| Instantiation {
            kind,
            modifiers,
            span: start.to(self.prev),
        }))
    }

    /// `name(args) child_statement`
    #[inline(never)]
    fn call_instantiation(&mut self) -> PResult<InstantiationKind> {
        let t = self.bump();
        let name: Rc<str> = match t.kind {
            T::Ident(n) => n,
            other => Rc::from(other.text()),
        };
        if !self.at(&T::LParen) {
            let help = "a statement is an assignment `name = value;` or a module instantiation `name(...);`";
            return Err(self.fail_help("expected `(`", Some(help.into())));
        }
        self.bump();
        let (args, _) = self.arguments(false)?;
        self.expect(&T::RParen)?;
        let children = self.child_statement()?;
        Ok(InstantiationKind::Call {
            name,
            name_span: t.span,
            args,
            children,
        })
    }

    /// Reports "expected `;`" where a child statement should be; assumes the `;` at a line end.
    fn missing_child_semi(&mut self) -> PResult<()> {
        let t = self.tok();
        let assume = t.newline_before || matches!(t.kind, T::Eof | T::RBrace);
        let span = if assume { self.after_prev() } else { t.span };
        let f = self.fail_at(
            span,
            "expected `;` or a child statement",
            Some("end the module instantiation with `;`, or give it children".into()),
        );
        if assume && !self.aborted {
            Ok(())
        } else {
            Err(f)
        }
    }

    /// `if (cond) child_statement [else child_statement]` (a dangling `else` binds innermost).
    #[inline(never)]
    fn if_else(&mut self) -> PResult<InstantiationKind> {
        self.bump();
        self.expect(&T::LParen)?;
        let cond = self.expr()?;
        self.expect(&T::RParen)?;
        let then = self.child_statement()?;
        let otherwise = if self.eat(&T::Else) {
            Some(self.child_statement()?)
        } else {
            None
        };
        Ok(InstantiationKind::IfElse {
            cond: cond.e,
            then,
            otherwise,
        })
    }

    /// `;`, `{ children }` or one instantiation, as a scope of its own.
    fn child_statement(&mut self) -> PResult<Rc<Scope>> {
        // Boxed: this frame is on the recursion path of nested instantiations.
        let mut sb = Box::<ScopeBuilder>::default();
        let assign = matches!(self.kind_at(1), T::Assign);
        match self.kind() {
            T::Semi => {
                self.bump();
            }
            T::LBrace => self.block(&mut sb, Mode::Child, false)?,
            // Most likely a forgotten `;` before the next statement.
            T::Ident(_) if assign => self.missing_child_semi()?,
            T::Module | T::Function | T::Eof | T::RBrace | T::Use(_) | T::Eot => {
                self.missing_child_semi()?
            }
            _ => {
                if let Some(inst) = self.instantiation()? {
                    sb.scope.instantiations.push(inst);
                }
            }
        }
        Ok(Rc::new(sb.scope))
    }
}
