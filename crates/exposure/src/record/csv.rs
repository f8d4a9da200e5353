//! CSV records: a header row naming the columns, then one row a sample.
//!
//! A column named `t`, `time`, `t_s` or `time_s` (any case) holds the time in
//! seconds; otherwise the sampling rate must be given. Lines starting with
//! `#` are comments. The time must increase strictly and uniformly: every
//! step within 1 % of Δt, the median step of the first 4096 rows, from which
//! the sampling rate 1/Δt is taken (timestamps rounded to a few digits are
//! accepted; a gap or a repeated time is not).

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use super::{ReadOptions, Source, finite};
use crate::error::ExposureError;

/// Relative tolerance on each time step.
pub const STEP_TOLERANCE: f64 = 0.01;

/// Rows read ahead to learn the sampling rate from the time column.
const READ_AHEAD: usize = 4096;

/// A CSV record.
pub struct CsvSource {
    reader: csv::Reader<Counting<BufReader<Input>>>,
    record: csv::ByteRecord,
    channels: Vec<String>,
    /// Index of each channel's column.
    columns: Vec<usize>,
    time: Option<usize>,
    fs: f64,
    /// t0 and Δt of the time column, once known.
    t0: f64,
    dt: f64,
    samples: u64,
    total_bytes: Option<u64>,
    /// Rows read ahead while finding the rate.
    pending: Vec<Vec<f64>>,
    /// Time of the last row read.
    last_t: f64,
    /// Header of the time column.
    time_name: String,
}

/// Counts the bytes read, for progress.
/// A time column's header: `t`, `time`, `t_s` or `time_s` in any case,
/// with or without a unit in brackets (`t [s]`, `Time (s)`).
fn is_time_header(h: &str) -> bool {
    let name = h
        .split(['[', '('])
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    let unit_ok = match h.find(['[', '(']) {
        None => true,
        Some(i) => {
            let unit: String = h[i..]
                .chars()
                .filter(|c| !matches!(c, '[' | ']' | '(' | ')' | ' '))
                .collect();
            unit == "s"
        }
    };
    unit_ok && matches!(name.as_str(), "t" | "time" | "t_s" | "time_s")
}

/// The longest line read (1 MiB): the CSV reader buffers a whole record,
/// so a file without line breaks must not be read into memory whole.
pub const MAX_LINE_BYTES: usize = 1 << 20;

struct Counting<R> {
    inner: R,
    count: std::sync::Arc<std::sync::atomic::AtomicU64>,
    /// Bytes since the last line break, and the line they are on.
    since_break: usize,
    line: u64,
}

impl<R: Read> Read for Counting<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.count
            .fetch_add(n as u64, std::sync::atomic::Ordering::Relaxed);
        for chunk in buf[..n].split_inclusive(|&b| b == b'\n') {
            self.since_break += chunk.len();
            if self.since_break > MAX_LINE_BYTES + 1 {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!(
                        "line {} is longer than {MAX_LINE_BYTES} bytes (1 MiB): not a line of a CSV record",
                        self.line + 1
                    ),
                ));
            }
            if chunk.last() == Some(&b'\n') {
                self.since_break = 0;
                self.line += 1;
            }
        }
        Ok(n)
    }
}

/// What a CSV record is read from: a file, or standard input.
type Input = Box<dyn Read + Send>;

fn io(e: impl std::fmt::Display) -> ExposureError {
    ExposureError::Io(e.to_string())
}

impl CsvSource {
    /// Opens `path` and reads its header (and, with a time column, enough
    /// rows to know the rate).
    ///
    /// # Errors
    /// [`ExposureError::NotRegular`] for a device, FIFO or directory;
    /// [`ExposureError::Io`] when the file cannot be opened or read, or has
    /// a line longer than [`MAX_LINE_BYTES`];
    /// [`ExposureError::Csv`], with the line, for a header that names no
    /// column (blank, or all numbers), an unnamed or repeated column, no
    /// column besides the time, and, in the rows read ahead, a field that is
    /// not a finite number, a row of the wrong length, text that is not
    /// UTF-8, one row only, or a time that does not increase by a step within
    /// 1 % (`STEP_TOLERANCE`) of the median; [`ExposureError::Empty`] for
    /// no columns at all or, with a time column, no rows;
    /// [`ExposureError::BadSampleRate`] for a `fs_hz` that is not finite and
    /// positive; [`ExposureError::NoTimeColumn`] without a time column and
    /// without `fs_hz`; [`ExposureError::RateDisagrees`] for a `fs_hz` more
    /// than 1 % from the time column's rate.
    pub fn open(path: &Path, options: &ReadOptions) -> Result<Self, ExposureError> {
        super::regular(path)?;
        let file = File::open(path).map_err(io)?;
        let total_bytes = file.metadata().ok().map(|m| m.len());
        Self::from_reader(Box::new(file), total_bytes, options)
    }

