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
    /// Every attempt's meshing and validation (more than one when the grid was refined).
    pub seconds: f64,
    pub report: csgkit::mesh::validate::MeshReport,
    /// The tolerance asked for, when the grid had to be refined below it.
    pub refined_from: Option<f64>,
}

/// A grid with fewer cells than this along the model's longest side is refined (its
/// tolerance halved until it has that many) when it finds no surface, only features thinner
/// than a cell, or makes a mesh that fails validation: samples a cell apart can step over a
/// whole solid. A finer grid only
/// lowers the error, so the tolerance asked for still holds. Finer grids that fail are
/// reported as the bug they are.
const COARSE_CELLS: f64 = 64.0;
/// A finer grid that fails validation where it also crosses features thinner than a cell
/// is refined too, at most this many times (the grid is then too coarse for those
/// features, whatever the model's size).
const MAX_THIN_REFINES: usize = 3;
/// No grid has fewer cells than this along the model's longest side: coarser ones sample
/// the model at a handful of points and give nothing resembling it.
const MIN_CELLS: f64 = 8.0;

/// Why one attempt gave no printable mesh.
enum Attempt {
    Failed(MeshError),
    Invalid(Box<Meshed>),
}

/// Meshes and validates; prints the error and returns the exit code on failure.
pub fn mesh_and_validate(
    model: &csgkit::lang::Model,
    tree: &csgkit::csg::LoweredTree,
    tolerance: Option<f64>,
    simplify: bool,
    quiet: bool,
) -> Result<Meshed, ExitCode> {
    let start = std::time::Instant::now();
    // Zero for a model without a box (empty, or 2D): nothing to refine.
    let longest = tree
        .bbox()
        .map(|b| b.size().max_element())
        .filter(|l| *l > 0.0 && l.is_finite())
        .unwrap_or(0.0);
    let mut tol = tolerance;
    // The first coarse grid's failure, said once the refined grid is known.
    let mut first_failure: Option<(f64, String)> = None;
    let mut thin_refines = 0;
    if let Some(t) = tol
        && longest > 0.0
        && longest / t < MIN_CELLS
    {
        first_failure = Some((t, format!("is coarser than {MIN_CELLS} cells")));
        tol = Some(longest / MIN_CELLS);
    }
    let say_refined = |first: &Option<(f64, String)>, now: Option<f64>| {
        if let (Some((t, why)), Some(now), false) = (first, now, quiet) {
            eprintln!(
                "warning: at tolerance {} the grid ({:.0} cells along the longest side) {why}; refined to tolerance {}",
                crate::g(*t),
                (longest / t).ceil(),
                crate::g(now)
            );
        }
    };
    loop {
        let attempt = mesh_once(tree, tol, simplify, quiet);
        let coarse = longest > 0.0 && tol.is_some_and(|t| longest / t < COARSE_CELLS);
        let why = match attempt {
            Ok(mut m) => {
                say_refined(&first_failure, tol);
                m.seconds = start.elapsed().as_secs_f64();
                m.refined_from = first_failure.map(|f| f.0);
                warn_thin_features(&m.output, quiet);
                return Ok(m);
            }
            Err(Attempt::Failed(MeshError::Empty)) if coarse => "found no surface".to_string(),
            Err(Attempt::Failed(MeshError::OnlyThinFeatures { count, .. })) if coarse => {
                format!("found only {count} features thinner than a cell")
            }
            Err(Attempt::Invalid(m))
                if coarse
                    || (m.output.thin_features.count > 0 && thin_refines < MAX_THIN_REFINES) =>
            {
                thin_refines += usize::from(!coarse);
                format!(
                    "made a mesh that fails validation ({} self-intersecting triangle pairs, {} open edges; {} grid edges cross features thinner than a cell)",
                    m.report.self_intersections.len(),
                    m.report.open_edges.len(),
                    m.output.thin_features.count
                )
            }
            Err(Attempt::Failed(MeshError::Trace(csgkit::trace::TraceError::Polyhedron {
                span,
                error,
                ..
            }))) => {
                crate::report_error(model, &error.to_string(), span, None);
                return Err(ExitCode::from(1));
            }
            Err(Attempt::Failed(e)) => {
                say_refined(&first_failure, tol);
                eprintln!("error: {e}");
                return Err(ExitCode::from(1));
            }
            Err(Attempt::Invalid(m)) => {
                say_refined(&first_failure, tol);
                eprintln!(
                    "error: the mesh failed validation; this is a bug in csgkit's mesher, please report it with the model.\n{}",
                    m.report
                );
                return Err(ExitCode::from(3));
            }
        };
        let t = tol.expect("coarse grids have a tolerance");
        first_failure.get_or_insert((t, why));
        tol = Some(t / 2.0);
    }
}

/// One mesh at one tolerance, validated.
fn mesh_once(
    tree: &csgkit::csg::LoweredTree,
    tolerance: Option<f64>,
    simplify: bool,
    quiet: bool,
) -> Result<Meshed, Attempt> {
    let options = MeshOptions {
        tolerance,
        simplify,
        ..MeshOptions::default()
    };
    let bar = crate::progress_bar(quiet, "chunks meshed");
    let start = std::time::Instant::now();
    let result = mesh_solid_with_progress(tree, &options, &|_, n| bar.set_position(n));
    bar.finish_and_clear();
    let output = result.map_err(Attempt::Failed)?;
    // Simplification validates its result (to repair what it broke); reuse that.
    let report = match &output.validation {
        Some(r) => r.clone(),
        None => validate(&output.mesh),
    };
    let meshed = Meshed {
        output,
        // Meshing and validation: the time until the mesh is known to be printable.
        seconds: start.elapsed().as_secs_f64(),
        report,
        refined_from: None,
    };
    if !meshed.report.is_printable() {
        return Err(Attempt::Invalid(Box::new(meshed)));
    }
    Ok(meshed)
}

fn warn_thin_features(output: &MeshOutput, quiet: bool) {
    if !quiet && output.thin_features.count > 0 {
        let (at, width) = output.thin_features.examples[0];
        let moved = output.untangled.moved;
        let untangled = if moved > 0 {
            format!(
                "; {moved} vertices where the surface folded over them were moved toward their cell centres"
            )
        } else {
            String::new()
        };
        eprintln!(
            "warning: {} grid edges cross features thinner than the tolerance (for example {} wide at [{}, {}, {}]); gaps were kept open, thinner solid parts may be missing{untangled}: a finer --tolerance resolves them",
            output.thin_features.count,
            crate::g(width),
            crate::g(at[0]),
            crate::g(at[1]),
            crate::g(at[2])
        );
    }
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
        "tolerance_requested": m.refined_from.unwrap_or(o.tolerance),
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
        "untangled_vertices": o.untangled.moved,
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
    if let Some(t) = m.refined_from {
        s.push_str(&format!(
            "           refined from {} (that grid was too coarse for the model)\n",
            g(t)
        ));
    }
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
