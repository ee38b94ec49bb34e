//! Builtins, each expectation checked against `openscad` 2021.01.

use super::*;
use crate::lang::value::RangeValue;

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

/// Calls a builtin; returns the value and the warnings.
fn run(name: &str, args: &[Value]) -> (Value, Vec<String>) {
    let args: Vec<(Option<Rc<str>>, Value)> = args.iter().map(|a| (None, a.clone())).collect();
    let mut warnings = Vec::new();
    let value = call(name, &args, &mut warnings).expect("a builtin");
    (value, warnings)
}

/// The value as echo prints it; no warning allowed.
fn echo(name: &str, args: &[Value]) -> String {
    let (value, warnings) = run(name, args);
    assert!(warnings.is_empty(), "{name}: {warnings:?}");
    value.to_echo_string()
}

fn num(name: &str, args: &[Value]) -> f64 {
    let (value, warnings) = run(name, args);
    assert!(warnings.is_empty(), "{name}: {warnings:?}");
    value.as_number().expect("a number")
}

/// Undef with exactly this one warning.
fn warns(name: &str, args: &[Value], want: &str) {
    let (value, warnings) = run(name, args);
    assert!(value.is_undef(), "{name}: {}", value.to_echo_string());
    assert_eq!(warnings, [want], "{name}");
}

#[test]
fn unknown_names_are_not_builtins() {
    let mut w = Vec::new();
    assert!(call("cube", &[], &mut w).is_none());
    assert!(call("parent_module", &[], &mut w).is_none());
    assert!(!is_builtin("parent_module"));
    assert!(is_builtin("sin") && is_builtin("search") && is_builtin("is_undef"));
    assert!(BUILTINS.iter().all(|b| call(b, &[], &mut w).is_some()));
}

#[test]
fn trig_is_exact_at_special_angles() {
    assert_eq!(sin_degrees(30.0), 0.5);
    assert_eq!(cos_degrees(60.0), 0.5);
    assert_eq!(cos_degrees(90.0), 0.0);
    assert_eq!(tan_degrees(45.0), 1.0);
    assert_eq!(sin_degrees(45.0), std::f64::consts::FRAC_1_SQRT_2);
    assert_eq!(sin_degrees(60.0), 3f64.sqrt() / 2.0);
    assert_eq!(cos_degrees(30.0), 3f64.sqrt() / 2.0);
    assert_eq!(tan_degrees(60.0), 3f64.sqrt());
    assert_eq!(tan_degrees(30.0), 0.577_350_269_189_625_7); // not 1 / sqrt(3)
    assert_eq!(sin_degrees(180.0), 0.0);
    assert_eq!(sin_degrees(360.0), 0.0);
    assert_eq!(cos_degrees(180.0), -1.0);
    assert_eq!(cos_degrees(270.0), 0.0);
    assert_eq!(sin_degrees(-30.0), -0.5);
    assert_eq!(cos_degrees(-60.0), 0.5);
    assert_eq!(tan_degrees(90.0), f64::INFINITY);
    assert_eq!(tan_degrees(-90.0), f64::NEG_INFINITY);
    assert_eq!(tan_degrees(270.0), f64::NEG_INFINITY);
    assert_eq!(tan_degrees(0.0), 0.0);
    assert_eq!(tan_degrees(180.0), 0.0);
    assert!(sin_degrees(360.0 * 1e20).is_nan());
    assert!(sin_degrees(f64::INFINITY).is_nan() && cos_degrees(f64::NAN).is_nan());
    assert!(tan_degrees(f64::NAN).is_nan());
    assert_eq!(asin_degrees(0.5), 30.0);
    assert_eq!(acos_degrees(0.5), 60.0);
    assert_eq!(atan_degrees(1.0), 45.0);
    assert_eq!(atan2_degrees(1.0, 1.0), 45.0);
    assert_eq!(atan2_degrees(1.0, 0.0), 90.0);
    assert_eq!(asin_degrees(1.0), 90.0);
    assert!(acos_degrees(2.0).is_nan());
    // From `openscad` 2021.01 (echo): large angles, signs, the other quadrants.
    let e = |x: f64| crate::numfmt::echo(x);
    assert_eq!(e(sin_degrees(1e18)), "-0.788011");
    assert_eq!(e(cos_degrees(-1e18)), "-0.615661");
    assert_eq!(e(tan_degrees(1e18)), "-0.292886");
    assert_eq!(tan_degrees(-45.0), -1.0);
    assert_eq!(tan_degrees(135.0), -1.0);
    assert_eq!(tan_degrees(-135.0), 1.0);
    assert_eq!(tan_degrees(450.0), f64::INFINITY);
    assert_eq!(tan_degrees(-270.0), f64::INFINITY);
    assert_eq!(sin_degrees(540.0), 0.0);
    assert_eq!(cos_degrees(-180.0), -1.0);
    assert_eq!(atan2_degrees(0.0, -1.0), 180.0);
    assert_eq!(atan2_degrees(-0.0, -1.0), -180.0);
    assert_eq!(atan2_degrees(0.0, 0.0), 0.0);
    assert_eq!(atan_degrees(f64::INFINITY), 90.0);
    assert_eq!(asin_degrees(-1.0), -90.0);
    assert_eq!(acos_degrees(-1.0), 180.0);
    assert_eq!(asin_degrees(std::f64::consts::FRAC_1_SQRT_2), 45.0);
    assert_ne!(acos_degrees(0.500_000_000_000_000_1), 60.0);
}

