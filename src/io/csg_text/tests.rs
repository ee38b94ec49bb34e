//! Golden tests: the trees of a `.scad` file covering every node kind, built by hand, must
//! print exactly as `openscad` 2021.01 printed them (`OPENSCAD_2021` below, from
//! `openscad -o g.csg g.scad`, the source being the comments), and as HEAD's `toString`s
//! print them (the same text with the lines that differ replaced, `HEAD_CHANGES`).

use super::*;
use crate::csg::{IDENTITY, Matrix4, NodeModifiers};
use crate::span::Span;

fn n(kind: NodeKind) -> Node {
    Node::new(kind, Span::default())
}

fn with(kind: NodeKind, children: Vec<Node>) -> Node {
    n(kind).with_children(children)
}

fn f(fn_: f64, fa: f64, fs: f64) -> Facets {
    Facets { fn_, fa, fs }
}

fn cube(size: [f64; 3], center: bool) -> Node {
    n(NodeKind::Cube { size, center })
}

fn unit_cube() -> Node {
    cube([1.0; 3], false)
}

fn sphere(r: f64) -> Node {
    n(NodeKind::Sphere {
        r,
        facets: Facets::default(),
    })
}

fn square(size: [f64; 2], center: bool) -> Node {
    n(NodeKind::Square { size, center })
}

fn circle(r: f64) -> Node {
    n(NodeKind::Circle {
        r,
        facets: Facets::default(),
    })
}

fn translate(v: [f64; 3]) -> Matrix4 {
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][3] = v[i];
    }
    m
}

fn rot(axis: usize, deg: f64) -> Matrix4 {
    let (s, c) = deg.to_radians().sin_cos();
    let (i, j) = match axis {
        0 => (1, 2),
        _ => (0, 1),
    };
    let mut m = IDENTITY;
    m[i][i] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m[j][j] = c;
    m
}

fn linear(
    height: f64,
    center: bool,
    twist: f64,
    slices: Option<f64>,
    scale: [f64; 2],
    convexity: f64,
) -> Node {
    let le = LinearExtrude {
        height,
        center,
        twist,
        slices,
        scale,
        convexity,
        facets: Facets::default(),
    };
    with(NodeKind::LinearExtrude(le), vec![square([1.0, 1.0], false)])
}

fn rotate_ex(angle: f64, start: f64, convexity: f64) -> Node {
    let re = RotateExtrude {
        angle,
        start,
        convexity,
        facets: Facets::default(),
    };
    let ring = with(
        NodeKind::Transform(translate([2.0, 0.0, 0.0])),
        vec![circle(1.0)],
    );
    with(NodeKind::RotateExtrude(re), vec![ring])
}

fn modified(mut node: Node, background: bool, highlight: bool) -> Node {
    node.modifiers = NodeModifiers {
        highlight,
        background,
    };
    node
}

