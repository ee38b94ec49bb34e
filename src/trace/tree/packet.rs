//! Closest hits of four rays at once, for small trees of spheres, boxes and cylinders.
//!
//! Coherent rays (a camera's, a benchmark's rows) meet mostly the same leaves. For a tree
//! with a [`MembershipTable`] whose leaves are all spheres, boxes or circular cylinders (at
//! most one interval per line each), [`Tracer::closest_hits`] maps four rays into each
//! leaf's frame and solves them in lanes (`[f64; 4]` loops, compiled for AVX2 where the CPU
//! has it: a packet in the sense of Wald, Slusallek, Benthin & Wagner, "Interactive
//! rendering with coherent ray tracing", 2001), with exactly the arithmetic of the scalar
//! primitives ([`Sphere`](crate::trace::sphere::Sphere), [`Cuboid`], [`Cylinder`]) and no
//! fused multiply-adds, so every lane's crossings and their normals are the scalar ones bit
//! for bit. Each ray's crossings are then sorted (trying the previous lane's order first)
//! and swept through the table as `closest_by_table` sweeps them, and the hits' normals are
//! mapped to the world and normalized in lanes, as [`Tracer::closest_hit`] maps them.
//!
//! A lane the kernels cannot decide alone goes to [`Tracer::closest_hit`]: a direction
//! component that is zero in a leaf's frame (where the half-open face rule applies), an
//! interval no longer than the merge tolerance (regularization), a NaN, or two crossings
//! within the tolerance (a tie, which the walk resolves). So the answers are `closest_hit`'s,
//! ray for ray. Knows nothing of files, the language or rendering.

// `!(x > y)` is deliberate throughout: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec3;

use super::crossings::{LeafCrossing, MAX_TABLE_LEAVES, MembershipTable, Sweep};
use super::lanes::{F4, LANES, M4};
use super::{FNode, Hit, LeafData, NONE, Shape, Tracer, usable};
use crate::accel::FAR_GROWTH;
use crate::csg::lowered::LeafId;
use crate::trace::boolean::merge_tolerance;
use crate::trace::interval::{Crossing, Ray};

#[derive(Debug, Clone, Copy)]
enum Kernel {
    Sphere {
        r: f64,
    },
    Cuboid {
        half: [f64; 3],
    },
    /// A frustum with `r1 == r2 == r` (the scalar code's `k == 0` path).
    Cylinder {
        h: f64,
        r: f64,
    },
}

#[derive(Debug, Clone)]
struct PacketLeaf {
    leaf: u32,
    kernel: Kernel,
    /// `local_from_world`: the columns of its matrix, then its translation.
    m: [[f64; 3]; 4],
    /// The leaf node's padded box.
    min: [f64; 3],
    max: [f64; 3],
}

/// The leaves of a table in the order of its bits, ready for lanes.
#[derive(Debug, Clone)]
pub(crate) struct PacketPlan {
    leaves: Vec<PacketLeaf>,
}

impl PacketPlan {
    /// A plan if every leaf of the table has a lane kernel.
    pub(super) fn build(
        table: &MembershipTable,
        nodes: &[FNode],
        leaves: &[LeafData],
    ) -> Option<PacketPlan> {
        let leaves = table
            .leaves
            .iter()
            .map(|&(l, node)| {
                let data = &leaves[l as usize];
                let kernel = match &data.shape {
                    Shape::Sphere(s) if s.r > 0.0 => Kernel::Sphere { r: s.r },
                    Shape::Cuboid(c) => Kernel::Cuboid {
                        half: c.half.to_array(),
                    },
                    Shape::Cylinder(c) if c.h > 0.0 && c.r1 > 0.0 && c.r1 == c.r2 => {
                        Kernel::Cylinder { h: c.h, r: c.r1 }
                    }
                    _ => return None,
                };
                let a = &data.local_from_world;
                let n = &nodes[node as usize];
                Some(PacketLeaf {
                    leaf: l,
                    kernel,
                    m: [
                        a.matrix3.x_axis.to_array(),
                        a.matrix3.y_axis.to_array(),
                        a.matrix3.z_axis.to_array(),
                        a.translation.to_array(),
                    ],
                    min: n.min.to_array(),
                    max: n.max.to_array(),
                })
            })
            .collect::<Option<Vec<_>>>()?;
        Some(PacketPlan { leaves })
    }
}

