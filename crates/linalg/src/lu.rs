//! LU factors kept for later solves, P A = L U by partial pivoting, and
//! solves with A and with Aᵀ from them: a frequency response's sensitivities
//! solve with D(s) for the response and, only if it is wanted, with Dᵀ for
//! the adjoint vectors, from one factorisation.
//!
//! The elimination is the one of [`solve_in_place`](crate::solve_in_place)
//! (which applies each step to its right-hand sides as it goes), so a solve
//! from kept factors gives the same numbers to the last bit.

use faer::traits::ComplexField;
use faer::traits::math_utils::{abs1, div, mul, sub};

use crate::LinalgError;

/// Factorises the column-major n×n matrix in `lu` in place, P A = L U (L
/// unit lower triangular below the diagonal, U on and above it), and
/// writes the row chosen at each step into `pivots` (n entries).
///
/// # Errors
/// [`LinalgError::NotSquare`] when `lu` does not hold n² entries (or n is
/// 0), [`LinalgError::Pivots`] when `pivots` does not hold n,
/// [`LinalgError::NotFinite`] for a NaN or infinite entry and
/// [`LinalgError::Singular`] for a zero pivot.
///
/// # Example
/// ```
/// // [[1, 2], [3, 4]] by columns; then x with A x = [5, 6] and y with Aᵀ y = [5, 6].
/// let (mut a, mut p) = ([1.0f64, 3.0, 2.0, 4.0], [0usize; 2]);
/// bodyvib_linalg::lu_in_place(&mut a, 2, &mut p)?;
/// let (mut x, mut y) = ([5.0f64, 6.0], [5.0f64, 6.0]);
/// bodyvib_linalg::lu_solve_in_place(&a, 2, &p, &mut x)?;
/// bodyvib_linalg::lu_solve_transposed_in_place(&a, 2, &p, &mut y)?;
/// assert!((x[0] + 4.0).abs() < 1e-14 && (x[1] - 4.5).abs() < 1e-14);
/// assert!((y[0] + 1.0).abs() < 1e-14 && (y[1] - 2.0).abs() < 1e-14);
/// # Ok::<(), bodyvib_linalg::LinalgError>(())
/// ```
pub fn lu_in_place<T: ComplexField>(
    lu: &mut [T],
    n: usize,
    pivots: &mut [usize],
) -> Result<(), LinalgError> {
    check_factors(lu, n, pivots.len())?;
    if !lu.iter().all(|v| T::is_finite_impl(v)) {
        return Err(LinalgError::NotFinite);
    }
    eliminate(lu, n, |k, p, _| pivots[k] = p)
}

/// Overwrites the right-hand sides in `x` (n rows each, column-major) by
/// the solution of A X = B, from the factors of [`lu_in_place`].
///
/// # Errors
/// [`LinalgError::NotSquare`], [`LinalgError::Pivots`] for factors and
/// pivots of other sizes than n, [`LinalgError::RowMismatch`] when `x`'s
/// length is not a multiple of n, [`LinalgError::NotFinite`] for a
/// non-finite right-hand side and [`LinalgError::Singular`] for a solution
/// that overflows.
///
/// # Example
/// See [`lu_in_place`].
pub fn lu_solve_in_place<T: ComplexField>(
    lu: &[T],
    n: usize,
    pivots: &[usize],
    x: &mut [T],
) -> Result<(), LinalgError> {
    check_solve(lu, n, pivots, x)?;
    for (k, &p) in pivots.iter().enumerate() {
        if p != k {
            x.chunks_exact_mut(n).for_each(|c| c.swap(k, p));
        }
    }
    for c in x.chunks_exact_mut(n) {
        for k in 0..n {
            subtract_multiples(c, k, &lu[k * n + k + 1..(k + 1) * n]);
        }
    }
    back_substitute(lu, n, x);
    finite(x)
}

