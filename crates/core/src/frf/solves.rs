//! X = D(jω)⁻¹ [g₁(jω) …] for several right-hand sides at many frequencies,
//! a vector register's worth of frequencies at a time, by the unpivoted
//! L Δ Lᵀ of [`super::batch`]: what a fit's sensitivities need at each
//! frequency (the coordinates and the adjoint vectors of the outputs) from
//! one factorisation.
//!
//! A lane whose multipliers exceed 10³ in magnitude, or whose
//! solution is not finite, is flagged for the caller to solve again with a
//! pivoted LU; nothing here falls back by itself.

#![allow(clippy::needless_range_loop)] // the solves read best by index

use faer::c64;

use super::batch::{GROWTH, Z, factor, substitute};
use super::lanes::{Kernel, Lanes, widest};

/// A complex-symmetric D(s) = K + sC + s²M (n×n, symmetric, SI) and
/// right-hand sides gⱼ(s) = gⱼ₀ + s gⱼ₁ + s² gⱼ₂.
#[derive(Debug, Clone, Copy)]
pub struct Symmetric<'a> {
    /// Number of coordinates.
    pub n: usize,
    /// K, C and M, n² entries each (symmetric, so either order).
    pub kcm: [&'a [f64]; 3],
    /// Each right-hand side's three coefficient vectors (length n each).
    pub rhs: &'a [[&'a [f64]; 3]],
}

/// Largest model solved in groups.
pub const MAX_N: usize = 32;

/// Xⱼ(jω) for each ω of `omega_rad_s` (each > 0, not checked): `out` holds,
/// for frequency k, right-hand side j and coordinate i, entry
/// `(k·r + j)·n + i` (r right-hand sides). `bad[k]` is set where frequency
/// k must be solved again by a pivoted LU (and is set for all of them when
/// n > [`MAX_N`], or a size does not match: then nothing is solved).
///
/// # Example
/// ```
/// use bodyvib_core::frf::solves::{Symmetric, solve};
/// use faer::c64;
/// // One mass of 2 kg on 800 N/m: x = 1/(800 − 2ω²) for g = 1.
/// let (k, c, m, one, zero) = ([800.0], [0.0], [2.0], [1.0], [0.0]);
/// let rhs = [[&one[..], &zero[..], &zero[..]]];
/// let sys = Symmetric { n: 1, kcm: [&k, &c, &m], rhs: &rhs };
/// let (mut x, mut bad) = ([c64::new(0.0, 0.0)], [true]);
/// solve(&sys, &[10.0], &mut x, &mut bad);
/// assert!(!bad[0] && (x[0].re - 1.0 / 600.0).abs() < 1e-15);
/// ```
pub fn solve(sys: &Symmetric, omega_rad_s: &[f64], out: &mut [c64], bad: &mut [bool]) {
    let (n, r) = (sys.n, sys.rhs.len());
    bad.fill(true);
    let sized = sys.kcm.iter().all(|x| x.len() == n * n)
        && sys.rhs.iter().flatten().all(|g| g.len() == n)
        && out.len() == omega_rad_s.len() * r * n
        && bad.len() == omega_rad_s.len();
    if !sized || n == 0 || n > MAX_N || r == 0 {
        return;
    }
    widest(&mut Solves {
        sys,
        w: omega_rad_s,
        x: out,
        bad,
    });
}

/// [`groups`] for `sys.n`: room for 8, 16 or [`MAX_N`] coordinates. (Not
/// a kernel for each size as the force solve has: each is inlined into
/// the dispatching function, and in a debug build their frames together
/// overflow a worker thread's stack.)
#[inline(always)]
fn sized<L: Lanes>(t: L::Token, sys: &Symmetric, w: &[f64], x: &mut [c64], bad: &mut [bool]) {
    match sys.n {
        0..=8 => groups::<L, 8>(t, sys, w, x, bad),
        9..=16 => groups::<L, 16>(t, sys, w, x, bad),
        _ => groups::<L, MAX_N>(t, sys, w, x, bad),
    }
}

/// The solves as a [`Kernel`] for [`widest`].
struct Solves<'s, 'a> {
    sys: &'s Symmetric<'a>,
    w: &'s [f64],
    x: &'s mut [c64],
    bad: &'s mut [bool],
}

impl Kernel for Solves<'_, '_> {
    #[inline(always)]
    fn run<L: Lanes>(&mut self, t: L::Token) {
        sized::<L>(t, self.sys, self.w, self.x, self.bad)
    }
}

