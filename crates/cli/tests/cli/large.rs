//! Large models: `check` of a model too large for its poles says what M, C
//! and K prove of them (core's `modal::passivity`, tested there against
//! indefinite C and K).

use crate::util::{Dir, bodyvib};

/// A chain of `n` masses on spring–dampers, each third mass also tied two
/// back (the cross-couplings of the benchmark models).
fn chain(n: usize) -> String {
    let mut t = String::from("format = \"bodyvib-model/1\"\ncoordinates = [\n");
    for i in 0..n {
        t += &format!("  {{ name = \"x{i}\", unit = \"m\" }},\n");
    }
    t += "]\ninputs = [{ name = \"base\", symbol = \"q0\", unit = \"m\" }]\ninertias = [\n";
    for i in 0..n {
        t += &format!("  {{ value = \"1 + 0.001*{i}\", motion = \"x{i}\" }},\n");
    }
    t += "]\nelements = [\n  { stiffness = 1e4, damping = 20, stretch = \"x0 - q0\" },\n";
    for i in 1..n {
        t += &format!(
            "  {{ stiffness = 1e4, damping = 20, stretch = \"x{i} - x{}\" }},\n",
            i - 1
        );
    }
    for i in (2..n).step_by(3) {
        t += &format!(
            "  {{ stiffness = 1e3, damping = 2, stretch = \"x{i} - 0.5*x{} - 0.5*q0\" }},\n",
            i - 2
        );
    }
    t + "]\n"
}

#[test]
fn check_of_a_large_model_proves_stability_instead_of_listing_poles() {
    let dir = Dir::new();
    let big = dir.write("chain205.toml", &chain(205));
    let out = bodyvib(&["check", big.to_str().unwrap()]).ok().to_string();
    for words in [
        "ok: 205 coordinates",
        "205 undamped modes",
        "poles not computed above 200 coordinates (`bodyvib modes` computes them)",
        "M > 0, C ≥ 0 and K ≥ 0 (to rounding), so no pole has a positive real part",
    ] {
        assert!(out.contains(words), "no {words:?} in\n{out}");
    }
    // A small one still lists its poles.
    let small = dir.write("chain60.toml", &chain(60));
    let out = bodyvib(&["check", small.to_str().unwrap()])
        .ok()
        .to_string();
    assert!(
        out.contains("damped: 60 underdamped pair(s), 0 real pole(s)"),
        "{out}"
    );
}

/// A hundred occupants on one seat pan, read once and attached a hundred
/// times: the coordinates, the mass carried and the modes.
#[test]
fn a_model_attached_a_hundred_times() {
    let dir = Dir::new();
    let mut t = String::from(
        "format = \"bodyvib-model/1\"\ncoordinates = [{ name = \"zs\", unit = \"m\" }]\n\
         inputs = [{ name = \"floor\", symbol = \"zf\", unit = \"m\" }]\n\
         inertias = [{ value = 4, motion = \"zs\" }]\n\
         elements = [{ stiffness = 6e4, damping = 900, stretch = \"zs - zf\" }]\n",
    );
    for i in 0..100 {
        t += &format!(
            "[[attach]]\nmodel = \"seated7\"\nprefix = \"p{i}\"\ninputs = {{ seat = \"zs\" }}\n"
        );
    }
    let path = dir.write("hundred.toml", &t);
    let out = bodyvib(&["check", path.to_str().unwrap()]).ok().to_string();
    assert!(out.contains("ok: 701 coordinates"), "{out}");
    // seated7 carries 68.6 kg (the masses of its Table 1); the pan 4 kg.
    let carried = 4.0 + 100.0 * (8.92 + 10.97 + 22.64 + 17.56 + 8.51);
    let line = out
        .lines()
        .find(|l| l.contains("input floor: carries"))
        .unwrap();
    let kg: f64 = line.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!(
        (kg - carried).abs() <= 1e-3 * carried,
        "{line} against {carried}"
    );
    assert!(out.contains("701 undamped modes"), "{out}");
}

/// `modes --lowest N`: the sparse path gives the dense path's lowest modes
/// (a second method) on a model both can solve.
#[test]
fn the_lowest_modes_sparse_are_the_dense_ones() {
    let dir = Dir::new();
    let path = dir.write("chain100.toml", &chain(100));
    let path = path.to_str().unwrap();
    let dense = bodyvib(&["modes", path, "--format", "json"]).json();
    let sparse = bodyvib(&["modes", path, "--lowest", "6", "--format", "json"]).json();
    assert_eq!(sparse["method"], "shift-invert Lanczos");
    assert!(sparse["count_below"].as_u64().unwrap() >= 6);
    assert!(sparse["residual"].as_f64().unwrap() < 1e-10);
    let (d, s) = (
        dense["modes"].as_array().unwrap(),
        sparse["modes"].as_array().unwrap(),
    );
    assert_eq!(s.len(), 6);
    for (a, b) in s.iter().zip(d) {
        let (fa, fb) = (
            a["frequency_hz"].as_f64().unwrap(),
            b["frequency_hz"].as_f64().unwrap(),
        );
        assert!((fa / fb - 1.0).abs() < 1e-9, "{fa} {fb}");
        assert_eq!(a["dominant"], b["dominant"]);
        let (ea, eb) = (
            a["effective_mass"]["base"].as_f64().unwrap(),
            b["effective_mass"]["base"].as_f64().unwrap(),
        );
        assert!((ea - eb).abs() < 1e-6 * 105.0, "{ea} {eb}");
    }
    let table = bodyvib(&["modes", path, "--lowest", "2"]).ok().to_string();
    assert!(table.contains("the 2 lowest undamped modes"), "{table}");
    assert!(
        table.contains("by Sylvester's inertia, and the runs found them all"),
        "{table}"
    );
    let csv = bodyvib(&["modes", path, "--lowest", "2", "--format", "csv"])
        .ok()
        .to_string();
    assert_eq!(csv.lines().count(), 3, "{csv}");
}

/// Above the dense analyses' limit, `modes` says to find the lowest modes
/// sparse, and `--lowest` does.
#[test]
fn a_model_too_large_for_dense_modes_has_its_lowest_found_sparse() {
    let dir = Dir::new();
    let path = dir.write("chain5001.toml", &chain(5001));
    let path = path.to_str().unwrap();
    bodyvib(&["modes", path]).error_with(&[
        "the model has 5001 coordinates, more than the 5000 the dense analyses take",
        "`modes --lowest N`",
    ]);
    let v = bodyvib(&["modes", path, "--lowest", "3", "--format", "json"]).json();
    assert_eq!(v["coordinates"].as_array().unwrap().len(), 5001);
    assert_eq!(v["modes"].as_array().unwrap().len(), 3);
    assert!(v["count_below"].as_u64().unwrap() >= 3);
    bodyvib(&["modes", path, "--lowest", "0"])
        .error_with(&["asked for 0 of the lowest modes: give 1 to 1000"]);
}
