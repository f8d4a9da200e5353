//! Time series written as they are computed, in constant memory: CSV (a
//! `time_s` column, then one column per channel, every number in full
//! precision), WAV (32-bit float, one channel per column; a WAV file holds
//! at most 4 GiB) or NPY (numpy's format, float32, shape (samples,
//! channels), C order; `np.load` reads it). The binary formats carry no
//! names or units: the caller writes them beside the file (see
//! [`SeriesMeta`]). Written by hand: NPY's header is a few bytes of text
//! (<https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html>),
//! and WAV through `hound`.

use std::io::{Seek, SeekFrom, Write};
use std::path::Path;

/// The formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesFormat {
    /// Comma-separated text with a header.
    Csv,
    /// 32-bit float WAV.
    Wav,
    /// numpy float32.
    Npy,
}

/// Why a series cannot be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// The file system refused.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A WAV file's header holds a whole sampling rate.
    #[error("a WAV file needs a whole sampling rate in Hz, not {0} Hz: write .npy or .csv")]
    WavRate(f64),
    /// More than a WAV file can hold.
    #[error(
        "{rows} samples of {channels} channels are more than a WAV file holds (4 GiB): write .npy"
    )]
    WavTooLong {
        /// Samples.
        rows: u64,
        /// Channels.
        channels: usize,
    },
    /// A channel count a format cannot hold, or no channel.
    #[error("{0} channels cannot be written (1 to 65535)")]
    Channels(usize),
    /// The WAV encoder failed.
    #[error("{0}")]
    Wav(String),
}

impl SeriesFormat {
    /// By the file's extension (`.wav`, `.npy`; anything else is CSV).
    pub fn of_path(path: &Path) -> SeriesFormat {
        match path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .as_deref()
        {
            Some("wav") | Some("wave") => SeriesFormat::Wav,
            Some("npy") => SeriesFormat::Npy,
            _ => SeriesFormat::Csv,
        }
    }

    /// Name as in the sidecar (`csv`, `wav`, `npy`).
    pub fn name(self) -> &'static str {
        match self {
            SeriesFormat::Csv => "csv",
            SeriesFormat::Wav => "wav",
            SeriesFormat::Npy => "npy",
        }
    }

    /// Checks that `rows` samples of `channels` fit the format (before
    /// anything is computed, when the length is known).
    ///
    /// # Errors
    /// [`WriteError::WavTooLong`] and [`WriteError::Channels`].
    pub fn check_capacity(self, rows: u64, channels: usize) -> Result<(), WriteError> {
        if channels == 0 || (self == SeriesFormat::Wav && channels > 65535) {
            return Err(WriteError::Channels(channels));
        }
        if self == SeriesFormat::Wav {
            let bytes = (rows as u128) * (channels as u128) * 4 + 64;
            if bytes > u32::MAX as u128 {
                return Err(WriteError::WavTooLong { rows, channels });
            }
        }
        Ok(())
    }
}

/// What the binary formats do not say: written beside them as JSON.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesMeta {
    /// The format of the data file.
    pub format: SeriesFormat,
    /// Sampling rate (Hz); sample k is at t = k / fs_hz.
    pub fs_hz: f64,
    /// Samples written.
    pub samples: u64,
    /// (name, unit) of each channel, in column order.
    pub channels: Vec<(String, String)>,
}

impl SeriesMeta {
    /// As JSON text (keys `format`, `fs_hz`, `samples`, `time`, `channels`
    /// with `name`, `unit`, `column`).
    pub fn to_json(&self) -> String {
        let esc = |s: &str| {
            let mut o = String::with_capacity(s.len() + 2);
            o.push('"');
            for c in s.chars() {
                match c {
                    '"' => o.push_str("\\\""),
                    '\\' => o.push_str("\\\\"),
                    c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
                    c => o.push(c),
                }
            }
            o.push('"');
            o
        };
        let channels: Vec<String> = self
            .channels
            .iter()
            .enumerate()
            .map(|(i, (n, u))| {
                format!(
                    "    {{ \"column\": {i}, \"name\": {}, \"unit\": {} }}",
                    esc(n),
                    esc(u)
                )
            })
            .collect();
        format!(
            "{{\n  \"format\": \"{}\",\n  \"fs_hz\": {},\n  \"samples\": {},\n  \"time\": \"t = k / fs_hz (s), k = 0, 1, ...\",\n  \"channels\": [\n{}\n  ]\n}}\n",
            self.format.name(),
            self.fs_hz,
            self.samples,
            channels.join(",\n")
        )
    }
}

