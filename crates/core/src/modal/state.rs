//! Eigen-decomposition of the first-order (state-space) form
//!
//! ```text
//! d/dt [q; q̇] = A [q; q̇],   A = [0, I; −M⁻¹K, −M⁻¹C].
//! ```
//!
//! The real Schur form is used for models of 64 states or more whose
//! undamped frequencies do not repeat; faer's real `eigen()` can return
//! wrong vectors for repeated complex pairs, so the others — and any real
//! decomposition whose residual fails — go to the complex solver, which does
//! not split pairs at all ([`Solver`]).

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Mat, c64};

use super::undamped::{Modes, mass_factor};
use crate::error::AnalysisError;
use crate::system::System;

/// Poles and eigenvectors of the state matrix.
#[derive(Debug, Clone)]
pub struct StateEigen {
    /// The state matrix A (2n×2n).
    pub a: Mat<f64>,
    /// Poles λ (1/s), in the solver's order.
    pub poles: Vec<c64>,
    /// Right eigenvectors, one column a pole.
    pub vectors: Mat<c64>,
    /// Largest relative residual ‖A v − λ v‖ / ((‖A‖ + |λ|)‖v‖).
    pub residual: f64,
    /// Which decomposition gave the poles and vectors.
    pub solver: Solver,
}

/// The eigen-solver a [`StateEigen`] came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The real Schur form (models of 64 states or more whose undamped
    /// frequencies do not repeat).
    RealSchur,
    /// The complex Schur form (small models, repeated frequencies, or a real
    /// decomposition whose residual failed).
    Complex,
}

/// Builds A for `sys`.
///
/// # Errors
/// [`AnalysisError::NoConvergence`] (`"the Cholesky factor of the mass
/// matrix"`) when M is not positive definite.
pub fn state_matrix(sys: &System) -> Result<Mat<f64>, AnalysisError> {
    let n = sys.n();
    let llt = mass_factor(sys)?;
    let mk = llt.solve(&sys.stiffness.qq);
    let mc = llt.solve(&sys.damping.qq);
    Ok(Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    }))
}

/// Decomposes the state matrix of `sys`.
///
/// # Errors
/// As [`state_matrix`]; [`AnalysisError::NoConvergence`] (`"the damped
/// modes"`) when the complex eigen-solver does not converge;
/// [`AnalysisError::NotFinite`] when the state matrix or its poles are not
/// finite (entries beyond double precision);
/// [`AnalysisError::Inaccurate`] (`"damped modes"`) when the largest relative
/// residual ‖A v − λ v‖ / ((‖A‖ + |λ|)‖v‖) exceeds 10⁻⁸.
pub fn state_eigen(sys: &System) -> Result<StateEigen, AnalysisError> {
    state_eigen_given(sys, super::undamped::undamped_modes(sys).as_ref().ok())
}

/// As [`state_eigen`], with the undamped modes already computed (`None`
/// when they could not be: the complex solver then decides).
pub(crate) fn state_eigen_given(
    sys: &System,
    undamped: Option<&Modes>,
) -> Result<StateEigen, AnalysisError> {
    let a = state_matrix(sys)?;
    let size = a.nrows();
    if (0..size).any(|j| a.col(j).iter().any(|v| !v.is_finite())) {
        return Err(AnalysisError::NotFinite("damped modes"));
    }
    let norm_a = super::undamped::frobenius(&a);
    // The real solver (a real Schur form) costs half the complex one, but
    // faer's vectors from it can be wrong where poles repeat (many identical
    // occupants): its residual says so, and then the complex solver decides.
    // Identical parts (occupants, wheels) repeat their undamped frequencies
    // and so their poles: such a model goes to the complex solver at once.
    // So does a small one, where the complex solver costs little and its
    // vectors are a little better: through the real ones, the phase of
    // `seated-upright`'s small head_pitch response at 12 Hz moved by 2·10⁻⁹
    // of itself, away from the direct solve and past the golden files' 10⁻⁹.
    let real = if size < REAL_SCHUR_FROM || undamped.is_none_or(repeated_frequencies) {
        Err(AnalysisError::NoConvergence("the damped modes"))
    } else {
        a.eigen()
            .map_err(|_| AnalysisError::NoConvergence("the damped modes"))
    };
    let real = real
        .map_err(|_| AnalysisError::NoConvergence("the damped modes"))
        .and_then(|evd| {
            let poles: Vec<c64> = (0..size).map(|i| evd.S()[i]).collect();
            finite(&poles)?;
            let vectors = evd.U().to_owned();
            let residual = residual(&a, norm_a, &poles, &vectors);
            Ok((poles, vectors, residual))
        });
    let (poles, vectors, residual, solver) = match real {
        Ok((p, v, r)) if r <= RESIDUAL => (p, v, r, Solver::RealSchur),
        _ => {
            let ac = Mat::from_fn(size, size, |i, j| c64::new(a[(i, j)], 0.0));
            let evd = ac
                .eigen()
                .map_err(|_| AnalysisError::NoConvergence("the damped modes"))?;
            let poles: Vec<c64> = (0..size).map(|i| evd.S()[i]).collect();
            finite(&poles)?;
            let vectors = evd.U().to_owned();
            let residual = residual(&a, norm_a, &poles, &vectors);
            (poles, vectors, residual, Solver::Complex)
        }
    };
    if residual > RESIDUAL {
        return Err(AnalysisError::Inaccurate {
            what: "damped modes",
            residual,
        });
    }
    Ok(StateEigen {
        a,
        poles,
        vectors,
        residual,
        solver,
    })
}

