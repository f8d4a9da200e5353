//! Outputs written as differences that involve inputs (`zs - zf`,
//! `kt*(zr - zw)`), in the frequency and the time domain, against
//! identities that do not use them: a cushion's deflection is the seat's
//! transmissibility less one, and a quarter-car's dynamic tyre load (no tyre
//! damping) is the force the road input puts into the model.

use bodyvib_core::frf::{Excitation, frequency_response};
use bodyvib_core::presets;
use bodyvib_core::sim::convert::{InputKind, MotionBlock, ToMotion};
use bodyvib_core::sim::{Options, Simulator};
use faer::c64;

#[test]
fn deflections_in_the_frequency_response() {
    let freqs: Vec<f64> = (0..60).map(|i| 0.3 * 1.08f64.powi(i)).collect();
    let cushion = presets::load("seated7-on-cushion")
        .unwrap()
        .assemble()
        .unwrap();
    let r = frequency_response(&cushion, &Excitation::Input("floor".into()), &freqs).unwrap();
    let get = |r: &bodyvib_core::frf::FrequencyResponse, n: &str| {
        r.outputs
            .iter()
            .find(|o| o.name == n)
            .unwrap()
            .values
            .clone()
    };
    for (d, s) in get(&r, "cushion_deflection")
        .iter()
        .zip(get(&r, "seat_vertical"))
    {
        assert!((d - (s - c64::new(1.0, 0.0))).norm() < 1e-12 * (1.0 + s.norm()));
    }
    let car = presets::load("ride-quarter-car")
        .unwrap()
        .assemble()
        .unwrap();
    let r = frequency_response(&car, &Excitation::Input("road".into()), &freqs).unwrap();
    let (load, tyre) = (get(&r, "tyre_load"), get(&r, "tyre_deflection"));
    for ((l, t), f) in load.iter().zip(&tyre).zip(&r.force) {
        assert!((l - f).norm() < 1e-9 * f.norm(), "{l} against {f}");
        assert!((l + t * 200_000.0).norm() < 1e-9 * l.norm());
    }
}

/// Least-squares amplitude and phase (rad) of `y` against sin(ωk/fs).
fn fit(y: &[f64], from: usize, w: f64) -> c64 {
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, &v) in y.iter().enumerate().skip(from) {
        let (s, c) = (w * k as f64).sin_cos();
        (ss, sc, cc, ys, yc) = (ss + s * s, sc + s * c, cc + c * c, ys + v * s, yc + v * c);
    }
    let det = ss * cc - sc * sc;
    // y = a sin + b cos = Im((a + jb) e^{jωk}).
    c64::new((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det)
}

/// A steady sine of floor displacement: the simulated cushion deflection
/// has the frequency response's amplitude and phase.
#[test]
fn deflections_in_the_time_response() {
    let sys = presets::load("seated7-on-cushion")
        .unwrap()
        .assemble()
        .unwrap();
    let (fs, f, amp) = (1000.0, 3.0, 0.004);
    let w = 2.0 * std::f64::consts::PI * f / fs;
    let n = 40_000;
    let x: Vec<f64> = (0..n).map(|k| amp * (w * k as f64).sin()).collect();
    let mut conv = ToMotion::new(InputKind::Displacement, fs);
    let mut m = MotionBlock::default();
    conv.process(&x, &mut m);
    conv.finish(&mut m);
    let options = Options {
        given_motion: vec![true],
        ..Options::default()
    };
    let mut sim = Simulator::with_options(&sys, fs, &options).unwrap();
    let mut out = Vec::new();
    let drive = m.as_drive();
    sim.process_motion(&[drive], &mut out).unwrap();
    sim.finish(&mut out);
    let p = sim.channels().len();
    let c = sim
        .channels()
        .iter()
        .position(|c| c.name == "cushion_deflection_disp")
        .unwrap();
    let y: Vec<f64> = out.iter().skip(c).step_by(p).copied().collect();
    let got = fit(&y, 20_000, w) / amp;
    let r = frequency_response(&sys, &Excitation::Input("floor".into()), &[f]).unwrap();
    let want = r
        .outputs
        .iter()
        .find(|o| o.name == "cushion_deflection")
        .unwrap()
        .values[0];
    assert!(
        (got.norm() / want.norm() - 1.0).abs() < 1e-3,
        "{got} against {want}"
    );
    assert!(
        (got.arg() - want.arg()).abs() < 0.5f64.to_radians(),
        "{got} against {want}"
    );
}
