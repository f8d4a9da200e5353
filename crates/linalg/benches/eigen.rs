//! Eigenvalues of a 6×6 symmetric matrix (the size of seated7's largest
//! block in a population sweep): the hand-written tridiagonal QL against
//! faer's self-adjoint solver.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

fn matrix(n: usize) -> Vec<f64> {
    // A spring chain with couplings: symmetric, positive definite.
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            a[i * n + j] = if i == j {
                4.0 + i as f64
            } else {
                1.0 / (1.0 + i.abs_diff(j) as f64)
            };
        }
    }
    a
}

fn eigenvalues(c: &mut Criterion) {
    let n = 6;
    let a = matrix(n);
    let m = faer::Mat::from_fn(n, n, |i, j| a[i * n + j]);
    let mut g = c.benchmark_group("symmetric eigenvalues, 6×6");
    g.bench_function("bodyvib-linalg (tridiagonal QL)", |b| {
        b.iter(|| bodyvib_linalg::symmetric_eigenvalues(&mut black_box(a.clone()), n))
    });
    g.bench_function("faer self_adjoint_eigenvalues", |b| {
        b.iter(|| black_box(&m).self_adjoint_eigenvalues(faer::Side::Lower))
    });
    g.finish();
}

criterion_group!(benches, eigenvalues);
criterion_main!(benches);
