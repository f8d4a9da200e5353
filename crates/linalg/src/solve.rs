//! Dense solves by LU with partial pivoting that report a singular matrix.
//!
//! Written out for small matrices rather than faer's `partial_piv_lu`:
//! there faer's blocked factorisation spends most of its time allocating
//! (the weighting filters' 8×8 complex solves, 200 a filter, took 2.3 times
//! as long through it), and faer reports neither a zero pivot nor an
//! overflow. From [`BLOCKED_FROM`] rows faer's blocked factorisation is
//! used (its matrix products are many times faster than the loops here:
//! the simulator's set-up of a 1000-coordinate model, with its 2000-state
//! exponential, spent most of a minute in them), with its pivots checked
//! for zero and its solution for overflow.

use faer::linalg::solvers::Solve;
use faer::traits::ComplexField;
use faer::{Mat, MatRef};

/// Rows from which [`solve`] factors with faer's blocked LU.
pub const BLOCKED_FROM: usize = 64;

use crate::LinalgError;
use crate::lu::{back_substitute, eliminate, subtract_multiples};

/// X with A X = B, by LU with partial pivoting: below [`BLOCKED_FROM`] rows
/// by the loops here (rows chosen by |re| + |im|, as LAPACK's `getrf` does
/// for complex matrices), from it by faer's blocked factorisation.
///
/// # Errors
/// [`LinalgError::NotSquare`], [`LinalgError::RowMismatch`],
/// [`LinalgError::NotFinite`] for a NaN or infinite entry in A or B, and
/// [`LinalgError::Singular`] for a zero pivot or a solution that overflows.
pub fn solve<T: ComplexField>(a: MatRef<'_, T>, b: MatRef<'_, T>) -> Result<Mat<T>, LinalgError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinalgError::NotSquare {
            rows: n,
            cols: a.ncols(),
        });
    }
    if b.nrows() != n {
        return Err(LinalgError::RowMismatch {
            expected: n,
            got: b.nrows(),
        });
    }
    if !(a.is_all_finite() && b.is_all_finite()) {
        return Err(LinalgError::NotFinite);
    }
    if n >= BLOCKED_FROM {
        let lu = a.partial_piv_lu();
        let u = lu.U();
        let zero = <T::Real as ComplexField>::zero_impl();
        if (0..n).any(|i| T::abs1_impl(&u[(i, i)]) == zero) {
            return Err(LinalgError::Singular);
        }
        let x = lu.solve(b);
        return if x.is_all_finite() {
            Ok(x)
        } else {
            Err(LinalgError::Singular)
        };
    }
    // Column-major copies for the kernel.
    let columns = |m: MatRef<'_, T>| {
        let mut v = Vec::with_capacity(m.nrows() * m.ncols());
        for j in 0..m.ncols() {
            v.extend(m.col(j).iter().cloned());
        }
        v
    };
    let (mut lu, mut x, k) = (columns(a), columns(b), b.ncols());
    solve_in_place(&mut lu, n, &mut x)?;
    Ok(Mat::from_fn(n, k, |i, j| x[j * n + i].clone()))
}

