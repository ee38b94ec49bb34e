//! STL, binary (through the stl_io crate) and ASCII, read and write.
//!
//! STL stores each triangle's three corners as 32-bit floats, and no shared vertices:
//! writing rounds coordinates to the nearest `f32` (an error if one does not fit), reading
//! widens them exactly and welds corners by exact position (`-0 = +0`), so an indexed mesh
//! whose coordinates are `f32` values comes back bit for bit. ASCII numbers are written as
//! the shortest decimal that reads back to the same `f32`, and read as `f32` (what the
//! format stores), so ASCII and binary files of one mesh read back the same.
//! The facet normal is written from the winding, `(b − a) × (c − a)` normalized; readers
//! ignore the stored one (slicers do too).
//!
//! Binary or ASCII is decided by size first: a file of exactly `84 + 50 n` bytes with `n`
//! in its count field is binary even if its header starts with `solid` (some exporters
//! write that). Format errors name the line (ASCII) or byte offset (binary).
//!
//! Knows nothing of geometry beyond corners; validation is `mesh::validate`'s.

use std::path::Path;

use glam::DVec3;

use super::atomic::write_atomic;
pub use super::mesh_format::MeshIoError;
use super::mesh_format::{to_f32, weld_soup};
use crate::mesh::IndexedMesh;

/// Writes `mesh` as binary STL, or ASCII STL if `ascii`, atomically.
pub fn write_stl(path: &Path, mesh: &IndexedMesh, ascii: bool) -> Result<(), MeshIoError> {
    let triangles = stl_triangles(path, mesh)?;
    let bytes = if ascii {
        ascii_bytes(&triangles)
    } else {
        if u32::try_from(triangles.len()).is_err() {
            return Err(MeshIoError::unrepresentable(
                path,
                format!(
                    "{} triangles: binary STL holds at most 2³² − 1",
                    triangles.len()
                ),
            ));
        }
        let mut bytes = Vec::with_capacity(84 + 50 * triangles.len());
        stl_io::write_stl(&mut bytes, triangles.iter()).map_err(|e| MeshIoError::io(path, e))?;
        bytes
    };
    write_atomic(path, &bytes).map_err(|e| MeshIoError::io(path, e))
}

fn stl_triangles(path: &Path, mesh: &IndexedMesh) -> Result<Vec<stl_io::Triangle>, MeshIoError> {
    let mut out = Vec::with_capacity(mesh.triangles.len());
    for (i, t) in mesh.triangles.iter().enumerate() {
        let mut corners = [[0f32; 3]; 3];
        for (k, &v) in t.iter().enumerate() {
            let p = mesh.positions.get(v as usize).ok_or_else(|| {
                MeshIoError::unrepresentable(
                    path,
                    format!(
                        "triangle {i} uses vertex {v}, but there are {}",
                        mesh.positions.len()
                    ),
                )
            })?;
            for (c, &x) in corners[k].iter_mut().zip(p) {
                *c = to_f32(path, x)?;
            }
        }
        let [a, b, c] = corners.map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
        let n = (b - a)
            .cross(c - a)
            .normalize_or_zero()
            .as_vec3()
            .to_array();
        out.push(stl_io::Triangle {
            normal: stl_io::Normal::new(n),
            vertices: corners.map(stl_io::Vertex::new),
        });
    }
    Ok(out)
}

