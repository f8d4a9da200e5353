//! Reading a model file's entries into a [`Model`]: names checked as they
//! are read, expressions parsed, attachments loaded (the bodies' entries are
//! read in `bodies/read.rs`).

use std::collections::HashMap;
use std::path::Path;

use toml::Spanned;

use super::file::{self, ExprText, ModelFile};
use super::{
    Attachment, Coordinate, Element, FORMAT, Field, Inertia, Info, Input, Model, ModelError,
    ModelErrorKind, Output, OutputTarget, Parameter, line_col, relabel, valid_name,
};
use crate::expr;

/// Checks names as the entries are read.
pub(super) struct Builder<'a> {
    pub(super) origin: &'a str,
    /// Where attached models come from.
    pub(super) resolve: &'a dyn super::attach::Resolve,
    pub(super) text: &'a str,
    /// Names usable in expressions, with the entry that defined them.
    pub(super) names: HashMap<String, String>,
}

impl Builder<'_> {
    /// `[subject]`, its numbers checked against their ranges.
    fn subject(
        &self,
        s: Option<&Spanned<file::SubjectEntry>>,
    ) -> Result<super::Subject, ModelError> {
        let Some(s) = s else {
            return Ok(super::Subject::default());
        };
        let s = s.get_ref();
        let check = |v: Option<&Spanned<f64>>,
                     what: &'static str,
                     key: &str,
                     unit: &'static str,
                     (lo, hi): (f64, f64)| {
            match v {
                Some(x) if !(lo..=hi).contains(x.get_ref()) => Err(self.at(
                    x.span().start,
                    Some(format!("subject.{key}")),
                    ModelErrorKind::BadSubject {
                        what,
                        value: *x.get_ref(),
                        unit,
                        lo,
                        hi,
                    },
                )),
                v => Ok(v.map(|x| *x.get_ref())),
            }
        };
        Ok(super::Subject {
            body_mass_kg: check(
                s.body_mass.as_ref(),
                "body mass",
                "body_mass",
                "kg",
                super::BODY_MASS_RANGE_KG,
            )?,
            stature_m: check(
                s.stature.as_ref(),
                "stature",
                "stature",
                "m",
                super::STATURE_RANGE_M,
            )?,
            sex: s.sex.clone(),
            source: s.source.clone(),
        })
    }

    pub(super) fn at(
        &self,
        offset: usize,
        entry: Option<String>,
        kind: ModelErrorKind,
    ) -> ModelError {
        ModelError {
            origin: self.origin.to_string(),
            position: Some(line_col(self.text, offset)),
            entry,
            kind,
        }
    }

    /// Where a name starts: a quoted name's span starts at its quote.
    pub(super) fn name_offset(&self, name: &Spanned<String>) -> usize {
        let start = name.span().start;
        start
            + usize::from(matches!(
                self.text.as_bytes().get(start),
                Some(b'"' | b'\'')
            ))
    }

    /// Registers a name usable in expressions; `entry` describes where it is defined.
    pub(super) fn define(
        &self,
        seen: &mut HashMap<String, String>,
        name: &Spanned<String>,
        entry: &str,
    ) -> Result<String, ModelError> {
        self.define_label(seen, name, entry, true)
    }

    /// Registers a name; labels of entries and outputs need not be identifiers.
    pub(super) fn define_label(
        &self,
        seen: &mut HashMap<String, String>,
        name: &Spanned<String>,
        entry: &str,
        identifier: bool,
    ) -> Result<String, ModelError> {
        let n = name.get_ref();
        let start = self.name_offset(name);
        let ok = if identifier {
            valid_name(n)
        } else {
            !n.trim().is_empty() && n.trim() == n
        };
        if !ok {
            return Err(self.at(
                start,
                Some(entry.to_string()),
                ModelErrorKind::InvalidName(n.clone()),
            ));
        }
        if let Some(first) = seen.get(n) {
            return Err(self.at(
                start,
                Some(entry.to_string()),
                ModelErrorKind::Duplicate {
                    name: n.clone(),
                    first: first.clone(),
                },
            ));
        }
        seen.insert(n.clone(), entry.to_string());
        Ok(n.clone())
    }

    pub(super) fn field(
        &self,
        value: &Spanned<ExprText>,
        entry: String,
    ) -> Result<Field, ModelError> {
        let base = value.span().start + usize::from(value.get_ref().quoted);
        let text = value.get_ref().text.clone();
        if value.get_ref().non_finite {
            let kind = ModelErrorKind::Expr(expr::ExprError::NotFinite {
                term: text,
                offset: 0,
            });
            return Err(self.at(base, Some(entry), kind));
        }
        let expr = expr::parse(&text).map_err(|e| {
            self.at(
                base + e.offset(),
                Some(entry.clone()),
                ModelErrorKind::Expr(e),
            )
        })?;
        Ok(Field {
            text,
            expr,
            entry,
            base,
        })
    }

    pub(super) fn build(
        mut self,
        f: ModelFile,
        chain: &mut Vec<String>,
    ) -> Result<Model, ModelError> {
        if f.format.get_ref() != FORMAT {
            return Err(self.at(
                f.format.span().start,
                Some("format".into()),
                ModelErrorKind::Format(f.format.get_ref().clone()),
            ));
        }
        if f.coordinates.is_empty() && f.attach.is_empty() && f.bodies.is_empty() {
            return Err(ModelError::new(self.origin, ModelErrorKind::NoCoordinates));
        }
        let mut names = std::mem::take(&mut self.names);
        let mut coordinates = Vec::new();
        let mut coordinate_offsets = Vec::new();
        let mut defined = Vec::new();
        for (i, c) in f.coordinates.iter().enumerate() {
            let c = c.get_ref();
            let entry = format!("coordinates[{}]", i + 1);
            let name = self
                .define(&mut names, &c.name, &format!("coordinate {}", i + 1))
                .map_err(|e| relabel(e, &entry))?;
            let unit = c.unit.clone().unwrap_or_else(|| "m".into());
            if let Some(motion) = &c.motion {
                defined.push((i, self.field(motion, format!("{entry}.motion"))?));
            }
            coordinate_offsets.push(self.name_offset(&c.name));
            coordinates.push(Coordinate {
                name,
                unit,
                description: c.description.clone().unwrap_or_default(),
            });
        }
        let mut inputs = Vec::new();
        let mut input_names = HashMap::new();
        for (i, spanned) in f.inputs.iter().enumerate() {
            let u = spanned.get_ref();
            let entry = format!("inputs[{}]", i + 1);
            // Either may stand for the other; one of them is needed.
            let Some(name_src) = u.name.clone().or_else(|| u.symbol.clone()) else {
                return Err(self.at(spanned.span().start, Some(entry), ModelErrorKind::Unnamed));
            };
            let name = self
                .define(&mut input_names, &name_src, &format!("input {}", i + 1))
                .map_err(|e| relabel(e, &entry))?;
            let symbol_src = u.symbol.clone().unwrap_or(name_src);
            let symbol = self
                .define(
                    &mut names,
                    &symbol_src,
                    &format!("the symbol of input `{name}`"),
                )
                .map_err(|e| relabel(e, &entry))?;
            let unit = u.unit.clone().unwrap_or_else(|| "m".into());
            inputs.push(Input {
                name,
                symbol,
                unit,
                description: u.description.clone().unwrap_or_default(),
            });
        }
        let body_part = if f.bodies.is_empty() && f.joints.is_empty() && f.gravity.is_none() {
            if let Some((i, _)) = defined.first() {
                let c = &f.coordinates[*i];
                return Err(self.at(
                    c.span().start,
                    Some(format!("coordinates[{}]", i + 1)),
                    ModelErrorKind::CoordinateCount {
                        dof: 0,
                        given: defined.len(),
                    },
                ));
            }
            None
        } else {
            let mut part = self.bodies(&f, &mut names, &inputs)?;
            part.defined = std::mem::take(&mut defined);
            Some(part)
        };
        let mut parameters = Vec::new();
        for (name, value, info) in &f.parameters.0 {
            let entry = format!("parameters.{}", name.get_ref());
            let name = self.define(&mut names, name, &entry)?;
            let value = self.field(value, entry)?;
            parameters.push(Parameter {
                name,
                value,
                info: info.clone(),
            });
        }
        let label = |kind: &str, i: usize, name: &Option<Spanned<String>>| match name {
            Some(n) => format!("{kind}[{}] `{}`", i + 1, n.get_ref()),
            None => format!("{kind}[{}]", i + 1),
        };
        let mut entry_names = HashMap::new();
        let mut inertias = Vec::new();
        for (i, m) in f.inertias.iter().enumerate() {
            let m = m.get_ref();
            let l = label("inertias", i, &m.name);
            let name = match &m.name {
                Some(n) => Some(self.define_label(&mut entry_names, n, &l, false)?),
                None => None,
            };
            inertias.push(Inertia {
                name,
                value: self.field(&m.value, format!("{l}.value"))?,
                motion: self.field(&m.motion, format!("{l}.motion"))?,
            });
        }
        let mut elements = Vec::new();
        for (i, e) in f.elements.iter().enumerate() {
            let e = e.get_ref();
            let l = label("elements", i, &e.name);
            let name = match &e.name {
                Some(n) => Some(self.define_label(&mut entry_names, n, &l, false)?),
                None => None,
            };
            let opt = |v: &Option<Spanned<ExprText>>, key: &str| {
                v.as_ref()
                    .map(|v| self.field(v, format!("{l}.{key}")))
                    .transpose()
            };
            elements.push(Element {
                name,
                stiffness: opt(&e.stiffness, "stiffness")?,
                damping: opt(&e.damping, "damping")?,
                stretch: self.field(&e.stretch, format!("{l}.stretch"))?,
            });
        }
        let nonlinear = self.nonlinear(&f.nonlinear, &mut entry_names)?;
        let mut output_names = HashMap::new();
        let mut outputs = Vec::new();
        for (i, spanned) in f.outputs.iter().enumerate() {
            let o = spanned.get_ref();
            // An unnamed output is called after its place in the list.
            let name_src = o
                .name
                .clone()
                .unwrap_or_else(|| Spanned::new(spanned.span(), format!("output{}", i + 1)));
            let l = format!("outputs[{}] `{}`", i + 1, name_src.get_ref());
            let name = self.define_label(&mut output_names, &name_src, &l, false)?;
            let target = match (&o.motion, &o.body) {
                (Some(motion), None) if o.at.is_none() && o.direction.is_none() => {
                    OutputTarget::Motion(self.field(motion, format!("{l}.motion"))?)
                }
                (None, Some(body)) => self.point_output(body, o, &l, &body_part)?,
                _ => {
                    return Err(self.at(
                        spanned.span().start,
                        Some(l),
                        ModelErrorKind::OutputTarget,
                    ));
                }
            };
            outputs.push(Output {
                name,
                unit: o.unit.clone(),
                description: o.description.clone().unwrap_or_default(),
                target,
            });
        }
        let subject = self.subject(f.subject.as_ref())?;
        let info = Info {
            subject,
            name: f.model.name.unwrap_or_default(),
            title: f.model.title.unwrap_or_default(),
            source: f.model.source.unwrap_or_default(),
            description: f.model.description.unwrap_or_default(),
            notes: f.model.notes.unwrap_or_default(),
        };
        let model = Model {
            origin: self.origin.to_string(),
            info,
            coordinates,
            inputs,
            inertias,
            elements,
            nonlinear,
            outputs,
            parameters,
            attachments: Vec::new(),
            all_coordinates: Vec::new(),
            all_symbols: Vec::new(),
            text: self.text.to_string(),
            coordinate_offsets,
            body_coordinate_names: body_part
                .as_ref()
                .map(|p| p.bodies.coordinate_names())
                .unwrap_or_default(),
            body_part,
        };
        let mut model = model;
        model.add_body_coordinates()?;
        model.attachments = self.attachments(
            &f.attach,
            &names,
            &input_names,
            &output_names,
            chain,
            model.coordinates.len(),
        )?;
        let mut nonlinear = model.nonlinear.len();
        for (a, entry) in model.attachments.iter().zip(&f.attach) {
            nonlinear += a.model.nonlinear_count();
            if nonlinear > crate::nonlinear::MAX_NONLINEAR {
                return Err(self.at(
                    entry.get_ref().model.span().start,
                    Some(format!("attach `{}`.model", a.prefix)),
                    ModelErrorKind::TooManyNonlinear {
                        count: nonlinear,
                        limit: crate::nonlinear::MAX_NONLINEAR,
                    },
                ));
            }
        }
        model.index_composite();
        if model.all_coordinates.is_empty() {
            return Err(ModelError::new(self.origin, ModelErrorKind::NothingMoves));
        }
        model.check_names()?;
        Ok(model)
    }
}

