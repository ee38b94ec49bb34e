//! Fabrication meshes: the exact solid turned into a closed, edge-manifold, outward-oriented
//! triangle mesh, and the checks every mesh passes before it is written.
//!
//! Sources: surface nets (Gibson 1998, via the fast-surface-nets crate), dual contouring with
//! QEF vertex placement (Ju, Losasso, Schaefer & Warren, "Dual Contouring of Hermite Data",
//! 2002; Schaefer & Warren for rank-deficient QEFs and manifold vertex splitting).
//!
//! Knows the lowered tree, `trace` and `sdf`; knows nothing of the language or of file
//! formats (those are in `io`).

mod indexed;

pub use indexed::{IndexedMesh, Part};
pub mod validate;
