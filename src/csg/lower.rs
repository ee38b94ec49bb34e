//! Lowering: the evaluated [`Tree`] (OpenSCAD's node tree) → the [`LoweredTree`] the
//! consumers use (types and frames in [`super::lowered`]).
//!
//! Rules: `group render color union` and the top level are unions; nested unions and
//! nested intersections are flattened (so are a difference's first child that is a
//! difference, and unions subtracted by a difference); booleans with one child collapse;
//! `%` subtrees are dropped (they are not there at all, as in OpenSCAD's render); empty
//! subtrees are dropped (a zero size or radius, empty groups and extrusions, empty
//! polyhedra and polygons). An intersection with an empty child, or whose children's boxes
//! do not overlap, is empty; a difference with an empty first child is empty, and
//! subtrahends whose boxes miss the first child's box are dropped (regularized set
//! semantics: touching boxes do not overlap). Transforms are composed down to the leaves:
//! 3D leaves get the 3D part, 2D leaves the composition of each matrix's 2D part (x and y
//! rows and columns, as OpenSCAD applies matrices to 2D shapes); inside an extrusion the
//! 2D transforms start again from the extrusion's frame. Colour: the outermost valid
//! `color()` wins (OpenSCAD's preview rule); `$` attributes: the innermost wins.
//!
//! Errors ([`LowerError`], with the span of the offending node): a singular (relative
//! determinant below [`SINGULAR_REL_DET`]) or non-finite transform around non-empty
//! geometry; negative or non-finite sizes, radii, heights and points; 2D and 3D objects
//! mixed in one boolean; 3D objects under an extrusion; a `rotate_extrude` profile on
//! both sides of the axis. The traversal is iterative, so deep trees cannot overflow the
//! stack. This module knows nothing of files or the language.

use std::rc::Rc;

use glam::{DAffine2, DAffine3, DMat2, DMat3, DVec2, DVec3};

use super::bounds::{self, Aabb2, Aabb3};
pub use super::lowered::{
    LKind, LNode, Leaf, LeafId, LoweredTree, NodeId, PKind, PLeaf, PNode, Primitive, ProfileId,
    Root, Shape,
};
use super::{AttrValue, Matrix4, Node, NodeKind, Tree};
use crate::span::Span;
use build::{Op, build};

/// A transform whose determinant, relative to the cube (square in 2D) of its RMS
/// singular value, is below this is singular.
pub const SINGULAR_REL_DET: f64 = 1e-12;

/// Why a tree could not be lowered, with the span of the node at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct LowerError {
    pub message: String,
    pub span: Span,
    pub help: Option<String>,
}

impl LowerError {
    fn new(message: impl Into<String>, span: Span) -> LowerError {
        LowerError {
            message: message.into(),
            span,
            help: None,
        }
    }

    fn help(mut self, help: impl Into<String>) -> LowerError {
        self.help = Some(help.into());
        self
    }
}

/// Lowers an evaluated tree. See the module documentation for the rules.
pub fn lower(tree: &Tree) -> Result<LoweredTree, LowerError> {
    let mut lw = Lowerer {
        out: LoweredTree::empty(),
    };
    let span = match (tree.roots.first(), tree.roots.last()) {
        (Some(a), Some(b)) => a.span.to(b.span),
        _ => Span::default(),
    };
    let mut stack = vec![Frame {
        node: None,
        children: &tree.roots,
        next: 0,
        ctx: Ctx::root(),
        results: Vec::new(),
        bad3: None,
        bad2: None,
    }];
    loop {
        let top = stack.last_mut().expect("the root frame is popped last");
        if let Some(child) = top.children.get(top.next) {
            top.next += 1;
            if child.modifiers.background {
                top.results.push(Sub::Dropped);
                continue;
            }
            match lw.enter(child, &top.ctx)? {
                Enter::Done(sub) => top.results.push(sub),
                Enter::Push(frame) => stack.push(frame),
            }
            continue;
        }
        let frame = stack.pop().expect("non-empty stack");
        let sub = match stack.last() {
            Some(parent) => lw.finish(frame, &parent.ctx)?,
            None => lw.combine(Op::Union, frame.results, span, "the top level")?,
        };
        match stack.last_mut() {
            Some(parent) => parent.results.push(sub),
            None => {
                lw.out.root = match sub {
                    Sub::Solid(id) => Root::Solid(id),
                    Sub::Flat(id) => Root::Profile(id),
                    Sub::Empty | Sub::Dropped => Root::Empty,
                };
                return Ok(lw.out.compacted());
            }
        }
    }
}

