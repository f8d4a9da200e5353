//! The time-domain simulation against the frequency response (the accuracy
//! contract: a steady sine at f ≤ fs/20 within 0.1 % and 0.5°) and against
//! closed forms.

use bodyvib_core::frf::{Excitation, frequency_response};
use bodyvib_core::presets;
use bodyvib_core::sim::{ChannelChoice, SimError, Simulator};
use bodyvib_core::{Model, System};
use faer::c64;

/// Least-squares amplitude and phase (degrees) of `y` against sin(ωk/fs).
fn fit(y: &[f64], start: usize, omega_per_sample: f64) -> (f64, f64) {
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, &v) in y.iter().enumerate().skip(start) {
        let (s, c) = (omega_per_sample * k as f64).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += v * s;
        yc += v * c;
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    (a.hypot(b), b.atan2(a).to_degrees())
}

fn run_sine(sys: &System, fs: f64, f: f64, amp: f64, secs: f64) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut sim = Simulator::new(sys, fs, ChannelChoice::default()).unwrap();
    let w = 2.0 * std::f64::consts::PI * f;
    sim.start_sine(0, f, amp);
    let n = (secs * fs) as usize;
    let a: Vec<f64> = (0..n).map(|k| amp * (w * k as f64 / fs).sin()).collect();
    let mut out = Vec::new();
    for chunk in a.chunks(4096) {
        sim.process(&[chunk], &mut out).unwrap();
    }
    sim.finish(&mut out);
    let p = sim.channels().len();
    assert_eq!(out.len(), n * p);
    let cols = (0..p)
        .map(|c| out.iter().skip(c).step_by(p).copied().collect())
        .collect();
    (
        sim.channels().iter().map(|c| c.name.clone()).collect(),
        cols,
    )
}

fn phase_diff(a: f64, b: f64) -> f64 {
    let mut d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d -= 360.0;
    }
    d.abs()
}

#[test]
fn steady_sine_matches_the_frequency_response() {
    let sys = presets::load("seated7").unwrap().assemble().unwrap();
    let fs = 1000.0;
    for f in [0.5, 2.0, 5.0, 12.0, 50.0] {
        let (names, cols) = run_sine(&sys, fs, f, 1.3, 60.0);
        let frf = frequency_response(&sys, &Excitation::All, &[f]).unwrap();
        let start = (40.0 * fs) as usize;
        let omega = 2.0 * std::f64::consts::PI * f / fs;
        for (o, resp) in frf.outputs.iter().enumerate() {
            let idx = names
                .iter()
                .position(|n| *n == format!("{}_acc", resp.name))
                .unwrap();
            let (amp, ph) = fit(&cols[idx], start, omega);
            let t = resp.values[0];
            assert!(
                (amp / (1.3 * t.norm()) - 1.0).abs() < 1e-3,
                "{} at {f} Hz: {amp} vs {}",
                resp.name,
                1.3 * t.norm()
            );
            assert!(
                phase_diff(ph, t.arg().to_degrees()) < 0.5,
                "{} at {f} Hz: {ph} vs {}",
                resp.name,
                t.arg().to_degrees()
            );
            let _ = o;
        }
        // The seat force: apparent mass × input acceleration.
        let idx = names.iter().position(|n| n == "seat_force").unwrap();
        let (amp, ph) = fit(&cols[idx], start, omega);
        let m = frf.apparent_mass()[0];
        assert!(
            (amp / (1.3 * m.norm()) - 1.0).abs() < 1e-3,
            "force at {f} Hz: {amp} vs {}",
            1.3 * m.norm()
        );
        assert!(phase_diff(ph, m.arg().to_degrees()) < 0.5);
        // Displacement is −acceleration/ω² in steady state. It is integrated
        // from the accelerations, so it keeps a slow drift from the start of
        // the record, which only matters where the motion is tiny (50 Hz:
        // 0.3 µm): checked up to 12 Hz.
        if f > 12.0 {
            continue;
        }
        let d = names
            .iter()
            .position(|n| n == "head_vertical_disp")
            .unwrap();
        // Fitted after removing the least-squares line (the offset below).
        let seg = &cols[d][start..];
        let nn = seg.len() as f64;
        let (mx, my) = ((nn - 1.0) / 2.0, seg.iter().sum::<f64>() / nn);
        let sxy: f64 = seg
            .iter()
            .enumerate()
            .map(|(i, y)| (i as f64 - mx) * (y - my))
            .sum();
        let sxx: f64 = (0..seg.len()).map(|i| (i as f64 - mx).powi(2)).sum();
        let detrended: Vec<f64> = cols[d]
            .iter()
            .enumerate()
            .map(|(k, y)| y - my - sxy / sxx * (k as f64 - start as f64 - mx))
            .collect();
        let (da, _) = fit(&detrended, start, omega);
        let t = frf.outputs[0].values[0];
        let w = 2.0 * std::f64::consts::PI * f;
        assert!(
            (da / (1.3 * t.norm() / (w * w)) - 1.0).abs() < 2e-3,
            "disp at {f} Hz"
        );
        // The velocity keeps no offset worth the name (10⁻⁴ of its amplitude;
        // what remains integrates to a slow creep of the displacement).
        let v = names.iter().position(|n| n == "head_vertical_vel").unwrap();
        let (va, _) = fit(&cols[v], start, omega);
        let tail = &cols[v][start..];
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        assert!(
            mean.abs() < 1e-4 * va,
            "velocity offset at {f} Hz: {mean} for amplitude {va}"
        );
    }
}

