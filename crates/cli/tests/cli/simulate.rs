//! `bodyvib simulate` as a user runs it: the CSV contract, the response to a
//! sine against `bodyvib frf`, evaluation, and refusals. (Issue 4.)

use crate::util::{Dir, bodyvib};

fn csv_columns(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, v) in cols.iter_mut().zip(line.split(',')) {
            c.push(v.parse::<f64>().unwrap());
        }
    }
    (header, cols)
}

#[test]
fn the_csv_has_the_contract_columns_and_one_row_a_sample() {
    let dir = Dir::new();
    let out = dir.path().join("sim.csv");
    let o = out.to_str().unwrap();
    let run = bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "4:1",
        "--duration",
        "5s",
        "--fs",
        "500",
        "--output",
        o,
    ]);
    assert_eq!(run.ok(), "");
    let (header, cols) = csv_columns(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(
        header,
        [
            "time_s",
            "head_vertical_disp",
            "head_vertical_vel",
            "head_vertical_acc",
            "head_pitch_disp",
            "head_pitch_vel",
            "head_pitch_acc",
            "seat_force"
        ]
    );
    assert_eq!(cols[0].len(), 2500);
    assert_eq!(cols[0][0], 0.0);
    assert!((cols[0][2499] - 4.998).abs() < 1e-9);
}

/// The steady response to `--sine 4:1` has the amplitude of `bodyvib frf` at 4 Hz.
#[test]
fn a_sine_through_the_cli_matches_frf() {
    let frf = bodyvib(&["frf", "seated7", "--frequencies", "4", "--format", "json"]).json();
    let t = frf["transmissibility"]["head_vertical"]["magnitude"][0]
        .as_f64()
        .unwrap();
    let m = frf["apparent_mass"]["magnitude"][0].as_f64().unwrap();
    let dir = Dir::new();
    let out = dir.path().join("sim.csv");
    let o = out.to_str().unwrap();
    bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "4:2",
        "--duration",
        "50",
        "--output",
        o,
    ])
    .ok();
    let (header, cols) = csv_columns(&std::fs::read_to_string(&out).unwrap());
    let col = |name: &str| &cols[header.iter().position(|h| h == name).unwrap()];
    // The last 10 s (40 cycles): the peak is the amplitude.
    let peak = |c: &[f64]| c[40_000..].iter().fold(0.0f64, |p, v| p.max(v.abs()));
    assert!((peak(col("head_vertical_acc")) / (2.0 * t) - 1.0).abs() < 2e-3);
    assert!((peak(col("seat_force")) / (2.0 * m) - 1.0).abs() < 2e-3);
}

#[test]
fn evaluate_puts_input_and_outputs_side_by_side() {
    let j = bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "5:1",
        "--duration",
        "30",
        "--evaluate",
        "--format",
        "json",
    ])
    .json();
    let e = j["evaluation"].as_array().unwrap();
    let names: Vec<&str> = e.iter().map(|x| x["signal"].as_str().unwrap()).collect();
    assert_eq!(names, ["input seat", "head_vertical_acc", "head_pitch_acc"]);
    assert_eq!(e[0]["weighting"], "Wk");
    assert_eq!(e[2]["weighting"], "We");
    // The input: a 5 Hz sine of peak 1 weighted by |Wk(5 Hz)| ≈ 1.04 (ISO 8041-1).
    let aw = e[0]["a_w"].as_f64().unwrap();
    assert!((aw - 1.0 / 2f64.sqrt() * 1.04).abs() < 0.01, "{aw}");
    assert_eq!(j["drift_free"], true);
}

#[test]
fn records_drive_inputs() {
    let dir = Dir::new();
    let text: String = std::iter::once("z".to_string())
        .chain((0..5000).map(|i| {
            format!(
                "{}",
                (2.0 * std::f64::consts::PI * 3.0 * i as f64 / 1000.0).sin()
            )
        }))
        .collect::<Vec<_>>()
        .join("\n");
    let rec = dir.write("floor.csv", &text);
    let spec = format!("seat={}", rec.display());
    let j = bodyvib(&[
        "simulate",
        "seated7",
        "--input",
        &spec,
        "--record-fs",
        "1000",
        "--format",
        "json",
    ])
    .json();
    assert_eq!(j["duration_s"], 5.0);
    assert_eq!(j["fs_hz"], 1000.0);
}

