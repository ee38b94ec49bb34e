//! List builtins: `len`, `concat`, `lookup`, `search` (all its forms), `version`,
//! `version_num`, as 2021.01 evaluates them.

use super::{Call, to_c_uint};
use crate::lang::value::{Value, equals};

/// `len(v)`: a vector's length or a string's code points; anything else warns.
pub(super) fn len(cx: &mut Call) -> Value {
    match cx.args {
        [Value::Vector(v)] => Value::Number(v.len() as f64),
        [Value::Str(s)] => Value::Number(s.chars().count() as f64),
        [_] => cx.convert_warning(),
        _ => cx.count_warning(),
    }
}

/// `concat(a, b, …)`: vectors are spliced in, anything else is one element.
pub(super) fn concat(cx: &mut Call) -> Value {
    let total: usize = cx
        .args
        .iter()
        .map(|v| match v {
            Value::Vector(items) => items.len(),
            _ => 1,
        })
        .sum();
    if total > super::MAX_RESULT_ELEMENTS {
        return cx.limit(format!(
            "concat() would make a vector of {total} elements, more than the limit of {}",
            super::MAX_RESULT_ELEMENTS
        ));
    }
    let mut out = Vec::with_capacity(total);
    for v in cx.args {
        match v {
            Value::Vector(items) => out.extend(items.iter().cloned()),
            other => out.push((*other).clone()),
        }
    }
    Value::vector(out)
}

/// `getVec2`: exactly two numbers.
fn vec2(v: &Value) -> Option<(f64, f64)> {
    match v.as_vector()? {
        [Value::Number(a), Value::Number(b)] => Some((*a, *b)),
        _ => None,
    }
}

/// `lookup(key, [[k, v], …])`: linear interpolation between the nearest keys below and
/// above; clamped to the end values. Entries that are not two numbers are skipped (but
/// the first must be one).
pub(super) fn lookup(cx: &mut Call) -> Value {
    let [key, table] = cx.args else {
        return cx.count_warning();
    };
    let p = match key {
        Value::Number(p) if p.is_finite() => *p,
        other => {
            let text = format!(
                "lookup({}, ...) first argument is not a number",
                other.to_echo_string()
            );
            return cx.warn(text);
        }
    };
    let table = table.items();
    let Some(first) = table.first() else {
        return Value::Undef;
    };
    if first.items().len() < 2 {
        return Value::Undef;
    }
    let Some((mut low_p, mut low_v)) = vec2(first) else {
        return Value::Undef;
    };
    let (mut high_p, mut high_v) = (low_p, low_v);
    for (this_p, this_v) in table[1..].iter().filter_map(vec2) {
        if this_p <= p && (this_p > low_p || low_p > p) {
            (low_p, low_v) = (this_p, this_v);
        }
        if this_p >= p && (this_p < high_p || high_p < p) {
            (high_p, high_v) = (this_p, this_v);
        }
    }
    if p <= low_p {
        return Value::Number(high_v);
    }
    if p >= high_p {
        return Value::Number(low_v);
    }
    let f = (p - low_p) / (high_p - low_p);
    Value::Number(high_v * f + low_v * (1.0 - f))
}

/// How many matches `search` keeps per term: 0 is all, 1 gives a flat list of indices.
struct Matches {
    per_term: u32,
}

impl Matches {
    /// Records match `j` for one term; returns true when the term is done.
    fn add(&self, j: usize, count: &mut u32, flat: &mut Vec<Value>, term: &mut Vec<Value>) -> bool {
        *count += 1;
        if self.per_term == 1 {
            flat.push(Value::Number(j as f64));
            return true;
        }
        term.push(Value::Number(j as f64));
        self.per_term > 1 && *count >= self.per_term
    }

    /// After a term: its list of matches, unless results are flat.
    fn finish(&self, flat: &mut Vec<Value>, term: Vec<Value>) {
        if self.per_term != 1 {
            flat.push(Value::vector(term));
        }
    }
}

