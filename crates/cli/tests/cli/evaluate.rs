//! `bodyvib evaluate`: whole-body vibration exposure of measured records.
//!
//! The records are written here (CSV text, WAV through hound or by hand) and
//! the expected values are computed independently: the analog weighting
//! |W(j2πf)| from the ISO 8041-1 formula and parameters, the relations of a
//! sine (r.m.s. A/√2, VDV⁴ = 3/8 A⁴ T), and the directive's formulas applied
//! to the per-axis values the command prints.

use std::f64::consts::{PI, SQRT_2};
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::util::{Dir, Run, bodyvib};

// ------------------------------------------------------------------ helpers

const FS: f64 = 1000.0;

/// `A sin(2π f t)` sampled at `fs` for `seconds`.
fn sine(fs: f64, seconds: f64, amplitude: f64, f: f64) -> Vec<f64> {
    let n = (seconds * fs).round() as usize;
    (0..n)
        .map(|i| amplitude * (2.0 * PI * f * i as f64 / fs).sin())
        .collect()
}

/// A CSV of one column headed `name` (no time column).
fn csv_one(dir: &Dir, file: &str, name: &str, samples: &[f64]) -> PathBuf {
    let mut text = String::with_capacity(samples.len() * 24);
    text.push_str(name);
    text.push('\n');
    for v in samples {
        text.push_str(&format!("{v}\n"));
    }
    dir.write(file, &text)
}

/// A CSV with a time column `t` (i / fs) and the given columns.
fn csv_with_time(dir: &Dir, file: &str, fs: f64, columns: &[(&str, &[f64])]) -> PathBuf {
    let n = columns[0].1.len();
    assert!(columns.iter().all(|(_, c)| c.len() == n));
    let mut text = String::with_capacity(n * 24 * (columns.len() + 1));
    text.push('t');
    for (name, _) in columns {
        text.push(',');
        text.push_str(name);
    }
    text.push('\n');
    for i in 0..n {
        text.push_str(&format!("{}", i as f64 / fs));
        for (_, c) in columns {
            text.push_str(&format!(",{}", c[i]));
        }
        text.push('\n');
    }
    dir.write(file, &text)
}

/// Lines of a small valid `t,z` record (header first): `lines[k]` is line
/// k + 1 of the file, so a test that edits `lines[k]` expects `line {k+1}`.
fn tz_lines(n: usize) -> Vec<String> {
    let mut lines = vec!["t,z".to_string()];
    for i in 0..n {
        let t = i as f64 / FS;
        lines.push(format!("{t},{}", 0.5 * (2.0 * PI * 4.0 * t).sin()));
    }
    lines
}

fn join(lines: &[String]) -> String {
    let mut s = lines.join("\n");
    s.push('\n');
    s
}

/// A mono or multi-channel integer PCM WAV: samples (per channel) scaled so
/// that `full_scale` m/s² is digital full scale.
fn wav_int(dir: &Dir, file: &str, bits: u16, channels: &[&[f64]], full_scale: f64) -> PathBuf {
    let path = dir.path().join(file);
    let spec = hound::WavSpec {
        channels: channels.len() as u16,
        sample_rate: FS as u32,
        bits_per_sample: bits,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(&path, spec).expect("cannot create a WAV file");
    let max = f64::from(1u32 << (bits - 1));
    for i in 0..channels[0].len() {
        for c in channels {
            let q = (c[i] / full_scale * max).round().clamp(-max, max - 1.0) as i32;
            match bits {
                8 => w.write_sample(q as i8).unwrap(),
                16 => w.write_sample(q as i16).unwrap(),
                _ => w.write_sample(q).unwrap(),
            }
        }
    }
    w.finalize().unwrap();
    path
}

/// A 32-bit float WAV holding the samples in m/s².
fn wav_f32(dir: &Dir, file: &str, channels: &[&[f64]]) -> PathBuf {
    let path = dir.path().join(file);
    let spec = hound::WavSpec {
        channels: channels.len() as u16,
        sample_rate: FS as u32,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(&path, spec).expect("cannot create a WAV file");
    for i in 0..channels[0].len() {
        for c in channels {
            w.write_sample(c[i] as f32).unwrap();
        }
    }
    w.finalize().unwrap();
    path
}

/// A mono 64-bit IEEE float WAV, written by hand (hound cannot write one).
fn wav_f64(dir: &Dir, file: &str, samples: &[f64]) -> PathBuf {
    let data_len = (samples.len() * 8) as u32;
    let mut b = Vec::new();
    b.extend_from_slice(b"RIFF");
    b.extend_from_slice(&(36 + data_len).to_le_bytes());
    b.extend_from_slice(b"WAVE");
    b.extend_from_slice(b"fmt ");
    b.extend_from_slice(&16u32.to_le_bytes());
    b.extend_from_slice(&3u16.to_le_bytes()); // WAVE_FORMAT_IEEE_FLOAT
    b.extend_from_slice(&1u16.to_le_bytes()); // channels
    b.extend_from_slice(&(FS as u32).to_le_bytes());
    b.extend_from_slice(&(FS as u32 * 8).to_le_bytes()); // bytes per second
    b.extend_from_slice(&8u16.to_le_bytes()); // block align
    b.extend_from_slice(&64u16.to_le_bytes()); // bits per sample
    b.extend_from_slice(b"data");
    b.extend_from_slice(&data_len.to_le_bytes());
    for v in samples {
        b.extend_from_slice(&v.to_le_bytes());
    }
    let path = dir.path().join(file);
    std::fs::write(&path, b).unwrap();
    path
}

fn s(p: &Path) -> String {
    p.to_str().expect("temporary paths are UTF-8").to_string()
}

/// `bodyvib evaluate ARGS…`.
fn evaluate(args: &[&str]) -> Run {
    let mut all = vec!["evaluate"];
    all.extend_from_slice(args);
    bodyvib(&all)
}

/// `bodyvib evaluate ARGS… --format json`, parsed.
#[track_caller]
fn evaluate_json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.extend_from_slice(&["--format", "json"]);
    evaluate(&all).json()
}

#[track_caller]
fn f(v: &Value, key: &str) -> f64 {
    v.get(key)
        .unwrap_or_else(|| panic!("no key `{key}` in {v}"))
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number: {}", v[key]))
}

#[track_caller]
fn close(what: &str, actual: f64, expected: f64, rel: f64) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs(),
        "{what}: {actual} where {expected} was expected (relative error {:.3e}, tolerance {rel:.1e})",
        (actual - expected) / expected
    );
}

#[track_caller]
fn assert_starts(message: &str, prefix: &str) {
    assert!(
        message.starts_with(prefix),
        "the message does not start with {prefix:?}:\n{message}"
    );
}

/// A tiny complex type for the analog weighting (no dev-dependency for it).
#[derive(Clone, Copy)]
struct C(f64, f64);

impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn scale(self, k: f64) -> C {
        C(self.0 * k, self.1 * k)
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
}

/// |W(j2πf)| of ISO 8041-1 (Hh·Hl·Ht·Hs, see the weighting module docs);
/// `f5f6` is `None` for a weighting without the upward step.
fn weighting_abs(
    f: f64,
    (f1, f2): (f64, f64),
    (f3, f4, q4): (f64, f64, f64),
    f5f6: Option<(f64, f64, f64, f64)>,
) -> f64 {
    let w = |x: f64| 2.0 * PI * x;
    let s = C(0.0, w(f));
    let one = C(1.0, 0.0);
    let q = 1.0 / SQRT_2;
    // 1 + s/(Q ω) + (s/ω)²
    let quad = |om: f64, qq: f64| {
        one.add(s.scale(1.0 / (qq * om)))
            .add(s.mul(s).scale(1.0 / (om * om)))
    };
    // Hh = 1/(1 + ω1/(Q s) + (ω1/s)²)
    let w1 = C(w(f1), 0.0).div(s);
    let hh = one.div(one.add(w1.scale(1.0 / q)).add(w1.mul(w1)));
    let hl = one.div(quad(w(f2), q));
    let ht = one.add(s.scale(1.0 / w(f3))).div(quad(w(f4), q4));
    let hs = match f5f6 {
        Some((f5, q5, f6, q6)) => quad(w(f5), q5)
            .div(quad(w(f6), q6))
            .scale((f5 / f6).powi(2)),
        None => one,
    };
    hh.mul(hl).mul(ht).mul(hs).abs()
}

