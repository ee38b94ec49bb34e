//! The human summary of a [`MeshReport`]: verdict, measures, then each kind of problem
//! with its count and the first few locations.

use std::fmt;

use super::MeshReport;

/// Locations listed per kind of problem; the rest are counted.
const LISTED: usize = 10;

fn point(p: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", p[0], p[1], p[2])
}

fn section<T>(
    f: &mut fmt::Formatter<'_>,
    title: &str,
    items: &[T],
    describe: impl Fn(&T) -> String,
) -> fmt::Result {
    if items.is_empty() {
        return Ok(());
    }
    writeln!(f, "{title}: {}", items.len())?;
    for it in items.iter().take(LISTED) {
        writeln!(f, "  {}", describe(it))?;
    }
    if items.len() > LISTED {
        writeln!(f, "  … and {} more", items.len() - LISTED)?;
    }
    Ok(())
}

pub(super) fn write_report(r: &MeshReport, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    let verdict = if r.is_printable() {
        "printable"
    } else {
        "NOT printable"
    };
    writeln!(f, "{verdict}")?;
    writeln!(f, "triangles {}  vertices {}", r.triangles, r.vertices)?;
    writeln!(f, "volume    {}", r.volume)?;
    writeln!(f, "area      {}", r.area)?;
    writeln!(f, "shells    {}", r.shells)?;
    match r.genus {
        Some(g) => writeln!(f, "genus     {g}")?,
        None => writeln!(f, "genus     undefined (not closed and manifold)")?,
    }
    if let Some((lo, hi)) = &r.bbox {
        writeln!(f, "bbox      {} to {}", point(lo), point(hi))?;
    }
    if r.triangles == 0 {
        writeln!(f, "no triangles")?;
    } else if r.problem_count() == 0 && r.volume <= 0.0 {
        writeln!(f, "the volume is not positive")?;
    }
    section(
        f,
        "invalid triangles (index out of range or non-finite coordinate)",
        &r.invalid_triangles,
        |t| format!("triangle {} near {}", t.triangle, point(&t.at)),
    )?;
    let edge = |e: &super::EdgeIssue| {
        format!(
            "edge {}–{} in {} triangle(s) at {}",
            e.vertices[0],
            e.vertices[1],
            e.triangles,
            point(&e.at)
        )
    };
    section(f, "open edges (in one triangle)", &r.open_edges, edge)?;
    section(
        f,
        "non-manifold edges (in more than two triangles)",
        &r.non_manifold_edges,
        edge,
    )?;
    section(
        f,
        "misoriented edges (two triangles run them the same way)",
        &r.misoriented_edges,
        edge,
    )?;
    section(
        f,
        "non-manifold vertices (more than one fan)",
        &r.non_manifold_vertices,
        |v| {
            format!(
                "vertex {} with {} fans at {}",
                v.vertex,
                v.fans,
                point(&v.at)
            )
        },
    )?;
    section(f, "degenerate triangles", &r.degenerate_triangles, |t| {
        format!("triangle {} at {}", t.triangle, point(&t.at))
    })?;
    let title = if r.self_intersections_truncated {
        "self-intersecting triangle pairs (listing stopped)"
    } else {
        "self-intersecting triangle pairs"
    };
    section(f, title, &r.self_intersections, |p| {
        format!(
            "triangles {} and {} near {}",
            p.triangles[0],
            p.triangles[1],
            point(&p.at)
        )
    })?;
    section(f, "inside-out shells", &r.inverted_shells, |s| {
        format!(
            "shell {} (volume {}, inside {} other shell(s)) near {}",
            s.shell,
            s.volume,
            s.depth,
            point(&s.at)
        )
    })
}
