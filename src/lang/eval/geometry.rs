//! The geometry builtins: primitives, transforms, colour and booleans, with their
//! arguments resolved as OpenSCAD resolves them (`primitives.cc`, `TransformNode.cc`,
//! `ColorNode.cc`, `linearextrude.cc`, `rotateextrude.cc` of OpenSCAD 2021.01).
//!
//! Conversion failures keep the default, as OpenSCAD does; `center` counts only when it
//! is a bool. Range checks (negative sizes, singular matrices) belong to lowering.

use super::args::{ArgValue, pick};
use super::colors::parse_color;
use super::{EvalResult, Evaluator};
use crate::csg::{Facets, IDENTITY, LinearExtrude, Matrix4, NodeKind, RotateExtrude};
use crate::lang::functions::{cos_degrees, sin_degrees};
use crate::lang::value::Value;
use crate::span::Span;

const GEOMETRY_MODULES: &[&str] = &[
    "cube",
    "sphere",
    "cylinder",
    "polyhedron",
    "square",
    "circle",
    "polygon",
    "linear_extrude",
    "rotate_extrude",
    "translate",
    "rotate",
    "scale",
    "mirror",
    "multmatrix",
    "color",
    "union",
    "difference",
    "intersection",
    "group",
    "render",
];

pub(crate) fn is_geometry_module(name: &str) -> bool {
    GEOMETRY_MODULES.contains(&name)
}

/// Primitives ignore their child block; everything else instantiates it.
pub(crate) fn takes_children(kind: &NodeKind) -> bool {
    !matches!(
        kind,
        NodeKind::Cube { .. }
            | NodeKind::Sphere { .. }
            | NodeKind::Cylinder { .. }
            | NodeKind::Polyhedron { .. }
            | NodeKind::Square { .. }
            | NodeKind::Circle { .. }
            | NodeKind::Polygon { .. }
    )
}

fn num(v: Option<&Value>) -> Option<f64> {
    match v {
        Some(Value::Number(x)) => Some(*x),
        _ => None,
    }
}

fn bool_arg(v: Option<&Value>) -> Option<bool> {
    match v {
        Some(Value::Bool(b)) => Some(*b),
        _ => None,
    }
}

/// A vector of exactly `N` numbers.
fn vec_n<const N: usize>(v: Option<&Value>) -> Option<[f64; N]> {
    let Some(Value::Vector(items)) = v else {
        return None;
    };
    if items.len() != N {
        return None;
    }
    let mut out = [0.0; N];
    for (o, item) in out.iter_mut().zip(items.iter()) {
        *o = num(Some(item))?;
    }
    Some(out)
}

/// A vector of 2 or 3 numbers, missing `z` filled with `z_default`.
fn vec23(v: Option<&Value>, z_default: f64) -> Option<[f64; 3]> {
    vec_n::<3>(v).or_else(|| vec_n::<2>(v).map(|[x, y]| [x, y, z_default]))
}

fn points<const N: usize>(v: Option<&Value>) -> Vec<[f64; N]> {
    let Some(Value::Vector(items)) = v else {
        return Vec::new();
    };
    items
        .iter()
        .map(|p| match p {
            Value::Vector(c) => {
                let mut out = [0.0; N];
                for (o, x) in out.iter_mut().zip(c.iter()) {
                    *o = num(Some(x)).unwrap_or(0.0);
                }
                out
            }
            _ => [0.0; N],
        })
        .collect()
}

fn index_lists(v: Option<&Value>) -> Option<Vec<Vec<usize>>> {
    let Some(Value::Vector(items)) = v else {
        return None;
    };
    Some(
        items
            .iter()
            .map(|f| match f {
                Value::Vector(ix) => ix
                    .iter()
                    .filter_map(|i| num(Some(i)).filter(|x| *x >= 0.0).map(|x| x as usize))
                    .collect(),
                _ => Vec::new(),
            })
            .collect(),
    )
}

