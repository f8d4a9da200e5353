//! Products with the model's matrices that use their sparsity.
//!
//! A chain, a spine or a seat–occupant–vehicle model couples each
//! coordinate to a few others, so its M and K have a few entries a column.
//! A product with such a matrix then costs its entries times the columns of
//! the other factor rather than n³.

use faer::Mat;

/// Below this share of non-zero entries a product goes column by column over
/// the entries; above it, faer's dense product is faster.
const SPARSE_SHARE: f64 = 0.1;

/// The diagonal of `a` when nothing off it is non-zero.
pub(crate) fn diagonal(a: &Mat<f64>) -> Option<Vec<f64>> {
    let n = a.nrows();
    let off = (0..a.ncols()).any(|j| {
        a.col(j)
            .iter()
            .enumerate()
            .any(|(i, &v)| i != j && v != 0.0)
    });
    (!off && n == a.ncols()).then(|| (0..n).map(|i| a[(i, i)]).collect())
}

/// `a · x`, over the entries of `a` when it is sparse enough.
pub(crate) fn times(a: &Mat<f64>, x: &Mat<f64>) -> Mat<f64> {
    let (rows, inner) = (a.nrows(), a.ncols());
    let entries = (0..inner)
        .map(|j| a.col(j).iter().filter(|v| **v != 0.0).count())
        .sum::<usize>();
    if entries as f64 > SPARSE_SHARE * (rows * inner) as f64 {
        return a * x;
    }
    let columns: Vec<Vec<(usize, f64)>> = (0..inner)
        .map(|j| {
            a.col(j)
                .iter()
                .copied()
                .enumerate()
                .filter(|&(_, v)| v != 0.0)
                .collect()
        })
        .collect();
    let mut out = Mat::<f64>::zeros(rows, x.ncols());
    for r in 0..x.ncols() {
        let xr = x.col(r);
        let mut col = out.col_mut(r);
        for (j, entries) in columns.iter().enumerate() {
            let xj = xr[j];
            if xj == 0.0 {
                continue;
            }
            for &(i, v) in entries {
                col[i] += v * xj;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sparse product equals faer's dense one; a diagonal is found only
    /// where nothing lies off it.
    #[test]
    fn sparse_product_is_the_dense_product() {
        let n = 40;
        let a = Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => 2.0 + i as f64,
            1 => -1.0,
            _ => 0.0,
        });
        let x = Mat::from_fn(n, 7, |i, j| ((i * 7 + j) as f64).sin());
        let (s, d) = (times(&a, &x), &a * &x);
        for j in 0..7 {
            for i in 0..n {
                assert!((s[(i, j)] - d[(i, j)]).abs() <= 1e-14 * (1.0 + d[(i, j)].abs()));
            }
        }
        assert_eq!(diagonal(&a), None);
        let diag = Mat::from_fn(3, 3, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 });
        assert_eq!(diagonal(&diag), Some(vec![1.0, 2.0, 3.0]));
    }
}
