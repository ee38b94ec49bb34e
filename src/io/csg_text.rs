//! OpenSCAD's `.csg` export format: the evaluated [`Tree`] written back as OpenSCAD writes
//! it (`openscad -o x.csg`), so that OpenSCAD can serve as an oracle for the tree.
//!
//! Layout (OpenSCAD's `NodeDumper`): the root prints its children one per line at indent
//! 0; a leaf is `<indent>name(...);`, a node with children `<indent>name(...) {`, its
//! children one tab deeper, then `<indent>}`; the modifiers `%` and `#` are printed before
//! the indentation; the whole text ends with one extra newline, so an empty model is `\n`.
//! Numbers are printed as C++ `ostream << double` prints them ([`numfmt::csg`]), except
//! that OpenSCAD 2021.01 printed polyhedron and polygon points with its echo formatter
//! ([`numfmt::echo`]). [`CsgDialect`] selects the node formats of current OpenSCAD
//! (`NodeDumper` and each node's `toString` at HEAD) or of 2021.01 (checked against the
//! 2021.01 binary). `$` attributes are not printed: OpenSCAD does not print them. The
//! traversal is iterative. This module only formats text: no geometry.

use std::fmt::Write as _;

use crate::csg::{Facets, LinearExtrude, Node, NodeKind, RotateExtrude, Tree};
use crate::numfmt;

/// Which OpenSCAD's node formats to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CsgDialect {
    /// Current OpenSCAD (development HEAD).
    #[default]
    Current,
    /// OpenSCAD 2021.01, the version most `.csg` files in the wild come from.
    OpenScad2021,
}

/// The whole tree as a `.csg` file.
pub fn write_csg(tree: &Tree, dialect: CsgDialect) -> String {
    let mut out = String::new();
    // (node, depth, closing brace?)
    let mut stack: Vec<(&Node, usize, bool)> =
        tree.roots.iter().rev().map(|n| (n, 0, false)).collect();
    while let Some((node, depth, closing)) = stack.pop() {
        if closing {
            indent(&mut out, depth);
            out.push_str("}\n");
            continue;
        }
        if node.modifiers.background {
            out.push('%');
        }
        if node.modifiers.highlight {
            out.push('#');
        }
        indent(&mut out, depth);
        write_node(&mut out, node, dialect);
        if node.children.is_empty() {
            out.push_str(";\n");
        } else {
            out.push_str(" {\n");
            stack.push((node, depth, true));
            stack.extend(node.children.iter().rev().map(|c| (c, depth + 1, false)));
        }
    }
    out.push('\n');
    out
}

/// One node's `name(arguments)`, without modifiers, children or `;`.
pub fn node_to_string(node: &Node, dialect: CsgDialect) -> String {
    let mut out = String::new();
    write_node(&mut out, node, dialect);
    out
}

fn indent(out: &mut String, depth: usize) {
    out.extend(std::iter::repeat_n('\t', depth));
}

fn num(x: f64) -> String {
    numfmt::csg(x)
}

fn boolean(b: bool) -> &'static str {
    if b { "true" } else { "false" }
}

fn vector(values: &[f64], fmt: fn(f64) -> String) -> String {
    let items: Vec<String> = values.iter().map(|v| fmt(*v)).collect();
    format!("[{}]", items.join(", "))
}