/// Exact results of 2021.01 at ordinary angles (`echo(sin(a) == <value>)` printed true).
#[test]
fn trig_matches_openscad_bits() {
    let cases: &[(&str, f64, f64)] = &[
        ("sin", 15.0, 0.25881904510252074),
        ("cos", 15.0, 0.9659258262890683),
        ("tan", 15.0, 0.2679491924311227),
        ("sin", 1.0, 0.01745240643728351),
        ("cos", 89.0, 0.01745240643728351),
        ("tan", 89.0, 57.289961630759144),
        ("sin", 12.345, 0.21379769029187878),
        ("asin", 0.25, 14.477512185929925),
        ("acos", 0.1, 84.26082952273322),
        ("atan", 0.3, 16.69924423399362),
    ];
    for &(f, x, want) in cases {
        assert_eq!(num(f, &[n(x)]), want, "{f}({x})");
    }
    assert_eq!(num("atan2", &[n(0.25), n(0.3)]), 39.8055710922652);
}

#[test]
fn math_builtins() {
    assert_eq!(echo("abs", &[n(-2.0)]), "2");
    assert_eq!(echo("sign", &[n(-3.0)]), "-1");
    assert_eq!(echo("sign", &[n(0.0)]), "0");
    assert_eq!(echo("sign", &[n(f64::NAN)]), "0");
    assert_eq!(echo("round", &[n(2.5)]), "3");
    assert_eq!(echo("round", &[n(-2.5)]), "-3");
    assert_eq!(echo("round", &[n(0.499_999_999_999_999_94)]), "0");
    assert_eq!(echo("ceil", &[n(1.1)]), "2");
    assert_eq!(echo("floor", &[n(-1.1)]), "-2");
    assert_eq!(echo("sqrt", &[n(-1.0)]), "nan");
    assert_eq!(echo("exp", &[n(1.0)]), "2.71828");
    assert_eq!(echo("ln", &[n(10.0)]), "2.30259");
    assert_eq!(num("log", &[n(100.0)]), 2.0);
    assert_eq!(num("log", &[n(2.0), n(8.0)]), 3.0);
    assert_eq!(echo("log", &[n(0.0)]), "-inf");
    assert_eq!(echo("pow", &[n(2.0), n(0.5)]), "1.41421");
    assert_eq!(echo("sin", &[n(30.0)]), "0.5");
    warns("sin", &[], "sin() number of parameters does not match");
    warns(
        "sin",
        &[n(1.0), n(2.0)],
        "sin() number of parameters does not match",
    );
    warns("sin", &[s("a")], "sin() parameter could not be converted");
    warns("abs", &[s("a")], "abs() parameter could not be converted");
    warns(
        "sign",
        &[nums(&[1.0])],
        "sign() parameter could not be converted",
    );
    warns(
        "round",
        &[s("x")],
        "round() parameter could not be converted",
    );
    warns(
        "pow",
        &[n(2.0)],
        "pow() number of parameters does not match",
    );
    warns(
        "pow",
        &[n(2.0), s("a")],
        "pow() parameter could not be converted",
    );
    warns(
        "atan2",
        &[n(1.0)],
        "atan2() number of parameters does not match",
    );
    warns("log", &[s("a")], "log() parameter could not be converted");
    warns(
        "log",
        &[n(2.0), s("a")],
        "log() parameter could not be converted",
    );
    warns(
        "log",
        &[n(1.0), n(2.0), n(3.0)],
        "log() number of parameters does not match",
    );
    warns("exp", &[s("a")], "exp() parameter could not be converted");
    warns("sqrt", &[], "sqrt() number of parameters does not match");
}

