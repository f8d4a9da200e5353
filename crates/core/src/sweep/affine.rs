//! The fast path of a sweep: when the matrices are affine in the varied
//! parameters' scales, X(s) = X₀ + Σₚ (sₚ − 1) ΔXₚ with sₚ the product of
//! the factors that vary parameter p, a variant is assembled from parts
//! in a few hundred operations instead of evaluating every expression of the
//! model again. Stiffness and damping parameters enter Lagrange's equations
//! linearly, so this is the usual case; a parameter that enters otherwise
//! (a damping written as 2ζ√(km) with k varied) is caught by the check in
//! [`Affine::new`], and the sweep then assembles every variant in full.

use crate::model::{Model, ParameterValues};
use crate::system::System;

use super::Vary;
use super::congruence::{Congruence, PROBE};

/// Relative agreement asked of the affine prediction, block by block.
const TOLERANCE: f64 = 1e-11;

/// The system blocks as affine functions of the factors.
#[derive(Debug, Clone)]
pub(crate) struct Affine {
    /// Coordinates.
    pub n: usize,
    /// Inputs.
    pub m: usize,
    /// X₀, laid out by [`flatten`].
    pub base: Vec<f64>,
    /// Per varied parameter, the nonzero entries of ΔXₚ: (index, value).
    pub parts: Vec<Vec<(usize, f64)>>,
    /// Per varied parameter, its value at scale 1 (SI).
    pub values: Vec<f64>,
    /// Per [`Vary`], the varied parameter (index into `parts`) it scales.
    pub slot: Vec<usize>,
    /// Per [`Vary`], its draw.
    pub draws: Vec<usize>,
    /// The coordinates in groups that no entry of K, C or M couples, for
    /// any factors: D(s) is block diagonal in them.
    pub groups: Vec<Vec<usize>>,
    /// Outputs.
    pub outputs: usize,
    /// A draw applied as a congruence (a stature), whose factors the
    /// parts' scales leave out.
    pub congruence: Option<Congruence>,
}

/// The nine blocks in one vector: K, C, M (n×n each, row-major), then Kqu,
/// Cqu, Mqu (n×m), then Kuu, Cuu, Muu (m×m); then each output's gains, its
/// n coordinates' then its m inputs' (outputs may depend on parameters
/// too: a tyre's load is its stiffness times its compression).
pub(crate) fn flatten(sys: &System) -> Vec<f64> {
    let (n, m) = (sys.n(), sys.m());
    let mut x = Vec::with_capacity(3 * (n * n + n * m + m * m) + sys.outputs.len() * (n + m));
    let blocks = [&sys.stiffness, &sys.damping, &sys.mass];
    let push = |x: &mut Vec<f64>, b: &faer::Mat<f64>| {
        for i in 0..b.nrows() {
            for j in 0..b.ncols() {
                x.push(b[(i, j)]);
            }
        }
    };
    for b in blocks {
        push(&mut x, &b.qq);
    }
    for b in blocks {
        push(&mut x, &b.qu);
    }
    for b in blocks {
        push(&mut x, &b.uu);
    }
    for o in &sys.outputs {
        x.extend_from_slice(&o.coordinate_gains);
        x.extend_from_slice(&o.input_gains);
    }
    x
}

/// Where each of the nine blocks starts in [`flatten`]'s layout, and its
/// length; the tenth is every output's gains.
fn block_ranges(n: usize, m: usize, outputs: usize) -> [(usize, usize); 10] {
    let mut out = [(0, 0); 10];
    let mut at = 0;
    for (b, r) in out.iter_mut().enumerate() {
        let len = match b / 3 {
            0 => n * n,
            1 => n * m,
            2 => m * m,
            _ => outputs * (n + m),
        };
        *r = (at, len);
        at += len;
    }
    out
}

impl Affine {
    /// Measures each part from the model about `base` (its system and
    /// parameter values at factor 1) and checks the prediction at the
    /// factors of `checks` (the sweep's first variants); when that fails,
    /// the same with one draw at a time applied as a congruence (module
    /// `congruence`: a person's stature). `None` when the model is neither
    /// or does not assemble.
    pub fn new(
        model: &Model,
        base: (&System, &ParameterValues),
        vary: &[Vary],
        checks: &[Vec<f64>],
    ) -> Option<Affine> {
        if let Some(a) = Affine::build(model, base, vary, checks, None) {
            return Some(a);
        }
        let mut draws: Vec<usize> = vary.iter().map(|v| v.draw).collect();
        draws.sort_unstable();
        draws.dedup();
        draws
            .into_iter()
            .find_map(|d| Affine::build(model, base, vary, checks, Some(d)))
    }

