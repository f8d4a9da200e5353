//! `scale`: a model of one person made a model of another
//! ([`bodyvib_core::scaling`]), written as a model file with the new
//! values in place and a `[subject]` that says whom it stands for.

use anyhow::{Context, Result, anyhow, bail};
use bodyvib_core::Model;
use bodyvib_core::model::rewrite::{Scaled as Value, with_subject, with_values};
use bodyvib_core::scaling::{Person, ScaleError, Scaled, Treatment, scale};
use serde_json::json;

use crate::args::{ScaleArgs, ShowFormat};
use crate::table::{Table, num};

pub fn run(args: &ScaleArgs) -> Result<()> {
    let (model, _) = super::load(&args.model)?;
    let body_mass = match (&args.person, args.mass) {
        (Some(p), _) => bodyvib_ride::seat_test::Person::parse(p)
            .map_err(|e| anyhow!("--person {p}: {e}"))?
            .mass_kg(),
        (None, Some(m)) => m,
        (None, None) => bail!("give --mass KG or --person light|heavy"),
    };
    let part = super::sweep::vary::person_part(&model, args.reference.part.as_deref());
    let to = Person {
        body_mass_kg: Some(body_mass),
        stature_m: args.stature,
    };
    let from = args.reference.person();
    let s = scale(&model, part, to, from).map_err(|e| {
        let hint = match e {
            ScaleError::NoStature { .. } => ", or give --from-stature M",
            ScaleError::NoStaticMass { .. } => ": give --from-mass KG",
            _ => "",
        };
        anyhow!("{}: {e}{hint}", args.model)
    })?;
    let text = file_text(&model, &s, part, args)?;
    let Some(path) = &args.output else {
        return crate::output::emit(None, &text);
    };
    crate::output::write_atomic(path, text.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))?;
    let report = match args.format {
        ShowFormat::Json => serde_json::to_string_pretty(&as_json(&s, part, args))? + "\n",
        ShowFormat::Table => table(&s, part, &args.model),
    };
    crate::output::emit(None, &report)
}

/// The scaled model's file: the values written in, the subject set (for a
/// whole model), a comment at the top; read back and checked to be the
/// scaled model.
fn file_text(model: &Model, s: &Scaled, part: Option<&str>, args: &ScaleArgs) -> Result<String> {
    let set: Vec<Value> = (s.parameters.iter())
        .filter(|p| p.treatment == Treatment::Scaled && p.factor != 1.0)
        .map(|p| Value {
            name: p.name.clone(),
            factor: p.factor,
            value: p.to,
        })
        .collect();
    let origin = args
        .output
        .as_ref()
        .map_or("the scaled model".to_string(), |p| p.display().to_string());
    let mut text = with_values(model.text(), &set, &comment(s, part, &args.model))
        .map_err(|e| anyhow!("{origin}: cannot write the scaled values: {e}"))?;
    if part.is_none() {
        let source = format!(
            "scaled by `bodyvib scale` from {} ({})",
            args.model,
            person(&s.from)
        );
        text = with_subject(&text, body_mass(&s.to), s.to.stature_m, &source)
            .map_err(|e| anyhow!("{origin}: cannot write [subject]: {e}"))?;
    }
    let reloaded = super::parse_model(&text, &origin)
        .map_err(|e| anyhow!("{origin}: the scaled file would not load: {e}"))?;
    super::same_model(&reloaded, &s.model, &vec![1.0; s.model.parameters.len()])
        .map_err(|e| anyhow!("{origin}: the scaled file would not be the scaled model: {e}"))?;
    Ok(text)
}

fn body_mass(p: &Person) -> f64 {
    p.body_mass_kg.unwrap_or(f64::NAN)
}

/// `68.6 kg, 1.75 m` (or `stature not stated`).
fn person(p: &Person) -> String {
    match p.stature_m {
        Some(h) => format!("{} kg, {} m", num(body_mass(p), 4), num(h, 4)),
        None => format!("{} kg, stature not stated", num(body_mass(p), 4)),
    }
}

/// Where the reference body mass came from, in words.
fn source(s: &Scaled) -> &'static str {
    match s.from_mass_source {
        "subject" => "its file's [subject]",
        "static" => "the mass it rests on its supports",
        _ => "as given",
    }
}

fn comment(s: &Scaled, part: Option<&str>, model: &str) -> String {
    let whom = part.map_or(String::new(), |p| format!("its part `{p}` "));
    [
        format!(
            "Scaled by bodyvib {} (`bodyvib scale`) from {model}: {whom}{} ({}) to {}.",
            env!("CARGO_PKG_VERSION"),
            person(&s.from),
            source(s),
            person(&s.to)
        ),
        format!(
            "Mass ratio {}, length ratio {}: masses × the mass ratio, lengths × the length ratio,",
            num(s.similitude.mass_ratio, 6),
            num(s.similitude.length_ratio, 6)
        ),
        "inertias and rotational stiffness and damping × mass × length²; translational".into(),
        "stiffness and damping × mass (an assumption: natural frequencies kept). See".into(),
        "docs/methods.md, \"Anthropometric scaling\".".into(),
    ]
    .join("\n")
}

fn treatment(t: Treatment) -> &'static str {
    match t {
        Treatment::Scaled => "scaled",
        Treatment::Follows => "follows its definition",
        Treatment::Dimensionless => "kept (dimensionless)",
        Treatment::Acceleration => "kept (an acceleration)",
    }
}

fn table(s: &Scaled, part: Option<&str>, model: &str) -> String {
    let whom = part.map_or(String::new(), |p| format!(" (part `{p}`)"));
    let mut out = format!(
        "{model}{whom}: {} ({}) → {}; mass ratio {}, length ratio {}\n\n",
        person(&s.from),
        source(s),
        person(&s.to),
        num(s.similitude.mass_ratio, 6),
        num(s.similitude.length_ratio, 6)
    );
    let mut t = Table::new(
        ["parameter", "unit", "dimension", "", "factor", "from", "to"]
            .map(String::from)
            .to_vec(),
        4,
    );
    for p in &s.parameters {
        t.push(vec![
            p.name.clone(),
            p.unit.clone(),
            p.dimension.clone(),
            treatment(p.treatment).into(),
            num(p.factor, 6),
            num(p.from, 6),
            num(p.to, 6),
        ]);
    }
    out.push_str(&t.render());
    out
}

fn as_json(s: &Scaled, part: Option<&str>, args: &ScaleArgs) -> serde_json::Value {
    json!({
        "model": args.model,
        "part": part,
        "output": args.output.as_ref().map(|p| p.display().to_string()),
        "from": {
            "body_mass_kg": s.from.body_mass_kg,
            "stature_m": s.from.stature_m,
            "body_mass_from": s.from_mass_source,
        },
        "to": { "body_mass_kg": s.to.body_mass_kg, "stature_m": s.to.stature_m },
        "mass_ratio": s.similitude.mass_ratio,
        "length_ratio": s.similitude.length_ratio,
        "parameters": s.parameters,
    })
}
