//! One-third-octave band spectrum (r.m.s. per band), from a Welch power
//! spectral density accumulated in constant memory.
//!
//! Bands are the base-10 third octaves of IEC 61260-1: exact centres
//! fc = 10^(n/10) Hz, edges fc·10^(±1/20), nominal labels 0.1 … 400 Hz. The
//! PSD uses Hann-windowed segments with 50 % overlap, long enough that the
//! lowest band holds at least three frequency bins; a band's mean square is
//! the PSD integrated between its edges (bins split at the edges). The
//! weighted spectrum weights the same PSD by |W(f)|², the weighting's exact
//! analog response. A band is reported only if it lies below 0.45·fs and
//! holds three bins or more.

use std::sync::Arc;

use realfft::{RealFftPlanner, RealToComplex};

use crate::weighting::Weighting;

/// Nominal centre frequencies (Hz) of the bands n = −10 … 26.
pub const NOMINAL: [f64; 37] = [
    0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0,
    5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0,
    200.0, 250.0, 315.0, 400.0,
];

/// Band index n of the first nominal band (0.1 Hz = 10^(−10/10)).
const FIRST_N: i32 = -10;

/// Longest segment (samples): 2^20, 8 MB of buffers.
const MAX_SEGMENT: usize = 1 << 20;

/// One band of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Nominal centre (Hz), e.g. 6.3.
    pub nominal_hz: f64,
    /// Exact centre 10^(n/10) (Hz).
    pub centre_hz: f64,
    /// R.m.s. of the unweighted signal in the band.
    pub rms: f64,
    /// R.m.s. of the weighted signal in the band.
    pub weighted_rms: f64,
}

/// Streaming Welch accumulator.
pub struct Spectrum {
    fs: f64,
    weighting: Weighting,
    len: usize,
    window: Vec<f64>,
    buffer: Vec<f64>,
    filled: usize,
    fft: Arc<dyn RealToComplex<f64>>,
    input: Vec<f64>,
    output: Vec<realfft::num_complex::Complex<f64>>,
    /// Σ |X_k|² over segments.
    power: Vec<f64>,
    segments: u64,
}

impl std::fmt::Debug for Spectrum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Spectrum")
            .field("fs", &self.fs)
            .field("segment", &self.len)
            .field("segments", &self.segments)
            .finish()
    }
}

impl Spectrum {
    /// An accumulator for samples at `fs_hz`; `weighting` gives the weighted spectrum.
    ///
    /// # Example
    /// A sine of 1 m/s² r.m.s. at 10^0.8 = 6.31 Hz lies in the 6.3 Hz band;
    /// weighted by Wk, 1.054 (ISO 8041-1:2017 Annex B).
    /// ```
    /// use bodyvib_exposure::Weighting;
    /// use bodyvib_exposure::spectrum::Spectrum;
    /// let fs = 400.0;
    /// let mut s = Spectrum::new(fs, Weighting::Wk);
    /// let x: Vec<f64> = (0..24_000)
    ///     .map(|k| 2f64.sqrt() * (2.0 * std::f64::consts::PI * 10f64.powf(0.8) * k as f64 / fs).sin())
    ///     .collect();
    /// s.push(&x);
    /// let bands = s.bands();
    /// let b = bands.iter().find(|b| b.nominal_hz == 6.3).unwrap();
    /// assert!((b.rms - 1.0).abs() < 0.01 && (b.weighted_rms - 1.054).abs() < 0.01, "{b:?}");
    /// let rest: f64 = bands.iter().filter(|b| b.nominal_hz != 6.3).map(|b| b.rms * b.rms).sum();
    /// assert!(rest.sqrt() < 0.01);
    /// ```
    pub fn new(fs_hz: f64, weighting: Weighting) -> Self {
        // Lowest band 0.1 Hz: width 0.1·(10^0.05 − 10^−0.05) ≈ 0.0231 Hz,
        // three bins of fs/len each.
        Self::with_segment(fs_hz, weighting, Self::segment_len_at(fs_hz))
    }

    /// The segment length at `fs_hz`: the lowest band (0.1 Hz, about
    /// 0.0231 Hz wide) holds three bins of fs/len.
    pub(crate) fn segment_len_at(fs_hz: f64) -> usize {
        let lowest = 10f64.powf(FIRST_N as f64 / 10.0);
        let width = lowest * (10f64.powf(0.05) - 10f64.powf(-0.05));
        ((3.0 * fs_hz / width).ceil() as usize)
            .next_power_of_two()
            .clamp(256, MAX_SEGMENT)
    }

    fn with_segment(fs_hz: f64, weighting: Weighting, len: usize) -> Self {
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(len);
        let window = (0..len)
            .map(|i| {
                let s = (std::f64::consts::PI * i as f64 / len as f64).sin();
                s * s
            })
            .collect();
        Spectrum {
            fs: fs_hz,
            weighting,
            len,
            window,
            buffer: vec![0.0; len],
            filled: 0,
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            fft,
            power: vec![0.0; len / 2 + 1],
            segments: 0,
        }
    }

