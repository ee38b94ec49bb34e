//! The lexer: OpenSCAD source text → [`Token`]s, as OpenSCAD's `lexer.l` does it
//! (reference: `shared/reference/openscad-language.md` §1.1, checked against OpenSCAD 2021.01).
//!
//! It knows spans and diagnostics but nothing of files: `include <…>` and `use <…>` come out
//! as tokens carrying the path as written, and the parser resolves and splices them. The
//! lexer is a pull-based state machine ([`Lexer::next_token`]), linear in the input, so the
//! parser can stop early on hopeless input; [`tokenize`] collects everything (tests, fuzzing).
//!
//! Where 2021.01 and later OpenSCAD differ, it reads the union and reports as 2021.01 does:
//! hexadecimal `0x1F`, `<< >> & | ~` and a lone `$` are accepted (later versions), while
//! digit-leading identifiers, imprecise integers, unknown escapes and line breaks inside
//! `<…>` pass silently (2021.01 prints no warning for them).

use super::diag::Diagnostic;
use crate::span::{FileId, Span};
use std::rc::Rc;

/// What a token is. Keywords and punctuation have their own variants.
#[derive(Debug, Clone, PartialEq)]
pub enum TokenKind {
    Ident(Rc<str>),
    Number(f64),
    Str(Rc<str>),
    /// `include <path>`, the path as written (tabs and newlines removed, as OpenSCAD does).
    Include(Rc<str>),
    /// `use <path>`, the path as written.
    Use(Rc<str>),
    Module,
    Function,
    If,
    Else,
    For,
    Let,
    Assert,
    Echo,
    Each,
    True,
    False,
    Undef,
    Semi,
    LBrace,
    RBrace,
    LParen,
    RParen,
    LBracket,
    RBracket,
    Comma,
    /// `=`
    Assign,
    Question,
    Colon,
    Dot,
    Bang,
    Hash,
    Percent,
    Star,
    Plus,
    Minus,
    Slash,
    Caret,
    Lt,
    Gt,
    Le,
    Ge,
    EqEq,
    Ne,
    AndAnd,
    OrOr,
    Amp,
    Pipe,
    Tilde,
    Shl,
    Shr,
    /// `\x03`: end of the file proper; OpenSCAD appends `-D` assignments after it.
    Eot,
    /// A character that starts no token (non-ASCII outside strings, `@`, `'`, control
    /// characters); a run of non-ASCII characters is one token. The parser reports it.
    Error(char),
    /// End of input (always the last token).
    Eof,
}

impl TokenKind {
    /// The source text of a keyword or punctuation token (empty for the others).
    pub fn text(&self) -> &'static str {
        use TokenKind::*;
        match self {
            Module => "module",
            Function => "function",
            If => "if",
            Else => "else",
            For => "for",
            Let => "let",
            Assert => "assert",
            Echo => "echo",
            Each => "each",
            True => "true",
            False => "false",
            Undef => "undef",
            Semi => ";",
            LBrace => "{",
            RBrace => "}",
            LParen => "(",
            RParen => ")",
            LBracket => "[",
            RBracket => "]",
            Comma => ",",
            Assign => "=",
            Question => "?",
            Colon => ":",
            Dot => ".",
            Bang => "!",
            Hash => "#",
            Percent => "%",
            Star => "*",
            Plus => "+",
            Minus => "-",
            Slash => "/",
            Caret => "^",
            Lt => "<",
            Gt => ">",
            Le => "<=",
            Ge => ">=",
            EqEq => "==",
            Ne => "!=",
            AndAnd => "&&",
            OrOr => "||",
            Amp => "&",
            Pipe => "|",
            Tilde => "~",
            Shl => "<<",
            Shr => ">>",
            _ => "",
        }
    }
}

/// A character as an error message shows it: `` `é` ``, or escaped if invisible.
pub fn show_char(c: char) -> String {
    if c.is_control() || c == '\u{FFFD}' {
        format!("{:?} (U+{:04X})", c, c as u32)
    } else {
        format!("`{c}`")
    }
}

/// One token with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    pub kind: TokenKind,
    pub span: Span,
    /// A line break lies between the previous token and this one (used for recovery).
    pub newline_before: bool,
}

