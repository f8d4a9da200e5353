//! Seat-test input classes: the vertical platform accelerations a
//! suspension seat is tested with (EN ISO 7096:2000 EM1–EM9 for
//! earth-moving machinery, EN 13490:2001 IT1–IT4 for industrial trucks,
//! BS ISO 5007:2003 AG1–AG3 for agricultural tractors).
//!
//! Each class is a target PSD G·|H_hp(f)·H_lp(f)|², Butterworth high- and
//! low-pass magnitudes |H_hp|² = (f/f_hp)^{2n}/(1 + (f/f_hp)^{2n}) and
//! |H_lp|² = 1/(1 + (f/f_lp)^{2m}), and an unweighted r.m.s. the test
//! signal is scaled to within its band. These are the exact Butterworth
//! magnitudes; HVLab builds them from second-order sections of stated Q,
//! whose PSD (the reference table) differs by up to 0.25 % of the peak, on
//! the skirts. The numbers are those of the HVLab
//! HRV Toolbox (ISVR Southampton; `hvtestspectrum.m` issue 1.1 and
//! `hvtestsignal.m` issue 2.1, C. Lewis), which states them "as defined in
//! EN ISO 7096:2000", as transcribed in
//! `shared/reference/data/iso7096_2000_EM_input_spectra_definitions.csv`;
//! they were not checked against the standards' own texts.
//!
//! EM7: its level and filters are AG1's (G = 9.25 (m/s²)²/Hz, 8-pole
//! 3.0 Hz and 3.5 Hz), whose stated r.m.s. is 2.26 m/s², and the integral
//! of that PSD over the band is 2.255 m/s²; EM7's stated r.m.s. is
//! 2.36 m/s². The level and the shape agree with each other and with AG1,
//! so [`InputClass::rms_m_s2`] is the stated value and
//! [`InputClass::target_rms_m_s2`] the PSD's own; which one EN ISO 7096
//! means is not known here (see `docs/methods.md`).

/// One input class: its target PSD and the r.m.s. the signal is scaled to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputClass {
    /// Its name, e.g. `EM6`.
    pub name: &'static str,
    /// The standard that defines it.
    pub standard: &'static str,
    /// The level G ((m/s²)²/Hz).
    pub g: f64,
    /// High-pass: Butterworth order and corner (Hz).
    pub high_pass: (u32, f64),
    /// Low-pass: Butterworth order and corner (Hz).
    pub low_pass: (u32, f64),
    /// Unweighted r.m.s. (m/s²) the test signal has within `band_hz`, as
    /// stated.
    pub rms_m_s2: f64,
    /// The band (Hz) the signal is limited to and its r.m.s. measured in.
    pub band_hz: (f64, f64),
}

const EM: &str = "EN ISO 7096:2000";
const IT: &str = "EN 13490:2001";
const AG: &str = "BS ISO 5007:2003";
const NARROW: (f64, f64) = (0.89, 11.22);
const WIDE: (f64, f64) = (0.89, 17.78);

const fn class(
    name: &'static str,
    standard: &'static str,
    g: f64,
    high_pass: (u32, f64),
    low_pass: (u32, f64),
    rms_m_s2: f64,
    band_hz: (f64, f64),
) -> InputClass {
    InputClass {
        name,
        standard,
        g,
        high_pass,
        low_pass,
        rms_m_s2,
        band_hz,
    }
}

