//! The assembled linear system: mass, damping and stiffness matrices and the
//! terms that couple the coordinates to the base motions.
//!
//! With coordinates q (n) and imposed input displacements u (m), Lagrange's
//! equations of T = ½ Σ v (a·q̇ + b·u̇)², U = ½ Σ k (s·q + t·u)², D = ½ Σ c (s·q̇ + t·u̇)² give
//!
//! ```text
//! M q̈ + C q̇ + K q = −(Mqu ü + Cqu u̇ + Kqu u)
//! ```
//!
//! and the force input i applies to the body (the generalized force conjugate
//! to u_i) is
//!
//! ```text
//! F = Mquᵀ q̈ + Muu ü + Cquᵀ q̇ + Cuu u̇ + Kquᵀ q + Kuu u.
//! ```
//!
//! For an element this is (k + jωc)·stretch·∂stretch/∂u_i; an inertia whose
//! motion includes an input (a mass carried rigidly by the seat) adds its
//! inertial force.

use faer::Mat;

/// A generalized coordinate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Coordinate {
    /// Name used in expressions and output.
    pub name: String,
    /// Unit (`m`, `rad`…); SI.
    pub unit: String,
    /// Free text.
    pub description: String,
}

/// A base motion imposed on the model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Input {
    /// Name used on the command line (`--input seat`).
    pub name: String,
    /// Symbol used in expressions (`q0`).
    pub symbol: String,
    /// Unit of the imposed displacement; SI.
    pub unit: String,
    /// Free text.
    pub description: String,
}

impl Coordinate {
    /// A translation (`m`) or a rotation (`rad`); `None` for another unit.
    pub fn motion(&self) -> Option<crate::units::Motion> {
        crate::units::Motion::of_unit(&self.unit)
    }
}

impl Input {
    /// A translation (`m`) or a rotation (`rad`); `None` for another unit.
    pub fn motion(&self) -> Option<crate::units::Motion> {
        crate::units::Motion::of_unit(&self.unit)
    }
}

/// A named output: `y = coordinate_gains·q + input_gains·u`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OutputMap {
    /// Name of the output.
    pub name: String,
    /// Unit of the output motion (`m`, `rad`, or empty when unknown).
    pub unit: String,
    /// Coefficient of each coordinate.
    pub coordinate_gains: Vec<f64>,
    /// Coefficient of each input displacement.
    pub input_gains: Vec<f64>,
}

/// Three matrices of one kind of term: coordinate–coordinate (n×n),
/// coordinate–input (n×m) and input–input (m×m).
#[derive(Debug, Clone, PartialEq)]
pub struct Blocks {
    /// n×n, symmetric.
    pub qq: Mat<f64>,
    /// n×m.
    pub qu: Mat<f64>,
    /// m×m, symmetric.
    pub uu: Mat<f64>,
}

impl Blocks {
    pub(crate) fn zeros(n: usize, m: usize) -> Self {
        Blocks {
            qq: Mat::zeros(n, n),
            qu: Mat::zeros(n, m),
            uu: Mat::zeros(m, m),
        }
    }
}

/// A linear model ready for analysis. All quantities SI.
///
/// The terms are dense [`Blocks`] unless the model was assembled sparse
/// ([`SparseSystem`], for the lowest modes of a large model).
#[derive(Debug, Clone)]
pub struct System<B = Blocks> {
    /// Model name (from `[model] name`, or the file name).
    pub name: String,
    /// Generalized coordinates.
    pub coordinates: Vec<Coordinate>,
    /// Base motions.
    pub inputs: Vec<Input>,
    /// Named outputs.
    pub outputs: Vec<OutputMap>,
    /// Inertia terms: M = `mass.qq` (kg, kg·m²…).
    pub mass: B,
    /// Damping terms: C = `damping.qq` (N·s/m, N·m·s/rad…).
    pub damping: B,
    /// Stiffness terms: K = `stiffness.qq` (N/m, N·m/rad…).
    pub stiffness: B,
    /// Elements that are not linear (end-stops, friction, tabled dampers):
    /// for the time domain only. M, C and K are the rest of the model.
    pub nonlinear: Vec<crate::nonlinear::NonlinearElement>,
}

/// A system whose terms are kept as triplets: see [`crate::terms`].
pub type SparseSystem = System<crate::terms::SparseBlocks>;

impl<B> System<B> {
    /// Number of coordinates.
    pub fn n(&self) -> usize {
        self.coordinates.len()
    }

    /// Number of inputs.
    pub fn m(&self) -> usize {
        self.inputs.len()
    }

    /// The system itself when it has no nonlinear elements.
    ///
    /// # Errors
    /// [`AnalysisError::Nonlinear`](crate::AnalysisError::Nonlinear), naming
    /// them, when it has: a frequency-domain analysis of such a model is
    /// refused rather than made of its linear part unasked (see
    /// [`System::linear_part`]).
    pub fn require_linear(&self) -> Result<&Self, crate::AnalysisError> {
        if self.nonlinear.is_empty() {
            Ok(self)
        } else {
            Err(crate::AnalysisError::Nonlinear {
                model: self.name.clone(),
                elements: self
                    .nonlinear
                    .iter()
                    .map(|e| format!("{} `{}`", e.law.kind(), e.name))
                    .collect(),
            })
        }
    }
}

impl System {
    /// The system without its nonlinear elements: end-stops never reached,
    /// no friction, no tabled damper — the small-motion behaviour of a seat
    /// whose friction has broken away and whose stops are open.
    ///
    /// # Examples
    /// ```
    /// let sys = bodyvib_core::presets::load("seated7")?.assemble()?;
    /// assert_eq!(sys.linear_part().n(), sys.n());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn linear_part(&self) -> System {
        System {
            nonlinear: Vec::new(),
            ..self.clone()
        }
    }

    /// Index of the input called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|u| u.name == name)
    }

    /// The same system with only the outputs named, in that order.
    ///
    /// # Errors
    /// [`AnalysisError::UnknownOutput`](crate::AnalysisError::UnknownOutput),
    /// with the outputs there are, for the first name that is not an output.
    pub fn select_outputs(&self, names: &[String]) -> Result<System, crate::AnalysisError> {
        let outputs = names
            .iter()
            .map(|n| {
                self.outputs
                    .iter()
                    .find(|o| &o.name == n)
                    .cloned()
                    .ok_or_else(|| crate::AnalysisError::UnknownOutput {
                        model: self.name.clone(),
                        name: n.clone(),
                        available: self.outputs.iter().map(|o| o.name.clone()).collect(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(System {
            outputs,
            ..self.clone()
        })
    }

    /// The unit of the motion that drives the model: its one input's, or
    /// the unit all its inputs share (empty when they differ or there are
    /// none).
    ///
    /// # Example
    /// ```
    /// let sys = bodyvib_core::presets::load("seated7")?.assemble()?;
    /// assert_eq!(sys.drive_unit(), "m");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn drive_unit(&self) -> String {
        crate::frf::common_unit(self)
    }

    /// Unit of a transmissibility `output / input` (`-` when both are the same).
    pub fn transmissibility_unit(&self, output: &OutputMap, input_unit: &str) -> String {
        match (output.unit.as_str(), input_unit) {
            ("", _) | (_, "") => "?".to_string(),
            (a, b) if a == b => "-".to_string(),
            (a, b) => format!("{a}/{b}"),
        }
    }
}

/// A matrix as a list of rows (for output).
pub fn to_rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}
