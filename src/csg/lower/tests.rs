//! Tests of lowering on hand-built trees.

use super::*;
use crate::csg::{Facets, IDENTITY, LinearExtrude, NodeModifiers, RotateExtrude};
use crate::span::FileId;

const EPS: f64 = 1e-12;

fn sp(start: usize) -> Span {
    Span::new(FileId(0), start, start + 1)
}

fn cube(size: [f64; 3], center: bool) -> Node {
    Node::new(NodeKind::Cube { size, center }, sp(1))
}

fn sphere(r: f64) -> Node {
    Node::new(
        NodeKind::Sphere {
            r,
            facets: Facets::default(),
        },
        sp(2),
    )
}

fn cylinder(h: f64, r1: f64, r2: f64, center: bool) -> Node {
    Node::new(
        NodeKind::Cylinder {
            h,
            r1,
            r2,
            center,
            facets: Facets::default(),
        },
        sp(3),
    )
}

fn square(size: [f64; 2], center: bool) -> Node {
    Node::new(NodeKind::Square { size, center }, sp(4))
}

fn circle(r: f64) -> Node {
    Node::new(
        NodeKind::Circle {
            r,
            facets: Facets::default(),
        },
        sp(5),
    )
}

fn op(kind: NodeKind, children: Vec<Node>) -> Node {
    Node::new(kind, sp(6)).with_children(children)
}

fn group(children: Vec<Node>) -> Node {
    op(NodeKind::Group, children)
}

fn xf(m: Matrix4, children: Vec<Node>) -> Node {
    Node::new(NodeKind::Transform(m), sp(7)).with_children(children)
}

fn translate(v: [f64; 3]) -> Matrix4 {
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][3] = v[i];
    }
    m
}

fn scale(v: [f64; 3]) -> Matrix4 {
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][i] = v[i];
    }
    m
}

