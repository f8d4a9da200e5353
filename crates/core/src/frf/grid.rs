//! Frequency grids.

use crate::error::{AnalysisError, GridError};

/// How the points of a grid are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spacing {
    /// Equal ratios between neighbours.
    Log,
    /// Equal differences between neighbours.
    Linear,
}

/// The paper's range: 0.3–20 Hz.
pub const DEFAULT_FROM_HZ: f64 = 0.3;
/// The paper's range: 0.3–20 Hz.
pub const DEFAULT_TO_HZ: f64 = 20.0;
/// Default number of points.
pub const DEFAULT_POINTS: usize = 200;

/// A checked list of frequencies (Hz, each finite and positive), or the
/// reason it could not be made (which every analysis given it returns).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid(Result<Vec<f64>, AnalysisError>);

impl Grid {
    /// `points` log-spaced frequencies from `from_hz` to `to_hz` inclusive.
    /// A grid that cannot be made is refused, with its reason, by the
    /// analysis it is given to ([`Grid::try_log`] says so at once).
    pub fn log(from_hz: f64, to_hz: f64, points: usize) -> Grid {
        Grid(grid(from_hz, to_hz, points, Spacing::Log))
    }

    /// As [`Grid::log`], returning why a grid cannot be made.
    ///
    /// # Errors
    /// [`AnalysisError::BadGrid`] for non-positive or non-finite ends, ends
    /// in the wrong order, no points or more than the limit.
    pub fn try_log(from_hz: f64, to_hz: f64, points: usize) -> Result<Grid, AnalysisError> {
        let g = Grid::log(from_hz, to_hz, points);
        g.checked().map(|_| g.clone())
    }

    /// `points` linearly spaced frequencies.
    ///
    /// # Errors
    /// As [`Grid::try_log`].
    pub fn linear(from_hz: f64, to_hz: f64, points: usize) -> Result<Grid, AnalysisError> {
        grid(from_hz, to_hz, points, Spacing::Linear).map(|v| Grid(Ok(v)))
    }

    /// Given frequencies.
    ///
    /// # Errors
    /// As [`check_list`].
    pub fn of(frequencies_hz: Vec<f64>) -> Result<Grid, AnalysisError> {
        check_list(&frequencies_hz)?;
        Ok(Grid(Ok(frequencies_hz)))
    }

    /// The frequencies (Hz), or why there are none.
    ///
    /// # Errors
    /// [`AnalysisError::BadGrid`] when the grid could not be made.
    pub fn checked(&self) -> Result<&[f64], AnalysisError> {
        self.0.as_deref().map_err(Clone::clone)
    }
}

/// `points` frequencies from `from_hz` to `to_hz` inclusive.
///
/// # Errors
/// [`AnalysisError::BadFrequency`] for an end that is not finite or lies
/// outside [`FREQUENCY_RANGE_HZ`], [`AnalysisError::BadGrid`] for ends in
/// the wrong order, no
/// points, one point between two different ends, or more than the limit.
pub fn grid(
    from_hz: f64,
    to_hz: f64,
    points: usize,
    spacing: Spacing,
) -> Result<Vec<f64>, AnalysisError> {
    for f in [from_hz, to_hz] {
        check(f)?;
    }
    if to_hz < from_hz {
        return Err(GridError::Reversed { from_hz, to_hz }.into());
    }
    match points {
        0 => Err(GridError::NoPoints.into()),
        p if p > MAX_POINTS => Err(GridError::TooManyPoints {
            points: p,
            limit: MAX_POINTS,
        }
        .into()),
        1 if from_hz != to_hz => Err(GridError::OnePointForARange.into()),
        1 => Ok(vec![from_hz]),
        _ => {
            let last = (points - 1) as f64;
            let mut out: Vec<f64> = (0..points)
                .map(|i| {
                    let t = i as f64 / last;
                    match spacing {
                        Spacing::Log => from_hz * (to_hz / from_hz).powf(t),
                        Spacing::Linear => from_hz + (to_hz - from_hz) * t,
                    }
                })
                .collect();
            out[points - 1] = to_hz;
            Ok(out)
        }
    }
}

