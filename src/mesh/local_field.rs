//! The field as the simplifier reads it: the whole tree's field pruned, once, to small boxes
//! around the mesh, so a point's value costs the few leaves that can matter there instead
//! of every leaf of the model (a grid of 1,000 spheres evaluated 1,000 spheres per point).
//!
//! Boxes of [`SIDE`] cells on a lattice, each padded by [`PAD`] cells; each box's tape is
//! the field pruned in [`PruneMode::Values`] (Keeter 2020, [`crate::sdf::bounds`]): it
//! returns the same value as the whole field at every point of its padded box, so nothing
//! the simplifier decides changes, only what it costs. The boxes are those holding a vertex
//! of the input mesh, pruned from the tape of their enclosing [`COARSE`]-box (an octree
//! descent of two levels, in parallel, in a fixed order); a point elsewhere, or in a box the
//! bounds prove empty or full, reads the whole field.
//!
//! **Exact distances.** Each box is also pruned in [`PruneMode::Sign`]: the reduced solid
//! agrees with the model's inside the padded box. Where that leaves one leaf whose field is
//! its exact signed distance ([`DistanceField::leaf_is_exact`]), the surface inside the box
//! is that leaf's surface, so for a point `q` with `d = |f(q)|` (the tape's value is `±` the
//! leaf's) and the ball of radius `d` around `q` inside the padded box, the nearest point
//! of the leaf's surface lies in the box, hence on the model's surface, and nothing of the
//! model's surface is nearer: `d` *is* the distance from `q` to the surface
//! ([`LocalField::exact`]). The same reasoning with a radius `min(d, ε)` answers "within
//! `ε`?" ([`LocalField::exact_within`]). No ray is needed there; rays remain for the
//! other boxes (booleans' edges, inexact leaves).
//!
//! Knows the field and its tapes; nothing of the mesh beyond its vertices' positions.

use glam::DVec3;
use rayon::prelude::*;

use crate::csg::bounds::Aabb3;
use crate::mesh::deviation::FieldAt;
use crate::sdf::{DistanceField, PruneMode, Pruned, Tape};

/// Side of a box, in cells.
pub const SIDE: f64 = 4.0;
/// Each box is pruned over itself grown by this many cells on every side (the gradient's
/// central differences and rounding of the box index stay inside).
pub const PAD: f64 = 1.0;
/// Boxes per side of the coarse boxes pruned first.
const COARSE: i64 = 16;
/// Bits per axis of a packed box index.
const BITS: u32 = 21;

/// The field pruned to boxes around the mesh (module docs).
pub struct LocalField<'f> {
    full: &'f DistanceField,
    origin: DVec3,
    side: f64,
    pad: f64,
    /// Packed box indices, sorted, and each box's tape (`None`: read the whole field).
    keys: Vec<u64>,
    tapes: Vec<Option<Tape<'f>>>,
    /// Each box's sign-pruned tape when it is one exact leaf (module docs).
    exact: Vec<Option<Tape<'f>>>,
    /// Open-addressing table of `keys` (index + 1, 0 for empty; linear probing), a power
    /// of two at least twice as long: one or two probes where a binary search over a
    /// hundred thousand boxes was a chain of cache misses.
    table: Vec<u32>,
}

/// Fibonacci hashing of a packed box index into a table of `2^bits` slots.
fn slot(key: u64, bits: u32) -> usize {
    (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - bits)) as usize
}

struct Pruned2<'f> {
    key: u64,
    values: Option<Tape<'f>>,
    exact: Option<Tape<'f>>,
}

fn pack(c: [i64; 3]) -> u64 {
    ((c[0] as u64) << (2 * BITS)) | ((c[1] as u64) << BITS) | c[2] as u64
}

