//! Values of the OpenSCAD language and their operators (OpenSCAD 2021.01's `value.cc`).
//!
//! undef, bool, number (f64), string (indexed by code point), vector, range and
//! function. Operators give OpenSCAD's results for every pair of types: where OpenSCAD
//! gives `undef` with a warning, so does [`binary`], returning the warning's text (its
//! "reasons", joined by `\n\t` as OpenSCAD prints them) for the evaluator to place.
//! Inside vectors, element results that are undef carry no warning (as in OpenSCAD,
//! whose nested reasons are never printed). Formatting for `echo`/`str` is
//! [`Value::to_echo_string`] / [`Value::to_str_string`] over [`crate::numfmt::echo`].
//! Knows nothing of scopes, evaluation or geometry; function values are only printed
//! and compared by identity here.

use super::ast::{BinaryOp, FunctionLit, UnaryOp};
use crate::numfmt;
use std::fmt::Write as _;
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

/// The warning 2021.01 prints (as `DEPRECATED:`) for `[begin:end]` with begin > end.
pub const RANGE_SWAP_DEPRECATION: &str = "Using ranges of the form [begin:end] with begin value greater than the end value is deprecated";

impl RangeValue {
    /// The count OpenSCAD gives a range with no end ("infinite"): `u32::MAX`.
    pub const INFINITE: u64 = u32::MAX as u64;

    pub fn new(begin: f64, step: f64, end: f64) -> RangeValue {
        RangeValue { begin, step, end }
    }

    /// `[begin : step : end]` written with three number literals, as 2021.01 builds it:
    /// the range is kept as written, with a warning when its direction is wrong. (A range
    /// whose parts are not all literals gets no warning: use [`RangeValue::new`].)
    pub fn from_literal(begin: f64, step: f64, end: f64) -> (RangeValue, Option<String>) {
        let warning = if step > 0.0 && end < begin {
            Some("begin is greater than the end, but step is positive")
        } else if step < 0.0 && end > begin {
            Some("begin is smaller than the end, but step is negative")
        } else {
            None
        };
        (RangeValue::new(begin, step, end), warning.map(String::from))
    }

    /// `[begin : end]` (step 1), as 2021.01 builds it, literal or not: begin > end is
    /// swapped, with [`RANGE_SWAP_DEPRECATION`] (printed `DEPRECATED: …`).
    pub fn from_pair(begin: f64, end: f64) -> (RangeValue, Option<String>) {
        if end < begin {
            (
                RangeValue::new(end, 1.0, begin),
                Some(RANGE_SWAP_DEPRECATION.to_string()),
            )
        } else {
            (RangeValue::new(begin, 1.0, end), None)
        }
    }

    /// The number of values, exactly as `RangeType::numValues` (at most
    /// [`RangeValue::INFINITE`], including its conversion quirks past `u32::MAX`).
    pub fn len(&self) -> u64 {
        let (b, s, e) = (self.begin, self.step, self.end);
        if b.is_nan() || s.is_nan() || e.is_nan() {
            return 0;
        }
        if (s < 0.0 && b < e) || (s >= 0.0 && b > e) {
            return 0;
        }
        if b == e || s.is_infinite() {
            return 1;
        }
        if b.is_infinite() || e.is_infinite() || s == 0.0 {
            return Self::INFINITE;
        }
        // C++: `uint32_t n = std::nextafter((e - b) / s, (double)UINT32_MAX)`, where the
        // conversion keeps the low 32 bits of a 64-bit truncation (x86-64).
        let max = u32::MAX as f64;
        let q = (e - b) / s;
        let q = if q < max {
            q.next_up()
        } else if q > max {
            q.next_down()
        } else {
            q
        };
        let n = if q.abs() < 9_223_372_036_854_775_808.0 {
            (q as i64 as u64) & 0xFFFF_FFFF
        } else {
            0
        };
        if n == Self::INFINITE { n } else { n + 1 }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `i`-th value, `begin + i * step` (computed, not accumulated); the first is
    /// `begin` itself (so `[0 : inf : 1]` gives 0, not NaN).
    pub fn nth(&self, i: u64) -> f64 {
        if i == 0 {
            self.begin
        } else {
            self.begin + self.step * i as f64
        }
    }

    /// The values, in order.
    pub fn iter(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).map(|i| self.nth(i))
    }

