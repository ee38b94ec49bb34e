//! The lowered tree: the flattened form of a [`Tree`](super::Tree) that the consumers use
//! (exact ray tracing, signed distance, meshing, rendering, mass properties).
//!
//! Built by [`lower`](super::lower::lower). Three arenas, indexed by small ids:
//! * `nodes` ([`LNode`], [`NodeId`]): the 3D boolean tree. Every node has a bounding box
//!   and the source span of the node that produced it. Interior nodes are n-ary
//!   [`LKind::Union`], n-ary [`LKind::Intersection`] and [`LKind::Difference`] (first
//!   child minus all the others), each with at least two children; leaves point into
//!   `leaves`. Nodes are stored children before parents, the root last.
//! * `leaves` ([`Leaf`], [`LeafId`]): the solid primitives in the order they appear in
//!   the source, each with its transform pushed down (`world_from_local` and its inverse),
//!   colour and `$` attributes. A `LeafId` is the natural primitive id for hits.
//! * `profiles` ([`PNode`], [`ProfileId`]): 2D trees, the profiles of extrusions, or the
//!   whole model when its top level is 2D. 2D transforms are pushed to the 2D leaves
//!   ([`PLeaf`]); booleans are as in 3D.
//!
//! Local frames (what a primitive's `world_from_local` maps from):
//! * [`Primitive::Sphere`]: centred on the origin.
//! * [`Primitive::Box`]: centred on the origin, `[-size/2, size/2]` (`cube(center=false)`
//!   has its shift in the transform).
//! * [`Primitive::Cylinder`]: along +z, radius `r1` at z = 0 and `r2` at z = h
//!   (`center=true` is in the transform).
//! * [`Primitive::Polyhedron`]: the points as given; faces wound counter-clockwise seen
//!   from outside (OpenSCAD's clockwise order reversed).
//! * [`Primitive::LinearExtrude`]: the profile at z = 0, swept to z = height; at height
//!   fraction t the profile point p is at `S(t)·R(−twist·t)·p`, with R a rotation about z
//!   in degrees and `S(t) = diag(1 + (sx − 1)t, 1 + (sy − 1)t)` (`center=true` is in the
//!   transform).
//! * [`Primitive::RotateExtrude`]: the profile point (r, y), r ≥ 0, sweeps the arc
//!   `(r cos φ, r sin φ, y)` for φ from 0 to `angle` degrees (0 < angle ≤ 360). OpenSCAD's
//!   start angle, a negative angle and a profile lying at x ≤ 0 are folded into the
//!   transform (a rotation about z) and the profile (a mirror).
//!
//! A leaf whose transform reverses orientation (negative determinant, e.g. `mirror`) has
//! `mirrored = true`. Normals mapped by [`Leaf::normal_matrix`] stay outward either way;
//! consumers that map oriented data (polyhedron face windings, triangles) must flip it.
//! Transforms are affine: the bottom row of a `multmatrix` is ignored, as OpenSCAD's
//! affine transforms ignore it. This module knows nothing of files or the language.

use glam::{DAffine2, DAffine3, DMat3, DVec2, DVec3};

use super::AttrValue;
use super::bounds::{Aabb2, Aabb3};
use crate::span::Span;

/// Index of a 3D node in [`LoweredTree::nodes`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

/// Index of a solid primitive in [`LoweredTree::leaves`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LeafId(pub u32);

/// Index of a 2D node in [`LoweredTree::profiles`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ProfileId(pub u32);

/// What the model is at its top level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Root {
    /// No geometry at all (an empty solid).
    Empty,
    /// A solid.
    Solid(NodeId),
    /// A 2D shape not under an extrusion: it dumps, but cannot be meshed or rendered.
    Profile(ProfileId),
}

/// The lowered model. See the module documentation for the frames and invariants.
#[derive(Debug, Clone, PartialEq)]
pub struct LoweredTree {
    pub nodes: Vec<LNode>,
    pub leaves: Vec<Leaf>,
    pub profiles: Vec<PNode>,
    pub root: Root,
}