/// As [`lu_solve_in_place`], for Aᵀ X = B: with A = Pᵀ L U, Aᵀ = Uᵀ Lᵀ P,
/// so forward substitution with Uᵀ, backward with Lᵀ, then the row swaps
/// undone in reverse order.
///
/// # Errors
/// As [`lu_solve_in_place`].
///
/// # Example
/// See [`lu_in_place`].
pub fn lu_solve_transposed_in_place<T: ComplexField>(
    lu: &[T],
    n: usize,
    pivots: &[usize],
    x: &mut [T],
) -> Result<(), LinalgError> {
    check_solve(lu, n, pivots, x)?;
    let one = T::one_impl();
    // By steps k, each applied to every column (independent updates, not
    // a chain of dot products). Uᵀ's column k is U's row k, entries
    // lu[i·n + k] for i > k; Lᵀ's column k is L's row k, i < k.
    for k in 0..n {
        let inv = div(&one, &lu[k * n + k]);
        for c in x.chunks_exact_mut(n) {
            c[k] = mul(&c[k], &inv);
            let t = c[k].clone();
            for i in k + 1..n {
                c[i] = sub(&c[i], &mul(&lu[i * n + k], &t));
            }
        }
    }
    for k in (0..n).rev() {
        for c in x.chunks_exact_mut(n) {
            let t = c[k].clone();
            for i in 0..k {
                c[i] = sub(&c[i], &mul(&lu[i * n + k], &t));
            }
        }
    }
    for c in x.chunks_exact_mut(n) {
        for (k, &p) in pivots.iter().enumerate().rev() {
            c.swap(k, p);
        }
    }
    finite(x)
}

fn check_factors<T>(lu: &[T], n: usize, pivots: usize) -> Result<(), LinalgError> {
    if n == 0 || lu.len() != n * n {
        let cols = lu.len().checked_div(n).unwrap_or(lu.len());
        return Err(LinalgError::NotSquare { rows: n, cols });
    }
    if pivots != n {
        return Err(LinalgError::Pivots { rows: n });
    }
    Ok(())
}

fn check_solve<T: ComplexField>(
    lu: &[T],
    n: usize,
    pivots: &[usize],
    x: &[T],
) -> Result<(), LinalgError> {
    check_factors(lu, n, pivots.len())?;
    if !x.len().is_multiple_of(n) {
        return Err(LinalgError::RowMismatch {
            expected: n,
            got: x.len(),
        });
    }
    // Pivots from anywhere but `lu_in_place` must still index rows.
    if pivots.iter().enumerate().any(|(k, &p)| p < k || p >= n) {
        return Err(LinalgError::Pivots { rows: n });
    }
    if !x.iter().all(|v| T::is_finite_impl(v)) {
        return Err(LinalgError::NotFinite);
    }
    Ok(())
}

fn finite<T: ComplexField>(x: &[T]) -> Result<(), LinalgError> {
    if x.iter().all(|v| T::is_finite_impl(v)) {
        Ok(())
    } else {
        Err(LinalgError::Singular)
    }
}

/// The elimination of P A = L U in place (rows chosen by |re| + |im|, as
/// LAPACK's `getrf` does for complex matrices), calling `step(k, p, l)`
/// after step k with the row p swapped into place and the multipliers l
/// below the pivot. The sizes are the caller's to check.
pub(crate) fn eliminate<T: ComplexField>(
    lu: &mut [T],
    n: usize,
    mut step: impl FnMut(usize, usize, &[T]),
) -> Result<(), LinalgError> {
    let zero = T::zero_impl();
    for k in 0..n {
        let col = &lu[k * n..(k + 1) * n];
        let mut p = k;
        for i in k + 1..n {
            if abs1(&col[i]) > abs1(&col[p]) {
                p = i;
            }
        }
        if col[p] == zero {
            return Err(LinalgError::Singular);
        }
        // Row swap (across the columns already done too, so that L is
        // P's), then the multipliers lᵢ = aᵢₖ/aₖₖ (kept below the pivot)
        // and the column updates aᵢⱼ −= lᵢ aₖⱼ (by columns).
        if p != k {
            lu.chunks_exact_mut(n).for_each(|c| c.swap(k, p));
        }
        let (done, rest) = lu.split_at_mut((k + 1) * n);
        let col = &mut done[k * n..];
        let pivot = col[k].clone();
        for v in &mut col[k + 1..] {
            *v = div(v, &pivot);
        }
        let multipliers = &col[k + 1..];
        rest.chunks_exact_mut(n)
            .for_each(|c| subtract_multiples(c, k, multipliers));
        step(k, p, multipliers);
    }
    Ok(())
}

/// cᵢ −= lᵢ c_k for the rows i below k.
pub(crate) fn subtract_multiples<T: ComplexField>(c: &mut [T], k: usize, multipliers: &[T]) {
    let t = c[k].clone();
    for (ci, li) in c[k + 1..].iter_mut().zip(multipliers) {
        *ci = sub(ci, &mul(li, &t));
    }
}

