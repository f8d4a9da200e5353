//! `bodyvib.System`: the assembled equations of motion, M q̈ + C q̇ + K q =
//! −(M_qu ü + C_qu u̇ + K_qu u), and the analyses of them.

use std::sync::Arc;

use bodyvib_core::System;
use bodyvib_core::sim::ChannelChoice;
use bodyvib_core::sim::model::continuous;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{matrix, result};
use crate::errors;
use crate::model::PyModel;

/// The equations of motion of a model about its reference configuration:
/// M q̈ + C q̇ + K q = −(M_qu ü + C_qu u̇ + K_qu u), with q the coordinates
/// (m, rad) and u the inputs' base motions. Matrices are numpy arrays in SI
/// units (kg, N·s/m, N/m and their rotational forms).
#[pyclass(module = "bodyvib", name = "System", frozen)]
pub struct PySystem {
    pub(crate) sys: Arc<System>,
    model: Py<PyModel>,
}

impl PySystem {
    pub fn new(sys: System, model: Py<PyModel>) -> PySystem {
        PySystem {
            sys: Arc::new(sys),
            model,
        }
    }
}

#[pymethods]
impl PySystem {
    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.sys.name.clone()
    }

    /// The model this system was assembled from.
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<PyModel> {
        self.model.clone_ref(py)
    }

    /// Number of coordinates.
    #[getter]
    fn n(&self) -> usize {
        self.sys.n()
    }

    /// Mass matrix M (n × n; kg, kg·m²).
    #[getter(M)]
    fn mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.mass.qq).into_any()
    }

    /// Damping matrix C (n × n; N·s/m, N·m·s/rad).
    #[getter(C)]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.damping.qq).into_any()
    }

    /// Stiffness matrix K (n × n; N/m, N·m/rad).
    #[getter(K)]
    fn stiffness<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.stiffness.qq).into_any()
    }

    /// Coupling of the coordinates to the inputs' accelerations, M_qu (n × m).
    #[getter(M_qu)]
    fn mass_qu<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.mass.qu).into_any()
    }

    /// Coupling to the inputs' velocities, C_qu (n × m).
    #[getter(C_qu)]
    fn damping_qu<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.damping.qu).into_any()
    }

    /// Coupling to the inputs' displacements, K_qu (n × m).
    #[getter(K_qu)]
    fn stiffness_qu<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.stiffness.qu).into_any()
    }

    /// The inputs' own terms M_uu (m × m): with C_uu and K_uu they give the
    /// force of the inputs on the body.
    #[getter(M_uu)]
    fn mass_uu<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.mass.uu).into_any()
    }

    /// C_uu (m × m).
    #[getter(C_uu)]
    fn damping_uu<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.damping.uu).into_any()
    }

    /// K_uu (m × m).
    #[getter(K_uu)]
    fn stiffness_uu<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.sys.stiffness.uu).into_any()
    }

    /// Each output's motion as y = G q + G_u u: G (outputs × n).
    #[getter]
    fn output_gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let o = &self.sys.outputs;
        let m = faer::Mat::from_fn(o.len(), self.sys.n(), |i, j| o[i].coordinate_gains[j]);
        matrix(py, &m).into_any()
    }

    /// G_u (outputs × m): the inputs' share of each output's motion.
    #[getter]
    fn output_input_gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let o = &self.sys.outputs;
        let m = faer::Mat::from_fn(o.len(), self.sys.m(), |i, j| o[i].input_gains[j]);
        matrix(py, &m).into_any()
    }

    /// The coordinates' names, in the matrices' order.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.sys
            .coordinates
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    /// The coordinates' units (`m`, `rad`).
    #[getter]
    fn coordinate_units(&self) -> Vec<String> {
        self.sys
            .coordinates
            .iter()
            .map(|c| c.unit.clone())
            .collect()
    }

    /// The inputs' names (base motions), in the columns' order of `*_qu`.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.sys.inputs.iter().map(|u| u.name.clone()).collect()
    }

    /// The outputs' names.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.sys.outputs.iter().map(|o| o.name.clone()).collect()
    }

    /// The continuous state-space form driven by the inputs' accelerations,
    /// ẋ = A x + B a, y = C x + D a: the form `simulate` discretises (see
    /// docs/methods.md). States are w = q − R u (the coordinates about the
    /// inputs' quasi-static motion) and ẇ, then each input's displacement and
    /// velocity; outputs are every output's displacement, velocity and
    /// acceleration and every input's force (with `coordinates=True`, every
    /// coordinate's too). Returns a `bodyvib.StateSpace` (A, B, C, D and the
    /// names and units of states, inputs and outputs).
    ///
    /// Raises `bodyvib.AnalysisError` when M has no Cholesky factor.
    #[pyo3(signature = (coordinates = false))]
    fn state_space<'py>(&self, py: Python<'py>, coordinates: bool) -> PyResult<Bound<'py, PyAny>> {
        let sys = self.sys.clone();
        let c = py
            .detach(move || continuous(&sys, ChannelChoice { coordinates }))
            .map_err(|e| errors::analysis(&e))?;
        let s = &self.sys;
        let mut states: Vec<String> = Vec::new();
        let mut state_units: Vec<String> = Vec::new();
        for (prefix, suffix) in [("", ""), ("d/dt ", "/s")] {
            for q in &s.coordinates {
                states.push(format!("{prefix}w:{}", q.name));
                state_units.push(format!("{}{suffix}", q.unit));
            }
        }
        for (prefix, suffix) in [("u:", ""), ("v:", "/s")] {
            for &j in &c.integrated {
                states.push(format!("{prefix}{}", s.inputs[j].name));
                state_units.push(format!("{}{suffix}", s.inputs[j].unit));
            }
        }
        let kw = PyDict::new(py);
        kw.set_item("A", matrix(py, &c.a))?;
        kw.set_item("B", matrix(py, &c.b))?;
        kw.set_item("C", matrix(py, &c.c))?;
        kw.set_item("D", matrix(py, &c.d))?;
        kw.set_item("states", states)?;
        kw.set_item("state_units", state_units)?;
        let inputs: Vec<String> = s.inputs.iter().map(|u| u.name.clone()).collect();
        let input_units: Vec<String> = s.inputs.iter().map(|u| format!("{}/s^2", u.unit)).collect();
        kw.set_item("inputs", inputs)?;
        kw.set_item("input_units", input_units)?;
        let outputs: Vec<String> = c.channels.iter().map(|ch| ch.name.clone()).collect();
        let units: Vec<String> = c.channels.iter().map(|ch| ch.unit.clone()).collect();
        kw.set_item("outputs", outputs)?;
        kw.set_item("output_units", units)?;
        result(py, "StateSpace", &kw)
    }

    /// `state_space(coordinates).to_control()`: a `control.StateSpace`
    /// (python-control) driven by the inputs' accelerations, with the names
    /// of states, inputs and outputs. Raises ImportError without
    /// python-control.
    #[pyo3(signature = (coordinates = false))]
    fn to_control<'py>(&self, py: Python<'py>, coordinates: bool) -> PyResult<Bound<'py, PyAny>> {
        self.state_space(py, coordinates)?
            .call_method0("to_control")
    }

    /// Undamped modes: K φ = ω² M φ, shapes mass-normalised (φᵀ M φ = 1).
    /// Returns a `bodyvib.Modes`.
    ///
    /// Raises `bodyvib.AnalysisError` when the eigen-solution fails or its
    /// residual is too large to trust.
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::modes::undamped(py, &self.sys)
    }

    /// Damped modes: the poles of the state-space form, complex pairs
    /// (frequency, damping ratio) and real poles. Returns a
    /// `bodyvib.DampedModes`.
    ///
    /// Raises `bodyvib.AnalysisError` when the eigen-solution fails.
    fn damped_modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::modes::damped(py, &self.sys)
    }

    /// The frequency response at `frequencies_hz` (Hz, each > 0) to the
    /// motion of `input` (the others held still), or of every input
    /// together (`input="all"`); by default the model's only input, else
    /// all. Returns a `bodyvib.FrequencyResponse`: each output's complex
    /// transmissibility (output / input acceleration), the apparent mass
    /// (kg) and the impedance (N·s/m).
    ///
    /// Raises `ValueError` for a frequency that is not positive and finite
    /// or an input the model does not have, `bodyvib.AnalysisError` at an
    /// undamped resonance hit exactly.
    #[pyo3(signature = (frequencies_hz, input = None))]
    fn frf<'py>(
        &self,
        py: Python<'py>,
        frequencies_hz: &Bound<'py, PyAny>,
        input: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::frf::frf(py, &self.sys, frequencies_hz, input)
    }

    /// The time response to input records sampled at `fs` (Hz): `inputs`
    /// maps input names to arrays of equal length (inputs not named stay
    /// still); `kind` says what the arrays are, `"acceleration"` (m/s²,
    /// the default), `"velocity"` (m/s) or `"displacement"` (m), for all
    /// inputs or as a dict by input name; `start` is `"consistent"` (each
    /// coordinate moving with its inputs) or `"rest"`; `coordinates=True`
    /// adds every coordinate's channels. Returns a `bodyvib.TimeResponse`.
    ///
    /// Raises `ValueError` for an unknown input, unequal lengths, a sampling
    /// rate too low for the model's highest mode; `bodyvib.AnalysisError`
    /// for an unstable model.
    #[pyo3(signature = (fs, inputs, kind = None, start = "consistent", coordinates = false))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        fs: f64,
        inputs: &Bound<'py, PyDict>,
        kind: Option<&Bound<'py, PyAny>>,
        start: &str,
        coordinates: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::simulate::simulate(py, &self.sys, fs, inputs, kind, start, coordinates)
    }

    fn __repr__(&self) -> String {
        format!(
            "System({:?}, n={}, inputs={:?}, outputs={})",
            self.sys.name,
            self.sys.n(),
            self.inputs(),
            self.sys.outputs.len()
        )
    }

    /// Pickled as its model, assembled again when unpickled.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Py<PyModel>,))> {
        let restore = py.import("bodyvib._native")?.getattr("_assemble")?;
        Ok((restore, (self.model.clone_ref(py),)))
    }
}

/// Assembles a model (for unpickling a system).
#[pyfunction]
pub fn _assemble(model: &Bound<'_, PyModel>) -> PyResult<PySystem> {
    let py = model.py();
    let sys = model.get().system(py)?;
    Ok(PySystem::new(sys, model.clone().unbind()))
}
