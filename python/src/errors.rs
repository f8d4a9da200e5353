//! bodyvib's errors as Python exceptions, each carrying the library's
//! one-line message: `bodyvib.ModelError` (with `file`, `line`, `column`,
//! `entry` and `reason`) for a model file, `bodyvib.AnalysisError` for an
//! analysis the numbers defeat, `bodyvib.ExposureError` for a record that
//! cannot be read; `ValueError` for an argument that is not what the call
//! takes. All but `ValueError` derive from `bodyvib.Error`.

use bodyvib_core::fit::FitError;
use bodyvib_core::sim::SimError;
use bodyvib_core::sweep::SweepError;
use bodyvib_core::{AnalysisError as CoreAnalysisError, ModelError as CoreModelError};
use bodyvib_exposure::ExposureError as CoreExposureError;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    bodyvib,
    Error,
    PyException,
    "The base of bodyvib's own exceptions."
);
pyo3::create_exception!(
    bodyvib,
    ModelError,
    Error,
    "A model file that cannot be read, or is not a valid model: `file`, \
     `line` and `column` (1-based, or None), `entry` (or None) and `reason`."
);
pyo3::create_exception!(
    bodyvib,
    AnalysisError,
    Error,
    "An analysis the numbers defeat: a singular response, an eigen-solution \
     that does not converge or is inaccurate, values beyond double precision."
);
pyo3::create_exception!(
    bodyvib,
    ExposureError,
    Error,
    "A record that cannot be read or evaluated (its file, format or values)."
);

/// A model error as `bodyvib.ModelError`, its parts as attributes.
pub fn model(py: Python<'_>, e: &CoreModelError) -> PyErr {
    let err = ModelError::new_err(e.to_string());
    let value = err.value(py);
    let (line, column) = e.position.unzip();
    // Setting attributes on a fresh exception instance does not fail.
    let _ = value.setattr("file", e.origin.as_str());
    let _ = value.setattr("line", line);
    let _ = value.setattr("column", column);
    let _ = value.setattr("entry", e.entry.as_deref());
    let _ = value.setattr("reason", e.kind.to_string());
    err
}

/// An analysis error: `ValueError` for what the caller asked (a frequency,
/// an input, an output), else `bodyvib.AnalysisError`.
pub fn analysis(e: &CoreAnalysisError) -> PyErr {
    match e {
        CoreAnalysisError::UnknownInput { .. }
        | CoreAnalysisError::UnknownOutput { .. }
        | CoreAnalysisError::NoInputs(_)
        | CoreAnalysisError::BadFrequency(_)
        | CoreAnalysisError::BadGrid(_) => PyValueError::new_err(e.to_string()),
        _ => AnalysisError::new_err(e.to_string()),
    }
}

/// A simulation error: `ValueError` for the arguments (a sampling rate,
/// an input, lengths), else as [`analysis`].
pub fn sim(e: &SimError) -> PyErr {
    match e {
        SimError::Analysis(a) => analysis(a),
        // The library's advice (stream it with `Simulator`) is not the
        // package's: it has no streaming simulator.
        SimError::TooLong { values, limit } => PyValueError::new_err(format!(
            "{values} values are more than a response kept in memory may hold ({limit}): simulate the record in parts"
        )),
        SimError::Unstable(_) | SimError::Discretisation(_) => {
            AnalysisError::new_err(e.to_string())
        }
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// An error of evaluating a record file: `ValueError` for what the
/// arguments chose (a column, an axis, τ, a sensitivity), else
/// `bodyvib.ExposureError` — the file, its format, its rate, its values.
pub fn record(e: &CoreExposureError) -> PyErr {
    use CoreExposureError as E;
    match e {
        E::UnknownColumn { .. }
        | E::NotAnAxis { .. }
        | E::MoreColumnsThanAxes { .. }
        | E::AxisTwice(_)
        | E::AmbiguousColumns { .. }
        | E::AxisNotInContext { .. }
        | E::BadTau(_)
        | E::WindowTooLong(_)
        | E::BadSensitivity(_)
        | E::BadDuration(_) => PyValueError::new_err(e.to_string()),
        _ => ExposureError::new_err(e.to_string()),
    }
}

/// An exposure error: `bodyvib.ExposureError` for a record's file and
/// contents, `ValueError` for the arguments.
pub fn exposure(e: &CoreExposureError) -> PyErr {
    use CoreExposureError as E;
    match e {
        E::Io(_)
        | E::NotRegular
        | E::Csv { .. }
        | E::Wav(_)
        | E::NotFinite { .. }
        | E::NoTimeColumn { .. }
        | E::RateDisagrees { .. }
        | E::UnequalChannels
        | E::NeedsSensitivity
        | E::Overflow { .. }
        | E::Discretisation(_) => ExposureError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A sweep error, by its cause.
pub fn sweep(py: Python<'_>, e: &SweepError) -> PyErr {
    match e {
        SweepError::Model { source, .. } => {
            let err = model(py, source);
            // The message names the variant.
            let _ = err.value(py).setattr("args", (e.to_string(),));
            err
        }
        SweepError::Analysis { .. } => AnalysisError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A `ValueError` with `message`.
pub fn value(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A fit's error, prefixed by the model's origin as on the command line:
/// `bodyvib.AnalysisError` when the response cannot be computed, else
/// `ValueError` (bounds, curves, too few points for the free parameters).
pub fn fit(py: Python<'_>, origin: &str, e: &FitError) -> PyErr {
    use bodyvib_core::fit::SensitivityError as S;
    match e {
        FitError::Sensitivity(S::Model(m)) => model(py, m),
        FitError::Sensitivity(S::Analysis(a)) => {
            let err = analysis(a);
            let _ = err.value(py).setattr("args", (format!("{origin}: {e}"),));
            err
        }
        FitError::Sensitivity(_) => AnalysisError::new_err(format!("{origin}: {e}")),
        _ => PyValueError::new_err(format!("{origin}: {e}")),
    }
}
