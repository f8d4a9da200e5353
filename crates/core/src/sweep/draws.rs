//! The factors of a variant: SplitMix64 streams per variant (so rows do not
//! depend on threads or order), each distribution's transform of a
//! standard normal deviate, and a sensitivity design's probabilities as
//! factors.

use super::{Distribution, Vary, distribution};

/// SplitMix64: a small, well-tested generator, one stream per variant.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal deviate (Box–Muller, one of the pair).
    fn normal(&mut self) -> f64 {
        // 1 − u in (0, 1]: the logarithm is finite.
        let (u, v) = (1.0 - self.unit(), self.unit());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The factors of variant `index`. Independent uniform draws take one
/// uniform number each (as they always have, so that a seed gives the rows
/// it gave); any other draw, or any draw under a correlation `chol` (the
/// lower Cholesky factor of the draws' correlation), is the distribution's
/// transform of a standard normal deviate.
pub fn factors(vary: &[Vary], seed: u64, index: usize, chol: Option<&[f64]>) -> Vec<f64> {
    let mut rng = SplitMix(seed ^ (index as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93));
    rng.next();
    let draws = vary.iter().map(|v| v.draw + 1).max().unwrap_or(0);
    let plain = chol.is_none()
        && vary
            .iter()
            .all(|v| matches!(v.distribution, Distribution::Uniform { .. }));
    if plain {
        // One uniform per draw, in the order of the draws.
        let u: Vec<f64> = (0..draws).map(|_| rng.unit()).collect();
        return vary
            .iter()
            .map(|v| match v.distribution {
                Distribution::Uniform { lo, hi } => lo + (hi - lo) * u[v.draw],
                d => d.mean(),
            })
            .zip(vary)
            .map(|(f, v)| power(f, v.power))
            .collect();
    }
    let mut z: Vec<f64> = (0..draws).map(|_| rng.normal()).collect();
    if let Some(l) = chol {
        z = (0..draws)
            .map(|i| (0..=i).map(|j| l[i * draws + j] * z[j]).sum())
            .collect();
    }
    vary.iter()
        .map(|v| power(v.distribution.at(z[v.draw]), v.power))
        .collect()
}

/// The factors of each [`Vary`] at the probabilities `u`, one per draw in
/// (0, 1): each distribution's inverse CDF at its draw's probability, to the
/// [`Vary::power`] (a sensitivity design's point as a variant's factors).
///
/// # Example
/// ```
/// use bodyvib_core::sweep::{Vary, factors_at};
/// let v = [Vary::uniform(0, 0.8, 1.2, 0), Vary::uniform(1, 2.0, 4.0, 1)];
/// let f = factors_at(&v, &[0.5, 0.25]);
/// assert!((f[0] - 1.0).abs() < 1e-12 && (f[1] - 2.5).abs() < 1e-12);
/// ```
pub fn factors_at(vary: &[Vary], u: &[f64]) -> Vec<f64> {
    vary.iter()
        .map(|v| {
            let p = u.get(v.draw).copied().unwrap_or(f64::NAN);
            power(v.distribution.at(distribution::normal_quantile(p)), v.power)
        })
        .collect()
}

/// `f` to the power `p` (`f` itself for 1, so that the rows stay exact).
fn power(f: f64, p: i32) -> f64 {
    if p == 1 { f } else { f.powi(p) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_are_reproducible_uniform_and_independent_of_order() {
        let vary = vec![Vary::uniform(0, 0.8, 1.2, 0), Vary::uniform(1, 2.0, 3.0, 1)];
        let a: Vec<Vec<f64>> = (0..2000).map(|i| factors(&vary, 7, i, None)).collect();
        let b: Vec<Vec<f64>> = (0..2000)
            .rev()
            .map(|i| factors(&vary, 7, i, None))
            .collect();
        assert!(a.iter().zip(b.iter().rev()).all(|(x, y)| x == y));
        assert_ne!(factors(&vary, 8, 0, None), a[0]);
        let mean: f64 = a.iter().map(|f| f[0]).sum::<f64>() / 2000.0;
        assert!((mean - 1.0).abs() < 0.01, "{mean}");
        assert!(
            a.iter()
                .all(|f| (0.8..1.2).contains(&f[0]) && (2.0..3.0).contains(&f[1]))
        );
        // Uniform: the variance of U(0.8, 1.2) is 0.4²/12.
        let var: f64 = a.iter().map(|f| (f[0] - mean).powi(2)).sum::<f64>() / 2000.0;
        assert!((var / (0.16 / 12.0) - 1.0).abs() < 0.1, "{var}");
    }
}