/// As [`solve`], on column-major slices and without allocating: `a` holds
/// the n×n matrix (overwritten by its LU factors), `b` the right-hand
/// sides, n rows each (overwritten by the solution). For the many small
/// solves of a frequency response.
///
/// # Errors
/// [`LinalgError::NotSquare`] when `a` does not hold n² entries,
/// [`LinalgError::RowMismatch`] when `b`'s length is not a multiple of
/// n, and otherwise as [`solve`].
///
/// # Example
/// ```
/// // [[4, 1], [2, 3]] x = [1, 2], stored by columns: x = [0.1, 0.6].
/// let mut a = [4.0f64, 2.0, 1.0, 3.0];
/// let mut b = [1.0f64, 2.0];
/// bodyvib_linalg::solve_in_place(&mut a, 2, &mut b)?;
/// assert!((b[0] - 0.1).abs() < 1e-15 && (b[1] - 0.6).abs() < 1e-15);
/// # Ok::<(), bodyvib_linalg::LinalgError>(())
/// ```
pub fn solve_in_place<T: ComplexField>(
    lu: &mut [T],
    n: usize,
    x: &mut [T],
) -> Result<(), LinalgError> {
    if lu.len() != n * n {
        let cols = lu.len().checked_div(n).unwrap_or(lu.len());
        return Err(LinalgError::NotSquare { rows: n, cols });
    }
    if n == 0 || !x.len().is_multiple_of(n) {
        return Err(LinalgError::RowMismatch {
            expected: n,
            got: x.len(),
        });
    }
    if !lu.iter().chain(x.iter()).all(|v| T::is_finite_impl(v)) {
        return Err(LinalgError::NotFinite);
    }
    // The row swap and the column update of each step applied to the
    // right-hand sides as the factorisation goes.
    eliminate(lu, n, |k, p, multipliers| {
        if p != k {
            x.chunks_exact_mut(n).for_each(|c| c.swap(k, p));
        }
        x.chunks_exact_mut(n)
            .for_each(|c| subtract_multiples(c, k, multipliers));
    })?;
    back_substitute(lu, n, x);
    if x.iter().all(|v| T::is_finite_impl(v)) {
        Ok(())
    } else {
        Err(LinalgError::Singular)
    }
}

