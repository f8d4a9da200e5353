//! What one variant gives: its natural frequencies, its peaks (refined
//! between grid points), its integrals and, when kept, its curves.

use crate::frf::peaks::{Peak, peak};

/// What one variant gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Its index (0-based).
    pub index: usize,
    /// The factor of each [`Vary`](super::Vary), in order.
    pub factors: Vec<f64>,
    /// The varied parameters' values (SI), in order.
    pub values: Vec<f64>,
    /// Undamped natural frequencies of the elastic modes (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Frequency of the apparent mass's peak (Hz): interpolated between
    /// grid points ([`peak`]), or the end of the grid where it is largest.
    pub peak_hz: f64,
    /// Its magnitude (kg).
    pub peak_apparent_mass: f64,
    /// Each output's transmissibility peak, found the same way, in the
    /// order of [`Sweep::outputs`](super::Sweep::outputs).
    pub transmissibility_peaks: Vec<Peak>,
    /// The values of the sweep's integrals ([`Sweep::with_quadrature`](super::Sweep::with_quadrature)),
    /// in order; empty without them.
    pub integrals: Vec<f64>,
    /// The magnitudes on the grid, when the sweep keeps them
    /// ([`Sweep::keep_curves`](super::Sweep::keep_curves)).
    pub curves: Option<Curves>,
}

/// A variant's response magnitudes at each grid frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// |apparent mass| (kg).
    pub apparent_mass: Vec<f64>,
    /// Per output, |transmissibility| (its unit per unit input).
    pub outputs: Vec<Vec<f64>>,
}

/// The peak of `magnitude` inside the grid, refined ([`peak`]); else the
/// grid's largest value (at an end), as it is.
pub fn largest(frequency_hz: &[f64], magnitude: &[f64]) -> Peak {
    peak(frequency_hz, magnitude).unwrap_or_else(|| {
        let (i, m) =
            magnitude
                .iter()
                .copied()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (i, m)| {
                    if m > best.1 || m.is_nan() {
                        (i, m)
                    } else {
                        best
                    }
                });
        let f = frequency_hz.get(i).copied().unwrap_or(f64::NAN);
        Peak {
            frequency_hz: f,
            magnitude: m,
            grid_index: i,
            grid_frequency_hz: f,
            grid_magnitude: m,
        }
    })
}

impl Variant {
    /// Its scalars in the order of [`scalar_names`]: `n_modes` natural
    /// frequencies (NaN where it has fewer), the apparent-mass peak (Hz,
    /// kg) and each output's peak (Hz, magnitude).
    pub fn scalars_into(&self, n_modes: usize, out: &mut Vec<f64>) {
        out.extend((0..n_modes).map(|k| self.frequencies_hz.get(k).copied().unwrap_or(f64::NAN)));
        out.extend([self.peak_hz, self.peak_apparent_mass]);
        for p in &self.transmissibility_peaks {
            out.extend([p.frequency_hz, p.magnitude]);
        }
    }
}

/// The names of [`Variant::scalars_into`]'s values for a model of
/// `n_modes` modes and `outputs` ([`Sweep::outputs`](super::Sweep::outputs)): `f1_hz` …,
/// `apparent_mass_peak_hz`, `apparent_mass_peak_kg`, then
/// `<output>_peak_hz`, `<output>_peak` for each output.
pub fn scalar_names(n_modes: usize, outputs: &[(String, String)]) -> Vec<String> {
    let mut names: Vec<String> = (1..=n_modes).map(|k| format!("f{k}_hz")).collect();
    names.extend([
        "apparent_mass_peak_hz".into(),
        "apparent_mass_peak_kg".into(),
    ]);
    for (o, _) in outputs {
        names.extend([format!("{o}_peak_hz"), format!("{o}_peak")]);
    }
    names
}

impl Curves {
    /// The variant's peaks from its curves on `grid_hz`: the apparent
    /// mass's, then each output's.
    pub(super) fn peaks(&self, grid_hz: &[f64]) -> (Peak, Vec<Peak>) {
        (
            largest(grid_hz, &self.apparent_mass),
            self.outputs.iter().map(|o| largest(grid_hz, o)).collect(),
        )
    }
}