/// `search(match, table[, num_returns_per_match[, index_col_num]])`, every form:
/// a number, each character of a string, or each element of a vector, looked up in a
/// string or in a vector's column.
pub(super) fn search(cx: &mut Call) -> Value {
    if cx.n() < 2 {
        return cx.count_warning();
    }
    let (find, table) = (cx.args[0], cx.args[1]);
    let m = Matches {
        per_term: cx.args.get(2).map_or(1, |v| to_c_uint(v.to_f64())),
    };
    let col = cx.args.get(3).map_or(0, |v| to_c_uint(v.to_f64())) as usize;
    // A number or vector element matches an entry equal to it (column 0 only), or an
    // entry whose column `col` equals it.
    let matches = |x: &Value, entry: &Value| {
        (col == 0 && equals(x, entry)) || entry.items().get(col).is_some_and(|e| equals(x, e))
    };
    let mut out = Vec::new();
    match find {
        Value::Number(_) => {
            let mut count = 0;
            for (j, entry) in table.items().iter().enumerate() {
                if matches(find, entry) {
                    out.push(Value::Number(j as f64));
                    count += 1;
                    if m.per_term != 0 && count >= m.per_term {
                        break;
                    }
                }
            }
        }
        Value::Str(s) => match table {
            Value::Str(t) => {
                for c in s.chars() {
                    let (mut count, mut term) = (0, Vec::new());
                    for (j, tc) in t.chars().enumerate() {
                        if c == tc && m.add(j, &mut count, &mut out, &mut term) {
                            break;
                        }
                    }
                    m.finish(&mut out, term);
                }
            }
            _ => return search_str_in_vector(cx, s, table.items(), &m, col),
        },
        Value::Vector(terms) => {
            for x in terms.iter() {
                let (mut count, mut term) = (0, Vec::new());
                for (j, entry) in table.items().iter().enumerate() {
                    if matches(x, entry) && m.add(j, &mut count, &mut out, &mut term) {
                        break;
                    }
                }
                if m.per_term == 1 && count == 0 {
                    out.push(Value::vector(Vec::new()));
                }
                m.finish(&mut out, term);
            }
        }
        _ => return Value::Undef,
    }
    Value::vector(out)
}

/// Each character of `s` against the first character of column `col` of each entry.
fn search_str_in_vector(cx: &mut Call, s: &str, table: &[Value], m: &Matches, col: usize) -> Value {
    let mut out = Vec::new();
    for c in s.chars() {
        let (mut count, mut term) = (0, Vec::new());
        for (j, entry) in table.iter().enumerate() {
            let Some(cell) = entry.items().get(col) else {
                cx.warn(format!(
                    "Invalid entry in search vector at index {j}, required number of values in the entry: {}. Invalid entry: {}",
                    (col as u32).wrapping_add(1),
                    entry.to_echo_string()
                ));
                return Value::vector(Vec::new());
            };
            let first = cell.to_str_string().chars().next();
            if first == Some(c) && m.add(j, &mut count, &mut out, &mut term) {
                break;
            }
        }
        if count == 0 {
            cx.warn(format!("search term not found: \"{c}\""));
        }
        m.finish(&mut out, term);
    }
    Value::vector(out)
}

/// The version this crate answers for: 2021.01 (Debian's build reports day 0).
pub const VERSION: [f64; 3] = [2021.0, 1.0, 0.0];

/// `version()`: `[2021, 1, 0]`.
pub(super) fn version() -> Value {
    Value::vector(VERSION.iter().map(|&x| Value::Number(x)).collect())
}

/// `version_num([v])`: `y * 10000 + m * 100 + d` of `version()` or of `v` (a vec2 or
/// vec3 of numbers).
pub(super) fn version_num(cx: &Call) -> Value {
    let given;
    let v = match cx.args.first() {
        Some(v) => *v,
        None => {
            given = version();
            &given
        }
    };
    let (y, m, d) = match v.as_vector() {
        Some([Value::Number(y), Value::Number(m)]) => (*y, *m, 0.0),
        Some([Value::Number(y), Value::Number(m), Value::Number(d)]) => (*y, *m, *d),
        _ => return Value::Undef,
    };
    Value::Number(y * 10000.0 + m * 100.0 + d)
}