/// A 3D node.
#[derive(Debug, Clone, PartialEq)]
pub struct LNode {
    pub kind: LKind,
    /// Leaves: the tight box of the transformed primitive. Union: the union of its
    /// children's boxes; intersection: their overlap; difference: its first child's.
    pub bbox: Aabb3,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum LKind {
    Leaf(LeafId),
    /// At least two children, none of them a union.
    Union(Vec<NodeId>),
    /// At least two children, none of them an intersection.
    Intersection(Vec<NodeId>),
    /// The first child minus all the others (at least two; the first is not a difference,
    /// the others are not unions and their boxes overlap the first's).
    Difference(Vec<NodeId>),
}

/// A solid primitive with its parameters, in its local frame (module docs).
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    Sphere {
        r: f64,
    },
    /// Centred: `[-size/2, size/2]`.
    Box {
        size: DVec3,
    },
    /// Cone frustum along +z from z = 0 (radius `r1`) to z = `h` (radius `r2`); one of
    /// the radii may be 0.
    Cylinder {
        h: f64,
        r1: f64,
        r2: f64,
    },
    /// Faces wound counter-clockwise seen from outside, at least 3 indices each, every
    /// index valid. Not checked for closedness here.
    Polyhedron {
        points: Vec<DVec3>,
        faces: Vec<Vec<u32>>,
    },
    LinearExtrude {
        height: f64,
        /// Degrees; the top is rotated by −twist about z (clockwise seen from +z).
        twist: f64,
        /// Scale of the top, per axis, ≥ 0.
        scale: DVec2,
        /// OpenSCAD's explicit `slices`, kept for reference; exact consumers ignore it.
        slices: Option<u32>,
        profile: ProfileId,
    },
    RotateExtrude {
        /// Degrees swept counter-clockwise about +z from +x, in (0, 360].
        angle: f64,
        /// A 2D tree in the (r, z) half-plane, r ≥ 0.
        profile: ProfileId,
    },
}

impl Primitive {
    /// The OpenSCAD-ish name used in dumps: `sphere box cylinder polyhedron
    /// linear_extrude rotate_extrude`.
    pub fn name(&self) -> &'static str {
        match self {
            Primitive::Sphere { .. } => "sphere",
            Primitive::Box { .. } => "box",
            Primitive::Cylinder { .. } => "cylinder",
            Primitive::Polyhedron { .. } => "polyhedron",
            Primitive::LinearExtrude { .. } => "linear_extrude",
            Primitive::RotateExtrude { .. } => "rotate_extrude",
        }
    }

    /// The profile of an extrusion.
    pub fn profile(&self) -> Option<ProfileId> {
        match self {
            Primitive::LinearExtrude { profile, .. } | Primitive::RotateExtrude { profile, .. } => {
                Some(*profile)
            }
            _ => None,
        }
    }
}

/// A solid primitive placed in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Leaf {
    pub primitive: Primitive,
    pub world_from_local: DAffine3,
    pub local_from_world: DAffine3,
    /// The transform reverses orientation (negative determinant).
    pub mirrored: bool,
    /// RGBA in [0, 1] from the outermost `color()` with a valid colour around this leaf
    /// (OpenSCAD's rule), `None` without one.
    pub color: Option<[f64; 4]>,
    /// `$` attributes from this node and its ancestors; the innermost wins. Sorted by name.
    pub attrs: Vec<(String, AttrValue)>,
    /// Inside a `#` (highlight) subtree.
    pub highlight: bool,
    pub bbox: Aabb3,
    /// The 3D node that holds this leaf.
    pub node: NodeId,
    pub span: Span,
}

impl Leaf {
    /// Maps local normals to world normals (inverse transpose, not normalised); outward
    /// normals stay outward even when `mirrored`.
    pub fn normal_matrix(&self) -> DMat3 {
        self.local_from_world.matrix3.transpose()
    }

