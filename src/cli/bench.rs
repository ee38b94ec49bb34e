//! `csgkit bench trace`: primary rays per second of the exact tracer (closest hit, an
//! orthographic view, rayon over rows) for the four models of issue 3, as a markdown table
//! (or JSON) with the machine it ran on and the goals of the issue. The scenes and frames
//! are `csgkit::bench`, the same as `benches/trace.rs` (criterion) uses.

use std::process::ExitCode;
use std::time::Instant;

use csgkit::bench::{Kernel, MODELS, OrthoView, ViewDirection, frame_hits_with};
use csgkit::trace::Tracer;
use serde_json::json;

#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchWhat,
}

#[derive(clap::Subcommand, Debug)]
pub enum BenchWhat {
    /// Primary rays per second, closest hit, for a sphere, the dice, 1,000 spheres and the
    /// Menger sponge of level 3.
    Trace(TraceArgs),
}

#[derive(clap::Args, Debug)]
pub struct TraceArgs {
    /// Pixels per side of the square view.
    #[arg(long, default_value_t = 1024)]
    pub size: usize,
    /// The view: `oblique` (from (1, −1.2, 0.9), the timed one) or `z` (down the z axis,
    /// where the hit fraction is the area of the model's shadow on the xy plane).
    #[arg(long, value_enum, default_value_t = View::Oblique)]
    pub view: View,
    /// How the closest hit is found: `packets` (`Tracer::closest_hits`: four neighbouring
    /// rays at a time where the tree allows it, else ray by ray; the same hits),
    /// `intervals` (one ray at a time: interval lists through the boolean nodes, what
    /// `Tracer::closest_hit` does) or `single-hit` (Kensler's state tables).
    #[arg(long, value_enum, default_value_t = KernelArg::Packets)]
    pub kernel: KernelArg,
    /// Time only this model (`sphere`, `dice`, `spheres_1000` or `menger3`), e.g. to read
    /// one model's CPU time off `/usr/bin/time`.
    #[arg(long)]
    pub model: Option<String>,
    /// Repeat each model's frame until this many seconds have been timed (at least once,
    /// after one untimed warm-up frame).
    #[arg(long, default_value_t = 1.0)]
    pub min_seconds: f64,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum View {
    Oblique,
    Z,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum KernelArg {
    Packets,
    Intervals,
    SingleHit,
}

impl KernelArg {
    fn kernel(self) -> Kernel {
        match self {
            KernelArg::Packets => Kernel::Packets,
            KernelArg::Intervals => Kernel::Intervals,
            KernelArg::SingleHit => Kernel::SingleHit,
        }
    }

    fn name(self) -> &'static str {
        match self {
            KernelArg::Packets => "packets",
            KernelArg::Intervals => "intervals",
            KernelArg::SingleHit => "single-hit",
        }
    }
}

/// One model's measurement.
struct Row {
    name: &'static str,
    path: &'static str,
    rays: u64,
    hits: u64,
    frames: u32,
    seconds: f64,
    side: f64,
    goal_mrays: Option<f64>,
}

impl Row {
    fn mrays(&self) -> f64 {
        self.rays as f64 / self.seconds.max(1e-9) / 1e6
    }
    fn met(&self) -> Option<bool> {
        self.goal_mrays.map(|g| self.mrays() >= g)
    }
}

pub fn run(args: &BenchArgs) -> ExitCode {
    match &args.what {
        BenchWhat::Trace(a) => trace(a),
    }
}

fn trace(args: &TraceArgs) -> ExitCode {
    if !(1..=16384).contains(&args.size) {
        eprintln!("error: --size must be in 1..=16384, got {}", args.size);
        return ExitCode::from(2);
    }
    if !(args.min_seconds >= 0.0 && args.min_seconds <= 600.0) {
        eprintln!(
            "error: --min-seconds must be in [0, 600], got {}",
            args.min_seconds
        );
        return ExitCode::from(2);
    }
    let direction = match args.view {
        View::Oblique => ViewDirection::Oblique,
        View::Z => ViewDirection::AlongZ,
    };
    if let Some(name) = &args.model
        && !MODELS.iter().any(|m| m.name == name)
    {
        let names: Vec<_> = MODELS.iter().map(|m| m.name).collect();
        eprintln!(
            "error: --model must be one of {}, got {name:?}",
            names.join(", ")
        );
        return ExitCode::from(2);
    }
    let mut rows = Vec::new();
    for m in MODELS
        .iter()
        .filter(|m| args.model.as_ref().is_none_or(|n| n == m.name))
    {
        let tree = match m.lowered() {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        };
        let tracer = match Tracer::new(&tree) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: {}: {e}", m.path);
                return ExitCode::from(1);
            }
        };
        let Some(bbox) = tree.bbox().filter(|b| !b.is_empty()) else {
            eprintln!("error: {}: the benchmark model is empty", m.path);
            return ExitCode::from(1);
        };
        let view = OrthoView::new(&bbox, args.size, direction);
        let kernel = args.kernel.kernel();
        let hits = frame_hits_with(&tracer, &view, kernel);
        let (mut frames, start) = (0u32, Instant::now());
        loop {
            let again = frame_hits_with(&tracer, &view, kernel);
            debug_assert_eq!(again, hits);
            frames += 1;
            if start.elapsed().as_secs_f64() >= args.min_seconds {
                break;
            }
        }
        rows.push(Row {
            name: m.name,
            path: m.path,
            rays: view.rays() * frames as u64,
            hits,
            frames,
            seconds: start.elapsed().as_secs_f64(),
            side: view.side,
            goal_mrays: m.goal_mrays,
        });
    }
    let machine = Machine::here();
    let text = if args.json {
        as_json(args, &machine, &rows)
    } else {
        as_table(args, &machine, &rows)
    };
    print!("{text}");
    ExitCode::SUCCESS
}

