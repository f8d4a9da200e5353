//! An hour of ISO 8608 class C road through `ride-quarter-car`, the road
//! given as a displacement profile: the wheel follows the road on average
//! (no drift), and the suspension travel's r.m.s. is the one the frequency
//! response and the road's PSD predict, (∫ G_d(f) |H(f)|² df)^½.

use bodyvib_core::frf::{Excitation, Spacing, frequency_response, grid};
use bodyvib_core::presets;
use bodyvib_core::sim::convert::MotionBlock;
use bodyvib_core::sim::profile::Profile;
use bodyvib_core::sim::signal::Psd;
use bodyvib_core::sim::{Options, Simulator};

#[test]
fn an_hour_of_road_does_not_drift_and_matches_the_frequency_response() {
    let (fs, speed, hours) = (1000.0, 20.0, 1.0);
    let names = ["suspension_travel", "tyre_deflection"].map(String::from);
    let sys = presets::load("ride-quarter-car")
        .unwrap()
        .assemble()
        .unwrap()
        .select_outputs(&names)
        .unwrap();
    let psd = Psd::road_displacement('C', speed).unwrap();
    // The profile's r.m.s. is the standard's, whatever the speed: 15 mm.
    assert!((psd.mean_square().sqrt() / 0.015_22 - 1.0).abs() < 0.01);
    let options = Options {
        given_motion: vec![true],
        ..Options::default()
    };
    let mut sim = Simulator::with_options(&sys, fs, &options).unwrap();
    let p = sim.channels().len();
    let col = |name: &str| sim.channels().iter().position(|c| c.name == name).unwrap();
    let (travel, tyre) = (col("suspension_travel_disp"), col("tyre_deflection_disp"));
    let mut road = Profile::new(psd.clone(), 7, fs).unwrap();
    let total = (hours * 3600.0 * fs) as usize;
    let last_minute = total - 60 * fs as usize;
    let (mut block, mut rows) = (MotionBlock::default(), Vec::new());
    let (mut k, mut sum_travel2, mut sum_tyre_last, mut made) = (0usize, 0.0, 0.0, 0usize);
    let mut take = |rows: &[f64], k: &mut usize| {
        for row in rows.chunks_exact(p) {
            sum_travel2 += row[travel] * row[travel];
            if *k >= last_minute {
                sum_tyre_last += row[tyre];
            }
            *k += 1;
        }
    };
    while made < total {
        let n = (total - made).min(1 << 16);
        block.clear();
        road.fill(n, &mut block);
        made += n;
        rows.clear();
        let drive = block.as_drive();
        sim.process_motion(&[drive], &mut rows).unwrap();
        take(&rows, &mut k);
    }
    block.clear();
    road.finish(&mut block);
    rows.clear();
    let drive = block.as_drive();
    sim.process_motion(&[drive], &mut rows).unwrap();
    sim.finish(&mut rows);
    take(&rows, &mut k);
    assert_eq!(k, total);
    // No drift: the tyre's mean deflection over the last minute is its
    // static one (zero in this linear model) within 1 mm.
    let mean_tyre = sum_tyre_last / (total - last_minute) as f64;
    assert!(mean_tyre.abs() < 1e-3, "mean tyre deflection {mean_tyre} m");
    // The suspension travel's r.m.s. against FRF × PSD.
    let simulated = (sum_travel2 / total as f64).sqrt();
    let freqs = grid(psd.bottom_hz(), psd.top_hz(), 4000, Spacing::Log).unwrap();
    let h = frequency_response(&sys, &Excitation::Input("road".into()), &freqs).unwrap();
    let o = h
        .outputs
        .iter()
        .find(|o| o.name == "suspension_travel")
        .unwrap();
    let y: Vec<f64> = freqs
        .iter()
        .zip(&o.values)
        .map(|(&f, v)| psd.at(f) * v.norm_sqr())
        .collect();
    let predicted: f64 = freqs
        .windows(2)
        .zip(y.windows(2))
        .map(|(f, y)| 0.5 * (y[0] + y[1]) * (f[1] - f[0]))
        .sum::<f64>()
        .sqrt();
    assert!(
        (simulated / predicted - 1.0).abs() < 0.03,
        "suspension travel r.m.s. {simulated} m simulated, {predicted} m predicted"
    );
}
