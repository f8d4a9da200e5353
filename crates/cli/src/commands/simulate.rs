//! `simulate`: the time-domain response to input accelerations.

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

/// Where one input's acceleration comes from.
enum Drive {
    Still,
    Signal(Box<Generator>),
    /// A road profile: the whole motion.
    Profile(Box<Profile>),
    Sine {
        hz: f64,
        amplitude: f64,
    },
    Record {
        source: Box<dyn Source>,
        column: usize,
        label: String,
        /// Velocity and displacement records: their whole motion.
        convert: Option<ToMotion>,
    },
}

impl Drive {
    /// True when the input's whole motion is given (not integrated).
    fn gives_motion(&self) -> bool {
        matches!(
            self,
            Drive::Record {
                convert: Some(_),
                ..
            } | Drive::Profile(_)
        )
    }
}

/// One input's samples for a block: accelerations, or the whole motion.
#[derive(Default)]
struct InputBuf {
    acc: Vec<f64>,
    motion: Option<MotionBlock>,
}

impl InputBuf {
    fn len(&self) -> usize {
        self.motion
            .as_ref()
            .map_or(self.acc.len(), MotionBlock::len)
    }

    fn acceleration(&self) -> &[f64] {
        self.motion.as_ref().map_or(&self.acc, |m| &m.acceleration)
    }

    fn clear(&mut self) {
        self.acc.clear();
        if let Some(m) = &mut self.motion {
            m.clear();
        }
    }

    /// Cut to, or padded with rest to, `n` samples.
    fn fit(&mut self, n: usize) {
        self.acc.resize(n, 0.0);
        if let Some(m) = &mut self.motion {
            let last = |v: &Vec<f64>| v.last().copied().unwrap_or(0.0);
            let (d, v) = (last(&m.displacement), last(&m.velocity));
            m.displacement.resize(n, d);
            m.velocity.resize(n, v);
            m.acceleration.resize(n, 0.0);
        }
    }

    fn drive(&self) -> bodyvib_core::sim::Drive<'_> {
        match &self.motion {
            Some(m) => m.as_drive(),
            None => bodyvib_core::sim::Drive::Acceleration(&self.acc),
        }
    }
}

/// What an evaluation watches.
#[derive(Clone, Copy)]
enum Signal {
    /// Input j's acceleration.
    Input(usize),
    /// Column k of the simulator's rows.
    Channel(usize),
}

/// One weighted evaluation in progress.
struct Eval {
    name: String,
    signal: Signal,
    weighting: Weighting,
    filter: WeightingFilter,
    metrics: Metrics,
}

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
    let duration = done as f64 / fs;
    let text = match args.format {
        ShowFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&to_json(
                &args.model,
                fs,
                duration,
                sim.drift_free(),
                &channels,
                &plain,
                &summaries,
                &predicted
            ))?
        ),
        ShowFormat::Table => to_table(
            &args.model,
            fs,
            duration,
            sim.drift_free(),
            &channels,
            &plain,
            &summaries,
            &predicted,
            done,
        ),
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

/// The synthetic signal asked for (other than --sine), and its PSD if random.
fn synthetic(args: &SimulateArgs, psd_out: &mut Option<Psd>) -> Result<Option<Kind>> {
    let num = |s: &str, what: &str| -> Result<f64> {
        s.trim()
            .parse::<f64>()
            .map_err(|_| anyhow!("{what}: `{s}` is not a number"))
    };
    if let Some(spec) = &args.sweep {
        let (band, a) = spec
            .split_once(':')
            .ok_or_else(|| anyhow!("--sweep: `{spec}` is not F1-F2:A"))?;
        let (f1, f2) = band
            .split_once('-')
            .ok_or_else(|| anyhow!("--sweep: `{spec}` is not F1-F2:A"))?;
        let duration = match &args.duration {
            Some(d) => parse_duration(d).map_err(|e| anyhow!("--duration: {e}"))?,
            None => 60.0,
        };
        return Ok(Some(Kind::Sweep {
            from_hz: num(f1, "--sweep")?,
            to_hz: num(f2, "--sweep")?,
            amplitude: num(a, "--sweep")?,
            duration_s: duration,
        }));
    }
    if let Some(spec) = &args.random {
        let psd = match spec.split_once(':') {
            Some((band, g)) if band.contains('-') && !std::path::Path::new(spec).exists() => {
                let (f1, f2) = band
                    .split_once('-')
                    .ok_or_else(|| anyhow!("--random: `{spec}` is not F1-F2:G"))?;
                Psd::band(
                    num(f1, "--random")?,
                    num(f2, "--random")?,
                    num(g, "--random")?,
                )
            }
            _ => Psd::new(read_psd(spec)?),
        }
        .map_err(|e| anyhow!("--random: {e}"))?;
        *psd_out = Some(psd.clone());
        return Ok(Some(Kind::Random {
            psd,
            seed: args.seed,
        }));
    }
    if let Some(spec) = &args.shock {
        let (pulse, at) = match spec.split_once('@') {
            Some((p, t)) => (p, num(t, "--shock")?),
            None => (spec.as_str(), 1.0),
        };
        let (a, t) = pulse
            .split_once(':')
            .ok_or_else(|| anyhow!("--shock: `{spec}` is not A:T[@T0]"))?;
        return Ok(Some(Kind::HalfSine {
            peak: num(a, "--shock")?,
            width_s: num(t, "--shock")?,
            at_s: at,
        }));
    }
    Ok(None)
}

