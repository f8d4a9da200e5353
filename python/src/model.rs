//! `bodyvib.Model`: a parsed model file, with parameter values set from
//! Python, assembled into a `bodyvib.System`.

use std::path::PathBuf;
use std::sync::Arc;

use bodyvib_core::Model;
use bodyvib_core::model::{LiftError, ModelErrorKind};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::errors;
use crate::system::PySystem;

/// A model: coordinates, inputs, energies or bodies and joints, outputs and
/// parameters, read from a `bodyvib-model/1` TOML file or a preset.
///
/// Parameter values are SI (kg, N/m, N·s/m, m, …). `with_parameters`
/// returns a new model; a model never changes.
#[pyclass(module = "bodyvib", name = "Model", frozen)]
pub struct PyModel {
    /// The model with the values set from Python in place of their
    /// definitions ([`Model::set_parameter`]).
    pub(crate) model: Arc<Model>,
    /// The values set, by name, for pickling (a prefixed name is lifted
    /// again when unpickled).
    set: Vec<(String, f64)>,
    /// The file's absolute path, taken when it was read (pickled in place
    /// of a relative origin, so that a worker elsewhere finds the files it
    /// attaches).
    absolute: Option<String>,
}

impl PyModel {
    fn new(model: Model) -> PyModel {
        // Taken now: the working folder may change before it is pickled.
        let path = std::path::Path::new(&model.origin);
        let absolute = (path.is_relative() && path.is_file())
            .then(|| std::path::absolute(path).ok())
            .flatten()
            .map(|p| p.display().to_string());
        PyModel {
            model: Arc::new(model),
            set: Vec::new(),
            absolute,
        }
    }

    /// The parameter values with those set here (SI, in model order).
    pub(crate) fn values(&self, py: Python<'_>) -> PyResult<bodyvib_core::model::ParameterValues> {
        self.model
            .parameter_values()
            .map_err(|e| errors::model(py, &e))
    }

    /// The system this model assembles to.
    pub(crate) fn system(&self, py: Python<'_>) -> PyResult<bodyvib_core::System> {
        let values = self.values(py)?;
        let model = self.model.clone();
        py.detach(move || model.assemble_with(&values))
            .map_err(|e| errors::model(py, &e))
    }

    /// A copy with `values` (name → SI value) set.
    fn with_set(&self, py: Python<'_>, values: &[(String, f64)]) -> PyResult<PyModel> {
        let mut model = (*self.model).clone();
        let mut set = self.set.clone();
        for (name, value) in values {
            if !value.is_finite() {
                return Err(errors::value(format!(
                    "parameter `{name}`: {value} is not a finite number"
                )));
            }
            let i = model.lift_parameter(name).map_err(|e| match e {
                LiftError::Unknown { available, .. } => errors::value(format!(
                    "the model has no parameter `{name}` (parameters: {})",
                    available.join(", ")
                )),
                LiftError::Model(m) => errors::model(py, &m),
            })?;
            model.set_parameter(i, *value);
            match set.iter_mut().find(|(n, _)| n == name) {
                Some(entry) => entry.1 = *value,
                None => set.push((name.clone(), *value)),
            }
        }
        let out = PyModel {
            model: Arc::new(model),
            set,
            absolute: self.absolute.clone(),
        };
        // Check now that the values evaluate, rather than at the first use.
        out.values(py)?;
        Ok(out)
    }
}

#[pymethods]
impl PyModel {
    /// Loads a preset by name, or a model file by path (str or os.PathLike).
    ///
    /// Raises `bodyvib.ModelError` (with `file`, `line`, `column`) for a
    /// file that cannot be read or is not a valid model.
    #[staticmethod]
    fn load(py: Python<'_>, spec: &Bound<'_, PyAny>) -> PyResult<PyModel> {
        let model = if let Ok(s) = spec.cast::<PyString>() {
            let s = s.to_str()?.to_string();
            py.detach(move || bodyvib_core::presets::load(&s))
        } else {
            let path: PathBuf = spec.extract()?;
            py.detach(move || Model::from_path(&path))
        };
        model.map(PyModel::new).map_err(|e| errors::model(py, &e))
    }

