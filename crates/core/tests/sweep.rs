//! The sweep's fast path (matrices assembled from affine parts, direct
//! solves eight frequencies at a time) against the general path (every
//! expression evaluated, `undamped_modes` and the modal frequency response),
//! on every preset with springs and on a model that is not affine.

use bodyvib_core::frf::{Spacing, grid};
use bodyvib_core::sweep::{Distribution, Sweep, Vary, parameters_of, variant};
use bodyvib_core::{Model, presets};

fn vary_all(model: &Model, lo: f64, hi: f64) -> Vec<Vary> {
    let mut p = parameters_of(model, false);
    p.extend(parameters_of(model, true));
    p.sort_unstable();
    p.dedup();
    p.into_iter()
        .enumerate()
        .map(|(d, parameter)| Vary::uniform(parameter, lo, hi, d))
        .collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

fn check_against_general(model: &Model, vary: &[Vary], samples: usize) {
    let f = grid(0.3, 20.0, 200, Spacing::Log).unwrap();
    let sweep = Sweep::new(model, vary, 5, &f).unwrap().keep_curves(true);
    for i in 0..samples {
        let fast = sweep.variant(i).unwrap();
        let slow = variant(model, vary, 5, i, &f).unwrap();
        assert_eq!(fast.factors, slow.factors);
        assert_eq!(fast.frequencies_hz.len(), slow.frequencies_hz.len());
        for (a, b) in fast.values.iter().zip(&slow.values) {
            assert!(close(*a, *b, 1e-14), "{i}: value {a} vs {b}");
        }
        // A backward-stable eigen-solution errs in λ = ω² by about ε‖K‖/‖M‖,
        // so relatively by ε (f_max/f)² (seated7-iso5982 spans 0.02 to 270 Hz).
        let top = slow.frequencies_hz.iter().fold(0.0f64, |m, f| m.max(*f));
        for (a, b) in fast.frequencies_hz.iter().zip(&slow.frequencies_hz) {
            let tol = 1e-10 + 100.0 * f64::EPSILON * (top / b).powi(2);
            assert!(close(*a, *b, tol), "{i}: frequency {a} vs {b}");
        }
        assert!(close(fast.peak_hz, slow.peak_hz, 1e-9), "variant {i}");
        assert!(
            close(fast.peak_apparent_mass, slow.peak_apparent_mass, 1e-9),
            "{i}: {} vs {}",
            fast.peak_apparent_mass,
            slow.peak_apparent_mass
        );
        assert_eq!(
            fast.transmissibility_peaks.len(),
            sweep.outputs().len(),
            "variant {i}"
        );
        for (a, b) in fast
            .transmissibility_peaks
            .iter()
            .zip(&slow.transmissibility_peaks)
        {
            assert!(
                close(a.frequency_hz, b.frequency_hz, 1e-9),
                "{i}: {a:?} vs {b:?}"
            );
            assert!(close(a.magnitude, b.magnitude, 1e-9), "{i}: {a:?} vs {b:?}");
        }
        let (a, b) = (fast.curves.unwrap(), slow.curves.unwrap());
        let same = |x: &[f64], y: &[f64]| {
            let top = y.iter().fold(0.0f64, |m, v| m.max(*v));
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| (p - q).abs() <= 1e-9 * top)
        };
        assert!(same(&a.apparent_mass, &b.apparent_mass), "variant {i}");
        assert_eq!(a.outputs.len(), b.outputs.len());
        for (x, y) in a.outputs.iter().zip(&b.outputs) {
            assert!(same(x, y), "variant {i}");
        }
    }
    assert!(
        sweep
            .clone()
            .keep_curves(false)
            .variant(0)
            .unwrap()
            .curves
            .is_none()
    );
}

#[test]
fn the_fast_path_gives_the_general_rows_on_every_preset() {
    for name in [
        "seated7",
        "seated7-multibody",
        "seated-upright",
        "boileau-rakheja-1998",
        "seated7-iso5982",
        "seated7-on-cushion",
        "seated7-on-suspension-seat",
        "ride-quarter-car",
    ] {
        let model = presets::load(name).unwrap();
        let vary = vary_all(&model, 0.5, 1.5);
        assert!(!vary.is_empty(), "{name}");
        let f = grid(0.3, 20.0, 200, Spacing::Log).unwrap();
        assert!(
            Sweep::new(&model, &vary, 5, &f).unwrap().is_affine(),
            "{name} should take the fast path"
        );
        check_against_general(&model, &vary, 40);
    }
}

