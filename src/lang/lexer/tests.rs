//! Lexer tests: every literal form, escapes, comments, whitespace, operators, include/use,
//! and a property test that arbitrary input never panics and spans stay in bounds.

use super::*;
use proptest::prelude::*;

fn lex(text: &str) -> (Vec<TokenKind>, Vec<Diagnostic>) {
    let (tokens, diags) = tokenize(FileId(0), text);
    (tokens.into_iter().map(|t| t.kind).collect(), diags)
}

fn kinds(text: &str) -> Vec<TokenKind> {
    let (k, d) = lex(text);
    assert!(d.is_empty(), "unexpected diagnostics for {text:?}: {d:?}");
    k
}

fn num(n: f64) -> TokenKind {
    TokenKind::Number(n)
}

fn id(s: &str) -> TokenKind {
    TokenKind::Ident(Rc::from(s))
}

fn st(s: &str) -> TokenKind {
    TokenKind::Str(Rc::from(s))
}

use TokenKind as T;

#[test]
fn numbers_in_every_form() {
    assert_eq!(
        kinds("0 1 42 007 .1 2. 0.5 1e6 1e+06 11e+2 21.e-3 .11e-12 1E3 2.5E-3"),
        vec![
            num(0.0),
            num(1.0),
            num(42.0),
            num(7.0),
            num(0.1),
            num(2.0),
            num(0.5),
            num(1e6),
            num(1e6),
            num(1100.0),
            num(0.021),
            num(0.11e-12),
            num(1000.0),
            num(0.0025),
            T::Eof
        ]
    );
    assert_eq!(kinds("0x1F 0xff"), vec![num(31.0), num(255.0), T::Eof]);
    // Longest match: `1.5e` is a number then an identifier, `1..2` is `1.` `.2`.
    assert_eq!(kinds("1.5e"), vec![num(1.5), id("e"), T::Eof]);
    assert_eq!(kinds("1..2"), vec![num(1.0), num(0.2), T::Eof]);
    assert_eq!(kinds("1e+5x"), vec![num(1e5), id("x"), T::Eof]);
    assert_eq!(kinds("2e3"), vec![num(2000.0), T::Eof]);
    assert_eq!(kinds("x.y"), vec![id("x"), T::Dot, id("y"), T::Eof]);
}

#[test]
fn tiny_and_huge_numbers() {
    assert_eq!(
        kinds("1e-400 2.5e-324"),
        vec![num(0.0), num(5e-324), T::Eof]
    );
    let (k, d) = lex("1e400");
    assert_eq!(k[0], num(f64::INFINITY));
    assert!(
        d[0].is_error() && d[0].message == "number too large",
        "{d:?}"
    );
}

#[test]
fn large_integers_are_silent_as_in_openscad_2021() {
    assert_eq!(
        kinds("9007199254740993 123456789012345678901234567890"),
        vec![num(9007199254740992.0), num(1.2345678901234568e29), T::Eof]
    );
    // Hexadecimal literals (a later OpenSCAD feature) warn as that OpenSCAD does.
    let (k, d) = lex("0x10000000000000000 0x20000000000001");
    assert_eq!(k[0], num(u64::MAX as f64));
    assert_eq!(
        d[0].message,
        "Hexadecimal constant \"0x10000000000000000\" too large"
    );
    assert_eq!(
        d[1].message,
        "Integer \"0x20000000000001\" cannot be represented precisely"
    );
}

#[test]
fn digit_leading_identifiers() {
    // Accepted silently, as OpenSCAD 2021.01 does.
    assert_eq!(
        kinds("2d 0x1G 2e"),
        vec![id("2d"), id("0x1G"), id("2e"), T::Eof]
    );
    let (tokens, _) = tokenize(FileId(0), "2d");
    assert_eq!(tokens[0].span, Span::new(FileId(0), 0, 2));
}

