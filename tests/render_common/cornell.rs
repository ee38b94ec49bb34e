//! The Cornell box of `fixtures/cornell/scene.json` as a csgkit scene: every triangle of
//! every quad (triangulated as the fixture says) becomes a thin prism behind its front
//! side, so the visible surfaces are exactly the published quads.

use csgkit::csg::lowered::LoweredTree;
use csgkit::scene::{Camera, Emission, Light, LightShape, Material, Scene};
use glam::DVec3;

/// Thickness of the prisms behind the quads, mm.
const THICKNESS: f64 = 2.0;

fn v3(j: &serde_json::Value) -> DVec3 {
    DVec3::new(
        j[0].as_f64().unwrap(),
        j[1].as_f64().unwrap(),
        j[2].as_f64().unwrap(),
    )
}

/// OpenSCAD source for a prism behind triangle `t` (front = side of (t1−t0)×(t2−t0)).
fn prism(t: [DVec3; 3]) -> String {
    let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
    let pts: Vec<DVec3> = t.iter().copied().chain(t.iter().map(|p| *p - n * THICKNESS)).collect();
    let centroid = pts.iter().copied().sum::<DVec3>() / 6.0;
    let mut faces: Vec<Vec<usize>> = vec![
        vec![0, 1, 2],
        vec![3, 4, 5],
        vec![0, 1, 4, 3],
        vec![1, 2, 5, 4],
        vec![2, 0, 3, 5],
    ];
    for f in &mut faces {
        // OpenSCAD wants faces clockwise seen from outside: the right-hand normal inward.
        let mut newell = DVec3::ZERO;
        for i in 0..f.len() {
            let (a, b) = (pts[f[i]], pts[f[(i + 1) % f.len()]]);
            newell += a.cross(b);
        }
        let c = f.iter().map(|&i| pts[i]).sum::<DVec3>() / f.len() as f64;
        if newell.dot(c - centroid) > 0.0 {
            f.reverse();
        }
    }
    let p: Vec<String> = pts.iter().map(|p| format!("[{},{},{}]", p.x, p.y, p.z)).collect();
    let f: Vec<String> = faces
        .iter()
        .map(|f| format!("[{}]", f.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(",")))
        .collect();
    format!("polyhedron(points=[{}], faces=[{}]);\n", p.join(","), f.join(","))
}

/// The tree, the scene, and the fixture's JSON.
pub fn cornell(width: u32, height: u32) -> (LoweredTree, Scene) {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/fixtures/cornell/scene.json"))
        .expect("fixtures/cornell/scene.json (merge main)");
    let j: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut src = String::new();
    let mut materials = Vec::new();
    for s in j["surfaces"].as_array().unwrap() {
        let albedo = v3(&j["materials"][s["material"].as_str().unwrap()]["albedo"]);
        for q in s["quads"].as_array().unwrap() {
            let q: Vec<DVec3> = q.as_array().unwrap().iter().map(v3).collect();
            for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                src.push_str(&prism(t));
                materials.push(Material::Diffuse { albedo });
            }
        }
    }
    let tree = super::lowered(&src);
    assert_eq!(tree.leaves.len(), materials.len());
    let l = &j["light"];
    let light = Light {
        shape: LightShape::Rectangle {
            corner: v3(&l["corner"]),
            edge_u: v3(&l["u"]),
            edge_v: v3(&l["v"]),
            two_sided: false,
        },
        color: v3(&l["radiance"]),
        emission: Emission::Radiance(1.0),
    };
    let c = &j["camera"];
    let camera = Camera {
        eye: v3(&c["eye"]),
        center: v3(&c["target"]),
        up: v3(&c["up"]),
        // Square image: vertical = horizontal field of view.
        fov: c["fov_vertical_deg"].as_f64().unwrap(),
        aperture: 0.0,
        focus_distance: None,
    };
    assert_eq!(width, height, "the fixture's field of view is for a square image");
    (
        tree,
        Scene {
            materials,
            lights: vec![light],
            camera: Some(camera),
            default_lights: false,
        },
    )
}
