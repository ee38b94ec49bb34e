//! String builtins: `str`, `chr`, `ord`, as 2021.01 evaluates them.

use super::{Call, to_c_uint};
use crate::lang::value::{RangeValue, Value};

/// `str(a, b, …)`: each argument's text (strings raw), concatenated.
pub(super) fn str(cx: &mut Call) -> Value {
    let mut out = String::new();
    for v in cx.args {
        out.push_str(&v.to_str_string());
        if out.len() > super::MAX_STRING_BYTES {
            return cx.limit(format!(
                "str() would make a string of more than {} bytes",
                super::MAX_STRING_BYTES
            ));
        }
    }
    Value::str(&out)
}

/// The most values of a range `chr` converts (as 2021.01).
const CHR_RANGE_MAX: u64 = 10_000;

/// `chr(n | vector | range, …)`: code points to a string. Numbers ≤ 0, invalid code
/// points and other types give nothing; vectors convert element by element.
pub(super) fn chr(cx: &mut Call) -> Value {
    let mut out = String::new();
    for v in cx.args {
        chr_into(v, &mut out, cx.warnings);
    }
    Value::str(&out)
}

fn chr_into(v: &Value, out: &mut String, warnings: &mut Vec<String>) {
    match v {
        Value::Number(x) => out.extend(chr_of(*x)),
        Value::Vector(items) => items.iter().for_each(|e| chr_into(e, out, warnings)),
        Value::Range(r) => chr_range(r, out, warnings),
        _ => {}
    }
}

fn chr_range(r: &RangeValue, out: &mut String, warnings: &mut Vec<String>) {
    let n = r.len();
    if n >= CHR_RANGE_MAX {
        warnings.push(format!(
            "Bad range parameter in for statement: too many elements ({n})."
        ));
        return;
    }
    out.extend(r.iter().filter_map(chr_of));
}

/// One code point: `(gunichar)x` for x > 0, if glib calls it valid and it is not 0.
fn chr_of(x: f64) -> Option<char> {
    if x > 0.0 {
        char::from_u32(to_c_uint(x)).filter(|&c| c != '\0')
    } else {
        None
    }
}

/// `ord(s)`: the code point of the first character of a string (undef for "").
pub(super) fn ord(cx: &mut Call) -> Value {
    match cx.args {
        [] => Value::Undef,
        [Value::Str(s)] => s
            .chars()
            .next()
            .map_or(Value::Undef, |c| Value::Number(f64::from(u32::from(c)))),
        [other] => {
            let text = format!(
                "ord() argument {} is not of type string",
                other.to_echo_string()
            );
            cx.warn(text)
        }
        _ => {
            let text = format!(
                "ord() called with {} arguments, only 1 argument expected",
                cx.n()
            );
            cx.warn(text)
        }
    }
}
