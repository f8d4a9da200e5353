//! Lagrange's equations applied to the energies of a [`Model`]: the matrices of
//! a [`System`].

use crate::expr::{LinearForm, SparseForm};
use crate::model::{Field, Model, ModelError, ModelErrorKind, OutputTarget, ParameterValues};
use crate::system::{Blocks, OutputMap, System};
use crate::terms::Terms;

mod compose;
mod nonlinear;
mod sparse;

impl Model {
    /// Assembles M, C, K and the input terms with the file's parameter values.
    ///
    /// # Errors
    /// [`ModelError`] for a parameter that cannot be evaluated, an
    /// expression that is not linear in the motions, a mass matrix that is
    /// not positive definite, and the other checks of
    /// `docs/model-format.md`, each located in its file.
    pub fn assemble(&self) -> Result<System, ModelError> {
        self.assemble_with(&self.parameter_values()?)
    }

    /// Assembles with given parameter values (e.g. from
    /// [`Model::parameter_values_scaled`]); attached models take theirs from
    /// their own file and the host's `[[attach]] parameters`.
    ///
    /// # Errors
    /// As [`Model::assemble`].
    pub fn assemble_with(&self, values: &ParameterValues) -> Result<System, ModelError> {
        let count = self.composite_size().0;
        if count > crate::model::attach::MAX_COORDINATES {
            return Err(ModelError::new(
                &self.origin,
                ModelErrorKind::TooLargeForDense {
                    count,
                    limit: crate::model::attach::MAX_COORDINATES,
                },
            ));
        }
        let sys = self.assemble_raw::<Blocks>(values)?;
        self.check_mass(&sys)?;
        Ok(sys)
    }

    /// Own entries and attachments, without the mass-matrix check (an
    /// attached model may get its mass only from its host, or the reverse).
    pub(crate) fn assemble_raw<B: Terms>(
        &self,
        values: &ParameterValues,
    ) -> Result<System<B>, ModelError> {
        let own = self.assemble_own::<B>(values)?;
        if self.attachments.is_empty() {
            Ok(own)
        } else {
            self.compose(own, values)
        }
    }

