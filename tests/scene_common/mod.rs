//! For `tests/scene.rs`: a stripper that removes the scene description from a model's text
//! (`light(...)` and `camera(...)` statements, top-level `$vp*` assignments, `$material`-style
//! arguments), and the checks that the bundled models' geometry does not depend on it, under
//! OpenSCAD and under `csgkit tree`.

use super::common::{csg_compare, root, run_csgkit, scad_files, scratch_dir};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The `$` arguments of the scene description.
const MATERIAL_ATTRS: &[&str] = &[
    "$material",
    "$roughness",
    "$tint",
    "$ior",
    "$absorption_distance",
    "$absorption",
    "$radiance",
];
const STATEMENTS: &[&str] = &["light", "camera"];
const VIEWPORT: &[&str] = &["$vpt", "$vpr", "$vpd", "$vpf"];

/// What a byte of the source is: code, or inside a string or comment.
fn code_mask(src: &[u8]) -> Vec<bool> {
    let mut mask = vec![true; src.len()];
    let mut i = 0;
    while i < src.len() {
        let start = i;
        match (src[i], src.get(i + 1).copied()) {
            (b'"', _) => {
                i += 1;
                while i < src.len() && src[i] != b'"' {
                    i += if src[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            (b'/', Some(b'/')) => {
                while i < src.len() && src[i] != b'\n' {
                    i += 1;
                }
            }
            (b'/', Some(b'*')) => {
                i += 2;
                while i + 1 < src.len() && !(src[i] == b'*' && src[i + 1] == b'/') {
                    i += 1;
                }
                i += 2;
            }
            _ => {
                i += 1;
                continue;
            }
        }
        let end = i.min(src.len());
        mask[start..end].iter_mut().for_each(|m| *m = false);
        i = end;
    }
    mask
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_' || c == b'$'
}

/// The end (exclusive) of the expression starting at `i`: the next `,` `)` `;` at depth 0.
fn expr_end(src: &[u8], code: &[bool], mut i: usize) -> usize {
    let mut depth = 0i32;
    while i < src.len() {
        if code[i] {
            match src[i] {
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' if depth == 0 => return i,
                b')' | b']' | b'}' => depth -= 1,
                b',' | b';' if depth == 0 => return i,
                _ => {}
            }
        }
        i += 1;
    }
    i
}

/// The `)` that closes the `(` at `open`.
fn matching_paren(src: &[u8], code: &[bool], open: usize) -> usize {
    let mut depth = 0i32;
    for (j, &c) in src.iter().enumerate().skip(open) {
        if !code[j] {
            continue;
        }
        match c {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => {
                depth -= 1;
                if depth == 0 {
                    return j;
                }
            }
            _ => {}
        }
    }
    src.len()
}

fn skip_ws(src: &[u8], code: &[bool], mut i: usize) -> usize {
    while i < src.len() && code[i] && src[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// The previous code byte that is not whitespace.
fn prev_significant(src: &[u8], code: &[bool], i: usize) -> Option<u8> {
    (0..i)
        .rev()
        .find(|&j| code[j] && !src[j].is_ascii_whitespace())
        .map(|j| src[j])
}

/// The model's text without its scene description (see the module documentation).
pub fn strip_scene(text: &str) -> String {
    let src = text.as_bytes();
    let mut code = code_mask(src);
    let mut cut: Vec<(usize, usize)> = Vec::new();
    let mut depth = 0i32;
    let mut i = 0;
    while i < src.len() {
        if !code[i] {
            i += 1;
            continue;
        }
        match src[i] {
            b'(' | b'[' => depth += 1,
            b')' | b']' => depth -= 1,
            _ => {}
        }
        let starts_word = is_ident(src[i]) && (i == 0 || !is_ident(src[i - 1]));
        if !starts_word {
            i += 1;
            continue;
        }
        let mut end = i;
        while end < src.len() && is_ident(src[end]) {
            end += 1;
        }
        let word = &text[i..end];
        let statement_start = matches!(
            prev_significant(src, &code, i),
            None | Some(b';' | b'{' | b'}' | b')')
        );
        let after = skip_ws(src, &code, end);
        if depth == 0
            && statement_start
            && STATEMENTS.contains(&word)
            && src.get(after) == Some(&b'(')
        {
            // The call, to its `;`, and the spaces after it.
            let close = matching_paren(src, &code, after);
            let semi = expr_end(src, &code, close + 1);
            let stop = skip_spaces(src, semi + 1);
            cut.push((i, stop));
            i = stop;
            continue;
        }
        if depth == 0
            && statement_start
            && VIEWPORT.contains(&word)
            && src.get(after) == Some(&b'=')
        {
            let semi = expr_end(src, &code, after + 1);
            let stop = skip_spaces(src, semi + 1);
            cut.push((i, stop));
            i = stop;
            continue;
        }
        if depth > 0 && MATERIAL_ATTRS.contains(&word) && src.get(after) == Some(&b'=') {
            let stop = expr_end(src, &code, after + 1);
            let range = match prev_significant(src, &code, i) {
                // `f(a, $m = x)`: from the comma before.
                Some(b',') => {
                    let comma = (0..i).rev().find(|&j| code[j] && src[j] == b',').unwrap();
                    (comma, stop)
                }
                // `f($m = x, a)`: with the comma and spaces after.
                _ if src.get(stop) == Some(&b',') => (i, skip_ws(src, &code, stop + 1)),
                // `f($m = x)`.
                _ => (i, stop),
            };
            // What is cut is no longer code: a following `$n = y` sees what precedes the cut.
            code[range.0..range.1].iter_mut().for_each(|c| *c = false);
            cut.push(range);
            i = range.1.max(stop);
            continue;
        }
        i = end;
    }
    cut.sort();
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for (a, b) in cut {
        out.push_str(&text[at..a]);
        at = b;
    }
    out.push_str(&text[at..]);
    out
}

fn skip_spaces(src: &[u8], mut i: usize) -> usize {
    while i < src.len() && (src[i] == b' ' || src[i] == b'\t') {
        i += 1;
    }
    i
}

/// The models, copied into `DIR/original/` and, stripped, into `DIR/stripped/` (so that
/// files they include resolve the same way in both).
fn copies(tag: &str) -> (Vec<String>, PathBuf, PathBuf) {
    let dir = scratch_dir(tag);
    let (orig, stripped) = (dir.join("original"), dir.join("stripped"));
    std::fs::create_dir_all(&orig).unwrap();
    std::fs::create_dir_all(&stripped).unwrap();
    let mut names = Vec::new();
    let mut with_scene = Vec::new();
    for p in scad_files(&root().join("models")) {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&p).unwrap();
        let bare = strip_scene(&text);
        if bare != text {
            with_scene.push(name.clone());
        }
        std::fs::write(orig.join(&name), &text).unwrap();
        std::fs::write(stripped.join(&name), &bare).unwrap();
        names.push(name);
    }
    for m in [
        "cornell.scad",
        "metal-dice.scad",
        "glass-lens.scad",
        "showcase.scad",
    ] {
        assert!(
            with_scene.iter().any(|n| n == m),
            "models/{m} should exist and have a scene description; models with one: {with_scene:?}"
        );
    }
    (names, orig, stripped)
}

fn openscad_csg(dir: &Path, name: &str, out: &Path) -> String {
    let status = Command::new("openscad")
        .arg("-o")
        .arg(out)
        .arg(name)
        .current_dir(dir)
        .env_remove("OPENSCADPATH")
        .env_remove("DISPLAY")
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run `openscad` ({e}): this test needs OpenSCAD 2021.01 on the PATH \
                 (Debian/Ubuntu: apt-get install -y openscad)"
            )
        });
    assert!(
        status.status.success(),
        "openscad failed on {}: {}",
        dir.join(name).display(),
        String::from_utf8_lossy(&status.stderr)
    );
    std::fs::read_to_string(out).unwrap()
}

/// OpenSCAD exports the same tree for every model with and without its scene description.
pub fn check_models_with_openscad() {
    let (names, orig, stripped) = copies("scene-openscad");
    for name in &names {
        let a = openscad_csg(&orig, name, &orig.join(format!("{name}.csg")));
        let b = openscad_csg(&stripped, name, &stripped.join(format!("{name}.csg")));
        assert!(
            !a.trim().is_empty(),
            "{name}: OpenSCAD exported no geometry"
        );
        csg_compare::compare_csg_text(&b, &a).unwrap_or_else(|e| {
            panic!("models/{name}: the scene statements change OpenSCAD's tree:\n{e}")
        });
    }
}

/// `csgkit tree` writes the same `.csg` for every model with and without its scene
/// description, and does not warn about `light`/`camera` as OpenSCAD does.
pub fn check_models_with_csgkit() {
    let (names, orig, stripped) = copies("scene-csgkit");
    for name in &names {
        let a = run_csgkit(&["tree", name], &orig);
        let b = run_csgkit(&["tree", name], &stripped);
        assert_eq!(a.code, Some(0), "{name}: {}", a.stderr);
        assert_eq!(b.code, Some(0), "{name}: {}", b.stderr);
        assert_eq!(
            a.stdout, b.stdout,
            "models/{name}: csgkit tree output changed by the scene"
        );
        assert!(
            !a.stderr.contains("Ignoring unknown module"),
            "models/{name}: csgkit warns about a scene statement: {}",
            a.stderr
        );
    }
}