    fn eq_range(&self, o: &RangeValue) -> bool {
        let (n1, n2) = (self.len(), o.len());
        if n1 == 0 {
            return n2 == 0;
        }
        n2 != 0 && self.begin == o.begin && self.step == o.step && n1 == n2
    }

    /// `RangeType`'s `<`, `<=`, `>`, `>=`: empty first, then begin, step, count.
    fn cmp_range(&self, op: BinaryOp, o: &RangeValue) -> bool {
        let (n1, n2) = (self.len(), o.len());
        let lex = |lt: bool, b1: f64, b2: f64, s1: f64, s2: f64, count: bool| {
            if lt {
                b1 < b2 || (b1 == b2 && (s1 < s2 || (s1 == s2 && count)))
            } else {
                b1 > b2 || (b1 == b2 && (s1 > s2 || (s1 == s2 && count)))
            }
        };
        let (b1, b2, s1, s2) = (self.begin, o.begin, self.step, o.step);
        match op {
            BinaryOp::Lt => {
                if n1 == 0 {
                    return n2 > 0;
                }
                n2 != 0 && lex(true, b1, b2, s1, s2, n1 < n2)
            }
            BinaryOp::Le => {
                if n1 == 0 {
                    return true;
                }
                n2 != 0 && lex(true, b1, b2, s1, s2, n1 <= n2)
            }
            BinaryOp::Gt => {
                if n2 == 0 {
                    return n1 > 0;
                }
                n1 != 0 && lex(false, b1, b2, s1, s2, n1 > n2)
            }
            _ => {
                if n2 == 0 {
                    return true;
                }
                n1 != 0 && lex(false, b1, b2, s1, s2, n1 >= n2)
            }
        }
    }
}

impl Value {
    /// A string value.
    pub fn str(s: &str) -> Value {
        Value::Str(Rc::from(s))
    }

    /// A vector value.
    pub fn vector(items: Vec<Value>) -> Value {
        Value::Vector(Rc::new(items))
    }

    /// The type's name as OpenSCAD's warnings spell it (`undefined operation (number + string)`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Undef => "undefined",
            Value::Bool(_) => "bool",
            Value::Number(_) => "number",
            Value::Str(_) => "string",
            Value::Vector(_) => "vector",
            Value::Range(_) => "range",
            Value::Function(_) => "function",
        }
    }

    /// OpenSCAD's truthiness: undef false; number ≠ 0 (NaN is true); non-empty string or
    /// vector; ranges and functions always true.
    pub fn to_bool(&self) -> bool {
        match self {
            Value::Undef => false,
            Value::Bool(b) => *b,
            Value::Number(x) => *x != 0.0,
            Value::Str(s) => !s.is_empty(),
            Value::Vector(v) => !v.is_empty(),
            Value::Range(_) | Value::Function(_) => true,
        }
    }

    pub fn as_number(&self) -> Option<f64> {
        match self {
            Value::Number(x) => Some(*x),
            _ => None,
        }
    }

    /// `toDouble`: the number, or 0 for any other type.
    pub fn to_f64(&self) -> f64 {
        self.as_number().unwrap_or(0.0)
    }

    pub fn as_vector(&self) -> Option<&[Value]> {
        match self {
            Value::Vector(v) => Some(v),
            _ => None,
        }
    }

    /// `toVector`: the items, or none for any other type.
    pub fn items(&self) -> &[Value] {
        self.as_vector().unwrap_or(&[])
    }

    pub fn is_undef(&self) -> bool {
        matches!(self, Value::Undef)
    }

    /// What `str(v)` gives: strings raw, strings inside vectors quoted (not escaped),
    /// ranges `[0 : 1 : 2]`, numbers as [`numfmt::echo`], functions as source text.
    pub fn to_str_string(&self) -> String {
        match self {
            Value::Str(s) => s.to_string(),
            _ => {
                let mut out = String::new();
                self.write_echo(&mut out);
                out
            }
        }
    }

    /// What `echo(v)` prints: as [`Value::to_str_string`] but a string is quoted.
    pub fn to_echo_string(&self) -> String {
        let mut out = String::new();
        self.write_echo(&mut out);
        out
    }

    fn write_echo(&self, out: &mut String) {
        let Some(_nest) = NestGuard::enter() else {
            out.push_str("...");
            return;
        };
        match self {
            Value::Undef => out.push_str("undef"),
            Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
            Value::Number(x) => out.push_str(&numfmt::echo(*x)),
            Value::Str(s) => {
                out.push('"');
                out.push_str(s);
                out.push('"');
            }
            Value::Vector(items) => {
                out.push('[');
                for (i, v) in items.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    v.write_echo(out);
                }
                out.push(']');
            }
            Value::Range(r) => {
                let _ = write!(
                    out,
                    "[{} : {} : {}]",
                    numfmt::echo(r.begin),
                    numfmt::echo(r.step),
                    numfmt::echo(r.end)
                );
            }
            Value::Function(f) => {
                out.push_str("function(");
                for (i, p) in f.lit.params.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    out.push_str(&p.name);
                    if let Some(d) = &p.default {
                        let _ = write!(out, " = {d}");
                    }
                }
                let _ = write!(out, ") {}", f.lit.body);
            }
        }
    }
}

