//! Operators and formatting, each expectation checked against `openscad` 2021.01.

use super::*;
use crate::lang::ast::{Expr, ExprKind, Parameter};
use crate::span::Span;

fn n(x: f64) -> Value {
    Value::Number(x)
}
fn s(x: &str) -> Value {
    Value::str(x)
}
fn v(items: Vec<Value>) -> Value {
    Value::vector(items)
}
fn nums(xs: &[f64]) -> Value {
    v(xs.iter().map(|&x| n(x)).collect())
}
fn r(b: f64, st: f64, e: f64) -> Value {
    Value::Range(RangeValue::new(b, st, e))
}
fn b(x: bool) -> Value {
    Value::Bool(x)
}
fn expr(kind: ExprKind) -> Expr {
    Expr {
        kind,
        span: Span::default(),
    }
}
fn func(params: &[(&str, Option<f64>)]) -> Value {
    let lit = FunctionLit {
        params: params
            .iter()
            .map(|(name, d)| Parameter {
                name: Rc::from(*name),
                default: d.map(|x| expr(ExprKind::Number(x))),
                span: Span::default(),
            })
            .collect(),
        body: expr(ExprKind::Binary(
            BinaryOp::Mul,
            Box::new(expr(ExprKind::Var(Rc::from("x")))),
            Box::new(expr(ExprKind::Var(Rc::from("x")))),
        )),
    };
    Value::Function(Rc::new(FunctionValue {
        lit: Rc::new(lit),
        env: Rc::new(crate::lang::eval::Frame::default()),
    }))
}

/// `a op b` printed as echo prints it, and the warning (if any).
fn op(o: BinaryOp, a: &Value, b: &Value) -> (String, Option<String>) {
    let (val, w) = binary(o, a, b);
    (val.to_echo_string(), w)
}

fn label(o: BinaryOp, a: &Value, b: &Value) -> String {
    format!("{} {o:?} {}", a.to_echo_string(), b.to_echo_string())
}

fn ok(o: BinaryOp, a: Value, b: Value, want: &str) {
    let (got, w) = op(o, &a, &b);
    assert_eq!((got.as_str(), w), (want, None), "{}", label(o, &a, &b));
}

fn warns(o: BinaryOp, a: Value, b: Value, want: &str) {
    let (got, w) = op(o, &a, &b);
    let want = ("undef", Some(want));
    assert_eq!((got.as_str(), w.as_deref()), want, "{}", label(o, &a, &b));
}

use BinaryOp::*;

#[test]
fn type_names_in_warnings() {
    let f = func(&[("x", None)]);
    warns(Add, n(1.0), s("a"), "undefined operation (number + string)");
    warns(Add, b(true), n(1.0), "undefined operation (bool + number)");
    warns(
        Add,
        Value::Undef,
        n(1.0),
        "undefined operation (undefined + number)",
    );
    warns(
        Add,
        nums(&[1.0]),
        n(1.0),
        "undefined operation (vector + number)",
    );
    warns(
        Add,
        r(0.0, 1.0, 2.0),
        n(1.0),
        "undefined operation (range + number)",
    );
    warns(Add, f, n(1.0), "undefined operation (function + number)");
    warns(Sub, s("a"), s("b"), "undefined operation (string - string)");
    warns(Add, b(true), b(true), "undefined operation (bool + bool)");
    warns(Add, s("a"), s("b"), "undefined operation (string + string)");
    warns(Mod, n(1.0), s("a"), "undefined operation (number % string)");
    warns(
        Mod,
        nums(&[1.0]),
        n(2.0),
        "undefined operation (vector % number)",
    );
    warns(Pow, n(2.0), s("a"), "undefined operation (number ^ string)");
    warns(Div, s("a"), n(2.0), "undefined operation (string / number)");
}

