//! Arguments of `sensitivity`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Sobol first-order and total indices (Saltelli design, Jansen
    /// estimators, bootstrap intervals): N (k + 2) evaluations.
    Sobol,
    /// Morris elementary effects (μ, μ*, σ): r (k + 1) evaluations.
    Morris,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SensitivityFormat {
    /// Aligned columns, for people.
    Table,
    /// JSON, for programs.
    Json,
    /// One row per output and input.
    Csv,
}

#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// A preset name or a path to a model file.
    pub model: String,
    /// `NAME=DIST`, as `sweep --vary` takes it (a parameter, an attached
    /// one's by prefix, `all-stiffness`, `group:G`, `body_mass`,
    /// `stature`): each spec's draw is one input. Repeatable.
    #[arg(long, value_name = "NAME=DIST", required = true)]
    pub vary: Vec<String>,
    /// The method.
    #[arg(long, value_enum, default_value_t = MethodArg::Sobol)]
    pub method: MethodArg,
    /// Base samples N (Sobol) or trajectories r (Morris).
    #[arg(long, value_name = "N", default_value_t = 1024)]
    pub samples: usize,
    /// Bootstrap resamples for the Sobol intervals (0: none).
    #[arg(long, value_name = "B", default_value_t = 100)]
    pub bootstrap: usize,
    /// Grid levels of the Morris design (even).
    #[arg(long, value_name = "P", default_value_t = 4)]
    pub levels: usize,
    /// Seed of the design (and of the bootstrap).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Also the indices per frequency of each curve (|apparent mass| and
    /// each |transmissibility|; Sobol, without intervals).
    #[arg(long)]
    pub curves: bool,
    /// Points of the grid (log-spaced, 0.3 to 20 Hz).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub points: usize,
    /// Write every evaluation (the design's probabilities and each output)
    /// to FILE.csv, in SALib's order of its samples.
    #[arg(long, value_name = "FILE.csv")]
    pub evaluations: Option<PathBuf>,
    /// Draw the indices of `--plot-output` (and with --curves, the total
    /// indices per frequency) to FILE (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// The output whose indices the figure draws.
    #[arg(long, value_name = "NAME", default_value = "apparent_mass_peak_hz")]
    pub plot_output: String,
    #[command(flatten)]
    pub reference: super::PersonArgs,
    #[command(flatten)]
    pub exposure: super::ExposureArgs,
    /// Threads (default: every core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    #[arg(long, value_enum, default_value_t = SensitivityFormat::Table)]
    pub format: SensitivityFormat,
    #[command(flatten)]
    pub out: super::OutputArgs,
}