impl Builder<'_> {
    /// Loads every `[[attach]]` entry, checking its names against the host's.
    pub(super) fn attachments(
        &self,
        entries: &[Spanned<file::AttachEntry>],
        host_names: &HashMap<String, String>,
        host_inputs: &HashMap<String, String>,
        host_outputs: &HashMap<String, String>,
        chain: &mut Vec<String>,
        own_coordinates: usize,
    ) -> Result<Vec<Attachment>, ModelError> {
        let mut out = Vec::new();
        let mut count = own_coordinates;
        let mut taken: HashMap<String, String> = host_names.clone();
        let mut inputs_taken = host_inputs.clone();
        let mut outputs_taken = host_outputs.clone();
        // A model attached many times (a hundred occupants) is read once.
        let mut loaded: HashMap<String, Model> = HashMap::new();
        for (i, e) in entries.iter().enumerate() {
            let e = e.get_ref();
            let label = format!("attach[{}] `{}`", i + 1, e.prefix.get_ref());
            let prefix = self.define(&mut HashMap::new(), &e.prefix, &label)?;
            let spec = e.model.get_ref();
            let sub = match loaded.get(spec) {
                Some(model) => model.clone(),
                None => {
                    let model = self.load_attached(spec, e.model.span().start, &label, chain)?;
                    loaded.insert(spec.clone(), model.clone());
                    model
                }
            };
            count += sub.all_coordinates.len();
            if count > super::attach::MAX_COORDINATES {
                return Err(self.at(
                    e.model.span().start,
                    Some(format!("{label}.model")),
                    ModelErrorKind::TooManyCoordinates {
                        count,
                        limit: super::attach::MAX_COORDINATES,
                    },
                ));
            }
            // Its names, prefixed, must be new to the host.
            let clash = |set: &mut HashMap<String, String>, name: String, what: &str| {
                if let Some(first) = set.get(&name) {
                    return Err(self.at(
                        self.name_offset(&e.prefix),
                        Some(label.clone()),
                        ModelErrorKind::Duplicate {
                            name,
                            first: first.clone(),
                        },
                    ));
                }
                set.insert(name, format!("{what} of {label}"));
                Ok(())
            };
            for c in &sub.coordinates {
                clash(&mut taken, format!("{prefix}.{}", c.name), "a coordinate")?;
            }
            let mut mapped = Vec::new();
            for (name, expr) in &e.inputs.0 {
                let entry = format!("{label}.inputs.{}", name.get_ref());
                let Some(j) = sub.inputs.iter().position(|u| &u.name == name.get_ref()) else {
                    return Err(self.at(
                        self.name_offset(name),
                        Some(entry),
                        ModelErrorKind::UnknownAttachedInput {
                            name: name.get_ref().clone(),
                            available: sub.inputs.iter().map(|u| u.name.clone()).collect(),
                        },
                    ));
                };
                if mapped.iter().any(|(k, _)| *k == j) {
                    return Err(self.at(
                        self.name_offset(name),
                        Some(entry),
                        ModelErrorKind::Duplicate {
                            name: name.get_ref().clone(),
                            first: "an earlier mapping".into(),
                        },
                    ));
                }
                mapped.push((j, self.field(expr, entry)?));
            }
            let mut parameters = Vec::new();
            for (name, expr) in &e.parameters.0 {
                let entry = format!("{label}.parameters.{}", name.get_ref());
                let Some(j) = sub
                    .parameters
                    .iter()
                    .position(|p| &p.name == name.get_ref())
                else {
                    return Err(self.at(
                        self.name_offset(name),
                        Some(entry),
                        ModelErrorKind::UnknownAttachedParameter {
                            name: name.get_ref().clone(),
                            available: sub.parameters.iter().map(|p| p.name.clone()).collect(),
                        },
                    ));
                };
                parameters.push((j, self.field(expr, entry)?));
            }
            for (j, u) in sub.inputs.iter().enumerate() {
                if !mapped.iter().any(|(k, _)| *k == j) {
                    clash(
                        &mut taken,
                        format!("{prefix}.{}", u.symbol),
                        "an input symbol",
                    )?;
                    clash(
                        &mut inputs_taken,
                        format!("{prefix}.{}", u.name),
                        "an input",
                    )?;
                }
            }
            for o in &sub.outputs {
                clash(
                    &mut outputs_taken,
                    format!("{prefix}.{}", o.name),
                    "an output",
                )?;
            }
            out.push(Attachment {
                prefix,
                model: Box::new(sub),
                mapped,
                parameters,
                scale: 1.0,
            });
        }
        Ok(out)
    }

    /// A preset, or a file relative to the host file's folder.
    pub(super) fn load_attached(
        &self,
        spec: &str,
        offset: usize,
        label: &str,
        chain: &mut Vec<String>,
    ) -> Result<Model, ModelError> {
        let here = |kind| self.at(offset, Some(format!("{label}.model")), kind);
        if chain.len() > super::attach::MAX_ATTACH_DEPTH {
            return Err(here(ModelErrorKind::AttachTooDeep(
                super::attach::MAX_ATTACH_DEPTH,
            )));
        }
        let super::attach::Resolved { text, origin } = self
            .resolve
            .resolve(spec, self.origin)
            .map_err(|e| match e {
                super::attach::ReadError::NotFound(_) => {
                    here(ModelErrorKind::UnknownModel(spec.to_string()))
                }
                e => here(ModelErrorKind::AttachRefused(e)),
            })?;
        let me = Path::new(self.origin)
            .canonicalize()
            .map_or_else(|_| self.origin.to_string(), |p| p.display().to_string());
        if chain.is_empty() {
            chain.push(me.clone());
        }
        if chain.contains(&origin) {
            let mut cycle = chain.clone();
            cycle.push(origin);
            return Err(self.at(
                offset,
                Some(format!("{label}.model")),
                ModelErrorKind::AttachCycle(cycle),
            ));
        }
        chain.push(origin.clone());
        let sub = Model::from_toml_in(&text, &origin, chain, self.resolve).map_err(|e| {
            let mut outer = self.at(
                offset,
                Some(format!("{label}.model")),
                ModelErrorKind::Attached(Box::new(e)),
            );
            outer.position = outer.position.or(None);
            outer
        });
        chain.pop();
        sub
    }
}
