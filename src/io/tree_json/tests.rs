//! The JSON is read back with serde_json and checked field by field.

use serde_json::Value;

use super::*;
use crate::csg::{Facets, IDENTITY, LinearExtrude, Matrix4, Node, NodeKind, Tree, lower};
use crate::span::FileId;

fn sp(start: usize) -> Span {
    Span::new(FileId(0), start, start + 3)
}

fn xf(m: Matrix4, children: Vec<Node>) -> Node {
    Node::new(NodeKind::Transform(m), sp(20)).with_children(children)
}

fn json_of(roots: Vec<Node>) -> Value {
    let tree = lower(&Tree::new(roots)).expect("lowers");
    let text = write_json(&tree);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(floats).collect()
}

#[test]
fn solid_tree_round_trips() {
    let mut m = IDENTITY;
    m[0] = [2.0, 0.0, 0.0, 1.0];
    m[1] = [0.0, 2.0, 0.0, 2.0];
    m[2] = [0.0, 0.0, 2.0, 3.0];
    let sphere = Node::new(
        NodeKind::Sphere {
            r: 1.0,
            facets: Facets::default(),
        },
        sp(0),
    );
    let mut coloured = Node::new(NodeKind::Color([1.0, 0.5, 0.0, 1.0]), sp(10))
        .with_children(vec![xf(m, vec![sphere])]);
    coloured.attrs = vec![
        ("$material".into(), AttrValue::Str("glass".into())),
        ("$ior".into(), AttrValue::Number(1.5)),
        (
            "$odd".into(),
            AttrValue::List(vec![
                AttrValue::Number(f64::INFINITY),
                AttrValue::Undef,
                AttrValue::Bool(true),
            ]),
        ),
    ];
    let cube = Node::new(
        NodeKind::Cube {
            size: [2.0, 2.0, 2.0],
            center: false,
        },
        sp(30),
    );
    let poly = Node::new(
        NodeKind::Polyhedron {
            points: vec![
                [0.0, 0.0, 0.0],
                [2.0, 0.0, 0.0],
                [0.0, 2.0, 0.0],
                [0.0, 0.0, 2.0],
            ],
            faces: vec![vec![0, 1, 2], vec![0, 3, 1], vec![0, 2, 3], vec![1, 3, 2]],
            convexity: 1.0,
        },
        sp(40),
    );
    let diff = Node::new(NodeKind::Difference, sp(50)).with_children(vec![coloured, cube, poly]);
    let j = json_of(vec![diff]);

    assert_eq!(j["format"], "csgkit-tree");
    assert_eq!(j["version"], 1);
    assert_eq!(j["dimension"], 3);
    assert_eq!(j["leaf_count"], 3);
    let root = &j["root"];
    assert_eq!(root["op"], "difference");
    assert_eq!(
        root["span"],
        serde_json::json!({"file": 0, "start": 50, "end": 53})
    );
    assert_eq!(
        rows(&root["bbox"]),
        vec![vec![-1.0, 0.0, 1.0], vec![3.0, 4.0, 5.0]]
    );
    let kids = root["children"].as_array().unwrap();
    assert_eq!(kids.len(), 3);

    let s = &kids[0];
    assert_eq!(s["primitive"], "sphere");
    assert_eq!(s["leaf"], 0);
    assert_eq!(s["r"], 1.0);
    assert_eq!(
        rows(&s["matrix"]),
        vec![
            vec![2.0, 0.0, 0.0, 1.0],
            vec![0.0, 2.0, 0.0, 2.0],
            vec![0.0, 0.0, 2.0, 3.0],
            vec![0.0, 0.0, 0.0, 1.0]
        ]
    );
    assert_eq!(s["mirrored"], false);
    assert_eq!(floats(&s["color"]), vec![1.0, 0.5, 0.0, 1.0]);
    assert_eq!(s["attrs"]["$material"], "glass");
    assert_eq!(s["attrs"]["$ior"], 1.5);
    assert_eq!(s["attrs"]["$odd"], serde_json::json!(["inf", null, true]));
    assert_eq!(s["span"]["start"], 0);

    let c = &kids[1];
    assert_eq!(c["primitive"], "box");
    assert_eq!(floats(&c["size"]), vec![2.0, 2.0, 2.0]);
    assert_eq!(
        rows(&c["matrix"])[0],
        vec![1.0, 0.0, 0.0, 1.0],
        "a centred box shifted by half its size"
    );
    assert_eq!(c["color"], Value::Null);
    assert_eq!(c["attrs"], serde_json::json!({}));

    let p = &kids[2];
    assert_eq!(p["primitive"], "polyhedron");
    assert_eq!(p["points"].as_array().unwrap().len(), 4);
    assert_eq!(
        p["faces"][0],
        serde_json::json!([2, 1, 0]),
        "counter-clockwise from outside"
    );
}

