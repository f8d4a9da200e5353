//! The file an output is written to before it has its name.
//!
//! On Linux it has no name at all (`O_TMPFILE`): a process killed while
//! writing, even by SIGKILL, leaves nothing behind, and the kernel frees
//! the space. It is linked in beside the destination and renamed over it
//! only when complete. Where the folder's file system cannot do that (or
//! elsewhere), a hidden file `.NAME.PID.tmp` beside the destination is
//! used instead, removed on errors and panics but not on a signal.

use std::fs::File;
use std::path::{Path, PathBuf};

/// A file being written, not yet under its final name.
pub(super) enum Pending {
    /// Nameless; the handle links it in.
    Unnamed(File),
    /// A hidden temporary file.
    Named(PathBuf),
}

impl Pending {
    /// A new file in the folder of `dest`, with the writer to fill it.
    pub(super) fn create(dest: &Path) -> std::io::Result<(Pending, File)> {
        if let Some(file) = unnamed(folder(dest)) {
            let keep = file.try_clone()?;
            return Ok((Pending::Unnamed(keep), file));
        }
        let tmp = temporary(dest);
        let file = File::create(&tmp)?;
        Ok((Pending::Named(tmp), file))
    }

    /// Makes the written (and flushed) file durable and puts it at `dest`,
    /// replacing what is there.
    pub(super) fn finish(&self, dest: &Path) -> std::io::Result<()> {
        match self {
            Pending::Unnamed(file) => {
                file.sync_all()?;
                let tmp = temporary(dest);
                link(file, &tmp)?;
                std::fs::rename(&tmp, dest).inspect_err(|_| {
                    let _ = std::fs::remove_file(&tmp);
                })
            }
            Pending::Named(tmp) => {
                File::open(tmp).and_then(|f| f.sync_all())?;
                std::fs::rename(tmp, dest)
            }
        }
    }

    /// Removes what an unfinished file left (nothing, when it has no name).
    pub(super) fn discard(&self) {
        if let Pending::Named(tmp) = self {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// The hidden name beside `path` that becomes `path` when complete.
fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    folder(path).join(format!(".{name}.{}.tmp", std::process::id()))
}

/// A nameless file in `dir`, when the system and its file system have them
/// and `/proc` is there to link it in by.
#[cfg(target_os = "linux")]
fn unnamed(dir: &Path) -> Option<File> {
    use rustix::fs::{Mode, OFlags};
    if !Path::new("/proc/self/fd").is_dir() {
        return None;
    }
    let flags = OFlags::TMPFILE | OFlags::WRONLY | OFlags::CLOEXEC;
    // 0666 less the umask, as File::create gives a new file.
    let fd = rustix::fs::open(dir, flags, Mode::from_raw_mode(0o666)).ok()?;
    Some(File::from(fd))
}

#[cfg(not(target_os = "linux"))]
fn unnamed(_: &Path) -> Option<File> {
    None
}

/// Gives the nameless `file` the name `tmp` (replacing a stale one of this
/// process id).
#[cfg(target_os = "linux")]
fn link(file: &File, tmp: &Path) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;

    use rustix::fs::{AtFlags, CWD, linkat};
    let by_fd = format!("/proc/self/fd/{}", file.as_raw_fd());
    let once = || linkat(CWD, by_fd.as_str(), CWD, tmp, AtFlags::SYMLINK_FOLLOW);
    match once() {
        Err(rustix::io::Errno::EXIST) => {
            std::fs::remove_file(tmp)?;
            once().map_err(std::io::Error::from)
        }
        r => r.map_err(std::io::Error::from),
    }
}

#[cfg(not(target_os = "linux"))]
fn link(_: &File, _: &Path) -> std::io::Result<()> {
    Err(std::io::Error::other("nameless files are Linux's"))
}