#[test]
fn refusals_are_one_line() {
    bodyvib(&["simulate", "seated7", "--sine", "4"]).error_with(&["--sine", "F:A"]);
    bodyvib(&["simulate", "seated7", "--sine", "0:1"]).error_with(&["--sine", "positive"]);
    bodyvib(&["simulate", "seated7", "--sine", "4:1", "--on", "floor"])
        .error_with(&["no input `floor`", "seat"]);
    bodyvib(&["simulate", "seated7", "--sine", "4:1", "--fs", "30"]).error_with(&[
        "too low",
        "20.3597 Hz",
        "40.7194 Hz",
    ]);
    bodyvib(&["simulate", "seated7"]).error_with(&["nothing drives the model"]);
    bodyvib(&["simulate", "seated7", "--sine", "4:1", "--duration", "1"])
        .error_with(&["shorter than the period of the model's lowest mode"]);
    bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "4:1",
        "--duration",
        "8 parsecs",
    ])
    .error_with(&["--duration", "not a duration"]);
    bodyvib(&["simulate", "seated7", "--input", "seat"]).error_with(&["NAME=FILE"]);
    let dir = Dir::new();
    let rec = dir.write("two.csv", "a,b\n1,2\n3,4\n");
    let spec = format!("seat={}", rec.display());
    bodyvib(&[
        "simulate",
        "seated7",
        "--input",
        &spec,
        "--record-fs",
        "100",
    ])
    .error_with(&["several columns (a, b)"]);
    let nan = dir.write("nan.csv", "z\n1\nnan\n");
    let spec = format!("seat={}", nan.display());
    bodyvib(&[
        "simulate",
        "seated7",
        "--input",
        &spec,
        "--record-fs",
        "100",
    ])
    .error_with(&["line 3", "not a finite number"]);
    // Nothing half-written.
    let out = dir.path().join("short.csv");
    bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "4:1",
        "--duration",
        "1",
        "--output",
        out.to_str().unwrap(),
    ])
    .error();
    assert!(!out.exists());
    assert!(
        !dir.listing().iter().any(|f| f.contains("short")),
        "{:?}",
        dir.listing()
    );
}

/// SEAT two ways: simulated a_w at the seat pan over the floor's, and the
/// same from the frequency response and the input PSD. A 300 s record with
/// an 18 Hz band leaves about 1/√(2·18·300) ≈ 1 % of statistical spread in
/// each a_w; they agree within 2 %.
/// `key` of the row of `signal` in `simulate --evaluate --format json`.
fn evaluated(j: &serde_json::Value, signal: &str, key: &str) -> f64 {
    let rows = j["evaluation"].as_array().unwrap();
    rows.iter().find(|x| x["signal"] == signal).unwrap()[key]
        .as_f64()
        .unwrap()
}

#[test]
fn seat_from_simulation_equals_seat_from_the_frequency_response() {
    let j = bodyvib(&[
        "simulate",
        "seated7-on-cushion",
        "--random",
        "2-20:0.05",
        "--duration",
        "300",
        "--seed",
        "3",
        "--evaluate",
        "--format",
        "json",
    ])
    .json();
    let get = |name: &str, key: &str| evaluated(&j, name, key);
    let simulated = get("seat_vertical_acc", "a_w") / get("input floor", "a_w");
    let predicted = get("seat_vertical_acc", "a_w_predicted") / get("input floor", "a_w_predicted");
    assert!(
        (simulated / predicted - 1.0).abs() < 0.02,
        "{simulated} vs {predicted}"
    );
    // The input's own a_w: (∫ G |Wk|² df)^½ against the record.
    assert!((get("input floor", "a_w") / get("input floor", "a_w_predicted") - 1.0).abs() < 0.03);
}

