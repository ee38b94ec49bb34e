//! glTF 2.0, as `.glb` (binary container) or `.gltf` (JSON with the buffer embedded as a
//! base64 data URI), written with the gltf crate's `json` part and read back with its
//! document reader.
//!
//! Written layout: one buffer holding all positions (`f32`, one shared POSITION accessor
//! with its `min`/`max`) and then all indices (`u32`); one glTF mesh per [`Part`], each with
//! one triangle primitive whose index accessor covers that part's triangles, its colour
//! (OpenSCAD's `color()`, RGBA) as the base colour of a PBR material (metallic 0,
//! roughness 1, blended when alpha < 1); one node per mesh in the default scene.
//! Positions are rounded to `f32` (an error if one does not fit). Colours are written as
//! given: glTF's base colour is linear, OpenSCAD's `color()` values are meant as sRGB, and
//! csgkit treats them as linear everywhere (the scene's decision), so they round-trip
//! exactly; a viewer shows them somewhat darker than OpenSCAD does.
//!
//! Reading accepts what other tools write: node hierarchies (transforms composed in `f64`,
//! winding flipped under a mirroring transform), triangle strips and fans, non-indexed
//! primitives, buffers in the GLB chunk, in data URIs or in files beside the `.gltf`.
//! Points and lines are skipped. Corners are welded by exact position across primitives,
//! and each primitive becomes a part with its material's base colour (no material: no
//! colour).
//!
//! Knows nothing of geometry; validation is `mesh::validate`'s.

use std::path::Path;

use base64::Engine;
use gltf::json;
use json::validation::{Checked, USize64};

use super::atomic::write_atomic;
pub use super::mesh_format::MeshIoError;
use super::mesh_format::{MeshFormat, to_f32, weld_soup};
use crate::mesh::{IndexedMesh, Part};

/// Writes `mesh` as `.glb` or `.gltf` (by extension), atomically.
pub fn write_gltf(path: &Path, mesh: &IndexedMesh) -> Result<(), MeshIoError> {
    let binary = match MeshFormat::from_path(path)? {
        MeshFormat::Glb => true,
        MeshFormat::Gltf => false,
        MeshFormat::Stl => {
            return Err(MeshIoError::unrepresentable(
                path,
                "an .stl name for a glTF file",
            ));
        }
    };
    let parts = parts_of(path, mesh)?;
    let (mut root, bin) = document(path, mesh, &parts)?;
    let bytes = if binary {
        let json_text = json::serialize::to_string(&root).map_err(|e| json_error(path, e))?;
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header {
                magic: *b"glTF",
                version: 2,
                length: 0,
            },
            json: json_text.into_bytes().into(),
            bin: Some(bin.into()),
        };
        glb.to_vec()
            .map_err(|e| MeshIoError::format(path, e.to_string()))?
    } else {
        let encoded = base64::engine::general_purpose::STANDARD.encode(&bin);
        root.buffers[0].uri = Some(format!("data:application/octet-stream;base64,{encoded}"));
        let mut text = json::serialize::to_string_pretty(&root).map_err(|e| json_error(path, e))?;
        text.push('\n');
        text.into_bytes()
    };
    write_atomic(path, &bytes).map_err(|e| MeshIoError::io(path, e))
}

fn json_error(path: &Path, e: impl std::fmt::Display) -> MeshIoError {
    MeshIoError::format(path, format!("cannot serialize glTF JSON: {e}"))
}

/// The parts of the mesh, checked to cover its triangles in order.
fn parts_of(path: &Path, mesh: &IndexedMesh) -> Result<Vec<Part>, MeshIoError> {
    if mesh.parts.is_empty() {
        return Ok(vec![Part {
            color: None,
            first_triangle: 0,
            triangle_count: mesh.triangles.len(),
        }]);
    }
    let mut next = 0;
    for (k, p) in mesh.parts.iter().enumerate() {
        if p.first_triangle != next {
            return Err(MeshIoError::unrepresentable(
                path,
                format!(
                    "part {k} starts at triangle {}, expected {next}",
                    p.first_triangle
                ),
            ));
        }
        next += p.triangle_count;
    }
    if next != mesh.triangles.len() {
        return Err(MeshIoError::unrepresentable(
            path,
            format!(
                "the parts cover {next} triangles of {}",
                mesh.triangles.len()
            ),
        ));
    }
    Ok(mesh.parts.clone())
}