    /// [`Affine::new`] with draw `congruent` (if any) as a congruence.
    fn build(
        model: &Model,
        base: (&System, &ParameterValues),
        vary: &[Vary],
        checks: &[Vec<f64>],
        congruent: Option<usize>,
    ) -> Option<Affine> {
        let np = model.parameters.len();
        let assemble = |factors: &[(usize, f64)]| -> Option<(System, ParameterValues)> {
            let mut scale = vec![1.0; np];
            for &(p, f) in factors {
                *scale.get_mut(p)? *= f;
            }
            let values = model.parameter_values_scaled(&scale).ok()?;
            let sys = model.assemble_with(&values).ok()?;
            Some((sys, values))
        };
        let (sys0, values0) = base;
        let base = flatten(sys0);
        let (n, m) = (sys0.n(), sys0.m());
        // The distinct parameters, in order of first use.
        let mut params: Vec<usize> = Vec::new();
        let slot: Vec<usize> = vary
            .iter()
            .map(|v| match params.iter().position(|&p| p == v.parameter) {
                Some(k) => k,
                None => {
                    params.push(v.parameter);
                    params.len() - 1
                }
            })
            .collect();
        let in_draw = |v: &Vary| Some(v.draw) == congruent;
        let congruence = match congruent {
            None => None,
            Some(draw) => {
                let (k, first) = vary.iter().enumerate().find(|(_, v)| v.draw == draw)?;
                let at: Vec<(usize, f64)> = (vary.iter())
                    .filter(|v| v.draw == draw)
                    .map(|v| (v.parameter, PROBE.powi(v.power)))
                    .collect();
                let (sys, _) = assemble(&at)?;
                let ranges = block_ranges(n, m, sys0.outputs.len());
                Some(Congruence {
                    draw,
                    vary: k,
                    power: first.power,
                    exponents: Congruence::exponents(&base, &flatten(&sys), &ranges)?,
                })
            }
        };
        let mut parts: Vec<Vec<(usize, f64)>> = Vec::with_capacity(params.len());
        for &parameter in &params {
            // A scale other than 1 inside the first factor's support (2 for
            // a distribution that is all 1, whose rows may still come from
            // a table: `Sweep::variant_of`); none for a parameter only the
            // congruence varies.
            let Some(first) = vary
                .iter()
                .find(|v| v.parameter == parameter && !in_draw(v))
            else {
                parts.push(Vec::new());
                continue;
            };
            let probe = first.distribution.probe().powi(first.power);
            let probe = if probe == 1.0 || !probe.is_finite() {
                2.0
            } else {
                probe
            };
            let (sys, _) = assemble(&[(parameter, probe)])?;
            let x = flatten(&sys);
            parts.push(
                x.iter()
                    .zip(&base)
                    .enumerate()
                    .filter(|(_, (a, b))| a != b)
                    .map(|(i, (a, b))| (i, (a - b) / (probe - 1.0)))
                    .collect(),
            );
        }
        let coupled = |i: usize, j: usize| {
            (0..3).any(|kind| {
                let at = kind * n * n + i * n + j;
                base[at] != 0.0 || parts.iter().any(|p| p.iter().any(|&(x, _)| x == at))
            })
        };
        let groups = components(n, coupled);
        let affine = Affine {
            n,
            m,
            base,
            parts,
            values: params.iter().map(|&p| values0.values()[p]).collect(),
            slot,
            draws: vary.iter().map(|v| v.draw).collect(),
            groups,
            outputs: sys0.outputs.len(),
            congruence,
        };
        for factors in checks {
            let pairs: Vec<(usize, f64)> = vary
                .iter()
                .zip(factors)
                .map(|(v, &f)| (v.parameter, f))
                .collect();
            let (sys, values) = assemble(&pairs)?;
            if !affine.agrees(&flatten(&sys), factors) {
                return None;
            }
            // The values column is value × factor: no varied parameter may
            // be defined from another.
            let same = vary
                .iter()
                .zip(affine.values(factors))
                .all(|(v, x)| (values.values()[v.parameter] - x).abs() <= TOLERANCE * x.abs());
            if !same {
                return None;
            }
        }
        Some(affine)
    }