    /// Reads a CSV record from standard input, streaming (a pipe from a
    /// logger, `-` on the command line); as [`CsvSource::open`] otherwise.
    ///
    /// # Errors
    /// As [`CsvSource::open`], but a device or pipe is what it reads.
    pub fn stdin(options: &ReadOptions) -> Result<Self, ExposureError> {
        Self::from_reader(Box::new(std::io::stdin()), None, options)
    }

    fn from_reader(
        input: Input,
        total_bytes: Option<u64>,
        options: &ReadOptions,
    ) -> Result<Self, ExposureError> {
        let input = Counting {
            inner: BufReader::with_capacity(1 << 16, input),
            count: Default::default(),
            since_break: 0,
            line: 0,
        };
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(input);
        let headers = reader.headers().map_err(|e| csv_error(&e))?.clone();
        if headers.is_empty() {
            return Err(ExposureError::Empty);
        }
        if headers.iter().all(|h| h.is_empty()) {
            return Err(ExposureError::Csv {
                line: 1,
                message: "the first line must name the columns (e.g. `t,x,y,z` or `z`)".into(),
            });
        }
        if headers.iter().all(|h| h.parse::<f64>().is_ok()) {
            return Err(ExposureError::Csv {
                line: 1,
                message: "the first line must name the columns (e.g. `t,x,y,z` or `z`)".into(),
            });
        }
        if headers.len() == 1
            && let Some(sep) = [';', '\t', '|']
                .into_iter()
                .find(|c| headers[0].contains(*c))
        {
            let shown = if sep == '\t' {
                "tabs".to_string()
            } else {
                format!("`{sep}`")
            };
            return Err(ExposureError::Csv {
                line: 1,
                message: format!(
                    "the columns are separated by {shown}: write them separated by commas (and decimals with a point)"
                ),
            });
        }
        let is_time = |h: &str| is_time_header(h);
        let time = headers.iter().position(is_time);
        let mut channels = Vec::new();
        let mut columns = Vec::new();
        for (i, h) in headers.iter().enumerate() {
            if Some(i) == time {
                continue;
            }
            if h.is_empty() {
                return Err(ExposureError::Csv {
                    line: 1,
                    message: format!("column {} has no name", i + 1),
                });
            }
            if channels.iter().any(|c| c == h) {
                return Err(ExposureError::Csv {
                    line: 1,
                    message: format!("column `{h}` appears twice"),
                });
            }
            channels.push(h.to_string());
            columns.push(i);
        }
        if channels.is_empty() {
            return Err(ExposureError::Csv {
                line: 1,
                message: "no data columns besides the time".into(),
            });
        }
        if let Some(fs) = options.fs_hz
            && !(fs.is_finite() && fs > 0.0)
        {
            return Err(ExposureError::BadSampleRate(fs));
        }
        let mut src = CsvSource {
            reader,
            record: csv::ByteRecord::new(),
            channels,
            columns,
            time,
            fs: options.fs_hz.unwrap_or(0.0),
            t0: 0.0,
            dt: 0.0,
            samples: 0,
            total_bytes,
            pending: Vec::new(),
            last_t: 0.0,
            time_name: time.map(|i| headers[i].to_string()).unwrap_or_default(),
        };
        match (time, options.fs_hz) {
            (None, None) => {
                return Err(ExposureError::NoTimeColumn {
                    columns: src.channels.clone(),
                });
            }
            (None, Some(_)) => {}
            (Some(_), given) => src.find_rate(given)?,
        }
        Ok(src)
    }

    /// Reads ahead up to [`READ_AHEAD`] rows to learn t0 and the median step.
    fn find_rate(&mut self, given: Option<f64>) -> Result<(), ExposureError> {
        let mut rows: Vec<(f64, Vec<f64>, u64)> = Vec::new();
        while rows.len() < READ_AHEAD {
            match self.next_row()? {
                Some((t, values)) => {
                    let line = self.line();
                    if let Some(&(prev, _, _)) = rows.last()
                        && t <= prev
                    {
                        return Err(ExposureError::Csv {
                            line,
                            message: format!(
                                "time does not increase strictly ({t} s after {prev} s)"
                            ),
                        });
                    }
                    rows.push((t, values, line));
                }
                None => break,
            }
        }
        match rows.len() {
            0 => return Err(ExposureError::Empty),
            1 => {
                return Err(ExposureError::Csv {
                    line: rows[0].2,
                    message: "one row is not enough to know the sampling rate".into(),
                });
            }
            _ => {}
        }
        let k = rows.len();
        self.t0 = rows[0].0;
        // The median step: a jump in the rows read ahead cannot bias it.
        let mut steps: Vec<f64> = rows.windows(2).map(|p| p[1].0 - p[0].0).collect();
        steps.sort_by(f64::total_cmp);
        self.dt = steps[steps.len() / 2];
        for pair in rows.windows(2) {
            self.check_time(pair[1].0, pair[0].0, pair[1].2)?;
        }
        let fs = 1.0 / self.dt;
        if let Some(g) = given
            && (g - fs).abs() > STEP_TOLERANCE * g
        {
            let shown = format!("{fs:.6}");
            let shown = shown.trim_end_matches('0').trim_end_matches('.');
            return Err(ExposureError::RateDisagrees {
                given_hz: g,
                file_hz: shown.to_string(),
                what: "time column",
            });
        }
        self.fs = given.unwrap_or(fs);
        self.last_t = rows[k - 1].0;
        self.pending = rows.into_iter().map(|r| r.1).collect();
        Ok(())
    }

