//! The sparse pencil (K, M) of a large model: products, the factor of
//! K − σM the shift-invert Lanczos solves with, and the count of
//! eigenvalues below a point by Sylvester's law of inertia.
//!
//! faer's sparse Cholesky (with its AMD ordering) does the factoring. Its
//! simplicial LDLᵀ keeps each pivot dᵢ first in its column of the factor,
//! which is where the inertia is read from: the number of negative pivots
//! of K − cM is the number of eigenvalues of K x = λ M x below c (M positive
//! definite; a symmetric permutation keeps the inertia).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::linalg::{SupernodalThreshold, amd};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

use crate::error::AnalysisError;
use crate::terms::SparseBlocks;

/// The most values a factor of K − σM may hold (2^27, 1 GiB): a model whose
/// ordering still fills in more is refused before the factor is allocated.
pub const MAX_FACTOR_VALUES: usize = 1 << 27;

/// One symmetric matrix, whole (both triangles) for products and as its
/// lower triangle for factoring.
#[derive(Debug)]
pub(crate) struct Symmetric {
    /// Column j's rows and values, both triangles.
    full: SparseColMat<usize, f64>,
    /// The lower triangle (i ≥ j).
    lower: Vec<Triplet<usize, usize, f64>>,
}

impl Symmetric {
    /// The coordinate–coordinate block of `b`; the lower triangle is taken
    /// and mirrored, so the matrix is exactly symmetric.
    pub(crate) fn of(b: &SparseBlocks) -> Result<Self, AnalysisError> {
        let n = b.n();
        let lower: Vec<Triplet<usize, usize, f64>> = b
            .coordinate_entries()
            .filter(|&(i, j, _)| i >= j)
            .map(|(i, j, v)| Triplet::new(i, j, v))
            .collect();
        let mut both = lower.clone();
        both.extend(
            lower
                .iter()
                .filter(|t| t.row != t.col)
                .map(|t| Triplet::new(t.col, t.row, t.val)),
        );
        let full = SparseColMat::try_new_from_triplets(n, n, &both)
            .map_err(|_| AnalysisError::InconsistentSizes("the sparse matrices"))?;
        Ok(Symmetric { full, lower })
    }

    /// Its order.
    pub(crate) fn n(&self) -> usize {
        self.full.nrows()
    }

    /// y = A x.
    pub(crate) fn times(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        let a = self.full.as_ref();
        for (j, &xj) in x.iter().enumerate() {
            if xj == 0.0 {
                continue;
            }
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                y[i] += v * xj;
            }
        }
    }

    /// The Frobenius norm.
    pub(crate) fn frobenius(&self) -> f64 {
        let a = self.full.as_ref();
        (0..a.ncols())
            .flat_map(|j| a.val_of_col(j).iter())
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt()
    }

    /// The diagonal.
    pub(crate) fn diagonal(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.full.nrows()];
        for t in &self.lower {
            if t.row == t.col {
                d[t.row] += t.val;
            }
        }
        d
    }
}

/// K − σM, lower triangle, with the pattern of K and M both (so every
/// shift shares one symbolic factorisation).
fn shifted(
    k: &Symmetric,
    m: &Symmetric,
    sigma: f64,
) -> Result<SparseColMat<usize, f64>, AnalysisError> {
    let n = k.full.nrows();
    let mut t = k.lower.clone();
    t.extend(
        m.lower
            .iter()
            .map(|e| Triplet::new(e.row, e.col, -sigma * e.val)),
    );
    SparseColMat::try_new_from_triplets(n, n, &t)
        .map_err(|_| AnalysisError::InconsistentSizes("the sparse matrices"))
}

/// The symbolic factorisation of the pencil's pattern, simplicial (so that
/// the LDLᵀ pivots can be read), its size checked before any value is.
pub(crate) struct Pattern {
    symbolic: SymbolicCholesky<usize>,
}

