//! Built-in reference curves named on the command line (`fit --target`,
//! `frf --reference`, `report --reference`): `NAME` or `NAME:OUTPUT`.

use anyhow::{Result, anyhow, bail};
use bodyvib_core::System;
use bodyvib_core::fit::Quantity;
use bodyvib_core::fit::report::{Target, system_errors};
use bodyvib_core::fit::target::{head_vertical, reference_curve};
use bodyvib_core::frf::Excitation;
use bodyvib_core::reference::{REFERENCES, reference};

use crate::table::num;

/// The reference `spec` names, compared with the model's output it names
/// or, without one, the model's one `head_vertical` (or
/// `PREFIX.head_vertical`); `None` when `spec` names no reference.
pub fn target(spec: &str, flag: &str, outputs: &[String]) -> Result<Option<Target>> {
    let (name, output) = spec.split_once(':').unwrap_or((spec, ""));
    let Some(r) = reference(name) else {
        return Ok(None);
    };
    let output = match output {
        "" => head_vertical(outputs).ok_or_else(|| {
            anyhow!(
                "{flag} {spec}: the model has no one output `head_vertical` (or `PREFIX.head_vertical`) to compare with; name it as `{name}:OUTPUT` (outputs: {})",
                outputs.join(", ")
            )
        })?,
        o if outputs.iter().any(|x| x == o) => o.to_string(),
        o => bail!(
            "{flag} {spec}: the model has no output `{o}` (outputs: {})",
            outputs.join(", ")
        ),
    };
    Ok(Some(Target {
        name: name.to_string(),
        column: output.clone(),
        curve: reference_curve(r, Quantity::Output(output)),
    }))
}

/// As [`target`], refusing a name that is no reference.
pub fn required(spec: &str, flag: &str, outputs: &[String]) -> Result<Target> {
    target(spec, flag, outputs)?.ok_or_else(|| {
        let known: Vec<&str> = REFERENCES.iter().map(|r| r.name).collect();
        anyhow!(
            "{flag} {spec}: no such reference curve (known: {})",
            known.join(", ")
        )
    })
}

/// How far `sys` is from each target: (target, column, points, lowest and
/// highest frequency, r.m.s. and largest relative error of the magnitude).
pub fn distances(
    label: &str,
    sys: &System,
    targets: &[Target],
    excitation: &Excitation,
) -> Result<Vec<Distance>> {
    let errors = system_errors(sys, targets, excitation).map_err(|e| anyhow!("{label}: {e}"))?;
    Ok(targets
        .iter()
        .zip(errors)
        .map(|(t, (rms, max))| {
            let f = &t.curve.frequency_hz;
            Distance {
                reference: t.name.clone(),
                column: t.column.clone(),
                points: f.len(),
                from_hz: f.first().copied().unwrap_or(0.0),
                to_hz: f.last().copied().unwrap_or(0.0),
                rms,
                max,
            }
        })
        .collect())
}

/// A model's distance from one reference curve.
pub struct Distance {
    pub reference: String,
    pub column: String,
    pub points: usize,
    pub from_hz: f64,
    pub to_hz: f64,
    /// R.m.s. of |H|/|Ĥ| − 1.
    pub rms: f64,
    /// Largest |H|/|Ĥ| − 1 in size.
    pub max: f64,
}

impl Distance {
    /// One line for people.
    pub fn line(&self, label: &str) -> String {
        format!(
            "{label} against {} ({}, {} points, {}-{} Hz): magnitude r.m.s. error {} %, largest {} %",
            self.reference,
            self.column,
            self.points,
            num(self.from_hz, 2),
            num(self.to_hz, 3),
            num(100.0 * self.rms, 3),
            num(100.0 * self.max, 3)
        )
    }
}