#[test]
fn arithmetic() {
    ok(Add, n(1.0), n(2.0), "3");
    ok(Add, nums(&[1.0, 2.0]), nums(&[1.0, 2.0, 3.0]), "[2, 4]");
    ok(
        Add,
        v(vec![n(1.0), nums(&[2.0, 3.0])]),
        v(vec![n(1.0), nums(&[1.0, 1.0])]),
        "[2, [3, 4]]",
    );
    ok(Sub, nums(&[1.0, 2.0]), nums(&[3.0]), "[-2]");
    // A nested undefined element gives no warning.
    ok(
        Add,
        v(vec![n(1.0), s("a")]),
        nums(&[1.0, 2.0]),
        "[2, undef]",
    );
    ok(Add, v(vec![]), v(vec![]), "[]");
    ok(Div, nums(&[1.0, 2.0]), n(2.0), "[0.5, 1]");
    ok(Div, n(2.0), nums(&[1.0, 0.0]), "[2, inf]");
    ok(Div, v(vec![n(1.0), nums(&[2.0])]), n(2.0), "[0.5, [1]]");
    ok(Mod, n(5.0), n(3.0), "2");
    ok(Mod, n(-5.0), n(3.0), "-2");
    ok(Mod, n(5.0), n(0.0), "nan");
    ok(Pow, n(2.0), n(10.0), "1024");
    ok(Pow, n(-8.0), n(1.0 / 3.0), "nan");
    ok(Div, n(0.0), n(0.0), "nan");
    ok(Div, n(-1.0), n(0.0), "-inf");
}

#[test]
fn multiplication() {
    ok(Mul, n(2.0), n(3.0), "6");
    ok(Mul, v(vec![n(1.0), s("a")]), n(2.0), "[2, undef]");
    ok(Mul, n(2.0), nums(&[1.0, 2.0]), "[2, 4]");
    ok(Mul, v(vec![]), n(2.0), "[]");
    ok(Mul, n(2.0), v(vec![]), "[]");
    ok(Mul, nums(&[1.0, 2.0, 3.0]), nums(&[4.0, 5.0, 6.0]), "32");
    let m = v(vec![nums(&[1.0, 2.0]), nums(&[3.0, 4.0])]);
    ok(Mul, m.clone(), m.clone(), "[[7, 10], [15, 22]]");
    let id = v(vec![
        nums(&[1.0, 0.0, 0.0]),
        nums(&[0.0, 1.0, 0.0]),
        nums(&[0.0, 0.0, 1.0]),
    ]);
    ok(Mul, nums(&[1.0, 2.0, 3.0]), id, "[1, 2, 3]");
    let m23 = v(vec![nums(&[1.0, 2.0, 3.0]), nums(&[4.0, 5.0, 6.0])]);
    ok(Mul, m23, nums(&[1.0, 1.0, 1.0]), "[6, 15]");
    warns(
        Mul,
        nums(&[1.0, 2.0]),
        nums(&[1.0, 2.0, 3.0]),
        "vector*vector requires matching lengths (2 != 3)",
    );
    warns(
        Mul,
        v(vec![]),
        nums(&[1.0]),
        "Multiplication is undefined on empty vectors",
    );
    warns(
        Mul,
        m.clone(),
        nums(&[1.0, 2.0, 3.0]),
        "matrix*vector requires matrix column count to match vector length (2 != 3)",
    );
    warns(
        Mul,
        nums(&[1.0, 2.0, 3.0]),
        m.clone(),
        "vector*matrix requires vector length to match matrix row count (3 != 2)",
    );
    warns(
        Mul,
        m.clone(),
        v(vec![nums(&[1.0, 2.0, 3.0])]),
        "matrix*matrix requires left operand column count to match right operand row count (2 != 1)",
    );
    warns(
        Mul,
        v(vec![n(1.0), s("a")]),
        nums(&[1.0, 2.0]),
        "undefined operation (string * number)",
    );
    warns(
        Mul,
        nums(&[1.0, 2.0]),
        v(vec![n(1.0), s("a")]),
        "undefined operation (number * string)",
    );
    warns(
        Mul,
        v(vec![nums(&[1.0, 2.0])]),
        nums(&[3.0]),
        "matrix*vector requires matrix column count to match vector length (2 != 1)",
    );
    let bad = v(vec![nums(&[1.0, 2.0]), v(vec![n(3.0), s("a")])]);
    warns(
        Mul,
        bad.clone(),
        nums(&[1.0, 2.0]),
        "Matrix must contain only numbers. Problem at row 1, col 1",
    );
    let ragged = v(vec![nums(&[1.0, 2.0]), nums(&[3.0])]);
    warns(
        Mul,
        ragged.clone(),
        nums(&[1.0, 2.0]),
        "Matrix must be rectangular. Problem at row 1",
    );
    warns(
        Mul,
        m.clone(),
        v(vec![n(1.0), s("a")]),
        "Vector must contain only numbers. Problem at index 1",
    );
    warns(
        Mul,
        v(vec![s("a"), n(2.0)]),
        m.clone(),
        "undefined vector*vector multiplication where first elements are types string and vector",
    );
    warns(
        Mul,
        v(vec![s("a")]),
        v(vec![s("b")]),
        "undefined vector*vector multiplication where first elements are types string and string",
    );
    let wide = v(vec![nums(&[1.0, 2.0]), nums(&[3.0, 4.0, 5.0])]);
    warns(
        Mul,
        wide,
        m.clone(),
        "matrix*matrix left operand row length does not match right operand row count (3 != 2) at row 1",
    );
    // vector*matrix failures are also printed on the spot, without a location.
    let mut unlocated = Vec::new();
    let (val, w) = binary_ex(Mul, &nums(&[1.0, 2.0]), &bad, &mut unlocated);
    assert!(val.is_undef());
    assert_eq!(
        w.as_deref(),
        Some("Matrix must contain only numbers. Problem at row 1, col 1")
    );
    assert_eq!(
        unlocated,
        ["Matrix must contain only numbers. Problem at row 1, col 1"]
    );
    let mut unlocated = Vec::new();
    let (_, w) = binary_ex(Mul, &nums(&[1.0, 2.0]), &ragged, &mut unlocated);
    assert_eq!(
        w.as_deref(),
        Some("Matrix must be rectangular. Problem at row 1")
    );
    assert_eq!(unlocated, ["Matrix must be rectangular. Problem at row 1"]);
    let mut unlocated = Vec::new();
    let (_, w) = binary_ex(Mul, &m, &bad, &mut unlocated);
    assert_eq!(
        w.as_deref(),
        Some(
            "Matrix must contain only numbers. Problem at row 1, col 1\n\twhile processing left operand at row 0"
        )
    );
    assert_eq!(unlocated.len(), 1);
}

