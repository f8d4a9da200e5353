//! A record held in memory (simulation output, tests).

use super::Source;
use crate::error::ExposureError;

/// Channels of samples in memory.
#[derive(Debug, Clone)]
pub struct MemorySource {
    fs: f64,
    channels: Vec<String>,
    data: Vec<Vec<f64>>,
    pos: usize,
}

impl MemorySource {
    /// A record at `fs_hz` with named channels of equal length.
    ///
    /// # Errors
    /// [`ExposureError::BadSampleRate`] for a rate that is not finite and
    /// positive; [`ExposureError::Empty`] without channels or when the first
    /// is empty; [`ExposureError::UnequalChannels`] for channels of different lengths;
    /// [`ExposureError::NotFinite`], with the channel and the 1-based sample,
    /// for the first NaN or infinite value.
    ///
    /// # Example
    /// ```
    /// use bodyvib_exposure::ExposureError;
    /// use bodyvib_exposure::record::{MemorySource, Source};
    /// let mut m = MemorySource::new(10.0, vec![("z".into(), vec![1.0, 2.0, 3.0])])?;
    /// let mut out = vec![Vec::new()];
    /// assert_eq!(m.read(2, &mut out)?, 2);
    /// assert_eq!(out[0], [1.0, 2.0]);
    /// assert_eq!(m.read(2, &mut out)?, 1);
    /// assert_eq!(m.read(2, &mut out)?, 0);
    /// assert!(matches!(
    ///     MemorySource::new(10.0, vec![("z".into(), vec![1.0, f64::NAN])]),
    ///     Err(ExposureError::NotFinite { sample: 2, .. })
    /// ));
    /// # Ok::<(), ExposureError>(())
    /// ```
    pub fn new(fs_hz: f64, channels: Vec<(String, Vec<f64>)>) -> Result<Self, ExposureError> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(ExposureError::BadSampleRate(fs_hz));
        }
        let len = channels.first().map_or(0, |c| c.1.len());
        if len == 0 {
            return Err(ExposureError::Empty);
        }
        if channels.iter().any(|c| c.1.len() != len) {
            return Err(ExposureError::UnequalChannels);
        }
        for (name, data) in &channels {
            for (i, &v) in data.iter().enumerate() {
                super::finite(v, name, i as u64 + 1)?;
            }
        }
        let (channels, data) = channels.into_iter().unzip();
        Ok(MemorySource {
            fs: fs_hz,
            channels,
            data,
            pos: 0,
        })
    }
}

impl Source for MemorySource {
    fn fs_hz(&self) -> f64 {
        self.fs
    }

    fn channels(&self) -> &[String] {
        &self.channels
    }

    fn read(&mut self, max: usize, out: &mut [Vec<f64>]) -> Result<usize, ExposureError> {
        let len = self.data[0].len();
        let n = max.min(len - self.pos);
        for (o, d) in out.iter_mut().zip(&self.data) {
            o.clear();
            o.extend_from_slice(&d[self.pos..self.pos + n]);
        }
        self.pos += n;
        Ok(n)
    }

    fn progress(&self) -> (u64, Option<u64>) {
        (self.pos as u64, Some(self.data[0].len() as u64))
    }

    fn total_samples(&self) -> Option<u64> {
        Some(self.data[0].len() as u64)
    }

    fn part(&self, start: u64, end: u64) -> Option<Result<Box<dyn Source + '_>, ExposureError>> {
        let end = (end as usize).min(self.data[0].len());
        let start = (start as usize).min(end);
        Some(Ok(Box::new(View {
            fs: self.fs,
            channels: &self.channels,
            data: &self.data,
            pos: start,
            end,
        })))
    }
}

/// Samples `pos..end` of a [`MemorySource`], read without copying the rest.
struct View<'a> {
    fs: f64,
    channels: &'a [String],
    data: &'a [Vec<f64>],
    pos: usize,
    end: usize,
}

impl Source for View<'_> {
    fn fs_hz(&self) -> f64 {
        self.fs
    }

    fn channels(&self) -> &[String] {
        self.channels
    }

    fn read(&mut self, max: usize, out: &mut [Vec<f64>]) -> Result<usize, ExposureError> {
        let n = max.min(self.end - self.pos);
        for (o, d) in out.iter_mut().zip(self.data) {
            o.clear();
            o.extend_from_slice(&d[self.pos..self.pos + n]);
        }
        self.pos += n;
        Ok(n)
    }

    fn progress(&self) -> (u64, Option<u64>) {
        (self.pos as u64, Some(self.end as u64))
    }
}
