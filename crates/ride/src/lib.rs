#![deny(missing_docs)]
#![allow(clippy::result_large_err)]
/*!
Where a model's response meets the evaluation people are judged by: the
crate above `bodyvib-core` (models, responses) and `bodyvib-exposure`
(weightings, ISO 2631-1), which know nothing of each other.

- [`predict`]: a_w of an output (or of the input) from the frequency
  response and the input's PSD, (∫ G |H|² |W|² df)^½ — SEAT both ways.
- [`population`]: a sweep's variants as exposures: each output's a_w
  and SEAT for an input PSD, per variant.
- [`record`]: a measured record (CSV, WAV) as the source of an input's
  motion in a streamed run (`bodyvib_core::sim::stream`).
- [`assess`]: a run's statistics and the ISO 2631-1 evaluation of its
  inputs and accelerations, each weighted by what it is, streamed beside it.
- [`seat_test`]: the virtual ISO 10326-1 seat test: SEAT of test persons
  on an input class, and the damping test with an inert mass.
- [`prelude`]: the names a program needs, from both crates.

# Example: a model, its modes, its response, a simulation and its evaluation

```
use bodyvib_ride::prelude::*;

let sys = preset("seated7-on-cushion")?.assemble()?;
let modes = sys.undamped_modes()?;
let frf = sys.frequency_response(Input::All, &Grid::log(0.3, 20.0, 200))?;
// One minute of a 4 Hz floor acceleration, 1 m/s² peak, at 1 kHz.
let floor: Vec<f64> = (0..60_000)
    .map(|k| (2.0 * std::f64::consts::PI * 4.0 * k as f64 / 1000.0).sin())
    .collect();
let t = sys.simulate(1000.0, &[("floor", &floor[..])])?;
let head = t.acceleration("occupant.head_vertical")?;
let z = evaluate_signal(1000.0, head, Axis::Z, Context::Health)?;
let f1 = modes.elastic().next().map(|m| m.frequency_hz);
let peak = frf.apparent_mass_peak().map(|p| p.magnitude);
println!("{f1:?} Hz, {peak:?} kg, a_w = {:.3} m/s²", z.weighted.a_w);
assert!(z.weighted.a_w > 0.0);
# Ok::<(), Box<dyn std::error::Error>>(())
```
*/

pub mod assess;
pub mod population;
pub mod predict;
pub mod record;
pub mod seat_test;

pub use bodyvib_core as core;
pub use bodyvib_exposure as exposure;

/// The names most programs need.
pub mod prelude {
    pub use bodyvib_core::frf::{FrequencyResponse, Grid, Input, Peak};
    pub use bodyvib_core::modal::Modes;
    pub use bodyvib_core::presets::load as preset;
    pub use bodyvib_core::sim::signal::Psd;
    pub use bodyvib_core::sim::{Quantity, Simulator, TimeResponse};
    pub use bodyvib_core::{Model, System};
    pub use bodyvib_exposure::Weighting;
    pub use bodyvib_exposure::context::Context;
    pub use bodyvib_exposure::signal::{Axis, evaluate_signal};

    pub use crate::predict::predicted_a_w;
}
