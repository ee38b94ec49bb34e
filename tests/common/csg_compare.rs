//! A small, independent reader for OpenSCAD's exported `.csg` text and a structural comparison of two
//! such trees.
//!
//! This deliberately does not use csgkit's own parser: the conformance tests must not trust the code
//! they check. The format is the one `openscad -o x.csg` writes (see
//! `reference/openscad-language.md` §3):
//!
//! ```text
//! file   := node*
//! node   := modifier* NAME '(' [arg (',' arg)*] ')' ( ';' | '{' node* '}' )
//! arg    := [NAME '='] value
//! value  := NUMBER | ('-'|'+') value | STRING | true | false | undef | inf | nan | IDENT
//!         | '[' [value (',' value)*] ']' | '[' value ':' value [':' value] ']'
//! modifier := '%' | '#' | '!' | '*'
//! ```
//!
//! Numbers may be `-0`, `1e+06`, `1e-7`, `inf`, `-inf`, `nan` or `-nan`. Two trees are equal when they
//! have the same node names, modifiers and argument names, and their values are equal, numbers within
//! [`REL_TOL`] relative plus [`ABS_TOL`] absolute, or at most one unit apart in the format's 6th
//! significant digit (NaN equals NaN, `-0` equals `0`). See [`numbers_close`].

use std::collections::BTreeSet;
use std::fmt;

/// Relative tolerance for numbers (the `.csg` format itself only keeps 6 significant digits).
pub const REL_TOL: f64 = 1e-6;
/// Absolute tolerance, for tiny residues such as `2.71051e-14` against `0`.
pub const ABS_TOL: f64 = 1e-12;

/// An argument value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Num(f64),
    Bool(bool),
    Str(String),
    Undef,
    Vector(Vec<Value>),
    Range(Box<Value>, Box<Value>, Option<Box<Value>>),
    /// An identifier other than `true false undef inf nan` (OpenSCAD would warn; we keep the name).
    Ident(String),
    /// Unary minus applied to something that is not a number (kept for faithful comparison).
    Neg(Box<Value>),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Num(n) => {
                if n.is_nan() {
                    write!(f, "nan")
                } else if n.is_infinite() {
                    write!(f, "{}", if *n > 0.0 { "inf" } else { "-inf" })
                } else {
                    write!(f, "{n}")
                }
            }
            Value::Bool(b) => write!(f, "{b}"),
            Value::Str(s) => write!(f, "{s:?}"),
            Value::Undef => write!(f, "undef"),
            Value::Vector(v) => {
                write!(f, "[")?;
                for (i, x) in v.iter().enumerate() {
                    if i > 0 {
                        write!(f, ", ")?;
                    }
                    write!(f, "{x}")?;
                }
                write!(f, "]")
            }
            Value::Range(a, b, c) => match c {
                Some(c) => write!(f, "[{a} : {b} : {c}]"),
                None => write!(f, "[{a} : {b}]"),
            },
            Value::Ident(s) => write!(f, "{s}"),
            Value::Neg(v) => write!(f, "-{v}"),
        }
    }
}

/// One argument: `name = value`, or a positional `value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    pub name: Option<String>,
    pub value: Value,
}

/// One node of the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Modifier characters in the order they were written (`%`, `#`, `!`, `*`).
    pub modifiers: String,
    pub name: String,
    pub args: Vec<Arg>,
    pub children: Vec<Node>,
    /// `true` if written as `name(...) { ... }` (even if the block is empty).
    pub has_block: bool,
    /// 1-based line of the node's name in its file.
    pub line: usize,
}

impl Node {
    /// A one-line rendering of the node head, `%name(a = 1, b = [2, 3])`.
    pub fn head(&self) -> String {
        let args: Vec<String> = self
            .args
            .iter()
            .map(|a| match &a.name {
                Some(n) => format!("{n} = {}", a.value),
                None => a.value.to_string(),
            })
            .collect();
        format!("{}{}({})", self.modifiers, self.name, args.join(", "))
    }

    /// Visit this node and every descendant, depth first.
    pub fn walk<'a>(&'a self, f: &mut dyn FnMut(&'a Node)) {
        f(self);
        for c in &self.children {
            c.walk(f);
        }
    }
}