/// |Wk(f)|: f1 0.4, f2 100, f3 = f4 12.5 (Q4 0.63), f5 2.37 (Q5 0.91),
/// f6 3.35 (Q6 0.91), K = 1 (ISO 8041-1 Table 2).
fn wk(f: f64) -> f64 {
    weighting_abs(
        f,
        (0.4, 100.0),
        (12.5, 12.5, 0.63),
        Some((2.37, 0.91, 3.35, 0.91)),
    )
}

/// |Wd(f)|: f1 0.4, f2 100, f3 = f4 2 (Q4 0.63), no step.
fn wd(f: f64) -> f64 {
    weighting_abs(f, (0.4, 100.0), (2.0, 2.0, 0.63), None)
}

#[test]
fn the_reference_weighting_matches_iso_8041_annex_values() {
    // ISO 8041-1: |Wk| at the third-octave 3.981 Hz is 0.9648.
    close("|Wk(3.981 Hz)|", wk(3.981), 0.9648, 1e-4);
    assert!((wk(4.0) - 0.965).abs() < 0.01, "{}", wk(4.0));
}

/// Peak |a_w| of `amplitude · sin(2π·4 t)` started abruptly at t = 0 and
/// weighted by the analog Wk: the cascade simulated by the bilinear transform
/// at 200 kHz over the first 2 s (the transient dies out within them).
fn analog_wk_peak_of_started_sine(amplitude: f64, f: f64) -> f64 {
    let fs = 200_000.0;
    let k = 2.0 * fs;
    // Analog biquad (b0 + b1 s + b2 s²)/(a0 + a1 s + a2 s²) → digital.
    let bil = |b: [f64; 3], a: [f64; 3]| {
        let nb = [
            b[0] + b[1] * k + b[2] * k * k,
            2.0 * b[0] - 2.0 * b[2] * k * k,
            b[0] - b[1] * k + b[2] * k * k,
        ];
        let na = [
            a[0] + a[1] * k + a[2] * k * k,
            2.0 * a[0] - 2.0 * a[2] * k * k,
            a[0] - a[1] * k + a[2] * k * k,
        ];
        (nb.map(|x| x / na[0]), na.map(|x| x / na[0]))
    };
    let w = |x: f64| 2.0 * PI * x;
    let q = 1.0 / SQRT_2;
    let (w1, w2, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(2.37), w(3.35));
    let g = (w5 / w6).powi(2);
    let sections = [
        bil([0.0, 0.0, 1.0], [w1 * w1, w1 / q, 1.0]),
        bil([1.0, 0.0, 0.0], [1.0, 1.0 / (q * w2), 1.0 / (w2 * w2)]),
        bil(
            [1.0, 1.0 / w4, 0.0],
            [1.0, 1.0 / (0.63 * w4), 1.0 / (w4 * w4)],
        ),
        bil(
            [g, g / (0.91 * w5), g / (w5 * w5)],
            [1.0, 1.0 / (0.91 * w6), 1.0 / (w6 * w6)],
        ),
    ];
    let mut state = [[0.0f64; 4]; 4];
    let mut peak = 0.0f64;
    for i in 0..(2.0 * fs) as usize {
        let mut x = amplitude * (2.0 * PI * f * i as f64 / fs).sin();
        for (st, (b, a)) in state.iter_mut().zip(&sections) {
            let y = b[0] * x + b[1] * st[0] + b[2] * st[1] - a[1] * st[2] - a[2] * st[3];
            st[1] = st[0];
            st[0] = x;
            st[3] = st[2];
            st[2] = y;
            x = y;
        }
        peak = peak.max(x.abs());
    }
    peak
}

// ------------------------------------------------------------------- errors

/// Writes `lines` as `rec.csv` and evaluates it with `extra` arguments.
fn run_lines(lines: &[String], extra: &[&str]) -> (Dir, PathBuf, Run) {
    let dir = Dir::new();
    let path = dir.write("rec.csv", &join(lines));
    let mut args = vec![s(&path)];
    args.extend(extra.iter().map(|a| a.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = evaluate(&args);
    (dir, path, run)
}

#[test]
fn non_numeric_cell_names_the_line_and_the_column() {
    let mut lines = tz_lines(200);
    lines[11] = "0.011,abc".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["`abc`", "column `z`"]);
    assert_starts(m, &format!("{}: line 12: ", path.display()));
}

#[test]
fn non_numeric_time_cell_names_the_time_column() {
    let mut lines = tz_lines(200);
    lines[11] = format!("abc,{}", 0.1);
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["`abc`"]);
    assert_starts(m, &format!("{}: line 12: ", path.display()));
    assert!(
        m.contains("column `t`"),
        "the time column is not named:\n{m}"
    );
}

#[test]
fn empty_cell_is_not_a_number() {
    let mut lines = tz_lines(200);
    lines[30] = "0.03,".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["column `z`"]);
    assert_starts(m, &format!("{}: line 31: ", path.display()));
}

#[test]
fn nan_and_inf_samples_are_refused_with_their_line() {
    for (cell, shown) in [("nan", "NaN"), ("inf", "inf"), ("-inf", "inf")] {
        let mut lines = tz_lines(200);
        lines[50] = format!("0.05,{cell}");
        let (_d, path, run) = run_lines(&lines, &[]);
        let m = run.error_with(&[shown, "column `z`", "finite"]);
        assert_starts(m, &format!("{}: line 51: ", path.display()));
    }
    // Also in the first rows, read ahead to learn the rate.
    let mut lines = tz_lines(200);
    lines[1] = "0,nan".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    assert_starts(
        run.error_with(&["NaN", "column `z`"]),
        &format!("{}: line 2: ", path.display()),
    );
    // And without a time column.
    let mut lines: Vec<String> = tz_lines(200)
        .iter()
        .map(|l| l.split(',').nth(1).unwrap().to_string())
        .collect();
    lines[40] = "inf".into();
    let (_d, path, run) = run_lines(&lines, &["--fs", "1000"]);
    assert_starts(
        run.error_with(&["inf", "column `z`"]),
        &format!("{}: line 41: ", path.display()),
    );
}

#[test]
fn non_finite_time_is_refused() {
    let mut lines = tz_lines(200);
    lines[20] = "nan,0.1".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["time", "finite"]);
    assert_starts(m, &format!("{}: line 21: ", path.display()));
}

#[test]
fn time_not_strictly_increasing() {
    let mut lines = tz_lines(200);
    // Line 12 (t = 0.010) repeats the time of line 11 (t = 0.009).
    lines[11] = "0.009,0.1".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["increase", "0.009"]);
    assert_starts(m, &format!("{}: line 12: ", path.display()));
    // Between the first two rows too.
    let mut lines = tz_lines(200);
    lines[2] = "0,0.1".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    assert_starts(
        run.error_with(&["increase"]),
        &format!("{}: line 3: ", path.display()),
    );
}

#[test]
fn a_jump_in_the_time_column_is_not_uniform_sampling() {
    let mut lines = tz_lines(200);
    // From line 101 on, the clock jumps by 5 ms.
    for (k, line) in lines.iter_mut().enumerate().skip(101) {
        let i = k - 1;
        *line = format!("{},0.1", (i + 5) as f64 / FS);
    }
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["uniformly"]);
    assert_starts(m, &format!("{}: line 102: ", path.display()));
}

#[test]
fn a_slow_drift_in_the_time_column_is_not_uniform_sampling() {
    // Each step 0.5 % longer than the one before: every step within 1 % of
    // its neighbour, but the times wander off the grid t0 + i Δt.
    let mut lines = vec!["t,z".to_string()];
    let mut t = 0.0;
    let mut dt = 0.001;
    for _ in 0..200 {
        lines.push(format!("{t},0.1"));
        t += dt;
        dt *= 1.005;
    }
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["uniformly"]);
    assert_starts(m, &format!("{}: line ", path.display()));
}

#[test]
fn timestamps_rounded_to_microseconds_are_uniform_sampling() {
    // 1024 Hz with the time written to 1 µs, as loggers do: every time is
    // within 0.5 µs of the exact grid (0.05 % of a step), so the record is
    // uniformly sampled.
    let fs = 1024.0;
    let mut lines = vec!["t,z".to_string()];
    for i in 0..3 * 1024 {
        let t = i as f64 / fs;
        lines.push(format!("{t:.6},{}", 0.5 * (2.0 * PI * 4.0 * t).sin()));
    }
    let (_d, _path, run) = run_lines(&lines, &["--format", "json", "--no-spectrum"]);
    let v = run.json();
    close("fs_hz", f(&v["axes"][0], "fs_hz"), fs, 1e-3);
}