#[test]
fn min_and_max() {
    assert_eq!(echo("min", &[n(3.0), n(1.0), n(2.0)]), "1");
    assert_eq!(echo("max", &[n(3.0), n(1.0), n(2.0)]), "3");
    assert_eq!(echo("min", &[nums(&[3.0, 1.0, 2.0])]), "1");
    assert_eq!(echo("max", &[v(vec![n(3.0), s("a"), n(2.0)])]), "3");
    assert_eq!(echo("max", &[v(vec![n(1.0), s("a")])]), "1");
    assert_eq!(echo("min", &[n(1.0)]), "1");
    assert_eq!(echo("min", &[nums(&[1.0])]), "1");
    assert_eq!(echo("min", &[v(vec![s("b"), s("a")])]), "\"a\"");
    assert_eq!(echo("max", &[v(vec![nums(&[1.0]), nums(&[2.0])])]), "[2]");
    assert_eq!(echo("min", &[n(f64::NAN), n(1.0)]), "nan");
    assert_eq!(echo("min", &[n(1.0), n(f64::NAN)]), "1");
    warns("min", &[], "min() number of parameters does not match");
    warns("min", &[s("a")], "min() parameter could not be converted");
    warns(
        "min",
        &[v(vec![])],
        "min() parameter could not be converted",
    );
    warns(
        "min",
        &[n(1.0), s("a")],
        "min() parameter could not be converted",
    );
    warns(
        "max",
        &[n(1.0), nums(&[2.0])],
        "max() parameter could not be converted",
    );
}

#[test]
fn norm_and_cross() {
    assert_eq!(echo("norm", &[nums(&[3.0, 4.0])]), "5");
    assert_eq!(echo("norm", &[v(vec![])]), "0");
    assert_eq!(echo("norm", &[n(1.0)]), "undef");
    warns(
        "norm",
        &[v(vec![n(1.0), s("a")])],
        "Incorrect arguments to norm()",
    );
    warns("norm", &[], "norm() number of parameters does not match");
    let (x, y) = (nums(&[1.0, 0.0, 0.0]), nums(&[0.0, 1.0, 0.0]));
    assert_eq!(echo("cross", &[x, y]), "[0, 0, 1]");
    assert_eq!(echo("cross", &[nums(&[1.0, 2.0]), nums(&[3.0, 4.0])]), "-2");
    assert_eq!(
        echo("cross", &[v(vec![n(1.0), s("a")]), nums(&[3.0, 4.0])]),
        "4"
    );
    warns(
        "cross",
        &[nums(&[1.0, 2.0]), nums(&[3.0])],
        "Invalid vector size of parameter for cross()",
    );
    warns(
        "cross",
        &[nums(&[1.0, 2.0, 3.0]), v(vec![n(1.0), s("a"), n(3.0)])],
        "Invalid value in parameter vector for cross()",
    );
    warns(
        "cross",
        &[nums(&[1.0, f64::NAN, 3.0]), nums(&[1.0, 2.0, 3.0])],
        "Invalid value (NaN) in parameter vector for cross()",
    );
    warns(
        "cross",
        &[nums(&[1.0, 2.0, 3.0]), nums(&[f64::INFINITY, 2.0, 3.0])],
        "Invalid value (INF) in parameter vector for cross()",
    );
    warns(
        "cross",
        &[n(1.0), n(2.0)],
        "Invalid type of parameters for cross()",
    );
    warns(
        "cross",
        &[n(1.0)],
        "Invalid number of parameters for cross()",
    );
}