/// An EN ISO 7096 input class on a suspension seat (180 s, as a test run):
/// the seat's SEAT-like ratio from the simulation against the FRF × PSD
/// prediction of the same class's PSD; the platform's a_w, which the class
/// scaling fixes through its unweighted r.m.s., against the prediction.
#[test]
fn an_input_class_drives_a_seat() {
    let j = bodyvib(&[
        "simulate",
        "seated7-on-suspension-seat",
        "--input-class",
        "EM6",
        "--duration",
        "180",
        "--seed",
        "5",
        "--evaluate",
        "--format",
        "json",
    ])
    .json();
    let get = |name: &str, key: &str| evaluated(&j, name, key);
    let seat = get("seat_vertical_acc", "a_w") / get("input floor", "a_w");
    let predicted = get("seat_vertical_acc", "a_w_predicted") / get("input floor", "a_w_predicted");
    assert!(
        (seat / predicted - 1.0).abs() < 0.05,
        "{seat} vs {predicted}"
    );
    assert!((get("input floor", "a_w") / get("input floor", "a_w_predicted") - 1.0).abs() < 0.01);
    bodyvib(&["simulate", "seated7", "--input-class", "EM10"]).error_with(&[
        "--input-class EM10: no such class (classes: EM1, EM2,",
        "AG3)",
    ]);
    bodyvib(&["simulate", "seated7", "--input-class", "EM6", "--fs", "30"]).error_with(&[
        "--input-class EM6: the PSD reaches 17.78 Hz, at or above the Nyquist frequency 15 Hz",
    ]);
}

#[test]
fn synthetic_inputs_and_their_refusals() {
    for args in [
        vec!["--sweep", "1-10:1"],
        vec!["--shock", "5:0.05@2"],
        vec!["--road", "B", "--speed", "15"],
        vec!["--random", "1-30:0.01"],
    ] {
        let mut all = vec!["simulate", "seated7", "--duration", "10"];
        all.extend(args.iter().copied());
        bodyvib(&all).ok();
    }
    bodyvib(&["simulate", "seated7", "--road", "J", "--speed", "15"])
        .error_with(&["--road", "A–H"]);
    bodyvib(&["simulate", "seated7", "--random", "1-600:0.1"]).error_with(&["Nyquist"]);
    bodyvib(&["simulate", "seated7", "--random", "1-20"]).error_with(&["--random"]);
    bodyvib(&["simulate", "seated7", "--sine", "4:1", "--random", "1-20:1"]).error();
}

/// Velocity and displacement records of a 4 Hz sine drive the model like
/// the acceleration record would: the steady head acceleration has the
/// amplitude of `bodyvib frf`.
#[test]
fn velocity_and_displacement_records() {
    let frf = bodyvib(&["frf", "seated7", "--frequencies", "4", "--format", "json"]).json();
    let t = frf["transmissibility"]["head_vertical"]["magnitude"][0]
        .as_f64()
        .unwrap();
    let w = 2.0 * std::f64::consts::PI * 4.0;
    let dir = Dir::new();
    for (kind, scale, f) in [("velocity", 1.0 / w, 0), ("displacement", 1.0 / (w * w), 1)] {
        // Acceleration amplitude 1: velocity −cos/ω, displacement −sin/ω².
        let text: String = std::iter::once("z".to_string())
            .chain((0..50_000).map(|i| {
                let ph = w * i as f64 / 1000.0;
                format!(
                    "{}",
                    if f == 0 {
                        -scale * ph.cos()
                    } else {
                        -scale * ph.sin()
                    }
                )
            }))
            .collect::<Vec<_>>()
            .join("\n");
        let rec = dir.write(&format!("{kind}.csv"), &text);
        let out = dir.path().join(format!("{kind}-out.csv"));
        let spec = format!("seat={}", rec.display());
        bodyvib(&[
            "simulate",
            "seated7",
            "--input",
            &spec,
            "--record-fs",
            "1000",
            "--kind",
            kind,
            "--output",
            out.to_str().unwrap(),
        ])
        .ok();
        let body = std::fs::read_to_string(&out).unwrap();
        let mut lines = body.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let idx = header
            .iter()
            .position(|h| *h == "head_vertical_acc")
            .unwrap();
        let col: Vec<f64> = lines
            .map(|l| l.split(',').nth(idx).unwrap().parse().unwrap())
            .collect();
        assert_eq!(col.len(), 50_000);
        let peak = col[40_000..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak / t - 1.0).abs() < 2e-3, "{kind}: {peak} vs {t}");
    }
}

