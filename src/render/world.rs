//! Everything the integrators ask of the scene: the first thing a ray meets (a solid's
//! surface or an area light), shadow tests, and the media a ray travels through.
//!
//! Every top-level object (child of the root union) is traced by a tracer of its own,
//! nearest box first: up to [`FLAT_OBJECTS`] objects by testing every box and sorting the
//! entries (cheaper than a hierarchy for a room of a few walls), over a BVH of the objects'
//! boxes beyond. A ray leaving a convex object ([`Tracer::is_convex`]) outward cannot meet
//! it again, so that object is not asked (nor, for a shadow ray, tested). Two reasons: a ray leaving a surface
//! starts inside the root union's box, where the kernel must evaluate the union in full,
//! while here it pays only for the objects its path actually meets; and a ray inside glass
//! must see surfaces the whole solid's regularised union hides (a glass object touching
//! another, or nested in one). The nearest crossing is taken together with every crossing
//! of other objects within the kernel's leaving window of it (touching faces are one
//! interface). A stack of the objects the ray is inside names the media on both sides of
//! each interface ([`Medium`]); the most recently entered object is the medium (Schmidt &
//! Budge, "Simple Nested Dielectrics in Ray Traced Images", 2002). The whole-tree tracer
//! serves the debug views and models that are a single object.
//!
//! Leaving surfaces uses the kernel's [`Tracer::leaving`] (by leaf id and a scale-aware
//! window), never a fixed epsilon. Area lights are not solids: they are intersected here,
//! analytically, as emitting sheets that add light to a ray and let it pass. The world
//! also holds the emissive solids the integrators sample ([`SolidLights`]) and decides
//! whether a sample of one is seen ([`World::solid_light_visible`]: the closest hit,
//! resolved as a BSDF-sampled ray's would be, is that leaf's front side at that distance),
//! and the sky ([`Environment`]) that rays leaving the scene see.
//!
//! Knows the lowered tree, `trace`, `scene` and the lights; nothing of integrators.

use glam::DVec3;

use crate::accel::{Bvh, SlabRay};
use crate::csg::bounds::Aabb3;
use crate::csg::lowered::{LKind, LNode, LeafId, LoweredTree, NodeId, Root};
use crate::scene::{Material, Scene};
use crate::trace::{Hit, Leaving, Ray, TraceError, Tracer};

use super::environment::Environment;
use super::light_choice::LightChoice;
use super::lights::{Emitter, LightError, LightHit, studio_rig};
use super::optics::beer_transmittance;
use super::solid_lights::{SolidLight, SolidLights, SolidSample};
use crate::scene::LightShape;

/// Nesting depth of media tracked.
const MAX_MEDIA: usize = 8;
/// Crossings gathered at one place (touching objects).
const MAX_GATHER: usize = 8;
/// The leaf id given to a tracer for a ray leaving a surface that is not its own.
const FOREIGN_LEAF: LeafId = LeafId(u32::MAX - 1);
/// Scenes with at most this many objects test every object box rather than use the BVH.
const FLAT_OBJECTS: usize = 16;
/// No object (of [`TraceRay::skip`]).
const NO_OBJECT: u32 = u32::MAX;

/// The top-level objects as trees of their own (module docs), built before the
/// [`World`] that borrows them. Leaves are renumbered per object; `home` maps back.
#[derive(Debug, Default)]
pub struct ObjectTrees {
    trees: Vec<LoweredTree>,
    /// Per object: global leaf id of every local leaf.
    global: Vec<Vec<u32>>,
    /// Per global leaf: (object, local leaf id).
    home: Vec<(u32, u32)>,
}