/// Base-excited SDOF, closed form: T = (k + jωc)/(k − ω²m + jωc).
#[test]
fn single_degree_of_freedom_and_constant_acceleration_offset() {
    let text = "format = \"bodyvib-model/1\"\ncoordinates = [{ name = \"z\" }]\ninputs = [{ name = \"seat\", symbol = \"u\" }]\n\
        inertias = [{ value = 60, motion = \"z\" }]\nelements = [{ stiffness = 59000, damping = 1400, stretch = \"z - u\" }]\n\
        outputs = [{ name = \"body\", motion = \"z\" }]\n";
    let sys = Model::from_toml(text, "sdof").unwrap().assemble().unwrap();
    let fs = 500.0;
    let f = 4.0;
    let (names, cols) = run_sine(&sys, fs, f, 2.0, 20.0);
    let w = 2.0 * std::f64::consts::PI * f;
    let t = c64::new(59000.0, w * 1400.0) / c64::new(59000.0 - w * w * 60.0, w * 1400.0);
    let idx = names.iter().position(|n| n == "body_acc").unwrap();
    let (amp, ph) = fit(&cols[idx], 10 * 500, w / fs);
    assert!((amp / (2.0 * t.norm()) - 1.0).abs() < 1e-3);
    assert!(phase_diff(ph, t.arg().to_degrees()) < 0.5);
    // A constant acceleration offset (a tilted accelerometer) does not make
    // the body's acceleration or the force drift: they settle to the offset
    // and to m·offset.
    let mut sim = Simulator::new(&sys, fs, ChannelChoice::default()).unwrap();
    let a = vec![0.5; 20 * 500];
    let mut out = Vec::new();
    sim.process(&[&a], &mut out).unwrap();
    sim.finish(&mut out);
    let p = sim.channels().len();
    let last = &out[out.len() - p..];
    assert!(sim.drift_free());
    assert!((last[2] - 0.5).abs() < 1e-6, "acc {}", last[2]);
    assert!((last[3] - 30.0).abs() < 1e-4, "force {}", last[3]);
}

