//! What M, C and K say of the poles without computing them.
//!
//! With M positive definite and C and K positive semi-definite, the energy
//! ½q̇ᵀMq̇ + ½qᵀKq never grows (its rate is −q̇ᵀCq̇ ≤ 0), so no pole has a
//! positive real part (Lyapunov's direct method with the total energy as the
//! Lyapunov function: the Thomson–Tait–Chetaev theorems). The test costs one symmetric
//! eigenvalue problem of size n, not the 2n non-symmetric one of the poles:
//! what `bodyvib check` says of a large model's damped modes.

use faer::Side;

use super::undamped::{ModeKind, Modes};
use crate::error::AnalysisError;
use crate::system::System;

/// The definiteness of C and K, and what follows for the poles.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Passivity {
    /// C is positive semi-definite to rounding: its least eigenvalue above
    /// −10⁻¹⁰ of its largest diagonal entry, or −10⁻¹² of its largest
    /// eigenvalue when those are computed.
    pub damping_semidefinite: bool,
    /// The smallest eigenvalue of C over its largest magnitude, when it was
    /// computed: `None` when C's diagonal dominance (Gershgorin's theorem)
    /// or a Cholesky factor of C + δI already proves C ≥ 0.
    pub damping_min_ratio: Option<f64>,
    /// Whether an undamped mode is statically unstable (K not
    /// semi-definite in M's metric).
    pub unstable_stiffness: bool,
    /// No pole has a positive real part: C and K are semi-definite.
    pub stable: bool,
}

/// Tests C ≥ 0 (by diagonal dominance, a Cholesky factor of C + δI, else
/// its eigenvalues) and K ≥ 0 (the
/// undamped `modes` of `sys`).
///
/// # Errors
/// [`AnalysisError::NoConvergence`] when the symmetric eigen-solver does not
/// converge, [`AnalysisError::NotFinite`] for a damping matrix whose
/// eigenvalues are not finite.
///
/// # Example
/// ```
/// let sys = bodyvib_core::presets::load("seated7")?.assemble()?;
/// let modes = bodyvib_core::modal::undamped_modes(&sys)?;
/// let p = bodyvib_core::modal::passivity(&sys, &modes)?;
/// assert!(p.stable && p.damping_semidefinite);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn passivity(sys: &System, modes: &Modes) -> Result<Passivity, AnalysisError> {
    let c = &sys.damping.qq;
    let (damping_semidefinite, damping_min_ratio) = if dominant(c) || shifted_factor(c) {
        (true, None)
    } else {
        let values = c
            .self_adjoint_eigenvalues(Side::Lower)
            .map_err(|_| AnalysisError::NoConvergence("the damping matrix's eigenvalues"))?;
        if values.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NotFinite("damping matrix eigenvalues"));
        }
        let big = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let least = values.iter().copied().fold(f64::INFINITY, f64::min);
        let ratio = if big > 0.0 { least / big } else { 0.0 };
        (ratio >= -SEMIDEFINITE, Some(ratio))
    };
    let unstable_stiffness = modes.modes.iter().any(|m| m.kind == ModeKind::Unstable);
    Ok(Passivity {
        damping_semidefinite,
        damping_min_ratio,
        unstable_stiffness,
        stable: damping_semidefinite && !unstable_stiffness,
    })
}

/// Rounding allowed below zero, relative to the largest eigenvalue.
const SEMIDEFINITE: f64 = 1e-12;

/// C + δI has a Cholesky factor, δ = 10⁻¹⁰ of C's largest diagonal entry:
/// then λ_min(C) > −δ to within the factor's own rounding (of order n·ε‖C‖:
/// below δ for any C of this size whose entries are not far beyond its
/// diagonal). So C is semi-definite to rounding. One blocked factor, where
/// the eigenvalues would cost a tridiagonalisation.
fn shifted_factor(c: &faer::Mat<f64>) -> bool {
    let n = c.nrows();
    let top = (0..n).map(|i| c[(i, i)]).fold(0.0f64, f64::max);
    if !(top > 0.0 && top.is_finite()) {
        return false;
    }
    let delta = 1e-10 * top;
    let shifted = faer::Mat::from_fn(n, n, |i, j| c[(i, j)] + if i == j { delta } else { 0.0 });
    shifted.llt(Side::Lower).is_ok()
}

