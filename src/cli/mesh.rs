//! `csgkit mesh MODEL -o OUT`: mesh the exact solid, validate the mesh, write it (STL, GLB,
//! glTF), and report what it cost and how faithful it is.

use csgkit::mesh::validate::validate;
use csgkit::mesh::{MeshError, MeshOptions, MeshOutput, mesh_solid_with_progress};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct MeshArgs {
    /// The model file (`.scad` or `.csg`).
    pub model: PathBuf,
    /// The output mesh: `.stl` (binary, or ASCII with --ascii), `.glb` or `.gltf`.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Accuracy in model units; it is the grid's cell size (default: 1/500 of the diagonal
    /// of the model's bounding box).
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Write ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Print nothing on standard error but errors.
    #[arg(short, long)]
    pub quiet: bool,
    /// Keep the dense grid mesh: no edge-collapse simplification.
    #[arg(long)]
    pub no_simplify: bool,
}

/// A mesh made, validated and measured (shared with `csgkit study mesh`).
pub struct Meshed {
    pub output: MeshOutput,
    pub seconds: f64,
    pub report: csgkit::mesh::validate::MeshReport,
}

/// Meshes and validates; prints the error and returns the exit code on failure.
pub fn mesh_and_validate(
    model: &csgkit::lang::Model,
    tree: &csgkit::csg::LoweredTree,
    tolerance: Option<f64>,
    simplify: bool,
    quiet: bool,
) -> Result<Meshed, ExitCode> {
    let options = MeshOptions {
        tolerance,
        simplify,
        ..MeshOptions::default()
    };
    let bar = crate::progress_bar(quiet, "chunks meshed");
    let start = std::time::Instant::now();
    let result = mesh_solid_with_progress(tree, &options, &|_, n| bar.set_position(n));
    bar.finish_and_clear();
    let output = match result {
        Ok(o) => o,
        Err(MeshError::Trace(csgkit::trace::TraceError::Polyhedron { span, error, .. })) => {
            crate::report_error(model, &error.to_string(), span, None);
            return Err(ExitCode::from(1));
        }
        Err(e) => {
            eprintln!("error: {e}");
            return Err(ExitCode::from(1));
        }
    };
    // Simplification validates its result (to repair what it broke); reuse that.
    let report = match &output.validation {
        Some(r) => r.clone(),
        None => validate(&output.mesh),
    };
    // Meshing and validation: the time until the mesh is known to be printable.
    let seconds = start.elapsed().as_secs_f64();
    if !report.is_printable() {
        eprintln!(
            "error: the mesh failed validation; this is a bug in csgkit's mesher, please report it with the model.\n{report}"
        );
        return Err(ExitCode::from(3));
    }
    if !quiet && output.thin_features.count > 0 {
        let (at, width) = output.thin_features.examples[0];
        eprintln!(
            "warning: {} grid edges cross features thinner than the tolerance (for example {} wide at [{}, {}, {}]); gaps were kept open, thinner solid parts may be missing: a finer --tolerance resolves them",
            output.thin_features.count,
            crate::g(width),
            crate::g(at[0]),
            crate::g(at[1]),
            crate::g(at[2])
        );
    }
    Ok(Meshed {
        output,
        seconds,
        report,
    })
}

/// The exact volume of the solid: its closed form where there is one (primitives apart,
/// booleans of axis-aligned boxes), else ray-interval integration to 1e-6 relative.
pub fn exact_volume(tree: &csgkit::csg::LoweredTree) -> Option<f64> {
    let tracer = csgkit::trace::Tracer::new(tree).ok()?;
    if let Some(m) = csgkit::props::closed_form_properties(tree, &|p| tracer.contains(p)) {
        return Some(m.volume);
    }
    let bbox = tree.bbox()?;
    let accuracy = csgkit::props::Accuracy {
        tolerance: 1e-6,
        max_rays: 100_000_000,
        ..Default::default()
    };
    Some(
        csgkit::props::mass_properties(
            &csgkit::props::ExactSolid::new(&tracer),
            &bbox,
            &accuracy,
            |_| {},
        )
        .volume,
    )
}

