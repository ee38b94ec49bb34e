//! Which light next-event estimation asks at a shading point: one light, chosen with
//! probability proportional to an estimate of its emitted power (the "power light sampler"
//! of PBRT 4th ed., §12.6.2), so that a dim fill light does not take as many samples as the
//! key light. Any probabilities that are positive wherever a light can contribute keep the
//! estimator unbiased (each sample is divided by its probability, and MIS weights use the
//! same probabilities); the power only lowers the variance. Every light keeps at least
//! [`FLOOR`] of the mean probability, so a badly estimated light is still found.
//!
//! Knows only the powers, nothing of the lights or the solid.

/// The least probability of a light, as a fraction of the mean (`1/n`).
pub const FLOOR: f64 = 0.01;

/// Choice probabilities and their running sums.
#[derive(Debug, Clone, Default)]
pub struct LightChoice {
    probability: Vec<f64>,
    cdf: Vec<f64>,
}

impl LightChoice {
    /// Probabilities proportional to `powers` (non-finite or negative counted as 0), each at
    /// least `FLOOR / n`; uniform when no power is positive.
    pub fn new(powers: &[f64]) -> LightChoice {
        let n = powers.len();
        if n == 0 {
            return LightChoice::default();
        }
        let clean: Vec<f64> = powers
            .iter()
            .map(|&p| if p.is_finite() && p > 0.0 { p } else { 0.0 })
            .collect();
        let total: f64 = clean.iter().sum();
        let weights: Vec<f64> = if total > 0.0 && total.is_finite() {
            let floor = FLOOR * total / n as f64;
            clean.iter().map(|&p| p.max(floor)).collect()
        } else {
            vec![1.0; n]
        };
        let sum: f64 = weights.iter().sum();
        let probability: Vec<f64> = weights.iter().map(|w| w / sum).collect();
        let mut cdf = Vec::with_capacity(n);
        let mut acc = 0.0;
        for p in &probability {
            acc += p;
            cdf.push(acc);
        }
        LightChoice { probability, cdf }
    }

    /// The probability of choosing light `i`.
    #[inline]
    pub fn probability(&self, i: usize) -> f64 {
        self.probability.get(i).copied().unwrap_or(0.0)
    }

    /// The light chosen by `u` in [0, 1): the first whose running sum exceeds `u`.
    pub fn choose(&self, u: f64) -> usize {
        let n = self.cdf.len();
        self.cdf
            .partition_point(|&c| c <= u)
            .min(n.saturating_sub(1))
    }

    pub fn len(&self) -> usize {
        self.probability.len()
    }

    pub fn is_empty(&self) -> bool {
        self.probability.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_to_power_with_a_floor() {
        let c = LightChoice::new(&[1.0, 9.0]);
        assert!((c.probability(0) - 0.1).abs() < 1e-15);
        assert!((c.probability(1) - 0.9).abs() < 1e-15);
        // A zero-power light keeps FLOOR of the mean.
        let z = LightChoice::new(&[0.0, 1.0]);
        let floor = FLOOR * 0.5;
        assert!((z.probability(0) - floor / (1.0 + floor)).abs() < 1e-15);
        // Nothing known: uniform.
        let u = LightChoice::new(&[0.0, f64::NAN, -1.0]);
        for i in 0..3 {
            assert!((u.probability(i) - 1.0 / 3.0).abs() < 1e-15);
        }
    }

    #[test]
    fn choices_follow_the_probabilities() {
        let c = LightChoice::new(&[1.0, 2.0, 7.0]);
        let n = 100_000;
        let mut counts = [0usize; 3];
        for k in 0..n {
            counts[c.choose((k as f64 + 0.5) / n as f64)] += 1;
        }
        // Stratified u: each count is within one of n·p.
        for (i, &m) in counts.iter().enumerate() {
            assert!(
                (m as f64 - n as f64 * c.probability(i)).abs() <= 1.0,
                "{i}: {m}"
            );
        }
        assert_eq!(c.choose(0.0), 0);
        assert_eq!(c.choose(1.0 - 1e-17), 2);
    }
}
