//! A model written in the shape of the documented example: its matrices,
//! computed by hand, must come out of `show --format json`.

use serde_json::Value;

use crate::util::{Dir, bodyvib};

const EXAMPLE: &str = r#"# A pelvis on a seat, in the shape of the documented example.
format = "bodyvib-model/1"

coordinates = [
  { name = "z1",  unit = "m",   description = "pelvis vertical" },
  { name = "th1", unit = "rad", description = "pelvis pitch" },
]
inputs = [ { name = "seat", symbol = "q0", unit = "m", description = "vertical seat displacement" } ]

inertias = [
  { name = "pelvis",     value = "m1", motion = "z1 + r1*th1" },
  { name = "pelvis-rot", value = "I1", motion = "th1" },
]

elements = [
  { name = "seat-pelvis", stiffness = "k1", damping = "c1", stretch = "z1 - q0" },
  { name = "seat-front",  stiffness = "k2",                 stretch = "z1 + l1*th1 - q0" },
  { name = "hip",         stiffness = "kt", damping = "ct", stretch = "th1" },
]

outputs = [
  { name = "front_vertical", unit = "m", motion = "z1 + l1*th1", description = "front of the pelvis" },
]

[model]
name = "pelvis-example"
title = "A pelvis on a seat"
source = "written by the CLI tests"

[parameters]
r1 = "l1 / 2"           # defined before l1
l1 = 0.4
m1 = 30.0
I1 = "m1 * l1^2 / 12"
k1 = 5e4
k2 = 20000
c1 = 500.0
kt = 300.0
ct = 10.0
"#;

// By hand: r1 = 0.2 m, I1 = 30 * 0.16 / 12 = 0.4 kg m^2.
// T = 1/2 m1 (z1' + r1 th1')^2 + 1/2 I1 th1'^2
//   => M = [[m1, m1 r1], [m1 r1, m1 r1^2 + I1]] = [[30, 6], [6, 1.6]].
// U = 1/2 k1 (z1 - q0)^2 + 1/2 k2 (z1 + l1 th1 - q0)^2 + 1/2 kt th1^2
//   => K = [[k1 + k2, k2 l1], [k2 l1, k2 l1^2 + kt]] = [[70000, 8000], [8000, 3500]],
//      K_qu = [[-(k1 + k2)], [-k2 l1]] = [[-70000], [-8000]], K_uu = [[70000]].
// D = 1/2 c1 (z1' - q0')^2 + 1/2 ct th1'^2
//   => C = [[500, 0], [0, 10]], C_qu = [[-500], [0]], C_uu = [[500]].
const MASS: [[f64; 2]; 2] = [[30.0, 6.0], [6.0, 1.6]];
const STIFFNESS: [[f64; 2]; 2] = [[70000.0, 8000.0], [8000.0, 3500.0]];
const DAMPING: [[f64; 2]; 2] = [[500.0, 0.0], [0.0, 10.0]];

#[track_caller]
fn close(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= 1e-12 * want.abs().max(1.0),
        "{what}: got {got}, expected {want}"
    );
}

#[track_caller]
fn assert_matrix(what: &str, got: &Value, want: &[&[f64]]) {
    let rows = got
        .as_array()
        .unwrap_or_else(|| panic!("{what} is not an array: {got}"));
    assert_eq!(rows.len(), want.len(), "{what}: {got}");
    for (i, (row, w)) in rows.iter().zip(want).enumerate() {
        let row = row
            .as_array()
            .unwrap_or_else(|| panic!("{what} row {i}: {row}"));
        assert_eq!(row.len(), w.len(), "{what} row {i}: {got}");
        for (j, (x, y)) in row.iter().zip(*w).enumerate() {
            close(&format!("{what}[{i}][{j}]"), x.as_f64().unwrap(), *y);
        }
    }
}

fn rows<const N: usize>(m: &[[f64; N]]) -> Vec<&[f64]> {
    m.iter().map(|r| r.as_slice()).collect()
}

#[test]
fn example_model_checks() {
    let dir = Dir::new();
    let path = dir.write("pelvis.toml", EXAMPLE);
    let p = path.to_str().unwrap();
    let out = bodyvib(&["check", p]).ok().to_string();
    assert!(
        out.starts_with(&format!(
            "{p}: ok: 2 coordinates, 1 input, 1 output, 9 parameters, 2 inertias, 3 elements"
        )),
        "{out}"
    );
    assert!(out.contains("input seat: carries 30.00 kg"), "{out}");
}

