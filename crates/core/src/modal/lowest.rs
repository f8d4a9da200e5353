//! The lowest undamped modes of a large model assembled sparse
//! ([`Model::assemble_sparse`](crate::Model::assemble_sparse)): shift-invert
//! Lanczos on K x = ω² M x without an n × n matrix.
//!
//! 1. The shift σ starts below every eigenvalue (K − σM positive definite,
//!    which its Cholesky factor proves), and a short pilot run moves it up
//!    to just below the lowest, so that the wanted θ = 1/(λ − σ) stand
//!    apart.
//! 2. Runs of [`super::lanczos`] lock converged pairs until `count` + 2 are
//!    held; each later run is M-orthogonal to the locked vectors, so a
//!    repeated eigenvalue's other copies are found.
//! 3. Sylvester's law of inertia checks that none is missing: the number of
//!    negative pivots of K − cM, for a point c between the last mode
//!    returned and the next (or below the cluster of equal eigenvalues the
//!    last ones belong to), equals the number of modes found below c.
//!    More runs follow if it is larger.
//!
//! Each mode's residual ‖K x − ω² M x‖ / ((‖K‖ + |ω²|‖M‖)‖x‖) is checked
//! as the dense [`undamped_modes`](super::undamped_modes) checks its own.

use super::lanczos::{self, Pair};
use super::pencil::{Pattern, Symmetric};
use super::undamped::{Mode, ModeKind, measure};
use crate::error::AnalysisError;
use crate::system::SparseSystem;

/// The most basis values the Lanczos runs keep at once (2^27, 1 GiB):
/// steps × coordinates.
pub const MAX_BASIS_VALUES: usize = 1 << 27;

/// The most modes one call finds.
pub const MAX_LOWEST: usize = 1000;

/// The lowest undamped modes of a sparse model.
#[derive(Debug, Clone, PartialEq)]
pub struct LowestModes {
    /// The modes, ascending in ω²; effective masses as in
    /// [`Mode::effective_mass`], `None` for a rigid-body mode.
    pub modes: Vec<Mode>,
    /// Largest relative residual, as [`super::Modes::residual`] (Frobenius
    /// norms of K and M).
    pub residual: f64,
    /// The shift σ the Lanczos runs used (rad²/s²).
    pub shift: f64,
    /// The point c (rad²/s²) below which Sylvester's inertia counted the
    /// eigenvalues: above the last mode returned, or, when the last modes
    /// returned belong to a cluster of equal eigenvalues that goes on
    /// beyond them, just below that cluster.
    pub checked_below: f64,
    /// Eigenvalues below [`LowestModes::checked_below`] by that count: every
    /// one of them was found (and is returned).
    pub count_below: usize,
    /// Lanczos steps taken in all runs.
    pub steps: usize,
}

