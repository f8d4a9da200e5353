//! Several starts for a fit: a seeded Latin hypercube of the factors in
//! ln-space (McKay, Beckman and Conover, *Technometrics* 21, 1979), so that
//! each free parameter's range is covered in equal strata, and the best of
//! the fits from them.

use rand::rngs::StdRng;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use super::fitted::Fitted;
use super::lm::Options;
use super::problem::{FitError, Free, Problem};

/// Most starts asked for at once.
pub const MAX_STARTS: usize = 10_000;

/// `count` start factors for `free`: the first is the model's own values
/// (factor 1, clamped into the bounds), the others a Latin hypercube in
/// ln-factor space, the same for the same `seed`.
///
/// # Example
/// ```
/// use bodyvib_core::fit::{Free, starts::latin_hypercube};
/// let free = [Free { name: "k1z".into(), lower: 0.5, upper: 2.0 }];
/// let s = latin_hypercube(&free, 5, 7);
/// assert_eq!(s.len(), 5);
/// assert_eq!(s[0], vec![1.0]);
/// assert!(s.iter().all(|x| (0.5..=2.0).contains(&x[0])));
/// assert_eq!(s, latin_hypercube(&free, 5, 7));
/// ```
pub fn latin_hypercube(free: &[Free], count: usize, seed: u64) -> Vec<Vec<f64>> {
    let count = count.clamp(1, MAX_STARTS);
    let mut rng = StdRng::seed_from_u64(seed);
    let others = count - 1;
    // Per parameter, the strata 0..others in a random order.
    let columns: Vec<Vec<f64>> = free
        .iter()
        .map(|f| {
            let (lo, hi) = (f.lower.ln(), f.upper.ln());
            let mut strata: Vec<usize> = (0..others).collect();
            strata.shuffle(&mut rng);
            strata
                .into_iter()
                .map(|k| {
                    let u = lo + (hi - lo) * (k as f64 + rng.random::<f64>()) / others as f64;
                    // exp(ln x) may round outside [LO, HI].
                    u.exp().clamp(f.lower, f.upper)
                })
                .collect()
        })
        .collect();
    let own: Vec<f64> = free
        .iter()
        .map(|f| 1.0f64.clamp(f.lower, f.upper))
        .collect();
    std::iter::once(own)
        .chain((0..others).map(|s| columns.iter().map(|c| c[s]).collect()))
        .collect()
}

/// The fit from each start, and which is best (least cost among those that
/// converged, else among all).
#[derive(Debug, Clone, PartialEq)]
pub struct Starts {
    /// Every start's outcome, in the order of the starts; `None` where the
    /// model's response could not be computed at the start.
    pub fits: Vec<Option<Fitted>>,
    /// Index of the best in `fits`.
    pub best: usize,
}

/// Relative excess over the best cost within which another optimum is
/// "of similar cost".
pub const SIMILAR_COST: f64 = 0.05;

/// Least difference of ln-factors (about 5 %) that makes two optima
/// different.
pub const DIFFERENT_OPTIMUM: f64 = 0.05;

impl Starts {
    /// The best fit.
    pub fn best(&self) -> Option<&Fitted> {
        self.fits.get(self.best).and_then(Option::as_ref)
    }