#[test]
fn rands_with_seed_match_openscad() {
    let draws = |lo: f64, hi: f64, count: f64, seed: f64| -> Vec<f64> {
        let (value, warnings) = run("rands", &[n(lo), n(hi), n(count), n(seed)]);
        assert!(warnings.is_empty());
        value.items().iter().map(Value::to_f64).collect()
    };
    assert_eq!(
        draws(0.0, 1.0, 3.0, 42.0),
        [0.796542984287846, 0.18343478789336848, 0.7796909976126613]
    );
    assert_eq!(
        draws(0.0, 1.0, 3.0, 0.0),
        [0.5928446165166826, 0.8442657442565983, 0.8579456199898299]
    );
    assert_eq!(
        draws(0.0, 1.0, 2.0, -1.0),
        [0.11160666544400902, 0.5626933742110578]
    );
    assert_eq!(
        draws(5.0, 1.0, 2.0, 1.5),
        [4.107201782011096, 1.099723599102983]
    );
    assert_eq!(
        draws(0.0, 10.0, 2.0, 1e10),
        [4.1124766951669205, 4.522486071684878]
    );
    assert_eq!(draws(0.0, 1.0, 1.0, f64::INFINITY), [0.07767170663409012]);
    assert_eq!(draws(1.0, 1.0, 2.0, 3.0), [1.0, 1.0]);
    assert_eq!(draws(2.0, 1.0, 0.0, 3.0), Vec::<f64>::new());
    assert_eq!(
        draws(0.0, 1.0, 2.7, 3.0),
        [0.07072488045105661, 0.8399490424683662]
    );
    assert_eq!(
        draws(0.0, 1.0, -2.0, 3.0),
        [0.07072488045105661, 0.8399490424683662]
    );
    // 700 draws cross the generator's 624-word refill; the last one, as 2021.01 drew it.
    assert_eq!(draws(0.0, 1.0, 700.0, 7.0)[699], 0.33945364606071166);
    assert_eq!(
        draws(-100.0, 100.0, 5.0, 123456789.0),
        [
            98.1298281127975,
            -97.36910045453642,
            44.773138943573144,
            -72.97741138778794,
            61.171208520280146
        ]
    );
    assert_eq!(
        draws(0.0, 1.0, 2.0, 1e-300),
        [0.23869057169395522, 0.3717070447410199]
    );
    // A call without a seed continues the stream of the last seeded one.
    draws(0.0, 1.0, 2.0, 99.0);
    let (value, _) = run("rands", &[n(0.0), n(1.0), n(3.0)]);
    let more: Vec<f64> = value.items().iter().map(Value::to_f64).collect();
    assert_eq!(
        more,
        [0.7340626066609973, 0.7010090509502791, 0.19331310428866416]
    );
    warns(
        "rands",
        &[n(1.0), n(2.0)],
        "rands() number of parameters does not match",
    );
    assert!(run("rands", &[n(1.0), n(2.0), s("a")]).0.is_undef());
    assert!(run("rands", &[n(1.0), n(2.0), n(1.0), s("a")]).1.is_empty());
}

#[test]
fn seed_hash_is_pythons() {
    assert_eq!(math::hash_floating_point(0.0), 0);
    assert_eq!(math::hash_floating_point(42.0), 42);
    assert_eq!(math::hash_floating_point(-1.0), -1);
    assert_eq!(math::hash_floating_point(1.5), 1_073_741_825);
    assert_eq!(math::hash_floating_point(f64::INFINITY), 314_159);
    assert_eq!(math::hash_floating_point(f64::NEG_INFINITY), -314_159);
    assert_eq!(math::hash_floating_point(f64::NAN), 0);
    assert_eq!(
        math::hash_floating_point(1e10),
        (10_000_000_000u64 % 2_147_483_647) as i32
    );
}

