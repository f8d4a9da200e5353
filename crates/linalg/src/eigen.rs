//! Eigenvalues of a small dense symmetric matrix: Householder reduction to
//! tridiagonal form, then the implicit QL iteration with Wilkinson shifts
//! (the EISPACK `tred1` + `tql1` pair; Wilkinson and Reinsch, *Handbook for
//! Automatic Computation II*, 1971, contributions II/2 and II/3).
//!
//! Why by hand: the population sweep asks for the eigenvalues of one 6×6
//! block per variant, 10⁴–10⁶ times. faer's self-adjoint solver (blocked,
//! general) takes 2.4 µs at that size, this 1.2 µs (criterion,
//! `benches/eigen.rs`), which brings a sweep variant back from 11.7 to
//! 10.5 µs. For anything larger, or when the shapes are wanted, use faer.

/// Largest order accepted, so that the work stays that of a small matrix.
pub const MAX_ORDER: usize = 64;

/// QL sweeps allowed per eigenvalue before giving up (EISPACK uses 30).
const MAX_SWEEPS: usize = 30;

/// The eigenvalues, ascending, of the symmetric `n`×`n` matrix whose lower
/// triangle is in `a` (row-major; the upper triangle is not read, and `a`
/// is overwritten). `None` when `n` is 0 or above [`MAX_ORDER`], `a` is
/// not `n`×`n`, an entry is not finite, or the iteration does not converge.
///
/// # Example
/// ```
/// // The second difference matrix of order 3: eigenvalues 2 − 2 cos(kπ/4).
/// let mut a = [2.0, -1.0, 0.0, -1.0, 2.0, -1.0, 0.0, -1.0, 2.0];
/// let l = bodyvib_linalg::symmetric_eigenvalues(&mut a, 3).unwrap();
/// for (k, l) in (1..=3).zip(l) {
///     let exact = 2.0 - 2.0 * (k as f64 * std::f64::consts::PI / 4.0).cos();
///     assert!((l - exact).abs() < 1e-14);
/// }
/// ```
pub fn symmetric_eigenvalues(a: &mut [f64], n: usize) -> Option<Vec<f64>> {
    if n == 0 || n > MAX_ORDER || a.len() != n * n || !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut d = vec![0.0; n];
    let mut e = vec![0.0; n];
    tridiagonalise(a, n, &mut d, &mut e);
    ql(&mut d, &mut e)?;
    d.sort_by(f64::total_cmp);
    Some(d)
}

/// Householder reduction of the lower triangle of `a` to the tridiagonal
/// matrix with diagonal `d` and subdiagonal `e[1..]` (`e[0]` = 0).
fn tridiagonalise(a: &mut [f64], n: usize, d: &mut [f64], e: &mut [f64]) {
    let at = |i: usize, j: usize| i * n + j;
    for i in (1..n).rev() {
        let l = i - 1;
        let scale: f64 = (0..=l).map(|k| a[at(i, k)].abs()).sum();
        if l == 0 || scale == 0.0 {
            e[i] = a[at(i, l)];
            continue;
        }
        // Scaling keeps the sum of squares from overflowing.
        let mut h = 0.0;
        for k in 0..=l {
            a[at(i, k)] /= scale;
            h += a[at(i, k)] * a[at(i, k)];
        }
        let f = a[at(i, l)];
        let g = if f >= 0.0 { -h.sqrt() } else { h.sqrt() };
        e[i] = scale * g;
        h -= f * g;
        a[at(i, l)] = f - g;
        // p = A u / h (in e[..=l]), then K = uᵀp / 2h.
        let mut f = 0.0;
        for j in 0..=l {
            let mut g = 0.0;
            for k in 0..=j {
                g += a[at(j, k)] * a[at(i, k)];
            }
            for k in j + 1..=l {
                g += a[at(k, j)] * a[at(i, k)];
            }
            e[j] = g / h;
            f += e[j] * a[at(i, j)];
        }
        let hh = f / (h + h);
        // A ← A − u qᵀ − q uᵀ with q = p − K u (lower triangle only).
        for j in 0..=l {
            let f = a[at(i, j)];
            let g = e[j] - hh * f;
            e[j] = g;
            for k in 0..=j {
                a[at(j, k)] -= f * e[k] + g * a[at(i, k)];
            }
        }
    }
    e[0] = 0.0;
    for (i, d) in d.iter_mut().enumerate() {
        *d = a[at(i, i)];
    }
}

