//! Printing expressions as OpenSCAD prints them (placeholder).
use super::ast::Expr;
use std::fmt;

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "<expr>")
    }
}
