//! The scene around the solid: materials per leaf, lights and the camera, as written in the
//! model language (`$material` and friends on any module call; `light(...)` and
//! `camera(...)` statements, which OpenSCAD ignores with a warning).
//!
//! Knows the csg tree (leaves and their `$` attributes); knows nothing of the language's
//! source text or of rendering algorithms (`render` consumes this).

mod types;

pub use types::{Camera, Emission, Light, LightShape, Material, Scene};
