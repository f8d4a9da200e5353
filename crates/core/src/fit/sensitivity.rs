//! Derivatives of the frequency response with respect to parameter factors.
//!
//! Parameter i is pᵢ = xᵢ·pᵢ⁰ (a factor on its value in the model, as in
//! `sweep --vary`). At s = jω the coordinates solve D Q = −b with
//! D = K + sC + s²M and b = B e, B = Kqu + sCqu + s²Mqu (frf/plan.rs), the
//! force of the inputs on the body is F = eᵀBuu e + bᵀQ and an output is
//! y = cᵀQ + dᵀe. Differentiating,
//!
//! ```text
//! ∂Q/∂xᵢ = −D⁻¹ (∂b/∂xᵢ + ∂D/∂xᵢ Q)
//! ∂F/∂xᵢ = eᵀ ∂Buu/∂xᵢ e + (∂b/∂xᵢ)ᵀ Q + bᵀ ∂Q/∂xᵢ
//! ∂y/∂xᵢ = (∂c/∂xᵢ)ᵀ Q + cᵀ ∂Q/∂xᵢ + (∂d/∂xᵢ)ᵀ e
//! ```
//!
//! with one factorisation of D a frequency for all parameters. The
//! derivatives of the assembled matrices and output gains, ∂X/∂xᵢ, come
//! from assembling at xᵢ = 1 ± h: stiffness, damping and mass parameters
//! enter Lagrange's equations linearly, so this is exact to rounding for
//! them (the sweep's affine parts measure the same), and second-order
//! accurate for a parameter that enters otherwise (a length in a moment
//! arm).

use std::borrow::Cow;

use faer::c64;

use super::blocks::{Reduced, Sparse};
use super::respond::Point;

use crate::error::AnalysisError;
use crate::frf::{Excitation, check_list, excitation_vector};
use crate::model::{Model, ModelError};
use crate::system::System;

/// Relative step of the parameter factors for the matrices' derivatives.
const STEP: f64 = 1e-4;

/// The frequency response and its derivatives with respect to the factors
/// of some parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The parameters, by name, in the order of the derivatives.
    pub parameters: Vec<String>,
    /// Frequencies (Hz).
    pub frequency_hz: Vec<f64>,
    /// Force of the inputs on the body per unit input displacement (N/m),
    /// at each frequency (as [`FrequencyResponse::force`](crate::frf::FrequencyResponse)).
    pub force: Vec<c64>,
    /// ∂force/∂xᵢ: one row a parameter, one entry a frequency.
    pub d_force: Vec<Vec<c64>>,
    /// Each output's displacement ratio (the transmissibility) at each frequency.
    pub outputs: Vec<Vec<c64>>,
    /// ∂output/∂xᵢ: `d_outputs[i][o][k]` for parameter i, output o, frequency k.
    pub d_outputs: Vec<Vec<Vec<c64>>>,
}

fn assembled(model: &Model, factors: &[f64]) -> Result<System, ModelError> {
    model.assemble_with(&model.parameter_values_scaled(factors)?)
}

/// Why a sensitivity could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensitivityError {
    /// The model did not assemble (at its values or a step away).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The frequencies, the excitation or a singular D(s).
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// No parameter of that name.
    #[error("no parameter `{0}` in the model")]
    UnknownParameter(String),
    /// Factors that are not one a parameter, positive and finite.
    #[error("the factors must be one a parameter, each positive and finite")]
    Factors,
}

/// The frequency response of `model` to `excitation` at `frequencies_hz`
/// and its derivatives with respect to the factors on `parameters` (at
/// factor 1, the model's values).
///
/// # Errors
/// [`SensitivityError::UnknownParameter`] for a name that is no parameter;
/// [`SensitivityError::Model`] when the model does not assemble;
/// [`SensitivityError::Analysis`] for a bad frequency list or excitation
/// (as `frequency_response`) or a singular D(s).
///
/// # Example
/// ```
/// use bodyvib_core::fit::sensitivity;
/// use bodyvib_core::frf::Excitation;
/// let model = bodyvib_core::presets::load("seated7")?;
/// let s = sensitivity(&model, &["k1z", "c1z"], &Excitation::All, &[2.0, 5.0])?;
/// assert_eq!(s.d_force.len(), 2);
/// assert_eq!(s.d_outputs[0].len(), s.outputs.len());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn sensitivity(
    model: &Model,
    parameters: &[&str],
    excitation: &Excitation,
    frequencies_hz: &[f64],
) -> Result<Sensitivity, SensitivityError> {
    let ones = vec![1.0; parameters.len()];
    sensitivity_at(model, parameters, &ones, excitation, frequencies_hz)
}

