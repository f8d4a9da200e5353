//! A person's body mass and stature as dimensions of a sweep: the draws of
//! [`super::sweep_varies`] planned once for a model, and the column that
//! shows each in a sweep's rows ([`crate::sweep::Column::Person`]).

use super::{Person, Plan, Quantity, ScaleError, plan, reference, sweep_varies};
use crate::Model;
use crate::sweep::{Column, Distribution, Vary};

/// The person a sweep's `body_mass` and `stature` draws scale.
#[derive(Debug, Clone)]
pub struct People {
    plan: Plan,
    reference: Person,
}

impl People {
    /// Plans the scaling of `part` of `model` (its own parameters for
    /// `None`) for the person `from` gives, or its file's `[subject]`, or
    /// its static mass (see [`reference`]); `stature` when a stature is
    /// drawn (the model must then state its own). `model` becomes the
    /// plan's model (an attachment's parameters lifted), which the draws'
    /// [`Vary`] index.
    ///
    /// # Errors
    /// [`ScaleError`] from [`plan`] (no part, a parameter without a unit or
    /// with one that cannot be read) or [`reference`] (no stature, no
    /// static mass, a value out of range).
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::scaling::{People, Person, Quantity};
    /// use bodyvib_core::sweep::Distribution;
    /// let mut m = bodyvib_core::presets::load("seated7")?;
    /// let people = People::new(&mut m, None, Person::default(), false)?;
    /// let kg = Distribution::Normal { mean: 75.0, sd: 12.0 };
    /// let (vary, column) = people.draw(Quantity::BodyMass, kg, 0, 0)?;
    /// assert_eq!(vary.len(), 26);
    /// assert_eq!(column.name(&m, &vary), "body_mass");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        model: &mut Model,
        part: Option<&str>,
        from: Person,
        stature: bool,
    ) -> Result<People, ScaleError> {
        let plan = plan(model, part)?;
        let (reference, _) = reference(model, part, from, stature)?;
        *model = plan.model.clone();
        Ok(People { plan, reference })
    }

    /// The person the model stands for.
    pub fn reference(&self) -> Person {
        self.reference
    }

    /// The variations that draw `quantity` from `values` (kg or m) on draw
    /// `draw`, and the column that shows it when the first of them is at
    /// index `at` of the sweep's variations.
    ///
    /// # Errors
    /// [`ScaleError::NothingScales`] when no parameter of the part has a
    /// unit with that dimension; [`ScaleError::NoStature`] for a stature
    /// the model does not state.
    pub fn draw(
        &self,
        quantity: Quantity,
        values: Distribution,
        draw: usize,
        at: usize,
    ) -> Result<(Vec<Vary>, Column), ScaleError> {
        let value = match quantity {
            Quantity::BodyMass => self.reference.body_mass_kg,
            Quantity::Stature => self.reference.stature_m,
        };
        let Some(reference) = value else {
            return Err(ScaleError::NoStature {
                model: self.plan.model.info.name.clone(),
            });
        };
        let vary = sweep_varies(&self.plan, quantity, values, &self.reference, draw).ok_or(
            ScaleError::NothingScales {
                dimension: match quantity {
                    Quantity::BodyMass => "mass",
                    Quantity::Stature => "length",
                },
            },
        )?;
        let column = Column::Person {
            name: quantity.name(),
            unit: quantity.unit(),
            vary: at,
            power: vary[0].power,
            reference,
        };
        Ok((vary, column))
    }
}
