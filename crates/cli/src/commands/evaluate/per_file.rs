//! `evaluate --per-file`: every file a record of its own (its own day),
//! evaluated in parallel a window of files at a time and written in the
//! order given as each window is done, so memory holds one window's
//! results whatever the number of files. A file that fails gives its error
//! in its place and the others go on; the exit status is then 1. A
//! directory stands for the records in it (`listing`).

use anyhow::{Result, anyhow, bail};
use bodyvib_exposure::assess::{Report, assess};
use bodyvib_exposure::context::Context;
use bodyvib_exposure::evaluate::{AxisChoice, EvalOptions, evaluate};
use bodyvib_exposure::record::{ReadOptions, open, parse_duration};
use bodyvib_exposure::{ExposureError, Weighting};
use rayon::prelude::*;

use super::{context_of, render::to_table};
use crate::args::{ContextArg, EvaluateArgs, EvaluateFormat};
use crate::output::rows::Rows;
use crate::progress::Progress;

/// Files evaluated at a time, per thread: enough to keep every core busy
/// while one slow file finishes, few enough that results do not pile up.
const WINDOW_PER_THREAD: usize = 4;

pub(super) fn run(args: &EvaluateArgs) -> Result<()> {
    if args.context == ContextArg::Shock || args.iso2631_5 {
        bail!(
            "--per-file: ISO 2631-5 (--context shock, --iso2631-5) is evaluated for one day's records; leave out --per-file"
        );
    }
    if args.context == ContextArg::RailComfort {
        bail!(
            "--per-file: --context rail-comfort evaluates one run at a time; leave out --per-file"
        );
    }
    if args.plot.is_some() || args.export_weighted.is_some() {
        bail!(
            "--per-file: --plot and --export-weighted draw or write one day's records; leave out --per-file"
        );
    }
    if let Some(p) = args.files.iter().find(|p| p.as_os_str() == "-") {
        bail!(
            "{}: --per-file reads files, not standard input",
            p.display()
        );
    }
    let files = super::listing::records(&args.files)?;
    let pool = crate::commands::thread_pool(args.threads)?;
    let durations = args
        .duration
        .iter()
        .map(|d| parse_duration(d).map_err(|e| anyhow!("--duration: {e}")))
        .collect::<Result<Vec<f64>>>()?;
    if !(durations.is_empty() || durations.len() == 1 || durations.len() == files.len()) {
        bail!(
            "--duration: {} durations for {} files; give one for all, or one per file",
            durations.len(),
            files.len()
        );
    }
    if !(args.tau.is_finite() && args.tau > 0.0) {
        bail!("--tau: τ = {} s is not a positive time", args.tau);
    }
    let weighting = (args.weighting.as_deref())
        .map(str::parse::<Weighting>)
        .transpose()
        .map_err(|e| anyhow!("--weighting: {e}"))?;
    let job = Job {
        context: context_of(args.context),
        choice: AxisChoice {
            columns: args.columns.clone(),
            axis: args.axis.clone(),
            weighting,
        },
        options: EvalOptions {
            tau_s: args.tau,
            spectrum: !args.no_spectrum,
            ..EvalOptions::default()
        },
        read: ReadOptions {
            fs_hz: args.fs,
            sensitivity: args.sensitivity,
        },
    };
    let window = WINDOW_PER_THREAD * pool.current_num_threads();
    let mut out = Rows::open(args.out.output.as_deref())?;
    let mut progress = Progress::new("evaluate --per-file");
    let total = files.len();
    let mut failed = 0usize;
    // --format json is one array of the files' results, written as they come.
    let array = args.format == EvaluateFormat::Json;
    if array {
        out.write("[\n")?;
    }
    let mut written = 0usize;
    for (w, paths) in files.chunks(window).enumerate() {
        let first = w * window;
        let results: Vec<(String, Result<Report>)> = pool.install(|| {
            paths
                .par_iter()
                .enumerate()
                .map(|(j, path)| {
                    let i = first + j;
                    let duration = match durations.as_slice() {
                        [] => None,
                        [one] => Some(*one),
                        all => all.get(i).copied(),
                    };
                    let name = path.display().to_string();
                    let report = job.evaluate(path, &name, duration);
                    (name, report)
                })
                .collect()
        });
        for (name, report) in results {
            let text = match report {
                Ok(r) => render(&r, &name, args.format)?,
                Err(e) => {
                    failed += 1;
                    eprintln!("bodyvib: error: {e:#}");
                    failure(&name, &e, args.format)?
                }
            };
            if array && written > 0 {
                out.write(",\n")?;
            }
            out.write(if array { text.trim_end() } else { &text })?;
            written += 1;
        }
        progress.update((first + paths.len()) as u64, Some(total as u64));
    }
    drop(progress);
    if array {
        out.write("\n]\n")?;
    }
    out.finish()?;
    if failed > 0 {
        bail!("{failed} of {total} files could not be evaluated");
    }
    Ok(())
}

/// What every file is evaluated with.
struct Job {
    context: Context,
    choice: AxisChoice,
    options: EvalOptions,
    read: ReadOptions,
}

impl Job {
    /// The file at `path` evaluated and assessed as a day of its own.
    fn evaluate(
        &self,
        path: &std::path::Path,
        name: &str,
        duration: Option<f64>,
    ) -> Result<Report> {
        let at = |e: ExposureError| anyhow!("{name}: {}", crate::words::exposure(&e, "--fs"));
        let mut source = open(path, &self.read).map_err(at)?;
        let axes =
            bodyvib_exposure::evaluate::plan_axes(source.channels(), self.context, &self.choice)
                .map_err(at)?;
        let result = evaluate(source.as_mut(), &axes, &self.options, &mut |_, _| {}).map_err(at)?;
        Ok(assess(self.context, vec![(result, duration)]))
    }
}

/// One file's result: a JSON object with its `file` (one line for jsonl,
/// an element of the array for json), or its table under its name.
fn render(r: &Report, name: &str, format: EvaluateFormat) -> Result<String> {
    let files = [name.to_string()];
    Ok(match format {
        EvaluateFormat::Table => format!("{name}\n{}\n", to_table(r, &files)),
        EvaluateFormat::Json | EvaluateFormat::Jsonl => {
            let mut v = serde_json::to_value(r.with_files(&files))?;
            if let Some(map) = v.as_object_mut() {
                map.insert("file".into(), name.into());
            }
            line(&v, format)?
        }
    })
}

/// A file that failed, in its place: `{"file", "error"}`, or a line.
fn failure(name: &str, e: &anyhow::Error, format: EvaluateFormat) -> Result<String> {
    Ok(match format {
        EvaluateFormat::Table => format!("{name}\n  error: {e:#}\n\n"),
        _ => line(
            &serde_json::json!({"file": name, "error": format!("{e:#}")}),
            format,
        )?,
    })
}

/// `v` on one line (jsonl) or pretty (json), with its newline.
fn line(v: &serde_json::Value, format: EvaluateFormat) -> Result<String> {
    Ok(if format == EvaluateFormat::Jsonl {
        format!("{}\n", serde_json::to_string(v)?)
    } else {
        format!("{}\n", serde_json::to_string_pretty(v)?)
    })
}
