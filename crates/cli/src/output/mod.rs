//! Where results go: standard output, or a file written whole or not at all.

mod pending;
pub mod rows;

use std::io::Write;
use std::path::{Path, PathBuf};

use pending::Pending;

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

/// Where an output goes: a regular file (new or replaced) is written to a
/// temporary file beside it and renamed over it when complete, keeping the
/// permissions of the file it replaces; a device or FIFO (`/dev/null`, a
/// named pipe) is written through, never replaced by a regular file. A
/// symbolic link is followed, so the file it points to is what is written.
enum Target {
    Replace {
        path: PathBuf,
        permissions: Option<std::fs::Permissions>,
    },
    Through(PathBuf),
}

fn target(path: &Path) -> std::io::Result<Target> {
    use std::io::{Error, ErrorKind};
    let real = match std::fs::canonicalize(path) {
        Ok(p) => p,
        Err(e) if e.kind() == ErrorKind::NotFound => path.to_path_buf(),
        Err(e) => return Err(e),
    };
    match std::fs::metadata(&real) {
        Err(e) if e.kind() == ErrorKind::NotFound => Ok(Target::Replace {
            path: real,
            permissions: None,
        }),
        Err(e) => Err(e),
        Ok(m) if m.is_dir() => Err(Error::new(ErrorKind::IsADirectory, "is a directory")),
        Ok(m) if !m.is_file() => Ok(Target::Through(real)),
        Ok(m) => {
            // Read-only to its owner, or not writable by this user: an
            // existing file the user could not write is not replaced.
            let writable = std::fs::OpenOptions::new().write(true).open(&real).is_ok();
            if m.permissions().readonly() || !writable {
                return Err(Error::new(
                    ErrorKind::PermissionDenied,
                    "the file is read-only: not replaced",
                ));
            }
            Ok(Target::Replace {
                path: real,
                permissions: Some(m.permissions()),
            })
        }
    }
}

/// Appends `,` and `v` to a CSV line in its shortest form that reads back
/// exactly (ryu), or `NaN`.
pub fn push_number(line: &mut String, shortest: &mut ryu::Buffer, v: f64) {
    line.push(',');
    line.push_str(if v.is_finite() {
        shortest.format_finite(v)
    } else {
        "NaN"
    });
}

/// Writes `bytes` to `path` whole or not at all (see [`Target`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let (mut guard, mut file) = Streamed::open(path)?;
    file.write_all(bytes)?;
    file.flush()?;
    drop(file);
    guard.finish()
}

/// A file written as results are computed, that appears under its name only
/// when complete ([`Streamed::commit`]): until then it has no name (Linux)
/// or a hidden one removed if dropped before (on an error, or a panic's
/// unwinding); see [`pending`]. A device or FIFO is written through.
pub struct Streamed {
    path: PathBuf,
    target: Target,
    tmp: Option<Pending>,
    committed: bool,
}

impl Streamed {
    fn open(path: &Path) -> std::io::Result<(Self, std::io::BufWriter<std::fs::File>)> {
        let target = target(path)?;
        let (tmp, file) = match &target {
            Target::Through(real) => (None, std::fs::OpenOptions::new().write(true).open(real)?),
            Target::Replace {
                path: real,
                permissions,
            } => {
                let (tmp, file) = Pending::create(real)?;
                if let Some(p) = permissions
                    && let Err(e) = file.set_permissions(p.clone())
                {
                    tmp.discard();
                    return Err(e);
                }
                (Some(tmp), file)
            }
        };
        Ok((
            Streamed {
                path: path.to_path_buf(),
                target,
                tmp,
                committed: false,
            },
            std::io::BufWriter::with_capacity(1 << 20, file),
        ))
    }

    /// The guard and the writer of the temporary file.
    pub fn create(path: &Path) -> Result<(Self, std::io::BufWriter<std::fs::File>)> {
        Streamed::open(path).with_context(|| format!("{}: cannot write", path.display()))
    }

    /// The final path, as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// True when the destination is replaced (a regular file), false when
    /// it is written through (a device or FIFO).
    pub fn replaces(&self) -> bool {
        matches!(self.target, Target::Replace { .. })
    }

    fn finish(&mut self) -> std::io::Result<()> {
        if let (Some(tmp), Target::Replace { path, .. }) = (&self.tmp, &self.target) {
            tmp.finish(path)?;
        }
        self.committed = true;
        Ok(())
    }

    /// Makes the written (and flushed) file durable and gives it its name.
    pub fn commit(mut self) -> Result<()> {
        let path = self.path.clone();
        self.finish()
            .with_context(|| format!("{}: cannot write", path.display()))
    }
}

impl Drop for Streamed {
    fn drop(&mut self) {
        if let (false, Some(tmp)) = (self.committed, &self.tmp) {
            tmp.discard();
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
    /// (when known) that the format cannot hold; a CSV's time column is
    /// headed by `time` (`time_s`, `t`).
    pub fn create(
        path: &std::path::Path,
        named: &[(String, String)],
        fs: f64,
        samples: Option<u64>,
        time: &str,
    ) -> Result<Series> {
        let format = SeriesFormat::of_path(path);
        let ctx = || format!("{}: cannot write", path.display());
        format
            .check_capacity(samples.unwrap_or(0), named.len())
            .with_context(ctx)?;
        let (guard, file) = Streamed::create(path)?;
        let writer =
            SeriesWriter::with_time_column(format, file, named, fs, time).with_context(ctx)?;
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
        let replaced = guard.replaces();
        guard.commit()?;
        if let Err(e) = write_atomic(&sidecar, meta.to_json().as_bytes()) {
            if replaced {
                let _ = std::fs::remove_file(&path);
            }
            return Err(e).with_context(|| format!("{}: cannot write", sidecar.display()));
        }
        Ok(())
    }
}