#[test]
fn equality() {
    let f = func(&[("x", None)]);
    let g = f.clone();
    let h = func(&[("x", None)]);
    assert!(equals(&Value::Undef, &Value::Undef));
    assert!(!equals(&n(1.0), &b(true)));
    assert!(!equals(&n(f64::NAN), &n(f64::NAN)));
    assert!(equals(&nums(&[1.0, 2.0]), &nums(&[1.0, 2.0])));
    assert!(equals(
        &v(vec![n(1.0), nums(&[2.0])]),
        &v(vec![n(1.0), nums(&[2.0])])
    ));
    assert!(!equals(&nums(&[1.0]), &nums(&[1.0, 2.0])));
    assert!(equals(&r(0.0, 1.0, 2.0), &r(0.0, 1.0, 2.0)));
    assert!(equals(&r(0.0, 1.0, 2.0), &r(0.0, 1.0, 2.5)));
    assert!(equals(&r(2.0, 1.0, 0.0), &r(3.0, 1.0, 0.0)), "both empty");
    assert!(!equals(&r(0.0, 1.0, 2.0), &r(0.0, 1.0, 3.0)));
    assert!(equals(&f, &g));
    assert!(!equals(&f, &h));
    assert!(equals(&s("a"), &s("a")));
    ok(Eq, n(1.0), b(true), "false");
    ok(Ne, f.clone(), g, "false");
    ok(Ne, f, h, "true");
    ok(Ne, n(f64::NAN), n(f64::NAN), "true");
    ok(Ne, Value::Undef, Value::Undef, "false");
    ok(Eq, nums(&[1.0, 2.0]), s("a"), "false");
}