/// The JSON document (buffer URI unset) and the buffer bytes.
fn document(
    path: &Path,
    mesh: &IndexedMesh,
    parts: &[Part],
) -> Result<(json::Root, Vec<u8>), MeshIoError> {
    let vertex_count = mesh.positions.len();
    let mut bin = Vec::with_capacity(12 * vertex_count + 12 * mesh.triangles.len());
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in &mesh.positions {
        for k in 0..3 {
            let x = to_f32(path, p[k])?;
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    let positions_len = bin.len();
    for (i, t) in mesh.triangles.iter().enumerate() {
        for &v in t {
            if v as usize >= vertex_count {
                return Err(MeshIoError::unrepresentable(
                    path,
                    format!("triangle {i} uses vertex {v}, but there are {vertex_count}"),
                ));
            }
            bin.extend_from_slice(&v.to_le_bytes());
        }
    }
    let mut root = json::Root::default();
    root.asset.generator = Some(format!("csgkit {}", env!("CARGO_PKG_VERSION")));
    let buffer = root.push(json::Buffer {
        byte_length: USize64::from(bin.len()),
        name: None,
        uri: None,
        extensions: None,
        extras: Default::default(),
    });
    let view = |root: &mut json::Root, offset: usize, len: usize, target| {
        root.push(json::buffer::View {
            buffer,
            byte_length: USize64::from(len),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: Some(Checked::Valid(target)),
            extensions: None,
            extras: Default::default(),
        })
    };
    let positions_view = view(
        &mut root,
        0,
        positions_len,
        json::buffer::Target::ArrayBuffer,
    );
    let indices_view = view(
        &mut root,
        positions_len,
        bin.len() - positions_len,
        json::buffer::Target::ElementArrayBuffer,
    );
    let (min, max) = if vertex_count == 0 {
        (None, None)
    } else {
        (
            Some(json::Value::from(lo.to_vec())),
            Some(json::Value::from(hi.to_vec())),
        )
    };
    let positions = root.push(accessor(
        positions_view,
        0,
        vertex_count,
        json::accessor::ComponentType::F32,
        json::accessor::Type::Vec3,
        (min, max),
    ));
    let mut nodes = Vec::new();
    for (k, part) in parts.iter().enumerate() {
        let indices = root.push(accessor(
            indices_view,
            12 * part.first_triangle,
            3 * part.triangle_count,
            json::accessor::ComponentType::U32,
            json::accessor::Type::Scalar,
            (None, None),
        ));
        let material = part.color.map(|c| root.push(material(c)));
        let primitive = json::mesh::Primitive {
            attributes: [(Checked::Valid(json::mesh::Semantic::Positions), positions)].into(),
            extensions: None,
            extras: Default::default(),
            indices: Some(indices),
            material,
            mode: Checked::Valid(json::mesh::Mode::Triangles),
            targets: None,
        };
        let mesh_index = root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(format!("part {k}")),
            primitives: vec![primitive],
            weights: None,
        });
        nodes.push(root.push(json::Node {
            mesh: Some(mesh_index),
            ..Default::default()
        }));
    }
    let scene = root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: None,
        nodes,
    });
    root.scene = Some(scene);
    Ok((root, bin))
}

fn accessor(
    view: json::Index<json::buffer::View>,
    offset: usize,
    count: usize,
    component: json::accessor::ComponentType,
    type_: json::accessor::Type,
    (min, max): (Option<json::Value>, Option<json::Value>),
) -> json::Accessor {
    json::Accessor {
        buffer_view: Some(view),
        byte_offset: Some(USize64::from(offset)),
        count: USize64::from(count),
        component_type: Checked::Valid(json::accessor::GenericComponentType(component)),
        extensions: None,
        extras: Default::default(),
        type_: Checked::Valid(type_),
        min,
        max,
        name: None,
        normalized: false,
        sparse: None,
    }
}

fn material(rgba: [f64; 4]) -> json::Material {
    let c = rgba.map(|x| x.clamp(0.0, 1.0) as f32);
    json::Material {
        alpha_mode: Checked::Valid(if c[3] < 1.0 {
            json::material::AlphaMode::Blend
        } else {
            json::material::AlphaMode::Opaque
        }),
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_factor: json::material::PbrBaseColorFactor(c),
            metallic_factor: json::material::StrengthFactor(0.0),
            roughness_factor: json::material::StrengthFactor(1.0),
            ..Default::default()
        },
        ..Default::default()
    }
}

