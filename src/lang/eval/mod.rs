//! The evaluator: runs a parsed program and builds the boolean tree (`csg::Tree`).
//!
//! OpenSCAD's evaluation model (reference/openscad-language.md §1.4–1.6): in every scope
//! all assignments are evaluated first, in order, then the instantiations; functions and
//! modules are hoisted; ordinary names are lexical, `$` names dynamic (a stack of live
//! frames); function calls in tail position run iteratively. Echo lines and warnings are
//! collected as [`Message`]s in the order OpenSCAD prints them. Limits on recursion,
//! loop length, `children()` and tree size end evaluation with an error, never a crash.
//! Knows nothing of meshing, rendering or files.

mod args;
mod colors;
mod expr;
mod frame;
mod geometry;
mod module;
mod scene;

pub use frame::{Env, Frame};

use super::ast::Program;
use super::diag::Diagnostic;
use super::value::Value;
use crate::csg::{Node, SceneStatement, Tree};
use crate::span::Span;
use std::rc::Rc;

/// What a run prints, in order: `ECHO:` lines and diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    /// The text after `ECHO: `.
    Echo(String),
    Diagnostic(Diagnostic),
    /// A continuation line printed as it is (OpenSCAD prints some messages over two lines).
    Raw(String),
    /// A warning OpenSCAD prints that does not apply to csgkit: its unknown-module warning
    /// for the scene statements `light` and `camera`, which csgkit understands, and its
    /// "Viewall and autocenter disabled" note when `$vp*` are set. Written to the echo file
    /// (so it matches OpenSCAD's), not shown as a warning.
    OpenScadOnly(Diagnostic),
}

/// Limits and run-mode settings.
#[derive(Debug, Clone)]
pub struct EvalOptions {
    /// Value of `$preview` (OpenSCAD: true for `.csg`/echo export, false for rendered exports).
    pub preview: bool,
    /// The root file is OpenSCAD's `.csg` export (`inf`/`nan` read as IEEE values).
    pub csg_file: bool,
    /// Nested (non-tail) user function calls.
    pub max_call_depth: usize,
    /// Nested module instantiations.
    pub max_module_depth: usize,
    /// Iterations of one loop (OpenSCAD refuses a `for` of 1,000,000 or more).
    pub max_loop: usize,
    /// Iterations of one tail-recursive function call chain.
    pub max_tail_calls: usize,
    /// Nodes in the evaluated tree.
    pub max_nodes: usize,
    /// Elements of one vector built by a list comprehension.
    pub max_vector: usize,
    /// Messages kept (echo floods are cut with a note; errors are always kept).
    pub max_messages: usize,
    /// Vector elements built in one run, all vectors together.
    pub max_elements: u64,
}

impl Default for EvalOptions {
    fn default() -> EvalOptions {
        EvalOptions {
            preview: true,
            csg_file: false,
            max_call_depth: 10_000,
            max_module_depth: 10_000,
            max_loop: 1_000_000,
            max_tail_calls: 1_000_000,
            max_nodes: 5_000_000,
            max_vector: 10_000_000,
            max_messages: 100_000,
            max_elements: 100_000_000,
        }
    }
}

/// The result of a run: the tree (possibly partial if `failed`) and what was printed.
#[derive(Debug, Clone, Default)]
pub struct Evaluation {
    pub tree: Tree,
    pub messages: Vec<Message>,
    /// An error stopped evaluation or made the result unusable.
    pub failed: bool,
}

/// Stack size for the thread that runs evaluation: deep (non-tail) recursion is bounded
/// by `max_call_depth`, and this leaves room for it.
pub const EVAL_STACK_BYTES: usize = 1 << 30;

/// Marker: evaluation stopped; the error is already in the messages.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Abort;

pub(crate) type EvalResult<T> = Result<T, Abort>;

pub(crate) struct Evaluator<'o> {
    options: &'o EvalOptions,
    messages: Vec<Message>,
    /// Live frames in creation order: the dynamic scope of `$` names.
    dyn_stack: Vec<Env>,
    call_depth: usize,
    module_depth: usize,
    /// Names of the user modules being instantiated (`parent_module`, `$parent_modules`).
    module_names: Vec<Rc<str>>,
    nodes: usize,
    /// Vector elements built so far.
    elements: u64,
    /// The node marked `!`, if any.
    root: Option<Node>,
    root_marks: usize,
    failed: bool,
    /// `light(...)`, `camera(...)` and `$vp*` statements met so far.
    scene: Vec<SceneStatement>,
    /// The geometry modules whose children are being instantiated, outermost first.
    geometry_parents: Vec<&'static str>,
}