    /// The attribute with this name (including its `$`).
    pub fn attr(&self, name: &str) -> Option<&AttrValue> {
        self.attrs
            .binary_search_by(|(n, _)| n.as_str().cmp(name))
            .ok()
            .map(|i| &self.attrs[i].1)
    }
}

/// A 2D node.
#[derive(Debug, Clone, PartialEq)]
pub struct PNode {
    pub kind: PKind,
    /// As [`LNode::bbox`], in the profile plane.
    pub bbox: Aabb2,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum PKind {
    Leaf(PLeaf),
    Union(Vec<ProfileId>),
    Intersection(Vec<ProfileId>),
    Difference(Vec<ProfileId>),
}

/// A 2D primitive placed in the profile plane.
#[derive(Debug, Clone, PartialEq)]
pub struct PLeaf {
    pub shape: Shape,
    pub profile_from_local: DAffine2,
    pub local_from_profile: DAffine2,
    pub mirrored: bool,
    /// As [`Leaf::color`] (the extrusion's own colour is on its [`Leaf`]).
    pub color: Option<[f64; 4]>,
}

/// A 2D primitive in its local frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Centred: `[-size/2, size/2]`.
    Square { size: DVec2 },
    /// Centred on the origin.
    Circle { r: f64 },
    /// Closed outlines (at least 3 points each) filled by the even-odd rule.
    Polygon { outlines: Vec<Vec<DVec2>> },
}

impl Shape {
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Square { .. } => "square",
            Shape::Circle { .. } => "circle",
            Shape::Polygon { .. } => "polygon",
        }
    }
}

impl LoweredTree {
    /// An empty model.
    pub fn empty() -> LoweredTree {
        LoweredTree {
            nodes: Vec::new(),
            leaves: Vec::new(),
            profiles: Vec::new(),
            root: Root::Empty,
        }
    }

