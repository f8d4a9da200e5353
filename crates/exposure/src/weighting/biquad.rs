//! The ramp-invariant filter as a cascade of biquads: the same transfer
//! function as [`Foh`], a third of the arithmetic per sample.
//!
//! Poles are e^{pT} of the analog poles (the eigenvalues of Φ = e^{AT}).
//! Zeros are found in the delta domain δ = (z − 1)/T, where they do not
//! crowd around z = 1 at high sampling rates: the zeros of
//! C(δI − A_δ)⁻¹B_δ + D̃ are the eigenvalues of A_δ − B_δCᵀ/D̃ with
//! A_δ = (Φ − I)/T, B_δ = B̃/T. The band-limiting high-pass's double zero at
//! s = 0 is exactly a double zero at z = 1 and is set so. Every design is
//! checked against the state-space response; if it does not agree to 10⁻⁸
//! the caller keeps the state-space form.

use faer::Mat;
use num_complex::Complex64;

use super::Weighting;
use super::foh::Foh;

/// Most sections a weighting has (Hh, Hl, Ht, Hs).
pub const MAX_SECTIONS: usize = 4;

/// y_n = b0 v_n + b1 v_{n−1} + b2 v_{n−2} − a1 y_{n−1} − a2 y_{n−2} (direct form I:
/// the loop-carried chain is one multiply and one add per sample).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    const IDENTITY: Biquad = Biquad {
        b: [1.0, 0.0, 0.0],
        a: [0.0, 0.0],
    };

    /// The response at θ = ωT, evaluated in powers of u = 1 − e^{−jθ} so that
    /// sections with poles and zeros near z = 1 lose no accuracy.
    fn response(&self, theta: f64) -> Complex64 {
        let u = -exp_m1(Complex64::new(0.0, -theta));
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let num = (b0 + b1 + b2) - u * (b1 + 2.0 * b2) + u * u * b2;
        let den = (1.0 + a1 + a2) - u * (a1 + 2.0 * a2) + u * u * a2;
        num / den
    }
}

/// A designed cascade.
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade {
    pub sections: [Biquad; MAX_SECTIONS],
    pub gain: f64,
}

impl Cascade {
    /// The cascade's response at θ = ωT (rad per sample).
    pub fn response(&self, theta: f64) -> Complex64 {
        self.sections
            .iter()
            .map(|s| s.response(theta))
            .product::<Complex64>()
            * self.gain
    }

    /// Filters one sample through the cascade with state `s`
    /// ([v_{n−1}, v_{n−2}, y_{n−1}, y_{n−2}] per section).
    /// `FMA` uses fused multiply–adds (only where the processor has them:
    /// without, `mul_add` is a slow library call).
    #[inline(always)]
    pub fn step<const FMA: bool>(&self, state: &mut [[f64; 4]; MAX_SECTIONS], x: f64) -> f64 {
        let mut v = x * self.gain;
        for (sec, s) in self.sections.iter().zip(state.iter_mut()) {
            let [v1, v2, y1, y2] = *s;
            let y = sec.output::<FMA>(v, [v1, v2], [y1, y2]);
            *s = [v, v1, y, y1];
            v = y;
        }
        v
    }
}

/// a·b + c, fused with `FMA` (only where the processor has it: without,
/// `mul_add` is a slow library call).
#[inline(always)]
pub(super) fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

impl Biquad {
    /// The section's output for input `v`, past inputs `past_v` and past
    /// outputs `past_y` (newest first). The terms off the y_{n−1} chain
    /// first, v_n (from the section before) last but one, y_{n−1} last.
    #[inline(always)]
    fn output<const FMA: bool>(&self, v: f64, past_v: [f64; 2], past_y: [f64; 2]) -> f64 {
        let ([v1, v2], [y1, y2]) = (past_v, past_y);
        let partial = madd::<FMA>(self.b[2], v2, madd::<FMA>(-self.a[1], y2, self.b[1] * v1));
        madd::<FMA>(-self.a[0], y1, madd::<FMA>(self.b[0], v, partial))
    }
}

impl Cascade {
    /// [`Cascade::step`] over a block, in place: `io` holds the inputs and
    /// gets the outputs. The same arithmetic, with the state kept compact:
    /// a section's past inputs are the section before's past outputs, so
    /// ten values carry the cascade, not sixteen, and they stay in registers.
    #[inline(always)]
    pub fn run<const FMA: bool>(&self, state: &mut [[f64; 4]; MAX_SECTIONS], io: &mut [f64]) {
        let mut u = [state[0][0], state[0][1]];
        let mut y = [[0.0; 2]; MAX_SECTIONS];
        for (y, s) in y.iter_mut().zip(state.iter()) {
            *y = [s[2], s[3]];
        }
        for io in io.iter_mut() {
            let v = *io * self.gain;
            let (mut input, [mut p1, mut p2]) = (v, u);
            for (sec, ys) in self.sections.iter().zip(y.iter_mut()) {
                let [y1, y2] = *ys;
                let out = sec.output::<FMA>(input, [p1, p2], [y1, y2]);
                (p1, p2) = (y1, y2);
                *ys = [out, y1];
                input = out;
            }
            u = [v, u[0]];
            *io = input;
        }
        let mut before = u;
        for (s, ys) in state.iter_mut().zip(&y) {
            *s = [before[0], before[1], ys[0], ys[1]];
            before = *ys;
        }
    }
}

/// e^w − 1 without cancellation for small w.
pub(crate) fn exp_m1(w: Complex64) -> Complex64 {
    let (s, c) = w.im.sin_cos();
    let half = (w.im / 2.0).sin();
    Complex64::new(w.re.exp_m1() * c - 2.0 * half * half, w.re.exp() * s)
}