/// Every row's diagonal at least the sum of its other magnitudes (less
/// rounding): every Gershgorin disc then lies in [0, ∞), so C ≥ 0.
fn dominant(c: &faer::Mat<f64>) -> bool {
    let n = c.nrows();
    let mut off = vec![0.0f64; n];
    for j in 0..n {
        for (i, v) in c.col(j).iter().enumerate() {
            if i != j {
                off[i] += v.abs();
            }
        }
    }
    (0..n).all(|i| {
        let d = c[(i, i)];
        d.is_finite() && off[i].is_finite() && d - off[i] >= -SEMIDEFINITE * (d.abs() + off[i])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::undamped_modes;

    /// A negative damper, or a spring that pushes away, is found; the paper's
    /// model is passive.
    #[test]
    fn negative_damping_or_stiffness_is_not_passive() {
        let sys = crate::presets::load("seated7").unwrap().assemble().unwrap();
        let modes = undamped_modes(&sys).unwrap();
        let p = passivity(&sys, &modes).unwrap();
        assert!(p.stable && p.damping_semidefinite, "{p:?}");

        let mut negative = sys.clone();
        negative.damping.qq[(1, 1)] = -500.0;
        let p = passivity(&negative, &modes).unwrap();
        assert!(
            !p.stable && p.damping_min_ratio.is_some_and(|r| r < -1e-3),
            "{p:?}"
        );

        let mut pushing = sys.clone();
        pushing.stiffness.qq[(1, 1)] = -1.0e5;
        let modes = undamped_modes(&pushing).unwrap();
        let p = passivity(&pushing, &modes).unwrap();
        assert!(p.unstable_stiffness && !p.stable, "{p:?}");
    }

    /// Diagonal dominance proves C ≥ 0 only where it holds; the shifted
    /// factor proves it for a semi-definite matrix without it.
    #[test]
    fn dominance_is_sufficient_not_necessary() {
        let chain = faer::Mat::from_fn(4, 4, |i, j| match i.abs_diff(j) {
            0 if i == 0 || i == 3 => 1.0,
            0 => 2.0,
            1 => -1.0,
            _ => 0.0,
        });
        assert!(dominant(&chain));
        // w wᵀ with w = (1, 2): semi-definite, not dominant.
        let square = faer::Mat::from_fn(2, 2, |i, j| [1.0, 2.0][i] * [1.0, 2.0][j]);
        assert!(!dominant(&square));
        let mut sys = crate::presets::load("seated7").unwrap().assemble().unwrap();
        sys.damping.qq = faer::Mat::zeros(7, 7);
        sys.damping.qq[(0, 0)] = 1.0;
        sys.damping.qq[(0, 1)] = 2.0;
        sys.damping.qq[(1, 0)] = 2.0;
        sys.damping.qq[(1, 1)] = 4.0;
        let modes = undamped_modes(&sys).unwrap();
        let p = passivity(&sys, &modes).unwrap();
        assert!(
            p.damping_semidefinite && p.damping_min_ratio.is_none(),
            "{p:?}"
        );
        assert!(shifted_factor(&sys.damping.qq));
        // Just indefinite: λ_min = −10⁻⁶ of the largest diagonal entry.
        sys.damping.qq[(0, 0)] = 1.0 - 5e-6;
        assert!(!shifted_factor(&sys.damping.qq));
        let p = passivity(&sys, &modes).unwrap();
        assert!(
            !p.damping_semidefinite && p.damping_min_ratio.is_some_and(|r| r < 0.0),
            "{p:?}"
        );
    }
}
