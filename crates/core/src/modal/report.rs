//! The modes of a system under its own names: the result a program reads
//! (`modes --format json`, the Python package), with coordinates and inputs
//! named rather than numbered.

use std::collections::BTreeMap;

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use super::{DampedMode, DampedModes, LowestModes, Mode, ModeKind, Modes};
use crate::multibody::posture::Posture;
use crate::system::{Coordinate, Input, SparseSystem, System};

impl Serialize for ModeKind {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A damped mode as `kind` plus its own fields; an overdamped pole also
/// gives its time constant −1/λ (s), `null` for a pole at zero.
impl Serialize for DampedMode {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        match self {
            DampedMode::Underdamped {
                omega_rad_s,
                frequency_hz,
                damped_frequency_hz,
                damping_ratio,
                pole,
            } => {
                m.serialize_entry("kind", "underdamped")?;
                m.serialize_entry("omega_rad_s", omega_rad_s)?;
                m.serialize_entry("frequency_hz", frequency_hz)?;
                m.serialize_entry("damped_frequency_hz", damped_frequency_hz)?;
                m.serialize_entry("damping_ratio", damping_ratio)?;
                m.serialize_entry(
                    "pole",
                    &Pole {
                        re: pole.re,
                        im: pole.im,
                    },
                )?;
                m.serialize_entry("unstable", &self.is_unstable())?;
            }
            DampedMode::Overdamped { pole } => {
                m.serialize_entry("kind", "overdamped")?;
                m.serialize_entry("pole", pole)?;
                let tau = (*pole != 0.0).then(|| -1.0 / pole);
                m.serialize_entry("time_constant_s", &tau)?;
                m.serialize_entry("unstable", &self.is_unstable())?;
            }
            DampedMode::RigidBody => {
                m.serialize_entry("kind", "rigid")?;
                m.serialize_entry("pole", &0.0)?;
            }
        }
        m.end()
    }
}

#[derive(Serialize)]
struct Pole {
    re: f64,
    im: f64,
}

/// One undamped mode with its coordinate and input names.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NamedMode {
    /// Its number, from 1, ascending in ω².
    pub mode: usize,
    /// Elastic, rigid or unstable.
    pub kind: ModeKind,
    /// ω (rad/s); for an unstable mode the growth rate √|ω²|.
    pub omega_rad_s: f64,
    /// ω/2π (Hz).
    pub frequency_hz: f64,
    /// The coordinate with the largest share of the kinetic energy.
    pub dominant: String,
    /// Mass-normalised shape, one entry a coordinate (unit/√kg).
    pub shape: Vec<f64>,
    /// Each coordinate's share of the kinetic energy (sums to 1).
    pub energy_shares: Vec<f64>,
    /// Modal effective mass for each input by name (kg for a translational
    /// input); `None` where undefined (a rigid-body mode the input drives).
    pub effective_mass: BTreeMap<String, Option<f64>>,
    /// For a model with bodies: the posture displaced by the shape.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub posture: Option<Posture>,
    /// The factor on the mass-normalised shape that `posture` is drawn at.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub posture_scale: Option<f64>,
}

/// The undamped and damped modes of one system, named.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalReport {
    /// The system's name.
    pub model: String,
    /// Coordinate names, in the order of the shapes' entries.
    pub coordinates: Vec<String>,
    /// Undamped modes, ascending in ω².
    pub modes: Vec<NamedMode>,
    /// Mass carried by each input at low frequency (kg), by input name.
    pub static_mass: BTreeMap<String, Option<f64>>,
    /// Relative eigen-residual of the undamped solution.
    pub residual: f64,
    /// Damped modes, ascending in |λ|.
    pub damped_modes: Vec<DampedMode>,
    /// Relative eigen-residual of the state-space solution.
    pub damped_residual: f64,
    /// For a model with bodies: the posture at rest.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub posture: Option<Posture>,
}

impl ModalReport {
    /// Names the modes of `sys`.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::modal::{ModalReport, damped_modes, undamped_modes};
    /// let sys = bodyvib_core::presets::load("seated7")?.assemble()?;
    /// let r = ModalReport::new(&sys, &undamped_modes(&sys)?, &damped_modes(&sys)?);
    /// assert_eq!(r.modes.len(), 7);
    /// assert_eq!(r.coordinates.len(), sys.n());
    /// assert!(r.static_mass.contains_key(&sys.inputs[0].name));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(sys: &System, modes: &Modes, damped: &DampedModes) -> ModalReport {
        ModalReport {
            model: sys.name.clone(),
            coordinates: sys.coordinates.iter().map(|c| c.name.clone()).collect(),
            modes: named(&sys.coordinates, &sys.inputs, &modes.modes),
            static_mass: by_input(&sys.inputs, &modes.static_mass),
            residual: modes.residual,
            damped_modes: damped.modes.clone(),
            damped_residual: damped.residual,
            posture: None,
        }
    }

    /// Adds the postures of [`Model::postures`](crate::Model::postures):
    /// for each mode (rest, displaced, scale), in the order of the modes.
    pub fn with_postures(mut self, poses: Vec<(Posture, Posture, f64)>) -> ModalReport {
        for (i, (rest, shown, scale)) in poses.into_iter().enumerate() {
            if i == 0 {
                self.posture = Some(rest);
            }
            if let Some(m) = self.modes.get_mut(i) {
                m.posture = Some(shown);
                m.posture_scale = Some(scale);
            }
        }
        self
    }
}

