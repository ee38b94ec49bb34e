//! Shared helpers for the conformance tests (`tests/conformance.rs`, `tests/examples.rs`): running the
//! `csgkit` binary on a program and comparing its outputs with OpenSCAD's stored fixtures.
#![allow(dead_code)]

pub mod csg_compare;

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How long one csgkit run may take before it counts as a hang.
pub const RUN_TIMEOUT: Duration = Duration::from_secs(60);

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The csgkit binary under test.
pub fn csgkit() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_csgkit"))
}

/// A fresh scratch directory for one test binary's outputs.
pub fn scratch_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("csgkit-{tag}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// The `.scad` files directly in `dir`, sorted by name.
pub fn scad_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "scad"))
        .collect();
    v.sort();
    v
}

/// The result of one csgkit run.
pub struct RunOutput {
    /// The exit code, or `None` if it was killed (timeout or signal).
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub timed_out: bool,
    pub elapsed: Duration,
}

impl RunOutput {
    /// The first few lines of stderr, indented, for a failure report.
    pub fn stderr_excerpt(&self) -> String {
        let lines: Vec<&str> = self.stderr.lines().take(12).collect();
        if lines.is_empty() {
            return "      (stderr is empty)".into();
        }
        lines
            .iter()
            .map(|l| format!("      | {l}"))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// Run csgkit with `args` in `cwd`, killing it after [`RUN_TIMEOUT`].
pub fn run_csgkit(args: &[&str], cwd: &Path) -> RunOutput {
    let start = Instant::now();
    let mut child = Command::new(csgkit())
        .args(args)
        .current_dir(cwd)
        .env_remove("OPENSCADPATH")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", csgkit().display()));
    // Drain the pipes on threads so a chatty child cannot block on a full pipe.
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let out_t = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = out.read_to_end(&mut v);
        v
    });
    let err_t = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = err.read_to_end(&mut v);
        v
    });
    let mut timed_out = false;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if start.elapsed() > RUN_TIMEOUT => {
                let _ = child.kill();
                timed_out = true;
                break child.wait().ok();
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let stdout = String::from_utf8_lossy(&out_t.join().unwrap_or_default()).into_owned();
    let stderr = String::from_utf8_lossy(&err_t.join().unwrap_or_default()).into_owned();
    RunOutput {
        code: if timed_out {
            None
        } else {
            status.and_then(|s| s.code())
        },
        stdout,
        stderr,
        timed_out,
        elapsed: start.elapsed(),
    }
}

/// Compare echo outputs line by line; `Err` describes the first difference with some context.
pub fn compare_echo(expected: &str, actual: &str) -> Result<(), String> {
    let e: Vec<&str> = expected.lines().collect();
    let a: Vec<&str> = actual.lines().collect();
    if e == a {
        return Ok(());
    }
    let first = e
        .iter()
        .zip(&a)
        .position(|(x, y)| x != y)
        .unwrap_or(e.len().min(a.len()));
    let mut s = format!(
        "echo output differs at line {} ({} lines expected, {} written)",
        first + 1,
        e.len(),
        a.len()
    );
    let from = first.saturating_sub(2);
    for i in from..(first + 3).min(e.len().max(a.len())) {
        let x = e.get(i).copied();
        let y = a.get(i).copied();
        let mark = if x == y { ' ' } else { '!' };
        match (x, y) {
            (Some(x), Some(y)) if x == y => {
                s.push_str(&format!("\n     {mark} {:>4}   {x}", i + 1))
            }
            _ => {
                s.push_str(&format!(
                    "\n     {mark} {:>4} - {}",
                    i + 1,
                    x.unwrap_or("<no line>")
                ));
                s.push_str(&format!(
                    "\n     {mark} {:>4} + {}",
                    i + 1,
                    y.unwrap_or("<no line>")
                ));
            }
        }
    }
    Err(s)
}

/// Where a program's OpenSCAD outputs are stored.
pub struct Fixture {
    pub echo: PathBuf,
    pub csg: PathBuf,
    /// Present only if OpenSCAD failed on the program.
    pub exit: PathBuf,
}

impl Fixture {
    /// The fixture files `DIR/NAME.{echo,csg,exit}`.
    pub fn new(dir: &Path, name: &str) -> Self {
        Fixture {
            echo: dir.join(format!("{name}.echo")),
            csg: dir.join(format!("{name}.csg")),
            exit: dir.join(format!("{name}.exit")),
        }
    }
}

