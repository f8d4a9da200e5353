//! The assessor's report of one worker's day (`report --exposure`): the
//! day's A(8) and VDV against the directive's action and limit values with
//! the times to reach them, the ISO 2631-1 caution zone, each task's axes
//! (a_w, VDV, MTVV, crest factor) and figure, and the measurement details
//! with each record's hash. The numbers are `bodyvib_exposure`'s, as
//! `evaluate` prints them; this module only arranges them.

use std::path::PathBuf;

use anyhow::{Result, anyhow, bail};
use bodyvib_exposure::assess::{Report, assess};
use bodyvib_exposure::context::Context;
use bodyvib_exposure::record::{ReadOptions, parse_duration};
use bodyvib_report::{Document, Provenance};

use crate::args::{ContextArg, ReportArgs};
use crate::commands::evaluate::{Evaluated, context_of, evaluate_record};

use super::day::day;
use super::tasks::{file_name, task, task_table};
use crate::table::hours;

/// The largest record a report hashes (64 GiB: a day at 10 kHz on three
/// channels of CSV is about 30 GB).
const MAX_RECORD_BYTES: u64 = 64 << 30;

/// The context of a report's records, refusing those a day's report is not of.
pub(super) fn context(arg: ContextArg) -> Result<Context> {
    match arg {
        ContextArg::Shock => bail!(
            "--context shock: the day's report is of ISO 2631-1; for ISO 2631-5 use `bodyvib evaluate FILES --context shock`"
        ),
        ContextArg::RailComfort => bail!(
            "--context rail-comfort: EN 12299's indices are of one run, not a worker's day; use `bodyvib evaluate FILE --context rail-comfort`"
        ),
        c => Ok(context_of(c)),
    }
}

/// The exposure times of `n` records from `--duration` (`None`: as measured).
pub(super) fn durations(given: &[String], n: usize) -> Result<Vec<Option<f64>>> {
    if given.is_empty() {
        return Ok(vec![None; n]);
    }
    if given.len() != n {
        bail!(
            "--duration: {} duration(s) for {} record(s); give one per record",
            given.len(),
            n
        );
    }
    given
        .iter()
        .map(|d| {
            parse_duration(d)
                .map(Some)
                .map_err(|e| anyhow!("--duration: {e}"))
        })
        .collect()
}

/// A day's records evaluated.
struct Day {
    context: Context,
    /// Each task's record.
    tasks: Vec<(PathBuf, Evaluated)>,
    /// Each record's SHA-256, as the provenance holds it.
    digests: Vec<String>,
    /// The judgement.
    report: Report,
}

/// The records at `paths` evaluated as `args` says (context, columns, rate,
/// sensitivity, durations), each added to the provenance, and the day
/// assessed.
fn evaluate_day(args: &ReportArgs, paths: &[PathBuf], prov: &mut Provenance) -> Result<Day> {
    let context = context(args.context)?;
    let exposure = durations(&args.duration, paths.len())?;
    let read = ReadOptions {
        fs_hz: args.fs,
        sensitivity: args.sensitivity,
    };
    let mut tasks: Vec<(PathBuf, Evaluated)> = Vec::new();
    let mut digests = Vec::new();
    for path in paths {
        // Hashed after it is evaluated: it must read the same twice.
        if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
            bail!(
                "{}: a report gives the SHA-256 of each record, so records must be regular files (not standard input, a pipe or a device)",
                path.display()
            );
        }
        tasks.push((
            path.clone(),
            evaluate_record(path, &read, context, &args.columns)?,
        ));
        prov.add_file("record", path, MAX_RECORD_BYTES)
            .map_err(|e| anyhow!("{}: cannot read: {e}", path.display()))?;
        digests.push(
            prov.inputs
                .last()
                .map_or_else(String::new, |x| x.sha256.clone()),
        );
    }
    let report = assess(
        context,
        tasks
            .iter()
            .zip(&exposure)
            .map(|((_, e), d)| (e.axes.clone(), *d))
            .collect(),
    );
    Ok(Day {
        context,
        tasks,
        digests,
        report,
    })
}

/// The report of `args.exposure`.
pub(super) fn document(args: &ReportArgs, mut prov: Provenance) -> Result<Document> {
    let Day {
        context,
        tasks,
        digests,
        report,
    } = evaluate_day(args, &args.exposure, &mut prov)?;
    let mut doc = Document {
        title: "Whole-body vibration: one worker's day".into(),
        subtitle: vec![format!(
            "{} task{}, {} of exposure · ISO 2631-1:1997, context {context}{}",
            tasks.len(),
            if tasks.len() == 1 { "" } else { "s" },
            hours(Some(report.records.iter().map(|r| r.exposure_s).sum())),
            if context == Context::Health {
                " · Directive 2002/44/EC"
            } else {
                ""
            }
        )],
        ..Default::default()
    };
    day(&mut doc, &report);
    task_table(&mut doc, &report, &tasks);
    for (i, ((path, e), rec)) in tasks.iter().zip(&report.records).enumerate() {
        task(&mut doc, i, path, e, rec, &digests[i], context);
    }
    method(&mut doc);
    doc.provenance = Some(prov);
    Ok(doc)
}

/// A model report's `--record`: the record's exposure as the day's report
/// gives it (one task).
pub(super) fn record_section(
    doc: &mut Document,
    args: &ReportArgs,
    path: &std::path::Path,
    prov: &mut Provenance,
) -> Result<()> {
    let Day {
        context,
        tasks,
        digests,
        report,
    } = evaluate_day(args, &[path.to_path_buf()], prov)?;
    doc.heading(2, "exposure", format!("Exposure: {}", file_name(path)));
    doc.paragraph(format!(
        "The record evaluated as `bodyvib evaluate` does (ISO 2631-1, context {context}), as one task of a day."
    ));
    day(doc, &report);
    task_table(doc, &report, &tasks);
    for (i, ((path, e), rec)) in tasks.iter().zip(&report.records).enumerate() {
        task(doc, i, path, e, rec, &digests[i], context);
    }
    method(doc);
    Ok(())
}

fn method(doc: &mut Document) {
    doc.heading(3, "", "Method");
    doc.note("Each record is frequency-weighted and evaluated as ISO 2631-1:1997 (with the weightings of ISO 8041-1:2017) describes: a_w the weighted r.m.s. (6.4), VDV the fourth-power vibration dose value (6.3.2), MTVV the largest running r.m.s. with the stated τ (6.3.1), the crest factor the weighted peak over a_w. The day's A(8) is k·√(Σ a_w² T / 8 h) per axis and the day's VDV k·(Σ VDV⁴ T/T_meas)^¼, each the largest over the axes (Directive 2002/44/EC, Art. 2–3; ISO 2631-1 Annex B). The time to reach a value is the exposure at the same level and pattern: T·(x/A(8))², T·(x/VDV)⁴. The caution zone is Annex B's Figure B.1 (Eq. B.1, r.m.s.; Eq. B.2, VDV).");
}