/// The `count` lowest undamped modes of `sys`.
///
/// # Errors
/// [`AnalysisError::BadModeCount`] for a count of 0, above the model's
/// coordinates or above [`MAX_LOWEST`];
/// [`AnalysisError::MassNotPositiveDefinite`];
/// [`AnalysisError::TooLarge`] when the factor of K − σM or the basis would
/// pass [`super::pencil::MAX_FACTOR_VALUES`] or [`MAX_BASIS_VALUES`];
/// [`AnalysisError::NoConvergence`] when the runs do not find the modes the
/// inertia counts; [`AnalysisError::Inaccurate`] and
/// [`AnalysisError::NotFinite`] as for the dense modes;
/// [`AnalysisError::Nonlinear`] for a model with nonlinear elements.
///
/// # Examples
/// ```
/// use bodyvib_core::modal::lowest::lowest_modes;
/// let model = bodyvib_core::presets::load("seated7")?;
/// let lowest = lowest_modes(&model.assemble_sparse()?, 3)?;
/// let all = model.assemble()?.undamped_modes()?;
/// for (a, b) in lowest.modes.iter().zip(&all.modes) {
///     assert!((a.frequency_hz / b.frequency_hz - 1.0).abs() < 1e-9);
/// }
/// assert!(lowest.count_below >= 3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn lowest_modes(sys: &SparseSystem, count: usize) -> Result<LowestModes, AnalysisError> {
    sys.require_linear()?;
    let n = sys.n();
    if count == 0 || count > n || count > MAX_LOWEST {
        return Err(AnalysisError::BadModeCount {
            count,
            available: n.min(MAX_LOWEST),
        });
    }
    let blocks = [&sys.mass, &sys.damping, &sys.stiffness];
    if blocks.iter().any(|b| b.n() != n || b.m() != sys.m()) {
        return Err(AnalysisError::InconsistentSizes("the lowest modes"));
    }
    let mm = Symmetric::of(&sys.mass)?;
    let kk = Symmetric::of(&sys.stiffness)?;
    let pattern = Pattern::of(&kk, &mm)?;
    // M = M − 0·K: the same pattern, and proof that M is positive definite.
    let Some(mut mass) = pattern.cholesky(&mm, &kk, 0.0)? else {
        return Err(AnalysisError::MassNotPositiveDefinite);
    };
    let scale = largest(&mut mass, &kk, &mm);
    drop(mass);
    let (sigma, mut steps) = shift(&pattern, &kk, &mm, scale)?;
    let Some(mut factor) = pattern.cholesky(&kk, &mm, sigma)? else {
        return Err(AnalysisError::NoConvergence("the lowest modes (shift)"));
    };

    let mut locked: Vec<Pair> = Vec::new();
    let mut wanted = (count + 2).min(n);
    // Doubled after a run that converged nothing.
    let mut budget = 1;
    // A run finds one copy of each repeated eigenvalue at least: enough
    // rounds for the most copies there can be among the wanted.
    for round in 0..(wanted as u64 + 12) {
        if locked.len() < wanted {
            let need = wanted - locked.len();
            let room = n - locked.len();
            let max_steps = ((4 * need).max(2 * need + 40) * budget).min(room);
            let columns = max_steps + locked.len() + 1;
            if columns.saturating_mul(n) > MAX_BASIS_VALUES {
                return Err(AnalysisError::TooLarge {
                    what: "the Lanczos basis",
                    values: columns.saturating_mul(n),
                    limit: MAX_BASIS_VALUES,
                });
            }
            let run = lanczos::run(&mut factor, &mm, sigma, &locked, need, max_steps, round + 2)?;
            steps += run.steps;
            if run.pairs.is_empty() {
                if max_steps >= room {
                    return Err(AnalysisError::NoConvergence("the lowest modes"));
                }
                budget *= 2;
                continue;
            }
            // Each λ as its Rayleigh quotient with K and M themselves: the
            // Ritz value carries the solves' error (large next to a
            // rigid-body mode), the quotient only its square.
            locked.extend(run.pairs.into_iter().map(|mut p| {
                p.lambda = rayleigh(&kk, &mm, &p.x);
                p
            }));
            continue;
        }
        locked.sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
        let (cut, below) = cut(&locked, count, locked.len() >= n, scale);
        let Some(counted) = count_near(&pattern, &kk, &mm, cut, scale)? else {
            return Err(AnalysisError::NoConvergence(
                "the count of the lowest modes",
            ));
        };
        if counted == below {
            return modes(
                sys, &kk, &mm, locked, count, scale, sigma, cut, counted, steps,
            );
        }
        if counted < below || wanted >= n {
            return Err(AnalysisError::NoConvergence(
                "the lowest modes (the count disagrees)",
            ));
        }
        // Missed: as many more as the inertia says.
        wanted = (wanted + counted - below).min(n);
    }
    Err(AnalysisError::NoConvergence("the lowest modes"))
}

