//! What `bodyvib.sweep` varies: a dict of parameter names (an attached
//! model's by prefix, `all-stiffness`, `all-damping`) or a person's
//! `body_mass` (kg) and `stature` (m), each to a pair of factors or a
//! distribution, read into the library's variations and columns as the
//! command line's `--vary` is.

use bodyvib_core::scaling::{People, Person, Quantity};
use bodyvib_core::sweep::{Column, Distribution, Vary};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::names::{named, pair};

/// The variations and the columns that show them.
pub struct Varied {
    pub vary: Vec<Vary>,
    pub columns: Vec<Column>,
}

/// Reads `vary` for `m` (which gains an attachment's lifted parameters),
/// a person's draws scaling `part` for the person of body mass and
/// stature `from` (kg, m; its file's `[subject]` where `None`).
pub fn read(
    m: &mut bodyvib_core::Model,
    vary: &Bound<'_, PyDict>,
    part: Option<&str>,
    (body_mass_kg, stature_m): (Option<f64>, Option<f64>),
) -> PyResult<Varied> {
    let from = Person {
        body_mass_kg,
        stature_m,
    };
    let mut specs: Vec<(String, Distribution, Option<Quantity>)> = Vec::new();
    for (k, v) in vary.iter() {
        let name: String = k
            .extract()
            .map_err(|_| errors::value("vary: the keys must be parameter names"))?;
        // A pair (lo, hi) is a uniform factor; a string any distribution
        // the command line takes (`"lognormal(1, 0.15)"`).
        let distribution = match (pair(&v), v.extract::<String>()) {
            (Some((lo, hi)), _) => Distribution::Uniform { lo, hi },
            (None, Ok(text)) => bodyvib_core::sweep::distribution::parse(&text)
                .map_err(|e| errors::value(format!("vary: {name}: {e}")))?,
            (None, Err(_)) => {
                return Err(errors::value(format!(
                    "vary: {name}: expected a pair of factors (lo, hi) or a distribution such as \"lognormal(1, 0.15)\""
                )));
            }
        };
        let person = Quantity::parse(&name).filter(|_| !m.parameter_names().contains(&name));
        specs.push((name, distribution, person));
    }
    let people = match specs.iter().find(|s| s.2.is_some()) {
        Some((name, _, _)) => {
            let stature = specs.iter().any(|s| s.2 == Some(Quantity::Stature));
            let part = part.or_else(|| {
                (m.attachments.iter())
                    .any(|a| a.prefix == "occupant")
                    .then_some("occupant")
            });
            Some(
                People::new(m, part, from, stature)
                    .map_err(|e| errors::value(format!("vary: {name}: {e}")))?,
            )
        }
        None => None,
    };
    let mut out = Varied {
        vary: Vec::new(),
        columns: Vec::new(),
    };
    let mut draw = 0;
    for (name, distribution, person) in specs {
        if let (Some(quantity), Some(people)) = (person, &people) {
            let (v, column) = people
                .draw(quantity, distribution, draw, out.vary.len())
                .map_err(|e| errors::value(format!("vary: {name}: {e}")))?;
            out.columns.push(column);
            out.vary.extend(v);
            draw += 1;
            continue;
        }
        for parameter in named(m, "vary", &name)? {
            if (out.columns.iter()).any(
                |c| matches!(c, Column::Parameter { vary } if out.vary[*vary].parameter == parameter),
            ) {
                return Err(errors::value(format!(
                    "vary: parameter `{}` is varied twice",
                    m.parameters[parameter].name
                )));
            }
            out.columns.push(Column::Parameter {
                vary: out.vary.len(),
            });
            out.vary.push(Vary {
                power: 1,
                parameter,
                distribution,
                draw,
            });
            draw += 1;
        }
    }
    Ok(out)
}
