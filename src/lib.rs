//! csgkit: constructive solid geometry in the OpenSCAD language.
//!
//! A tour: source text → [`lang`] (lex, parse, evaluate) → [`csg::Tree`] (primitives,
//! transforms, booleans, with spans back to the source) → lowered tree → consumers
//! (exact ray tracing, meshing, rendering) → [`io`] (file formats).
//!
//! Conventions, kept everywhere: right-handed, z up (OpenSCAD's); matrices are row-major
//! 4×4 as OpenSCAD prints them, and transforms are named by the spaces they map
//! (`world_from_local`); signed distance is negative inside; triangles wind
//! counter-clockwise seen from outside. The library returns typed errors and never panics
//! on user input; only the command line prints.

pub mod accel;
pub mod bench;
pub mod csg;
pub mod io;
pub mod lang;
pub mod mesh;
pub mod numfmt;
pub mod props;
pub mod render;
pub mod scene;
pub mod sdf;
pub mod span;
pub mod trace;
