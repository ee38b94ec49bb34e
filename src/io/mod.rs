//! Writers and readers of file formats; no geometry algorithms here.
//!
//! * [`csg_text`]: OpenSCAD's `.csg` export of the evaluated tree (current and 2021.01).
//! * [`tree_json`]: the lowered tree as `csgkit-tree` JSON (`docs/tree-json.md`).
//! * [`atomic`]: writing output files atomically.

pub mod atomic;
pub mod csg_text;
pub mod gltf;
pub mod mesh_format;
pub mod stl;
pub mod tree_json;

pub use csg_text::{CsgDialect, write_csg};
pub use tree_json::write_json;