/// The result of lowering a subtree.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sub {
    /// A `%` subtree: not there at all.
    Dropped,
    /// No geometry.
    Empty,
    Solid(NodeId),
    Flat(ProfileId),
}

/// What is inherited from the ancestors.
#[derive(Clone)]
struct Ctx {
    xf3: DAffine3,
    xf2: DAffine2,
    color: Option<[f64; 4]>,
    /// Sorted by name.
    attrs: Rc<Vec<(String, AttrValue)>>,
    highlight: bool,
    /// Inside this extrusion: 3D objects are errors.
    extrusion: Option<&'static str>,
}

impl Ctx {
    fn root() -> Ctx {
        Ctx {
            xf3: DAffine3::IDENTITY,
            xf2: DAffine2::IDENTITY,
            color: None,
            attrs: Rc::new(Vec::new()),
            highlight: false,
            extrusion: None,
        }
    }

    /// This context with a node's own colour, attributes and modifiers applied.
    fn with_node(&self, node: &Node) -> Ctx {
        let mut c = self.clone();
        if let NodeKind::Color(rgba) = &node.kind
            && c.color.is_none()
            && rgba.iter().all(|v| *v >= 0.0)
        {
            c.color = Some(rgba.map(|v| v.min(1.0)));
        }
        if !node.attrs.is_empty() {
            let attrs = Rc::make_mut(&mut c.attrs);
            for (name, value) in &node.attrs {
                match attrs.binary_search_by(|(n, _)| n.as_str().cmp(name)) {
                    Ok(i) => attrs[i].1 = value.clone(),
                    Err(i) => attrs.insert(i, (name.clone(), value.clone())),
                }
            }
        }
        c.highlight |= node.modifiers.highlight;
        c
    }
}

struct Frame<'a> {
    node: Option<&'a Node>,
    children: &'a [Node],
    next: usize,
    /// The context of the children.
    ctx: Ctx,
    results: Vec<Sub>,
    /// For a transform: why its 3D (2D) part cannot be applied.
    bad3: Option<String>,
    bad2: Option<String>,
}

/// A leaf is lowered at once; any other node gets a frame (moved straight onto the stack).
#[allow(clippy::large_enum_variant)]
enum Enter<'a> {
    Done(Sub),
    Push(Frame<'a>),
}

struct Lowerer {
    out: LoweredTree,
}

