//! `csgkit check FILE`: reads a mesh made by any tool (`.stl`, `.glb`, `.gltf`) and reports
//! every check of `mesh::validate` with locations, plus volume, area, genus and shells.
//! Exit status 0 only if the mesh is printable, 1 if it is not or cannot be read.

use std::path::PathBuf;
use std::process::ExitCode;

use csgkit::io::mesh_format::read_mesh;
use csgkit::mesh::validate::{MeshReport, validate};
use serde_json::{Value, json};

/// Locations listed per kind of problem in `--json` (the counts are always complete).
const JSON_LISTED: usize = 1000;

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The mesh file: `.stl` (binary or ASCII), `.glb` or `.gltf`.
    pub file: PathBuf,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &CheckArgs) -> ExitCode {
    let mesh = match read_mesh(&args.file) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let report = validate(&mesh);
    let text = if args.json {
        let mut j = report_json(&report);
        j["file"] = json!(args.file.display().to_string());
        format!(
            "{}\n",
            serde_json::to_string_pretty(&j).expect("JSON of numbers and strings")
        )
    } else {
        format!("{}: {report}", args.file.display())
    };
    print!("{text}");
    if report.is_printable() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn listed<T>(items: &[T], item: impl Fn(&T) -> Value) -> Value {
    json!({
        "count": items.len(),
        "items": items.iter().take(JSON_LISTED).map(item).collect::<Vec<_>>(),
    })
}

/// The report as JSON: measures, then each kind of problem as `{count, items}`.
pub fn report_json(r: &MeshReport) -> Value {
    let edge = |e: &csgkit::mesh::validate::EdgeIssue| json!({"vertices": e.vertices, "triangles": e.triangles, "at": e.at});
    let triangle =
        |t: &csgkit::mesh::validate::TriangleIssue| json!({"triangle": t.triangle, "at": t.at});
    let mut self_intersections = listed(
        &r.self_intersections,
        |p| json!({"triangles": p.triangles, "at": p.at}),
    );
    self_intersections["truncated"] = json!(r.self_intersections_truncated);
    json!({
        "printable": r.is_printable(),
        "triangles": r.triangles,
        "vertices": r.vertices,
        "volume": r.volume,
        "area": r.area,
        "shells": r.shells,
        "genus": r.genus,
        "bbox": r.bbox.map(|(lo, hi)| json!([lo, hi])),
        "invalid_triangles": listed(&r.invalid_triangles, triangle),
        "open_edges": listed(&r.open_edges, edge),
        "non_manifold_edges": listed(&r.non_manifold_edges, edge),
        "misoriented_edges": listed(&r.misoriented_edges, edge),
        "non_manifold_vertices": listed(&r.non_manifold_vertices, |v| {
            json!({"vertex": v.vertex, "fans": v.fans, "at": v.at})
        }),
        "degenerate_triangles": listed(&r.degenerate_triangles, triangle),
        "self_intersections": self_intersections,
        "inverted_shells": listed(&r.inverted_shells, |s| {
            json!({"shell": s.shell, "volume": s.volume, "depth": s.depth, "at": s.at})
        }),
    })
}
