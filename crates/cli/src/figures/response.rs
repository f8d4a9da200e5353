//! The frequency-response figure: apparent mass, vertical and rotational
//! transmissibility, magnitude above and phase below, the natural
//! frequencies marked, several models overlaid, measured points on top.

use bodyvib_core::frf::{FrequencyResponse, polar_deg};
use bodyvib_plot::{Axis, Figure, Mark, Panel, Series, Style, VLine, XyPanel};

use super::measured::Measured;

/// One model's curves and natural frequencies (Hz).
pub struct Curves<'a> {
    /// Legend name (the model).
    pub label: String,
    /// The response.
    pub response: &'a FrequencyResponse,
    /// Undamped natural frequencies (Hz).
    pub natural_hz: Vec<f64>,
}

/// A published reference curve to draw: its name, the output it is drawn
/// with, and its values.
pub struct ReferenceLine {
    /// Legend name (the reference's title).
    pub label: String,
    /// The output (`apparent_mass` or an output's name) it belongs with.
    pub column: String,
    /// (frequency, value) within the reference's range.
    pub values: Vec<(f64, bodyvib_core::frf::Complex)>,
}

impl ReferenceLine {
    /// The reference `target` names, evaluated at the frequencies of `grid`
    /// that lie in its range.
    pub fn of(target: &bodyvib_core::fit::report::Target, grid: &[f64]) -> Option<ReferenceLine> {
        let r = bodyvib_core::reference::reference(&target.name)?;
        let (lo, hi) = r.range_hz;
        Some(ReferenceLine {
            label: format!("{} (reference)", r.name),
            column: target.column.clone(),
            values: (grid.iter())
                .filter(|f| **f >= lo && **f <= hi)
                .map(|f| (*f, r.response(*f)))
                .collect(),
        })
    }
}

/// The names measured points may be given for: `apparent_mass` and every
/// output of the models drawn, each once.
pub fn curve_names(curves: &[Curves]) -> Vec<String> {
    let mut names = vec!["apparent_mass".to_string()];
    for o in curves.iter().flat_map(|c| &c.response.outputs) {
        if !names.contains(&o.name) {
            names.push(o.name.clone());
        }
    }
    names
}

/// The kinds of curve, one column each.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    ApparentMass,
    Translation,
    Rotation,
}

impl Kind {
    fn of_unit(unit: &str) -> Kind {
        match bodyvib_core::units::Motion::of_unit(unit) {
            Some(bodyvib_core::units::Motion::Rotation) => Kind::Rotation,
            _ => Kind::Translation,
        }
    }
    fn title(self) -> &'static str {
        match self {
            Kind::ApparentMass => "apparent mass",
            Kind::Translation => "vertical transmissibility",
            Kind::Rotation => "rotational transmissibility",
        }
    }
}

/// How phase is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Phase {
    /// Within −180…180°.
    #[default]
    Wrapped,
    /// Continuous along frequency: a jump of more than half a turn between
    /// neighbouring points is taken as a whole turn added or lost.
    Unwrapped,
}

pub use bodyvib_core::frf::unwrap_deg;

