//! Axis-aligned bounding boxes, and the tight boxes of transformed primitives.
//!
//! Every box here is computed in f64 without padding: it is the exact box of the exact
//! shape up to the rounding of a few operations. Consumers that cull rays against boxes
//! should pad them by a few ulps of the box's scale. Tight boxes of transformed shapes:
//! a box by its corners (Arvo's method, exact for affine maps); a sphere (an ellipsoid
//! after the map) from the norms of the matrix rows; a disc (an ellipse after the map)
//! from the rows restricted to the disc's plane, which makes cylinders and cone frustums,
//! the convex hulls of their two rim circles, exact as well. Pure geometry: nothing here
//! knows about the language, files or the tree.

use glam::{DAffine2, DAffine3, DVec2, DVec3};

/// An axis-aligned box in 3D. Empty when `min > max` on some axis ([`Aabb3::EMPTY`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb3 {
    pub min: DVec3,
    pub max: DVec3,
}

/// An axis-aligned box in 2D. Empty when `min > max` on some axis ([`Aabb2::EMPTY`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb2 {
    pub min: DVec2,
    pub max: DVec2,
}

macro_rules! aabb_common {
    ($name:ident, $vec:ty) => {
        impl $name {
            /// The empty box: the identity of [`Self::union`].
            pub const EMPTY: $name = $name {
                min: <$vec>::INFINITY,
                max: <$vec>::NEG_INFINITY,
            };

            pub fn new(min: $vec, max: $vec) -> $name {
                $name { min, max }
            }

            /// The smallest box holding all the points (empty for none).
            pub fn from_points<I: IntoIterator<Item = $vec>>(points: I) -> $name {
                points
                    .into_iter()
                    .fold($name::EMPTY, |b, p| $name::new(b.min.min(p), b.max.max(p)))
            }

            /// True if the box holds no point (`min > max` on some axis, or NaN).
            pub fn is_empty(&self) -> bool {
                !(self.min.cmple(self.max).all())
            }

            /// True if the box has a non-empty interior (positive extent on every axis).
            pub fn has_interior(&self) -> bool {
                self.min.cmplt(self.max).all()
            }

            pub fn union(&self, other: &$name) -> $name {
                $name::new(self.min.min(other.min), self.max.max(other.max))
            }

            /// The overlap of two boxes; empty (`is_empty`) when they are disjoint.
            pub fn intersection(&self, other: &$name) -> $name {
                $name::new(self.min.max(other.min), self.max.min(other.max))
            }

            /// True if the interiors overlap (boxes that only touch do not).
            pub fn overlaps(&self, other: &$name) -> bool {
                self.intersection(other).has_interior()
            }

            /// `max - min` (negative components for an empty box).
            pub fn size(&self) -> $vec {
                self.max - self.min
            }

            pub fn center(&self) -> $vec {
                (self.min + self.max) * 0.5
            }

            pub fn contains(&self, p: $vec) -> bool {
                self.min.cmple(p).all() && p.cmple(self.max).all()
            }

            /// The largest absolute coordinate of the box (0 for an empty box): a scale for
            /// relative tolerances.
            pub fn magnitude(&self) -> f64 {
                if self.is_empty() {
                    0.0
                } else {
                    self.min.abs().max(self.max.abs()).max_element()
                }
            }
        }
    };
}

aabb_common!(Aabb3, DVec3);
aabb_common!(Aabb2, DVec2);

