//! `sweep --bands`: the percentile bands of every response magnitude per
//! frequency (the apparent mass, then each output's transmissibility),
//! gathered as the variants are computed ([`bodyvib_core::sweep::bands`]).

use anyhow::{Result, anyhow, bail};
use bodyvib_core::sweep::band_table::check_percentiles;

pub use bodyvib_core::sweep::band_table::{BandTable as Table, label};

/// The percentiles asked, checked ([`check_percentiles`]).
pub(super) fn check(p: &[f64]) -> Result<()> {
    check_percentiles(p).map_err(|e| {
        let list: Vec<String> = p.iter().map(|x| x.to_string()).collect();
        anyhow!("--percentiles {}: {e}", list.join(","))
    })
}

/// Refuses, before any work, a `--bands` path whose folder does not exist.
pub(super) fn check_output(path: &std::path::Path) -> Result<()> {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    if parent.is_some_and(|p| !p.is_dir()) {
        bail!(
            "{}: --bands cannot be written: no folder {}",
            path.display(),
            parent.map_or(String::new(), |p| p.display().to_string())
        );
    }
    Ok(())
}

/// The bands as CSV: `f_hz`, then `<curve>_p<P>` for each curve and
/// percentile.
pub fn csv(t: &Table) -> String {
    let mut shortest = ryu::Buffer::new();
    let mut out = String::from("f_hz");
    for n in &t.names {
        for &p in &t.percentiles {
            out.push(',');
            out.push_str(n);
            out.push('_');
            out.push_str(&label(p));
        }
    }
    out.push('\n');
    for (i, &f) in t.grid_hz.iter().enumerate() {
        out.push_str(shortest.format(f));
        for curve in &t.values {
            for v in curve {
                crate::output::push_number(&mut out, &mut shortest, v[i]);
            }
        }
        out.push('\n');
    }
    out
}
