//! Mesh files by extension: `.stl` (binary, or ASCII when asked), `.glb` and `.gltf`.
//! A small dispatcher over [`super::stl`] and [`super::gltf`], and the error type they share.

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

/// Welds triangle soup by exact position (`-0 = +0`): vertices in order of first use.
pub(crate) fn weld_soup(corners: impl Iterator<Item = [[f64; 3]; 3]>) -> IndexedMesh {
    let mut index: std::collections::HashMap<[u64; 3], u32> = std::collections::HashMap::new();
    let mut mesh = IndexedMesh::default();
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