impl ObjectTrees {
    /// Splits the root union into its children (nothing to split: no objects, the whole
    /// tracer is the one object).
    pub fn split(tree: &LoweredTree) -> ObjectTrees {
        let Some(root) = tree.solid_root() else {
            return ObjectTrees::default();
        };
        let LKind::Union(children) = &tree.node(root).kind else {
            return ObjectTrees::default();
        };
        let mut out = ObjectTrees {
            home: vec![(0, 0); tree.leaves.len()],
            ..ObjectTrees::default()
        };
        for (oi, &c) in children.iter().enumerate() {
            let (t, global) = compact_subtree(tree, c);
            for (local, &g) in global.iter().enumerate() {
                out.home[g as usize] = (oi as u32, local as u32);
            }
            out.trees.push(t);
            out.global.push(global);
        }
        out
    }
}

/// The subtree under `root` as a tree of its own: nodes and leaves renumbered (children
/// before parents), profiles kept whole when an extrusion needs them. Returns the global
/// id of every local leaf.
fn compact_subtree(tree: &LoweredTree, root: NodeId) -> (LoweredTree, Vec<u32>) {
    let mut t = LoweredTree::empty();
    let mut global = Vec::new();
    let new_root = copy_node(tree, root, &mut t, &mut global);
    if t.leaves.iter().any(|l| l.primitive.profile().is_some()) {
        t.profiles = tree.profiles.clone();
    }
    t.root = Root::Solid(new_root);
    (t, global)
}

