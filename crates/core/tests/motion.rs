//! Inputs given as displacement or velocity move the model as a
//! displacement or velocity: absolute motion against closed forms on one
//! mass (ramp, parabola, sine; both starts) and against an independent
//! high-accuracy integrator (RK4 at a tenth of the sample interval) on a
//! three-mass chain, with and without a damper to the fixed frame (which
//! makes the relative motion depend on the input velocity).

use bodyvib_core::sim::convert::{InputKind, MotionBlock, ToMotion};
use bodyvib_core::sim::{ChannelChoice, Drive, Options, SimError, Simulator, Start};
use bodyvib_core::{Model, System};

const PI: f64 = std::f64::consts::PI;

/// 55 kg on a 5 Hz cushion with damping ratio 0.3 (the example).
fn sdof() -> (System, f64, f64) {
    let (m, f, zeta) = (55.0, 5.0, 0.3);
    let w = 2.0 * PI * f;
    let (k, c) = (m * w * w, 2.0 * zeta * w * m);
    let text = format!(
        "format = \"bodyvib-model/1\"\n\
         coordinates = [{{ name = \"z\", unit = \"m\" }}]\n\
         inputs = [{{ name = \"seat\", symbol = \"u\", unit = \"m\" }}]\n\
         inertias = [{{ value = {m}, motion = \"z\" }}]\n\
         elements = [{{ name = \"cushion\", stiffness = {k}, damping = {c}, stretch = \"z - u\" }}]\n\
         outputs = [{{ name = \"mass\", motion = \"z\" }}, {{ name = \"base\", motion = \"u\" }},\n\
                    {{ name = \"deflection\", motion = \"z - u\" }}]\n"
    );
    let sys = Model::from_toml(&text, "sdof").unwrap().assemble().unwrap();
    (sys, w, zeta)
}

/// Every channel of a run of `record` (of `kind`) through `sys`, by name.
fn run(sys: &System, fs: f64, kind: InputKind, record: &[f64], start: Start) -> Channels {
    let options = Options {
        channels: ChannelChoice::default(),
        given_motion: vec![kind != InputKind::Acceleration],
        start,
    };
    let mut sim = Simulator::with_options(sys, fs, &options).unwrap();
    let mut conv = ToMotion::new(kind, fs);
    let (mut block, mut out) = (MotionBlock::default(), Vec::new());
    let feed = |sim: &mut Simulator, block: &MotionBlock, out: &mut Vec<f64>| {
        let drive = block.as_drive();
        sim.process_motion(&[drive], out).unwrap();
    };
    for chunk in record.chunks(1000) {
        block.clear();
        conv.process(chunk, &mut block);
        feed(&mut sim, &block, &mut out);
    }
    block.clear();
    conv.finish(&mut block);
    feed(&mut sim, &block, &mut out);
    sim.finish(&mut out);
    let names: Vec<String> = sim.channels().iter().map(|c| c.name.clone()).collect();
    assert_eq!(out.len(), record.len() * names.len());
    Channels { names, rows: out }
}

struct Channels {
    names: Vec<String>,
    rows: Vec<f64>,
}

impl Channels {
    fn get(&self, name: &str) -> Vec<f64> {
        let p = self.names.len();
        let c = self.names.iter().position(|n| n == name).unwrap();
        self.rows.iter().skip(c).step_by(p).copied().collect()
    }
}

/// y(t) of ÿ + 2σẏ + ω²y = 0 from (y0, ẏ0), and ẏ(t).
fn free(w: f64, zeta: f64, y0: f64, v0: f64, t: f64) -> (f64, f64) {
    let s = zeta * w;
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let (sn, cs) = (wd * t).sin_cos();
    let e = (-s * t).exp();
    (
        e * (y0 * cs + (v0 + s * y0) / wd * sn),
        e * (v0 * cs - (w * w * y0 + s * v0) / wd * sn),
    )
}

/// Largest difference between `got` and `want(k)`, relative to `scale`.
fn worst(got: &[f64], want: impl Fn(usize) -> f64, scale: f64) -> f64 {
    got.iter()
        .enumerate()
        .map(|(k, g)| (g - want(k)).abs() / scale)
        .fold(0.0, f64::max)
}