/// The road profile asked for (`--road` at `--speed`), and its acceleration
/// PSD for the prediction.
fn road(args: &SimulateArgs, fs: f64, psd_out: &mut Option<Psd>) -> Result<Option<Profile>> {
    let (Some(class), Some(speed)) = (&args.road, args.speed) else {
        return Ok(None);
    };
    let mut chars = class.trim().chars();
    let c = match (chars.next(), chars.next()) {
        (Some(c), None) => c,
        _ => bail!("--road: `{class}` is not a class A–H"),
    };
    *psd_out = Some(Psd::road(c, speed).map_err(|e| anyhow!("--road: {e}"))?);
    let displacement = Psd::road_displacement(c, speed).map_err(|e| anyhow!("--road: {e}"))?;
    Ok(Some(
        Profile::new(displacement, args.seed, fs).map_err(|e| anyhow!("--road: {e}"))?,
    ))
}

/// a_w of `signal` (an input, or `<output>_acc`) from the frequency
/// response and the input PSD (`bodyvib_ride::predict`).
fn predict(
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

/// A PSD file: CSV with a header and `f_hz,psd` rows.
fn read_psd(path: &str) -> Result<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path).map_err(|e| anyhow!("--random: {path}: {e}"))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (f, g) = line
            .split_once(',')
            .ok_or_else(|| anyhow!("--random: {path}: line {}: expected `f_hz,psd`", i + 1))?;
        let parse = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| anyhow!("--random: {path}: line {}: `{s}` is not a number", i + 1))
        };
        out.push((parse(f)?, parse(g)?));
    }
    Ok(out)
}

/// Where finished rows go: the statistics, the evaluations and the file.
struct Sink {
    p: usize,
    /// Rows taken so far.
    emitted: u64,
    plain: Vec<(f64, f64)>,
    evals: Vec<Eval>,
    weighted: Vec<f64>,
    file: Option<Series>,
    rows: Vec<f64>,
    recorder: Option<Recorder>,
}

impl Sink {
    /// Feeds one block of every input through `sim` and takes the rows.
    fn run(&mut self, sim: &mut Simulator, inputs: &[InputBuf]) -> Result<()> {
        let drives: Vec<_> = inputs.iter().map(InputBuf::drive).collect();
        if let Some(r) = &mut self.recorder {
            r.push_input(inputs[r.input()].acceleration());
        }
        let mut rows = std::mem::take(&mut self.rows);
        rows.clear();
        sim.process_motion(&drives, &mut rows)
            .map_err(|e| anyhow!("{e}"))?;
        let r = self.take(&rows, inputs);
        self.rows = rows;
        r
    }

    /// Takes the simulator's last rows.
    fn finish(&mut self, sim: &mut Simulator) -> Result<()> {
        let mut rows = std::mem::take(&mut self.rows);
        rows.clear();
        sim.finish(&mut rows);
        let r = self.take(&rows, &[]);
        self.rows = rows;
        r
    }

    fn take(&mut self, rows: &[f64], inputs: &[InputBuf]) -> Result<()> {
        let p = self.p;
        let (plain, evals, weighted, file) = (
            &mut self.plain,
            &mut self.evals,
            &mut self.weighted,
            &mut self.file,
        );
        if let Some(r) = &mut self.recorder {
            r.push_rows(rows, p);
        }
        for row in rows.chunks_exact(p) {
            for (s, v) in plain.iter_mut().zip(row) {
                s.0 += v * v;
                s.1 = s.1.max(v.abs());
            }
        }
        for e in evals.iter_mut() {
            let series: Vec<f64> = match e.signal {
                // An input's samples as they arrive (none at the end).
                Signal::Input(j) => match inputs.get(j) {
                    Some(x) => x.acceleration().to_vec(),
                    None => continue,
                },
                Signal::Channel(k) => rows.iter().skip(k).step_by(p).copied().collect(),
            };
            weighted.clear();
            e.filter.process(&series, weighted);
            e.metrics.push(weighted);
        }
        if let Some(f) = file {
            f.write(rows)?;
        }
        self.emitted += (rows.len() / p) as u64;
        Ok(())
    }
}

#[allow(clippy::too_many_arguments)]
fn to_json(
    model: &str,
    fs: f64,
    duration: f64,
    drift_free: bool,
    channels: &[bodyvib_core::sim::Channel],
    plain: &[(f64, f64)],
    summaries: &[(String, Weighting, Summary)],
    predicted: &[Option<f64>],
) -> serde_json::Value {
    let n = (duration * fs).round().max(1.0);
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

#[allow(clippy::too_many_arguments)]
fn to_table(
    model: &str,
    fs: f64,
    duration: f64,
    drift_free: bool,
    channels: &[bodyvib_core::sim::Channel],
    plain: &[(f64, f64)],
    summaries: &[(String, Weighting, Summary)],
    predicted: &[Option<f64>],
    samples: u64,
) -> String {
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
