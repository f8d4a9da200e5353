//! WAV records (hound): PCM 16/24/32-bit integer or 32-bit float, any number
//! of channels. Integer samples are scaled to ±1 at full scale and then by
//! the sensitivity (m/s² at full scale), which integer files must be given;
//! float samples are taken as m/s² times the sensitivity (default 1).
//!
//! hound reads the header and the first sample; the data are then decoded
//! here, a block at a time (hound's iterator costs about 7 ns a sample, a
//! third of a whole ISO 2631-1 evaluation). The first sample tells how many
//! bytes a sample takes in the file, which hound does not expose: it reads
//! no more than it needs, so the bytes it took for that sample are counted.

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use super::pcm::{Layout, all_finite};
use super::{ReadOptions, Source, finite};
use crate::error::ExposureError;

/// A reader that counts the bytes taken from it (in a counter shared with
/// whoever wraps it).
struct Counting<R> {
    inner: R,
    taken: Arc<AtomicU64>,
}

impl<R: Read> Read for Counting<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.taken.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
}

impl<R> Counting<R> {
    fn new(inner: R) -> Self {
        Counting {
            inner,
            taken: Arc::new(AtomicU64::new(0)),
        }
    }
}

/// Where the samples come from.
enum Data {
    /// Decoded here, from the bytes after the first sample.
    Raw {
        reader: Counting<BufReader<File>>,
        layout: Layout,
        /// The first sample, read by hound, not yet handed out.
        first: Option<f64>,
        bytes: Vec<u8>,
        values: Vec<f64>,
    },
    /// Through hound's iterator (a layout not decoded here, such as 24-bit
    /// samples in 4-byte containers).
    Hound(hound::WavReader<Counting<BufReader<File>>>),
}

/// Where a raw layout's samples start in the file, to read parts of it.
struct Origin {
    path: PathBuf,
    /// Byte offset of the first sample.
    offset: u64,
}

/// A WAV record.
pub struct WavSource {
    data: Data,
    /// `None` for hound's layouts, and for a part.
    origin: Option<Origin>,
    channels: Vec<String>,
    fs: f64,
    scale: f64,
    float: bool,
    samples: u64,
    total: u64,
}