fn rot_z(deg: f64) -> Matrix4 {
    let (s, c) = bounds::sin_cos_degrees(deg);
    [
        [c, -s, 0.0, 0.0],
        [s, c, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn rot_x(deg: f64) -> Matrix4 {
    let (s, c) = bounds::sin_cos_degrees(deg);
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, c, -s, 0.0],
        [0.0, s, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn low(roots: Vec<Node>) -> LoweredTree {
    lower(&Tree::new(roots)).expect("lowers")
}

fn err(roots: Vec<Node>) -> LowerError {
    lower(&Tree::new(roots)).expect_err("should fail")
}

fn root_bbox(t: &LoweredTree) -> Aabb3 {
    t.bbox().expect("solid")
}

fn near3(a: DVec3, b: [f64; 3]) -> bool {
    (a - DVec3::from(b)).abs().max_element() < EPS
}

fn assert_box(b: Aabb3, min: [f64; 3], max: [f64; 3]) {
    assert!(
        near3(b.min, min) && near3(b.max, max),
        "box {b:?} != {min:?}..{max:?}"
    );
}

#[test]
fn bounds_of_transformed_primitives() {
    // Ellipsoid: scale (1,2,3), then 90° about z, then a translation.
    let t = low(vec![xf(
        translate([10.0, 0.0, 0.0]),
        vec![xf(
            rot_z(90.0),
            vec![xf(scale([1.0, 2.0, 3.0]), vec![sphere(1.0)])],
        )],
    )]);
    assert_box(root_bbox(&t), [8.0, -1.0, -3.0], [12.0, 1.0, 3.0]);

    // A unit cube rotated 45° about z.
    let t = low(vec![xf(rot_z(45.0), vec![cube([1.0; 3], false)])]);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert_box(root_bbox(&t), [-h, 0.0, 0.0], [h, 2.0 * h, 1.0]);

    // A centred cylinder tipped 90° about x lies along y.
    let t = low(vec![xf(rot_x(90.0), vec![cylinder(4.0, 1.0, 1.0, true)])]);
    assert_box(root_bbox(&t), [-1.0, -2.0, -1.0], [1.0, 2.0, 1.0]);

    // A cone tipped 45° about x: the rim circle and the apex.
    let t = low(vec![xf(rot_x(45.0), vec![cylinder(2.0, 1.0, 0.0, false)])]);
    let b = root_bbox(&t);
    assert!(
        (b.max.z - 2.0 * h).abs() < EPS && (b.min.z + h).abs() < EPS,
        "{b:?}"
    );
    assert!(
        (b.min.y + 2.0 * h).abs() < EPS && (b.max.y - h).abs() < EPS,
        "{b:?}"
    );

    // Leaf transforms: a non-centred cube is a centred box shifted by half its size.
    let t = low(vec![cube([2.0, 4.0, 6.0], false)]);
    let leaf = &t.leaves[0];
    assert_eq!(
        leaf.primitive,
        Primitive::Box {
            size: DVec3::new(2.0, 4.0, 6.0)
        }
    );
    assert!(near3(leaf.world_from_local.translation, [1.0, 2.0, 3.0]));
    assert!(near3(leaf.local_from_world.translation, [-1.0, -2.0, -3.0]));
}

#[test]
fn unions_and_intersections_flatten() {
    let c = |x: f64| xf(translate([x, 0.0, 0.0]), vec![cube([1.0; 3], false)]);
    let t = low(vec![
        op(NodeKind::Union, vec![c(0.0), c(1.0)]),
        group(vec![
            c(2.0),
            op(NodeKind::Render { convexity: 1.0 }, vec![c(3.0)]),
        ]),
        op(NodeKind::Color([1.0, 0.0, 0.0, 1.0]), vec![c(4.0)]),
    ]);
    assert_eq!(t.leaves.len(), 5);
    assert_eq!(t.nodes.len(), 6, "one union and five leaves");
    let root = t.solid_root().unwrap();
    assert_eq!(t.children(root).len(), 5);
    assert_eq!(root, NodeId(5), "children before parents, root last");
    assert_box(root_bbox(&t), [0.0; 3], [5.0, 1.0, 1.0]);

    let s = |x: f64| xf(translate([x, 0.0, 0.0]), vec![sphere(1.0)]);
    let t = low(vec![op(
        NodeKind::Intersection,
        vec![
            s(0.0),
            op(
                NodeKind::Intersection,
                vec![
                    s(0.5),
                    group(vec![op(NodeKind::Intersection, vec![s(1.0), s(0.25)])]),
                ],
            ),
        ],
    )]);
    assert_eq!(t.nodes.len(), 5);
    assert!(
        matches!(&t.node(t.solid_root().unwrap()).kind, LKind::Intersection(c) if c.len() == 4)
    );
    assert_box(root_bbox(&t), [0.0, -1.0, -1.0], [1.0, 1.0, 1.0]);

    // Single children collapse all the way down.
    let t = low(vec![group(vec![op(
        NodeKind::Union,
        vec![op(NodeKind::Intersection, vec![sphere(1.0)])],
    )])]);
    assert_eq!(t.nodes.len(), 1);
    assert!(matches!(
        t.node(t.solid_root().unwrap()).kind,
        LKind::Leaf(_)
    ));
}

#[test]
fn differences_flatten_and_prune() {
    let s = |x: f64| xf(translate([x, 0.0, 0.0]), vec![sphere(1.0)]);
    // (A - B) - (C ∪ D) becomes A - B - C - D; E far away is dropped.
    let t = low(vec![op(
        NodeKind::Difference,
        vec![
            op(NodeKind::Difference, vec![cube([4.0; 3], true), s(1.0)]),
            op(NodeKind::Union, vec![s(-1.0), s(0.0)]),
            s(100.0),
        ],
    )]);
    let root = t.solid_root().unwrap();
    assert!(matches!(&t.node(root).kind, LKind::Difference(c) if c.len() == 4));
    assert_box(root_bbox(&t), [-2.0; 3], [2.0; 3]);
    assert_eq!(
        t.leaves.len(),
        4,
        "the dropped sphere is gone after compaction"
    );

    // Touching boxes do not overlap: the subtrahend goes.
    let t = low(vec![op(
        NodeKind::Difference,
        vec![
            cube([1.0; 3], false),
            xf(translate([1.0, 0.0, 0.0]), vec![cube([1.0; 3], false)]),
        ],
    )]);
    assert_eq!(t.nodes.len(), 1);
}

#[test]
fn empty_subtrees() {
    // Zero sizes and empty groups vanish; empty models are empty.
    for n in [
        cube([1.0, 0.0, 1.0], false),
        sphere(0.0),
        cylinder(0.0, 1.0, 1.0, false),
        cylinder(1.0, 0.0, 0.0, false),
        group(vec![]),
    ] {
        let t = low(vec![n]);
        assert!(t.is_empty());
        assert_eq!(t.dimension(), 3);
    }
    assert!(low(vec![]).is_empty());
    // A cone (one radius 0) is not empty.
    assert!(!low(vec![cylinder(1.0, 0.0, 1.0, false)]).is_empty());
    // union: empty children are ignored.
    let t = low(vec![op(NodeKind::Union, vec![sphere(0.0), sphere(1.0)])]);
    assert_eq!(t.nodes.len(), 1);
    // intersection: an empty child empties it.
    assert!(
        low(vec![op(
            NodeKind::Intersection,
            vec![sphere(1.0), group(vec![])]
        )])
        .is_empty()
    );
    // intersection of disjoint (or only touching) boxes is empty.
    let far = xf(translate([2.0, 0.0, 0.0]), vec![sphere(1.0)]);
    assert!(low(vec![op(NodeKind::Intersection, vec![sphere(1.0), far])]).is_empty());
    // difference: an empty first child empties it; empty subtrahends are ignored.
    assert!(
        low(vec![op(
            NodeKind::Difference,
            vec![group(vec![]), sphere(1.0)]
        )])
        .is_empty()
    );
    let t = low(vec![op(
        NodeKind::Difference,
        vec![sphere(1.0), cube([0.0; 3], false)],
    )]);
    assert!(matches!(
        t.node(t.solid_root().unwrap()).kind,
        LKind::Leaf(_)
    ));
    // An empty polyhedron and an extrusion of nothing.
    let poly = Node::new(
        NodeKind::Polyhedron {
            points: vec![],
            faces: vec![],
            convexity: 1.0,
        },
        sp(9),
    );
    assert!(low(vec![poly]).is_empty());
    assert!(low(vec![linear(10.0, 0.0, false, vec![])]).is_empty());
    assert!(
        low(vec![linear(
            10.0,
            0.0,
            false,
            vec![square([0.0, 1.0], false)]
        )])
        .is_empty()
    );
}

#[test]
fn background_is_dropped_not_empty() {
    let mut bg = cube([1.0; 3], false);
    bg.modifiers = NodeModifiers {
        highlight: false,
        background: true,
    };
    // In a union it is simply gone.
    let t = low(vec![op(NodeKind::Union, vec![bg.clone(), sphere(1.0)])]);
    assert_eq!(t.leaves.len(), 1);
    assert_eq!(t.leaves[0].primitive, Primitive::Sphere { r: 1.0 });
    // In an intersection it does not count (an empty child would empty it).
    let t = low(vec![op(
        NodeKind::Intersection,
        vec![bg.clone(), sphere(1.0)],
    )]);
    assert_eq!(t.leaves.len(), 1);
    // As the first child of a difference, the next child is the first.
    let t = low(vec![op(
        NodeKind::Difference,
        vec![bg.clone(), sphere(2.0), sphere(1.0)],
    )]);
    assert!(matches!(&t.node(t.solid_root().unwrap()).kind, LKind::Difference(c) if c.len() == 2));
    assert_eq!(t.leaves[0].primitive, Primitive::Sphere { r: 2.0 });
    // Alone it leaves an empty model; a bad transform inside it is not an error.
    assert!(low(vec![bg.clone()]).is_empty());
    let mut hidden = xf(scale([0.0; 3]), vec![sphere(1.0)]);
    hidden.modifiers.background = true;
    assert!(low(vec![hidden]).is_empty());
    // `#` is kept and marks the leaves.
    let mut hl = group(vec![sphere(1.0)]);
    hl.modifiers.highlight = true;
    let t = low(vec![hl, cube([1.0; 3], false)]);
    assert!(t.leaves[0].highlight && !t.leaves[1].highlight);
}

#[test]
fn singular_transforms() {
    let e = err(vec![group(vec![xf(
        scale([1.0, 0.0, 1.0]),
        vec![cube([1.0; 3], false)],
    )])]);
    assert_eq!(e.span, sp(7));
    assert!(e.message.contains("singular"), "{e}");
    // Around nothing, it is harmless.
    assert!(low(vec![xf(scale([0.0; 3]), vec![group(vec![])])]).is_empty());
    // Non-finite entries.
    let e = err(vec![xf(translate([f64::NAN, 0.0, 0.0]), vec![sphere(1.0)])]);
    assert!(e.message.contains("non-finite"), "{e}");
    // Thin but valid.
    assert!(!low(vec![xf(scale([1.0, 1.0, 1e-6]), vec![sphere(1.0)])]).is_empty());
    // A 3D scale of z by 0 keeps 2D shapes (their 2D part is regular).
    assert_eq!(
        low(vec![xf(
            scale([1.0, 1.0, 0.0]),
            vec![square([1.0, 1.0], false)]
        )])
        .dimension(),
        2
    );
    // A rotation that flattens a 2D shape is singular for it.
    let e = err(vec![xf(rot_x(90.0), vec![circle(1.0)])]);
    assert!(e.message.contains("2D transform is singular"), "{e}");
}

#[test]
fn bad_parameters() {
    for (n, what) in [
        (sphere(-1.0), "negative"),
        (cube([1.0, -1.0, 1.0], false), "negative"),
        (cylinder(-1.0, 1.0, 1.0, false), "negative"),
        (cylinder(1.0, 1.0, -1.0, false), "negative"),
        (circle(-1.0), "negative"),
        (sphere(f64::INFINITY), "not finite"),
        (cube([f64::NAN, 1.0, 1.0], false), "not finite"),
    ] {
        let e = err(vec![n]);
        assert!(e.message.contains(what), "{e}");
    }
    let bad_face = Node::new(
        NodeKind::Polyhedron {
            points: vec![[0.0; 3]; 3],
            faces: vec![vec![0, 1, 5]],
            convexity: 1.0,
        },
        sp(9),
    );
    assert!(err(vec![bad_face]).message.contains("refers to point 5"));
}

#[test]
fn two_and_three_dimensions() {
    // A 2D top level lowers to its profile.
    let t = low(vec![xf(
        translate([1.0, 2.0, 3.0]),
        vec![square([2.0, 2.0], true), circle(1.0)],
    )]);
    assert_eq!(t.dimension(), 2);
    let root = t.profile_root().unwrap();
    assert!(matches!(&t.profile(root).kind, PKind::Union(c) if c.len() == 2));
    let b = t.profile(root).bbox;
    assert_eq!((b.min, b.max), (DVec2::new(0.0, 1.0), DVec2::new(2.0, 3.0)));
    assert!(t.nodes.is_empty() && t.bbox().is_none());
    // Mixing is an error pointing at the odd one out.
    let mut sq = square([1.0, 1.0], false);
    sq.span = sp(40);
    let e = err(vec![op(NodeKind::Union, vec![sphere(1.0), sq.clone()])]);
    assert_eq!(e.span, sp(40));
    assert!(e.message.contains("2D object is mixed with 3D"), "{e}");
    assert!(err(vec![sphere(1.0), sq]).message.contains("top level"));
    // 3D objects under an extrusion are errors.
    let e = err(vec![linear(
        1.0,
        0.0,
        false,
        vec![group(vec![sphere(1.0)])],
    )]);
    assert!(
        e.message
            .contains("sphere is a 3D object inside linear_extrude"),
        "{e}"
    );
    let e = err(vec![linear(
        1.0,
        0.0,
        false,
        vec![linear(1.0, 0.0, false, vec![circle(1.0)])],
    )]);
    assert!(e.message.contains("inside linear_extrude"), "{e}");
}

fn linear(height: f64, twist: f64, center: bool, children: Vec<Node>) -> Node {
    let le = LinearExtrude {
        height,
        center,
        twist,
        slices: None,
        scale: [2.0, 1.0],
        convexity: 1.0,
        facets: Facets::default(),
    };
    op(NodeKind::LinearExtrude(le), children)
}

fn rotate_extrude(angle: f64, start: f64, children: Vec<Node>) -> Node {
    let re = RotateExtrude {
        angle,
        start,
        convexity: 2.0,
        facets: Facets::default(),
    };
    op(NodeKind::RotateExtrude(re), children)
}

#[test]
fn extrusions() {
    // A centred linear extrusion of a translated square, scaled 2× in x at the top.
    let t = low(vec![linear(
        10.0,
        0.0,
        true,
        vec![xf(
            translate([1.0, 0.0, 0.0]),
            vec![square([1.0, 1.0], false)],
        )],
    )]);
    let leaf = &t.leaves[0];
    let Primitive::LinearExtrude {
        height,
        scale,
        profile,
        ..
    } = &leaf.primitive
    else {
        panic!()
    };
    assert_eq!((*height, *scale), (10.0, DVec2::new(2.0, 1.0)));
    assert!(near3(leaf.world_from_local.translation, [0.0, 0.0, -5.0]));
    let pb = t.profile(*profile).bbox;
    assert_eq!(
        (pb.min, pb.max),
        (DVec2::new(1.0, 0.0), DVec2::new(2.0, 1.0))
    );
    assert_box(leaf.bbox, [1.0, 0.0, -5.0], [4.0, 1.0, 5.0]);
    // With twist, a bounding frustum around the axis.
    let t = low(vec![linear(
        10.0,
        90.0,
        false,
        vec![square([2.0, 2.0], true)],
    )]);
    let r = 2f64.sqrt();
    assert_box(
        t.leaves[0].bbox,
        [-2.0 * r, -2.0 * r, 0.0],
        [2.0 * r, 2.0 * r, 10.0],
    );

    // A torus: full revolution of a circle at x = 2.
    let torus = rotate_extrude(
        360.0,
        180.0,
        vec![xf(translate([2.0, 0.0, 0.0]), vec![circle(1.0)])],
    );
    let t = low(vec![torus]);
    assert_box(t.leaves[0].bbox, [-3.0, -3.0, -1.0], [3.0, 3.0, 1.0]);
    assert_eq!(
        t.leaves[0].world_from_local,
        DAffine3::IDENTITY,
        "a full revolution ignores start"
    );
    // A quarter sweep from 0°.
    let t = low(vec![rotate_extrude(
        90.0,
        0.0,
        vec![xf(translate([2.0, 0.0, 0.0]), vec![circle(1.0)])],
    )]);
    assert_box(t.leaves[0].bbox, [0.0, 0.0, -1.0], [3.0, 3.0, 1.0]);
    // Negative angle: the sweep −90..0 is a quarter turn starting at −90°.
    let t = low(vec![rotate_extrude(
        -90.0,
        0.0,
        vec![xf(translate([2.0, 0.0, 0.0]), vec![circle(1.0)])],
    )]);
    assert!(
        matches!(t.leaves[0].primitive, Primitive::RotateExtrude { angle, .. } if angle == 90.0)
    );
    assert_box(t.leaves[0].bbox, [0.0, -3.0, -1.0], [3.0, 0.0, 1.0]);
    // A profile at x ≤ 0 is mirrored, and the sweep turned by 180°.
    let t = low(vec![rotate_extrude(
        90.0,
        0.0,
        vec![xf(
            translate([-3.0, 0.0, 0.0]),
            vec![square([1.0, 1.0], false)],
        )],
    )]);
    let Primitive::RotateExtrude { profile, .. } = t.leaves[0].primitive else {
        panic!()
    };
    let pb = t.profile(profile).bbox;
    assert_eq!(
        (pb.min, pb.max),
        (DVec2::new(2.0, 0.0), DVec2::new(3.0, 1.0))
    );
    assert_box(t.leaves[0].bbox, [-3.0, -3.0, 0.0], [0.0, 0.0, 1.0]);
    // Straddling the axis is an error.
    let e = err(vec![rotate_extrude(
        360.0,
        180.0,
        vec![square([2.0, 2.0], true)],
    )]);
    assert!(e.message.contains("both sides"), "{e}");
}

#[test]
fn mirror_colour_attributes() {
    let mirror = [
        [-1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let red = NodeKind::Color([1.0, 0.0, 0.0, 1.0]);
    let blue = NodeKind::Color([0.0, 0.0, 1.0, 0.5]);
    let none = NodeKind::Color([-1.0, -1.0, -1.0, 1.0]);
    let mut inner = sphere(1.0);
    inner.attrs = vec![("$material".into(), AttrValue::Str("glass".into()))];
    let mut outer = op(
        none,
        vec![op(
            red,
            vec![op(
                blue,
                vec![xf(mirror, vec![inner, cube([1.0; 3], false)])],
            )],
        )],
    );
    outer.attrs = vec![
        ("$material".into(), AttrValue::Str("wood".into())),
        ("$ior".into(), AttrValue::Number(1.5)),
    ];
    let t = low(vec![outer, sphere(3.0)]);
    let [a, b, c] = &t.leaves[..] else { panic!() };
    assert!(a.mirrored && b.mirrored && !c.mirrored);
    assert_eq!(
        a.color,
        Some([1.0, 0.0, 0.0, 1.0]),
        "the outermost valid colour wins"
    );
    assert_eq!(c.color, None);
    assert_eq!(
        a.attr("$material"),
        Some(&AttrValue::Str("glass".into())),
        "the innermost attribute wins"
    );
    assert_eq!(b.attr("$material"), Some(&AttrValue::Str("wood".into())));
    assert_eq!(a.attr("$ior"), Some(&AttrValue::Number(1.5)));
    assert!(c.attrs.is_empty());
    // The normal matrix keeps normals outward under the mirror.
    let n = a.normal_matrix() * DVec3::X;
    assert!(near3(n, [-1.0, 0.0, 0.0]));
}

#[test]
fn polyhedron_faces_are_rewound() {
    let points = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [9.0, 9.0, 9.0],
    ];
    let faces = vec![
        vec![0, 1, 2],
        vec![0, 3, 1],
        vec![0, 2, 3],
        vec![1, 3, 2],
        vec![4, 4],
    ];
    let t = low(vec![Node::new(
        NodeKind::Polyhedron {
            points,
            faces,
            convexity: 1.0,
        },
        sp(9),
    )]);
    let Primitive::Polyhedron { faces, .. } = &t.leaves[0].primitive else {
        panic!()
    };
    assert_eq!(
        faces,
        &vec![vec![2, 1, 0], vec![1, 3, 0], vec![3, 2, 0], vec![2, 3, 1]]
    );
    assert_box(t.leaves[0].bbox, [0.0; 3], [1.0; 3]);
}

#[test]
fn deep_trees_do_not_overflow() {
    let mut n = sphere(1.0);
    for i in 0..50_000 {
        n = if i % 2 == 0 {
            group(vec![n])
        } else {
            xf(translate([1.0, 0.0, 0.0]), vec![n])
        };
    }
    let tree = Tree::new(vec![n]);
    let t = lower(&tree).unwrap();
    assert_eq!(t.nodes.len(), 1);
    assert!(near3(
        t.leaves[0].world_from_local.translation,
        [25_000.0, 0.0, 0.0]
    ));
    // Dropping a 50,000-deep tree recurses; leak it instead.
    std::mem::forget(tree);
}

#[test]
fn long_union_chains_flatten_in_linear_memory() {
    // union { s0, union { s1, union { s2, ... } } }, as a recursive module builds it.
    let s = |x: f64| xf(translate([x, 0.0, 0.0]), vec![sphere(1.0)]);
    let mut n = s(0.0);
    for i in 1..10_000 {
        n = op(NodeKind::Union, vec![s(i as f64), n]);
    }
    let tree = Tree::new(vec![n]);
    let t = lower(&tree).unwrap();
    assert_eq!(t.leaves.len(), 10_000);
    assert_eq!(t.nodes.len(), 10_001);
    assert_eq!(t.children(t.solid_root().unwrap()).len(), 10_000);
    assert_eq!(
        t.leaves[0].world_from_local.translation.x, 9_999.0,
        "source order is kept"
    );
    std::mem::forget(tree);
}
