//! ISO 2631-1 evaluation quantities of one weighted signal, accumulated
//! sample by sample in constant memory.
//!
//! - a_w = (1/T ∫ a_w² dt)^½, the basic method (clause 6.1);
//! - running r.m.s. with linear integration (Eq. 2) over the last τ seconds
//!   and with exponential integration (Eq. 3), τ = 1 s by default; MTVV is the
//!   maximum of the linear one (Eq. 4), `mtvv_exponential` of the other;
//! - VDV = (∫ a_w⁴ dt)^¼ (Eq. 5); MSDV = (∫ a_w² dt)^½ (Annex D, with Wf);
//! - peak |a_w| and crest factor peak / a_w (clause 6.2.1).
//!
//! The record is taken to be at rest before its first sample, so a window
//! that reaches back past the start is filled with zeros; for records longer
//! than τ this changes nothing (a partial window never exceeds the first full
//! one), and for shorter records MTVV is (1/τ ∫ a_w² dt)^½ over the record.

/// Sum with Neumaier's compensation: hours of samples at kHz rates add up
/// without the O(n·ε) drift of a plain sum.
#[derive(Debug, Clone, Copy, Default)]
struct Sum {
    sum: f64,
    c: f64,
}

impl Sum {
    #[inline]
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.c += (self.sum - t) + x;
        } else {
            self.c += (x - t) + self.sum;
        }
        self.sum = t;
    }

    fn value(&self) -> f64 {
        self.sum + self.c
    }

    fn merge(&mut self, other: Sum) {
        self.add(other.sum);
        self.c += other.c;
    }
}

/// Where in `block` the sum of fourth powers, from `before`, stops being
/// finite (its last sample if only the lanes' order made it so).
fn first_overflow(block: &[f64], before: f64) -> u64 {
    let mut s = before;
    for (i, &a) in block.iter().enumerate() {
        s += a * a * a * a;
        if !s.is_finite() {
            return i as u64;
        }
    }
    block.len().saturating_sub(1) as u64
}

/// Samples summed in plain arithmetic before the compensated sum takes over.
const BLOCK: usize = 4096;

/// Integration time of the running r.m.s. that ISO 2631-1 recommends (s).
pub const DEFAULT_TAU_S: f64 = 1.0;

/// Streaming accumulator of the evaluation quantities of a weighted signal.
#[derive(Debug, Clone)]
pub struct Metrics {
    fs: f64,
    tau: f64,
    n: u64,
    sum2: Sum,
    sum4: Sum,
    peak: f64,
    peak_at: u64,
    /// Squares of the last τ·fs samples (the linear running window).
    ring: Vec<f64>,
    pos: usize,
    window: f64,
    max_window: f64,
    max_window_at: u64,
    /// Exponential running mean square (times τ), its decay per sample and
    /// the weight of a new square, τ(1 − decay): the exact integral of
    /// Eq. 3 with a² held over each sample interval.
    exp: f64,
    decay: f64,
    gain: f64,
    max_exp: f64,
    /// 1-based sample where the fourth powers overflowed.
    overflow_at: Option<u64>,
}

/// The quantities of one weighted signal (m/s², s; rad/s² for rotations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Samples.
    pub samples: u64,
    /// Record duration (s) = samples / fs.
    pub duration_s: f64,
    /// Integration time τ of the running r.m.s. (s).
    pub tau_s: f64,
    /// Weighted r.m.s. a_w.
    pub a_w: f64,
    /// Vibration dose value (m/s^1.75).
    pub vdv: f64,
    /// Motion sickness dose value (m/s^1.5), meaningful with Wf.
    pub msdv: f64,
    /// Maximum transient vibration value: the largest linear running r.m.s.
    pub mtvv: f64,
    /// Time (s) at the end of the window of the MTVV.
    pub mtvv_time_s: f64,
    /// The largest exponential running r.m.s.
    pub mtvv_exponential: f64,
    /// Largest |a_w|.
    pub peak: f64,
    /// Time (s) of the peak.
    pub peak_time_s: f64,
    /// Peak / a_w.
    pub crest_factor: f64,
    /// MTVV / a_w (the basic method may underestimate above 1.5).
    pub mtvv_ratio: f64,
    /// VDV / (a_w·T^¼) (the basic method may underestimate above 1.75).
    pub vdv_ratio: f64,
}

