//! Fuzzing the language front to back: the lexer, the parser and the evaluator (and the tree
//! writers behind them) on random and hostile input.
//!
//! Issue 2 asks for a fuzz target that runs the lexer, parser and evaluator for at least ten
//! minutes without a panic, hang or stack overflow. `cargo fuzz` needs a nightly toolchain, so
//! this is a proptest target with three properties:
//!
//! - [`random_bytes`]: arbitrary bytes (half of them biased towards ASCII), read as
//!   `load_file` reads a file;
//! - [`random_tokens`]: sequences of OpenSCAD tokens (keywords, identifiers, numbers, strings,
//!   operators, brackets, comments, `include`/`use`, stray characters and whole statement
//!   fragments), weighted so that a fair share parse;
//! - [`random_programs`]: small grammatical programs from a recursive strategy (every
//!   operator, `let`/`assert`/`echo`/function literals, list comprehensions, module and
//!   function definitions, recursion, `for`/`if`, `children()`, modifiers).
//!
//! Every case goes through `lexer::tokenize`, `parser::parse_text` and `lang::load_source`,
//! and must: not panic, return (a watchdog turns a hang into a failure), report failure
//! exactly when there is an error diagnostic, and give every diagnostic and tree node a
//! span inside its file. A model that evaluates is also lowered and written as `.csg` and
//! JSON. A stack overflow aborts the process; the input that caused it is the one left in
//! `target/tmp/fuzz/PROPERTY/case.scad`.
//!
//! By default each property runs a modest number of cases, so `cargo test` stays fast.
//! With `CSGKIT_FUZZ_SECONDS=N` each property runs in a loop for N seconds and prints how
//! many cases it ran (`CSGKIT_FUZZ_SEED` fixes the seed of such a run):
//!
//! ```text
//! CSGKIT_FUZZ_SECONDS=200 cargo test --release --test fuzz -- --nocapture
//! ```
//!
//! Known bugs, accepted only with `CSGKIT_FUZZ_SKIP_KNOWN=1` (to look for others meanwhile):
//! when a run prints more than `max_messages` messages, the error that ends it is dropped,
//! so the model fails without an error diagnostic.

use csgkit::csg::{Node, lower};
use csgkit::io::{CsgDialect, write_csg, write_json};
use csgkit::lang::diag::Diagnostic;
use csgkit::lang::eval::EvalOptions;
use csgkit::lang::source::SourceMap;
use csgkit::lang::{LoadOptions, Model, lexer, load_source, parser};
use csgkit::span::{FileId, Span};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::sample::select;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// A case that runs longer than this is a hang.
const HANG: Duration = Duration::from_secs(60);

/// Stack of the thread that runs the lexer and parser directly: a program's main thread.
const CALLER_STACK: usize = 8 << 20;

// ---------------------------------------------------------------------------------------------
// Running a property
// ---------------------------------------------------------------------------------------------

/// What one property has run.
#[derive(Default)]
struct Stats {
    cases: AtomicU64,
    /// Cases that parsed and evaluated without an error.
    clean: AtomicU64,
    /// Cases that showed a known bug (accepted with `CSGKIT_FUZZ_SKIP_KNOWN=1`).
    known_bugs: AtomicU64,
}

/// How a case ended, when it passed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    /// Parsed and evaluated without an error.
    Clean,
    /// Ended in errors, correctly reported.
    Failed,
    /// Showed a known bug, accepted with `CSGKIT_FUZZ_SKIP_KNOWN=1`.
    KnownBug,
}

/// Runs `strategy` through [`check_case`]: `default_cases` cases, or for
/// `CSGKIT_FUZZ_SECONDS` seconds if that is set.
fn run_property<S>(name: &str, default_cases: u32, strategy: S, options: LoadOptions)
where
    S: Strategy<Value = String>,
{
    let dir = case_dir(name);
    let stats = Stats::default();
    let test = |text: String| check_case(&dir, text, &options, &stats);
    let start = Instant::now();
    match fuzz_seconds() {
        None => {
            let mut runner = TestRunner::new(config(default_cases, RngSeed::Random));
            if let Err(e) = runner.run(&strategy, test) {
                panic!("fuzz {name}: {e}");
            }
        }
        Some(seconds) => {
            let seed = std::env::var("CSGKIT_FUZZ_SEED")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or_else(time_seed);
            println!("fuzz {name}: running for {seconds} s, seed {seed}");
            let deadline = start + Duration::from_secs_f64(seconds);
            let mut batch = 0u64;
            while Instant::now() < deadline {
                // A fresh runner per batch (a runner counts its successes); the seeds differ.
                let config = config(64, RngSeed::Fixed(seed.wrapping_add(batch)));
                let mut runner = TestRunner::new(config);
                if let Err(e) = runner.run(&strategy, test) {
                    panic!(
                        "fuzz {name}: {e}\n(batch {batch} of seed {seed}, after {} cases)",
                        stats.cases.load(Ordering::Relaxed)
                    );
                }
                batch += 1;
            }
        }
    }
    let cases = stats.cases.load(Ordering::Relaxed);
    let clean = stats.clean.load(Ordering::Relaxed);
    let known = stats.known_bugs.load(Ordering::Relaxed);
    println!(
        "fuzz {name}: {cases} cases in {:.1} s, {clean} ({:.0}%) evaluated without an error, \
         {known} showed a known bug",
        start.elapsed().as_secs_f64(),
        100.0 * clean as f64 / cases.max(1) as f64
    );
}

