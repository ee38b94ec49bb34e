//! The `csgkit` command line: parses arguments, calls the library, prints reports.
//! No geometry here.

use clap::{Parser, Subcommand, ValueEnum};
use csgkit::csg::lower;
use csgkit::io::atomic::write_atomic;
use csgkit::io::csg_text::{CsgDialect, write_csg};
use csgkit::io::tree_json::write_json;
use csgkit::lang::diag::Diagnostic;
use csgkit::lang::eval::Message;
use csgkit::lang::{LoadOptions, Model, load_file};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod cli;

/// mimalloc keeps freed memory for reuse, where glibc returns every block over 32 MB to the
/// kernel and faults it in again, page by page, on the next allocation: on a 10-million
/// triangle mesh that was 2.5 M page faults and a third of the CPU time.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Keeps freed memory committed for reuse instead of handing it back after 10 ms (a CLI run
/// is short; its peak is what counts), and asks for transparent huge pages (2 MiB: 512×
/// fewer faults on large arrays). The environment still overrides both
/// (`MIMALLOC_PURGE_DELAY`, `MIMALLOC_ALLOW_LARGE_OS_PAGES`).
fn configure_allocator() {
    use libmimalloc_sys::{
        mi_option_large_os_pages, mi_option_set_default, mi_option_set_enabled_default, mi_option_t,
    };
    // `mi_option_purge_delay` in mimalloc 3's `mimalloc.h` (the crate's constants name
    // slot 15 by its old meaning).
    const PURGE_DELAY: mi_option_t = 15;
    // SAFETY: sets mimalloc options; called first thing in main, before any thread exists.
    unsafe {
        mi_option_set_default(PURGE_DELAY, -1);
        mi_option_set_enabled_default(mi_option_large_os_pages, true);
    }
}

/// Constructive solid geometry in the OpenSCAD language.
///
/// csgkit reads models written in the OpenSCAD language (`.scad`, or OpenSCAD's own `.csg`
/// export) and evaluates them to a tree of primitives, transforms and booleans.
///
/// Exit codes: 0 success, 1 model error (syntax, evaluation, unsupported construct, I/O),
/// 2 usage error.
#[derive(Parser, Debug)]
#[command(name = "csgkit", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Evaluate a model and write its tree.
    ///
    /// Echo lines and warnings go to standard error as OpenSCAD prints them
    /// (`ECHO: …`, `WARNING: … in file NAME, line N`); errors with `file:line:column`
    /// and a caret under the place.
    Tree(TreeArgs),
    /// Volume, surface area, centroid and bounding box of the exact solid.
    ///
    /// Integrates exact ray intervals over grids of parallel rays along the three axes (no
    /// mesh), doubling the grid until two resolutions agree to the tolerance; their
    /// difference is printed as the error estimate.
    Volume(VolumeArgs),
    /// Check a mesh file (.stl, .glb, .gltf) for printability: closed, manifold, outward,
    /// no degenerate or self-intersecting triangles; exit status 0 only if printable.
    Check(cli::check::CheckArgs),
    /// Render the model with its materials, lights and camera to a PNG or OpenEXR image.
    ///
    /// Progressive: passes of samples per pixel until --spp or --time-limit. Prints rays
    /// traced, rays per second, seconds and the samples per pixel reached.
    Render(cli::render::RenderArgs),
    /// Mesh the exact solid: validated STL, GLB or glTF, with its volume and deviation.
    ///
    /// Sparse sampling of the signed distance near the surface, surface nets, vertices
    /// placed on the exact surface (dual contouring), every mesh validated before it is
    /// written. Exit codes: 1 model error or empty model, 3 a mesh failed validation (a bug).
    Mesh(cli::mesh::MeshArgs),
    /// Sweep an accuracy knob and report what it costs (table, and a chart with -o).
    Study(cli::study::StudyArgs),
    /// Measure the exact tracer: `csgkit bench trace` prints primary rays per second.
    Bench(cli::bench::BenchArgs),
}

