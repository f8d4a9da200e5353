//! a_w and SEAT per sweep variant against the 4000-point trapezoid rule of
//! `predicted_a_w` on each variant's own system (a second method), on both
//! sweep paths.

use bodyvib_ride::core::sweep::{Distribution, Sweep, Vary};
use bodyvib_ride::population::Exposure;
use bodyvib_ride::prelude::*;

/// Uniform factors on `names` (an attached model's lifted into the model).
fn vary(model: &mut Model, names: &[&str]) -> Vec<Vary> {
    names
        .iter()
        .enumerate()
        .map(|(draw, n)| Vary {
            parameter: match model.parameters.iter().position(|p| p.name == *n) {
                Some(i) => i,
                None => model.lift_parameter(n).unwrap(),
            },
            distribution: Distribution::Uniform { lo: 0.6, hi: 1.4 },
            draw,
            power: 1,
        })
        .collect()
}

/// The variant's system: the model with its parameters scaled by the factors.
fn system_of(model: &Model, vary: &[Vary], factors: &[f64]) -> System {
    let mut scale = vec![1.0; model.parameters.len()];
    for (v, f) in vary.iter().zip(factors) {
        scale[v.parameter] *= f;
    }
    let values = model.parameter_values_scaled(&scale).unwrap();
    model.assemble_with(&values).unwrap()
}

fn check(preset_name: &str, names: &[&str], psd: &Psd, input: &str) {
    let mut model = preset(preset_name).unwrap();
    let vary = vary(&mut model, names);
    let base = model.assemble().unwrap();
    let e = Exposure::new(&base, psd, None);
    let grid: Vec<f64> = (0..50).map(|i| 0.5 * 1.08f64.powi(i)).collect();
    let sweep = Sweep::new(&model, &vary, 3, &grid)
        .unwrap()
        .with_quadrature(e.quadrature.clone())
        .unwrap();
    let floor = predicted_a_w(&base, input, None, Weighting::Wk, psd).unwrap();
    assert!(
        (e.input_a_w / floor - 1.0).abs() < 1e-5,
        "{} {floor}",
        e.input_a_w
    );
    for i in 0..6 {
        let v = sweep.variant(i).unwrap();
        let sys = system_of(&model, &vary, &v.factors);
        let seats = e.seat(&v.integrals);
        for ((c, a_w), seat) in e.columns.iter().zip(&v.integrals).zip(&seats) {
            let want = predicted_a_w(&sys, input, Some(&c.output), c.weighting, psd).unwrap();
            assert!(
                (a_w / want - 1.0).abs() < 1e-5,
                "{preset_name} variant {i} {}: {a_w} against {want}",
                c.output
            );
            assert_eq!(seat.is_some(), c.seat);
            if let Some(s) = seat {
                assert!((s * floor / want - 1.0).abs() < 1e-4, "{s}");
            }
        }
    }
}

#[test]
fn a_w_per_variant_is_the_trapezoid_rule_on_the_variants_system() {
    // The affine path (seated7's stiffness and damping enter linearly) …
    let band = Psd::band(0.5, 20.0, 0.1).unwrap();
    let mut model = preset("seated7").unwrap();
    let v = vary(&mut model, &["k1z", "c1x"]);
    assert!(Sweep::new(&model, &v, 3, &[1.0, 2.0]).unwrap().is_affine());
    check("seated7", &["k1z", "c1x"], &band, "seat");
    // … a class's PSD on the seat and occupant …
    let em6 = bodyvib_ride::core::sim::classes::input_class("EM6").unwrap();
    check(
        "seated7-on-cushion",
        &["kc", "occupant.k1z"],
        &em6.psd().unwrap(),
        "floor",
    );
}

#[test]
fn seat_of_the_cushion_preset_is_the_documented_one() {
    // docs/simulation.md: SEAT 91.40 % for a 0.05 (m/s²)²/Hz band, 1–20 Hz.
    let model = preset("seated7-on-cushion").unwrap();
    let psd = Psd::band(1.0, 20.0, 0.05).unwrap();
    let e = Exposure::new(&model.assemble().unwrap(), &psd, None);
    let k = model
        .parameters
        .iter()
        .position(|p| p.name == "kc")
        .unwrap();
    let none = [Vary::uniform(k, 1.0, 1.0, 0)];
    let sweep = Sweep::new(&model, &none, 1, &[1.0, 2.0])
        .unwrap()
        .with_quadrature(e.quadrature.clone())
        .unwrap();
    let v = sweep.variant(0).unwrap();
    let seat = e
        .columns
        .iter()
        .position(|c| c.output == "seat_vertical")
        .unwrap();
    let pct = 100.0 * e.seat(&v.integrals)[seat].unwrap();
    assert!((pct - 91.40).abs() < 0.01, "{pct}");
}