/// As [`sensitivity`], with `parameters[i]` scaled by `factors[i]`: the
/// response there and its derivatives with respect to those factors.
///
/// # Errors
/// As [`sensitivity`]; [`SensitivityError::Factors`] for factors that are
/// not one a parameter, positive and finite.
pub fn sensitivity_at(
    model: &Model,
    parameters: &[&str],
    factors: &[f64],
    excitation: &Excitation,
    frequencies_hz: &[f64],
) -> Result<Sensitivity, SensitivityError> {
    check_list(frequencies_hz)?;
    if factors.len() != parameters.len() || !factors.iter().all(|f| f.is_finite() && *f > 0.0) {
        return Err(SensitivityError::Factors);
    }
    let index = resolve(model, parameters)?;
    let mut at = vec![1.0; model.parameters.len()];
    for (&i, &f) in index.iter().zip(factors) {
        at[i] = f;
    }
    let sys = assembled(model, &at)?;
    let (e, _) = excitation_vector(&sys, excitation)?;
    let (base, derivatives) = reduced_at(model, &index, &at, &e)?;
    let sparse: Vec<Sparse> = derivatives.iter().map(Sparse::of).collect();
    let names: Vec<String> = parameters.iter().map(|p| p.to_string()).collect();
    Ok(Response::of(&base, Cow::Owned(sparse), &names, frequencies_hz)?.sensitivity())
}

fn resolve(model: &Model, parameters: &[&str]) -> Result<Vec<usize>, SensitivityError> {
    parameters
        .iter()
        .map(|name| {
            model
                .parameters
                .iter()
                .position(|p| p.name == *name)
                .ok_or_else(|| SensitivityError::UnknownParameter(name.to_string()))
        })
        .collect()
}

/// Sensitivities of the same parameters at many factors (a fit's
/// iterations). When the assembled blocks are affine in the factors — as
/// for stiffness, damping and mass parameters, which enter Lagrange's
/// equations linearly; checked by assembling at a second point — they are
/// assembled once and combined, X(x) = X(1) + Σ (xᵢ − 1) ∂X/∂xᵢ, which is
/// exact for such parameters; otherwise they are assembled at every point,
/// as [`sensitivity_at`].
pub struct Plan {
    names: Vec<String>,
    index: Vec<usize>,
    e: Vec<f64>,
    /// The blocks at factor 1, their derivatives, and those's entries that
    /// are not zero.
    affine: Option<(Reduced, Vec<Reduced>, Vec<Sparse>)>,
}

/// Agreement of the two points' blocks, relative to each block's largest
/// entry, that makes them affine (central differences of a linear function
/// err by rounding only, ~10⁻¹² here).
const AFFINE_TOLERANCE: f64 = 1e-9;

