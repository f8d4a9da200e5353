//! `sweep`: variants of a model in parallel, one CSV row each, and the
//! percentile bands of their curves.

use std::fmt::Write;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Result, anyhow, bail};
use bodyvib_core::frf::{Spacing, grid};
use bodyvib_core::sweep::band_table::gather;
use bodyvib_core::sweep::bands::Bands;
use bodyvib_core::sweep::{Sweep, Variant};

use super::{in_model, load};

pub(crate) mod bands;
mod curves;
pub(crate) mod exposure;
mod table;
pub(crate) mod vary;
use crate::args::SweepArgs;
use crate::progress::Progress;
use vary::{Column, Varied, correlation};

/// The most variants one sweep computes (a CSV of about 200 GB).
pub const MAX_SAMPLES: usize = 1_000_000_000;

/// Variants computed in parallel, then written in order, at a time: the
/// rows in memory do not grow with `--samples`.
const CHUNK: usize = 1 << 14;

/// The chunk when whole curves are written: their text (about 16 kB a
/// variant on 200 points) is held for a chunk at a time.
const CHUNK_CURVES: usize = 1 << 10;

pub fn run(args: &SweepArgs) -> Result<()> {
    let (mut model, sys) = load(&args.model)?;
    let mut table = None;
    let Varied {
        vary,
        labels,
        columns: varied,
    } = match &args.variants {
        Some(path) => {
            let (t, vary) = table::Table::open(path, &mut model)?;
            table = Some(t);
            Varied {
                columns: (0..vary.len())
                    .map(|vary| Column::Parameter { vary })
                    .collect(),
                labels: Vec::new(),
                vary,
            }
        }
        None => vary::build(&mut model, &args.vary, &args.reference)?,
    };
    if args.samples == 0 {
        bail!("--samples 0: ask for at least one variant");
    }
    if args.samples > MAX_SAMPLES {
        bail!(
            "--samples {}: at most {MAX_SAMPLES} variants in one sweep",
            args.samples
        );
    }
    let pool = crate::commands::thread_pool(args.threads)?;
    let banding = args.bands.is_some() || args.plot.is_some();
    if banding {
        bands::check(&args.percentiles)?;
    }
    if let Some(path) = &args.bands {
        bands::check_output(path)?;
    }
    let f = in_model(&args.model, grid(0.3, 20.0, args.points, Spacing::Log))?;
    let n_modes = super::undamped(&args.model, &sys)?.modes.len();
    let mut sweep =
        Sweep::new(&model, &vary, args.seed, &f)?.keep_curves(banding || args.curves.is_some());
    let outputs = sweep.outputs().to_vec();
    let series = if banding {
        (1 + outputs.len()) * f.len()
    } else {
        0
    };
    if let Some(path) = &args.correlation {
        sweep = sweep.with_correlation(&correlation(path, &labels)?)?;
    }
    let exposure = exposure::build(&args.exposure, &sys)?;
    if let Some(e) = &exposure {
        sweep = sweep.with_quadrature(e.quadrature.clone())?;
    }
    let exposed = exposure.as_ref().map(|e| e.names()).unwrap_or_default();
    let mut header = String::from("variant");
    for c in &varied {
        header.push(',');
        header.push_str(&c.name(&model, &vary));
    }
    for name in bodyvib_core::sweep::scalar_names(n_modes, &outputs) {
        write!(header, ",{name}")?;
    }
    for (name, _) in &exposed {
        write!(header, ",{name}")?;
    }
    header.push('\n');
    let mut plot = match &args.plot {
        Some(path) => {
            crate::figures::check_path(path)?;
            let mut units: Vec<Option<String>> =
                varied.iter().map(|c| c.unit(&model, &vary)).collect();
            units.extend(std::iter::repeat_n(None, n_modes + 2));
            for (_, u) in &outputs {
                units.extend([None, Some(u.clone())]);
            }
            units.extend(exposed.iter().map(|(_, u)| Some(u.clone())));
            Some(sweep_plot(
                header.trim_end(),
                units,
                varied.len(),
                n_modes,
                args.scatter.as_deref(),
            )?)
        }
        None => None,
    };
    let writing_curves = args.curves.is_some();
    let chunk = if writing_curves { CHUNK_CURVES } else { CHUNK };
    // A table's first rows are read (and checked) before anything is
    // written, so that a bad table writes nothing.
    let mut first = match table.as_mut() {
        Some(t) => Some(t.chunk(chunk)?),
        None => None,
    };
    let mut curves = match &args.curves {
        Some(path) => Some(curves::CurvesFile::open(
            path,
            &outputs,
            table.is_none().then_some(args.samples),
            f.len(),
        )?),
        None => None,
    };
    let mut out = crate::output::rows::Rows::open(args.out.output.as_deref())?;
    out.write(&header)?;
    let plotting = plot.is_some();
    let done = AtomicU64::new(0);
    let progress = Mutex::new(Progress::new(&format!("sweep {}", args.model)));
    let total = table.is_none().then_some(args.samples as u64);
    let mut gathered = Bands::new(series);
    let mut start = 0;
    loop {
        // The next chunk: rows of the table, or the next indices' factors.
        let given = match (first.take(), table.as_mut()) {
            (Some(rows), _) => Some(rows),
            (None, Some(t)) => Some(t.chunk(chunk)?),
            (None, None) => None,
        };
        let end = match &given {
            Some(rows) => start + rows.len(),
            None => (start + chunk).min(args.samples),
        };
        if end == start {
            break;
        }
        if end > MAX_SAMPLES {
            bail!("--variants: more than {MAX_SAMPLES} rows");
        }
        // Each row is formatted, and its curves counted, where it is
        // computed, in parallel; the parts are joined in order.
        let (rows, part) = pool.install(|| {
            gather(
                start..end,
                series,
                |i| -> Result<Variant> {
                    Ok(match &given {
                        Some(rows) => sweep.variant_of(i, rows[i - start].clone()),
                        None => sweep.variant(i),
                    }?)
                },
                |v| -> Result<_> {
                    let values = plotting.then(|| columns(v, &varied, n_modes, exposure.as_ref()));
                    let text = row(v, &varied, n_modes, exposure.as_ref());
                    let curve = writing_curves.then(|| curves::format(v, &f));
                    let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                    if (d.is_multiple_of(64) || Some(d) == total)
                        && let Ok(mut p) = progress.lock()
                    {
                        p.update(d, total);
                    }
                    Ok((text, values, curve))
                },
            )
        })?;
        gathered.merge(&part)?;
        for (r, values, curve) in &rows {
            out.write(r)?;
            if let (Some(c), Some(text)) = (curves.as_mut(), curve) {
                c.write(text, f.len())?;
            }
            if let (Some(p), Some(v)) = (plot.as_mut(), values) {
                p.push(v);
            }
        }
        start = end;
        if table.is_none() && end == args.samples {
            break;
        }
    }
    drop(progress);
    let table = banding.then(|| bands::Table::new(&outputs, &f, &gathered, &args.percentiles));
    if let (Some(t), Some(path)) = (&table, &args.bands) {
        crate::output::write_atomic(path, bands::csv(t).as_bytes())
            .map_err(|e| anyhow!("{}: cannot write: {e}", path.display()))?;
    }
    if let (Some(p), Some(path)) = (&plot, &args.plot) {
        crate::figures::write(path, &p.figure(&args.model, start, table.as_ref()))?;
    }
    if let Some(c) = curves {
        c.finish()?;
    }
    out.finish()
}