/// The report: a 5 cm/s displacement ramp for 20 s ended at
/// 1.262 m and 0.0631 m/s. Now 1.000 m and 0.050 m/s, both starts, and
/// the mass follows the base; the rest start's transient is the closed form.
#[test]
fn displacement_ramp_moves_the_base_and_the_mass_exactly() {
    let (sys, w, zeta) = sdof();
    let (fs, n, v) = (1000.0, 20_001, 0.05);
    let ramp: Vec<f64> = (0..n).map(|k| v * k as f64 / fs).collect();
    for start in [Start::Consistent, Start::Rest] {
        let ch = run(&sys, fs, InputKind::Displacement, &ramp, start);
        let (z, zd, u, ud) = (
            ch.get("mass_disp"),
            ch.get("mass_vel"),
            ch.get("base_disp"),
            ch.get("base_vel"),
        );
        assert!(
            (u[n - 1] - 1.0).abs() < 1e-9,
            "{start:?}: base {}",
            u[n - 1]
        );
        assert!(
            (ud[n - 1] - v).abs() < 1e-9 * v,
            "{start:?}: base vel {}",
            ud[n - 1]
        );
        assert!(
            (z[n - 1] - 1.0).abs() < 1e-6,
            "{start:?}: mass {}",
            z[n - 1]
        );
        assert!(
            (zd[n - 1] - v).abs() < 1e-6 * v,
            "{start:?}: mass vel {}",
            zd[n - 1]
        );
        // y = z − u: none for the consistent start; from ẏ(0) = −v at rest.
        let v0 = if start == Start::Rest { -v } else { 0.0 };
        let t = |k: usize| k as f64 / fs;
        let y = |k| free(w, zeta, 0.0, v0, t(k));
        let scale = v / w;
        assert!(worst(&z, |k| ramp[k] + y(k).0, scale) < 1e-6, "{start:?}");
        assert!(worst(&zd, |k| v + y(k).1, v) < 1e-6, "{start:?}");
        assert!(worst(&ch.get("deflection_disp"), |k| y(k).0, scale) < 1e-6);
    }
}

/// A parabola (constant base acceleration α from rest): the mass settles
/// at its static deflection −α/ω² behind the base.
#[test]
fn displacement_parabola_matches_the_closed_form() {
    let (sys, w, zeta) = sdof();
    let (fs, n, alpha) = (1000.0, 20_001, 0.2);
    let t = |k: usize| k as f64 / fs;
    let u: Vec<f64> = (0..n).map(|k| 0.5 * alpha * t(k) * t(k)).collect();
    let st = alpha / (w * w);
    for start in [Start::Consistent, Start::Rest] {
        let ch = run(&sys, fs, InputKind::Displacement, &u, start);
        // y = −α/ω² + free response from y(0) = 0 − (−α/ω²), ẏ(0) = 0.
        let y = |k| {
            let (h, hd) = free(w, zeta, st, 0.0, t(k));
            (h - st, hd)
        };
        let z = ch.get("mass_disp");
        let zd = ch.get("mass_vel");
        assert!(worst(&z, |k| u[k] + y(k).0, st) < 1e-6, "{start:?}");
        assert!(worst(&zd, |k| alpha * t(k) + y(k).1, alpha / w) < 1e-6);
        let end = n - 1;
        let want = u[end] - st;
        assert!((z[end] - want).abs() < 1e-6 * want, "{start:?}");
        assert!((zd[end] - alpha * t(end)).abs() < 1e-6 * alpha * t(end));
    }
}