/// Thresholds of ISO 2631-1 clause 6.3.3 above which the basic method may
/// underestimate the effects of vibration.
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// MTVV / a_w threshold (Eq. 6).
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// VDV / (a_w T^¼) threshold (Eq. 7).
pub const VDV_RATIO_LIMIT: f64 = 1.75;

impl Summary {
    /// The basic method (a_w) may underestimate: a crest factor above 9 or
    /// either ratio above its limit.
    pub fn basic_method_may_underestimate(&self) -> bool {
        self.crest_factor > CREST_FACTOR_LIMIT
            || self.mtvv_ratio > MTVV_RATIO_LIMIT
            || self.vdv_ratio > VDV_RATIO_LIMIT
    }
}

impl Metrics {
    /// An accumulator for samples at `fs_hz` with running-r.m.s. time `tau_s`.
    ///
    /// # Example
    /// A sine of amplitude A over whole cycles (5 Hz for 10 s at 1 kHz): the
    /// r.m.s. is A/√2, VDV = A·(3T/8)^¼ (ISO 2631-1 Eq. 5 with the mean of
    /// sin⁴ = 3/8), MSDV = A·√(T/2), the peak A, and every 1 s window holds
    /// whole cycles, so MTVV = A/√2 too.
    /// ```
    /// use bodyvib_exposure::metrics::Metrics;
    /// let (fs, a, t) = (1000.0, 2.0, 10.0);
    /// let x: Vec<f64> = (0..10_000)
    ///     .map(|k| a * (2.0 * std::f64::consts::PI * 5.0 * k as f64 / fs).sin())
    ///     .collect();
    /// let mut m = Metrics::new(fs, 1.0);
    /// for block in x.chunks(777) {
    ///     m.push(block);
    /// }
    /// let s = m.summary();
    /// let close = |x: f64, y: f64| (x - y).abs() < 1e-9 * y;
    /// assert_eq!((s.samples, s.duration_s), (10_000, t));
    /// assert!(close(s.a_w, a / 2f64.sqrt()));
    /// assert!(close(s.vdv, a * (3.0 * t / 8.0).powf(0.25)));
    /// assert!(close(s.msdv, a * (t / 2.0).sqrt()));
    /// assert!(close(s.peak, a) && close(s.crest_factor, 2f64.sqrt()));
    /// assert!(close(s.mtvv, a / 2f64.sqrt()));
    /// ```
    pub fn new(fs_hz: f64, tau_s: f64) -> Self {
        let len = ((tau_s * fs_hz).round() as usize).max(1);
        Metrics {
            fs: fs_hz,
            tau: tau_s,
            n: 0,
            sum2: Sum::default(),
            sum4: Sum::default(),
            peak: 0.0,
            peak_at: 0,
            ring: vec![0.0; len],
            pos: 0,
            window: 0.0,
            max_window: 0.0,
            max_window_at: 0,
            exp: 0.0,
            decay: (-1.0 / (tau_s * fs_hz)).exp(),
            gain: -tau_s * (-1.0 / (tau_s * fs_hz)).exp_m1(),
            max_exp: 0.0,
            overflow_at: None,
        }
    }

    /// The 1-based sample at which the sum of fourth powers (VDV) stopped
    /// being a finite number, if it did: weighted values of about 1e77 and
    /// more. Every quantity of these metrics is then void and must not
    /// become a verdict.
    pub fn overflow(&self) -> Option<u64> {
        self.overflow_at
    }

