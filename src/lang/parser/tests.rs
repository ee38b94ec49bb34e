//! Parser tests: precedence, literals, comprehensions, statements and scopes, modifiers,
//! reassignment, hoisting, errors and recovery, nesting limits, and property tests (no
//! panic on any input; printing then reparsing prints the same). Files: `tests/files.rs`.

mod files;
mod props;

use super::{MAX_DEPTH, parse_text};
use crate::lang::ast::*;
use crate::lang::diag::{Diagnostic, Severity};
use crate::lang::source::SourceMap;

/// Parses a whole program; returns the top scope and the diagnostics.
pub(super) fn program(src: &str) -> (Scope, Vec<Diagnostic>, SourceMap) {
    let (sources, out) = parse_text("t.scad", src);
    ((*out.program.scope).clone(), out.diagnostics, sources)
}

fn errors(src: &str) -> Vec<Diagnostic> {
    program(src)
        .1
        .into_iter()
        .filter(|d| d.is_error())
        .collect()
}

/// Parses `x = SRC;` and returns the expression.
pub(super) fn expr(src: &str) -> Expr {
    let (scope, diags, _) = program(&format!("x = {src};"));
    assert!(
        diags.iter().all(|d| !d.is_error()),
        "errors for {src:?}: {diags:?}"
    );
    scope.assignments[0].value.clone()
}

/// Parses an expression and prints it back as OpenSCAD does.
fn p(src: &str) -> String {
    expr(src).to_string()
}

fn is_syntax_error(src: &str) -> bool {
    let (_, diags, _) = program(&format!("x = {src};"));
    diags.iter().any(|d| d.is_error())
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(p("-2^2"), "-(2 ^ 2)");
    assert_eq!(p("4^3^2"), "(4 ^ (3 ^ 2))");
    assert_eq!(p("16^-2^-2"), "(16 ^ -(2 ^ -2))");
    assert_eq!(p("2 * -3 - 5"), "((2 * -3) - 5)");
    assert_eq!(p("!a^b"), "!(a ^ b)");
    assert_eq!(
        p("1 + 2 * 3 % 4 / 5 - 6"),
        "((1 + (((2 * 3) % 4) / 5)) - 6)"
    );
    assert_eq!(
        p("a || b && c == d < e + f"),
        "(a || (b && (c == (d < (e + f)))))"
    );
    assert_eq!(p("a < b | c & d << e"), "(a < (b | (c & (d << e))))");
    assert_eq!(p("a ? b : c ? d : e"), "(a ? b : (c ? d : e))");
    assert_eq!(p("a ? b ? 1 : 2 : 3"), "(a ? (b ? 1 : 2) : 3)");
    assert_eq!(p("a || b ? c : d"), "((a || b) ? c : d)");
    assert_eq!(p("1 - 2 - 3"), "((1 - 2) - 3)");
    assert_eq!(p("a == b != c"), "((a == b) != c)");
    assert_eq!(p("-x^2"), "-(x ^ 2)");
    assert_eq!(p("2^-x"), "(2 ^ -x)");
    assert_eq!(p("~x | y"), "(~x | y)");
    // Prefix forms extend as far right as possible.
    assert_eq!(p("function(x) x ? 1 : 2"), "function(x) (x ? 1 : 2)");
    assert_eq!(p("let(a = 1) a + 1"), "let(a = 1) (a + 1)");
    assert_eq!(p("c ? let(a = 1) a : 2"), "(c ? let(a = 1) a : 2)");
}

#[test]
fn prefix_forms_are_not_operands() {
    assert!(is_syntax_error("1 + let(a=1) a"));
    assert!(is_syntax_error("-echo(1) 2"));
    assert!(is_syntax_error("let(a=1) a ? 1 : 2 ? 3"));
    assert!(!is_syntax_error("1 + (let(a=1) a)"));
    assert!(!is_syntax_error(
        "[let(a=1) a, assert(true) 1, function(x) x]"
    ));
    let (_, diags, _) = program("x = 1 + let(a=1) a;");
    assert_eq!(diags[0].label.as_deref(), Some("expected an expression"));
    assert!(diags[0].help.as_deref().unwrap().contains("parentheses"));
}

