//! Photoreal previews of the exact solid: camera rays, exact closest hits from `trace`,
//! shading by an integrator, a linear float film.
//!
//! Sources: Whitted, "An Improved Illumination Model for Shaded Display" (1980); Veach,
//! "Robust Monte Carlo Methods for Light Transport Simulation" (1997) for next-event
//! estimation and multiple importance sampling; Pharr, Jakob & Humphreys, *Physically Based
//! Rendering* (4th ed.) for sampling and the dielectric Fresnel equations.
//!
//! Knows the lowered tree, `trace` and `scene`; knows nothing of the language or of file
//! formats (images are written by `io`).
