//! A sensitivity analysis of a sweep's per-variant results: the design's
//! points mapped to factors ([`crate::sweep::factors_at`]), evaluated in
//! parallel a chunk at a time, and the indices of every scalar (and, for
//! Sobol, of every curve at every frequency, in constant memory).

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{SensitivityError, morris, sobol};
use crate::sweep::{Sweep, SweepError, Variant, Vary, factors_at};

/// The most model evaluations one analysis makes (the scalars of each are
/// kept for the bootstrap: about 1 GB at 16 scalars).
pub const MAX_EVALUATIONS: usize = 1 << 23;

/// Design points evaluated in parallel at a time.
const CHUNK_POINTS: usize = 1 << 13;

/// Which analysis, and its size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Saltelli's design of `samples` base samples; `bootstrap` resamples
    /// for the intervals (0: none).
    Sobol {
        /// Base samples N (N (k + 2) evaluations).
        samples: usize,
        /// Bootstrap resamples.
        bootstrap: usize,
    },
    /// Morris's `trajectories` on a `levels`-level grid.
    Morris {
        /// Trajectories r (r (k + 1) evaluations).
        trajectories: usize,
        /// Grid levels p (even).
        levels: usize,
    },
}

impl Method {
    /// The evaluations for `k` inputs (saturating).
    pub fn evaluations(&self, k: usize) -> usize {
        match *self {
            Method::Sobol { samples, .. } => samples.saturating_mul(k + 2),
            Method::Morris { trajectories, .. } => trajectories.saturating_mul(k + 1),
        }
    }
}

/// Why an analysis failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisRunError {
    /// The design cannot be made (its size).
    #[error(transparent)]
    Design(SensitivityError),
    /// More evaluations than [`MAX_EVALUATIONS`].
    #[error("{evaluations} evaluations, more than the {MAX_EVALUATIONS} one analysis makes")]
    TooMany {
        /// How many the design would take.
        evaluations: usize,
    },
    /// A variant failed.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// An output's indices cannot be computed (not finite…).
    #[error("{output}: {source}")]
    Output {
        /// The output.
        output: String,
        /// Why.
        source: SensitivityError,
    },
    /// The caller's observer stopped the analysis.
    #[error("{0}")]
    Stopped(String),
}

/// One input's Sobol indices of one output (the intervals' half-widths
/// null without a bootstrap).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputIndex {
    /// The input.
    pub input: String,
    /// First-order index S_i.
    pub first: f64,
    /// Half-width of its 95 % bootstrap interval.
    pub first_ci: Option<f64>,
    /// Total index S_Ti.
    pub total: f64,
    /// Half-width of its 95 % interval.
    pub total_ci: Option<f64>,
}

/// One input's Morris screen of one output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputEffect {
    /// The input.
    pub input: String,
    /// Mean elementary effect μ.
    pub mu: f64,
    /// Mean absolute effect μ*.
    pub mu_star: f64,
    /// Their standard deviation σ (null for one trajectory's worth).
    pub sigma: Option<f64>,
}

/// Per curve, the indices at every frequency: `first[input][frequency]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveIndices {
    /// First-order, per input over the grid (null where the curve does not vary).
    pub first: Vec<Vec<Option<f64>>>,
    /// Total, the same way.
    pub total: Vec<Vec<Option<f64>>>,
}

/// The per-frequency indices of the curves: the grid and each curve's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curves {
    /// The grid (Hz).
    pub f_hz: Vec<f64>,
    /// Each curve's (`apparent_mass`, then each output's).
    #[serde(flatten)]
    pub curves: BTreeMap<String, CurveIndices>,
}

/// A Sobol analysis's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolReport {
    /// The model, as the caller names it.
    pub model: String,
    /// The inputs, one per draw.
    pub inputs: Vec<String>,
    /// Base samples N.
    pub base_samples: usize,
    /// Model evaluations.
    pub evaluations: usize,
    /// Bootstrap resamples.
    pub bootstrap: usize,
    /// The design's seed.
    pub seed: u64,
    /// Per output its indices, per input; null for an output that does not
    /// vary.
    pub outputs: BTreeMap<String, Option<Vec<InputIndex>>>,
    /// The curves' per-frequency indices, when asked.
    pub curves: Option<Curves>,
}

/// A Morris screen's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MorrisReport {
    /// The model, as the caller names it.
    pub model: String,
    /// The inputs.
    pub inputs: Vec<String>,
    /// Trajectories r.
    pub trajectories: usize,
    /// Grid levels p.
    pub levels: usize,
    /// Model evaluations.
    pub evaluations: usize,
    /// The design's seed.
    pub seed: u64,
    /// Per output, per input.
    pub outputs: BTreeMap<String, Vec<InputEffect>>,
}

/// What an analysis gives: its JSON is `bodyvib sensitivity --format json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "lowercase")]
pub enum Report {
    /// Sobol indices.
    Sobol(SobolReport),
    /// Morris effects.
    Morris(MorrisReport),
}

