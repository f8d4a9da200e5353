//! Digital realisation of a weighting at sampling rate fs.
//!
//! A plain bilinear transform warps frequency by tan(ωT/2)/(ωT/2): about 3 %
//! at f2 when fs = 10·f2, even pre-warped per section. Instead:
//!
//! 1. **Ramp-invariant (first-order-hold) discretisation of the whole
//!    cascade.** The digital filter gives, at every sample, exactly the
//!    analog weighting's response to the input interpolated linearly between
//!    samples. It is computed from the matrix exponential of the augmented
//!    state-space matrix [[A·T, B·T, 0], [0, 0, 1], [0, 0, 0]]. Linear
//!    interpolation has no phase error and a known magnitude droop,
//!    sinc²(f/fs), plus images that the weighting itself attenuates.
//! 2. **A zero-phase 5-tap equaliser** E(θ) = e0 + 2e1 cos θ + 2e2 cos 2θ
//!    (θ = 2πf/fs) with e1 = −23/180, e2 = 1/90, which cancels the droop to
//!    O(θ⁶): 1/sinc² = 1 + θ²/12 + θ⁴/240 + …. It looks two samples ahead;
//!    the filter delays its output by two samples internally so that output
//!    sample n belongs to input sample n (no phase shift).
//!
//! Measured against the analog response (tests in `tests/weighting.rs`): at
//! fs = 10·f2 the error up to f2 is below 0.02 % in magnitude and 0.02° in
//! phase; see the error table in `docs/exposure.md` for lower rates.

use num_complex::Complex64;

use super::Weighting;
use super::biquad::{self, Cascade, MAX_SECTIONS};
use super::block::Blocked;
use super::foh::Foh;
use crate::error::ExposureError;

/// Equaliser taps e0, e1, e2 (symmetric: e−1 = e1, e−2 = e2).
pub(crate) const EQ: [f64; 3] = [1.0 + 21.0 / 90.0, -23.0 / 180.0, 1.0 / 90.0];

/// The equaliser's output for the five inputs `z` around it, oldest first
/// (the output belongs to z[2]). A plain function, so that it inlines where
/// the cascade runs with target features.
#[inline(always)]
pub(crate) fn equalised(z: [f64; 5]) -> f64 {
    EQ[0] * z[2] + EQ[1] * (z[1] + z[3]) + EQ[2] * (z[0] + z[4])
}

/// How the ramp-invariant filter is computed.
#[derive(Debug, Clone)]
enum Form {
    /// Biquads (the usual case), run in blocks.
    Cascade(Cascade, Blocked, [[f64; 4]; MAX_SECTIONS]),
    /// The state-space recursion, when the cascade fails its check.
    StateSpace(StateSpace),
}

#[derive(Debug, Clone)]
struct StateSpace {
    n: usize,
    /// Φ, row-major n×n.
    phi: Vec<f64>,
    g_prev: Vec<f64>,
    g_next: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    state: Vec<f64>,
    scratch: Vec<f64>,
    u_prev: f64,
}

impl StateSpace {
    fn new(foh: &Foh) -> Self {
        let n = foh.order();
        StateSpace {
            n,
            phi: (0..n * n).map(|k| foh.phi[(k / n, k % n)]).collect(),
            g_prev: foh.g_prev.clone(),
            g_next: foh.g_next.clone(),
            c: foh.c.clone(),
            d: foh.d,
            state: vec![0.0; n],
            scratch: vec![0.0; n],
            u_prev: 0.0,
        }
    }

    /// x ← Φx + g_prev·u_prev + g_next·u; y = Cx + Du.
    fn step(&mut self, u: f64) -> f64 {
        let n = self.n;
        for i in 0..n {
            let row = &self.phi[i * n..(i + 1) * n];
            let mut s = self.g_prev[i] * self.u_prev + self.g_next[i] * u;
            for (p, x) in row.iter().zip(&self.state) {
                s += p * x;
            }
            self.scratch[i] = s;
        }
        std::mem::swap(&mut self.state, &mut self.scratch);
        self.u_prev = u;
        self.d * u
            + self
                .c
                .iter()
                .zip(&self.state)
                .map(|(c, x)| c * x)
                .sum::<f64>()
    }