/// OpenSCAD's `==`: different types are unequal; undef == undef; numbers by IEEE (NaN ≠
/// NaN); vectors element-wise with equal length; ranges equal when both are empty or
/// begin, step and count match; functions by identity.
pub fn equals(a: &Value, b: &Value) -> bool {
    let Some(_nest) = NestGuard::enter() else {
        return false;
    };
    match (a, b) {
        (Value::Undef, Value::Undef) => true,
        (Value::Bool(x), Value::Bool(y)) => x == y,
        (Value::Number(x), Value::Number(y)) => x == y,
        (Value::Str(x), Value::Str(y)) => x == y,
        (Value::Vector(x), Value::Vector(y)) => {
            x.len() == y.len() && x.iter().zip(y.iter()).all(|(p, q)| equals(p, q))
        }
        (Value::Range(x), Value::Range(y)) => x.eq_range(y),
        (Value::Function(x), Value::Function(y)) => Rc::ptr_eq(x, y),
        _ => false,
    }
}

/// Why an operation gave undef: OpenSCAD's list of reasons (printed joined by `\n\t`),
/// plus warnings OpenSCAD prints on the spot without a location.
#[derive(Debug, Default)]
struct Why {
    reasons: Vec<String>,
    unlocated: Vec<String>,
}

impl Why {
    fn new(reason: impl Into<String>) -> Why {
        Why {
            reasons: vec![reason.into()],
            unlocated: Vec::new(),
        }
    }

    fn then(mut self, reason: impl Into<String>) -> Why {
        self.reasons.push(reason.into());
        self
    }
}

type OpResult = Result<Value, Why>;

fn op_symbol(op: BinaryOp) -> &'static str {
    match op {
        BinaryOp::Add => "+",
        BinaryOp::Sub => "-",
        BinaryOp::Mul => "*",
        BinaryOp::Div => "/",
        BinaryOp::Mod => "%",
        BinaryOp::Pow => "^",
        BinaryOp::Lt => "<",
        BinaryOp::Le => "<=",
        BinaryOp::Gt => ">",
        BinaryOp::Ge => ">=",
        BinaryOp::Eq => "==",
        BinaryOp::Ne => "!=",
        BinaryOp::And => "&&",
        BinaryOp::Or => "||",
        BinaryOp::BitAnd => "&",
        BinaryOp::BitOr => "|",
        BinaryOp::Shl => "<<",
        BinaryOp::Shr => ">>",
    }
}

fn undefined_op(op: BinaryOp, a: &Value, b: &Value) -> Why {
    Why::new(format!(
        "undefined operation ({} {} {})",
        a.type_name(),
        op_symbol(op),
        b.type_name()
    ))
}

