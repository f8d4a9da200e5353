//! `models`, `check` and `show`.

use std::path::Path;

use anyhow::Result;
use bodyvib_core::modal::{DampedMode, ModeKind};
use bodyvib_core::presets::PRESETS;

use super::load;
use crate::args::ShowFormat;
use crate::output::emit;
use crate::table::{Table, num, short};

pub fn models() -> Result<()> {
    let mut t = Table::new(vec!["name".into(), "title".into(), "source".into()], 3);
    for p in PRESETS {
        let m = p.model()?;
        t.push(vec![
            p.name.into(),
            m.info.title.clone(),
            m.info.source.clone(),
        ]);
    }
    let mut r = Table::new(
        [
            "reference (fit --target)",
            "what it is",
            "range",
            "conditions",
            "source",
        ]
        .map(String::from)
        .to_vec(),
        5,
    );
    for c in bodyvib_core::reference::REFERENCES {
        r.push(vec![
            c.name.into(),
            c.title.into(),
            format!("{}-{} Hz", c.range_hz.0, c.range_hz.1),
            c.conditions.into(),
            c.source.into(),
        ]);
    }
    emit(None, &format!("{}\n{}", t.render(), r.render()))
}

/// The largest model whose damped poles `check` computes (a 400-state
/// decomposition, 0.12–0.16 s in BENCHMARKS.md's "Large models").
const CHECK_POLES_UP_TO: usize = 200;

pub fn check(spec: &str) -> Result<()> {
    let (model, full) = load(spec)?;
    // The modes of a model with nonlinear elements are its linear part's.
    let sys = full.linear_part();
    let modes = super::undamped(spec, &sys)?;
    // The poles cost a 2n non-symmetric eigen-problem (seconds at n = 1000);
    // a large model's check says what definiteness proves of them instead.
    let damped = if sys.n() <= CHECK_POLES_UP_TO {
        Some(super::damped(spec, &sys)?)
    } else {
        None
    };
    let mut counts = vec![
        (sys.n(), "coordinate"),
        (sys.m(), "input"),
        (sys.outputs.len(), "output"),
        (model.parameters.len(), "parameter"),
        (model.inertias.len(), "inertia"),
        (model.elements.len(), "element"),
    ];
    if !full.nonlinear.is_empty() {
        counts.push((full.nonlinear.len(), "nonlinear element"));
    }
    let (bodies, joints) = model.body_counts();
    if bodies > 0 {
        counts.extend([(bodies, "body"), (joints, "joint")]);
    }
    let counts: Vec<String> = counts
        .into_iter()
        .map(|(n, what)| match (what, n) {
            (_, 1) => format!("1 {what}"),
            ("body", _) => format!("{n} bodies"),
            _ => format!("{n} {what}s"),
        })
        .collect();
    let mut out = format!("{spec}: ok: {}\n", counts.join(", "));
    for e in &full.nonlinear {
        out.push_str(&format!("  nonlinear: {}\n", describe_law(&e.name, &e.law)));
    }
    if !full.nonlinear.is_empty() {
        out.push_str(
            "  note: the modes below are the linear part's (stops open, no friction); the nonlinear elements act in simulate\n",
        );
    }
    for (u, m) in sys.inputs.iter().zip(&modes.static_mass) {
        match m {
            Some(m) => out.push_str(&format!(
                "  input {}: carries {} {} at low frequency\n",
                u.name,
                num(*m, 4),
                match u.motion() {
                    Some(bodyvib_core::units::Motion::Rotation) => "kg·m²",
                    _ => "kg",
                }
            )),
            None => out.push_str(&format!(
                "  input {}: restrained or drives a free mode (no static mass)\n",
                u.name
            )),
        }
    }
    let unused = model.unused_parameters();
    if !unused.is_empty() {
        out.push_str(&format!(
            "  note: parameters not used by any entry: {}\n",
            unused.join(", ")
        ));
    }
    if let Some(w) = implausible(&modes) {
        out.push_str(&format!("  warning: {w}\n"));
    }
    let count = |k: ModeKind| modes.modes.iter().filter(|m| m.kind == k).count();
    if count(ModeKind::RigidBody) > 0 {
        out.push_str(&format!(
            "  note: {} rigid-body (zero-frequency) mode(s)\n",
            count(ModeKind::RigidBody)
        ));
    }
    if count(ModeKind::Unstable) > 0 {
        out.push_str(&format!(
            "  warning: {} statically unstable mode(s)\n",
            count(ModeKind::Unstable)
        ));
    }
    match damped {
        Some(damped) => {
            let count = |f: fn(&DampedMode) -> bool| damped.modes.iter().filter(|m| f(m)).count();
            let under = count(|m| matches!(m, DampedMode::Underdamped { .. }));
            let over = count(|m| matches!(m, DampedMode::Overdamped { .. }));
            out.push_str(&format!(
                "  {} undamped modes; damped: {under} underdamped pair(s), {over} real pole(s)\n",
                modes.modes.len()
            ));
        }
        None => {
            let p = super::in_model(spec, bodyvib_core::modal::passivity(&sys, &modes))?;
            let verdict = if p.stable {
                "M > 0, C ≥ 0 and K ≥ 0 (to rounding), so no pole has a positive real part"
                    .to_string()
            } else if p.unstable_stiffness {
                "K is not positive semi-definite (see the unstable modes)".to_string()
            } else {
                format!(
                    "C is not positive semi-definite (its least eigenvalue is {} of its largest), so a pole may grow",
                    num(p.damping_min_ratio.unwrap_or(f64::NAN), 3)
                )
            };
            out.push_str(&format!(
                "  {} undamped modes; damped: poles not computed above {CHECK_POLES_UP_TO} coordinates (`bodyvib modes` computes them); {verdict}\n",
                modes.modes.len()
            ));
        }
    }
    emit(None, &out)
}

