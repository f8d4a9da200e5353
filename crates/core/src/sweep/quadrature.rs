//! Weighted mean squares of the outputs' responses, one scalar per
//! variant each: √(Σᵢ wᵢ |Hᵢ|²) at the quadrature's own frequencies.
//!
//! Core knows nothing of PSDs' origins or of frequency weightings: a caller
//! (bodyvib-ride) folds an input PSD G, a weighting W and its rule's
//! weights into wᵢ = ρᵢ G(fᵢ) |W(fᵢ)|², and the value is then the output's
//! weighted r.m.s. a_w = (∫ G |H|² |W|² df)^½ for that input.

/// Frequencies and weights of the integrals a sweep gives per variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrature {
    /// The frequencies (Hz), each finite and > 0 (in any order): solved
    /// besides the sweep's grid.
    pub frequency_hz: Vec<f64>,
    /// The integrals, in the order [`super::Variant::integrals`] gives them.
    pub integrals: Vec<Integral>,
}

/// One integral: an output's |transmissibility|² weighted at the
/// quadrature's frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct Integral {
    /// The output, as an index into [`super::Sweep::outputs`].
    pub output: usize,
    /// The weight at each frequency (≥ 0, finite): its unit is the
    /// integral's squared over the transmissibility's squared.
    pub weights: Vec<f64>,
}

impl Quadrature {
    /// Why the quadrature does not fit a sweep with `outputs` outputs, if
    /// it does not.
    pub(super) fn check(&self, outputs: usize) -> Result<(), String> {
        crate::frf::check_list(&self.frequency_hz).map_err(|e| e.to_string())?;
        for (k, q) in self.integrals.iter().enumerate() {
            if q.output >= outputs {
                return Err(format!(
                    "integral {k}: output {} but the model has {outputs}",
                    q.output
                ));
            }
            if q.weights.len() != self.frequency_hz.len() {
                return Err(format!(
                    "integral {k}: {} weights for {} frequencies",
                    q.weights.len(),
                    self.frequency_hz.len()
                ));
            }
            if let Some(w) = q.weights.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
                return Err(format!(
                    "integral {k}: weight {w} (each must be finite and ≥ 0)"
                ));
            }
        }
        Ok(())
    }

    /// The integrals' values from the outputs' magnitudes at the
    /// quadrature's frequencies (`magnitudes[output][i]`).
    pub(super) fn values(&self, magnitudes: &[Vec<f64>]) -> Vec<f64> {
        self.integrals
            .iter()
            .map(|q| {
                let h = &magnitudes[q.output];
                q.weights
                    .iter()
                    .zip(h)
                    .map(|(w, h)| w * h * h)
                    .sum::<f64>()
                    .sqrt()
            })
            .collect()
    }
}
