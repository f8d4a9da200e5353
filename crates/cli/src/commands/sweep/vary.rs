//! What a sweep varies: `--vary NAME=DIST` (a parameter, `all-stiffness`,
//! `all-damping`, a group's shared factor, or a person's `body_mass` and
//! `stature`), the columns its rows show them in, and `--correlation
//! FILE.csv`.

use anyhow::{Result, anyhow, bail};
use bodyvib_core::Model;
use bodyvib_core::scaling::{self, People, Quantity};
pub(crate) use bodyvib_core::sweep::Column;
use bodyvib_core::sweep::Vary;

/// What a sweep varies, and how its rows show it.
pub(crate) struct Varied {
    /// The variations, in the order of the specs.
    pub vary: Vec<Vary>,
    /// Each draw's name, as a correlation file's header gives it: the
    /// parameter's, `group:G`, `body_mass` or `stature`.
    pub labels: Vec<String>,
    /// The rows' columns of varied values.
    pub columns: Vec<Column>,
}

/// The part a person's draws scale: `given`, else `occupant` when the
/// model attaches one, else the whole model.
pub(crate) fn person_part<'a>(model: &Model, given: Option<&'a str>) -> Option<&'a str> {
    given.or_else(|| {
        (model.attachments.iter())
            .any(|a| a.prefix == "occupant")
            .then_some("occupant")
    })
}

/// Every `--vary` spec, in order, with the person the model (its part
/// `--part`, else its `occupant`) stands for from `reference` or its file
/// (a person's draws need it).
pub(crate) fn build(
    model: &mut Model,
    specs: &[String],
    reference: &crate::args::PersonArgs,
) -> Result<Varied> {
    let part = person_part(model, reference.part.as_deref());
    let from = reference.person();
    let mut out = Varied {
        vary: Vec::new(),
        labels: Vec::new(),
        columns: Vec::new(),
    };
    // A person's quantity, unless the model has a parameter of that name.
    let person_of = |model: &Model, name: &str| {
        Quantity::parse(name).filter(|_| !model.parameter_names().iter().any(|n| n == name))
    };
    let mut parsed = Vec::with_capacity(specs.len());
    for spec in specs {
        let Some((name, dist)) = spec.split_once('=') else {
            bail!(
                "--vary {spec}: expected NAME=DISTRIBUTION, e.g. k1z=0.8..1.2 or group:masses=lognormal(1,0.15)"
            );
        };
        let distribution = bodyvib_core::sweep::distribution::parse(dist)
            .map_err(|e| anyhow!("--vary {spec}: {e}"))?;
        parsed.push((
            spec,
            name.trim(),
            person_of(model, name.trim()),
            distribution,
        ));
    }
    // The person's scaling, planned once.
    let first_person = parsed.iter().find(|p| p.2.is_some());
    let scaling_error = |name: &str, e: scaling::ScaleError| {
        let hint = match e {
            scaling::ScaleError::NoStature { .. } => ", or give --from-stature M",
            scaling::ScaleError::NoStaticMass { .. } => ": give --from-mass KG",
            _ => "",
        };
        anyhow!("--vary {name}: {e}{hint}")
    };
    let people = match first_person {
        Some((_, name, _, _)) => {
            let stature = parsed.iter().any(|p| p.2 == Some(Quantity::Stature));
            Some(People::new(model, part, from, stature).map_err(|e| scaling_error(name, e))?)
        }
        None => None,
    };
    // Parameters varied outside a person's draws, to refuse repeats.
    let mut own: Vec<usize> = Vec::new();
    for (spec, name, person, distribution) in parsed {
        let draw = out.labels.len();
        if let (Some(quantity), Some(people)) = (person, &people) {
            let (v, column) = people
                .draw(quantity, distribution, draw, out.vary.len())
                .map_err(|e| scaling_error(spec, e))?;
            out.columns.push(column);
            out.vary.extend(v);
            out.labels.push(name.to_string());
            continue;
        }
        let members = parameters(model, spec, name)?;
        for (k, parameter) in members.iter().enumerate() {
            if own.contains(parameter) {
                bail!(
                    "--vary {spec}: parameter `{}` is varied twice",
                    model.parameters[*parameter].name
                );
            }
            own.push(*parameter);
            let shared = name.starts_with("group:");
            let draw = if shared { draw } else { out.labels.len() };
            if !shared || k == 0 {
                out.labels.push(if shared {
                    (*name).to_string()
                } else {
                    model.parameters[*parameter].name.clone()
                });
            }
            out.columns.push(Column::Parameter {
                vary: out.vary.len(),
            });
            out.vary.push(Vary {
                parameter: *parameter,
                distribution,
                draw,
                power: 1,
            });
        }
    }
    Ok(out)
}

