//! Builtin functions (placeholder).
