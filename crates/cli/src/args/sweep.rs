//! Arguments of `sweep`.

use clap::Args;

use super::OutputArgs;

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// A preset name or a path to a model file.
    pub model: String,
    /// `NAME=DIST`: multiply parameter NAME (an attached model's as
    /// `occupant.k1z`) by a random factor; DIST is `LO..HI` (uniform),
    /// `uniform(LO,HI)`, `normal(MEAN,SD)`, `lognormal(MEAN,SD)` (the
    /// factor's mean and standard deviation) or `truncnormal(MEAN,SD,LO,HI)`.
    /// `all-stiffness=DIST` / `all-damping=DIST`: each stiffness / damping
    /// parameter independently; `group:G=DIST`: one factor shared by every
    /// parameter the model file puts in group G. Repeatable.
    /// `body_mass=DIST` (kg) and `stature=DIST` (m) vary the person the
    /// model (its `occupant`, or `--part`) stands for, as `bodyvib scale`
    /// scales it: `body_mass=normal(75,12)`.
    #[arg(long, value_name = "NAME=DIST", required_unless_present = "variants")]
    pub vary: Vec<String>,
    #[command(flatten)]
    pub reference: super::PersonArgs,
    /// Correlations between the varied factors: a CSV whose header names
    /// them as --vary does (a parameter, or `group:G`) and whose rows, in
    /// the same order, hold the correlation matrix (a Gaussian copula: each
    /// factor keeps its distribution).
    #[arg(long, value_name = "FILE.csv")]
    pub correlation: Option<std::path::PathBuf>,
    /// The variants as a table instead: a CSV with a header of parameter
    /// names (`occupant.k1z` for an attached model's) and one row per
    /// variant of their values (SI). Read as it is computed: any length.
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["vary", "correlation", "samples", "seed"])]
    pub variants: Option<std::path::PathBuf>,
    /// Number of variants.
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub samples: usize,
    /// Seed of the random factors (the same seed gives the same rows).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Threads (default: every core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Points of the apparent-mass grid (log-spaced, 0.3 to 20 Hz).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub points: usize,
    /// Write the percentile bands of each response magnitude per
    /// frequency to FILE.csv: columns `f_hz`, then `apparent_mass_p5`,
    /// `apparent_mass_p50`, `apparent_mass_p95` (kg) and the same for each
    /// output's transmissibility (`head_vertical_p50`…), for the
    /// `--percentiles` asked. Gathered in constant memory, each within
    /// 0.39 % of the exact order statistic.
    #[arg(long, value_name = "FILE.csv")]
    pub bands: Option<std::path::PathBuf>,
    /// Write every variant's whole curves to FILE.csv: one row per variant
    /// and grid frequency, columns `variant`, `f_hz`, `apparent_mass` (kg)
    /// and each output's transmissibility magnitude, streamed as the rows
    /// are (at most 2²⁷ rows).
    #[arg(long, value_name = "FILE.csv")]
    pub curves: Option<std::path::PathBuf>,
    /// The percentiles of `--bands` and of the figure's bands, each in
    /// [0, 100] (numpy's linear rank convention).
    #[arg(
        long,
        value_name = "P,P,…",
        value_delimiter = ',',
        default_value = "5,50,95"
    )]
    pub percentiles: Vec<f64>,
    /// Also draw FILE (.svg or .png): a histogram of each natural frequency
    /// and of each peak, a scatter of two columns, and the percentile bands
    /// of the apparent mass and of each transmissibility.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<std::path::PathBuf>,
    /// The scatter's columns, `X,Y` (names of the CSV's columns); default:
    /// the first varied parameter against `apparent_mass_peak_hz`.
    #[arg(long, value_name = "X,Y", requires = "plot")]
    pub scatter: Option<String>,
    #[command(flatten)]
    pub exposure: super::ExposureArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}