#[test]
fn minus_folds_into_number_literals_once() {
    assert_eq!(expr("-5").kind, ExprKind::Number(-5.0));
    assert_eq!(expr("- 5").span.len(), 3);
    assert!(matches!(
        expr("-(-5)").kind,
        ExprKind::Unary(UnaryOp::Neg, _)
    ));
    assert_eq!(p("- -5"), "--5");
    assert_eq!(p("-(-0)"), "--0");
    assert_eq!(p("-0"), "-0");
    // (-5)^2 is a power of the literal -5; -5^2 negates 5^2.
    let ExprKind::Binary(BinaryOp::Pow, base, _) = expr("(-5)^2").kind else {
        panic!()
    };
    assert_eq!(base.kind, ExprKind::Number(-5.0));
    assert!(matches!(
        expr("-5^2").kind,
        ExprKind::Unary(UnaryOp::Neg, _)
    ));
    // Unary plus disappears.
    assert_eq!(expr("+x").kind, ExprKind::Var("x".into()));
    assert_eq!(p("+-x"), "-x");
}

#[test]
fn literals() {
    assert_eq!(expr("true").kind, ExprKind::Bool(true));
    assert_eq!(expr("false").kind, ExprKind::Bool(false));
    assert_eq!(expr("undef").kind, ExprKind::Undef);
    assert_eq!(expr("21.e-3").kind, ExprKind::Number(0.021));
    assert_eq!(expr("0x1F").kind, ExprKind::Number(31.0));
    assert_eq!(expr("\"a\\tb\"").kind, ExprKind::Str("a\tb".into()));
    assert_eq!(expr("$fn").kind, ExprKind::Var("$fn".into()));
    assert_eq!(p("[]"), "[]");
    assert_eq!(p("[0:2]"), "[0 : 2]");
    assert_eq!(p("[0:0.5:2]"), "[0 : 0.5 : 2]");
    assert_eq!(p("[[0:3]]"), "[[0 : 3]]");
    let ExprKind::Range { step, .. } = expr("[1:2:3]").kind else {
        panic!()
    };
    assert_eq!(step.unwrap().kind, ExprKind::Number(2.0));
    assert_eq!(p("\"q\\\"\\\\\\n\\r\\x41\""), "\"q\\\"\\\\\\n\\rA\"");
}

#[test]
fn postfix_chains() {
    assert_eq!(p("f(1)(2)"), "(f(1))(2)");
    assert_eq!(p("v[0](3)"), "(v[0])(3)");
    assert_eq!(p("(function(x) x)(1)"), "(function(x) x)(1)");
    assert_eq!(p("a.b.c[1]"), "a.b.c[1]");
    assert_eq!(p("undef()"), "(undef)()");
    assert_eq!(p("f(a = 1, 2)"), "f(a = 1, 2)");
    let ExprKind::Call { callee, args } = expr("f(1)(2)").kind else {
        panic!()
    };
    assert_eq!(args.len(), 1);
    assert!(matches!(callee.kind, ExprKind::Call { .. }));
}

#[test]
fn list_comprehensions() {
    assert_eq!(
        p("[for(i=[0:3]) i, each x, if(x) 1 else 2, let(a=1) a]"),
        "[for(i = [0 : 3]) (i), each (x), if(x) (1) else (2), let(a = 1) a]"
    );
    assert_eq!(
        p("[for(i=0; i<3; i=i+1) i]"),
        "[for(i = 0;(i < 3);i = (i + 1)) i]"
    );
    assert_eq!(
        p("[for(i=x, j=i) [i, j]]"),
        "[for(i = x) (for(j = i) ([i, j]))]"
    );
    assert_eq!(p("[for() 1]"), "[1]");
    // `[let(x=2) x]` is a plain Let expression; an LcLet needs a comprehension body.
    assert!(
        matches!(expr("[let(x=2) x]").kind, ExprKind::Vector(ref v) if matches!(v[0].kind, ExprKind::Let(..)))
    );
    assert!(
        matches!(expr("[let(x=2) each x]").kind, ExprKind::Vector(ref v) if matches!(v[0].kind, ExprKind::LcLet(..)))
    );
    assert_eq!(
        p("[let(a=1) let(b=2) for(i=[a,b]) i]"),
        "[let(a = 1) (let(b = 2) (for(i = [a, b]) (i)))]"
    );
    assert_eq!(
        p("[let(a=1) (for(i=a) i)]"),
        "[let(a = 1) (for(i = a) (i))]"
    );
    assert_eq!(p("[(for(i=x) i)]"), "[for(i = x) (i)]");
    assert_eq!(p("[(let(a=1) a) + 1]"), "[(let(a = 1) a + 1)]");
    // A dangling else binds to the innermost if.
    assert_eq!(p("[if(a) if(b) 1 else 2]"), "[if(a) (if(b) (1) else (2))]");
    assert_eq!(
        p("[\"abc\", for(a=[0,1]) let(b=a) if(true) b, true, for(c=[1:3]) c, 3]"),
        "[\"abc\", for(a = [0, 1]) (let(b = a) (if(true) (b))), true, for(c = [1 : 3]) (c), 3]"
    );
    assert!(is_syntax_error("[for(;;) 1]"));
    assert!(is_syntax_error("for(i=[1]) i"));
    assert!(is_syntax_error("[1 : for(i=x) i]"));
}

