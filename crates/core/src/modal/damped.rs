//! Damped modes: the poles of the state-space form, sorted and classified.

use faer::c64;

use super::state::state_eigen;
use crate::error::AnalysisError;
use crate::system::System;

/// One damped mode (a complex pair) or a real pole.
#[derive(Debug, Clone, PartialEq)]
pub enum DampedMode {
    /// A complex pair λ, λ̄ = −ζωₙ ± jωₙ√(1−ζ²).
    Underdamped {
        /// ωₙ = |λ| (rad/s).
        omega_rad_s: f64,
        /// ωₙ/2π (Hz).
        frequency_hz: f64,
        /// |Im λ|/2π (Hz).
        damped_frequency_hz: f64,
        /// ζ = −Re λ / |λ| (negative: a growing oscillation).
        damping_ratio: f64,
        /// The pole with positive imaginary part (1/s).
        pole: c64,
    },
    /// A real pole (1/s): a non-oscillating decay (negative) or growth.
    Overdamped {
        /// The pole λ (1/s).
        pole: f64,
    },
    /// A pole at zero: free (rigid-body) motion.
    RigidBody,
}

impl DampedMode {
    /// |λ| (rad/s), the sort key.
    pub fn magnitude(&self) -> f64 {
        match self {
            DampedMode::Underdamped { omega_rad_s, .. } => *omega_rad_s,
            DampedMode::Overdamped { pole } => pole.abs(),
            DampedMode::RigidBody => 0.0,
        }
    }
}

/// Damped modes in ascending |λ|, with the eigen-residual of the solution.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedModes {
    /// Pairs and real poles, ascending in |λ|.
    pub modes: Vec<DampedMode>,
    /// Largest relative residual of the state-space eigen-solution.
    pub residual: f64,
}

/// Size of |λ|, relative to the largest pole, below which a pole counts as
/// zero. An undamped free mode is a double zero pole (a Jordan block), which
/// rounding splits by about √ε·max|λ|.
const RIGID_TOL: f64 = 1e-7;

/// Relative size of Im λ below which a pole counts as real. A critically
/// damped pair splits by about √ε·|λ| under rounding, so this sits above √ε.
const REAL_TOL: f64 = 1e-7;

/// Computes the damped modes of `sys`.
///
/// # Errors
/// [`AnalysisError::NoConvergence`] when the state-space eigen-solver does
/// not converge, [`AnalysisError::Inaccurate`] when its residual is too
/// large to trust.
pub fn damped_modes(sys: &System) -> Result<DampedModes, AnalysisError> {
    let eig = state_eigen(sys)?;
    let scale = eig.poles.iter().fold(0.0f64, |s, p| s.max(p.norm()));
    let mut modes = Vec::new();
    for &p in &eig.poles {
        let mag = p.norm();
        if mag <= RIGID_TOL * scale || scale == 0.0 {
            modes.push(DampedMode::RigidBody);
        } else if p.im.abs() <= REAL_TOL * mag {
            modes.push(DampedMode::Overdamped { pole: p.re });
        } else if p.im > 0.0 {
            modes.push(DampedMode::Underdamped {
                omega_rad_s: mag,
                frequency_hz: mag / (2.0 * std::f64::consts::PI),
                damped_frequency_hz: p.im / (2.0 * std::f64::consts::PI),
                damping_ratio: -p.re / mag,
                pole: p,
            });
        }
    }
    modes.sort_by(|a, b| a.magnitude().total_cmp(&b.magnitude()));
    Ok(DampedModes {
        modes,
        residual: eig.residual,
    })
}
