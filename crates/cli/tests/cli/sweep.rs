//! `sweep`: reproducible rows whatever the threads, frequencies that scale
//! as the closed form says, and its errors.

use crate::util::bodyvib;

fn rows(args: &[&str]) -> Vec<Vec<String>> {
    let out = bodyvib(args).ok().to_string();
    out.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn the_same_seed_gives_the_same_rows_on_any_number_of_threads() {
    let base = [
        "sweep",
        "seated7",
        "--vary",
        "all-stiffness=0.8..1.2",
        "--vary",
        "c1z=0.5..2",
        "--samples",
        "300",
        "--seed",
        "9",
    ];
    let one = rows(&[&base[..], &["--threads", "1"]].concat());
    let two = rows(&[&base[..], &["--threads", "2"]].concat());
    assert_eq!(one, two);
    assert_eq!(one.len(), 301);
    assert_eq!(one[0][..3], ["variant", "k1x", "k4x"]);
    assert_eq!(
        one[0][one[0].len() - 6..],
        [
            "apparent_mass_peak_hz",
            "apparent_mass_peak_kg",
            "head_vertical_peak_hz",
            "head_vertical_peak",
            "head_pitch_peak_hz",
            "head_pitch_peak"
        ]
    );
    let mut reseeded = base.to_vec();
    reseeded[9] = "10";
    let other = rows(&reseeded);
    assert_ne!(one[1], other[1]);
}

/// K scaled by exactly 4 doubles every natural frequency (M unchanged).
#[test]
fn scaling_every_stiffness_scales_the_frequencies_by_its_root() {
    let base = rows(&["sweep", "seated7", "--vary", "k1x=1..1", "--samples", "1"]);
    let four = rows(&[
        "sweep",
        "seated7",
        "--vary",
        "all-stiffness=4..4",
        "--samples",
        "1",
    ]);
    let col = |r: &Vec<Vec<String>>, name: &str| r[0].iter().position(|h| h == name).unwrap();
    for k in 1..=7 {
        let name = format!("f{k}_hz");
        let a: f64 = base[1][col(&base, &name)].parse().unwrap();
        let b: f64 = four[1][col(&four, &name)].parse().unwrap();
        assert!((b / a - 2.0).abs() < 1e-9, "{name}: {a} -> {b}");
    }
    // Table 1 as printed: the first mode at 2.7236 rad/s.
    let f1: f64 = base[1][col(&base, "f1_hz")].parse().unwrap();
    assert!((f1 * 2.0 * std::f64::consts::PI - 2.7236).abs() < 1e-3);
}

/// An attached model's parameter by its prefix: at factor 2 on the
/// occupant's seat spring the rows equal those of a file setting it so.
#[test]
fn an_attached_parameter_is_varied_by_its_prefixed_name() {
    let r = rows(&[
        "sweep",
        "seated7-on-cushion",
        "--vary",
        "occupant.k1z=2..2",
        "--samples",
        "1",
    ]);
    assert_eq!(r[0][1], "occupant.k1z");
    assert_eq!(r[1][1], "242600.0");
    let dir = crate::util::Dir::new();
    let text = include_str!("../../../core/models/seated7-on-cushion.toml").replace(
        "inputs = { seat = \"zs\" }",
        "inputs = { seat = \"zs\" }\nparameters = { k1z = 242600.0 }",
    );
    let path = dir.write("stiff.toml", &text);
    let s = rows(&[
        "sweep",
        path.to_str().unwrap(),
        "--vary",
        "kc=1..1",
        "--samples",
        "1",
    ]);
    assert_eq!(r[1][2..], s[1][2..]);
}

#[test]
fn sweep_errors() {
    bodyvib(&["sweep", "seated7", "--vary", "k9=0.8..1.2"]).error_with(&[
        "--vary k9=0.8..1.2",
        "no parameter `k9`",
        "k1x",
    ]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=0.8"]).error_with(&[
        "--vary k1x=0.8",
        "expected LO..HI, uniform(LO,HI), normal(MEAN,SD)",
    ]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x"]).error_with(&["expected NAME=DISTRIBUTION"]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=normal(1,0.5)"]).error_with(&[
        "normal(1, 0.5)",
        "2.00 standard deviations above zero",
        "use lognormal(1, 0.5)",
    ]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=lognormal(1)"])
        .error_with(&["lognormal takes 2 numbers, not 1"]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=gamma(1,2)"])
        .error_with(&["no distribution `gamma`"]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=normal(1,0.1"]).error_with(&["closing `)`"]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=truncnormal(1,0.1,2,3)"])
        .error_with(&["almost no probability"]);
    bodyvib(&["sweep", "seated7", "--vary", "group:bones=0.9..1.1"]).error_with(&[
        "no parameter of the model is in group `bones`",
        "its groups: masses",
    ]);
    bodyvib(&["sweep", "seated-upright", "--vary", "group:masses=0.9..1.1"])
        .error_with(&["its file names no groups"]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=1.2..0.8"]).error_with(&["0 < LO <= HI"]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=a..2"]).error_with(&["`a` is not a number"]);
    bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "k1x=1..2",
        "--vary",
        "all-stiffness=1..2",
    ])
    .error_with(&["`k1x` is varied twice"]);
    bodyvib(&["sweep", "seated7", "--vary", "k1x=1..2", "--samples", "0"])
        .error_with(&["--samples 0"]);
    bodyvib(&["sweep", "seated7"]).error_with(&["--vary"]);
}

