#![deny(missing_docs)]
// ModelError carries the file, position, entry and reason of a failed load;
// it is made once per failure, so its size is not worth boxing.
#![allow(clippy::result_large_err)]
/*!
Seated-human vibration models: model files, Lagrange assembly of M, C, K,
modes and frequency responses.

A model is written as the energies of the seed paper (kinetic, potential and
dissipation energies as sums of squares of linear expressions, read from a
`bodyvib-model/1` TOML file); [`Model::assemble`] applies Lagrange's equations
and returns a [`System`]; [`modal`] and [`frf`] analyse it.

# Conventions
- SI units throughout: m, rad, kg, kg·m², N/m, N·s/m, N·m/rad, N·m·s/rad, s, Hz.
- Angular frequencies are named `omega_rad_s`, frequencies `frequency_hz`.
- Undamped mode shapes are mass-normalised: XᵀMX = I.
- Frequency responses use time dependence e^{jωt}; phases in degrees in
  (−180, 180], negative for a lagging response.

# Example
```
let model = bodyvib_core::presets::load("seated7")?;
let system = model.assemble()?;
let modes = bodyvib_core::modal::undamped_modes(&system)?;
assert_eq!(modes.modes.len(), 7);
assert!((modes.modes[0].omega_rad_s - 2.724).abs() < 1e-3);
# Ok::<(), Box<dyn std::error::Error>>(())
```
*/

mod assemble;
pub mod error;
pub mod expr;
pub mod fit;
pub mod frf;
pub mod modal;
pub mod model;
pub mod multibody;
pub mod nonlinear;
pub mod presets;
pub mod reference;
pub mod scaling;
pub mod sensitivity;
pub mod sim;
pub mod sweep;
pub mod system;
pub mod terms;
pub mod units;

pub use error::{AnalysisError, GridError};
pub use model::{Model, ModelError};
pub use system::System;