impl Lowerer {
    fn enter<'a>(&mut self, node: &'a Node, ctx: &Ctx) -> Result<Enter<'a>, LowerError> {
        let frame = |ctx: Ctx| Frame {
            node: Some(node),
            children: &node.children,
            next: 0,
            ctx,
            results: Vec::new(),
            bad3: None,
            bad2: None,
        };
        Ok(match &node.kind {
            NodeKind::Cube { .. }
            | NodeKind::Sphere { .. }
            | NodeKind::Cylinder { .. }
            | NodeKind::Polyhedron { .. } => {
                if let Some(ext) = ctx.extrusion {
                    return Err(inside_extrusion(node, ext));
                }
                Enter::Done(self.leaf3(node, &ctx.with_node(node))?)
            }
            NodeKind::Square { .. } | NodeKind::Circle { .. } | NodeKind::Polygon { .. } => {
                Enter::Done(self.leaf2(node, &ctx.with_node(node))?)
            }
            NodeKind::LinearExtrude(_) | NodeKind::RotateExtrude(_) => {
                if let Some(ext) = ctx.extrusion {
                    return Err(inside_extrusion(node, ext));
                }
                let mut c = ctx.with_node(node);
                c.xf2 = DAffine2::IDENTITY;
                c.extrusion = Some(kind_name(&node.kind));
                Enter::Push(frame(c))
            }
            NodeKind::Transform(m) => {
                let (m3, m2) = split_matrix(m);
                let bad3 = transform_problem3(&m3);
                let bad2 = transform_problem2(&m2);
                let mut c = ctx.with_node(node);
                if bad3.is_none() {
                    c.xf3 *= m3;
                }
                if bad2.is_none() {
                    c.xf2 *= m2;
                }
                let mut f = frame(c);
                f.bad3 = bad3;
                f.bad2 = bad2;
                Enter::Push(f)
            }
            NodeKind::Group
            | NodeKind::Union
            | NodeKind::Difference
            | NodeKind::Intersection
            | NodeKind::Render { .. }
            | NodeKind::Color(_) => Enter::Push(frame(ctx.with_node(node))),
        })
    }

    /// Builds a node from its children's results. `outer` is the context the node itself
    /// sits in.
    fn finish(&mut self, frame: Frame<'_>, outer: &Ctx) -> Result<Sub, LowerError> {
        let node = frame.node.expect("only the root frame has no node");
        let name = format!("{}()", kind_name(&node.kind));
        let op = match node.kind {
            NodeKind::Intersection => Op::Intersection,
            NodeKind::Difference => Op::Difference,
            _ => Op::Union,
        };
        let sub = self.combine(op, frame.results, node.span, &name)?;
        match &node.kind {
            NodeKind::Transform(_) => {
                let bad = match sub {
                    Sub::Solid(_) => frame.bad3,
                    Sub::Flat(_) => frame.bad2,
                    _ => None,
                };
                if let Some(why) = bad {
                    return Err(LowerError::new(format!("{why} around non-empty geometry"), node.span)
                        .help("a scale of 0 (or a matrix that flattens space) leaves no solid; remove the object or fix the matrix"));
                }
                Ok(sub)
            }
            NodeKind::LinearExtrude(_) | NodeKind::RotateExtrude(_) => match sub {
                Sub::Flat(profile) => self.extrusion(node, profile, &outer.with_node(node)),
                _ => Ok(Sub::Empty),
            },
            _ => Ok(sub),
        }
    }

    /// Applies a boolean to the children's results (checking that dimensions agree).
    fn combine(
        &mut self,
        op: Op,
        results: Vec<Sub>,
        span: Span,
        what: &str,
    ) -> Result<Sub, LowerError> {
        let live: Vec<Sub> = results.into_iter().filter(|s| *s != Sub::Dropped).collect();
        let mut dim: Option<bool> = None; // Some(true) = 3D
        for s in &live {
            let d = match s {
                Sub::Solid(_) => true,
                Sub::Flat(_) => false,
                _ => continue,
            };
            match dim {
                None => dim = Some(d),
                Some(d0) if d0 != d => {
                    let span = match s {
                        Sub::Solid(id) => self.out.node(*id).span,
                        Sub::Flat(id) => self.out.profile(*id).span,
                        _ => span,
                    };
                    let (this, other) = if d { ("3D", "2D") } else { ("2D", "3D") };
                    return Err(LowerError::new(
                        format!("a {this} object is mixed with {other} objects in {what}"),
                        span,
                    )
                    .help("2D shapes become solids only under linear_extrude or rotate_extrude"));
                }
                _ => {}
            }
        }
        let empty_kills = match op {
            Op::Union => false,
            Op::Intersection => live.is_empty() || live.contains(&Sub::Empty),
            Op::Difference => live.first().is_none_or(|s| *s == Sub::Empty),
        };
        if empty_kills {
            return Ok(Sub::Empty);
        }
        let mut solids = Vec::new();
        let mut flats = Vec::new();
        for s in live {
            match s {
                Sub::Solid(id) => solids.push(id),
                Sub::Flat(id) => flats.push(id),
                _ => {}
            }
        }
        Ok(if dim == Some(false) {
            build(&mut self.out.profiles, op, flats, span).map_or(Sub::Empty, Sub::Flat)
        } else {
            build(&mut self.out.nodes, op, solids, span).map_or(Sub::Empty, Sub::Solid)
        })
    }

    fn leaf3(&mut self, node: &Node, ctx: &Ctx) -> Result<Sub, LowerError> {
        let span = node.span;
        let name = kind_name(&node.kind);
        let (primitive, local) = match &node.kind {
            NodeKind::Cube { size, center } => {
                if !check_sizes(size, "size", name, span)? {
                    return Ok(Sub::Empty);
                }
                let s = DVec3::from(*size);
                let shift = if *center { DVec3::ZERO } else { s * 0.5 };
                (
                    Primitive::Box { size: s },
                    DAffine3::from_translation(shift),
                )
            }
            NodeKind::Sphere { r, .. } => {
                if !check_sizes(&[*r], "r", name, span)? {
                    return Ok(Sub::Empty);
                }
                (Primitive::Sphere { r: *r }, DAffine3::IDENTITY)
            }
            NodeKind::Cylinder {
                h, r1, r2, center, ..
            } => {
                let h_ok = check_sizes(&[*h], "h", name, span)?;
                let r1_ok = check_sizes(&[*r1], "r1", name, span)?;
                let r2_ok = check_sizes(&[*r2], "r2", name, span)?;
                if !h_ok || (!r1_ok && !r2_ok) {
                    return Ok(Sub::Empty);
                }
                let shift = if *center { -0.5 * h } else { 0.0 };
                (
                    Primitive::Cylinder {
                        h: *h,
                        r1: *r1,
                        r2: *r2,
                    },
                    DAffine3::from_translation(DVec3::new(0.0, 0.0, shift)),
                )
            }
            NodeKind::Polyhedron { points, faces, .. } => {
                let pts: Vec<DVec3> = points.iter().map(|p| DVec3::from(*p)).collect();
                if let Some(i) = pts.iter().position(|p| !p.is_finite()) {
                    return Err(LowerError::new(
                        format!("polyhedron point {i} is not finite: {:?}", points[i]),
                        span,
                    ));
                }
                let n = pts.len();
                let mut out_faces = Vec::with_capacity(faces.len());
                for (fi, face) in faces.iter().enumerate() {
                    if let Some(&bad) = face.iter().find(|&&i| i >= n || i > u32::MAX as usize) {
                        return Err(LowerError::new(
                            format!(
                                "polyhedron face {fi} refers to point {bad}, but there are only {n} points"
                            ),
                            span,
                        ));
                    }
                    if face.len() >= 3 {
                        out_faces.push(face.iter().rev().map(|&i| i as u32).collect::<Vec<u32>>());
                    }
                }
                if out_faces.is_empty() {
                    return Ok(Sub::Empty);
                }
                (
                    Primitive::Polyhedron {
                        points: pts,
                        faces: out_faces,
                    },
                    DAffine3::IDENTITY,
                )
            }
            _ => unreachable!("leaf3 is called for 3D primitives only"),
        };
        self.push_leaf(primitive, ctx.xf3 * local, ctx, span)
    }

    fn push_leaf(
        &mut self,
        primitive: Primitive,
        w: DAffine3,
        ctx: &Ctx,
        span: Span,
    ) -> Result<Sub, LowerError> {
        if let Some(why) = transform_problem3(&w) {
            return Err(LowerError::new(
                format!("{why} (the composed transform of this object)"),
                span,
            ));
        }
        let bbox = match &primitive {
            Primitive::Sphere { r } => bounds::sphere_bounds(*r, &w),
            Primitive::Box { size } => Aabb3::new(-0.5 * *size, 0.5 * *size).transformed(&w),
            Primitive::Cylinder { h, r1, r2 } => bounds::frustum_bounds(0.0, *h, *r1, *r2, &w),
            Primitive::Polyhedron { points, faces } => Aabb3::from_points(
                faces
                    .iter()
                    .flatten()
                    .map(|&i| w.transform_point3(points[i as usize])),
            ),
            Primitive::LinearExtrude {
                height,
                twist,
                scale,
                profile,
                ..
            } => {
                let pb = self.out.profile(*profile).bbox;
                if *twist == 0.0 {
                    let rect = |b: Aabb2, z: f64| {
                        Aabb3::new(b.min.extend(z), b.max.extend(z)).transformed(&w)
                    };
                    let top = Aabb2::new(pb.min * *scale, pb.max * *scale);
                    rect(pb, 0.0).union(&rect(top, *height))
                } else {
                    let r = pb.corners().iter().map(|c| c.length()).fold(0.0, f64::max);
                    bounds::frustum_bounds(0.0, *height, r, r * scale.max_element(), &w)
                }
            }
            Primitive::RotateExtrude { angle, profile } => {
                let pb = self.out.profile(*profile).bbox;
                let (rmin, rmax) = (pb.min.x.max(0.0), pb.max.x.max(0.0));
                let full = bounds::frustum_bounds(pb.min.y, pb.max.y, rmax, rmax, &w);
                if *angle >= 360.0 {
                    full
                } else {
                    let s = bounds::sector_bounds(rmin, rmax, *angle);
                    let local = Aabb3::new(s.min.extend(pb.min.y), s.max.extend(pb.max.y));
                    local.transformed(&w).intersection(&full)
                }
            }
        };
        let node = NodeId(self.out.nodes.len() as u32);
        let leaf = LeafId(self.out.leaves.len() as u32);
        self.out.leaves.push(Leaf {
            primitive,
            world_from_local: w,
            local_from_world: w.inverse(),
            mirrored: w.matrix3.determinant() < 0.0,
            color: ctx.color,
            attrs: ctx.attrs.as_ref().clone(),
            highlight: ctx.highlight,
            bbox,
            node,
            span,
        });
        self.out.nodes.push(LNode {
            kind: LKind::Leaf(leaf),
            bbox,
            span,
        });
        Ok(Sub::Solid(node))
    }

    fn extrusion(&mut self, node: &Node, profile: ProfileId, ctx: &Ctx) -> Result<Sub, LowerError> {
        let span = node.span;
        match &node.kind {
            NodeKind::LinearExtrude(le) => {
                if !check_sizes(&[le.height], "height", "linear_extrude", span)? {
                    return Ok(Sub::Empty);
                }
                if !le.twist.is_finite() {
                    return Err(LowerError::new(
                        format!("linear_extrude twist is not finite: {}", le.twist),
                        span,
                    ));
                }
                check_sizes(&le.scale, "scale", "linear_extrude", span)?;
                let slices = le
                    .slices
                    .filter(|s| s.is_finite() && *s >= 1.0)
                    .map(|s| s.min(u32::MAX as f64) as u32);
                let shift = if le.center { -0.5 * le.height } else { 0.0 };
                let primitive = Primitive::LinearExtrude {
                    height: le.height,
                    twist: le.twist,
                    scale: DVec2::from(le.scale),
                    slices,
                    profile,
                };
                let w = ctx.xf3 * DAffine3::from_translation(DVec3::new(0.0, 0.0, shift));
                self.push_leaf(primitive, w, ctx, span)
            }
            NodeKind::RotateExtrude(re) => {
                if !re.angle.is_finite() || !re.start.is_finite() {
                    return Err(LowerError::new(
                        format!(
                            "rotate_extrude angle is not finite: angle = {}, start = {}",
                            re.angle, re.start
                        ),
                        span,
                    ));
                }
                let (mut angle, mut start) = (re.angle, re.start);
                if angle == 0.0 {
                    return Ok(Sub::Empty);
                }
                if angle > 360.0 || angle <= -360.0 {
                    angle = 360.0;
                }
                if angle < 0.0 {
                    start += angle;
                    angle = -angle;
                }
                let pb = self.out.profile(profile).bbox;
                let tol = 1e-12 * pb.magnitude();
                let mut turn = if angle >= 360.0 { 0.0 } else { start };
                if pb.min.x < -tol {
                    if pb.max.x > tol {
                        return Err(LowerError::new(
                            format!(
                                "the rotate_extrude profile lies on both sides of the axis (x from {} to {})",
                                pb.min.x, pb.max.x
                            ),
                            span,
                        )
                        .help("all points of a rotate_extrude profile must have the same sign of x"));
                    }
                    self.mirror_profile_x(profile);
                    turn += 180.0;
                }
                let (s, c) = bounds::sin_cos_degrees(turn);
                let rz = DAffine3::from_mat3(DMat3::from_cols(
                    DVec3::new(c, s, 0.0),
                    DVec3::new(-s, c, 0.0),
                    DVec3::Z,
                ));
                self.push_leaf(
                    Primitive::RotateExtrude { angle, profile },
                    ctx.xf3 * rz,
                    ctx,
                    span,
                )
            }
            _ => unreachable!("extrusion is called for extrusions only"),
        }
    }

    /// Mirrors a lowered profile subtree in place through the y axis (x → −x).
    fn mirror_profile_x(&mut self, root: ProfileId) {
        let mx = DAffine2::from_mat2(DMat2::from_diagonal(DVec2::new(-1.0, 1.0)));
        let mut stack = vec![root];
        while let Some(id) = stack.pop() {
            stack.extend_from_slice(self.out.profile_children(id));
            let n = &mut self.out.profiles[id.0 as usize];
            let b = n.bbox;
            n.bbox = Aabb2::new(DVec2::new(-b.max.x, b.min.y), DVec2::new(-b.min.x, b.max.y));
            if let PKind::Leaf(l) = &mut n.kind {
                l.profile_from_local = mx * l.profile_from_local;
                l.local_from_profile *= mx;
                l.mirrored = !l.mirrored;
            }
        }
    }

    fn leaf2(&mut self, node: &Node, ctx: &Ctx) -> Result<Sub, LowerError> {
        let span = node.span;
        let name = kind_name(&node.kind);
        let (shape, local) = match &node.kind {
            NodeKind::Square { size, center } => {
                if !check_sizes(size, "size", name, span)? {
                    return Ok(Sub::Empty);
                }
                let s = DVec2::from(*size);
                let shift = if *center { DVec2::ZERO } else { s * 0.5 };
                (Shape::Square { size: s }, DAffine2::from_translation(shift))
            }
            NodeKind::Circle { r, .. } => {
                if !check_sizes(&[*r], "r", name, span)? {
                    return Ok(Sub::Empty);
                }
                (Shape::Circle { r: *r }, DAffine2::IDENTITY)
            }
            NodeKind::Polygon { points, paths, .. } => {
                if let Some(i) = points
                    .iter()
                    .position(|p| !(p[0].is_finite() && p[1].is_finite()))
                {
                    return Err(LowerError::new(
                        format!("polygon point {i} is not finite: {:?}", points[i]),
                        span,
                    ));
                }
                let all: Vec<usize>;
                let paths: Vec<&[usize]> = match paths {
                    Some(p) if !p.is_empty() => p.iter().map(Vec::as_slice).collect(),
                    _ => {
                        all = (0..points.len()).collect();
                        vec![&all]
                    }
                };
                let mut outlines = Vec::new();
                for (pi, path) in paths.iter().enumerate() {
                    if let Some(&bad) = path.iter().find(|&&i| i >= points.len()) {
                        return Err(LowerError::new(
                            format!(
                                "polygon path {pi} refers to point {bad}, but there are only {} points",
                                points.len()
                            ),
                            span,
                        ));
                    }
                    if path.len() >= 3 {
                        outlines.push(
                            path.iter()
                                .map(|&i| DVec2::from(points[i]))
                                .collect::<Vec<_>>(),
                        );
                    }
                }
                if outlines.is_empty() {
                    return Ok(Sub::Empty);
                }
                (Shape::Polygon { outlines }, DAffine2::IDENTITY)
            }
            _ => unreachable!("leaf2 is called for 2D primitives only"),
        };
        let w = ctx.xf2 * local;
        if let Some(why) = transform_problem2(&w) {
            return Err(LowerError::new(
                format!("{why} (the composed 2D transform of this object)"),
                span,
            ));
        }
        let bbox = match &shape {
            Shape::Square { size } => Aabb2::new(-0.5 * *size, 0.5 * *size).transformed(&w),
            Shape::Circle { r } => bounds::circle_bounds(*r, &w),
            Shape::Polygon { outlines } => {
                Aabb2::from_points(outlines.iter().flatten().map(|p| w.transform_point2(*p)))
            }
        };
        let id = ProfileId(self.out.profiles.len() as u32);
        self.out.profiles.push(PNode {
            kind: PKind::Leaf(PLeaf {
                shape,
                profile_from_local: w,
                local_from_profile: w.inverse(),
                mirrored: w.matrix2.determinant() < 0.0,
                color: ctx.color,
            }),
            bbox,
            span,
        });
        Ok(Sub::Flat(id))
    }
}

