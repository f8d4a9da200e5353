//! `bodyvib.sensitivity`: Sobol indices or Morris effects of a sweep's
//! per-variant results (`bodyvib_core::sensitivity::analysis`), crossing
//! as the JSON `bodyvib sensitivity --format json` writes.

use bodyvib_core::frf::{Spacing, grid};
use bodyvib_core::sensitivity::analysis::{Analysis, AnalysisRunError, Method};
use bodyvib_core::sweep::{Sweep, Variant};
use bodyvib_ride::population;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::model::PyModel;

/// The analysis of `model` under the draws `vary`, as JSON (see the
/// Python `bodyvib.sensitivity`).
#[pyfunction]
#[pyo3(signature = (model, vary, samples, method = "sobol", bootstrap = 100, levels = 4, seed = 1, points = 200, curves = false, threads = None, part = None, from_mass = None, from_stature = None, psd = None, input_class = None, weighting = None))]
#[allow(clippy::too_many_arguments)]
pub fn sensitivity(
    py: Python<'_>,
    model: &Bound<'_, PyModel>,
    vary: &Bound<'_, PyDict>,
    samples: usize,
    method: &str,
    bootstrap: usize,
    levels: usize,
    seed: u64,
    points: usize,
    curves: bool,
    threads: Option<usize>,
    part: Option<String>,
    from_mass: Option<f64>,
    from_stature: Option<f64>,
    psd: Option<(Vec<f64>, Vec<f64>)>,
    input_class: Option<String>,
    weighting: Option<String>,
) -> PyResult<String> {
    let method = match method {
        "sobol" => Method::Sobol { samples, bootstrap },
        "morris" => Method::Morris {
            trajectories: samples,
            levels,
        },
        other => {
            return Err(errors::value(format!(
                "method: `{other}` is not \"sobol\" or \"morris\""
            )));
        }
    };
    if curves && matches!(method, Method::Morris { .. }) {
        return Err(errors::value(
            "curves: per-frequency indices are computed by method=\"sobol\"",
        ));
    }
    let mut m = (*model.get().model).clone();
    let varied = crate::vary::read(&mut m, vary, part.as_deref(), (from_mass, from_stature))?;
    // One input per draw, named as the command line names them.
    let inputs: Vec<String> = (varied.columns.iter())
        .map(|c| c.name(&m, &varied.vary))
        .collect();
    let f =
        grid(0.3, 20.0, points, Spacing::Log).map_err(|e| errors::value(format!("points: {e}")))?;
    let base = model.get().system(py)?;
    let exposure =
        crate::sweep::exposure(&base, psd, input_class.as_deref(), weighting.as_deref())?;
    let n_modes = py
        .detach(|| bodyvib_core::modal::undamped_modes(&base))
        .map_err(|e| errors::analysis(&e))?
        .modes
        .len();
    let pool = crate::sweep::pool(threads)?;
    let origin = model.get().model.origin.clone();
    let report = py
        .detach(|| -> Result<_, AnalysisRunError> {
            let mut sweep = Sweep::new(&m, &varied.vary, seed, &f)?.keep_curves(curves);
            if let Some(e) = &exposure {
                sweep = sweep.with_quadrature(e.quadrature.clone())?;
            }
            let names = population::scalar_names(n_modes, sweep.outputs(), exposure.as_ref());
            let scalars = |v: &Variant, out: &mut Vec<f64>| {
                population::scalars_into(v, n_modes, exposure.as_ref(), out);
            };
            let analysis = Analysis {
                sweep: &sweep,
                vary: &varied.vary,
                inputs: &inputs,
                names: &names,
                scalars: &scalars,
                method,
                seed,
                curves,
                model: origin.clone(),
            };
            pool.install(|| analysis.run(&mut |_| Ok(())))
        })
        .map_err(|e| match e {
            AnalysisRunError::Sweep(e) => errors::sweep(py, &e),
            e => errors::value(format!("{origin}: {e}")),
        })?;
    serde_json::to_string(&report).map_err(|e| errors::value(e.to_string()))
}
