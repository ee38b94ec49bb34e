//! Everything the integrators ask of the scene: the first thing a ray meets (a solid's
//! surface or an area light), shadow tests, and the media a ray travels through.
//!
//! Rays in air use one [`Tracer`] over the whole tree. A ray inside glass must see
//! surfaces the whole solid's regularised union hides (a glass object touching another, or
//! nested in one), so when the scene has glass the top-level objects are also traced
//! separately: every top-level child (of the root union) that holds glass gets its own
//! tracer, and all other children share one. Inside glass the ray asks each of these and
//! takes the nearest crossing, gathering every crossing within the leaving window of it
//! (touching faces are one interface). A stack of the objects the ray is inside names the
//! media on both sides of each interface ([`Medium`]); the most recently entered object is
//! the medium (Schmidt & Budge, "Simple Nested Dielectrics in Ray Traced Images", 2002).
//!
//! Leaving surfaces uses the kernel's [`Tracer::leaving`] (by leaf id and a scale-aware
//! window), never a fixed epsilon. Area lights are not solids: they are intersected here,
//! analytically, and block shadow rays to other lights.
//!
//! Knows the lowered tree, `trace`, `scene` and the lights; nothing of integrators.

use glam::DVec3;

use crate::csg::lowered::{LKind, LNode, LeafId, LoweredTree, Primitive, Root};
use crate::scene::{Material, Scene};
use crate::trace::{Hit, Leaving, Ray, TraceError, Tracer};

use super::lights::{Emitter, LightError, LightHit, studio_rig};
use super::optics::beer_transmittance;

/// More glass objects than this are traced as one (nested and touching glass then merge).
pub const MAX_GLASS_OBJECTS: usize = 64;
/// Nesting depth of media tracked.
const MAX_MEDIA: usize = 8;

/// The per-object trees (module docs), built before the [`World`] that borrows them.
#[derive(Debug, Default)]
pub struct ObjectTrees {
    trees: Vec<LoweredTree>,
    /// Object of every leaf.
    leaf_object: Vec<u32>,
    /// Too many glass objects: media are not separated.
    pub merged: bool,
}

impl ObjectTrees {
    /// Splits the tree's top-level objects when any leaf is glass (else builds nothing).
    pub fn split(tree: &LoweredTree, materials: &[Material]) -> ObjectTrees {
        let is_glass = |l: usize| matches!(materials.get(l), Some(Material::Glass { .. }));
        let Some(root) = tree.solid_root() else {
            return ObjectTrees::default();
        };
        if !(0..tree.leaves.len()).any(is_glass) {
            return ObjectTrees::default();
        }
        let children: Vec<_> = match &tree.node(root).kind {
            LKind::Union(c) => c.clone(),
            _ => vec![root],
        };
        let mut glass = Vec::new();
        let mut rest = Vec::new();
        let mut leaves_of = Vec::new();
        for &c in &children {
            let mut leaves = Vec::new();
            collect_leaves(tree, c, &mut leaves);
            if leaves.iter().any(|l| is_glass(l.0 as usize)) {
                glass.push(c);
            } else {
                rest.push(c);
            }
            leaves_of.push((c, leaves));
        }
        if glass.len() > MAX_GLASS_OBJECTS {
            return ObjectTrees {
                merged: true,
                ..ObjectTrees::default()
            };
        }
        let mut leaf_object = vec![0u32; tree.leaves.len()];
        let mut trees = Vec::new();
        let mut groups: Vec<Vec<_>> = glass.iter().map(|&g| vec![g]).collect();
        if !rest.is_empty() {
            groups.push(rest);
        }
        for (oi, group) in groups.iter().enumerate() {
            let mut member = vec![false; tree.leaves.len()];
            for (c, leaves) in &leaves_of {
                if group.contains(c) {
                    for l in leaves {
                        member[l.0 as usize] = true;
                        leaf_object[l.0 as usize] = oi as u32;
                    }
                }
            }
            trees.push(object_tree(tree, group, &member));
        }
        ObjectTrees {
            trees,
            leaf_object,
            merged: false,
        }
    }
}