#[test]
fn identifiers_and_keywords() {
    assert_eq!(
        kinds(
            "_a a_B9 $fn $ module function if else for let assert echo each true false undef modulex"
        ),
        vec![
            id("_a"),
            id("a_B9"),
            id("$fn"),
            id("$"),
            T::Module,
            T::Function,
            T::If,
            T::Else,
            T::For,
            T::Let,
            T::Assert,
            T::Echo,
            T::Each,
            T::True,
            T::False,
            T::Undef,
            id("modulex"),
            T::Eof
        ]
    );
    assert_eq!(
        kinds("inf nan PI include use"),
        vec![
            id("inf"),
            id("nan"),
            id("PI"),
            id("include"),
            id("use"),
            T::Eof
        ]
    );
}

#[test]
fn strings_and_escapes() {
    assert_eq!(
        kinds(r#""tab[\t] nl[\n] cr[\r]""#),
        vec![st("tab[\t] nl[\n] cr[\r]"), T::Eof]
    );
    assert_eq!(kinds(r#""\\ \"""#), vec![st("\\ \""), T::Eof]);
    assert_eq!(kinds(r#""\x41\x42\x7a\x00|""#), vec![st("ABz |"), T::Eof]);
    assert_eq!(
        kinds(r#""\u263A\U01F600\u00e9""#),
        vec![st("\u{263A}\u{1F600}é"), T::Eof]
    );
    // Zero, surrogates and values past U+10FFFF become a space.
    assert_eq!(
        kinds(r#""\u0000\ud800\U110000\U10FFFF""#),
        vec![st("   \u{10FFFF}"), T::Eof]
    );
    // Raw line feeds are dropped, carriage returns kept; UTF-8 passes through.
    assert_eq!(kinds("\"a\nb\r\nc↑😀\""), vec![st("ab\rc↑😀"), T::Eof]);
}

#[test]
fn unknown_escapes_drop_the_backslash_and_keep_the_character() {
    // OpenSCAD 2021.01 prints no warning for these.
    assert_eq!(
        kinds(r#""a\qb\x80\u12g\U12345""#),
        vec![st("aqbx80u12gU12345"), T::Eof]
    );
}

#[test]
fn unterminated_strings_and_comments_are_errors() {
    let (k, d) = lex("x = \"abc");
    assert_eq!(k, vec![id("x"), T::Assign, st("abc"), T::Eof]);
    assert_eq!(d[0].message, "unterminated string");
    assert_eq!(d[0].span, Some(Span::new(FileId(0), 4, 5)));
    let (k, d) = lex("a /* never closed");
    assert_eq!(k, vec![id("a"), T::Eof]);
    assert_eq!(d[0].message, "unterminated comment");
    assert!(d[0].is_error());
}

#[test]
fn comments_do_not_nest() {
    assert_eq!(
        kinds("a // c */ b\n c /* x /* y */ d"),
        vec![id("a"), id("c"), id("d"), T::Eof]
    );
    assert_eq!(kinds("/**/x/***/"), vec![id("x"), T::Eof]);
}

#[test]
fn special_whitespace_and_bad_characters() {
    assert_eq!(
        kinds("a\u{A0}b\u{FEFF}c\t\r\nd"),
        vec![id("a"), id("b"), id("c"), id("d"), T::Eof]
    );
    let (k, _) = lex("a é↑ b @ ' \u{FFFD}");
    assert_eq!(
        k,
        vec![
            id("a"),
            T::Error('é'),
            id("b"),
            T::Error('@'),
            T::Error('\''),
            T::Error('\u{FFFD}'),
            T::Eof
        ]
    );
    // A bare Latin-1 no-break space decodes to U+00A0, other invalid bytes to U+FFFD.
    assert_eq!(
        decode_source(b"a\xA0b\xC2c\xFFd"),
        "a\u{A0}b\u{A0}c\u{FFFD}d"
    );
    assert_eq!(
        kinds(&decode_source(b"a\xA0b")),
        vec![id("a"), id("b"), T::Eof]
    );
}

#[test]
fn operators() {
    assert_eq!(
        kinds("<= >= == != && || << >> ; { } ( ) [ ] , = ? : . ! # % * + - / ^ < > & | ~"),
        vec![
            T::Le,
            T::Ge,
            T::EqEq,
            T::Ne,
            T::AndAnd,
            T::OrOr,
            T::Shl,
            T::Shr,
            T::Semi,
            T::LBrace,
            T::RBrace,
            T::LParen,
            T::RParen,
            T::LBracket,
            T::RBracket,
            T::Comma,
            T::Assign,
            T::Question,
            T::Colon,
            T::Dot,
            T::Bang,
            T::Hash,
            T::Percent,
            T::Star,
            T::Plus,
            T::Minus,
            T::Slash,
            T::Caret,
            T::Lt,
            T::Gt,
            T::Amp,
            T::Pipe,
            T::Tilde,
            T::Eof
        ]
    );
    assert_eq!(
        kinds("a<=-b"),
        vec![id("a"), T::Le, T::Minus, id("b"), T::Eof]
    );
    assert_eq!(kinds("\x03"), vec![T::Eot, T::Eof]);
}

#[test]
fn include_and_use_paths() {
    let inc = |s: &str| T::Include(Rc::from(s));
    let usee = |s: &str| T::Use(Rc::from(s));
    assert_eq!(
        kinds("include <a b/c.scad>"),
        vec![inc("a b/c.scad"), T::Eof]
    );
    assert_eq!(
        kinds("include\n\t <x.scad>use<y.scad>"),
        vec![inc("x.scad"), usee("y.scad"), T::Eof]
    );
    assert_eq!(
        kinds("include = 1"),
        vec![id("include"), T::Assign, num(1.0), T::Eof]
    );
    // Line breaks and tabs inside `<…>` are dropped (silently, as in OpenSCAD 2021.01).
    assert_eq!(kinds("include <a\nb\t.scad>"), vec![inc("ab.scad"), T::Eof]);
    assert_eq!(kinds("use <a\r\n>"), vec![usee("a"), T::Eof]);
    let (k, d) = lex("include <never");
    assert_eq!(k, vec![T::Eof]);
    assert_eq!(d[0].message, "unterminated include statement");
}

#[test]
fn spans_and_line_breaks() {
    let (tokens, _) = tokenize(FileId(3), "ab  <=\n\"x\"");
    assert_eq!(tokens[0].span, Span::new(FileId(3), 0, 2));
    assert_eq!(tokens[1].span, Span::new(FileId(3), 4, 6));
    assert_eq!(tokens[2].span, Span::new(FileId(3), 7, 10));
    assert!(!tokens[1].newline_before);
    assert!(tokens[2].newline_before);
    let (tokens, _) = tokenize(FileId(0), "a // c\nb /* \n */ c");
    assert!(tokens[1].newline_before && tokens[2].newline_before);
}

#[test]
fn ten_megabytes_of_noise_lex_quickly() {
    let mut x: u64 = 0x2545F4914F6CDD1D;
    let bytes: Vec<u8> = (0..10_000_000)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 32) as u8
        })
        .collect();
    let text = decode_source(&bytes);
    let (tokens, diags) = tokenize(FileId(0), &text);
    assert!(tokens.len() > 1000);
    assert!(diags.len() <= MAX_DIAGNOSTICS);
}

proptest! {
    #[test]
    fn any_text_lexes_without_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = decode_source(&bytes);
        let (tokens, _) = tokenize(FileId(0), &text);
        prop_assert_eq!(&tokens.last().unwrap().kind, &TokenKind::Eof);
        for t in &tokens {
            prop_assert!(t.span.start <= t.span.end && t.span.end as usize <= text.len());
            prop_assert!(text.is_char_boundary(t.span.start as usize));
            prop_assert!(text.is_char_boundary(t.span.end as usize));
        }
    }

    #[test]
    fn token_soup_lexes_without_panic(parts in proptest::collection::vec(
        prop::sample::select(vec![
            "\"", "\\", "\\x", "\\u12", "\\U", "/*", "*/", "//", "\n", "0x", "1e", ".", "1", "é",
            "include", "use", "<", ">", " ", "\u{A0}", "\u{FEFF}", "$", "a", "=", "\x03",
        ]),
        0..60,
    )) {
        let text: String = parts.concat();
        let (tokens, _) = tokenize(FileId(0), &text);
        prop_assert_eq!(&tokens.last().unwrap().kind, &TokenKind::Eof);
    }
}