/// Four rays, by component.
struct Packet {
    o: [F4; 3],
    d: [F4; 3],
    /// `1 / d`, as [`crate::accel::SlabRay`] holds it.
    inv: [F4; 3],
    /// The span the leaves' boxes are clipped to: `t_min − tol`, `t_max + tol`.
    lo: F4,
    hi: F4,
    tol: F4,
}

impl Packet {
    /// The packet of `rays`, each with its merge tolerance `tol(ray)`.
    #[inline]
    fn new(rays: [&Ray; LANES], tol: impl Fn(&Ray) -> f64, t_min: f64, t_max: f64) -> Packet {
        let mut p = Packet {
            o: [F4::default(); 3],
            d: [F4::default(); 3],
            inv: [F4::default(); 3],
            lo: F4::default(),
            hi: F4::default(),
            tol: F4::default(),
        };
        for (k, r) in rays.into_iter().enumerate() {
            let tol = tol(r);
            for i in 0..3 {
                p.o[i].0[k] = r.origin[i];
                p.d[i].0[k] = r.dir[i];
                p.inv[i].0[k] = 1.0 / r.dir[i];
            }
            p.tol.0[k] = tol;
            p.lo.0[k] = t_min - tol;
            p.hi.0[k] = t_max + tol;
        }
        p
    }
}

/// One leaf's answer for the four lanes.
#[derive(Clone, Copy, Default)]
struct LeafLanes {
    enter: F4,
    exit: F4,
    /// The leaf-frame normals the scalar primitive gives its crossings.
    enter_normal: [F4; 3],
    exit_normal: [F4; 3],
    /// The lane has an interval (and, once its box is tested, meets the leaf's box).
    found: M4,
    /// The kernel cannot decide the lane (module docs).
    odd: M4,
}

/// What one call of [`Tracer::closest_hits`] reuses from packet to packet.
struct PacketScratch {
    leaves: [LeafLanes; MAX_TABLE_LEAVES],
    crossings: Crossings,
}

/// One lane's crossings, sorted by reusing the previous lane's order where it fits.
struct Crossings {
    /// In leaf order (by bit, enter before exit), as pushed.
    pushed: [LeafCrossing; 2 * MAX_TABLE_LEAVES],
    sorted: [LeafCrossing; 2 * MAX_TABLE_LEAVES],
    /// `sorted[i] = pushed[order[i]]` for the last lane sorted.
    order: [u8; 2 * MAX_TABLE_LEAVES],
    /// The leaves (bits) that lane had crossings of; `u32::MAX` before any.
    order_leaves: u32,
}

impl Crossings {
    fn new() -> Crossings {
        Crossings {
            pushed: [LeafCrossing::default(); 2 * MAX_TABLE_LEAVES],
            sorted: [LeafCrossing::default(); 2 * MAX_TABLE_LEAVES],
            order: [0; 2 * MAX_TABLE_LEAVES],
            order_leaves: u32::MAX,
        }
    }

    /// The first `n` pushed crossings (of the leaves `leaves`) by `t`, ties in the order
    /// pushed (as `sort_crossings` orders them). Neighbouring rays cross the same leaves in
    /// the same order nearly always, so the last lane's order is tried first: checking it
    /// takes `n` comparisons that predict well, where a sort mispredicts at every step.
    fn sort(&mut self, n: usize, leaves: u32) -> &[LeafCrossing] {
        if leaves == self.order_leaves {
            for i in 0..n {
                self.sorted[i] = self.pushed[self.order[i] as usize];
            }
            if self.sorted[..n].windows(2).all(|w| w[0].t() < w[1].t()) {
                return &self.sorted[..n];
            }
        }
        // Insertion sort of the indices by (t, index).
        for i in 0..n {
            let t = self.pushed[i].t();
            let mut j = i;
            while j > 0 && self.pushed[self.order[j - 1] as usize].t() > t {
                self.order[j] = self.order[j - 1];
                j -= 1;
            }
            self.order[j] = i as u8;
        }
        self.order_leaves = leaves;
        for i in 0..n {
            self.sorted[i] = self.pushed[self.order[i] as usize];
        }
        &self.sorted[..n]
    }
}