/// Total bytes of the NPY header (magic, version, length, text): a
/// multiple of 64 with room for a shape of any 64-bit size.
const NPY_HEADER: usize = 128;

fn npy_header(rows: u64, channels: usize) -> Vec<u8> {
    let mut text =
        format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {channels}), }}");
    while text.len() < NPY_HEADER - 10 - 1 {
        text.push(' ');
    }
    text.push('\n');
    let mut h = b"\x93NUMPY\x01\x00".to_vec();
    h.extend_from_slice(&(text.len() as u16).to_le_bytes());
    h.extend_from_slice(text.as_bytes());
    h
}

enum Inner<W: Write + Seek> {
    Csv { w: W, line: String },
    Wav(hound::WavWriter<W>),
    Npy { w: W, buf: Vec<u8> },
}

/// A streaming writer of rows (one value per channel a sample).
pub struct SeriesWriter<W: Write + Seek> {
    inner: Inner<W>,
    channels: usize,
    fs: f64,
    rows: u64,
}

impl<W: Write + Seek> SeriesWriter<W> {
    /// Starts a series of `channels` (name, unit) at `fs_hz` in `format`.
    ///
    /// # Errors
    /// [`WriteError`] for a channel count or (WAV) a rate the format cannot
    /// hold, and for a failed write.
    ///
    /// # Example
    /// ```
    /// use bodyvib_exposure::record::write::{SeriesFormat, SeriesWriter};
    /// let names = vec![("a".to_string(), "m/s^2".to_string())];
    /// let mut file = std::io::Cursor::new(Vec::new());
    /// let mut w = SeriesWriter::new(SeriesFormat::Npy, &mut file, &names, 1000.0)?;
    /// w.write(&[0.5, -0.25])?;
    /// w.finish()?;
    /// assert_eq!(file.into_inner().len(), 128 + 2 * 4);
    /// # Ok::<(), bodyvib_exposure::record::write::WriteError>(())
    /// ```
    pub fn new(
        format: SeriesFormat,
        w: W,
        channels: &[(String, String)],
        fs_hz: f64,
    ) -> Result<Self, WriteError> {
        SeriesWriter::with_time_column(format, w, channels, fs_hz, "time_s")
    }

    /// As [`SeriesWriter::new`], a CSV's time column called `time` (`t`,
    /// say, which every reader of records takes for time).
    ///
    /// # Errors
    /// As [`SeriesWriter::new`].
    ///
    /// # Example
    /// ```
    /// use bodyvib_exposure::record::write::{SeriesFormat, SeriesWriter};
    /// let names = [("z".to_string(), "m/s^2".to_string())];
    /// let mut text = std::io::Cursor::new(Vec::new());
    /// let mut w = SeriesWriter::with_time_column(SeriesFormat::Csv, &mut text, &names, 2.0, "t")?;
    /// w.write(&[1.0, 2.0])?;
    /// w.finish()?;
    /// assert_eq!(String::from_utf8(text.into_inner()).unwrap(), "t,z\n0,1e0\n0.5,2e0\n");
    /// # Ok::<(), bodyvib_exposure::record::write::WriteError>(())
    /// ```
    pub fn with_time_column(
        format: SeriesFormat,
        mut w: W,
        channels: &[(String, String)],
        fs_hz: f64,
        time: &str,
    ) -> Result<Self, WriteError> {
        let c = channels.len();
        format.check_capacity(0, c)?;
        let inner = match format {
            SeriesFormat::Csv => {
                let mut header = String::from(time);
                for (name, _) in channels {
                    header.push(',');
                    header.push_str(name);
                }
                header.push('\n');
                w.write_all(header.as_bytes())?;
                Inner::Csv {
                    w,
                    line: String::new(),
                }
            }
            SeriesFormat::Wav => {
                let rate = fs_hz.round();
                if !(rate >= 1.0 && rate <= u32::MAX as f64 && (fs_hz - rate).abs() <= 1e-6 * rate)
                {
                    return Err(WriteError::WavRate(fs_hz));
                }
                let spec = hound::WavSpec {
                    channels: c as u16,
                    sample_rate: rate as u32,
                    bits_per_sample: 32,
                    sample_format: hound::SampleFormat::Float,
                };
                Inner::Wav(
                    hound::WavWriter::new(w, spec).map_err(|e| WriteError::Wav(e.to_string()))?,
                )
            }
            SeriesFormat::Npy => {
                w.write_all(&npy_header(0, c))?;
                Inner::Npy { w, buf: Vec::new() }
            }
        };
        Ok(SeriesWriter {
            inner,
            channels: c,
            fs: fs_hz,
            rows: 0,
        })
    }

