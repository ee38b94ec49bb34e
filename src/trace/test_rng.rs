//! A deterministic random source for the unit tests of the tracer and the mesher (SplitMix64, no
//! dependency), and the lowered tree of a source text. The integration tests have their
//! own in `tests/trace_common`, which unit tests cannot reach.

use glam::DVec3;

/// SplitMix64, uniform in [0, 1).
pub(crate) struct Rng(pub u64);

impl Rng {
    pub fn f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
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

/// The lowered tree of an OpenSCAD source text (which must load).
pub(crate) fn lowered(src: &str) -> crate::csg::lowered::LoweredTree {
    let model = crate::lang::load_source(
        std::path::Path::new("test.scad"),
        src.to_string(),
        &crate::lang::LoadOptions::default(),
    );
    assert!(!model.failed, "model failed: {:?}", model.errors().next());
    crate::csg::lower(&model.tree).expect("lowering")
}
