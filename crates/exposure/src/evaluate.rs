//! Evaluation of a record: which channel is which axis, then one streaming
//! pass that weights every axis and accumulates its quantities and spectrum.

use crate::context::Context;
use crate::error::ExposureError;
use crate::metrics::{Metrics, Summary, larger};
use crate::record::Source;
use crate::spectrum::{Band, Spectrum};
use crate::weighting::{Weighting, WeightingFilter};

/// One axis to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisSpec {
    /// Index of its channel in the record.
    pub channel: usize,
    /// Axis name (`x`, `y`, `z`, `rx`…).
    pub axis: String,
    /// Weighting.
    pub weighting: Weighting,
    /// Multiplying factor of the context.
    pub k: f64,
}

/// How the channels of a record become axes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AxisChoice {
    /// `--columns`: `AXIS=COLUMN` items, or plain names taken as the axes in
    /// order (x, y, z); for unnamed channels (WAV) plain items name the axes
    /// of the channels in order.
    pub columns: Vec<String>,
    /// `--axis`: evaluate only this axis.
    pub axis: Option<String>,
    /// `--weighting`: one weighting for every axis instead of the context's.
    pub weighting: Option<Weighting>,
}

/// Decides the axes of a record with `channels` in `context`.
///
/// # Errors
/// [`ExposureError::Setup`] when the columns cannot be matched to axes
/// (unknown names, no axis found, an axis named twice), with what to write.
pub fn plan_axes(
    channels: &[String],
    context: Context,
    choice: &AxisChoice,
) -> Result<Vec<AxisSpec>, ExposureError> {
    let rules = context.axes();
    let axis_names: Vec<&str> = rules.iter().map(|r| r.axis).collect();
    let unknown_axis = |a: &str| {
        ExposureError::Setup(format!(
            "`{a}` is not an axis of the {context} context (axes: {})",
            axis_names.join(", ")
        ))
    };
    let column = |name: &str| {
        channels
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| ExposureError::UnknownColumn {
                name: name.to_string(),
                available: channels.to_vec(),
            })
    };
    let positional = channels
        .iter()
        .enumerate()
        .all(|(i, c)| *c == (i + 1).to_string());
    let mut pairs: Vec<(String, usize)> = Vec::new();
    if !choice.columns.is_empty() {
        let mut next_axis = 0;
        let mut next_channel = 0;
        for item in &choice.columns {
            let (axis, ch) = match item.split_once('=') {
                Some((a, c)) => (a.trim().to_string(), column(c.trim())?),
                // A column named like an axis is that axis.
                None if channels.iter().any(|c| c == item)
                    && axis_names.contains(&item.as_str()) =>
                {
                    (item.clone(), column(item)?)
                }
                None if channels.iter().any(|c| c == item) => {
                    let a = axis_names.get(next_axis).ok_or_else(|| {
                        ExposureError::Setup(format!(
                            "more columns than axes ({})",
                            axis_names.join(", ")
                        ))
                    })?;
                    next_axis += 1;
                    (a.to_string(), column(item)?)
                }
                None if positional => {
                    if next_channel >= channels.len() {
                        return Err(ExposureError::Setup(format!(
                            "more axes than the record's {} channels",
                            channels.len()
                        )));
                    }
                    next_channel += 1;
                    (item.clone(), next_channel - 1)
                }
                None => return Err(column(item).unwrap_err()),
            };
            if !axis_names.contains(&axis.as_str()) {
                return Err(unknown_axis(&axis));
            }
            if pairs.iter().any(|(a, _)| *a == axis) {
                return Err(ExposureError::Setup(format!(
                    "axis `{axis}` is given twice"
                )));
            }
            pairs.push((axis, ch));
        }
    } else {
        for a in &axis_names {
            if let Some(ch) = channels.iter().position(|c| c == a) {
                pairs.push((a.to_string(), ch));
            }
        }
        if pairs.is_empty() {
            match channels.len() {
                1 => pairs.push((axis_names[2].to_string(), 0)),
                3 => pairs.extend(
                    axis_names
                        .iter()
                        .enumerate()
                        .map(|(i, a)| (a.to_string(), i)),
                ),
                _ => {
                    let hint = if positional {
                        "--columns x,z (the channels' axes in order)"
                    } else {
                        "--columns x=ax,z=az"
                    };
                    return Err(ExposureError::Setup(format!(
                        "cannot tell which column is which axis ({}): name them with --columns, e.g. {hint}",
                        channels.join(", ")
                    )));
                }
            }
        }
    }
    if let Some(only) = &choice.axis {
        if !axis_names.contains(&only.as_str()) {
            return Err(unknown_axis(only));
        }
        pairs.retain(|(a, _)| a == only);
        if pairs.is_empty() {
            // `--axis z` on a record with a column `z` not picked above.
            pairs.push((only.clone(), column(only)?));
        }
    }
    Ok(pairs
        .into_iter()
        .map(|(axis, channel)| {
            let rule = context.axis(&axis).unwrap_or(rules[2]);
            AxisSpec {
                channel,
                axis,
                weighting: choice.weighting.unwrap_or(rule.weighting),
                k: rule.k,
            }
        })
        .collect())
}