/// Reads a `.glb` or `.gltf` file (see the module docs for what is accepted).
pub fn read_gltf(path: &Path) -> Result<IndexedMesh, MeshIoError> {
    let bytes = std::fs::read(path).map_err(|e| MeshIoError::io(path, e))?;
    let gltf = gltf::Gltf::from_slice(&bytes)
        .map_err(|e| MeshIoError::format(path, format!("not valid glTF: {e}")))?;
    let buffers = load_buffers(path, &gltf)?;
    let mut soup: Vec<[[f64; 3]; 3]> = Vec::new();
    let mut colors: Vec<(Option<[f64; 4]>, usize)> = Vec::new();
    let doc = &gltf.document;
    let mut visit = |node: gltf::Node, world: glam::DMat4| -> Result<(), MeshIoError> {
        collect_node(path, node, world, &buffers, &mut soup, &mut colors)
    };
    match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => {
            for node in scene.nodes() {
                visit(node, glam::DMat4::IDENTITY)?;
            }
        }
        None => {
            // No scene: every mesh once, untransformed, as in its own frame.
            for node in doc.nodes().filter(|n| n.mesh().is_some()) {
                visit(node, glam::DMat4::IDENTITY)?;
            }
        }
    }
    let mut mesh = weld_soup(soup.into_iter());
    let mut first = 0;
    for (color, count) in colors {
        mesh.parts.push(Part {
            color,
            first_triangle: first,
            triangle_count: count,
        });
        first += count;
    }
    if mesh.parts.iter().all(|p| p.color.is_none()) {
        mesh.parts.clear();
    }
    Ok(mesh)
}

fn load_buffers(path: &Path, gltf: &gltf::Gltf) -> Result<Vec<Vec<u8>>, MeshIoError> {
    let mut out = Vec::new();
    for b in gltf.document.buffers() {
        let data = match b.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                MeshIoError::format(
                    path,
                    format!("buffer {} refers to a missing GLB BIN chunk", b.index()),
                )
            })?,
            gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                let Some((_, payload)) = uri.split_once(";base64,") else {
                    return Err(MeshIoError::format(
                        path,
                        format!("buffer {}: only base64 data URIs are supported", b.index()),
                    ));
                };
                base64::engine::general_purpose::STANDARD
                    .decode(payload)
                    .map_err(|e| {
                        MeshIoError::format(path, format!("buffer {}: bad base64: {e}", b.index()))
                    })?
            }
            gltf::buffer::Source::Uri(uri) => {
                let file = path
                    .parent()
                    .unwrap_or(Path::new("."))
                    .join(uri.replace("%20", " "));
                std::fs::read(&file).map_err(|e| MeshIoError::io(&file, e))?
            }
        };
        if data.len() < b.length() {
            return Err(MeshIoError::format(
                path,
                format!(
                    "buffer {} has {} bytes, the file declares {}",
                    b.index(),
                    data.len(),
                    b.length()
                ),
            ));
        }
        out.push(data);
    }
    Ok(out)
}

fn collect_node(
    path: &Path,
    node: gltf::Node,
    parent: glam::DMat4,
    buffers: &[Vec<u8>],
    soup: &mut Vec<[[f64; 3]; 3]>,
    colors: &mut Vec<(Option<[f64; 4]>, usize)>,
) -> Result<(), MeshIoError> {
    let local = node.transform().matrix();
    let local = glam::DMat4::from_cols_array_2d(&local.map(|c| c.map(f64::from)));
    let world = if local == glam::DMat4::IDENTITY {
        parent
    } else {
        parent * local
    };
    if let Some(mesh) = node.mesh() {
        let mirrored = world.determinant() < 0.0;
        let place = |p: [f32; 3]| -> [f64; 3] {
            let p = p.map(f64::from);
            if world == glam::DMat4::IDENTITY {
                p
            } else {
                world
                    .transform_point3(glam::DVec3::from_array(p))
                    .to_array()
            }
        };
        for prim in mesh.primitives() {
            let here = |msg: String| {
                MeshIoError::format(
                    path,
                    format!("mesh {} primitive {}: {msg}", mesh.index(), prim.index()),
                )
            };
            let reader = prim.reader(|b| buffers.get(b.index()).map(|v| v.as_slice()));
            let Some(positions) = reader.read_positions() else {
                return Err(here("no POSITION attribute".into()));
            };
            let positions: Vec<[f64; 3]> = positions.map(place).collect();
            let indices: Vec<u32> = match reader.read_indices() {
                Some(ix) => ix.into_u32().collect(),
                None => (0..positions.len() as u32).collect(),
            };
            let before = soup.len();
            for mut t in triangles(prim.mode(), &indices) {
                if mirrored {
                    t.swap(1, 2);
                }
                let mut tri = [[0.0; 3]; 3];
                for (c, &v) in tri.iter_mut().zip(&t) {
                    *c = *positions.get(v as usize).ok_or_else(|| {
                        here(format!(
                            "index {v} out of range ({} positions)",
                            positions.len()
                        ))
                    })?;
                }
                soup.push(tri);
            }
            let color = prim.material().index().map(|_| {
                prim.material()
                    .pbr_metallic_roughness()
                    .base_color_factor()
                    .map(f64::from)
            });
            colors.push((color, soup.len() - before));
        }
    }
    for child in node.children() {
        collect_node(path, child, world, buffers, soup, colors)?;
    }
    Ok(())
}

