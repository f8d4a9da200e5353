//! `evaluate`: whole-body vibration exposure of measured records.

use anyhow::{Context as _, Result, anyhow, bail};
use bodyvib_exposure::assess::{Report, assess};
use bodyvib_exposure::context::Context;
use bodyvib_exposure::daily::Assessment;
use bodyvib_exposure::evaluate::{
    AxisChoice, AxisResult, EvalOptions, evaluate, evaluate_with, plan_axes,
};
use bodyvib_exposure::record::{ReadOptions, open, parse_duration};
use bodyvib_exposure::{ExposureError, Weighting};
use serde_json::{Value, json};

use super::export::Export;
use crate::args::{ContextArg, EvaluateArgs, ShowFormat};
use crate::output::emit;
use crate::progress::Progress;
use crate::table::{Table, num};

pub fn run(args: &EvaluateArgs) -> Result<()> {
    let context = match args.context {
        ContextArg::Health => Context::Health,
        ContextArg::Comfort => Context::Comfort,
        ContextArg::Backrest => Context::Backrest,
        ContextArg::Feet => Context::Feet,
        ContextArg::Rotational => Context::Rotational,
    };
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
    let mut records = Vec::new();
    for (i, path) in args.files.iter().enumerate() {
        let name = path.display().to_string();
        let at = |e: ExposureError| anyhow!("{name}: {e}");
        let mut source = open(path, &read).map_err(at)?;
        let axes = plan_axes(source.channels(), context, &choice).map_err(at)?;
        let mut progress = Progress::new(&name);
        let mut update = |d, t| progress.update(d, t);
        let result = match &args.export_weighted {
            None => evaluate(source.as_mut(), &axes, &options, &mut update).map_err(at)?,
            Some(out) => {
                let names = source.channels().to_vec();
                let mut export = Export::new(out, &axes, &names, source.fs_hz())?;
                let result = evaluate_with(
                    source.as_mut(),
                    &axes,
                    &options,
                    &mut update,
                    &mut |axis, x| export.push(axis, x),
                );
                let result = match (result, export.failed.take()) {
                    (_, Some(e)) => return Err(e),
                    (r, None) => r.map_err(at)?,
                };
                export.commit()?;
                result
            }
        };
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
            &crate::figures::exposure::figure("exposure (ISO 2631-1)", &axes),
        )?;
    }
    let report = assess(context, records);
    let text = match args.format {
        ShowFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&to_json(&report, &files))?
        ),
        ShowFormat::Table => to_table(&report, &files),
    };
    emit(args.out.output.as_deref(), &text).context("evaluate")
}

/// The default evaluation (ISO 2631-1 health, every axis the file's
/// columns name) of one record, as the table `evaluate` prints.
pub fn default_table(path: &std::path::Path) -> Result<String> {
    let name = path.display().to_string();
    let at = |e: ExposureError| anyhow!("{name}: {e}");
    let read = ReadOptions {
        fs_hz: None,
        sensitivity: None,
    };
    let mut source = open(path, &read).map_err(at)?;
    let choice = AxisChoice {
        columns: Vec::new(),
        axis: None,
        weighting: None,
    };
    let axes = plan_axes(source.channels(), Context::Health, &choice).map_err(at)?;
    let mut progress = Progress::new(&name);
    let result = evaluate(
        source.as_mut(),
        &axes,
        &EvalOptions::default(),
        &mut |d, t| progress.update(d, t),
    )
    .map_err(at)?;
    let report = assess(Context::Health, vec![(result, None)]);
    Ok(to_table(&report, &[name]))
}

fn axis_json(a: &AxisResult) -> Value {
    let w = &a.weighted;
    json!({
        "axis": a.axis,
        "channel": a.channel,
        "weighting": a.weighting.name(),
        "k": a.k,
        "fs_hz": a.fs_hz,
        "duration_s": w.duration_s,
        "samples": w.samples,
        "a_w": w.a_w,
        "vdv": w.vdv,
        "mtvv": w.mtvv,
        "mtvv_exponential": w.mtvv_exponential,
        "tau_s": w.tau_s,
        "msdv": w.msdv,
        "crest_factor": w.crest_factor,
        "peak": w.peak,
        "peak_time_s": w.peak_time_s,
        "mtvv_time_s": w.mtvv_time_s,
        "mtvv_ratio": w.mtvv_ratio,
        "vdv_ratio": w.vdv_ratio,
        "basic_method_may_underestimate": w.basic_method_may_underestimate(),
        "unweighted_rms": a.unweighted_rms,
        "unweighted_peak": a.unweighted_peak,
        "spectrum": {
            "nominal_hz": a.spectrum.iter().map(|b| b.nominal_hz).collect::<Vec<_>>(),
            "centre_hz": a.spectrum.iter().map(|b| b.centre_hz).collect::<Vec<_>>(),
            "rms": a.spectrum.iter().map(|b| b.rms).collect::<Vec<_>>(),
            "weighted_rms": a.spectrum.iter().map(|b| b.weighted_rms).collect::<Vec<_>>(),
        },
    })
}

fn assessment_json(a: &Assessment) -> Value {
    json!({
        "value": a.value,
        "action_value": a.action,
        "limit_value": a.limit,
        "exceeds_action": a.exceeds_action,
        "exceeds_limit": a.exceeds_limit,
        "time_to_action_h": a.time_to_action_s.map(|s| s / 3600.0),
        "time_to_limit_h": a.time_to_limit_s.map(|s| s / 3600.0),
    })
}

