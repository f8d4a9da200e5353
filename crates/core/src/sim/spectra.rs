//! Spectra of simulated (or measured) signals by Welch's method, in
//! constant memory: segments of L samples with a Hann window, overlapped by
//! half, each channel's auto-spectrum and its cross-spectrum with a
//! reference channel averaged over the segments (Welch 1967; Bendat &
//! Piersol, *Random Data*, 4th ed., 2010, §11.5–11.6).
//!
//! One-sided PSD G_xx(f_k) = 2 ⟨|X_k|²⟩ / (fs Σw²) (not doubled at 0 and
//! fs/2), cross-spectrum G_rx = 2 ⟨R_k* X_k⟩ / (fs Σw²). From them the H1
//! estimate of the transmissibility from the reference r to channel x,
//! H1 = G_rx / G_rr, and the coherence γ² = |G_rx|² / (G_rr G_xx), which is
//! one where x is a linear response of r alone and falls with noise,
//! leakage and other inputs.

use std::sync::Arc;

use num_complex::Complex64;
use realfft::{RealFftPlanner, RealToComplex};

/// A streaming estimator of auto- and cross-spectra.
pub struct Welch {
    fs: f64,
    len: usize,
    reference: usize,
    window: Vec<f64>,
    fft: Arc<dyn RealToComplex<f64>>,
    /// Each channel's last `len` samples (a ring), and how many are new
    /// since the last segment.
    ring: Vec<Vec<f64>>,
    head: usize,
    filled: usize,
    fresh: usize,
    auto: Vec<Vec<f64>>,
    cross: Vec<Vec<Complex64>>,
    segments: u64,
    scratch: Vec<f64>,
    spec: Vec<Vec<Complex64>>,
}

/// The averaged spectra.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectra {
    /// Frequencies (Hz), 0 to fs/2 in steps of fs/L.
    pub frequency_hz: Vec<f64>,
    /// One-sided PSD of each channel (unit²/Hz).
    pub auto: Vec<Vec<f64>>,
    /// Cross-spectrum of the reference with each channel.
    pub cross: Vec<Vec<Complex64>>,
    /// The reference channel.
    pub reference: usize,
    /// Segments averaged.
    pub segments: u64,
}

impl Spectra {
    /// H1 = G_rx / G_rr of channel `c` at each frequency (NaN where the
    /// reference has no power).
    pub fn h1(&self, c: usize) -> Vec<Complex64> {
        let r = &self.auto[self.reference];
        self.cross[c]
            .iter()
            .zip(r)
            .map(|(g, &rr)| {
                if rr > 0.0 {
                    g / rr
                } else {
                    Complex64::new(f64::NAN, f64::NAN)
                }
            })
            .collect()
    }

    /// Coherence γ² of channel `c` with the reference (NaN where either has
    /// no power).
    pub fn coherence(&self, c: usize) -> Vec<f64> {
        let r = &self.auto[self.reference];
        self.cross[c]
            .iter()
            .zip(r.iter().zip(&self.auto[c]))
            .map(|(g, (&rr, &xx))| {
                if rr > 0.0 && xx > 0.0 {
                    (g.norm_sqr() / (rr * xx)).min(1.0)
                } else {
                    f64::NAN
                }
            })
            .collect()
    }
}