/// "a", "a and b", "a, b and c": the models' names for a title.
pub fn names(models: &[&str]) -> String {
    match models {
        [] => String::new(),
        [a] => (*a).to_string(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// The figure of `models` driven by `input` (named in the title with them).
pub fn figure(
    input: &str,
    models: &[Curves],
    measured: Option<&Measured>,
    references: &[ReferenceLine],
    phase: Phase,
) -> Figure {
    let labels: Vec<&str> = models.iter().map(|m| m.label.as_str()).collect();
    let title = format!("{}: frequency response to {input}", names(&labels));
    let mut kinds = vec![Kind::ApparentMass];
    for k in [Kind::Translation, Kind::Rotation] {
        if models.iter().any(|m| {
            m.response
                .outputs
                .iter()
                .any(|o| Kind::of_unit(&o.unit) == k)
        }) {
            kinds.push(k);
        }
    }
    let freq = Axis::log("frequency (Hz)");
    let mut mags: Vec<XyPanel> = kinds
        .iter()
        .map(|k| XyPanel {
            title: k.title().into(),
            x: freq.clone(),
            ..Default::default()
        })
        .collect();
    let mut phases: Vec<XyPanel> = kinds
        .iter()
        .map(|_| XyPanel {
            x: freq.clone(),
            y: Axis::phase("phase (°)", None),
            ..Default::default()
        })
        .collect();
    let many = models.len() > 1;
    // For each panel, its output's name when every model has just that one.
    let single: Vec<Option<String>> = kinds
        .iter()
        .map(|k| {
            let mut names = (models.iter())
                .flat_map(|m| m.response.outputs.iter())
                .filter(|o| Kind::of_unit(&o.unit) == *k)
                .map(|o| o.name.as_str());
            let first = names.next()?;
            let one_each = models.iter().all(|m| {
                (m.response.outputs.iter())
                    .filter(|o| Kind::of_unit(&o.unit) == *k)
                    .count()
                    == 1
            });
            (one_each && names.all(|n| n == first)).then(|| first.to_string())
        })
        .collect();
    for (panel, name) in mags.iter_mut().zip(&single) {
        if let Some(name) = name.as_ref().filter(|_| many) {
            panel.title = format!("{}: {name}", panel.title);
        }
    }
    let mut colour = 0;
    for (mi, m) in models.iter().enumerate() {
        let f = &m.response.frequency_hz;
        let mut curves = vec![(
            Kind::ApparentMass,
            "apparent mass".to_string(),
            m.response.apparent_mass(),
            "kg".to_string(),
        )];
        for o in &m.response.outputs {
            curves.push((
                Kind::of_unit(&o.unit),
                o.name.clone(),
                o.values.clone(),
                o.unit.clone(),
            ));
        }
        let mut in_panel = vec![0usize; kinds.len()];
        for (kind, name, values, unit) in curves {
            let k = kinds.iter().position(|x| *x == kind).unwrap_or(0);
            let (mag, ph): (Vec<f64>, Vec<f64>) = values.iter().map(|z| polar_deg(*z)).unzip();
            let ph = match phase {
                Phase::Wrapped => ph,
                Phase::Unwrapped => unwrap_deg(&ph),
            };
            // A dash per output within its panel; a colour (and, beyond the
            // first, a mark) per model when comparing.
            let style = Style::nth(in_panel[k]);
            in_panel[k] += 1;
            let mark = if many && mi > 0 {
                Mark::nth(mi - 1)
            } else {
                Mark::None
            };
            // Compared models with one output of a kind: the panel's title
            // names the output and the legend only the models.
            let alone = single[k].is_some();
            let label = match (many, kind) {
                (true, Kind::ApparentMass) => m.label.clone(),
                (true, _) if alone => m.label.clone(),
                (true, _) => format!("{}: {name}", m.label),
                (false, Kind::ApparentMass) => String::new(),
                (false, _) => name.clone(),
            };
            // One colour per model when comparing; per output otherwise.
            let c = match (many, kind) {
                (true, _) | (false, Kind::ApparentMass) => mi,
                (false, _) => {
                    colour += 1;
                    colour - 1
                }
            };
            mags[k].y = Axis::linear(&magnitude_label(kind, &unit));
            mags[k].series.push(Series {
                mark,
                label,
                points: f.iter().copied().zip(mag).collect(),
                style,
                colour: c,
            });
            phases[k].series.push(Series {
                mark,
                label: String::new(),
                points: f.iter().copied().zip(ph).collect(),
                style,
                colour: c,
            });
        }
        // The natural frequencies, in the model's colour when comparing.
        for panel in &mut mags {
            for (i, &fn_hz) in m.natural_hz.iter().enumerate() {
                let label = if mi == 0 {
                    format!("f{}", i + 1)
                } else {
                    String::new()
                };
                panel.markers.push(VLine {
                    x: fn_hz,
                    label,
                    colour: if many { mi } else { 6 },
                });
            }
        }
    }
    if let Some(meas) = measured {
        for (name, points) in &meas.magnitudes {
            let kind = if name == "apparent_mass" {
                Kind::ApparentMass
            } else {
                models
                    .iter()
                    .flat_map(|m| m.response.outputs.iter())
                    .find(|o| &o.name == name)
                    .map_or(Kind::Translation, |o| Kind::of_unit(&o.unit))
            };
            if let Some(k) = kinds.iter().position(|x| *x == kind) {
                mags[k].series.push(Series {
                    mark: bodyvib_plot::Mark::None,
                    label: format!("measured {name}"),
                    points: points.clone(),
                    style: Style::Points,
                    colour: 6,
                });
            }
        }
        for (name, points) in &meas.phases {
            let kind = if name == "apparent_mass" {
                Kind::ApparentMass
            } else {
                Kind::Translation
            };
            if let Some(k) = kinds.iter().position(|x| *x == kind) {
                phases[k].series.push(Series {
                    mark: bodyvib_plot::Mark::None,
                    label: String::new(),
                    points: points.clone(),
                    style: Style::Points,
                    colour: 6,
                });
            }
        }
    }
    for r in references {
        let kind = models
            .iter()
            .flat_map(|m| m.response.outputs.iter())
            .find(|o| o.name == r.column)
            .map_or(Kind::ApparentMass, |o| Kind::of_unit(&o.unit));
        if let Some(k) = kinds.iter().position(|x| *x == kind) {
            let polar: Vec<(f64, (f64, f64))> =
                r.values.iter().map(|(f, z)| (*f, polar_deg(*z))).collect();
            let mag = polar.iter().map(|(f, (m, _))| (*f, *m)).collect();
            let ph = polar.iter().map(|(f, (_, p))| (*f, *p)).collect();
            mags[k].series.push(Series {
                mark: bodyvib_plot::Mark::None,
                label: r.label.clone(),
                points: mag,
                style: Style::Dashed,
                colour: 6,
            });
            phases[k].series.push(Series {
                mark: bodyvib_plot::Mark::None,
                label: String::new(),
                points: ph,
                style: Style::Dashed,
                colour: 6,
            });
        }
    }
    if phase == Phase::Unwrapped {
        for p in &mut phases {
            let (lo, hi) = (p.series.iter().flat_map(|q| &q.points))
                .map(|q| q.1)
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
            p.y = Axis::phase("phase, unwrapped (°)", Some((lo, hi)));
        }
    }
    let columns = kinds.len();
    let mut panels: Vec<Panel> = mags.into_iter().map(Panel::Xy).collect();
    panels.extend(phases.into_iter().map(Panel::Xy));
    Figure {
        title,
        columns,
        cell_width: if columns == 1 { 720.0 } else { 480.0 },
        row_heights: vec![340.0, 220.0],
        panels,
    }
}

fn magnitude_label(kind: Kind, unit: &str) -> String {
    match kind {
        Kind::ApparentMass => "apparent mass (kg)".into(),
        _ if unit.is_empty() || unit == "-" => "|T| (–)".into(),
        _ => format!("|T| ({unit})"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_joined_for_a_title() {
        assert_eq!(names(&["a", "b", "c"]), "a, b and c");
        assert_eq!(names(&["a"]), "a");
    }
}