#[test]
fn missing_time_column_needs_fs() {
    let dir = Dir::new();
    let path = csv_one(&dir, "z.csv", "z", &sine(FS, 1.0, 1.0, 4.0));
    let m = evaluate(&[&s(&path)])
        .error_with(&["time column", "--fs"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn fs_inconsistent_with_the_time_column() {
    let (_d, path, run) = run_lines(&tz_lines(200), &["--fs", "500"]);
    let m = run.error_with(&["--fs", "500", "1000"]);
    assert_starts(m, &format!("{}: ", path.display()));
    // An --fs within the tolerance of the time column is accepted.
    let (_d, _path, run) = run_lines(&tz_lines(2000), &["--fs", "1000"]);
    run.ok();
}

#[test]
fn bad_fs_values() {
    for fs in ["0", "-1000", "nan", "inf"] {
        let dir = Dir::new();
        let path = csv_one(&dir, "z.csv", "z", &sine(FS, 1.0, 1.0, 4.0));
        let m = evaluate(&[&s(&path), "--fs", fs])
            .error_with(&["sampling rate"])
            .to_string();
        assert_starts(&m, &format!("{}: ", path.display()));
    }
}

#[test]
fn a_header_of_numbers_is_no_header() {
    let mut lines = tz_lines(200);
    lines.remove(0);
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["name the columns"]);
    assert_starts(m, &format!("{}: line 1: ", path.display()));
    // A single column of numbers with --fs.
    let dir = Dir::new();
    let path = csv_one(&dir, "z.csv", "0.25", &sine(FS, 1.0, 1.0, 4.0));
    let m = evaluate(&[&s(&path), "--fs", "1000"])
        .error_with(&["name the columns"])
        .to_string();
    assert_starts(&m, &format!("{}: line 1: ", path.display()));
}

#[test]
fn a_header_of_empty_names_is_no_header() {
    // A header row of empty names (`,`): the file has rows, so "no samples"
    // would be wrong; the first line must name the columns.
    let dir = Dir::new();
    let mut text = String::from(",\n");
    for v in sine(FS, 1.0, 1.0, 4.0) {
        text.push_str(&format!("{v},{v}\n"));
    }
    let path = dir.write("rec.csv", &text);
    let m = evaluate(&[&s(&path), "--fs", "1000"]).error().to_string();
    assert_starts(&m, &format!("{}: line 1: ", path.display()));
    assert!(!m.contains("no samples"), "{m}");
}

#[test]
fn a_column_without_a_name() {
    let mut lines = tz_lines(200);
    lines[0] = "t,".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["column 2", "no name"]);
    assert_starts(m, &format!("{}: line 1: ", path.display()));
}

#[test]
fn duplicate_column_name() {
    let lines: Vec<String> = tz_lines(200)
        .iter()
        .map(|l| format!("{l},{}", l.split(',').nth(1).unwrap()))
        .collect();
    assert_eq!(lines[0], "t,z,z");
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["`z`", "twice"]);
    assert_starts(m, &format!("{}: line 1: ", path.display()));
}

#[test]
fn unequal_field_count() {
    let mut lines = tz_lines(200);
    lines[60].push_str(",7");
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["3 fields", "2"]);
    assert_starts(m, &format!("{}: line 61: ", path.display()));
    let mut lines = tz_lines(200);
    lines[70] = "0.069".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["1 field", "2"]);
    assert_starts(m, &format!("{}: line 71: ", path.display()));
}

#[test]
fn line_numbers_count_comment_lines() {
    let mut lines = tz_lines(200);
    lines.insert(0, "# logger 42".into());
    lines.insert(2, "# start".into());
    // The bad cell is on line 14 of the file.
    lines[13] = "0.010,oops".into();
    let (_d, path, run) = run_lines(&lines, &[]);
    let m = run.error_with(&["`oops`", "column `z`"]);
    assert_starts(m, &format!("{}: line 14: ", path.display()));
}