fn copy_node(tree: &LoweredTree, id: NodeId, t: &mut LoweredTree, global: &mut Vec<u32>) -> NodeId {
    let n = tree.node(id);
    let kind = match &n.kind {
        LKind::Leaf(l) => {
            let mut leaf = tree.leaves[l.0 as usize].clone();
            leaf.node = NodeId(t.nodes.len() as u32);
            global.push(l.0);
            t.leaves.push(leaf);
            LKind::Leaf(LeafId(t.leaves.len() as u32 - 1))
        }
        LKind::Union(c) | LKind::Intersection(c) | LKind::Difference(c) => {
            let kids: Vec<NodeId> = c.iter().map(|&k| copy_node(tree, k, t, global)).collect();
            match &n.kind {
                LKind::Union(_) => LKind::Union(kids),
                LKind::Intersection(_) => LKind::Intersection(kids),
                _ => LKind::Difference(kids),
            }
        }
    };
    t.nodes.push(LNode {
        kind,
        bbox: n.bbox,
        span: n.span,
    });
    NodeId(t.nodes.len() as u32 - 1)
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
    /// An object the ray cannot meet ([`NO_OBJECT`] if none): it leaves that convex object
    /// outward.
    skip: u32,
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
    /// Over the objects' boxes.
    object_bvh: Option<Bvh>,
    /// The objects' boxes, padded as in the BVH.
    object_boxes: Vec<Aabb3>,
    /// Per object: one convex primitive ([`Tracer::is_convex`]).
    object_convex: Vec<bool>,
    trees: &'a ObjectTrees,
    pub materials: Vec<Material>,
    /// The local lights (point, spot and area lights).
    pub emitters: Vec<Emitter>,
    /// The emissive solids sampled as lights (empty after
    /// [`without_solid_light_sampling`](Self::without_solid_light_sampling)), and those lit
    /// only when hit.
    pub solid_lights: SolidLights,
    /// The sky that rays leaving the scene see.
    pub environment: Option<Environment>,
    /// How next-event estimation chooses among the lights: local lights, then sampled
    /// emissive solids, then the sky, by their power ([`LightChoice`]).
    pub light_choice: LightChoice,
    pub has_glass: bool,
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
            .filter(|(_, l)| !matches!(l.shape, LightShape::Environment { .. }))
            .map(|(i, l)| Emitter::from_light(i, l))
            .collect::<Result<Vec<_>, _>>()?;
        let environment = Environment::from_lights(&lights)?;
        let solid_lights = SolidLights::build(tree, &scene.materials);
        let has_glass = scene
            .materials
            .iter()
            .any(|m| matches!(m, Material::Glass { .. }));
        let pad = 1e-9 * tracer.scale();
        let boxes: Vec<Aabb3> = objects
            .trees
            .iter()
            .map(|t| {
                let b = t.bbox().unwrap_or(Aabb3::EMPTY);
                if b.is_empty() {
                    b
                } else {
                    Aabb3::new(b.min - pad, b.max + pad)
                }
            })
            .collect();
        let object_bvh = (!boxes.is_empty()).then(|| Bvh::build(&boxes, 2));
        let object_convex = object_tracers.iter().map(Tracer::is_convex).collect();
        let light_choice = choose_lights_by_power(&emitters, &solid_lights, &environment, tree);
        Ok(World {
            tracer,
            objects: object_tracers,
            object_bvh,
            object_boxes: boxes,
            object_convex,
            trees: objects,
            materials: scene.materials.clone(),
            emitters,
            solid_lights,
            environment,
            light_choice,
            has_glass,
        })
    }

    /// The same world with its emissive solids lit only when a path hits them (no
    /// next-event estimation on them): the reference the sampled estimator is checked
    /// against.
    pub fn without_solid_light_sampling(mut self) -> World<'a> {
        let mut leaves: Vec<LeafId> = self.solid_lights.lights.iter().map(|l| l.leaf).collect();
        leaves.append(&mut self.solid_lights.hit_only);
        leaves.sort();
        self.solid_lights = SolidLights {
            lights: Vec::new(),
            hit_only: leaves,
        };
        self.light_choice = choose_lights_by_power(
            &self.emitters,
            &self.solid_lights,
            &self.environment,
            self.tracer.tree(),
        );
        self
    }

    /// The number of lights an integrator chooses among for next-event estimation: local
    /// lights, sampled emissive solids, and the sky.
    pub fn light_count(&self) -> usize {
        self.emitters.len() + self.solid_lights.lights.len() + self.environment.is_some() as usize
    }

    /// The sampled emissive solid whose leaf is `leaf`, if any.
    pub fn solid_light(&self, leaf: LeafId) -> Option<&SolidLight> {
        self.solid_light_index(leaf)
            .map(|i| &self.solid_lights.lights[i])
    }

    /// The index in `solid_lights.lights` of the sampled emissive solid whose leaf is `leaf`.
    pub fn solid_light_index(&self, leaf: LeafId) -> Option<usize> {
        // Few emissive leaves in practice, and sorted by leaf: a binary search.
        self.solid_lights
            .lights
            .binary_search_by_key(&leaf, |s| s.leaf)
            .ok()
    }

    /// Does the ray from `hit` toward a sample of an emissive solid see that solid there,
    /// from its emitting side? The closest hit must be the sample's leaf, front-facing, at
    /// the sample's distance within the kernel's scale-aware window for a surface seen at
    /// that angle (module docs of `solid_lights`).
    pub fn solid_light_visible(
        &self,
        hit: &Hit,
        medium: &Medium,
        light: &SolidLight,
        s: &SolidSample,
    ) -> bool {
        let r = self.leave(hit, s.wi);
        let event = self.intersect(&r, medium);
        let Some(Resolved::Opaque(h)) = self.resolve(medium, &event) else {
            return false;
        };
        if h.leaf != light.leaf || h.normal.dot(s.wi) >= 0.0 {
            return false;
        }
        let far = if hit.point.abs().max_element() > s.point.abs().max_element() {
            hit.point
        } else {
            s.point
        };
        let cos = s.normal.dot(s.wi).abs().max(1e-6);
        let window =
            16.0 * crate::trace::merge_tolerance(&Ray::new(far, s.wi), self.tracer.scale()) / cos;
        (h.t - s.distance).abs() <= window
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
            skip: self.left_behind(hit, dir),
        }
    }

    /// A ray from a point not on a surface (the camera).
    pub fn camera_ray(&self, ray: Ray) -> TraceRay {
        TraceRay {
            ray,
            leaving: None,
            skip: NO_OBJECT,
        }
    }

    /// The object a ray from `hit` toward `dir` cannot meet again: `hit`'s own when that
    /// is convex and `dir` points out of it.
    fn left_behind(&self, hit: &Hit, dir: DVec3) -> u32 {
        match self.trees.home.get(hit.leaf.0 as usize) {
            Some(&(o, _))
                if self.object_convex.get(o as usize) == Some(&true)
                    && hit.normal.dot(dir) > 0.0 =>
            {
                o
            }
            _ => NO_OBJECT,
        }
    }

    /// The first surface along the ray, inside `medium`. Area lights are not surfaces:
    /// see [`lights_along`](Self::lights_along).
    pub fn intersect(&self, r: &TraceRay, medium: &Medium) -> Event {
        let _ = medium;
        let surface = if self.objects.is_empty() {
            self.closest(&self.tracer, r, f64::INFINITY)
                .map(|h| (h, 0, [None; 3]))
        } else {
            self.closest_of_objects(r)
        };
        match surface {
            Some((hit, object, others)) => Event::Surface {
                hit,
                object,
                others,
            },
            None => Event::Miss,
        }
    }

    /// Calls `f(light index, crossing)` for every area light the ray crosses before `t_max`
    /// with a non-zero radiance toward the ray's origin. Area lights are emitting sheets:
    /// they add light to a ray and let it pass (so a light just below a white ceiling
    /// looks like a light that reflects white, as in the published Cornell box).
    pub fn lights_along(&self, ray: &Ray, t_max: f64, mut f: impl FnMut(usize, &LightHit)) {
        for (i, e) in self.emitters.iter().enumerate() {
            if let Some(h) = e.intersect(ray, 0.0, t_max)
                && h.radiance != DVec3::ZERO
            {
                f(i, &h);
            }
        }
    }

    fn closest(&self, tracer: &Tracer, r: &TraceRay, t_max: f64) -> Option<Hit> {
        match &r.leaving {
            Some(l) => tracer.closest_hit_leaving(l, t_max),
            None => tracer.closest_hit(&r.ray, 0.0, t_max),
        }
    }

    /// `r` as object `o` sees it: the leaving leaf in its numbering, or a foreign one.
    fn local_ray(&self, o: u32, r: &TraceRay) -> TraceRay {
        let mut r = *r;
        if let Some(l) = &mut r.leaving {
            let (home, local) = self.trees.home[l.leaf.0 as usize];
            l.leaf = if home == o {
                LeafId(local)
            } else {
                FOREIGN_LEAF
            };
        }
        r
    }

    /// The nearest crossing of object `o`, with its leaf in global numbering.
    fn object_hit(&self, o: u32, r: &TraceRay, t_max: f64) -> Option<Hit> {
        let local = self.local_ray(o, r);
        let mut h = self.closest(&self.objects[o as usize], &local, t_max)?;
        h.leaf = LeafId(self.trees.global[o as usize][h.leaf.0 as usize]);
        Some(h)
    }

    /// The nearest crossing over the objects (nearest boxes first), with the crossings of
    /// other objects at the same place.
    fn closest_of_objects(&self, r: &TraceRay) -> Option<ObjectHit> {
        if !self.has_glass {
            // Touching objects matter only at glass interfaces: the nearest hit is all.
            let mut best: Option<(Hit, u32)> = None;
            self.visit_objects(r, |o, t1| {
                if let Some(h) = self.object_hit(o, r, *t1)
                    && best.is_none_or(|b| h.t < b.0.t)
                {
                    best = Some((h, o));
                    *t1 = h.t;
                }
            });
            return best.map(|(h, o)| (h, o, [None; 3]));
        }
        let mut hits: [Option<(Hit, u32)>; MAX_GATHER] = [None; MAX_GATHER];
        let mut n = 0;
        let mut best: Option<(Hit, u32)> = None;
        let mut window = 0.0;
        self.visit_objects(r, |o, t1| {
            if let Some(h) = self.object_hit(o, r, *t1) {
                if best.is_none_or(|b| h.t < b.0.t) {
                    best = Some((h, o));
                    window = self.same_place(r, &h);
                    *t1 = h.t + window;
                }
                if n < hits.len() {
                    hits[n] = Some((h, o));
                    n += 1;
                }
            }
        });
        let (hit, object) = best?;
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

    /// Calls `visit(object, t1)` for the objects whose box the ray meets before `t1`,
    /// nearest box first, but not `r.skip`; `visit` may shrink `t1`.
    #[inline]
    fn visit_objects(&self, r: &TraceRay, mut visit: impl FnMut(u32, &mut f64)) {
        let Some(bvh) = &self.object_bvh else {
            return;
        };
        let slab = SlabRay::new(r.ray.origin, r.ray.dir);
        if self.object_boxes.len() <= FLAT_OBJECTS {
            // Every box, by entry (ties by object number), while it starts before the hit.
            let mut order = [(0.0, 0u32); FLAT_OBJECTS];
            let mut k = 0;
            for (o, b) in self.object_boxes.iter().enumerate() {
                if o as u32 != r.skip
                    && let Some((e, _)) = slab.clip(b.min, b.max, 0.0, f64::INFINITY)
                {
                    order[k] = (e, o as u32);
                    k += 1;
                }
            }
            let order = &mut order[..k];
            order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut t1 = f64::INFINITY;
            for &(e, o) in order.iter() {
                if e > t1 {
                    break;
                }
                visit(o, &mut t1);
            }
        } else {
            bvh.traverse(&slab, 0.0, f64::INFINITY, |o, t1| {
                if o != r.skip {
                    visit(o, t1);
                }
                true
            });
        }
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
    /// block it (glass included: shadows behind glass are black here); area lights do not.
    pub fn occluded(&self, hit: &Hit, dir: DVec3, distance: f64) -> bool {
        let l = self.tracer.leaving(hit, dir);
        let far = distance * (1.0 - 1e-9);
        let Some(bvh) = &self.object_bvh else {
            return self.tracer.occluded_leaving(&l, far);
        };
        let slab = SlabRay::new(l.ray.origin, l.ray.dir);
        let skip = self.left_behind(hit, dir);
        let (home, local) = self.trees.home[hit.leaf.0 as usize];
        let blocks = |o: u32| {
            let mut lo = l;
            lo.leaf = if home == o {
                LeafId(local)
            } else {
                FOREIGN_LEAF
            };
            self.objects[o as usize].occluded_leaving(&lo, far)
        };
        if self.object_boxes.len() <= FLAT_OBJECTS {
            return self.object_boxes.iter().enumerate().any(|(o, b)| {
                o as u32 != skip && slab.clip(b.min, b.max, 0.0, far).is_some() && blocks(o as u32)
            });
        }
        let mut blocked = false;
        bvh.traverse(&slab, 0.0, far, |o, _| {
            blocked = o != skip && blocks(o);
            !blocked
        });
        blocked
    }
}

/// The power of each light in [`World::light_count`]'s order: local lights, sampled emissive
/// solids, then the sky (π·L, channels summed and zenith and horizon averaged, over a disk as wide as the scene's bounding sphere: what a
/// scene-sized receiver could take from it).
fn choose_lights_by_power(
    emitters: &[Emitter],
    solid_lights: &SolidLights,
    environment: &Option<Environment>,
    tree: &LoweredTree,
) -> LightChoice {
    let mut powers: Vec<f64> = emitters.iter().map(Emitter::power).collect();
    powers.extend(solid_lights.lights.iter().map(SolidLight::power));
    if let Some(env) = environment {
        let sum = |c: DVec3| c.x + c.y + c.z;
        let r = tree
            .bbox()
            .filter(|b| !b.is_empty())
            .map_or(1.0, |b| 0.5 * b.size().length());
        let l = 0.5 * (sum(env.zenith) + sum(env.horizon));
        powers.push(std::f64::consts::PI * l * std::f64::consts::PI * r * r);
    }
    LightChoice::new(&powers)
}
