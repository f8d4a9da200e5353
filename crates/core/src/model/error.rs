//! Errors in model files: where (file, line, column, entry) and why.

use std::fmt;

use crate::expr::ExprError;

/// A problem with a model file, located as precisely as the file allows.
///
/// Displays as one line: `FILE:LINE:COLUMN: ENTRY: REASON`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// The file path, or `preset NAME` for a built-in model.
    pub origin: String,
    /// 1-based line and column in the file, when known.
    pub position: Option<(usize, usize)>,
    /// The entry at fault, e.g. ``elements[2] `seat-pelvis`.stretch``.
    pub entry: Option<String>,
    /// What is wrong.
    pub kind: ModelErrorKind,
}

/// What is wrong with a model file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Io(String),
    /// The TOML is malformed or does not have the expected shape.
    #[error("{0}")]
    Toml(String),
    /// `format` is not `bodyvib-model/1`.
    #[error("unsupported format `{0}` (expected `bodyvib-model/1`)")]
    Format(String),
    /// An expression is malformed, refers to an unknown name, or is not linear.
    #[error(transparent)]
    Expr(#[from] ExprError),
    /// A name is used twice.
    #[error("`{name}` is already defined as {first}")]
    Duplicate {
        /// The name.
        name: String,
        /// Where it was defined first.
        first: String,
    },
    /// A name that cannot be used in expressions.
    #[error(
        "`{0}` is not a valid name (names used in expressions take letters, digits, `_` and `.`, starting with a letter or `_`; labels must not be blank or padded)"
    )]
    InvalidName(String),
    /// An attached model that cannot be found.
    #[error("no preset or model file `{0}` to attach")]
    UnknownModel(String),
    /// An attached model that may not or cannot be read.
    #[error(transparent)]
    AttachRefused(#[from] super::attach::ReadError),
    /// Models attached more deeply than [`super::attach::MAX_ATTACH_DEPTH`].
    #[error("models attach models more than {0} deep")]
    AttachTooDeep(usize),
    /// More coordinates with the attachments than
    /// [`super::attach::MAX_COORDINATES`].
    #[error("with its attachments the model has more than {limit} coordinates (at least {count})")]
    TooManyCoordinates {
        /// Coordinates counted when the limit was passed.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// More coordinates than the dense analyses take
    /// ([`super::attach::MAX_COORDINATES`]).
    #[error(
        "the model has {count} coordinates, more than the {limit} the dense analyses take; \
         find its lowest modes sparse (`modes --lowest N`, `Model::assemble_sparse`)"
    )]
    TooLargeForDense {
        /// Coordinates of the model with its attachments.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A model with bodies and joints beyond [`super::attach::MAX_COORDINATES`]
    /// assembled sparse: bodies are linearised densely.
    #[error(
        "the model has {count} coordinates and bodies and joints, which are linearised \
         densely: at most {limit}"
    )]
    BodiesTooLarge {
        /// Coordinates of the model with its attachments.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// More triplets for one kind of term than
    /// [`crate::terms::MAX_SPARSE_ENTRIES`].
    #[error("the model's terms need more than {limit} entries for one matrix")]
    TooManyTerms {
        /// The limit.
        limit: usize,
    },
    /// An attached model's input that does not exist.
    #[error("the attached model has no input `{name}` (inputs: {})", .available.join(", "))]
    UnknownAttachedInput {
        /// The name given.
        name: String,
        /// Its inputs.
        available: Vec<String>,
    },
    /// An attached model's parameter that does not exist.
    #[error("the attached model has no parameter `{name}` (parameters: {})", .available.join(", "))]
    UnknownAttachedParameter {
        /// The name given.
        name: String,
        /// Its parameters.
        available: Vec<String>,
    },
    /// Models attached in a circle.
    #[error("models attach each other in a cycle: {}", .0.join(" -> "))]
    AttachCycle(Vec<String>),
    /// An error inside an attached model.
    #[error("in the attached model: {0}")]
    Attached(Box<ModelError>),
    /// An input with neither a name nor a symbol.
    #[error("an input needs a `name` or a `symbol`")]
    Unnamed,
    /// Parameters defined in terms of each other.
    #[error("parameters depend on each other in a cycle: {}", .0.join(" -> "))]
    ParameterCycle(Vec<String>),
    /// A motion or stretch with a term that depends on no motion.
    #[error("constant term {0} (only terms in coordinates and inputs are allowed)")]
    ConstantTerm(f64),
    /// A motion or stretch that is identically zero.
    #[error("does not depend on any coordinate or input")]
    NoMotion,
    /// A mass, stiffness or damping that is negative.
    #[error("{what} is {value}, which is negative")]
    Negative {
        /// `mass`, `stiffness` or `damping`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A model without coordinates.
    #[error("the model has no coordinates")]
    NoCoordinates,
    /// Bodies whose joints leave them no motion, and nothing else that moves.
    #[error("the joints hold every body rigidly: the model has no coordinates (nothing can move)")]
    NothingMoves,
    /// A coordinate that appears in no inertia.
    #[error("coordinate `{0}` has no inertia: the mass matrix is singular")]
    NoInertia(String),
    /// A mass matrix that is not positive definite for another reason.
    #[error("the mass matrix is singular: the inertias do not determine the motion of {0}")]
    SingularMass(String),
    /// A joint end that is neither a body, an input nor `ground`.
    #[error("`{name}` is neither a body nor an input frame (bodies: {}; inputs: {}; or `ground`)", .bodies.join(", "), .inputs.join(", "))]
    UnknownEnd {
        /// The name given.
        name: String,
        /// The bodies.
        bodies: Vec<String>,
        /// The inputs.
        inputs: Vec<String>,
    },
    /// A joint needs two different ends, at least one a body.
    #[error("a joint joins two different things, at least one of them a body (got {0})")]
    BadEnds(String),
    /// A key with a fixed set of values.
    #[error("`{value}` is not one of {}", .allowed.join(", "))]
    BadKeyword {
        /// The value given.
        value: String,
        /// The values allowed.
        allowed: Vec<&'static str>,
    },
    /// A point that is not [x, z].
    #[error("a point is written [x, z] (metres), got {0} values")]
    BadPoint(usize),
    /// A body mass or inertia that is not positive where it moves.
    #[error("{what} is {value}: it must be positive unless the body's {dofs} are locked")]
    NonPositive {
        /// `mass` or `inertia`.
        what: &'static str,
        /// The value.
        value: f64,
        /// The degrees of freedom it belongs to.
        dofs: &'static str,
    },
    /// A spring on a direction the joint holds rigidly.
    #[error("a {kind} joint holds its {direction} rigidly: it takes no spring or damper there")]
    SpringOnConstraint {
        /// `pin`, `weld`, `slider`.
        kind: &'static str,
        /// `x`, `z`, `rotation`.
        direction: &'static str,
    },
    /// A constraint implied by the others.
    #[error(
        "its {0} constraint repeats what the other constraints already impose (redundant): remove it or make it elastic"
    )]
    Redundant(&'static str),
    /// A constraint that contradicts the others when the inputs move independently.
    #[error(
        "its {0} constraint conflicts with the others: it would force two inputs to move together"
    )]
    Conflicting(&'static str),
    /// Coordinates defined by motions that do not match the bodies' freedom.
    #[error(
        "{given} coordinates are defined by motions of the bodies, but the bodies have {dof} degrees of freedom after their constraints"
    )]
    CoordinateCount {
        /// Degrees of freedom.
        dof: usize,
        /// Coordinates with a `motion`.
        given: usize,
    },
    /// Coordinates defined by motions that leave some motion of the bodies undetermined.
    #[error(
        "the coordinates defined by motions do not determine the bodies' motion (two of them describe the same motion, or one is fixed by a constraint)"
    )]
    Undetermined,
    /// A body that no joint connects, directly or through others, to an input or the ground.
    #[error("body `{0}` is not held by any joint to an input or the ground")]
    NotHeld(String),
    /// Gravity on a body that the joints do not support.
    #[error("with gravity on, the joints cannot carry the weight of `{0}` (it can move freely)")]
    GravityUnsupported(String),
    /// The bodies' sag under their weight could not be solved.
    #[error(
        "with gravity on, the sag of the bodies under their weight cannot be solved (the eigen-solver did not converge)"
    )]
    GravityNoConvergence,
    /// Bodies without a `[[bodies]]` entry referred to in an output.
    #[error("no body `{0}`")]
    UnknownBody(String),
    /// More nonlinear elements than [`crate::nonlinear::MAX_NONLINEAR`].
    #[error(
        "the model has more than {limit} nonlinear elements (at least {count}, with its attachments)"
    )]
    TooManyNonlinear {
        /// Elements counted when the limit was passed.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A key that does not belong to this kind of nonlinear element.
    #[error("`{key}` is not a key of {kind} element (its keys: {})", .allowed.join(", "))]
    NonlinearKey {
        /// `an end-stop`, `a friction`, `a damper`.
        kind: &'static str,
        /// The key given.
        key: &'static str,
        /// The keys it takes.
        allowed: Vec<&'static str>,
    },
    /// A key this kind of nonlinear element needs.
    #[error("{kind} element needs `{key}`")]
    MissingKey {
        /// `an end-stop`, `a friction`, `a damper`.
        kind: &'static str,
        /// The key missing.
        key: &'static str,
    },
    /// An end-stop with neither limit.
    #[error("an end-stop needs `lower`, `upper` or both (the stretch where each stop is reached)")]
    NoLimits,
    /// An end-stop limit on the wrong side of the rest position.
    #[error(
        "its {which} limit is {value}: the stretch is 0 at rest, so a stop is reached at lower <= 0 <= upper"
    )]
    LimitSide {
        /// `lower` or `upper`.
        which: &'static str,
        /// The value.
        value: f64,
    },
    /// A value that must be positive.
    #[error("{what} is {value}: it must be positive")]
    NotPositive {
        /// What it is.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A damper table with unequal columns.
    #[error(
        "a damper table needs as many forces as velocities (got {velocities} velocities and {forces} forces)"
    )]
    TableLengths {
        /// Velocities given.
        velocities: usize,
        /// Forces given.
        forces: usize,
    },
    /// A damper table too short or too long.
    #[error("a damper table needs 2 to {limit} points (got {points})")]
    TableSize {
        /// Points given.
        points: usize,
        /// The most allowed.
        limit: usize,
    },
    /// Tabled velocities that do not increase.
    #[error("its velocities must increase strictly: velocities[{index}] = {value} does not")]
    TableOrder {
        /// 1-based position.
        index: usize,
        /// The velocity there.
        value: f64,
    },
    /// A tabled force that does not oppose its velocity.
    #[error(
        "at velocity {velocity} its force {force} does not oppose the motion: a damper only dissipates"
    )]
    NotPassive {
        /// The velocity (m/s or rad/s).
        velocity: f64,
        /// The force there (N or N·m).
        force: f64,
    },
    /// A damper table with a force at zero velocity.
    #[error("its force at zero velocity is {0}, not 0: a damper has no force at rest")]
    TableOffset(f64),
    /// No attachment with the prefix asked for.
    #[error("no attached model `{prefix}` (attached: {})", if .available.is_empty() { "none".to_string() } else { .available.join(", ") })]
    NoAttachment {
        /// The prefix asked for.
        prefix: String,
        /// The model's attachment prefixes.
        available: Vec<String>,
    },
    /// A scale factor that is zero, negative or not finite.
    #[error("the scale factor of `{prefix}` is {factor}: it must be positive and finite")]
    BadScale {
        /// The attachment.
        prefix: String,
        /// The factor.
        factor: f64,
    },
    /// An inert mass that is zero, negative or not finite.
    #[error(
        "the inert mass in place of `{prefix}` is {mass_kg} kg: it must be positive and finite"
    )]
    BadInertMass {
        /// The attachment.
        prefix: String,
        /// The mass (kg).
        mass_kg: f64,
    },
    /// A `[subject]` value outside its range.
    #[error("{what} {value} {unit} is outside {lo} to {hi} {unit}")]
    BadSubject {
        /// `body mass` or `stature`.
        what: &'static str,
        /// The value given.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// Least accepted.
        lo: f64,
        /// Greatest accepted.
        hi: f64,
    },
    /// An inert mass where the attachment does not rest on one translation.
    #[error(
        "an inert mass replaces a model attached by one translation; `{prefix}` is attached by {}",
        if .inputs.is_empty() { "none".to_string() } else { .inputs.join(", ") }
    )]
    NotOneTranslation {
        /// The attachment.
        prefix: String,
        /// Its mapped inputs, with their units.
        inputs: Vec<String>,
    },
    /// An output with both or neither of `motion` and `body`.
    #[error("an output needs either a `motion` or a `body` (with optional `at` and `direction`)")]
    OutputTarget,
}