    fn reset(&mut self) {
        self.state.iter_mut().for_each(|x| *x = 0.0);
        self.u_prev = 0.0;
    }
}

/// The state-space form's output for `x` from rest (no equaliser): a
/// second realisation to test the cascade's forms against.
#[cfg(test)]
pub(crate) fn state_space_output(weighting: Weighting, fs_hz: f64, x: &[f64]) -> Vec<f64> {
    let foh = Foh::new(weighting, fs_hz).unwrap();
    let mut ss = StateSpace::new(&foh);
    x.iter().map(|&u| ss.step(u)).collect()
}

/// A streaming weighting filter.
#[derive(Debug, Clone)]
pub struct WeightingFilter {
    weighting: Weighting,
    fs: f64,
    foh: Foh,
    form: Form,
    /// The last four raw inputs, oldest first.
    hist: [f64; 4],
    /// Raw inputs received.
    count: u64,
}

impl Weighting {
    /// The digital filter for sampling rate `fs_hz`.
    ///
    /// # Errors
    /// As [`WeightingFilter::new`].
    ///
    /// # Example
    /// At ten times the upper corner (f2 = 100 Hz for Wk) the digital filter
    /// is within 0.02 % of the analog response up to f2.
    /// ```
    /// use bodyvib_exposure::Weighting;
    /// let filter = Weighting::Wk.digital(1000.0)?;
    /// for f in [0.5, 1.0, 6.31, 20.0, 80.0] {
    ///     let (d, a) = (filter.response(f).norm(), Weighting::Wk.response(f).norm());
    ///     assert!((d / a - 1.0).abs() < 2e-4, "{f} Hz: {d} vs {a}");
    /// }
    /// # Ok::<(), bodyvib_exposure::ExposureError>(())
    /// ```
    pub fn digital(self, fs_hz: f64) -> Result<WeightingFilter, ExposureError> {
        WeightingFilter::new(self, fs_hz)
    }
}

