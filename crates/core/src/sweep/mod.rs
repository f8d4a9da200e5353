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
mod fast;
pub mod quadrature;

pub use column::Column;
pub use distribution::Distribution;
pub use quadrature::{Integral, Quadrature};

use crate::error::AnalysisError;
use crate::frf::peaks::{Peak, peak};
use crate::frf::{Excitation, check_list, excitation_vector, frequency_response};
use crate::modal::{ModeKind, undamped_modes};
use crate::model::{Model, ModelError};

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

/// What one variant gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Its index (0-based).
    pub index: usize,
    /// The factor of each [`Vary`], in order.
    pub factors: Vec<f64>,
    /// The varied parameters' values (SI), in order.
    pub values: Vec<f64>,
    /// Undamped natural frequencies of the elastic modes (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Frequency of the apparent mass's peak (Hz): interpolated between
    /// grid points ([`peak`]), or the end of the grid where it is largest.
    pub peak_hz: f64,
    /// Its magnitude (kg).
    pub peak_apparent_mass: f64,
    /// Each output's transmissibility peak, found the same way, in the
    /// order of [`Sweep::outputs`].
    pub transmissibility_peaks: Vec<Peak>,
    /// The values of the sweep's integrals ([`Sweep::with_quadrature`]),
    /// in order; empty without them.
    pub integrals: Vec<f64>,
    /// The magnitudes on the grid, when the sweep keeps them
    /// ([`Sweep::keep_curves`]).
    pub curves: Option<Curves>,
}

/// A variant's response magnitudes at each grid frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// |apparent mass| (kg).
    pub apparent_mass: Vec<f64>,
    /// Per output, |transmissibility| (its unit per unit input).
    pub outputs: Vec<Vec<f64>>,
}

/// The peak of `magnitude` inside the grid, refined ([`peak`]); else the
/// grid's largest value (at an end), as it is.
pub fn largest(frequency_hz: &[f64], magnitude: &[f64]) -> Peak {
    peak(frequency_hz, magnitude).unwrap_or_else(|| {
        let (i, m) =
            magnitude
                .iter()
                .copied()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (i, m)| {
                    if m > best.1 || m.is_nan() {
                        (i, m)
                    } else {
                        best
                    }
                });
        let f = frequency_hz.get(i).copied().unwrap_or(f64::NAN);
        Peak {
            frequency_hz: f,
            magnitude: m,
            grid_index: i,
            grid_frequency_hz: f,
            grid_magnitude: m,
        }
    })
}

impl Variant {
    /// Its scalars in the order of [`scalar_names`]: `n_modes` natural
    /// frequencies (NaN where it has fewer), the apparent-mass peak (Hz,
    /// kg) and each output's peak (Hz, magnitude).
    pub fn scalars_into(&self, n_modes: usize, out: &mut Vec<f64>) {
        out.extend((0..n_modes).map(|k| self.frequencies_hz.get(k).copied().unwrap_or(f64::NAN)));
        out.extend([self.peak_hz, self.peak_apparent_mass]);
        for p in &self.transmissibility_peaks {
            out.extend([p.frequency_hz, p.magnitude]);
        }
    }
}

/// The names of [`Variant::scalars_into`]'s values for a model of
/// `n_modes` modes and `outputs` ([`Sweep::outputs`]): `f1_hz` …,
/// `apparent_mass_peak_hz`, `apparent_mass_peak_kg`, then
/// `<output>_peak_hz`, `<output>_peak` for each output.
pub fn scalar_names(n_modes: usize, outputs: &[(String, String)]) -> Vec<String> {
    let mut names: Vec<String> = (1..=n_modes).map(|k| format!("f{k}_hz")).collect();
    names.extend([
        "apparent_mass_peak_hz".into(),
        "apparent_mass_peak_kg".into(),
    ]);
    for (o, _) in outputs {
        names.extend([format!("{o}_peak_hz"), format!("{o}_peak")]);
    }
    names
}

impl Curves {
    /// The variant's peaks from its curves on `grid_hz`: the apparent
    /// mass's, then each output's.
    fn peaks(&self, grid_hz: &[f64]) -> (Peak, Vec<Peak>) {
        (
            largest(grid_hz, &self.apparent_mass),
            self.outputs.iter().map(|o| largest(grid_hz, o)).collect(),
        )
    }
}

