//! `bodyvib.weight`, `bodyvib.evaluate` and `bodyvib.evaluate_file`: the
//! exposure crate on numpy arrays and record files. Results cross as the
//! JSON of `bodyvib evaluate --format json` (the same keys), which the
//! Python layer turns into `bodyvib.Evaluation` and
//! `bodyvib.ExposureReport`.

use std::path::PathBuf;

use bodyvib_exposure::Weighting;
use bodyvib_exposure::assess::assess;
use bodyvib_exposure::context::Context;
use bodyvib_exposure::evaluate::{AxisChoice, EvalOptions, evaluate_with, plan_axes};
use bodyvib_exposure::rail::RailMeter;
use bodyvib_exposure::record::{ReadOptions, open, parse_duration};
use bodyvib_exposure::signal::{Axis, evaluate_signal_with};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use crate::arrays::{borrowed, floats};
use crate::errors;

fn context_of(text: &str) -> PyResult<Context> {
    text.parse::<Context>()
        .map_err(|e| errors::value(format!("context: {e}")))
}

fn axis_of(text: &str) -> PyResult<Axis> {
    Ok(match text {
        "x" => Axis::X,
        "y" => Axis::Y,
        "z" => Axis::Z,
        "rx" => Axis::Rx,
        "ry" => Axis::Ry,
        "rz" => Axis::Rz,
        other => {
            return Err(errors::value(format!(
                "axis `{other}`: expected x, y, z, rx, ry or rz"
            )));
        }
    })
}

/// `x` refused (`ValueError`) at its first sample that is not finite.
pub fn finite(x: &[f64]) -> PyResult<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(errors::value(format!("x: sample {k} is not finite"))),
        None => Ok(()),
    }
}

pub fn json<T: serde::Serialize>(value: &T) -> PyResult<String> {
    // Cannot fail for these types (no maps with keys that are not text).
    serde_json::to_string(value)
        .map_err(|e| PyRuntimeError::new_err(format!("cannot serialise: {e}")))
}

/// A duration argument `what`: seconds (a number) or text (`"8h"`),
/// positive; `None` for None.
pub fn duration_arg(value: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<f64>> {
    let seconds = match value.filter(|d| !d.is_none()) {
        None => return Ok(None),
        Some(d) => match d.extract::<f64>() {
            Ok(s) => s,
            Err(_) => parse_duration(&d.extract::<String>()?)
                .map_err(|e| errors::value(format!("{what}: {e}")))?,
        },
    };
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(errors::value(format!(
            "{what}: {seconds} s is not a positive time"
        )));
    }
    Ok(Some(seconds))
}

/// The signal `x` (m/s² or rad/s²) at `fs` Hz frequency-weighted by
/// `weighting` (ISO 8041-1: Wb, Wc, Wd, We, Wf, Wh, Wj, Wk, Wm; as
/// `bodyvib evaluate` weights it), as an array of the same length.
///
/// Raises `ValueError` for an unknown weighting or a sampling rate below
/// twice the weighting's upper band limit, and for samples that are not
/// finite.
#[pyfunction]
pub fn weight<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    weighting: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let w: Weighting = weighting
        .parse()
        .map_err(|e| errors::value(format!("weighting: {e}")))?;
    let x = borrowed(x, "x")?;
    let x = x.as_slice()?;
    let out = py.detach(|| {
        finite(x)?;
        let mut filter = w.digital(fs).map_err(|e| errors::exposure(&e))?;
        let mut out = Vec::with_capacity(x.len());
        filter.process(x, &mut out);
        filter.finish(&mut out);
        Ok::<_, PyErr>(out)
    })?;
    Ok(floats(py, out).into_any())
}

/// The ISO 2631-1 evaluation of one axis, as JSON (see the Python
/// `bodyvib.evaluate`).
#[pyfunction]
#[pyo3(signature = (x, fs, axis = "z", context = "health", tau = 1.0, spectrum = false, threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    fs: f64,
    axis: &str,
    context: &str,
    tau: f64,
    spectrum: bool,
    threads: i64,
) -> PyResult<String> {
    let axis = axis_of(axis)?;
    let context = context_of(context)?;
    let x = borrowed(x, "x")?;
    let x = x.as_slice()?;
    let options = EvalOptions {
        tau_s: tau,
        spectrum,
        threads: threads_arg(threads)?,
        ..EvalOptions::default()
    };
    let r = py
        .detach(|| evaluate_signal_with(fs, x, axis, context, &options))
        .map_err(|e| match e {
            // The samples are an argument here, not a file's contents.
            bodyvib_exposure::ExposureError::NotFinite { sample, .. } => {
                errors::value(format!("x: sample {sample} is not finite"))
            }
            e => errors::exposure(&e),
        })?;
    json(&r)
}