#[test]
fn ordering() {
    ok(Lt, s("a"), s("b"), "true");
    ok(Lt, nums(&[1.0, 2.0]), nums(&[1.0, 3.0]), "true");
    ok(Lt, nums(&[1.0]), nums(&[1.0, 2.0]), "true");
    ok(Lt, v(vec![]), nums(&[1.0]), "true");
    ok(Lt, b(true), b(false), "false");
    ok(Lt, b(false), b(true), "true");
    ok(Le, n(1.0), n(1.0), "true");
    ok(Ge, n(f64::NAN), n(1.0), "false");
    ok(Gt, nums(&[2.0]), nums(&[1.0, 5.0]), "true");
    ok(Le, nums(&[1.0, 2.0]), nums(&[1.0, 2.0]), "true");
    ok(Ge, nums(&[1.0]), nums(&[1.0, 2.0]), "false");
    ok(Lt, r(0.0, 1.0, 2.0), r(1.0, 1.0, 2.0), "true");
    ok(Lt, r(0.0, 1.0, 2.0), r(0.0, 1.0, 3.0), "true");
    ok(Lt, r(2.0, 1.0, 0.0), r(0.0, 1.0, 3.0), "true");
    ok(Gt, r(0.0, 2.0, 3.0), r(0.0, 1.0, 9.0), "true");
    ok(Le, r(2.0, 1.0, 0.0), r(2.0, 1.0, 0.0), "true");
    ok(Ge, r(0.0, 1.0, 1.0), r(0.0, 1.0, 2.0), "false");
    warns(Lt, n(1.0), s("a"), "undefined operation (number < string)");
    warns(Lt, b(true), n(1.0), "undefined operation (bool < number)");
    warns(
        Ge,
        s("a"),
        nums(&[1.0]),
        "undefined operation (string >= vector)",
    );
    warns(
        Lt,
        Value::Undef,
        Value::Undef,
        "operation undefined (undefined < undefined)",
    );
    let f = func(&[]);
    warns(
        Le,
        f.clone(),
        f,
        "operation undefined (function <= function)",
    );
    warns(
        Lt,
        v(vec![n(1.0), s("a")]),
        nums(&[1.0, 2.0]),
        "undefined operation (string < number)\n\tin vector comparison at index 1",
    );
    warns(
        Lt,
        nums(&[1.0, 2.0, 3.0]),
        v(vec![n(1.0), s("a")]),
        "undefined operation (number < string)\n\tin vector comparison at index 1",
    );
    warns(
        Lt,
        v(vec![nums(&[1.0]), s("a")]),
        v(vec![nums(&[1.0]), n(1.0)]),
        "undefined operation (string < number)\n\tin vector comparison at index 1",
    );
    warns(
        Lt,
        v(vec![v(vec![n(1.0), s("a")])]),
        v(vec![nums(&[1.0, 2.0])]),
        "undefined operation (string < number)\n\tin vector comparison at index 1\n\tin vector comparison at index 0",
    );
    // `>` on vectors is `<` with the operands swapped, and says so.
    warns(
        Gt,
        v(vec![n(1.0), s("a")]),
        nums(&[1.0, 2.0]),
        "undefined operation (number < string)\n\tin vector comparison at index 1",
    );
}

#[test]
fn unary_operators() {
    let neg = |a: Value| {
        let (val, w) = unary(UnaryOp::Neg, &a);
        (val.to_echo_string(), w)
    };
    assert_eq!(neg(n(2.0)), ("-2".into(), None));
    assert_eq!(
        neg(v(vec![n(1.0), v(vec![n(2.0), s("a")])])),
        ("[-1, [-2, undef]]".into(), None)
    );
    assert_eq!(
        neg(b(true)),
        ("undef".into(), Some("undefined operation (-bool)".into()))
    );
    assert_eq!(
        neg(Value::Undef).1.as_deref(),
        Some("undefined operation (-undefined)")
    );
    assert_eq!(
        neg(s("a")).1.as_deref(),
        Some("undefined operation (-string)")
    );
    let not = |a: Value| unary(UnaryOp::Not, &a).0.to_echo_string();
    assert_eq!(not(Value::Undef), "true");
    assert_eq!(not(n(0.0)), "true");
    assert_eq!(not(s("")), "true");
    assert_eq!(not(v(vec![])), "true");
    assert_eq!(not(nums(&[0.0])), "false");
    assert_eq!(not(n(f64::NAN)), "false");
    assert_eq!(not(r(2.0, 1.0, 0.0)), "false");
    assert_eq!(unary(UnaryOp::Plus, &s("a")).0.to_echo_string(), "\"a\"");
    assert_eq!(unary(UnaryOp::BitNot, &n(5.0)).0.to_echo_string(), "-6");
    assert_eq!(
        unary(UnaryOp::BitNot, &s("a")).1.as_deref(),
        Some("undefined operation (~string)")
    );
}