/// The tree of `g.scad`, statement by statement.
fn golden_tree() -> Tree {
    let third = 1.0 / 3.0;
    let roots = vec![
        cube([1.0, 2.0, 3.0], false), // cube([1,2,3]);
        cube([2.0; 3], true),         // cube(2, center=true);
        sphere(1.0),                  // sphere(1);
        n(NodeKind::Sphere {
            r: 2.5,
            facets: f(10.0, 5.0, 0.5),
        }), // sphere(r=2.5, $fn=10, $fa=5, $fs=0.5);
        n(NodeKind::Cylinder {
            h: 2.0,
            r1: 1.0,
            r2: 0.5,
            center: true,
            facets: Facets::default(),
        }),
        n(NodeKind::Cylinder {
            h: 10.0,
            r1: 5.0,
            r2: 0.0,
            center: false,
            facets: Facets::default(),
        }),
        n(NodeKind::Polyhedron {
            points: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1e-7],
            ],
            faces: vec![vec![0, 1, 2], vec![0, 3, 1], vec![0, 2, 3], vec![1, 3, 2]],
            convexity: 1.0,
        }),
        // polyhedron(points=[[0.1+0.2,1e6,-0],[1/3,2,3],[123456789,0,0],[1e21,1e-6,1e-5]], faces=[[0,1,2,3]], convexity=3);
        n(NodeKind::Polyhedron {
            points: vec![
                [0.1 + 0.2, 1e6, -0.0],
                [third, 2.0, 3.0],
                [123456789.0, 0.0, 0.0],
                [1e21, 1e-6, 1e-5],
            ],
            faces: vec![vec![0, 1, 2, 3]],
            convexity: 3.0,
        }),
        square([1.0, 2.0], false),
        square([3.0, 3.0], true),
        n(NodeKind::Circle {
            r: 1.5,
            facets: f(0.0, 5.0, 0.1),
        }),
        n(NodeKind::Polygon {
            points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1e-7]],
            paths: None,
            convexity: 1.0,
        }),
        n(NodeKind::Polygon {
            points: vec![
                [0.0, 0.0],
                [10.0, 0.0],
                [10.0, 10.0],
                [2.0, 2.0],
                [3.0, 2.0],
                [3.0, 3.0],
            ],
            paths: Some(vec![vec![0, 1, 2], vec![3, 4, 5]]),
            convexity: 2.0,
        }),
        n(NodeKind::Polygon {
            points: vec![[third, 1e6], [123456789.0, 2.0], [0.0, 1e-6]],
            paths: Some(vec![]),
            convexity: 1.0,
        }),
        linear(10.0, false, 0.0, None, [1.0, 1.0], 1.0), // linear_extrude(10) square(1);
        linear(10.0, true, -45.0, Some(10.0), [2.0, 2.0], 1.0),
        linear(10.0, false, 30.0, None, [1.0, 1.0], 1.0),
        linear(10.0, false, 0.0, Some(3.0), [1.0, 1.0], 1.0),
        linear(10.0, false, 0.0, None, [2.0, 0.5], 4.0),
        linear(0.123456789, false, 0.0, None, [3.0, 3.0], 1.0),
        rotate_ex(360.0, 180.0, 2.0), // rotate_extrude() translate([2,0]) circle(1);
        rotate_ex(90.0, 0.0, 5.0),
        with(
            NodeKind::Transform([
                [1.0, 2.0, 3.0, 4.0],
                [5.0, 6.0, 7.0, 8.0],
                [9.0, 10.0, 11.0, 12.0],
                [0.0, 0.0, 0.0, 1.0],
            ]),
            vec![unit_cube()],
        ),
        with(NodeKind::Transform(rot(0, 30.0)), vec![unit_cube()]), // rotate([30,0,0]) cube();
        with(
            NodeKind::Transform([
                [-1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ]),
            vec![unit_cube()],
        ),
        with(NodeKind::Color([1.0, 0.0, 0.0, 1.0]), vec![unit_cube()]),
        with(
            NodeKind::Color([0.0, 128.0 / 255.0, 0.0, 0.5]),
            vec![unit_cube()],
        ),
        with(NodeKind::Color([0.2, 0.3, 0.4, 0.1]), vec![unit_cube()]),
        with(NodeKind::Color([-1.0, -1.0, -1.0, 1.0]), vec![unit_cube()]),
        with(NodeKind::Render { convexity: 1.0 }, vec![unit_cube()]),
        with(NodeKind::Render { convexity: 3.0 }, vec![unit_cube()]),
        with(NodeKind::Group, vec![unit_cube()]),
        n(NodeKind::Group),
        with(NodeKind::Union, vec![unit_cube(), sphere(1.0)]),
        with(NodeKind::Difference, vec![unit_cube(), sphere(1.0)]),
        with(NodeKind::Intersection, vec![unit_cube(), sphere(1.0)]),
        n(NodeKind::Union),
        modified(unit_cube(), true, false),
        modified(unit_cube(), false, true),
        modified(unit_cube(), true, true),
        // %translate([1,0,0]) { #cube(); sphere(); }
        modified(
            with(
                NodeKind::Transform(translate([1.0, 0.0, 0.0])),
                vec![modified(unit_cube(), false, true), sphere(1.0)],
            ),
            true,
            false,
        ),
        // translate([0,0,1]) rotate([0,0,30]) #%cube();
        with(
            NodeKind::Transform(translate([0.0, 0.0, 1.0])),
            vec![with(
                NodeKind::Transform(rot(2, 30.0)),
                vec![modified(unit_cube(), true, true)],
            )],
        ),
        sphere(f64::INFINITY),
        sphere(1e6),
        sphere(1e-5),
        cube([-0.0; 3], false),
    ];
    Tree::new(roots)
}