#[test]
fn refusals() {
    let sys = presets::load("seated7").unwrap().assemble().unwrap();
    // Highest mode 127.9 rad/s = 20.36 Hz: at least 40.7 Hz.
    match Simulator::new(&sys, 30.0, ChannelChoice::default()) {
        Err(SimError::TooCoarse { mode_hz, .. }) => {
            assert!((mode_hz - 127.924 / (2.0 * std::f64::consts::PI)).abs() < 1e-3)
        }
        other => panic!("{other:?}"),
    }
    assert!(Simulator::new(&sys, 41.0, ChannelChoice::default()).is_ok());
    assert!(matches!(
        Simulator::new(&sys, f64::NAN, ChannelChoice::default()),
        Err(SimError::BadSampleRate(_))
    ));
    let err = Simulator::new(&sys, 30.0, ChannelChoice::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with(
            "sampling rate 30 Hz is too low for this model: its highest mode is at 20.3597 Hz"
        ),
        "{err}"
    );
    let none = Model::from_toml(
        "format = \"bodyvib-model/1\"\ncoordinates = [{ name = \"z\" }]\ninertias = [{ value = 1, motion = \"z\" }]\n\
         elements = [{ stiffness = 1, stretch = \"z\" }]\n",
        "x",
    )
    .unwrap()
    .assemble()
    .unwrap();
    assert_eq!(
        Simulator::new(&none, 100.0, ChannelChoice::default()).unwrap_err(),
        SimError::NoInputs
    );
}

#[test]
fn coordinates_on_request() {
    let sys = presets::load("boileau-rakheja-1998")
        .unwrap()
        .assemble()
        .unwrap();
    let sim = Simulator::new(&sys, 500.0, ChannelChoice { coordinates: true }).unwrap();
    let names: Vec<&str> = sim.channels().iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names.len(), 3 * 3 + 4 * 3 + 1);
    assert_eq!(names[0], "head_vertical_disp");
    assert!(names.contains(&"z4_acc") && names[9] == "seat_force");
    assert_eq!(sim.channels()[2].unit, "m/s^2");
}

/// The modal (block-diagonal) state update is a change of basis: it must give
/// the dense update's output, on every preset that can be simulated, for a
/// broadband input with a start-up transient.
#[test]
fn modal_form_matches_the_dense_update() {
    let fs = 1000.0;
    let input: Vec<f64> = (0..5000)
        .map(|k| {
            let t = k as f64 / fs;
            (2.0 * std::f64::consts::PI * 1.3 * t).sin()
                + 0.5 * (2.0 * std::f64::consts::PI * 7.7 * t).cos()
                + 0.2 * ((k * 7919 % 1000) as f64 / 500.0 - 1.0)
        })
        .collect();
    let mut modal_seen = 0;
    for p in presets::PRESETS {
        let sys = presets::load(p.name).unwrap().assemble().unwrap();
        let Ok(mut fast) = Simulator::new(&sys, fs, ChannelChoice { coordinates: true }) else {
            continue;
        };
        let mut slow = Simulator::new_dense(&sys, fs, ChannelChoice { coordinates: true }).unwrap();
        assert!(!slow.is_modal());
        modal_seen += usize::from(fast.is_modal());
        let zero = vec![0.0; input.len()];
        let mut inputs: Vec<&[f64]> = vec![&zero; sys.m()];
        inputs[0] = &input;
        let (mut a, mut b) = (Vec::new(), Vec::new());
        fast.process(&inputs, &mut a).unwrap();
        fast.finish(&mut a);
        slow.process(&inputs, &mut b).unwrap();
        slow.finish(&mut b);
        assert_eq!(a.len(), b.len());
        let p_ch = fast.channels().len();
        let peak = |c: usize| {
            b.iter()
                .skip(c)
                .step_by(p_ch)
                .fold(0.0f64, |s, x| s.max(x.abs()))
        };
        for c in 0..p_ch {
            // Round-off is relative to the largest channel of the same unit
            // (a decoupled coordinate's exact response is zero).
            let unit = &fast.channels()[c].unit;
            let scale = (0..p_ch)
                .filter(|&k| &fast.channels()[k].unit == unit)
                .map(peak)
                .fold(0.0f64, f64::max);
            let err = a
                .iter()
                .zip(&b)
                .skip(c)
                .step_by(p_ch)
                .fold(0.0f64, |s, (x, y)| s.max((x - y).abs()));
            assert!(
                err <= 1e-9 * scale,
                "{} channel {}: {err} of {scale}",
                p.name,
                fast.channels()[c].name
            );
        }
    }
    assert!(modal_seen >= 3, "only {modal_seen} presets in modal form");
    let cushion = presets::load("seated7-on-cushion")
        .unwrap()
        .assemble()
        .unwrap();
    let sim = Simulator::new(&cushion, fs, ChannelChoice::default()).unwrap();
    assert!(sim.is_modal());
}