impl Welch {
    /// An estimator of `channels` signals at `fs_hz` with segments of
    /// `segment` samples (at least 16; a power of two is fastest), crossed
    /// with channel `reference`.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::sim::spectra::Welch;
    /// let fs = 100.0;
    /// let x: Vec<f64> = (0..4096).map(|k| (k as f64 * 0.37).sin()).collect();
    /// let y: Vec<f64> = x.iter().map(|v| 2.0 * v).collect();
    /// let mut w = Welch::new(fs, 256, 2, 0);
    /// w.push(&[&x, &y]);
    /// let s = w.spectra();
    /// let k = 15; // 5.9 Hz (0.37·fs/2π) in bins of fs/256
    /// assert!((s.h1(1)[k].re - 2.0).abs() < 1e-9);
    /// ```
    pub fn new(fs_hz: f64, segment: usize, channels: usize, reference: usize) -> Welch {
        let len = segment.max(16);
        let bins = len / 2 + 1;
        let window = (0..len)
            .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / len as f64).cos())
            .collect();
        Welch {
            fs: fs_hz,
            len,
            reference: reference.min(channels.saturating_sub(1)),
            window,
            fft: RealFftPlanner::<f64>::new().plan_fft_forward(len),
            ring: vec![vec![0.0; len]; channels],
            head: 0,
            filled: 0,
            fresh: 0,
            auto: vec![vec![0.0; bins]; channels],
            cross: vec![vec![Complex64::new(0.0, 0.0); bins]; channels],
            segments: 0,
            scratch: vec![0.0; len],
            spec: vec![vec![Complex64::new(0.0, 0.0); bins]; channels],
        }
    }

    /// Takes one block of every channel (equal lengths; extra samples of a
    /// longer block are ignored).
    pub fn push(&mut self, blocks: &[&[f64]]) {
        let n = blocks.iter().map(|b| b.len()).min().unwrap_or(0);
        if blocks.len() < self.ring.len() {
            return;
        }
        for k in 0..n {
            for (ring, b) in self.ring.iter_mut().zip(blocks) {
                ring[self.head] = b[k];
            }
            self.head = (self.head + 1) % self.len;
            self.filled = (self.filled + 1).min(self.len);
            self.fresh += 1;
            if self.filled == self.len && self.fresh >= self.len / 2 {
                self.segment();
                self.fresh = 0;
            }
        }
    }

    fn segment(&mut self) {
        for (c, ring) in self.ring.iter().enumerate() {
            for (i, s) in self.scratch.iter_mut().enumerate() {
                *s = ring[(self.head + i) % self.len] * self.window[i];
            }
            if self
                .fft
                .process(&mut self.scratch, &mut self.spec[c])
                .is_err()
            {
                return;
            }
        }
        let r = self.reference;
        for c in 0..self.ring.len() {
            for k in 0..self.spec[c].len() {
                let (x, rk) = (self.spec[c][k], self.spec[r][k]);
                self.auto[c][k] += x.norm_sqr();
                self.cross[c][k] += rk.conj() * x;
            }
        }
        self.segments += 1;
    }

    /// The spectra averaged so far (all zero before the first full segment).
    pub fn spectra(&self) -> Spectra {
        let w2: f64 = self.window.iter().map(|w| w * w).sum();
        let bins = self.len / 2 + 1;
        let scale = |k: usize| {
            let one_sided = if k == 0 || (self.len.is_multiple_of(2) && k == bins - 1) {
                1.0
            } else {
                2.0
            };
            one_sided / (self.fs * w2 * self.segments.max(1) as f64)
        };
        Spectra {
            frequency_hz: (0..bins)
                .map(|k| k as f64 * self.fs / self.len as f64)
                .collect(),
            auto: self
                .auto
                .iter()
                .map(|a| a.iter().enumerate().map(|(k, v)| v * scale(k)).collect())
                .collect(),
            cross: self
                .cross
                .iter()
                .map(|a| a.iter().enumerate().map(|(k, v)| v * scale(k)).collect())
                .collect(),
            reference: self.reference,
            segments: self.segments,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// White noise of variance σ² has the flat one-sided PSD 2σ²/fs
    /// (Parseval), and a filtered copy's H1 is the filter's response with
    /// coherence one.
    #[test]
    fn white_noise_psd_and_a_known_filter() {
        let fs = 200.0;
        let n = 1 << 17;
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut noise = || {
            // Sum of 12 uniforms − 6: variance 1.
            (0..12)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    (state >> 11) as f64 / (1u64 << 53) as f64
                })
                .sum::<f64>()
                - 6.0
        };
        let x: Vec<f64> = (0..n).map(|_| noise()).collect();
        // y_k = x_k + 0.5 x_{k−1}: H = 1 + 0.5 e^{−jωT}.
        let y: Vec<f64> = (0..n)
            .map(|k| x[k] + if k > 0 { 0.5 * x[k - 1] } else { 0.0 })
            .collect();
        let mut w = Welch::new(fs, 512, 2, 0);
        for (a, b) in x.chunks(1000).zip(y.chunks(1000)) {
            w.push(&[a, b]);
        }
        let s = w.spectra();
        assert!(s.segments > 500);
        let mean: f64 = s.auto[0][10..250].iter().sum::<f64>() / 240.0;
        assert!((mean / (2.0 / fs) - 1.0).abs() < 0.02, "{mean}");
        let h = s.h1(1);
        let g = s.coherence(1);
        for k in (5..250).step_by(17) {
            let wt = 2.0 * std::f64::consts::PI * s.frequency_hz[k] / fs;
            let exact = Complex64::new(1.0, 0.0) + 0.5 * Complex64::from_polar(1.0, -wt);
            assert!(
                (h[k] - exact).norm() < 0.02,
                "{k}: {} against {exact}",
                h[k]
            );
            assert!(g[k] > 0.99, "{k}: {}", g[k]);
        }
    }
}
