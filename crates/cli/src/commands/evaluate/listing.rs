//! The records of `evaluate --per-file`: a directory argument stands for
//! the records in it (`.wav`, `.wave` and `.csv`, by name, not recursive),
//! so that `bodyvib evaluate logs/ --per-file` needs no shell glob, and a
//! directory of more than a shell's argument list still works.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

/// At most this many records in all: the listing is refused, while it is
/// read, beyond it (a million one-hour records is 40 TB of WAV).
pub const MAX_RECORDS: usize = 1_000_000;

/// Whether `path` names a record `evaluate` reads (by its extension).
fn is_record(path: &Path) -> bool {
    path.extension().is_some_and(|e| {
        ["wav", "wave", "csv"]
            .iter()
            .any(|x| e.eq_ignore_ascii_case(x))
    })
}

/// Every argument that is a directory replaced by its records, sorted by
/// name; other arguments kept as given (a missing file fails in its place).
///
/// # Errors
/// A directory that cannot be read, one without records, or more than
/// [`MAX_RECORDS`] records in all.
pub fn records(args: &[PathBuf]) -> Result<Vec<PathBuf>> {
    records_up_to(args, MAX_RECORDS)
}

fn records_up_to(args: &[PathBuf], limit: usize) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let push = |out: &mut Vec<PathBuf>, path: PathBuf| -> Result<()> {
        if out.len() >= limit {
            bail!("more than {limit} records; evaluate them in parts");
        }
        out.push(path);
        Ok(())
    };
    for arg in args {
        if !arg.is_dir() {
            push(&mut out, arg.clone())?;
            continue;
        }
        let entries = std::fs::read_dir(arg)
            .map_err(|e| anyhow::anyhow!("{}: cannot list the directory: {e}", arg.display()))?;
        let mut found = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| {
                anyhow::anyhow!("{}: cannot list the directory: {e}", arg.display())
            })?;
            let path = entry.path();
            // Symbolic links are followed as a shell glob would; directories
            // inside are not entered.
            if is_record(&path) && path.is_file() {
                if out.len() + found.len() >= limit {
                    bail!(
                        "{}: more than {limit} records; evaluate them in parts",
                        arg.display()
                    );
                }
                found.push(path);
            }
        }
        if found.is_empty() {
            bail!(
                "{}: a directory with no records (.wav, .csv) in it",
                arg.display()
            );
        }
        found.sort();
        // Already bounded by the count while listing.
        out.extend(found);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The limit holds for listed and for given records alike, before more
    /// are kept.
    #[test]
    fn more_records_than_the_limit_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        for k in 0..3 {
            std::fs::write(dir.path().join(format!("r{k}.csv")), "t,z\n0,1\n").unwrap();
        }
        let listed = [dir.path().to_path_buf()];
        assert_eq!(records_up_to(&listed, 3).unwrap().len(), 3);
        let e = records_up_to(&listed, 2).unwrap_err().to_string();
        assert!(
            e.ends_with(": more than 2 records; evaluate them in parts"),
            "{e}"
        );
        let given: Vec<PathBuf> = (0..3).map(|k| PathBuf::from(format!("g{k}.csv"))).collect();
        let e = records_up_to(&given, 2).unwrap_err().to_string();
        assert_eq!(e, "more than 2 records; evaluate them in parts");
    }
}
