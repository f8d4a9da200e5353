//! Peaks of a response magnitude over a frequency grid: the largest value
//! inside the grid (not at an end), with its frequency and magnitude
//! refined by the parabola through the three grid points around it, in
//! ln f (the vertex of y = a x² + b x + c, x = ln f). One peak finder for
//! every response: transmissibilities, apparent mass, sweep rows.

use serde::{Deserialize, Serialize};

/// A peak of a magnitude curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Frequency of the refined peak (Hz).
    pub frequency_hz: f64,
    /// Refined magnitude (the curve's unit).
    pub magnitude: f64,
    /// The grid point with the largest magnitude.
    pub grid_index: usize,
    /// Its frequency (Hz) and magnitude, as on the grid.
    pub grid_frequency_hz: f64,
    /// Its magnitude.
    pub grid_magnitude: f64,
}

/// The largest of `magnitude` over `frequency_hz` when it lies inside the
/// grid, refined; `None` when it is at an end (the curve rises beyond the
/// grid) or the grid has fewer than three points.
///
/// # Example
/// ```
/// use bodyvib_core::frf::peaks::peak;
/// let f: Vec<f64> = (0..50).map(|i| 1.0 * 1.1f64.powi(i)).collect();
/// // A resonance of a single degree of freedom at 5 Hz, ζ = 0.1.
/// let m: Vec<f64> = f.iter().map(|&f| {
///     let r: f64 = f / 5.0;
///     1.0 / ((1.0 - r * r).powi(2) + (0.2 * r).powi(2)).sqrt()
/// }).collect();
/// let p = peak(&f, &m).unwrap();
/// assert!((p.frequency_hz - 5.0 * (1.0f64 - 2.0 * 0.01).sqrt()).abs() < 0.05);
/// ```
pub fn peak(frequency_hz: &[f64], magnitude: &[f64]) -> Option<Peak> {
    let n = frequency_hz.len().min(magnitude.len());
    if n < 3 {
        return None;
    }
    let (i, m) =
        magnitude[..n]
            .iter()
            .copied()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (i, m)| {
                if m > best.1 { (i, m) } else { best }
            });
    if i == 0 || i + 1 >= n || !m.is_finite() {
        return None;
    }
    let x: Vec<f64> = (i - 1..=i + 1).map(|k| frequency_hz[k].ln()).collect();
    let y = &magnitude[i - 1..=i + 1];
    // Divided differences: y = y0 + d1 (x − x0) + d2 (x − x0)(x − x1).
    let d01 = (y[1] - y[0]) / (x[1] - x[0]);
    let d12 = (y[2] - y[1]) / (x[2] - x[1]);
    let d2 = (d12 - d01) / (x[2] - x[0]);
    let (mut f, mut mag) = (frequency_hz[i], m);
    if d2 < 0.0 && d2.is_finite() {
        let xv = 0.5 * (x[0] + x[1]) - d01 / (2.0 * d2);
        if xv >= x[0] && xv <= x[2] {
            f = xv.exp();
            mag = y[0] + d01 * (xv - x[0]) + d2 * (xv - x[0]) * (xv - x[1]);
        }
    }
    Some(Peak {
        frequency_hz: f,
        magnitude: mag,
        grid_index: i,
        grid_frequency_hz: frequency_hz[i],
        grid_magnitude: m,
    })
}