#[test]
fn lists() {
    assert_eq!(echo("len", &[s("a↑b😀")]), "4");
    assert_eq!(echo("len", &[nums(&[1.0, 2.0])]), "2");
    warns(
        "len",
        &[Value::Range(RangeValue::new(0.0, 1.0, 3.0))],
        "len() parameter could not be converted",
    );
    warns(
        "len",
        &[Value::Undef],
        "len() parameter could not be converted",
    );
    warns("len", &[], "len() number of parameters does not match");
    let parts = [nums(&[1.0, 2.0]), n(3.0), v(vec![nums(&[4.0])]), s("ab")];
    assert_eq!(echo("concat", &parts), "[1, 2, 3, [4], \"ab\"]");
    assert_eq!(echo("concat", &[]), "[]");
    assert_eq!(echo("concat", &[v(vec![])]), "[]");
    assert_eq!(echo("version", &[]), "[2021, 1, 0]");
    assert_eq!(num("version_num", &[]), 20210100.0);
    assert_eq!(num("version_num", &[nums(&[2019.0, 5.0])]), 20190500.0);
    assert_eq!(num("version_num", &[nums(&[1.0, 2.0, 3.0])]), 10203.0);
    assert_eq!(echo("version_num", &[s("a")]), "undef");
}

#[test]
fn type_tests() {
    let f = run("is_function", &[Value::Undef]).0;
    assert_eq!(f.to_echo_string(), "false");
    assert_eq!(echo("is_undef", &[Value::Undef]), "true");
    assert_eq!(echo("is_undef", &[n(1.0)]), "false");
    assert_eq!(echo("is_list", &[v(vec![])]), "true");
    assert_eq!(echo("is_list", &[s("a")]), "false");
    assert_eq!(echo("is_num", &[n(1.0)]), "true");
    assert_eq!(echo("is_num", &[n(f64::NAN)]), "false");
    assert_eq!(echo("is_num", &[n(f64::INFINITY)]), "true");
    assert_eq!(echo("is_bool", &[Value::Bool(true)]), "true");
    assert_eq!(echo("is_string", &[s("")]), "true");
    assert_eq!(echo("is_function", &[n(1.0)]), "false");
    warns(
        "is_undef",
        &[],
        "is_undef() number of parameters does not match",
    );
    warns(
        "is_num",
        &[n(1.0), n(2.0)],
        "is_num() number of parameters does not match",
    );
}

#[test]
fn lookup_interpolates_and_clamps() {
    let table = v(vec![nums(&[1.0, 10.0]), nums(&[2.0, 20.0])]);
    assert_eq!(echo("lookup", &[n(0.0), table.clone()]), "10");
    assert_eq!(echo("lookup", &[n(1.5), table.clone()]), "15");
    assert_eq!(echo("lookup", &[n(3.0), table]), "20");
    let reversed = v(vec![nums(&[2.0, 20.0]), nums(&[1.0, 10.0])]);
    assert_eq!(echo("lookup", &[n(1.5), reversed]), "15");
    assert_eq!(echo("lookup", &[n(1.0), v(vec![nums(&[1.0, 10.0])])]), "10");
    assert_eq!(echo("lookup", &[n(1.0), nums(&[1.0, 2.0])]), "undef");
    assert_eq!(echo("lookup", &[n(1.0), v(vec![])]), "undef");
    let skips = v(vec![
        nums(&[1.0, 10.0]),
        v(vec![s("a"), n(3.0)]),
        nums(&[3.0, 30.0]),
    ]);
    assert_eq!(echo("lookup", &[n(2.0), skips]), "20");
    let wide_first = v(vec![nums(&[1.0, 2.0, 3.0]), nums(&[4.0, 5.0])]);
    assert_eq!(echo("lookup", &[n(5.0), wide_first]), "undef");
    let wide_later = v(vec![nums(&[4.0, 5.0]), nums(&[1.0, 2.0, 3.0])]);
    assert_eq!(echo("lookup", &[n(5.0), wide_later]), "5");
    let one = v(vec![nums(&[1.0, 2.0])]);
    let inf = "lookup(inf, ...) first argument is not a number";
    warns("lookup", &[n(f64::INFINITY), one], inf);
    warns(
        "lookup",
        &[n(1.0)],
        "lookup() number of parameters does not match",
    );
    warns(
        "lookup",
        &[s("a"), v(vec![nums(&[1.0, 2.0])])],
        "lookup(\"a\", ...) first argument is not a number",
    );
    warns(
        "lookup",
        &[n(f64::NAN), v(vec![nums(&[1.0, 2.0])])],
        "lookup(nan, ...) first argument is not a number",
    );
}