impl WeightingFilter {
    /// Designs the filter; refuses rates below [`Weighting::min_sample_rate_hz`].
    ///
    /// # Errors
    /// [`ExposureError::BadSampleRate`] for a rate that is not finite and
    /// positive; [`ExposureError::SampleRateTooLow`] for one below
    /// [`Weighting::min_sample_rate_hz`] (twice the weighting's corner f2),
    /// with the rate from which it is within 1 %.
    ///
    /// # Example
    /// A sine of amplitude 1 at 10^0.8 = 6.31 Hz comes out with amplitude
    /// |Wk| = 1.054 (ISO 8041-1:2017 Annex B) once the filter has settled; one
    /// output sample per input sample, the last two from `finish`.
    /// ```
    /// use bodyvib_exposure::{ExposureError, Weighting, WeightingFilter};
    /// let (fs, f) = (1000.0, 10f64.powf(0.8));
    /// let mut filter = WeightingFilter::new(Weighting::Wk, fs)?;
    /// let x: Vec<f64> = (0..20_000)
    ///     .map(|k| (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin())
    ///     .collect();
    /// let mut y = Vec::new();
    /// filter.process(&x, &mut y);
    /// assert_eq!(y.len(), x.len() - 2);
    /// filter.finish(&mut y);
    /// assert_eq!(y.len(), x.len());
    /// // The last 10 s, long after the 0.4 Hz high-pass has settled.
    /// let peak = y[10_000..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    /// assert!((peak - 1.054).abs() < 0.005, "{peak}");
    /// // Wk's band reaches 100 Hz: 200 Hz is the least rate it runs at.
    /// assert!(matches!(
    ///     WeightingFilter::new(Weighting::Wk, 150.0),
    ///     Err(ExposureError::SampleRateTooLow { min_hz: 200.0, .. })
    /// ));
    /// # Ok::<(), ExposureError>(())
    /// ```
    pub fn new(weighting: Weighting, fs_hz: f64) -> Result<Self, ExposureError> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(ExposureError::BadSampleRate(fs_hz));
        }
        let min = weighting.min_sample_rate_hz();
        if fs_hz < min {
            return Err(ExposureError::SampleRateTooLow {
                weighting: weighting.name(),
                fs_hz,
                min_hz: min,
                accurate_hz: weighting.accurate_sample_rate_hz(),
            });
        }
        let foh = Foh::new(weighting, fs_hz).map_err(ExposureError::Discretisation)?;
        let form = match biquad::design(weighting, &foh, fs_hz) {
            Some(c) => {
                let blocked = Blocked::new(&c);
                Form::Cascade(c, blocked, [[0.0; 4]; MAX_SECTIONS])
            }
            None => Form::StateSpace(StateSpace::new(&foh)),
        };
        Ok(WeightingFilter {
            weighting,
            fs: fs_hz,
            foh,
            form,
            hist: [0.0; 4],
            count: 0,
        })
    }

    /// The weighting realised.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// The sampling rate (Hz).
    pub fn sample_rate_hz(&self) -> f64 {
        self.fs
    }

    /// True when the biquad cascade is used (else the state-space form).
    pub fn is_cascade(&self) -> bool {
        matches!(self.form, Form::Cascade(..))
    }

    /// Back to rest (as before the first sample).
    pub fn reset(&mut self) {
        match &mut self.form {
            Form::Cascade(_, _, s) => *s = [[0.0; 4]; MAX_SECTIONS],
            Form::StateSpace(ss) => ss.reset(),
        }
        self.hist = [0.0; 4];
        self.count = 0;
    }

    /// Filters `input`, appending to `out` every output sample that is
    /// complete: all but the last two inputs so far (see [`Self::finish`]).
    pub fn process(&mut self, input: &[f64], out: &mut Vec<f64>) {
        out.reserve(input.len());
        match &mut self.form {
            Form::Cascade(c, blocked, state) => run_cascade(
                c,
                blocked,
                state,
                &mut self.hist,
                &mut self.count,
                input,
                out,
            ),
            Form::StateSpace(ss) => {
                equalise(&mut self.hist, &mut self.count, input, out, |v| ss.step(v))
            }
        }
    }

    /// Emits the last two output samples, holding the last input value
    /// beyond the end of the record, and resets the filter.
    pub fn finish(&mut self, out: &mut Vec<f64>) {
        let form = &mut self.form;
        drain(&mut self.hist, self.count, out, |v| match form {
            Form::Cascade(c, _, state) => c.step::<false>(state, v),
            Form::StateSpace(ss) => ss.step(v),
        });
        self.reset();
    }

    /// The frequency response of this digital filter at `frequency_hz`
    /// (equaliser included, aligned), to compare with [`Weighting::response`].
    pub fn response(&self, frequency_hz: f64) -> Complex64 {
        let theta = 2.0 * std::f64::consts::PI * frequency_hz / self.fs;
        let h = match &self.form {
            Form::Cascade(c, _, _) => c.response(theta),
            Form::StateSpace(_) => self.foh.response(theta),
        };
        let eq = EQ[0] + 2.0 * EQ[1] * theta.cos() + 2.0 * EQ[2] * (2.0 * theta).cos();
        h * eq
    }
}

