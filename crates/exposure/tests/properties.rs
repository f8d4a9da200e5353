//! Invariants of the weighting filters and the evaluation quantities on
//! random signals (proptest).

use bodyvib_exposure::metrics::Metrics;
use bodyvib_exposure::{Weighting, WeightingFilter};
use proptest::prelude::*;

fn weighting() -> impl Strategy<Value = Weighting> {
    prop::sample::select(Weighting::ALL.to_vec())
}

fn filter(w: Weighting, fs: f64, x: &[f64]) -> Vec<f64> {
    let mut f = WeightingFilter::new(w, fs).unwrap();
    let mut y = Vec::new();
    f.process(x, &mut y);
    f.finish(&mut y);
    y
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Linear: W(a x + b y) = a W(x) + b W(y), to rounding.
    #[test]
    fn weighting_filters_are_linear(
        w in weighting(),
        ratio in 2.0f64..40.0,
        x in prop::collection::vec(-10.0f64..10.0, 50..400),
        a in -3.0f64..3.0,
        b in -3.0f64..3.0,
    ) {
        let fs = ratio * w.parameters().f2;
        let y: Vec<f64> = x.iter().rev().copied().collect();
        let mix: Vec<f64> = x.iter().zip(&y).map(|(p, q)| a * p + b * q).collect();
        let (wx, wy, wm) = (filter(w, fs, &x), filter(w, fs, &y), filter(w, fs, &mix));
        let scale = wm.iter().chain(&wx).chain(&wy).fold(1e-12f64, |m, v| m.max(v.abs()));
        for i in 0..x.len() {
            prop_assert!((wm[i] - (a * wx[i] + b * wy[i])).abs() <= 1e-9 * scale * (1.0 + a.abs() + b.abs()));
        }
    }

    /// Bounds that hold for any signal: peak ≥ MTVV and peak ≥ a_w (a mean
    /// square never exceeds the largest square), crest ≥ 1, and
    /// VDV/(a_w T^¼) ≥ 1 (mean a⁴ ≥ (mean a²)²); all scale with |c|.
    #[test]
    fn metric_bounds_and_homogeneity(
        x in prop::collection::vec(-50.0f64..50.0, 1..3000),
        c in -5.0f64..5.0,
        tau in prop::sample::select(vec![0.125, 1.0]),
    ) {
        let fs = 200.0;
        let mut m = Metrics::new(fs, tau);
        m.push(&x);
        let s = m.summary();
        let eps = 1e-9 * (1.0 + s.peak);
        prop_assert!(s.peak + eps >= s.mtvv && s.peak + eps >= s.a_w && s.peak + eps >= s.mtvv_exponential);
        if s.a_w > 1e-9 {
            prop_assert!(s.crest_factor >= 1.0 - 1e-12);
            prop_assert!(s.vdv_ratio >= 1.0 - 1e-9);
        }
        let scaled: Vec<f64> = x.iter().map(|v| c * v).collect();
        let mut mc = Metrics::new(fs, tau);
        mc.push(&scaled);
        let t = mc.summary();
        let k = c.abs();
        for (p, q) in [(t.a_w, s.a_w), (t.vdv, s.vdv), (t.mtvv, s.mtvv), (t.peak, s.peak), (t.msdv, s.msdv)] {
            prop_assert!((p - k * q).abs() <= 1e-9 * (1.0 + k * q));
        }
    }

    /// Any split of a record into blocks gives the same output, to
    /// rounding: the cascade runs sixteen samples at a time where a block
    /// has them, and sample by sample otherwise.
    #[test]
    fn blocks_do_not_matter(
        w in weighting(),
        x in prop::collection::vec(-1.0f64..1.0, 1..600),
        cut in 0usize..600,
    ) {
        let fs = 12.0 * w.parameters().f2;
        let whole = filter(w, fs, &x);
        let cut = cut.min(x.len());
        let mut f = WeightingFilter::new(w, fs).unwrap();
        let mut y = Vec::new();
        f.process(&x[..cut], &mut y);
        f.process(&x[cut..], &mut y);
        f.finish(&mut y);
        prop_assert_eq!(whole.len(), y.len());
        let scale = whole.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
        for (a, b) in whole.iter().zip(&y) {
            prop_assert!((a - b).abs() <= 1e-10 * scale, "{} vs {}", a, b);
        }
    }
}
