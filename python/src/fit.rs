//! `bodyvib.fit`: parameters of a model fitted to target curves — the
//! built-in references by name, target files (the CSV `bodyvib fit
//! --target` reads) or arrays — by the library's multi-start
//! Levenberg–Marquardt (`bodyvib_core::fit`). The report crosses as the
//! JSON of `bodyvib fit --format json`.

use std::io::Read;
use std::path::PathBuf;

use bodyvib_core::fit::lm::Options;
use bodyvib_core::fit::report::{FitReport, Target};
use bodyvib_core::fit::starts::{MAX_STARTS, fit_from, latin_hypercube};
use bodyvib_core::fit::target::{head_vertical, parse, reference_curve};
use bodyvib_core::fit::{Curve, Free, Problem, Quantity};
use bodyvib_core::frf::{Excitation, check_list};
use bodyvib_core::reference::{REFERENCES, reference};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arrays::vector;
use crate::errors;
use crate::model::PyModel;

/// The largest target file read (16 MiB, as `bodyvib fit --target`).
const MAX_TARGET_BYTES: u64 = 16 << 20;

/// The most points (all targets together) one fit takes: the Jacobian is
/// points × free parameters (× 2 with phases), 160 MB at 8 parameters.
const MAX_POINTS: usize = 1_000_000;

/// Factor range of a free parameter given by name alone (as on the
/// command line).
const DEFAULT_RANGE: (f64, f64) = (0.1, 10.0);

/// The targets a reference name (`NAME` or `NAME:OUTPUT`) gives, or `None`
/// for a name that is no reference.
fn named(spec: &str, outputs: &[String]) -> PyResult<Option<Target>> {
    let (name, output) = spec.split_once(':').unwrap_or((spec, ""));
    let Some(r) = reference(name) else {
        return Ok(None);
    };
    let output = match output {
        "" => head_vertical(outputs).ok_or_else(|| {
            errors::value(format!(
                "target {spec}: the model has no one output `head_vertical` (or `PREFIX.head_vertical`) to compare with; name it as `{name}:OUTPUT` (outputs: {})",
                outputs.join(", ")
            ))
        })?,
        o if outputs.iter().any(|x| x == o) => o.to_string(),
        o => {
            return Err(errors::value(format!(
                "target {spec}: the model has no output `{o}` (outputs: {})",
                outputs.join(", ")
            )));
        }
    };
    Ok(Some(Target {
        name: name.to_string(),
        column: output.clone(),
        curve: reference_curve(r, Quantity::Output(output)),
    }))
}

/// The column name of a curve, checked against the model's outputs.
fn column(label: &str, quantity: &Quantity, outputs: &[String]) -> PyResult<String> {
    match quantity {
        Quantity::ApparentMass => Ok("apparent_mass".to_string()),
        Quantity::Output(o) if outputs.contains(o) => Ok(o.clone()),
        Quantity::Output(o) => Err(errors::value(format!(
            "{label}: `{o}` is no output of the model (apparent_mass or one of: {})",
            outputs.join(", ")
        ))),
    }
}

/// The curves of a target file, read within [`MAX_TARGET_BYTES`].
fn file(path: &PathBuf, outputs: &[String]) -> PyResult<Vec<Target>> {
    let label = path.display().to_string();
    let known: Vec<&str> = REFERENCES.iter().map(|r| r.name).collect();
    let f = std::fs::File::open(path).map_err(|e| {
        errors::value(format!(
            "{label}: cannot read ({e}); built-in targets: {}",
            known.join(", ")
        ))
    })?;
    let meta = f
        .metadata()
        .map_err(|e| errors::value(format!("{label}: cannot read ({e})")))?;
    if !meta.is_file() {
        return Err(errors::value(format!(
            "{label}: not a regular file (a device, FIFO or directory)"
        )));
    }
    let mut text = String::new();
    f.take(MAX_TARGET_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| errors::value(format!("{label}: cannot read ({e})")))?;
    if text.len() as u64 > MAX_TARGET_BYTES {
        return Err(errors::value(format!(
            "{label}: more than the {MAX_TARGET_BYTES} bytes a target file may have"
        )));
    }
    let curves = parse(&text).map_err(|e| errors::value(format!("{label}: {e}")))?;
    curves
        .into_iter()
        .map(|curve| {
            let column = column(
                &format!("{label}: line 1: column"),
                &curve.quantity,
                outputs,
            )?;
            if curve.frequency_hz.is_empty() {
                return Err(errors::value(format!(
                    "{label}: column `{column}` has no values"
                )));
            }
            Ok(Target {
                name: label.clone(),
                column,
                curve,
            })
        })
        .collect()
}