/// Whether two undamped frequencies coincide (to 10⁻¹⁰ of the largest ω²:
/// identical parts repeat theirs to rounding, while the top modes of a long
/// chain lie closer than 10⁻⁶), rigid-body modes included.
/// Without undamped modes (a nonlinear system's state matrix) nothing says
/// the poles are distinct, and the complex solver is taken.
fn repeated_frequencies(modes: &Modes) -> bool {
    let scale = modes
        .modes
        .iter()
        .map(|m| m.omega_squared.abs())
        .fold(0.0, f64::max);
    modes
        .modes
        .windows(2)
        .any(|w| (w[1].omega_squared - w[0].omega_squared).abs() <= 1e-10 * scale)
}

/// The state size from which the real Schur form is tried first (about a
/// millisecond of the complex solver below it).
const REAL_SCHUR_FROM: usize = 64;

/// The largest relative residual a decomposition may have.
const RESIDUAL: f64 = 1e-8;

fn finite(poles: &[c64]) -> Result<(), AnalysisError> {
    if poles
        .iter()
        .any(|p| !(p.re.is_finite() && p.im.is_finite()))
    {
        return Err(AnalysisError::NotFinite("damped modes"));
    }
    Ok(())
}

/// max over poles of ‖A v − λ v‖ / ((‖A‖ + |λ|)‖v‖), A V as two real
/// products (A is real; its identity block and a sparse M⁻¹K go by entries).
fn residual(a: &Mat<f64>, norm_a: f64, poles: &[c64], vectors: &Mat<c64>) -> f64 {
    let size = a.nrows();
    let re = Mat::from_fn(size, size, |i, j| vectors[(i, j)].re);
    let im = Mat::from_fn(size, size, |i, j| vectors[(i, j)].im);
    let (are, aim) = (
        super::products::times(a, &re),
        super::products::times(a, &im),
    );
    let mut worst = 0.0f64;
    for (k, &lambda) in poles.iter().enumerate() {
        let (mut res, mut vnorm) = (0.0, 0.0);
        for i in 0..size {
            let v = vectors[(i, k)];
            res += (c64::new(are[(i, k)], aim[(i, k)]) - lambda * v).norm_sqr();
            vnorm += v.norm_sqr();
        }
        let denom = (norm_a + lambda.norm()) * f64::sqrt(vnorm);
        let ratio = res.sqrt() / denom;
        // A zero, infinite or NaN vector is no eigenvector: it fails.
        if !(vnorm > 0.0 && ratio.is_finite()) {
            return f64::INFINITY;
        }
        worst = worst.max(ratio);
    }
    worst
}

impl StateEigen {
    /// V⁻¹, or `None` when V is too ill-conditioned for modal superposition
    /// (near-defective A: repeated poles, critical damping, rigid-body pairs).
    pub fn inverse_vectors(&self) -> Option<Mat<c64>> {
        let size = self.vectors.nrows();
        let lu: PartialPivLu<c64> = self.vectors.partial_piv_lu();
        let inv = lu.solve(Mat::<c64>::identity(size, size));
        let norm = |m: &Mat<c64>| {
            let mut s = 0.0;
            for j in 0..size {
                for i in 0..size {
                    s += m[(i, j)].norm_sqr();
                }
            }
            s.sqrt()
        };
        let cond = norm(&self.vectors) * norm(&inv);
        if !cond.is_finite() || cond > 1e8 {
            return None;
        }
        // V V⁻¹ = I to working accuracy, else refuse.
        let product = &self.vectors * &inv;
        let mut err = 0.0f64;
        for j in 0..size {
            for (i, s) in product.col(j).iter().enumerate() {
                let one = c64::new(if i == j { 1.0 } else { 0.0 }, 0.0);
                err = err.max((s - one).norm());
            }
        }
        (err < 1e-9).then_some(inv)
    }
}
