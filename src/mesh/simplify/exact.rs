//! The acceptance test of a collapse against the exact solid: is a point within `ε` of the
//! exact surface? Where the point's box holds one exact leaf, the leaf's field is the
//! distance and answers both ways ([`LocalField::exact_within`]; the deviation report
//! measures such a point the same way). Elsewhere a surface point found by the tracer at
//! distance `d ≤ ε` proves it (the same upper bound the deviation report uses,
//! [`crate::mesh::deviation`]); first along the given direction with a short ray, then by
//! the deviation report's own distance (normal, field gradient, axes); there a point is
//! never accepted on the field's value alone, which is only a lower bound. The field is
//! read through [`LocalField`] (the same values, fewer leaves). Knows the tracer and the
//! field.

use glam::DVec3;

use crate::mesh::deviation::{self, FieldAt};
use crate::mesh::local_field::LocalField;
use crate::mesh::refine::gradient;
use crate::sdf::DistanceField;
use crate::trace::{Intervals, Ray, Tracer};

/// The exact solid, as the simplifier sees it.
pub struct Surface<'a, 't> {
    pub tracer: &'a Tracer<'t>,
    pub field: &'a DistanceField,
    /// The grid's cell size (the reach of the deviation report's searches).
    pub h: f64,
}

/// [`Surface`] with its field pruned around the mesh: what the collapse tests ask.
pub struct Exact<'a, 't> {
    pub tracer: &'a Tracer<'t>,
    pub field: &'a LocalField<'a>,
    pub h: f64,
}

impl Exact<'_, '_> {
    /// True if a point of the exact surface lies within `eps` of `p` (searching along `dir`
    /// first).
    pub fn within(&self, p: DVec3, dir: DVec3, eps: f64) -> bool {
        if let Some(near) = self.field.exact_within(p, eps) {
            return near;
        }
        let reach = 2.0 * eps + 1e-12 * self.h;
        if deviation::along(self.tracer, p, dir.normalize_or_zero(), reach) <= eps {
            return true;
        }
        // The field is a lower bound on the distance: beyond eps, nothing can be closer.
        if self.field.at(p).abs() > eps {
            return false;
        }
        deviation::distance(self.tracer, self.field, p, dir.normalize_or_zero(), self.h) <= eps
    }

    /// An exact surface point near `p` within `reach`, and the exact unit normal there: the
    /// nearest where the box proves it ([`LocalField::nearest`]), else the nearest along the
    /// line through `p` in direction `dir`.
    pub fn point_along(&self, p: DVec3, dir: DVec3, reach: f64) -> Option<(DVec3, DVec3)> {
        let dir = dir.normalize_or_zero();
        if dir == DVec3::ZERO {
            return None;
        }
        if let Some((s, n)) = self.field.nearest(p, self.h) {
            return ((s - p).length() <= reach).then_some((s, n));
        }
        let ray = Ray::new(p, dir);
        let mut out = Intervals::new();
        self.tracer.intervals(&ray, -reach, reach, &mut out);
        let mut best: Option<(f64, DVec3, DVec3)> = None;
        for iv in &out {
            for c in [iv.enter, iv.exit] {
                if !c.is_clipped()
                    && c.normal != DVec3::ZERO
                    && best.is_none_or(|b| c.t.abs() < b.0)
                {
                    best = Some((c.t.abs(), ray.at(c.t), c.normal));
                }
            }
        }
        best.map(|b| (b.1, b.2))
    }

    /// True if the deviation report will measure vertex `p` within `eps` whatever its
    /// normal is then: it reports either a distance it found within twice the field's
    /// value, or at most the distance along the field's gradient, so both are held to `eps`.
    pub fn vertex_within(&self, p: DVec3, eps: f64) -> bool {
        // Where the distance is exact, the measure reports it whatever the normal.
        if let Some(near) = self.field.exact_within(p, eps) {
            return near;
        }
        2.0 * self.field.at(p).abs() + 1e-12 * self.h <= eps
            && deviation::along(
                self.tracer,
                p,
                gradient(self.field, p, self.h),
                4.0 * self.h,
            ) <= eps
    }
}
