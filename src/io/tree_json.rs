//! The lowered tree as JSON (`csgkit-tree`, version 1), for reference scripts in any
//! language. The format is documented, with a complete example, in `docs/tree-json.md`;
//! this writer and that page change together (bump [`VERSION`] on any incompatible
//! change). Output is pretty-printed one node per line, written iteratively (no recursion
//! over the tree). Numbers are shortest round-trip decimals (serde_json's); non-finite
//! numbers can only occur in attributes and are written as the strings `"inf"`, `"-inf"`,
//! `"nan"`. This module only formats: no geometry.

use glam::{DAffine2, DAffine3};

use crate::csg::AttrValue;
use crate::csg::bounds::{Aabb2, Aabb3};
use crate::csg::lowered::{
    LKind, Leaf, LoweredTree, NodeId, PKind, PLeaf, Primitive, ProfileId, Root, Shape,
};
use crate::span::Span;

/// The format's name, the value of `"format"`.
pub const FORMAT: &str = "csgkit-tree";
/// The format's version, the value of `"version"`.
pub const VERSION: u32 = 1;

/// The tree as `csgkit-tree` JSON.
pub fn write_json(tree: &LoweredTree) -> String {
    write_json_with_files(tree, &[])
}

/// As [`write_json`], with a top-level `"files"` list naming the source files that the
/// spans' `"file"` indices refer to (omitted when `files` is empty).
pub fn write_json_with_files(tree: &LoweredTree, files: &[String]) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "{{\n  \"format\": \"{FORMAT}\",\n  \"version\": {VERSION},\n"
    ));
    out.push_str(&format!("  \"dimension\": {},\n", tree.dimension()));
    if !files.is_empty() {
        let names: Vec<String> = files.iter().map(|f| string(f)).collect();
        out.push_str(&format!("  \"files\": [{}],\n", names.join(", ")));
    }
    out.push_str(&format!("  \"leaf_count\": {},\n", tree.leaves.len()));
    out.push_str("  \"root\": ");
    match tree.root {
        Root::Empty => out.push_str("null"),
        Root::Solid(id) => write_nodes(&mut out, tree, Task::Node(id, 1)),
        Root::Profile(id) => write_nodes(&mut out, tree, Task::Profile(id, 1)),
    }
    out.push_str("\n}\n");
    out
}

enum Task {
    Node(NodeId, usize),
    Profile(ProfileId, usize),
    Text(String),
}

fn write_nodes(out: &mut String, tree: &LoweredTree, first: Task) {
    let mut stack = vec![first];
    while let Some(task) = stack.pop() {
        match task {
            Task::Text(s) => out.push_str(&s),
            Task::Node(id, depth) => {
                let node = tree.node(id);
                let (op, children) = match &node.kind {
                    LKind::Leaf(l) => {
                        let leaf = tree.leaf(*l);
                        out.push_str(&format!(
                            "{{\"primitive\": \"{}\", \"leaf\": {}",
                            leaf.primitive.name(),
                            l.0
                        ));
                        write_leaf(out, leaf);
                        match leaf.primitive {
                            Primitive::LinearExtrude { profile, .. }
                            | Primitive::RotateExtrude { profile, .. } => {
                                out.push_str(", \"profile\": ");
                                stack.push(Task::Text("}".into()));
                                stack.push(Task::Profile(profile, depth));
                            }
                            _ => out.push('}'),
                        }
                        continue;
                    }
                    LKind::Union(c) => ("union", c),
                    LKind::Intersection(c) => ("intersection", c),
                    LKind::Difference(c) => ("difference", c),
                };
                out.push_str(&format!(
                    "{{\"op\": \"{op}\", \"bbox\": {}, \"span\": {}, \"children\": [",
                    bbox3(&node.bbox),
                    span(&node.span)
                ));
                push_children(
                    &mut stack,
                    children.iter().map(|&c| Task::Node(c, depth + 1)),
                    depth,
                );
            }
            Task::Profile(id, depth) => {
                let node = tree.profile(id);
                let (op, children) = match &node.kind {
                    PKind::Leaf(leaf) => {
                        write_pleaf(out, leaf, &node.bbox, &node.span);
                        continue;
                    }
                    PKind::Union(c) => ("union", c),
                    PKind::Intersection(c) => ("intersection", c),
                    PKind::Difference(c) => ("difference", c),
                };
                out.push_str(&format!(
                    "{{\"op\": \"{op}\", \"bbox\": {}, \"span\": {}, \"children\": [",
                    bbox2(&node.bbox),
                    span(&node.span)
                ));
                push_children(
                    &mut stack,
                    children.iter().map(|&c| Task::Profile(c, depth + 1)),
                    depth,
                );
            }
        }
    }
}

/// Schedules `\n<indent>child,` … `\n<indent>]}` (pushed in reverse onto the stack).
fn push_children<I: DoubleEndedIterator<Item = Task>>(
    stack: &mut Vec<Task>,
    children: I,
    depth: usize,
) {
    let inner = "  ".repeat(depth + 1);
    stack.push(Task::Text(format!("\n{}]}}", "  ".repeat(depth))));
    let mut first = true;
    for child in children.rev() {
        if !first {
            stack.push(Task::Text(",".into()));
        }
        first = false;
        stack.push(child);
        stack.push(Task::Text(format!("\n{inner}")));
    }
}

