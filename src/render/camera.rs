//! Camera rays: a pinhole, or a thin lens with a circular aperture focused on a plane
//! (PBRT 4th ed., §5.2), and a default camera that frames the model's bounding box from
//! OpenSCAD's default view direction when the scene names none.
//!
//! Image convention: pixel (0, 0) is the top-left; `x` grows to the right, `y` downward.
//! Knows nothing of geometry beyond a bounding box.

use glam::DVec3;

use crate::csg::bounds::Aabb3;
use crate::scene::Camera;
use crate::trace::Ray;

use super::optics::concentric_disk;

/// A camera ready to make rays for one image size.
#[derive(Debug, Clone)]
pub struct CameraRays {
    eye: DVec3,
    /// Unit vectors: right, up (image), forward.
    right: DVec3,
    up: DVec3,
    forward: DVec3,
    /// Half extents of the image plane at distance 1.
    half_w: f64,
    half_h: f64,
    width: u32,
    height: u32,
    lens_radius: f64,
    focus_distance: f64,
}

/// Why a camera cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("camera: {0}")]
pub struct CameraError(pub String);

impl CameraRays {
    pub fn new(camera: &Camera, width: u32, height: u32) -> Result<CameraRays, CameraError> {
        let forward = (camera.center - camera.eye).normalize_or_zero();
        if forward == DVec3::ZERO || !forward.is_finite() {
            return Err(CameraError(
                "eye and center are the same point; move the eye away from the center".into(),
            ));
        }
        let right = forward.cross(camera.up).normalize_or_zero();
        if right == DVec3::ZERO || !right.is_finite() {
            return Err(CameraError(
                "up is parallel to the viewing direction; choose another up vector".into(),
            ));
        }
        if !(camera.fov > 0.0 && camera.fov < 180.0) {
            return Err(CameraError(format!(
                "fov must be in (0, 180) degrees, got {}",
                camera.fov
            )));
        }
        if width == 0 || height == 0 {
            return Err(CameraError("the image has no pixels".into()));
        }
        let up = right.cross(forward);
        let half_h = (camera.fov.to_radians() / 2.0).tan();
        let half_w = half_h * width as f64 / height as f64;
        let focus_distance = camera
            .focus_distance
            .unwrap_or_else(|| (camera.center - camera.eye).length());
        Ok(CameraRays {
            eye: camera.eye,
            right,
            up,
            forward,
            half_w,
            half_h,
            width,
            height,
            lens_radius: camera.aperture.max(0.0) / 2.0,
            focus_distance,
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn eye(&self) -> DVec3 {
        self.eye
    }

    pub fn forward(&self) -> DVec3 {
        self.forward
    }

    /// The ray through film position `(px, py)` in pixels (continuous: the pixel (i, j)
    /// covers [i, i+1) × [j, j+1)), with lens sample `(lu, lv)` in [0, 1)². Unit direction.
    pub fn ray(&self, px: f64, py: f64, lu: f64, lv: f64) -> Ray {
        let sx = (2.0 * px / self.width as f64 - 1.0) * self.half_w;
        let sy = (1.0 - 2.0 * py / self.height as f64) * self.half_h;
        let dir = (self.forward + self.right * sx + self.up * sy).normalize();
        if self.lens_radius <= 0.0 {
            return Ray::new(self.eye, dir);
        }
        // The point in focus lies on the plane at focus_distance along forward.
        let focus = self.eye + dir * (self.focus_distance / dir.dot(self.forward));
        let (dx, dy) = concentric_disk(lu, lv);
        let origin = self.eye + (self.right * dx + self.up * dy) * self.lens_radius;
        Ray::new(origin, (focus - origin).normalize())
    }
}

/// OpenSCAD's default view (`$vpr = [55, 0, 25]`): the direction from the centre to the eye.
fn default_view_direction() -> DVec3 {
    let (rx, rz) = (55f64.to_radians(), 25f64.to_radians());
    DVec3::new(rz.sin() * rx.sin(), -rz.cos() * rx.sin(), rx.cos())
}

/// A camera looking at the centre of `bbox` from OpenSCAD's default direction, far enough
/// that the bounding sphere fits the narrower field of view with a 10 % margin; z up,
/// vertical field of view 40°.
pub fn framing_camera(bbox: &Aabb3, width: u32, height: u32) -> Camera {
    let fov: f64 = 40.0;
    let (center, radius) = if bbox.is_empty() {
        (DVec3::ZERO, 1.0)
    } else {
        let r = 0.5 * (bbox.max - bbox.min).length();
        ((bbox.min + bbox.max) * 0.5, if r > 0.0 { r } else { 1.0 })
    };
    let half_v = (fov.to_radians() / 2.0).tan();
    let half_h = half_v * width.max(1) as f64 / height.max(1) as f64;
    let half = half_v.min(half_h).atan();
    let distance = 1.1 * radius / half.sin();
    Camera {
        eye: center + default_view_direction() * distance,
        center,
        up: DVec3::Z,
        fov,
        aperture: 0.0,
        focus_distance: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera {
            eye: DVec3::new(0.0, -10.0, 0.0),
            center: DVec3::ZERO,
            up: DVec3::Z,
            fov: 90.0,
            aperture: 0.0,
            focus_distance: None,
        }
    }

    #[test]
    fn pinhole_corners_span_the_field_of_view() {
        let c = CameraRays::new(&cam(), 200, 100).unwrap();
        let centre = c.ray(100.0, 50.0, 0.5, 0.5);
        assert!((centre.dir - DVec3::Y).length() < 1e-15);
        // Top edge: 45° up (fov 90°); right edge: atan(2) (aspect 2).
        let top = c.ray(100.0, 0.0, 0.5, 0.5).dir;
        assert!((top.z.atan2(top.y) - std::f64::consts::FRAC_PI_4).abs() < 1e-14);
        let right = c.ray(200.0, 50.0, 0.5, 0.5).dir;
        assert!((right.x.atan2(right.y) - 2f64.atan()).abs() < 1e-14);
    }

    #[test]
    fn thin_lens_rays_meet_on_the_focus_plane() {
        let mut c = cam();
        c.aperture = 2.0;
        c.focus_distance = Some(7.0);
        let r = CameraRays::new(&c, 64, 64).unwrap();
        let target = |lu, lv| {
            let ray = r.ray(10.0, 20.0, lu, lv);
            ray.at((7.0 - (ray.origin.y + 10.0)) / ray.dir.y)
        };
        let a = target(0.1, 0.9);
        let b = target(0.8, 0.3);
        assert!((a - b).length() < 1e-12, "{a} {b}");
        assert!((a.y + 3.0).abs() < 1e-12);
    }

    #[test]
    fn framing_camera_sees_the_whole_box() {
        let b = Aabb3::new(DVec3::new(-1.0, -2.0, 0.0), DVec3::new(3.0, 2.0, 1.0));
        let c = framing_camera(&b, 320, 240);
        let rays = CameraRays::new(&c, 320, 240).unwrap();
        let r = 0.5 * (b.max - b.min).length();
        let d = (c.eye - c.center).length();
        // The bounding sphere's angular radius is below the half fov (vertical, 20°).
        assert!((r / d).asin() < 20f64.to_radians());
        assert!((rays.forward() - (c.center - c.eye).normalize()).length() < 1e-15);
    }

    #[test]
    fn degenerate_cameras_are_errors() {
        let mut c = cam();
        c.up = DVec3::Y;
        assert!(CameraRays::new(&c, 10, 10).is_err());
        let mut c = cam();
        c.eye = c.center;
        assert!(CameraRays::new(&c, 10, 10).is_err());
    }
}
