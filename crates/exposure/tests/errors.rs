//! Every refusal of the axis plan and of the evaluation set-up, by its
//! variant and its message (which names no command-line flag: the command
//! line words those itself).

use bodyvib_exposure::ExposureError;
use bodyvib_exposure::context::Context;
use bodyvib_exposure::evaluate::{AxisChoice, EvalOptions, evaluate, plan_axes};
use bodyvib_exposure::record::MemorySource;

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn columns(items: &[&str]) -> AxisChoice {
    AxisChoice {
        columns: names(items),
        ..AxisChoice::default()
    }
}

fn says(r: Result<impl std::fmt::Debug, ExposureError>, want: ExposureError, text: &str) {
    let e = r.unwrap_err();
    assert_eq!(e, want);
    assert_eq!(e.to_string(), text);
}

#[test]
fn axis_plans_that_cannot_be_made() {
    let health = Context::Health;
    says(
        plan_axes(&names(&["a"]), health, &columns(&["w=a"])),
        ExposureError::NotAnAxis {
            axis: "w".into(),
            context: "health",
            available: vec!["x", "y", "z"],
        },
        "`w` is not an axis of the health context (axes: x, y, z)",
    );
    says(
        plan_axes(
            &names(&["a", "b", "c", "d"]),
            health,
            &columns(&["a", "b", "c", "d"]),
        ),
        ExposureError::MoreColumnsThanAxes {
            axes: vec!["x", "y", "z"],
        },
        "more columns than axes (x, y, z)",
    );
    says(
        plan_axes(&names(&["1"]), health, &columns(&["x", "z"])),
        ExposureError::MoreAxesThanChannels(1),
        "more axes than the record's 1 channels",
    );
    says(
        plan_axes(&names(&["a", "b"]), health, &columns(&["z=a", "z=b"])),
        ExposureError::AxisTwice("z".into()),
        "axis `z` is given twice",
    );
    says(
        plan_axes(&names(&["a", "b"]), health, &AxisChoice::default()),
        ExposureError::AmbiguousColumns {
            columns: names(&["a", "b"]),
            positional: false,
        },
        "cannot tell which column is which axis (a, b): name each column's axis",
    );
}

#[test]
fn evaluation_set_ups_that_cannot_run() {
    let x = vec![0.1; 2000];
    let source = || MemorySource::new(1000.0, vec![("z".into(), x.clone())]).unwrap();
    let axes = plan_axes(&names(&["z"]), Context::Health, &AxisChoice::default()).unwrap();
    let run = |tau_s: f64| {
        let options = EvalOptions {
            tau_s,
            ..EvalOptions::default()
        };
        evaluate(&mut source(), &axes, &options, &mut |_, _| {})
    };
    says(
        run(-1.0),
        ExposureError::BadTau(-1.0),
        "τ = -1 s is not positive",
    );
    says(
        run(1e6),
        ExposureError::WindowTooLong(1e9),
        "τ·fs = 1e9 samples is too long a running window (at most 10⁸)",
    );
    says(
        MemorySource::new(
            1000.0,
            vec![("a".into(), vec![0.0; 3]), ("b".into(), vec![0.0; 2])],
        ),
        ExposureError::UnequalChannels,
        "channels of different lengths",
    );
}

#[test]
fn record_options_that_do_not_fit() {
    // The library's words; the command line adds its flags.
    assert_eq!(
        ExposureError::NoTimeColumn {
            columns: vec!["a".into(), "b".into()]
        }
        .to_string(),
        "the file has no time column (`t` or `time`; its columns: a, b): give the sampling rate"
    );
    assert_eq!(
        ExposureError::NeedsSensitivity.to_string(),
        "an integer PCM WAV file needs a sensitivity (m/s² at full scale)"
    );
    assert_eq!(
        ExposureError::BadSensitivity(-2.0).to_string(),
        "sensitivity -2 is not positive and finite"
    );
    assert_eq!(
        ExposureError::RateDisagrees {
            given_hz: 500.0,
            file_hz: "1000".into(),
            what: "time column"
        }
        .to_string(),
        "the sampling rate given (500 Hz) disagrees with the time column (1000 Hz)"
    );
}

