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

/// The builtin's name as a static string (`""` for a name that is not one).
pub(crate) fn static_name(name: &str) -> &'static str {
    GEOMETRY_MODULES
        .iter()
        .find(|n| **n == name)
        .copied()
        .unwrap_or("")
}

/// The parameters each builtin declares (OpenSCAD 2021.01); other named arguments warn.
fn parameters(name: &str) -> &'static [&'static str] {
    match name {
        "cube" | "square" => &["size", "center"],
        "sphere" | "circle" => &["r", "d"],
        "cylinder" => &["h", "r1", "r2", "center", "r", "d", "d1", "d2"],
        "polyhedron" => &["points", "faces", "convexity", "triangles"],
        "polygon" => &["points", "paths", "convexity"],
        // `segments` and `v` (linear_extrude) and `start` (rotate_extrude) come from current
        // OpenSCAD's `.csg` export.
        "linear_extrude" => &[
            "file",
            "layer",
            "height",
            "origin",
            "scale",
            "center",
            "twist",
            "slices",
            "convexity",
            "segments",
            "v",
        ],
        "rotate_extrude" => &[
            "file",
            "layer",
            "origin",
            "scale",
            "angle",
            "convexity",
            "start",
        ],
        "translate" | "scale" | "mirror" => &["v"],
        "rotate" => &["a", "v"],
        "multmatrix" => &["m"],
        "color" => &["c", "alpha"],
        "render" => &["convexity"],
        _ => &[],
    }
}

/// A defined value that is not a finite number (OpenSCAD's `getDouble` fails on it).
fn finite(v: Option<&Value>) -> Option<f64> {
    num(v).filter(|x| x.is_finite())
}

fn echo_of(v: Option<&Value>) -> String {
    v.map(Value::to_echo_string)
        .unwrap_or_else(|| "undef".into())
}

