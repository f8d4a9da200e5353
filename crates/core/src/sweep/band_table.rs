//! The percentile bands of a sweep's curves: the apparent mass, then each
//! output's transmissibility, each percentile at each grid frequency, from
//! the histograms of [`super::bands::Bands`].

use serde::{Deserialize, Serialize};

use rayon::prelude::*;

use super::bands::{Bands, BandsError};
use super::{Curves, Variant};

/// Most percentiles one sweep gathers.
pub const MAX_PERCENTILES: usize = 99;

/// Why a list of percentiles is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PercentileError {
    /// None, or more than [`MAX_PERCENTILES`].
    #[error("give 1 to {MAX_PERCENTILES} percentiles")]
    Count,
    /// A value outside [0, 100] (or NaN).
    #[error("{0} is not a percentile in [0, 100]")]
    Range(f64),
    /// A value given twice.
    #[error("{0} is given twice")]
    Twice(f64),
}

/// Checks percentiles: each finite in [0, 100], none twice, at most
/// [`MAX_PERCENTILES`].
///
/// # Errors
/// [`PercentileError`] for the first fault found, in that order.
///
/// # Example
/// ```
/// use bodyvib_core::sweep::band_table::check_percentiles;
/// assert!(check_percentiles(&[5.0, 50.0, 95.0]).is_ok());
/// assert_eq!(check_percentiles(&[5.0, 150.0]).unwrap_err().to_string(),
///     "150 is not a percentile in [0, 100]");
/// ```
pub fn check_percentiles(p: &[f64]) -> Result<(), PercentileError> {
    if p.is_empty() || p.len() > MAX_PERCENTILES {
        return Err(PercentileError::Count);
    }
    if let Some(bad) = p.iter().find(|x| !(0.0..=100.0).contains(*x)) {
        return Err(PercentileError::Range(*bad));
    }
    for (i, a) in p.iter().enumerate() {
        if p[..i].contains(a) {
            return Err(PercentileError::Twice(*a));
        }
    }
    Ok(())
}

/// Counts a variant's curves into `bands` (series `curve × points +
/// frequency`, the apparent mass first); `row` is scratch.
///
/// # Errors
/// [`BandsError`] from [`Bands::push`]: curves not of the bands' shape, a
/// magnitude that is not finite.
pub fn push_curves(bands: &mut Bands, c: &Curves, row: &mut Vec<f64>) -> Result<(), BandsError> {
    row.clear();
    row.extend_from_slice(&c.apparent_mass);
    for o in &c.outputs {
        row.extend_from_slice(o);
    }
    bands.push(row)
}

/// The fewest variants a thread takes at a time (each part's bands are
/// merged once).
const MIN_SPLIT: usize = 1024;

/// Variants `range` computed in parallel on the current rayon pool: each
/// made by `make(i)`, its curves (when kept) counted into bands of
/// `series` series (0: none), and turned into `row`; the rows in order,
/// and the bands, which do not depend on how the range was split.
///
/// # Errors
/// The first error of `make` or `row`, or a [`BandsError`] from counting.
pub fn gather<T, E>(
    range: std::ops::Range<usize>,
    series: usize,
    make: impl Fn(usize) -> Result<Variant, E> + Sync,
    row: impl Fn(&Variant) -> Result<T, E> + Sync,
) -> Result<(Vec<T>, Bands), E>
where
    T: Send,
    E: From<BandsError> + Send,
{
    let empty = || (Vec::new(), Bands::new(series), Vec::new());
    let (rows, bands, _) = range
        .into_par_iter()
        .with_min_len(MIN_SPLIT)
        .try_fold(empty, |(mut rows, mut counts, mut scratch), i| {
            let v = make(i)?;
            if let (true, Some(c)) = (series > 0, &v.curves) {
                push_curves(&mut counts, c, &mut scratch)?;
            }
            rows.push(row(&v)?);
            Ok::<_, E>((rows, counts, scratch))
        })
        .try_reduce(empty, |(mut rows, mut counts, s), (more, other, _)| {
            rows.extend(more);
            counts.merge(&other)?;
            Ok((rows, counts, s))
        })?;
    Ok((rows, bands))
}

/// The curves of a sweep and the percentiles of each at each frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandTable {
    /// The curves' names: `apparent_mass`, then each output's.
    pub names: Vec<String>,
    /// Their units (`kg`, then the transmissibilities').
    pub units: Vec<String>,
    /// The percentiles.
    pub percentiles: Vec<f64>,
    /// The grid (Hz).
    pub grid_hz: Vec<f64>,
    /// `values[curve][percentile][frequency]`.
    pub values: Vec<Vec<Vec<f64>>>,
}

/// The column label of percentile `p`: `p5`, `p2.5`.
pub fn label(p: f64) -> String {
    format!("p{p}")
}

impl BandTable {
    /// The percentiles of `bands` (filled by [`push_curves`]) for a sweep
    /// with `outputs` ([`super::Sweep::outputs`]) on `grid_hz`.
    ///
    /// # Example
    /// ```
    /// use bodyvib_core::sweep::band_table::{BandTable, push_curves};
    /// use bodyvib_core::sweep::bands::Bands;
    /// use bodyvib_core::sweep::{Sweep, Vary};
    /// let model = bodyvib_core::presets::load("seated7")?;
    /// let k = model.parameters.iter().position(|p| p.name == "k1z").unwrap();
    /// let grid = [1.0, 4.0];
    /// let sweep = Sweep::new(&model, &[Vary::uniform(k, 0.8, 1.2, 0)], 1, &grid)?
    ///     .keep_curves(true);
    /// let mut bands = Bands::new(grid.len() * (1 + sweep.outputs().len()));
    /// let mut row = Vec::new();
    /// for i in 0..100 {
    ///     push_curves(&mut bands, sweep.variant(i)?.curves.as_ref().unwrap(), &mut row)?;
    /// }
    /// let t = BandTable::new(sweep.outputs(), &grid, &bands, &[5.0, 95.0]);
    /// assert_eq!(t.column(0, 1), "apparent_mass_p95");
    /// assert!(t.values[0][0][1] <= t.values[0][1][1]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        outputs: &[(String, String)],
        grid_hz: &[f64],
        bands: &Bands,
        percentiles: &[f64],
    ) -> BandTable {
        let mut names = vec!["apparent_mass".to_string()];
        let mut units = vec!["kg".to_string()];
        for (n, u) in outputs {
            names.push(n.clone());
            units.push(u.clone());
        }
        let nf = grid_hz.len();
        let values = (0..names.len())
            .map(|c| {
                (percentiles.iter())
                    .map(|&p| (0..nf).map(|i| bands.percentile(c * nf + i, p)).collect())
                    .collect()
            })
            .collect();
        BandTable {
            names,
            units,
            percentiles: percentiles.to_vec(),
            grid_hz: grid_hz.to_vec(),
            values,
        }
    }

    /// The name of curve `curve`'s percentile `k` column:
    /// `<curve>_p<P>` (`apparent_mass_p50`, `head_vertical_p5`).
    pub fn column(&self, curve: usize, k: usize) -> String {
        format!("{}_{}", self.names[curve], label(self.percentiles[k]))
    }
}
