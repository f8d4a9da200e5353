#![deny(missing_docs)]
/*!
Dense linear algebra that bodyvib-core and bodyvib-exposure both need and
[faer] does not provide, on faer's matrices.

faer has no matrix exponential, and both crates discretise a continuous
system through one (the simulator's first-order hold, the weighting
filters' ramp-invariant form), so [`expm`] is written here, by scaling and
squaring with Padé approximants (Higham 2005). It lives in its own crate so
that neither of the two depends on the other for it.

faer's LU solves do not report a singular matrix (they return infinities
or NaNs), and at a few tens of rows spend most of their time allocating,
so [`solve`] and [`inverse`] are a written-out LU with partial pivoting
that returns a [`LinalgError`] instead: the matrices come from user model
files. [`lu_in_place`] keeps the factors of the same elimination for
solves with A ([`lu_solve_in_place`]) and with Aᵀ
([`lu_solve_transposed_in_place`]) later.

faer's self-adjoint eigen-solver is made for large matrices; at the 6×6 of
a population sweep's blocks its set-up dominates, so
[`symmetric_eigenvalues`] is the classical tridiagonal QL for small
matrices (eigenvalues only), tested against faer's.

# Example
```
use faer::mat;
// exp of [[0, −θ], [θ, 0]] is the rotation by θ.
let theta = 0.5_f64;
let e = bodyvib_linalg::expm(mat![[0.0, -theta], [theta, 0.0]].as_ref()).unwrap();
assert!((e[(0, 0)] - theta.cos()).abs() < 1e-15);
assert!((e[(1, 0)] - theta.sin()).abs() < 1e-15);
```
*/

mod eigen;
mod expm;
mod lu;
mod solve;

pub use eigen::{MAX_ORDER, symmetric_eigenvalues};
pub use expm::expm;
pub use lu::{lu_in_place, lu_solve_in_place, lu_solve_transposed_in_place};
pub use solve::{inverse, solve, solve_in_place};

/// Why a dense operation has no result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LinalgError {
    /// A square matrix was needed.
    #[error("the matrix is {rows}×{cols}, not square")]
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A right-hand side whose rows do not match the matrix.
    #[error("a right-hand side of {got} rows for a matrix of {expected}")]
    RowMismatch {
        /// The matrix's rows.
        expected: usize,
        /// The right-hand side's rows.
        got: usize,
    },
    /// LU pivots that are not one row index a row, each at or below its
    /// step.
    #[error("the pivots are not {rows} row indices, each at or below its step")]
    Pivots {
        /// The matrix's rows.
        rows: usize,
    },
    /// An entry that is NaN or infinite.
    #[error("the matrix has an entry that is not finite")]
    NotFinite,
    /// A zero pivot, or a solution too large to represent.
    #[error("the matrix is singular to working precision")]
    Singular,
    /// The exponential's entries are too large to represent.
    #[error("the matrix exponential overflows")]
    Overflow,
}

#[cfg(test)]
mod tests {
    use super::LinalgError;

    #[test]
    fn messages() {
        let cases = [
            (
                LinalgError::NotSquare { rows: 2, cols: 3 },
                "the matrix is 2×3, not square",
            ),
            (
                LinalgError::RowMismatch {
                    expected: 2,
                    got: 3,
                },
                "a right-hand side of 3 rows for a matrix of 2",
            ),
            (
                LinalgError::Pivots { rows: 4 },
                "the pivots are not 4 row indices, each at or below its step",
            ),
            (
                LinalgError::NotFinite,
                "the matrix has an entry that is not finite",
            ),
            (
                LinalgError::Singular,
                "the matrix is singular to working precision",
            ),
            (LinalgError::Overflow, "the matrix exponential overflows"),
        ];
        for (e, want) in cases {
            assert_eq!(e.to_string(), want);
        }
    }
}
