//! The film: per-pixel sums of linear RGB radiance in f64 and the sample count, read out
//! as linear f32 RGB (mean per pixel). Tone mapping and sRGB encoding are the image
//! writer's (`io::image`). Knows nothing of rays.

use glam::DVec3;

/// Sums of samples per pixel, row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    sums: Vec<DVec3>,
    /// Samples per pixel added so far (the same for every pixel).
    pub spp: u32,
}

impl Film {
    pub fn new(width: u32, height: u32) -> Film {
        Film {
            width,
            height,
            sums: vec![DVec3::ZERO; width as usize * height as usize],
            spp: 0,
        }
    }

    /// Adds a tile's sums: `rect = (x0, y0, w, h)`, `sums` row-major within it.
    pub fn add_tile(&mut self, rect: (u32, u32, u32, u32), sums: &[DVec3]) {
        let (x0, y0, w, h) = rect;
        for y in 0..h {
            let row = ((y0 + y) * self.width + x0) as usize;
            for x in 0..w as usize {
                self.sums[row + x] += sums[(y * w) as usize + x];
            }
        }
    }

    /// The mean of pixel `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> DVec3 {
        self.sums[(y * self.width + x) as usize] / self.spp.max(1) as f64
    }

    /// The image: linear RGB f32, row-major, 3 floats per pixel.
    pub fn to_rgb_f32(&self) -> Vec<f32> {
        let k = 1.0 / self.spp.max(1) as f64;
        let mut out = Vec::with_capacity(self.sums.len() * 3);
        for s in &self.sums {
            let m = *s * k;
            out.extend_from_slice(&[m.x as f32, m.y as f32, m.z as f32]);
        }
        out
    }
}