/// A binary operator (all but the short-circuit `&&`/`||`, which the evaluator does; given
/// here they evaluate both sides). Returns the value and, when it is undef for a reason
/// OpenSCAD warns about, the warning's text.
pub fn binary(op: BinaryOp, a: &Value, b: &Value) -> (Value, Option<String>) {
    binary_ex(op, a, b, &mut Vec::new())
}

/// [`binary`], also collecting the warnings OpenSCAD 2021.01 prints without a location
/// (`vector * matrix` with a bad matrix prints its reason twice, first unlocated).
pub fn binary_ex(
    op: BinaryOp,
    a: &Value,
    b: &Value,
    unlocated: &mut Vec<String>,
) -> (Value, Option<String>) {
    match eval_binary(op, a, b) {
        Ok(v) => (v, None),
        Err(why) => {
            unlocated.extend(why.unlocated);
            (Value::Undef, Some(why.reasons.join("\n\t")))
        }
    }
}

/// The value of an element-wise sub-operation: OpenSCAD never prints nested reasons.
fn quiet(r: OpResult) -> Value {
    r.unwrap_or(Value::Undef)
}

fn eval_binary(op: BinaryOp, a: &Value, b: &Value) -> OpResult {
    let Some(_nest) = NestGuard::enter() else {
        return Err(Why::new(NESTED_TOO_DEEPLY));
    };
    use Value::{Number as N, Vector as V};
    match op {
        BinaryOp::Add | BinaryOp::Sub => match (a, b) {
            (N(x), N(y)) => Ok(N(if op == BinaryOp::Add { x + y } else { x - y })),
            (V(x), V(y)) => Ok(Value::vector(
                x.iter()
                    .zip(y.iter())
                    .map(|(p, q)| quiet(eval_binary(op, p, q)))
                    .collect(),
            )),
            _ => Err(undefined_op(op, a, b)),
        },
        BinaryOp::Mul => multiply(a, b),
        BinaryOp::Div => match (a, b) {
            (N(x), N(y)) => Ok(N(x / y)),
            (V(x), N(_)) => Ok(Value::vector(
                x.iter().map(|p| quiet(eval_binary(op, p, b))).collect(),
            )),
            (N(_), V(y)) => Ok(Value::vector(
                y.iter().map(|q| quiet(eval_binary(op, a, q))).collect(),
            )),
            _ => Err(undefined_op(op, a, b)),
        },
        BinaryOp::Mod => match (a, b) {
            (N(x), N(y)) => Ok(N(x % y)),
            _ => Err(undefined_op(op, a, b)),
        },
        BinaryOp::Pow => match (a, b) {
            (N(x), N(y)) => Ok(N(x.powf(*y))),
            _ => Err(undefined_op(op, a, b)),
        },
        BinaryOp::Eq => Ok(Value::Bool(equals(a, b))),
        BinaryOp::Ne => Ok(Value::Bool(!equals(a, b))),
        BinaryOp::Lt | BinaryOp::Le | BinaryOp::Gt | BinaryOp::Ge => compare(op, a, b),
        BinaryOp::And => Ok(Value::Bool(a.to_bool() && b.to_bool())),
        BinaryOp::Or => Ok(Value::Bool(a.to_bool() || b.to_bool())),
        BinaryOp::BitAnd | BinaryOp::BitOr | BinaryOp::Shl | BinaryOp::Shr => match (a, b) {
            (N(x), N(y)) => bitwise(op, *x as i64, *y as i64).map(|r| N(r as f64)),
            _ => Err(undefined_op(op, a, b)),
        },
    }
}

/// Bitwise operators on truncated 64-bit integers (not in 2021.01; HEAD's texts).
fn bitwise(op: BinaryOp, x: i64, y: i64) -> Result<i64, Why> {
    match op {
        BinaryOp::BitAnd => Ok(x & y),
        BinaryOp::BitOr => Ok(x | y),
        _ if y < 0 => Err(Why::new("negative shift")),
        _ if y >= 64 => Err(Why::new("shift too large")),
        BinaryOp::Shl => Ok(x.wrapping_shl(y as u32)),
        _ => Ok(x >> y),
    }
}

