//! The lowest modes of a model assembled sparse (shift-invert Lanczos)
//! against the dense symmetric eigen-solver on the same model, against the
//! closed form of a uniform chain, and on the cases that break a naive
//! Lanczos: repeated frequencies, a rigid-body mode, an unstable one.

use bodyvib_core::modal::lowest::{MAX_LOWEST, lowest_modes};
use bodyvib_core::modal::{ModeKind, undamped_modes};
use bodyvib_core::system::SparseSystem;
use bodyvib_core::terms::{SparseBlocks, Terms};
use bodyvib_core::{AnalysisError, Model};

/// `copies` identical chains of `n` masses side by side (each eigenvalue
/// `copies`-fold), grounded unless `free`, with springs across every third
/// pair as the scaling benchmark has (unless free); masses
/// 1 + 0.001·(i mod 97) kg.
fn chains(n: usize, copies: usize, free: bool) -> String {
    let mut t = String::from("format = \"bodyvib-model/1\"\ncoordinates = [\n");
    let name = |c: usize, i: usize| format!("c{c}_{i}");
    for c in 0..copies {
        for i in 0..n {
            t += &format!("  {{ name = \"{}\" }},\n", name(c, i));
        }
    }
    t += "]\ninputs = [{ name = \"base\", symbol = \"u\" }]\ninertias = [\n";
    for c in 0..copies {
        for i in 0..n {
            let m = 1.0 + 0.001 * (i % 97) as f64;
            t += &format!("  {{ value = {m}, motion = \"{}\" }},\n", name(c, i));
        }
    }
    t += "]\nelements = [\n";
    for c in 0..copies {
        for i in 0..n {
            let stretch = match i {
                0 if free => continue,
                0 => format!("{} - u", name(c, 0)),
                _ => format!("{} - {}", name(c, i), name(c, i - 1)),
            };
            t += &format!("  {{ stiffness = 1e4, damping = 5, stretch = \"{stretch}\" }},\n");
            // (Not in a free chain: they would hold it to the ground.)
            if i >= 2 && i % 3 == 2 && !free {
                t += &format!(
                    "  {{ stiffness = 1e3, stretch = \"{} - 0.5*{}\" }},\n",
                    name(c, i),
                    name(c, i - 2)
                );
            }
        }
    }
    t + "]\n"
}

fn model(text: &str) -> Model {
    Model::from_toml(text, "chain").unwrap()
}

/// Relative agreement of ω² (to the largest of the two and the scale).
fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(scale)
}

#[test]
fn the_lowest_twenty_agree_with_the_dense_solver() {
    let m = model(&chains(300, 1, false));
    let dense = undamped_modes(&m.assemble().unwrap()).unwrap();
    let sparse = m.assemble_sparse().unwrap();
    let low = lowest_modes(&sparse, 20).unwrap();
    assert_eq!(low.modes.len(), 20);
    assert!(low.count_below >= 20 && low.checked_below > low.modes[19].omega_squared);
    assert!(low.residual < 1e-10, "{}", low.residual);
    for (a, b) in low.modes.iter().zip(&dense.modes) {
        assert!(
            close(a.omega_squared, b.omega_squared, 1.0, 1e-9),
            "{} {}",
            a.omega_squared,
            b.omega_squared
        );
        // Shapes alike up to rounding (both mass-normalised, both signed by
        // the dominant coordinate).
        let d = a
            .shape
            .iter()
            .zip(&b.shape)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-6, "shape differs by {d}");
        let (ea, eb) = (a.effective_mass[0].unwrap(), b.effective_mass[0].unwrap());
        // Against the model's 300-odd kg.
        assert!((ea - eb).abs() <= 1e-8 * 300.0, "{ea} {eb}");
        assert_eq!(a.dominant, b.dominant);
    }
}