#[test]
fn let_assert_echo_and_function_literals() {
    assert_eq!(p("let(a=1, b) a"), "let(a = 1, b) a");
    assert_eq!(p("assert(x, \"msg\") x"), "assert(x, \"msg\") x");
    assert_eq!(p("assert(x)"), "assert(x)");
    assert_eq!(p("echo()"), "echo()");
    assert_eq!(p("echo(\"a\") assert(b) 1"), "echo(\"a\") assert(b) 1");
    assert_eq!(
        p("function(x = 1, y) function(z) x + z"),
        "function(x = 1, y) function(z) (x + z)"
    );
    assert_eq!(p("function() 1"), "function() 1");
    let ExprKind::Assert(_, body) = expr("assert(true)").kind else {
        panic!()
    };
    assert!(body.is_none());
}

#[test]
fn trailing_and_repeated_commas() {
    assert_eq!(p("[1,]"), "[1]");
    assert_eq!(p("[1,,2,,]"), "[1, 2]");
    assert_eq!(p("[,]"), "[]");
    assert_eq!(p("f(1,,2,)"), "f(1, 2)");
    assert_eq!(p("let(a=1,,b=2,) a"), "let(a = 1, b = 2) a");
    assert_eq!(p("function(x,,y,) x"), "function(x, y) x");
    let (scope, diags, _) = program("module m(a,){} m(1,); echo(\"x\",);");
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(scope.modules[0].params.len(), 1);
    assert_eq!(scope.instantiations.len(), 2);
}

#[test]
fn spans_cover_their_source() {
    let (scope, _, sources) = program("x = 1 +\n  f(2);");
    let a = &scope.assignments[0];
    let text = &sources.get(a.span.file).text;
    assert_eq!(
        &text[a.span.start as usize..a.span.end as usize],
        "x = 1 +\n  f(2);"
    );
    let v = &a.value;
    assert_eq!(
        &text[v.span.start as usize..v.span.end as usize],
        "1 +\n  f(2)"
    );
    let ExprKind::Binary(_, _, r) = &v.kind else {
        panic!()
    };
    assert_eq!(sources.line(r.span), 2);
}

fn call_name(i: &Instantiation) -> &str {
    match &i.kind {
        InstantiationKind::Call { name, .. } => name,
        InstantiationKind::IfElse { .. } => "if",
    }
}

#[test]
fn statements_and_scopes() {
    let src = "a = 1; ; { b = 2; module m() { c = 3; { d = 4; } cube(); } } \
               translate([1,0,0]) { e = 5; { sphere(); } cube(); } \
               for (i = [0:1]) let (q = i) echo(q) assert(true) each() cube();";
    let (scope, diags, _) = program(src);
    assert!(diags.is_empty(), "{diags:?}");
    let names: Vec<&str> = scope.assignments.iter().map(|a| &*a.name).collect();
    assert_eq!(names, ["a", "b"]);
    let m = scope.module("m").unwrap();
    let names: Vec<&str> = m.body.assignments.iter().map(|a| &*a.name).collect();
    assert_eq!(names, ["c", "d"]);
    assert_eq!(m.body.instantiations.len(), 1);
    let InstantiationKind::Call {
        children,
        name_span,
        ..
    } = &scope.instantiations[0].kind
    else {
        panic!()
    };
    assert_eq!(name_span.len(), "translate".len());
    assert_eq!(children.assignments.len(), 1);
    assert_eq!(children.instantiations.len(), 2);
    // for, let, echo, assert and each are module names.
    let mut inst = &scope.instantiations[1];
    let mut chain = Vec::new();
    loop {
        chain.push(call_name(inst).to_string());
        let InstantiationKind::Call { children, .. } = &inst.kind else {
            break;
        };
        match children.instantiations.first() {
            Some(i) => inst = i,
            None => break,
        }
    }
    assert_eq!(chain, ["for", "let", "echo", "assert", "each", "cube"]);
    // A module body may be one statement; definitions nest in bodies.
    let (scope, diags, _) = program("module a() cube(); module b() module c() x = 1;");
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(
        scope.module("b").unwrap().body.modules[0].name.as_ref(),
        "c"
    );
}

