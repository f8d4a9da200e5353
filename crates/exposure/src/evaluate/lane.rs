//! One axis of a pass: its filter, its quantities, its unweighted sums,
//! spectrum and trace; how two stretches' lanes are joined.

use super::{AxisResult, AxisSpec, EvalOptions};
use crate::error::ExposureError;
use crate::metrics::{Metrics, larger};
use crate::spectrum::Spectrum;
use crate::trace::Trace;
use crate::weighting::WeightingFilter;

/// Mean, mean square and peak of the unweighted signal.
#[derive(Default)]
pub(super) struct Plain {
    n: u64,
    sum: f64,
    sum2: f64,
    peak: f64,
}

impl Plain {
    pub(super) fn push(&mut self, x: &[f64]) {
        // Per block in plain arithmetic, then added: blocks are ≤ 2^16
        // samples. Eight independent lanes, so that the sum vectorises and
        // is not one addition's latency a sample.
        let (mut s, mut p, mut m) = ([0.0f64; 8], [self.peak; 8], [0.0f64; 8]);
        let mut chunks = x.chunks_exact(8);
        for c in &mut chunks {
            for l in 0..8 {
                m[l] += c[l];
                s[l] += c[l] * c[l];
                p[l] = larger(p[l], c[l].abs());
            }
        }
        for &v in chunks.remainder() {
            m[0] += v;
            s[0] += v * v;
            p[0] = larger(p[0], v.abs());
        }
        self.sum2 += s.iter().sum::<f64>();
        self.sum += m.iter().sum::<f64>();
        self.peak = p.iter().fold(0.0f64, |m, &v| larger(m, v));
        self.n += x.len() as u64;
    }

    fn merge(&mut self, later: &Plain) {
        self.n += later.n;
        self.sum += later.sum;
        self.sum2 += later.sum2;
        self.peak = larger(self.peak, later.peak);
    }

    fn mean_square(&self) -> (f64, f64) {
        if self.n == 0 {
            return (0.0, 0.0);
        }
        (self.sum / self.n as f64, self.sum2 / self.n as f64)
    }
}

/// One axis in a pass over the record, or over a stretch of it.
pub(super) struct Lane {
    pub(super) spec: AxisSpec,
    pub(super) filter: WeightingFilter,
    pub(super) metrics: Metrics,
    pub(super) raw: Plain,
    pub(super) spectrum: Option<Spectrum>,
    pub(super) trace: Option<Trace>,
}

impl Lane {
    /// A lane whose first weighted sample is sample `first` of the record.
    pub(super) fn new(
        spec: &AxisSpec,
        fs: f64,
        options: &EvalOptions,
        first: u64,
    ) -> Result<Lane, ExposureError> {
        Ok(Lane {
            filter: spec.weighting.digital(fs)?,
            metrics: Metrics::starting_at(fs, options.tau_s, first),
            raw: Plain::default(),
            spectrum: options.spectrum.then(|| Spectrum::new(fs, spec.weighting)),
            trace: options
                .trace_points
                .map(|p| Trace::new(p, fs, options.tau_s)),
            spec: spec.clone(),
        })
    }

    /// Appends the lane of the stretch that follows this one's (traces are
    /// not joined: a pass that keeps one is not split).
    pub(super) fn merge(&mut self, later: Lane) {
        self.metrics.merge(later.metrics);
        self.raw.merge(&later.raw);
        if let (Some(s), Some(l)) = (&mut self.spectrum, &later.spectrum) {
            s.merge(l);
        }
    }

    /// True when nothing overflowed: the sums could be stated.
    pub(super) fn finite(&self) -> bool {
        self.metrics.overflow().is_none() && self.metrics.sums_finite()
    }

    /// The axis's result, `names` the record's channels.
    ///
    /// # Errors
    /// [`ExposureError::Overflow`] for weighted values too large to sum.
    pub(super) fn result(mut self, names: &[String], fs: f64) -> Result<AxisResult, ExposureError> {
        // Overflowed sums are no measurement: never a verdict.
        if let Some(sample) = self.metrics.overflow() {
            return Err(ExposureError::Overflow {
                channel: names[self.spec.channel].clone(),
                sample,
            });
        }
        let (mean, mean_square) = self.raw.mean_square();
        Ok(AxisResult {
            channel: names[self.spec.channel].clone(),
            axis: self.spec.axis,
            weighting: self.spec.weighting,
            k: self.spec.k,
            fs_hz: fs,
            weighted: self.metrics.summary(),
            unweighted_rms: mean_square.sqrt(),
            unweighted_mean: mean,
            unweighted_peak: self.raw.peak,
            spectrum: self
                .spectrum
                .as_mut()
                .map(Spectrum::bands)
                .unwrap_or_default(),
            trace: self.trace,
        })
    }
}