impl Evaluator<'_> {
    /// `$fn $fa $fs` in force here, clamped as OpenSCAD clamps them.
    fn facets(&mut self, span: Span) -> Facets {
        let get = |ev: &mut Self, n: &str, d: f64| num(ev.lookup_special(n).as_ref()).unwrap_or(d);
        let fn_ = get(self, "$fn", 0.0);
        let mut fa = get(self, "$fa", 12.0);
        let mut fs = get(self, "$fs", 2.0);
        if fs < 0.01 {
            self.warn("$fs too small - clamping to 0.010000", span);
            fs = 0.01;
        }
        if fa < 0.01 {
            self.warn("$fa too small - clamping to 0.010000", span);
            fa = 0.01;
        }
        Facets { fn_, fa, fs }
    }

    pub(crate) fn geometry_kind(&mut self, name: &str, a: &[ArgValue], span: Span) -> EvalResult<NodeKind> {
        Ok(match name {
            "cube" => {
                let size = match pick(a, "size", 0) {
                    Some(Value::Number(s)) => [*s; 3],
                    v => vec_n::<3>(v).unwrap_or([1.0; 3]),
                };
                NodeKind::Cube {
                    size,
                    center: bool_arg(pick(a, "center", 1)).unwrap_or(false),
                }
            }
            "sphere" => {
                let mut r = num(pick(a, "r", 0)).unwrap_or(1.0);
                if let Some(d) = num(pick(a, "d", usize::MAX)) {
                    r = d / 2.0;
                }
                NodeKind::Sphere {
                    r,
                    facets: self.facets(span),
                }
            }
            "cylinder" => self.cylinder(a, span),
            "polyhedron" => {
                let mut faces = index_lists(pick(a, "faces", 1))
                    .or_else(|| index_lists(pick(a, "triangles", usize::MAX)))
                    .unwrap_or_default();
                faces.retain(|f| f.len() >= 3);
                NodeKind::Polyhedron {
                    points: points::<3>(pick(a, "points", 0)),
                    faces,
                    convexity: num(pick(a, "convexity", 2)).unwrap_or(1.0).max(1.0),
                }
            }
            "square" => {
                let size = match pick(a, "size", 0) {
                    Some(Value::Number(s)) => [*s; 2],
                    v => vec_n::<2>(v).unwrap_or([1.0; 2]),
                };
                NodeKind::Square {
                    size,
                    center: bool_arg(pick(a, "center", 1)).unwrap_or(false),
                }
            }
            "circle" => {
                let mut r = num(pick(a, "r", 0)).unwrap_or(1.0);
                if let Some(d) = num(pick(a, "d", usize::MAX)) {
                    r = d / 2.0;
                }
                NodeKind::Circle {
                    r,
                    facets: self.facets(span),
                }
            }
            "polygon" => NodeKind::Polygon {
                points: points::<2>(pick(a, "points", 0)),
                paths: index_lists(pick(a, "paths", 1)),
                convexity: num(pick(a, "convexity", 2)).unwrap_or(1.0).max(1.0),
            },
            "linear_extrude" => self.linear_extrude(a, span),
            "rotate_extrude" => {
                let given = num(pick(a, "angle", 0));
                let mut angle = given.unwrap_or(360.0);
                if angle > 360.0 || angle <= -360.0 {
                    angle = 360.0;
                }
                let start = num(pick(a, "start", usize::MAX))
                    .unwrap_or(if given.is_some() { 0.0 } else { 180.0 });
                NodeKind::RotateExtrude(RotateExtrude {
                    angle,
                    start,
                    convexity: num(pick(a, "convexity", usize::MAX)).unwrap_or(2.0).max(2.0),
                    facets: self.facets(span),
                })
            }
            "translate" => {
                let v = vec23(pick(a, "v", 0), 0.0).unwrap_or([0.0; 3]);
                let mut m = IDENTITY;
                for (row, t) in m.iter_mut().zip(v) {
                    row[3] = t;
                }
                NodeKind::Transform(m)
            }
            "scale" => {
                let v = match pick(a, "v", 0) {
                    Some(Value::Number(s)) => [*s; 3],
                    v => vec23(v, 1.0).unwrap_or([1.0; 3]),
                };
                let mut m = IDENTITY;
                for (i, s) in v.into_iter().enumerate() {
                    m[i][i] = s;
                }
                NodeKind::Transform(m)
            }
            "rotate" => NodeKind::Transform(rotation(pick(a, "a", 0), pick(a, "v", 1))),
            "mirror" => {
                let v = vec23(pick(a, "v", 0), 0.0).unwrap_or([1.0, 0.0, 0.0]);
                NodeKind::Transform(mirror(v))
            }
            "multmatrix" => NodeKind::Transform(multmatrix(pick(a, "m", 0))),
            "color" => NodeKind::Color(color(pick(a, "c", 0), num(pick(a, "alpha", 1)))),
            "render" => NodeKind::Render {
                convexity: num(pick(a, "convexity", 0)).unwrap_or(1.0),
            },
            "union" => NodeKind::Union,
            "difference" => NodeKind::Difference,
            "intersection" => NodeKind::Intersection,
            _ => NodeKind::Group,
        })
    }

    fn cylinder(&mut self, a: &[ArgValue], span: Span) -> NodeKind {
        let h = num(pick(a, "h", 0)).unwrap_or(1.0);
        let mut r1 = 1.0;
        let mut r2 = 1.0;
        if let Some(r) = num(pick(a, "r", usize::MAX)) {
            r1 = r;
            r2 = r;
        }
        if let Some(r) = num(pick(a, "r1", 1)) {
            r1 = r;
        }
        if let Some(r) = num(pick(a, "r2", 2)) {
            r2 = r;
        }
        if let Some(d) = num(pick(a, "d", usize::MAX)) {
            r1 = d / 2.0;
            r2 = d / 2.0;
        }
        if let Some(d) = num(pick(a, "d1", usize::MAX)) {
            r1 = d / 2.0;
        }
        if let Some(d) = num(pick(a, "d2", usize::MAX)) {
            r2 = d / 2.0;
        }
        NodeKind::Cylinder {
            h,
            r1,
            r2,
            center: bool_arg(pick(a, "center", 3)).unwrap_or(false),
            facets: self.facets(span),
        }
    }

    fn linear_extrude(&mut self, a: &[ArgValue], span: Span) -> NodeKind {
        let height = num(pick(a, "height", 0))
            .or_else(|| num(pick(a, "h", usize::MAX)))
            .unwrap_or(100.0);
        let scale = match pick(a, "scale", usize::MAX) {
            Some(Value::Number(s)) => [*s; 2],
            v => vec_n::<2>(v).unwrap_or([1.0; 2]),
        }
        .map(|s| s.max(0.0));
        NodeKind::LinearExtrude(LinearExtrude {
            height,
            center: bool_arg(pick(a, "center", usize::MAX)).unwrap_or(false),
            twist: num(pick(a, "twist", usize::MAX)).unwrap_or(0.0),
            slices: num(pick(a, "slices", usize::MAX)),
            scale,
            convexity: num(pick(a, "convexity", usize::MAX)).unwrap_or(1.0),
            facets: self.facets(span),
        })
    }
}

