//! The bodies linearised for a set of parameter values: the body
//! coordinates over the composite's variables, and their terms.

use std::collections::HashMap;
use std::sync::Arc;

use super::super::{Field, Model, ModelError, ModelErrorKind, ParameterValues};
use super::{BodyMap, BodyPart};
use crate::expr::Symbol;
use crate::multibody::gravity::{GravityError, geometric_stiffness};
use crate::multibody::linearise::{BodyNumbers, JointNumbers};
use crate::multibody::linearise::{Elimination, EliminationError, Layout, Numeric, eliminate};
use crate::multibody::{Dof, End};

impl Model {
    /// An evaluator of constant fields with the given parameter values (the
    /// symbol table built once, not per field).
    fn constants<'a>(
        &'a self,
        values: &ParameterValues,
    ) -> impl Fn(&Field) -> Result<f64, ModelError> + 'a {
        let table = self.symbols(values);
        move |field: &Field| {
            let lookup = |name: &str| table.get(name).cloned();
            field
                .expr
                .eval_constant(&field.text, &lookup)
                .map_err(|e| self.field_error(field, e.offset(), e.into()))
        }
    }

    /// The numbers of the bodies and joints.
    pub(in crate::model) fn body_numbers(
        &self,
        part: &BodyPart,
        values: &ParameterValues,
    ) -> Result<Numeric, ModelError> {
        let eval = self.constants(values);
        let positive = |f: &Field,
                        what: &'static str,
                        dofs: &'static str,
                        needed: bool|
         -> Result<f64, ModelError> {
            let v = eval(f)?;
            if (needed && v <= 0.0) || v < 0.0 || !v.is_finite() {
                return Err(self.field_error(
                    f,
                    0,
                    ModelErrorKind::NonPositive {
                        what,
                        value: v,
                        dofs,
                    },
                ));
            }
            Ok(v)
        };
        let mut bodies = Vec::new();
        for b in &part.bodies.bodies {
            let mass = positive(&b.mass, "mass", "x and z", !(b.locked[0] && b.locked[1]))?;
            let inertia = match &b.inertia {
                Some(f) => positive(f, "inertia", "rotation", !b.locked[2])?,
                None if b.locked[2] => 0.0,
                None => {
                    return Err(self.field_error(
                        &b.mass,
                        0,
                        ModelErrorKind::NonPositive {
                            what: "inertia",
                            value: 0.0,
                            dofs: "rotation",
                        },
                    ));
                }
            };
            bodies.push(BodyNumbers {
                mass,
                inertia,
                c: [eval(&b.at[0])?, eval(&b.at[1])?],
            });
        }
        let mut joints = Vec::new();
        for j in &part.bodies.joints {
            let angle = j
                .angle
                .as_ref()
                .map(&eval)
                .transpose()?
                .unwrap_or(0.0)
                .to_radians();
            let (s, c) = angle.sin_cos();
            let mut k = [0.0; 3];
            let mut d = [0.0; 3];
            for (i, sp) in j.springs.iter().enumerate() {
                for (slot, f, what) in [
                    (&mut k[i], &sp.stiffness, "stiffness"),
                    (&mut d[i], &sp.damping, "damping"),
                ] {
                    if let Some(f) = f {
                        let v = eval(f)?;
                        if v < 0.0 || !v.is_finite() {
                            return Err(self.field_error(
                                f,
                                0,
                                ModelErrorKind::Negative { what, value: v },
                            ));
                        }
                        *slot = v;
                    }
                }
            }
            joints.push(JointNumbers {
                p: [eval(&j.at[0])?, eval(&j.at[1])?],
                axes: [[c, s], [-s, c]],
                k,
                c: d,
            });
        }
        let gravity = part
            .bodies
            .gravity
            .as_ref()
            .map(&eval)
            .transpose()?
            .unwrap_or(0.0);
        Ok(Numeric {
            bodies,
            joints,
            gravity,
        })
    }

    fn elimination_error(&self, part: &BodyPart, e: EliminationError) -> ModelError {
        let joint_error = |j: usize, kind: ModelErrorKind| {
            let mut err = ModelError::new(&self.origin, kind);
            err.entry = Some(part.bodies.joints[j].entry.clone());
            err.position = Some(super::super::error::line_col(
                &self.text,
                part.bodies.joints[j].at[0].base,
            ));
            err
        };
        match e {
            EliminationError::Redundant(j, d) => {
                joint_error(j, ModelErrorKind::Redundant(Dof::ALL[d].key()))
            }
            EliminationError::Conflicting(j, d) => {
                joint_error(j, ModelErrorKind::Conflicting(Dof::ALL[d].key()))
            }
            EliminationError::Count { dof, given } => {
                ModelError::new(&self.origin, ModelErrorKind::CoordinateCount { dof, given })
            }
            EliminationError::Undetermined => {
                ModelError::new(&self.origin, ModelErrorKind::Undetermined)
            }
        }
    }

    /// Layout, numbers and elimination, with the rows of the coordinates defined by motions.
    pub(in crate::model) fn body_elimination(
        &self,
        part: &BodyPart,
        values: &ParameterValues,
    ) -> Result<(Layout, Numeric, Elimination), ModelError> {
        let layout = Layout::new(&part.bodies, self.inputs.len());
        let num = self.body_numbers(part, values)?;
        let rows = layout.constraints(&part.bodies, &num);
        let selection = if part.defined.is_empty() {
            None
        } else {
            // Each motion over the free coordinates: they are the only motions here.
            let mut table: HashMap<&str, Symbol> = self
                .symbols(values)
                .into_iter()
                .filter(|(_, s)| matches!(s, Symbol::Value(_)))
                .collect();
            let names = part.bodies.coordinate_names();
            for (i, n) in names.iter().enumerate() {
                table.insert(n.as_str(), Symbol::Variable(i));
            }
            let lookup = |name: &str| table.get(name).cloned();
            let mut sel = Vec::new();
            for (_, field) in &part.defined {
                let f = field
                    .expr
                    .eval_linear(&field.text, layout.nf(), &lookup)
                    .map_err(|e| self.field_error(field, e.offset(), e.into()))?;
                if f.constant != 0.0 {
                    return Err(self.field_error(
                        field,
                        0,
                        ModelErrorKind::ConstantTerm(f.constant),
                    ));
                }
                if f.coeffs.iter().all(|&c| c == 0.0) {
                    return Err(self.field_error(field, 0, ModelErrorKind::NoMotion));
                }
                sel.push(f.coeffs);
            }
            Some(sel)
        };
        let elim = eliminate(&layout, &rows, selection.as_deref())
            .map_err(|e| self.elimination_error(part, e))?;
        Ok((layout, num, elim))
    }

    /// The bodies linearised with `values`, over the composite's variables.
    pub(crate) fn body_map(&self, values: &ParameterValues) -> Result<Option<BodyMap>, ModelError> {
        let Some(part) = &self.body_part else {
            return Ok(None);
        };
        let (layout, num, elim) = self.body_elimination(part, values)?;
        let (n, m) = self.composite_size();
        let columns: Vec<usize> = if part.defined.is_empty() {
            part.automatic.iter().map(|&(c, _)| c).collect()
        } else {
            part.defined.iter().map(|&(c, _)| c).collect()
        };
        let forms = (0..layout.nf())
            .map(|f| {
                let mut w = vec![0.0; n + m];
                for (k, &c) in columns.iter().enumerate() {
                    w[c] = elim.t[(f, k)];
                }
                for j in 0..layout.m {
                    w[n + j] = elim.r[(f, j)];
                }
                w
            })
            .collect();
        Ok(Some(BodyMap {
            layout,
            num,
            elim,
            forms,
        }))
    }

    /// Symbols with the body coordinates as forms over the composite's variables.
    pub(crate) fn symbols_with<'a>(
        &'a self,
        values: &ParameterValues,
        map: Option<&BodyMap>,
    ) -> HashMap<&'a str, Symbol> {
        let mut table = self.symbols(values);
        if let (Some(part), Some(map)) = (&self.body_part, map) {
            let _ = part;
            for (name, form) in self.body_coordinate_names.iter().zip(&map.forms) {
                table.insert(name.as_str(), Symbol::Form(Arc::from(form.as_slice())));
            }
        }
        table
    }

    /// The geometric stiffness of gravity, as (free coordinate, N·m/rad).
    pub(crate) fn gravity_terms(&self, map: &BodyMap) -> Result<Vec<(usize, f64)>, ModelError> {
        let Some(part) = &self.body_part else {
            return Ok(Vec::new());
        };
        geometric_stiffness(&part.bodies, &map.layout, &map.num, &map.elim).map_err(|g| match g {
            GravityError::Unsupported(b) => {
                let mut e = ModelError::new(
                    &self.origin,
                    ModelErrorKind::GravityUnsupported(part.bodies.bodies[b].name.clone()),
                );
                e.entry = Some(part.bodies.bodies[b].entry.clone());
                e.position = Some(super::super::error::line_col(&self.text, part.offsets[b]));
                e
            }
            GravityError::NoConvergence => {
                ModelError::new(&self.origin, ModelErrorKind::GravityNoConvergence)
            }
        })
    }
}