/// A parse error with its 1-based line and column.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Num(f64),
    Str(String),
    Punct(char),
    Eof,
}

struct Lexer<'a> {
    src: &'a [u8],
    text: &'a str,
    pos: usize,
    line: usize,
    col: usize,
}

impl<'a> Lexer<'a> {
    fn new(text: &'a str) -> Self {
        Lexer {
            src: text.as_bytes(),
            text,
            pos: 0,
            line: 1,
            col: 1,
        }
    }

    fn err(&self, message: impl Into<String>) -> ParseError {
        ParseError {
            line: self.line,
            column: self.col,
            message: message.into(),
        }
    }

    fn bump(&mut self) -> Option<u8> {
        let c = *self.src.get(self.pos)?;
        self.pos += 1;
        if c == b'\n' {
            self.line += 1;
            self.col = 1;
        } else if c & 0xC0 != 0x80 {
            self.col += 1;
        }
        Some(c)
    }

    fn peek(&self) -> Option<u8> {
        self.src.get(self.pos).copied()
    }

    fn peek_at(&self, k: usize) -> Option<u8> {
        self.src.get(self.pos + k).copied()
    }

    fn skip_trivia(&mut self) -> Result<(), ParseError> {
        loop {
            match self.peek() {
                Some(b' ' | b'\t' | b'\r' | b'\n') => {
                    self.bump();
                }
                Some(b'/') if self.peek_at(1) == Some(b'/') => {
                    while let Some(c) = self.peek() {
                        if c == b'\n' {
                            break;
                        }
                        self.bump();
                    }
                }
                Some(b'/') if self.peek_at(1) == Some(b'*') => {
                    self.bump();
                    self.bump();
                    loop {
                        match self.peek() {
                            None => return Err(self.err("unterminated block comment")),
                            Some(b'*') if self.peek_at(1) == Some(b'/') => {
                                self.bump();
                                self.bump();
                                break;
                            }
                            _ => {
                                self.bump();
                            }
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    /// The next token and the (line, column) where it starts.
    fn next(&mut self) -> Result<(Tok, usize, usize), ParseError> {
        self.skip_trivia()?;
        let (line, col) = (self.line, self.col);
        let Some(c) = self.peek() else {
            return Ok((Tok::Eof, line, col));
        };
        let tok = if c.is_ascii_alphabetic() || c == b'_' || c == b'$' {
            let start = self.pos;
            self.bump();
            while let Some(c) = self.peek() {
                if c.is_ascii_alphanumeric() || c == b'_' {
                    self.bump();
                } else {
                    break;
                }
            }
            Tok::Ident(self.text[start..self.pos].to_string())
        } else if c.is_ascii_digit()
            || (c == b'.' && self.peek_at(1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = self.pos;
            while self.peek().is_some_and(|d| d.is_ascii_digit()) {
                self.bump();
            }
            if self.peek() == Some(b'.') {
                self.bump();
                while self.peek().is_some_and(|d| d.is_ascii_digit()) {
                    self.bump();
                }
            }
            if matches!(self.peek(), Some(b'e' | b'E')) {
                let save = (self.pos, self.line, self.col);
                self.bump();
                if matches!(self.peek(), Some(b'+' | b'-')) {
                    self.bump();
                }
                if self.peek().is_some_and(|d| d.is_ascii_digit()) {
                    while self.peek().is_some_and(|d| d.is_ascii_digit()) {
                        self.bump();
                    }
                } else {
                    (self.pos, self.line, self.col) = save;
                }
            }
            let s = &self.text[start..self.pos];
            let n: f64 = s.parse().map_err(|_| ParseError {
                line,
                column: col,
                message: format!("bad number `{s}`"),
            })?;
            Tok::Num(n)
        } else if c == b'"' {
            self.bump();
            let mut s = String::new();
            loop {
                let start = self.pos;
                // Copy a run of ordinary bytes at once (keeps UTF-8 intact).
                while let Some(c) = self.peek() {
                    if c == b'"' || c == b'\\' {
                        break;
                    }
                    self.bump();
                }
                s.push_str(&self.text[start..self.pos]);
                match self.bump() {
                    None => {
                        return Err(ParseError {
                            line,
                            column: col,
                            message: "unterminated string".into(),
                        });
                    }
                    Some(b'"') => break,
                    Some(_) => match self.bump() {
                        Some(b'n') => s.push('\n'),
                        Some(b't') => s.push('\t'),
                        Some(b'r') => s.push('\r'),
                        Some(b'"') => s.push('"'),
                        Some(b'\\') => s.push('\\'),
                        Some(other) => {
                            s.push('\\');
                            // Re-read a possibly multi-byte character.
                            let begin = self.pos - 1;
                            let mut end = self.pos;
                            while end < self.src.len() && self.src[end] & 0xC0 == 0x80 {
                                end += 1;
                            }
                            while self.pos < end {
                                self.bump();
                            }
                            let _ = other;
                            s.push_str(&self.text[begin..end]);
                        }
                        None => {
                            return Err(ParseError {
                                line,
                                column: col,
                                message: "unterminated string".into(),
                            });
                        }
                    },
                }
            }
            Tok::Str(s)
        } else if b"(){}[],;=:-+!#%*".contains(&c) {
            self.bump();
            Tok::Punct(c as char)
        } else {
            let ch = self.text[self.pos..].chars().next().unwrap_or('?');
            return Err(self.err(format!("unexpected character {ch:?}")));
        };
        Ok((tok, line, col))
    }
}

struct Parser<'a> {
    lex: Lexer<'a>,
    tok: Tok,
    line: usize,
    col: usize,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str) -> Result<Self, ParseError> {
        let mut lex = Lexer::new(text);
        let (tok, line, col) = lex.next()?;
        Ok(Parser {
            lex,
            tok,
            line,
            col,
        })
    }

    fn advance(&mut self) -> Result<Tok, ParseError> {
        let (tok, line, col) = self.lex.next()?;
        self.line = line;
        self.col = col;
        Ok(std::mem::replace(&mut self.tok, tok))
    }

    fn err(&self, message: impl Into<String>) -> ParseError {
        ParseError {
            line: self.line,
            column: self.col,
            message: message.into(),
        }
    }

    fn describe(tok: &Tok) -> String {
        match tok {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Num(n) => format!("number {n}"),
            Tok::Str(s) => format!("string {s:?}"),
            Tok::Punct(c) => format!("`{c}`"),
            Tok::Eof => "end of file".into(),
        }
    }

    fn expect(&mut self, c: char) -> Result<(), ParseError> {
        if self.tok == Tok::Punct(c) {
            self.advance()?;
            Ok(())
        } else {
            Err(self.err(format!(
                "expected `{c}`, found {}",
                Self::describe(&self.tok)
            )))
        }
    }

    fn is(&self, c: char) -> bool {
        self.tok == Tok::Punct(c)
    }

    fn nodes_until(&mut self, end: Option<char>) -> Result<Vec<Node>, ParseError> {
        let mut out = Vec::new();
        loop {
            match (&self.tok, end) {
                (Tok::Eof, None) => return Ok(out),
                (Tok::Eof, Some(c)) => {
                    return Err(self.err(format!("expected `{c}` before end of file")));
                }
                (Tok::Punct(p), Some(c)) if *p == c => {
                    self.advance()?;
                    return Ok(out);
                }
                (Tok::Punct(';'), _) => {
                    // A stray empty statement: harmless.
                    self.advance()?;
                }
                _ => out.push(self.node()?),
            }
        }
    }

    fn node(&mut self) -> Result<Node, ParseError> {
        let mut modifiers = String::new();
        while let Tok::Punct(c @ ('%' | '#' | '!' | '*')) = self.tok {
            modifiers.push(c);
            self.advance()?;
        }
        let line = self.line;
        let name = match self.advance()? {
            Tok::Ident(s) => s,
            other => {
                return Err(ParseError {
                    line,
                    column: self.col,
                    message: format!("expected a node name, found {}", Self::describe(&other)),
                });
            }
        };
        self.expect('(')?;
        let mut args = Vec::new();
        if !self.is(')') {
            loop {
                args.push(self.arg()?);
                if self.is(',') {
                    self.advance()?;
                    if self.is(')') {
                        break;
                    }
                } else {
                    break;
                }
            }
        }
        self.expect(')')?;
        let (children, has_block) = if self.is('{') {
            self.advance()?;
            (self.nodes_until(Some('}'))?, true)
        } else {
            self.expect(';')?;
            (Vec::new(), false)
        };
        Ok(Node {
            modifiers,
            name,
            args,
            children,
            has_block,
            line,
        })
    }

    fn arg(&mut self) -> Result<Arg, ParseError> {
        if let Tok::Ident(name) = &self.tok {
            // Peek: `name =` is a named argument; otherwise the identifier is a value.
            let save_lex = (self.lex.pos, self.lex.line, self.lex.col);
            let name = name.clone();
            let (next, _, _) = self.lex.next()?;
            (self.lex.pos, self.lex.line, self.lex.col) = save_lex;
            if next == Tok::Punct('=') {
                self.advance()?; // name
                self.advance()?; // '='
                let value = self.value()?;
                return Ok(Arg {
                    name: Some(name),
                    value,
                });
            }
        }
        Ok(Arg {
            name: None,
            value: self.value()?,
        })
    }

    fn value(&mut self) -> Result<Value, ParseError> {
        match self.advance()? {
            Tok::Num(n) => Ok(Value::Num(n)),
            Tok::Str(s) => Ok(Value::Str(s)),
            Tok::Ident(s) => Ok(match s.as_str() {
                "true" => Value::Bool(true),
                "false" => Value::Bool(false),
                "undef" => Value::Undef,
                "inf" => Value::Num(f64::INFINITY),
                "nan" => Value::Num(f64::NAN),
                _ => Value::Ident(s),
            }),
            Tok::Punct('-') => Ok(match self.value()? {
                Value::Num(n) => Value::Num(-n),
                other => Value::Neg(Box::new(other)),
            }),
            Tok::Punct('+') => self.value(),
            Tok::Punct('[') => {
                let mut items = Vec::new();
                if self.is(']') {
                    self.advance()?;
                    return Ok(Value::Vector(items));
                }
                let first = self.value()?;
                if self.is(':') {
                    self.advance()?;
                    let second = self.value()?;
                    let third = if self.is(':') {
                        self.advance()?;
                        Some(Box::new(self.value()?))
                    } else {
                        None
                    };
                    self.expect(']')?;
                    return Ok(Value::Range(Box::new(first), Box::new(second), third));
                }
                items.push(first);
                loop {
                    if self.is(',') {
                        self.advance()?;
                        if self.is(']') {
                            break;
                        }
                        items.push(self.value()?);
                    } else {
                        break;
                    }
                }
                self.expect(']')?;
                Ok(Value::Vector(items))
            }
            other => Err(self.err(format!(
                "expected a value, found {}",
                Self::describe(&other)
            ))),
        }
    }
}

/// Parse a whole `.csg` file into its top-level nodes.
pub fn parse(text: &str) -> Result<Vec<Node>, ParseError> {
    Parser::new(text)?.nodes_until(None)
}

/// One unit in the 6th significant digit of `x`: the resolution of the `.csg` format.
pub fn unit6(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return 0.0;
    }
    10f64.powi(x.abs().log10().floor() as i32 - 5)
}

/// Whether two numbers are equal: within [`REL_TOL`] relative plus [`ABS_TOL`] absolute, or at most one
/// unit apart in the 6th significant digit. The `.csg` format prints only 6 significant digits, so two
/// correct writers can differ by that much: one that prints more digits, or one that rounds a tie the
/// other way (OpenSCAD 2021.01 prints `multmatrix` entries with its echo formatter, which rounds
/// 100.0625 to `100.063`, and other arguments with C++ iostreams, which give `100.062`).
pub fn numbers_close(a: f64, b: f64) -> bool {
    if a.is_nan() || b.is_nan() {
        return a.is_nan() && b.is_nan();
    }
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    let diff = (a - b).abs();
    let big = a.abs().max(b.abs());
    diff <= ABS_TOL + REL_TOL * big || diff <= ABS_TOL + unit6(big) * (1.0 + 1e-9)
}

/// Whether two values are equal (numbers within tolerance, recursively).
pub fn values_close(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Num(x), Value::Num(y)) => numbers_close(*x, *y),
        (Value::Vector(x), Value::Vector(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| values_close(p, q))
        }
        (Value::Range(a1, b1, c1), Value::Range(a2, b2, c2)) => {
            values_close(a1, a2)
                && values_close(b1, b2)
                && match (c1, c2) {
                    (Some(c1), Some(c2)) => values_close(c1, c2),
                    (None, None) => true,
                    _ => false,
                }
        }
        (Value::Neg(x), Value::Neg(y)) => values_close(x, y),
        _ => a == b,
    }
}

/// The first difference found between two trees.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// Path to the differing node, e.g. `/group[0]/multmatrix[1]/cube[0]` (index among siblings).
    pub path: String,
    /// What differs.
    pub message: String,
    /// The expected node's line in the expected file, if there is one.
    pub expected_line: Option<usize>,
    /// The actual node's line in the actual file, if there is one.
    pub actual_line: Option<usize>,
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "at {}: {}",
            if self.path.is_empty() {
                "/"
            } else {
                &self.path
            },
            self.message
        )?;
        match (self.expected_line, self.actual_line) {
            (Some(e), Some(a)) => write!(f, " (expected file line {e}, actual file line {a})"),
            (Some(e), None) => write!(f, " (expected file line {e})"),
            (None, Some(a)) => write!(f, " (actual file line {a})"),
            (None, None) => Ok(()),
        }
    }
}

