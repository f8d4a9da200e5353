//! Models of many coordinates: the eigen-solvers' fast paths (a diagonal
//! mass matrix, sparse products, the real Schur form) against closed forms
//! and against the general path on the same physics.

use bodyvib_core::Model;
use bodyvib_core::modal::{DampedMode, Solver, damped_modes, state_eigen, undamped_modes};

/// A chain of `n` distinct masses on springs, written in absolute
/// coordinates (a diagonal M) or in relative ones (y_i = x_i − x_{i−1}, a
/// full M), with dampers to the ground of α·m and in the springs of β·k.
fn chain(n: usize, relative: bool, alpha: f64, beta: f64) -> String {
    let k = 1.0e4;
    let mass = |i: usize| 1.0 + 0.013 * i as f64 + 0.002 * (i * i % 7) as f64;
    let absolute = |i: usize| {
        if relative {
            (0..=i)
                .map(|j| format!("y{j}"))
                .collect::<Vec<_>>()
                .join(" + ")
        } else {
            format!("y{i}")
        }
    };
    let mut t = String::from("format = \"bodyvib-model/1\"\ncoordinates = [\n");
    for i in 0..n {
        t += &format!("  {{ name = \"y{i}\" }},\n");
    }
    t += "]\ninputs = [{ name = \"base\", symbol = \"u\" }]\ninertias = [\n";
    for i in 0..n {
        t += &format!(
            "  {{ value = {}, motion = \"{}\" }},\n",
            mass(i),
            absolute(i)
        );
    }
    t += "]\nelements = [\n";
    for i in 0..n {
        let stretch = match (relative, i) {
            (_, 0) => format!("{} - u", absolute(0)),
            (true, _) => format!("y{i}"),
            (false, _) => format!("y{i} - y{}", i - 1),
        };
        t += &format!(
            "  {{ stiffness = {k}, damping = {}, stretch = \"{stretch}\" }},\n",
            beta * k
        );
        if alpha > 0.0 {
            t += &format!(
                "  {{ damping = {}, stretch = \"{}\" }},\n",
                alpha * mass(i),
                absolute(i)
            );
        }
    }
    t + "]\n"
}

/// Rayleigh damping C = αM + βK keeps the undamped shapes, so every pole
/// follows from its undamped ω: |λ| = ω, ζ = α/(2ω) + βω/2. A chain of
/// distinct masses has no repeated pole, the case the real Schur path takes.
#[test]
fn rayleigh_chain_poles_follow_from_the_undamped_frequencies() {
    let (alpha, beta) = (0.5, 2.0e-4);
    let sys = Model::from_toml(&chain(80, false, alpha, beta), "chain")
        .unwrap()
        .assemble()
        .unwrap();
    assert_eq!(state_eigen(&sys).unwrap().solver, Solver::RealSchur);
    let undamped = undamped_modes(&sys).unwrap();
    let damped = damped_modes(&sys).unwrap();
    assert!(damped.residual < 1e-10, "{}", damped.residual);
    let mut expected: Vec<(f64, f64)> = undamped
        .modes
        .iter()
        .map(|m| {
            (
                m.omega_rad_s,
                alpha / (2.0 * m.omega_rad_s) + beta * m.omega_rad_s / 2.0,
            )
        })
        .collect();
    assert!(
        expected.iter().all(|(_, z)| *z < 1.0),
        "all underdamped by design"
    );
    expected.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(damped.modes.len(), expected.len());
    for (mode, (omega, zeta)) in damped.modes.iter().zip(&expected) {
        match mode {
            DampedMode::Underdamped {
                omega_rad_s,
                damping_ratio,
                ..
            } => {
                assert!(
                    (omega_rad_s - omega).abs() <= 1e-9 * omega,
                    "{omega_rad_s} {omega}"
                );
                assert!(
                    (damping_ratio - zeta).abs() <= 1e-9,
                    "{damping_ratio} {zeta}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
}

/// The same chain in absolute coordinates (diagonal M, sparse K: the
/// scaling path) and in relative ones (full M: the triangular solves): the
/// same frequencies, and shapes that map onto each other (x = T y).
#[test]
fn absolute_and_relative_coordinates_give_the_same_modes() {
    let n = 80;
    let modes = |relative| {
        let sys = Model::from_toml(&chain(n, relative, 0.0, 1e-4), "chain")
            .unwrap()
            .assemble()
            .unwrap();
        undamped_modes(&sys).unwrap()
    };
    let (a, r) = (modes(false), modes(true));
    assert!(
        a.residual < 1e-12 && r.residual < 1e-12,
        "{} {}",
        a.residual,
        r.residual
    );
    for (ma, mr) in a.modes.iter().zip(&r.modes) {
        assert!(
            (ma.omega_rad_s - mr.omega_rad_s).abs() <= 1e-9 * ma.omega_rad_s,
            "{} {}",
            ma.omega_rad_s,
            mr.omega_rad_s
        );
        // x_i = Σ_{j ≤ i} y_j, each shape mass-normalised in its own M.
        let x: Vec<f64> = mr
            .shape
            .iter()
            .scan(0.0, |sum, y| {
                *sum += y;
                Some(*sum)
            })
            .collect();
        let dot: f64 = x.iter().zip(&ma.shape).map(|(p, q)| p * q).sum();
        for (xa, xr) in ma.shape.iter().zip(&x) {
            let d = xa - dot.signum() * xr;
            assert!(d.abs() <= 1e-7, "mode at {} Hz: {d}", ma.frequency_hz);
        }
    }
    // The base carries every mass at low frequency, in both.
    let total: f64 = (0..n)
        .map(|i| 1.0 + 0.013 * i as f64 + 0.002 * (i * i % 7) as f64)
        .sum();
    for m in [a.static_mass[0], r.static_mass[0]] {
        let m = m.unwrap();
        assert!((m - total).abs() <= 1e-9 * total, "{m} {total}");
    }
}

/// Forty identical oscillators on one base repeat one pole forty times: the
/// complex solver, and every pole the single oscillator's closed form.
#[test]
fn identical_parts_go_to_the_complex_solver() {
    let (m, k, c) = (2.0f64, 800.0f64, 4.0f64);
    let mut t = String::from("format = \"bodyvib-model/1\"\ncoordinates = [\n");
    for i in 0..40 {
        t += &format!("  {{ name = \"z{i}\" }},\n");
    }
    t += "]\ninputs = [{ name = \"base\", symbol = \"u\" }]\ninertias = [\n";
    for i in 0..40 {
        t += &format!("  {{ value = {m}, motion = \"z{i}\" }},\n");
    }
    t += "]\nelements = [\n";
    for i in 0..40 {
        t += &format!("  {{ stiffness = {k}, damping = {c}, stretch = \"z{i} - u\" }},\n");
    }
    let sys = Model::from_toml(&(t + "]\n"), "forty")
        .unwrap()
        .assemble()
        .unwrap();
    assert_eq!(state_eigen(&sys).unwrap().solver, Solver::Complex);
    let damped = damped_modes(&sys).unwrap();
    let (wn, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    assert_eq!(damped.modes.len(), 40);
    for mode in &damped.modes {
        match mode {
            DampedMode::Underdamped {
                omega_rad_s,
                damping_ratio,
                ..
            } => {
                assert!((omega_rad_s - wn).abs() <= 1e-9 * wn, "{omega_rad_s}");
                assert!((damping_ratio - zeta).abs() <= 1e-9, "{damping_ratio}");
            }
            other => panic!("{other:?}"),
        }
    }
}