pub fn run(args: &MeshArgs) -> ExitCode {
    if let Some(t) = args.tolerance
        && !(t > 0.0 && t.is_finite())
    {
        eprintln!("error: --tolerance must be a positive number, got {t}");
        return ExitCode::from(2);
    }
    if let Err(e) = csgkit::io::mesh_format::MeshFormat::from_path(&args.output) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let Some((model, tree)) = crate::load_lowered(&args.model, args.quiet) else {
        return ExitCode::from(1);
    };
    let meshed =
        match mesh_and_validate(&model, &tree, args.tolerance, !args.no_simplify, args.quiet) {
            Ok(m) => m,
            Err(code) => return code,
        };
    if let Err(e) =
        csgkit::io::mesh_format::write_mesh(&args.output, &meshed.output.mesh, args.ascii)
    {
        eprintln!("error: cannot write {}: {e}", args.output.display());
        return ExitCode::from(1);
    }
    let exact = exact_volume(&tree);
    let text = if args.json {
        json(&meshed, exact)
    } else {
        text(&meshed, exact, &args.output)
    };
    crate::emit(None, text.as_bytes())
}

fn relative_error(mesh_volume: f64, exact: Option<f64>) -> Option<f64> {
    exact.filter(|e| *e != 0.0).map(|e| (mesh_volume - e) / e)
}

fn json(m: &Meshed, exact: Option<f64>) -> String {
    let o = &m.output;
    let volume = o.mesh.signed_volume();
    let j = serde_json::json!({
        "triangles": o.mesh.triangle_count(),
        "triangles_before_simplify": o.simplified.as_ref().map(|s| s.triangles_before),
        "max_deviation_before_simplify": o.simplified.as_ref().map(|s| s.deviation_before.max),
        "simplify_budget": o.simplified.as_ref().map(|s| s.budget),
        "simplify_rounds": o.simplified.as_ref().map(|s| s.rounds),
        "vertices": o.mesh.positions.len(),
        "seconds": m.seconds,
        "tolerance": o.tolerance,
        "cell_size": o.cell_size,
        "cells_sampled": o.cells_sampled,
        "surface_chunks": o.surface_chunks,
        "edges_traced": o.edges_traced,
        "split_cells": o.split_cells,
        "mesh_volume": volume,
        "exact_volume": exact,
        "volume_error": relative_error(volume, exact),
        "max_deviation": o.deviation.map(|d| d.max),
        "mean_deviation": o.deviation.map(|d| d.mean),
        "area": m.report.area,
        "shells": m.report.shells,
        "genus": m.report.genus,
        "thin_features": o.thin_features.count,
        "stage_seconds": o.stage_seconds.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
    });
    format!(
        "{}\n",
        serde_json::to_string_pretty(&j).expect("JSON of numbers")
    )
}

fn text(m: &Meshed, exact: Option<f64>, path: &std::path::Path) -> String {
    use crate::g;
    let o = &m.output;
    let volume = o.mesh.signed_volume();
    let mut s = format!(
        "wrote      {} ({} triangles, {} vertices) in {:.2} s\n",
        path.display(),
        o.mesh.triangle_count(),
        o.mesh.positions.len(),
        m.seconds
    );
    s.push_str(&format!(
        "tolerance  {} (grid {}×{}×{} cells, {} sampled)\n",
        g(o.tolerance),
        o.grid_cells[0],
        o.grid_cells[1],
        o.grid_cells[2],
        o.cells_sampled
    ));
    match (exact, relative_error(volume, exact)) {
        (Some(e), Some(r)) => s.push_str(&format!(
            "volume     {} (exact {}, relative error {:.2e})\n",
            g(volume),
            g(e),
            r
        )),
        _ => s.push_str(&format!("volume     {}\n", g(volume))),
    }
    if let Some(d) = o.deviation {
        s.push_str(&format!(
            "deviation  max {} at [{}, {}, {}], mean {}\n",
            g(d.max),
            g(d.at[0]),
            g(d.at[1]),
            g(d.at[2]),
            g(d.mean)
        ));
    }
    s.push_str(&format!(
        "shells     {}, genus {}\n",
        m.report.shells,
        m.report.genus.map_or("?".to_string(), |x| x.to_string())
    ));
    s
}
