//! Evaluation of a record: which channel is which axis, then one streaming
//! pass that weights every axis and accumulates its quantities and spectrum.

mod lane;
mod parts;

use crate::context::Context;
use crate::error::ExposureError;
use crate::metrics::Summary;
use crate::record::Source;
use crate::spectrum::Band;
use crate::weighting::Weighting;
use lane::Lane;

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
/// When the columns cannot be matched to axes:
/// [`ExposureError::UnknownColumn`], [`ExposureError::NotAnAxis`],
/// [`ExposureError::MoreColumnsThanAxes`],
/// [`ExposureError::MoreAxesThanChannels`], [`ExposureError::AxisTwice`],
/// and [`ExposureError::AmbiguousColumns`] when no column names an axis.
///
/// # Example
/// Columns named by `AXIS=COLUMN`; each axis takes its context's weighting
/// and factor (health: x with Wd and k = 1.4, z with Wk and k = 1, ISO
/// 2631-1 7.2.3). A record of one unnamed channel is the vertical axis.
/// ```
/// use bodyvib_exposure::Weighting;
/// use bodyvib_exposure::context::Context;
/// use bodyvib_exposure::evaluate::{AxisChoice, plan_axes};
/// let channels = ["ax".to_string(), "ay".to_string(), "az".to_string()];
/// let choice = AxisChoice {
///     columns: vec!["x=ax".into(), "z=az".into()],
///     ..AxisChoice::default()
/// };
/// let axes = plan_axes(&channels, Context::Health, &choice)?;
/// assert_eq!(axes.len(), 2);
/// assert_eq!((axes[0].channel, axes[0].weighting, axes[0].k), (0, Weighting::Wd, 1.4));
/// assert_eq!((axes[1].channel, axes[1].weighting, axes[1].k), (2, Weighting::Wk, 1.0));
/// let one = plan_axes(&["1".to_string()], Context::Health, &AxisChoice::default())?;
/// assert_eq!(one[0].axis, "z");
/// // Three channels none of which is named like an axis are x, y, z in order;
/// // two cannot be told apart.
/// assert!(plan_axes(&channels[..2], Context::Health, &AxisChoice::default()).is_err());
/// # Ok::<(), bodyvib_exposure::ExposureError>(())
/// ```
pub fn plan_axes(
    channels: &[String],
    context: Context,
    choice: &AxisChoice,
) -> Result<Vec<AxisSpec>, ExposureError> {
    let rules = context.axes();
    let axis_names: Vec<&str> = rules.iter().map(|r| r.axis).collect();
    let unknown_axis = |a: &str| ExposureError::NotAnAxis {
        axis: a.to_string(),
        context: context.name(),
        available: axis_names.clone(),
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
                        ExposureError::MoreColumnsThanAxes {
                            axes: axis_names.clone(),
                        }
                    })?;
                    next_axis += 1;
                    (a.to_string(), column(item)?)
                }
                None if positional => {
                    if next_channel >= channels.len() {
                        return Err(ExposureError::MoreAxesThanChannels(channels.len()));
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
                return Err(ExposureError::AxisTwice(axis));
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
                    (axis_names.iter().take(3))
                        .enumerate()
                        .map(|(i, a)| (a.to_string(), i)),
                ),
                _ => {
                    return Err(ExposureError::AmbiguousColumns {
                        columns: channels.to_vec(),
                        positional,
                    });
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
    /// Threads for one long record (1, the default: one pass). With more,
    /// [`evaluate`] reads stretches of the record side by side when it can
    /// be read from any sample (WAV, memory), is long enough, and no trace
    /// is kept; each stretch is filtered from rest well before it starts, so
    /// the results agree with one pass to rounding (`docs/exposure.md`, section 2).
    pub threads: usize,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            tau_s: crate::metrics::DEFAULT_TAU_S,
            spectrum: true,
            block: 1 << 16,
            trace_points: None,
            threads: 1,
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
    /// Mean of the unweighted signal (a DC-coupled record's gravity, say).
    pub unweighted_mean: f64,
    /// Peak |a| of the unweighted signal.
    pub unweighted_peak: f64,
    /// One-third-octave bands (empty unless asked for).
    pub spectrum: Vec<Band>,
    /// The weighted signal's trace, when asked for.
    pub trace: Option<crate::trace::Trace>,
}

/// Evaluates `axes` of `source`: in one pass, or in stretches on
/// [`EvalOptions::threads`] threads (a record read from any sample, not yet
/// read from, long enough, without a trace), each by its own reader, which
/// leaves `source` unread. `progress` is called after every block with the
/// source's progress (done, total), from this thread.
///
/// # Errors
/// [`ExposureError::BadTau`] for a τ that is not finite and positive,
/// [`ExposureError::WindowTooLong`] for a running window τ·fs of more than
/// 10⁸ samples; the error of
/// [`WeightingFilter::new`] for an axis whose weighting cannot be realised
/// at the source's rate ([`ExposureError::SampleRateTooLow`]…); any
/// error of [`Source::read`]; and [`ExposureError::Overflow`] for weighted
/// values too large to evaluate (about 1e77 and more), never a verdict.
///
/// # Panics
/// When an [`AxisSpec::channel`] is not a channel of `source`.
///
/// # Example
/// A record of three channels in memory, named like the axes: x a sine of
/// 1 m/s² r.m.s. at 1 Hz, where |Wd| = 1.011, and z one at 10^0.8 = 6.31 Hz,
/// where |Wk| = 1.054 (ISO 8041-1:2017 Annex B); y at rest. The vibration
/// total value is √((1.4·a_wx)² + a_wz²) (ISO 2631-1 Eq. 9).
/// ```
/// use bodyvib_exposure::context::{Context, total_value};
/// use bodyvib_exposure::evaluate::{AxisChoice, EvalOptions, evaluate, plan_axes};
/// use bodyvib_exposure::record::{MemorySource, Source};
/// let fs = 1000.0;
/// let sine = |f: f64| -> Vec<f64> {
///     (0..60_000)
///         .map(|k| 2f64.sqrt() * (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin())
///         .collect()
/// };
/// let mut record = MemorySource::new(fs, vec![
///     ("x".into(), sine(1.0)),
///     ("y".into(), vec![0.0; 60_000]),
///     ("z".into(), sine(10f64.powf(0.8))),
/// ])?;
/// let axes = plan_axes(record.channels(), Context::Health, &AxisChoice::default())?;
/// let options = EvalOptions { spectrum: false, ..EvalOptions::default() };
/// let r = evaluate(&mut record, &axes, &options, &mut |_, _| {})?;
/// let a_w: Vec<f64> = r.iter().map(|a| a.weighted.a_w).collect();
/// assert!((a_w[0] - 1.011).abs() < 0.01 && a_w[1] == 0.0 && (a_w[2] - 1.054).abs() < 0.005);
/// let a_v = total_value(r.iter().map(|a| (a.k, a.weighted.a_w)));
/// assert!((a_v - ((1.4f64 * 1.011).powi(2) + 1.054f64.powi(2)).sqrt()).abs() < 0.02);
/// # Ok::<(), bodyvib_exposure::ExposureError>(())
/// ```
pub fn evaluate(
    source: &mut dyn Source,
    axes: &[AxisSpec],
    options: &EvalOptions,
    progress: &mut dyn FnMut(u64, Option<u64>),
) -> Result<Vec<AxisResult>, ExposureError> {
    // Anything the stretches cannot state as one pass would (an error, an
    // overflow) is found by the pass itself.
    if let Some(results) = parts::evaluate_parts(&*source, axes, options, progress) {
        return Ok(results);
    }
    evaluate_with(source, axes, options, progress, &mut |_, _| Ok(()))
}

/// Takes each block of an axis's weighted signal: (axis index, samples).
pub type WeightedSink<'a> = dyn FnMut(usize, &[f64]) -> Result<(), ExposureError> + 'a;

/// As [`evaluate`], handing every block of each axis's frequency-weighted
/// signal (m/s² or rad/s², before the factor k) to `weighted` as
/// (axis index, samples), in order, as it is computed.
///
/// # Errors
/// As [`evaluate`], and the first error `weighted` returns, which ends the
/// pass.
///
/// # Panics
/// As [`evaluate`].
///
/// # Example
/// The weighted signal is every sample of the input, in order: its r.m.s.
/// is a_w (here a sine of 1 m/s² r.m.s. at 6.31 Hz, |Wk| = 1.054).
/// ```
/// use bodyvib_exposure::context::Context;
/// use bodyvib_exposure::evaluate::{AxisChoice, EvalOptions, evaluate_with, plan_axes};
/// use bodyvib_exposure::record::{MemorySource, Source};
/// let fs = 1000.0;
/// let z: Vec<f64> = (0..30_000)
///     .map(|k| 2f64.sqrt() * (2.0 * std::f64::consts::PI * 10f64.powf(0.8) * k as f64 / fs).sin())
///     .collect();
/// let mut record = MemorySource::new(fs, vec![("z".into(), z)])?;
/// let axes = plan_axes(record.channels(), Context::Comfort, &AxisChoice::default())?;
/// let mut weighted = Vec::new();
/// let r = evaluate_with(&mut record, &axes, &EvalOptions::default(), &mut |_, _| {},
///     &mut |axis, block| {
///         assert_eq!(axis, 0);
///         weighted.extend_from_slice(block);
///         Ok(())
///     })?;
/// assert_eq!(weighted.len(), 30_000);
/// let rms = (weighted.iter().map(|v| v * v).sum::<f64>() / 30_000.0).sqrt();
/// assert!((rms - r[0].weighted.a_w).abs() < 1e-12);
/// assert!((rms - 1.054).abs() < 0.01);
/// # Ok::<(), bodyvib_exposure::ExposureError>(())
/// ```
pub fn evaluate_with(
    source: &mut dyn Source,
    axes: &[AxisSpec],
    options: &EvalOptions,
    progress: &mut dyn FnMut(u64, Option<u64>),
    sink: &mut WeightedSink<'_>,
) -> Result<Vec<AxisResult>, ExposureError> {
    let fs = source.fs_hz();
    if !(options.tau_s.is_finite() && options.tau_s > 0.0) {
        return Err(ExposureError::BadTau(options.tau_s));
    }
    // The linear running r.m.s. keeps τ·fs samples.
    if options.tau_s * fs > 1e8 {
        return Err(ExposureError::WindowTooLong(options.tau_s * fs));
    }
    let mut lanes = axes
        .iter()
        .map(|spec| Lane::new(spec, fs, options, 0))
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
    for (i, lane) in lanes.iter_mut().enumerate() {
        weighted.clear();
        lane.filter.finish(&mut weighted);
        sink(i, &weighted)?;
        lane.metrics.push(&weighted);
        if let Some(t) = &mut lane.trace {
            t.push(&weighted);
        }
    }
    lanes
        .into_iter()
        .map(|lane| lane.result(&names, fs))
        .collect()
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
