//! The frequency loop of the sensitivities.
//!
//! [`Point::of`] solves, at each frequency, for Q = −D⁻¹b and for the
//! adjoint vectors Λ = D⁻ᵀ[b, c₁ …], so that each parameter's derivative
//! costs a sparse product ∂b + ∂D Q and a few dot products
//! (bᵀ∂Q = −Λ_bᵀ(∂b + ∂D Q)), not a solve ([`Point::derivatives`]). K, C
//! and M from energies are symmetric, D = Dᵀ, and all the solves come from
//! one unpivoted L Δ Lᵀ a frequency, a vector register's worth of
//! frequencies at a time ([`crate::frf::solves`]); a frequency where that
//! factorisation is not to be trusted, and every frequency of a D ≠ Dᵀ, is
//! solved by a pivoted LU, Dᵀ from the same factors.

use faer::c64;

use super::blocks::{Reduced, Sparse};
use crate::error::AnalysisError;
use crate::frf::solves::{Symmetric, solve};

/// The response at each frequency and what its derivatives need.
pub(super) struct Point {
    n: usize,
    frequency_hz: Vec<f64>,
    /// ω = 2πf (rad/s).
    w: Vec<f64>,
    /// Q at each frequency (n entries each).
    q: Vec<c64>,
    /// Λ_b, Λ_c₁ … at each frequency (n entries each).
    adjoint: Vec<c64>,
    /// Force of the inputs on the body per unit input displacement (N/m).
    pub(super) force: Vec<c64>,
    /// `outputs[o][k]`: output o at frequency k.
    pub(super) outputs: Vec<Vec<c64>>,
}

/// ∂force/∂xᵢ (`[i][k]`) and ∂output/∂xᵢ (`[i][o][k]`).
pub(super) type Derivatives = (Vec<Vec<c64>>, Vec<Vec<Vec<c64>>>);

