//! Why a sweep or one of its variants failed.

use crate::error::AnalysisError;
use crate::model::ModelError;

use super::bands;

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
    /// A [`Vary`](super::Vary) names no parameter of the model.
    #[error("sweep: the model has no parameter number {parameter} (it has {count})")]
    NoParameter {
        /// The index given.
        parameter: usize,
        /// How many parameters the model has.
        count: usize,
    },
    /// A [`Vary`](super::Vary)'s distribution cannot be drawn from (see
    /// [`Distribution::check`](super::Distribution::check)).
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
    /// The quadrature does not fit the sweep (see [`Sweep::with_quadrature`](super::Sweep::with_quadrature)).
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