impl Plan {
    /// The plan for `parameters` of `model` driven by `excitation`.
    ///
    /// # Errors
    /// As [`sensitivity`] for unknown parameters, a model that does not
    /// assemble at factor 1 (or at the checking point 1.2–1.6) and a bad
    /// excitation.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::fit::sensitivity::{Plan, sensitivity_at};
    /// use bodyvib_core::frf::Excitation;
    /// let m = bodyvib_core::presets::load("seated7")?;
    /// let plan = Plan::new(&m, &["k1z", "c1z"], &Excitation::All)?;
    /// assert!(plan.is_affine());
    /// let a = plan.at(&m, &[1.3, 0.7], &[4.0])?;
    /// let b = sensitivity_at(&m, &["k1z", "c1z"], &[1.3, 0.7], &Excitation::All, &[4.0])?;
    /// assert!((a.force[0] - b.force[0]).norm() < 1e-9 * b.force[0].norm());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        model: &Model,
        parameters: &[&str],
        excitation: &Excitation,
    ) -> Result<Plan, SensitivityError> {
        let index = resolve(model, parameters)?;
        let ones = vec![1.0; model.parameters.len()];
        let sys = assembled(model, &ones)?;
        let (e, _) = excitation_vector(&sys, excitation)?;
        let (r0, d0) = reduced_at(model, &index, &ones, &e)?;
        let mut at = ones.clone();
        for (k, &i) in index.iter().enumerate() {
            at[i] = 1.2 + 0.4 * (k as f64 + 1.0) / (index.len() as f64 + 1.0);
        }
        let affine = match reduced_at(model, &index, &at, &e) {
            Ok((r2, d2)) => {
                let mut predicted = r0.clone();
                for (k, &i) in index.iter().enumerate() {
                    predicted.axpy(at[i] - 1.0, &d0[k]);
                }
                predicted.agrees(&r2, AFFINE_TOLERANCE)
                    && d0
                        .iter()
                        .zip(&d2)
                        .all(|(a, b)| a.agrees(b, AFFINE_TOLERANCE))
            }
            Err(_) => false,
        };
        Ok(Plan {
            names: parameters.iter().map(|p| p.to_string()).collect(),
            index,
            affine: affine.then(|| {
                let sparse = d0.iter().map(Sparse::of).collect();
                (r0, d0, sparse)
            }),
            e,
        })
    }

    /// Whether the blocks are combined rather than assembled at each point.
    pub fn is_affine(&self) -> bool {
        self.affine.is_some()
    }

    /// The response and its derivatives at `factors` (one a parameter of
    /// the plan), at `frequencies_hz`: [`Plan::response`], then
    /// [`Response::sensitivity`].
    ///
    /// # Errors
    /// [`SensitivityError::Factors`]; as [`sensitivity_at`] otherwise.
    pub fn at(
        &self,
        model: &Model,
        factors: &[f64],
        frequencies_hz: &[f64],
    ) -> Result<Sensitivity, SensitivityError> {
        Ok(self.response(model, factors, frequencies_hz)?.sensitivity())
    }

    /// The response at `factors` (one a parameter of the plan), at
    /// `frequencies_hz`, with what its derivatives need kept: a fit's
    /// trial point needs the response, and the derivatives only if the
    /// step is taken.
    ///
    /// # Errors
    /// [`SensitivityError::Factors`]; as [`sensitivity_at`] otherwise.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::fit::sensitivity::Plan;
    /// use bodyvib_core::frf::Excitation;
    /// let m = bodyvib_core::presets::load("seated7")?;
    /// let plan = Plan::new(&m, &["k1z"], &Excitation::All)?;
    /// let r = plan.response(&m, &[1.3], &[2.0, 4.0])?;
    /// let s = r.sensitivity();
    /// assert_eq!(r.force(), &s.force[..]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn response(
        &self,
        model: &Model,
        factors: &[f64],
        frequencies_hz: &[f64],
    ) -> Result<Response<'_>, SensitivityError> {
        check_list(frequencies_hz)?;
        if factors.len() != self.index.len() || !factors.iter().all(|f| f.is_finite() && *f > 0.0) {
            return Err(SensitivityError::Factors);
        }
        match &self.affine {
            Some((r0, rs, sparse)) => {
                let mut base = r0.clone();
                for (k, x) in factors.iter().enumerate() {
                    base.axpy(x - 1.0, &rs[k]);
                }
                Response::of(&base, Cow::Borrowed(sparse), &self.names, frequencies_hz)
            }
            None => {
                let mut at = vec![1.0; model.parameters.len()];
                for (&i, &f) in self.index.iter().zip(factors) {
                    at[i] = f;
                }
                let (base, derivatives) = reduced_at(model, &self.index, &at, &self.e)?;
                let sparse = derivatives.iter().map(Sparse::of).collect();
                Response::of(&base, Cow::Owned(sparse), &self.names, frequencies_hz)
            }
        }
    }
}

/// The response at one point of a [`Plan`], with the coordinates and
/// adjoint vectors its derivatives are made from.
pub struct Response<'p> {
    point: Point,
    derivatives: Cow<'p, [Sparse]>,
    names: &'p [String],
}

impl<'p> Response<'p> {
    fn of(
        base: &Reduced,
        derivatives: Cow<'p, [Sparse]>,
        names: &'p [String],
        frequencies_hz: &[f64],
    ) -> Result<Response<'p>, SensitivityError> {
        Ok(Response {
            point: Point::of(base, frequencies_hz)?,
            derivatives,
            names,
        })
    }

    /// Force of the inputs on the body per unit input displacement (N/m)
    /// at each frequency.
    pub fn force(&self) -> &[c64] {
        &self.point.force
    }

    /// Output o's displacement ratio at each frequency, `outputs()[o][k]`.
    pub fn outputs(&self) -> &[Vec<c64>] {
        &self.point.outputs
    }

    /// The response and its derivatives.
    pub fn sensitivity(&self) -> Sensitivity {
        let (d_force, d_outputs) = self.point.derivatives(&self.derivatives);
        Sensitivity {
            parameters: self.names.to_vec(),
            frequency_hz: self.point.frequency_hz().to_vec(),
            force: self.point.force.clone(),
            d_force,
            outputs: self.point.outputs.clone(),
            d_outputs,
        }
    }
}

/// The blocks at parameter factors `at` (one per model parameter) with the
/// inputs' motion `e` applied, and their derivatives with respect to the
/// factors of parameters `index`.
fn reduced_at(
    model: &Model,
    index: &[usize],
    at: &[f64],
    e: &[f64],
) -> Result<(Reduced, Vec<Reduced>), SensitivityError> {
    let base = Reduced::of(&assembled(model, at)?, e);
    let mut derivatives = Vec::with_capacity(index.len());
    for &i in index {
        let mut moved = at.to_vec();
        let h = STEP * at[i];
        moved[i] = at[i] + h;
        let up = Reduced::of(&assembled(model, &moved)?, e);
        moved[i] = at[i] - h;
        let down = Reduced::of(&assembled(model, &moved)?, e);
        derivatives.push(Reduced::difference(&up, &down, 2.0 * h));
    }
    Ok((base, derivatives))
}
