//! The source files of one evaluation: their names, text and line tables.
//!
//! Spans index into these files; this is the one place that turns a span into
//! `file:line:column` (1-based, columns counted in characters).

use crate::span::{FileId, Span};
use std::path::{Path, PathBuf};

/// One loaded source file.
#[derive(Debug, Clone)]
pub struct SourceFile {
    /// Path as given or resolved (used for relative `include`/`use`).
    pub path: PathBuf,
    /// Name shown in diagnostics (`file.scad`, as OpenSCAD shows it: the file name only).
    pub name: String,
    pub text: String,
    line_starts: Vec<usize>,
}

impl SourceFile {
    pub fn new(path: PathBuf, text: String) -> SourceFile {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.to_string_lossy().into_owned());
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        SourceFile {
            path,
            name,
            text,
            line_starts,
        }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line];
        let col = self
            .text
            .get(start..offset)
            .map(|s| s.chars().count())
            .unwrap_or(offset - start);
        (line + 1, col + 1)
    }

    /// Directory that relative `include`/`use` paths start from.
    pub fn dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("."))
    }
}

/// All files of one evaluation, indexed by [`FileId`].
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file. The first file is the model; later files (included or used) are
    /// named by their path relative to the model's directory, as OpenSCAD names them.
    pub fn add(&mut self, path: PathBuf, text: String) -> FileId {
        let mut file = SourceFile::new(path, text);
        if let Some(root) = self.files.first() {
            let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
            let dir = match root.dir() {
                d if d.as_os_str().is_empty() => Path::new("."),
                d => d,
            };
            if let Ok(rel) = canonical(&file.path).strip_prefix(canonical(dir)) {
                file.name = rel.to_string_lossy().into_owned();
            }
        }
        self.files.push(file);
        FileId((self.files.len() - 1) as u32)
    }

    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    /// The file already loaded from `path`, if any.
    pub fn find(&self, path: &Path) -> Option<FileId> {
        self.files
            .iter()
            .position(|f| f.path == path)
            .map(|i| FileId(i as u32))
    }

    pub fn len(&self) -> usize {
        self.files.len()
    }

    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// `(file name, line, column)` of the start of a span.
    pub fn locate(&self, span: Span) -> (&str, usize, usize) {
        let f = self.get(span.file);
        let (l, c) = f.line_col(span.start as usize);
        (&f.name, l, c)
    }

    /// 1-based line of the start of a span (for OpenSCAD-style `line N` messages).
    pub fn line(&self, span: Span) -> usize {
        self.locate(span).1
    }
}
