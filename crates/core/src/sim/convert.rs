//! Displacement and velocity records turned into the whole motion the
//! simulator takes (displacement, velocity and acceleration at every
//! sample), so that a record given as a displacement moves the model as a
//! displacement: nothing is integrated that the record already says.
//!
//! - Displacement d: u = d as it is; u̇ by the central first difference
//!   (d_{k+1} − d_{k−1})/(2T), response jω·sin θ/θ (θ = 2πf/fs); ü by the
//!   central second difference (d_{k+1} − 2d_k + d_{k−1})/T², response
//!   −ω²·sinc²(f/fs).
//! - Velocity v: u̇ = v; ü by the central first difference; u by the
//!   trapezoidal rule with its Euler–Maclaurin end correction,
//!   u_{k+1} = u_k + T(v_k + v_{k+1})/2 − T²(ü_{k+1} − ü_k)/12 (exact for
//!   cubic v), starting from u = 0 (a velocity record says nothing of the
//!   position). The start's estimate of ü leaves a constant offset of
//!   O(θ⁵) relative (10⁻⁴ at fs/20, 4·10⁻⁸ at fs/100).
//!
//! Each difference is followed by a symmetric 5-tap correction
//! e0 + 2e1 cos θ + 2e2 cos 2θ that cancels its droop to O(θ⁶): for sinc²,
//! e1 = −23/180 and e2 = 1/90 (as the simulator's own equaliser); for
//! sin θ/θ, 1 + θ²/6 + 7θ⁴/360 gives e1 = −3/10 and e2 = 1/30. At fs/20 the
//! derivatives are within about 10⁻⁵ of the exact ones, and they are exact
//! for polynomials up to the third degree. The output is aligned with the
//! record (three samples of look-ahead). Beyond either end the record is
//! continued by the cubic through its first (last) four samples, so that a
//! ramp or a parabola is differentiated exactly up to its ends; records of
//! fewer samples by the polynomial through those they have.

/// What a record holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// m/s² (or rad/s²): used as is.
    Acceleration,
    /// m/s.
    Velocity,
    /// m.
    Displacement,
}

/// One block of an input's motion, sample by sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MotionBlock {
    /// m (rad).
    pub displacement: Vec<f64>,
    /// m/s (rad/s).
    pub velocity: Vec<f64>,
    /// m/s² (rad/s²).
    pub acceleration: Vec<f64>,
}

impl MotionBlock {
    /// Empties the block, keeping its storage.
    pub fn clear(&mut self) {
        self.displacement.clear();
        self.velocity.clear();
        self.acceleration.clear();
    }

    /// Samples held.
    pub fn len(&self) -> usize {
        self.acceleration.len()
    }

    /// True when it holds no sample.
    pub fn is_empty(&self) -> bool {
        self.acceleration.is_empty()
    }

    /// The block as the simulator takes an input given whole.
    pub fn as_drive(&self) -> super::Drive<'_> {
        super::Drive::Motion {
            displacement: &self.displacement,
            velocity: &self.velocity,
            acceleration: &self.acceleration,
        }
    }
}

/// Next value of the polynomial through the last `x.len()` (1–4) values.
fn extrapolate(x: &[f64]) -> f64 {
    match x {
        [a] => *a,
        [a, b] => 2.0 * b - a,
        [a, b, c] => 3.0 * c - 3.0 * b + a,
        [a, b, c, d] => 4.0 * d - 6.0 * c + 4.0 * b - a,
        _ => 0.0,
    }
}

/// Correction taps of the second difference (sinc²) and of the first (sin θ/θ).
const SECOND: [f64; 3] = [1.0 + 21.0 / 90.0, -23.0 / 180.0, 1.0 / 90.0];
const FIRST: [f64; 3] = [1.0 + 0.6 - 1.0 / 15.0, -0.3, 1.0 / 30.0];

