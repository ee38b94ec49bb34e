//! `csgkit render`: loads a model, resolves its scene, renders it progressively with the
//! chosen integrator and writes a PNG (sRGB) or OpenEXR (linear) image atomically; prints
//! rays traced, rays per second, seconds and the samples per pixel reached.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::ValueEnum;
use csgkit::io::image::{ImageFormat, write_image};
use csgkit::lang::diag::Diagnostic;
use csgkit::render::integrator::Integrator;
use csgkit::render::integrator::debug::{Debug, DebugView};
use csgkit::render::integrator::path::PathTracer;
use csgkit::render::integrator::whitted::Whitted;
use csgkit::render::{Budget, CameraRays, ObjectTrees, World, WorldError, render, scene_camera};

/// Largest image side accepted (a resource limit).
const MAX_SIDE: u32 = 16_384;

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The model file (`.scad` or `.csg`).
    model: PathBuf,
    /// The image to write: `.png` (tone-mapped sRGB, 8 bit) or `.exr` (linear float).
    #[arg(short, long)]
    output: PathBuf,
    #[arg(long, default_value_t = 640)]
    width: u32,
    #[arg(long, default_value_t = 480)]
    height: u32,
    /// `whitted`: direct light and soft shadows, mirrors, glass; `path`: unbiased path
    /// tracing (the reference); `debug`: see `--debug`.
    #[arg(long, value_enum, default_value_t = Mode::Whitted)]
    mode: Mode,
    /// What `--mode debug` shows.
    #[arg(long, value_enum, default_value_t = DebugArg::Normals)]
    debug: DebugArg,
    /// Samples per pixel to reach (debug views take one).
    #[arg(long, default_value_t = 16)]
    spp: u32,
    /// Seed of the random streams: the same seed gives the same image.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Stop after the pass of samples that crosses this many seconds.
    #[arg(long, value_name = "SECONDS")]
    time_limit: Option<f64>,
    /// Bounces at most (path) or specular recursion depth (whitted).
    #[arg(long)]
    max_depth: Option<u32>,
    /// Whitted: N×N stratified shadow rays per area light.
    #[arg(long, default_value_t = 3)]
    light_samples: u32,
    /// Print nothing on standard error but errors.
    #[arg(short, long)]
    quiet: bool,
    /// Print the result as one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