/// One line on a nonlinear element (SI units of its stretch).
fn describe_law(name: &str, law: &bodyvib_core::nonlinear::Law) -> String {
    use bodyvib_core::nonlinear::Law;
    let limit = |x: Option<f64>| x.map_or("none".to_string(), |v| num(v, 4));
    match law {
        Law::EndStop {
            lower,
            upper,
            stiffness,
            damping,
        } => format!(
            "end-stop `{name}`: stops at {} and {} of its stretch, contact stiffness {}, damping {}",
            limit(*lower),
            limit(*upper),
            num(*stiffness, 4),
            num(*damping, 4)
        ),
        Law::Friction { force, smoothing } => match smoothing {
            None => format!("friction `{name}`: {} (stick-slip)", num(*force, 4)),
            Some(v) => format!(
                "friction `{name}`: {} (smooth, tanh of rate / {})",
                num(*force, 4),
                num(*v, 4)
            ),
        },
        Law::Damper { velocities, .. } => format!(
            "damper `{name}`: force tabled at {} velocities from {} to {}",
            velocities.len(),
            num(velocities.first().copied().unwrap_or(0.0), 4),
            num(velocities.last().copied().unwrap_or(0.0), 4)
        ),
    }
}

/// Natural frequencies of seated people, seats and vehicles lie between
/// about 0.1 Hz (a soft suspension's heave, the paper model's slowest
/// pitch, 0.43 Hz) and some 100 Hz (local modes of the head and spine);
/// a mode far outside usually means a unit entered wrong (N/m for kN/m,
/// g for kg).
const PLAUSIBLE_HZ: (f64, f64) = (0.1, 200.0);

/// A warning when an elastic mode lies outside [`PLAUSIBLE_HZ`].
fn implausible(modes: &bodyvib_core::modal::Modes) -> Option<String> {
    let (lo, hi) = PLAUSIBLE_HZ;
    let outside: Vec<String> = (modes.modes.iter().enumerate())
        .filter(|(_, m)| m.kind == ModeKind::Elastic && !(lo..=hi).contains(&m.frequency_hz))
        .map(|(i, m)| format!("mode {} at {} Hz", i + 1, num(m.frequency_hz, 4)))
        .collect();
    (!outside.is_empty()).then(|| {
        format!(
            "{} outside {lo} to {hi} Hz, where people, seats and vehicles have theirs: is a value in the wrong unit (N/m for kN/m, g for kg)?",
            outside.join(", ")
        )
    })
}

pub fn show(spec: &str, format: ShowFormat, output: Option<&Path>) -> Result<()> {
    let (model, sys) = load(spec)?;
    let values = model.parameter_values()?;
    let names: Vec<&str> = sys.coordinates.iter().map(|c| c.name.as_str()).collect();
    let text = match format {
        ShowFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&model.describe(&sys)?)?
        ),
        ShowFormat::Table => {
            let mut out = if model.info.title.is_empty() {
                format!("{}\n", sys.name)
            } else {
                format!("{}: {}\n", sys.name, model.info.title)
            };
            if !model.info.source.is_empty() {
                out.push_str(&format!("source: {}\n", model.info.source));
            }
            out.push_str("\nparameters (SI)\n");
            let mut t = Table::new(vec!["name".into(), "value".into(), "definition".into()], 1);
            for (p, v) in model.parameters.iter().zip(values.values()) {
                let def = if p.value.text.parse::<f64>().is_ok() {
                    String::new()
                } else {
                    p.value.text.clone()
                };
                t.push(vec![p.name.clone(), short(*v, 6), def]);
            }
            out.push_str(&t.render());
            let units = |kind: &str| match kind {
                "mass" => "kg, kg·m, kg·m²",
                "damping" => "N·s/m, N·s, N·m·s/rad",
                _ => "N/m, N, N·m/rad",
            };
            for (label, b) in [
                ("mass", &sys.mass),
                ("damping", &sys.damping),
                ("stiffness", &sys.stiffness),
            ] {
                out.push_str(&format!("\n{label} matrix ({})\n", units(label)));
                let mut header = vec![String::new()];
                header.extend(names.iter().map(|s| s.to_string()));
                let mut t = Table::new(header, 1);
                for (i, n) in names.iter().enumerate() {
                    let mut row = vec![n.to_string()];
                    row.extend((0..sys.n()).map(|j| short(b.qq[(i, j)], 5)));
                    t.push(row);
                }
                out.push_str(&t.render());
            }
            if sys.m() > 0 {
                out.push_str(
                    "\ninput terms (coordinate rows, input columns): stiffness; damping; mass\n",
                );
                let mut header = vec![String::new()];
                for u in &sys.inputs {
                    for k in ["K", "C", "M"] {
                        header.push(format!("{k}:{}", u.symbol));
                    }
                }
                let mut t = Table::new(header, 1);
                for (i, n) in names.iter().enumerate() {
                    let mut row = vec![n.to_string()];
                    for j in 0..sys.m() {
                        row.push(short(sys.stiffness.qu[(i, j)], 5));
                        row.push(short(sys.damping.qu[(i, j)], 5));
                        row.push(short(sys.mass.qu[(i, j)], 5));
                    }
                    t.push(row);
                }
                out.push_str(&t.render());
            }
            out
        }
    };
    emit(output, &text)
}