#[derive(clap::Args, Debug)]
struct VolumeArgs {
    /// The model file (`.scad` or `.csg`).
    model: PathBuf,
    /// Target relative error of the volume.
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    /// Stop refining after this many rays (the estimate reached is reported).
    #[arg(long, default_value_t = 400_000_000)]
    max_rays: u64,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    /// Integrate by quadrature even where closed forms apply (one sphere, box or cone
    /// frustum, a union of them lying apart, or booleans of axis-aligned boxes).
    #[arg(long)]
    quadrature: bool,
    /// Print nothing on standard error but errors.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(clap::Args, Debug)]
struct TreeArgs {
    /// The model file (`.scad` or `.csg`).
    model: PathBuf,
    /// Output format: `csg` is OpenSCAD's `.csg` export; `json` is the lowered tree
    /// (docs/tree-json.md): primitives with parameters and 4×4 matrices, booleans, attributes.
    #[arg(long, value_enum, default_value_t = Format::Csg)]
    format: Format,
    /// Layout of `--format csg`: as current OpenSCAD writes it, or as OpenSCAD 2021.01 does.
    #[arg(long, value_enum, default_value_t = Dialect::Current)]
    dialect: Dialect,
    /// Write the tree here instead of standard output (atomically: a temporary file,
    /// renamed when complete).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also write the ECHO/WARNING/ERROR lines to this file, as `openscad -o x.echo` does.
    #[arg(long, value_name = "FILE")]
    echo: Option<PathBuf>,
    /// Print nothing on standard error but errors.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Csg,
    Json,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Dialect {
    /// Current OpenSCAD.
    Current,
    /// OpenSCAD 2021.01 (Debian's package).
    #[value(name = "openscad2021")]
    OpenScad2021,
}

fn main() -> ExitCode {
    configure_allocator();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match cli.command {
        Command::Tree(args) => tree(&args),
        Command::Volume(args) => volume(&args),
        Command::Check(args) => cli::check::run(&args),
        Command::Render(args) => cli::render::run(&args),
        Command::Mesh(args) => cli::mesh::run(&args),
        Command::Study(args) => cli::study::run(&args),
        Command::Bench(args) => cli::bench::run(&args),
    }
}

/// Loads a model and prints its messages; `None` (after printing why) if it failed.
fn load(path: &Path, quiet: bool, echo_file: Option<&Path>) -> Option<Model> {
    let model = match load_file(path, &LoadOptions::from_env()) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return None;
        }
    };
    let mut stderr = std::io::stderr().lock();
    let mut echo_lines = String::new();
    for m in &model.messages {
        let line = match m {
            Message::Echo(text) => format!("ECHO: {text}"),
            Message::Diagnostic(d) | Message::OpenScadOnly(d) => d.openscad_line(&model.sources),
            Message::Raw(text) => text.clone(),
        };
        echo_lines.push_str(&line);
        echo_lines.push('\n');
        match m {
            Message::Diagnostic(d) if d.is_error() => {
                let _ = write!(stderr, "{}", d.report(&model.sources));
            }
            Message::OpenScadOnly(_) => {}
            _ if quiet => {}
            _ => {
                let _ = writeln!(stderr, "{line}");
            }
        }
    }
    if let Some(Err(e)) = echo_file.map(|path| write_atomic(path, echo_lines.as_bytes())) {
        eprintln!("error: cannot write the echo file: {e}");
        return None;
    }
    (!model.failed).then_some(model)
}

fn tree(args: &TreeArgs) -> ExitCode {
    let Some(model) = load(&args.model, args.quiet, args.echo.as_deref()) else {
        return ExitCode::from(1);
    };
    let text = match args.format {
        Format::Csg => write_csg(
            &model.tree,
            match args.dialect {
                Dialect::Current => CsgDialect::Current,
                Dialect::OpenScad2021 => CsgDialect::OpenScad2021,
            },
        ),
        Format::Json => match lowered(&model) {
            Some(l) => write_json(&l),
            None => return ExitCode::from(1),
        },
    };
    emit(args.output.as_deref(), text.as_bytes())
}

/// Lowers the model for the consumers, printing the error report if it cannot be.
/// The model and its lowered tree, with every diagnostic reported; `None` after an error.
fn load_lowered(path: &Path, quiet: bool) -> Option<(Model, csgkit::csg::LoweredTree)> {
    let model = load(path, quiet, None)?;
    let tree = lowered(&model)?;
    Some((model, tree))
}

fn lowered(model: &Model) -> Option<csgkit::csg::LoweredTree> {
    match lower::lower(&model.tree) {
        Ok(l) => Some(l),
        Err(e) => {
            report_error(model, &e.message, e.span, e.help.as_deref());
            None
        }
    }
}

/// The model's materials, lights and camera, printing the error report if they are wrong.
// Used by `csgkit render` (issue 5), which is merged separately.
#[allow(dead_code)]
fn scene(model: &Model, tree: &csgkit::csg::LoweredTree) -> Option<csgkit::scene::Scene> {
    match csgkit::scene::resolve(&model.tree, tree) {
        Ok(s) => Some(s),
        Err(e) => {
            report_error(model, &e.message, e.span, e.help.as_deref());
            None
        }
    }
}

/// Prints an error about a place in the model's source, with the line and a caret.
fn report_error(model: &Model, message: &str, span: csgkit::span::Span, help: Option<&str>) {
    let d = Diagnostic::error(message, Some(span));
    let d = match help {
        Some(h) => d.with_help(h),
        None => d,
    };
    eprint!("{}", d.report(&model.sources));
}