/// The suspension seat's resonance, from `frf`'s peaks, sits near the
/// single-mass estimate √(k/m)/2π with the whole supported mass on the seat
/// spring (15 kN/m, 87.6 kg: 2.09 Hz); the rigid seat is the occupant alone.
#[test]
fn seat_resonance_and_the_rigid_seat() {
    let j = bodyvib(&["frf", "seated7-on-suspension-seat", "--format", "json"]).json();
    let f = j["peaks"]["seat_vertical"]["frequency_hz"]
        .as_f64()
        .unwrap();
    let estimate = (15000.0f64 / 87.6).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((f / estimate - 1.0).abs() < 0.1, "{f} vs {estimate}");
    let rigid = bodyvib(&[
        "frf",
        "seated7-on-rigid-seat",
        "--frequencies",
        "1,4",
        "--format",
        "json",
    ])
    .json();
    let alone = bodyvib(&["frf", "seated7", "--frequencies", "1,4", "--format", "json"]).json();
    for i in 0..2 {
        let a = rigid["apparent_mass"]["magnitude"][i].as_f64().unwrap();
        let b = alone["apparent_mass"]["magnitude"][i].as_f64().unwrap();
        assert!((a / b - 1.0).abs() < 1e-12);
    }
}

#[test]
fn coarse_sampling_is_warned_about_after_a_successful_run() {
    let run = bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "4:1",
        "--fs",
        "100",
        "--duration",
        "10",
    ]);
    assert!(run.success());
    assert!(
        run.stderr
            .starts_with("bodyvib: warning: 100.00 Hz is less than 20 times"),
        "{}",
        run.stderr
    );
}

/// The issue-12 report as a user ran it: a 5 cm/s base displacement ramp
/// (20 s at 1 kHz) given with `--kind displacement` ended at 1.262 m and
/// 0.0631 m/s. It must end at 1.000 m and 0.050 m/s, the mass with it, from
/// either start.
#[test]
fn a_displacement_ramp_record_ends_where_it_ends() {
    let dir = Dir::new();
    let model = dir.write(
        "cushion.toml",
        "format = \"bodyvib-model/1\"\n\
         coordinates = [{ name = \"z\", unit = \"m\" }]\n\
         inputs = [{ name = \"seat\", symbol = \"u\", unit = \"m\" }]\n\
         inertias = [{ value = 55, motion = \"z\" }]\n\
         elements = [{ stiffness = 54282.8, damping = 1036.7, stretch = \"z - u\" }]\n\
         outputs = [{ name = \"mass\", motion = \"z\" }, { name = \"base\", motion = \"u\" }]\n",
    );
    let mut ramp = String::from("t,u\n");
    for k in 0..=20_000 {
        ramp.push_str(&format!(
            "{},{}\n",
            k as f64 / 1000.0,
            0.05 * k as f64 / 1000.0
        ));
    }
    let rec = dir.write("ramp.csv", &ramp);
    let out = dir.path().join("out.csv");
    for start in ["consistent", "rest"] {
        let run = bodyvib(&[
            "simulate",
            model.to_str().unwrap(),
            "--input",
            &format!("seat={}", rec.display()),
            "--kind",
            "displacement",
            "--start",
            start,
            "--output",
            out.to_str().unwrap(),
        ]);
        assert_eq!(run.ok(), "");
        let (h, cols) = csv_columns(&std::fs::read_to_string(&out).unwrap());
        let last = |name: &str| {
            *cols[h.iter().position(|c| c == name).unwrap()]
                .last()
                .unwrap()
        };
        assert_eq!(cols[0].len(), 20_001);
        assert!((last("base_disp") - 1.0).abs() < 1e-9, "{start}");
        assert!((last("base_vel") - 0.05).abs() < 1e-9, "{start}");
        assert!((last("mass_disp") - 1.0).abs() < 1e-6, "{start}");
        assert!((last("mass_vel") - 0.05).abs() < 1e-7, "{start}");
        // From rest the mass starts still; moving with the base, at 5 cm/s.
        let first = cols[h.iter().position(|c| c == "mass_vel").unwrap()][0];
        let want = if start == "rest" { 0.0 } else { 0.05 };
        assert!((first - want).abs() < 1e-9, "{start}: {first}");
    }
    let bad = bodyvib(&[
        "simulate",
        model.to_str().unwrap(),
        "--sine",
        "2:1",
        "--start",
        "still",
    ]);
    assert!(!bad.success());
    assert!(
        bad.stderr.contains("invalid value 'still' for '--start"),
        "{}",
        bad.stderr
    );
}

