//! Parameters named by the caller, shared by `sweep` (`vary`) and `fit`
//! (`free`): one by name (an attached model's by its prefix), or every
//! stiffness or damping parameter; and their factor pairs.

use bodyvib_core::model::LiftError;
use bodyvib_core::sweep::parameters_of;
use pyo3::prelude::*;

use crate::errors;

/// The parameters `name` names: one by name (an attached model's by its
/// prefix), or every stiffness or damping parameter; `what` (`vary`,
/// `free`) begins the messages.
pub fn named(model: &mut bodyvib_core::Model, what: &str, name: &str) -> PyResult<Vec<usize>> {
    let params = match name {
        "all-stiffness" => parameters_of(model, false),
        "all-damping" => parameters_of(model, true),
        n => vec![model.lift_parameter(n).map_err(|e| match e {
            LiftError::Unknown { available, .. } => errors::value(format!(
                "{what}: the model has no parameter `{n}` (parameters: {})",
                available.join(", ")
            )),
            e => errors::value(format!("{what}: {n}: {e}")),
        })?],
    };
    if params.is_empty() {
        return Err(errors::value(format!(
            "{what}: {name}: no parameter of the model is a {}",
            if name.contains("damp") {
                "damping"
            } else {
                "stiffness"
            }
        )));
    }
    Ok(params)
}

/// A pair of numbers: a tuple, a list or an array of two.
pub fn pair(v: &Bound<'_, PyAny>) -> Option<(f64, f64)> {
    match v.extract::<Vec<f64>>().ok()?.as_slice() {
        [a, b] => Some((*a, *b)),
        _ => None,
    }
}
