//! Synthetic recovery: curves computed from a model with known factors are
//! fitted back from the model's own values, noise-free, to 10⁻⁶.

use bodyvib_core::fit::lm::Options;
use bodyvib_core::fit::{Curve, FitError, Free, Problem, Quantity, fit};
use bodyvib_core::frf::{Excitation, Spacing, frequency_response, grid, polar_deg};
use bodyvib_core::model::Model;

fn curves_at(
    model: &Model,
    names: &[&str],
    factors: &[f64],
    output: &str,
    phase: bool,
) -> Vec<Curve> {
    let mut at = vec![1.0; model.parameters.len()];
    for (n, f) in names.iter().zip(factors) {
        at[model.parameters.iter().position(|p| p.name == *n).unwrap()] = *f;
    }
    let sys = model
        .assemble_with(&model.parameter_values_scaled(&at).unwrap())
        .unwrap();
    let f = grid(0.5, 20.0, 40, Spacing::Log).unwrap();
    let r = frequency_response(&sys, &Excitation::All, &f).unwrap();
    let (am, am_phase): (Vec<f64>, Vec<f64>) =
        r.apparent_mass().iter().map(|z| polar_deg(*z)).unzip();
    let o = r.outputs.iter().find(|o| o.name == output).unwrap();
    let t: Vec<f64> = o.values.iter().map(|z| z.norm()).collect();
    vec![
        Curve {
            quantity: Quantity::ApparentMass,
            frequency_hz: f.clone(),
            magnitude: am,
            phase_deg: phase.then_some(am_phase),
            weight: vec![1.0; f.len()],
            standard_deviations: false,
        },
        Curve {
            quantity: Quantity::Output(output.to_string()),
            frequency_hz: f.clone(),
            magnitude: t,
            phase_deg: None,
            weight: vec![1.0; f.len()],
            standard_deviations: false,
        },
    ]
}

fn free(names: &[&str]) -> Vec<Free> {
    names
        .iter()
        .map(|n| Free {
            name: n.to_string(),
            lower: 0.2,
            upper: 5.0,
        })
        .collect()
}

#[test]
fn recovers_known_factors_without_noise() {
    for (preset, names, truth, output, phase) in [
        (
            "seated7",
            vec!["k1z", "c1z", "m2", "kt2"],
            vec![1.25, 0.7, 1.1, 0.85],
            "head_vertical",
            true,
        ),
        (
            "seated7",
            vec!["k1z", "c1z", "m2"],
            vec![1.3, 1.4, 0.9],
            "head_vertical",
            false,
        ),
        (
            "seated7-on-cushion",
            vec!["kc", "cc"],
            vec![0.6, 1.5],
            "occupant.head_vertical",
            true,
        ),
    ] {
        let model = bodyvib_core::presets::load(preset).unwrap();
        let curves = curves_at(&model, &names, &truth, output, phase);
        let start = vec![1.0; names.len()];
        let out = fit(
            &model,
            &curves,
            &free(&names),
            &start,
            &Excitation::All,
            &Options::default(),
        )
        .unwrap();
        assert!(out.converged, "{preset}: {out:?}");
        for ((n, got), want) in names.iter().zip(&out.factors).zip(&truth) {
            assert!(
                (got / want - 1.0).abs() < 1e-6,
                "{preset} {n}: {got} against {want}"
            );
        }
        assert!(out.residual_rms < 1e-8, "{preset}: {}", out.residual_rms);
        // Without noise the data pin the factors down: tiny standard
        // errors, and a correlation matrix with a unit diagonal.
        for (se, x) in out.std_error.iter().zip(&out.factors) {
            assert!(se.is_some_and(|se| se < 1e-6 * x), "{preset}: {se:?}");
        }
        for (i, row) in out.correlation.iter().enumerate() {
            assert!((row[i] - 1.0).abs() < 1e-9 && row.iter().all(|c| c.abs() <= 1.0 + 1e-9));
        }
    }
}

#[test]
fn bad_inputs_are_refused() {
    let model = bodyvib_core::presets::load("seated7").unwrap();
    let curves = curves_at(&model, &["k1z"], &[1.0], "head_vertical", false);
    let opts = Options::default();
    let bounds = [Free {
        name: "k1z".into(),
        lower: 2.0,
        upper: 1.0,
    }];
    assert_eq!(
        fit(&model, &curves, &bounds, &[1.0], &Excitation::All, &opts)
            .unwrap_err()
            .to_string(),
        "`k1z`: the bounds must be 0 < LO <= HI, finite (got 2..1)"
    );
    let mut nan = curves.clone();
    nan[0].magnitude[3] = f64::NAN;
    assert_eq!(
        fit(
            &model,
            &nan,
            &free(&["k1z"]),
            &[1.0],
            &Excitation::All,
            &opts
        )
        .unwrap_err()
        .to_string(),
        "curve 1: a magnitude or weight that is not positive and finite"
    );
    let mut other = curves.clone();
    other[1].quantity = Quantity::Output("knee".into());
    assert_eq!(
        fit(
            &model,
            &other,
            &free(&["k1z"]),
            &[1.0],
            &Excitation::All,
            &opts
        )
        .unwrap_err(),
        FitError::UnknownOutput("knee".into())
    );
    let few = vec![Curve {
        frequency_hz: vec![4.0],
        magnitude: vec![60.0],
        phase_deg: None,
        weight: vec![1.0],
        standard_deviations: false,
        quantity: Quantity::ApparentMass,
    }];
    assert_eq!(
        fit(
            &model,
            &few,
            &free(&["k1z", "c1z"]),
            &[1.0, 1.0],
            &Excitation::All,
            &opts
        )
        .unwrap_err()
        .to_string(),
        "1 residuals cannot determine 2 free parameters"
    );
    let unknown = fit(
        &model,
        &curves,
        &free(&["k9"]),
        &[1.0],
        &Excitation::All,
        &opts,
    )
    .unwrap_err();
    assert_eq!(unknown.to_string(), "no parameter `k9` in the model");
}