    /// Adds weighted samples.
    pub fn push(&mut self, samples: &[f64]) {
        // Blocks: the sums and the peak in independent lanes (they
        // vectorise), the running windows sample by sample.
        for block in samples.chunks(BLOCK) {
            let (mut s2, mut s4, mut peak) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
            let mut quads = block.chunks_exact(4);
            for q in &mut quads {
                for l in 0..4 {
                    let a2 = q[l] * q[l];
                    s2[l] += a2;
                    s4[l] += a2 * a2;
                    // Not f64::max: samples are finite, and this is one instruction.
                    let m = q[l].abs();
                    peak[l] = if m > peak[l] { m } else { peak[l] };
                }
            }
            for &a in quads.remainder() {
                s2[0] += a * a;
                s4[0] += a * a * a * a;
                let m = a.abs();
                peak[0] = if m > peak[0] { m } else { peak[0] };
            }
            let before = self.sum4.value();
            self.sum2.add((s2[0] + s2[1]) + (s2[2] + s2[3]));
            self.sum4.add((s4[0] + s4[1]) + (s4[2] + s4[3]));
            if self.overflow_at.is_none() && !self.sum4.value().is_finite() {
                self.overflow_at = Some(self.n + first_overflow(block, before) + 1);
            }
            let block_peak = peak.iter().fold(0.0f64, |m, &p| m.max(p));
            if block_peak > self.peak {
                self.peak = block_peak;
                let at = block
                    .iter()
                    .position(|a| a.abs() == block_peak)
                    .unwrap_or(0);
                self.peak_at = self.n + at as u64;
            }
            self.running(block);
            self.n += block.len() as u64;
        }
    }

    /// Metrics of a stretch of a record that starts at sample `first`
    /// (0-based): times are counted from the record's start.
    pub(crate) fn starting_at(fs_hz: f64, tau_s: f64, first: u64) -> Self {
        let mut m = Metrics::new(fs_hz, tau_s);
        m.n = first;
        m
    }

    /// Takes the samples just before a stretch into the running windows
    /// only: their sums, peak and maxima belong to the stretch before.
    pub(crate) fn warm(&mut self, samples: &[f64]) {
        for block in samples.chunks(BLOCK) {
            self.running(block);
            self.n += block.len() as u64;
        }
        (self.max_window, self.max_window_at, self.max_exp) = (0.0, 0, 0.0);
    }

    /// Appends the metrics of the stretch that follows this one (made by
    /// [`Self::starting_at`] where this one ends, warmed with this one's
    /// last samples). Maxima keep the first time they are reached, as one
    /// pass does. An overflow is each stretch's own: whether the record's
    /// sums overflow is [`Self::sums_finite`] of the result.
    pub(crate) fn merge(&mut self, later: Metrics) {
        self.sum2.merge(later.sum2);
        self.sum4.merge(later.sum4);
        if later.peak > self.peak {
            (self.peak, self.peak_at) = (later.peak, later.peak_at);
        }
        if later.max_window > self.max_window {
            (self.max_window, self.max_window_at) = (later.max_window, later.max_window_at);
        }
        self.max_exp = larger(self.max_exp, later.max_exp);
        self.overflow_at = self.overflow_at.or(later.overflow_at);
        (self.n, self.ring, self.pos, self.window, self.exp) =
            (later.n, later.ring, later.pos, later.window, later.exp);
    }

    /// True when the sums of squares and fourth powers are finite.
    pub(crate) fn sums_finite(&self) -> bool {
        self.sum2.value().is_finite() && self.sum4.value().is_finite()
    }

