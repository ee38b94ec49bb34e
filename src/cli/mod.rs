//! One file per subcommand that is more than a few lines (argument struct and the function
//! that runs it); shared helpers (`load`, `lowered`, `progress_bar`, `emit`) are in `main.rs`.
pub mod bench;
pub mod check;
pub mod mesh;
pub mod render;
pub mod study;