/// `<`, `<=`, `>`, `>=`: same-type only (OpenSCAD's comparison visitors).
fn compare(op: BinaryOp, a: &Value, b: &Value) -> OpResult {
    let Some(_nest) = NestGuard::enter() else {
        return Err(Why::new(NESTED_TOO_DEEPLY));
    };
    use Value as T;
    let by = |ord: Option<std::cmp::Ordering>| {
        use std::cmp::Ordering::*;
        let r = match (op, ord) {
            (_, None) => false,
            (BinaryOp::Lt, Some(o)) => o == Less,
            (BinaryOp::Le, Some(o)) => o != Greater,
            (BinaryOp::Gt, Some(o)) => o == Greater,
            (_, Some(o)) => o != Less,
        };
        Ok(Value::Bool(r))
    };
    match (a, b) {
        (T::Undef, T::Undef) | (T::Function(_), T::Function(_)) => Err(Why::new(format!(
            "operation undefined ({} {} {})",
            a.type_name(),
            op_symbol(op),
            b.type_name()
        ))),
        (T::Bool(x), T::Bool(y)) => by(x.partial_cmp(y)),
        (T::Number(x), T::Number(y)) => by(x.partial_cmp(y)),
        (T::Str(x), T::Str(y)) => by(x.as_bytes().partial_cmp(y.as_bytes())),
        (T::Range(x), T::Range(y)) => Ok(Value::Bool(x.cmp_range(op, y))),
        (T::Vector(x), T::Vector(y)) => match op {
            BinaryOp::Lt => vector_less(x, y),
            BinaryOp::Gt => vector_less(y, x),
            BinaryOp::Le => vector_less(y, x).map(|v| Value::Bool(!v.to_bool())),
            _ => vector_less(x, y).map(|v| Value::Bool(!v.to_bool())),
        },
        _ => Err(undefined_op(op, a, b)),
    }
}

/// `VectorType::operator<`: lexicographic, a shorter prefix is less; an undefined
/// element comparison makes the whole undefined.
fn vector_less(x: &[Value], y: &[Value]) -> OpResult {
    for (i, (p, q)) in x.iter().zip(y.iter()).enumerate() {
        match compare(BinaryOp::Lt, p, q) {
            Err(why) => return Err(why.then(format!("in vector comparison at index {i}"))),
            Ok(v) if v.to_bool() => return Ok(Value::Bool(true)),
            Ok(_) => {}
        }
        if compare(BinaryOp::Lt, q, p).is_ok_and(|v| v.to_bool()) {
            return Ok(Value::Bool(false));
        }
    }
    Ok(Value::Bool(x.len() < y.len()))
}

/// `*` (OpenSCAD's `multiply_visitor`).
fn multiply(a: &Value, b: &Value) -> OpResult {
    let Some(_nest) = NestGuard::enter() else {
        return Err(Why::new(NESTED_TOO_DEEPLY));
    };
    use Value::{Number as N, Vector as V};
    match (a, b) {
        (N(x), N(y)) => Ok(N(x * y)),
        (V(v), N(_)) => Ok(Value::vector(
            v.iter().map(|e| quiet(multiply(e, b))).collect(),
        )),
        (N(_), V(v)) => Ok(Value::vector(
            v.iter().map(|e| quiet(multiply(e, a))).collect(),
        )),
        (V(x), V(y)) => multiply_vectors(x, y),
        _ => Err(undefined_op(BinaryOp::Mul, a, b)),
    }
}

