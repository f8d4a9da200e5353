//! Frequency weightings for human vibration, ISO 8041-1:2017 (Wb, Wc, Wd, We,
//! Wf, Wj, Wk), ISO 2631-2 (Wm) and ISO 5349-1 (Wh).
//!
//! Each weighting is the product of a band-limiting high-pass Hh and low-pass
//! Hl (2nd-order Butterworth, Q = 1/√2), an acceleration–velocity transition
//! Ht and an upward step Hs; an infinite corner frequency drops that factor:
//!
//! ```text
//! Hh = 1/(1 + ω1/(Q1 s) + (ω1/s)²)           Hl = 1/(1 + s/(Q2 ω2) + (s/ω2)²)
//! Ht = K (1 + s/ω3)/(1 + s/(Q4 ω4) + (s/ω4)²) Hs = (1 + s/(Q5 ω5) + (s/ω5)²)/(1 + s/(Q6 ω6) + (s/ω6)²)·(ω5/ω6)²
//! ```
//!
//! The parameters are written out by hand from the standards (no crate
//! provides them); [`Weighting::response`] is the exact analog response and
//! [`Weighting::digital`] a digital realisation (see [`digital`]).

mod biquad;
mod block;
pub mod digital;
pub(crate) mod foh;
mod section;

use std::fmt;
use std::str::FromStr;

use num_complex::Complex64;

pub use digital::WeightingFilter;
pub use section::Section;

/// A frequency weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Vertical whole-body vibration, seated/standing (BS 6841; ISO 2631-4 for rail).
    Wb,
    /// Fore–aft vibration at the seat back.
    Wc,
    /// Horizontal whole-body vibration (x, y).
    Wd,
    /// Rotational whole-body vibration.
    We,
    /// Motion sickness (vertical, 0.1–0.5 Hz).
    Wf,
    /// Vertical vibration under the head of a recumbent person.
    Wj,
    /// Vertical whole-body vibration (z), ISO 2631-1.
    Wk,
    /// Vibration in buildings, ISO 2631-2.
    Wm,
    /// Hand-transmitted vibration, ISO 5349-1.
    Wh,
}

/// The parameters of one weighting (frequencies in Hz; `None` = infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    /// High-pass corner f1.
    pub f1: f64,
    /// Low-pass corner f2.
    pub f2: f64,
    /// Transition zero f3.
    pub f3: Option<f64>,
    /// Transition pole f4 and its Q4.
    pub f4: Option<(f64, f64)>,
    /// Upward-step zero f5 and its Q5.
    pub f5: Option<(f64, f64)>,
    /// Upward-step pole f6 and its Q6.
    pub f6: Option<(f64, f64)>,
    /// Gain K of the transition.
    pub k: f64,
    /// Nominal frequency band of the weighting (Hz), for reports and checks.
    pub band: (f64, f64),
}

