//! The parser: tokens → [`Program`], by hand-written recursive descent with OpenSCAD's exact
//! precedence and associativity, building [`Scope`](super::ast::Scope)s the way OpenSCAD's
//! `parser.y` does (reference: `shared/reference/openscad-language.md` §1.2 and §1.4, checked
//! against OpenSCAD 2021.01).
//!
//! Layout: this file holds the public API and the token-level helpers shared by
//! `parser/expr.rs` (expressions, list comprehensions) and `parser/stmt.rs` (statements,
//! scopes, reassignment warnings); `parser/cursor.rs` splices `include <…>` files into the
//! token stream; `parser/files.rs` finds, loads and caches included and used files.
//! It produces syntax only: it knows nothing of values, evaluation or geometry.
//!
//! Limits: nesting (brackets, blocks, prefix operators, chained instantiations) is capped at
//! [`MAX_DEPTH`] levels and expression trees at [`MAX_HEIGHT`], after which parsing stops
//! with "nesting too deep"; after [`MAX_ERRORS`] errors it stops too. Recursion is bounded by
//! these (about 2 KiB of stack per level optimized, 5 KiB unoptimized), and
//! every loop over tokens consumes at least one token, so any input ends quickly.

mod cursor;
mod expr;
mod files;
mod stmt;
#[cfg(test)]
mod tests;

use super::ast::Program;
use super::diag::Diagnostic;
use super::lexer::{Token, TokenKind, show_char};
use super::source::SourceMap;
use crate::span::{FileId, Span};
use cursor::Cursor;
use files::Session;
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

/// Deepest nesting accepted: brackets, blocks, prefix operators, chained instantiations
/// and the like (the parser's recursion).
pub const MAX_DEPTH: u32 = 1000;
/// Tallest expression tree accepted. Long operator chains (`1+1+…`) are read in a loop,
/// but every later walk of the tree (evaluation, printing, and the derived `Clone`,
/// `PartialEq`, `Debug` and `Drop`) recurses; at this height they all fit in an ordinary
/// 2 MiB thread stack even unoptimized.
pub const MAX_HEIGHT: u32 = 1000;
/// The parser gives up on a file after this many errors.
pub const MAX_ERRORS: usize = 20;

/// Parses the file `file` (already in `sources`); included and used files are loaded into
/// `sources` as they are found.
pub fn parse_program(sources: &mut SourceMap, file: FileId, options: &ParseOptions) -> ParseOutput {
    let mut session = Session::new(sources, options, file);
    let program = session.parse_file(file);
    ParseOutput {
        program,
        diagnostics: session.diagnostics,
    }
}

/// Parses `text` as a file named `name` (relative `include`/`use` paths start from the
/// current directory); for tests and tools.
pub fn parse_text(name: &str, text: &str) -> (SourceMap, ParseOutput) {
    let mut sources = SourceMap::new();
    let id = sources.add(PathBuf::from(name), text.to_string());
    let out = parse_program(&mut sources, id, &ParseOptions::default());
    (sources, out)
}

/// An error was reported and the caller should unwind to a recovery point.
#[derive(Debug)]
struct Fail;

type PResult<T> = Result<T, Fail>;

/// The parser of one file (with the files it includes).
struct Parser<'p, 'a> {
    sess: &'p mut Session<'a>,
    cur: Cursor,
    /// Parser diagnostics keyed by the sequence number of the token they were found at.
    diags: Vec<(u64, Diagnostic)>,
    errors: usize,
    depth: u32,
    aborted: bool,
    /// An EOT token was seen: later reassignments come from the command line (no warning).
    file_ended: bool,
    /// Span of the last consumed token.
    prev: Span,
    /// Canonical paths of the `use`d libraries, in order, without duplicates.
    uses: Vec<PathBuf>,
    eof: Token,
}

impl<'p, 'a> Parser<'p, 'a> {
    fn new(sess: &'p mut Session<'a>, file: FileId) -> Self {
        let cur = Cursor::new(sess, file);
        let eof = Token {
            kind: TokenKind::Eof,
            span: Span::new(file, 0, 0),
            newline_before: true,
        };
        Parser {
            sess,
            cur,
            diags: Vec::new(),
            errors: 0,
            depth: 0,
            aborted: false,
            file_ended: false,
            prev: Span::new(file, 0, 0),
            uses: Vec::new(),
            eof,
        }
    }

    /// The diagnostics of lexer and parser, in the order of the tokens they concern.
    fn take_diagnostics(&mut self) -> Vec<Diagnostic> {
        let mut all = std::mem::take(&mut self.cur.lex_diags);
        all.append(&mut self.diags);
        all.sort_by_key(|(k, _)| *k);
        all.into_iter().map(|(_, d)| d).collect()
    }

    // ---- tokens ----