#[test]
fn a_uniform_chain_has_its_closed_form() {
    // n equal masses m on equal springs k, fixed at the base, free at the
    // top: ω_j² = 4k/m · sin²((2j − 1)π / (2(2n + 1))).
    let (n, k, mass) = (2000usize, 1e4, 2.0);
    let mut t = point_masses(n, mass, "base");
    t += "]\nelements = [\n  { stiffness = 1e4, stretch = \"x0 - u\" },\n";
    for i in 1..n {
        t += &format!(
            "  {{ stiffness = {k}, stretch = \"x{i} - x{}\" }},\n",
            i - 1
        );
    }
    t += "]\n";
    let low = lowest_modes(&model(&t).assemble_sparse().unwrap(), 12).unwrap();
    for (j, mode) in low.modes.iter().enumerate() {
        let angle = (2 * j + 1) as f64 * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64);
        let exact = 4.0 * k / mass * angle.sin().powi(2);
        assert!(
            close(mode.omega_squared, exact, 0.0, 1e-9),
            "mode {}: {} against {exact}",
            j + 1,
            mode.omega_squared
        );
        assert_eq!(mode.kind, ModeKind::Elastic);
    }
    // Shapes sin(i·θ_j), θ_j = (2j − 1)π/(2n + 1), i = 1…n, give the
    // effective masses (Σ m sᵢ)² / Σ m sᵢ².
    for (j, mode) in low.modes.iter().enumerate() {
        let theta = (2 * j + 1) as f64 * std::f64::consts::PI / (2 * n + 1) as f64;
        let s: Vec<f64> = (1..=n).map(|i| (i as f64 * theta).sin()).collect();
        let exact =
            (mass * s.iter().sum::<f64>()).powi(2) / (mass * s.iter().map(|v| v * v).sum::<f64>());
        let found = mode.effective_mass[0].unwrap();
        assert!(
            (found / exact - 1.0).abs() < 1e-8,
            "mode {}: {found} against {exact}",
            j + 1
        );
    }
}

#[test]
fn repeated_frequencies_are_all_found() {
    // Three identical chains: every frequency three times. One Krylov space
    // holds one copy; the locked runs find the others, and the inertia count
    // says none is missing.
    let m = model(&chains(40, 3, false));
    let dense = undamped_modes(&m.assemble().unwrap()).unwrap();
    let low = lowest_modes(&m.assemble_sparse().unwrap(), 7).unwrap();
    for (a, b) in low.modes.iter().zip(&dense.modes) {
        assert!(
            close(a.omega_squared, b.omega_squared, 1.0, 1e-9),
            "{} {}",
            a.omega_squared,
            b.omega_squared
        );
    }
    // The seventh is the first of a triple: the count is taken below it,
    // proving the six below found, and the seventh is an eigenpair of the
    // triple's value.
    assert_eq!(low.count_below, 6);
    assert!(
        low.checked_below > low.modes[5].omega_squared
            && low.checked_below < low.modes[6].omega_squared
    );
    let f = |i: usize| low.modes[i].omega_squared;
    assert!(close(f(0), f(2), 1.0, 1e-9) && close(f(3), f(5), 1.0, 1e-9));
}

#[test]
fn a_free_chain_has_a_rigid_body_mode() {
    let m = model(&chains(60, 1, true));
    let dense = undamped_modes(&m.assemble().unwrap()).unwrap();
    let low = lowest_modes(&m.assemble_sparse().unwrap(), 4).unwrap();
    assert_eq!(low.modes[0].kind, ModeKind::RigidBody);
    assert_eq!(dense.modes[0].kind, ModeKind::RigidBody);
    assert_eq!(low.modes[0].omega_rad_s, 0.0);
    assert_eq!(low.modes[0].effective_mass[0], None);
    assert!(low.shift < 0.0);
    for (a, b) in low.modes.iter().zip(&dense.modes).skip(1) {
        assert!(
            close(a.omega_squared, b.omega_squared, 1.0, 1e-9),
            "{} {}",
            a.omega_squared,
            b.omega_squared
        );
    }
}

