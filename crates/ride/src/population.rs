//! A sweep's variants as exposures: each output's a_w for an input PSD and,
//! for an output of the input's own motion, its SEAT, per variant.
//!
//! The same integral as [`crate::predict`], a_w = (∫ G |H|² |W|² df)^½,
//! put to the sweep as a [`Quadrature`]: Simpson's rule in ln f over the
//! PSD's band, ∫ y df = ∫ y f d(ln f), on [`POINTS_PER_DECADE`] points a
//! decade (at least [`MIN_INTERVALS`] intervals). SEAT is the output's a_w
//! over the input's own, which does not vary.

use bodyvib_core::System;
use bodyvib_core::sim::signal::Psd;
use bodyvib_core::sweep::{Integral, Quadrature, Variant};
use bodyvib_core::units::Motion;
use bodyvib_exposure::Weighting;

use crate::assess::weighting_for;

/// Quadrature points per decade of the PSD's band: a resonance of damping
/// ratio ζ spans about 2ζ of its frequency, so one of ζ = 0.1 has 9 points
/// within its half-power band (the tests hold a_w to 10⁻⁵ of the 4000-point
/// [`crate::predict::predicted_a_w`] for the presets).
pub const POINTS_PER_DECADE: usize = 100;

/// The fewest intervals of the quadrature, however narrow the band.
pub const MIN_INTERVALS: usize = 64;

/// Each output's a_w (and SEAT) as integrals of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Exposure {
    /// The integrals, one per output in the system's order.
    pub quadrature: Quadrature,
    /// What each integral is, in the same order.
    pub columns: Vec<Column>,
    /// The input's own a_w (m/s² or rad/s², weighted as its motion is).
    pub input_a_w: f64,
}

/// One output's exposure.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The output's name.
    pub output: String,
    /// The weighting its acceleration takes.
    pub weighting: Weighting,
    /// The unit of its a_w: `m/s^2` or `rad/s^2`.
    pub unit: String,
    /// Whether it moves as the input does (a like-for-like
    /// transmissibility), so that its SEAT is given.
    pub seat: bool,
}

impl Exposure {
    /// The a_w of every output of `sys` (the sweep's base system) when its
    /// input (or all inputs together) is driven with acceleration PSD
    /// `psd`, each weighted by `weighting`, or when it is `None`, by what
    /// it moves in (Wk along an axis, We about one).
    ///
    /// # Example
    /// ```
    /// use bodyvib_ride::population::Exposure;
    /// use bodyvib_ride::prelude::*;
    /// let model = preset("seated7-on-cushion")?;
    /// let e = Exposure::new(&model.assemble()?, &Psd::band(1.0, 20.0, 0.05)?, None);
    /// assert!(e.columns.iter().any(|c| c.output == "seat_vertical" && c.seat));
    /// // The input's own a_w, as the 4000-point trapezoid rule has it.
    /// let floor = predicted_a_w(&model.assemble()?, "floor", None, Weighting::Wk, &Psd::band(1.0, 20.0, 0.05)?)?;
    /// assert!((e.input_a_w / floor - 1.0).abs() < 1e-5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(sys: &System, psd: &Psd, weighting: Option<Weighting>) -> Exposure {
        let (a, b) = (psd.bottom_hz(), psd.top_hz());
        let decades = (b / a).log10();
        let mut n = ((POINTS_PER_DECADE as f64 * decades).ceil() as usize).max(MIN_INTERVALS);
        n += n % 2; // Simpson's rule takes an even number of intervals.
        let h = (b / a).ln() / n as f64;
        let frequency_hz: Vec<f64> = (0..=n)
            .map(|k| match k {
                0 => a,
                k if k == n => b,
                k => a * (h * k as f64).exp(),
            })
            .collect();
        let rule: Vec<f64> = (0..=n)
            .map(|k| {
                let s = match k {
                    0 => 1.0,
                    k if k == n => 1.0,
                    k if k % 2 == 1 => 4.0,
                    _ => 2.0,
                };
                s * h / 3.0 * frequency_hz[k] * psd.at(frequency_hz[k])
            })
            .collect();
        let weights = |w: Weighting| -> Vec<f64> {
            (rule.iter().zip(&frequency_hz))
                .map(|(r, &f)| r * w.response(f).norm_sqr())
                .collect()
        };
        let input_unit = sys.drive_unit();
        let input_motion = Motion::of_unit(&input_unit);
        let input_weighting = weighting.unwrap_or_else(|| weighting_for(input_motion));
        let input_a_w = weights(input_weighting).iter().sum::<f64>().sqrt();
        let mut columns = Vec::with_capacity(sys.outputs.len());
        let mut integrals = Vec::with_capacity(sys.outputs.len());
        for (j, o) in sys.outputs.iter().enumerate() {
            let motion = Motion::of_unit(&o.unit);
            let w = weighting.unwrap_or_else(|| weighting_for(motion));
            let unit = match motion {
                Some(Motion::Rotation) => "rad/s^2",
                _ => "m/s^2",
            };
            integrals.push(Integral {
                output: j,
                weights: weights(w),
            });
            columns.push(Column {
                output: o.name.clone(),
                weighting: w,
                unit: unit.to_string(),
                seat: sys.transmissibility_unit(o, &input_unit) == "-",
            });
        }
        Exposure {
            quadrature: Quadrature {
                frequency_hz,
                integrals,
            },
            columns,
            input_a_w,
        }
    }

    /// SEAT of each output that has one (`None` for the others), from a
    /// variant's integrals (`bodyvib_core::sweep::Variant::integrals`).
    pub fn seat(&self, integrals: &[f64]) -> Vec<Option<f64>> {
        (self.columns.iter().zip(integrals))
            .map(|(c, a_w)| c.seat.then(|| a_w / self.input_a_w))
            .collect()
    }

    /// The names and units of a sweep's exposure columns: `<output>_a_w`,
    /// then `<output>_seat` where it has one, output after output.
    pub fn names(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for c in &self.columns {
            out.push((format!("{}_a_w", c.output), c.unit.clone()));
            if c.seat {
                out.push((format!("{}_seat", c.output), "-".to_string()));
            }
        }
        out
    }

    /// A variant's values in the order of [`Exposure::names`], from its
    /// integrals.
    pub fn values_into(&self, integrals: &[f64], out: &mut Vec<f64>) {
        for (a_w, seat) in integrals.iter().zip(self.seat(integrals)) {
            out.push(*a_w);
            out.extend(seat);
        }
    }
}

/// A variant's scalars: its natural frequencies and peaks
/// ([`Variant::scalars_into`]), then, under an input PSD, each output's a_w
/// and SEAT ([`Exposure::values_into`]).
pub fn scalars_into(v: &Variant, n_modes: usize, exposure: Option<&Exposure>, out: &mut Vec<f64>) {
    v.scalars_into(n_modes, out);
    if let Some(e) = exposure {
        e.values_into(&v.integrals, out);
    }
}

/// The names of [`scalars_into`]'s values, for a sweep with `outputs`
/// (`bodyvib_core::sweep::Sweep::outputs`).
pub fn scalar_names(
    n_modes: usize,
    outputs: &[(String, String)],
    exposure: Option<&Exposure>,
) -> Vec<String> {
    let mut names = bodyvib_core::sweep::scalar_names(n_modes, outputs);
    if let Some(e) = exposure {
        names.extend(e.names().into_iter().map(|(n, _)| n));
    }
    names
}