/// A sine of base displacement from t = 0: transient and steady state,
/// from the consistent start (moving with the base, ẏ(0) = 0) and from
/// rest (ẏ(0) = −AΩ).
#[test]
fn displacement_sine_transient_and_steady_state() {
    let (sys, w, zeta) = sdof();
    let (fs, n, amp, f) = (1000.0, 20_001, 0.01, 2.0);
    let om = 2.0 * PI * f;
    let t = |k: usize| k as f64 / fs;
    let u: Vec<f64> = (0..n).map(|k| amp * (om * t(k)).sin()).collect();
    // Steady state of ÿ + 2ζωẏ + ω²y = AΩ² sin Ωt.
    let h = num_complex::Complex64::new(amp * om * om, 0.0)
        / num_complex::Complex64::new(w * w - om * om, 2.0 * zeta * w * om);
    let yp = |t: f64| (h * num_complex::Complex64::from_polar(1.0, om * t)).im;
    let ypd = |t: f64| {
        (h * num_complex::Complex64::new(0.0, om) * num_complex::Complex64::from_polar(1.0, om * t))
            .im
    };
    for (start, v0) in [(Start::Consistent, 0.0), (Start::Rest, -amp * om)] {
        let ch = run(&sys, fs, InputKind::Displacement, &u, start);
        let y = |k: usize| {
            let (a, b) = free(w, zeta, -yp(0.0), v0 - ypd(0.0), t(k));
            (a + yp(t(k)), b + ypd(t(k)))
        };
        let (z, zd) = (ch.get("mass_disp"), ch.get("mass_vel"));
        assert!(
            worst(&z, |k| u[k] + y(k).0, amp) < 1e-6,
            "{start:?}: {:e}",
            worst(&z, |k| u[k] + y(k).0, amp)
        );
        let ud = |k: usize| amp * om * (om * t(k)).cos();
        assert!(worst(&zd, |k| ud(k) + y(k).1, amp * om) < 1e-6, "{start:?}");
        let end = n - 1;
        assert!((z[end] - (u[end] + y(end).0)).abs() < 1e-6 * amp);
        assert!((zd[end] - (ud(end) + y(end).1)).abs() < 1e-6 * amp * om);
    }
}

/// A velocity record moves the base as a velocity: a constant 5 cm/s is
/// the ramp again, from u = 0.
#[test]
fn velocity_record_is_a_velocity() {
    let (sys, w, zeta) = sdof();
    let (fs, n, v) = (1000.0, 20_001, 0.05);
    let rec = vec![v; n];
    let ch = run(&sys, fs, InputKind::Velocity, &rec, Start::Rest);
    let (u, z, zd) = (ch.get("base_disp"), ch.get("mass_disp"), ch.get("mass_vel"));
    assert!((u[n - 1] - 1.0).abs() < 1e-9);
    let y = |k: usize| free(w, zeta, 0.0, -v, k as f64 / fs);
    assert!(worst(&z, |k| v * k as f64 / fs + y(k).0, v / w) < 1e-6);
    assert!(worst(&zd, |k| v + y(k).1, v) < 1e-6);
}

/// Three masses on the seat, springs and dampers in series, optionally a
/// damper from the top mass to the fixed frame (a skyhook).
fn chain(sky: f64) -> (System, [f64; 3], [f64; 3], [f64; 3]) {
    let m = [30.0, 20.0, 8.0];
    let k = [40_000.0, 25_000.0, 9_000.0];
    let c = [600.0, 250.0, 120.0];
    let text = format!(
        "format = \"bodyvib-model/1\"\n\
         coordinates = [{{ name = \"z1\" }}, {{ name = \"z2\" }}, {{ name = \"z3\" }}]\n\
         inputs = [{{ name = \"seat\", symbol = \"u\" }}]\n\
         inertias = [{{ value = {}, motion = \"z1\" }}, {{ value = {}, motion = \"z2\" }}, {{ value = {}, motion = \"z3\" }}]\n\
         elements = [{{ stiffness = {}, damping = {}, stretch = \"z1 - u\" }},\n\
           {{ stiffness = {}, damping = {}, stretch = \"z2 - z1\" }},\n\
           {{ stiffness = {}, damping = {}, stretch = \"z3 - z2\" }}{}]\n",
        m[0],
        m[1],
        m[2],
        k[0],
        c[0],
        k[1],
        c[1],
        k[2],
        c[2],
        if sky > 0.0 {
            format!(",\n {{ damping = {sky}, stretch = \"z3\" }}")
        } else {
            String::new()
        }
    );
    let sys = Model::from_toml(&text, "chain")
        .unwrap()
        .assemble()
        .unwrap();
    (sys, m, k, c)
}