#[test]
fn if_else_binds_the_innermost_if() {
    let (scope, _, _) = program("if (a) if (b) x(); else y();");
    assert_eq!(scope.instantiations.len(), 1);
    let InstantiationKind::IfElse {
        then, otherwise, ..
    } = &scope.instantiations[0].kind
    else {
        panic!()
    };
    assert!(otherwise.is_none());
    let InstantiationKind::IfElse { otherwise, .. } = &then.instantiations[0].kind else {
        panic!()
    };
    assert_eq!(
        call_name(&otherwise.as_ref().unwrap().instantiations[0]),
        "y"
    );
    let (scope, _, _) = program("if (a) { b = 1; } else if (c) d(); else { e(); }");
    let InstantiationKind::IfElse {
        then, otherwise, ..
    } = &scope.instantiations[0].kind
    else {
        panic!()
    };
    assert_eq!(then.assignments.len(), 1);
    let InstantiationKind::IfElse { otherwise, .. } =
        &otherwise.as_ref().unwrap().instantiations[0].kind
    else {
        panic!()
    };
    assert_eq!(
        call_name(&otherwise.as_ref().unwrap().instantiations[0]),
        "e"
    );
}

#[test]
fn modifiers_stack_and_star_drops() {
    let (scope, diags, _) =
        program("!cube(); %#sphere(); *cube(); *if (1) a(); else b(); #if (x) c(); d() *e();");
    assert!(diags.is_empty(), "{diags:?}");
    let i = &scope.instantiations;
    assert_eq!(i.len(), 4);
    assert_eq!(
        i[0].modifiers,
        Modifiers {
            root: true,
            ..Default::default()
        }
    );
    assert_eq!(
        i[1].modifiers,
        Modifiers {
            highlight: true,
            background: true,
            root: false
        }
    );
    assert!(matches!(i[2].kind, InstantiationKind::IfElse { .. }) && i[2].modifiers.highlight);
    let InstantiationKind::Call { children, .. } = &i[3].kind else {
        panic!()
    };
    assert!(children.instantiations.is_empty());
}

#[test]
fn reassignment_replaces_in_place_and_warns() {
    let (scope, diags, _) = program("myval = 2;\ni = 2;\n\nmyval = i * 2;\nmyval = 7;\n");
    let names: Vec<&str> = scope.assignments.iter().map(|a| &*a.name).collect();
    assert_eq!(names, ["myval", "i"]);
    assert_eq!(scope.assignments[0].value.kind, ExprKind::Number(7.0));
    assert_eq!(
        scope.assignments[0].span.start, 0,
        "keeps the first position"
    );
    let msgs: Vec<&str> = diags.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        msgs,
        [
            "myval was assigned on line 1 but was overwritten",
            "myval was assigned on line 4 but was overwritten"
        ]
    );
    assert!(diags.iter().all(|d| d.severity == Severity::Warning));
    let (_, _, sources) = program("myval = 2;\ni = 2;\n\nmyval = i * 2;\nmyval = 7;\n");
    assert_eq!(
        diags[0].openscad_line(&sources),
        "WARNING: myval was assigned on line 1 but was overwritten in file t.scad, line 4"
    );
    // Child scopes and module bodies follow the same rule; different scopes do not clash.
    let (scope, diags, _) =
        program("a = 1; translate() { a = 2; a = 3; } module m() { b = 1; b = 2; }");
    assert_eq!(diags.len(), 2, "{diags:?}");
    let InstantiationKind::Call { children, .. } = &scope.instantiations[0].kind else {
        panic!()
    };
    assert_eq!(children.assignments.len(), 1);
    assert_eq!(children.assignments[0].value.kind, ExprKind::Number(3.0));
    // After EOT (command-line assignments) there is no warning.
    let (scope, diags, _) = program("a = 1;\x03a = 2;");
    assert!(diags.is_empty());
    assert_eq!(scope.assignments[0].value.kind, ExprKind::Number(2.0));
}

