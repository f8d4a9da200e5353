//! The sweep's exposure columns: each output's a_w under `--psd` or
//! `--input-class` and, for an output of the input's own motion, its SEAT
//! (`bodyvib_ride::population`).

use anyhow::{Result, anyhow};
use bodyvib_core::System;
use bodyvib_exposure::Weighting;
use bodyvib_ride::population::Exposure;

use crate::args::ExposureArgs;

/// The exposure `args` ask for over `sys` (the sweep's base system), if any.
pub fn build(args: &ExposureArgs, sys: &System) -> Result<Option<Exposure>> {
    let weighting = match &args.weighting {
        Some(w) => Some(
            w.parse::<Weighting>()
                .map_err(|e| anyhow!("--weighting: {e}"))?,
        ),
        None => None,
    };
    let psd = match (&args.psd, &args.input_class) {
        (Some(spec), _) => crate::commands::psd::parse("--psd", spec)?,
        (None, Some(name)) => crate::commands::class_arg("--input-class", name)?
            .psd()
            .map_err(|e| anyhow!("--input-class {name}: {e}"))?,
        (None, None) if weighting.is_some() => {
            anyhow::bail!("--weighting: give the input's PSD too (--psd or --input-class)")
        }
        (None, None) => return Ok(None),
    };
    Ok(Some(Exposure::new(sys, &psd, weighting)))
}
