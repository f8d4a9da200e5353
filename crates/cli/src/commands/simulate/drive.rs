//! The flags that say what drives each input, parsed into the library's
//! sources of motion (`bodyvib_core::sim::stream`): synthetic signals, road
//! profiles, and records (`bodyvib_ride::record`).
use super::*;

/// Each input's source, and what the prediction needs.
pub(super) struct Drives {
    /// One entry per input (`None`: held still).
    pub(super) sources: Vec<Option<Box<dyn MotionSource>>>,
    /// The records' sampling rate, when records drive it.
    pub(super) record_fs: Option<f64>,
    /// The random input's acceleration PSD and its input, for FRF × PSD.
    pub(super) random: Option<(usize, Psd)>,
}

/// Parses the drive flags of `args` for `sys`.
pub(super) fn drives(args: &SimulateArgs, sys: &System) -> Result<Drives> {
    let mut sources: Vec<Option<Box<dyn MotionSource>>> = (0..sys.m()).map(|_| None).collect();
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
    let target = || -> Result<usize> {
        match &args.on {
            Some(name) => input_index(name),
            None => Ok(0),
        }
    };
    let not_both = || -> Result<()> {
        if !args.input.is_empty() {
            bail!("give either a synthetic signal or --input records, not both");
        }
        Ok(())
    };
    let fs_synthetic = args.fs.unwrap_or(1000.0);
    let signal = |kind: Kind| {
        let flag = match kind {
            Kind::Sine { .. } => "--sine",
            Kind::Sweep { .. } => "--sweep",
            Kind::Random { .. } => "--random",
            Kind::HalfSine { .. } => "--shock",
        };
        Generator::new(kind, fs_synthetic).map_err(|e| anyhow!("{flag}: {e}"))
    };
    if let Some(spec) = &args.sine {
        let (f, a) = spec
            .split_once(':')
            .and_then(|(f, a)| Some((f.trim().parse::<f64>().ok()?, a.trim().parse::<f64>().ok()?)))
            .ok_or_else(|| anyhow!("--sine: `{spec}` is not F:A (frequency in Hz, peak acceleration in m/s²), e.g. 4:1"))?;
        if !(f.is_finite() && f > 0.0 && a.is_finite()) {
            bail!("--sine: frequency {f} Hz must be positive and the amplitude {a} m/s² finite");
        }
        not_both()?;
        let sine = signal(Kind::Sine {
            hz: f,
            amplitude: a,
        })?;
        sources[target()?] = Some(Box::new(sine));
    }
    let mut random = None;
    let mut psd: Option<Psd> = None;
    if let Some(kind) = synthetic(args, &mut psd)? {
        not_both()?;
        let j = target()?;
        sources[j] = Some(Box::new(signal(kind)?));
        random = psd.take().map(|g| (j, g));
    }
    if let Some(name) = &args.input_class {
        not_both()?;
        let class = crate::commands::class_arg("--input-class", name)?;
        let seconds = match &args.duration {
            Some(d) => parse_duration(d).map_err(|e| anyhow!("--duration: {e}"))?,
            None => 60.0,
        };
        let samples = (seconds * fs_synthetic).round() as u64;
        let signal = ClassSignal::new(class, fs_synthetic, args.seed, samples)
            .map_err(|e| anyhow!("--input-class {name}: {e}"))?;
        let j = target()?;
        sources[j] = Some(Box::new(signal));
        let psd = class
            .psd()
            .map_err(|e| anyhow!("--input-class {name}: {e}"))?;
        random = Some((j, psd));
    }
    if let Some(road) = road(args, fs_synthetic, &mut psd)? {
        not_both()?;
        let j = target()?;
        sources[j] = Some(Box::new(road));
        random = psd.take().map(|g| (j, g));
    }
    let mut record_fs: Option<f64> = None;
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
        let kind = match args.kind {
            KindArg::Acceleration => InputKind::Acceleration,
            KindArg::Velocity => InputKind::Velocity,
            KindArg::Displacement => InputKind::Displacement,
        };
        let record = RecordInput::open(std::path::Path::new(path), column, kind, &read).map_err(
            |e| match e {
                RecordInputError::SeveralColumns { columns, .. } => anyhow!(
                    "{path}: several columns ({}): pick one with --input {name}={path}:COLUMN",
                    columns.join(", ")
                ),
                RecordInputError::Open { path, error } => {
                    anyhow!("{path}: {}", crate::words::exposure(&error, "--record-fs"))
                }
                e => anyhow!("{e}"),
            },
        )?;
        let fs = record.fs_hz();
        if let Some(prev) = record_fs
            && (prev - fs).abs() > 1e-9 * fs
        {
            bail!("{path}: sampled at {fs} Hz where the other input record is at {prev} Hz");
        }
        record_fs = Some(fs);
        sources[j] = Some(Box::new(record));
    }
    Ok(Drives {
        sources,
        record_fs,
        random,
    })
}

/// The synthetic signal asked for (other than --sine), and its PSD if random.
pub(super) fn synthetic(args: &SimulateArgs, psd_out: &mut Option<Psd>) -> Result<Option<Kind>> {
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
        let psd = crate::commands::psd::parse("--random", spec)?;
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
pub(super) fn road(
    args: &SimulateArgs,
    fs: f64,
    psd_out: &mut Option<Psd>,
) -> Result<Option<Profile>> {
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