#[test]
fn definitions_are_hoisted_and_replaced() {
    let (scope, diags, _) = program(
        "function f() = 1; module m() cube(); f = 2; function f() = 3; module m() sphere();",
    );
    assert!(diags.is_empty());
    assert_eq!(scope.functions.len(), 1);
    assert_eq!(
        scope.function("f").unwrap().body.kind,
        ExprKind::Number(3.0)
    );
    assert_eq!(scope.modules.len(), 1);
    let body = &scope.module("m").unwrap().body;
    assert_eq!(call_name(&body.instantiations[0]), "sphere");
    assert_eq!(scope.assignments.len(), 1);
}

#[test]
fn definitions_are_not_allowed_among_children() {
    let ds = errors("translate() { module m() {} cube(); }\nunion() { function f() = 1; }");
    assert_eq!(ds.len(), 2, "{ds:?}");
    assert_eq!(
        ds[0].label.as_deref(),
        Some("expected an assignment or a module instantiation")
    );
    assert!(ds[0].help.as_deref().unwrap().contains("not allowed"));
    assert!(errors("if (1) { module m() {} }").len() == 1);
    assert!(errors("{ module m() {} function f() = 1; }").is_empty());
}

#[test]
fn use_is_top_level_only() {
    let ds = errors("module m() { use <x.scad> }");
    assert_eq!(ds.len(), 1);
    assert!(ds[0].help.as_deref().unwrap().contains("top level"));
}

#[test]
fn syntax_errors_point_at_the_token_and_say_what_was_expected() {
    let (_, diags, sources) = program("cube(1);\nsphere(r=);\n");
    assert_eq!(diags.len(), 1);
    let d = &diags[0];
    assert_eq!(d.message, "syntax error");
    assert_eq!(d.label.as_deref(), Some("expected an expression"));
    assert!(
        d.report(&sources).contains("t.scad:2:10"),
        "{}",
        d.report(&sources)
    );
    let cases = [
        ("x = 1 2;", "expected `;`"),
        ("x = (1;", "expected `)`"),
        ("x = [1 2];", "expected `,` or `]`"),
        ("x = f(1 2);", "expected `,` or `)`"),
        ("x = a ? b;", "expected `:`"),
        ("x = a.(1);", "expected a member name after `.`"),
        ("cube(1)", "expected `;` or a child statement"),
        ("1;", "expected a statement"),
        ("module (a) {}", "expected a module name"),
        ("function f(1) = 2;", "expected a parameter name"),
        ("function f() 2;", "expected `=`"),
        ("x;", "expected `(`"),
        ("}", "unmatched `}`"),
        ("translate() {", "expected `}`"),
        ("# ;", "expected a module instantiation"),
        ("x = é;", "unexpected character `é`"),
        ("x = 'a';", "unexpected character `'`"),
    ];
    for (src, label) in cases {
        let ds = errors(src);
        assert!(!ds.is_empty(), "no error for {src:?}");
        assert_eq!(ds[0].label.as_deref(), Some(label), "for {src:?}: {ds:?}");
    }
    let ds = errors("cube(1)");
    assert!(ds[0].span.unwrap().is_empty(), "at end of file");
}

#[test]
fn recovery_reports_several_errors() {
    let (scope, diags, _) =
        program("a = ;\nb = 2;\ncube(;\nc = 3;\nmodule m() { x = ; y = 1; }\nd = 4");
    let errs: Vec<&Diagnostic> = diags.iter().filter(|d| d.is_error()).collect();
    assert_eq!(errs.len(), 4, "{diags:?}");
    let names: Vec<&str> = scope.assignments.iter().map(|a| &*a.name).collect();
    assert_eq!(names, ["b", "c", "d"]);
    assert_eq!(scope.module("m").unwrap().body.assignments.len(), 1);
    // A missing `;` at a line end is assumed.
    let (scope, diags, _) = program("a = 1\nb = 2;\ncube()\n");
    assert_eq!(diags.len(), 2, "{diags:?}");
    assert_eq!(scope.assignments.len(), 2);
    // Errors inside a block resume at the block's next statement.
    let (scope, diags, _) = program("translate([1,2) { cube(); }\nsphere();");
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(scope.instantiations.len(), 1);
}

#[test]
fn errors_are_capped() {
    let src = "x = ;\n".repeat(100);
    let ds = errors(&src);
    assert_eq!(ds.len(), super::MAX_ERRORS + 1);
    assert!(ds.last().unwrap().message.contains("too many errors"));
}