fn collect_leaves(tree: &LoweredTree, id: crate::csg::lowered::NodeId, out: &mut Vec<LeafId>) {
    match &tree.node(id).kind {
        LKind::Leaf(l) => out.push(*l),
        LKind::Union(c) | LKind::Intersection(c) | LKind::Difference(c) => {
            for &k in c {
                collect_leaves(tree, k, out);
            }
        }
    }
}

/// A copy of the tree whose root is `group` (one node, or a new union of several); leaves
/// outside it become unit spheres and unreachable nodes single leaves, so building its
/// tracer costs nothing for them.
fn object_tree(
    tree: &LoweredTree,
    group: &[crate::csg::lowered::NodeId],
    member: &[bool],
) -> LoweredTree {
    let mut t = tree.clone();
    let keep_leaf = group
        .iter()
        .find_map(|&g| {
            let mut l = Vec::new();
            collect_leaves(tree, g, &mut l);
            l.first().copied()
        })
        .unwrap_or(LeafId(0));
    for (i, leaf) in t.leaves.iter_mut().enumerate() {
        if !member[i] {
            leaf.primitive = Primitive::Sphere { r: 1.0 };
        }
    }
    let mut reach = vec![false; t.nodes.len()];
    let mut stack: Vec<_> = group.to_vec();
    while let Some(n) = stack.pop() {
        reach[n.0 as usize] = true;
        if let LKind::Union(c) | LKind::Intersection(c) | LKind::Difference(c) = &tree.node(n).kind
        {
            stack.extend_from_slice(c);
        }
    }
    for (i, node) in t.nodes.iter_mut().enumerate() {
        if !reach[i] {
            node.kind = LKind::Leaf(keep_leaf);
        }
    }
    t.root = if group.len() == 1 {
        Root::Solid(group[0])
    } else {
        let bbox = group.iter().fold(crate::csg::bounds::Aabb3::EMPTY, |b, g| {
            b.union(&tree.node(*g).bbox)
        });
        t.nodes.push(LNode {
            kind: LKind::Union(group.to_vec()),
            bbox,
            span: tree.node(group[0]).span,
        });
        Root::Solid(crate::csg::lowered::NodeId(t.nodes.len() as u32 - 1))
    };
    t
}

/// The objects a ray is inside, innermost last.
#[derive(Debug, Clone, Copy, Default)]
pub struct Medium {
    entries: [(u32, u32); MAX_MEDIA],
    len: u8,
}

impl Medium {
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The leaf whose glass fills the innermost object.
    pub fn top_leaf(&self) -> Option<u32> {
        (self.len > 0).then(|| self.entries[self.len as usize - 1].1)
    }

    fn contains(&self, object: u32) -> bool {
        self.entries[..self.len as usize]
            .iter()
            .any(|e| e.0 == object)
    }

    fn push(&mut self, object: u32, leaf: u32) {
        if (self.len as usize) < MAX_MEDIA && !self.contains(object) {
            self.entries[self.len as usize] = (object, leaf);
            self.len += 1;
        }
    }

    fn remove(&mut self, object: u32) {
        let n = self.len as usize;
        if let Some(i) = self.entries[..n].iter().position(|e| e.0 == object) {
            self.entries.copy_within(i + 1..n, i);
            self.len -= 1;
        }
    }
}

/// A ray to trace: from a camera, or leaving a surface.
#[derive(Debug, Clone, Copy)]
pub struct TraceRay {
    /// Unit direction, so `t` is a distance.
    pub ray: Ray,
    pub leaving: Option<Leaving>,
}

/// What a ray meets first.
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)] // Copied by value on the stack, never stored.
pub enum Event {
    /// A solid's surface; `others` are crossings of other objects at the same place.
    Surface {
        hit: Hit,
        object: u32,
        others: [Option<(Hit, u32)>; 3],
    },
    /// An area light, by index into [`World::emitters`].
    Light {
        light: usize,
        hit: LightHit,
    },
    Miss,
}

/// How a surface event acts on the ray (from [`World::resolve`]).
#[derive(Debug, Clone, Copy)]
pub enum Resolved {
    /// An opaque surface: shade this hit with its leaf's material.
    Opaque(Hit),
    /// A glass interface: index `n1` on the ray's side, `n2` beyond; `after` is the medium
    /// once through.
    Interface {
        hit: Hit,
        n1: f64,
        n2: f64,
        after: Medium,
    },
}

