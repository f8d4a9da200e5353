//! One module a command; each turns core results into text.

mod evaluate;
mod export;
mod frf;
mod inspect;
mod modes;
mod report;
mod simulate;
mod sweep;

use anyhow::Result;
use bodyvib_core::{Model, System, presets};

use crate::args::{Cli, Command};

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Models => inspect::models(),
        Command::Check { model } => inspect::check(&model),
        Command::Show { model, format, out } => {
            inspect::show(&model, format, out.output.as_deref())
        }
        Command::Modes {
            model,
            format,
            plot,
            animate,
            out,
        } => modes::run(
            &model,
            format,
            plot.as_deref(),
            animate,
            out.output.as_deref(),
        ),
        Command::Frf(args) => frf::run(&args),
        Command::Evaluate(args) => evaluate::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Sweep(args) => sweep::run(&args),
    }
}

/// Loads and assembles MODEL (a preset or a path).
pub fn load(spec: &str) -> Result<(Model, System)> {
    let model = presets::load(spec)?;
    let system = model.assemble()?;
    for w in model.warnings() {
        eprintln!("bodyvib: warning: {w}");
    }
    Ok((model, system))
}

/// Prefixes an analysis error with the model it concerns.
pub fn in_model<T>(spec: &str, r: Result<T, bodyvib_core::AnalysisError>) -> Result<T> {
    r.map_err(|e| anyhow::anyhow!("{spec}: {e}"))
}
