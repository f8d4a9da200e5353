//! Where results go: standard output, or a file written whole or not at all.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};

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
