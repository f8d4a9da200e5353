//! `simulate`: the time-domain response to input accelerations.

mod drive;
mod render;
mod sink;

use anyhow::{Result, anyhow, bail};
use bodyvib_core::sim::convert::{InputKind, MotionBlock, ToMotion};
use bodyvib_core::sim::profile::Profile;
use bodyvib_core::sim::signal::{Generator, Kind, Psd};
use bodyvib_core::sim::{ChannelChoice, Options, Simulator, Start};
use bodyvib_exposure::metrics::{Metrics, Summary};
use bodyvib_exposure::record::{ReadOptions, Source, open, parse_duration};
use bodyvib_exposure::{Weighting, WeightingFilter};
use serde_json::json;

use super::{in_model, load};
use crate::args::{KindArg, ShowFormat, SimulateArgs, StartArg};
use crate::figures::simulation::Recorder;
use crate::output::{Series, emit};
use crate::progress::Progress;
use crate::table::{Table, num};
use drive::*;
use render::*;
use sink::*;

/// Samples read or generated per block.
const BLOCK: usize = 1 << 14;

pub fn run(args: &SimulateArgs) -> Result<()> {
    if let Some(path) = &args.plot {
        crate::figures::check_path(path)?;
    }
    let (_, mut sys) = load(&args.model)?;
    if let Some(names) = &args.outputs {
        sys = in_model(&args.model, sys.select_outputs(names))?;
    }
    if sys.m() == 0 {
        bail!("{}: the model has no inputs to drive it", args.model);
    }
    let mut drives: Vec<Drive> = (0..sys.m()).map(|_| Drive::Still).collect();
    let input_index = |name: &str| -> Result<usize> {
        sys.input_index(name).ok_or_else(|| {
            let names: Vec<&str> = sys.inputs.iter().map(|u| u.name.as_str()).collect();
            anyhow!(
                "{}: no input `{name}` (inputs: {})",
                args.model,
                names.join(", ")
            )
        })
    };
    let mut record_fs: Option<f64> = None;
    let target = || -> Result<usize> {
        match &args.on {
            Some(name) => input_index(name),
            None => Ok(0),
        }
    };
    if let Some(spec) = &args.sine {
        let (f, a) = spec
            .split_once(':')
            .and_then(|(f, a)| Some((f.trim().parse::<f64>().ok()?, a.trim().parse::<f64>().ok()?)))
            .ok_or_else(|| anyhow!("--sine: `{spec}` is not F:A (frequency in Hz, peak acceleration in m/s²), e.g. 4:1"))?;
        if !(f.is_finite() && f > 0.0 && a.is_finite()) {
            bail!("--sine: frequency {f} Hz must be positive and the amplitude {a} m/s² finite");
        }
        if !args.input.is_empty() {
            bail!("give either a synthetic signal or --input records, not both");
        }
        let j = target()?;
        drives[j] = Drive::Sine {
            hz: f,
            amplitude: a,
        };
    }
    let fs_synthetic = args.fs.unwrap_or(1000.0);
    let mut psd: Option<Psd> = None;
    if let Some(kind) = synthetic(args, &mut psd)? {
        if !args.input.is_empty() {
            bail!("give either a synthetic signal or --input records, not both");
        }
        let generator = Generator::new(kind, fs_synthetic).map_err(|e| anyhow!("{e}"))?;
        drives[target()?] = Drive::Signal(Box::new(generator));
    }
    if let Some(road) = road(args, fs_synthetic, &mut psd)? {
        if !args.input.is_empty() {
            bail!("give either a synthetic signal or --input records, not both");
        }
        drives[target()?] = Drive::Profile(Box::new(road));
    }
    for spec in &args.input {
        let (name, file) = spec
            .split_once('=')
            .ok_or_else(|| anyhow!("--input: `{spec}` is not NAME=FILE"))?;
        let j = input_index(name.trim())?;
        // FILE:COLUMN, unless the colon belongs to the path (C:\…).
        let (path, column) = match file.rsplit_once(':') {
            Some((p, c))
                if !c.contains(['/', '\\'])
                    && !p.is_empty()
                    && std::path::Path::new(p).exists() =>
            {
                (p, Some(c))
            }
            _ => (file, None),
        };
        let read = ReadOptions {
            fs_hz: args.record_fs,
            sensitivity: args.sensitivity,
        };
        let source = open(std::path::Path::new(path), &read).map_err(|e| anyhow!("{path}: {e}"))?;
        let col = match column {
            Some(c) => source
                .channels()
                .iter()
                .position(|x| x == c)
                .ok_or_else(|| {
                    anyhow!(
                        "{path}: no column `{c}` (columns: {})",
                        source.channels().join(", ")
                    )
                })?,
            None if source.channels().len() == 1 => 0,
            None => bail!(
                "{path}: several columns ({}): pick one with --input {name}={path}:COLUMN",
                source.channels().join(", ")
            ),
        };
        let fs = source.fs_hz();
        if let Some(prev) = record_fs
            && (prev - fs).abs() > 1e-9 * fs
        {
            bail!("{path}: sampled at {fs} Hz where the other input record is at {prev} Hz");
        }
        record_fs = Some(fs);
        let kind = match args.kind {
            KindArg::Acceleration => InputKind::Acceleration,
            KindArg::Velocity => InputKind::Velocity,
            KindArg::Displacement => InputKind::Displacement,
        };
        drives[j] = Drive::Record {
            convert: (kind != InputKind::Acceleration).then(|| ToMotion::new(kind, fs)),
            source,
            column: col,
            label: path.to_string(),
        };
    }
    if drives.iter().all(|d| matches!(d, Drive::Still)) {
        bail!(
            "nothing drives the model: give --sine, --sweep, --random, --shock, --road or --input NAME=FILE"
        );
    }
    if let (Some(fs), Some(given)) = (record_fs, args.fs)
        && (fs - given).abs() > 1e-9 * fs
    {
        bail!("--fs {given} Hz disagrees with the input records ({fs} Hz)");
    }
    let fs = record_fs.or(args.fs).unwrap_or(1000.0);
    let limit = args
        .duration
        .as_deref()
        .map(|d| parse_duration(d).map_err(|e| anyhow!("--duration: {e}")))
        .transpose()?;
    let samples: Option<u64> = match (limit, record_fs) {
        (Some(t), _) => Some((t * fs).round() as u64),
        (None, None) => Some((60.0 * fs) as u64),
        (None, Some(_)) => None,
    };
    let choice = ChannelChoice {
        coordinates: args.coordinates,
    };
    let options = Options {
        channels: choice,
        given_motion: drives.iter().map(Drive::gives_motion).collect(),
        start: match args.start {
            StartArg::Consistent => Start::Consistent,
            StartArg::Rest => Start::Rest,
        },
    };
    let mut sim =
        Simulator::with_options(&sys, fs, &options).map_err(|e| anyhow!("{}: {e}", args.model))?;
    for (j, d) in drives.iter().enumerate() {
        if let Drive::Sine { hz, amplitude } = d {
            sim.start_sine(j, *hz, *amplitude);
        }
    }
    let channels = sim.channels().to_vec();
    let p = channels.len();
    let file = match &args.out.output {
        Some(path) => {
            let named: Vec<(String, String)> = channels
                .iter()
                .map(|c| (c.name.clone(), c.unit.clone()))
                .collect();
            Some(Series::create(path, &named, fs, samples)?)
        }
        None => None,
    };
    // Per channel: r.m.s. and peak; with --evaluate, the weighted quantities
    // of every acceleration and of the inputs.
    let plain = vec![(0.0f64, 0.0f64); p];
    let weighting_of = |unit: &str| {
        if unit.starts_with("rad") {
            Weighting::We
        } else {
            Weighting::Wk
        }
    };
    let mut evals: Vec<Eval> = Vec::new();
    let mut watch = |name: String, signal: Signal, unit: &str| -> Result<()> {
        let weighting = weighting_of(unit);
        let filter = weighting
            .digital(fs)
            .map_err(|e| anyhow!("--evaluate: {e}"))?;
        evals.push(Eval {
            name,
            signal,
            weighting,
            filter,
            metrics: Metrics::new(fs, 1.0),
        });
        Ok(())
    };
    if args.evaluate {
        for (j, u) in sys.inputs.iter().enumerate() {
            if !matches!(drives[j], Drive::Still) {
                watch(format!("input {}", u.name), Signal::Input(j), &u.unit)?;
            }
        }
        for (k, c) in channels.iter().enumerate() {
            if c.name.ends_with("_acc") {
                watch(c.name.clone(), Signal::Channel(k), &c.unit)?;
            }
        }
    }
    let mut progress = Progress::new(&args.model);
    let mut inputs: Vec<InputBuf> = drives
        .iter()
        .map(|d| InputBuf {
            acc: Vec::new(),
            motion: d.gives_motion().then(MotionBlock::default),
        })
        .collect();
    let mut scratch: Vec<Vec<f64>> = Vec::new();
    let mut sink = Sink {
        p,
        emitted: 0,
        plain,
        evals,
        weighted: Vec::new(),
        file,
        rows: Vec::new(),
        recorder: args.plot.as_ref().and_then(|_| {
            let j = drives.iter().position(|d| !matches!(d, Drive::Still))?;
            Some(Recorder::new(&sys, j, fs, samples))
        }),
    };
    let mut done: u64 = 0;
    loop {
        let want = match samples {
            Some(total) => (total - done).min(BLOCK as u64) as usize,
            None => BLOCK,
        };
        if want == 0 {
            break;
        }
        // Fill every input's block.
        let mut got: Option<usize> = None;
        let mut raw: Option<usize> = None;
        for (j, d) in drives.iter_mut().enumerate() {
            let buf = &mut inputs[j];
            buf.clear();
            let block = &mut buf.acc;
            match d {
                Drive::Still => {}
                Drive::Signal(g) => {
                    g.fill(want, block);
                    got = Some(got.map_or(want, |g: usize| g.min(want)));
                }
                Drive::Profile(road) => {
                    if let Some(m) = &mut buf.motion {
                        road.fill(want, m);
                    }
                    raw = Some(want);
                    let len = buf.len();
                    got = Some(got.map_or(len, |g: usize| g.min(len)));
                }
                Drive::Sine { hz, amplitude } => {
                    let w = 2.0 * std::f64::consts::PI * *hz / fs;
                    block.extend(
                        (0..want).map(|k| *amplitude * (w * (done + k as u64) as f64).sin()),
                    );
                    got = Some(got.map_or(want, |g: usize| g.min(want)));
                }
                Drive::Record {
                    source,
                    column,
                    label,
                    convert,
                } => {
                    scratch.resize(source.channels().len(), Vec::new());
                    let n = source
                        .read(want, &mut scratch)
                        .map_err(|e| anyhow!("{label}: {e}"))?;
                    if let Some(r) = raw
                        && r != n
                        && samples.is_none()
                    {
                        bail!("{label}: the input records have different lengths");
                    }
                    raw = Some(n);
                    let x = &scratch[*column][..n];
                    match (convert, &mut buf.motion) {
                        (Some(c), Some(m)) => c.process(x, m),
                        _ => buf.acc.extend_from_slice(x),
                    }
                    let len = buf.len();
                    got = Some(got.map_or(len, |g: usize| g.min(len)));
                }
            }
        }
        let n = got.unwrap_or(0);
        let read = raw.unwrap_or(n);
        if read == 0 {
            break;
        }
        for buf in &mut inputs {
            buf.fit(n);
        }
        sink.run(&mut sim, &inputs)?;
        done += read as u64;
        progress.update(done, samples);
    }
    // Records converted from velocity or displacement hold their last
    // samples until the end.
    for buf in &mut inputs {
        buf.clear();
    }
    for (j, d) in drives.iter_mut().enumerate() {
        match (d, &mut inputs[j].motion) {
            (
                Drive::Record {
                    convert: Some(c), ..
                },
                Some(m),
            ) => c.finish(m),
            (Drive::Profile(road), Some(m)) => road.finish(m),
            _ => {}
        }
    }
    let n_tail = inputs.iter().map(InputBuf::len).max().unwrap_or(0);
    if n_tail > 0 {
        for buf in &mut inputs {
            buf.fit(n_tail);
        }
        sink.run(&mut sim, &inputs)?;
    }
    let period = 1.0 / sim.lowest_mode_hz();
    if (done as f64) < 3.0 || (done as f64 / fs) < period {
        bail!(
            "{}: the input lasts {} s, shorter than the period of the model's lowest mode ({} s): give a longer record",
            args.model,
            num(done as f64 / fs, 4),
            num(period, 4)
        );
    }
    sink.finish(&mut sim)?;
    drop(progress);
    let mut summaries = Vec::new();
    let Sink {
        plain,
        evals,
        mut weighted,
        file,
        recorder,
        ..
    } = sink;
    if let (Some(path), Some(r)) = (&args.plot, &recorder) {
        crate::figures::write(path, &r.figure(&sys, &args.model))?;
    }
    for mut e in evals {
        weighted.clear();
        e.filter.finish(&mut weighted);
        e.metrics.push(&weighted);
        summaries.push((e.name, e.weighting, e.metrics.summary()));
    }
    // With a random input of known PSD, the same a_w from the frequency
    // response: (∫ G |H|² |W|² df)^½ (so SEAT both ways).
    let driven = drives
        .iter()
        .position(|d| matches!(d, Drive::Signal(_) | Drive::Profile(_)));
    let predicted: Vec<Option<f64>> = match (&psd, driven) {
        (Some(g), Some(j)) => summaries
            .iter()
            .map(|(name, w, _)| predict(&sys, j, name, *w, g))
            .collect(),
        _ => vec![None; summaries.len()],
    };
    if let Some(f) = file {
        f.commit()?;
    }
    let report = RunReport {
        model: &args.model,
        fs,
        samples: done,
        drift_free: sim.drift_free(),
        channels: &channels,
        plain: &plain,
        summaries: &summaries,
        predicted: &predicted,
    };
    let text = match args.format {
        ShowFormat::Json => format!("{}\n", serde_json::to_string_pretty(&to_json(&report))?),
        ShowFormat::Table => to_table(&report),
    };
    if !(args.out.output.is_some() && args.format == ShowFormat::Table && !args.evaluate) {
        emit(None, &text)?;
    }
    // Said once the run has succeeded, so that an error stays one line.
    if fs < 20.0 * sim.highest_mode_hz() {
        eprintln!(
            "bodyvib: warning: {} Hz is less than 20 times the model's highest mode ({} Hz): the response near that mode is not accurate",
            num(fs, 5),
            num(sim.highest_mode_hz(), 4)
        );
    }
    Ok(())
}