/// One mass on a spring and damper whose damping is c = 2ζ√(km).
const SDOF: &str = r#"
format = "bodyvib-model/1"
coordinates = [ { name = "z", unit = "m" } ]
inputs = [ { name = "seat", symbol = "u", unit = "m" } ]
inertias = [ { name = "body", value = "m", motion = "z" } ]
elements = [ { name = "spring", stiffness = "k", damping = "c", stretch = "z - u" } ]
outputs = [ { name = "top", unit = "m", motion = "z" } ]
[parameters]
m = 60.0
k = 50000.0
zeta = 0.3
c = "2*zeta*(k*m)^0.5"
"#;

/// A damping defined from the varied stiffness (c = 2ζ√(km)) is not affine
/// in the stiffness factor: the sweep sees it and assembles in full.
#[test]
fn a_model_that_is_not_affine_takes_the_general_path() {
    let model = Model::from_toml(SDOF, "test").unwrap();
    let k = model.parameters.iter().position(|p| p.name == "k").unwrap();
    let vary = vec![Vary::uniform(k, 0.5, 2.0, 0)];
    let f = grid(0.3, 20.0, 200, Spacing::Log).unwrap();
    assert!(!Sweep::new(&model, &vary, 1, &f).unwrap().is_affine());
    check_against_general(&model, &vary, 10);
    // Varying the mass-independent damping ratio instead: c ∝ zeta, affine.
    let zeta = model
        .parameters
        .iter()
        .position(|p| p.name == "zeta")
        .unwrap();
    let vary = vec![Vary::uniform(zeta, 0.5, 2.0, 0)];
    assert!(Sweep::new(&model, &vary, 1, &f).unwrap().is_affine());
    check_against_general(&model, &vary, 10);
    // One mass on a spring and damper: the apparent mass is m·T with T the
    // base-excitation transmissibility, whose peak is at r = ω/ωn =
    // √(√(1 + 8ζ²) − 1)/(2ζ), of T² = (1 + (2ζr)²)/((1 − r²)² + (2ζr)²).
    // The interpolated peaks (of the apparent mass and of the output `top`,
    // which is T) find it between the grid's points, 2.1 % apart.
    let sweep = Sweep::new(&model, &vary, 1, &f).unwrap();
    let fn_hz = (50000.0f64 / 60.0).sqrt() / (2.0 * std::f64::consts::PI);
    let mut worst_grid = 0.0f64;
    for i in 0..10 {
        let row = sweep.variant(i).unwrap();
        let z = row.values[0];
        let r = ((1.0 + 8.0 * z * z).sqrt() - 1.0).sqrt() / (2.0 * z);
        let t = ((1.0 + (2.0 * z * r).powi(2)) / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2)))
            .sqrt();
        assert!(
            close(row.peak_hz, fn_hz * r, 4e-4),
            "ζ {z}: {} vs {}",
            row.peak_hz,
            fn_hz * r
        );
        assert!(close(row.peak_apparent_mass, 60.0 * t, 2e-4), "ζ {z}");
        let top = row.transmissibility_peaks[0];
        assert!(close(top.frequency_hz, fn_hz * r, 4e-4) && close(top.magnitude, t, 2e-4));
        worst_grid = worst_grid.max((top.grid_frequency_hz / (fn_hz * r) - 1.0).abs());
    }
    // The grid's own best points are off by up to half a spacing (1 %), ten
    // times the refined peaks' 4·10⁻⁴ at worst.
    assert!(worst_grid > 4e-3, "{worst_grid}");
}

#[test]
fn a_bad_grid_or_variation_is_a_setup_error() {
    let model = presets::load("seated7").unwrap();
    let err = Sweep::new(&model, &[], 1, &[1.0, -2.0]).unwrap_err();
    assert!(err.to_string().starts_with("sweep: "), "{err}");
    let f = [1.0, 2.0];
    let n = model.parameters.len();
    let err = Sweep::new(&model, &[Vary::uniform(n, 1.0, 1.0, 0)], 1, &f).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!("sweep: the model has no parameter number {n} (it has {n})")
    );
    let k = model
        .parameters
        .iter()
        .position(|p| p.name == "k1z")
        .unwrap();
    for (lo, hi) in [
        (0.0, 1.0),
        (1.2, 0.8),
        (0.5, f64::INFINITY),
        (f64::NAN, 1.0),
    ] {
        let err = Sweep::new(&model, &[Vary::uniform(k, lo, hi, 0)], 1, &f).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "sweep: parameter `k1z`: uniform({lo}, {hi}): the factors must satisfy 0 < LO <= HI"
            )
        );
    }
}