/// Every class, in the order of the standards' tables.
pub const CLASSES: &[InputClass] = &[
    class("EM1", EM, 2.82, (4, 1.5), (4, 2.5), 1.71, NARROW),
    class("EM2", EM, 2.72, (4, 1.5), (4, 3.0), 2.05, NARROW),
    class("EM3", EM, 1.93, (4, 1.5), (4, 3.0), 1.73, NARROW),
    class("EM4", EM, 0.6, (4, 1.5), (4, 3.0), 0.96, NARROW),
    class("EM5", EM, 1.11, (4, 1.5), (1, 3.5), 1.94, WIDE),
    class("EM6", EM, 0.79, (2, 6.5), (2, 9.0), 1.65, WIDE),
    class("EM7", EM, 9.25, (8, 3.0), (8, 3.5), 2.36, NARROW),
    class("EM8", EM, 1.45, (4, 3.0), (2, 3.0), 1.05, WIDE),
    class("EM9", EM, 2.1, (4, 3.5), (2, 4.0), 1.63, WIDE),
    class("IT1", IT, 1.66, (4, 4.5), (2, 5.0), 1.58, WIDE),
    class("IT2", IT, 1.45, (4, 3.0), (2, 3.0), 1.05, WIDE),
    class("IT3", IT, 0.6, (4, 1.5), (4, 3.0), 0.96, NARROW),
    class("IT4", IT, 1.64, (4, 1.5), (4, 3.0), 1.59, WIDE),
    class("AG1", AG, 9.25, (8, 3.0), (8, 3.5), 2.26, NARROW),
    class("AG2", AG, 7.22, (8, 2.1), (8, 2.6), 1.94, NARROW),
    class("AG3", AG, 5.85, (8, 1.95), (8, 2.45), 1.74, NARROW),
];

/// The class called `name` (`EM6`, `it2`: any case).
///
/// # Example
/// ```
/// let em6 = bodyvib_core::sim::classes::input_class("em6").unwrap();
/// assert_eq!((em6.name, em6.rms_m_s2), ("EM6", 1.65));
/// assert!(bodyvib_core::sim::classes::input_class("EM10").is_none());
/// ```
pub fn input_class(name: &str) -> Option<&'static InputClass> {
    CLASSES.iter().find(|c| c.name.eq_ignore_ascii_case(name))
}

impl InputClass {
    /// The target PSD at `frequency_hz` ((m/s²)²/Hz), zero at 0 Hz and
    /// below.
    ///
    /// # Example
    /// EM1 at 2 Hz: 2.82 · (4/3)⁸/(1 + (4/3)⁸) / (1 + 0.8⁸) = 2.1951.
    /// ```
    /// let em1 = bodyvib_core::sim::classes::input_class("EM1").unwrap();
    /// assert!((em1.target_psd(2.0) - 2.1951).abs() < 1e-4);
    /// ```
    pub fn target_psd(&self, frequency_hz: f64) -> f64 {
        if frequency_hz.is_nan() || frequency_hz <= 0.0 {
            return 0.0;
        }
        let (n, hp) = self.high_pass;
        let (m, lp) = self.low_pass;
        let h = (frequency_hz / hp).powi(2 * n as i32);
        let l = (frequency_hz / lp).powi(2 * m as i32);
        self.g * h / (1.0 + h) / (1.0 + l)
    }

    /// The r.m.s. (m/s²) of the target PSD within [`InputClass::band_hz`]:
    /// its integral by Simpson's rule on 20 000 intervals (the PSD is
    /// smooth; the error is far below 10⁻⁶ of the value).
    ///
    /// # Example
    /// ```
    /// let c = bodyvib_core::sim::classes::input_class("EM6").unwrap();
    /// assert!((c.target_rms_m_s2() - 1.648).abs() < 1e-3);
    /// ```
    pub fn target_rms_m_s2(&self) -> f64 {
        let (a, b) = self.band_hz;
        let n = 20_000;
        let h = (b - a) / n as f64;
        let sum: f64 = (0..=n)
            .map(|k| {
                let w = match k {
                    0 => 1.0,
                    k if k == n => 1.0,
                    k if k % 2 == 1 => 4.0,
                    _ => 2.0,
                };
                w * self.target_psd(a + h * k as f64)
            })
            .sum();
        (sum * h / 3.0).sqrt()
    }

    /// The target PSD within the band as the points of a
    /// [`super::signal::Psd`] (200 per decade, log-spaced, band edges
    /// included), scaled so that its r.m.s. is [`InputClass::rms_m_s2`]:
    /// what a generator of the class's test signal draws from.
    ///
    /// # Errors
    /// None for the built-in classes (tested); [`super::signal::SignalError`]
    /// from [`super::signal::Psd::new`] for a class whose band or level is
    /// not valid.
    ///
    /// # Example
    /// ```
    /// let c = bodyvib_core::sim::classes::input_class("EM6").unwrap();
    /// let psd = c.psd()?;
    /// assert!((psd.mean_square().sqrt() - 1.65).abs() < 2e-3);
    /// # Ok::<(), bodyvib_core::sim::signal::SignalError>(())
    /// ```
    pub fn psd(&self) -> Result<super::signal::Psd, super::signal::SignalError> {
        let (a, b) = self.band_hz;
        let decades = (b / a).log10();
        let n = (200.0 * decades).ceil().max(2.0) as usize;
        let scale = (self.rms_m_s2 / self.target_rms_m_s2()).powi(2);
        let points = (0..=n)
            .map(|k| {
                let f = a * (b / a).powf(k as f64 / n as f64);
                (f, scale * self.target_psd(f))
            })
            .collect();
        super::signal::Psd::new(points)
    }
}

