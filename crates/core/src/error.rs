//! Errors of the analyses (the model itself was already checked).

/// Why an analysis could not be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// `--input NAME` names no input of the model.
    #[error("no input `{name}` (inputs: {})", list(.available))]
    UnknownInput {
        /// The model.
        model: String,
        /// The name asked for.
        name: String,
        /// The model's inputs.
        available: Vec<String>,
    },
    /// An output name that the model does not define.
    #[error("no output `{name}` (outputs: {})", list(.available))]
    UnknownOutput {
        /// The model.
        model: String,
        /// The name asked for.
        name: String,
        /// The model's outputs.
        available: Vec<String>,
    },
    /// A frequency response of a model that has no input.
    #[error("the model has no inputs, so it has no frequency response")]
    NoInputs(String),
    /// A frequency that is zero, negative or not finite.
    #[error("frequency {0} Hz is not positive and finite (or outside 1e-9 to 1e9 Hz)")]
    BadFrequency(f64),
    /// A frequency grid that cannot be built.
    #[error(transparent)]
    BadGrid(#[from] GridError),
    /// The mass matrix has no Cholesky factor: it is not positive definite
    /// (a coordinate without inertia, or inertia that is negative).
    #[error("the mass matrix is not positive definite, so it has no Cholesky factor")]
    MassNotPositiveDefinite,
    /// Matrices of a prepared system whose sizes do not agree (a system
    /// built by hand, not by `assemble`).
    #[error("the system's matrices have inconsistent sizes for {0}")]
    InconsistentSizes(&'static str),
    /// A count of lowest modes that is zero or more than there are.
    #[error("asked for {count} of the lowest modes: give 1 to {available}")]
    BadModeCount {
        /// The count asked for.
        count: usize,
        /// The most that can be found (the coordinates, at most
        /// [`crate::modal::lowest::MAX_LOWEST`]).
        available: usize,
    },
    /// Work whose memory would pass a stated limit.
    #[error("{what} would hold {values} values, more than the {limit} allowed")]
    TooLarge {
        /// What would be allocated.
        what: &'static str,
        /// Values it would hold.
        values: usize,
        /// The limit.
        limit: usize,
    },
    /// The eigen-solver did not converge.
    #[error("the eigenvalue solver did not converge for {0}")]
    NoConvergence(&'static str),
    /// An eigen-solution whose residual is too large to trust.
    #[error("the {what} are inaccurate (relative residual {residual:.1e})")]
    Inaccurate {
        /// Which solution.
        what: &'static str,
        /// max ‖A x − λ B x‖ / (‖A‖ + |λ|‖B‖)‖x‖.
        residual: f64,
    },
    /// Matrices whose entries span more than double precision can hold: an
    /// analysis of them gives numbers that are not finite.
    #[error(
        "the {0} are not finite numbers: the model's masses, stiffnesses or dampings span more than double precision holds (check its values and units)"
    )]
    NotFinite(&'static str),
    /// A frequency-domain analysis of a model with nonlinear elements.
    #[error(
        "the model has nonlinear elements ({}): it is analysed in the time domain only (simulate, seat-test); \
         frequency-domain analyses need a linear model",
        .elements.join(", ")
    )]
    Nonlinear {
        /// The model.
        model: String,
        /// Each element's kind and name, e.g. ``end-stop `seat-stops` ``.
        elements: Vec<String>,
    },
    /// The dynamic stiffness is singular at a frequency (an undamped resonance hit exactly).
    #[error("the response is unbounded at {} Hz (an undamped resonance)", significant(*.0, 6))]
    Singular(f64),
}

/// `x` for a message with `digits` significant digits (a grid's frequency
/// is 0.501187, not 0.5011872336272722), in scientific notation outside
/// 10⁻³ … 10⁶.
pub(crate) fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    if (1e-3..1e6).contains(&x.abs()) {
        let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
        ((x * scale).round() / scale).to_string()
    } else {
        format!("{x:.*e}", (digits - 1) as usize)
    }
}

/// Why a frequency grid cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// The end lies below the start.
    #[error("the grid ends ({to_hz} Hz) below where it starts ({from_hz} Hz)")]
    Reversed {
        /// Start (Hz).
        from_hz: f64,
        /// End (Hz).
        to_hz: f64,
    },
    /// No points.
    #[error("a grid needs at least one point")]
    NoPoints,
    /// More points than a grid may have.
    #[error("{points} points is more than the {limit} a grid may have")]
    TooManyPoints {
        /// Points asked for.
        points: usize,
        /// The limit.
        limit: usize,
    },
    /// One point for a range of two frequencies.
    #[error("a grid from one frequency to another needs at least two points")]
    OnePointForARange,
    /// An empty list of frequencies.
    #[error("the list of frequencies is empty")]
    EmptyList,
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_singular_frequency_is_written_to_six_digits() {
        let at = |f: f64| AnalysisError::Singular(f).to_string();
        assert_eq!(
            at(0.5011872336272722),
            "the response is unbounded at 0.501187 Hz (an undamped resonance)"
        );
        assert_eq!(
            at(4.0),
            "the response is unbounded at 4 Hz (an undamped resonance)"
        );
        assert_eq!(
            at(6.752372371178296e39),
            "the response is unbounded at 6.75237e39 Hz (an undamped resonance)"
        );
        assert_eq!(significant(0.0001234567, 4), "1.235e-4");
        assert_eq!(significant(-2.5, 6), "-2.5");
    }
}
