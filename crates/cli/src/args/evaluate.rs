//! Arguments of `evaluate` and its contexts.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::{OutputArgs, ShockArgs};

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// Records: CSV (header row; a time column `t`/`time`, or --fs) or WAV.
    /// Several files are partial exposures of one day.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Sampling rate (Hz) of CSV files without a time column.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub fs: Option<f64>,
    /// Which columns are the axes: `x,y,z` (column names, taken as x, y, z in
    /// order) or `z=az,x=ax`; for WAV, the axes of the channels in order.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        conflicts_with = "axis"
    )]
    pub columns: Vec<String>,
    /// Evaluate one axis only (its column is named like the axis).
    #[arg(long, value_name = "AXIS")]
    pub axis: Option<String>,
    /// One weighting for every axis instead of the context's (Wb, Wc, Wd, We, Wf, Wj, Wk, Wm, Wh).
    #[arg(long, value_name = "W")]
    pub weighting: Option<String>,
    /// Evaluation context: the weightings and factors per axis.
    #[arg(long, value_enum, default_value_t = ContextArg::Health)]
    pub context: ContextArg,
    /// Also ISO 2631-5:2018 (multiple shocks) on the z axis: the spinal
    /// dose D_z, D_zd, S_ed, R and the injury probability (`--context
    /// shock` is health with this).
    #[arg(long = "iso2631-5")]
    pub iso2631_5: bool,
    #[command(flatten)]
    pub shock: ShockArgs,
    /// Daily exposure time of each file (e.g. `8h`, `2h,6h`); default: as measured.
    #[arg(long, value_name = "DURATION", value_delimiter = ',')]
    pub duration: Vec<String>,
    /// Running r.m.s. integration time τ (s): 1 (default) or 0.125.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub tau: f64,
    /// WAV: m/s² at digital full scale (required for integer PCM).
    #[arg(long, value_name = "M/S²", allow_negative_numbers = true)]
    pub sensitivity: Option<f64>,
    /// Skip the one-third-octave spectra.
    #[arg(long)]
    pub no_spectrum: bool,
    #[arg(long, value_enum, default_value_t = EvaluateFormat::Table)]
    pub format: EvaluateFormat,
    /// Each file is a record of its own, not a task of one day: evaluated
    /// in parallel on every core (--threads), one result a file in the
    /// order given, as it is done; a file that fails is reported as such
    /// and the others go on (the exit status is then 1). A directory stands
    /// for the .wav and .csv records in it, by name.
    #[arg(long)]
    pub per_file: bool,
    /// Threads (default: every core): with --per-file, files side by
    /// side; else stretches of each long record (WAV) side by side, which
    /// agree with one pass to rounding.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Also draw each axis to FILE (.svg or .png): the weighted
    /// acceleration with its running r.m.s. and MTVV, the one-third-octave
    /// spectrum and the weighting curve.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Write each axis's frequency-weighted acceleration (before k) to FILE:
    /// .csv, .wav or .npy (float32, names in the sidecar FILE.json).
    #[arg(long, value_name = "FILE")]
    pub export_weighted: Option<PathBuf>,
    #[command(flatten)]
    pub out: OutputArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ContextArg {
    /// Seated health: x, y Wd k = 1.4; z Wk k = 1 (A(8), directive, caution zone).
    Health,
    /// Seat-surface comfort: Wd, Wd, Wk, k = 1.
    Comfort,
    /// Backrest: x Wc 0.8, y Wd 0.5, z Wd 0.4.
    Backrest,
    /// Feet: Wk 0.25, 0.25, 0.4.
    Feet,
    /// Rotational (rx, ry, rz): We 0.63, 0.4, 0.2 m/rad.
    Rotational,
    /// Seated health with ISO 2631-5:2018 multiple shocks on z (spinal
    /// dose, R, injury probability).
    Shock,
    /// Railway ride comfort, EN 12299: floor x, y (Wd), z (Wb); seat_x,
    /// seat_y (Wd), seat_z (Wb); back_x (Wc): N_MV, N_VA, N_VD, C_C(t).
    RailComfort,
}

/// How `evaluate` writes its result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EvaluateFormat {
    /// Aligned, for people.
    Table,
    /// JSON, for programs.
    Json,
    /// JSON, one line a result (with --per-file, one line a file).
    Jsonl,
}