/// Checks an explicit list of frequencies.
///
/// # Errors
/// [`AnalysisError::BadGrid`] for an empty list or one of more than
/// [`MAX_POINTS`] (as a grid), [`AnalysisError::BadFrequency`] for a
/// frequency that is not finite or lies outside [`FREQUENCY_RANGE_HZ`].
pub fn check_list(frequencies_hz: &[f64]) -> Result<(), AnalysisError> {
    if frequencies_hz.is_empty() {
        return Err(GridError::EmptyList.into());
    }
    if frequencies_hz.len() > MAX_POINTS {
        return Err(GridError::TooManyPoints {
            points: frequencies_hz.len(),
            limit: MAX_POINTS,
        }
        .into());
    }
    frequencies_hz.iter().try_for_each(|&f| check(f))
}

/// Frequencies outside this range (Hz) overflow ω² or lose it to underflow.
pub const FREQUENCY_RANGE_HZ: (f64, f64) = (1e-9, 1e9);

/// Most points a grid may have.
pub const MAX_POINTS: usize = 10_000_000;

fn check(f: f64) -> Result<(), AnalysisError> {
    if f.is_finite() && f >= FREQUENCY_RANGE_HZ.0 && f <= FREQUENCY_RANGE_HZ.1 {
        Ok(())
    } else {
        Err(AnalysisError::BadFrequency(f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_grid_has_equal_ratios_and_exact_ends() {
        let g = grid(0.3, 20.0, 200, Spacing::Log).unwrap();
        assert_eq!((g[0], g[199]), (0.3, 20.0));
        let r = g[1] / g[0];
        for w in g.windows(2) {
            assert!((w[1] / w[0] - r).abs() < 1e-12);
        }
        let l = grid(1.0, 3.0, 5, Spacing::Linear).unwrap();
        assert_eq!(l, [1.0, 1.5, 2.0, 2.5, 3.0]);
    }

    #[test]
    fn bad_grids_are_refused() {
        assert_eq!(
            grid(0.0, 20.0, 10, Spacing::Log),
            Err(AnalysisError::BadFrequency(0.0))
        );
        let says = |r: Result<Vec<f64>, AnalysisError>, e: GridError, text: &str| {
            let err = r.unwrap_err();
            assert_eq!(err, AnalysisError::BadGrid(e));
            assert_eq!(err.to_string(), text);
        };
        says(
            grid(5.0, 1.0, 10, Spacing::Log),
            GridError::Reversed {
                from_hz: 5.0,
                to_hz: 1.0,
            },
            "the grid ends (1 Hz) below where it starts (5 Hz)",
        );
        says(
            grid(1.0, 2.0, 0, Spacing::Log),
            GridError::NoPoints,
            "a grid needs at least one point",
        );
        says(
            grid(1.0, 2.0, 1, Spacing::Log),
            GridError::OnePointForARange,
            "a grid from one frequency to another needs at least two points",
        );
        says(
            grid(1.0, 2.0, MAX_POINTS + 1, Spacing::Log),
            GridError::TooManyPoints {
                points: MAX_POINTS + 1,
                limit: MAX_POINTS,
            },
            &format!(
                "{} points is more than the {MAX_POINTS} a grid may have",
                MAX_POINTS + 1
            ),
        );
        assert_eq!(
            check_list(&[]).unwrap_err().to_string(),
            "the list of frequencies is empty"
        );
        assert_eq!(grid(2.0, 2.0, 1, Spacing::Log), Ok(vec![2.0]));
        assert!(check_list(&[]).is_err());
        assert_eq!(
            check_list(&[1.0, f64::NAN]).unwrap_err().to_string(),
            "frequency NaN Hz is not positive and finite (or outside 1e-9 to 1e9 Hz)"
        );
        assert!(grid(1.0, 2.0, 20_000_000, Spacing::Log).is_err());
        assert!(check_list(&[1e300]).is_err() && check_list(&[1e-300]).is_err());
    }
}