/// `rotate(a)`: a vector of angles (about X, then Y, then Z) or an angle about axis `v`.
fn rotation(a: Option<&Value>, v: Option<&Value>) -> Matrix4 {
    match a {
        Some(Value::Vector(items)) => {
            let mut ang = [0.0; 3];
            for (o, x) in ang.iter_mut().zip(items.iter()) {
                *o = num(Some(x)).unwrap_or(0.0);
            }
            let [sx, sy, sz] = ang.map(sin_degrees);
            let [cx, cy, cz] = ang.map(cos_degrees);
            from3([
                [cy * cz, cz * sx * sy - cx * sz, cx * cz * sy + sx * sz],
                [cy * sz, cx * cz + sx * sy * sz, -cz * sx + cx * sy * sz],
                [-sy, cy * sx, cx * cy],
            ])
        }
        Some(Value::Number(angle)) => {
            let axis = vec23(v, 0.0).unwrap_or([0.0, 0.0, 1.0]);
            let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            if len == 0.0 || !len.is_finite() {
                return IDENTITY;
            }
            let [x, y, z] = axis.map(|c| c / len);
            let (s, c) = (sin_degrees(*angle), cos_degrees(*angle));
            let t = 1.0 - c;
            from3([
                [x * x * t + c, x * y * t - z * s, x * z * t + y * s],
                [y * x * t + z * s, y * y * t + c, y * z * t - x * s],
                [z * x * t - y * s, z * y * t + x * s, z * z * t + c],
            ])
        }
        _ => IDENTITY,
    }
}

