//! The bodyvib side of `bench/compare`: runs one case `repeat` times in this
//! process and prints JSON with each repetition's time (s) and the numbers
//! the peer's results are checked against.
//!
//! ```text
//! peer_cases modes FILE REPEAT            parse + assemble + undamped modes
//! peer_cases damped FILE REPEAT           parse + assemble + damped modes (the poles' magnitudes)
//! peer_cases frf MODEL POINTS REPEAT      apparent mass and every output at POINTS log-spaced 0.3–20 Hz
//! peer_cases simulate MODEL INPUT FS OUTPUT REPEAT   time response to a raw f64 little-endian record
//! peer_cases sweep-setup MODEL SAMPLES SEED FACTORS  write each variant's factors (raw f64) and
//!     print the matrices' parts per stiffness and damping parameter (they enter linearly)
//! peer_cases fit-setup MODEL NAME=TRUTH,… STARTS SEED TARGET.csv   write the target CSV
//!     (apparent mass and every output, magnitude and phase, at 60 log-spaced
//!     0.5–20 Hz, of MODEL with the named factors) and print the matrices'
//!     parts per named parameter, the output gains and `fit`'s starts
//! peer_cases machine                      measure this core: the clock (from the 4-cycle
//!     latency of dependent FMAs) and the peak FMA rate (12 independent chains, widest vectors)
//! ```

use std::time::Instant;

use bodyvib_core::frf::{Excitation, Spacing, frequency_response, grid};
use bodyvib_core::modal::{DampedMode, damped_modes, undamped_modes};
use bodyvib_core::sim::{ChannelChoice, Simulator};
use bodyvib_core::{Model, presets};

fn fail(msg: &str) -> ! {
    eprintln!("peer_cases: {msg}");
    std::process::exit(2)
}

fn arg(args: &[String], i: usize) -> &str {
    args.get(i).map_or_else(
        || fail("missing argument (see the source's header)"),
        String::as_str,
    )
}

fn num<T: std::str::FromStr>(s: &str) -> T {
    s.parse()
        .unwrap_or_else(|_| fail(&format!("`{s}` is not a number")))
}