#[test]
fn search_forms() {
    let pairs: &[(&str, f64)] = &[
        ("a", 1.0),
        ("b", 2.0),
        ("c", 3.0),
        ("d", 4.0),
        ("a", 5.0),
        ("b", 6.0),
        ("c", 7.0),
        ("d", 8.0),
        ("e", 9.0),
    ];
    let t = v(pairs.iter().map(|(k, x)| v(vec![s(k), n(*x)])).collect());
    assert_eq!(echo("search", &[s("a"), s("abcdabcd")]), "[0]");
    assert_eq!(echo("search", &[s("a"), s("abcdabcd"), n(0.0)]), "[[0, 4]]");
    assert_eq!(echo("search", &[s("e"), s("abcdabcd"), n(1.0)]), "[]");
    assert_eq!(echo("search", &[s("a"), t.clone()]), "[0]");
    assert_eq!(echo("search", &[n(3.0), t.clone(), n(0.0), n(1.0)]), "[2]");
    assert_eq!(
        echo("search", &[s("abc"), t.clone(), n(0.0)]),
        "[[0, 4], [1, 5], [2, 6]]"
    );
    assert_eq!(echo("search", &[s("abc"), t.clone(), n(1.0)]), "[0, 1, 2]");
    assert_eq!(
        echo("search", &[s("abce"), t.clone(), n(2.0)]),
        "[[0, 4], [1, 5], [2, 6], [8]]"
    );
    let (found, w) = run("search", &[s("aex"), t]);
    assert_eq!(found.to_echo_string(), "[0, 8]");
    assert_eq!(w, ["search term not found: \"x\""]);
    let list = nums(&[1.0, 2.0, 5.0, 1.0]);
    assert_eq!(echo("search", &[nums(&[1.0, 5.0]), list.clone()]), "[0, 2]");
    assert_eq!(
        echo("search", &[nums(&[1.0, 5.0]), list.clone(), n(0.0)]),
        "[[0, 3], [2]]"
    );
    assert_eq!(echo("search", &[nums(&[1.0, 9.0]), list]), "[0, []]");
    let rows = v(vec![
        nums(&[1.0, 2.0]),
        nums(&[3.0, 4.0]),
        nums(&[1.0, 2.0]),
    ]);
    assert_eq!(echo("search", &[v(vec![nums(&[1.0, 2.0])]), rows]), "[0]");
    let words = v(vec![s("a"), s("b"), s("zz"), s("b")]);
    assert_eq!(echo("search", &[v(vec![s("b"), s("zz")]), words]), "[1, 2]");
    let ones = nums(&[1.0, 2.0, 1.0]);
    assert_eq!(echo("search", &[n(1.0), ones.clone()]), "[0]");
    assert_eq!(echo("search", &[n(1.0), ones, n(0.0)]), "[0, 2]");
    let cols = v(vec![nums(&[0.0, 1.0]), nums(&[1.0, 1.0])]);
    assert_eq!(echo("search", &[n(1.0), cols, n(0.0), n(1.0)]), "[0, 1]");
    assert_eq!(
        echo("search", &[Value::Bool(true), v(vec![Value::Bool(true)])]),
        "undef"
    );
    assert_eq!(
        echo("search", &[Value::Undef, v(vec![Value::Undef])]),
        "undef"
    );
    let (none, w) = run("search", &[s("a"), n(5.0)]);
    assert_eq!(none.to_echo_string(), "[]");
    assert_eq!(w, ["search term not found: \"a\""]);
    assert_eq!(echo("search", &[n(5.0), s("abc")]), "[]");
    let holes = v(vec![v(vec![s("a")]), v(vec![]), v(vec![s("b")])]);
    assert_eq!(echo("search", &[s("a"), holes]), "[0]");
    assert_eq!(echo("search", &[s(""), s("abc")]), "[]");
    assert_eq!(echo("search", &[s("a"), s("")]), "[]");
    assert_eq!(echo("search", &[s("ab"), s("xaxb"), n(0.0)]), "[[1], [3]]");
    let mixed = v(vec![nums(&[1.0, 2.0]), nums(&[2.0, 3.0]), n(2.0)]);
    assert_eq!(echo("search", &[n(2.0), mixed, n(1.0), n(0.0)]), "[1]");
    let (bad, w) = run("search", &[s("a"), v(vec![s("abc"), s("xa")])]);
    assert_eq!(bad.to_echo_string(), "[]");
    assert_eq!(
        w,
        [
            "Invalid entry in search vector at index 0, required number of values in the entry: 1. Invalid entry: \"abc\""
        ]
    );
    let (_, w) = run(
        "search",
        &[s("a"), v(vec![v(vec![s("a")])]), n(1.0), n(-1.0)],
    );
    assert_eq!(
        w,
        [
            "Invalid entry in search vector at index 0, required number of values in the entry: 0. Invalid entry: [\"a\"]"
        ]
    );
    assert_eq!(echo("search", &[s("a"), s("aaa"), n(-1.0)]), "[[0, 1, 2]]");
    assert_eq!(
        echo("search", &[n(1.0), nums(&[1.0, 1.0, 1.0]), n(-1.0)]),
        "[0, 1, 2]"
    );
    let first_chars = v(vec![nums(&[1.0]), v(vec![s("a"), n(2.0)])]);
    assert_eq!(echo("search", &[s("a"), first_chars]), "[1]");
    assert_eq!(
        echo("search", &[s("😀a"), s("a😀a"), n(0.0)]),
        "[[1], [0, 2]]"
    );
    warns(
        "search",
        &[n(1.0)],
        "search() number of parameters does not match",
    );
}

