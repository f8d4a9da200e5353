//! One module a command; each turns core results into text.

mod evaluate;
mod export;
mod factors;
mod fit;
mod frf;
mod inspect;
mod lowest;
mod modes;
pub(crate) mod psd;
mod references;
pub mod report;
mod scale;
mod seat_test;
mod sensitivity;
mod shock;
mod signal;
mod simulate;
pub(crate) mod sweep;

use anyhow::Result;
use bodyvib_core::{Model, System, presets};

use crate::args::{Cli, Command};

/// Where attachments may come from, set once from `--models-dir`.
static LIBRARY: std::sync::OnceLock<presets::Library> = std::sync::OnceLock::new();

/// `--linear-part`: models are loaded without their nonlinear elements.
static LINEAR_PART: std::sync::OnceLock<bool> = std::sync::OnceLock::new();

pub fn run(cli: Cli) -> Result<()> {
    for dir in &cli.models_dir {
        if !dir.is_dir() {
            anyhow::bail!("--models-dir {}: no such folder", dir.display());
        }
    }
    let _ = LIBRARY.set(presets::Library::with_folders(cli.models_dir.clone()));
    let _ = LINEAR_PART.set(cli.linear_part);
    match cli.command {
        Command::Models => inspect::models(),
        Command::Check { model } => inspect::check(&model),
        Command::Show { model, format, out } => {
            inspect::show(&model, format, out.output.as_deref())
        }
        Command::Modes {
            model,
            format,
            lowest: Some(count),
            out,
            ..
        } => lowest::run(&model, count, format, out.output.as_deref()),
        Command::Modes {
            model,
            format,
            plot,
            animate,
            out,
            ..
        } => modes::run(
            &model,
            format,
            plot.as_deref(),
            animate,
            out.output.as_deref(),
        ),
        Command::Frf(args) => frf::run(&args),
        Command::Evaluate(args) => evaluate::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Fit(args) => fit::run(&args),
        Command::Scale(args) => scale::run(&args),
        Command::Sensitivity(args) => sensitivity::run(&args),
        Command::Signal(args) => signal::run(&args),
        Command::SeatTest(args) => seat_test::run(&args),
    }
}

/// Loads and assembles MODEL (a preset or a path).
pub fn load(spec: &str) -> Result<(Model, System)> {
    let model = read(spec)?;
    let system = model.assemble()?;
    warn(&model);
    Ok((model, system))
}

/// The model's warnings, once it is assembled.
fn warn(model: &Model) {
    for w in model.warnings() {
        eprintln!("bodyvib: warning: {w}");
    }
}

/// As [`load`], the model assembled sparse (for its lowest modes).
pub fn load_sparse(spec: &str) -> Result<(Model, bodyvib_core::system::SparseSystem)> {
    let model = read(spec)?;
    let system = model.assemble_sparse()?;
    warn(&model);
    Ok((model, system))
}

/// Reads a preset or a model file, `--linear` applied.
fn read(spec: &str) -> Result<Model> {
    let model = match LIBRARY.get() {
        Some(library) => presets::load_with(spec, library),
        None => presets::load(spec),
    }
    .map_err(|e| {
        if refused_outside(&e) {
            anyhow::anyhow!("{e}, or name its folder with --models-dir")
        } else {
            e.into()
        }
    })?;
    Ok(linear_if_asked(model))
}

/// Parses a model's text as if it were the file `origin`, attachments found
/// as `load` finds them.
pub fn parse_model(text: &str, origin: &str) -> Result<Model> {
    let default = presets::Library::default();
    let library = LIBRARY.get().unwrap_or(&default);
    Ok(linear_if_asked(Model::from_toml_with(
        text, origin, library,
    )?))
}

/// The model's linear part under `--linear-part`, else the model.
fn linear_if_asked(model: Model) -> Model {
    if LINEAR_PART.get().copied().unwrap_or(false) {
        model.linear_part()
    } else {
        model
    }
}

