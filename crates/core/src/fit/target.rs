//! Targets of a fit: measured curves from CSV text, and the built-in
//! reference curves.
//!
//! The CSV is the one `frf --measured` overlays: a header row, `f_hz`
//! first, then a column per curve — `apparent_mass` (kg) or an output's
//! name (its transmissibility magnitude) — and optionally, per curve,
//! `NAME_phase_deg` (degrees) and `NAME_sd` (standard deviation of the
//! magnitude, in its unit), or one `weight` column for every curve of the
//! file. Empty cells are points not measured; `#` starts a comment line.
//!
//! Weights: a point's residual is relative (see [`super::problem`]), so a
//! standard deviation σ of the magnitude m becomes the weight m/σ, and the
//! fit's covariance then takes the residual variance as 1 (the standard
//! deviations say how large the errors are). A `weight` column multiplies
//! the residuals as given, and the variance is estimated from them.

use super::problem::{Curve, Quantity};
use crate::reference::Reference;

/// The points of a one-third-octave series from 0.5 to 20 Hz (exact
/// base-ten centres 10^(n/10), n = −3 … 13; IEC 61260-1), where the
/// built-in references are compared.
pub fn third_octaves_hz() -> Vec<f64> {
    (-3..=13).map(|n| 10f64.powf(f64::from(n) / 10.0)).collect()
}

/// The one output called `head_vertical`, of the model or of an attached
/// model (`PREFIX.head_vertical`): where a seat-to-head reference is
/// compared when no output is named. `None` when there is none or more
/// than one.
///
/// # Example
/// ```
/// use bodyvib_core::fit::target::head_vertical;
/// let outputs = ["seat_travel".to_string(), "occupant.head_vertical".to_string()];
/// assert_eq!(head_vertical(&outputs).as_deref(), Some("occupant.head_vertical"));
/// assert_eq!(head_vertical(&outputs[..1]), None);
/// ```
pub fn head_vertical(outputs: &[String]) -> Option<String> {
    let found: Vec<&String> = outputs
        .iter()
        .filter(|o| *o == "head_vertical" || o.ends_with(".head_vertical"))
        .collect();
    (found.len() == 1).then(|| found[0].clone())
}

/// Why a target could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TargetError {
    /// Nothing but comments and blank lines.
    #[error("empty: expected a header row `f_hz,apparent_mass,…`")]
    Empty,
    /// A problem at a line of the text (from 1).
    #[error("line {line}: {reason}")]
    Line {
        /// The line.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

/// A column of the file: which curve, and what of it.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Magnitude,
    Phase,
    Sd,
    Weight,
}

