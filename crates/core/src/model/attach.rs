//! Where the models a file attaches (`[[attach]] model = "…"`) come from.
//! The model reader asks a [`Resolve`] for each one's text, so it knows
//! nothing of where models live: [`Files`] reads them from under the
//! attaching file's folder (and any folders the user names), and the presets
//! module's resolver (`bodyvib_core::presets::Library`, which
//! [`Model::from_toml`] uses) knows the built-in models by name first.
//!
//! A shared model file must not be able to read the machine it is opened
//! on: an attachment outside those folders (an absolute path, `../`, a
//! symbolic link out), a device, a FIFO or a directory is refused before
//! anything is read, and a file is read only up to [`MAX_MODEL_BYTES`].
//!
//! [`Model::from_toml`]: super::Model::from_toml

use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest model file read (16 MiB; the largest preset is under 16 KiB).
pub const MAX_MODEL_BYTES: u64 = 16 << 20;

/// How deeply models may attach models that attach models.
pub const MAX_ATTACH_DEPTH: usize = 32;

/// The most coordinates a model may have with everything it attaches,
/// counted as the attachments are read, so a small file that attaches
/// copies of copies is refused before it grows. The analyses are dense
/// (an n × n matrix of 8-byte numbers each for M, C and K, a 2n × 2n one for
/// the damped modes): at this size those are 200 MB and 800 MB.
pub const MAX_COORDINATES: usize = 5000;

/// The most coordinates a model assembled sparse may have
/// ([`crate::model::Model::assemble_sparse`]): its memory grows with its
/// terms and n, not n², and the lowest-modes analysis keeps at most
/// [`crate::modal::lowest::MAX_BASIS_VALUES`] basis values.
pub const MAX_SPARSE_COORDINATES: usize = 200_000;

/// One attached model's text and the origin that names it in messages (and
/// that its own attachments are relative to).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Resolved {
    /// The TOML text.
    pub text: String,
    /// A path, or e.g. `preset seated7`; two attachments of the same
    /// origin in one chain are a cycle.
    pub origin: String,
}

/// Why a model file cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// No such preset or file.
    #[error("no preset or model file `{0}` to attach")]
    NotFound(String),
    /// A path that leaves the folders attachments may come from.
    #[error(
        "`{spec}` is outside the folder of the model that attaches it ({folder}): attach presets, or files in that folder or below"
    )]
    Outside {
        /// The attachment as written.
        spec: String,
        /// The folder it had to be in.
        folder: String,
    },
    /// A device, FIFO, socket or directory.
    #[error("`{0}` is not a regular file")]
    NotRegular(String),
    /// A file above [`MAX_MODEL_BYTES`].
    #[error("`{path}` is {bytes} bytes, more than the {limit} a model file may have")]
    TooLarge {
        /// The file.
        path: String,
        /// Its size.
        bytes: u64,
        /// [`MAX_MODEL_BYTES`].
        limit: u64,
    },
    /// Not UTF-8, or the read failed.
    #[error("cannot read `{path}`: {reason}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
}

/// Reads a model file: a regular file of at most [`MAX_MODEL_BYTES`],
/// checked before it is read.
///
/// # Errors
/// [`ReadError::NotRegular`], [`ReadError::TooLarge`], [`ReadError::Io`]
/// (and [`ReadError::NotFound`] for a path that does not exist).
pub fn read_model_file(path: &Path) -> Result<String, ReadError> {
    let shown = path.display().to_string();
    let io = |e: std::io::Error| ReadError::Io {
        path: shown.clone(),
        reason: e.to_string(),
    };
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => ReadError::NotFound(shown.clone()),
        _ => io(e),
    })?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(shown));
    }
    if meta.len() > MAX_MODEL_BYTES {
        return Err(ReadError::TooLarge {
            path: shown,
            bytes: meta.len(),
            limit: MAX_MODEL_BYTES,
        });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    // The file may have grown since: never read more than the limit.
    file.take(MAX_MODEL_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_MODEL_BYTES {
        return Err(ReadError::TooLarge {
            path: shown,
            bytes: bytes.len() as u64,
            limit: MAX_MODEL_BYTES,
        });
    }
    String::from_utf8(bytes).map_err(|_| ReadError::Io {
        path: shown,
        reason: "not UTF-8 text".into(),
    })
}

/// Finds the models a file attaches.
pub trait Resolve {
    /// The model `spec` attached by the model from `from` (its origin).
    ///
    /// # Errors
    /// [`ReadError`] when there is none, or it may not or cannot be read.
    fn resolve(&self, spec: &str, from: &str) -> Result<Resolved, ReadError>;
}

/// Model files under the attaching file's folder (the working directory for
/// a model given as text), or under one of `folders`.
#[derive(Debug, Clone, Default)]
pub struct Files {
    /// Further folders attachments may come from (e.g. `--models-dir`).
    pub folders: Vec<PathBuf>,
}

impl Resolve for Files {
    fn resolve(&self, spec: &str, from: &str) -> Result<Resolved, ReadError> {
        let base = Path::new(from)
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let not_found = || ReadError::NotFound(spec.to_string());
        let home = base.canonicalize().map_err(|_| not_found())?;
        let roots: Vec<PathBuf> = std::iter::once(home.clone())
            .chain(self.folders.iter().filter_map(|f| f.canonicalize().ok()))
            .collect();
        // The first folder where it is; a path that leaves every folder is
        // refused without being opened.
        let mut outside = false;
        for root in &roots {
            let Ok(path) = root.join(spec).canonicalize() else {
                continue;
            };
            if !path.starts_with(root) {
                outside = true;
                continue;
            }
            let text = read_model_file(&path)?;
            return Ok(Resolved {
                text,
                origin: path.display().to_string(),
            });
        }
        if outside || Path::new(spec).is_absolute() {
            return Err(ReadError::Outside {
                spec: spec.to_string(),
                folder: home.display().to_string(),
            });
        }
        Err(not_found())
    }
}