    /// Each varied parameter's scale: the product of its factors, those
    /// of the congruence's draw left out unless `all`.
    fn scales(&self, factors: &[f64], all: bool) -> Vec<f64> {
        let mut s = vec![1.0; self.parts.len()];
        for (i, (&k, &f)) in self.slot.iter().zip(factors).enumerate() {
            let congruent = self
                .congruence
                .as_ref()
                .is_some_and(|c| self.draws[i] == c.draw);
            if all || !congruent {
                s[k] *= f;
            }
        }
        s
    }

    /// X at `factors` (one per [`Vary`]), into `out` (resized).
    pub fn at(&self, factors: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend_from_slice(&self.base);
        for (part, s) in self.parts.iter().zip(self.scales(factors, false)) {
            let d = s - 1.0;
            for &(i, v) in part {
                out[i] += d * v;
            }
        }
        if let Some(c) = &self.congruence {
            c.apply(c.ratio(factors), out);
        }
    }

    /// The value (SI) of each [`Vary`]'s parameter at `factors`.
    pub fn values(&self, factors: &[f64]) -> Vec<f64> {
        let s = self.scales(factors, true);
        self.slot.iter().map(|&k| self.values[k] * s[k]).collect()
    }

    /// Whether the prediction at `factors` matches `full`, block by block.
    fn agrees(&self, full: &[f64], factors: &[f64]) -> bool {
        let mut x = Vec::new();
        self.at(factors, &mut x);
        full.len() == x.len()
            && block_ranges(self.n, self.m, self.outputs)
                .iter()
                .all(|&(at, len)| {
                    let (a, b) = (&x[at..at + len], &full[at..at + len]);
                    let scale = a.iter().chain(b).fold(0.0f64, |s, v| s.max(v.abs()));
                    a.iter()
                        .zip(b)
                        .all(|(p, q)| (p - q).abs() <= TOLERANCE * scale)
                })
    }

    /// The K, C or M block (`kind` 0, 1, 2) of kind `group` (0 qq, 1 qu, 2 uu) of `x`.
    pub fn block<'x>(&self, x: &'x [f64], group: usize, kind: usize) -> &'x [f64] {
        let (at, len) = block_ranges(self.n, self.m, self.outputs)[3 * group + kind];
        &x[at..at + len]
    }

    /// Output `j`'s coordinate gains (n) and input gains (m) in `x`.
    pub fn output<'x>(&self, x: &'x [f64], j: usize) -> (&'x [f64], &'x [f64]) {
        let (at, _) = block_ranges(self.n, self.m, self.outputs)[9];
        let at = at + j * (self.n + self.m);
        x[at..at + self.n + self.m].split_at(self.n)
    }
}

/// The connected components of the graph on 0..n with an edge where
/// `coupled(i, j)`, each ascending, in order of their least member.
fn components(n: usize, coupled: impl Fn(usize, usize) -> bool) -> Vec<Vec<usize>> {
    let mut group = vec![usize::MAX; n];
    let mut out: Vec<Vec<usize>> = Vec::new();
    for start in 0..n {
        if group[start] != usize::MAX {
            continue;
        }
        let g = out.len();
        group[start] = g;
        let mut members = vec![start];
        let mut next = 0;
        while let Some(&i) = members.get(next) {
            next += 1;
            for (j, gj) in group.iter_mut().enumerate() {
                if *gj == usize::MAX && (coupled(i, j) || coupled(j, i)) {
                    *gj = g;
                    members.push(j);
                }
            }
        }
        members.sort_unstable();
        out.push(members);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::components;

    #[test]
    fn components_of_a_block_diagonal_pattern() {
        // 0–3 and 1–2–4 coupled, 5 alone.
        let edges = [(0, 3), (2, 1), (4, 2)];
        let coupled = |i: usize, j: usize| i == j || edges.contains(&(i, j));
        assert_eq!(
            components(6, coupled),
            vec![vec![0, 3], vec![1, 2, 4], vec![5]]
        );
    }
}