/// The curves of a target file's text, in the order of their columns.
///
/// # Errors
/// [`TargetError::Empty`]; [`TargetError::Line`] for a header that does not
/// start with `f_hz` or names a phase or standard deviation of no curve, a
/// row with the wrong number of cells, a cell that is not a finite number,
/// a frequency that is not positive, a phase or standard deviation without
/// its magnitude (or the reverse), a standard deviation or weight that is
/// not positive, and a file with both standard deviations and weights.
///
/// # Example
/// ```
/// use bodyvib_core::fit::target::parse;
/// use bodyvib_core::fit::Quantity;
/// let curves = parse("f_hz,apparent_mass,apparent_mass_sd\n2,80,8\n5,120,6\n")?;
/// assert_eq!(curves[0].quantity, Quantity::ApparentMass);
/// assert_eq!(curves[0].weight, vec![10.0, 20.0]);
/// assert!(curves[0].standard_deviations);
/// # Ok::<(), bodyvib_core::fit::target::TargetError>(())
/// ```
pub fn parse(text: &str) -> Result<Vec<Curve>, TargetError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (header_line, header) = lines.next().ok_or(TargetError::Empty)?;
    let at = |line: usize, reason: String| TargetError::Line { line, reason };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names.first() != Some(&"f_hz") || names.len() < 2 {
        return Err(at(
            header_line,
            format!(
                "the header must start with `f_hz` and name at least one curve (got `{}`)",
                header.trim()
            ),
        ));
    }
    // Each column's curve (by its base name) and role.
    let columns: Vec<(&str, Role)> = names[1..]
        .iter()
        .map(|n| {
            if *n == "weight" {
                (*n, Role::Weight)
            } else if let Some(b) = n.strip_suffix("_phase_deg") {
                (b, Role::Phase)
            } else if let Some(b) = n.strip_suffix("_sd") {
                (b, Role::Sd)
            } else {
                (*n, Role::Magnitude)
            }
        })
        .collect();
    let curves: Vec<&str> = (columns.iter())
        .filter(|c| c.1 == Role::Magnitude)
        .map(|c| c.0)
        .collect();
    for (i, (base, role)) in columns.iter().enumerate() {
        if matches!(role, Role::Phase | Role::Sd) && !curves.contains(base) {
            return Err(at(
                header_line,
                format!(
                    "column `{}` is of no curve: there is no column `{base}`",
                    names[i + 1]
                ),
            ));
        }
        if columns[..i].contains(&(base, *role)) {
            return Err(at(
                header_line,
                format!("column `{}` appears twice", names[i + 1]),
            ));
        }
    }
    let weighted = columns.iter().any(|c| c.1 == Role::Weight);
    if weighted && columns.iter().any(|c| c.1 == Role::Sd) {
        return Err(at(
            header_line,
            "give standard deviations (`NAME_sd`) or a `weight` column, not both".into(),
        ));
    }
    let mut out: Vec<Curve> = curves
        .iter()
        .map(|name| Curve {
            quantity: match *name {
                "apparent_mass" => Quantity::ApparentMass,
                n => Quantity::Output(n.to_string()),
            },
            frequency_hz: Vec::new(),
            magnitude: Vec::new(),
            phase_deg: columns.contains(&(name, Role::Phase)).then(Vec::new),
            weight: Vec::new(),
            standard_deviations: columns.contains(&(name, Role::Sd)),
        })
        .collect();
    for (line, text) in lines {
        let cells: Vec<&str> = text.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(at(
                line,
                format!("{} values, the header has {}", cells.len(), names.len()),
            ));
        }
        let f: f64 = cells[0]
            .parse()
            .map_err(|_| at(line, format!("`{}` is not a frequency", cells[0])))?;
        if !(f.is_finite() && f > 0.0) {
            return Err(at(line, format!("frequency {f} Hz is not positive")));
        }
        let mut values: Vec<Option<f64>> = Vec::with_capacity(columns.len());
        for (c, cell) in cells[1..].iter().enumerate() {
            if cell.is_empty() {
                values.push(None);
                continue;
            }
            let v: f64 = cell
                .parse()
                .map_err(|_| at(line, format!("`{cell}` is not a number ({})", names[c + 1])))?;
            if !v.is_finite() {
                return Err(at(
                    line,
                    format!("`{cell}` is not a finite number ({})", names[c + 1]),
                ));
            }
            values.push(Some(v));
        }
        let weight = match columns.iter().position(|c| c.1 == Role::Weight) {
            Some(w) => match values[w] {
                Some(v) if v > 0.0 => v,
                Some(v) => return Err(at(line, format!("weight {v} is not positive"))),
                None => return Err(at(line, "no weight".into())),
            },
            None => 1.0,
        };
        for (curve, name) in out.iter_mut().zip(&curves) {
            let cell = |role: Role| {
                columns
                    .iter()
                    .position(|c| *c == (*name, role))
                    .map(|k| values[k])
            };
            let Some(Some(m)) = cell(Role::Magnitude) else {
                if [Role::Phase, Role::Sd]
                    .iter()
                    .any(|r| matches!(cell(*r), Some(Some(_))))
                {
                    return Err(at(
                        line,
                        format!("a phase or standard deviation of `{name}` without its magnitude"),
                    ));
                }
                continue;
            };
            if m <= 0.0 {
                return Err(at(
                    line,
                    format!("magnitude {m} of `{name}` is not positive"),
                ));
            }
            let w = match cell(Role::Sd) {
                None => weight,
                Some(Some(sd)) if sd > 0.0 => m / sd,
                Some(Some(sd)) => {
                    return Err(at(
                        line,
                        format!("standard deviation {sd} of `{name}` is not positive"),
                    ));
                }
                Some(None) => return Err(at(line, format!("no standard deviation of `{name}`"))),
            };
            match (cell(Role::Phase), curve.phase_deg.as_mut()) {
                (Some(Some(p)), Some(phases)) => phases.push(p),
                (Some(None), _) => return Err(at(line, format!("no phase of `{name}`"))),
                _ => {}
            }
            curve.frequency_hz.push(f);
            curve.magnitude.push(m);
            curve.weight.push(w);
        }
    }
    Ok(out)
}

/// A built-in reference as a target: its magnitude and phase at the
/// one-third-octave centres within its range, weight 1, compared with
/// `quantity` of the model.
///
/// # Example
/// ```
/// use bodyvib_core::fit::{Quantity, target::reference_curve};
/// let r = bodyvib_core::reference::reference("iso5982-stht").unwrap();
/// let c = reference_curve(r, Quantity::Output("head_vertical".into()));
/// assert_eq!(c.frequency_hz.len(), 17); // 0.5 to 20 Hz
/// assert!((c.magnitude[10] - 1.47).abs() < 0.01); // 5.01 Hz
/// ```
pub fn reference_curve(reference: &Reference, quantity: Quantity) -> Curve {
    let (lo, hi) = reference.range_hz;
    let f: Vec<f64> = third_octaves_hz()
        .into_iter()
        .filter(|f| *f >= lo * 0.99 && *f <= hi * 1.01)
        .collect();
    let h: Vec<_> = f.iter().map(|f| reference.response(*f)).collect();
    Curve {
        quantity,
        magnitude: h.iter().map(|h| h.norm()).collect(),
        phase_deg: Some(h.iter().map(|h| h.arg().to_degrees()).collect()),
        weight: vec![1.0; f.len()],
        frequency_hz: f,
        standard_deviations: false,
    }
}
