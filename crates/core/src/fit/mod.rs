//! Identification: fitting a model's parameters to measured responses.
//!
//! So far: the sensitivities of the frequency response to parameter
//! factors ([`sensitivity`]), which a least-squares fit needs as its
//! Jacobian.

pub mod lm;
pub mod sensitivity;

pub use sensitivity::{Sensitivity, SensitivityError, sensitivity, sensitivity_at};
