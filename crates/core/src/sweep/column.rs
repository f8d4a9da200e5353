//! The columns a sweep's rows show what varies in: a parameter's value, or
//! a person's body mass or stature.

use super::{Variant, Vary};
use crate::Model;

/// A column of varied values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Column {
    /// The value (SI) of a [`Vary`]'s parameter.
    Parameter {
        /// The index of the [`Vary`].
        vary: usize,
    },
    /// A person's body mass (kg) or stature (m): the model's value times
    /// the ratio, which is a [`Vary`]'s factor to the power 1 / its power.
    Person {
        /// `body_mass` or `stature`.
        name: &'static str,
        /// `kg` or `m`.
        unit: &'static str,
        /// The index of the [`Vary`].
        vary: usize,
        /// Its power.
        power: i32,
        /// The model's value (kg or m).
        reference: f64,
    },
}

impl Column {
    /// Its name: the parameter's, `body_mass` or `stature`.
    pub fn name(&self, model: &Model, vary: &[Vary]) -> String {
        match self {
            Column::Parameter { vary: k } => (vary.get(*k))
                .and_then(|v| model.parameters.get(v.parameter))
                .map_or_else(String::new, |p| p.name.clone()),
            Column::Person { name, .. } => (*name).to_string(),
        }
    }

    /// Its unit, where known.
    pub fn unit(&self, model: &Model, vary: &[Vary]) -> Option<String> {
        match self {
            Column::Parameter { vary: k } => (vary.get(*k))
                .and_then(|v| model.parameters.get(v.parameter))
                .and_then(|p| p.info.unit.clone()),
            Column::Person { unit, .. } => Some((*unit).to_string()),
        }
    }

    /// Its value in variant `v` (NaN where `v` has no such factor).
    pub fn value(&self, v: &Variant) -> f64 {
        match *self {
            Column::Parameter { vary } => v.values.get(vary).copied().unwrap_or(f64::NAN),
            Column::Person {
                vary,
                power,
                reference,
                ..
            } => {
                let f = v.factors.get(vary).copied().unwrap_or(f64::NAN);
                reference
                    * if power == 1 {
                        f
                    } else {
                        f.powf(1.0 / f64::from(power))
                    }
            }
        }
    }
}
