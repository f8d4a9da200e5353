//! One signal in memory evaluated as one axis of ISO 2631-1, without a
//! record file: the library call behind `bodyvib evaluate` for a signal a
//! program already holds (a simulated seat acceleration, a numpy array).

use crate::context::Context;
use crate::error::ExposureError;
use crate::evaluate::{AxisResult, AxisSpec, EvalOptions, evaluate};
use crate::record::Source;

/// An axis of ISO 2631-1 (basicentric coordinates).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Fore–aft.
    X,
    /// Lateral.
    Y,
    /// Vertical.
    Z,
    /// Roll.
    Rx,
    /// Pitch.
    Ry,
    /// Yaw.
    Rz,
}

impl Axis {
    /// The axis's name as in the contexts and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
            Axis::Rx => "rx",
            Axis::Ry => "ry",
            Axis::Rz => "rz",
        }
    }
}

/// A borrowed signal as a record of one channel.
struct Slice<'a> {
    fs: f64,
    x: &'a [f64],
    at: usize,
    name: [String; 1],
}

impl Source for Slice<'_> {
    fn fs_hz(&self) -> f64 {
        self.fs
    }
    fn channels(&self) -> &[String] {
        &self.name
    }
    fn read(&mut self, max: usize, out: &mut [Vec<f64>]) -> Result<usize, ExposureError> {
        let n = max.min(self.x.len() - self.at);
        for o in out.iter_mut() {
            o.clear();
        }
        if let Some(o) = out.first_mut() {
            for (k, &v) in self.x[self.at..self.at + n].iter().enumerate() {
                o.push(crate::record::finite(v, "signal", (self.at + k) as u64)?);
            }
        }
        self.at += n;
        Ok(n)
    }
    fn progress(&self) -> (u64, Option<u64>) {
        (self.at as u64, Some(self.x.len() as u64))
    }
}

/// Evaluates `x` (m/s², or rad/s² for a rotational axis), sampled at
/// `fs_hz`, as `axis` of `context`: its weighting and factor k, a_w, VDV,
/// MTVV and the rest of [`crate::metrics::Summary`] (no band spectrum; see
/// [`evaluate_signal_with`]).
///
/// # Errors
/// [`ExposureError::AxisNotInContext`], [`ExposureError::Empty`] for no
/// samples, [`ExposureError::NotFinite`] naming the sample, and a rate too
/// low for the weighting.
///
/// # Example
/// ```
/// use bodyvib_exposure::context::Context;
/// use bodyvib_exposure::signal::{Axis, evaluate_signal};
/// // 1 m/s² r.m.s. at 8 Hz, where Wk is close to one.
/// let x: Vec<f64> = (0..60_000)
///     .map(|k| 2f64.sqrt() * (2.0 * std::f64::consts::PI * 8.0 * k as f64 / 1000.0).sin())
///     .collect();
/// let z = evaluate_signal(1000.0, &x, Axis::Z, Context::Health)?;
/// assert!((z.weighted.a_w - 1.0).abs() < 0.1);
/// # Ok::<(), bodyvib_exposure::ExposureError>(())
/// ```
pub fn evaluate_signal(
    fs_hz: f64,
    x: &[f64],
    axis: Axis,
    context: Context,
) -> Result<AxisResult, ExposureError> {
    let options = EvalOptions {
        spectrum: false,
        ..EvalOptions::default()
    };
    evaluate_signal_with(fs_hz, x, axis, context, &options)
}

/// As [`evaluate_signal`] with `options` (τ, band spectrum, trace).
///
/// # Errors
/// As [`evaluate_signal`].
pub fn evaluate_signal_with(
    fs_hz: f64,
    x: &[f64],
    axis: Axis,
    context: Context,
    options: &EvalOptions,
) -> Result<AxisResult, ExposureError> {
    let rule = context
        .axis(axis.name())
        .ok_or_else(|| ExposureError::AxisNotInContext {
            axis: axis.name(),
            context: context.name(),
            available: context.axes().iter().map(|r| r.axis).collect(),
        })?;
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return Err(ExposureError::BadSampleRate(fs_hz));
    }
    if x.is_empty() {
        return Err(ExposureError::Empty);
    }
    let spec = AxisSpec {
        channel: 0,
        axis: axis.name().to_string(),
        weighting: rule.weighting,
        k: rule.k,
    };
    let mut source = Slice {
        fs: fs_hz,
        x,
        at: 0,
        name: ["signal".to_string()],
    };
    let mut results = evaluate(&mut source, &[spec], options, &mut |_, _| {})?;
    results.pop().ok_or(ExposureError::Empty)
}