struct Machine {
    nproc: usize,
    cpu: String,
    threads: usize,
}

impl Machine {
    fn here() -> Machine {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|text| {
                text.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split_once(':'))
                    .map(|(_, v)| v.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".to_string());
        Machine {
            nproc: std::thread::available_parallelism().map_or(1, |n| n.get()),
            cpu,
            threads: rayon::current_num_threads(),
        }
    }
}

fn as_table(args: &TraceArgs, machine: &Machine, rows: &[Row]) -> String {
    let mut out = format!(
        "Closest hit ({5} kernel), {0}×{0} orthographic view ({1:?}), rayon over rows.\n\
         Machine: {2} (nproc = {3}), {4} rayon threads.\n\n\
         | model | rays | seconds | M rays/s | goal | met? |\n|---|---|---|---|---|---|\n",
        args.size,
        args.view,
        machine.cpu,
        machine.nproc,
        machine.threads,
        args.kernel.name()
    );
    for r in rows {
        let (goal, met) = match (r.goal_mrays, r.met()) {
            (Some(g), Some(m)) => (format!("≥ {g} M/s"), if m { "yes" } else { "no" }),
            _ => ("—".to_string(), "—"),
        };
        out.push_str(&format!(
            "| {} (`{}`) | {} | {:.3} | {:.1} | {} | {} |\n",
            r.name,
            r.path,
            r.rays,
            r.seconds,
            r.mrays(),
            goal,
            met
        ));
    }
    out
}

fn as_json(args: &TraceArgs, machine: &Machine, rows: &[Row]) -> String {
    let models: Vec<_> = rows
        .iter()
        .map(|r| {
            json!({
                "name": r.name,
                "path": r.path,
                "rays": r.rays,
                "frames": r.frames,
                "hits_per_frame": r.hits,
                "hit_fraction": r.hits as f64 / (args.size * args.size) as f64,
                "view_side": r.side,
                "seconds": r.seconds,
                "mrays_per_second": r.mrays(),
                "goal_mrays_per_second": r.goal_mrays,
                "met": r.met(),
            })
        })
        .collect();
    let j = json!({
        "size": args.size,
        "view": format!("{:?}", args.view).to_lowercase(),
        "path": "closest_hit",
        "kernel": args.kernel.name(),
        "machine": {
            "nproc": machine.nproc,
            "cpu": machine.cpu,
            "rayon_threads": machine.threads,
        },
        "models": models,
    });
    format!(
        "{}\n",
        serde_json::to_string_pretty(&j).expect("JSON of numbers and strings")
    )
}
