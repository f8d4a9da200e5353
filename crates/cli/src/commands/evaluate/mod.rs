//! `evaluate`: whole-body vibration exposure of measured records: parse the
//! flags, evaluate each record (`bodyvib_exposure::evaluate`), assess the
//! day (`bodyvib_exposure::assess`), render (`render`).

mod listing;
mod per_file;
mod render;
mod shock;

use anyhow::{Context as _, Result, anyhow, bail};
use bodyvib_exposure::assess::assess;
use bodyvib_exposure::context::Context;
use bodyvib_exposure::evaluate::{
    AxisChoice, AxisResult, EvalOptions, evaluate, evaluate_with, plan_axes,
};
use bodyvib_exposure::rail::{RailComfort, RailMeter};
use bodyvib_exposure::record::{ReadOptions, open, parse_duration};
use bodyvib_exposure::{ExposureError, Weighting};

use super::export::Export;
use crate::args::{ContextArg, EvaluateArgs, EvaluateFormat};
use crate::output::emit;
use crate::progress::Progress;
use render::to_table;

/// The ISO 2631-1 or EN 12299 context of a `--context` (shock: health).
pub fn context_of(c: ContextArg) -> Context {
    match c {
        ContextArg::Health | ContextArg::Shock => Context::Health,
        ContextArg::Comfort => Context::Comfort,
        ContextArg::Backrest => Context::Backrest,
        ContextArg::Feet => Context::Feet,
        ContextArg::Rotational => Context::Rotational,
        ContextArg::RailComfort => Context::RailComfort,
    }
}

pub fn run(args: &EvaluateArgs) -> Result<()> {
    if args.per_file {
        return per_file::run(args);
    }
    let context = context_of(args.context);
    let shock = args.context == ContextArg::Shock || args.iso2631_5;
    let person = shock
        .then(|| super::shock::person(&args.shock))
        .transpose()?;
    if shock && let Some(p) = args.files.iter().find(|p| p.as_os_str() == "-") {
        bail!(
            "{}: ISO 2631-5 reads a record twice (its mean first, then the spinal response): give a file, not standard input",
            p.display()
        );
    }
    let weighting = args
        .weighting
        .as_deref()
        .map(str::parse::<Weighting>)
        .transpose()
        .map_err(|e| anyhow!("--weighting: {e}"))?;
    let durations = args
        .duration
        .iter()
        .map(|d| parse_duration(d).map_err(|e| anyhow!("--duration: {e}")))
        .collect::<Result<Vec<f64>>>()?;
    if !durations.is_empty() && durations.len() != args.files.len() {
        bail!(
            "--duration: {} duration(s) for {} file(s); give one per file",
            durations.len(),
            args.files.len()
        );
    }
    if !(args.tau.is_finite() && args.tau > 0.0) {
        bail!("--tau: τ = {} s is not a positive time", args.tau);
    }
    let choice = AxisChoice {
        columns: args.columns.clone(),
        axis: args.axis.clone(),
        weighting,
    };
    let options = EvalOptions {
        tau_s: args.tau,
        spectrum: !args.no_spectrum || args.plot.is_some(),
        trace_points: args.plot.as_ref().map(|_| 1200),
        threads: super::thread_count(args.threads)?,
        ..EvalOptions::default()
    };
    let read = ReadOptions {
        fs_hz: args.fs,
        sensitivity: args.sensitivity,
    };
    if args.export_weighted.is_some() && args.files.len() > 1 {
        bail!(
            "--export-weighted: one record at a time ({} given)",
            args.files.len()
        );
    }
    if context == Context::RailComfort {
        if args.files.len() > 1 {
            bail!(
                "--context rail-comfort: one record at a time ({} given): EN 12299's periods are of one run",
                args.files.len()
            );
        }
        if args.weighting.is_some() {
            bail!("--weighting: the rail-comfort context weights as EN 12299 does (Wd, Wb, Wc)");
        }
    }
    let mut rail: Option<RailComfort> = None;
    let mut records = Vec::new();
    for (i, path) in args.files.iter().enumerate() {
        let name = path.display().to_string();
        let at = |e: ExposureError| anyhow!("{name}: {}", crate::words::exposure(&e, "--fs"));
        let mut source = open(path, &read).map_err(at)?;
        let axes = plan_axes(source.channels(), context, &choice).map_err(at)?;
        // Not when the user chose the axes by name (`--axis`, `--columns z=az`).
        if choice.axis.is_none() && !choice.columns.iter().any(|c| c.contains('=')) {
            warn_unused(&name, source.channels(), &axes);
        }
        let mut progress = Progress::new(&name);
        let mut update = |d, t| progress.update(d, t);
        // EN 12299 takes the weighted signals as they are computed.
        let mut meter = (context == Context::RailComfort)
            .then(|| RailMeter::new(source.fs_hz(), &axes))
            .transpose()
            .map_err(at)?;
        let mut export = match &args.export_weighted {
            Some(out) => Some(Export::new(out, &axes, source.channels(), source.fs_hz())?),
            None => None,
        };
        // Without a taker of the weighted signals, long records go in
        // stretches on --threads.
        let result = if meter.is_none() && export.is_none() {
            evaluate(source.as_mut(), &axes, &options, &mut update)
        } else {
            evaluate_with(
                source.as_mut(),
                &axes,
                &options,
                &mut update,
                &mut |axis, x| {
                    if let Some(m) = &mut meter {
                        m.push(axis, x);
                    }
                    export.as_mut().map_or(Ok(()), |e| e.push(axis, x))
                },
            )
        };
        let result = match (result, export.as_mut().and_then(|e| e.failed.take())) {
            (_, Some(e)) => return Err(e),
            (r, None) => r.map_err(at)?,
        };
        if let Some(e) = export {
            e.commit()?;
        }
        rail = meter.map(RailMeter::finish);
        if let (Some(given), Some(&d)) = (args.duration.get(i), durations.get(i)) {
            warn_bare_duration(&name, given, d, &result);
        }
        records.push((result, durations.get(i).copied()));
    }
    let files: Vec<String> = args.files.iter().map(|p| p.display().to_string()).collect();
    if let Some(path) = &args.plot {
        let axes: Vec<(String, &AxisResult)> = records
            .iter()
            .zip(&files)
            .flat_map(|((r, _), f)| r.iter().map(move |a| (f.clone(), a)))
            .collect();
        crate::figures::write(
            path,
            &crate::figures::exposure::figure(&figure_title(&files, context), &axes),
        )?;
    }
    let day = match &person {
        Some(p) => Some(shock::assess(args, &read, &files, &records, p)?),
        None => None,
    };
    let report = assess(context, records);
    let text = match args.format {
        EvaluateFormat::Json | EvaluateFormat::Jsonl => {
            let mut v = serde_json::to_value(report.with_files(&files))?;
            if let (Some(day), Some(map)) = (&day, v.as_object_mut()) {
                map.insert("iso2631_5".into(), serde_json::to_value(day)?);
            }
            if let (Some(r), Some(map)) = (&rail, v.as_object_mut()) {
                map.insert("en12299".into(), serde_json::to_value(r)?);
            }
            if args.format == EvaluateFormat::Jsonl {
                format!("{}\n", serde_json::to_string(&v)?)
            } else {
                format!("{}\n", serde_json::to_string_pretty(&v)?)
            }
        }
        EvaluateFormat::Table => {
            let mut t = to_table(&report, &files);
            if let Some(day) = &day {
                t.push_str(&super::shock::table(day, &files));
            }
            if let Some(r) = &rail {
                t.push_str(&render::rail_table(r));
            }
            t
        }
    };
    if let Some(day) = &day {
        super::shock::warn(day);
    }
    emit(args.out.output.as_deref(), &text).context("evaluate")
}

