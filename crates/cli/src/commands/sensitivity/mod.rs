//! `sensitivity`: Sobol indices or Morris effects of a model's per-variant
//! results (natural frequencies, peaks, and per frequency its curves) to
//! the draws `--vary` makes ([`bodyvib_core::sensitivity`]), each draw an
//! input on the unit hypercube mapped to its distribution.

mod render;

use anyhow::{Result, anyhow, bail};
use bodyvib_core::frf::{Spacing, grid};
use bodyvib_core::sensitivity::{morris, sobol};
use bodyvib_core::sweep::{Sweep, Variant, Vary, factors_at};
use rayon::prelude::*;
use serde_json::{Map, Value, json};

use render::{Evaluations, csv, curves_json, table};

use super::sweep::vary;
use super::{in_model, load};
use crate::args::{MethodArg, SensitivityArgs, SensitivityFormat};
use crate::progress::Progress;

/// The most model evaluations one analysis makes (the scalars of each are
/// kept for the bootstrap: about 1 GB at 16 scalars).
pub const MAX_EVALUATIONS: usize = 1 << 23;

/// Design rows evaluated in parallel at a time.
const CHUNK_POINTS: usize = 1 << 13;

/// What the evaluations give, per point.
struct Evaluated {
    /// The scalars, in `names`' order.
    scalars: Vec<f64>,
    /// The curves' magnitudes, curve after curve (with --curves).
    curves: Option<Vec<f64>>,
}

