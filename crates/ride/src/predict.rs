//! a_w from the frequency response and an input PSD:
//!
//! ```text
//! a_w = ( ∫ G(f) |H(f)|² |W(f)|² df )^½
//! ```
//!
//! G the input's acceleration PSD ((m/s²)²/Hz), H the transmissibility of
//! the output from the driven input (H = 1 for the input itself), W the
//! weighting's analog response (ISO 8041-1). The integral runs over the
//! PSD's band on 4000 log-spaced points by the trapezoid rule. With a seat
//! output over a floor input, the ratio of the two is SEAT
//! (docs/simulation.md).

use bodyvib_core::System;
use bodyvib_core::frf::{Excitation, Grid};
use bodyvib_core::sim::signal::Psd;
use bodyvib_exposure::Weighting;

/// Why a prediction cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PredictError {
    /// The response could not be computed.
    #[error(transparent)]
    Analysis(#[from] bodyvib_core::AnalysisError),
    /// No such output.
    #[error("no output `{0}`")]
    NoOutput(String),
}

/// Points of the integration grid.
const POINTS: usize = 4000;

/// a_w (m/s², or rad/s²) of `output` (`None`: the input itself) when
/// `input` is driven with acceleration PSD `psd`, weighted by `w`.
///
/// # Errors
/// [`PredictError`] for an unknown input or output, or a failed response.
///
/// # Example
/// ```
/// use bodyvib_ride::prelude::*;
/// let sys = preset("seated7-on-cushion")?.assemble()?;
/// let psd = Psd::band(1.0, 20.0, 0.05)?;
/// let floor = predicted_a_w(&sys, "floor", None, Weighting::Wk, &psd)?;
/// let seat = predicted_a_w(&sys, "floor", Some("seat_vertical"), Weighting::Wk, &psd)?;
/// let seat_pct = 100.0 * seat / floor;
/// assert!((seat_pct - 91.4).abs() < 0.2); // docs/simulation.md: 91.40 %
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn predicted_a_w(
    sys: &System,
    input: &str,
    output: Option<&str>,
    w: Weighting,
    psd: &Psd,
) -> Result<f64, PredictError> {
    let grid = Grid::log(psd.bottom_hz(), psd.top_hz(), POINTS);
    let freqs = grid.checked()?;
    let gains: Vec<f64> = match output {
        None => vec![1.0; freqs.len()],
        Some(name) => {
            let r = sys.frequency_response(Excitation::Input(input.to_string()), &grid)?;
            let o = r
                .outputs
                .iter()
                .find(|o| o.name == name)
                .ok_or_else(|| PredictError::NoOutput(name.to_string()))?;
            o.values.iter().map(|v| v.norm_sqr()).collect()
        }
    };
    let y: Vec<f64> = freqs
        .iter()
        .zip(&gains)
        .map(|(&f, h2)| psd.at(f) * h2 * w.response(f).norm_sqr())
        .collect();
    let integral: f64 = freqs
        .windows(2)
        .zip(y.windows(2))
        .map(|(f, y)| 0.5 * (y[0] + y[1]) * (f[1] - f[0]))
        .sum();
    Ok(integral.sqrt())
}