/// Whether `a` assembles to the same matrices and output gains as `b` with
/// parameter factors `factors` (to 1e-9 relative), else the first that differs.
pub fn same_model(a: &Model, b: &Model, factors: &[f64]) -> Result<(), String> {
    let x = a.assemble().map_err(|e| e.to_string())?;
    let values = b
        .parameter_values_scaled(factors)
        .map_err(|e| e.to_string())?;
    let y = b.assemble_with(&values).map_err(|e| e.to_string())?;
    let parts = |s: &System| -> Vec<(&'static str, Vec<f64>)> {
        let flat = |m: &faer::Mat<f64>| -> Vec<f64> {
            (0..m.nrows())
                .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
                .collect()
        };
        vec![
            ("stiffness", flat(&s.stiffness.qq)),
            ("stiffness (inputs)", flat(&s.stiffness.qu)),
            ("damping", flat(&s.damping.qq)),
            ("damping (inputs)", flat(&s.damping.qu)),
            ("mass", flat(&s.mass.qq)),
            ("mass (inputs)", flat(&s.mass.qu)),
            (
                "outputs",
                s.outputs
                    .iter()
                    .flat_map(|o| o.coordinate_gains.clone())
                    .collect(),
            ),
        ]
    };
    for ((what, p), (_, q)) in parts(&x).into_iter().zip(parts(&y)) {
        let scale = q
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        if p.len() != q.len() || p.iter().zip(&q).any(|(u, v)| (u - v).abs() > 1e-9 * scale) {
            return Err(format!("its {what} matrix differs"));
        }
    }
    Ok(())
}

/// An attachment refused for leaving the attaching file's folder, at any
/// depth of attachment.
fn refused_outside(e: &bodyvib_core::ModelError) -> bool {
    use bodyvib_core::model::ModelErrorKind;
    use bodyvib_core::model::attach::ReadError;
    match &e.kind {
        ModelErrorKind::AttachRefused(ReadError::Outside { .. }) => true,
        ModelErrorKind::Attached(inner) => refused_outside(inner),
        _ => false,
    }
}

/// Coordinates from which a model's dense eigen-solutions take long enough
/// (seconds: O(n³), a minute for the damped modes at 1000) to show a
/// spinner while they run.
const LARGE: usize = 300;

fn spinner(sys: &System, what: &str) -> Option<crate::progress::Spinner> {
    (sys.n() >= LARGE).then(|| {
        crate::progress::Spinner::start(format!(
            "{}: {what} of {} coordinates (dense, time grows as n³)",
            sys.name,
            sys.n()
        ))
    })
}

/// The undamped modes, with a spinner for a large model.
pub fn undamped(spec: &str, sys: &System) -> Result<bodyvib_core::modal::Modes> {
    let _s = spinner(sys, "undamped modes");
    in_model(spec, bodyvib_core::modal::undamped_modes(sys))
}

/// The damped modes, with a spinner for a large model.
pub fn damped(spec: &str, sys: &System) -> Result<bodyvib_core::modal::DampedModes> {
    let _s = spinner(sys, "damped modes");
    in_model(spec, bodyvib_core::modal::damped_modes(sys))
}

/// Prefixes an analysis error with the model it concerns.
pub fn in_model<T>(spec: &str, r: Result<T, bodyvib_core::AnalysisError>) -> Result<T> {
    r.map_err(|e| match e {
        bodyvib_core::AnalysisError::Nonlinear { .. } => {
            anyhow::anyhow!("{spec}: {e}; {LINEAR_PART_HINT}")
        }
        e => anyhow::anyhow!("{spec}: {e}"),
    })
}

/// The input class `name` given with `flag`, or the error listing them.
pub fn class_arg(
    flag: &str,
    name: &str,
) -> Result<&'static bodyvib_core::sim::classes::InputClass> {
    use bodyvib_core::sim::classes::{CLASSES, input_class};
    input_class(name).ok_or_else(|| {
        let names: Vec<&str> = CLASSES.iter().map(|c| c.name).collect();
        anyhow::anyhow!(
            "{flag} {name}: no such class (classes: {})",
            names.join(", ")
        )
    })
}

/// The most threads a command starts, per core.
pub const THREADS_PER_CORE: usize = 4;

/// The number of threads `--threads` asks for (default: every core),
/// refused as `--threads N: give 1 to …` beyond [`THREADS_PER_CORE`] a core.
pub fn thread_count(threads: Option<usize>) -> Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match threads {
        Some(t) if t == 0 || t > THREADS_PER_CORE * cores => anyhow::bail!(
            "--threads {t}: give 1 to {} ({THREADS_PER_CORE} per core on this machine's {cores})",
            THREADS_PER_CORE * cores
        ),
        Some(t) => Ok(t),
        None => Ok(cores),
    }
}

/// The thread pool of `--threads`, checked as [`thread_count`]; without it,
/// rayon's default (every core, or `RAYON_NUM_THREADS`).
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    thread_count(threads)?;
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()?)
}

/// What to do about a frequency-domain analysis of a nonlinear model.
pub const LINEAR_PART_HINT: &str =
    "pass --linear-part to analyse its linear part (stops open, no friction)";
