//! An input PSD from the command line: `F1-F2:G` (a flat band) or a CSV
//! file of `f_hz,psd` points, read within a stated size.

use anyhow::{Result, anyhow};
use bodyvib_core::sim::signal::Psd;

/// The largest PSD file read (16 MiB: hundreds of thousands of points).
pub const MAX_PSD_BYTES: u64 = 16 << 20;

/// The PSD `spec` names, for `flag`'s messages: a band `F1-F2:G` unless a
/// file of that name exists, else a file.
pub fn parse(flag: &str, spec: &str) -> Result<Psd> {
    let psd = match spec.split_once(':') {
        Some((band, g)) if band.contains('-') && !std::path::Path::new(spec).exists() => {
            let (f1, f2) = band
                .split_once('-')
                .ok_or_else(|| anyhow!("{flag}: `{spec}` is not F1-F2:G"))?;
            let num = |s: &str| {
                s.trim()
                    .parse::<f64>()
                    .map_err(|_| anyhow!("{flag}: `{s}` in `{spec}` is not a number"))
            };
            Psd::band(num(f1)?, num(f2)?, num(g)?)
        }
        _ => Psd::new(read_points(flag, spec)?),
    };
    psd.map_err(|e| anyhow!("{flag}: {e}"))
}

/// A PSD file's points: CSV with a header and `f_hz,psd` rows (`#` lines
/// and blank lines skipped).
pub fn read_points(flag: &str, path: &str) -> Result<Vec<(f64, f64)>> {
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => {
            anyhow!("{flag}: `{path}` is neither F1-F2:G nor a file of `f_hz,psd` points")
        }
        _ => anyhow!("{flag}: {path}: {e}"),
    })?;
    if !meta.is_file() || meta.len() > MAX_PSD_BYTES {
        anyhow::bail!("{flag}: {path}: a PSD is a regular file of at most {MAX_PSD_BYTES} bytes");
    }
    let text = std::fs::read_to_string(path).map_err(|e| anyhow!("{flag}: {path}: {e}"))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (f, g) = line
            .split_once(',')
            .ok_or_else(|| anyhow!("{flag}: {path}: line {}: expected `f_hz,psd`", i + 1))?;
        let parse = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| anyhow!("{flag}: {path}: line {}: `{s}` is not a number", i + 1))
        };
        out.push((parse(f)?, parse(g)?));
    }
    Ok(out)
}
