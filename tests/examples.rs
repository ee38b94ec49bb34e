//! The example models that Debian's `openscad` package installs, stored with OpenSCAD 2021.01's outputs in
//! `fixtures/openscad/examples/` by `scripts/regen-fixtures`.
//!
//! `fixtures/openscad/examples/README.md` lists every example and classifies it: one **in** csgkit's subset
//! must evaluate to OpenSCAD's tree and echo output (same check as the corpus, run in the example's
//! directory); one **out** of it (it uses `hull`, `text`, `import`, ...) must fail with csgkit's
//! "unsupported construct" error, naming one of the constructs listed for it.

mod common;

use std::path::PathBuf;

use common::{Fixture, check_program, check_unsupported, csg_compare, report, root, scratch_dir};

/// One row of the README table.
struct Example {
    /// Path relative to `fixtures/openscad/examples`, e.g. `Old/example001.scad`.
    rel: String,
    in_subset: bool,
    /// The constructs that put it outside the subset.
    reasons: Vec<String>,
}

fn examples_dir() -> PathBuf {
    root().join("fixtures/openscad/examples")
}

fn classification() -> Vec<Example> {
    let readme = std::fs::read_to_string(examples_dir().join("README.md"))
        .expect("fixtures/openscad/examples/README.md (run scripts/regen-fixtures)");
    let mut v = Vec::new();
    for line in readme.lines() {
        let Some(row) = line.strip_prefix("| `") else {
            continue;
        };
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let rel = cells[0].trim_end_matches('`').to_string();
        let in_subset = match cells.get(1).copied() {
            Some("in") => true,
            Some("out") => false,
            other => panic!("README row for {rel}: bad classification {other:?}"),
        };
        let reasons = cells
            .get(2)
            .map(|c| {
                c.split(',')
                    .map(|s| s.trim().to_string())
                    .filter(|s| !s.is_empty())
                    .collect()
            })
            .unwrap_or_default();
        v.push(Example {
            rel,
            in_subset,
            reasons,
        });
    }
    v
}

#[test]
fn readme_lists_every_example() {
    let list = classification();
    assert!(!list.is_empty(), "README lists no examples");
    for e in &list {
        let p = examples_dir().join(&e.rel);
        assert!(
            p.exists(),
            "README lists {} but it is not in fixtures/openscad/examples",
            e.rel
        );
        assert_eq!(
            e.in_subset,
            e.reasons.is_empty(),
            "{}: an `out` example must say why",
            e.rel
        );
    }
    let ins = list.iter().filter(|e| e.in_subset).count();
    let summary = format!(
        "**{ins} examples in the subset, {} outside it**",
        list.len() - ins
    );
    let readme = std::fs::read_to_string(examples_dir().join("README.md")).unwrap();
    assert!(
        readme.contains(&summary),
        "README summary does not match its table ({summary})"
    );
}

#[test]
fn in_subset_examples_use_only_supported_nodes() {
    const UNSUPPORTED: [&str; 10] = [
        "hull",
        "minkowski",
        "offset",
        "projection",
        "text",
        "import",
        "surface",
        "resize",
        "roof",
        "fill",
    ];
    for e in classification().iter().filter(|e| e.in_subset) {
        let csg = examples_dir().join(&e.rel).with_extension("csg");
        let text =
            std::fs::read_to_string(&csg).unwrap_or_else(|_| panic!("missing {}", csg.display()));
        let tree =
            csg_compare::parse(&text).unwrap_or_else(|err| panic!("{}: {err}", csg.display()));
        for n in &tree {
            n.walk(&mut |node| {
                assert!(
                    !UNSUPPORTED.contains(&node.name.as_str()),
                    "{} is marked `in` but has {}()",
                    e.rel,
                    node.name
                )
            });
        }
    }
}

#[test]
fn examples_match_openscad_or_are_unsupported() {
    let out = scratch_dir("examples");
    let list = classification();
    let (mut in_pass, mut out_pass) = (0, 0);
    let (mut in_fail, mut out_fail) = (Vec::new(), Vec::new());
    for (i, e) in list.iter().enumerate() {
        let program = examples_dir().join(&e.rel);
        let name = program.file_stem().unwrap().to_string_lossy().into_owned();
        let tag = format!("{i:03}_{name}");
        if e.in_subset {
            let fixture = Fixture::new(program.parent().unwrap(), &name);
            match check_program(&program, &fixture, &out, &tag) {
                Ok(()) => in_pass += 1,
                Err(why) => in_fail.push((e.rel.clone(), why)),
            }
        } else {
            // It must fail, naming one of the constructs that put it outside the subset.
            let reasons: Vec<&str> = e.reasons.iter().map(String::as_str).collect();
            let result = check_unsupported(&program, &reasons, &out, &tag);
            match result {
                Ok(()) => out_pass += 1,
                Err(why) => out_fail.push((e.rel.clone(), why)),
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    let n_in = in_pass + in_fail.len();
    let n_out = out_pass + out_fail.len();
    eprintln!(
        "examples: {n_in} in the subset ({in_pass} match OpenSCAD), {n_out} outside it ({out_pass} fail with the unsupported-construct error)"
    );
    let mut failures = in_fail;
    failures.extend(
        out_fail
            .into_iter()
            .map(|(n, w)| (format!("{n} (outside the subset)"), w)),
    );
    report("examples", in_pass + out_pass, &failures);
}
