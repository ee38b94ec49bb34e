//! Shared helpers of the `trace_*` integration tests: models from OpenSCAD source, a small
//! deterministic random generator, and ray/point samplers.
#![allow(dead_code)]

use std::path::Path;

use csgkit::csg::lowered::LoweredTree;
use csgkit::lang::{LoadOptions, load_source};
use csgkit::trace::{Intervals, Ray, Tracer};
use glam::DVec3;

/// Evaluates and lowers OpenSCAD source; panics on errors.
pub fn lowered(src: &str) -> LoweredTree {
    let model = load_source(
        Path::new("test.scad"),
        src.to_string(),
        &LoadOptions::default(),
    );
    assert!(!model.failed, "model failed: {:?}", model.errors().next());
    csgkit::csg::lower(&model.tree).expect("lowering")
}

/// A SplitMix64 generator: deterministic, no dependency.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f64()
    }

    /// Uniform on the unit sphere.
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length_squared();
            if l > 1e-6 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }

    pub fn in_box(&mut self, min: DVec3, max: DVec3) -> DVec3 {
        DVec3::new(
            self.range(min.x, max.x),
            self.range(min.y, max.y),
            self.range(min.z, max.z),
        )
    }
}

/// A random ray through the (enlarged) box of the model.
pub fn random_ray(rng: &mut Rng, tracer: &Tracer) -> Ray {
    let b = tracer.tree().bbox().unwrap();
    let c = b.center();
    let h = b.size() * 0.75 + DVec3::splat(1e-9 * tracer.scale());
    let target = rng.in_box(c - h, c + h);
    let d = rng.unit();
    let r = b.size().length() * 1.5 + 1e-9;
    Ray::new(target - d * r, d)
}

/// Total length of a list.
pub fn total(list: &Intervals) -> f64 {
    list.iter().map(|i| i.len()).sum()
}

/// All intervals along the whole line.
pub fn all(tracer: &Tracer, ray: &Ray) -> Intervals {
    let mut out = Intervals::new();
    tracer.intervals(ray, f64::NEG_INFINITY, f64::INFINITY, &mut out);
    out
}
