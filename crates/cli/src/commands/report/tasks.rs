//! A day's report, per task: the table of every task's axes, and each
//! task's facts (file, times, channels, digest) and figure.

use std::path::PathBuf;

use bodyvib_exposure::assess::Report;
use bodyvib_exposure::context::Context;
use bodyvib_report::{Block, Cell, Document, Table, Tone};

use crate::commands::evaluate::{Evaluated, figure_title};
use crate::table::{hours, num};

pub(super) fn file_name(p: &std::path::Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

pub(super) fn task_table(doc: &mut Document, r: &Report, tasks: &[(PathBuf, Evaluated)]) {
    doc.heading(2, "tasks", "The tasks");
    let mut rows = Vec::new();
    for ((path, _), rec) in tasks.iter().zip(&r.records) {
        for a in &rec.axes {
            let w = &a.weighted;
            let crest = if w.crest_factor > 9.0 {
                Cell::toned(format!("{} (> 9)", num(w.crest_factor, 3)), Tone::Caution)
            } else {
                Cell::from(num(w.crest_factor, 3))
            };
            rows.push(vec![
                Cell::from(file_name(path)),
                Cell::from(hours(Some(rec.exposure_s))),
                Cell::from(format!("{} ({})", a.axis, a.weighting.name())),
                Cell::from(num(a.k, 3)),
                Cell::from(num(w.a_w, 4)),
                Cell::from(num(a.k * w.a_w, 4)),
                Cell::from(num(w.vdv, 4)),
                Cell::from(num(w.mtvv, 4)),
                crest,
            ]);
        }
    }
    doc.table(Table {
        id: "task-table".into(),
        head: [
            "task",
            "exposure",
            "axis (W)",
            "k",
            "a_w (m/s²)",
            "k·a_w (m/s²)",
            "VDV (m/s^1.75)",
            "MTVV (m/s²)",
            "crest factor",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    if r.records
        .iter()
        .flat_map(|x| &x.axes)
        .any(|a| a.weighted.basic_method_may_underestimate())
    {
        doc.note("A crest factor above 9, or MTVV/a_w above 1.5 or VDV/(a_w T^¼) above 1.75: the basic method (a_w) may underestimate the effects, so the VDV or MTVV is reported as well (ISO 2631-1 6.3).");
    }
}

pub(super) fn task(
    doc: &mut Document,
    i: usize,
    path: &std::path::Path,
    e: &Evaluated,
    rec: &bodyvib_exposure::assess::RecordReport,
    sha256: &str,
    context: Context,
) {
    let name = path.display().to_string();
    doc.heading(
        2,
        &format!("task-{}", i + 1),
        format!("Task {}: {}", i + 1, file_name(path)),
    );
    let samples = rec.axes.first().map_or(0, |a| a.weighted.samples);
    doc.blocks.push(Block::Facts(vec![
        ("file".into(), name.clone()),
        (
            "measured".into(),
            format!("{} s ({samples} samples)", num(rec.duration_s, 5)),
        ),
        ("daily exposure".into(), hours(Some(rec.exposure_s))),
        ("sampling rate".into(), format!("{} Hz", num(e.fs_hz, 6))),
        ("channels".into(), e.channels.join(", ")),
        (
            "evaluated".into(),
            (rec.axes.iter())
                .map(|a| {
                    format!(
                        "{} = {} ({}, k = {})",
                        a.axis,
                        a.channel,
                        a.weighting.name(),
                        num(a.k, 3)
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
        ),
        ("SHA-256".into(), sha256.to_string()),
    ]));
    let axes: Vec<(String, &bodyvib_exposure::evaluate::AxisResult)> =
        rec.axes.iter().map(|a| (name.clone(), a)).collect();
    doc.figure(
        &format!("task-{}-figure", i + 1),
        crate::figures::exposure::figure(&figure_title(&[file_name(path)], context), &axes),
        "Per axis: the weighted acceleration's range (light) with the running r.m.s., a_w and MTVV; the one-third-octave band r.m.s., unweighted and weighted; the weighting.",
    );
}