/// Work refused up front rather than run until killed.
#[test]
fn sweep_sizes_and_threads_are_bounded() {
    let m = bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "all-stiffness=0.9..1.1",
        "--samples",
        "1000000001",
    ])
    .error()
    .to_string();
    assert_eq!(
        m,
        "--samples 1000000001: at most 1000000000 variants in one sweep"
    );
    let m = bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "all-stiffness=0.9..1.1",
        "--threads",
        "1000000",
    ])
    .error()
    .to_string();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(
        m,
        format!(
            "--threads 1000000: give 1 to {} (4 per core on this machine's {cores})",
            4 * cores
        )
    );
}

/// More variants than one chunk: every row, in order, as one variant at a
/// time would give them.
#[test]
fn a_sweep_larger_than_a_chunk_streams_every_row_in_order() {
    let run = |samples: &str| {
        bodyvib(&[
            "sweep",
            "seated7",
            "--vary",
            "all-stiffness=0.9..1.1",
            "--samples",
            samples,
            "--points",
            "20",
        ])
        .ok()
        .to_string()
    };
    let big = run("16390");
    let lines: Vec<&str> = big.lines().collect();
    assert_eq!(lines.len(), 16391);
    for (i, line) in lines[1..].iter().enumerate() {
        assert!(line.starts_with(&format!("{i},")), "row {i}: {line}");
    }
    // The seed fixes each variant: the first rows are those of a small sweep.
    let small = run("5");
    assert_eq!(&lines[..6], &small.lines().collect::<Vec<_>>()[..]);
}

#[test]
fn the_sweep_figure_counts_every_variant() {
    let dir = crate::util::Dir::new();
    let svg = dir.path().join("s.svg");
    let csv = dir.path().join("s.csv");
    crate::util::bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "k1z=0.5..2",
        "--samples",
        "300",
        "--plot",
        svg.to_str().unwrap(),
        "--output",
        csv.to_str().unwrap(),
    ])
    .ok();
    let text = std::fs::read_to_string(&svg).unwrap();
    for t in [
        "seated7: 300 variants",
        "f1_hz",
        "apparent_mass_peak_kg",
        "apparent_mass_peak_hz against k1z (300 variants)",
        "k1z (N/m)",
    ] {
        assert!(text.contains(t), "the figure lacks {t:?}");
    }
    crate::util::bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "k1z=0.5..2",
        "--samples",
        "3",
        "--plot",
        svg.to_str().unwrap(),
        "--scatter",
        "k1z",
    ])
    .error_with(&["--scatter k1z", "give two columns, X,Y"]);
    crate::util::bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "k1z=0.5..2",
        "--samples",
        "3",
        "--plot",
        svg.to_str().unwrap(),
        "--scatter",
        "k1z,f9_hz",
    ])
    .error_with(&["no column `f9_hz`", "the columns are k1z, f1_hz"]);
    crate::util::bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "k1z=0.5..2",
        "--samples",
        "3",
        "--plot",
        "s.pdf",
    ])
    .error_with(&["s.pdf", "--plot writes .svg or .png files"]);
    crate::util::bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "k1z=0.5..2",
        "--scatter",
        "k1z,f1_hz",
    ])
    .error_with(&["--plot"]);
}

