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