/// Lexer diagnostics per file are capped at this many (the rest are dropped).
const MAX_DIAGNOSTICS: usize = 100;

/// A pull lexer over one file's text.
#[derive(Debug, Clone)]
pub struct Lexer {
    file: FileId,
    text: Rc<str>,
    pos: usize,
    newline: bool,
    diag_count: usize,
}

fn is_id_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_' || b == b'$'
}

fn is_id_rest(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

fn keyword(s: &str) -> Option<TokenKind> {
    Some(match s {
        "module" => TokenKind::Module,
        "function" => TokenKind::Function,
        "if" => TokenKind::If,
        "else" => TokenKind::Else,
        "for" => TokenKind::For,
        "let" => TokenKind::Let,
        "assert" => TokenKind::Assert,
        "echo" => TokenKind::Echo,
        "each" => TokenKind::Each,
        "true" => TokenKind::True,
        "false" => TokenKind::False,
        "undef" => TokenKind::Undef,
        _ => return None,
    })
}

impl Lexer {
    pub fn new(file: FileId, text: Rc<str>) -> Lexer {
        Lexer {
            file,
            text,
            pos: 0,
            newline: false,
            diag_count: 0,
        }
    }

    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    fn push(&mut self, diags: &mut Vec<Diagnostic>, d: Diagnostic) {
        if self.diag_count < MAX_DIAGNOSTICS {
            diags.push(d);
        }
        self.diag_count += 1;
    }

    fn byte(&self, i: usize) -> Option<u8> {
        self.text.as_bytes().get(i).copied()
    }

    fn char_at(&self, i: usize) -> Option<char> {
        self.text.get(i..).and_then(|s| s.chars().next())
    }

    /// Skips whitespace and comments; reports an unterminated block comment.
    fn skip_trivia(&mut self, diags: &mut Vec<Diagnostic>) {
        let text = self.text.clone();
        let bytes = text.as_bytes();
        loop {
            let Some(&b) = bytes.get(self.pos) else {
                return;
            };
            match b {
                b' ' | b'\t' | b'\r' => self.pos += 1,
                b'\n' => {
                    self.newline = true;
                    self.pos += 1;
                }
                b'/' if bytes.get(self.pos + 1) == Some(&b'/') => {
                    match memchr(b'\n', &bytes[self.pos..]) {
                        Some(i) => self.pos += i,
                        None => self.pos = bytes.len(),
                    }
                }
                b'/' if bytes.get(self.pos + 1) == Some(&b'*') => {
                    let start = self.pos;
                    match find(&bytes[self.pos + 2..], b"*/") {
                        Some(i) => {
                            let end = self.pos + 2 + i + 2;
                            if memchr(b'\n', &bytes[self.pos..end]).is_some() {
                                self.newline = true;
                            }
                            self.pos = end;
                        }
                        None => {
                            self.pos = bytes.len();
                            let d = Diagnostic::error(
                                "unterminated comment",
                                Some(self.span(start, start + 2)),
                            )
                            .with_label("this comment is never closed")
                            .with_help("end the comment with `*/` (block comments do not nest)");
                            self.push(diags, d);
                        }
                    }
                }
                0xC2 if bytes.get(self.pos + 1) == Some(&0xA0) => self.pos += 2, // U+00A0
                0xEF if bytes.get(self.pos + 1..self.pos + 3) == Some(&[0xBB, 0xBF]) => {
                    self.pos += 3
                } // U+FEFF
                _ => return,
            }
        }
    }

    /// The next token; after the end of the text, [`TokenKind::Eof`] forever.
    pub fn next_token(&mut self, diags: &mut Vec<Diagnostic>) -> Token {
        self.skip_trivia(diags);
        let newline_before = std::mem::take(&mut self.newline);
        let start = self.pos;
        let kind = self.scan(diags);
        Token {
            kind,
            span: self.span(start, self.pos),
            newline_before,
        }
    }

    fn scan(&mut self, diags: &mut Vec<Diagnostic>) -> TokenKind {
        use TokenKind::*;
        let start = self.pos;
        let Some(b) = self.byte(start) else {
            return Eof;
        };
        if b.is_ascii_digit()
            || (b == b'.' && self.byte(start + 1).is_some_and(|c| c.is_ascii_digit()))
        {
            return self.number(diags);
        }
        if is_id_start(b) {
            return self.ident(diags);
        }
        if b == b'"' {
            return self.string(diags);
        }
        let two = |s: &Lexer, c: u8| s.byte(start + 1) == Some(c);
        let (kind, len) = match b {
            b'<' if two(self, b'=') => (Le, 2),
            b'>' if two(self, b'=') => (Ge, 2),
            b'=' if two(self, b'=') => (EqEq, 2),
            b'!' if two(self, b'=') => (Ne, 2),
            b'&' if two(self, b'&') => (AndAnd, 2),
            b'|' if two(self, b'|') => (OrOr, 2),
            b'<' if two(self, b'<') => (Shl, 2),
            b'>' if two(self, b'>') => (Shr, 2),
            b';' => (Semi, 1),
            b'{' => (LBrace, 1),
            b'}' => (RBrace, 1),
            b'(' => (LParen, 1),
            b')' => (RParen, 1),
            b'[' => (LBracket, 1),
            b']' => (RBracket, 1),
            b',' => (Comma, 1),
            b'=' => (Assign, 1),
            b'?' => (Question, 1),
            b':' => (Colon, 1),
            b'.' => (Dot, 1),
            b'!' => (Bang, 1),
            b'#' => (Hash, 1),
            b'%' => (Percent, 1),
            b'*' => (Star, 1),
            b'+' => (Plus, 1),
            b'-' => (Minus, 1),
            b'/' => (Slash, 1),
            b'^' => (Caret, 1),
            b'<' => (Lt, 1),
            b'>' => (Gt, 1),
            b'&' => (Amp, 1),
            b'|' => (Pipe, 1),
            b'~' => (Tilde, 1),
            0x03 => (Eot, 1),
            _ => {
                // Any other character is an error; a run of non-ASCII characters is one
                // error token (OpenSCAD's `{UNICODE}+`).
                let c = self.char_at(start).unwrap_or('\u{FFFD}');
                self.pos += c.len_utf8();
                if !c.is_ascii() {
                    while let Some(n) = self.char_at(self.pos) {
                        if n.is_ascii() || n == '\u{A0}' || n == '\u{FEFF}' {
                            break;
                        }
                        self.pos += n.len_utf8();
                    }
                }
                return Error(c);
            }
        };
        self.pos += len;
        kind
    }

    fn digits(&self, mut i: usize, hex: bool) -> usize {
        while self.byte(i).is_some_and(|c| {
            if hex {
                c.is_ascii_hexdigit()
            } else {
                c.is_ascii_digit()
            }
        }) {
            i += 1;
        }
        i
    }

    /// Length of `[Ee][+-]?{D}+` at `i` (0 if none).
    fn exponent(&self, i: usize) -> usize {
        if !matches!(self.byte(i), Some(b'e' | b'E')) {
            return 0;
        }
        let mut j = i + 1;
        if matches!(self.byte(j), Some(b'+' | b'-')) {
            j += 1;
        }
        let k = self.digits(j, false);
        if k > j { k - i } else { 0 }
    }

    /// Numbers and digit-leading identifiers: flex's longest match, ties to the earlier rule
    /// (hex, float, integer, identifier).
    fn number(&mut self, diags: &mut Vec<Diagnostic>) -> TokenKind {
        let s = self.pos;
        let int_end = self.digits(s, false);
        let int_len = int_end - s;
        let hex_len = if self.byte(s) == Some(b'0') && self.byte(s + 1) == Some(b'x') {
            let e = self.digits(s + 2, true);
            if e > s + 2 { e - s } else { 0 }
        } else {
            0
        };
        let mut float_len = 0;
        if int_len > 0 {
            let e = self.exponent(int_end);
            if e > 0 {
                float_len = int_len + e;
            }
        }
        if self.byte(int_end) == Some(b'.') {
            let frac_end = self.digits(int_end + 1, false);
            if int_len > 0 || frac_end > int_end + 1 {
                float_len = float_len.max(frac_end + self.exponent(frac_end) - s);
            }
        }
        let ident_len = if int_len > 0 {
            let mut i = s + 1;
            while self.byte(i).is_some_and(is_id_rest) {
                i += 1;
            }
            i - s
        } else {
            0
        };
        let best = hex_len.max(float_len).max(int_len).max(ident_len);
        let end = s + best;
        let text: Rc<str> = Rc::from(&self.text[s..end]);
        self.pos = end;
        let span = self.span(s, end);
        if best == hex_len {
            let value = match u64::from_str_radix(&text[2..], 16) {
                Ok(v) => {
                    if (v as f64) as u64 != v || v as f64 >= 18446744073709551616.0 {
                        let d = Diagnostic::warning(
                            format!("Integer \"{text}\" cannot be represented precisely"),
                            Some(span),
                        );
                        self.push(diags, d);
                    }
                    v as f64
                }
                Err(_) => {
                    let d = Diagnostic::warning(
                        format!("Hexadecimal constant \"{text}\" too large"),
                        Some(span),
                    );
                    self.push(diags, d);
                    u64::MAX as f64
                }
            };
            TokenKind::Number(value)
        } else if best == float_len || best == int_len {
            let value: f64 = text.parse().unwrap_or(f64::INFINITY);
            if value.is_infinite() {
                // OpenSCAD silently drops such a token; an error is kinder.
                let d = Diagnostic::error("number too large", Some(span))
                    .with_label("this does not fit in a double")
                    .with_help("the largest finite number is about 1.79769e+308");
                self.push(diags, d);
            }
            TokenKind::Number(value)
        } else {
            // OpenSCAD 2021.01 accepts digit-leading identifiers silently (later versions
            // call them deprecated).
            TokenKind::Ident(text)
        }
    }

    fn ident(&mut self, diags: &mut Vec<Diagnostic>) -> TokenKind {
        let s = self.pos;
        let mut e = s + 1;
        while self.byte(e).is_some_and(is_id_rest) {
            e += 1;
        }
        self.pos = e;
        let word = &self.text[s..e];
        if word == "include" || word == "use" {
            let mut j = e;
            while matches!(self.byte(j), Some(b' ' | b'\t' | b'\r' | b'\n')) {
                j += 1;
            }
            if self.byte(j) == Some(b'<') {
                let is_include = word == "include";
                if self.text[e..j].contains('\n') {
                    self.newline = true;
                }
                return self.path(j + 1, is_include, diags);
            }
        }
        keyword(word).unwrap_or_else(|| TokenKind::Ident(Rc::from(word)))
    }

    /// The `<path>` of `include`/`use`, starting after `<`.
    fn path(&mut self, start: usize, is_include: bool, diags: &mut Vec<Diagnostic>) -> TokenKind {
        let mut path = String::new();
        let mut i = start;
        loop {
            match self.char_at(i) {
                None => {
                    self.pos = i;
                    let what = if is_include { "include" } else { "use" };
                    let d = Diagnostic::error(
                        format!("unterminated {what} statement"),
                        Some(self.span(start - 1, start)),
                    )
                    .with_label("this `<` is never closed")
                    .with_help(format!("write `{what} <file.scad>` with a closing `>`"));
                    self.push(diags, d);
                    return TokenKind::Eof;
                }
                Some('>') => {
                    self.pos = i + 1;
                    break;
                }
                // Line breaks and tabs are dropped from the path, silently in OpenSCAD 2021.01
                // (later versions warn about line breaks).
                Some('\n') => {
                    self.newline = true;
                    i += 1;
                }
                Some('\r') => i += 1,
                Some('\t') => i += 1,
                Some(c) => {
                    path.push(c);
                    i += c.len_utf8();
                }
            }
        }
        let path: Rc<str> = Rc::from(path);
        if is_include {
            TokenKind::Include(path)
        } else {
            TokenKind::Use(path)
        }
    }

    fn string(&mut self, diags: &mut Vec<Diagnostic>) -> TokenKind {
        let start = self.pos;
        let mut out = String::new();
        let mut i = start + 1;
        loop {
            let Some(c) = self.char_at(i) else {
                self.pos = i;
                let d = Diagnostic::error("unterminated string", Some(self.span(start, start + 1)))
                    .with_label("this string is never closed")
                    .with_help("end the string with `\"`");
                self.push(diags, d);
                return TokenKind::Str(Rc::from(out));
            };
            match c {
                '"' => {
                    self.pos = i + 1;
                    return TokenKind::Str(Rc::from(out));
                }
                // OpenSCAD drops raw line feeds inside strings (carriage returns are kept).
                '\n' => i += 1,
                '\\' => i = self.escape(i, &mut out),
                c => {
                    out.push(c);
                    i += c.len_utf8();
                }
            }
        }
    }

    /// One escape sequence at `i` (the backslash); returns the index after it.
    fn escape(&self, i: usize, out: &mut String) -> usize {
        let hex_run =
            |n: usize| (1..=n).all(|k| self.byte(i + 1 + k).is_some_and(|c| c.is_ascii_hexdigit()));
        match self.byte(i + 1) {
            Some(b'n') => out.push('\n'),
            Some(b't') => out.push('\t'),
            Some(b'r') => out.push('\r'),
            Some(b'\\') => out.push('\\'),
            Some(b'"') => out.push('"'),
            Some(b'x')
                if self.byte(i + 2).is_some_and(|c| (b'0'..=b'7').contains(&c)) && hex_run(2) =>
            {
                let v = u32::from_str_radix(&self.text[i + 2..i + 4], 16).unwrap_or(0);
                out.push(if v == 0 {
                    ' '
                } else {
                    char::from_u32(v).unwrap_or(' ')
                });
                return i + 4;
            }
            Some(b'u') if hex_run(4) => {
                out.push(code_point(&self.text[i + 2..i + 6]));
                return i + 6;
            }
            Some(b'U') if hex_run(6) => {
                out.push(code_point(&self.text[i + 2..i + 8]));
                return i + 8;
            }
            // Any other backslash is dropped and the next character read normally. OpenSCAD
            // 2021.01 gives no warning (flex echoes the stray backslash to standard output).
            _ => return i + 1,
        }
        i + 2
    }
}

/// `\uHHHH` / `\UHHHHHH`: the code point, or a space if it is 0 or not a valid scalar value.
fn code_point(hex: &str) -> char {
    match u32::from_str_radix(hex, 16).ok().and_then(char::from_u32) {
        Some('\0') | None => ' ',
        Some(c) => c,
    }
}

fn memchr(b: u8, hay: &[u8]) -> Option<usize> {
    hay.iter().position(|&c| c == b)
}

fn find(hay: &[u8], needle: &[u8; 2]) -> Option<usize> {
    hay.windows(2).position(|w| w == needle)
}

/// Decodes source bytes as OpenSCAD reads them: UTF-8, where a stray Latin-1 no-break space
/// (`0xA0`, or a lone `0xC2`) counts as whitespace (it becomes U+00A0) and any other invalid
/// byte becomes U+FFFD (an error outside strings).
pub fn decode_source(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len());
    let mut rest = bytes;
    loop {
        match std::str::from_utf8(rest) {
            Ok(s) => {
                out.push_str(s);
                return out;
            }
            Err(e) => {
                let (good, bad) = rest.split_at(e.valid_up_to());
                out.push_str(std::str::from_utf8(good).unwrap_or(""));
                let n = e.error_len().unwrap_or(bad.len()).max(1);
                for &b in &bad[..n] {
                    out.push(if b == 0xA0 || b == 0xC2 {
                        '\u{A0}'
                    } else {
                        '\u{FFFD}'
                    });
                }
                rest = &bad[n..];
            }
        }
    }
}

/// All tokens of a text (ending with [`TokenKind::Eof`]) and the lexer's diagnostics.
pub fn tokenize(file: FileId, text: &str) -> (Vec<Token>, Vec<Diagnostic>) {
    let mut lexer = Lexer::new(file, Rc::from(text));
    let mut tokens = Vec::new();
    let mut diags = Vec::new();
    loop {
        let t = lexer.next_token(&mut diags);
        let end = t.kind == TokenKind::Eof;
        tokens.push(t);
        if end {
            return (tokens, diags);
        }
    }
}

#[cfg(test)]
mod tests;
