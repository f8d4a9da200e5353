//! `evaluate` of one long WAV record in stretches on several threads: the
//! results of one pass, to rounding, whatever `--threads`.

use crate::util::{Dir, bodyvib};
use serde_json::Value;

/// A 32-bit float WAV of z at 200 Hz: two stretches' worth (2 · 2^18
/// samples, 44 min), noise on gravity with one shock.
fn record(dir: &Dir) -> String {
    let path = dir.path().join("seat.wav");
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: 200,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(&path, spec).unwrap();
    let (mut x, mut last) = (0x2545_f491_4f6c_dd1du64, 0.0);
    for k in 0..(2usize << 18) + 777 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let e = (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        last = 0.8 * last + e;
        let shock = if (300_000..300_040).contains(&k) {
            20.0
        } else {
            0.0
        };
        w.write_sample((9.81 + last + shock) as f32).unwrap();
    }
    w.finalize().unwrap();
    path.display().to_string()
}

fn axis(file: &str, threads: &str) -> Value {
    let out = bodyvib(&["evaluate", file, "--threads", threads, "--format", "json"]).json();
    out["axes"][0].clone()
}

#[test]
fn a_long_record_in_stretches_is_the_one_pass_result() {
    let dir = Dir::new();
    let file = record(&dir);
    let (one, two) = (axis(&file, "1"), axis(&file, "2"));
    for key in [
        "a_w",
        "vdv",
        "mtvv",
        "mtvv_exponential",
        "peak",
        "crest_factor",
    ] {
        let (a, b) = (one[key].as_f64().unwrap(), two[key].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-12 * a.abs(), "{key}: {a} against {b}");
    }
    for key in ["mtvv_time_s", "peak_time_s", "samples"] {
        assert_eq!(one[key], two[key], "{key}");
    }
    // The shock at 1500 s is the peak.
    let at = one["peak_time_s"].as_f64().unwrap();
    assert!((1500.0..1500.2).contains(&at), "{at}");
    let bands = |v: &Value| v["spectrum"]["rms"].as_array().unwrap().clone();
    let (a, b) = (bands(&one), bands(&two));
    assert!(!a.is_empty() && a.len() == b.len());
    for (p, q) in a.iter().zip(&b) {
        let (p, q) = (p.as_f64().unwrap(), q.as_f64().unwrap());
        assert!((p - q).abs() <= 1e-12 * p, "band: {p} against {q}");
    }
    bodyvib(&["evaluate", &file, "--threads", "0"]).error_with(&["--threads 0: give 1 to"]);
}
