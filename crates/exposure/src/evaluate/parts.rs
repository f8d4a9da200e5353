//! One long record evaluated in stretches, side by side on several threads.
//!
//! A weighting filter is linear and stable: started from rest
//! [`Weighting::settling_time_s`](crate::Weighting::settling_time_s) before a
//! stretch, its state where the stretch starts differs from one pass's by
//! 10⁻²⁰ of that state. The running r.m.s. values are warmed the same way:
//! the linear one holds the last τ, and the exponential one forgets where
//! it started as e^{−t/τ}, to 10⁻²⁰ in τ·ln 10²⁰. So each stretch reads
//! W = t_settle + τ·ln 10²⁰ before it (72 s for Wk, τ = 1 s), passes those
//! samples through its filter and running windows only, and then takes its
//! own samples into every sum and maximum. Stretches end where a spectrum
//! segment starts (every half segment), so each segment is taken whole by
//! the stretch it starts in, which reads half a segment past its end. Sums
//! add and maxima keep the first of equal values, so the results agree
//! with one pass to rounding.
//!
//! Anything a stretch cannot state as one pass would, such as an error on
//! reading or sums that overflow, leaves the record to the one pass, which
//! then reports it exactly.

use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use super::lane::Lane;
use super::{AxisResult, AxisSpec, EvalOptions};
use crate::error::ExposureError;
use crate::record::Source;
use crate::spectrum::Spectrum;

/// At most this many stretches (threads).
const MAX_PARTS: u64 = 64;
/// A stretch holds at least this many samples…
const MIN_PART_SAMPLES: u64 = 1 << 18;
/// …and at least this many times its warm-up, so that the warm-up costs an
/// eighth of the work at most.
const WARM_SHARE: u64 = 8;

/// Where one stretch reads and what it takes (sample indices of the record).
#[derive(Debug, Clone, PartialEq)]
struct Stretch {
    /// Samples read: the warm-up, its own, and what its filter's look-ahead
    /// and its last spectrum segments need after its end.
    read: Range<u64>,
    /// Samples whose weighted values and sums are this stretch's.
    own: Range<u64>,
    /// End of the samples its spectrum takes (from `own.start`).
    spectrum_end: u64,
    /// The record's last stretch: its filter is finished at the end.
    last: bool,
}

/// The stretches of a record of `n` samples at `fs` Hz, or `None` when it
/// is read in one pass.
fn plan(n: u64, fs: f64, axes: &[AxisSpec], options: &EvalOptions) -> Option<Vec<Stretch>> {
    if options.threads < 2 || options.trace_points.is_some() || axes.is_empty() {
        return None;
    }
    let settle = (axes.iter())
        .map(|a| a.weighting.settling_time_s())
        .fold(0.0, f64::max);
    let warm = ((settle + 1e20f64.ln() * options.tau_s) * fs).ceil();
    if !(warm.is_finite() && warm < n as f64) {
        return None;
    }
    let warm = warm as u64;
    let hop = if options.spectrum {
        (Spectrum::segment_len_at(fs) / 2) as u64
    } else {
        1
    };
    let min_part = (WARM_SHARE * warm).max(4 * hop).max(MIN_PART_SAMPLES);
    let parts = (n / min_part).min(options.threads as u64).min(MAX_PARTS);
    if parts < 2 {
        return None;
    }
    let start = |k: u64| k * (n / parts) / hop * hop;
    Some(
        (0..parts)
            .map(|k| {
                let last = k + 1 == parts;
                let own = start(k)..if last { n } else { start(k + 1) };
                let spectrum_end = match (last, options.spectrum) {
                    (true, _) => n,
                    (false, true) => (own.end + hop).min(n),
                    (false, false) => own.end,
                };
                let read_end = if last {
                    n
                } else {
                    (own.end + 2).max(spectrum_end).min(n)
                };
                Stretch {
                    read: own.start.saturating_sub(warm)..read_end,
                    own,
                    spectrum_end,
                    last,
                }
            })
            .collect(),
    )
}

