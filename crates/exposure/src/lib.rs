#![deny(missing_docs)]
/*!
Human vibration exposure, independent of any model: frequency weightings
(ISO 8041-1:2017, ISO 2631-2, ISO 5349-1), the ISO 2631-1:1997 (+Amd 1:2010)
evaluation quantities (weighted r.m.s., running r.m.s., MTVV, VDV, MSDV,
crest factor, vibration total value, comfort, health guidance), the daily
exposure A(8) against EU Directive 2002/44/EC, one-third-octave spectra, and
streaming readers for CSV and WAV records.

Accelerations are in m/s² (rotations in rad/s²), times in s, frequencies in Hz.
*/

pub mod assess;
pub mod context;
pub mod daily;
pub mod error;
pub mod evaluate;
pub mod guidance;
pub mod metrics;
pub mod record;
pub mod signal;
pub mod spectrum;
pub mod trace;
pub mod weighting;

pub use error::ExposureError;
pub use weighting::{Weighting, WeightingFilter};