#[test]
fn values_too_large_to_evaluate_are_an_error_not_a_verdict() {
    use bodyvib_exposure::signal::{Axis, evaluate_signal};
    // 1 s of rest, then a 4 Hz sine of amplitude A (the zero-phase
    // equaliser looks two samples ahead of its onset): at 1e78 the fourth
    // powers overflow (VDV would be infinite, or NaN), at 1e154 the squares
    // too (a_w, A(8)). Both must be refused, naming the sample.
    for amplitude in [1e78, 1e154, 1e300] {
        let x: Vec<f64> = (0..5000)
            .map(|k| {
                if k < 1000 {
                    0.0
                } else {
                    amplitude * (2.0 * std::f64::consts::PI * 4.0 * k as f64 / 1000.0).sin()
                }
            })
            .collect();
        let err = evaluate_signal(1000.0, &x, Axis::Z, Context::Health).unwrap_err();
        let ExposureError::Overflow {
            ref channel,
            sample,
        } = err
        else {
            panic!("{amplitude}: {err}")
        };
        assert_eq!(channel, "signal");
        assert!(
            (995..=1300).contains(&sample),
            "{amplitude}: sample {sample}"
        );
        assert_eq!(
            err.to_string(),
            format!(
                "sample {sample} of `signal`: the weighted values are too large to evaluate (their fourth powers overflow double precision)"
            )
        );
    }
    // Large but evaluable values are evaluated.
    let x: Vec<f64> = (0..5000)
        .map(|k| 1e70 * (2.0 * std::f64::consts::PI * 4.0 * k as f64 / 1000.0).sin())
        .collect();
    let z = evaluate_signal(1000.0, &x, Axis::Z, Context::Health).unwrap();
    assert!(z.weighted.vdv.is_finite() && z.weighted.a_w > 1e69);
}

#[test]
fn records_must_be_regular_files_with_bounded_lines() {
    use bodyvib_exposure::record::{ReadOptions, open};
    let dir = std::env::temp_dir().join(format!("bodyvib-exposure-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let read = ReadOptions {
        fs_hz: Some(1000.0),
        sensitivity: None,
    };
    // A directory, and (on Unix) a device that would never end.
    says(
        open(&dir, &read).map(|_| ()),
        ExposureError::NotRegular,
        "not a regular file (a device, FIFO or directory; `-` reads standard input)",
    );
    #[cfg(unix)]
    says(
        open(std::path::Path::new("/dev/zero"), &read).map(|_| ()),
        ExposureError::NotRegular,
        "not a regular file (a device, FIFO or directory; `-` reads standard input)",
    );
    // A 2 MiB line: refused once it passes 1 MiB, not read into memory whole.
    let long = dir.join("long.csv");
    std::fs::write(&long, vec![b'a'; 2 << 20]).unwrap();
    let err = open(&long, &read).map(|_| ()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "cannot read the file: line 1 is longer than 1048576 bytes (1 MiB): not a line of a CSV record"
    );
    // The same on a later line, named.
    let mut text = b"z\n0.5\n0.25\n".to_vec();
    text.extend(vec![b'7'; 2 << 20]);
    std::fs::write(&long, text).unwrap();
    let mut source = open(&long, &read).unwrap();
    let mut out = vec![Vec::new()];
    let err = loop {
        match source.read(1 << 16, &mut out) {
            Ok(0) => panic!("read to the end"),
            Ok(_) => continue,
            Err(e) => break e,
        }
    };
    assert!(
        err.to_string()
            .contains("line 4 is longer than 1048576 bytes"),
        "{err}"
    );
}

#[test]
fn csv_headers_people_write() {
    use bodyvib_exposure::record::{ReadOptions, open};
    let dir = std::env::temp_dir().join(format!("bodyvib-exposure-headers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, header: &str, sep: &str| {
        let path = dir.join(name);
        let mut text = format!("{header}\n");
        for k in 0..100 {
            text.push_str(&format!(
                "{}{sep}{}\n",
                k as f64 / 1000.0,
                (k as f64 * 0.1).sin()
            ));
        }
        std::fs::write(&path, text).unwrap();
        path
    };
    // A time column with its unit, in any case: the rate from it.
    for (i, header) in ["t [s],z", "Time (s),z", "TIME,z", "time_s,z"]
        .iter()
        .enumerate()
    {
        let path = write(&format!("h{i}.csv"), header, ",");
        let source = open(&path, &ReadOptions::default()).unwrap();
        assert_eq!(source.channels(), ["z".to_string()], "{header}");
        assert!((source.fs_hz() - 1000.0).abs() < 1e-6, "{header}");
    }
    // Other separators are named, not read as one column.
    for (name, header, sep, shown) in [
        ("semi.csv", "t;z", ";", "`;`"),
        ("tab.csv", "t\tz", "\t", "tabs"),
    ] {
        let path = write(name, header, sep);
        let err = open(&path, &ReadOptions::default())
            .map(|_| ())
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "line 1: the columns are separated by {shown}: write them separated by commas (and decimals with a point)"
            )
        );
    }
}
