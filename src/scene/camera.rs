//! The camera: `camera(eye, center, up, fov, aperture, focus_distance)`, or OpenSCAD's
//! viewport variables `$vpt $vpr $vpd $vpf`.
//!
//! OpenSCAD's viewport (OpenSCAD 2021.01, `GLView::setupCamera` and `Camera::setVpr`): the
//! modelview matrix is `L · Rx(90 − rx) · Ry(−ry) · Rz(−rz) · T(−$vpt)` with
//! `[rx, ry, rz] = $vpr` in degrees and `L` a look-at from `(0, −$vpd, 0)` towards the
//! origin with `+z` up; the projection is `gluPerspective($vpf, …)`, so `$vpf` is the
//! vertical field of view. Hence, with `R⁻¹ = Rz(rz) · Ry(ry) · Rx(rx − 90)`:
//! `center = $vpt`, `eye = $vpt + R⁻¹ · (0, −$vpd, 0)`, `up = R⁻¹ · (0, 0, 1)`. `$vpr =
//! [0, 0, 0]` looks straight down with +y up the screen, `[90, 0, 0]` looks along +y.

use super::args::{Args, bad_value, number};
use super::{Camera, SceneError};
use crate::csg::bounds::sin_cos_degrees;
use crate::csg::{AttrValue, SceneArg, SceneStatement};
use glam::{DMat3, DVec3};

const CAMERA_ARGS: &[&str] = &["eye", "center", "up", "fov", "aperture", "focus_distance"];

pub(crate) fn camera(statement: &SceneStatement) -> Result<Camera, SceneError> {
    let args = Args::new(statement, "camera()".into(), CAMERA_ARGS)?;
    let eye = args.point(args.require("eye", "[x, y, z]")?)?;
    let center_arg = args.require("center", "[x, y, z]")?;
    let center = args.point(center_arg)?;
    if eye == center {
        return Err(SceneError::new(
            "`eye` and `center` of camera() are the same point",
            center_arg.span,
        )
        .help("`center` is the point looked at: it must differ from `eye`"));
    }
    let up = match args.get("up") {
        Some(u) => {
            let up = args.direction(u)?;
            if up.normalize().cross((center - eye).normalize()).length() < 1e-9 {
                return Err(SceneError::new(
                    "`up` of camera() is parallel to the direction of view",
                    u.span,
                )
                .help("give an `up` at an angle to `center - eye`"));
            }
            up
        }
        None => DVec3::Z,
    };
    if args.get("up").is_none() && DVec3::Z.cross((center - eye).normalize()).length() < 1e-9 {
        return Err(SceneError::new(
            "camera() looks straight along z, parallel to the default `up = [0, 0, 1]`",
            args.span(),
        )
        .help("give an `up`, e.g. `up = [0, 1, 0]`"));
    }
    let fov = match args.get("fov") {
        Some(f) => args.number(
            f,
            |x| x > 0.0 && x < 180.0,
            "a vertical field of view in degrees in (0, 180)",
        )?,
        None => 40.0,
    };
    let aperture = match args.get("aperture") {
        Some(a) => args.number(a, |x| x >= 0.0, "a lens diameter ≥ 0 (0 for a pinhole)")?,
        None => 0.0,
    };
    let focus_distance = match args.get("focus_distance") {
        Some(f) => Some(args.number(f, |x| x > 0.0, "a distance > 0")?),
        None => None,
    };
    Ok(Camera {
        eye,
        center,
        up,
        fov,
        aperture,
        focus_distance,
    })
}

/// The camera of OpenSCAD's viewport variables (module documentation); angles in degrees.
pub fn camera_from_viewport(vpt: DVec3, vpr: DVec3, vpd: f64, vpf: f64) -> Camera {
    let view_to_world = rotation_z(vpr.z) * rotation_y(vpr.y) * rotation_x(vpr.x - 90.0);
    Camera {
        eye: vpt + view_to_world * DVec3::new(0.0, -vpd, 0.0),
        center: vpt,
        up: view_to_world * DVec3::Z,
        fov: vpf,
        aperture: 0.0,
        focus_distance: None,
    }
}

// Right-handed rotations about the axes (OpenGL's `glRotated`), exact at multiples of 90°.
fn rotation_x(degrees: f64) -> DMat3 {
    let (s, c) = sin_cos_degrees(degrees);
    DMat3::from_cols(DVec3::X, DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c))
}

fn rotation_y(degrees: f64) -> DMat3 {
    let (s, c) = sin_cos_degrees(degrees);
    DMat3::from_cols(DVec3::new(c, 0.0, -s), DVec3::Y, DVec3::new(s, 0.0, c))
}

fn rotation_z(degrees: f64) -> DMat3 {
    let (s, c) = sin_cos_degrees(degrees);
    DMat3::from_cols(DVec3::new(c, s, 0.0), DVec3::new(-s, c, 0.0), DVec3::Z)
}

/// The `$vp*` statement: unset variables keep their evaluation-time values.
pub(crate) fn viewport(statement: &SceneStatement) -> Result<Camera, SceneError> {
    let what = "the viewport";
    let get = |name: &str| {
        statement
            .args
            .iter()
            .find(|a| a.name.as_deref() == Some(name))
    };
    let vector = |name: &str| -> Result<DVec3, SceneError> {
        match get(name) {
            Some(a) => vec23(a).ok_or_else(|| {
                bad_value(what, a, "a vector [x, y, z] or [x, y] of finite numbers")
            }),
            None => Ok(DVec3::ZERO),
        }
    };
    let vpt = vector("$vpt")?;
    let vpr = vector("$vpr")?;
    let vpd = match get("$vpd") {
        Some(a) => number(&a.value)
            .filter(|d| *d > 0.0)
            .ok_or_else(|| bad_value(what, a, "a distance > 0"))?,
        None => 500.0,
    };
    let vpf = match get("$vpf") {
        Some(a) => number(&a.value)
            .filter(|f| *f > 0.0 && *f < 180.0)
            .ok_or_else(|| bad_value(what, a, "a field of view in degrees in (0, 180)"))?,
        None => 22.5,
    };
    Ok(camera_from_viewport(vpt, vpr, vpd, vpf))
}

/// Two or three finite numbers (OpenSCAD's `getVec3`, z defaulting to 0).
fn vec23(a: &SceneArg) -> Option<DVec3> {
    let AttrValue::List(items) = &a.value else {
        return None;
    };
    let n = |i: usize| items.get(i).map(number).unwrap_or(Some(0.0));
    if !(2..=3).contains(&items.len()) {
        return None;
    }
    Some(DVec3::new(n(0)?, n(1)?, n(2)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn openscad_standard_views_are_exact() {
        // View → Top, Front, Right in OpenSCAD set $vpr to [0,0,0], [90,0,0], [90,0,90].
        let c = camera_from_viewport(DVec3::ZERO, DVec3::ZERO, 7.0, 22.5);
        assert_eq!((c.eye, c.up), (DVec3::new(0.0, 0.0, 7.0), DVec3::Y));
        let c = camera_from_viewport(DVec3::ZERO, DVec3::new(90.0, 0.0, 0.0), 7.0, 22.5);
        assert_eq!((c.eye, c.up), (DVec3::new(0.0, -7.0, 0.0), DVec3::Z));
        let c = camera_from_viewport(DVec3::X, DVec3::new(90.0, 0.0, 90.0), 7.0, 22.5);
        assert_eq!((c.eye, c.up), (DVec3::new(8.0, 0.0, 0.0), DVec3::Z));
    }
}
