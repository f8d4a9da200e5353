//! The library-first calls: `System::simulate` and its `TimeResponse`,
//! `Grid`, `Modes::elastic`, the peak finder — against closed forms and a
//! second route, and every error they give.

use bodyvib_core::frf::peaks::peak;
use bodyvib_core::frf::{Grid, Input};
use bodyvib_core::presets;
use bodyvib_core::sim::{ChannelChoice, Quantity, SimError, Simulator};

#[test]
fn simulate_equals_the_streaming_simulator_and_finds_channels_by_name() {
    let sys = presets::load("seated7-on-cushion")
        .unwrap()
        .assemble()
        .unwrap();
    let fs = 500.0;
    let a: Vec<f64> = (0..3000).map(|k| (k as f64 * 0.05).sin() + 0.3).collect();
    let t = sys.simulate(fs, &[("floor", &a[..])]).unwrap();
    let mut sim = Simulator::new(&sys, fs, ChannelChoice::default()).unwrap();
    let mut rows = Vec::new();
    sim.process(&[&a], &mut rows).unwrap();
    sim.finish(&mut rows);
    let p = sim.channels().len();
    let c = sim
        .channels()
        .iter()
        .position(|c| c.name == "occupant.head_vertical_acc")
        .unwrap();
    let head = t.acceleration("occupant.head_vertical").unwrap();
    assert_eq!(t.len(), 3000);
    for (k, v) in head.iter().enumerate() {
        assert_eq!(*v, rows[k * p + c]);
    }
    assert_eq!(t.force("floor").unwrap().len(), 3000);
    assert_eq!(t.channels[c].quantity, Quantity::Acceleration);
    // The serialised response reads back whole.
    let json = serde_json::to_string(&t).unwrap();
    let back: bodyvib_core::sim::TimeResponse = serde_json::from_str(&json).unwrap();
    assert_eq!(back.channels, t.channels);
    for (a, b) in back
        .columns
        .iter()
        .flatten()
        .zip(t.columns.iter().flatten())
    {
        assert!((a - b).abs() <= 1e-15 * b.abs());
    }
}

#[test]
fn simulate_errors() {
    let sys = presets::load("seated7").unwrap().assemble().unwrap();
    let a = [0.0; 100];
    let e = sys.simulate(1000.0, &[("floor", &a[..])]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "no input `floor` to drive, or named twice (inputs: seat)"
    );
    let e = sys
        .simulate(1000.0, &[("seat", &a[..]), ("seat", &a[..])])
        .unwrap_err();
    assert!(matches!(e, SimError::UnknownInput { .. }));
    let t = sys.simulate(1000.0, &[("seat", &a[..])]).unwrap();
    let e = t.acceleration("head").unwrap_err();
    assert_eq!(
        e.to_string(),
        "no acceleration channel of `head` (those there are: head_vertical, head_pitch)"
    );
    let e = sys.simulate(f64::NAN, &[("seat", &a[..])]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "sampling rate NaN Hz is not positive and finite"
    );
}

#[test]
fn grids_keep_their_reason_and_modes_their_kinds() {
    let sys = presets::load("seated7").unwrap().assemble().unwrap();
    let e = sys
        .frequency_response(Input::All, &Grid::log(20.0, 0.3, 10))
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        Grid::try_log(20.0, 0.3, 10).unwrap_err().to_string()
    );
    assert!(e.to_string().contains("below where it starts"), "{e}");
    let modes = sys.undamped_modes().unwrap();
    assert_eq!(modes.elastic().count(), 7);
    // The paper's lowest mode, 2.724 rad/s.
    let f1 = modes.elastic().next().unwrap().frequency_hz;
    assert!((f1 * 2.0 * std::f64::consts::PI - 2.724).abs() < 1e-3);
}

/// A single degree of freedom's displacement response 1/|1 − r² + 2jζr|
/// peaks at r = √(1 − 2ζ²) with height 1/(2ζ√(1 − ζ²)): found from a coarse
/// grid to well within a grid step.
#[test]
fn the_peak_finder_refines_between_grid_points() {
    let (fn_hz, zeta) = (4.7, 0.15);
    let grid = Grid::log(0.5, 20.0, 60);
    let f = grid.checked().unwrap();
    let m: Vec<f64> = f
        .iter()
        .map(|&f| {
            let r = f / fn_hz;
            1.0 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt()
        })
        .collect();
    let p = peak(f, &m).unwrap();
    let (fp, mp) = (
        fn_hz * (1.0 - 2.0 * zeta * zeta).sqrt(),
        1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt()),
    );
    let step = (20.0f64 / 0.5).ln() / 59.0;
    assert!(
        (p.frequency_hz / fp).ln().abs() < 0.1 * step,
        "{} against {fp}",
        p.frequency_hz
    );
    assert!(
        (p.magnitude / mp - 1.0).abs() < 0.01,
        "{} against {mp}",
        p.magnitude
    );
    assert!((p.grid_magnitude / mp - 1.0).abs() > (p.magnitude / mp - 1.0).abs());
    // A curve largest at an end has no peak.
    assert!(peak(f, f).is_none());
    assert!(peak(&f[..2], &m[..2]).is_none());
}