impl<'t> Tracer<'t> {
    /// The closest hit of every ray in `(t_min, t_max]`, as [`closest_hit`](Self::closest_hit)
    /// gives it (the same hit, bit for bit), four rays at a time where the tree allows it
    /// (module docs). `out` is cleared first.
    pub fn closest_hits(&self, rays: &[Ray], t_min: f64, t_max: f64, out: &mut Vec<Option<Hit>>) {
        out.clear();
        let Some(plan) = &self.packets else {
            out.extend(rays.iter().map(|r| self.closest_hit(r, t_min, t_max)));
            return;
        };
        if self.root == NONE || !(t_min < t_max) {
            out.resize(rays.len(), None);
            return;
        }
        let mut scratch = PacketScratch {
            leaves: [LeafLanes::default(); MAX_TABLE_LEAVES],
            crossings: Crossings::new(),
        };
        for chunk in rays.chunks(LANES) {
            let mut hits = [None; LANES];
            let _decided = self.packet_hits(plan, chunk, t_min, t_max, &mut scratch, &mut hits);
            out.extend_from_slice(&hits[..chunk.len()]);
        }
    }

    /// The hits of up to [`LANES`] rays; returns how many the lanes decided (the others
    /// went to `closest_hit`, or missed the root's box).
    fn packet_hits(
        &self,
        plan: &PacketPlan,
        rays: &[Ray],
        t_min: f64,
        t_max: f64,
        scratch: &mut PacketScratch,
        hits: &mut [Option<Hit>; LANES],
    ) -> usize {
        // Lanes beyond the rays, or with unusable rays, repeat a usable one and are ignored.
        let mut active = [false; LANES];
        for (k, r) in rays.iter().enumerate() {
            active[k] = usable(r);
        }
        let Some(first) = active.iter().position(|&a| a) else {
            return 0;
        };
        let lane_rays = std::array::from_fn(|k| &rays[if active[k] { k } else { first }]);
        let packet = Packet::new(lane_rays, |r| merge_tolerance(r, self.scale), t_min, t_max);
        let root = &self.nodes[self.root as usize];
        let lanes = &mut scratch.leaves[..plan.leaves.len()];
        let root_met = eval_packet(
            plan,
            [root.min.to_array(), root.max.to_array()],
            &packet,
            lanes,
        );
        let active = M4::from_bools(active) & root_met;
        if !active.any() {
            return 0;
        }
        let table = self.table.as_ref().expect("a packet plan has a table");
        let mut decided = 0;
        // The lanes' hits in their leaves' frames, mapped to the world together below.
        let mut local: [Option<(Crossing, bool)>; LANES] = [None; LANES];
        for k in 0..LANES {
            if !active.get(k) {
                continue;
            }
            let (ray, tol) = (&rays[k], packet.tol.0[k]);
            match self.lane_hit(table, lanes, &mut scratch.crossings, k, plan, tol, t_min) {
                Some(answer) => {
                    decided += 1;
                    local[k] = answer.filter(|(c, _)| c.t <= t_max);
                }
                None => hits[k] = self.closest_hit(ray, t_min, t_max),
            }
        }
        if local.iter().any(Option::is_some) {
            self.world_hits(&local, &packet, hits);
        }
        decided
    }