/// The part of a block of samples `at..at + len` that lies in `range`.
fn within(range: &Range<u64>, at: u64, len: usize) -> Range<usize> {
    let end = at + len as u64;
    let lo = range.start.clamp(at, end) - at;
    let hi = range.end.clamp(at, end) - at;
    lo as usize..hi.max(lo) as usize
}

/// One stretch's lanes, from its own reader; `done` counts the samples
/// taken by every stretch, and `report` is called after each block.
fn run(
    mut source: Box<dyn Source + '_>,
    stretch: &Stretch,
    axes: &[AxisSpec],
    options: &EvalOptions,
    done: &AtomicU64,
    report: &mut dyn FnMut(),
) -> Result<Vec<Lane>, ExposureError> {
    let fs = source.fs_hz();
    let mut lanes = (axes.iter())
        .map(|spec| Lane::new(spec, fs, options, stretch.read.start))
        .collect::<Result<Vec<_>, ExposureError>>()?;
    let filtered = stretch.read.start..if stretch.last {
        stretch.own.end
    } else {
        stretch.own.end + 2
    };
    let spectrum = stretch.own.start..stretch.spectrum_end;
    let mut blocks = vec![Vec::new(); source.channels().len()];
    let mut weighted = Vec::with_capacity(options.block);
    // The index of the block's first sample, and of the next weighted one.
    let (mut at, mut out_at) = (stretch.read.start, stretch.read.start);
    loop {
        let m = source.read(options.block, &mut blocks)?;
        if m == 0 {
            break;
        }
        let own = within(&stretch.own, at, m);
        let (to_filter, to_spectrum) = (within(&filtered, at, m), within(&spectrum, at, m));
        let mut produced = 0;
        for lane in &mut lanes {
            let input = &blocks[lane.spec.channel];
            weighted.clear();
            lane.filter
                .process(&input[to_filter.clone()], &mut weighted);
            produced = weighted.len();
            let split = (stretch.own.start.saturating_sub(out_at) as usize).min(produced);
            if split > 0 {
                lane.metrics.warm(&weighted[..split]);
            }
            lane.metrics.push(&weighted[split..]);
            lane.raw.push(&input[own.clone()]);
            if let Some(s) = &mut lane.spectrum {
                s.push(&input[to_spectrum.clone()]);
            }
        }
        out_at += produced as u64;
        at += m as u64;
        done.fetch_add(own.len() as u64, Ordering::Relaxed);
        report();
    }
    if at != stretch.read.end {
        return Err(ExposureError::Io(format!(
            "a stretch of the record ended at sample {at}, not {}",
            stretch.read.end
        )));
    }
    if stretch.last {
        for lane in &mut lanes {
            weighted.clear();
            lane.filter.finish(&mut weighted);
            lane.metrics.push(&weighted);
        }
    }
    Ok(lanes)
}

