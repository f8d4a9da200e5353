//! Population and design sweeps: variants of a model with parameters
//! multiplied by random factors, each variant's natural frequencies, its
//! apparent-mass and transmissibility peaks (interpolated between grid
//! points) and, when asked, its whole curves ([`bands`] gathers their
//! percentiles).
//!
//! Variant `i` draws its factors from its own stream (SplitMix64 seeded by
//! the seed and `i`), so a sweep gives the same rows whatever the number of
//! threads or the order they run in.
//!
//! [`Sweep`] prepares a sweep once and takes the fast path (module `affine`)
//! when the model allows it; [`variant`] is the general path, which
//! evaluates every expression and runs the full analyses.

mod affine;
pub mod band_table;
pub mod bands;
mod column;
mod congruence;
pub mod distribution;
mod draws;
mod error;
mod fast;
mod general;
pub mod quadrature;
mod variant;

pub use column::Column;
pub use distribution::Distribution;
pub use draws::{factors, factors_at};
pub use error::SweepError;
pub use general::variant;
pub use quadrature::{Integral, Quadrature};
pub use variant::{Curves, Variant, largest, scalar_names};

use crate::frf::{Excitation, check_list, excitation_vector};
use crate::model::Model;

/// One parameter multiplied by a random factor.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// Index among the model's parameters.
    pub parameter: usize,
    /// The factor's distribution.
    pub distribution: Distribution,
    /// The deviate it is drawn from: parameters with the same `draw` share
    /// one factor (a group); different draws are independent unless a
    /// correlation is given ([`Sweep::with_correlation`]).
    pub draw: usize,
    /// The parameter is multiplied by the factor to this power (a person's
    /// stature ratio λ multiplies a length by λ, an inertia by λ²). A
    /// parameter may be varied by several draws: the factors multiply.
    pub power: i32,
}

impl Vary {
    /// A uniform factor in [lo, hi], drawn on its own (`draw`).
    pub fn uniform(parameter: usize, lo: f64, hi: f64, draw: usize) -> Vary {
        Vary {
            parameter,
            distribution: Distribution::Uniform { lo, hi },
            draw,
            power: 1,
        }
    }
}

/// A prepared sweep: the model, what varies, the seed and the grid.
#[derive(Debug, Clone)]
pub struct Sweep<'a> {
    model: &'a Model,
    vary: Vec<Vary>,
    seed: u64,
    grid_hz: Vec<f64>,
    /// The grid's angular frequencies, then the quadrature's.
    omega_rad_s: Vec<f64>,
    quadrature: Option<Quadrature>,
    /// Amplitudes of the inputs: the one input, or all together.
    excitation: Vec<f64>,
    fast: Option<affine::Affine>,
    /// The lower Cholesky factor of the draws' correlation (row-major), or
    /// none for independent draws.
    chol: Option<Vec<f64>>,
    /// The outputs' names and units.
    outputs: Vec<(String, String)>,
    /// Whether variants keep their curves.
    keep: bool,
}

/// Variants whose factors check the affine prediction.
const CHECKS: usize = 3;

