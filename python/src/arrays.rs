//! numpy arrays in and out, and the Python result classes (dataclasses in
//! `bodyvib._results`, so that they pickle and print as Python objects do).

use faer::Mat;
use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;

/// A 1-D float array from any array-like (a list, a numpy array of any
/// real dtype), copied: the GIL is released while it is used.
pub fn vector(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let a = np
        .call_method1("asarray", (obj, np.getattr("float64")?))
        .map_err(|_| errors::value(format!("{what}: expected an array of numbers")))?;
    let a: PyReadonlyArray1<'_, f64> = a
        .extract()
        .map_err(|_| errors::value(format!("{what}: expected a one-dimensional array")))?;
    Ok(a.as_array().iter().copied().collect())
}

/// A 1-D float array from any array-like, borrowed when it already is a
/// contiguous float64 array (else converted once): for the long records of
/// `weight` and `evaluate`, which read it with the GIL released, as numpy's
/// own functions do. Another Python thread writing into the same array
/// meanwhile races with the read, as it would with numpy's.
pub fn borrowed<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let a = np
        .call_method1("ascontiguousarray", (obj, np.getattr("float64")?))
        .map_err(|_| errors::value(format!("{what}: expected an array of numbers")))?;
    a.extract()
        .map_err(|_| errors::value(format!("{what}: expected a one-dimensional array")))
}

/// A matrix as a 2-D float array.
pub fn matrix<'py>(py: Python<'py>, m: &Mat<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Columns (each of `rows` values) as a rows × columns float array.
pub fn columns<'py>(py: Python<'py>, rows: usize, cols: &[&[f64]]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows, cols.len()), |(i, j)| cols[j][i]).into_pyarray(py)
}

/// A float array.
pub fn floats<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// A complex array.
pub fn complex<'py>(py: Python<'py>, v: &[faer::c64]) -> Bound<'py, PyArray1<Complex64>> {
    PyArray1::from_iter(py, v.iter().map(|z| Complex64::new(z.re, z.im)))
}

/// An instance of the result class `name` of `bodyvib._results`, built from
/// keyword arguments.
pub fn result<'py>(
    py: Python<'py>,
    name: &str,
    kw: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    py.import("bodyvib._results")?
        .getattr(name)?
        .call((), Some(kw))
}

/// An optional value as a float (None: NaN), for arrays.
pub fn or_nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}
