//! Fuzzing the record readers and the evaluation (issue 14): a valid CSV
//! record and a valid WAV record with random byte mutations, written to a
//! file and evaluated to the end. Every outcome is an evaluation with
//! finite numbers or an error — never a panic, never a NaN verdict.

use bodyvib_exposure::context::Context;
use bodyvib_exposure::evaluate::{AxisChoice, EvalOptions, evaluate, plan_axes};
use bodyvib_exposure::record::{ReadOptions, open};
use proptest::prelude::*;

fn csv() -> Vec<u8> {
    let mut s = String::from("t,x,y,z\n");
    for k in 0..600 {
        let t = k as f64 / 200.0;
        s.push_str(&format!(
            "{t},{},{},{}\n",
            (t * 3.0).sin(),
            (t * 5.0).cos(),
            (t * 7.0).sin()
        ));
    }
    s.into_bytes()
}

/// 16-bit PCM, two channels, 200 Hz.
fn wav() -> Vec<u8> {
    let n: u32 = 600;
    let mut b = Vec::new();
    b.extend_from_slice(b"RIFF");
    b.extend_from_slice(&(36 + 4 * n).to_le_bytes());
    b.extend_from_slice(b"WAVEfmt ");
    b.extend_from_slice(&16u32.to_le_bytes());
    b.extend_from_slice(&1u16.to_le_bytes());
    b.extend_from_slice(&2u16.to_le_bytes());
    b.extend_from_slice(&200u32.to_le_bytes());
    b.extend_from_slice(&800u32.to_le_bytes());
    b.extend_from_slice(&4u16.to_le_bytes());
    b.extend_from_slice(&16u16.to_le_bytes());
    b.extend_from_slice(b"data");
    b.extend_from_slice(&(4 * n).to_le_bytes());
    for k in 0..n {
        let v = ((k as f64 * 0.1).sin() * 20000.0) as i16;
        b.extend_from_slice(&v.to_le_bytes());
        b.extend_from_slice(&(-v).to_le_bytes());
    }
    b
}

fn exercise(bytes: &[u8], ext: &str, case: u64) {
    let dir = std::env::temp_dir().join(format!("bodyvib-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{case}.{ext}"));
    std::fs::write(&path, bytes).unwrap();
    let options = ReadOptions {
        fs_hz: None,
        sensitivity: Some(1.0),
    };
    let outcome = open(&path, &options).and_then(|mut source| {
        let choice = AxisChoice {
            columns: if ext == "wav" {
                vec!["x".into(), "z".into()]
            } else {
                vec![]
            },
            ..AxisChoice::default()
        };
        let axes = plan_axes(source.channels(), Context::Health, &choice)?;
        evaluate(
            source.as_mut(),
            &axes,
            &EvalOptions::default(),
            &mut |_, _| {},
        )
    });
    if let Ok(results) = outcome {
        for a in &results {
            let w = &a.weighted;
            assert!(
                w.a_w.is_finite() && w.vdv.is_finite() && w.mtvv.is_finite(),
                "{a:?}"
            );
        }
    }
    let _ = std::fs::remove_file(&path);
}

/// Cases a test: `default` in CI (a few seconds), or `BODYVIB_FUZZ_CASES`
/// for a long local run (docs/hardening.md).
fn cases(default: u32) -> u32 {
    std::env::var("BODYVIB_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(300), ..ProptestConfig::default() })]

    #[test]
    fn mutated_records_never_panic(
        wav_file in any::<bool>(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..4), 1..12),
        case in any::<u64>(),
    ) {
        let mut bytes = if wav_file { wav() } else { csv() };
        for (at, byte, op) in edits {
            if bytes.is_empty() { break; }
            let i = at.index(bytes.len());
            match op {
                0 => bytes[i] = byte,
                1 => { bytes.remove(i); }
                2 => bytes.insert(i, byte),
                _ => bytes.truncate(i),
            }
        }
        exercise(&bytes, if wav_file { "wav" } else { "csv" }, case);
    }
}
