//! The `bodyvib` Python package's native module, `bodyvib._native`: thin
//! bindings of the library crates (models, systems and their analyses from
//! `bodyvib-core`, exposure from `bodyvib-exposure`, through
//! `bodyvib-ride`). Arrays cross as numpy arrays; results are the Python
//! dataclasses of `bodyvib/_results.py`; every heavy call releases the GIL.
//! The Python API is documented in docs/python.md and `bodyvib/*.pyi`.

// ModelError carries the file, position, entry and reason of a failed load
// (as in bodyvib-core); it is made once per failure.
#![allow(clippy::result_large_err)]

mod arrays;
mod errors;
mod exposure;
mod fit;
mod frf;
mod model;
mod modes;
mod names;
mod seat_test;
mod sensitivity;
mod shock;
mod simulate;
mod sweep;
mod system;
mod vary;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add("AnalysisError", py.get_type::<errors::AnalysisError>())?;
    m.add("ExposureError", py.get_type::<errors::ExposureError>())?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<system::PySystem>()?;
    m.add_function(wrap_pyfunction!(model::_model_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(system::_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(exposure::weight, m)?)?;
    m.add_function(wrap_pyfunction!(exposure::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(exposure::evaluate_file, m)?)?;
    m.add_function(wrap_pyfunction!(shock::shock, m)?)?;
    m.add_function(wrap_pyfunction!(shock::spinal_response, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity::sensitivity, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit, m)?)?;
    m.add_function(wrap_pyfunction!(seat_test::seat_test, m)?)?;
    Ok(())
}

/// The built-in models' names, each loadable with `Model.load(name)`.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    bodyvib_core::presets::PRESETS
        .iter()
        .map(|p| p.name)
        .collect()
}
