//! `modes`: undamped and damped modes.

use std::path::Path;

use anyhow::Result;
use bodyvib_core::modal::{DampedMode, DampedModes, ModalReport, Mode, ModeKind, Modes};
use bodyvib_core::system::{Coordinate, Input};
use bodyvib_core::{Model, System};

use super::load;
use crate::args::Format;
use crate::output::emit;
use crate::table::{Table, csv_line, num};

pub fn run(
    spec: &str,
    format: Format,
    plot: Option<&Path>,
    animate: Option<usize>,
    output: Option<&Path>,
) -> Result<()> {
    let (model, sys) = load(spec)?;
    let modes = super::undamped(spec, &sys)?;
    let damped = super::damped(spec, &sys)?;
    if let Some(k) = animate
        && !(1..=modes.modes.len()).contains(&k)
    {
        anyhow::bail!("--animate {k}: {spec} has modes 1 to {}", modes.modes.len());
    }
    if let Some(path) = plot {
        crate::figures::write(
            path,
            &crate::figures::modes::figure(&model, &sys, &modes, animate)?,
        )?;
    }
    let text = match format {
        Format::Json => {
            let r = report(&sys, &model, &modes, &damped)?;
            format!("{}\n", serde_json::to_string_pretty(&r)?)
        }
        Format::Csv => to_csv(&sys.coordinates, &sys.inputs, &modes.modes),
        Format::Table => to_table(&sys, &modes, &damped),
    };
    emit(output, &text)
}

/// The named modes, with the postures of a model with bodies.
fn report(sys: &System, model: &Model, modes: &Modes, damped: &DampedModes) -> Result<ModalReport> {
    let shapes: Vec<&[f64]> = modes.modes.iter().map(|m| m.shape.as_slice()).collect();
    let r = ModalReport::new(sys, modes, damped);
    Ok(match model.postures(&shapes)? {
        Some(poses) => r.with_postures(poses),
        None => r,
    })
}

/// A damped mode as table cells: kind, f, f_d, ζ, pole.
pub fn damped_row(d: &DampedMode) -> Vec<String> {
    match d {
        DampedMode::Underdamped {
            frequency_hz,
            damped_frequency_hz,
            damping_ratio,
            pole,
            ..
        } => vec![
            if d.is_unstable() {
                "unstable (growing oscillation)".into()
            } else {
                "underdamped".into()
            },
            num(*frequency_hz, 4),
            num(*damped_frequency_hz, 4),
            format!("{damping_ratio:.3}"),
            format!("{} ± {}j", num(pole.re, 4), num(pole.im, 4)),
        ],
        DampedMode::Overdamped { pole } => vec![
            if d.is_unstable() {
                "unstable (growing)".into()
            } else {
                "overdamped".into()
            },
            "-".into(),
            "-".into(),
            "-".into(),
            num(*pole, 4),
        ],
        DampedMode::RigidBody => vec![
            "rigid".into(),
            "0".into(),
            "-".into(),
            "-".into(),
            "0".into(),
        ],
    }
}

/// One row a mode: kind, ω, f, dominant coordinate, shape, effective masses.
pub fn to_csv(coordinates: &[Coordinate], inputs: &[Input], modes: &[Mode]) -> String {
    let mut header: Vec<String> = ["mode", "kind", "omega_rad_s", "frequency_hz", "dominant"]
        .map(String::from)
        .to_vec();
    header.extend(coordinates.iter().map(|c| format!("shape_{}", c.name)));
    header.extend(inputs.iter().map(|u| format!("effective_mass_{}", u.name)));
    let mut out = csv_line(&header);
    for (i, m) in modes.iter().enumerate() {
        let mut row = vec![
            (i + 1).to_string(),
            m.kind.name().to_string(),
            m.omega_rad_s.to_string(),
            m.frequency_hz.to_string(),
            coordinates[m.dominant].name.clone(),
        ];
        row.extend(m.shape.iter().map(|v| v.to_string()));
        row.extend(
            m.effective_mass
                .iter()
                .map(|v| v.map(|v| v.to_string()).unwrap_or_default()),
        );
        out.push_str(&csv_line(&row));
    }
    out
}

fn to_table(sys: &System, modes: &Modes, damped: &DampedModes) -> String {
    let mut out = format!(
        "{}: {} coordinates, {} inputs\n\nundamped modes (K x = ω² M x)\n",
        sys.name,
        sys.n(),
        sys.m()
    );
    out.push_str(&mode_table(&sys.coordinates, &sys.inputs, &modes.modes));
    for (u, m) in sys.inputs.iter().zip(&modes.static_mass) {
        if let Some(m) = m {
            out.push_str(&format!(
                "mass carried by {} at low frequency: {} kg\n",
                u.name,
                num(*m, 4)
            ));
        }
    }
    out.push_str("\nmode shapes (mass-normalised, columns are modes)\n");
    let mut header = vec!["coordinate".to_string()];
    header.extend((1..=modes.modes.len()).map(|i| i.to_string()));
    let mut t = Table::new(header, 1);
    for (i, c) in sys.coordinates.iter().enumerate() {
        let mut row = vec![format!("{} ({}/√kg)", c.name, c.unit)];
        row.extend(modes.modes.iter().map(|m| format!("{:.4}", m.shape[i])));
        t.push(row);
    }
    out.push_str(&t.render());
    out.push_str("\ndamped modes (poles of the state-space form)\n");
    let mut t = Table::new(
        vec![
            "kind".into(),
            "f_n (Hz)".into(),
            "f_d (Hz)".into(),
            "ζ".into(),
            "pole (1/s)".into(),
        ],
        1,
    );
    for d in &damped.modes {
        t.push(damped_row(d));
    }
    out.push_str(&t.render());
    out
}

/// A table of modes: ω, f, dominant coordinate, its share, effective masses.
pub fn mode_table(coordinates: &[Coordinate], inputs: &[Input], modes: &[Mode]) -> String {
    let mut header: Vec<String> = vec![
        "mode".into(),
        "ω (rad/s)".into(),
        "f (Hz)".into(),
        "dominant".into(),
        "share".into(),
    ];
    header.extend(inputs.iter().map(|u| format!("eff. mass {} (kg)", u.name)));
    let mut t = Table::new(header, 0);
    for (i, m) in modes.iter().enumerate() {
        let mut omega = num(m.omega_rad_s, 5);
        if m.kind == ModeKind::Unstable {
            omega = format!("unstable {omega}");
        }
        let mut row = vec![
            (i + 1).to_string(),
            omega,
            num(m.frequency_hz, 4),
            coordinates[m.dominant].name.clone(),
            format!("{:.2}", m.energy_shares[m.dominant]),
        ];
        row.extend(
            m.effective_mass
                .iter()
                .map(|v| v.map(|v| num(v, 4)).unwrap_or_else(|| "-".into())),
        );
        t.push(row);
    }
    t.render()
}
