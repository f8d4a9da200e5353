//! `bodyvib signal`: a seat-test input class's signal written to a file,
//! read back by `bodyvib evaluate` (an independent path: the record
//! readers and the evaluation's unweighted r.m.s.).

use crate::util::{Dir, bodyvib};

/// The CSV has the contract's columns `t` and `z`, one row a sample, and
/// its r.m.s. is the class's exactly; `evaluate` reads it as the z axis.
#[test]
fn a_csv_signal_has_the_class_rms() {
    let dir = Dir::new();
    let path = dir.path().join("em6.csv");
    let p = path.to_str().unwrap();
    bodyvib(&[
        "signal",
        "--class",
        "EM6",
        "--duration",
        "60",
        "--seed",
        "4",
        "--output",
        p,
    ])
    .ok();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,z"));
    let rows: Vec<(f64, f64)> = lines
        .map(|l| {
            let (t, z) = l.split_once(',').unwrap();
            (t.parse().unwrap(), z.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 60_000);
    assert_eq!((rows[0].0, rows[1].0), (0.0, 0.001));
    let rms = (rows.iter().map(|r| r.1 * r.1).sum::<f64>() / 60_000.0).sqrt();
    assert!((rms - 1.65).abs() < 1e-9, "{rms}");
    let j = bodyvib(&["evaluate", p, "--no-spectrum", "--format", "json"]).json();
    let z = &j["axes"][0];
    assert_eq!(z["axis"], "z");
    assert!((z["unweighted_rms"].as_f64().unwrap() - 1.65).abs() < 1e-6);
}

/// A WAV (32-bit float) of the default 180 s at 1 kHz, with its sidecar;
/// another seed gives another signal with the same r.m.s.
#[test]
fn a_wav_signal_and_its_seed() {
    let dir = Dir::new();
    let a = dir.path().join("a.wav");
    let b = dir.path().join("b.wav");
    bodyvib(&["signal", "--class", "em1", "--output", a.to_str().unwrap()]).ok();
    bodyvib(&[
        "signal",
        "--class",
        "EM1",
        "--seed",
        "2",
        "--output",
        b.to_str().unwrap(),
    ])
    .ok();
    assert!(dir.path().join("a.json").exists());
    assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    for path in [&a, &b] {
        let j = bodyvib(&[
            "evaluate",
            path.to_str().unwrap(),
            "--no-spectrum",
            "--format",
            "json",
        ])
        .json();
        assert_eq!(j["axes"][0]["samples"], 180_000);
        let rms = j["axes"][0]["unweighted_rms"].as_f64().unwrap();
        // f32 samples: 1.71 to about 1e-7.
        assert!((rms - 1.71).abs() < 1e-5, "{rms}");
    }
}

#[test]
fn signal_refusals_are_one_line() {
    let dir = Dir::new();
    let out = dir.path().join("x.csv");
    let o = out.to_str().unwrap();
    bodyvib(&["signal", "--class", "EM10", "--output", o])
        .error_with(&["--class EM10: no such class (classes: EM1,", "AG3)"]);
    bodyvib(&["signal", "--class", "EM6", "--fs", "30", "--output", o]).error_with(&[
        "--class EM6: the PSD reaches 17.78 Hz, at or above the Nyquist frequency 15 Hz",
    ]);
    bodyvib(&["signal", "--class", "EM6", "--fs", "-5", "--output", o])
        .error_with(&["--fs -5: the sampling rate must be positive"]);
    bodyvib(&[
        "signal",
        "--class",
        "EM6",
        "--duration",
        "0.0001",
        "--output",
        o,
    ])
    .error_with(&["--duration 0.0001 s at 1000 Hz is not one sample"]);
    bodyvib(&[
        "signal",
        "--class",
        "EM6",
        "--duration",
        "soon",
        "--output",
        o,
    ])
    .error_with(&["--duration: "]);
    assert!(!out.exists());
}
