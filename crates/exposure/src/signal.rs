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
    fn total_samples(&self) -> Option<u64> {
        Some(self.x.len() as u64)
    }
    fn part(&self, start: u64, end: u64) -> Option<Result<Box<dyn Source + '_>, ExposureError>> {
        let end = (end as usize).min(self.x.len());
        Some(Ok(Box::new(Slice {
            fs: self.fs,
            x: &self.x[..end],
            at: (start as usize).min(end),
            name: self.name.clone(),
        })))
    }
}

/// Evaluates `x` (m/s², or rad/s² for a rotational axis), sampled at
/// `fs_hz`, as `axis` of `context`: its weighting and factor k, a_w, VDV,
/// MTVV and the rest of [`crate::metrics::Summary`] (no band spectrum; see
/// [`evaluate_signal_with`]).
///
/// # Errors
/// [`ExposureError::AxisNotInContext`] when `context` does not weight
/// `axis`; [`ExposureError::BadSampleRate`] for a rate that is not finite
/// and positive; [`ExposureError::Empty`] for no samples;
/// [`ExposureError::SampleRateTooLow`] for a rate below twice the
/// weighting's upper corner; [`ExposureError::NotFinite`] for the first
/// sample that is NaN or infinite; [`ExposureError::Overflow`] for weighted
/// values too large to evaluate.
///
/// # Example
/// A sine of 1 m/s² r.m.s. at 10^0.8 = 6.31 Hz, where |Wk| = 1.054
/// (ISO 8041-1:2017 Annex B), for 60 s at 1 kHz. For any steady sine
/// VDV = a_w·(1.5 T)^¼ (the mean of sin⁴ is 3/8, that of sin² 1/2).
/// ```
/// use bodyvib_exposure::context::Context;
/// use bodyvib_exposure::signal::{Axis, evaluate_signal};
/// use bodyvib_exposure::Weighting;
/// let (fs, f) = (1000.0, 10f64.powf(0.8));
/// let x: Vec<f64> = (0..60_000)
///     .map(|k| 2f64.sqrt() * (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin())
///     .collect();
/// let z = evaluate_signal(fs, &x, Axis::Z, Context::Health)?;
/// assert_eq!((z.weighting, z.k), (Weighting::Wk, 1.0));
/// let s = z.weighted;
/// assert!((s.a_w - 1.054).abs() < 0.005, "{}", s.a_w);
/// assert!((s.vdv / (s.a_w * (1.5 * 60.0f64).powf(0.25)) - 1.0).abs() < 0.005);
/// // Crest factor (√2 once settled), MTVV/a_w (1) and VDV/(a_w T^¼) are all
/// // far below ISO 2631-1's limits of 9, 1.5 and 1.75: a_w says it all.
/// assert!(!s.basic_method_may_underestimate());
/// assert!((z.unweighted_rms - 1.0).abs() < 1e-3);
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
///
/// # Example
/// The fore-aft axis for health: Wd and k = 1.4 (ISO 2631-1 7.2.3). A sine
/// of 1 m/s² r.m.s. at 1 Hz, where |Wd| = 1.011 (ISO 8041-1 Annex B), with
/// its one-third-octave spectrum: all of it in the 1 Hz band.
/// ```
/// use bodyvib_exposure::context::Context;
/// use bodyvib_exposure::evaluate::EvalOptions;
/// use bodyvib_exposure::signal::{Axis, evaluate_signal_with};
/// let fs = 1000.0;
/// let x: Vec<f64> = (0..60_000)
///     .map(|k| 2f64.sqrt() * (2.0 * std::f64::consts::PI * k as f64 / fs).sin())
///     .collect();
/// let options = EvalOptions { spectrum: true, ..EvalOptions::default() };
/// let r = evaluate_signal_with(fs, &x, Axis::X, Context::Health, &options)?;
/// assert_eq!(r.k, 1.4);
/// assert!((r.weighted.a_w - 1.011).abs() < 0.01, "{}", r.weighted.a_w);
/// let band = r.spectrum.iter().find(|b| b.nominal_hz == 1.0).unwrap();
/// assert!((band.rms - 1.0).abs() < 0.01 && (band.weighted_rms - 1.011).abs() < 0.01);
/// // A rotational axis is not part of the health context.
/// assert!(evaluate_signal_with(fs, &x, Axis::Rx, Context::Health, &options).is_err());
/// # Ok::<(), bodyvib_exposure::ExposureError>(())
/// ```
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
