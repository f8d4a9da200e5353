//! Where each input's samples come from: synthetic signals, road profiles,
//! records (as accelerations or converted to their whole motion).
use super::*;

/// Where one input's acceleration comes from.
pub(super) enum Drive {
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
    pub(super) fn gives_motion(&self) -> bool {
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
pub(super) struct InputBuf {
    pub(super) acc: Vec<f64>,
    pub(super) motion: Option<MotionBlock>,
}

impl InputBuf {
    pub(super) fn len(&self) -> usize {
        self.motion
            .as_ref()
            .map_or(self.acc.len(), MotionBlock::len)
    }

    pub(super) fn acceleration(&self) -> &[f64] {
        self.motion.as_ref().map_or(&self.acc, |m| &m.acceleration)
    }

    pub(super) fn clear(&mut self) {
        self.acc.clear();
        if let Some(m) = &mut self.motion {
            m.clear();
        }
    }

    /// Cut to, or padded with rest to, `n` samples.
    pub(super) fn fit(&mut self, n: usize) {
        self.acc.resize(n, 0.0);
        if let Some(m) = &mut self.motion {
            let last = |v: &Vec<f64>| v.last().copied().unwrap_or(0.0);
            let (d, v) = (last(&m.displacement), last(&m.velocity));
            m.displacement.resize(n, d);
            m.velocity.resize(n, v);
            m.acceleration.resize(n, 0.0);
        }
    }

    pub(super) fn drive(&self) -> bodyvib_core::sim::Drive<'_> {
        match &self.motion {
            Some(m) => m.as_drive(),
            None => bodyvib_core::sim::Drive::Acceleration(&self.acc),
        }
    }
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

/// A PSD file: CSV with a header and `f_hz,psd` rows.
pub(super) fn read_psd(path: &str) -> Result<Vec<(f64, f64)>> {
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
