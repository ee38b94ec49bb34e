//! The quadric error function of dual contouring: the point that best fits a set of
//! tangent planes, with the rank-deficient handling of Schaefer and Warren.
//!
//! Minimises `Σ (nᵢ·(x − pᵢ))²` over planes through the exact crossings `pᵢ` with exact
//! unit normals `nᵢ` (Ju, Losasso, Schaefer & Warren, "Dual Contouring of Hermite Data",
//! SIGGRAPH 2002). The system `AᵀA x = Aᵀb` is solved about the mass point `m` (the mean of
//! the crossings) with a pseudo-inverse whose eigenvalues below `TRUNCATE` times the largest
//! are dropped (Lindstrom 2000; Schaefer & Warren, "Dual Contouring: The Secret Sauce",
//! 2002): three independent planes meet in a corner, two in the point of their line nearest
//! `m`, one (a flat or gently curved patch) gives `m` moved onto the plane. The eigen
//! decomposition is Jacobi's method on the symmetric 3×3 matrix. Knows only linear algebra.

use glam::{DMat3, DVec3};

/// Relative eigenvalue cut-off of the pseudo-inverse.
pub const TRUNCATE: f64 = 0.02;

/// Accumulated planes.
#[derive(Debug, Clone, Copy, Default)]
pub struct Qef {
    points: [DVec3; 12],
    normals: [DVec3; 12],
    n: usize,
}

impl Qef {
    pub fn add(&mut self, point: DVec3, normal: DVec3) {
        if self.n < 12 {
            self.points[self.n] = point;
            self.normals[self.n] = normal;
            self.n += 1;
        }
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The mean of the crossings.
    pub fn mass_point(&self) -> DVec3 {
        self.points[..self.n].iter().copied().sum::<DVec3>() / self.n.max(1) as f64
    }

    /// The minimiser (nearest the mass point where the planes leave freedom).
    pub fn solve(&self) -> DVec3 {
        let m = self.mass_point();
        let mut ata = DMat3::ZERO;
        let mut atb = DVec3::ZERO;
        for (p, n) in self.points[..self.n].iter().zip(&self.normals[..self.n]) {
            ata += outer(*n, *n);
            atb += *n * n.dot(*p - m);
        }
        let (values, vectors) = symmetric_eigen(ata);
        let top = values.abs().max_element();
        if top <= 0.0 {
            return m;
        }
        let mut x = DVec3::ZERO;
        for k in 0..3 {
            let lambda = values[k];
            if lambda.abs() > TRUNCATE * top {
                let v = vectors.col(k);
                x += v * (v.dot(atb) / lambda);
            }
        }
        m + x
    }

    /// The residual `Σ (nᵢ·(x − pᵢ))²` at `x`.
    pub fn error(&self, x: DVec3) -> f64 {
        self.points[..self.n]
            .iter()
            .zip(&self.normals[..self.n])
            .map(|(p, n)| n.dot(x - *p).powi(2))
            .sum()
    }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Eigenvalues and eigenvectors (as columns) of a symmetric matrix, by cyclic Jacobi
/// rotations.
#[allow(clippy::needless_range_loop)]
pub fn symmetric_eigen(m: DMat3) -> (DVec3, DMat3) {
    let mut a = m.to_cols_array_2d();
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..32 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let diag = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * diag || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // a ← Jᵀ a J on rows/columns p and q (a is symmetric; index [col][row]).
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let values = DVec3::new(a[0][0], a[1][1], a[2][2]);
    // v is stored row-major here: v[row][col]; columns are eigenvectors.
    let vectors = DMat3::from_cols(
        DVec3::new(v[0][0], v[1][0], v[2][0]),
        DVec3::new(v[0][1], v[1][1], v[2][1]),
        DVec3::new(v[0][2], v[1][2], v[2][2]),
    );
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_decomposition_reconstructs_the_matrix() {
        let m = DMat3::from_cols(
            DVec3::new(4.0, 1.0, -2.0),
            DVec3::new(1.0, 3.0, 0.5),
            DVec3::new(-2.0, 0.5, 1.0),
        );
        let (l, v) = symmetric_eigen(m);
        for k in 0..3 {
            let x = v.col(k);
            assert!((m * x - x * l[k]).length() < 1e-12, "{k}");
            assert!((x.length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn three_planes_meet_in_the_box_corner() {
        let mut q = Qef::default();
        let corner = DVec3::new(1.0, 2.0, 3.0);
        q.add(DVec3::new(1.0, 2.3, 2.9), DVec3::X);
        q.add(DVec3::new(0.7, 2.0, 2.95), DVec3::Y);
        q.add(DVec3::new(0.9, 2.1, 3.0), DVec3::Z);
        q.add(DVec3::new(1.0, 1.8, 2.8), DVec3::X);
        assert!((q.solve() - corner).length() < 1e-14);
    }

    #[test]
    fn two_planes_give_the_point_of_their_line_nearest_the_mass_point() {
        let mut q = Qef::default();
        q.add(DVec3::new(1.0, 0.5, 0.2), DVec3::X);
        q.add(DVec3::new(0.5, 1.0, 0.6), DVec3::Y);
        let x = q.solve();
        assert!((x - DVec3::new(1.0, 1.0, 0.4)).length() < 1e-14, "{x}");
    }

    #[test]
    fn one_plane_projects_the_mass_point() {
        let mut q = Qef::default();
        let n = DVec3::new(1.0, 1.0, 0.0).normalize();
        q.add(DVec3::new(1.0, 0.0, 0.0), n);
        q.add(DVec3::new(0.0, 1.0, 0.3), n);
        let x = q.solve();
        assert!(n.dot(x - DVec3::X).abs() < 1e-14);
        assert!((x - q.mass_point()).length() < 1e-14);
    }
}