/// A class's test signal, made to its stated r.m.s. exactly over the run:
/// Gaussian with the class's PSD ([`InputClass::psd`]: none of it outside
/// the band, as an ideal band filter), drawn from `seed`, then scaled by
/// the factor that gives this realisation of `samples` samples the stated
/// r.m.s. (a random signal's own r.m.s. over 180 s strays by a few per
/// cent from its PSD's). The factor is found by drawing the run once
/// before it starts, so memory stays constant whatever its length.
pub struct ClassSignal {
    class: &'static InputClass,
    generator: super::signal::Generator,
    scale: f64,
}

impl ClassSignal {
    /// The signal of `class` at `fs_hz` for a run of `samples` samples.
    ///
    /// # Errors
    /// [`super::signal::SignalError`] from [`super::signal::Generator::new`]:
    /// a sampling rate that is not finite and positive, or at or below
    /// twice the band's top; [`super::signal::SignalError::Bad`] for no
    /// samples, or more than [`super::stream::MAX_SAMPLES`].
    ///
    /// # Example
    /// Three minutes of EM6 at 1 kHz: its r.m.s. is the class's 1.65 m/s².
    /// ```
    /// use bodyvib_core::sim::classes::{ClassSignal, input_class};
    /// let em6 = input_class("EM6").unwrap();
    /// let mut s = ClassSignal::new(em6, 1000.0, 7, 180_000)?;
    /// let x = s.samples(180_000);
    /// let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    /// assert!((rms - 1.65).abs() < 1e-9);
    /// # Ok::<(), bodyvib_core::sim::signal::SignalError>(())
    /// ```
    pub fn new(
        class: &'static InputClass,
        fs_hz: f64,
        seed: u64,
        samples: u64,
    ) -> Result<ClassSignal, super::signal::SignalError> {
        use super::signal::{Generator, Kind, SignalError};
        if samples == 0 || samples > super::stream::MAX_SAMPLES {
            return Err(SignalError::Bad(format!(
                "{}: {samples} samples: give 1 to {}",
                class.name,
                super::stream::MAX_SAMPLES
            )));
        }
        let kind = Kind::Random {
            psd: class.psd()?,
            seed,
        };
        let mut first = Generator::new(kind.clone(), fs_hz)?;
        let (mut left, mut sum, mut block) = (samples, 0.0, Vec::new());
        while left > 0 {
            let n = left.min(1 << 16) as usize;
            block.clear();
            first.fill(n, &mut block);
            sum += block.iter().map(|v| v * v).sum::<f64>();
            left -= n as u64;
        }
        let rms = (sum / samples as f64).sqrt();
        Ok(ClassSignal {
            class,
            generator: Generator::new(kind, fs_hz)?,
            scale: if rms > 0.0 { class.rms_m_s2 / rms } else { 1.0 },
        })
    }

    /// The class.
    pub fn class(&self) -> &'static InputClass {
        self.class
    }

    /// The next `n` samples (m/s²).
    pub fn samples(&mut self, n: usize) -> Vec<f64> {
        let mut out = Vec::with_capacity(n);
        self.append(n, &mut out);
        out
    }

    fn append(&mut self, n: usize, out: &mut Vec<f64>) {
        let from = out.len();
        self.generator.fill(n, out);
        for v in &mut out[from..] {
            *v *= self.scale;
        }
    }
}

impl super::stream::MotionSource for ClassSignal {
    fn fill(
        &mut self,
        want: usize,
        out: &mut super::stream::InputBlock,
    ) -> Result<usize, super::stream::SourceError> {
        self.append(want, out.accelerations_mut());
        Ok(want)
    }

    fn label(&self) -> &str {
        self.class.name
    }
}
