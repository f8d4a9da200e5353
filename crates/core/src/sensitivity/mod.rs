//! Global sensitivity of a model's outputs to its uncertain inputs, on the
//! unit hypercube (each input a probability, mapped to its distribution by
//! the caller): Sobol first-order and total indices ([`sobol`]) from
//! Saltelli's sampling with Jansen's estimators and bootstrap confidence
//! intervals, and Morris's elementary effects ([`morris`]) as the cheap
//! screen.
//!
//! The samples are pseudo-random (SplitMix64 streams, one per row), not a
//! quasi-random sequence: the estimators converge as 1/√N and the
//! intervals say how far.

pub mod analysis;
pub mod morris;
pub mod sobol;

/// SplitMix64: one stream per row of a design, so a design is the same
/// whatever the order rows are made in.
pub(crate) struct Stream(u64);

impl Stream {
    /// The stream of row `row` of the design seeded by `seed`, for `what`
    /// (distinct designs from one seed).
    pub(crate) fn new(seed: u64, what: u64, row: u64) -> Stream {
        let mut s = Stream(
            seed ^ what.wrapping_mul(0xA24B_AED4_963E_E407)
                ^ row.wrapping_mul(0x9FB2_1C65_1E98_DF25),
        );
        s.next();
        s
    }

    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1): never 0 or 1, so an inverse CDF is finite.
    pub(crate) fn unit(&mut self) -> f64 {
        ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Uniform in 0..n.
    pub(crate) fn below(&mut self, n: usize) -> usize {
        ((self.next() >> 11) as f64 / (1u64 << 53) as f64 * n as f64) as usize % n.max(1)
    }
}

/// Why a design or an analysis cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SensitivityError {
    /// A size outside its range.
    #[error("{0}")]
    Size(String),
    /// Outputs not of the design's shape.
    #[error("{given} outputs for a design of {expected} points")]
    Shape {
        /// Given.
        given: usize,
        /// Expected.
        expected: usize,
    },
    /// An output that does not vary over the design (beyond 10⁻¹² of its
    /// mean): it has no indices.
    #[error("the output does not vary over the design: no index")]
    Constant,
    /// An output that is not finite: no index is computed from it.
    #[error("the output at point {point} is not finite ({value})")]
    NotFinite {
        /// The point of the design.
        point: usize,
        /// The value.
        value: f64,
    },
}

/// Checks that every output is finite.
pub(crate) fn finite(y: &[f64]) -> Result<(), SensitivityError> {
    match y.iter().position(|v| !v.is_finite()) {
        Some(point) => Err(SensitivityError::NotFinite {
            point,
            value: y[point],
        }),
        None => Ok(()),
    }
}