fn json_list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter()
            .map(|x| format!("{x:.17e}"))
            .collect::<Vec<_>>()
            .join(",")
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut times = Vec::new();
    let check: String;
    match arg(&args, 1) {
        "modes" => {
            let path = arg(&args, 2);
            let repeat: usize = num(arg(&args, 3));
            let mut f = Vec::new();
            for _ in 0..repeat {
                let t = Instant::now();
                let text = std::fs::read_to_string(path).unwrap_or_else(|e| fail(&e.to_string()));
                let model = Model::from_toml(&text, path).unwrap_or_else(|e| fail(&e.to_string()));
                let sys = model.assemble().unwrap_or_else(|e| fail(&e.to_string()));
                let modes = undamped_modes(&sys).unwrap_or_else(|e| fail(&e.to_string()));
                times.push(t.elapsed().as_secs_f64());
                f = modes.modes.iter().map(|m| m.omega_squared).collect();
            }
            check = format!("{{\"omega_squared\":{}}}", json_list(&f));
        }
        "damped" => {
            let path = arg(&args, 2);
            let repeat: usize = num(arg(&args, 3));
            let mut poles = Vec::new();
            for _ in 0..repeat {
                let t = Instant::now();
                let model = presets::load(path).unwrap_or_else(|e| fail(&e.to_string()));
                let sys = model.assemble().unwrap_or_else(|e| fail(&e.to_string()));
                let modes = damped_modes(&sys).unwrap_or_else(|e| fail(&e.to_string()));
                times.push(t.elapsed().as_secs_f64());
                poles = modes.modes.iter().map(DampedMode::magnitude).collect();
            }
            check = format!("{{\"magnitudes\":{}}}", json_list(&poles));
        }
        "frf" => {
            let model = presets::load(arg(&args, 2)).unwrap_or_else(|e| fail(&e.to_string()));
            let sys = model.assemble().unwrap_or_else(|e| fail(&e.to_string()));
            let points: usize = num(arg(&args, 3));
            let repeat: usize = num(arg(&args, 4));
            let f = grid(0.3, 20.0, points, Spacing::Log).unwrap_or_else(|e| fail(&e.to_string()));
            let e = Excitation::Input(sys.inputs[0].name.clone());
            let mut am = Vec::new();
            let mut head = Vec::new();
            for _ in 0..repeat {
                let t = Instant::now();
                let r = frequency_response(&sys, &e, &f).unwrap_or_else(|e| fail(&e.to_string()));
                times.push(t.elapsed().as_secs_f64());
                am = r
                    .apparent_mass()
                    .iter()
                    .step_by(points / 10)
                    .map(|z| z.norm())
                    .collect();
                head = r.outputs[0]
                    .values
                    .iter()
                    .step_by(points / 10)
                    .map(|z| z.norm())
                    .collect();
            }
            check = format!(
                "{{\"apparent_mass\":{},\"first_output\":{}}}",
                json_list(&am),
                json_list(&head)
            );
        }
        "simulate" => {
            let model = presets::load(arg(&args, 2)).unwrap_or_else(|e| fail(&e.to_string()));
            let bytes = std::fs::read(arg(&args, 3)).unwrap_or_else(|e| fail(&e.to_string()));
            let input: Vec<f64> = bytes
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
                .collect();
            let fs: f64 = num(arg(&args, 4));
            let output = arg(&args, 5).to_string();
            let repeat: usize = num(arg(&args, 6));
            let sys = model.assemble().unwrap_or_else(|e| fail(&e.to_string()));
            let sys = sys
                .select_outputs(&[output])
                .unwrap_or_else(|e| fail(&e.to_string()));
            let mut rms = 0.0;
            let mut tail = Vec::new();
            for _ in 0..repeat {
                let t = Instant::now();
                let mut sim = Simulator::new(&sys, fs, ChannelChoice::default())
                    .unwrap_or_else(|e| fail(&e.to_string()));
                let p = sim.channels().len();
                // Streamed as a user's run is: each block's rows consumed
                // (the acceleration's sum of squares), the buffer reused.
                let mut out = Vec::with_capacity((1 << 16) * p);
                let (mut sum2, mut count) = (0.0f64, 0usize);
                let mut recent: Vec<f64> = Vec::new();
                let mut take = |out: &mut Vec<f64>| {
                    // The output's acceleration is its third channel.
                    let acc = out.iter().skip(2).step_by(p);
                    sum2 += acc.clone().map(|a| a * a).sum::<f64>();
                    count += out.len() / p;
                    recent.extend(acc);
                    let keep = recent.len().saturating_sub(5);
                    recent.drain(..keep);
                    out.clear();
                };
                for c in input.chunks(1 << 16) {
                    sim.process(&[c], &mut out).unwrap();
                    take(&mut out);
                }
                sim.finish(&mut out);
                take(&mut out);
                times.push(t.elapsed().as_secs_f64());
                rms = (sum2 / count.max(1) as f64).sqrt();
                tail = recent;
            }
            check = format!(
                "{{\"acc_rms\":{rms:.17e},\"acc_tail\":{}}}",
                json_list(&tail)
            );
        }
        "sweep-setup" => {
            use bodyvib_core::sweep::{Vary, factors, parameters_of};
            let model = presets::load(arg(&args, 2)).unwrap_or_else(|e| fail(&e.to_string()));
            let samples: usize = num(arg(&args, 3));
            let seed: u64 = num(arg(&args, 4));
            let mut params = parameters_of(&model, false);
            params.extend(parameters_of(&model, true));
            let vary: Vec<Vary> = params
                .iter()
                .enumerate()
                .map(|(d, &p)| Vary::uniform(p, 0.8, 1.2, d))
                .collect();
            let mut raw = Vec::with_capacity(samples * vary.len() * 8);
            for i in 0..samples {
                for f in factors(&vary, seed, i, None) {
                    raw.extend_from_slice(&f.to_le_bytes());
                }
            }
            std::fs::write(arg(&args, 5), raw).unwrap_or_else(|e| fail(&e.to_string()));
            println!(
                "{{{},\"outputs\":[{}]}}",
                blocks_json(&model, &params),
                output_gains(&model)
            );
            return;
        }
        "fit-setup" => {
            fit_setup(&args);
            return;
        }
        "machine" => {
            let (ghz, gflops) = machine();
            println!("{{\"clock_ghz\":{ghz:.3},\"peak_gflops\":{gflops:.1}}}");
            return;
        }
        other => fail(&format!("unknown case `{other}`")),
    }
    println!("{{\"times\":{},\"check\":{check}}}", json_list(&times));
}

