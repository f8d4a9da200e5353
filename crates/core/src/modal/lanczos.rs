//! Shift-invert Lanczos for the eigenvalues of K x = λ M x nearest above a
//! shift σ below them: the largest θ of T = (K − σM)⁻¹ M, which is
//! self-adjoint in the M inner product, with λ = σ + 1/θ (Ericsson and
//! Ruhe 1980; Grimes, Lewis and Simon 1994).
//!
//! The basis is kept and reorthogonalised in full, twice a step (classical
//! Gram–Schmidt in the M inner product), so no spurious copies appear. The
//! vectors `locked` are projected out of every step: a second run then
//! finds the other copy of a repeated eigenvalue, which one Krylov space
//! cannot hold.

use faer::{ColRef, Mat, MatRef, Side};

use super::pencil::{Factor, Symmetric};
use crate::error::AnalysisError;

/// A converged pair: λ (rad²/s²) and its M-normalised vector.
#[derive(Debug, Clone)]
pub(crate) struct Pair {
    pub lambda: f64,
    pub x: Vec<f64>,
}

/// What one run found.
pub(crate) struct Run {
    /// Converged pairs among the `wanted` largest θ, in descending θ.
    pub pairs: Vec<Pair>,
    /// Steps taken.
    pub steps: usize,
    /// σ + 1/θ for the largest Ritz value at the last check, converged or
    /// not (an upper bound of the lowest eigenvalue outside `locked`).
    pub estimate: Option<f64>,
}

/// Relative accuracy of θ, |β yₘ| ≤ TOL·θ, at which a Ritz pair counts as
/// converged.
const TOL: f64 = 1e-11;

/// How often (in steps) the Ritz values are computed.
const CHECK_EVERY: usize = 8;

/// Runs at most `max_steps` steps from a start vector made of `seed`,
/// M-orthogonal to `locked`, until the `wanted` largest θ have converged.
pub(crate) fn run(
    factor: &mut Factor<'_>,
    m: &Symmetric,
    sigma: f64,
    locked: &[Pair],
    wanted: usize,
    max_steps: usize,
    seed: u64,
) -> Result<Run, AnalysisError> {
    let n = m.n();
    // Columns: the locked vectors, then the basis; the products with them
    // are faer's (vectorised) matrix–vector products.
    let held = locked.len();
    let mut q = Mat::<f64>::zeros(n, held + max_steps + 1);
    for (c, p) in locked.iter().enumerate() {
        q.col_as_slice_mut(c).copy_from_slice(&p.x);
    }
    let (mut alpha, mut beta) = (Vec::with_capacity(max_steps), Vec::with_capacity(max_steps));
    let mut mw = vec![0.0; n];
    let mut w = start(n, seed);
    orthogonalise(&mut w, &mut mw, m, q.as_ref().subcols(0, held));
    if !normalise(&mut w, &mut mw, m) {
        return Ok(Run {
            pairs: Vec::new(),
            steps: 0,
            estimate: None,
        });
    }
    q.col_as_slice_mut(held).copy_from_slice(&w);
    let mut steps = 0;
    loop {
        let j = held + steps;
        // w = T q_j = (K − σM)⁻¹ M q_j
        m.times(q.col_as_slice(j), &mut w);
        factor.solve_in_place(&mut w);
        if w.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NotFinite("the lowest modes"));
        }
        m.times(&w, &mut mw);
        alpha.push(dot(q.col_as_slice(j), &mw));
        orthogonalise(&mut w, &mut mw, m, q.as_ref().subcols(0, j + 1));
        m.times(&w, &mut mw);
        let b = dot(&w, &mw).max(0.0).sqrt();
        steps += 1;
        let big = alpha.iter().fold(0.0f64, |s, a| s.max(a.abs()));
        // An invariant subspace (b tiny next to α) makes every Ritz pair
        // exact. (Written so that a NaN b also counts as the end.)
        let invariant = b.partial_cmp(&(1e-13 * big)) != Some(std::cmp::Ordering::Greater);
        if invariant || steps >= max_steps || steps.is_multiple_of(CHECK_EVERY) {
            let (theta, y) = ritz(&alpha, &beta)?;
            let residual = |r: usize| {
                if invariant {
                    0.0
                } else {
                    (b * y[(steps - 1, r)]).abs()
                }
            };
            // θ descending: the largest first.
            let top = wanted.min(steps);
            let converged = (0..top).all(|r| residual(r) <= TOL * theta[r].abs());
            if converged || invariant || steps >= max_steps {
                let basis = q.as_ref().subcols(held, steps);
                let pairs = (0..top)
                    .filter(|&r| residual(r) <= TOL * theta[r].abs() && theta[r] > 0.0)
                    .map(|r| Pair {
                        lambda: sigma + 1.0 / theta[r],
                        x: (basis * y.col(r)).iter().copied().collect(),
                    })
                    .collect();
                let estimate = (theta[0] > 0.0).then(|| sigma + 1.0 / theta[0]);
                return Ok(Run {
                    pairs,
                    steps,
                    estimate,
                });
            }
        }
        beta.push(b);
        let inv = 1.0 / b;
        q.col_as_slice_mut(held + steps)
            .iter_mut()
            .zip(&w)
            .for_each(|(x, v)| *x = v * inv);
    }
}

/// The eigenvalues of the tridiagonal matrix (α on the diagonal, β beside),
/// descending, and their vectors as columns.
fn ritz(alpha: &[f64], beta: &[f64]) -> Result<(Vec<f64>, Mat<f64>), AnalysisError> {
    let k = alpha.len();
    let t = Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
        0 => alpha[i],
        1 => beta[i.min(j)],
        _ => 0.0,
    });
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| AnalysisError::NoConvergence("the lowest modes (Ritz values)"))?;
    // faer gives them ascending.
    let order: Vec<usize> = (0..k).rev().collect();
    let theta = order.iter().map(|&r| evd.S()[r]).collect();
    let y = Mat::from_fn(k, k, |i, c| evd.U()[(i, order[c])]);
    Ok((theta, y))
}

/// w ← w − V Vᵀ M w over the columns of `v`, twice ("twice is enough":
/// Giraud et al. 2005); `mw` is scratch.
fn orthogonalise(w: &mut [f64], mw: &mut [f64], m: &Symmetric, v: MatRef<'_, f64>) {
    if v.ncols() == 0 {
        return;
    }
    for _ in 0..2 {
        m.times(w, mw);
        let h = v.transpose() * ColRef::from_slice(mw);
        let update = v * &h;
        w.iter_mut().zip(update.iter()).for_each(|(a, b)| *a -= b);
    }
}

/// w ← w / ‖w‖_M; false when w is (numerically) zero.
fn normalise(w: &mut [f64], mw: &mut [f64], m: &Symmetric) -> bool {
    m.times(w, mw);
    let norm = dot(w, mw).max(0.0).sqrt();
    if norm > 0.0 && norm.is_finite() {
        w.iter_mut().for_each(|v| *v /= norm);
        true
    } else {
        false
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A start vector with every component present, the same for a seed on
/// every machine (a linear congruential sequence; Knuth's MMIX constants).
pub(crate) fn start(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            // 53 random bits in [0, 1), centred: −½ to ½.
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect()
}