impl Aabb3 {
    /// The 8 corners (bit 0 picks x, bit 1 y, bit 2 z from `max`).
    pub fn corners(&self) -> [DVec3; 8] {
        std::array::from_fn(|i| {
            DVec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }

    /// The exact box of this box mapped by `m` (Arvo's method).
    pub fn transformed(&self, m: &DAffine3) -> Aabb3 {
        if self.is_empty() {
            return Aabb3::EMPTY;
        }
        let c = m.transform_point3(self.center());
        let h = self.size() * 0.5;
        let a = m.matrix3;
        let half = DVec3::new(
            a.row(0).abs().dot(h),
            a.row(1).abs().dot(h),
            a.row(2).abs().dot(h),
        );
        Aabb3::new(c - half, c + half)
    }
}

impl Aabb2 {
    pub fn corners(&self) -> [DVec2; 4] {
        [
            self.min,
            DVec2::new(self.max.x, self.min.y),
            self.max,
            DVec2::new(self.min.x, self.max.y),
        ]
    }

    /// The exact box of this box mapped by `m`.
    pub fn transformed(&self, m: &DAffine2) -> Aabb2 {
        if self.is_empty() {
            return Aabb2::EMPTY;
        }
        let c = m.transform_point2(self.center());
        let h = self.size() * 0.5;
        let a = m.matrix2;
        let half = DVec2::new(a.row(0).abs().dot(h), a.row(1).abs().dot(h));
        Aabb2::new(c - half, c + half)
    }
}

/// The box of the ball of radius `r` about the local origin, mapped by `m` (an ellipsoid).
pub fn sphere_bounds(r: f64, m: &DAffine3) -> Aabb3 {
    let a = m.matrix3;
    let half = DVec3::new(a.row(0).length(), a.row(1).length(), a.row(2).length()) * r;
    Aabb3::new(m.translation - half, m.translation + half)
}

/// The box of the disc of radius `r` in the local plane `z = z0`, centred on the z axis,
/// mapped by `m` (an ellipse in space).
pub fn disc_bounds(r: f64, z0: f64, m: &DAffine3) -> Aabb3 {
    let a = m.matrix3;
    let c = m.transform_point3(DVec3::new(0.0, 0.0, z0));
    let half = DVec3::new(
        a.row(0).truncate().length(),
        a.row(1).truncate().length(),
        a.row(2).truncate().length(),
    ) * r;
    Aabb3::new(c - half, c + half)
}

/// The box of the cone frustum along local +z from `z0` (radius `r1`) to `z1` (radius
/// `r2`), mapped by `m`: the union of its two rim discs, exact because a frustum is their
/// convex hull.
pub fn frustum_bounds(z0: f64, z1: f64, r1: f64, r2: f64, m: &DAffine3) -> Aabb3 {
    disc_bounds(r1, z0, m).union(&disc_bounds(r2, z1, m))
}

/// The box of the disc of radius `r` about the local origin, mapped by `m` (an ellipse).
pub fn circle_bounds(r: f64, m: &DAffine2) -> Aabb2 {
    let a = m.matrix2;
    let half = DVec2::new(a.row(0).length(), a.row(1).length()) * r;
    Aabb2::new(m.translation - half, m.translation + half)
}

/// The box of the points mapped by `m`.
pub fn points_bounds<'a, I: IntoIterator<Item = &'a DVec3>>(points: I, m: &DAffine3) -> Aabb3 {
    Aabb3::from_points(points.into_iter().map(|p| m.transform_point3(*p)))
}

/// The 2D box of the annular sector `rmin ≤ r ≤ rmax`, `0 ≤ φ ≤ angle` (degrees,
/// `0 < angle ≤ 360`, counter-clockwise from +x).
pub fn sector_bounds(rmin: f64, rmax: f64, angle: f64) -> Aabb2 {
    if angle >= 360.0 {
        return Aabb2::new(DVec2::splat(-rmax), DVec2::splat(rmax));
    }
    let dir = |deg: f64| {
        let (s, c) = sin_cos_degrees(deg);
        DVec2::new(c, s)
    };
    let mut b = Aabb2::from_points([
        dir(0.0) * rmin,
        dir(0.0) * rmax,
        dir(angle) * rmin,
        dir(angle) * rmax,
    ]);
    for k in 1..4 {
        let a = 90.0 * k as f64;
        if a < angle {
            b = b.union(&Aabb2::from_points([dir(a) * rmax]));
        }
    }
    b
}

/// `(sin, cos)` of an angle in degrees, exact at multiples of 90°.
pub fn sin_cos_degrees(deg: f64) -> (f64, f64) {
    let d = deg.rem_euclid(360.0);
    if d == 0.0 {
        (0.0, 1.0)
    } else if d == 90.0 {
        (1.0, 0.0)
    } else if d == 180.0 {
        (0.0, -1.0)
    } else if d == 270.0 {
        (-1.0, 0.0)
    } else {
        d.to_radians().sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DMat3;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).abs().max_element() < 1e-12
    }

    #[test]
    fn empty_box_rules() {
        assert!(Aabb3::EMPTY.is_empty());
        let a = Aabb3::new(DVec3::ZERO, DVec3::ONE);
        assert_eq!(Aabb3::EMPTY.union(&a), a);
        let b = Aabb3::new(DVec3::splat(2.0), DVec3::splat(3.0));
        assert!(a.intersection(&b).is_empty());
        let touching = Aabb3::new(DVec3::new(1.0, 0.0, 0.0), DVec3::new(2.0, 1.0, 1.0));
        assert!(!a.intersection(&touching).is_empty());
        assert!(!a.overlaps(&touching));
        assert!(a.overlaps(&Aabb3::new(DVec3::splat(0.5), DVec3::splat(4.0))));
    }

    #[test]
    fn rotated_box_matches_corners() {
        let m = DAffine3::from_rotation_z(0.3) * DAffine3::from_rotation_x(1.1);
        let b = Aabb3::new(DVec3::new(-1.0, -2.0, 0.0), DVec3::new(1.0, 2.0, 3.0));
        let by_corners = Aabb3::from_points(b.corners().map(|c| m.transform_point3(c)));
        let t = b.transformed(&m);
        assert!(close(t.min, by_corners.min) && close(t.max, by_corners.max));
    }

    #[test]
    fn ellipsoid_bounds_are_analytic() {
        // scale (1,2,3) then rotate 90° about z: extents (2,1,3).
        let m = DAffine3::from_rotation_z(std::f64::consts::FRAC_PI_2)
            * DAffine3::from_scale(DVec3::new(1.0, 2.0, 3.0));
        let b = sphere_bounds(1.0, &m);
        assert!(close(b.max, DVec3::new(2.0, 1.0, 3.0)));
        // a sheared ellipsoid: x' = x + y. Extent along x is sqrt(2).
        let shear = DAffine3::from_mat3(DMat3::from_cols(
            DVec3::X,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::Z,
        ));
        let b = sphere_bounds(1.0, &shear);
        assert!((b.max.x - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn tilted_cylinder_bounds() {
        // A cylinder r=1, h=2 rotated 90° about x lies along -y: x, z in [-1,1], y in [-2,0].
        let m = DAffine3::from_rotation_x(std::f64::consts::FRAC_PI_2);
        let b = frustum_bounds(0.0, 2.0, 1.0, 1.0, &m);
        assert!(close(b.min, DVec3::new(-1.0, -2.0, -1.0)));
        assert!(close(b.max, DVec3::new(1.0, 0.0, 1.0)));
        // Tilted by 45° about x: the rim discs give z extent sin(45)*1 + cos(45)*2 above.
        let m = DAffine3::from_rotation_x(std::f64::consts::FRAC_PI_4);
        let b = frustum_bounds(0.0, 2.0, 1.0, 1.0, &m);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((b.max.z - (2.0 * s + s)).abs() < 1e-12);
        assert!((b.min.z + s).abs() < 1e-12);
        // A cone (r2 = 0) has its apex as the top.
        let b = frustum_bounds(0.0, 2.0, 1.0, 0.0, &DAffine3::IDENTITY);
        assert!(close(b.max, DVec3::new(1.0, 1.0, 2.0)));
    }

    #[test]
    fn sector_box() {
        let b = sector_bounds(1.0, 2.0, 90.0);
        assert!((b.min - DVec2::new(0.0, 0.0)).abs().max_element() < 1e-12);
        assert!((b.max - DVec2::new(2.0, 2.0)).abs().max_element() < 1e-12);
        let b = sector_bounds(1.0, 2.0, 180.0);
        assert_eq!(b.min, DVec2::new(-2.0, 0.0));
        assert_eq!(b.max, DVec2::new(2.0, 2.0));
        assert_eq!(sin_cos_degrees(-90.0), (-1.0, 0.0));
    }
}