    /// The system of this model's own entries.
    fn assemble_own<B: Terms>(&self, values: &ParameterValues) -> Result<System<B>, ModelError> {
        // The composite's variables: entries may act on attached coordinates.
        let n = self.composite_size().0;
        let m = self.composite_size().1;
        let map = self.body_map(values)?;
        let table = self.symbols_with(values, map.as_ref());
        let lookup = |name: &str| table.get(name).cloned();
        let constant = |field: &Field, what: &'static str| -> Result<f64, ModelError> {
            let v = field
                .expr
                .eval_constant(&field.text, &lookup)
                .map_err(|e| self.field_error(field, e.offset(), e.into()))?;
            if v < 0.0 {
                return Err(self.field_error(
                    field,
                    0,
                    ModelErrorKind::Negative { what, value: v },
                ));
            }
            Ok(v)
        };
        // A motion: linear, without a constant, not zero.
        let sparse_motion = |field: &Field| -> Result<SparseForm, ModelError> {
            let f = field
                .expr
                .eval_sparse(&field.text, n + m, &lookup)
                .map_err(|e| self.field_error(field, e.offset(), e.into()))?;
            if f.constant != 0.0 {
                return Err(self.field_error(field, 0, ModelErrorKind::ConstantTerm(f.constant)));
            }
            if !f.has_motion() {
                return Err(self.field_error(field, 0, ModelErrorKind::NoMotion));
            }
            Ok(f)
        };
        // Over every variable (outputs, nonlinear elements) …
        let motion = |field: &Field| sparse_motion(field).map(|f| f.dense(n + m));
        // … or as its terms (inertias and elements).
        let terms = |field: &Field| sparse_motion(field).map(|f| f.terms);
        // weight·wᵢ·wⱼ must stay finite even when each factor is.
        let finite = |field: &Field, weight: f64, w: &[(usize, f64)]| -> Result<(), ModelError> {
            let big = w.iter().fold(0.0f64, |m, c| m.max(c.1.abs()));
            if (weight * big * big).is_finite() {
                Ok(())
            } else {
                let kind = ModelErrorKind::Expr(crate::expr::ExprError::NotFinite {
                    term: format!("{weight:e} × ({big:e})²"),
                    offset: 0,
                });
                Err(self.field_error(field, 0, kind))
            }
        };
        let mut mass = B::zeros(n, m);
        for inertia in &self.inertias {
            let v = constant(&inertia.value, "mass (or rotary inertia)")?;
            let w = terms(&inertia.motion)?;
            finite(&inertia.value, v, &w)?;
            mass.add_terms(v, &w);
        }
        let mut damping = B::zeros(n, m);
        let mut stiffness = B::zeros(n, m);
        for e in &self.elements {
            let s = terms(&e.stretch)?;
            if let Some(k) = &e.stiffness {
                let v = constant(k, "stiffness")?;
                finite(k, v, &s)?;
                stiffness.add_terms(v, &s);
            }
            if let Some(c) = &e.damping {
                let v = constant(c, "damping")?;
                finite(c, v, &s)?;
                damping.add_terms(v, &s);
            }
        }
        let signed = |field: &Field| -> Result<f64, ModelError> {
            field
                .expr
                .eval_constant(&field.text, &lookup)
                .map_err(|e| self.field_error(field, e.offset(), e.into()))
        };
        let nonlinear = self
            .nonlinear
            .iter()
            .map(|e| self.nonlinear_element(e, n, &signed, &motion))
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(map) = &map {
            self.add_bodies(map, values, [&mut mass, &mut damping, &mut stiffness])?;
        }
        let mut outputs = Vec::with_capacity(self.outputs.len());
        for o in &self.outputs {
            let (f, unit) = match &o.target {
                OutputTarget::Motion(field) => {
                    let f = motion(field)?;
                    let unit = self.infer_unit(&f.coeffs);
                    (f, unit)
                }
                OutputTarget::Point {
                    body,
                    at,
                    direction,
                } => {
                    let Some(map) = &map else {
                        return Err(ModelError::new(&self.origin, ModelErrorKind::OutputTarget));
                    };
                    let coeffs = self.point_form(map, values, *body, at.as_ref(), *direction)?;
                    let f = LinearForm {
                        constant: 0.0,
                        coeffs,
                    };
                    (f, direction.unit().to_string())
                }
            };
            let unit = o.unit.clone().unwrap_or(unit);
            outputs.push(OutputMap {
                name: o.name.clone(),
                unit,
                coordinate_gains: f.coeffs[..n].to_vec(),
                input_gains: f.coeffs[n..].to_vec(),
            });
        }
        let name = if self.info.name.is_empty() {
            self.origin.clone()
        } else {
            self.info.name.clone()
        };
        Ok(System {
            name,
            coordinates: self.coordinates.clone(),
            inputs: self.inputs.clone(),
            outputs,
            mass,
            damping,
            stiffness,
            nonlinear,
        })
    }

    /// The unit shared by every motion in `coeffs`, or empty when they differ.
    fn infer_unit(&self, coeffs: &[f64]) -> String {
        let (n, _) = self.composite_size();
        let (own_n, own_m) = (self.coordinates.len(), self.inputs.len());
        // Units of attached variables are not known here: such an output
        // needs its `unit`.
        let attached = coeffs[own_n..n]
            .iter()
            .chain(&coeffs[n + own_m..])
            .any(|&c| c != 0.0);
        if attached {
            return String::new();
        }
        let units = self
            .coordinates
            .iter()
            .map(|c| &c.unit)
            .zip(&coeffs[..own_n]);
        let units = units.chain(
            self.inputs
                .iter()
                .map(|u| &u.unit)
                .zip(&coeffs[n..n + own_m]),
        );
        let mut found: Option<&String> = None;
        for (unit, &c) in units {
            if c == 0.0 {
                continue;
            }
            match found {
                Some(u) if u != unit => return String::new(),
                _ => found = Some(unit),
            }
        }
        found.cloned().unwrap_or_default()
    }

    /// M must be positive definite: name a coordinate without inertia, or the
    /// first one whose motion the inertias leave undetermined.
    fn check_mass(&self, sys: &System) -> Result<(), ModelError> {
        let m = &sys.mass.qq;
        let n = m.nrows();
        for i in 0..n {
            if (0..n).all(|j| m[(i, j)] == 0.0) {
                return Err(self.coordinate_error(
                    i,
                    ModelErrorKind::NoInertia(sys.coordinates[i].name.clone()),
                ));
            }
        }
        // faer's blocked factor first: a pivot lost to rounding (relative
        // 1e-12 of the diagonal) counts as zero. Only a mass matrix that
        // fails is factored again by hand, so that the failing pivot names
        // its coordinate.
        if let Ok(llt) = m.llt(faer::Side::Lower) {
            let l = llt.L();
            if (0..n).all(|j| l[(j, j)] * l[(j, j)] > 1e-12 * m[(j, j)]) {
                return Ok(());
            }
        }
        let mut l = vec![0.0; n * n];
        for j in 0..n {
            let mut d = m[(j, j)];
            for k in 0..j {
                d -= l[j * n + k] * l[j * n + k];
            }
            // Written so that a NaN pivot also fails.
            if d.is_nan() || d <= 1e-12 * m[(j, j)] {
                return Err(self.coordinate_error(
                    j,
                    ModelErrorKind::SingularMass(format!("`{}`", sys.coordinates[j].name)),
                ));
            }
            let d = d.sqrt();
            l[j * n + j] = d;
            for i in j + 1..n {
                let mut s = m[(i, j)];
                for k in 0..j {
                    s -= l[i * n + k] * l[j * n + k];
                }
                l[i * n + j] = s / d;
            }
        }
        Ok(())
    }
}
