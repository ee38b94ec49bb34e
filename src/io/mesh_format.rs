//! Mesh files by extension: `.stl` (binary, or ASCII when asked), `.glb` and `.gltf`.
//! A small dispatcher over [`super::stl`] and [`super::gltf`], and the error type they share.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::path::{Path, PathBuf};

use crate::mesh::IndexedMesh;

/// Why a mesh file could not be read or written. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum MeshIoError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file is not what its format requires; `message` says where and what was expected.
    #[error("{}: {message}", path.display())]
    Format { path: PathBuf, message: String },
    /// The mesh cannot be stored in the format (a coordinate too large for `f32`, too many
    /// triangles…).
    #[error("{}: cannot write: {message}", path.display())]
    Unrepresentable { path: PathBuf, message: String },
    #[error("{}: unknown mesh format (expected a .stl, .glb or .gltf file name)", path.display())]
    UnknownExtension { path: PathBuf },
}

impl MeshIoError {
    pub(crate) fn io(path: &Path, source: std::io::Error) -> MeshIoError {
        MeshIoError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn format(path: &Path, message: impl Into<String>) -> MeshIoError {
        MeshIoError::Format {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    pub(crate) fn unrepresentable(path: &Path, message: impl Into<String>) -> MeshIoError {
        MeshIoError::Unrepresentable {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}

/// The mesh formats csgkit reads and writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    Stl,
    Glb,
    Gltf,
}

impl MeshFormat {
    /// The format named by the file's extension (case-insensitive).
    pub fn from_path(path: &Path) -> Result<MeshFormat, MeshIoError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("stl") => Ok(MeshFormat::Stl),
            Some("glb") => Ok(MeshFormat::Glb),
            Some("gltf") => Ok(MeshFormat::Gltf),
            _ => Err(MeshIoError::UnknownExtension {
                path: path.to_path_buf(),
            }),
        }
    }
}

/// Writes `mesh` in the format of `path`'s extension (atomically). `ascii` selects ASCII
/// STL and is ignored by glTF.
pub fn write_mesh(path: &Path, mesh: &IndexedMesh, ascii: bool) -> Result<(), MeshIoError> {
    match MeshFormat::from_path(path)? {
        MeshFormat::Stl => super::stl::write_stl(path, mesh, ascii),
        MeshFormat::Glb | MeshFormat::Gltf => super::gltf::write_gltf(path, mesh),
    }
}

/// Reads a mesh in the format of `path`'s extension.
pub fn read_mesh(path: &Path) -> Result<IndexedMesh, MeshIoError> {
    match MeshFormat::from_path(path)? {
        MeshFormat::Stl => super::stl::read_stl(path),
        MeshFormat::Glb | MeshFormat::Gltf => super::gltf::read_gltf(path),
    }
}

/// Largest mesh file read: 4 GiB, about 80 million binary STL triangles, whose validation
/// needs about 20 GB of memory.
pub const MAX_FILE_BYTES: u64 = 4 << 30;

/// The bytes of a mesh file, refusing files past [`MAX_FILE_BYTES`].
pub(crate) fn read_limited(path: &Path) -> Result<Vec<u8>, MeshIoError> {
    let len = std::fs::metadata(path)
        .map_err(|e| MeshIoError::io(path, e))?
        .len();
    if len > MAX_FILE_BYTES {
        return Err(MeshIoError::format(
            path,
            format!(
                "{len} bytes is more than the {MAX_FILE_BYTES}-byte limit for mesh files \
                 (its checks would need more memory than a workstation has); decimate it first"
            ),
        ));
    }
    std::fs::read(path).map_err(|e| MeshIoError::io(path, e))
}

/// Welds triangle soup by exact position (`-0 = +0`): vertices in order of first use.
pub(crate) fn weld_soup(corners: impl Iterator<Item = [[f64; 3]; 3]>) -> IndexedMesh {
    // A closed mesh has about half as many vertices as triangles: sized once, no rehashing.
    let triangles = corners.size_hint().0;
    let mut index: HashMap<[u64; 3], u32, BuildHasherDefault<PositionHasher>> =
        HashMap::with_capacity_and_hasher(triangles / 2 + 16, Default::default());
    let mut mesh = IndexedMesh::default();
    mesh.triangles.reserve(triangles);
    for tri in corners {
        let t = tri.map(|p| {
            let key = p.map(|c| (c + 0.0).to_bits());
            *index.entry(key).or_insert_with(|| {
                mesh.positions.push(p.map(|c| c + 0.0));
                (mesh.positions.len() - 1) as u32
            })
        });
        mesh.triangles.push(t);
    }
    mesh
}

/// A hash of coordinate bits for [`weld_soup`]: a multiply-rotate per word and a
/// splitmix64 finish, where std's SipHash (keyed against adversarial keys, which a mesh
/// file's coordinates are not) was a third of the weld on a ten-million-triangle STL.
#[derive(Default)]
struct PositionHasher(u64);

impl Hasher for PositionHasher {
    fn write(&mut self, bytes: &[u8]) {
        for word in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..word.len()].copy_from_slice(word);
            self.write_u64(u64::from_le_bytes(w));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0 ^ x)
            .wrapping_mul(0x9e37_79b9_7f4a_7c15)
            .rotate_left(31);
    }

    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }

    fn finish(&self) -> u64 {
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// The `f32` a coordinate is stored as, or why it cannot be.
pub(crate) fn to_f32(path: &Path, x: f64) -> Result<f32, MeshIoError> {
    let y = x as f32;
    if y.is_finite() {
        Ok(y)
    } else {
        Err(MeshIoError::unrepresentable(
            path,
            format!("coordinate {x} is not a finite 32-bit float"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        assert_eq!(
            MeshFormat::from_path(Path::new("a.STL")).unwrap(),
            MeshFormat::Stl
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("a.glb")).unwrap(),
            MeshFormat::Glb
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("a.gltf")).unwrap(),
            MeshFormat::Gltf
        );
        let e = MeshFormat::from_path(Path::new("a.obj")).unwrap_err();
        assert!(e.to_string().contains("a.obj: unknown mesh format"));
    }

    #[test]
    fn welding_merges_exact_positions_and_signed_zeros() {
        let m = weld_soup(
            [
                [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                [[1.0, 0.0, 0.0], [-0.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            ]
            .into_iter(),
        );
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [1, 0, 3]]);
    }
}