/// The parameters `name` (of `spec`) varies: a group's members, or what
/// `fit --free` finds for the name.
fn parameters(model: &mut Model, spec: &str, name: &str) -> Result<Vec<usize>> {
    if let Some(group) = name.strip_prefix("group:") {
        let members: Vec<usize> = (model.parameters.iter().enumerate())
            .filter(|(_, p)| p.info.group.as_deref() == Some(group))
            .map(|(i, _)| i)
            .collect();
        if members.is_empty() {
            let mut groups: Vec<&str> = (model.parameters.iter())
                .filter_map(|p| p.info.group.as_deref())
                .collect();
            groups.dedup();
            bail!(
                "--vary {spec}: no parameter of the model is in group `{group}` ({})",
                if groups.is_empty() {
                    "its file names no groups: give a parameter `group = \"…\"`".to_string()
                } else {
                    format!("its groups: {}", groups.join(", "))
                }
            );
        }
        return Ok(members);
    }
    let (params, _, _) = crate::commands::factors::parse(model, "--vary", name, Some((1.0, 1.0)))
        .map_err(|e| {
        anyhow!(
            "{}",
            e.to_string()
                .replacen(&format!("--vary {name}"), &format!("--vary {spec}"), 1)
        )
    })?;
    Ok(params)
}

/// The largest correlation file (bytes): a 1000 × 1000 matrix fits.
const MAX_CORRELATION_BYTES: u64 = 16 << 20;

/// The correlation matrix in `path` over the draws `labels` (in their
/// order, whatever the file's).
pub(super) fn correlation(path: &std::path::Path, labels: &[String]) -> Result<Vec<f64>> {
    let name = path.display();
    let meta = std::fs::metadata(path).map_err(|e| anyhow!("{name}: cannot read: {e}"))?;
    if !meta.is_file() || meta.len() > MAX_CORRELATION_BYTES {
        bail!(
            "{name}: --correlation reads a regular file of at most {MAX_CORRELATION_BYTES} bytes"
        );
    }
    let text = std::fs::read_to_string(path).map_err(|e| anyhow!("{name}: cannot read: {e}"))?;
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let head: Vec<&str> = lines
        .next()
        .ok_or_else(|| anyhow!("{name}: empty: expected a header naming the varied factors"))?
        .split(',')
        .map(str::trim)
        .collect();
    let n = labels.len();
    if head.len() != n {
        bail!(
            "{name}: the header names {} factors; the sweep varies {n} ({})",
            head.len(),
            labels.join(", ")
        );
    }
    // Where each of the file's columns goes among the draws.
    let at: Vec<usize> = head
        .iter()
        .map(|h| {
            labels.iter().position(|l| l == h).ok_or_else(|| {
                anyhow!(
                    "{name}: `{h}` is not a varied factor (they are {})",
                    labels.join(", ")
                )
            })
        })
        .collect::<Result<_>>()?;
    let mut m = vec![f64::NAN; n * n];
    let mut rows = 0;
    for (r, line) in lines.enumerate() {
        if r >= n {
            bail!("{name}: line {}: more rows than the {n} factors", r + 2);
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != n {
            bail!(
                "{name}: line {}: {} numbers, expected {n}",
                r + 2,
                cells.len()
            );
        }
        for (c, cell) in cells.iter().enumerate() {
            let v: f64 = cell
                .parse()
                .map_err(|_| anyhow!("{name}: line {}: `{cell}` is not a number", r + 2))?;
            m[at[r] * n + at[c]] = v;
        }
        rows += 1;
    }
    if rows != n {
        bail!("{name}: {rows} rows, expected {n} (one per factor)");
    }
    Ok(m)
}