/// Roots of s² + (ω/Q)s + ω².
fn analog_poles(omega: f64, q: f64) -> [Complex64; 2] {
    let half = omega / (2.0 * q);
    let disc = Complex64::new(half * half - omega * omega, 0.0).sqrt();
    [
        Complex64::new(-half, 0.0) + disc,
        Complex64::new(-half, 0.0) - disc,
    ]
}

/// Designs the cascade equivalent to `foh`, or `None` if the check fails.
pub fn design(weighting: Weighting, foh: &Foh, fs_hz: f64) -> Option<Cascade> {
    let t = 1.0 / fs_hz;
    let n = foh.order();
    let (b, d) = foh.standard();
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    // Poles, per analog section, as δ = (e^{pT} − 1)/T.
    let sections = weighting.sections();
    let pole_pairs: Vec<[Complex64; 2]> = sections
        .iter()
        .map(|s| analog_poles(s.omega, s.q).map(|p| exp_m1(p * t) / t))
        .collect();
    // Zeros: eigenvalues of A_δ − B_δ Cᵀ / D̃.
    let m = Mat::<f64>::from_fn(n, n, |i, j| {
        let id = if i == j { 1.0 } else { 0.0 };
        (foh.phi[(i, j)] - id) / t - b[i] / t * foh.c[j] / d
    });
    let mut zeros: Vec<Complex64> = m.eigenvalues().ok()?;
    if zeros.len() != n
        || zeros
            .iter()
            .any(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return None;
    }
    // The high-pass's double zero at DC is exact.
    zeros.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    zeros[0] = Complex64::new(0.0, 0.0);
    zeros[1] = Complex64::new(0.0, 0.0);
    let zero_pairs = pair_up(zeros)?;
    // Each zero pair goes with the nearest unused pole pair.
    let mut used = vec![false; pole_pairs.len()];
    let mut out = [Biquad::IDENTITY; MAX_SECTIONS];
    let to_z = |delta: Complex64| 1.0 + delta * t;
    for (k, zp) in zero_pairs.iter().enumerate() {
        let centre = (zp[0] + zp[1]) * 0.5;
        let (best, _) = pole_pairs
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, pp)| (i, ((pp[0] + pp[1]) * 0.5 - centre).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        used[best] = true;
        let pp = pole_pairs[best];
        let (z1, z2) = (to_z(zp[0]), to_z(zp[1]));
        let (p1, p2) = (to_z(pp[0]), to_z(pp[1]));
        out[k] = Biquad {
            b: [1.0, -(z1 + z2).re, (z1 * z2).re],
            a: [-(p1 + p2).re, (p1 * p2).re],
        };
    }
    if used.iter().any(|u| !u) || zero_pairs.len() > MAX_SECTIONS {
        return None;
    }
    // Unit gain per section at the band centre; the rest in `gain`.
    let p = weighting.parameters();
    let centre = 2.0 * std::f64::consts::PI * (p.f1 * p.f2).sqrt() / fs_hz;
    for s in &mut out {
        let g = s.response(centre).norm();
        if !(g.is_finite() && g > 0.0) {
            return None;
        }
        s.b.iter_mut().for_each(|c| *c /= g);
    }
    let mut cascade = Cascade {
        sections: out,
        gain: 1.0,
    };
    let ratio = foh.response(centre) / cascade.response(centre);
    if ratio.im.abs() > 1e-9 * ratio.norm() {
        return None;
    }
    cascade.gain = ratio.re;
    verify(&cascade, foh, weighting, fs_hz).then_some(cascade)
}

/// Conjugate pairs together, real zeros in neighbouring pairs.
fn pair_up(zeros: Vec<Complex64>) -> Option<Vec<[Complex64; 2]>> {
    let scale = zeros.iter().fold(0.0f64, |m, z| m.max(z.norm())).max(1.0);
    let is_real = |z: &Complex64| z.im.abs() <= 1e-9 * scale.max(z.norm());
    let mut reals: Vec<f64> = zeros.iter().filter(|z| is_real(z)).map(|z| z.re).collect();
    reals.sort_by(f64::total_cmp);
    let upper: Vec<Complex64> = zeros
        .iter()
        .filter(|z| !is_real(z) && z.im > 0.0)
        .copied()
        .collect();
    let lower = zeros.iter().filter(|z| !is_real(z) && z.im < 0.0).count();
    if upper.len() != lower || !reals.len().is_multiple_of(2) {
        return None;
    }
    let mut pairs: Vec<[Complex64; 2]> = upper.into_iter().map(|z| [z, z.conj()]).collect();
    pairs.extend(
        reals
            .chunks(2)
            .map(|c| [Complex64::new(c[0], 0.0), Complex64::new(c[1], 0.0)]),
    );
    Some(pairs)
}

/// The cascade agrees with the state-space form to 10⁻⁸ of the response's
/// size, from a decade below the band to just under Nyquist.
fn verify(cascade: &Cascade, foh: &Foh, weighting: Weighting, fs_hz: f64) -> bool {
    let p = weighting.parameters();
    let (lo, hi) = (p.f1 / 10.0, 0.49 * fs_hz);
    let exact: Vec<(Complex64, Complex64)> = (0..=200)
        .map(|i| {
            let f = lo * (hi / lo).powf(i as f64 / 200.0);
            let theta = 2.0 * std::f64::consts::PI * f / fs_hz;
            (foh.response(theta), cascade.response(theta))
        })
        .collect();
    let peak = exact.iter().fold(0.0f64, |m, (e, _)| m.max(e.norm()));
    exact
        .iter()
        .all(|(e, c)| (e - c).norm() <= 1e-8 * e.norm().max(1e-3 * peak))
}
