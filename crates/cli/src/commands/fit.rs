//! `fit`: parameters of a model fitted to target curves (`bodyvib-core`'s
//! `fit`), shown as a table or JSON, written into a model file, drawn.

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result, anyhow, bail};
use bodyvib_core::Model;
use bodyvib_core::fit::lm::Options;
use bodyvib_core::fit::report::{FitReport, Target};
use bodyvib_core::fit::starts::{MAX_STARTS, fit_from_with, latin_hypercube};
use bodyvib_core::fit::target::parse;
use bodyvib_core::fit::{Free, Problem, Quantity};
use bodyvib_core::frf::Excitation;
use bodyvib_core::reference::REFERENCES;

use super::load;
use crate::args::{FitArgs, FitFormat};
use crate::progress::Progress;
use crate::table::{Table, num};

/// The largest target file read (16 MiB, as `frf --measured`).
const MAX_TARGET_BYTES: u64 = 16 << 20;

/// Factor range of `--free NAME` without one.
const DEFAULT_RANGE: (f64, f64) = (0.1, 10.0);

pub fn run(args: &FitArgs) -> Result<()> {
    if let Some(p) = &args.plot {
        crate::figures::check_path(p)?;
    }
    if args.starts == 0 || args.starts > MAX_STARTS {
        bail!("--starts {}: give 1 to {MAX_STARTS}", args.starts);
    }
    let (mut model, sys) = load(&args.model)?;
    let mut free: Vec<Free> = Vec::new();
    for spec in &args.free {
        let (params, lower, upper) =
            super::factors::parse(&mut model, "--free", spec, Some(DEFAULT_RANGE))?;
        for i in params {
            let name = model.parameters[i].name.clone();
            if free.iter().any(|f| f.name == name) {
                bail!("--free {spec}: parameter `{name}` is free twice");
            }
            free.push(Free { name, lower, upper });
        }
    }
    let excitation = Excitation::choose(&sys, args.input.as_deref());
    if let Excitation::Input(name) = &excitation
        && sys.input_index(name).is_none()
    {
        bail!(
            "--input {name}: the model has no input `{name}` (inputs: {}, or all)",
            sys.inputs
                .iter()
                .map(|u| u.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let outputs: Vec<String> = sys.outputs.iter().map(|o| o.name.clone()).collect();
    let mut targets = Vec::new();
    for spec in &args.target {
        targets.extend(target(spec, &outputs)?);
    }
    let starts = latin_hypercube(&free, args.starts, args.seed);
    let curves: Vec<_> = targets.iter().map(|t| t.curve.clone()).collect();
    let done = AtomicU64::new(0);
    let progress = Mutex::new(Progress::new(&format!("fit {}", args.model)));
    let total = starts.len() as u64;
    let tick = || {
        let d = done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Ok(mut p) = progress.lock() {
            p.update(d, Some(total));
        }
    };
    let problem = Problem::new(&model, &curves, &free, &excitation)
        .map_err(|e| anyhow!("{}: {e}", args.model))?;
    let fits = fit_from_with(&problem, &starts, &Options::default(), &tick)
        .map_err(|e| anyhow!("{}: {e}", args.model))?;
    drop(progress);
    let report = FitReport::new(&model, &free, &targets, &fits, &excitation)
        .map_err(|e| anyhow!("{}: {e}", args.model))?;
    let factors = full_factors(&model, &report);
    if let Some(path) = &args.output {
        write_model(&model, &factors, &report, args, path)?;
    }
    if let Some(path) = &args.plot {
        let fig =
            crate::figures::fit::figure(&args.model, &model, &factors, &targets, &excitation)?;
        crate::figures::write(path, &fig)?;
    }
    let text = match args.format {
        FitFormat::Json => format!("{}\n", serde_json::to_string_pretty(&report)?),
        FitFormat::Table => table(&report),
    };
    crate::output::emit(None, &text)?;
    for w in &report.warnings {
        eprintln!("bodyvib: warning: {w}");
    }
    Ok(())
}

/// The targets a `--target` names: a built-in reference (`NAME[:OUTPUT]`)
/// or the curves of a CSV file.
fn target(spec: &str, outputs: &[String]) -> Result<Vec<Target>> {
    if let Some(t) = super::references::target(spec, "--target", outputs)? {
        return Ok(vec![t]);
    }
    let path = Path::new(spec);
    let meta = std::fs::metadata(path).map_err(|e| {
        let known: Vec<&str> = REFERENCES.iter().map(|r| r.name).collect();
        anyhow!(
            "{spec}: cannot read ({e}); built-in targets: {}",
            known.join(", ")
        )
    })?;
    if !meta.is_file() {
        bail!("{spec}: not a regular file (a device, FIFO or directory)");
    }
    if meta.len() > MAX_TARGET_BYTES {
        bail!(
            "{spec}: {} bytes, more than the {MAX_TARGET_BYTES} a target file may have",
            meta.len()
        );
    }
    let text = std::fs::read_to_string(path).with_context(|| format!("{spec}: cannot read"))?;
    let curves = parse(&text).map_err(|e| anyhow!("{spec}: {e}"))?;
    curves
        .into_iter()
        .map(|curve| {
            let column = match &curve.quantity {
                Quantity::ApparentMass => "apparent_mass".to_string(),
                Quantity::Output(o) if outputs.contains(o) => o.clone(),
                Quantity::Output(o) => bail!(
                    "{spec}: line 1: column `{o}` is no output of the model (apparent_mass or one of: {})",
                    outputs.join(", ")
                ),
            };
            if curve.frequency_hz.is_empty() {
                bail!("{spec}: column `{column}` has no values");
            }
            Ok(Target {
                name: spec.to_string(),
                column,
                curve,
            })
        })
        .collect()
}

/// The fitted factor of every parameter of the model (1 for those not free).
fn full_factors(model: &Model, report: &FitReport) -> Vec<f64> {
    model
        .parameters
        .iter()
        .map(|p| {
            (report.parameters.iter())
                .find(|f| f.name == p.name)
                .map_or(1.0, |f| f.factor)
        })
        .collect()
}

fn table(r: &FitReport) -> String {
    let mut t = Table::new(
        [
            "parameter",
            "value",
            "initial",
            "factor",
            "std error",
            "95 % interval",
            "bound",
        ]
        .map(String::from)
        .to_vec(),
        1,
    );
    for p in &r.parameters {
        t.push(vec![
            p.name.clone(),
            num(p.value, 5),
            num(p.initial, 5),
            num(p.factor, 4),
            p.std_error.map_or("-".into(), |s| num(s, 3)),
            p.ci95.map_or("-".into(), |[a, b]| {
                format!("{} .. {}", num(a, 4), num(b, 4))
            }),
            if p.at_bound { "at bound" } else { "" }.into(),
        ]);
    }
    let mut e = Table::new(
        [
            "target",
            "column",
            "points",
            "rms error",
            "max error",
            "before",
        ]
        .map(String::from)
        .to_vec(),
        2,
    );
    for g in &r.targets {
        e.push(vec![
            g.name.clone(),
            g.column.clone(),
            g.points.to_string(),
            percent(g.rms_relative_error),
            percent(g.max_relative_error),
            percent(g.initial_rms_relative_error),
        ]);
    }
    format!(
        "{}\n{}\ncost {}, residual r.m.s. {}, {} ({} starts, best in {} iterations, {} evaluations in all); standard errors from the {}\n",
        t.render(),
        e.render(),
        num(r.cost, 4),
        num(r.residual_rms, 4),
        converged(r),
        r.starts,
        r.iterations,
        r.total_evaluations,
        r.error_scale,
    )
}

/// A relative error as a percentage, three significant digits (the table
/// and the fitted file's comment say it alike).
fn percent(x: f64) -> String {
    format!("{} %", num(100.0 * x, 3))
}

fn converged(r: &FitReport) -> &'static str {
    if r.converged {
        "converged"
    } else {
        "not converged"
    }
}

/// Writes the model file with the fitted values in, after checking that it
/// reads back as the fitted model.
fn write_model(
    model: &Model,
    factors: &[f64],
    report: &FitReport,
    args: &FitArgs,
    path: &Path,
) -> Result<()> {
    use bodyvib_core::model::rewrite::{Scaled, with_values};
    let set: Vec<Scaled> = (report.parameters.iter())
        .map(|p| Scaled {
            name: p.name.clone(),
            factor: p.factor,
            value: p.value,
        })
        .collect();
    let text = with_values(model.text(), &set, &comment(report, args))
        .map_err(|e| anyhow!("{}: cannot write the fitted values: {e}", path.display()))?;
    let origin = path.display().to_string();
    let reloaded = super::parse_model(&text, &origin)
        .map_err(|e| anyhow!("{origin}: the fitted file would not load: {e}"))?;
    super::same_model(&reloaded, model, factors)
        .map_err(|e| anyhow!("{origin}: the fitted file would not be the fitted model: {e}"))?;
    crate::output::write_atomic(path, text.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))
}

/// The comment block of a fitted model file.
fn comment(r: &FitReport, args: &FitArgs) -> String {
    let mut lines = vec![format!(
        "Fitted by bodyvib {} (`bodyvib fit`) on {} from {}, input {}.",
        env!("CARGO_PKG_VERSION"),
        today(),
        args.model,
        r.input
    )];
    for t in &r.targets {
        lines.push(format!(
            "Target {} ({}, {} points): r.m.s. error {} (largest {}), {} before.",
            t.name,
            t.column,
            t.points,
            percent(t.rms_relative_error),
            percent(t.max_relative_error),
            percent(t.initial_rms_relative_error)
        ));
    }
    for p in &r.parameters {
        lines.push(format!(
            "{} = {} (was {}, bounds {} .. {}{}){}",
            p.name,
            num(p.value, 6),
            num(p.initial, 6),
            num(p.lower, 4),
            num(p.upper, 4),
            if p.at_bound { ", at a bound" } else { "" },
            p.ci95.map_or(String::new(), |[a, b]| format!(
                ", 95 % interval {} .. {}",
                num(a, 4),
                num(b, 4)
            ))
        ));
    }
    lines.push(format!(
        "{} starts (seed {}), {}; cost {}, residual r.m.s. {}.",
        r.starts,
        args.seed,
        converged(r),
        num(r.cost, 4),
        num(r.residual_rms, 4)
    ));
    lines.extend(r.warnings.iter().map(|w| format!("Warning: {w}.")));
    lines.join("\n") + "\n"
}

/// Today's date (UTC) as YYYY-MM-DD, from the system clock (days since
/// 1970 to the civil calendar: H. Hinnant, *chrono-Compatible Low-Level
/// Date Algorithms*, `civil_from_days`).
fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}