#[test]
fn strings() {
    let parts = [
        n(1.0),
        s("a"),
        v(vec![n(1.0), s("b")]),
        Value::Bool(true),
        Value::Undef,
        n(1.5e-7),
    ];
    assert_eq!(echo("str", &parts), "\"1a[1, \"b\"]trueundef1.5e-7\"");
    assert_eq!(echo("str", &[n(0.1)]), "\"0.1\"");
    assert_eq!(echo("str", &[n(1e21)]), "\"1e+21\"");
    assert_eq!(echo("str", &[]), "\"\"");
    assert_eq!(echo("chr", &[n(65.0)]), "\"A\"");
    assert_eq!(echo("chr", &[nums(&[65.0, 66.0, 67.0])]), "\"ABC\"");
    assert_eq!(
        echo("chr", &[Value::Range(RangeValue::new(65.0, 1.0, 67.0))]),
        "\"ABC\""
    );
    for bad in [0.0, -1.0, 1_114_112.0, 55296.0, 0.5] {
        assert_eq!(echo("chr", &[n(bad)]), "\"\"", "chr({bad})");
    }
    assert_eq!(echo("chr", &[n(65.0), n(66.0)]), "\"AB\"");
    assert_eq!(echo("chr", &[s("a"), n(66.0)]), "\"B\"");
    assert_eq!(echo("chr", &[n(65.7)]), "\"A\"");
    assert_eq!(echo("chr", &[Value::Bool(true)]), "\"\"");
    assert_eq!(echo("chr", &[v(vec![nums(&[65.0])])]), "\"A\"");
    assert_eq!(echo("chr", &[n(8364.0)]), "\"€\"");
    let (long, w) = run("chr", &[Value::Range(RangeValue::new(1.0, 1.0, 10000.0))]);
    assert_eq!(long.to_echo_string(), "\"\"");
    assert_eq!(
        w,
        ["Bad range parameter in for statement: too many elements (10000)."]
    );
    assert_eq!(echo("ord", &[s("A")]), "65");
    assert_eq!(echo("ord", &[s("€")]), "8364");
    assert_eq!(echo("ord", &[s("ab")]), "97");
    assert_eq!(echo("ord", &[s("")]), "undef");
    assert_eq!(echo("ord", &[]), "undef");
    warns(
        "ord",
        &[s("a"), s("b")],
        "ord() called with 2 arguments, only 1 argument expected",
    );
    warns("ord", &[n(1.0)], "ord() argument 1 is not of type string");
    warns(
        "ord",
        &[nums(&[1.0])],
        "ord() argument [1] is not of type string",
    );
}

#[test]
fn names_are_ignored() {
    let named = |name: &str, x: f64| (Some(Rc::from(name)), n(x));
    let mut w = Vec::new();
    let pow = call("pow", &[named("e", 2.0), named("b", 3.0)], &mut w).unwrap();
    assert_eq!(pow.to_echo_string(), "8");
    assert!(w.is_empty());
}
