//! `bodyvib.sweep`: variants of a model with parameters multiplied by
//! random factors (uniform, normal, log-normal, truncated normal), computed in parallel in Rust, returned as
//! columns (the Python layer makes a pandas DataFrame of them). Variant `i`
//! draws its factors from its own stream, so rows `start..start+samples`
//! are the same rows whichever batch computes them.

use bodyvib_core::frf::{Spacing, grid};
use bodyvib_core::sim::signal::Psd;
use bodyvib_core::sweep::band_table::{BandTable, check_percentiles, gather};
use bodyvib_core::sweep::bands::Bands;
use bodyvib_core::sweep::{Sweep, SweepError};
use bodyvib_exposure::Weighting;
use bodyvib_ride::population::{self, Exposure};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::floats;
use crate::errors;
use crate::model::PyModel;

/// The most values (variants × columns) one call returns: 2 GiB of f64.
pub const MAX_VALUES: usize = 1 << 28;

/// The most points an input PSD may have.
pub const MAX_PSD_POINTS: usize = 1 << 20;

/// Variants computed in parallel, then moved into the columns, at a time
/// (as the command line's sweep).
const CHUNK: usize = 1 << 14;

/// Variants `start .. start + samples` of `model`, as a dict of columns,
/// and with `percentiles` the dict of their bands (see the Python
/// `bodyvib.sweep`).
#[pyfunction]
#[pyo3(signature = (model, vary, samples, seed = 0, points = 200, start = 0, threads = None, part = None, from_mass = None, from_stature = None, psd = None, input_class = None, weighting = None, percentiles = None))]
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
    part: Option<String>,
    from_mass: Option<f64>,
    from_stature: Option<f64>,
    psd: Option<(Vec<f64>, Vec<f64>)>,
    input_class: Option<String>,
    weighting: Option<String>,
    percentiles: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let mut m = (*model.get().model).clone();
    let varied = crate::vary::read(&mut m, vary, part.as_deref(), (from_mass, from_stature))?;
    if samples == 0 {
        return Err(errors::value("samples: ask for at least one variant"));
    }
    if start
        .checked_add(samples)
        .is_none_or(|end| end > i64::MAX as usize)
    {
        return Err(errors::value(
            "start + samples: beyond the variants' numbering (2^63)",
        ));
    }
    if let Some(p) = &percentiles {
        check_percentiles(p).map_err(|e| errors::value(format!("percentiles: {e}")))?;
    }
    let f =
        grid(0.3, 20.0, points, Spacing::Log).map_err(|e| errors::value(format!("points: {e}")))?;
    let base = model.get().system(py)?;
    let exposure = exposure(&base, psd, input_class.as_deref(), weighting.as_deref())?;
    let n_modes = py
        .detach(|| bodyvib_core::modal::undamped_modes(&base))
        .map_err(|e| errors::analysis(&e))?
        .modes
        .len();
    let exposed = exposure.as_ref().map_or(0, |e| e.names().len());
    let width = 1 + varied.columns.len() + n_modes + 2 + 2 * base.outputs.len() + exposed;
    if samples.saturating_mul(width) > MAX_VALUES {
        return Err(errors::value(format!(
            "samples: {samples} variants of {width} columns are more than the {MAX_VALUES} values one call returns; sweep in batches (start=…)"
        )));
    }
    let pool = pool(threads)?;
    let banding = percentiles.is_some();
    let series = (1 + base.outputs.len()) * f.len();
    // Columns filled a chunk of variants at a time: what is held beside
    // them is one chunk's rows, whatever `samples` is.
    let mut columns = vec![Vec::with_capacity(samples); width - 1];
    let mut index = Vec::with_capacity(samples);
    let mut gathered = Bands::new(if banding { series } else { 0 });
    let (mut sweep_outputs, mut table) = (Vec::new(), None);
    py.detach(|| -> Result<(), SweepError> {
        let mut sweep = Sweep::new(&m, &varied.vary, seed, &f)?.keep_curves(banding);
        if let Some(e) = &exposure {
            sweep = sweep.with_quadrature(e.quadrature.clone())?;
        }
        sweep_outputs = sweep.outputs().to_vec();
        for from in (start..start + samples).step_by(CHUNK) {
            let to = (from + CHUNK).min(start + samples);
            let (rows, part) = pool.install(|| {
                gather(
                    from..to,
                    gathered.series(),
                    |i| sweep.variant(i),
                    |v| -> Result<(i64, Vec<f64>), SweepError> {
                        let mut values = Vec::with_capacity(width);
                        values.extend(varied.columns.iter().map(|c| c.value(v)));
                        population::scalars_into(v, n_modes, exposure.as_ref(), &mut values);
                        Ok((v.index as i64, values))
                    },
                )
            })?;
            gathered.merge(&part)?;
            for (i, values) in rows {
                index.push(i);
                for (c, v) in columns.iter_mut().zip(&values) {
                    c.push(*v);
                }
            }
        }
        if let Some(p) = &percentiles {
            table = Some(BandTable::new(&sweep_outputs, &f, &gathered, p));
        }
        Ok(())
    })
    .map_err(|e| errors::sweep(py, &e))?;
    let mut names: Vec<String> = (varied.columns.iter())
        .map(|c| c.name(&m, &varied.vary))
        .collect();
    names.extend(population::scalar_names(
        n_modes,
        &sweep_outputs,
        exposure.as_ref(),
    ));
    let out = PyDict::new(py);
    out.set_item("variant", numpy::PyArray1::from_vec(py, index))?;
    for (name, column) in names.iter().zip(columns) {
        out.set_item(name, floats(py, column))?;
    }
    let bands = match table {
        Some(t) => {
            let d = PyDict::new(py);
            d.set_item("f_hz", floats(py, t.grid_hz.clone()))?;
            for (c, curve) in t.values.iter().enumerate() {
                for (k, v) in curve.iter().enumerate() {
                    d.set_item(t.column(c, k), floats(py, v.clone()))?;
                }
            }
            d.into_any()
        }
        None => py.None().into_bound(py),
    };
    PyTuple::new(py, [out.into_any(), bands])
}

