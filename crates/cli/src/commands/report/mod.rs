//! `report`: one model's whole story — description and parameters (units,
//! groups, values changed from their source), natural frequencies laid out
//! like the paper's Table 6, damped modes, the response and mode-shape
//! figures, compared models with their notes, a record's exposure — or
//! (`--exposure`) an assessor's report of a worker's day; as one
//! self-contained HTML page or a PDF, with the provenance of every input.

use anyhow::Result;
use bodyvib_core::frf::{Excitation, Spacing, frequency_response, grid};
use bodyvib_core::modal::{ModeKind, Modes};
use bodyvib_core::presets::{PAPER_PRESETS, PAPER_TABLE6};
use bodyvib_core::{Model, System};
use bodyvib_report::{Block, Cell, Document, Provenance, Table, Tone};

use super::{in_model, load};
use crate::args::ReportArgs;
use crate::figures;
use crate::output::emit;
use crate::table::num;

mod day;
mod exposure;
mod responses;
mod sections;
mod tasks;
use responses::*;
use sections::*;

/// The command line as run, each argument quoted when the shell would need it.
pub fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Writes `doc` to `path` as PDF when its name ends in `.pdf`, else as
/// HTML (`-`: HTML to standard output).
pub fn write_document(path: &std::path::Path, doc: &Document) -> Result<()> {
    let pdf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pdf"));
    if pdf {
        let bytes = bodyvib_report::to_pdf(doc, &format!("bodyvib {}", env!("CARGO_PKG_VERSION")))?;
        crate::output::write_atomic(path, &bytes)
            .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
    } else {
        emit(Some(path), &bodyvib_report::html::render(doc))
    }
}

fn write(args: &ReportArgs, doc: &Document) -> Result<()> {
    match args.out.output.as_deref() {
        Some(path) => write_document(path, doc),
        None => emit(None, &bodyvib_report::html::render(doc)),
    }
}

pub fn run(args: &ReportArgs) -> Result<()> {
    let prov = Provenance::now(
        command_line(),
        &format!("bodyvib {}", env!("CARGO_PKG_VERSION")),
    );
    let Some(spec) = &args.model else {
        let doc = exposure::document(args, prov)?;
        return write(args, &doc);
    };
    model_report(args, spec, prov)
}

fn model_report(args: &ReportArgs, spec: &str, mut prov: Provenance) -> Result<()> {
    let (model, sys) = load(spec)?;
    let modes = super::undamped(spec, &sys)?;
    let title = if model.info.title.is_empty() {
        spec.to_string()
    } else {
        model.info.title.clone()
    };
    let mut doc = Document {
        title: format!("bodyvib report: {title}"),
        subtitle: vec![format!(
            "Model {spec} · bodyvib {}",
            env!("CARGO_PKG_VERSION")
        )],
        ..Default::default()
    };
    model_section(&mut doc, &model, &sys)?;
    frequency_section(&mut doc, spec, &sys, &modes);
    doc.heading(2, "damped", "Damped modes");
    doc.table(Table::plain(
        "damped-table",
        &["kind", "f (Hz)", "damped f (Hz)", "ζ", "pole (1/s)"],
        damped_rows(&sys)?,
    ));
    responses_section(&mut doc, args, spec, &sys)?;
    doc.heading(2, "modes", "Mode shapes");
    doc.figure(
        "mode-figure",
        figures::modes::figure(&model, &sys, &modes, None)?,
        "",
    );
    if !args.compare.is_empty() {
        compare_section(&mut doc, args)?;
    }
    // Each input once it has been read (and so checked against its limits).
    provenance_of(&mut prov, "model", spec)?;
    for c in &args.compare {
        provenance_of(&mut prov, "compared model", c)?;
    }
    if let Some(m) = &args.measured {
        prov.add_file("measured", m, crate::figures::measured::MAX_BYTES)
            .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", m.display()))?;
    }
    if let Some(path) = &args.record {
        exposure::record_section(&mut doc, args, path, &mut prov)?;
    }
    doc.provenance = Some(prov);
    write(args, &doc)
}

/// Adds a model to the provenance: the text it was read from (a preset's,
/// or the file's as parsed, so that the digest is of what was analysed).
pub fn provenance_of(prov: &mut Provenance, role: &str, spec: &str) -> Result<()> {
    let (model, _) = load(spec)?;
    let name = if bodyvib_core::presets::preset(spec).is_some() {
        format!("preset {spec}")
    } else {
        spec.to_string()
    };
    prov.add_text(role, &name, model.text());
    Ok(())
}
