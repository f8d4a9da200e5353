//! Evaluation quantities against closed forms and statistics, and the
//! streaming pass against whole-record computation.

use bodyvib_exposure::context::Context;
use bodyvib_exposure::evaluate::{AxisChoice, EvalOptions, evaluate, plan_axes};
use bodyvib_exposure::metrics::Metrics;
use bodyvib_exposure::record::MemorySource;
use bodyvib_exposure::{Weighting, WeightingFilter};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// A steady sine: VDV = (3/8)^¼·A·T^¼ = 1.5^¼·a_w·T^¼ since a_w = A/√2.
#[test]
fn vdv_of_a_sine() {
    let fs = 1000.0;
    let (amp, f, secs) = (1.7, 3.3, 600.0);
    let x: Vec<f64> = (0..(fs * secs) as usize)
        .map(|i| amp * (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin())
        .collect();
    let mut m = Metrics::new(fs, 1.0);
    m.push(&x);
    let s = m.summary();
    assert!((s.a_w - amp / 2f64.sqrt()).abs() < 1e-4 * amp);
    let expected = 1.5f64.powf(0.25) * s.a_w * secs.powf(0.25);
    assert!(
        (s.vdv / expected - 1.0).abs() < 1e-4,
        "{} vs {expected}",
        s.vdv
    );
    assert!((s.vdv_ratio - 1.5f64.powf(0.25)).abs() < 1e-4);
    assert!((s.crest_factor - 2f64.sqrt()).abs() < 1e-3);
    // Over a window of τ the mean of sin²(ωt) peaks at ½ + |sin ωτ|/(2ωτ):
    // MTVV/a_w = √(1 + |sin ωτ|/(ωτ)) = 1.0227 for 3.3 Hz and τ = 1 s.
    let wt = 2.0 * std::f64::consts::PI * f * 1.0;
    let ratio = (1.0 + wt.sin().abs() / wt).sqrt();
    assert!(
        (s.mtvv / s.a_w - ratio).abs() < 1e-3,
        "{} vs {ratio}",
        s.mtvv / s.a_w
    );
}

/// Gaussian samples: E[a⁴] = 3 E[a²]², so VDV = 3^¼·a_w·T^¼. With n = 10⁶
/// independent samples the kurtosis estimate has a relative standard error
/// of √(96/n)/3 ≈ 0.33 %, so VDV (its fourth root) 0.08 %: we allow 0.5 %
/// (six standard errors).
#[test]
fn vdv_of_gaussian_noise() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(2631);
    let normal = Normal::new(0.0, 0.8).unwrap();
    let fs = 1000.0;
    let x: Vec<f64> = (0..1_000_000).map(|_| normal.sample(&mut rng)).collect();
    let mut m = Metrics::new(fs, 1.0);
    m.push(&x);
    let s = m.summary();
    let expected = 3f64.powf(0.25) * s.a_w * s.duration_s.powf(0.25);
    assert!(
        (s.vdv / expected - 1.0).abs() < 0.005,
        "{} vs {expected}",
        s.vdv
    );
    assert!((s.a_w / 0.8 - 1.0).abs() < 0.005);
}

fn noise(seed: u64, n: usize, fs: f64) -> Vec<f64> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let normal = Normal::new(0.0, 1.0).unwrap();
    // Some low-frequency content too, so every band has energy.
    (0..n)
        .map(|i| {
            normal.sample(&mut rng) + 2.0 * (2.0 * std::f64::consts::PI * 0.7 * i as f64 / fs).sin()
        })
        .collect()
}