    fn tok_at(&mut self, n: usize) -> &Token {
        if self.aborted {
            return &self.eof;
        }
        self.cur.fill(self.sess, n);
        self.cur.peek(n)
    }

    fn tok(&mut self) -> &Token {
        self.tok_at(0)
    }

    fn kind(&mut self) -> &TokenKind {
        &self.tok_at(0).kind
    }

    fn kind_at(&mut self, n: usize) -> &TokenKind {
        &self.tok_at(n).kind
    }

    fn span(&mut self) -> Span {
        self.tok().span
    }

    /// Whether the current token is of `k`'s kind (payloads are not compared).
    fn at(&mut self, k: &TokenKind) -> bool {
        std::mem::discriminant(self.kind()) == std::mem::discriminant(k)
    }

    fn bump(&mut self) -> Token {
        if self.aborted {
            return self.eof.clone();
        }
        self.cur.fill(self.sess, 0);
        let t = self.cur.bump();
        if t.kind != TokenKind::Eof {
            self.prev = t.span;
        }
        t
    }

    fn eat(&mut self, k: &TokenKind) -> bool {
        if self.at(k) {
            self.bump();
            true
        } else {
            false
        }
    }

    /// Consumes `k` or reports "expected `k`".
    fn expect(&mut self, k: &TokenKind) -> PResult<Span> {
        if self.at(k) {
            Ok(self.bump().span)
        } else {
            Err(self.fail(format!("expected `{}`", k.text())))
        }
    }

    /// Position of the current token in the whole (spliced) stream.
    fn seq(&self) -> u64 {
        self.cur.seq()
    }

    // ---- diagnostics ----

    fn report(&mut self, d: Diagnostic) {
        let is_error = d.is_error();
        let key = self.seq();
        self.diags.push((key, d));
        if is_error {
            self.errors += 1;
            if self.errors >= MAX_ERRORS && !self.aborted {
                let span = self.span();
                self.diags.push((
                    key,
                    Diagnostic::error(
                        format!("too many errors ({MAX_ERRORS}); parsing stopped"),
                        Some(span),
                    )
                    .with_label("stopped here"),
                ));
                self.aborted = true;
            }
        }
    }

    /// Reports a syntax error at the current token: `label` says what was expected.
    #[cold]
    fn fail(&mut self, label: impl Into<String>) -> Fail {
        self.fail_help(label, None)
    }

    #[cold]
    #[inline(never)]
    fn fail_help(&mut self, label: impl Into<String>, help: Option<String>) -> Fail {
        let span = self.span();
        self.fail_at(span, label, help)
    }

    /// Reports a syntax error at `span`, or about the current token if it is a bad character.
    #[cold]
    #[inline(never)]
    fn fail_at(&mut self, span: Span, label: impl Into<String>, help: Option<String>) -> Fail {
        if self.aborted {
            return Fail;
        }
        let t = self.tok().clone();
        // An unterminated string or comment already took the rest of the file and was
        // reported by the lexer; "expected ..." at the end of the file would only repeat it.
        if t.kind == TokenKind::Eof
            && self
                .cur
                .lex_diags
                .iter()
                .any(|(_, d)| d.is_error() && d.message.starts_with("unterminated"))
        {
            return Fail;
        }
        let d = match t.kind {
            TokenKind::Error(c) => {
                let help = if c == '\'' {
                    "strings are written in double quotes: \"...\""
                } else if c.is_ascii() {
                    "this character has no meaning in OpenSCAD outside strings and comments"
                } else {
                    "identifiers are ASCII only; other characters may appear only in strings and comments"
                };
                Diagnostic::error("syntax error", Some(t.span))
                    .with_label(format!("unexpected character {}", show_char(c)))
                    .with_help(help)
            }
            _ => {
                let d = Diagnostic::error("syntax error", Some(span)).with_label(label);
                match help {
                    Some(h) => d.with_help(h),
                    None => d,
                }
            }
        };
        self.report(d);
        Fail
    }

    // ---- nesting ----

    /// Enters one level of nesting; past [`MAX_DEPTH`] reports and stops parsing.
    fn enter(&mut self) -> PResult<()> {
        if self.aborted {
            return Err(Fail);
        }
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            self.depth -= 1;
            return Err(self.too_deep());
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }

    #[cold]
    #[inline(never)]
    fn too_deep(&mut self) -> Fail {
        if !self.aborted {
            let span = self.span();
            let label = if self.depth >= MAX_DEPTH {
                format!("more than {MAX_DEPTH} levels of nesting here")
            } else {
                format!("the expression is more than {MAX_HEIGHT} operations deep here")
            };
            self.report(
                Diagnostic::error("nesting too deep", Some(span))
                    .with_label(label)
                    .with_help(
                        "split the expression or block into smaller parts (intermediate variables, \
                         functions or modules); parsing stopped",
                    ),
            );
            self.aborted = true;
        }
        Fail
    }
}
