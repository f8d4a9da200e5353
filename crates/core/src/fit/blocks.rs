//! A system's blocks with the inputs' motion e applied, as plain arrays
//! ([`Reduced`]), and the entries of a derivative's that are not zero
//! ([`Sparse`]): a parameter's derivative touches a few entries (a spring's
//! ends), and the frequency loop works on those alone.

use faer::{Mat, c64};

use crate::system::System;

/// Column-major n×n K, C, M; the n-vectors Kqu e, Cqu e, Mqu e; eᵀKuu e,
/// eᵀCuu e, eᵀMuu e; each output's coordinate gains and its input gains · e.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Reduced {
    pub(super) n: usize,
    k: Vec<f64>,
    c: Vec<f64>,
    m: Vec<f64>,
    kq: Vec<f64>,
    cq: Vec<f64>,
    mq: Vec<f64>,
    uu: [f64; 3],
    pub(super) gains: Vec<Vec<f64>>,
    pub(super) input: Vec<f64>,
}

impl Reduced {
    pub(super) fn of(sys: &System, e: &[f64]) -> Reduced {
        let n = sys.stiffness.qq.nrows();
        let square = |x: &Mat<f64>| -> Vec<f64> { (0..n * n).map(|k| x[(k % n, k / n)]).collect() };
        let times_e = |x: &Mat<f64>| -> Vec<f64> {
            (0..n)
                .map(|i| e.iter().enumerate().map(|(j, ej)| x[(i, j)] * ej).sum())
                .collect()
        };
        let quadratic = |x: &Mat<f64>| -> f64 {
            (0..e.len())
                .flat_map(|i| (0..e.len()).map(move |j| (i, j)))
                .map(|(i, j)| x[(i, j)] * e[i] * e[j])
                .sum()
        };
        let (k, c, m) = (&sys.stiffness, &sys.damping, &sys.mass);
        Reduced {
            n,
            k: square(&k.qq),
            c: square(&c.qq),
            m: square(&m.qq),
            kq: times_e(&k.qu),
            cq: times_e(&c.qu),
            mq: times_e(&m.qu),
            uu: [quadratic(&k.uu), quadratic(&c.uu), quadratic(&m.uu)],
            gains: sys
                .outputs
                .iter()
                .map(|o| o.coordinate_gains.clone())
                .collect(),
            input: (sys.outputs.iter())
                .map(|o| o.input_gains.iter().zip(e).map(|(a, b)| a * b).sum())
                .collect(),
        }
    }

    /// Each array of the blocks, in one order.
    fn arrays(&self) -> impl Iterator<Item = &[f64]> {
        [&self.k, &self.c, &self.m, &self.kq, &self.cq, &self.mq]
            .into_iter()
            .map(Vec::as_slice)
            .chain([&self.uu[..], &self.input])
            .chain(self.gains.iter().map(Vec::as_slice))
    }

    fn arrays_mut(&mut self) -> impl Iterator<Item = &mut [f64]> {
        [
            &mut self.k,
            &mut self.c,
            &mut self.m,
            &mut self.kq,
            &mut self.cq,
            &mut self.mq,
        ]
        .into_iter()
        .map(Vec::as_mut_slice)
        .chain([&mut self.uu[..], &mut self.input])
        .chain(self.gains.iter_mut().map(Vec::as_mut_slice))
    }

    /// (a − b) / w, entry by entry (a central difference).
    pub(super) fn difference(a: &Reduced, b: &Reduced, w: f64) -> Reduced {
        let mut out = a.clone();
        for (x, y) in out.arrays_mut().zip(b.arrays()) {
            x.iter_mut().zip(y).for_each(|(u, v)| *u = (*u - v) / w);
        }
        out
    }

    /// self += a · other, entry by entry.
    pub(super) fn axpy(&mut self, a: f64, other: &Reduced) {
        for (x, y) in self.arrays_mut().zip(other.arrays()) {
            x.iter_mut().zip(y).for_each(|(u, v)| *u += a * v);
        }
    }

    /// Whether `other` has the same entries to `tolerance` relative to its
    /// largest.
    pub(super) fn agrees(&self, other: &Reduced, tolerance: f64) -> bool {
        let scale = other
            .arrays()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        self.arrays()
            .flatten()
            .zip(other.arrays().flatten())
            .all(|(u, v)| (u - v).abs() <= tolerance * scale)
    }

    /// K, C and M symmetric (as they are from energies), so that D = Dᵀ.
    pub(super) fn symmetric(&self) -> bool {
        let n = self.n;
        [&self.k, &self.c, &self.m]
            .iter()
            .all(|x| (0..n).all(|i| (0..i).all(|j| x[j * n + i] == x[i * n + j])))
    }

