//! Frequency responses to base motion: transmissibility of every output,
//! apparent mass and driving-point impedance.
//!
//! Conventions: time dependence e^{jωt}; the input moves with displacement
//! amplitude 1 (so its acceleration is −ω²). Transmissibility is output
//! acceleration / input acceleration (= displacement ratio; dimensionless for
//! a translation, rad/m for a rotation); apparent mass is force / input
//! acceleration (kg), impedance is force / input velocity (N·s/m). Phases are
//! in degrees in (−180, 180]; a lagging response has a negative phase.

pub mod batch;
mod grid;
mod lanes;
pub mod peaks;
pub(crate) mod plan;
pub mod solves;
mod wire;

pub use grid::{
    DEFAULT_FROM_HZ, DEFAULT_POINTS, DEFAULT_TO_HZ, FREQUENCY_RANGE_HZ, Grid, Spacing, check_list,
    grid,
};
pub use peaks::Peak;

/// Which inputs move (the name the library-first API uses: `Input::All`).
pub type Input = Excitation;
pub use plan::{Method, Plan, Point};
/// Complex numbers of the responses (faer's `c64`, i.e. `num_complex::Complex<f64>`).
pub type Complex = faer::c64;

use faer::c64;

use crate::error::AnalysisError;
use crate::system::System;

/// Which inputs move.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Excitation {
    /// One input moves; the others are held still.
    Input(String),
    /// All inputs move together with the same motion.
    All,
}

impl Excitation {
    /// The excitation a name chooses, as every command's `--input` does:
    /// `all` moves every input together (unless the model has an input
    /// called `all`), another name that input alone; without a name, the
    /// model's only input, or all of them. A name is not checked here:
    /// the analysis refuses one the model does not have
    /// ([`AnalysisError::UnknownInput`]).
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::frf::Excitation;
    /// let sys = bodyvib_core::presets::load("seated-upright")?.assemble()?;
    /// assert_eq!(Excitation::choose(&sys, None), Excitation::All);
    /// assert_eq!(Excitation::choose(&sys, Some("seat")), Excitation::Input("seat".into()));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn choose(sys: &System, name: Option<&str>) -> Excitation {
        match name {
            Some("all") if sys.input_index("all").is_none() => Excitation::All,
            Some(name) => Excitation::Input(name.to_string()),
            None if sys.m() == 1 => Excitation::Input(sys.inputs[0].name.clone()),
            None => Excitation::All,
        }
    }
}

/// One output's transmissibility over the frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputResponse {
    /// The output's name.
    pub name: String,
    /// Unit of the ratio (`-`, `rad/m`…).
    pub unit: String,
    /// Complex transmissibility at each frequency.
    pub values: Vec<c64>,
}

/// The frequency response of a system to one excitation.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// Model name.
    pub model: String,
    /// Input name, or `all`.
    pub input: String,
    /// Unit of the input displacement (`m`, `rad`; empty when mixed).
    pub input_unit: String,
    /// Frequencies (Hz).
    pub frequency_hz: Vec<f64>,
    /// Force of the moving inputs on the body per unit input displacement (N/m).
    pub force: Vec<c64>,
    /// Transmissibility of each output.
    pub outputs: Vec<OutputResponse>,
    /// How the response was computed.
    pub method: Method,
}

/// Units of the force-based quantities for an input unit (ASCII).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ForceUnits {
    /// Of the apparent mass: `kg` for a translation, `kg*m^2` for a rotation.
    pub apparent_mass: &'static str,
    /// Of the impedance: `N*s/m` or `N*m*s/rad`.
    pub impedance: &'static str,
}

impl FrequencyResponse {
    /// Units of the apparent mass and impedance, from the input's unit.
    pub fn force_units(&self) -> ForceUnits {
        match self.input_unit.as_str() {
            "m" => ForceUnits {
                apparent_mass: "kg",
                impedance: "N*s/m",
            },
            "rad" => ForceUnits {
                apparent_mass: "kg*m^2",
                impedance: "N*m*s/rad",
            },
            _ => ForceUnits {
                apparent_mass: "?",
                impedance: "?",
            },
        }
    }

