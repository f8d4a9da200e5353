//! The summary of a run as a table or JSON, and the FRF × PSD prediction.
use super::*;

/// a_w of `signal` (an input, or `<output>_acc`) from the frequency
/// response and the input PSD (`bodyvib_ride::predict`).
pub(super) fn predict(
    sys: &bodyvib_core::System,
    j: usize,
    signal: &str,
    w: Weighting,
    psd: &Psd,
) -> Option<f64> {
    let input = &sys.inputs[j].name;
    let output = if signal == format!("input {input}") {
        None
    } else {
        Some(signal.strip_suffix("_acc")?)
    };
    bodyvib_ride::predict::predicted_a_w(sys, input, output, w, psd).ok()
}

/// What a run reports, in either format.
pub(super) struct RunReport<'a> {
    pub(super) model: &'a str,
    pub(super) fs: f64,
    /// Samples simulated (the duration is samples / fs).
    pub(super) samples: u64,
    pub(super) drift_free: bool,
    pub(super) channels: &'a [bodyvib_core::sim::Channel],
    /// Per channel: sum of squares and peak.
    pub(super) plain: &'a [(f64, f64)],
    pub(super) summaries: &'a [(String, Weighting, Summary)],
    pub(super) predicted: &'a [Option<f64>],
}

pub(super) fn to_json(r: &RunReport) -> serde_json::Value {
    let RunReport {
        model,
        fs,
        samples,
        drift_free,
        channels,
        plain,
        summaries,
        predicted,
    } = *r;
    let duration = samples as f64 / fs;
    let n = (samples as f64).max(1.0);
    json!({
        "model": model,
        "fs_hz": fs,
        "duration_s": duration,
        "drift_free": drift_free,
        "channels": channels.iter().zip(plain).map(|(c, (s2, peak))| json!({
            "name": c.name, "unit": c.unit, "rms": (s2 / n).sqrt(), "peak": peak,
        })).collect::<Vec<_>>(),
        "evaluation": summaries.iter().zip(predicted).map(|((name, w, s), p)| json!({
            "signal": name, "weighting": w.name(), "a_w": s.a_w, "vdv": s.vdv, "mtvv": s.mtvv,
            "crest_factor": s.crest_factor, "peak": s.peak, "a_w_predicted": p,
        })).collect::<Vec<_>>(),
    })
}

pub(super) fn to_table(r: &RunReport) -> String {
    let RunReport {
        model,
        fs,
        samples,
        drift_free,
        channels,
        plain,
        summaries,
        predicted,
    } = *r;
    let duration = samples as f64 / fs;
    let mut out = format!(
        "{model}: {} s at {} Hz ({samples} samples)\n",
        num(duration, 5),
        num(fs, 5)
    );
    if !drift_free {
        out.push_str("note: the response depends on the integrated input motion; offsets in an acceleration record make it drift\n");
    }
    if summaries.is_empty() {
        let mut t = Table::new(
            vec![
                "channel".into(),
                "unit".into(),
                "r.m.s.".into(),
                "peak".into(),
            ],
            2,
        );
        for (c, (s2, peak)) in channels.iter().zip(plain) {
            t.push(vec![
                c.name.clone(),
                c.unit.clone(),
                num((s2 / samples as f64).sqrt(), 4),
                num(*peak, 4),
            ]);
        }
        out.push_str(&t.render());
    } else {
        let input_aw = summaries
            .iter()
            .find(|s| s.0.starts_with("input "))
            .map(|s| s.2.a_w);
        let mut t = Table::new(
            [
                "signal",
                "W",
                "a_w",
                "VDV",
                "MTVV",
                "crest",
                "a_w / input a_w",
                "from FRF×PSD",
            ]
            .map(String::from)
            .to_vec(),
            2,
        );
        let input_pred = predicted.first().copied().flatten();
        for ((name, w, s), p) in summaries.iter().zip(predicted) {
            t.push(vec![
                name.clone(),
                w.name().into(),
                num(s.a_w, 4),
                num(s.vdv, 4),
                num(s.mtvv, 4),
                num(s.crest_factor, 3),
                // A ratio only between like quantities (not a pitch over a translation).
                input_aw
                    .filter(|a| *a > 0.0 && *w != Weighting::We)
                    .map_or("-".into(), |a| format!("{} %", num(100.0 * s.a_w / a, 4))),
                match (p, input_pred) {
                    (Some(p), Some(i)) if i > 0.0 && *w != Weighting::We => {
                        format!("{} %", num(100.0 * p / i, 4))
                    }
                    _ => "-".into(),
                },
            ]);
        }
        out.push_str(&t.render());
    }
    out
}