/// Checks sizes: an error if any is negative or not finite; `Ok(false)` if any is 0.
fn check_sizes(values: &[f64], what: &str, name: &str, span: Span) -> Result<bool, LowerError> {
    let shown = || {
        if values.len() == 1 {
            format!("{}", values[0])
        } else {
            format!("{values:?}")
        }
    };
    if values.iter().any(|v| !v.is_finite()) {
        return Err(LowerError::new(
            format!("{name} {what} is not finite: {}", shown()),
            span,
        ));
    }
    if values.iter().any(|v| *v < 0.0) {
        return Err(
            LowerError::new(format!("{name} {what} is negative: {}", shown()), span)
                .help("OpenSCAD silently makes no geometry here; use a size of 0 or more"),
        );
    }
    Ok(values.iter().all(|v| *v > 0.0))
}

fn inside_extrusion(node: &Node, extrusion: &str) -> LowerError {
    LowerError::new(
        format!(
            "{} is a 3D object inside {extrusion}",
            kind_name(&node.kind)
        ),
        node.span,
    )
    .help("an extrusion takes 2D shapes (square, circle, polygon) only")
}

/// The 3D part (affine; the bottom row is ignored) and the 2D part of a row-major matrix.
fn split_matrix(m: &Matrix4) -> (DAffine3, DAffine2) {
    let m3 = DAffine3 {
        matrix3: DMat3::from_cols(
            DVec3::new(m[0][0], m[1][0], m[2][0]),
            DVec3::new(m[0][1], m[1][1], m[2][1]),
            DVec3::new(m[0][2], m[1][2], m[2][2]),
        ),
        translation: DVec3::new(m[0][3], m[1][3], m[2][3]),
    };
    let m2 = DAffine2 {
        matrix2: DMat2::from_cols(DVec2::new(m[0][0], m[1][0]), DVec2::new(m[0][1], m[1][1])),
        translation: DVec2::new(m[0][3], m[1][3]),
    };
    (m3, m2)
}

