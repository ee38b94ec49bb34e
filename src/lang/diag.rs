//! Diagnostics: errors and warnings with a source span, a message and what was expected.
//!
//! The language collects [`Diagnostic`]s; rendering them (OpenSCAD's one-line
//! `WARNING: … in file NAME, line N`, or a report with the source line and a caret) is
//! done here as strings, and only the command line prints them.

use super::source::SourceMap;
use crate::span::Span;
use std::fmt::Write as _;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
    /// OpenSCAD's `DEPRECATED:` lines: a warning about a form that will go away.
    Deprecated,
}

/// One error or warning.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    /// The message, in OpenSCAD's words where OpenSCAD has one.
    pub message: String,
    pub span: Option<Span>,
    /// Text under the caret (what was expected, or what is wrong there).
    pub label: Option<String>,
    /// Advice: how to fix it.
    pub help: Option<String>,
}

impl Diagnostic {
    pub fn error(message: impl Into<String>, span: Option<Span>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            message: message.into(),
            span,
            label: None,
            help: None,
        }
    }

    pub fn warning(message: impl Into<String>, span: Option<Span>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            message: message.into(),
            span,
            label: None,
            help: None,
        }
    }

    pub fn deprecated(message: impl Into<String>, span: Option<Span>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Deprecated,
            ..Diagnostic::warning(message, span)
        }
    }

    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = Some(label.into());
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// OpenSCAD's one-line form: `WARNING: msg in file NAME, line N`.
    pub fn openscad_line(&self, sources: &SourceMap) -> String {
        let kind = match self.severity {
            Severity::Error => "ERROR",
            Severity::Warning => "WARNING",
            Severity::Deprecated => "DEPRECATED",
        };
        match self.span {
            Some(span) if (span.file.0 as usize) < sources.len() => {
                let (name, line, _) = sources.locate(span);
                format!("{kind}: {} in file {name}, line {line}", self.message)
            }
            _ => format!("{kind}: {}", self.message),
        }
    }

    /// A report with `file:line:column`, the source line and a caret under the span.
    pub fn report(&self, sources: &SourceMap) -> String {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning | Severity::Deprecated => "warning",
        };
        let mut out = format!("{kind}: {}\n", self.message);
        if let Some(span) = self.span.filter(|s| (s.file.0 as usize) < sources.len()) {
            let file = sources.get(span.file);
            let (line, col) = file.line_col(span.start as usize);
            let _ = writeln!(out, "  --> {}:{line}:{col}", file.path.display());
            let text = file.text.lines().nth(line - 1).unwrap_or("");
            let shown: String = text
                .chars()
                .map(|c| if c == '\t' { ' ' } else { c })
                .collect();
            let width = line_width(text, col, span.len());
            let gutter = line.to_string().len();
            let _ = writeln!(out, "{:gutter$} |", "");
            let _ = writeln!(out, "{line} | {shown}");
            let _ = write!(
                out,
                "{:gutter$} | {}{}",
                "",
                " ".repeat(col - 1),
                "^".repeat(width)
            );
            if let Some(label) = &self.label {
                let _ = write!(out, " {label}");
            }
            out.push('\n');
        } else if let Some(label) = &self.label {
            let _ = writeln!(out, "  {label}");
        }
        if let Some(help) = &self.help {
            let _ = writeln!(out, "  help: {help}");
        }
        out
    }
}

/// Number of caret characters: the span's characters on its first line, at least one.
fn line_width(line: &str, col: usize, span_bytes: usize) -> usize {
    let rest: String = line.chars().skip(col - 1).collect();
    let mut bytes = 0;
    let mut chars = 0;
    for c in rest.chars() {
        if bytes >= span_bytes {
            break;
        }
        bytes += c.len_utf8();
        chars += 1;
    }
    chars.max(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn report_points_a_caret_at_the_span() {
        let mut sources = SourceMap::new();
        let id = sources.add(PathBuf::from("m.scad"), "cube(1);\nsphere(r=);\n".into());
        let d = Diagnostic::error("syntax error", Some(Span::new(id, 18, 19)))
            .with_label("expected an expression");
        let r = d.report(&sources);
        assert!(r.contains("m.scad:2:10"), "{r}");
        assert!(r.contains("2 | sphere(r=);"), "{r}");
        assert!(r.contains("  |          ^ expected an expression"), "{r}");
    }

    #[test]
    fn openscad_line_names_file_and_line() {
        let mut sources = SourceMap::new();
        let id = sources.add(PathBuf::from("/x/a.scad"), "\n\necho(y);".into());
        let d = Diagnostic::warning("Ignoring unknown variable 'y'", Some(Span::new(id, 7, 8)));
        assert_eq!(
            d.openscad_line(&sources),
            "WARNING: Ignoring unknown variable 'y' in file a.scad, line 3"
        );
    }
}