    /// Samples written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Appends rows (`channels` values a sample; a partial last row is
    /// ignored).
    ///
    /// # Errors
    /// [`WriteError`] when the file system refuses, or a WAV file would
    /// pass 4 GiB.
    ///
    /// # Example
    /// Two channels at 4 Hz as CSV: the time is k/fs, every value in full
    /// precision.
    /// ```
    /// use bodyvib_exposure::record::write::{SeriesFormat, SeriesWriter};
    /// let names = [("x".to_string(), "m/s^2".to_string()), ("z".to_string(), "m/s^2".to_string())];
    /// let mut text = std::io::Cursor::new(Vec::new());
    /// let mut w = SeriesWriter::new(SeriesFormat::Csv, &mut text, &names, 4.0)?;
    /// w.write(&[0.1, -2.0, 0.5, 3.0, 9.9])?; // the lone 9.9 is no row
    /// assert_eq!(w.rows(), 2);
    /// w.finish()?;
    /// let text = String::from_utf8(text.into_inner()).unwrap();
    /// assert_eq!(text, "time_s,x,z\n0,1e-1,-2e0\n0.25,5e-1,3e0\n");
    /// # Ok::<(), bodyvib_exposure::record::write::WriteError>(())
    /// ```
    pub fn write(&mut self, rows: &[f64]) -> Result<(), WriteError> {
        let c = self.channels;
        let n = rows.len() / c;
        match &mut self.inner {
            Inner::Csv { w, line } => {
                for (i, row) in rows.chunks_exact(c).enumerate() {
                    line.clear();
                    line.push_str(&format!("{}", (self.rows + i as u64) as f64 / self.fs));
                    for v in row {
                        line.push(',');
                        line.push_str(&format!("{v:e}"));
                    }
                    line.push('\n');
                    w.write_all(line.as_bytes())?;
                }
            }
            Inner::Wav(w) => {
                SeriesFormat::Wav.check_capacity(self.rows + n as u64, c)?;
                for &v in &rows[..n * c] {
                    w.write_sample(v as f32)
                        .map_err(|e| WriteError::Wav(e.to_string()))?;
                }
            }
            Inner::Npy { w, buf } => {
                buf.clear();
                for &v in &rows[..n * c] {
                    buf.extend_from_slice(&(v as f32).to_le_bytes());
                }
                w.write_all(buf)?;
            }
        }
        self.rows += n as u64;
        Ok(())
    }

    /// Completes the file (the lengths in the WAV and NPY headers). Give
    /// the writer as `&mut W` to keep it.
    ///
    /// # Errors
    /// [`WriteError`] when the file system refuses.
    pub fn finish(self) -> Result<(), WriteError> {
        match self.inner {
            Inner::Csv { mut w, .. } => Ok(w.flush()?),
            Inner::Wav(w) => w.finalize().map_err(|e| WriteError::Wav(e.to_string())),
            Inner::Npy { mut w, .. } => {
                let end = w.stream_position()?;
                w.seek(SeekFrom::Start(0))?;
                w.write_all(&npy_header(self.rows, self.channels))?;
                w.seek(SeekFrom::Start(end))?;
                Ok(w.flush()?)
            }
        }
    }
}
