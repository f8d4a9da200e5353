//! `System.modes()` and `System.damped_modes()` as numpy arrays.

use bodyvib_core::System;
use bodyvib_core::modal::{DampedMode, damped_modes, undamped_modes};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{columns, complex, floats, or_nan, result};
use crate::errors;

/// The undamped modes as a `bodyvib.Modes`.
pub fn undamped<'py>(py: Python<'py>, sys: &std::sync::Arc<System>) -> PyResult<Bound<'py, PyAny>> {
    let s = sys.clone();
    let m = py
        .detach(move || undamped_modes(&s))
        .map_err(|e| errors::analysis(&e))?;
    let kw = mode_fields(py, &sys.coordinates, &sys.inputs, &m.modes)?;
    let statics = PyDict::new(py);
    for (j, u) in sys.inputs.iter().enumerate() {
        statics.set_item(&u.name, or_nan(m.static_mass.get(j).copied().flatten()))?;
    }
    kw.set_item("static_mass", statics)?;
    kw.set_item("residual", m.residual)?;
    result(py, "Modes", &kw)
}

/// The lowest undamped modes of a model assembled sparse, as a
/// `bodyvib.LowestModes`.
pub fn lowest<'py>(
    py: Python<'py>,
    sys: bodyvib_core::system::SparseSystem,
    count: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let sys = std::sync::Arc::new(sys);
    let s = sys.clone();
    let m = py
        .detach(move || bodyvib_core::modal::lowest_modes(&s, count))
        .map_err(|e| errors::analysis(&e))?;
    let kw = mode_fields(py, &sys.coordinates, &sys.inputs, &m.modes)?;
    kw.set_item("residual", m.residual)?;
    kw.set_item("shift_rad2_s2", m.shift)?;
    kw.set_item("checked_below_rad2_s2", m.checked_below)?;
    kw.set_item("count_below", m.count_below)?;
    kw.set_item("steps", m.steps)?;
    result(py, "LowestModes", &kw)
}

/// The fields a mode list has in `Modes` and `LowestModes`.
fn mode_fields<'py>(
    py: Python<'py>,
    coordinates: &[bodyvib_core::system::Coordinate],
    inputs: &[bodyvib_core::system::Input],
    modes: &[bodyvib_core::modal::Mode],
) -> PyResult<Bound<'py, PyDict>> {
    let n = coordinates.len();
    let kw = PyDict::new(py);
    let names: Vec<String> = coordinates.iter().map(|c| c.name.clone()).collect();
    let inputs: Vec<String> = inputs.iter().map(|u| u.name.clone()).collect();
    kw.set_item(
        "frequency_hz",
        floats(py, modes.iter().map(|x| x.frequency_hz).collect()),
    )?;
    kw.set_item(
        "omega_rad_s",
        floats(py, modes.iter().map(|x| x.omega_rad_s).collect()),
    )?;
    kw.set_item(
        "kind",
        modes.iter().map(|x| x.kind.name()).collect::<Vec<_>>(),
    )?;
    let shapes: Vec<&[f64]> = modes.iter().map(|x| x.shape.as_slice()).collect();
    kw.set_item("shapes", columns(py, n, &shapes))?;
    let shares: Vec<&[f64]> = modes.iter().map(|x| x.energy_shares.as_slice()).collect();
    kw.set_item("energy_shares", columns(py, n, &shares))?;
    kw.set_item(
        "dominant",
        modes
            .iter()
            .map(|x| names.get(x.dominant).cloned().unwrap_or_default())
            .collect::<Vec<_>>(),
    )?;
    let effective = PyDict::new(py);
    for (j, u) in inputs.iter().enumerate() {
        let e: Vec<f64> = modes
            .iter()
            .map(|x| or_nan(x.effective_mass.get(j).copied().flatten()))
            .collect();
        effective.set_item(u, floats(py, e))?;
    }
    kw.set_item("effective_mass", effective)?;
    kw.set_item("coordinates", names)?;
    Ok(kw)
}

/// The damped modes as a `bodyvib.DampedModes`.
pub fn damped<'py>(py: Python<'py>, sys: &std::sync::Arc<System>) -> PyResult<Bound<'py, PyAny>> {
    let s = sys.clone();
    let d = py
        .detach(move || damped_modes(&s))
        .map_err(|e| errors::analysis(&e))?;
    let mut kind = Vec::new();
    let (mut pole, mut f, mut fd, mut zeta) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for m in &d.modes {
        match m {
            DampedMode::Underdamped {
                frequency_hz,
                damped_frequency_hz,
                damping_ratio,
                pole: p,
                ..
            } => {
                kind.push("underdamped");
                pole.push(*p);
                f.push(*frequency_hz);
                fd.push(*damped_frequency_hz);
                zeta.push(*damping_ratio);
            }
            DampedMode::Overdamped { pole: p } => {
                kind.push("overdamped");
                pole.push(faer::c64::new(*p, 0.0));
                f.push(f64::NAN);
                fd.push(f64::NAN);
                zeta.push(f64::NAN);
            }
            DampedMode::RigidBody => {
                kind.push("rigid");
                pole.push(faer::c64::new(0.0, 0.0));
                f.push(0.0);
                fd.push(0.0);
                zeta.push(f64::NAN);
            }
        }
    }
    let kw = PyDict::new(py);
    kw.set_item("kind", kind)?;
    kw.set_item("poles", complex(py, &pole))?;
    kw.set_item("frequency_hz", floats(py, f))?;
    kw.set_item("damped_frequency_hz", floats(py, fd))?;
    kw.set_item("damping_ratio", floats(py, zeta))?;
    kw.set_item(
        "unstable",
        d.modes
            .iter()
            .map(DampedMode::is_unstable)
            .collect::<Vec<_>>(),
    )?;
    kw.set_item("residual", d.residual)?;
    result(py, "DampedModes", &kw)
}