#[test]
fn extrusion_profiles_and_2d_models() {
    let le = LinearExtrude {
        height: 5.0,
        center: true,
        twist: 0.0,
        slices: Some(4.0),
        scale: [1.0, 1.0],
        convexity: 1.0,
        facets: Facets::default(),
    };
    let circle = Node::new(
        NodeKind::Circle {
            r: 1.0,
            facets: Facets::default(),
        },
        sp(0),
    );
    let square = Node::new(
        NodeKind::Square {
            size: [1.0, 2.0],
            center: false,
        },
        sp(5),
    );
    let mut m = IDENTITY;
    m[0][3] = 3.0;
    let profile = vec![circle.clone(), xf(m, vec![square.clone()])];
    let ext = Node::new(NodeKind::LinearExtrude(le), sp(9)).with_children(profile);
    let j = json_of(vec![ext]);
    let e = &j["root"];
    assert_eq!(e["primitive"], "linear_extrude");
    assert_eq!(
        (
            e["height"].as_f64(),
            e["twist"].as_f64(),
            e["slices"].as_u64()
        ),
        (Some(5.0), Some(0.0), Some(4))
    );
    assert_eq!(rows(&e["matrix"])[2], vec![0.0, 0.0, 1.0, -2.5]);
    let prof = &e["profile"];
    assert_eq!(prof["op"], "union");
    let kids = prof["children"].as_array().unwrap();
    assert_eq!(kids[0]["primitive"], "circle");
    assert_eq!(kids[1]["primitive"], "square");
    assert_eq!(
        rows(&kids[1]["matrix"]),
        vec![
            vec![1.0, 0.0, 3.5],
            vec![0.0, 1.0, 1.0],
            vec![0.0, 0.0, 1.0]
        ]
    );
    assert_eq!(rows(&kids[1]["bbox"]), vec![vec![3.0, 0.0], vec![4.0, 2.0]]);

    // A 2D model.
    let poly = Node::new(
        NodeKind::Polygon {
            points: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            paths: None,
            convexity: 1.0,
        },
        sp(0),
    );
    let j = json_of(vec![poly]);
    assert_eq!(j["dimension"], 2);
    assert_eq!(
        j["root"]["outlines"],
        serde_json::json!([[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]])
    );

    // An empty model.
    let j = json_of(vec![]);
    assert_eq!(j["root"], Value::Null);
    assert_eq!(j["dimension"], 3);
}

#[test]
fn files_and_nesting() {
    // Alternating booleans nest; 40 levels read back with serde_json's default depth limit.
    let mut node = Node::new(
        NodeKind::Sphere {
            r: 1.0,
            facets: Facets::default(),
        },
        sp(0),
    );
    for i in 0..40 {
        let other = Node::new(
            NodeKind::Sphere {
                r: 0.5,
                facets: Facets::default(),
            },
            sp(1),
        );
        let kind = if i % 2 == 0 {
            NodeKind::Difference
        } else {
            NodeKind::Intersection
        };
        let other = if i % 2 == 0 {
            xf(IDENTITY, vec![other])
        } else {
            Node::new(
                NodeKind::Cube {
                    size: [4.0; 3],
                    center: true,
                },
                sp(2),
            )
        };
        node = Node::new(kind, sp(3)).with_children(vec![node, other]);
    }
    let tree = lower(&Tree::new(vec![node])).unwrap();
    let text = write_json_with_files(&tree, &["a \"b\".scad".to_string()]);
    let j: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(j["files"][0], "a \"b\".scad");
    let mut depth = 0;
    let mut n = &j["root"];
    while let Some(kids) = n["children"].as_array() {
        depth += 1;
        n = &kids[0];
    }
    assert_eq!(depth, 40);
    assert_eq!(n["primitive"], "sphere");
}