/// Butterworth quality factor of the band-limiting filters.
pub const Q_BUTTERWORTH: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl Weighting {
    /// Every weighting.
    pub const ALL: [Weighting; 9] = [
        Weighting::Wb,
        Weighting::Wc,
        Weighting::Wd,
        Weighting::We,
        Weighting::Wf,
        Weighting::Wj,
        Weighting::Wk,
        Weighting::Wm,
        Weighting::Wh,
    ];

    /// The parameters (ISO 8041-1:2017 Table 2 and its counterparts).
    pub fn parameters(self) -> Parameters {
        let p = |f1, f2, f3, f4, f5, f6, k, band| Parameters {
            f1,
            f2,
            f3,
            f4,
            f5,
            f6,
            k,
            band,
        };
        match self {
            Weighting::Wb => p(
                0.4,
                100.0,
                Some(16.0),
                Some((16.0, 0.55)),
                Some((2.5, 0.90)),
                Some((4.0, 0.95)),
                1.024,
                (0.5, 80.0),
            ),
            Weighting::Wc => p(
                0.4,
                100.0,
                Some(8.0),
                Some((8.0, 0.63)),
                None,
                None,
                1.0,
                (0.5, 80.0),
            ),
            Weighting::Wd => p(
                0.4,
                100.0,
                Some(2.0),
                Some((2.0, 0.63)),
                None,
                None,
                1.0,
                (0.5, 80.0),
            ),
            Weighting::We => p(
                0.4,
                100.0,
                Some(1.0),
                Some((1.0, 0.63)),
                None,
                None,
                1.0,
                (0.5, 80.0),
            ),
            Weighting::Wf => p(
                0.08,
                0.63,
                None,
                Some((0.25, 0.86)),
                Some((0.0625, 0.80)),
                Some((0.10, 0.80)),
                1.0,
                (0.1, 0.5),
            ),
            Weighting::Wj => p(
                0.4,
                100.0,
                None,
                None,
                Some((3.75, 0.91)),
                Some((5.32, 0.91)),
                1.0,
                (0.5, 80.0),
            ),
            Weighting::Wk => p(
                0.4,
                100.0,
                Some(12.5),
                Some((12.5, 0.63)),
                Some((2.37, 0.91)),
                Some((3.35, 0.91)),
                1.0,
                (0.5, 80.0),
            ),
            Weighting::Wm => p(
                0.7943,
                100.0,
                Some(5.684),
                Some((5.684, 0.5)),
                None,
                None,
                1.0,
                (1.0, 80.0),
            ),
            Weighting::Wh => p(
                6.310,
                1259.0,
                Some(15.915),
                Some((15.915, 0.64)),
                None,
                None,
                1.0,
                (8.0, 1000.0),
            ),
        }
    }

    /// The factors Hh, Hl, Ht, Hs present in this weighting, as sections.
    pub fn sections(self) -> Vec<Section> {
        let p = self.parameters();
        let w = |f: f64| 2.0 * std::f64::consts::PI * f;
        let mut out = vec![
            Section::high_pass(w(p.f1), Q_BUTTERWORTH),
            Section::low_pass(w(p.f2), Q_BUTTERWORTH),
        ];
        if let Some((f4, q4)) = p.f4 {
            out.push(Section::transition(p.f3.map(w), w(f4), q4, p.k));
        }
        if let (Some((f5, q5)), Some((f6, q6))) = (p.f5, p.f6) {
            out.push(Section::step(w(f5), q5, w(f6), q6));
        }
        out
    }

    /// The exact analog response W(j2πf) at `frequency_hz` (any f ≥ 0).
    ///
    /// # Example
    /// Against ISO 8041-1:2017 Annex B, at the exact third-octave centres
    /// 10^(n/10) Hz: |Wk| = 0.4825 at 1 Hz and 1.054 at 6.31 Hz, |Wd| = 1.011
    /// at 1 Hz; Wh, the hand-arm weighting, is 0.02514 at 1 Hz.
    /// ```
    /// use bodyvib_exposure::Weighting;
    /// let close = |w: Weighting, f: f64, table: f64| (w.response(f).norm() - table).abs() < 1e-3 * table;
    /// assert!(close(Weighting::Wk, 1.0, 0.4825));
    /// assert!(close(Weighting::Wk, 10f64.powf(0.8), 1.054));
    /// assert!(close(Weighting::Wd, 1.0, 1.011));
    /// assert!(close("wh".parse().unwrap(), 1.0, 0.02514));
    /// ```
    pub fn response(self, frequency_hz: f64) -> Complex64 {
        let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * frequency_hz);
        self.sections().iter().map(|sec| sec.response(s)).product()
    }

    /// The lowest sampling rate (Hz) at which the weighting is realised:
    /// twice its band-limiting corner f2, so that the whole band up to f2 lies
    /// below the Nyquist frequency.
    pub fn min_sample_rate_hz(self) -> f64 {
        2.0 * self.parameters().f2
    }

    /// The sampling rate (Hz) from which the digital realisation is within
    /// 1 % and 1° of the analog response up to f2: ten times f2.
    pub fn accurate_sample_rate_hz(self) -> f64 {
        10.0 * self.parameters().f2
    }

    /// The time (s) in which any state the weighting's filter is left in
    /// dies away to 10⁻²⁰ of itself: ln 10²⁰ / σ, with σ (s⁻¹) the slowest
    /// decay rate of its poles, ω/2Q for a resonant pair and the smaller
    /// root for an overdamped one. The digital filter has the same poles
    /// (z = e^{sT}). A stretch of a record filtered from rest this long
    /// before it agrees with the record filtered from its start, to
    /// rounding: 26 s for Wk (the 0.4 Hz high-pass), 130 s for Wf (0.08 Hz).
    ///
    /// # Example
    /// ```
    /// use bodyvib_exposure::Weighting;
    /// // Wk's slowest poles are its Butterworth high-pass at 0.4 Hz: σ = 2π·0.4/√2.
    /// let sigma = 2.0 * std::f64::consts::PI * 0.4 / 2f64.sqrt();
    /// assert!((Weighting::Wk.settling_time_s() - 1e20f64.ln() / sigma).abs() < 1e-9);
    /// ```
    pub fn settling_time_s(self) -> f64 {
        let slowest = self
            .sections()
            .iter()
            .map(|s| {
                let zeta = 0.5 / s.q;
                if zeta >= 1.0 {
                    s.omega * (zeta - (zeta * zeta - 1.0).sqrt())
                } else {
                    s.omega * zeta
                }
            })
            .fold(f64::INFINITY, f64::min);
        1e20f64.ln() / slowest
    }

    /// The name, e.g. `Wk`.
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wb => "Wb",
            Weighting::Wc => "Wc",
            Weighting::Wd => "Wd",
            Weighting::We => "We",
            Weighting::Wf => "Wf",
            Weighting::Wj => "Wj",
            Weighting::Wk => "Wk",
            Weighting::Wm => "Wm",
            Weighting::Wh => "Wh",
        }
    }
}

impl fmt::Display for Weighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A weighting name that is not one of Wb, Wc, Wd, We, Wf, Wj, Wk, Wm, Wh.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown weighting `{0}` (weightings: Wb, Wc, Wd, We, Wf, Wj, Wk, Wm, Wh)")]
pub struct UnknownWeighting(pub String);

impl FromStr for Weighting {
    type Err = UnknownWeighting;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Weighting::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownWeighting(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for w in Weighting::ALL {
            assert_eq!(w.name().parse::<Weighting>(), Ok(w));
        }
        assert_eq!("wk".parse::<Weighting>(), Ok(Weighting::Wk));
        assert!("Wz".parse::<Weighting>().is_err());
    }
}
