//! Limits and error reports: hostile or huge models end in a clear error, never a crash.
//!
//! Issue 2, item 6: recursion depth, loop length (OpenSCAD's 1,000,000), `children()` count and
//! tree size are limited, and a model nested 100,000 levels deep, a non-tail recursion of depth
//! 1,000,000 and a 10 MB file of random bytes all end in an error within seconds, never a stack
//! overflow. Each case runs twice: through the library (`lang::load_source`), asserting the
//! error text, and through the `csgkit tree` command line, asserting exit code 1 and a
//! `file:line:column` location in standard error. A tail recursion of 1,000,000 steps must
//! *succeed*. Also checked here: a syntax error's caret sits under the right column, and two
//! syntax errors in one file are both reported.
//!
//! Beyond the list: recursion through default arguments, values nested 2,000,000
//! deep (built by tail recursion, which no syntax limit bounds), values that double until
//! memory runs out (run under `ulimit -v`), and an echo flood that must not hide the error
//! after it. The deep values and the memory floods run only through the command line;
//! every other case runs the command line first. Either way a crash fails one test instead
//! of aborting the whole test binary.
//!
//! There are no timing assertions (speed belongs in `benches/lang.rs`), but a run that takes
//! longer than [`CLI_TIMEOUT`] is killed and counted as a hang.

use csgkit::lang::diag::Diagnostic;
use csgkit::lang::eval::Message;
use csgkit::lang::{LoadOptions, Model, load_file, load_source};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A `csgkit` run slower than this is a hang.
const CLI_TIMEOUT: Duration = Duration::from_secs(120);

/// How deep the nesting tests nest.
const DEEP: usize = 100_000;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// A scratch directory for this test binary.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("csgkit-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// Parses and evaluates `text` as the file `name` through the library.
fn load(name: &str, text: &str) -> Model {
    load_source(Path::new(name), text.to_string(), &LoadOptions::default())
}

/// Every error's report, for failure messages.
fn reports(model: &Model) -> String {
    let all = model
        .errors()
        .take(5)
        .map(|d| d.report(&model.sources))
        .collect::<Vec<_>>()
        .join("\n");
    shorten(&all)
}

/// Text cut to a readable size for a failure message (lines of generated models are huge).
fn shorten(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines().take(40) {
        let mut chars = line.chars();
        out.extend(chars.by_ref().take(160));
        if chars.next().is_some() {
            out.push_str(" …");
        }
        out.push('\n');
    }
    out
}

/// The echo lines of a run.
fn echoes(model: &Model) -> Vec<&str> {
    model
        .messages
        .iter()
        .filter_map(|m| match m {
            Message::Echo(s) => Some(s.as_str()),
            _ => None,
        })
        .collect()
}

/// The model failed, and its first error says `needle`; returns that error.
fn expect_error<'m>(model: &'m Model, needle: &str) -> &'m Diagnostic {
    assert!(model.failed, "expected the model to fail with {needle:?}");
    let first = model
        .errors()
        .next()
        .unwrap_or_else(|| panic!("failed, but no error diagnostic (expected {needle:?})"));
    assert!(
        first.message.contains(needle),
        "first error is not {needle:?}:\n{}",
        reports(model)
    );
    assert!(
        first.span.is_some(),
        "error without a location:\n{}",
        reports(model)
    );
    first
}

/// `file:line:column` of a diagnostic, as the report prints it (file name only).
fn location(model: &Model, d: &Diagnostic) -> String {
    let (name, line, col) = model.sources.locate(d.span.expect("a span"));
    format!("{name}:{line}:{col}")
}

/// The result of one `csgkit` run.
struct Cli {
    /// The exit code; `None` if a signal ended it (a stack overflow aborts).
    code: Option<i32>,
    stderr: String,
}