/// A system of two coordinates built by hand: K = [[1, 2], [2, 1]], M as
/// given, no inputs.
fn two(mass: [f64; 2]) -> SparseSystem {
    let mut sys = model(&chains(2, 1, false)).assemble_sparse().unwrap();
    let (mut k, mut m) = (SparseBlocks::zeros(2, 1), SparseBlocks::zeros(2, 1));
    for (i, j, v) in [(0, 0, 1.0), (1, 1, 1.0), (0, 1, 2.0), (1, 0, 2.0)] {
        k.add(i, j, v);
    }
    m.add(0, 0, mass[0]);
    m.add(1, 1, mass[1]);
    sys.stiffness = k;
    sys.mass = m;
    sys.damping = SparseBlocks::zeros(2, 1);
    sys
}

#[test]
fn an_unstable_mode_comes_first() {
    // Eigenvalues 3 and −1 with M = I.
    let low = lowest_modes(&two([1.0, 1.0]), 2).unwrap();
    assert_eq!(low.modes[0].kind, ModeKind::Unstable);
    assert!(close(low.modes[0].omega_squared, -1.0, 0.0, 1e-12));
    assert!(close(low.modes[0].omega_rad_s, 1.0, 0.0, 1e-12));
    assert!(close(low.modes[1].omega_squared, 3.0, 0.0, 1e-12));
    assert_eq!(low.count_below, 2);
}

#[test]
fn bad_counts_and_masses_are_refused_with_their_messages() {
    let sys = model(&chains(10, 1, false)).assemble_sparse().unwrap();
    for count in [0, 11] {
        let err = lowest_modes(&sys, count).unwrap_err();
        assert!(matches!(
            err,
            AnalysisError::BadModeCount { available: 10, .. }
        ));
        assert_eq!(
            err.to_string(),
            format!("asked for {count} of the lowest modes: give 1 to 10")
        );
    }
    let err = lowest_modes(&two([1.0, -1.0]), 1).unwrap_err();
    assert!(
        matches!(err, AnalysisError::MassNotPositiveDefinite),
        "{err}"
    );
    const { assert!(MAX_LOWEST >= 20) };
}

