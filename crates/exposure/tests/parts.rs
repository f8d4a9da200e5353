//! A long record evaluated in stretches on several threads against the same
//! record in one pass: the same quantities to rounding, the same times, the
//! same spectrum, and the one pass's error when a stretch meets one.

use bodyvib_exposure::context::Context;
use bodyvib_exposure::evaluate::{AxisChoice, AxisResult, EvalOptions, evaluate, plan_axes};
use bodyvib_exposure::record::{MemorySource, ReadOptions, Source, open};
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

const FS: f64 = 200.0;
/// Three stretches of 2^18 samples: the least a stretch holds.
const N: usize = 3 << 18;

/// x, y, z of a seat: noise, z on gravity, with shocks where the stretches
/// meet (the 1 s windows of MTVV straddle the joins; the largest shock is
/// just after the second).
fn record() -> Vec<(String, Vec<f64>)> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(21);
    let mut channel = |dc: f64| -> Vec<f64> {
        let mut last = 0.0;
        (0..N)
            .map(|_| {
                let e: f64 = rng.sample(StandardNormal);
                last = 0.7 * last + 0.5 * e;
                dc + last
            })
            .collect()
    };
    let (x, y, mut z) = (channel(0.0), channel(0.0), channel(9.81));
    for (at, size) in [(N / 3 - 50, 15.0), (2 * N / 3 + 40, 25.0), (N / 2, 10.0)] {
        for (k, v) in z[at..at + 40].iter_mut().enumerate() {
            *v += size * (std::f64::consts::PI * k as f64 / 40.0).sin();
        }
    }
    vec![("x".into(), x), ("y".into(), y), ("z".into(), z)]
}

fn run(source: &mut dyn Source, threads: usize, spectrum: bool) -> Vec<AxisResult> {
    let axes = plan_axes(source.channels(), Context::Health, &AxisChoice::default()).unwrap();
    let options = EvalOptions {
        threads,
        spectrum,
        ..EvalOptions::default()
    };
    let mut last = (0, None);
    let r = evaluate(source, &axes, &options, &mut |d, t| {
        assert!(d >= last.0, "progress goes back: {d} after {}", last.0);
        last = (d, t);
    })
    .unwrap();
    assert_eq!(
        last,
        (N as u64, Some(N as u64)),
        "progress ends at the whole record"
    );
    r
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-300,
        "{what}: {a} against {b}"
    );
}

fn agree(one: &[AxisResult], parts: &[AxisResult]) {
    assert_eq!(one.len(), parts.len());
    for (a, b) in one.iter().zip(parts) {
        let (p, q) = (&a.weighted, &b.weighted);
        let axis = &a.axis;
        for (x, y, what) in [
            (p.a_w, q.a_w, "a_w"),
            (p.vdv, q.vdv, "VDV"),
            (p.msdv, q.msdv, "MSDV"),
            (p.mtvv, q.mtvv, "MTVV"),
            (p.mtvv_exponential, q.mtvv_exponential, "MTVV (exponential)"),
            (p.peak, q.peak, "peak"),
            (p.crest_factor, q.crest_factor, "crest factor"),
            (a.unweighted_rms, b.unweighted_rms, "unweighted r.m.s."),
            (a.unweighted_mean, b.unweighted_mean, "unweighted mean"),
            (a.unweighted_peak, b.unweighted_peak, "unweighted peak"),
        ] {
            close(x, y, &format!("{axis} {what}"));
        }
        assert_eq!(p.samples, q.samples);
        assert_eq!(
            (p.mtvv_time_s, p.peak_time_s),
            (q.mtvv_time_s, q.peak_time_s),
            "{axis}"
        );
        assert_eq!(a.spectrum.len(), b.spectrum.len());
        for (s, t) in a.spectrum.iter().zip(&b.spectrum) {
            close(s.rms, t.rms, &format!("{axis} {} Hz band", s.nominal_hz));
            close(
                s.weighted_rms,
                t.weighted_rms,
                &format!("{axis} {} Hz band", s.nominal_hz),
            );
        }
    }
}

