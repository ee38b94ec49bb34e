//! The token stream the parser reads: lexers of the file and of the files it includes,
//! spliced textually as OpenSCAD's lexer does (`include <f>` pushes the file's buffer, so an
//! include may appear anywhere, even inside an expression), with a small lookahead buffer.
//!
//! Tokens of an included file carry spans into that file. A file that is already being
//! included (a cycle) is refused with OpenSCAD's "Can't open include file" warning. This
//! module knows tokens and files, not grammar.

use super::files::Session;
use crate::lang::diag::Diagnostic;
use crate::lang::lexer::{Lexer, Token, TokenKind};
use crate::span::{FileId, Span};
use std::collections::VecDeque;
use std::path::PathBuf;

/// Deepest chain of nested includes.
const MAX_INCLUDE_DEPTH: usize = 100;
/// Most tokens taken from included files for one parse (guards against include bombs).
const MAX_INCLUDED_TOKENS: usize = 20_000_000;

struct Frame {
    lexer: Lexer,
    file: FileId,
    canon: PathBuf,
}

pub(super) struct Cursor {
    frames: Vec<Frame>,
    buf: VecDeque<Token>,
    /// Sequence number of `buf[0]` in the whole stream.
    seq: u64,
    included_tokens: usize,
    done: bool,
    eof: Token,
    scratch: Vec<Diagnostic>,
    /// Lexer and include diagnostics keyed by the sequence number of the next token.
    pub lex_diags: Vec<(u64, Diagnostic)>,
}

impl Cursor {
    pub fn new(sess: &mut Session, file: FileId) -> Cursor {
        let text = sess.text(file);
        let canon = sess.canon_of(file);
        let end = text.len();
        Cursor {
            frames: vec![Frame {
                lexer: Lexer::new(file, text),
                file,
                canon,
            }],
            buf: VecDeque::new(),
            seq: 0,
            included_tokens: 0,
            done: false,
            eof: Token {
                kind: TokenKind::Eof,
                span: Span::new(file, end, end),
                newline_before: true,
            },
            scratch: Vec::new(),
            lex_diags: Vec::new(),
        }
    }

    pub fn seq(&self) -> u64 {
        self.seq
    }

    /// The `n`-th token ahead (call [`Cursor::fill`] first); end of file past the end.
    pub fn peek(&self, n: usize) -> &Token {
        self.buf.get(n).unwrap_or(&self.eof)
    }

    pub fn bump(&mut self) -> Token {
        match self.buf.pop_front() {
            Some(t) => {
                self.seq += 1;
                t
            }
            None => self.eof.clone(),
        }
    }

    /// Makes sure `n + 1` tokens are buffered (or the end is reached).
    pub fn fill(&mut self, sess: &mut Session, n: usize) {
        while self.buf.len() <= n && !self.done {
            self.pull(sess);
        }
    }

    fn pull(&mut self, sess: &mut Session) {
        let Some(top) = self.frames.last_mut() else {
            self.done = true;
            return;
        };
        let t = top.lexer.next_token(&mut self.scratch);
        let key = self.seq + self.buf.len() as u64;
        for d in self.scratch.drain(..) {
            self.lex_diags.push((key, d));
        }
        match t.kind {
            TokenKind::Eof if self.frames.len() > 1 => {
                self.frames.pop();
            }
            TokenKind::Eof => {
                self.eof = t.clone();
                self.buf.push_back(t);
                self.done = true;
            }
            TokenKind::Include(ref path) => {
                let path = path.clone();
                self.include(sess, &path, t.span, key);
            }
            _ => {
                if self.frames.len() > 1 {
                    self.included_tokens += 1;
                    if self.included_tokens > MAX_INCLUDED_TOKENS {
                        let d = Diagnostic::error("too much included text", Some(t.span))
                            .with_label(format!(
                                "more than {MAX_INCLUDED_TOKENS} tokens come from included files"
                            ))
                            .with_help(
                                "a file is probably included many times over; parsing stopped",
                            );
                        self.lex_diags.push((key, d));
                        self.frames.truncate(1);
                        self.done = true;
                        let end = self.eof.span;
                        self.buf.push_back(Token {
                            kind: TokenKind::Eof,
                            span: end,
                            newline_before: true,
                        });
                        return;
                    }
                }
                self.buf.push_back(t);
            }
        }
    }

    fn include(&mut self, sess: &mut Session, path: &str, span: Span, key: u64) {
        if self.frames.len() > MAX_INCLUDE_DEPTH {
            let d = Diagnostic::error("include nesting too deep", Some(span))
                .with_label(format!("more than {MAX_INCLUDE_DEPTH} nested includes"))
                .with_help("files that include each other in a long chain are not supported");
            self.lex_diags.push((key, d));
            return;
        }
        let from = self.frames.last().map(|f| f.file).unwrap_or_default();
        // OpenSCAD refuses files that are open in the include stack (the file being parsed
        // itself is read from a buffer, so it does not count).
        let open: Vec<PathBuf> = self.frames[1..].iter().map(|f| f.canon.clone()).collect();
        let loaded = sess
            .resolve(from, path, &open)
            .and_then(|canon| sess.load(&canon).map(|id| (canon, id)));
        match loaded {
            Some((canon, id)) => {
                let text = sess.text(id);
                self.frames.push(Frame {
                    lexer: Lexer::new(id, text),
                    file: id,
                    canon,
                });
            }
            None => {
                let d = Diagnostic::warning(format!("Can't open include file '{path}'."), None)
                    .with_help(sess.search_help(from, path));
                self.lex_diags.push((key, d));
            }
        }
    }
}
