//! numpy arrays in and out, and the Python result classes (dataclasses in
//! `bodyvib._results`, so that they pickle and print as Python objects do).

use faer::Mat;
use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;

/// `obj` as a contiguous one-dimensional float64 numpy array: a list, or
/// an array of any real dtype (converted once; a contiguous float64 array
/// is itself). Complex, text and object values and anything not
/// one-dimensional are refused, rather than cut to their real part or
/// wrapped into an array of one.
fn real_vector<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let numbers = || errors::value(format!("{what}: expected an array of numbers"));
    let a = np.call_method1("asarray", (obj,)).map_err(|_| numbers())?;
    let one_dimensional = || errors::value(format!("{what}: expected a one-dimensional array"));
    if a.getattr("ndim")?.extract::<usize>()? != 1 {
        return Err(one_dimensional());
    }
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u" | "b") {
        return Err(if kind == "c" {
            errors::value(format!("{what}: expected real numbers, not complex ones"))
        } else {
            numbers()
        });
    }
    let a = np.call_method1("ascontiguousarray", (a, np.getattr("float64")?))?;
    a.extract().map_err(|_| one_dimensional())
}

/// A 1-D float array from any array-like, copied: the GIL is released
/// while it is used. Refused as [`borrowed`] refuses.
pub fn vector(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    Ok(real_vector(obj, what)?.as_array().iter().copied().collect())
}

/// A 1-D float array from any array-like, borrowed when it already is a
/// contiguous float64 array (else converted once): for the long records of
/// `weight` and `evaluate`, which read it with the GIL released, as numpy's
/// own functions do. Another Python thread writing into the same array
/// meanwhile races with the read, as it would with numpy's.
pub fn borrowed<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArray1<'py, f64>> {
    real_vector(obj, what)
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