impl<'f> LocalField<'f> {
    /// Prunes `field` to the boxes holding `positions`, for a grid of cell size `h`.
    pub fn new(field: &'f DistanceField, positions: &[DVec3], h: f64) -> LocalField<'f> {
        let origin = positions
            .iter()
            .copied()
            .fold(DVec3::splat(f64::INFINITY), DVec3::min)
            - DVec3::splat(SIDE * h);
        let side = SIDE * h;
        let pad = PAD * h;
        let mut local = LocalField {
            full: field,
            origin,
            side,
            pad,
            keys: Vec::new(),
            tapes: Vec::new(),
            exact: Vec::new(),
            table: Vec::new(),
        };
        if !(side > 0.0 && origin.is_finite()) {
            return local;
        }
        let mut cells: Vec<[i64; 3]> = positions.iter().filter_map(|&p| local.cell(p)).collect();
        cells.par_sort_unstable_by_key(|&c| pack(c));
        cells.dedup();
        let aabb = |lo: [i64; 3], n: i64| {
            let lo = origin + DVec3::new(lo[0] as f64, lo[1] as f64, lo[2] as f64) * side;
            Aabb3::new(
                lo - DVec3::splat(pad),
                lo + DVec3::splat(n as f64 * side + pad),
            )
        };
        // Runs of boxes in one coarse box: cells sorted by packed index are grouped by
        // their coarse index only along z, so group explicitly.
        let mut by_coarse: Vec<([i64; 3], [i64; 3])> = cells
            .iter()
            .map(|&c| (c.map(|x| x.div_euclid(COARSE)), c))
            .collect();
        by_coarse.par_sort_unstable_by_key(|&(k, c)| (pack(k), pack(c)));
        let mut groups: Vec<&[([i64; 3], [i64; 3])]> = Vec::new();
        let mut rest = &by_coarse[..];
        while let Some(&(k, _)) = rest.first() {
            let n = rest.iter().take_while(|e| e.0 == k).count();
            groups.push(&rest[..n]);
            rest = &rest[n..];
        }
        let one_exact_leaf = |t: Tape<'f>| {
            let leaves = t.leaves();
            (leaves.len() == 1 && field.leaf_is_exact(leaves[0])).then_some(t)
        };
        let tapes: Vec<Vec<Pruned2<'f>>> = groups
            .par_iter()
            .map(|group| {
                let k = group[0].0;
                let coarse = field.prune(&aabb(k.map(|x| x * COARSE), COARSE), PruneMode::Values);
                group
                    .iter()
                    .map(|&(_, c)| {
                        let values = match &coarse {
                            Pruned::Tape(t) => match t.prune(&aabb(c, 1), PruneMode::Values) {
                                Pruned::Tape(t) => Some(t),
                                _ => None,
                            },
                            _ => None,
                        };
                        let exact = values.as_ref().and_then(|t| {
                            match t.prune(&aabb(c, 1), PruneMode::Sign) {
                                Pruned::Tape(t) => one_exact_leaf(t),
                                _ => None,
                            }
                        });
                        Pruned2 {
                            key: pack(c),
                            values,
                            exact,
                        }
                    })
                    .collect()
            })
            .collect();
        let mut all: Vec<Pruned2<'f>> = tapes.into_iter().flatten().collect();
        all.par_sort_unstable_by_key(|e| e.key);
        for e in all {
            local.keys.push(e.key);
            local.tapes.push(e.values);
            local.exact.push(e.exact);
        }
        let bits = (2 * local.keys.len())
            .next_power_of_two()
            .trailing_zeros()
            .max(1);
        local.table = vec![0; 1 << bits];
        for (i, &key) in local.keys.iter().enumerate() {
            let mut j = slot(key, bits);
            while local.table[j] != 0 {
                j = (j + 1) & (local.table.len() - 1);
            }
            local.table[j] = i as u32 + 1;
        }
        local
    }

    /// The lattice box holding `p`, if the lattice reaches it.
    fn cell(&self, p: DVec3) -> Option<[i64; 3]> {
        let c = ((p - self.origin) / self.side).floor();
        let limit = (1i64 << BITS) as f64;
        if c.cmpge(DVec3::ZERO).all() && c.cmplt(DVec3::splat(limit)).all() {
            Some([c.x as i64, c.y as i64, c.z as i64])
        } else {
            None
        }
    }

    /// The index of the box holding `p`, if one was pruned for it, and `p`'s distance to
    /// the boundary of the padded box.
    fn find(&self, p: DVec3) -> Option<(usize, f64)> {
        let c = self.cell(p)?;
        let i = self.index(pack(c))?;
        let lo = self.origin + DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64) * self.side
            - DVec3::splat(self.pad);
        let hi = lo + DVec3::splat(self.side + 2.0 * self.pad);
        Some((i, (p - lo).min(hi - p).min_element()))
    }

    /// The tape that answers for `p`, if one was pruned for its box.
    fn tape(&self, p: DVec3) -> Option<&Tape<'f>> {
        let i = self.index(pack(self.cell(p)?))?;
        self.tapes[i].as_ref()
    }

    /// The position of `key` in `keys`, if there.
    fn index(&self, key: u64) -> Option<usize> {
        let n = self.table.len();
        if n == 0 {
            return None;
        }
        let mut j = slot(key, n.trailing_zeros());
        loop {
            let i = self.table[j] as usize;
            if i == 0 {
                return None;
            }
            if self.keys[i - 1] == key {
                return Some(i - 1);
            }
            j = (j + 1) & (n - 1);
        }
    }

    /// The surface point nearest `p` and the unit outward normal there, where the box proves
    /// it (module docs): `p − f·∇f` for the exact leaf's field `f`, whose gradient (central
    /// differences of step `1e-4·h`) points away from the nearest surface point.
    pub fn nearest(&self, p: DVec3, h: f64) -> Option<(DVec3, DVec3)> {
        let (i, room) = self.find(p)?;
        let tape = self.exact[i].as_ref()?;
        let f = tape.distance(p);
        let e = 1e-4 * h;
        // (NaN fails this too.)
        if f.abs() + e > room || f.is_nan() {
            return None;
        }
        let d = |v: DVec3| tape.distance(p + v * e) - tape.distance(p - v * e);
        let g = DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z)).normalize_or_zero();
        (g != DVec3::ZERO).then(|| (p - f * g, g))
    }

    /// True if the surface is within `eps` of `p`, where the box proves it either way
    /// (module docs).
    pub fn exact_within(&self, p: DVec3, eps: f64) -> Option<bool> {
        let (i, room) = self.find(p)?;
        let d = self.exact[i].as_ref()?.distance(p).abs();
        (d.min(eps) <= room).then_some(d <= eps)
    }
}

