//! The indexed triangle mesh shared by the mesher, the validator and the file formats.

/// A coloured part of a mesh: a run of triangles with one colour (OpenSCAD's `color()`).
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// RGBA in [0, 1]; `None` for uncoloured geometry.
    pub color: Option<[f64; 4]>,
    /// Triangles `first_triangle .. first_triangle + triangle_count` of the mesh.
    pub first_triangle: usize,
    pub triangle_count: usize,
}

/// Triangles over shared vertices, counter-clockwise seen from outside.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IndexedMesh {
    pub positions: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
    /// Colour runs covering all triangles in order; empty means one uncoloured part.
    pub parts: Vec<Part>,
}

impl IndexedMesh {
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The three corners of triangle `i`.
    pub fn corners(&self, i: usize) -> [[f64; 3]; 3] {
        let [a, b, c] = self.triangles[i];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Signed volume by the divergence theorem (positive for an outward-oriented closed mesh);
    /// the sixfold volumes are summed before the one division, so a unit cube gives exactly 1.
    pub fn signed_volume(&self) -> f64 {
        let sixfold: f64 = (0..self.triangles.len())
            .map(|i| {
                let [a, b, c] = self.corners(i);
                let cross = [
                    b[1] * c[2] - b[2] * c[1],
                    b[2] * c[0] - b[0] * c[2],
                    b[0] * c[1] - b[1] * c[0],
                ];
                a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]
            })
            .sum();
        sixfold / 6.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_tetrahedron_has_volume_one_sixth() {
        let mesh = IndexedMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            parts: Vec::new(),
        };
        assert!((mesh.signed_volume() - 1.0 / 6.0).abs() < 1e-15);
    }
}
