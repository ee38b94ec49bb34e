//! Deterministic random numbers per camera sample: a PCG32 stream (O'Neill, "PCG: A Family
//! of Simple Fast Space-Efficient Statistically Good Algorithms for Random Number
//! Generation", 2014) whose state and stream are a hash of (seed, pixel, sample index).
//!
//! Every pixel sample owns its own stream, so the image does not depend on which thread
//! rendered which tile, nor in what order. Knows nothing of rays or scenes.

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A PCG32 (XSH-RR) generator.
#[derive(Debug, Clone)]
pub struct Sampler {
    state: u64,
    inc: u64,
}

const PCG_MULT: u64 = 6_364_136_223_846_793_005;

impl Sampler {
    /// The stream of sample `sample` of pixel `pixel` (row-major index) under `seed`.
    pub fn for_sample(seed: u64, pixel: u64, sample: u64) -> Sampler {
        let a = mix64(seed ^ 0x9e37_79b9_7f4a_7c15);
        let b = mix64(a ^ pixel.wrapping_mul(0xd1b5_4a32_d192_ed03));
        let c = mix64(b ^ sample.wrapping_mul(0x8cb9_2ba7_2f3d_8dd7));
        let mut s = Sampler {
            state: 0,
            inc: (mix64(c ^ 0x5851_f42d_4c95_7f2d) << 1) | 1,
        };
        s.next_u32();
        s.state = s.state.wrapping_add(c);
        s.next_u32();
        s
    }

    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(PCG_MULT).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// Uniform in [0, 1), 53 random bits.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        let hi = (self.next_u32() as u64) << 21;
        let lo = (self.next_u32() as u64) >> 11;
        ((hi | lo) as f64) * (1.0 / (1u64 << 53) as f64)
    }

    /// Two uniforms in [0, 1).
    #[inline]
    pub fn next_2d(&mut self) -> (f64, f64) {
        (self.next_f64(), self.next_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let mut a = Sampler::for_sample(1, 2, 3);
        let mut b = Sampler::for_sample(1, 2, 3);
        let mut c = Sampler::for_sample(1, 2, 4);
        let xa: Vec<u32> = (0..8).map(|_| a.next_u32()).collect();
        let xb: Vec<u32> = (0..8).map(|_| b.next_u32()).collect();
        let xc: Vec<u32> = (0..8).map(|_| c.next_u32()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }

    #[test]
    fn uniform_mean_and_variance() {
        // Mean 1/2 and variance 1/12 of U[0,1); with n = 200 000 the standard errors are
        // 6.5e-4 and 1.9e-4, so 5σ bounds are 3.3e-3 and 1e-3.
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let x = Sampler::for_sample(7, i, 0).next_f64();
            assert!((0.0..1.0).contains(&x));
            s1 += x;
            s2 += x * x;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!((mean - 0.5).abs() < 3.3e-3, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 1e-3, "{var}");
    }
}