/// The response does not depend on how the record is cut into blocks (the
/// equaliser's history and the chunked state recursion carry over), and with
/// two inputs the modal update still equals the dense one and superposes.
/// (Damping proportional to stiffness keeps two independently moving
/// supports drift-free: the quasi-static motion then strains no damper.)
#[test]
fn blocks_and_two_inputs() {
    let text = "format = \"bodyvib-model/1\"\n\
        coordinates = [{ name = \"z\" }, { name = \"y\" }, { name = \"w\" }]\n\
        inputs = [{ name = \"seat\", symbol = \"u\" }, { name = \"feet\", symbol = \"v\" }]\n\
        inertias = [{ value = 40, motion = \"z\" }, { value = 12, motion = \"y\" }, { value = 5, motion = \"w\" }]\n\
        elements = [{ stiffness = 50000, damping = 500, stretch = \"z - u\" },\n\
          { stiffness = 20000, damping = 200, stretch = \"y - z\" },\n\
          { stiffness = 30000, damping = 300, stretch = \"w - v\" },\n\
          { stiffness = 8000, damping = 80, stretch = \"w - y\" }]\n\
        outputs = [{ name = \"top\", motion = \"y\" }, { name = \"foot\", motion = \"w\" }]\n";
    let sys = Model::from_toml(text, "two").unwrap().assemble().unwrap();
    let fs = 800.0;
    let n = 3000;
    let sig = |f: f64, k: usize| (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin();
    let u: Vec<f64> = (0..n).map(|k| sig(3.1, k) + 0.3 * sig(17.0, k)).collect();
    let v: Vec<f64> = (0..n)
        .map(|k| 0.7 * sig(5.3, k) - 0.2 * sig(41.0, k))
        .collect();
    let zero = vec![0.0; n];
    let run = |sim: &mut Simulator, a: &[f64], b: &[f64], cuts: &[usize]| {
        let mut out = Vec::new();
        let mut k = 0;
        for &c in cuts.iter().cycle() {
            let e = (k + c).min(n);
            sim.process(&[&a[k..e], &b[k..e]], &mut out).unwrap();
            k = e;
            if k == n {
                break;
            }
        }
        sim.finish(&mut out);
        out
    };
    let fresh = || Simulator::new(&sys, fs, ChannelChoice { coordinates: true }).unwrap();
    let mut one = fresh();
    assert!(one.drift_free(), "not drift-free");
    assert!(one.is_modal());
    let whole = run(&mut one, &u, &v, &[n]);
    let p = one.channels().len();
    assert_eq!(whole.len(), n * p);
    let peak = whole.iter().fold(0.0f64, |s, x| s.max(x.abs()));
    for cuts in [&[1usize][..], &[2, 1, 127, 128, 129, 5], &[1000, 1]] {
        let cut = run(&mut fresh(), &u, &v, cuts);
        assert_eq!(cut.len(), whole.len());
        let err = cut
            .iter()
            .zip(&whole)
            .fold(0.0f64, |s, (a, b)| s.max((a - b).abs()));
        assert!(err <= 1e-12 * peak, "cuts {cuts:?}: {err:e}");
    }
    let mut dense = Simulator::new_dense(&sys, fs, ChannelChoice { coordinates: true }).unwrap();
    let slow = run(&mut dense, &u, &v, &[333]);
    let sum: Vec<f64> = run(&mut fresh(), &u, &zero, &[n])
        .iter()
        .zip(run(&mut fresh(), &zero, &v, &[n]))
        .map(|(a, b)| a + b)
        .collect();
    for (other, what) in [(&slow, "dense"), (&sum, "superposed")] {
        let err = other
            .iter()
            .zip(&whole)
            .fold(0.0f64, |s, (a, b)| s.max((a - b).abs()));
        assert!(err <= 1e-8 * peak, "{what}: {err:e} of {peak:e}");
    }
}