/// The figure's gatherer for the CSV columns of `header` (after `variant`):
/// the varied parameters (with their `units`), `modes` frequencies, the
/// peak's frequency and mass.
fn sweep_plot(
    header: &str,
    units: Vec<Option<String>>,
    varied: usize,
    modes: usize,
    scatter: Option<&str>,
) -> Result<crate::figures::sweep::SweepPlot> {
    let names: Vec<String> = header.split(',').skip(1).map(String::from).collect();
    let hist: Vec<usize> = (varied..names.len()).collect();
    let find = |n: &str| {
        names.iter().position(|c| c == n).ok_or_else(|| {
            anyhow!(
                "--scatter {}: no column `{n}`; the columns are {}",
                scatter.unwrap_or(""),
                names.join(", ")
            )
        })
    };
    let (x, y) = match scatter {
        Some(spec) => {
            let Some((a, b)) = spec.split_once(',') else {
                bail!("--scatter {spec}: give two columns, X,Y");
            };
            (find(a.trim())?, find(b.trim())?)
        }
        None => (0, varied + modes),
    };
    Ok(crate::figures::sweep::SweepPlot::new(
        names, units, hist, x, y,
    ))
}

/// A variant's values in the CSV's column order (after `variant`).
fn columns(
    r: &Variant,
    varied: &[Column],
    n_modes: usize,
    exposure: Option<&bodyvib_ride::population::Exposure>,
) -> Vec<f64> {
    let mut v: Vec<f64> = varied.iter().map(|c| c.value(r)).collect();
    bodyvib_ride::population::scalars_into(r, n_modes, exposure, &mut v);
    v
}

/// One CSV row: the index, the varied parameters' values, the natural
/// frequencies, the apparent-mass peak and each output's transmissibility
/// peak, each number in its shortest form
/// that reads back exactly (ryu; `format!` took a fifth of a 10 000-variant
/// sweep).
fn row(
    r: &Variant,
    varied: &[Column],
    n_modes: usize,
    exposure: Option<&bodyvib_ride::population::Exposure>,
) -> String {
    let values = columns(r, varied, n_modes, exposure);
    let mut line = String::with_capacity(24 * (values.len() + 1));
    let mut shortest = ryu::Buffer::new();
    line.push_str(&r.index.to_string());
    // A mode a variant does not have is an empty cell.
    let missing = varied.len() + r.frequencies_hz.len()..varied.len() + n_modes;
    for (k, v) in values.into_iter().enumerate() {
        if missing.contains(&k) {
            line.push(',');
        } else {
            crate::output::push_number(&mut line, &mut shortest, v);
        }
    }
    line.push('\n');
    line
}
