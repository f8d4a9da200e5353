//! Rows of a long table as they are made: to standard output, or to a
//! file that appears whole or not at all (`sweep`'s rows and curves).

use anyhow::{Result, anyhow};

/// Where the rows go, as they are made: standard output, or a file that
/// appears whole or not at all.
pub enum Rows {
    Stdout(std::io::BufWriter<std::io::Stdout>),
    File(crate::output::Streamed, std::io::BufWriter<std::fs::File>),
}

impl Rows {
    /// Opens `path` (`None` or `-`: standard output).
    pub fn open(path: Option<&std::path::Path>) -> Result<Rows> {
        Ok(match path.filter(|p| p.as_os_str() != "-") {
            None => Rows::Stdout(std::io::BufWriter::new(std::io::stdout())),
            Some(p) => {
                let (guard, file) = crate::output::Streamed::create(p)?;
                Rows::File(guard, file)
            }
        })
    }

    /// Writes `text`.
    pub fn write(&mut self, text: &str) -> Result<()> {
        use std::io::Write as _;
        match self {
            Rows::Stdout(w) => w.write_all(text.as_bytes())?,
            Rows::File(guard, w) => {
                let path = guard.path().display().to_string();
                w.write_all(text.as_bytes())
                    .map_err(|e| anyhow!("{path}: cannot write: {e}"))?
            }
        }
        Ok(())
    }

    /// Flushes, and puts a file in its place.
    pub fn finish(self) -> Result<()> {
        use std::io::Write as _;
        match self {
            Rows::Stdout(mut w) => w.flush()?,
            Rows::File(guard, mut w) => {
                let path = guard.path().display().to_string();
                w.flush()
                    .map_err(|e| anyhow!("{path}: cannot write: {e}"))?;
                drop(w);
                guard.commit()?;
            }
        }
        Ok(())
    }
}
