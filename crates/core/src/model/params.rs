//! Resolution of parameters defined in terms of each other, in any order.

use std::collections::HashMap;

use super::{CONSTANTS, Model, ModelError, ModelErrorKind};
use crate::expr::Symbol;

/// The numeric value of every parameter of a model, in the model's order.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValues {
    values: Vec<f64>,
}

impl ParameterValues {
    pub(crate) fn placeholder(n: usize) -> Self {
        ParameterValues {
            values: vec![0.0; n],
        }
    }

    /// Values in the order of [`Model::parameters`].
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

impl Model {
    /// Gives parameter `i` the value `value` (SI) in place of its
    /// definition, so that every later evaluation (and the parameters
    /// defined from it) uses it; returns false, changing nothing, when `i`
    /// names no parameter or `value` is not finite.
    ///
    /// # Example
    /// ```
    /// let mut m = bodyvib_core::presets::load("seated7")?;
    /// let i = m.parameters.iter().position(|p| p.name == "k1z").unwrap();
    /// assert!(m.set_parameter(i, 2.0e5));
    /// assert_eq!(m.parameter_values()?.values()[i], 2.0e5);
    /// assert!(!m.set_parameter(i, f64::NAN));
    /// assert_eq!(m.parameter_values()?.values()[i], 2.0e5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn set_parameter(&mut self, i: usize, value: f64) -> bool {
        let Some(p) = self.parameters.get_mut(i).filter(|_| value.is_finite()) else {
            return false;
        };
        let text = value.to_string();
        p.value.expr = crate::expr::Expr {
            kind: crate::expr::ExprKind::Number(value),
            span: 0..text.len(),
        };
        p.value.text = text;
        true
    }

    /// Evaluates every parameter (SI units).
    ///
    /// # Errors
    /// [`ModelErrorKind::ParameterCycle`], with the names around the cycle,
    /// for parameters defined in terms of each other; for a definition that
    /// cannot be evaluated, [`ModelErrorKind::Expr`] with
    /// [`ExprError::UnknownName`], [`ExprError::MotionNotAllowed`] (a
    /// coordinate or input symbol in it), [`ExprError::DivisionByZero`] or
    /// [`ExprError::NotFinite`]. Each is located at the definition.
    ///
    /// [`ExprError::UnknownName`]: crate::expr::ExprError::UnknownName
    /// [`ExprError::MotionNotAllowed`]: crate::expr::ExprError::MotionNotAllowed
    /// [`ExprError::DivisionByZero`]: crate::expr::ExprError::DivisionByZero
    /// [`ExprError::NotFinite`]: crate::expr::ExprError::NotFinite
    pub fn parameter_values(&self) -> Result<ParameterValues, ModelError> {
        self.parameter_values_scaled(&[])
    }

    /// Evaluates every parameter, multiplying parameter `i` by `factors[i]`
    /// (missing factors are 1) after evaluating its definition, so that the
    /// parameters defined from it follow.
    ///
    /// # Errors
    /// As [`Model::parameter_values`]; a factor is not checked (a product
    /// that is not finite is no error here).
    pub fn parameter_values_scaled(&self, factors: &[f64]) -> Result<ParameterValues, ModelError> {
        self.parameter_values_set(factors, &[])
    }

    /// As [`Model::parameter_values_scaled`], with parameter `i` of each
    /// `(i, value)` in `set` taking `value` in place of its definition (the
    /// parameters defined from it follow).
    ///
    /// # Errors
    /// As [`Model::parameter_values`], except that a parameter in `set` is
    /// not evaluated, so its definition cannot fail and a cycle through it is
    /// broken. An index in `set` that names no parameter is ignored.
    pub fn parameter_values_set(
        &self,
        factors: &[f64],
        set: &[(usize, f64)],
    ) -> Result<ParameterValues, ModelError> {
        let index: HashMap<&str, usize> = self
            .parameters
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.as_str(), i))
            .collect();
        let mut state = vec![State::Pending; self.parameters.len()];
        let mut values = vec![0.0; self.parameters.len()];
        for &(i, v) in set {
            if let (Some(s), Some(x)) = (state.get_mut(i), values.get_mut(i)) {
                *s = State::Done;
                *x = v;
            }
        }
        let mut resolver = Resolver {
            model: self,
            index: &index,
            factors,
            state: &mut state,
            values: &mut values,
            stack: Vec::new(),
        };
        for i in 0..self.parameters.len() {
            resolver.resolve(i)?;
        }
        Ok(ParameterValues { values })
    }
}

#[derive(Clone, Copy, PartialEq)]
enum State {
    Pending,
    InProgress,
    Done,
}

struct Resolver<'a> {
    model: &'a Model,
    index: &'a HashMap<&'a str, usize>,
    factors: &'a [f64],
    state: &'a mut [State],
    values: &'a mut [f64],
    stack: Vec<usize>,
}

impl Resolver<'_> {
    /// Depth-first, with an explicit stack: chains of any length, no recursion.
    fn resolve(&mut self, start: usize) -> Result<f64, ModelError> {
        if self.state[start] == State::Done {
            return Ok(self.values[start]);
        }
        let deps = |i: usize| -> Vec<usize> {
            self.model.parameters[i]
                .value
                .expr
                .names()
                .into_iter()
                .filter_map(|(n, _)| self.index.get(n).copied())
                .collect()
        };
        self.state[start] = State::InProgress;
        self.stack.push(start);
        let mut todo: Vec<(Vec<usize>, usize)> = vec![(deps(start), 0)];
        while let Some((list, next)) = todo.last_mut() {
            if let Some(&j) = list.get(*next) {
                *next += 1;
                match self.state[j] {
                    State::Done => {}
                    State::InProgress => {
                        let from = self.stack.iter().position(|&k| k == j).unwrap_or(0);
                        let mut cycle: Vec<String> = self.stack[from..]
                            .iter()
                            .map(|&k| self.model.parameters[k].name.clone())
                            .collect();
                        cycle.push(self.model.parameters[j].name.clone());
                        let p = &self.model.parameters[j];
                        return Err(self.model.field_error(
                            &p.value,
                            0,
                            ModelErrorKind::ParameterCycle(cycle),
                        ));
                    }
                    State::Pending => {
                        self.state[j] = State::InProgress;
                        self.stack.push(j);
                        let d = deps(j);
                        todo.push((d, 0));
                    }
                }
            } else {
                let i = self.stack.pop().unwrap_or(start);
                todo.pop();
                self.evaluate(i)?;
            }
        }
        Ok(self.values[start])
    }

    /// Evaluates parameter `i`, whose dependencies are all done.
    fn evaluate(&mut self, i: usize) -> Result<(), ModelError> {
        let p = &self.model.parameters[i];
        let coordinates = &self.model.coordinates;
        let inputs = &self.model.inputs;
        let lookup = |name: &str| -> Option<Symbol> {
            if let Some(&j) = self.index.get(name) {
                return Some(Symbol::Value(self.values[j]));
            }
            if coordinates.iter().any(|c| c.name == name) || inputs.iter().any(|u| u.symbol == name)
            {
                return Some(Symbol::Variable(0));
            }
            CONSTANTS
                .iter()
                .find(|(n, _)| *n == name)
                .map(|&(_, v)| Symbol::Value(v))
        };
        let value = p
            .value
            .expr
            .eval_constant(&p.value.text, &lookup)
            .map_err(|e| self.model.field_error(&p.value, e.offset(), e.into()))?;
        self.state[i] = State::Done;
        self.values[i] = value * self.factors.get(i).copied().unwrap_or(1.0);
        Ok(())
    }
}
