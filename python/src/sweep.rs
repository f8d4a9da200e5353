//! `bodyvib.sweep`: variants of a model with parameters multiplied by
//! uniform random factors, computed in parallel in Rust, returned as
//! columns (the Python layer makes a pandas DataFrame of them). Variant `i`
//! draws its factors from its own stream, so rows `start..start+samples`
//! are the same rows whichever batch computes them.

use bodyvib_core::frf::{Spacing, grid};
use bodyvib_core::model::LiftError;
use bodyvib_core::sweep::{Sweep, Vary, parameters_of};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::arrays::floats;
use crate::errors;
use crate::model::PyModel;

/// The most values (variants × columns) one call returns: 2 GiB of f64.
pub const MAX_VALUES: usize = 1 << 28;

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

/// Variants `start .. start + samples` of `model`, as a dict of columns
/// (see the Python `bodyvib.sweep`).
#[pyfunction]
#[pyo3(signature = (model, vary, samples, seed = 0, points = 200, start = 0, threads = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    vary: &Bound<'py, PyDict>,
    samples: usize,
    seed: u64,
    points: usize,
    start: usize,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut m = (*model.get().model).clone();
    let mut varied: Vec<Vary> = Vec::new();
    for (k, v) in vary.iter() {
        let name: String = k
            .extract()
            .map_err(|_| errors::value("vary: the keys must be parameter names"))?;
        let (lo, hi) = pair(&v).ok_or_else(|| {
            errors::value(format!("vary: {name}: expected a pair of factors (lo, hi)"))
        })?;
        for parameter in named(&mut m, "vary", &name)? {
            if varied.iter().any(|w| w.parameter == parameter) {
                return Err(errors::value(format!(
                    "vary: parameter `{}` is varied twice",
                    m.parameters[parameter].name
                )));
            }
            varied.push(Vary { parameter, lo, hi });
        }
    }
    if samples == 0 {
        return Err(errors::value("samples: ask for at least one variant"));
    }
    if start.checked_add(samples).is_none() {
        return Err(errors::value(
            "start + samples: beyond the variants' numbering",
        ));
    }
    let f =
        grid(0.3, 20.0, points, Spacing::Log).map_err(|e| errors::value(format!("points: {e}")))?;
    let base = model.get().system(py)?;
    let n_modes = py
        .detach(|| bodyvib_core::modal::undamped_modes(&base))
        .map_err(|e| errors::analysis(&e))?
        .modes
        .len();
    let width = 1 + varied.len() + n_modes + 2;
    if samples.saturating_mul(width) > MAX_VALUES {
        return Err(errors::value(format!(
            "samples: {samples} variants of {width} columns are more than the {MAX_VALUES} values one call returns; sweep in batches (start=…)"
        )));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if let Some(t) = threads
        && (t == 0 || t > 4 * cores)
    {
        return Err(errors::value(format!(
            "threads: give 1 to {} (4 per core on this machine's {cores})",
            4 * cores
        )));
    }
    let sweep = Sweep::new(&m, &varied, seed, &f).map_err(|e| errors::sweep(py, &e))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| errors::value(format!("threads: {e}")))?;
    let rows = py
        .detach(|| {
            pool.install(|| {
                (start..start + samples)
                    .into_par_iter()
                    .map(|i| sweep.variant(i))
                    .collect::<Result<Vec<_>, _>>()
            })
        })
        .map_err(|e| errors::sweep(py, &e))?;
    let out = PyDict::new(py);
    out.set_item(
        "variant",
        numpy::PyArray1::from_iter(py, rows.iter().map(|r| r.index as i64)),
    )?;
    for (k, v) in varied.iter().enumerate() {
        let column = rows.iter().map(|r| r.values[k]).collect();
        out.set_item(&m.parameters[v.parameter].name, floats(py, column))?;
    }
    for k in 0..n_modes {
        let column = rows
            .iter()
            .map(|r| r.frequencies_hz.get(k).copied().unwrap_or(f64::NAN))
            .collect();
        out.set_item(format!("f{}_hz", k + 1), floats(py, column))?;
    }
    out.set_item(
        "apparent_mass_peak_hz",
        floats(py, rows.iter().map(|r| r.peak_hz).collect()),
    )?;
    out.set_item(
        "apparent_mass_peak_kg",
        floats(py, rows.iter().map(|r| r.peak_apparent_mass).collect()),
    )?;
    Ok(out)
}