/// Why a 3D transform cannot be applied (non-finite or singular), if it cannot.
pub fn transform_problem3(m: &DAffine3) -> Option<String> {
    let a = m.matrix3;
    let entries = a.to_cols_array();
    if !(entries.iter().all(|v| v.is_finite()) && m.translation.is_finite()) {
        return Some("the transform has non-finite entries".into());
    }
    let s = (entries.iter().map(|v| v * v).sum::<f64>() / 3.0).sqrt();
    let det = a.determinant();
    if s == 0.0
        || det.abs().partial_cmp(&(SINGULAR_REL_DET * s * s * s))
            != Some(std::cmp::Ordering::Greater)
    {
        return Some(format!("the transform is singular (determinant {det:e})"));
    }
    None
}

/// Why a 2D transform cannot be applied (non-finite or singular), if it cannot.
pub fn transform_problem2(m: &DAffine2) -> Option<String> {
    let entries = m.matrix2.to_cols_array();
    if !(entries.iter().all(|v| v.is_finite()) && m.translation.is_finite()) {
        return Some("the 2D transform has non-finite entries".into());
    }
    let s2 = entries.iter().map(|v| v * v).sum::<f64>() / 2.0;
    let det = m.matrix2.determinant();
    if s2 == 0.0
        || det.abs().partial_cmp(&(SINGULAR_REL_DET * s2)) != Some(std::cmp::Ordering::Greater)
    {
        return Some(format!(
            "the 2D transform is singular (determinant {det:e})"
        ));
    }
    None
}

/// The OpenSCAD module name of a node.
pub fn kind_name(kind: &NodeKind) -> &'static str {
    match kind {
        NodeKind::Group => "group",
        NodeKind::Union => "union",
        NodeKind::Difference => "difference",
        NodeKind::Intersection => "intersection",
        NodeKind::Render { .. } => "render",
        NodeKind::Transform(_) => "multmatrix",
        NodeKind::Color(_) => "color",
        NodeKind::Cube { .. } => "cube",
        NodeKind::Sphere { .. } => "sphere",
        NodeKind::Cylinder { .. } => "cylinder",
        NodeKind::Polyhedron { .. } => "polyhedron",
        NodeKind::Square { .. } => "square",
        NodeKind::Circle { .. } => "circle",
        NodeKind::Polygon { .. } => "polygon",
        NodeKind::LinearExtrude(_) => "linear_extrude",
        NodeKind::RotateExtrude(_) => "rotate_extrude",
    }
}

mod build;
#[cfg(test)]
mod tests;
