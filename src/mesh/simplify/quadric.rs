//! Garland–Heckbert error quadrics: the area-weighted sum of squared distances to a set of
//! planes, `Q(p) = Σ wᵢ (nᵢ·p − dᵢ)²`, stored as the symmetric 3×3 `A = Σ wᵢ nᵢnᵢᵀ`, the
//! vector `b = Σ wᵢ dᵢ nᵢ` and the scalar `c = Σ wᵢ dᵢ²`, so `Q(p) = pᵀAp − 2bᵀp + c`.
//!
//! The minimiser solves `A p = b`, which is singular on a flat patch (rank 1) and along a
//! crease (rank 2); as in dual contouring ([`crate::mesh::qef`]) it is solved about a
//! reference point with the eigenvalues below [`TRUNCATE`] of the largest dropped
//! (Lindstrom 2000), so the free directions keep the reference point's coordinates.
//! Quadrics are kept relative to an origin near the mesh (the first vertex) so that
//! `pᵀAp − 2bᵀp + c` does not cancel catastrophically far from the world origin.
//! Knows only linear algebra.

use glam::{DMat3, DVec3};

use crate::mesh::qef::{TRUNCATE, symmetric_eigen};

/// An error quadric (see the module docs), in coordinates relative to some fixed origin.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Quadric {
    a: [f64; 6],
    b: DVec3,
    c: f64,
    /// The sum of the weights (the area the planes stand for).
    pub weight: f64,
}

impl Quadric {
    /// The quadric of the plane through `point` with unit normal `normal`, weighted by `w`.
    pub fn plane(point: DVec3, normal: DVec3, w: f64) -> Quadric {
        let n = normal;
        let d = n.dot(point);
        Quadric {
            a: [
                w * n.x * n.x,
                w * n.x * n.y,
                w * n.x * n.z,
                w * n.y * n.y,
                w * n.y * n.z,
                w * n.z * n.z,
            ],
            b: n * (w * d),
            c: w * d * d,
            weight: w,
        }
    }

    fn matrix(&self) -> DMat3 {
        let a = &self.a;
        DMat3::from_cols(
            DVec3::new(a[0], a[1], a[2]),
            DVec3::new(a[1], a[3], a[4]),
            DVec3::new(a[2], a[4], a[5]),
        )
    }

    /// `Q(p)`, clamped at 0 (rounding can make it slightly negative).
    pub fn error(&self, p: DVec3) -> f64 {
        let ap = self.matrix() * p;
        (p.dot(ap) - 2.0 * self.b.dot(p) + self.c).max(0.0)
    }

    /// The minimiser, with the free directions (eigenvalues below `TRUNCATE` of the
    /// largest) left at `reference`'s coordinates.
    pub fn minimiser(&self, reference: DVec3) -> DVec3 {
        let m = self.matrix();
        let (values, vectors) = symmetric_eigen(m);
        let top = values.abs().max_element();
        if top.is_nan() || top <= 0.0 {
            return reference;
        }
        let residual = self.b - m * reference;
        let mut x = DVec3::ZERO;
        for k in 0..3 {
            let lambda = values[k];
            if lambda.abs() > TRUNCATE * top {
                let v = vectors.col(k);
                x += v * (v.dot(residual) / lambda);
            }
        }
        reference + x
    }
}

impl std::ops::Add for Quadric {
    type Output = Quadric;
    fn add(self, o: Quadric) -> Quadric {
        let mut a = self.a;
        for (x, y) in a.iter_mut().zip(o.a) {
            *x += y;
        }
        Quadric {
            a,
            b: self.b + o.b,
            c: self.c + o.c,
            weight: self.weight + o.weight,
        }
    }
}

impl std::ops::AddAssign for Quadric {
    fn add_assign(&mut self, o: Quadric) {
        *self = *self + o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_is_the_weighted_squared_distance_to_the_planes() {
        let q = Quadric::plane(DVec3::new(0.0, 0.0, 1.0), DVec3::Z, 2.0)
            + Quadric::plane(DVec3::new(3.0, 0.0, 0.0), DVec3::X, 1.0);
        let p = DVec3::new(1.0, 5.0, 4.0);
        // 2·(4 − 1)² + 1·(1 − 3)² = 18 + 4.
        assert!((q.error(p) - 22.0).abs() < 1e-12);
        assert_eq!(q.weight, 3.0);
    }

    #[test]
    fn three_planes_have_their_corner_as_minimiser() {
        let corner = DVec3::new(1.0, -2.0, 0.5);
        let q = Quadric::plane(corner, DVec3::X, 1.0)
            + Quadric::plane(corner, DVec3::Y, 0.5)
            + Quadric::plane(corner, DVec3::Z, 3.0);
        let x = q.minimiser(DVec3::new(7.0, 7.0, 7.0));
        assert!((x - corner).length() < 1e-14, "{x}");
        assert!(q.error(x) < 1e-24);
    }

    #[test]
    fn a_crease_keeps_the_reference_coordinate_along_it() {
        // Planes x = 1 and y = 2 meet in the line (1, 2, z): the reference's z is kept.
        let q = Quadric::plane(DVec3::new(1.0, 0.0, 0.0), DVec3::X, 1.0)
            + Quadric::plane(DVec3::new(0.0, 2.0, 0.0), DVec3::Y, 1.0);
        let x = q.minimiser(DVec3::new(0.3, 0.4, 0.7));
        assert!((x - DVec3::new(1.0, 2.0, 0.7)).length() < 1e-14, "{x}");
    }

    #[test]
    fn a_flat_patch_projects_the_reference_onto_its_plane() {
        let n = DVec3::new(1.0, 2.0, 2.0) / 3.0;
        let q = Quadric::plane(DVec3::new(3.0, 0.0, 0.0), n, 1.0);
        let r = DVec3::new(0.5, 0.5, 0.5);
        let x = q.minimiser(r);
        // pᵀAp − 2bᵀp + c cancels terms of size d² = 1 here: rounding leaves ~1e-16.
        assert!(q.error(x) < 1e-14);
        // Moved along the normal only.
        assert!((x - r).cross(n).length() < 1e-14);
    }
}
