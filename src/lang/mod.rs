//! The model language: the OpenSCAD language as a conforming subset.
//!
//! `source` (files and line tables) → `lexer` → `parser` (→ `ast`, scopes as OpenSCAD's
//! parser builds them) → `eval` (values, scopes, builtins; → `csg::Tree`). `diag` holds the
//! errors and warnings. Reference: OpenSCAD's own sources, summarized in
//! `shared/reference/openscad-language.md`. This module knows nothing of meshing or rendering.

pub mod ast;
mod ast_print;
pub mod diag;
pub mod eval;
pub mod functions;
pub mod lexer;
pub mod parser;
pub mod source;
pub mod value;

use crate::csg::Tree;
use diag::Diagnostic;
use eval::{EvalOptions, Message};
use parser::ParseOptions;
use source::SourceMap;
use std::path::{Path, PathBuf};

/// How to find libraries and which limits to apply.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// Searched, in order, after the including file's directory (`OPENSCADPATH`).
    pub library_path: Vec<PathBuf>,
    pub eval: EvalOptions,
}

impl LoadOptions {
    /// Defaults, with the library path taken from the `OPENSCADPATH` environment variable.
    pub fn from_env() -> LoadOptions {
        let library_path = std::env::var_os("OPENSCADPATH")
            .map(|p| std::env::split_paths(&p).collect())
            .unwrap_or_default();
        LoadOptions {
            library_path,
            ..LoadOptions::default()
        }
    }
}

/// A loaded model: its sources, the evaluated tree, and what evaluation printed.
#[derive(Debug, Clone, Default)]
pub struct Model {
    pub sources: SourceMap,
    pub tree: Tree,
    /// Parse diagnostics first, then echo lines and evaluation diagnostics in order.
    pub messages: Vec<Message>,
    /// An error was reported: the tree is incomplete and must not be used.
    pub failed: bool,
}

impl Model {
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.messages.iter().filter_map(|m| match m {
            Message::Diagnostic(d) if d.is_error() => Some(d),
            _ => None,
        })
    }
}

/// The model file could not be read.
#[derive(Debug, thiserror::Error)]
#[error("cannot read {path}: {source}")]
pub struct ReadError {
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

/// Reads, parses and evaluates a model file (`.scad` or OpenSCAD's `.csg` export).
///
/// Runs on a thread of its own whose stack fits the evaluator's recursion limits.
pub fn load_file(path: &Path, options: &LoadOptions) -> Result<Model, ReadError> {
    let bytes = std::fs::read(path).map_err(|source| ReadError {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(load_source(path, lexer::decode_source(&bytes), options))
}

/// Parses and evaluates model text as if read from `path` (includes resolve from its directory).
pub fn load_source(path: &Path, text: String, options: &LoadOptions) -> Model {
    let path = path.to_path_buf();
    let options = options.clone();
    let run = std::thread::Builder::new()
        .name("csgkit-eval".into())
        .stack_size(eval::EVAL_STACK_BYTES)
        .spawn(move || load_here(path, text, options))
        .map(|h| h.join());
    match run {
        Ok(Ok(model)) => model,
        _ => Model {
            failed: true,
            messages: vec![Message::Diagnostic(Diagnostic::error(
                "internal error: evaluation stopped unexpectedly",
                None,
            ))],
            ..Model::default()
        },
    }
}

fn load_here(path: PathBuf, text: String, options: LoadOptions) -> Model {
    let csg_file = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csg"));
    let mut sources = SourceMap::new();
    let file = sources.add(path, text);
    let parse_options = ParseOptions {
        library_path: options.library_path.clone(),
    };
    let parsed = parser::parse_program(&mut sources, file, &parse_options);
    let mut messages: Vec<Message> = parsed
        .diagnostics
        .into_iter()
        .map(Message::Diagnostic)
        .collect();
    if messages
        .iter()
        .any(|m| matches!(m, Message::Diagnostic(d) if d.is_error()))
    {
        return Model {
            sources,
            tree: Tree::default(),
            messages,
            failed: true,
        };
    }
    let eval_options = EvalOptions {
        csg_file,
        ..options.eval
    };
    let evaluation = eval::evaluate(&parsed.program, &eval_options);
    messages.extend(evaluation.messages);
    Model {
        sources,
        tree: evaluation.tree,
        messages,
        failed: evaluation.failed,
    }
}
