//! `light(type = ..., ...)`: point, spot, rectangle, disk and sphere lights, and the
//! environment (a sky at infinity).
//!
//! Every light has `color` (linear RGB ≥ 0, default white) and exactly one of `power`
//! (total flux in watts) or, for the area lights, `radiance` (a number, or an RGB triple
//! that multiplies `color`). The environment takes `radiance` only (it has no finite
//! power), and optionally a gradient: `zenith` and `horizon`, both RGB ≥ 0, multiplying
//! `color · radiance` straight up and at the horizon. Spot angles are half-angles in
//! degrees; directions and normals are stored normalised.

use super::args::{Args, quoted_list, show};
use super::{Emission, Light, LightShape, SceneError};
use crate::csg::{AttrValue, SceneStatement};
use glam::DVec3;

/// The light types and the arguments each takes (besides `type`).
const LIGHT_TYPES: &[(&str, &[&str])] = &[
    ("point", &["position", "power", "color"]),
    (
        "spot",
        &[
            "position",
            "direction",
            "angle",
            "inner_angle",
            "power",
            "color",
        ],
    ),
    (
        "rectangle",
        &[
            "corner",
            "u",
            "v",
            "power",
            "radiance",
            "color",
            "two_sided",
        ],
    ),
    (
        "disk",
        &[
            "center",
            "normal",
            "radius",
            "power",
            "radiance",
            "color",
            "two_sided",
        ],
    ),
    (
        "sphere",
        &["center", "radius", "power", "radiance", "color"],
    ),
    ("environment", &["radiance", "color", "zenith", "horizon"]),
];

/// The names of the light types, in the order the documentation lists them.
pub fn light_type_names() -> Vec<&'static str> {
    LIGHT_TYPES.iter().map(|(n, _)| *n).collect()
}

pub(crate) fn light(statement: &SceneStatement) -> Result<Light, SceneError> {
    let types = light_type_names();
    if let Some(a) = statement.args.iter().find(|a| a.name.is_none()) {
        return Err(
            SceneError::new("light() takes named arguments only", a.span).help(format!(
                "write `type = ` with one of {}, then the type's arguments by name",
                quoted_list(&types)
            )),
        );
    }
    let type_arg = statement
        .args
        .iter()
        .find(|a| a.name.as_deref() == Some("type"));
    let Some(type_arg) = type_arg else {
        return Err(SceneError::new("light() needs `type`", statement.span)
            .help(format!("add `type = ` with one of {}", quoted_list(&types))));
    };
    let AttrValue::Str(kind) = &type_arg.value else {
        return Err(SceneError::new(
            format!(
                "`type` of light() must be a string, got {}",
                show(&type_arg.value)
            ),
            type_arg.span,
        )
        .help(format!("the light types are {}", quoted_list(&types))));
    };
    let Some((kind, params)) = LIGHT_TYPES.iter().find(|(n, _)| n == kind) else {
        return Err(
            SceneError::new(format!("unknown light type \"{kind}\""), type_arg.span)
                .help(format!("the light types are {}", quoted_list(&types))),
        );
    };
    let mut allowed = vec!["type"];
    allowed.extend_from_slice(params);
    if !params.contains(&"radiance")
        && let Some(r) = statement
            .args
            .iter()
            .find(|a| a.name.as_deref() == Some("radiance"))
    {
        return Err(SceneError::new(
            format!("a {kind} light has no surface, so no `radiance`"),
            r.span,
        )
        .help("give its `power` in watts; `radiance` is for rectangle, disk and sphere lights"));
    }
    if !params.contains(&"power")
        && let Some(p) = statement
            .args
            .iter()
            .find(|a| a.name.as_deref() == Some("power"))
    {
        return Err(SceneError::new(
            format!("an {kind} light surrounds the scene, so it has no finite `power`"),
            p.span,
        )
        .help("give its `radiance` (W·sr⁻¹·m⁻²), a number or [r, g, b]"));
    }
    let args = Args::new(statement, format!("light(type = \"{kind}\")"), &allowed)?;
    let mut color = match args.get("color") {
        Some(c) => args.scale_rgb(c)?,
        None => DVec3::ONE,
    };
    if *kind == "environment" {
        return environment(&args, color);
    }
    let emission = emission(&args, &mut color)?;
    let shape = match *kind {
        "point" => LightShape::Point {
            position: args.point(args.require("position", "[x, y, z]")?)?,
        },
        "spot" => spot(&args)?,
        "rectangle" => rectangle(&args)?,
        "disk" => LightShape::Disk {
            center: args.point(args.require("center", "[x, y, z]")?)?,
            normal: unit(args.direction(args.require("normal", "[x, y, z]")?)?),
            radius: radius(&args)?,
            two_sided: two_sided(&args)?,
        },
        _ => LightShape::Sphere {
            center: args.point(args.require("center", "[x, y, z]")?)?,
            radius: radius(&args)?,
        },
    };
    Ok(Light {
        shape,
        color,
        emission,
    })
}