/// A⁻¹, as [`solve`] with B = I.
///
/// # Errors
/// As [`solve`].
pub fn inverse<T: ComplexField>(a: MatRef<'_, T>) -> Result<Mat<T>, LinalgError> {
    solve(a, Mat::<T>::identity(a.nrows(), a.nrows()).as_ref())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{c64, mat};

    #[test]
    fn solves_and_inverts() {
        let a: Mat<f64> = mat![[4.0, 1.0], [2.0, 3.0]];
        let b: Mat<f64> = mat![[1.0], [2.0]];
        // det = 10: x = [3 − 2, 8 − 2] / 10.
        let x = solve(a.as_ref(), b.as_ref()).unwrap();
        assert!((x[(0, 0)] - 0.1).abs() < 4e-16 && (x[(1, 0)] - 0.6).abs() < 4e-16);
        let inv = inverse(a.as_ref()).unwrap();
        let want = [[0.3, -0.1], [-0.2, 0.4]];
        for (i, row) in want.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                assert!((inv[(i, j)] - w).abs() < 4e-16);
            }
        }
    }

    #[test]
    fn complex_solve() {
        // (1 + j) x = 2 → x = 1 − j.
        let a = Mat::from_fn(1, 1, |_, _| c64::new(1.0, 1.0));
        let b = Mat::from_fn(1, 1, |_, _| c64::new(2.0, 0.0));
        let x = solve(a.as_ref(), b.as_ref()).unwrap();
        assert_eq!(x[(0, 0)], c64::new(1.0, -1.0));
    }

    proptest::proptest! {
        #[test]
        fn small_residual_real_and_complex(
            n in 1usize..24,
            v in proptest::collection::vec(-1.0f64..1.0, 2 * 24 * 27),
        ) {
            // A (n×n) and B (n×3), real and complex: the residual of a
            // backward-stable solve, ‖AX − B‖ ≲ n u ‖A‖ ‖X‖.
            let at = |k: usize| v[k % v.len()];
            let a = Mat::from_fn(n, n, |i, j| at(i * n + j));
            let b = Mat::from_fn(n, 3, |i, j| at(600 + i * 3 + j));
            let ac = Mat::from_fn(n, n, |i, j| c64::new(at(i * n + j), at(700 + i * n + j)));
            let bc = Mat::from_fn(n, 3, |i, j| c64::new(at(600 + i * 3 + j), at(1200 + i)));
            let fro = |m: &Mat<f64>| m.norm_l2();
            if let Ok(x) = solve(a.as_ref(), b.as_ref()) {
                let r = &a * &x - &b;
                proptest::prop_assert!(fro(&r) <= 1e-14 * n as f64 * fro(&a) * fro(&x) + 1e-300);
            }
            if let Ok(x) = solve(ac.as_ref(), bc.as_ref()) {
                let r = &ac * &x - &bc;
                proptest::prop_assert!(r.norm_l2() <= 1e-14 * n as f64 * ac.norm_l2() * x.norm_l2() + 1e-300);
            }
        }
    }

    /// From BLOCKED_FROM rows faer's blocked LU: the same solution as the
    /// loops here (a tridiagonal system whose solution is known: A x = b
    /// for x_i = i with A = tridiag(−1, 3, −1)), the residual of a random
    /// system, and a singular matrix refused.
    #[test]
    fn large_systems_through_the_blocked_factorisation() {
        for n in [BLOCKED_FROM - 1, BLOCKED_FROM, 200] {
            let a = Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
                0 => 3.0,
                1 => -1.0,
                _ => 0.0,
            });
            let want = |i: usize| i as f64;
            let b = Mat::from_fn(n, 1, |i, _| {
                3.0 * want(i)
                    - if i > 0 { want(i - 1) } else { 0.0 }
                    - if i + 1 < n { want(i + 1) } else { 0.0 }
            });
            let x = solve(a.as_ref(), b.as_ref()).unwrap();
            for i in 0..n {
                assert!((x[(i, 0)] - want(i)).abs() < 1e-12 * n as f64, "{n}: {i}");
            }
            let r = Mat::from_fn(n, n, |i, j| {
                ((i * 7919 + j * 104_729) % 1000) as f64 / 500.0 - 1.0
            });
            let rhs = Mat::from_fn(n, 3, |i, j| (i + j) as f64);
            let xr = solve(r.as_ref(), rhs.as_ref()).unwrap();
            let res = &r * &xr - &rhs;
            assert!(res.norm_l2() <= 1e-13 * n as f64 * r.norm_l2() * xr.norm_l2());
            // Two equal rows: singular, whichever path.
            let mut s = r.clone();
            for j in 0..n {
                s[(n - 1, j)] = s[(0, j)];
            }
            let singular = solve(s.as_ref(), rhs.as_ref());
            assert!(
                matches!(singular, Err(LinalgError::Singular)),
                "{n}: {:?}",
                singular.map(|_| ())
            );
        }
    }

    #[test]
    fn refuses_what_has_no_answer() {
        let singular: Mat<f64> = mat![[1.0, 2.0], [2.0, 4.0]];
        let b: Mat<f64> = mat![[1.0], [1.0]];
        assert_eq!(
            solve(singular.as_ref(), b.as_ref()),
            Err(LinalgError::Singular)
        );
        assert_eq!(
            inverse(Mat::<f64>::zeros(3, 3).as_ref()),
            Err(LinalgError::Singular)
        );
        let nan = mat![[f64::NAN, 0.0], [0.0, 1.0]];
        assert_eq!(solve(nan.as_ref(), b.as_ref()), Err(LinalgError::NotFinite));
        let inf_rhs = mat![[f64::INFINITY], [0.0]];
        assert_eq!(
            solve(b.as_ref(), inf_rhs.as_ref()),
            Err(LinalgError::NotSquare { rows: 2, cols: 1 })
        );
        assert_eq!(
            solve(nan.as_ref(), mat![[1.0]].as_ref()),
            Err(LinalgError::RowMismatch {
                expected: 2,
                got: 1
            })
        );
        // The slice form checks its lengths.
        assert_eq!(
            solve_in_place(&mut [1.0, 2.0, 3.0], 2, &mut [1.0, 1.0]),
            Err(LinalgError::NotSquare { rows: 2, cols: 1 })
        );
        assert_eq!(
            solve_in_place(&mut [1.0, 0.0, 0.0, 1.0], 2, &mut [1.0, 1.0, 1.0]),
            Err(LinalgError::RowMismatch {
                expected: 2,
                got: 3
            })
        );
        assert_eq!(
            solve_in_place(&mut [1.0, 2.0, 2.0, 4.0], 2, &mut [1.0, 1.0]),
            Err(LinalgError::Singular)
        );
        // Tiny pivots whose solution overflows.
        let tiny = mat![[1e-300, 0.0], [0.0, 1e-300]];
        let big = mat![[1e300], [0.0]];
        assert_eq!(
            solve(tiny.as_ref(), big.as_ref()),
            Err(LinalgError::Singular)
        );
    }
}
