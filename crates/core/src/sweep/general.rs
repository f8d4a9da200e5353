//! The general path of a sweep: every expression of the model evaluated
//! with the scaled parameters, the system assembled, and the analyses run
//! as for a single model.

use super::draws::factors;
use super::{Curves, Quadrature, SweepError, Variant, Vary, single_or_all};
use crate::frf::frequency_response;
use crate::modal::{ModeKind, undamped_modes};
use crate::model::Model;

/// Evaluates variant `index` with the apparent mass on `grid_hz`.
///
/// # Errors
/// [`SweepError::NoParameter`] for a [`Vary`] whose index names no
/// parameter (the factors' range is not checked here; see [`Sweep::new`](super::Sweep::new));
/// [`SweepError::Model`] when the scaled parameters cannot be evaluated or
/// the model cannot be assembled with them (a factor that makes a mass
/// matrix singular…); [`SweepError::Analysis`] with the error of
/// [`undamped_modes`] or of [`frequency_response`] on `grid_hz` (a bad grid
/// included). Each carries `index`.
pub fn variant(
    model: &Model,
    vary: &[Vary],
    seed: u64,
    index: usize,
    grid_hz: &[f64],
) -> Result<Variant, SweepError> {
    variant_with(
        model,
        vary,
        factors(vary, seed, index, None),
        index,
        (grid_hz, None),
    )
}

/// [`variant`] with its factors `f` given, on the grid and, when there is
/// one, the quadrature's frequencies.
pub(super) fn variant_with(
    model: &Model,
    vary: &[Vary],
    f: Vec<f64>,
    index: usize,
    (grid_hz, quadrature): (&[f64], Option<&Quadrature>),
) -> Result<Variant, SweepError> {
    let mut scale = vec![1.0; model.parameters.len()];
    for (v, &x) in vary.iter().zip(&f) {
        let count = scale.len();
        *scale.get_mut(v.parameter).ok_or(SweepError::NoParameter {
            parameter: v.parameter,
            count,
        })? *= x;
    }
    let m_err = |source| SweepError::Model {
        index,
        source: Box::new(source),
    };
    let a_err = |source| SweepError::Analysis {
        index,
        source: Box::new(source),
    };
    let values = model.parameter_values_scaled(&scale).map_err(m_err)?;
    let sys = model.assemble_with(&values).map_err(m_err)?;
    let modes = undamped_modes(&sys).map_err(a_err)?;
    let excitation = single_or_all(&sys.inputs);
    let r = frequency_response(&sys, &excitation, grid_hz).map_err(a_err)?;
    let curves = Curves {
        apparent_mass: r.apparent_mass().iter().map(|z| z.norm()).collect(),
        outputs: (r.outputs.iter())
            .map(|o| o.values.iter().map(|z| z.norm()).collect())
            .collect(),
    };
    let (am, peaks) = curves.peaks(grid_hz);
    let integrals = match quadrature {
        Some(q) => {
            let r = frequency_response(&sys, &excitation, &q.frequency_hz).map_err(a_err)?;
            let at: Vec<Vec<f64>> = (r.outputs.iter())
                .map(|o| o.values.iter().map(|z| z.norm()).collect())
                .collect();
            q.values(&at)
        }
        None => Vec::new(),
    };
    Ok(Variant {
        index,
        values: vary.iter().map(|v| values.values()[v.parameter]).collect(),
        factors: f,
        frequencies_hz: modes
            .modes
            .iter()
            .filter(|m| m.kind == ModeKind::Elastic)
            .map(|m| m.frequency_hz)
            .collect(),
        peak_hz: am.frequency_hz,
        peak_apparent_mass: am.magnitude,
        transmissibility_peaks: peaks,
        integrals,
        curves: Some(curves),
    })
}
