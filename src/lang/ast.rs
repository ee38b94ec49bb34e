//! The syntax tree of the OpenSCAD language, as the parser builds it.
//!
//! The parser already arranges statements into [`Scope`]s the way OpenSCAD's parser does
//! (`LocalScope`): assignments in source order (a reassignment replaces the earlier
//! expression in place), hoisted function and module definitions, and the module
//! instantiations. Every node carries a [`Span`]. `Display` prints expressions the way
//! OpenSCAD prints them (function values in `echo`, failed `assert` conditions).

use crate::span::Span;
use std::rc::Rc;

/// An expression with its source span.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-x`
    Neg,
    /// `+x` (no-op)
    Plus,
    /// `!x`
    Not,
    /// `~x` (bitwise, 2025+)
    BitNot,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    /// `&&` (short-circuit, always bool)
    And,
    /// `||` (short-circuit, always bool)
    Or,
    BitAnd,
    BitOr,
    Shl,
    Shr,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    Undef,
    Bool(bool),
    Number(f64),
    Str(Rc<str>),
    /// A variable reference (`x`, `$fn`).
    Var(Rc<str>),
    /// `[begin : end]` or `[begin : step : end]`.
    Range {
        begin: Box<Expr>,
        step: Option<Box<Expr>>,
        end: Box<Expr>,
    },
    /// `[a, b, ...]`; elements may be list-comprehension elements (`Lc*`).
    Vector(Vec<Expr>),
    Unary(UnaryOp, Box<Expr>),
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    /// `cond ? then : otherwise`
    Ternary(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `callee(args)`; the callee is any postfix expression.
    Call {
        callee: Box<Expr>,
        args: Vec<Argument>,
    },
    /// `value[index]`
    Index(Box<Expr>, Box<Expr>),
    /// `value.name`
    Member(Box<Expr>, Rc<str>),
    /// `let(a = 1, ...) body`
    Let(Vec<Argument>, Box<Expr>),
    /// `assert(args) [body]`
    Assert(Vec<Argument>, Option<Box<Expr>>),
    /// `echo(args) [body]`
    Echo(Vec<Argument>, Option<Box<Expr>>),
    /// `function(params) body`
    FunctionLit(Rc<FunctionLit>),
    /// List comprehension `for(a = ..., b = ...) body` (nested loops).
    LcFor(Vec<Argument>, Box<Expr>),
    /// C-style list comprehension `for(init; cond; update) body`.
    LcForC {
        init: Vec<Argument>,
        cond: Box<Expr>,
        update: Vec<Argument>,
        body: Box<Expr>,
    },
    /// `each value`
    LcEach(Box<Expr>),
    /// `if (cond) then [else otherwise]` inside a vector.
    LcIf(Box<Expr>, Box<Expr>, Option<Box<Expr>>),
    /// `let(args) body` inside a vector whose body is itself a comprehension element.
    LcLet(Vec<Argument>, Box<Expr>),
}

/// The parameters and body of a function literal.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionLit {
    pub params: Vec<Parameter>,
    pub body: Expr,
}

/// A call argument, positional (`name == None`) or named.
#[derive(Debug, Clone, PartialEq)]
pub struct Argument {
    pub name: Option<Rc<str>>,
    pub value: Expr,
    pub span: Span,
}

/// A declared parameter with an optional default.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: Rc<str>,
    pub default: Option<Expr>,
    pub span: Span,
}

/// `name = value;`
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    pub name: Rc<str>,
    pub value: Expr,
    /// Span of the whole assignment (of the first one, when a later one replaced it).
    pub span: Span,
}

/// `function name(params) = body;`
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionDef {
    pub name: Rc<str>,
    pub params: Vec<Parameter>,
    pub body: Expr,
    pub span: Span,
}

/// `module name(params) body`
#[derive(Debug, Clone, PartialEq)]
pub struct ModuleDef {
    pub name: Rc<str>,
    pub params: Vec<Parameter>,
    pub body: Rc<Scope>,
    pub span: Span,
}

/// The debug modifiers of an instantiation (`*` never reaches the tree: the parser drops it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Modifiers {
    /// `!`: this node becomes the root.
    pub root: bool,
    /// `#`: highlighted in preview, kept in geometry.
    pub highlight: bool,
    /// `%`: background in preview, excluded from the geometry.
    pub background: bool,
}

/// A module instantiation (`cube(1);`, `translate(v) { ... }`) or an `if`/`else`.
#[derive(Debug, Clone, PartialEq)]
pub struct Instantiation {
    pub kind: InstantiationKind,
    pub modifiers: Modifiers,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum InstantiationKind {
    /// `name(args) children`; `for`, `let`, `echo`, `assert`, `each` are names here too.
    Call {
        name: Rc<str>,
        /// Span of the name alone.
        name_span: Span,
        args: Vec<Argument>,
        /// The child statement as a scope (`;` gives an empty scope).
        children: Rc<Scope>,
    },
    /// `if (cond) then [else otherwise]`
    IfElse {
        cond: Expr,
        then: Rc<Scope>,
        otherwise: Option<Rc<Scope>>,
    },
}

/// A scope as OpenSCAD's `LocalScope`: what one file, module body, child block or
/// `if` branch contains.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scope {
    /// In source order; a reassignment replaced the first one's value in place.
    pub assignments: Vec<Assignment>,
    /// Hoisted: a later definition of the same name replaced the earlier one.
    pub functions: Vec<Rc<FunctionDef>>,
    /// Hoisted: a later definition of the same name replaced the earlier one.
    pub modules: Vec<Rc<ModuleDef>>,
    pub instantiations: Vec<Instantiation>,
}

impl Scope {
    pub fn function(&self, name: &str) -> Option<&Rc<FunctionDef>> {
        self.functions.iter().find(|f| &*f.name == name)
    }

    pub fn module(&self, name: &str) -> Option<&Rc<ModuleDef>> {
        self.modules.iter().find(|m| &*m.name == name)
    }
}

/// A parsed file: its top-level scope and the libraries it `use`s (in order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Program {
    pub scope: Rc<Scope>,
    pub uses: Vec<Rc<Program>>,
}
