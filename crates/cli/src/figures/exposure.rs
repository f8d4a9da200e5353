//! The exposure figure, one row per evaluated axis: the weighted
//! acceleration over time (its envelope) with the running r.m.s. and the
//! MTVV; the one-third-octave band spectrum, unweighted and weighted; and
//! the frequency weighting's magnitude over the same bands.

use bodyvib_exposure::evaluate::AxisResult;
use bodyvib_plot::{Axis, Figure, Panel, Series, Style, XyPanel};

/// The figure of the axes of one or more records (`(file, axis)` pairs).
pub fn figure(title: &str, axes: &[(String, &AxisResult)]) -> Figure {
    let mut panels = Vec::new();
    for (file, a) in axes {
        let name = format!("{file}: {} ({})", a.axis, a.weighting);
        let mut time = XyPanel {
            title: format!("{name}: weighted acceleration"),
            x: Axis::linear("time (s)"),
            y: Axis::linear("acceleration (m/s²)"),
            ..Default::default()
        };
        if let Some(t) = &a.trace {
            let at = |i: usize| t.time_s(i);
            time.series.push(Series {
                label: "weighted, max".into(),
                points: t.max.iter().enumerate().map(|(i, &v)| (at(i), v)).collect(),
                style: Style::Line,
                colour: 5,
            });
            time.series.push(Series {
                label: "weighted, min".into(),
                points: t.min.iter().enumerate().map(|(i, &v)| (at(i), v)).collect(),
                style: Style::Line,
                colour: 5,
            });
            time.series.push(Series {
                label: format!("running r.m.s. (τ = {} s)", t.tau_s),
                points: t.rms.iter().enumerate().map(|(i, &v)| (at(i), v)).collect(),
                style: Style::Line,
                colour: 1,
            });
            let end = at(t.min.len().saturating_sub(1));
            time.series.push(Series {
                label: format!("MTVV {:.3} m/s²", a.weighted.mtvv),
                points: vec![(0.0, a.weighted.mtvv), (end, a.weighted.mtvv)],
                style: Style::Dashed,
                colour: 6,
            });
            time.series.push(Series {
                label: format!("a_w {:.3} m/s²", a.weighted.a_w),
                points: vec![(0.0, a.weighted.a_w), (end, a.weighted.a_w)],
                style: Style::Dashed,
                colour: 2,
            });
        }
        let bands: Vec<_> = a.spectrum.iter().filter(|b| b.rms > 0.0).collect();
        let spectrum = XyPanel {
            title: format!("{name}: one-third-octave bands"),
            x: Axis::log("band centre (Hz)"),
            y: Axis::log("band r.m.s. (m/s²)"),
            series: vec![
                Series {
                    label: "unweighted".into(),
                    points: bands.iter().map(|b| (b.centre_hz, b.rms)).collect(),
                    style: Style::Line,
                    colour: 0,
                },
                Series {
                    label: "weighted".into(),
                    points: bands
                        .iter()
                        .map(|b| (b.centre_hz, b.weighted_rms))
                        .collect(),
                    style: Style::Line,
                    colour: 1,
                },
            ],
            ..Default::default()
        };
        let (lo, hi) = bands
            .first()
            .zip(bands.last())
            .map_or((0.5, 80.0), |(a, b)| (a.centre_hz, b.centre_hz));
        let curve: Vec<(f64, f64)> = (0..=200)
            .map(|i| {
                let f = lo * (hi / lo).powf(f64::from(i) / 200.0);
                (f, a.weighting.response(f).norm())
            })
            .collect();
        let weighting = XyPanel {
            title: format!("weighting {}", a.weighting),
            x: Axis::log("frequency (Hz)"),
            y: Axis::log("|W| (–)"),
            series: vec![Series {
                label: String::new(),
                points: curve,
                style: Style::Line,
                colour: 2,
            }],
            ..Default::default()
        };
        panels.extend([Panel::Xy(time), Panel::Xy(spectrum), Panel::Xy(weighting)]);
    }
    Figure {
        title: title.into(),
        columns: 3,
        cell_width: 520.0,
        row_heights: vec![330.0],
        panels,
    }
}