    fn line(&self) -> u64 {
        self.record.position().map_or(0, |p| p.line())
    }

    /// The next row as (time, channel values), `None` at the end.
    fn next_row(&mut self) -> Result<Option<(f64, Vec<f64>)>, ExposureError> {
        if !self
            .reader
            .read_byte_record(&mut self.record)
            .map_err(|e| csv_error(&e))?
        {
            return Ok(None);
        }
        let line = self.line();
        let field = |i: usize| -> Result<f64, ExposureError> {
            let raw = self.record.get(i).unwrap_or(b"");
            let text = std::str::from_utf8(raw).unwrap_or("?");
            text.parse::<f64>().map_err(|_| ExposureError::Csv {
                line,
                message: format!("`{text}` is not a number"),
            })
        };
        let t = match self.time {
            Some(i) => field(i).map_err(|e| match e {
                ExposureError::Csv { line, message } => ExposureError::Csv {
                    line,
                    message: format!("{message} (column `{}`)", self.time_name),
                },
                other => other,
            })?,
            None => 0.0,
        };
        let mut values = Vec::with_capacity(self.columns.len());
        for (c, &i) in self.columns.iter().enumerate() {
            let v = field(i).map_err(|e| match e {
                ExposureError::Csv { line, message } => ExposureError::Csv {
                    line,
                    message: format!("{message} (column `{}`)", self.channels[c]),
                },
                other => other,
            })?;
            if !v.is_finite() {
                return Err(ExposureError::Csv {
                    line,
                    message: format!(
                        "{v} in column `{}` is not a finite number",
                        self.channels[c]
                    ),
                });
            }
            values.push(v);
        }
        if self.time.is_some() && !t.is_finite() {
            return Err(ExposureError::Csv {
                line,
                message: format!("time {t} is not finite"),
            });
        }
        Ok(Some((t, values)))
    }

    /// Checks the time `t` of a sample after `prev`: increasing, by a step
    /// within 1 % of Δt.
    fn check_time(&self, t: f64, prev: f64, line: u64) -> Result<(), ExposureError> {
        if t <= prev {
            return Err(ExposureError::Csv {
                line,
                message: format!("time does not increase strictly ({t} s after {prev} s)"),
            });
        }
        let step = t - prev;
        if (step - self.dt).abs() > STEP_TOLERANCE * self.dt {
            return Err(ExposureError::Csv {
                line,
                message: format!(
                    "not uniformly sampled: a step of {step:.6e} s from {prev} s to {t} s, where the \
                     sampling step is {:.6e} s (tolerance 1 %)",
                    self.dt
                ),
            });
        }
        Ok(())
    }
}

fn csv_error(e: &csv::Error) -> ExposureError {
    let line = e.position().map_or(0, |p| p.line());
    let message = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => {
            let plural = |n: u64| if n == 1 { "" } else { "s" };
            format!(
                "{len} field{} where the header has {expected_len}",
                plural(*len)
            )
        }
        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8 text".to_string(),
        csv::ErrorKind::Io(err) => return ExposureError::Io(err.to_string()),
        _ => e.to_string(),
    };
    ExposureError::Csv { line, message }
}

impl Source for CsvSource {
    fn fs_hz(&self) -> f64 {
        self.fs
    }

    fn channels(&self) -> &[String] {
        &self.channels
    }

    fn read(&mut self, max: usize, out: &mut [Vec<f64>]) -> Result<usize, ExposureError> {
        out.iter_mut().for_each(Vec::clear);
        let mut n = 0;
        let take = self.pending.len().min(max);
        for values in self.pending.drain(..take) {
            for (o, v) in out.iter_mut().zip(values) {
                o.push(v);
            }
            self.samples += 1;
            n += 1;
        }
        if !self.pending.is_empty() {
            return Ok(n);
        }
        while n < max {
            let Some((t, values)) = self.next_row()? else {
                break;
            };
            if self.time.is_some() {
                self.check_time(t, self.last_t, self.line())?;
                self.last_t = t;
            }
            for (c, (o, v)) in out.iter_mut().zip(values).enumerate() {
                o.push(finite(v, &self.channels[c], self.samples + 1)?);
            }
            self.samples += 1;
            n += 1;
        }
        if n == 0 && self.samples == 0 {
            return Err(ExposureError::Empty);
        }
        Ok(n)
    }

    fn progress(&self) -> (u64, Option<u64>) {
        let done = self
            .reader
            .get_ref()
            .count
            .load(std::sync::atomic::Ordering::Relaxed);
        (done, self.total_bytes)
    }
}
