//! Seat-test input classes against the reference data they come from
//! (`tests/data/iso7096_2000_*`, copies of `shared/reference/data`): the
//! target PSD on the table's grid, the r.m.s. of each PSD over its band
//! (the table's own integral), and the constants as transcribed.

use bodyvib_core::sim::classes::{CLASSES, input_class};

fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split(',').map(|c| c.trim().to_string()).collect())
        .collect()
}

/// The target PSDs of EM1–EM9 at every frequency of the table, to 0.3 %
/// of each class's peak: the table was computed from Butterworth sections
/// of stated Q (HVLab's code), these are the exact Butterworth magnitudes;
/// the two differ by up to 0.25 % of the peak, on the skirts (HVLab's own
/// tolerance around the target is ±10 % of the peak).
#[test]
fn target_psd_equals_the_table() {
    let table = rows(include_str!("data/iso7096_2000_EM_target_psd.csv"));
    let header = &table[0];
    assert_eq!(header[0], "frequency_hz");
    let mut checked = 0;
    for (j, name) in header.iter().enumerate().skip(1) {
        let cells: Vec<(f64, f64)> = (table[1..].iter())
            .map(|r| (r[0].parse().unwrap(), r[j].parse().unwrap()))
            .collect();
        let peak = cells.iter().fold(0.0f64, |p, c| p.max(c.1));
        for (f, want) in cells {
            let got = input_class(name).unwrap().target_psd(f);
            assert!(
                (got - want).abs() <= 3e-3 * peak + 5e-6,
                "{name} at {f} Hz: {got} vs {want}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 9 * (table.len() - 1));
}

/// Each class's constants as the definitions table gives them, and the
/// r.m.s. of its PSD over its band against the table's integral
/// (`rms_check_m_s2`, three decimals, of the sections' PSD: 0.3 %).
#[test]
fn constants_and_band_rms_equal_the_definitions() {
    let table = rows(include_str!(
        "data/iso7096_2000_EM_input_spectra_definitions.csv"
    ));
    let h = &table[0];
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (g, rms, lo, hi, check) = (
        col("G_psd_m2s4_per_Hz"),
        col("rms_hvlab_m_s2"),
        col("band_lo_hz"),
        col("band_hi_hz"),
        col("rms_check_m_s2"),
    );
    assert_eq!(table.len() - 1, CLASSES.len());
    for row in &table[1..] {
        let name = row[0].split_whitespace().next().unwrap();
        let c = input_class(name).unwrap();
        let num = |i: usize| row[i].parse::<f64>().unwrap();
        assert_eq!(c.g, num(g), "{name}");
        assert_eq!(c.rms_m_s2, num(rms), "{name}");
        assert_eq!(c.band_hz, (num(lo), num(hi)), "{name}");
        let r = c.target_rms_m_s2();
        assert!(
            (r / num(check) - 1.0).abs() <= 3e-3,
            "{name}: {r} vs {}",
            num(check)
        );
    }
}

/// The stated r.m.s. is the PSD's own to 0.01 m/s² for every class but
/// EM7, whose level and filters are AG1's: 2.255 m/s² against the stated
/// 2.36 (AG1 states 2.26).
#[test]
fn only_em7_states_an_rms_its_psd_does_not_have() {
    for c in CLASSES {
        let gap = (c.target_rms_m_s2() - c.rms_m_s2).abs();
        if c.name == "EM7" {
            assert!(gap > 0.1, "{gap}");
        } else {
            assert!(gap < 0.011, "{}: {gap}", c.name);
        }
    }
    let (em7, ag1) = (input_class("EM7").unwrap(), input_class("AG1").unwrap());
    assert_eq!(
        (em7.g, em7.high_pass, em7.low_pass),
        (ag1.g, ag1.high_pass, ag1.low_pass)
    );
}

/// The generator's PSD: within the band, the class's shape scaled to its
/// stated r.m.s.; the built-in classes all make one.
#[test]
fn psd_for_generation_has_the_stated_rms() {
    for c in CLASSES {
        let psd = c.psd().unwrap();
        let rms = psd.mean_square().sqrt();
        assert!((rms / c.rms_m_s2 - 1.0).abs() < 1e-3, "{}: {rms}", c.name);
        let (a, b) = c.band_hz;
        assert_eq!((psd.bottom_hz(), psd.top_hz()), (a, b));
        let ratio = psd.at(5.0) / c.target_psd(5.0);
        let want = (c.rms_m_s2 / c.target_rms_m_s2()).powi(2);
        // Log–log interpolation between points 1/200 decade apart.
        assert!(
            (ratio / want - 1.0).abs() < 5e-4,
            "{}: {ratio} vs {want}",
            c.name
        );
    }
}

use bodyvib_core::sim::classes::ClassSignal;
use bodyvib_core::sim::spectra::Welch;

/// A class's signal: its r.m.s. is the stated one over the run, and its
/// Welch PSD (30 min at 100 Hz, segments of 512 samples, ~700 averages)
/// lies within HVLab's tolerance of the target, ±10 % of the target's peak,
/// at every bin in the band, for every EM class; outside the band it is
/// nearly nothing.
#[test]
fn signals_have_the_class_psd_and_rms() {
    let fs = 100.0;
    let n = 180_000;
    for c in CLASSES.iter().filter(|c| c.name.starts_with("EM")) {
        let mut s = ClassSignal::new(c, fs, 3, n as u64).unwrap();
        let x = s.samples(n);
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        assert!((rms / c.rms_m_s2 - 1.0).abs() < 1e-9, "{}: {rms}", c.name);
        let mut w = Welch::new(fs, 512, 1, 0);
        w.push(&[&x]);
        let spectra = w.spectra();
        let scale = (c.rms_m_s2 / c.target_rms_m_s2()).powi(2);
        let (a, b) = c.band_hz;
        let peak = (0..2000)
            .map(|k| scale * c.target_psd(a + (b - a) * k as f64 / 2000.0))
            .fold(0.0f64, f64::max);
        for (f, g) in spectra.frequency_hz.iter().zip(&spectra.auto[0]) {
            // Bins a window's width (2 bins) inside the band's edges.
            if *f > a + 0.4 && *f < b - 0.4 {
                let want = scale * c.target_psd(*f);
                assert!(
                    (g - want).abs() < 0.1 * peak,
                    "{} at {f} Hz: {g} vs {want}",
                    c.name
                );
            } else if *f > b + 1.0 {
                assert!(*g < 1e-3 * peak, "{} at {f} Hz: {g}", c.name);
            }
        }
    }
}

/// Different seeds give independent signals: their correlation over 10 min
/// is within what independent ones show (|ρ| < 0.05; for ~5 000
/// independent values its standard deviation is 0.014).
#[test]
fn seeds_give_independent_signals() {
    let c = input_class("EM6").unwrap();
    let n = 60_000;
    let x = ClassSignal::new(c, 100.0, 1, n as u64).unwrap().samples(n);
    let y = ClassSignal::new(c, 100.0, 2, n as u64).unwrap().samples(n);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
    let rho = dot(&x, &y) / (dot(&x, &x) * dot(&y, &y)).sqrt();
    assert!(rho.abs() < 0.05, "{rho}");
    let again = ClassSignal::new(c, 100.0, 1, n as u64).unwrap().samples(n);
    assert_eq!(x, again);
}

/// What a class signal refuses, with its message.
#[test]
fn class_signal_refusals() {
    let c = input_class("EM6").unwrap();
    let e = ClassSignal::new(c, 100.0, 1, 0).err().unwrap();
    assert_eq!(e.to_string(), "EM6: 0 samples: give 1 to 10000000000");
    let e = ClassSignal::new(c, 30.0, 1, 100).err().unwrap();
    assert_eq!(
        e.to_string(),
        "the PSD reaches 17.78 Hz, at or above the Nyquist frequency 15 Hz"
    );
}