impl Model {
    /// Adds the bodies' inertias, the joints' springs and dampers and the
    /// geometric stiffness of gravity to [mass, damping, stiffness].
    pub(crate) fn add_bodies<B: crate::terms::Terms>(
        &self,
        map: &BodyMap,
        _values: &ParameterValues,
        blocks: [&mut B; 3],
    ) -> Result<(), ModelError> {
        let Some(part) = &self.body_part else {
            return Ok(());
        };
        let [mass, damping, stiffness] = blocks;
        let n = self.composite_size().0;
        for (f, &(b, d)) in map.layout.free.iter().enumerate() {
            let body = &map.num.bodies[b];
            let v = if d == Dof::Rotation {
                body.inertia
            } else {
                body.mass
            };
            mass.add_square(v, &map.forms[f]);
        }
        for j in 0..part.bodies.joints.len() {
            let rows = map.layout.joint_rows(&part.bodies, &map.num, j);
            let jn = &map.num.joints[j];
            for (d, row) in rows.iter().enumerate() {
                if jn.k[d] == 0.0 && jn.c[d] == 0.0 {
                    continue;
                }
                let w = map.compose(&row.q, &row.u, n);
                if jn.k[d] != 0.0 {
                    stiffness.add_square(jn.k[d], &w);
                }
                if jn.c[d] != 0.0 {
                    damping.add_square(jn.c[d], &w);
                }
            }
        }
        for (f, k) in self.gravity_terms(map)? {
            stiffness.add_square(k, &map.forms[f]);
        }
        Ok(())
    }

    /// The motion of a body point (or its rotation) over the composite's variables.
    pub(crate) fn point_form(
        &self,
        map: &BodyMap,
        values: &ParameterValues,
        body: usize,
        at: Option<&[Field; 2]>,
        direction: Dof,
    ) -> Result<Vec<f64>, ModelError> {
        let Some(part) = &self.body_part else {
            return Ok(Vec::new());
        };
        let end = End::Body(body);
        let row = match direction {
            Dof::Rotation => map.layout.rotation(end),
            d => {
                let p = match at {
                    Some([x, z]) => {
                        let eval = self.constants(values);
                        [eval(x)?, eval(z)?]
                    }
                    None => map.num.bodies[body].c,
                };
                let e = if d == Dof::X { [1.0, 0.0] } else { [0.0, 1.0] };
                map.layout.point(&part.bodies, &map.num, end, p, e)
            }
        };
        Ok(map.compose(&row.q, &row.u, self.composite_size().0))
    }
}
