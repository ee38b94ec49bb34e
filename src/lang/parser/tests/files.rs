//! `include` and `use` against real files in temporary directories: splicing, lookup order,
//! OpenSCAD's warnings (missing files, include cycles, reassignment across files), the
//! library cache and cycles of `use`.

use crate::lang::ast::{ExprKind, InstantiationKind, Program};
use crate::lang::diag::Diagnostic;
use crate::lang::parser::{ParseOptions, parse_program};
use crate::lang::source::SourceMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A scratch directory removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> TempDir {
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("csgkit-parser-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn write(&self, rel: &str, text: &str) -> PathBuf {
        let path = self.0.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn parse_file(path: &Path, library_path: Vec<PathBuf>) -> (Program, Vec<Diagnostic>, SourceMap) {
    let mut sources = SourceMap::new();
    let text = std::fs::read_to_string(path).unwrap();
    let id = sources.add(path.to_path_buf(), text);
    let out = parse_program(&mut sources, id, &ParseOptions { library_path });
    (out.program, out.diagnostics, sources)
}

fn lines(diags: &[Diagnostic], sources: &SourceMap) -> Vec<String> {
    diags.iter().map(|d| d.openscad_line(sources)).collect()
}

#[test]
fn include_splices_tokens_anywhere() {
    let dir = TempDir::new();
    dir.write("lib/defaults.scad", "inc_a = 10;\nfunction inc_f() = 3;\n");
    dir.write("lib/value.scad", "2 * 3");
    dir.write("lib/stmts.scad", "cube(size);\n");
    let main = dir.write(
        "main.scad",
        "include <lib/defaults.scad>\nx = 1 + include <lib/value.scad>;\nmodule m(size) {\n  include <lib/stmts.scad>\n}\n",
    );
    let (program, diags, sources) = parse_file(&main, vec![]);
    assert!(diags.is_empty(), "{diags:?}");
    let scope = &program.scope;
    assert_eq!(scope.assignments[0].name.as_ref(), "inc_a");
    assert_eq!(scope.assignments[1].value.to_string(), "(1 + (2 * 3))");
    assert!(scope.function("inc_f").is_some());
    let body = &scope.module("m").unwrap().body;
    assert_eq!(body.instantiations.len(), 1);
    // Spans point into the included file.
    let a = &scope.assignments[0];
    let (name, line, col) = sources.locate(a.span);
    assert_eq!((name, line, col), ("lib/defaults.scad", 1, 1));
    let InstantiationKind::Call { name_span, .. } = &body.instantiations[0].kind else {
        panic!()
    };
    assert_eq!(sources.locate(*name_span).0, "lib/stmts.scad");
}

#[test]
fn include_looks_in_the_including_files_directory_then_the_library_path() {
    let dir = TempDir::new();
    dir.write("libs/shared.scad", "include <inner.scad>\n");
    dir.write("libs/inner.scad", "v = \"inner\";\n");
    dir.write("inner.scad", "v = \"wrong\";\n");
    dir.write("main/inner.scad", "w = \"main dir\";\n");
    let main = dir.write(
        "main/m.scad",
        "include <shared.scad>\ninclude <inner.scad>\n",
    );
    let (program, diags, _) = parse_file(&main, vec![dir.0.join("libs")]);
    assert!(diags.is_empty(), "{diags:?}");
    let a = &program.scope.assignments;
    assert_eq!(a[0].value.kind, ExprKind::Str("inner".into()));
    assert_eq!(a[1].name.as_ref(), "w");
}

#[test]
fn missing_files_warn_as_openscad_does() {
    let dir = TempDir::new();
    let main = dir.write(
        "m.scad",
        "include <nothere.scad>\nuse <nolib.scad>\necho(1);\n",
    );
    let (program, diags, sources) = parse_file(&main, vec![]);
    assert_eq!(
        lines(&diags, &sources),
        [
            "WARNING: Can't open include file 'nothere.scad'.",
            "WARNING: Can't open library 'nolib.scad'."
        ]
    );
    assert!(diags[0].help.as_deref().unwrap().contains("nothere.scad"));
    assert_eq!(program.scope.instantiations.len(), 1);
    assert!(program.uses.is_empty());
}

#[test]
fn include_cycles_are_refused_like_openscad() {
    let dir = TempDir::new();
    let main = dir.write(
        "self.scad",
        "echo(\"a\");\ninclude <self.scad>\necho(\"b\");\n",
    );
    let (program, diags, sources) = parse_file(&main, vec![]);
    assert_eq!(
        lines(&diags, &sources),
        ["WARNING: Can't open include file 'self.scad'."]
    );
    assert_eq!(program.scope.instantiations.len(), 4);
    dir.write("y.scad", "include <x.scad>\necho(\"y\");\n");
    let x = dir.write("x.scad", "include <y.scad>\necho(\"x\");\n");
    let (program, diags, sources) = parse_file(&x, vec![]);
    assert_eq!(
        lines(&diags, &sources),
        ["WARNING: Can't open include file 'y.scad'."]
    );
    assert_eq!(program.scope.instantiations.len(), 3);
}

#[test]
fn long_include_chains_stop_with_an_error() {
    let dir = TempDir::new();
    for i in 0..120 {
        dir.write(
            &format!("f{i}.scad"),
            &format!("include <f{}.scad>\n", i + 1),
        );
    }
    let (_, diags, _) = parse_file(&dir.0.join("f0.scad"), vec![]);
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0].message, "include nesting too deep");
}