/// The implicit QL iteration on the tridiagonal matrix (`d`, `e[1..]`),
/// leaving the eigenvalues, unsorted, in `d`. `None` when an eigenvalue
/// takes more than [`MAX_SWEEPS`] sweeps.
fn ql(d: &mut [f64], e: &mut [f64]) -> Option<()> {
    let n = d.len();
    e.copy_within(1..n, 0);
    e[n - 1] = 0.0;
    for l in 0..n {
        let mut sweeps = 0;
        loop {
            // The first negligible subdiagonal entry at or after l splits
            // the matrix there.
            let mut m = l;
            while m + 1 < n {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() <= f64::EPSILON * dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            sweeps += 1;
            if sweeps > MAX_SWEEPS {
                return None;
            }
            // Wilkinson's shift from the leading 2×2 block.
            let g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let r = norm(g, 1.0);
            let mut g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut deflated = false;
            for i in (l..m).rev() {
                let f = s * e[i];
                let b = c * e[i];
                let r = norm(f, g);
                e[i + 1] = r;
                if r == 0.0 {
                    // Underflow: the matrix splits at i; start again.
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    deflated = true;
                    break;
                }
                s = f / r;
                c = g / r;
                let h = d[i + 1] - p;
                let r = (d[i] - h) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = h + p;
                g = c * r - b;
            }
            if deflated {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    d.iter().all(|v| v.is_finite()).then_some(())
}

/// √(x² + y²): the plain formula, which is several times faster than
/// `hypot` (a library call, and most of the iteration's time), with
/// `hypot` only where the squares overflow or underflow.
fn norm(x: f64, y: f64) -> f64 {
    let r = (x * x + y * y).sqrt();
    if r.is_finite() && (r > 1e-150 || (x == 0.0 && y == 0.0)) {
        r
    } else {
        x.hypot(y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// faer's self-adjoint eigenvalues: the second method.
    fn faer_eigenvalues(a: &[f64], n: usize) -> Vec<f64> {
        let m = faer::Mat::from_fn(n, n, |i, j| a[i * n + j]);
        let mut l = m.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        l.sort_by(f64::total_cmp);
        l
    }

    fn symmetric(n: usize) -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec(-1e3..1e3f64, n * n).prop_map(move |mut a| {
            for i in 0..n {
                for j in 0..i {
                    a[j * n + i] = a[i * n + j];
                }
            }
            a
        })
    }

    proptest! {
        #[test]
        fn agrees_with_faer(a in (1usize..=12).prop_flat_map(|n| (Just(n), symmetric(n)))) {
            let (n, a) = a;
            let want = faer_eigenvalues(&a, n);
            let got = symmetric_eigenvalues(&mut a.clone(), n).unwrap();
            let scale = want.iter().fold(1e-300f64, |s, x| s.max(x.abs()));
            for (g, w) in got.iter().zip(&want) {
                prop_assert!((g - w).abs() <= 1e-12 * scale, "{g} against {w}");
            }
        }
    }

    #[test]
    fn repeated_and_zero_eigenvalues() {
        // I₄ + 𝟙𝟙ᵀ: eigenvalues 1, 1, 1, 5.
        let mut a: Vec<f64> = (0..16)
            .map(|k| if k % 5 == 0 { 2.0 } else { 1.0 })
            .collect();
        let l = symmetric_eigenvalues(&mut a, 4).unwrap();
        for (g, w) in l.iter().zip([1.0, 1.0, 1.0, 5.0]) {
            assert!((g - w).abs() < 1e-14, "{l:?}");
        }
        // A free–free spring pair: 0 and 2k.
        let mut a = [3.0, -3.0, -3.0, 3.0];
        let l = symmetric_eigenvalues(&mut a, 2).unwrap();
        assert!(l[0].abs() < 1e-15 && (l[1] - 6.0).abs() < 1e-14);
        // Already diagonal, and widely scaled.
        let mut a = [1e-8, 0.0, 0.0, 0.0, 1e8, 0.0, 0.0, 0.0, -3.0];
        assert_eq!(symmetric_eigenvalues(&mut a, 3).unwrap(), [-3.0, 1e-8, 1e8]);
        // Tiny and huge scales, where the squares would underflow or
        // overflow: eigenvalues s·(1 ± 1/2) of s·[[1, ½], [½, 1]].
        for s in [1e-200, 1e200] {
            let mut a = [s, 0.5 * s, 0.5 * s, s];
            let l = symmetric_eigenvalues(&mut a, 2).unwrap();
            assert!(
                (l[0] / s - 0.5).abs() < 1e-14 && (l[1] / s - 1.5).abs() < 1e-14,
                "{l:?}"
            );
        }
    }

    #[test]
    fn refuses_what_it_cannot_do() {
        assert!(symmetric_eigenvalues(&mut [], 0).is_none());
        assert!(symmetric_eigenvalues(&mut [1.0, 2.0, 3.0], 2).is_none());
        assert!(symmetric_eigenvalues(&mut [1.0, f64::NAN, f64::NAN, 1.0], 2).is_none());
        let n = MAX_ORDER + 1;
        assert!(symmetric_eigenvalues(&mut vec![0.0; n * n], n).is_none());
    }
}