/// Every group of frequencies: factorise once, then forward and back
/// substitution for each right-hand side.
#[inline(always)]
fn groups<L: Lanes, const N: usize>(
    t: L::Token,
    sys: &Symmetric,
    omega: &[f64],
    out: &mut [c64],
    bad: &mut [bool],
) {
    let (n, r) = (sys.n.min(N), sys.rhs.len());
    let mut u = vec![[Z::<L>::zero(t); N]; N];
    let mut p = [Z::<L>::zero(t); N];
    let mut row = [Z::<L>::zero(t); N];
    let mut x = [Z::<L>::zero(t); N];
    let [k, c, m] = sys.kcm;
    let d = |i: usize, j: usize, w: L, w2: L| {
        let at = i * sys.n + j;
        Z::quad(w, w2, k[at], c[at], m[at])
    };
    let width = L::WIDTH;
    let mut lanes = [0.0; 3 * 8];
    let lanes = &mut lanes[..3 * width];
    let chunks = (omega.chunks(width))
        .zip(out.chunks_mut(width * r * n))
        .zip(bad.chunks_mut(width));
    for ((omega, out), bad) in chunks {
        lanes[..width].fill(omega[omega.len() - 1]);
        lanes[..omega.len()].copy_from_slice(omega);
        let w = L::load(t, lanes);
        let w2 = w.mul(w).neg();
        let growth = factor::<L, N>(t, &d, n, w, w2, &mut u, &mut p, &mut row);
        let mut finite = [true; 8];
        for (j, g) in sys.rhs.iter().enumerate() {
            for i in 0..n {
                x[i] = Z::quad(w, w2, g[0][i], g[1][i], g[2][i]);
            }
            substitute::<L, N>(n, &u, &p, &mut row, &mut x);
            let (re, rest) = lanes.split_at_mut(width);
            let im = &mut rest[..width];
            for i in 0..n {
                x[i].0.store(re);
                x[i].1.store(im);
                for l in 0..omega.len() {
                    let v = c64::new(re[l], im[l]);
                    finite[l] &= v.re.is_finite() && v.im.is_finite();
                    out[(l * r + j) * sys.n + i] = v;
                }
            }
        }
        let gr = &mut lanes[..width];
        growth.store(gr);
        for l in 0..omega.len() {
            bad[l] = !(gr[l] <= GROWTH * GROWTH && finite[l]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::batch::tests::Chain;
    use super::super::lanes::Plain;
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    /// The force solve's test chain, its g and two right-hand sides more
    /// (constant, and in s² alone).
    fn chain(n: usize) -> ([Vec<f64>; 3], Vec<[Vec<f64>; 3]>) {
        let ch = Chain::new(n);
        let v = |f: &dyn Fn(f64) -> f64| (0..n).map(|i| f(i as f64)).collect::<Vec<_>>();
        let rhs = vec![
            ch.g.clone(),
            [v(&|i| i.cos()), v(&|_| 0.0), v(&|_| 0.0)],
            [v(&|_| 0.0), v(&|_| 0.0), v(&|i| 1.0 + i)],
        ];
        ([ch.k, ch.c, ch.m], rhs)
    }

    /// Against faer's pivoted LU, for every kernel size and on every kind
    /// of lanes this processor has (through `solve`), and the portable
    /// lanes on their own.
    #[test]
    fn solutions_agree_with_pivoted_solves() {
        let w: Vec<f64> = (1..=19).map(|i| 4.0 * i as f64).collect();
        for n in (1..=17).chain([23, 32]) {
            let ([k, c, m], rhs) = chain(n);
            let rhs_refs: Vec<[&[f64]; 3]> =
                rhs.iter().map(|g| [&g[0][..], &g[1], &g[2]]).collect();
            let sys = Symmetric {
                n,
                kcm: [&k, &c, &m],
                rhs: &rhs_refs,
            };
            let r = rhs.len();
            let zero = c64::new(0.0, 0.0);
            let (mut x, mut bad) = (vec![zero; w.len() * r * n], vec![true; w.len()]);
            solve(&sys, &w, &mut x, &mut bad);
            let (mut plain, mut plain_bad) = (vec![zero; w.len() * r * n], vec![true; w.len()]);
            sized::<Plain>((), &sys, &w, &mut plain, &mut plain_bad);
            for (kw, &wk) in w.iter().enumerate() {
                assert!(!bad[kw] && !plain_bad[kw], "n = {n}, ω = {wk} flagged");
                let s = c64::new(0.0, wk);
                let d = Mat::from_fn(n, n, |i, j| {
                    let a = i * n + j;
                    c64::from(k[a]) + s * c[a] + s * s * m[a]
                });
                let lu = d.partial_piv_lu();
                for (j, g) in rhs.iter().enumerate() {
                    let b = Mat::from_fn(n, 1, |i, _| {
                        c64::from(g[0][i]) + s * g[1][i] + s * s * g[2][i]
                    });
                    let want = lu.solve(&b);
                    let scale = (0..n).map(|i| want[(i, 0)].norm()).fold(0.0, f64::max);
                    for i in 0..n {
                        let at = (kw * r + j) * n + i;
                        for got in [x[at], plain[at]] {
                            assert!(
                                (got - want[(i, 0)]).norm() <= 1e-10 * scale,
                                "n = {n}, ω = {wk}, rhs {j}, {i}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn what_it_cannot_solve_is_flagged() {
        let zero = c64::new(0.0, 0.0);
        // A size that does not match: nothing solved, all flagged.
        let (k, one) = ([1.0, 0.0, 0.0, 1.0], [1.0, 1.0]);
        let rhs = [[&one[..], &one[..], &one[..]]];
        let sys = Symmetric {
            n: 2,
            kcm: [&k, &k, &k[..3]],
            rhs: &rhs,
        };
        let (mut x, mut bad) = (vec![zero; 2], vec![false]);
        solve(&sys, &[1.0], &mut x, &mut bad);
        assert_eq!(bad, [true]);
        // A zero leading pivot, [[0, 1], [1, 0]] at every ω: the unpivoted
        // factorisation cannot, a pivoted one can.
        let (k, z) = ([0.0, 1.0, 1.0, 0.0], [0.0; 4]);
        let sys = Symmetric {
            n: 2,
            kcm: [&k, &z, &z],
            rhs: &rhs,
        };
        let (mut x, mut bad) = (vec![zero; 4], vec![false; 2]);
        solve(&sys, &[1.0, 2.0], &mut x, &mut bad);
        assert_eq!(bad, [true, true]);
    }
}
