//! Shared helpers of the mesh tests: load a model, mesh it, check closedness by counting
//! directed edges (each undirected edge must appear exactly once in each direction).
#![allow(dead_code)]

use csgkit::csg::LoweredTree;
use csgkit::mesh::{IndexedMesh, MeshOptions, MeshOutput, mesh_solid};
use std::collections::HashMap;
use std::path::Path;

pub fn lowered(text: &str) -> LoweredTree {
    let model = csgkit::lang::load_source(Path::new("t.scad"), text.into(), &Default::default());
    assert!(!model.failed, "model failed: {:?}", model.messages);
    csgkit::csg::lower(&model.tree).expect("lowers")
}

pub fn lowered_file(path: &str) -> LoweredTree {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let model = csgkit::lang::load_file(&p, &Default::default()).expect("loads");
    assert!(!model.failed, "model failed: {:?}", model.messages);
    csgkit::csg::lower(&model.tree).expect("lowers")
}

pub fn mesh(text: &str, tolerance: f64) -> MeshOutput {
    let tree = lowered(text);
    mesh_solid(
        &tree,
        &MeshOptions {
            tolerance: Some(tolerance),
            ..MeshOptions::default()
        },
    )
    .expect("meshes")
}

/// Problems found by counting edges: (open or over-used undirected edges, edges used twice
/// in the same direction, zero-area triangles).
pub fn edge_problems(mesh: &IndexedMesh) -> (usize, usize, usize) {
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    let mut degenerate = 0;
    for t in &mesh.triangles {
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
        let [a, b, c] = t.map(|i| glam::DVec3::from_array(mesh.positions[i as usize]));
        if (b - a).cross(c - a).length() == 0.0 {
            degenerate += 1;
        }
    }
    let mut open = 0;
    let mut same_direction = 0;
    for (&(a, b), &n) in &directed {
        if n > 1 {
            same_direction += 1;
        }
        if directed.get(&(b, a)).copied().unwrap_or(0) != n {
            open += 1;
        }
    }
    (open, same_direction, degenerate)
}

/// Connected components of triangles sharing vertices.
pub fn shells(mesh: &IndexedMesh) -> usize {
    let n = mesh.positions.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for t in &mesh.triangles {
        let a = find(&mut parent, t[0] as usize);
        for &v in &t[1..] {
            let b = find(&mut parent, v as usize);
            parent[b] = a;
        }
    }
    let mut roots: Vec<usize> = mesh
        .triangles
        .iter()
        .map(|t| find(&mut parent, t[0] as usize))
        .collect();
    roots.sort_unstable();
    roots.dedup();
    roots.len()
}