    /// A warning when other starts converged to optima whose cost is within
    /// [`SIMILAR_COST`] of the best but whose factors differ from it by more
    /// than [`DIFFERENT_OPTIMUM`] in ln: the data may not determine the
    /// parameters uniquely.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::fit::{Fitted, Free, starts::Starts};
    /// let at = |x: f64, cost: f64| Some(Fitted {
    ///     factors: vec![x], cost, residual_rms: 0.0, converged: true, iterations: 1,
    ///     evaluations: 1, jacobian: faer::Mat::zeros(0, 1), std_error: vec![None],
    ///     correlation: vec![],
    /// });
    /// let free = [Free { name: "k".into(), lower: 0.1, upper: 10.0 }];
    /// let s = Starts { fits: vec![at(1.0, 1.0), at(2.0, 1.01), at(1.001, 1.0)], best: 0 };
    /// assert_eq!(s.warnings(&free), vec![
    ///     "1 of 3 starts ended at another optimum within 5 % of the best cost \
    ///      (`k` 2 against 1): the data may not determine the parameters uniquely".to_string(),
    /// ]);
    /// ```
    pub fn warnings(&self, free: &[Free]) -> Vec<String> {
        let Some(best) = self.best() else {
            return Vec::new();
        };
        let others: Vec<&Fitted> = (self.fits.iter().enumerate())
            .filter(|(i, _)| *i != self.best)
            .filter_map(|(_, f)| f.as_ref())
            .filter(|f| {
                f.converged && f.cost <= best.cost * (1.0 + SIMILAR_COST) + f64::MIN_POSITIVE
            })
            .filter(|f| {
                f.factors
                    .iter()
                    .zip(&best.factors)
                    .any(|(a, b)| (a / b).ln().abs() > DIFFERENT_OPTIMUM)
            })
            .collect();
        let Some(first) = others.first() else {
            return Vec::new();
        };
        // The parameter that differs most, as an example.
        let (p, _) = (first.factors.iter().zip(&best.factors))
            .map(|(a, b)| (a / b).ln().abs())
            .enumerate()
            .fold((0, 0.0), |m, (i, d)| if d > m.1 { (i, d) } else { m });
        vec![format!(
            "{} of {} starts ended at another optimum within {} % of the best cost (`{}` {} against {}): \
             the data may not determine the parameters uniquely",
            others.len(),
            self.fits.len(),
            SIMILAR_COST * 100.0,
            free.get(p).map_or("?", |f| f.name.as_str()),
            super::figure(first.factors[p]),
            super::figure(best.factors[p]),
        )]
    }
}

/// Fits `problem` from every start, in parallel on rayon's pool, and keeps
/// the best.
///
/// # Errors
/// [`FitError::BadStart`] for a start that is not one factor a free
/// parameter within its bounds; [`FitError::Sensitivity`] when no start
/// could be evaluated at all.
pub fn fit_from(
    problem: &Problem,
    starts: &[Vec<f64>],
    options: &Options,
) -> Result<Starts, FitError> {
    fit_from_with(problem, starts, options, &|| {})
}

/// As [`fit_from`], calling `done` as each start's fit ends (from the
/// thread that ran it), for a progress bar.
///
/// # Errors
/// As [`fit_from`].
pub fn fit_from_with(
    problem: &Problem,
    starts: &[Vec<f64>],
    options: &Options,
    done: &(dyn Fn() + Sync),
) -> Result<Starts, FitError> {
    let results: Vec<Result<Fitted, FitError>> = starts
        .par_iter()
        .map(|start| {
            let r = problem.solve(start, options);
            done();
            r
        })
        .collect();
    let mut fits = Vec::with_capacity(starts.len());
    let mut last_error = None;
    for r in results {
        match r {
            Ok(f) => fits.push(Some(f)),
            Err(e @ FitError::Sensitivity(_)) => {
                last_error = Some(e);
                fits.push(None);
            }
            Err(e) => return Err(e),
        }
    }
    let key = |f: &Fitted| (!f.converged, f.cost);
    let best = (fits.iter().enumerate())
        .filter_map(|(i, f)| f.as_ref().map(|f| (i, key(f))))
        .min_by(|a, b| a.1.0.cmp(&b.1.0).then(a.1.1.total_cmp(&b.1.1)))
        .map(|(i, _)| i);
    match (best, last_error) {
        (Some(best), _) => Ok(Starts { fits, best }),
        (None, Some(e)) => Err(e),
        (None, None) => Err(FitError::BadStart),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stratum_of_every_parameter_is_hit_once() {
        let free = [
            Free {
                name: "a".into(),
                lower: 0.1,
                upper: 10.0,
            },
            Free {
                name: "b".into(),
                lower: 0.5,
                upper: 0.5,
            },
            Free {
                name: "c".into(),
                lower: 2.0,
                upper: 8.0,
            },
        ];
        let n = 40;
        let s = latin_hypercube(&free, n + 1, 3);
        // The model's own values first, clamped into the bounds.
        assert_eq!(s[0], vec![1.0, 0.5, 2.0]);
        for (p, f) in free.iter().enumerate() {
            let (lo, hi) = (f.lower.ln(), f.upper.ln());
            let mut hit = vec![0; n];
            for x in &s[1..] {
                assert!(x[p] >= f.lower && x[p] <= f.upper);
                if hi > lo {
                    let k = (((x[p].ln() - lo) / (hi - lo)) * n as f64).floor() as usize;
                    hit[k.min(n - 1)] += 1;
                }
            }
            if hi > lo {
                assert!(hit.iter().all(|h| *h == 1), "{}: {hit:?}", f.name);
            }
        }
        assert_ne!(s, latin_hypercube(&free, n + 1, 4));
    }
}