#[test]
fn bitwise_operators() {
    ok(BitAnd, n(5.0), n(3.0), "1");
    ok(BitOr, n(5.0), n(3.0), "7");
    ok(Shl, n(1.0), n(3.0), "8");
    ok(Shr, n(256.0), n(4.0), "16");
    ok(Shr, n(-1.0), n(1.0), "-1");
    ok(BitAnd, n(5.7), n(3.9), "1");
    ok(Shl, n(1.0), n(63.0), "-9.22337e+18");
    warns(Shl, n(1.0), n(64.0), "shift too large");
    warns(Shr, n(1.0), n(-1.0), "negative shift");
    warns(
        BitAnd,
        s("a"),
        n(1.0),
        "undefined operation (string & number)",
    );
    warns(
        BitOr,
        n(1.0),
        Value::Undef,
        "undefined operation (number | undefined)",
    );
}

#[test]
fn truthiness() {
    assert!(!Value::Undef.to_bool());
    assert!(n(f64::NAN).to_bool());
    assert!(!n(-0.0).to_bool());
    assert!(s("a").to_bool());
    assert!(r(2.0, 1.0, 0.0).to_bool());
    assert!(func(&[]).to_bool());
    assert!(!b(false).to_bool());
}

#[test]
fn range_counts() {
    let len = |b: f64, s: f64, e: f64| RangeValue::new(b, s, e).len();
    assert_eq!(len(0.0, 0.1, 1.0), 11);
    assert_eq!(len(0.0, 1.0, 2.0), 3);
    assert_eq!(len(0.0, 1.0, 2.5), 3);
    assert_eq!(len(5.0, 1.0, 5.0), 1);
    assert_eq!(len(0.0, f64::INFINITY, 1.0), 1);
    assert_eq!(len(0.0, f64::NAN, 3.0), 0);
    assert_eq!(len(f64::NAN, 1.0, 3.0), 0);
    assert_eq!(len(0.0, 1.0, f64::NAN), 0);
    assert_eq!(len(2.0, 1.0, 0.0), 0);
    assert_eq!(len(0.0, -1.0, 2.0), 0);
    assert_eq!(len(2.0, -1.0, 0.0), 3);
    assert_eq!(len(0.0, 0.0, 1.0), RangeValue::INFINITE);
    assert_eq!(len(0.0, 1.0, f64::INFINITY), RangeValue::INFINITE);
    assert_eq!(len(f64::NEG_INFINITY, 1.0, 0.0), RangeValue::INFINITE);
    assert_eq!(len(1.0, 0.0, 1.0), 1);
    // 2021.01's conversion past u32::MAX (checked with `for` over these ranges).
    assert_eq!(len(0.0, 1.0, 4_294_967_301.0), 5);
    assert_eq!(len(0.0, 1.0, 4_294_967_295.5), RangeValue::INFINITE);
    assert_eq!(len(0.0, 1.0, 4_294_967_296.0), RangeValue::INFINITE);
    let tenth = RangeValue::new(0.0, 0.1, 1.0);
    let values: Vec<String> = tenth.iter().map(crate::numfmt::echo).collect();
    assert_eq!(
        values.join(", "),
        "0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1"
    );
    assert_eq!(tenth.nth(3), 0.0 + 3.0 * 0.1);
    assert!(RangeValue::new(2.0, 1.0, 0.0).is_empty());
    let once = RangeValue::new(0.0, f64::INFINITY, 1.0);
    assert_eq!(once.iter().collect::<Vec<_>>(), [0.0]);
}

#[test]
fn range_literals() {
    let (rg, w) = RangeValue::from_literal(2.0, 1.0, 0.0);
    assert_eq!(rg, RangeValue::new(2.0, 1.0, 0.0));
    assert_eq!(
        w.as_deref(),
        Some("begin is greater than the end, but step is positive")
    );
    let (rg, w) = RangeValue::from_literal(0.0, -1.0, 2.0);
    assert_eq!(rg, RangeValue::new(0.0, -1.0, 2.0));
    assert_eq!(
        w.as_deref(),
        Some("begin is smaller than the end, but step is negative")
    );
    assert_eq!(RangeValue::from_literal(0.0, 0.5, 2.0).1, None);
    let (rg, w) = RangeValue::from_pair(2.0, 0.0);
    assert_eq!(rg, RangeValue::new(0.0, 1.0, 2.0));
    assert_eq!(w.as_deref(), Some(RANGE_SWAP_DEPRECATION));
    assert_eq!(
        RangeValue::from_pair(0.0, 2.0),
        (RangeValue::new(0.0, 1.0, 2.0), None)
    );
}

