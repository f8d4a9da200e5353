//! Anthropometric scaling: a model of one person made a model of another,
//! of body mass M and stature H, by similitude.
//!
//! Every parameter is multiplied by μ^a λ^b, where M^a L^b T^c is the
//! dimension of its unit, μ = M/M₀ and λ = H/H₀ (λ = 1 when no stature is
//! given: a heavier person of the same height), and time is kept (τ = 1):
//! - **Segment masses × μ.** Segment masses are fixed fractions of body
//!   mass in the published regressions that scale with body mass alone
//!   (de Leva 1996, J. Biomech. 29(9):1223–1230, Table 4; Dempster 1955 via
//!   Winter 2009, Table 4.1): a model's masses scale as its subject's.
//! - **Lengths × λ, rotary inertias × μλ².** De Leva's segment lengths
//!   are his reference subjects' (1.741 m men, 1.735 m women), and each
//!   radius of gyration a fixed fraction of its segment's length, so
//!   I = m (ρ L)² scales as mass × length².
//! - **Stiffness and damping: an assumption.** No published study was
//!   found that gives a seated model's stiffness or damping as a function
//!   of body mass or stature. Holding time (τ = 1) makes every term of the
//!   Lagrangian scale by μλ², so the natural frequencies, damping ratios
//!   and mode shapes stay, the apparent mass is μ times as large and the
//!   transmissibilities are unchanged: translational k and c × μ,
//!   rotational × μλ². That is the assumption of normalising apparent mass
//!   by static mass (Fairley & Griffin 1989, J. Biomech. 22(2):81–94) and
//!   of the seat test's scaled persons ([`crate::Model::scale_attachment`]
//!   is this rule with λ = 1). Measured resonances fall a little with body
//!   mass, which this does not model.
//! - **Kept:** dimensionless parameters (ratios, angles), accelerations
//!   (gravity does not change with the person), and parameters defined by
//!   an expression of others (they follow them).
//!
//! Writing the scaled file is the caller's ([`crate::model::rewrite`]).

pub mod dimension;
mod part;
mod people;

pub use part::{Plan, Planned, Quantity, plan, reference, sweep_varies};
pub use people::People;

use dimension::Dimension;
use serde::{Deserialize, Serialize};

use crate::model::{BODY_MASS_RANGE_KG, LiftError, STATURE_RANGE_M};
use crate::units::Motion;
use crate::{AnalysisError, Model, ModelError};

/// The ratios of the scaling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Similitude {
    /// μ = M/M₀.
    pub mass_ratio: f64,
    /// λ = H/H₀.
    pub length_ratio: f64,
}

impl Similitude {
    /// The factor on a quantity of dimension `d`: μ^a λ^b (time kept).
    pub fn factor(&self, d: Dimension) -> f64 {
        self.mass_ratio.powi(d.mass) * self.length_ratio.powi(d.length)
    }
}

/// What became of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Treatment {
    /// Multiplied by its dimension's factor.
    Scaled,
    /// Defined by an expression of other parameters: follows them.
    Follows,
    /// Dimensionless: kept.
    Dimensionless,
    /// An acceleration (gravity): kept.
    Acceleration,
}

/// One parameter's scaling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterScaling {
    /// Its name (an attached model's with its prefix).
    pub name: String,
    /// Its unit as the file writes it.
    pub unit: String,
    /// The unit's dimension (`M L²`), or empty where not read.
    pub dimension: String,
    /// What became of it.
    pub treatment: Treatment,
    /// The factor on its value.
    pub factor: f64,
    /// Its value before (SI).
    pub from: f64,
    /// And after.
    pub to: f64,
}

/// A person: body mass (kg) and stature (m), where known.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Person {
    /// Body mass (kg).
    pub body_mass_kg: Option<f64>,
    /// Stature (m).
    pub stature_m: Option<f64>,
}

/// A scaled model.
#[derive(Debug, Clone)]
pub struct Scaled {
    /// The model with the scaled values (and the parameters of `part`
    /// lifted to it, `occupant.k1z`).
    pub model: Model,
    /// Each parameter of the part, in order.
    pub parameters: Vec<ParameterScaling>,
    /// The person the model stood for (body mass always known).
    pub from: Person,
    /// The person it stands for now.
    pub to: Person,
    /// Where the reference body mass came from: `subject` or `static`.
    pub from_mass_source: &'static str,
    /// μ and λ.
    pub similitude: Similitude,
}

/// Why a model cannot be scaled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScaleError {
    /// The model or its part cannot be evaluated.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// An attached parameter cannot be lifted.
    #[error(transparent)]
    Lift(#[from] LiftError),
    /// The static mass could not be found.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// Parameters without a unit: their dimension is unknown.
    #[error(
        "{} without a unit, so its dimension is unknown: give each a `unit` in the model file ({})",
        if .names.len() == 1 { "a parameter" } else { "parameters" },
        .names.join(", ")
    )]
    NoUnit {
        /// Their names.
        names: Vec<String>,
    },
    /// A unit that cannot be read.
    #[error("parameter `{name}`: unit {why}")]
    BadUnit {
        /// The parameter.
        name: String,
        /// Why.
        why: String,
    },
    /// A stature asked for, and the model's not known.
    #[error(
        "`{model}` does not state the stature it stands for: add `[subject] stature = …` (m) to its file"
    )]
    NoStature {
        /// The model's (or part's) name.
        model: String,
    },
    /// No `[subject] body_mass`, and the mass the model rests on an input
    /// is not fixed by its springs.
    #[error(
        "`{model}` states no body mass and the mass it carries on `{input}` is not fixed by the springs"
    )]
    NoStaticMass {
        /// The model's name.
        model: String,
        /// The input.
        input: String,
    },
    /// A body mass or stature outside its range.
    #[error("{what} {value} {unit}: give {lo} to {hi} {unit}")]
    OutOfRange {
        /// `body mass` or `stature`, of whom.
        what: String,
        /// The value.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// Least.
        lo: f64,
        /// Greatest.
        hi: f64,
    },
    /// A person's quantity drawn, and no parameter has its dimension.
    #[error("no parameter of the model has a unit of {dimension}")]
    NothingScales {
        /// `mass` or `length`.
        dimension: &'static str,
    },
    /// No attachment of that prefix.
    #[error("the model has no attached part `{prefix}` (parts: {})", if .available.is_empty() { "none".to_string() } else { .available.join(", ") })]
    NoPart {
        /// The prefix asked for.
        prefix: String,
        /// The prefixes there are.
        available: Vec<String>,
    },
}

