//! Arguments of `fit`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

#[derive(Debug, Args)]
pub struct FitArgs {
    /// A preset name or a path to a model file.
    pub model: String,
    /// A target: a CSV as `frf --measured` (`f_hz`, then `apparent_mass`
    /// and/or output names, optionally `NAME_phase_deg`, `NAME_sd` or a
    /// `weight` column), or a built-in reference (`iso5982-stht`, compared
    /// with the head's vertical output; `iso5982-stht:OUTPUT` names it).
    /// Repeatable: the targets are fitted jointly.
    #[arg(long, value_name = "FILE|REFERENCE", required = true)]
    pub target: Vec<String>,
    /// Free parameters: `NAME=LO..HI` (factors on the model's value), `NAME`
    /// (0.1..10), `all-stiffness`, `all-damping`; an attached model's by its
    /// prefix (`occupant.k1z`). Comma-separated or repeated.
    #[arg(
        long,
        value_name = "NAME[=LO..HI],…",
        value_delimiter = ',',
        required = true
    )]
    pub free: Vec<String>,
    /// The input that moves, or `all` (default: the model's only input, else `all`).
    #[arg(long, value_name = "NAME|all")]
    pub input: Option<String>,
    /// Seed of the Latin-hypercube starts (the same seed gives the same fit).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Starts: the model's own values, then a Latin hypercube of the bounds.
    #[arg(long, value_name = "N", default_value_t = 12)]
    pub starts: usize,
    /// Write the fitted model to FILE (the model file with the fitted values
    /// written in and a comment block on the fit).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = FitFormat::Table)]
    pub format: FitFormat,
    /// Draw each target with the fitted and initial model's curves and the
    /// residuals to FILE (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FitFormat {
    Table,
    Json,
}
