//! Conformance with OpenSCAD 2021.01, the oracle.
//!
//! Every program in `tests/corpus/` is run through
//! `csgkit tree NAME.scad --format csg --dialect openscad2021 -o OUT.csg --echo OUT.echo`
//! (in the corpus directory) and must reproduce OpenSCAD's outputs stored in `fixtures/openscad/corpus/`:
//! the echo file line for line, and the `.csg` tree structurally (node names, modifiers, argument names,
//! values; numbers within 1e-6 relative plus 1e-12 absolute). `scripts/regen-fixtures` regenerates the
//! fixtures with `openscad`; no OpenSCAD is needed to run these tests.
//!
//! Every program in `tests/unsupported/` uses one construct outside csgkit's subset (the file is named
//! after it) and must fail with the "unsupported construct" error.

mod common;

use common::{Fixture, check_program, check_unsupported, report, root, scad_files, scratch_dir};

fn corpus_dir() -> std::path::PathBuf {
    root().join("tests/corpus")
}

fn fixture_dir() -> std::path::PathBuf {
    root().join("fixtures/openscad/corpus")
}

fn stem(p: &std::path::Path) -> String {
    p.file_stem().unwrap().to_string_lossy().into_owned()
}

#[test]
fn corpus_has_at_least_80_programs() {
    let n = scad_files(&corpus_dir()).len();
    assert!(
        n >= 80,
        "tests/corpus has {n} programs, the issue asks for at least 80"
    );
}

#[test]
fn corpus_programs_are_named_nnn_topic() {
    let bad: Vec<String> = scad_files(&corpus_dir())
        .iter()
        .map(|p| stem(p))
        .filter(|s| {
            let b = s.as_bytes();
            !(b.len() > 4 && b[..3].iter().all(u8::is_ascii_digit) && b[3] == b'_')
        })
        .collect();
    assert!(
        bad.is_empty(),
        "corpus programs not named NNN_topic.scad: {bad:?}"
    );
}

#[test]
fn every_corpus_program_has_fixtures() {
    let mut missing = Vec::new();
    for p in scad_files(&corpus_dir()) {
        let f = Fixture::new(&fixture_dir(), &stem(&p));
        if !f.echo.exists() {
            missing.push(f.echo.display().to_string());
        }
        if !f.csg.exists() && !f.exit.exists() {
            missing.push(f.csg.display().to_string());
        }
    }
    // And no stale fixtures for programs that were removed.
    let mut stale = Vec::new();
    for e in std::fs::read_dir(fixture_dir()).expect("fixtures/openscad/corpus") {
        let p = e.unwrap().path();
        if !corpus_dir().join(format!("{}.scad", stem(&p))).exists() {
            stale.push(p.display().to_string());
        }
    }
    assert!(
        missing.is_empty() && stale.is_empty(),
        "run scripts/regen-fixtures: missing {missing:?}, stale {stale:?}"
    );
}

#[test]
fn every_fixture_csg_parses() {
    // The comparison's own parser must read everything OpenSCAD wrote, corpus and examples alike.
    let mut stack = vec![root().join("fixtures/openscad")];
    let mut n = 0;
    let mut failures = Vec::new();
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "csg") {
                n += 1;
                let text = std::fs::read_to_string(&p).unwrap();
                if let Err(err) = common::csg_compare::parse(&text) {
                    failures.push(format!("{}:{err}", p.display()));
                }
            }
        }
    }
    assert!(n > 0, "no .csg fixtures found");
    assert!(
        failures.is_empty(),
        "unparseable fixtures:\n{}",
        failures.join("\n")
    );
}

#[test]
fn corpus_matches_openscad() {
    let out = scratch_dir("conformance");
    let mut passed = 0;
    let mut failures = Vec::new();
    for program in scad_files(&corpus_dir()) {
        let name = stem(&program);
        match check_program(&program, &Fixture::new(&fixture_dir(), &name), &out, &name) {
            Ok(()) => passed += 1,
            Err(why) => failures.push((format!("tests/corpus/{name}.scad"), why)),
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    report("corpus conformance", passed, &failures);
}

#[test]
fn bundled_models_match_openscad() {
    let out = scratch_dir("models");
    let mut passed = 0;
    let mut failures = Vec::new();
    let fixtures = root().join("fixtures/openscad/models");
    for program in scad_files(&root().join("models")) {
        let name = stem(&program);
        match check_program(&program, &Fixture::new(&fixtures, &name), &out, &name) {
            Ok(()) => passed += 1,
            Err(why) => failures.push((format!("models/{name}.scad"), why)),
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    assert!(
        passed + failures.len() >= 3,
        "models/ holds at least the three bundled models"
    );
    report("bundled models", passed, &failures);
}

#[test]
fn unsupported_constructs_are_errors() {
    let dir = root().join("tests/unsupported");
    let programs = scad_files(&dir);
    assert!(!programs.is_empty(), "tests/unsupported is empty");
    let out = scratch_dir("unsupported");
    let mut passed = 0;
    let mut failures = Vec::new();
    for program in programs {
        let name = stem(&program);
        match check_unsupported(&program, &[name.as_str()], &out, &name) {
            Ok(()) => passed += 1,
            Err(why) => failures.push((format!("tests/unsupported/{name}.scad"), why)),
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    report("unsupported constructs", passed, &failures);
}

#[test]
fn unsupported_covers_every_construct() {
    let have: Vec<String> = scad_files(&root().join("tests/unsupported"))
        .iter()
        .map(|p| stem(p))
        .collect();
    for c in [
        "hull",
        "minkowski",
        "offset",
        "projection",
        "text",
        "import",
        "surface",
        "resize",
        "roof",
    ] {
        assert!(
            have.iter().any(|h| h == c),
            "tests/unsupported/{c}.scad is missing"
        );
    }
}

#[test]
fn echo_comparison_reports_the_first_difference() {
    assert_eq!(
        common::compare_echo("ECHO: 1\nECHO: 2\n", "ECHO: 1\nECHO: 2\n"),
        Ok(())
    );
    let err = common::compare_echo(
        "ECHO: 1\nECHO: 2\nECHO: 3\n",
        "ECHO: 1\nECHO: 20\nECHO: 3\n",
    )
    .unwrap_err();
    assert!(err.starts_with("echo output differs at line 2"), "{err}");
    assert!(
        err.contains("- ECHO: 2") && err.contains("+ ECHO: 20"),
        "{err}"
    );
    let err = common::compare_echo("ECHO: 1\nECHO: 2\n", "ECHO: 1\n").unwrap_err();
    assert!(err.contains("<no line>"), "{err}");
}
