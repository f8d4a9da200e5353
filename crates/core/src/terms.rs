//! Where assembly puts its terms: the dense [`Blocks`] the analyses of
//! small and medium models use, or the [`SparseBlocks`] of a large model,
//! whose lowest modes [`crate::modal::lowest`] finds without an n × n matrix.
//!
//! Both are filled by the same assembly (energies, bodies, attachments), so
//! a sparse model has exactly the terms its dense form would.

use crate::system::Blocks;

/// Storage for the quadratic terms of one kind (mass, damping or stiffness)
/// over the variables, numbered coordinates then inputs.
pub trait Terms: Clone + std::fmt::Debug {
    /// No terms, over `n` coordinates and `m` inputs.
    fn zeros(n: usize, m: usize) -> Self;

    /// Adds `v` at variables (i, j); the input–coordinate entries (i ≥ n,
    /// j < n) are the transpose of the coordinate–input ones and not kept.
    fn add(&mut self, i: usize, j: usize, v: f64);

    /// Calls `f(i, j, v)` for each kept entry, coordinate–input ones also as
    /// their transpose, in an order fixed by the storage.
    fn for_each_entry(&self, f: impl FnMut(usize, usize, f64));

    /// Makes the coordinate–coordinate and input–input parts exactly
    /// symmetric after products that round (i, j) and (j, i) apart.
    fn symmetrise(&mut self);

    /// Whether a term was refused for a limit (only [`SparseBlocks`] has
    /// one: [`MAX_SPARSE_ENTRIES`]).
    fn overflowed(&self) -> bool {
        false
    }

    /// Marks a term refused (an attached model's, carried to the composite).
    fn set_overflowed(&mut self) {}

    /// Adds `weight·w wᵀ` where `w = [a; b]` over coordinates then inputs.
    fn add_square(&mut self, weight: f64, w: &[f64]) {
        let nonzero: Vec<(usize, f64)> = w
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, c)| c != 0.0)
            .collect();
        self.add_terms(weight, &nonzero);
    }

    /// Adds `weight·w wᵀ` for w given by its terms (variable, coefficient),
    /// ascending in variable: an element's cost is its own size squared,
    /// not the model's.
    fn add_terms(&mut self, weight: f64, terms: &[(usize, f64)]) {
        if self.overflowed() {
            return;
        }
        for &(i, wi) in terms.iter().filter(|t| t.1 != 0.0) {
            for &(j, wj) in terms.iter().filter(|t| t.1 != 0.0) {
                // wi·wj first: exactly symmetric (products commute, chains do not).
                self.add(i, j, weight * (wi * wj));
            }
        }
    }
}

impl Terms for Blocks {
    fn zeros(n: usize, m: usize) -> Self {
        Blocks::zeros(n, m)
    }

    fn add(&mut self, i: usize, j: usize, v: f64) {
        let n = self.qq.nrows();
        match (i < n, j < n) {
            (true, true) => self.qq[(i, j)] += v,
            (true, false) => self.qu[(i, j - n)] += v,
            (false, false) => self.uu[(i - n, j - n)] += v,
            (false, true) => {}
        }
    }

    fn for_each_entry(&self, mut f: impl FnMut(usize, usize, f64)) {
        let (n, m) = (self.qq.nrows(), self.uu.nrows());
        for r in 0..n + m {
            for c in 0..n + m {
                let v = match (r < n, c < n) {
                    (true, true) => self.qq[(r, c)],
                    (true, false) => self.qu[(r, c - n)],
                    (false, true) => self.qu[(c, r - n)],
                    (false, false) => self.uu[(r - n, c - n)],
                };
                f(r, c, v);
            }
        }
    }

    fn symmetrise(&mut self) {
        for x in [&mut self.qq, &mut self.uu] {
            for i in 0..x.nrows() {
                for j in 0..i {
                    let v = 0.5 * (x[(i, j)] + x[(j, i)]);
                    x[(i, j)] = v;
                    x[(j, i)] = v;
                }
            }
        }
    }
}

/// The most entries one [`SparseBlocks`] keeps (2^25, 512 MiB of
/// triplets): an expression over many motions adds the square of their
/// count, so a small file could otherwise ask for more than any machine has.
pub const MAX_SPARSE_ENTRIES: usize = 1 << 25;

/// The terms of one kind as triplets (i, j, v) over the variables, both
/// triangles, duplicates summed when the matrices are formed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SparseBlocks {
    n: usize,
    m: usize,
    entries: Vec<(u32, u32, f64)>,
    /// Set when an entry beyond [`MAX_SPARSE_ENTRIES`] was refused.
    overflowed: bool,
}

impl SparseBlocks {
    /// Number of coordinates.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of inputs.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Number of triplets kept (duplicates counted).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no triplet is kept.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The coordinate–coordinate triplets (i, j, v), both triangles.
    pub fn coordinate_entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let n = self.n;
        self.entries
            .iter()
            .map(|&(i, j, v)| (i as usize, j as usize, v))
            .filter(move |&(i, j, _)| i < n && j < n)
    }

    /// Column `j` of the coordinate–input block (n values).
    pub fn input_column(&self, j: usize) -> Vec<f64> {
        let n = self.n;
        let mut col = vec![0.0; n];
        for &(r, c, v) in &self.entries {
            let (r, c) = (r as usize, c as usize);
            if r < n && c == n + j {
                col[r] += v;
            }
        }
        col
    }

    /// The input–input entry (j, j).
    pub fn input_diagonal(&self, j: usize) -> f64 {
        let at = (self.n + j) as u32;
        self.entries
            .iter()
            .filter(|&&(r, c, _)| r == at && c == at)
            .map(|e| e.2)
            .sum()
    }
}

impl Terms for SparseBlocks {
    fn zeros(n: usize, m: usize) -> Self {
        SparseBlocks {
            n,
            m,
            ..SparseBlocks::default()
        }
    }

    fn add(&mut self, i: usize, j: usize, v: f64) {
        if (i >= self.n && j < self.n) || v == 0.0 {
            return;
        }
        let (Ok(i), Ok(j)) = (u32::try_from(i), u32::try_from(j)) else {
            self.overflowed = true;
            return;
        };
        if self.overflowed || self.entries.len() >= MAX_SPARSE_ENTRIES {
            self.overflowed = true;
            return;
        }
        self.entries.push((i, j, v));
    }

    fn for_each_entry(&self, mut f: impl FnMut(usize, usize, f64)) {
        let n = self.n;
        for &(i, j, v) in &self.entries {
            let (i, j) = (i as usize, j as usize);
            f(i, j, v);
            if i < n && j >= n {
                f(j, i, v);
            }
        }
    }

    fn overflowed(&self) -> bool {
        self.overflowed
    }

    fn set_overflowed(&mut self) {
        self.overflowed = true;
    }

    /// Triplets stay as added: the matrices are formed from one triangle
    /// (see [`crate::modal::lowest`]), so (i, j) and (j, i) never disagree.
    fn symmetrise(&mut self) {}
}
