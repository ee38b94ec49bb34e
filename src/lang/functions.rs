//! Builtin functions of the OpenSCAD language (OpenSCAD 2021.01's `func.cc`, `degree_trig.cc`).
//!
//! [`call`] evaluates a builtin by name on already-evaluated arguments. Builtins take their
//! arguments by position (names are ignored, as in OpenSCAD). A wrong argument count or
//! type gives undef and, where 2021.01 warns, pushes the warning's text in its words
//! (`sin() number of parameters does not match`). `parent_module` and `$parent_modules`
//! need the module stack and `is_undef`'s silent variable lookup needs the scope: the
//! evaluator does those. This module knows nothing of scopes, spans or geometry.
//!
//! - [`math`]: trigonometry in degrees (exact at special angles), rounding, `pow`, `log`,
//!   `min`/`max`, `norm`, `cross`, `rands` (the same Mersenne Twister stream as 2021.01).
//! - [`list`]: `len concat lookup search version version_num` and the `is_*` tests.
//! - [`string`]: `str chr ord`.

mod list;
mod math;
mod string;

use super::value::Value;
use std::rc::Rc;

pub use math::{acos_degrees, asin_degrees, atan_degrees, atan2_degrees};
pub use math::{cos_degrees, sin_degrees, tan_degrees};

/// The builtin functions [`call`] knows, in OpenSCAD's names.
const BUILTINS: &[&str] = &[
    "abs",
    "sign",
    "rands",
    "min",
    "max",
    "sin",
    "cos",
    "asin",
    "acos",
    "tan",
    "atan",
    "atan2",
    "round",
    "ceil",
    "floor",
    "pow",
    "sqrt",
    "exp",
    "len",
    "log",
    "ln",
    "str",
    "chr",
    "ord",
    "concat",
    "lookup",
    "search",
    "version",
    "version_num",
    "norm",
    "cross",
    "is_undef",
    "is_list",
    "is_num",
    "is_bool",
    "is_string",
    "is_function",
];

/// Whether `name` is a builtin function that [`call`] evaluates.
pub fn is_builtin(name: &str) -> bool {
    BUILTINS.contains(&name)
}

/// Calls the builtin function `name` with the arguments in call order (names are
/// ignored). Returns `None` if `name` is not a builtin function; otherwise its value,
/// undef (with a pushed warning where 2021.01 warns) for bad arguments.
pub fn call(
    name: &str,
    args: &[(Option<Rc<str>>, Value)],
    warnings: &mut Vec<String>,
) -> Option<Value> {
    let argv: Vec<&Value> = args.iter().map(|(_, v)| v).collect();
    let mut cx = Call {
        name,
        args: &argv,
        warnings,
    };
    Some(match name {
        "abs" => cx.num1(f64::abs),
        "sign" => cx.num1(|x| {
            if x < 0.0 {
                -1.0
            } else if x > 0.0 {
                1.0
            } else {
                0.0
            }
        }),
        "sin" => cx.num1(sin_degrees),
        "cos" => cx.num1(cos_degrees),
        "tan" => cx.num1(tan_degrees),
        "asin" => cx.num1(asin_degrees),
        "acos" => cx.num1(acos_degrees),
        "atan" => cx.num1(atan_degrees),
        "atan2" => cx.num2(atan2_degrees),
        "pow" => cx.num2(f64::powf),
        "round" => cx.num1(f64::round),
        "ceil" => cx.num1(f64::ceil),
        "floor" => cx.num1(f64::floor),
        "sqrt" => cx.num1(f64::sqrt),
        "exp" => cx.num1(f64::exp),
        "ln" => cx.num1(f64::ln),
        "log" => math::log(&mut cx),
        "min" => math::min_max(&mut cx, false),
        "max" => math::min_max(&mut cx, true),
        "norm" => math::norm(&mut cx),
        "cross" => math::cross(&mut cx),
        "rands" => math::rands(&mut cx),
        "len" => list::len(&mut cx),
        "concat" => list::concat(&mut cx),
        "lookup" => list::lookup(&mut cx),
        "search" => list::search(&mut cx),
        "version" => list::version(),
        "version_num" => list::version_num(&cx),
        "is_undef" => cx.test1(Value::is_undef),
        "is_list" => cx.test1(|v| matches!(v, Value::Vector(_))),
        "is_num" => cx.test1(|v| matches!(v, Value::Number(x) if !x.is_nan())),
        "is_bool" => cx.test1(|v| matches!(v, Value::Bool(_))),
        "is_string" => cx.test1(|v| matches!(v, Value::Str(_))),
        "is_function" => cx.test1(|v| matches!(v, Value::Function(_))),
        "str" => string::str(&mut cx),
        "chr" => string::chr(&mut cx),
        "ord" => string::ord(&mut cx),
        _ => return None,
    })
}

/// Most elements a builtin (`concat`) may put in one vector.
pub const MAX_RESULT_ELEMENTS: usize = 10_000_000;
/// Most bytes a builtin (`str`) may put in one string.
pub const MAX_STRING_BYTES: usize = 100_000_000;
/// Marks a pushed message as a resource limit (an error), not a warning.
pub const LIMIT_PREFIX: &str = "limit: ";

/// One builtin call: its name, positional arguments and the warnings it gives.
struct Call<'a> {
    name: &'a str,
    args: &'a [&'a Value],
    warnings: &'a mut Vec<String>,
}

impl Call<'_> {
    fn n(&self) -> usize {
        self.args.len()
    }

    /// A resource limit: undef, and a message the evaluator turns into an error.
    fn limit(&mut self, text: String) -> Value {
        self.warnings.push(format!("{LIMIT_PREFIX}{text}"));
        Value::Undef
    }

    fn warn(&mut self, text: impl Into<String>) -> Value {
        self.warnings.push(text.into());
        Value::Undef
    }

    /// `NAME() number of parameters does not match`, and undef.
    fn count_warning(&mut self) -> Value {
        let text = format!("{}() number of parameters does not match", self.name);
        self.warn(text)
    }

    /// `NAME() parameter could not be converted`, and undef.
    fn convert_warning(&mut self) -> Value {
        let text = format!("{}() parameter could not be converted", self.name);
        self.warn(text)
    }

    /// One number in, one number out.
    fn num1(&mut self, f: impl Fn(f64) -> f64) -> Value {
        match self.args {
            [Value::Number(x)] => Value::Number(f(*x)),
            [_] => self.convert_warning(),
            _ => self.count_warning(),
        }
    }

    /// Two numbers in, one number out.
    fn num2(&mut self, f: impl Fn(f64, f64) -> f64) -> Value {
        match self.args {
            [Value::Number(x), Value::Number(y)] => Value::Number(f(*x, *y)),
            [_, _] => self.convert_warning(),
            _ => self.count_warning(),
        }
    }

    /// A one-argument type test.
    fn test1(&mut self, f: impl Fn(&Value) -> bool) -> Value {
        match self.args {
            [v] => Value::Bool(f(v)),
            _ => self.count_warning(),
        }
    }
}

/// C++'s `(unsigned int)double` on x86-64: the low 32 bits of a 64-bit truncation
/// (−1 gives 4294967295; NaN and values past ±2^63 give 0).
fn to_c_uint(d: f64) -> u32 {
    if d.abs() < 9_223_372_036_854_775_808.0 {
        d as i64 as u32
    } else {
        0
    }
}

#[cfg(test)]
mod tests;