    /// K[i, j] += a·K[i, i], K[j, i] −= the same: a test's unsymmetric D.
    #[cfg(test)]
    pub(super) fn skew_stiffness(&mut self, i: usize, j: usize, a: f64) {
        let n = self.n;
        let v = a * self.k[i * n + i];
        self.k[j * n + i] += v;
        self.k[i * n + j] -= v;
    }

    /// K, C and M, column-major.
    pub(super) fn kcm(&self) -> [&[f64]; 3] {
        [&self.k, &self.c, &self.m]
    }

    /// Kqu e, Cqu e, Mqu e: b(s)'s coefficients.
    pub(super) fn b_coefficients(&self) -> [&[f64]; 3] {
        [&self.kq, &self.cq, &self.mq]
    }

    /// D(jω) = K − ω²M + jωC, column-major, appended to `out`.
    pub(super) fn d(&self, w: f64, out: &mut Vec<c64>) {
        let (k, c, m) = (&self.k, &self.c, &self.m);
        out.extend((0..k.len()).map(|i| at(k[i], c[i], m[i], w)));
    }

    /// b(jω) = (Kqu + jωCqu − ω²Mqu) e, appended to `out`.
    pub(super) fn b(&self, w: f64, out: &mut Vec<c64>) {
        let (k, c, m) = (&self.kq, &self.cq, &self.mq);
        out.extend((0..k.len()).map(|i| at(k[i], c[i], m[i], w)));
    }

    /// eᵀBuu(jω)e.
    pub(super) fn uu(&self, w: f64) -> c64 {
        at(self.uu[0], self.uu[1], self.uu[2], w)
    }
}

/// k + jωc − ω²m.
fn at(k: f64, c: f64, m: f64, w: f64) -> c64 {
    c64::new(k - w * w * m, w * c)
}

/// The entries of a derivative's blocks that are not zero.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Sparse {
    /// (row, column, k, c, m) of ∂D.
    d: Vec<(usize, usize, f64, f64, f64)>,
    /// (row, kq, cq, mq) of ∂b.
    b: Vec<(usize, f64, f64, f64)>,
    /// The rows where ∂b + ∂D Q may not be zero, ascending.
    pub(super) rows: Vec<usize>,
    /// (coordinate, gain) of each output's ∂c.
    gains: Vec<Vec<(usize, f64)>>,
    /// Each output's ∂dᵀe.
    pub(super) input: Vec<f64>,
    uu: [f64; 3],
}

impl Sparse {
    pub(super) fn of(r: &Reduced) -> Sparse {
        let n = r.n;
        let d: Vec<_> = (0..n * n)
            .map(|k| (k % n, k / n, r.k[k], r.c[k], r.m[k]))
            .filter(|(_, _, k, c, m)| *k != 0.0 || *c != 0.0 || *m != 0.0)
            .collect();
        let b: Vec<_> = (0..n)
            .map(|i| (i, r.kq[i], r.cq[i], r.mq[i]))
            .filter(|(_, k, c, m)| *k != 0.0 || *c != 0.0 || *m != 0.0)
            .collect();
        let mut rows: Vec<usize> = d.iter().map(|e| e.0).chain(b.iter().map(|e| e.0)).collect();
        rows.sort_unstable();
        rows.dedup();
        let gains = (r.gains.iter())
            .map(|g| {
                (g.iter().copied().enumerate())
                    .filter(|(_, v)| *v != 0.0)
                    .collect()
            })
            .collect();
        Sparse {
            d,
            b,
            rows,
            gains,
            input: r.input.clone(),
            uu: r.uu,
        }
    }

    /// rhs = ∂b + ∂D q on `rows` (the other entries of `rhs` are not
    /// touched, and are not to be read), and (∂b)ᵀq.
    pub(super) fn rhs(&self, w: f64, q: &[c64], rhs: &mut [c64]) -> c64 {
        for &i in &self.rows {
            rhs[i] = c64::new(0.0, 0.0);
        }
        let mut bq = c64::new(0.0, 0.0);
        for &(i, k, c, m) in &self.b {
            let db = at(k, c, m, w);
            rhs[i] += db;
            bq += db * q[i];
        }
        for &(i, j, k, c, m) in &self.d {
            rhs[i] += at(k, c, m, w) * q[j];
        }
        bq
    }

    /// (∂c_o)ᵀ q.
    pub(super) fn gain(&self, o: usize, q: &[c64]) -> c64 {
        self.gains[o].iter().map(|&(i, g)| q[i] * g).sum()
    }

    /// eᵀ∂Buu(jω)e.
    pub(super) fn uu(&self, w: f64) -> c64 {
        at(self.uu[0], self.uu[1], self.uu[2], w)
    }
}
