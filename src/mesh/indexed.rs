//! The indexed triangle mesh shared by the mesher, the validator and the file formats.

use glam::DVec3;

/// The nearest point STL and glTF can store (`f32` coordinates). The mesher rounds every
/// vertex it places to this, so the mesh it validates is the mesh that is written: a valid
/// mesh in `f64` whose nearly coplanar triangles round into each other would otherwise be
/// written broken.
pub fn storable(p: DVec3) -> DVec3 {
    p.as_vec3().as_dvec3()
}

/// The farthest [`storable`] moves a point whose coordinates are at most `magnitude` in
/// absolute value: half a unit in the last place of `f32` per coordinate.
pub fn storable_error(magnitude: f64) -> f64 {
    0.5 * 3f64.sqrt() * f32::EPSILON as f64 * magnitude
}

/// The largest absolute coordinate of `positions` (0 for none).
pub fn magnitude(positions: &[DVec3]) -> f64 {
    positions
        .iter()
        .fold(0.0f64, |m, p| m.max(p.abs().max_element()))
}

/// A step that moves a point at `p` by at least a few `f32` units in the last place, so
/// that two points that far apart stay apart once [`storable`].
pub fn storable_step(p: DVec3) -> f64 {
    4.0 * f32::EPSILON as f64 * p.abs().max_element()
}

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
