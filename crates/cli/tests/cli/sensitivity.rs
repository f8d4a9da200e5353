//! `sensitivity`: the indices are Jansen's estimators of the evaluations
//! the command writes (recomputed here, a second implementation); outputs
//! that similitude keeps constant have none; Morris's effects likewise;
//! and the errors.

use crate::util::{Dir, bodyvib};

/// The evaluations file: its header and rows.
fn read(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

#[test]
fn sobol_indices_are_the_jansen_estimators_of_the_evaluations() {
    let dir = Dir::new();
    let evals = dir.path().join("e.csv");
    let j = bodyvib(&[
        "sensitivity",
        "seated7",
        "--vary",
        "k1z=0.8..1.2",
        "--vary",
        "c4z=lognormal(1,0.2)",
        "--vary",
        "m3=0.9..1.1",
        "--samples",
        "300",
        "--bootstrap",
        "50",
        "--evaluations",
        evals.to_str().unwrap(),
        "--format",
        "json",
    ])
    .json();
    assert_eq!(j["method"], "sobol");
    assert_eq!(j["evaluations"], 1500);
    let (head, rows) = read(&evals);
    assert_eq!(head[..4], ["point", "u_k1z", "u_c4z", "u_m3"]);
    assert_eq!(rows.len(), 1500);
    let (k, n) = (3, 300);
    let col = head
        .iter()
        .position(|h| h == "apparent_mass_peak_hz")
        .unwrap();
    let y = |j: usize, p: usize| rows[j * (k + 2) + p][col];
    // V over A and B; Jansen's first and total.
    let ab: Vec<f64> = (0..n).flat_map(|j| [y(j, 0), y(j, k + 1)]).collect();
    let mean = ab.iter().sum::<f64>() / ab.len() as f64;
    let v = ab.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / ab.len() as f64;
    let got = j["outputs"]["apparent_mass_peak_hz"].as_array().unwrap();
    for (i, g) in got.iter().enumerate() {
        let first = (v
            - (0..n)
                .map(|j| (y(j, k + 1) - y(j, 1 + i)).powi(2))
                .sum::<f64>()
                / (2.0 * n as f64))
            / v;
        let total =
            (0..n).map(|j| (y(j, 0) - y(j, 1 + i)).powi(2)).sum::<f64>() / (2.0 * n as f64) / v;
        assert!(
            (g["first"].as_f64().unwrap() - first).abs() < 1e-9,
            "{g} vs {first}"
        );
        assert!(
            (g["total"].as_f64().unwrap() - total).abs() < 1e-9,
            "{g} vs {total}"
        );
        assert!(g["total_ci"].as_f64().unwrap() > 0.0);
    }
    // The design: A_B⁽ⁱ⁾ has B's coordinate i and A's others.
    for j in 0..n {
        let (a, b) = (&rows[j * 5], &rows[j * 5 + 4]);
        for i in 0..k {
            let p = &rows[j * 5 + 1 + i];
            for c in 0..k {
                assert_eq!(p[1 + c], if c == i { b[1 + c] } else { a[1 + c] });
            }
        }
    }
    // The table for people names each output and input.
    let t = bodyvib(&[
        "sensitivity",
        "seated7",
        "--vary",
        "k1z=0.8..1.2",
        "--vary",
        "m3=0.9..1.1",
        "--samples",
        "50",
    ])
    .ok()
    .to_string();
    assert!(
        t.contains("Sobol indices") && t.contains("apparent_mass_peak_kg") && t.contains("m3"),
        "{t}"
    );
}

/// A person's body mass and stature keep every natural frequency (similitude
/// with time held): those outputs have no indices; the apparent-mass peak's
/// magnitude depends on the body mass alone (first = total = 1 for it).
#[test]
fn outputs_similitude_keeps_have_no_indices() {
    let j = bodyvib(&[
        "sensitivity",
        "seated7",
        "--vary",
        "body_mass=normal(75,12)",
        "--vary",
        "c1z=0.8..1.2",
        "--samples",
        "200",
        "--bootstrap",
        "0",
        "--format",
        "json",
    ])
    .json();
    assert!(j["outputs"]["f1_hz"].is_null(), "{}", j["outputs"]["f1_hz"]);
    let m = &j["outputs"]["apparent_mass_peak_kg"][0];
    assert_eq!(m["input"], "body_mass");
    assert!((m["first"].as_f64().unwrap() - 1.0).abs() < 0.05, "{m}");
    assert!(m["first_ci"].is_null());
    let csv = bodyvib(&[
        "sensitivity",
        "seated7",
        "--vary",
        "k1z=0.8..1.2",
        "--vary",
        "m3=0.9..1.1",
        "--samples",
        "20",
        "--format",
        "csv",
    ])
    .ok()
    .to_string();
    assert!(csv.starts_with("output,input,first,first_ci,total,total_ci\n"));
    assert!(csv.contains("\napparent_mass_peak_hz,m3,"));
}

#[test]
fn morris_effects_are_the_steps_of_the_trajectories() {
    let dir = Dir::new();
    let evals = dir.path().join("m.csv");
    let plot = dir.path().join("m.svg");
    let j = bodyvib(&[
        "sensitivity",
        "seated7",
        "--method",
        "morris",
        "--vary",
        "k1z=0.8..1.2",
        "--vary",
        "m3=0.9..1.1",
        "--samples",
        "20",
        "--evaluations",
        evals.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--format",
        "json",
    ])
    .json();
    assert_eq!(j["evaluations"], 60);
    let (head, rows) = read(&evals);
    let col = head
        .iter()
        .position(|h| h == "apparent_mass_peak_kg")
        .unwrap();
    // Each step moves one input by ±2/3 (4 levels); its effect is the
    // change over the step divided by that.
    let mut sum = [0.0; 2];
    for t in 0..20 {
        for s in 0..2 {
            let (a, b) = (&rows[t * 3 + s], &rows[t * 3 + s + 1]);
            let i = (0..2).find(|&i| a[1 + i] != b[1 + i]).unwrap();
            let d = b[1 + i] - a[1 + i];
            assert!((d.abs() - 2.0 / 3.0).abs() < 1e-12);
            sum[i] += ((b[col] - a[col]) / d).abs();
        }
    }
    for i in 0..2 {
        let mu_star = j["outputs"]["apparent_mass_peak_kg"][i]["mu_star"]
            .as_f64()
            .unwrap();
        assert!((mu_star - sum[i] / 20.0).abs() < 1e-9 * mu_star.abs().max(1.0));
    }
    assert!(
        std::fs::read_to_string(&plot)
            .unwrap()
            .contains("Morris screening")
    );
}

#[test]
fn sensitivity_errors() {
    let base = ["sensitivity", "seated7", "--vary", "k1z=0.8..1.2"];
    let with = |more: &[&str]| bodyvib(&[&base[..], more].concat());
    with(&["--method", "morris", "--curves"])
        .error_with(&["--curves: per-frequency indices are computed by --method sobol"]);
    with(&["--samples", "1"]).error_with(&["--samples 1: give at least 2"]);
    with(&["--samples", "10000000"]).error_with(&["at most 8388608 evaluations"]);
    with(&["--plot", "s.svg", "--plot-output", "f9_hz"])
        .error_with(&["--plot-output f9_hz: no such output", "f1_hz"]);
    with(&["--method", "morris", "--levels", "3"]).error_with(&["even number of levels"]);
    with(&["--bootstrap", "20000"]).error_with(&["at most 10000 bootstrap resamples"]);
    with(&["--threads", "0"]).error_with(&["--threads 0"]);
    bodyvib(&["sensitivity", "seated7"]).error_with(&["--vary"]);
}

/// Under an input PSD the outputs' a_w and SEAT are outputs too. A body
/// mass scaled with time held leaves seated7's transmissibilities, and so
/// the head's a_w and SEAT, unchanged: they depend on the damping alone
/// (its first and total indices 1, the body mass's total 0).
#[test]
fn a_w_and_seat_are_outputs_under_an_input_psd() {
    let j = bodyvib(&[
        "sensitivity",
        "seated7",
        "--vary",
        "body_mass=normal(75,12)",
        "--vary",
        "ct3=0.5..2",
        "--psd",
        "0.5-20:0.1",
        "--samples",
        "1000",
        "--bootstrap",
        "0",
        "--format",
        "json",
    ])
    .json();
    for name in ["head_vertical_a_w", "head_vertical_seat", "head_pitch_a_w"] {
        let rows = j["outputs"][name]
            .as_array()
            .unwrap_or_else(|| panic!("{name}: {j}"));
        let of = |input: &str| rows.iter().find(|r| r["input"] == input).unwrap();
        let (c, m) = (of("ct3"), of("body_mass"));
        assert!(
            (c["first"].as_f64().unwrap() - 1.0).abs() < 0.05,
            "{name}: {c}"
        );
        // Jansen's total estimator errs by its sampling error, about 1/√N.
        assert!(
            (c["total"].as_f64().unwrap() - 1.0).abs() < 0.06,
            "{name}: {c}"
        );
        assert!(m["total"].as_f64().unwrap().abs() < 1e-9, "{name}: {m}");
    }
}