/// A streaming converter of a displacement or velocity record to its motion.
#[derive(Debug, Clone)]
pub struct ToMotion {
    kind: InputKind,
    fs: f64,
    /// Raw samples, the last 7 (oldest first), centred on index 3.
    hist: [f64; 7],
    /// The first samples, until there are four.
    head: Vec<f64>,
    count: u64,
    /// Velocity records: the integrated displacement and the last (v, a).
    u: f64,
    last: Option<(f64, f64)>,
}

impl ToMotion {
    /// A converter for records of `kind` at `fs_hz` (an acceleration record
    /// passes as it is, with zero displacement and velocity: integrate it in
    /// the simulator instead).
    pub fn new(kind: InputKind, fs_hz: f64) -> Self {
        ToMotion {
            kind,
            fs: fs_hz,
            hist: [0.0; 7],
            head: Vec::with_capacity(4),
            count: 0,
            u: 0.0,
            last: None,
        }
    }

    /// The kind of record converted.
    pub fn kind(&self) -> InputKind {
        self.kind
    }

    fn derivative(&self, h: &[f64; 7], c: usize, second: bool) -> f64 {
        if second {
            (h[c + 1] - 2.0 * h[c] + h[c - 1]) * self.fs * self.fs
        } else {
            (h[c + 1] - h[c - 1]) * 0.5 * self.fs
        }
    }

    /// The corrected derivative centred on h[3].
    fn at_centre(&self, second: bool) -> f64 {
        let [e0, e1, e2] = if second { SECOND } else { FIRST };
        let d = |c| self.derivative(&self.hist, c, second);
        e0 * d(3) + e1 * (d(2) + d(4)) + e2 * (d(1) + d(5))
    }

    /// Appends the motion at the centre sample.
    fn emit(&mut self, out: &mut MotionBlock) {
        let x = self.hist[3];
        match self.kind {
            InputKind::Displacement => {
                out.displacement.push(x);
                out.velocity.push(self.at_centre(false));
                out.acceleration.push(self.at_centre(true));
            }
            InputKind::Velocity => {
                let a = self.at_centre(false);
                if let Some((v0, a0)) = self.last {
                    let t = 1.0 / self.fs;
                    self.u += t * (v0 + x) / 2.0 - t * t * (a - a0) / 12.0;
                }
                self.last = Some((x, a));
                out.displacement.push(self.u);
                out.velocity.push(x);
                out.acceleration.push(a);
            }
            InputKind::Acceleration => {
                out.displacement.push(0.0);
                out.velocity.push(0.0);
                out.acceleration.push(x);
            }
        }
    }

    /// With the first samples in `head`: the history before them.
    fn begin(&mut self) {
        let mut back: Vec<f64> = self.head.iter().rev().copied().collect();
        let k = back.len();
        for _ in 0..3 {
            let v = extrapolate(&back[back.len() - k..]);
            back.push(v);
        }
        // back = [x_{k−1} … x_0, x_{−1}, x_{−2}, x_{−3}]; the history is
        // x_{−3} … x_0 … x_3 (beyond the head: extrapolated forward later).
        self.hist = [0.0; 7];
        for (i, slot) in self.hist.iter_mut().enumerate().take(3 + k) {
            *slot = back[back.len() - 1 - i];
        }
    }

    /// Converts `x`, appending every complete sample to `out` (all but the
    /// last three; [`Self::finish`] emits them).
    pub fn process(&mut self, x: &[f64], out: &mut MotionBlock) {
        for &v in x {
            self.count += 1;
            if self.head.len() < 4 {
                self.head.push(v);
                if self.head.len() == 4 {
                    self.begin();
                    self.emit(out);
                }
                continue;
            }
            self.hist.rotate_left(1);
            self.hist[6] = v;
            self.emit(out);
        }
    }

