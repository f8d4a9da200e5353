//! Where results go: standard output, or a file written whole or not at all.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use bodyvib_exposure::record::write::{SeriesFormat, SeriesMeta, SeriesWriter};

/// Writes `text` to `path` (atomically: a temporary file in the same folder,
/// then a rename) or to standard output (no path, or `-`, as in most tools).
pub fn emit(path: Option<&Path>, text: &str) -> Result<()> {
    match path.filter(|p| p.as_os_str() != "-") {
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes())?;
            stdout.flush()?;
            Ok(())
        }
        Some(path) => write_atomic(path, text.as_bytes())
            .with_context(|| format!("{}: cannot write", path.display())),
    }
}

/// The temporary file beside `path` that becomes `path` when complete.
fn temporary(path: &Path) -> std::path::PathBuf {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dir.join(format!(".{name}.{}.tmp", std::process::id()))
}

pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temporary(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// A file written as results are computed, that appears under its name only
/// when complete: a temporary file beside it, renamed by [`Streamed::commit`]
/// and removed if dropped before (on an error, or a panic's unwinding).
pub struct Streamed {
    path: std::path::PathBuf,
    tmp: std::path::PathBuf,
    committed: bool,
}

impl Streamed {
    /// The guard and the writer of the temporary file.
    pub fn create(path: &Path) -> Result<(Self, std::io::BufWriter<std::fs::File>)> {
        let tmp = temporary(path);
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("{}: cannot write", path.display()))?;
        Ok((
            Streamed {
                path: path.to_path_buf(),
                tmp,
                committed: false,
            },
            std::io::BufWriter::with_capacity(1 << 20, file),
        ))
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Makes the written (and flushed) file durable and gives it its name.
    pub fn commit(mut self) -> Result<()> {
        let path = self.path.clone();
        let ctx = || format!("{}: cannot write", path.display());
        std::fs::File::open(&self.tmp)
            .and_then(|f| f.sync_all())
            .with_context(ctx)?;
        std::fs::rename(&self.tmp, &self.path).with_context(ctx)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Streamed {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// An output file of rows being written: CSV, WAV or NPY by its extension,
/// the binary ones with a JSON sidecar of names, units and rate.
pub struct Series {
    guard: Streamed,
    writer: SeriesWriter<std::io::BufWriter<std::fs::File>>,
    meta: SeriesMeta,
}

impl Series {
    /// Starts `path` for `channels` at `fs`, refusing up front a length
    /// (when known) that the format cannot hold.
    pub fn create(
        path: &std::path::Path,
        named: &[(String, String)],
        fs: f64,
        samples: Option<u64>,
    ) -> Result<Series> {
        let format = SeriesFormat::of_path(path);
        let ctx = || format!("{}: cannot write", path.display());
        format
            .check_capacity(samples.unwrap_or(0), named.len())
            .with_context(ctx)?;
        let (guard, file) = Streamed::create(path)?;
        let writer = SeriesWriter::new(format, file, named, fs).with_context(ctx)?;
        Ok(Series {
            guard,
            writer,
            meta: SeriesMeta {
                format,
                fs_hz: fs,
                samples: 0,
                channels: named.to_vec(),
            },
        })
    }

    /// Appends rows (one value per channel a sample).
    pub fn write(&mut self, rows: &[f64]) -> Result<()> {
        let path = self.guard.path();
        self.writer
            .write(rows)
            .with_context(|| format!("{}: cannot write", path.display()))
    }

    /// Completes the file and, for WAV and NPY, writes the sidecar
    /// `<stem>.json` beside it; neither appears unless both are whole.
    pub fn commit(self) -> Result<()> {
        let Series {
            guard,
            writer,
            mut meta,
        } = self;
        let path = guard.path().to_path_buf();
        meta.samples = writer.rows();
        writer
            .finish()
            .with_context(|| format!("{}: cannot write", path.display()))?;
        if meta.format == SeriesFormat::Csv {
            return guard.commit();
        }
        let sidecar = path.with_extension("json");
        guard.commit()?;
        if let Err(e) = write_atomic(&sidecar, meta.to_json().as_bytes()) {
            let _ = std::fs::remove_file(&path);
            return Err(e).with_context(|| format!("{}: cannot write", sidecar.display()));
        }
        Ok(())
    }
}