fn modifier_set(m: &str) -> BTreeSet<char> {
    m.chars().collect()
}

fn arg_label(a: &Arg, positional_index: usize) -> String {
    match &a.name {
        Some(n) => n.clone(),
        None => format!("#{positional_index}"),
    }
}

fn compare_node(path: &str, e: &Node, a: &Node) -> Result<(), Mismatch> {
    let here = |message: String| Mismatch {
        path: path.to_string(),
        message,
        expected_line: Some(e.line),
        actual_line: Some(a.line),
    };
    if e.name != a.name {
        return Err(here(format!(
            "node name: expected `{}`, got `{}`",
            e.head(),
            a.head()
        )));
    }
    if modifier_set(&e.modifiers) != modifier_set(&a.modifiers) {
        return Err(here(format!(
            "modifiers: expected {:?}, got {:?} on `{}`",
            e.modifiers, a.modifiers, e.name
        )));
    }
    // Arguments: named ones by name (order-insensitive), positional ones by position.
    let label = |args: &[Arg]| -> Vec<String> {
        let mut k = 0;
        args.iter()
            .map(|x| {
                let l = arg_label(x, k);
                if x.name.is_none() {
                    k += 1;
                }
                l
            })
            .collect()
    };
    let el = label(&e.args);
    let al = label(&a.args);
    for (i, name) in el.iter().enumerate() {
        match al.iter().position(|n| n == name) {
            None => {
                return Err(here(format!(
                    "argument `{name}` missing: expected `{}`, got `{}`",
                    e.head(),
                    a.head()
                )));
            }
            Some(j) => {
                if !values_close(&e.args[i].value, &a.args[j].value) {
                    return Err(here(format!(
                        "argument `{name}` of `{}`: expected {}, got {}",
                        e.name, e.args[i].value, a.args[j].value
                    )));
                }
            }
        }
    }
    if let Some(extra) = al.iter().find(|n| !el.contains(n)) {
        return Err(here(format!(
            "unexpected argument `{extra}`: expected `{}`, got `{}`",
            e.head(),
            a.head()
        )));
    }
    compare_lists(path, &e.children, &a.children)
}