impl ModelError {
    /// An error not tied to a position in the file.
    pub fn new(origin: &str, kind: ModelErrorKind) -> Self {
        ModelError {
            origin: origin.to_string(),
            position: None,
            entry: None,
            kind,
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some((line, col)) = self.position {
            write!(f, ":{line}:{col}")?;
        }
        if let Some(entry) = &self.entry {
            write!(f, ": {entry}")?;
        }
        write!(f, ": {}", self.kind)
    }
}

impl std::error::Error for ModelError {}

/// 1-based line and column (in characters) of a byte offset in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..floor_char_boundary(text, offset)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_one_based() {
        let text = "a = 1\nbb = \"z\"\n";
        assert_eq!(line_col(text, 0), (1, 1));
        assert_eq!(line_col(text, 6), (2, 1));
        assert_eq!(line_col(text, 11), (2, 6));
        assert_eq!(line_col(text, 999), (3, 1));
    }

    #[test]
    fn displays_on_one_line() {
        let e = ModelError {
            origin: "m.toml".into(),
            position: Some((3, 7)),
            entry: Some("parameters.m1".into()),
            kind: ModelErrorKind::Negative {
                what: "mass",
                value: -1.0,
            },
        };
        assert_eq!(
            e.to_string(),
            "m.toml:3:7: parameters.m1: mass is -1, which is negative"
        );
    }
}