/// Why a sweep or one of its variants failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The variant's parameters make the model invalid (a negative stiffness…).
    #[error("variant {index}: {source}")]
    Model {
        /// Its index.
        index: usize,
        /// The model error.
        source: Box<ModelError>,
    },
    /// The sweep cannot be set up (a bad grid, a model without inputs).
    #[error("sweep: {source}")]
    Setup {
        /// The analysis error.
        source: Box<AnalysisError>,
    },
    /// A [`Vary`] names no parameter of the model.
    #[error("sweep: the model has no parameter number {parameter} (it has {count})")]
    NoParameter {
        /// The index given.
        parameter: usize,
        /// How many parameters the model has.
        count: usize,
    },
    /// A [`Vary`]'s distribution cannot be drawn from (see
    /// [`Distribution::check`]).
    #[error("sweep: parameter `{name}`: {why}")]
    BadRange {
        /// The parameter's name.
        name: String,
        /// Why.
        why: String,
    },
    /// The correlation matrix is not one: not square over the draws, not
    /// symmetric with a unit diagonal and entries in [−1, 1], or not
    /// positive definite.
    #[error("sweep: correlation: {0}")]
    Correlation(String),
    /// A variant's curves cannot be counted into the bands.
    #[error("sweep: bands: {0}")]
    Bands(#[from] bands::BandsError),
    /// The quadrature does not fit the sweep (see [`Sweep::with_quadrature`]).
    #[error("sweep: quadrature: {0}")]
    Quadrature(String),
    /// A variant's factors are not one finite, positive number per varied parameter.
    #[error(
        "variant {index}: {given} factors for {varied} varied parameters, each finite and positive"
    )]
    Factors {
        /// Its index.
        index: usize,
        /// How many were given.
        given: usize,
        /// How many parameters vary.
        varied: usize,
    },
    /// An analysis failed.
    #[error("variant {index}: {source}")]
    Analysis {
        /// Its index.
        index: usize,
        /// The analysis error.
        source: Box<AnalysisError>,
    },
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
    /// [`AnalysisError::BadGrid`] or [`AnalysisError::BadFrequency`] for a
    /// grid [`check_list`] refuses; [`SweepError::NoParameter`] for a
    /// [`Vary`] whose index names no parameter, [`SweepError::BadRange`] for
    /// one whose factors are not 0 < lo ≤ hi with hi finite;
    /// [`SweepError::Model`] (index 0) when the model's own parameter values
    /// cannot be evaluated or it cannot be assembled with them
    /// ([`Model::assemble_with`]); [`SweepError::Setup`] with
    /// [`AnalysisError::NoInputs`] for a model without inputs.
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
    /// [`AnalysisError::Singular`] when the variant's direct solve is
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
            variant_with(self.model, &self.vary, f.clone(), index, grids).map(|v| self.trim(v))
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
fn single_or_all(inputs: &[crate::model::Input]) -> Excitation {
    match inputs {
        [one] => Excitation::Input(one.name.clone()),
        _ => Excitation::All,
    }
}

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

/// Evaluates variant `index` with the apparent mass on `grid_hz`.
///
/// # Errors
/// [`SweepError::NoParameter`] for a [`Vary`] whose index names no
/// parameter (the factors' range is not checked here; see [`Sweep::new`]);
/// [`SweepError::Model`] when the scaled parameters cannot be evaluated or
/// the model cannot be assembled with them (a factor that makes a mass
/// matrix singular…); [`SweepError::Analysis`] with the error of
/// [`undamped_modes`] or of [`frequency_response`] on `grid_hz` (a bad grid
/// included). Each carries `index`.
pub fn variant(
    model: &Model,
    vary: &[Vary],
    seed: u64,
    index: usize,
    grid_hz: &[f64],
) -> Result<Variant, SweepError> {
    variant_with(
        model,
        vary,
        factors(vary, seed, index, None),
        index,
        (grid_hz, None),
    )
}

/// [`variant`] with its factors `f` given, on the grid and, when there is
/// one, the quadrature's frequencies.
fn variant_with(
    model: &Model,
    vary: &[Vary],
    f: Vec<f64>,
    index: usize,
    (grid_hz, quadrature): (&[f64], Option<&Quadrature>),
) -> Result<Variant, SweepError> {
    let mut scale = vec![1.0; model.parameters.len()];
    for (v, &x) in vary.iter().zip(&f) {
        let count = scale.len();
        *scale.get_mut(v.parameter).ok_or(SweepError::NoParameter {
            parameter: v.parameter,
            count,
        })? *= x;
    }
    let m_err = |source| SweepError::Model {
        index,
        source: Box::new(source),
    };
    let a_err = |source| SweepError::Analysis {
        index,
        source: Box::new(source),
    };
    let values = model.parameter_values_scaled(&scale).map_err(m_err)?;
    let sys = model.assemble_with(&values).map_err(m_err)?;
    let modes = undamped_modes(&sys).map_err(a_err)?;
    let excitation = single_or_all(&sys.inputs);
    let r = frequency_response(&sys, &excitation, grid_hz).map_err(a_err)?;
    let curves = Curves {
        apparent_mass: r.apparent_mass().iter().map(|z| z.norm()).collect(),
        outputs: (r.outputs.iter())
            .map(|o| o.values.iter().map(|z| z.norm()).collect())
            .collect(),
    };
    let (am, peaks) = curves.peaks(grid_hz);
    let integrals = match quadrature {
        Some(q) => {
            let r = frequency_response(&sys, &excitation, &q.frequency_hz).map_err(a_err)?;
            let at: Vec<Vec<f64>> = (r.outputs.iter())
                .map(|o| o.values.iter().map(|z| z.norm()).collect())
                .collect();
            q.values(&at)
        }
        None => Vec::new(),
    };
    Ok(Variant {
        index,
        values: vary.iter().map(|v| values.values()[v.parameter]).collect(),
        factors: f,
        frequencies_hz: modes
            .modes
            .iter()
            .filter(|m| m.kind == ModeKind::Elastic)
            .map(|m| m.frequency_hz)
            .collect(),
        peak_hz: am.frequency_hz,
        peak_apparent_mass: am.magnitude,
        transmissibility_peaks: peaks,
        integrals,
        curves: Some(curves),
    })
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