fn compare_lists(path: &str, expected: &[Node], actual: &[Node]) -> Result<(), Mismatch> {
    for (i, (e, a)) in expected.iter().zip(actual).enumerate() {
        compare_node(&format!("{path}/{}[{i}]", e.name), e, a)?;
    }
    if expected.len() > actual.len() {
        let e = &expected[actual.len()];
        return Err(Mismatch {
            path: format!("{path}/{}[{}]", e.name, actual.len()),
            message: format!(
                "missing node `{}` ({} expected children here, got {})",
                e.head(),
                expected.len(),
                actual.len()
            ),
            expected_line: Some(e.line),
            actual_line: None,
        });
    }
    if actual.len() > expected.len() {
        let a = &actual[expected.len()];
        return Err(Mismatch {
            path: format!("{path}/{}[{}]", a.name, expected.len()),
            message: format!(
                "unexpected node `{}` ({} expected children here, got {})",
                a.head(),
                expected.len(),
                actual.len()
            ),
            expected_line: None,
            actual_line: Some(a.line),
        });
    }
    Ok(())
}

/// Compare two parsed trees; `Err` holds the first difference in document order.
pub fn compare_trees(expected: &[Node], actual: &[Node]) -> Result<(), Mismatch> {
    compare_lists("", expected, actual)
}