/// Channels of a record that no axis evaluates are said, not dropped
/// silently (a WAV's extra channels under `--columns x,z`, a CSV column
/// that names no axis).
fn warn_unused(name: &str, channels: &[String], axes: &[bodyvib_exposure::evaluate::AxisSpec]) {
    let unused: Vec<&str> = (channels.iter().enumerate())
        .filter(|(i, _)| axes.iter().all(|a| a.channel != *i))
        .map(|(_, c)| c.as_str())
        .collect();
    if !unused.is_empty() {
        eprintln!(
            "bodyvib: warning: {name}: {} {} not evaluated (no axis is given for {}; see --columns)",
            if unused.len() == 1 {
                "channel"
            } else {
                "channels"
            },
            unused.join(", "),
            if unused.len() == 1 { "it" } else { "them" },
        );
    }
}

/// A bare number given to `--duration` is seconds; one shorter than the
/// record itself was most likely meant in hours.
fn warn_bare_duration(name: &str, given: &str, exposure_s: f64, axes: &[AxisResult]) {
    let measured = axes
        .iter()
        .map(|a| a.weighted.duration_s)
        .fold(0.0, f64::max);
    if given.trim().parse::<f64>().is_ok() && exposure_s < measured {
        eprintln!(
            "bodyvib: warning: {name}: --duration {given} is {given} s (a bare number is seconds), shorter than the record's {} s: for hours write {given}h",
            crate::table::num(measured, 4)
        );
    }
}

/// One record evaluated for a report: its axes (with the time trace for
/// the figure and the spectrum), its sampling rate and its channels.
pub struct Evaluated {
    /// The axes.
    pub axes: Vec<AxisResult>,
    /// Sampling rate (Hz).
    pub fs_hz: f64,
    /// The record's channels, in order.
    pub channels: Vec<String>,
}

/// Evaluates the record at `path` in `context` (the axes its columns name,
/// or `columns`), with the spectrum and the figure's trace.
pub fn evaluate_record(
    path: &std::path::Path,
    read: &ReadOptions,
    context: Context,
    columns: &[String],
) -> Result<Evaluated> {
    let name = path.display().to_string();
    let at = |e: ExposureError| anyhow!("{name}: {}", crate::words::exposure(&e, "--fs"));
    let mut source = open(path, read).map_err(at)?;
    let choice = AxisChoice {
        columns: columns.to_vec(),
        axis: None,
        weighting: None,
    };
    let axes = plan_axes(source.channels(), context, &choice).map_err(at)?;
    if !columns.iter().any(|c| c.contains('=')) {
        warn_unused(&name, source.channels(), &axes);
    }
    let options = EvalOptions {
        spectrum: true,
        trace_points: Some(1200),
        ..EvalOptions::default()
    };
    let mut progress = Progress::new(&name);
    let result = evaluate(source.as_mut(), &axes, &options, &mut |d, t| {
        progress.update(d, t)
    })
    .map_err(at)?;
    Ok(Evaluated {
        axes: result,
        fs_hz: source.fs_hz(),
        channels: source.channels().to_vec(),
    })
}

/// The ISO 2631-1 figure title of records `files` in `context`.
pub fn figure_title(files: &[String], context: Context) -> String {
    format!(
        "{}: exposure ({})",
        crate::figures::response::names(&files.iter().map(String::as_str).collect::<Vec<_>>()),
        if context == Context::RailComfort {
            "EN 12299"
        } else {
            "ISO 2631-1"
        }
    )
}
