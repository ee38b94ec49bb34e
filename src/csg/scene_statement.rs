//! Scene statements recorded beside the evaluated tree: `light(...)`, `camera(...)` and
//! OpenSCAD's viewport variables `$vpt $vpr $vpd $vpf` assigned at the top level of the
//! model file.
//!
//! OpenSCAD ignores `light` and `camera` as unknown modules, so they make no geometry and
//! appear nowhere in [`Tree::roots`](super::Tree::roots) (nor in the `.csg` export); their
//! arguments are kept here, evaluated, with spans, for `scene::resolve` to check. This module
//! knows nothing of what the arguments mean.

use super::AttrValue;
use crate::span::Span;

/// Which statement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneKind {
    /// `light(...)`.
    Light,
    /// `camera(...)`.
    Camera,
    /// The top-level assignments to `$vpt $vpr $vpd $vpf`; each is an argument named after
    /// its variable (`$vpr` …), spanning the assigned expression.
    Viewport,
}

/// One evaluated argument.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneArg {
    /// `None` for a positional argument.
    pub name: Option<String>,
    pub value: AttrValue,
    /// The whole argument (`name = value`).
    pub span: Span,
}

/// One scene statement, in evaluation order.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneStatement {
    pub kind: SceneKind,
    pub args: Vec<SceneArg>,
    /// The whole call (or, for [`SceneKind::Viewport`], the first assignment).
    pub span: Span,
    /// The geometry module (`translate`, `color`, `union` …) the statement was evaluated
    /// under, innermost first; `None` at the top level, or inside user modules and control
    /// flow (`for`, `if`, `let`) only. Lights and cameras take world coordinates, so a
    /// transform around them would be silently lost: the resolver reports it.
    pub under: Option<String>,
}

impl SceneStatement {
    /// The statement's name as written: `light`, `camera` or `$vp*`.
    pub fn name(&self) -> &'static str {
        match self.kind {
            SceneKind::Light => "light",
            SceneKind::Camera => "camera",
            SceneKind::Viewport => "$vp*",
        }
    }
}