fn write_leaf(out: &mut String, leaf: &Leaf) {
    match &leaf.primitive {
        Primitive::Sphere { r } => out.push_str(&format!(", \"r\": {}", num(*r))),
        Primitive::Box { size } => out.push_str(&format!(", \"size\": {}", list(&size.to_array()))),
        Primitive::Cylinder { h, r1, r2 } => out.push_str(&format!(
            ", \"h\": {}, \"r1\": {}, \"r2\": {}",
            num(*h),
            num(*r1),
            num(*r2)
        )),
        Primitive::Polyhedron { points, faces } => {
            let pts: Vec<String> = points.iter().map(|p| list(&p.to_array())).collect();
            let fs: Vec<String> = faces
                .iter()
                .map(|f| {
                    format!(
                        "[{}]",
                        f.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
                    )
                })
                .collect();
            out.push_str(&format!(
                ", \"points\": [{}], \"faces\": [{}]",
                pts.join(", "),
                fs.join(", ")
            ));
        }
        Primitive::LinearExtrude {
            height,
            twist,
            scale,
            slices,
            ..
        } => out.push_str(&format!(
            ", \"height\": {}, \"twist\": {}, \"scale\": {}, \"slices\": {}",
            num(*height),
            num(*twist),
            list(&scale.to_array()),
            slices.map_or("null".to_string(), |s| s.to_string())
        )),
        Primitive::RotateExtrude { angle, .. } => {
            out.push_str(&format!(", \"angle\": {}", num(*angle)))
        }
    }
    let attrs: Vec<String> = leaf
        .attrs
        .iter()
        .map(|(k, v)| format!("{}: {}", string(k), attr(v)))
        .collect();
    out.push_str(&format!(
        ", \"matrix\": {}, \"mirrored\": {}, \"color\": {}, \"highlight\": {}, \"attrs\": {{{}}}, \"bbox\": {}, \"span\": {}",
        matrix4(&leaf.world_from_local),
        leaf.mirrored,
        color(&leaf.color),
        leaf.highlight,
        attrs.join(", "),
        bbox3(&leaf.bbox),
        span(&leaf.span)
    ));
}

fn write_pleaf(out: &mut String, leaf: &PLeaf, bbox: &Aabb2, sp: &Span) {
    out.push_str(&format!("{{\"primitive\": \"{}\"", leaf.shape.name()));
    match &leaf.shape {
        Shape::Square { size } => out.push_str(&format!(", \"size\": {}", list(&size.to_array()))),
        Shape::Circle { r } => out.push_str(&format!(", \"r\": {}", num(*r))),
        Shape::Polygon { outlines } => {
            let ols: Vec<String> = outlines
                .iter()
                .map(|o| {
                    format!(
                        "[{}]",
                        o.iter()
                            .map(|p| list(&p.to_array()))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })
                .collect();
            out.push_str(&format!(", \"outlines\": [{}]", ols.join(", ")));
        }
    }
    out.push_str(&format!(
        ", \"matrix\": {}, \"mirrored\": {}, \"color\": {}, \"bbox\": {}, \"span\": {}}}",
        matrix3(&leaf.profile_from_local),
        leaf.mirrored,
        color(&leaf.color),
        bbox2(bbox),
        span(sp)
    ));
}

/// A finite number (geometry is always finite after lowering; `null` otherwise).
fn num(x: f64) -> String {
    serde_json::Number::from_f64(x).map_or("null".to_string(), |n| n.to_string())
}

fn list(values: &[f64]) -> String {
    format!(
        "[{}]",
        values
            .iter()
            .map(|v| num(*v))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

fn string(s: &str) -> String {
    serde_json::to_string(s).expect("strings serialize")
}

/// 4×4 row-major `world_from_local`.
fn matrix4(m: &DAffine3) -> String {
    let a = m.matrix3;
    let t = m.translation;
    let rows: Vec<String> = (0..3)
        .map(|i| list(&[a.x_axis[i], a.y_axis[i], a.z_axis[i], t[i]]))
        .chain(std::iter::once(list(&[0.0, 0.0, 0.0, 1.0])))
        .collect();
    format!("[{}]", rows.join(", "))
}

/// 3×3 row-major `profile_from_local`.
fn matrix3(m: &DAffine2) -> String {
    let a = m.matrix2;
    let t = m.translation;
    let rows: Vec<String> = (0..2)
        .map(|i| list(&[a.x_axis[i], a.y_axis[i], t[i]]))
        .chain(std::iter::once(list(&[0.0, 0.0, 1.0])))
        .collect();
    format!("[{}]", rows.join(", "))
}

fn bbox3(b: &Aabb3) -> String {
    format!("[{}, {}]", list(&b.min.to_array()), list(&b.max.to_array()))
}

fn bbox2(b: &Aabb2) -> String {
    format!("[{}, {}]", list(&b.min.to_array()), list(&b.max.to_array()))
}

fn span(s: &Span) -> String {
    format!(
        "{{\"file\": {}, \"start\": {}, \"end\": {}}}",
        s.file.0, s.start, s.end
    )
}

fn color(c: &Option<[f64; 4]>) -> String {
    c.map_or("null".to_string(), |c| list(&c))
}

fn attr(v: &AttrValue) -> String {
    match v {
        AttrValue::Undef => "null".into(),
        AttrValue::Bool(b) => b.to_string(),
        AttrValue::Number(x) if x.is_finite() => num(*x),
        AttrValue::Number(x) if x.is_nan() => "\"nan\"".into(),
        AttrValue::Number(x) => if *x > 0.0 { "\"inf\"" } else { "\"-inf\"" }.into(),
        AttrValue::Str(s) => string(s),
        AttrValue::List(items) => format!(
            "[{}]",
            items.iter().map(attr).collect::<Vec<_>>().join(", ")
        ),
    }
}

#[cfg(test)]
mod tests;
