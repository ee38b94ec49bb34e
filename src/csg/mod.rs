//! The evaluated model: a tree of primitives, transforms and booleans.
//!
//! [`Node`] is the tree exactly as OpenSCAD's evaluator builds it (`group`, `multmatrix`,
//! `color`, primitives with their resolved parameters, not facets), so that it can be
//! written back as OpenSCAD's `.csg` export and compared with OpenSCAD's. `lower` turns it
//! into the form the consumers use: transforms pushed to the leaves, nested unions
//! flattened, `%` subtrees dropped, bounding boxes on every node. Every node carries a
//! [`Span`] back to the source. This module knows nothing of files, text or the language.

pub mod bounds;
pub mod lower;
pub mod lowered;
pub mod scene_statement;

pub use lower::{LowerError, LoweredTree, lower};
pub use scene_statement::{SceneArg, SceneKind, SceneStatement};

use crate::span::Span;

/// A 4×4 row-major affine matrix, as OpenSCAD prints `multmatrix`.
pub type Matrix4 = [[f64; 4]; 4];

pub const IDENTITY: Matrix4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// Tessellation settings in force where a curved primitive was made (`$fn $fa $fs`).
/// Kept so the tree can be dumped as OpenSCAD does; the exact consumers ignore them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Facets {
    pub fn_: f64,
    pub fa: f64,
    pub fs: f64,
}

impl Default for Facets {
    fn default() -> Facets {
        Facets {
            fn_: 0.0,
            fa: 12.0,
            fs: 2.0,
        }
    }
}

/// A value attached to a node from a `$name = value` argument (materials ride on these).
#[derive(Debug, Clone, PartialEq)]
pub enum AttrValue {
    Undef,
    Bool(bool),
    Number(f64),
    Str(String),
    List(Vec<AttrValue>),
}

/// Debug modifiers kept on a node (`!` is applied during evaluation by making the node the root).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NodeModifiers {
    /// `#`
    pub highlight: bool,
    /// `%`: excluded from geometry.
    pub background: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub enum NodeKind {
    /// An implicit union (user modules, `for`, `if`, `let`, `children()`).
    Group,
    Union,
    /// First child minus all the others.
    Difference,
    Intersection,
    /// `render(convexity)`: a preview hint; a union for geometry.
    Render {
        convexity: f64,
    },
    /// `translate rotate scale mirror multmatrix`, all as one matrix.
    Transform(Matrix4),
    /// RGBA; `[-1, -1, -1, a]` when no valid colour was given.
    Color([f64; 4]),
    Cube {
        size: [f64; 3],
        center: bool,
    },
    Sphere {
        r: f64,
        facets: Facets,
    },
    Cylinder {
        h: f64,
        r1: f64,
        r2: f64,
        center: bool,
        facets: Facets,
    },
    /// Faces as OpenSCAD lists them: clockwise seen from outside.
    Polyhedron {
        points: Vec<[f64; 3]>,
        faces: Vec<Vec<usize>>,
        convexity: f64,
    },
    Square {
        size: [f64; 2],
        center: bool,
    },
    Circle {
        r: f64,
        facets: Facets,
    },
    /// `paths == None`: all points form one outline. Filled by the even-odd rule.
    Polygon {
        points: Vec<[f64; 2]>,
        paths: Option<Vec<Vec<usize>>>,
        convexity: f64,
    },
    LinearExtrude(LinearExtrude),
    RotateExtrude(RotateExtrude),
}

/// `linear_extrude` with every parameter resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearExtrude {
    pub height: f64,
    pub center: bool,
    /// Degrees, clockwise seen from +Z (the top is rotated by −twist).
    pub twist: f64,
    /// Explicit `slices` if given.
    pub slices: Option<f64>,
    /// Scale of the top, per axis (clamped to ≥ 0).
    pub scale: [f64; 2],
    pub convexity: f64,
    pub facets: Facets,
}

/// `rotate_extrude` with every parameter resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct RotateExtrude {
    /// Degrees swept, in (−360, 360].
    pub angle: f64,
    /// Start angle in degrees (180 for a full revolution without `angle`, as OpenSCAD).
    pub start: f64,
    pub convexity: f64,
    pub facets: Facets,
}

/// One node of the evaluated tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub kind: NodeKind,
    pub children: Vec<Node>,
    pub modifiers: NodeModifiers,
    /// `$name = value` arguments given on the module call that made this node.
    pub attrs: Vec<(String, AttrValue)>,
    /// The source of each of `attrs` (same order), for errors about their values; empty
    /// for nodes built by hand.
    pub attr_spans: Vec<Span>,
    pub span: Span,
}

impl Node {
    pub fn new(kind: NodeKind, span: Span) -> Node {
        Node {
            kind,
            children: Vec::new(),
            modifiers: NodeModifiers::default(),
            attrs: Vec::new(),
            attr_spans: Vec::new(),
            span,
        }
    }

    pub fn with_children(mut self, children: Vec<Node>) -> Node {
        self.children = children;
        self
    }

    /// Number of nodes in this subtree.
    pub fn count(&self) -> usize {
        1 + self.children.iter().map(Node::count).sum::<usize>()
    }

    /// True for the 2D shapes `square circle polygon`.
    pub fn is_2d_primitive(&self) -> bool {
        matches!(
            self.kind,
            NodeKind::Square { .. } | NodeKind::Circle { .. } | NodeKind::Polygon { .. }
        )
    }
}

/// The evaluated model: the top-level nodes (OpenSCAD's root prints only its children),
/// and the scene statements, which are not geometry.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tree {
    pub roots: Vec<Node>,
    /// `light(...)`, `camera(...)` and the top-level `$vp*` assignments, in order.
    pub scene: Vec<SceneStatement>,
}

impl Tree {
    /// A tree of these nodes and no scene statements.
    pub fn new(roots: Vec<Node>) -> Tree {
        Tree {
            roots,
            scene: Vec::new(),
        }
    }

    pub fn count(&self) -> usize {
        self.roots.iter().map(Node::count).sum()
    }
}