/// One pass over blocks of any size gives the same numbers as filtering the
/// whole record at once and applying the definitions to it.
#[test]
fn streaming_equals_whole_record() {
    let fs = 400.0;
    let x = noise(7, 120 * 400, fs);
    // Whole record: filter all, then the definitions directly.
    let mut y = Vec::new();
    let mut f = WeightingFilter::new(Weighting::Wk, fs).unwrap();
    f.process(&x, &mut y);
    f.finish(&mut y);
    let t = x.len() as f64 / fs;
    let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
    let vdv = (y.iter().map(|v| v.powi(4)).sum::<f64>() / fs).powf(0.25);
    let win = fs as usize;
    let mtvv = (0..y.len())
        .map(|i| {
            y[i.saturating_sub(win - 1)..=i]
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                / win as f64
        })
        .fold(0.0, f64::max)
        .sqrt();
    let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let channels = vec![("z".to_string(), x.clone())];
    let axes = plan_axes(&["z".to_string()], Context::Health, &AxisChoice::default()).unwrap();
    for block in [1usize, 977, 65536] {
        let mut src = MemorySource::new(fs, channels.clone()).unwrap();
        let options = EvalOptions {
            block,
            spectrum: false,
            ..EvalOptions::default()
        };
        let r = evaluate(&mut src, &axes, &options, &mut |_, _| {}).unwrap();
        let s = &r[0].weighted;
        assert!((s.a_w / rms - 1.0).abs() < 1e-12, "block {block}");
        assert!((s.vdv / vdv - 1.0).abs() < 1e-12);
        assert!((s.mtvv / mtvv - 1.0).abs() < 1e-9);
        // Blocks of the filter's sixteen samples fall differently: rounding.
        assert!((s.peak / peak - 1.0).abs() < 1e-12, "block {block}");
        assert!((s.duration_s - t).abs() < 1e-9);
    }
}

/// The weighted band spectrum adds up to the weighted r.m.s. (Parseval),
/// within what lies outside the bands and the filter's 0.1 % accuracy.
#[test]
fn band_spectrum_adds_up() {
    let fs = 1000.0;
    let x = noise(11, 600 * 1000, fs);
    let mut src = MemorySource::new(fs, vec![("z".to_string(), x)]).unwrap();
    let axes = plan_axes(&["z".to_string()], Context::Health, &AxisChoice::default()).unwrap();
    let r = evaluate(&mut src, &axes, &EvalOptions::default(), &mut |_, _| {}).unwrap();
    let a = &r[0];
    let weighted: f64 = a
        .spectrum
        .iter()
        .map(|b| b.weighted_rms.powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        (weighted / a.weighted.a_w - 1.0).abs() < 0.02,
        "{weighted} vs {}",
        a.weighted.a_w
    );
    assert_eq!(a.spectrum.first().unwrap().nominal_hz, 0.1);
    assert_eq!(a.spectrum.last().unwrap().nominal_hz, 400.0);
}

/// `evaluate_signal`: one signal in memory as an axis of a context, the same
/// as a record of it; and its refusals.
#[test]
fn evaluate_signal_equals_the_record_path_and_refuses_what_it_cannot_weight() {
    use bodyvib_exposure::context::Context;
    use bodyvib_exposure::evaluate::{AxisSpec, EvalOptions, evaluate};
    use bodyvib_exposure::record::MemorySource;
    use bodyvib_exposure::signal::{Axis, evaluate_signal};
    use bodyvib_exposure::{ExposureError, Weighting};
    let fs = 500.0;
    let x: Vec<f64> = (0..20_000)
        .map(|k| (k as f64 * 0.07).sin() + 0.2 * (k as f64 * 0.31).cos())
        .collect();
    let z = evaluate_signal(fs, &x, Axis::X, Context::Health).unwrap();
    assert_eq!((z.weighting, z.k), (Weighting::Wd, 1.4));
    let mut src = MemorySource::new(fs, vec![("a".into(), x.clone())]).unwrap();
    let spec = AxisSpec {
        channel: 0,
        axis: "x".into(),
        weighting: Weighting::Wd,
        k: 1.4,
    };
    let options = EvalOptions {
        spectrum: false,
        ..EvalOptions::default()
    };
    let r = evaluate(&mut src, &[spec], &options, &mut |_, _| {}).unwrap();
    assert_eq!(r[0].weighted, z.weighted);
    let e = evaluate_signal(fs, &x, Axis::Rx, Context::Health).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the health context has no axis rx (it has x, y, z)"
    );
    assert!(matches!(
        evaluate_signal(fs, &[], Axis::Z, Context::Health),
        Err(ExposureError::Empty)
    ));
    let e = evaluate_signal(fs, &[0.0, f64::NAN], Axis::Z, Context::Health).unwrap_err();
    assert!(
        matches!(e, ExposureError::NotFinite { sample: 1, .. }),
        "{e}"
    );
    let e = evaluate_signal(-1.0, &x, Axis::Z, Context::Health).unwrap_err();
    assert_eq!(
        e.to_string(),
        "sampling rate -1 Hz is not positive and finite"
    );
}