/// `fit-setup`: the target of a fit benchmark and what a numpy peer needs
/// to compute the same responses (see the header).
fn fit_setup(args: &[String]) {
    use bodyvib_core::fit::{Free, starts::latin_hypercube};
    let model = presets::load(arg(args, 2)).unwrap_or_else(|e| fail(&e.to_string()));
    let truth: Vec<(usize, f64)> = arg(args, 3)
        .split(',')
        .map(|kv| {
            let (k, v) = kv
                .split_once('=')
                .unwrap_or_else(|| fail("expected NAME=FACTOR"));
            let i = (model.parameters.iter())
                .position(|p| p.name == k)
                .unwrap_or_else(|| fail(&format!("no parameter {k}")));
            (i, num(v))
        })
        .collect();
    let starts: usize = num(arg(args, 4));
    let seed: u64 = num(arg(args, 5));
    let mut at = vec![1.0; model.parameters.len()];
    for &(i, x) in &truth {
        at[i] = x;
    }
    let ok = |e: &dyn std::fmt::Display| -> ! { fail(&e.to_string()) };
    let values = model
        .parameter_values_scaled(&at)
        .unwrap_or_else(|e| ok(&e));
    let sys_true = model.assemble_with(&values).unwrap_or_else(|e| ok(&e));
    let f = grid(0.5, 20.0, 60, Spacing::Log).unwrap_or_else(|e| ok(&e));
    let r = frequency_response(&sys_true, &Excitation::All, &f).unwrap_or_else(|e| ok(&e));
    let mut header = vec![
        "f_hz".to_string(),
        "apparent_mass".into(),
        "apparent_mass_phase_deg".into(),
    ];
    let mut columns = vec![r.apparent_mass()];
    for o in &r.outputs {
        header.push(o.name.clone());
        header.push(format!("{}_phase_deg", o.name));
        columns.push(o.values.clone());
    }
    let mut csv = header.join(",") + "\n";
    for (k, fk) in f.iter().enumerate() {
        let mut row = vec![format!("{fk:.17e}")];
        for c in &columns {
            let (m, p) = bodyvib_core::frf::polar_deg(c[k]);
            row.push(format!("{m:.17e}"));
            row.push(format!("{p:.17e}"));
        }
        csv += &(row.join(",") + "\n");
    }
    std::fs::write(arg(args, 6), csv).unwrap_or_else(|e| ok(&e));
    let free: Vec<Free> = (truth.iter())
        .map(|&(i, _)| Free {
            name: model.parameters[i].name.clone(),
            lower: 0.2,
            upper: 5.0,
        })
        .collect();
    let start_list: Vec<String> = latin_hypercube(&free, starts, seed)
        .iter()
        .map(|s| json_list(s))
        .collect();
    let params: Vec<usize> = truth.iter().map(|&(i, _)| i).collect();
    println!(
        "{{{},\"outputs\":[{}],\"starts\":[{}],\"lower\":0.2,\"upper\":5.0}}",
        blocks_json(&model, &params),
        output_gains(&model),
        start_list.join(",")
    );
}

/// The blocks of `model` at its values and each parameter's part of them
/// (the blocks with it doubled, less the base: exact for stiffness and
/// damping, which enter linearly), as JSON members.
/// Each output's coordinate and input gains, as JSON objects.
fn output_gains(model: &Model) -> String {
    let sys0 = model.assemble().unwrap_or_else(|e| fail(&e.to_string()));
    let gains: Vec<String> = (sys0.outputs.iter())
        .map(|o| {
            format!(
                "{{\"name\":\"{}\",\"q\":{},\"u\":{}}}",
                o.name,
                json_list(&o.coordinate_gains),
                json_list(&o.input_gains)
            )
        })
        .collect();
    gains.join(",")
}