impl Pattern {
    /// Orders and analyses the pattern of K and M.
    ///
    /// # Errors
    /// [`AnalysisError::TooLarge`] when the factor would hold more than
    /// [`MAX_FACTOR_VALUES`] values.
    pub(crate) fn of(k: &Symmetric, m: &Symmetric) -> Result<Self, AnalysisError> {
        let a = shifted(k, m, 1.0)?;
        let n = a.ncols();
        let too_large = |values: usize| AnalysisError::TooLarge {
            what: "the factor of K − σM",
            values,
            limit: MAX_FACTOR_VALUES,
        };
        // The ordering first: AMD counts the factor's entries for it in
        // memory of the pattern's size, before the symbolic factorisation
        // allocates them.
        let (mut fwd, mut inv) = (vec![0usize; n], vec![0usize; n]);
        let nnz = a.compute_nnz();
        let mut buf = MemBuffer::try_new(amd::order_maybe_unsorted_scratch::<usize>(n, nnz))
            .map_err(|_| too_large(nnz))?;
        let flops = amd::order_maybe_unsorted(
            &mut fwd,
            &mut inv,
            a.symbolic(),
            amd::Control::default(),
            MemStack::new(&mut buf),
        )
        .map_err(|_| too_large(nnz))?;
        drop(buf);
        let counted = flops.n_div + n as f64;
        // (A NaN count is refused too.)
        if counted.is_nan() || counted > MAX_FACTOR_VALUES as f64 {
            return Err(too_large(counted.min(usize::MAX as f64) as usize));
        }
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n)),
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
                ..Default::default()
            },
        )
        .map_err(|_| too_large(counted as usize))?;
        if symbolic.len_val() > MAX_FACTOR_VALUES {
            return Err(too_large(symbolic.len_val()));
        }
        Ok(Pattern { symbolic })
    }

    /// The Cholesky factor of K − σM, or `None` when it is not positive
    /// definite (σ at or above the lowest eigenvalue).
    pub(crate) fn cholesky(
        &self,
        k: &Symmetric,
        m: &Symmetric,
        sigma: f64,
    ) -> Result<Option<Factor<'_>>, AnalysisError> {
        let a = shifted(k, m, sigma)?;
        let mut values = vec![0.0; self.symbolic.len_val()];
        let par = Par::Seq;
        let mut buf = MemBuffer::new(
            self.symbolic
                .factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        );
        let ok = self
            .symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .is_ok();
        if !ok || values.iter().any(|v| !v.is_finite()) {
            return Ok(None);
        }
        let solve = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(1, par));
        Ok(Some(Factor {
            symbolic: &self.symbolic,
            values,
            solve,
        }))
    }

    /// The number of eigenvalues of K x = λ M x below `c`, from the signs of
    /// the LDLᵀ pivots of K − cM; `None` when a pivot is zero or not finite
    /// (c at an eigenvalue, or the unpivoted factor broke down).
    pub(crate) fn count_below(
        &self,
        k: &Symmetric,
        m: &Symmetric,
        c: f64,
    ) -> Result<Option<usize>, AnalysisError> {
        let a = shifted(k, m, c)?;
        let mut values = vec![0.0; self.symbolic.len_val()];
        let par = Par::Seq;
        let mut buf = MemBuffer::new(
            self.symbolic
                .factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
        );
        let ok = self
            .symbolic
            .factorize_numeric_ldlt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                LdltRegularization::default(),
                par,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .is_ok();
        let SymbolicCholeskyRaw::Simplicial(s) = self.symbolic.raw() else {
            return Err(AnalysisError::NoConvergence(
                "the count of modes (no simplicial factor)",
            ));
        };
        if !ok {
            return Ok(None);
        }
        let n = a.ncols();
        let mut negative = 0;
        for &start in &s.col_ptr()[..n] {
            let d = values[start];
            if !d.is_finite() || d == 0.0 {
                return Ok(None);
            }
            if d < 0.0 {
                negative += 1;
            }
        }
        Ok(Some(negative))
    }
}

/// A Cholesky factor of K − σM, with the workspace of its solves.
pub(crate) struct Factor<'a> {
    symbolic: &'a SymbolicCholesky<usize>,
    values: Vec<f64>,
    solve: MemBuffer,
}

impl Factor<'_> {
    /// x ← (K − σM)⁻¹ x.
    pub(crate) fn solve_in_place(&mut self, x: &mut [f64]) {
        let n = x.len();
        let llt = faer::sparse::linalg::cholesky::LltRef::new(self.symbolic, &self.values);
        let rhs = MatMut::from_column_major_slice_mut(x, n, 1);
        llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut self.solve));
    }
}
