//! Image files of a linear RGB film: PNG (8-bit sRGB, through the `image` crate) and
//! OpenEXR (linear 32-bit float, through the `exr` crate), chosen by extension, written
//! atomically; and reading an OpenEXR's RGB back (for comparing against references).
//!
//! Tone mapping for PNG: exposure 1 and clamping to [0, 1] (scenes are lit so that white is
//! about 1; the EXR keeps everything), then the sRGB transfer function (IEC 61966-2-1),
//! rounded to nearest. Knows nothing of rendering.

use std::io::Cursor;
use std::path::Path;

use super::atomic::write_atomic;

/// An image file could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{path}: unknown image format (expected .png or .exr)")]
    UnknownFormat { path: String },
    #[error("{path}: {message}")]
    Encode { path: String, message: String },
    #[error("cannot write {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

/// The file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    Png,
    Exr,
}

impl ImageFormat {
    /// By the path's extension (case-insensitive).
    pub fn from_path(path: &Path) -> Option<ImageFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(ImageFormat::Png),
            "exr" => Some(ImageFormat::Exr),
            _ => None,
        }
    }
}

/// The sRGB encoding of a linear value in [0, 1].
pub fn srgb_encode(linear: f32) -> f32 {
    let x = linear.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// 8-bit sRGB of linear RGB (3 floats per pixel), tone-mapped by clamping.
pub fn to_srgb8(rgb: &[f32]) -> Vec<u8> {
    rgb.iter()
        .map(|&v| {
            let v = if v.is_finite() { v } else { 0.0 };
            (srgb_encode(v) * 255.0 + 0.5) as u8
        })
        .collect()
}

/// The PNG file's bytes.
pub fn png_bytes(width: u32, height: u32, rgb: &[f32]) -> Result<Vec<u8>, String> {
    let bytes = to_srgb8(rgb);
    let img = image::RgbImage::from_raw(width, height, bytes)
        .ok_or_else(|| "pixel count does not match the size".to_string())?;
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// The OpenEXR file's bytes (linear f32 RGB, the crate's default compression).
pub fn exr_bytes(width: u32, height: u32, rgb: &[f32]) -> Result<Vec<u8>, String> {
    use exr::prelude::*;
    let (w, h) = (width as usize, height as usize);
    if rgb.len() != w * h * 3 {
        return Err("pixel count does not match the size".into());
    }
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let i = (y * w + x) * 3;
        (rgb[i], rgb[i + 1], rgb[i + 2])
    });
    let image = Image::from_channels((w, h), channels);
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// Writes linear RGB to `path` as PNG or EXR by its extension, atomically.
pub fn write_image(path: &Path, width: u32, height: u32, rgb: &[f32]) -> Result<(), ImageError> {
    let p = path.display().to_string();
    let bytes = match ImageFormat::from_path(path) {
        Some(ImageFormat::Png) => png_bytes(width, height, rgb),
        Some(ImageFormat::Exr) => exr_bytes(width, height, rgb),
        None => return Err(ImageError::UnknownFormat { path: p }),
    }
    .map_err(|message| ImageError::Encode {
        path: p.clone(),
        message,
    })?;
    write_atomic(path, &bytes).map_err(|source| ImageError::Io { path: p, source })
}

/// Reads an OpenEXR's first RGB(A) layer: `(width, height, rgb)` with 3 floats per pixel.
pub fn read_exr_rgb(path: &Path) -> Result<(u32, u32, Vec<f32>), String> {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |size: Vec2<usize>, _: &RgbaChannels| (size.0, vec![0f32; size.0 * size.1 * 3]),
        |(w, px): &mut (usize, Vec<f32>), pos: Vec2<usize>, (r, g, b, _a): (f32, f32, f32, f32)| {
            let i = (pos.1 * *w + pos.0) * 3;
            px[i] = r;
            px[i + 1] = g;
            px[i + 2] = b;
        },
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    let size = image.layer_data.size;
    let (_, px) = image.layer_data.channel_data.pixels;
    Ok((size.0 as u32, size.1 as u32, px))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_matches_the_standard() {
        // IEC 61966-2-1: 0.5 linear → 0.7354, 0.0031308 → 0.04045 (the joint), 1 → 1.
        assert!((srgb_encode(0.5) - 0.735_357).abs() < 1e-5);
        assert!((srgb_encode(0.003_130_8) - 0.040_45).abs() < 1e-5);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-6);
        assert_eq!(to_srgb8(&[0.0, 1.0, 7.0]), vec![0, 255, 255]);
    }

    #[test]
    fn exr_round_trips_floats_exactly() {
        let rgb: Vec<f32> = (0..4 * 3 * 3).map(|i| i as f32 * 0.37 - 2.0).collect();
        let dir = std::env::temp_dir().join(format!("csgkit-exr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.exr");
        write_image(&path, 4, 3, &rgb).unwrap();
        let (w, h, back) = read_exr_rgb(&path).unwrap();
        assert_eq!((w, h), (4, 3));
        assert_eq!(back, rgb);
        let png = png_bytes(4, 3, &rgb).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let _ = std::fs::remove_dir_all(&dir);
        assert!(matches!(
            write_image(Path::new("x.jpg"), 1, 1, &[0.0; 3]),
            Err(ImageError::UnknownFormat { .. })
        ));
    }
}
