//! Number formatting as OpenSCAD prints numbers (placeholder).