/// Sample mean and variance of column `c` of `rows`.
fn moments(rows: &[Vec<f64>], c: usize) -> (f64, f64) {
    let n = rows.len() as f64;
    let m = rows.iter().map(|r| r[c]).sum::<f64>() / n;
    let v = rows.iter().map(|r| (r[c] - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v)
}

#[test]
fn factors_follow_their_distributions_groups_share_and_correlations_hold() {
    use bodyvib_core::sweep::{Distribution, factors};
    let vary = vec![
        Vary {
            power: 1,
            parameter: 0,
            distribution: Distribution::Normal { mean: 1.0, sd: 0.1 },
            draw: 0,
        },
        Vary {
            power: 1,
            parameter: 1,
            distribution: Distribution::LogNormal {
                mean: 1.0,
                sd: 0.15,
            },
            draw: 1,
        },
        Vary {
            power: 1,
            parameter: 2,
            distribution: Distribution::LogNormal {
                mean: 1.0,
                sd: 0.15,
            },
            draw: 1,
        },
        Vary {
            power: 1,
            parameter: 3,
            distribution: Distribution::TruncNormal {
                mean: 1.0,
                sd: 0.2,
                lo: 0.9,
                hi: 1.5,
            },
            draw: 2,
        },
        Vary::uniform(4, 0.5, 1.5, 3),
    ];
    let n = 200_000;
    let rows: Vec<Vec<f64>> = (0..n).map(|i| factors(&vary, 11, i, None)).collect();
    // The closed forms, within about four standard errors.
    let (m, v) = moments(&rows, 0);
    assert!(
        (m - 1.0).abs() < 1e-3 && (v / 0.01 - 1.0).abs() < 0.015,
        "normal {m} {v}"
    );
    let (m, v) = moments(&rows, 1);
    assert!(
        (m - 1.0).abs() < 1.5e-3 && (v / 0.0225 - 1.0).abs() < 0.03,
        "lognormal {m} {v}"
    );
    // A group: one factor for both.
    assert!(rows.iter().all(|r| r[1] == r[2]));
    // Truncated normal: in [0.9, 1.5], with mean μ + σ(φ(α) − φ(β))/(Φ(β) − Φ(α)):
    // α = −0.5, β = 2.5: φ(α) = 0.352065, φ(β) = 0.017528, Φ(β) − Φ(α) = 0.685253.
    let want = 1.0 + 0.2 * (0.352_065_3 - 0.017_528_3) / 0.685_253_0;
    let (m, _) = moments(&rows, 3);
    assert!(rows.iter().all(|r| (0.9..=1.5).contains(&r[3])));
    assert!((m - want).abs() < 1.5e-3, "truncnormal {m} against {want}");
    // Uniform through the normal deviate: variance (hi − lo)²/12.
    let (m, v) = moments(&rows, 4);
    assert!(
        (m - 1.0).abs() < 3e-3 && (v * 12.0 - 1.0).abs() < 0.02,
        "uniform {m} {v}"
    );

    // Correlated draws: normal marginals keep the deviates' correlation.
    let corr = [1.0, 0.6, 0.6, 1.0];
    let l = bodyvib_core::sweep::distribution::cholesky(&corr, 2).unwrap();
    let two = vec![
        Vary {
            power: 1,
            parameter: 0,
            distribution: Distribution::Normal { mean: 1.0, sd: 0.1 },
            draw: 0,
        },
        Vary {
            power: 1,
            parameter: 1,
            distribution: Distribution::Normal { mean: 2.0, sd: 0.2 },
            draw: 1,
        },
    ];
    let rows: Vec<Vec<f64>> = (0..n).map(|i| factors(&two, 3, i, Some(&l))).collect();
    let ((m0, v0), (m1, v1)) = (moments(&rows, 0), moments(&rows, 1));
    let cov = rows.iter().map(|r| (r[0] - m0) * (r[1] - m1)).sum::<f64>() / (n as f64 - 1.0);
    let rho = cov / (v0 * v1).sqrt();
    assert!((rho - 0.6).abs() < 6e-3, "correlation {rho}");
    assert!((m1 - 2.0).abs() < 2e-3 && (v1 / 0.04 - 1.0).abs() < 0.02);
    // Not a correlation matrix.
    for (m, words) in [
        (vec![1.0, 0.5, 0.4, 1.0], "not symmetric"),
        (vec![1.0, 1.2, 1.2, 1.0], "outside [-1, 1]"),
        (vec![2.0, 0.0, 0.0, 1.0], "not 1"),
        (vec![1.0, 1.0, 1.0, 1.0], "not positive definite"),
        (vec![1.0], "give an 2×2 matrix"),
    ] {
        let e = bodyvib_core::sweep::distribution::cholesky(&m, 2).unwrap_err();
        assert!(e.contains(words), "{m:?}: {e}");
    }
}

/// A parameter varied by two draws, one squared (an inertia under a
/// person's mass and stature ratios μ and λ: × μλ²): the factors multiply,
/// the fast path takes it and gives the general path's rows.
#[test]
fn a_parameter_varied_by_two_draws_multiplies_their_factors() {
    let model = presets::load("seated7").unwrap();
    let at = |n: &str| model.parameters.iter().position(|p| p.name == n).unwrap();
    let mu = Distribution::Normal { mean: 1.0, sd: 0.1 };
    let la = Distribution::Uniform { lo: 0.95, hi: 1.05 };
    let vary = vec![
        Vary {
            parameter: at("m3"),
            distribution: mu,
            draw: 0,
            power: 1,
        },
        Vary {
            parameter: at("I3"),
            distribution: mu,
            draw: 0,
            power: 1,
        },
        Vary {
            parameter: at("I3"),
            distribution: la,
            draw: 1,
            power: 2,
        },
        Vary {
            parameter: at("l3"),
            distribution: la,
            draw: 1,
            power: 1,
        },
    ];
    let f = grid(0.3, 20.0, 200, Spacing::Log).unwrap();
    let sweep = Sweep::new(&model, &vary, 3, &f).unwrap();
    assert!(sweep.is_affine());
    for i in 0..20 {
        let row = sweep.variant(i).unwrap();
        let (m, l) = (row.factors[0], row.factors[3]);
        assert_eq!(row.factors[1], m);
        assert!((row.factors[2] - l * l).abs() <= 1e-15);
        // Both I3 columns hold its one value, 1.28 μ λ².
        assert!(close(row.values[1], 1.28 * m * l * l, 1e-14));
        assert_eq!(row.values[1], row.values[2]);
    }
    check_against_general(&model, &vary, 20);
}

/// One mass on a spring and damper under a flat unit input PSD: the
/// integral of the output's |T|² over 0.5–20 Hz from the sweep's quadrature
/// (the trapezoid rule on 2001 points) against the closed form of
/// T² = (1 + (2ζr)²)/((1 − r²)² + (2ζr)²) integrated on 200 001 points, on
/// the general path (k varied, c = 2ζ√(km)) and the affine one (ζ varied).
#[test]
fn quadrature_integrals_match_the_closed_form_on_both_paths() {
    let model = Model::from_toml(SDOF, "test").unwrap();
    let trapezoid = |a: f64, b: f64, n: usize| -> (Vec<f64>, Vec<f64>) {
        let h = (b - a) / n as f64;
        let f = (0..=n).map(|i| a + h * i as f64).collect();
        let w = (0..=n)
            .map(|i| if i == 0 || i == n { h / 2.0 } else { h })
            .collect();
        (f, w)
    };
    let (f, w) = trapezoid(0.5, 20.0, 2000);
    let q = bodyvib_core::sweep::Quadrature {
        frequency_hz: f,
        integrals: vec![bodyvib_core::sweep::Integral {
            output: 0,
            weights: w,
        }],
    };
    let closed = |k: f64, zeta: f64| -> f64 {
        let fn_hz = (k / 60.0).sqrt() / (2.0 * std::f64::consts::PI);
        let (f, w) = trapezoid(0.5, 20.0, 200_000);
        f.iter()
            .zip(&w)
            .map(|(f, w)| {
                let r = f / fn_hz;
                let d = (2.0 * zeta * r).powi(2);
                w * (1.0 + d) / ((1.0 - r * r).powi(2) + d)
            })
            .sum::<f64>()
            .sqrt()
    };
    let grid = [1.0, 2.0, 4.0];
    for (name, affine) in [("k", false), ("zeta", true)] {
        let p = model
            .parameters
            .iter()
            .position(|p| p.name == name)
            .unwrap();
        let vary = [Vary::uniform(p, 0.5, 2.0, 0)];
        let sweep = Sweep::new(&model, &vary, 1, &grid)
            .unwrap()
            .with_quadrature(q.clone())
            .unwrap();
        assert_eq!(sweep.is_affine(), affine);
        for i in 0..8 {
            let v = sweep.variant(i).unwrap();
            let (k, zeta) = if affine {
                (50000.0, v.values[0])
            } else {
                (v.values[0], 0.3)
            };
            let want = closed(k, zeta);
            assert!(
                close(v.integrals[0], want, 1e-5),
                "{name} {i}: {} vs {want}",
                v.integrals[0]
            );
        }
    }
}

#[test]
fn a_quadrature_that_does_not_fit_is_refused() {
    let model = presets::load("seated7").unwrap();
    let k = model
        .parameters
        .iter()
        .position(|p| p.name == "k1z")
        .unwrap();
    let sweep = Sweep::new(&model, &[Vary::uniform(k, 0.9, 1.1, 0)], 1, &[1.0, 2.0]).unwrap();
    let outputs = sweep.outputs().len();
    let q = |f: Vec<f64>, output: usize, weights: Vec<f64>| bodyvib_core::sweep::Quadrature {
        frequency_hz: f,
        integrals: vec![bodyvib_core::sweep::Integral { output, weights }],
    };
    for (quadrature, why) in [
        (
            q(vec![1.0, 2.0], outputs, vec![1.0, 1.0]),
            format!("integral 0: output {outputs} but the model has {outputs}"),
        ),
        (
            q(vec![1.0, 2.0], 0, vec![1.0]),
            "integral 0: 1 weights for 2 frequencies".to_string(),
        ),
        (
            q(vec![1.0, 2.0], 0, vec![1.0, -1.0]),
            "integral 0: weight -1 (each must be finite and ≥ 0)".to_string(),
        ),
    ] {
        let err = sweep.clone().with_quadrature(quadrature).unwrap_err();
        assert_eq!(err.to_string(), format!("sweep: quadrature: {why}"));
    }
    let err = sweep
        .clone()
        .with_quadrature(q(vec![1.0, -2.0], 0, vec![1.0, 1.0]))
        .unwrap_err();
    assert!(err.to_string().starts_with("sweep: quadrature: "), "{err}");
}

#[test]
fn percentiles_are_checked() {
    use bodyvib_core::sweep::band_table::check_percentiles;
    let why = |p: &[f64]| check_percentiles(p).unwrap_err().to_string();
    assert_eq!(why(&[]), "give 1 to 99 percentiles");
    assert_eq!(why(&[1.0; 100]), "give 1 to 99 percentiles");
    assert_eq!(why(&[5.0, f64::NAN]), "NaN is not a percentile in [0, 100]");
    assert_eq!(why(&[-1.0]), "-1 is not a percentile in [0, 100]");
    assert_eq!(why(&[50.0, 50.0]), "50 is given twice");
    assert!(check_percentiles(&[0.0, 2.5, 100.0]).is_ok());
}

/// A person's stature scales lengths by λ and inertias and rotational
/// springs by λ², so it is not affine; under similitude every entry is a
/// power of λ times its value (a congruence), which the fast path applies
/// after the other draws' parts. With body mass, stature and a seat spring
/// drawn at once, the fast path gives the general path's rows, on seated7
/// and on the occupant of the suspension seat.
#[test]
fn a_stature_draw_takes_the_fast_path_as_a_congruence() {
    use bodyvib_core::scaling::{People, Person, Quantity};
    for (name, k) in [
        ("seated7", "k1z"),
        ("seated7-on-suspension-seat", "occupant.k1z"),
    ] {
        let mut model = presets::load(name).unwrap();
        let part = (name != "seated7").then_some("occupant");
        let from = Person {
            body_mass_kg: Some(75.0),
            stature_m: Some(1.75),
        };
        let people = People::new(&mut model, part, from, true).unwrap();
        let (mut vary, _) = people
            .draw(
                Quantity::Stature,
                Distribution::Normal {
                    mean: 1.75,
                    sd: 0.07,
                },
                0,
                0,
            )
            .unwrap();
        let (mass, _) = people
            .draw(
                Quantity::BodyMass,
                Distribution::Normal {
                    mean: 75.0,
                    sd: 12.0,
                },
                1,
                vary.len(),
            )
            .unwrap();
        vary.extend(mass);
        let p = model.lift_parameter(k).unwrap();
        vary.push(Vary::uniform(p, 0.7, 1.3, 2));
        let f = grid(0.3, 20.0, 200, Spacing::Log).unwrap();
        assert!(
            Sweep::new(&model, &vary, 5, &f).unwrap().is_affine(),
            "{name}"
        );
        check_against_general(&model, &vary, 40);
    }
}