    /// 2 if the top level is 2D, else 3 (an empty model is an empty solid).
    pub fn dimension(&self) -> u8 {
        match self.root {
            Root::Profile(_) => 2,
            _ => 3,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.root == Root::Empty
    }

    /// The root of a solid model.
    pub fn solid_root(&self) -> Option<NodeId> {
        match self.root {
            Root::Solid(id) => Some(id),
            _ => None,
        }
    }

    /// The root of a 2D model.
    pub fn profile_root(&self) -> Option<ProfileId> {
        match self.root {
            Root::Profile(id) => Some(id),
            _ => None,
        }
    }

    pub fn node(&self, id: NodeId) -> &LNode {
        &self.nodes[id.0 as usize]
    }

    pub fn leaf(&self, id: LeafId) -> &Leaf {
        &self.leaves[id.0 as usize]
    }

    pub fn profile(&self, id: ProfileId) -> &PNode {
        &self.profiles[id.0 as usize]
    }

    /// The children of a 3D node (none for a leaf).
    pub fn children(&self, id: NodeId) -> &[NodeId] {
        match &self.node(id).kind {
            LKind::Leaf(_) => &[],
            LKind::Union(c) | LKind::Intersection(c) | LKind::Difference(c) => c,
        }
    }

    /// The children of a 2D node (none for a leaf).
    pub fn profile_children(&self, id: ProfileId) -> &[ProfileId] {
        match &self.profile(id).kind {
            PKind::Leaf(_) => &[],
            PKind::Union(c) | PKind::Intersection(c) | PKind::Difference(c) => c,
        }
    }

    /// The box of a solid model (`None` when empty or 2D).
    pub fn bbox(&self) -> Option<Aabb3> {
        self.solid_root().map(|id| self.node(id).bbox)
    }

    /// Keeps only what the root reaches, renumbered: nodes children before parents (root
    /// last), leaves and profiles in first-visit order. Lowering builds arenas with
    /// garbage (flattened or dropped nodes); this removes it.
    pub(crate) fn compacted(self) -> LoweredTree {
        let mut out = LoweredTree::empty();
        let mut node_map = vec![u32::MAX; self.nodes.len()];
        let mut prof_map = vec![u32::MAX; self.profiles.len()];
        out.root = match self.root {
            Root::Empty => Root::Empty,
            Root::Solid(r) => {
                Root::Solid(self.copy_node(r, &mut out, &mut node_map, &mut prof_map))
            }
            Root::Profile(r) => Root::Profile(self.copy_profile(r, &mut out, &mut prof_map)),
        };
        out
    }

    fn copy_node(
        &self,
        root: NodeId,
        out: &mut LoweredTree,
        node_map: &mut [u32],
        prof_map: &mut [u32],
    ) -> NodeId {
        // Iterative post-order: (node, children pushed?).
        let mut stack = vec![(root, false)];
        while let Some((id, expanded)) = stack.pop() {
            if node_map[id.0 as usize] != u32::MAX {
                continue;
            }
            if !expanded {
                stack.push((id, true));
                for &c in self.children(id).iter().rev() {
                    stack.push((c, false));
                }
                continue;
            }
            let n = self.node(id);
            let new_id = NodeId(out.nodes.len() as u32);
            let kind = match &n.kind {
                LKind::Leaf(l) => {
                    let mut leaf = self.leaf(*l).clone();
                    leaf.node = new_id;
                    leaf.primitive = match leaf.primitive {
                        Primitive::LinearExtrude {
                            height,
                            twist,
                            scale,
                            slices,
                            profile,
                        } => {
                            let profile = self.copy_profile(profile, out, prof_map);
                            Primitive::LinearExtrude {
                                height,
                                twist,
                                scale,
                                slices,
                                profile,
                            }
                        }
                        Primitive::RotateExtrude { angle, profile } => {
                            let profile = self.copy_profile(profile, out, prof_map);
                            Primitive::RotateExtrude { angle, profile }
                        }
                        p => p,
                    };
                    out.leaves.push(leaf);
                    LKind::Leaf(LeafId(out.leaves.len() as u32 - 1))
                }
                LKind::Union(c) => LKind::Union(remap(c, node_map, NodeId)),
                LKind::Intersection(c) => LKind::Intersection(remap(c, node_map, NodeId)),
                LKind::Difference(c) => LKind::Difference(remap(c, node_map, NodeId)),
            };
            out.nodes.push(LNode {
                kind,
                bbox: n.bbox,
                span: n.span,
            });
            node_map[id.0 as usize] = new_id.0;
        }
        NodeId(node_map[root.0 as usize])
    }

    fn copy_profile(&self, root: ProfileId, out: &mut LoweredTree, map: &mut [u32]) -> ProfileId {
        let mut stack = vec![(root, false)];
        while let Some((id, expanded)) = stack.pop() {
            if map[id.0 as usize] != u32::MAX {
                continue;
            }
            if !expanded {
                stack.push((id, true));
                for &c in self.profile_children(id).iter().rev() {
                    stack.push((c, false));
                }
                continue;
            }
            let n = self.profile(id);
            let kind = match &n.kind {
                PKind::Leaf(l) => PKind::Leaf(l.clone()),
                PKind::Union(c) => PKind::Union(remap(c, map, ProfileId)),
                PKind::Intersection(c) => PKind::Intersection(remap(c, map, ProfileId)),
                PKind::Difference(c) => PKind::Difference(remap(c, map, ProfileId)),
            };
            map[id.0 as usize] = out.profiles.len() as u32;
            out.profiles.push(PNode {
                kind,
                bbox: n.bbox,
                span: n.span,
            });
        }
        ProfileId(map[root.0 as usize])
    }
}

fn remap<T: Copy + Into<u32>, U>(ids: &[T], map: &[u32], make: fn(u32) -> U) -> Vec<U> {
    ids.iter().map(|&i| make(map[i.into() as usize])).collect()
}

impl From<NodeId> for u32 {
    fn from(id: NodeId) -> u32 {
        id.0
    }
}

impl From<ProfileId> for u32 {
    fn from(id: ProfileId) -> u32 {
        id.0
    }
}