/// Evaluates a parsed program to its tree.
///
/// Deep recursion in the model recurses here too: call this on a thread with
/// [`EVAL_STACK_BYTES`] of stack (as `lang::run_file` does).
pub fn evaluate(program: &Program, options: &EvalOptions) -> Evaluation {
    let mut ev = Evaluator::new(options);
    let roots = ev.run(program);
    let tree = Tree {
        roots: match ev.root.take() {
            Some(root) => vec![root],
            None => roots,
        },
        scene: std::mem::take(&mut ev.scene),
    };
    Evaluation {
        tree,
        messages: ev.messages,
        failed: ev.failed,
    }
}

impl<'o> Evaluator<'o> {
    fn new(options: &'o EvalOptions) -> Evaluator<'o> {
        Evaluator {
            options,
            messages: Vec::new(),
            dyn_stack: Vec::new(),
            call_depth: 0,
            module_depth: 0,
            module_names: Vec::new(),
            nodes: 0,
            elements: 0,
            root: None,
            root_marks: 0,
            failed: false,
            scene: Vec::new(),
            geometry_parents: Vec::new(),
        }
    }

    /// The frame of builtin constants: `$fn $fa $fs $t $preview $vp*`, `PI`.
    fn builtin_frame(&self) -> Env {
        let frame = Frame {
            csg_file: self.options.csg_file,
            ..Frame::default()
        };
        let num = |x: f64| Value::Number(x);
        let vec3 = |x: [f64; 3]| Value::Vector(Rc::new(x.iter().map(|&v| num(v)).collect()));
        for (name, value) in [
            ("$fn", num(0.0)),
            ("$fa", num(12.0)),
            ("$fs", num(2.0)),
            ("$t", num(0.0)),
            ("$preview", Value::Bool(self.options.preview)),
            ("$vpt", vec3([0.0; 3])),
            ("$vpr", vec3([0.0; 3])),
            ("$vpd", num(500.0)),
            ("$vpf", num(22.5)),
            ("PI", num(std::f64::consts::PI)),
        ] {
            frame.set(&Rc::from(name), value);
        }
        Rc::new(frame)
    }

    fn run(&mut self, program: &Program) -> Vec<Node> {
        let builtins = self.builtin_frame();
        self.dyn_stack.push(builtins.clone());
        let file = Rc::new(Frame {
            uses: program.uses.clone(),
            ..Frame::with_scope(&builtins, &program.scope)
        });
        match self.instantiate_scope_in(&program.scope, file.clone()) {
            Ok(nodes) => {
                self.viewport(&program.scope, &file);
                nodes
            }
            Err(Abort) => {
                self.failed = true;
                Vec::new()
            }
        }
    }

    fn message(&mut self, message: Message) {
        let is_error = matches!(&message, Message::Diagnostic(d) if d.is_error());
        if self.messages.len() < self.options.max_messages || is_error {
            self.messages.push(message);
        } else if self.messages.len() == self.options.max_messages {
            self.messages.push(Message::Diagnostic(Diagnostic::warning(
                "too many messages; the rest are not shown",
                None,
            )));
        }
    }

    pub(crate) fn warn(&mut self, text: impl Into<String>, span: Span) {
        self.message(Message::Diagnostic(Diagnostic::warning(text, Some(span))));
    }

    /// A warning printed without a location (as OpenSCAD prints some).
    pub(crate) fn warn_bare(&mut self, text: impl Into<String>) {
        self.message(Message::Diagnostic(Diagnostic::warning(text, None)));
    }

    /// Records an error that does not stop evaluation (the run still fails).
    pub(crate) fn error(&mut self, diag: Diagnostic) {
        self.failed = true;
        self.message(Message::Diagnostic(diag));
    }

    /// Records an error and stops evaluation.
    pub(crate) fn abort<T>(&mut self, diag: Diagnostic) -> EvalResult<T> {
        self.error(diag);
        Err(Abort)
    }

    pub(crate) fn raw_line(&mut self, text: &str) {
        self.message(Message::Raw(text.to_string()));
    }

    pub(crate) fn echo(&mut self, text: String) {
        self.message(Message::Echo(text));
    }

    /// Dynamic lookup of a `$` name: the newest live frame that binds it.
    fn lookup_special(&self, name: &str) -> Option<Value> {
        self.dyn_stack.iter().rev().find_map(|f| f.get_local(name))
    }

    /// Runs `f` with `frame` on the dynamic stack.
    fn with_frame<T>(&mut self, frame: &Env, f: impl FnOnce(&mut Self) -> T) -> T {
        self.dyn_stack.push(frame.clone());
        let out = f(self);
        self.dyn_stack.pop();
        out
    }

    fn count_nodes(&mut self, n: usize, span: Span) -> EvalResult<()> {
        self.nodes += n;
        if self.nodes > self.options.max_nodes {
            return self.abort(
                Diagnostic::error(
                    format!("the model has more than {} nodes", self.options.max_nodes),
                    Some(span),
                )
                .with_label("this instantiation passed the limit")
                .with_help("reduce the loop counts or the recursion that builds geometry"),
            );
        }
        Ok(())
    }
}
