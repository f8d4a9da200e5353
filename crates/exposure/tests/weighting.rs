//! The weightings against ISO 8041-1:2017 Annex B, and the digital filters
//! against the analog responses.

use bodyvib_exposure::{ExposureError, Weighting};

/// |W| at exact third-octave centres 10^(n/10) Hz. Wk and Wd values are
/// quoted in the issue from ISO 8041-1 Annex B; the others from the Annex B
/// table as transcribed in phonometry's reference data
/// (`tests/reference_data/vibration.py`, cross-checked there against the
/// printed dB column).
const ANNEX_B: &[(Weighting, i32, f64)] = &[
    (Weighting::Wk, 0, 0.4825),
    (Weighting::Wk, 6, 0.9648),
    (Weighting::Wk, 8, 1.054),
    (Weighting::Wk, 10, 0.9884),
    (Weighting::Wk, 20, 0.08873),
    (Weighting::Wd, 0, 1.011),
    (Weighting::Wd, 6, 0.5143),
    (Weighting::Wd, 10, 0.2017),
    (Weighting::Wb, 0, 0.3853),
    (Weighting::Wb, 6, 0.885),
    (Weighting::Wb, 10, 0.9745),
    (Weighting::Wc, 0, 0.991),
    (Weighting::Wc, 6, 1.024),
    (Weighting::Wc, 10, 0.7762),
    (Weighting::We, 0, 0.8798),
    (Weighting::We, 6, 0.2543),
    (Weighting::We, 10, 0.1002),
    (Weighting::Wj, 0, 0.4844),
    (Weighting::Wj, 6, 0.6251),
    (Weighting::Wj, 10, 1.03),
    (Weighting::Wm, 0, 0.8329),
    (Weighting::Wm, 6, 0.8184),
    (Weighting::Wm, 10, 0.4941),
    (Weighting::Wh, 0, 0.02514),
    (Weighting::Wh, 6, 0.3754),
    (Weighting::Wh, 10, 0.9514),
    (Weighting::Wf, 0, 0.02352),
    (Weighting::Wf, -10, 0.6951),
    (Weighting::Wf, -8, 1.004),
];

#[test]
fn analog_responses_match_iso_8041_annex_b() {
    for &(w, n, expected) in ANNEX_B {
        let f = 10f64.powf(n as f64 / 10.0);
        let got = w.response(f).norm();
        // Four significant digits as printed: a unit in the last place (the
        // corner frequencies themselves are printed to four digits).
        let digits = expected.abs().log10().floor() as i32 - 3;
        let tol = 10f64.powi(digits);
        assert!(
            (got - expected).abs() <= tol,
            "{w} at {f:.4} Hz: {got:.5} vs {expected}"
        );
    }
    let phase = Weighting::Wk.response(1.0).arg().to_degrees();
    assert!((phase - 40.06).abs() < 0.005, "Wk phase at 1 Hz: {phase}");
}

fn rel_err(w: Weighting, fs: f64, f: f64) -> (f64, f64) {
    let d = w.digital(fs).unwrap().response(f);
    let a = w.response(f);
    let mag = (d.norm() / a.norm() - 1.0).abs();
    let mut ph = (d.arg() - a.arg()).to_degrees().abs();
    if ph > 180.0 {
        ph = 360.0 - ph;
    }
    (mag, ph)
}

/// Log-spaced frequencies from the band's lower limit (f1) to f2.
fn band(w: Weighting) -> Vec<f64> {
    let p = w.parameters();
    (0..=60)
        .map(|i| p.f1 * (p.f2 / p.f1).powf(i as f64 / 60.0))
        .collect()
}

#[test]
fn digital_within_1_percent_and_1_degree_from_ten_times_f2() {
    for w in Weighting::ALL {
        let f2 = w.parameters().f2;
        for fs in [10.0 * f2, 12.8 * f2, 50.0 * f2, 1000.0 * f2] {
            for f in band(w) {
                let (mag, ph) = rel_err(w, fs, f);
                assert!(
                    mag < 0.01 && ph < 1.0,
                    "{w} fs {fs}: {f} Hz: {mag:.2e}, {ph:.2e}°"
                );
            }
        }
    }
}

#[test]
fn digital_errors_at_lower_rates_stay_bounded() {
    // The documented error table (docs/exposure.md): worst over f1..f2.
    for (ratio, mag_max, ph_max) in [
        (5.0, 0.008, 0.4),
        (4.0, 0.028, 1.1),
        (3.0, 0.14, 4.3),
        (2.5, 0.36, 10.5),
    ] {
        for w in Weighting::ALL {
            let fs = ratio * w.parameters().f2;
            let worst = band(w)
                .into_iter()
                .map(|f| rel_err(w, fs, f))
                .fold((0.0f64, 0.0f64), |(a, b), (m, p)| (a.max(m), b.max(p)));
            assert!(
                worst.0 < mag_max && worst.1 < ph_max,
                "{w} at fs = {ratio}·f2: {worst:?}"
            );
        }
    }
}

