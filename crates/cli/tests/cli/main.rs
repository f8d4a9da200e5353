//! Integration tests of the `bodyvib` command line: the built binary is run
//! on the presets and on model files written into temporary directories.
//!
//! This is the only test binary (`tests/cli/main.rs`); its modules live beside
//! it so that Cargo does not build each of them as a test binary of its own.

mod util;

mod bodies;
mod corpus;
mod errors;
mod evaluate;
mod example;
mod export;
mod figures;
mod fit;
mod golden;
mod happy;
mod large;
mod legible;
mod nonlinear;
mod outputs;
mod rail;
mod reports;
mod scale;
mod seat_test;
mod sensitivity;
mod shock;
mod signal;
mod simulate;
mod stretches;
mod sweep;