    /// Adds unweighted samples.
    pub fn push(&mut self, mut samples: &[f64]) {
        while !samples.is_empty() {
            let take = (self.len - self.filled).min(samples.len());
            self.buffer[self.filled..self.filled + take].copy_from_slice(&samples[..take]);
            self.filled += take;
            samples = &samples[take..];
            if self.filled == self.len {
                self.segment(self.len);
                // 50 % overlap: keep the second half.
                self.buffer.copy_within(self.len / 2.., 0);
                self.filled = self.len / 2;
            }
        }
    }

    /// Transforms the first `used` samples of the buffer (windowed over
    /// `used`, zero-padded to the segment length) and adds their power.
    fn segment(&mut self, used: usize) {
        for i in 0..self.len {
            self.input[i] = if i < used {
                let s = (std::f64::consts::PI * i as f64 / used as f64).sin();
                self.buffer[i]
                    * if used == self.len {
                        self.window[i]
                    } else {
                        s * s
                    }
            } else {
                0.0
            };
        }
        if self.fft.process(&mut self.input, &mut self.output).is_err() {
            return;
        }
        for (p, x) in self.power.iter_mut().zip(&self.output) {
            *p += x.norm_sqr();
        }
        self.segments += 1;
    }

    /// Adds the segments of `later`, a spectrum of the same rate and
    /// weighting whose samples start where a segment of this one would.
    pub(crate) fn merge(&mut self, later: &Spectrum) {
        for (p, q) in self.power.iter_mut().zip(&later.power) {
            *p += q;
        }
        self.segments += later.segments;
    }

    /// The band spectrum. A record shorter than one segment is transformed
    /// whole (zero-padded), with its coarser resolution deciding the bands.
    pub fn bands(&mut self) -> Vec<Band> {
        let mut used_len = self.len;
        if self.segments == 0 {
            if self.filled < 16 {
                return Vec::new();
            }
            used_len = self.filled;
            self.segment(self.filled);
            self.filled = 0;
        }
        let df = self.fs / self.len as f64;
        let resolution = self.fs / used_len as f64;
        // One-sided PSD: 2|X|²/(fs·Σw²·segments); Σw² = 3/8·used for Hann.
        let norm = 2.0 / (self.fs * 0.375 * used_len as f64 * self.segments as f64);
        let psd: Vec<f64> = self.power.iter().map(|p| p * norm).collect();
        let mut out = Vec::new();
        for (i, &nominal) in NOMINAL.iter().enumerate() {
            let n = FIRST_N + i as i32;
            let centre = 10f64.powf(n as f64 / 10.0);
            let (lo, hi) = (centre * 10f64.powf(-0.05), centre * 10f64.powf(0.05));
            if hi > 0.45 * self.fs || hi - lo < 3.0 * resolution {
                continue;
            }
            let (mut ms, mut wms) = (0.0, 0.0);
            let first = ((lo / df) - 0.5).floor().max(0.0) as usize;
            let last = (((hi / df) + 0.5).ceil() as usize).min(psd.len() - 1);
            for (k, p) in psd.iter().enumerate().take(last + 1).skip(first) {
                let f = k as f64 * df;
                let overlap = ((f + df / 2.0).min(hi) - (f - df / 2.0).max(lo)).max(0.0);
                if overlap > 0.0 {
                    let e = p * overlap;
                    ms += e;
                    wms += e * self.weighting.response(f).norm_sqr();
                }
            }
            out.push(Band {
                nominal_hz: nominal,
                centre_hz: centre,
                rms: ms.sqrt(),
                weighted_rms: wms.sqrt(),
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_lands_in_its_band() {
        let fs = 200.0;
        let f = 6.3;
        let mut s = Spectrum::new(fs, Weighting::Wk);
        let x: Vec<f64> = (0..(fs as usize * 600))
            .map(|i| 2.0 * (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin())
            .collect();
        s.push(&x);
        let bands = s.bands();
        let b = bands.iter().find(|b| b.nominal_hz == 6.3).unwrap();
        assert!((b.rms - 2.0 / 2f64.sqrt()).abs() < 0.01 * 1.414, "{b:?}");
        assert!((b.weighted_rms / b.rms - Weighting::Wk.response(f).norm()).abs() < 0.01);
        let others: f64 = bands
            .iter()
            .filter(|b| b.nominal_hz != 6.3)
            .map(|b| b.rms * b.rms)
            .sum();
        assert!(others.sqrt() < 0.02, "leakage {}", others.sqrt());
        // 0.45·fs = 90 Hz: the 80 Hz band (edge 89.1 Hz) is the last.
        assert_eq!(bands.last().unwrap().nominal_hz, 80.0);
    }
}
