//! Fuzzing the model reader and the analyses behind it (issue 14): the
//! built-in models' files with random byte mutations and random grammar-
//! level edits (numbers made huge, tiny, negative or not numbers; names
//! swapped; entries dropped). Whatever the text, reading, assembling and
//! every analysis must answer or refuse — never panic — and an answer must
//! hold only finite numbers or say why not.

use bodyvib_core::frf::{Excitation, frequency_response};
use bodyvib_core::modal::{damped_modes, undamped_modes};
use bodyvib_core::presets::PRESETS;
use bodyvib_core::sim::Simulator;
use proptest::prelude::*;

/// Runs everything a user could run on `text`.
fn exercise(text: &str) {
    let Ok(model) = bodyvib_core::Model::from_toml(text, "fuzz") else {
        return;
    };
    let Ok(sys) = model.assemble() else {
        return;
    };
    if let Ok(m) = undamped_modes(&sys) {
        assert!(m.modes.iter().all(|m| m.omega_squared.is_finite()));
    }
    let _ = damped_modes(&sys);
    if sys.m() > 0 {
        if let Ok(r) = frequency_response(&sys, &Excitation::All, &[0.5, 4.0, 12.0]) {
            assert!(
                r.apparent_mass()
                    .iter()
                    .all(|z| z.re.is_finite() && z.im.is_finite())
            );
        }
        if let Ok(mut s) = Simulator::new(&sys, 2000.0, Default::default()) {
            let x = vec![0.1; 64];
            let blocks: Vec<&[f64]> = (0..sys.m()).map(|_| &x[..]).collect();
            let mut out = Vec::new();
            let _ = s.process(&blocks, &mut out);
            s.finish(&mut out);
        }
    }
}

/// Replacements a careless or hostile writer makes to a number or a name.
const EDITS: [&str; 12] = [
    "0", "-1", "1e308", "1e-308", "nan", "inf", "\"\"", "\"x\"", "[]", "{}", "1e999", "-0",
];

/// Cases a test: `default` in CI (a few seconds), or `BODYVIB_FUZZ_CASES`
/// for a long local run (docs/hardening.md).
fn cases(default: u32) -> u32 {
    std::env::var("BODYVIB_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(600), ..ProptestConfig::default() })]

    #[test]
    fn byte_mutations_never_panic(
        which in 0..PRESETS.len(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8),
    ) {
        let mut bytes = PRESETS[which].text.as_bytes().to_vec();
        for (at, byte, op) in edits {
            if bytes.is_empty() { break; }
            let i = at.index(bytes.len());
            match op {
                0 => bytes[i] = byte,
                1 => { bytes.remove(i); }
                _ => bytes.insert(i, byte),
            }
        }
        if let Ok(text) = String::from_utf8(bytes) {
            exercise(&text);
        }
    }

    #[test]
    fn value_edits_never_panic(
        which in 0..PRESETS.len(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0..EDITS.len()), 1..5),
    ) {
        // Replace the value after a random `=` with one of EDITS.
        let mut text = PRESETS[which].text.to_string();
        for (at, e) in edits {
            let eqs: Vec<usize> = text.match_indices(" = ").map(|(i, _)| i + 3).collect();
            if eqs.is_empty() { break; }
            let start = eqs[at.index(eqs.len())];
            let end = text[start..]
                .find([',', '\n', '}'])
                .map_or(text.len(), |k| start + k);
            text.replace_range(start..end, EDITS[e]);
        }
        exercise(&text);
    }
}