#[test]
fn distributions_groups_and_correlations_reach_the_rows() {
    let dir = crate::util::Dir::new();
    let corr = dir.write("c.csv", "k1z,group:masses\n1,0.8\n0.8,1\n");
    let csv = dir.path().join("s.csv");
    crate::util::bodyvib(&[
        "sweep",
        "seated7",
        "--vary",
        "k1z=normal(1,0.1)",
        "--vary",
        "group:masses=normal(1,0.05)",
        "--correlation",
        corr.to_str().unwrap(),
        "--samples",
        "600",
        "--output",
        csv.to_str().unwrap(),
    ])
    .ok();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let (k, m1, m3) = (col("k1z"), col("m1"), col("m3"));
    // The group's masses move together: m3/m1 is the seated7 ratio in every row.
    for r in &rows {
        assert!((r[m3] / r[m1] - 22.64 / 8.92).abs() < 1e-9);
    }
    // Pearson's correlation of k1z and m1 is the file's 0.8 (normal
    // marginals keep the copula's correlation), within sampling error.
    let mean = |c: usize| rows.iter().map(|r| r[c]).sum::<f64>() / rows.len() as f64;
    let (a, b) = (mean(k), mean(m1));
    let s = |c: usize, m: f64| rows.iter().map(|r| (r[c] - m).powi(2)).sum::<f64>().sqrt();
    let rho = rows.iter().map(|r| (r[k] - a) * (r[m1] - b)).sum::<f64>() / (s(k, a) * s(m1, b));
    assert!((rho - 0.8).abs() < 0.03, "correlation {rho}");
    // The factors' spreads: sd 0.1 of k1z = 121300 N/m.
    assert!((s(k, a) / (rows.len() as f64).sqrt() / 12_130.0 - 1.0).abs() < 0.05);
    // What a correlation file may not be.
    let v = |path: &std::path::Path| {
        vec![
            "sweep".to_string(),
            "seated7".into(),
            "--vary".into(),
            "k1z=normal(1,0.1)".into(),
            "--vary".into(),
            "group:masses=normal(1,0.05)".into(),
            "--correlation".into(),
            path.to_str().unwrap().into(),
            "--samples".into(),
            "2".into(),
        ]
    };
    for (text, words) in [
        (
            "k1z\n1\n",
            "the header names 1 factors; the sweep varies 2 (k1z, group:masses)",
        ),
        ("k1z,m9\n1,0\n0,1\n", "`m9` is not a varied factor"),
        (
            "k1z,group:masses\n1,0.5\n0.5\n",
            "line 3: 1 numbers, expected 2",
        ),
        ("k1z,group:masses\n1,x\nx,1\n", "`x` is not a number"),
        ("k1z,group:masses\n1,1.5\n1.5,1\n", "outside [-1, 1]"),
        ("k1z,group:masses\n1,0.5\n", "1 rows, expected 2"),
    ] {
        let p = dir.write("bad.csv", text);
        crate::util::bodyvib(&v(&p)).error_with(&[words]);
    }
    crate::util::bodyvib(&v(std::path::Path::new("/dev/zero")))
        .error_with(&["regular file of at most"]);
}