/// The evaluation of `axes` of `source` in stretches on
/// [`EvalOptions::threads`] threads, or `None` when the record is to be
/// read in one pass: it cannot be read from any sample, has been read from
/// already, is too short, keeps a trace, or a stretch met anything (an
/// error, an overflow) that the one pass reports. `source` itself is not
/// read.
pub(super) fn evaluate_parts(
    source: &dyn Source,
    axes: &[AxisSpec],
    options: &EvalOptions,
    progress: &mut dyn FnMut(u64, Option<u64>),
) -> Option<Vec<AxisResult>> {
    let (n, fs) = (source.total_samples()?, source.fs_hz());
    // Stretches read the whole record: a source already read from is left
    // to the one pass, which goes on from where it is.
    if source.progress().0 != 0 {
        return None;
    }
    if !(options.tau_s.is_finite() && options.tau_s > 0.0 && options.tau_s * fs <= 1e8) {
        return None;
    }
    let stretches = plan(n, fs, axes, options)?;
    let readers = (stretches.iter())
        .map(|s| source.part(s.read.start, s.read.end))
        .collect::<Option<Vec<_>>>()?
        .into_iter()
        .collect::<Result<Vec<_>, ExposureError>>()
        .ok()?;
    let done = AtomicU64::new(0);
    let outcome: Vec<Option<Vec<Lane>>> = std::thread::scope(|scope| {
        let done = &done;
        let mut readers = readers.into_iter();
        let first = readers.next()?;
        let handles: Vec<_> = (readers.zip(&stretches[1..]))
            .map(|(reader, stretch)| {
                scope.spawn(move || run(reader, stretch, axes, options, done, &mut || {}).ok())
            })
            .collect();
        // The first stretch here, so that progress is reported from this thread.
        let mut report = || progress(done.load(Ordering::Relaxed), Some(n));
        let mut lanes = vec![run(first, &stretches[0], axes, options, done, &mut report).ok()];
        lanes.extend(handles.into_iter().map(|h| h.join().ok().flatten()));
        Some(lanes)
    })?;
    let mut outcome = outcome.into_iter();
    let mut lanes = outcome.next()??;
    for later in outcome {
        for (lane, next) in lanes.iter_mut().zip(later?) {
            lane.merge(next);
        }
    }
    if !lanes.iter().all(Lane::finite) {
        return None;
    }
    progress(n, Some(n));
    let names = source.channels();
    lanes
        .into_iter()
        .map(|l| l.result(names, fs).ok())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Weighting;

    fn z(weighting: Weighting) -> Vec<AxisSpec> {
        vec![AxisSpec {
            channel: 0,
            axis: "z".into(),
            weighting,
            k: 1.0,
        }]
    }

    #[test]
    fn stretches_tile_the_record_on_segment_starts() {
        let options = EvalOptions {
            threads: 3,
            ..EvalOptions::default()
        };
        let n = 3_600_000;
        let s = plan(n, 1000.0, &z(Weighting::Wk), &options).unwrap();
        assert_eq!(s.len(), 3);
        let hop = (Spectrum::segment_len_at(1000.0) / 2) as u64;
        assert_eq!(hop, 65_536);
        // Wk: 26 s to settle, 46 s for the exponential window: 72 s.
        let warm = ((Weighting::Wk.settling_time_s() + 1e20f64.ln()) * 1000.0).ceil() as u64;
        assert!((71_500..72_500).contains(&warm), "{warm}");
        assert_eq!((s[0].own.start, s[2].own.end), (0, n));
        for (a, b) in s.iter().zip(&s[1..]) {
            assert_eq!(a.own.end, b.own.start);
            assert_eq!(b.own.start % hop, 0);
            assert_eq!(b.read.start, b.own.start - warm);
            assert_eq!(a.spectrum_end, a.own.end + hop);
            assert_eq!(a.read.end, a.spectrum_end);
        }
        assert!(s[2].last && !s[1].last && s[2].read.end == n);
        // Without the spectrum, a stretch reads two samples past its end
        // (the equaliser's look-ahead).
        let plain = EvalOptions {
            spectrum: false,
            ..options
        };
        let s = plan(n, 1000.0, &z(Weighting::Wk), &plain).unwrap();
        assert_eq!(s[0].read.end, s[0].own.end + 2);
    }

    #[test]
    fn short_records_traces_and_one_thread_take_one_pass() {
        let options = EvalOptions {
            threads: 2,
            ..EvalOptions::default()
        };
        let wk = z(Weighting::Wk);
        // Two stretches of eight warm-ups each: 2 · 8 · 72 s at 1 kHz.
        assert!(plan(1_100_000, 1000.0, &wk, &options).is_none());
        assert!(plan(1_200_000, 1000.0, &wk, &options).is_some());
        // Wf settles in 130 s: the same record is too short for it.
        assert!(plan(1_200_000, 1000.0, &z(Weighting::Wf), &options).is_none());
        let traced = EvalOptions {
            trace_points: Some(100),
            ..options
        };
        assert!(plan(3_600_000, 1000.0, &wk, &traced).is_none());
        let one = EvalOptions {
            threads: 1,
            ..options
        };
        assert!(plan(3_600_000, 1000.0, &wk, &one).is_none());
    }
}
