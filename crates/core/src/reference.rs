//! Published reference curves that models are compared with and fitted to.
//!
//! **ISO 5982:2001 seat-to-head transmissibility** (vertical, seated): the
//! weighted mean ("target") curve as the transfer function of Annex C,
//! Table C.1, column H(s):
//!
//! H(s) = K ∏ᵢ₌₁³ (s² + Aᵢ s + Bᵢ) / ∏ⱼ₌₁⁴ (s² + Cⱼ s + Dⱼ), with s = j·f and f in Hz
//!
//! (the standard writes the coefficients for f in hertz, not ω). The
//! coefficients are from a secondary transcription — J. P. R. Avila,
//! *Avaliador de Vibração Humana* (GRAVI-SH, UFMG, 2026), file
//! `iso26315/references.py`, Zenodo DOI 10.5281/zenodo.24045956 — of
//! ISO 5982:2001; they are self-consistent (|H(0)| = 1.0002) and the
//! transcriber checked them against two values of the standard's Table 3
//! (1.45 at 4 Hz, 1.47 at 5 Hz); they were not checked against the
//! standard itself here. Conditions of the data: rigid seat without
//! backrest, feet supported and vibrated, erect posture, 0.5–20 Hz,
//! sinusoidal or random excitation up to 5 m/s² r.m.s., subjects of
//! 49–93 kg. The standard's upper and lower ranges, and its apparent-mass
//! and impedance curves, were not available.

use faer::c64;

/// A published curve: what it is, where it comes from, where it holds.
#[derive(Debug, Clone, Copy)]
pub struct Reference {
    /// Its name on the command line (`iso5982-stht`).
    pub name: &'static str,
    /// What it is.
    pub title: &'static str,
    /// Where the numbers come from.
    pub source: &'static str,
    /// The conditions of the measurements behind it.
    pub conditions: &'static str,
    /// Where it is defined (Hz).
    pub range_hz: (f64, f64),
    response: fn(f64) -> c64,
}

impl Reference {
    /// The curve's complex value at `frequency_hz` (outside
    /// [`Reference::range_hz`] it is the formula's, not the data's).
    pub fn response(&self, frequency_hz: f64) -> c64 {
        (self.response)(frequency_hz)
    }
}

/// ISO 5982:2001 Annex C, Table C.1, H(s): K, then (Aᵢ, Bᵢ) of the
/// numerator and (Cⱼ, Dⱼ) of the denominator.
const STHT_K: f64 = 275.0;
const STHT_NUM: [(f64, f64); 3] = [(13.16, 149.65), (4.24, 38.0), (3.62, 9.83)];
const STHT_DEN: [(f64, f64); 4] = [(28.21, 324.0), (10.69, 121.0), (3.67, 30.25), (3.78, 12.96)];

/// The ISO 5982:2001 mean seat-to-head transmissibility at `frequency_hz`
/// (head acceleration over seat acceleration; a lag has a negative phase).
///
/// # Example
/// ```
/// use bodyvib_core::reference::iso5982_stht;
/// // The mean seated person's head moves about 1.47 times the seat at 4 Hz.
/// assert!((iso5982_stht(4.0).norm() - 1.472).abs() < 5e-4);
/// ```
pub fn iso5982_stht(frequency_hz: f64) -> c64 {
    let s = c64::new(0.0, frequency_hz);
    let quadratic = |(a, b): (f64, f64)| s * s + s * a + b;
    let num: c64 = STHT_NUM.into_iter().map(quadratic).product();
    let den: c64 = STHT_DEN.into_iter().map(quadratic).product();
    num / den * STHT_K
}

/// The reference curves bodyvib knows, by name.
pub const REFERENCES: [Reference; 1] = [Reference {
    name: "iso5982-stht",
    title: "ISO 5982:2001 mean seat-to-head transmissibility, vertical, seated (Annex C transfer function)",
    source: "ISO 5982:2001 Annex C Table C.1 H(s), as transcribed by Avila, GRAVI-SH (UFMG 2026), Zenodo 10.5281/zenodo.24045956",
    conditions: "rigid seat, no backrest, feet supported and vibrated, erect; 0.5-20 Hz; up to 5 m/s² r.m.s.; 49-93 kg",
    range_hz: (0.5, 20.0),
    response: iso5982_stht,
}];

/// The reference curve called `name`.
pub fn reference(name: &str) -> Option<&'static Reference> {
    REFERENCES.iter().find(|r| r.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_gain_is_the_coefficients_ratio() {
        // H(0) = K ∏B / ∏D = 275 · 149.65 · 38 · 9.83 / (324 · 121 · 30.25 · 12.96).
        let exact = 275.0 * 149.65 * 38.0 * 9.83 / (324.0 * 121.0 * 30.25 * 12.96);
        assert!((iso5982_stht(0.0).re - exact).abs() < 1e-15);
        assert!((exact - 1.0002).abs() < 5e-5, "{exact}");
        assert_eq!(iso5982_stht(0.0).im, 0.0);
    }

    #[test]
    fn found_by_name() {
        let r = reference("iso5982-stht").unwrap();
        assert_eq!(r.response(5.0), iso5982_stht(5.0));
        assert!(reference("nothing").is_none());
    }
}