/// The cascade over a block, compiled with fused multiply–add when the
/// processor has it (chosen at run time): the loop-carried chain of each
/// biquad is then one instruction long.
fn run_cascade(
    c: &Cascade,
    blocked: &Blocked,
    state: &mut [[f64; 4]; MAX_SECTIONS],
    hist: &mut [f64; 4],
    count: &mut u64,
    input: &[f64],
    out: &mut Vec<f64>,
) {
    #[inline(always)]
    fn body<const FMA: bool>(
        c: &Cascade,
        blocked: &Blocked,
        state: &mut [[f64; 4]; MAX_SECTIONS],
        hist: &mut [f64; 4],
        count: &mut u64,
        input: &[f64],
        out: &mut Vec<f64>,
    ) {
        // The equaliser as a pass of its own (it vectorises), then the
        // cascade in place. Written out rather than through `equalise`: a
        // closure or an iterator adaptor here may be compiled apart from
        // this function's target features (its mul_add a library call).
        let h = *hist;
        let skip = (2u64.saturating_sub(*count) as usize).min(input.len());
        *count += input.len() as u64;
        let x = &input[skip..];
        let start = out.len();
        out.resize(start + x.len(), 0.0);
        let v = &mut out[start..];
        // The 4 inputs before x, then x: v_i = e0 z_{i+2} + e1 (z_{i+1} + z_{i+3}) + e2 (z_i + z_{i+4}).
        let mut before = h;
        for &xi in &input[..skip] {
            before = [before[1], before[2], before[3], xi];
        }
        let z = |j: usize| if j < 4 { before[j] } else { x[j - 4] };
        let head = x.len().min(4);
        for (i, vi) in v[..head].iter_mut().enumerate() {
            *vi = equalised([z(i), z(i + 1), z(i + 2), z(i + 3), z(i + 4)]);
        }
        for (vi, w) in v[head..].iter_mut().zip(x.windows(5)) {
            *vi = equalised([w[0], w[1], w[2], w[3], w[4]]);
        }
        let mut st = *state;
        blocked.run::<FMA>(c, &mut st, v);
        *state = st;
        // The history: the last four inputs.
        let mut h = before;
        for &xi in x.iter().rev().take(4).rev() {
            h = [h[1], h[2], h[3], xi];
        }
        *hist = h;
    }
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2,fma")]
        fn fused(
            _: bodyvib_simd::Avx2Fma,
            (c, blocked): (&Cascade, &Blocked),
            state: &mut [[f64; 4]; MAX_SECTIONS],
            hist: &mut [f64; 4],
            count: &mut u64,
            input: &[f64],
            out: &mut Vec<f64>,
        ) {
            body::<true>(c, blocked, state, hist, count, input, out)
        }
        if let Some(t) = bodyvib_simd::Avx2Fma::detect() {
            // SAFETY: `t` proves AVX2 and FMA, all `fused` enables.
            unsafe { fused(t, (c, blocked), state, hist, count, input, out) };
            return;
        }
    }
    body::<false>(c, blocked, state, hist, count, input, out)
}

/// The outputs still pending behind the equaliser's look-ahead (`count`
/// inputs so far, the last four in `hist`), the last input held beyond the
/// end; `hist` is left shifted (the caller resets).
pub(crate) fn drain(
    hist: &mut [f64; 4],
    count: u64,
    out: &mut Vec<f64>,
    mut step: impl FnMut(f64) -> f64,
) {
    let pending = count.min(2);
    let last = hist[3];
    if pending == 1 {
        // One sample only: bring it to the centre of the equaliser first.
        let [_, h1, h2, h3] = *hist;
        *hist = [h1, h2, h3, last];
    }
    for _ in 0..pending {
        let [h0, h1, h2, h3] = *hist;
        *hist = [h1, h2, h3, last];
        out.push(step(equalised([h0, h1, h2, h3, last])));
    }
}