fn dot(a: &[c64], b: &[c64]) -> c64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Point {
    /// The response of the blocks `r0` at `frequencies_hz`.
    ///
    /// # Errors
    /// [`AnalysisError::Singular`] at a frequency where D(s) is.
    pub(super) fn of(r0: &Reduced, frequencies_hz: &[f64]) -> Result<Point, AnalysisError> {
        let (n, points, outs) = (r0.n, frequencies_hz.len(), r0.gains.len());
        let r = 1 + outs;
        let zero = c64::new(0.0, 0.0);
        let w: Vec<f64> = (frequencies_hz.iter())
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        let mut adjoint = vec![zero; points * r * n];
        let mut bad = vec![true; points];
        if r0.symmetric() {
            let zeros = vec![0.0; n];
            let rhs: Vec<[&[f64]; 3]> = std::iter::once(r0.b_coefficients())
                .chain(r0.gains.iter().map(|g| [&g[..], &zeros, &zeros]))
                .collect();
            let sys = Symmetric {
                n,
                kcm: r0.kcm(),
                rhs: &rhs,
            };
            solve(&sys, &w, &mut adjoint, &mut bad);
        }
        let mut q = Vec::with_capacity(points * n);
        let (mut lu, mut pivots, mut b) = (Vec::new(), vec![0; n], Vec::with_capacity(n));
        let mut p = Point {
            n,
            frequency_hz: frequencies_hz.to_vec(),
            w,
            q: Vec::new(),
            adjoint,
            force: Vec::with_capacity(points),
            outputs: (0..outs).map(|_| Vec::with_capacity(points)).collect(),
        };
        for (k, (&w, &f)) in p.w.iter().zip(frequencies_hz).enumerate() {
            b.clear();
            r0.b(w, &mut b);
            let adjoint = &mut p.adjoint[k * r * n..(k + 1) * r * n];
            if bad[k] {
                // Q = −D⁻¹b and Λ = D⁻ᵀ[b, c₁ …] from a pivoted LU.
                lu.clear();
                r0.d(w, &mut lu);
                let singular = |_| AnalysisError::Singular(f);
                bodyvib_linalg::lu_in_place(&mut lu, n, &mut pivots).map_err(singular)?;
                adjoint[..n].copy_from_slice(&b);
                for (o, g) in r0.gains.iter().enumerate() {
                    let col = &mut adjoint[n * (1 + o)..n * (2 + o)];
                    col.iter_mut()
                        .zip(g)
                        .for_each(|(l, g)| *l = c64::new(*g, 0.0));
                }
                let start = q.len();
                q.extend(b.iter().map(|b| -b));
                bodyvib_linalg::lu_solve_in_place(&lu, n, &pivots, &mut q[start..])
                    .map_err(singular)?;
                bodyvib_linalg::lu_solve_transposed_in_place(&lu, n, &pivots, adjoint)
                    .map_err(singular)?;
            } else {
                // D = Dᵀ: Λ_b = D⁻¹b = −Q.
                q.extend(adjoint[..n].iter().map(|x| -x));
            }
            let qk = &q[k * n..];
            p.force.push(r0.uu(w) + dot(&b, qk));
            for (o, out) in p.outputs.iter_mut().enumerate() {
                let y: c64 = r0.gains[o].iter().zip(qk).map(|(g, q)| q * g).sum();
                out.push(y + r0.input[o]);
            }
        }
        p.q = q;
        Ok(p)
    }

    pub(super) fn frequency_hz(&self) -> &[f64] {
        &self.frequency_hz
    }

    /// The derivatives of the response with respect to the factors whose
    /// blocks' derivatives are `rs`.
    pub(super) fn derivatives(&self, rs: &[Sparse]) -> Derivatives {
        let (n, points, outs) = (self.n, self.w.len(), self.outputs.len());
        let r = 1 + outs;
        let zero = c64::new(0.0, 0.0);
        // By frequency, then parameter (then output): written in order.
        let mut d_force = vec![zero; points * rs.len()];
        let mut d_outputs = vec![zero; points * rs.len() * outs];
        let mut rhs = vec![zero; n];
        for k in 0..points {
            let (w, q) = (self.w[k], &self.q[k * n..(k + 1) * n]);
            let lambda = &self.adjoint[k * r * n..(k + 1) * r * n];
            for (i, d) in rs.iter().enumerate() {
                // rhs = ∂b + ∂D Q, and ∂Q = −D⁻¹ rhs.
                let bq = d.rhs(w, q, &mut rhs);
                let on_rows = |l: &[c64]| -> c64 { d.rows.iter().map(|&j| l[j] * rhs[j]).sum() };
                d_force[k * rs.len() + i] = d.uu(w) + bq - on_rows(&lambda[..n]);
                for o in 0..outs {
                    let l = &lambda[n * (1 + o)..n * (2 + o)];
                    d_outputs[(k * rs.len() + i) * outs + o] =
                        d.gain(o, q) - on_rows(l) + d.input[o];
                }
            }
        }
        let d_force = (0..rs.len())
            .map(|i| (0..points).map(|k| d_force[k * rs.len() + i]).collect())
            .collect();
        let d_outputs = (0..rs.len())
            .map(|i| {
                (0..outs)
                    .map(|o| {
                        let at = |k: usize| d_outputs[(k * rs.len() + i) * outs + o];
                        (0..points).map(at).collect()
                    })
                    .collect()
            })
            .collect();
        (d_force, d_outputs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frf::{Excitation, excitation_vector};

    /// seated7's blocks with the named parameters scaled.
    fn blocks(scaled: &[(&str, f64)]) -> Reduced {
        let m = crate::presets::load("seated7").unwrap();
        let factors: Vec<f64> = (m.parameters.iter())
            .map(|p| scaled.iter().find(|s| s.0 == p.name).map_or(1.0, |s| s.1))
            .collect();
        let at = m.parameter_values_scaled(&factors).unwrap();
        let sys = m.assemble_with(&at).unwrap();
        let (e, _) = excitation_vector(&sys, &Excitation::All).unwrap();
        Reduced::of(&sys, &e)
    }

    /// The derivatives along `d` against central differences of the
    /// response of r0 ± h d.
    fn check(r0: &Reduced, d: &Reduced) {
        let f = [0.7, 2.0, 4.5, 9.0, 17.0];
        let p = Point::of(r0, &f).unwrap();
        let (d_force, d_outputs) = p.derivatives(&[Sparse::of(d)]);
        let h = 1e-6;
        let moved = |a: f64| {
            let mut r = r0.clone();
            r.axpy(a, d);
            Point::of(&r, &f).unwrap()
        };
        let (up, down) = (moved(h), moved(-h));
        for k in 0..f.len() {
            let fd = (up.force[k] - down.force[k]) / (2.0 * h);
            let tol = 1e-6 * (fd.norm() + p.force[k].norm());
            assert!((d_force[0][k] - fd).norm() < tol, "force at {} Hz", f[k]);
            for (o, d) in d_outputs[0].iter().enumerate() {
                let fd = (up.outputs[o][k] - down.outputs[o][k]) / (2.0 * h);
                let tol = 1e-6 * (fd.norm() + p.outputs[o][k].norm());
                assert!((d[k] - fd).norm() < tol, "output {o} at {} Hz", f[k]);
            }
        }
    }

    #[test]
    fn derivatives_equal_central_differences_with_d_symmetric_or_not() {
        let r0 = blocks(&[]);
        let other = blocks(&[("m1", 1.3), ("k1z", 0.7), ("c4z", 1.2), ("l1", 1.1)]);
        let d = Reduced::difference(&other, &r0, 1.0);
        assert!(r0.symmetric());
        check(&r0, &d);
        // A circulatory term makes K, and D, unsymmetric: the adjoint of b
        // is then solved for rather than taken as −Q.
        let mut skew = r0.clone();
        skew.skew_stiffness(0, 1, 0.3);
        assert!(!skew.symmetric());
        check(&skew, &d);
    }
}
