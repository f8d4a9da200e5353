//! The part of a model a scaling acts on: its parameters with their
//! dimensions and treatments ([`plan`]), the person it stands for
//! ([`reference`]), and a person's draws as sweep variations
//! ([`sweep_varies`]).

use super::dimension::{self, Dimension};
use super::{Person, ScaleError, Treatment, in_range, static_body_mass};
use crate::Model;
use crate::model::{BODY_MASS_RANGE_KG, STATURE_RANGE_M};

/// A part's parameters on a model (an attachment's lifted to it,
/// `occupant.k1z`), each with its dimension and what scaling does to it.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The model, with the part's parameters lifted.
    pub model: Model,
    /// Each parameter of the part, in order.
    pub parameters: Vec<Planned>,
}

/// One parameter of a [`Plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// Its index in [`Plan::model`]'s parameters.
    pub index: usize,
    /// Its unit as written (empty for none).
    pub unit: String,
    /// The unit's dimension (dimensionless where there is no unit).
    pub dimension: Dimension,
    /// What scaling does to it.
    pub treatment: Treatment,
}

/// The part `part` of `model` (an attachment's prefix, or its own
/// parameters) and what scaling does to each of its parameters.
///
/// # Errors
/// [`ScaleError::NoPart`] for an unknown part; [`ScaleError::NoUnit`]
/// listing the parameters defined by a number without a unit,
/// [`ScaleError::BadUnit`] for a unit [`dimension::of_unit`] refuses;
/// [`ScaleError::Lift`] when an attached parameter cannot be lifted.
pub fn plan(model: &Model, part: Option<&str>) -> Result<Plan, ScaleError> {
    let own = part_of(model, part)?;
    let mut lifted = model.clone();
    let indices: Vec<usize> = match part {
        None => (0..model.parameters.len()).collect(),
        Some(prefix) => (own.parameters.iter())
            .map(|p| lifted.lift_parameter(&format!("{prefix}.{}", p.name)))
            .collect::<Result<_, _>>()?,
    };
    let number = |i: usize| {
        matches!(
            lifted.parameters[i].value.expr.kind,
            crate::expr::ExprKind::Number(_)
        )
    };
    let missing: Vec<String> = (indices.iter())
        .filter(|&&i| number(i) && lifted.parameters[i].info.unit.is_none())
        .map(|&i| lifted.parameters[i].name.clone())
        .collect();
    if !missing.is_empty() {
        return Err(ScaleError::NoUnit { names: missing });
    }
    let mut parameters = Vec::with_capacity(indices.len());
    for &index in &indices {
        let p = &lifted.parameters[index];
        let unit = p.info.unit.clone().unwrap_or_default();
        let dimension = dimension::of_unit(&unit).map_err(|why| ScaleError::BadUnit {
            name: p.name.clone(),
            why,
        })?;
        let treatment = if !number(index) {
            Treatment::Follows
        } else if dimension.is_dimensionless() {
            Treatment::Dimensionless
        } else if dimension
            == (Dimension {
                mass: 0,
                length: 1,
                time: -2,
            })
        {
            Treatment::Acceleration
        } else {
            Treatment::Scaled
        };
        parameters.push(Planned {
            index,
            unit,
            dimension,
            treatment,
        });
    }
    Ok(Plan {
        model: lifted,
        parameters,
    })
}

/// A person's quantity a sweep may vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Body mass (kg): each scaled parameter × μ^a.
    BodyMass,
    /// Stature (m): each scaled parameter × λ^b.
    Stature,
}

impl Quantity {
    /// Its name in a sweep: `body_mass` or `stature`.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::BodyMass => "body_mass",
            Quantity::Stature => "stature",
        }
    }

    /// Its unit: `kg` or `m`.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::BodyMass => "kg",
            Quantity::Stature => "m",
        }
    }

    /// The quantity `name` names (`body_mass`, `stature`), if any.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::scaling::Quantity;
    /// assert_eq!(Quantity::parse("stature"), Some(Quantity::Stature));
    /// assert_eq!(Quantity::parse("k1z"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Quantity> {
        [Quantity::BodyMass, Quantity::Stature]
            .into_iter()
            .find(|q| q.name() == name)
    }
}