/// Runs `f` on a thread with a bounded stack: the parser's recursion is bounded by the
/// nesting limit, about 5 KiB per level even unoptimized.
fn on_bounded_stack(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new()
        .stack_size(16 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn deep_nesting_fails_cleanly_and_quickly() {
    on_bounded_stack(|| {
        let n = 100_000;
        let cases = [
            format!("x = {}1{};", "(".repeat(n), ")".repeat(n)),
            format!("x = {}1{};", "[".repeat(n), "]".repeat(n)),
            format!("x = {}1;", "-".repeat(n)),
            format!("x = {}1;", "!".repeat(n)),
            format!("x = 1{};", "^1".repeat(n)),
            format!("x = 1{};", "+1".repeat(n)),
            format!("x = f{};", "(1)".repeat(n)),
            format!("x = v{};", "[0]".repeat(n)),
            format!("x = v{};", ".a".repeat(n)),
            format!("x = [{}1];", "each ".repeat(n)),
            format!("x = {}1;", "let(a=1) ".repeat(n)),
            format!("x = {}1;", "1 ? 2 : ".repeat(n)),
            format!("{}{}", "{".repeat(n), "}".repeat(n)),
            format!("{}cube();", "translate() ".repeat(n)),
            format!("{}cube();", "translate() {".repeat(n)),
            format!("{}cube();", "if (1) ".repeat(n)),
            format!("{}cube();", "module m() ".repeat(n)),
            "module m() {".repeat(n),
            format!("x = {}", "(".repeat(n)),
        ];
        for src in cases {
            let ds = errors(&src);
            assert_eq!(ds.len(), 1, "{:?}: {ds:?}", &src[..20]);
            assert_eq!(ds[0].message, "nesting too deep", "{:?}", &src[..20]);
            assert!(ds[0].help.is_some());
        }
        // Up to the limits is fine.
        let k = MAX_DEPTH as usize - 5;
        let fine = [
            format!("x = {}1{};", "(".repeat(k), ")".repeat(k)),
            format!("x = {}1{};", "[".repeat(k), "]".repeat(k)),
            format!("x = {}1{};", "f(".repeat(k), ")".repeat(k)),
            format!("x = {}1;", "-".repeat(k)),
            format!("{}{}", "{".repeat(k), "}".repeat(k)),
            format!("{}cube();{}", "translate() {".repeat(k), "}".repeat(k)),
            format!("{}cube();{}", "module m() {".repeat(k), "}".repeat(k)),
            format!("x = 1{};", "+1".repeat(super::MAX_HEIGHT as usize - 5)),
        ];
        for src in fine {
            assert!(errors(&src).is_empty(), "{:?}", &src[..20]);
        }
    });
    // A tree of the maximum height prints, clones and compares on an ordinary thread.
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(|| {
            let src = format!("[{}1{}]", "[-".repeat(490), "]".repeat(490));
            let e = expr(&src);
            assert!(e.to_string().len() > 1000);
            assert_eq!(e.clone(), e);
            let src = format!("1{}", "+1".repeat(super::MAX_HEIGHT as usize - 5));
            let e = expr(&src);
            assert!(e.to_string().len() > 1000);
        })
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn ten_megabytes_of_noise_parse_quickly() {
    let mut x: u64 = 0x9E3779B97F4A7C15;
    let bytes: Vec<u8> = (0..10_000_000)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 24) as u8
        })
        .collect();
    let text = crate::lang::lexer::decode_source(&bytes);
    let (_, out) = parse_text("noise.scad", &text);
    assert!(out.diagnostics.iter().any(|d| d.is_error()));
    // Printable noise (no early non-ASCII stop) as well.
    let ascii: String = bytes.iter().map(|b| (b' ' + b % 95) as char).collect();
    let (_, out) = parse_text("noise.scad", &ascii);
    assert!(out.diagnostics.iter().any(|d| d.is_error()));
}

#[test]
/// Parse speed is measured by `cargo bench --bench lang`, not asserted here: a wall-clock
/// limit fails on a loaded machine.
fn a_long_flat_program_parses_completely() {
    let src = "a = [1, 2, 3] * 2 + f(x, y = 3);\ncube([1, 2, 3]);\n".repeat(50_000);
    let (scope, diags, _) = program(&src);
    assert_eq!(diags.len(), 49_999);
    assert_eq!(scope.assignments.len(), 1);
    assert_eq!(scope.instantiations.len(), 50_000);
}
