//! `evaluate --export-weighted`: each axis's weighted signal, block by
//! block as the evaluation makes it, gathered into rows of a series file.

use anyhow::Result;
use bodyvib_exposure::evaluate::AxisSpec;
use bodyvib_exposure::{ExposureError, Weighting};

use crate::output::Series;

/// The weighted signals of every axis, as rows in a file.
pub(super) struct Export {
    series: Series,
    /// Samples of each axis not yet in a row.
    queues: Vec<std::collections::VecDeque<f64>>,
    row: Vec<f64>,
    /// The file's error, kept to report it with its path.
    pub(super) failed: Option<anyhow::Error>,
}

impl Export {
    pub(super) fn new(
        path: &std::path::Path,
        axes: &[AxisSpec],
        channels: &[String],
        fs: f64,
    ) -> Result<Export> {
        let named: Vec<(String, String)> = axes
            .iter()
            .map(|a| {
                let unit = if a.weighting == Weighting::We {
                    "rad/s^2"
                } else {
                    "m/s^2"
                };
                (
                    format!("{}_{}", channels[a.channel], a.weighting.name()),
                    unit.to_string(),
                )
            })
            .collect();
        Ok(Export {
            series: Series::create(path, &named, fs, None, "time_s")?,
            queues: vec![Default::default(); axes.len()],
            row: Vec::new(),
            failed: None,
        })
    }

    /// Takes a block of axis `axis` and writes every row now complete.
    pub(super) fn push(&mut self, axis: usize, x: &[f64]) -> Result<(), ExposureError> {
        self.queues[axis].extend(x.iter().copied());
        let n = self.queues.iter().map(|q| q.len()).min().unwrap_or(0);
        if n == 0 {
            return Ok(());
        }
        self.row.clear();
        for _ in 0..n {
            for q in &mut self.queues {
                self.row.push(q.pop_front().unwrap_or(0.0));
            }
        }
        match self.series.write(&self.row) {
            Ok(()) => Ok(()),
            Err(e) => {
                let message = e.to_string();
                self.failed = Some(e);
                Err(ExposureError::Io(message))
            }
        }
    }

    pub(super) fn commit(self) -> Result<()> {
        self.series.commit()
    }
}