    /// [`hit_on`](Tracer::hit_on) for every lane with a crossing, its normal mapped and
    /// normalized in lanes (as `normal_matrix * n` and `normalize_or_zero` compute it).
    fn world_hits(
        &self,
        local: &[Option<(Crossing, bool)>; LANES],
        p: &Packet,
        hits: &mut [Option<Hit>; LANES],
    ) {
        let mut m = [[F4::default(); 3]; 3];
        let mut n = [F4::default(); 3];
        for (k, c) in local.iter().enumerate() {
            let Some((c, _)) = c else { continue };
            let nm = &self.leaves[c.leaf.0 as usize].normal_matrix;
            for (i, axis) in [nm.x_axis, nm.y_axis, nm.z_axis].iter().enumerate() {
                for j in 0..3 {
                    m[i][j].0[k] = axis[j];
                }
                n[i].0[k] = c.normal[i];
            }
        }
        let w: [F4; 3] = std::array::from_fn(|j| m[0][j] * n[0] + m[1][j] * n[1] + m[2][j] * n[2]);
        let rcp = F4::splat(1.0) / (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let unit = w.map(|x| x * rcp);
        let usable = rcp.is_finite() & rcp.gt(F4::splat(0.0));
        for (k, c) in local.iter().enumerate() {
            let Some((c, entering)) = *c else { continue };
            let ray = Ray::new(
                DVec3::new(p.o[0].0[k], p.o[1].0[k], p.o[2].0[k]),
                DVec3::new(p.d[0].0[k], p.d[1].0[k], p.d[2].0[k]),
            );
            hits[k] = Some(if usable.get(k) {
                Hit {
                    t: c.t,
                    point: ray.at(c.t),
                    normal: DVec3::new(unit[0].0[k], unit[1].0[k], unit[2].0[k]),
                    leaf: c.leaf,
                    entering,
                }
            } else {
                self.hit_on(&ray, c, entering)
            });
        }
    }

    /// Lane `k`'s closest crossing by the table, leaf frame, and whether it enters the
    /// solid (`None` to let `closest_hit` decide).
    #[allow(clippy::too_many_arguments)]
    fn lane_hit(
        &self,
        table: &MembershipTable,
        lanes: &[LeafLanes],
        crossings: &mut Crossings,
        k: usize,
        plan: &PacketPlan,
        tol: f64,
        t_min: f64,
    ) -> Option<Option<(Crossing, bool)>> {
        let (mut n, mut leaves) = (0, 0u32);
        for (j, l) in lanes.iter().enumerate() {
            if l.odd.get(k) {
                return None;
            }
            if l.found.get(k) {
                let bit = j as u32;
                crossings.pushed[n] = LeafCrossing::new(l.enter.0[k], bit, 2 * bit);
                crossings.pushed[n + 1] = LeafCrossing::new(l.exit.0[k], bit, 2 * bit + 1);
                n += 2;
                leaves |= 1 << bit;
            }
        }
        let crossings = crossings.sort(n, leaves);
        match table.sweep(crossings, t_min, tol) {
            Sweep::Change(i, entering) => {
                let c = crossings[i];
                let leaf = &plan.leaves[c.bit() as usize];
                let l = &lanes[c.bit() as usize];
                let n = if c.is_exit() {
                    l.exit_normal
                } else {
                    l.enter_normal
                };
                let normal = DVec3::new(n[0].0[k], n[1].0[k], n[2].0[k]);
                let crossing = Crossing::new(c.t(), normal, LeafId(leaf.leaf));
                // The leaf is entered where the solid is left (a subtracted leaf): flip.
                let crossing = if c.is_exit() == entering {
                    Crossing::new(crossing.t, -crossing.normal, crossing.leaf)
                } else {
                    crossing
                };
                Some(Some((crossing, entering)))
            }
            Sweep::NoChange(_) => Some(None),
            Sweep::Tie(_) => None,
        }
    }
}

/// The lanes meeting the root's box (`[min, max]`), and if any, every leaf's lanes; with
/// AVX2 when the CPU has it (the same arithmetic either way: no fused multiply-adds, IEEE
/// `sqrt` and division).
fn eval_packet(plan: &PacketPlan, root: [[f64; 3]; 2], p: &Packet, out: &mut [LeafLanes]) -> M4 {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { eval_packet_avx2(plan, root, p, out) };
    }
    eval_packet_lanes(plan, root, p, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn eval_packet_avx2(
    plan: &PacketPlan,
    root: [[f64; 3]; 2],
    p: &Packet,
    out: &mut [LeafLanes],
) -> M4 {
    eval_packet_lanes(plan, root, p, out)
}

#[inline(always)]
fn eval_packet_lanes(
    plan: &PacketPlan,
    root: [[f64; 3]; 2],
    p: &Packet,
    out: &mut [LeafLanes],
) -> M4 {
    let root_met = clip_lanes(p, root[0], root[1]);
    if root_met.any() {
        eval_leaves(plan, p, out);
    }
    root_met
}

#[inline(always)]
fn eval_leaves(plan: &PacketPlan, p: &Packet, out: &mut [LeafLanes]) {
    for (leaf, o) in plan.leaves.iter().zip(out.iter_mut()) {
        let met = clip_lanes(p, leaf.min, leaf.max);
        if !met.any() {
            *o = LeafLanes::default();
            continue;
        }
        let (lo, ld) = to_local(&leaf.m, p);
        let mut l = match leaf.kernel {
            Kernel::Sphere { r } => sphere_lanes(r, &lo, &ld),
            Kernel::Cuboid { half } => cuboid_lanes(half, &lo, &ld),
            Kernel::Cylinder { h, r } => cylinder_lanes(h, r, &lo, &ld),
        };
        l.found = met & l.found;
        // Regular as the scalar leaf checks it: longer than the tolerance.
        let regular = (l.exit - l.enter).gt(p.tol);
        l.odd = met & (l.odd | (l.found & !regular));
        *o = l;
    }
}

/// [`crate::accel::SlabRay::clip`] of `[lo, hi]` in every lane: is the box met?
#[inline(always)]
fn clip_lanes(p: &Packet, min: [f64; 3], max: [f64; 3]) -> M4 {
    let (mut t0, mut t1) = (p.lo, p.hi);
    for i in 0..3 {
        let a = (F4::splat(min[i]) - p.o[i]) * p.inv[i];
        let b = (F4::splat(max[i]) - p.o[i]) * p.inv[i];
        let swap = a.gt(b);
        let near = F4::select(swap, b, a);
        let far = F4::select(swap, a, b) * F4::splat(FAR_GROWTH);
        t0 = F4::select(near.gt(t0), near, t0);
        t1 = F4::select(far.lt(t1), far, t1);
    }
    !t0.gt(t1)
}

/// The rays in a leaf's frame, as `DAffine3::transform_point3` / `transform_vector3` map
/// them (the same order of operations).
#[inline(always)]
fn to_local(m: &[[f64; 3]; 4], p: &Packet) -> ([F4; 3], [F4; 3]) {
    let c = |j: usize, i: usize| F4::splat(m[j][i]);
    let o =
        std::array::from_fn(|i| c(0, i) * p.o[0] + c(1, i) * p.o[1] + c(2, i) * p.o[2] + c(3, i));
    let d = std::array::from_fn(|i| c(0, i) * p.d[0] + c(1, i) * p.d[1] + c(2, i) * p.d[2]);
    (o, d)
}

/// [`crate::trace::sphere::Sphere::ray_intervals_into`] in lanes.
#[inline(always)]
fn sphere_lanes(r: f64, o: &[F4; 3], d: &[F4; 3]) -> LeafLanes {
    let [ox, oy, oz] = *o;
    let [dx, dy, dz] = *d;
    let r = F4::splat(r);
    let a = dx * dx + dy * dy + dz * dz;
    let tc = -(ox * dx + oy * dy + oz * dz) / a;
    let (fx, fy, fz) = (ox + dx * tc, oy + dy * tc, oz + dz * tc);
    let lf = (fx * fx + fy * fy + fz * fz).sqrt();
    let c = -((r - lf) * (r + lf));
    let b = fx * dx + fy * dy + fz * dz;
    let disc = b * b - a * c;
    let q = -(b + disc.sqrt().copysign(b));
    let (t0, t1) = (q / a, c / q);
    let swap = t0.gt(t1);
    let (lo, hi) = (F4::select(swap, t1, t0), F4::select(swap, t0, t1));
    let zero = F4::splat(0.0);
    let valid = a.gt(zero) & lf.lt(r) & !q.eq(zero) & lo.lt(hi);
    let (enter, exit) = (tc + lo, tc + hi);
    LeafLanes {
        enter,
        exit,
        enter_normal: [fx + dx * lo, fy + dy * lo, fz + dz * lo],
        exit_normal: [fx + dx * hi, fy + dy * hi, fz + dz * hi],
        found: valid,
        odd: valid & (enter.is_nan() | exit.is_nan()),
    }
}

/// [`Cuboid::ray_intervals_into`](crate::trace::cuboid::Cuboid::ray_intervals_into) in
/// lanes; a zero direction component is odd (the half-open rule).
#[inline(always)]
fn cuboid_lanes(half: [f64; 3], o: &[F4; 3], d: &[F4; 3]) -> LeafLanes {
    let (mut t0, mut t1) = (F4::splat(f64::NEG_INFINITY), F4::splat(f64::INFINITY));
    let zero = F4::splat(0.0);
    let mut parallel = M4::default();
    // The normals: ±1 on the axis of the face entered (left), +0 elsewhere.
    let (mut n0, mut n1) = ([zero; 3], [zero; 3]);
    for i in 0..3 {
        let h = F4::splat(half[i]);
        parallel = parallel | d[i].eq(zero);
        let inv = F4::splat(1.0) / d[i];
        let a = (-h - o[i]) * inv;
        let b = (h - o[i]) * inv;
        let ordered = a.lt(b);
        let near = F4::select(ordered, a, b);
        let far = F4::select(ordered, b, a);
        let sign = F4::select(ordered, F4::splat(-1.0), F4::splat(1.0));
        let (entered, left) = (near.gt(t0), far.lt(t1));
        t0 = F4::select(entered, near, t0);
        t1 = F4::select(left, far, t1);
        for j in 0..3 {
            let (s0, s1) = if j == i { (sign, -sign) } else { (zero, zero) };
            n0[j] = F4::select(entered, s0, n0[j]);
            n1[j] = F4::select(left, s1, n1[j]);
        }
    }
    let valid = !parallel & t0.lt(t1);
    LeafLanes {
        enter: t0,
        exit: t1,
        enter_normal: n0,
        exit_normal: n1,
        found: valid,
        odd: parallel | t0.is_nan() | t1.is_nan(),
    }
}

/// [`Cylinder::ray_intervals_into`](crate::trace::cylinder::Cylinder::ray_intervals_into)
/// in lanes for `r1 == r2` (its `k == 0` path); a ray parallel to the caps or to the axis
/// is odd.
#[inline(always)]
fn cylinder_lanes(h: f64, r: f64, o: &[F4; 3], d: &[F4; 3]) -> LeafLanes {
    let [dx, dy, dz] = *d;
    let zero = F4::splat(0.0);
    // The scalar code's shift along the ray is 0 for a cylinder, and it adds it anyway.
    let s = zero;
    let (ox, oy, oz) = (o[0] + dx * s, o[1] + dy * s, o[2] + dz * s);
    let (h, r) = (F4::splat(h), F4::splat(r));
    let a3 = dx * dx + dy * dy + dz * dz;
    // The slab 0 ≤ z ≤ h.
    let inv = F4::splat(1.0) / dz;
    let tb = -oz * inv;
    let tt = (h - oz) * inv;
    let up = dz.gt(zero);
    let (z0, z1) = (F4::select(up, tb, tt), F4::select(up, tt, tb));
    // The lateral quadratic, re-centred in the xy plane.
    let dxy = (dx * dx + dy * dy).sqrt();
    let a = dxy * dxy;
    let tc = -(ox * dx + oy * dy) / a;
    let fx = ox + tc * dx;
    let fy = oy + tc * dy;
    let lf = (fx * fx + fy * fy).sqrt();
    let c = -((r - lf) * (r + lf));
    let b = fx * dx + fy * dy;
    let disc = b * b - a * c;
    let q = -(b + disc.sqrt().copysign(b));
    let (t0, t1) = (q / a, c / q);
    let swap = t0.gt(t1);
    let (lo, hi) = (F4::select(swap, t1, t0), F4::select(swap, t0, t1));
    let (e0, e1) = (tc + lo, tc + hi);
    let (lateral_in, lateral_out) = (e0.gt(z0), e1.lt(z1));
    let t_in = F4::select(lateral_in, e0, z0);
    let t_out = F4::select(lateral_out, e1, z1);
    // Normals: the caps' ∓z, or the lateral (p.x, p.y, −k·(r + k·p.z)) with k = 0.
    let (down, up_n) = (F4::splat(-1.0), F4::splat(1.0));
    let cap_in = [zero, zero, F4::select(up, down, up_n)];
    let cap_out = [zero, zero, F4::select(up, up_n, down)];
    let lateral = |t: F4| {
        let p = [ox + dx * t, oy + dy * t, oz + dz * t];
        [p[0], p[1], -zero * (r + zero * p[2])]
    };
    let (side_in, side_out) = (lateral(e0), lateral(e1));
    let pick = |m: M4, a: [F4; 3], b: [F4; 3]| std::array::from_fn(|j| F4::select(m, a[j], b[j]));
    let enter_normal = pick(lateral_in, side_in, cap_in);
    let exit_normal = pick(lateral_out, side_out, cap_out);
    // A lateral normal of zero is the scalar code's apex case: not for lanes.
    let on_axis = |m: M4, n: [F4; 3]| m & n[0].eq(zero) & n[1].eq(zero);
    let apex = on_axis(lateral_in, side_in) | on_axis(lateral_out, side_out);
    let solvable = a3.gt(zero);
    let parallel = dz.eq(zero) | !dxy.gt(zero);
    let valid = solvable & !parallel & lf.lt(r) & !q.eq(zero) & t_in.lt(t_out);
    let (enter, exit) = (s + t_in, s + t_out);
    LeafLanes {
        enter,
        exit,
        enter_normal,
        exit_normal,
        found: valid,
        odd: solvable & (parallel | (valid & (enter.is_nan() | exit.is_nan() | apex))),
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::trace::test_rng::{Rng, lowered};

    /// `closest_hits` against `closest_hit`, ray for ray; returns (rays meeting the root's
    /// box, rays decided by the lanes).
    fn compare(tracer: &Tracer, rays: &[Ray], t_min: f64, t_max: f64) -> (usize, usize) {
        let plan = tracer.packets.as_ref().expect("a packet plan");
        let met = rays
            .iter()
            .filter(|r| tracer.root_meets(&tracer.query(r, t_min, None), t_min, t_max))
            .count();
        let mut decided = 0;
        let mut scratch = PacketScratch {
            leaves: [LeafLanes::default(); MAX_TABLE_LEAVES],
            crossings: Crossings::new(),
        };
        for chunk in rays.chunks(LANES) {
            let mut hits = [None; LANES];
            decided += tracer.packet_hits(plan, chunk, t_min, t_max, &mut scratch, &mut hits);
            for (ray, hit) in chunk.iter().zip(hits) {
                assert_eq!(
                    hit,
                    tracer.closest_hit(ray, t_min, t_max),
                    "{ray:?} [{t_min}, {t_max}]"
                );
            }
        }
        (met, decided)
    }

    /// Rows of a view (coherent packets) and random rays (incoherent ones) through the box.
    fn rays_of(tracer: &Tracer, seed: u64) -> Vec<Ray> {
        let b = tracer.tree().bbox().unwrap();
        let (c, r) = (b.center(), b.size().length());
        let mut rng = Rng(seed);
        let mut rays = Vec::new();
        for _ in 0..8 {
            let d = rng.unit();
            let u = d.any_orthonormal_vector();
            let v = d.cross(u);
            for i in 0..24 {
                for j in 0..24 {
                    let (x, y) = (i as f64 / 23.0 - 0.5, j as f64 / 23.0 - 0.5);
                    rays.push(Ray::new(c - d * 2.0 * r + (u * x + v * y) * r, d));
                }
            }
        }
        let h = b.size() * 0.75;
        for _ in 0..4000 {
            let target = rng.in_box(c - h, c + h);
            let d = rng.unit();
            rays.push(Ray::new(
                target - d * r * rng.range(0.0, 2.0),
                d * rng.range(0.5, 3.0),
            ));
        }
        rays
    }

    const MODELS: [&str; 6] = [
        include_str!("../../../models/csg-dice.scad"),
        "difference() { sphere(1); rotate([10, 20, 30]) translate([0.1, 0.2, 0]) cube(1); }",
        "intersection() { translate([-0.6, 0, 0]) sphere(1); translate([0.6, 0, 0]) sphere(1); }",
        "intersection() { cube(2, center = true); sphere(1.3); \
         rotate([0, 0, 45]) cube(1.9, center = true); }",
        "intersection() { cylinder(r = 1, h = 4, center = true); \
         rotate([90, 0, 0]) cylinder(r = 1, h = 4, center = true); \
         rotate([0, 90, 0]) cylinder(r = 1, h = 4, center = true); }",
        "difference() { scale([3, 1, 0.5]) sphere(1); translate([1e-3, 0, 0]) \
         scale([3, 1, 0.5]) sphere(1); cube([0.2, 5, 5], center = true); }",
    ];

    #[test]
    fn packets_answer_as_closest_hit_and_the_lanes_decide_almost_all() {
        for (k, src) in MODELS.iter().enumerate() {
            let tree = lowered(src);
            let tracer = Tracer::new(&tree).unwrap();
            let rays = rays_of(&tracer, 7 + k as u64);
            // Lanes go to the walk only at a tie or an irregular interval, which generic
            // rays almost never meet.
            for (t_min, t_max) in [(0.0, f64::INFINITY), (0.5, 3.0)] {
                let (met, decided) = compare(&tracer, &rays, t_min, t_max);
                assert!(
                    decided * 100 >= met * 99 && met > rays.len() / 10,
                    "model {k}: {decided} of {met} meeting the box on [{t_min}, {t_max}]"
                );
            }
        }
    }

    /// Rays parallel to faces and axes (the half-open rule), rays along shared faces (ties)
    /// and zero-length results go to `closest_hit` and come back the same.
    #[test]
    fn parallel_rays_and_ties_are_answered_by_closest_hit() {
        let models = [
            "difference() { cube([2, 2, 2]); cube([1, 2, 2]); }",
            "difference() { cube(3); translate([1, 1, -1]) cube([1, 1, 5]); \
             translate([1, -1, 1]) cube([1, 5, 1]); translate([-1, 1, 1]) cube([5, 1, 1]); }",
            "intersection() { cube(2); translate([1, 0, 0]) cube(2); }",
            "difference() { cylinder(r = 1, h = 2); translate([0, 0, 1]) cylinder(r = 1, h = 2); }",
        ];
        for src in models {
            let tree = lowered(src);
            let tracer = Tracer::new(&tree).unwrap();
            assert!(tracer.packets.is_some(), "{src}");
            let mut rays = Vec::new();
            for d in [
                DVec3::X,
                -DVec3::Y,
                DVec3::Z,
                -DVec3::Z,
                DVec3::new(1.0, 0.0, -1.0),
            ] {
                let u = if d.z == 0.0 { DVec3::Z } else { DVec3::Y };
                let v = d.cross(u).normalize();
                for i in -12..=12 {
                    for j in -12..=12 {
                        let p = DVec3::splat(1.0) + u * (i as f64 * 0.25) + v * (j as f64 * 0.25);
                        rays.push(Ray::new(p - d * 10.0, d));
                    }
                }
            }
            let (met, decided) = compare(&tracer, &rays, 0.0, f64::INFINITY);
            assert!(
                decided < met,
                "{src}: every lane decided, none was parallel"
            );
        }
    }

    /// The AVX2 build of the kernels and the portable one give the same bits.
    #[test]
    fn both_builds_of_the_kernels_agree() {
        let bits = |x: F4| x.0.map(f64::to_bits);
        for src in MODELS {
            let tree = lowered(src);
            let tracer = Tracer::new(&tree).unwrap();
            let plan = tracer.packets.as_ref().unwrap();
            let root = &tracer.nodes[tracer.root as usize];
            let root = [root.min.to_array(), root.max.to_array()];
            for chunk in rays_of(&tracer, 3).chunks_exact(LANES) {
                let chunk = std::array::from_fn(|k| &chunk[k]);
                let p = Packet::new(chunk, |_| 1e-9, 0.0, f64::INFINITY);
                let n = plan.leaves.len();
                let mut a = [LeafLanes::default(); MAX_TABLE_LEAVES];
                let mut b = [LeafLanes::default(); MAX_TABLE_LEAVES];
                let met_a = eval_packet(plan, root, &p, &mut a[..n]);
                let met_b = eval_packet_lanes(plan, root, &p, &mut b[..n]);
                assert_eq!(met_a, met_b);
                for (x, y) in a[..n].iter().zip(&b[..n]) {
                    assert_eq!((x.found, x.odd), (y.found, y.odd));
                    for k in (0..LANES).filter(|&k| x.found.get(k)) {
                        let lane = |v: F4| bits(v)[k];
                        assert_eq!(lane(x.enter), lane(y.enter));
                        assert_eq!(lane(x.exit), lane(y.exit));
                        for j in 0..3 {
                            assert_eq!(lane(x.enter_normal[j]), lane(y.enter_normal[j]));
                            assert_eq!(lane(x.exit_normal[j]), lane(y.exit_normal[j]));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn trees_with_other_leaves_or_unions_have_no_plan() {
        for src in [
            "sphere(1);",
            "union() { sphere(1); translate([1, 0, 0]) cube(1); }",
            "difference() { cube(2); cylinder(r1 = 1, r2 = 0.5, h = 3); }",
            "difference() { cube(2); polyhedron([[0,0,0],[1,0,0],[0,1,0],[0,0,1]], \
             [[0,1,2],[0,3,1],[0,2,3],[1,3,2]]); }",
        ] {
            let tree = lowered(src);
            assert!(Tracer::new(&tree).unwrap().packets.is_none(), "{src}");
        }
        let tree = lowered(MODELS[0]);
        assert!(Tracer::new(&tree).unwrap().packets.is_some());
    }
}
