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