/// A curve given as a dict of arrays: `quantity` (`"apparent_mass"` or an
/// output's name), `frequency_hz`, `magnitude`, and optionally `phase_deg`,
/// `sd` (standard deviations of the magnitude) or `weight`, and `name`.
fn arrays(d: &Bound<'_, PyDict>, k: usize, outputs: &[String]) -> PyResult<Target> {
    let label = format!("targets[{k}]");
    let get = |key: &str| d.get_item(key);
    let quantity: String = get("quantity")?
        .ok_or_else(|| {
            errors::value(format!(
                "{label}: `quantity` is missing (apparent_mass or an output's name)"
            ))
        })?
        .extract()?;
    let quantity = if quantity == "apparent_mass" {
        Quantity::ApparentMass
    } else {
        Quantity::Output(quantity)
    };
    let column = column(&format!("{label}: quantity"), &quantity, outputs)?;
    let required = |key: &str| -> PyResult<Vec<f64>> {
        let v = get(key)?.ok_or_else(|| errors::value(format!("{label}: `{key}` is missing")))?;
        vector(&v, &format!("{label}: {key}"))
    };
    let optional = |key: &str| -> PyResult<Option<Vec<f64>>> {
        match get(key)? {
            Some(v) if !v.is_none() => Ok(Some(vector(&v, &format!("{label}: {key}"))?)),
            _ => Ok(None),
        }
    };
    let f = required("frequency_hz")?;
    let magnitude = required("magnitude")?;
    let phase = optional("phase_deg")?;
    let sd = optional("sd")?;
    let weight = optional("weight")?;
    let n = f.len();
    if n == 0 {
        return Err(errors::value(format!("{label}: no points")));
    }
    for (key, len) in [
        ("magnitude", Some(magnitude.len())),
        ("phase_deg", phase.as_ref().map(Vec::len)),
        ("sd", sd.as_ref().map(Vec::len)),
        ("weight", weight.as_ref().map(Vec::len)),
    ] {
        if let Some(len) = len.filter(|&l| l != n) {
            return Err(errors::value(format!(
                "{label}: {key} has {len} values for {n} frequencies"
            )));
        }
    }
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !(f.iter().all(|x| x.is_finite() && *x > 0.0)
        && magnitude.iter().all(|x| x.is_finite() && *x > 0.0))
    {
        return Err(errors::value(format!(
            "{label}: frequencies and magnitudes must be positive and finite"
        )));
    }
    if phase.as_deref().is_some_and(|p| !finite(p)) {
        return Err(errors::value(format!("{label}: phase_deg must be finite")));
    }
    let positive = |v: &Option<Vec<f64>>| {
        v.as_deref()
            .is_none_or(|v| v.iter().all(|x| x.is_finite() && *x > 0.0))
    };
    if !(positive(&sd) && positive(&weight)) {
        return Err(errors::value(format!(
            "{label}: sd and weight must be positive and finite"
        )));
    }
    if sd.is_some() && weight.is_some() {
        return Err(errors::value(format!(
            "{label}: give sd or weight, not both"
        )));
    }
    let (weight, standard_deviations) = match (sd, weight) {
        (Some(sd), _) => (
            magnitude.iter().zip(&sd).map(|(m, s)| m / s).collect(),
            true,
        ),
        (None, Some(w)) => (w, false),
        (None, None) => (vec![1.0; n], false),
    };
    let name = match get("name")? {
        Some(v) if !v.is_none() => v.extract()?,
        _ => label,
    };
    Ok(Target {
        name,
        column,
        curve: Curve {
            quantity,
            frequency_hz: f,
            magnitude,
            phase_deg: phase,
            weight,
            standard_deviations,
        },
    })
}