impl<'a> Sweep<'a> {
    /// Prepares the sweep of `model` with the apparent mass on `grid_hz`
    /// (each > 0, ascending). Measures the affine parts when the matrices
    /// are affine in the varied factors (checked at the first variants).
    ///
    /// # Errors
    /// In this order: [`SweepError::Setup`] with
    /// [`AnalysisError::BadGrid`](crate::AnalysisError::BadGrid) or [`AnalysisError::BadFrequency`](crate::AnalysisError::BadFrequency) for a
    /// grid [`check_list`] refuses; [`SweepError::NoParameter`] for a
    /// [`Vary`] whose index names no parameter, [`SweepError::BadRange`] for
    /// one whose factors are not 0 < lo ≤ hi with hi finite;
    /// [`SweepError::Model`] (index 0) when the model's own parameter values
    /// cannot be evaluated or it cannot be assembled with them
    /// ([`Model::assemble_with`]); [`SweepError::Setup`] with
    /// [`AnalysisError::NoInputs`](crate::AnalysisError::NoInputs) for a model without inputs.
    pub fn new(
        model: &'a Model,
        vary: &[Vary],
        seed: u64,
        grid_hz: &[f64],
    ) -> Result<Sweep<'a>, SweepError> {
        let setup = |source| SweepError::Setup {
            source: Box::new(source),
        };
        check_list(grid_hz).map_err(setup)?;
        for v in vary {
            let Some(p) = model.parameters.get(v.parameter) else {
                return Err(SweepError::NoParameter {
                    parameter: v.parameter,
                    count: model.parameters.len(),
                });
            };
            if let Err(e) = v.distribution.check() {
                return Err(SweepError::BadRange {
                    name: p.name.clone(),
                    why: e.to_string(),
                });
            }
        }
        let base_error = |source| SweepError::Model {
            index: 0,
            source: Box::new(source),
        };
        let values = model.parameter_values().map_err(base_error)?;
        let base = model.assemble_with(&values).map_err(base_error)?;
        base.require_linear().map_err(setup)?;
        let (excitation, _) =
            excitation_vector(&base, &single_or_all(&base.inputs)).map_err(setup)?;
        let checks: Vec<Vec<f64>> = (0..CHECKS).map(|i| factors(vary, seed, i, None)).collect();
        Ok(Sweep {
            model,
            vary: vary.to_vec(),
            seed,
            grid_hz: grid_hz.to_vec(),
            omega_rad_s: grid_hz
                .iter()
                .map(|f| 2.0 * std::f64::consts::PI * f)
                .collect(),
            fast: affine::Affine::new(model, (&base, &values), vary, &checks),
            quadrature: None,
            excitation,
            chol: None,
            outputs: {
                let input_unit = base.drive_unit();
                (base.outputs.iter())
                    .map(|o| (o.name.clone(), base.transmissibility_unit(o, &input_unit)))
                    .collect()
            },
            keep: false,
        })
    }

    /// With every variant's curves kept in [`Variant::curves`] (else
    /// they are dropped once the peaks are found).
    pub fn keep_curves(mut self, keep: bool) -> Sweep<'a> {
        self.keep = keep;
        self
    }

    /// The outputs whose transmissibilities the variants give: (name, unit
    /// of the transmissibility, `-` for a ratio of like motions).
    pub fn outputs(&self) -> &[(String, String)] {
        &self.outputs
    }

    /// The grid (Hz).
    pub fn grid_hz(&self) -> &[f64] {
        &self.grid_hz
    }

    /// With the integrals of `q` in every variant's
    /// [`Variant::integrals`]: the outputs are solved at its frequencies
    /// too, on the same path as the grid's.
    ///
    /// # Errors
    /// [`SweepError::Quadrature`] when its frequencies are not a grid
    /// [`check_list`] accepts, or an integral names no output or has not
    /// one finite weight ≥ 0 per frequency.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::sweep::{Integral, Quadrature, Sweep, Vary};
    /// let model = bodyvib_core::presets::load("seated7")?;
    /// let k = model.parameters.iter().position(|p| p.name == "k1z").unwrap();
    /// // Σ |H(fᵢ)|² Δf on a coarse grid: a mean square per unit input PSD.
    /// let f: Vec<f64> = (1..=40).map(|i| 0.5 * i as f64).collect();
    /// let q = Quadrature {
    ///     frequency_hz: f.clone(),
    ///     integrals: vec![Integral { output: 0, weights: vec![0.5; f.len()] }],
    /// };
    /// let grid = [1.0, 2.0, 4.0];
    /// let sweep = Sweep::new(&model, &[Vary::uniform(k, 0.9, 1.1, 0)], 1, &grid)?
    ///     .with_quadrature(q)?;
    /// let v = sweep.variant(0)?;
    /// assert_eq!(v.integrals.len(), 1);
    /// assert!(v.integrals[0] > 0.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_quadrature(mut self, q: Quadrature) -> Result<Sweep<'a>, SweepError> {
        q.check(self.outputs.len())
            .map_err(SweepError::Quadrature)?;
        self.omega_rad_s.truncate(self.grid_hz.len());
        self.omega_rad_s.extend(
            q.frequency_hz
                .iter()
                .map(|f| 2.0 * std::f64::consts::PI * f),
        );
        self.quadrature = Some(q);
        Ok(self)
    }

    /// With the draws correlated by `matrix` (row-major, one row and column
    /// per draw, `0..=max draw`): each factor is its distribution's inverse
    /// CDF at Φ of a deviate, and the deviates have this correlation (a
    /// Gaussian copula).
    ///
    /// # Errors
    /// [`SweepError::Correlation`] when the matrix is not square over the
    /// draws, not symmetric with a unit diagonal and entries in [−1, 1], or
    /// not positive definite.
    pub fn with_correlation(mut self, matrix: &[f64]) -> Result<Sweep<'a>, SweepError> {
        let n = self.vary.iter().map(|v| v.draw + 1).max().unwrap_or(0);
        self.chol = Some(distribution::cholesky(matrix, n).map_err(SweepError::Correlation)?);
        Ok(self)
    }

    /// Whether variants are assembled from affine parts (else in full).
    pub fn is_affine(&self) -> bool {
        self.fast.is_some()
    }

    /// Evaluates variant `index`: the same rows as [`variant`], to rounding.
    ///
    /// # Errors
    /// On the affine path, [`SweepError::Analysis`] with
    /// [`AnalysisError::Singular`](crate::AnalysisError::Singular) when the variant's direct solve is
    /// singular at a grid frequency. Without affine parts, or for a variant
    /// the affine path cannot take (a free body, a mass matrix without a
    /// Cholesky factor), as [`variant`].
    pub fn variant(&self, index: usize) -> Result<Variant, SweepError> {
        self.variant_of(
            index,
            factors(&self.vary, self.seed, index, self.chol.as_deref()),
        )
    }

    /// Evaluates the variant with factors `f` (one per [`Vary`], in order:
    /// a row of a variant table), numbered `index`.
    ///
    /// # Errors
    /// As [`Sweep::variant`]; [`SweepError::Factors`] when `f` has not one
    /// finite, positive factor per [`Vary`].
    pub fn variant_of(&self, index: usize, f: Vec<f64>) -> Result<Variant, SweepError> {
        if f.len() != self.vary.len() || f.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(SweepError::Factors {
                index,
                given: f.len(),
                varied: self.vary.len(),
            });
        }
        let general = || {
            let grids = (self.grid_hz.as_slice(), self.quadrature.as_ref());
            general::variant_with(self.model, &self.vary, f.clone(), index, grids)
                .map(|v| self.trim(v))
        };
        let Some(fast) = &self.fast else {
            return general();
        };
        let mut x = Vec::new();
        fast.at(&f, &mut x);
        match fast::evaluate(fast, &x, &self.excitation, &self.omega_rad_s) {
            None => general(),
            Some(Err(source)) => Err(SweepError::Analysis {
                index,
                source: Box::new(source),
            }),
            Some(Ok(mut o)) => {
                let n = self.grid_hz.len();
                o.apparent_mass.truncate(n);
                let at_quadrature: Vec<Vec<f64>> =
                    o.outputs.iter_mut().map(|c| c.split_off(n)).collect();
                let integrals = match &self.quadrature {
                    Some(q) => q.values(&at_quadrature),
                    None => Vec::new(),
                };
                let curves = Curves {
                    apparent_mass: o.apparent_mass,
                    outputs: o.outputs,
                };
                let (am, peaks) = curves.peaks(&self.grid_hz);
                Ok(Variant {
                    index,
                    values: fast.values(&f),
                    factors: f,
                    frequencies_hz: o.frequencies_hz,
                    peak_hz: am.frequency_hz,
                    peak_apparent_mass: am.magnitude,
                    transmissibility_peaks: peaks,
                    integrals,
                    curves: self.keep.then_some(curves),
                })
            }
        }
    }

    /// `v` with its curves dropped unless they are kept.
    fn trim(&self, mut v: Variant) -> Variant {
        if !self.keep {
            v.curves = None;
        }
        v
    }
}

/// The one input, or all inputs together.
pub(crate) fn single_or_all(inputs: &[crate::model::Input]) -> Excitation {
    match inputs {
        [one] => Excitation::Input(one.name.clone()),
        _ => Excitation::All,
    }
}

/// The parameters that stiffness (or damping, `damping = true`) entries
/// name: elements' and joints' `stiffness` (`damping`) expressions.
pub fn parameters_of(model: &Model, damping: bool) -> Vec<usize> {
    let fields = model.spring_fields(damping);
    (0..model.parameters.len())
        .filter(|&i| {
            fields.iter().any(|f| {
                f.expr
                    .names()
                    .iter()
                    .any(|(n, _)| *n == model.parameters[i].name)
            })
        })
        .collect()
}