    /// The linear and exponential running mean squares over `block`.
    fn running(&mut self, block: &[f64]) {
        let ring = &mut self.ring[..];
        let len = ring.len();
        let mut pos = self.pos;
        let (mut window, mut max_window) = (self.window, self.max_window);
        let mut max_at = self.max_window_at;
        let mut rest = block;
        let mut done = 0u64;
        // Runs that do not wrap around the ring, so no index checks inside.
        while !rest.is_empty() {
            let k = (len - pos).min(rest.len());
            let (slots, new) = (&mut ring[pos..pos + k], &rest[..k]);
            // Eight samples a step: the changes' partial sums off the chain,
            // one addition a step on it.
            let i = k / 8 * 8;
            let steps = slots[..i].chunks_exact_mut(8).zip(new[..i].chunks_exact(8));
            for (step, (slots, new)) in steps.enumerate() {
                let mut d = [0.0f64; 8];
                for l in 0..8 {
                    let a2 = new[l] * new[l];
                    d[l] = a2 - slots[l];
                    slots[l] = a2;
                }
                let mut w = [0.0f64; 8];
                let mut partial = 0.0;
                for l in 0..8 {
                    partial += d[l];
                    w[l] = window + partial;
                }
                window = w[7];
                let top = w.iter().fold(f64::NEG_INFINITY, |m, &x| larger(m, x));
                if top > max_window {
                    // The first of the eight that reaches it.
                    let l = w.iter().position(|&x| x == top).unwrap_or(0);
                    max_window = top;
                    max_at = self.n + done + (8 * step + l) as u64;
                }
            }
            for (j, (slot, &a)) in slots[i..].iter_mut().zip(&new[i..]).enumerate() {
                let a2 = a * a;
                window += a2 - *slot;
                *slot = a2;
                if window > max_window {
                    max_window = window;
                    max_at = self.n + done + (i + j) as u64;
                }
            }
            pos += k;
            done += k as u64;
            rest = &rest[k..];
            if pos == len {
                pos = 0;
                // Re-add the window from scratch once per turn: no drift;
                // in eight lanes, not one addition's latency a slot.
                let mut lanes = [0.0f64; 8];
                let mut chunks = ring.chunks_exact(8);
                for c in &mut chunks {
                    for l in 0..8 {
                        lanes[l] += c[l];
                    }
                }
                window = chunks.remainder().iter().sum::<f64>() + lanes.iter().sum::<f64>();
            }
        }
        (self.pos, self.window, self.max_window, self.max_window_at) =
            (pos, window, max_window, max_at);
        // e_n = d e_{n−1} + g a_n², eight samples a step so that the chain
        // is one multiply–add in eight: e_{n+l} = d^{l+1} e_{n−1} + r_l with
        // r_l = Σ_{i≤l} d^{l−i} q_i, off the chain.
        let (d, g) = (self.decay, self.gain);
        let mut powers = [d; 8];
        for l in 1..8 {
            powers[l] = powers[l - 1] * d;
        }
        let (mut e, mut max_e) = (self.exp, self.max_exp);
        let mut steps = block.chunks_exact(8);
        for p in &mut steps {
            let mut r = [0.0f64; 8];
            let mut acc = 0.0;
            for l in 0..8 {
                acc = d * acc + g * p[l] * p[l];
                r[l] = acc;
            }
            let x: [f64; 8] = std::array::from_fn(|l| powers[l] * e + r[l]);
            e = x[7];
            let m = x.iter().fold(max_e, |m, &v| larger(m, v));
            max_e = m;
        }
        for &a in steps.remainder() {
            e = d * e + g * a * a;
            max_e = if e > max_e { e } else { max_e };
        }
        (self.exp, self.max_exp) = (e, max_e);
    }

    /// Samples so far.
    pub fn samples(&self) -> u64 {
        self.n
    }

    /// The quantities so far.
    pub fn summary(&self) -> Summary {
        let dt = 1.0 / self.fs;
        let duration = self.n as f64 * dt;
        let e2 = self.sum2.value() * dt;
        let rms = if self.n > 0 {
            (e2 / duration).sqrt()
        } else {
            0.0
        };
        let vdv = (self.sum4.value() * dt).sqrt().sqrt();
        let mtvv = (self.max_window / self.ring.len() as f64).sqrt();
        let mtvv_exp = (self.max_exp / self.tau).sqrt();
        let ratio = |x: f64, d: f64| if d > 0.0 { x / d } else { 0.0 };
        Summary {
            samples: self.n,
            duration_s: duration,
            tau_s: self.tau,
            a_w: rms,
            vdv,
            msdv: e2.sqrt(),
            mtvv,
            mtvv_time_s: (self.max_window_at + 1) as f64 * dt,
            mtvv_exponential: mtvv_exp,
            peak: self.peak,
            peak_time_s: self.peak_at as f64 * dt,
            crest_factor: ratio(self.peak, rms),
            mtvv_ratio: ratio(mtvv, rms),
            vdv_ratio: ratio(vdv, rms * duration.sqrt().sqrt()),
        }
    }
}