    /// Parses a model from TOML text; `origin` names it in messages (and, as
    /// a path, is where attached files are found from).
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, origin: &str) -> PyResult<PyModel> {
        let limit = bodyvib_core::model::attach::MAX_MODEL_BYTES;
        if text.len() as u64 > limit {
            let reason = format!(
                "{} bytes, more than the {limit} a model file may have",
                text.len()
            );
            let e = bodyvib_core::ModelError::new(origin, ModelErrorKind::Io(reason));
            return Err(errors::model(py, &e));
        }
        py.detach(|| Model::from_toml(text, origin))
            .map(PyModel::new)
            .map_err(|e| errors::model(py, &e))
    }

    /// The model's short name (`[model] name`).
    #[getter]
    fn name(&self) -> String {
        self.model.info.name.clone()
    }

    /// The model's title (`[model] title`).
    #[getter]
    fn title(&self) -> String {
        self.model.info.title.clone()
    }

    /// Where the model came from: a file path or `preset NAME`.
    #[getter]
    fn origin(&self) -> String {
        self.model.origin.clone()
    }

    /// The model file's TOML text (as written; values set from Python are
    /// not in it).
    #[getter]
    fn text(&self) -> String {
        self.model.text().to_string()
    }

    /// The value (SI) of each parameter of this file, by name, in file
    /// order, with the values set by `with_parameters` (and those defined
    /// from them) applied; an attached model's parameters appear here by
    /// prefix once set (see `parameter_names` for every name that can be).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let values = self.values(py)?;
        let d = PyDict::new(py);
        for (p, v) in self.model.parameters.iter().zip(values.values()) {
            d.set_item(&p.name, v)?;
        }
        Ok(d)
    }

    /// A new model with parameters set by name (SI values): a parameter
    /// defined from another follows it. An attached model's parameter is
    /// named by its prefix: `occupant.k1z`, or given as a dict
    /// (`with_parameters(**{"occupant.k1z": 1.3e5})`).
    #[pyo3(signature = (**values))]
    fn with_parameters(
        &self,
        py: Python<'_>,
        values: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyModel> {
        let mut pairs = Vec::new();
        if let Some(d) = values {
            for (k, v) in d.iter() {
                let name: String = k.extract()?;
                let value: f64 = v.extract().map_err(|_| {
                    errors::value(format!("parameter `{name}`: the value must be a number"))
                })?;
                pairs.push((name, value));
            }
        }
        self.with_set(py, &pairs)
    }

    /// Every parameter name `with_parameters`, `sweep` and `fit` take: this
    /// file's, then each attached model's with its prefix (`occupant.k1z`).
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.model.parameter_names()
    }

    /// The generalized coordinates' names.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.model
            .coordinates
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    /// Assembles the equations of motion (Lagrange's equations of the
    /// energies, or the linearised bodies and joints).
    ///
    /// Raises `bodyvib.ModelError` for a model whose values make it invalid
    /// (a singular mass matrix, a negative stiffness…).
    fn assemble(slf: &Bound<'_, Self>, py: Python<'_>) -> PyResult<PySystem> {
        let sys = slf.get().system(py)?;
        Ok(PySystem::new(sys, slf.clone().unbind()))
    }

    /// The `count` lowest undamped modes, found sparse (shift-invert
    /// Lanczos, checked by Sylvester's inertia) without assembling dense
    /// matrices: for a model of up to 200 000 coordinates. Returns a
    /// `bodyvib.LowestModes`.
    ///
    /// Raises ValueError for a count below 1, `bodyvib.ModelError` for an
    /// invalid model, `bodyvib.AnalysisError` for a count above the
    /// coordinates or 1000, or a solution that fails.
    fn lowest_modes<'py>(&self, py: Python<'py>, count: i64) -> PyResult<Bound<'py, PyAny>> {
        let count = match usize::try_from(count) {
            Ok(c) if c >= 1 => c,
            _ => {
                return Err(errors::value(format!(
                    "count {count}: give 1 or more lowest modes"
                )));
            }
        };
        let values = self.values(py)?;
        let model = self.model.clone();
        let sys = py
            .detach(move || model.assemble_sparse_with(&values))
            .map_err(|e| errors::model(py, &e))?;
        crate::modes::lowest(py, sys, count)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({:?}, origin={:?}, parameters set: {})",
            self.model.info.name,
            self.model.origin,
            self.set.len()
        )
    }

    /// Pickled as its text, origin and the values set.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Py<PyAny>)> {
        let restore = py.import("bodyvib._native")?.getattr("_model_from_state")?;
        let origin = self
            .absolute
            .clone()
            .unwrap_or_else(|| self.model.origin.clone());
        let args = (self.model.text().to_string(), origin, self.set.clone());
        Ok((restore, args.into_pyobject(py)?.into_any().unbind()))
    }
}

/// Rebuilds a pickled model.
#[pyfunction]
pub fn _model_from_state(
    py: Python<'_>,
    text: &str,
    origin: &str,
    set: Vec<(String, f64)>,
) -> PyResult<PyModel> {
    PyModel::from_toml(py, text, origin)?.with_set(py, &set)
}
