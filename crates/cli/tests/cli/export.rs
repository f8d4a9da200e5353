//! `evaluate --export-weighted FILE`: the frequency-weighted acceleration of
//! each axis as a time series, whose r.m.s. is the reported a_w (ISO 2631-1
//! Eq. 1 applied to the exported signal), in CSV, WAV and NPY.

use crate::util::{Dir, bodyvib};

/// A two-axis record: a 4 Hz sine on z and a 2 Hz sine on x.
fn record(dir: &Dir) -> std::path::PathBuf {
    let mut text = String::from("t,ax,az\n");
    for k in 0..30_000 {
        let t = k as f64 / 500.0;
        let (x, z) = (
            0.4 * (2.0 * std::f64::consts::PI * 2.0 * t).sin(),
            (2.0 * std::f64::consts::PI * 4.0 * t).sin(),
        );
        text.push_str(&format!("{t},{x},{z}\n"));
    }
    dir.write("rec.csv", &text)
}

#[test]
fn exported_weighted_signals_have_the_reported_a_w() {
    let dir = Dir::new();
    let rec = record(&dir);
    let out = dir.path().join("w.csv");
    let args = |out: &std::path::Path| {
        vec![
            "evaluate".to_string(),
            rec.display().to_string(),
            "--columns".into(),
            "x=ax,z=az".into(),
            "--format".into(),
            "json".into(),
            "--export-weighted".into(),
            out.display().to_string(),
        ]
    };
    let json = bodyvib(&args(&out)).json();
    let aw = |axis: usize| json["records"][0]["axes"][axis]["a_w"].as_f64().unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,ax_Wd,az_Wk"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 30_000);
    for (c, axis) in [(1, 0), (2, 1)] {
        let rms = (rows.iter().map(|r| r[c] * r[c]).sum::<f64>() / rows.len() as f64).sqrt();
        assert!(
            (rms / aw(axis) - 1.0).abs() < 1e-9,
            "column {c}: {rms} against {}",
            aw(axis)
        );
    }
    // The same samples as float32 in WAV, with the sidecar.
    let wav = dir.path().join("w.wav");
    bodyvib(&args(&wav)).json();
    let mut reader = hound::WavReader::open(&wav).unwrap();
    assert_eq!(
        (reader.spec().channels, reader.spec().sample_rate),
        (2, 500)
    );
    let samples: Vec<f32> = reader.samples::<f32>().map(Result::unwrap).collect();
    for (k, row) in rows.iter().enumerate().step_by(101) {
        for c in 0..2 {
            let (got, want) = (samples[2 * k + c] as f64, row[c + 1]);
            assert!((got - want).abs() <= 1e-7 * want.abs() + 1e-30);
        }
    }
    let meta = std::fs::read_to_string(dir.path().join("w.json")).unwrap();
    assert!(
        meta.contains("\"name\": \"az_Wk\", \"unit\": \"m/s^2\""),
        "{meta}"
    );
}

#[test]
fn export_refusals() {
    let dir = Dir::new();
    let rec = record(&dir);
    let r = rec.to_str().unwrap();
    let out = dir.path().join("w.npy");
    let o = out.to_str().unwrap();
    bodyvib(&["evaluate", r, r, "--export-weighted", o])
        .error_with(&["--export-weighted: one record at a time (2 given)"]);
    let missing = dir.path().join("no/such/dir/w.npy");
    let m = missing.to_str().unwrap();
    bodyvib(&[
        "evaluate",
        r,
        "--columns",
        "x=ax,z=az",
        "--export-weighted",
        m,
    ])
    .error_with(&["w.npy: cannot write"]);
    assert!(!out.exists());
}