/// Fits the free parameters of `model` to `targets`; the report as JSON
/// (see the Python `bodyvib.fit`).
#[pyfunction]
#[pyo3(signature = (model, targets, free, input = None, starts = 12, seed = 1))]
pub fn fit(
    py: Python<'_>,
    model: &Bound<'_, PyModel>,
    targets: Vec<Bound<'_, PyAny>>,
    free: &Bound<'_, PyAny>,
    input: Option<&str>,
    starts: usize,
    seed: u64,
) -> PyResult<String> {
    if starts == 0 || starts > MAX_STARTS {
        return Err(errors::value(format!("starts: give 1 to {MAX_STARTS}")));
    }
    let mut m = (*model.get().model).clone();
    let sys = model.get().system(py)?;
    let outputs: Vec<String> = sys.outputs.iter().map(|o| o.name.clone()).collect();
    // Free parameters: names (the default range) or a dict of (lo, hi).
    let mut specs: Vec<(String, (f64, f64))> = Vec::new();
    if let Ok(d) = free.cast::<PyDict>() {
        for (k, v) in d.iter() {
            let range = crate::names::pair(&v).ok_or_else(|| {
                errors::value(format!("free: {k}: expected a pair of factors (lo, hi)"))
            })?;
            specs.push((k.extract()?, range));
        }
    } else if free.is_instance_of::<PyString>() {
        return Err(errors::value(
            "free: expected a list of names or a dict of (lo, hi)",
        ));
    } else {
        let names: Vec<String> = free
            .extract()
            .map_err(|_| errors::value("free: expected a list of names or a dict of (lo, hi)"))?;
        specs.extend(names.into_iter().map(|n| (n, DEFAULT_RANGE)));
    }
    let mut free: Vec<Free> = Vec::new();
    for (spec, (lower, upper)) in &specs {
        if !(lower.is_finite() && upper.is_finite() && *lower > 0.0 && upper >= lower) {
            return Err(errors::value(format!(
                "free: {spec}: the factors must satisfy 0 < lo <= hi (finite)"
            )));
        }
        for i in crate::names::named(&mut m, "free", spec)? {
            let name = m.parameters[i].name.clone();
            if free.iter().any(|f| f.name == name) {
                return Err(errors::value(format!(
                    "free: parameter `{name}` is free twice"
                )));
            }
            free.push(Free {
                name,
                lower: *lower,
                upper: *upper,
            });
        }
    }
    if free.is_empty() {
        return Err(errors::value("free: name at least one parameter"));
    }
    let excitation = Excitation::choose(&sys, input);
    if let Excitation::Input(name) = &excitation
        && sys.input_index(name).is_none()
    {
        return Err(errors::value(format!(
            "input: the model has no input `{name}` (inputs: {}, or all)",
            sys.inputs
                .iter()
                .map(|u| u.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    // Target files are read and parsed with the GIL released, in order.
    enum Spec {
        Ready(Target),
        File(PathBuf),
    }
    let mut specs = Vec::new();
    for (k, t) in targets.iter().enumerate() {
        if let Ok(d) = t.cast::<PyDict>() {
            specs.push(Spec::Ready(arrays(d, k, &outputs)?));
        } else if let Ok(s) = t.cast::<PyString>() {
            let s = s.to_str()?;
            match named(s, &outputs)? {
                Some(target) => specs.push(Spec::Ready(target)),
                None => specs.push(Spec::File(PathBuf::from(s))),
            }
        } else {
            let path: PathBuf = t.extract().map_err(|_| {
                errors::value(format!(
                    "targets[{k}]: expected a reference name, a target file or a dict of arrays"
                ))
            })?;
            specs.push(Spec::File(path));
        }
    }
    let all = py.detach(|| {
        let mut all = Vec::new();
        for spec in specs {
            match spec {
                Spec::Ready(t) => all.push(t),
                Spec::File(path) => all.extend(file(&path, &outputs)?),
            }
        }
        Ok::<_, PyErr>(all)
    })?;
    if all.is_empty() {
        return Err(errors::value("targets: give at least one target"));
    }
    let points: usize = all.iter().map(|t| t.curve.frequency_hz.len()).sum();
    if points > MAX_POINTS {
        return Err(errors::value(format!(
            "targets: {points} points in all, more than the {MAX_POINTS} one fit takes"
        )));
    }
    for t in &all {
        check_list(&t.curve.frequency_hz)
            .map_err(|e| errors::value(format!("{} ({}): {e}", t.name, t.column)))?;
    }
    let origin = m.origin.clone();
    let report = py
        .detach(|| {
            let curves: Vec<Curve> = all.iter().map(|t| t.curve.clone()).collect();
            let problem = Problem::new(&m, &curves, &free, &excitation)?;
            let starts = latin_hypercube(&free, starts, seed);
            let fits = fit_from(&problem, &starts, &Options::default())?;
            FitReport::new(&m, &free, &all, &fits, &excitation)
        })
        .map_err(|e| errors::fit(py, &origin, &e))?;
    crate::exposure::json(&report)
}
