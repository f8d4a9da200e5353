//! The ISO 5982 reference curve against its evaluation in the shared
//! reference data (`tests/data/iso5982_2001_stht_target_from_annexC_tf_third_octave.csv`,
//! computed independently from the same coefficients and rounded to four
//! decimals in modulus and two in phase), and against the two values of
//! the standard's Table 3 that the transcriber quotes (1.45 at 4 Hz, 1.47
//! at 5 Hz, to the 0.05 the transcriber states).

use bodyvib_core::frf::polar_deg;
use bodyvib_core::reference::iso5982_stht;

#[test]
fn third_octave_values_match_the_reference_data() {
    let text = include_str!("data/iso5982_2001_stht_target_from_annexC_tf_third_octave.csv");
    let mut rows = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
    {
        let v: Vec<f64> = line.split(',').map(|x| x.trim().parse().unwrap()).collect();
        let (modulus, phase) = polar_deg(iso5982_stht(v[0]));
        assert!(
            (modulus - v[1]).abs() <= 5.1e-5,
            "{} Hz: {modulus} against {}",
            v[0],
            v[1]
        );
        assert!(
            (phase - v[2]).abs() <= 5.1e-3,
            "{} Hz: {phase}° against {}°",
            v[0],
            v[2]
        );
        rows += 1;
    }
    assert_eq!(rows, 17); // 0.5 to 20 Hz
}

#[test]
fn near_table_3_where_the_transcriber_checked() {
    assert!((iso5982_stht(4.0).norm() - 1.45).abs() < 0.05);
    assert!((iso5982_stht(5.0).norm() - 1.47).abs() < 0.05);
}