fn multiply_vectors(x: &[Value], y: &[Value]) -> OpResult {
    let (Some(f1), Some(f2)) = (x.first(), y.first()) else {
        return Err(Why::new("Multiplication is undefined on empty vectors"));
    };
    match (f1, f2) {
        (Value::Number(_), Value::Number(_)) => {
            if x.len() != y.len() {
                return Err(Why::new(format!(
                    "vector*vector requires matching lengths ({} != {})",
                    x.len(),
                    y.len()
                )));
            }
            let mut r = 0.0;
            for (p, q) in x.iter().zip(y) {
                match (p, q) {
                    (Value::Number(p), Value::Number(q)) => r += p * q,
                    _ => return Err(undefined_op(BinaryOp::Mul, p, q)),
                }
            }
            Ok(Value::Number(r))
        }
        (Value::Number(_), Value::Vector(_)) => {
            if x.len() != y.len() {
                return Err(Why::new(format!(
                    "vector*matrix requires vector length to match matrix row count ({} != {})",
                    x.len(),
                    y.len()
                )));
            }
            vector_times_matrix(x, y)
        }
        (Value::Vector(row0), Value::Number(_)) => {
            if row0.len() != y.len() {
                return Err(Why::new(format!(
                    "matrix*vector requires matrix column count to match vector length ({} != {})",
                    row0.len(),
                    y.len()
                )));
            }
            matrix_times_vector(x, y)
        }
        (Value::Vector(row0), Value::Vector(_)) => {
            if row0.len() != y.len() {
                return Err(Why::new(format!(
                    "matrix*matrix requires left operand column count to match right operand row count ({} != {})",
                    row0.len(),
                    y.len()
                )));
            }
            let mut out = Vec::with_capacity(x.len());
            for (i, row) in x.iter().enumerate() {
                let row = row.items();
                if row.len() != y.len() {
                    return Err(Why::new(format!(
                        "matrix*matrix left operand row length does not match right operand row count ({} != {}) at row {i}",
                        row.len(),
                        y.len()
                    )));
                }
                match vector_times_matrix(row, y) {
                    Ok(v) => out.push(v),
                    Err(why) => {
                        return Err(why.then(format!("while processing left operand at row {i}")));
                    }
                }
            }
            Ok(Value::vector(out))
        }
        _ => Err(Why::new(format!(
            "undefined vector*vector multiplication where first elements are types {} and {}",
            f1.type_name(),
            f2.type_name()
        ))),
    }
}

fn matrix_times_vector(m: &[Value], v: &[Value]) -> OpResult {
    let mut out = Vec::with_capacity(m.len());
    for (i, row) in m.iter().enumerate() {
        let row = match row {
            Value::Vector(r) if r.len() == v.len() => r,
            _ => {
                return Err(Why::new(format!(
                    "Matrix must be rectangular. Problem at row {i}"
                )));
            }
        };
        let mut r = 0.0;
        for (j, (p, q)) in row.iter().zip(v).enumerate() {
            let Value::Number(p) = p else {
                return Err(Why::new(format!(
                    "Matrix must contain only numbers. Problem at row {i}, col {j}"
                )));
            };
            let Value::Number(q) = q else {
                return Err(Why::new(format!(
                    "Vector must contain only numbers. Problem at index {j}"
                )));
            };
            r += p * q;
        }
        out.push(Value::Number(r));
    }
    Ok(Value::vector(out))
}

/// `multvecmat`: 2021.01 also logs each failure on the spot, without a location.
fn vector_times_matrix(v: &[Value], m: &[Value]) -> OpResult {
    let fail = |msg: String| {
        let mut why = Why::new(msg.clone());
        why.unlocated.push(msg);
        Err(why)
    };
    let cols = m[0].items().len();
    let mut out = Vec::with_capacity(cols);
    for i in 0..cols {
        let mut r = 0.0;
        for (j, (p, row)) in v.iter().zip(m).enumerate() {
            let row = match row {
                Value::Vector(r) if r.len() == cols => r,
                _ => return fail(format!("Matrix must be rectangular. Problem at row {j}")),
            };
            let Value::Number(p) = p else {
                return fail(format!(
                    "Vector must contain only numbers. Problem at index {j}"
                ));
            };
            let Value::Number(q) = row[i] else {
                return fail(format!(
                    "Matrix must contain only numbers. Problem at row {j}, col {i}"
                ));
            };
            r += p * q;
        }
        out.push(Value::Number(r));
    }
    Ok(Value::vector(out))
}