#[test]
fn indexing() {
    let vec3 = nums(&[1.0, 2.0, 3.0]);
    let at = |a: &Value, i: Value| index(a, &i).to_echo_string();
    assert_eq!(at(&vec3, n(-0.5)), "1");
    assert_eq!(at(&vec3, n(2.9)), "3");
    assert_eq!(at(&vec3, n(3.0)), "undef");
    assert_eq!(at(&vec3, n(-1.0)), "undef");
    assert_eq!(at(&vec3, b(true)), "undef");
    assert_eq!(at(&vec3, s("a")), "undef");
    assert_eq!(at(&vec3, n(f64::INFINITY)), "undef");
    assert_eq!(at(&vec3, n(f64::NAN)), "undef");
    assert_eq!(at(&s("abc"), n(-0.9)), "\"a\"");
    assert_eq!(at(&s("abc"), n(3.0)), "undef");
    assert_eq!(at(&s("abc"), n(1.5)), "\"b\"");
    assert_eq!(at(&s("a↑b😀"), n(3.0)), "\"😀\"");
    assert_eq!(at(&s("a↑b😀"), n(1.0)), "\"↑\"");
    let rg = r(0.0, 0.1, 1.0);
    assert_eq!(at(&rg, n(1.0)), "0.1");
    assert_eq!(at(&rg, n(2.0)), "1");
    assert_eq!(at(&rg, n(3.0)), "undef");
    assert_eq!(at(&n(1.0), n(0.0)), "undef");
    assert_eq!(at(&Value::Undef, n(0.0)), "undef");
    let m = |a: &Value, name: &str| member(a, name).to_echo_string();
    assert_eq!(m(&vec3, "x"), "1");
    assert_eq!(m(&vec3, "y"), "2");
    assert_eq!(m(&vec3, "z"), "3");
    assert_eq!(m(&vec3, "w"), "undef");
    assert_eq!(m(&nums(&[1.0]), "y"), "undef");
    assert_eq!(m(&s("abc"), "x"), "undef");
    assert_eq!(m(&Value::Undef, "x"), "undef");
    let rg = r(0.0, 1.0, 2.0);
    assert_eq!(m(&rg, "begin"), "0");
    assert_eq!(m(&rg, "step"), "1");
    assert_eq!(m(&rg, "end"), "2");
    assert_eq!(m(&rg, "x"), "undef");
}

#[test]
fn formatting() {
    let text = s("a\"b\\c\nd\te");
    assert_eq!(text.to_echo_string(), "\"a\"b\\c\nd\te\"", "no escaping");
    assert_eq!(text.to_str_string(), "a\"b\\c\nd\te");
    let mixed = v(vec![s("a\"b\\c"), s("x")]);
    assert_eq!(mixed.to_echo_string(), "[\"a\"b\\c\", \"x\"]");
    assert_eq!(v(vec![s("a\"b")]).to_str_string(), "[\"a\"b\"]");
    assert_eq!(r(0.0, 1.0, 2.0).to_echo_string(), "[0 : 1 : 2]");
    assert_eq!(r(0.0, 0.5, 2.0).to_str_string(), "[0 : 0.5 : 2]");
    assert_eq!(r(0.0, -1.0, 2.0).to_echo_string(), "[0 : -1 : 2]");
    let all = v(vec![
        Value::Undef,
        b(true),
        b(false),
        v(vec![]),
        v(vec![v(vec![])]),
    ]);
    assert_eq!(all.to_echo_string(), "[undef, true, false, [], [[]]]");
    assert_eq!(n(-0.0).to_echo_string(), "0");
    assert_eq!(n(1e6).to_str_string(), "1e+6");
    assert_eq!(nums(&[1.0, 1.5e-7]).to_echo_string(), "[1, 1.5e-7]");
}

#[test]
fn function_values_print_as_source() {
    let f = func(&[("x", None), ("y", Some(2.0))]);
    let Value::Function(fv) = &f else {
        unreachable!()
    };
    let default = fv.lit.params[1].default.as_ref().unwrap();
    let want = format!("function(x, y = {default}) {}", fv.lit.body);
    assert_eq!(f.to_echo_string(), want);
    assert_eq!(f.to_str_string(), want);
    assert_eq!(v(vec![f.clone()]).to_echo_string(), format!("[{want}]"));
    let g = func(&[]);
    let Value::Function(gv) = &g else {
        unreachable!()
    };
    assert_eq!(g.to_echo_string(), format!("function() {}", gv.lit.body));
}