/// U x = y for each column of `x`.
pub(crate) fn back_substitute<T: ComplexField>(lu: &[T], n: usize, x: &mut [T]) {
    for c in x.chunks_exact_mut(n) {
        for k in (0..n).rev() {
            let u = &lu[k * n..(k + 1) * n];
            c[k] = div(&c[k], &u[k]);
            let t = c[k].clone();
            for i in 0..k {
                c[i] = sub(&c[i], &mul(&u[i], &t));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve_in_place;
    use faer::c64;

    proptest::proptest! {
        #[test]
        fn kept_factors_solve_as_solve_in_place_and_transposed(
            n in 1usize..12,
            v in proptest::collection::vec(-1.0f64..1.0, 4 * 12 * 12 + 48),
        ) {
            // A complex, B two columns: the kept factors give solve_in_place's
            // numbers bit for bit, and Aᵀ Y = B holds to a backward-stable
            // residual.
            let a: Vec<c64> = (0..n * n).map(|k| c64::new(v[2 * k], v[2 * k + 1])).collect();
            let b: Vec<c64> = (0..2 * n).map(|k| c64::new(v[300 + k], v[400 + k])).collect();
            let (mut once, mut x) = (a.clone(), b.clone());
            if solve_in_place(&mut once, n, &mut x).is_err() {
                return Ok(());
            }
            let (mut lu, mut p) = (a.clone(), vec![0; n]);
            lu_in_place(&mut lu, n, &mut p).unwrap();
            proptest::prop_assert_eq!(&lu, &once);
            let mut kept = b.clone();
            lu_solve_in_place(&lu, n, &p, &mut kept).unwrap();
            proptest::prop_assert_eq!(&kept, &x);
            let mut y = b.clone();
            lu_solve_transposed_in_place(&lu, n, &p, &mut y).unwrap();
            let norm = |z: &[c64]| z.iter().map(|w| w.norm_sqr()).sum::<f64>().sqrt();
            for col in 0..2 {
                let yc = &y[col * n..(col + 1) * n];
                // (Aᵀ y)ᵢ = Σⱼ A[j, i] yⱼ, A[j, i] at a[i * n + j].
                let r: Vec<c64> = (0..n)
                    .map(|i| (0..n).map(|j| a[i * n + j] * yc[j]).sum::<c64>() - b[col * n + i])
                    .collect();
                proptest::prop_assert!(norm(&r) <= 1e-13 * n as f64 * norm(&a) * norm(yc) + 1e-300);
            }
        }
    }

    #[test]
    fn refuses_what_has_no_answer() {
        let mut p = [0usize; 2];
        assert_eq!(
            lu_in_place(&mut [1.0, 2.0, 3.0], 2, &mut p),
            Err(LinalgError::NotSquare { rows: 2, cols: 1 })
        );
        assert_eq!(
            lu_in_place(&mut [1.0f64], 0, &mut p),
            Err(LinalgError::NotSquare { rows: 0, cols: 1 })
        );
        assert_eq!(
            lu_in_place(&mut [1.0, 0.0, 0.0, 1.0], 2, &mut [0usize; 3]),
            Err(LinalgError::Pivots { rows: 2 })
        );
        assert_eq!(
            lu_in_place(&mut [1.0, f64::NAN, 0.0, 1.0], 2, &mut p),
            Err(LinalgError::NotFinite)
        );
        assert_eq!(
            lu_in_place(&mut [1.0, 2.0, 2.0, 4.0], 2, &mut p),
            Err(LinalgError::Singular)
        );
        let lu = [1.0, 0.0, 0.0, 1.0];
        assert_eq!(
            lu_solve_in_place(&lu, 2, &[0, 1], &mut [1.0; 3]),
            Err(LinalgError::RowMismatch {
                expected: 2,
                got: 3
            })
        );
        // A pivot that is no row below its step.
        assert_eq!(
            lu_solve_transposed_in_place(&lu, 2, &[0, 5], &mut [1.0; 2]),
            Err(LinalgError::Pivots { rows: 2 })
        );
        assert_eq!(
            lu_solve_in_place(&lu, 2, &[0, 1], &mut [f64::INFINITY, 0.0]),
            Err(LinalgError::NotFinite)
        );
        // Tiny pivots whose solutions overflow.
        let tiny = [1e-300, 0.0, 0.0, 1e-300];
        assert_eq!(
            lu_solve_in_place(&tiny, 2, &[0, 1], &mut [1e300, 0.0]),
            Err(LinalgError::Singular)
        );
        assert_eq!(
            lu_solve_transposed_in_place(&tiny, 2, &[0, 1], &mut [1e300, 0.0]),
            Err(LinalgError::Singular)
        );
    }
}