#[test]
fn empty_file_and_header_only() {
    for (text, extra) in [
        ("", &[][..]),
        ("t,z\n", &[][..]),
        ("z\n", &["--fs", "1000"][..]),
        ("# only a comment\nt,z\n", &[][..]),
    ] {
        let dir = Dir::new();
        let path = dir.write("rec.csv", text);
        let mut args = vec![s(&path)];
        args.extend(extra.iter().map(|a| a.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let m = evaluate(&args).error().to_string();
        assert_starts(&m, &format!("{}: ", path.display()));
        assert!(
            m.contains("no samples") || m.contains("empty"),
            "{text:?}: {m}"
        );
    }
}

#[test]
fn a_single_row_is_not_enough_for_the_rate() {
    let dir = Dir::new();
    let path = dir.write("rec.csv", "t,z\n0,1\n");
    let m = evaluate(&[&s(&path)]).error_with(&["one row"]).to_string();
    // The row is on line 2; the file has no line 3.
    assert_starts(&m, &format!("{}: line 2: ", path.display()));
}

#[test]
fn unknown_column_in_columns() {
    let (_d, path, run) = run_lines(&tz_lines(2000), &["--columns", "q"]);
    let m = run.error_with(&["`q`", "z"]);
    assert_starts(m, &format!("{}: ", path.display()));
    let (_d, path, run) = run_lines(&tz_lines(2000), &["--columns", "z=az"]);
    let m = run.error_with(&["`az`", "z"]);
    assert_starts(m, &format!("{}: ", path.display()));
}

#[test]
fn unknown_axis() {
    let (_d, path, run) = run_lines(&tz_lines(2000), &["--axis", "w"]);
    let m = run.error_with(&["`w`", "axis", "x, y, z"]);
    assert_starts(m, &format!("{}: ", path.display()));
    let (_d, path, run) = run_lines(&tz_lines(2000), &["--columns", "w=z"]);
    let m = run.error_with(&["`w`", "axis"]);
    assert_starts(m, &format!("{}: ", path.display()));
}

#[test]
fn an_axis_given_twice() {
    let dir = Dir::new();
    let x = sine(FS, 1.0, 1.0, 4.0);
    let path = csv_with_time(&dir, "rec.csv", FS, &[("a", &x), ("b", &x)]);
    let m = evaluate(&[&s(&path), "--columns", "z=a,z=b"])
        .error_with(&["`z`", "twice"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn ambiguous_columns() {
    let dir = Dir::new();
    let x = sine(FS, 1.0, 1.0, 4.0);
    let path = csv_with_time(&dir, "rec.csv", FS, &[("a", &x), ("b", &x)]);
    let m = evaluate(&[&s(&path)])
        .error_with(&["which column", "a, b", "--columns"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn sampling_rate_too_low_for_the_weighting() {
    let dir = Dir::new();
    let path = csv_one(&dir, "z.csv", "z", &sine(100.0, 10.0, 1.0, 4.0));
    let m = evaluate(&[&s(&path), "--fs", "100"])
        .error_with(&["100 Hz", "Wk", "200 Hz"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
    // With a time column at 100 Hz likewise.
    let x = sine(100.0, 10.0, 1.0, 4.0);
    let path = csv_with_time(&dir, "t.csv", 100.0, &[("z", &x)]);
    let m = evaluate(&[&s(&path)])
        .error_with(&["Wk", "200 Hz"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn unknown_weighting() {
    let (_d, _path, run) = run_lines(&tz_lines(2000), &["--weighting", "Wq"]);
    run.error_with(&["--weighting", "`Wq`", "Wk"]);
}

#[test]
fn bad_duration_and_duration_count() {
    let (_d, _path, run) = run_lines(&tz_lines(2000), &["--duration", "8 parsecs"]);
    run.error_with(&["--duration", "`8 parsecs`"]);
    for bad in ["0", "-1h", "h", "nan"] {
        let arg = format!("--duration={bad}");
        let (_d, _path, run) = run_lines(&tz_lines(2000), &[&arg]);
        run.error_with(&["--duration", &format!("`{bad}`")]);
    }
    let (_d, _path, run) = run_lines(&tz_lines(2000), &["--duration", "2h,6h"]);
    run.error_with(&["--duration", "2", "1 file"]);
}

#[test]
fn bad_tau() {
    for tau in ["0", "-1"] {
        let (_d, _path, run) = run_lines(&tz_lines(2000), &["--tau", tau]);
        run.error_with(&["τ"]);
    }
}

#[test]
fn nonexistent_file() {
    let dir = Dir::new();
    let path = dir.path().join("nowhere.csv");
    let m = evaluate(&[&s(&path)])
        .error_with(&["cannot read"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
    let path = dir.path().join("nowhere.wav");
    let m = evaluate(&[&s(&path)]).error().to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn a_second_file_that_fails_is_named() {
    let dir = Dir::new();
    let good = csv_one(&dir, "good.csv", "z", &sine(FS, 2.0, 1.0, 4.0));
    let bad = dir.write("bad.csv", "z\n1\nx\n");
    let m = evaluate(&[&s(&good), &s(&bad), "--fs", "1000"])
        .error_with(&["`x`"])
        .to_string();
    assert_starts(&m, &format!("{}: line 3: ", bad.display()));
}

#[test]
fn unreadable_wav() {
    let dir = Dir::new();
    // Deterministic "random" bytes.
    let mut x: u32 = 0x1234_5678;
    let bytes: Vec<u8> = (0..4096)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            x as u8
        })
        .collect();
    let path = dir.path().join("noise.wav");
    std::fs::write(&path, bytes).unwrap();
    let m = evaluate(&[&s(&path)]).error_with(&["WAV"]).to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
    // A WAV cut off in its data.
    let full = wav_f32(&dir, "full.wav", &[&sine(FS, 1.0, 1.0, 4.0)]);
    let bytes = std::fs::read(&full).unwrap();
    let cut = dir.path().join("cut.wav");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let m = evaluate(&[&s(&cut)])
        .error_with(&["the file ends early", "of 1000 samples"])
        .to_string();
    assert_starts(&m, &format!("{}: ", cut.display()));
    // Cut off after the first sample, which is read with the header.
    let cut = dir.path().join("one.wav");
    let data = bytes.windows(4).position(|w| w == b"data").unwrap() + 8;
    std::fs::write(&cut, &bytes[..data + 4 + 3]).unwrap();
    evaluate(&[&s(&cut)]).error_with(&["the file ends early: 1 of 1000 samples"]);
}

#[test]
fn eight_bit_wav_is_unsupported() {
    let dir = Dir::new();
    let path = wav_int(&dir, "u8.wav", 8, &[&sine(FS, 1.0, 1.0, 4.0)], 2.0);
    let m = evaluate(&[&s(&path), "--sensitivity", "2"])
        .error_with(&["unsupported", "8-bit"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn sixty_four_bit_float_wav_is_unsupported() {
    let dir = Dir::new();
    let path = wav_f64(&dir, "f64.wav", &sine(FS, 1.0, 1.0, 4.0));
    let m = evaluate(&[&s(&path)]).error().to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
    // The user must learn that the format is not supported and what is.
    assert!(
        m.contains("unsupported") && m.contains("64-bit float") && m.contains("32-bit float"),
        "the message does not say that 64-bit float is unsupported and what to use:\n{m}"
    );
}

#[test]
fn integer_wav_needs_sensitivity() {
    let dir = Dir::new();
    let path = wav_int(&dir, "i16.wav", 16, &[&sine(FS, 1.0, 1.0, 4.0)], 2.0);
    let m = evaluate(&[&s(&path)])
        .error_with(&["--sensitivity"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
    for bad in ["0", "-2", "nan"] {
        let m = evaluate(&[&s(&path), "--sensitivity", bad])
            .error_with(&["sensitivity"])
            .to_string();
        assert_starts(&m, &format!("{}: ", path.display()));
    }
}

#[test]
fn non_finite_wav_sample_gives_its_index() {
    let dir = Dir::new();
    let mut x = sine(FS, 1.0, 1.0, 4.0);
    x[10] = f64::NAN;
    let path = wav_f32(&dir, "nan.wav", &[&x]);
    let m = evaluate(&[&s(&path)])
        .error_with(&["sample 11", "finite"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn wav_fs_must_agree() {
    let dir = Dir::new();
    let path = wav_f32(&dir, "f.wav", &[&sine(FS, 1.0, 1.0, 4.0)]);
    let m = evaluate(&[&s(&path), "--fs", "2000"])
        .error_with(&["2000", "1000"])
        .to_string();
    assert_starts(&m, &format!("{}: ", path.display()));
}

#[test]
fn output_into_a_missing_directory_leaves_nothing_behind() {
    let dir = Dir::new();
    let input = csv_one(&dir, "z.csv", "z", &sine(FS, 2.0, 1.0, 4.0));
    let before = dir.listing();
    let out = dir.path().join("missing").join("out.json");
    let m = evaluate(&[&s(&input), "--fs", "1000", "--output", &s(&out)])
        .error()
        .to_string();
    assert!(
        m.contains(&s(&out)),
        "the message does not name the output: {m}"
    );
    assert_eq!(dir.listing(), before);
    assert!(!dir.path().join("missing").exists());
}

#[test]
fn a_failed_evaluation_writes_no_output() {
    let dir = Dir::new();
    let input = dir.write("bad.csv", "z\n1\nx\n");
    let out = dir.path().join("out.json");
    evaluate(&[&s(&input), "--fs", "1000", "-o", &s(&out)]).error();
    assert_eq!(dir.listing(), ["bad.csv"]);
}

// -------------------------------------------------------------- happy paths

/// The 60 s, 4 Hz sine of amplitude A = 0.8 m/s² of the main checks.
const A: f64 = 0.8;
const F: f64 = 4.0;
const T: f64 = 60.0;

#[test]
fn a_sine_in_z_gives_the_iso_values() {
    let dir = Dir::new();
    let path = csv_one(&dir, "z.csv", "z", &sine(FS, T, A, F));
    let v = evaluate_json(&[&s(&path), "--fs", "1000"]);
    for key in ["axes", "a_v", "a8", "comfort", "directive"] {
        assert!(v.get(key).is_some(), "no `{key}`: {v}");
    }
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 1);
    let a = &axes[0];
    for key in [
        "axis",
        "weighting",
        "fs_hz",
        "duration_s",
        "a_w",
        "vdv",
        "mtvv",
        "crest_factor",
        "peak",
    ] {
        assert!(a.get(key).is_some(), "no `{key}` in the axis: {a}");
    }
    assert_eq!(a["axis"], "z");
    assert_eq!(a["channel"], "z");
    assert_eq!(a["weighting"], "Wk");
    assert_eq!(f(a, "k"), 1.0);
    assert_eq!(f(a, "fs_hz"), 1000.0);
    close("duration_s", f(a, "duration_s"), T, 1e-12);
    assert_eq!(f(a, "samples"), 60_000.0);
    assert_eq!(f(a, "tau_s"), 1.0);

    let a_w_expected = A / SQRT_2 * wk(F);
    let a_w = f(a, "a_w");
    close("a_w", a_w, a_w_expected, 0.01);
    // VDV of a sine: (3/8 A⁴ T)^¼ = (1.5)^¼ a_w T^¼.
    close(
        "vdv",
        f(a, "vdv"),
        1.5f64.powf(0.25) * a_w * T.powf(0.25),
        0.01,
    );
    close("mtvv", f(a, "mtvv"), a_w, 0.01);
    close("unweighted_rms", f(a, "unweighted_rms"), A / SQRT_2, 1e-3);
    close("unweighted_peak", f(a, "unweighted_peak"), A, 1e-3);
    close(
        "crest = peak / a_w",
        f(a, "crest_factor"),
        f(a, "peak") / a_w,
        1e-9,
    );
    // The sine starts abruptly, so the weighted signal overshoots in its
    // first second (the analog filter does so too): the crest factor is
    // √2 only to 3 %; against the analog transient it is within 1 %.
    let crest = f(a, "crest_factor");
    assert!((crest / SQRT_2 - 1.0).abs() < 0.03, "crest {crest}");
    close(
        "peak (analog transient)",
        f(a, "peak"),
        analog_wk_peak_of_started_sine(A, F),
        0.01,
    );
    assert!(f(a, "peak_time_s") < 2.0, "{a}");
    assert_eq!(a["basic_method_may_underestimate"], false);

    // One-third octaves: all of the sine in the 4 Hz band.
    let sp = &a["spectrum"];
    let nominal: Vec<f64> = sp["nominal_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let i = nominal
        .iter()
        .position(|&n| n == 4.0)
        .expect("no 4 Hz band");
    close(
        "4 Hz band rms",
        sp["rms"][i].as_f64().unwrap(),
        A / SQRT_2,
        0.01,
    );
    close(
        "4 Hz band weighted rms",
        sp["weighted_rms"][i].as_f64().unwrap(),
        a_w_expected,
        0.01,
    );

    // One axis: a_v = k a_w; exposure as measured, A(8) = a_w √(T / 8 h).
    close("a_v", f(&v, "a_v"), a_w, 1e-9);
    close("a8", f(&v, "a8"), a_w * (T / 28800.0).sqrt(), 1e-9);
    close("exposure_s", f(&v, "exposure_s"), T, 1e-12);
    assert_eq!(v["context"], "health");
    assert_eq!(v["directive"]["a8"]["exceeds_action"], false);
    assert_eq!(v["records"].as_array().unwrap().len(), 1);
    assert_eq!(v["records"][0]["file"], s(&path));
}

#[test]
fn a_faded_in_sine_has_crest_factor_root_two() {
    // A sin²-shaped fade-in over the first 2 s removes the start transient:
    // peak = A |Wk|, and a_w, VDV, crest follow from the envelope's means
    // (3/8 of e² and 35/128 of e⁴ over the fade).
    let (t, tf) = (20.0, 2.0);
    let x: Vec<f64> = sine(FS, t, A, F)
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let ti = i as f64 / FS;
            let e = if ti < tf {
                (PI * ti / (2.0 * tf)).sin().powi(2)
            } else {
                1.0
            };
            v * e
        })
        .collect();
    let dir = Dir::new();
    let path = csv_one(&dir, "z.csv", "z", &x);
    let v = evaluate_json(&[&s(&path), "--fs", "1000", "--no-spectrum"]);
    let a = &v["axes"][0];
    let w = wk(F);
    let m2 = (t - tf + tf * 3.0 / 8.0) / t;
    let m4 = (t - tf + tf * 35.0 / 128.0) / t;
    close("a_w", f(a, "a_w"), A * w / SQRT_2 * m2.sqrt(), 0.01);
    close("peak", f(a, "peak"), A * w, 0.01);
    close("crest", f(a, "crest_factor"), SQRT_2 / m2.sqrt(), 0.01);
    close("crest ≈ √2", f(a, "crest_factor"), SQRT_2, 0.04);
    close(
        "vdv",
        f(a, "vdv"),
        A * w * (3.0 / 8.0 * m4 * t).powf(0.25),
        0.01,
    );
    close("mtvv", f(a, "mtvv"), A * w / SQRT_2, 0.01);
}

#[test]
fn three_axes_for_eight_hours_against_the_directive() {
    let t = 20.0;
    let x = sine(FS, t, 1.0, 2.0);
    let y = sine(FS, t, 0.3, 1.0);
    let z = sine(FS, t, 0.8, 4.0);
    let dir = Dir::new();
    let path = csv_with_time(&dir, "xyz.csv", FS, &[("x", &x), ("y", &y), ("z", &z)]);
    let v = evaluate_json(&[&s(&path), "--duration", "8h"]);
    let axes = v["axes"].as_array().unwrap();
    let names: Vec<&str> = axes.iter().map(|a| a["axis"].as_str().unwrap()).collect();
    assert_eq!(names, ["x", "y", "z"]);
    let weightings: Vec<&str> = axes
        .iter()
        .map(|a| a["weighting"].as_str().unwrap())
        .collect();
    assert_eq!(weightings, ["Wd", "Wd", "Wk"]);
    let k: Vec<f64> = axes.iter().map(|a| f(a, "k")).collect();
    assert_eq!(k, [1.4, 1.4, 1.0]);
    let a_w: Vec<f64> = axes.iter().map(|a| f(a, "a_w")).collect();
    let vdv: Vec<f64> = axes.iter().map(|a| f(a, "vdv")).collect();
    // The printed a_w are those of the sines.
    close("a_wx", a_w[0], 1.0 / SQRT_2 * wd(2.0), 0.01);
    close("a_wy", a_w[1], 0.3 / SQRT_2 * wd(1.0), 0.01);
    close("a_wz", a_w[2], 0.8 / SQRT_2 * wk(4.0), 0.01);
    close("fs_hz", f(&axes[0], "fs_hz"), FS, 1e-9);

    let a8 = (1.4 * a_w[0]).max(1.4 * a_w[1]).max(a_w[2]);
    close("a8", f(&v, "a8"), a8, 1e-9);
    assert_eq!(v["daily"]["a8_axis"], "x");
    let a_v = ((1.4 * a_w[0]).powi(2) + (1.4 * a_w[1]).powi(2) + a_w[2].powi(2)).sqrt();
    close("a_v", f(&v, "a_v"), a_v, 1e-9);
    close("records[0].a_v", f(&v["records"][0], "a_v"), a_v, 1e-9);
    // Comfort on the seat: k = 1 on every axis.
    let comfort = (a_w[0].powi(2) + a_w[1].powi(2) + a_w[2].powi(2)).sqrt();
    close("comfort a_v", f(&v["comfort"], "a_v"), comfort, 1e-9);
    assert!(!v["comfort"]["reactions"].as_array().unwrap().is_empty());
    // Daily VDV: each axis's VDV scaled from 20 s to 8 h.
    let scale = (28800.0 / t).powf(0.25);
    let vdv_day = (1.4 * vdv[0] * scale)
        .max(1.4 * vdv[1] * scale)
        .max(vdv[2] * scale);
    close("vdv_daily", f(&v, "vdv_daily"), vdv_day, 1e-9);
    close("exposure_s", f(&v, "exposure_s"), 28800.0, 1e-12);
    close(
        "records[0].exposure_s",
        f(&v["records"][0], "exposure_s"),
        28800.0,
        1e-12,
    );
    close(
        "records[0].duration_s",
        f(&v["records"][0], "duration_s"),
        t,
        1e-12,
    );

    let d = &v["directive"];
    check_assessment(&d["a8"], a8, 0.5, 1.15, 2);
    check_assessment(&d["vdv"], vdv_day, 9.1, 21.0, 4);
    // These levels lie between the action and limit values.
    assert_eq!(d["a8"]["exceeds_action"], true);
    assert_eq!(d["a8"]["exceeds_limit"], false);
    assert_eq!(d["vdv"]["exceeds_action"], true);
    assert_eq!(d["vdv"]["exceeds_limit"], false);
}

/// An assessment of `value` for 8 h against `action` and `limit`; the time
/// to reach x is 8 h·(x/value)^power.
#[track_caller]
fn check_assessment(a: &Value, value: f64, action: f64, limit: f64, power: i32) {
    close("value", f(a, "value"), value, 1e-9);
    assert_eq!(f(a, "action_value"), action);
    assert_eq!(f(a, "limit_value"), limit);
    assert_eq!(a["exceeds_action"], value > action, "{a}");
    assert_eq!(a["exceeds_limit"], value > limit, "{a}");
    close(
        "time_to_action_h",
        f(a, "time_to_action_h"),
        8.0 * (action / value).powi(power),
        1e-9,
    );
    close(
        "time_to_limit_h",
        f(a, "time_to_limit_h"),
        8.0 * (limit / value).powi(power),
        1e-9,
    );
}

#[test]
fn directive_flags_at_three_levels() {
    // z only for 8 h: A(8) = a_w. Below the action value, between, above the limit.
    for (amplitude, action, limit) in [(0.3, false, false), (1.0, true, false), (2.5, true, true)] {
        let dir = Dir::new();
        let path = csv_one(&dir, "z.csv", "z", &sine(FS, 10.0, amplitude, F));
        let v = evaluate_json(&[
            &s(&path),
            "--fs",
            "1000",
            "--duration",
            "8h",
            "--no-spectrum",
        ]);
        let a_w = f(&v["axes"][0], "a_w");
        let vdv = f(&v["axes"][0], "vdv");
        close("a8", f(&v, "a8"), a_w, 1e-9);
        let d = &v["directive"];
        check_assessment(&d["a8"], a_w, 0.5, 1.15, 2);
        check_assessment(
            &d["vdv"],
            vdv * (28800.0f64 / 10.0).powf(0.25),
            9.1,
            21.0,
            4,
        );
        assert_eq!(d["a8"]["exceeds_action"], action, "amplitude {amplitude}");
        assert_eq!(d["a8"]["exceeds_limit"], limit, "amplitude {amplitude}");
    }
}

#[test]
fn two_partial_exposures_combine_by_energy() {
    let dir = Dir::new();
    let p1 = csv_one(&dir, "one.csv", "z", &sine(FS, 10.0, 1.0, F));
    let p2 = csv_one(&dir, "two.csv", "z", &sine(FS, 10.0, 0.4, F));
    let v = evaluate_json(&[
        &s(&p1),
        &s(&p2),
        "--fs",
        "1000",
        "--duration",
        "2h,6h",
        "--no-spectrum",
    ]);
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 2);
    assert_eq!(axes[0]["file"], s(&p1));
    assert_eq!(axes[1]["file"], s(&p2));
    // The worst axis of each file, with its k.
    let worst = |file: &Value| {
        file["axes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| f(a, "k") * f(a, "a_w"))
            .fold(0.0, f64::max)
    };
    let a1 = worst(&v["records"][0]);
    let a2 = worst(&v["records"][1]);
    close("A1", a1, 1.0 / SQRT_2 * wk(F), 0.01);
    close("A2", a2, 0.4 / SQRT_2 * wk(F), 0.01);
    let a8 = ((a1 * a1 * 2.0 + a2 * a2 * 6.0) / 8.0).sqrt();
    close("a8", f(&v, "a8"), a8, 1e-9);
    close("exposure_s", f(&v, "exposure_s"), 28800.0, 1e-12);
    close(
        "records[0].exposure_s",
        f(&v["records"][0], "exposure_s"),
        7200.0,
        1e-12,
    );
    close(
        "records[1].exposure_s",
        f(&v["records"][1], "exposure_s"),
        21600.0,
        1e-12,
    );
    // VDV: each period's VDV⁴ scaled to its exposure time, then summed.
    let (v1, v2) = (f(&axes[0], "vdv"), f(&axes[1], "vdv"));
    let vdv = (v1.powi(4) * 7200.0 / 10.0 + v2.powi(4) * 21600.0 / 10.0).powf(0.25);
    close("vdv_daily", f(&v, "vdv_daily"), vdv, 1e-9);
    check_assessment(&v["directive"]["a8"], a8, 0.5, 1.15, 2);
    // The total value, energy-averaged over the exposure times (Eq. B.3).
    let a_v = ((a1 * a1 * 7200.0 + a2 * a2 * 21600.0) / 28800.0).sqrt();
    close("a_v", f(&v, "a_v"), a_v, 1e-9);
}

#[test]
fn partial_exposures_combine_per_axis_before_the_worst_axis() {
    // Period 1 is x-dominated, period 2 z-dominated: each axis's A_j(8) is
    // k_j √(Σ a_wj² T / 8 h) and A(8) the largest of them (Directive
    // 2002/44/EC Annex A.1).
    let t = 10.0;
    let dir = Dir::new();
    let quiet = vec![0.0; (t * FS) as usize];
    let p1 = csv_with_time(
        &dir,
        "one.csv",
        FS,
        &[
            ("x", &sine(FS, t, 1.0, 2.0)),
            ("y", &quiet),
            ("z", &sine(FS, t, 0.2, 4.0)),
        ],
    );
    let p2 = csv_with_time(
        &dir,
        "two.csv",
        FS,
        &[
            ("x", &sine(FS, t, 0.1, 2.0)),
            ("y", &quiet),
            ("z", &sine(FS, t, 1.2, 4.0)),
        ],
    );
    let v = evaluate_json(&[&s(&p1), &s(&p2), "--duration", "4h,4h", "--no-spectrum"]);
    let recs = v["records"].as_array().unwrap();
    let a_w = |r: usize, j: usize| f(&recs[r]["axes"][j], "a_w");
    let k = [1.4, 1.4, 1.0];
    let per_axis: Vec<f64> = (0..3)
        .map(|j| k[j] * ((a_w(0, j).powi(2) * 4.0 + a_w(1, j).powi(2) * 4.0) / 8.0).sqrt())
        .collect();
    let a8 = per_axis.iter().cloned().fold(0.0, f64::max);
    close("a8", f(&v, "a8"), a8, 1e-9);
    for (j, name) in ["x", "y", "z"].iter().enumerate() {
        let d = &v["daily"]["axes"][j];
        assert_eq!(d["axis"], *name);
        close(&format!("A_{name}(8)"), f(d, "a8"), per_axis[j], 1e-9);
    }
}

#[test]
fn wav_gives_the_same_values_as_csv() {
    let x = sine(FS, T, A, F);
    let dir = Dir::new();
    let csv = csv_one(&dir, "z.csv", "z", &x);
    let i16 = wav_int(&dir, "i16.wav", 16, &[&x], 2.0);
    let i24 = wav_int(&dir, "i24.wav", 24, &[&x], 2.0);
    let i32 = wav_int(&dir, "i32.wav", 32, &[&x], 2.0);
    let f32 = wav_f32(&dir, "f32.wav", &[&x]);
    let reference = evaluate_json(&[&s(&csv), "--fs", "1000", "--no-spectrum"]);
    let r = &reference["axes"][0];
    for (path, extra) in [
        (&i16, &["--sensitivity", "2"][..]),
        (&i24, &["--sensitivity", "2"][..]),
        (&i32, &["--sensitivity", "2"][..]),
        (&f32, &[][..]),
    ] {
        let mut args = vec![s(path), "--no-spectrum".to_string()];
        args.extend(extra.iter().map(|a| a.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let v = evaluate_json(&args);
        let a = &v["axes"][0];
        let what = path.file_name().unwrap().to_string_lossy().into_owned();
        assert_eq!(a["axis"], "z", "{what}");
        assert_eq!(a["weighting"], "Wk", "{what}");
        assert_eq!(f(a, "fs_hz"), 1000.0, "{what}");
        close(&format!("{what} duration_s"), f(a, "duration_s"), T, 1e-12);
        for key in ["a_w", "vdv", "mtvv", "peak"] {
            close(&format!("{what} {key}"), f(a, key), f(r, key), 1e-3);
        }
    }
    // A float WAV with a sensitivity is scaled by it.
    let v = evaluate_json(&[&s(&f32), "--sensitivity", "2", "--no-spectrum"]);
    close("f32 × 2", f(&v["axes"][0], "a_w"), 2.0 * f(r, "a_w"), 1e-3);
}

#[test]
fn two_channel_wav_with_columns() {
    let dir = Dir::new();
    let x = sine(FS, 10.0, 1.0, 2.0);
    let z = sine(FS, 10.0, 0.5, 4.0);
    let path = wav_f32(&dir, "xz.wav", &[&x, &z]);
    let v = evaluate_json(&[&s(&path), "--columns", "x,z", "--no-spectrum"]);
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 2);
    assert_eq!(axes[0]["axis"], "x");
    assert_eq!(axes[0]["weighting"], "Wd");
    assert_eq!(axes[1]["axis"], "z");
    assert_eq!(axes[1]["weighting"], "Wk");
    close("a_wx", f(&axes[0], "a_w"), 1.0 / SQRT_2 * wd(2.0), 0.01);
    close("a_wz", f(&axes[1], "a_w"), 0.5 / SQRT_2 * wk(4.0), 0.01);
}

/// A 10 s t,x,y,z record.
fn xyz(dir: &Dir) -> PathBuf {
    let t = 10.0;
    csv_with_time(
        dir,
        "xyz.csv",
        FS,
        &[
            ("x", &sine(FS, t, 0.5, 2.0)),
            ("y", &sine(FS, t, 0.4, 1.0)),
            ("z", &sine(FS, t, 0.8, 4.0)),
        ],
    )
}

#[test]
fn comfort_context_has_no_daily_exposure() {
    let dir = Dir::new();
    let path = xyz(&dir);
    let v = evaluate_json(&[&s(&path), "--context", "comfort", "--no-spectrum"]);
    assert_eq!(v["context"], "comfort");
    assert!(v["a8"].is_null(), "{}", v["a8"]);
    assert!(v["directive"].is_null(), "{}", v["directive"]);
    assert!(v["daily"].is_null());
    assert!(v["health_guidance"].is_null());
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 3);
    assert!(axes.iter().all(|a| f(a, "k") == 1.0));
    let a_v = axes.iter().map(|a| f(a, "a_w").powi(2)).sum::<f64>().sqrt();
    close("a_v", f(&v, "a_v"), a_v, 1e-9);
    close("comfort a_v", f(&v["comfort"], "a_v"), a_v, 1e-9);
    // The table says nothing of A(8) either.
    let text = evaluate(&[&s(&path), "--context", "comfort", "--no-spectrum"])
        .ok()
        .to_string();
    assert!(!text.contains("A(8)"), "{text}");
}

#[test]
fn one_axis_of_three() {
    let dir = Dir::new();
    let path = xyz(&dir);
    let all = evaluate_json(&[&s(&path), "--no-spectrum"]);
    let v = evaluate_json(&[&s(&path), "--axis", "z", "--no-spectrum"]);
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 1);
    assert_eq!(axes[0]["axis"], "z");
    assert_eq!(axes[0]["channel"], "z");
    assert_eq!(axes[0]["weighting"], "Wk");
    close("a_w", f(&axes[0], "a_w"), f(&all["axes"][2], "a_w"), 1e-12);
    let v = evaluate_json(&[
        &s(&path),
        "--axis",
        "y",
        "--weighting",
        "Wk",
        "--no-spectrum",
    ]);
    assert_eq!(v["axes"][0]["axis"], "y");
    assert_eq!(v["axes"][0]["weighting"], "Wk");
    // 1 Hz is close to the 0.4 Hz high-pass: in 10 s the start transient
    // takes 1 % off the steady value (the analog filter does the same).
    close(
        "a_wy with Wk",
        f(&v["axes"][0], "a_w"),
        0.4 / SQRT_2 * wk(1.0),
        0.02,
    );
}

#[test]
fn named_columns_are_mapped() {
    let dir = Dir::new();
    let t = 10.0;
    let path = csv_with_time(
        &dir,
        "named.csv",
        FS,
        &[
            ("ax", &sine(FS, t, 1.0, 2.0)),
            ("speed", &sine(FS, t, 9.0, 1.0)),
            ("az", &sine(FS, t, 0.8, 4.0)),
        ],
    );
    let v = evaluate_json(&[&s(&path), "--columns", "z=az,x=ax", "--no-spectrum"]);
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 2);
    assert_eq!(axes[0]["axis"], "z");
    assert_eq!(axes[0]["channel"], "az");
    assert_eq!(axes[0]["weighting"], "Wk");
    assert_eq!(axes[1]["axis"], "x");
    assert_eq!(axes[1]["channel"], "ax");
    assert_eq!(axes[1]["weighting"], "Wd");
    close("a_wz", f(&axes[0], "a_w"), 0.8 / SQRT_2 * wk(4.0), 0.01);
    close("a_wx", f(&axes[1], "a_w"), 1.0 / SQRT_2 * wd(2.0), 0.01);
    // Plain names are the axes x, y, z in order.
    let v = evaluate_json(&[&s(&path), "--columns", "ax,speed,az", "--no-spectrum"]);
    let names: Vec<&str> = v["axes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["axis"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["x", "y", "z"]);
    assert_eq!(v["axes"][2]["channel"], "az");
}

#[test]
fn time_column_anywhere_and_crlf() {
    let dir = Dir::new();
    let x = sine(FS, 5.0, 0.8, 4.0);
    let mut text = String::from("z,Time\r\n");
    for (i, v) in x.iter().enumerate() {
        text.push_str(&format!("{v},{}\r\n", i as f64 / FS));
    }
    let path = dir.write("zt.csv", &text);
    let v = evaluate_json(&[&s(&path), "--no-spectrum"]);
    let a = &v["axes"][0];
    assert_eq!(a["axis"], "z");
    close("fs_hz", f(a, "fs_hz"), FS, 1e-9);
    close("duration_s", f(a, "duration_s"), 5.0, 1e-9);
}

#[test]
fn spectrum_can_be_skipped() {
    let dir = Dir::new();
    let path = csv_one(&dir, "z.csv", "z", &sine(FS, 10.0, A, F));
    let with = evaluate_json(&[&s(&path), "--fs", "1000"]);
    let without = evaluate_json(&[&s(&path), "--fs", "1000", "--no-spectrum"]);
    for key in ["nominal_hz", "centre_hz", "rms", "weighted_rms"] {
        assert!(
            !with["axes"][0]["spectrum"][key]
                .as_array()
                .unwrap()
                .is_empty(),
            "{key}"
        );
        assert!(
            without["axes"][0]["spectrum"][key]
                .as_array()
                .unwrap()
                .is_empty(),
            "{key}: {}",
            without["axes"][0]["spectrum"][key]
        );
    }
    close(
        "a_w does not depend on the spectrum",
        f(&without["axes"][0], "a_w"),
        f(&with["axes"][0], "a_w"),
        1e-12,
    );
}

#[test]
fn tau_sets_the_running_rms_time() {
    let dir = Dir::new();
    let path = csv_one(&dir, "z.csv", "z", &sine(FS, 10.0, A, F));
    let v = evaluate_json(&[&s(&path), "--fs", "1000", "--tau", "0.125", "--no-spectrum"]);
    let a = &v["axes"][0];
    assert_eq!(f(a, "tau_s"), 0.125);
    // Half a period of the 4 Hz sine: the running r.m.s. is still about a_w.
    close("mtvv", f(a, "mtvv"), f(a, "a_w"), 0.05);
    let v1 = evaluate_json(&[&s(&path), "--fs", "1000", "--no-spectrum"]);
    assert_eq!(f(&v1["axes"][0], "tau_s"), 1.0);
}

#[test]
fn table_format() {
    let dir = Dir::new();
    let path = xyz(&dir);
    let text = evaluate(&[&s(&path), "--duration", "8h", "--no-spectrum"])
        .ok()
        .to_string();
    for word in [
        "A(8)",
        "m/s²",
        "VDV",
        "a_w",
        "2002/44/EC",
        "Wd",
        "Wk",
        "xyz.csv",
    ] {
        assert!(
            text.contains(word),
            "the table does not mention {word:?}:\n{text}"
        );
    }
    let json = evaluate_json(&[&s(&path), "--duration", "8h", "--no-spectrum"]);
    assert_eq!(json["daily"]["a8_axis"], "z");
}

#[test]
fn output_file_and_nothing_on_stdout() {
    let dir = Dir::new();
    let path = xyz(&dir);
    let out = dir.path().join("report.json");
    let stdout = evaluate(&[
        &s(&path),
        "--format",
        "json",
        "--no-spectrum",
        "--output",
        &s(&out),
    ])
    .ok()
    .to_string();
    assert!(stdout.is_empty(), "stdout: {stdout}");
    assert_eq!(dir.listing(), ["report.json", "xyz.csv"]);
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let direct = evaluate_json(&[&s(&path), "--no-spectrum"]);
    assert_eq!(written, direct);
    // The table too, with -o.
    let table = dir.path().join("report.txt");
    let stdout = evaluate(&[&s(&path), "--no-spectrum", "-o", &s(&table)])
        .ok()
        .to_string();
    assert!(stdout.is_empty(), "stdout: {stdout}");
    assert!(std::fs::read_to_string(&table).unwrap().contains("A(8)"));
}

/// The record-reading errors the library words without flags, as the
/// command line words them: each names the flag that answers it.
#[test]
fn record_errors_name_the_flag_that_answers_them() {
    let dir = Dir::new();
    let x = sine(FS, 2.0, 1.0, 4.0);
    let no_time = csv_one(&dir, "z.csv", "z", &x);
    let m = evaluate(&[&s(&no_time)]).error().to_string();
    assert_eq!(
        m,
        format!(
            "{}: the file has no time column (`t` or `time`; its columns: z): give the sampling rate with --fs",
            no_time.display()
        )
    );
    let timed = csv_with_time(&dir, "t.csv", FS, &[("z", &x)]);
    let m = evaluate(&[&s(&timed), "--fs", "500"]).error().to_string();
    assert_eq!(
        m,
        format!(
            "{}: --fs 500 Hz disagrees with the time column (1000 Hz)",
            timed.display()
        )
    );
    let two = csv_with_time(&dir, "ab.csv", FS, &[("a", &x), ("b", &x)]);
    let m = evaluate(&[&s(&two)]).error().to_string();
    assert_eq!(
        m,
        format!(
            "{}: cannot tell which column is which axis (a, b): name them with --columns, e.g. --columns x=ax,z=az",
            two.display()
        )
    );
    let pcm = wav_int(&dir, "i.wav", 16, &[&x, &x], 1.0);
    let m = evaluate(&[&s(&pcm)]).error().to_string();
    assert_eq!(
        m,
        format!(
            "{}: an integer PCM WAV file needs --sensitivity (m/s² at full scale)",
            pcm.display()
        )
    );
    // simulate reads its records with --record-fs.
    let m = bodyvib(&[
        "simulate",
        "seated7",
        "--input",
        &format!("seat={}", s(&timed)),
        "--record-fs",
        "500",
    ])
    .error()
    .to_string();
    assert_eq!(
        m,
        format!(
            "{}: --record-fs 500 Hz disagrees with the time column (1000 Hz)",
            timed.display()
        )
    );
}

/// Values whose squares or fourth powers overflow are refused, never
/// assessed "below the action value".
#[test]
fn overflowing_values_are_an_error_not_a_verdict() {
    let dir = Dir::new();
    for (file, a) in [("v78.csv", 1e78), ("v154.csv", 1e154)] {
        let path = csv_with_time(&dir, file, FS, &[("z", &sine(FS, 5.0, a, 4.0))]);
        let m = evaluate(&[&s(&path)]).error().to_string();
        assert_starts(&m, &format!("{}: sample ", path.display()));
        assert!(
            m.ends_with("of `z`: the weighted values are too large to evaluate (their fourth powers overflow double precision)"),
            "{m}"
        );
    }
}

#[test]
fn ignored_channels_and_a_bare_duration_are_said() {
    let dir = Dir::new();
    let fs = 1000.0;
    let x: Vec<f64> = (0..20_000)
        .map(|k| (2.0 * PI * 5.0 * k as f64 / fs).sin())
        .collect();
    // Four channels, two named: the other two are said, and the two are
    // evaluated as if alone.
    let wav = wav_f32(&dir, "four.wav", &[&x, &x, &x, &x]);
    let run = bodyvib(&[
        "evaluate".as_ref(),
        wav.as_os_str(),
        "--columns".as_ref(),
        "x,z".as_ref(),
    ]);
    assert!(run.success(), "{}", run.stderr);
    assert!(
        run.stderr.lines().any(|l| l
            .ends_with("channels 3, 4 not evaluated (no axis is given for them; see --columns)")),
        "{}",
        run.stderr
    );
    // `--duration 8` is 8 s, shorter than the 20 s record: said, with the
    // form for hours; `8h` is quiet.
    let csv = dir.write(
        "long.csv",
        &std::iter::once("t,z\n".to_string())
            .chain(
                x.iter()
                    .enumerate()
                    .map(|(k, v)| format!("{},{v}\n", k as f64 / fs)),
            )
            .collect::<String>(),
    );
    let csv = csv.to_str().unwrap();
    let run = bodyvib(&["evaluate", csv, "--duration", "8"]);
    assert!(run.success(), "{}", run.stderr);
    assert!(
        run.stderr.contains("--duration 8 is 8 s (a bare number is seconds), shorter than the record's 20.00 s: for hours write 8h"),
        "{}",
        run.stderr
    );
    bodyvib(&["evaluate", csv, "--duration", "8h"]).ok();
    bodyvib(&["evaluate", csv, "--duration", "60"]).ok();
}

#[test]
fn a_record_streams_from_standard_input() {
    use std::io::Write;
    // The same 5 Hz sine from a file and from a pipe: the same a_w.
    let dir = Dir::new();
    let fs = 1000.0;
    let text: String = std::iter::once("t,z\n".to_string())
        .chain((0..5000).map(|k| {
            format!(
                "{},{}\n",
                k as f64 / fs,
                (2.0 * PI * 5.0 * k as f64 / fs).sin()
            )
        }))
        .collect();
    let file = dir.write("sine.csv", &text);
    let from_file = bodyvib(&["evaluate", file.to_str().unwrap(), "--format", "json"]).json();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_bodyvib"))
        .args(["evaluate", "-", "--format", "json"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    assert!(out.status.success());
    let piped: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(piped["axes"][0]["a_w"], from_file["axes"][0]["a_w"]);
    assert_eq!(piped["records"][0]["file"], "-");
    // A device named as a file is refused, pointing to `-`.
    bodyvib(&["evaluate", "/dev/zero", "--fs", "1000"]).error_with(&["`-` reads standard input"]);
}

// ------------------------------------------------------------- --per-file

/// `--per-file`: each file its own day, in the order given whatever the
/// threads, each result the one `evaluate FILE` gives alone and a sine's
/// closed form (A/√2)|Wk(f)|; a bad file's error in its place while the
/// others go on, and a non-zero exit.
#[test]
fn per_file_results_are_each_files_own_in_order() {
    let dir = Dir::new();
    let cases = [(1.0, 4.0), (0.5, 8.0), (2.0, 2.0), (0.8, 12.5)];
    let mut paths = Vec::new();
    for (k, &(a, f)) in cases.iter().enumerate() {
        let z = sine(FS, 20.0, a, f);
        paths.push(s(&csv_with_time(
            &dir,
            &format!("r{k}.csv"),
            FS,
            &[("z", &z)],
        )));
    }
    let files: Vec<&str> = paths.iter().map(String::as_str).collect();
    let mut args = files.clone();
    args.extend(["--per-file", "--format", "jsonl"]);
    let one = evaluate(&[&args[..], &["--threads", "1"]].concat())
        .ok()
        .to_string();
    let two = evaluate(&[&args[..], &["--threads", "2"]].concat())
        .ok()
        .to_string();
    assert_eq!(one, two);
    let lines: Vec<Value> = one
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), cases.len());
    for ((line, path), &(a, hz)) in lines.iter().zip(&files).zip(&cases) {
        assert_eq!(line["file"], *path);
        let alone = evaluate_json(&[path]);
        assert_eq!(line["axes"], alone["axes"], "{path}");
        assert_eq!(line["a8"], alone["a8"], "{path}");
        let a_w = f(&line["axes"][0], "a_w");
        close(path, a_w, a / SQRT_2 * wk(hz), 0.01);
    }
    // --format json: one array of the same results.
    let mut args = files.clone();
    args.extend(["--per-file", "--format", "json"]);
    let array = evaluate(&args).json();
    assert_eq!(array.as_array().unwrap().len(), cases.len());
    assert_eq!(array[2]["axes"], lines[2]["axes"]);
    // A bad file among them.
    let bad = s(&dir.write("bad.csv", "t,z\n0,1\nx,2\n"));
    let run = evaluate(&[files[0], &bad, files[1], "--per-file", "--format", "jsonl"]);
    assert!(!run.success());
    let out: Vec<Value> = run
        .stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(out.len(), 3);
    assert_eq!(out[1]["file"], bad.as_str());
    assert!(
        out[1]["error"]
            .as_str()
            .unwrap()
            .contains("line 3: `x` is not a number"),
        "{}",
        out[1]
    );
    assert_eq!(out[2]["axes"], lines[1]["axes"]);
    assert!(
        run.stderr.contains("1 of 3 files could not be evaluated"),
        "{}",
        run.stderr
    );
}

#[test]
fn per_file_errors() {
    let dir = Dir::new();
    let z = sine(FS, 5.0, 1.0, 4.0);
    let p = s(&csv_with_time(&dir, "r.csv", FS, &[("z", &z)]));
    let with = |more: &[&str]| evaluate(&[&[p.as_str(), "--per-file"][..], more].concat());
    with(&["--context", "shock"]).error_with(&["--per-file: ISO 2631-5"]);
    with(&["--iso2631-5"]).error_with(&["--per-file: ISO 2631-5"]);
    with(&["--context", "rail-comfort"]).error_with(&["--per-file: --context rail-comfort"]);
    with(&["--plot", "x.svg"]).error_with(&["--per-file: --plot and --export-weighted"]);
    with(&["--threads", "0"]).error_with(&["--threads 0: give 1 to"]);
    with(&["--duration", "1h,2h"])
        .error_with(&["--duration: 2 durations for 1 files; give one for all, or one per file"]);
    with(&["--tau", "0"]).error_with(&["--tau: τ = 0 s is not a positive time"]);
    evaluate(&["-", "--per-file"]).error_with(&["-: --per-file reads files, not standard input"]);
}

/// A directory stands for its records, by name; other files and folders in
/// it are left alone, and one without records is refused.
#[test]
fn per_file_of_a_directory_is_its_records_by_name() {
    let dir = Dir::new();
    let logs = dir.path().join("logs");
    std::fs::create_dir_all(logs.join("old")).unwrap();
    let mut given = Vec::new();
    for (k, hz) in [(2, 4.0), (0, 8.0), (1, 12.5)] {
        let z = sine(FS, 10.0, 1.0, hz);
        given.push(s(&csv_with_time(
            &dir,
            &format!("logs/r{k}.csv"),
            FS,
            &[("z", &z)],
        )));
    }
    std::fs::write(logs.join("README.txt"), "not a record").unwrap();
    std::fs::write(logs.join("old/r9.csv"), "t,z\n0,1\n").unwrap();
    given.sort();
    let listed = evaluate(&[&s(&logs), "--per-file", "--format", "jsonl"])
        .ok()
        .to_string();
    let mut args: Vec<&str> = given.iter().map(String::as_str).collect();
    args.extend(["--per-file", "--format", "jsonl"]);
    let explicit = evaluate(&args).ok().to_string();
    assert_eq!(listed.lines().count(), 3, "{listed}");
    let files: Vec<String> = listed
        .lines()
        .map(|l| {
            serde_json::from_str::<Value>(l).unwrap()["file"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect();
    assert_eq!(files, given);
    assert_eq!(listed, explicit);
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    evaluate(&[&s(&empty), "--per-file"])
        .error_with(&["empty: a directory with no records (.wav, .csv) in it"]);
}