#[test]
fn a_variant_table_gives_the_rows_modes_gives_for_each_variant() {
    let dir = crate::util::Dir::new();
    // Three variants of seated7-on-cushion, one of its occupant's parameters among them.
    let table = dir.write(
        "v.csv",
        "kc,occupant.k1z\n# a comment\n90000,121300\n45000,121300\n\n90000,242600\n",
    );
    let out = crate::util::bodyvib(&[
        "sweep",
        "seated7-on-cushion",
        "--variants",
        table.to_str().unwrap(),
    ]);
    let text = out.ok().to_string();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[1][1], "45000.0");
    // Each row's first natural frequency is that of the model with the
    // row's values written into its file (`modes` on a variant file).
    let base = bodyvib_core::presets::preset("seated7-on-cushion")
        .unwrap()
        .text;
    for (k, (kc, k1z)) in [
        ("90000", "121300"),
        ("45000", "121300"),
        ("90000", "242600"),
    ]
    .iter()
    .enumerate()
    {
        let mut m = bodyvib_core::Model::from_toml(base, "t").unwrap();
        let i = m.lift_parameter("occupant.k1z").unwrap();
        let j = m.parameters.iter().position(|p| p.name == "kc").unwrap();
        let v = m.parameter_values().unwrap();
        let mut f = vec![1.0; m.parameters.len()];
        f[j] = kc.parse::<f64>().unwrap() / v.values()[j];
        f[i] = k1z.parse::<f64>().unwrap() / v.values()[i];
        let sys = m
            .assemble_with(&m.parameter_values_scaled(&f).unwrap())
            .unwrap();
        let modes = bodyvib_core::modal::undamped_modes(&sys).unwrap();
        let f1 = modes
            .modes
            .iter()
            .find(|m| m.kind == bodyvib_core::modal::ModeKind::Elastic)
            .unwrap()
            .frequency_hz;
        let got: f64 = rows[k][3].parse().unwrap();
        assert!((got / f1 - 1.0).abs() < 1e-9, "row {k}: {got} against {f1}");
    }
    // What a table may not be.
    for (text, words) in [
        ("", "empty"),
        ("k9\n1\n", "column `k9` is not a parameter"),
        ("kc,kc\n1,1\n", "column `kc` is given twice"),
        ("kc\n1,2\n", "line 2: 2 values, expected 1"),
        ("kc\nx\n", "line 2: `x` is not a number"),
        ("kc\n-5\n", "line 2: -5 has not the sign"),
    ] {
        let p = dir.write("bad.csv", text);
        crate::util::bodyvib(&[
            "sweep",
            "seated7-on-cushion",
            "--variants",
            p.to_str().unwrap(),
        ])
        .error_with(&[words]);
    }
    crate::util::bodyvib(&["sweep", "seated7", "--variants", "/dev/zero"])
        .error_with(&["line 1: longer than 1048576 bytes"]);
    crate::util::bodyvib(&[
        "sweep",
        "seated7",
        "--variants",
        table.to_str().unwrap(),
        "--samples",
        "4",
    ])
    .error_with(&["cannot be used with"]);
}

/// `--bands`: the public columns; ordered percentiles at every frequency;
/// with every factor 1 each percentile is the model's own curve as `frf`
/// gives it (a second method: modal superposition), within a bin (0.39 %).
#[test]
fn bands_have_the_contract_columns_and_the_model_curve_when_nothing_varies() {
    let dir = crate::util::Dir::new();
    let bands = dir.path().join("b.csv");
    let run = |vary: &str, samples: &str| {
        bodyvib(&[
            "sweep",
            "seated7",
            "--vary",
            vary,
            "--samples",
            samples,
            "--bands",
            bands.to_str().unwrap(),
            "--output",
            dir.path().join("rows.csv").to_str().unwrap(),
        ])
        .ok();
        let text = std::fs::read_to_string(&bands).unwrap();
        let mut lines = text.lines();
        let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        (head, rows)
    };
    let (head, rows) = run("all-stiffness=lognormal(1,0.2)", "400");
    let mut want = vec!["f_hz".to_string()];
    for c in ["apparent_mass", "head_vertical", "head_pitch"] {
        want.extend(["p5", "p50", "p95"].map(|p| format!("{c}_{p}")));
    }
    assert_eq!(head, want);
    assert_eq!(rows.len(), 200);
    for r in &rows {
        for c in 0..3 {
            let (a, b, d) = (r[1 + 3 * c], r[2 + 3 * c], r[3 + 3 * c]);
            assert!(a <= b && b <= d && a > 0.0, "{r:?}");
        }
    }
    let (_, flat) = run("k1z=1..1", "7");
    let frf = bodyvib(&["frf", "seated7", "--format", "json"]).json();
    let am = frf["apparent_mass"]["magnitude"].as_array().unwrap();
    let hv = frf["transmissibility"]["head_vertical"]["magnitude"]
        .as_array()
        .unwrap();
    for (i, r) in flat.iter().enumerate() {
        let (m, t) = (am[i].as_f64().unwrap(), hv[i].as_f64().unwrap());
        for k in 1..=3 {
            assert!((r[k] / m - 1.0).abs() < 3.95e-3, "row {i}: {} vs {m}", r[k]);
            assert!(
                (r[3 + k] / t - 1.0).abs() < 3.95e-3,
                "row {i}: {} vs {t}",
                r[3 + k]
            );
        }
    }
}