fn ascii_bytes(triangles: &[stl_io::Triangle]) -> Vec<u8> {
    use std::fmt::Write;
    let mut s = String::with_capacity(64 + 260 * triangles.len());
    s.push_str("solid csgkit\n");
    let v3 = |s: &mut String, v: &[f32; 3]| {
        let _ = write!(s, "{:e} {:e} {:e}", v[0], v[1], v[2]);
    };
    for t in triangles {
        s.push_str("  facet normal ");
        v3(&mut s, &t.normal.0);
        s.push_str("\n    outer loop\n");
        for v in &t.vertices {
            s.push_str("      vertex ");
            v3(&mut s, &v.0);
            s.push('\n');
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid csgkit\n");
    s.into_bytes()
}

/// Reads a binary or ASCII STL file, welding corners by exact position.
pub fn read_stl(path: &Path) -> Result<IndexedMesh, MeshIoError> {
    let bytes = std::fs::read(path).map_err(|e| MeshIoError::io(path, e))?;
    let declared = (bytes.len() >= 84)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64);
    let is_binary_size = declared.is_some_and(|n| bytes.len() as u64 == 84 + 50 * n);
    if !is_binary_size && looks_ascii(&bytes) {
        return read_ascii(path, &bytes);
    }
    match declared {
        Some(n) if is_binary_size => read_binary(path, bytes, n as usize),
        Some(n) => Err(MeshIoError::format(
            path,
            format!(
                "binary STL declares {n} triangles, which need {} bytes, but the file has {} \
                 (truncated or not an STL file)",
                84 + 50 * n,
                bytes.len()
            ),
        )),
        None => Err(MeshIoError::format(
            path,
            format!(
                "{} bytes: too short for binary STL (84-byte header and count) and not ASCII \
                 STL (which starts with `solid`)",
                bytes.len()
            ),
        )),
    }
}

fn looks_ascii(bytes: &[u8]) -> bool {
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    bytes[start..].starts_with(b"solid")
}

fn read_binary(path: &Path, mut bytes: Vec<u8>, n: usize) -> Result<IndexedMesh, MeshIoError> {
    // stl_io probes for ASCII by the header; a binary header may say `solid` too.
    bytes[..5].copy_from_slice(b"BINRY");
    let mut cursor = std::io::Cursor::new(bytes);
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(|e| MeshIoError::io(path, e))?;
    let mut corners = Vec::with_capacity(n);
    for (i, t) in reader.enumerate() {
        let t = t.map_err(|e| {
            MeshIoError::format(path, format!("triangle {i} at byte {}: {e}", 84 + 50 * i))
        })?;
        corners.push(t.vertices.map(|v| v.0.map(f64::from)));
    }
    Ok(weld_soup(corners.into_iter()))
}

/// ASCII STL: `solid name`, facets of `facet normal x y z`, `outer loop`, three
/// `vertex x y z`, `endloop`, `endfacet`, then `endsolid name`; several solids may follow
/// one another.
fn read_ascii(path: &Path, bytes: &[u8]) -> Result<IndexedMesh, MeshIoError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        MeshIoError::format(
            path,
            format!("ASCII STL is not UTF-8 text (at byte {})", e.valid_up_to()),
        )
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split_whitespace().collect::<Vec<_>>()))
        .filter(|(_, w)| !w.is_empty())
        .peekable();
    let err = |line: usize, msg: String| MeshIoError::format(path, format!("line {line}: {msg}"));
    let mut corners = Vec::new();
    while let Some((line, words)) = lines.next() {
        let mut last_line = line;
        if words[0] != "solid" {
            return Err(err(line, format!("expected `solid`, found `{}`", words[0])));
        }
        loop {
            let Some((line, words)) = lines.next() else {
                return Err(err(
                    last_line,
                    "the file ends inside a solid (no `endsolid`)".into(),
                ));
            };
            last_line = line;
            match words[0] {
                "endsolid" => break,
                "facet" => {}
                w => {
                    return Err(err(
                        line,
                        format!("expected `facet` or `endsolid`, found `{w}`"),
                    ));
                }
            }
            if words.len() != 5 || words[1] != "normal" {
                return Err(err(line, "expected `facet normal x y z`".into()));
            }
            numbers(&words[2..5]).map_err(|w| err(line, format!("`{w}` is not a number")))?;
            let mut expect = |want: &[&str]| -> Result<(usize, Vec<&str>), MeshIoError> {
                let Some((line, words)) = lines.next() else {
                    return Err(err(
                        last_line,
                        format!("the file ends where `{}` was expected", want.join(" ")),
                    ));
                };
                last_line = line;
                if words.len() < want.len() || words[..want.len()] != *want {
                    return Err(err(
                        line,
                        format!("expected `{}`, found `{}`", want.join(" "), words.join(" ")),
                    ));
                }
                Ok((line, words))
            };
            expect(&["outer", "loop"])?;
            let mut tri = [[0.0; 3]; 3];
            for corner in &mut tri {
                let (line, words) = expect(&["vertex"])?;
                if words.len() != 4 {
                    return Err(err(line, "expected `vertex x y z`".into()));
                }
                *corner = numbers(&words[1..4])
                    .map_err(|w| err(line, format!("`{w}` is not a number")))?;
            }
            expect(&["endloop"])?;
            expect(&["endfacet"])?;
            corners.push(tri);
        }
    }
    Ok(weld_soup(corners.into_iter()))
}