/// A hit, its object, and other objects' crossings at the same place.
type ObjectHit = (Hit, u32, [Option<(Hit, u32)>; 3]);

/// The scene as the integrators see it.
pub struct World<'a> {
    pub tracer: Tracer<'a>,
    objects: Vec<Tracer<'a>>,
    leaf_object: &'a [u32],
    pub materials: Vec<Material>,
    pub emitters: Vec<Emitter>,
    pub has_glass: bool,
    /// Glass objects could not be separated (see [`ObjectTrees::merged`]).
    pub media_merged: bool,
}

/// Why a world cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    #[error(transparent)]
    Trace(#[from] TraceError),
    #[error(transparent)]
    Light(#[from] LightError),
    #[error("the scene has {materials} materials for {leaves} primitives")]
    Materials { materials: usize, leaves: usize },
}

impl<'a> World<'a> {
    pub fn new(
        tree: &'a LoweredTree,
        objects: &'a ObjectTrees,
        scene: &Scene,
    ) -> Result<World<'a>, WorldError> {
        if scene.materials.len() != tree.leaves.len() {
            return Err(WorldError::Materials {
                materials: scene.materials.len(),
                leaves: tree.leaves.len(),
            });
        }
        let tracer = Tracer::new(tree)?;
        let object_tracers = objects
            .trees
            .iter()
            .map(Tracer::new)
            .collect::<Result<Vec<_>, _>>()?;
        let lights = if scene.default_lights {
            studio_rig(&tree.bbox().unwrap_or(crate::csg::bounds::Aabb3::EMPTY))
        } else {
            scene.lights.clone()
        };
        let emitters = lights
            .iter()
            .enumerate()
            .map(|(i, l)| Emitter::from_light(i, l))
            .collect::<Result<Vec<_>, _>>()?;
        let has_glass = scene
            .materials
            .iter()
            .any(|m| matches!(m, Material::Glass { .. }));
        Ok(World {
            tracer,
            objects: object_tracers,
            leaf_object: &objects.leaf_object,
            materials: scene.materials.clone(),
            emitters,
            has_glass,
            media_merged: objects.merged,
        })
    }

    pub fn material(&self, leaf: LeafId) -> &Material {
        &self.materials[leaf.0 as usize]
    }

    /// A ray leaving `hit` in direction `dir` (unit).
    pub fn leave(&self, hit: &Hit, dir: DVec3) -> TraceRay {
        let leaving = self.tracer.leaving(hit, dir);
        TraceRay {
            ray: leaving.ray,
            leaving: Some(leaving),
        }
    }

    /// A ray from a point not on a surface (the camera).
    pub fn camera_ray(&self, ray: Ray) -> TraceRay {
        TraceRay { ray, leaving: None }
    }

    /// The first surface or area light along the ray, inside `medium`.
    pub fn intersect(&self, r: &TraceRay, medium: &Medium) -> Event {
        let surface = if medium.is_empty() || self.objects.is_empty() {
            self.closest(&self.tracer, r, f64::INFINITY)
                .map(|h| (h, self.object_of(h.leaf), [None; 3]))
        } else {
            self.closest_of_objects(r)
        };
        let t_max = surface.map_or(f64::INFINITY, |s| s.0.t);
        let mut light: Option<(usize, LightHit)> = None;
        for (i, e) in self.emitters.iter().enumerate() {
            let limit = light.map_or(t_max, |l| l.1.t);
            if let Some(h) = e.intersect(&r.ray, 0.0, limit) {
                light = Some((i, h));
            }
        }
        match (light, surface) {
            (Some((light, hit)), _) => Event::Light { light, hit },
            (None, Some((hit, object, others))) => Event::Surface {
                hit,
                object,
                others,
            },
            (None, None) => Event::Miss,
        }
    }

    fn object_of(&self, leaf: LeafId) -> u32 {
        self.leaf_object.get(leaf.0 as usize).copied().unwrap_or(0)
    }

    fn closest(&self, tracer: &Tracer, r: &TraceRay, t_max: f64) -> Option<Hit> {
        match &r.leaving {
            Some(l) => tracer.closest_hit_leaving(l, t_max),
            None => tracer.closest_hit(&r.ray, 0.0, t_max),
        }
    }

    /// The nearest crossing over the separate objects, with the others at the same place.
    fn closest_of_objects(&self, r: &TraceRay) -> Option<ObjectHit> {
        let mut hits: [Option<(Hit, u32)>; 8] = [None; 8];
        let mut n = 0;
        let mut best: Option<(Hit, u32)> = None;
        for (oi, tracer) in self.objects.iter().enumerate() {
            let limit = best.map_or(f64::INFINITY, |b| b.0.t + self.same_place(r, &b.0));
            if let Some(h) = self.closest(tracer, r, limit) {
                if n < hits.len() {
                    hits[n] = Some((h, oi as u32));
                    n += 1;
                }
                if best.is_none_or(|b| h.t < b.0.t) {
                    best = Some((h, oi as u32));
                }
            }
        }
        let (hit, object) = best?;
        let window = self.same_place(r, &hit);
        let mut others = [None; 3];
        let mut k = 0;
        for (h, o) in hits[..n].iter().flatten() {
            if *o != object && h.t - hit.t <= window && k < others.len() {
                others[k] = Some((*h, *o));
                k += 1;
            }
        }
        Some((hit, object, others))
    }

    /// Crossings this close beyond a hit are the same interface: the kernel's window for
    /// other leaves of a ray leaving that hit.
    fn same_place(&self, r: &TraceRay, hit: &Hit) -> f64 {
        let l = self.tracer.leaving(hit, r.ray.dir);
        l.window_other
    }

    /// How a surface event acts on a ray in `medium` (module docs).
    pub fn resolve(&self, medium: &Medium, event: &Event) -> Option<Resolved> {
        let Event::Surface {
            hit,
            object,
            others,
        } = event
        else {
            return None;
        };
        let all = std::iter::once((*hit, *object)).chain(others.iter().flatten().copied());
        let is_glass = |h: &Hit| matches!(self.material(h.leaf), Material::Glass { .. });
        // An opaque surface anywhere at this place is what the ray sees.
        if let Some((h, _)) = all.clone().find(|(h, _)| h.entering && !is_glass(h)) {
            return Some(Resolved::Opaque(h));
        }
        if !is_glass(hit) {
            return Some(Resolved::Opaque(*hit));
        }
        let mut after = *medium;
        let mut n1 = self.ior_of(medium);
        for (h, o) in all {
            if h.entering {
                if is_glass(&h) {
                    after.push(o, h.leaf.0);
                }
            } else if after.contains(o) {
                after.remove(o);
            } else if medium.is_empty() && is_glass(&h) {
                // Started inside glass (say a camera in a glass block): leaving it.
                n1 = self.ior_of_leaf(h.leaf.0);
            }
        }
        Some(Resolved::Interface {
            hit: *hit,
            n1,
            n2: self.ior_of(&after),
            after,
        })
    }

    fn ior_of(&self, medium: &Medium) -> f64 {
        medium.top_leaf().map_or(1.0, |l| self.ior_of_leaf(l))
    }

    fn ior_of_leaf(&self, leaf: u32) -> f64 {
        match self.materials.get(leaf as usize) {
            Some(Material::Glass { ior, .. }) => *ior,
            _ => 1.0,
        }
    }

    /// Beer–Lambert transmittance over `distance` inside `medium`.
    pub fn transmittance(&self, medium: &Medium, distance: f64) -> DVec3 {
        match medium
            .top_leaf()
            .and_then(|l| self.materials.get(l as usize))
        {
            Some(Material::Glass {
                absorption,
                absorption_distance,
                ..
            }) if *absorption != DVec3::ONE => {
                beer_transmittance(*absorption, *absorption_distance, distance)
            }
            _ => DVec3::ONE,
        }
    }

    /// Is the segment from `hit` toward `dir` (unit) blocked before `distance`? Solids
    /// (glass included: shadows behind glass are black here) and area lights other than
    /// `light` block it.
    pub fn occluded(&self, hit: &Hit, dir: DVec3, distance: f64, light: usize) -> bool {
        let l = self.tracer.leaving(hit, dir);
        let far = distance * (1.0 - 1e-9);
        for (i, e) in self.emitters.iter().enumerate() {
            if i != light && !e.is_delta() && e.intersect(&l.ray, 0.0, far).is_some() {
                return true;
            }
        }
        self.tracer.occluded_leaving(&l, far)
    }
}
