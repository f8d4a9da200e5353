//! The simulation against the frequency response by a second, independent
//! route: the transmissibility estimated from simulated random signals
//! (Welch's H1 = G_xy / G_xx) equals the model's frequency response where
//! the coherence is one.

use bodyvib_core::frf::{Excitation, frequency_response};
use bodyvib_core::presets;
use bodyvib_core::sim::signal::{Generator, Kind, Psd};
use bodyvib_core::sim::spectra::Welch;
use bodyvib_core::sim::{ChannelChoice, Simulator};

#[test]
fn h1_from_a_random_simulation_is_the_frequency_response() {
    let sys = presets::load("seated7-on-cushion")
        .unwrap()
        .assemble()
        .unwrap();
    let fs = 400.0;
    let n = 400 * 600;
    let psd = Psd::band(0.5, 30.0, 0.05).unwrap();
    let mut g = Generator::new(Kind::Random { psd, seed: 3 }, fs).unwrap();
    let mut a = Vec::new();
    g.fill(n, &mut a);
    let mut sim = Simulator::new(&sys, fs, ChannelChoice::default()).unwrap();
    let mut rows = Vec::new();
    sim.process(&[&a], &mut rows).unwrap();
    sim.finish(&mut rows);
    let p = sim.channels().len();
    let names: Vec<&str> = sim.channels().iter().map(|c| c.name.as_str()).collect();
    let mut welch = Welch::new(fs, 2048, 1 + sys.outputs.len(), 0);
    let outs: Vec<Vec<f64>> = sys
        .outputs
        .iter()
        .map(|o| {
            let c = names
                .iter()
                .position(|n| *n == format!("{}_acc", o.name))
                .unwrap();
            rows.iter().skip(c).step_by(p).copied().collect()
        })
        .collect();
    let mut all: Vec<&[f64]> = vec![&a];
    all.extend(outs.iter().map(Vec::as_slice));
    welch.push(&all);
    let s = welch.spectra();
    let freqs: Vec<f64> = s
        .frequency_hz
        .iter()
        .copied()
        .filter(|&f| (1.0..=25.0).contains(&f))
        .collect();
    let r = frequency_response(&sys, &Excitation::Input("floor".into()), &freqs).unwrap();
    let mut checked = 0;
    for (o, out) in sys.outputs.iter().enumerate() {
        let h1 = s.h1(o + 1);
        let coh = s.coherence(o + 1);
        let model = &r
            .outputs
            .iter()
            .find(|x| x.name == out.name)
            .unwrap()
            .values;
        for (i, f) in freqs.iter().enumerate() {
            let k = s.frequency_hz.iter().position(|x| x == f).unwrap();
            if coh[k] < 0.999 {
                continue;
            }
            let err = (h1[k] - model[i]).norm() / model[i].norm();
            assert!(
                err < 0.02,
                "{} at {f} Hz: {} against {}",
                out.name,
                h1[k],
                model[i]
            );
            checked += 1;
        }
    }
    assert!(
        checked > 300,
        "only {checked} points with coherence ≥ 0.999"
    );
}