/// Values by input name.
fn by_input(inputs: &[Input], values: &[Option<f64>]) -> BTreeMap<String, Option<f64>> {
    inputs
        .iter()
        .zip(values)
        .map(|(u, v)| (u.name.clone(), *v))
        .collect()
}

/// The modes under the coordinates' and inputs' names, numbered from 1.
fn named(coordinates: &[Coordinate], inputs: &[Input], modes: &[Mode]) -> Vec<NamedMode> {
    modes
        .iter()
        .enumerate()
        .map(|(i, m)| NamedMode {
            mode: i + 1,
            kind: m.kind,
            omega_rad_s: m.omega_rad_s,
            frequency_hz: m.frequency_hz,
            dominant: coordinates[m.dominant].name.clone(),
            shape: m.shape.clone(),
            energy_shares: m.energy_shares.clone(),
            effective_mass: by_input(inputs, &m.effective_mass),
            posture: None,
            posture_scale: None,
        })
        .collect()
}

/// The lowest modes of a sparse model, named (`modes --lowest N --format
/// json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LowestReport {
    /// The system's name.
    pub model: String,
    /// `shift-invert Lanczos`.
    pub method: &'static str,
    /// Coordinate names, in the order of the shapes' entries.
    pub coordinates: Vec<String>,
    /// The lowest undamped modes, ascending in ω².
    pub modes: Vec<NamedMode>,
    /// Relative eigen-residual, as the dense modes'.
    pub residual: f64,
    /// The Lanczos shift σ (rad²/s²).
    pub shift_rad2_s2: f64,
    /// The point below which the eigenvalues were counted (rad²/s²).
    pub checked_below_rad2_s2: f64,
    /// How many eigenvalues lie below it (Sylvester's law of inertia); all
    /// were found.
    pub count_below: usize,
    /// Lanczos steps taken.
    pub steps: usize,
}

impl LowestReport {
    /// Names the lowest modes of `sys`.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::modal::{LowestReport, lowest_modes};
    /// let sys = bodyvib_core::presets::load("seated7")?.assemble_sparse()?;
    /// let r = LowestReport::new(&sys, &lowest_modes(&sys, 2)?);
    /// assert_eq!(r.modes[1].mode, 2);
    /// assert_eq!(r.method, "shift-invert Lanczos");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(sys: &SparseSystem, lowest: &LowestModes) -> LowestReport {
        LowestReport {
            model: sys.name.clone(),
            method: "shift-invert Lanczos",
            coordinates: sys.coordinates.iter().map(|c| c.name.clone()).collect(),
            modes: named(&sys.coordinates, &sys.inputs, &lowest.modes),
            residual: lowest.residual,
            shift_rad2_s2: lowest.shift,
            checked_below_rad2_s2: lowest.checked_below,
            count_below: lowest.count_below,
            steps: lowest.steps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::{damped_modes, undamped_modes};

    #[test]
    fn names_follow_the_system_and_modes_count_from_one() {
        let sys = crate::presets::load("seated7-on-suspension-seat")
            .unwrap()
            .assemble()
            .unwrap();
        let modes = undamped_modes(&sys).unwrap();
        let r = ModalReport::new(&sys, &modes, &damped_modes(&sys).unwrap());
        for (i, (m, raw)) in r.modes.iter().zip(&modes.modes).enumerate() {
            assert_eq!(m.mode, i + 1);
            assert_eq!(m.dominant, sys.coordinates[raw.dominant].name);
        }
        let v = serde_json::to_value(&r).unwrap();
        assert!(v.get("posture").is_none());
        assert_eq!(v["modes"][0]["kind"], "elastic");
        let kinds: Vec<&str> = v["damped_modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d["kind"].as_str().unwrap())
            .collect();
        // The seat's damper alone makes a real pole; the body oscillates.
        assert!(kinds.contains(&"overdamped") && kinds.contains(&"underdamped"));
    }

    #[test]
    fn a_real_pole_gives_its_time_constant() {
        let v = serde_json::to_value(DampedMode::Overdamped { pole: -4.0 }).unwrap();
        assert_eq!(v["time_constant_s"], 0.25);
        assert_eq!(v["unstable"], false);
        let v = serde_json::to_value(DampedMode::Overdamped { pole: 0.0 }).unwrap();
        assert!(v["time_constant_s"].is_null());
    }
}
