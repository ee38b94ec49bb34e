//! Values of the OpenSCAD language and its operators (OpenSCAD's `Value.cc`).
//!
//! undef, bool, number (f64), string (indexed by code point), vector, range and
//! function. Operators give OpenSCAD's results for every pair of types: where
//! OpenSCAD gives `undef` with a warning, so does [`binary`], returning the warning's
//! text for the evaluator to place. Number formatting for `echo`/`str` is OpenSCAD's
//! (6 significant digits, `1e+6`, `-0` as `0`). Knows nothing of scopes or geometry.

use super::ast::{BinaryOp, FunctionLit, UnaryOp};
use std::rc::Rc;

/// A range `[begin : step : end]`, counted exactly as OpenSCAD's `RangeType`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeValue {
    pub begin: f64,
    pub step: f64,
    pub end: f64,
}

/// A function value: a literal with the environment it closed over.
#[derive(Debug)]
pub struct FunctionValue {
    pub lit: Rc<FunctionLit>,
    pub env: super::eval::Env,
}

#[derive(Debug, Clone)]
pub enum Value {
    Undef,
    Bool(bool),
    Number(f64),
    Str(Rc<str>),
    Vector(Rc<Vec<Value>>),
    Range(RangeValue),
    Function(Rc<FunctionValue>),
}
