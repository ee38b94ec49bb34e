//! The sampling grid: where its points are, how big its cells are, and the keys that name
//! its points, edges and cells globally (so chunks weld by key).
//!
//! **The cell size is the tolerance** (`h = tolerance`). Why: a wall or gap thicker than
//! `h` always contains a plane of samples, so no feature thicker than the tolerance can
//! fall between samples; vertices are placed on the exact surface (see `refine`), so on a
//! smooth surface of curvature radius R the remaining deviation is the chord sag of a
//! triangle, about `h²/(4R)`, far below `h` unless R is under a few cells; planar faces,
//! edges and corners are reproduced to rounding. The grid is offset from the model's box by
//! an irrational fraction of a cell (`1.318…·h` of margin) so that round-number faces do not
//! fall exactly on sample planes.
//!
//! Global sample indices run from −1 to `chunks·C` per axis (`C` = [`CHUNK`] cells per
//! chunk); keys store them shifted by one, 20 bits per axis.

use crate::csg::bounds::Aabb3;
use glam::DVec3;

/// Cells per chunk along each axis (a chunk samples `CHUNK + 2` points per axis:
/// fast-surface-nets' padding rule).
pub const CHUNK: u32 = 32;
/// Largest number of cells along one axis (keys hold 20 bits per axis).
pub const MAX_CELLS_PER_AXIS: u64 = (1 << 20) - 2 * CHUNK as u64;
/// Margin between the model's box and the first sample plane, in cells (irrational part so
/// that faces at round coordinates miss the sample planes).
const MARGIN: f64 = 1.318_309_886_183_791;

/// A regular grid over a model's box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// World position of global sample (0, 0, 0).
    pub origin: DVec3,
    /// Cell size.
    pub h: f64,
    /// Chunks per axis.
    pub chunks: [u32; 3],
}

/// Why a grid cannot be made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridTooLarge {
    pub cells_per_axis: f64,
}

impl Grid {
    /// The grid of cell size `h` covering `bbox` with at least one cell of margin of
    /// samples outside it on every side.
    pub fn new(bbox: &Aabb3, h: f64) -> Result<Grid, GridTooLarge> {
        let size = bbox.size();
        let need = size / h + DVec3::splat(2.0 * MARGIN + 1.0);
        let worst = need.max_element();
        if worst.is_nan() || worst > MAX_CELLS_PER_AXIS as f64 {
            return Err(GridTooLarge {
                cells_per_axis: worst,
            });
        }
        let chunks = need
            .to_array()
            .map(|n| ((n / CHUNK as f64).ceil() as u32).max(1));
        Ok(Grid {
            origin: bbox.min - DVec3::splat(MARGIN * h),
            h,
            chunks,
        })
    }

    /// World position of global sample `i` (may be −1).
    #[inline]
    pub fn point(&self, i: [i64; 3]) -> DVec3 {
        self.origin + DVec3::new(i[0] as f64, i[1] as f64, i[2] as f64) * self.h
    }

    /// The closed box of global samples `lo..=hi`.
    pub fn sample_box(&self, lo: [i64; 3], hi: [i64; 3]) -> Aabb3 {
        Aabb3::new(self.point(lo), self.point(hi))
    }

    /// Cells per axis.
    pub fn cells(&self) -> [u64; 3] {
        self.chunks.map(|c| c as u64 * CHUNK as u64)
    }
}

/// A key naming a global sample point (or the cell whose min corner it is).
#[inline]
pub fn point_key(i: [i64; 3]) -> u64 {
    let f = |v: i64| (v + 1) as u64 & 0xF_FFFF;
    f(i[0]) | f(i[1]) << 20 | f(i[2]) << 40
}

/// The global sample of a key.
#[inline]
pub fn key_point(k: u64) -> [i64; 3] {
    let f = |s: u32| ((k >> s) & 0xF_FFFF) as i64 - 1;
    [f(0), f(20), f(40)]
}

/// A key naming the grid edge from sample `i` along axis `a`.
#[inline]
pub fn edge_key(i: [i64; 3], a: usize) -> u64 {
    point_key(i) << 2 | a as u64
}

/// A key naming one sheet's vertex in the cell whose min corner is sample `i`.
#[inline]
pub fn vertex_key(i: [i64; 3], sheet: u8) -> u64 {
    point_key(i) << 2 | sheet as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_round_trip_including_the_padding_sample() {
        for p in [[-1, -1, -1], [0, 5, 7], [1000, 2, 999_999]] {
            assert_eq!(key_point(point_key(p)), p);
            assert_eq!(key_point(vertex_key(p, 3) >> 2), p);
        }
    }

    #[test]
    fn the_grid_covers_the_box_with_margin() {
        let b = Aabb3::new(DVec3::new(-1.0, 0.0, 2.0), DVec3::new(1.0, 3.0, 2.5));
        let g = Grid::new(&b, 0.01).unwrap();
        let last = g.cells().map(|c| c as i64);
        let far = g.point(last);
        assert!(g.origin.cmplt(b.min - DVec3::splat(0.01)).all());
        assert!(far.cmpgt(b.max + DVec3::splat(0.01)).all());
        assert!(Grid::new(&b, 1e-9).is_err());
    }
}
