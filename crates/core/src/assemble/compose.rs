//! Composition: attached models enter the host's energies exactly.
//!
//! An attached model's variables (its coordinates q_s and inputs u_s) are a
//! linear function of the composite's: its coordinates are new composite
//! coordinates, each mapped input is a host motion, each unmapped input a
//! new composite input. With that map J, each of its quadratic energies
//! ½ wᵀ𝕄 w becomes ½ w_cᵀ (Jᵀ𝕄J) w_c: the occupant loads the seat and the
//! seat drives the occupant, with nothing approximated.

use crate::model::{Attachment, Model, ModelError, ModelErrorKind, ParameterValues};
use crate::nonlinear::NonlinearElement;
use crate::system::{Coordinate, Input, OutputMap, System};
use crate::terms::Terms;

impl Model {
    /// The composite of `host` (this model's own system) and its attachments.
    pub(super) fn compose<B: Terms>(
        &self,
        host: System<B>,
        values: &ParameterValues,
    ) -> Result<System<B>, ModelError> {
        let mut subs = Vec::with_capacity(self.attachments.len());
        for a in &self.attachments {
            let set = self.attached_parameters(a, values)?;
            let sub_values = a
                .model
                .parameter_values_set(&[], &set)
                .map_err(|e| self.wrap(e))?;
            subs.push(
                a.model
                    .assemble_raw::<B>(&sub_values)
                    .map_err(|e| self.wrap(e))?,
            );
        }
        let mut coordinates = host.coordinates.clone();
        let mut inputs = host.inputs.clone();
        let mut coord_at = Vec::new();
        let mut input_at = Vec::new();
        for (a, s) in self.attachments.iter().zip(&subs) {
            coord_at.push(coordinates.len());
            coordinates.extend(s.coordinates.iter().map(|c| Coordinate {
                name: format!("{}.{}", a.prefix, c.name),
                ..c.clone()
            }));
            let mut at = Vec::new();
            for (j, u) in s.inputs.iter().enumerate() {
                if a.mapped.iter().any(|(k, _)| *k == j) {
                    at.push(None);
                } else {
                    at.push(Some(inputs.len()));
                    inputs.push(Input {
                        name: format!("{}.{}", a.prefix, u.name),
                        symbol: format!("{}.{}", a.prefix, u.symbol),
                        ..u.clone()
                    });
                }
            }
            input_at.push(at);
        }
        let (n, m) = (coordinates.len(), inputs.len());
        if (n, m) != self.composite_size() {
            return Err(ModelError::new(
                &self.origin,
                ModelErrorKind::Toml("internal: composite sizes disagree".into()),
            ));
        }
        // The host's own terms already span the composite's variables.
        let mut blocks = [
            host.mass.clone(),
            host.damping.clone(),
            host.stiffness.clone(),
        ];
        let width = n + m;
        let map = self.body_map(values)?;
        let table = self.symbols_with(values, map.as_ref());
        let lookup = |name: &str| table.get(name).cloned();
        let mut outputs: Vec<OutputMap> = host
            .outputs
            .iter()
            .map(|o| {
                let mut q = o.coordinate_gains.clone();
                q.resize(n, 0.0);
                let mut u = o.input_gains.clone();
                u.resize(m, 0.0);
                OutputMap {
                    coordinate_gains: q,
                    input_gains: u,
                    ..o.clone()
                }
            })
            .collect();
        let mut nonlinear: Vec<NonlinearElement> = host
            .nonlinear
            .iter()
            .map(|e| {
                let mut e = e.clone();
                e.coordinate_gains.resize(n, 0.0);
                e.input_gains.resize(m, 0.0);
                e
            })
            .collect();
        for (k, (a, s)) in self.attachments.iter().zip(&subs).enumerate() {
            let ns = s.n();
            // J, the attached model's variables from the composite's, by
            // rows of its non-zero entries: a unit row for each coordinate
            // and unmapped input, a host motion's form for a mapped one. So
            // an attachment costs its own size, not the composite's.
            let mut jmap: Vec<Vec<(usize, f64)>> =
                (0..ns).map(|i| vec![(coord_at[k] + i, 1.0)]).collect();
            for (j, at) in input_at[k].iter().enumerate() {
                match *at {
                    Some(c) => jmap.push(vec![(n + c, 1.0)]),
                    None => {
                        let field = &a
                            .mapped
                            .iter()
                            .find(|(x, _)| *x == j)
                            .map(|(_, f)| f)
                            .ok_or_else(|| {
                                ModelError::new(
                                    &self.origin,
                                    ModelErrorKind::Toml("internal: unmapped input".into()),
                                )
                            })?;
                        let form = field
                            .expr
                            .eval_linear(&field.text, n + m, &lookup)
                            .map_err(|e| self.field_error(field, e.offset(), e.into()))?;
                        if form.constant != 0.0 {
                            return Err(self.field_error(
                                field,
                                0,
                                ModelErrorKind::ConstantTerm(form.constant),
                            ));
                        }
                        // Variables are numbered as the composite's.
                        jmap.push(
                            form.coeffs
                                .iter()
                                .copied()
                                .enumerate()
                                .filter(|&(_, c)| c != 0.0)
                                .collect(),
                        );
                    }
                }
            }
            let mu = a.scale;
            for (b, sb) in blocks.iter_mut().zip([&s.mass, &s.damping, &s.stiffness]) {
                if sb.overflowed() {
                    b.set_overflowed();
                }
                // Jᵀ (μ𝕄) J, entry by entry of 𝕄.
                sb.for_each_entry(|r, c, v| {
                    let f = mu * v;
                    if f == 0.0 {
                        return;
                    }
                    for &(i, ji) in &jmap[r] {
                        for &(j, jj) in &jmap[c] {
                            // ji·jj first: (i, j) and (j, i) alike.
                            b.add(i, j, f * (ji * jj));
                        }
                    }
                });
            }
            // A gain row over the attached model's variables, mapped.
            let mapped = |q: &[f64], u: &[f64]| {
                let mut gc = vec![0.0; width];
                for (r, row) in jmap.iter().enumerate() {
                    let g = if r < ns { q[r] } else { u[r - ns] };
                    for &(v, c) in row {
                        gc[v] += g * c;
                    }
                }
                let input_gains = gc.split_off(n);
                (gc, input_gains)
            };
            for e in &s.nonlinear {
                let (coordinate_gains, input_gains) = mapped(&e.coordinate_gains, &e.input_gains);
                nonlinear.push(NonlinearElement {
                    name: format!("{}.{}", a.prefix, e.name),
                    law: e.law.scaled(mu),
                    coordinate_gains,
                    input_gains,
                });
            }
            for o in &s.outputs {
                let (coordinate_gains, input_gains) = mapped(&o.coordinate_gains, &o.input_gains);
                outputs.push(OutputMap {
                    name: format!("{}.{}", a.prefix, o.name),
                    unit: o.unit.clone(),
                    coordinate_gains,
                    input_gains,
                });
            }
        }
        // Exactly symmetric again after the products.
        for b in &mut blocks {
            b.symmetrise();
        }
        let [mass, damping, stiffness] = blocks;
        Ok(System {
            name: host.name,
            coordinates,
            inputs,
            outputs,
            mass,
            damping,
            stiffness,
            nonlinear,
        })
    }

    /// The values the host gives an attachment's parameters (constants in
    /// the host's parameters, so a host sweep reaches the attached model).
    fn attached_parameters(
        &self,
        a: &Attachment,
        values: &ParameterValues,
    ) -> Result<Vec<(usize, f64)>, ModelError> {
        if a.parameters.is_empty() {
            return Ok(Vec::new());
        }
        let table = self.symbols(values);
        let lookup = |name: &str| table.get(name).cloned();
        a.parameters
            .iter()
            .map(|(i, field)| {
                field
                    .expr
                    .eval_constant(&field.text, &lookup)
                    .map(|v| (*i, v))
                    .map_err(|e| self.field_error(field, e.offset(), e.into()))
            })
            .collect()
    }

    fn wrap(&self, e: ModelError) -> ModelError {
        ModelError::new(&self.origin, ModelErrorKind::Attached(Box::new(e)))
    }
}