fn volume(args: &VolumeArgs) -> ExitCode {
    use csgkit::props::{Accuracy, mass_properties};
    use csgkit::trace::Tracer;
    if !(args.tolerance > 0.0 && args.tolerance < 1.0) {
        eprintln!(
            "error: --tolerance must be in (0, 1), got {}",
            args.tolerance
        );
        return ExitCode::from(2);
    }
    let Some((model, tree)) = load_lowered(&args.model, args.quiet) else {
        return ExitCode::from(1);
    };
    if tree.dimension() == 2 {
        eprintln!(
            "error: {} is a 2D model (shapes not under an extrusion): it has an area, not a volume",
            args.model.display()
        );
        return ExitCode::from(1);
    }
    let tracer = match Tracer::new(&tree) {
        Ok(t) => t,
        Err(e) => {
            let d = match &e {
                csgkit::trace::TraceError::Polyhedron { span, .. } => {
                    Diagnostic::error(e.to_string(), Some(*span))
                }
            };
            eprint!("{}", d.report(&model.sources));
            return ExitCode::from(1);
        }
    };
    if !args.quiet {
        for w in tracer.warnings() {
            let d = Diagnostic::warning(format!("{:?}", w.warning), Some(w.span));
            eprintln!("{}", d.openscad_line(&model.sources));
        }
    }
    let accuracy = Accuracy {
        tolerance: args.tolerance,
        max_rays: args.max_rays,
        ..Accuracy::default()
    };
    let start = std::time::Instant::now();
    let bar = progress_bar(args.quiet, "rays");
    let closed = (!args.quadrature)
        .then(|| csgkit::props::closed_form_properties(&tree, &|p| tracer.contains(p)))
        .flatten();
    let props = match (closed, tree.bbox().filter(|b| !b.is_empty())) {
        (Some(exact), _) => exact,
        (None, Some(bbox)) => mass_properties(
            &csgkit::props::ExactSolid::new(&tracer),
            &bbox,
            &accuracy,
            |rays| bar.set_position(rays),
        ),
        (None, None) => csgkit::props::MassProperties::empty(),
    };
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let text = if args.json {
        volume_json(&props, seconds)
    } else {
        volume_text(&props, seconds)
    };
    if !props.converged && !args.quiet {
        eprintln!(
            "warning: stopped at --max-rays {} before reaching --tolerance {}; the estimate is the error reached",
            args.max_rays, args.tolerance
        );
    }
    emit(None, text.as_bytes())
}

fn volume_text(p: &csgkit::props::MassProperties, seconds: f64) -> String {
    let v3 = |v: glam::DVec3| format!("[{}, {}, {}]", g(v.x), g(v.y), g(v.z));
    let mut out = format!(
        "volume    {} ± {} (relative {:.1e})\narea      {} ± {}\ncentroid  {}\n",
        g(p.volume),
        g(p.volume_error),
        if p.volume != 0.0 {
            p.volume_error / p.volume.abs()
        } else {
            0.0
        },
        g(p.area),
        g(p.area_error),
        v3(p.centroid),
    );
    if p.bbox.is_empty() {
        out.push_str("bbox      empty\n");
    } else {
        out.push_str(&format!(
            "bbox      {} to {}\n",
            v3(p.bbox.min),
            v3(p.bbox.max)
        ));
    }
    if p.closed_form_parts > 0 {
        let what = match p.closed_form_parts {
            1 => "one primitive".to_string(),
            n => format!("{n} primitives"),
        };
        out.push_str(&format!(
            "method    closed form: {what}, no rays ({seconds:.3} s; --quadrature to integrate)\n"
        ));
        return out;
    }
    out.push_str(&format!(
        "rays      {} ({}×{} base grid per axis) in {:.2} s, {:.1} M rays/s\n",
        p.rays,
        p.grid,
        p.grid,
        seconds,
        p.rays as f64 / seconds.max(1e-9) / 1e6
    ));
    out
}

/// A number with 10 significant digits, without trailing zeros.
fn g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = 10 - (x.abs().log10().floor() as i32 + 1);
    if (0..=15).contains(&digits) {
        let s = format!("{x:.*}", digits as usize);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.9e}")
    }
}

fn volume_json(p: &csgkit::props::MassProperties, seconds: f64) -> String {
    let v3 = |v: glam::DVec3| serde_json::json!([v.x, v.y, v.z]);
    let bbox = if p.bbox.is_empty() {
        serde_json::Value::Null
    } else {
        serde_json::json!([v3(p.bbox.min), v3(p.bbox.max)])
    };
    let j = serde_json::json!({
        "volume": p.volume,
        "volume_error": p.volume_error,
        "area": p.area,
        "area_error": p.area_error,
        "centroid": v3(p.centroid),
        "bbox": bbox,
        "rays": p.rays,
        "grid": p.grid,
        "converged": p.converged,
        "closed_form_parts": p.closed_form_parts,
        "seconds": seconds,
    });
    format!(
        "{}\n",
        serde_json::to_string_pretty(&j).expect("JSON of numbers")
    )
}

/// A progress bar on a terminal; hidden when standard error is piped or with `--quiet`.
fn progress_bar(quiet: bool, unit: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner();
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
        "{{spinner}} [{{elapsed_precise}}] {{pos}} {unit}"
    )) {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

/// Writes to the file (atomically) or to standard output.
fn emit(output: Option<&Path>, bytes: &[u8]) -> ExitCode {
    let result = match output {
        Some(path) => write_atomic(path, bytes),
        None => std::io::stdout().lock().write_all(bytes),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write output: {e}");
            ExitCode::from(1)
        }
    }
}