/// Run `csgkit tree NAME.scad --format csg --dialect openscad2021 -o OUT.csg --echo OUT.echo` in the
/// program's directory and compare both outputs with the fixture. `Err` is a multi-line report.
pub fn check_program(
    program: &Path,
    fixture: &Fixture,
    out_dir: &Path,
    tag: &str,
) -> Result<(), String> {
    let dir = program.parent().expect("program dir");
    let file = program
        .file_name()
        .expect("program name")
        .to_string_lossy()
        .into_owned();
    let out_csg = out_dir.join(format!("{tag}.csg"));
    let out_echo = out_dir.join(format!("{tag}.echo"));
    let _ = fs::remove_file(&out_csg);
    let _ = fs::remove_file(&out_echo);
    let expected_echo = fs::read_to_string(&fixture.echo).map_err(|e| {
        format!(
            "missing fixture {} ({e}); run scripts/regen-fixtures",
            fixture.echo.display()
        )
    })?;
    let openscad_failed = fixture.exit.exists();

    let run = run_csgkit(
        &[
            "tree",
            &file,
            "--format",
            "csg",
            "--dialect",
            "openscad2021",
            "-o",
            &out_csg.to_string_lossy(),
            "--echo",
            &out_echo.to_string_lossy(),
        ],
        dir,
    );
    if run.timed_out {
        return Err(format!("csgkit did not finish within {:?}", RUN_TIMEOUT));
    }
    let mut problems = Vec::new();
    match (openscad_failed, run.code) {
        (false, Some(0)) | (true, Some(1)) => {}
        (false, code) => problems.push(format!(
            "csgkit exited with {code:?}, OpenSCAD succeeded; stderr:\n{}",
            run.stderr_excerpt()
        )),
        (true, code) => problems.push(format!(
            "OpenSCAD failed on this program ({}), so csgkit must exit with 1, but it exited with {code:?}",
            fs::read_to_string(&fixture.exit).unwrap_or_default().trim().replace('\n', ", ")
        )),
    }
    match fs::read_to_string(&out_echo) {
        Ok(actual) => {
            if let Err(e) = compare_echo(&expected_echo, &actual) {
                problems.push(e);
            }
        }
        Err(_) => problems.push(format!(
            "csgkit wrote no echo file ({})",
            out_echo.display()
        )),
    }
    if !openscad_failed {
        let expected_csg = fs::read_to_string(&fixture.csg).map_err(|e| {
            format!(
                "missing fixture {} ({e}); run scripts/regen-fixtures",
                fixture.csg.display()
            )
        })?;
        match fs::read_to_string(&out_csg) {
            Ok(actual) => {
                if let Err(e) = csg_compare::compare_csg_text(&expected_csg, &actual) {
                    problems.push(e);
                }
            }
            Err(_) => problems.push(format!("csgkit wrote no .csg file ({})", out_csg.display())),
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n    "))
    }
}

/// Run a program that is outside csgkit's subset and require the "unsupported construct" error:
/// exit code 1, and stderr mentioning "unsupported" and at least one of `constructs` (if any are given).
pub fn check_unsupported(
    program: &Path,
    constructs: &[&str],
    out_dir: &Path,
    tag: &str,
) -> Result<(), String> {
    let dir = program.parent().expect("program dir");
    let file = program
        .file_name()
        .expect("program name")
        .to_string_lossy()
        .into_owned();
    let out_csg = out_dir.join(format!("{tag}.csg"));
    let run = run_csgkit(
        &[
            "tree",
            &file,
            "--format",
            "csg",
            "-o",
            &out_csg.to_string_lossy(),
        ],
        dir,
    );
    if run.timed_out {
        return Err(format!("csgkit did not finish within {:?}", RUN_TIMEOUT));
    }
    let stderr = run.stderr.to_lowercase();
    let mut problems = Vec::new();
    if run.code != Some(1) {
        problems.push(format!("expected exit code 1, got {:?}", run.code));
    }
    if !stderr.contains("unsupported") {
        problems.push("stderr does not mention \"unsupported\"".to_string());
    }
    if !constructs.is_empty()
        && !constructs
            .iter()
            .any(|c| stderr.contains(&c.to_lowercase()))
    {
        problems.push(format!(
            "stderr names none of the constructs {constructs:?}"
        ));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}; stderr:\n{}",
            problems.join("; "),
            run.stderr_excerpt()
        ))
    }
}

/// Print a summary and panic listing every failure, if there are any.
pub fn report(what: &str, passed: usize, failures: &[(String, String)]) {
    let total = passed + failures.len();
    eprintln!("{what}: {passed}/{total} pass");
    if failures.is_empty() {
        return;
    }
    let mut s = format!("{what}: {} of {total} failed:\n", failures.len());
    for (name, why) in failures {
        s.push_str(&format!("\n  {name}:\n    {why}\n"));
    }
    s.push_str(&format!(
        "\n{what}: {passed}/{total} pass, {} fail",
        failures.len()
    ));
    panic!("{s}");
}