/// Parse and compare two `.csg` texts. The error is a human-readable report.
pub fn compare_csg_text(expected: &str, actual: &str) -> Result<(), String> {
    let e = parse(expected).map_err(|err| format!("cannot parse the expected .csg: {err}"))?;
    let a = parse(actual).map_err(|err| format!("cannot parse csgkit's .csg: {err}"))?;
    compare_trees(&e, &a).map_err(|m| {
        let mut s = format!("tree differs {m}");
        let line_of =
            |text: &str, n: usize| text.lines().nth(n - 1).unwrap_or("").trim().to_string();
        if let Some(l) = m.expected_line {
            s.push_str(&format!("\n      expected: {}", line_of(expected, l)));
        }
        if let Some(l) = m.actual_line {
            s.push_str(&format!("\n      actual:   {}", line_of(actual, l)));
        }
        s
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "\
group() {
\tmultmatrix([[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {
\t\tcube(size = [1, 2, 3], center = false);
\t}
%#\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1e+06);
\tcolor([-1, -1, -1, 1]) {
\t\tcylinder($fn = 0, $fa = 12, $fs = 2, h = -0, r1 = inf, r2 = -inf, center = true);
\t}
\tpolyhedron(points = [[0, 0, 1e-7]], faces = undef, convexity = 1);
\tsurface(file = \"a \\\"b\\\".png\", center = false, invert = false, timestamp = 0);
\tsphere($fn = 0, $fa = 12, $fs = 2, r = -nan);
}
group();

";

    #[test]
    fn parses_the_format() {
        let t = parse(SAMPLE).unwrap();
        assert_eq!(t.len(), 2);
        let g = &t[0];
        assert_eq!(g.name, "group");
        assert_eq!(g.children.len(), 6);
        assert_eq!(g.children[1].modifiers, "%#");
        assert_eq!(g.children[1].args[3].value, Value::Num(1e6));
        assert_eq!(g.children[1].line, 5);
        let cyl = &g.children[2].children[0];
        assert_eq!(cyl.args[3].name.as_deref(), Some("h"));
        assert!(matches!(cyl.args[4].value, Value::Num(x) if x == f64::INFINITY));
        assert!(matches!(cyl.args[5].value, Value::Num(x) if x == f64::NEG_INFINITY));
        assert_eq!(
            g.children[3].args[0].value,
            Value::Vector(vec![Value::Vector(vec![
                Value::Num(0.0),
                Value::Num(0.0),
                Value::Num(1e-7)
            ])])
        );
        assert_eq!(
            g.children[4].args[0].value,
            Value::Str("a \"b\".png".into())
        );
        assert!(matches!(g.children[5].args[3].value, Value::Num(x) if x.is_nan()));
        assert!(!t[1].has_block && t[1].children.is_empty());
        assert!(parse("\n").unwrap().is_empty());
    }

    #[test]
    fn equal_trees_pass() {
        assert_eq!(compare_csg_text(SAMPLE, SAMPLE), Ok(()));
        // Different spelling of the same numbers, layout and argument order do not matter.
        let respelled = SAMPLE
            .replace("1e+06", "1000000")
            .replace("h = -0", "h = 0")
            .replace("1e-7", "1e-07")
            .replace("\t", "  ")
            .replace("r = -nan", "r = nan")
            .replace(
                "size = [1, 2, 3], center = false",
                "center = false, size = [1, 2.0000001, 3]",
            );
        assert_eq!(compare_csg_text(SAMPLE, &respelled), Ok(()));
        // Tiny residues within the absolute tolerance.
        assert!(
            compare_csg_text(
                "cube(size = [0, 1, 1]);",
                "cube(size = [2.71051e-14, 1, 1]);"
            )
            .is_ok()
        );
    }

    #[test]
    fn a_number_beyond_tolerance_fails() {
        let changed = SAMPLE.replace("[0, 1, 0, 0]", "[0, 1, 0, 0.001]");
        let err = compare_trees(&parse(SAMPLE).unwrap(), &parse(&changed).unwrap()).unwrap_err();
        assert_eq!(err.path, "/group[0]/multmatrix[0]");
        assert!(err.message.contains("argument `#0`"), "{}", err.message);
        let changed = SAMPLE.replace("r = 1e+06", "r = 1.00002e+06");
        let err = compare_trees(&parse(SAMPLE).unwrap(), &parse(&changed).unwrap()).unwrap_err();
        assert_eq!(err.path, "/group[0]/sphere[1]");
        assert!(err.message.contains("argument `r`"), "{}", err.message);
        assert!(numbers_close(1.0, 1.0 + 5e-7));
        assert!(!numbers_close(1.0, 1.00002));
        assert!(!numbers_close(1.5, 1.50002));
        assert!(!numbers_close(0.0, 1e-9));
        // The fixture's 6 digits against a writer that prints them all, or rounds a tie the other way.
        assert!(numbers_close(1.23457e8, 123456789.0));
        assert!(numbers_close(0.866025, 3f64.sqrt() / 2.0));
        assert!(numbers_close(100.063, 100.062));
        assert!(numbers_close(1e-7, 1.00001e-7));
        assert!(!numbers_close(1e-7, 1.00003e-7));
        assert!(!numbers_close(1.23457e8, 123450000.0));
        assert!(!numbers_close(f64::NAN, 0.0));
        assert!(!numbers_close(f64::INFINITY, 1e308));
    }

    #[test]
    fn a_missing_node_fails() {
        let missing = SAMPLE.replace("\t\tcube(size = [1, 2, 3], center = false);\n", "");
        let err = compare_trees(&parse(SAMPLE).unwrap(), &parse(&missing).unwrap()).unwrap_err();
        assert_eq!(err.path, "/group[0]/multmatrix[0]/cube[0]");
        assert!(
            err.message
                .starts_with("missing node `cube(size = [1, 2, 3], center = false)`"),
            "{}",
            err.message
        );
        // And the other way round: an extra node.
        let err = compare_trees(&parse(&missing).unwrap(), &parse(SAMPLE).unwrap()).unwrap_err();
        assert!(
            err.message.starts_with("unexpected node"),
            "{}",
            err.message
        );
        // A missing top-level node.
        let err = compare_csg_text(SAMPLE, "group();").unwrap_err();
        assert!(err.contains("tree differs"), "{err}");
    }

    #[test]
    fn other_differences_fail() {
        let t = parse(SAMPLE).unwrap();
        let renamed = parse(&SAMPLE.replace("cube(", "cuboid(")).unwrap();
        assert!(
            compare_trees(&t, &renamed)
                .unwrap_err()
                .message
                .starts_with("node name")
        );
        let unmodified = parse(&SAMPLE.replace("%#\tsphere", "\tsphere")).unwrap();
        assert!(
            compare_trees(&t, &unmodified)
                .unwrap_err()
                .message
                .starts_with("modifiers")
        );
        let extra_arg =
            parse(&SAMPLE.replace("center = true", "center = true, segments = 0")).unwrap();
        assert!(
            compare_trees(&t, &extra_arg)
                .unwrap_err()
                .message
                .starts_with("unexpected argument")
        );
        let bool_changed = parse(&SAMPLE.replace("center = true", "center = false")).unwrap();
        assert!(compare_trees(&t, &bool_changed).is_err());
        let string_changed = parse(&SAMPLE.replace("a \\\"b\\\".png", "a.png")).unwrap();
        assert!(compare_trees(&t, &string_changed).is_err());
        let shorter_vector = parse(&SAMPLE.replace("[-1, -1, -1, 1]", "[-1, -1, -1]")).unwrap();
        assert!(compare_trees(&t, &shorter_vector).is_err());
    }

    #[test]
    fn parse_errors_have_positions() {
        let err = parse("cube(size = [1, 2);").unwrap_err();
        assert_eq!((err.line, err.column), (1, 18));
        assert!(parse("group() {\n cube();").is_err());
        assert!(parse("cube(size = \"unterminated);").is_err());
        assert!(parse("cube() @").is_err());
    }
}