fn to_json(r: &Report, files: &[String]) -> Value {
    let mut axes = Vec::new();
    let mut records = Vec::new();
    for (rec, file) in r.records.iter().zip(files) {
        let rec_axes: Vec<Value> = rec
            .axes
            .iter()
            .map(|a| {
                let mut v = axis_json(a);
                v["file"] = json!(file);
                v
            })
            .collect();
        axes.extend(rec_axes.iter().cloned());
        records.push(json!({
            "file": file,
            "duration_s": rec.duration_s,
            "exposure_s": rec.exposure_s,
            "a_v": rec.a_v,
            "axes": rec_axes,
        }));
    }
    let health = r.health.as_ref();
    json!({
        "context": r.context.name(),
        "axes": axes,
        "a_v": r.a_v,
        "a8": health.map(|h| h.daily.a8),
        "vdv_daily": health.map(|h| h.daily.vdv),
        "exposure_s": health.map(|h| h.daily.exposure_s).unwrap_or_else(|| r.records.iter().map(|x| x.exposure_s).sum()),
        "daily": health.map(|h| json!({
            "a8_axis": h.daily.a8_axis,
            "vdv_axis": h.daily.vdv_axis,
            "axes": h.daily.axes.iter().map(|a| json!({"axis": a.axis, "a8": a.a8, "vdv": a.vdv})).collect::<Vec<_>>(),
        })),
        "comfort": {"a_v": r.comfort.a_v, "reactions": r.comfort.reactions},
        "directive": health.map(|h| json!({
            "a8": assessment_json(&h.directive.a8),
            "vdv": assessment_json(&h.directive.vdv),
        })),
        "health_guidance": health.map(|h| json!({
            "rms_zone": h.caution_zone.rms.name(),
            "vdv_zone": h.caution_zone.vdv.name(),
            "rms_bounds": [h.caution_zone.rms_bounds.0, h.caution_zone.rms_bounds.1],
            "extrapolated": h.caution_zone.extrapolated,
        })),
        "records": records,
    })
}

fn hours(s: Option<f64>) -> String {
    match s {
        None => "never".into(),
        Some(s) if s < 3600.0 => format!("{} min", num(s / 60.0, 3)),
        Some(s) => format!("{} h", num(s / 3600.0, 3)),
    }
}

fn to_table(r: &Report, files: &[String]) -> String {
    let mut out = String::new();
    for (rec, file) in r.records.iter().zip(files) {
        out.push_str(&format!(
            "{file}: {} s measured, {} s exposure, context {}\n",
            num(rec.duration_s, 5),
            num(rec.exposure_s, 5),
            r.context
        ));
        let mut t = Table::new(
            [
                "axis",
                "W",
                "k",
                "a_w (m/s²)",
                "VDV (m/s^1.75)",
                "MTVV (m/s²)",
                "MTVV/a_w",
                "VDV/(a_w T^¼)",
                "crest",
                "peak (m/s²)",
            ]
            .map(String::from)
            .to_vec(),
            2,
        );
        for a in &rec.axes {
            let w = &a.weighted;
            let flag =
                |x: f64, limit: f64| format!("{}{}", num(x, 3), if x > limit { " !" } else { "" });
            t.push(vec![
                format!("{} ({})", a.axis, a.channel),
                a.weighting.name().into(),
                num(a.k, 3),
                num(w.a_w, 4),
                num(w.vdv, 4),
                num(w.mtvv, 4),
                flag(w.mtvv_ratio, 1.5),
                flag(w.vdv_ratio, 1.75),
                flag(w.crest_factor, 9.0),
                num(w.peak, 4),
            ]);
        }
        out.push_str(&t.render());
        if rec
            .axes
            .iter()
            .any(|a| a.weighted.basic_method_may_underestimate())
        {
            out.push_str("  ! the basic method (a_w) may underestimate: report VDV or MTVV as well (ISO 2631-1 6.3)\n");
        }
        out.push('\n');
    }
    out.push_str(&format!(
        "vibration total value a_v: {} m/s²\n",
        num(r.a_v, 4)
    ));
    out.push_str(&format!(
        "comfort (a_v = {} m/s²): {}\n",
        num(r.comfort.a_v, 4),
        r.comfort.reactions.join(" / ")
    ));
    if let Some(h) = &r.health {
        let d = &h.directive;
        out.push_str(&format!(
            "daily exposure ({} h): A(8) = {} m/s² ({} axis), VDV = {} m/s^1.75 ({} axis)\n",
            num(h.daily.exposure_s / 3600.0, 3),
            num(h.daily.a8, 4),
            h.daily.a8_axis,
            num(h.daily.vdv, 4),
            h.daily.vdv_axis
        ));
        for (label, a, unit) in [("A(8)", &d.a8, "m/s²"), ("VDV", &d.vdv, "m/s^1.75")] {
            let state = if a.exceeds_limit {
                "ABOVE THE LIMIT VALUE"
            } else if a.exceeds_action {
                "above the action value"
            } else {
                "below the action value"
            };
            out.push_str(&format!(
                "  EU 2002/44/EC {label}: {state} (action {} {unit}, limit {} {unit}); reached after {} and {}\n",
                a.action,
                a.limit,
                hours(a.time_to_action_s),
                hours(a.time_to_limit_s)
            ));
        }
        let z = &h.caution_zone;
        out.push_str(&format!(
            "  ISO 2631-1 health guidance caution zone: {} it by Eq. B.1 (r.m.s.), {} it by Eq. B.2 (VDV){}\n",
            z.rms.name(),
            z.vdv.name(),
            if z.extrapolated { "; duration outside 10 min–24 h" } else { "" }
        ));
    }
    out
}