enum Mode {
    Whitted,
    Path,
    Debug,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum DebugArg {
    Normals,
    Depth,
    Ids,
}

/// Checks the arguments that clap cannot.
fn check(args: &RenderArgs) -> Result<(), String> {
    if ImageFormat::from_path(&args.output).is_none() {
        return Err(format!(
            "{}: the output must end in .png or .exr",
            args.output.display()
        ));
    }
    if args.width == 0 || args.height == 0 || args.width > MAX_SIDE || args.height > MAX_SIDE {
        return Err(format!(
            "--width and --height must be in 1..={MAX_SIDE}, got {}×{}",
            args.width, args.height
        ));
    }
    if args.spp == 0 {
        return Err("--spp must be at least 1".into());
    }
    if let Some(t) = args.time_limit
        && !(t > 0.0 && t.is_finite())
    {
        return Err(format!(
            "--time-limit must be a positive number of seconds, got {t}"
        ));
    }
    if args.light_samples == 0 || args.light_samples > 64 {
        return Err(format!(
            "--light-samples must be in 1..=64, got {}",
            args.light_samples
        ));
    }
    Ok(())
}

pub fn run(args: &RenderArgs) -> ExitCode {
    if let Err(e) = check(args) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let Some((model, tree)) = crate::load_lowered(&args.model, args.quiet) else {
        return ExitCode::from(1);
    };
    if tree.dimension() == 2 {
        eprintln!(
            "error: {} is a 2D model (shapes not under an extrusion): there is no solid to render",
            args.model.display()
        );
        return ExitCode::from(1);
    }
    let scene = match csgkit::scene::resolve(&model.tree, &tree) {
        Ok(s) => s,
        Err(e) => {
            let d = Diagnostic::error(e.message.clone(), Some(e.span));
            let d = match &e.help {
                Some(h) => d.with_help(h.clone()),
                None => d,
            };
            eprint!("{}", d.report(&model.sources));
            return ExitCode::from(1);
        }
    };
    let objects = ObjectTrees::split(&tree);
    let world = match World::new(&tree, &objects, &scene) {
        Ok(w) => w,
        Err(WorldError::Trace(csgkit::trace::TraceError::Polyhedron { span, error, .. })) => {
            eprint!(
                "{}",
                Diagnostic::error(error.to_string(), Some(span)).report(&model.sources)
            );
            return ExitCode::from(1);
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let camera = scene_camera(&tree, &scene, args.width, args.height);
    let rays = match CameraRays::new(&camera, args.width, args.height) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    if !args.quiet {
        if tree.is_empty() {
            eprintln!("note: the model is empty; the image shows only the lights");
        }
        if scene.default_lights {
            eprintln!("note: no light in the model: using the default studio lights");
        }
        let hit_only = &world.solid_lights.hit_only;
        if !hit_only.is_empty() && args.mode != Mode::Debug {
            let mut names: Vec<&str> = hit_only
                .iter()
                .map(|l| tree.leaf(*l).primitive.name())
                .collect();
            names.sort_unstable();
            names.dedup();
            eprintln!(
                "note: {} emissive primitive(s) ({}) light the scene only where a path hits \
                 them: csgkit samples emissive spheres, boxes, cylinders and polyhedra with \
                 convex faces directly, not extrusions or polyhedra with a non-convex face{}",
                hit_only.len(),
                names.join(", "),
                if args.mode == Mode::Whitted {
                    ", so in --mode whitted they glow but light nothing"
                } else {
                    ""
                }
            );
        }
        if world.has_glass && args.mode == Mode::Whitted {
            eprintln!(
                "note: shadow rays stop at glass in --mode whitted, so shadows behind glass are \
                 black; --mode path renders light through glass"
            );
        }
    }
    let whitted = Whitted {
        max_depth: args.max_depth.unwrap_or(16),
        light_samples: args.light_samples,
    };
    let path = PathTracer {
        max_depth: args.max_depth.unwrap_or(1000),
    };
    let debug = Debug {
        view: match args.debug {
            DebugArg::Normals => DebugView::Normals,
            DebugArg::Depth => DebugView::Depth,
            DebugArg::Ids => DebugView::Ids,
        },
    };
    let integrator: &dyn Integrator = match args.mode {
        Mode::Whitted => &whitted,
        Mode::Path => &path,
        Mode::Debug => &debug,
    };
    let budget = Budget {
        spp: args.spp,
        time_limit: args.time_limit.map(Duration::from_secs_f64),
        seed: args.seed,
    };
    let bar = crate::progress_bar(args.quiet, "pixel samples");
    let out = render(&world, &rays, integrator, &budget, &|done, _| {
        bar.set_position(done)
    });
    bar.finish_and_clear();
    let rgb = out.film.to_rgb_f32();
    if let Err(e) = write_image(&args.output, args.width, args.height, &rgb) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    let samples = args.width as u64 * args.height as u64 * out.film.spp as u64;
    let secs = out.seconds.max(1e-9);
    let text = if args.json {
        let j = serde_json::json!({
            "output": args.output.display().to_string(),
            "mode": integrator.name(),
            "width": args.width,
            "height": args.height,
            "spp": out.film.spp,
            "seed": args.seed,
            "rays": out.stats.rays,
            "rays_per_second": out.stats.rays as f64 / secs,
            "samples_per_second": samples as f64 / secs,
            "seconds": out.seconds,
            "threads": rayon::current_num_threads(),
        });
        format!("{j}\n")
    } else {
        format!(
            "{}: {}×{}, {} spp ({}), {} rays in {:.2} s, {:.2} M rays/s, {:.3} M samples/s\n",
            args.output.display(),
            args.width,
            args.height,
            out.film.spp,
            integrator.name(),
            out.stats.rays,
            out.seconds,
            out.stats.rays as f64 / secs / 1e6,
            samples as f64 / secs / 1e6,
        )
    };
    crate::emit(None, text.as_bytes())
}