/// A unary operator: `-` on numbers and (element-wise) vectors, `+` as is, `!` always a
/// bool, `~` on truncated 64-bit integers.
pub fn unary(op: UnaryOp, a: &Value) -> (Value, Option<String>) {
    match eval_unary(op, a) {
        Ok(v) => (v, None),
        Err(why) => (Value::Undef, Some(why.reasons.join("\n\t"))),
    }
}

fn eval_unary(op: UnaryOp, a: &Value) -> OpResult {
    let Some(_nest) = NestGuard::enter() else {
        return Err(Why::new(NESTED_TOO_DEEPLY));
    };
    match (op, a) {
        (UnaryOp::Plus, _) => Ok(a.clone()),
        (UnaryOp::Not, _) => Ok(Value::Bool(!a.to_bool())),
        (UnaryOp::Neg, Value::Number(x)) => Ok(Value::Number(-x)),
        (UnaryOp::Neg, Value::Vector(v)) => Ok(Value::vector(
            v.iter().map(|e| quiet(eval_unary(op, e))).collect(),
        )),
        (UnaryOp::BitNot, Value::Number(x)) => Ok(Value::Number(!(*x as i64) as f64)),
        (UnaryOp::Neg, _) => Err(Why::new(format!(
            "undefined operation (-{})",
            a.type_name()
        ))),
        (UnaryOp::BitNot, _) => Err(Why::new(format!(
            "undefined operation (~{})",
            a.type_name()
        ))),
    }
}

/// OpenSCAD's `convert_to_uint32`: truncation; negative (≤ −1), too large or not finite
/// gives `u32::MAX` (which then is out of range).
fn index_u32(d: f64) -> u32 {
    if d.is_finite() && d > -1.0 && d < 4_294_967_296.0 {
        d as u32
    } else {
        u32::MAX
    }
}

/// `a[i]`: a vector's element, a string's code point (as a one-character string), a
/// range's begin/step/end for 0/1/2; anything else (or out of range) is undef. 2021.01
/// does not warn here.
pub fn index(a: &Value, i: &Value) -> Value {
    let Value::Number(d) = i else {
        return Value::Undef;
    };
    let i = index_u32(*d) as usize;
    match a {
        Value::Vector(v) => v.get(i).cloned().unwrap_or(Value::Undef),
        Value::Str(s) => s
            .chars()
            .nth(i)
            .map(|c| Value::Str(Rc::from(c.encode_utf8(&mut [0; 4]) as &str)))
            .unwrap_or(Value::Undef),
        Value::Range(r) => match i {
            0 => Value::Number(r.begin),
            1 => Value::Number(r.step),
            2 => Value::Number(r.end),
            _ => Value::Undef,
        },
        _ => Value::Undef,
    }
}

/// `a.name`: `.x .y .z` on vectors, `.begin .step .end` on ranges, else undef.
pub fn member(a: &Value, name: &str) -> Value {
    let i = match (a, name) {
        (Value::Vector(_), "x") | (Value::Range(_), "begin") => 0.0,
        (Value::Vector(_), "y") | (Value::Range(_), "step") => 1.0,
        (Value::Vector(_), "z") | (Value::Range(_), "end") => 2.0,
        _ => return Value::Undef,
    };
    index(a, &Value::Number(i))
}

/// Deepest nesting of vectors that operators, comparison and printing descend into;
/// deeper values give undef (operators), `false` (equality) or `...` (printing), so that
/// a value nested millions deep by tail recursion cannot exhaust the stack.
pub const MAX_NESTING: u32 = 100_000;

const NESTED_TOO_DEEPLY: &str = "vector nested too deeply";

thread_local! {
    static NESTING: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// One level of descent into a nested value, undone when dropped.
struct NestGuard;

impl NestGuard {
    fn enter() -> Option<NestGuard> {
        NESTING.with(|n| {
            let depth = n.get();
            (depth < MAX_NESTING).then(|| {
                n.set(depth + 1);
                NestGuard
            })
        })
    }
}

impl Drop for NestGuard {
    fn drop(&mut self) {
        NESTING.with(|n| n.set(n.get() - 1));
    }
}

#[cfg(test)]
mod tests;
