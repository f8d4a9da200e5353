//! Command-line arguments (the public contract: names are read by outside checks).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

mod evaluate;
mod fit;
mod frf;
mod report;
mod scale;
mod seat_test;
mod sensitivity;
mod shock;
mod signal;
mod simulate;
mod sweep;

pub use evaluate::{ContextArg, EvaluateArgs, EvaluateFormat};
pub use fit::{FitArgs, FitFormat};
pub use frf::{FrfArgs, SpacingArg};
pub use report::ReportArgs;
pub use scale::ScaleArgs;
pub use seat_test::SeatTestArgs;
pub use sensitivity::{MethodArg, SensitivityArgs, SensitivityFormat};
pub use shock::{PersonArg, ShockArgs, SpineArg};
pub use signal::SignalArgs;
pub use simulate::{KindArg, SimulateArgs, StartArg};
pub use sweep::SweepArgs;

/// Vibration of a seated person in a vehicle: models, modes and frequency responses.
#[derive(Debug, Parser)]
#[command(name = "bodyvib", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// A further folder that model files may attach files from (repeatable).
    /// Without it, only presets and files in the attaching file's folder or
    /// below.
    #[arg(long = "models-dir", value_name = "DIR", global = true)]
    pub models_dir: Vec<std::path::PathBuf>,
    /// Analyse a model with nonlinear elements (end-stops, friction, tabled
    /// dampers) by its linear part: the stops open, without the friction
    /// and the tabled dampers. Without it, frequency-domain analyses refuse
    /// such a model and `simulate` integrates the elements.
    #[arg(long = "linear-part", global = true)]
    pub linear_part: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in models with their titles and sources.
    Models,
    /// Parse and assemble a model and report problems.
    Check {
        /// A preset name (see `bodyvib models`) or a path to a model file.
        model: String,
    },
    /// Print a model's parameters and its M, C, K matrices.
    Show {
        /// A preset name or a path to a model file.
        model: String,
        #[arg(long, value_enum, default_value_t = ShowFormat::Table)]
        format: ShowFormat,
        #[command(flatten)]
        out: OutputArgs,
    },
    /// Natural frequencies and mode shapes, undamped and damped.
    Modes {
        /// A preset name or a path to a model file.
        model: String,
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Also draw the mode shapes to FILE (.svg or .png): stick figures
        /// for models with bodies, bar charts of the shapes otherwise.
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
        /// With --plot: only mode N (1-based), animated (an SVG that moves).
        #[arg(long, value_name = "N", requires = "plot")]
        animate: Option<usize>,
        /// Only the N lowest undamped modes, found sparse (shift-invert
        /// Lanczos, checked by Sylvester's inertia): for a large model, to
        /// 200 000 coordinates. No damped modes or plot.
        #[arg(long, value_name = "N", conflicts_with = "plot")]
        lowest: Option<usize>,
        #[command(flatten)]
        out: OutputArgs,
    },
    /// Frequency responses: apparent mass, impedance and transmissibilities.
    Frf(FrfArgs),
    /// Whole-body vibration exposure of measured records (ISO 2631-1, EU Directive 2002/44/EC).
    Evaluate(EvaluateArgs),
    /// Time-domain response of a model to input acceleration records or a sine.
    Simulate(SimulateArgs),
    /// One self-contained HTML report of a model: parameters, natural
    /// frequencies (beside the paper's Table 6 for its presets), damped
    /// modes, response and mode-shape figures, and a record's exposure.
    Report(ReportArgs),
    /// Population or design sweep: variants with parameters scaled by random
    /// factors, each with its natural frequencies and apparent-mass peak (CSV).
    Sweep(SweepArgs),
    /// A model of one person made a model of another by body mass and
    /// stature (segment masses, lengths and inertias as de Leva 1996
    /// scales them; stiffness and damping so that the natural frequencies
    /// stay), written as a model file.
    Scale(ScaleArgs),
    /// Global sensitivity: Sobol indices (or Morris effects) of each
    /// natural frequency, peak and, with --curves, each curve's magnitude
    /// per frequency, to the parameters varied.
    Sensitivity(SensitivityArgs),
    /// Identification: fit parameters to measured (or reference) apparent
    /// mass and transmissibilities, with standard errors and 95 % intervals.
    Fit(FitArgs),
    /// A seat-test input signal (EN ISO 7096 / EN 13490 / ISO 5007 class) to
    /// a WAV, NPY or CSV file, to play on a rig or drive `simulate --input`.
    Signal(SignalArgs),
    /// The virtual seat test of ISO 10326-1: a seat carrying light and heavy
    /// test persons on an input class (SEAT of three runs each, within
    /// ±5 %), and the damping test with a 75 kg inert mass.
    SeatTest(SeatTestArgs),
}

/// The person a model stands for, where a person's body mass or stature
/// is scaled (`scale`, and the `body_mass` / `stature` draws).
#[derive(Debug, Args)]
pub struct PersonArgs {
    /// The attached part that is the person; default `occupant` when the
    /// model attaches one, else the whole model.
    #[arg(long, value_name = "PREFIX")]
    pub part: Option<String>,
    /// The body mass the model stands for (kg), where its file's
    /// `[subject]` does not say; default: the mass it rests on its supports.
    #[arg(long, value_name = "KG")]
    pub from_mass: Option<f64>,
    /// The stature the model stands for (m), where its file's `[subject]`
    /// does not say.
    #[arg(long, value_name = "M")]
    pub from_stature: Option<f64>,
}

impl PersonArgs {
    /// The person the flags give (what they leave out is `None`).
    pub fn person(&self) -> bodyvib_core::scaling::Person {
        bodyvib_core::scaling::Person {
            body_mass_kg: self.from_mass,
            stature_m: self.from_stature,
        }
    }
}

/// An input PSD each variant's outputs are evaluated under (`sweep`,
/// `sensitivity`): each output's a_w, and SEAT where it moves as the
/// input does.
#[derive(Debug, Args)]
pub struct ExposureArgs {
    /// The input's acceleration PSD: `F1-F2:G` (flat G (m/s²)²/Hz from F1
    /// to F2 Hz) or a CSV file of `f_hz,psd` points (log–log interpolated).
    /// Adds `<output>_a_w` (m/s² or rad/s²) and, for an output of the
    /// input's own motion, `<output>_seat` to every variant.
    #[arg(long, value_name = "PSD", conflicts_with = "input_class")]
    pub psd: Option<String>,
    /// The PSD of a seat-test input class instead (EN ISO 7096 EM1–EM9, EN
    /// 13490 IT1–IT4, BS ISO 5007 AG1–AG3), in its band at its r.m.s.
    #[arg(long, value_name = "CLASS")]
    pub input_class: Option<String>,
    /// One weighting for every output (Wb, Wc, Wd, We, Wf, Wj, Wk, Wm, Wh);
    /// default Wk along an axis, We about one.
    #[arg(long, value_name = "W")]
    pub weighting: Option<String>,
}

#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Write to FILE instead of standard output (written whole or not at all;
    /// `-` is standard output).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Aligned columns with units, for people.
    Table,
    /// JSON, for programs.
    Json,
    /// Comma-separated values, one row a frequency or a mode.
    Csv,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ShowFormat {
    /// Aligned, for people.
    Table,
    /// JSON, for programs.
    Json,
}
