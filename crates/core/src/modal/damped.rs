//! Damped modes: the poles of the state-space form, sorted and classified.

use faer::c64;

use super::state::state_eigen_given;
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
    /// Re λ (1/s): positive for a mode that grows.
    pub fn growth_rate(&self) -> f64 {
        match self {
            DampedMode::Underdamped { pole, .. } => pole.re,
            DampedMode::Overdamped { pole } => *pole,
            DampedMode::RigidBody => 0.0,
        }
    }

    /// True when the mode grows: Re λ above rounding (10⁻⁹ of 1 + |λ|).
    pub fn is_unstable(&self) -> bool {
        self.growth_rate() > 1e-9 * (1.0 + self.magnitude())
    }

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

impl DampedModes {
    /// The fastest growth rate Re λ (1/s) among the unstable modes, if any.
    pub fn growth(&self) -> Option<f64> {
        self.modes
            .iter()
            .filter(|m| m.is_unstable())
            .map(DampedMode::growth_rate)
            .reduce(f64::max)
    }
}

/// Size of |λ|, relative to the largest pole, below which a pole can be a
/// split zero. An undamped free mode is a double zero pole (a Jordan block),
/// which rounding splits by about √ε·max|λ|; a free mode a damper holds is a
/// simple zero, computed to a few ε.
const RIGID_TOL: f64 = 1e-7;

/// |λ| relative to the largest below which a pole is zero to rounding.
const ZERO_TOL: f64 = 1e-12;

/// Relative size of Im λ below which a pole counts as real. A critically
/// damped pair splits by about √ε·|λ| under rounding, so this sits above √ε.
const REAL_TOL: f64 = 1e-7;

/// Computes the damped modes of `sys`.
///
/// # Errors
/// [`AnalysisError::NoConvergence`] when the state-space eigen-solver does
/// not converge, [`AnalysisError::Inaccurate`] when its residual is too
/// large to trust; [`AnalysisError::Nonlinear`] for a system with
/// nonlinear elements.
pub fn damped_modes(sys: &System) -> Result<DampedModes, AnalysisError> {
    sys.require_linear()?;
    // Once, for the solver's choice and the rigid-body poles.
    let undamped = super::undamped::undamped_modes(sys);
    let eig = state_eigen_given(sys, undamped.as_ref().ok())?;
    let scale = eig.poles.iter().fold(0.0f64, |s, p| s.max(p.norm()));
    let rigid = rigid_poles(undamped, &eig.poles, scale)?;
    let mut modes = Vec::new();
    for (i, &p) in eig.poles.iter().enumerate() {
        let mag = p.norm();
        if rigid[i] {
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

/// Which poles are zero: at most two per free (rigid-body) mode of K, the
/// smallest, and each either zero to rounding or, when rounding split a
/// double zero, one of a pair of like size. So a slow real pole or a slow
/// mode of a model without free modes is never called rigid, however stiff
/// the rest of it.
fn rigid_poles(
    undamped: Result<super::Modes, AnalysisError>,
    poles: &[c64],
    scale: f64,
) -> Result<Vec<bool>, AnalysisError> {
    let mut rigid = vec![false; poles.len()];
    if scale == 0.0 {
        return Ok(vec![true; poles.len()]);
    }
    let free = undamped?
        .modes
        .iter()
        .filter(|m| m.kind == super::ModeKind::RigidBody)
        .count();
    let mut order: Vec<usize> = (0..poles.len()).collect();
    order.sort_by(|&a, &b| poles[a].norm().total_cmp(&poles[b].norm()));
    let small: Vec<usize> = order
        .into_iter()
        .take(2 * free)
        .filter(|&i| poles[i].norm() <= RIGID_TOL * scale)
        .collect();
    for &i in &small {
        let mag = poles[i].norm();
        let split_pair = small.iter().any(|&k| {
            let other = poles[k].norm();
            k != i && other <= 2.0 * mag && mag <= 2.0 * other
        });
        rigid[i] = mag <= ZERO_TOL * scale || split_pair;
    }
    Ok(rigid)
}