#[test]
fn reassignment_warnings_across_included_files() {
    let dir = TempDir::new();
    dir.write("inc.scad", "z=1;\nz=2;\n");
    let b = dir.write("b.scad", "z=0;\ninclude <inc.scad>\nz=5;\n");
    let (program, diags, sources) = parse_file(&b, vec![]);
    assert_eq!(
        lines(&diags, &sources),
        [
            "WARNING: z was assigned on line 1 of \"b.scad\" but was overwritten in file inc.scad, line 1",
            "WARNING: z was assigned on line 1 of \"inc.scad\" but was overwritten in file inc.scad, line 2",
        ]
    );
    let z = &program.scope.assignments[0];
    assert_eq!(z.value.kind, ExprKind::Number(5.0));
    assert_eq!(sources.locate(z.span), ("b.scad", 1, 1));
    // The same file included twice: lines differ, so it warns; the relative path is shown.
    dir.write("sub/i2.scad", "w=1;\n\nw=2;\n");
    let c = dir.write(
        "c.scad",
        "include <sub/i2.scad>\ninclude <sub/i2.scad>\nw=3;\n",
    );
    let (_, diags, _) = parse_file(&c, vec![]);
    let msgs: Vec<&str> = diags.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        msgs,
        [
            "w was assigned on line 1 of \"sub/i2.scad\" but was overwritten",
            "w was assigned on line 3 of \"sub/i2.scad\" but was overwritten",
            "w was assigned on line 1 of \"sub/i2.scad\" but was overwritten",
        ]
    );
}

#[test]
fn used_libraries_are_parsed_once_and_cached() {
    let dir = TempDir::new();
    dir.write("lib/c.scad", "function c() = 1;\n");
    dir.write(
        "lib/a.scad",
        "use <c.scad>\nfunction a() = 2;\nq = 1;\nq = 2;\n",
    );
    dir.write("lib/b.scad", "use <c.scad>\nmodule b() cube();\n");
    let main = dir.write(
        "main.scad",
        "use <lib/a.scad>\nuse <lib/b.scad>\nuse <lib/a.scad>\nb();\n",
    );
    let (program, diags, sources) = parse_file(&main, vec![]);
    assert_eq!(
        lines(&diags, &sources),
        [
            "WARNING: q was assigned on line 3 of \"lib/a.scad\" but was overwritten in file lib/a.scad, line 4"
        ]
    );
    assert_eq!(program.uses.len(), 2);
    let (a, b) = (&program.uses[0], &program.uses[1]);
    assert!(a.scope.function("a").is_some());
    assert!(b.scope.module("b").is_some());
    assert!(Rc::ptr_eq(&a.uses[0], &b.uses[0]), "c.scad is parsed once");
    assert_eq!(sources.len(), 4);
}

#[test]
fn use_cycles_terminate() {
    let dir = TempDir::new();
    dir.write("b.scad", "use <a.scad>\nfunction b() = 1;\n");
    let a = dir.write("a.scad", "use <b.scad>\nuse <a.scad>\nfunction a() = 2;\n");
    let (program, diags, _) = parse_file(&a, vec![]);
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(program.uses.len(), 1);
    assert!(program.uses[0].scope.function("b").is_some());
    assert!(program.uses[0].uses.is_empty());
}

#[test]
fn errors_in_used_libraries_are_reported_in_their_file() {
    let dir = TempDir::new();
    dir.write("bad.scad", "function h() = ;\n");
    let main = dir.write("m.scad", "use <bad.scad>\necho(1);\n");
    let (program, diags, sources) = parse_file(&main, vec![]);
    assert_eq!(diags.len(), 1);
    assert_eq!(
        lines(&diags, &sources),
        ["ERROR: syntax error in file bad.scad, line 1"]
    );
    assert_eq!(program.scope.instantiations.len(), 1);
}