/// Three `f32` numbers widened to `f64`, or the word that is not one.
fn numbers<'a>(words: &[&'a str]) -> Result<[f64; 3], &'a str> {
    let mut out = [0.0; 3];
    for (o, w) in out.iter_mut().zip(words) {
        *o = w.parse::<f32>().map_err(|_| *w)? as f64;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("csgkit-stl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    fn tetra() -> IndexedMesh {
        IndexedMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.5, 0.0, 0.0],
                [0.0, 0.1f32 as f64, 0.0],
                [0.0, 0.0, -3e-7f32 as f64],
            ],
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            parts: Vec::new(),
        }
    }

    #[test]
    fn binary_and_ascii_round_trips_are_bit_exact() {
        for ascii in [false, true] {
            let path = temp(if ascii { "a.stl" } else { "b.stl" });
            write_stl(&path, &tetra(), ascii).unwrap();
            let back = read_stl(&path).unwrap();
            // Same corners, bit for bit, triangle by triangle (welding numbers vertices
            // in order of first use).
            let corners = |m: &IndexedMesh| {
                (0..m.triangle_count())
                    .map(|i| m.corners(i))
                    .collect::<Vec<_>>()
            };
            assert_eq!(corners(&back), corners(&tetra()), "ascii {ascii}");
            assert_eq!(back.positions.len(), 4);
            if !ascii {
                assert_eq!(std::fs::metadata(&path).unwrap().len(), 84 + 50 * 4);
            }
        }
    }

    #[test]
    fn a_binary_header_saying_solid_is_still_binary() {
        let path = temp("solid-header.stl");
        write_stl(&path, &tetra(), false).unwrap();
        let mut bytes = std::fs::read(&path).unwrap();
        bytes[..12].copy_from_slice(b"solid export");
        std::fs::write(&path, &bytes).unwrap();
        assert_eq!(read_stl(&path).unwrap().triangles.len(), 4);
    }

    #[test]
    fn errors_say_where() {
        let path = temp("bad.stl");
        std::fs::write(
            &path,
            "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n",
        )
        .unwrap();
        let e = read_stl(&path).unwrap_err().to_string();
        assert!(
            e.ends_with("bad.stl: line 4: `zero` is not a number"),
            "{e}"
        );
        std::fs::write(&path, [0u8; 90]).unwrap();
        let e = read_stl(&path).unwrap_err().to_string();
        assert!(
            e.contains("declares 0 triangles, which need 84 bytes, but the file has 90"),
            "{e}"
        );
        let big = IndexedMesh {
            positions: vec![[1e39, 0.0, 0.0]; 3],
            triangles: vec![[0, 1, 2]],
            parts: Vec::new(),
        };
        let e = write_stl(&path, &big, false).unwrap_err().to_string();
        assert!(
            e.contains(
                "coordinate 1000000000000000000000000000000000000000 is not a finite 32-bit float"
            ),
            "{e}"
        );
    }
}
