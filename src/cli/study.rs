//! `csgkit study mesh MODEL`: what accuracy costs. Sweeps the mesh tolerance geometrically
//! over at least a decade and prints tolerance, cells sampled, triangles, seconds, volume
//! error against the exact volume (ray-interval integration, `csgkit::props`) and maximal
//! deviation; `-o` writes the same as a chart (SVG or PNG, `csgkit::io::plot`).

use csgkit::io::plot::{Panel, Series, write_chart};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct StudyArgs {
    #[command(subcommand)]
    pub study: StudyCommand,
}

#[derive(clap::Subcommand, Debug)]
pub enum StudyCommand {
    /// Mesh tolerance against seconds, triangles, volume error and deviation.
    Mesh(StudyMeshArgs),
}

#[derive(clap::Args, Debug)]
pub struct StudyMeshArgs {
    /// The model file (`.scad` or `.csg`).
    pub model: PathBuf,
    /// Coarsest tolerance (default: 1/100 of the bounding-box diagonal).
    #[arg(long)]
    pub from: Option<f64>,
    /// Finest tolerance (default: a tenth of --from).
    #[arg(long)]
    pub to: Option<f64>,
    /// Tolerances in the sweep, spaced geometrically.
    #[arg(long, default_value_t = 5)]
    pub steps: u32,
    /// Also write the table as a chart (`.svg` or `.png`).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print nothing on standard error but errors.
    #[arg(short, long)]
    pub quiet: bool,
    /// Keep the dense grid meshes: no edge-collapse simplification.
    #[arg(long)]
    pub no_simplify: bool,
}

pub fn run(args: &StudyArgs) -> ExitCode {
    match &args.study {
        StudyCommand::Mesh(a) => mesh(a),
    }
}

struct Row {
    tolerance: f64,
    cells: u64,
    triangles: usize,
    /// Before simplification (the grid mesh).
    grid_triangles: usize,
    seconds: f64,
    volume_error: Option<f64>,
    deviation: f64,
}

fn mesh(args: &StudyMeshArgs) -> ExitCode {
    if args.steps < 2 {
        eprintln!("error: --steps must be at least 2");
        return ExitCode::from(2);
    }
    let Some((model, tree)) = crate::load_lowered(&args.model, args.quiet) else {
        return ExitCode::from(1);
    };
    let Some(bbox) = tree.bbox().filter(|b| !b.is_empty()) else {
        eprintln!("error: the model is empty");
        return ExitCode::from(1);
    };
    let diagonal = bbox.size().length();
    let from = args.from.unwrap_or(diagonal / 100.0);
    let to = args.to.unwrap_or(from / 10.0);
    if !(from > 0.0 && to > 0.0 && from.is_finite() && to.is_finite() && from != to) {
        eprintln!("error: --from and --to must be different positive numbers");
        return ExitCode::from(2);
    }
    let exact = super::mesh::exact_volume(&tree);
    let mut rows = Vec::new();
    for k in 0..args.steps {
        let t = from * (to / from).powf(k as f64 / (args.steps - 1) as f64);
        let m = match super::mesh::mesh_and_validate(
            &model,
            &tree,
            Some(t),
            !args.no_simplify,
            args.quiet,
        ) {
            Ok(m) => m,
            Err(code) => return code,
        };
        let v = m.output.mesh.signed_volume();
        rows.push(Row {
            // The tolerance meshed at (finer than `t` where the grid had to be refined).
            tolerance: m.output.tolerance,
            cells: m.output.cells_sampled,
            triangles: m.output.mesh.triangle_count(),
            grid_triangles: m
                .output
                .simplified
                .as_ref()
                .map_or(m.output.mesh.triangle_count(), |s| s.triangles_before),
            seconds: m.seconds,
            volume_error: exact.filter(|e| *e != 0.0).map(|e| (v - e) / e),
            deviation: m.output.deviation.map_or(f64::NAN, |d| d.max),
        });
    }
    let mut out = format!(
        "{:>12} {:>14} {:>12} {:>14} {:>9} {:>13} {:>13}\n",
        "tolerance",
        "cells_sampled",
        "triangles",
        "grid_triangles",
        "seconds",
        "volume_error",
        "max_deviation"
    );
    for r in &rows {
        out.push_str(&format!(
            "{:>12.4e} {:>14} {:>12} {:>14} {:>9.3} {:>13} {:>13.3e}\n",
            r.tolerance,
            r.cells,
            r.triangles,
            r.grid_triangles,
            r.seconds,
            r.volume_error
                .map_or("-".to_string(), |e| format!("{e:.3e}")),
            r.deviation
        ));
    }
    if let Some(path) = &args.output {
        let name = args
            .model
            .file_name()
            .map_or("model".to_string(), |n| n.to_string_lossy().into_owned());
        if let Err(e) = write_chart(
            path,
            &format!("csgkit mesh: {name}"),
            &panels(&rows, diagonal),
        ) {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    }
    crate::emit(None, out.as_bytes())
}

fn panels(rows: &[Row], diagonal: f64) -> Vec<Panel> {
    let series = |name: &str, f: &dyn Fn(&Row) -> f64| Series {
        name: name.to_string(),
        points: rows.iter().map(|r| (r.tolerance, f(r))).collect(),
    };
    vec![
        Panel {
            title: "cost".into(),
            x_label: "tolerance".into(),
            y_label: "seconds".into(),
            series: vec![series("seconds", &|r| r.seconds)],
        },
        Panel {
            title: "size".into(),
            x_label: "tolerance".into(),
            y_label: "count".into(),
            series: vec![
                series("cells sampled", &|r| r.cells as f64),
                series("triangles", &|r| r.triangles as f64),
            ],
        },
        Panel {
            title: "accuracy".into(),
            x_label: "tolerance".into(),
            y_label: "relative error".into(),
            series: vec![
                series("|volume error|", &|r| {
                    r.volume_error.map_or(f64::NAN, f64::abs)
                }),
                series("max deviation / diagonal", &|r| r.deviation / diagonal),
            ],
        },
    ]
}