/// Options of the pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalOptions {
    /// Running r.m.s. integration time (s).
    pub tau_s: f64,
    /// Compute the one-third-octave spectra.
    pub spectrum: bool,
    /// Samples read at a time.
    pub block: usize,
    /// Keep a plot-sized trace of each weighted signal with about this many
    /// points (see [`crate::trace`]); none when `None`.
    pub trace_points: Option<usize>,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            tau_s: crate::metrics::DEFAULT_TAU_S,
            spectrum: true,
            block: 1 << 16,
            trace_points: None,
        }
    }
}

/// The evaluation of one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisResult {
    /// Axis name.
    pub axis: String,
    /// Channel (column) name.
    pub channel: String,
    /// Weighting.
    pub weighting: Weighting,
    /// Multiplying factor.
    pub k: f64,
    /// Sampling rate (Hz).
    pub fs_hz: f64,
    /// The weighted quantities.
    pub weighted: Summary,
    /// R.m.s. of the unweighted signal.
    pub unweighted_rms: f64,
    /// Peak |a| of the unweighted signal.
    pub unweighted_peak: f64,
    /// One-third-octave bands (empty unless asked for).
    pub spectrum: Vec<Band>,
    /// The weighted signal's trace, when asked for.
    pub trace: Option<crate::trace::Trace>,
}

/// Mean square and peak of the unweighted signal.
#[derive(Default)]
struct Plain {
    n: u64,
    sum2: f64,
    peak: f64,
}

impl Plain {
    fn push(&mut self, x: &[f64]) {
        // Per block in plain arithmetic, then added: blocks are ≤ 2^16
        // samples. Eight independent lanes, so that the sum vectorises and
        // is not one addition's latency a sample.
        let (mut s, mut p) = ([0.0f64; 8], [self.peak; 8]);
        let mut chunks = x.chunks_exact(8);
        for c in &mut chunks {
            for l in 0..8 {
                s[l] += c[l] * c[l];
                p[l] = larger(p[l], c[l].abs());
            }
        }
        for &v in chunks.remainder() {
            s[0] += v * v;
            p[0] = larger(p[0], v.abs());
        }
        self.sum2 += s.iter().sum::<f64>();
        self.peak = p.iter().fold(0.0f64, |m, &v| larger(m, v));
        self.n += x.len() as u64;
    }
}

struct Lane {
    spec: AxisSpec,
    filter: WeightingFilter,
    metrics: Metrics,
    raw: Plain,
    spectrum: Option<Spectrum>,
    trace: Option<crate::trace::Trace>,
}

/// Evaluates `axes` of `source` in one pass. `progress` is called after every
/// block with the source's progress (done, total).
///
/// # Errors
/// [`ExposureError`] for a bad τ, a rate too low for a weighting, and any
/// error reading the record.
pub fn evaluate(
    source: &mut dyn Source,
    axes: &[AxisSpec],
    options: &EvalOptions,
    progress: &mut dyn FnMut(u64, Option<u64>),
) -> Result<Vec<AxisResult>, ExposureError> {
    evaluate_with(source, axes, options, progress, &mut |_, _| Ok(()))
}

/// Takes each block of an axis's weighted signal: (axis index, samples).
pub type WeightedSink<'a> = dyn FnMut(usize, &[f64]) -> Result<(), ExposureError> + 'a;