    /// Apparent mass F / (input acceleration) (kg) at each frequency.
    pub fn apparent_mass(&self) -> Vec<c64> {
        self.scaled_force(|w| c64::new(-w * w, 0.0))
    }

    /// Driving-point impedance F / (input velocity) (N·s/m) at each frequency.
    pub fn impedance(&self) -> Vec<c64> {
        self.scaled_force(|w| c64::new(0.0, w))
    }

    /// The apparent mass's peak inside the grid (kg; interpolated, see
    /// [`peaks`]), or `None` when it is largest at an end of the grid.
    pub fn apparent_mass_peak(&self) -> Option<Peak> {
        let m: Vec<f64> = self.apparent_mass().iter().map(|v| v.norm()).collect();
        peaks::peak(&self.frequency_hz, &m)
    }

    /// Each output's transmissibility peak inside the grid, by name (outputs
    /// largest at an end of the grid are left out).
    pub fn peaks(&self) -> Vec<(String, Peak)> {
        self.outputs
            .iter()
            .filter_map(|o| {
                let m: Vec<f64> = o.values.iter().map(|v| v.norm()).collect();
                peaks::peak(&self.frequency_hz, &m).map(|p| (o.name.clone(), p))
            })
            .collect()
    }

    fn scaled_force(&self, divisor: impl Fn(f64) -> c64) -> Vec<c64> {
        self.force
            .iter()
            .zip(&self.frequency_hz)
            .map(|(f, hz)| f / divisor(2.0 * std::f64::consts::PI * hz))
            .collect()
    }
}

/// The excitation vector (one amplitude per input) and its label.
///
/// # Errors
/// [`AnalysisError::NoInputs`] when `sys` has no inputs (whatever the
/// excitation); [`AnalysisError::UnknownInput`], with the inputs there are,
/// for an [`Excitation::Input`] that names none of them.
pub fn excitation_vector(
    sys: &System,
    excitation: &Excitation,
) -> Result<(Vec<f64>, String), AnalysisError> {
    if sys.m() == 0 {
        return Err(AnalysisError::NoInputs(sys.name.clone()));
    }
    match excitation {
        Excitation::All => Ok((vec![1.0; sys.m()], "all".to_string())),
        Excitation::Input(name) => {
            let j = sys
                .input_index(name)
                .ok_or_else(|| AnalysisError::UnknownInput {
                    model: sys.name.clone(),
                    name: name.clone(),
                    available: sys.inputs.iter().map(|u| u.name.clone()).collect(),
                })?;
            let mut e = vec![0.0; sys.m()];
            e[j] = 1.0;
            Ok((e, name.clone()))
        }
    }
}

impl System {
    /// The frequency response to `excitation` over `grid`; see
    /// [`frequency_response`].
    ///
    /// # Errors
    /// As [`frequency_response`], and the reason a [`Grid`] could not be made.
    pub fn frequency_response(
        &self,
        excitation: Excitation,
        grid: &Grid,
    ) -> Result<FrequencyResponse, AnalysisError> {
        frequency_response(self, &excitation, grid.checked()?)
    }
}

/// The frequency response of `sys` at `frequencies_hz` (each > 0).
///
/// # Errors
/// [`AnalysisError::BadGrid`] / [`AnalysisError::BadFrequency`] for an empty
/// list or a frequency that is not finite or outside
/// [`FREQUENCY_RANGE_HZ`];
/// [`AnalysisError::NoInputs`] and [`AnalysisError::UnknownInput`] for the
/// excitation (see [`excitation_vector`]); [`AnalysisError::Singular`] at an
/// undamped resonance hit exactly; [`AnalysisError::NotFinite`] for values
/// beyond double precision; [`AnalysisError::Nonlinear`] for a system with
/// nonlinear elements. An eigen-analysis that fails or is
/// inaccurate is not an error: the plan then solves directly (see
/// [`Plan::new`]).
pub fn frequency_response(
    sys: &System,
    excitation: &Excitation,
    frequencies_hz: &[f64],
) -> Result<FrequencyResponse, AnalysisError> {
    check_list(frequencies_hz)?;
    let (e, label) = excitation_vector(sys, excitation)?;
    let plan = Plan::new(sys, &e)?;
    respond(sys, &plan, label, frequencies_hz)
}

