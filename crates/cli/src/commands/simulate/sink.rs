//! Where finished rows go: statistics, evaluations, the output file and the figure.
use super::*;

/// What an evaluation watches.
#[derive(Clone, Copy)]
pub(super) enum Signal {
    /// Input j's acceleration.
    Input(usize),
    /// Column k of the simulator's rows.
    Channel(usize),
}

/// One weighted evaluation in progress.
pub(super) struct Eval {
    pub(super) name: String,
    pub(super) signal: Signal,
    pub(super) weighting: Weighting,
    pub(super) filter: WeightingFilter,
    pub(super) metrics: Metrics,
}

/// Where finished rows go: the statistics, the evaluations and the file.
pub(super) struct Sink {
    pub(super) p: usize,
    /// Rows taken so far.
    pub(super) emitted: u64,
    pub(super) plain: Vec<(f64, f64)>,
    pub(super) evals: Vec<Eval>,
    pub(super) weighted: Vec<f64>,
    pub(super) file: Option<Series>,
    pub(super) rows: Vec<f64>,
    pub(super) recorder: Option<Recorder>,
}

impl Sink {
    /// Feeds one block of every input through `sim` and takes the rows.
    pub(super) fn run(&mut self, sim: &mut Simulator, inputs: &[InputBuf]) -> Result<()> {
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
    pub(super) fn finish(&mut self, sim: &mut Simulator) -> Result<()> {
        let mut rows = std::mem::take(&mut self.rows);
        rows.clear();
        sim.finish(&mut rows);
        let r = self.take(&rows, &[]);
        self.rows = rows;
        r
    }

    pub(super) fn take(&mut self, rows: &[f64], inputs: &[InputBuf]) -> Result<()> {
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
