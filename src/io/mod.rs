//! Writers and readers of file formats; no geometry algorithms here.
