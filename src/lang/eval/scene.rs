//! The scene statements: `light(...)` and `camera(...)` calls, and the viewport variables
//! `$vpt $vpr $vpd $vpf` assigned at the top level of the model file.
//!
//! OpenSCAD ignores `light` and `camera` as unknown modules (unless the model defines modules
//! of those names, which then win, as user modules win over builtins). csgkit evaluates their
//! arguments and records them in `csg::Tree::scene`, and makes no geometry of them, so the
//! tree and its `.csg` export stay OpenSCAD's. OpenSCAD's warnings about them are kept, as
//! [`Message::OpenScadOnly`], so that echo files still match OpenSCAD's. The viewport
//! variables are read as OpenSCAD 2021.01's `Camera::updateView` reads them after
//! evaluation, with its warnings. What the arguments mean is `scene::resolve`'s business.

use super::args::ArgValue;
use super::{EvalResult, Evaluator, Message};
use crate::csg::{SceneArg, SceneKind, SceneStatement};
use crate::lang::ast::{Argument, Scope};
use crate::lang::diag::Diagnostic;
use crate::lang::eval::Env;
use crate::lang::value::Value;
use crate::span::Span;

/// The statement a module name makes, if it is one.
pub(crate) fn scene_kind(name: &str) -> Option<SceneKind> {
    match name {
        "light" => Some(SceneKind::Light),
        "camera" => Some(SceneKind::Camera),
        _ => None,
    }
}

/// The viewport variables in the order OpenSCAD reads (and warns about) them.
const VIEWPORT_VARIABLES: [&str; 4] = ["$vpr", "$vpt", "$vpd", "$vpf"];

impl Evaluator<'_> {
    /// Records `light(...)` or `camera(...)`; its child block, like that of any module
    /// OpenSCAD does not know, is not instantiated.
    pub(crate) fn scene_statement(
        &mut self,
        kind: SceneKind,
        name: &str,
        name_span: Span,
        args: &[Argument],
        env: &Env,
        span: Span,
    ) -> EvalResult<()> {
        let argv = self.eval_args(args, env)?;
        self.message(Message::OpenScadOnly(Diagnostic::warning(
            format!("Ignoring unknown module '{name}'"),
            Some(name_span),
        )));
        self.scene.push(SceneStatement {
            kind,
            args: argv.iter().map(scene_arg).collect(),
            span,
            under: self.geometry_parents.last().map(|n| n.to_string()),
        });
        Ok(())
    }

    /// After a successful run: the top-level `$vp*` assignments of the model file.
    pub(crate) fn viewport(&mut self, scope: &Scope, file: &Env) {
        let mut args = Vec::new();
        let mut converted = false;
        for name in VIEWPORT_VARIABLES {
            let Some(value) = file.get_local(name).filter(|v| !matches!(v, Value::Undef)) else {
                continue;
            };
            let vector = name == "$vpr" || name == "$vpt";
            if viewport_value_converts(&value, vector) {
                converted = true;
            } else {
                let expected = if vector {
                    "a vec3 or vec2 of numbers"
                } else {
                    "a number"
                };
                self.warn_bare(format!(
                    "Unable to convert {name}={} to {expected}",
                    value.to_echo_string()
                ));
            }
            let span = scope
                .assignments
                .iter()
                .find(|a| &*a.name == name)
                .map(|a| a.value.span)
                .unwrap_or_default();
            args.push(SceneArg {
                name: Some(name.to_string()),
                value: super::module::attr_value(&value),
                span,
            });
        }
        if converted {
            self.message(Message::OpenScadOnly(Diagnostic::warning(
                "Viewall and autocenter disabled in favor of $vp*",
                None,
            )));
        }
        if let Some(first) = args
            .iter()
            .map(|a| a.span)
            .min_by_key(|s| (s.file, s.start))
        {
            self.scene.push(SceneStatement {
                kind: SceneKind::Viewport,
                args,
                span: first,
                under: None,
            });
        }
    }
}

/// OpenSCAD's test: `getVec3` (2 or 3 numbers) for `$vpr $vpt`, a number for `$vpd $vpf`.
fn viewport_value_converts(value: &Value, vector: bool) -> bool {
    match value {
        Value::Number(_) => !vector,
        Value::Vector(items) if vector => {
            (2..=3).contains(&items.len()) && items.iter().all(|v| matches!(v, Value::Number(_)))
        }
        _ => false,
    }
}

fn scene_arg(a: &ArgValue) -> SceneArg {
    SceneArg {
        name: a.name.as_ref().map(|n| n.to_string()),
        value: super::module::attr_value(&a.value),
        span: a.span,
    }
}