fn config(cases: u32, rng_seed: RngSeed) -> Config {
    Config {
        cases,
        rng_seed,
        failure_persistence: None,
        max_shrink_time: 120_000,
        max_shrink_iters: 20_000,
        ..Config::default()
    }
}

fn fuzz_seconds() -> Option<f64> {
    let value = std::env::var("CSGKIT_FUZZ_SECONDS").ok()?;
    match value.trim().parse::<f64>() {
        Ok(s) if s > 0.0 => Some(s),
        _ => panic!("CSGKIT_FUZZ_SECONDS must be a positive number of seconds, not {value:?}"),
    }
}

fn time_seed() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(1)
}

/// The directory a property's cases are loaded from: the current case is written to
/// `case.scad` (so `include <case.scad>` includes itself, and after a crash the input is
/// there), next to a small library `lib.scad` that the token property includes and uses.
fn case_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz")
        .join(name);
    std::fs::create_dir_all(&dir).expect("create the fuzz directory");
    std::fs::write(
        dir.join("lib.scad"),
        "module libm(x = 1) { cube(x); children(); }\n\
         function libf(x) = x * 2;\n\
         libv = 3;\n\
         include <case.scad>\n",
    )
    .expect("write lib.scad");
    dir
}

/// Runs one case on a watchdog thread; a hang ends the whole run (shrinking a hang would
/// take hours), after printing the input.
fn check_case(
    dir: &Path,
    text: String,
    options: &LoadOptions,
    stats: &Stats,
) -> Result<(), TestCaseError> {
    let path = dir.join("case.scad");
    std::fs::write(&path, &text)
        .map_err(|e| TestCaseError::fail(format!("cannot write the case: {e}")))?;
    stats.cases.fetch_add(1, Ordering::Relaxed);
    let (send, receive) = mpsc::channel();
    let options = options.clone();
    let input = text.clone();
    let worker = std::thread::Builder::new()
        .name("fuzz-case".into())
        .stack_size(CALLER_STACK)
        .spawn(move || {
            let result = examine(&path, input, &options);
            let _ = send.send(result);
        })
        .map_err(|e| TestCaseError::fail(format!("cannot start a thread: {e}")))?;
    match receive.recv_timeout(HANG) {
        Ok(result) => {
            let _ = worker.join();
            match result.map_err(TestCaseError::fail)? {
                Outcome::Clean => stats.clean.fetch_add(1, Ordering::Relaxed),
                Outcome::KnownBug => stats.known_bugs.fetch_add(1, Ordering::Relaxed),
                Outcome::Failed => 0,
            };
            Ok(())
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => Err(TestCaseError::fail(
            "panicked (the panic message is printed above)",
        )),
        Err(mpsc::RecvTimeoutError::Timeout) => {
            eprintln!(
                "HANG: a case ran longer than {HANG:?}; it is in {}:\n{text:?}",
                dir.join("case.scad").display()
            );
            std::process::exit(3);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The checks
// ---------------------------------------------------------------------------------------------

/// Lexes, parses and loads `text`, checking everything on the way.
fn examine(path: &Path, text: String, options: &LoadOptions) -> Result<Outcome, String> {
    // The lexer alone: tokens in order, inside the text, ending with one `Eof`.
    let (tokens, diags) = lexer::tokenize(FileId(0), &text);
    let last = tokens.last().ok_or("tokenize returned no tokens")?;
    if last.kind != lexer::TokenKind::Eof {
        return Err(format!("the last token is {:?}, not Eof", last.kind));
    }
    let mut previous_end = 0;
    for t in &tokens {
        span_in_text(t.span, &text).map_err(|e| format!("token {:?}: {e}", t.kind))?;
        if (t.span.start as usize) < previous_end {
            return Err(format!(
                "token {:?} at {:?} overlaps the one before",
                t.kind, t.span
            ));
        }
        previous_end = t.span.end as usize;
    }
    for d in &diags {
        if let Some(span) = d.span {
            span_in_text(span, &text)
                .map_err(|e| format!("lexer diagnostic {:?}: {e}", d.message))?;
        }
    }

    // The parser alone, on an ordinary thread's stack.
    let name = path.to_string_lossy();
    let (sources, parsed) = parser::parse_text(&name, &text);
    for d in &parsed.diagnostics {
        check_diagnostic(d, &sources)?;
    }

    // The whole pipeline.
    let model = load_source(path, text, options);
    check_model(&model)
}

fn check_model(model: &Model) -> Result<Outcome, String> {
    let mut errors = 0;
    for d in model.errors() {
        errors += 1;
        if d.message.contains("internal error") {
            return Err(format!("the evaluator crashed: {}", d.message));
        }
    }
    let mut outcome = if model.failed {
        Outcome::Failed
    } else {
        Outcome::Clean
    };
    if model.failed && errors == 0 && tolerate_known_bugs() && messages_capped(model) {
        // Known bug: the message cap drops the error that ended the run (see
        // `tests/limits.rs`, `echo_flood_keeps_the_error`).
        outcome = Outcome::KnownBug;
    } else if model.failed != (errors > 0) {
        return Err(format!(
            "failed = {} but there are {errors} error diagnostics",
            model.failed
        ));
    }
    for m in &model.messages {
        if let csgkit::lang::eval::Message::Diagnostic(d) = m {
            check_diagnostic(d, &model.sources)?;
        }
    }
    let mut stack: Vec<&Node> = model.tree.roots.iter().collect();
    while let Some(node) = stack.pop() {
        span_in_sources(node.span, &model.sources)
            .map_err(|e| format!("tree node {:?}: {e}", node.kind))?;
        stack.extend(node.children.iter());
    }
    if !model.failed {
        // What `csgkit tree` does next: neither may panic (a lowering error is fine).
        let _ = write_csg(&model.tree, CsgDialect::Current);
        let _ = write_csg(&model.tree, CsgDialect::OpenScad2021);
        if let Ok(lowered) = lower(&model.tree) {
            let _ = write_json(&lowered);
        }
    }
    Ok(outcome)
}

/// `CSGKIT_FUZZ_SKIP_KNOWN=1`: accept the known bugs listed in the module docs, to look
/// for others while they are open.
fn tolerate_known_bugs() -> bool {
    std::env::var_os("CSGKIT_FUZZ_SKIP_KNOWN").is_some_and(|v| v == "1")
}

/// The run printed so much that messages were cut.
fn messages_capped(model: &Model) -> bool {
    model.messages.iter().any(|m| {
        matches!(m, csgkit::lang::eval::Message::Diagnostic(d) if d.message.starts_with("too many messages"))
    })
}

/// A diagnostic's span lies inside its file, and both report forms render.
fn check_diagnostic(d: &Diagnostic, sources: &SourceMap) -> Result<(), String> {
    if let Some(span) = d.span {
        span_in_sources(span, sources).map_err(|e| format!("diagnostic {:?}: {e}", d.message))?;
    }
    let _ = d.report(sources);
    let _ = d.openscad_line(sources);
    Ok(())
}

fn span_in_sources(span: Span, sources: &SourceMap) -> Result<(), String> {
    if span.file.0 as usize >= sources.len() {
        return Err(format!(
            "span {span:?} names file {} of {}",
            span.file.0,
            sources.len()
        ));
    }
    span_in_text(span, &sources.get(span.file).text)
}

fn span_in_text(span: Span, text: &str) -> Result<(), String> {
    let (start, end) = (span.start as usize, span.end as usize);
    if start > end || end > text.len() {
        return Err(format!(
            "span {start}..{end} is outside a file of {} bytes",
            text.len()
        ));
    }
    if !text.is_char_boundary(start) || !text.is_char_boundary(end) {
        return Err(format!("span {start}..{end} splits a character"));
    }
    Ok(())
}

/// Tighter limits for generated programs, whose loops and recursion are random: every case
/// stays fast, and the limit paths run often.
fn program_options() -> LoadOptions {
    LoadOptions {
        eval: EvalOptions {
            max_call_depth: 300,
            max_module_depth: 300,
            max_loop: 100,
            max_tail_calls: 10_000,
            max_nodes: 20_000,
            max_vector: 100_000,
            ..EvalOptions::default()
        },
        ..LoadOptions::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Property 1: random bytes
// ---------------------------------------------------------------------------------------------

fn bytes_strategy() -> impl Strategy<Value = String> {
    let ascii_heavy = prop_oneof![
        6 => 0x20u8..0x7f,
        1 => Just(b'\n'),
        1 => any::<u8>(),
    ];
    prop_oneof![vec(any::<u8>(), 0..4096), vec(ascii_heavy, 0..4096)]
        .prop_map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
}

#[test]
fn random_bytes() {
    run_property("bytes", 96, bytes_strategy(), LoadOptions::default());
}

// ---------------------------------------------------------------------------------------------
// Property 2: random token sequences
// ---------------------------------------------------------------------------------------------

const KEYWORDS: &[&str] = &[
    "module",
    "function",
    "if",
    "else",
    "for",
    "let",
    "assert",
    "echo",
    "each",
    "true",
    "false",
    "undef",
    "intersection_for",
];

const IDENTIFIERS: &[&str] = &[
    "a",
    "b",
    "x",
    "i",
    "n",
    "f",
    "m",
    "v",
    "cube",
    "sphere",
    "cylinder",
    "square",
    "circle",
    "polygon",
    "polyhedron",
    "translate",
    "rotate",
    "scale",
    "mirror",
    "multmatrix",
    "color",
    "union",
    "difference",
    "intersection",
    "linear_extrude",
    "rotate_extrude",
    "children",
    "group",
    "render",
    "hull",
    "len",
    "concat",
    "str",
    "abs",
    "sin",
    "max",
    "lookup",
    "search",
    "rands",
    "norm",
    "cross",
    "chr",
    "ord",
    "is_undef",
    "parent_module",
    "libm",
    "libf",
    "libv",
    "$fn",
    "$fa",
    "$fs",
    "$children",
    "$t",
    "$preview",
    "$parent_modules",
    "PI",
    "_",
    "$",
];

const NUMBERS: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "10",
    "100",
    "0.5",
    ".1",
    "2.",
    "1e3",
    "1e+06",
    "1e-9",
    "-1",
    "1e308",
    "1e400",
    "999999",
    "1000000",
    "0x10",
    "1.2.3",
    "1e",
    "00",
    "4294967296",
];

const STRINGS: &[&str] = &[
    r#""""#,
    r#""a""#,
    r#""hello world""#,
    r#""\n\t\r\\\"""#,
    r#""\x41\x7f\x00""#,
    r#""\u263A\U01F600\u0000""#,
    r#""é→☺""#,
    r#""\q""#,
    r#""unterminated"#,
    "\"multi\nline\"",
];

const OPERATORS: &[&str] = &[
    "+", "-", "*", "/", "%", "^", "<", "<=", ">", ">=", "==", "!=", "&&", "||", "!", "?", ":", "=",
    ".", ",", ";", "&", "|", "~", "<<", ">>", "#",
];

const BRACKETS: &[&str] = &["(", ")", "[", "]", "{", "}"];

const EXTRAS: &[&str] = &[
    "// comment\n",
    "/* block */",
    "/* unterminated",
    "include <lib.scad>\n",
    "use <lib.scad>\n",
    "include <case.scad>\n",
    "use <case.scad>\n",
    "include <missing.scad>\n",
    "use <../lib.scad>\n",
    "include <",
    "\u{3}",
    "@",
    "'",
    "é",
    "\0",
    "\t",
    "\u{feff}",
    "\u{a0}",
];

/// Complete statements: sequences of these (with a few stray tokens) often parse.
const STATEMENTS: &[&str] = &[
    "cube(1);",
    "cube([1, 2, 3], center = true);",
    "sphere(r = 2, $fn = 8);",
    "cylinder(h = 2, r1 = 1, r2 = 0);",
    "x = 1;",
    "x = x + 1;",
    "v = [for (i = [0:3]) i * i];",
    "s = str(\"a\", 1, [2]);",
    "echo(x, v = v);",
    "function f(x) = x <= 0 ? 0 : 1 + f(x - 1);",
    "function t(n, acc = 0) = n <= 0 ? acc : t(n - 1, acc + n);",
    "echo(f(5), t(100));",
    "module m(a = 1) { translate([a, 0, 0]) children(); }",
    "m() cube(1);",
    "m(2) { sphere(1); cube(2); }",
    "for (i = [0:3]) translate([i, 0, 0]) cube(1);",
    "if (x > 0) cube(x); else sphere(1);",
    "let (a = 2) cube(a);",
    "difference() { cube(2, center = true); sphere(1.3); }",
    "linear_extrude(height = 1, twist = 90) square(1);",
    "rotate_extrude(angle = 180) translate([2, 0]) circle(1);",
    "color(\"red\") cube(1);",
    "#cube(1);",
    "lit = function (x) x * 2;",
    "echo(lit(3));",
    "libm(2) sphere(1);",
    "echo(libf(libv));",
    "echo([each [1, 2], for (i = 0; i < 3; i = i + 1) i]);",
    "assert(true, \"ok\");",
    "hull() cube(1);",
    "echo(m, undefined_name);",
];

/// Whole statements and openings of statements: these make many sequences parse.
const FRAGMENTS: &[&str] = &[
    "cube(1);",
    "sphere(r = 2, $fn = 8);",
    "x = 1;",
    "x = x + 1;",
    "echo(x);",
    "module m(a = 1) {",
    "function f(x) = ",
    "function f(x) = x <= 0 ? 0 : f(x - 1);",
    "for (i = [0:3])",
    "for (i = [0:1e9])",
    "if (true)",
    "else",
    "children();",
    "children([0:2]);",
    "translate([1, 0, 0])",
    "[for (i = [0:2]) i]",
    "[for (i = 0; i < 3; i = i + 1) i]",
    "let (a = 1)",
    "m() cube(1);",
    "m() { m() { children(); } }",
    "f(3)",
    "function (x) x",
    "assert(false)",
    "linear_extrude(1) square(1);",
    "}",
    ")",
    "];",
];

fn token_strategy() -> impl Strategy<Value = String> {
    let soup = vec((token(), separator()), 0..160);
    let statements = vec(
        (
            prop_oneof![24 => select(STATEMENTS), 1 => token()],
            separator(),
        ),
        0..30,
    );
    prop_oneof![soup, statements].prop_map(|parts| {
        let mut text = String::new();
        for (token, separator) in parts {
            text.push_str(token);
            text.push_str(separator);
        }
        text
    })
}

fn separator() -> impl Strategy<Value = &'static str> {
    prop_oneof![6 => Just(" "), 2 => Just(""), 2 => Just("\n")]
}

fn token() -> impl Strategy<Value = &'static str> {
    prop_oneof![
        4 => select(KEYWORDS),
        8 => select(IDENTIFIERS),
        5 => select(NUMBERS),
        2 => select(STRINGS),
        8 => select(OPERATORS),
        7 => select(BRACKETS),
        1 => select(EXTRAS),
        6 => select(FRAGMENTS),
    ]
}

#[test]
fn random_tokens() {
    run_property("tokens", 160, token_strategy(), LoadOptions::default());
}

// ---------------------------------------------------------------------------------------------
// Property 3: random grammatical programs
// ---------------------------------------------------------------------------------------------

/// Variables the generated code reads and binds (function and module parameters among them).
const VARS: &[&str] = &[
    "a",
    "b",
    "c",
    "i",
    "j",
    "n",
    "x",
    "acc",
    "lit",
    "undefined_name",
];

const UNARY: &[&str] = &["-", "+", "!", "~"];

const BINARY: &[&str] = &[
    "+", "-", "*", "/", "%", "^", "<", "<=", ">", ">=", "==", "!=", "&&", "||", "&", "|", "<<",
    ">>",
];

const BUILTIN_FUNCTIONS: &[&str] = &[
    "abs",
    "sign",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "floor",
    "round",
    "ceil",
    "ln",
    "log",
    "pow",
    "sqrt",
    "exp",
    "min",
    "max",
    "norm",
    "cross",
    "len",
    "concat",
    "lookup",
    "str",
    "chr",
    "ord",
    "search",
    "version",
    "version_num",
    "rands",
    "is_undef",
    "is_bool",
    "is_num",
    "is_string",
    "is_list",
    "is_function",
    "parent_module",
    "no_such_function",
];

/// The functions every program defines (see [`PRELUDE_FUNCTIONS`]).
const USER_FUNCTIONS: &[&str] = &["f", "g", "rec", "trec", "lrec", "lit", "a"];

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => (0u32..12).prop_map(|n| n.to_string()),
        2 => select(&["0.5", "1.5", "-1", "-2.5", ".25", "2.", "1e1", "0.1", "-0"][..]).prop_map(String::from),
        1 => select(&["1e6", "1e300", "-1e300", "1e-300", "999999", "1000000", "1/0", "-1/0", "0/0"][..])
            .prop_map(String::from),
    ]
}

fn string_literal() -> impl Strategy<Value = String> {
    select(STRINGS[..8].to_vec()).prop_map(String::from)
}

fn var() -> impl Strategy<Value = String> {
    select(VARS).prop_map(String::from)
}

/// Expressions. With `user_calls`, calls of the user functions are among them; function
/// bodies are built without (recursion comes only from the templates in the prelude, each
/// with one recursive call, so no generated program runs for exponential time).
fn expr(user_calls: bool) -> BoxedStrategy<String> {
    let leaf = prop_oneof![
        6 => number(),
        1 => string_literal(),
        1 => select(&["true", "false", "undef", "PI", "$fn", "$children", "$t", "$preview", "[]"][..])
            .prop_map(String::from),
        5 => var(),
    ];
    leaf.prop_recursive(4, 40, 4, move |e| {
        let callee = if user_calls {
            prop_oneof![
                3 => select(BUILTIN_FUNCTIONS).prop_map(String::from),
                2 => select(USER_FUNCTIONS).prop_map(String::from),
            ]
            .boxed()
        } else {
            select(BUILTIN_FUNCTIONS).prop_map(String::from).boxed()
        };
        let args = vec(e.clone(), 0..4).prop_map(|v| v.join(", "));
        prop_oneof![
            2 => (select(UNARY), e.clone()).prop_map(|(o, a)| format!("{o}{a}")),
            4 => (e.clone(), select(BINARY), e.clone()).prop_map(|(a, o, b)| format!("{a} {o} {b}")),
            2 => (e.clone(), select(BINARY), e.clone()).prop_map(|(a, o, b)| format!("({a} {o} {b})")),
            2 => (e.clone(), e.clone(), e.clone()).prop_map(|(c, a, b)| format!("{c} ? {a} : {b}")),
            3 => vec(e.clone(), 0..5).prop_map(|v| format!("[{}]", v.join(", "))),
            1 => (e.clone(), e.clone()).prop_map(|(a, b)| format!("[{a} : {b}]")),
            1 => (e.clone(), e.clone(), e.clone()).prop_map(|(a, s, b)| format!("[{a} : {s} : {b}]")),
            2 => (e.clone(), e.clone()).prop_map(|(a, i)| format!("{a}[{i}]")),
            1 => (e.clone(), select(&["x", "y", "z", "w"][..])).prop_map(|(a, m)| format!("({a}).{m}")),
            4 => (callee, args.clone()).prop_map(|(f, a)| format!("{f}({a})")),
            1 => (select(&["x", "y", "$fn", "r"][..]), e.clone(), select(BUILTIN_FUNCTIONS))
                .prop_map(|(name, v, f)| format!("{f}({name} = {v})")),
            // `let`, `assert`, `echo` and function literals take everything to their right, so
            // as operands they need parentheses; `prefixed` makes them bare where that is legal.
            4 => prefixed(e.clone()).prop_map(|p| format!("({p})")),
            1 => (var(), e.clone(), args.clone())
                .prop_map(|(v, b, a)| format!("(function ({v}, y = 1) {b})({a})")),
            2 => (var(), e.clone(), e.clone()).prop_map(|(v, r, b)| format!("[for ({v} = {r}) {b}]")),
            1 => (var(), e.clone(), var(), e.clone(), e.clone())
                .prop_map(|(v, r, w, s, b)| format!("[for ({v} = {r}, {w} = {s}) {b}]")),
            1 => (var(), e.clone(), e.clone(), e.clone())
                .prop_map(|(v, r, c, b)| format!("[for ({v} = {r}) if ({c}) {b}]")),
            1 => (var(), e.clone(), e.clone(), e.clone(), e.clone())
                .prop_map(|(v, r, c, b, o)| format!("[for ({v} = {r}) if ({c}) {b} else {o}]")),
            1 => e.clone().prop_map(|a| format!("[each {a}]")),
            1 => (e.clone(), e.clone()).prop_map(|(a, b)| format!("[each {a}, {b}, each {a}]")),
            1 => (var(), e.clone(), e.clone(), e.clone())
                .prop_map(|(v, lim, u, b)| format!("[for ({v} = 0; {v} < {lim}; {v} = {v} + {u}) {b}]")),
            1 => (var(), e.clone(), e.clone()).prop_map(|(v, a, b)| format!("[let ({v} = {a}) {b}]")),
            1 => (var(), e.clone(), var(), e.clone(), e.clone())
                .prop_map(|(v, r, w, a, b)| format!("[for ({v} = {r}) let ({w} = {a}) each {b}]")),
            1 => (var(), e.clone(), e.clone(), e.clone())
                .prop_map(|(v, r, c, b)| format!("[for ({v} = {r}) if ({c}) for (j = {v}) {b}]")),
        ]
    })
    .boxed()
}

/// `let`, `assert`, `echo` and function literals applied to `e`: forms that may stand only
/// where a whole expression goes (or in parentheses).
fn prefixed(e: BoxedStrategy<String>) -> BoxedStrategy<String> {
    prop_oneof![
        3 => (var(), e.clone(), e.clone()).prop_map(|(v, a, b)| format!("let ({v} = {a}) {b}")),
        1 => (var(), e.clone(), var(), e.clone(), e.clone())
            .prop_map(|(v, a, w, b, c)| format!("let ({v} = {a}, {w} = {b}) {c}")),
        1 => (e.clone(), e.clone()).prop_map(|(a, b)| format!("assert({a}) {b}")),
        1 => (e.clone(), e.clone()).prop_map(|(a, b)| format!("assert({a}, \"message\") {b}")),
        1 => (e.clone(), e.clone()).prop_map(|(a, b)| format!("echo({a}) {b}")),
        1 => (e.clone(), e.clone()).prop_map(|(a, b)| format!("echo(v = {a}) {b}")),
        2 => (var(), e.clone()).prop_map(|(v, b)| format!("function ({v}) {b}")),
        1 => (var(), e.clone(), e.clone()).prop_map(|(v, a, b)| format!("let ({v} = {a}) echo({v}) assert(true) {b}")),
    ]
    .boxed()
}

/// An expression where a whole one goes (an assignment's value, a function's body, an
/// argument): sometimes a bare `let`/`assert`/`echo`/function literal.
fn full_expr(user_calls: bool) -> BoxedStrategy<String> {
    prop_oneof![4 => expr(user_calls), 1 => prefixed(expr(user_calls))].boxed()
}

const PRIMITIVES: &[&str] = &[
    "cube",
    "sphere",
    "cylinder",
    "square",
    "circle",
    "polygon",
    "polyhedron",
    "text",
    "hull",
    "no_such_module",
];

const TRANSFORMS: &[&str] = &[
    "translate",
    "rotate",
    "scale",
    "mirror",
    "multmatrix",
    "color",
    "linear_extrude",
    "rotate_extrude",
    "render",
    "group",
    "union",
    "difference",
    "intersection",
];

/// Module instantiations (and the control statements, which are instantiations in
/// OpenSCAD's grammar). With `user_calls`, instantiations of the user modules are among them.
fn statement(user_calls: bool) -> BoxedStrategy<String> {
    let e = move || full_expr(user_calls);
    let leaf = prop_oneof![
        3 => (select(PRIMITIVES), vec(e(), 0..3)).prop_map(|(p, a)| format!("{p}({});", a.join(", "))),
        2 => e().prop_map(|a| format!("cube({a}, center = true);")),
        1 => (e(), e()).prop_map(|(r, f)| format!("sphere(r = {r}, $fn = {f});")),
        1 => (e(), e(), e()).prop_map(|(h, a, b)| format!("cylinder(h = {h}, r1 = {a}, r2 = {b});")),
        1 => Just(
            "polyhedron(points = [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], \
             faces = [[0,1,2],[0,1,3],[1,2,3],[0,2,3]]);"
                .to_string()
        ),
        1 => e().prop_map(|p| format!("polygon({p});")),
        2 => vec(e(), 0..3).prop_map(|a| format!("echo({});", a.join(", "))),
        1 => e().prop_map(|a| format!("assert({a});")),
        2 => Just("children();".to_string()),
        1 => e().prop_map(|i| format!("children({i});")),
        1 => (e(), e()).prop_map(|(i, j)| format!("children([{i}, {j}]);")),
        1 => e().prop_map(|r| format!("children([0 : {r}]);")),
    ];
    leaf.prop_recursive(3, 24, 4, move |s| {
        let block = vec(block_item(s.clone(), user_calls, false), 0..4)
            .prop_map(|v| format!("{{ {} }}", v.join(" ")));
        // A child statement: an instantiation, a block, or nothing (`;`).
        let child = prop_oneof![6 => s.clone(), 2 => block.clone(), 1 => Just(";".to_string())];
        let mut options: Vec<(u32, BoxedStrategy<String>)> = vec![
            (
                4,
                (select(TRANSFORMS), vec(e(), 0..3), child.clone())
                    .prop_map(|(t, a, b)| format!("{t}({}) {b}", a.join(", ")))
                    .boxed(),
            ),
            (
                3,
                (var(), e(), child.clone())
                    .prop_map(|(v, r, b)| format!("for ({v} = {r}) {b}"))
                    .boxed(),
            ),
            (
                1,
                (var(), e(), var(), e(), child.clone())
                    .prop_map(|(v, r, w, q, b)| format!("for ({v} = {r}, {w} = {q}) {b}"))
                    .boxed(),
            ),
            (
                1,
                (var(), e(), child.clone())
                    .prop_map(|(v, r, b)| format!("intersection_for ({v} = {r}) {b}"))
                    .boxed(),
            ),
            (
                2,
                (e(), child.clone())
                    .prop_map(|(c, b)| format!("if ({c}) {b}"))
                    .boxed(),
            ),
            (
                2,
                (e(), child.clone(), child.clone())
                    .prop_map(|(c, a, b)| format!("if ({c}) {a} else {b}"))
                    .boxed(),
            ),
            (
                1,
                (var(), e(), child.clone())
                    .prop_map(|(v, a, b)| format!("let ({v} = {a}) {b}"))
                    .boxed(),
            ),
            (
                1,
                (e(), child.clone())
                    .prop_map(|(a, b)| format!("echo({a}) {b}"))
                    .boxed(),
            ),
            (
                1,
                (e(), child.clone())
                    .prop_map(|(a, b)| format!("assert({a}) {b}"))
                    .boxed(),
            ),
            (
                2,
                (select(&["#", "%", "*", "!"][..]), s.clone())
                    .prop_map(|(m, b)| format!("{m}{b}"))
                    .boxed(),
            ),
        ];
        if user_calls {
            options.push((
                4,
                (
                    select(&["m", "m2", "mrec", "no_such_module"][..]),
                    vec(e(), 0..2),
                    child,
                )
                    .prop_map(|(m, a, b)| format!("{m}({}) {b}", a.join(", ")))
                    .boxed(),
            ));
        }
        proptest::strategy::Union::new_weighted(options)
    })
    .boxed()
}

/// What a block holds: instantiations and assignments; in a file or a module body
/// (`definitions`), also definitions of local modules and functions.
fn block_item(
    statement: BoxedStrategy<String>,
    user_calls: bool,
    definitions: bool,
) -> BoxedStrategy<String> {
    let e = move || full_expr(user_calls);
    let plain = prop_oneof![
        6 => statement.clone(),
        3 => (var(), e()).prop_map(|(v, a)| format!("{v} = {a};")),
        1 => (select(&["$fn", "$fa", "$fs", "$t", "$my"][..]), e()).prop_map(|(v, a)| format!("{v} = {a};")),
    ];
    if !definitions {
        return plain.boxed();
    }
    prop_oneof![
        10 => plain,
        1 => (var(), e(), vec(statement.clone(), 0..3)).prop_map(|(v, a, b)| {
            format!("module inner({v} = {a}) {{ {} }} inner() cube(1);", b.join(" "))
        }),
        1 => (var(), e()).prop_map(|(v, a)| format!("function inner_f({v}) = {a}; echo(inner_f(1));")),
    ]
    .boxed()
}

/// The function definitions every program starts with (bodies random, without user calls).
/// `rec` recurses once per call, `trec` is a tail recursion, `lrec` builds a list.
const PRELUDE_FUNCTIONS: &str = "function rec(n) = n <= 0 ? 0 : 1 + rec(n - 1);\n\
     function trec(n, acc = 0) = n <= 0 ? acc : trec(n - 1, acc + 1);\n\
     function lrec(n) = n <= 0 ? [] : concat(lrec(n - 1), [n]);\n";

fn program_strategy() -> impl Strategy<Value = String> {
    let no_calls = || full_expr(false);
    let definitions = (
        (var(), no_calls(), no_calls()),
        (no_calls(), no_calls()),
        no_calls(),
        vec(block_item(statement(false), false, true), 0..4),
        vec(block_item(statement(false), false, true), 0..3),
    )
        .prop_map(
            |((p, default, f_body), (rec_base, rec_step), lit_body, m_body, m2_body)| {
                format!(
                    "{PRELUDE_FUNCTIONS}\
                 function f({p}, y = {default}) = {f_body};\n\
                 function g(x) = x <= 0 ? {rec_base} : {rec_step} + g(x - 1);\n\
                 lit = function (x) {lit_body};\n\
                 a = function (n) n <= 0 ? [] : [n, each a(n - 1)];\n\
                 module m(a = 1, b = 2) {{ {} }}\n\
                 module m2() {{ {} children(); }}\n\
                 module mrec(n) {{ if (n > 0) mrec(n - 1) {{ children(); }} else children(); }}\n",
                    m_body.join(" "),
                    m2_body.join(" ")
                )
            },
        );
    (
        definitions,
        vec(block_item(statement(true), true, true), 0..6),
    )
        .prop_map(|(defs, body)| format!("{defs}{}\n", body.join("\n")))
}

#[test]
fn random_programs() {
    run_property("programs", 160, program_strategy(), program_options());
}

// ---------------------------------------------------------------------------------------------
// The harness itself
// ---------------------------------------------------------------------------------------------

#[test]
fn generated_programs_mostly_parse() {
    // The grammatical strategy is only worth its name if its programs parse: sample some.
    let mut runner = TestRunner::new(config(1, RngSeed::Fixed(7)));
    let strategy = program_strategy();
    let total = 60;
    let mut failures = Vec::new();
    for _ in 0..total {
        let text = strategy.new_tree(&mut runner).expect("a program").current();
        let (sources, out) = parser::parse_text("sample.scad", &text);
        if let Some(d) = out.diagnostics.iter().find(|d| d.is_error()) {
            failures.push(d.report(&sources));
        }
    }
    assert!(
        failures.len() * 10 <= total,
        "{} of {total} generated programs do not parse; the first:\n{}",
        failures.len(),
        failures[0]
    );
}