fn in_range(
    what: &str,
    value: f64,
    unit: &'static str,
    (lo, hi): (f64, f64),
) -> Result<f64, ScaleError> {
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ScaleError::OutOfRange {
            what: what.to_string(),
            value,
            unit,
            lo,
            hi,
        })
    }
}

/// The body mass a model rests on its translational inputs in static
/// equilibrium (kg): the sum of their static masses.
///
/// # Errors
/// [`ScaleError::Model`] or [`ScaleError::Analysis`] when it cannot be
/// assembled or analysed; [`ScaleError::NoStaticMass`] when a
/// translational input's static mass is not fixed by the springs.
pub fn static_body_mass(model: &Model) -> Result<f64, ScaleError> {
    let sys = model.linear_part().assemble()?;
    let modes = sys.undamped_modes()?;
    let mut total = 0.0;
    for (u, m) in sys.inputs.iter().zip(&modes.static_mass) {
        if Motion::of_unit(&u.unit) != Some(Motion::Translation) {
            continue;
        }
        total += m.ok_or_else(|| ScaleError::NoStaticMass {
            model: model.info.name.clone(),
            input: u.name.clone(),
        })?;
    }
    Ok(total)
}

/// `model` scaled to the person `to` (its part `part`, an attachment's
/// prefix, or its own parameters), from the person `from` (each value
/// not given: the `[subject]` of the part's file, or for the body mass the
/// mass it rests on its supports, [`static_body_mass`]).
///
/// # Errors
/// [`ScaleError::OutOfRange`] for a body mass (1–500 kg) or stature
/// (0.3–3 m) out of range; as [`plan`]; as [`reference`] (a stature asked
/// for when the model's is not known: [`ScaleError::NoStature`]);
/// [`ScaleError::Model`] when the model cannot be evaluated.
///
/// # Example
/// `seated7` stands for the 68.6 kg its file's masses add up to; as a 95 kg
/// person its pelvis mass is 95/68.6 times as large, its natural
/// frequencies the same.
/// ```
/// use bodyvib_core::scaling::{Person, scale};
/// let m = bodyvib_core::presets::load("seated7")?;
/// let to = Person { body_mass_kg: Some(95.0), stature_m: None };
/// let s = scale(&m, None, to, Person::default())?;
/// assert!((s.similitude.mass_ratio / (95.0 / 68.6) - 1.0).abs() < 1e-9);
/// let m1 = s.parameters.iter().find(|p| p.name == "m1").unwrap();
/// assert!((m1.to / (8.92 * 95.0 / 68.6) - 1.0).abs() < 1e-9);
/// let f = |m: &bodyvib_core::Model| m.assemble().unwrap().undamped_modes().unwrap().modes[0].frequency_hz;
/// assert!((f(&s.model) / f(&m) - 1.0).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn scale(
    model: &Model,
    part: Option<&str>,
    to: Person,
    from: Person,
) -> Result<Scaled, ScaleError> {
    let target_mass = in_range(
        "body mass",
        to.body_mass_kg.unwrap_or(f64::NAN),
        "kg",
        BODY_MASS_RANGE_KG,
    )?;
    let target_stature = match to.stature_m {
        Some(h) => Some(in_range("stature", h, "m", STATURE_RANGE_M)?),
        None => None,
    };
    let Plan {
        model: mut scaled,
        parameters: planned,
    } = plan(model, part)?;
    let (reference, from_mass_source) = reference(model, part, from, target_stature.is_some())?;
    let similitude = Similitude {
        mass_ratio: target_mass / reference.body_mass_kg.unwrap_or(f64::NAN),
        length_ratio: match (target_stature, reference.stature_m) {
            (Some(h), Some(h0)) => h / h0,
            _ => 1.0,
        },
    };
    let values = scaled.parameter_values()?;
    let mut out = Vec::with_capacity(planned.len());
    for p in &planned {
        let from = values.values()[p.index];
        let factor = if p.treatment == Treatment::Scaled {
            similitude.factor(p.dimension)
        } else {
            1.0
        };
        out.push(ParameterScaling {
            name: scaled.parameters[p.index].name.clone(),
            unit: p.unit.clone(),
            dimension: if p.unit.is_empty() {
                String::new()
            } else {
                p.dimension.to_string()
            },
            treatment: p.treatment,
            factor,
            from,
            to: from * factor,
        });
    }
    for (p, o) in planned.iter().zip(&out) {
        if p.treatment == Treatment::Scaled {
            scaled.set_parameter(p.index, o.to);
        }
    }
    Ok(Scaled {
        model: scaled,
        parameters: out,
        from: Person {
            body_mass_kg: reference.body_mass_kg,
            stature_m: reference.stature_m,
        },
        to: Person {
            body_mass_kg: Some(target_mass),
            stature_m: target_stature.or(reference.stature_m),
        },
        from_mass_source,
        similitude,
    })
}