/// RK4 of the chain in absolute coordinates with the input known exactly.
#[allow(clippy::too_many_arguments)]
fn rk4(
    m: [f64; 3],
    k: [f64; 3],
    c: [f64; 3],
    sky: f64,
    u: &dyn Fn(f64) -> (f64, f64),
    x0: [f64; 6],
    fs: f64,
    n: usize,
    sub: usize,
) -> Vec<[f64; 6]> {
    let rhs = |t: f64, x: &[f64; 6]| -> [f64; 6] {
        let (ub, vb) = u(t);
        let (z, v) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
        let f1 = k[0] * (z[0] - ub) + c[0] * (v[0] - vb);
        let f2 = k[1] * (z[1] - z[0]) + c[1] * (v[1] - v[0]);
        let f3 = k[2] * (z[2] - z[1]) + c[2] * (v[2] - v[1]);
        [
            v[0],
            v[1],
            v[2],
            (-f1 + f2) / m[0],
            (-f2 + f3) / m[1],
            (-f3 - sky * v[2]) / m[2],
        ]
    };
    let h = 1.0 / (fs * sub as f64);
    let mut x = x0;
    let mut out = vec![x];
    let add = |x: &[f64; 6], d: &[f64; 6], s: f64| -> [f64; 6] {
        std::array::from_fn(|i| x[i] + s * d[i])
    };
    for i in 1..n {
        for s in 0..sub {
            let t = ((i - 1) * sub + s) as f64 * h;
            let k1 = rhs(t, &x);
            let k2 = rhs(t + h / 2.0, &add(&x, &k1, h / 2.0));
            let k3 = rhs(t + h / 2.0, &add(&x, &k2, h / 2.0));
            let k4 = rhs(t + h, &add(&x, &k3, h));
            x = std::array::from_fn(|j| {
                x[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            });
        }
        out.push(x);
    }
    out
}

#[test]
fn chain_matches_an_independent_integrator() {
    let fs = 1000.0;
    let n = 5001;
    let u = |t: f64| {
        let (a1, f1, a2, f2, ph, v) = (0.01, 1.5, 0.004, 7.0, 0.3, 0.02);
        let (w1, w2) = (2.0 * PI * f1, 2.0 * PI * f2);
        (
            a1 * (w1 * t).sin() + a2 * (w2 * t + ph).sin() + v * t,
            a1 * w1 * (w1 * t).cos() + a2 * w2 * (w2 * t + ph).cos() + v,
        )
    };
    let record: Vec<f64> = (0..n).map(|k| u(k as f64 / fs).0).collect();
    for sky in [0.0, 400.0] {
        let (sys, m, k, c) = chain(sky);
        for start in [Start::Consistent, Start::Rest] {
            let (u0, v0) = u(0.0);
            let x0 = match start {
                Start::Consistent => [u0, u0, u0, v0, v0, v0],
                Start::Rest => [0.0; 6],
            };
            let reference = rk4(m, k, c, sky, &u, x0, fs, n, 20);
            let options = Options {
                channels: ChannelChoice { coordinates: true },
                given_motion: vec![true],
                start,
            };
            let mut sim = Simulator::with_options(&sys, fs, &options).unwrap();
            assert_eq!(sim.drift_free(), sky == 0.0);
            let mut conv = ToMotion::new(InputKind::Displacement, fs);
            let mut block = MotionBlock::default();
            conv.process(&record, &mut block);
            conv.finish(&mut block);
            let mut out = Vec::new();
            let drive = block.as_drive();
            sim.process_motion(&[drive], &mut out).unwrap();
            sim.finish(&mut out);
            let ch = Channels {
                names: sim.channels().iter().map(|c| c.name.clone()).collect(),
                rows: out,
            };
            for (i, name) in ["z1", "z2", "z3"].iter().enumerate() {
                let d = ch.get(&format!("{name}_disp"));
                let v = ch.get(&format!("{name}_vel"));
                let ed = worst(&d, |s| reference[s][i], 0.1);
                let ev = worst(&v, |s| reference[s][3 + i], 0.2);
                // The record's velocity at its first and last samples is
                // estimated from a cubic continued beyond its ends: off by
                // O(θ⁴), 1.3e-6 m/s at t = 0 for the 7 Hz part at 1 kHz,
                // which the transient carries until it decays; in between
                // within 1e-7 of the reference.
                assert!(
                    ed < 1e-6 && ev < 2e-5,
                    "sky {sky} {start:?} {name}: {ed:e} {ev:e}"
                );
                let (a, b) = (n / 2, n - 3);
                let late = worst(&v[a..b], |s| reference[a + s][3 + i], 0.2);
                assert!(late < 1e-7, "sky {sky} {start:?} {name}: {late:e}");
            }
        }
    }
}

/// The one-call checks: a block per input, of one length, of the kind the
/// simulator was built for.
#[test]
fn drives_are_checked() {
    let (sys, _, _) = sdof();
    let options = Options {
        given_motion: vec![true],
        ..Options::default()
    };
    let mut sim = Simulator::with_options(&sys, 1000.0, &options).unwrap();
    let x = [0.0; 4];
    let mut out = Vec::new();
    let e = sim.process(&[&x], &mut out).unwrap_err();
    assert_eq!(
        e.to_string(),
        "input 0 is given as accelerations but the simulation was set up for its whole motion"
    );
    let e = sim.process_motion(&[], &mut out).unwrap_err();
    assert_eq!(
        e,
        SimError::InputCount {
            expected: 1,
            got: 0
        }
    );
    assert_eq!(
        e.to_string(),
        "0 input blocks given for a model with 1 inputs"
    );
    let short = [0.0; 3];
    let drive = Drive::Motion {
        displacement: &x,
        velocity: &short,
        acceleration: &x,
    };
    let e = sim.process_motion(&[drive], &mut out).unwrap_err();
    assert_eq!(
        e.to_string(),
        "input blocks of unequal length (4 and 3 samples)"
    );
    let mut plain = Simulator::new(&sys, 1000.0, ChannelChoice::default()).unwrap();
    let e = plain.process(&[&x, &x], &mut out).unwrap_err();
    assert_eq!(
        e,
        SimError::InputCount {
            expected: 1,
            got: 2
        }
    );
    let e = plain.process_motion(&[drive], &mut out).unwrap_err();
    assert!(matches!(e, SimError::DriveMismatch { input: 0, .. }), "{e}");
    assert!(out.is_empty());
}

/// `System::simulate_with`: a displacement or a velocity record of a sine
/// moves the mass by the closed-form transmissibility once the start has
/// died away, |T| = √((k² + (cω)²) / ((k − mω²)² + (cω)²)), and both give
/// the same motion.
#[test]
fn simulate_with_takes_displacement_and_velocity_records() {
    use bodyvib_core::sim::{Sampled, SimulateOptions};
    let (sys, wn, zeta) = sdof();
    let (fs, f, amp) = (1000.0, 3.0, 2e-3);
    let w = 2.0 * PI * f;
    let (r, c2) = (w / wn, (2.0 * zeta * w / wn).powi(2));
    let t_closed = ((1.0 + c2) / ((1.0 - r * r).powi(2) + c2)).sqrt();
    let n = 10_000;
    let u: Vec<f64> = (0..n).map(|k| amp * (w * k as f64 / fs).sin()).collect();
    let v: Vec<f64> = (0..n)
        .map(|k| amp * w * (w * k as f64 / fs).cos())
        .collect();
    let run = |kind, samples: &[f64]| {
        let seat = Sampled {
            name: "seat",
            kind,
            samples,
        };
        sys.simulate_with(fs, &[seat], &SimulateOptions::default())
            .unwrap()
            .displacement("mass")
            .unwrap()
            .to_vec()
    };
    let by_u = run(InputKind::Displacement, &u);
    let by_v = run(InputKind::Velocity, &v);
    assert_eq!(by_u.len(), n);
    // The last 2 s, six periods: the amplitude against the closed form.
    let tail = |z: &[f64]| z[n - 2000..].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    for z in [&by_u, &by_v] {
        let ratio = tail(z) / amp;
        assert!(
            (ratio / t_closed - 1.0).abs() < 2e-3,
            "{ratio} vs {t_closed}"
        );
    }
    let gap = by_u[n - 2000..]
        .iter()
        .zip(&by_v[n - 2000..])
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(gap < 1e-3 * amp * t_closed, "{gap}");
}

/// `System::simulate_with` refuses an input named twice and one the model
/// does not have, as `simulate` does.
#[test]
fn simulate_with_refuses_twice_named_and_unknown_inputs() {
    use bodyvib_core::sim::{Sampled, SimulateOptions};
    let (sys, _, _) = sdof();
    let a = vec![0.0; 100];
    let seat = |samples| Sampled {
        name: "seat",
        kind: InputKind::Velocity,
        samples,
    };
    let twice = sys
        .simulate_with(1000.0, &[seat(&a), seat(&a)], &SimulateOptions::default())
        .unwrap_err();
    assert_eq!(
        twice.to_string(),
        "no input `seat` to drive, or named twice (inputs: seat)"
    );
    let floor = Sampled {
        name: "floor",
        kind: InputKind::Acceleration,
        samples: &a,
    };
    assert!(matches!(
        sys.simulate_with(1000.0, &[seat(&a), floor], &SimulateOptions::default()),
        Err(SimError::UnknownInput { .. })
    ));
}