#[test]
fn stretches_agree_with_one_pass_in_memory() {
    let channels = record();
    let one = run(
        &mut MemorySource::new(FS, channels.clone()).unwrap(),
        1,
        true,
    );
    // The largest shock, 25 m/s² on z just after the second join, is the
    // peak and sets MTVV within a second of it.
    let z = &one[2].weighted;
    let shock_s = (2 * N / 3 + 40) as f64 / FS;
    assert!((z.peak_time_s - shock_s).abs() < 0.3, "{}", z.peak_time_s);
    assert!(
        (0.0..1.5).contains(&(z.mtvv_time_s - shock_s)),
        "{}",
        z.mtvv_time_s
    );
    assert!(!one[0].spectrum.is_empty());
    for threads in [2, 3, 4] {
        let parts = run(
            &mut MemorySource::new(FS, channels.clone()).unwrap(),
            threads,
            true,
        );
        agree(&one, &parts);
    }
    // Without the spectrum the joins fall anywhere.
    let one = run(
        &mut MemorySource::new(FS, channels.clone()).unwrap(),
        1,
        false,
    );
    let parts = run(&mut MemorySource::new(FS, channels).unwrap(), 3, false);
    agree(&one, &parts);
}

/// A 32-bit float WAV of `channels`, written here byte by byte (so that it
/// can hold a NaN).
fn wav(path: &std::path::Path, channels: &[(String, Vec<f64>)]) {
    let (nch, n) = (channels.len() as u32, channels[0].1.len() as u32);
    let mut b = Vec::new();
    b.extend(b"RIFF");
    b.extend((36 + 4 * n * nch).to_le_bytes());
    b.extend(b"WAVEfmt ");
    b.extend(16u32.to_le_bytes());
    b.extend(3u16.to_le_bytes());
    b.extend((nch as u16).to_le_bytes());
    b.extend((FS as u32).to_le_bytes());
    b.extend((FS as u32 * 4 * nch).to_le_bytes());
    b.extend(((4 * nch) as u16).to_le_bytes());
    b.extend(32u16.to_le_bytes());
    b.extend(b"data");
    b.extend((4 * n * nch).to_le_bytes());
    for i in 0..n as usize {
        for (_, c) in channels {
            b.extend((c[i] as f32).to_le_bytes());
        }
    }
    std::fs::write(path, b).unwrap();
}

#[test]
fn stretches_of_a_wav_file_agree_and_a_bad_sample_is_the_one_pass_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("seat.wav");
    let mut channels = record();
    wav(&path, &channels);
    let read = ReadOptions::default();
    let one = run(open(&path, &read).unwrap().as_mut(), 1, true);
    let parts = run(open(&path, &read).unwrap().as_mut(), 3, true);
    agree(&one, &parts);
    // A NaN in the last stretch: the error is the one pass's, sample and all.
    channels[1].1[N - 1000] = f64::NAN;
    wav(&path, &channels);
    let axes = plan_axes(
        &["1".into(), "2".into(), "3".into()],
        Context::Health,
        &AxisChoice::default(),
    )
    .unwrap();
    let error = |threads: usize| {
        let options = EvalOptions {
            threads,
            ..EvalOptions::default()
        };
        let mut source = open(&path, &read).unwrap();
        evaluate(source.as_mut(), &axes, &options, &mut |_, _| {})
            .unwrap_err()
            .to_string()
    };
    let message = error(1);
    assert!(message.contains(&format!("{}", N - 1000 + 1)), "{message}");
    assert_eq!(error(3), message);
}

/// A source already read from goes on from where it is, whatever the
/// threads: the stretches would read it whole.
#[test]
fn a_source_read_from_is_evaluated_from_where_it_is() {
    let channels = record();
    let axes = plan_axes(
        &["x".into(), "y".into(), "z".into()],
        Context::Health,
        &AxisChoice::default(),
    )
    .unwrap();
    let samples = |threads: usize| {
        let mut source = MemorySource::new(FS, channels.clone()).unwrap();
        let mut skipped = vec![Vec::new(); 3];
        assert_eq!(source.read(1000, &mut skipped).unwrap(), 1000);
        let options = EvalOptions {
            threads,
            spectrum: false,
            ..EvalOptions::default()
        };
        let r = evaluate(&mut source, &axes, &options, &mut |_, _| {}).unwrap();
        (r[2].weighted.samples, r[2].weighted.a_w)
    };
    let (one, three) = (samples(1), samples(3));
    assert_eq!(one.0, (N - 1000) as u64);
    assert_eq!(one, three);
}