/// With noise, the 95 % intervals (±1.96 standard errors) hold the true
/// factors in about 95 % of repeated data sets. 2 % log-normal noise on
/// the magnitudes of the apparent mass and the head transmissibility,
/// 60 seeds, three factors: 180 intervals. The count of misses is
/// binomial(180, 0.05), mean 9, standard deviation 2.9; accepted between
/// 1 and 20 (about ±3.8 σ), which a gross error in the standard errors
/// (a factor of 2 either way gives ~0 or ~58 misses) cannot pass.
#[test]
fn intervals_cover_the_truth_about_95_percent_of_the_time() {
    use rand::{SeedableRng, rngs::StdRng};
    use rand_distr::{Distribution, Normal};
    let model = bodyvib_core::presets::load("seated7").unwrap();
    let names = ["k1z", "c1z", "m2"];
    let truth = [1.2, 0.8, 1.1];
    let clean = curves_at(&model, &names, &truth, "head_vertical", false);
    let noise = Normal::new(0.0, 0.02).unwrap();
    let mut misses = 0;
    for seed in 0..60u64 {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut curves = clean.clone();
        for c in &mut curves {
            for m in &mut c.magnitude {
                *m *= f64::exp(noise.sample(&mut rng));
            }
        }
        let out = fit(
            &model,
            &curves,
            &free(&names),
            &[1.0; 3],
            &Excitation::All,
            &Options::default(),
        )
        .unwrap();
        assert!(
            out.converged,
            "seed {seed}: {} iterations, {} evaluations, cost {}, x {:?}",
            out.iterations, out.evaluations, out.cost, out.factors
        );
        for ((x, se), t) in out.factors.iter().zip(&out.std_error).zip(&truth) {
            let se = se.expect("identifiable");
            if (x - t).abs() > 1.96 * se {
                misses += 1;
            }
        }
    }
    eprintln!("{misses} of 180 intervals missed the truth");
    assert!(
        (1..=20).contains(&misses),
        "{misses} of 180 intervals missed the truth"
    );
}

#[test]
fn the_best_of_several_starts_is_kept() {
    use bodyvib_core::fit::starts::{fit_from, latin_hypercube};
    let model = bodyvib_core::presets::load("seated7").unwrap();
    let names = ["k1z", "m2", "kt2"];
    let truth = [2.5, 0.6, 1.8];
    let curves = curves_at(&model, &names, &truth, "head_vertical", true);
    let bounds: Vec<Free> = names
        .iter()
        .map(|n| Free {
            name: n.to_string(),
            lower: 0.25,
            upper: 4.0,
        })
        .collect();
    let starts = latin_hypercube(&bounds, 6, 11);
    let problem = Problem::new(&model, &curves, &bounds, &Excitation::All).unwrap();
    let out = fit_from(&problem, &starts, &Options::default()).unwrap();
    assert_eq!(out.fits.len(), 6);
    let best = out.fits[out.best].as_ref().unwrap();
    for f in out.fits.iter().flatten() {
        assert!(best.cost <= f.cost || !f.converged);
    }
    for ((n, got), want) in names.iter().zip(&best.factors).zip(&truth) {
        assert!((got / want - 1.0).abs() < 1e-6, "{n}: {got} against {want}");
    }
}

#[test]
fn warnings_say_what_the_data_leave_open() {
    use rand::{SeedableRng, rngs::StdRng};
    use rand_distr::{Distribution, Normal};
    let model = bodyvib_core::presets::load("seated7").unwrap();
    let names = ["k1z", "c1z", "m2"];
    let truth = [1.2, 0.8, 1.1];
    let clean = curves_at(&model, &names, &truth, "head_vertical", false);
    let bounds = free(&names);
    let opts = Options::default();
    let out = fit(&model, &clean, &bounds, &[1.0; 3], &Excitation::All, &opts).unwrap();
    assert_eq!(out.warnings(&bounds), Vec::<String>::new());
    // The seat's damping (47 N·s/m) barely shows in magnitudes: with 2 %
    // noise it can run to its bound, and the fit says so.
    let noise = Normal::new(0.0, 0.02).unwrap();
    let mut rng = StdRng::seed_from_u64(4);
    let mut noisy = clean.clone();
    for c in &mut noisy {
        for m in &mut c.magnitude {
            *m *= f64::exp(noise.sample(&mut rng));
        }
    }
    let out = fit(&model, &noisy, &bounds, &[1.0; 3], &Excitation::All, &opts).unwrap();
    let w = out.warnings(&bounds);
    assert!(
        w.iter()
            .any(|w| w.starts_with("`c1z` is on its lower bound")),
        "{w:?}"
    );
    // Leaving it at the model's value, the others fit without a warning.
    let few = free(&["k1z", "m2"]);
    let out = fit(&model, &noisy, &few, &[1.0; 2], &Excitation::All, &opts).unwrap();
    assert!(out.warnings(&few).is_empty(), "{:?}", out.warnings(&few));
}
