//! The `csgkit` command line: parses arguments, calls the library, prints reports.
//! No geometry here.

use clap::{Parser, Subcommand, ValueEnum};
use csgkit::csg::lower;
use csgkit::io::atomic::write_atomic;
use csgkit::io::csg_text::{CsgDialect, write_csg};
use csgkit::io::tree_json::write_json;
use csgkit::lang::diag::Diagnostic;
use csgkit::lang::eval::Message;
use csgkit::lang::{LoadOptions, Model, load_file};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Constructive solid geometry in the OpenSCAD language.
///
/// csgkit reads models written in the OpenSCAD language (`.scad`, or OpenSCAD's own `.csg`
/// export) and evaluates them to a tree of primitives, transforms and booleans.
///
/// Exit codes: 0 success, 1 model error (syntax, evaluation, unsupported construct, I/O),
/// 2 usage error.
#[derive(Parser, Debug)]
#[command(name = "csgkit", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Evaluate a model and write its tree.
    ///
    /// Echo lines and warnings go to standard error as OpenSCAD prints them
    /// (`ECHO: …`, `WARNING: … in file NAME, line N`); errors with `file:line:column`
    /// and a caret under the place.
    Tree(TreeArgs),
}

#[derive(clap::Args, Debug)]
struct TreeArgs {
    /// The model file (`.scad` or `.csg`).
    model: PathBuf,
    /// Output format: `csg` is OpenSCAD's `.csg` export; `json` is the lowered tree
    /// (docs/tree-json.md): primitives with parameters and 4×4 matrices, booleans, attributes.
    #[arg(long, value_enum, default_value_t = Format::Csg)]
    format: Format,
    /// Layout of `--format csg`: as current OpenSCAD writes it, or as OpenSCAD 2021.01 does.
    #[arg(long, value_enum, default_value_t = Dialect::Current)]
    dialect: Dialect,
    /// Write the tree here instead of standard output (atomically: a temporary file,
    /// renamed when complete).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also write the ECHO/WARNING/ERROR lines to this file, as `openscad -o x.echo` does.
    #[arg(long, value_name = "FILE")]
    echo: Option<PathBuf>,
    /// Print nothing on standard error but errors.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Csg,
    Json,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Dialect {
    /// Current OpenSCAD.
    Current,
    /// OpenSCAD 2021.01 (Debian's package).
    #[value(name = "openscad2021")]
    OpenScad2021,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match cli.command {
        Command::Tree(args) => tree(&args),
    }
}

/// Loads a model and prints its messages; `None` (after printing why) if it failed.
fn load(path: &Path, quiet: bool, echo_file: Option<&Path>) -> Option<Model> {
    let model = match load_file(path, &LoadOptions::from_env()) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return None;
        }
    };
    let mut stderr = std::io::stderr().lock();
    let mut echo_lines = String::new();
    for m in &model.messages {
        let line = match m {
            Message::Echo(text) => format!("ECHO: {text}"),
            Message::Diagnostic(d) => d.openscad_line(&model.sources),
            Message::Raw(text) => text.clone(),
        };
        echo_lines.push_str(&line);
        echo_lines.push('\n');
        match m {
            Message::Diagnostic(d) if d.is_error() => {
                let _ = write!(stderr, "{}", d.report(&model.sources));
            }
            _ if quiet => {}
            _ => {
                let _ = writeln!(stderr, "{line}");
            }
        }
    }
    if let Some(Err(e)) = echo_file.map(|path| write_atomic(path, echo_lines.as_bytes())) {
        eprintln!("error: cannot write the echo file: {e}");
        return None;
    }
    (!model.failed).then_some(model)
}

fn tree(args: &TreeArgs) -> ExitCode {
    let Some(model) = load(&args.model, args.quiet, args.echo.as_deref()) else {
        return ExitCode::from(1);
    };
    let text = match args.format {
        Format::Csg => write_csg(
            &model.tree,
            match args.dialect {
                Dialect::Current => CsgDialect::Current,
                Dialect::OpenScad2021 => CsgDialect::OpenScad2021,
            },
        ),
        Format::Json => match lower::lower(&model.tree) {
            Ok(lowered) => write_json(&lowered),
            Err(e) => {
                let d = Diagnostic::error(e.message.clone(), Some(e.span));
                let d = match &e.help {
                    Some(h) => d.with_help(h.clone()),
                    None => d,
                };
                eprint!("{}", d.report(&model.sources));
                return ExitCode::from(1);
            }
        },
    };
    emit(args.output.as_deref(), text.as_bytes())
}

/// Writes to the file (atomically) or to standard output.
fn emit(output: Option<&Path>, bytes: &[u8]) -> ExitCode {
    let result = match output {
        Some(path) => write_atomic(path, bytes),
        None => std::io::stdout().lock().write_all(bytes),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write output: {e}");
            ExitCode::from(1)
        }
    }
}