pub fn run(args: &SensitivityArgs) -> Result<()> {
    let (mut model, sys) = load(&args.model)?;
    let part = vary::person_part(&model, args.reference.part.as_deref());
    let from = bodyvib_core::scaling::Person {
        body_mass_kg: args.reference.from_mass,
        stature_m: args.reference.from_stature,
    };
    let varied = vary::build(&mut model, &args.vary, part, from)?;
    let k = varied.labels.len();
    let per_row = match args.method {
        MethodArg::Sobol => k + 2,
        MethodArg::Morris => k + 1,
    };
    if args.curves && args.method == MethodArg::Morris {
        bail!("--curves: per-frequency indices are computed by --method sobol");
    }
    let evaluations = args.samples.saturating_mul(per_row);
    if args.samples < 2 || evaluations > MAX_EVALUATIONS {
        bail!(
            "--samples {}: give at least 2, and at most {MAX_EVALUATIONS} evaluations in all ({per_row} per sample for {k} inputs)",
            args.samples
        );
    }
    if args.bootstrap > sobol::MAX_BOOTSTRAP {
        bail!(
            "--bootstrap {}: at most {} bootstrap resamples",
            args.bootstrap,
            sobol::MAX_BOOTSTRAP
        );
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if let Some(t) = args.threads
        && (t == 0 || t > 4 * cores)
    {
        bail!(
            "--threads {t}: give 1 to {} (4 per core on this machine's {cores})",
            4 * cores
        );
    }
    if let Some(p) = &args.plot {
        crate::figures::check_path(p)?;
    }
    let f = in_model(&args.model, grid(0.3, 20.0, args.points, Spacing::Log))?;
    let n_modes = super::undamped(&args.model, &sys)?.modes.len();
    let mut sweep = Sweep::new(&model, &varied.vary, args.seed, &f)?.keep_curves(args.curves);
    let exposure = super::sweep::exposure::build(&args.exposure, &sys)?;
    if let Some(e) = &exposure {
        sweep = sweep.with_quadrature(e.quadrature.clone())?;
    }
    let mut names = bodyvib_core::sweep::scalar_names(n_modes, sweep.outputs());
    if let Some(e) = &exposure {
        names.extend(super::sweep::exposure::names(e).into_iter().map(|(n, _)| n));
    }
    if args.plot.is_some() && !names.contains(&args.plot_output) {
        bail!(
            "--plot-output {}: no such output (outputs: {})",
            args.plot_output,
            names.join(", ")
        );
    }
    let points: Vec<Vec<f64>> = match args.method {
        MethodArg::Sobol => sobol::design(k, args.samples, args.seed)?.points,
        MethodArg::Morris => morris::design(k, args.samples, args.levels, args.seed)?.points,
    };
    let curve_names: Vec<String> = std::iter::once("apparent_mass".to_string())
        .chain(sweep.outputs().iter().map(|(n, _)| n.clone()))
        .collect();
    let mut acc = sobol::Accumulator::new(k, curve_names.len() * f.len());
    let mut scalars: Vec<Vec<f64>> = vec![Vec::with_capacity(points.len()); names.len()];
    let mut log = Evaluations::open(args, &varied.labels, &names)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()?;
    let mut progress = Progress::new(&format!("sensitivity {}", args.model));
    let chunk = (CHUNK_POINTS / per_row).max(1) * per_row;
    for (c, block) in points.chunks(chunk).enumerate() {
        let at = c * chunk;
        let out: Vec<Evaluated> = pool.install(|| {
            block
                .par_iter()
                .enumerate()
                .map(|(j, u)| {
                    evaluate(
                        &sweep,
                        &varied.vary,
                        at + j,
                        u,
                        (n_modes, exposure.as_ref()),
                    )
                })
                .collect::<Result<_>>()
        })?;
        for (j, e) in out.iter().enumerate() {
            for (col, v) in scalars.iter_mut().zip(&e.scalars) {
                col.push(*v);
            }
            log.row(at + j, &block[j], &e.scalars)?;
        }
        if args.curves {
            for row in out.chunks(per_row) {
                let parts: Vec<&[f64]> = row
                    .iter()
                    .map(|e| e.curves.as_deref().unwrap_or(&[]))
                    .collect();
                acc.push(&parts)
                    .map_err(|e| anyhow!("{}: curves: {e}", args.model))?;
            }
        }
        progress.update((at + block.len()) as u64, Some(points.len() as u64));
    }
    drop(progress);
    log.finish()?;
    let report = match args.method {
        MethodArg::Sobol => {
            let d = sobol::Design {
                k,
                n: args.samples,
                points,
            };
            let mut outputs = Map::new();
            let mut for_plot = None;
            for (name, y) in names.iter().zip(&scalars) {
                let value = match sobol::indices(&d, y, args.bootstrap, args.seed) {
                    Ok(ix) => {
                        if *name == args.plot_output {
                            for_plot = Some(ix.clone());
                        }
                        Value::Array(
                            ix.iter()
                                .zip(&varied.labels)
                                .map(|(i, l)| {
                                    json!({"input": l, "first": i.first, "first_ci": nan_null(i.first_ci),
                                           "total": i.total, "total_ci": nan_null(i.total_ci)})
                                })
                                .collect(),
                        )
                    }
                    // An output that does not vary has no indices.
                    Err(bodyvib_core::sensitivity::SensitivityError::Constant) => Value::Null,
                    Err(e) => bail!("{}: {name}: {e}", args.model),
                };
                outputs.insert(name.clone(), value);
            }
            let curves = args.curves.then(|| curves_json(&acc, &curve_names, &f, k));
            if let Some(p) = &args.plot {
                let fig = crate::figures::sensitivity::figure(
                    &args.model,
                    &args.plot_output,
                    &varied.labels,
                    for_plot.as_deref(),
                    curves.as_ref(),
                );
                crate::figures::write(p, &fig)?;
            }
            json!({
                "model": args.model, "method": "sobol", "inputs": varied.labels,
                "base_samples": args.samples, "evaluations": d.points.len(),
                "bootstrap": args.bootstrap, "seed": args.seed,
                "outputs": outputs, "curves": curves,
            })
        }
        MethodArg::Morris => {
            let d = morris::design(k, args.samples, args.levels, args.seed)?;
            let mut outputs = Map::new();
            for (name, y) in names.iter().zip(&scalars) {
                let e =
                    morris::effects(&d, y).map_err(|e| anyhow!("{}: {name}: {e}", args.model))?;
                outputs.insert(
                    name.clone(),
                    Value::Array(
                        e.iter()
                            .zip(&varied.labels)
                            .map(|(e, l)| json!({"input": l, "mu": e.mu, "mu_star": e.mu_star, "sigma": nan_null(e.sigma)}))
                            .collect(),
                    ),
                );
            }
            if let Some(p) = &args.plot {
                let mu_star: Option<Vec<f64>> = outputs[&args.plot_output].as_array().map(|a| {
                    a.iter()
                        .map(|x| x["mu_star"].as_f64().unwrap_or(f64::NAN))
                        .collect()
                });
                let fig = crate::figures::sensitivity::morris_figure(
                    &args.model,
                    &args.plot_output,
                    &varied.labels,
                    mu_star.as_deref().unwrap_or(&[]),
                );
                crate::figures::write(p, &fig)?;
            }
            json!({
                "model": args.model, "method": "morris", "inputs": varied.labels,
                "trajectories": args.samples, "levels": args.levels,
                "evaluations": d.points.len(), "seed": args.seed, "outputs": outputs,
            })
        }
    };
    let text = match args.format {
        SensitivityFormat::Json => serde_json::to_string_pretty(&report)? + "\n",
        SensitivityFormat::Csv => csv(&report),
        SensitivityFormat::Table => table(&report),
    };
    crate::output::emit(args.out.output.as_deref(), &text)
}

/// JSON null for NaN (JSON has no NaN).
pub(super) fn nan_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// One point: the factors of each variation from the probabilities `u`
/// (one per draw), evaluated.
fn evaluate(
    sweep: &Sweep,
    vary: &[Vary],
    index: usize,
    u: &[f64],
    (modes, exposure): (usize, Option<&bodyvib_ride::population::Exposure>),
) -> Result<Evaluated> {
    let v: Variant = sweep.variant_of(index, factors_at(vary, u))?;
    let mut scalars = Vec::new();
    v.scalars_into(modes, &mut scalars);
    if let Some(e) = exposure {
        super::sweep::exposure::values(e, &v, &mut scalars);
    }
    let curves = v.curves.map(|c| {
        let mut all = c.apparent_mass;
        for o in c.outputs {
            all.extend(o);
        }
        all
    });
    Ok(Evaluated { scalars, curves })
}
