//! `System.frf()`: complex responses as numpy arrays.

use bodyvib_core::System;
use bodyvib_core::frf::{Excitation, frequency_response};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{complex, floats, result, vector};
use crate::errors;

/// The frequency response as a `bodyvib.FrequencyResponse`.
pub fn frf<'py>(
    py: Python<'py>,
    sys: &std::sync::Arc<System>,
    frequencies_hz: &Bound<'py, PyAny>,
    input: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    let f = vector(frequencies_hz, "frequencies_hz")?;
    let excitation = Excitation::choose(sys, input);
    let s = sys.clone();
    let r = py
        .detach(move || frequency_response(&s, &excitation, &f))
        .map_err(|e| errors::analysis(&e))?;
    let units = r.force_units();
    let kw = PyDict::new(py);
    let outputs = PyDict::new(py);
    let output_units = PyDict::new(py);
    for o in &r.outputs {
        outputs.set_item(&o.name, complex(py, &o.values))?;
        output_units.set_item(&o.name, &o.unit)?;
    }
    kw.set_item("apparent_mass", complex(py, &r.apparent_mass()))?;
    kw.set_item("impedance", complex(py, &r.impedance()))?;
    kw.set_item("apparent_mass_unit", units.apparent_mass)?;
    kw.set_item("impedance_unit", units.impedance)?;
    kw.set_item("frequency_hz", floats(py, r.frequency_hz))?;
    kw.set_item("model", r.model)?;
    kw.set_item("input", r.input)?;
    kw.set_item("input_unit", r.input_unit)?;
    kw.set_item("outputs", outputs)?;
    kw.set_item("output_units", output_units)?;
    kw.set_item(
        "method",
        match r.method {
            bodyvib_core::frf::Method::Modal => "modal",
            bodyvib_core::frf::Method::Direct => "direct",
        },
    )?;
    result(py, "FrequencyResponse", &kw)
}
