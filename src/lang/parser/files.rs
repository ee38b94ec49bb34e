//! Files of one parse: finding `include`/`use` targets as OpenSCAD does (the including
//! file's directory first, then each library path entry; files already open in the include
//! stack are refused), loading them into the [`SourceMap`], and parsing each `use`d library
//! once (cached by canonical path, cycles skipped).
//!
//! This is the only part of the language that touches the file system.

use super::{ParseOptions, Parser};
use crate::lang::ast::Program;
use crate::lang::diag::Diagnostic;
use crate::lang::lexer::decode_source;
use crate::lang::source::SourceMap;
use crate::span::FileId;
use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};
use std::rc::Rc;

/// Deepest chain of libraries that `use` each other.
const MAX_USE_DEPTH: usize = 64;

pub(super) struct Session<'a> {
    pub sources: &'a mut SourceMap,
    pub options: &'a ParseOptions,
    /// Canonical path of the main file: reassignment warnings compare against it.
    pub main: PathBuf,
    main_dir: PathBuf,
    canon: HashMap<FileId, PathBuf>,
    by_path: HashMap<PathBuf, FileId>,
    texts: HashMap<FileId, Rc<str>>,
    used: HashMap<PathBuf, Rc<Program>>,
    in_progress: Vec<PathBuf>,
    pub diagnostics: Vec<Diagnostic>,
}

/// The canonical form of a path; for a file that does not exist, its absolute form.
fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| {
        if path.is_absolute() {
            path.to_path_buf()
        } else {
            std::env::current_dir()
                .map(|d| d.join(path))
                .unwrap_or_else(|_| path.to_path_buf())
        }
    })
}

/// `path` relative to `base` (both absolute), with `/` separators, as OpenSCAD prints it.
fn relative(path: &Path, base: &Path) -> String {
    let p: Vec<Component> = path.components().collect();
    let b: Vec<Component> = base.components().collect();
    let common = p.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut parts: Vec<String> = vec!["..".to_string(); b.len() - common];
    parts.extend(
        p[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts.join("/")
}

impl<'a> Session<'a> {
    pub fn new(sources: &'a mut SourceMap, options: &'a ParseOptions, main: FileId) -> Session<'a> {
        let main_path = canonical(&sources.get(main).path);
        let main_dir = main_path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let mut s = Session {
            sources,
            options,
            main: main_path.clone(),
            main_dir,
            canon: HashMap::new(),
            by_path: HashMap::new(),
            texts: HashMap::new(),
            used: HashMap::new(),
            in_progress: Vec::new(),
            diagnostics: Vec::new(),
        };
        s.canon.insert(main, main_path.clone());
        s.by_path.insert(main_path, main);
        s
    }

    /// The text of a loaded file, shared by its lexers.
    pub fn text(&mut self, id: FileId) -> Rc<str> {
        if let Some(t) = self.texts.get(&id) {
            return t.clone();
        }
        let t: Rc<str> = Rc::from(self.sources.get(id).text.as_str());
        self.texts.insert(id, t.clone());
        t
    }

    pub fn canon_of(&mut self, id: FileId) -> PathBuf {
        if let Some(c) = self.canon.get(&id) {
            return c.clone();
        }
        let c = canonical(&self.sources.get(id).path);
        self.canon.insert(id, c.clone());
        c
    }

    /// Whether a file is the main file (or the main file included into itself).
    pub fn is_main(&mut self, id: FileId) -> bool {
        self.canon_of(id) == self.main
    }

    /// A file's path relative to the main file's directory, as OpenSCAD names files.
    pub fn relative_name(&mut self, id: FileId) -> String {
        let c = self.canon_of(id);
        relative(&c, &self.main_dir)
    }

    /// Finds `path` as written in an include/use of file `from`: absolute as is; relative in
    /// `from`'s directory, then in each library path entry. Returns the canonical path.
    pub fn resolve(&self, from: FileId, path: &str, open: &[PathBuf]) -> Option<PathBuf> {
        if path.is_empty() {
            return None;
        }
        let valid = |p: PathBuf| -> Option<PathBuf> {
            if !p.is_file() {
                return None;
            }
            let c = std::fs::canonicalize(&p).ok()?;
            (!open.contains(&c)).then_some(c)
        };
        let p = Path::new(path);
        if p.is_absolute() {
            return valid(p.to_path_buf());
        }
        let dir = self.sources.get(from).dir().to_path_buf();
        valid(dir.join(p)).or_else(|| {
            self.options
                .library_path
                .iter()
                .find_map(|lib| valid(lib.join(p)))
        })
    }

    /// Help text for a file that was not found: where it was looked for.
    pub fn search_help(&self, from: FileId, path: &str) -> String {
        let mut dirs = vec![self.sources.get(from).dir().display().to_string()];
        dirs.extend(
            self.options
                .library_path
                .iter()
                .map(|d| d.display().to_string()),
        );
        let dirs: Vec<String> = dirs
            .into_iter()
            .map(|d| if d.is_empty() { ".".to_string() } else { d })
            .collect();
        format!("looked for `{path}` in: {}", dirs.join(", "))
    }

    /// Loads a file by canonical path (once) and returns its id.
    pub fn load(&mut self, canon: &Path) -> Option<FileId> {
        if let Some(&id) = self.by_path.get(canon) {
            return Some(id);
        }
        let bytes = std::fs::read(canon).ok()?;
        let id = self.sources.add(canon.to_path_buf(), decode_source(&bytes));
        self.canon.insert(id, canon.to_path_buf());
        self.by_path.insert(canon.to_path_buf(), id);
        Some(id)
    }

    /// Parses one file, then the libraries it uses (each once per session).
    pub fn parse_file(&mut self, file: FileId) -> Program {
        let canon = self.canon_of(file);
        self.in_progress.push(canon);
        let (scope, uses, diags) = {
            let mut p = Parser::new(self, file);
            let scope = p.parse_top();
            let diags = p.take_diagnostics();
            (scope, std::mem::take(&mut p.uses), diags)
        };
        self.diagnostics.extend(diags);
        let mut programs = Vec::new();
        for path in uses {
            if let Some(p) = self.used.get(&path) {
                programs.push(p.clone());
                continue;
            }
            if self.in_progress.contains(&path) {
                // A cycle of `use`s: the library is being parsed already.
                continue;
            }
            if self.in_progress.len() >= MAX_USE_DEPTH {
                self.diagnostics.push(
                    Diagnostic::error(
                        format!("libraries nested too deep at '{}'", path.display()),
                        None,
                    )
                    .with_help(format!(
                        "more than {MAX_USE_DEPTH} libraries `use` each other in a chain"
                    )),
                );
                continue;
            }
            let Some(id) = self.load(&path) else {
                self.diagnostics.push(Diagnostic::warning(
                    format!("Can't open library '{}'.", path.display()),
                    None,
                ));
                continue;
            };
            let program = Rc::new(self.parse_file(id));
            self.used.insert(path, program.clone());
            programs.push(program);
        }
        self.in_progress.pop();
        Program {
            scope: Rc::new(scope),
            uses: programs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::relative;
    use std::path::Path;

    #[test]
    fn relative_paths_walk_up_and_down() {
        assert_eq!(
            relative(Path::new("/a/b/c.scad"), Path::new("/a/b")),
            "c.scad"
        );
        assert_eq!(
            relative(Path::new("/a/b/lib/c.scad"), Path::new("/a/b")),
            "lib/c.scad"
        );
        assert_eq!(
            relative(Path::new("/a/x/c.scad"), Path::new("/a/b")),
            "../x/c.scad"
        );
    }
}