#[test]
fn a_basis_beyond_its_limit_is_refused_before_it_is_allocated() {
    // 150 000 uncoupled unit masses on unit springs (every ω² = 1, so each
    // run converges at once): a thousand modes need a basis of 6·10⁸ values.
    let n = 150_000;
    let mut sys = two([1.0, 1.0]);
    let (mut k, mut m) = (SparseBlocks::zeros(n, 0), SparseBlocks::zeros(n, 0));
    for i in 0..n {
        k.add(i, i, 1.0);
        m.add(i, i, 1.0);
    }
    sys.coordinates = (0..n)
        .map(|i| bodyvib_core::system::Coordinate {
            name: format!("x{i}"),
            unit: "m".into(),
            description: String::new(),
        })
        .collect();
    sys.inputs.clear();
    sys.outputs.clear();
    (sys.stiffness, sys.mass, sys.damping) = (k, m, SparseBlocks::zeros(n, 0));
    let err = lowest_modes(&sys, MAX_LOWEST).unwrap_err();
    assert!(
        matches!(
            err,
            AnalysisError::TooLarge {
                what: "the Lanczos basis",
                ..
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string().starts_with("the Lanczos basis would hold "),
        "{err}"
    );
}

#[test]
fn a_rigid_body_mode_is_found_against_the_largest_eigenvalue() {
    // M = [[1, 1 − δ], [1 − δ, 1]], K = [[1, −1], [−1, 1]]: ω² = 0 (x₁ = x₂)
    // and 2/δ. Kᵢᵢ/Mᵢᵢ = 1 is far below the largest; the rigid-body
    // tolerance is relative to the largest, as the dense solver's.
    let d = 1e-3;
    let mut sys = two([1.0, 1.0]);
    let (mut k, mut m) = (SparseBlocks::zeros(2, 1), SparseBlocks::zeros(2, 1));
    for (i, j, kv, mv) in [
        (0, 0, 1.0, 1.0),
        (1, 1, 1.0, 1.0),
        (0, 1, -1.0, 1.0 - d),
        (1, 0, -1.0, 1.0 - d),
    ] {
        k.add(i, j, kv);
        m.add(i, j, mv);
    }
    (sys.stiffness, sys.mass) = (k, m);
    let low = lowest_modes(&sys, 2).unwrap();
    assert_eq!(low.modes[0].kind, ModeKind::RigidBody);
    assert!(
        close(low.modes[1].omega_squared, 2.0 / d, 0.0, 1e-9),
        "{}",
        low.modes[1].omega_squared
    );
}

#[test]
fn sizes_that_disagree_are_refused() {
    let mut sys = two([1.0, 1.0]);
    sys.mass = SparseBlocks::zeros(3, 1);
    let err = lowest_modes(&sys, 1).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the system's matrices have inconsistent sizes for the lowest modes"
    );
}

/// The start of a model of `n` masses of `mass` kg, coordinates x0…,
/// moving with the input `input` (symbol u): up to its elements.
fn point_masses(n: usize, mass: f64, input: &str) -> String {
    let mut t = format!(
        "format = \"bodyvib-model/1\"\ninputs = [{{ name = \"{input}\", symbol = \"u\" }}]\ncoordinates = [\n"
    );
    for i in 0..n {
        t += &format!("  {{ name = \"x{i}\" }},\n");
    }
    t += "]\ninertias = [\n";
    for i in 0..n {
        t += &format!("  {{ value = {mass}, motion = \"x{i}\" }},\n");
    }
    t
}

/// A model of `n` unit masses on unit springs to the base, with `outputs`
/// outputs.
fn masses(n: usize, outputs: usize, extra: &str) -> String {
    let mut t = point_masses(n, 1.0, "seat");
    t += "]\nelements = [\n";
    for i in 0..n {
        t += &format!("  {{ stiffness = 1, stretch = \"x{i} - u\" }},\n");
    }
    t += "]\noutputs = [\n";
    for i in 0..outputs {
        t += &format!("  {{ name = \"y{i}\", motion = \"x{}\" }},\n", i % n);
    }
    t + "]\n" + extra
}

#[test]
fn rows_over_every_variable_are_bounded_before_assembly() {
    // 6000 outputs a row of 6001 variables: 3.6·10⁷ values, over 2²⁵.
    let m = model(&masses(6000, 6000, ""));
    let err = m.assemble_sparse().unwrap_err();
    assert!(
        err.to_string()
            .ends_with("the model's terms need more than 33554432 entries for one matrix"),
        "{err}"
    );
    // Without the outputs it is assembled, and three of its 6000 equal
    // modes found (ω² = 1 six thousand times: none lies below them).
    let low = lowest_modes(&model(&masses(6000, 1, "")).assemble_sparse().unwrap(), 3).unwrap();
    assert!(
        low.modes
            .iter()
            .all(|m| close(m.omega_squared, 1.0, 0.0, 1e-12))
    );
    assert_eq!(low.count_below, 0);
    assert!(low.checked_below < 1.0);
}

#[test]
fn bodies_beyond_the_dense_limit_are_refused() {
    let bodies = "gravity = 9.81\n[[bodies]]\nname = \"bob\"\nmass = 2.0\ninertia = 0.05\nat = [0, -0.8]\n\
                  [[joints]]\nbodies = [\"ground\", \"bob\"]\nat = [0, 0]\nconstraint = \"pin\"\n";
    let m = model(&masses(5001, 1, bodies));
    let err = m.assemble_sparse().unwrap_err();
    assert!(
        err.to_string().contains(
            "coordinates and bodies and joints, which are linearised densely: at most 5000"
        ),
        "{err}"
    );
}