/// As [`evaluate`], handing every block of each axis's frequency-weighted
/// signal (m/s² or rad/s², before the factor k) to `weighted` as
/// (axis index, samples), in order, as it is computed.
///
/// # Errors
/// As [`evaluate`], and whatever `weighted` returns.
pub fn evaluate_with(
    source: &mut dyn Source,
    axes: &[AxisSpec],
    options: &EvalOptions,
    progress: &mut dyn FnMut(u64, Option<u64>),
    sink: &mut WeightedSink<'_>,
) -> Result<Vec<AxisResult>, ExposureError> {
    let fs = source.fs_hz();
    if !(options.tau_s.is_finite() && options.tau_s > 0.0) {
        return Err(ExposureError::Setup(format!(
            "τ = {} s is not positive",
            options.tau_s
        )));
    }
    // The linear running r.m.s. keeps τ·fs samples.
    if options.tau_s * fs > 1e8 {
        return Err(ExposureError::Setup(format!(
            "τ·fs = {:e} samples is too long a running window (at most 10⁸)",
            options.tau_s * fs
        )));
    }
    let mut lanes = axes
        .iter()
        .map(|spec| {
            Ok(Lane {
                filter: spec.weighting.digital(fs)?,
                metrics: Metrics::new(fs, options.tau_s),
                raw: Plain::default(),
                spectrum: options.spectrum.then(|| Spectrum::new(fs, spec.weighting)),
                trace: options
                    .trace_points
                    .map(|p| crate::trace::Trace::new(p, fs, options.tau_s)),
                spec: spec.clone(),
            })
        })
        .collect::<Result<Vec<_>, ExposureError>>()?;
    let mut blocks = vec![Vec::new(); source.channels().len()];
    let mut weighted = Vec::with_capacity(options.block);
    loop {
        let n = source.read(options.block, &mut blocks)?;
        if n == 0 {
            break;
        }
        for (i, lane) in lanes.iter_mut().enumerate() {
            let input = &blocks[lane.spec.channel];
            weighted.clear();
            lane.filter.process(input, &mut weighted);
            sink(i, &weighted)?;
            lane.metrics.push(&weighted);
            if let Some(t) = &mut lane.trace {
                t.push(&weighted);
            }
            lane.raw.push(input);
            if let Some(s) = &mut lane.spectrum {
                s.push(input);
            }
        }
        let (done, total) = source.progress();
        progress(done, total);
    }
    let names = source.channels().to_vec();
    let mut tails = Vec::with_capacity(lanes.len());
    for (i, lane) in lanes.iter_mut().enumerate() {
        let mut tail = Vec::new();
        lane.filter.finish(&mut tail);
        sink(i, &tail)?;
        tails.push(tail);
    }
    Ok(lanes
        .into_iter()
        .zip(tails)
        .map(|(mut lane, weighted)| {
            lane.metrics.push(&weighted);
            if let Some(t) = &mut lane.trace {
                t.push(&weighted);
            }
            let raw = &lane.raw;
            AxisResult {
                channel: names[lane.spec.channel].clone(),
                axis: lane.spec.axis,
                weighting: lane.spec.weighting,
                k: lane.spec.k,
                fs_hz: fs,
                weighted: lane.metrics.summary(),
                unweighted_rms: if raw.n > 0 {
                    (raw.sum2 / raw.n as f64).sqrt()
                } else {
                    0.0
                },
                unweighted_peak: raw.peak,
                spectrum: lane
                    .spectrum
                    .as_mut()
                    .map(Spectrum::bands)
                    .unwrap_or_default(),
                trace: lane.trace,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    fn plan(
        channels: &[&str],
        choice: AxisChoice,
    ) -> Result<Vec<(String, usize, Weighting)>, ExposureError> {
        Ok(plan_axes(&names(channels), Context::Health, &choice)?
            .into_iter()
            .map(|a| (a.axis, a.channel, a.weighting))
            .collect())
    }

    #[test]
    fn axes_by_name_by_position_and_by_mapping() {
        use Weighting::*;
        assert_eq!(
            plan(&["z"], AxisChoice::default()).unwrap(),
            [("z".into(), 0, Wk)]
        );
        assert_eq!(
            plan(&["seat"], AxisChoice::default()).unwrap(),
            [("z".into(), 0, Wk)]
        );
        assert_eq!(
            plan(&["x", "y", "z"], AxisChoice::default()).unwrap(),
            [
                ("x".into(), 0, Wd),
                ("y".into(), 1, Wd),
                ("z".into(), 2, Wk)
            ]
        );
        let choice = AxisChoice {
            columns: names(&["z=az", "ax"]),
            ..Default::default()
        };
        assert_eq!(
            plan(&["ax", "az"], choice).unwrap(),
            [("z".into(), 1, Wk), ("x".into(), 0, Wd)]
        );
        // WAV channels are numbered: plain items name the axes in order.
        let choice = AxisChoice {
            columns: names(&["x", "y", "z"]),
            ..Default::default()
        };
        assert_eq!(
            plan(&["1", "2", "3"], choice).unwrap()[2],
            ("z".into(), 2, Wk)
        );
        // Columns named like axes are those axes, in any order.
        let choice = AxisChoice {
            columns: names(&["z", "x"]),
            ..Default::default()
        };
        assert_eq!(
            plan(&["x", "y", "z"], choice).unwrap(),
            [("z".into(), 2, Wk), ("x".into(), 0, Wd)]
        );
        let choice = AxisChoice {
            axis: Some("y".into()),
            weighting: Some(Wk),
            ..Default::default()
        };
        assert_eq!(
            plan(&["x", "y", "z"], choice).unwrap(),
            [("y".into(), 1, Wk)]
        );
    }

    #[test]
    fn axis_errors() {
        let e = plan(&["a", "b"], AxisChoice::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("cannot tell which column is which axis (a, b)"),
            "{e}"
        );
        let choice = AxisChoice {
            columns: names(&["q"]),
            ..Default::default()
        };
        assert_eq!(
            plan(&["x", "z"], choice).unwrap_err().to_string(),
            "no column `q` (columns: x, z)"
        );
        let choice = AxisChoice {
            columns: names(&["w=x"]),
            ..Default::default()
        };
        assert!(
            plan(&["x"], choice)
                .unwrap_err()
                .to_string()
                .contains("`w` is not an axis of the health context")
        );
        let choice = AxisChoice {
            axis: Some("rz".into()),
            ..Default::default()
        };
        assert!(plan(&["z"], choice).is_err());
        let choice = AxisChoice {
            columns: names(&["z=x", "z=y"]),
            ..Default::default()
        };
        assert!(
            plan(&["x", "y"], choice)
                .unwrap_err()
                .to_string()
                .contains("given twice")
        );
    }
}