/// `--road` is a displacement profile: the absolute displacements are
/// centimetres, like the class C profile, not metres.
#[test]
fn a_road_moves_the_car_by_centimetres() {
    let run = bodyvib(&[
        "simulate",
        "ride-quarter-car",
        "--road",
        "C",
        "--speed",
        "20",
        "--duration",
        "300",
        "--outputs",
        "floor_vertical,tyre_deflection,tyre_load",
        "--format",
        "json",
    ])
    .json();
    let rms = |name: &str| {
        run["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .unwrap()["rms"]
            .as_f64()
            .unwrap()
    };
    let floor = rms("floor_vertical_disp");
    assert!((0.005..0.05).contains(&floor), "floor r.m.s. {floor} m");
    // The dynamic tyre load is the road's force on the tyre.
    assert!((rms("tyre_load_disp") / rms("road_force") - 1.0).abs() < 1e-9);
    assert!((rms("tyre_deflection_disp") * 200_000.0 / rms("road_force") - 1.0).abs() < 1e-9);
}

/// Reads an NPY file as the format's specification says: magic, version
/// 1.0, a little-endian u16 header length, a Python dict literal, then the
/// data (here float32, C order).
fn read_npy(bytes: &[u8]) -> (Vec<usize>, Vec<f32>) {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + len) % 64, 0, "header not aligned");
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    assert!(header.ends_with('\n'));
    assert!(header.contains("'descr': '<f4'") && header.contains("'fortran_order': False"));
    let shape = header
        .split("'shape': (")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap();
    let shape: Vec<usize> = shape
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse().unwrap())
        .collect();
    let data = bytes[10 + len..]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    (shape, data)
}

/// `--output FILE.npy` and `FILE.wav` hold the CSV's values to float32
/// precision, one column per channel, with names, units and rate in the
/// sidecar `FILE.json`; the format follows the extension.
#[test]
fn binary_outputs_equal_the_csv() {
    let dir = Dir::new();
    let run = |name: &str| {
        let path = dir.path().join(name);
        let args = [
            "simulate",
            "seated7-on-cushion",
            "--random",
            "1-20:0.05",
            "--duration",
            "20",
            "--output",
            path.to_str().unwrap(),
        ];
        assert_eq!(bodyvib(&args).ok(), "");
        path
    };
    let (header, cols) = csv_columns(&std::fs::read_to_string(run("a.csv")).unwrap());
    let channels = header.len() - 1;
    let rows = cols[0].len();
    assert_eq!(rows, 20_000);
    let close = |got: f32, want: f64, what: &str| {
        assert!(
            (got as f64 - want).abs() <= 1e-7 * want.abs() + 1e-30,
            "{what}: {got} against {want}"
        );
    };
    let npy = std::fs::read(run("a.npy")).unwrap();
    let (shape, data) = read_npy(&npy);
    assert_eq!(shape, [rows, channels]);
    for r in (0..rows).step_by(37) {
        for c in 0..channels {
            close(data[r * channels + c], cols[c + 1][r], "npy");
        }
    }
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("a.json")).unwrap()).unwrap();
    assert_eq!(meta["format"], "npy");
    assert_eq!(meta["fs_hz"].as_f64(), Some(1000.0));
    assert_eq!(meta["samples"].as_u64(), Some(rows as u64));
    let names: Vec<&str> = meta["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        header[1..].iter().map(String::as_str).collect::<Vec<_>>()
    );
    assert_eq!(meta["channels"][0]["unit"], "m");
    let wav = run("b.wav");
    let mut reader = hound::WavReader::open(&wav).unwrap();
    let spec = reader.spec();
    assert_eq!(
        (
            spec.channels as usize,
            spec.sample_rate,
            spec.bits_per_sample
        ),
        (channels, 1000, 32)
    );
    assert_eq!(spec.sample_format, hound::SampleFormat::Float);
    let samples: Vec<f32> = reader.samples::<f32>().map(Result::unwrap).collect();
    assert_eq!(samples.len(), rows * channels);
    for r in (0..rows).step_by(41) {
        for c in 0..channels {
            close(samples[r * channels + c], cols[c + 1][r], "wav");
        }
    }
    let meta = std::fs::read_to_string(dir.path().join("b.json")).unwrap();
    assert!(meta.contains("\"format\": \"wav\""));
    // Nothing else is left in the folder (no temporary files).
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["a.csv", "a.json", "a.npy", "b.json", "b.wav"]);
}