/// The variations of a sweep that draw `quantity` from `values` (in kg or
/// m) for the person `reference` stands for: one [`crate::sweep::Vary`] on
/// draw `draw` for each parameter of `plan` that scales with it, with the
/// factor's distribution `values` / the reference's value and the
/// parameter's power of mass (or length) as its power. `None` when the
/// reference's value is not known or no parameter scales with it.
///
/// # Example
/// ```
/// use bodyvib_core::scaling::{Quantity, plan, reference, sweep_varies};
/// use bodyvib_core::scaling::Person;
/// use bodyvib_core::sweep::Distribution;
/// let m = bodyvib_core::presets::load("seated7")?;
/// let p = plan(&m, None)?;
/// let (r, _) = reference(&m, None, Person::default(), false)?;
/// let kg = Distribution::Normal { mean: 75.0, sd: 12.0 };
/// let v = sweep_varies(&p, Quantity::BodyMass, kg, &r, 0).unwrap();
/// assert_eq!(v.len(), 26); // 5 masses, 5 inertias, 8 stiffnesses, 8 dampings
/// assert!(v.iter().all(|v| v.power == 1 && v.draw == 0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn sweep_varies(
    plan: &Plan,
    quantity: Quantity,
    values: crate::sweep::Distribution,
    reference: &Person,
    draw: usize,
) -> Option<Vec<crate::sweep::Vary>> {
    let (value, power): (Option<f64>, fn(Dimension) -> i32) = match quantity {
        Quantity::BodyMass => (reference.body_mass_kg, |d| d.mass),
        Quantity::Stature => (reference.stature_m, |d| d.length),
    };
    let factor = values.scaled(1.0 / value?);
    let v: Vec<crate::sweep::Vary> = (plan.parameters.iter())
        .filter(|p| p.treatment == Treatment::Scaled && power(p.dimension) != 0)
        .map(|p| crate::sweep::Vary {
            parameter: p.index,
            distribution: factor,
            draw,
            power: power(p.dimension),
        })
        .collect();
    (!v.is_empty()).then_some(v)
}

/// The model `part` names (itself for none).
fn part_of<'m>(model: &'m Model, part: Option<&str>) -> Result<&'m Model, ScaleError> {
    match part {
        None => Ok(model),
        Some(prefix) => model
            .attachments
            .iter()
            .find(|a| a.prefix == prefix)
            .map(|a| a.model.as_ref())
            .ok_or_else(|| ScaleError::NoPart {
                prefix: prefix.to_string(),
                available: model.attachments.iter().map(|a| a.prefix.clone()).collect(),
            }),
    }
}

/// The person `part` of `model` stands for: each of `given`'s values, else
/// its file's `[subject]`, else for the body mass the mass it rests on its
/// supports ([`static_body_mass`]); with where the body mass came from
/// (`given`, `subject` or `static`). The stature is required when
/// `stature` is true.
///
/// # Errors
/// [`ScaleError::NoPart`] for an unknown part, [`ScaleError::OutOfRange`]
/// for a given value out of range, [`ScaleError::NoStature`] when the
/// stature is required and not known, [`ScaleError::NoStaticMass`] (or
/// the model's errors) when the static mass is needed and not fixed.
pub fn reference(
    model: &Model,
    part: Option<&str>,
    given: Person,
    stature: bool,
) -> Result<(Person, &'static str), ScaleError> {
    let own = part_of(model, part)?;
    let subject = &own.info.subject;
    let (mass, source) = match (given.body_mass_kg, subject.body_mass_kg) {
        (Some(m), _) => (
            in_range("the reference body mass", m, "kg", BODY_MASS_RANGE_KG)?,
            "given",
        ),
        (None, Some(m)) => (m, "subject"),
        (None, None) => (static_body_mass(own)?, "static"),
    };
    let height = match (given.stature_m, subject.stature_m) {
        (Some(h), _) => Some(in_range("the reference stature", h, "m", STATURE_RANGE_M)?),
        (None, h) => h,
    };
    if stature && height.is_none() {
        return Err(ScaleError::NoStature {
            model: own.info.name.clone(),
        });
    }
    Ok((
        Person {
            body_mass_kg: Some(mass),
            stature_m: height,
        },
        source,
    ))
}
