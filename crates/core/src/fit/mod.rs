//! Identification: fitting a model's parameters to measured responses.
//!
//! The sensitivities of the frequency response to parameter factors
//! ([`sensitivity`](mod@sensitivity), in adjoint form), a bounded Levenberg–Marquardt
//! solver ([`lm`]), the weighted least-squares fit of factors to measured
//! curves built on them ([`fit`], [`Problem`]), several starts from a Latin
//! hypercube ([`starts`]), targets from CSV and the built-in references
//! ([`target`]), and the report of a fit ([`report`]).

mod blocks;
mod fitted;
pub mod lm;
mod objective;
pub mod problem;
pub mod report;
mod respond;
pub mod sensitivity;
pub mod starts;
pub mod target;

pub use fitted::{CORRELATION_WARNING, Fitted, covariance, covariance_known};
pub use problem::{Curve, FitError, Free, Problem, Quantity, fit};
pub use sensitivity::{Sensitivity, SensitivityError, sensitivity, sensitivity_at};

/// A factor for messages: four significant digits, in scientific notation
/// outside 10⁻³ … 10⁶ (bounds may be as wide as 10⁻³⁰⁰ … 10³⁰⁰).
pub(crate) fn figure(x: f64) -> String {
    crate::error::significant(x, 4)
}
