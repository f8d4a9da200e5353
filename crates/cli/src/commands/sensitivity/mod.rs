//! `sensitivity`: Sobol indices or Morris effects of a model's per-variant
//! results (natural frequencies, peaks, and per frequency its curves) to
//! the draws `--vary` makes ([`bodyvib_core::sensitivity`]), each draw an
//! input on the unit hypercube mapped to its distribution.

mod render;

use anyhow::{Result, anyhow, bail};
use bodyvib_core::frf::{Spacing, grid};
use bodyvib_core::sensitivity::analysis::{Analysis, MAX_EVALUATIONS, Method, Report};
use bodyvib_core::sensitivity::sobol::{self, Index};
use bodyvib_core::sweep::{Sweep, Variant};
use bodyvib_ride::population;

use render::{Evaluations, csv, table};

use super::sweep::vary;
use super::{in_model, load};
use crate::args::{MethodArg, SensitivityArgs, SensitivityFormat};
use crate::progress::Progress;

pub fn run(args: &SensitivityArgs) -> Result<()> {
    let (mut model, sys) = load(&args.model)?;
    let varied = vary::build(&mut model, &args.vary, &args.reference)?;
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
    let pool = crate::commands::thread_pool(args.threads)?;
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
    let names = population::scalar_names(n_modes, sweep.outputs(), exposure.as_ref());
    if args.plot.is_some() && !names.contains(&args.plot_output) {
        bail!(
            "--plot-output {}: no such output (outputs: {})",
            args.plot_output,
            names.join(", ")
        );
    }
    let method = match args.method {
        MethodArg::Sobol => Method::Sobol {
            samples: args.samples,
            bootstrap: args.bootstrap,
        },
        MethodArg::Morris => Method::Morris {
            trajectories: args.samples,
            levels: args.levels,
        },
    };
    let mut log = Evaluations::open(args, &varied.labels, &names)?;
    let mut progress = Progress::new(&format!("sensitivity {}", args.model));
    let scalars = |v: &Variant, out: &mut Vec<f64>| {
        population::scalars_into(v, n_modes, exposure.as_ref(), out);
    };
    let analysis = Analysis {
        sweep: &sweep,
        vary: &varied.vary,
        inputs: &varied.labels,
        names: &names,
        scalars: &scalars,
        method,
        seed: args.seed,
        curves: args.curves,
        model: args.model.clone(),
    };
    let report = pool
        .install(|| {
            analysis.run(&mut |c| {
                for (j, (u, y)) in c.points.iter().zip(c.scalars).enumerate() {
                    log.row(c.first + j, u, y).map_err(|e| e.to_string())?;
                }
                progress.update((c.first + c.points.len()) as u64, Some(c.total as u64));
                Ok(())
            })
        })
        .map_err(|e| anyhow!("{}: {e}", args.model))?;
    drop(progress);
    log.finish()?;
    if let Some(p) = &args.plot {
        let fig = match &report {
            Report::Sobol(r) => {
                let ix: Option<Vec<Index>> = r
                    .outputs
                    .get(&args.plot_output)
                    .cloned()
                    .flatten()
                    .map(|rows| {
                        rows.iter()
                            .map(|i| Index {
                                first: i.first,
                                first_ci: i.first_ci.unwrap_or(f64::NAN),
                                total: i.total,
                                total_ci: i.total_ci.unwrap_or(f64::NAN),
                            })
                            .collect()
                    });
                let curves = r.curves.as_ref().map(serde_json::to_value).transpose()?;
                crate::figures::sensitivity::figure(
                    &args.model,
                    &args.plot_output,
                    &varied.labels,
                    ix.as_deref(),
                    curves.as_ref(),
                )
            }
            Report::Morris(r) => {
                let mu_star: Vec<f64> = r
                    .outputs
                    .get(&args.plot_output)
                    .map(|rows| rows.iter().map(|e| e.mu_star).collect())
                    .unwrap_or_default();
                crate::figures::sensitivity::morris_figure(
                    &args.model,
                    &args.plot_output,
                    &varied.labels,
                    &mu_star,
                )
            }
        };
        crate::figures::write(p, &fig)?;
    }
    let report = serde_json::to_value(&report)?;
    let text = match args.format {
        SensitivityFormat::Json => format!("{}\n", serde_json::to_string_pretty(&report)?),
        SensitivityFormat::Csv => csv(&report),
        SensitivityFormat::Table => table(&report),
    };
    crate::output::emit(args.out.output.as_deref(), &text)
}