fn defined(v: Option<&Value>) -> bool {
    !matches!(v, None | Some(Value::Undef))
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

/// Convexity is an integer in OpenSCAD (a fraction is truncated).
fn convexity(v: Option<&Value>, default: f64) -> f64 {
    finite(v).map(f64::trunc).unwrap_or(default)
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

    pub(crate) fn geometry_kind(
        &mut self,
        name: &str,
        a: &[ArgValue],
        span: Span,
    ) -> EvalResult<NodeKind> {
        let declared = parameters(name);
        for arg in a {
            if let Some(n) = arg
                .name
                .as_ref()
                .filter(|n| !n.starts_with('$') && !declared.contains(&&***n))
            {
                self.warn(format!("variable {n} not specified as parameter"), arg.span);
            }
        }
        Ok(match name {
            "cube" => {
                let v = pick(a, "size", 0);
                let size = match v {
                    Some(Value::Number(s)) => [*s; 3],
                    _ => vec_n::<3>(v).unwrap_or_else(|| {
                        if defined(v) {
                            self.warn(
                                format!(
                                    "Unable to convert cube(size={}, ...) parameter to a number or a vec3 of numbers",
                                    echo_of(v)
                                ),
                                span,
                            );
                        }
                        [1.0; 3]
                    }),
                };
                NodeKind::Cube {
                    size,
                    center: bool_arg(pick(a, "center", 1)).unwrap_or(false),
                }
            }
            "sphere" => {
                let r = self.radius(a, "r", "d", 0).unwrap_or(1.0);
                NodeKind::Sphere {
                    r,
                    facets: self.facets(span),
                }
            }
            "cylinder" => self.cylinder(a, span),
            "polyhedron" => {
                let triangles = index_lists(pick(a, "triangles", usize::MAX));
                if triangles.is_some() {
                    self.message(super::Message::Diagnostic(
                        crate::lang::diag::Diagnostic::deprecated(
                            "polyhedron(triangles=[]) will be removed in future releases. Use polyhedron(faces=[]) instead.",
                            None,
                        ),
                    ));
                }
                let mut faces = index_lists(pick(a, "faces", 1))
                    .or(triangles)
                    .unwrap_or_default();
                faces.retain(|f| f.len() >= 3);
                NodeKind::Polyhedron {
                    points: points::<3>(pick(a, "points", 0)),
                    faces,
                    convexity: convexity(pick(a, "convexity", 2), 1.0).max(1.0),
                }
            }
            "square" => {
                let v = pick(a, "size", 0);
                let size = match v {
                    Some(Value::Number(s)) => [*s; 2],
                    _ => vec_n::<2>(v).unwrap_or_else(|| {
                        if defined(v) {
                            self.warn(
                                format!(
                                    "Unable to convert square(size={}, ...) parameter to a number or a vec2 of numbers",
                                    echo_of(v)
                                ),
                                span,
                            );
                        }
                        [1.0; 2]
                    }),
                };
                NodeKind::Square {
                    size,
                    center: bool_arg(pick(a, "center", 1)).unwrap_or(false),
                }
            }
            "circle" => {
                let r = self.radius(a, "r", "d", 0).unwrap_or(1.0);
                NodeKind::Circle {
                    r,
                    facets: self.facets(span),
                }
            }
            "polygon" => NodeKind::Polygon {
                points: points::<2>(pick(a, "points", 0)),
                paths: index_lists(pick(a, "paths", 1)),
                convexity: convexity(pick(a, "convexity", 2), 1.0).max(1.0),
            },
            "linear_extrude" => self.linear_extrude(a, span),
            "rotate_extrude" => {
                let given = num(pick(a, "angle", 0));
                let mut angle = given.unwrap_or(360.0);
                if angle > 360.0 || angle <= -360.0 {
                    angle = 360.0;
                }
                let start = num(pick(a, "start", usize::MAX)).unwrap_or(if given.is_some() {
                    0.0
                } else {
                    180.0
                });
                NodeKind::RotateExtrude(RotateExtrude {
                    angle,
                    start,
                    convexity: convexity(pick(a, "convexity", usize::MAX), 2.0),
                    facets: self.facets(span),
                })
            }
            "translate" => {
                let arg = pick(a, "v", 0);
                let v = finite3(vec23(arg, 0.0)).unwrap_or_else(|| {
                    self.warn(
                        format!(
                            "Unable to convert translate({}) parameter to a vec3 or vec2 of numbers",
                            echo_of(arg)
                        ),
                        span,
                    );
                    [0.0; 3]
                });
                let mut m = IDENTITY;
                for (row, t) in m.iter_mut().zip(v) {
                    row[3] = t;
                }
                NodeKind::Transform(m)
            }
            "scale" => {
                let arg = pick(a, "v", 0);
                let v = match finite(arg) {
                    Some(s) => Some([s; 3]),
                    None => finite3(vec23(arg, 1.0)),
                }
                .unwrap_or_else(|| {
                    self.warn(
                        format!(
                            "Unable to convert scale({}) parameter to a number, a vec3 or vec2 of numbers or a number",
                            echo_of(arg)
                        ),
                        span,
                    );
                    [1.0; 3]
                });
                let mut m = IDENTITY;
                for (i, s) in v.into_iter().enumerate() {
                    m[i][i] = s;
                }
                NodeKind::Transform(m)
            }
            "rotate" => {
                let (m, warning) = rotation(pick(a, "a", 0), pick(a, "v", 1));
                self.warn_opt(warning, span);
                NodeKind::Transform(m)
            }
            "mirror" => {
                let arg = pick(a, "v", 0);
                let v = finite3(vec23(arg, 0.0)).unwrap_or_else(|| {
                    self.warn(
                        format!(
                            "Unable to convert mirror({}) parameter to a vec3 or vec2 of numbers",
                            echo_of(arg)
                        ),
                        span,
                    );
                    [1.0, 0.0, 0.0]
                });
                NodeKind::Transform(mirror(v))
            }
            "multmatrix" => NodeKind::Transform(multmatrix(pick(a, "m", 0))),
            "color" => NodeKind::Color(self.color(pick(a, "c", 0), num(pick(a, "alpha", 1)), span)),
            "render" => NodeKind::Render {
                convexity: convexity(pick(a, "convexity", 0), 1.0),
            },
            "union" => NodeKind::Union,
            "difference" => NodeKind::Difference,
            "intersection" => NodeKind::Intersection,
            _ => NodeKind::Group,
        })
    }

    fn cylinder(&mut self, a: &[ArgValue], span: Span) -> NodeKind {
        let h = num(pick(a, "h", 0)).unwrap_or(1.0);
        let r = num(pick(a, "r", usize::MAX));
        let r1 = num(pick(a, "r1", 1));
        let r2 = num(pick(a, "r2", 2));
        if r.is_some() && (r1.is_some() || r2.is_some()) {
            self.warn("Cylinder parameters ambiguous", span);
        }
        let both = self.radius(a, "r", "d", usize::MAX);
        let mut lo = both.unwrap_or(1.0);
        let mut hi = lo;
        if let Some(x) = self.radius(a, "r1", "d1", 1) {
            lo = x;
        }
        if let Some(x) = self.radius(a, "r2", "d2", 2) {
            hi = x;
        }
        NodeKind::Cylinder {
            h,
            r1: lo,
            r2: hi,
            center: bool_arg(pick(a, "center", 3)).unwrap_or(false),
            facets: self.facets(span),
        }
    }

    /// A radius given as `r` or as diameter `d` (which wins, with OpenSCAD's warning).
    fn radius(&mut self, a: &[ArgValue], r: &str, d: &str, pos: usize) -> Option<f64> {
        let rv = num(pick(a, r, pos));
        match num(pick(a, d, usize::MAX)) {
            Some(dv) => {
                if rv.is_some() {
                    let span = a
                        .iter()
                        .find(|x| x.name.as_deref() == Some(d))
                        .map(|x| x.span);
                    self.warn(
                        format!("Ignoring radius variable '{r}' as diameter '{d}' is defined too."),
                        span.unwrap_or_default(),
                    );
                }
                Some(dv / 2.0)
            }
            None => rv,
        }
    }

    /// `color(c, alpha)`: a vector (missing components 1), a name or `#hex`; invalid gives
    /// `[-1, -1, -1, alpha]`.
    fn color(&mut self, c: Option<&Value>, alpha: Option<f64>, span: Span) -> [f64; 4] {
        let mut rgba = match c {
            Some(Value::Vector(items)) => {
                let mut out = [1.0; 4];
                for (o, x) in out.iter_mut().zip(items.iter()) {
                    if let Value::Number(x) = x {
                        *o = *x;
                    }
                }
                // `[-1, -1, -1, a]` is the tree's "no colour" marker, as OpenSCAD exports it.
                let marker = out[..3] == [-1.0; 3];
                for x in out.into_iter().filter(|_| !marker) {
                    if !(0.0..=1.0).contains(&x) {
                        self.warn(
                            format!(
                                "color() expects numbers between 0.0 and 1.0. Value of {x:.1} is out of range"
                            ),
                            span,
                        );
                    }
                }
                out
            }
            Some(Value::Str(s)) => parse_color(s).unwrap_or_else(|| {
                self.warn(format!("Unable to parse color \"{s}\""), span);
                self.raw_line("Please see https://en.wikipedia.org/wiki/Web_colors");
                [-1.0, -1.0, -1.0, 1.0]
            }),
            _ => [-1.0, -1.0, -1.0, 1.0],
        };
        if let Some(a) = alpha {
            rgba[3] = a;
        }
        rgba
    }

    fn linear_extrude(&mut self, a: &[ArgValue], span: Span) -> NodeKind {
        // `h` as an alias of `height` came after 2021.01.
        let height = num(pick(a, "height", 0)).unwrap_or(100.0).max(0.0);
        let v = finite3(vec23(pick(a, "v", usize::MAX), 0.0));
        if v.is_some_and(|v| v[0] != 0.0 || v[1] != 0.0 || v[2] <= 0.0) {
            self.warn(
                "linear_extrude(v=...) along a direction other than +Z is not supported; extruding along +Z",
                span,
            );
        }
        let scale = match pick(a, "scale", usize::MAX) {
            Some(Value::Number(s)) => [*s; 2],
            v => vec_n::<2>(v).unwrap_or([1.0; 2]),
        }
        .map(|s| s.max(0.0));
        NodeKind::LinearExtrude(LinearExtrude {
            height,
            center: bool_arg(pick(a, "center", usize::MAX)).unwrap_or(false),
            twist: num(pick(a, "twist", usize::MAX)).unwrap_or(0.0),
            slices: num(pick(a, "slices", usize::MAX)).map(f64::trunc),
            scale,
            convexity: convexity(pick(a, "convexity", usize::MAX), 1.0).max(1.0),
            facets: self.facets(span),
        })
    }
}

/// `rotate(a)`: a vector of angles (about X, then Y, then Z) or an angle about axis `v`,
/// with OpenSCAD's warning when an argument cannot be used.
fn rotation(a: Option<&Value>, v: Option<&Value>) -> (Matrix4, Option<String>) {
    let v_given = defined(v);
    match a {
        Some(Value::Vector(items)) => {
            let mut ok = items.len() <= 3;
            let mut ang = [0.0; 3];
            for (o, x) in ang.iter_mut().zip(items.iter()) {
                match finite(Some(x)) {
                    Some(x) => *o = x,
                    None => ok = false,
                }
            }
            let [sx, sy, sz] = ang.map(sin_degrees);
            let [cx, cy, cz] = ang.map(cos_degrees);
            let m = from3([
                [cy * cz, cz * sx * sy - cx * sz, cx * cz * sy + sx * sz],
                [cy * sz, cx * cz + sx * sy * sz, -cz * sx + cx * sy * sz],
                [-sy, cy * sx, cx * cy],
            ]);
            let (ae, ve) = (echo_of(a), echo_of(v));
            let warning = match (ok, v_given) {
                (true, true) => Some(format!(
                    "When parameter a is supplied as vector, v is ignored rotate(a={ae}, v={ve})"
                )),
                (true, false) => None,
                (false, true) => Some(format!(
                    "Problem converting rotate(a={ae}, v={ve}) parameter"
                )),
                (false, false) => Some(format!("Problem converting rotate(a={ae}) parameter")),
            };
            (m, warning)
        }
        _ => {
            let angle = finite(a);
            let axis = finite3(vec23(v, 0.0));
            let warning = if v_given && axis.is_none() {
                Some(match angle {
                    Some(_) => {
                        format!("Problem converting rotate(..., v={}) parameter", echo_of(v))
                    }
                    None => format!(
                        "Problem converting rotate(a={}, v={}) parameter",
                        echo_of(a),
                        echo_of(v)
                    ),
                })
            } else if angle.is_none() {
                Some(format!(
                    "Problem converting rotate(a={}) parameter",
                    echo_of(a)
                ))
            } else {
                None
            };
            let [x, y, z] = axis.unwrap_or([0.0, 0.0, 1.0]);
            (angle_axis(angle.unwrap_or(0.0), [x, y, z]), warning)
        }
    }
}

/// Rotation by `angle` degrees about `axis` (Rodrigues), exact at special angles.
fn angle_axis(angle: f64, axis: [f64; 3]) -> Matrix4 {
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if len == 0.0 || !len.is_finite() {
        return IDENTITY;
    }
    let [x, y, z] = axis.map(|c| c / len);
    let (s, c) = (sin_degrees(angle), cos_degrees(angle));
    let t = 1.0 - c;
    from3([
        [x * x * t + c, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, y * y * t + c, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, z * z * t + c],
    ])
}

/// A rotation as a 4×4 matrix; `-0` entries become `0`, as OpenSCAD's matrices have them.
fn from3(r: [[f64; 3]; 3]) -> Matrix4 {
    let mut m = IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = r[i][j] + 0.0;
        }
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

/// All three components finite.
fn finite3(v: Option<[f64; 3]>) -> Option<[f64; 3]> {
    v.filter(|c| c.iter().all(|x| x.is_finite()))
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
        let a = rotation(Some(&v), None).0;
        let b = rotation(Some(&Value::Number(30.0)), None).0;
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