fn from3(r: [[f64; 3]; 3]) -> Matrix4 {
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][..3].copy_from_slice(&r[i]);
    }
    m
}

/// Reflection through the plane through the origin with normal `v`.
fn mirror(v: [f64; 3]) -> Matrix4 {
    let n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if n2 == 0.0 || !n2.is_finite() {
        return IDENTITY;
    }
    let mut m = IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] -= 2.0 * v[i] * v[j] / n2;
        }
    }
    m
}

/// Up to 4×4 numbers; missing or non-numeric entries stay as the identity's.
fn multmatrix(v: Option<&Value>) -> Matrix4 {
    let mut m = IDENTITY;
    if let Some(Value::Vector(rows)) = v {
        for (i, row) in rows.iter().take(4).enumerate() {
            if let Value::Vector(cols) = row {
                for (j, x) in cols.iter().take(4).enumerate() {
                    if let Value::Number(x) = x {
                        m[i][j] = *x;
                    }
                }
            }
        }
    }
    let w = m[3][3];
    if w != 1.0 && w != 0.0 && w.is_finite() {
        for row in m.iter_mut() {
            for x in row.iter_mut() {
                *x /= w;
            }
        }
    }
    m
}

/// `color(c, alpha)`: a vector (missing components 1), a name or `#hex`; invalid gives
/// `[-1, -1, -1, alpha]`.
fn color(c: Option<&Value>, alpha: Option<f64>) -> [f64; 4] {
    let mut rgba = match c {
        Some(Value::Vector(items)) => {
            let mut out = [1.0; 4];
            for (o, x) in out.iter_mut().zip(items.iter()) {
                if let Value::Number(x) = x {
                    *o = *x;
                }
            }
            out
        }
        Some(Value::Str(s)) => parse_color(s).unwrap_or([-1.0, -1.0, -1.0, 1.0]),
        _ => [-1.0, -1.0, -1.0, 1.0],
    };
    if let Some(a) = alpha {
        rgba[3] = a;
    }
    rgba
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_about_z_by_vector_and_by_axis_agree() {
        let v = Value::Vector(std::rc::Rc::new(vec![
            Value::Number(0.0),
            Value::Number(0.0),
            Value::Number(30.0),
        ]));
        let a = rotation(Some(&v), None);
        let b = rotation(Some(&Value::Number(30.0)), None);
        for i in 0..4 {
            for j in 0..4 {
                assert!((a[i][j] - b[i][j]).abs() < 1e-15);
            }
        }
        assert_eq!(a[0][0], 3f64.sqrt() / 2.0);
        assert_eq!(a[1][0], 0.5);
    }

    #[test]
    fn mirror_reflects_through_the_plane() {
        let m = mirror([1.0, 1.0, 0.0]);
        assert_eq!(m[0][1], -1.0);
        assert_eq!(m[1][0], -1.0);
        assert_eq!(m[0][0], 0.0);
        assert_eq!(m[2][2], 1.0);
    }

    #[test]
    fn multmatrix_divides_by_w() {
        let row = |r: [f64; 4]| Value::Vector(std::rc::Rc::new(r.map(Value::Number).to_vec()));
        let m = Value::Vector(std::rc::Rc::new(vec![
            row([2.0, 0.0, 0.0, 2.0]),
            row([0.0, 2.0, 0.0, 0.0]),
            row([0.0, 0.0, 2.0, 0.0]),
            row([0.0, 0.0, 0.0, 2.0]),
        ]));
        let out = multmatrix(Some(&m));
        assert_eq!(out[0], [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(out[3][3], 1.0);
    }
}
