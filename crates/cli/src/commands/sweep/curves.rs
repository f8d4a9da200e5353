//! `sweep --curves FILE.csv`: every variant's whole curves, one row per
//! variant and grid frequency (`variant,f_hz,apparent_mass,<output>…`),
//! streamed in the rows' order.

use anyhow::{Result, bail};
use bodyvib_core::sweep::Variant;

use crate::output::rows::Rows;

/// The most rows a curves file takes (about 10 GB of numbers): checked
/// before the sweep starts, or as a variant table is read.
pub const MAX_CURVE_ROWS: u64 = 1 << 27;

/// The curves file being written.
pub struct CurvesFile {
    rows: Rows,
    written: u64,
}

impl CurvesFile {
    /// Opens `path` for `outputs` (their names), refusing standard output
    /// (the sweep's rows go there) and a sweep of `samples` variants on
    /// `points` frequencies that would pass [`MAX_CURVE_ROWS`] (`samples`
    /// is `None` for a variant table, counted as it is read).
    pub fn open(
        path: &std::path::Path,
        outputs: &[(String, String)],
        samples: Option<usize>,
        points: usize,
    ) -> Result<CurvesFile> {
        if path.as_os_str() == "-" {
            bail!("--curves -: give a file (the sweep's rows go to standard output)");
        }
        if let Some(n) = samples
            && (n as u64).saturating_mul(points as u64) > MAX_CURVE_ROWS
        {
            bail!(
                "--curves: {n} variants on {points} frequencies are more than the {MAX_CURVE_ROWS} rows a curves file takes: ask for fewer (--samples, --points) or use --bands"
            );
        }
        let mut rows = Rows::open(Some(path))?;
        let mut header = String::from("variant,f_hz,apparent_mass");
        for (name, _) in outputs {
            header.push(',');
            header.push_str(name);
        }
        header.push('\n');
        rows.write(&header)?;
        Ok(CurvesFile { rows, written: 0 })
    }

    /// Writes a variant's rows ([`format`]), `count` of them.
    pub fn write(&mut self, text: &str, count: usize) -> Result<()> {
        self.written += count as u64;
        if self.written > MAX_CURVE_ROWS {
            bail!(
                "--curves: more than the {MAX_CURVE_ROWS} rows a curves file takes: use fewer variants or --bands"
            );
        }
        self.rows.write(text)
    }

    /// Flushes the file and puts it in its place.
    pub fn finish(self) -> Result<()> {
        self.rows.finish()
    }
}

/// The rows of variant `v` (its kept curves) on `grid_hz`, formatted where
/// the variant is computed; empty without curves.
pub fn format(v: &Variant, grid_hz: &[f64]) -> String {
    let Some(c) = &v.curves else {
        return String::new();
    };
    let mut text = String::with_capacity(grid_hz.len() * 24 * (3 + c.outputs.len()));
    let mut shortest = ryu::Buffer::new();
    let index = v.index.to_string();
    for (i, f) in grid_hz.iter().enumerate() {
        text.push_str(&index);
        let values = [*f, c.apparent_mass[i]]
            .into_iter()
            .chain(c.outputs.iter().map(|o| o[i]));
        for x in values {
            crate::output::push_number(&mut text, &mut shortest, x);
        }
        text.push('\n');
    }
    text
}
