//! Materials from the `$` attributes: `$material` and its parameters, checked where they
//! are written, then combined per leaf (innermost setting wins, as lowering merges them)
//! with the leaf's `color()` as albedo.
//!
//! Attributes that do not apply to a leaf's material (an `$ior` over a diffuse part) are
//! ignored: a subtree may hold parts of several materials. `$` names that are not material
//! attributes are the model's own and are left alone.

use super::args::{bad_value, number, quoted_list, show, vec3};
use super::{Material, SceneError};
use crate::csg::lowered::Leaf;
use crate::csg::{AttrValue, Node, SceneArg, Tree};
use crate::span::Span;
use glam::DVec3;

/// The values `$material` takes.
pub const MATERIAL_NAMES: &[&str] = &["diffuse", "glossy", "mirror", "metal", "glass", "emissive"];

/// Albedo without a `color()`.
const DEFAULT_ALBEDO: DVec3 = DVec3::new(0.8, 0.8, 0.8);
/// Mirror and metal tint without `$tint` or `color()`.
const DEFAULT_TINT: DVec3 = DVec3::new(0.9, 0.9, 0.9);

/// Checks every material attribute of every node, at the argument that sets it.
pub(crate) fn check_tree(tree: &Tree) -> Result<(), SceneError> {
    let mut stack: Vec<&Node> = tree.roots.iter().collect();
    while let Some(node) = stack.pop() {
        for (i, (name, value)) in node.attrs.iter().enumerate() {
            let span = node.attr_spans.get(i).copied().unwrap_or(node.span);
            check_attr(name, value, span)?;
        }
        stack.extend(node.children.iter());
    }
    Ok(())
}

/// One attribute's value, if it is a material attribute.
fn check_attr(name: &str, value: &AttrValue, span: Span) -> Result<(), SceneError> {
    if matches!(value, AttrValue::Undef) {
        return Ok(());
    }
    match name {
        "$material" => material_name(value, span).map(|_| ()),
        "$roughness" => roughness(value, span).map(|_| ()),
        "$tint" => unit_rgb(name, value, span).map(|_| ()),
        "$ior" => ior(value, span).map(|_| ()),
        "$absorption" => absorption(value, span).map(|_| ()),
        "$absorption_distance" => absorption_distance(value, span).map(|_| ()),
        "$radiance" => radiance(value, span).map(|_| ()),
        _ => Ok(()),
    }
}

fn bad(name: &str, value: &AttrValue, span: Span, expected: &str) -> SceneError {
    let arg = SceneArg {
        name: Some(name.to_string()),
        value: value.clone(),
        span,
    };
    bad_value("a material", &arg, expected)
}

fn material_name(value: &AttrValue, span: Span) -> Result<&'static str, SceneError> {
    let found = match value {
        AttrValue::Str(s) => MATERIAL_NAMES.iter().find(|n| **n == s.as_str()),
        _ => None,
    };
    found.copied().ok_or_else(|| {
        let message = match value {
            AttrValue::Str(s) => format!("unknown material \"{s}\""),
            other => format!("`$material` must be a name, got {}", show(other)),
        };
        SceneError::new(message, span)
            .help(format!("the materials are {}", quoted_list(MATERIAL_NAMES)))
    })
}

fn roughness(value: &AttrValue, span: Span) -> Result<f64, SceneError> {
    number(value)
        .filter(|r| (0.0..=1.0).contains(r))
        .ok_or_else(|| bad("$roughness", value, span, "a number in [0, 1]"))
}

fn unit_rgb(name: &str, value: &AttrValue, span: Span) -> Result<DVec3, SceneError> {
    vec3(value)
        .filter(|c| c.min_element() >= 0.0 && c.max_element() <= 1.0)
        .ok_or_else(|| {
            bad(
                name,
                value,
                span,
                "a colour [r, g, b] with components in [0, 1]",
            )
        })
}

fn ior(value: &AttrValue, span: Span) -> Result<f64, SceneError> {
    number(value).filter(|n| *n >= 1.0).ok_or_else(|| {
        bad("$ior", value, span, "an index of refraction ≥ 1")
            .help("glass is about 1.5, water 1.33, diamond 2.42")
    })
}

fn absorption(value: &AttrValue, span: Span) -> Result<DVec3, SceneError> {
    vec3(value)
        .filter(|c| c.min_element() > 0.0 && c.max_element() <= 1.0)
        .ok_or_else(|| {
            bad(
                "$absorption",
                value,
                span,
                "the colour [r, g, b] left after `$absorption_distance`, components in (0, 1]",
            )
        })
}

fn absorption_distance(value: &AttrValue, span: Span) -> Result<f64, SceneError> {
    number(value)
        .filter(|d| *d > 0.0)
        .ok_or_else(|| bad("$absorption_distance", value, span, "a distance > 0"))
}

/// A number L (grey, `[L, L, L]`) or an RGB triple, ≥ 0.
fn radiance(value: &AttrValue, span: Span) -> Result<DVec3, SceneError> {
    number(value)
        .map(DVec3::splat)
        .or_else(|| vec3(value))
        .filter(|c| c.min_element() >= 0.0)
        .ok_or_else(|| {
            bad(
                "$radiance",
                value,
                span,
                "a radiance ≥ 0: a number or [r, g, b]",
            )
        })
}

/// The material of one leaf, from its merged attributes and colour.
pub(crate) fn leaf_material(leaf: &Leaf) -> Result<Material, SceneError> {
    let span = leaf.span;
    let attr = |name: &str| leaf.attr(name).filter(|v| !matches!(v, AttrValue::Undef));
    let color = leaf.color.map(|c| DVec3::new(c[0], c[1], c[2]));
    let albedo = color.unwrap_or(DEFAULT_ALBEDO);
    let tint = || match attr("$tint") {
        Some(t) => unit_rgb("$tint", t, span),
        None => Ok(color.unwrap_or(DEFAULT_TINT)),
    };
    let name = match attr("$material") {
        Some(v) => material_name(v, span)?,
        None => "diffuse",
    };
    Ok(match name {
        "diffuse" => Material::Diffuse { albedo },
        "glossy" => {
            let roughness = match attr("$roughness") {
                Some(r) => roughness(r, span)?,
                None => 0.3,
            };
            if roughness == 0.0 {
                return Err(
                    SceneError::new("a glossy material needs `$roughness` > 0", span)
                        .help("for a perfect reflection use $material = \"mirror\" or \"metal\""),
                );
            }
            Material::Glossy { albedo, roughness }
        }
        "mirror" => Material::Mirror { tint: tint()? },
        "metal" => Material::Metal {
            tint: tint()?,
            roughness: match attr("$roughness") {
                Some(r) => roughness(r, span)?,
                None => 0.0,
            },
        },
        "glass" => Material::Glass {
            ior: match attr("$ior") {
                Some(v) => ior(v, span)?,
                None => 1.5,
            },
            absorption: match attr("$absorption") {
                Some(v) => absorption(v, span)?,
                None => DVec3::ONE,
            },
            absorption_distance: match attr("$absorption_distance") {
                Some(v) => absorption_distance(v, span)?,
                None => 1.0,
            },
        },
        _ => match attr("$radiance") {
            Some(v) => Material::Emissive {
                radiance: radiance(v, span)?,
                albedo,
            },
            None => {
                return Err(
                    SceneError::new("an emissive material needs `$radiance`", span).help(
                        "add `$radiance = L` (grey) or `$radiance = [r, g, b]`, in W·sr⁻¹·m⁻²",
                    ),
                );
            }
        },
    })
}