/// The equaliser needs two samples of look-ahead: output m − 2 is complete
/// once input m has arrived. Generic over the filter step so that it inlines.
#[inline(always)]
pub(crate) fn equalise(
    hist: &mut [f64; 4],
    count: &mut u64,
    input: &[f64],
    out: &mut Vec<f64>,
    mut step: impl FnMut(f64) -> f64,
) {
    let mut h = *hist;
    let skip = (2u64.saturating_sub(*count) as usize).min(input.len());
    *count += input.len() as u64;
    // The first two inputs of a record only fill the look-ahead.
    for &x in &input[..skip] {
        h = [h[1], h[2], h[3], x];
    }
    out.extend(input[skip..].iter().map(|&x| {
        let v = equalised([h[0], h[1], h[2], h[3], x]);
        h = [h[1], h[2], h[3], x];
        step(v)
    }));
    *hist = h;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blocks of any size give the same output to rounding (the cascade
    /// runs sixteen samples at a time where a block has them), and the
    /// block loop (compact state, equaliser pass) the same numbers as the
    /// sample-by-sample step.
    #[test]
    fn blocks_and_samples_give_the_same_output() {
        let x: Vec<f64> = (0..3_000)
            .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let mut whole = Vec::new();
        let mut f = WeightingFilter::new(Weighting::Wk, 1000.0).unwrap();
        f.process(&x, &mut whole);
        f.finish(&mut whole);
        let mut pieces = Vec::new();
        let mut at = 0;
        for len in [1usize, 1, 2, 3, 5, 8, 13, 100, 999].iter().cycle() {
            if at >= x.len() {
                break;
            }
            let end = (at + len).min(x.len());
            f.process(&x[at..end], &mut pieces);
            at = end;
        }
        f.finish(&mut pieces);
        assert_eq!(whole.len(), pieces.len());
        let scale = whole.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in whole.iter().zip(&pieces) {
            assert!((a - b).abs() <= 1e-10 * scale, "{a} vs {b}");
        }
        // The plain step, equaliser by hand.
        let Form::Cascade(c, _, _) = &f.form else {
            panic!("Wk at 1 kHz is a cascade")
        };
        let mut state = [[0.0; 4]; MAX_SECTIONS];
        // At rest before the record; the last value held after it.
        let z = |j: isize| {
            if j < 0 {
                0.0
            } else {
                x[(j as usize).min(x.len() - 1)]
            }
        };
        let plain: Vec<f64> = (0..x.len() as isize)
            .map(|n| {
                let v =
                    EQ[0] * z(n) + EQ[1] * (z(n - 1) + z(n + 1)) + EQ[2] * (z(n - 2) + z(n + 2));
                c.step::<false>(&mut state, v)
            })
            .collect();
        assert_eq!(whole.len(), plain.len());
        for (n, (a, b)) in whole.iter().zip(&plain).enumerate() {
            assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{n}: {a} vs {b}");
        }
    }

    #[test]
    fn the_cascade_is_used_at_every_usual_rate() {
        for w in Weighting::ALL {
            let f2 = w.parameters().f2;
            for fs in [2.0 * f2, 2.56 * f2, 10.0 * f2, 50.0 * f2, 200.0 * f2] {
                let f = WeightingFilter::new(w, fs).unwrap();
                assert!(f.is_cascade(), "{w} at {fs} Hz");
            }
        }
        for (w, fs) in [
            (Weighting::Wf, 500.0),
            (Weighting::Wk, 20000.0),
            (Weighting::Wh, 50000.0),
        ] {
            assert!(
                WeightingFilter::new(w, fs).unwrap().is_cascade(),
                "{w} at {fs} Hz"
            );
        }
        // Far oversampled (fs/f2 ≈ 8000), the zeros cannot be found to the
        // cascade's standard and the state-space form is kept: still exact.
        let wf = WeightingFilter::new(Weighting::Wf, 5000.0).unwrap();
        assert!(!wf.is_cascade());
        let (d, a) = (wf.response(0.2), Weighting::Wf.response(0.2));
        assert!((d / a - 1.0).norm() < 1e-6);
    }
}