/// An estimate from below of the largest |ω²|, the scale the rigid-body
/// tolerance is relative to (as the dense modes' is to the largest): the
/// larger of maxᵢ Kᵢᵢ/Mᵢᵢ and the Rayleigh quotient after 30 steps of
/// power iteration on M⁻¹K (both are at most the largest).
fn largest(mass: &mut super::pencil::Factor<'_>, kk: &Symmetric, mm: &Symmetric) -> f64 {
    let diagonal = kk
        .diagonal()
        .iter()
        .zip(mm.diagonal())
        .map(|(k, m)| (k / m).abs())
        .fold(0.0f64, f64::max);
    let n = mm.n();
    let (mut x, mut kx, mut mx) = (lanczos::start(n, 99), vec![0.0; n], vec![0.0; n]);
    let mut quotient = 0.0f64;
    for _ in 0..30 {
        kk.times(&x, &mut kx);
        mm.times(&x, &mut mx);
        let (xkx, xmx) = (lanczos::dot(&x, &kx), lanczos::dot(&x, &mx));
        quotient = quotient.max((xkx / xmx).abs());
        mass.solve_in_place(&mut kx);
        let norm = lanczos::dot(&kx, &kx).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            break;
        }
        x.iter_mut().zip(&kx).for_each(|(a, b)| *a = b / norm);
    }
    let scale = diagonal.max(if quotient.is_finite() { quotient } else { 0.0 });
    if scale > 0.0 && scale.is_finite() {
        scale
    } else {
        1.0
    }
}

/// xᵀKx / xᵀMx.
fn rayleigh(kk: &Symmetric, mm: &Symmetric, x: &[f64]) -> f64 {
    let mut y = vec![0.0; x.len()];
    kk.times(x, &mut y);
    let xkx = lanczos::dot(x, &y);
    mm.times(x, &mut y);
    xkx / lanczos::dot(x, &y)
}

/// A shift just below the lowest eigenvalue, and the pilot's steps.
fn shift(
    pattern: &Pattern,
    kk: &Symmetric,
    mm: &Symmetric,
    scale: f64,
) -> Result<(f64, usize), AnalysisError> {
    // Just below zero (rigid-body modes, without making the lowest elastic
    // ones of a long chain, 10⁻¹⁰ of the scale, look alike), and further
    // down past unstable ones.
    let mut sigma0 = -1e-10 * scale;
    let mut factor = None;
    for _ in 0..40 {
        if let Some(f) = pattern.cholesky(kk, mm, sigma0)? {
            factor = Some(f);
            break;
        }
        sigma0 *= 10.0;
    }
    let Some(mut factor) = factor else {
        return Err(AnalysisError::NoConvergence(
            "the lowest modes (no shift below them)",
        ));
    };
    let n = mm.n();
    let pilot = lanczos::run(&mut factor, mm, sigma0, &[], 1, n.min(24), 1)?;
    let Some(estimate) = pilot.estimate else {
        return Ok((sigma0, pilot.steps));
    };
    // A rigid-body mode (ω² = 0 to rounding): a shift nearer zero would only
    // make K − σM more nearly singular; 10⁻⁶ of the scale below keeps the
    // rigid θ within 10⁶ of the elastic ones above that, so that the
    // orthogonalisation does not cancel away their digits.
    if estimate.abs() <= 1e-8 * scale {
        let sigma = sigma0.min(-1e-6 * scale);
        if pattern.cholesky(kk, mm, sigma)?.is_some() {
            return Ok((sigma, pilot.steps));
        }
        return Ok((sigma0, pilot.steps));
    }
    // The Ritz value is above the lowest eigenvalue; back off until K − σM
    // is positive definite.
    let mut sigma = sigma0 + 0.9 * (estimate - sigma0);
    for _ in 0..8 {
        if pattern.cholesky(kk, mm, sigma)?.is_some() {
            return Ok((sigma, pilot.steps));
        }
        sigma = sigma0 + 0.5 * (sigma - sigma0);
    }
    Ok((sigma0, pilot.steps))
}

