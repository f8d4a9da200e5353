//! A day's report: the day's A(8) and VDV against the directive's action and
//! limit values and the caution zone of ISO 2631-1 Annex B.

use bodyvib_exposure::assess::Report;
use bodyvib_exposure::daily::Assessment;
use bodyvib_exposure::guidance::{HGCZ_A8, HGCZ_VDV, Zone};
use bodyvib_report::{Block, Cell, Document, Table, Tone};

use crate::table::{hours, num};

fn verdict(a: &Assessment) -> (&'static str, Tone) {
    if a.exceeds_limit {
        ("above the limit value", Tone::Bad)
    } else if a.exceeds_action {
        ("above the action value", Tone::Caution)
    } else {
        ("below the action value", Tone::Good)
    }
}

fn zone(z: Zone) -> (&'static str, Tone) {
    match z {
        Zone::Below => ("below the caution zone", Tone::Good),
        Zone::Within => ("in the caution zone: potential health risks", Tone::Caution),
        Zone::Above => ("above the caution zone: health risks likely", Tone::Bad),
    }
}

pub(super) fn day(doc: &mut Document, r: &Report) {
    doc.heading(2, "day", "The day");
    let Some(h) = &r.health else {
        doc.paragraph(format!(
            "Vibration total value a_v = {} m/s² over the day (energy-equivalent over the exposure times, ISO 2631-1 Eq. B.3); comfort (Annex C): {}.",
            num(r.comfort.a_v, 3),
            r.comfort.reactions.join(" / ")
        ));
        return;
    };
    let d = &h.directive;
    for (label, a, axis, unit) in [
        ("A(8)", &d.a8, &h.daily.a8_axis, "m/s²"),
        ("VDV", &d.vdv, &h.daily.vdv_axis, "m/s^1.75"),
    ] {
        let (words, tone) = verdict(a);
        doc.blocks.push(Block::Toned(
            format!(
                "{label} = {} {unit} ({axis} axis): {words} ({} {unit}; limit value {} {unit}).",
                num(a.value, 3),
                a.action,
                a.limit
            ),
            tone,
        ));
    }
    let row = |label: &str, a: &Assessment, axis: &str, unit: &str| {
        let (words, tone) = verdict(a);
        vec![
            Cell::from(label),
            Cell::from(format!("{} {unit}", num(a.value, 3))),
            Cell::from(axis),
            Cell::from(format!("{} {unit}", a.action)),
            Cell::from(format!("{} {unit}", a.limit)),
            Cell::toned(words, tone),
            Cell::from(hours(a.time_to_action_s)),
            Cell::from(hours(a.time_to_limit_s)),
        ]
    };
    doc.table(Table {
        id: "directive".into(),
        head: [
            "quantity",
            "the day",
            "axis",
            "action value",
            "limit value",
            "verdict",
            "action reached after",
            "limit reached after",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![
            row("A(8)", &d.a8, &h.daily.a8_axis, "m/s²"),
            row("VDV", &d.vdv, &h.daily.vdv_axis, "m/s^1.75"),
        ],
    });
    let z = &h.caution_zone;
    let (rms, rms_tone) = zone(z.rms);
    let (vdv, vdv_tone) = zone(z.vdv);
    doc.table(Table {
        id: "caution-zone".into(),
        head: [
            "ISO 2631-1 Annex B",
            "zone at this duration",
            "the day",
            "where",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![
            vec![
                Cell::from("Eq. B.1, r.m.s."),
                Cell::from(format!(
                    "{}–{} m/s² (k·a_w; {}–{} m/s² at 8 h)",
                    num(z.rms_bounds.0, 3),
                    num(z.rms_bounds.1, 3),
                    HGCZ_A8.0,
                    HGCZ_A8.1
                )),
                Cell::from(format!("A(8) {} m/s²", num(h.daily.a8, 3))),
                Cell::toned(rms, rms_tone),
            ],
            vec![
                Cell::from("Eq. B.2, VDV"),
                Cell::from(format!("{}–{} m/s^1.75", HGCZ_VDV.0, HGCZ_VDV.1)),
                Cell::from(format!("VDV {} m/s^1.75", num(h.daily.vdv, 3))),
                Cell::toned(vdv, vdv_tone),
            ],
        ],
    });
    if z.extrapolated {
        doc.note("The day's exposure lies outside Figure B.1's 10 min to 24 h: the zone is extrapolated.");
    }
    doc.table(Table::plain(
        "daily-axes",
        &["axis", "A_j(8) (m/s²)", "VDV_j (m/s^1.75)"],
        h.daily
            .axes
            .iter()
            .map(|a| vec![a.axis.clone(), num(a.a8, 4), num(a.vdv, 4)])
            .collect(),
    ));
}
