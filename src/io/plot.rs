//! Charts of accuracy studies (plotters): log–log lines of measured series against a swept
//! knob, as SVG (text as `<text>`, no fonts needed) or PNG (drawn into a buffer with an
//! embedded DejaVu Sans through ab_glyph, encoded by `image`; no system font libraries).
//! Written atomically through [`crate::io::atomic::write_atomic`]. Knows nothing of what is
//! being studied: it draws numbers.

use plotters::prelude::*;
use std::path::Path;
use thiserror::Error;

/// The font for PNG text (DejaVu Sans, Bitstream Vera licence: `assets/fonts`).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// One line of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    /// `(x, y)` points; non-positive values are left out (log axes).
    pub points: Vec<(f64, f64)>,
}

/// One chart panel: log–log axes shared by its series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

#[derive(Debug, Error)]
pub enum PlotError {
    #[error("unknown chart format for {0} (use .svg or .png)")]
    Format(String),
    #[error("cannot draw the chart: {0}")]
    Draw(String),
    #[error("cannot write {path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
}

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 500;

/// Draws the panels side by side into `path` (`.svg` or `.png`).
pub fn write_chart(path: &Path, title: &str, panels: &[Panel]) -> Result<(), PlotError> {
    // With ab_glyph every backend measures text with the registered font, SVG included.
    register_font();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = match ext.as_deref() {
        Some("svg") => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, (WIDTH, HEIGHT)).into_drawing_area();
                draw(&root, title, panels)?;
                root.present().map_err(|e| PlotError::Draw(e.to_string()))?;
            }
            text.into_bytes()
        }
        Some("png") => {
            let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
            {
                let root =
                    BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
                draw(&root, title, panels)?;
                root.present().map_err(|e| PlotError::Draw(e.to_string()))?;
            }
            let img = image::RgbImage::from_raw(WIDTH, HEIGHT, rgb)
                .ok_or_else(|| PlotError::Draw("buffer size".into()))?;
            let mut png = Vec::new();
            img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                .map_err(|e| PlotError::Draw(e.to_string()))?;
            png
        }
        _ => return Err(PlotError::Format(path.display().to_string())),
    };
    crate::io::atomic::write_atomic(path, &bytes).map_err(|source| PlotError::Write {
        path: path.display().to_string(),
        source,
    })
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    panels: &[Panel],
) -> Result<(), PlotError> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError::Draw(e.to_string());
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let areas = root.split_evenly((1, panels.len().max(1)));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let points = || {
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| p.0 > 0.0 && p.1 > 0.0)
        };
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in points() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if x0 > x1 {
            (x0, x1, y0, y1) = (1.0, 10.0, 1.0, 10.0);
        }
        let (x0, x1) = (x0 / 1.2, x1 * 1.2);
        let (y0, y1) = (y0 / 2.0, y1 * 2.0);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .x_label_formatter(&|v| format!("{v:.1e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(err)?;
        for (k, s) in panel.series.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0 > 0.0 && p.1 > 0.0)
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(err)?
                .label(s.name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panels() -> Vec<Panel> {
        vec![Panel {
            title: "cost".into(),
            x_label: "tolerance".into(),
            y_label: "seconds".into(),
            series: vec![Series {
                name: "seconds".into(),
                points: vec![(0.01, 1.0), (0.005, 4.0), (0.0025, 16.0)],
            }],
        }]
    }

    #[test]
    fn svg_and_png_charts_are_written() {
        let dir = std::env::temp_dir().join(format!("csgkit-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let svg = dir.join("c.svg");
        write_chart(&svg, "study", &panels()).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.starts_with("<svg") && text.contains("seconds"));
        let png = dir.join("c.png");
        write_chart(&png, "study", &panels()).unwrap();
        let img = image::open(&png).unwrap();
        assert_eq!((img.width(), img.height()), (WIDTH, HEIGHT));
        // Something was drawn: not every pixel is white.
        let rgb = img.to_rgb8();
        let dark = rgb
            .pixels()
            .filter(|p| p.0.iter().all(|&c| c < 128))
            .count();
        assert!(dark > 1000, "{dark} dark pixels");
        assert!(write_chart(&dir.join("c.bmp"), "x", &panels()).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