impl FieldAt for LocalField<'_> {
    #[inline]
    fn at(&self, p: DVec3) -> f64 {
        match self.tape(p) {
            Some(t) => t.distance(p),
            None => self.full.distance(p),
        }
    }

    /// The exact distance to the surface where the box proves it (module docs).
    fn exact(&self, p: DVec3) -> Option<f64> {
        let (i, room) = self.find(p)?;
        let d = self.exact[i].as_ref()?.distance(p).abs();
        (d <= room).then_some(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(text: &str) -> (crate::csg::LoweredTree, f64) {
        let model = crate::lang::load_source(
            std::path::Path::new("t.scad"),
            text.into(),
            &Default::default(),
        );
        (crate::csg::lower(&model.tree).expect("lowers"), 0.05)
    }

    /// Points on a unit sphere about `c`, by a Fibonacci spiral.
    fn sphere_points(c: DVec3, r: f64, n: usize) -> Vec<DVec3> {
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let a = i as f64 * 2.399_963_229_728_653;
                let s = (1.0 - z * z).sqrt();
                c + r * DVec3::new(s * a.cos(), s * a.sin(), z)
            })
            .collect()
    }

    /// Two disjoint spheres: every box near one holds that sphere alone, so the pruned
    /// tapes give the whole field's values bit for bit and the exact distance is
    /// `| |p − c| − r |` (to rounding).
    #[test]
    fn two_spheres_read_the_same_values_and_the_exact_distance() {
        let (tree, h) = field_of("sphere(1); translate([3, 0, 0]) sphere(1);");
        let field = DistanceField::new(&tree);
        let centres = [DVec3::ZERO, DVec3::new(3.0, 0.0, 0.0)];
        let mesh: Vec<DVec3> = centres
            .iter()
            .flat_map(|&c| sphere_points(c, 1.0, 4000))
            .collect();
        let local = LocalField::new(&field, &mesh, h);
        let mut exact = 0;
        for (k, &c) in centres.iter().enumerate() {
            for (i, &q) in sphere_points(c, 1.0, 500).iter().enumerate() {
                // Off the surface by up to half a cell either way.
                let delta = h * (0.5 - (i % 11) as f64 / 10.0);
                let p = c + (q - c) * (1.0 + delta);
                assert_eq!(local.at(p).to_bits(), field.distance(p).to_bits(), "{p}");
                let truth = ((p - c).length() - 1.0).abs();
                if delta == 0.0 {
                    assert!(local.exact(p).is_some(), "{p} on the surface");
                }
                if let Some(d) = local.exact(p) {
                    exact += 1;
                    assert!((d - truth).abs() <= 1e-12, "sphere {k}: {d} vs {truth}");
                    assert_eq!(local.exact_within(p, 0.3 * h), Some(truth <= 0.3 * h));
                }
            }
        }
        // Only points whose box holds no mesh vertex lack a proof: some of those half a cell
        // off the sphere (958 of 1000 proved when written; the surface points all are).
        assert!(exact >= 900, "{exact} of 1000 proved");
    }

    /// On the rim where a cube's face meets the sphere cut out of it, two leaves make the
    /// surface: no exact distance is claimed there.
    #[test]
    fn no_exact_distance_where_two_leaves_meet() {
        let (tree, h) = field_of("difference() { cube(2, center = true); sphere(1.2); }");
        let field = DistanceField::new(&tree);
        let rim = DVec3::new(
            1.0,
            0.44f64.sqrt() / 2f64.sqrt(),
            0.44f64.sqrt() / 2f64.sqrt(),
        );
        let local = LocalField::new(&field, &[rim], h);
        assert_eq!(local.at(rim).to_bits(), field.distance(rim).to_bits());
        assert_eq!(local.exact(rim), None);
        assert_eq!(local.exact_within(rim, h), None);
    }
}