#[test]
fn percentile_and_bands_errors() {
    let base = [
        "sweep",
        "seated7",
        "--vary",
        "k1z=0.9..1.1",
        "--samples",
        "3",
    ];
    let with = |more: &[&str]| bodyvib(&[&base[..], more].concat());
    with(&["--bands", "b.csv", "--percentiles", "5,150"])
        .error_with(&["--percentiles 5,150", "150 is not a percentile in [0, 100]"]);
    with(&["--bands", "b.csv", "--percentiles", "50,50"])
        .error_with(&["--percentiles 50,50", "50 is given twice"]);
    with(&["--bands", "b.csv", "--percentiles", "x"]).error_with(&["--percentiles"]);
    with(&["--bands", "/no/such/folder/b.csv"]).error_with(&[
        "/no/such/folder/b.csv",
        "--bands cannot be written: no folder",
    ]);
}

fn column(rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let k = rows[0].iter().position(|h| h == name).unwrap();
    rows[1..].iter().map(|r| r[k].parse().unwrap()).collect()
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (
        m,
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt(),
    )
}

/// `body_mass=normal(75,12)`: the column has that mean and spread; the
/// scaling keeps every natural frequency (similitude with time held) and
/// makes the apparent-mass peak proportional to the body mass.
#[test]
fn a_population_of_body_masses_scales_the_apparent_mass_and_keeps_the_modes() {
    let rows = rows(&[
        "sweep",
        "seated7",
        "--vary",
        "body_mass=normal(75,12)",
        "--samples",
        "2000",
    ]);
    assert_eq!(rows[0][1], "body_mass");
    let m = column(&rows, "body_mass");
    let (mean, sd) = mean_sd(&m);
    // Standard errors: 12/√2000 = 0.27 kg and about 12/√4000 = 0.19 kg.
    assert!(
        (mean - 75.0).abs() < 0.8 && (sd - 12.0).abs() < 0.6,
        "{mean} {sd}"
    );
    let peak = column(&rows, "apparent_mass_peak_kg");
    let f1 = column(&rows, "f1_hz");
    for i in 0..m.len() {
        assert!((f1[i] / f1[0] - 1.0).abs() < 1e-9);
        assert!((peak[i] / m[i] / (peak[0] / m[0]) - 1.0).abs() < 1e-9);
    }
    // An occupant's parameter varied besides: the factors multiply.
    let seat = self::rows(&[
        "sweep",
        "seated7-on-suspension-seat",
        "--vary",
        "body_mass=normal(75,12)",
        "--vary",
        "occupant.k1z=0.9..1.1",
        "--samples",
        "50",
    ]);
    let (m, k) = (column(&seat, "body_mass"), column(&seat, "occupant.k1z"));
    for (m, k) in m.iter().zip(&k) {
        let f = k / (121_300.0 * m / 68.6);
        assert!((0.9 - 1e-9..=1.1 + 1e-9).contains(&f), "{f}");
    }
}

/// Body mass and stature correlated through `--correlation`: the sample
/// correlation of the columns is the file's (0.6). (Lengths enter the
/// matrices as squares and products: such a sweep assembles every variant
/// in full.)
#[test]
fn body_mass_and_stature_can_be_correlated() {
    let dir = crate::util::Dir::new();
    let corr = dir.write("r.csv", "stature,body_mass\n1,0.6\n0.6,1\n");
    let rows = rows(&[
        "sweep",
        "seated7",
        "--vary",
        "body_mass=normal(75,12)",
        "--vary",
        "stature=normal(1.75,0.07)",
        "--from-stature",
        "1.75",
        "--correlation",
        corr.to_str().unwrap(),
        "--samples",
        "600",
    ]);
    let (m, h) = (column(&rows, "body_mass"), column(&rows, "stature"));
    let ((mm, sm), (mh, sh)) = (mean_sd(&m), mean_sd(&h));
    let r = m
        .iter()
        .zip(&h)
        .map(|(a, b)| (a - mm) * (b - mh))
        .sum::<f64>()
        / ((m.len() - 1) as f64 * sm * sh);
    // The standard error of r near 0.6 with 600 pairs is (1 − r²)/√n = 0.026.
    assert!((r - 0.6).abs() < 0.08, "{r}");
    assert!(
        (mh - 1.75).abs() < 0.006 && (sh - 0.07).abs() < 0.004,
        "{mh} {sh}"
    );
    bodyvib(&["sweep", "seated7", "--vary", "stature=normal(1.75,0.07)"]).error_with(&[
        "--vary stature: `seated7` does not state the stature it stands for",
        "or give --from-stature M",
    ]);
    bodyvib(&[
        "sweep",
        "seated-upright",
        "--vary",
        "body_mass=normal(75,12)",
    ])
    .error_with(&[
        "--vary body_mass",
        "without a unit, so its dimension is unknown",
    ]);
}