#[test]
fn rates_too_low_are_refused() {
    let err = Weighting::Wk.digital(150.0).unwrap_err();
    assert_eq!(
        err.to_string(),
        "sampling rate 150 Hz is too low for Wk: it needs at least 200 Hz (twice its band-limiting corner), and 1000 Hz for 1 % accuracy"
    );
    assert!(matches!(
        Weighting::Wk.digital(0.0),
        Err(ExposureError::BadSampleRate(_))
    ));
    assert!(matches!(
        Weighting::Wk.digital(f64::NAN),
        Err(ExposureError::BadSampleRate(_))
    ));
    assert!(Weighting::Wf.digital(2.0).is_ok());
    assert!(Weighting::Wh.digital(2000.0).is_err());
}

/// A sampled sine through the streaming filter: the steady-state amplitude
/// and phase (by least squares against sin and cos) match the analog response.
#[test]
fn sine_in_steady_state_out() {
    for (w, fs, freqs) in [
        (
            Weighting::Wk,
            1000.0,
            vec![0.5, 1.0, 4.0, 12.5, 40.0, 80.0, 100.0],
        ),
        (Weighting::Wd, 2000.0, vec![0.5, 2.0, 20.0]),
        (Weighting::Wf, 50.0, vec![0.1, 0.2, 0.5]),
        (Weighting::Wh, 20000.0, vec![8.0, 100.0, 1000.0]),
    ] {
        for f in freqs {
            let mut filt = w.digital(fs).unwrap();
            // Long enough for the slowest transient (f1) to die out.
            let settle = (40.0 / w.parameters().f1 * fs) as usize;
            let cycles = (fs / f).round() as usize * 20;
            let n = settle + cycles;
            let omega = 2.0 * std::f64::consts::PI * f / fs;
            let x: Vec<f64> = (0..n).map(|i| (omega * i as f64).sin()).collect();
            let mut y = Vec::new();
            filt.process(&x, &mut y);
            filt.finish(&mut y);
            assert_eq!(y.len(), n);
            let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for (i, &v) in y.iter().enumerate().take(n - 2).skip(settle) {
                let (s, c) = (omega * i as f64).sin_cos();
                ss += s * s;
                sc += s * c;
                cc += c * c;
                ys += v * s;
                yc += v * c;
            }
            let det = ss * cc - sc * sc;
            let a = (ys * cc - yc * sc) / det; // y ≈ a sin + b cos
            let b = (yc * ss - ys * sc) / det;
            let amp = a.hypot(b);
            let phase = b.atan2(a).to_degrees();
            let exact = w.response(f);
            assert!(
                (amp / exact.norm() - 1.0).abs() < 0.01,
                "{w} {f} Hz: {amp} vs {}",
                exact.norm()
            );
            let mut dp = (phase - exact.arg().to_degrees()).abs();
            if dp > 180.0 {
                dp = 360.0 - dp;
            }
            assert!(
                dp < 1.0,
                "{w} {f} Hz: phase {phase} vs {}",
                exact.arg().to_degrees()
            );
        }
    }
}

#[test]
fn streaming_in_pieces_equals_one_block() {
    let fs = 500.0;
    let x: Vec<f64> = (0..5000)
        .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
        .collect();
    let mut whole = Vec::new();
    let mut f = Weighting::Wk.digital(fs).unwrap();
    f.process(&x, &mut whole);
    f.finish(&mut whole);
    let mut parts = Vec::new();
    let mut g = Weighting::Wk.digital(fs).unwrap();
    for chunk in x.chunks(333) {
        g.process(chunk, &mut parts);
    }
    g.finish(&mut parts);
    // To rounding: the cascade runs sixteen samples at a time where a piece has them.
    assert_eq!(whole.len(), parts.len());
    let scale = whole.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in whole.iter().zip(&parts) {
        assert!((a - b).abs() <= 1e-10 * scale, "{a} vs {b}");
    }
    // One sample and none at all.
    let mut one = Vec::new();
    g.process(&[1.0], &mut one);
    g.finish(&mut one);
    assert_eq!(one.len(), 1);
    let mut none = Vec::new();
    g.finish(&mut none);
    assert!(none.is_empty());
}

/// A one-sample record: the equaliser is centred on that sample (held
/// beyond the end), as for longer records.
#[test]
fn one_sample_record() {
    let fs = 1000.0;
    let mut f = Weighting::Wk.digital(fs).unwrap();
    let mut one = Vec::new();
    f.process(&[1.0], &mut one);
    f.finish(&mut one);
    // The same first output as a record that holds 1.0 for two more samples.
    let mut g = Weighting::Wk.digital(fs).unwrap();
    let mut three = Vec::new();
    g.process(&[1.0, 1.0, 1.0], &mut three);
    g.finish(&mut three);
    assert_eq!(one.len(), 1);
    assert!(
        (one[0] - three[0]).abs() < 1e-15 && one[0] > 0.0,
        "{} vs {}",
        one[0],
        three[0]
    );
}