fn blocks_json(model: &Model, params: &[usize]) -> String {
    let ok = |e: &dyn std::fmt::Display| -> ! { fail(&e.to_string()) };
    let base = model.parameter_values().unwrap_or_else(|e| ok(&e));
    let sys0 = model.assemble_with(&base).unwrap_or_else(|e| ok(&e));
    let mat = |m: &faer::Mat<f64>| {
        let rows: Vec<String> = (0..m.nrows())
            .map(|i| json_list(&(0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>()))
            .collect();
        format!("[{}]", rows.join(","))
    };
    let mut parts = Vec::new();
    for &p in params {
        let mut scale = vec![1.0; model.parameters.len()];
        scale[p] = 2.0;
        let v = model
            .parameter_values_scaled(&scale)
            .unwrap_or_else(|e| ok(&e));
        let s2 = model.assemble_with(&v).unwrap_or_else(|e| ok(&e));
        let d = |a: &faer::Mat<f64>, b: &faer::Mat<f64>| a - b;
        parts.push(format!(
            "{{\"name\":\"{}\",\"K\":{},\"C\":{},\"Kq\":{},\"Cq\":{},\"Kuu\":{},\"Cuu\":{}}}",
            model.parameters[p].name,
            mat(&d(&s2.stiffness.qq, &sys0.stiffness.qq)),
            mat(&d(&s2.damping.qq, &sys0.damping.qq)),
            mat(&d(&s2.stiffness.qu, &sys0.stiffness.qu)),
            mat(&d(&s2.damping.qu, &sys0.damping.qu)),
            mat(&d(&s2.stiffness.uu, &sys0.stiffness.uu)),
            mat(&d(&s2.damping.uu, &sys0.damping.uu)),
        ));
    }
    format!(
        "\"M\":{},\"C\":{},\"K\":{},\"Mq\":{},\"Cq\":{},\"Kq\":{},\"Muu\":{},\"Cuu\":{},\"Kuu\":{},\"parts\":[{}]",
        mat(&sys0.mass.qq),
        mat(&sys0.damping.qq),
        mat(&sys0.stiffness.qq),
        mat(&sys0.mass.qu),
        mat(&sys0.damping.qu),
        mat(&sys0.stiffness.qu),
        mat(&sys0.mass.uu),
        mat(&sys0.damping.uu),
        mat(&sys0.stiffness.uu),
        parts.join(",")
    )
}

/// The clock (GHz), from a chain of dependent scalar FMAs taken to have the
/// 4-cycle latency of every Intel core since Skylake and AMD's since Zen, and
/// the peak rate (Gflop/s) of 12 independent chains of the widest FMA.
fn machine() -> (f64, f64) {
    // Fused only where the processor has FMA (else mul_add is a library call).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn chain(n: u64, mut x: f64, m: f64, c: f64) -> f64 {
        for _ in 0..n {
            x = x.mul_add(m, c);
        }
        x
    }
    let n = 200_000_000u64;
    let (m, c) = (
        std::hint::black_box(0.999_999_9),
        std::hint::black_box(1e-9),
    );
    let t = Instant::now();
    #[cfg(target_arch = "x86_64")]
    let x = if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the processor has FMA, checked just above.
        unsafe { chain(n, 1.0, m, c) }
    } else {
        return (f64::NAN, f64::NAN);
    };
    #[cfg(not(target_arch = "x86_64"))]
    let x = (0..n).fold(1.0f64, |x, _| x.mul_add(m, c));
    let ghz = 4.0 * n as f64 / t.elapsed().as_secs_f64() / 1e9;
    std::hint::black_box(x);
    (ghz, peak_gflops())
}

#[cfg(target_arch = "x86_64")]
fn peak_gflops() -> f64 {
    use std::arch::x86_64::*;
    #[target_feature(enable = "avx512f")]
    fn avx512(n: u64) -> f64 {
        let (m, c) = (_mm512_set1_pd(0.999_999_9), _mm512_set1_pd(1e-9));
        let mut a = [_mm512_set1_pd(1.0); 12];
        for _ in 0..n {
            for v in a.iter_mut() {
                *v = _mm512_fmadd_pd(*v, m, c);
            }
        }
        a.iter().map(|v| _mm512_reduce_add_pd(*v)).sum()
    }
    #[target_feature(enable = "avx2,fma")]
    fn avx2(n: u64) -> f64 {
        let (m, c) = (_mm256_set1_pd(0.999_999_9), _mm256_set1_pd(1e-9));
        let mut a = [_mm256_set1_pd(1.0); 12];
        for _ in 0..n {
            for v in a.iter_mut() {
                *v = _mm256_fmadd_pd(*v, m, c);
            }
        }
        let mut out = [0.0; 4];
        // SAFETY: out holds four doubles.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), a[0]) };
        out.iter().sum()
    }
    let n = 50_000_000u64;
    let t = Instant::now();
    let (sink, width) = if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the processor has AVX-512F, checked just above.
        (unsafe { avx512(n) }, 8.0)
    } else if std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma")
    {
        // SAFETY: the processor has AVX2 and FMA, checked just above.
        (unsafe { avx2(n) }, 4.0)
    } else {
        return f64::NAN;
    };
    std::hint::black_box(sink);
    n as f64 * 12.0 * width * 2.0 / t.elapsed().as_secs_f64() / 1e9
}

#[cfg(not(target_arch = "x86_64"))]
fn peak_gflops() -> f64 {
    f64::NAN
}
