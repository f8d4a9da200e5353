//! Records of acceleration read in blocks, in constant memory: CSV (a time
//! column or a given rate, one column per channel) and WAV (PCM 16/24/32-bit
//! integer and 32-bit float).

mod csv;
mod duration;
mod memory;
mod pcm;
mod wav;
pub mod write;

use std::path::Path;

pub use self::csv::{CsvSource, MAX_LINE_BYTES};
pub use duration::parse_duration;
pub use memory::MemorySource;
pub use wav::WavSource;

use crate::error::ExposureError;

/// How to read a record.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReadOptions {
    /// Sampling rate (Hz) when the file has no time column (CSV); checked
    /// against the file's own rate when it has one.
    pub fs_hz: Option<f64>,
    /// m/s² at digital full scale (WAV); required for integer PCM.
    pub sensitivity: Option<f64>,
}

/// A record read block by block.
pub trait Source: Send {
    /// Sampling rate (Hz).
    fn fs_hz(&self) -> f64;
    /// Channel names (CSV header names; `1`, `2`, … for WAV channels).
    fn channels(&self) -> &[String];
    /// Reads up to `max` samples of every channel into `out` (one vector per
    /// channel, cleared first); returns how many, 0 at the end.
    ///
    /// # Errors
    /// [`MemorySource`] none. [`CsvSource`]: [`ExposureError::Csv`] (with
    /// the line) for a row that is malformed, holds a field that is not a
    /// finite number, or whose time does not follow the last by the
    /// sampling step (within 1 %); [`ExposureError::Io`] when reading fails;
    /// [`ExposureError::Empty`] when the file has no data row at all.
    /// [`WavSource`]: [`ExposureError::NotFinite`] for a float sample that
    /// is NaN or infinite; [`ExposureError::Io`] when reading fails;
    /// [`ExposureError::Wav`] when the file ends before the samples its
    /// header announces. What was read of the block before an error is
    /// unspecified.
    ///
    /// # Panics
    /// [`WavSource`] panics when `out` has fewer vectors than the record has
    /// channels (the others fill as many as there are).
    fn read(&mut self, max: usize, out: &mut [Vec<f64>]) -> Result<usize, ExposureError>;
    /// Work done and, when known, in all (bytes or samples), for progress bars.
    fn progress(&self) -> (u64, Option<u64>);
    /// Samples (per channel) in the record, when known before it is read:
    /// [`WavSource`] and [`MemorySource`]; `None` for a [`CsvSource`].
    fn total_samples(&self) -> Option<u64> {
        None
    }
    /// A reader of samples `start..end` (0-based, clamped to the record) of
    /// the same record, independent of this one and of its position: the
    /// file opened again at `start`, or a view of the samples in memory; so
    /// that stretches of a long record are read on several threads. Its
    /// samples are numbered as in the whole record (in its errors and its
    /// [`Source::progress`]). `None` when the record can only be read in
    /// order: a CSV file or standard input, or a WAV layout that hound
    /// decodes.
    ///
    /// # Errors
    /// [`ExposureError::Io`] when the file cannot be opened again or
    /// positioned.
    fn part(&self, _start: u64, _end: u64) -> Option<Result<Box<dyn Source + '_>, ExposureError>> {
        None
    }
}

/// Opens `path` as WAV (by its `.wav` extension) or else as CSV.
///
/// The path `-` is standard input, read as CSV as it arrives
/// ([`CsvSource::stdin`]); a device or FIFO given by name is refused.
///
/// # Errors
/// As [`WavSource::open`] for a `.wav` or `.wave` path (any case), else as
/// [`CsvSource::open`]: in short [`ExposureError::Io`] for a file that
/// cannot be opened or read, [`ExposureError::Csv`] (with its line) or
/// [`ExposureError::Wav`] for contents that cannot be read,
/// for options that do not fit the file [`ExposureError::NoTimeColumn`] (a
/// CSV without a time column or `fs_hz`), [`ExposureError::NeedsSensitivity`]
/// (an integer WAV without `sensitivity`), [`ExposureError::RateDisagrees`]
/// (a `fs_hz` that disagrees with the file), [`ExposureError::Empty`] for no
/// samples.
///
/// # Example
/// A CSV record with a time column at 100 Hz (its rate is read from the
/// times), then the same samples written as a 32-bit float WAV and read back.
/// ```
/// use bodyvib_exposure::record::write::{SeriesFormat, SeriesWriter};
/// use bodyvib_exposure::record::{ReadOptions, open};
/// let dir = tempfile::tempdir()?;
/// let csv = dir.path().join("seat.csv");
/// let rows: String = (0..500).map(|k| format!("{},{}\n", k as f64 / 100.0, 0.25 * (k % 4) as f64)).collect();
/// std::fs::write(&csv, format!("t,z\n{rows}"))?;
/// let mut record = open(&csv, &ReadOptions::default())?;
/// assert!((record.fs_hz() - 100.0).abs() < 1e-9 && record.channels() == ["z"]);
/// let mut block = vec![Vec::new()];
/// assert_eq!(record.read(1000, &mut block)?, 500);
/// assert_eq!(&block[0][..4], &[0.0, 0.25, 0.5, 0.75]);
///
/// let wav = dir.path().join("seat.wav");
/// let names = [("z".to_string(), "m/s^2".to_string())];
/// let mut w = SeriesWriter::new(SeriesFormat::of_path(&wav), std::fs::File::create(&wav)?, &names, 100.0)?;
/// w.write(&block[0])?;
/// w.finish()?;
/// let mut again = open(&wav, &ReadOptions::default())?;
/// assert_eq!(again.fs_hz(), 100.0);
/// let mut back = vec![Vec::new()];
/// assert_eq!(again.read(1000, &mut back)?, 500);
/// assert_eq!(back, block); // quarters are exact in 32-bit float
/// // Without a time column the rate must be given.
/// std::fs::write(&csv, "z\n0.1\n0.2\n")?;
/// assert!(open(&csv, &ReadOptions::default()).is_err());
/// let options = ReadOptions { fs_hz: Some(50.0), ..ReadOptions::default() };
/// assert_eq!(open(&csv, &options)?.fs_hz(), 50.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn open(path: &Path, options: &ReadOptions) -> Result<Box<dyn Source>, ExposureError> {
    if path.as_os_str() == "-" {
        return Ok(Box::new(CsvSource::stdin(options)?));
    }
    let is_wav = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("wav") || e.eq_ignore_ascii_case("wave"));
    if is_wav {
        Ok(Box::new(WavSource::open(path, options)?))
    } else {
        Ok(Box::new(CsvSource::open(path, options)?))
    }
}

/// Refuses a path that is not a regular file (a device such as `/dev/zero`
/// would be read without end), before it is opened.
fn regular(path: &Path) -> Result<(), ExposureError> {
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => Err(ExposureError::NotRegular),
        _ => Ok(()),
    }
}

/// Refuses a sample that is NaN or infinite.
pub(crate) fn finite(value: f64, channel: &str, sample: u64) -> Result<f64, ExposureError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ExposureError::NotFinite {
            channel: channel.to_string(),
            sample,
            value,
        })
    }
}
