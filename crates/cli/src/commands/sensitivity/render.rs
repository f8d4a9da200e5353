//! `sensitivity`'s outputs: the evaluations file, and the indices as CSV
//! or a table for people.

use std::fmt::Write as _;
use std::io::Write as _;

use anyhow::{Result, anyhow};
use serde_json::Value;

use crate::args::SensitivityArgs;
use crate::table::{Table, num};

/// The evaluations file, written as the points are evaluated.
pub(super) struct Evaluations(Option<(crate::output::Streamed, std::io::BufWriter<std::fs::File>)>);

impl Evaluations {
    pub(super) fn open(
        args: &SensitivityArgs,
        inputs: &[String],
        names: &[String],
    ) -> Result<Evaluations> {
        let Some(path) = &args.evaluations else {
            return Ok(Evaluations(None));
        };
        let (guard, mut w) = crate::output::Streamed::create(path)?;
        let mut head = String::from("point");
        for l in inputs {
            write!(head, ",u_{l}")?;
        }
        for n in names {
            write!(head, ",{n}")?;
        }
        writeln!(w, "{head}").map_err(|e| anyhow!("{}: cannot write: {e}", path.display()))?;
        Ok(Evaluations(Some((guard, w))))
    }

    pub(super) fn row(&mut self, point: usize, u: &[f64], y: &[f64]) -> Result<()> {
        let Some((guard, w)) = &mut self.0 else {
            return Ok(());
        };
        let mut line = point.to_string();
        let mut b = ryu::Buffer::new();
        for v in u.iter().chain(y) {
            crate::output::push_number(&mut line, &mut b, *v);
        }
        line.push('\n');
        w.write_all(line.as_bytes())
            .map_err(|e| anyhow!("{}: cannot write: {e}", guard.path().display()))
    }

    pub(super) fn finish(self) -> Result<()> {
        if let Some((guard, mut w)) = self.0 {
            w.flush()
                .map_err(|e| anyhow!("{}: cannot write: {e}", guard.path().display()))?;
            drop(w);
            guard.commit()?;
        }
        Ok(())
    }
}

/// The scalar indices as CSV: one row per output and input.
pub(super) fn csv(r: &Value) -> String {
    let sobol = r["method"] == "sobol";
    let keys: &[&str] = if sobol {
        &["first", "first_ci", "total", "total_ci"]
    } else {
        &["mu", "mu_star", "sigma"]
    };
    let mut out = format!("output,input,{}\n", keys.join(","));
    if let Some(outputs) = r["outputs"].as_object() {
        for (name, ix) in outputs {
            for i in ix.as_array().into_iter().flatten() {
                let cells: Vec<String> = keys
                    .iter()
                    .map(|k| i[*k].as_f64().map_or("NaN".into(), |v| v.to_string()))
                    .collect();
                let input = i["input"].as_str().unwrap_or("");
                writeln!(out, "{name},{input},{}", cells.join(",")).ok();
            }
        }
    }
    out
}

/// The indices for people: one table per output.
pub(super) fn table(r: &Value) -> String {
    let sobol = r["method"] == "sobol";
    let mut out = format!(
        "{}: {} over {} evaluations of {} inputs\n",
        r["model"].as_str().unwrap_or(""),
        if sobol {
            "Sobol indices (Jansen estimators, ± 95 % bootstrap interval)"
        } else {
            "Morris elementary effects (per unit of each input's probability)"
        },
        r["evaluations"],
        r["inputs"].as_array().map_or(0, Vec::len)
    );
    let f = |v: &Value| v.as_f64().map_or("—".to_string(), |x| num(x, 3));
    for (name, ix) in r["outputs"].as_object().into_iter().flatten() {
        writeln!(out, "\n{name}").ok();
        let Some(ix) = ix.as_array() else {
            out.push_str("  does not vary over the design\n");
            continue;
        };
        let head: Vec<String> = if sobol {
            ["input", "first", "±", "total", "±"]
        } else {
            ["input", "mu", "mu*", "sigma", ""]
        }
        .map(String::from)
        .to_vec();
        let mut t = Table::new(head, 1);
        for i in ix {
            let row: Vec<String> = if sobol {
                vec![
                    i["input"].as_str().unwrap_or("").into(),
                    f(&i["first"]),
                    f(&i["first_ci"]),
                    f(&i["total"]),
                    f(&i["total_ci"]),
                ]
            } else {
                vec![
                    i["input"].as_str().unwrap_or("").into(),
                    f(&i["mu"]),
                    f(&i["mu_star"]),
                    f(&i["sigma"]),
                    String::new(),
                ]
            };
            t.push(row);
        }
        out.push_str(&t.render());
    }
    out
}
