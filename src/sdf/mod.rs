//! Signed distance of the lowered tree, and interval bounds of it over boxes.
//!
//! **Convention: the signed distance is negative inside** the solid and positive outside
//! (as fast-surface-nets and Fidget; Manifold's is the opposite).
//!
//! What is exact and what is a bound (a bound has the exact sign and a magnitude at most
//! the true distance, and is 1-Lipschitz, so sphere tracing and pruning stay correct):
//! * Primitives in their local frame ([`primitives`]): sphere, box, cylinder and cone
//!   frustum with caps, polyhedron ([`polyhedron`], pseudo-normal sign), `linear_extrude`
//!   without twist and with scale 1, `rotate_extrude` (full or partial angle): exact.
//!   `linear_extrude` with twist or scale: a documented Lipschitz bound.
//! * 2D profiles ([`profile`]): circle (ellipse under non-uniform scale), square,
//!   polygon (even-odd): exact; 2D booleans: min/max bounds.
//! * Transforms ([`tree`]): exact under rigid motions and uniform scale (the local
//!   distance times the scale); otherwise the local distance divided by the largest
//!   singular value of `local_from_world`, a lower bound.
//! * Booleans: union min, intersection max, difference `max(a, −b)`: bounds.
//!
//! Over an axis-aligned box, [`DistanceField::bound_over_box`] gives an interval holding
//! every value of a node's field, and [`DistanceField::prune`] / [`Tape::prune`] reduce
//! the tree to what can matter there, or prove the box empty or full ([`bounds`], after
//! Keeter 2020). The mesher samples only the tapes of boxes near the surface.
//!
//! The API: [`DistanceField`] (`new`, `distance`, `contains`, `node_distance`,
//! `leaf_distance`, `leaf_is_exact`, `bound_over_box`, `bound`, `tape`, `prune`); [`Tape`]
//! (`distance`, `distances` for blocks of points, `bound`, `prune`, `leaves`, `len`);
//! [`Pruned`] (`Empty`, `Full`, `Tape`), [`PruneMode`] (`Values`, `Sign`), [`ValueRange`];
//! the one-shot [`signed_distance`], [`node_distance`] and, for 2D models,
//! [`profile_distance`] ([`Profile`] prepared).
//!
//! Typical use:
//! ```
//! use csgkit::sdf::{DistanceField, PruneMode, Pruned};
//! use csgkit::csg::bounds::Aabb3;
//! use glam::DVec3;
//! # let text = "sphere(1);";
//! # let model = csgkit::lang::load_source(std::path::Path::new("t.scad"), text.into(), &Default::default());
//! let tree = csgkit::csg::lower(&model.tree).unwrap();
//! let field = DistanceField::new(&tree);
//! assert!((field.distance(DVec3::new(2.0, 0.0, 0.0)) - 1.0).abs() < 1e-12);
//! let far = Aabb3::new(DVec3::splat(3.0), DVec3::splat(4.0));
//! assert!(matches!(field.prune(&far, PruneMode::Sign), Pruned::Empty));
//! ```
//!
//! Sources: Quilez's distance functions; Bærentzen & Aanæs 2005 (pseudo-normal sign);
//! Eberly 2013 (point–ellipse distance); Keeter 2020 (interval pruning). This module
//! knows nothing of files, the language, ray tracing or rendering: it reads a
//! [`crate::csg::LoweredTree`] and answers with numbers.

pub mod bounds;
mod code;
pub mod polyhedron;
pub mod primitives;
pub mod profile;
pub mod tree;

pub use bounds::{KeepScratch, KeptLeaves, PruneMode, Pruned, Tape, ValueRange};
pub use profile::Profile;
pub use tree::{DistanceField, node_distance, signed_distance};

use crate::csg::lowered::{LoweredTree, ProfileId};
use glam::DVec2;

/// The signed distance of a 2D subtree at `q` in its plane (for a model whose top level is
/// 2D; exact for a single leaf, a bound through 2D booleans).
pub fn profile_distance(tree: &LoweredTree, profile: ProfileId, q: DVec2) -> f64 {
    Profile::new(tree, profile, false).distance(q, false)
}