fn wav(e: hound::Error) -> ExposureError {
    match e {
        hound::Error::IoError(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => {
            ExposureError::Wav("the file ends before its header says it does (truncated)".into())
        }
        hound::Error::IoError(e) => ExposureError::Io(e.to_string()),
        // hound refuses float formats other than 32-bit before we see them.
        hound::Error::FormatError(m) if m.contains("bits per sample") => ExposureError::Wav(
            "unsupported WAV format: float samples other than 32-bit (such as 64-bit float); \
             use 32-bit float or 16/24/32-bit integer PCM"
                .into(),
        ),
        hound::Error::FormatError(m) => ExposureError::Wav(format!("not a readable WAV file: {m}")),
        hound::Error::Unsupported => ExposureError::Wav(
            "unsupported WAV format (use PCM 16/24/32-bit integer or 32-bit float)".into(),
        ),
        other => ExposureError::Wav(format!("not a readable WAV file: {other}")),
    }
}

impl WavSource {
    /// Opens `path`.
    ///
    /// # Errors
    /// [`ExposureError::Io`] when the file cannot be opened or read;
    /// [`ExposureError::Wav`] for a file that is not a readable WAV, is
    /// truncated, or holds samples other than 16/24/32-bit integer or 32-bit
    /// float PCM; [`ExposureError::RateDisagrees`] for a `fs_hz` that differs
    /// from the file's rate, [`ExposureError::BadSensitivity`] for a
    /// `sensitivity` that is not finite and positive,
    /// [`ExposureError::NeedsSensitivity`] for integer samples without one; [`ExposureError::Empty`] for
    /// a file without samples.
    pub fn open(path: &Path, options: &ReadOptions) -> Result<Self, ExposureError> {
        super::regular(path)?;
        let file = File::open(path).map_err(|e| ExposureError::Io(e.to_string()))?;
        let counting = Counting::new(BufReader::with_capacity(1 << 16, file));
        let taken = Arc::clone(&counting.taken);
        let mut reader = hound::WavReader::new(counting).map_err(wav)?;
        let spec = reader.spec();
        let float = spec.sample_format == hound::SampleFormat::Float;
        match (float, spec.bits_per_sample) {
            (true, 32) | (false, 16) | (false, 24) | (false, 32) => {}
            (f, bits) => {
                return Err(ExposureError::Wav(format!(
                    "unsupported WAV format: {bits}-bit {} (use PCM 16/24/32-bit integer or 32-bit float)",
                    if f { "float" } else { "integer" }
                )));
            }
        }
        let fs = spec.sample_rate as f64;
        if let Some(given) = options.fs_hz
            && (given - fs).abs() > 1e-9 * fs
        {
            return Err(ExposureError::RateDisagrees {
                given_hz: given,
                file_hz: fs.to_string(),
                what: "WAV file's rate",
            });
        }
        let sensitivity = match (options.sensitivity, float) {
            (Some(s), _) if !(s.is_finite() && s > 0.0) => {
                return Err(ExposureError::BadSensitivity(s));
            }
            (Some(s), _) => s,
            (None, true) => 1.0,
            (None, false) => {
                return Err(ExposureError::NeedsSensitivity);
            }
        };
        let scale = if float {
            sensitivity
        } else {
            sensitivity / f64::from(1u32 << (spec.bits_per_sample - 1))
        };
        let total = u64::from(reader.duration());
        if total == 0 {
            return Err(ExposureError::Empty);
        }
        let channels: Vec<String> = (1..=spec.channels).map(|c| c.to_string()).collect();
        // The first sample, and how many bytes hound took for it.
        let before = taken.load(Ordering::Relaxed);
        let first = if float {
            reader.samples::<f32>().next().map(|s| s.map(f64::from))
        } else {
            reader.samples::<i32>().next().map(|s| s.map(f64::from))
        };
        let first = match first {
            Some(s) => s.map_err(wav)?,
            None => return Err(ExposureError::Empty),
        };
        let width = taken.load(Ordering::Relaxed) - before;
        // hound reads no further than the sample it returns: its bytes
        // start at `before`.
        let origin = Origin {
            path: path.to_path_buf(),
            offset: before,
        };
        let layout = match (float, spec.bits_per_sample, width) {
            (true, 32, 4) => Some(Layout::F32),
            (false, 16, 2) => Some(Layout::I16),
            (false, 24, 3) => Some(Layout::I24),
            (false, 32, 4) => Some(Layout::I32),
            _ => None,
        };
        let origin = layout.map(|_| origin);
        let data = match layout {
            Some(layout) => Data::Raw {
                reader: reader.into_inner(),
                layout,
                first: Some(first),
                bytes: Vec::new(),
                values: Vec::new(),
            },
            None => {
                // Start again at the first sample, for hound's iterator.
                let again = hound::WavReader::new(Counting::new(BufReader::new(
                    File::open(path).map_err(|e| ExposureError::Io(e.to_string()))?,
                )))
                .map_err(wav)?;
                Data::Hound(again)
            }
        };
        Ok(WavSource {
            channels,
            data,
            origin,
            fs,
            scale,
            float,
            samples: 0,
            total,
        })
    }
}

impl Source for WavSource {
    fn fs_hz(&self) -> f64 {
        self.fs
    }

    fn channels(&self) -> &[String] {
        &self.channels
    }

    fn read(&mut self, max: usize, out: &mut [Vec<f64>]) -> Result<usize, ExposureError> {
        out.iter_mut().for_each(Vec::clear);
        let nch = self.channels.len();
        let want = max.min((self.total - self.samples) as usize) * nch;
        let (scale, start) = (self.scale, self.samples);
        let channels = &self.channels;
        // Value `taken` of the block (interleaved), checked and scaled.
        let mut push = |taken: usize, v: f64| -> Result<(), ExposureError> {
            let c = taken % nch;
            out[c].push(finite(
                v * scale,
                &channels[c],
                start + (taken / nch) as u64 + 1,
            )?);
            Ok(())
        };
        let mut taken = 0;
        match &mut self.data {
            Data::Raw {
                reader,
                layout,
                first,
                bytes,
                values,
            } => {
                if want > 0
                    && let Some(v) = first.take()
                {
                    push(0, v)?;
                    taken = 1;
                }
                bytes.resize((want - taken) * layout.bytes(), 0);
                let mut filled = 0;
                while filled < bytes.len() {
                    match reader.read(&mut bytes[filled..]) {
                        Ok(0) => break,
                        Ok(n) => filled += n,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                        Err(e) => return Err(ExposureError::Io(e.to_string())),
                    }
                }
                let whole = filled / layout.bytes() * layout.bytes();
                // Decoded, de-interleaved and scaled in plain loops (they
                // vectorise; one pass for one channel); the samples are
                // checked afterwards, and only a bad block is searched for
                // its first bad sample.
                let skip = taken;
                if nch == 1 {
                    let before = out[0].len();
                    layout.decode_scaled(&bytes[..whole], scale, &mut out[0]);
                    if !all_finite(&out[0][before..]) {
                        for (i, &v) in out[0][before..].iter().enumerate() {
                            finite(v, &channels[0], start + (skip + i) as u64 + 1)?;
                        }
                    }
                } else {
                    layout.decode(&bytes[..whole], values);
                    for (c, out) in out.iter_mut().enumerate() {
                        let first = (c + nch - skip % nch) % nch;
                        out.extend(values.iter().skip(first).step_by(nch).map(|v| v * scale));
                    }
                    if !out.iter().all(|o| all_finite(o)) {
                        for (i, &v) in values.iter().enumerate() {
                            let t = skip + i;
                            finite(v * scale, &channels[t % nch], start + (t / nch) as u64 + 1)?;
                        }
                    }
                }
                taken += whole / layout.bytes();
            }
            Data::Hound(reader) => {
                if self.float {
                    for s in reader.samples::<f32>().take(want) {
                        push(taken, f64::from(s.map_err(wav)?))?;
                        taken += 1;
                    }
                } else {
                    for s in reader.samples::<i32>().take(want) {
                        push(taken, f64::from(s.map_err(wav)?))?;
                        taken += 1;
                    }
                }
            }
        }
        if taken < want {
            return Err(ExposureError::Wav(format!(
                "the file ends early: {} of {} samples",
                self.samples + (taken / nch) as u64,
                self.total
            )));
        }
        let n = taken / nch;
        self.samples += n as u64;
        Ok(n)
    }

    fn progress(&self) -> (u64, Option<u64>) {
        (self.samples, Some(self.total))
    }

    fn total_samples(&self) -> Option<u64> {
        Some(self.total)
    }

    fn part(&self, start: u64, end: u64) -> Option<Result<Box<dyn Source + '_>, ExposureError>> {
        let (origin, layout) = match (&self.origin, &self.data) {
            (Some(o), Data::Raw { layout, .. }) => (o, *layout),
            _ => return None,
        };
        let end = end.min(self.total);
        let start = start.min(end);
        let io = |e: std::io::Error| ExposureError::Io(e.to_string());
        let frame = (self.channels.len() * layout.bytes()) as u64;
        let open = || -> Result<Box<dyn Source + '_>, ExposureError> {
            let mut file = File::open(&origin.path).map_err(io)?;
            file.seek(SeekFrom::Start(origin.offset + start * frame))
                .map_err(io)?;
            Ok(Box::new(WavSource {
                data: Data::Raw {
                    reader: Counting::new(BufReader::with_capacity(1 << 16, file)),
                    layout,
                    first: None,
                    bytes: Vec::new(),
                    values: Vec::new(),
                },
                origin: None,
                channels: self.channels.clone(),
                fs: self.fs,
                scale: self.scale,
                float: self.float,
                samples: start,
                total: end,
            }))
        };
        Some(open())
    }
}