/// The larger of two finite values. Not f64::max, whose NaN rule costs
/// three instructions where this is one (the samples are finite).
#[inline(always)]
pub(crate) fn larger(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The running windows (four samples a step) against a plain
    /// sample-by-sample computation, in blocks of awkward sizes.
    #[test]
    fn running_windows_match_the_plain_recurrences() {
        let (fs, tau) = (100.0, 0.37);
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let a: Vec<f64> = (0..5_003)
            .map(|i| next() * (1.0 + (i as f64 / 700.0).sin()))
            .collect();
        let mut m = Metrics::new(fs, tau);
        let mut at = 0;
        for (k, len) in [1usize, 2, 3, 5, 7, 64, 1000, 4096]
            .iter()
            .cycle()
            .enumerate()
        {
            if at >= a.len() {
                break;
            }
            let end = (at + len + k % 3).min(a.len());
            m.push(&a[at..end]);
            at = end;
        }
        let len = (tau * fs).round() as usize;
        let (mut best, mut best_at) = (0.0f64, 0usize);
        let (d, g) = (
            (-1.0 / (tau * fs)).exp(),
            -tau * (-1.0 / (tau * fs)).exp_m1(),
        );
        let (mut e, mut best_e) = (0.0f64, 0.0f64);
        for n in 0..a.len() {
            let w: f64 = a[n.saturating_sub(len - 1)..=n].iter().map(|v| v * v).sum();
            if w > best * (1.0 + 1e-12) {
                (best, best_at) = (w, n);
            }
            e = d * e + g * a[n] * a[n];
            best_e = best_e.max(e);
        }
        let s = m.summary();
        assert!(
            (s.mtvv - (best / len as f64).sqrt()).abs() <= 1e-12 * s.mtvv,
            "{} vs {}",
            s.mtvv,
            (best / len as f64).sqrt()
        );
        // The time at the end of the window: after sample best_at.
        let t = (best_at + 1) as f64 / fs;
        assert!(
            (s.mtvv_time_s - t).abs() < 0.5 / fs,
            "{} vs {t}",
            s.mtvv_time_s
        );
        let exp = (best_e / tau).sqrt();
        assert!(
            (s.mtvv_exponential - exp).abs() <= 1e-12 * exp,
            "{} vs {exp}",
            s.mtvv_exponential
        );
    }

    #[test]
    fn constant_signal_closed_forms() {
        let fs = 100.0;
        let mut m = Metrics::new(fs, 1.0);
        m.push(&vec![2.0; 1000]);
        let s = m.summary();
        assert_eq!(s.samples, 1000);
        assert!((s.duration_s - 10.0).abs() < 1e-12);
        assert!((s.a_w - 2.0).abs() < 1e-12);
        assert!((s.vdv - (16.0f64 * 10.0).powf(0.25)).abs() < 1e-12);
        assert!((s.mtvv - 2.0).abs() < 1e-12);
        assert!((s.msdv - (4.0f64 * 10.0).sqrt()).abs() < 1e-12);
        // Exponential running mean square → a² (1 − e^{−t/τ}) → a² after 10 τ.
        assert!((s.mtvv_exponential - 2.0).abs() < 1e-4 * 2.0);
        assert!((s.crest_factor - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_shock_shows_in_mtvv_and_crest_factor() {
        let fs = 100.0;
        let mut m = Metrics::new(fs, 1.0);
        let mut x = vec![0.1; 6000];
        x[3000] = 10.0;
        m.push(&x);
        let s = m.summary();
        assert!((s.peak - 10.0).abs() < 1e-12 && (s.peak_time_s - 30.0).abs() < 1e-9);
        // The window holding the shock: (99·0.01 + 100)/100.
        assert!((s.mtvv - ((99.0 * 0.01 + 100.0) / 100.0f64).sqrt()).abs() < 1e-12);
        assert!(s.basic_method_may_underestimate());
    }

    #[test]
    fn short_records_use_a_zero_padded_window() {
        let mut m = Metrics::new(10.0, 1.0);
        m.push(&[1.0; 5]);
        let s = m.summary();
        assert!((s.mtvv - 0.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(Metrics::new(10.0, 1.0).summary().a_w, 0.0);
    }
}