#[test]
fn example_model_matrices_are_the_hand_computed_ones() {
    let dir = Dir::new();
    let path = dir.write("pelvis.toml", EXAMPLE);
    let doc = bodyvib(&["show", path.to_str().unwrap(), "--format", "json"]).json();

    assert_eq!(doc["model"], "pelvis-example");
    assert_eq!(doc["title"], "A pelvis on a seat");
    assert_eq!(doc["coordinates"], serde_json::json!(["z1", "th1"]));
    assert_eq!(doc["units"], serde_json::json!(["m", "rad"]));
    assert_eq!(
        doc["inputs"],
        serde_json::json!([{"name": "seat", "symbol": "q0", "unit": "m", "description": "vertical seat displacement"}])
    );

    let params = doc["parameters"].as_object().unwrap();
    let names: Vec<&str> = params.keys().map(String::as_str).collect();
    let mut sorted = names.clone();
    sorted.sort();
    let mut want = vec!["r1", "l1", "m1", "I1", "k1", "k2", "c1", "kt", "ct"];
    want.sort();
    assert_eq!(sorted, want);
    close("r1", params["r1"].as_f64().unwrap(), 0.2);
    close("l1", params["l1"].as_f64().unwrap(), 0.4);
    close("I1", params["I1"].as_f64().unwrap(), 0.4);
    close("k1", params["k1"].as_f64().unwrap(), 50000.0);
    close("k2", params["k2"].as_f64().unwrap(), 20000.0);

    assert_matrix("mass", &doc["mass"], &rows(&MASS));
    assert_matrix("stiffness", &doc["stiffness"], &rows(&STIFFNESS));
    assert_matrix("damping", &doc["damping"], &rows(&DAMPING));
    let coupling = &doc["input_coupling"];
    assert_matrix("input_coupling.mass", &coupling["mass"], &[&[0.0], &[0.0]]);
    assert_matrix(
        "input_coupling.stiffness",
        &coupling["stiffness"],
        &[&[-70000.0], &[-8000.0]],
    );
    assert_matrix(
        "input_coupling.damping",
        &coupling["damping"],
        &[&[-500.0], &[0.0]],
    );
    let input = &doc["input_input"];
    assert_matrix("input_input.mass", &input["mass"], &[&[0.0]]);
    assert_matrix("input_input.stiffness", &input["stiffness"], &[&[70000.0]]);
    assert_matrix("input_input.damping", &input["damping"], &[&[500.0]]);

    let outputs = doc["outputs"].as_array().unwrap();
    assert_eq!(outputs.len(), 1);
    assert_eq!(outputs[0]["name"], "front_vertical");
    assert_eq!(outputs[0]["unit"], "m");
    let gains: Vec<f64> = outputs[0]["coordinate_gains"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g.as_f64().unwrap())
        .collect();
    close("gain z1", gains[0], 1.0);
    close("gain th1", gains[1], 0.4);
    close(
        "gain q0",
        outputs[0]["input_gains"][0].as_f64().unwrap(),
        0.0,
    );
}

#[test]
fn example_model_table_shows_the_definitions() {
    let dir = Dir::new();
    let path = dir.write("pelvis.toml", EXAMPLE);
    let out = bodyvib(&["show", path.to_str().unwrap()]).ok().to_string();
    for word in [
        "pelvis-example: A pelvis on a seat",
        "l1 / 2",
        "m1 * l1^2 / 12",
        "mass matrix",
        "K:q0",
    ] {
        assert!(out.contains(word), "no {word:?} in\n{out}");
    }
}

#[test]
fn example_model_moves_with_the_seat_at_low_frequency() {
    let dir = Dir::new();
    let path = dir.write("pelvis.toml", EXAMPLE);
    let args = [
        "frf",
        path.to_str().unwrap(),
        "--frequencies",
        "0.01",
        "--format",
        "json",
    ];
    let doc = bodyvib(&args).json();
    assert_eq!(doc["model"], "pelvis-example");
    assert_eq!(doc["input"], "seat");
    // The whole 30 kg rides on the seat, and the front of the pelvis with it.
    let m = doc["apparent_mass"]["magnitude"][0].as_f64().unwrap();
    assert!((m - 30.0).abs() < 0.01 * 30.0, "apparent mass {m} kg");
    let t = doc["transmissibility"]["front_vertical"]["magnitude"][0]
        .as_f64()
        .unwrap();
    assert!((t - 1.0).abs() < 0.01, "transmissibility {t}");
}

#[test]
fn example_model_modes() {
    let dir = Dir::new();
    let path = dir.write("pelvis.toml", EXAMPLE);
    let doc = bodyvib(&["modes", path.to_str().unwrap(), "--format", "json"]).json();
    // det(K - w^2 M) = 0 with the matrices above:
    // det(M) w^4 - (K11 M22 + K22 M11 - 2 K12 M12) w^2 + det(K) = 0.
    let (m, k) = (MASS, STIFFNESS);
    let a = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let b = -(k[0][0] * m[1][1] + k[1][1] * m[0][0] - 2.0 * k[0][1] * m[0][1]);
    let c = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    let disc = (b * b - 4.0 * a * c).sqrt();
    let want = [
        ((-b - disc) / (2.0 * a)).sqrt(),
        ((-b + disc) / (2.0 * a)).sqrt(),
    ];
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 2);
    for (mode, w) in modes.iter().zip(want) {
        let omega = mode["omega_rad_s"].as_f64().unwrap();
        assert!((omega - w).abs() < 1e-6 * w, "ω = {omega}, expected {w}");
    }
}
