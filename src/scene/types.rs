//! The resolved scene: every value checked, in world units, ready for a renderer.

use glam::DVec3;

/// What a surface does with light. Colours are linear RGB in [0, 1] unless stated.
#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    /// Lambertian; the default, with OpenSCAD's `color()` (or a light grey) as albedo.
    Diffuse { albedo: DVec3 },
    /// Diffuse base under a rough specular coat; `roughness` in (0, 1].
    Glossy { albedo: DVec3, roughness: f64 },
    /// A perfect mirror, tinted.
    Mirror { tint: DVec3 },
    /// A conductor: tinted reflection, `roughness` in [0, 1] (0 is a mirror).
    Metal { tint: DVec3, roughness: f64 },
    /// A smooth dielectric with exact Fresnel; `absorption` is the colour transmitted after
    /// `absorption_distance` model units of travel inside (Beer's law), white for none.
    Glass {
        ior: f64,
        absorption: DVec3,
        absorption_distance: f64,
    },
    /// A diffuse surface that also emits `radiance` (W·sr⁻¹·m⁻² per unit area, linear RGB).
    Emissive { radiance: DVec3, albedo: DVec3 },
}

/// How bright a light is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Emission {
    /// Total emitted power (flux) in watts, per colour channel after multiplying by `color`.
    Power(f64),
    /// Emitted radiance of an area light's surface (area lights only).
    Radiance(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub enum LightShape {
    Point {
        position: DVec3,
    },
    /// A point light restricted to a cone around `direction`: full intensity inside
    /// `inner_angle`, falling smoothly to zero at `outer_angle` (degrees, half-angles).
    Spot {
        position: DVec3,
        direction: DVec3,
        inner_angle: f64,
        outer_angle: f64,
    },
    /// A parallelogram `corner + s·edge_u + t·edge_v`, s, t in [0, 1]; emits on the side of
    /// `edge_u × edge_v` (and the other side too when `two_sided`).
    Rectangle {
        corner: DVec3,
        edge_u: DVec3,
        edge_v: DVec3,
        two_sided: bool,
    },
    /// A disk facing `normal` (and away from it too when `two_sided`).
    Disk {
        center: DVec3,
        normal: DVec3,
        radius: f64,
        two_sided: bool,
    },
    /// A sphere emitting outward.
    Sphere {
        center: DVec3,
        radius: f64,
    },
    /// Light from infinitely far in every direction (a sky), `color · radiance`; with a
    /// `gradient` (zenith, horizon colours multiplying it), `horizon` at and below the
    /// horizon blending linearly in the direction's z to `zenith` straight up.
    Environment {
        gradient: Option<(DVec3, DVec3)>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    pub shape: LightShape,
    /// Linear RGB, multiplies the emission.
    pub color: DVec3,
    pub emission: Emission,
}

/// A pinhole camera, or a thin lens when `aperture` > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    pub eye: DVec3,
    pub center: DVec3,
    pub up: DVec3,
    /// Vertical field of view in degrees.
    pub fov: f64,
    /// Lens diameter in model units; 0 for a pinhole.
    pub aperture: f64,
    /// Distance from the eye to the plane in focus; `None` focuses at `center`.
    pub focus_distance: Option<f64>,
}

/// Everything a renderer needs besides the solid itself.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// One material per leaf of the lowered tree, indexed by `LeafId`.
    pub materials: Vec<Material>,
    pub lights: Vec<Light>,
    /// The camera the model asked for (`camera(...)`, or OpenSCAD's `$vp*`), `None` to frame
    /// the bounding box.
    pub camera: Option<Camera>,
    /// No light was given: the renderer uses its default studio rig.
    pub default_lights: bool,
}