/// Runs `csgkit tree FILE --format csg -o OUT` on `bytes` written to the scratch file `name`.
fn cli(name: &str, bytes: &[u8]) -> Cli {
    let dir = scratch();
    let model = dir.join(name);
    std::fs::write(&model, bytes).expect("write model");
    let out = dir.join(format!("{name}.out.csg"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .arg("tree")
        .arg(&model)
        .args(["--format", "csg", "-o"])
        .arg(&out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run csgkit");
    // Drain stderr on a thread so a chatty run cannot block on a full pipe.
    let mut pipe = child.stderr.take().expect("stderr pipe");
    let reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = std::io::Read::read_to_end(&mut pipe, &mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for csgkit") {
            break status;
        }
        if start.elapsed() > CLI_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("csgkit tree {name} ran longer than {CLI_TIMEOUT:?}: a hang");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut stderr = String::from_utf8_lossy(&reader.join().expect("stderr reader")).into_owned();
    if status.code().is_none() {
        stderr.push_str(&format!("\n[csgkit ended by a signal: {status}]\n"));
    }
    Cli {
        code: status.code(),
        stderr,
    }
}

/// Through the command line: exit code 1, `needle` and the location `loc` in standard error.
fn expect_cli_error(name: &str, bytes: &[u8], needle: &str, loc: &str) -> Cli {
    let run = cli(name, bytes);
    let excerpt = shorten(&run.stderr);
    assert_eq!(
        run.code,
        Some(1),
        "csgkit tree {name}: want exit code 1 (model error); stderr:\n{excerpt}"
    );
    assert!(
        run.stderr.contains(needle),
        "csgkit tree {name}: stderr lacks {needle:?}:\n{excerpt}"
    );
    assert!(
        run.stderr.contains(loc),
        "csgkit tree {name}: stderr lacks the location {loc}:\n{excerpt}"
    );
    run
}

/// Library and command line agree: the model fails with `needle` at a `file:line:column`.
/// Returns the location.
///
/// The command line runs first: in a child process, a crash (stack overflow) is a failed
/// assertion here instead of an abort of the whole test binary.
fn check_error(name: &str, text: &str, needle: &str) -> String {
    let run = expect_cli_error(name, text.as_bytes(), needle, &format!("{name}:"));
    let model = load(name, text);
    let first = expect_error(&model, needle);
    let loc = location(&model, first);
    assert!(
        run.stderr.contains(&loc),
        "csgkit tree {name}: stderr lacks the location {loc}:\n{}",
        shorten(&run.stderr)
    );
    loc
}

// ---------------------------------------------------------------------------------------------
// Nesting 100,000 levels deep: the parser stops at `parser::MAX_DEPTH`.
// ---------------------------------------------------------------------------------------------

const TOO_DEEP: &str = "nesting too deep";

#[test]
fn nested_blocks() {
    let text = format!("{}cube(1);{}", "{".repeat(DEEP), "}".repeat(DEEP));
    check_error("nested_blocks.scad", &text, TOO_DEEP);
}

#[test]
fn unclosed_nested_blocks() {
    let text = "{".repeat(DEEP);
    check_error("unclosed_blocks.scad", &text, TOO_DEEP);
}

#[test]
fn nested_parentheses() {
    let text = format!("x = {}1{};\necho(x);\n", "(".repeat(DEEP), ")".repeat(DEEP));
    check_error("nested_parens.scad", &text, TOO_DEEP);
}

#[test]
fn nested_brackets() {
    let text = format!("x = {}1{};\necho(x);\n", "[".repeat(DEEP), "]".repeat(DEEP));
    check_error("nested_brackets.scad", &text, TOO_DEEP);
}

#[test]
fn nested_instantiations_without_braces() {
    let text = format!("{}cube(1);\n", "translate([1,0,0]) ".repeat(DEEP));
    check_error("nested_translate.scad", &text, TOO_DEEP);
}

#[test]
fn nested_unary_minus() {
    let text = format!("x = {}1;\necho(x);\n", "-".repeat(DEEP));
    check_error("nested_minus.scad", &text, TOO_DEEP);
}

#[test]
fn nested_unary_not() {
    let text = format!("x = {}true;\necho(x);\n", "!".repeat(DEEP));
    check_error("nested_not.scad", &text, TOO_DEEP);
}

#[test]
fn repeated_modifiers() {
    // A run of modifiers is read as one set of flags (as OpenSCAD does), not as nesting.
    let text = format!("{}cube(1);\n", "#".repeat(DEEP));
    let model = load("repeated_modifiers.scad", &text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(model.tree.roots.len(), 1);
}

#[test]
fn nested_right_associative_operators() {
    // `^` and `?:` associate to the right: a long chain nests as deeply as brackets do.
    let text = format!("x = {}2;\necho(x);\n", "2^".repeat(DEEP));
    check_error("nested_power.scad", &text, TOO_DEEP);
    let text = format!("x = {}0;\necho(x);\n", "true ? 1 : ".repeat(DEEP));
    check_error("nested_ternary.scad", &text, TOO_DEEP);
}

#[test]
fn nested_let_and_calls() {
    let text = format!("x = {}1;\necho(x);\n", "let(a = 1) ".repeat(DEEP));
    check_error("nested_let.scad", &text, TOO_DEEP);
    let text = format!(
        "x = {}1{};\necho(x);\n",
        "abs(".repeat(DEEP),
        ")".repeat(DEEP)
    );
    check_error("nested_calls.scad", &text, TOO_DEEP);
    let text = format!("x = [{}1];\necho(x);\n", "for (i = [0:1]) ".repeat(DEEP));
    check_error("nested_comprehension.scad", &text, TOO_DEEP);
}

#[test]
fn nested_if_statements() {
    let text = format!("{}cube(1);\n", "if (true) ".repeat(DEEP));
    check_error("nested_if.scad", &text, TOO_DEEP);
}

#[test]
fn long_flat_chains() {
    // A left-associative chain builds a syntax tree as tall as the chain: the parser caps that
    // height too, so 100,000 terms end in the nesting error and a few hundred are fine.
    let text = format!("x = 0{};\necho(x);\n", " + 1".repeat(DEEP));
    check_error("flat_sum.scad", &text, TOO_DEEP);
    let text = format!("x = 0{};\necho(x);\n", " + 1".repeat(500));
    let model = load("flat_sum_500.scad", &text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(echoes(&model), vec!["500"]);

    // Sequences (vector elements, statements) are loops, not recursion: any length is fine.
    let n = DEEP;

    let text = format!("echo(len([{}0]));\n", "0, ".repeat(n));
    let model = load("flat_vector.scad", &text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(echoes(&model), vec![format!("{}", n + 1)]);

    let text = "cube(1);\n".repeat(n);
    let model = load("flat_statements.scad", &text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(model.tree.roots.len(), n);
}

// ---------------------------------------------------------------------------------------------
// Recursion
// ---------------------------------------------------------------------------------------------

#[test]
fn non_tail_function_recursion_of_depth_a_million() {
    let text = "function f(n) = n <= 0 ? 0 : 1 + f(n-1);\necho(f(1000000));\n";
    let loc = check_error(
        "recursion.scad",
        text,
        "Recursion detected calling function 'f'",
    );
    // The error points at the recursive call in line 1.
    assert!(loc.starts_with("recursion.scad:1:"), "{loc}");
}

#[test]
fn non_tail_recursion_within_the_limit_succeeds() {
    let text = "function f(n) = n <= 0 ? 0 : 1 + f(n-1);\necho(f(9000));\n";
    let model = load("recursion_ok.scad", text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(echoes(&model), vec!["9000"]);
}

#[test]
fn module_recursion_of_depth_a_million() {
    let text = "module m(n) { if (n > 0) m(n - 1); else cube(1); }\nm(1000000);\n";
    let loc = check_error(
        "module_recursion.scad",
        text,
        "Recursion detected calling module 'm'",
    );
    assert!(loc.starts_with("module_recursion.scad:1:"), "{loc}");
}

#[test]
fn module_recursion_through_children() {
    // Each level passes its children on: the recursion runs through `children()`.
    let text = "module m(n) { if (n > 0) m(n - 1) children(); else children(); }\n\
                m(1000000) cube(1);\n";
    check_error(
        "children_recursion.scad",
        text,
        "Recursion detected calling module 'm'",
    );
}

#[test]
fn mutual_recursion_of_functions() {
    let text = "function a(n) = n <= 0 ? 0 : 1 + b(n - 1);\n\
                function b(n) = n <= 0 ? 0 : 1 + a(n - 1);\n\
                echo(a(1000000));\n";
    check_error("mutual.scad", text, "Recursion detected calling function");
}

#[test]
fn infinite_recursion_of_function_literals() {
    let text = "f = function(n) 1 + f(n);\necho(f(1));\n";
    check_error(
        "literal_recursion.scad",
        text,
        "Recursion detected calling function",
    );
}

#[test]
fn recursion_in_default_arguments() {
    // Defaults are evaluated on every call: this recursion nests through them.
    let text = "function f(n, d = f(0)) = d;\necho(f(1));\n";
    check_error(
        "default_recursion.scad",
        text,
        "Recursion detected calling function 'f'",
    );
}

#[test]
fn deeply_nested_values() {
    // Tail recursion builds a vector nested 2,000,000 levels deep (no syntax nests that deep,
    // but values can). Every operation on it must end in a result or an error, not a crash.
    let build = "function nest(n, acc = []) = n <= 0 ? acc : nest(n - 1, [acc]);\n\
                 x = nest(999999, nest(999999));\n";
    let ops = [
        "len(x * 2)",
        "len(x + x)",
        "len(-x)",
        "len(str(x))",
        "x == x",
        "max(x) == x[0]",
    ];
    let mut crashed = Vec::new();
    for (i, op) in ops.iter().enumerate() {
        let name = format!("deep_value_{i}.scad");
        let text = format!("{build}echo({op});\n");
        let run = cli(&name, text.as_bytes());
        if !matches!(run.code, Some(0 | 1)) {
            crashed.push(format!("echo({op}):\n{}", shorten(&run.stderr)));
        }
    }
    assert!(
        crashed.is_empty(),
        "operations on a 2,000,000-deep vector crashed:\n{}",
        crashed.join("\n")
    );
}

#[test]
fn tail_recursion_of_a_million_steps_succeeds() {
    let text = "function g(n, acc=0) = n <= 0 ? acc : g(n-1, acc+1);\necho(g(999999));\n";
    let model = load("tail.scad", text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(echoes(&model), vec!["999999"]);
    let run = cli("tail.scad", text.as_bytes());
    assert_eq!(run.code, Some(0), "stderr:\n{}", run.stderr);
    assert!(
        run.stderr.contains("ECHO: 999999"),
        "stderr:\n{}",
        run.stderr
    );
}

#[test]
fn tail_recursion_through_let_echo_and_assert_succeeds() {
    let text = "function g(n, acc=0) = let(m = n - 1) assert(n >= 0) \
                (n <= 0 ? acc : g(m, acc + 1));\necho(g(500000));\n";
    let model = load("tail_let.scad", text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(echoes(&model), vec!["500000"]);
}

// ---------------------------------------------------------------------------------------------
// Loops and list comprehensions: OpenSCAD's 1,000,000-element limit.
// ---------------------------------------------------------------------------------------------

/// OpenSCAD's message, and a label that names the limit.
fn expect_loop_limit(name: &str, text: &str) {
    check_error(
        name,
        text,
        "Bad range parameter in for statement: too many elements",
    );
    let model = load(name, text);
    let report = model
        .errors()
        .next()
        .expect("an error")
        .report(&model.sources);
    assert!(
        report.contains("at most 999999 times"),
        "the error does not name the limit:\n{}",
        shorten(&report)
    );
}

#[test]
fn for_loop_of_a_million_iterations() {
    let text = "for (i = [0:999999]) cube(1);\n";
    expect_loop_limit("for_million.scad", text);
    let model = load("for_million.scad", text);
    let first = expect_error(&model, "too many elements (1000000)");
    assert_eq!(location(&model, first), "for_million.scad:1:6");
}

#[test]
fn for_loop_just_under_the_limit_runs() {
    // 999,999 iterations are allowed; each makes nothing, so this stays quick.
    let text = "for (i = [1:999999]) if (i < 0) cube(1);\necho(\"done\");\n";
    let model = load("for_under.scad", text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(echoes(&model), vec!["\"done\""]);
}

#[test]
fn for_loop_of_a_huge_range() {
    expect_loop_limit("for_huge.scad", "for (i = [0:1e9]) cube(1);\n");
    expect_loop_limit("for_infinite.scad", "for (i = [0:1/0]) cube(1);\n");
    expect_loop_limit("for_huge_step.scad", "for (i = [0:1e-9:1]) cube(1);\n");
    expect_loop_limit("for_zero_step.scad", "for (i = [0:0:1]) cube(1);\n");
}

#[test]
fn nested_for_loops_multiply_into_the_node_limit() {
    // Each loop is under the limit, but together they would build 10^10 nodes.
    let text = "for (i = [0:99999], j = [0:99999]) cube(1);\n";
    check_node_limit("for_nested.scad", text);
}

#[test]
fn list_comprehension_over_the_loop_limit() {
    expect_loop_limit(
        "lc_range.scad",
        "x = [for (i = [0:2000000]) i];\necho(len(x));\n",
    );
    expect_loop_limit("lc_each.scad", "x = [each [0:2000000]];\necho(len(x));\n");
}

#[test]
fn c_style_list_comprehension_over_the_loop_limit() {
    // `for (init; cond; update)` has no range to measure: it is counted as it runs.
    let text = "x = [for (i = 0; i >= 0; i = i + 1) i];\necho(len(x));\n";
    expect_loop_limit("lc_c_style.scad", text);
}

#[test]
fn list_comprehension_under_the_limit_runs() {
    let text = "x = [for (i = [1:999999]) if (i % 1000 == 0) i];\necho(len(x));\n";
    let model = load("lc_under.scad", text);
    assert!(!model.failed, "{}", reports(&model));
    assert_eq!(echoes(&model), vec!["999"]);
}

#[test]
fn children_with_a_huge_range() {
    let text = "module m() children([0:5000000]);\nm() cube(1);\n";
    expect_loop_limit("children_range.scad", text);
}

// ---------------------------------------------------------------------------------------------
// children() floods and tree size
// ---------------------------------------------------------------------------------------------

/// Tree-size floods: the command line meets the default limit (5,000,000 nodes); the
/// library run meets a small one, which is quicker and takes the same path (the node that
/// passes the limit, and so the location, may differ).
fn check_node_limit(name: &str, text: &str) {
    expect_cli_error(
        name,
        text.as_bytes(),
        "more than 5000000 nodes",
        &format!("{name}:"),
    );
    let mut options = LoadOptions::default();
    options.eval.max_nodes = 20_000;
    let model = load_source(Path::new(name), text.to_string(), &options);
    expect_error(&model, "more than 20000 nodes");
}

#[test]
fn children_flood_doubling() {
    // Every level instantiates its children twice: 2^40 cubes, stopped by the tree-size limit.
    let text = "module dup(n) { if (n > 0) dup(n - 1) { children(); children(); } else children(); }\n\
                dup(40) cube(1);\n";
    check_node_limit("children_flood.scad", text);
}

#[test]
fn children_flood_by_repeated_index() {
    // `children([0, 0, ...])` repeats a child; nested, the copies multiply.
    let zeros = vec!["0"; 1000].join(",");
    let text = format!("module rep() children([{zeros}]);\nrep() rep() rep() cube(1);\n");
    check_node_limit("children_index_flood.scad", &text);
}

#[test]
fn geometry_flood_from_loops() {
    let text = "for (i = [0:999], j = [0:999], k = [0:999]) cube(1);\n";
    check_node_limit("loop_flood.scad", text);
}

#[test]
fn echo_flood_keeps_the_error() {
    // Messages are capped (an echo flood is cut short), but the error that ends the run must
    // still be reported, with its location.
    let text = "for (i = [0:100100]) echo(i);\nassert(false);\n";
    let loc = check_error("echo_flood.scad", text, "Assertion 'false' failed");
    assert_eq!(loc, "echo_flood.scad:2:1");
}

// ---------------------------------------------------------------------------------------------
// Memory floods: values that double or multiply must hit a limit, not exhaust memory.
// ---------------------------------------------------------------------------------------------

/// Address space allowed to a `csgkit` run in [`memory_floods`] (includes the 1 GiB
/// evaluation stack, which is reserved, not used).
const MEMORY_CAP_KB: u64 = 5 * 1024 * 1024;

/// Runs `csgkit tree` on `text` under `ulimit -v`: running out of memory aborts (a signal)
/// instead of swapping the machine to a halt.
fn cli_capped(name: &str, text: &str) -> Cli {
    let dir = scratch();
    let model = dir.join(name);
    std::fs::write(&model, text).expect("write model");
    let output = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {MEMORY_CAP_KB} && exec \"$0\" tree \"$1\" --format csg -o /dev/null"
        ))
        .arg(env!("CARGO_BIN_EXE_csgkit"))
        .arg(&model)
        .stdin(Stdio::null())
        .output()
        .expect("run csgkit under sh");
    let mut stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    if output.status.code().is_none() {
        stderr.push_str(&format!(
            "\n[csgkit ended by a signal: {}]\n",
            output.status
        ));
    }
    Cli {
        code: output.status.code(),
        stderr,
    }
}

#[test]
#[cfg(unix)]
fn memory_floods() {
    // `concat` and `str` double their result on every tail call: 2^40 elements or bytes.
    // A list comprehension builds a million copies of a 1,000-element list: 10^9 elements,
    // while each single vector stays under the per-vector limit.
    let floods = [
        (
            "flood_concat.scad",
            "function d(n, a = [1]) = n <= 0 ? a : d(n - 1, concat(a, a));\necho(len(d(40)));\n",
        ),
        (
            "flood_str.scad",
            "function d(n, a = \"ab\") = n <= 0 ? a : d(n - 1, str(a, a));\necho(len(d(40)));\n",
        ),
        (
            "flood_copies.scad",
            "x = [for (i = [0:999]) i];\ny = [for (i = [0:999998]) [each x]];\necho(len(y));\n",
        ),
    ];
    let mut failures = Vec::new();
    for (name, text) in floods {
        let run = cli_capped(name, text);
        let located = run.stderr.contains(&format!("{name}:"));
        if run.code != Some(1) || !located {
            failures.push(format!(
                "{name} (want exit code 1 and a located error, got {:?}):\n{}",
                run.code,
                shorten(&run.stderr)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "memory floods:\n{}",
        failures.join("\n")
    );
}

// ---------------------------------------------------------------------------------------------
// Random bytes: 10 MB of noise parses to errors, quickly, and stops.
// ---------------------------------------------------------------------------------------------

/// A small seeded generator (SplitMix64), so the noise is the same on every run.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

const TEN_MB: usize = 10 * 1024 * 1024;

fn random_bytes(seed: u64, len: usize) -> Vec<u8> {
    let mut rng = SplitMix(seed);
    let mut v = Vec::with_capacity(len + 8);
    while v.len() < len {
        v.extend_from_slice(&rng.next().to_le_bytes());
    }
    v.truncate(len);
    v
}

/// Noise drawn from the characters OpenSCAD source is made of, so the lexer makes real tokens.
fn random_source_text(seed: u64, len: usize) -> Vec<u8> {
    const ALPHABET: &[u8] = b"abcxyz_$0123456789.e+-*/%^!#<>=&|~?:;,()[]{}\"\\ \n\t";
    let mut rng = SplitMix(seed);
    (0..len)
        .map(|_| ALPHABET[(rng.next() % ALPHABET.len() as u64) as usize])
        .collect()
}

fn check_noise(name: &str, bytes: &[u8]) {
    // The command line first (it writes the file): a crash there fails this test cleanly.
    let run = expect_cli_error(name, bytes, "error", &format!("{name}:"));
    let excerpt = shorten(&run.stderr);
    let path = scratch().join(name);
    let model = load_file(&path, &LoadOptions::default()).expect("read noise");
    assert!(model.failed, "{name}: random input did not fail");
    let first = model.errors().next().expect("an error diagnostic");
    let (file, line, col) = model.sources.locate(first.span.expect("a located error"));
    assert_eq!(file, name);
    let loc = format!("{name}:{line}:{col}");
    assert!(
        run.stderr.contains(&loc),
        "{name}: stderr lacks {loc}:\n{excerpt}"
    );
    assert!(
        run.stderr.contains(&first.message),
        "{name}: stderr lacks the message:\n{excerpt}"
    );
    let _ = std::fs::remove_file(&path);
}

#[test]
fn ten_megabytes_of_random_bytes() {
    check_noise("noise.scad", &random_bytes(0x5EED_0001, TEN_MB));
}

#[test]
fn ten_megabytes_of_random_source_characters() {
    check_noise("noise_text.scad", &random_source_text(0x5EED_0002, TEN_MB));
}

#[test]
fn ten_megabytes_of_random_source_characters_after_valid_code() {
    let mut bytes = b"cube(1);\nmodule m() { sphere(2); }\n".to_vec();
    bytes.extend(random_source_text(0x5EED_0003, TEN_MB));
    check_noise("noise_after.scad", &bytes);
}

// ---------------------------------------------------------------------------------------------
// Syntax error reports
// ---------------------------------------------------------------------------------------------

#[test]
fn syntax_error_caret_under_the_right_column() {
    let name = "caret.scad";
    let text = "cube(1);\nsphere(r=);\n";
    let model = load(name, text);
    let first = expect_error(&model, "");
    assert_eq!(location(&model, first), "caret.scad:2:10");
    let report = first.report(&model.sources);
    let lines: Vec<&str> = report.lines().collect();
    let source_line = lines
        .iter()
        .position(|l| l.ends_with("| sphere(r=);"))
        .unwrap_or_else(|| panic!("no source line in the report:\n{report}"));
    let caret_line = lines[source_line + 1];
    let bar = lines[source_line].find('|').unwrap();
    assert_eq!(caret_line.find('|'), Some(bar), "gutters differ:\n{report}");
    // The caret sits under `)`: the 10th character of `sphere(r=);`.
    let caret = caret_line
        .find('^')
        .unwrap_or_else(|| panic!("no caret:\n{report}"));
    assert_eq!(caret - (bar + 2), 9, "caret not under column 10:\n{report}");
    assert_eq!(&lines[source_line][caret..caret + 1], ")", "{report}");
    expect_cli_error(name, text.as_bytes(), "2 | sphere(r=);", "caret.scad:2:10");
}

#[test]
fn syntax_error_caret_after_multibyte_characters() {
    // Columns count characters, not bytes: `é` and `→` are one column each.
    let name = "caret_utf8.scad";
    let text = "echo(\"é→\"); x = 1 +;\n";
    let model = load(name, text);
    let first = expect_error(&model, "");
    let col = text.chars().position(|c| c == ';').unwrap();
    let col = text.chars().skip(col + 1).position(|c| c == ';').unwrap() + col + 2;
    assert_eq!(location(&model, first), format!("{name}:1:{col}"));
    let report = first.report(&model.sources);
    let lines: Vec<&str> = report.lines().collect();
    let i = lines.iter().position(|l| l.contains("| echo(")).unwrap();
    let bar = lines[i].find('|').unwrap();
    let caret_chars = lines[i + 1].chars().position(|c| c == '^').unwrap();
    assert_eq!(caret_chars - (bar + 2), col - 1, "{report}");
}

#[test]
fn two_syntax_errors_are_both_reported() {
    let name = "two_errors.scad";
    let text = "cube(1);\nx = ;\nsphere(2);\ny = 1 + ;\ncylinder(1, 2);\n";
    let model = load(name, text);
    assert!(model.failed);
    let locations: Vec<String> = model.errors().map(|d| location(&model, d)).collect();
    assert!(
        locations.len() >= 2,
        "want two errors, got {locations:?}:\n{}",
        reports(&model)
    );
    assert_eq!(locations[0], "two_errors.scad:2:5", "{}", reports(&model));
    assert_eq!(locations[1], "two_errors.scad:4:9", "{}", reports(&model));
    let run = cli(name, text.as_bytes());
    assert_eq!(run.code, Some(1), "stderr:\n{}", run.stderr);
    for loc in &locations[..2] {
        assert!(
            run.stderr.contains(loc.as_str()),
            "stderr lacks {loc}:\n{}",
            run.stderr
        );
    }
}

#[test]
fn syntax_errors_in_separate_statements_and_blocks() {
    let text = "module m() { cube(; }\nm();\nfunction f(x) = x +;\ntranslate([1,0,0] cube(1);\n";
    let model = load("three_errors.scad", text);
    let lines: Vec<usize> = model
        .errors()
        .map(|d| model.sources.locate(d.span.unwrap()).1)
        .collect();
    assert!(
        lines.contains(&1) && lines.contains(&3) && lines.contains(&4),
        "want errors on lines 1, 3 and 4, got {lines:?}:\n{}",
        reports(&model)
    );
}

#[test]
fn error_counts_are_capped() {
    // A file of nothing but errors stops after `parser::MAX_ERRORS` reports.
    let text = "x = ;\n".repeat(10_000);
    let model = load("many_errors.scad", &text);
    assert!(model.failed);
    let n = model.errors().count();
    assert!(n >= 2, "{}", reports(&model));
    assert!(
        n <= csgkit::lang::parser::MAX_ERRORS + 2,
        "{n} errors reported; the parser should give up sooner"
    );
}
