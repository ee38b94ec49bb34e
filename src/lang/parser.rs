//! Parser (placeholder: the parser work replaces this file).
use super::ast::Program;
use super::diag::Diagnostic;
use super::source::SourceMap;
use crate::span::FileId;
use std::path::PathBuf;

/// Where `include <…>`/`use <…>` look after the including file's directory.
#[derive(Debug, Clone, Default)]
pub struct ParseOptions {
    /// The library path (from `OPENSCADPATH`), searched in order.
    pub library_path: Vec<PathBuf>,
}

/// A parsed program with every diagnostic found (errors and warnings, in source order).
#[derive(Debug, Clone, Default)]
pub struct ParseOutput {
    pub program: Program,
    pub diagnostics: Vec<super::diag::Diagnostic>,
}

/// Parses the file `file` (already in `sources`); included and used files are loaded into
/// `sources` as they are found.
pub fn parse_program(_sources: &mut SourceMap, _file: FileId, _options: &ParseOptions) -> ParseOutput {
    let _ = Diagnostic::error("", None);
    ParseOutput::default()
}