/// A WAV file's limits, said up front in one line.
#[test]
fn wav_limits_are_refused_up_front() {
    let dir = Dir::new();
    let out = dir.path().join("long.wav");
    let run = bodyvib(&[
        "simulate",
        "ride-quarter-car",
        "--sine",
        "2:1",
        "--duration",
        "24h",
        "--output",
        out.to_str().unwrap(),
    ]);
    run.error_with(&["long.wav", "more than a WAV file holds (4 GiB): write .npy"]);
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    let run = bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "2:1",
        "--fs",
        "999.5",
        "--output",
        out.to_str().unwrap(),
    ]);
    run.error_with(&["a WAV file needs a whole sampling rate in Hz, not 999.5 Hz"]);
}

/// `simulate --plot`: time histories, PSDs, and the simulated
/// transmissibility beside the frequency response, in one figure.
#[test]
fn plot_shows_simulation_beside_the_frequency_response() {
    let dir = Dir::new();
    let svg = dir.path().join("sim.svg");
    let run = bodyvib(&[
        "simulate",
        "seated7-on-cushion",
        "--random",
        "1-20:0.05",
        "--duration",
        "120",
        "--outputs",
        "seat_vertical",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    run.ok();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") || text.starts_with("<?xml"));
    for title in [
        "input floor acceleration",
        "input floor: PSD (Welch",
        "seat_vertical / floor: transmissibility",
        "seat_vertical / floor: coherence",
        "from the simulation (H1)",
        "frequency response",
    ] {
        assert!(text.contains(title), "no {title:?} in the figure");
    }
    let bad = dir.path().join("sim.pdf");
    bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "2:1",
        "--plot",
        bad.to_str().unwrap(),
    ])
    .error_with(&["sim.pdf: --plot writes .svg or .png files"]);
}

/// A synthetic signal above the Nyquist frequency would be folded onto a
/// lower frequency by sampling (600 Hz at 1 kHz plays as 400 Hz): refused.
#[test]
fn signals_above_the_nyquist_frequency_are_refused() {
    let m = bodyvib(&["simulate", "seated7", "--sine", "600:1", "--fs", "1000"])
        .error()
        .to_string();
    assert_eq!(
        m,
        "--sine: the sine's frequency 600 Hz is at or above the Nyquist frequency 500 Hz (half the sampling rate): raise the sampling rate"
    );
    let m = bodyvib(&["simulate", "seated7", "--sweep", "1-500:1", "--fs", "1000"])
        .error()
        .to_string();
    assert_eq!(
        m,
        "--sweep: the sweep's highest frequency 500 Hz is at or above the Nyquist frequency 500 Hz (half the sampling rate): raise the sampling rate"
    );
    let m = bodyvib(&["simulate", "seated7", "--sweep", "1-inf:1"])
        .error()
        .to_string();
    assert_eq!(
        m,
        "--sweep: a sweep needs positive finite frequencies and duration"
    );
}

/// A run longer than the stated bound is refused up front, not run until
/// killed (below it a run streams in constant memory).
#[test]
fn runs_beyond_the_bound_are_refused_up_front() {
    let m = bodyvib(&["simulate", "seated7", "--sine", "4:1", "--fs", "1e12"])
        .error()
        .to_string();
    assert_eq!(
        m,
        "seated7: 60000000000000 samples is more than the 10000000000 one run may simulate (duration × sampling rate)"
    );
    let m = bodyvib(&[
        "simulate",
        "seated7",
        "--sine",
        "4:1",
        "--duration",
        "1000000h",
    ])
    .error()
    .to_string();
    assert_eq!(
        m,
        "seated7: 3600000000000 samples is more than the 10000000000 one run may simulate (duration × sampling rate)"
    );
}