/// `threads`, refused when below 1 or beyond the limit `sweep` has.
fn threads_arg(threads: i64) -> PyResult<usize> {
    let (cores, most) = crate::sweep::thread_limit();
    match usize::try_from(threads) {
        Ok(t) if (1..=most).contains(&t) => Ok(t),
        _ => Err(errors::value(format!(
            "threads {threads}: give 1 to {most} ({} per core on this machine's {cores})",
            crate::sweep::THREADS_PER_CORE
        ))),
    }
}

/// The evaluation of a record file (CSV or WAV) as `bodyvib evaluate
/// --format json` gives it, as JSON (see the Python
/// `bodyvib.evaluate_file`).
#[pyfunction]
#[pyo3(signature = (path, context = "health", duration = None, fs = None, sensitivity = None,
    columns = None, axis = None, weighting = None, tau = 1.0, spectrum = true, threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate_file(
    py: Python<'_>,
    path: PathBuf,
    context: &str,
    duration: Option<&Bound<'_, PyAny>>,
    fs: Option<f64>,
    sensitivity: Option<f64>,
    columns: Option<Vec<String>>,
    axis: Option<String>,
    weighting: Option<&str>,
    tau: f64,
    spectrum: bool,
    threads: i64,
) -> PyResult<String> {
    let context = context_of(context)?;
    let exposure_s = duration_arg(duration, "duration")?;
    let threads = threads_arg(threads)?;
    let weighting = weighting
        .map(str::parse::<Weighting>)
        .transpose()
        .map_err(|e| errors::value(format!("weighting: {e}")))?;
    let choice = AxisChoice {
        columns: columns.unwrap_or_default(),
        axis,
        weighting,
    };
    let options = EvalOptions {
        tau_s: tau,
        spectrum,
        threads,
        ..EvalOptions::default()
    };
    let read = ReadOptions {
        fs_hz: fs,
        sensitivity,
    };
    let name = path.display().to_string();
    let at = |e: bodyvib_exposure::ExposureError| {
        let err = errors::record(&e);
        let message = format!("{name}: {e}");
        let _ = err.value(py).setattr("args", (message,));
        err
    };
    let (report, rail) = py
        .detach(|| {
            let mut source = open(&path, &read)?;
            let axes = plan_axes(source.channels(), context, &choice)?;
            // EN 12299 takes the weighted signals as they are computed.
            let mut meter = (context == Context::RailComfort)
                .then(|| RailMeter::new(source.fs_hz(), &axes))
                .transpose()?;
            let r = match &mut meter {
                // Long records in stretches on `threads`.
                None => bodyvib_exposure::evaluate::evaluate(
                    source.as_mut(),
                    &axes,
                    &options,
                    &mut |_, _| {},
                )?,
                Some(m) => evaluate_with(
                    source.as_mut(),
                    &axes,
                    &options,
                    &mut |_, _| {},
                    &mut |i, x| {
                        m.push(i, x);
                        Ok(())
                    },
                )?,
            };
            Ok((
                assess(context, vec![(r, exposure_s)]),
                meter.map(RailMeter::finish),
            ))
        })
        .map_err(at)?;
    let labelled = report.with_files(std::slice::from_ref(&name));
    match rail {
        None => json(&labelled),
        Some(r) => {
            let mut v = serde_json::to_value(labelled)
                .map_err(|e| PyRuntimeError::new_err(format!("cannot serialise: {e}")))?;
            if let Some(map) = v.as_object_mut() {
                map.insert(
                    "en12299".into(),
                    serde_json::to_value(&r)
                        .map_err(|e| PyRuntimeError::new_err(format!("cannot serialise: {e}")))?,
                );
            }
            json(&v)
        }
    }
}