const OPENSCAD_2021: &str = r#"cube(size = [1, 2, 3], center = false);
cube(size = [2, 2, 2], center = true);
sphere($fn = 0, $fa = 12, $fs = 2, r = 1);
sphere($fn = 10, $fa = 5, $fs = 0.5, r = 2.5);
cylinder($fn = 0, $fa = 12, $fs = 2, h = 2, r1 = 1, r2 = 0.5, center = true);
cylinder($fn = 0, $fa = 12, $fs = 2, h = 10, r1 = 5, r2 = 0, center = false);
polyhedron(points = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1e-7]], faces = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]], convexity = 1);
polyhedron(points = [[0.3, 1e+6, 0], [0.333333, 2, 3], [1.23457e+8, 0, 0], [1e+21, 1e-6, 0.00001]], faces = [[0, 1, 2, 3]], convexity = 3);
square(size = [1, 2], center = false);
square(size = [3, 3], center = true);
circle($fn = 0, $fa = 5, $fs = 0.1, r = 1.5);
polygon(points = [[0, 0], [1, 0], [1, 1e-7]], paths = undef, convexity = 1);
polygon(points = [[0, 0], [10, 0], [10, 10], [2, 2], [3, 2], [3, 3]], paths = [[0, 1, 2], [3, 4, 5]], convexity = 2);
polygon(points = [[0.333333, 1e+6], [1.23457e+8, 2], [0, 1e-6]], paths = [], convexity = 1);
linear_extrude(height = 10, center = false, convexity = 1, scale = [1, 1], $fn = 0, $fa = 12, $fs = 2) {
	square(size = [1, 1], center = false);
}
linear_extrude(height = 10, center = true, convexity = 1, twist = -45, slices = 10, scale = [2, 2]) {
	square(size = [1, 1], center = false);
}
linear_extrude(height = 10, center = false, convexity = 1, twist = 30, scale = [1, 1], $fn = 0, $fa = 12, $fs = 2) {
	square(size = [1, 1], center = false);
}
linear_extrude(height = 10, center = false, convexity = 1, slices = 3, scale = [1, 1]) {
	square(size = [1, 1], center = false);
}
linear_extrude(height = 10, center = false, convexity = 4, scale = [2, 0.5], $fn = 0, $fa = 12, $fs = 2) {
	square(size = [1, 1], center = false);
}
linear_extrude(height = 0.123457, center = false, convexity = 1, scale = [3, 3], $fn = 0, $fa = 12, $fs = 2) {
	square(size = [1, 1], center = false);
}
rotate_extrude(angle = 360, convexity = 2, $fn = 0, $fa = 12, $fs = 2) {
	multmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {
		circle($fn = 0, $fa = 12, $fs = 2, r = 1);
	}
}
rotate_extrude(angle = 90, convexity = 5, $fn = 0, $fa = 12, $fs = 2) {
	multmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {
		circle($fn = 0, $fa = 12, $fs = 2, r = 1);
	}
}
multmatrix([[1, 2, 3, 4], [5, 6, 7, 8], [9, 10, 11, 12], [0, 0, 0, 1]]) {
	cube(size = [1, 1, 1], center = false);
}
multmatrix([[1, 0, 0, 0], [0, 0.866025, -0.5, 0], [0, 0.5, 0.866025, 0], [0, 0, 0, 1]]) {
	cube(size = [1, 1, 1], center = false);
}
multmatrix([[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {
	cube(size = [1, 1, 1], center = false);
}
color([1, 0, 0, 1]) {
	cube(size = [1, 1, 1], center = false);
}
color([0, 0.501961, 0, 0.5]) {
	cube(size = [1, 1, 1], center = false);
}
color([0.2, 0.3, 0.4, 0.1]) {
	cube(size = [1, 1, 1], center = false);
}
color([-1, -1, -1, 1]) {
	cube(size = [1, 1, 1], center = false);
}
render(convexity = 1) {
	cube(size = [1, 1, 1], center = false);
}
render(convexity = 3) {
	cube(size = [1, 1, 1], center = false);
}
group() {
	cube(size = [1, 1, 1], center = false);
}
group();
union() {
	cube(size = [1, 1, 1], center = false);
	sphere($fn = 0, $fa = 12, $fs = 2, r = 1);
}
difference() {
	cube(size = [1, 1, 1], center = false);
	sphere($fn = 0, $fa = 12, $fs = 2, r = 1);
}
intersection() {
	cube(size = [1, 1, 1], center = false);
	sphere($fn = 0, $fa = 12, $fs = 2, r = 1);
}
union();
%cube(size = [1, 1, 1], center = false);
#cube(size = [1, 1, 1], center = false);
%#cube(size = [1, 1, 1], center = false);
%multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {
#	cube(size = [1, 1, 1], center = false);
	sphere($fn = 0, $fa = 12, $fs = 2, r = 1);
}
multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]) {
	multmatrix([[0.866025, -0.5, 0, 0], [0.5, 0.866025, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {
%#		cube(size = [1, 1, 1], center = false);
	}
}
sphere($fn = 0, $fa = 12, $fs = 2, r = inf);
sphere($fn = 0, $fa = 12, $fs = 2, r = 1e+06);
sphere($fn = 0, $fa = 12, $fs = 2, r = 1e-05);
cube(size = [-0, -0, -0], center = false);

"#;

/// Lines of `OPENSCAD_2021` that current OpenSCAD prints differently (from HEAD's
/// `PolyhedronNode`, `PolygonNode`, `LinearExtrudeNode` and `RotateExtrudeNode`
/// `toString`s: `ostream` numbers for points, an empty path list as `undef`, only the
/// non-default extrusion arguments, `start`).
const HEAD_CHANGES: &[(&str, &str)] = &[
    (
        "polyhedron(points = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1e-7]], faces = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]], convexity = 1);",
        "polyhedron(points = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1e-07]], faces = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]], convexity = 1);",
    ),
    (
        "polyhedron(points = [[0.3, 1e+6, 0], [0.333333, 2, 3], [1.23457e+8, 0, 0], [1e+21, 1e-6, 0.00001]], faces = [[0, 1, 2, 3]], convexity = 3);",
        "polyhedron(points = [[0.3, 1e+06, -0], [0.333333, 2, 3], [1.23457e+08, 0, 0], [1e+21, 1e-06, 1e-05]], faces = [[0, 1, 2, 3]], convexity = 3);",
    ),
    (
        "polygon(points = [[0, 0], [1, 0], [1, 1e-7]], paths = undef, convexity = 1);",
        "polygon(points = [[0, 0], [1, 0], [1, 1e-07]], paths = undef, convexity = 1);",
    ),
    (
        "polygon(points = [[0.333333, 1e+6], [1.23457e+8, 2], [0, 1e-6]], paths = [], convexity = 1);",
        "polygon(points = [[0.333333, 1e+06], [1.23457e+08, 2], [0, 1e-06]], paths = undef, convexity = 1);",
    ),
    (
        "linear_extrude(height = 10, center = false, convexity = 1, scale = [1, 1], $fn = 0, $fa = 12, $fs = 2) {",
        "linear_extrude(height = 10, $fn = 0, $fa = 12, $fs = 2) {",
    ),
    (
        "linear_extrude(height = 10, center = true, convexity = 1, twist = -45, slices = 10, scale = [2, 2]) {",
        "linear_extrude(height = 10, center = true, twist = -45, slices = 10, scale = 2, $fn = 0, $fa = 12, $fs = 2) {",
    ),
    (
        "linear_extrude(height = 10, center = false, convexity = 1, twist = 30, scale = [1, 1], $fn = 0, $fa = 12, $fs = 2) {",
        "linear_extrude(height = 10, twist = 30, $fn = 0, $fa = 12, $fs = 2) {",
    ),
    (
        "linear_extrude(height = 10, center = false, convexity = 1, slices = 3, scale = [1, 1]) {",
        "linear_extrude(height = 10, slices = 3, $fn = 0, $fa = 12, $fs = 2) {",
    ),
    (
        "linear_extrude(height = 10, center = false, convexity = 4, scale = [2, 0.5], $fn = 0, $fa = 12, $fs = 2) {",
        "linear_extrude(height = 10, scale = [2, 0.5], $fn = 0, $fa = 12, $fs = 2, convexity = 4) {",
    ),
    (
        "linear_extrude(height = 0.123457, center = false, convexity = 1, scale = [3, 3], $fn = 0, $fa = 12, $fs = 2) {",
        "linear_extrude(height = 0.123457, scale = 3, $fn = 0, $fa = 12, $fs = 2) {",
    ),
    (
        "rotate_extrude(angle = 360, convexity = 2, $fn = 0, $fa = 12, $fs = 2) {",
        "rotate_extrude(angle = 360, start = 180, convexity = 2, $fn = 0, $fa = 12, $fs = 2) {",
    ),
    (
        "rotate_extrude(angle = 90, convexity = 5, $fn = 0, $fa = 12, $fs = 2) {",
        "rotate_extrude(angle = 90, start = 0, convexity = 5, $fn = 0, $fa = 12, $fs = 2) {",
    ),
];

fn compare(got: &str, want: &str) {
    for (i, (g, w)) in got.lines().zip(want.lines()).enumerate() {
        assert_eq!(g, w, "line {}", i + 1);
    }
    assert_eq!(got, want);
}

#[test]
fn matches_openscad_2021() {
    compare(
        &write_csg(&golden_tree(), CsgDialect::OpenScad2021),
        OPENSCAD_2021,
    );
}

#[test]
fn matches_head_formats() {
    let mut want = String::new();
    for line in OPENSCAD_2021.split_inclusive('\n') {
        let bare = line.trim_end_matches('\n');
        match HEAD_CHANGES.iter().find(|(old, _)| *old == bare) {
            Some((_, new)) => {
                want.push_str(new);
                want.push('\n');
            }
            None => want.push_str(line),
        }
    }
    compare(&write_csg(&golden_tree(), CsgDialect::Current), &want);
}

#[test]
fn empty_model_and_attributes() {
    assert_eq!(write_csg(&Tree::default(), CsgDialect::Current), "\n");
    assert_eq!(write_csg(&Tree::default(), CsgDialect::OpenScad2021), "\n");
    // `$` attributes are not printed.
    let mut c = with(
        NodeKind::Transform(translate([1.0, 2.0, 3.0])),
        vec![unit_cube()],
    );
    c.attrs = vec![("$foo".into(), crate::csg::AttrValue::Number(1.0))];
    assert_eq!(
        write_csg(&Tree::new(vec![c]), CsgDialect::Current),
        "multmatrix([[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]) {\n\tcube(size = [1, 1, 1], center = false);\n}\n\n"
    );
    assert_eq!(
        node_to_string(&sphere(2.0), CsgDialect::Current),
        "sphere($fn = 0, $fa = 12, $fs = 2, r = 2)"
    );
}

#[test]
fn deep_trees_do_not_overflow() {
    let mut node = unit_cube();
    for _ in 0..2_000 {
        node = with(NodeKind::Group, vec![node]);
    }
    let tree = Tree::new(vec![node]);
    let text = write_csg(&tree, CsgDialect::Current);
    assert_eq!(text.lines().count(), 2 * 2_000 + 1 + 1);
    // Dropping a deep tree recurses; leak it instead.
    std::mem::forget(tree);
}