fn indices(lists: &[Vec<usize>]) -> String {
    let items: Vec<String> = lists
        .iter()
        .map(|l| {
            format!(
                "[{}]",
                l.iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .collect();
    format!("[{}]", items.join(", "))
}

fn facets(f: &Facets) -> String {
    format!(
        "$fn = {}, $fa = {}, $fs = {}",
        num(f.fn_),
        num(f.fa),
        num(f.fs)
    )
}

fn write_node(out: &mut String, node: &Node, dialect: CsgDialect) {
    let old = dialect == CsgDialect::OpenScad2021;
    // Multmatrix entries and polyhedron/polygon points: 2021.01 printed them with the echo
    // formatter (`1e-7`, `1e+6`), every other number in `%g` style (`1e-07`, `1e+06`).
    let point_fmt: fn(f64) -> String = if old { numfmt::echo } else { numfmt::csg };
    // `write!` to a String cannot fail.
    let _ = match &node.kind {
        NodeKind::Group => write!(out, "group()"),
        NodeKind::Union => write!(out, "union()"),
        NodeKind::Difference => write!(out, "difference()"),
        NodeKind::Intersection => write!(out, "intersection()"),
        NodeKind::Render { convexity } => write!(out, "render(convexity = {})", num(*convexity)),
        NodeKind::Transform(m) => {
            let rows: Vec<String> = m.iter().map(|r| vector(r, point_fmt)).collect();
            write!(out, "multmatrix([{}])", rows.join(", "))
        }
        NodeKind::Color(c) => write!(out, "color({})", vector(c, num)),
        NodeKind::Cube { size, center } => {
            write!(
                out,
                "cube(size = {}, center = {})",
                vector(size, num),
                boolean(*center)
            )
        }
        NodeKind::Sphere { r, facets: f } => write!(out, "sphere({}, r = {})", facets(f), num(*r)),
        NodeKind::Cylinder {
            h,
            r1,
            r2,
            center,
            facets: f,
        } => write!(
            out,
            "cylinder({}, h = {}, r1 = {}, r2 = {}, center = {})",
            facets(f),
            num(*h),
            num(*r1),
            num(*r2),
            boolean(*center)
        ),
        NodeKind::Polyhedron {
            points,
            faces,
            convexity,
        } => {
            let (pts, faces) = if old && points.is_empty() && faces.is_empty() {
                // 2021.01 printed the arguments as given: `polyhedron()` shows undef.
                ("undef".to_string(), "undef".to_string())
            } else {
                (point_list(points, point_fmt), indices(faces))
            };
            write!(
                out,
                "polyhedron(points = {pts}, faces = {faces}, convexity = {})",
                num(*convexity)
            )
        }
        NodeKind::Square { size, center } => {
            write!(
                out,
                "square(size = {}, center = {})",
                vector(size, num),
                boolean(*center)
            )
        }
        NodeKind::Circle { r, facets: f } => write!(out, "circle({}, r = {})", facets(f), num(*r)),
        NodeKind::Polygon {
            points,
            paths,
            convexity,
        } => {
            let pts = if old && points.is_empty() && paths.is_none() {
                "undef".to_string()
            } else {
                point_list(points, point_fmt)
            };
            let paths = match paths {
                // HEAD prints an empty path list as undef; 2021.01 printed the value given.
                Some(p) if old || !p.is_empty() => indices(p),
                _ => "undef".to_string(),
            };
            write!(
                out,
                "polygon(points = {pts}, paths = {paths}, convexity = {})",
                num(*convexity)
            )
        }
        NodeKind::LinearExtrude(le) => {
            out.push_str(&if old {
                linear_extrude_2021(le)
            } else {
                linear_extrude_head(le)
            });
            Ok(())
        }
        NodeKind::RotateExtrude(re) => {
            out.push_str(&rotate_extrude(re, old));
            Ok(())
        }
    };
}

/// HEAD's `LinearExtrudeNode::toString` (this tree has no `v` or `segments`).
fn linear_extrude_head(le: &LinearExtrude) -> String {
    let mut s = format!("linear_extrude(height = {}", num(le.height));
    if le.center {
        s.push_str(", center = true");
    }
    if le.twist != 0.0 {
        s += &format!(", twist = {}", num(le.twist));
    }
    if let Some(n) = le.slices {
        s += &format!(", slices = {}", num(n));
    }
    let [sx, sy] = le.scale;
    if sx != sy {
        s += &format!(", scale = {}", vector(&le.scale, num));
    } else if sx != 1.0 {
        s += &format!(", scale = {}", num(sx));
    }
    s += &format!(", {}", facets(&le.facets));
    if le.convexity > 1.0 {
        s += &format!(", convexity = {}", num(le.convexity));
    }
    s.push(')');
    s
}

/// 2021.01's format: height, center, convexity, [twist], [slices], scale, and the
/// discretizer only without explicit slices.
fn linear_extrude_2021(le: &LinearExtrude) -> String {
    let mut s = format!(
        "linear_extrude(height = {}, center = {}, convexity = {}",
        num(le.height),
        boolean(le.center),
        num(le.convexity)
    );
    if le.twist != 0.0 {
        s += &format!(", twist = {}", num(le.twist));
    }
    if let Some(n) = le.slices {
        s += &format!(", slices = {}", num(n));
    }
    s += &format!(", scale = {}", vector(&le.scale, num));
    if le.slices.is_none() {
        s += &format!(", {}", facets(&le.facets));
    }
    s.push(')');
    s
}

fn rotate_extrude(re: &RotateExtrude, old: bool) -> String {
    let start = if old {
        String::new()
    } else {
        format!(", start = {}", num(re.start))
    };
    format!(
        "rotate_extrude(angle = {}{start}, convexity = {}, {})",
        num(re.angle),
        num(re.convexity),
        facets(&re.facets)
    )
}

#[cfg(test)]
mod tests;

fn point_list<const N: usize>(points: &[[f64; N]], fmt: fn(f64) -> String) -> String {
    let pts: Vec<String> = points.iter().map(|p| vector(p, fmt)).collect();
    format!("[{}]", pts.join(", "))
}
