//! `modes --lowest N`: the lowest undamped modes of a model assembled
//! sparse (shift-invert Lanczos), for models too large for the dense modes.

use std::path::Path;

use anyhow::Result;
use bodyvib_core::modal::{LowestReport, lowest_modes};

use super::modes::{mode_table, to_csv};
use crate::args::Format;
use crate::output::emit;
use crate::table::num;

pub fn run(spec: &str, count: usize, format: Format, output: Option<&Path>) -> Result<()> {
    let (_, sys) = super::load_sparse(spec)?;
    let lowest = {
        let _s = (sys.n() >= super::LARGE).then(|| {
            crate::progress::Spinner::start(format!(
                "{}: the {count} lowest modes of {} coordinates (sparse)",
                sys.name,
                sys.n()
            ))
        });
        super::in_model(spec, lowest_modes(&sys, count))?
    };
    let text = match format {
        Format::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&LowestReport::new(&sys, &lowest))?
        ),
        Format::Csv => to_csv(&sys.coordinates, &sys.inputs, &lowest.modes),
        Format::Table => format!(
            "{}: {} coordinates, {} inputs\n\nthe {} lowest undamped modes (K x = ω² M x), \
             shift-invert Lanczos\n{}\n{} eigenvalues lie below {} rad²/s² by Sylvester's \
             inertia, and the runs found them all; residual {:.1e}\n\
             (shapes with --format json or csv)\n",
            sys.name,
            sys.n(),
            sys.m(),
            lowest.modes.len(),
            mode_table(&sys.coordinates, &sys.inputs, &lowest.modes),
            lowest.count_below,
            num(lowest.checked_below, 6),
            lowest.residual,
        ),
    };
    emit(output, &text)
}