/// The most threads a call starts, per core (as the command line's
/// `--threads`).
pub(crate) const THREADS_PER_CORE: usize = 4;

/// This machine's cores, and the most threads a call may ask for.
pub(crate) fn thread_limit() -> (usize, usize) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (cores, THREADS_PER_CORE * cores)
}

/// A thread pool of `threads` threads (default: every core), at most
/// [`THREADS_PER_CORE`] a core.
pub(crate) fn pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    let (cores, most) = thread_limit();
    if let Some(t) = threads
        && (t == 0 || t > most)
    {
        return Err(errors::value(format!(
            "threads: give 1 to {most} ({THREADS_PER_CORE} per core on this machine's {cores})"
        )));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| errors::value(format!("threads: {e}")))
}

/// The exposure an input PSD (frequencies, levels) or an input class asks
/// for, weighted by `weighting` or by what each output moves in.
pub(crate) fn exposure(
    base: &bodyvib_core::System,
    psd: Option<(Vec<f64>, Vec<f64>)>,
    input_class: Option<&str>,
    weighting: Option<&str>,
) -> PyResult<Option<Exposure>> {
    let weighting = match weighting {
        Some(w) => Some(
            w.parse::<Weighting>()
                .map_err(|e| errors::value(format!("weighting: {e}")))?,
        ),
        None => None,
    };
    let psd = match (psd, input_class) {
        (Some(_), Some(_)) => {
            return Err(errors::value("psd, input_class: give one input, not both"));
        }
        (Some((f, g)), None) => {
            if f.len() != g.len() {
                return Err(errors::value(format!(
                    "psd: {} frequencies and {} levels",
                    f.len(),
                    g.len()
                )));
            }
            if f.len() > MAX_PSD_POINTS {
                return Err(errors::value(format!(
                    "psd: {} points, more than the {MAX_PSD_POINTS} a PSD may have",
                    f.len()
                )));
            }
            Psd::new(f.into_iter().zip(g).collect())
                .map_err(|e| errors::value(format!("psd: {e}")))?
        }
        (None, Some(name)) => {
            let class = bodyvib_core::sim::classes::input_class(name).ok_or_else(|| {
                let names: Vec<&str> = (bodyvib_core::sim::classes::CLASSES.iter())
                    .map(|c| c.name)
                    .collect();
                errors::value(format!(
                    "input_class: no class `{name}` (classes: {})",
                    names.join(", ")
                ))
            })?;
            class
                .psd()
                .map_err(|e| errors::value(format!("input_class: {e}")))?
        }
        (None, None) if weighting.is_some() => {
            return Err(errors::value(
                "weighting: give the input's PSD too (psd or input_class)",
            ));
        }
        (None, None) => return Ok(None),
    };
    Ok(Some(Exposure::new(base, &psd, weighting)))
}