/// Evaluates a prepared plan over the frequencies.
///
/// # Errors
/// As [`frequency_response`], for the frequencies.
pub fn respond(
    sys: &System,
    plan: &Plan,
    input: String,
    frequencies_hz: &[f64],
) -> Result<FrequencyResponse, AnalysisError> {
    let p = frequencies_hz.len();
    let mut force = Vec::with_capacity(p);
    let mut columns = vec![Vec::with_capacity(p); plan.outputs()];
    plan.eval_many(frequencies_hz, &mut force, &mut columns)?;
    let finite = |z: &Complex| z.re.is_finite() && z.im.is_finite();
    if !(force.iter().all(finite) && columns.iter().flatten().all(finite)) {
        return Err(AnalysisError::NotFinite("frequency response's values"));
    }
    let input_unit = match sys.input_index(&input) {
        Some(j) => sys.inputs[j].unit.clone(),
        None => common_unit(sys),
    };
    let outputs = sys
        .outputs
        .iter()
        .zip(columns)
        .map(|(o, values)| OutputResponse {
            name: o.name.clone(),
            unit: sys.transmissibility_unit(o, &input_unit),
            values,
        })
        .collect();
    Ok(FrequencyResponse {
        model: sys.name.clone(),
        input,
        input_unit,
        frequency_hz: frequencies_hz.to_vec(),
        force,
        outputs,
        method: plan.method(),
    })
}

pub(crate) fn common_unit(sys: &System) -> String {
    let first = sys
        .inputs
        .first()
        .map(|u| u.unit.clone())
        .unwrap_or_default();
    if sys.inputs.iter().all(|u| u.unit == first) {
        first
    } else {
        String::new()
    }
}

/// `deg` (°) along frequency with whole turns added where it jumps by more
/// than half a turn between neighbours: a phase continuous along frequency
/// (a jump of more than 180° is taken as a whole turn added or lost).
///
/// # Example
/// ```
/// // −170° then 170°: a fall of 20°, not a rise of 340°.
/// assert_eq!(bodyvib_core::frf::unwrap_deg(&[-170.0, 170.0]), vec![-170.0, -190.0]);
/// ```
pub fn unwrap_deg(deg: &[f64]) -> Vec<f64> {
    let mut turns = 0.0;
    let mut out = Vec::with_capacity(deg.len());
    let mut last: Option<f64> = None;
    for &d in deg {
        if let Some(prev) = last.filter(|p| p.is_finite() && d.is_finite()) {
            turns += -360.0 * ((d - prev) / 360.0).round();
        }
        out.push(d + turns);
        last = Some(d);
    }
    out
}

/// Magnitude and phase in degrees in (−180, 180].
pub fn polar_deg(z: c64) -> (f64, f64) {
    let mut phase = z.im.atan2(z.re).to_degrees();
    if phase <= -180.0 {
        phase += 360.0;
    }
    (z.norm(), phase)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrapping_removes_whole_turns_only() {
        // A phase falling steadily by 50° a step, as wrapped into ±180°.
        let true_deg: Vec<f64> = (0..20).map(|k| -50.0 * f64::from(k)).collect();
        let wrapped: Vec<f64> = true_deg
            .iter()
            .map(|d| (d + 180.0).rem_euclid(360.0) - 180.0)
            .collect();
        let un = unwrap_deg(&wrapped);
        for (a, b) in un.iter().zip(&true_deg) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    #[test]
    fn phase_is_in_the_half_open_interval() {
        assert_eq!(polar_deg(c64::new(-1.0, -0.0)).1, 180.0);
        assert_eq!(polar_deg(c64::new(-1.0, 0.0)).1, 180.0);
        assert!((polar_deg(c64::new(0.0, -2.0)).1 + 90.0).abs() < 1e-12);
        assert_eq!(polar_deg(c64::new(0.0, -2.0)).0, 2.0);
    }
}