/// `--psd` / `--input-class`: each output's a_w and, for the seat (a motion
/// like the floor's), SEAT. The cushion preset's SEAT for a flat
/// 0.05 (m/s²)²/Hz band over 1–20 Hz is 91.40 % (docs/simulation.md, where
/// the simulated run agrees); a_w grows as √G and SEAT does not; a PSD file
/// of the same band gives the same columns.
#[test]
fn a_w_and_seat_per_variant_follow_the_input_psd() {
    let base = [
        "sweep",
        "seated7-on-cushion",
        "--vary",
        "kc=1..1",
        "--samples",
        "1",
    ];
    let with = |more: &[&str]| rows(&[&base[..], more].concat());
    let flat = with(&["--psd", "1-20:0.05"]);
    let tail: Vec<&str> = flat[0][flat[0].len() - 7..]
        .iter()
        .map(String::as_str)
        .collect();
    assert_eq!(
        tail,
        [
            "seat_vertical_a_w",
            "seat_vertical_seat",
            "cushion_deflection_a_w",
            "cushion_deflection_seat",
            "occupant.head_vertical_a_w",
            "occupant.head_vertical_seat",
            "occupant.head_pitch_a_w",
        ]
    );
    let seat = column(&flat, "seat_vertical_seat")[0];
    assert!((100.0 * seat - 91.40).abs() < 0.01, "{seat}");
    let four = with(&["--psd", "1-20:0.2"]);
    let ratio = column(&four, "seat_vertical_a_w")[0] / column(&flat, "seat_vertical_a_w")[0];
    assert!((ratio - 2.0).abs() < 1e-12, "{ratio}");
    assert!((column(&four, "seat_vertical_seat")[0] - seat).abs() < 1e-12);
    let dir = crate::util::Dir::new();
    let file = dir.write("band.csv", "f_hz,psd\n1,0.05\n20,0.05\n");
    let from_file = with(&["--psd", file.to_str().unwrap()]);
    assert_eq!(from_file, flat);
    // Wk on every output instead of We on the pitch: only the pitch changes.
    let wk = with(&["--psd", "1-20:0.05", "--weighting", "wk"]);
    assert_eq!(
        column(&wk, "seat_vertical_a_w"),
        column(&flat, "seat_vertical_a_w")
    );
    assert_ne!(
        column(&wk, "occupant.head_pitch_a_w"),
        column(&flat, "occupant.head_pitch_a_w")
    );
    // A class's PSD: each a_w as `simulate --evaluate` predicts it (the
    // 4000-point trapezoid rule on the model's frequency response).
    let em6 = with(&["--input-class", "EM6"]);
    let sim = bodyvib(&[
        "simulate",
        "seated7-on-cushion",
        "--input-class",
        "EM6",
        "--duration",
        "5",
        "--evaluate",
        "--format",
        "json",
    ])
    .json();
    let predicted = sim["evaluation"].as_array().unwrap();
    for name in [
        "seat_vertical",
        "cushion_deflection",
        "occupant.head_vertical",
        "occupant.head_pitch",
    ] {
        let want = predicted
            .iter()
            .find(|e| e["signal"] == format!("{name}_acc"))
            .unwrap()["a_w_predicted"]
            .as_f64()
            .unwrap();
        let got = column(&em6, &format!("{name}_a_w"))[0];
        assert!((got / want - 1.0).abs() < 1e-5, "{name}: {got} vs {want}");
    }
}