/// Exactly one of `power` and `radiance`; an RGB radiance is folded into `color`.
fn emission(args: &Args, color: &mut DVec3) -> Result<Emission, SceneError> {
    let power = args.get("power");
    let radiance = args.get("radiance");
    match (power, radiance) {
        (Some(p), None) => Ok(Emission::Power(args.number(
            p,
            |x| x >= 0.0,
            "a power in watts ≥ 0",
        )?)),
        (None, Some(r)) => match &r.value {
            AttrValue::List(_) => {
                *color *= args.scale_rgb(r)?;
                Ok(Emission::Radiance(1.0))
            }
            _ => Ok(Emission::Radiance(args.number(
                r,
                |x| x >= 0.0,
                "a radiance ≥ 0 (a number or [r, g, b])",
            )?)),
        },
        (Some(_), Some(r)) => Err(SceneError::new(
            format!("{} has both `power` and `radiance`", args.what()),
            r.span,
        )
        .help("give one: `power` (watts) or `radiance` (W·sr⁻¹·m⁻²)")),
        (None, None) => {
            let form = if args.what().contains("point") || args.what().contains("spot") {
                "`power = watts`".to_string()
            } else {
                "`power = watts` or `radiance = value`".to_string()
            };
            Err(
                SceneError::new(format!("{} needs `power`", args.what()), args.span())
                    .help(format!("add {form}")),
            )
        }
    }
}

/// `light(type = "environment", ...)`: `radiance` required, `zenith` and `horizon` both
/// or neither.
fn environment(args: &Args, mut color: DVec3) -> Result<Light, SceneError> {
    if args.get("radiance").is_none() {
        return Err(
            SceneError::new(format!("{} needs `radiance`", args.what()), args.span()).help(
                "add `radiance = L` (W·sr⁻¹·m⁻²): the sky has no finite power, so no `power`",
            ),
        );
    }
    let emission = emission(args, &mut color)?;
    let gradient = match (args.get("zenith"), args.get("horizon")) {
        (None, None) => None,
        (Some(z), Some(h)) => Some((args.scale_rgb(z)?, args.scale_rgb(h)?)),
        (Some(a), None) | (None, Some(a)) => {
            return Err(SceneError::new(
                format!(
                    "{} has `{}` without `{}`",
                    args.what(),
                    a.name.as_deref().unwrap_or("?"),
                    if a.name.as_deref() == Some("zenith") {
                        "horizon"
                    } else {
                        "zenith"
                    }
                ),
                a.span,
            )
            .help("a gradient needs both colours: `zenith = [r, g, b], horizon = [r, g, b]`"));
        }
    };
    Ok(Light {
        shape: LightShape::Environment { gradient },
        color,
        emission,
    })
}

fn spot(args: &Args) -> Result<LightShape, SceneError> {
    let position = args.point(args.require("position", "[x, y, z]")?)?;
    let direction = unit(args.direction(args.require("direction", "[x, y, z]")?)?);
    let outer = match args.get("angle") {
        Some(a) => args.number(
            a,
            |x| x > 0.0 && x <= 90.0,
            "a half-angle in degrees in (0, 90]",
        )?,
        None => 30.0,
    };
    let inner = match args.get("inner_angle") {
        Some(a) => args.number(
            a,
            |x| (0.0..=outer).contains(&x),
            &format!(
                "a half-angle in degrees in [0, angle = {}]",
                crate::numfmt::echo(outer)
            ),
        )?,
        None => outer * 0.8,
    };
    Ok(LightShape::Spot {
        position,
        direction,
        inner_angle: inner,
        outer_angle: outer,
    })
}

fn rectangle(args: &Args) -> Result<LightShape, SceneError> {
    let corner = args.point(args.require("corner", "[x, y, z]")?)?;
    let u = args.direction(args.require("u", "[x, y, z]")?)?;
    let v_arg = args.require("v", "[x, y, z]")?;
    let v = args.direction(v_arg)?;
    if u.cross(v).length() <= 1e-12 * u.length() * v.length() {
        return Err(SceneError::new(
            format!("`u` and `v` of {} are parallel", args.what()),
            v_arg.span,
        )
        .help("the rectangle is corner + s·u + t·v: give two edges at an angle"));
    }
    Ok(LightShape::Rectangle {
        corner,
        edge_u: u,
        edge_v: v,
        two_sided: two_sided(args)?,
    })
}

/// `v / |v|`: dividing rounds once, so [3, 0, 4] gives exactly [0.6, 0, 0.8].
fn unit(v: DVec3) -> DVec3 {
    v / v.length()
}

fn radius(args: &Args) -> Result<f64, SceneError> {
    args.number(args.require("radius", "r")?, |x| x > 0.0, "a radius > 0")
}

fn two_sided(args: &Args) -> Result<bool, SceneError> {
    match args.get("two_sided") {
        Some(a) => args.boolean(a),
        None => Ok(false),
    }
}