/// The analysis's setting.
pub struct Analysis<'a> {
    /// The prepared sweep (its curves kept for per-frequency indices).
    pub sweep: &'a Sweep<'a>,
    /// Its variations; each draw is one input.
    pub vary: &'a [Vary],
    /// The inputs' names, one per draw.
    pub inputs: &'a [String],
    /// The scalars' names.
    pub names: &'a [String],
    /// A variant's scalars, in `names`' order.
    pub scalars: &'a (dyn Fn(&Variant, &mut Vec<f64>) + Sync),
    /// The method.
    pub method: Method,
    /// The design's seed.
    pub seed: u64,
    /// Per-frequency indices of the curves (Sobol only; the sweep must keep
    /// its curves).
    pub curves: bool,
    /// The model's name in the report.
    pub model: String,
}

/// A chunk of evaluations as it is made: the index of its first point,
/// the points (probabilities, one per input) and each one's scalars.
pub struct Chunk<'a> {
    /// The first point's index.
    pub first: usize,
    /// The points.
    pub points: &'a [Vec<f64>],
    /// Their scalars.
    pub scalars: &'a [Vec<f64>],
    /// Points in all.
    pub total: usize,
}

impl Analysis<'_> {
    /// Runs the analysis on the current rayon pool, telling `observe` of
    /// every chunk of evaluations in order (for a log or a progress bar).
    ///
    /// # Errors
    /// [`AnalysisRunError::Design`] for a design size out of range,
    /// [`AnalysisRunError::TooMany`] beyond [`MAX_EVALUATIONS`],
    /// [`AnalysisRunError::Sweep`] for a variant that fails,
    /// [`AnalysisRunError::Output`] for an output whose indices cannot be
    /// computed (a value that is not finite), [`AnalysisRunError::Stopped`]
    /// with what `observe` returned.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::sensitivity::analysis::{Analysis, Method, Report};
    /// use bodyvib_core::sweep::{Sweep, Vary, scalar_names};
    /// let model = bodyvib_core::presets::load("seated7")?;
    /// let at = |n: &str| model.parameters.iter().position(|p| p.name == n).unwrap();
    /// let vary = [Vary::uniform(at("k1z"), 0.8, 1.2, 0), Vary::uniform(at("m3"), 0.9, 1.1, 1)];
    /// let sweep = Sweep::new(&model, &vary, 1, &[1.0, 2.0, 4.0])?;
    /// let names = scalar_names(7, sweep.outputs());
    /// let inputs = ["k1z".to_string(), "m3".to_string()];
    /// let report = Analysis {
    ///     sweep: &sweep, vary: &vary, inputs: &inputs, names: &names,
    ///     scalars: &|v, out| v.scalars_into(7, out),
    ///     method: Method::Sobol { samples: 64, bootstrap: 0 },
    ///     seed: 1, curves: false, model: "seated7".into(),
    /// }
    /// .run(&mut |_| Ok(()))?;
    /// let Report::Sobol(r) = report else { unreachable!() };
    /// let f3 = r.outputs["f3_hz"].as_ref().unwrap();
    /// assert!(f3[0].total > f3[1].total); // the seat spring moves f3 more than m3
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn run(
        &self,
        observe: &mut dyn FnMut(Chunk<'_>) -> Result<(), String>,
    ) -> Result<Report, AnalysisRunError> {
        let k = self.inputs.len();
        let evaluations = self.method.evaluations(k);
        if evaluations > MAX_EVALUATIONS {
            return Err(AnalysisRunError::TooMany { evaluations });
        }
        let planned = match self.method {
            Method::Sobol { samples, bootstrap } => Planned::Sobol(
                sobol::design(k, samples, self.seed).map_err(AnalysisRunError::Design)?,
                bootstrap,
            ),
            Method::Morris {
                trajectories,
                levels,
            } => Planned::Morris(
                morris::design(k, trajectories, levels, self.seed)
                    .map_err(AnalysisRunError::Design)?,
            ),
        };
        let points = match &planned {
            Planned::Sobol(d, _) => &d.points,
            Planned::Morris(d) => &d.points,
        };
        let per_row = match self.method {
            Method::Sobol { .. } => k + 2,
            Method::Morris { .. } => k + 1,
        };
        let grid = self.sweep.grid_hz();
        let curve_names: Vec<String> = std::iter::once("apparent_mass".to_string())
            .chain(self.sweep.outputs().iter().map(|(n, _)| n.clone()))
            .collect();
        let curves = self.curves && matches!(self.method, Method::Sobol { .. });
        let mut acc = sobol::Accumulator::new(
            k,
            if curves {
                curve_names.len() * grid.len()
            } else {
                0
            },
        );
        let mut columns: Vec<Vec<f64>> = vec![Vec::with_capacity(points.len()); self.names.len()];
        let chunk = (CHUNK_POINTS / per_row).max(1) * per_row;
        for (c, block) in points.chunks(chunk).enumerate() {
            let at = c * chunk;
            let out: Vec<(Vec<f64>, Option<Vec<f64>>)> = block
                .par_iter()
                .enumerate()
                .map(|(j, u)| -> Result<_, SweepError> {
                    let v = self.sweep.variant_of(at + j, factors_at(self.vary, u))?;
                    let mut y = Vec::with_capacity(self.names.len());
                    (self.scalars)(&v, &mut y);
                    let curve = curves.then(|| {
                        v.curves.map_or_else(Vec::new, |c| {
                            let mut all = c.apparent_mass;
                            c.outputs.into_iter().for_each(|o| all.extend(o));
                            all
                        })
                    });
                    Ok((y, curve))
                })
                .collect::<Result<_, _>>()?;
            for (y, _) in &out {
                for (col, v) in columns.iter_mut().zip(y) {
                    col.push(*v);
                }
            }
            if curves {
                for row in out.chunks(per_row) {
                    let parts: Vec<&[f64]> = row
                        .iter()
                        .map(|(_, c)| c.as_deref().unwrap_or(&[]))
                        .collect();
                    acc.push(&parts)
                        .map_err(|source| AnalysisRunError::Output {
                            output: "curves".into(),
                            source,
                        })?;
                }
            }
            let scalars: Vec<Vec<f64>> = out.into_iter().map(|(y, _)| y).collect();
            observe(Chunk {
                first: at,
                points: block,
                scalars: &scalars,
                total: points.len(),
            })
            .map_err(AnalysisRunError::Stopped)?;
        }
        let output_error = |output: &str, source| AnalysisRunError::Output {
            output: output.to_string(),
            source,
        };
        Ok(match &planned {
            Planned::Sobol(d, bootstrap) => {
                let bootstrap = *bootstrap;
                let mut outputs = BTreeMap::new();
                for (name, y) in self.names.iter().zip(&columns) {
                    let value = match sobol::indices(d, y, bootstrap, self.seed) {
                        Ok(ix) => Some(
                            ix.iter()
                                .zip(self.inputs)
                                .map(|(i, l)| InputIndex {
                                    input: l.clone(),
                                    first: i.first,
                                    first_ci: finite(i.first_ci),
                                    total: i.total,
                                    total_ci: finite(i.total_ci),
                                })
                                .collect(),
                        ),
                        // An output that does not vary has no indices.
                        Err(SensitivityError::Constant) => None,
                        Err(e) => return Err(output_error(name, e)),
                    };
                    outputs.insert(name.clone(), value);
                }
                Report::Sobol(SobolReport {
                    model: self.model.clone(),
                    inputs: self.inputs.to_vec(),
                    base_samples: d.n,
                    evaluations: d.points.len(),
                    bootstrap,
                    seed: self.seed,
                    outputs,
                    curves: curves.then(|| curve_indices(&acc, &curve_names, grid, k)),
                })
            }
            Planned::Morris(d) => {
                let mut outputs = BTreeMap::new();
                for (name, y) in self.names.iter().zip(&columns) {
                    let e = morris::effects(d, y).map_err(|e| output_error(name, e))?;
                    let rows = e
                        .iter()
                        .zip(self.inputs)
                        .map(|(e, l)| InputEffect {
                            input: l.clone(),
                            mu: e.mu,
                            mu_star: e.mu_star,
                            sigma: finite(e.sigma),
                        })
                        .collect();
                    outputs.insert(name.clone(), rows);
                }
                Report::Morris(MorrisReport {
                    model: self.model.clone(),
                    inputs: self.inputs.to_vec(),
                    trajectories: d.r,
                    levels: d.levels,
                    evaluations: d.points.len(),
                    seed: self.seed,
                    outputs,
                })
            }
        })
    }
}

/// The design made for a [`Method`].
enum Planned {
    /// Saltelli's, with the bootstrap resamples.
    Sobol(sobol::Design, usize),
    /// Morris's trajectories.
    Morris(morris::Design),
}

/// `x`, or `None` where it is not finite (JSON has no NaN).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The per-frequency indices of the accumulated curves.
fn curve_indices(acc: &sobol::Accumulator, names: &[String], f: &[f64], k: usize) -> Curves {
    let ix = acc.indices();
    let nf = f.len();
    let curves = names
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let pick = |which: usize| -> Vec<Vec<Option<f64>>> {
                (0..k)
                    .map(|i| {
                        (0..nf)
                            .map(|j| {
                                let (s, t) = ix[c * nf + j][i];
                                finite(if which == 0 { s } else { t })
                            })
                            .collect()
                    })
                    .collect()
            };
            (
                name.clone(),
                CurveIndices {
                    first: pick(0),
                    total: pick(1),
                },
            )
        })
        .collect();
    Curves {
        f_hz: f.to_vec(),
        curves,
    }
}
