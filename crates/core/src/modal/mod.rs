//! Modal analysis: undamped modes (K x = ω² M x) and damped modes (poles of
//! the state-space form).

mod damped;
mod lanczos;
pub mod lowest;
mod passive;
mod pencil;
mod products;
mod report;
pub(crate) mod state;
mod undamped;

pub use damped::{DampedMode, DampedModes, damped_modes};
pub use lowest::{LowestModes, lowest_modes};
pub use passive::{Passivity, passivity};
pub use pencil::MAX_FACTOR_VALUES;
pub use report::{LowestReport, ModalReport, NamedMode};
pub use state::{Solver, StateEigen, state_eigen, state_matrix};
pub use undamped::{Mode, ModeKind, Modes, undamped_modes};
pub(crate) use undamped::{classify, frobenius, mass_factor};