/// A point c at which the inertia count proves the `count` lowest found,
/// and how many found lie below it: midway to the next distinct value found
/// after the `count`-th; above the last when every mode is found; else (the
/// `count`-th is one of equal values that go on past those found) midway
/// below that cluster, whose members are then all eigenpairs of its value.
fn cut(locked: &[Pair], count: usize, all: bool, scale: f64) -> (f64, usize) {
    let l: Vec<f64> = locked.iter().map(|p| p.lambda).collect();
    let apart = |a: f64, b: f64| b - a > 1e-8 * a.abs().max(b.abs()).max(1e-12 * scale);
    let margin = |v: f64| 1e-6 * v.abs().max(1e-6 * scale);
    let last = count - 1;
    let c = if count < l.len() && apart(l[last], l[count]) {
        0.5 * (l[last] + l[count])
    } else if all {
        l[l.len() - 1] + margin(l[l.len() - 1])
    } else {
        let mut s = last;
        while s > 0 && !apart(l[s - 1], l[s]) {
            s -= 1;
        }
        if s > 0 {
            0.5 * (l[s - 1] + l[s])
        } else {
            l[0] - margin(l[0])
        }
    };
    (c, l.iter().filter(|&&v| v < c).count())
}

/// The inertia count at `c`, nudged up a little when c is an eigenvalue.
fn count_near(
    pattern: &Pattern,
    kk: &Symmetric,
    mm: &Symmetric,
    c: f64,
    scale: f64,
) -> Result<Option<usize>, AnalysisError> {
    let mut c = c;
    for _ in 0..3 {
        if let Some(k) = pattern.count_below(kk, mm, c)? {
            return Ok(Some(k));
        }
        c += 1e-10 * c.abs().max(1e-6 * scale);
    }
    Ok(None)
}

#[allow(clippy::too_many_arguments)]
fn modes(
    sys: &SparseSystem,
    kk: &Symmetric,
    mm: &Symmetric,
    locked: Vec<Pair>,
    count: usize,
    scale: f64,
    shift: f64,
    checked_below: f64,
    count_below: usize,
    steps: usize,
) -> Result<LowestModes, AnalysisError> {
    let n = sys.n();
    let (norm_k, norm_m) = (kk.frobenius(), mm.frobenius());
    let inputs: Vec<(Vec<f64>, Vec<f64>)> = (0..sys.m())
        .map(|j| (sys.mass.input_column(j), sys.stiffness.input_column(j)))
        .collect();
    let (mut mx, mut kx) = (vec![0.0; n], vec![0.0; n]);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut residual = 0.0f64;
    let mut modes = Vec::with_capacity(count);
    for pair in locked.into_iter().take(count) {
        let mut shape = pair.x;
        mm.times(&shape, &mut mx);
        kk.times(&shape, &mut kx);
        // The Rayleigh quotient, with the matrices themselves: its error is
        // the square of the vector's, which the solves near a singular
        // K − σM (a rigid-body mode) limit.
        let (xkx, xmx) = (dot(&shape, &kx), dot(&shape, &mx));
        let lambda = xkx / xmx;
        if !lambda.is_finite() || shape.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NotFinite("the lowest modes"));
        }
        // Mass-normalised again (x Mx = 1 to rounding already).
        let norm = xmx.sqrt();
        shape.iter_mut().for_each(|v| *v /= norm);
        mx.iter_mut().for_each(|v| *v /= norm);
        kx.iter_mut().for_each(|v| *v /= norm);
        let (mut mode, res) = measure(lambda, shape, &mx, &kx, (norm_k, norm_m), scale);
        residual = residual.max(res);
        mode.effective_mass = inputs
            .iter()
            .map(|(mq, kq)| {
                (mode.kind != ModeKind::RigidBody)
                    .then(|| dot(&mode.shape, mq) - dot(&mode.shape, kq) / lambda)
                    .map(|g| g * g)
            })
            .collect();
        modes.push(mode);
    }
    // Refined values of a near-double pair may swap.
    modes.sort_by(|a, b| a.omega_squared.total_cmp(&b.omega_squared));
    if residual > 1e-8 {
        return Err(AnalysisError::Inaccurate {
            what: "lowest modes",
            residual,
        });
    }
    Ok(LowestModes {
        modes,
        residual,
        shift,
        checked_below,
        count_below,
        steps,
    })
}
