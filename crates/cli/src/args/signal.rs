//! Arguments of `signal`.

use std::path::PathBuf;

use clap::Args;

#[derive(Debug, Args)]
pub struct SignalArgs {
    /// The seat-test input class: EN ISO 7096 EM1–EM9, EN 13490 IT1–IT4,
    /// BS ISO 5007 AG1–AG3.
    #[arg(long, value_name = "CLASS")]
    pub class: String,
    /// Length (seconds, or with a unit: 180s, 3min; default 180 s).
    #[arg(long, value_name = "DURATION")]
    pub duration: Option<String>,
    /// Sampling rate (Hz).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 1000.0,
        allow_negative_numbers = true
    )]
    pub fs: f64,
    /// Seed (the same seed gives the same signal).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// The file: .wav (32-bit float, m/s²), .npy (float32) or else CSV
    /// (columns `t` in s and `z` in m/s²); written whole or not at all.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: PathBuf,
}
