//! The scene around the solid: materials per leaf, lights and the camera, as written in the
//! model language (`$material` and friends on any module call; `light(...)` and
//! `camera(...)` statements, which OpenSCAD ignores with a warning; OpenSCAD's viewport
//! variables `$vpt $vpr $vpd $vpf`).
//!
//! [`resolve`] checks every value and reports the first problem with the span of the
//! argument at fault and what was expected. The syntax and the choices made (README,
//! "Scene description"):
//! * a material is inherited by the subtree of the module call that sets it, the innermost
//!   setting winning; OpenSCAD's `color()` RGB is the albedo, taken as *linear* RGB (OpenSCAD
//!   itself treats colours as sRGB-encoded display colours; a renderer needs reflectances,
//!   and the published reflectances of test scenes are given linear);
//! * `camera(...)` wins over `$vp*` (a model may set both: `$vp*` for OpenSCAD's window,
//!   `camera` for csgkit); `$vp*` not assigned keep the values the variables have during
//!   evaluation (`$vpt = [0,0,0]`, `$vpr = [0,0,0]`, `$vpd = 500`, `$vpf = 22.5`);
//! * the default studio lights are used only when the model has neither a `light(...)` nor
//!   an emissive solid.
//!
//! Knows the csg tree (leaves and their `$` attributes, scene statements); knows nothing of
//! the language's source text or of rendering algorithms (`render` consumes this).

mod args;
mod camera;
mod lights;
mod materials;
mod types;

pub use camera::camera_from_viewport;
pub use materials::MATERIAL_NAMES;
pub use types::{Camera, Emission, Light, LightShape, Material, Scene};

use crate::csg::{LoweredTree, SceneKind, Tree};
use crate::span::Span;

/// Why a scene could not be resolved, with the span of the argument or statement at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct SceneError {
    pub message: String,
    pub span: Span,
    /// What to write instead (the valid names, the expected form …).
    pub help: Option<String>,
}

impl SceneError {
    pub(crate) fn new(message: impl Into<String>, span: Span) -> SceneError {
        SceneError {
            message: message.into(),
            span,
            help: None,
        }
    }

    pub(crate) fn help(mut self, help: impl Into<String>) -> SceneError {
        self.help = Some(help.into());
        self
    }
}

/// Resolves the scene of an evaluated model: one material per leaf of `lowered` (which
/// must be `lower(tree)`), its lights and its camera.
pub fn resolve(tree: &Tree, lowered: &LoweredTree) -> Result<Scene, SceneError> {
    materials::check_tree(tree)?;
    let materials = lowered
        .leaves
        .iter()
        .map(materials::leaf_material)
        .collect::<Result<Vec<_>, _>>()?;
    let mut lights = Vec::new();
    let mut camera = None;
    let mut camera_span = None;
    let mut viewport = None;
    for statement in &tree.scene {
        if let Some(parent) = &statement.under {
            return Err(SceneError::new(
                format!(
                    "{}() is inside {parent}(): lights and cameras take world coordinates, so \
                     the {parent}() would not apply to it",
                    statement.name()
                ),
                statement.span,
            )
            .help(format!(
                "move the {}() to the top level of the file (a user module, `for` or `if` \
                 around it is fine) and give it world coordinates",
                statement.name()
            )));
        }
        match statement.kind {
            SceneKind::Light => lights.push(lights::light(statement)?),
            SceneKind::Camera => {
                if camera_span.is_some() {
                    return Err(SceneError::new(
                        "a second camera(): a model has at most one camera",
                        statement.span,
                    )
                    .help("remove all camera() statements but one"));
                }
                camera = Some(camera::camera(statement)?);
                camera_span = Some(statement.span);
            }
            SceneKind::Viewport => viewport = Some(camera::viewport(statement)?),
        }
    }
    let emissive = materials
        .iter()
        .any(|m| matches!(m, Material::Emissive { .. }));
    Ok(Scene {
        default_lights: lights.is_empty() && !emissive,
        materials,
        lights,
        camera: camera.or(viewport),
    })
}