#[test]
fn exposure_errors() {
    let base = [
        "sweep",
        "seated7",
        "--vary",
        "k1z=0.9..1.1",
        "--samples",
        "2",
    ];
    let with = |more: &[&str]| bodyvib(&[&base[..], more].concat());
    with(&["--weighting", "wk"])
        .error_with(&["--weighting: give the input's PSD too (--psd or --input-class)"]);
    with(&["--psd", "1-20:1", "--weighting", "wq"]).error_with(&[
        "--weighting: unknown weighting `wq` (weightings: Wb, Wc, Wd, We, Wf, Wj, Wk, Wm, Wh)",
    ]);
    with(&["--psd", "1-20"])
        .error_with(&["--psd: `1-20` is neither F1-F2:G nor a file of `f_hz,psd` points"]);
    with(&["--psd", "1-x:1"]).error_with(&["--psd: `x` in `1-x:1` is not a number"]);
    with(&["--psd", "20-1:1"]).error_with(&["--psd: PSD frequencies must increase"]);
    with(&["--input-class", "EM77"]).error_with(&["--input-class EM77: no such class"]);
    with(&["--psd", "1-20:1", "--input-class", "EM6"]).error_with(&["--input-class"]);
    let dir = crate::util::Dir::new();
    let bad = dir.write("bad.csv", "f_hz,psd\n1;2\n");
    with(&["--psd", bad.to_str().unwrap()]).error_with(&["line 2: expected `f_hz,psd`"]);
    let big = dir.path().join("big.csv");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((16 << 20) + 1)
        .unwrap();
    with(&["--psd", big.to_str().unwrap()])
        .error_with(&["a PSD is a regular file of at most 16777216 bytes"]);
}

/// `--curves`: one row per variant and frequency, each the magnitude the
/// general frequency response (modal superposition) gives for the model with
/// that variant's values; bounded before it starts.
#[test]
fn whole_curves_are_each_variants_frequency_response() {
    let dir = crate::util::Dir::new();
    let table = dir.write("v.csv", "k1z,c1z\n121300,47\n60000,400\n");
    let path = dir.path().join("curves.csv");
    bodyvib(&[
        "sweep",
        "seated7",
        "--variants",
        table.to_str().unwrap(),
        "--points",
        "30",
        "--curves",
        path.to_str().unwrap(),
    ])
    .ok();
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "variant,f_hz,apparent_mass,head_vertical,head_pitch"
    );
    assert_eq!(lines.len(), 1 + 2 * 30);
    let model = bodyvib_core::presets::load("seated7").unwrap();
    for (k, (k1z, c1z)) in [(121300.0, 47.0), (60000.0, 400.0)].iter().enumerate() {
        let mut f = vec![1.0; model.parameters.len()];
        let v = model.parameter_values().unwrap();
        for (name, value) in [("k1z", k1z), ("c1z", c1z)] {
            let i = model
                .parameters
                .iter()
                .position(|p| p.name == name)
                .unwrap();
            f[i] = value / v.values()[i];
        }
        let sys = model
            .assemble_with(&model.parameter_values_scaled(&f).unwrap())
            .unwrap();
        let rows: Vec<Vec<f64>> = lines[1 + 30 * k..1 + 30 * (k + 1)]
            .iter()
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert!(rows.iter().all(|r| r[0] == k as f64));
        let grid: Vec<f64> = rows.iter().map(|r| r[1]).collect();
        let r = bodyvib_core::frf::frequency_response(
            &sys,
            &bodyvib_core::frf::Excitation::Input("seat".into()),
            &grid,
        )
        .unwrap();
        let am = r.apparent_mass();
        for (i, row) in rows.iter().enumerate() {
            let want = [
                am[i].norm(),
                r.outputs[0].values[i].norm(),
                r.outputs[1].values[i].norm(),
            ];
            for (got, want) in row[2..].iter().zip(want) {
                assert!(
                    (got / want - 1.0).abs() < 1e-9,
                    "variant {k} at {} Hz: {got} vs {want}",
                    row[1]
                );
            }
        }
    }
    let base = ["sweep", "seated7", "--vary", "k1z=0.9..1.1"];
    let with = |more: &[&str]| bodyvib(&[&base[..], more].concat());
    with(&["--samples", "1000000", "--curves", path.to_str().unwrap()])
        .error_with(&["--curves: 1000000 variants on 200 frequencies are more than the 134217728 rows a curves file takes"]);
    with(&["--curves", "-"])
        .error_with(&["--curves -: give a file (the sweep's rows go to standard output)"]);
    with(&["--curves", "/no/such/folder/c.csv"]).error_with(&["/no/such/folder"]);
}