/// Triangles of a primitive (none for points and lines).
fn triangles(mode: gltf::mesh::Mode, ix: &[u32]) -> Vec<[u32; 3]> {
    use gltf::mesh::Mode;
    match mode {
        Mode::Triangles => ix.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        Mode::TriangleStrip => (0..ix.len().saturating_sub(2))
            .map(|i| {
                if i % 2 == 0 {
                    [ix[i], ix[i + 1], ix[i + 2]]
                } else {
                    [ix[i + 1], ix[i], ix[i + 2]]
                }
            })
            .collect(),
        Mode::TriangleFan => (1..ix.len().saturating_sub(1))
            .map(|i| [ix[0], ix[i], ix[i + 1]])
            .collect(),
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("csgkit-gltf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    /// Two coloured tetrahedra sharing nothing, coordinates exact in f32.
    fn two_parts() -> IndexedMesh {
        let tet = |o: f64| {
            [
                [o, 0.0, 0.0],
                [o + 1.0, 0.0, 0.0],
                [o, 0.25, 0.0],
                [o, 0.0, 0.125],
            ]
        };
        let mut positions = tet(0.0).to_vec();
        positions.extend(tet(3.0));
        let t = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let mut triangles = t.to_vec();
        triangles.extend(t.iter().map(|x| x.map(|v| v + 4)));
        IndexedMesh {
            positions,
            triangles,
            parts: vec![
                Part {
                    color: Some([1.0, 0.5, 0.25, 1.0]),
                    first_triangle: 0,
                    triangle_count: 4,
                },
                Part {
                    color: Some([0.0, 0.0, 1.0, 0.5]),
                    first_triangle: 4,
                    triangle_count: 4,
                },
            ],
        }
    }

    #[test]
    fn glb_and_gltf_round_trip_positions_triangles_and_colours() {
        for name in ["m.glb", "m.gltf"] {
            let path = temp(name);
            let m = two_parts();
            write_gltf(&path, &m).unwrap();
            let back = read_gltf(&path).unwrap();
            // Same corners bit for bit, triangle by triangle, and the same parts
            // (welding numbers vertices in order of first use).
            let corners = |m: &IndexedMesh| {
                (0..m.triangle_count())
                    .map(|i| m.corners(i))
                    .collect::<Vec<_>>()
            };
            assert_eq!(corners(&back), corners(&m), "{name}");
            assert_eq!(back.positions.len(), m.positions.len());
            assert_eq!(back.parts, m.parts);
        }
        let glb = std::fs::read(temp("m.glb")).unwrap();
        assert_eq!(&glb[..4], b"glTF");
    }

    #[test]
    fn node_transforms_and_mirrors_are_applied() {
        let path = temp("t.gltf");
        write_gltf(&path, &two_parts()).unwrap();
        // Mirror the first node in x and move it by 10 in z.
        let text = std::fs::read_to_string(&path).unwrap();
        let text = text.replacen(
            "\"mesh\": 0",
            "\"mesh\": 0, \"matrix\": [-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,10,1]",
            1,
        );
        std::fs::write(&path, text).unwrap();
        let back = read_gltf(&path).unwrap();
        assert!(back.positions.contains(&[-1.0, 0.0, 10.0]));
        // Mirrored and rewound, both tetrahedra keep volume 1 · 0.25 · 0.125 / 6 > 0 (the
        // tolerance: a few roundings of terms of size 10 · volume).
        let want = 2.0 * (0.25 * 0.125 / 6.0);
        assert!((back.signed_volume() - want).abs() < 4.0 * f64::EPSILON * 10.0 * want);
    }

    #[test]
    fn garbage_is_an_error_naming_the_file() {
        let path = temp("bad.glb");
        std::fs::write(&path, b"glTF\x02\0\0\0nonsense").unwrap();
        let e = read_gltf(&path).unwrap_err().to_string();
        assert!(e.contains("bad.glb: not valid glTF"), "{e}");
    }
}