    /// Emits the last samples, continuing the record on the cubic through
    /// its last four samples.
    pub fn finish(&mut self, out: &mut MotionBlock) {
        if self.count == 0 {
            return;
        }
        let pending;
        if self.head.len() < 4 {
            // A short record: nothing emitted yet.
            let k = self.head.len();
            self.begin();
            for i in 3 + k..7 {
                self.hist[i] = extrapolate(&self.hist[i - k..i]);
            }
            self.emit(out);
            pending = k - 1;
        } else {
            pending = 3;
        }
        let k = self.head.len().min(4);
        for _ in 0..pending {
            let next = extrapolate(&self.hist[7 - k..]);
            self.hist.rotate_left(1);
            self.hist[6] = next;
            self.emit(out);
        }
        self.count = 0;
        self.head.clear();
        self.last = None;
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    fn convert(kind: InputKind, x: &[f64], fs: f64) -> MotionBlock {
        let mut c = ToMotion::new(kind, fs);
        let mut out = MotionBlock::default();
        for chunk in x.chunks(97) {
            c.process(chunk, &mut out);
        }
        c.finish(&mut out);
        out
    }

    #[test]
    fn sines_differentiate_to_their_motion() {
        let fs = 1000.0;
        for f in [1.0, 10.0, 50.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let n = 5000;
            let t = |k: usize| k as f64 / fs;
            let d: Vec<f64> = (0..n).map(|k| (w * t(k)).sin()).collect();
            let v: Vec<f64> = (0..n).map(|k| w * (w * t(k)).cos()).collect();
            for (kind, x) in [(InputKind::Displacement, &d), (InputKind::Velocity, &v)] {
                let m = convert(kind, x, fs);
                assert_eq!(m.len(), n);
                for k in 10..n - 10 {
                    let exact = -w * w * (w * t(k)).sin();
                    let tol = 2e-5 * w * w;
                    assert!(
                        (m.acceleration[k] - exact).abs() < tol,
                        "{kind:?} {f} Hz at {k}"
                    );
                    assert!(
                        (m.velocity[k] - v[k]).abs() < 2e-5 * w,
                        "{kind:?} {f} Hz at {k}"
                    );
                }
                // A velocity record's displacement starts at zero (sin 0):
                // off by the start's estimate of ü in the end correction,
                // O(θ⁵) (1.1e-4 at fs/20, 4e-8 at fs/100).
                let th = w / fs;
                for k in (0..n).step_by(7) {
                    let err = (m.displacement[k] - d[k]).abs();
                    assert!(
                        err < 0.1 * th.powi(5) + 1e-10,
                        "{kind:?} {f} Hz at {k}: {err:e}"
                    );
                }
            }
        }
    }

    /// Cubics are differentiated and integrated exactly, ends included.
    #[test]
    fn cubics_are_exact_to_the_ends() {
        let fs = 100.0;
        let (c0, c1, c2, c3) = (0.3, -0.05, 0.7, -0.2);
        for n in [1usize, 2, 3, 4, 5, 9, 300] {
            let t = |k: usize| k as f64 / fs;
            let d: Vec<f64> = (0..n)
                .map(|k| c0 + c1 * t(k) + c2 * t(k).powi(2) + c3 * t(k).powi(3))
                .collect();
            let v = |k: usize| c1 + 2.0 * c2 * t(k) + 3.0 * c3 * t(k).powi(2);
            let a = |k: usize| 2.0 * c2 + 6.0 * c3 * t(k);
            let m = convert(InputKind::Displacement, &d, fs);
            assert_eq!(m.len(), n);
            // With fewer than four samples the record is a lower polynomial.
            if n >= 4 {
                for k in 0..n {
                    assert!((m.displacement[k] - d[k]).abs() < 1e-12);
                    assert!((m.velocity[k] - v(k)).abs() < 1e-9, "n {n} k {k}");
                    assert!((m.acceleration[k] - a(k)).abs() < 1e-6, "n {n} k {k}");
                }
                let vel: Vec<f64> = (0..n).map(v).collect();
                let m = convert(InputKind::Velocity, &vel, fs);
                for k in 0..n {
                    assert!((m.acceleration[k] - a(k)).abs() < 1e-9, "n {n} k {k}");
                    assert!(
                        (m.displacement[k] - (d[k] - c0)).abs() < 1e-12,
                        "n {n} k {k}"
                    );
                }
            } else {
                assert!((m.displacement[n - 1] - d[n - 1]).abs() < 1e-15);
            }
        }
    }
}
